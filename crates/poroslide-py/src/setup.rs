//! Film, probe and load (MODEL.md §1–§3): validation, scales, `describe`, and the
//! closed forms of indentation (§5).

use poroslide::{physics::parameters::THIN_FILM_LIMIT, FilmSpec, ReportContext};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{self, invalid, parameter_error, setup};

/// `film(spec)`: (thickness_m, modulus_pa, mobility) resolved from a dict of
/// `FilmSpec` fields (preset, thickness_m, modulus_pa, shear_modulus_pa,
/// poisson_ratio, mobility_m4_per_n_s, permeability_m2, viscosity_pa_s).
#[pyfunction]
fn film(py: Python<'_>, spec: &Bound<'_, PyDict>) -> PyResult<(f64, f64, f64)> {
    let json = py
        .import("json")?
        .call_method1("dumps", (spec,))?
        .extract::<String>()?;
    let spec: FilmSpec =
        serde_json::from_str(&json).map_err(|e| invalid(py, format!("film: {e}")))?;
    let f = spec.resolve().map_err(|e| parameter_error(py, &e))?;
    Ok((f.thickness_m(), f.modulus_pa(), f.mobility_m4_per_n_s()))
}

/// `scales(e0, E, κ, R, F)`: (a0_m, tau_s, pressure_scale_pa), with the setup
/// validated (MODEL.md §2).
#[pyfunction]
fn scales(
    py: Python<'_>,
    thickness_m: f64,
    modulus_pa: f64,
    mobility: f64,
    radius_m: f64,
    load_n: f64,
) -> PyResult<(f64, f64, f64)> {
    let s = setup(py, thickness_m, modulus_pa, mobility, radius_m, load_n)?.scales();
    Ok((s.a0_m, s.tau_s, s.pressure_scale_pa))
}

/// The warnings the CLI prints for a setup (film not thin compared to the contact).
#[pyfunction]
fn setup_warnings(
    py: Python<'_>,
    thickness_m: f64,
    modulus_pa: f64,
    mobility: f64,
    radius_m: f64,
    load_n: f64,
) -> PyResult<Vec<String>> {
    let s = setup(py, thickness_m, modulus_pa, mobility, radius_m, load_n)?;
    let ratio = s.film().thickness_m() / s.scales().a0_m;
    Ok(if ratio > THIN_FILM_LIMIT {
        vec![format!(
            "the film is not thin compared to the contact: e0/a0 = {ratio:.3} > {THIN_FILM_LIMIT}; the thin-film model assumes e0 << a0"
        )]
    } else {
        Vec::new()
    })
}

/// `report_context(setup_si, model, config, friction, velocity, static_time)`: the
/// `context` of the CLI's `steady`, `field` and `stiction-map` JSON, as a
/// dict: `units` (`reduced` without a setup), `setup` and `scales` (None in reduced
/// units), `model` (the spec of `model`, a name with the knobs of `config` or a
/// model object), and `friction`, `velocity_m_per_s`, `static_time_s` where given.
#[pyfunction]
#[pyo3(signature = (setup_si, model = None, config = None, friction = None, velocity = None, static_time = None))]
fn report_context(
    py: Python<'_>,
    setup_si: Option<(f64, f64, f64, f64, f64)>,
    model: Option<&Bound<'_, PyAny>>,
    config: Option<&Bound<'_, PyDict>>,
    friction: Option<convert::FrictionTuple>,
    velocity: Option<f64>,
    static_time: Option<f64>,
) -> PyResult<Py<PyAny>> {
    let setup = match setup_si {
        Some((e0, e, k, r, f)) => Some(setup(py, e0, e, k, r, f)?),
        None => None,
    };
    let spec = convert::model_spec(py, &convert::ModelArg::or_default(py, model)?, config)?;
    let mut context = ReportContext::new(setup.as_ref(), spec);
    context.friction = convert::friction_law(py, friction)?;
    context.velocity_m_per_s = velocity;
    context.static_time_s = static_time;
    convert::serialized(py, &context)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(report_context, m)?)?;
    m.add_function(wrap_pyfunction!(convert::quantity, m)?)?;
    m.add_function(wrap_pyfunction!(film, m)?)?;
    m.add_function(wrap_pyfunction!(scales, m)?)?;
    m.add_function(wrap_pyfunction!(setup_warnings, m)?)?;
    Ok(())
}
