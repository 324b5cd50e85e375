//! Python classes over the library's model types: the model spec and its four
//! kinds (MODEL.md §5–§7, §10), the contact state, and the comparison of models
//! fitted to the same data. Each class holds the library value and reads its fields
//! through the library's serde serialization, so that every field list is the
//! library's own: a field added there is an attribute here.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyType};
use serde_json::{Map, Value};

use poroslide::{fit::ModelComparison, ContactState, ModelSpec, NumericalConfig};

use crate::convert::{self, invalid};
use crate::frozen::{self, arguments, attribute, object};

/// A JSON object from a dict of keyword arguments (`None`: empty).
fn kwargs_object(
    py: Python<'_>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<Map<String, Value>> {
    let Some(kwargs) = kwargs else {
        return Ok(Map::new());
    };
    let json = py
        .import("json")?
        .call_method1("dumps", (kwargs,))?
        .extract::<String>()?;
    match serde_json::from_str(&json) {
        Ok(Value::Object(m)) => Ok(m),
        _ => Err(invalid(py, "model settings: expected keyword arguments")),
    }
}

/// A model spec from its `kind` and its settings, validated as the library
/// validates them (without building the model: the SI's ζ table is built on first
/// use).
fn spec_from(py: Python<'_>, kind: &str, mut fields: Map<String, Value>) -> PyResult<ModelSpec> {
    if kind == "si" {
        // `harmonics` alone sets the collocation points to 6 (N + 1), as the CLI's
        // `--harmonics` does (the default's 150 for N = 24)
        if let (Some(n), false) = (
            fields.get("harmonics").and_then(Value::as_u64),
            fields.contains_key("collocation_points"),
        ) {
            fields.insert("collocation_points".into(), Value::from(6 * (n + 1)));
        }
    }
    fields.insert("kind".into(), Value::from(kind));
    let named = fields.clone();
    let spec: ModelSpec = serde_json::from_value(Value::Object(fields))
        .map_err(|e| invalid(py, format!("{kind} model: {}", setting_error(&named, &e))))?;
    validate(py, &spec)?;
    Ok(spec)
}

/// A serde error naming the setting: serde names an unknown field, but for a bad
/// value of a choice (`edge_scope = "everywhere"`) only the value, so the setting
/// that holds it is put in front.
fn setting_error(fields: &Map<String, Value>, e: &serde_json::Error) -> String {
    let message = e.to_string();
    fields
        .iter()
        .find(|(k, v)| {
            *k != "kind"
                && v.as_str()
                    .is_some_and(|v| message.contains(&format!("`{v}`")))
        })
        .map_or_else(|| message.clone(), |(k, _)| format!("{k}: {message}"))
}

/// The settings' own checks (ranges), naming the offending option.
fn validate(py: Python<'_>, spec: &ModelSpec) -> PyResult<()> {
    let si = |c: &NumericalConfig| c.validate().map_err(|e| convert::solver_error(py, &e));
    match spec {
        ModelSpec::Circular => Ok(()),
        ModelSpec::Approximate { steady_abar, si: c } => {
            if let Some(abar) = steady_abar {
                if !(abar.is_finite() && *abar > 0.0 && *abar <= 10.0) {
                    return Err(invalid(
                        py,
                        format!("steady_abar: {abar} is outside (0, 10] (a steady sliding contact is smaller than a0)"),
                    ));
                }
            }
            si(c)
        }
        ModelSpec::Si(c) => si(c),
        ModelSpec::Free(c) => c.validate().map_err(|e| invalid(py, e.to_string())),
    }
}

/// A contact model and its settings (MODEL.md §5–§7, §10): the base of
/// :class:`CircularModel`, :class:`ApproximateModel`, :class:`SIModel` and
/// :class:`FreeModel`, what every ``model=`` argument accepts besides a name.
///
/// Frozen; its settings are attributes (the fields of the library's ``ModelSpec``),
/// ``to_dict()`` is the ``model`` of a JSON report or the ``[model]`` table of an
/// experiment file (with its ``kind``), and :meth:`from_dict` reads one back.
#[pyclass(frozen, eq, hash, subclass, module = "poroslide", name = "ModelSpec")]
pub struct PyModelSpec {
    pub spec: ModelSpec,
}

frozen::value_identity!(PyModelSpec, spec, hash);

/// The class name of a spec's kind.
fn class_name(spec: &ModelSpec) -> &'static str {
    match spec {
        ModelSpec::Circular => "CircularModel",
        ModelSpec::Approximate { .. } => "ApproximateModel",
        ModelSpec::Si(_) => "SIModel",
        ModelSpec::Free(_) => "FreeModel",
    }
}

/// The Python object of the class of `spec`'s kind.
pub fn spec_object(py: Python<'_>, spec: ModelSpec) -> PyResult<Py<PyAny>> {
    let base = PyClassInitializer::from(PyModelSpec { spec: spec.clone() });
    Ok(match spec {
        ModelSpec::Circular => Py::new(py, base.add_subclass(CircularModelSpec))?.into_any(),
        ModelSpec::Approximate { .. } => {
            Py::new(py, base.add_subclass(ApproximateModelSpec))?.into_any()
        }
        ModelSpec::Si(_) => Py::new(py, base.add_subclass(SiModelSpec))?.into_any(),
        ModelSpec::Free(_) => Py::new(py, base.add_subclass(FreeModelSpec))?.into_any(),
    })
}

frozen::value_methods! {
impl PyModelSpec {
    /// The model's kind: ``"circular"``, ``"approximate"``, ``"si"`` or ``"free"``.
    #[getter]
    fn kind(&self) -> &'static str {
        self.spec.name()
    }

    /// The settings with their ``kind``, as a JSON report's ``model`` holds them.
    ///
    /// Returns
    /// -------
    /// dict
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.spec)
    }

    /// The model of a dict with a ``kind`` (``circular``, ``approximate``/``approx``,
    /// ``si``/``numerical``, ``free``) and its settings; unknown keys are refused.
    ///
    /// Parameters
    /// ----------
    /// d : dict
    ///     As :meth:`to_dict` returns it.
    ///
    /// Returns
    /// -------
    /// ModelSpec
    ///     The object of the kind's class.
    #[classmethod]
    fn from_dict(
        cls: &Bound<'_, PyType>,
        py: Python<'_>,
        d: &Bound<'_, PyDict>,
    ) -> PyResult<Py<PyAny>> {
        let mut fields = kwargs_object(py, Some(d))?;
        let kind = match fields.remove("kind") {
            Some(Value::String(k)) => k,
            _ => {
                return Err(invalid(
                    py,
                    "model: the dict needs a 'kind' (circular, approximate, si or free)",
                ))
            }
        };
        let kind = match kind.as_str() {
            "approx" => "approximate",
            "numerical" => "si",
            k => k,
        };
        // the dict as written (no collocation-point rule: a report's dict is complete)
        fields.insert("kind".into(), Value::from(kind));
        let spec: ModelSpec = serde_json::from_value(Value::Object(fields))
            .map_err(|e| invalid(py, format!("model: {e}")))?;
        validate(py, &spec)?;
        let wanted = cls.name()?.to_string();
        if wanted != "ModelSpec" && wanted != class_name(&spec) {
            return Err(invalid(
                py,
                format!(
                    "model: {wanted}.from_dict got a dict of kind '{}'",
                    spec.name()
                ),
            ));
        }
        spec_object(py, spec)
    }
}
}

impl frozen::SerdeValue for PyModelSpec {
    type Value = ModelSpec;
    fn value(&self) -> &ModelSpec {
        &self.spec
    }
    fn class_name(&self) -> &'static str {
        class_name(&self.spec)
    }
    /// The settings: the serde form without its `kind` (a class of its own).
    fn fields(&self, py: Python<'_>) -> PyResult<Map<String, Value>> {
        let mut fields = object(py, &self.spec)?;
        fields.remove("kind");
        Ok(fields)
    }
}

/// The circular contact of the indentation law P29 at every sliding velocity, with
/// the friction P36 (MODEL.md §5; valid for Pe0 ≤ 1). No settings.
#[pyclass(frozen, extends = PyModelSpec, module = "poroslide", name = "CircularModel")]
pub struct CircularModelSpec;

#[pymethods]
impl CircularModelSpec {
    #[new]
    fn new() -> (Self, PyModelSpec) {
        (
            CircularModelSpec,
            PyModelSpec {
                spec: ModelSpec::Circular,
            },
        )
    }
}

/// The approximate high-Pe law P34 (MODEL.md §6), relaxing to the steady radius
/// ``steady_abar`` = a_s/a0 where given, else to the SI model's steady radius.
///
/// Parameters
/// ----------
/// steady_abar : float, optional
///     The steady sliding radius in units of a0, in (0, 10]; default: the SI
///     model's at each Péclet number.
/// si : SIModel or dict, optional
///     The SI model giving the steady radius (default ``SIModel()``).
#[pyclass(frozen, extends = PyModelSpec, module = "poroslide", name = "ApproximateModel")]
pub struct ApproximateModelSpec;

#[pymethods]
impl ApproximateModelSpec {
    #[new]
    #[pyo3(signature = (steady_abar = None, si = None))]
    fn new(
        py: Python<'_>,
        steady_abar: Option<f64>,
        si: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(Self, PyModelSpec)> {
        let si = match si {
            None => NumericalConfig::default(),
            Some(s) => match s.cast::<PyModelSpec>() {
                Ok(m) => match &m.get().spec {
                    ModelSpec::Si(c) => c.clone(),
                    other => {
                        return Err(invalid(
                            py,
                            format!("si: expected an SIModel, got a {} model", other.name()),
                        ))
                    }
                },
                Err(_) => {
                    let d = s.cast::<PyDict>().map_err(|_| {
                        invalid(py, "si: expected an SIModel or a dict of its settings")
                    })?;
                    let ModelSpec::Si(c) = spec_from(py, "si", kwargs_object(py, Some(d))?)? else {
                        return Err(invalid(py, "si: expected the settings of an SI model"));
                    };
                    c
                }
            },
        };
        let spec = ModelSpec::Approximate { steady_abar, si };
        validate(py, &spec)?;
        Ok((ApproximateModelSpec, PyModelSpec { spec }))
    }
}

/// The SI's numerical model (MODEL.md §7): circular front, elliptical rear of ratio
/// ζ; its keyword arguments are the fields of the library's ``NumericalConfig``
/// (``harmonics`` = 24, ``collocation_points`` (default 6 (harmonics + 1)),
/// ``theta_quadrature``, ``edge_band`` = 0.01, ``edge_scope`` = ``"contour"`` or
/// ``"axis"``, ``zeta_min``, ``zeta_tolerance``, ``contour_samples``,
/// ``interpolate``), each validated; an unknown name is refused.
#[pyclass(frozen, extends = PyModelSpec, module = "poroslide", name = "SIModel")]
pub struct SiModelSpec;

#[pymethods]
impl SiModelSpec {
    #[new]
    #[pyo3(signature = (**settings))]
    fn new(py: Python<'_>, settings: Option<&Bound<'_, PyDict>>) -> PyResult<(Self, PyModelSpec)> {
        let spec = spec_from(py, "si", kwargs_object(py, settings)?)?;
        Ok((SiModelSpec, PyModelSpec { spec }))
    }
}

/// The free contact line of largest admissible area (MODEL.md §10); its keyword
/// arguments are the fields of the library's ``FreeConfig`` (``nodes`` = 16,
/// ``harmonics`` = 60, ``collocation_points``, ``quadrature``, ``edge_band`` =
/// 0.01, ``edge_scope``, ``interval_points``, ``band_samples``, ``check_samples``,
/// ``tolerance``, ``check_tolerance``, ``detach_window``, ``detach_tolerance``),
/// each validated; an unknown name is refused.
#[pyclass(frozen, extends = PyModelSpec, module = "poroslide", name = "FreeModel")]
pub struct FreeModelSpec;

#[pymethods]
impl FreeModelSpec {
    #[new]
    #[pyo3(signature = (**settings))]
    fn new(py: Python<'_>, settings: Option<&Bound<'_, PyDict>>) -> PyResult<(Self, PyModelSpec)> {
        let spec = spec_from(py, "free", kwargs_object(py, settings)?)?;
        Ok((FreeModelSpec, PyModelSpec { spec }))
    }
}

/// Solver knobs of the numerical (SI) model, MODEL.md §7 — not physics: the
/// library's ``NumericalConfig``, whose fields are its keyword arguments and its
/// attributes (each validated; an unknown name is refused):
///
/// - ``edge_band``: width w̄ of the band along the contact line, in units of a0,
///   where the edge criterion is checked (default 0.01);
/// - ``edge_scope``: where: ``"contour"`` (the whole line, default) or ``"axis"``
///   (the front and rear points on the sliding axis only);
/// - ``harmonics``: Fourier harmonics of the pressure series (default 24);
/// - ``collocation_points``: collocation points of the series' least squares
///   (default 6 (harmonics + 1), as the CLI's ``--harmonics`` sets it: 150 for 24);
/// - ``theta_quadrature``, ``zeta_min``, ``zeta_tolerance``, ``contour_samples``,
///   ``interpolate``: the rest of the discretization (defaults as in the CLI);
///   ``interpolate=False`` solves every state without the Chebyshev ζ table.
///
/// ``NumericalConfig(edge_band=…, edge_scope=…, harmonics=…)`` is the CLI's
/// ``--edge-band``, ``--edge-scope``, ``--harmonics``: the same model, the same
/// numbers; the settings of an :class:`SIModel`. Frozen, hashable, picklable;
/// ``to_dict()`` gives the fields, :meth:`from_dict` reads them back.
///
/// The default configuration's model is built once per process; other
/// configurations build their own table (a second or so) and are cached too. The
/// cache changes no result: models keep no state.
#[pyclass(frozen, eq, hash, module = "poroslide", name = "NumericalConfig")]
pub struct PyNumericalConfig {
    pub config: NumericalConfig,
}

frozen::value_identity!(PyNumericalConfig, config, hash);

impl PyNumericalConfig {
    /// The configuration of settings as the SI model takes them (with the
    /// collocation-point rule of `--harmonics`).
    fn of(py: Python<'_>, fields: Map<String, Value>) -> PyResult<Self> {
        match spec_from(py, "si", fields)? {
            ModelSpec::Si(config) => Ok(PyNumericalConfig { config }),
            other => Err(invalid(
                py,
                format!("internal: settings gave a {} model", other.name()),
            )),
        }
    }
}

frozen::value_methods! {
impl PyNumericalConfig {
    #[new]
    #[pyo3(signature = (**settings))]
    fn new(py: Python<'_>, settings: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Self::of(py, kwargs_object(py, settings)?)
    }

    /// The fields, as an experiment file's ``[model]`` table of kind ``si`` holds
    /// them.
    ///
    /// Returns
    /// -------
    /// dict
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.config)
    }

    /// The configuration of a dict of fields (a missing one takes its default; no
    /// collocation-point rule: a written dict is complete).
    ///
    /// Parameters
    /// ----------
    /// d : dict
    ///
    /// Returns
    /// -------
    /// NumericalConfig
    #[classmethod]
    fn from_dict(
        _cls: &Bound<'_, PyType>,
        py: Python<'_>,
        d: &Bound<'_, PyDict>,
    ) -> PyResult<Self> {
        Ok(PyNumericalConfig {
            config: convert::config_from_dict(py, d)?,
        })
    }

    /// The fields as the native functions take them.
    fn _dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.to_dict(py)
    }

    /// None for the default configuration (the native functions' fast path), else
    /// the fields.
    fn _native(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        if self.config == NumericalConfig::default() {
            Ok(None)
        } else {
            self.to_dict(py).map(Some)
        }
    }
}
}

impl frozen::SerdeValue for PyNumericalConfig {
    type Value = NumericalConfig;
    fn value(&self) -> &NumericalConfig {
        &self.config
    }
    fn class_name(&self) -> &'static str {
        "NumericalConfig"
    }
}

/// A steady or instantaneous state of the contact (MODEL.md §4–§7, §10), reduced:
/// forces in units of 2F/π, lengths in units of a0. Its attributes are the fields
/// of the library's ``ContactState`` (``pe0``, ``abar``, ``zeta``,
/// ``friction_ratio``, ``dissipation_integral``, ``area_ratio``, ``lift``,
/// ``elastic_load``, ``front_radius_bar``, ``rear_radius_bar``, …), ``None`` where
/// the model does not compute a value — the columns of ``poroslide steady``.
#[pyclass(frozen, eq, module = "poroslide", name = "ContactState")]
pub struct PyContactState {
    pub state: ContactState,
}

frozen::value_identity!(PyContactState, state);

#[pymethods]
impl PyContactState {
    /// The fields under the CLI's CSV names.
    ///
    /// Returns
    /// -------
    /// dict
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.state)
    }

    /// The contact line sampled at ``n`` angles on [0°, 180°] (the SI's ellipse
    /// from ζ, MODEL.md §7; the free line, §10).
    ///
    /// Parameters
    /// ----------
    /// n : int, default 181
    ///     Angles, at least 2.
    ///
    /// Returns
    /// -------
    /// tuple of numpy.ndarray
    ///     The angles θ in degrees and the radius ρ̄(θ) in units of a.
    #[pyo3(signature = (n = 181))]
    fn contour<'py>(
        &self,
        py: Python<'py>,
        n: usize,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let (theta, rho) = self.state.contour(n);
        (PyArray1::from_vec(py, theta), PyArray1::from_vec(py, rho))
    }

    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        attribute(py, "ContactState", &object(py, &self.state)?, name)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let fields = object(py, &self.state)?;
        let shown: Map<String, Value> = ["pe0", "abar", "zeta", "friction_ratio"]
            .iter()
            .filter_map(|k| fields.get(*k).map(|v| (k.to_string(), v.clone())))
            .collect();
        Ok(format!("ContactState({}, …)", arguments(py, &shown)?))
    }
}

/// Several contact models fitted to the same data and ranked by information
/// criteria (``poroslide fit sliding|campaign --model si,approx,…``): the library's
/// model comparison.
///
/// ``preferred`` is the model of smallest AIC, ``points`` the data points, and
/// ``scores`` one dict per model in the order given: ``model``, ``estimates`` (the
/// fitted parameters with ``value``, ``stderr``, ``ci95_low``, ``ci95_high``),
/// ``chi_squared``, ``aic``, ``bic``, ``delta_aic``, ``akaike_weight``,
/// ``parameters`` and ``runs`` (the RMS residual per run and quantity).
/// ``to_dict()`` is ``--json``'s document.
#[pyclass(frozen, module = "poroslide", name = "ModelComparison")]
pub struct PyModelComparison {
    pub comparison: ModelComparison,
}

#[pymethods]
impl PyModelComparison {
    /// The model the data prefer (smallest AIC).
    #[getter]
    fn preferred(&self) -> String {
        self.comparison.preferred.clone()
    }

    /// Data points of all runs and quantities.
    #[getter]
    fn points(&self) -> usize {
        self.comparison.points
    }

    /// One dict per model, in the order the models were given.
    #[getter]
    fn scores(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.comparison.scores)
    }

    /// Each model's whole report (:class:`FitReport`: residuals, covariance, …,
    /// with its ``chi_squared``), in the order the models were given.
    #[getter]
    fn reports(&self, py: Python<'_>) -> PyResult<Vec<crate::reports::PyFitReport>> {
        self.comparison
            .reports
            .iter()
            .zip(&self.comparison.scores)
            .map(|(r, s)| crate::reports::PyFitReport::new(py, r.clone(), Some(s.chi_squared)))
            .collect()
    }

    /// The comparison as ``--json`` prints it.
    ///
    /// Returns
    /// -------
    /// dict
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        convert::serialized(py, &self.comparison)
    }

    /// One row per model: ``model``, ``chi_squared``, ``aic``, ``bic``,
    /// ``delta_aic``, ``akaike_weight``, ``parameters``; for each fitted parameter
    /// ``<key>``, ``<key>_ci95_low``, ``<key>_ci95_high``; for each run and quantity
    /// ``rms_<run>_<quantity>``. Needs pandas.
    ///
    /// Returns
    /// -------
    /// pandas.DataFrame
    fn to_pandas(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let pandas = py.import("pandas")?;
        let rows = PyList::empty(py);
        for score in &self.comparison.scores {
            let mut row = Map::new();
            for (k, v) in object(py, score)? {
                if !v.is_array() {
                    row.insert(k, v);
                }
            }
            for e in score.estimates.iter().filter(|e| e.fitted) {
                row.insert(e.key.clone(), Value::from(e.value));
                row.insert(format!("{}_ci95_low", e.key), Value::from(e.ci95_low));
                row.insert(format!("{}_ci95_high", e.key), Value::from(e.ci95_high));
            }
            for r in &score.runs {
                row.insert(
                    format!("rms_{}_{}", r.run, r.quantity),
                    Value::from(r.rms_residual),
                );
            }
            rows.append(convert::to_python(py, &Value::Object(row))?)?;
        }
        Ok(pandas.call_method1("DataFrame", (rows,))?.unbind())
    }

    fn __repr__(&self) -> String {
        let models: Vec<String> = self
            .comparison
            .scores
            .iter()
            .map(|s| format!("{} (ΔAIC {:.3})", s.model, s.delta_aic))
            .collect();
        format!(
            "ModelComparison(preferred={:?}, points={}, models=[{}])",
            self.comparison.preferred,
            self.comparison.points,
            models.join(", ")
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyModelSpec>()?;
    m.add_class::<CircularModelSpec>()?;
    m.add_class::<ApproximateModelSpec>()?;
    m.add_class::<SiModelSpec>()?;
    m.add_class::<FreeModelSpec>()?;
    m.add_class::<PyNumericalConfig>()?;
    m.add_class::<PyContactState>()?;
    m.add_class::<PyModelComparison>()?;
    Ok(())
}
