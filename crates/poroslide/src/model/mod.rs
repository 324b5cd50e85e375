//! What a contact model is (MODEL.md §5–§7, §10): given the reduced state `(ā, Pe0)`
//! it returns the [`ContactState`] — `dā/dt̄`, the shape, the forces and the friction —
//! and its steady sliding state. Everything downstream (protocols, sweeps, stiction
//! maps, fits, the command line and the Python package) drives any model through
//! [`ContactModel`] and never asks which one it is; a model is chosen by a
//! [`ModelSpec`].
//!
//! A new model implements [`ContactModel`] (its steady and instantaneous states, the
//! radius below which it is the circular indentation law, and its [`ModelSpec`]) and
//! adds one [`ModelSpec`] variant that builds it.

mod cavitation;
mod closed_form;
pub(crate) mod field;
mod free_line;
mod si;
mod spec;
pub(crate) mod state;

use std::sync::Arc;

use thiserror::Error;

pub use cavitation::{
    cavitation_reports, cavitation_warning, steady_cavitation_warning, CavitationReport,
    ExtremaConfig, FieldExtremum, FieldQuantity,
};
pub use closed_form::{ApproximateModel, CircularModel, SteadySource};
pub use field::{ContactField, FieldColumns, FieldGrid, FieldProfile, FieldState, FieldValues};
pub use spec::ModelSpec;
pub use state::{disconnected_branch_warning, ContactState};

use crate::free::error::FreeError;
use crate::numerical::SolverError;
use crate::physics::circular::CircularError;
use crate::physics::edge::EdgeCriterion;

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
    /// A given steady radius of the approximate model outside `(0, 10]` in units of `a0`.
    #[error(
        "the approximate model's steady radius a_s/a0 = {abar} is outside (0, 10]: a steady \
         sliding contact is smaller than a0 (lift)"
    )]
    InvalidSteadyRadius { abar: f64 },
    /// The model has no edge criterion to change (a closed form).
    #[error("the {model} model has no edge criterion (band, scope) to set")]
    NoEdgeCriterion { model: &'static str },
    /// The model has no pore pressure field for this state (the approximate law
    /// lumps the lift into a constant load, MODEL.md §6).
    #[error("the {model} model has no pore pressure field: {reason}")]
    NoField {
        /// The model's name.
        model: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// The friction of a state solved for `ā̇` only was asked for.
    #[error("the friction of the state at Pe0 = {pe0}, abar = {abar} was not computed")]
    FrictionNotComputed { pe0: f64, abar: f64 },
    /// The computation was stopped through its [`crate::Interrupt`] before this
    /// state was solved.
    #[error("interrupted")]
    Interrupted,
}

impl ContactState {
    /// `Ft/F`, or [`ModelError::FrictionNotComputed`] for a state solved for `ā̇`
    /// only.
    pub fn friction(&self) -> Result<f64, ModelError> {
        self.friction_ratio.ok_or(ModelError::FrictionNotComputed {
            pe0: self.pe0,
            abar: self.abar,
        })
    }
}

/// Caller-owned warm-start state for a sequence of solves at nearby states (one ODE
/// integration, one chain of a sweep): an iterative model starts from the previous
/// solution held here. A model keeps no such state itself, so the same sequence of
/// calls with a fresh workspace gives the same bits, on any thread.
#[derive(Debug, Clone, Default)]
pub struct RateWorkspace {
    si_rate: Option<ContactState>,
    si_steady: Option<ContactState>,
    free: Option<ContactState>,
    /// Only `ā̇` is used (an ODE right-hand side): a model may skip what only the
    /// friction needs, and report `friction_ratio: None`.
    rates_only: bool,
    /// The relative tolerance on `ā` of the ODE integration these rates serve
    /// ([`Self::with_relative_tolerance`]); `None`: the model's own convergence.
    relative_tolerance: Option<f64>,
}

impl RateWorkspace {
    /// An empty workspace: the first evaluation is a cold solve.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty workspace for callers that use `abar_dot` only (an ODE right-hand
    /// side, as the transients use it): the same `abar_dot` bits as [`Self::new`];
    /// a model may skip what only the friction needs (the free line skips its
    /// dissipation integral) and report no friction.
    pub fn for_rates_only() -> Self {
        Self {
            rates_only: true,
            ..Self::default()
        }
    }

    /// This workspace for an ODE integration at relative tolerance
    /// `relative_tolerance` on `ā` (an embedded Runge–Kutta error estimate). A model
    /// whose rate is an iterative solve converges it far enough that `ā̇` is smooth
    /// in `ā` at that level whatever the warm start: the free line converges its
    /// least-squares line to a tenth of the tolerance (down to 1e-12; 1e-7 without
    /// one), since the error estimate of Verner's 6(5) pair weighs a difference of
    /// two nearby stages by ±176 and takes the warm starts' scatter for a truncation
    /// error (docs/validation.md §13). The closed forms and the SI model, whose rates
    /// do not depend on the warm start, are unaffected. A non-positive or non-finite
    /// tolerance is ignored.
    pub fn with_relative_tolerance(self, relative_tolerance: f64) -> Self {
        Self {
            relative_tolerance: Some(relative_tolerance),
            ..self
        }
    }
}

/// A contact model: the law `dā/dt̄ = f(ā; Pe0)`, the shape and the friction it
/// predicts, and its steady sliding state (MODEL.md §4–§7, §10).
///
/// Implementations must be thread-safe (sweeps and fits run them in parallel) and
/// pure: a state depends on its inputs and on the workspace's warm start only within
/// the model's solver tolerance.
pub trait ContactModel: Send + Sync + std::fmt::Debug {
    /// The model and its settings, as it is chosen and reported.
    fn spec(&self) -> ModelSpec;

    /// Short name (`circular`, `approximate`, `si`, `free`): the `kind` of its spec.
    fn name(&self) -> &'static str {
        self.spec().name()
    }

    /// The steady sliding state (`ā̇ = 0`) at `pe0 ≥ 0`, warm-started from and
    /// updating `workspace`.
    fn steady_with(
        &self,
        pe0: f64,
        workspace: &mut RateWorkspace,
    ) -> Result<ContactState, ModelError>;

    /// The instantaneous state at reduced radius `abar > 0` and Péclet number
    /// `pe0 ≥ 0` (on the current load's `a0` and `τ`), warm-started from and
    /// updating `workspace`; the answer differs from the cold one only within the
    /// model's solver tolerance.
    fn rate_with(
        &self,
        abar: f64,
        pe0: f64,
        workspace: &mut RateWorkspace,
    ) -> Result<ContactState, ModelError>;

    /// Radius below which the model *is* the circular indentation law (P29) at this
    /// Péclet number; used to start from first contact, where `dā/dt̄` is singular.
    /// The default is that of a model whose shape is free to leave the circle: the
    /// circle is admissible while `ā⁵ Pe0 ≤ 1` (MODEL.md section 5), and there the
    /// model is the indentation law exactly.
    fn circular_below(&self, pe0: f64) -> f64 {
        crate::physics::circular::circle_admissible_below(pe0)
    }

    /// [`ContactModel::steady_with`] from a cold start.
    fn steady(&self, pe0: f64) -> Result<ContactState, ModelError> {
        self.steady_with(pe0, &mut RateWorkspace::new())
    }

    /// [`ContactModel::rate_with`] from a cold start.
    fn rate(&self, abar: f64, pe0: f64) -> Result<ContactState, ModelError> {
        self.rate_with(abar, pe0, &mut RateWorkspace::new())
    }

    /// The reduced steady sliding radius `ā_s(Pe0)` (what a transient relaxes to); a
    /// model may skip what only the rest of the steady state needs.
    fn steady_abar(&self, pe0: f64) -> Result<f64, ModelError> {
        Ok(self.steady(pe0)?.abar)
    }

    /// Closed-form propagation: the reduced radius after reduced time `dt_bar ≥ 0`
    /// at constant `pe0`, starting from `abar ≥ 0`. `None` when the model has no
    /// closed form (the protocol then integrates [`ContactModel::rate_with`]).
    fn propagate(&self, abar: f64, pe0: f64, dt_bar: f64) -> Option<Result<f64, ModelError>> {
        let _ = (abar, pe0, dt_bar);
        None
    }

    /// A warning when `pe0` is outside the model's assumptions.
    fn validity_warning(&self, pe0: f64) -> Option<String> {
        let _ = pe0;
        None
    }

    /// The same model with another edge criterion (MODEL.md §7 item 3), what a fit
    /// of the edge band varies. Closed forms have none:
    /// [`ModelError::NoEdgeCriterion`].
    fn with_edge(&self, edge: EdgeCriterion) -> Result<Arc<dyn ContactModel>, ModelError> {
        let _ = edge;
        Err(ModelError::NoEdgeCriterion { model: self.name() })
    }

    /// The pore pressure and stress fields of `state`, a state this model returned
    /// (MODEL.md §4, P21–P26). The default is the circle's closed form (all harmonic
    /// coefficients zero) for a circular state, [`ModelError::NoField`] otherwise.
    fn field(&self, state: &ContactState) -> Result<ContactField, ModelError> {
        if state.is_circle() {
            Ok(ContactField::circle(state.pe0, state.abar, state.abar_dot))
        } else {
            Err(ModelError::NoField {
                model: self.name(),
                reason: "the state is not circular and the model gives no series for its line",
            })
        }
    }

    /// Points per warm-started chain of a steady sweep
    /// ([`crate::steady_sweep`]): fixed per model (never derived
    /// from the number of threads), so a sweep gives the same bits on any machine.
    fn sweep_chain(&self) -> usize {
        8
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

/// The rate at `(abar, pe0)` of an iterative model: `solve` starts from the state in
/// `slot` (a workspace's previous rate) where it is near enough — a hint from far away
/// costs more evaluations than a cold start — and the answer is kept there as the
/// next hint unless it is a circle (exact, it starts nothing).
fn warm_rate<E>(
    slot: &mut Option<ContactState>,
    (abar, pe0): (f64, f64),
    solve: impl FnOnce(Option<&ContactState>) -> Result<ContactState, E>,
) -> Result<ContactState, ModelError>
where
    ModelError: From<E>,
{
    check_state(abar, pe0)?;
    let hint = slot.as_ref().filter(|h| {
        (h.pe0 - pe0).abs() <= 0.25 * pe0.max(1.0) && (h.abar - abar).abs() <= 0.2 * abar
    });
    let state = solve(hint)?;
    if !state.is_circle() {
        *slot = Some(state.clone());
    }
    Ok(state)
}

fn check_peclet(pe0: f64) -> Result<(), ModelError> {
    if pe0.is_finite() && pe0 >= 0.0 {
        Ok(())
    } else {
        Err(ModelError::InvalidPeclet { pe0 })
    }
}
