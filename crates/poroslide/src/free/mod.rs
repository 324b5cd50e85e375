//! The free-contact-line model of MODEL.md §10.
//!
//! The SI's family (circular front, elliptical rear, one parameter ζ; MODEL.md §7) is
//! replaced by a free line `r̄ = ρ̄(θ)`, even in θ, inside the geometric footprint
//! `0 < ρ̄ ≤ 1`, represented as `ρ̄ = min(1, S)` with `S` the periodic cubic spline
//! through `K` node values on `[0, π]` ([`ContourLine`]). Everything else is §4/§7:
//! the series with `g_adv = g_ind = 0` on the actual line, the force balance and the
//! derived quantities over the actual contact, and the edge criterion (band `w̄/ā`)
//! on the **whole** contour. Among admissible lines the solution is the one of
//! largest area.
//!
//! ## Discrete problem
//! The line is `ρ̄ = 1` up to the detachment angle `θ_d`, then a cubic spline through
//! `K` node values on the free arc `[θ_d, π]` (nodes clustered towards `θ_d`, see
//! [`ContourLine`]). The criterion is the rescaled band margin
//! `μ = σ̄/(ā²(1 − r̄))`, minimized over the band (not degenerate at `ρ̄ = 1`).
//! Unknowns `(θ_d, ρ̄(t_1..t_K))`; equations: `μ = c` at `θ_d` (on the footprint
//! side, weighted so that it holds almost exactly) and at `interval_points` (default 3)
//! angles per node interval of the free arc, the node last, **in the least-squares
//! sense** (Gauss–Newton: the node columns of the Jacobian analytically, to first order
//! from the line's series factorization, the θ_d column by a difference; rows at their
//! minimizing band depths; backtracking).
//! Imposing the margin between the nodes too is what keeps the iteration off the
//! spurious zig-zag lines that node collocation admits (MODEL.md §10 pitfall: they
//! trapped warm chains at several Pe0 before). The iteration ends on a small step from
//! a Jacobian computed at (within 1e-6 of) its line — a stale Jacobian's fixed point is
//! not the least-squares minimum, and the answer would depend on the warm start. The
//! offset `c ≥ 0` is raised, uniformly, only as far as a **dense check of the whole
//! contour** (48 angles per node interval, as many on the footprint, the lowest
//! rechecked with 20 band depths) demands: `c` is the offset at which the dense minimum
//! of the least-squares line is 1e-5 (0 where the offset-free line already has that
//! margin), a function of the problem only. It is solved for together with the line
//! (the pinned solve: the dense minimum's angle pinned, its margin one more
//! equation, `c` one more unknown), from a nearby state's line and offset or from the
//! offset-free solution; a secant on the dense minimum over fixed-offset solves is
//! the fallback where that iteration fails (measured: a few rates at Pe0 = 25 near
//! 0.8 ā_s). So a line that
//! meets the criterion at its fit points only is never returned. Where the footprint's
//! own margin would turn negative before `θ_d`, a bracketed secant on the detachment
//! angle takes over (the area grows with `θ_d`, so the solution is the largest `θ_d`
//! whose footprint is admissible). Solutions are reached from a caller's previous
//! state, or by continuation — for steady states from the nearest of the built-in
//! steady states of the default configuration (`hints.rs`, Pe0 = 1.5, 2, …, 25; the
//! answer is the same as without them, to 1e-8 in ā_s and 5e-8 in Ft/F, test
//! `builtin_hints_do_not_change_answers`), else in Pe0 from the circle's limit; in ā
//! for rates from the nearer of the circle's limit `ā⁵Pe0 = 1` and the steady state at
//! the same Pe0 (then from the other) — and
//! accepted only after the dense check.
//!
//! Measured limits of this discretization (docs/validation.md §6): the slack left by
//! the uniform offset is of order 1e-4 in `ρ̄`, so the largest-area property holds to
//! that resolution; steady states and rates are validated for `Pe0 ≤ 25` with the
//! default `K = 16`.

#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;
use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::model::state::ContactState;
use crate::numerics::{brent_min, LsStep};
use crate::physics::circular::{circular_friction_ratio, indentation_rate};
use crate::physics::derived;
use crate::physics::edge::{EdgeCriterion, EdgeScope};

pub(crate) mod error;
mod evaluation;
mod gauss_newton;
mod hint_table;
mod hints;
mod jacobian;
mod kernels;
pub(crate) mod line;
mod line_solve;
mod margins;
mod pinned;
pub(crate) mod solution;
mod strategy;
#[cfg(test)]
mod tests;

pub use error::{Attempt, FreeError, LineFailure, Strategy};
pub(crate) use kernels::Params;
#[cfg(test)]
pub(crate) use kernels::{Contour, SiEllipse};
use kernels::{IntTangent, Kernels, LineShape, LsFactor, LsTangent, RayCoefficients};
pub use line::ContourLine;
pub use solution::FreeSolution;
pub(crate) use solution::{LineEvaluation, WarmStart};

/// Options of the free-line model (MODEL.md §10).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FreeConfig {
    /// Intervals `K` of the spline on the free arc `[θ_d, π]` (`K` free node values).
    /// Default 16; 2 ≤ K ≤ 200.
    pub nodes: usize,
    /// Harmonics `N` of the series; `N ≥ K + 8` (MODEL.md §10 pitfall). Default 60: at
    /// N = 40 the line's corner at θ_d is under-resolved at Pe0 ≳ 20 around 0.8 ā_s,
    /// where the offset then jumps between branches and some rates and transients from
    /// below failed (docs/validation.md §6).
    pub harmonics: usize,
    /// Uniform collocation angles on `[0, π]` (plus the panel boundaries);
    /// 0 = automatic `4(N + 1)`. Otherwise ≥ `2(N + 1)`.
    pub collocation_points: usize,
    /// Gauss–Legendre points per panel (panels: between nodes, split where the line
    /// leaves the footprint). Default 8; ≥ 2.
    pub quadrature: usize,
    /// The edge criterion (as the SI model's): band `edge_band` = 0.01 and scope
    /// `edge_scope` = contour by default, written flat under those names. The axis
    /// scope only binds the cells at θ = 0 and π, so the answer then depends on `K`
    /// (documented, not recommended).
    #[serde(flatten)]
    pub edge: EdgeCriterion,
    /// Margin points per node interval of the free arc at which the criterion is
    /// imposed, in the least-squares sense: the node and `interval_points − 1` angles
    /// equally spaced inside the interval. 1 is node collocation, which admits
    /// zig-zag lines exact at the nodes and violated between them (MODEL.md §10
    /// pitfall); 3 (default) fits the margin between the nodes too. 1 ≤ · ≤ 16.
    pub interval_points: usize,
    /// Band-depth samples per ray (then refined). Default 5; ≥ 2.
    pub band_samples: usize,
    /// Angles per node interval in the acceptance check. Default 48; ≥ 4.
    pub check_samples: usize,
    /// Newton tolerance on the residuals of a square system (`interval_points = 1`, node
    /// collocation, or the axis scope); the least-squares iteration ends on its step
    /// (1e-7 in `ρ̄` and radians). Default 1e-10.
    pub tolerance: f64,
    /// Largest violation of the rescaled margin `μ` (≈ 2 at an unloaded edge) accepted by
    /// the dense acceptance check. Default 5e-4 (the offset iteration meets 1e-6 in most
    /// states; a few transient states stall at ~1e-4, docs/validation.md).
    pub check_tolerance: f64,
    /// Half-width (radians) of the search window of the detachment angle around the
    /// start line's. Default 0.35.
    pub detach_window: f64,
    /// Tolerance (radians) of the detachment angle. Default 1e-6.
    pub detach_tolerance: f64,
}

impl Default for FreeConfig {
    fn default() -> Self {
        Self {
            nodes: 16,
            harmonics: 60,
            collocation_points: 0,
            quadrature: 8,
            edge: EdgeCriterion::default(),
            interval_points: 3,
            band_samples: 5,
            check_samples: 48,
            tolerance: 1e-10,
            check_tolerance: 5e-4,
            detach_window: 0.35,
            detach_tolerance: 1e-6,
        }
    }
}

impl FreeConfig {
    /// Check every option; returns the first offending one.
    pub fn validate(&self) -> Result<(), FreeError> {
        let bad = |option, value: f64, expected| {
            Err(FreeError::InvalidConfig {
                option,
                value,
                expected,
            })
        };
        if !(2..=200).contains(&self.nodes) {
            return bad("nodes", self.nodes as f64, "2 ≤ nodes ≤ 200");
        }
        if self.harmonics < self.nodes + 8 || self.harmonics > 400 {
            return bad(
                "harmonics",
                self.harmonics as f64,
                "nodes + 8 ≤ harmonics ≤ 400 (the series needs more harmonics than line nodes)",
            );
        }
        if self.collocation_points != 0
            && (self.collocation_points < 2 * (self.harmonics + 1)
                || self.collocation_points > 20_000)
        {
            return bad(
                "collocation_points",
                self.collocation_points as f64,
                "0 (automatic) or 2(harmonics + 1) ≤ collocation_points ≤ 20000",
            );
        }
        if !(2..=64).contains(&self.quadrature) {
            return bad("quadrature", self.quadrature as f64, "2 ≤ quadrature ≤ 64");
        }
        self.edge.validate()?;
        if !(1..=16).contains(&self.interval_points) {
            return bad(
                "interval_points",
                self.interval_points as f64,
                "1 ≤ interval_points ≤ 16",
            );
        }
        if !(2..=1000).contains(&self.band_samples) {
            return bad(
                "band_samples",
                self.band_samples as f64,
                "2 ≤ band_samples ≤ 1000",
            );
        }
        if !(4..=10_000).contains(&self.check_samples) {
            return bad(
                "check_samples",
                self.check_samples as f64,
                "4 ≤ check_samples ≤ 10000",
            );
        }
        if !(self.tolerance.is_finite() && self.tolerance >= 1e-14 && self.tolerance <= 1e-4) {
            return bad("tolerance", self.tolerance, "1e-14 ≤ tolerance ≤ 1e-4");
        }
        if !(self.check_tolerance.is_finite()
            && self.check_tolerance >= 0.0
            && self.check_tolerance <= 1e-2)
        {
            return bad(
                "check_tolerance",
                self.check_tolerance,
                "0 ≤ check_tolerance ≤ 1e-2",
            );
        }
        Ok(())
    }
}

/// The line of a state of this model (the circle where the state has none).
fn line_of(state: &ContactState) -> ContourLine {
    state.line.clone().unwrap_or_else(ContourLine::circle)
}

/// What is being solved: a steady state or an instantaneous rate, the latter with the
/// Gauss–Newton step (in `ρ̄` and radians) below which its line counts as converged
/// ([`LS_STEP_TOLERANCE`], or tighter for an ODE integration: [`rate_step_tolerance`]).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Problem {
    Steady {
        pe0: f64,
    },
    Rate {
        abar: f64,
        pe0: f64,
        step_tolerance: f64,
    },
}

impl Problem {
    /// The least-squares iterations' convergence test: a step below this (in `ρ̄` and
    /// radians, and in the offset).
    fn step_tolerance(self) -> f64 {
        match self {
            Problem::Steady { .. } => LS_STEP_TOLERANCE,
            Problem::Rate { step_tolerance, .. } => step_tolerance,
        }
    }

    /// [`JACOBIAN_CURRENT`] in proportion to the step tolerance: the chord's fixed
    /// point lies within a few hundredths of this of the least-squares minimum.
    fn jacobian_current(self) -> f64 {
        JACOBIAN_CURRENT * (self.step_tolerance() / LS_STEP_TOLERANCE)
    }

    /// How close to [`OFFSET_GOAL`] the pinned margin must be for the pinned iteration
    /// to end: a quarter of [`PIN_TOLERANCE`], in proportion to the step tolerance.
    fn pin_tolerance(self) -> f64 {
        0.25 * PIN_TOLERANCE * (self.step_tolerance() / LS_STEP_TOLERANCE)
    }

    fn pe0(self) -> f64 {
        match self {
            Problem::Steady { pe0 } | Problem::Rate { pe0, .. } => pe0,
        }
    }

    fn abar(self) -> Option<f64> {
        match self {
            Problem::Steady { .. } => None,
            Problem::Rate { abar, .. } => Some(abar),
        }
    }
}

/// One line evaluated: its shape, the radius and rate from the force balance.
#[derive(Debug, Clone)]
struct Eval {
    line: ContourLine,
    shape: LineShape,
    abar: f64,
    abar_dot: f64,
    params: Params,
    /// The stress along the rays, combined once from the coefficients and `params`.
    rays: RayCoefficients,
    /// The least-squares factorization of the line (none for a circle or a line
    /// evaluated by [`FreeModel::evaluate_near`]); shared, as evaluations are cloned.
    factor: Option<Arc<LsFactor>>,
}

impl Eval {
    /// The evaluation to keep with a state of this line: only a full evaluation has a
    /// factor (a linearized one's coefficients are not the line's own).
    fn kept(&self) -> Option<LineEvaluation> {
        self.factor
            .as_ref()
            .map(|f| LineEvaluation(Arc::new((self.shape.clone(), f.clone()))))
    }
}

/// How a solve runs: whether the final state gets its derived quantities (the
/// dissipation integral and friction; an ODE right-hand side needs only `ā̇`), and
/// the step tolerance of a rate's line ([`Problem::Rate`]; steady states keep
/// [`LS_STEP_TOLERANCE`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Mode {
    pub(crate) derived: bool,
    pub(crate) step_tolerance: f64,
}

impl Mode {
    const FULL: Mode = Mode {
        derived: true,
        step_tolerance: LS_STEP_TOLERANCE,
    };
}

/// The step tolerance of a rate solved for an ODE integration at relative tolerance
/// `relative_tolerance` on `ā` ([`crate::model::RateWorkspace::with_relative_tolerance`]):
/// a tenth of it, between [`FINEST_STEP_TOLERANCE`] and [`LS_STEP_TOLERANCE`]
/// (the latter without one). A warm-started rate differs from the cold one by about
/// the line's distance from its least-squares minimum: 1e-8 in `ā̇` at the default
/// 1e-7, and Verner's 6(5) pair differences two stages 5e-4 of a step apart with
/// weights ±176 in its error estimate, so that difference, not the truncation error,
/// set its steps (3 264 steps from ā = 1 at Pe0 = 12.4 at rtol 1e-10; 66 with cold
/// rates). Measured at rtol 1e-10 (docs/validation.md §13): the rate is smooth to
/// 1e-11 with steps converged to 1e-11, and the pair takes 66 steps.
pub(crate) fn rate_step_tolerance(relative_tolerance: Option<f64>) -> f64 {
    match relative_tolerance {
        Some(r) if r.is_finite() && r > 0.0 => {
            (0.1 * r).clamp(FINEST_STEP_TOLERANCE, LS_STEP_TOLERANCE)
        }
        _ => LS_STEP_TOLERANCE,
    }
}

/// The finest step tolerance a rate's line is converged to (rtol 1e-11 and below):
/// at 1e-12 a warm rate matches the cold one to 6e-12, at 1.7 times the cost of 1e-11.
const FINEST_STEP_TOLERANCE: f64 = 1e-12;

/// How far below 0 a footprint margin (and, in the fallback secant on the offset, the
/// dense minimum) may be (the acceptance check allows up to `check_tolerance`).
const OFFSET_TARGET: f64 = 1e-6;

/// The dense minimum that defines the offset: `c = max(0, c*)`, with `c*` the offset
/// whose least-squares line has this dense minimum ([`FreeModel::pinned`]). Just above
/// 0, so that the returned line is admissible on the dense set, by a margin far below
/// the discretization's slack (≈ 1e-4).
const OFFSET_GOAL: f64 = 1e-5;

/// How far from [`OFFSET_GOAL`] the dense minimum of a pinned solution may be: the
/// iteration ends on steps below [`LS_STEP_TOLERANCE`] once the pinned margin is within
/// a quarter of this; the other angles of the dense check may then be lower by rounding.
const PIN_TOLERANCE: f64 = 2e-7;

/// Largest dense minimum the fallback secant on the offset accepts: above it the offset
/// is lowered (the line would be admissible but slack).
const OFFSET_SLACK: f64 = 5e-5;

/// Largest dense margin of an accepted free line: above it the line is admissible but
/// visibly not the largest-area one (measured slack of good solutions: ≤ 1e-4).
const MAX_SLACK: f64 = 1e-3;

/// Angles of the dense check re-evaluated with the fine band sampling (the lowest ones
/// of the screening pass).
const DENSE_RECHECKED: usize = 24;

/// Weight of the footprint equation (the margin vanishing at `θ_d`) among the
/// least-squares margins of the free arc: large, so that it holds almost exactly
/// (the footprint's own margin must not turn negative before `θ_d`).
const FOOTPRINT_WEIGHT: f64 = 100.0;

/// Gauss–Newton convergence: the step (in `ρ̄` and radians) below which the
/// least-squares line is converged — far below its resolution (slack ~1e-4 in `ρ̄`),
/// so that states reached along different paths (a sweep, a cold solve) agree to
/// ~1e-9 in `ā`. A rate for an ODE integration may ask for a finer one
/// ([`rate_step_tolerance`]).
const LS_STEP_TOLERANCE: f64 = 1e-7;
/// A least-squares Jacobian computed within this distance (max norm, summed steps) of
/// the current line counts as current for the convergence test: the chord's fixed point
/// then lies within ≈ 0.005–0.04 of that distance of the least-squares minimum
/// (measured: confirmation steps of 1.5e-8 after 3e-6), below the step tolerance; warm
/// and cold solves agree to ≤ 8e-8 in ā̇ (N = 60; at 4e-6 they were 2.2e-7 apart).
const JACOBIAN_CURRENT: f64 = 2e-6;
/// Steps the pinned iteration takes beyond the default convergence test in pursuit of a
/// finer step tolerance ([`rate_step_tolerance`]) before it returns the line that met
/// the default one. Gauss–Newton contracts by ≈ 0.04 a step where the residual is
/// smooth; near the offset's jumps at Pe0 = 25 it is not, and there 6 steps returned
/// too many lines at the default tolerance (their scatter doubled the Runge–Kutta
/// steps from ā = 0.6 at rtol 1e-7), while without a bound the failed iterations went
/// on to the slower strategies (0.1–0.2 s a rate): 12 took 1.2 s of CPU for that
/// transient, against 3.5 s and 4.5 s (docs/validation.md §13).
const POLISH_ITERATIONS: usize = 12;
/// A Gauss–Newton iteration that cannot reduce the residual with a step below this is
/// at the least-squares minimum (to rounding); above it, it failed.
const LS_STALL: f64 = 1e-6;

/// Upper bound of a free node value during Newton steps.
const NODE_CAP: f64 = 1.05;
/// Lower bound of a node value.
const NODE_FLOOR: f64 = 0.05;
/// Largest offset a returned line may carry. The offsets of the domain are below 0.05
/// (μ ≈ 2 at an unloaded edge); a line that needs a far larger uniform offset to pass
/// the dense check has slack almost everywhere and is not the largest-area line (seen
/// at N = 40: an offset of 1.33 at Pe0 = 25, ā = 0.615, a rate 13 % off).
const MAX_OFFSET: f64 = 0.25;

/// A converged discrete solution: the line, its margins on the footprint.
#[derive(Debug, Clone)]
struct Solution {
    eval: Eval,
    iterations: usize,
    evaluations: usize,
    /// The dense check of this very line, `(μ_min, θ)`, once computed (the solver
    /// checks every candidate; the acceptance then reuses it instead of redoing it).
    dense: Option<(f64, f64)>,
    /// Newton's last Jacobian (fresh or Broyden-updated) at this line, to start a
    /// nearby solve with.
    jac: Option<DMatrix<f64>>,
    /// How far (max norm, summed over steps) the line moved since that Jacobian was
    /// computed.
    jac_moved: f64,
    /// The offset `c` of the margins this line was solved at.
    offset: f64,
    /// The dense check's angle number whose margin pins the offset
    /// ([`FreeModel::pinned`]); none where the offset was not pinned.
    pin: Option<usize>,
}

impl Solution {
    /// A converged iteration's line, refused if it collapsed onto the apex.
    fn converged(
        eval: Eval,
        (iterations, evaluations): (usize, usize),
        jac: Option<DMatrix<f64>>,
        jac_moved: f64,
        offset: f64,
        pin: Option<usize>,
    ) -> Result<Self, LineFailure> {
        if eval
            .line
            .arc_values()
            .iter()
            .any(|&v| v <= NODE_FLOOR + 1e-9)
        {
            return Err(LineFailure::Collapsed);
        }
        Ok(Solution {
            eval,
            iterations,
            evaluations,
            dense: None,
            jac,
            jac_moved,
            offset,
            pin,
        })
    }
}

/// The free-contact-line model (MODEL.md §10). Immutable, `Send + Sync`; warm starts
/// are explicit ([`FreeModel::steady_from`], [`FreeModel::rate_from`]); a cold steady
/// solve of the default configuration starts from a built-in steady state (constant
/// data, the same answer as from the circle).
#[derive(Debug, Clone)]
pub struct FreeModel {
    config: FreeConfig,
    kernels: Kernels,
}

impl FreeModel {
    /// Build a model; validates the configuration.
    pub fn new(config: FreeConfig) -> Result<Self, FreeError> {
        config.validate()?;
        let colloc = if config.collocation_points == 0 {
            4 * (config.harmonics + 1)
        } else {
            config.collocation_points
        };
        let kernels = Kernels::new(config.harmonics, colloc, config.quadrature);
        Ok(Self { config, kernels })
    }

    /// The configuration in use.
    pub fn config(&self) -> &FreeConfig {
        &self.config
    }

    // ------------------------------------------------------------ public solves

    /// Steady sliding at `Pe0` (`ā̇ = 0`; unknowns `ā`, `ρ̄(·)`): the circle for
    /// `Pe0 ≤ 1`, else by continuation in Pe0 from near the circle. Domain
    /// `0 ≤ Pe0 ≤ 100` (validated for `Pe0 ≤ 25`). The state's `line` is the free
    /// line (`None` for the circle), its `free` the solver's [`FreeSolution`], its
    /// `dense_margin` the acceptance check's minimum.
    ///
    /// ```
    /// use poroslide::{FreeConfig, free::FreeModel};
    /// let m = FreeModel::new(FreeConfig::default()).unwrap();
    /// assert!(m.steady(0.9).unwrap().is_circle());
    /// let s = m.steady(6.0).unwrap();
    /// assert!(s.abar < 1.0 && s.rear_radius_bar < s.front_radius_bar);
    /// assert!((s.lift + s.elastic_load - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    /// ```
    pub fn steady(&self, pe0: f64) -> Result<ContactState, FreeError> {
        self.steady_from(pe0, None)
    }

    /// [`Self::steady`] warm-started from a nearby steady state of this model (e.g.
    /// the previous point of a sweep); falls back to continuation from it, then from
    /// the circle. A hint without a free line (a circle, another model's state) is
    /// not used.
    pub fn steady_from(
        &self,
        pe0: f64,
        hint: Option<&ContactState>,
    ) -> Result<ContactState, FreeError> {
        check_pe0(pe0)?;
        if pe0 <= 1.0 {
            return Ok(self.circle_state(1.0, pe0));
        }
        self.steady_as(pe0, hint, Mode::FULL)
    }

    /// The instantaneous state at `(ā, Pe0)` (unknowns `ā̇`, `ρ̄(·)`): the circle
    /// (indentation law P29, exactly) iff `ā⁵Pe0 ≤ 1`, else by continuation in ā from
    /// near `ā = Pe0^{−1/5}`. Domain `0 < ā ≤ 10`, `0 ≤ Pe0 ≤ 100`.
    pub fn rate(&self, abar: f64, pe0: f64) -> Result<ContactState, FreeError> {
        self.rate_from(abar, pe0, None)
    }

    /// [`Self::rate`] warm-started from a nearby instantaneous state (the previous
    /// right-hand side of an ODE integration).
    pub fn rate_from(
        &self,
        abar: f64,
        pe0: f64,
        hint: Option<&ContactState>,
    ) -> Result<ContactState, FreeError> {
        self.rate_impl(abar, pe0, hint, Mode::FULL)
    }

    /// [`Self::rate_from`]; with `mode.derived` false (an ODE right-hand side, which
    /// needs `ā̇` only) the dissipation integral, about as costly as the dense check,
    /// is skipped, so `friction_ratio` and `dissipation_integral` of a non-circular
    /// state are `None`; `mode.step_tolerance` converges the line further for an ODE
    /// integration ([`rate_step_tolerance`]). Crate-private: such a state only serves
    /// as the next call's hint.
    pub(crate) fn rate_impl(
        &self,
        abar: f64,
        pe0: f64,
        hint: Option<&ContactState>,
        mode: Mode,
    ) -> Result<ContactState, FreeError> {
        check_pe0(pe0)?;
        derived::check_radius(abar)?;
        if crate::physics::circular::circle_admissible(abar, pe0) {
            return Ok(self.circle_state(abar, pe0));
        }
        self.rate_as((abar, pe0), hint, mode)
    }

    /// The dense check of a state's line: the smallest rescaled band margin over
    /// `check_samples` angles per node interval of the free arc and as many on the
    /// footprint, `4 band_samples` depths, refined — the criterion of §10 on the whole
    /// contour. Returns `(μ_min, θ at μ_min)`; [`FreeError::NoSolution`] for a state
    /// without the free solver's series ([`ContactState::free`]: another model's).
    pub fn dense_margin(&self, state: &ContactState) -> Result<(f64, f64), FreeError> {
        let solution = state.free.as_ref().ok_or(FreeError::NoSolution {
            pe0: state.pe0,
            abar: state.abar,
        })?;
        let params = Params {
            a: state.abar * state.pe0,
            b: state.abar * state.abar_dot,
            depth: self.config.edge.depth(state.abar),
        };
        Ok(self.dense_margin_of(&line_of(state), &solution.alpha, &solution.beta, params))
    }

    /// A line evaluated at the state's problem (steady: same Pe0, `ā` from the force
    /// balance; rate: same `(ā, Pe0)`, `ā̇` from it), with its own series and a dense
    /// margin: what the outward-perturbation tests use.
    pub fn evaluate_line(
        &self,
        like: &ContactState,
        line: ContourLine,
    ) -> Result<ContactState, FreeError> {
        let prob = Self::problem_of(like);
        let e = self
            .evaluate(prob, line, Some(like.abar))
            .map_err(|failure| FreeError::LineNotEvaluated {
                pe0: prob.pe0(),
                abar: prob.abar(),
                failure,
            })?;
        let (dense, binding) =
            self.dense_margin_of(&e.line, &e.shape.alpha, &e.shape.beta, e.params);
        Ok(ContactState {
            binding_angle: Some(binding),
            ..self.state_of(prob, &e, (0, 1), dense, true)
        })
    }

    fn problem_of(s: &ContactState) -> Problem {
        if s.abar_dot == 0.0 {
            Problem::Steady { pe0: s.pe0 }
        } else {
            Problem::Rate {
                abar: s.abar,
                pe0: s.pe0,
                step_tolerance: LS_STEP_TOLERANCE,
            }
        }
    }

    /// Whether a state can start a solve: it has a free line of this configuration's
    /// number of nodes.
    fn usable_hint(&self, h: &ContactState) -> bool {
        h.line
            .as_ref()
            .is_some_and(|l| !l.is_circle() && l.arc_values().len() == self.config.nodes)
    }

    /// A first line near the circle's admissibility limit: it leaves the footprint
    /// where the circle's margin `2(1 + 2B + A cos θ)` turns negative and recedes at
    /// the rear by the depth that restores it, `D (A − 1 − 2B)/(1 + 2B)`.
    fn near_circle_guess(&self, abar: f64, b: f64, pe0: f64) -> ContourLine {
        let a = abar * pe0;
        let c = ((1.0 + 2.0 * b) / a).clamp(0.05, 0.95);
        let td = (-c).acos();
        let depth = self.config.edge.depth(abar);
        let eps = (depth * (a - 1.0 - 2.0 * b) / (1.0 + 2.0 * b)).clamp(1e-6, 0.2);
        let k = self.config.nodes;
        let arc: Vec<f64> = (1..=k)
            .map(|j| 1.0 - eps * (j as f64 / k as f64).powi(2))
            .collect();
        ContourLine::new(td, &arc)
    }

    /// The exact circle at `(ā, Pe0)`: its margin `2(ā⁻⁴ − āPe0)` in closed form,
    /// binding at the trailing edge (π) as every circle's does.
    fn circle_state(&self, abar: f64, pe0: f64) -> ContactState {
        let rate = if pe0 <= 1.0 && abar == 1.0 {
            0.0
        } else {
            indentation_rate(abar)
        };
        ContactState {
            dense_margin: Some(2.0 * (abar.powi(-4) - abar * pe0)),
            free: Some(FreeSolution::circle(self.config.harmonics)),
            ..ContactState::circle(
                pe0,
                abar,
                rate,
                circular_friction_ratio(abar, pe0),
                Some(derived::CIRCLE_DISSIPATION),
                0.0,
            )
        }
    }

    /// The built-in steady state nearest to `pe0` ([`hints::STEADY_HINTS`]), as a
    /// hint: only for the default configuration, whose lines and dense-check angles
    /// they are. A hint only starts the solve; the answer is the same without it.
    fn builtin_steady_hint(&self, pe0: f64) -> Option<ContactState> {
        if self.config != FreeConfig::default() {
            return None;
        }
        let &(p, abar, detach, arc, offset, pin) = hints::STEADY_HINTS
            .iter()
            .min_by(|a, b| (a.0 - pe0).abs().total_cmp(&(b.0 - pe0).abs()))?;
        let line = ContourLine::new(detach, &arc);
        let circle = self.circle_state(abar, p);
        Some(ContactState {
            abar_dot: 0.0,
            zeta: line.radius(PI),
            line: Some(line),
            free: Some(FreeSolution {
                offset,
                warm: WarmStart {
                    pin: Some(pin),
                    ..WarmStart::default()
                },
                ..FreeSolution::circle(self.config.harmonics)
            }),
            ..circle
        })
    }

    /// Whether a cold steady solve at `pe0` starts from a built-in hint within half
    /// the table's spacing (the default configuration, `Pe0 ≤ 25.25`): it is then as
    /// cheap as a warm start from a neighbouring state, and a sweep solves each point
    /// from it, so that its rows are the single solves bit for bit.
    pub(crate) fn has_near_builtin_steady_hint(&self, pe0: f64) -> bool {
        self.builtin_steady_hint(pe0)
            .is_some_and(|h| (h.pe0 - pe0).abs() <= 0.25)
    }

    /// A state's pinned offset, for a warm start from it.
    fn offset_hint(h: &ContactState) -> Option<(f64, usize)> {
        let solution = h.free.as_ref()?;
        solution.warm.pin.map(|p| (solution.offset, p))
    }
}

fn check_pe0(pe0: f64) -> Result<(), FreeError> {
    Ok(derived::check_peclet(pe0)?)
}
