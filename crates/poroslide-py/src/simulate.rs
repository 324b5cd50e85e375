//! Simulations (MODEL.md §2–§8): static indentation, the paper's
//! hold-then-slide experiment, general protocols and experiment files, fields of a
//! state, the stiction map, and the figures.
//!
//! Each function takes SI floats already validated by `python/poroslide/_simulate.py`
//! (validated again here where a bad value could reach an `expect`) and returns
//! the library's protocol reports as `ProtocolReport` objects
//! ([`crate::protocol_report`]), the other results as dicts with the CLI's JSON
//! keys. Simulations run with the GIL released ([`convert::interruptible`]), the
//! stiction map interruptibly ([`convert::sweep`]).

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{PyArray1, PyReadonlyArray1};
use poroslide::limits::significant;
use poroslide::model::disconnected_branch_warning;
use poroslide::schema::experiment::ExperimentFile;
use poroslide::{
    dynamics::protocol::Segment, dynamics::protocol::SlideStart,
    dynamics::stiction::FrictionOnSetup, dynamics::stiction::StictionRow,
    dynamics::transient::IntegratorConfig, model::cavitation_reports, model::ApproximateModel,
    model::CircularModel, model::SteadySource, numerical::SolverError, steady_sweep, stiction_map,
    ContactModel, ContactSetup, ModelError, Protocol, ProtocolError, ProtocolReport,
    SlideExperiment,
};
use poroslide_figures::figures;
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{self, invalid, model_error, protocol_error, setup, solver_error};
use crate::protocol_report::PyProtocolReport;

/// Film, probe and load as SI floats: (e0, E, κ, R, F).
type SetupTuple = (f64, f64, f64, f64, f64);

fn contact(py: Python<'_>, s: SetupTuple) -> PyResult<ContactSetup> {
    setup(py, s.0, s.1, s.2, s.3, s.4)
}

/// `points` samples of a run within [`poroslide::limits::POINTS`] (the CLI's and
/// the files' range).
fn check_points(py: Python<'_>, points: usize, name: &str) -> PyResult<()> {
    poroslide::limits::POINTS
        .check(points as u64)
        .map(|_| ())
        .map_err(|e| invalid(py, format!("{name}: {e} points")))
}

/// The Péclet numbers of a sweep: each within [`poroslide::limits::PECLET`], at most
/// [`poroslide::limits::SWEEP_POINTS`] of them (the CLI's ranges).
pub(crate) fn check_peclet_values(py: Python<'_>, values: &[f64]) -> PyResult<()> {
    use poroslide::limits::{PECLET, SWEEP_POINTS};
    if values.len() > SWEEP_POINTS.max as usize {
        return Err(invalid(
            py,
            format!(
                "pe0: {} values, at most {} states per sweep",
                values.len(),
                SWEEP_POINTS.max
            ),
        ));
    }
    match values.iter().position(|p| !PECLET.contains(*p)) {
        Some(i) => Err(invalid(
            py,
            format!(
                "pe0[{i}] = {}: must be in {}",
                values[i],
                PECLET.range_text()
            ),
        )),
        None => Ok(()),
    }
}

/// An error of the CLI's reader or figures (anyhow) as the matching Python
/// exception: the library's errors in its chain keep their classes, I/O errors are
/// OSError, the rest invalid input. The message is the whole chain.
fn anyhow_error(py: Python<'_>, e: &anyhow::Error) -> PyErr {
    let message = format!("{e:#}");
    for cause in e.chain() {
        let err = if let Some(p) = cause.downcast_ref::<ProtocolError>() {
            protocol_error(py, p)
        } else if let Some(m) = cause.downcast_ref::<ModelError>() {
            model_error(py, m)
        } else if let Some(s) = cause.downcast_ref::<SolverError>() {
            solver_error(py, s)
        } else if cause.downcast_ref::<std::io::Error>().is_some() {
            return PyOSError::new_err(message);
        } else {
            continue;
        };
        return with_message(py, err, message);
    }
    invalid(py, message)
}

/// The same exception with another message.
fn with_message(py: Python<'_>, err: PyErr, message: String) -> PyErr {
    let _ = err.value(py).setattr("args", (message,));
    err
}

// ------------------------------------------------------------------ reports

/// A protocol report as its Python class.
fn report_object(py: Python<'_>, report: ProtocolReport) -> PyResult<Py<PyProtocolReport>> {
    Py::new(py, PyProtocolReport { report })
}

/// The contact model of a `model=` argument, as the CLI's `--model` builds it:
/// `auto` and `numerical` the numerical model of `config`, `free` the free line
/// with its band and scope, `circular`, `approx` relaxing to `steady_radius_m` or to
/// the numerical model's steady radius; a model object as it is.
fn build_model(
    py: Python<'_>,
    choice: &crate::spec::ModelArg,
    steady_radius_m: Option<f64>,
    setup: &ContactSetup,
    config: Option<&Bound<'_, PyDict>>,
) -> PyResult<Arc<dyn ContactModel>> {
    let approx =
        matches!(choice, crate::spec::ModelArg::Name(n) if n == "approx" || n == "approximate");
    let Some(a_s) = steady_radius_m.filter(|_| approx) else {
        if steady_radius_m.is_some() {
            return Err(invalid(
                py,
                format!(
                    "steady_radius: only used by model='approx', not model='{}'",
                    choice.label()
                ),
            ));
        }
        return crate::spec::built(py, &crate::spec::model_spec(py, choice, config)?);
    };
    let a0 = setup.scales().a0_m;
    if a_s.is_finite() && a_s > 0.0 && a_s <= 10.0 * a0 {
        Ok(Arc::new(ApproximateModel::new(SteadySource::Given {
            abar: a_s / a0,
        })))
    } else if a_s.is_finite() && a_s > 0.0 {
        Err(invalid(
            py,
            format!(
                "steady_radius: {a_s:e} m is outside (0, 10 a0] = (0, {:e}] m for this film, probe and load (a0 = {a0:e} m)",
                10.0 * a0
            ),
        ))
    } else {
        Err(invalid(
            py,
            format!("steady_radius: must be positive, got {a_s}"),
        ))
    }
}

// ------------------------------------------------------------------ indent

/// `indent(setup, duration, points, initial_radius)`: static indentation under the
/// circular law P29 (MODEL.md §5), as `poroslide indent --json`.
#[pyfunction]
#[pyo3(signature = (setup_si, duration, points, initial_radius = None))]
fn indent<'py>(
    py: Python<'py>,
    setup_si: SetupTuple,
    duration: f64,
    points: usize,
    initial_radius: Option<f64>,
) -> PyResult<Py<PyProtocolReport>> {
    let setup = contact(py, setup_si)?;
    check_points(py, points, "points")?;
    let protocol = Protocol {
        setup,
        initial_radius_m: initial_radius.unwrap_or(0.0),
        segments: vec![Segment::hold(duration)],
    };
    protocol.validate().map_err(|e| protocol_error(py, &e))?;
    let times = Protocol::uniform_times(0.0, duration, points);
    let report = convert::interruptible(py, |_| {
        protocol.simulate(&CircularModel, &times, &IntegratorConfig::default(), None)
    })?
    .map_err(|e| protocol_error(py, &e))?;
    report_object(py, report)
}

// ------------------------------------------------------------------ slide

/// How a slide starts: after `static_time` (default 0) or from `initial_radius`, not
/// both.
pub fn slide_start(
    py: Python<'_>,
    static_time: Option<f64>,
    initial_radius: Option<f64>,
) -> PyResult<SlideStart> {
    match (static_time, initial_radius) {
        (Some(_), Some(_)) => Err(invalid(
            py,
            "static_time, initial_radius: give one or the other, not both",
        )),
        (_, Some(a_i)) => Ok(SlideStart::InitialRadius(a_i)),
        (t, None) => Ok(SlideStart::StaticTime(t.unwrap_or(0.0))),
    }
}

/// `slide(...)`: the paper's experiment as `poroslide slide --json` (MODEL.md §5–§8),
/// through the library's [`SlideExperiment`]: a dict of the `report` (a
/// `ProtocolReport`), `static_time_s`, `equivalent` and `initial_radius_m`.
#[pyfunction]
#[pyo3(signature = (setup_si, velocity, static_time, initial_radius, duration, points, model, steady_radius = None, config = None, friction = None))]
#[allow(clippy::too_many_arguments)]
fn slide<'py>(
    py: Python<'py>,
    setup_si: SetupTuple,
    velocity: f64,
    static_time: Option<f64>,
    initial_radius: Option<f64>,
    duration: f64,
    points: usize,
    model: &Bound<'py, PyAny>,
    steady_radius: Option<f64>,
    config: Option<&Bound<'py, PyDict>>,
    friction: Option<convert::FrictionTuple>,
) -> PyResult<Bound<'py, PyDict>> {
    let model = crate::spec::ModelArg::extract(py, model)?;
    let setup = contact(py, setup_si)?;
    let friction = convert::friction_law(py, friction)?;
    convert::check_friction(py, friction.as_ref(), &[velocity])?;
    check_points(py, points, "points")?;
    let model = build_model(py, &model, steady_radius, &setup, config)?;
    let start = slide_start(py, static_time, initial_radius)?;
    let experiment = SlideExperiment::new(setup, start, velocity, duration)
        .map_err(|e| protocol_error(py, &e))?;
    experiment
        .protocol
        .validate()
        .map_err(|e| protocol_error(py, &e))?;
    let report = convert::interruptible(py, |_| {
        let config = IntegratorConfig::default();
        experiment.simulate(model.as_ref(), points, &config, friction.as_ref())
    })?
    .map_err(|e| protocol_error(py, &e))?;
    let d = PyDict::new(py);
    d.set_item("report", report_object(py, report)?)?;
    d.set_item("static_time_s", experiment.static_time_s)?;
    d.set_item("equivalent", experiment.equivalent)?;
    d.set_item("initial_radius_m", experiment.protocol.initial_radius_m)?;
    Ok(d)
}

// ------------------------------------------------------------------ run

/// One segment from Python: (kind, duration_s, velocity_m_per_s, load_n).
type SegmentTuple = (String, f64, f64, Option<f64>);

fn segment(py: Python<'_>, index: usize, s: &SegmentTuple) -> PyResult<Segment> {
    let (kind, duration, velocity, load) = s;
    let seg = match kind.as_str() {
        "hold" => Segment::hold(*duration),
        "slide" => Segment::slide(*duration, *velocity),
        "load" => match load {
            Some(l) => Segment::load_step(*l),
            None => {
                return Err(invalid(
                    py,
                    format!("segment {index}: a load step needs a load"),
                ))
            }
        },
        other => {
            return Err(invalid(
                py,
                format!(
                    "segment {index}: unknown kind '{other}'; expected 'hold', 'slide' or 'load'"
                ),
            ))
        }
    };
    Ok(match load {
        Some(l) => seg.with_load(*l),
        None => seg,
    })
}

/// Simulate named protocols as `poroslide run` does: `points` samples uniformly
/// over each protocol, one model per run; the list of (name, `ProtocolReport`).
fn simulate_runs<'py>(
    py: Python<'py>,
    runs: &[(String, Protocol)],
    points: usize,
    choice: &crate::spec::ModelArg,
    (steady_radius_m, friction): (Option<f64>, Option<&poroslide::InterfacialFriction>),
    config: Option<&Bound<'py, PyDict>>,
    file: Option<&str>,
) -> PyResult<Bound<'py, PyList>> {
    check_points(py, points, "points")?;
    let prefix = |name: &str| match file {
        Some(f) => format!("{f}: run '{name}'"),
        None => format!("run '{name}'"),
    };
    let mut models = Vec::with_capacity(runs.len());
    for (name, protocol) in runs {
        protocol.validate().map_err(|e| {
            with_message(py, protocol_error(py, &e), format!("{}: {e}", prefix(name)))
        })?;
        convert::check_friction(py, friction, &protocol.sliding_velocities()).map_err(|e| {
            with_message(
                py,
                e.clone_ref(py),
                format!("{}: {}", prefix(name), e.value(py)),
            )
        })?;
        let model =
            build_model(py, choice, steady_radius_m, &protocol.setup, config).map_err(|e| {
                match file {
                    Some(f) => with_message(py, e.clone_ref(py), format!("{f}: {}", e.value(py))),
                    None => e,
                }
            })?;
        models.push(model);
    }
    let results = convert::interruptible(py, |flag| {
        let mut out = Vec::with_capacity(runs.len());
        for ((name, protocol), model) in runs.iter().zip(&models) {
            if flag.is_triggered() {
                break;
            }
            let times = protocol.sample_times(points);
            let config = IntegratorConfig::default();
            let r = protocol.simulate(model.as_ref(), &times, &config, friction);
            let failed = r.is_err();
            out.push((name.clone(), r));
            if failed {
                break;
            }
        }
        out
    })?;
    let list = PyList::empty(py);
    for (name, r) in results {
        let report = r.map_err(|e| {
            with_message(
                py,
                protocol_error(py, &e),
                format!("{}: {e}", prefix(&name)),
            )
        })?;
        list.append((name, report_object(py, report)?))?;
    }
    Ok(list)
}

/// `run_protocols(runs, points, model, steady_radius, config)`: protocols built in
/// Python, each (name, setup, initial_radius_m, [segment tuples]).
#[pyfunction]
#[pyo3(signature = (runs, points, model, steady_radius = None, config = None, friction = None))]
fn run_protocols<'py>(
    py: Python<'py>,
    runs: Vec<(String, SetupTuple, f64, Vec<SegmentTuple>)>,
    points: usize,
    model: &Bound<'py, PyAny>,
    steady_radius: Option<f64>,
    config: Option<&Bound<'py, PyDict>>,
    friction: Option<convert::FrictionTuple>,
) -> PyResult<Bound<'py, PyList>> {
    let model = crate::spec::ModelArg::extract(py, model)?;
    let friction = convert::friction_law(py, friction)?;
    let mut protocols = Vec::with_capacity(runs.len());
    for (name, setup_si, initial_radius_m, segments) in &runs {
        let setup = contact(py, *setup_si)?;
        let segments = segments
            .iter()
            .enumerate()
            .map(|(i, s)| segment(py, i, s))
            .collect::<PyResult<Vec<_>>>()?;
        protocols.push((
            name.clone(),
            Protocol {
                setup,
                initial_radius_m: *initial_radius_m,
                segments,
            },
        ));
    }
    simulate_runs(
        py,
        &protocols,
        points,
        &model,
        (steady_radius, friction.as_ref()),
        config,
        None,
    )
}

/// `run_experiment(file, document, points, model, steady_radius, config)`: an
/// experiment file (`document`: the JSON of its TOML, read in Python; `file` names it
/// in errors) validated by the library's schema and run as `poroslide run FILE
/// --json`: a dict with `title`, `runs` (list of (name, `ProtocolReport`)), `model` (the
/// choice) and `points`.
#[pyfunction]
#[pyo3(signature = (file, document, points = None, model = None, steady_radius = None, config = None, friction = None))]
#[allow(clippy::too_many_arguments)]
fn run_experiment<'py>(
    py: Python<'py>,
    file: String,
    document: &str,
    points: Option<usize>,
    model: Option<&Bound<'py, PyAny>>,
    steady_radius: Option<f64>,
    config: Option<&Bound<'py, PyDict>>,
    friction: Option<convert::FrictionTuple>,
) -> PyResult<Bound<'py, PyDict>> {
    let raw: ExperimentFile = serde_json::from_str(document)
        .map_err(|e| invalid(py, format!("{file}: {}", convert::json_message(&e))))?;
    let e = raw
        .validate()
        .map_err(|e| convert::schema_error(py, &file, e))?;
    let choice = match (model, e.model.as_deref()) {
        (Some(m), _) if !m.is_none() => crate::spec::ModelArg::extract(py, m)?,
        (_, None) => crate::spec::ModelArg::Name("auto".to_string()),
        (_, Some(m)) => {
            let m = m.to_ascii_lowercase();
            if !matches!(
                m.as_str(),
                "auto" | "numerical" | "free" | "circular" | "approx"
            ) {
                return Err(invalid(
                    py,
                    format!("{file}: unknown model '{m}'; expected auto, numerical, free, circular or approx"),
                ));
            }
            crate::spec::ModelArg::Name(m)
        }
    };
    let points = points.or(e.points).unwrap_or(301);
    let steady = steady_radius.or(e.steady_radius_m);
    // the file's friction keys, each overridden by the argument of the same name
    let keys = e.friction.unwrap_or_default();
    let (c, stress, slope, v_ref) = friction.unwrap_or_default();
    let friction = convert::friction_law(
        py,
        Some((
            c.or(keys.friction_prefactor),
            stress.or(keys.interfacial_stress_pa),
            slope.or(keys.interfacial_log_slope_pa),
            v_ref.or(keys.interfacial_reference_velocity_m_per_s),
        )),
    )
    .map_err(|err| with_message(py, err.clone_ref(py), format!("{file}: {}", err.value(py))))?;
    let runs = simulate_runs(
        py,
        &e.runs,
        points,
        &choice,
        (steady, friction.as_ref()),
        config,
        Some(&file),
    )?;
    let d = PyDict::new(py);
    d.set_item("title", e.title)?;
    d.set_item("runs", runs)?;
    d.set_item("model", choice.label())?;
    d.set_item("points", points)?;
    Ok(d)
}

// ------------------------------------------------------------------ field

/// `field(pe0, abar, abar_dot, zeta, points, grid, config)`: the fields of the
/// steady state (no `abar`), of the transient state at `abar`, or of a fully given
/// state (`abar`, `abar_dot`, `zeta`), along the axis or on a grid (MODEL.md §7), as
/// `poroslide field --json`: a dict with `field` (the JSON keys, numpy arrays),
/// `what` and `warnings`.
#[pyfunction]
#[pyo3(signature = (pe0, abar = None, abar_dot = None, zeta = None, points = 401, grid = None, config = None))]
#[allow(clippy::too_many_arguments)]
fn field<'py>(
    py: Python<'py>,
    pe0: f64,
    abar: Option<f64>,
    abar_dot: Option<f64>,
    zeta: Option<f64>,
    points: usize,
    grid: Option<(usize, usize)>,
    config: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    if !poroslide::limits::PECLET.contains(pe0) {
        return Err(invalid(
            py,
            format!(
                "pe0: must be in {}, got {pe0}",
                poroslide::limits::PECLET.range_text()
            ),
        ));
    }
    check_points(py, points, "points")?;
    if let Some((nx, ny)) = grid {
        if [nx, ny]
            .iter()
            .any(|n| poroslide::limits::GRID.check(*n as u64).is_err())
        {
            return Err(invalid(
                py,
                format!(
                    "grid: sizes must be in {}, got {nx} x {ny}",
                    poroslide::limits::GRID.range_text()
                ),
            ));
        }
    }
    if let Some(a) = abar {
        if !(a > 0.0 && a <= 10.0) {
            return Err(invalid(
                py,
                format!("abar: the reduced radius a/a0 must be in (0, 10], got {a}"),
            ));
        }
    }
    let model = crate::spec::model(py, config)?;
    let mut warnings = Vec::new();
    let (abar, abar_dot, zeta, what) = match (abar, abar_dot, zeta) {
        (None, None, None) => {
            let s = py
                .detach(|| model.steady(pe0))
                .map_err(|e| solver_error(py, &e))?;
            if s.disconnected_branch {
                warnings.push(disconnected_branch_warning(pe0, s.abar, s.zeta));
            }
            (s.abar, 0.0, s.zeta, "steady state".to_string())
        }
        (Some(a), None, None) => {
            let r = py
                .detach(|| model.rate(a, pe0))
                .map_err(|e| solver_error(py, &e))?;
            if r.disconnected_branch {
                warnings.push(disconnected_branch_warning(pe0, a, r.zeta));
            }
            (
                a,
                r.abar_dot,
                r.zeta,
                format!(
                    "transient state, da/dt = {} a0/τ",
                    significant(r.abar_dot, 5)
                ),
            )
        }
        (Some(a), Some(d), Some(z)) => {
            if !d.is_finite() {
                return Err(invalid(
                    py,
                    format!("abar_dot: expected a finite number, got {d}"),
                ));
            }
            if !(z > 0.0 && z <= 1.0) {
                return Err(invalid(
                    py,
                    format!("zeta: the shape ratio must be in (0, 1], got {z}"),
                ));
            }
            (
                a,
                d,
                z,
                "given state (no force balance or edge criterion imposed)".to_string(),
            )
        }
        _ => {
            return Err(invalid(
                py,
                "abar_dot, zeta: a given state needs abar, abar_dot and zeta together",
            ))
        }
    };
    let f = PyDict::new(py);
    f.set_item("abar", abar)?;
    f.set_item("abar_dot", abar_dot)?;
    f.set_item("pe0", pe0)?;
    f.set_item("zeta", zeta)?;
    match grid {
        None => {
            let p = convert::interruptible(py, |_| {
                model
                    .field_of(abar, abar_dot, pe0, zeta)
                    .map(|f| f.axis(points))
            })?
            .map_err(|e| solver_error(py, &e))?;
            f.set_item("x", PyArray1::from_vec(py, p.x))?;
            f.set_item("pressure", PyArray1::from_vec(py, p.values.pressure))?;
            f.set_item("stress", PyArray1::from_vec(py, p.values.stress))?;
            f.set_item("elastic", PyArray1::from_vec(py, p.values.elastic))?;
        }
        Some((nx, ny)) => {
            let g = convert::interruptible(py, |_| {
                model
                    .field_of(abar, abar_dot, pe0, zeta)
                    .map(|f| f.grid(nx, ny))
            })?
            .map_err(|e| solver_error(py, &e))?;
            f.set_item("x", PyArray1::from_vec(py, g.x))?;
            f.set_item("y", PyArray1::from_vec(py, g.y))?;
            f.set_item("inside", PyArray1::from_vec(py, g.inside))?;
            f.set_item("pressure", PyArray1::from_vec(py, g.values.pressure))?;
            f.set_item("stress", PyArray1::from_vec(py, g.values.stress))?;
            f.set_item("elastic", PyArray1::from_vec(py, g.values.elastic))?;
        }
    }
    let d = PyDict::new(py);
    d.set_item("field", f)?;
    d.set_item("what", what)?;
    d.set_item("warnings", warnings)?;
    Ok(d)
}

// ------------------------------------------------------------------ stiction map

/// `stiction(pe0, static_time, setup, config, friction, cavitation)`: the columns
/// of `poroslide stiction-map` (MODEL.md §8, the library's `StictionRow`), numpy
/// arrays for the values every point has, lists with None for the optional ones;
/// with `cavitation`, also the columns of `CavitationReport` of each steady state (in
/// MPa on the setup's pressure scale), as `stiction-map --cavitation`. GIL released,
/// Ctrl-C between chunks.
#[pyfunction]
#[pyo3(signature = (pe0, static_time, setup_si, config = None, friction = None, cavitation = false))]
fn stiction<'py>(
    py: Python<'py>,
    pe0: PyReadonlyArray1<'py, f64>,
    static_time: Option<f64>,
    setup_si: SetupTuple,
    config: Option<&Bound<'py, PyDict>>,
    friction: Option<convert::FrictionTuple>,
    cavitation: bool,
) -> PyResult<Py<PyDict>> {
    let setup = contact(py, setup_si)?;
    let friction = convert::friction_law(py, friction)?;
    let scales = setup.scales();
    let values = pe0.as_slice()?.to_vec();
    check_peclet_values(py, &values)?;
    if let Some(t) = static_time {
        if !(t.is_finite() && t >= 0.0) {
            return Err(invalid(
                py,
                format!("static_time: must be non-negative, got {t}"),
            ));
        }
    }
    let model = crate::spec::model(py, config)?;
    let t_bar = static_time.map(|t| t / scales.tau_s);
    let velocities: Vec<f64> = values
        .iter()
        .map(|p| scales.velocity_for_peclet(*p))
        .collect();
    convert::check_friction(py, friction.as_ref(), &velocities)?;
    let friction_on_setup = friction.map(|law| FrictionOnSetup { law, setup });
    let results = convert::sweep(py, values.len(), |interrupt| {
        stiction_map(
            model.as_ref(),
            &values,
            t_bar,
            friction_on_setup.as_ref(),
            &|| {},
            interrupt,
        )
    })?
    .map_err(|e| invalid(py, e.to_string()))?;
    let rows: Vec<StictionRow> = results
        .into_iter()
        .map(|r| r.map(|p| StictionRow::new(&p, &scales, static_time)))
        .collect::<Result<_, _>>()
        .map_err(|e| model_error(py, &e))?;
    let d = convert::table(py, &rows)?;
    if cavitation {
        // the tension of each steady state, from the steady sweep (the map keeps only
        // what it needs of the states), as the CLI
        let states = convert::sweep(py, values.len(), |interrupt| {
            steady_sweep(model.as_ref(), &values, &|| {}, interrupt)
        })?
        .into_iter()
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| model_error(py, &e))?;
        let reports = py
            .detach(|| cavitation_reports(model.as_ref(), &states, Some(scales.pressure_scale_pa)))
            .into_iter()
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| model_error(py, &e))?;
        let columns = convert::columns(py, &reports)?;
        for (k, v) in columns.bind(py).iter() {
            d.bind(py).set_item(k, v)?;
        }
    }
    Ok(d)
}

// ------------------------------------------------------------------ figures

/// `figures(dir, quick, data, dpi)`: the paths written by `poroslide figures` (GIL
/// released; Ctrl-C is honoured when the figures are done).
#[pyfunction]
#[pyo3(signature = (dir, quick = false, data = false, dpi = poroslide_figures::plot::DEFAULT_DPI))]
fn make_figures(
    py: Python<'_>,
    dir: PathBuf,
    quick: bool,
    data: bool,
    dpi: u32,
) -> PyResult<Vec<PathBuf>> {
    convert::interruptible(py, |_| -> anyhow::Result<Vec<PathBuf>> {
        let made = figures::make_all(figures::Quality { quick }, &|| {})?;
        figures::write_all(&made, &dir, data, dpi)
    })?
    .map_err(|e| anyhow_error(py, &e))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(indent, m)?)?;
    m.add_function(wrap_pyfunction!(slide, m)?)?;
    m.add_function(wrap_pyfunction!(run_protocols, m)?)?;
    m.add_function(wrap_pyfunction!(run_experiment, m)?)?;
    m.add_function(wrap_pyfunction!(field, m)?)?;
    m.add_function(wrap_pyfunction!(stiction, m)?)?;
    m.add_function(wrap_pyfunction!(make_figures, m)?)?;
    Ok(())
}
