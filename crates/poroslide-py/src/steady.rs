//! Steady sliding with any contact model (MODEL.md §5–§7, §10), one Pe0 or a sweep.

use numpy::{PyArray1, PyReadonlyArray1};
use std::sync::Arc;

use poroslide::context::SteadyOnSetup;
use poroslide::dynamics::stiction::StictionRow;
use poroslide::model::{cavitation_reports, CavitationReport};
use poroslide::{steady_sweep, ContactModel, ContactState};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{self, model_error};

/// Film, probe and load as SI floats: (e0, E, κ, R, F).
type SetupTuple = (f64, f64, f64, f64, f64);
use crate::models::PyContactState;

/// `steady_states(pe0, model, config)`: the columns of `poroslide steady` (the
/// CLI's CSV names, every model the same: numpy arrays, lists with None where a
/// model has no value) of the steady states at each Pe0, in the given order, with
/// `states` (the `ContactState` objects) and `model` (the model's spec as a dict);
/// for one value also the contact line, `contour_theta_deg` and `contour_rho_bar`
/// (181 angles, as `--json`). `model`: a name (`numerical`/`si`, `free`,
/// `approx`, `circular`, with the knobs of `config`) or a model object. The CLI's
/// parallel deterministic sweep; GIL released, Ctrl-C between chunks.
///
/// With `cavitation`, also the columns of [`CavitationReport`] (MODEL.md §4: the most
/// tensile contact stress and the lowest pore pressure over the contact, where they
/// sit, and in MPa on `pressure_scale_pa` where given), as `steady --cavitation`.
///
/// With `on = (setup_si, velocity_m_per_s)` (the velocity of each Pe0 on that film,
/// probe and load), also `dimensional`: the columns of the library's
/// `SteadyOnSetup` (`poroslide steady --velocity`).
#[pyfunction]
#[pyo3(signature = (pe0, model = None, config = None, cavitation = false, pressure_scale_pa = None, on = None))]
fn steady_states<'py>(
    py: Python<'py>,
    pe0: PyReadonlyArray1<'py, f64>,
    model: Option<&Bound<'py, PyAny>>,
    config: Option<&Bound<'py, PyDict>>,
    cavitation: bool,
    pressure_scale_pa: Option<f64>,
    on: Option<(SetupTuple, PyReadonlyArray1<'py, f64>)>,
) -> PyResult<Py<PyDict>> {
    let spec = crate::spec::model_spec(py, &crate::spec::ModelArg::or_default(py, model)?, config)?;
    let model: Arc<dyn ContactModel> = crate::spec::built(py, &spec)?;
    let values = pe0.as_slice()?.to_vec();
    crate::simulate::check_peclet_values(py, &values)?;
    let results = convert::sweep(py, values.len(), |interrupt| {
        steady_sweep(model.as_ref(), &values, &|| {}, interrupt)
    })?;
    let mut states: Vec<ContactState> = Vec::with_capacity(values.len());
    for r in results {
        states.push(r.map_err(|e| model_error(py, &e))?);
    }
    let d = convert::columns(py, &states)?;
    let d = d.bind(py);
    if cavitation {
        let reports = py.detach(|| cavitation_reports(model.as_ref(), &states, pressure_scale_pa));
        let reports = reports
            .into_iter()
            .collect::<Result<Vec<CavitationReport>, _>>()
            .map_err(|e| model_error(py, &e))?;
        let columns = convert::columns(py, &reports)?;
        for (k, v) in columns.bind(py).iter() {
            d.set_item(k, v)?;
        }
    }
    if let Some(((e0, modulus, mobility, radius, load), velocities)) = on {
        let setup = convert::setup(py, e0, modulus, mobility, radius, load)?;
        let velocities = velocities.as_slice()?;
        if velocities.len() != states.len() {
            return Err(convert::invalid(
                py,
                format!(
                    "velocity: {} values for {} states",
                    velocities.len(),
                    states.len()
                ),
            ));
        }
        let rows = states
            .iter()
            .zip(velocities)
            .map(|(s, &v)| SteadyOnSetup::new(s, &setup, v))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| model_error(py, &e))?;
        d.set_item("dimensional", convert::columns(py, &rows)?)?;
    }
    if let [only] = states.as_slice() {
        let (theta, rho) = only.contour(181);
        d.set_item("contour_theta_deg", PyArray1::from_vec(py, theta))?;
        d.set_item("contour_rho_bar", PyArray1::from_vec(py, rho))?;
    }
    d.set_item("model", convert::serialized(py, &spec)?)?;
    let objects = PyList::empty(py);
    for state in states {
        objects.append(Py::new(py, PyContactState { state })?)?;
    }
    d.set_item("states", objects)?;
    Ok(d.clone().unbind())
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
    setup_si: SetupTuple,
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
    let (mut a, mut ft, mut poro, mut inter, mut over, mut share) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    for ((&v, &r), &ar) in velocities.iter().zip(ratio).zip(area) {
        let f = law.of_state(r, ar, scales.a0_m, v, load);
        a.push(f.contact_area_m2);
        ft.push(f.ft_n);
        poro.push(f.split.poro_n);
        inter.push(f.split.interfacial_n);
        over.push(f.ft_over_f);
        share.push(f.interfacial_share);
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

/// The columns of a table of the library in their serde order (the CLI's CSV
/// header), read from its row type so that a new field appears without an edit
/// here: `"state"` the `ContactState` (`poroslide steady`, every model: a state of
/// the circular model serializes every field), `"cavitation"` the `CavitationReport`
/// (`--cavitation`), `"steady_on_setup"` the `SteadyOnSetup` (`steady --velocity`),
/// `"stiction"` the `StictionRow` (`poroslide stiction-map`),
/// `"sample"` a protocol's `Sample` (`poroslide slide`), `"sample_friction"` the
/// same with the friction law's parts.
#[pyfunction]
fn fields(py: Python<'_>, table: &str) -> PyResult<Vec<String>> {
    let order = match table {
        "state" => {
            let state = poroslide::model::CircularModel
                .steady(1.0)
                .map_err(|e| model_error(py, &e))?;
            convert::serde_order(&state)
        }
        "cavitation" => convert::serde_order(&CavitationReport::default()),
        "stiction" => convert::serde_order(&StictionRow::default()),
        "steady_on_setup" => convert::serde_order(&SteadyOnSetup::default()),
        "sample" => convert::serde_order(&crate::protocol_report::sample_template(false)),
        "sample_friction" => convert::serde_order(&crate::protocol_report::sample_template(true)),
        other => {
            return Err(convert::invalid(
                py,
                format!("fields: unknown table '{other}'; expected state, cavitation, steady_on_setup, stiction, sample or sample_friction"),
            ))
        }
    };
    order.map_err(|e| convert::invalid(py, format!("serialization: {e}")))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(fields, m)?)?;
    m.add_function(wrap_pyfunction!(check_config, m)?)?;
    m.add_function(wrap_pyfunction!(steady_states, m)?)?;
    m.add_function(wrap_pyfunction!(steady_friction, m)?)?;
    Ok(())
}
