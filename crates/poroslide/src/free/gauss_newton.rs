//! Gauss–Newton on the margins of a line at a fixed offset: fresh or chord Jacobians,
//! backtracking, and the least-squares step.

use super::*;

impl FreeModel {
    /// Newton's method for a square system (Broyden updates), Gauss–Newton for a
    /// least-squares one (chord Jacobian, refreshed when progress is slow and to
    /// confirm convergence); analytic node columns where the line is factored (else
    /// finite differences), backtracking,
    /// on [`Self::residuals`]: for the free-arc values at the line's `θ_d`, or, when
    /// `joint`, for `θ_d` too.
    pub(super) fn solve_arc(
        &self,
        prob: Problem,
        line: ContourLine,
        guess: Option<f64>,
        c: f64,
    ) -> Result<Solution, LineFailure> {
        if line.is_circle() {
            return Err(LineFailure::CircleStart);
        }
        let e = self.evaluate(prob, line, guess)?;
        self.newton(prob, e, 1, c, false, None)
    }

    /// Newton from the evaluated line `start` (`evals` evaluations spent on it),
    /// optionally with a Jacobian from a previous solve at a nearby point (e.g. the
    /// same line at another offset `c`, which shifts the residuals without changing
    /// their slopes). The Jacobian only steers the iteration: the result is accepted
    /// on its true residuals, so it is the same root to the tolerance either way.
    pub(super) fn newton(
        &self,
        prob: Problem,
        start: Eval,
        mut evals: usize,
        c: f64,
        joint: bool,
        jac0: Option<(DMatrix<f64>, f64)>,
    ) -> Result<Solution, LineFailure> {
        let tol = self.config.tolerance;
        let stall = 3e-3f64.max(1e3 * tol);
        let mut buf = Vec::new();
        if start.line.is_circle() {
            return Err(LineFailure::CircleStart);
        }
        let td0 = start.line.detachment_angle();
        let mut e = start;
        let mut x = if joint {
            let mut v = vec![td0];
            v.extend_from_slice(e.line.arc_values());
            DVector::from_vec(v)
        } else {
            DVector::from_column_slice(e.line.arc_values())
        };
        let n = x.len();
        let (mut f, mut f_depths) = self.residuals_with_depths(&e, c, joint, &mut buf);
        // More margins than unknowns: Gauss–Newton on their squares; the residuals
        // then do not vanish and convergence is on the step.
        let rows = f.len();
        let square = rows == n;
        // (A least-squares iteration ends only on a small step from a Jacobian fresh at
        // the current line, below: a chord Jacobian's fixed point, where J_oldᵀ f = 0,
        // is not the least-squares minimum when the residual does not vanish, and
        // would make the answer depend on where the iteration started.)
        let converged = |f: &DVector<f64>, _step: Option<&DVector<f64>>| square && f.amax() <= tol;
        let (mut jac, mut moved) = match jac0.filter(|(j, _)| j.shape() == (rows, n)) {
            Some((j, m)) => (Some(j), m),
            None => (None, f64::INFINITY),
        };
        // The least-squares Jacobian's SVD, kept while the (chord) Jacobian is.
        let mut svd: Option<LsStep> = None;
        // The last accepted step with the current Jacobian.
        let mut chord_prev: Option<f64> = None;
        let mut fresh = false;
        let mut it = 0;
        let mut last_step: Option<DVector<f64>> = None;
        // Columns by full evaluations once the first-order ones failed to give a
        // descent direction (they are first order in the line's change only).
        let mut exact_columns = false;
        while !converged(&f, last_step.as_ref()) {
            it += 1;
            if it > 40 {
                if (square && f.amax() <= stall)
                    || (!square && last_step.as_ref().is_some_and(|s| s.amax() <= LS_STALL))
                {
                    break;
                }
                return Err(LineFailure::NotConverged {
                    max_residual: f.amax(),
                });
            }
            if jac.is_none() {
                let start = (&e, &x, &f, f_depths.as_deref());
                jac = Some(self.fresh_jacobian(
                    prob,
                    start,
                    (c, joint, !exact_columns),
                    &mut evals,
                    &mut buf,
                )?);
                svd = None;
                fresh = true;
                moved = 0.0;
                chord_prev = None;
            }
            let jm = jac.as_ref().expect("set above");
            let solved = if square {
                jm.clone().lu().solve(&(-&f))
            } else {
                svd.get_or_insert_with(|| LsStep::new(jm)).solve(&(-&f))
            };
            let step = match solved {
                Some(s) if s.iter().all(|v| v.is_finite()) => s,
                _ => {
                    if fresh {
                        return Err(LineFailure::SingularJacobian);
                    }
                    jac = None;
                    continue;
                }
            };
            if !square && step.amax() <= prob.step_tolerance() {
                // A Jacobian from within `jacobian_current` of this line: its chord
                // fixed point is the minimum to ≈ the rate of Gauss–Newton (≈ 0.04
                // here) times that distance, below the tolerance.
                if fresh || moved <= prob.jacobian_current() {
                    break; // the Gauss–Newton step is below the line's resolution
                }
                jac = None; // confirm with a Jacobian at this line
                continue;
            }
            let f0 = f.norm();
            // Sufficient decrease (Armijo) of ‖f‖²: relative to the decrease the linear
            // model predicts (2λ‖J s‖² for a Gauss–Newton step), as a least-squares
            // residual does not vanish at the solution.
            let predicted = 2.0 * (jm * &step).norm_squared();
            let (lambda, accepted) = self.line_search(
                prob,
                (&e, &x, &step),
                (f0, predicted),
                (c, joint, square),
                &mut evals,
                &mut buf,
            );
            match accepted {
                Some((en, v, fnew, dnew)) => {
                    let dx = &v - &x;
                    let df = &fnew - &f;
                    let dxn = dx.norm_squared();
                    // Broyden's update for a square system; a least-squares one keeps
                    // its Jacobian (chord Gauss–Newton: with a small residual a fresh
                    // Jacobian converges in a few steps, a Broyden-updated one only
                    // linearly, at a ratio ≈ 0.6).
                    if square && dxn > 0.0 {
                        let jm = jac.as_mut().expect("set");
                        let u = (&df - &*jm * &dx) / dxn;
                        *jm += u * dx.transpose();
                    }
                    fresh = false;
                    moved += dx.amax();
                    e = en;
                    x = v;
                    // Slow progress: a fresh Jacobian. (A least-squares residual does
                    // not vanish: there a shortened step or steps that shrink slowly
                    // say the Jacobian is poor.)
                    let slow = if square {
                        fnew.norm() > 0.1 * f0
                    } else {
                        // (compared within one Jacobian only: the first step after a
                        // refresh corrects the previous one's bias and may be larger)
                        chord_prev.is_some_and(|p| dx.amax() > 0.3 * p)
                    };
                    chord_prev = Some(dx.amax());
                    if lambda < 1.0 || slow {
                        jac = None;
                    }
                    f = fnew;
                    f_depths = dnew;
                    last_step = Some(dx);
                }
                None => {
                    if fresh {
                        // A Gauss–Newton step that cannot decrease the residual from
                        // a fresh Jacobian: at the least-squares minimum if it is tiny.
                        if (square && f.amax() <= stall) || (!square && step.amax() <= LS_STALL) {
                            break;
                        }
                        if !exact_columns && e.factor.is_some() {
                            exact_columns = true;
                            jac = None;
                            continue;
                        }
                        if !square {
                            // Stalled on a non-smooth residual (the band minimum of a
                            // margin switching between depths): the line is returned
                            // as it is, and the callers' dense acceptance check, which
                            // is the definition, decides.
                            break;
                        }
                        return Err(LineFailure::LineSearch {
                            max_residual: f.amax(),
                            step: step.amax(),
                        });
                    }
                    jac = None;
                }
            }
        }
        Solution::converged(e, (it, evals), jac, moved, c, None)
    }

    /// A fresh Jacobian of the residuals at `(e, x)` (residuals `f` at band depths
    /// `depths`): the node columns analytically from the line's least-squares
    /// factorization where it has one and `(c, joint, analytic)` allows it (first
    /// order in the line's change, as the finite differences of the linearized
    /// evaluations were: one pass for all columns), θ_d, which moves the
    /// collocation, and the rest by differences.
    pub(super) fn fresh_jacobian(
        &self,
        prob: Problem,
        (e, x, f, depths): (&Eval, &DVector<f64>, &DVector<f64>, Option<&[f64]>),
        (c, joint, analytic_allowed): (f64, bool, bool),
        evals: &mut usize,
        buf: &mut Vec<f64>,
    ) -> Result<DMatrix<f64>, LineFailure> {
        let (rows, n) = (f.len(), x.len());
        let td0 = e.line.detachment_angle();
        let mut jm = DMatrix::zeros(rows, n);
        // The node columns share the line's least-squares factorization.
        let tangent = e.factor.as_ref().filter(|_| analytic_allowed).map(|fa| {
            let ti = self
                .kernels
                .integral_tangent(&e.line, &e.shape.alpha, &e.shape.beta);
            (fa.tangent(), ti)
        });
        // Contour scope: each row at the band depth of its minimum on the base line
        // (envelope theorem), differenced against the same rows.
        let analytic = match (depths, &tangent) {
            (Some(d), Some(tg)) => self.node_jacobian(prob, e, joint, d, tg, None)?,
            _ => None,
        };
        let f_base = match (depths, &analytic) {
            (_, Some(_)) if !joint => f.clone(), // unused
            (Some(d), _) => self.residuals_at_depths(e, c, joint, d, buf),
            (None, _) => f.clone(),
        };
        for col in 0..n {
            if let Some(a) = &analytic {
                if !(joint && col == 0) {
                    jm.set_column(col, &a.column(col - joint as usize));
                    continue;
                }
            }
            let mut v = x.clone();
            let hstep = if joint && col == 0 { 1e-7 } else { -1e-7 };
            v[col] += hstep;
            let ej = self.evaluate_near(
                prob,
                e,
                tangent.as_ref(),
                newton_line(&v, joint, td0),
                Some(e.abar),
            )?;
            *evals += 1;
            let fj = match depths {
                Some(d) => self.residuals_at_depths(&ej, c, joint, d, buf),
                None => self.residuals(&ej, c, joint, buf),
            };
            for row in 0..rows {
                jm[(row, col)] = (fj[row] - f_base[row]) / hstep;
            }
        }
        Ok(jm)
    }

    /// The backtracking line search along `step` from `(e, x)`: the step length
    /// (1, ½, …, 12 halvings) and the first iterate with a sufficient decrease
    /// (Armijo) of ‖f‖² — relative to the decrease the linear model predicts
    /// (`predicted`, 2λ‖J s‖² for a Gauss–Newton step), as a least-squares residual
    /// does not vanish at the solution; for a square system ‖f‖ itself. `None` if no
    /// length decreased it.
    #[allow(clippy::type_complexity)]
    pub(super) fn line_search(
        &self,
        prob: Problem,
        (e, x, step): (&Eval, &DVector<f64>, &DVector<f64>),
        (f0, predicted): (f64, f64),
        (c, joint, square): (f64, bool, bool),
        evals: &mut usize,
        buf: &mut Vec<f64>,
    ) -> (
        f64,
        Option<(Eval, DVector<f64>, DVector<f64>, Option<Vec<f64>>)>,
    ) {
        let tol = self.config.tolerance;
        let td0 = e.line.detachment_angle();
        let mut lambda = 1.0;
        for _ in 0..12 {
            let mut v = x + lambda * step;
            clamp_unknowns(&mut v, joint);
            if let Ok(en) = self.evaluate(prob, newton_line(&v, joint, td0), Some(e.abar)) {
                *evals += 1;
                let (fnew, dnew) = self.residuals_with_depths(&en, c, joint, buf);
                let enough = if square {
                    fnew.norm() < (1.0 - 1e-4 * lambda) * f0 || fnew.amax() <= tol
                } else {
                    fnew.norm_squared() <= f0 * f0 - 1e-4 * lambda * predicted
                };
                if enough {
                    return (lambda, Some((en, v, fnew, dnew)));
                }
            }
            lambda *= 0.5;
        }
        (lambda, None)
    }
}

/// The line of Gauss–Newton's unknowns `x`: `(θ_d, arc values)` when `joint`, else
/// the arc values at the detachment angle `td0`.
pub(super) fn newton_line(x: &DVector<f64>, joint: bool, td0: f64) -> ContourLine {
    if joint {
        ContourLine::new(x[0], &x.as_slice()[1..])
    } else {
        ContourLine::new(td0, x.as_slice())
    }
}

/// Gauss–Newton's unknowns kept in range: θ_d in `[0.05, π − 1e-3]`, the arc values
/// in `[NODE_FLOOR, NODE_CAP]`.
pub(super) fn clamp_unknowns(v: &mut DVector<f64>, joint: bool) {
    for (i, y) in v.iter_mut().enumerate() {
        *y = if joint && i == 0 {
            y.clamp(0.05, PI - 1e-3)
        } else {
            y.clamp(NODE_FLOOR, NODE_CAP)
        };
    }
}
