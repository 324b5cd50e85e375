//! Fits of measured curves (MODEL.md §5–§8) and synthetic data (`poroslide fit …`,
//! `poroslide synth …`): data series in, the library's `FitReport` out as a
//! `poroslide.FitReport` ([`crate::reports`]).
//!
//! The model fits (sliding, campaign) run on a worker thread with the GIL released
//! and stop at Ctrl-C through the library's `Interrupt` token; the closed-form fits
//! release the GIL too.

use std::path::Path;

use numpy::{PyArray1, PyReadonlyArray1};
use poroslide::schema::campaign::CampaignFile;
use poroslide::schema::SchemaError;
use poroslide::{
    data::ColumnChoice, data::ReadOptions, fit::CampaignOptions, fit::CampaignRun, fit::FitError,
    fit::FitReport, fit::IndentationOptions, fit::PowerLawOptions, fit::RunKind,
    fit::TransientOptions, read_series as library_read_series, synthetic::synthetic_indentation,
    synthetic::MeasurementNoise, synthetic::RelaxationLaw, Protocol, Series,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{self, error, fit_error, invalid};
use crate::reports::PyFitReport;

// ---- series ----------------------------------------------------------------------

/// A float array from a dict entry (None or absent: None).
fn array_item(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Option<Vec<f64>>> {
    match d.get_item(key)? {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) => {
            let a: PyReadonlyArray1<'_, f64> = v.extract()?;
            Ok(Some(a.as_slice()?.to_vec()))
        }
    }
}

fn text_item(py: Python<'_>, d: &Bound<'_, PyDict>, key: &str) -> PyResult<String> {
    d.get_item(key)?
        .ok_or_else(|| invalid(py, format!("internal: series without '{key}'")))?
        .extract()
}

/// A `Series` from the Python layer's dict (`file`, `time_s`, `radius_m`, `force_n`,
/// `time_column`; arrays already validated there).
fn series_from(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Series> {
    Ok(Series {
        file: text_item(py, d, "file")?,
        time_s: array_item(d, "time_s")?
            .ok_or_else(|| invalid(py, "internal: series without times"))?,
        radius_m: array_item(d, "radius_m")?,
        force_n: array_item(d, "force_n")?,
        radius_stderr_m: None,
        time_column: text_item(py, d, "time_column")?,
        warnings: Vec::new(),
    })
}

fn series_dict<'py>(py: Python<'py>, s: &Series) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("file", &s.file)?;
    d.set_item("time_s", PyArray1::from_slice(py, &s.time_s))?;
    let optional = |v: &Option<Vec<f64>>| -> Py<PyAny> {
        match v {
            Some(v) => PyArray1::from_slice(py, v).into_any().unbind(),
            None => py.None(),
        }
    };
    d.set_item("radius_m", optional(&s.radius_m))?;
    d.set_item("force_n", optional(&s.force_n))?;
    d.set_item("time_column", &s.time_column)?;
    d.set_item("warnings", &s.warnings)?;
    Ok(d)
}

/// `read_series(path, …)`: a data file read as the CLI reads it (columns found by
/// name, units from the header or the overrides), as a series dict.
#[pyfunction]
#[pyo3(signature = (path, time_column = None, time_unit = None, radius_column = None,
    radius_unit = None, force_column = None, force_unit = None, need_radius = true,
    need_force = false))]
#[allow(clippy::too_many_arguments)]
fn read_series<'py>(
    py: Python<'py>,
    path: String,
    time_column: Option<String>,
    time_unit: Option<String>,
    radius_column: Option<String>,
    radius_unit: Option<String>,
    force_column: Option<String>,
    force_unit: Option<String>,
    need_radius: bool,
    need_force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let options = ReadOptions {
        time: ColumnChoice {
            name: time_column,
            unit: time_unit,
        },
        radius: ColumnChoice {
            name: radius_column,
            unit: radius_unit,
        },
        force: ColumnChoice {
            name: force_column,
            unit: force_unit,
        },
        need_radius,
        need_force,
    };
    let series = py
        .detach(|| library_read_series(Path::new(&path), &options))
        .map_err(|e| convert::data_error(py, &e))?;
    series_dict(py, &series)
}

// ---- closed-form fits --------------------------------------------------------------

/// A fit of one series (indentation, transient) with the GIL released, as a
/// `poroslide.FitReport`.
fn fit_series(
    py: Python<'_>,
    series: &Bound<'_, PyDict>,
    fit: impl FnOnce(&Series) -> Result<FitReport, FitError> + Send,
) -> PyResult<PyFitReport> {
    let series = series_from(py, series)?;
    let report = py.detach(|| fit(&series)).map_err(|e| fit_error(py, &e))?;
    PyFitReport::new(py, report, None)
}

/// `fit_indentation(series, thickness_m, probe_radius_m, load_n, fit_time_offset)`.
#[pyfunction]
fn fit_indentation<'py>(
    py: Python<'py>,
    series: &Bound<'py, PyDict>,
    thickness_m: f64,
    probe_radius_m: f64,
    load_n: f64,
    fit_time_offset: bool,
) -> PyResult<PyFitReport> {
    let options = IndentationOptions {
        thickness_m,
        probe_radius_m,
        load_n,
        fit_time_offset,
    };
    fit_series(py, series, |s| poroslide::fit_indentation(s, &options))
}

/// `fit_transient(series, initial_radius_m, tau_s, a0_m)`.
#[pyfunction]
#[pyo3(signature = (series, initial_radius_m = None, tau_s = None, a0_m = None))]
fn fit_transient<'py>(
    py: Python<'py>,
    series: &Bound<'py, PyDict>,
    initial_radius_m: Option<f64>,
    tau_s: Option<f64>,
    a0_m: Option<f64>,
) -> PyResult<PyFitReport> {
    let options = TransientOptions {
        initial_radius_m,
        tau_s,
        a0_m,
    };
    fit_series(py, series, |s| poroslide::fit_transient(s, &options))
}

/// `fit_power_law(series_list, steady_from_s, steady_radius_m, steady_force_n)`.
#[pyfunction]
#[pyo3(signature = (series, steady_from_s = None, steady_radius_m = None, steady_force_n = None,
    interfacial_share = None, friction = None, velocity_m_per_s = None))]
#[allow(clippy::too_many_arguments)]
fn fit_power_law<'py>(
    py: Python<'py>,
    series: Vec<Bound<'py, PyDict>>,
    steady_from_s: Option<f64>,
    steady_radius_m: Option<f64>,
    steady_force_n: Option<f64>,
    interfacial_share: Option<f64>,
    friction: Option<convert::FrictionTuple>,
    velocity_m_per_s: Option<f64>,
) -> PyResult<PyFitReport> {
    let law = convert::friction_law(py, friction)?;
    let share = match (interfacial_share, law) {
        (Some(_), Some(_)) => {
            return Err(convert::invalid(
                py,
                "interfacial_share, interfacial_stress: give one or the other, not both",
            ))
        }
        (Some(s), None) => Some(poroslide::fit::InterfacialShare::Given(s)),
        (None, Some(law)) => Some(poroslide::fit::InterfacialShare::Law {
            law,
            velocity_m_per_s: velocity_m_per_s.unwrap_or(law.reference_velocity_m_per_s),
        }),
        (None, None) => None,
    };
    let series: Vec<Series> = series
        .iter()
        .map(|d| series_from(py, d))
        .collect::<PyResult<_>>()?;
    let options = PowerLawOptions {
        steady_from_s,
        steady_radius_m,
        steady_force_n,
        interfacial_share: share,
    };
    let report = py
        .detach(|| poroslide::fit::fit_power_law(&series, &options))
        .map_err(|e| fit_error(py, &e))?;
    PyFitReport::new(py, report, None)
}

// ---- model fits --------------------------------------------------------------------

fn optional_f64(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Option<f64>> {
    match d.get_item(key)? {
        Some(v) if !v.is_none() => Ok(Some(v.extract()?)),
        _ => Ok(None),
    }
}

fn optional_bool(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Option<bool>> {
    match d.get_item(key)? {
        Some(v) if !v.is_none() => Ok(Some(v.extract()?)),
        _ => Ok(None),
    }
}

/// A campaign run from the Python layer's dict (`name`, `series`, `load_n`, `kind`,
/// `velocity_m_per_s`, `static_time_s`, `use_force`); `use_force` None follows
/// `fit_force`.
fn run_from(py: Python<'_>, d: &Bound<'_, PyDict>, fit_force: bool) -> PyResult<CampaignRun> {
    let series = d
        .get_item("series")?
        .ok_or_else(|| invalid(py, "internal: run without series"))?;
    let series = series_from(py, series.cast::<PyDict>()?)?;
    let kind: String = text_item(py, d, "kind")?;
    let kind = match kind.as_str() {
        "indentation" => RunKind::Indentation,
        "sliding" => RunKind::Sliding {
            velocity_m_per_s: optional_f64(d, "velocity_m_per_s")?
                .ok_or_else(|| invalid(py, "a sliding run needs a velocity"))?,
            static_time_s: optional_f64(d, "static_time_s")?
                .ok_or_else(|| invalid(py, "a sliding run needs a static time"))?,
        },
        other => {
            return Err(invalid(
                py,
                format!("kind must be 'indentation' or 'sliding', got '{other}'"),
            ))
        }
    };
    let use_force = optional_bool(d, "use_force")?.unwrap_or(fit_force)
        && matches!(kind, RunKind::Sliding { .. });
    Ok(CampaignRun {
        name: text_item(py, d, "name")?,
        series,
        load_n: optional_f64(d, "load_n")?.ok_or_else(|| invalid(py, "a run needs a load"))?,
        kind,
        use_force,
    })
}

/// An error of a campaign file: its data-file errors as such, the rest (keys, units)
/// as a `DataFileError` naming the campaign file (the line is unknown once the TOML
/// is a dict: TOML syntax errors are raised in Python, with theirs).
fn campaign_error(py: Python<'_>, path: &str, message: String) -> PyErr {
    let file = path
        .into_pyobject(py)
        .map(|b| b.into_any().unbind())
        .unwrap_or_else(|_| py.None());
    error(
        py,
        "DataFileError",
        format!("{path}: {message}"),
        &[("file", file), ("line", py.None())],
    )
}

/// The runs and options of a campaign file (`document`: the JSON of its TOML, read
/// in Python), validated by the library's schema, the data files read relative to
/// the file's directory (GIL released).
fn campaign_file(
    py: Python<'_>,
    path: &str,
    document: &str,
    fit_force: bool,
) -> PyResult<(Vec<CampaignRun>, CampaignOptions)> {
    let raw: CampaignFile = serde_json::from_str(document)
        .map_err(|e| campaign_error(py, path, convert::json_message(&e)))?;
    let dir = Path::new(path).parent().unwrap_or(Path::new("."));
    py.detach(|| raw.into_inputs(dir, fit_force))
        .map_err(|e| match e {
            SchemaError::Data(d) => convert::data_error(py, &d),
            e => campaign_error(py, path, e.to_string()),
        })
}

/// The spec of one model of a campaign fit: a name as `fit campaign --model`
/// builds it with the SI settings `numerical` (the file's, `config`'s, `edge_band`)
/// — the free line and the approximate law's SI model with its edge band and scope;
/// a model object as it is.
fn campaign_spec(
    py: Python<'_>,
    model: &Bound<'_, PyAny>,
    numerical: &poroslide::NumericalConfig,
) -> PyResult<poroslide::ModelSpec> {
    use poroslide::ModelSpec;
    Ok(match crate::spec::ModelArg::extract(py, model)? {
        crate::spec::ModelArg::Spec(spec) => spec,
        crate::spec::ModelArg::Name(name) => match name.as_str() {
            "auto" | "numerical" | "si" => ModelSpec::Si(numerical.clone()),
            "free" => ModelSpec::Free(poroslide::FreeConfig {
                edge: numerical.edge,
                ..poroslide::FreeConfig::default()
            }),
            "approx" | "approximate" => ModelSpec::Approximate {
                steady_abar: None,
                si: poroslide::NumericalConfig {
                    edge: numerical.edge,
                    ..poroslide::NumericalConfig::default()
                },
            },
            "circular" => ModelSpec::Circular,
            other => {
                return Err(invalid(
                    py,
                    format!("model: unknown model '{other}'; expected 'numerical' (or 'si'), 'free', 'approx', 'circular' or a model object"),
                ))
            }
        },
    })
}

/// `fit_campaign(file, runs, fit_force, fit_edge_band, thickness_m, probe_radius_m,
/// start_modulus_pa, start_mobility, config, edge_band, fit_interfacial, friction,
/// models)`: the runs of a campaign file (`file`: its path and the JSON of its
/// TOML, validated by the library's schema as the CLI's, with the CLI's
/// `--fit-force`/`--fit-edge-band` semantics) followed by the given runs; explicit
/// options override the file's. `models`: names or model objects (none: the file's
/// SI model); one gives the fit's `FitReport`, several a `ModelComparison` (with
/// each model's report), as `--model si,free,…` does. Runs on a worker thread,
/// interruptible.
#[pyfunction]
#[pyo3(signature = (file = None, runs = Vec::new(), fit_force = false, fit_edge_band = false,
    thickness_m = None, probe_radius_m = None, start_modulus_pa = None, start_mobility = None,
    config = None, edge_band = None, fit_interfacial = false, friction = None, models = Vec::new()))]
#[allow(clippy::too_many_arguments)]
fn fit_campaign<'py>(
    py: Python<'py>,
    file: Option<(String, String)>,
    runs: Vec<Bound<'py, PyDict>>,
    fit_force: bool,
    fit_edge_band: bool,
    thickness_m: Option<f64>,
    probe_radius_m: Option<f64>,
    start_modulus_pa: Option<f64>,
    start_mobility: Option<f64>,
    config: Option<&Bound<'py, PyDict>>,
    edge_band: Option<f64>,
    fit_interfacial: bool,
    friction: Option<convert::FrictionTuple>,
    models: Vec<Bound<'py, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let slope_given = friction.is_some_and(|f| f.2.is_some());
    let law = convert::friction_law(py, friction)?.unwrap_or_default();
    let (mut all, mut options) = match &file {
        Some((path, document)) => campaign_file(py, path, document, fit_force)?,
        None => (
            Vec::new(),
            // the CLI's defaults: e0 = 1.5 µm, R = 25.9 mm
            CampaignOptions::default(),
        ),
    };
    // the file's fit_force (seen through its runs) extends to the given runs
    let force_default = fit_force || all.iter().any(|r| r.use_force);
    for d in &runs {
        all.push(run_from(py, d, force_default)?);
    }
    options.fit_edge_band |= fit_edge_band;
    if let Some(t) = thickness_m {
        options.thickness_m = t;
    }
    if let Some(r) = probe_radius_m {
        options.probe_radius_m = r;
    }
    if let Some(e) = start_modulus_pa {
        options.start_modulus_pa = Some(e);
    }
    if let Some(k) = start_mobility {
        options.start_mobility_m4_per_n_s = Some(k);
    }
    let mut numerical = match &options.model {
        poroslide::ModelSpec::Si(c) => c.clone(),
        _ => poroslide::NumericalConfig::default(),
    };
    if let Some(c) = config {
        numerical = convert::config_from_dict(py, c)?;
    }
    if let Some(w) = edge_band {
        numerical.edge.band = w;
        numerical
            .validate()
            .map_err(|e| convert::solver_error(py, &e))?;
    }
    let specs = if models.is_empty() {
        vec![poroslide::ModelSpec::Si(numerical)]
    } else {
        models
            .iter()
            .map(|m| campaign_spec(py, m, &numerical))
            .collect::<PyResult<Vec<_>>>()?
    };
    let fit = poroslide::fit::InterfacialFit::for_runs(law, fit_interfacial, slope_given, &all);
    if let [spec] = specs.as_slice() {
        options.model = spec.clone();
        let report = convert::interruptible(py, move |flag| {
            options.interrupt = flag.clone();
            poroslide::fit_campaign(&all, &options, &fit, &|| {})
        })?
        .map_err(|e| fit_error(py, &e))?;
        return Ok(Py::new(py, PyFitReport::new(py, report, None)?)?.into_any());
    }
    let comparison = convert::interruptible(py, move |flag| {
        options.interrupt = flag.clone();
        poroslide::compare_fits(&all, &options, &fit, &specs, &|| {})
    })?
    .map_err(|e| fit_error(py, &e))?;
    Ok(Py::new(py, crate::models::PyModelComparison { comparison })?.into_any())
}

// ---- synthetic data ------------------------------------------------------------------

/// `synth_indentation(e0, E, κ, R, F, duration_s, points, time_offset_s, noise_m,
/// seed)`: columns `t_s`, `a_m` at `duration·i/points`, i = 1…points (the CLI's).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn synth_indentation<'py>(
    py: Python<'py>,
    thickness_m: f64,
    modulus_pa: f64,
    mobility: f64,
    radius_m: f64,
    load_n: f64,
    duration_s: f64,
    points: usize,
    time_offset_s: f64,
    noise_m: f64,
    seed: u64,
) -> PyResult<Py<PyDict>> {
    let setup = convert::setup(py, thickness_m, modulus_pa, mobility, radius_m, load_n)?;
    let rows = py.detach(|| {
        let times: Vec<f64> = (1..=points)
            .map(|i| duration_s * i as f64 / points as f64)
            .collect();
        synthetic_indentation(&setup, &times, time_offset_s, noise_m, seed)
    });
    convert::columns(py, &rows)
}

/// `synth_sliding(e0, E, κ, R, F, velocity, static_time_s, duration_s, points,
/// noise_m, force_noise_n, seed, config)`: columns `t_sli_s`, `t_tot_s`, `a_m`,
/// `ft_n` of a static-then-slide run with the numerical model (the CLI's).
#[pyfunction]
#[pyo3(signature = (thickness_m, modulus_pa, mobility, radius_m, load_n, velocity_m_per_s,
    static_time_s, duration_s, points, noise_m, force_noise_n, seed, config = None, friction = None))]
#[allow(clippy::too_many_arguments)]
fn synth_sliding<'py>(
    py: Python<'py>,
    thickness_m: f64,
    modulus_pa: f64,
    mobility: f64,
    radius_m: f64,
    load_n: f64,
    velocity_m_per_s: f64,
    static_time_s: f64,
    duration_s: f64,
    points: usize,
    noise_m: f64,
    force_noise_n: f64,
    seed: u64,
    config: Option<&Bound<'py, PyDict>>,
    friction: Option<convert::FrictionTuple>,
) -> PyResult<Py<PyDict>> {
    let setup = convert::setup(py, thickness_m, modulus_pa, mobility, radius_m, load_n)?;
    let law = convert::friction_law(py, friction)?;
    convert::check_friction(py, law.as_ref(), &[velocity_m_per_s])?;
    let law = law.unwrap_or_default();
    let model = crate::spec::model(py, config)?;
    let noise = MeasurementNoise {
        radius_m: noise_m,
        force_n: force_noise_n,
        seed,
    };
    let rows = convert::interruptible(py, |_| {
        let times = Protocol::uniform_times(0.0, duration_s, points);
        poroslide::synthetic::synthetic_sliding(
            &setup,
            model.as_ref(),
            (static_time_s, velocity_m_per_s),
            &times,
            &noise,
            Some(&law),
        )
    })?
    .map_err(|e| convert::protocol_error(py, &e))?;
    convert::columns(py, &rows)
}

/// `synth_transient(a_s, τ_s, a_ini, F_s, duration_s, points, noise_m,
/// force_noise_n, seed, friction, velocity_m_per_s)`: columns `t_sli_s`, `t_tot_s`,
/// `a_m`, `ft_n` under P34 (with the friction law of MODEL.md §11 for a circle
/// sliding at `velocity_m_per_s`, default `v_ref`).
#[pyfunction]
#[pyo3(signature = (steady_radius_m, relaxation_time_s, initial_radius_m, steady_force_n,
    duration_s, points, noise_m, force_noise_n, seed, friction = None, velocity_m_per_s = None))]
#[allow(clippy::too_many_arguments)]
fn synth_transient<'py>(
    py: Python<'py>,
    steady_radius_m: f64,
    relaxation_time_s: f64,
    initial_radius_m: f64,
    steady_force_n: f64,
    duration_s: f64,
    points: usize,
    noise_m: f64,
    force_noise_n: f64,
    seed: u64,
    friction: Option<convert::FrictionTuple>,
    velocity_m_per_s: Option<f64>,
) -> PyResult<Py<PyDict>> {
    let friction = convert::friction_law(py, friction)?;
    if velocity_m_per_s.is_none() && friction.is_some_and(|f| f.log_slope_pa != 0.0) {
        return Err(convert::invalid(
            py,
            "interfacial_log_slope needs velocity (tau_i depends on v)",
        ));
    }
    let velocity =
        velocity_m_per_s.unwrap_or_else(|| friction.unwrap_or_default().reference_velocity_m_per_s);
    convert::check_friction(py, friction.as_ref(), &[velocity])?;
    let friction = friction.unwrap_or_default();
    let law = RelaxationLaw {
        steady_radius_m,
        relaxation_time_s,
        initial_radius_m,
        steady_force_n,
    };
    let noise = MeasurementNoise {
        radius_m: noise_m,
        force_n: force_noise_n,
        seed,
    };
    let rows = py
        .detach(|| {
            let times = Protocol::uniform_times(0.0, duration_s, points);
            poroslide::synthetic::synthetic_transient(
                &law,
                &times,
                &noise,
                Some((&friction, velocity)),
            )
        })
        .map_err(|e| convert::protocol_error(py, &e))?;
    convert::columns(py, &rows)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_series, m)?)?;
    m.add_function(wrap_pyfunction!(fit_indentation, m)?)?;
    m.add_function(wrap_pyfunction!(fit_transient, m)?)?;
    m.add_function(wrap_pyfunction!(fit_power_law, m)?)?;
    m.add_function(wrap_pyfunction!(fit_campaign, m)?)?;
    m.add_function(wrap_pyfunction!(synth_indentation, m)?)?;
    m.add_function(wrap_pyfunction!(synth_sliding, m)?)?;
    m.add_function(wrap_pyfunction!(synth_transient, m)?)?;
    Ok(())
}
