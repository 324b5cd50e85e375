//! The library's protocol report as a Python class (`poroslide.ProtocolReport`):
//! the samples of a simulated protocol (MODEL.md §8) as numpy columns under the
//! CLI's CSV names, its transients, scales and counters, and `to_dict()`, the
//! CLI's `--json` document.

use numpy::PyArray1;
use poroslide::dynamics::protocol::Sample;
use poroslide::ProtocolReport;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyType};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::convert::{self, invalid};

/// A sample whose serde form lists the columns of a time series: with
/// `friction`, also the friction law's parts (MODEL.md §11) after `ft_n`.
pub fn sample_template(friction: bool) -> Sample {
    if friction {
        Sample {
            ft_poro_n: Some(0.0),
            ft_interfacial_n: Some(0.0),
            ..Sample::default()
        }
    } else {
        Sample::default()
    }
}

/// The samples as columns in the CSV header's order (the serde order of
/// [`Sample`]): float64 arrays, ``segment`` an int64 array; empty arrays for no
/// samples.
fn sample_columns<'py>(py: Python<'py>, samples: &[Sample]) -> PyResult<Bound<'py, PyDict>> {
    let error = |e: serde_json::Error| invalid(py, format!("serialization: {e}"));
    let friction = samples.first().is_some_and(|s| s.ft_poro_n.is_some());
    let keys = convert::serde_order(&sample_template(friction)).map_err(error)?;
    let rows: Vec<Value> = samples
        .iter()
        .map(serde_json::to_value)
        .collect::<Result<_, _>>()
        .map_err(error)?;
    let cell = |row: &Value, key: &str| -> PyResult<f64> {
        row.get(key)
            .and_then(Value::as_f64)
            .ok_or_else(|| invalid(py, format!("internal: a sample without '{key}'")))
    };
    let d = PyDict::new(py);
    for key in &keys {
        let values: Vec<f64> = rows.iter().map(|r| cell(r, key)).collect::<PyResult<_>>()?;
        if key == "segment" {
            let segments: Vec<i64> = values.iter().map(|v| *v as i64).collect();
            d.set_item(key, PyArray1::from_vec(py, segments))?;
        } else {
            d.set_item(key, PyArray1::from_vec(py, values))?;
        }
    }
    Ok(d)
}

/// The simulation of a protocol (MODEL.md §8): the library's protocol report.
///
/// ``columns`` holds the time series under the CLI's CSV names (float64 arrays,
/// ``segment`` int64): ``t_sli_s``, ``t_tot_s``, ``a_m``, ``abar``, ``ft_n``
/// (with a friction law also ``ft_poro_n``, ``ft_interfacial_n``), ``ft_over_f``,
/// ``pe0``, ``zeta``, ``lift``, ``elastic_load``, ``segment``, ``load_n``,
/// ``velocity_m_per_s``; ``contact_area_m2`` the model's contact area at each
/// sample. ``model``, ``protocol`` (film, probe, load, initial radius, segments),
/// ``scales`` (a0, τ, pressure scale of the initial load), ``transients`` (one
/// summary per sliding segment), ``warnings`` and ``stats`` (integration
/// counters) are the report's fields; ``to_dict()`` the CLI's ``--json``
/// document; ``len()`` the number of samples. Frozen; compares equal to a report
/// of the same values; pickles.
#[pyclass(frozen, eq, module = "poroslide", name = "ProtocolReport")]
pub struct PyProtocolReport {
    pub report: ProtocolReport,
}

crate::frozen::value_identity!(PyProtocolReport, report);

/// What a pickled report holds: its serde form and the contact areas, which the
/// serde form leaves out (the outputs keep their columns).
#[derive(Serialize, Deserialize)]
struct State {
    report: ProtocolReport,
    contact_areas_m2: Vec<f64>,
}

#[pymethods]
impl PyProtocolReport {
    /// The contact model that produced it (``numerical``, ``free``, ``circular``,
    /// ``approx``).
    #[getter]
    fn model(&self) -> &str {
        &self.report.model
    }

    /// What was simulated: ``setup`` (film, probe, initial load),
    /// ``initial_radius_m`` and ``segments``.
    #[getter]
    fn protocol(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.report.protocol)
    }

    /// The scales of the initial load (MODEL.md §2–§3): ``a0_m``, ``tau_s``,
    /// ``pressure_scale_pa``, ….
    #[getter]
    fn scales(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.report.scales)
    }

    /// One summary per sliding segment: ``segment``, ``pe0``, ``initial_radius_m``,
    /// ``steady_radius_m``, ``kind``, ``steady_friction_ratio``,
    /// ``initial_over_steady_friction``, ``significant_peak``, ``relaxation_time_s``.
    #[getter]
    fn transients(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.report.transients)
    }

    /// Where the inputs leave the model's assumptions.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.report.warnings.clone()
    }

    /// Integration counters (``rhs_evaluations``, ``closed_form_samples``,
    /// ``integrated_samples``, ``quadrature_panels``).
    #[getter]
    fn stats(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.report.stats)
    }

    /// The time series as columns under the CLI's CSV names (new arrays at each
    /// call).
    #[getter]
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        sample_columns(py, &self.report.samples)
    }

    /// The model's contact area A at each sample, m² (MODEL.md §7, §11).
    #[getter]
    fn contact_area_m2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.report.samples.iter().map(|s| s.contact_area_m2))
    }

    fn __len__(&self) -> usize {
        self.report.samples.len()
    }

    /// The CLI's ``--json`` document: ``model``, ``protocol``, ``scales``,
    /// ``samples`` (a list of row dicts), ``transients``, ``warnings``, ``stats``.
    ///
    /// Returns
    /// -------
    /// dict
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::ordered(py, &self.report)
    }

    /// The report of a pickled state (what ``__reduce__`` writes).
    #[classmethod]
    fn _from_state(_cls: &Bound<'_, PyType>, py: Python<'_>, state: &str) -> PyResult<Self> {
        let s: State = serde_json::from_str(state)
            .map_err(|e| invalid(py, format!("a pickled ProtocolReport: {e}")))?;
        let mut report = s.report;
        if report.samples.len() != s.contact_areas_m2.len() {
            return Err(invalid(py, "a pickled ProtocolReport: one area per sample"));
        }
        for (sample, area) in report.samples.iter_mut().zip(s.contact_areas_m2) {
            sample.contact_area_m2 = area;
        }
        Ok(PyProtocolReport { report })
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::frozen::Reduced<'py> {
        let state = State {
            report: self.report.clone(),
            contact_areas_m2: self
                .report
                .samples
                .iter()
                .map(|s| s.contact_area_m2)
                .collect(),
        };
        crate::frozen::reduce_state(py, "ProtocolReport", &state)
    }

    fn __repr__(&self) -> String {
        let duration: f64 = self
            .report
            .protocol
            .segments
            .iter()
            .map(|s| s.duration_s)
            .sum();
        format!(
            "ProtocolReport(model={:?}, segments={}, samples={}, duration_s={duration})",
            self.report.model,
            self.report.protocol.segments.len(),
            self.report.samples.len()
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyProtocolReport>()?;
    Ok(())
}
