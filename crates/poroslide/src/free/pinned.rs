//! The offset-pinned iteration: the line and the offset `c` at which the dense
//! check's minimum reaches its goal, solved together.

use super::*;

impl FreeModel {
    /// The offset-pinned Gauss–Newton solve (contour scope, θ_d an unknown): the
    /// least-squares line of the margins at offset `c` ([`Self::residuals`], joint),
    /// with `c` itself an unknown fixed by the dense check's margin at its angle number
    /// `pin` equalling [`OFFSET_GOAL`]. Each step is the least-squares step at fixed
    /// `c` plus the offset's own column, `δx = δx₀ + δc J⁺w` (`w` the rows' weights),
    /// with `δc` from the linearized pin `μ* + g·δx = OFFSET_GOAL`; its fixed point is
    /// `Jᵀf = 0` (the least-squares line at that `c`) and `μ* = OFFSET_GOAL`, so the
    /// answer is the offset at which the dense minimum reaches the goal, whatever the
    /// start. As in [`Self::newton`], it ends only on a small step from a Jacobian
    /// current at its line. `jac0`: a previous solve's `(rows + 1) × n` Jacobian (the
    /// pin's gradient last), to start with, never counted current.
    pub(super) fn pinned(
        &self,
        prob: Problem,
        start: Eval,
        mut evals: usize,
        c0: f64,
        pin: usize,
        jac0: Option<&DMatrix<f64>>,
    ) -> Result<Solution, LineFailure> {
        let mut buf = Vec::new();
        if start.line.is_circle() || self.config.edge.scope != EdgeScope::Contour {
            return Err(LineFailure::PinNeedsFreeArc);
        }
        let line_of = |x: &DVector<f64>| ContourLine::new(x[0], &x.as_slice()[1..]);
        let mut e = start;
        let mut c = c0;
        let mut x = {
            let mut v = vec![e.line.detachment_angle()];
            v.extend_from_slice(e.line.arc_values());
            DVector::from_vec(v)
        };
        let n = x.len();
        let (mut f, mut depths) = self.residuals_and_depths(&e, c, true, &mut buf);
        let rows = f.len();
        let mut p = self.pin_margin(&e, pin, &mut buf);
        // ∂f/∂c = −w: the footprint row is weighted, the others not.
        let weights = DVector::from_fn(rows, |i, _| if i == 0 { FOOTPRINT_WEIGHT } else { 1.0 });
        let mut jac = jac0.filter(|j| j.shape() == (rows + 1, n)).cloned();
        // How far the line moved since the Jacobian was computed, and whether it was
        // computed here at all (a previous solve's is never current).
        let mut moved = 0.0;
        let mut stale = jac.is_some();
        let mut ls: Option<(LsStep, DVector<f64>)> = None;
        let mut chord_prev: Option<f64> = None;
        // Where a finer step tolerance than the default is asked (a rate for an ODE
        // integration), the line that first met the default test is kept: the
        // iteration polishes it for at most `POLISH_ITERATIONS` more steps and
        // returns it where the finer test is out of reach (a residual not smooth at
        // that level, as near the offset's jumps at Pe0 = 25).
        let mut converged: Option<Solution> = None;
        let mut it = 0;
        let outcome = (|| loop {
            it += 1;
            if converged
                .as_ref()
                .is_some_and(|s| it > s.iterations + POLISH_ITERATIONS)
            {
                return Err(LineFailure::PinNotConverged);
            }
            if it > 30 {
                return Err(LineFailure::PinNotConverged);
            }
            if jac.is_none() {
                let (jm, spent) = self.pinned_jacobian(prob, &e, c, &depths, (p.1, pin))?;
                evals += spent;
                jac = Some(jm);
                stale = false;
                moved = 0.0;
                ls = None;
                chord_prev = None;
            }
            let jm = jac.as_ref().expect("set above");
            let g = jm.row(rows).transpose();
            if ls.is_none() {
                let step = LsStep::new(&jm.rows(0, rows).into_owned());
                let u = step.solve(&weights).ok_or(LineFailure::PinSingular)?;
                ls = Some((step, u));
            }
            let (step, u) = ls.as_ref().expect("set above");
            let s0 = step.solve(&(-&f)).ok_or(LineFailure::PinSingular)?;
            let gu = g.dot(u);
            if gu.is_nan() || gu.abs() <= 1e-9 {
                return Err(LineFailure::PinIndependentOfOffset);
            }
            let dc = (OFFSET_GOAL - p.0 - g.dot(&s0)) / gu;
            let dx = &s0 + dc * u;
            if !(dx.iter().all(|v| v.is_finite()) && dc.is_finite()) {
                return Err(LineFailure::PinNonFinite);
            }
            let current = !stale && moved <= prob.jacobian_current();
            // (The pinned margin moves by up to ~10 per unit step in ρ̄: a step below
            // the tolerance is still taken while it misses the goal.)
            let pinned_ok = (p.0 - OFFSET_GOAL).abs() <= prob.pin_tolerance();
            let small = |tolerance: f64| dx.amax() <= tolerance && dc.abs() <= tolerance;
            if converged.is_none()
                && !stale
                && moved <= JACOBIAN_CURRENT
                && small(LS_STEP_TOLERANCE)
                && (p.0 - OFFSET_GOAL).abs() <= 0.25 * PIN_TOLERANCE
            {
                let line = (e.clone(), (it, evals), jac.clone(), moved, c, Some(pin));
                converged =
                    Solution::converged(line.0, line.1, line.2, line.3, line.4, line.5).ok();
            }
            if small(prob.step_tolerance()) && pinned_ok {
                if current {
                    return Solution::converged(
                        e.clone(),
                        (it, evals),
                        jac.take(),
                        moved,
                        c,
                        Some(pin),
                    );
                }
                jac = None; // confirm with a Jacobian at this line
                continue;
            }
            // A chord Jacobian's fixed point lies ≈ 0.005–0.05 of the distance moved
            // since it was computed (more for a previous solve's) from the least-squares
            // line: steps below that fraction only approach the wrong point. The step in
            // hand is still taken first (it costs one evaluation, and the Jacobian is
            // then computed nearer the answer: within `jacobian_current` of it for a warm
            // rate 0.5 % from its hint, which saves the confirming Jacobian).
            let refresh_after = !current && dx.amax() < 0.05 * moved;
            // Full steps (halved only where the line cannot be evaluated): from a
            // nearby start the iteration contracts at Gauss–Newton's rate.
            let mut lambda = 1.0;
            let mut accepted = None;
            for _ in 0..6 {
                let mut v = &x + lambda * &dx;
                v[0] = v[0].clamp(0.05, PI - 1e-3);
                for y in v.iter_mut().skip(1) {
                    *y = y.clamp(NODE_FLOOR, NODE_CAP);
                }
                if let Ok(en) = self.evaluate(prob, line_of(&v), Some(e.abar)) {
                    evals += 1;
                    accepted = Some((en, v));
                    break;
                }
                lambda *= 0.5;
            }
            let Some((en, v)) = accepted else {
                return Err(LineFailure::PinStepLeftLines);
            };
            let taken = (&v - &x).amax();
            moved += taken;
            let slow = chord_prev.is_some_and(|q| taken > 0.3 * q);
            chord_prev = Some(taken);
            if lambda < 1.0 || slow || refresh_after {
                jac = None;
            }
            e = en;
            x = v;
            c += lambda * dc;
            (f, depths) = self.residuals_and_depths(&e, c, true, &mut buf);
            p = self.pin_margin(&e, pin, &mut buf);
        })();
        // (the counts of a kept line include the polishing steps)
        outcome.or_else(|failure| {
            converged
                .map(|s| Solution {
                    evaluations: evals,
                    ..s
                })
                .ok_or(failure)
        })
    }

    /// [`Self::pinned`] until the dense minimum is the pinned one: where the dense
    /// check finds a lower angle, the offset is pinned there (the offset that lifts
    /// every angle to the goal is the largest of the angles' own, so this only
    /// raises it). Accepted with a non-negative offset and an admissible footprint;
    /// otherwise an error, and the caller solves without the pin.
    pub(super) fn pinned_line(
        &self,
        prob: Problem,
        start: Eval,
        evals: usize,
        c0: f64,
        pin: usize,
        jac0: Option<&DMatrix<f64>>,
    ) -> Result<Solution, LineFailure> {
        let mut buf = Vec::new();
        let mut s = self.pinned(prob, start, evals, c0, pin, jac0)?;
        let (mut iters, mut evals) = (0, 0);
        for _ in 0..4 {
            iters += s.iterations;
            evals += s.evaluations;
            if s.offset < 0.0 {
                return Err(LineFailure::PinNegativeOffset { offset: s.offset });
            }
            let (m, t, at) = self.dense_scan(&s.eval.line, &s.eval.rays);
            let rmax = s.eval.line.max_arc_radius();
            let m_in = if rmax > 1.0 {
                m.min(-(rmax - 1.0) * 1e3)
            } else {
                m
            };
            s.dense = Some((m, t));
            if m_in >= OFFSET_GOAL - PIN_TOLERANCE {
                if self.footprint_min(&s.eval, &mut buf) < -OFFSET_TARGET {
                    return Err(LineFailure::PinFootprint);
                }
                s.iterations = iters;
                s.evaluations = evals;
                return Ok(s);
            }
            if rmax > 1.0 || Some(at) == s.pin {
                return Err(LineFailure::PinDidNotLift {
                    margin: m,
                    angle: at,
                    pinned: s.pin,
                });
            }
            let jac = s.jac.take();
            s = self.pinned(prob, s.eval, 0, s.offset, at, jac.as_ref())?;
        }
        Err(LineFailure::PinKeptMoving)
    }
}
