//! Physical inputs and the scales built from them (MODEL.md sections 1, 2 and 9).
//!
//! Everything here is in SI units. Constructors validate their inputs (finite and
//! strictly positive) so that the rest of the library never sees a NaN or a zero
//! modulus.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A physical parameter was not usable.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParameterError {
    /// Non-positive or non-finite value.
    #[error("{name} must be a finite positive number, got {value:e}")]
    NotPositive { name: &'static str, value: f64 },
    /// A drained Poisson ratio outside [`crate::limits::POISSON_RATIO`] (within
    /// (-1, 1/2), where `E` stays finite).
    #[error("poisson ratio must lie in {} for a drained network, got {}", crate::limits::POISSON_RATIO.range_text(), crate::limits::readable(*.value))]
    PoissonRatio { value: f64 },
    /// Unknown built-in film.
    #[error("unknown film '{name}'; known films: {known}")]
    UnknownFilm { name: String, known: String },
    /// Two ways of giving the same film property at once.
    #[error("give either {first} or {second}, not both")]
    Conflict {
        first: &'static str,
        second: &'static str,
    },
    /// One half of a pair that goes together.
    #[error("{given} needs {missing}")]
    Incomplete {
        given: &'static str,
        missing: &'static str,
    },
    /// Outside the supported domain (see [`DOMAIN`]): physically absurd for a thin
    /// hydrogel film, and where the scales would overflow or underflow.
    #[error("{name} = {value:e} {unit} is outside the supported range {min:e} to {max:e} {unit}")]
    OutOfRange {
        name: &'static str,
        value: f64,
        min: f64,
        max: f64,
        unit: &'static str,
    },
    /// A film at least as thick as the probe's radius is not a thin film on a sphere.
    #[error("the film thickness e0 = {thickness_m:e} m must be smaller than the probe radius R = {radius_m:e} m")]
    ThickerThanProbe { thickness_m: f64, radius_m: f64 },
}

/// The supported domain of the physical inputs, `(name, min, max, unit)`: loads
/// 1 µN–1 kN, probe radii 1 µm–10 m, film thicknesses 1 nm–1 cm (and below the
/// probe radius), moduli 1 Pa–1 TPa, mobilities 1e-30–1e-6 m⁴/(N·s). Far wider
/// than any hydrogel experiment, and narrow enough that every scale (a0, τ, the
/// pressure scale, Pe0) is a finite, normal number. The ranges are those of
/// [`crate::limits`], where the CLI's options and the files' keys find them too.
pub const DOMAIN: [(&str, f64, f64, &str); 5] = {
    use crate::limits::{LOAD, MOBILITY, MODULUS, RADIUS, THICKNESS};
    const fn row(l: crate::limits::Limit) -> (&'static str, f64, f64, &'static str) {
        (l.name, l.min, l.max, l.unit)
    }
    [
        row(LOAD),
        row(RADIUS),
        row(THICKNESS),
        row(MODULUS),
        row(MOBILITY),
    ]
};

/// `value`, positive and within its [`DOMAIN`] range.
fn in_domain(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    let value = positive(name, value)?;
    match DOMAIN.iter().find(|(n, ..)| *n == name) {
        Some(&(_, min, max, unit)) if !(min..=max).contains(&value) => {
            Err(ParameterError::OutOfRange {
                name,
                value,
                min,
                max,
                unit,
            })
        }
        _ => Ok(value),
    }
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParameterError::NotPositive { name, value })
    }
}

/// The paper's PDMA film (MODEL.md section 9): calibrated so that at F = 200 mN on a
/// R = 25.9 mm sphere, a0 = 138 µm and τ = 19 s (E ≈ 27 MPa, κ ≈ 9.2e-18 m⁴/(N·s)).
pub const PDMA_THICKNESS_M: f64 = 1.5e-6;
/// Probe radius of the paper's experiments, metres.
pub const PAPER_PROBE_RADIUS_M: f64 = 25.9e-3;
/// Normal load of the paper's reference experiments, newtons.
pub const PAPER_LOAD_N: f64 = 0.2;
/// Equilibrium contact radius measured at 200 mN, metres.
pub const PDMA_A0_AT_200MN_M: f64 = 138e-6;
/// Poroelastic time measured at 200 mN, seconds.
pub const PDMA_TAU_AT_200MN_S: f64 = 19.0;

/// A thin poroelastic film bonded to a rigid substrate (MODEL.md section 1).
///
/// Its fields are private so that every `Film` is valid (finite, positive): build one
/// with [`Film::new`], [`Film::from_calibration`], [`Film::preset`] or
/// [`FilmSpec::resolve`]; deserialization goes through [`Film::new`] too.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "FilmFields")]
pub struct Film {
    thickness_m: f64,
    modulus_pa: f64,
    mobility_m4_per_n_s: f64,
}

/// The serialized form of a [`Film`], validated into one by [`Film::new`].
#[derive(Debug, Clone, Copy, Deserialize)]
struct FilmFields {
    thickness_m: f64,
    modulus_pa: f64,
    mobility_m4_per_n_s: f64,
}

impl TryFrom<FilmFields> for Film {
    type Error = ParameterError;
    fn try_from(f: FilmFields) -> Result<Self, Self::Error> {
        Film::new(f.thickness_m, f.modulus_pa, f.mobility_m4_per_n_s)
    }
}

impl Film {
    /// A film from its thickness, oedometric modulus and mobility (all SI, within
    /// [`DOMAIN`]).
    pub fn new(
        thickness_m: f64,
        modulus_pa: f64,
        mobility_m4_per_n_s: f64,
    ) -> Result<Self, ParameterError> {
        Ok(Film {
            thickness_m: in_domain("thickness", thickness_m)?,
            modulus_pa: in_domain("modulus", modulus_pa)?,
            mobility_m4_per_n_s: in_domain("mobility", mobility_m4_per_n_s)?,
        })
    }

    /// Swollen film thickness `e0`, metres.
    pub fn thickness_m(&self) -> f64 {
        self.thickness_m
    }

    /// Drained oedometric modulus `E` (Ẽ in the paper), pascals.
    pub fn modulus_pa(&self) -> f64 {
        self.modulus_pa
    }

    /// Hydraulic mobility `κ = Dp/η`, m⁴/(N·s).
    pub fn mobility_m4_per_n_s(&self) -> f64 {
        self.mobility_m4_per_n_s
    }

    /// The film whose equilibrium radius is `a0_m` and poroelastic time `tau_s` under
    /// `load_n` on a sphere of radius `radius_m` — the inverse relations of MODEL.md
    /// section 2: `E = 4 R e0 F / (π a0⁴)`, `κ = a0² / (4 τ E)`.
    pub fn from_calibration(
        thickness_m: f64,
        radius_m: f64,
        load_n: f64,
        a0_m: f64,
        tau_s: f64,
    ) -> Result<Self, ParameterError> {
        let e0 = positive("thickness", thickness_m)?;
        let r = positive("radius", radius_m)?;
        let f = positive("load", load_n)?;
        let a0 = positive("a0", a0_m)?;
        let tau = positive("tau", tau_s)?;
        let modulus = 4.0 * r * e0 * f / (PI * a0.powi(4));
        let mobility = a0 * a0 / (4.0 * tau * modulus);
        Film::new(e0, modulus, mobility)
    }

    /// The paper's PDMA film (MODEL.md section 9), the built-in default.
    pub fn pdma() -> Self {
        Film::from_calibration(
            PDMA_THICKNESS_M,
            PAPER_PROBE_RADIUS_M,
            PAPER_LOAD_N,
            PDMA_A0_AT_200MN_M,
            PDMA_TAU_AT_200MN_S,
        )
        .expect("built-in PDMA constants are positive")
    }

    /// A built-in film by name (`pdma`).
    pub fn preset(name: &str) -> Result<Self, ParameterError> {
        match name.trim().to_ascii_lowercase().as_str() {
            "pdma" => Ok(Film::pdma()),
            _ => Err(ParameterError::UnknownFilm {
                name: name.to_string(),
                known: FILM_PRESETS.join(", "),
            }),
        }
    }
}

/// Names accepted by [`Film::preset`].
pub const FILM_PRESETS: &[&str] = &["pdma"];

/// Oedometric modulus from shear modulus and drained Poisson ratio (P7):
/// `E = 2G(1−ν)/(1−2ν)`, pascals.
pub fn oedometric_modulus(
    shear_modulus_pa: f64,
    poisson_ratio: f64,
) -> Result<f64, ParameterError> {
    let g = positive("shear modulus", shear_modulus_pa)?;
    if !crate::limits::POISSON_RATIO.contains(poisson_ratio) {
        return Err(ParameterError::PoissonRatio {
            value: poisson_ratio,
        });
    }
    Ok(2.0 * g * (1.0 - poisson_ratio) / (1.0 - 2.0 * poisson_ratio))
}

/// Hydraulic mobility `κ = Dp/η` from permeability (m²) and solvent viscosity (Pa·s).
pub fn hydraulic_mobility(
    permeability_m2: f64,
    viscosity_pa_s: f64,
) -> Result<f64, ParameterError> {
    Ok(positive("permeability", permeability_m2)? / positive("viscosity", viscosity_pa_s)?)
}

/// A film as users specify one (command-line options, experiment files, the Python
/// package): a built-in preset (default `pdma`) and overrides of its thickness, its
/// modulus — directly, or from a shear modulus and a drained Poisson ratio (P7) — and
/// its mobility — directly, or from a permeability and a solvent viscosity. All SI.
/// [`FilmSpec::resolve`] is the one place where these combine.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FilmSpec {
    /// Built-in film to start from ([`FILM_PRESETS`]); `None`: `pdma`.
    pub preset: Option<String>,
    /// Swollen thickness `e0`, m.
    pub thickness_m: Option<f64>,
    /// Oedometric modulus `E`, Pa.
    pub modulus_pa: Option<f64>,
    /// Shear modulus `G` of the drained network, Pa (with `poisson_ratio`).
    pub shear_modulus_pa: Option<f64>,
    /// Drained Poisson ratio `ν` (with `shear_modulus_pa`).
    pub poisson_ratio: Option<f64>,
    /// Mobility `κ`, m⁴/(N·s).
    pub mobility_m4_per_n_s: Option<f64>,
    /// Permeability `Dp`, m² (with `viscosity_pa_s`).
    pub permeability_m2: Option<f64>,
    /// Solvent viscosity `η`, Pa·s (with `permeability_m2`).
    pub viscosity_pa_s: Option<f64>,
}

impl FilmSpec {
    /// Whether anything overrides the preset.
    pub fn is_customised(&self) -> bool {
        self.thickness_m.is_some()
            || self.modulus_pa.is_some()
            || self.shear_modulus_pa.is_some()
            || self.poisson_ratio.is_some()
            || self.mobility_m4_per_n_s.is_some()
            || self.permeability_m2.is_some()
            || self.viscosity_pa_s.is_some()
    }

    /// The preset's name (`pdma` when none is given).
    pub fn preset_name(&self) -> &str {
        self.preset.as_deref().unwrap_or("pdma")
    }

    /// The validated film: the preset with the overrides applied.
    pub fn resolve(&self) -> Result<Film, ParameterError> {
        let base = Film::preset(self.preset_name())?;
        let modulus = match (self.modulus_pa, self.shear_modulus_pa, self.poisson_ratio) {
            (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
                return Err(ParameterError::Conflict {
                    first: "modulus",
                    second: "shear modulus + Poisson ratio",
                })
            }
            (Some(e), None, None) => e,
            (None, Some(g), Some(nu)) => oedometric_modulus(g, nu)?,
            (None, Some(_), None) => {
                return Err(ParameterError::Incomplete {
                    given: "shear modulus",
                    missing: "Poisson ratio",
                })
            }
            (None, None, Some(_)) => {
                return Err(ParameterError::Incomplete {
                    given: "Poisson ratio",
                    missing: "shear modulus",
                })
            }
            (None, None, None) => base.modulus_pa,
        };
        let mobility = match (
            self.mobility_m4_per_n_s,
            self.permeability_m2,
            self.viscosity_pa_s,
        ) {
            (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
                return Err(ParameterError::Conflict {
                    first: "mobility",
                    second: "permeability + viscosity",
                })
            }
            (Some(k), None, None) => k,
            (None, Some(dp), Some(eta)) => hydraulic_mobility(dp, eta)?,
            (None, Some(_), None) => {
                return Err(ParameterError::Incomplete {
                    given: "permeability",
                    missing: "viscosity",
                })
            }
            (None, None, Some(_)) => {
                return Err(ParameterError::Incomplete {
                    given: "viscosity",
                    missing: "permeability",
                })
            }
            (None, None, None) => base.mobility_m4_per_n_s,
        };
        Film::new(
            self.thickness_m.unwrap_or(base.thickness_m),
            modulus,
            mobility,
        )
    }
}

/// A film, a rigid spherical probe and a normal load: everything that fixes the
/// scales of MODEL.md section 2.
///
/// Deserialization goes through [`ContactSetup::new`] (radius and load checked).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SetupFields")]
pub struct ContactSetup {
    film: Film,
    radius_m: f64,
    load_n: f64,
}

/// The serialized form of a [`ContactSetup`].
#[derive(Debug, Clone, Copy, Deserialize)]
struct SetupFields {
    film: Film,
    radius_m: f64,
    load_n: f64,
}

impl TryFrom<SetupFields> for ContactSetup {
    type Error = ParameterError;
    fn try_from(f: SetupFields) -> Result<Self, Self::Error> {
        ContactSetup::new(f.film, f.radius_m, f.load_n)
    }
}

impl ContactSetup {
    /// Validated setup (radius and load finite and > 0).
    pub fn new(film: Film, radius_m: f64, load_n: f64) -> Result<Self, ParameterError> {
        let radius_m = in_domain("radius", radius_m)?;
        let load_n = in_domain("load", load_n)?;
        if film.thickness_m >= radius_m {
            return Err(ParameterError::ThickerThanProbe {
                thickness_m: film.thickness_m,
                radius_m,
            });
        }
        Ok(ContactSetup {
            film,
            radius_m,
            load_n,
        })
    }

    /// The film.
    pub fn film(&self) -> Film {
        self.film
    }

    /// Probe (sphere) radius `R`, metres.
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// Normal load `F`, newtons.
    pub fn load_n(&self) -> f64 {
        self.load_n
    }

    /// The paper's reference experiment: PDMA film, R = 25.9 mm, F = 200 mN.
    pub fn paper_default() -> Self {
        ContactSetup {
            film: Film::pdma(),
            radius_m: PAPER_PROBE_RADIUS_M,
            load_n: PAPER_LOAD_N,
        }
    }

    /// The same film and probe under another load.
    pub fn with_load(&self, load_n: f64) -> Result<Self, ParameterError> {
        ContactSetup::new(self.film, self.radius_m, load_n)
    }

    /// The scales of MODEL.md section 2 at this load.
    pub fn scales(&self) -> Scales {
        Scales::of(self)
    }
}

/// Scales of MODEL.md section 2 (all SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Scales {
    /// Equilibrium contact radius `a0 = (4 R e0 F / (π E))^(1/4)` (P13), metres.
    pub a0_m: f64,
    /// Poroelastic time `τ = a0² / (4 κ E)` (P14), seconds.
    pub tau_s: f64,
    /// Pressure scale `P = 2F / (π a0²)`, pascals.
    pub pressure_scale_pa: f64,
}

impl Scales {
    /// Compute the scales of a setup.
    pub fn of(setup: &ContactSetup) -> Scales {
        let f = &setup.film;
        let a0 = (4.0 * setup.radius_m * f.thickness_m() * setup.load_n / (PI * f.modulus_pa()))
            .powf(0.25);
        let tau = a0 * a0 / (4.0 * f.mobility_m4_per_n_s() * f.modulus_pa());
        Scales {
            a0_m: a0,
            tau_s: tau,
            pressure_scale_pa: 2.0 * setup.load_n / (PI * a0 * a0),
        }
    }

    /// Péclet number on `a0`: `Pe0 = τ v / a0` (MODEL.md section 2).
    pub fn peclet(&self, velocity_m_per_s: f64) -> f64 {
        self.tau_s * velocity_m_per_s / self.a0_m
    }

    /// Velocity that gives a reduced Péclet number `pe0`, m/s.
    pub fn velocity_for_peclet(&self, pe0: f64) -> f64 {
        pe0 * self.a0_m / self.tau_s
    }
}

/// The ratio `e0/a0` above which the thin-film approximation is doubtful.
pub const THIN_FILM_LIMIT: f64 = 0.1;
/// Péclet number above which every experiment of the paper (F = 200 mN) showed
/// cavitation: where a warning states the tension the model's contact sustains
/// ([`crate::model::cavitation_warning`]).
pub const CAVITATION_PECLET: f64 = 10.0;

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    #[test]
    fn pdma_reproduces_the_paper_scales_at_200_mn() {
        let s = ContactSetup::paper_default().scales();
        assert_relative_eq!(s.a0_m, 138e-6, max_relative = 1e-12);
        assert_relative_eq!(s.tau_s, 19.0, max_relative = 1e-12);
        let film = Film::pdma();
        // MODEL.md section 9: E ≈ 27 MPa, κ ≈ 9.2e-18 m⁴/(N·s)
        assert!(
            (film.modulus_pa() / 27.3e6 - 1.0).abs() < 0.01,
            "{}",
            film.modulus_pa()
        );
        assert!((film.mobility_m4_per_n_s() / 9.2e-18 - 1.0).abs() < 0.01);
        // Pe0 at 45 µm/s ≈ 6.2, at 10 µm/s ≈ 1.38
        assert_relative_eq!(s.peclet(45e-6), 19.0 * 45.0 / 138.0, max_relative = 1e-12);
    }

    #[test]
    fn modulus_and_mobility_from_microscopic_parameters() {
        // ν = 0: E = 2G
        assert_relative_eq!(oedometric_modulus(1e6, 0.0).unwrap(), 2e6);
        // ν = 1/3: E = 2G(2/3)/(1/3) = 4G
        assert_relative_eq!(
            oedometric_modulus(1e6, 1.0 / 3.0).unwrap(),
            4e6,
            max_relative = 1e-12
        );
        assert!(oedometric_modulus(1e6, 0.5).is_err());
        assert_relative_eq!(hydraulic_mobility(1e-20, 1e-3).unwrap(), 1e-17);
        assert!(hydraulic_mobility(-1.0, 1e-3).is_err());
    }

    #[test]
    fn bad_values_are_rejected_with_their_name() {
        let e = Film::new(0.0, 1.0, 1.0).unwrap_err();
        assert!(e.to_string().contains("thickness"));
        assert!(Film::new(1.0, f64::NAN, 1.0).is_err());
        assert!(ContactSetup::new(Film::pdma(), 1.0, f64::INFINITY).is_err());
        assert!(Film::preset("agarose")
            .unwrap_err()
            .to_string()
            .contains("pdma"));
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]
        /// MODEL.md section 2: a0 ∝ F^(1/4), τ ∝ F^(1/2) at fixed material.
        #[test]
        fn load_scaling(f in 1e-3f64..10.0, k in 1.1f64..20.0) {
            let s1 = ContactSetup::paper_default().with_load(f).unwrap().scales();
            let s2 = ContactSetup::paper_default().with_load(f * k).unwrap().scales();
            prop_assert!((s2.a0_m / s1.a0_m - k.powf(0.25)).abs() < 1e-12 * k);
            prop_assert!((s2.tau_s / s1.tau_s - k.sqrt()).abs() < 1e-12 * k);
        }
    }
}

#[cfg(test)]
mod deserialization_tests {
    use super::*;

    /// `Film` derived `Deserialize` on public fields, so a zero modulus
    /// could be read from a file. Deserialization now goes through `Film::new`.
    #[test]
    fn deserialized_films_are_validated() {
        let good: Film = serde_json::from_str(
            r#"{"thickness_m": 1.5e-6, "modulus_pa": 2.7e7, "mobility_m4_per_n_s": 9.2e-18}"#,
        )
        .unwrap();
        assert_eq!(good, Film::new(1.5e-6, 2.7e7, 9.2e-18).unwrap());
        let bad = serde_json::from_str::<Film>(
            r#"{"thickness_m": 1.5e-6, "modulus_pa": 0.0, "mobility_m4_per_n_s": 9.2e-18}"#,
        );
        assert!(bad.unwrap_err().to_string().contains("modulus"));
        // round trip
        let text = serde_json::to_string(&Film::pdma()).unwrap();
        assert_eq!(serde_json::from_str::<Film>(&text).unwrap(), Film::pdma());
    }
}

#[cfg(test)]
mod film_spec_tests {
    use super::*;

    #[test]
    fn overrides_combine_once() {
        assert_eq!(FilmSpec::default().resolve().unwrap(), Film::pdma());
        assert!(!FilmSpec::default().is_customised());
        let spec = FilmSpec {
            shear_modulus_pa: Some(1e6),
            poisson_ratio: Some(0.0),
            permeability_m2: Some(1e-20),
            viscosity_pa_s: Some(1e-3),
            ..FilmSpec::default()
        };
        let film = spec.resolve().unwrap();
        assert_eq!(film.modulus_pa(), 2e6);
        assert_eq!(film.mobility_m4_per_n_s(), 1e-20 / 1e-3);
        assert_eq!(film.thickness_m(), PDMA_THICKNESS_M);
        assert!(spec.is_customised());
        let both = FilmSpec {
            modulus_pa: Some(1e6),
            shear_modulus_pa: Some(1e6),
            poisson_ratio: Some(0.2),
            ..FilmSpec::default()
        };
        assert!(matches!(
            both.resolve(),
            Err(ParameterError::Conflict {
                first: "modulus",
                ..
            })
        ));
        let half = FilmSpec {
            viscosity_pa_s: Some(1e-3),
            ..FilmSpec::default()
        };
        assert!(matches!(
            half.resolve(),
            Err(ParameterError::Incomplete {
                given: "viscosity",
                ..
            })
        ));
        let unknown = FilmSpec {
            preset: Some("agarose".into()),
            ..FilmSpec::default()
        };
        assert!(matches!(
            unknown.resolve(),
            Err(ParameterError::UnknownFilm { .. })
        ));
    }
}

#[cfg(test)]
mod setup_deserialization_tests {
    use super::*;

    #[test]
    fn deserialized_setups_are_validated() {
        let text = serde_json::to_string(&ContactSetup::paper_default()).unwrap();
        assert_eq!(
            serde_json::from_str::<ContactSetup>(&text).unwrap(),
            ContactSetup::paper_default()
        );
        let bad = text.replace("\"load_n\":0.2", "\"load_n\":-0.2");
        assert_ne!(bad, text);
        let err = serde_json::from_str::<ContactSetup>(&bad).unwrap_err();
        assert!(err.to_string().contains("load"), "{err}");
    }
}
