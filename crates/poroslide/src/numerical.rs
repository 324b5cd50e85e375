//! Steady and instantaneous-rate solvers of the non-circular contact model.
//!
//! MODEL.md §7: for a contact line with rear semi-axis `ζ` (see
//! [`crate::shape`]) the pore pressure is `p̄ = ā³[Pe0 g_adv + ā̇ g_ind]`, the
//! contact stress `σ̄ = p̄ + ā²(1 − r̄²)` (P22) and the force balance (P24)
//! `ā³Pe0 L(ζ) + ā³ā̇ K(ζ) + ā² E(ζ) = π/(2ā²)`. The solution is the largest
//! `ζ ∈ (0, 1]` for which the edge criterion (§7 item 3) holds:
//! `σ̄(ρ̄(θ) − d, θ) ≥ 0` for `0 < d ≤ w̄/ā` on the whole contour (or on the
//! axis only).
//!
//! All quantities are reduced (MODEL.md §4): `ā = a/a0`, `t̄ = t/τ`,
//! `ā̇ = dā/dt̄`, lengths in the shape in units of `a`, forces in units of
//! `2F/π` (applied load `π/2`).
//!
//! ## Admissibility margin
//! Along each ray the reduced stress `m = σ̄/ā² = āPe0 g_adv + āā̇ g_ind + (1 − r̄²)`
//! is a polynomial in `r̄`. On the front half it vanishes *on* the contour, so the
//! plain minimum of `m` over the band would be `≤ 0` for every `ζ`. The margin
//! used for the root solve is therefore the depth-normalized stress
//! `M(ζ) = min_{θ, 0<d≤w̄/ā} m(ρ̄ − d, θ)/d`, which has the same sign as `m`
//! (so the same admissible set) and tends to the inward stress gradient as
//! `d → 0`. The contour value of `m` is taken as its exact value `1 − ρ̄²`
//! (the least-squares residual on the contour is discarded).

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

use std::f64::consts::{FRAC_PI_2, PI};
use std::str::FromStr;
use std::sync::{Arc, OnceLock};

use serde::{Deserialize, Serialize};

use crate::shape::{area_exact, contact_radius, elastic_integral_exact, ContactShape, ShapeSolver};

/// Where the edge criterion (MODEL.md §7 item 3) is checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EdgeScope {
    /// Whole contact line `θ ∈ [0, π]` (default; MODEL.md's reading).
    #[default]
    Contour,
    /// Sliding axis only: `θ = 0` and `θ = π`.
    Axis,
}

impl FromStr for EdgeScope {
    type Err = SolverError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "contour" => Ok(Self::Contour),
            "axis" => Ok(Self::Axis),
            _ => Err(SolverError::UnknownEdgeScope {
                given: s.to_string(),
            }),
        }
    }
}

/// Errors of the numerical model. Every variant carries the offending numbers (an
/// `Option` where a number is not defined, never NaN).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SolverError {
    /// A configuration option is out of range.
    #[error("invalid config option `{option}` = {value}: expected {expected}")]
    InvalidConfig {
        /// Option name.
        option: &'static str,
        /// Offending value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// An edge scope other than `contour` or `axis`.
    #[error("unknown edge scope \"{given}\": expected \"contour\" or \"axis\"")]
    UnknownEdgeScope {
        /// What was given.
        given: String,
    },
    /// `Pe0` negative, non-finite or above 100 (outside the model's validated range).
    #[error("invalid Péclet number Pe0 = {pe0}: expected finite 0 ≤ Pe0 ≤ 100")]
    InvalidPeclet {
        /// Offending Péclet number.
        pe0: f64,
    },
    /// Reduced radius `ā` not finite or not in `(0, 10]`.
    #[error("invalid reduced contact radius ā = {abar}: expected finite 0 < ā ≤ 10")]
    InvalidRadius {
        /// Offending radius.
        abar: f64,
    },
    /// Shape parameter `ζ` not in `(0, 1]`.
    #[error("invalid shape parameter ζ = {zeta}: expected 0 < ζ ≤ 1")]
    InvalidZeta {
        /// Offending ζ.
        zeta: f64,
    },
    /// No `ζ ∈ [ζ_min, 1]` satisfies the edge criterion.
    #[error("no admissible contact shape for Pe0 = {pe0}, {} down to ζ_min = {zeta_min}", radius_text(*abar))]
    NoAdmissibleShape {
        /// Péclet number.
        pe0: f64,
        /// Reduced radius; `None` in steady state, where it is an unknown.
        abar: Option<f64>,
        /// Smallest ζ that was tried.
        zeta_min: f64,
    },
    /// The collocation least-squares problem is rank deficient or non-finite.
    #[error("least-squares series solve failed for ζ = {zeta}")]
    LeastSquaresFailed {
        /// ζ of the failing shape.
        zeta: f64,
    },
    /// A scalar root solve did not converge.
    #[error("root solve for {what} did not converge (Pe0 = {pe0}, {})", radius_text(*abar))]
    RootNotConverged {
        /// Péclet number.
        pe0: f64,
        /// Reduced radius; `None` when it is the unknown.
        abar: Option<f64>,
        /// Which root.
        what: &'static str,
    },
}

/// `ā = …` for error messages, or the steady state where the radius is the unknown.
fn radius_text(abar: Option<f64>) -> String {
    match abar {
        Some(abar) => format!("ā = {abar}"),
        None => "steady state (ā unknown)".to_string(),
    }
}

/// Discretization and criterion options of the numerical model (MODEL.md §7).
///
/// Defaults come from the convergence study (the `convergence_table` ignored
/// test): convergence in `N` is algebraic (≈ N⁻², from the curvature jump of
/// the contact line at θ = ±π/2); with `N = 24` the steady `ζ` and `ā_s` at
/// `Pe0 = 3…10` are within 2e-5 of the `N = 64` values, far below the model's
/// sensitivity to `edge_band`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct NumericalConfig {
    /// Number of harmonics `N` (coefficients `α_0..α_N`). Default 24; ≥ 1.
    pub harmonics: usize,
    /// Collocation points on `θ ∈ [0, π]`. Default `6 (N + 1)` = 150; ≥ `N + 2`.
    pub collocation_points: usize,
    /// Gauss–Legendre points per quarter `[0, π/2]`, `[π/2, π]`. Default 48; ≥ 4.
    pub theta_quadrature: usize,
    /// Edge band width `w̄` in units of `a0` (MODEL.md §7 item 3). Default 0.01; ≥ 0.
    pub edge_band: f64,
    /// Where the edge criterion is checked. Default [`EdgeScope::Contour`].
    pub edge_scope: EdgeScope,
    /// Smallest ζ searched; below it [`SolverError::NoAdmissibleShape`]. Default 0.2.
    pub zeta_min: f64,
    /// Absolute tolerance of the ζ root. Default 1e-11.
    pub zeta_tolerance: f64,
    /// Contour sample angles per quarter for the band-minimum scan. Default 16; ≥ 2.
    pub contour_samples: usize,
    /// Use the precomputed Chebyshev-in-ζ table (built lazily) instead of a
    /// least-squares solve per ζ. Default true.
    pub interpolate: bool,
}

impl Default for NumericalConfig {
    fn default() -> Self {
        Self {
            harmonics: 24,
            collocation_points: 150,
            theta_quadrature: 48,
            edge_band: 0.01,
            edge_scope: EdgeScope::Contour,
            zeta_min: 0.2,
            zeta_tolerance: 1e-11,
            contour_samples: 16,
            interpolate: true,
        }
    }
}

impl NumericalConfig {
    /// Check every option; returns the first offending one.
    pub fn validate(&self) -> Result<(), SolverError> {
        let bad = |option, value: f64, expected| {
            Err(SolverError::InvalidConfig {
                option,
                value,
                expected,
            })
        };
        if self.harmonics < 1 || self.harmonics > 200 {
            return bad("harmonics", self.harmonics as f64, "1 ≤ harmonics ≤ 200");
        }
        if self.collocation_points < self.harmonics + 2 || self.collocation_points > 20_000 {
            return bad(
                "collocation_points",
                self.collocation_points as f64,
                "harmonics + 2 ≤ collocation_points ≤ 20000",
            );
        }
        if self.theta_quadrature < 4 || self.theta_quadrature > 10_000 {
            return bad(
                "theta_quadrature",
                self.theta_quadrature as f64,
                "4 ≤ theta_quadrature ≤ 10000",
            );
        }
        if !(self.edge_band.is_finite() && self.edge_band >= 0.0 && self.edge_band <= 0.5) {
            return bad("edge_band", self.edge_band, "finite 0 ≤ edge_band ≤ 0.5");
        }
        if !(self.zeta_min.is_finite() && self.zeta_min >= 0.05 && self.zeta_min < 1.0) {
            return bad("zeta_min", self.zeta_min, "0.05 ≤ zeta_min < 1");
        }
        if !(self.zeta_tolerance.is_finite()
            && self.zeta_tolerance >= 1e-15
            && self.zeta_tolerance <= 1e-2)
        {
            return bad(
                "zeta_tolerance",
                self.zeta_tolerance,
                "1e-15 ≤ zeta_tolerance ≤ 1e-2",
            );
        }
        if self.contour_samples < 2 || self.contour_samples > 10_000 {
            return bad(
                "contour_samples",
                self.contour_samples as f64,
                "2 ≤ contour_samples ≤ 10000",
            );
        }
        Ok(())
    }
}

/// Steady sliding solution (MODEL.md §7 "Steady sliding", `ā̇ = 0`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteadyState {
    /// Péclet number on `a0`.
    pub pe0: f64,
    /// Steady reduced radius `ā_s = a_s/a0` (front semi-axis).
    pub abar: f64,
    /// Rear semi-axis ratio `ζ` (1 = circle).
    pub zeta: f64,
    /// `Ft/F = √(8/(3π)) (A/A0) √(I Pe0) ā^{5/2}` (P28).
    pub friction_ratio: f64,
    /// `I(ζ)` (P27).
    pub dissipation_integral: f64,
    /// `A/A0 = ā² Ā/π`.
    pub area_ratio: f64,
    /// `F̄_lift = ā⁵ Pe0 L(ζ)` (units of `2F/π`).
    pub lift: f64,
    /// `F̄_el = ā⁴ E(ζ)` (units of `2F/π`); `lift + elastic_load = π/2`.
    pub elastic_load: f64,
    /// Number of margin evaluations `M(ζ)` used.
    pub evaluations: usize,
    /// Binding angle `θ*` of the edge criterion at the root (`π`, the trailing
    /// edge, for a circle).
    pub binding_angle: f64,
    /// Slope `dM/dζ` of the admissibility margin at the root (0 for a circle;
    /// NaN if not estimated); with `binding_angle` it makes a state a
    /// warm-start hint.
    pub margin_slope: f64,
    /// Whether ζ lies on an admissible range *not connected to the circle*: the
    /// margin `M` rises again somewhere between ζ and 1 (a hump of a range that has
    /// vanished), so the largest admissible ζ has jumped to a second, disconnected
    /// range (issue 8; docs/validation.md shows that ζ there is poorly converged in
    /// the number of harmonics). False on the branch that leaves the circle.
    pub disconnected_branch: bool,
}

/// Instantaneous transient solution at given `(ā, Pe0)` (MODEL.md §7 "Transient sliding").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateState {
    /// Reduced radius `ā` (input).
    pub abar: f64,
    /// Péclet number on `a0` (input).
    pub pe0: f64,
    /// `ā̇ = dā/dt̄` from the force balance (P24).
    pub abar_dot: f64,
    /// Rear semi-axis ratio `ζ` (1 = circle).
    pub zeta: f64,
    /// `Ft/F` (P28).
    pub friction_ratio: f64,
    /// `I(ζ)` (P27).
    pub dissipation_integral: f64,
    /// `A/A0 = ā² Ā/π`.
    pub area_ratio: f64,
    /// `F̄_lift = ā⁵ Pe0 L(ζ)`.
    pub lift: f64,
    /// `F̄_el = ā⁴ E(ζ)`.
    pub elastic_load: f64,
    /// Number of margin evaluations `M(ζ)` used.
    pub evaluations: usize,
    /// Binding angle `θ*` of the edge criterion at the root (`π`, the trailing
    /// edge, for a circle).
    pub binding_angle: f64,
    /// Slope `dM/dζ` of the admissibility margin at the root (0 for a circle;
    /// NaN if not estimated); with `binding_angle` it makes a state a
    /// warm-start hint.
    pub margin_slope: f64,
    /// Whether ζ lies on an admissible range *not connected to the circle*: the
    /// margin `M` rises again somewhere between ζ and 1 (a hump of a range that has
    /// vanished), so the largest admissible ζ has jumped to a second, disconnected
    /// range (issue 8; docs/validation.md shows that ζ there is poorly converged in
    /// the number of harmonics). False on the branch that leaves the circle.
    pub disconnected_branch: bool,
}

/// Fields along the sliding axis `y = 0` (SI Fig. 1), reduced `x̄ = x/a` from
/// the trailing edge `x̄ = −ζ` to the leading edge `x̄ = 1`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldProfile {
    /// Inputs: `ā`, `ā̇`, `Pe0`, `ζ`.
    pub abar: f64,
    /// `ā̇`.
    pub abar_dot: f64,
    /// `Pe0`.
    pub pe0: f64,
    /// `ζ`.
    pub zeta: f64,
    /// Positions `x̄`.
    pub x: Vec<f64>,
    /// Pore pressure `p̄` (P26).
    pub pressure: Vec<f64>,
    /// Contact stress `σ̄ = p̄ + ā²(1 − r̄²)` (P22).
    pub stress: Vec<f64>,
    /// Elastic stress `ā²(1 − r̄²)`.
    pub elastic: Vec<f64>,
}

/// Fields on a rectangular grid `x̄ ∈ [−ζ, 1]`, `ȳ ∈ [−1, 1]`, row-major
/// (`index = j·nx + i` for `y[j]`, `x[i]`). Points outside the contact have
/// `inside = false` and zero field values (never NaN).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldGrid {
    /// `ā`.
    pub abar: f64,
    /// `ā̇`.
    pub abar_dot: f64,
    /// `Pe0`.
    pub pe0: f64,
    /// `ζ`.
    pub zeta: f64,
    /// Grid abscissae `x̄` (nx).
    pub x: Vec<f64>,
    /// Grid ordinates `ȳ` (ny).
    pub y: Vec<f64>,
    /// Whether each point is inside the closed contact.
    pub inside: Vec<bool>,
    /// Pore pressure `p̄`.
    pub pressure: Vec<f64>,
    /// Contact stress `σ̄`.
    pub stress: Vec<f64>,
    /// Elastic stress `ā²(1 − r̄²)`.
    pub elastic: Vec<f64>,
}

// ---------------------------------------------------------------------------
// Chebyshev-in-ζ table
// ---------------------------------------------------------------------------

/// Panel breakpoints of the ζ table (intersected with `[ζ_min, 1]`).
const PANEL_BREAKS: [f64; 7] = [0.05, 0.5, 0.7, 0.85, 0.93, 0.98, 1.0];

#[derive(Debug)]
struct Panel {
    lo: f64,
    hi: f64,
    degree: usize,
    /// `coef[j * nq + q]`: Chebyshev coefficient `j` of quantity `q`.
    coef: Vec<f64>,
}

/// What a ζ table depends on: the discretization of the series solution, not the
/// edge criterion (band, scope) nor the physics (ā, Pe0).
#[derive(Debug, Clone, Copy, PartialEq)]
struct TableKey {
    harmonics: usize,
    collocation_points: usize,
    theta_quadrature: usize,
    zeta_min: f64,
}

impl TableKey {
    fn of(config: &NumericalConfig) -> Self {
        TableKey {
            harmonics: config.harmonics,
            collocation_points: config.collocation_points,
            theta_quadrature: config.theta_quadrature,
            zeta_min: config.zeta_min,
        }
    }
}

/// The Chebyshev-in-ζ table of the shape data (α_0..α_N, β_0..β_N, L, K, I),
/// built whole when a model is made (or, for the default discretization, read from
/// the copy generated at development time and checked in: `data/shape_table.bin`).
/// Immutable afterwards, so every answer is a pure function of its inputs.
#[derive(Debug)]
struct ShapeTable {
    key: TableKey,
    nq: usize,
    panels: Vec<Panel>,
}

/// The checked-in table of the default discretization (regenerated by
/// `cargo run -p poroslide --example shape_table`, compared with a fresh build by the
/// test `checked_in_table_matches_a_fresh_build`).
static DEFAULT_TABLE_BYTES: &[u8] = include_bytes!("../data/shape_table.bin");

/// Magic and version of the table file format (little-endian f64/u64 words).
const TABLE_MAGIC: u64 = 0x706f_726f_7461_6231; // "porotab1"

/// Evaluated shape data at one ζ (coefficients and integrals).
#[derive(Debug, Clone)]
struct ShapeData {
    zeta: f64,
    alpha: Vec<f64>,
    beta: Vec<f64>,
    l: f64,
    k: f64,
    /// Dissipation integral when known.
    i: Option<f64>,
    /// Scratch for the table evaluation.
    scratch: Vec<f64>,
}

impl ShapeTable {
    /// Panel bounds: the fixed breakpoints intersected with `[ζ_min, 1]`.
    fn bounds(zeta_min: f64) -> Vec<(f64, f64)> {
        let mut bounds = Vec::new();
        let mut prev = zeta_min;
        for &b in PANEL_BREAKS.iter() {
            if b > prev + 1e-9 {
                bounds.push((prev, b));
                prev = b;
            }
        }
        bounds
    }

    /// Build every panel (in parallel: each panel is independent, so the result
    /// does not depend on the number of threads).
    fn build_all(solver: &ShapeSolver, key: TableKey) -> Result<Self, SolverError> {
        use rayon::prelude::*;
        let nq = 2 * (key.harmonics + 1) + 3;
        let panels = Self::bounds(key.zeta_min)
            .par_iter()
            .map(|&(lo, hi)| Self::build(solver, lo, hi, nq))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(ShapeTable { key, nq, panels })
    }

    /// The table for `key`: the checked-in one when it was generated for this
    /// discretization, else a fresh build.
    fn for_key(solver: &ShapeSolver, key: TableKey) -> Result<Arc<Self>, SolverError> {
        static DEFAULT: OnceLock<Option<Arc<ShapeTable>>> = OnceLock::new();
        let checked_in =
            DEFAULT.get_or_init(|| Self::from_bytes(DEFAULT_TABLE_BYTES).map(Arc::new));
        match checked_in {
            Some(table) if table.key == key => Ok(Arc::clone(table)),
            _ => Self::build_all(solver, key).map(Arc::new),
        }
    }

    /// Serialize: magic, key, nq, panel count, then per panel `lo, hi, degree` and
    /// its `(degree + 1) · nq` coefficients.
    fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::new();
        let mut word = |w: u64| out.extend_from_slice(&w.to_le_bytes());
        word(TABLE_MAGIC);
        word(self.key.harmonics as u64);
        word(self.key.collocation_points as u64);
        word(self.key.theta_quadrature as u64);
        word(self.key.zeta_min.to_bits());
        word(self.nq as u64);
        word(self.panels.len() as u64);
        for p in &self.panels {
            word(p.lo.to_bits());
            word(p.hi.to_bits());
            word(p.degree as u64);
            for c in &p.coef {
                word(c.to_bits());
            }
        }
        out
    }

    /// Parse [`Self::to_bytes`]; `None` for an empty, foreign or truncated file.
    fn from_bytes(bytes: &[u8]) -> Option<Self> {
        let mut words = bytes
            .chunks_exact(8)
            .map(|c| u64::from_le_bytes(c.try_into().expect("chunks of 8")));
        let mut next = || words.next();
        if next()? != TABLE_MAGIC {
            return None;
        }
        let key = TableKey {
            harmonics: next()? as usize,
            collocation_points: next()? as usize,
            theta_quadrature: next()? as usize,
            zeta_min: f64::from_bits(next()?),
        };
        let nq = next()? as usize;
        if nq != 2 * (key.harmonics + 1) + 3 {
            return None;
        }
        let count = next()? as usize;
        let mut panels = Vec::with_capacity(count.min(64));
        for _ in 0..count {
            let lo = f64::from_bits(next()?);
            let hi = f64::from_bits(next()?);
            let degree = next()? as usize;
            if !(1..=128).contains(&degree) {
                return None;
            }
            let coef = (0..(degree + 1) * nq)
                .map(|_| next().map(f64::from_bits))
                .collect::<Option<Vec<f64>>>()?;
            panels.push(Panel {
                lo,
                hi,
                degree,
                coef,
            });
        }
        let expected = Self::bounds(key.zeta_min);
        let same_bounds = expected.len() == panels.len()
            && expected
                .iter()
                .zip(&panels)
                .all(|(&(lo, hi), p)| lo == p.lo && hi == p.hi);
        same_bounds.then_some(ShapeTable { key, nq, panels })
    }

    fn values(solver: &ShapeSolver, zeta: f64) -> Result<Vec<f64>, SolverError> {
        let s = solver.solve(zeta)?;
        let mut v = s.alpha;
        v.extend_from_slice(&s.beta);
        v.push(s.lift_integral);
        v.push(s.indentation_integral);
        v.push(s.dissipation_integral);
        Ok(v)
    }

    /// Build a panel with Chebyshev–Lobatto nodes, doubling the degree until
    /// the trailing coefficients are below 1e-13 (relative to each quantity).
    fn build(solver: &ShapeSolver, lo: f64, hi: f64, nq: usize) -> Result<Panel, SolverError> {
        let node = |k: usize, p: usize| {
            0.5 * (lo + hi) + 0.5 * (hi - lo) * (PI * k as f64 / p as f64).cos()
        };
        let mut p = 8usize;
        let mut vals: Vec<Vec<f64>> = (0..=p)
            .map(|k| Self::values(solver, node(k, p)))
            .collect::<Result<_, _>>()?;
        loop {
            let coef = cheb_coefficients(&vals, p, nq);
            let mut ok = true;
            for q in 0..nq {
                let scale = (0..=p).fold(1e-2f64, |a, j| a.max(coef[j * nq + q].abs()));
                let tail = coef[p * nq + q].abs().max(coef[(p - 1) * nq + q].abs());
                // The dissipation integral (last quantity, |·| integrand) is
                // only required to 1e-9.
                let rel = if q + 1 == nq { 1e-9 } else { 1e-12 };
                if tail > rel * scale {
                    ok = false;
                    break;
                }
            }
            if ok || p >= 64 {
                return Ok(Panel {
                    lo,
                    hi,
                    degree: p,
                    coef,
                });
            }
            // Doubling: even nodes of the new rule are the old nodes.
            let p2 = 2 * p;
            let mut nv = Vec::with_capacity(p2 + 1);
            for k in 0..=p2 {
                if k % 2 == 0 {
                    nv.push(std::mem::take(&mut vals[k / 2]));
                } else {
                    nv.push(Self::values(solver, node(k, p2))?);
                }
            }
            vals = nv;
            p = p2;
        }
    }

    fn eval(&self, zeta: f64, out: &mut ShapeData) -> Result<(), SolverError> {
        let idx = self
            .panels
            .iter()
            .position(|p| zeta >= p.lo && zeta <= p.hi)
            .unwrap_or(if zeta < self.panels[0].lo {
                0
            } else {
                self.panels.len() - 1
            });
        let panel = &self.panels[idx];
        let n1 = (self.nq - 3) / 2;
        let t = (2.0 * zeta - panel.lo - panel.hi) / (panel.hi - panel.lo);
        let nq = self.nq;
        // T_j(t) by the three-term recurrence, then one vectorizable pass over
        // the coefficient rows (no allocation: `out.scratch` is reused).
        let mut tj = [0.0f64; 129];
        let p = panel.degree;
        tj[0] = 1.0;
        if p >= 1 {
            tj[1] = t;
        }
        for j in 2..=p {
            tj[j] = 2.0 * t * tj[j - 1] - tj[j - 2];
        }
        let acc = &mut out.scratch;
        acc.clear();
        acc.resize(nq, 0.0);
        for j in 0..=p {
            let w = tj[j];
            let c = &panel.coef[j * nq..(j + 1) * nq];
            for (a, &v) in acc.iter_mut().zip(c) {
                *a += w * v;
            }
        }
        out.zeta = zeta;
        out.alpha.clear();
        out.beta.clear();
        out.alpha.extend_from_slice(&acc[..n1]);
        out.beta.extend_from_slice(&acc[n1..2 * n1]);
        out.l = acc[2 * n1];
        out.k = acc[2 * n1 + 1];
        out.i = Some(acc[2 * n1 + 2]);
        Ok(())
    }
}

/// Chebyshev coefficients from values at Lobatto nodes `cos(πk/p)`.
fn cheb_coefficients(vals: &[Vec<f64>], p: usize, nq: usize) -> Vec<f64> {
    let mut coef = vec![0.0; (p + 1) * nq];
    for j in 0..=p {
        for (k, v) in vals.iter().enumerate() {
            let w = if k == 0 || k == p { 0.5 } else { 1.0 };
            let c = w * (PI * (j * k) as f64 / p as f64).cos();
            for q in 0..nq {
                coef[j * nq + q] += c * v[q];
            }
        }
        let f = if j == 0 || j == p { 1.0 } else { 2.0 } / p as f64;
        for q in 0..nq {
            coef[j * nq + q] *= f;
        }
    }
    coef
}

// ---------------------------------------------------------------------------
// Model
// ---------------------------------------------------------------------------

/// The numerical contact model of MODEL.md §7 (SI of the paper).
///
/// Immutable once built, so `Send + Sync` and deterministic: every answer is a pure
/// function of its arguments and the configuration, whatever was solved before and
/// on however many threads. What makes repeated solves cheap is explicit: the ζ table
/// (built whole in [`NumericalModel::new`], shared by [`NumericalModel::with_edge`])
/// and the warm starts a caller passes in ([`NumericalModel::steady_from`],
/// [`NumericalModel::rate_from`]).
#[derive(Debug, Clone)]
pub struct NumericalModel {
    config: NumericalConfig,
    solver: ShapeSolver,
    /// `None` when the configuration asks for direct solves (`interpolate = false`).
    table: Option<Arc<ShapeTable>>,
    /// Sample angles for the band-minimum scan and `cos nθ` at them.
    samples: Vec<f64>,
    sample_cos: Vec<f64>,
}

/// Warm-start data for the ζ root: a previous root, its binding angle and
/// the slope `dM/dζ` of the margin there.
#[derive(Debug, Clone, Copy)]
struct Warm {
    zeta: f64,
    disconnected: bool,
    theta: f64,
    slope: f64,
}

impl Warm {
    fn from_steady(s: &SteadyState) -> Self {
        Self {
            zeta: s.zeta,
            disconnected: s.disconnected_branch,
            theta: s.binding_angle,
            slope: s.margin_slope,
        }
    }

    fn from_rate(r: &RateState) -> Self {
        Self {
            zeta: r.zeta,
            disconnected: r.disconnected_branch,
            theta: r.binding_angle,
            slope: r.margin_slope,
        }
    }

    fn usable(self) -> Option<Self> {
        (self.zeta.is_finite() && self.zeta > 0.0 && self.zeta < 1.0 && self.theta.is_finite())
            .then_some(self)
    }

    fn from_steady_opt(s: &SteadyState) -> Option<Self> {
        Self::from_steady(s).usable()
    }

    fn from_rate_opt(r: &RateState) -> Option<Self> {
        Self::from_rate(r).usable()
    }
}

/// Result of the ζ root solve.
#[derive(Debug, Clone)]
struct Root {
    zeta: f64,
    evals: usize,
    theta: f64,
    slope: f64,
    /// See [`SteadyState::disconnected_branch`].
    disconnected: bool,
    /// The margins `(ζ, M)` evaluated by the search that found the root.
    history: Vec<(f64, f64)>,
}

impl Root {
    fn circle() -> Self {
        Self {
            zeta: 1.0,
            evals: 0,
            theta: PI,
            slope: 0.0,
            disconnected: false,
            history: Vec::new(),
        }
    }

    /// Root `z` with the evaluation history `(ζ, M)`; the slope is the secant
    /// to the nearest evaluation at least 1e-7 away (NaN if none).
    fn new(z: f64, hist: &[(f64, f64)], theta: Option<f64>) -> Self {
        let mz = hist
            .iter()
            .min_by(|a, b| (a.0 - z).abs().total_cmp(&(b.0 - z).abs()))
            .map_or(f64::NAN, |p| p.1);
        let slope = hist
            .iter()
            .filter(|p| (p.0 - z).abs() >= 1e-7)
            .min_by(|a, b| (a.0 - z).abs().total_cmp(&(b.0 - z).abs()))
            .map_or(f64::NAN, |p| (p.1 - mz) / (p.0 - z));
        Self {
            zeta: z,
            evals: hist.len(),
            theta: theta.unwrap_or(f64::NAN),
            slope,
            disconnected: false,
            history: hist.to_vec(),
        }
    }
}

/// Failure of the ζ root solve.
#[derive(Debug)]
enum RootErr {
    NoAdmissible,
    Solver(SolverError),
}

/// The §7 derived quantities shared by steady and instantaneous states.
struct Derived {
    friction_ratio: f64,
    dissipation_integral: f64,
    area_ratio: f64,
    lift: f64,
    elastic_load: f64,
}

/// A hinted ζ root within this distance of its hint is on the hint's range.
const BRANCH_CONTINUITY: f64 = 0.05;

/// Largest ζ spacing of the scan that tells which range a root ends.
const BRANCH_SCAN_STEP: f64 = 0.1;

/// Margin-evaluation parameters: `m = A g_adv + B g_ind + (1 − r̄²)`, depth `D`.
#[derive(Debug, Clone, Copy)]
struct MarginParams {
    a: f64,
    b: f64,
    depth: f64,
}

impl NumericalModel {
    /// Build a model; validates the configuration. The ζ table of the default
    /// discretization is the checked-in one (cheap); any other discretization builds
    /// its table here, whole (tens of milliseconds).
    pub fn new(config: NumericalConfig) -> Result<Self, SolverError> {
        config.validate()?;
        let solver = ShapeSolver::new(
            config.harmonics,
            config.collocation_points,
            config.theta_quadrature,
        );
        let table = if config.interpolate {
            Some(ShapeTable::for_key(&solver, TableKey::of(&config))?)
        } else {
            None
        };
        let mut model = Self {
            config,
            solver,
            table,
            samples: Vec::new(),
            sample_cos: Vec::new(),
        };
        model.set_samples();
        Ok(model)
    }

    /// The same discretization (and so the same ζ table, not rebuilt) with another
    /// edge criterion: band `w̄` and scope (MODEL.md §7 item 3). What a fit of the
    /// band uses at every residual evaluation.
    pub fn with_edge(&self, edge_band: f64, edge_scope: EdgeScope) -> Result<Self, SolverError> {
        let config = NumericalConfig {
            edge_band,
            edge_scope,
            ..self.config.clone()
        };
        config.validate()?;
        let mut model = Self {
            config,
            ..self.clone()
        };
        model.set_samples();
        Ok(model)
    }

    fn set_samples(&mut self) {
        self.samples = match self.config.edge_scope {
            EdgeScope::Axis => vec![0.0, PI],
            EdgeScope::Contour => {
                let j = self.config.contour_samples;
                (0..=2 * j)
                    .map(|k| PI * k as f64 / (2 * j) as f64)
                    .collect()
            }
        };
        let n1 = self.config.harmonics + 1;
        self.sample_cos = Vec::with_capacity(self.samples.len() * n1);
        for &th in &self.samples {
            self.sample_cos
                .extend((0..n1).map(|n| (n as f64 * th).cos()));
        }
    }

    /// Chebyshev degrees of the ζ-table panels (`(lo, hi, degree)`); empty without
    /// a table.
    pub fn table_panels(&self) -> Vec<(f64, f64, usize)> {
        self.table
            .iter()
            .flat_map(|t| t.panels.iter().map(|p| (p.lo, p.hi, p.degree)))
            .collect()
    }

    /// A fresh build of the ζ table of `config`'s discretization, serialized as the
    /// checked-in `data/shape_table.bin` is (for the example that regenerates it and
    /// the test that compares the two).
    #[doc(hidden)]
    pub fn fresh_table_bytes(config: &NumericalConfig) -> Result<Vec<u8>, SolverError> {
        config.validate()?;
        let solver = ShapeSolver::new(
            config.harmonics,
            config.collocation_points,
            config.theta_quadrature,
        );
        Ok(ShapeTable::build_all(&solver, TableKey::of(config))?.to_bytes())
    }

    /// The configuration in use.
    pub fn config(&self) -> &NumericalConfig {
        &self.config
    }

    /// Direct (non-interpolated) shape for `ζ ∈ (0, 1]`: least-squares series
    /// and shape integrals (MODEL.md §4, §7 item 1). Independent of `ā`, `Pe0`.
    pub fn shape(&self, zeta: f64) -> Result<ContactShape, SolverError> {
        check_zeta(zeta)?;
        self.solver.solve(zeta)
    }

    /// Shape from the interpolation table (for validation against [`Self::shape`]).
    pub fn shape_interpolated(&self, zeta: f64) -> Result<ContactShape, SolverError> {
        check_zeta(zeta)?;
        let mut d = self.empty_data();
        self.shape_data(zeta, &mut d)?;
        Ok(ContactShape {
            zeta,
            elastic_integral: elastic_integral_exact(zeta),
            lift_integral: d.l,
            indentation_integral: d.k,
            area: area_exact(zeta),
            dissipation_integral: d.i.unwrap_or(f64::NAN),
            residual_adv: f64::NAN,
            residual_ind: f64::NAN,
            alpha: d.alpha,
            beta: d.beta,
        })
    }

    fn empty_data(&self) -> ShapeData {
        let n1 = self.config.harmonics + 1;
        ShapeData {
            zeta: 1.0,
            alpha: Vec::with_capacity(n1),
            beta: Vec::with_capacity(n1),
            l: 0.0,
            k: PI,
            i: Some(PI / 12.0),
            scratch: Vec::new(),
        }
    }

    fn shape_data(&self, zeta: f64, out: &mut ShapeData) -> Result<(), SolverError> {
        let n1 = self.config.harmonics + 1;
        if zeta >= 1.0 {
            out.zeta = 1.0;
            out.alpha.clear();
            out.alpha.resize(n1, 0.0);
            out.beta.clear();
            out.beta.resize(n1, 0.0);
            out.l = 0.0;
            out.k = PI;
            out.i = Some(PI / 12.0);
            return Ok(());
        }
        if let Some(table) = &self.table {
            table.eval(zeta, out)
        } else {
            let (alpha, beta, _, _) = self.solver.coefficients(zeta)?;
            let (l, k) = self.solver.lift_and_indentation(zeta, &alpha, &beta);
            out.zeta = zeta;
            out.alpha = alpha;
            out.beta = beta;
            out.l = l;
            out.k = k;
            out.i = None;
            Ok(())
        }
    }

    fn dissipation_of(&self, d: &ShapeData) -> f64 {
        match d.i {
            Some(i) => i,
            None => self.solver.dissipation(d.zeta, &d.alpha),
        }
    }

    // ---------------------------- margin ---------------------------------

    /// Minimum over the band of the depth-normalized stress along one ray.
    /// `cos_n`: `cos nθ` for n = 0..N, `buf`: scratch of length ≥ N + 1.
    fn ray_min(
        &self,
        d: &ShapeData,
        theta: f64,
        cos_n: Option<&[f64]>,
        mp: MarginParams,
        buf: &mut [f64],
    ) -> f64 {
        let n1 = d.alpha.len();
        let (sin_t, cos_t) = theta.sin_cos();
        let rho = contact_radius(d.zeta, theta);
        let q = &mut buf[..n1.max(4)];
        q.iter_mut().for_each(|v| *v = 0.0);
        match cos_n {
            Some(cs) => {
                for n in 0..n1 {
                    q[n] = (mp.a * d.alpha[n] + mp.b * d.beta[n]) * cs[n];
                }
            }
            None => {
                let (mut cp, mut cc) = (cos_t, 1.0);
                for n in 0..n1 {
                    q[n] = (mp.a * d.alpha[n] + mp.b * d.beta[n]) * cc;
                    let nx = 2.0 * cos_t * cc - cp;
                    cp = cc;
                    cc = nx;
                }
            }
        }
        let _ = sin_t;
        q[0] += 2.0 * mp.b + 1.0;
        q[1] += mp.a * cos_t;
        q[2] -= 2.0 * mp.b + 1.0;
        q[3] -= mp.a * cos_t;
        let horner = |r: f64| {
            let (mut p, mut dp) = (0.0, 0.0);
            for &c in q.iter().rev() {
                dp = dp * r + p;
                p = p * r + c;
            }
            (p, dp)
        };
        let c0 = (1.0 - rho * rho).max(0.0);
        let depth = mp.depth.min(rho);
        // Edge and band-end values together (independent Horner chains).
        let r_in = rho - depth;
        let (mut pe, mut dpe, mut pd, mut dpd) = (0.0, 0.0, 0.0, 0.0);
        for &c in q.iter().rev() {
            dpe = dpe * rho + pe;
            pe = pe * rho + c;
            dpd = dpd * r_in + pd;
            pd = pd * r_in + c;
        }
        let (q_edge, dq_edge) = (pe, dpe);
        if depth <= 0.0 {
            // Zero band: the criterion is the inward gradient at the edge
            // (front) or the positive edge value (rear).
            return if c0 > 0.0 { f64::INFINITY } else { -dq_edge };
        }
        let f = |dd: f64| {
            let (p, dp) = horner(rho - dd);
            let h = (p - q_edge) / dd;
            (
                c0 / dd + h,
                (-dp * dd - (p - q_edge)) / (dd * dd) - c0 / (dd * dd),
            )
        };
        let (f_d, fp_d) = {
            let (p, dp, dd) = (pd, dpd, depth);
            (
                c0 / dd + (p - q_edge) / dd,
                (-dp * dd - (p - q_edge)) / (dd * dd) - c0 / (dd * dd),
            )
        };
        let mut best = f_d;
        if c0 <= 1e-14 {
            best = best.min(-dq_edge);
        }
        if fp_d > 0.0 {
            // Interior minimum: golden/parabolic search on (0, D].
            let g = |dd: f64| f(dd).0;
            let (_, fmin) = brent_min(g, depth * 1e-9, depth, 1e-10 * depth, 60);
            best = best.min(fmin);
        }
        best
    }

    /// `M(ζ)`: the band minimum over the scope (MODEL.md §7 item 3). With a
    /// `hint` angle only its neighbourhood is refined; returns `(M, θ*)`.
    fn margin(
        &self,
        d: &ShapeData,
        mp: MarginParams,
        hint: Option<f64>,
        buf: &mut [f64],
    ) -> (f64, f64) {
        let n1 = self.config.harmonics + 1;
        let ns = self.samples.len();
        let h = if ns > 2 {
            self.samples[1] - self.samples[0]
        } else {
            0.0
        };
        match (self.config.edge_scope, hint) {
            (EdgeScope::Axis, _) => {
                let m0 = self.ray_min(d, 0.0, Some(&self.sample_cos[..n1]), mp, buf);
                let m1 = self.ray_min(d, PI, Some(&self.sample_cos[n1..2 * n1]), mp, buf);
                if m1 <= m0 {
                    (m1, PI)
                } else {
                    (m0, 0.0)
                }
            }
            (EdgeScope::Contour, Some(th)) => {
                let (t, v) = self.local_min(d, mp, th, h, buf);
                (v, t)
            }
            (EdgeScope::Contour, None) => {
                let mut jbest = 0;
                let mut vbest = f64::INFINITY;
                for j in 0..ns {
                    let v = self.ray_min(
                        d,
                        self.samples[j],
                        Some(&self.sample_cos[j * n1..(j + 1) * n1]),
                        mp,
                        buf,
                    );
                    if v < vbest {
                        vbest = v;
                        jbest = j;
                    }
                }
                let th = self.samples[jbest];
                let (t, v) = self.local_min(d, mp, th, h, buf);
                if v < vbest {
                    (v, t)
                } else {
                    (vbest, th)
                }
            }
        }
    }

    /// Full-contour margin at a root whose binding angle `theta` was already
    /// refined: the sample scan, with the local refinement of the best sample
    /// (as in [`Self::margin`]) done only when that sample is not next to
    /// `theta` (next to it the refinement would return the known minimum).
    fn verify_margin(
        &self,
        d: &ShapeData,
        mp: MarginParams,
        theta: f64,
        buf: &mut [f64],
    ) -> (f64, f64) {
        let n1 = self.config.harmonics + 1;
        let ns = self.samples.len();
        if ns <= 2 || !theta.is_finite() {
            return self.margin(d, mp, None, buf);
        }
        let h = self.samples[1] - self.samples[0];
        let mut jbest = 0;
        let mut vbest = f64::INFINITY;
        for j in 0..ns {
            let v = self.ray_min(
                d,
                self.samples[j],
                Some(&self.sample_cos[j * n1..(j + 1) * n1]),
                mp,
                buf,
            );
            if v < vbest {
                vbest = v;
                jbest = j;
            }
        }
        let th = self.samples[jbest];
        let at_root = self.ray_min(d, theta, None, mp, buf);
        if (th - theta).abs() <= 1.01 * h {
            return if at_root <= vbest {
                (at_root, theta)
            } else {
                (vbest, th)
            };
        }
        let (t, v) = self.local_min(d, mp, th, h, buf);
        let (t, v) = if v < vbest { (t, v) } else { (th, vbest) };
        if at_root <= v {
            (at_root, theta)
        } else {
            (v, t)
        }
    }

    /// Local minimum of the ray minimum `F(θ)` near `th0` (within `±h`).
    ///
    /// Parabolic (three-point Newton) steps with a fixed small spacing, which
    /// converge in one or two steps when `th0` is a good guess (the binding
    /// angle moves continuously with ζ); falls back to Brent on `[th0 − h,
    /// th0 + h]` when the local model is not convex or the step leaves the
    /// window. Returns `(θ*, F(θ*))`, the best point evaluated.
    fn local_min(
        &self,
        d: &ShapeData,
        mp: MarginParams,
        th0: f64,
        h: f64,
        buf: &mut [f64],
    ) -> (f64, f64) {
        let mut f = |t: f64| self.ray_min(d, t, None, mp, buf);
        let eps = (2e-4f64).min(0.25 * h);
        let mut c = th0;
        let mut fc = f(c);
        let mut best = (c, fc);
        let upd = |best: &mut (f64, f64), t: f64, v: f64| {
            if v < best.1 {
                *best = (t, v);
            }
        };
        let mut converged = false;
        if eps > 0.0 {
            for _ in 0..8 {
                let fm = f(c - eps);
                let fp = f(c + eps);
                upd(&mut best, c - eps, fm);
                upd(&mut best, c + eps, fp);
                let c2 = fp + fm - 2.0 * fc;
                if !(c2 > 0.0 && c2.is_finite()) {
                    break;
                }
                let step = 0.5 * eps * (fm - fp) / c2;
                if !step.is_finite() || step.abs() > h || (c + step - th0).abs() > h {
                    break;
                }
                let t = c + step;
                let ft = f(t);
                upd(&mut best, t, ft);
                if step.abs() <= eps {
                    converged = true;
                    break;
                }
                c = t;
                fc = ft;
            }
        }
        if !converged {
            let (t, v) = brent_min(&mut f, th0 - h, th0 + h, 1e-6, 40);
            upd(&mut best, t, v);
        }
        best
    }

    /// Largest admissible ζ (cold: bracket downward from 1; warm: bracket
    /// around the hint), then Brent. `eval(ζ, θ-hint)` returns `(M, θ*)`;
    /// `first_step` is the initial downward step of the cold bracket.
    fn largest_zeta<F>(
        &self,
        mut eval: F,
        first_step: f64,
        warm: Option<Warm>,
    ) -> Result<Root, RootErr>
    where
        F: FnMut(f64, Option<f64>) -> Result<(f64, f64), SolverError>,
    {
        let zmin = self.config.zeta_min;
        let ztop = 1.0 - 1e-12_f64.max(self.config.zeta_tolerance * 0.1);
        let mut hist: Vec<(f64, f64)> = Vec::with_capacity(24);
        let mut hint: Option<f64> = None;
        let mut ev = |z: f64, hint: &mut Option<f64>, hist: &mut Vec<(f64, f64)>| {
            let (m, th) = eval(z, *hint).map_err(RootErr::Solver)?;
            *hint = Some(th);
            hist.push((z, m));
            Ok::<f64, RootErr>(m)
        };
        let (lo, m_lo, hi, m_hi);
        if let Some(w) = warm {
            // Warm bracket: Newton-like step from the hint with the previous
            // slope (10 % overshoot), expanded ×4 until the sign changes.
            let z0 = w.zeta.clamp(zmin, ztop);
            hint = Some(w.theta);
            let m0 = ev(z0, &mut hint, &mut hist)?;
            let slope = if w.slope.is_finite() && w.slope < 0.0 {
                w.slope
            } else {
                -50.0
            };
            let up = m0 >= 0.0; // admissible: the root lies above
            let mut step = (1.1 * (m0 / slope).abs() + 1e-9).min(0.05);
            let (mut za, mut ma) = (z0, m0);
            loop {
                let z1 = if up {
                    (za + step).min(ztop)
                } else {
                    (za - step).max(zmin)
                };
                let m1 = ev(z1, &mut hint, &mut hist)?;
                if (m1 >= 0.0) != up {
                    if up {
                        (lo, m_lo, hi, m_hi) = (za, ma, z1, m1);
                    } else {
                        (lo, m_lo, hi, m_hi) = (z1, m1, za, ma);
                    }
                    break;
                }
                if up && z1 >= ztop {
                    return Ok(Root::new(z1, &hist, hint));
                }
                if !up && z1 <= zmin {
                    return Err(RootErr::NoAdmissible);
                }
                za = z1;
                ma = m1;
                step *= 4.0;
            }
        } else {
            let mut h = 1.0;
            let mut mh = f64::NAN; // inadmissible side (M < 0)
            let mut step = first_step.clamp(1e-6, 0.5);
            let (mut l, mut ml);
            // The first step comes from the near-circle estimate of the root: grow
            // gently at first (a tight bracket saves Brent iterations), then double.
            let mut tries = 0;
            loop {
                l = (1.0 - step).max(zmin);
                let m = ev(l, &mut hint, &mut hist)?;
                ml = m;
                if m >= 0.0 {
                    break;
                }
                if l <= zmin {
                    return Err(RootErr::NoAdmissible);
                }
                h = l;
                mh = m;
                step *= if tries < 2 { 1.15 } else { 2.0 };
                tries += 1;
            }
            if mh.is_nan() {
                // First trial already admissible: M(1⁻) from a tiny step.
                let m = ev(ztop, &mut hint, &mut hist)?;
                if m >= 0.0 {
                    return Ok(Root::new(ztop, &hist, hint));
                }
                h = ztop;
                mh = m;
            }
            (lo, m_lo, hi, m_hi) = (l, ml, h, mh);
        }
        // Brent root on [lo, hi], M(lo) ≥ 0 > M(hi).
        let tol = self.config.zeta_tolerance;
        let (mut a, mut b, mut fa, mut fb) = (lo, hi, m_lo, m_hi);
        let (mut c, mut fc) = (a, fa);
        let mut dstep = b - a;
        let mut e = dstep;
        let mut best_admissible = (lo, m_lo);
        for _ in 0..100 {
            if (fb > 0.0) == (fc > 0.0) {
                c = a;
                fc = fa;
                dstep = b - a;
                e = dstep;
            }
            if fc.abs() < fb.abs() {
                a = b;
                b = c;
                c = a;
                fa = fb;
                fb = fc;
                fc = fa;
            }
            let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
            let xm = 0.5 * (c - b);
            if xm.abs() <= tol1 || fb == 0.0 {
                break;
            }
            if e.abs() >= tol1 && fa.abs() > fb.abs() {
                let s = fb / fa;
                let (mut p, mut q);
                if a == c {
                    p = 2.0 * xm * s;
                    q = 1.0 - s;
                } else {
                    let qq = fa / fc;
                    let r = fb / fc;
                    p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                    q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
                }
                if p > 0.0 {
                    q = -q;
                }
                p = p.abs();
                let min1 = 3.0 * xm * q - (tol1 * q).abs();
                let min2 = (e * q).abs();
                if 2.0 * p < min1.min(min2) {
                    e = dstep;
                    dstep = p / q;
                } else {
                    dstep = xm;
                    e = dstep;
                }
            } else {
                dstep = xm;
                e = dstep;
            }
            a = b;
            fa = fb;
            b += if dstep.abs() > tol1 {
                dstep
            } else {
                tol1.copysign(xm)
            };
            fb = ev(b, &mut hint, &mut hist)?;
            if fb >= 0.0 && b > best_admissible.0 {
                best_admissible = (b, fb);
            }
        }
        // Return the admissible end of the final bracket.
        let z = if fb >= 0.0 {
            b
        } else if fc >= 0.0 {
            c
        } else {
            best_admissible.0
        };
        Ok(Root::new(z, &hist, hint))
    }

    /// Common root driver of `steady` and `rate`: hinted (local-angle) margins,
    /// then a full-contour check at the root, redone with full scans if another
    /// binding point is worse. On success `data` holds the shape at the root.
    fn solve_root<P>(
        &self,
        mut params: P,
        first_step: f64,
        warm: Option<Warm>,
        data: &mut ShapeData,
        buf: &mut [f64],
    ) -> Result<Root, RootErr>
    where
        P: FnMut(&ShapeData) -> Result<MarginParams, SolverError>,
    {
        let run = |full: bool,
                   step: f64,
                   warm: Option<Warm>,
                   data: &mut ShapeData,
                   buf: &mut [f64],
                   params: &mut P| {
            self.largest_zeta(
                |z, hint| {
                    self.shape_data(z, data)?;
                    let mp = params(data)?;
                    Ok(self.margin(data, mp, if full { None } else { hint }, buf))
                },
                step,
                warm,
            )
        };
        // A hint on a disconnected range is no guide: a hinted search finds the
        // top of the hint's own range, and a higher range may have reappeared.
        let mut warm = warm.filter(|w| !w.disconnected);
        let mut root = match (warm, run(false, first_step, warm, data, buf, &mut params)) {
            (Some(w), Ok(r)) if (r.zeta - w.zeta).abs() <= BRANCH_CONTINUITY => r,
            // The hint's range ended or moved far (a hinted search may then step over
            // a narrow range above): the answer is the cold search's.
            (Some(_), Ok(_) | Err(RootErr::NoAdmissible)) => {
                warm = None;
                run(false, first_step, None, data, buf, &mut params)?
            }
            (_, r) => r?,
        };
        if self.config.edge_scope == EdgeScope::Contour && root.zeta < 1.0 {
            if data.zeta != root.zeta {
                self.shape_data(root.zeta, data).map_err(RootErr::Solver)?;
            }
            let mp = params(data).map_err(RootErr::Solver)?;
            let (m, th) = self.verify_margin(data, mp, root.theta, buf);
            root.evals += 1;
            if m < -1e-9 {
                let e = root.evals;
                root = run(true, 1.0 - root.zeta, None, data, buf, &mut params)?;
                root.evals += e;
            } else {
                root.theta = th;
            }
        }
        // Which admissible range the root ends (issue 8, item 7). A hinted root that
        // moved continuously from its hint stays on the hint's range; otherwise scan.
        root.disconnected = match warm {
            Some(w) if (root.zeta - w.zeta).abs() <= BRANCH_CONTINUITY => false,
            _ if root.zeta < 1.0 => {
                let (rises, evals) = self
                    .margin_rises_above(&root, &mut params, data, buf)
                    .map_err(RootErr::Solver)?;
                root.evals += evals;
                rises
            }
            _ => false,
        };
        if data.zeta != root.zeta {
            self.shape_data(root.zeta, data).map_err(RootErr::Solver)?;
        }
        Ok(root)
    }

    /// Whether the margin `M(ζ)` rises again between the root and the circle: on
    /// the branch that leaves the circle it decreases monotonically from `M(ζ*) = 0`
    /// to `M(1)`; a root on a range disconnected from the circle has above it the
    /// hump of a range that vanished (docs/validation.md). Uses the margins the
    /// search already evaluated above the root and fills the gaps wider than
    /// [`BRANCH_SCAN_STEP`] (with the root's binding angle as the scan's hint, as the
    /// search does). Returns the answer and the number of extra evaluations.
    fn margin_rises_above<P>(
        &self,
        root: &Root,
        params: &mut P,
        data: &mut ShapeData,
        buf: &mut [f64],
    ) -> Result<(bool, usize), SolverError>
    where
        P: FnMut(&ShapeData) -> Result<MarginParams, SolverError>,
    {
        let z0 = root.zeta;
        let mut known: Vec<(f64, f64)> = std::iter::once((z0, 0.0))
            .chain(root.history.iter().copied().filter(|p| p.0 > z0 + 1e-12))
            .collect();
        known.sort_by(|a, b| a.0.total_cmp(&b.0));
        known.dedup_by(|a, b| a.0 == b.0);
        let hint = root.theta.is_finite().then_some(root.theta);
        let mut points = Vec::with_capacity(known.len() + 8);
        let mut evaluations = 0;
        for (k, &(za, ma)) in known.iter().enumerate() {
            points.push((za, ma));
            let last = k + 1 == known.len();
            let zb = if last { 1.0 } else { known[k + 1].0 };
            let gap = zb - za;
            if gap > BRANCH_SCAN_STEP {
                let pieces = (gap / BRANCH_SCAN_STEP).ceil() as usize;
                let through = if last { pieces } else { pieces - 1 };
                for j in 1..=through {
                    let z = (za + gap * j as f64 / pieces as f64).min(1.0);
                    self.shape_data(z, data)?;
                    let mp = params(data)?;
                    points.push((z, self.margin(data, mp, hint, buf).0));
                    evaluations += 1;
                }
            }
        }
        let rises = points.windows(2).any(|w| w[1].1 > w[0].1 + 1e-9);
        Ok((rises, evaluations))
    }

    // ---------------------------- steady --------------------------------

    /// Steady sliding at `Pe0` (MODEL.md §7 "Steady sliding"): the largest
    /// admissible `ζ` with `ā_s(ζ)` from `ā⁴E + ā⁵Pe0 L = π/2`.
    ///
    /// Domain: `0 ≤ Pe0 ≤ 100`. Circle (`ζ = 1`, `ā_s = 1`) iff `Pe0 ≤ 1`.
    ///
    /// A cold solve: see [`Self::steady_from`] for the warm-started one.
    pub fn steady(&self, pe0: f64) -> Result<SteadyState, SolverError> {
        self.steady_impl(pe0, None)
    }

    /// [`Self::steady`] started from an explicit `hint` (typically the solution
    /// at a nearby `Pe0`, e.g. the previous point of a sweep). `None` gives a
    /// cold solve. The answer differs from the cold one only within the ζ root
    /// tolerance (`zeta_tolerance`); a poor hint only costs evaluations.
    pub fn steady_from(
        &self,
        pe0: f64,
        hint: Option<&SteadyState>,
    ) -> Result<SteadyState, SolverError> {
        self.steady_impl(pe0, hint.and_then(Warm::from_steady_opt))
    }

    fn steady_impl(&self, pe0: f64, warm: Option<Warm>) -> Result<SteadyState, SolverError> {
        check_pe0(pe0)?;
        let w = self.config.edge_band;
        let mut data = self.empty_data();
        let mut buf = vec![0.0; self.config.harmonics + 5];
        let no_radius = SolverError::RootNotConverged {
            pe0,
            abar: None,
            what: "steady radius",
        };
        let root = if pe0 <= 1.0 {
            Root::circle()
        } else {
            // Initial step from the near-circle estimate 1 − ζ² ≈ 2(Pe0 − 1) w̄, i.e.
            // 1 − ζ ≈ (Pe0 − 1) w̄; the converged roots lie 1.0–1.25 times beyond it
            // (Pe0 = 3…15, docs/validation.md), so the first trial is just short of it.
            let step = (1.1 * (pe0 - 1.0) * w).min(0.5) + 1e-4;
            let mut abar_guess = 1.0;
            let res = self.solve_root(
                |d| {
                    let abar = steady_radius(d, pe0, abar_guess).ok_or(no_radius.clone())?;
                    abar_guess = abar;
                    Ok(MarginParams {
                        a: abar * pe0,
                        b: 0.0,
                        depth: w / abar,
                    })
                },
                step,
                warm.filter(|w| w.zeta < 1.0),
                &mut data,
                &mut buf,
            );
            match res {
                Ok(r) => r,
                Err(RootErr::NoAdmissible) => {
                    return Err(SolverError::NoAdmissibleShape {
                        pe0,
                        abar: None,
                        zeta_min: self.config.zeta_min,
                    })
                }
                Err(RootErr::Solver(e)) => return Err(e),
            }
        };
        let zeta = root.zeta;
        if data.zeta != zeta {
            self.shape_data(zeta, &mut data)?;
        }
        let abar = steady_radius(&data, pe0, 1.0).ok_or(no_radius)?;
        let d = self.derived(abar, pe0, &data);
        Ok(SteadyState {
            pe0,
            abar,
            zeta,
            friction_ratio: d.friction_ratio,
            dissipation_integral: d.dissipation_integral,
            area_ratio: d.area_ratio,
            lift: d.lift,
            elastic_load: d.elastic_load,
            evaluations: root.evals,
            binding_angle: root.theta,
            margin_slope: root.slope,
            disconnected_branch: root.disconnected,
        })
    }

    /// The derived quantities of MODEL.md §7 for a contact of reduced radius `abar`
    /// with the shape in `data`, forces in units of `2F/π`: area
    /// `A/A0 = ā² Ā(ζ)/π`, dissipation integral `I` (P27), friction (P28), lift
    /// `ā⁵ Pe0 L(ζ)` and elastic load `ā⁴ E(ζ)`.
    fn derived(&self, abar: f64, pe0: f64, data: &ShapeData) -> Derived {
        let dissipation_integral = self.dissipation_of(data);
        let area_ratio = abar * abar * area_exact(data.zeta) / PI;
        Derived {
            friction_ratio: friction(area_ratio, dissipation_integral, pe0, abar),
            dissipation_integral,
            area_ratio,
            lift: abar.powi(5) * pe0 * data.l,
            elastic_load: abar.powi(4) * elastic_integral_exact(data.zeta),
        }
    }

    // ---------------------------- rate ----------------------------------

    /// Instantaneous transient solution at `(ā, Pe0)` (MODEL.md §7 "Transient
    /// sliding"): the largest admissible `ζ` with `ā̇(ζ)` from the force balance
    /// `ā̇ = (π/(2ā²) − ā²E − ā³Pe0 L)/(ā³K)`. The circle (`ā̇ = (ā⁻⁴ − 1)/(2ā)`,
    /// P29) is used iff `ā⁵Pe0 ≤ 1`.
    ///
    /// This is the right-hand side of `dā/dt̄ = ā̇(ā; Pe0)`; domain
    /// `0 < ā ≤ 10`, `0 ≤ Pe0 ≤ 100`.
    ///
    /// A cold solve: see [`Self::rate_from`] for the warm-started one (what an
    /// ODE integration uses, through [`RateWorkspace`]).
    pub fn rate(&self, abar: f64, pe0: f64) -> Result<RateState, SolverError> {
        self.rate_impl(abar, pe0, None)
    }

    /// [`Self::rate`] started from an explicit `hint` (a solution at a nearby
    /// `(ā, Pe0)`, e.g. the previous right-hand-side call of an ODE solver).
    /// `None` gives a cold solve. The answer differs from the cold one only within
    /// the ζ root tolerance.
    pub fn rate_from(
        &self,
        abar: f64,
        pe0: f64,
        hint: Option<&RateState>,
    ) -> Result<RateState, SolverError> {
        self.rate_impl(abar, pe0, hint.and_then(Warm::from_rate_opt))
    }

    fn rate_impl(&self, abar: f64, pe0: f64, warm: Option<Warm>) -> Result<RateState, SolverError> {
        check_pe0(pe0)?;
        if !(abar.is_finite() && abar > 0.0 && abar <= 10.0) {
            return Err(SolverError::InvalidRadius { abar });
        }
        let w = self.config.edge_band;
        let mut data = self.empty_data();
        let mut buf = vec![0.0; self.config.harmonics + 5];
        let circular = crate::circular::circle_admissible(abar, pe0);
        let rate_of = |d: &ShapeData| {
            let a2 = abar * abar;
            (FRAC_PI_2 / a2 - a2 * elastic_integral_exact(d.zeta) - a2 * abar * pe0 * d.l)
                / (a2 * abar * d.k)
        };
        let root = if circular {
            Root::circle()
        } else {
            let step = 0.5 * (2.0 * (abar * pe0 - abar.powi(-4)) * w / abar).min(0.5) + 1e-4;
            let res = self.solve_root(
                |d| {
                    Ok(MarginParams {
                        a: abar * pe0,
                        b: abar * rate_of(d),
                        depth: w / abar,
                    })
                },
                step,
                warm.filter(|w| w.zeta < 1.0),
                &mut data,
                &mut buf,
            );
            match res {
                Ok(r) => r,
                Err(RootErr::NoAdmissible) => {
                    return Err(SolverError::NoAdmissibleShape {
                        pe0,
                        abar: Some(abar),
                        zeta_min: self.config.zeta_min,
                    })
                }
                Err(RootErr::Solver(e)) => return Err(e),
            }
        };
        let zeta = root.zeta;
        if data.zeta != zeta {
            self.shape_data(zeta, &mut data)?;
        }
        let abar_dot = if zeta >= 1.0 {
            (abar.powi(-4) - 1.0) / (2.0 * abar)
        } else {
            rate_of(&data)
        };
        let d = self.derived(abar, pe0, &data);
        Ok(RateState {
            abar,
            pe0,
            abar_dot,
            zeta,
            friction_ratio: d.friction_ratio,
            dissipation_integral: d.dissipation_integral,
            area_ratio: d.area_ratio,
            lift: d.lift,
            elastic_load: d.elastic_load,
            evaluations: root.evals,
            binding_angle: root.theta,
            margin_slope: root.slope,
            disconnected_branch: root.disconnected,
        })
    }

    /// The normalized edge margin `M(ζ)` of the instantaneous state `(ā, Pe0)` at
    /// each of `zetas`, with `ā̇(ζ)` from the force balance (MODEL.md §7): the
    /// function whose largest non-negative point [`Self::rate`] selects. Full scans
    /// (no hints); for diagnostics, branch detection and tests. Returns `(M, ā̇)`.
    pub fn rate_margin_scan(
        &self,
        abar: f64,
        pe0: f64,
        zetas: &[f64],
    ) -> Result<Vec<(f64, f64)>, SolverError> {
        check_pe0(pe0)?;
        if !(abar.is_finite() && abar > 0.0 && abar <= 10.0) {
            return Err(SolverError::InvalidRadius { abar });
        }
        let mut data = self.empty_data();
        let mut buf = vec![0.0; self.config.harmonics + 5];
        zetas
            .iter()
            .map(|&z| {
                check_zeta(z)?;
                self.shape_data(z, &mut data)?;
                let a2 = abar * abar;
                let abar_dot = (FRAC_PI_2 / a2
                    - a2 * elastic_integral_exact(data.zeta)
                    - a2 * abar * pe0 * data.l)
                    / (a2 * abar * data.k);
                let mp = MarginParams {
                    a: abar * pe0,
                    b: abar * abar_dot,
                    depth: self.config.edge_band / abar,
                };
                Ok((self.margin(&data, mp, None, &mut buf).0, abar_dot))
            })
            .collect()
    }

    /// Margin `M(ζ)` of the edge criterion for given `(ā, ā̇, Pe0)` (for tests
    /// and diagnostics; full contour scan). Returns `(M, θ*)`.
    pub fn edge_margin(
        &self,
        abar: f64,
        abar_dot: f64,
        pe0: f64,
        zeta: f64,
    ) -> Result<(f64, f64), SolverError> {
        check_zeta(zeta)?;
        let mut data = self.empty_data();
        self.shape_data(zeta, &mut data)?;
        let mut buf = vec![0.0; self.config.harmonics + 5];
        let mp = MarginParams {
            a: abar * pe0,
            b: abar * abar_dot,
            depth: self.config.edge_band / abar,
        };
        Ok(self.margin(&data, mp, None, &mut buf))
    }

    // ---------------------------- fields --------------------------------

    /// `p̄`, `σ̄` and `ā²(1 − r̄²)` along `y = 0` from `x̄ = −ζ` to `x̄ = 1`
    /// (`points ≥ 2` samples; SI Fig. 1). Uses the direct shape solve.
    pub fn field_axis(
        &self,
        abar: f64,
        abar_dot: f64,
        pe0: f64,
        zeta: f64,
        points: usize,
    ) -> Result<FieldProfile, SolverError> {
        let sh = self.shape(zeta)?;
        let points = points.max(2);
        let mut out = FieldProfile {
            abar,
            abar_dot,
            pe0,
            zeta,
            x: Vec::with_capacity(points),
            pressure: Vec::with_capacity(points),
            stress: Vec::with_capacity(points),
            elastic: Vec::with_capacity(points),
        };
        for k in 0..points {
            let x = -zeta + (1.0 + zeta) * k as f64 / (points - 1) as f64;
            let (r, th) = if x < 0.0 { (-x, PI) } else { (x, 0.0) };
            let (p, s, e) = point_fields(&sh, abar, abar_dot, pe0, r, th);
            out.x.push(x);
            out.pressure.push(p);
            out.stress.push(s);
            out.elastic.push(e);
        }
        Ok(out)
    }

    /// Fields on an `nx × ny` grid over `x̄ ∈ [−ζ, 1]`, `ȳ ∈ [−1, 1]`;
    /// points outside the contact are flagged `inside = false` with zero values.
    pub fn field_grid(
        &self,
        abar: f64,
        abar_dot: f64,
        pe0: f64,
        zeta: f64,
        nx: usize,
        ny: usize,
    ) -> Result<FieldGrid, SolverError> {
        let sh = self.shape(zeta)?;
        let (nx, ny) = (nx.max(2), ny.max(2));
        let x: Vec<f64> = (0..nx)
            .map(|i| -zeta + (1.0 + zeta) * i as f64 / (nx - 1) as f64)
            .collect();
        let y: Vec<f64> = (0..ny)
            .map(|j| -1.0 + 2.0 * j as f64 / (ny - 1) as f64)
            .collect();
        let mut g = FieldGrid {
            abar,
            abar_dot,
            pe0,
            zeta,
            inside: Vec::with_capacity(nx * ny),
            pressure: Vec::with_capacity(nx * ny),
            stress: Vec::with_capacity(nx * ny),
            elastic: Vec::with_capacity(nx * ny),
            x: x.clone(),
            y: y.clone(),
        };
        for &yy in &y {
            for &xx in &x {
                let r = xx.hypot(yy);
                let th = yy.atan2(xx);
                let inside = r <= sh.radius(th) * (1.0 + 1e-12);
                let (p, s, e) = if inside {
                    point_fields(&sh, abar, abar_dot, pe0, r, th)
                } else {
                    (0.0, 0.0, 0.0)
                };
                g.inside.push(inside);
                g.pressure.push(p);
                g.stress.push(s);
                g.elastic.push(e);
            }
        }
        Ok(g)
    }
}

/// `(p̄, σ̄, ā²(1 − r̄²))` at a reduced point (P26, P22).
fn point_fields(
    sh: &ContactShape,
    abar: f64,
    abar_dot: f64,
    pe0: f64,
    r: f64,
    th: f64,
) -> (f64, f64, f64) {
    let a3 = abar.powi(3);
    let p = a3 * (pe0 * sh.g_adv(r, th) + abar_dot * sh.g_ind(r, th));
    let e = abar * abar * (1.0 - r * r);
    (p, p + e, e)
}

/// `Ft/F = √(8/(3π)) (A/A0) √(I Pe0) ā^{5/2}` (P28).
fn friction(area_ratio: f64, i: f64, pe0: f64, abar: f64) -> f64 {
    (8.0 / (3.0 * PI)).sqrt() * area_ratio * (i.max(0.0) * pe0).sqrt() * abar.powf(2.5)
}

fn check_pe0(pe0: f64) -> Result<(), SolverError> {
    if pe0.is_finite() && (0.0..=100.0).contains(&pe0) {
        Ok(())
    } else {
        Err(SolverError::InvalidPeclet { pe0 })
    }
}

fn check_zeta(zeta: f64) -> Result<(), SolverError> {
    if zeta.is_finite() && zeta > 0.0 && zeta <= 1.0 {
        Ok(())
    } else {
        Err(SolverError::InvalidZeta { zeta })
    }
}

/// Steady radius from `ā⁴E + ā⁵Pe0 L = π/2` (safeguarded Newton, bracket `[0, ā_hi]`).
fn steady_radius(d: &ShapeData, pe0: f64, guess: f64) -> Option<f64> {
    let e = elastic_integral_exact(d.zeta);
    let c = pe0 * d.l;
    let f = |a: f64| a.powi(4) * e + a.powi(5) * c - FRAC_PI_2;
    let df = |a: f64| 4.0 * a.powi(3) * e + 5.0 * a.powi(4) * c;
    let mut lo = 0.0;
    let mut hi = (FRAC_PI_2 / e).powf(0.25) * 1.5;
    if f(hi) < 0.0 {
        return None;
    }
    if c >= 0.0 {
        hi = hi.min((FRAC_PI_2 / e).powf(0.25) * (1.0 + 1e-12));
    }
    let mut x = guess.clamp(lo + 1e-3, hi);
    for _ in 0..100 {
        let fx = f(x);
        if fx > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let step = fx / df(x);
        let mut xn = x - step;
        if !(xn > lo && xn < hi && xn.is_finite()) {
            xn = 0.5 * (lo + hi);
        }
        if (xn - x).abs() <= 1e-15 * x.max(1e-300) + 1e-16 {
            return Some(xn);
        }
        x = xn;
        if hi - lo < 1e-15 {
            return Some(x);
        }
    }
    None
}

/// Brent minimization of `f` on `[a, b]`; returns `(x*, f(x*))`.
fn brent_min<F: FnMut(f64) -> f64>(mut f: F, a: f64, b: f64, tol: f64, maxit: usize) -> (f64, f64) {
    const CG: f64 = 0.381_966_011_250_105;
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut x = a + CG * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = f(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..maxit {
        let xm = 0.5 * (a + b);
        let tol1 = tol + 1e-12 * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let etemp = e;
            if p.abs() < (0.5 * q * etemp).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = CG * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = f(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if fu <= fv || v == x || v == w {
                v = u;
                fv = fu;
            }
        }
    }
    // Also compare the endpoints (minimum may sit on the boundary).
    let fa = f(a);
    let fb = f(b);
    if fa < fx && fa <= fb {
        (a, fa)
    } else if fb < fx {
        (b, fb)
    } else {
        (x, fx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::sync::OnceLock;

    fn model() -> &'static NumericalModel {
        static M: OnceLock<NumericalModel> = OnceLock::new();
        M.get_or_init(|| NumericalModel::new(NumericalConfig::default()).unwrap())
    }

    fn close(a: f64, b: f64, abs: f64, rel: f64) -> bool {
        (a - b).abs() <= abs + rel * b.abs()
    }

    #[test]
    fn send_sync() {
        fn is<T: Send + Sync>() {}
        is::<NumericalModel>();
    }

    #[test]
    fn edge_scope_parse_and_default() {
        assert_eq!(EdgeScope::default(), EdgeScope::Contour);
        assert_eq!("Axis".parse::<EdgeScope>().unwrap(), EdgeScope::Axis);
        assert_eq!("contour".parse::<EdgeScope>().unwrap(), EdgeScope::Contour);
        assert!("rim".parse::<EdgeScope>().is_err());
    }

    #[test]
    fn config_validation() {
        assert!(NumericalConfig::default().validate().is_ok());
        let bad = NumericalConfig {
            harmonics: 0,
            ..Default::default()
        };
        assert!(matches!(
            bad.validate(),
            Err(SolverError::InvalidConfig {
                option: "harmonics",
                ..
            })
        ));
        let bad = NumericalConfig {
            edge_band: f64::NAN,
            ..Default::default()
        };
        assert!(NumericalModel::new(bad).is_err());
        let bad = NumericalConfig {
            edge_band: -0.1,
            ..Default::default()
        };
        assert!(bad.validate().is_err());
    }

    #[test]
    fn invalid_inputs() {
        let m = model();
        assert!(matches!(
            m.steady(-1.0),
            Err(SolverError::InvalidPeclet { .. })
        ));
        assert!(matches!(
            m.steady(f64::NAN),
            Err(SolverError::InvalidPeclet { .. })
        ));
        assert!(matches!(
            m.steady(101.0),
            Err(SolverError::InvalidPeclet { .. })
        ));
        assert!(matches!(
            m.rate(0.0, 1.0),
            Err(SolverError::InvalidRadius { .. })
        ));
        assert!(matches!(m.shape(1.5), Err(SolverError::InvalidZeta { .. })));
    }

    #[test]
    fn circle_steady_for_small_peclet() {
        let m = model();
        for &pe in &[0.0, 0.3, 1.0] {
            let s = m.steady(pe).unwrap();
            assert_eq!(s.zeta, 1.0);
            assert!((s.abar - 1.0).abs() < 1e-14);
            let ft = 2f64.sqrt() / 3.0 * pe.sqrt();
            assert!(close(s.friction_ratio, ft, 1e-14, 1e-12));
            assert!((s.dissipation_integral - PI / 12.0).abs() < 1e-15);
        }
        let s = m.steady(1.05).unwrap();
        assert!(s.zeta < 1.0 && s.abar < 1.0);
    }

    #[test]
    fn circle_rate_threshold() {
        let m = model();
        for &(a, pe) in &[(0.5, 6.0), (0.3, 100.0), (0.9, 1.0), (1.2, 0.5), (0.7, 2.0)] {
            let r = m.rate(a, pe).unwrap();
            let circ = a.powi(5) * pe <= 1.0;
            assert_eq!(r.zeta == 1.0, circ, "a={a} pe={pe} zeta={}", r.zeta);
            if circ {
                let ad = (a.powi(-4) - 1.0) / (2.0 * a);
                assert!(close(r.abar_dot, ad, 1e-14, 1e-12));
                // Circle margin consistent with ā⁵Pe0 ≤ 1.
                let (mg, _) = m.edge_margin(a, ad, pe, 1.0).unwrap();
                assert!(mg >= -1e-9, "{mg}");
            }
        }
        // Just above the threshold the circle is not admissible.
        let a: f64 = 0.8;
        let pe = 1.001 / a.powi(5);
        let ad = (a.powi(-4) - 1.0) / (2.0 * a);
        assert!(m.edge_margin(a, ad, pe, 1.0).unwrap().0 < 0.0);
        assert!(m.rate(a, pe).unwrap().zeta < 1.0);
    }

    #[test]
    fn steady_force_balance() {
        let m = model();
        for &pe in &[1.5, 3.0, 6.0, 10.0, 15.0, 40.0] {
            let s = m.steady(pe).unwrap();
            assert!(
                (s.elastic_load + s.lift - FRAC_PI_2).abs() < 1e-9,
                "pe={pe}: {}",
                s.elastic_load + s.lift
            );
            assert!(s.zeta < 1.0 && s.zeta > 0.2);
            let rs = m.rate(s.abar, pe).unwrap();
            assert!(rs.abar_dot.abs() < 1e-7, "pe={pe}: {}", rs.abar_dot);
            // The returned ζ is admissible and a slightly larger one is not: the
            // steady margin at ζ' uses the steady radius ā_s(ζ') of ζ' (ā̇ = 0).
            let steady_margin = |z: f64| {
                let mut d = m.empty_data();
                m.shape_data(z, &mut d).unwrap();
                let a = steady_radius(&d, pe, s.abar).unwrap();
                m.edge_margin(a, 0.0, pe, z).unwrap().0
            };
            let at_root = steady_margin(s.zeta);
            assert!(at_root >= -1e-8, "pe={pe}: M(ζ={}) = {at_root:e}", s.zeta);
            let above = steady_margin(s.zeta + 1e-6);
            assert!(
                above < 0.0,
                "pe={pe}: ζ + 1e-6 = {} is admissible, M = {above:e}",
                s.zeta + 1e-6
            );
            // ... and so is every larger ζ (the largest admissible one, MODEL.md §7).
            for k in 1..=40 {
                let z = s.zeta + (1.0 - s.zeta) * k as f64 / 40.0;
                let mz = steady_margin(z);
                assert!(
                    mz < 0.0,
                    "pe={pe}: ζ = {z} > {} is admissible, M = {mz:e}",
                    s.zeta
                );
            }
            eprintln!(
                "pe={pe}: zeta={:.9} M(zeta)={at_root:.2e} M(zeta+1e-6)={above:.2e}",
                s.zeta
            );
        }
    }

    #[test]
    fn interpolated_table_matches_direct() {
        let m = model();
        for &z in &[0.31, 0.45, 0.62, 0.8, 0.9, 0.95, 0.97, 0.995] {
            let a = m.shape(z).unwrap();
            let b = m.shape_interpolated(z).unwrap();
            let mut worst = 0.0f64;
            for k in 0..40 {
                let th = PI * k as f64 / 39.0;
                for &s in &[0.0, 0.5, 0.9, 1.0] {
                    let r = s * a.radius(th);
                    worst = worst.max((a.g_adv(r, th) - b.g_adv(r, th)).abs());
                    worst = worst.max((a.g_ind(r, th) - b.g_ind(r, th)).abs());
                }
            }
            assert!(worst < 1e-10, "ζ={z}: fields {worst:e}");
            assert!(close(a.lift_integral, b.lift_integral, 1e-11, 1e-10));
            assert!(close(
                a.indentation_integral,
                b.indentation_integral,
                1e-11,
                1e-10
            ));
            assert!(close(
                a.dissipation_integral,
                b.dissipation_integral,
                1e-8,
                1e-7
            ));
        }
    }

    #[test]
    fn direct_and_interpolated_solves_agree() {
        let direct = NumericalModel::new(NumericalConfig {
            interpolate: false,
            ..Default::default()
        })
        .unwrap();
        let m = model();
        for &pe in &[3.0, 6.0, 10.0] {
            for _ in 0..10 {
                m.steady(pe).unwrap();
            }
            let a = direct.steady(pe).unwrap();
            let b = m.steady(pe).unwrap();
            assert!(close(a.zeta, b.zeta, 1e-9, 0.0), "{} {}", a.zeta, b.zeta);
            assert!(close(a.abar, b.abar, 1e-9, 0.0));
            assert!(close(a.friction_ratio, b.friction_ratio, 1e-8, 1e-7));
        }
    }

    #[test]
    fn fields_are_finite_and_consistent() {
        let m = model();
        let s = m.steady(6.0).unwrap();
        let prof = m.field_axis(s.abar, 0.0, 6.0, s.zeta, 201).unwrap();
        assert!((prof.x[0] + s.zeta).abs() < 1e-15 && (prof.x[200] - 1.0).abs() < 1e-15);
        assert!(prof
            .pressure
            .iter()
            .chain(&prof.stress)
            .all(|v| v.is_finite()));
        // p̄ vanishes at both ends of the axis; positive at the front inside.
        assert!(prof.pressure[0].abs() < 1e-4 && prof.pressure[200].abs() < 1e-4);
        assert!(prof.pressure[190] > 0.0 && prof.pressure[10] < 0.0);
        let g = m.field_grid(s.abar, 0.0, 6.0, s.zeta, 41, 31).unwrap();
        assert_eq!(g.inside.len(), 41 * 31);
        assert!(g
            .pressure
            .iter()
            .chain(&g.stress)
            .chain(&g.elastic)
            .all(|v| v.is_finite()));
        assert!(g.inside.iter().any(|&b| !b) && g.inside.iter().any(|&b| b));
    }

    #[test]
    fn axis_scope_is_less_restrictive() {
        let axis = NumericalModel::new(NumericalConfig {
            edge_scope: EdgeScope::Axis,
            ..Default::default()
        })
        .unwrap();
        let a = axis.steady(6.0).unwrap();
        let c = model().steady(6.0).unwrap();
        assert!(a.zeta >= c.zeta - 1e-9);
    }

    /// Steady `(ζ, ā_s, Ft/F)` at `Pe0` = 3, 6, 10 for `N` harmonics (direct solves,
    /// `6(N + 1)` collocation points, `q` quadrature points per quarter).
    fn convergence_rows(n: usize, q: usize) -> Vec<(f64, f64, f64)> {
        let m = NumericalModel::new(NumericalConfig {
            harmonics: n,
            collocation_points: 6 * (n + 1),
            theta_quadrature: q,
            interpolate: false,
            ..Default::default()
        })
        .unwrap();
        [3.0, 6.0, 10.0]
            .iter()
            .map(|&pe| {
                let s = m.steady(pe).unwrap();
                (s.zeta, s.abar, s.friction_ratio)
            })
            .collect()
    }

    /// What the convergence study claims (NumericalConfig docs, docs/validation.md §2):
    /// the change from N = 48 to 64 is smaller than from 16 to 24 (convergence), and the
    /// default N = 24 is within 2e-5 of N = 64 in ζ and ā_s (1e-4 in Ft/F).
    fn assert_converged(
        r16: &[(f64, f64, f64)],
        r24: &[(f64, f64, f64)],
        r48: &[(f64, f64, f64)],
        r64: &[(f64, f64, f64)],
    ) {
        for (i, pe) in [3.0, 6.0, 10.0].iter().enumerate() {
            let (a, b, c, d) = (r16[i], r24[i], r48[i], r64[i]);
            let coarse = ((a.0 - b.0).abs(), (a.1 - b.1).abs());
            let fine = ((c.0 - d.0).abs(), (c.1 - d.1).abs());
            assert!(
                fine.0 < coarse.0,
                "Pe0={pe}: ζ changes by {:e} (48→64) vs {:e} (16→24)",
                fine.0,
                coarse.0
            );
            assert!(
                fine.1 < coarse.1,
                "Pe0={pe}: ā_s changes by {:e} (48→64) vs {:e} (16→24)",
                fine.1,
                coarse.1
            );
            assert!(
                (b.0 - d.0).abs() < 2e-5,
                "Pe0={pe}: ζ(24) − ζ(64) = {:e}",
                b.0 - d.0
            );
            assert!(
                (b.1 - d.1).abs() < 2e-5,
                "Pe0={pe}: ā_s(24) − ā_s(64) = {:e}",
                b.1 - d.1
            );
            assert!(
                close(b.2, d.2, 1e-4, 0.0),
                "Pe0={pe}: Ft/F(24) − Ft/F(64) = {:e}",
                b.2 - d.2
            );
        }
    }

    #[test]
    #[ignore = "prints the convergence table (markdown); run with --ignored --nocapture"]
    fn convergence_table() {
        println!("| N | colloc | quad | Pe0 | zeta | abar_s | Ft/F |");
        println!("|---|---|---|---|---|---|---|");
        let mut rows = std::collections::HashMap::new();
        for &(n, q) in &[
            (8, 32),
            (12, 32),
            (16, 48),
            (24, 48),
            (32, 48),
            (48, 64),
            (64, 96),
        ] {
            let r = convergence_rows(n, q);
            for (pe, s) in [3.0, 6.0, 10.0].iter().zip(&r) {
                println!(
                    "| {n} | {} | {q} | {pe} | {:.8} | {:.8} | {:.8} |",
                    6 * (n + 1),
                    s.0,
                    s.1,
                    s.2
                );
            }
            rows.insert(n, r);
        }
        assert_converged(&rows[&16], &rows[&24], &rows[&48], &rows[&64]);
    }

    /// The assertions of `convergence_table` without the printing (the four
    /// discretizations they need take well under a second).
    #[test]
    fn convergence_in_harmonics() {
        assert_converged(
            &convergence_rows(16, 48),
            &convergence_rows(24, 48),
            &convergence_rows(48, 64),
            &convergence_rows(64, 96),
        );
    }

    #[test]
    fn hinted_rate_matches_cold() {
        let m = NumericalModel::new(NumericalConfig::default()).unwrap();
        let s = m.steady_from(6.0, None).unwrap();
        let mut hint: Option<RateState> = None;
        for k in 0..60 {
            let a = s.abar * (1.05 - 0.05 * k as f64 / 59.0);
            let h = m.rate_from(a, 6.0, hint.as_ref()).unwrap();
            let c = m.rate_from(a, 6.0, None).unwrap();
            let w = m.rate(a, 6.0).unwrap();
            for r in [&h, &w] {
                assert!(
                    (r.zeta - c.zeta).abs() < 1e-10,
                    "a={a}: {} {}",
                    r.zeta,
                    c.zeta
                );
                assert!((r.abar_dot - c.abar_dot).abs() < 1e-10, "a={a}");
                assert!(close(r.friction_ratio, c.friction_ratio, 1e-10, 1e-9));
            }
            assert!(h.binding_angle.is_finite() && h.margin_slope < 0.0);
            hint = Some(h);
        }
        // A poor hint (other ā, other Pe0) costs evaluations, not accuracy.
        let far = m.rate_from(0.8, 12.0, None).unwrap();
        for &(a, pe) in &[(0.9, 6.0), (1.1, 3.0), (0.6, 30.0)] {
            let c = m.rate_from(a, pe, None).unwrap();
            let h = m.rate_from(a, pe, Some(&far)).unwrap();
            assert!((h.zeta - c.zeta).abs() < 1e-10 && (h.abar_dot - c.abar_dot).abs() < 1e-10);
        }
        // Circle hint or circle answer.
        let circ = m.rate_from(0.5, 6.0, None).unwrap();
        assert_eq!(circ.zeta, 1.0);
        let h = m.rate_from(0.9, 6.0, Some(&circ)).unwrap();
        assert!((h.zeta - m.rate_from(0.9, 6.0, None).unwrap().zeta).abs() < 1e-10);
        assert_eq!(m.rate_from(0.5, 6.0, Some(&h)).unwrap(), circ);
    }

    #[test]
    fn hinted_steady_matches_cold() {
        let m = NumericalModel::new(NumericalConfig::default()).unwrap();
        let pes: Vec<f64> = (0..40).map(|k| 0.5 + 14.5 * k as f64 / 39.0).collect();
        let sweep = crate::stiction::steady_sweep(&m, &pes, &|| {});
        for (pe, r) in pes.iter().zip(&sweep) {
            let r = r.as_ref().unwrap();
            let c = m.steady_from(*pe, None).unwrap();
            let w = m.steady(*pe).unwrap();
            for x in [r, &w] {
                assert!((x.zeta - c.zeta).abs() < 1e-10, "pe={pe}");
                assert!((x.abar - c.abar).abs() < 1e-10, "pe={pe}");
                assert!(close(x.friction_ratio, c.friction_ratio, 1e-10, 1e-9));
            }
        }
        let far = m.steady_from(14.0, None).unwrap();
        let c = m.steady_from(2.0, None).unwrap();
        let h = m.steady_from(2.0, Some(&far)).unwrap();
        assert!((h.zeta - c.zeta).abs() < 1e-10 && (h.abar - c.abar).abs() < 1e-10);
    }

    /// Issue 8, item 7: at Pe0 = 10 above the steady radius the largest admissible ζ
    /// jumped, with no word, from the range that leaves the circle (ζ ≈ 0.75 at
    /// ā = 0.9425) to a disconnected one (ζ ≈ 0.35 at ā = 0.945). The jump is
    /// flagged — on cold solves, along a warm-started path, by the definition checked
    /// on a dense scan of M — and nowhere on the branch from the circle.
    #[test]
    fn disconnected_branch_is_flagged() {
        let m = model();
        let near = m.rate(0.9425, 10.0).unwrap();
        assert!(!near.disconnected_branch && near.zeta > 0.7, "{near:?}");
        let far = m.rate(0.945, 10.0).unwrap();
        assert!(far.disconnected_branch && far.zeta < 0.4, "{far:?}");
        for (abar, expected) in [
            (0.9, false),
            (0.93, false),
            (0.9425, false),
            (0.945, true),
            (0.97, true),
        ] {
            let r = m.rate(abar, 10.0).unwrap();
            let zs: Vec<f64> = (0..=400)
                .map(|j| (r.zeta + (1.0 - r.zeta) * j as f64 / 400.0).min(1.0))
                .collect();
            let scan = m.rate_margin_scan(abar, 10.0, &zs).unwrap();
            assert!(scan[0].0 >= -1e-9, "abar {abar}: M(zeta*) = {}", scan[0].0);
            let rises = scan.windows(2).any(|w| w[1].0 > w[0].0 + 1e-9);
            assert_eq!(rises, expected, "abar {abar}: dense scan");
            // and ζ* is the largest admissible ζ on that grid
            assert!(
                scan[1..].iter().all(|v| v.0 < 0.0),
                "abar {abar}: admissible above"
            );
            assert_eq!(r.disconnected_branch, expected, "abar {abar}: flag");
        }
        // warm-started along a path across the jump, both ways: the cold flags
        for direction in [1.0, -1.0] {
            let mut hint: Option<RateState> = None;
            for k in 0..=16 {
                let abar = if direction > 0.0 {
                    0.93 + 0.0025 * k as f64
                } else {
                    0.97 - 0.0025 * k as f64
                };
                let warm = m.rate_from(abar, 10.0, hint.as_ref()).unwrap();
                let cold = m.rate(abar, 10.0).unwrap();
                assert_eq!(
                    warm.disconnected_branch, cold.disconnected_branch,
                    "abar {abar}, direction {direction}: warm {warm:?} cold {cold:?}"
                );
                assert!((warm.zeta - cold.zeta).abs() < 1e-9, "abar {abar}");
                hint = Some(warm);
            }
        }
        // steady states lie on the branch from the circle
        for pe in [1.5, 3.0, 6.0, 10.0, 15.0, 20.0, 25.0] {
            assert!(!m.steady(pe).unwrap().disconnected_branch, "Pe0 {pe}");
        }
    }

    /// Issue 8: a model used to keep warm starts behind a mutex and to build its
    /// table lazily after the 40th solve, so answers depended on call history (at
    /// ~1e-10). A fresh model and one that has solved many other states give the
    /// same bits.
    #[test]
    fn answers_do_not_depend_on_call_history() {
        let used = NumericalModel::new(NumericalConfig::default()).unwrap();
        for k in 0..200 {
            let pe = 1.5 + 0.07 * k as f64;
            used.steady(pe).unwrap();
            let _ = used.rate(0.9, pe);
        }
        for &pe in &[1.5, 6.0, 12.0] {
            let fresh = NumericalModel::new(NumericalConfig::default()).unwrap();
            assert_eq!(
                fresh.steady(pe).unwrap(),
                used.steady(pe).unwrap(),
                "pe={pe}"
            );
            let a = 0.95 * fresh.steady(pe).unwrap().abar;
            assert_eq!(
                fresh.rate(a, pe).unwrap(),
                used.rate(a, pe).unwrap(),
                "pe={pe}"
            );
        }
    }

    /// A sweep depends on its set of Péclet numbers only: forward, backward,
    /// shuffled, on 1 or 2 threads, twice in a row — the same bits for each value.
    #[test]
    fn sweeps_are_bit_identical_in_any_order_and_on_any_thread_count() {
        let m = model();
        let forward: Vec<f64> = (0..61).map(|k| 0.5 + 19.5 * k as f64 / 60.0).collect();
        let reference = crate::stiction::steady_sweep(m, &forward, &|| {});
        let by_value = |pes: &[f64], results: &[Result<SteadyState, crate::ModelError>]| {
            let mut v: Vec<(u64, SteadyState)> = pes
                .iter()
                .zip(results)
                .map(|(p, r)| (p.to_bits(), r.clone().unwrap()))
                .collect();
            v.sort_by_key(|(p, _)| *p);
            v
        };
        let expected = by_value(&forward, &reference);
        let backward: Vec<f64> = forward.iter().rev().copied().collect();
        // a fixed permutation (multiplicative step coprime with 61)
        let shuffled: Vec<f64> = (0..61).map(|k| forward[(k * 17) % 61]).collect();
        for pes in [&forward, &backward, &shuffled] {
            for threads in [1, 2] {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let results = pool.install(|| crate::stiction::steady_sweep(m, pes, &|| {}));
                assert_eq!(by_value(pes, &results), expected, "{threads} threads");
                for (p, r) in pes.iter().zip(&results) {
                    assert_eq!(r.as_ref().unwrap().pe0, *p);
                }
            }
        }
    }

    /// The checked-in table of the default discretization is what a fresh build
    /// gives (regenerate it with `cargo run -p poroslide --example shape_table`).
    #[test]
    fn checked_in_table_matches_a_fresh_build() {
        let config = NumericalConfig::default();
        let checked_in =
            ShapeTable::from_bytes(DEFAULT_TABLE_BYTES).expect("data/shape_table.bin parses");
        assert_eq!(checked_in.key, TableKey::of(&config), "stale key");
        let bytes = NumericalModel::fresh_table_bytes(&config).unwrap();
        let fresh = ShapeTable::from_bytes(&bytes).unwrap();
        assert_eq!(fresh.panels.len(), checked_in.panels.len());
        for (a, b) in fresh.panels.iter().zip(&checked_in.panels) {
            assert_eq!(a.degree, b.degree, "panel [{}, {}]", a.lo, a.hi);
            let scale = b.coef.iter().fold(1e-300f64, |m, c| m.max(c.abs()));
            for (x, y) in a.coef.iter().zip(&b.coef) {
                assert!(
                    (x - y).abs() <= 1e-13 * scale,
                    "panel [{}, {}]: {x} vs {y}",
                    a.lo,
                    a.hi
                );
            }
        }
        // the default model uses it
        let m = NumericalModel::new(config.clone()).unwrap();
        assert!(Arc::ptr_eq(
            m.table.as_ref().unwrap(),
            &ShapeTable::for_key(&m.solver, TableKey::of(&config)).unwrap()
        ));
    }

    /// Another band or scope reuses the table and answers as a model built from
    /// scratch with that configuration does.
    #[test]
    fn with_edge_reuses_the_table() {
        let base = NumericalModel::new(NumericalConfig {
            harmonics: 12,
            collocation_points: 78,
            ..NumericalConfig::default()
        })
        .unwrap();
        let other = base.with_edge(0.02, EdgeScope::Axis).unwrap();
        assert!(Arc::ptr_eq(
            base.table.as_ref().unwrap(),
            other.table.as_ref().unwrap()
        ));
        let scratch = NumericalModel::new(NumericalConfig {
            edge_band: 0.02,
            edge_scope: EdgeScope::Axis,
            ..base.config().clone()
        })
        .unwrap();
        assert_eq!(other.steady(6.0).unwrap(), scratch.steady(6.0).unwrap());
        assert!(base.with_edge(-1.0, EdgeScope::Axis).is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

        #[test]
        fn steady_is_a_fixed_point_and_rate_sign(pe in 1.2f64..40.0, frac in 0.02f64..0.3) {
            let m = model();
            let s = m.steady(pe).unwrap();
            let r0 = m.rate(s.abar, pe).unwrap();
            prop_assert!(r0.abar_dot.abs() < 1e-7);
            let below = m.rate(s.abar * (1.0 - frac), pe).unwrap();
            prop_assert!(below.abar_dot > 0.0, "below {}", below.abar_dot);
            let mut states = vec![r0, below];
            // Above ā_s at large Pe0 no shape may be admissible (documented).
            match m.rate(s.abar * (1.0 + frac), pe) {
                Ok(above) => {
                    prop_assert!(above.abar_dot < 0.0, "above {}", above.abar_dot);
                    states.push(above);
                }
                Err(SolverError::NoAdmissibleShape { .. }) => {}
                Err(e) => prop_assert!(false, "{e}"),
            }
            for st in &states {
                prop_assert!(st.friction_ratio > 0.0 && st.friction_ratio.is_finite());
                prop_assert!(st.zeta.is_finite() && st.lift.is_finite() && st.elastic_load.is_finite());
            }
            prop_assert!(s.friction_ratio > 0.0);
        }

        #[test]
        fn rate_is_finite(a in 0.05f64..1.6, pe in 0.0f64..100.0) {
            match model().rate(a, pe) {
                Ok(r) => {
                    prop_assert!(r.abar_dot.is_finite() && r.zeta > 0.0 && r.zeta <= 1.0);
                    prop_assert!(r.friction_ratio >= 0.0 && r.friction_ratio.is_finite());
                }
                Err(SolverError::NoAdmissibleShape { .. }) => {}
                Err(e) => prop_assert!(false, "{e}"),
            }
        }
    }
}
