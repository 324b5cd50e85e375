//! The strategies of a solve as data: the ordered list of ways to reach the solution
//! line ([`Strategy`]), each run until one is accepted; a failure lists every attempt
//! and why it failed.

use super::error::{Attempt, FreeError, LineFailure, Strategy};
use super::{line_of, FreeModel, Mode, Problem};
use crate::model::ContactState;
use crate::physics::circular::{circle_admissible_below, indentation_rate};

/// One step of a plan: a strategy and the state it starts from (the hint, the
/// built-in steady state or the steady state at the same Pe0; none for a start
/// near the circle).
type Step<'a> = (Strategy, Option<&'a ContactState>);

impl FreeModel {
    /// A steady state at `pe0 > 1`: the caller's hint (one solve, then continuation
    /// in Pe0 from it), the built-in steady state nearest in Pe0 (the default
    /// configuration only; likewise), then continuation from the circle.
    pub(super) fn steady_as(
        &self,
        pe0: f64,
        hint: Option<&ContactState>,
        mode: Mode,
    ) -> Result<ContactState, FreeError> {
        let prob = Problem::Steady { pe0 };
        let builtin = self.builtin_steady_hint(pe0);
        let usable = |h: &&ContactState| self.usable_hint(h) && h.abar_dot == 0.0;
        let mut plan: Vec<Step> = Vec::new();
        if let Some(h) = hint.filter(usable) {
            plan.extend([
                (Strategy::Hint, Some(h)),
                (Strategy::ContinuationFromHint, Some(h)),
            ]);
        }
        if let Some(h) = builtin.as_ref().filter(usable) {
            plan.extend([
                (Strategy::BuiltinHint, Some(h)),
                (Strategy::ContinuationFromBuiltinHint, Some(h)),
            ]);
        }
        plan.push((Strategy::FromCircle, None));
        let mut attempts = Vec::new();
        self.run_plan(prob, plan, mode, &mut attempts)
            .ok_or(FreeError::NotFound {
                pe0,
                abar: None,
                attempts,
            })
    }

    /// A non-circular rate: the caller's hint (one solve; then continuation in ā from
    /// it if it is at the same Pe0 and nearer than the circle's limit), then, cold,
    /// continuation in ā from the nearer of the circle's limit and the steady state at
    /// the same Pe0, then from the other.
    pub(super) fn rate_as(
        &self,
        (abar, pe0): (f64, f64),
        hint: Option<&ContactState>,
        mode: Mode,
    ) -> Result<ContactState, FreeError> {
        let prob = Problem::Rate {
            abar,
            pe0,
            step_tolerance: mode.step_tolerance,
        };
        let a_c = circle_admissible_below(pe0);
        let mut attempts = Vec::new();
        let mut warm: Vec<Step> = Vec::new();
        if let Some(h) = hint.filter(|h| self.usable_hint(h)) {
            warm.push((Strategy::Hint, Some(h)));
            // Continued from the hint unless the circle's limit is nearer (just past
            // it the free arc is short and changes fast: from a hint 0.4 % further
            // out at Pe0 = 10 this took 0.8 s, from the limit ≈ 10 ms).
            let limit_nearer = abar - a_c < (abar - h.abar).abs();
            if h.pe0 == pe0 && h.abar_dot != 0.0 && !limit_nearer {
                warm.push((Strategy::ContinuationFromHint, Some(h)));
            }
        }
        if let Some(st) = self.run_plan(prob, warm, mode, &mut attempts) {
            return Ok(st);
        }
        // Cold: from whichever end of the non-circular range is nearer — the circle's
        // limit ā⁵Pe0 = 1 (a_c) or the steady state at the same Pe0 — then from the
        // other. Measured (docs/performance.md, sixth pass): just past the circle's
        // limit the continuation from the steady state crosses the band where the free
        // arc is short in 1.5–4 s, the one from the limit takes ≈ 10 ms; near the
        // steady radius (0.9 ā_s) the order reverses (≈ 20 ms against 0.4 s). Both
        // reach the same state (to ≈ 3e-7 in ā̇ at Pe0 = 25), so the choice only
        // decides the cost.
        let steady = if pe0 > 1.0 {
            let s = self
                .steady_as(
                    pe0,
                    None,
                    Mode {
                        derived: false,
                        ..Mode::FULL
                    },
                )
                .ok();
            if s.is_none() {
                attempts.push(Attempt {
                    strategy: Strategy::FromSteadyState,
                    failure: LineFailure::NoSteadyState,
                });
            }
            s
        } else {
            None
        };
        let cold: Vec<Step> = match &steady {
            None => vec![(Strategy::FromCircleLimit, None)],
            Some(s) if abar - a_c < s.abar - abar => vec![
                (Strategy::FromCircleLimit, None),
                (Strategy::FromSteadyState, Some(s)),
            ],
            Some(s) => vec![
                (Strategy::FromSteadyState, Some(s)),
                (Strategy::FromCircleLimit, None),
            ],
        };
        self.run_plan(prob, cold, mode, &mut attempts)
            .ok_or(FreeError::NotFound {
                pe0,
                abar: Some(abar),
                attempts,
            })
    }

    /// The first accepted state of `plan`'s strategies, in order; each failure is
    /// recorded in `attempts`.
    fn run_plan(
        &self,
        prob: Problem,
        plan: Vec<Step>,
        mode: Mode,
        attempts: &mut Vec<Attempt>,
    ) -> Option<ContactState> {
        for (strategy, start) in plan {
            match self.attempt(prob, strategy, start, mode) {
                Ok(st) => return Some(st),
                Err(failure) => attempts.push(Attempt { strategy, failure }),
            }
        }
        None
    }

    /// One strategy from `start` (a state for the warm and steady-state strategies).
    fn attempt(
        &self,
        prob: Problem,
        strategy: Strategy,
        start: Option<&ContactState>,
        mode: Mode,
    ) -> Result<ContactState, LineFailure> {
        // The continuation parameter: Pe0 for a steady state, ā for a rate.
        let at = |l: f64| match prob {
            Problem::Steady { .. } => Problem::Steady { pe0: l },
            Problem::Rate {
                pe0,
                step_tolerance,
                ..
            } => Problem::Rate {
                abar: l,
                pe0,
                step_tolerance,
            },
        };
        let (target, of): (f64, fn(&ContactState) -> f64) = match prob {
            Problem::Steady { pe0 } => (pe0, |s| s.pe0),
            Problem::Rate { abar, .. } => (abar, |s| s.abar),
        };
        match (strategy, start) {
            (Strategy::Hint | Strategy::BuiltinHint, Some(h)) => {
                let guess = prob.abar().is_none().then_some(h.abar);
                let warm = h.free.as_ref().map(|solution| &solution.warm);
                let s = self.solve_line(
                    prob,
                    line_of(h),
                    guess,
                    warm.and_then(|w| w.jacobian.as_deref()),
                    Self::offset_hint(h),
                    warm.and_then(|w| w.line_evaluation.as_ref()),
                )?;
                self.accept(prob, s, mode)
            }
            (
                Strategy::ContinuationFromHint
                | Strategy::ContinuationFromBuiltinHint
                | Strategy::FromSteadyState,
                Some(h),
            ) => self.continuation(at, of(h), target, line_of(h), h.abar, mode),
            (Strategy::FromCircle, _) => {
                let p0 = target.min(1.2);
                let line = self.near_circle_guess(1.0, 0.0, p0);
                self.continuation(at, p0, target, line, 1.0, mode)
            }
            (Strategy::FromCircleLimit, _) => {
                let pe0 = prob.pe0();
                let a0 = target.min(circle_admissible_below(pe0) * 1.03);
                let b = a0 * indentation_rate(a0);
                let line = self.near_circle_guess(a0, b, pe0);
                self.continuation(at, a0, target, line, a0, mode)
            }
            // (the plans pair every warm strategy with its state)
            (_, None) => Err(LineFailure::CircleStart),
        }
    }
}
