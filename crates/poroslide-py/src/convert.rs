//! Shared conversions: quantities with units, errors into the Python exception
//! hierarchy, serde values into Python objects, and running
//! long work with the GIL released and Ctrl-C honoured.

use std::path::Path;
use std::time::Duration;

use numpy::PyArray1;
use poroslide::images::stack::StackError;
use poroslide::schema::SchemaError;
use poroslide::{
    numerical::SolverError, units::QuantityKind, ContactSetup, DataError, Film, FitError,
    ModelError, NumericalConfig, ParameterError, ProtocolError,
};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};
use serde::Serialize;
use serde_json::Value;

/// An exception of class `poroslide.errors.<class>` with `message` and keyword
/// attributes (`pe0`, `abar`, `file`, `line`, `state`, …).
pub fn error(py: Python<'_>, class: &str, message: String, attrs: &[(&str, Py<PyAny>)]) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let cls = py.import("poroslide.errors")?.getattr(class)?;
        let kwargs = PyDict::new(py);
        for (k, v) in attrs {
            kwargs.set_item(*k, v)?;
        }
        Ok(PyErr::from_value(
            cls.call((message.clone(),), Some(&kwargs))?,
        ))
    };
    build().unwrap_or_else(|e| e)
}

/// The friction law of MODEL.md §11 from Python: `(c, τ_0, β, v_ref)`, each
/// optional (SI), or `None` for none at all.
pub type FrictionTuple = (Option<f64>, Option<f64>, Option<f64>, Option<f64>);

/// The law of a [`FrictionTuple`] (`None`: no friction option, outputs as before),
/// checked as the CLI checks it.
pub fn friction_law(
    py: Python<'_>,
    t: Option<FrictionTuple>,
) -> PyResult<Option<poroslide::InterfacialFriction>> {
    let Some((c, stress, slope, v_ref)) = t else {
        return Ok(None);
    };
    poroslide::InterfacialFriction::from_options(c, stress, slope, v_ref)
        .map_err(|e| invalid(py, e.to_string()))
}

/// Refuse a law with `τ_i < 0` at one of `velocities` (m/s), as the CLI does.
pub fn check_friction(
    py: Python<'_>,
    law: Option<&poroslide::InterfacialFriction>,
    velocities: &[f64],
) -> PyResult<()> {
    match law {
        Some(l) => l.check_velocities(velocities).map_err(|e| {
            invalid(
                py,
                format!("interfacial_stress / interfacial_log_slope / interfacial_reference_velocity: {e}"),
            )
        }),
        None => Ok(()),
    }
}

/// Invalid input (`poroslide.InvalidInputError`), naming the argument.
pub fn invalid(py: Python<'_>, message: impl Into<String>) -> PyErr {
    error(py, "InvalidInputError", message.into(), &[])
}

fn optional(py: Python<'_>, v: Option<f64>) -> Py<PyAny> {
    v.into_pyobject(py)
        .map(|b| b.unbind())
        .unwrap_or_else(|_| py.None())
}

fn float(py: Python<'_>, v: f64) -> Py<PyAny> {
    optional(py, Some(v))
}

fn text(py: Python<'_>, s: &str) -> Py<PyAny> {
    s.into_pyobject(py)
        .map(|b| b.into_any().unbind())
        .unwrap_or_else(|_| py.None())
}

/// A solver error as the matching Python exception.
pub fn solver_error(py: Python<'_>, e: &SolverError) -> PyErr {
    let message = e.to_string();
    match e {
        SolverError::NoAdmissibleShape { pe0, abar, .. } => error(
            py,
            "NoAdmissibleShapeError",
            message,
            &[("pe0", float(py, *pe0)), ("abar", optional(py, *abar))],
        ),
        SolverError::RootNotConverged { pe0, abar, what } => error(
            py,
            "ConvergenceError",
            message,
            &[
                (
                    "state",
                    state_dict(py, &[("pe0", Some(*pe0)), ("abar", *abar)], what),
                ),
                ("pe0", float(py, *pe0)),
                ("abar", optional(py, *abar)),
            ],
        ),
        SolverError::LeastSquaresFailed { zeta } => error(
            py,
            "ConvergenceError",
            message,
            &[("state", state_dict(py, &[("zeta", Some(*zeta))], "series"))],
        ),
        _ => invalid(py, message),
    }
}

fn state_dict(py: Python<'_>, values: &[(&str, Option<f64>)], what: &str) -> Py<PyAny> {
    let d = PyDict::new(py);
    for (k, v) in values {
        let _ = d.set_item(*k, optional(py, *v));
    }
    let _ = d.set_item("what", what);
    d.into_any().unbind()
}

/// A model error as the matching Python exception.
pub fn model_error(py: Python<'_>, e: &ModelError) -> PyErr {
    match e {
        ModelError::Numerical(s) => solver_error(py, s),
        ModelError::Integration { pe0, abar, reason } => error(
            py,
            "ConvergenceError",
            e.to_string(),
            &[
                (
                    "state",
                    state_dict(py, &[("pe0", Some(*pe0)), ("abar", Some(*abar))], reason),
                ),
                ("pe0", float(py, *pe0)),
                ("abar", float(py, *abar)),
            ],
        ),
        _ => invalid(py, e.to_string()),
    }
}

/// A parameter error (always invalid input).
pub fn parameter_error(py: Python<'_>, e: &ParameterError) -> PyErr {
    invalid(py, e.to_string())
}

/// A message of serde_json without its position: the JSON is the one Python wrote
/// from the file's TOML, whose line and column say nothing about the file.
pub fn json_message(e: &serde_json::Error) -> String {
    let text = e.to_string();
    let position = format!(" at line {} column {}", e.line(), e.column());
    text.strip_suffix(&position).unwrap_or(&text).to_string()
}

/// A stack error as `poroslide.DataFileError` with `file` and `frame` (0-based, or
/// None) attributes.
pub fn stack_error(py: Python<'_>, e: &StackError) -> PyErr {
    let (file, frame): (Option<&Path>, Option<usize>) = match e {
        StackError::Corrupt { path, frame, .. }
        | StackError::Unsupported { path, frame, .. }
        | StackError::TooLarge { path, frame, .. }
        | StackError::SizeMismatch { path, frame, .. }
        | StackError::Encode { path, frame, .. } => (Some(path), Some(*frame)),
        StackError::Missing { path }
        | StackError::Io { path, .. }
        | StackError::Empty { path }
        | StackError::NotAnImage { path }
        | StackError::FlatNotAboveDark { path, .. }
        | StackError::FrameTimesCount { path, .. }
        | StackError::NothingMeasured { path, .. }
        | StackError::NothingToWrite { path } => (Some(path), None),
        _ => (None, None),
    };
    let file = file
        .and_then(|f| f.display().to_string().into_pyobject(py).ok())
        .map_or_else(|| py.None(), |b| b.into_any().unbind());
    let frame = frame
        .and_then(|f| f.into_pyobject(py).ok())
        .map_or_else(|| py.None(), |b| b.into_any().unbind());
    let line = py.None();
    error(
        py,
        "DataFileError",
        e.to_string(),
        &[("file", file), ("frame", frame), ("line", line)],
    )
}

/// An experiment file that the library's schema refuses, as an `InvalidInputError`
/// naming `file` and where in it (the key path, as the dict's keys: the line is
/// unknown once the TOML is a dict); the library's own errors as their classes.
pub fn schema_error(py: Python<'_>, file: &str, e: SchemaError) -> PyErr {
    match e {
        SchemaError::Invalid { at, message } if at.is_root() => {
            invalid(py, format!("{file}: {message}"))
        }
        SchemaError::Invalid { at, message } => invalid(py, format!("{file}: {at}: {message}")),
        SchemaError::Parameter(e) => parameter_error(py, &e),
        SchemaError::Data(e) => data_error(py, &e),
        SchemaError::Stack(e) => stack_error(py, &e),
    }
}

/// A protocol error: the model's own failure where there is one, else invalid input.
pub fn protocol_error(py: Python<'_>, e: &ProtocolError) -> PyErr {
    match std::error::Error::source(e).and_then(|s| s.downcast_ref::<ModelError>()) {
        Some(m) => with_context(py, model_error(py, m), e.to_string()),
        None => invalid(py, e.to_string()),
    }
}

/// The same exception with the message of the enclosing error (which names the
/// segment and time).
fn with_context(py: Python<'_>, err: PyErr, message: String) -> PyErr {
    let _ = err.value(py).setattr("args", (message,));
    err
}

/// A data-file error (`poroslide.DataFileError` with `file` and, where known, `line`).
pub fn data_error(py: Python<'_>, e: &DataError) -> PyErr {
    let (file, line) = match e {
        DataError::Malformed { file, line, .. }
        | DataError::NotNumber { file, line, .. }
        | DataError::NotFinite { file, line, .. }
        | DataError::NotIncreasing { file, line, .. }
        | DataError::OutOfRange { file, line, .. } => (Some(file.as_str()), Some(*line)),
        DataError::Missing { file }
        | DataError::Io { file, .. }
        | DataError::Empty { file }
        | DataError::MissingColumn { file, .. }
        | DataError::BadUnit { file, .. }
        | DataError::TooFewPoints { file, .. } => (Some(file.as_str()), None),
    };
    let line = match line {
        Some(l) => l
            .into_pyobject(py)
            .map(|b| b.into_any().unbind())
            .unwrap_or_else(|_| py.None()),
        None => py.None(),
    };
    error(
        py,
        "DataFileError",
        e.to_string(),
        &[
            (
                "file",
                file.map(|f| text(py, f)).unwrap_or_else(|| py.None()),
            ),
            ("line", line),
        ],
    )
}

/// A fit error as the matching Python exception.
pub fn fit_error(py: Python<'_>, e: &FitError) -> PyErr {
    match e {
        FitError::Data(d) => data_error(py, d),
        FitError::Parameter(p) => parameter_error(py, p),
        FitError::NotConverged { state, .. } | FitError::BadStart { state } => error(
            py,
            "ConvergenceError",
            e.to_string(),
            &[("state", text(py, state))],
        ),
        FitError::NotIdentifiable { state, .. } => error(
            py,
            "NotIdentifiableError",
            e.to_string(),
            &[("state", text(py, state))],
        ),
        FitError::Model { state, .. } => error(
            py,
            "ConvergenceError",
            e.to_string(),
            &[("state", text(py, state))],
        ),
        // reached only if the token was triggered without a signal (the signal's own
        // exception is raised first by `interruptible`)
        FitError::Interrupted => pyo3::exceptions::PyKeyboardInterrupt::new_err(e.to_string()),
        _ => invalid(py, e.to_string()),
    }
}

/// The kind of a quantity by its Python name.
fn kind(name: &str) -> Option<QuantityKind> {
    Some(match name {
        "length" => QuantityKind::Length,
        "velocity" => QuantityKind::Velocity,
        "force" => QuantityKind::Force,
        "pressure" => QuantityKind::Pressure,
        "time" => QuantityKind::Time,
        "mobility" => QuantityKind::Mobility,
        "permeability" => QuantityKind::Permeability,
        "viscosity" => QuantityKind::Viscosity,
        "dimensionless" => QuantityKind::Dimensionless,
        _ => return None,
    })
}

/// `quantity(value, kind, name, sign)`: an SI float from a float or a string with a
/// unit (the CLI's parser), checked finite and, with `sign` = "positive" or
/// "non-negative", of that sign. The error names the argument `name`.
#[pyfunction]
#[pyo3(signature = (value, kind_name, name, sign = "positive"))]
pub fn quantity(
    py: Python<'_>,
    value: &Bound<'_, PyAny>,
    kind_name: &str,
    name: &str,
    sign: &str,
) -> PyResult<f64> {
    let k = kind(kind_name)
        .ok_or_else(|| invalid(py, format!("unknown quantity kind '{kind_name}'")))?;
    let v = if value.is_instance_of::<PyBool>() {
        return Err(invalid(
            py,
            format!("{name}: expected {}, got a bool", k.describe()),
        ));
    } else if let Ok(s) = value.extract::<String>() {
        poroslide::parse_quantity(&s, k).map_err(|e| invalid(py, format!("{name}: {e}")))?
    } else if let Ok(x) = value.extract::<f64>() {
        if !x.is_finite() {
            return Err(invalid(
                py,
                format!(
                    "{name}: {x} is not a finite number; expected {}",
                    k.describe()
                ),
            ));
        }
        x
    } else {
        let t = value
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_else(|_| "?".into());
        return Err(invalid(
            py,
            format!(
                "{name}: expected {} (a float in SI units or a string such as '25.9mm'), got {t}",
                k.describe()
            ),
        ));
    };
    match sign {
        "positive" if v <= 0.0 => Err(invalid(py, format!("{name}: must be positive, got {v}"))),
        "non-negative" if v < 0.0 => Err(invalid(
            py,
            format!("{name}: must be non-negative, got {v}"),
        )),
        "positive" | "non-negative" | "any" => Ok(v),
        _ => Err(invalid(py, format!("unknown sign rule '{sign}'"))),
    }
}

/// The contact setup from SI floats, validated by the library.
pub fn setup(
    py: Python<'_>,
    thickness_m: f64,
    modulus_pa: f64,
    mobility: f64,
    radius_m: f64,
    load_n: f64,
) -> PyResult<ContactSetup> {
    let film = Film::new(thickness_m, modulus_pa, mobility).map_err(|e| parameter_error(py, &e))?;
    ContactSetup::new(film, radius_m, load_n).map_err(|e| parameter_error(py, &e))
}

/// `NumericalConfig` from a dict of its fields (unknown keys refused by serde).
pub fn config_from_dict(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<NumericalConfig> {
    let json = py
        .import("json")?
        .call_method1("dumps", (d,))?
        .extract::<String>()?;
    let mut de = serde_json::Deserializer::from_str(&json);
    let c: NumericalConfig = serde::Deserialize::deserialize(&mut de)
        .map_err(|e| invalid(py, format!("config: {e}")))?;
    c.validate().map_err(|e| solver_error(py, &e))?;
    Ok(c)
}

/// A serde value as a Python object (numbers as floats or ints, maps as dicts).
pub fn to_python(py: Python<'_>, v: &Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        Value::Null => py.None(),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any().unbind(),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) if !n.is_f64() => u.into_pyobject(py)?.into_any().unbind(),
            (_, Some(i)) if !n.is_f64() => i.into_pyobject(py)?.into_any().unbind(),
            _ => n
                .as_f64()
                .unwrap_or(f64::NAN)
                .into_pyobject(py)?
                .into_any()
                .unbind(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any().unbind(),
        Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(to_python(py, x)?)?;
            }
            l.into_any().unbind()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, to_python(py, x)?)?;
            }
            d.into_any().unbind()
        }
    })
}

/// A serializable value as a Python dict (or list, …) with the CLI's JSON keys.
pub fn serialized<T: Serialize>(py: Python<'_>, value: &T) -> PyResult<Py<PyAny>> {
    let v = serde_json::to_value(value).map_err(|e| invalid(py, format!("serialization: {e}")))?;
    to_python(py, &v)
}

/// The keys of a serialized struct in its serde order (the order of its fields, the
/// CLI's CSV header): `serde_json::Value` sorts them, its text does not.
pub fn serde_order<T: Serialize>(value: &T) -> Result<Vec<String>, serde_json::Error> {
    use serde::de::{Deserializer, IgnoredAny, MapAccess, Visitor};
    struct Keys(Vec<String>);
    impl<'de> serde::Deserialize<'de> for Keys {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            struct Collect;
            impl<'de> Visitor<'de> for Collect {
                type Value = Keys;
                fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                    f.write_str("a struct")
                }
                fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Keys, A::Error> {
                    let mut keys = Vec::new();
                    while let Some(k) = map.next_key::<String>()? {
                        map.next_value::<IgnoredAny>()?;
                        keys.push(k);
                    }
                    Ok(Keys(keys))
                }
            }
            d.deserialize_map(Collect)
        }
    }
    Ok(serde_json::from_str::<Keys>(&serde_json::to_string(value)?)?.0)
}

/// A serializable struct as a Python dict in its serde order (the CLI JSON's key
/// order; a `serde_json::Value` would sort the keys).
pub fn ordered<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyDict>> {
    let error = |e: serde_json::Error| invalid(py, format!("serialization: {e}"));
    let v = serde_json::to_value(value).map_err(error)?;
    let d = PyDict::new(py);
    for k in serde_order(value).map_err(error)? {
        d.set_item(&k, to_python(py, v.get(&k).unwrap_or(&Value::Null))?)?;
    }
    Ok(d)
}

/// One column of cells: a numpy float array where every cell is a number, a numpy
/// bool array where every cell is a bool (unless `list`), else a list with None
/// where a value is absent (never NaN).
fn column(py: Python<'_>, cells: &[&Value], list: bool) -> PyResult<Py<PyAny>> {
    if !list && cells.iter().all(|c| c.is_number()) {
        let col: Vec<f64> = cells.iter().filter_map(|c| c.as_f64()).collect();
        return Ok(PyArray1::from_vec(py, col).into_any().unbind());
    }
    if !list && cells.iter().all(|c| c.is_boolean()) {
        let col: Vec<bool> = cells.iter().filter_map(|c| c.as_bool()).collect();
        return Ok(PyArray1::from_vec(py, col).into_any().unbind());
    }
    let l = PyList::empty(py);
    for c in cells {
        l.append(to_python(py, c)?)?;
    }
    Ok(l.into_any().unbind())
}

/// Rows as a dict of columns: `keys` in their order, then any key of a row in the
/// order first seen (optional fields may be absent from the first rows); a key of
/// `lists` is always a list (see [`column`]).
fn tabulate(
    py: Python<'_>,
    values: &[Value],
    mut keys: Vec<String>,
    lists: &[String],
) -> PyResult<Py<PyDict>> {
    for r in values {
        if let Value::Object(m) = r {
            for k in m.keys() {
                if !keys.contains(k) {
                    keys.push(k.clone());
                }
            }
        }
    }
    let d = PyDict::new(py);
    for key in keys {
        let cells: Vec<&Value> = values
            .iter()
            .map(|r| r.get(&key).unwrap_or(&Value::Null))
            .collect();
        d.set_item(&key, column(py, &cells, lists.contains(&key))?)?;
    }
    Ok(d.unbind())
}

/// The serde value of each row.
fn values<T: Serialize>(rows: &[T]) -> Result<Vec<Value>, serde_json::Error> {
    rows.iter().map(serde_json::to_value).collect()
}

/// Rows of a serializable struct as columns: a dict from each field name (the CLI's
/// CSV header, in its order) to a numpy float array, a numpy bool array, or a list
/// (text, or values absent from some rows).
pub fn columns<T: Serialize>(py: Python<'_>, rows: &[T]) -> PyResult<Py<PyDict>> {
    let error = |e: serde_json::Error| invalid(py, format!("serialization: {e}"));
    let values = values(rows).map_err(error)?;
    let first = match rows.first() {
        Some(r) => serde_order(r).map_err(error)?,
        None => Vec::new(),
    };
    tabulate(py, &values, first, &[])
}

/// Rows of a row type as columns with a fixed layout, whatever the data: every
/// field of `T::default()` in its serde order (also for no rows), and a field that
/// the default leaves `None` (an optional value) always a list with None where the
/// value is absent, never an array.
pub fn table<T: Serialize + Default>(py: Python<'_>, rows: &[T]) -> PyResult<Py<PyDict>> {
    let error = |e: serde_json::Error| invalid(py, format!("serialization: {e}"));
    let values = values(rows).map_err(error)?;
    let empty = T::default();
    let keys = serde_order(&empty).map_err(error)?;
    let defaults = serde_json::to_value(&empty).map_err(error)?;
    let lists: Vec<String> = keys
        .iter()
        .filter(|k| defaults.get(k.as_str()).is_some_and(Value::is_null))
        .cloned()
        .collect();
    tabulate(py, &values, keys, &lists)
}

/// The flag set by Ctrl-C and polled by long work: the library's cancellation
/// token, so that it can be handed to the fits (`CampaignOptions::interrupt`).
pub use poroslide::Interrupt;

/// Run `work` on a worker thread with the GIL released; every 50 ms the calling
/// thread checks for signals (Ctrl-C), and on one sets the interrupt flag that
/// `work` polls, waits for it to return, and raises the signal's exception.
pub fn interruptible<R: Send>(
    py: Python<'_>,
    work: impl FnOnce(&Interrupt) -> R + Send,
) -> PyResult<R> {
    let interrupt = Interrupt::default();
    let flag = interrupt.clone();
    py.detach(move || {
        std::thread::scope(|s| {
            let (tx, rx) = std::sync::mpsc::channel();
            let worker = s.spawn(move || {
                let r = work(&flag);
                let _ = tx.send(());
                r
            });
            let mut pending: Option<PyErr> = None;
            loop {
                match rx.recv_timeout(Duration::from_millis(50)) {
                    Ok(()) | Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                        if pending.is_none() {
                            if let Err(e) = Python::attach(|py| py.check_signals()) {
                                interrupt.trigger();
                                pending = Some(e);
                            }
                        }
                    }
                }
            }
            let result = worker.join();
            match (pending, result) {
                (Some(e), _) => Err(e),
                (None, Ok(r)) => Ok(r),
                (None, Err(_)) => Err(Python::attach(|py| {
                    invalid(
                        py,
                        "internal error: a worker thread panicked (please report)",
                    )
                })),
            }
        })
    })
}

/// A sweep of `len` independent solves: small ones directly with the GIL released
/// (a worker thread costs ~30 µs), larger ones through [`interruptible`], so that
/// Ctrl-C stops them within ~50 ms and one solve. `work` must be the library's
/// `*_with` sweep polling the interrupt: untriggered it gives the plain sweep's
/// results bit for bit (tested).
pub fn sweep<R: Send>(
    py: Python<'_>,
    len: usize,
    work: impl FnOnce(&Interrupt) -> R + Send,
) -> PyResult<R> {
    if len <= 32 {
        let interrupt = Interrupt::default();
        return Ok(py.detach(|| work(&interrupt)));
    }
    interruptible(py, work)
}
