//! `poroslide._native`: the Rust side of the Python package `poroslide`.
//!
//! Each function takes SI floats (the pure-Python layer in `python/poroslide` turns
//! strings with units, numpy arrays and option objects into them) and returns plain
//! Python data — floats, dicts, numpy arrays — that the Python layer wraps in result
//! objects. Dictionary keys are the CLI's JSON/CSV names: both come from the same
//! serde serializations of the library's report structs.
//!
//! Long work runs with the GIL released, in chunks or on a worker thread that is
//! stopped at the next Ctrl-C ([`convert::interruptible`]). Errors are raised as the
//! exception classes of `poroslide.errors`, never as panics.

use pyo3::prelude::*;

mod convert;
mod fits;
mod frozen;
mod images;
mod models;
mod setup;
mod simulate;
mod steady;

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // the CLI's `--version`: the package version and the model specification's
    m.add("__version__", poroslide::schema::version())?;
    m.add("MODEL_SPEC_VERSION", poroslide::schema::MODEL_SPEC_VERSION)?;
    setup::register(m)?;
    models::register(m)?;
    fits::register(m)?;
    steady::register(m)?;
    simulate::register(m)?;
    images::register(m)?;
    Ok(())
}
