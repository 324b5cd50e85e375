//! The analytic Jacobians of the line solve: the node columns from the line's
//! least-squares factorization, and the pinned-offset iteration's.

use super::*;

impl FreeModel {
    /// The node-value columns of the contour-scope Jacobian of [`Self::residuals`]
    /// (rows at the fixed band depths `depths`), analytically to first order: the
    /// coefficients' derivatives from the line's factorization
    /// ([`Kernels::coefficient_jacobian`]), the integrals', the force balance's
    /// (`ā` in steady state, `ā̇` for a rate) and each row's
    /// ([`kernels::ray_margin_gradient`]), with `∂ρ̄/∂v_j` from the spline
    /// (`ContourLine::arc_basis_with`). The same derivatives as finite differences of
    /// the linearized evaluations (to their `O(h)`), at the cost of about two of them
    /// instead of `K`. `None` without a factorization.
    pub(super) fn node_jacobian(
        &self,
        prob: Problem,
        e: &Eval,
        joint: bool,
        depths: &[f64],
        (t, ti): &(LsTangent, IntTangent),
        extra: Option<(f64, f64)>,
    ) -> Result<Option<DMatrix<f64>>, LineFailure> {
        let Some(f) = e.factor.as_deref() else {
            return Ok(None);
        };
        let k = e.line.arc_values().len();
        let unit = e.line.unit_second_derivatives();
        let basis_at = |angles: &[f64]| e.line.arc_basis_with(&unit, angles);
        let (da, db) = self
            .kernels
            .coefficient_jacobian(f, t, &basis_at(f.angles()), k)?;
        let dint = self
            .kernels
            .integral_jacobian(ti, &basis_at(ti.angles()), k, &da, &db);
        let (pe0, abar, sh) = (prob.pe0(), e.abar, &e.shape);
        // Per column: (δA, δB, δD) from the force balance.
        let dparams: Vec<[f64; 3]> = dint
            .iter()
            .map(|&[_, d_el, d_lift, d_ind]| match prob {
                Problem::Steady { .. } => {
                    let a3 = abar.powi(3);
                    let a4 = a3 * abar;
                    let den = 4.0 * a3 * sh.elastic + 5.0 * a4 * pe0 * sh.lift;
                    let dabar = -(a4 * d_el + a4 * abar * pe0 * d_lift) / den;
                    [pe0 * dabar, 0.0, -e.params.depth * dabar / abar]
                }
                Problem::Rate { .. } => {
                    let a4 = abar.powi(4);
                    let a5 = a4 * abar;
                    let drate = -(a4 * d_el + a5 * pe0 * d_lift + a5 * e.abar_dot * d_ind)
                        / (a5 * sh.indentation);
                    [0.0, abar * drate, 0.0]
                }
            })
            .collect();
        let mut angles = self.residual_angles(&e.line, joint);
        let mut depths = depths.to_vec();
        if let Some((theta, depth)) = extra {
            angles.push(theta);
            depths.push(depth);
        }
        let basis = basis_at(&angles);
        let (alpha, beta) = (&sh.alpha, &sh.beta);
        let n1 = alpha.len();
        let rows = angles.len();
        let mut gmat = DMatrix::zeros(rows, n1);
        let mut grads = Vec::with_capacity(rows);
        let mut g = Vec::new();
        for (i, (&th, &d)) in angles.iter().zip(&depths).enumerate() {
            let w = if joint && i == 0 {
                FOOTPRINT_WEIGHT
            } else {
                1.0
            };
            let gr = kernels::ray_margin_gradient(
                alpha,
                beta,
                e.params,
                th,
                e.line.radius(th),
                d,
                &mut g,
            );
            for n in 0..n1 {
                gmat[(i, n)] = w * g[n];
            }
            grads.push((w, gr));
        }
        // The coefficients enter the stress as A α + B β.
        let comb = &da * e.params.a + &db * e.params.b;
        let mut jm = gmat * comb;
        for (i, (w, gr)) in grads.iter().enumerate() {
            for j in 0..k {
                let [d_a, d_b, d_depth] = dparams[j];
                jm[(i, j)] += w
                    * (gr.d_rho * basis[i * k + j]
                        + gr.d_a * d_a
                        + gr.d_b * d_b
                        + gr.d_depth * d_depth);
            }
        }
        if jm.iter().any(|v| !v.is_finite()) {
            return Ok(None);
        }
        Ok(Some(jm))
    }

    /// The Jacobian of [`Self::pinned`] at `e`: the residual rows at their band depths
    /// `depths`, then the pinned margin's row (at its depth `pin.0`, angle number
    /// `pin.1`); the node columns analytically ([`Self::node_jacobian`]), θ_d's by a
    /// difference (it moves the collocation and the dense angles). Returns the
    /// evaluations spent.
    pub(super) fn pinned_jacobian(
        &self,
        prob: Problem,
        e: &Eval,
        c: f64,
        depths: &[f64],
        (pin_depth, pin): (f64, usize),
    ) -> Result<(DMatrix<f64>, usize), LineFailure> {
        let mut buf = Vec::new();
        let factor = e
            .factor
            .as_ref()
            .ok_or(LineFailure::PinNoAnalyticJacobian)?;
        let tangent = (
            factor.tangent(),
            self.kernels
                .integral_tangent(&e.line, &e.shape.alpha, &e.shape.beta),
        );
        let pin_angle = |l: &ContourLine| self.dense_angle(l, pin);
        let theta = pin_angle(&e.line);
        let nodes = self
            .node_jacobian(prob, e, true, depths, &tangent, Some((theta, pin_depth)))?
            .ok_or(LineFailure::PinNoAnalyticJacobian)?;
        let rows = depths.len();
        let k = e.line.arc_values().len();
        let mut jm = DMatrix::zeros(rows + 1, k + 1);
        jm.view_mut((0, 1), (rows + 1, k)).copy_from(&nodes);
        let at = |ev: &Eval, buf: &mut Vec<f64>| {
            let mut r = self.residuals_at_depths(ev, c, true, depths, buf);
            let t = pin_angle(&ev.line);
            let v = kernels::ray_margin_at_depth(&ev.rays, t, ev.line.radius(t), pin_depth, buf);
            r = r.push(v);
            r
        };
        let base = at(e, &mut buf);
        let h = 1e-7;
        let moved = ContourLine::new(e.line.detachment_angle() + h, e.line.arc_values());
        let ej = self.evaluate_near(prob, e, Some(&tangent), moved, Some(e.abar))?;
        let col = (at(&ej, &mut buf) - base) / h;
        jm.set_column(0, &col);
        if jm.iter().any(|v| !v.is_finite()) {
            return Err(LineFailure::PinNonFinite);
        }
        Ok((jm, 1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The analytic node columns of the line solve's Jacobian agree with central
    /// differences of fresh evaluations (full least squares, integrals, force balance,
    /// margins at the same fixed band depths), in steady state and for a rate, with the
    /// footprint row (joint) and without.
    #[test]
    fn analytic_node_jacobian_matches_central_differences() {
        let m = FreeModel::new(FreeConfig::default()).unwrap();
        let steady = m.steady(6.0).unwrap();
        let rate = m.rate(0.95, 12.4).unwrap();
        for (state, prob) in [
            (&steady, Problem::Steady { pe0: 6.0 }),
            (
                &rate,
                Problem::Rate {
                    abar: 0.95,
                    pe0: 12.4,
                    step_tolerance: LS_STEP_TOLERANCE,
                },
            ),
        ] {
            let e = m.evaluate(prob, line_of(state), Some(state.abar)).unwrap();
            let tg = (
                e.factor.as_ref().unwrap().tangent(),
                m.kernels
                    .integral_tangent(&e.line, &e.shape.alpha, &e.shape.beta),
            );
            for joint in [false, true] {
                let mut buf = Vec::new();
                let c = state.free.as_ref().unwrap().offset;
                let depths = m.residuals_and_depths(&e, c, joint, &mut buf).1;
                let jm = m
                    .node_jacobian(prob, &e, joint, &depths, &tg, None)
                    .unwrap()
                    .unwrap();
                let arc = e.line.arc_values().to_vec();
                let td = e.line.detachment_angle();
                let h = 1e-6;
                let mut worst: f64 = 0.0;
                let scale = jm.amax();
                for j in 0..arc.len() {
                    let mut at = |dv: f64| {
                        let mut a = arc.clone();
                        a[j] += dv;
                        let ej = m
                            .evaluate(prob, ContourLine::new(td, &a), Some(e.abar))
                            .unwrap();
                        m.residuals_at_depths(&ej, c, joint, &depths, &mut buf)
                    };
                    let (up, down) = (at(h), at(-h));
                    let fd = (up - down) / (2.0 * h);
                    for i in 0..fd.len() {
                        worst = worst.max((fd[i] - jm[(i, j)]).abs());
                    }
                }
                assert!(
                    worst <= 1e-5 * scale,
                    "{prob:?} joint {joint}: worst difference {worst:e} of {scale:e}"
                );
            }
        }
    }
}
