//! Experiment files for `poroslide run`: film, probe, load, model and one or more
//! protocols (sequences of holds, slides and load changes) in TOML.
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

use std::path::Path;

use anyhow::{anyhow, bail, Context};
use poroslide::{
    parse_quantity, ContactSetup, Film, ParameterError, Protocol, QuantityKind, Segment,
    PAPER_LOAD_N, PAPER_PROBE_RADIUS_M,
};
use serde::Deserialize;
use toml::Spanned;

/// A quantity in the file: a string with a unit, or a bare number (SI).
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
enum QuantityText {
    Text(String),
    Number(f64),
}

type Q = Spanned<QuantityText>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileFilm {
    preset: Option<String>,
    thickness: Option<Q>,
    modulus: Option<Q>,
    shear_modulus: Option<Q>,
    poisson_ratio: Option<Q>,
    mobility: Option<Q>,
    permeability: Option<Q>,
    viscosity: Option<Q>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileProbe {
    radius: Option<Q>,
    load: Option<Q>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSegment {
    kind: Spanned<String>,
    duration: Option<Q>,
    velocity: Option<Q>,
    load: Option<Q>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileRun {
    name: Option<String>,
    initial_radius: Option<Q>,
    segment: Vec<FileSegment>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileExperiment {
    title: Option<String>,
    model: Option<Spanned<String>>,
    points: Option<Spanned<i64>>,
    steady_radius: Option<Q>,
    initial_radius: Option<Q>,
    interfacial_stress: Option<Q>,
    interfacial_log_slope: Option<Q>,
    interfacial_reference_velocity: Option<Q>,
    friction_prefactor: Option<Q>,
    film: Option<FileFilm>,
    probe: Option<FileProbe>,
    segment: Option<Vec<FileSegment>>,
    run: Option<Vec<FileRun>>,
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

struct Reader<'a> {
    file: &'a str,
    text: &'a str,
}

impl Reader<'_> {
    fn line_of(&self, offset: usize) -> usize {
        self.text[..offset.min(self.text.len())]
            .bytes()
            .filter(|&b| b == b'\n')
            .count()
            + 1
    }

    fn quantity(&self, q: &Q, key: &str, kind: QuantityKind) -> anyhow::Result<f64> {
        let line = self.line_of(q.span().start);
        let value = match q.get_ref() {
            QuantityText::Number(v) => {
                if !v.is_finite() {
                    bail!("{}:{line}: '{key}' must be finite, got {v}", self.file);
                }
                *v
            }
            QuantityText::Text(s) => parse_quantity(s, kind)
                .map_err(|e| anyhow!("{}:{line}: '{key}': {e}", self.file))?,
        };
        Ok(value)
    }

    fn positive(&self, q: &Q, key: &str, kind: QuantityKind) -> anyhow::Result<f64> {
        let v = self.quantity(q, key, kind)?;
        if v <= 0.0 {
            bail!(
                "{}:{}: '{key}' must be positive, got {v}",
                self.file,
                self.line_of(q.span().start)
            );
        }
        Ok(v)
    }

    fn non_negative(&self, q: &Q, key: &str, kind: QuantityKind) -> anyhow::Result<f64> {
        let v = self.quantity(q, key, kind)?;
        if v < 0.0 {
            bail!(
                "{}:{}: '{key}' must not be negative, got {v}",
                self.file,
                self.line_of(q.span().start)
            );
        }
        Ok(v)
    }

    fn segments(&self, list: &[FileSegment], where_: &str) -> anyhow::Result<Vec<Segment>> {
        if list.is_empty() {
            bail!("{}: {where_} has no [[segment]]", self.file);
        }
        let mut out = Vec::with_capacity(list.len());
        for s in list {
            let line = self.line_of(s.kind.span().start);
            fn need_impl<'q>(
                q: &'q Option<Q>,
                key: &str,
                file: &str,
                line: usize,
                kind: &str,
            ) -> anyhow::Result<&'q Q> {
                q.as_ref().ok_or_else(|| {
                    anyhow!("{file}:{line}: a '{kind}' segment needs the key '{key}'")
                })
            }
            let load = match &s.load {
                Some(q) => Some(self.positive(q, "load", QuantityKind::Force)?),
                None => None,
            };
            let segment = match s.kind.get_ref().as_str() {
                "hold" => {
                    if s.velocity.is_some() {
                        bail!("{}:{line}: a 'hold' segment has no velocity (use kind = \"slide\")", self.file);
                    }
                    Segment::hold(self.positive(need_impl(&s.duration, "duration", self.file, line, s.kind.get_ref())?, "duration", QuantityKind::Time)?)
                }
                "slide" => Segment::slide(
                    self.positive(need_impl(&s.duration, "duration", self.file, line, s.kind.get_ref())?, "duration", QuantityKind::Time)?,
                    self.positive(need_impl(&s.velocity, "velocity", self.file, line, s.kind.get_ref())?, "velocity", QuantityKind::Velocity)?,
                ),
                "load" => {
                    if s.duration.is_some() || s.velocity.is_some() {
                        bail!("{}:{line}: a 'load' segment is an instantaneous load change: only 'load' is allowed", self.file);
                    }
                    Segment::load_step(load.ok_or_else(|| anyhow!("{}:{line}: a 'load' segment needs the key 'load'", self.file))?)
                }
                other => bail!(
                    "{}:{line}: unknown segment kind '{other}'; expected \"hold\", \"slide\" or \"load\"",
                    self.file
                ),
            };
            out.push(match load {
                Some(l) => segment.with_load(l),
                None => segment,
            });
        }
        Ok(out)
    }

    fn film(&self, f: Option<&FileFilm>) -> anyhow::Result<Film> {
        let Some(f) = f else {
            return Ok(Film::pdma());
        };
        let length = |q: &Option<_>, key| {
            q.as_ref()
                .map(|q| self.positive(q, key, QuantityKind::Length))
                .transpose()
        };
        let pressure = |q: &Option<_>, key| {
            q.as_ref()
                .map(|q| self.positive(q, key, QuantityKind::Pressure))
                .transpose()
        };
        let spec = poroslide::FilmSpec {
            preset: f.preset.clone(),
            thickness_m: length(&f.thickness, "thickness")?,
            modulus_pa: pressure(&f.modulus, "modulus")?,
            shear_modulus_pa: pressure(&f.shear_modulus, "shear_modulus")?,
            poisson_ratio: f
                .poisson_ratio
                .as_ref()
                .map(|q| self.quantity(q, "poisson_ratio", QuantityKind::Dimensionless))
                .transpose()?,
            mobility_m4_per_n_s: f
                .mobility
                .as_ref()
                .map(|q| self.positive(q, "mobility", QuantityKind::Mobility))
                .transpose()?,
            permeability_m2: f
                .permeability
                .as_ref()
                .map(|q| self.positive(q, "permeability", QuantityKind::Permeability))
                .transpose()?,
            viscosity_pa_s: f
                .viscosity
                .as_ref()
                .map(|q| self.positive(q, "viscosity", QuantityKind::Viscosity))
                .transpose()?,
        };
        spec.resolve().map_err(|e| match e {
            ParameterError::UnknownFilm { .. } => anyhow!("{}: [film] preset: {e}", self.file),
            ParameterError::Conflict {
                first: "modulus", ..
            } => anyhow!(
                "{}: [film] give either 'modulus' or 'shear_modulus' + 'poisson_ratio', not both",
                self.file
            ),
            ParameterError::Conflict { .. } => anyhow!(
                "{}: [film] give either 'mobility' or 'permeability' + 'viscosity', not both",
                self.file
            ),
            ParameterError::Incomplete {
                given: "shear modulus" | "Poisson ratio",
                ..
            } => anyhow!(
                "{}: [film] 'shear_modulus' and 'poisson_ratio' go together",
                self.file
            ),
            ParameterError::Incomplete { .. } => anyhow!(
                "{}: [film] 'permeability' and 'viscosity' go together",
                self.file
            ),
            e => anyhow!("{}: [film] {e}", self.file),
        })
    }
}

/// Read and validate an experiment file.
pub fn load(path: &Path) -> anyhow::Result<Experiment> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read '{file}'"))?;
    parse(&file, &text)
}

/// Parse an experiment from TOML text; `file` names it in errors.
pub fn parse(file: &str, text: &str) -> anyhow::Result<Experiment> {
    let reader = Reader { file, text };
    let raw: FileExperiment = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| reader.line_of(s.start));
        match line {
            Some(l) => anyhow!("{file}:{l}: {}", e.message().trim()),
            None => anyhow!("{file}: {}", e.message().trim()),
        }
    })?;
    let film = reader.film(raw.film.as_ref())?;
    let (radius, load) = match &raw.probe {
        Some(p) => (
            match &p.radius {
                Some(q) => reader.positive(q, "radius", QuantityKind::Length)?,
                None => PAPER_PROBE_RADIUS_M,
            },
            match &p.load {
                Some(q) => reader.positive(q, "load", QuantityKind::Force)?,
                None => PAPER_LOAD_N,
            },
        ),
        None => (PAPER_PROBE_RADIUS_M, PAPER_LOAD_N),
    };
    let setup = ContactSetup::new(film, radius, load)?;
    let default_initial = match &raw.initial_radius {
        Some(q) => reader.non_negative(q, "initial_radius", QuantityKind::Length)?,
        None => 0.0,
    };
    let mut runs = Vec::new();
    match (&raw.segment, &raw.run) {
        (Some(_), Some(_)) => {
            bail!("{file}: use either top-level [[segment]] or [[run]] tables, not both")
        }
        (None, None) => bail!(
            "{file}: no protocol: add [[segment]] tables (or [[run]] tables with [[run.segment]])"
        ),
        (Some(list), None) => runs.push((
            "run".to_string(),
            Protocol {
                setup,
                initial_radius_m: default_initial,
                segments: reader.segments(list, "the file")?,
            },
        )),
        (None, Some(list)) => {
            for (i, r) in list.iter().enumerate() {
                let name = r.name.clone().unwrap_or_else(|| format!("run{}", i + 1));
                let initial = match &r.initial_radius {
                    Some(q) => reader.non_negative(q, "initial_radius", QuantityKind::Length)?,
                    None => default_initial,
                };
                runs.push((
                    name.clone(),
                    Protocol {
                        setup,
                        initial_radius_m: initial,
                        segments: reader.segments(&r.segment, &format!("run '{name}'"))?,
                    },
                ));
            }
        }
    }
    let points = match &raw.points {
        Some(p) => {
            let n = *p.get_ref();
            if n < 2 {
                bail!(
                    "{file}:{}: 'points' must be at least 2, got {n}",
                    reader.line_of(p.span().start)
                );
            }
            Some(n as usize)
        }
        None => None,
    };
    let steady_radius_m = match &raw.steady_radius {
        Some(q) => Some(reader.positive(q, "steady_radius", QuantityKind::Length)?),
        None => None,
    };
    let signed = |q: &Option<Q>, key, kind| {
        q.as_ref()
            .map(|q| reader.quantity(q, key, kind))
            .transpose()
    };
    let friction = FrictionKeys {
        interfacial_stress_pa: signed(
            &raw.interfacial_stress,
            "interfacial_stress",
            QuantityKind::Pressure,
        )?,
        interfacial_log_slope_pa: signed(
            &raw.interfacial_log_slope,
            "interfacial_log_slope",
            QuantityKind::Pressure,
        )?,
        interfacial_reference_velocity_m_per_s: raw
            .interfacial_reference_velocity
            .as_ref()
            .map(|q| reader.positive(q, "interfacial_reference_velocity", QuantityKind::Velocity))
            .transpose()?,
        friction_prefactor: raw
            .friction_prefactor
            .as_ref()
            .map(|q| reader.non_negative(q, "friction_prefactor", QuantityKind::Dimensionless))
            .transpose()?,
    };
    let friction = (friction != FrictionKeys::default()).then_some(friction);
    Ok(Experiment {
        title: raw.title,
        model: raw.model.map(|m| m.into_inner()),
        points,
        steady_radius_m,
        friction,
        runs,
    })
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_protocol() {
        let e = parse(
            "x.toml",
            r#"
model = "circular"
[probe]
load = "200mN"
[[segment]]
kind = "hold"
duration = "20s"
[[segment]]
kind = "slide"
duration = "1min"
velocity = "10um/s"
"#,
        )
        .unwrap();
        assert_eq!(e.runs.len(), 1);
        let p = &e.runs[0].1;
        assert_eq!(p.segments.len(), 2);
        assert_eq!(p.segments[1].duration_s, 60.0);
        assert!((p.segments[1].velocity_m_per_s - 1e-5).abs() < 1e-18);
    }

    #[test]
    fn errors_name_the_file_line_and_key() {
        let e = parse(
            "x.toml",
            "[[segment]]\nkind = \"slide\"\nduration = \"5s\"\n",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("x.toml:2") && e.to_string().contains("velocity"),
            "{e}"
        );
        let e = parse(
            "x.toml",
            "[[segment]]\nkind = \"hold\"\nduration = \"5mm\"\n",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("x.toml:3") && e.to_string().contains("a time"),
            "{e}"
        );
        let e = parse("x.toml", "[[segment]]\nkind = \"hold\"\nduraton = \"5s\"\n").unwrap_err();
        assert!(e.to_string().contains("duraton"), "{e}");
        let e = parse("x.toml", "[[segment]\n").unwrap_err();
        assert!(e.to_string().starts_with("x.toml:1"), "{e}");
        let e = parse("x.toml", "model = \"circular\"\n").unwrap_err();
        assert!(e.to_string().contains("no protocol"), "{e}");
    }
}
