//! The indentation fit (MODEL.md §5, P29/P30, with the inverse relations of §2):
//! the film's modulus and mobility from a static `a(t)`.

use super::*;
/// Geometry and load of an indentation (or a campaign): what turns a0 and τ into
/// the film's modulus and mobility (MODEL.md §2 inverse relations).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IndentationOptions {
    /// Swollen film thickness `e0`, m.
    pub thickness_m: f64,
    /// Probe radius `R`, m.
    pub probe_radius_m: f64,
    /// Normal load `F`, N.
    pub load_n: f64,
    /// Fit the instant of first contact `t0` as a third parameter.
    pub fit_time_offset: bool,
}

/// `a(t) = a0 · ā((t − t0)/τ)` with `ā` the inverse of P30 (MODEL.md §5); internal
/// parameters `q = [ln a0, ln τ, t0/τ_start]`.
pub(super) struct IndentationProblem<'a> {
    t: &'a [f64],
    a: &'a [f64],
    /// Per-point residual scale (see [`point_scales`]).
    scales: Vec<f64>,
    pub(super) offset_unit: Option<f64>,
    /// The last model evaluation (residuals and Jacobian are asked at the same q).
    cache: std::sync::Mutex<Option<(Vec<f64>, ModelValues)>>,
}

type ModelValues = std::sync::Arc<Vec<(f64, f64, f64)>>;

impl<'a> IndentationProblem<'a> {
    pub(super) fn new(t: &'a [f64], a: &'a [f64], scales: Vec<f64>) -> Self {
        IndentationProblem {
            t,
            a,
            scales,
            offset_unit: None,
            cache: std::sync::Mutex::new(None),
        }
    }

    fn unpack(&self, q: &[f64]) -> (f64, f64, f64) {
        let t0 = self.offset_unit.map_or(0.0, |u| q[2] * u);
        (q[0].exp(), q[1].exp(), t0)
    }

    /// Model values `a`, `dā/dt̄` and `t̄` at each time.
    fn model(&self, q: &[f64]) -> Option<ModelValues> {
        if let Ok(cache) = self.cache.lock() {
            if let Some((cq, values)) = cache.as_ref() {
                if cq.as_slice() == q {
                    return Some(values.clone());
                }
            }
        }
        let (a0, tau, t0) = self.unpack(q);
        if !(a0.is_finite() && tau.is_finite() && tau > 0.0) {
            return None;
        }
        let values: Vec<(f64, f64, f64)> = self
            .t
            .iter()
            .map(|&t| {
                let s = (t - t0) / tau;
                if s <= 0.0 {
                    return Some((0.0, 0.0, 0.0));
                }
                let abar = indentation_radius(s).ok()?;
                let rate = if abar > 0.0 {
                    indentation_rate(abar)
                } else {
                    0.0
                };
                Some((a0 * abar, rate, s))
            })
            .collect::<Option<Vec<_>>>()?;
        let values = std::sync::Arc::new(values);
        if let Ok(mut cache) = self.cache.lock() {
            *cache = Some((q.to_vec(), values.clone()));
        }
        Some(values)
    }
}

impl Residuals for IndentationProblem<'_> {
    fn residuals(&self, q: &[f64]) -> Option<Vec<f64>> {
        let m = self.model(q)?;
        Some(
            m.iter()
                .zip(self.a)
                .zip(&self.scales)
                .map(|(((am, _, _), y), s)| (am - y) / s)
                .collect(),
        )
    }

    fn jacobian(&self, q: &[f64]) -> Option<nalgebra::DMatrix<f64>> {
        let (a0, tau, _) = self.unpack(q);
        let m = self.model(q)?;
        let p = q.len();
        Some(nalgebra::DMatrix::from_fn(self.t.len(), p, |i, j| {
            let (am, rate, s) = m[i];
            let d = match j {
                0 => am,
                1 => -a0 * rate * s,
                _ => -a0 * rate * self.offset_unit.unwrap_or(0.0) / tau,
            };
            d / self.scales[i]
        }))
    }
}

/// Starting value of τ for a given a0: the median of `t / t̄(a/a0)` (P30) over the
/// points between 20 % and 97 % of a0.
fn tau_guess(t: &[f64], a: &[f64], a0: f64) -> Option<f64> {
    let mut v: Vec<f64> = t
        .iter()
        .zip(a)
        .filter_map(|(&t, &y)| {
            let x = y / a0;
            (x > 0.2 && x < 0.97 && t > 0.0).then(|| t / indentation_time(x))
        })
        .filter(|v| v.is_finite() && *v > 0.0)
        .collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len() / 2])
}

/// τ is only determined by data that show the indentation transient. On data that
/// are flat (constant, pure noise, or all recorded long after contact) the least
/// squares drive τ towards 0 until every point sits at the plateau `ā = 1` and τ
/// stops mattering, or fit a chance dip of the first points: what the optimizer
/// returns is then a bound or noise, not an estimate. Refuse unless the indentation
/// law explains the data significantly better than a constant radius (its one extra
/// parameter τ): an F test, `F = (SSR_const − SSR_fit) / (SSR_fit / (n − p))` with
/// (1, n − p) degrees of freedom, at the 1 % level, and a rise of the fitted
/// curve above 1e-6 of a0.
fn require_visible_rise(
    t: &[f64],
    a: &[f64],
    a0: f64,
    tau: f64,
    t0: f64,
    parameters: usize,
    state: &str,
) -> Result<(), FitError> {
    let fitted: Vec<f64> = t
        .iter()
        .map(|&time| {
            indentation_radius(((time - t0) / tau).max(0.0)).map_or(f64::NAN, |abar| a0 * abar)
        })
        .collect();
    let ssr_fit: f64 = a.iter().zip(&fitted).map(|(x, m)| (x - m).powi(2)).sum();
    let mean = a.iter().sum::<f64>() / a.len() as f64;
    let ssr_constant: f64 = a.iter().map(|x| (x - mean).powi(2)).sum();
    let dof = a.len().saturating_sub(parameters).max(1) as f64;
    let f_statistic = (ssr_constant - ssr_fit) / (ssr_fit / dof);
    // F(1, ν) = T(ν)²: the upper tail of F is the two-sided tail of Student's t.
    let p_value = if f_statistic.is_nan() || f_statistic <= 0.0 {
        1.0
    } else if f_statistic.is_infinite() {
        0.0
    } else {
        2.0 * (1.0 - student_t_cdf(f_statistic.sqrt(), dof))
    };
    let rise = fitted.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - fitted.iter().copied().fold(f64::INFINITY, f64::min);
    // A rise below 1e-6 of a0 (0.1 nm on 100 µm) is rounding, not a transient.
    if rise.is_finite() && rise > 1e-6 * a0 && p_value < 0.01 {
        return Ok(());
    }
    Err(FitError::NotIdentifiable {
        state: state.to_string(),
        detail: format!(
            "no information on tau: the indentation law explains these radii no better than \
             a constant (F test p = {p_value:.2}; the fitted curve rises by {rise:.3e} m, their \
             scatter about it is {:.3e} m rms): the data show no indentation transient (flat, \
             noise, or recorded after the contact equilibrated). Fit data that include the \
             rise of a(t)",
            (ssr_fit / a.len() as f64).sqrt()
        ),
    })
}

/// Fit an indentation `a(t)` at zero velocity with the indentation law (MODEL.md §5,
/// P29/P30) for `a0` and `τ` (and `t0`, the instant of first contact, if asked), and
/// report the film's modulus `E = 4 R e0 F / (π a0⁴)` and mobility
/// `κ = a0² / (4 τ E)` (MODEL.md §2) with their delta-method errors.
///
/// ```
/// use poroslide::fit::{IndentationOptions, Parameter};
/// use poroslide::synthetic::synthetic_indentation;
/// use poroslide::{fit_indentation, ContactSetup, Series};
/// let setup = ContactSetup::paper_default(); // a0 = 138 µm, τ = 19 s
/// let times: Vec<f64> = (1..=60).map(f64::from).collect();
/// let data = synthetic_indentation(&setup, &times, 0.0, 0.3e-6, 7);
/// let series = Series {
///     file: "synthetic".into(),
///     time_s: times,
///     radius_m: Some(data.iter().map(|p| p.a_m).collect()),
///     force_n: None,
///     radius_stderr_m: None,
///     time_column: "t_s".into(),
///     warnings: Vec::new(),
/// };
/// let options = IndentationOptions {
///     thickness_m: 1.5e-6,
///     probe_radius_m: 25.9e-3,
///     load_n: 0.2,
///     fit_time_offset: false,
/// };
/// let fit = fit_indentation(&series, &options).unwrap();
/// let tau = fit.estimate(Parameter::Tau).unwrap();
/// assert!(tau.covers(19.0) || (tau.value - 19.0).abs() < 4.0 * tau.stderr);
/// ```
pub fn fit_indentation(
    series: &Series,
    options: &IndentationOptions,
) -> Result<FitReport, FitError> {
    let e0 = positive("thickness", options.thickness_m)?;
    let r = positive("probe radius", options.probe_radius_m)?;
    let f = positive("load", options.load_n)?;
    let a = radius_of(series)?;
    let t = &series.time_s;
    let p = if options.fit_time_offset { 3 } else { 2 };
    series.require_points(p)?;
    check_positive_radii(&series.file, a)?;
    let amax = a.iter().copied().fold(f64::MIN, f64::max);
    let span = t[t.len() - 1] - t[0].min(0.0);
    // multi-start on a0 (the data may stop before the plateau); keep the best start
    // the starts are compared on at most ~100 points
    let stride = (t.len() / 100).max(1);
    let ts: Vec<f64> = t.iter().step_by(stride).copied().collect();
    let as_: Vec<f64> = a.iter().step_by(stride).copied().collect();
    let scales = point_scales(series, amax)?;
    let ss: Vec<f64> = scales.iter().step_by(stride).copied().collect();
    let mut subsample = IndentationProblem::new(&ts, &as_, ss);
    let starts = [1.0, 1.03, 1.1, 1.3, 1.6, 2.0, 3.0].map(|factor| {
        let a0 = amax * factor;
        let tau = tau_guess(t, a, a0).unwrap_or(span / 3.0).max(1e-300);
        let mut q = vec![a0.ln(), tau.ln()];
        if options.fit_time_offset {
            q.push(0.0);
        }
        q
    });
    let q0 = best_start(starts, |q| {
        // the time offset is measured in units of the start's τ
        subsample.offset_unit = options.fit_time_offset.then(|| q[1].exp());
        subsample.residuals(q)
    })?;
    let mut problem = IndentationProblem::new(t, a, scales.clone());
    problem.offset_unit = options.fit_time_offset.then(|| q0[1].exp());
    let unit = problem.offset_unit;
    let display = move |q: &[f64]| {
        let mut s = format!("a0 = {:.6e} m, tau = {:.6e} s", q[0].exp(), q[1].exp());
        if let Some(u) = unit {
            s += &format!(", t0 = {:.6e} s", q[2] * u);
        }
        s
    };
    let minimum = minimize(&problem, &q0, 200 * (p + 1), &display)?;
    let (a0, tau, t0) = problem.unpack(&minimum.q);
    require_visible_rise(t, a, a0, tau, t0, p, &display(&minimum.q))?;
    let sol = covariance_at(&problem, minimum, &display, &["a0", "tau", "t0"][..p])?;
    let modulus = 4.0 * r * e0 * f / (std::f64::consts::PI * a0.powi(4));
    let mobility = a0 * a0 / (4.0 * tau * modulus);
    let mut estimates = EstimateSet::new(&sol);
    estimates.push(Parameter::A0, a0, &[a0], true);
    estimates.push(Parameter::Tau, tau, &[0.0, tau], true);
    let mut start = vec![(Parameter::A0, q0[0].exp()), (Parameter::Tau, q0[1].exp())];
    if let Some(u) = unit {
        estimates.push(Parameter::TimeOffset, t0, &[0.0, 0.0, u], true);
        start.push((Parameter::TimeOffset, q0[2] * u));
    }
    estimates.push(Parameter::Modulus, modulus, &[-4.0 * modulus], false);
    estimates.push(
        Parameter::Mobility,
        mobility,
        &[6.0 * mobility, -mobility],
        false,
    );
    let mut report = finish(
        "indentation",
        &sol,
        estimates.finish(),
        start,
        vec![DataWindow::of(&series.file, t)],
        "m",
        &series.file,
        "a_m",
        t,
        a,
        &scales,
    )?;
    report.context = FitContext {
        inputs: FitInputs::Indentation(*options),
        data: vec![DataSource::of(series)],
    };
    Ok(report)
}
