//! A small weighted least-squares solve for the image fits: Levenberg–Marquardt (the
//! `levenberg-marquardt` crate) on a residual closure with a forward-difference
//! Jacobian, and the covariance `(JᵀJ)⁻¹ · SSR/(n − p)` at the optimum (residuals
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
}

struct Problem<'a, F: Fn(&[f64], &mut Vec<f64>)> {
    residuals: &'a F,
    steps: &'a [f64],
    p: DVector<f64>,
    r: Vec<f64>,
}

impl<F: Fn(&[f64], &mut Vec<f64>)> Problem<'_, F> {
    fn jacobian_at(&self, p: &[f64], r0: &[f64]) -> DMatrix<f64> {
        let mut j = DMatrix::zeros(r0.len(), p.len());
        let mut q = p.to_vec();
        let mut r = Vec::with_capacity(r0.len());
        for k in 0..p.len() {
            let h = self.steps[k];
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
/// callee), `steps` are the finite-difference steps per parameter, `patience` bounds
/// the evaluations (per parameter).
pub(super) fn fit<F: Fn(&[f64], &mut Vec<f64>)>(
    residuals: &F,
    p0: &[f64],
    steps: &[f64],
    patience: usize,
) -> Option<Fitted> {
    let mut problem = Problem {
        residuals,
        steps,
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
        let f = fit(&res, &[0.0, 0.0], &[1e-6, 1e-6], 100).unwrap();
        assert!((f.params[1] - 0.5).abs() < 0.01 && f.converged);
        // Ordinary least squares: se(slope) = s / sqrt(Σ(x − x̄)²).
        let xm = 9.5;
        let sxx: f64 = x.iter().map(|x| (x - xm).powi(2)).sum();
        let s = (f.rms.powi(2) * 20.0 / 18.0).sqrt();
        let se = f.stderr.unwrap()[1];
        assert!((se - s / sxx.sqrt()).abs() < 1e-3 * se, "{se}");
    }
}
