//! Film, probe and load (MODEL.md §1–§3) as Python classes over the library's
//! `Film` and `ContactSetup`: validation, scales, `describe`, and the report context.
//! Dimensional arguments are SI floats or strings with units (the CLI's parser);
//! `to_dict`/`from_dict` are the library's serde forms, so a field added there is a
//! key here.

use poroslide::context::SetupDescription;
use poroslide::physics::parameters::{ContactSetup, Film, FilmSpec, THIN_FILM_LIMIT};
use poroslide::ReportContext;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyType};
use serde_json::Value;

use crate::convert::{self, invalid, parameter_error};
use crate::frozen;

/// An optional [`convert::quantity`].
fn optional_quantity(
    py: Python<'_>,
    value: Option<&Bound<'_, PyAny>>,
    kind: &str,
    name: &str,
    sign: &str,
) -> PyResult<Option<f64>> {
    value
        .map(|v| convert::quantity(py, v, kind, name, sign))
        .transpose()
}

/// A float as Python's `repr` prints it (`1.5e-06`, not Rust's `1.5e-6`).
fn float_repr(py: Python<'_>, v: f64) -> PyResult<String> {
    Ok(PyFloat::new(py, v).repr()?.to_string())
}

/// A dict as a JSON value, through Python's `json` (the exact floats of `repr`).
fn json_value(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Value> {
    let text = py
        .import("json")?
        .call_method1("dumps", (d,))?
        .extract::<String>()?;
    serde_json::from_str(&text).map_err(|e| invalid(py, format!("setup: {e}")))
}

/// Refuse keys of `value` that the library's serialization of `example` does not
/// have (its deserialization goes through validated fields that ignore them).
fn refuse_unknown<T: serde::Serialize>(
    py: Python<'_>,
    what: &str,
    value: &Value,
    example: &T,
) -> PyResult<()> {
    let known = serde_json::to_value(example).map_err(|e| invalid(py, format!("{what}: {e}")))?;
    let (Some(given), Some(known)) = (value.as_object(), known.as_object()) else {
        return Err(invalid(py, format!("{what}: expected a dict")));
    };
    match given.keys().find(|k| !known.contains_key(*k)) {
        Some(k) => {
            let names: Vec<&str> = known.keys().map(String::as_str).collect();
            Err(invalid(
                py,
                format!("{what}: unknown field `{k}`, expected {}", names.join(", ")),
            ))
        }
        None => Ok(()),
    }
}

/// A thin poroelastic film (MODEL.md §1): thickness ``e0`` (m), drained
/// oedometric modulus ``E`` (Pa) and hydraulic mobility ``κ = k/η`` (m⁴/(N·s)).
///
/// ``Film(thickness, modulus, mobility)`` takes SI floats or strings with units.
/// ``Film.pdma()`` is the paper's PDMA film (e0 = 1.5 µm, E ≈ 27.3 MPa,
/// κ ≈ 9.19e-18 m⁴/(N·s), from a0 = 138 µm, τ = 19 s at 200 mN on R = 25.9 mm).
/// :meth:`Film.from_spec` accepts the CLI's alternatives: a shear modulus and a
/// Poisson ratio instead of E, a permeability and a viscosity instead of κ, and
/// overrides of a preset.
///
/// Frozen, hashable, picklable; ``==`` compares the three values (not the label).
/// ``to_dict()`` is the library's ``Film`` (``thickness_m``, ``modulus_pa``,
/// ``mobility_m4_per_n_s``) with the ``label``; :meth:`from_dict` reads it back.
#[pyclass(frozen, eq, hash, module = "poroslide", name = "Film")]
pub struct PyFilm {
    pub film: Film,
    label: String,
}

// a film is its properties: the label says where they come from
frozen::value_identity!(PyFilm, film, hash);

impl PyFilm {
    /// The film of a resolved spec, labelled as the CLI's `describe` labels it.
    fn of_spec(py: Python<'_>, spec: &FilmSpec) -> PyResult<Self> {
        let film = spec.resolve().map_err(|e| parameter_error(py, &e))?;
        let preset = spec.preset_name().to_uppercase();
        let label = if spec.is_customised() {
            format!("custom (from {preset} with overrides)")
        } else {
            format!("{preset} (built-in)")
        };
        Ok(PyFilm { film, label })
    }
}

#[pymethods]
impl PyFilm {
    #[new]
    #[pyo3(signature = (thickness, modulus, mobility, *, label = "custom".to_string()))]
    fn new(
        py: Python<'_>,
        thickness: &Bound<'_, PyAny>,
        modulus: &Bound<'_, PyAny>,
        mobility: &Bound<'_, PyAny>,
        label: String,
    ) -> PyResult<Self> {
        let film = Film::new(
            convert::quantity(py, thickness, "length", "thickness", "positive")?,
            convert::quantity(py, modulus, "pressure", "modulus", "positive")?,
            convert::quantity(py, mobility, "mobility", "mobility", "positive")?,
        )
        .map_err(|e| parameter_error(py, &e))?;
        Ok(PyFilm { film, label })
    }

    /// The paper's PDMA film (the CLI's ``--film pdma``, the default).
    ///
    /// Returns
    /// -------
    /// Film
    #[classmethod]
    fn pdma(_cls: &Bound<'_, PyType>, py: Python<'_>) -> PyResult<Self> {
        Self::of_spec(py, &FilmSpec::default())
    }

    /// A preset film with overrides, exactly as the CLI's ``--film``,
    /// ``--thickness``, ``--modulus``, ``--shear-modulus`` + ``--poisson-ratio``,
    /// ``--mobility``, ``--permeability`` + ``--viscosity``.
    ///
    /// E from a shear modulus G and a Poisson ratio ν is the oedometric modulus
    /// 2G(1−ν)/(1−2ν); κ from a permeability k (m²) and viscosity η (Pa·s) is k/η.
    ///
    /// Parameters
    /// ----------
    /// preset : str, default "pdma"
    ///     The built-in film to start from.
    /// thickness, modulus, shear_modulus, mobility, permeability, viscosity : float or str, optional
    ///     Overrides, SI floats or strings with units.
    /// poisson_ratio : float, optional
    ///     The drained Poisson ratio, with ``shear_modulus``.
    ///
    /// Returns
    /// -------
    /// Film
    #[classmethod]
    #[pyo3(signature = (preset = "pdma".to_string(), *, thickness = None, modulus = None, shear_modulus = None, poisson_ratio = None, mobility = None, permeability = None, viscosity = None))]
    #[allow(clippy::too_many_arguments)]
    fn from_spec(
        _cls: &Bound<'_, PyType>,
        py: Python<'_>,
        preset: String,
        thickness: Option<&Bound<'_, PyAny>>,
        modulus: Option<&Bound<'_, PyAny>>,
        shear_modulus: Option<&Bound<'_, PyAny>>,
        poisson_ratio: Option<&Bound<'_, PyAny>>,
        mobility: Option<&Bound<'_, PyAny>>,
        permeability: Option<&Bound<'_, PyAny>>,
        viscosity: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let positive = "positive";
        let spec = FilmSpec {
            preset: Some(preset),
            thickness_m: optional_quantity(py, thickness, "length", "thickness", positive)?,
            modulus_pa: optional_quantity(py, modulus, "pressure", "modulus", positive)?,
            shear_modulus_pa: optional_quantity(
                py,
                shear_modulus,
                "pressure",
                "shear_modulus",
                positive,
            )?,
            poisson_ratio: optional_quantity(
                py,
                poisson_ratio,
                "dimensionless",
                "poisson_ratio",
                "any",
            )?,
            mobility_m4_per_n_s: optional_quantity(py, mobility, "mobility", "mobility", positive)?,
            permeability_m2: optional_quantity(
                py,
                permeability,
                "permeability",
                "permeability",
                positive,
            )?,
            viscosity_pa_s: optional_quantity(py, viscosity, "viscosity", "viscosity", positive)?,
        };
        Self::of_spec(py, &spec)
    }

    /// Swollen thickness ``e0``, m.
    #[getter]
    fn thickness(&self) -> f64 {
        self.film.thickness_m()
    }

    /// Drained oedometric modulus ``E``, Pa.
    #[getter]
    fn modulus(&self) -> f64 {
        self.film.modulus_pa()
    }

    /// Hydraulic mobility ``κ``, m⁴/(N·s).
    #[getter]
    fn mobility(&self) -> f64 {
        self.film.mobility_m4_per_n_s()
    }

    /// Where the film comes from (``"PDMA (built-in)"``, ``"custom"``, …), as
    /// ``describe`` prints it.
    #[getter]
    fn label(&self) -> String {
        self.label.clone()
    }

    /// The library's ``Film`` fields and the ``label``.
    ///
    /// Returns
    /// -------
    /// dict
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let d = convert::serialized(py, &self.film)?;
        d.bind(py).set_item("label", &self.label)?;
        Ok(d)
    }

    /// The film of a dict as :meth:`to_dict` returns it (``label`` optional,
    /// default ``"custom"``), validated by the library; unknown keys are refused.
    ///
    /// Parameters
    /// ----------
    /// d : dict
    ///
    /// Returns
    /// -------
    /// Film
    #[classmethod]
    fn from_dict(
        _cls: &Bound<'_, PyType>,
        py: Python<'_>,
        d: &Bound<'_, PyDict>,
    ) -> PyResult<Self> {
        let mut value = json_value(py, d)?;
        let label = match value.as_object_mut().and_then(|m| m.remove("label")) {
            None => "custom".to_string(),
            Some(Value::String(s)) => s,
            Some(other) => {
                return Err(invalid(
                    py,
                    format!("film: label: expected a string, got {other}"),
                ))
            }
        };
        refuse_unknown(py, "film", &value, &Film::pdma())?;
        let film: Film =
            serde_json::from_value(value).map_err(|e| invalid(py, format!("film: {e}")))?;
        Ok(PyFilm { film, label })
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Film(thickness={}, modulus={}, mobility={})  # {}",
            float_repr(py, self.thickness())?,
            float_repr(py, self.modulus())?,
            float_repr(py, self.mobility())?,
            self.label
        ))
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> frozen::Reduced<'py> {
        frozen::reduce(py, "Film", self.to_dict(py)?)
    }
}

/// A rigid sphere of radius ``R`` pressed with load ``F`` on a film (MODEL.md §2):
/// the library's ``ContactSetup``.
///
/// ``Contact(film=Film.pdma(), radius="25.9mm", load="200mN")`` — the defaults are
/// the paper's experiment. Attributes are SI floats: ``a0`` (equilibrium contact
/// radius, m), ``tau`` (poroelastic time, s), ``pressure_scale`` (Pa), ``radius``,
/// ``load``, ``film``.
///
/// Frozen, hashable, picklable. ``to_dict()`` is the library's ``ContactSetup``
/// (``film``, ``radius_m``, ``load_n``: the ``setup`` of a JSON report's
/// ``context``, with the film's ``label``); :meth:`from_dict` reads it back.
#[pyclass(frozen, eq, hash, module = "poroslide", name = "Contact")]
pub struct PyContact {
    pub setup: ContactSetup,
    film: Py<PyFilm>,
}

frozen::value_identity!(PyContact, setup, hash);

impl PyContact {
    /// The setup of `film` (a `poroslide.Film`) at `radius_m` and `load_n`.
    fn of(py: Python<'_>, film: Py<PyFilm>, radius_m: f64, load_n: f64) -> PyResult<Self> {
        let setup = ContactSetup::new(film.get().film, radius_m, load_n)
            .map_err(|e| parameter_error(py, &e))?;
        Ok(PyContact { setup, film })
    }

    /// Film, probe and load as SI floats: (e0, E, κ, R, F).
    pub fn si(&self) -> (f64, f64, f64, f64, f64) {
        let f = self.setup.film();
        (
            f.thickness_m(),
            f.modulus_pa(),
            f.mobility_m4_per_n_s(),
            self.setup.radius_m(),
            self.setup.load_n(),
        )
    }
}

#[pymethods]
impl PyContact {
    #[new]
    #[pyo3(signature = (film = None, radius = None, load = None))]
    fn new(
        py: Python<'_>,
        film: Option<&Bound<'_, PyAny>>,
        radius: Option<&Bound<'_, PyAny>>,
        load: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let film = match film {
            None => Py::new(py, PyFilm::of_spec(py, &FilmSpec::default())?)?,
            Some(f) => f
                .cast::<PyFilm>()
                .map_err(|_| {
                    let t = f
                        .get_type()
                        .name()
                        .map(|n| n.to_string())
                        .unwrap_or_default();
                    invalid(py, format!("film: expected a poroslide.Film, got {t}"))
                })?
                .clone()
                .unbind(),
        };
        let paper = ContactSetup::paper_default();
        let r = match radius {
            Some(r) => convert::quantity(py, r, "length", "radius", "positive")?,
            None => paper.radius_m(),
        };
        let f = match load {
            Some(f) => convert::quantity(py, f, "force", "load", "positive")?,
            None => paper.load_n(),
        };
        Self::of(py, film, r, f)
    }

    /// The paper's experiment: PDMA film, R = 25.9 mm, F = 200 mN.
    ///
    /// Returns
    /// -------
    /// Contact
    #[classmethod]
    fn paper(_cls: &Bound<'_, PyType>, py: Python<'_>) -> PyResult<Self> {
        Self::new(py, None, None, None)
    }

    /// The film.
    #[getter]
    fn film(&self, py: Python<'_>) -> Py<PyFilm> {
        self.film.clone_ref(py)
    }

    /// Probe radius ``R``, m.
    #[getter]
    fn radius(&self) -> f64 {
        self.setup.radius_m()
    }

    /// Normal load ``F``, N.
    #[getter]
    fn load(&self) -> f64 {
        self.setup.load_n()
    }

    /// Equilibrium contact radius ``a0`` (P13), m.
    #[getter]
    fn a0(&self) -> f64 {
        self.setup.scales().a0_m
    }

    /// Poroelastic time ``τ`` (P14), s.
    #[getter]
    fn tau(&self) -> f64 {
        self.setup.scales().tau_s
    }

    /// Pressure scale ``2F/(π a0²)``, Pa.
    #[getter]
    fn pressure_scale(&self) -> f64 {
        self.setup.scales().pressure_scale_pa
    }

    /// The same film and probe under another load.
    ///
    /// Parameters
    /// ----------
    /// load : float or str
    ///
    /// Returns
    /// -------
    /// Contact
    fn with_load(&self, py: Python<'_>, load: &Bound<'_, PyAny>) -> PyResult<Self> {
        let f = convert::quantity(py, load, "force", "load", "positive")?;
        Self::of(py, self.film.clone_ref(py), self.setup.radius_m(), f)
    }

    /// The Péclet number Pe0 = τ v / a0 of sliding at ``velocity`` (MODEL.md §3).
    ///
    /// Parameters
    /// ----------
    /// velocity : float or str
    ///
    /// Returns
    /// -------
    /// float
    fn peclet(&self, py: Python<'_>, velocity: &Bound<'_, PyAny>) -> PyResult<f64> {
        let v = convert::quantity(py, velocity, "velocity", "velocity", "non-negative")?;
        Ok(self.setup.scales().peclet(v))
    }

    /// The sliding velocity (m/s) of Péclet number ``pe0``: v = Pe0 a0 / τ.
    ///
    /// Parameters
    /// ----------
    /// pe0 : float
    ///
    /// Returns
    /// -------
    /// float
    fn velocity_for_peclet(&self, py: Python<'_>, pe0: &Bound<'_, PyAny>) -> PyResult<f64> {
        let p = convert::quantity(py, pe0, "dimensionless", "pe0", "non-negative")?;
        Ok(self.setup.scales().velocity_for_peclet(p))
    }

    /// Film, probe and load as SI floats, as the native functions take them.
    fn _args(&self) -> (f64, f64, f64, f64, f64) {
        self.si()
    }

    /// The CLI's warnings about this setup (a film not thin compared to a0).
    ///
    /// Returns
    /// -------
    /// list of str
    fn warnings(&self) -> Vec<String> {
        setup_warnings(&self.setup)
    }

    /// The scales, exactly as ``poroslide describe --json`` (MODEL.md §2–§3): see
    /// :func:`poroslide.describe`; with a ``velocity`` also ``pe0``.
    ///
    /// Parameters
    /// ----------
    /// velocity : float or str, optional
    ///
    /// Returns
    /// -------
    /// dict
    #[pyo3(signature = (velocity = None))]
    fn describe<'py>(
        &self,
        py: Python<'py>,
        velocity: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        Ok(self._describe(py, velocity)?.0)
    }

    /// The scales and the CLI's warnings of ``poroslide describe``.
    #[pyo3(signature = (velocity = None))]
    fn _describe<'py>(
        &self,
        py: Python<'py>,
        velocity: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Bound<'py, PyDict>, Vec<String>)> {
        let velocity = optional_quantity(py, velocity, "velocity", "velocity", "positive")?;
        let setup = &self.setup;
        let s = setup.scales();
        let pe0 = velocity.map(|v| s.peclet(v));
        let mut warnings = setup_warnings(setup);
        if let Some(p) = pe0 {
            // the tension of the SI model's steady state (default settings), as the CLI
            let model = poroslide::numerical::NumericalModel::new(Default::default())
                .map_err(|e| crate::convert::solver_error(py, &e))?;
            warnings.extend(poroslide::model::steady_cavitation_warning(
                &model,
                p,
                Some(s.pressure_scale_pa),
            ));
        }
        let d = SetupDescription::new(setup, &self.film.get().label, velocity);
        Ok((convert::ordered(py, &d)?, warnings))
    }

    /// The library's ``ContactSetup`` (``film``, ``radius_m``, ``load_n``), the
    /// film with its ``label``.
    ///
    /// Returns
    /// -------
    /// dict
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let d = convert::serialized(py, &self.setup)?;
        d.bind(py).set_item("film", self.film.get().to_dict(py)?)?;
        Ok(d)
    }

    /// The setup of a dict as :meth:`to_dict` returns it (or a JSON report's
    /// ``context.setup``), validated by the library; unknown keys are refused.
    ///
    /// Parameters
    /// ----------
    /// d : dict
    ///
    /// Returns
    /// -------
    /// Contact
    #[classmethod]
    fn from_dict(cls: &Bound<'_, PyType>, py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let film = match d.get_item("film")? {
            Some(f) => {
                let f = f
                    .cast::<PyDict>()
                    .map_err(|_| invalid(py, "setup: film: expected a dict"))?;
                PyFilm::from_dict(&cls.py().get_type::<PyFilm>(), py, f)?
            }
            None => return Err(invalid(py, "setup: missing field `film`")),
        };
        let rest = d.copy()?;
        rest.set_item("film", convert::serialized(py, &film.film)?)?;
        let value = json_value(py, &rest)?;
        refuse_unknown(py, "setup", &value, &ContactSetup::paper_default())?;
        let setup: ContactSetup =
            serde_json::from_value(value).map_err(|e| invalid(py, format!("setup: {e}")))?;
        Ok(PyContact {
            setup,
            film: Py::new(py, film)?,
        })
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let format = |v: f64| -> PyResult<String> {
            py.import("builtins")?
                .call_method1("format", (v, ".4g"))?
                .extract::<String>()
        };
        Ok(format!(
            "Contact(film={}, radius={}, load={})  # a0 = {} m, tau = {} s",
            self.film.get().__repr__(py)?,
            float_repr(py, self.radius())?,
            float_repr(py, self.load())?,
            format(self.a0())?,
            format(self.tau())?
        ))
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> frozen::Reduced<'py> {
        frozen::reduce(py, "Contact", self.to_dict(py)?)
    }
}

/// The CLI's warnings about a setup (film not thin compared to the contact).
pub fn setup_warnings(setup: &ContactSetup) -> Vec<String> {
    let ratio = setup.film().thickness_m() / setup.scales().a0_m;
    if ratio > THIN_FILM_LIMIT {
        vec![format!(
            "the film is not thin compared to the contact: e0/a0 = {ratio:.3} > {THIN_FILM_LIMIT}; the thin-film model assumes e0 << a0"
        )]
    } else {
        Vec::new()
    }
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
        Some((e0, e, k, r, f)) => Some(convert::setup(py, e0, e, k, r, f)?),
        None => None,
    };
    let spec = crate::spec::model_spec(py, &crate::spec::ModelArg::or_default(py, model)?, config)?;
    let mut context = ReportContext::new(setup.as_ref(), spec);
    context.friction = convert::friction_law(py, friction)?;
    context.velocity_m_per_s = velocity;
    context.static_time_s = static_time;
    convert::serialized(py, &context)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(report_context, m)?)?;
    m.add_function(wrap_pyfunction!(convert::quantity, m)?)?;
    m.add_class::<PyFilm>()?;
    m.add_class::<PyContact>()?;
    Ok(())
}
