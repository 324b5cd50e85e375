//! What a contact model is, for the protocol simulation: given the reduced state
//! `(ā, Pe0)` it returns `dā/dt̄` and the friction (MODEL.md sections 5–7). The
//! protocol code (`protocol.rs`) drives any model through this trait and never
//! asks which one it is.

use std::f64::consts::PI;
use std::sync::Arc;

use serde::Serialize;
use thiserror::Error;

use crate::free::{FreeError, FreeModel, FreeState};
use crate::numerical::{NumericalModel, RateState, SolverError};
use crate::physics::approximate::{
    approximate_friction_ratio, approximate_radius_ratio, relaxation_time,
};
use crate::physics::circular::{
    circle_admissible_below, circular_friction_ratio, indentation_radius_from, indentation_rate,
    CircularError,
};

/// A model could not produce the state of the contact.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// Closed-form evaluation failed.
    #[error(transparent)]
    Circular(#[from] CircularError),
    /// The numerical model failed (no admissible shape, root not converged, …).
    #[error(transparent)]
    Numerical(#[from] SolverError),
    /// The free-contact-line model failed.
    #[error(transparent)]
    Free(#[from] FreeError),
    /// The state handed to the model is not physical.
    #[error("invalid contact state: abar = {abar}, pe0 = {pe0}")]
    InvalidState { abar: f64, pe0: f64 },
    /// A negative or non-finite Péclet number.
    #[error("invalid Péclet number Pe0 = {pe0}: expected finite Pe0 >= 0")]
    InvalidPeclet { pe0: f64 },
    /// The ODE integration of `dā/dt̄` failed.
    #[error(
        "integration of the contact radius failed at Pe0 = {pe0} from abar = {abar}: {reason}"
    )]
    Integration { pe0: f64, abar: f64, reason: String },
    /// The approximate model has no steady radius for this Péclet number.
    #[error("the approximate model needs the steady sliding radius at Pe0 = {pe0}")]
    MissingSteadyRadius { pe0: f64 },

    /// The computation was stopped through its [`crate::Interrupt`] before this
    /// state was solved.
    #[error("interrupted")]
    Interrupted,
}

/// The instantaneous state of the contact returned by a model, all reduced
/// (MODEL.md section 7, "Derived quantities": forces normalized by `2F/π`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactRate {
    /// `dā/dt̄`.
    pub abar_dot: f64,
    /// `Ft/F`.
    pub friction_ratio: f64,
    /// Rear semi-axis ratio of the contact line (1 for a circle).
    pub zeta: f64,
    /// Lift force `F̄_lift` (normalized by `2F/π`).
    pub lift: f64,
    /// Elastic load `F̄_el = ā⁴ ∬(1 − r̄²) r̄ dr̄ dθ` (normalized by `2F/π`).
    pub elastic_load: f64,
    /// The shape lies on an admissible range not connected to the circle
    /// (numerical model only; see [`crate::SteadyState::disconnected_branch`]).
    pub disconnected_branch: bool,
    /// Contact area over that of the equilibrium circle, `A/A0 = ā² Ā/π`
    /// (MODEL.md §7: `ā²` for a circle, `ā² (1 + ζ)/2` for the SI shape, the actual
    /// area for the free line); the `A` of the interfacial friction (§11).
    pub area_ratio: f64,
}

/// Caller-owned warm-start state for a sequence of rate evaluations at nearby states
/// (one ODE integration): the numerical model starts its ζ root search from the
/// previous solution held here. A model keeps no such state itself, so the same
/// sequence of calls with a fresh workspace gives the same bits, on any thread.
#[derive(Debug, Clone, Default)]
pub struct RateWorkspace {
    previous: Option<RateState>,
    free_previous: Option<Box<FreeState>>,
    /// Only `ā̇` is used (an ODE right-hand side): a model may skip what only the
    /// friction needs, and report NaN friction.
    rates_only: bool,
}

impl RateWorkspace {
    /// An empty workspace: the first evaluation is a cold solve.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty workspace for callers that use `abar_dot` only (an ODE right-hand
    /// side, as the transients use it): the same `abar_dot` bits as [`Self::new`];
    /// a model may skip what only the friction needs (the free line skips its
    /// dissipation integral) and report NaN friction.
    pub fn for_rates_only() -> Self {
        Self {
            rates_only: true,
            ..Self::default()
        }
    }
}

/// A contact model: the law `dā/dt̄ = f(ā; Pe0)` plus the friction it predicts.
///
/// Implementations must be thread-safe (sweeps and fits run them in parallel).
pub trait ContactModel: Send + Sync {
    /// Short name (`circular`, `approx`, `numerical`).
    fn name(&self) -> &'static str;

    /// The state of the contact at reduced radius `abar > 0` and Péclet number
    /// `pe0 ≥ 0` (on the current load's `a0` and `τ`).
    fn rate(&self, abar: f64, pe0: f64) -> Result<ContactRate, ModelError>;

    /// [`ContactModel::rate`] warm-started from (and updating) a caller-owned
    /// `workspace`; the answer differs from the cold one only within the model's
    /// solver tolerance. Models without iterative solves ignore the workspace.
    fn rate_with(
        &self,
        abar: f64,
        pe0: f64,
        workspace: &mut RateWorkspace,
    ) -> Result<ContactRate, ModelError> {
        let _ = workspace;
        self.rate(abar, pe0)
    }

    /// Closed-form propagation: the reduced radius after reduced time `dt_bar ≥ 0`
    /// at constant `pe0`, starting from `abar ≥ 0`. `None` when the model has no
    /// closed form (the protocol then integrates [`ContactModel::rate`]).
    fn propagate(&self, abar: f64, pe0: f64, dt_bar: f64) -> Option<Result<f64, ModelError>> {
        let _ = (abar, pe0, dt_bar);
        None
    }

    /// Radius below which the model *is* the circular indentation law (P29) at this
    /// Péclet number; used to start from first contact, where `dā/dt̄` is singular.
    fn circular_below(&self, pe0: f64) -> f64;

    /// The reduced steady sliding radius `ā_s(Pe0)`.
    fn steady_abar(&self, pe0: f64) -> Result<f64, ModelError>;

    /// A warning when `pe0` is outside the model's assumptions.
    fn validity_warning(&self, pe0: f64) -> Option<String> {
        let _ = pe0;
        None
    }
}

/// The circular model (MODEL.md section 5): `ā` follows the indentation law P29
/// whatever the sliding, friction from P36. Valid for `Pe0 ≤ 1`.
#[derive(Debug, Clone, Copy, Default)]
pub struct CircularModel;

impl ContactModel for CircularModel {
    fn name(&self) -> &'static str {
        "circular"
    }

    fn rate(&self, abar: f64, pe0: f64) -> Result<ContactRate, ModelError> {
        check_state(abar, pe0)?;
        Ok(ContactRate {
            abar_dot: indentation_rate(abar),
            friction_ratio: circular_friction_ratio(abar, pe0),
            zeta: 1.0,
            lift: 0.0,
            elastic_load: PI / 2.0 * abar.powi(4),
            disconnected_branch: false,
            area_ratio: abar * abar,
        })
    }

    fn propagate(&self, abar: f64, _pe0: f64, dt_bar: f64) -> Option<Result<f64, ModelError>> {
        Some(indentation_radius_from(abar, dt_bar).map_err(ModelError::from))
    }

    fn circular_below(&self, _pe0: f64) -> f64 {
        f64::INFINITY
    }

    fn steady_abar(&self, pe0: f64) -> Result<f64, ModelError> {
        check_peclet(pe0)?;
        Ok(1.0)
    }

    fn validity_warning(&self, pe0: f64) -> Option<String> {
        (pe0 > 1.0).then(|| {
            format!(
                "the circular model assumes Pe0 <= 1, but Pe0 = {pe0:.3}: the real contact lifts \
                 and shrinks; use --model approx or numerical"
            )
        })
    }
}

/// A rate needs `ā > 0` (the indentation law is singular at first contact, which
/// the protocol handles by the closed form) and a finite `Pe0 ≥ 0`.
fn check_state(abar: f64, pe0: f64) -> Result<(), ModelError> {
    if abar.is_finite() && abar > 0.0 && check_peclet(pe0).is_ok() {
        Ok(())
    } else {
        Err(ModelError::InvalidState { abar, pe0 })
    }
}

fn check_peclet(pe0: f64) -> Result<(), ModelError> {
    if pe0.is_finite() && pe0 >= 0.0 {
        Ok(())
    } else {
        Err(ModelError::InvalidPeclet { pe0 })
    }
}

/// The steady sliding state an approximate model relaxes to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyTarget {
    /// `ā_s = a_s/a0`.
    pub abar: f64,
    /// Steady `Ft/F`.
    pub friction_ratio: f64,
}

type SteadyFunction = dyn Fn(f64) -> Result<SteadyTarget, ModelError> + Send + Sync;

/// Where the approximate model gets its steady radius from.
#[derive(Clone)]
pub enum SteadySource {
    /// A measured or given reduced steady radius, used for every sliding state
    /// (`pe0 > 0`); the steady friction is then that of a circle of that radius (P36).
    Given {
        /// `ā_s`.
        abar: f64,
    },
    /// A function of `Pe0`, e.g. the numerical model's steady solution.
    Function(Arc<SteadyFunction>),
}

impl std::fmt::Debug for SteadySource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SteadySource::Given { abar } => write!(f, "Given {{ abar: {abar} }}"),
            SteadySource::Function(_) => f.write_str("Function(..)"),
        }
    }
}

/// The approximate high-Pe model (MODEL.md section 6, P31–P34): the lift is lumped
/// into a constant effective load `F_eq ≈ π E a_s⁴/(4 R e0)` reached as soon as
/// sliding starts, so `ã = a/a_s` follows the indentation law in `t̃ = t/τ_s`,
/// `τ_s = τ a_s²/a0²`; friction `Ft = F_s (a/a_s)^{9/2}` (P38–P39).
#[derive(Debug, Clone)]
pub struct ApproximateModel {
    steady: SteadySource,
}

impl ApproximateModel {
    /// An approximate model relaxing to the steady states given by `steady`.
    pub fn new(steady: SteadySource) -> Self {
        ApproximateModel { steady }
    }

    /// The steady state it relaxes to at `pe0` (at rest: `ā_s = 1`, no friction).
    pub fn target(&self, pe0: f64) -> Result<SteadyTarget, ModelError> {
        if pe0 == 0.0 {
            return Ok(SteadyTarget {
                abar: 1.0,
                friction_ratio: 0.0,
            });
        }
        let target = match &self.steady {
            SteadySource::Given { abar } => SteadyTarget {
                abar: *abar,
                friction_ratio: circular_friction_ratio(*abar, pe0),
            },
            SteadySource::Function(f) => f(pe0)?,
        };
        if !(target.abar.is_finite() && target.abar > 0.0) {
            return Err(ModelError::MissingSteadyRadius { pe0 });
        }
        Ok(target)
    }
}

impl ContactModel for ApproximateModel {
    fn name(&self) -> &'static str {
        "approx"
    }

    fn rate(&self, abar: f64, pe0: f64) -> Result<ContactRate, ModelError> {
        check_state(abar, pe0)?;
        let s = self.target(pe0)?;
        let a_tilde = abar / s.abar;
        Ok(ContactRate {
            // dā/dt̄ = ā_s dã/dt̃ · (dt̃/dt̄) with t̃ = t̄/ā_s²
            abar_dot: indentation_rate(a_tilde) / s.abar,
            friction_ratio: s.friction_ratio * approximate_friction_ratio(a_tilde),
            zeta: 1.0,
            lift: PI / 2.0 * (1.0 - s.abar.powi(4)),
            elastic_load: PI / 2.0 * abar.powi(4),
            disconnected_branch: false,
            area_ratio: abar * abar,
        })
    }

    fn propagate(&self, abar: f64, pe0: f64, dt_bar: f64) -> Option<Result<f64, ModelError>> {
        Some(self.target(pe0).and_then(|s| {
            approximate_radius_ratio(abar / s.abar, dt_bar / relaxation_time(1.0, s.abar))
                .map(|a_tilde| a_tilde * s.abar)
                .map_err(ModelError::from)
        }))
    }

    fn circular_below(&self, pe0: f64) -> f64 {
        if pe0 == 0.0 {
            f64::INFINITY
        } else {
            0.0
        }
    }

    fn steady_abar(&self, pe0: f64) -> Result<f64, ModelError> {
        Ok(self.target(pe0)?.abar)
    }

    fn validity_warning(&self, pe0: f64) -> Option<String> {
        (pe0 > 10.0).then(|| {
            format!("the approximate model lumps the lift into a constant load; at Pe0 = {pe0:.3} the contact is far from circular")
        })
    }
}

/// The numerical non-circular model (MODEL.md section 7): `ā̇(ā; Pe0)` from the force
/// balance on the least asymmetric admissible contact shape.
impl ContactModel for NumericalModel {
    fn name(&self) -> &'static str {
        "numerical"
    }

    fn rate(&self, abar: f64, pe0: f64) -> Result<ContactRate, ModelError> {
        check_state(abar, pe0)?;
        Ok(contact_rate(&NumericalModel::rate(self, abar, pe0)?))
    }

    fn rate_with(
        &self,
        abar: f64,
        pe0: f64,
        workspace: &mut RateWorkspace,
    ) -> Result<ContactRate, ModelError> {
        check_state(abar, pe0)?;
        // A hint from far away costs more evaluations than a cold bracket.
        let hint = workspace.previous.as_ref().filter(|w| {
            (w.pe0 - pe0).abs() <= 0.25 * pe0.max(1.0) && (w.abar - abar).abs() <= 0.2 * abar
        });
        let r = self.rate_from(abar, pe0, hint)?;
        let out = contact_rate(&r);
        if r.zeta < 1.0 {
            workspace.previous = Some(r);
        }
        Ok(out)
    }

    /// The circle is admissible while `ā⁵ Pe0 ≤ 1` (MODEL.md section 5), and then
    /// the model is the indentation law exactly.
    fn circular_below(&self, pe0: f64) -> f64 {
        circle_admissible_below(pe0)
    }

    fn steady_abar(&self, pe0: f64) -> Result<f64, ModelError> {
        Ok(self.steady(pe0)?.abar)
    }
}

/// The free-contact-line model (MODEL.md §10): `ā̇(ā; Pe0)` from the force balance on
/// the admissible line of largest area. `zeta` reports the rear radius `ρ̄(π)`.
impl ContactModel for FreeModel {
    fn name(&self) -> &'static str {
        "free"
    }

    fn rate(&self, abar: f64, pe0: f64) -> Result<ContactRate, ModelError> {
        check_state(abar, pe0)?;
        Ok(free_rate(&FreeModel::rate(self, abar, pe0)?))
    }

    /// With a workspace made for an ODE right-hand side (the crate's
    /// `RateWorkspace::for_rates_only`) the dissipation integral is skipped:
    /// `friction_ratio` is then NaN.
    fn rate_with(
        &self,
        abar: f64,
        pe0: f64,
        workspace: &mut RateWorkspace,
    ) -> Result<ContactRate, ModelError> {
        check_state(abar, pe0)?;
        let hint = workspace.free_previous.as_deref().filter(|w| {
            (w.pe0 - pe0).abs() <= 0.25 * pe0.max(1.0) && (w.abar - abar).abs() <= 0.2 * abar
        });
        let r = self.rate_impl(abar, pe0, hint, !workspace.rates_only)?;
        let out = free_rate(&r);
        if !r.is_circle() {
            workspace.free_previous = Some(Box::new(r));
        }
        Ok(out)
    }

    /// The circle is admissible while `ā⁵ Pe0 ≤ 1` (MODEL.md section 5), and then
    /// the model is the indentation law exactly.
    fn circular_below(&self, pe0: f64) -> f64 {
        circle_admissible_below(pe0)
    }

    fn steady_abar(&self, pe0: f64) -> Result<f64, ModelError> {
        check_peclet(pe0)?;
        Ok(self.steady(pe0)?.abar)
    }
}

fn free_rate(r: &FreeState) -> ContactRate {
    ContactRate {
        abar_dot: r.abar_dot,
        friction_ratio: r.friction_ratio,
        zeta: r.line.radius(PI),
        lift: r.lift,
        elastic_load: r.elastic_load,
        disconnected_branch: false,
        area_ratio: r.area_ratio,
    }
}

fn contact_rate(r: &RateState) -> ContactRate {
    ContactRate {
        abar_dot: r.abar_dot,
        friction_ratio: r.friction_ratio,
        zeta: r.zeta,
        lift: r.lift,
        elastic_load: r.elastic_load,
        disconnected_branch: r.disconnected_branch,
        area_ratio: r.area_ratio,
    }
}

/// The approximate model relaxing to the numerical model's steady states.
pub fn approximate_from_numerical(model: std::sync::Arc<NumericalModel>) -> ApproximateModel {
    ApproximateModel::new(SteadySource::Function(Arc::new(move |pe0| {
        let s = model.steady(pe0)?;
        Ok(SteadyTarget {
            abar: s.abar,
            friction_ratio: s.friction_ratio,
        })
    })))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn approximate_model_is_the_indentation_law_rescaled() {
        let m = ApproximateModel::new(SteadySource::Given { abar: 0.9 });
        // at the steady radius nothing moves
        let r = m.rate(0.9, 6.0).unwrap();
        assert!(r.abar_dot.abs() < 1e-15);
        // P34 in tildes: relaxation time τ_s = τ ā_s²
        let a = m.propagate(0.5, 6.0, 0.3).unwrap().unwrap();
        let a_tilde = indentation_radius_from(0.5 / 0.9, 0.3 / 0.81).unwrap();
        assert_relative_eq!(a, 0.9 * a_tilde, max_relative = 1e-14);
        // friction relative to steady: (a/a_s)^{9/2}
        let rs = m.rate(0.9, 6.0).unwrap();
        let r2 = m.rate(0.99, 6.0).unwrap();
        assert_relative_eq!(
            r2.friction_ratio / rs.friction_ratio,
            1.1f64.powf(4.5),
            max_relative = 1e-12
        );
    }

    #[test]
    fn circular_model_warns_above_pe_one() {
        assert!(CircularModel.validity_warning(0.9).is_none());
        assert!(CircularModel.validity_warning(1.4).is_some());
    }
}
