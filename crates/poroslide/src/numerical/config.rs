//! Solver knobs of the numerical model: the discretization and the edge criterion
//! (band `w̄`, scope) of MODEL.md §7.

use super::*;

pub use crate::physics::edge::{EdgeCriterion, EdgeScope};

/// Discretization and criterion options of the numerical model (MODEL.md §7).
///
/// Defaults come from the convergence study (example `free_studies
/// si-convergence-table`, test `convergence_in_harmonics`): convergence in `N` is algebraic (≈ N⁻², from the curvature jump of
/// the contact line at θ = ±π/2); with `N = 24` the steady `ζ` and `ā_s` at
/// `Pe0 = 3…10` are within 2e-5 of the `N = 64` values, far below the model's
/// sensitivity to `edge_band`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NumericalConfig {
    /// Number of harmonics `N` (coefficients `α_0..α_N`). Default 24; ≥ 1.
    pub harmonics: usize,
    /// Collocation points on `θ ∈ [0, π]`. Default `6 (N + 1)` = 150; ≥ `N + 2`.
    pub collocation_points: usize,
    /// Gauss–Legendre points per quarter `[0, π/2]`, `[π/2, π]`. Default 48; ≥ 4.
    pub theta_quadrature: usize,
    /// The edge criterion (MODEL.md §7 item 3): band `edge_band` = 0.01 and scope
    /// `edge_scope` = contour by default, written flat under those names.
    #[serde(flatten)]
    pub edge: EdgeCriterion,
    /// Smallest ζ searched; below it [`SolverError::NoAdmissibleShape`]. Default 0.2.
    pub zeta_min: f64,
    /// Scale of the ζ root's search. Default 1e-11. The search locates the root
    /// within a quarter of a cell, the smallest power of two ≥ 16 × this tolerance
    /// (2⁻³² ≈ 2.3e-10 by default); a finish on that cell converges it to the last
    /// bits, so that its value does not depend on the search's hint.
    pub zeta_tolerance: f64,
    /// Contour sample angles per quarter for the band-minimum scan (uniform; ten
    /// more are clustered at the front–rear junction θ = π/2). Default 16; ≥ 2.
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
            edge: EdgeCriterion::default(),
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
        if crate::limits::HARMONICS
            .check(self.harmonics as u64)
            .is_err()
        {
            return bad("harmonics", self.harmonics as f64, "1 ≤ harmonics ≤ 100");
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
        self.edge.validate()?;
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
