//! The knobs of a transient integration (MODEL.md §7, "Transient sliding"): its
//! tolerances, its bound on the work, and the method of a transient without a closed
//! form. Shared by the integration ([`super::transient`]) and the relaxation
//! quadrature, which therefore do not import each other's types.

use serde::{Deserialize, Serialize};

/// Solver knobs of the transient integration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct IntegratorConfig {
    /// Relative tolerance of the adaptive step control (default 1e-7: the radius to
    /// ~1e-7 relative, 10 pm on a 100 µm contact, four orders below optical
    /// resolution; tighten it for convergence studies).
    pub relative_tolerance: f64,
    /// Absolute tolerance on `ā` (default 1e-9).
    pub absolute_tolerance: f64,
    /// Use a model's closed form when it has one (default true). Off, every model is
    /// integrated numerically — the way to check closed forms against the ODE.
    pub use_closed_forms: bool,
    /// Cap on the adaptive steps (or quadrature panels) of one integration, accepted
    /// or rejected (default 1 000 000): a bound on the work, reached only by a stiff
    /// or ill-posed rate; exceeding it is an error naming Pe0, the starting ā and the
    /// time reached.
    pub max_steps: usize,
    /// How a transient without a closed form is computed (default
    /// [`TransientMethod::Quadrature`]).
    pub method: TransientMethod,
    /// The most contact states solved per protocol segment (default 1024). A segment
    /// with more samples than this (a long, densely sampled record) takes its
    /// friction, area, ζ, lift and elastic load from a cubic interpolant in `ā`
    /// through this many solved states (`dynamics::sampling`); its radii still come
    /// from the integrator at every sample. `usize::MAX` solves every sample.
    pub max_solved_states: usize,
}

/// How [`super::transient::evolve`] computes a transient that has no closed form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TransientMethod {
    /// The relaxation towards the steady radius as a quadrature of `dt̄ = dā/ā̇` in the
    /// logarithm of the distance to the fixed point, on Gauss–Legendre panels with the
    /// same tolerances (`relaxation.rs`); falls back to [`Self::RungeKutta`] where it
    /// does not apply (no stable fixed point in the direction of the flow).
    #[default]
    Quadrature,
    /// Adaptive Runge–Kutta integration of `dā/dt̄` by Verner's 6(5) pair (RKV65e of
    /// the `differential-equations` crate), with its order-5 dense output at the
    /// output times.
    RungeKutta,
}

impl Default for IntegratorConfig {
    fn default() -> Self {
        IntegratorConfig {
            relative_tolerance: 1e-7,
            absolute_tolerance: 1e-9,
            use_closed_forms: true,
            max_steps: 1_000_000,
            method: TransientMethod::Quadrature,
            max_solved_states: 1024,
        }
    }
}

#[cfg(test)]
impl IntegratorConfig {
    /// Tolerances 1e-10 (relative) and 1e-12 with `method`: the reference of the tests'
    /// comparisons between methods and with closed forms.
    pub(crate) fn reference(method: TransientMethod) -> Self {
        IntegratorConfig {
            relative_tolerance: 1e-10,
            absolute_tolerance: 1e-12,
            method,
            ..IntegratorConfig::default()
        }
    }
}
