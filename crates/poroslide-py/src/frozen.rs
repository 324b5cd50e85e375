//! What the extension's frozen value classes (`Film`, `Contact`, `NumericalConfig`,
//! the model specs, `ContactState`) share: attributes, `repr`, `==`, `hash` and
//! pickling read from the library value's serde serialization, so that every
//! class follows its library type's field list.

use pyo3::basic::CompareOp;
use pyo3::prelude::*;
use pyo3::pyclass::boolean_struct::True;
use pyo3::types::PyTuple;
use pyo3::PyClass;
use serde::Serialize;
use serde_json::{Map, Value};

use crate::convert::{self, invalid};

/// The serde value of `value` as a JSON object.
pub fn object<T: Serialize>(py: Python<'_>, value: &T) -> PyResult<Map<String, Value>> {
    match serde_json::to_value(value) {
        Ok(Value::Object(m)) => Ok(m),
        Ok(other) => Err(invalid(py, format!("internal: {other} is not an object"))),
        Err(e) => Err(invalid(py, format!("serialization: {e}"))),
    }
}

/// `name=value` pairs of a JSON object, the values as Python would print them.
pub fn arguments(py: Python<'_>, fields: &Map<String, Value>) -> PyResult<String> {
    let mut parts = Vec::with_capacity(fields.len());
    for (k, v) in fields {
        let value = convert::to_python(py, v)?;
        parts.push(format!("{k}={}", value.bind(py).repr()?));
    }
    Ok(parts.join(", "))
}

/// The attribute `name` of a serialized value, or `AttributeError`.
pub fn attribute(
    py: Python<'_>,
    class: &str,
    fields: &Map<String, Value>,
    name: &str,
) -> PyResult<Py<PyAny>> {
    match fields.get(name) {
        Some(v) => convert::to_python(py, v),
        None => Err(pyo3::exceptions::PyAttributeError::new_err(format!(
            "'{class}' has no attribute '{name}'"
        ))),
    }
}

/// `==` and `!=` of frozen values: `mine` against the value `field` reads from
/// `other` when it is a `C`, else `NotImplemented` (Python then tries the other
/// side's comparison); no ordering.
pub fn compare<C, T>(
    other: &Bound<'_, PyAny>,
    op: CompareOp,
    mine: &T,
    field: fn(&C) -> &T,
) -> PyResult<Py<PyAny>>
where
    C: PyClass<Frozen = True> + Sync,
    T: PartialEq,
{
    let py = other.py();
    let equal = other.cast::<C>().ok().map(|o| field(o.get()) == mine);
    let answer = match (op, equal) {
        (CompareOp::Eq, Some(e)) => e,
        (CompareOp::Ne, Some(e)) => !e,
        _ => return Ok(py.NotImplemented()),
    };
    Ok(answer.into_pyobject(py)?.to_owned().into_any().unbind())
}

/// A hash of the serialized value (equal values serialize alike).
pub fn hash<T: Serialize>(value: &T) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    serde_json::to_string(value)
        .unwrap_or_default()
        .hash(&mut h);
    h.finish()
}

/// `(poroslide.<class>.from_dict, (d,))`: pickling through the serde form.
pub fn reduce<'py>(
    py: Python<'py>,
    class: &str,
    d: Py<PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
    let from_dict = py
        .import("poroslide")?
        .getattr(class)?
        .getattr("from_dict")?;
    Ok((from_dict, PyTuple::new(py, [d])?))
}
