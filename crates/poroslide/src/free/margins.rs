//! The edge criterion on a line: the rescaled band margins at the fit points (the
//! least-squares residuals), on the footprint, and on the dense acceptance check.

use super::*;

impl FreeModel {
    pub(super) fn ray(&self, e: &Eval, t: f64, samples: usize, buf: &mut Vec<f64>) -> f64 {
        kernels::ray_margin(&e.rays, t, e.line.radius(t), samples, true, buf)
    }

    pub(super) fn dense_margin_of(
        &self,
        line: &ContourLine,
        alpha: &[f64],
        beta: &[f64],
        p: Params,
    ) -> (f64, f64) {
        let (m, t, _) = self.dense_scan(line, &RayCoefficients::new(alpha, beta, p));
        (m, t)
    }

    /// The angles of the dense check of a line: `4 check_samples` on the footprint
    /// `[0, θ_d]`, `check_samples` in each node interval of the free arc, and π (the
    /// axis scope: 0 and π). An index into this list names the same place on any
    /// line with as many nodes (it moves with θ_d and the nodes).
    pub(super) fn dense_angles(&self, line: &ContourLine) -> Vec<f64> {
        let nodes = line.node_angles();
        (0..self.dense_count(line))
            .map(|i| self.dense_angle_at(line, &nodes, i))
            .collect()
    }

    /// The angle number `index` of [`Self::dense_angles`] alone (clamped to the
    /// last, π): what the pinned margin needs at every iterate.
    pub(super) fn dense_angle(&self, line: &ContourLine, index: usize) -> f64 {
        let last = self.dense_count(line) - 1;
        self.dense_angle_at(line, &line.node_angles(), index.min(last))
    }

    pub(super) fn dense_count(&self, line: &ContourLine) -> usize {
        let m = self.config.check_samples;
        if self.config.edge.scope == EdgeScope::Axis {
            3
        } else if line.is_circle() {
            4 * m + 2
        } else {
            4 * m + 2 + (line.node_angles().len() - 1) * m
        }
    }

    /// [`Self::dense_angles`]' layout: the footprint's `4m + 1` angles, then `m` per
    /// node interval (`nodes`: the line's node angles), then π.
    pub(super) fn dense_angle_at(&self, line: &ContourLine, nodes: &[f64], i: usize) -> f64 {
        let m = self.config.check_samples;
        if self.config.edge.scope == EdgeScope::Axis {
            return if i == 0 { 0.0 } else { PI };
        }
        if i <= 4 * m {
            return line.detachment_angle() * i as f64 / (4 * m) as f64;
        }
        let j = i - (4 * m + 1);
        let interval = j / m;
        if line.is_circle() || interval + 1 >= nodes.len() {
            return PI;
        }
        let (a, b) = (nodes[interval], nodes[interval + 1]);
        a + (b - a) * (j % m + 1) as f64 / m as f64
    }

    /// The dense check: `(μ_min, θ at μ_min, its index in [`Self::dense_angles`])`.
    pub(super) fn dense_scan(&self, line: &ContourLine, rc: &RayCoefficients) -> (f64, f64, usize) {
        let mut buf = Vec::new();
        let ns = 4 * self.config.band_samples;
        let angles = self.dense_angles(line);
        // Screening: every angle with the solver's band sampling (refined, so each value
        // is the band minimum or just above it), then the lowest ones again with four
        // times the band depths. The minimum of the contour is at one of those.
        let screen = self.config.band_samples.max(2);
        // (four rays at a time: the same values, the recurrences of four rays side by
        // side)
        let rhos: Vec<f64> = angles.iter().map(|&t| line.radius(t)).collect();
        let mut values: Vec<(f64, usize)> =
            kernels::ray_margins(rc, &angles, &rhos, screen, true, &mut buf)
                .into_iter()
                .enumerate()
                .map(|(i, (m, _))| (m, i))
                .collect();
        let k = DENSE_RECHECKED.min(values.len());
        if k < values.len() {
            values.select_nth_unstable_by(k, |a, b| a.0.total_cmp(&b.0));
        }
        let (m, i) = values[..k]
            .iter()
            .map(|&(v, i)| {
                let t = angles[i];
                let fine = kernels::ray_margin(rc, t, rhos[i], ns, true, &mut buf);
                (v.min(fine), i)
            })
            .chain(values[k..].iter().copied())
            .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a });
        (m, angles[i], i)
    }

    /// The dense check's value at its angle number `index` of `e`'s line (the smaller
    /// of the screening and the fine band minimum, as [`Self::dense_scan`] takes it
    /// there), with the band depth of that minimum and the angle: the pinned margin of
    /// [`Self::pinned`].
    pub(super) fn pin_margin(&self, e: &Eval, index: usize, buf: &mut Vec<f64>) -> (f64, f64, f64) {
        let t = self.dense_angle(&e.line, index);
        let rho = e.line.radius(t);
        let screen = self.config.band_samples.max(2);
        let ns = 4 * self.config.band_samples;
        let (vs, ds) = kernels::ray_margin_arg(&e.rays, t, rho, screen, true, buf);
        let (vf, df) = kernels::ray_margin_arg(&e.rays, t, rho, ns, true, buf);
        if vf <= vs {
            (vf, df, t)
        } else {
            (vs, ds, t)
        }
    }

    /// The residuals of the discrete problem (MODEL.md §10): the band margin minus the
    /// offset `c ≥ 0` at `interval_points` angles per node interval of the free arc
    /// (zero in the least-squares sense: the line recedes as far as the criterion
    /// demands there), and, when `joint` (θ_d an unknown too), first the footprint
    /// margin at θ_d, weighted. `c` is raised from 0 only as far as the dense check
    /// between the points demands, and the detachment angle is chosen for the largest
    /// area ([`Self::solve_line`]).
    pub(super) fn residuals(
        &self,
        e: &Eval,
        c: f64,
        joint: bool,
        buf: &mut Vec<f64>,
    ) -> DVector<f64> {
        if self.config.edge.scope == EdgeScope::Contour {
            return self.residuals_and_depths(e, c, joint, buf).0;
        }
        let r = self.arc_residuals(e, c, buf);
        if !joint {
            return r;
        }
        // The footprint margin vanishes where the line leaves it.
        let bs = 2 * self.config.band_samples;
        let td = e.line.detachment_angle();
        let mut out = DVector::zeros(r.len() + 1);
        out[0] = FOOTPRINT_WEIGHT
            * if self.config.edge.scope == EdgeScope::Axis {
                td - self.axis_detach(e)
            } else {
                self.ray(e, td, bs, buf) - c
            };
        out.rows_mut(1, r.len()).copy_from(&r);
        out
    }

    /// [`Self::residuals`] and, in the contour scope, the band depths of the rows'
    /// minima (what a Jacobian at this line differences at).
    pub(super) fn residuals_with_depths(
        &self,
        e: &Eval,
        c: f64,
        joint: bool,
        buf: &mut Vec<f64>,
    ) -> (DVector<f64>, Option<Vec<f64>>) {
        if self.config.edge.scope == EdgeScope::Contour {
            let (r, d) = self.residuals_and_depths(e, c, joint, buf);
            (r, Some(d))
        } else {
            (self.residuals(e, c, joint, buf), None)
        }
    }

    /// The angles of the rows of [`Self::residuals`] in the contour scope: θ_d first
    /// when `joint`, then `interval_points` per node interval, the node last (so that
    /// one point per interval is node collocation).
    pub(super) fn residual_angles(&self, line: &ContourLine, joint: bool) -> Vec<f64> {
        let t = line.node_angles();
        let p = self.config.interval_points;
        let mut out = Vec::with_capacity(joint as usize + (t.len() - 1) * p);
        if joint {
            out.push(line.detachment_angle());
        }
        for w in t.windows(2) {
            out.extend((1..=p).map(|i| w[0] + (w[1] - w[0]) * i as f64 / p as f64));
        }
        out
    }

    /// [`Self::residuals`] in the contour scope, with the band depth of each row's
    /// minimum.
    pub(super) fn residuals_and_depths(
        &self,
        e: &Eval,
        c: f64,
        joint: bool,
        buf: &mut Vec<f64>,
    ) -> (DVector<f64>, Vec<f64>) {
        let bs = 2 * self.config.band_samples;
        let angles = self.residual_angles(&e.line, joint);
        let rhos: Vec<f64> = angles.iter().map(|&t| e.line.radius(t)).collect();
        let mut r = DVector::zeros(angles.len());
        let mut depths = Vec::with_capacity(angles.len());
        let margins = kernels::ray_margins(&e.rays, &angles, &rhos, bs, true, buf);
        for (i, &(v, d)) in margins.iter().enumerate() {
            let w = if joint && i == 0 {
                FOOTPRINT_WEIGHT
            } else {
                1.0
            };
            r[i] = w * (v - c);
            depths.push(d);
        }
        (r, depths)
    }

    /// The rows of [`Self::residuals_and_depths`] at fixed band depths (those of the
    /// minima on a nearby line): their change with the line is, to first order, that
    /// of the minima themselves (envelope theorem), at one evaluation per ray instead
    /// of a search along the band — what the Jacobian columns need.
    pub(super) fn residuals_at_depths(
        &self,
        e: &Eval,
        c: f64,
        joint: bool,
        depths: &[f64],
        buf: &mut Vec<f64>,
    ) -> DVector<f64> {
        let angles = self.residual_angles(&e.line, joint);
        DVector::from_iterator(
            angles.len(),
            angles.iter().zip(depths).enumerate().map(|(i, (&t, &d))| {
                let v = kernels::ray_margin_at_depth(&e.rays, t, e.line.radius(t), d, buf);
                let w = if joint && i == 0 {
                    FOOTPRINT_WEIGHT
                } else {
                    1.0
                };
                w * (v - c)
            }),
        )
    }

    /// Axis scope: the line leaves the footprint where the circle's margin turns
    /// negative (only the trailing edge binds, so nothing else fixes θ_d).
    pub(super) fn axis_detach(&self, e: &Eval) -> f64 {
        let a = e.params.a;
        let c = ((1.0 + 2.0 * e.params.b) / a).clamp(0.05, 0.95);
        (-c).acos()
    }

    pub(super) fn arc_residuals(&self, e: &Eval, c: f64, buf: &mut Vec<f64>) -> DVector<f64> {
        let bs = 2 * self.config.band_samples;
        let t = e.line.node_angles();
        let k = t.len() - 1;
        if self.config.edge.scope == EdgeScope::Axis {
            // Only the trailing edge binds: the arc recedes uniformly.
            let v = e.line.arc_values();
            let mut r = DVector::zeros(k);
            for j in 0..k - 1 {
                r[j] = v[j] - (1.0 - (1.0 - v[k - 1]) * ((j + 1) as f64 / k as f64).powi(2));
            }
            r[k - 1] = self.ray(e, PI, bs, buf) - c;
            return r;
        }
        self.residuals_and_depths(e, c, false, buf).0
    }

    /// The dense margin of a candidate, with leaving the footprint counted as a
    /// violation; the check itself is stored in the candidate for [`Self::check`].
    pub(super) fn dense_of(&self, s: &mut Solution) -> f64 {
        let (mut m, _) = self.dense_pair(s);
        let e = &s.eval;
        let rmax = e.line.max_arc_radius();
        if rmax > 1.0 {
            // Outside the footprint counts as a violation.
            m = m.min(-(rmax - 1.0) * 1e3);
        }
        m
    }

    /// Smallest band margin on the footprint arc `[0, θ_d]` (`m` samples per degree
    /// band of 3°, the best refined): ≥ 0 iff the footprint satisfies the criterion.
    pub(super) fn footprint_min(&self, e: &Eval, buf: &mut Vec<f64>) -> f64 {
        let bs = 2 * self.config.band_samples;
        let td = e.line.detachment_angle();
        if self.config.edge.scope == EdgeScope::Axis {
            return self.ray(e, 0.0, bs, buf);
        }
        let n = ((td / (PI / 180.0)).ceil() as usize).max(4);
        let step = td / n as f64;
        let angles: Vec<f64> = (0..=n).map(|i| step * i as f64).collect();
        let rhos: Vec<f64> = angles.iter().map(|&t| e.line.radius(t)).collect();
        let mut best = (0.0, f64::INFINITY);
        for (&t, &(v, _)) in angles.iter().zip(&kernels::ray_margins(
            &e.rays, &angles, &rhos, bs, true, buf,
        )) {
            if v < best.1 {
                best = (t, v);
            }
        }
        let (a, b) = ((best.0 - step).max(0.0), (best.0 + step).min(td));
        let mut local = Vec::new();
        let (_, v) = brent_min(|t| self.ray(e, t, bs, &mut local), a, b, 1e-9, 40);
        best.1.min(v)
    }

    /// The dense check of a candidate, computed once and kept in it.
    pub(super) fn dense_pair(&self, s: &mut Solution) -> (f64, f64) {
        if let Some(d) = s.dense {
            return d;
        }
        let e = &s.eval;
        let d = self.dense_margin_of(&e.line, &e.shape.alpha, &e.shape.beta, e.params);
        s.dense = Some(d);
        d
    }
}
