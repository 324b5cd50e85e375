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

/// The allocator of the extension's Rust allocations: a streamed image stack's megabyte
/// frames stay with it instead of going back to the kernel every frame. (The CLI gets
/// the same from glibc's malloc by setting its parameters, a process-wide setting that
/// an extension leaves to its host.)
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

mod convert;
mod fits;
mod frozen;
mod images;
mod models;
mod protocol_report;
mod reports;
mod setup;
mod simulate;
mod spec;
mod steady;

/// The supported ranges of [`poroslide::limits`], the CLI's and the files': `name ->
/// (min, max, zero accepted)` for quantities (SI), `name -> (min, max)` for whole
/// numbers.
fn limits(py: Python<'_>) -> PyResult<Bound<'_, pyo3::types::PyDict>> {
    let d = pyo3::types::PyDict::new(py);
    for l in poroslide::limits::QUANTITIES {
        d.set_item(l.name, (l.min, l.max, l.zero))?;
    }
    for l in poroslide::limits::COUNTS {
        d.set_item(l.name, (l.min, l.max))?;
    }
    Ok(d)
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // the CLI's `--version`: the package version and the model specification's
    m.add("__version__", poroslide::schema::version())?;
    m.add("MODEL_SPEC_VERSION", poroslide::schema::MODEL_SPEC_VERSION)?;
    m.add("LIMITS", limits(m.py())?)?;
    setup::register(m)?;
    models::register(m)?;
    fits::register(m)?;
    reports::register(m)?;
    protocol_report::register(m)?;
    steady::register(m)?;
    simulate::register(m)?;
    images::register(m)?;
    Ok(())
}
