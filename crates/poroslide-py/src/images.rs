//! Contact images (MODEL.md §12): reading image stacks into numpy arrays.

use std::path::{Path, PathBuf};

use numpy::{PyArray1, PyArrayMethods};
use poroslide::images::stack::{Stack, StackError};
use pyo3::prelude::*;

use crate::convert::error;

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

/// Every frame of the stack at `path` (a multi-page TIFF, a folder or a glob of
/// TIFF/PNG files), as a `(frames, height, width)` float32 array of camera counts.
#[pyfunction]
fn read_stack<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let read = py.detach(|| -> Result<(usize, usize, usize, Vec<f32>), StackError> {
        let stack = Stack::open(&path)?;
        let mut counts = Vec::new();
        let (mut n, mut size) = (0, (0, 0));
        for frame in stack.frames() {
            let frame = frame?;
            size = (frame.height(), frame.width());
            counts.extend_from_slice(frame.counts());
            n += 1;
        }
        Ok((n, size.0, size.1, counts))
    });
    let (n, h, w, counts) = read.map_err(|e| stack_error(py, &e))?;
    let flat = PyArray1::from_vec(py, counts);
    Ok(flat.reshape([n, h, w])?.into_any())
}

/// Register the image functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_stack, m)?)?;
    Ok(())
}
