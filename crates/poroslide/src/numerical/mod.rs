//! Steady and instantaneous-rate solvers of the non-circular contact model.
//!
//! MODEL.md §7: for a contact line with rear semi-axis `ζ` (see
//! [`crate::series`]) the pore pressure is `p̄ = ā³[Pe0 g_adv + ā̇ g_ind]`, the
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
//! used for the root solve is therefore the stress rescaled by the footprint's
//! local depth, `M(ζ) = min_{θ, 0≤d≤w̄/ā} m(ρ̄ − d, θ)/(1 − ρ̄ + d)`
//! ([`crate::physics::edge::band_margin`], the free line's margin too), which has
//! the same sign as `m` (so the same admissible set) and tends to the inward stress
//! gradient at the footprint's edge. The contour value of `m` is taken as its exact
//! value `1 − ρ̄²` (the least-squares residual on the contour is discarded).

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

use crate::model::state::ContactState;
use crate::numerics::brent_min;
use crate::physics::derived;
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::{Arc, OnceLock};

use serde::{Deserialize, Serialize};

use crate::series::{
    area_exact, contact_radius_at, elastic_integral_exact, ContactShape, ShapeSolver,
};

mod config;
mod criterion;
mod error;
mod fields;
mod root;
mod solve;
mod states;
mod table;
#[cfg(test)]
mod tests;

pub use config::{EdgeCriterion, EdgeScope, NumericalConfig};
pub use error::SolverError;
pub use states::EdgeMargin;
#[cfg(test)]
use table::DEFAULT_TABLE_BYTES;
use table::{Columns, ShapeData, ShapeTable, TableKey};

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
    /// The series solver of the configuration's discretization, made at its first use:
    /// a model whose ζ table is the checked-in one solves no shape directly (building
    /// the solver, a QR factor and a quadrature rule, costs more than a steady state).
    solver: OnceLock<ShapeSolver>,
    /// `None` when the configuration asks for direct solves (`interpolate = false`).
    table: Option<Arc<ShapeTable>>,
    /// Sample angles for the band-minimum scan, `cos nθ` (n = 0..N) and `sin θ` at
    /// them.
    samples: Vec<f64>,
    sample_cos: Vec<f64>,
    sample_sin: Vec<f64>,
}

/// Warm-start data for the ζ root: a previous root, its binding angle and
/// the slope `dM/dζ` of the margin there (where it was estimated).
#[derive(Debug, Clone, Copy)]
struct Warm {
    zeta: f64,
    disconnected: bool,
    theta: f64,
    slope: Option<f64>,
}

impl Warm {
    /// The warm start a previous state gives: a non-circular root with its binding
    /// angle (a circle or a state without one is no guide to the root).
    fn from_state(s: &ContactState) -> Option<Self> {
        let theta = s.binding_angle?;
        (s.zeta.is_finite() && s.zeta > 0.0 && s.zeta < 1.0 && theta.is_finite()).then_some(Self {
            zeta: s.zeta,
            disconnected: s.disconnected_branch,
            theta,
            slope: s.margin_slope,
        })
    }
}

/// Result of the ζ root solve.
#[derive(Debug, Clone)]
struct Root {
    zeta: f64,
    evals: usize,
    /// The binding angle θ* at the root (`None` before any margin was evaluated).
    theta: Option<f64>,
    /// The slope `dM/dζ` at the root (`None` where no evaluation lies far enough
    /// from the root to estimate it).
    slope: Option<f64>,
    /// See [`ContactState::disconnected_branch`].
    disconnected: bool,
    /// The margins `(ζ, M)` evaluated by the search that found the root.
    history: Vec<(f64, f64)>,
}

impl Root {
    fn circle() -> Self {
        Self {
            zeta: 1.0,
            evals: 0,
            theta: Some(PI),
            slope: Some(0.0),
            disconnected: false,
            history: Vec::new(),
        }
    }

    /// Root `z` with the evaluation history `(ζ, M)`; the slope is the secant
    /// to the nearest evaluation at least 1e-7 away (`None` if there is none).
    fn new(z: f64, hist: &[(f64, f64)], theta: Option<f64>) -> Self {
        let nearest = |points: &mut dyn Iterator<Item = &(f64, f64)>| {
            points
                .min_by(|a, b| (a.0 - z).abs().total_cmp(&(b.0 - z).abs()))
                .copied()
        };
        let slope = nearest(&mut hist.iter()).and_then(|(_, mz)| {
            nearest(&mut hist.iter().filter(|p| (p.0 - z).abs() >= 1e-7))
                .map(|p| (p.1 - mz) / (p.0 - z))
        });
        Self {
            zeta: z,
            evals: hist.len(),
            theta,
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
    /// The bracket search took more than [`BRACKET_STEPS`] steps (its steps grow
    /// geometrically, so this means non-finite margins, not a slow search).
    Bracket,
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

/// Cap on the steps of the ζ bracket search (they grow ×2 or ×4 from ≥ 1e-9, so
/// ~40 suffice to cross [ζ_min, 1]).
const BRACKET_STEPS: usize = 200;

/// Contour samples clustered on each side of the junction θ = π/2, at
/// `π/2 ± h/2^k`, k = 1..=5, `h` the uniform spacing: with the default spacing
/// (π/32) the closest lies 3.1e-3 rad from the junction.
const JUNCTION_SAMPLES: usize = 5;

/// A hinted ζ root within this distance of its hint is on the hint's range.
const BRANCH_CONTINUITY: f64 = 0.05;

/// Cells [`NumericalModel::finish_root`] may move to a neighbour before the search
/// is redone with full-contour scans.
const FINISH_CELL_MOVES: usize = 2;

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
        let solver = OnceLock::new();
        let table = if config.interpolate {
            Some(ShapeTable::for_key(TableKey::of(&config), || {
                solver.get_or_init(|| series_solver(&config))
            })?)
        } else {
            None
        };
        let mut model = Self {
            config,
            solver,
            table,
            samples: Vec::new(),
            sample_cos: Vec::new(),
            sample_sin: Vec::new(),
        };
        model.set_samples();
        Ok(model)
    }

    /// The same discretization (and so the same ζ table, not rebuilt) with another
    /// edge criterion (MODEL.md §7 item 3). What a fit of the band uses at every
    /// residual evaluation.
    pub fn with_edge(&self, edge: EdgeCriterion) -> Result<Self, SolverError> {
        let config = NumericalConfig {
            edge,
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
        self.samples = match self.config.edge.scope {
            EdgeScope::Axis => vec![0.0, PI],
            EdgeScope::Contour => {
                // Uniform angles, plus angles clustered geometrically at the
                // front–rear junction θ = π/2 on both sides: the line's curvature
                // jumps there (MODEL.md §7), so the ray margin has a kink at π/2 and
                // can dip below zero in a band next to it narrower than the uniform
                // spacing (docs/validation.md §11).
                let j = self.config.contour_samples;
                let h = PI / (2 * j) as f64;
                let mut angles: Vec<f64> = (0..=2 * j)
                    .map(|k| {
                        if k == j {
                            FRAC_PI_2
                        } else {
                            PI * k as f64 / (2 * j) as f64
                        }
                    })
                    .chain((1..=JUNCTION_SAMPLES).flat_map(|k| {
                        let offset = h * 0.5f64.powi(k as i32);
                        [FRAC_PI_2 - offset, FRAC_PI_2 + offset]
                    }))
                    .collect();
                angles.sort_by(f64::total_cmp);
                angles.dedup();
                angles
            }
        };
        let n1 = self.config.harmonics + 1;
        self.sample_cos = Vec::with_capacity(self.samples.len() * n1);
        for &th in &self.samples {
            self.sample_cos
                .extend((0..n1).map(|n| (n as f64 * th).cos()));
        }
        self.sample_sin = self.samples.iter().map(|th| th.sin()).collect();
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
        Ok(ShapeTable::build_all(&series_solver(config), TableKey::of(config))?.to_bytes())
    }

    /// The configuration in use.
    pub fn config(&self) -> &NumericalConfig {
        &self.config
    }

    /// The series solver, made at the first direct shape solve.
    fn solver(&self) -> &ShapeSolver {
        self.solver.get_or_init(|| series_solver(&self.config))
    }

    /// Direct (non-interpolated) shape for `ζ ∈ (0, 1]`: least-squares series
    /// and shape integrals (MODEL.md §4, §7 item 1). Independent of `ā`, `Pe0`.
    pub fn shape(&self, zeta: f64) -> Result<ContactShape, SolverError> {
        check_zeta(zeta)?;
        Ok(self.solver().solve(zeta)?)
    }

    /// Shape from the interpolation table (for validation against [`Self::shape`]).
    pub fn shape_interpolated(&self, zeta: f64) -> Result<ContactShape, SolverError> {
        check_zeta(zeta)?;
        let mut d = self.empty_data(Columns::All);
        self.shape_data(zeta, &mut d)?;
        Ok(ContactShape {
            zeta,
            elastic_integral: elastic_integral_exact(zeta),
            lift_integral: d.l,
            indentation_integral: d.k,
            area: area_exact(zeta),
            dissipation_integral: self.dissipation_of(&d),
            residual_adv: None,
            residual_ind: None,
            alpha: d.alpha,
            beta: d.beta,
        })
    }

    /// Shape data before any evaluation, of which [`Self::shape_data`] computes
    /// `columns` (from the table; a direct solve gives them all).
    fn empty_data(&self, columns: Columns) -> ShapeData {
        let n1 = self.config.harmonics + 1;
        ShapeData {
            zeta: 1.0,
            alpha: Vec::with_capacity(n1),
            beta: Vec::with_capacity(n1),
            l: 0.0,
            k: PI,
            i: Some(PI / 12.0),
            columns,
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
            let (alpha, beta, _, _) = self.solver().coefficients(zeta)?;
            let (l, k) = self.solver().lift_and_indentation(zeta, &alpha, &beta);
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
            None => self.solver().dissipation(d.zeta, &d.alpha),
        }
    }
}

/// The series solver of `config`'s discretization (MODEL.md §7 item 1).
fn series_solver(config: &NumericalConfig) -> ShapeSolver {
    ShapeSolver::new(
        config.harmonics,
        config.collocation_points,
        config.theta_quadrature,
    )
}

fn check_pe0(pe0: f64) -> Result<(), SolverError> {
    Ok(derived::check_peclet(pe0)?)
}

fn check_zeta(zeta: f64) -> Result<(), SolverError> {
    if zeta.is_finite() && zeta > 0.0 && zeta <= 1.0 {
        Ok(())
    } else {
        Err(SolverError::InvalidZeta { zeta })
    }
}

/// Steady radius of the shape in `d` from `ā⁴E + ā⁵Pe0 L = π/2`
/// ([`derived::steady_radius`]).
fn steady_radius(d: &ShapeData, pe0: f64, guess: f64) -> Option<f64> {
    derived::steady_radius(elastic_integral_exact(d.zeta), pe0 * d.l, guess)
}
