//! The largest-area admissible line from a start line (offset-free solve, pinned
//! offset, secant fallback, detachment passes), continuation, and acceptance.

use super::*;

impl FreeModel {
    /// The largest-area admissible line (MODEL.md §10). At a fixed detachment angle
    /// the free arc recedes exactly as far as the criterion demands
    /// ([`Self::solve_arc`]); the area grows with `θ_d` until the footprint itself
    /// violates the criterion, so the solution leaves the footprint at the largest
    /// `θ_d` whose footprint margin is non-negative (a bracketed secant on that
    /// margin). The offset `c` then lifts the arc's margins between nodes (where the
    /// series rings near the slope jump at `θ_d`) to pass the dense check.
    pub(super) fn solve_line(
        &self,
        prob: Problem,
        start: ContourLine,
        guess: Option<f64>,
        jac_hint: Option<&DMatrix<f64>>,
        offset_hint: Option<(f64, usize)>,
        start_evaluation: Option<&LineEvaluation>,
    ) -> Result<Solution, LineFailure> {
        let mut buf = Vec::new();
        // The start line at this problem: from its kept evaluation where the hint has
        // one (the same bits), else evaluated.
        let evaluate_start = |line: ContourLine, guess: Option<f64>| match start_evaluation {
            Some(LineEvaluation(kept)) => {
                let (shape, factor) = &**kept;
                self.balance(prob, line, shape.clone(), Some(factor.clone()), guess)
                    .map(|e| (e, 0))
            }
            None => self.evaluate(prob, line, guess).map(|e| (e, 1)),
        };
        // A nearby state's pinned offset: the same pin from its offset and line first
        // (one Gauss–Newton phase instead of the offset-free solve and the offset's).
        if let Some((c0, pin)) = offset_hint.filter(|&(c0, _)| c0 > 0.0) {
            if !start.is_circle() {
                if let Ok(s) = evaluate_start(start.clone(), guess)
                    .and_then(|(e, n)| self.pinned_line(prob, e, n, c0, pin, jac_hint))
                {
                    return Ok(s);
                }
            }
        }
        let line = start;
        let abar = guess;
        let (mut iters, mut evals) = (0usize, 0usize);
        // Fast path: θ_d and the arc together (the footprint margin vanishing at θ_d),
        // accepted when the footprint is admissible everywhere before θ_d.
        let first = if line.is_circle() {
            Err(LineFailure::CircleStart)
        } else {
            evaluate_start(line.clone(), abar).and_then(|(e, n)| {
                // A neighbour's Jacobian: stale in the problem, so never "current".
                let j0 = jac_hint.map(|j| (j.clone(), f64::INFINITY));
                self.newton(prob, e, n, 0.0, true, j0)
            })
        };
        if let Ok(s) = first {
            iters += s.iterations;
            evals += s.evaluations;
            let fp = self.footprint_min(&s.eval, &mut buf);
            let mut s = s;
            let dense = self.dense_of(&mut s);
            // (The pinned offset is the contour scope's; the axis scope keeps the
            // secant's rule, an offset only where the dense minimum is negative.)
            let no_offset_above = if self.config.edge.scope == EdgeScope::Contour {
                OFFSET_GOAL - PIN_TOLERANCE
            } else {
                -OFFSET_TARGET
            };
            if fp >= -OFFSET_TARGET && dense >= no_offset_above {
                // The offset-free line already meets the goal: no offset.
                s.iterations = iters;
                s.evaluations = evals;
                return Ok(s);
            }
            // The offset at which the dense minimum reaches the goal, pinned at the
            // offset-free line's lowest angle (moved to a lower one if the minimum moves
            // there); the offset also lifts the footprint, whose margin at θ_d follows it.
            let (_, _, pin) = self.dense_scan(&s.eval.line, &s.eval.rays);
            let c0 = OFFSET_GOAL - dense.min(fp).min(0.0);
            if let Ok(mut sp) = self.pinned_line(prob, s.eval.clone(), 0, c0, pin, None) {
                sp.iterations += iters;
                sp.evaluations += evals;
                return Ok(sp);
            }
            if fp >= -OFFSET_TARGET {
                let counts = (&mut iters, &mut evals);
                if let Some(sc) = self.offset_secant(prob, s, dense.min(fp), counts, &mut buf) {
                    return Ok(sc);
                }
            }
        }
        self.detachment_passes(prob, line, abar, (iters, evals))
    }

    /// Lifts the arc between its nodes by an offset, θ_d still free: a secant on the
    /// dense minimum m(c) towards [`OFFSET_GOAL`] (the minimum follows the offset at a
    /// rate that varies, about ½ to 1), from the offset-free solution `s` whose
    /// minimum (dense or footprint) is `m0`. Accepted where the minimum falls in
    /// `[−OFFSET_TARGET, OFFSET_SLACK]`; the counts accumulate every round's.
    pub(super) fn offset_secant(
        &self,
        prob: Problem,
        s: Solution,
        m0: f64,
        (iters, evals): (&mut usize, &mut usize),
        buf: &mut Vec<f64>,
    ) -> Option<Solution> {
        let (mut c_prev, mut m_prev) = (0.0, m0);
        let mut cj = (OFFSET_GOAL - m_prev).max(0.0);
        let mut cur = s;
        for _round in 0..40 {
            // From the previous round's line and Jacobian: only the offset moved.
            let jac0 = cur.jac.take().map(|j| (j, cur.jac_moved));
            let Ok(mut sc) = self.newton(prob, cur.eval.clone(), 0, cj, true, jac0) else {
                break;
            };
            *iters += sc.iterations;
            *evals += sc.evaluations;
            let d = self.dense_of(&mut sc);
            let fp = self.footprint_min(&sc.eval, buf);
            let m = d.min(fp);
            cur = sc;
            if (-OFFSET_TARGET..=OFFSET_SLACK).contains(&m) {
                cur.iterations = *iters;
                cur.evaluations = *evals;
                return Some(cur);
            }
            let slope = (m - m_prev) / (cj - c_prev);
            let slope = if slope.is_finite() && (0.1..=10.0).contains(&slope) {
                slope
            } else {
                1.0
            };
            (c_prev, m_prev) = (cj, m);
            cj = (cj + (OFFSET_GOAL - m) / slope).max(0.0);
        }
        None
    }

    /// The largest `θ_d` whose footprint is admissible, by a bracketed secant
    /// (Illinois) on the footprint margin of the arc solved at each `θ_d`
    /// ([`Self::solve_arc`]) from `line`, at an offset raised (up to four passes)
    /// until the arc passes the dense check. `counts`: iterations and evaluations
    /// spent before.
    pub(super) fn detachment_passes(
        &self,
        prob: Problem,
        mut line: ContourLine,
        mut abar: Option<f64>,
        (mut iters, mut evals): (usize, usize),
    ) -> Result<Solution, LineFailure> {
        let mut buf = Vec::new();
        let dtol = self.config.detach_tolerance;
        let mut c = 0.0;
        let mut sol: Option<Solution> = None;
        for _pass in 0..4 {
            // φ(θ_d) = footprint margin of the arc solved at θ_d.
            let mut phi = |td: f64,
                           from: &ContourLine,
                           abar: Option<f64>|
             -> Result<(f64, Solution), LineFailure> {
                let l = ContourLine::new(td, from.arc_values());
                let s = self.solve_arc(prob, l, abar, c)?;
                let f = self.footprint_min(&s.eval, &mut buf);
                Ok((f, s))
            };
            let td0 = line.detachment_angle();
            let (f0, s0) = phi(td0, &line, abar)?;
            iters += s0.iterations;
            evals += s0.evaluations;
            // Bracket: step towards the sign change.
            let dir = if f0 > 0.0 { 1.0 } else { -1.0 };
            let mut step = 0.5f64.to_radians();
            let (mut ta, mut fa, mut sa) = (td0, f0, s0);
            let mut bracket = None;
            for _ in 0..60 {
                let tb = (ta + dir * step).clamp(0.05, PI - 1e-3);
                if tb == ta {
                    break;
                }
                let (fb, sb) = phi(tb, &sa.eval.line, Some(sa.eval.abar))?;
                iters += sb.iterations;
                evals += sb.evaluations;
                if (fb > 0.0) != (fa > 0.0) {
                    bracket = Some(((ta, fa, sa.clone()), (tb, fb, sb)));
                    break;
                }
                ta = tb;
                fa = fb;
                sa = sb;
                step *= 1.5;
            }
            let ((mut t1, mut f1, mut s1), (mut t2, mut f2, mut s2)) =
                bracket.ok_or(LineFailure::NoDetachmentBracket)?;
            // Illinois on the bracket; the admissible end (f ≥ 0) is kept.
            let (mut side, mut it) = (0i32, 0);
            while (t1 - t2).abs() > dtol && it < 60 {
                it += 1;
                let t = (t1 * f2 - t2 * f1) / (f2 - f1);
                let t = if t.is_finite() && (t - t1) * (t - t2) < 0.0 {
                    t
                } else {
                    0.5 * (t1 + t2)
                };
                let from = if (t - t1).abs() < (t - t2).abs() {
                    &s1
                } else {
                    &s2
                };
                let (ft, st) = phi(t, &from.eval.line, Some(from.eval.abar))?;
                iters += st.iterations;
                evals += st.evaluations;
                if (ft > 0.0) == (f1 > 0.0) {
                    t1 = t;
                    f1 = ft;
                    s1 = st;
                    if side == 1 {
                        f2 *= 0.5;
                    }
                    side = 1;
                } else {
                    t2 = t;
                    f2 = ft;
                    s2 = st;
                    if side == -1 {
                        f1 *= 0.5;
                    }
                    side = -1;
                }
                if ft.abs() < 1e-12 {
                    break;
                }
            }
            let mut s = if f1 >= f2 { s1 } else { s2 };
            // Dense check of the free arc between the nodes: offset c to pass it.
            let dense = self.dense_of(&mut s);
            line = s.eval.line.clone();
            abar = Some(s.eval.abar);
            let fp = self.footprint_min(&s.eval, &mut buf);
            let deficit = (fp.min(0.0) - dense.min(0.0)).max(0.0);
            sol = Some(s);
            if dense >= -OFFSET_TARGET || deficit <= 0.0 {
                break;
            }
            c += 1.1 * deficit;
        }
        let mut s = sol.expect("at least one pass");
        s.iterations = iters;
        s.evaluations = evals;
        Ok(s)
    }

    /// Continuation in `λ` (Pe0 or ā) from `l0` (line `start`) to `l1`.
    pub(super) fn continuation<F: Fn(f64) -> Problem>(
        &self,
        prob_at: F,
        l0: f64,
        l1: f64,
        start: ContourLine,
        abar: f64,
        mode: Mode,
    ) -> Result<ContactState, LineFailure> {
        let mut cur = self.solve_line(prob_at(l0), start, Some(abar), None, None, None)?;
        let mut lc = l0;
        let mut prev: Option<(f64, ContourLine)> = None;
        let span = (l1 - l0).abs();
        let mut step = (0.08 * l0.abs().max(1.0)).min(span).max(1e-12);
        let dir = (l1 - l0).signum();
        let (mut iters, mut evals) = (cur.iterations, cur.evaluations);
        for _ in 0..400 {
            let remaining = (l1 - lc).abs();
            if remaining <= 1e-14 * l1.abs().max(1.0) {
                cur.iterations = iters;
                cur.evaluations = evals;
                return self.accept(prob_at(l1), cur, mode);
            }
            let h = step.min(remaining);
            let l = if h == remaining { l1 } else { lc + dir * h };
            // (the first step starts from the current line itself, whose evaluation is
            // at hand)
            let (line, kept) = match &prev {
                Some((lp, pl)) => (extrapolate(pl, *lp, &cur.eval.line, lc, l), None),
                None => (cur.eval.line.clone(), cur.eval.kept()),
            };
            // A step is taken only if its line passes the acceptance check: a zig-zag
            // line of node collocation (MODEL.md §10 pitfall) fails it, and a smaller
            // step then follows the smooth branch.
            let hint = cur.pin.map(|p| (cur.offset, p));
            let res = self
                .solve_line(
                    prob_at(l),
                    line,
                    Some(cur.eval.abar),
                    cur.jac.as_ref(),
                    hint,
                    kept.as_ref(),
                )
                .and_then(|mut s| self.check(&mut s).map(|_| s));
            match res {
                Ok(s) => {
                    iters += s.iterations;
                    evals += s.evaluations;
                    let fast = s.iterations <= 12;
                    prev = Some((lc, cur.eval.line.clone()));
                    cur = s;
                    lc = l;
                    if fast {
                        step *= 1.5;
                    }
                }
                Err(e) => {
                    step *= 0.35;
                    if step < 1e-6 * span.max(1e-3) {
                        return Err(e);
                    }
                }
            }
        }
        Err(LineFailure::ContinuationTooLong)
    }

    /// Final state with the whole-contour acceptance check (without the quantities
    /// that only the dissipation integral gives — friction, `I`: `None` — when
    /// `mode.derived` is false).
    pub(super) fn accept(
        &self,
        prob: Problem,
        mut s: Solution,
        mode: Mode,
    ) -> Result<ContactState, LineFailure> {
        let (m, theta) = self.check(&mut s)?;
        let counts = (s.iterations, s.evaluations);
        let state = self.state_of(prob, &s.eval, counts, m, mode.derived);
        Ok(ContactState {
            // Where its dense check binds, steady state or rate alike
            // (`ContactState::binding_angle`).
            binding_angle: Some(theta),
            free: state.free.map(|solution| FreeSolution {
                offset: s.offset,
                warm: WarmStart {
                    jacobian: s.jac.map(Arc::new),
                    pin: s.pin,
                    ..solution.warm
                },
                ..solution
            }),
            ..state
        })
    }

    /// The whole-contour acceptance check of a candidate (MODEL.md §10): admissible
    /// on the dense set of angles, not visibly slack, inside the footprint. Returns
    /// the dense margin and its angle. Continuation steps only need this, not the derived state
    /// (whose dissipation integral costs as much as a few line evaluations).
    pub(super) fn check(&self, s: &mut Solution) -> Result<(f64, f64), LineFailure> {
        let (m, t) = self.dense_pair(s);
        if s.offset > MAX_OFFSET {
            return Err(LineFailure::OffsetTooLarge { offset: s.offset });
        }
        if !s.eval.line.is_circle() && m > MAX_SLACK {
            // Admissible but with a large margin everywhere: not the largest-area line
            // (a stalled offset iteration); the callers fall back to continuation.
            return Err(LineFailure::Slack { margin: m });
        }
        if m.is_nan() {
            return Err(LineFailure::MarginNotFinite { theta: t });
        }
        if m < -self.config.check_tolerance {
            return Err(LineFailure::ViolatesCriterion {
                margin: m,
                theta: t,
            });
        }
        let rmax = s.eval.line.max_arc_radius();
        if rmax > 1.0 + 1e-9 {
            return Err(LineFailure::LeavesFootprint { rho: rmax });
        }
        Ok((m, t))
    }
}

/// Secant predictor of a line at `l` from lines at `l0` and `l1`.
pub(super) fn extrapolate(
    a: &ContourLine,
    l0: f64,
    b: &ContourLine,
    l1: f64,
    l: f64,
) -> ContourLine {
    if a.is_circle() || b.is_circle() || a.arc_values().len() != b.arc_values().len() {
        return b.clone();
    }
    let r = (l - l1) / (l1 - l0);
    let td = (b.detachment_angle() + r * (b.detachment_angle() - a.detachment_angle()))
        .clamp(0.02, PI - 1e-3);
    let arc: Vec<f64> = b
        .arc_values()
        .iter()
        .zip(a.arc_values())
        .map(|(&y1, &y0)| (y1 + r * (y1 - y0)).clamp(NODE_FLOOR, NODE_CAP))
        .collect();
    ContourLine::new(td, &arc)
}
