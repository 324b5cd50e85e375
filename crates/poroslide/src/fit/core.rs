//! The least-squares machinery shared by every fit: a Levenberg–Marquardt solve
//! (the `levenberg-marquardt` crate), the covariance `(JᵀJ)⁻¹·s²` with
//! `s² = SSR/(n−p)` at the optimum (from the SVD of the column-scaled Jacobian), Student-t 95 % intervals (`statrs`), and the summary
//! statistics every report carries.

use std::cell::Cell;

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt, TerminationReason};
use nalgebra::storage::Owned;
use nalgebra::{DMatrix, DVector, Dyn};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, Normal, StudentsT};

use super::FitError;

/// A residual vector `r(q)` over internal (scaled, usually logarithmic) parameters `q`.
pub(crate) trait Residuals: Sync {
    /// Residuals at `q`, or `None` where the model cannot be evaluated.
    fn residuals(&self, q: &[f64]) -> Option<Vec<f64>>;

    /// Jacobian `∂r/∂q`; default: central finite differences, columns in parallel.
    fn jacobian(&self, q: &[f64]) -> Option<DMatrix<f64>> {
        finite_difference_jacobian(self, q, self.step())
    }

    /// Finite-difference step on `q`.
    fn step(&self) -> f64 {
        1e-6
    }
}

/// Central-difference Jacobian, one column per rayon task.
pub(crate) fn finite_difference_jacobian<P: Residuals + ?Sized>(
    problem: &P,
    q: &[f64],
    h: f64,
) -> Option<DMatrix<f64>> {
    let columns: Vec<Option<Vec<f64>>> = (0..q.len())
        .into_par_iter()
        .map(|j| {
            let mut plus = q.to_vec();
            let mut minus = q.to_vec();
            let hj = h * q[j].abs().max(1.0);
            plus[j] += hj;
            minus[j] -= hj;
            let rp = problem.residuals(&plus)?;
            let rm = problem.residuals(&minus)?;
            Some(
                rp.iter()
                    .zip(&rm)
                    .map(|(a, b)| (a - b) / (2.0 * hj))
                    .collect(),
            )
        })
        .collect();
    let columns: Option<Vec<Vec<f64>>> = columns.into_iter().collect();
    let columns = columns?;
    let m = columns.first().map_or(0, |c| c.len());
    Some(DMatrix::from_fn(m, q.len(), |i, j| columns[j][i]))
}

struct Adapter<'a, P: Residuals + ?Sized> {
    problem: &'a P,
    q: DVector<f64>,
    r: Option<DVector<f64>>,
    jacobians: Cell<usize>,
}

impl<P: Residuals + ?Sized> LeastSquaresProblem<f64, Dyn, Dyn> for Adapter<'_, P> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, q: &DVector<f64>) {
        self.q.copy_from(q);
        self.r = self
            .problem
            .residuals(q.as_slice())
            .filter(|r| r.iter().all(|v| v.is_finite()))
            .map(DVector::from_vec);
    }

    fn params(&self) -> DVector<f64> {
        self.q.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        self.r.clone()
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        self.jacobians.set(self.jacobians.get() + 1);
        self.problem
            .jacobian(self.q.as_slice())
            .filter(|j| j.iter().all(|v| v.is_finite()))
    }
}

/// The optimum of a least-squares problem and its covariance.
#[derive(Debug, Clone)]
pub(crate) struct Solution {
    /// Internal parameters at the optimum.
    pub q: Vec<f64>,
    /// Residuals at the optimum (in the problem's weighting).
    pub residuals: Vec<f64>,
    /// Covariance of `q`: `(JᵀJ)⁻¹·s²` (computed from the SVD of `J`).
    pub covariance: DMatrix<f64>,
    /// Sum of squared residuals.
    #[allow(dead_code)] // read by the tests
    pub ssr: f64,
    /// Outer iterations (Jacobian evaluations).
    pub iterations: usize,
    /// Residual evaluations.
    pub evaluations: usize,
    /// Why the optimizer stopped.
    pub termination: String,
    /// Student-t quantile for a two-sided 95 % interval with `n − p` degrees of freedom.
    pub t95: f64,
}

impl Solution {
    /// Standard error of a quantity `g(q)` with gradient `∂g/∂q` (delta method; exact
    /// for the linearized model, so it does not depend on the parameterization).
    pub fn stderr_of(&self, gradient: &[f64]) -> f64 {
        let g = DVector::from_column_slice(gradient);
        (g.transpose() * &self.covariance * &g)[(0, 0)]
            .max(0.0)
            .sqrt()
    }
}

fn describe(t: &TerminationReason) -> String {
    match t {
        TerminationReason::User(s) => format!("the model could not be evaluated ({s})"),
        TerminationReason::Numerical(s) => format!("non-finite numbers in {s}"),
        TerminationReason::ResidualsZero => "residuals are zero".into(),
        TerminationReason::Orthogonal => {
            "converged: residuals orthogonal to the Jacobian (gtol)".into()
        }
        TerminationReason::Converged { ftol, xtol } => match (ftol, xtol) {
            (true, true) => "converged: relative reduction of the sum of squares and of the step below tolerance (ftol, xtol)".into(),
            (true, false) => "converged: relative reduction of the sum of squares below tolerance (ftol)".into(),
            _ => "converged: relative step below tolerance (xtol)".into(),
        },
        TerminationReason::NoImprovementPossible(s) => {
            format!("no further improvement possible ({s} at machine precision)")
        }
        TerminationReason::LostPatience => "maximum number of evaluations reached".into(),
        TerminationReason::NoParameters => "no parameters".into(),
        TerminationReason::NoResiduals => "no residuals".into(),
        TerminationReason::WrongDimensions(s) => format!("wrong dimensions ({s})"),
    }
}

/// Minimize `|r(q)|²` from `q0` with Levenberg–Marquardt (at most `patience`
/// evaluations per parameter); `display` renders the parameters for the messages.
pub(crate) fn minimize<P: Residuals + ?Sized>(
    problem: &P,
    q0: &[f64],
    patience: usize,
    display: &dyn Fn(&[f64]) -> String,
) -> Result<Minimum, FitError> {
    let adapter = Adapter {
        problem,
        q: DVector::from_column_slice(q0),
        r: None,
        jacobians: Cell::new(0),
    };
    let mut adapter = adapter;
    adapter.set_params(&DVector::from_column_slice(q0));
    if adapter.r.is_none() {
        return Err(FitError::BadStart { state: display(q0) });
    }
    let (adapter, report) = LevenbergMarquardt::new()
        .with_patience(patience)
        .minimize(adapter);
    let q: Vec<f64> = adapter.q.iter().copied().collect();
    let termination = describe(&report.termination);
    let iterations = adapter.jacobians.get();
    let evaluations = report.number_of_evaluations;
    let converged = report.termination.was_successful()
        || matches!(
            report.termination,
            TerminationReason::NoImprovementPossible(_)
        );
    let residuals = match (&adapter.r, converged) {
        (Some(r), true) => r.iter().copied().collect::<Vec<f64>>(),
        _ => {
            return Err(FitError::NotConverged {
                reason: termination,
                iterations,
                evaluations,
                state: display(&q),
            })
        }
    };
    Ok(Minimum {
        q,
        residuals,
        iterations,
        evaluations,
        termination,
    })
}

/// The point where the optimizer stopped, before its covariance is computed (a
/// fit may check at this stage that its parameters are determined by the data).
#[derive(Debug, Clone)]
pub(crate) struct Minimum {
    pub q: Vec<f64>,
    pub residuals: Vec<f64>,
    pub iterations: usize,
    pub evaluations: usize,
    pub termination: String,
}

/// Minimize `|r(q)|²` from `q0` and compute the covariance at the optimum.
///
/// `display` maps the internal parameters to human-readable values for the error
/// messages; `names` names the internal parameters (one per entry of `q0`).
pub(crate) fn solve<P: Residuals + ?Sized>(
    problem: &P,
    q0: &[f64],
    patience: usize,
    display: &dyn Fn(&[f64]) -> String,
    names: &[&str],
) -> Result<Solution, FitError> {
    let minimum = minimize(problem, q0, patience, display)?;
    covariance_at(problem, minimum, display, names)
}

/// Singular values below this fraction of the largest (of the column-scaled
/// Jacobian) make the fit not identifiable.
const RANK_TOLERANCE: f64 = 1e-10;

/// The near-null direction `v` of the scaled Jacobian in words: its components of
/// more than 5 % of the largest, with the parameter names.
fn describe_direction(v: &[f64], names: &[&str]) -> String {
    let vmax = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let sign = if v.contains(&vmax) { 1.0 } else { -1.0 };
    let mut parts: Vec<(usize, f64)> = v
        .iter()
        .map(|x| x * sign)
        .enumerate()
        .filter(|(_, x)| x.abs() > 0.05 * vmax)
        .collect();
    parts.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    let name = |i: usize| {
        names
            .get(i)
            .map_or_else(|| format!("q{i}"), |n| n.to_string())
    };
    let involved: Vec<String> = parts.iter().map(|(i, _)| name(*i)).collect();
    let combination = parts
        .iter()
        .enumerate()
        .map(|(k, (i, x))| {
            let op = match (k, *x < 0.0) {
                (0, false) => "",
                (0, true) => "-",
                (_, false) => " + ",
                (_, true) => " - ",
            };
            format!("{op}{:.3}·{}", x.abs(), name(*i))
        })
        .collect::<String>();
    format!(
        "{} cannot be told apart: the residuals do not change along {combination} \
         (internal, scaled parameters)",
        involved.join(", ")
    )
}

/// The covariance `V Σ⁻² Vᵀ · s²` from the SVD `J D⁻¹ = U Σ Vᵀ` of the Jacobian at a
/// minimum (columns scaled to unit norm by `D`, unscaled afterwards), refusing a
/// rank-deficient Jacobian with the parameters (`names`) of its near-null direction.
pub(crate) fn covariance_at<P: Residuals + ?Sized>(
    problem: &P,
    minimum: Minimum,
    display: &dyn Fn(&[f64]) -> String,
    names: &[&str],
) -> Result<Solution, FitError> {
    let Minimum {
        q,
        residuals,
        iterations,
        evaluations,
        termination,
    } = minimum;
    let n = residuals.len();
    let p = q.len();
    let ssr: f64 = residuals.iter().map(|r| r * r).sum();
    let jacobian = problem
        .jacobian(&q)
        .filter(|j| j.iter().all(|v| v.is_finite()))
        .ok_or_else(|| FitError::NotConverged {
            reason: "the Jacobian could not be evaluated at the optimum".into(),
            iterations,
            evaluations,
            state: display(&q),
        })?;
    // Scale the columns to unit norm (conditioning), and refuse dead parameters.
    let d: Vec<f64> = (0..p).map(|j| jacobian.column(j).norm()).collect();
    if let Some(j) = d.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        let name = names
            .get(j)
            .map_or_else(|| format!("q{j}"), |n| n.to_string());
        return Err(FitError::NotIdentifiable {
            state: display(&q),
            detail: format!("{name} has no effect on the residuals"),
        });
    }
    let scaled = DMatrix::from_fn(n, p, |i, j| jacobian[(i, j)] / d[j]);
    let svd = scaled.svd(false, true);
    let sigma = &svd.singular_values;
    let v_t = svd.v_t.as_ref().expect("SVD computed with V");
    let smax = sigma.max();
    let (kmin, smin) = sigma
        .iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("at least one parameter");
    if smin.is_nan() || smin <= RANK_TOLERANCE * smax {
        let direction: Vec<f64> = v_t.row(kmin).iter().copied().collect();
        return Err(FitError::NotIdentifiable {
            state: display(&q),
            detail: format!(
                "the Jacobian is rank deficient (smallest singular value {:.1e} of the \
                 largest): {}",
                smin / smax,
                describe_direction(&direction, names)
            ),
        });
    }
    let dof = n - p;
    let s2 = ssr / dof as f64;
    // (J D⁻¹)ᵀ(J D⁻¹) = V Σ² Vᵀ, so cov(D q) = V Σ⁻² Vᵀ s².
    let covariance = DMatrix::from_fn(p, p, |i, j| {
        let vv: f64 = (0..sigma.len())
            .map(|k| v_t[(k, i)] * v_t[(k, j)] / (sigma[k] * sigma[k]))
            .sum();
        vv / (d[i] * d[j]) * s2
    });
    Ok(Solution {
        q,
        residuals,
        covariance,
        ssr,
        iterations,
        evaluations,
        termination,
        t95: student_t_quantile(0.975, dof as f64),
    })
}

/// One fitted or derived quantity with its uncertainty.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Which quantity.
    pub parameter: super::Parameter,
    /// Display name (e.g. `a0`, `E`).
    pub name: String,
    /// Stem of its JSON keys (`a0` gives `a0_m`, `a0_stderr_m`, `a0_ci95_m`).
    pub key: String,
    /// Unit suffix of its JSON keys (`m`, `s`, `pa`, `m4_per_n_s`; empty: none).
    pub unit_key: String,
    /// SI unit (`m`, `s`, `Pa`, ...; empty for pure numbers).
    pub unit: String,
    /// Value, SI.
    pub value: f64,
    /// Standard error, SI.
    pub stderr: f64,
    /// Lower end of the 95 % confidence interval (Student t, `n − p` dof).
    pub ci95_low: f64,
    /// Upper end of the 95 % confidence interval.
    pub ci95_high: f64,
    /// Whether it was fitted (`false`: derived from the fitted ones, or fixed).
    pub fitted: bool,
}

impl Estimate {
    pub(crate) fn new(
        parameter: super::Parameter,
        value: f64,
        stderr: f64,
        t95: f64,
        fitted: bool,
    ) -> Self {
        Estimate {
            parameter,
            name: parameter.name().into(),
            key: parameter.key().into(),
            unit_key: parameter.unit_key().into(),
            unit: parameter.unit().into(),
            value,
            stderr,
            ci95_low: value - t95 * stderr,
            ci95_high: value + t95 * stderr,
            fitted,
        }
    }

    /// Whether `truth` lies inside the 95 % interval.
    pub fn covers(&self, truth: f64) -> bool {
        self.ci95_low <= truth && truth <= self.ci95_high
    }
}

/// The estimates of a report being assembled, each with its gradient with respect
/// to the internal parameters `q`: its standard error is the delta method's
/// `√(gᵀ C g)` (exactly as [`Solution::stderr_of`]), and the full covariance of the
/// estimates `G C Gᵀ` comes along.
pub(crate) struct EstimateSet<'a> {
    sol: &'a Solution,
    estimates: Vec<Estimate>,
    /// `None` for a value held fixed (no uncertainty, no correlation).
    gradients: Vec<Option<DVector<f64>>>,
}

impl<'a> EstimateSet<'a> {
    pub fn new(sol: &'a Solution) -> Self {
        EstimateSet {
            sol,
            estimates: Vec::new(),
            gradients: Vec::new(),
        }
    }

    /// A fitted (or derived, `fitted = false`) quantity of gradient `∂g/∂q`; entries
    /// missing at the end are zero.
    pub fn push(
        &mut self,
        parameter: super::Parameter,
        value: f64,
        gradient: &[f64],
        fitted: bool,
    ) {
        let mut g = gradient.to_vec();
        g.resize(self.sol.q.len(), 0.0);
        let stderr = self.sol.stderr_of(&g);
        self.estimates.push(Estimate::new(
            parameter,
            value,
            stderr,
            self.sol.t95,
            fitted,
        ));
        self.gradients.push(Some(DVector::from_vec(g)));
    }

    /// A value held fixed by the caller (standard error 0, not fitted).
    pub fn push_fixed(&mut self, parameter: super::Parameter, value: f64) {
        self.estimates
            .push(Estimate::new(parameter, value, 0.0, self.sol.t95, false));
        self.gradients.push(None);
    }

    /// The estimates and their covariance (rows and columns in the same order;
    /// zero for fixed values). The diagonal is the squared standard errors before
    /// their clamping at 0.
    pub fn finish(self) -> (Vec<Estimate>, Vec<Vec<f64>>) {
        let c = &self.sol.covariance;
        let covariance = self
            .gradients
            .iter()
            .map(|gi| {
                self.gradients
                    .iter()
                    .map(|gj| match (gi, gj) {
                        (Some(gi), Some(gj)) => (gi.transpose() * c * gj)[(0, 0)],
                        _ => 0.0,
                    })
                    .collect()
            })
            .collect();
        (self.estimates, covariance)
    }
}

/// Summary statistics of a fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitSummary {
    /// Coefficient of determination `1 − SSR/SST` of the fitted series.
    pub r_squared: f64,
    /// Number of data points.
    pub points: usize,
    /// Number of fitted parameters.
    pub parameters: usize,
    /// Degrees of freedom `n − p`.
    pub degrees_of_freedom: usize,
    /// Student-t quantile used for the 95 % intervals.
    pub t_quantile_95: f64,
    /// Optimizer iterations (Jacobian evaluations).
    pub iterations: usize,
    /// Residual evaluations.
    pub evaluations: usize,
    /// Why the optimizer stopped.
    pub termination: String,
    /// Always true in a report (a fit that does not converge is an error).
    pub converged: bool,
}

/// `1 − SSR/SST` over observed values and residuals in the same units.
pub(crate) fn r_squared(observed: &[f64], residuals: &[f64]) -> f64 {
    let n = observed.len() as f64;
    let mean = observed.iter().sum::<f64>() / n;
    let sst: f64 = observed.iter().map(|y| (y - mean).powi(2)).sum();
    let ssr: f64 = residuals.iter().map(|r| r * r).sum();
    if sst > 0.0 {
        1.0 - ssr / sst
    } else {
        0.0
    }
}

pub(crate) fn rms(residuals: &[f64]) -> f64 {
    (residuals.iter().map(|r| r * r).sum::<f64>() / residuals.len().max(1) as f64).sqrt()
}

impl Solution {
    pub(crate) fn summary(&self, observed: &[f64], residuals_si: &[f64]) -> FitSummary {
        FitSummary {
            r_squared: r_squared(observed, residuals_si),
            points: self.residuals.len(),
            parameters: self.q.len(),
            degrees_of_freedom: self.residuals.len() - self.q.len(),
            t_quantile_95: self.t95,
            iterations: self.iterations,
            evaluations: self.evaluations,
            termination: self.termination.clone(),
            converged: true,
        }
    }
}

/// One row of a residual series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResidualRow {
    /// Run (file) the point belongs to.
    pub run: String,
    /// Which quantity (`a_m`, `ft_n`, `ln_ft_over_fs`).
    pub quantity: String,
    /// Abscissa: time in seconds (or `ln(a/a_s)` for the power law).
    pub x: f64,
    /// Measured value.
    pub observed: f64,
    /// Fitted model value.
    pub fitted: f64,
    /// `observed − fitted`.
    pub residual: f64,
}

// ---- Student t distribution (statrs) ---------------------------------------------

/// The standard Student t distribution with `dof` degrees of freedom (`dof ≥ 1e6`:
/// the standard normal), or `None` for `dof` ≤ 0 or NaN.
fn student_t(dof: f64) -> Option<Box<dyn ContinuousCDF<f64, f64>>> {
    // beyond 1e6 dof statrs's incomplete beta loses accuracy (1e-5 at 1e12), while
    // the normal is within ~1e-6 of the t distribution
    if dof >= 1e6 {
        return Normal::new(0.0, 1.0)
            .ok()
            .map(|d| Box::new(d) as Box<dyn ContinuousCDF<f64, f64>>);
    }
    StudentsT::new(0.0, 1.0, dof)
        .ok()
        .map(|d| Box::new(d) as Box<dyn ContinuousCDF<f64, f64>>)
}

/// CDF of Student's t distribution with `dof` degrees of freedom (`statrs`; NaN for
/// `dof` ≤ 0 or NaN arguments).
pub fn student_t_cdf(t: f64, dof: f64) -> f64 {
    match student_t(dof) {
        Some(d) if !t.is_nan() => d.cdf(t),
        _ => f64::NAN,
    }
}

/// Relative stopping rule for the quantile search.
struct Relative;

impl roots::Convergency<f64> for Relative {
    fn is_root_found(&mut self, y: f64) -> bool {
        y == 0.0
    }

    fn is_converged(&mut self, x1: f64, x2: f64) -> bool {
        (x1 - x2).abs() <= 1e-14 * x1.abs().max(x2.abs())
    }

    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter >= 200
    }
}

/// Quantile of Student's t distribution, finite for `p` in (0, 1) and `dof` > 0
/// (`dof = ∞`: the normal quantile); NaN outside that domain.
///
/// The root of `statrs`'s CDF, bracketed by doubling and refined by Brent's method
/// (`roots`): `statrs`'s own `inverse_cdf` does not return for some small `dof` and
/// extreme `p`.
pub fn student_t_quantile(p: f64, dof: f64) -> f64 {
    if !(p > 0.0 && p < 1.0 && dof > 0.0) {
        return f64::NAN;
    }
    if p == 0.5 {
        return 0.0;
    }
    if p < 0.5 {
        return -student_t_quantile(1.0 - p, dof);
    }
    let Some(d) = student_t(dof) else {
        return f64::NAN;
    };
    // upper tail q = 1 − p, computed with the survival function for accuracy
    let q = 1.0 - p;
    let (mut lo, mut hi) = (0.0, 1.0);
    while d.sf(hi) > q {
        lo = hi;
        hi *= 2.0;
        if !hi.is_finite() {
            return f64::MAX;
        }
    }
    roots::find_root_brent(lo, hi, |t| q - d.sf(t), &mut Relative).unwrap_or(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_tables() {
        // Standard tables: t_{0.975}
        for (dof, q) in [
            (1.0, 12.7062),
            (2.0, 4.3027),
            (5.0, 2.5706),
            (10.0, 2.2281),
            (30.0, 2.0423),
            (1000.0, 1.9623),
        ] {
            let v = student_t_quantile(0.975, dof);
            assert!((v - q).abs() < 1e-4, "dof {dof}: {v} vs {q}");
        }
        assert!((student_t_quantile(0.025, 5.0) + 2.5706).abs() < 1e-4);
        assert!((student_t_quantile(0.975, f64::INFINITY) - 1.959_964).abs() < 1e-6);
    }

    #[test]
    fn t_distribution_is_finite_and_consistent_on_its_domain() {
        for dof in [
            0.05,
            0.3,
            1.0,
            1.5,
            2.0,
            3.0,
            7.0,
            29.0,
            1e3,
            1e5,
            1e8,
            1e12,
            f64::INFINITY,
        ] {
            for p in [
                1e-12,
                1e-6,
                0.001,
                0.025,
                0.3,
                0.5,
                0.6,
                0.975,
                0.999,
                1.0 - 1e-9,
            ] {
                let q = student_t_quantile(p, dof);
                assert!(q.is_finite(), "quantile({p}, {dof}) = {q}");
                // below 0.3 dof the extreme quantiles (~1e180) overflow t² in the CDF
                if dof >= 0.3 {
                    let c = student_t_cdf(q, dof);
                    assert!(
                        (c - p).abs() <= 1e-8 * p.min(1.0 - p).max(1e-3),
                        "cdf(quantile({p}, {dof})) = {c}"
                    );
                }
            }
            assert_eq!(student_t_cdf(0.0, dof), 0.5);
        }
        assert!(student_t_quantile(0.0, 3.0).is_nan());
        assert!(student_t_quantile(0.5, 0.0).is_nan());
        assert!(student_t_cdf(1.0, -1.0).is_nan());
    }

    struct Line {
        x: Vec<f64>,
        y: Vec<f64>,
    }
    impl Residuals for Line {
        fn residuals(&self, q: &[f64]) -> Option<Vec<f64>> {
            Some(
                self.x
                    .iter()
                    .zip(&self.y)
                    .map(|(x, y)| q[0] + q[1] * x - y)
                    .collect(),
            )
        }
    }

    /// `y = (b + c)·x`: b and c enter only through their sum.
    struct Sum {
        x: Vec<f64>,
        y: Vec<f64>,
    }
    impl Residuals for Sum {
        fn residuals(&self, q: &[f64]) -> Option<Vec<f64>> {
            Some(
                self.x
                    .iter()
                    .zip(&self.y)
                    .map(|(x, y)| q[0] + (q[1] + q[2]) * x - y)
                    .collect(),
            )
        }
    }

    #[test]
    fn rank_deficiency_names_the_parameters_of_the_null_direction() {
        let x: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|x| 1.0 + 2.0 * x + 0.1 * (x * 7.0).sin())
            .collect();
        let e = solve(
            &Sum { x, y },
            &[0.0, 0.5, 0.5],
            1000,
            &|q| format!("{q:?}"),
            &["a", "b", "c"],
        )
        .unwrap_err();
        match e {
            FitError::NotIdentifiable { detail, .. } => {
                assert!(detail.contains("rank deficient"), "{detail}");
                assert!(
                    detail.contains("b, c cannot be told apart")
                        || detail.contains("c, b cannot be told apart"),
                    "{detail}"
                );
                assert!(!detail.contains("a,") && !detail.contains("·a"), "{detail}");
            }
            other => panic!("expected NotIdentifiable, got {other:?}"),
        }
    }

    #[test]
    fn straight_line_matches_the_textbook_formulas() {
        let x: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let noise = [0.1, -0.2, 0.05, 0.3, -0.1, 0.0, -0.25, 0.15, 0.1, -0.05];
        let y: Vec<f64> = x
            .iter()
            .zip(noise)
            .map(|(x, e)| 1.0 + 2.0 * x + e)
            .collect();
        let s = solve(
            &Line {
                x: x.clone(),
                y: y.clone(),
            },
            &[0.0, 0.0],
            1000,
            &|q| format!("{q:?}"),
            &["intercept", "slope"],
        )
        .unwrap();
        let n = 10.0;
        let xm = x.iter().sum::<f64>() / n;
        let ym = y.iter().sum::<f64>() / n;
        let sxx: f64 = x.iter().map(|v| (v - xm).powi(2)).sum();
        let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - xm) * (b - ym)).sum();
        let slope = sxy / sxx;
        let icpt = ym - slope * xm;
        let s2 = s.ssr / (n - 2.0);
        assert!((s.q[1] - slope).abs() < 1e-7);
        assert!((s.q[0] - icpt).abs() < 1e-7);
        assert!((s.covariance[(1, 1)].sqrt() - (s2 / sxx).sqrt()).abs() < 1e-7);
        let se_icpt = (s2 * (1.0 / n + xm * xm / sxx)).sqrt();
        assert!((s.covariance[(0, 0)].sqrt() - se_icpt).abs() < 1e-7);
    }
}
