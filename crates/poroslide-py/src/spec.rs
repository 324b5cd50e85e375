//! Contact models from the Python arguments: a `model=` name or object, with the
//! numerical knobs of a config dict, as the CLI's `--model` builds them; the SI
//! model's ζ tables from a small cache.

use std::sync::{Arc, Mutex, OnceLock};

use poroslide::{numerical::NumericalModel, ContactModel, NumericalConfig};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{config_from_dict, invalid, model_error, solver_error};
use crate::models::PyModelSpec;

/// Models built so far, by configuration.
type ModelCache = Mutex<Vec<(NumericalConfig, Arc<NumericalModel>)>>;

/// The numerical model of a configuration given as a dict of `NumericalConfig`
/// fields (None: the default), from a small cache. Models keep no state, so the cache
/// changes no result, only the cost of building the ζ table.
pub fn model(py: Python<'_>, config: Option<&Bound<'_, PyDict>>) -> PyResult<Arc<NumericalModel>> {
    let config = match config {
        None => NumericalConfig::default(),
        Some(d) => config_from_dict(py, d)?,
    };
    cached(py, config)
}

/// The numerical model of a validated configuration, from the cache.
fn cached(py: Python<'_>, config: NumericalConfig) -> PyResult<Arc<NumericalModel>> {
    static CACHE: OnceLock<ModelCache> = OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(Vec::new()));
    if let Some((_, m)) = cache
        .lock()
        .map_err(|_| invalid(py, "model cache poisoned"))?
        .iter()
        .find(|(c, _)| *c == config)
    {
        return Ok(m.clone());
    }
    let built = py
        .detach(|| NumericalModel::new(config.clone()))
        .map_err(|e| solver_error(py, &e))?;
    let built = Arc::new(built);
    let mut guard = cache
        .lock()
        .map_err(|_| invalid(py, "model cache poisoned"))?;
    if guard.len() >= 16 {
        guard.remove(0);
    }
    guard.push((config, built.clone()));
    Ok(built)
}

/// A `model=` argument: a name, as the CLI's `--model` spells it, or a model
/// object (`poroslide.SIModel(...)`, … : a spec with its own settings).
pub enum ModelArg {
    /// `auto`, `numerical`/`si`, `free`, `circular`, `approx`/`approximate`
    /// (lower case).
    Name(String),
    /// The settings of a model object.
    Spec(poroslide::ModelSpec),
}

impl ModelArg {
    /// The argument from a Python value (a string or a `poroslide.ModelSpec`).
    pub fn extract(py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<Self> {
        if let Ok(spec) = value.cast::<PyModelSpec>() {
            return Ok(ModelArg::Spec(spec.get().spec.clone()));
        }
        if let Ok(name) = value.extract::<String>() {
            return Ok(ModelArg::Name(name.trim().to_ascii_lowercase()));
        }
        let t = value
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_else(|_| "?".into());
        Err(invalid(
            py,
            format!("model: expected a name ('si', 'free', 'approx', 'circular') or a model object (poroslide.SIModel, …), got {t}"),
        ))
    }

    /// The name, or the kind of a model object (for messages and reports).
    pub fn label(&self) -> String {
        match self {
            ModelArg::Name(n) => n.clone(),
            ModelArg::Spec(s) => s.name().to_string(),
        }
    }

    /// An optional argument, `None` as the SI model.
    pub fn or_default(py: Python<'_>, value: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        match value {
            Some(v) if !v.is_none() => Self::extract(py, v),
            _ => Ok(ModelArg::Name("numerical".into())),
        }
    }
}

/// The spec of a `model=` argument: a name as the CLI's `--model` builds it, with
/// the numerical knobs of `config` (the SI model's, and the free line's band and
/// scope); an object as it is (then `config` must be `None`: its settings are the
/// object's).
pub fn model_spec(
    py: Python<'_>,
    model: &ModelArg,
    config: Option<&Bound<'_, PyDict>>,
) -> PyResult<poroslide::ModelSpec> {
    use poroslide::ModelSpec;
    let name = match model {
        ModelArg::Spec(spec) => {
            if config.is_some() {
                return Err(invalid(
                    py,
                    "config: not used with a model object (its settings are the object's: poroslide.SIModel(edge_band=…))",
                ));
            }
            return Ok(spec.clone());
        }
        ModelArg::Name(name) => name.as_str(),
    };
    let numerical = || match config {
        None => Ok(NumericalConfig::default()),
        Some(d) => config_from_dict(py, d),
    };
    Ok(match name {
        "auto" | "numerical" | "si" => ModelSpec::Si(numerical()?),
        "free" => ModelSpec::Free(free_config(py, config)?),
        "circular" => ModelSpec::Circular,
        "approx" | "approximate" => ModelSpec::Approximate {
            steady_abar: None,
            si: numerical()?,
        },
        other => {
            return Err(invalid(
                py,
                format!("model: unknown model '{other}'; expected 'auto', 'numerical' (or 'si'), 'free', 'circular' or 'approx', or a model object"),
            ))
        }
    })
}

/// The model of a spec; the SI's (also the approximate law's steady radius) from
/// the cache of [`model`].
pub fn built(py: Python<'_>, spec: &poroslide::ModelSpec) -> PyResult<Arc<dyn ContactModel>> {
    use poroslide::{model::ApproximateModel, model::SteadySource, ModelSpec};
    Ok(match spec {
        ModelSpec::Si(c) => cached(py, c.clone())?,
        ModelSpec::Approximate {
            steady_abar: None,
            si,
        } => Arc::new(ApproximateModel::new(SteadySource::Model(cached(
            py,
            si.clone(),
        )?))),
        other => py
            .detach(|| other.build())
            .map_err(|e| model_error(py, &e))?,
    })
}

/// The free line's configuration from the numerical model's knobs (edge band and
/// scope; the rest the CLI's defaults), as `--model free` builds it.
pub fn free_config(
    py: Python<'_>,
    config: Option<&Bound<'_, PyDict>>,
) -> PyResult<poroslide::FreeConfig> {
    let numerical = match config {
        None => poroslide::NumericalConfig::default(),
        Some(d) => config_from_dict(py, d)?,
    };
    Ok(poroslide::FreeConfig {
        edge: numerical.edge,
        ..poroslide::FreeConfig::default()
    })
}
