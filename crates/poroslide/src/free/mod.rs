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
//! ([`FreeModel::pinned`]: the dense minimum's angle pinned, its margin one more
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

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::numerical::{brent_min, EdgeScope};
use crate::physics::circular::{circular_friction_ratio, indentation_rate};

mod error;
mod hint_table;
mod hints;
mod kernels;
mod line;
mod strategy;
#[cfg(test)]
mod tests;

pub use error::{Attempt, FreeError, LineFailure, Strategy};
pub(crate) use kernels::Params;
#[cfg(test)]
pub(crate) use kernels::{Contour, SiEllipse};
use kernels::{IntTangent, Kernels, LineShape, LsFactor, LsTangent, RayCoefficients};
pub use line::ContourLine;

/// Options of the free-line model (MODEL.md §10).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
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
    /// Edge band `w̄` in units of `a0` (as the SI model). Default 0.01.
    pub edge_band: f64,
    /// Where the criterion is imposed. `Axis` only binds the cells at θ = 0 and π, so
    /// the answer then depends on `K` (documented, not recommended).
    pub edge_scope: EdgeScope,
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
            edge_band: 0.01,
            edge_scope: EdgeScope::Contour,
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
        if !(self.edge_band.is_finite() && self.edge_band > 0.0 && self.edge_band <= 0.5) {
            return bad("edge_band", self.edge_band, "finite 0 < edge_band ≤ 0.5");
        }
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

/// A steady (`ā̇ = 0`) or instantaneous state of the free-line model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FreeState {
    /// Péclet number on `a0`.
    pub pe0: f64,
    /// Reduced footprint radius `ā = a/a0` (`a² = 2Rδ`).
    pub abar: f64,
    /// `dā/dt̄` (0 in steady state).
    pub abar_dot: f64,
    /// `Ft/F` (P28 over the actual contact).
    pub friction_ratio: f64,
    /// Dissipation integral `I` (P27).
    pub dissipation_integral: f64,
    /// `A/A0 = ā² Ā/π`.
    pub area_ratio: f64,
    /// `F̄_lift = ā⁵ Pe0 L` (units of `2F/π`).
    pub lift: f64,
    /// `F̄_el = ā⁴ E` (units of `2F/π`).
    pub elastic_load: f64,
    /// Front radius along the sliding axis, `ā ρ̄(0)` (units of `a0`).
    pub front_radius_bar: f64,
    /// Rear radius along the sliding axis, `ā ρ̄(π)` (units of `a0`).
    pub rear_radius_bar: f64,
    /// Where the line leaves the footprint (radians; π for a circle).
    pub detachment_angle: f64,
    /// The contact line.
    pub line: ContourLine,
    /// Series coefficients `α_n` of `g_adv`.
    pub alpha: Vec<f64>,
    /// Series coefficients `β_n` of `g_ind`.
    pub beta: Vec<f64>,
    /// The uniform offset `c ≥ 0` of the margins at the fit points that makes the line
    /// admissible between them (0 for a circle): the slack the discretization needs,
    /// defined as the offset at which the dense minimum of the least-squares line is
    /// 1e-5 (0 where the offset-free line already has that margin), so that it does
    /// not depend on the path (warm start or cold) that reached the state.
    pub offset: f64,
    /// Smallest rescaled band margin `μ` found by the dense acceptance check of the
    /// whole contour (≥ −`check_tolerance`; `2(ā⁻⁴ − āPe0)` for a circle).
    pub dense_margin: f64,
    /// Newton iterations used (0 for an exact circle).
    pub iterations: usize,
    /// Line evaluations (series solves) used.
    pub evaluations: usize,
    /// The solver's last Jacobian at this line: a warm start from this state starts
    /// its iteration with it (the answer does not depend on it: convergence is
    /// confirmed on a Jacobian computed at the final line).
    #[serde(skip)]
    pub(crate) jacobian: Option<Arc<DMatrix<f64>>>,
    /// The dense check's angle number whose margin pinned the offset (a warm start
    /// from this state pins the same one first; the answer does not depend on it).
    #[serde(skip)]
    pub(crate) pin: Option<usize>,
    /// The state's line evaluated (series, integrals and their factorization), which a
    /// warm start from the state would otherwise recompute bit for bit: its first
    /// iterate is this line at the new problem, and only the force balance changes.
    #[serde(skip)]
    pub(crate) line_evaluation: Option<LineEvaluation>,
}

/// A line's evaluation kept in a [`FreeState`]: data of the line alone (the same bits
/// as evaluating it again), so states compare equal whatever they hold here.
#[derive(Debug, Clone)]
pub(crate) struct LineEvaluation(Arc<(LineShape, Arc<LsFactor>)>);

impl PartialEq for LineEvaluation {
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}

impl FreeState {
    /// Whether the contact is the exact circle.
    pub fn is_circle(&self) -> bool {
        self.line.is_circle()
    }

    /// The number of the dense check's angle whose margin fixed the offset (the
    /// offset was solved for with that angle's margin at its goal, 1e-5), `None`
    /// where no offset was needed, on the circle, and where the fallback secant on
    /// the offset answered. Angles are numbered along the dense check of
    /// [`FreeModel::dense_margin`], from θ = 0.
    pub fn pinned_angle(&self) -> Option<usize> {
        self.pin
    }

    /// `ρ̄(π)`: the rear radius in units of `a` (the SI's ζ for an SI line).
    pub fn rear_rho(&self) -> f64 {
        self.line.radius(PI)
    }

    /// The line sampled at `n ≥ 2` angles on `[0°, 180°]`: `(θ in degrees, ρ̄)`.
    pub fn contour(&self, n: usize) -> (Vec<f64>, Vec<f64>) {
        let n = n.max(2);
        (0..n)
            .map(|i| {
                let t = PI * i as f64 / (n - 1) as f64;
                (t.to_degrees(), self.line.radius(t))
            })
            .unzip()
    }

    /// `g_adv(r̄, θ)` (P26) on this line.
    pub fn g_adv(&self, r: f64, theta: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        r * c * (1.0 - r * r) + crate::series::harmonic_sum(&self.alpha, r, c, s)
    }

    /// `g_ind(r̄, θ)` (P26) on this line.
    pub fn g_ind(&self, r: f64, theta: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        2.0 * (1.0 - r * r) + crate::series::harmonic_sum(&self.beta, r, c, s)
    }

    /// `(p̄, σ̄, ā²(1 − r̄²))` at a reduced point inside the contact (P26, P22);
    /// zeros outside it.
    pub fn fields_at(&self, r: f64, theta: f64) -> (f64, f64, f64) {
        if r > self.line.radius(theta) {
            return (0.0, 0.0, 0.0);
        }
        let a3 = self.abar.powi(3);
        let p = a3 * (self.pe0 * self.g_adv(r, theta) + self.abar_dot * self.g_ind(r, theta));
        let e = self.abar * self.abar * (1.0 - r * r);
        (p, p + e, e)
    }
}

/// What is being solved: a steady state or an instantaneous rate.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Problem {
    Steady { pe0: f64 },
    Rate { abar: f64, pe0: f64 },
}

impl Problem {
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
/// dissipation integral and friction; an ODE right-hand side needs only `ā̇`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Mode {
    derived: bool,
}

impl Mode {
    const FULL: Mode = Mode { derived: true };
}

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
/// ~1e-9 in `ā`.
const LS_STEP_TOLERANCE: f64 = 1e-7;
/// A least-squares Jacobian computed within this distance (max norm, summed steps) of
/// the current line counts as current for the convergence test: the chord's fixed point
/// then lies within ≈ 0.005–0.04 of that distance of the least-squares minimum
/// (measured: confirmation steps of 1.5e-8 after 3e-6), below the step tolerance; warm
/// and cold solves agree to ≤ 8e-8 in ā̇ (N = 60; at 4e-6 they were 2.2e-7 apart).
const JACOBIAN_CURRENT: f64 = 2e-6;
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

    /// The same resolution with another edge criterion (band `w̄`, scope).
    pub fn with_edge(&self, edge_band: f64, edge_scope: EdgeScope) -> Result<Self, FreeError> {
        Self::new(FreeConfig {
            edge_band,
            edge_scope,
            ..self.config.clone()
        })
    }

    /// The configuration in use.
    pub fn config(&self) -> &FreeConfig {
        &self.config
    }

    // ------------------------------------------------------------ public solves

    /// Steady sliding at `Pe0` (`ā̇ = 0`; unknowns `ā`, `ρ̄(·)`): the circle for
    /// `Pe0 ≤ 1`, else by continuation in Pe0 from near the circle. Domain
    /// `0 ≤ Pe0 ≤ 100` (validated for `Pe0 ≤ 25`).
    ///
    /// ```
    /// use poroslide::{FreeConfig, FreeModel};
    /// let m = FreeModel::new(FreeConfig::default()).unwrap();
    /// assert!(m.steady(0.9).unwrap().is_circle());
    /// let s = m.steady(6.0).unwrap();
    /// assert!(s.abar < 1.0 && s.rear_radius_bar < s.front_radius_bar);
    /// assert!((s.lift + s.elastic_load - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    /// ```
    pub fn steady(&self, pe0: f64) -> Result<FreeState, FreeError> {
        self.steady_from(pe0, None)
    }

    /// [`Self::steady`] warm-started from a nearby steady state (e.g. the previous
    /// point of a sweep); falls back to continuation from it, then from the circle.
    pub fn steady_from(&self, pe0: f64, hint: Option<&FreeState>) -> Result<FreeState, FreeError> {
        check_pe0(pe0)?;
        if pe0 <= 1.0 {
            return Ok(self.circle_state(1.0, pe0));
        }
        self.steady_as(pe0, hint, Mode::FULL)
    }

    /// The instantaneous state at `(ā, Pe0)` (unknowns `ā̇`, `ρ̄(·)`): the circle
    /// (indentation law P29, exactly) iff `ā⁵Pe0 ≤ 1`, else by continuation in ā from
    /// near `ā = Pe0^{−1/5}`. Domain `0 < ā ≤ 10`, `0 ≤ Pe0 ≤ 100`.
    pub fn rate(&self, abar: f64, pe0: f64) -> Result<FreeState, FreeError> {
        self.rate_from(abar, pe0, None)
    }

    /// [`Self::rate`] warm-started from a nearby instantaneous state (the previous
    /// right-hand side of an ODE integration).
    pub fn rate_from(
        &self,
        abar: f64,
        pe0: f64,
        hint: Option<&FreeState>,
    ) -> Result<FreeState, FreeError> {
        self.rate_impl(abar, pe0, hint, true)
    }

    /// [`Self::rate_from`]; with `derived` false (an ODE right-hand side, which
    /// needs `ā̇` only) the dissipation integral, about as costly as the dense check,
    /// is skipped, so `friction_ratio` and `dissipation_integral` of a non-circular
    /// state are NaN. Crate-private: such a state only serves as the next call's hint.
    pub(crate) fn rate_impl(
        &self,
        abar: f64,
        pe0: f64,
        hint: Option<&FreeState>,
        derived: bool,
    ) -> Result<FreeState, FreeError> {
        check_pe0(pe0)?;
        if !(abar.is_finite() && abar > 0.0 && abar <= 10.0) {
            return Err(FreeError::InvalidRadius { abar });
        }
        if crate::physics::circular::circle_admissible(abar, pe0) {
            return Ok(self.circle_state(abar, pe0));
        }
        self.rate_as((abar, pe0), hint, Mode { derived })
    }

    /// The dense check of a state's line: the smallest rescaled band margin over
    /// `check_samples` angles per node interval of the free arc and as many on the
    /// footprint, `4 band_samples` depths, refined — the criterion of §10 on the whole
    /// contour. Returns `(μ_min, θ at μ_min)`.
    pub fn dense_margin(&self, state: &FreeState) -> (f64, f64) {
        let params = Params {
            a: state.abar * state.pe0,
            b: state.abar * state.abar_dot,
            depth: self.config.edge_band / state.abar,
        };
        self.dense_margin_of(&state.line, &state.alpha, &state.beta, params)
    }

    /// A line evaluated at the state's problem (steady: same Pe0, `ā` from the force
    /// balance; rate: same `(ā, Pe0)`, `ā̇` from it), with its own series and a dense
    /// margin: what the outward-perturbation tests use.
    pub fn evaluate_line(
        &self,
        like: &FreeState,
        line: ContourLine,
    ) -> Result<FreeState, FreeError> {
        let prob = Self::problem_of(like);
        let e = self
            .evaluate(prob, line, Some(like.abar))
            .map_err(|failure| FreeError::LineNotEvaluated {
                pe0: prob.pe0(),
                abar: prob.abar(),
                failure,
            })?;
        let mut st = self.state_of(prob, &e, 0, 1, true);
        st.dense_margin = self
            .dense_margin_of(&e.line, &e.shape.alpha, &e.shape.beta, e.params)
            .0;
        Ok(st)
    }

    // ------------------------------------------------------------ internals

    fn problem_of(s: &FreeState) -> Problem {
        if s.abar_dot == 0.0 {
            Problem::Steady { pe0: s.pe0 }
        } else {
            Problem::Rate {
                abar: s.abar,
                pe0: s.pe0,
            }
        }
    }

    fn usable_hint(&self, h: &FreeState) -> bool {
        !h.is_circle() && h.line.arc_values().len() == self.config.nodes
    }

    /// A first line near the circle's admissibility limit: it leaves the footprint
    /// where the circle's margin `2(1 + 2B + A cos θ)` turns negative and recedes at
    /// the rear by the depth that restores it, `D (A − 1 − 2B)/(1 + 2B)`.
    fn near_circle_guess(&self, abar: f64, b: f64, pe0: f64) -> ContourLine {
        let a = abar * pe0;
        let c = ((1.0 + 2.0 * b) / a).clamp(0.05, 0.95);
        let td = (-c).acos();
        let depth = self.config.edge_band / abar;
        let eps = (depth * (a - 1.0 - 2.0 * b) / (1.0 + 2.0 * b)).clamp(1e-6, 0.2);
        let k = self.config.nodes;
        let arc: Vec<f64> = (1..=k)
            .map(|j| 1.0 - eps * (j as f64 / k as f64).powi(2))
            .collect();
        ContourLine::new(td, &arc)
    }

    fn circle_state(&self, abar: f64, pe0: f64) -> FreeState {
        let n1 = self.config.harmonics + 1;
        let rate = if pe0 <= 1.0 && abar == 1.0 {
            0.0
        } else {
            indentation_rate(abar)
        };
        FreeState {
            pe0,
            abar,
            abar_dot: rate,
            friction_ratio: circular_friction_ratio(abar, pe0),
            dissipation_integral: PI / 12.0,
            area_ratio: abar * abar,
            lift: 0.0,
            elastic_load: FRAC_PI_2 * abar.powi(4),
            front_radius_bar: abar,
            rear_radius_bar: abar,
            detachment_angle: PI,
            line: ContourLine::circle(),
            alpha: vec![0.0; n1],
            beta: vec![0.0; n1],
            offset: 0.0,
            dense_margin: 2.0 * (abar.powi(-4) - abar * pe0),
            iterations: 0,
            evaluations: 0,
            jacobian: None,
            pin: None,
            line_evaluation: None,
        }
    }

    fn params(&self, prob: Problem, abar: f64, abar_dot: f64) -> Params {
        Params {
            a: abar * prob.pe0(),
            b: match prob {
                Problem::Steady { .. } => 0.0,
                Problem::Rate { .. } => abar * abar_dot,
            },
            depth: self.config.edge_band / abar,
        }
    }

    /// Series, integrals and force balance of a line.
    fn evaluate(
        &self,
        prob: Problem,
        line: ContourLine,
        guess: Option<f64>,
    ) -> Result<Eval, LineFailure> {
        let (shape, factor) = if line.is_circle() {
            (LineShape::circle(self.config.harmonics), None)
        } else {
            let ((alpha, beta), factor) = self.kernels.coefficients_factored(&line)?;
            (
                self.kernels.integrals(&line, alpha, beta),
                factor.map(Arc::new),
            )
        };
        self.balance(prob, line, shape, factor, guess)
    }

    /// A line near `base` (a Jacobian column): its coefficients from `base`'s
    /// least-squares factorization to first order ([`Kernels::linearized`] at the same
    /// detachment angle, [`Kernels::linearized_moved`] within 1e-5 rad of it),
    /// everything else (integrals, force balance, margins) exact on the new line.
    /// Falls back to [`Self::evaluate`].
    fn evaluate_near(
        &self,
        prob: Problem,
        base: &Eval,
        tangent: Option<&(LsTangent, IntTangent)>,
        line: ContourLine,
        guess: Option<f64>,
    ) -> Result<Eval, LineFailure> {
        if let (Some(f), Some((t, ti))) = (base.factor.as_deref(), tangent) {
            if !line.is_circle() {
                if let Some((alpha, beta)) = self.kernels.linearized(f, t, &line)? {
                    if let Some(shape) =
                        self.kernels
                            .integrals_near(ti, &base.shape, &line, alpha, beta)
                    {
                        return self.balance(prob, line, shape, None, guess);
                    }
                } else if (line.detachment_angle() - base.line.detachment_angle()).abs() <= 1e-5 {
                    // The detachment angle moved (its Jacobian column): the collocation
                    // moved with it, the integrals' panels too (computed afresh).
                    let (alpha, beta) = self.kernels.linearized_moved(f, &line)?;
                    let shape = self.kernels.integrals(&line, alpha, beta);
                    return self.balance(prob, line, shape, None, guess);
                }
            }
        }
        self.evaluate(prob, line, guess)
    }

    /// The force balance on an evaluated line: `ā` (steady) or `ā̇` (rate).
    fn balance(
        &self,
        prob: Problem,
        line: ContourLine,
        shape: LineShape,
        factor: Option<Arc<LsFactor>>,
        guess: Option<f64>,
    ) -> Result<Eval, LineFailure> {
        let (abar, abar_dot) = match prob {
            Problem::Steady { pe0 } => {
                let a = steady_radius(shape.elastic, pe0 * shape.lift, guess.unwrap_or(1.0))
                    .ok_or(LineFailure::NoSteadyRadius)?;
                (a, 0.0)
            }
            Problem::Rate { abar, pe0 } => {
                let a4 = abar.powi(4);
                let rate = (FRAC_PI_2 - a4 * shape.elastic - a4 * abar * pe0 * shape.lift)
                    / (a4 * abar * shape.indentation);
                (abar, rate)
            }
        };
        if !(abar.is_finite() && abar_dot.is_finite()) {
            return Err(LineFailure::NonFiniteBalance);
        }
        let params = self.params(prob, abar, abar_dot);
        Ok(Eval {
            rays: RayCoefficients::new(&shape.alpha, &shape.beta, params),
            line,
            shape,
            abar,
            abar_dot,
            params,
            factor,
        })
    }

    fn ray(&self, e: &Eval, t: f64, samples: usize, buf: &mut Vec<f64>) -> f64 {
        kernels::ray_margin(&e.rays, t, e.line.radius(t), samples, true, buf)
    }

    fn dense_margin_of(
        &self,
        line: &ContourLine,
        alpha: &[f64],
        beta: &[f64],
        p: Params,
    ) -> (f64, f64) {
        let (m, t, _) = self.dense_scan(line, &RayCoefficients::new(alpha, beta, p));
        (m, t)
    }

    /// The angles of the dense check of a line: `4 check_samples` on the footprint
    /// `[0, θ_d]`, `check_samples` in each node interval of the free arc, and π (the
    /// axis scope: 0 and π). An index into this list names the same place on any
    /// line with as many nodes (it moves with θ_d and the nodes).
    fn dense_angles(&self, line: &ContourLine) -> Vec<f64> {
        let nodes = line.node_angles();
        (0..self.dense_count(line))
            .map(|i| self.dense_angle_at(line, &nodes, i))
            .collect()
    }

    /// The angle number `index` of [`Self::dense_angles`] alone (clamped to the
    /// last, π): what the pinned margin needs at every iterate.
    fn dense_angle(&self, line: &ContourLine, index: usize) -> f64 {
        let last = self.dense_count(line) - 1;
        self.dense_angle_at(line, &line.node_angles(), index.min(last))
    }

    fn dense_count(&self, line: &ContourLine) -> usize {
        let m = self.config.check_samples;
        if self.config.edge_scope == EdgeScope::Axis {
            3
        } else if line.is_circle() {
            4 * m + 2
        } else {
            4 * m + 2 + (line.node_angles().len() - 1) * m
        }
    }

    /// [`Self::dense_angles`]' layout: the footprint's `4m + 1` angles, then `m` per
    /// node interval (`nodes`: the line's node angles), then π.
    fn dense_angle_at(&self, line: &ContourLine, nodes: &[f64], i: usize) -> f64 {
        let m = self.config.check_samples;
        if self.config.edge_scope == EdgeScope::Axis {
            return if i == 0 { 0.0 } else { PI };
        }
        if i <= 4 * m {
            return line.detachment_angle() * i as f64 / (4 * m) as f64;
        }
        let j = i - (4 * m + 1);
        let interval = j / m;
        if line.is_circle() || interval + 1 >= nodes.len() {
            return PI;
        }
        let (a, b) = (nodes[interval], nodes[interval + 1]);
        a + (b - a) * (j % m + 1) as f64 / m as f64
    }

    /// The dense check: `(μ_min, θ at μ_min, its index in [`Self::dense_angles`])`.
    fn dense_scan(&self, line: &ContourLine, rc: &RayCoefficients) -> (f64, f64, usize) {
        let mut buf = Vec::new();
        let ns = 4 * self.config.band_samples;
        let angles = self.dense_angles(line);
        // Screening: every angle with the solver's band sampling (refined, so each value
        // is the band minimum or just above it), then the lowest ones again with four
        // times the band depths. The minimum of the contour is at one of those.
        let screen = self.config.band_samples.max(2);
        // (four rays at a time: the same values, the recurrences of four rays side by
        // side)
        let rhos: Vec<f64> = angles.iter().map(|&t| line.radius(t)).collect();
        let mut values: Vec<(f64, usize)> =
            kernels::ray_margins(rc, &angles, &rhos, screen, true, &mut buf)
                .into_iter()
                .enumerate()
                .map(|(i, (m, _))| (m, i))
                .collect();
        let k = DENSE_RECHECKED.min(values.len());
        if k < values.len() {
            values.select_nth_unstable_by(k, |a, b| a.0.total_cmp(&b.0));
        }
        let (m, i) = values[..k]
            .iter()
            .map(|&(v, i)| {
                let t = angles[i];
                let fine = kernels::ray_margin(rc, t, rhos[i], ns, true, &mut buf);
                (v.min(fine), i)
            })
            .chain(values[k..].iter().copied())
            .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a });
        (m, angles[i], i)
    }

    /// The dense check's value at its angle number `index` of `e`'s line (the smaller
    /// of the screening and the fine band minimum, as [`Self::dense_scan`] takes it
    /// there), with the band depth of that minimum and the angle: the pinned margin of
    /// [`Self::pinned`].
    fn pin_margin(&self, e: &Eval, index: usize, buf: &mut Vec<f64>) -> (f64, f64, f64) {
        let t = self.dense_angle(&e.line, index);
        let rho = e.line.radius(t);
        let screen = self.config.band_samples.max(2);
        let ns = 4 * self.config.band_samples;
        let (vs, ds) = kernels::ray_margin_arg(&e.rays, t, rho, screen, true, buf);
        let (vf, df) = kernels::ray_margin_arg(&e.rays, t, rho, ns, true, buf);
        if vf <= vs {
            (vf, df, t)
        } else {
            (vs, ds, t)
        }
    }

    /// The residuals of the discrete problem (MODEL.md §10): the band margin minus the
    /// offset `c ≥ 0` at `interval_points` angles per node interval of the free arc
    /// (zero in the least-squares sense: the line recedes as far as the criterion
    /// demands there), and, when `joint` (θ_d an unknown too), first the footprint
    /// margin at θ_d, weighted. `c` is raised from 0 only as far as the dense check
    /// between the points demands, and the detachment angle is chosen for the largest
    /// area ([`Self::solve_line`]).
    fn residuals(&self, e: &Eval, c: f64, joint: bool, buf: &mut Vec<f64>) -> DVector<f64> {
        if self.config.edge_scope == EdgeScope::Contour {
            return self.residuals_and_depths(e, c, joint, buf).0;
        }
        let r = self.arc_residuals(e, c, buf);
        if !joint {
            return r;
        }
        // The footprint margin vanishes where the line leaves it.
        let bs = 2 * self.config.band_samples;
        let td = e.line.detachment_angle();
        let mut out = DVector::zeros(r.len() + 1);
        out[0] = FOOTPRINT_WEIGHT
            * if self.config.edge_scope == EdgeScope::Axis {
                td - self.axis_detach(e)
            } else {
                self.ray(e, td, bs, buf) - c
            };
        out.rows_mut(1, r.len()).copy_from(&r);
        out
    }

    /// [`Self::residuals`] and, in the contour scope, the band depths of the rows'
    /// minima (what a Jacobian at this line differences at).
    fn residuals_with_depths(
        &self,
        e: &Eval,
        c: f64,
        joint: bool,
        buf: &mut Vec<f64>,
    ) -> (DVector<f64>, Option<Vec<f64>>) {
        if self.config.edge_scope == EdgeScope::Contour {
            let (r, d) = self.residuals_and_depths(e, c, joint, buf);
            (r, Some(d))
        } else {
            (self.residuals(e, c, joint, buf), None)
        }
    }

    /// The angles of the rows of [`Self::residuals`] in the contour scope: θ_d first
    /// when `joint`, then `interval_points` per node interval, the node last (so that
    /// one point per interval is node collocation).
    fn residual_angles(&self, line: &ContourLine, joint: bool) -> Vec<f64> {
        let t = line.node_angles();
        let p = self.config.interval_points;
        let mut out = Vec::with_capacity(joint as usize + (t.len() - 1) * p);
        if joint {
            out.push(line.detachment_angle());
        }
        for w in t.windows(2) {
            out.extend((1..=p).map(|i| w[0] + (w[1] - w[0]) * i as f64 / p as f64));
        }
        out
    }

    /// [`Self::residuals`] in the contour scope, with the band depth of each row's
    /// minimum.
    fn residuals_and_depths(
        &self,
        e: &Eval,
        c: f64,
        joint: bool,
        buf: &mut Vec<f64>,
    ) -> (DVector<f64>, Vec<f64>) {
        let bs = 2 * self.config.band_samples;
        let angles = self.residual_angles(&e.line, joint);
        let rhos: Vec<f64> = angles.iter().map(|&t| e.line.radius(t)).collect();
        let mut r = DVector::zeros(angles.len());
        let mut depths = Vec::with_capacity(angles.len());
        let margins = kernels::ray_margins(&e.rays, &angles, &rhos, bs, true, buf);
        for (i, &(v, d)) in margins.iter().enumerate() {
            let w = if joint && i == 0 {
                FOOTPRINT_WEIGHT
            } else {
                1.0
            };
            r[i] = w * (v - c);
            depths.push(d);
        }
        (r, depths)
    }

    /// The rows of [`Self::residuals_and_depths`] at fixed band depths (those of the
    /// minima on a nearby line): their change with the line is, to first order, that
    /// of the minima themselves (envelope theorem), at one evaluation per ray instead
    /// of a search along the band — what the Jacobian columns need.
    fn residuals_at_depths(
        &self,
        e: &Eval,
        c: f64,
        joint: bool,
        depths: &[f64],
        buf: &mut Vec<f64>,
    ) -> DVector<f64> {
        let angles = self.residual_angles(&e.line, joint);
        DVector::from_iterator(
            angles.len(),
            angles.iter().zip(depths).enumerate().map(|(i, (&t, &d))| {
                let v = kernels::ray_margin_at_depth(&e.rays, t, e.line.radius(t), d, buf);
                let w = if joint && i == 0 {
                    FOOTPRINT_WEIGHT
                } else {
                    1.0
                };
                w * (v - c)
            }),
        )
    }

    /// The node-value columns of the contour-scope Jacobian of [`Self::residuals`]
    /// (rows at the fixed band depths `depths`), analytically to first order: the
    /// coefficients' derivatives from the line's factorization
    /// ([`Kernels::coefficient_jacobian`]), the integrals', the force balance's
    /// (`ā` in steady state, `ā̇` for a rate) and each row's
    /// ([`kernels::ray_margin_gradient`]), with `∂ρ̄/∂v_j` from the spline
    /// (`ContourLine::arc_basis_with`). The same derivatives as finite differences of
    /// the linearized evaluations (to their `O(h)`), at the cost of about two of them
    /// instead of `K`. `None` without a factorization.
    fn node_jacobian(
        &self,
        prob: Problem,
        e: &Eval,
        joint: bool,
        depths: &[f64],
        (t, ti): &(LsTangent, IntTangent),
        extra: Option<(f64, f64)>,
    ) -> Result<Option<DMatrix<f64>>, LineFailure> {
        let Some(f) = e.factor.as_deref() else {
            return Ok(None);
        };
        let k = e.line.arc_values().len();
        let unit = e.line.unit_second_derivatives();
        let basis_at = |angles: &[f64]| e.line.arc_basis_with(&unit, angles);
        let (da, db) = self
            .kernels
            .coefficient_jacobian(f, t, &basis_at(f.angles()), k)?;
        let dint = self
            .kernels
            .integral_jacobian(ti, &basis_at(ti.angles()), k, &da, &db);
        let (pe0, abar, sh) = (prob.pe0(), e.abar, &e.shape);
        // Per column: (δA, δB, δD) from the force balance.
        let dparams: Vec<[f64; 3]> = dint
            .iter()
            .map(|&[_, d_el, d_lift, d_ind]| match prob {
                Problem::Steady { .. } => {
                    let a3 = abar.powi(3);
                    let a4 = a3 * abar;
                    let den = 4.0 * a3 * sh.elastic + 5.0 * a4 * pe0 * sh.lift;
                    let dabar = -(a4 * d_el + a4 * abar * pe0 * d_lift) / den;
                    [pe0 * dabar, 0.0, -e.params.depth * dabar / abar]
                }
                Problem::Rate { .. } => {
                    let a4 = abar.powi(4);
                    let a5 = a4 * abar;
                    let drate = -(a4 * d_el + a5 * pe0 * d_lift + a5 * e.abar_dot * d_ind)
                        / (a5 * sh.indentation);
                    [0.0, abar * drate, 0.0]
                }
            })
            .collect();
        let mut angles = self.residual_angles(&e.line, joint);
        let mut depths = depths.to_vec();
        if let Some((theta, depth)) = extra {
            angles.push(theta);
            depths.push(depth);
        }
        let basis = basis_at(&angles);
        let (alpha, beta) = (&sh.alpha, &sh.beta);
        let n1 = alpha.len();
        let rows = angles.len();
        let mut gmat = DMatrix::zeros(rows, n1);
        let mut grads = Vec::with_capacity(rows);
        let mut g = Vec::new();
        for (i, (&th, &d)) in angles.iter().zip(&depths).enumerate() {
            let w = if joint && i == 0 {
                FOOTPRINT_WEIGHT
            } else {
                1.0
            };
            let gr = kernels::ray_margin_gradient(
                alpha,
                beta,
                e.params,
                th,
                e.line.radius(th),
                d,
                &mut g,
            );
            for n in 0..n1 {
                gmat[(i, n)] = w * g[n];
            }
            grads.push((w, gr));
        }
        // The coefficients enter the stress as A α + B β.
        let comb = &da * e.params.a + &db * e.params.b;
        let mut jm = gmat * comb;
        for (i, (w, gr)) in grads.iter().enumerate() {
            for j in 0..k {
                let [d_a, d_b, d_depth] = dparams[j];
                jm[(i, j)] += w
                    * (gr.d_rho * basis[i * k + j]
                        + gr.d_a * d_a
                        + gr.d_b * d_b
                        + gr.d_depth * d_depth);
            }
        }
        if jm.iter().any(|v| !v.is_finite()) {
            return Ok(None);
        }
        Ok(Some(jm))
    }

    /// Axis scope: the line leaves the footprint where the circle's margin turns
    /// negative (only the trailing edge binds, so nothing else fixes θ_d).
    fn axis_detach(&self, e: &Eval) -> f64 {
        let a = e.params.a;
        let c = ((1.0 + 2.0 * e.params.b) / a).clamp(0.05, 0.95);
        (-c).acos()
    }

    fn arc_residuals(&self, e: &Eval, c: f64, buf: &mut Vec<f64>) -> DVector<f64> {
        let bs = 2 * self.config.band_samples;
        let t = e.line.node_angles();
        let k = t.len() - 1;
        if self.config.edge_scope == EdgeScope::Axis {
            // Only the trailing edge binds: the arc recedes uniformly.
            let v = e.line.arc_values();
            let mut r = DVector::zeros(k);
            for j in 0..k - 1 {
                r[j] = v[j] - (1.0 - (1.0 - v[k - 1]) * ((j + 1) as f64 / k as f64).powi(2));
            }
            r[k - 1] = self.ray(e, PI, bs, buf) - c;
            return r;
        }
        self.residuals_and_depths(e, c, false, buf).0
    }

    /// Newton's method for a square system (Broyden updates), Gauss–Newton for a
    /// least-squares one (chord Jacobian, refreshed when progress is slow and to
    /// confirm convergence); analytic node columns where the line is factored (else
    /// finite differences), backtracking,
    /// on [`Self::residuals`]: for the free-arc values at the line's `θ_d`, or, when
    /// `joint`, for `θ_d` too.
    fn solve_arc(
        &self,
        prob: Problem,
        line: ContourLine,
        guess: Option<f64>,
        c: f64,
    ) -> Result<Solution, LineFailure> {
        if line.is_circle() {
            return Err(LineFailure::CircleStart);
        }
        let e = self.evaluate(prob, line, guess)?;
        self.newton(prob, e, 1, c, false, None)
    }

    /// Newton from the evaluated line `start` (`evals` evaluations spent on it),
    /// optionally with a Jacobian from a previous solve at a nearby point (e.g. the
    /// same line at another offset `c`, which shifts the residuals without changing
    /// their slopes). The Jacobian only steers the iteration: the result is accepted
    /// on its true residuals, so it is the same root to the tolerance either way.
    fn newton(
        &self,
        prob: Problem,
        start: Eval,
        mut evals: usize,
        c: f64,
        joint: bool,
        jac0: Option<(DMatrix<f64>, f64)>,
    ) -> Result<Solution, LineFailure> {
        let tol = self.config.tolerance;
        let stall = 3e-3f64.max(1e3 * tol);
        let mut buf = Vec::new();
        if start.line.is_circle() {
            return Err(LineFailure::CircleStart);
        }
        let td0 = start.line.detachment_angle();
        let mut e = start;
        let mut x = if joint {
            let mut v = vec![td0];
            v.extend_from_slice(e.line.arc_values());
            DVector::from_vec(v)
        } else {
            DVector::from_column_slice(e.line.arc_values())
        };
        let n = x.len();
        let (mut f, mut f_depths) = self.residuals_with_depths(&e, c, joint, &mut buf);
        // More margins than unknowns: Gauss–Newton on their squares; the residuals
        // then do not vanish and convergence is on the step.
        let rows = f.len();
        let square = rows == n;
        // (A least-squares iteration ends only on a small step from a Jacobian fresh at
        // the current line, below: a chord Jacobian's fixed point, where J_oldᵀ f = 0,
        // is not the least-squares minimum when the residual does not vanish, and
        // would make the answer depend on where the iteration started.)
        let converged = |f: &DVector<f64>, _step: Option<&DVector<f64>>| square && f.amax() <= tol;
        let (mut jac, mut moved) = match jac0.filter(|(j, _)| j.shape() == (rows, n)) {
            Some((j, m)) => (Some(j), m),
            None => (None, f64::INFINITY),
        };
        // The least-squares Jacobian's SVD, kept while the (chord) Jacobian is.
        let mut svd: Option<LsStep> = None;
        // The last accepted step with the current Jacobian.
        let mut chord_prev: Option<f64> = None;
        let mut fresh = false;
        let mut it = 0;
        let mut last_step: Option<DVector<f64>> = None;
        // Columns by full evaluations once the first-order ones failed to give a
        // descent direction (they are first order in the line's change only).
        let mut exact_columns = false;
        while !converged(&f, last_step.as_ref()) {
            it += 1;
            if it > 40 {
                if (square && f.amax() <= stall)
                    || (!square && last_step.as_ref().is_some_and(|s| s.amax() <= LS_STALL))
                {
                    break;
                }
                return Err(LineFailure::NotConverged {
                    max_residual: f.amax(),
                });
            }
            if jac.is_none() {
                let start = (&e, &x, &f, f_depths.as_deref());
                jac = Some(self.fresh_jacobian(
                    prob,
                    start,
                    (c, joint, !exact_columns),
                    &mut evals,
                    &mut buf,
                )?);
                svd = None;
                fresh = true;
                moved = 0.0;
                chord_prev = None;
            }
            let jm = jac.as_ref().expect("set above");
            let solved = if square {
                jm.clone().lu().solve(&(-&f))
            } else {
                svd.get_or_insert_with(|| LsStep::new(jm)).solve(&(-&f))
            };
            let step = match solved {
                Some(s) if s.iter().all(|v| v.is_finite()) => s,
                _ => {
                    if fresh {
                        return Err(LineFailure::SingularJacobian);
                    }
                    jac = None;
                    continue;
                }
            };
            if !square && step.amax() <= LS_STEP_TOLERANCE {
                // A Jacobian from within JACOBIAN_CURRENT of this line: its chord fixed
                // point is the minimum to ≈ the rate of Gauss–Newton (≈ 0.04 here)
                // times that distance, below the tolerance.
                if fresh || moved <= JACOBIAN_CURRENT {
                    break; // the Gauss–Newton step is below the line's resolution
                }
                jac = None; // confirm with a Jacobian at this line
                continue;
            }
            let f0 = f.norm();
            // Sufficient decrease (Armijo) of ‖f‖²: relative to the decrease the linear
            // model predicts (2λ‖J s‖² for a Gauss–Newton step), as a least-squares
            // residual does not vanish at the solution.
            let predicted = 2.0 * (jm * &step).norm_squared();
            let (lambda, accepted) = self.line_search(
                prob,
                (&e, &x, &step),
                (f0, predicted),
                (c, joint, square),
                &mut evals,
                &mut buf,
            );
            match accepted {
                Some((en, v, fnew, dnew)) => {
                    let dx = &v - &x;
                    let df = &fnew - &f;
                    let dxn = dx.norm_squared();
                    // Broyden's update for a square system; a least-squares one keeps
                    // its Jacobian (chord Gauss–Newton: with a small residual a fresh
                    // Jacobian converges in a few steps, a Broyden-updated one only
                    // linearly, at a ratio ≈ 0.6).
                    if square && dxn > 0.0 {
                        let jm = jac.as_mut().expect("set");
                        let u = (&df - &*jm * &dx) / dxn;
                        *jm += u * dx.transpose();
                    }
                    fresh = false;
                    moved += dx.amax();
                    e = en;
                    x = v;
                    // Slow progress: a fresh Jacobian. (A least-squares residual does
                    // not vanish: there a shortened step or steps that shrink slowly
                    // say the Jacobian is poor.)
                    let slow = if square {
                        fnew.norm() > 0.1 * f0
                    } else {
                        // (compared within one Jacobian only: the first step after a
                        // refresh corrects the previous one's bias and may be larger)
                        chord_prev.is_some_and(|p| dx.amax() > 0.3 * p)
                    };
                    chord_prev = Some(dx.amax());
                    if lambda < 1.0 || slow {
                        jac = None;
                    }
                    f = fnew;
                    f_depths = dnew;
                    last_step = Some(dx);
                }
                None => {
                    if fresh {
                        // A Gauss–Newton step that cannot decrease the residual from
                        // a fresh Jacobian: at the least-squares minimum if it is tiny.
                        if (square && f.amax() <= stall) || (!square && step.amax() <= LS_STALL) {
                            break;
                        }
                        if !exact_columns && e.factor.is_some() {
                            exact_columns = true;
                            jac = None;
                            continue;
                        }
                        if !square {
                            // Stalled on a non-smooth residual (the band minimum of a
                            // margin switching between depths): the line is returned
                            // as it is, and the callers' dense acceptance check, which
                            // is the definition, decides.
                            break;
                        }
                        return Err(LineFailure::LineSearch {
                            max_residual: f.amax(),
                            step: step.amax(),
                        });
                    }
                    jac = None;
                }
            }
        }
        Solution::converged(e, (it, evals), jac, moved, c, None)
    }

    /// A fresh Jacobian of the residuals at `(e, x)` (residuals `f` at band depths
    /// `depths`): the node columns analytically from the line's least-squares
    /// factorization where it has one and `(c, joint, analytic)` allows it (first
    /// order in the line's change, as the finite differences of the linearized
    /// evaluations were: one pass for all columns), θ_d, which moves the
    /// collocation, and the rest by differences.
    fn fresh_jacobian(
        &self,
        prob: Problem,
        (e, x, f, depths): (&Eval, &DVector<f64>, &DVector<f64>, Option<&[f64]>),
        (c, joint, analytic_allowed): (f64, bool, bool),
        evals: &mut usize,
        buf: &mut Vec<f64>,
    ) -> Result<DMatrix<f64>, LineFailure> {
        let (rows, n) = (f.len(), x.len());
        let td0 = e.line.detachment_angle();
        let mut jm = DMatrix::zeros(rows, n);
        // The node columns share the line's least-squares factorization.
        let tangent = e.factor.as_ref().filter(|_| analytic_allowed).map(|fa| {
            let ti = self
                .kernels
                .integral_tangent(&e.line, &e.shape.alpha, &e.shape.beta);
            (fa.tangent(), ti)
        });
        // Contour scope: each row at the band depth of its minimum on the base line
        // (envelope theorem), differenced against the same rows.
        let analytic = match (depths, &tangent) {
            (Some(d), Some(tg)) => self.node_jacobian(prob, e, joint, d, tg, None)?,
            _ => None,
        };
        let f_base = match (depths, &analytic) {
            (_, Some(_)) if !joint => f.clone(), // unused
            (Some(d), _) => self.residuals_at_depths(e, c, joint, d, buf),
            (None, _) => f.clone(),
        };
        for col in 0..n {
            if let Some(a) = &analytic {
                if !(joint && col == 0) {
                    jm.set_column(col, &a.column(col - joint as usize));
                    continue;
                }
            }
            let mut v = x.clone();
            let hstep = if joint && col == 0 { 1e-7 } else { -1e-7 };
            v[col] += hstep;
            let ej = self.evaluate_near(
                prob,
                e,
                tangent.as_ref(),
                newton_line(&v, joint, td0),
                Some(e.abar),
            )?;
            *evals += 1;
            let fj = match depths {
                Some(d) => self.residuals_at_depths(&ej, c, joint, d, buf),
                None => self.residuals(&ej, c, joint, buf),
            };
            for row in 0..rows {
                jm[(row, col)] = (fj[row] - f_base[row]) / hstep;
            }
        }
        Ok(jm)
    }

    /// The backtracking line search along `step` from `(e, x)`: the step length
    /// (1, ½, …, 12 halvings) and the first iterate with a sufficient decrease
    /// (Armijo) of ‖f‖² — relative to the decrease the linear model predicts
    /// (`predicted`, 2λ‖J s‖² for a Gauss–Newton step), as a least-squares residual
    /// does not vanish at the solution; for a square system ‖f‖ itself. `None` if no
    /// length decreased it.
    #[allow(clippy::type_complexity)]
    fn line_search(
        &self,
        prob: Problem,
        (e, x, step): (&Eval, &DVector<f64>, &DVector<f64>),
        (f0, predicted): (f64, f64),
        (c, joint, square): (f64, bool, bool),
        evals: &mut usize,
        buf: &mut Vec<f64>,
    ) -> (
        f64,
        Option<(Eval, DVector<f64>, DVector<f64>, Option<Vec<f64>>)>,
    ) {
        let tol = self.config.tolerance;
        let td0 = e.line.detachment_angle();
        let mut lambda = 1.0;
        for _ in 0..12 {
            let mut v = x + lambda * step;
            clamp_unknowns(&mut v, joint);
            if let Ok(en) = self.evaluate(prob, newton_line(&v, joint, td0), Some(e.abar)) {
                *evals += 1;
                let (fnew, dnew) = self.residuals_with_depths(&en, c, joint, buf);
                let enough = if square {
                    fnew.norm() < (1.0 - 1e-4 * lambda) * f0 || fnew.amax() <= tol
                } else {
                    fnew.norm_squared() <= f0 * f0 - 1e-4 * lambda * predicted
                };
                if enough {
                    return (lambda, Some((en, v, fnew, dnew)));
                }
            }
            lambda *= 0.5;
        }
        (lambda, None)
    }

    /// The offset-pinned Gauss–Newton solve (contour scope, θ_d an unknown): the
    /// least-squares line of the margins at offset `c` ([`Self::residuals`], joint),
    /// with `c` itself an unknown fixed by the dense check's margin at its angle number
    /// `pin` equalling [`OFFSET_GOAL`]. Each step is the least-squares step at fixed
    /// `c` plus the offset's own column, `δx = δx₀ + δc J⁺w` (`w` the rows' weights),
    /// with `δc` from the linearized pin `μ* + g·δx = OFFSET_GOAL`; its fixed point is
    /// `Jᵀf = 0` (the least-squares line at that `c`) and `μ* = OFFSET_GOAL`, so the
    /// answer is the offset at which the dense minimum reaches the goal, whatever the
    /// start. As in [`Self::newton`], it ends only on a small step from a Jacobian
    /// current at its line. `jac0`: a previous solve's `(rows + 1) × n` Jacobian (the
    /// pin's gradient last), to start with, never counted current.
    fn pinned(
        &self,
        prob: Problem,
        start: Eval,
        mut evals: usize,
        c0: f64,
        pin: usize,
        jac0: Option<&DMatrix<f64>>,
    ) -> Result<Solution, LineFailure> {
        let mut buf = Vec::new();
        if start.line.is_circle() || self.config.edge_scope != EdgeScope::Contour {
            return Err(LineFailure::PinNeedsFreeArc);
        }
        let line_of = |x: &DVector<f64>| ContourLine::new(x[0], &x.as_slice()[1..]);
        let mut e = start;
        let mut c = c0;
        let mut x = {
            let mut v = vec![e.line.detachment_angle()];
            v.extend_from_slice(e.line.arc_values());
            DVector::from_vec(v)
        };
        let n = x.len();
        let (mut f, mut depths) = self.residuals_and_depths(&e, c, true, &mut buf);
        let rows = f.len();
        let mut p = self.pin_margin(&e, pin, &mut buf);
        // ∂f/∂c = −w: the footprint row is weighted, the others not.
        let weights = DVector::from_fn(rows, |i, _| if i == 0 { FOOTPRINT_WEIGHT } else { 1.0 });
        let mut jac = jac0.filter(|j| j.shape() == (rows + 1, n)).cloned();
        // How far the line moved since the Jacobian was computed, and whether it was
        // computed here at all (a previous solve's is never current).
        let mut moved = 0.0;
        let mut stale = jac.is_some();
        let mut ls: Option<(LsStep, DVector<f64>)> = None;
        let mut chord_prev: Option<f64> = None;
        let mut it = 0;
        loop {
            it += 1;
            if it > 30 {
                return Err(LineFailure::PinNotConverged);
            }
            if jac.is_none() {
                let (jm, spent) = self.pinned_jacobian(prob, &e, c, &depths, (p.1, pin))?;
                evals += spent;
                jac = Some(jm);
                stale = false;
                moved = 0.0;
                ls = None;
                chord_prev = None;
            }
            let jm = jac.as_ref().expect("set above");
            let g = jm.row(rows).transpose();
            if ls.is_none() {
                let step = LsStep::new(&jm.rows(0, rows).into_owned());
                let u = step.solve(&weights).ok_or(LineFailure::PinSingular)?;
                ls = Some((step, u));
            }
            let (step, u) = ls.as_ref().expect("set above");
            let s0 = step.solve(&(-&f)).ok_or(LineFailure::PinSingular)?;
            let gu = g.dot(u);
            if gu.is_nan() || gu.abs() <= 1e-9 {
                return Err(LineFailure::PinIndependentOfOffset);
            }
            let dc = (OFFSET_GOAL - p.0 - g.dot(&s0)) / gu;
            let dx = &s0 + dc * u;
            if !(dx.iter().all(|v| v.is_finite()) && dc.is_finite()) {
                return Err(LineFailure::PinNonFinite);
            }
            let current = !stale && moved <= JACOBIAN_CURRENT;
            // (The pinned margin moves by up to ~10 per unit step in ρ̄: a step below
            // the tolerance is still taken while it misses the goal.)
            let pinned_ok = (p.0 - OFFSET_GOAL).abs() <= 0.25 * PIN_TOLERANCE;
            if dx.amax() <= LS_STEP_TOLERANCE && dc.abs() <= LS_STEP_TOLERANCE && pinned_ok {
                if current {
                    break;
                }
                jac = None; // confirm with a Jacobian at this line
                continue;
            }
            // A chord Jacobian's fixed point lies ≈ 0.005–0.05 of the distance moved
            // since it was computed (more for a previous solve's) from the least-squares
            // line: steps below that fraction only approach the wrong point. The step in
            // hand is still taken first (it costs one evaluation, and the Jacobian is
            // then computed nearer the answer: within `JACOBIAN_CURRENT` of it for a warm
            // rate 0.5 % from its hint, which saves the confirming Jacobian).
            let refresh_after = !current && dx.amax() < 0.05 * moved;
            // Full steps (halved only where the line cannot be evaluated): from a
            // nearby start the iteration contracts at Gauss–Newton's rate.
            let mut lambda = 1.0;
            let mut accepted = None;
            for _ in 0..6 {
                let mut v = &x + lambda * &dx;
                v[0] = v[0].clamp(0.05, PI - 1e-3);
                for y in v.iter_mut().skip(1) {
                    *y = y.clamp(NODE_FLOOR, NODE_CAP);
                }
                if let Ok(en) = self.evaluate(prob, line_of(&v), Some(e.abar)) {
                    evals += 1;
                    accepted = Some((en, v));
                    break;
                }
                lambda *= 0.5;
            }
            let Some((en, v)) = accepted else {
                return Err(LineFailure::PinStepLeftLines);
            };
            let taken = (&v - &x).amax();
            moved += taken;
            let slow = chord_prev.is_some_and(|q| taken > 0.3 * q);
            chord_prev = Some(taken);
            if lambda < 1.0 || slow || refresh_after {
                jac = None;
            }
            e = en;
            x = v;
            c += lambda * dc;
            (f, depths) = self.residuals_and_depths(&e, c, true, &mut buf);
            p = self.pin_margin(&e, pin, &mut buf);
        }
        Solution::converged(e, (it, evals), jac, moved, c, Some(pin))
    }

    /// The Jacobian of [`Self::pinned`] at `e`: the residual rows at their band depths
    /// `depths`, then the pinned margin's row (at its depth `pin.0`, angle number
    /// `pin.1`); the node columns analytically ([`Self::node_jacobian`]), θ_d's by a
    /// difference (it moves the collocation and the dense angles). Returns the
    /// evaluations spent.
    fn pinned_jacobian(
        &self,
        prob: Problem,
        e: &Eval,
        c: f64,
        depths: &[f64],
        (pin_depth, pin): (f64, usize),
    ) -> Result<(DMatrix<f64>, usize), LineFailure> {
        let mut buf = Vec::new();
        let factor = e
            .factor
            .as_ref()
            .ok_or(LineFailure::PinNoAnalyticJacobian)?;
        let tangent = (
            factor.tangent(),
            self.kernels
                .integral_tangent(&e.line, &e.shape.alpha, &e.shape.beta),
        );
        let pin_angle = |l: &ContourLine| self.dense_angle(l, pin);
        let theta = pin_angle(&e.line);
        let nodes = self
            .node_jacobian(prob, e, true, depths, &tangent, Some((theta, pin_depth)))?
            .ok_or(LineFailure::PinNoAnalyticJacobian)?;
        let rows = depths.len();
        let k = e.line.arc_values().len();
        let mut jm = DMatrix::zeros(rows + 1, k + 1);
        jm.view_mut((0, 1), (rows + 1, k)).copy_from(&nodes);
        let at = |ev: &Eval, buf: &mut Vec<f64>| {
            let mut r = self.residuals_at_depths(ev, c, true, depths, buf);
            let t = pin_angle(&ev.line);
            let v = kernels::ray_margin_at_depth(&ev.rays, t, ev.line.radius(t), pin_depth, buf);
            r = r.push(v);
            r
        };
        let base = at(e, &mut buf);
        let h = 1e-7;
        let moved = ContourLine::new(e.line.detachment_angle() + h, e.line.arc_values());
        let ej = self.evaluate_near(prob, e, Some(&tangent), moved, Some(e.abar))?;
        let col = (at(&ej, &mut buf) - base) / h;
        jm.set_column(0, &col);
        if jm.iter().any(|v| !v.is_finite()) {
            return Err(LineFailure::PinNonFinite);
        }
        Ok((jm, 1))
    }

    /// The dense margin of a candidate, with leaving the footprint counted as a
    /// violation; the check itself is stored in the candidate for [`Self::check`].
    fn dense_of(&self, s: &mut Solution) -> f64 {
        let (mut m, _) = self.dense_pair(s);
        let e = &s.eval;
        let rmax = e.line.max_arc_radius();
        if rmax > 1.0 {
            // Outside the footprint counts as a violation.
            m = m.min(-(rmax - 1.0) * 1e3);
        }
        m
    }

    /// Smallest band margin on the footprint arc `[0, θ_d]` (`m` samples per degree
    /// band of 3°, the best refined): ≥ 0 iff the footprint satisfies the criterion.
    fn footprint_min(&self, e: &Eval, buf: &mut Vec<f64>) -> f64 {
        let bs = 2 * self.config.band_samples;
        let td = e.line.detachment_angle();
        if self.config.edge_scope == EdgeScope::Axis {
            return self.ray(e, 0.0, bs, buf);
        }
        let n = ((td / (PI / 180.0)).ceil() as usize).max(4);
        let step = td / n as f64;
        let angles: Vec<f64> = (0..=n).map(|i| step * i as f64).collect();
        let rhos: Vec<f64> = angles.iter().map(|&t| e.line.radius(t)).collect();
        let mut best = (0.0, f64::INFINITY);
        for (&t, &(v, _)) in angles.iter().zip(&kernels::ray_margins(
            &e.rays, &angles, &rhos, bs, true, buf,
        )) {
            if v < best.1 {
                best = (t, v);
            }
        }
        let (a, b) = ((best.0 - step).max(0.0), (best.0 + step).min(td));
        let mut local = Vec::new();
        let (_, v) = brent_min(|t| self.ray(e, t, bs, &mut local), a, b, 1e-9, 40);
        best.1.min(v)
    }

    /// The built-in steady state nearest to `pe0` ([`hints::STEADY_HINTS`]), as a
    /// hint: only for the default configuration, whose lines and dense-check angles
    /// they are. A hint only starts the solve; the answer is the same without it.
    fn builtin_steady_hint(&self, pe0: f64) -> Option<FreeState> {
        if self.config != FreeConfig::default() {
            return None;
        }
        let &(p, abar, detach, arc, offset, pin) = hints::STEADY_HINTS
            .iter()
            .min_by(|a, b| (a.0 - pe0).abs().total_cmp(&(b.0 - pe0).abs()))?;
        let mut h = self.circle_state(abar, p);
        h.abar_dot = 0.0;
        h.line = ContourLine::new(detach, &arc);
        h.offset = offset;
        h.pin = Some(pin);
        Some(h)
    }

    /// A state's pinned offset, for a warm start from it.
    fn offset_hint(h: &FreeState) -> Option<(f64, usize)> {
        h.pin.map(|p| (h.offset, p))
    }

    /// [`Self::pinned`] until the dense minimum is the pinned one: where the dense
    /// check finds a lower angle, the offset is pinned there (the offset that lifts
    /// every angle to the goal is the largest of the angles' own, so this only
    /// raises it). Accepted with a non-negative offset and an admissible footprint;
    /// otherwise an error, and the caller solves without the pin.
    fn pinned_line(
        &self,
        prob: Problem,
        start: Eval,
        evals: usize,
        c0: f64,
        pin: usize,
        jac0: Option<&DMatrix<f64>>,
    ) -> Result<Solution, LineFailure> {
        let mut buf = Vec::new();
        let mut s = self.pinned(prob, start, evals, c0, pin, jac0)?;
        let (mut iters, mut evals) = (0, 0);
        for _ in 0..4 {
            iters += s.iterations;
            evals += s.evaluations;
            if s.offset < 0.0 {
                return Err(LineFailure::PinNegativeOffset { offset: s.offset });
            }
            let (m, t, at) = self.dense_scan(&s.eval.line, &s.eval.rays);
            let rmax = s.eval.line.max_arc_radius();
            let m_in = if rmax > 1.0 {
                m.min(-(rmax - 1.0) * 1e3)
            } else {
                m
            };
            s.dense = Some((m, t));
            if m_in >= OFFSET_GOAL - PIN_TOLERANCE {
                if self.footprint_min(&s.eval, &mut buf) < -OFFSET_TARGET {
                    return Err(LineFailure::PinFootprint);
                }
                s.iterations = iters;
                s.evaluations = evals;
                return Ok(s);
            }
            if rmax > 1.0 || Some(at) == s.pin {
                return Err(LineFailure::PinDidNotLift {
                    margin: m,
                    angle: at,
                    pinned: s.pin,
                });
            }
            let jac = s.jac.take();
            s = self.pinned(prob, s.eval, 0, s.offset, at, jac.as_ref())?;
        }
        Err(LineFailure::PinKeptMoving)
    }

    /// The largest-area admissible line (MODEL.md §10). At a fixed detachment angle
    /// the free arc recedes exactly as far as the criterion demands
    /// ([`Self::solve_arc`]); the area grows with `θ_d` until the footprint itself
    /// violates the criterion, so the solution leaves the footprint at the largest
    /// `θ_d` whose footprint margin is non-negative (a bracketed secant on that
    /// margin). The offset `c` then lifts the arc's margins between nodes (where the
    /// series rings near the slope jump at `θ_d`) to pass the dense check.
    fn solve_line(
        &self,
        prob: Problem,
        start: ContourLine,
        guess: Option<f64>,
        jac_hint: Option<&DMatrix<f64>>,
        offset_hint: Option<(f64, usize)>,
        start_evaluation: Option<&LineEvaluation>,
    ) -> Result<Solution, LineFailure> {
        let mut buf = Vec::new();
        // The start line at this problem: from its kept evaluation where the hint has
        // one (the same bits), else evaluated.
        let evaluate_start = |line: ContourLine, guess: Option<f64>| match start_evaluation {
            Some(LineEvaluation(kept)) => {
                let (shape, factor) = &**kept;
                self.balance(prob, line, shape.clone(), Some(factor.clone()), guess)
                    .map(|e| (e, 0))
            }
            None => self.evaluate(prob, line, guess).map(|e| (e, 1)),
        };
        // A nearby state's pinned offset: the same pin from its offset and line first
        // (one Gauss–Newton phase instead of the offset-free solve and the offset's).
        if let Some((c0, pin)) = offset_hint.filter(|&(c0, _)| c0 > 0.0) {
            if !start.is_circle() {
                if let Ok(s) = evaluate_start(start.clone(), guess)
                    .and_then(|(e, n)| self.pinned_line(prob, e, n, c0, pin, jac_hint))
                {
                    return Ok(s);
                }
            }
        }
        let line = start;
        let abar = guess;
        let (mut iters, mut evals) = (0usize, 0usize);
        // Fast path: θ_d and the arc together (the footprint margin vanishing at θ_d),
        // accepted when the footprint is admissible everywhere before θ_d.
        let first = if line.is_circle() {
            Err(LineFailure::CircleStart)
        } else {
            evaluate_start(line.clone(), abar).and_then(|(e, n)| {
                // A neighbour's Jacobian: stale in the problem, so never "current".
                let j0 = jac_hint.map(|j| (j.clone(), f64::INFINITY));
                self.newton(prob, e, n, 0.0, true, j0)
            })
        };
        if let Ok(s) = first {
            iters += s.iterations;
            evals += s.evaluations;
            let fp = self.footprint_min(&s.eval, &mut buf);
            let mut s = s;
            let dense = self.dense_of(&mut s);
            // (The pinned offset is the contour scope's; the axis scope keeps the
            // secant's rule, an offset only where the dense minimum is negative.)
            let no_offset_above = if self.config.edge_scope == EdgeScope::Contour {
                OFFSET_GOAL - PIN_TOLERANCE
            } else {
                -OFFSET_TARGET
            };
            if fp >= -OFFSET_TARGET && dense >= no_offset_above {
                // The offset-free line already meets the goal: no offset.
                s.iterations = iters;
                s.evaluations = evals;
                return Ok(s);
            }
            // The offset at which the dense minimum reaches the goal, pinned at the
            // offset-free line's lowest angle (moved to a lower one if the minimum moves
            // there); the offset also lifts the footprint, whose margin at θ_d follows it.
            let (_, _, pin) = self.dense_scan(&s.eval.line, &s.eval.rays);
            let c0 = OFFSET_GOAL - dense.min(fp).min(0.0);
            if let Ok(mut sp) = self.pinned_line(prob, s.eval.clone(), 0, c0, pin, None) {
                sp.iterations += iters;
                sp.evaluations += evals;
                return Ok(sp);
            }
            if fp >= -OFFSET_TARGET {
                let counts = (&mut iters, &mut evals);
                if let Some(sc) = self.offset_secant(prob, s, dense.min(fp), counts, &mut buf) {
                    return Ok(sc);
                }
            }
        }
        self.detachment_passes(prob, line, abar, (iters, evals))
    }

    /// Lifts the arc between its nodes by an offset, θ_d still free: a secant on the
    /// dense minimum m(c) towards [`OFFSET_GOAL`] (the minimum follows the offset at a
    /// rate that varies, about ½ to 1), from the offset-free solution `s` whose
    /// minimum (dense or footprint) is `m0`. Accepted where the minimum falls in
    /// `[−OFFSET_TARGET, OFFSET_SLACK]`; the counts accumulate every round's.
    fn offset_secant(
        &self,
        prob: Problem,
        s: Solution,
        m0: f64,
        (iters, evals): (&mut usize, &mut usize),
        buf: &mut Vec<f64>,
    ) -> Option<Solution> {
        let (mut c_prev, mut m_prev) = (0.0, m0);
        let mut cj = (OFFSET_GOAL - m_prev).max(0.0);
        let mut cur = s;
        for _round in 0..40 {
            // From the previous round's line and Jacobian: only the offset moved.
            let jac0 = cur.jac.take().map(|j| (j, cur.jac_moved));
            let Ok(mut sc) = self.newton(prob, cur.eval.clone(), 0, cj, true, jac0) else {
                break;
            };
            *iters += sc.iterations;
            *evals += sc.evaluations;
            let d = self.dense_of(&mut sc);
            let fp = self.footprint_min(&sc.eval, buf);
            let m = d.min(fp);
            cur = sc;
            if (-OFFSET_TARGET..=OFFSET_SLACK).contains(&m) {
                cur.iterations = *iters;
                cur.evaluations = *evals;
                return Some(cur);
            }
            let slope = (m - m_prev) / (cj - c_prev);
            let slope = if slope.is_finite() && (0.1..=10.0).contains(&slope) {
                slope
            } else {
                1.0
            };
            (c_prev, m_prev) = (cj, m);
            cj = (cj + (OFFSET_GOAL - m) / slope).max(0.0);
        }
        None
    }

    /// The largest `θ_d` whose footprint is admissible, by a bracketed secant
    /// (Illinois) on the footprint margin of the arc solved at each `θ_d`
    /// ([`Self::solve_arc`]) from `line`, at an offset raised (up to four passes)
    /// until the arc passes the dense check. `counts`: iterations and evaluations
    /// spent before.
    fn detachment_passes(
        &self,
        prob: Problem,
        mut line: ContourLine,
        mut abar: Option<f64>,
        (mut iters, mut evals): (usize, usize),
    ) -> Result<Solution, LineFailure> {
        let mut buf = Vec::new();
        let dtol = self.config.detach_tolerance;
        let mut c = 0.0;
        let mut sol: Option<Solution> = None;
        for _pass in 0..4 {
            // φ(θ_d) = footprint margin of the arc solved at θ_d.
            let mut phi = |td: f64,
                           from: &ContourLine,
                           abar: Option<f64>|
             -> Result<(f64, Solution), LineFailure> {
                let l = ContourLine::new(td, from.arc_values());
                let s = self.solve_arc(prob, l, abar, c)?;
                let f = self.footprint_min(&s.eval, &mut buf);
                Ok((f, s))
            };
            let td0 = line.detachment_angle();
            let (f0, s0) = phi(td0, &line, abar)?;
            iters += s0.iterations;
            evals += s0.evaluations;
            // Bracket: step towards the sign change.
            let dir = if f0 > 0.0 { 1.0 } else { -1.0 };
            let mut step = 0.5f64.to_radians();
            let (mut ta, mut fa, mut sa) = (td0, f0, s0);
            let mut bracket = None;
            for _ in 0..60 {
                let tb = (ta + dir * step).clamp(0.05, PI - 1e-3);
                if tb == ta {
                    break;
                }
                let (fb, sb) = phi(tb, &sa.eval.line, Some(sa.eval.abar))?;
                iters += sb.iterations;
                evals += sb.evaluations;
                if (fb > 0.0) != (fa > 0.0) {
                    bracket = Some(((ta, fa, sa.clone()), (tb, fb, sb)));
                    break;
                }
                ta = tb;
                fa = fb;
                sa = sb;
                step *= 1.5;
            }
            let ((mut t1, mut f1, mut s1), (mut t2, mut f2, mut s2)) =
                bracket.ok_or(LineFailure::NoDetachmentBracket)?;
            // Illinois on the bracket; the admissible end (f ≥ 0) is kept.
            let (mut side, mut it) = (0i32, 0);
            while (t1 - t2).abs() > dtol && it < 60 {
                it += 1;
                let t = (t1 * f2 - t2 * f1) / (f2 - f1);
                let t = if t.is_finite() && (t - t1) * (t - t2) < 0.0 {
                    t
                } else {
                    0.5 * (t1 + t2)
                };
                let from = if (t - t1).abs() < (t - t2).abs() {
                    &s1
                } else {
                    &s2
                };
                let (ft, st) = phi(t, &from.eval.line, Some(from.eval.abar))?;
                iters += st.iterations;
                evals += st.evaluations;
                if (ft > 0.0) == (f1 > 0.0) {
                    t1 = t;
                    f1 = ft;
                    s1 = st;
                    if side == 1 {
                        f2 *= 0.5;
                    }
                    side = 1;
                } else {
                    t2 = t;
                    f2 = ft;
                    s2 = st;
                    if side == -1 {
                        f1 *= 0.5;
                    }
                    side = -1;
                }
                if ft.abs() < 1e-12 {
                    break;
                }
            }
            let mut s = if f1 >= f2 { s1 } else { s2 };
            // Dense check of the free arc between the nodes: offset c to pass it.
            let dense = self.dense_of(&mut s);
            line = s.eval.line.clone();
            abar = Some(s.eval.abar);
            let fp = self.footprint_min(&s.eval, &mut buf);
            let deficit = (fp.min(0.0) - dense.min(0.0)).max(0.0);
            sol = Some(s);
            if dense >= -OFFSET_TARGET || deficit <= 0.0 {
                break;
            }
            c += 1.1 * deficit;
        }
        let mut s = sol.expect("at least one pass");
        s.iterations = iters;
        s.evaluations = evals;
        Ok(s)
    }

    /// Continuation in `λ` (Pe0 or ā) from `l0` (line `start`) to `l1`.
    fn continuation<F: Fn(f64) -> Problem>(
        &self,
        prob_at: F,
        l0: f64,
        l1: f64,
        start: ContourLine,
        abar: f64,
        mode: Mode,
    ) -> Result<FreeState, LineFailure> {
        let mut cur = self.solve_line(prob_at(l0), start, Some(abar), None, None, None)?;
        let mut lc = l0;
        let mut prev: Option<(f64, ContourLine)> = None;
        let span = (l1 - l0).abs();
        let mut step = (0.08 * l0.abs().max(1.0)).min(span).max(1e-12);
        let dir = (l1 - l0).signum();
        let (mut iters, mut evals) = (cur.iterations, cur.evaluations);
        for _ in 0..400 {
            let remaining = (l1 - lc).abs();
            if remaining <= 1e-14 * l1.abs().max(1.0) {
                cur.iterations = iters;
                cur.evaluations = evals;
                return self.accept(prob_at(l1), cur, mode);
            }
            let h = step.min(remaining);
            let l = if h == remaining { l1 } else { lc + dir * h };
            // (the first step starts from the current line itself, whose evaluation is
            // at hand)
            let (line, kept) = match &prev {
                Some((lp, pl)) => (extrapolate(pl, *lp, &cur.eval.line, lc, l), None),
                None => (cur.eval.line.clone(), cur.eval.kept()),
            };
            // A step is taken only if its line passes the acceptance check: a zig-zag
            // line of node collocation (MODEL.md §10 pitfall) fails it, and a smaller
            // step then follows the smooth branch.
            let hint = cur.pin.map(|p| (cur.offset, p));
            let res = self
                .solve_line(
                    prob_at(l),
                    line,
                    Some(cur.eval.abar),
                    cur.jac.as_ref(),
                    hint,
                    kept.as_ref(),
                )
                .and_then(|mut s| self.check(&mut s).map(|_| s));
            match res {
                Ok(s) => {
                    iters += s.iterations;
                    evals += s.evaluations;
                    let fast = s.iterations <= 12;
                    prev = Some((lc, cur.eval.line.clone()));
                    cur = s;
                    lc = l;
                    if fast {
                        step *= 1.5;
                    }
                }
                Err(e) => {
                    step *= 0.35;
                    if step < 1e-6 * span.max(1e-3) {
                        return Err(e);
                    }
                }
            }
        }
        Err(LineFailure::ContinuationTooLong)
    }

    fn state_of(
        &self,
        prob: Problem,
        e: &Eval,
        iterations: usize,
        evaluations: usize,
        derived: bool,
    ) -> FreeState {
        let pe0 = prob.pe0();
        let dissipation = if derived {
            self.kernels.dissipation(&e.line, &e.shape.alpha)
        } else {
            f64::NAN
        };
        let area_ratio = e.abar * e.abar * e.shape.area / PI;
        let friction = (8.0 / (3.0 * PI)).sqrt()
            * area_ratio
            * (dissipation.max(0.0) * pe0).sqrt()
            * e.abar.powf(2.5);
        FreeState {
            pe0,
            abar: e.abar,
            abar_dot: e.abar_dot,
            friction_ratio: friction,
            dissipation_integral: dissipation,
            area_ratio,
            lift: e.abar.powi(5) * pe0 * e.shape.lift,
            elastic_load: e.abar.powi(4) * e.shape.elastic,
            front_radius_bar: e.abar * e.line.radius(0.0),
            rear_radius_bar: e.abar * e.line.radius(PI),
            detachment_angle: e.line.detachment_angle(),
            line: e.line.clone(),
            alpha: e.shape.alpha.clone(),
            beta: e.shape.beta.clone(),
            offset: 0.0,
            dense_margin: f64::NAN,
            iterations,
            evaluations,
            jacobian: None,
            pin: None,
            line_evaluation: e.kept(),
        }
    }

    /// The dense check of a candidate, computed once and kept in it.
    fn dense_pair(&self, s: &mut Solution) -> (f64, f64) {
        if let Some(d) = s.dense {
            return d;
        }
        let e = &s.eval;
        let d = self.dense_margin_of(&e.line, &e.shape.alpha, &e.shape.beta, e.params);
        s.dense = Some(d);
        d
    }

    /// Final state with the whole-contour acceptance check (without the quantities
    /// that only the dissipation integral gives — friction, `I`: NaN — when
    /// `mode.derived` is false).
    fn accept(&self, prob: Problem, mut s: Solution, mode: Mode) -> Result<FreeState, LineFailure> {
        let m = self.check(&mut s)?;
        let mut st = self.state_of(prob, &s.eval, s.iterations, s.evaluations, mode.derived);
        st.dense_margin = m;
        st.offset = s.offset;
        st.jacobian = s.jac.map(Arc::new);
        st.pin = s.pin;
        Ok(st)
    }

    /// The whole-contour acceptance check of a candidate (MODEL.md §10): admissible
    /// on the dense set of angles, not visibly slack, inside the footprint. Returns
    /// the dense margin. Continuation steps only need this, not the derived state
    /// (whose dissipation integral costs as much as a few line evaluations).
    fn check(&self, s: &mut Solution) -> Result<f64, LineFailure> {
        let (m, t) = self.dense_pair(s);
        if s.offset > MAX_OFFSET {
            return Err(LineFailure::OffsetTooLarge { offset: s.offset });
        }
        if !s.eval.line.is_circle() && m > MAX_SLACK {
            // Admissible but with a large margin everywhere: not the largest-area line
            // (a stalled offset iteration); the callers fall back to continuation.
            return Err(LineFailure::Slack { margin: m });
        }
        if m.is_nan() || m < -self.config.check_tolerance {
            return Err(LineFailure::ViolatesCriterion {
                margin: m,
                theta: t,
            });
        }
        let rmax = s.eval.line.max_arc_radius();
        if rmax > 1.0 + 1e-9 {
            return Err(LineFailure::LeavesFootprint { rho: rmax });
        }
        Ok(m)
    }
}

/// The Gauss–Newton step's least-squares solve with a (chord) Jacobian, factored once
/// for all the steps that reuse it: Householder QR, or the SVD (singular values below
/// 1e-13 dropped) where `R`'s diagonal spans more than 1e10 (a nearly rank-deficient
/// Jacobian). The QR is a few times cheaper than the SVD at this size (≈ 49 × 17).
enum LsStep {
    Qr(
        nalgebra::linalg::QR<f64, nalgebra::Dyn, nalgebra::Dyn>,
        DMatrix<f64>,
    ),
    Svd(nalgebra::linalg::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>),
}

impl LsStep {
    fn new(j: &DMatrix<f64>) -> Self {
        let qr = j.clone().qr();
        let r = qr.r();
        let d = r.diagonal().abs();
        let (lo, hi) = (d.min(), d.max());
        if hi > 0.0 && lo > 1e-10 * hi && j.nrows() >= j.ncols() {
            LsStep::Qr(qr, r)
        } else {
            LsStep::Svd(j.clone().svd(true, true))
        }
    }

    fn solve(&self, rhs: &DVector<f64>) -> Option<DVector<f64>> {
        match self {
            LsStep::Qr(qr, r) => {
                let mut b = rhs.clone();
                qr.q_tr_mul(&mut b);
                r.solve_upper_triangular(&b.rows(0, r.ncols()).into_owned())
            }
            LsStep::Svd(svd) => svd.solve(rhs, 1e-13).ok(),
        }
    }
}
/// The line of Gauss–Newton's unknowns `x`: `(θ_d, arc values)` when `joint`, else
/// the arc values at the detachment angle `td0`.
fn newton_line(x: &DVector<f64>, joint: bool, td0: f64) -> ContourLine {
    if joint {
        ContourLine::new(x[0], &x.as_slice()[1..])
    } else {
        ContourLine::new(td0, x.as_slice())
    }
}

/// Gauss–Newton's unknowns kept in range: θ_d in `[0.05, π − 1e-3]`, the arc values
/// in `[NODE_FLOOR, NODE_CAP]`.
fn clamp_unknowns(v: &mut DVector<f64>, joint: bool) {
    for (i, y) in v.iter_mut().enumerate() {
        *y = if joint && i == 0 {
            y.clamp(0.05, PI - 1e-3)
        } else {
            y.clamp(NODE_FLOOR, NODE_CAP)
        };
    }
}

/// Secant predictor of a line at `l` from lines at `l0` and `l1`.
fn extrapolate(a: &ContourLine, l0: f64, b: &ContourLine, l1: f64, l: f64) -> ContourLine {
    if a.is_circle() || b.is_circle() || a.arc_values().len() != b.arc_values().len() {
        return b.clone();
    }
    let r = (l - l1) / (l1 - l0);
    let td = (b.detachment_angle() + r * (b.detachment_angle() - a.detachment_angle()))
        .clamp(0.02, PI - 1e-3);
    let arc: Vec<f64> = b
        .arc_values()
        .iter()
        .zip(a.arc_values())
        .map(|(&y1, &y0)| (y1 + r * (y1 - y0)).clamp(NODE_FLOOR, NODE_CAP))
        .collect();
    ContourLine::new(td, &arc)
}

fn check_pe0(pe0: f64) -> Result<(), FreeError> {
    if pe0.is_finite() && (0.0..=100.0).contains(&pe0) {
        Ok(())
    } else {
        Err(FreeError::InvalidPeclet { pe0 })
    }
}

/// Steady radius from `ā⁴E + ā⁵ c = π/2`, `c = Pe0 L` (safeguarded Newton).
fn steady_radius(e: f64, c: f64, guess: f64) -> Option<f64> {
    let f = |a: f64| a.powi(4) * e + a.powi(5) * c - FRAC_PI_2;
    let df = |a: f64| 4.0 * a.powi(3) * e + 5.0 * a.powi(4) * c;
    let (mut lo, mut hi) = (0.0, (FRAC_PI_2 / e).powf(0.25) * 1.5);
    if e.is_nan() || e <= 0.0 || f(hi) < 0.0 {
        return None;
    }
    let mut x = guess.clamp(1e-3, hi);
    for _ in 0..100 {
        let fx = f(x);
        if fx > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let mut xn = x - fx / df(x);
        if !(xn > lo && xn < hi && xn.is_finite()) {
            xn = 0.5 * (lo + hi);
        }
        if (xn - x).abs() <= 1e-15 * x + 1e-300 || hi - lo < 1e-15 {
            return Some(xn);
        }
        x = xn;
    }
    None
}
