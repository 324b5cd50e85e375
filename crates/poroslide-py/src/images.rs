//! Contact images (MODEL.md §12): reading image stacks into numpy arrays.

use std::path::PathBuf;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray3};
use poroslide::images::measure::{MeasureConfig, Method, SlidingDirection};
use poroslide::images::optics::{Optics, OpticsSpec};
use poroslide::images::simulated::{LineModel, SimulationError, SynthRun};
use poroslide::images::stack::{
    contour_rows, measure_stack, ContourRow, Correction, Stack, StackError,
};
use poroslide::images::synth::{contacts_from_series, render_stack, Camera, SynthConfig};
use poroslide::images::Frame;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;

use crate::convert::{invalid, stack_error};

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

/// The optics options under their names in `poroslide images measure|synth`
/// (`--wavelength`, `--n-gel`, …) and a campaign's `[run.stack.optics]`: each with
/// its field of the library's `OpticsSpec`, its kind and sign rule.
fn optics_options(
    spec: &mut OpticsSpec,
) -> [(&'static str, &mut f64, &'static str, &'static str); 7] {
    [
        ("wavelength", &mut spec.wavelength_m, "length", "positive"),
        (
            "bandwidth",
            &mut spec.bandwidth_fwhm_m,
            "length",
            "non-negative",
        ),
        (
            "illumination_na",
            &mut spec.illumination_na,
            "dimensionless",
            "any",
        ),
        ("n_glass", &mut spec.substrate_index, "dimensionless", "any"),
        ("n_gel", &mut spec.film_index, "dimensionless", "any"),
        ("n_water", &mut spec.water_index, "dimensionless", "any"),
        ("n_sphere", &mut spec.sphere_index, "dimensionless", "any"),
    ]
}

/// The library's default optics (`OpticsSpec::default()`, MODEL.md §12) under the
/// option names of [`optics_options`], in SI: what `measure_contact` and
/// `synth_images` use for an optics option not given.
#[pyfunction]
fn optics_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let mut spec = OpticsSpec::default();
    let d = PyDict::new(py);
    for (name, value, _, _) in optics_options(&mut spec) {
        d.set_item(name, *value)?;
    }
    Ok(d)
}

/// The optics of the options in `given` (floats or strings with units, by the names
/// of [`optics_options`]; the library's default for the others) with the film
/// thickness, validated by the library. An unknown name is refused.
fn optics_of(
    py: Python<'_>,
    given: Option<&Bound<'_, PyDict>>,
    thickness_m: f64,
) -> PyResult<Optics> {
    let mut spec = OpticsSpec {
        film_thickness_m: thickness_m,
        ..OpticsSpec::default()
    };
    let mut options = optics_options(&mut spec);
    for (key, value) in given.into_iter().flat_map(|d| d.iter()) {
        let key: String = key.extract()?;
        let Some((name, field, kind, sign)) = options.iter_mut().find(|o| o.0 == key) else {
            let names: Vec<&str> = options.iter().map(|o| o.0).collect();
            return Err(invalid(
                py,
                format!(
                    "unknown option '{key}': the optics options are {}",
                    names.join(", ")
                ),
            ));
        };
        **field = crate::convert::quantity(py, &value, kind, name, sign)?;
    }
    Optics::new(spec).map_err(|e| invalid(py, format!("optics: {e}")))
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
/// `optics` holds the optics options given ([`optics_options`]); `roi`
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
    optics: Option<&Bound<'_, PyDict>>,
    dark: Option<PathBuf>,
    flat: Option<PathBuf>,
) -> PyResult<String> {
    let optics = optics_of(py, optics, thickness_m)?;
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
    let sliding_direction = match sliding_direction_rad {
        Some(rad) => SlidingDirection::Angle { rad },
        None => SlidingDirection::Auto,
    };
    let roi = roi.map(|(x, y, w, h)| [x, y, w, h]);
    let config = MeasureConfig::from_options(
        pixel_size_m,
        radius_m,
        optics,
        sliding_direction,
        roi,
        method,
    )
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

/// `(psf_sigma_px, background_counts, dark_offset_counts, read_noise_counts,
/// gain_counts_per_electron, illumination_gradient, dust_specks)`.
type CameraTuple = (f64, f64, f64, f64, f64, f64, usize);

/// The run of a synthetic stack: an indentation without `velocity`, else sliding
/// after `static_time` or from `initial_radius`, with the SI or free line (`model`).
fn synth_run(
    py: Python<'_>,
    duration_s: f64,
    velocity: Option<f64>,
    static_time: Option<f64>,
    initial_radius: Option<f64>,
    model: &str,
    config: Option<&Bound<'_, PyDict>>,
) -> PyResult<SynthRun> {
    let Some(velocity_m_per_s) = velocity else {
        if static_time.is_some() || initial_radius.is_some() || model != "si" {
            return Err(invalid(
                py,
                "static_time, initial_radius, model: only with velocity (an indentation has none)",
            ));
        }
        return Ok(SynthRun::Indentation { duration_s });
    };
    let start = crate::simulate::slide_start(py, static_time, initial_radius)?;
    let line = match model {
        "si" => LineModel::Si(match config {
            None => poroslide::NumericalConfig::default(),
            Some(d) => crate::convert::config_from_dict(py, d)?,
        }),
        "free" => LineModel::Free(crate::spec::free_config(py, config)?),
        other => {
            return Err(invalid(
                py,
                format!("model: expected 'si' or 'free', got '{other}'"),
            ))
        }
    };
    Ok(SynthRun::Sliding {
        velocity_m_per_s,
        start,
        duration_s,
        line,
    })
}

/// A synthetic stack (MODEL.md §12), as `poroslide images synth` renders it, to the
/// same bits: the run of [`synth_run`] on the setup, `frames` frames of
/// `width × height` px seen through `optics` and the camera, the apex at `apex`
/// (default the frame's centre). Returns `(frames (n, h, w) float32, truth columns,
/// warnings)`.
#[pyfunction]
#[pyo3(signature = (setup_si, duration, frames, velocity, static_time, initial_radius, model, config, pixel_size_m, width, height, apex, sliding_direction_rad, camera, seed, optics))]
#[allow(clippy::too_many_arguments)]
fn synth_images<'py>(
    py: Python<'py>,
    setup_si: (f64, f64, f64, f64, f64),
    duration: f64,
    frames: usize,
    velocity: Option<f64>,
    static_time: Option<f64>,
    initial_radius: Option<f64>,
    model: &str,
    config: Option<&Bound<'py, PyDict>>,
    pixel_size_m: f64,
    width: usize,
    height: usize,
    apex: Option<(f64, f64)>,
    sliding_direction_rad: f64,
    camera: CameraTuple,
    seed: u64,
    optics: Option<&Bound<'py, PyDict>>,
) -> PyResult<(Bound<'py, PyAny>, Py<PyDict>, Vec<String>)> {
    let (thickness_m, modulus_pa, mobility, radius_m, load_n) = setup_si;
    let setup = crate::convert::setup(py, thickness_m, modulus_pa, mobility, radius_m, load_n)?;
    if !(2..=100_000).contains(&frames) {
        return Err(invalid(
            py,
            format!("frames: expected 2 to 100000 frames, got {frames}"),
        ));
    }
    if !((16..=8192).contains(&width) && (16..=8192).contains(&height)) {
        return Err(invalid(
            py,
            format!("frame_size: frame sides must be 16 to 8192 pixels, got {width} x {height}"),
        ));
    }
    let run = synth_run(
        py,
        duration,
        velocity,
        static_time,
        initial_radius,
        model,
        config,
    )?;
    let (psf, background, dark, read_noise, gain, gradient, dust) = camera;
    let config = SynthConfig {
        width,
        height,
        pixel_size_m,
        probe_radius_m: radius_m,
        optics: optics_of(py, optics, thickness_m)?,
        camera: Camera {
            psf_sigma_px: psf,
            background_counts: background,
            dark_offset_counts: dark,
            gain_counts_per_electron: gain,
            read_noise_counts: read_noise,
            illumination_gradient: gradient,
            dust_specks: dust,
            ..Camera::default()
        },
        seed,
    };
    config.validate().map_err(|e| invalid(py, e.to_string()))?;
    let (x0, y0) = apex.unwrap_or(((width as f64 - 1.0) / 2.0, (height as f64 - 1.0) / 2.0));
    let record = crate::convert::interruptible(py, |_| run.simulate(&setup, frames))?
        .map_err(|e| simulation_error(py, &e))?;
    let contacts = contacts_from_series(record.points, x0, y0, sliding_direction_rad);
    let rendered = py
        .detach(|| render_stack(&contacts, &config))
        .map_err(|e| invalid(py, e.to_string()))?;
    let n = rendered.len();
    let mut counts = Vec::with_capacity(n * width * height);
    let mut truth = Vec::with_capacity(n);
    for (frame, t) in rendered {
        counts.extend_from_slice(frame.counts());
        truth.push(t);
    }
    let array = PyArray1::from_vec(py, counts).reshape([n, height, width])?;
    let columns = crate::convert::columns(py, &truth)?;
    Ok((array.into_any(), columns, record.warnings))
}

/// A simulation failure as the matching Python exception.
fn simulation_error(py: Python<'_>, e: &SimulationError) -> PyErr {
    match e {
        SimulationError::Protocol(p) => crate::convert::protocol_error(py, p),
        SimulationError::Model(m) => crate::convert::model_error(py, m),
        other => invalid(py, other.to_string()),
    }
}

/// Register the image functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_stack, m)?)?;
    m.add_function(wrap_pyfunction!(optics_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(measure_contact, m)?)?;
    m.add_function(wrap_pyfunction!(stack_frame_count, m)?)?;
    m.add_function(wrap_pyfunction!(synth_images, m)?)?;
    Ok(())
}
