//! Fitting measured curves: the film's modulus and mobility from an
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

mod comparison;
mod core;
mod indentation;
mod model_fit;
mod parameter;
mod power_law;
mod transient;

use std::collections::BTreeMap;

use serde::ser::{SerializeMap, Serializer};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::data::{require_points, DataError, Series};
use crate::physics::approximate::{approximate_radius_ratio, relaxation_time};
use crate::physics::circular::{indentation_radius, indentation_rate, indentation_time};
use crate::physics::parameters::{positive, ParameterError};

use self::core::{covariance_at, minimize, rms, solve, EstimateSet, Residuals, Solution};
pub use self::core::{student_t_cdf, student_t_quantile, Estimate, FitSummary, ResidualRow};
pub use comparison::{compare_fits, ModelComparison, ModelScore};
pub use indentation::{fit_indentation, IndentationOptions};
pub use model_fit::{
    fit_campaign, CampaignOptions, CampaignRun, InterfacialFit, ModelFitInputs, RunInputs, RunKind,
    RunResidual,
};
pub use parameter::Parameter;
pub use power_law::{fit_power_law, InterfacialShare, PowerLawOptions};
pub use transient::{fit_transient, TransientOptions};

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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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

/// What a fit is the answer to: the inputs it held fixed and the data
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
    /// [`PowerLawOptions::interfacial_share`] where there is one.
    PowerLaw(PowerLawInputs),
    /// [`fit_campaign`]'s (sliding and campaign fits).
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DataWindow {
    /// The series (its file or run name).
    pub run: String,
    /// Time of the first point used, s, in the series' own clock; `None` where no
    /// point was used.
    pub first_s: Option<f64>,
    /// Time of the last point used, s; `None` where no point was used.
    pub last_s: Option<f64>,
    /// Number of points used (of a power law: the points with positive `a` and `Ft`).
    pub points: usize,
}

impl DataWindow {
    fn of(run: &str, times: &[f64]) -> Self {
        DataWindow {
            run: run.to_string(),
            first_s: times.first().copied(),
            last_s: times.last().copied(),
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
