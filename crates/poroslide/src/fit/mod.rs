//! Fitting measured curves (issue #4): the film's modulus and mobility from an
//! indentation `a(t)` (MODEL.md §5, P29/P30 with the inverse relations of §2),
//! relaxation times from sliding transients (§6, P34), the friction–radius power
//! law (§6, P38–P39), and sliding runs or whole campaigns with the numerical model
//! (§7, §8).
//!
//! Every fit is a Levenberg–Marquardt least-squares solve (the
//! `levenberg-marquardt` crate) in scaled or logarithmic internal parameters; the
//! reports give the parameters in SI with standard errors from the covariance
//! `(JᵀJ)⁻¹·s²`, `s² = SSR/(n−p)`, at the optimum (delta method for derived
//! quantities) and Student-t 95 % confidence intervals with `n − p` degrees of
//! freedom.

mod core;
mod model_fit;
mod parameter;

use std::collections::BTreeMap;

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;
use thiserror::Error;

use crate::data::{require_points, DataError, Series};
use crate::physics::approximate::{approximate_radius_ratio, relaxation_time};
use crate::physics::circular::{indentation_radius, indentation_rate, indentation_time};
use crate::physics::parameters::{positive, ParameterError};

use self::core::{covariance_at, minimize, rms, solve, EstimateSet, Residuals, Solution};
pub use self::core::{student_t_cdf, student_t_quantile, Estimate, FitSummary, ResidualRow};
pub use model_fit::{
    fit_campaign, fit_campaign_with_friction, CampaignOptions, CampaignRun, InterfacialFit,
    ModelFitInputs, RunInputs, RunKind, RunResidual,
};
pub use parameter::Parameter;

/// Why a fit gave no answer.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum FitError {
    /// The data cannot be used.
    #[error(transparent)]
    Data(#[from] DataError),
    /// A physical input is invalid.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The data do not fit this kind of fit.
    #[error("{file}: {message}")]
    Input { file: String, message: String },
    /// The model cannot be evaluated at the starting point.
    #[error("the model cannot be evaluated at the starting point ({state})")]
    BadStart { state: String },
    /// The optimizer stopped without converging.
    #[error("the fit did not converge: {reason} after {iterations} iterations ({evaluations} evaluations); last state: {state}")]
    NotConverged {
        reason: String,
        iterations: usize,
        evaluations: usize,
        state: String,
    },
    /// The parameters cannot be determined from these data.
    #[error("the parameters cannot be determined from these data: {detail}; at {state}")]
    NotIdentifiable { state: String, detail: String },
    /// The model could not simulate a run at the parameters the optimizer asked for.
    #[error("the model failed for {run} at {state}: {reason}")]
    Model {
        /// The run (its name, or "all runs").
        run: String,
        /// The model's own error (Pe0, ā, …).
        reason: String,
        /// The parameters at which it failed.
        state: String,
    },
    /// The caller's [`crate::Interrupt`] was triggered: the fit stopped early and
    /// has no result.
    #[error("the fit was interrupted")]
    Interrupted,
}

/// A value of a report's extra fields.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Extra {
    /// A number (SI).
    Number(f64),
    /// A text.
    Text(String),
}

/// The result of any fit.
///
/// Serialized (`--json`) as a flat object: for each estimate `<key>_<unit>`,
/// `<key>_stderr_<unit>` and `<key>_ci95_<unit>` (a `[low, high]` pair), then
/// `rms_residual_<unit>`, the [`FitSummary`] fields, the extra fields, the
/// per-run residuals of a campaign (`runs`), and the full `estimates` list.
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    /// Which fit (`indentation`, `transient`, `power-law`, `sliding`, `campaign`).
    pub fit: String,
    /// Fitted parameters first, then derived quantities.
    pub estimates: Vec<Estimate>,
    /// RMS residual, in [`FitReport::rms_unit_key`] units.
    pub rms_residual: f64,
    /// Unit suffix of the RMS key (`m`; empty for a dimensionless residual).
    pub rms_unit_key: String,
    /// Points, iterations, termination, R².
    pub summary: FitSummary,
    /// Further fields (predicted relaxation time, undershoot/overshoot, ...).
    pub extra: BTreeMap<String, Extra>,
    /// Per-run residuals of a campaign or sliding fit.
    pub runs: Vec<RunResidual>,
    /// The residual series (for `--residuals FILE`).
    pub residuals: Vec<ResidualRow>,
    /// Where the inputs leave the model's assumptions.
    pub warnings: Vec<String>,
    /// Covariance of the estimates, starting values and data windows: what the
    /// report carries besides the CLI's JSON (not serialized).
    pub details: FitDetails,
    /// What the fit is the answer to: its fixed inputs and data (serialized as
    /// `context`, with the starting values of [`FitDetails::start`]).
    pub context: FitContext,
}

/// What a fit is the answer to (issue 11): the inputs it held fixed and the data
/// series it was given.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct FitContext {
    /// The fit's options: geometry, load, protocol, fixed values (SI).
    pub inputs: FitInputs,
    /// The series fitted, in the order of the inputs.
    pub data: Vec<DataSource>,
}

/// The options of a fit, serialized as their fields.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
#[serde(untagged)]
pub enum FitInputs {
    /// No options recorded (a report built by hand).
    #[default]
    None,
    /// [`fit_indentation`]'s.
    Indentation(IndentationOptions),
    /// [`fit_transient`]'s.
    Transient(TransientOptions),
    /// [`fit_power_law`]'s, with the interfacial share of
    /// [`fit_power_law_with_friction`] where there is one.
    PowerLaw(PowerLawInputs),
    /// [`fit_campaign_with_friction`]'s (sliding and campaign fits).
    Model(Box<ModelFitInputs>),
}

/// The inputs of a power-law fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PowerLawInputs {
    /// Steady values: tail start or given `a_s`, `F_s`.
    #[serde(flatten)]
    pub options: PowerLawOptions,
    /// A given interfacial share `s` of the steady friction (MODEL.md §11).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub interfacial_share: Option<f64>,
    /// The friction law the share follows from, at `velocity_m_per_s`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction: Option<crate::interfacial::InterfacialFriction>,
    /// The sliding velocity of the runs for that law, m/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_m_per_s: Option<f64>,
}

/// One series given to a fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DataSource {
    /// Its file (or run name).
    pub file: String,
    /// Header of its time column.
    pub time_column: String,
    /// Number of rows read.
    pub rows: usize,
}

impl DataSource {
    /// The source of `series`.
    pub fn of(series: &Series) -> Self {
        DataSource {
            file: series.file.clone(),
            time_column: series.time_column.clone(),
            rows: series.len(),
        }
    }
}

/// The serialized `context` of a report: its [`FitContext`] and starting values.
#[derive(Serialize)]
struct ContextView<'a> {
    #[serde(flatten)]
    context: &'a FitContext,
    start: BTreeMap<String, f64>,
}

/// What a fit report carries besides its JSON serialization: the covariance of its
/// estimates, where the optimizer started, and which data it used.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FitDetails {
    /// Covariance of the estimates, SI, rows and columns in the order of
    /// [`FitReport::estimates`]: the delta method `G C Gᵀ` over the covariance `C`
    /// of the fitted parameters, so derived quantities are correlated with the ones
    /// they come from. The diagonal is the squared standard errors; rows and columns
    /// of values held fixed are zero.
    pub covariance: Vec<Vec<f64>>,
    /// Starting values of the fitted parameters, SI, in the order they are fitted
    /// (the best of a multi-start where there is one; the first pass's start for
    /// the two-pass model fits).
    pub start: Vec<(Parameter, f64)>,
    /// The data each series contributed, in the order of the inputs.
    pub windows: Vec<DataWindow>,
}

/// The part of one series a fit used.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DataWindow {
    /// The series (its file or run name).
    pub run: String,
    /// Time of the first point used, s, in the series' own clock.
    pub first_s: f64,
    /// Time of the last point used, s.
    pub last_s: f64,
    /// Number of points used (of a power law: the points with positive `a` and `Ft`).
    pub points: usize,
}

impl DataWindow {
    fn of(run: &str, times: &[f64]) -> Self {
        DataWindow {
            run: run.to_string(),
            first_s: times.first().copied().unwrap_or(f64::NAN),
            last_s: times.last().copied().unwrap_or(f64::NAN),
            points: times.len(),
        }
    }
}

impl FitReport {
    /// The estimate of `parameter`, if this fit has one.
    pub fn estimate(&self, parameter: Parameter) -> Option<&Estimate> {
        self.estimates.iter().find(|e| e.parameter == parameter)
    }
}

fn suffixed(stem: &str, unit: &str) -> String {
    if unit.is_empty() {
        stem.to_string()
    } else {
        format!("{stem}_{unit}")
    }
}

impl Serialize for FitReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(None)?;
        map.serialize_entry("fit", &self.fit)?;
        let start = self
            .details
            .start
            .iter()
            .map(|(p, v)| (suffixed(p.key(), p.unit_key()), *v))
            .collect();
        map.serialize_entry(
            "context",
            &ContextView {
                context: &self.context,
                start,
            },
        )?;
        for e in &self.estimates {
            map.serialize_entry(&suffixed(&e.key, &e.unit_key), &e.value)?;
            map.serialize_entry(
                &suffixed(&format!("{}_stderr", e.key), &e.unit_key),
                &e.stderr,
            )?;
            map.serialize_entry(
                &suffixed(&format!("{}_ci95", e.key), &e.unit_key),
                &[e.ci95_low, e.ci95_high],
            )?;
        }
        map.serialize_entry(
            &suffixed("rms_residual", &self.rms_unit_key),
            &self.rms_residual,
        )?;
        let s = &self.summary;
        map.serialize_entry("r_squared", &s.r_squared)?;
        map.serialize_entry("points", &s.points)?;
        map.serialize_entry("parameters", &s.parameters)?;
        map.serialize_entry("degrees_of_freedom", &s.degrees_of_freedom)?;
        map.serialize_entry("t_quantile_95", &s.t_quantile_95)?;
        map.serialize_entry("iterations", &s.iterations)?;
        map.serialize_entry("evaluations", &s.evaluations)?;
        map.serialize_entry("termination", &s.termination)?;
        map.serialize_entry("converged", &s.converged)?;
        for (k, v) in &self.extra {
            map.serialize_entry(k, v)?;
        }
        if !self.runs.is_empty() {
            map.serialize_entry("runs", &self.runs)?;
        }
        map.serialize_entry("warnings", &self.warnings)?;
        map.serialize_entry("estimates", &self.estimates)?;
        map.end()
    }
}

fn radius_of(series: &Series) -> Result<&[f64], FitError> {
    series.radius_m.as_deref().ok_or_else(|| FitError::Input {
        file: series.file.clone(),
        message: "no contact radius column".into(),
    })
}

/// The residual scale of each radius: `scale · σ_i / σ_rms` with `σ_i` the series'
/// per-point standard errors (`a_stderr_m`), or `scale` for every point without them.
/// The weights are relative: the covariance is still scaled by the residual variance
/// (as `curve_fit` with `absolute_sigma=False`), so the errors of the radii set how
/// the points count against one another, and the scatter sets the overall noise level.
fn point_scales(series: &Series, scale: f64) -> Result<Vec<f64>, FitError> {
    let Some(stderr) = series.radius_stderr_m.as_deref() else {
        return Ok(vec![scale; series.len()]);
    };
    if let Some(i) = stderr.iter().position(|s| !(*s > 0.0 && s.is_finite())) {
        return Err(FitError::Input {
            file: series.file.clone(),
            message: format!(
                "the standard error of the radius at t = {} s is {}: weights need positive errors",
                series.time_s[i], stderr[i]
            ),
        });
    }
    let rms = (stderr.iter().map(|s| s * s).sum::<f64>() / stderr.len() as f64).sqrt();
    Ok(stderr.iter().map(|s| scale * s / rms).collect())
}

fn check_positive_radii(file: &str, a: &[f64]) -> Result<(), FitError> {
    if a.iter().all(|v| *v <= 0.0) {
        return Err(FitError::Input {
            file: file.into(),
            message: "every contact radius is zero or negative".into(),
        });
    }
    Ok(())
}

// ---- indentation -------------------------------------------------------------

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
struct IndentationProblem<'a> {
    t: &'a [f64],
    a: &'a [f64],
    /// Per-point residual scale (see [`point_scales`]).
    scales: Vec<f64>,
    offset_unit: Option<f64>,
    /// The last model evaluation (residuals and Jacobian are asked at the same q).
    cache: std::sync::Mutex<Option<(Vec<f64>, ModelValues)>>,
}

type ModelValues = std::sync::Arc<Vec<(f64, f64, f64)>>;

impl<'a> IndentationProblem<'a> {
    fn new(t: &'a [f64], a: &'a [f64], scales: Vec<f64>) -> Self {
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
/// use poroslide::{fit_indentation, synthetic_indentation, ContactSetup, IndentationOptions,
///     Parameter, Series};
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

/// Assemble a report from a solution whose residuals are `(model − y)/scale_i`.
#[allow(clippy::too_many_arguments)]
fn finish(
    fit: &str,
    sol: &Solution,
    (estimates, covariance): (Vec<Estimate>, Vec<Vec<f64>>),
    start: Vec<(Parameter, f64)>,
    windows: Vec<DataWindow>,
    unit_key: &str,
    file: &str,
    quantity: &str,
    x: &[f64],
    y: &[f64],
    scales: &[f64],
) -> Result<FitReport, FitError> {
    let res_si: Vec<f64> = sol
        .residuals
        .iter()
        .zip(scales)
        .map(|(r, s)| -r * s)
        .collect();
    let residuals = x
        .iter()
        .zip(y)
        .zip(&res_si)
        .map(|((&x, &y), &r)| ResidualRow {
            run: file.to_string(),
            quantity: quantity.into(),
            x,
            observed: y,
            fitted: y - r,
            residual: r,
        })
        .collect();
    Ok(FitReport {
        fit: fit.into(),
        estimates,
        rms_residual: rms(&res_si),
        rms_unit_key: unit_key.into(),
        summary: sol.summary(y, &res_si),
        extra: BTreeMap::new(),
        runs: Vec::new(),
        residuals,
        warnings: Vec::new(),
        details: FitDetails {
            covariance,
            start,
            windows,
        },
        context: FitContext::default(),
    })
}

// ---- sliding transient (P34) ----------------------------------------------------

/// What is known about a sliding transient besides the data.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct TransientOptions {
    /// Fix the initial radius `a_ini` instead of fitting it, m.
    pub initial_radius_m: Option<f64>,
    /// Poroelastic time τ of the film at this load (with `a0`: adds `τ a_s²/a0²`), s.
    pub tau_s: Option<f64>,
    /// Equilibrium radius `a0` at this load, m.
    pub a0_m: Option<f64>,
}

/// `a(t) = a_s · ã(t/τ_s)` with `ã` the solution of P34 from `ã_ini = a_ini/a_s`;
/// internal parameters `q = [ln a_s, ln τ_s, ln a_ini]` (the last one unless fixed).
struct TransientProblem<'a> {
    t: &'a [f64],
    a: &'a [f64],
    /// Per-point residual scale (see [`point_scales`]).
    scales: Vec<f64>,
    fixed_initial: Option<f64>,
}

impl TransientProblem<'_> {
    fn unpack(&self, q: &[f64]) -> (f64, f64, f64) {
        (
            q[0].exp(),
            q[1].exp(),
            self.fixed_initial.unwrap_or_else(|| q[2].exp()),
        )
    }

    fn model(&self, q: &[f64]) -> Option<Vec<f64>> {
        let (a_s, tau_s, a_ini) = self.unpack(q);
        if !(a_s.is_finite() && tau_s.is_finite() && a_ini.is_finite()) {
            return None;
        }
        let xi = a_ini / a_s;
        self.t
            .iter()
            .map(|&t| Some(a_s * approximate_radius_ratio(xi, (t / tau_s).max(0.0)).ok()?))
            .collect()
    }
}

impl Residuals for TransientProblem<'_> {
    fn residuals(&self, q: &[f64]) -> Option<Vec<f64>> {
        Some(
            self.model(q)?
                .iter()
                .zip(self.a)
                .zip(&self.scales)
                .map(|((m, y), s)| (m - y) / s)
                .collect(),
        )
    }

    /// Implicit differentiation of `H(x) = H(x_i) + t/τ_s` (x = ã², H the
    /// indentation potential, `H'(x) = x²/(1 − x²)`).
    fn jacobian(&self, q: &[f64]) -> Option<nalgebra::DMatrix<f64>> {
        let (a_s, tau_s, a_ini) = self.unpack(q);
        let m = self.model(q)?;
        let xi = (a_ini / a_s).powi(2);
        let p = q.len();
        let mut jac = nalgebra::DMatrix::zeros(self.t.len(), p);
        for (i, (&t, &am)) in self.t.iter().zip(&m).enumerate() {
            let x = (am / a_s).powi(2);
            // 1/H'(x) = (1 − x²)/x²; H'(x_i)/H'(x)
            let inv_h = (1.0 - x * x) / (x * x);
            let ratio = if (1.0 - xi * xi).abs() > 0.0 {
                xi * xi / (1.0 - xi * xi) * inv_h
            } else {
                1.0
            };
            let da_dx = a_s / (2.0 * x.sqrt());
            let tt = (t / tau_s).max(0.0);
            jac[(i, 0)] = am + da_dx * ratio * (-2.0 * xi);
            jac[(i, 1)] = da_dx * (-tt * inv_h);
            if p > 2 {
                jac[(i, 2)] = da_dx * ratio * 2.0 * xi;
            }
        }
        for (mut row, s) in jac.row_iter_mut().zip(&self.scales) {
            row /= *s;
        }
        jac.iter().all(|v| v.is_finite()).then_some(jac)
    }
}

/// Fit a sliding transient `a(t_sli)` with the relaxation law P34 (MODEL.md §6):
/// steady radius `a_s`, relaxation time `τ_s` and initial radius `a_ini` (fixed if
/// given). With τ and a0, adds the prediction `τ a_s²/a0²` of §6. Points before
/// sliding starts (`t < 0`) are ignored.
pub fn fit_transient(series: &Series, options: &TransientOptions) -> Result<FitReport, FitError> {
    let a_all = radius_of(series)?;
    let (t, a): (Vec<f64>, Vec<f64>) = series
        .time_s
        .iter()
        .zip(a_all)
        .filter(|(t, _)| **t >= 0.0)
        .map(|(t, a)| (*t, *a))
        .unzip();
    let p = if options.initial_radius_m.is_some() {
        2
    } else {
        3
    };
    require_points(&series.file, t.len(), p)?;
    if a.iter().any(|v| *v <= 0.0) {
        return Err(FitError::Input {
            file: series.file.clone(),
            message: "contact radii must be positive during sliding".into(),
        });
    }
    if let Some(ai) = options.initial_radius_m {
        positive("initial radius", ai)?;
    }
    let n = t.len();
    let tail = (n / 10).max(3).min(n);
    let a_s0 = a[n - tail..].iter().sum::<f64>() / tail as f64;
    let a_ini0 = options.initial_radius_m.unwrap_or(a[0]);
    let amax = a.iter().copied().fold(f64::MIN, f64::max);
    // the scales of the points kept (t >= 0)
    let scales: Vec<f64> = point_scales(series, amax)?
        .into_iter()
        .zip(&series.time_s)
        .filter(|(_, t)| **t >= 0.0)
        .map(|(s, _)| s)
        .collect();
    let problem = TransientProblem {
        t: &t,
        a: &a,
        scales,
        fixed_initial: options.initial_radius_m,
    };
    let span = t[n - 1] - t[0];
    let starts = [0.02, 0.05, 0.1, 0.2, 0.4, 0.8, 1.5].map(|frac| {
        let mut q = vec![a_s0.ln(), (span * frac).max(1e-300).ln()];
        if options.initial_radius_m.is_none() {
            q.push(a_ini0.ln());
        }
        q
    });
    let q0 = best_start(starts, |q| problem.residuals(q))?;
    let fixed = options.initial_radius_m;
    let display = move |q: &[f64]| {
        format!(
            "a_s = {:.6e} m, tau_s = {:.6e} s, a_ini = {:.6e} m",
            q[0].exp(),
            q[1].exp(),
            fixed.unwrap_or_else(|| q.get(2).map_or(f64::NAN, |v| v.exp()))
        )
    };
    let names = ["a_s", "tau_s", "a_ini"];
    let sol = solve(&problem, &q0, 200 * (p + 1), &display, &names[..p])?;
    let (a_s, tau_s, a_ini) = problem.unpack(&sol.q);
    let mut estimates = EstimateSet::new(&sol);
    estimates.push(Parameter::SteadyRadius, a_s, &[a_s], true);
    estimates.push(Parameter::RelaxationTime, tau_s, &[0.0, tau_s], true);
    let mut start = vec![
        (Parameter::SteadyRadius, q0[0].exp()),
        (Parameter::RelaxationTime, q0[1].exp()),
    ];
    if p == 3 {
        estimates.push(Parameter::InitialRadius, a_ini, &[0.0, 0.0, a_ini], true);
        start.push((Parameter::InitialRadius, q0[2].exp()));
    } else {
        estimates.push_fixed(Parameter::InitialRadius, a_ini);
    }
    let mut report = finish(
        "transient",
        &sol,
        estimates.finish(),
        start,
        vec![DataWindow::of(&series.file, &t)],
        "m",
        &series.file,
        "a_m",
        &t,
        &a,
        &problem.scales,
    )?;
    let kind = if a_ini > a_s {
        "overshoot"
    } else {
        "undershoot"
    };
    report
        .extra
        .insert("transient".into(), Extra::Text(kind.into()));
    if let (Some(tau), Some(a0)) = (options.tau_s, options.a0_m) {
        let predicted = relaxation_time(tau, a_s / a0);
        report.extra.insert(
            "predicted_relaxation_time_s".into(),
            Extra::Number(predicted),
        );
        report.extra.insert(
            "relaxation_time_over_predicted".into(),
            Extra::Number(tau_s / predicted),
        );
    }
    report.context = FitContext {
        inputs: FitInputs::Transient(*options),
        data: vec![DataSource::of(series)],
    };
    Ok(report)
}

// ---- power law (P38–P39) -------------------------------------------------------

/// How the steady values of each sliding series are found.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PowerLawOptions {
    /// Average the tail from this sliding time on (default: the last 20 % of the series), s.
    pub steady_from_s: Option<f64>,
    /// Steady radius, if known (same for every series), m.
    pub steady_radius_m: Option<f64>,
    /// Steady friction, if known (same for every series), N.
    pub steady_force_n: Option<f64>,
}

struct PowerLawProblem {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl Residuals for PowerLawProblem {
    fn residuals(&self, q: &[f64]) -> Option<Vec<f64>> {
        Some(
            self.x
                .iter()
                .zip(&self.y)
                .map(|(x, y)| q[0] * x - y)
                .collect(),
        )
    }
    fn jacobian(&self, _q: &[f64]) -> Option<nalgebra::DMatrix<f64>> {
        Some(nalgebra::DMatrix::from_column_slice(
            self.x.len(),
            1,
            &self.x,
        ))
    }
}

/// One sliding row of a series: `(t, a, Ft)`, SI.
type SlidingRow = (f64, f64, f64);

/// A series' sliding rows `(t, a, Ft)` (`t ≥ 0`) and its steady values `a_s`, `F_s`
/// (given, or the average from `steady_from_s`, by default over the last 20 %).
fn steady_values(
    s: &Series,
    options: &PowerLawOptions,
) -> Result<(Vec<SlidingRow>, f64, f64), FitError> {
    let a = radius_of(s)?;
    let ft = s.force_n.as_deref().ok_or_else(|| FitError::Input {
        file: s.file.clone(),
        message: "no friction force column".into(),
    })?;
    let rows: Vec<(f64, f64, f64)> = s
        .time_s
        .iter()
        .zip(a)
        .zip(ft)
        .filter(|((t, _), _)| **t >= 0.0)
        .map(|((t, a), f)| (*t, *a, *f))
        .collect();
    require_points(&s.file, rows.len(), 2)?;
    let (t_first, t_last) = (rows[0].0, rows[rows.len() - 1].0);
    let from = options
        .steady_from_s
        .unwrap_or(t_first + 0.8 * (t_last - t_first));
    let tail: Vec<&(f64, f64, f64)> = rows.iter().filter(|r| r.0 >= from).collect();
    if tail.is_empty() {
        return Err(FitError::Input {
            file: s.file.clone(),
            message: format!("no points after the steady-state start {from} s"),
        });
    }
    let mean = |k: usize| {
        tail.iter()
            .map(|r| if k == 0 { r.1 } else { r.2 })
            .sum::<f64>()
            / tail.len() as f64
    };
    let a_s = options.steady_radius_m.unwrap_or_else(|| mean(0));
    let f_s = options.steady_force_n.unwrap_or_else(|| mean(1));
    if !(a_s > 0.0 && f_s > 0.0) {
        return Err(FitError::Input {
            file: s.file.clone(),
            message: format!("steady values must be positive (a_s = {a_s} m, F_s = {f_s} N)"),
        });
    }
    Ok((rows, a_s, f_s))
}

/// Where the interfacial share of the steady friction comes from, for the exponent
/// the mixed law of MODEL.md §11 predicts in a power-law fit
/// ([`fit_power_law_with_friction`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InterfacialShare {
    /// A given share `s = A_s τ_i / F_s` in `[0, 1]` for every file (e.g. the
    /// `interfacial_share` of a sliding fit).
    Given(f64),
    /// From the law at a sliding velocity: `s = π a_s² τ_i(v) / F_s` per file, with
    /// each file's steady values.
    Law {
        /// `τ_0`, `β`, `v_ref` (the prefactor is not used).
        law: crate::interfacial::InterfacialFriction,
        /// Sliding velocity of the runs, m/s.
        velocity_m_per_s: f64,
    },
}

/// [`fit_power_law`], and the exponent the mixed law
/// `Ft/F_s = (1 − s)(a/a_s)^{9/2} + s (a/a_s)²` (MODEL.md §11) gives on the same
/// radius ratios: extra fields `exponent_mixed_law`, `interfacial_share` (the mean
/// over files) and `exponent_shift_interfacial` (`exponent_mixed_law − 9/2`).
pub fn fit_power_law_with_friction(
    series: &[Series],
    options: &PowerLawOptions,
    share: &InterfacialShare,
) -> Result<FitReport, FitError> {
    let mut report = fit_power_law(series, options)?;
    let bad = |message: String| FitError::Input {
        file: "interfacial share".into(),
        message,
    };
    let (mut sxy, mut sxx, mut shares) = (0.0, 0.0, Vec::new());
    for s in series {
        let (_, a_s, f_s) = steady_values(s, options)?;
        let share = match share {
            InterfacialShare::Given(v) => *v,
            InterfacialShare::Law {
                law,
                velocity_m_per_s,
            } => {
                law.check_velocities(&[*velocity_m_per_s])
                    .map_err(|e| bad(e.to_string()))?;
                std::f64::consts::PI * a_s * a_s * law.stress_at(*velocity_m_per_s) / f_s
            }
        };
        if !(0.0..=1.0).contains(&share) {
            return Err(bad(format!(
                "{}: the interfacial share of the steady friction must lie in [0, 1], got {share:.4} \
                 (tau_i too large for the measured F_s?)",
                s.file
            )));
        }
        shares.push(share);
        for row in report.residuals.iter().filter(|r| r.run == s.file) {
            let y = crate::interfacial::mixed_friction_ratio(share, row.x.exp()).ln();
            sxy += y * row.x;
            sxx += row.x * row.x;
        }
    }
    if sxx > 0.0 {
        let n = sxy / sxx;
        report
            .extra
            .insert("exponent_mixed_law".into(), Extra::Number(n));
        report.extra.insert(
            "exponent_shift_interfacial".into(),
            Extra::Number(n - crate::interfacial::PORO_EXPONENT),
        );
    }
    let mean = shares.iter().sum::<f64>() / shares.len().max(1) as f64;
    report
        .extra
        .insert("interfacial_share".into(), Extra::Number(mean));
    if let FitInputs::PowerLaw(inputs) = &mut report.context.inputs {
        match share {
            InterfacialShare::Given(v) => inputs.interfacial_share = Some(*v),
            InterfacialShare::Law {
                law,
                velocity_m_per_s,
            } => {
                inputs.friction = Some(*law);
                inputs.velocity_m_per_s = Some(*velocity_m_per_s);
            }
        }
    }
    Ok(report)
}

/// Pool sliding series, normalize each by its steady values (tail average or
/// given) and fit `Ft/F_s = (a/a_s)^n` on log-log axes (MODEL.md §6, P38–P39: the
/// approximate law predicts `n = 9/2`). Points before sliding (`t < 0`) and with
/// non-positive `a` or `Ft` are left out.
pub fn fit_power_law(series: &[Series], options: &PowerLawOptions) -> Result<FitReport, FitError> {
    let mut x = Vec::new();
    let mut y = Vec::new();
    let mut labels = Vec::new();
    let mut files = Vec::new();
    let mut windows = Vec::new();
    for s in series {
        let (rows, a_s, f_s) = steady_values(s, options)?;
        let mut used = Vec::new();
        for r in &rows {
            if r.1 > 0.0 && r.2 > 0.0 {
                x.push((r.1 / a_s).ln());
                y.push((r.2 / f_s).ln());
                labels.push(s.file.clone());
                used.push(r.0);
            }
        }
        windows.push(DataWindow::of(&s.file, &used));
        files.push(s.file.clone());
    }
    let name = files.join(", ");
    require_points(&name, x.len(), 1)?;
    if x.iter().all(|v| v.abs() < 1e-12) {
        return Err(FitError::Input {
            file: name,
            message: "the radius never leaves its steady value: the exponent is undetermined"
                .into(),
        });
    }
    let problem = PowerLawProblem { x, y };
    let sol = solve(&problem, &[4.5], 100, &|q| format!("n = {}", q[0]), &["n"])?;
    let n = sol.q[0];
    let mut estimates = EstimateSet::new(&sol);
    estimates.push(Parameter::Exponent, n, &[1.0], true);
    let mut report = finish(
        "power-law",
        &sol,
        estimates.finish(),
        vec![(Parameter::Exponent, 4.5)],
        windows,
        "",
        &name,
        "ln_ft_over_fs",
        &problem.x,
        &problem.y,
        &vec![1.0; problem.y.len()],
    )?;
    for (row, label) in report.residuals.iter_mut().zip(labels) {
        row.run = label;
    }
    report
        .extra
        .insert("files".into(), Extra::Number(series.len() as f64));
    report
        .extra
        .insert("exponent_expected".into(), Extra::Number(4.5));
    report.context = FitContext {
        inputs: FitInputs::PowerLaw(PowerLawInputs {
            options: *options,
            interfacial_share: None,
            friction: None,
            velocity_m_per_s: None,
        }),
        data: series.iter().map(DataSource::of).collect(),
    };
    Ok(report)
}

#[cfg(test)]
mod tests;

/// Of several starting points, the one with the smallest sum of squared residuals
/// (the first on ties); an error if none can be evaluated.
fn best_start(
    candidates: impl IntoIterator<Item = Vec<f64>>,
    mut residuals: impl FnMut(&[f64]) -> Option<Vec<f64>>,
) -> Result<Vec<f64>, FitError> {
    let mut best: Option<(f64, Vec<f64>)> = None;
    for q in candidates {
        if let Some(r) = residuals(&q) {
            let ssr: f64 = r.iter().map(|v| v * v).sum();
            if best.as_ref().map(|(b, _)| ssr < *b).unwrap_or(true) {
                best = Some((ssr, q));
            }
        }
    }
    best.map(|(_, q)| q).ok_or_else(|| FitError::BadStart {
        state: "no starting point".into(),
    })
}
