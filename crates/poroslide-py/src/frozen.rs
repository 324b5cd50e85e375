//! What the extension's frozen value classes (`Film`, `Contact`, `NumericalConfig`,
//! the model specs, `ContactState`) share: attributes, `repr`, `==`, `hash` and
//! pickling read from the library value's serde serialization, so that every
//! class follows its library type's field list.

use pyo3::prelude::*;
use pyo3::types::PyTuple;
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

/// A hash of the serialized value (equal values serialize alike).
pub fn hash<T: Serialize>(value: &T) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    serde_json::to_string(value)
        .unwrap_or_default()
        .hash(&mut h);
    h.finish()
}

/// `==` (pyo3's `eq` option) and, with `hash`, `hash()` (its `hash` option) of a
/// frozen class from the one field that holds its library value ([`hash`]).
macro_rules! value_identity {
    ($class:ty, $field:ident) => {
        impl PartialEq for $class {
            fn eq(&self, other: &Self) -> bool {
                self.$field == other.$field
            }
        }
    };
    ($class:ty, $field:ident, hash) => {
        $crate::frozen::value_identity!($class, $field);
        impl std::hash::Hash for $class {
            fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
                std::hash::Hash::hash(&$crate::frozen::hash(&self.$field), state);
            }
        }
    };
}
pub(crate) use value_identity;

/// What `__reduce__` returns.
pub type Reduced<'py> = PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)>;

/// `(poroslide.<class>.from_dict, (d,))`: pickling through the serde form.
pub fn reduce<'py>(py: Python<'py>, class: &str, d: Py<PyAny>) -> Reduced<'py> {
    let from_dict = py
        .import("poroslide")?
        .getattr(class)?
        .getattr("from_dict")?;
    Ok((from_dict, PyTuple::new(py, [d])?))
}
