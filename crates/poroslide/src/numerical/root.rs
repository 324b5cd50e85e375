//! The largest admissible ζ (MODEL.md §7, selection rule): bracketing from the
//! circle or from a hint, Brent, verification on the whole contour, and which
//! admissible range the root ends (`disconnected_branch`).
//!
//! The Brent iteration ([`brent_root`]) is not taken from `roots`: the answer is the
//! best *admissible* end of the bracket (M ≥ 0), not the point of smallest |M|, and
//! every evaluation is recorded (the history that gives the warm start's slope and
//! the branch check). Tested by the dense stress scans
//! (`tests/largest_admissible.rs`) and the cold/warm agreement tests.

use super::*;
use crate::numerics::brent_root;

impl NumericalModel {
    /// Largest admissible ζ (cold: bracket downward from 1; warm: bracket
    /// around the hint), then Brent. `eval(ζ, θ-hint)` returns `(M, θ*)`;
    /// `first_step` is the initial downward step of the cold bracket.
    pub(super) fn largest_zeta<F>(
        &self,
        mut eval: F,
        first_step: f64,
        warm: Option<Warm>,
    ) -> Result<Root, RootErr>
    where
        F: FnMut(f64, Option<f64>) -> Result<(f64, f64), SolverError>,
    {
        let zmin = self.config.zeta_min;
        let ztop = self.zeta_top();
        let mut hist: Vec<(f64, f64)> = Vec::with_capacity(24);
        let mut hint: Option<f64> = None;
        let mut ev = |z: f64, hint: &mut Option<f64>, hist: &mut Vec<(f64, f64)>| {
            let (m, th) = eval(z, *hint).map_err(RootErr::Solver)?;
            *hint = Some(th);
            hist.push((z, m));
            Ok::<f64, RootErr>(m)
        };
        let (lo, m_lo, hi, m_hi);
        if let Some(w) = warm {
            // Warm bracket: Newton-like step from the hint with the previous
            // slope (10 % overshoot), expanded ×4 until the sign changes.
            let z0 = w.zeta.clamp(zmin, ztop);
            hint = Some(w.theta);
            let m0 = ev(z0, &mut hint, &mut hist)?;
            let slope = w
                .slope
                .filter(|s| s.is_finite() && *s < 0.0)
                .unwrap_or(-50.0);
            let up = m0 >= 0.0; // admissible: the root lies above
            let mut step = (1.1 * (m0 / slope).abs() + 1e-9).min(0.05);
            let (mut za, mut ma) = (z0, m0);
            let mut steps = 0;
            loop {
                steps += 1;
                if steps > BRACKET_STEPS {
                    return Err(RootErr::Bracket);
                }
                let z1 = if up {
                    (za + step).min(ztop)
                } else {
                    (za - step).max(zmin)
                };
                let m1 = ev(z1, &mut hint, &mut hist)?;
                if (m1 >= 0.0) != up {
                    if up {
                        (lo, m_lo, hi, m_hi) = (za, ma, z1, m1);
                    } else {
                        (lo, m_lo, hi, m_hi) = (z1, m1, za, ma);
                    }
                    break;
                }
                if up && z1 >= ztop {
                    return Ok(Root::new(z1, &hist, hint));
                }
                if !up && z1 <= zmin {
                    return Err(RootErr::NoAdmissible);
                }
                za = z1;
                ma = m1;
                step *= 4.0;
            }
        } else {
            let mut h = 1.0;
            let mut mh = f64::NAN; // inadmissible side (M < 0)
            let mut step = first_step.clamp(1e-6, 0.5);
            let (mut l, mut ml);
            // The first step comes from the near-circle estimate of the root: grow
            // gently at first (a tight bracket saves Brent iterations), then double.
            let mut tries = 0;
            let mut steps = 0;
            loop {
                steps += 1;
                if steps > BRACKET_STEPS {
                    return Err(RootErr::Bracket);
                }
                l = (1.0 - step).max(zmin);
                let m = ev(l, &mut hint, &mut hist)?;
                ml = m;
                if m >= 0.0 {
                    break;
                }
                if l <= zmin {
                    return Err(RootErr::NoAdmissible);
                }
                h = l;
                mh = m;
                step *= if tries < 2 { 1.15 } else { 2.0 };
                tries += 1;
            }
            if mh.is_nan() {
                // First trial already admissible: M(1⁻) from a tiny step.
                let m = ev(ztop, &mut hint, &mut hist)?;
                if m >= 0.0 {
                    return Ok(Root::new(ztop, &hist, hint));
                }
                h = ztop;
                mh = m;
            }
            (lo, m_lo, hi, m_hi) = (l, ml, h, mh);
        }
        // Brent root on [lo, hi], M(lo) ≥ 0 > M(hi); the admissible iterate of
        // largest ζ kept.
        // The search only has to find the root's cell (`finish_root`).
        let tol = 0.25 * self.root_cell();
        let mut best_admissible = (lo, m_lo);
        let ((b, fb), (c, fc)) = brent_root(
            |z| ev(z, &mut hint, &mut hist),
            (lo, m_lo),
            (hi, m_hi),
            tol,
            100,
            |b, fb| {
                if fb >= 0.0 && b > best_admissible.0 {
                    best_admissible = (b, fb);
                }
            },
        )?;
        // Return the admissible end of the final bracket.
        let z = if fb >= 0.0 {
            b
        } else if fc >= 0.0 {
            c
        } else {
            best_admissible.0
        };
        Ok(Root::new(z, &hist, hint))
    }

    /// Common root driver of `steady` and `rate`: hinted (local-angle) margins,
    /// then a full-contour check at the root, redone with full scans if another
    /// binding point is worse. On success `data` holds the shape of the last margin
    /// evaluated (the caller evaluates what it needs at the root).
    pub(super) fn solve_root<P>(
        &self,
        mut params: P,
        first_step: f64,
        warm: Option<Warm>,
        data: &mut ShapeData,
        buf: &mut [f64],
    ) -> Result<Root, RootErr>
    where
        P: FnMut(&ShapeData) -> Result<MarginParams, SolverError>,
    {
        let run = |full: bool,
                   step: f64,
                   warm: Option<Warm>,
                   data: &mut ShapeData,
                   buf: &mut [f64],
                   params: &mut P| {
            self.largest_zeta(
                |z, hint| {
                    self.shape_data(z, data)?;
                    let mp = params(data)?;
                    Ok(self.margin(data, mp, if full { None } else { hint }, buf))
                },
                step,
                warm,
            )
        };
        // A hint on a disconnected range is no guide: a hinted search finds the
        // top of the hint's own range, and a higher range may have reappeared.
        let mut warm = warm.filter(|w| !w.disconnected);
        let mut root = match (warm, run(false, first_step, warm, data, buf, &mut params)) {
            (Some(w), Ok(r)) if (r.zeta - w.zeta).abs() <= BRANCH_CONTINUITY => r,
            // The hint's range ended or moved far (a hinted search may then step over
            // a narrow range above): the answer is the cold search's.
            (Some(_), Ok(_) | Err(RootErr::NoAdmissible)) => {
                warm = None;
                run(false, first_step, None, data, buf, &mut params)?
            }
            (_, r) => r?,
        };
        // The finish's first margin is a full-contour scan next to the root: well
        // below zero there, another binding point is worse than the one the hinted
        // search followed, and the search is redone with full scans.
        root = match self.finish_root(&root, &mut params, data, buf)? {
            Some(finished) => finished,
            None => {
                let e = root.evals + 1;
                let mut full = run(true, 1.0 - root.zeta, None, data, buf, &mut params)?;
                full.evals += e;
                self.finish_root(&full, &mut params, data, buf)?
                    .unwrap_or(full)
            }
        };
        // Which admissible range the root ends. A hinted root that
        // moved continuously from its hint stays on the hint's range; otherwise scan.
        root.disconnected = match warm {
            Some(w) if (root.zeta - w.zeta).abs() <= BRANCH_CONTINUITY => false,
            _ if root.zeta < 1.0 => {
                let (rises, evals) = self
                    .margin_rises_above(&root, &mut params, data, buf)
                    .map_err(RootErr::Solver)?;
                root.evals += evals;
                rises
            }
            _ => false,
        };
        Ok(root)
    }

    /// The root to the last bits, the same whatever search found it: a sweep's
    /// warm-started solve, a single cold solve and an ODE's hinted right-hand side
    /// give the same bits for the same arguments.
    ///
    /// The searches above end near the root at a point that depends on their hint
    /// (and their margins carry the hint's angle). The finish starts afresh from data
    /// of the root's *cell* only: ζ is cut into cells of [`Self::root_cell`] (a power
    /// of two, so the cell ends are exact floats); the margin at the cell's lower end
    /// is a full-contour scan (no hint), the one at its upper end takes its angle from
    /// it, and the root is the secant's zero across the cell (on a cell this narrow `M`
    /// is nearly linear: the zero is within ~w²|M''/M'|/8 of the root). Every number of
    /// the finish is a function of the cell alone. A cell whose ends do not bracket the
    /// root is replaced by its neighbour (the search ends within a quarter cell of
    /// the root); a root at the circle's end of the range is that end.
    ///
    /// The returned slope is the secant of `M` across the cell, the binding angle the
    /// cell ends' angles interpolated to the root.
    ///
    /// `None` when the first full-contour margin is below −1e-9 or the root is not in
    /// the cell or its neighbours: the hinted search followed a binding point that is
    /// not the worst, and [`Self::solve_root`] redoes it with full scans.
    fn finish_root<P>(
        &self,
        root: &Root,
        params: &mut P,
        data: &mut ShapeData,
        buf: &mut [f64],
    ) -> Result<Option<Root>, RootErr>
    where
        P: FnMut(&ShapeData) -> Result<MarginParams, SolverError>,
    {
        let zmin = self.config.zeta_min;
        let ztop = self.zeta_top();
        if !(root.zeta > zmin && root.zeta < ztop) {
            return Ok(Some(root.clone()));
        }
        let cell = self.root_cell();
        let mut history = root.history.clone();
        let mut ev = |z: f64, hint: Option<f64>, history: &mut Vec<(f64, f64)>| {
            self.shape_data(z, data).map_err(RootErr::Solver)?;
            let mp = params(data).map_err(RootErr::Solver)?;
            let (m, th) = self.margin(data, mp, hint, buf);
            history.push((z, m));
            Ok::<(f64, f64), RootErr>((m, th))
        };
        let mut k = (root.zeta / cell).floor();
        for moves in 0..=FINISH_CELL_MOVES {
            let a = (k * cell).max(zmin);
            let b = ((k + 1.0) * cell).min(ztop);
            let (ma, tha) = ev(a, None, &mut history)?;
            if ma < 0.0 {
                if (moves == 0 && ma < -1e-9) || a <= zmin {
                    return Ok(None);
                }
                k -= 1.0;
                continue;
            }
            let (mb, thb) = ev(b, Some(tha), &mut history)?;
            let slope = (mb - ma) / (b - a);
            let evals = root.evals + history.len() - root.history.len();
            if mb >= 0.0 {
                if b >= ztop {
                    return Ok(Some(Root {
                        zeta: b,
                        evals,
                        theta: Some(thb),
                        slope: Some(slope),
                        disconnected: false,
                        history,
                    }));
                }
                k += 1.0;
                continue;
            }
            let zeta = secant((a, ma), (b, mb));
            return Ok(Some(Root {
                zeta,
                evals,
                theta: Some(tha + (thb - tha) * (zeta - a) / (b - a)),
                slope: Some(slope),
                disconnected: false,
                history,
            }));
        }
        Ok(None)
    }

    /// Width of the cells of [`Self::finish_root`]: the power of two at least 2e4
    /// times `zeta_tolerance` (2⁻²² ≈ 2.4e-7 for the default 1e-11): wide enough for
    /// the search to find the cell in few evaluations, narrow enough for the secant
    /// across it to be far within the tolerance.
    fn root_cell(&self) -> f64 {
        2f64.powi((2e4 * self.config.zeta_tolerance).log2().ceil() as i32)
            .min(0.25)
    }

    /// The largest ζ searched below the circle.
    fn zeta_top(&self) -> f64 {
        1.0 - 1e-12_f64.max(self.config.zeta_tolerance * 0.1)
    }

    /// Whether the margin `M(ζ)` rises again between the root and the circle: on
    /// the branch that leaves the circle it decreases monotonically from `M(ζ*) = 0`
    /// to `M(1)`; a root on a range disconnected from the circle has above it the
    /// hump of a range that vanished (docs/validation.md). Uses the margins the
    /// search already evaluated above the root and fills the gaps wider than
    /// [`BRANCH_SCAN_STEP`] (with the root's binding angle as the scan's hint, as the
    /// search does). Returns the answer and the number of extra evaluations.
    pub(super) fn margin_rises_above<P>(
        &self,
        root: &Root,
        params: &mut P,
        data: &mut ShapeData,
        buf: &mut [f64],
    ) -> Result<(bool, usize), SolverError>
    where
        P: FnMut(&ShapeData) -> Result<MarginParams, SolverError>,
    {
        let z0 = root.zeta;
        let mut known: Vec<(f64, f64)> = std::iter::once((z0, 0.0))
            .chain(root.history.iter().copied().filter(|p| p.0 > z0 + 1e-12))
            .collect();
        known.sort_by(|a, b| a.0.total_cmp(&b.0));
        known.dedup_by(|a, b| a.0 == b.0);
        let hint = root.theta.filter(|t| t.is_finite());
        let mut points = Vec::with_capacity(known.len() + 8);
        let mut evaluations = 0;
        for (k, &(za, ma)) in known.iter().enumerate() {
            points.push((za, ma));
            let last = k + 1 == known.len();
            let zb = if last { 1.0 } else { known[k + 1].0 };
            let gap = zb - za;
            if gap > BRANCH_SCAN_STEP {
                let pieces = (gap / BRANCH_SCAN_STEP).ceil() as usize;
                let through = if last { pieces } else { pieces - 1 };
                for j in 1..=through {
                    let z = (za + gap * j as f64 / pieces as f64).min(1.0);
                    self.shape_data(z, data)?;
                    let mp = params(data)?;
                    points.push((z, self.margin(data, mp, hint, buf).0));
                    evaluations += 1;
                }
            }
        }
        let rises = points.windows(2).any(|w| w[1].1 > w[0].1 + 1e-9);
        Ok((rises, evaluations))
    }
}

/// The zero of the secant through two points of opposite signs, kept inside their
/// interval (the midpoint where the secant is flat or leaves it).
fn secant((x0, m0): (f64, f64), (x1, m1): (f64, f64)) -> f64 {
    let x = x0 - m0 * (x1 - x0) / (m1 - m0);
    if x.is_finite() && x >= x0.min(x1) && x <= x0.max(x1) {
        x
    } else {
        0.5 * (x0 + x1)
    }
}
