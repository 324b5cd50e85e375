//! The two closed-form models: the circular contact of the indentation law
//! (MODEL.md §5) and the approximate high-Pe law P34 (§6).

use std::f64::consts::PI;
use std::sync::Arc;

use super::RateWorkspace;
use super::{
    check_peclet, check_state, ContactField, ContactModel, ContactState, ModelError, ModelSpec,
};
use crate::numerical::NumericalModel;
use crate::physics::approximate::{
    approximate_friction_ratio, approximate_radius_ratio, relaxation_time,
};
use crate::physics::circular::{
    circular_friction_ratio, indentation_radius_from, indentation_rate,
};
use crate::physics::derived::CIRCLE_DISSIPATION;
use crate::physics::edge::EdgeCriterion;

/// The circular model (MODEL.md section 5): `ā` follows the indentation law P29
/// whatever the sliding, friction from P36. Valid for `Pe0 ≤ 1`.
#[derive(Debug, Clone, Copy, Default)]
pub struct CircularModel;

impl ContactModel for CircularModel {
    fn spec(&self) -> ModelSpec {
        ModelSpec::Circular
    }

    fn steady_with(
        &self,
        pe0: f64,
        _workspace: &mut RateWorkspace,
    ) -> Result<ContactState, ModelError> {
        check_peclet(pe0)?;
        Ok(circle_state(pe0, 1.0, 0.0))
    }

    fn rate_with(
        &self,
        abar: f64,
        pe0: f64,
        _workspace: &mut RateWorkspace,
    ) -> Result<ContactState, ModelError> {
        check_state(abar, pe0)?;
        Ok(circle_state(pe0, abar, indentation_rate(abar)))
    }

    fn propagate(&self, abar: f64, _pe0: f64, dt_bar: f64) -> Option<Result<f64, ModelError>> {
        Some(indentation_radius_from(abar, dt_bar).map_err(ModelError::from))
    }

    fn circular_below(&self, _pe0: f64) -> f64 {
        f64::INFINITY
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

/// The circle of the indentation law at `(ā, Pe0)` moving at `abar_dot` (P29, P36).
fn circle_state(pe0: f64, abar: f64, abar_dot: f64) -> ContactState {
    ContactState::circle(
        pe0,
        abar,
        abar_dot,
        circular_friction_ratio(abar, pe0),
        Some(CIRCLE_DISSIPATION),
        0.0,
    )
}

/// Where the approximate model gets its steady radius from.
#[derive(Debug, Clone)]
pub enum SteadySource {
    /// A measured or given reduced steady radius, used for every sliding state
    /// (`pe0 > 0`); the steady friction is then that of a circle of that radius (P36).
    Given {
        /// `ā_s`.
        abar: f64,
    },
    /// The SI model's steady solution `ā_s(Pe0)` and its friction (MODEL.md §7).
    Model(Arc<NumericalModel>),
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

    /// The steady state it relaxes to at `pe0`, `(ā_s, Ft_s/F)` (at rest: `ā_s = 1`,
    /// no friction).
    fn target(&self, pe0: f64) -> Result<(f64, f64), ModelError> {
        check_peclet(pe0)?;
        if pe0 == 0.0 {
            return Ok((1.0, 0.0));
        }
        let (abar, friction) = match &self.steady {
            SteadySource::Given { abar } => (*abar, circular_friction_ratio(*abar, pe0)),
            SteadySource::Model(m) => {
                let s = m.steady(pe0)?;
                (s.abar, s.friction()?)
            }
        };
        if !(abar.is_finite() && abar > 0.0) {
            return Err(ModelError::MissingSteadyRadius { pe0 });
        }
        Ok((abar, friction))
    }
}

impl ApproximateModel {
    /// The contact at `abar` relaxing towards `(ā_s, Ft_s/F)` (P34, P38–P39).
    fn state(
        pe0: f64,
        abar: f64,
        (steady_abar, steady_friction): (f64, f64),
        abar_dot: f64,
    ) -> ContactState {
        ContactState::circle(
            pe0,
            abar,
            abar_dot,
            steady_friction * approximate_friction_ratio(abar / steady_abar),
            None,
            PI / 2.0 * (1.0 - steady_abar.powi(4)),
        )
    }
}

impl ContactModel for ApproximateModel {
    fn spec(&self) -> ModelSpec {
        match &self.steady {
            SteadySource::Given { abar } => ModelSpec::Approximate {
                steady_abar: Some(*abar),
                si: Default::default(),
            },
            SteadySource::Model(m) => ModelSpec::Approximate {
                steady_abar: None,
                si: m.config().clone(),
            },
        }
    }

    fn steady_with(
        &self,
        pe0: f64,
        _workspace: &mut RateWorkspace,
    ) -> Result<ContactState, ModelError> {
        let target = self.target(pe0)?;
        Ok(Self::state(pe0, target.0, target, 0.0))
    }

    fn rate_with(
        &self,
        abar: f64,
        pe0: f64,
        _workspace: &mut RateWorkspace,
    ) -> Result<ContactState, ModelError> {
        check_state(abar, pe0)?;
        let target = self.target(pe0)?;
        // dā/dt̄ = ā_s dã/dt̃ · (dt̃/dt̄) with t̃ = t̄/ā_s²
        let abar_dot = indentation_rate(abar / target.0) / target.0;
        Ok(Self::state(pe0, abar, target, abar_dot))
    }

    fn with_edge(&self, edge: EdgeCriterion) -> Result<Arc<dyn ContactModel>, ModelError> {
        match &self.steady {
            SteadySource::Model(m) => Ok(Arc::new(ApproximateModel::new(SteadySource::Model(
                Arc::new(m.with_edge(edge)?),
            )))),
            SteadySource::Given { .. } => Err(ModelError::NoEdgeCriterion {
                model: "approximate with a given steady radius",
            }),
        }
    }

    fn propagate(&self, abar: f64, pe0: f64, dt_bar: f64) -> Option<Result<f64, ModelError>> {
        Some(self.target(pe0).and_then(|(steady_abar, _)| {
            approximate_radius_ratio(
                abar / steady_abar,
                dt_bar / relaxation_time(1.0, steady_abar),
            )
            .map(|a_tilde| a_tilde * steady_abar)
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
        Ok(self.target(pe0)?.0)
    }

    /// At rest the law is the circular indentation law and its field the circle's;
    /// sliding, the law lumps the lift into a constant load (MODEL.md §6) and has no
    /// pore pressure consistent with it: [`ModelError::NoField`].
    fn field(&self, state: &ContactState) -> Result<ContactField, ModelError> {
        if state.pe0 == 0.0 {
            return Ok(ContactField::circle(state.pe0, state.abar, state.abar_dot));
        }
        Err(ModelError::NoField {
            model: "approximate",
            reason: "sliding, it lumps the lift into a constant effective load (MODEL.md §6) \
                     and solves no pore pressure; use the si or free model",
        })
    }

    fn validity_warning(&self, pe0: f64) -> Option<String> {
        (pe0 > 10.0).then(|| {
            format!("the approximate model lumps the lift into a constant load; at Pe0 = {pe0:.3} the contact is far from circular")
        })
    }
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
        assert_eq!(m.steady(6.0).unwrap().abar, 0.9);
        // P34 in tildes: relaxation time τ_s = τ ā_s²
        let a = m.propagate(0.5, 6.0, 0.3).unwrap().unwrap();
        let a_tilde = indentation_radius_from(0.5 / 0.9, 0.3 / 0.81).unwrap();
        assert_relative_eq!(a, 0.9 * a_tilde, max_relative = 1e-14);
        // friction relative to steady: (a/a_s)^{9/2}
        let rs = m.rate(0.9, 6.0).unwrap().friction_ratio.unwrap();
        let r2 = m.rate(0.99, 6.0).unwrap().friction_ratio.unwrap();
        assert_relative_eq!(r2 / rs, 1.1f64.powf(4.5), max_relative = 1e-12);
    }

    #[test]
    fn circular_model_warns_above_pe_one() {
        assert!(CircularModel.validity_warning(0.9).is_none());
        assert!(CircularModel.validity_warning(1.4).is_some());
    }

    #[test]
    fn a_circle_at_rest_has_no_friction_and_the_whole_load_elastic() {
        let s = CircularModel.steady(0.0).unwrap();
        assert_eq!((s.abar, s.friction_ratio, s.lift), (1.0, Some(0.0), 0.0));
        assert_relative_eq!(s.elastic_load, PI / 2.0);
        assert_eq!(s.dissipation_integral, Some(PI / 12.0));
    }
}
