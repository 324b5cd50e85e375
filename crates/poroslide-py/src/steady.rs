//! Steady sliding with the numerical model (MODEL.md §7), one Pe0 or a sweep.

use numpy::{PyArray1, PyReadonlyArray1};
use poroslide::{steady_sweep, ContactState, SteadyState};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{self, model_error};

/// `steady_one(pe0, config)`: the steady state as a dict with the CLI's JSON keys.
#[pyfunction]
#[pyo3(signature = (pe0, config = None))]
fn steady_one<'py>(
    py: Python<'py>,
    pe0: f64,
    config: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let model = convert::model(py, config)?;
    let s = py
        .detach(|| model.steady(pe0))
        .map_err(|e| convert::solver_error(py, &e))?;
    state_dict(py, &s)
}

fn state_dict<'py>(py: Python<'py>, s: &SteadyState) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("pe0", s.pe0)?;
    d.set_item("abar", s.abar)?;
    d.set_item("zeta", s.zeta)?;
    d.set_item("friction_ratio", s.friction_ratio)?;
    d.set_item("dissipation_integral", s.dissipation_integral)?;
    d.set_item("area_ratio", s.area_ratio)?;
    d.set_item("lift", s.lift)?;
    d.set_item("elastic_load", s.elastic_load)?;
    d.set_item("evaluations", s.evaluations)?;
    d.set_item("binding_angle", s.binding_angle)?;
    d.set_item("margin_slope", s.margin_slope)?;
    d.set_item("disconnected_branch", s.disconnected_branch)?;
    Ok(d)
}

/// `steady_many(pe0, config)`: columns (numpy arrays, CLI CSV names) of the steady
/// states at each Pe0, in the given order; GIL released, Ctrl-C between chunks.
#[pyfunction]
#[pyo3(signature = (pe0, config = None))]
fn steady_many<'py>(
    py: Python<'py>,
    pe0: PyReadonlyArray1<'py, f64>,
    config: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let model = convert::model(py, config)?;
    let values = pe0.as_slice()?.to_vec();
    let results = convert::sweep(py, values.len(), |interrupt| {
        steady_sweep(model.as_ref(), &values, &|| {}, interrupt)
    })?;
    let mut states: Vec<ContactState> = Vec::with_capacity(values.len());
    for r in results {
        states.push(r.map_err(|e| model_error(py, &e))?);
    }
    let d = PyDict::new(py);
    macro_rules! column {
        ($name:ident) => {
            d.set_item(
                stringify!($name),
                PyArray1::from_iter(py, states.iter().map(|s| s.$name)),
            )?;
        };
    }
    // numpy's missing value for what a state does not have
    macro_rules! optional {
        ($name:ident) => {
            d.set_item(
                stringify!($name),
                PyArray1::from_iter(py, states.iter().map(|s| s.$name.unwrap_or(f64::NAN))),
            )?;
        };
    }
    column!(pe0);
    column!(abar);
    column!(zeta);
    optional!(friction_ratio);
    optional!(dissipation_integral);
    column!(area_ratio);
    column!(lift);
    column!(elastic_load);
    column!(evaluations);
    optional!(binding_angle);
    optional!(margin_slope);
    column!(disconnected_branch);
    Ok(d)
}

/// `steady_free(pe0, config)`: columns of the free line's steady states (MODEL.md
/// §10) at each Pe0, in the given order, with the CLI's `steady --model free` CSV
/// names (no `margin_slope`: the free line has no single shape parameter); for one
/// value also the line, `contour_theta_deg` and `contour_rho_bar` (181 angles, as
/// `--json`). The CLI's parallel deterministic sweep; GIL released, Ctrl-C honoured.
#[pyfunction]
#[pyo3(signature = (pe0, config = None))]
fn steady_free<'py>(
    py: Python<'py>,
    pe0: PyReadonlyArray1<'py, f64>,
    config: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let model = crate::simulate::free_model(py, config)?;
    let values = pe0.as_slice()?.to_vec();
    let results = convert::sweep(py, values.len(), |interrupt| {
        steady_sweep(&model, &values, &|| {}, interrupt)
    })?;
    let mut states = Vec::with_capacity(values.len());
    for r in results {
        states.push(r.map_err(|e| model_error(py, &e))?);
    }
    let d = PyDict::new(py);
    let column = |name: &str, f: &dyn Fn(&ContactState) -> f64| -> PyResult<()> {
        d.set_item(name, PyArray1::from_iter(py, states.iter().map(f)))
    };
    column("pe0", &|s| s.pe0)?;
    column("abar", &|s| s.abar)?;
    column("zeta", &|s| s.zeta)?;
    column("friction_ratio", &|s| s.friction_ratio.unwrap_or(f64::NAN))?;
    column("dissipation_integral", &|s| {
        s.dissipation_integral.unwrap_or(f64::NAN)
    })?;
    column("area_ratio", &|s| s.area_ratio)?;
    column("lift", &|s| s.lift)?;
    column("elastic_load", &|s| s.elastic_load)?;
    d.set_item(
        "evaluations",
        PyArray1::from_iter(py, states.iter().map(|s| s.evaluations)),
    )?;
    column("binding_angle", &|s| s.binding_angle.unwrap_or(f64::NAN))?;
    d.set_item(
        "disconnected_branch",
        PyArray1::from_iter(py, states.iter().map(|_| false)),
    )?;
    column("front_radius_bar", &|s| s.front_radius_bar)?;
    column("rear_radius_bar", &|s| s.rear_radius_bar)?;
    column("detachment_angle_deg", &|s| s.detachment_angle_deg)?;
    column("dense_margin", &|s| s.dense_margin.unwrap_or(f64::NAN))?;
    if let [only] = states.as_slice() {
        let (theta, rho) = only.contour(181);
        d.set_item("contour_theta_deg", PyArray1::from_vec(py, theta))?;
        d.set_item("contour_rho_bar", PyArray1::from_vec(py, rho))?;
    }
    Ok(d)
}

/// `steady_friction(pe0, friction_ratio, area_ratio, setup_si, friction)`: the
/// friction law of MODEL.md §11 on steady states, the columns that `poroslide steady
/// --interfacial-stress …` adds (`contact_area_m2`, `ft_n`, `ft_poro_n`,
/// `ft_interfacial_n`, `ft_over_f`, `interfacial_share`), with the same checks (τ_i ≥ 0
/// at every velocity) and the same arithmetic.
#[pyfunction]
fn steady_friction<'py>(
    py: Python<'py>,
    pe0: PyReadonlyArray1<'py, f64>,
    friction_ratio: PyReadonlyArray1<'py, f64>,
    area_ratio: PyReadonlyArray1<'py, f64>,
    setup_si: (f64, f64, f64, f64, f64),
    friction: convert::FrictionTuple,
) -> PyResult<Bound<'py, PyDict>> {
    let (e0, modulus, mobility, radius, load) = setup_si;
    let setup = convert::setup(py, e0, modulus, mobility, radius, load)?;
    let law = convert::friction_law(py, Some(friction))?.unwrap_or_default();
    let scales = setup.scales();
    let (pe0, ratio, area) = (
        pe0.as_slice()?,
        friction_ratio.as_slice()?,
        area_ratio.as_slice()?,
    );
    let velocities: Vec<f64> = pe0.iter().map(|p| scales.velocity_for_peclet(*p)).collect();
    convert::check_friction(py, Some(&law), &velocities)?;
    let area0 = std::f64::consts::PI * scales.a0_m * scales.a0_m;
    let (mut a, mut ft, mut poro, mut inter, mut over, mut share) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    for ((&v, &r), &ar) in velocities.iter().zip(ratio).zip(area) {
        let area_m2 = ar * area0;
        let split = law.split(r * load, area_m2, v);
        let whole = law.friction_ratio(r, area_m2, v, load);
        a.push(area_m2);
        ft.push(whole * load);
        poro.push(split.poro_n);
        inter.push(split.interfacial_n);
        over.push(whole);
        share.push(if whole > 0.0 {
            split.interfacial_n / (whole * load)
        } else {
            0.0
        });
    }
    let d = PyDict::new(py);
    d.set_item("contact_area_m2", PyArray1::from_vec(py, a))?;
    d.set_item("ft_n", PyArray1::from_vec(py, ft))?;
    d.set_item("ft_poro_n", PyArray1::from_vec(py, poro))?;
    d.set_item("ft_interfacial_n", PyArray1::from_vec(py, inter))?;
    d.set_item("ft_over_f", PyArray1::from_vec(py, over))?;
    d.set_item("interfacial_share", PyArray1::from_vec(py, share))?;
    Ok(d)
}

/// `check_config(dict)`: validate a `NumericalConfig` (raises InvalidInputError).
#[pyfunction]
fn check_config(py: Python<'_>, config: &Bound<'_, PyDict>) -> PyResult<()> {
    convert::config_from_dict(py, config).map(|_| ())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(check_config, m)?)?;
    m.add_function(wrap_pyfunction!(steady_one, m)?)?;
    m.add_function(wrap_pyfunction!(steady_many, m)?)?;
    m.add_function(wrap_pyfunction!(steady_free, m)?)?;
    m.add_function(wrap_pyfunction!(steady_friction, m)?)?;
    Ok(())
}
