//! The SI's numerical model (MODEL.md §7) behind the model interface.

use std::sync::Arc;

use super::{check_peclet, warm_rate, RateWorkspace};
use super::{ContactField, ContactModel, ContactState, ModelError, ModelSpec};
use crate::numerical::NumericalModel;
use crate::physics::edge::EdgeCriterion;

/// The numerical non-circular model (MODEL.md section 7): `ā̇(ā; Pe0)` from the force
/// balance on the least asymmetric admissible contact shape. Its states are the
/// solver's own [`ContactState`]s.
impl ContactModel for NumericalModel {
    fn spec(&self) -> ModelSpec {
        ModelSpec::Si(self.config().clone())
    }

    /// Warm-started from the workspace's previous steady state, whatever its `Pe0`
    /// (the solver redoes a hinted root that moves far from its hint cold).
    fn steady_with(
        &self,
        pe0: f64,
        workspace: &mut RateWorkspace,
    ) -> Result<ContactState, ModelError> {
        check_peclet(pe0)?;
        let state = self.steady_from(pe0, workspace.si_steady.as_ref())?;
        workspace.si_steady = Some(state.clone());
        Ok(state)
    }

    fn rate_with(
        &self,
        abar: f64,
        pe0: f64,
        workspace: &mut RateWorkspace,
    ) -> Result<ContactState, ModelError> {
        warm_rate(&mut workspace.si_rate, (abar, pe0), |hint| {
            self.rate_from(abar, pe0, hint)
        })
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
