//! What the extension's frozen value classes (`Film`, `Contact`, `NumericalConfig`,
//! the model specs, `ContactState`, the reports) share: attributes, `repr`, `==`,
//! `hash` and pickling read from the library value's serde serialization, so that
//! every class follows its library type's field list.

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

/// A frozen class over one library value whose serde fields are its attributes:
/// what the methods of [`value_methods`] read.
pub trait SerdeValue {
    /// The library type.
    type Value: Serialize;
    /// The library value.
    fn value(&self) -> &Self::Value;
    /// The Python class name: of `repr` and errors, and whose `from_dict` unpickles.
    fn class_name(&self) -> &'static str;
    /// The fields that are attributes, in `repr`'s order (default: the serde form).
    fn fields(&self, py: Python<'_>) -> PyResult<Map<String, Value>> {
        object(py, self.value())
    }
}

/// `__getattr__` of a [`SerdeValue`]: its field `name`.
pub fn getattr<T: SerdeValue>(value: &T, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
    attribute(py, value.class_name(), &value.fields(py)?, name)
}

/// `__repr__` of a [`SerdeValue`]: `Class(field=value, …)`.
pub fn repr<T: SerdeValue>(value: &T, py: Python<'_>) -> PyResult<String> {
    let fields = arguments(py, &value.fields(py)?)?;
    Ok(format!("{}({fields})", value.class_name()))
}

/// `__reduce__` of a [`SerdeValue`]: its class's `from_dict` of the serde form.
pub fn reduce_value<'py, T: SerdeValue>(value: &T, py: Python<'py>) -> Reduced<'py> {
    reduce(
        py,
        value.class_name(),
        convert::serialized(py, value.value())?,
    )
}

/// The `#[pymethods]` block of a [`SerdeValue`] class: the methods given, then
/// `__getattr__`, `__repr__` and `__reduce__` from its serde form.
macro_rules! value_methods {
    (impl $class:ty { $($methods:tt)* }) => {
        #[pyo3::pymethods]
        impl $class {
            $($methods)*

            fn __getattr__(
                &self,
                py: pyo3::Python<'_>,
                name: &str,
            ) -> pyo3::PyResult<pyo3::Py<pyo3::PyAny>> {
                $crate::frozen::getattr(self, py, name)
            }

            fn __repr__(&self, py: pyo3::Python<'_>) -> pyo3::PyResult<String> {
                $crate::frozen::repr(self, py)
            }

            fn __reduce__<'py>(&self, py: pyo3::Python<'py>) -> $crate::frozen::Reduced<'py> {
                $crate::frozen::reduce_value(self, py)
            }
        }
    };
}
pub(crate) use value_methods;

/// What `__reduce__` returns.
pub type Reduced<'py> = PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)>;

/// `(poroslide.<class>.<method>, (argument,))`.
fn reduce_by<'py>(
    py: Python<'py>,
    class: &str,
    method: &str,
    argument: Bound<'py, PyAny>,
) -> Reduced<'py> {
    let rebuild = py.import("poroslide")?.getattr(class)?.getattr(method)?;
    Ok((rebuild, PyTuple::new(py, [argument])?))
}

/// `(poroslide.<class>.from_dict, (d,))`: pickling through the serde form.
pub fn reduce<'py>(py: Python<'py>, class: &str, d: Py<PyAny>) -> Reduced<'py> {
    reduce_by(py, class, "from_dict", d.into_bound(py))
}

/// `(poroslide.<class>._from_state, (json,))`: pickling a value that has no
/// `from_dict` through the JSON text of `state`.
pub fn reduce_state<'py, T: Serialize>(py: Python<'py>, class: &str, state: &T) -> Reduced<'py> {
    let text =
        serde_json::to_string(state).map_err(|e| invalid(py, format!("serialization: {e}")))?;
    let text = pyo3::types::PyString::new(py, &text).into_any();
    reduce_by(py, class, "_from_state", text)
}
