//! Experiment files for `poroslide run` (and `run` of the Python package): film,
//! probe, load, model and one or more protocols (sequences of holds, slides and load
//! changes). The CLI reads them from TOML, the Python package from the dict of
//! `tomllib`; both deserialize into [`ExperimentFile`] and validate it with
//! [`ExperimentFile::validate`].
//!
//! ```toml
//! model = "circular"          # auto | numerical | free | circular | approx
//! points = 301                # samples per run, both ends included
//!
//! [film]                      # all optional: start from `preset`, override the rest
//! preset = "pdma"
//! thickness = "1.5um"
//! modulus = "27MPa"           # or shear_modulus + poisson_ratio
//! mobility = "9.2e-18"        # m^4/(N s); or permeability + viscosity
//!
//! [probe]
//! radius = "25.9mm"
//! load = "200mN"              # initial load
//!
//! [[segment]]                 # a single protocol ...
//! kind = "hold"
//! duration = "20s"
//!
//! [[segment]]
//! kind = "slide"
//! duration = "60s"
//! velocity = "10um/s"
//! load = "300mN"              # optional: load from this segment on
//! ```
//!
//! Optional top-level keys give the friction law of MODEL.md §11,
//! `Ft = c Ft_poro + A τ_i(v)`: `interfacial_stress = "20kPa"` (τ_0),
//! `interfacial_log_slope = "5kPa"` (β), `interfacial_reference_velocity = "1um/s"`
//! and `friction_prefactor = 1.0` (c); the CLI's options of the same names override
//! them.
//!
//! or several named protocols sharing film and model, as `[[run]]` tables each
//! with `name`, optional `initial_radius` and their own `[[run.segment]]` list.

use serde::Deserialize;

use super::{KeyPath, SchemaError};
use crate::limits::{self, Limit};
use crate::{
    dynamics::protocol::Segment, parse_quantity, physics::parameters::PAPER_LOAD_N,
    physics::parameters::PAPER_PROBE_RADIUS_M, units::QuantityKind, ContactSetup, Film,
    ParameterError, Protocol,
};

/// A quantity in the file: a string with a unit, or a bare number (SI).
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum QuantityText {
    /// A number with a unit, `"20s"`, `"10 um/s"` (or a bare number as text).
    Text(String),
    /// A bare number, SI.
    Number(f64),
}

type Q = QuantityText;

/// The `[film]` table: a preset and overrides (see [`crate::FilmSpec`]).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilmTable {
    preset: Option<String>,
    thickness: Option<Q>,
    modulus: Option<Q>,
    shear_modulus: Option<Q>,
    poisson_ratio: Option<Q>,
    mobility: Option<Q>,
    permeability: Option<Q>,
    viscosity: Option<Q>,
}

/// The `[probe]` table: radius and initial load.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeTable {
    radius: Option<Q>,
    load: Option<Q>,
}

/// One `[[segment]]`: a hold, a slide or a load change.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentTable {
    kind: String,
    duration: Option<Q>,
    velocity: Option<Q>,
    load: Option<Q>,
}

/// One named protocol, `[[run]]` with its `[[run.segment]]` list.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunTable {
    name: Option<String>,
    initial_radius: Option<Q>,
    segment: Vec<SegmentTable>,
}

/// An experiment file as written, before validation.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentFile {
    title: Option<String>,
    model: Option<String>,
    points: Option<i64>,
    steady_radius: Option<Q>,
    initial_radius: Option<Q>,
    interfacial_stress: Option<Q>,
    interfacial_log_slope: Option<Q>,
    interfacial_reference_velocity: Option<Q>,
    friction_prefactor: Option<Q>,
    film: Option<FilmTable>,
    probe: Option<ProbeTable>,
    segment: Option<Vec<SegmentTable>>,
    run: Option<Vec<RunTable>>,
}

/// A parsed, validated experiment file.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// Free text.
    pub title: Option<String>,
    /// Model name as written (`circular`, `approx`).
    pub model: Option<String>,
    /// Samples per run.
    pub points: Option<usize>,
    /// Steady radius for the approximate model, metres.
    pub steady_radius_m: Option<f64>,
    /// The friction law of MODEL.md §11 (keys `interfacial_stress`,
    /// `interfacial_log_slope`, `interfacial_reference_velocity`,
    /// `friction_prefactor`); `None` when the file has none of them.
    pub friction: Option<FrictionKeys>,
    /// Named protocols.
    pub runs: Vec<(String, Protocol)>,
}

/// The friction-law keys of an experiment file, each optional (MODEL.md §11).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrictionKeys {
    /// `interfacial_stress`: `τ_0`, Pa.
    pub interfacial_stress_pa: Option<f64>,
    /// `interfacial_log_slope`: `β`, Pa.
    pub interfacial_log_slope_pa: Option<f64>,
    /// `interfacial_reference_velocity`: `v_ref`, m/s.
    pub interfacial_reference_velocity_m_per_s: Option<f64>,
    /// `friction_prefactor`: `c`.
    pub friction_prefactor: Option<f64>,
}

/// A quantity of `kind` at `at` (whose last key names it in errors).
fn quantity(q: &Q, at: &KeyPath, key: &str, kind: QuantityKind) -> Result<f64, SchemaError> {
    match q {
        QuantityText::Number(v) if !v.is_finite() => Err(SchemaError::at(
            at.clone(),
            format!("'{key}' must be finite, got {v}"),
        )),
        QuantityText::Number(v) => Ok(*v),
        QuantityText::Text(s) => parse_quantity(s, kind)
            .map_err(|e| SchemaError::at(at.clone(), format!("'{key}': {e}"))),
    }
}

/// The quantity under the key `limit.name` of the table at `table`, read with its
/// unit and checked against its supported range ([`crate::limits`]).
fn limited(q: &Q, table: &KeyPath, limit: &'static Limit) -> Result<f64, SchemaError> {
    let key = limit.name;
    let value = match q {
        QuantityText::Number(v) => limit.check(*v),
        QuantityText::Text(s) => limit.parse(s),
    };
    value.map_err(|e| SchemaError::at(table.key(key), format!("'{key}': {e}")))
}

/// The range of the key `name` (every quantity key of the file has one).
fn range(name: &str) -> &'static Limit {
    limits::quantity_named(name).expect("every quantity key of the schema has a range")
}

/// The segments of one protocol; `list` is at `at`, `where_` names it in errors.
fn segments(
    list: &[SegmentTable],
    at: &KeyPath,
    where_: &str,
) -> Result<Vec<Segment>, SchemaError> {
    if list.is_empty() {
        return Err(SchemaError::file(format!("{where_} has no [[segment]]")));
    }
    let mut out = Vec::with_capacity(list.len());
    for (i, s) in list.iter().enumerate() {
        let table = at.index(i);
        // errors about the segment as a whole stand at its `kind`
        let here = |message: String| SchemaError::at(table.key("kind"), message);
        let kind = s.kind.as_str();
        let need = |q: &Option<Q>, key: &str| -> Result<Q, SchemaError> {
            q.clone()
                .ok_or_else(|| here(format!("a '{kind}' segment needs the key '{key}'")))
        };
        let load = match &s.load {
            Some(q) => Some(limited(q, &table, &limits::LOAD)?),
            None => None,
        };
        let segment = match kind {
            "hold" => {
                if s.velocity.is_some() {
                    return Err(here(
                        "a 'hold' segment has no velocity (use kind = \"slide\")".to_string(),
                    ));
                }
                let duration = need(&s.duration, "duration")?;
                Segment::hold(limited(&duration, &table, &limits::DURATION)?)
            }
            "slide" => {
                let duration = need(&s.duration, "duration")?;
                let duration = limited(&duration, &table, &limits::DURATION)?;
                let velocity = need(&s.velocity, "velocity")?;
                let velocity = limited(&velocity, &table, &limits::VELOCITY)?;
                Segment::slide(duration, velocity)
            }
            "load" => {
                if s.duration.is_some() || s.velocity.is_some() {
                    return Err(here(
                        "a 'load' segment is an instantaneous load change: only 'load' is allowed"
                            .to_string(),
                    ));
                }
                Segment::load_step(
                    load.ok_or_else(|| here("a 'load' segment needs the key 'load'".to_string()))?,
                )
            }
            other => {
                return Err(here(format!(
                    "unknown segment kind '{other}'; expected \"hold\", \"slide\" or \"load\""
                )))
            }
        };
        out.push(match load {
            Some(l) => segment.with_load(l),
            None => segment,
        });
    }
    Ok(out)
}

/// The film of the `[film]` table (the paper's PDMA film without one).
fn film(f: Option<&FilmTable>) -> Result<Film, SchemaError> {
    let Some(f) = f else {
        return Ok(Film::pdma());
    };
    let at = KeyPath::root().key("film");
    let limited_of =
        |q: &Option<Q>, key| q.as_ref().map(|q| limited(q, &at, range(key))).transpose();
    let spec = crate::FilmSpec {
        preset: f.preset.clone(),
        thickness_m: limited_of(&f.thickness, "thickness")?,
        modulus_pa: limited_of(&f.modulus, "modulus")?,
        shear_modulus_pa: limited_of(&f.shear_modulus, "shear_modulus")?,
        poisson_ratio: f
            .poisson_ratio
            .as_ref()
            .map(|q| {
                quantity(
                    q,
                    &at.key("poisson_ratio"),
                    "poisson_ratio",
                    QuantityKind::Dimensionless,
                )
            })
            .transpose()?,
        mobility_m4_per_n_s: limited_of(&f.mobility, "mobility")?,
        permeability_m2: limited_of(&f.permeability, "permeability")?,
        viscosity_pa_s: limited_of(&f.viscosity, "viscosity")?,
    };
    spec.resolve().map_err(|e| {
        if let ParameterError::PoissonRatio { .. } = e {
            return SchemaError::at(at.key("poisson_ratio"), format!("'poisson_ratio': {e}"));
        }
        SchemaError::file(match e {
            ParameterError::UnknownFilm { .. } => format!("[film] preset: {e}"),
            ParameterError::Conflict {
                first: "modulus", ..
            } => "[film] give either 'modulus' or 'shear_modulus' + 'poisson_ratio', not both"
                .to_string(),
            ParameterError::Conflict { .. } => {
                "[film] give either 'mobility' or 'permeability' + 'viscosity', not both"
                    .to_string()
            }
            ParameterError::Incomplete {
                given: "shear modulus" | "Poisson ratio",
                ..
            } => "[film] 'shear_modulus' and 'poisson_ratio' go together".to_string(),
            ParameterError::Incomplete { .. } => {
                "[film] 'permeability' and 'viscosity' go together".to_string()
            }
            e => format!("[film] {e}"),
        })
    })
}

impl ExperimentFile {
    /// Validate the file into its protocols and settings: every quantity parsed
    /// with its unit and checked, errors naming the key and where it stands.
    pub fn validate(self) -> Result<Experiment, SchemaError> {
        let root = KeyPath::root();
        let film = film(self.film.as_ref())?;
        let probe_at = root.key("probe");
        let (radius, load) = match &self.probe {
            Some(p) => (
                match &p.radius {
                    Some(q) => limited(q, &probe_at, &limits::RADIUS)?,
                    None => PAPER_PROBE_RADIUS_M,
                },
                match &p.load {
                    Some(q) => limited(q, &probe_at, &limits::LOAD)?,
                    None => PAPER_LOAD_N,
                },
            ),
            None => (PAPER_PROBE_RADIUS_M, PAPER_LOAD_N),
        };
        let setup = ContactSetup::new(film, radius, load)?;
        let default_initial = match &self.initial_radius {
            Some(q) => limited(q, &root, range("initial_radius"))?,
            None => 0.0,
        };
        let mut runs = Vec::new();
        match (&self.segment, &self.run) {
            (Some(_), Some(_)) => {
                return Err(SchemaError::file(
                    "use either top-level [[segment]] or [[run]] tables, not both",
                ))
            }
            (None, None) => {
                return Err(SchemaError::file(
                    "no protocol: add [[segment]] tables (or [[run]] tables with [[run.segment]])",
                ))
            }
            (Some(list), None) => runs.push((
                "run".to_string(),
                Protocol {
                    setup,
                    initial_radius_m: default_initial,
                    segments: segments(list, &root.key("segment"), "the file")?,
                },
            )),
            (None, Some(list)) => {
                for (i, r) in list.iter().enumerate() {
                    let at = root.key("run").index(i);
                    let name = r.name.clone().unwrap_or_else(|| format!("run{}", i + 1));
                    let initial = match &r.initial_radius {
                        Some(q) => limited(q, &at, range("initial_radius"))?,
                        None => default_initial,
                    };
                    let list = segments(&r.segment, &at.key("segment"), &format!("run '{name}'"))?;
                    runs.push((
                        name,
                        Protocol {
                            setup,
                            initial_radius_m: initial,
                            segments: list,
                        },
                    ));
                }
            }
        }
        let points = self
            .points
            .map(|n| {
                limits::POINTS
                    .check_signed(n)
                    .map_err(|e| SchemaError::at(root.key("points"), format!("'points': {e}")))
            })
            .transpose()?
            .map(|n| n as usize);
        let steady_radius_m = match &self.steady_radius {
            Some(q) => Some(limited(q, &root, range("steady_radius"))?),
            None => None,
        };
        let key = |q: &Option<Q>, key: &str| {
            q.as_ref()
                .map(|q| limited(q, &root, range(key)))
                .transpose()
        };
        let friction = FrictionKeys {
            interfacial_stress_pa: key(&self.interfacial_stress, "interfacial_stress")?,
            interfacial_log_slope_pa: key(&self.interfacial_log_slope, "interfacial_log_slope")?,
            interfacial_reference_velocity_m_per_s: key(
                &self.interfacial_reference_velocity,
                "interfacial_reference_velocity",
            )?,
            friction_prefactor: key(&self.friction_prefactor, "friction_prefactor")?,
        };
        let friction = (friction != FrictionKeys::default()).then_some(friction);
        Ok(Experiment {
            title: self.title,
            model: self.model,
            points,
            steady_radius_m,
            friction,
            runs,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn experiment(json: &str) -> Result<Experiment, SchemaError> {
        serde_json::from_str::<ExperimentFile>(json)
            .unwrap()
            .validate()
    }

    #[test]
    fn reads_the_dict_of_a_file() {
        let e = experiment(
            r#"{"points": 21, "probe": {"load": "100mN"}, "run": [{"name": "a",
                "segment": [{"kind": "hold", "duration": 20}, {"kind": "slide",
                "duration": "1min", "velocity": "10um/s"}]}]}"#,
        )
        .unwrap();
        assert_eq!(e.points, Some(21));
        let (name, p) = &e.runs[0];
        assert_eq!(name, "a");
        assert_eq!(p.setup.load_n(), 0.1);
        assert_eq!(p.segments[0].duration_s, 20.0);
        assert_eq!(p.segments[1].duration_s, 60.0);
    }

    #[test]
    fn errors_say_where_they_stand() {
        let e = experiment(r#"{"segment": [{"kind": "hold", "duration": "1s"}, {"kind": "slide", "duration": "5s"}]}"#)
            .unwrap_err();
        match e {
            SchemaError::Invalid { at, message } => {
                assert_eq!(at.to_string(), "segment[1].kind");
                assert!(message.contains("'velocity'"), "{message}");
            }
            e => panic!("{e}"),
        }
        let e = experiment(r#"{"film": {"thickness": "-1um"}, "segment": []}"#).unwrap_err();
        assert!(
            matches!(&e, SchemaError::Invalid { at, .. } if at.to_string() == "film.thickness"),
            "{e:?}"
        );
        let e = experiment(r#"{"points": 1, "segment": [{"kind": "hold", "duration": "1s"}]}"#)
            .unwrap_err();
        assert!(
            e.to_string()
                .contains("'points': expected a whole number from 2 to"),
            "{e}"
        );
    }
}
