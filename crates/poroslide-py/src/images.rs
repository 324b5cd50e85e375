//! Contact images (MODEL.md §12): reading image stacks into numpy arrays.

use std::path::{Path, PathBuf};

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray3};
use poroslide::images::measure::{MeasureConfig, Method, Roi, SlidingDirection};
use poroslide::images::optics::{Optics, OpticsSpec};
use poroslide::images::stack::{
    contour_rows, measure_stack, ContourRow, Correction, Stack, StackError,
};
use poroslide::images::Frame;
use pyo3::prelude::*;
use serde::Serialize;

use crate::convert::{error, invalid};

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

/// What `measure_contact` gives back, as JSON text (exact floats).
#[derive(Serialize)]
struct Measured<'a> {
    measurements: &'a [poroslide::images::measure::FrameMeasurement],
    contours: Vec<ContourRow>,
    warnings: Vec<String>,
}

/// Measure the contact in every frame (MODEL.md §12), as `poroslide images measure`
/// does: from the stack at `path`, or from `frames` (a `(n, h, w)` float32 array).
/// Optics is `(wavelength, bandwidth, INA, n_glass, n_gel, n_water, n_sphere)`; `roi`
/// `(x, y, w, h)`; `method` "model" or "threshold". Returns the report as JSON text.
#[pyfunction]
#[pyo3(signature = (path, frames, times, pixel_size_m, radius_m, thickness_m, sliding_direction_rad, roi, method, level, optics, dark, flat))]
#[allow(clippy::too_many_arguments)]
fn measure_contact(
    py: Python<'_>,
    path: Option<PathBuf>,
    frames: Option<PyReadonlyArray3<'_, f32>>,
    times: Vec<f64>,
    pixel_size_m: f64,
    radius_m: f64,
    thickness_m: f64,
    sliding_direction_rad: Option<f64>,
    roi: Option<(usize, usize, usize, usize)>,
    method: &str,
    level: f64,
    optics: (f64, f64, f64, f64, f64, f64, f64),
    dark: Option<PathBuf>,
    flat: Option<PathBuf>,
) -> PyResult<String> {
    let (wavelength_m, bandwidth_fwhm_m, illumination_na, n0, n1, n2, n3) = optics;
    let optics = Optics::new(OpticsSpec {
        wavelength_m,
        bandwidth_fwhm_m,
        illumination_na,
        substrate_index: n0,
        film_index: n1,
        water_index: n2,
        sphere_index: n3,
        film_thickness_m: thickness_m,
    })
    .map_err(|e| invalid(py, format!("optics: {e}")))?;
    let method = match method {
        "model" => Method::Model,
        "threshold" if level > 0.0 && level < 1.0 => Method::Threshold { level },
        "threshold" => {
            return Err(invalid(
                py,
                format!("level: expected 0 < level < 1, got {level}"),
            ))
        }
        other => {
            return Err(invalid(
                py,
                format!("method: expected 'model' or 'threshold', got '{other}'"),
            ))
        }
    };
    let config = MeasureConfig {
        pixel_size_m,
        probe_radius_m: radius_m,
        optics,
        sliding_direction: match sliding_direction_rad {
            Some(rad) => SlidingDirection::Angle { rad },
            None => SlidingDirection::Auto,
        },
        roi: roi.map(|(column, row, width, height)| Roi {
            column,
            row,
            width,
            height,
        }),
        method,
        ..MeasureConfig::default()
    };
    config
        .validate()
        .map_err(|e| invalid(py, format!("measurement options: {}", e.kind)))?;
    let correction =
        Correction::open(dark.as_deref(), flat.as_deref()).map_err(|e| stack_error(py, &e))?;
    let name = path.clone().unwrap_or_else(|| PathBuf::from("<array>"));
    let array = frames.as_ref().map(|a| a.as_array());
    let run = || -> Result<String, StackError> {
        let source: Box<dyn Iterator<Item = Result<Frame, StackError>> + '_> = match (&path, &array)
        {
            (Some(p), _) => Box::new(Stack::open(p)?.frames()),
            (None, Some(a)) => {
                let (n, h, w) = a.dim();
                Box::new((0..n).map(move |i| {
                    let counts: Vec<f32> = a
                        .index_axis(numpy::ndarray::Axis(0), i)
                        .iter()
                        .copied()
                        .collect();
                    Frame::new(w, h, counts).map_err(|e| StackError::Corrupt {
                        path: PathBuf::from("<array>"),
                        frame: i,
                        message: e.to_string(),
                    })
                }))
            }
            (None, None) => Box::new(std::iter::empty()),
        };
        let corrected = source.enumerate().map(|(i, f)| match &correction {
            Some(c) => c.apply(f?, &name, i),
            None => f,
        });
        let result = measure_stack(corrected, &times, &config, &|| {})?;
        let contours = contour_rows(&result.measurements);
        let warnings = result
            .failures
            .iter()
            .map(|e| format!("{}, {e} (its row is left empty)", name.display()))
            .collect();
        let text = serde_json::to_string(&Measured {
            measurements: &result.measurements,
            contours,
            warnings,
        })
        .map_err(|e| StackError::Corrupt {
            path: name.clone(),
            frame: 0,
            message: e.to_string(),
        })?;
        Ok(text)
    };
    run().map_err(|e| stack_error(py, &e))
}

/// The number of frames of the stack at `path`, counted without decoding pixels.
#[pyfunction]
fn stack_frame_count(py: Python<'_>, path: PathBuf) -> PyResult<usize> {
    py.detach(|| Stack::open(&path)?.frame_count())
        .map_err(|e| stack_error(py, &e))
}

/// Register the image functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_stack, m)?)?;
    m.add_function(wrap_pyfunction!(measure_contact, m)?)?;
    m.add_function(wrap_pyfunction!(stack_frame_count, m)?)?;
    Ok(())
}
