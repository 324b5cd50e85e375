//! A small weighted least-squares solve for the image fits: Levenberg–Marquardt (the
//! `levenberg-marquardt` crate) on a residual closure with an analytic or a
//! forward-difference Jacobian, and the covariance `(JᵀJ)⁻¹ · SSR/(n − p)` at the optimum (residuals
//! already weighted by `√count / σ`-like factors, so the scale is estimated from the
//! data). Serial on purpose: the frames are measured in parallel.

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::storage::Owned;
use nalgebra::{DMatrix, DVector, Dyn};

/// The optimum of a fit.
#[derive(Debug, Clone)]
pub(super) struct Fitted {
    /// Parameters at the optimum.
    pub params: Vec<f64>,
    /// Standard errors (square roots of the covariance's diagonal); `None` when the
    /// Jacobian is rank deficient.
    pub stderr: Option<Vec<f64>>,
    /// Root mean square of the weighted residuals.
    pub rms: f64,
    /// Whether the optimizer reported convergence.
    pub converged: bool,
    /// The Jacobian of the residuals at the optimum (residuals × parameters).
    pub jacobian: DMatrix<f64>,
}

impl Fitted {
    /// The first-order change of the optimum when the residuals at it change by
    /// `delta` (the Gauss–Newton step `−(JᵀJ)⁻¹ Jᵀ δ`, columns scaled to unit norm
    /// for the solve); None when `JᵀJ` is singular or `delta` has another length.
    pub fn response(&self, delta: &[f64]) -> Option<Vec<f64>> {
        let j = &self.jacobian;
        if delta.len() != j.nrows() {
            return None;
        }
        let d: Vec<f64> = (0..j.ncols()).map(|k| j.column(k).norm()).collect();
        if !d.iter().all(|v| v.is_finite() && *v > 0.0) {
            return None;
        }
        let scaled = DMatrix::from_fn(j.nrows(), j.ncols(), |i, k| j[(i, k)] / d[k]);
        let rhs = scaled.transpose() * DVector::from_column_slice(delta);
        let step = (scaled.transpose() * &scaled).try_inverse()? * rhs;
        Some(step.iter().zip(&d).map(|(s, dk)| -s / dk).collect())
    }
}

/// How a fit forms its Jacobian.
pub(super) enum Jacobian<'a> {
    /// Forward differences with these steps, one per parameter.
    Differences(&'a [f64]),
    /// The derivatives of the residuals: fills the (residuals × parameters) matrix
    /// at the parameters given (it is zeroed first).
    Analytic(&'a dyn Fn(&[f64], &mut DMatrix<f64>)),
}

struct Problem<'a, F: Fn(&[f64], &mut Vec<f64>)> {
    residuals: &'a F,
    jacobian: &'a Jacobian<'a>,
    p: DVector<f64>,
    r: Vec<f64>,
}

impl<F: Fn(&[f64], &mut Vec<f64>)> Problem<'_, F> {
    fn jacobian_at(&self, p: &[f64], r0: &[f64]) -> DMatrix<f64> {
        let mut j = DMatrix::zeros(r0.len(), p.len());
        let steps = match self.jacobian {
            Jacobian::Analytic(derivatives) => {
                derivatives(p, &mut j);
                return j;
            }
            Jacobian::Differences(steps) => steps,
        };
        let mut q = p.to_vec();
        let mut r = Vec::with_capacity(r0.len());
        for k in 0..p.len() {
            let h = steps[k];
            q[k] = p[k] + h;
            (self.residuals)(&q, &mut r);
            for (i, (a, b)) in r.iter().zip(r0).enumerate() {
                j[(i, k)] = (a - b) / h;
            }
            q[k] = p[k];
        }
        j
    }
}

impl<F: Fn(&[f64], &mut Vec<f64>)> LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, F> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, p: &DVector<f64>) {
        self.p.copy_from(p);
        (self.residuals)(p.as_slice(), &mut self.r);
    }

    fn params(&self) -> DVector<f64> {
        self.p.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        self.r
            .iter()
            .all(|v| v.is_finite())
            .then(|| DVector::from_column_slice(&self.r))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let j = self.jacobian_at(self.p.as_slice(), &self.r);
        j.iter().all(|v| v.is_finite()).then_some(j)
    }
}

/// Minimizes `|r(p)|²` from `p0`; `residuals(p, out)` fills `out` (cleared first by the
/// callee), `jacobian` says how the derivatives are formed, `patience` bounds
/// the evaluations (per parameter), `tolerance` is the relative tolerance on the sum
/// of squares, the step and the gradient.
pub(super) fn fit<F: Fn(&[f64], &mut Vec<f64>)>(
    residuals: &F,
    p0: &[f64],
    jacobian: &Jacobian,
    patience: usize,
    tolerance: f64,
) -> Option<Fitted> {
    let mut problem = Problem {
        residuals,
        jacobian,
        p: DVector::from_column_slice(p0),
        r: Vec::new(),
    };
    problem.set_params(&DVector::from_column_slice(p0));
    let n = problem.r.len();
    let np = p0.len();
    if n <= np || !problem.r.iter().all(|v| v.is_finite()) {
        return None;
    }
    let (problem, report) = LevenbergMarquardt::new()
        .with_tol(tolerance)
        .with_patience(patience)
        .minimize(problem);
    let params: Vec<f64> = problem.p.iter().copied().collect();
    if !params.iter().all(|v| v.is_finite()) || !problem.r.iter().all(|v| v.is_finite()) {
        return None;
    }
    let ssr: f64 = problem.r.iter().map(|v| v * v).sum();
    let rms = (ssr / n as f64).sqrt();
    let converged = report.termination.was_successful();
    let j = problem.jacobian_at(&params, &problem.r);
    let d: Vec<f64> = (0..np).map(|k| j.column(k).norm()).collect();
    let stderr = if d.iter().all(|v| v.is_finite() && *v > 0.0) {
        let scaled = DMatrix::from_fn(n, np, |i, k| j[(i, k)] / d[k]);
        let normal = scaled.transpose() * &scaled;
        normal.try_inverse().map(|inv| {
            let s2 = ssr / (n - np) as f64;
            (0..np)
                .map(|k| (inv[(k, k)].max(0.0) * s2).sqrt() / d[k])
                .collect()
        })
    } else {
        None
    };
    Some(Fitted {
        params,
        stderr,
        rms,
        converged,
        jacobian: j,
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
        let res = |p: &[f64], out: &mut Vec<f64>| {
            out.clear();
            out.extend(x.iter().zip(&y).map(|(x, y)| y - p[0] - p[1] * x));
        };
        let f = fit(
            &res,
            &[0.0, 0.0],
            &Jacobian::Differences(&[1e-6, 1e-6]),
            100,
            1e-10,
        )
        .unwrap();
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
        let res = |p: &[f64], out: &mut Vec<f64>| {
            out.clear();
            out.extend(x.iter().zip(&y).map(|(x, y)| y - p[0] * (-p[1] * x).exp()));
        };
        let derivatives = |p: &[f64], j: &mut DMatrix<f64>| {
            for (i, x) in x.iter().enumerate() {
                let e = (-p[1] * x).exp();
                j[(i, 0)] = -e;
                j[(i, 1)] = p[0] * x * e;
            }
        };
        let p0 = [1.0, 0.3];
        let a = fit(&res, &p0, &Jacobian::Analytic(&derivatives), 100, 1e-12).unwrap();
        let d = fit(&res, &p0, &Jacobian::Differences(&[1e-7, 1e-7]), 100, 1e-12).unwrap();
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
