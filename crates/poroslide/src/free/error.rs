//! The free-line model's errors: invalid input, and a solve that found no line —
//! with every strategy tried ([`Strategy`]) and why each failed ([`LineFailure`]).

use std::fmt;

/// Errors of the free-line model; every variant carries the offending numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FreeError {
    /// A configuration option is out of range.
    #[error("invalid free-line option `{option}` = {value}: expected {expected}")]
    InvalidConfig {
        /// Option name.
        option: &'static str,
        /// Offending value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// `Pe0` or `ā` outside the domain of the shape solvers (`0 ≤ Pe0 ≤ 100`,
    /// `0 < ā ≤ 10`).
    #[error(transparent)]
    Domain(#[from] crate::physics::derived::DomainError),
    /// A given line cannot be evaluated ([`crate::free::FreeModel::evaluate_line`]).
    #[error("the contact line cannot be evaluated at Pe0 = {pe0}, {}: {failure}", radius_text(*abar))]
    LineNotEvaluated {
        /// Péclet number.
        pe0: f64,
        /// Reduced radius (`None` in steady state, where it is an unknown).
        abar: Option<f64>,
        /// Why.
        failure: LineFailure,
    },
    /// A state without the free solver's series ([`crate::model::ContactState::free`])
    /// was handed to a free-line method that needs them (a state of another model).
    #[error(
        "the state at Pe0 = {pe0}, ā = {abar} carries no free-line solution (series \
         coefficients): it is not a state of the free-line model"
    )]
    NoSolution {
        /// Péclet number of the state.
        pe0: f64,
        /// Reduced radius of the state.
        abar: f64,
    },
    /// No strategy reached an admissible line (a bug: please report Pe0 and ā).
    #[error(
        "free contact line not found at Pe0 = {pe0}, {}; tried {} (please report)",
        radius_text(*abar),
        AttemptList(attempts)
    )]
    NotFound {
        /// Péclet number.
        pe0: f64,
        /// Reduced radius (`None` in steady state, where it is an unknown).
        abar: Option<f64>,
        /// Every strategy tried, in order, and why it failed.
        attempts: Vec<Attempt>,
    },
}

fn radius_text(abar: Option<f64>) -> String {
    match abar {
        Some(a) => format!("ā = {a}"),
        None => "steady state".to_string(),
    }
}

/// `attempts` as "strategy: failure; …".
struct AttemptList<'a>(&'a [Attempt]);

impl fmt::Display for AttemptList<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("nothing");
        }
        for (i, a) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str("; ")?;
            }
            write!(f, "{a}")?;
        }
        Ok(())
    }
}

/// One strategy of a solve and why it failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{strategy}: {failure}")]
pub struct Attempt {
    /// What was tried.
    pub strategy: Strategy,
    /// Why it failed.
    pub failure: LineFailure,
}

/// A way of reaching the solution line, tried in a fixed order: warm starts first
/// (one solve, then continuation), then cold starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Strategy {
    /// One solve from the caller's hint (a nearby state).
    Hint,
    /// Continuation (in Pe0 or ā) from the caller's hint.
    ContinuationFromHint,
    /// One solve from the built-in steady state nearest in Pe0 (default configuration).
    BuiltinHint,
    /// Continuation in Pe0 from that built-in steady state.
    ContinuationFromBuiltinHint,
    /// Continuation in Pe0 from a line near the circle at Pe0 = min(Pe0, 1.2).
    FromCircle,
    /// Continuation in ā from just past the circle's limit `ā⁵Pe0 = 1`.
    FromCircleLimit,
    /// Continuation in ā from the steady state at the same Pe0.
    FromSteadyState,
}

impl fmt::Display for Strategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Strategy::Hint => "from the hint",
            Strategy::ContinuationFromHint => "continuation from the hint",
            Strategy::BuiltinHint => "from the built-in steady state",
            Strategy::ContinuationFromBuiltinHint => "continuation from the built-in steady state",
            Strategy::FromCircle => "continuation in Pe0 from the circle",
            Strategy::FromCircleLimit => "continuation in ā from the circle's limit",
            Strategy::FromSteadyState => "continuation in ā from the steady state",
        })
    }
}

/// Why one strategy failed: the first failure that ended it, with its numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LineFailure {
    /// A line with a non-positive radius somewhere.
    #[error("invalid contact line: ρ̄({theta}) = {rho}")]
    InvalidLine {
        /// Angle (rad).
        theta: f64,
        /// Radius there.
        rho: f64,
    },
    /// The series' least squares is rank deficient or non-finite.
    #[error("the least-squares series solve failed")]
    LeastSquares,
    /// No radius solves the steady force balance on the line.
    #[error("no steady radius solves the force balance")]
    NoSteadyRadius,
    /// The force balance gave a non-finite radius or rate.
    #[error("non-finite force balance")]
    NonFiniteBalance,
    /// A free-arc solve was started from the circle.
    #[error("a circle cannot start the free-arc solve")]
    CircleStart,
    /// A node of the converged line sits on the floor `ρ̄ = 0.05`.
    #[error("the line collapsed onto the apex")]
    Collapsed,
    /// Gauss–Newton ran out of iterations.
    #[error("Gauss–Newton did not converge (max residual {max_residual:.3e})")]
    NotConverged {
        /// Largest residual at the last iterate.
        max_residual: f64,
    },
    /// The Jacobian of the line's residuals is singular.
    #[error("singular Jacobian")]
    SingularJacobian,
    /// No step length decreased the residuals of a square system.
    #[error("line search failed with max residual {max_residual:.3e} (step {step:.3e})")]
    LineSearch {
        /// Largest residual.
        max_residual: f64,
        /// Largest component of the rejected step.
        step: f64,
    },
    /// The pinned-offset iteration needs a free arc and the contour scope.
    #[error("the pinned offset needs a free arc in the contour scope")]
    PinNeedsFreeArc,
    /// The pinned-offset iteration ran out of iterations.
    #[error("the pinned-offset iteration did not converge")]
    PinNotConverged,
    /// The pinned-offset step's least squares is singular.
    #[error("singular pinned-offset Jacobian")]
    PinSingular,
    /// The pinned margin does not move with the offset.
    #[error("the pinned margin does not follow the offset")]
    PinIndependentOfOffset,
    /// The pinned-offset step or Jacobian is not finite.
    #[error("non-finite pinned-offset step")]
    PinNonFinite,
    /// Every step length of the pinned-offset step gave a line that cannot be evaluated.
    #[error("the pinned-offset step left the evaluable lines")]
    PinStepLeftLines,
    /// The pinned offset needs a factored line with an analytic Jacobian.
    #[error("no analytic Jacobian for the pinned offset")]
    PinNoAnalyticJacobian,
    /// The pinned offset came out negative: no offset is needed.
    #[error("the pinned offset is negative ({offset:.3e}): no offset is needed")]
    PinNegativeOffset {
        /// The offset.
        offset: f64,
    },
    /// The footprint's margin is negative at the pinned offset.
    #[error("the footprint is not admissible at the pinned offset")]
    PinFootprint,
    /// The pinned offset did not lift the dense minimum to its goal.
    #[error("the pinned offset did not lift the dense minimum ({margin:.3e} at angle {angle}, pinned {pinned:?})")]
    PinDidNotLift {
        /// The dense minimum.
        margin: f64,
        /// Its angle number on the dense check.
        angle: usize,
        /// The pinned angle number.
        pinned: Option<usize>,
    },
    /// The dense minimum moved to another angle at every re-pin.
    #[error("the dense minimum kept moving under the pinned offset")]
    PinKeptMoving,
    /// No detachment angle brackets a sign change of the footprint's margin.
    #[error("no detachment angle brackets the footprint margin")]
    NoDetachmentBracket,
    /// A continuation ran out of steps.
    #[error("continuation took too many steps")]
    ContinuationTooLong,
    /// The line needs an offset above 0.25 to be admissible: not the largest-area line.
    #[error(
        "the line needs an offset of {offset:.3e} to be admissible: not the largest-area line"
    )]
    OffsetTooLarge {
        /// The offset.
        offset: f64,
    },
    /// The line is admissible with a slack everywhere: not the largest-area line.
    #[error("the line is admissible with slack μ ≥ {margin:.3e}: not the largest-area line")]
    Slack {
        /// The dense minimum.
        margin: f64,
    },
    /// The dense check of the line gave a margin that is not a number (a line the
    /// series cannot represent there).
    #[error("the dense check's margin is not finite (at θ = {:.2}°)", theta.to_degrees())]
    MarginNotFinite {
        /// The angle (rad) of the dense minimum.
        theta: f64,
    },
    /// The line violates the edge criterion on the dense check.
    #[error("the line violates the edge criterion (μ = {margin:.3e} at θ = {:.2}°)", theta.to_degrees())]
    ViolatesCriterion {
        /// The dense minimum.
        margin: f64,
        /// Its angle (rad).
        theta: f64,
    },
    /// The line leaves the geometric footprint `ρ̄ ≤ 1`.
    #[error("the line leaves the footprint (ρ̄ = {rho:.9})")]
    LeavesFootprint {
        /// The largest radius of the free arc.
        rho: f64,
    },
    /// The steady state that a cold rate continues from was not found.
    #[error("no steady state to continue from")]
    NoSteadyState,
}

impl From<crate::physics::edge::InvalidEdgeBand> for FreeError {
    fn from(e: crate::physics::edge::InvalidEdgeBand) -> Self {
        FreeError::InvalidConfig {
            option: crate::physics::edge::InvalidEdgeBand::OPTION,
            value: e.band,
            expected: crate::physics::edge::InvalidEdgeBand::EXPECTED,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A failed solve says where and lists every strategy tried with its typed reason.
    #[test]
    fn a_failure_lists_each_attempt() {
        let e = FreeError::NotFound {
            pe0: 12.4,
            abar: Some(0.9),
            attempts: vec![
                Attempt {
                    strategy: Strategy::Hint,
                    failure: LineFailure::Slack { margin: 2e-3 },
                },
                Attempt {
                    strategy: Strategy::FromSteadyState,
                    failure: LineFailure::NotConverged { max_residual: 0.5 },
                },
            ],
        };
        let text = e.to_string();
        for part in [
            "Pe0 = 12.4",
            "ā = 0.9",
            "from the hint: the line is admissible with slack μ ≥ 2.000e-3",
            "; continuation in ā from the steady state: Gauss–Newton did not converge (max residual 5.000e-1)",
        ] {
            assert!(text.contains(part), "{text}");
        }
    }
}
