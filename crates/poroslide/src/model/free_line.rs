//! The free contact line (MODEL.md §10) behind the model interface.

use std::sync::Arc;

use super::{check_peclet, warm_rate, RateWorkspace};
use super::{ContactField, ContactModel, ContactState, ModelError, ModelSpec};
use crate::free::{rate_step_tolerance, FreeConfig, FreeError, FreeModel, Mode};
use crate::physics::edge::EdgeCriterion;

/// Points per warm-started chain of a free-line sweep: longer than the SI model's,
/// because the first point of a chain is a cold solve (continuation from the circle,
/// 50–200 ms) and a warm one a few milliseconds.
const FREE_SWEEP_CHAIN: usize = 25;

/// The free-contact-line model (MODEL.md §10): `ā̇(ā; Pe0)` from the force balance on
/// the admissible line of largest area. `zeta` reports the rear radius `ρ̄(π)`.
impl ContactModel for FreeModel {
    fn spec(&self) -> ModelSpec {
        ModelSpec::Free(self.config().clone())
    }

    /// Started as a single solve is, from the built-in hint nearest in Pe0, where
    /// there is one within half its table's spacing (the default configuration up to
    /// Pe0 = 25.25; 0.8 ms, as cheap as a warm start): a sweep's rows are then the
    /// single solves bit for bit. Elsewhere warm-started from the workspace's previous
    /// state where it is near in Pe0 (a cold solve there continues from the circle,
    /// ~20 ms; a far hint costs more than it saves, and may lead astray), and the rows
    /// agree with single solves within the solver's tolerance. The steady state
    /// carries the dense check of its whole contour (`dense_margin`, `binding_angle`).
    fn steady_with(
        &self,
        pe0: f64,
        workspace: &mut RateWorkspace,
    ) -> Result<ContactState, ModelError> {
        check_peclet(pe0)?;
        let hint = workspace.free.as_ref().filter(|s| {
            !self.has_near_builtin_steady_hint(pe0)
                && s.abar_dot == 0.0
                && (s.pe0 - pe0).abs() <= 0.5 * pe0.max(1.0)
        });
        let mut state = self.steady_from(pe0, hint)?;
        if state.line.is_none() {
            // the circle, whose state the line solver did not check
            let (dense, binding) = self.dense_margin(&state)?;
            state.dense_margin = Some(dense);
            state.binding_angle = Some(binding);
        }
        workspace.free = Some(state.clone());
        Ok(state)
    }

    /// With a workspace made for an ODE right-hand side
    /// ([`RateWorkspace::for_rates_only`]) the dissipation integral is skipped:
    /// `friction_ratio` and `dissipation_integral` are then `None`; with an
    /// integration's tolerance ([`RateWorkspace::with_relative_tolerance`]) the line is
    /// converged to a tenth of it.
    fn rate_with(
        &self,
        abar: f64,
        pe0: f64,
        workspace: &mut RateWorkspace,
    ) -> Result<ContactState, ModelError> {
        let mode = Mode {
            derived: !workspace.rates_only,
            step_tolerance: rate_step_tolerance(workspace.relative_tolerance),
        };
        warm_rate(&mut workspace.free, (abar, pe0), |hint| {
            self.rate_impl(abar, pe0, hint, mode)
        })
    }

    fn steady_abar(&self, pe0: f64) -> Result<f64, ModelError> {
        check_peclet(pe0)?;
        Ok(FreeModel::steady(self, pe0)?.abar)
    }

    /// The same resolution with another edge criterion.
    fn with_edge(&self, edge: EdgeCriterion) -> Result<Arc<dyn ContactModel>, ModelError> {
        Ok(Arc::new(FreeModel::new(FreeConfig {
            edge,
            ..self.config().clone()
        })?))
    }

    fn sweep_chain(&self) -> usize {
        FREE_SWEEP_CHAIN
    }

    /// The series of the state's line evaluated afresh (the circle's closed form
    /// where the state is the circle).
    fn field(&self, state: &ContactState) -> Result<ContactField, ModelError> {
        let Some(line) = &state.line else {
            return Ok(ContactField::circle(state.pe0, state.abar, state.abar_dot));
        };
        let (alpha, beta) =
            self.line_coefficients(line)
                .map_err(|failure| FreeError::LineNotEvaluated {
                    pe0: state.pe0,
                    abar: Some(state.abar),
                    failure,
                })?;
        Ok(ContactField::free(
            (state.pe0, state.abar, state.abar_dot),
            line.clone(),
            alpha,
            beta,
        ))
    }
}
