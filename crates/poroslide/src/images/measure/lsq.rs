//! A small weighted least-squares solve for the image fits: Levenberg–Marquardt on a
//! residual closure with an analytic or a forward-difference Jacobian, and the
//! covariance `(JᵀJ)⁻¹ · SSR/(n − p)` at the optimum (residuals already weighted by
//! `√count / σ`-like factors, so the scale is estimated from the data). Serial on
//! purpose: the frames are measured in parallel.
//!
//! The fits have five or seven parameters and tens to hundreds of residuals, and a frame
//! runs hundreds of them: the parameters are a fixed-size array, the Jacobian's rows are
//! kept in one buffer for the whole fit, and each step solves the damped normal
//! equations `(JᵀJ + μ D²) δ = −Jᵀr` of the `N × N` system with nalgebra's fixed-size
//! Cholesky factorization (no allocation per iteration). `D` is Marquardt's scaling, the
//! largest column norms of `J` seen so far (MINPACK's); `μ` follows Nielsen's update
//! (Madsen, Nielsen & Tingleff, *Methods for non-linear least squares problems*, 2004,
//! §3.2). The stopping tests are MINPACK's three at one tolerance: relative reduction
//! of the sum of squares (actual and predicted), relative step and the gradient's
//! cosine with the residuals.

use nalgebra::{SMatrix, SVector};

/// The optimum of a fit of `N` parameters.
#[derive(Debug, Clone)]
pub(super) struct Fitted<const N: usize> {
    /// Parameters at the optimum.
    pub params: [f64; N],
    /// Standard errors (square roots of the covariance's diagonal); `None` when the
    /// Jacobian is rank deficient.
    pub stderr: Option<[f64; N]>,
    /// Root mean square of the weighted residuals.
    pub rms: f64,
    /// Whether a stopping test was met within the evaluations allowed.
    pub converged: bool,
    /// The Jacobian of the residuals at the optimum, one row per residual.
    jacobian: Vec<[f64; N]>,
}

/// The columns' norms of `rows`; None if one is zero or not finite.
fn column_norms<const N: usize>(rows: &[[f64; N]]) -> Option<[f64; N]> {
    let mut sums = [0.0; N];
    for row in rows {
        for (s, v) in sums.iter_mut().zip(row) {
            *s += v * v;
        }
    }
    let norms = sums.map(f64::sqrt);
    norms
        .iter()
        .all(|v| v.is_finite() && *v > 0.0)
        .then_some(norms)
}

/// `JᵀJ` of the rows `rows` of `J`.
fn normal_matrix<const N: usize>(rows: &[[f64; N]]) -> SMatrix<f64, N, N> {
    // Every product in plain arrays, a row's outer product at a time (vectorized;
    // `rᵢ rⱼ = rⱼ rᵢ` exactly, so the matrix is symmetric to the bit).
    let mut a = [[0.0; N]; N];
    for row in rows {
        for (line, &ri) in a.iter_mut().zip(row) {
            for (aij, &rj) in line.iter_mut().zip(row) {
                *aij += ri * rj;
            }
        }
    }
    SMatrix::<f64, N, N>::from_fn(|i, j| a[i][j])
}

/// `Jᵀv` of the rows `rows` of `J`.
fn transpose_times<const N: usize>(rows: &[[f64; N]], v: &[f64]) -> SVector<f64, N> {
    let mut b = SVector::<f64, N>::zeros();
    for (row, &vi) in rows.iter().zip(v) {
        for i in 0..N {
            b[i] += row[i] * vi;
        }
    }
    b
}

/// `(JᵀJ)⁻¹` with the columns scaled to unit norm for the inversion, and the scales.
fn scaled_inverse<const N: usize>(rows: &[[f64; N]]) -> Option<(SMatrix<f64, N, N>, [f64; N])> {
    let d = column_norms(rows)?;
    let normal = normal_matrix(rows);
    let scaled = SMatrix::<f64, N, N>::from_fn(|i, j| normal[(i, j)] / (d[i] * d[j]));
    Some((scaled.try_inverse()?, d))
}

impl<const N: usize> Fitted<N> {
    /// The first-order change of the optimum when the residuals at it change by
    /// `delta` (the Gauss–Newton step `−(JᵀJ)⁻¹ Jᵀ δ`, columns scaled to unit norm
    /// for the solve); None when `JᵀJ` is singular or `delta` has another length.
    pub fn response(&self, delta: &[f64]) -> Option<[f64; N]> {
        if delta.len() != self.jacobian.len() {
            return None;
        }
        let (inverse, d) = scaled_inverse(&self.jacobian)?;
        let jt_delta = transpose_times(&self.jacobian, delta);
        let rhs = SVector::<f64, N>::from_fn(|k, _| jt_delta[k] / d[k]);
        let step = inverse * rhs;
        Some(std::array::from_fn(|k| -step[k] / d[k]))
    }
}

/// What a fit minimizes: residuals, and how their Jacobian is formed.
pub(super) enum Model<'a, const N: usize> {
    /// `residuals(p, out)` fills `out` (cleared first by the callee); the Jacobian by
    /// forward differences with `steps`, one per parameter.
    Differences {
        residuals: &'a dyn Fn(&[f64; N], &mut Vec<f64>),
        steps: &'a [f64; N],
    },
    /// The residuals and their derivatives together, `(p, out, rows)`: fills `out`
    /// and `rows`, one row per residual (both cleared first by the callee). A model
    /// whose value and derivatives share their work evaluates both at once; the rows
    /// of a rejected step are not used.
    Analytic(&'a ResidualsAndRows<'a, N>),
}

/// The closure of [`Model::Analytic`]: `(p, out, rows)`.
pub(super) type ResidualsAndRows<'a, const N: usize> =
    dyn Fn(&[f64; N], &mut Vec<f64>, &mut Vec<[f64; N]>) + 'a;

/// Evaluates the residuals at `p` into `r` (and, for [`Model::Analytic`], the
/// Jacobian's rows into `rows`).
fn evaluate<const N: usize>(
    model: &Model<N>,
    p: &[f64; N],
    r: &mut Vec<f64>,
    rows: &mut Vec<[f64; N]>,
) {
    match model {
        Model::Differences { residuals, .. } => residuals(p, r),
        Model::Analytic(both) => both(p, r, rows),
    }
}

/// Completes `rows` as the Jacobian at `p`, whose residuals are `r` (`scratch` holds
/// the residuals of the differences' moved points; the analytic rows came with `r`);
/// false when an entry is not finite or the rows are not one per residual.
fn jacobian_at<const N: usize>(
    model: &Model<N>,
    (p, r): (&[f64; N], &[f64]),
    rows: &mut Vec<[f64; N]>,
    scratch: &mut Vec<f64>,
) -> bool {
    if let Model::Differences { residuals, steps } = model {
        rows.resize(r.len(), [0.0; N]);
        let mut q = *p;
        for k in 0..N {
            let h = steps[k];
            q[k] = p[k] + h;
            residuals(&q, scratch);
            if scratch.len() != r.len() {
                return false;
            }
            for ((row, a), b) in rows.iter_mut().zip(scratch.iter()).zip(r) {
                row[k] = (a - b) / h;
            }
            q[k] = p[k];
        }
    }
    rows.len() == r.len() && rows.iter().flatten().all(|v| v.is_finite())
}

/// Minimizes `|r(p)|²` of `model` from `p0` (module docs); `patience` bounds the
/// residuals' evaluations (`patience · (N + 1)`), `tolerance` is the relative
/// tolerance on the sum of squares, the step and the gradient. None when the
/// residuals at `p0` are not finite or not more than `N`.
pub(super) fn fit<const N: usize>(
    model: &Model<N>,
    p0: &[f64; N],
    patience: usize,
    tolerance: f64,
) -> Option<Fitted<N>> {
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    let (mut r, mut rows) = (Vec::new(), Vec::new());
    evaluate(model, p0, &mut r, &mut rows);
    let n = r.len();
    if n <= N || !finite(&r) {
        return None;
    }
    let mut p = *p0;
    let mut ssr: f64 = r.iter().map(|v| v * v).sum();
    let (mut trial, mut scratch) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut trial_rows = Vec::with_capacity(n);
    let mut jacobian_finite = jacobian_at(model, (&p, &r), &mut rows, &mut scratch);
    let max_evaluations = patience * (N + 1);
    let mut evaluations = 1;
    let mut scale = [0.0f64; N];
    let (mut mu, mut nu) = (1e-3, 2.0);
    let mut converged = ssr == 0.0;
    'steps: while jacobian_finite && !converged && evaluations < max_evaluations {
        let a = normal_matrix(&rows);
        let g = transpose_times(&rows, &r);
        for (k, s) in scale.iter_mut().enumerate() {
            *s = s.max(a[(k, k)].sqrt());
        }
        let d = scale.map(|s| if s > 0.0 { s } else { 1.0 });
        // In the scaled parameters `D p` the normal matrix has a diagonal of at most 1.
        let a = SMatrix::<f64, N, N>::from_fn(|i, j| a[(i, j)] / (d[i] * d[j]));
        let g = SVector::<f64, N>::from_fn(|k, _| g[k] / d[k]);
        let cosine = (0..N)
            .filter(|&k| a[(k, k)] > 0.0)
            .map(|k| (g[k] / (a[(k, k)] * ssr).sqrt()).abs())
            .fold(0.0, f64::max);
        if cosine <= tolerance {
            converged = true;
            break;
        }
        let p_norm = (0..N).map(|k| (d[k] * p[k]).powi(2)).sum::<f64>().sqrt();
        while evaluations < max_evaluations {
            let mut damped = a;
            for k in 0..N {
                damped[(k, k)] += mu;
            }
            let Some(step) = damped.cholesky().map(|c| c.solve(&(-g))) else {
                mu *= nu;
                nu *= 2.0;
                if mu.is_nan() || mu >= 1e30 {
                    break 'steps;
                }
                continue;
            };
            let trial_p: [f64; N] = std::array::from_fn(|k| p[k] + step[k] / d[k]);
            evaluate(model, &trial_p, &mut trial, &mut trial_rows);
            evaluations += 1;
            let trial_ssr = if trial.len() == n && finite(&trial) {
                trial.iter().map(|v| v * v).sum()
            } else {
                f64::INFINITY
            };
            let step_norm = step.norm();
            let predicted = mu * step_norm * step_norm - g.dot(&step);
            let actual = ssr - trial_ssr;
            if actual > 0.0 && predicted > 0.0 {
                let rho = actual / predicted;
                let small = actual <= tolerance * ssr && predicted <= tolerance * ssr;
                (p, ssr) = (trial_p, trial_ssr);
                std::mem::swap(&mut r, &mut trial);
                std::mem::swap(&mut rows, &mut trial_rows);
                jacobian_finite = jacobian_at(model, (&p, &r), &mut rows, &mut scratch);
                mu *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
                nu = 2.0;
                converged = small || step_norm <= tolerance * p_norm || ssr == 0.0;
                continue 'steps;
            }
            // Rejected: a step this small is the optimum to rounding.
            if step_norm <= tolerance * p_norm {
                converged = true;
                break 'steps;
            }
            mu *= nu;
            nu *= 2.0;
        }
    }
    if !finite(&p) {
        return None;
    }
    let rms = (ssr / n as f64).sqrt();
    let stderr = scaled_inverse(&rows).map(|(inverse, d)| {
        let s2 = ssr / (n - N) as f64;
        std::array::from_fn(|k| (inverse[(k, k)].max(0.0) * s2).sqrt() / d[k])
    });
    Some(Fitted {
        params: p,
        stderr,
        rms,
        converged: converged && jacobian_finite,
        jacobian: rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_is_fitted_with_its_textbook_errors() {
        let x: Vec<f64> = (0..20).map(|i| i as f64).collect();
        let y: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, x)| 2.0 + 0.5 * x + if i % 2 == 0 { 0.1 } else { -0.1 })
            .collect();
        let res = |p: &[f64; 2], out: &mut Vec<f64>| {
            out.clear();
            out.extend(x.iter().zip(&y).map(|(x, y)| y - p[0] - p[1] * x));
        };
        let model = Model::Differences {
            residuals: &res,
            steps: &[1e-6, 1e-6],
        };
        let f = fit(&model, &[0.0, 0.0], 100, 1e-10).unwrap();
        assert!((f.params[1] - 0.5).abs() < 0.01 && f.converged);
        // Ordinary least squares: se(slope) = s / sqrt(Σ(x − x̄)²).
        let xm = 9.5;
        let sxx: f64 = x.iter().map(|x| (x - xm).powi(2)).sum();
        let s = (f.rms.powi(2) * 20.0 / 18.0).sqrt();
        let se = f.stderr.as_ref().unwrap()[1];
        assert!((se - s / sxx.sqrt()).abs() < 1e-3 * se, "{se}");
        // Data raised by δ move the optimum by δ in the intercept alone.
        let delta = vec![0.25; x.len()];
        let step = f.response(&delta).unwrap();
        assert!(
            (step[0] - 0.25).abs() < 1e-6 && step[1].abs() < 1e-6,
            "{step:?}"
        );
        assert!(f.response(&delta[1..]).is_none());
    }

    #[test]
    fn analytic_derivatives_give_the_differences_optimum_and_errors() {
        // y = c0 exp(−c1 x) with noise: the two Jacobians must agree on the optimum
        // and on the covariance (the analytic one is what the edge fits use).
        let x: Vec<f64> = (0..30).map(|i| 0.1 * i as f64).collect();
        let y: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, x)| 3.0 * (-0.7 * x).exp() + 0.02 * ((i * 7919) % 13) as f64 - 0.12)
            .collect();
        let res = |p: &[f64; 2], out: &mut Vec<f64>| {
            out.clear();
            out.extend(x.iter().zip(&y).map(|(x, y)| y - p[0] * (-p[1] * x).exp()));
        };
        let both = |p: &[f64; 2], out: &mut Vec<f64>, rows: &mut Vec<[f64; 2]>| {
            res(p, out);
            rows.clear();
            rows.extend(x.iter().map(|x| {
                let e = (-p[1] * x).exp();
                [-e, p[0] * x * e]
            }));
        };
        let p0 = [1.0, 0.3];
        let a = fit(&Model::Analytic(&both), &p0, 100, 1e-12).unwrap();
        let differences = Model::Differences {
            residuals: &res,
            steps: &[1e-7, 1e-7],
        };
        let d = fit(&differences, &p0, 100, 1e-12).unwrap();
        assert!(a.converged && d.converged);
        for k in 0..2 {
            assert!(
                (a.params[k] - d.params[k]).abs() < 1e-6,
                "{:?} {:?}",
                a.params,
                d.params
            );
            let (sa, sd) = (a.stderr.as_ref().unwrap()[k], d.stderr.as_ref().unwrap()[k]);
            assert!((sa - sd).abs() < 1e-4 * sd, "{sa} {sd}");
        }
    }
}
