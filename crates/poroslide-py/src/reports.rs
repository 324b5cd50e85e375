//! The library's fit report as a Python class (`poroslide.FitReport`): the
//! estimates, their covariance and the residual table as numpy arrays, the
//! criteria a model comparison ranks by, and `to_dict()`, the CLI's `--json`.
//!
//! The class holds the library's `FitReport`; its context (what the fit was given)
//! is kept in its serialized form, the only form the library writes it in, so that
//! a report pickles and reads back whole.

use std::collections::BTreeMap;

use numpy::{PyArray1, PyArray2};
use poroslide::fit::{
    DataWindow, Estimate, Extra, FitContext, FitDetails, FitReport, FitSummary, Parameter,
    ResidualRow, RunResidual,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple, PyType};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::convert::{self, invalid};

/// The result of a fit (MODEL.md §5–§8, §11): the library's fit report.
///
/// ``kind`` says which fit (``indentation``, ``transient``, ``power-law``,
/// ``sliding``, ``campaign``); ``param_names`` the estimates in order (fitted,
/// then derived), ``fitted`` the fitted ones; ``estimates``, ``stderr``,
/// ``ci95`` and ``units`` map each name to its value (SI), standard error, 95 %
/// interval and unit; ``covariance`` and ``correlation`` are 2-d float64 arrays
/// over ``param_names``. ``residuals`` holds the residual table (the CLI's
/// ``--residuals`` CSV) as columns, ``runs`` the per-run residual summaries of a
/// sliding or campaign fit. ``aic`` and ``bic`` are the information criteria of
/// a sliding or campaign fit, ``chi_squared`` the χ² of a model comparison.
/// ``to_dict()`` is the CLI's ``--json`` object. Frozen; compares equal to a
/// report of the same values; pickles.
#[pyclass(frozen, eq, module = "poroslide", name = "FitReport")]
pub struct PyFitReport {
    /// The library's report, its context taken out into `context`.
    report: FitReport,
    /// The serialized context (the fit's inputs, data and starting values).
    context: Value,
    /// The χ² of the comparison the report is part of.
    chi_squared: Option<f64>,
}

impl PartialEq for PyFitReport {
    fn eq(&self, other: &Self) -> bool {
        self.report == other.report
            && self.context == other.context
            && self.chi_squared == other.chi_squared
    }
}

impl PyFitReport {
    /// The report of a fit; `chi_squared`: its χ² where it is part of a comparison.
    pub fn new(py: Python<'_>, mut report: FitReport, chi_squared: Option<f64>) -> PyResult<Self> {
        let mut json = serde_json::to_value(&report)
            .map_err(|e| invalid(py, format!("serialization: {e}")))?;
        let context = json
            .get_mut("context")
            .map(Value::take)
            .unwrap_or(Value::Null);
        report.context = FitContext::default();
        Ok(PyFitReport {
            report,
            context,
            chi_squared,
        })
    }

    /// The CLI's `--json` object as a JSON value.
    fn json(&self, py: Python<'_>) -> PyResult<Value> {
        let mut json = serde_json::to_value(&self.report)
            .map_err(|e| invalid(py, format!("serialization: {e}")))?;
        if let Some(map) = json.as_object_mut() {
            map.insert("context".into(), self.context.clone());
        }
        Ok(json)
    }

    /// One Python value per estimate, by name.
    fn by_name<'py, T: IntoPyObject<'py>>(
        &self,
        py: Python<'py>,
        value: impl Fn(&Estimate) -> T,
    ) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for e in &self.report.estimates {
            d.set_item(&e.key, value(e))?;
        }
        Ok(d)
    }
}

/// The residual rows as columns (the CLI's `--residuals` CSV header), built field by
/// field: a fit's overhead over the library must stay small (< 1 %), and a serde
/// round trip per row costs a third of a 1000-point indentation fit. Labels repeat,
/// so each distinct one is one Python string shared by its rows.
fn residual_columns<'py>(py: Python<'py>, rows: &[ResidualRow]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let labels = |get: fn(&ResidualRow) -> &str| -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        let mut last: Option<(&str, Bound<'py, PyString>)> = None;
        for r in rows {
            let label = get(r);
            let item = match &last {
                Some((text, obj)) if *text == label => obj.clone(),
                _ => {
                    let obj = PyString::new(py, label);
                    last = Some((label, obj.clone()));
                    obj
                }
            };
            list.append(item)?;
        }
        Ok(list)
    };
    let numbers = |get: fn(&ResidualRow) -> f64| PyArray1::from_iter(py, rows.iter().map(get));
    d.set_item("run", labels(|r| r.run.as_str())?)?;
    d.set_item("quantity", labels(|r| r.quantity.as_str())?)?;
    d.set_item("x", numbers(|r| r.x))?;
    d.set_item("observed", numbers(|r| r.observed))?;
    d.set_item("fitted", numbers(|r| r.fitted))?;
    d.set_item("residual", numbers(|r| r.residual))?;
    Ok(d)
}

/// The covariance over the estimates (zeros where the fit gave none).
fn covariance(report: &FitReport) -> Vec<Vec<f64>> {
    let n = report.estimates.len();
    if report.details.covariance.len() == n {
        report.details.covariance.clone()
    } else {
        vec![vec![0.0; n]; n]
    }
}

/// What a pickled report holds: the report's fields, its serialized context and
/// its comparison's χ².
#[derive(Serialize, Deserialize)]
struct State {
    fit: String,
    estimates: Vec<Estimate>,
    rms_residual: f64,
    rms_unit_key: String,
    summary: FitSummary,
    extra: BTreeMap<String, Extra>,
    runs: Vec<RunResidual>,
    residuals: Vec<ResidualRow>,
    warnings: Vec<String>,
    covariance: Vec<Vec<f64>>,
    start: Vec<(Parameter, f64)>,
    windows: Vec<DataWindow>,
    context: Value,
    chi_squared: Option<f64>,
}

#[pymethods]
impl PyFitReport {
    /// Which fit: ``indentation``, ``transient``, ``power-law``, ``sliding`` or
    /// ``campaign``.
    #[getter]
    fn kind(&self) -> &str {
        &self.report.fit
    }

    /// Names of the estimates (fitted, then derived): the stems of the CLI's JSON
    /// keys, the order of ``covariance``.
    #[getter]
    fn param_names<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, self.report.estimates.iter().map(|e| e.key.as_str()))
    }

    /// Names of the fitted parameters (the rest of ``param_names`` is derived or
    /// held fixed).
    #[getter]
    fn fitted<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let fitted = self.report.estimates.iter().filter(|e| e.fitted);
        PyTuple::new(py, fitted.map(|e| e.key.as_str()).collect::<Vec<_>>())
    }

    /// Name → value (SI) of every estimate.
    #[getter]
    fn estimates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.by_name(py, |e| e.value)
    }

    /// Name → standard error (SI): the square root of the covariance's diagonal.
    #[getter]
    fn stderr<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.by_name(py, |e| e.stderr)
    }

    /// Name → (low, high) 95 % confidence interval (Student t, n − p dof).
    #[getter]
    fn ci95<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.by_name(py, |e| (e.ci95_low, e.ci95_high))
    }

    /// Name → SI unit (``m``, ``s``, ``Pa``, ``m^4/(N s)``; empty for pure numbers).
    #[getter]
    fn units<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.by_name(py, |e| e.unit.clone())
    }

    /// Covariance of the estimates (SI), a float64 array of shape (p, p) in
    /// ``param_names`` order: the delta method over the fitted parameters' (JᵀJ)⁻¹ s²;
    /// rows and columns of values held fixed are zero.
    #[getter]
    fn covariance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.report.estimates.len();
        if n == 0 {
            return Ok(PyArray2::zeros(py, [0, 0], false));
        }
        PyArray2::from_vec2(py, &covariance(&self.report))
            .map_err(|e| invalid(py, format!("internal: covariance: {e}")))
    }

    /// Correlation matrix of the estimates, shape (p, p): c_ij / (s_i s_j) with
    /// s = √diag(c), 1 on the diagonal, 0 beside a value of zero variance.
    #[getter]
    fn correlation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let c = covariance(&self.report);
        let n = c.len();
        if n == 0 {
            return Ok(PyArray2::zeros(py, [0, 0], false));
        }
        let s: Vec<f64> = (0..n).map(|i| c[i][i].max(0.0).sqrt()).collect();
        let r: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| match (i == j, s[i] * s[j]) {
                        (true, _) => 1.0,
                        (false, scale) if scale > 0.0 => c[i][j] / scale,
                        _ => 0.0,
                    })
                    .collect()
            })
            .collect();
        PyArray2::from_vec2(py, &r).map_err(|e| invalid(py, format!("internal: correlation: {e}")))
    }

    /// RMS residual of the fitted series, in ``rms_unit``.
    #[getter]
    fn rms_residual(&self) -> f64 {
        self.report.rms_residual
    }

    /// Unit key of ``rms_residual``: ``m``, or empty for the power law's log residuals.
    #[getter]
    fn rms_unit(&self) -> &str {
        &self.report.rms_unit_key
    }

    /// Degrees of freedom n − p.
    #[getter]
    fn degrees_of_freedom(&self) -> usize {
        self.report.summary.degrees_of_freedom
    }

    /// The fit's summary: ``r_squared``, ``points``, ``parameters``,
    /// ``degrees_of_freedom``, ``t_quantile_95``, ``iterations``, ``evaluations``,
    /// ``termination``, ``converged``.
    #[getter]
    fn summary(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.report.summary)
    }

    /// Akaike's criterion Σ_b n_b ln(RSS_b/n_b) + 2k over the (run, quantity)
    /// blocks of a sliding or campaign fit (None for the closed-form fits).
    #[getter]
    fn aic(&self) -> Option<f64> {
        self.report.information_criteria().map(|(aic, _)| aic)
    }

    /// Schwarz's criterion Σ_b n_b ln(RSS_b/n_b) + k ln n (None for the closed-form
    /// fits).
    #[getter]
    fn bic(&self) -> Option<f64> {
        self.report.information_criteria().map(|(_, bic)| bic)
    }

    /// χ² on the common yardstick of the model comparison the report is part of
    /// (:attr:`ModelComparison.reports`); None for a fit on its own.
    #[getter]
    fn chi_squared(&self) -> Option<f64> {
        self.chi_squared
    }

    /// The residual table as columns: ``run`` and ``quantity`` (lists of str),
    /// ``x``, ``observed``, ``fitted``, ``residual`` (float64 arrays).
    #[getter]
    fn residuals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        residual_columns(py, &self.report.residuals)
    }

    /// Per (run, quantity) block of a sliding or campaign fit: ``run``, ``kind``,
    /// ``quantity``, ``points``, ``rms_residual``, ``r_squared`` (empty for the
    /// closed-form fits).
    #[getter]
    fn runs(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.report.runs)
    }

    /// The report's further fields (``transient``, ``files``, ``runs_count``, …).
    #[getter]
    fn extra(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.report.extra)
    }

    /// Where the inputs leave the model's assumptions.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.report.warnings.clone()
    }

    /// Name → starting value (SI) of each fitted parameter.
    #[getter]
    fn start<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (p, v) in &self.report.details.start {
            d.set_item(p.key(), v)?;
        }
        Ok(d)
    }

    /// Per series, the data used: ``run``, ``first_s``, ``last_s`` (its own clock;
    /// None where no point was used), ``points``.
    #[getter]
    fn windows(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.report.details.windows)
    }

    /// The CLI's ``poroslide fit <kind> --json`` object.
    ///
    /// Returns
    /// -------
    /// dict
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::to_python(py, &self.json(py)?)
    }

    /// The report of a pickled state (what ``__reduce__`` writes).
    #[classmethod]
    fn _from_state(_cls: &Bound<'_, PyType>, py: Python<'_>, state: &str) -> PyResult<Self> {
        let s: State = serde_json::from_str(state)
            .map_err(|e| invalid(py, format!("a pickled FitReport: {e}")))?;
        Ok(PyFitReport {
            report: FitReport {
                fit: s.fit,
                estimates: s.estimates,
                rms_residual: s.rms_residual,
                rms_unit_key: s.rms_unit_key,
                summary: s.summary,
                extra: s.extra,
                runs: s.runs,
                residuals: s.residuals,
                warnings: s.warnings,
                details: FitDetails {
                    covariance: s.covariance,
                    start: s.start,
                    windows: s.windows,
                },
                context: FitContext::default(),
            },
            context: s.context,
            chi_squared: s.chi_squared,
        })
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::frozen::Reduced<'py> {
        let r = self.report.clone();
        let state = State {
            fit: r.fit,
            estimates: r.estimates,
            rms_residual: r.rms_residual,
            rms_unit_key: r.rms_unit_key,
            summary: r.summary,
            extra: r.extra,
            runs: r.runs,
            residuals: r.residuals,
            warnings: r.warnings,
            covariance: r.details.covariance,
            start: r.details.start,
            windows: r.details.windows,
            context: self.context.clone(),
            chi_squared: self.chi_squared,
        };
        crate::frozen::reduce_state(py, "FitReport", &state)
    }

    fn __repr__(&self) -> String {
        let parts: Vec<String> = self
            .report
            .estimates
            .iter()
            .map(|e| format!("{}={:.6e}", e.key, e.value))
            .collect();
        format!(
            "FitReport({}: {}; rms {:.3e}, {} points)",
            self.report.fit,
            parts.join(", "),
            self.report.rms_residual,
            self.report.summary.points
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyFitReport>()?;
    Ok(())
}
