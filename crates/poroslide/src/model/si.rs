//! The SI's numerical model (MODEL.md §7) behind the model interface.

use std::sync::Arc;

use super::{
    check_peclet, check_state, ContactField, ContactModel, ContactState, ModelError, ModelSpec,
};
use super::{near_rate_hint, RateWorkspace};
use crate::numerical::{NumericalModel, RateState, SteadyState};
use crate::physics::circular::circle_admissible_below;
use crate::physics::edge::EdgeCriterion;

/// The numerical non-circular model (MODEL.md section 7): `ā̇(ā; Pe0)` from the force
/// balance on the least asymmetric admissible contact shape.
impl ContactModel for NumericalModel {
    fn spec(&self) -> ModelSpec {
        ModelSpec::Si(self.config().clone())
    }

    fn name(&self) -> &'static str {
        "si"
    }

    /// Warm-started from the workspace's previous steady state, whatever its `Pe0`
    /// (the solver redoes a hinted root that moves far from its hint cold).
    fn steady_with(
        &self,
        pe0: f64,
        workspace: &mut RateWorkspace,
    ) -> Result<ContactState, ModelError> {
        check_peclet(pe0)?;
        let s = self.steady_from(pe0, workspace.si_steady.as_ref())?;
        let state = steady_state(&s);
        workspace.si_steady = Some(s);
        Ok(state)
    }

    fn rate_with(
        &self,
        abar: f64,
        pe0: f64,
        workspace: &mut RateWorkspace,
    ) -> Result<ContactState, ModelError> {
        check_state(abar, pe0)?;
        let hint = workspace
            .si_rate
            .as_ref()
            .filter(|w| near_rate_hint((w.abar, w.pe0), abar, pe0));
        let r = self.rate_from(abar, pe0, hint)?;
        let state = rate_state(&r);
        if r.zeta < 1.0 {
            workspace.si_rate = Some(r);
        }
        Ok(state)
    }

    /// The circle is admissible while `ā⁵ Pe0 ≤ 1` (MODEL.md section 5), and then
    /// the model is the indentation law exactly.
    fn circular_below(&self, pe0: f64) -> f64 {
        circle_admissible_below(pe0)
    }

    fn steady_abar(&self, pe0: f64) -> Result<f64, ModelError> {
        check_peclet(pe0)?;
        Ok(NumericalModel::steady(self, pe0)?.abar)
    }

    fn with_edge(&self, edge: EdgeCriterion) -> Result<Arc<dyn ContactModel>, ModelError> {
        Ok(Arc::new(NumericalModel::with_edge(self, edge)?))
    }

    /// The series of the state's shape solved afresh at its ζ (the direct solve,
    /// not the interpolation table the root search uses).
    fn field(&self, state: &ContactState) -> Result<ContactField, ModelError> {
        Ok(self.field_of(state.abar, state.abar_dot, state.pe0, state.zeta)?)
    }
}

/// The SI shape's line: circular front, elliptical rear of ratio ζ from θ = 90°
/// (a circle leaves the footprint nowhere: 180°).
fn si_state(
    (pe0, abar, abar_dot, zeta): (f64, f64, f64, f64),
    (friction_ratio, dissipation_integral, area_ratio): (f64, f64, f64),
    (lift, elastic_load): (f64, f64),
    (evaluations, binding_angle, margin_slope, disconnected_branch): (usize, f64, f64, bool),
) -> ContactState {
    ContactState {
        pe0,
        abar,
        zeta,
        friction_ratio: Some(friction_ratio),
        dissipation_integral: Some(dissipation_integral),
        area_ratio,
        lift,
        elastic_load,
        evaluations,
        binding_angle: Some(binding_angle),
        margin_slope: margin_slope.is_finite().then_some(margin_slope),
        disconnected_branch,
        front_radius_bar: abar,
        rear_radius_bar: abar * zeta,
        detachment_angle_deg: if zeta < 1.0 { 90.0 } else { 180.0 },
        dense_margin: None,
        abar_dot,
        line: None,
    }
}

fn steady_state(s: &SteadyState) -> ContactState {
    si_state(
        (s.pe0, s.abar, 0.0, s.zeta),
        (s.friction_ratio, s.dissipation_integral, s.area_ratio),
        (s.lift, s.elastic_load),
        (
            s.evaluations,
            s.binding_angle,
            s.margin_slope,
            s.disconnected_branch,
        ),
    )
}

fn rate_state(r: &RateState) -> ContactState {
    si_state(
        (r.pe0, r.abar, r.abar_dot, r.zeta),
        (r.friction_ratio, r.dissipation_integral, r.area_ratio),
        (r.lift, r.elastic_load),
        (
            r.evaluations,
            r.binding_angle,
            r.margin_slope,
            r.disconnected_branch,
        ),
    )
}
