//! The optics of RICM contact images (MODEL.md §12): layers, reflectance, spectrum, aperture.
//!
//! Seen from the objective the layers are: glass substrate `n0` | swollen film of
//! thickness `e` (`n1`) | water gap `h ≥ 0` (`n2`) | glass sphere (`n3`). All interface
//! amplitudes `r_ij = (n_i − n_j)/(n_i + n_j)` are below 0.07, so the reflectance is taken
//! to first order in them (MODEL.md §12):
//!
//! `R(h) = r01 + (1 − r01²) r12 e^{−2i n1 k e} + (1 − r01²)(1 − r12²) r23 e^{−2i k (n1 e + n2 h)}`,
//!
//! and in contact the last two terms become `(1 − r01²) r13 e^{−2i n1 k e}`.
//!
//! **Spectrum.** Gaussian in the wavenumber `k = 2π/λ`, centred on `k_c = 2π/λ_c`, of
//! standard deviation `σ_k = (2π/λ_c²) · FWHM_λ / (2√(2 ln 2))` (the lamp × camera
//! spectrum given by its centre wavelength and its full width at half maximum in
//! wavelength). A path difference `p` then averages to `exp(−(σ_k p)²/2) cos(k_c p)`,
//! which for the gap (`p = 2 n2 h`) is the envelope `exp(−2 (n2 h σ_k)²)` of §12.
//!
//! **Aperture.** The illumination fills a cone of numerical aperture `INA` uniformly in
//! solid angle; in water its half-angle is `α = asin(INA/n2)`. Averaging the gap phase
//! `2 n2 k h cos β` over the cone multiplies the modulation by `sin y / y`,
//! `y = 2 n2 k h sin²(α/2)`, and stretches the fringe period by `1/(1 − sin²(α/2))`.
//!
//! The closed form used to render and to fit ([`Optics::intensity`]) is the product of
//! these two factors evaluated at `k_c`; the tests check it against a brute-force
//! quadrature over wavenumber and cone angle of the full `|R|²` (with Snell's law in the
//! film), which it matches to a small fraction of the fringe amplitude.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::limits::{self, Limit};
use crate::ContactSetup;

/// `2√(2 ln 2)`: full width at half maximum of a Gaussian over its standard deviation.
const FWHM_PER_SIGMA: f64 = 2.354_820_045_030_949;

/// The optics are not physical.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum OpticsError {
    /// A field is out of its domain.
    #[error("optics: {field} = {} is out of range, expected {expected}", crate::limits::readable(*.value))]
    OutOfRange {
        field: &'static str,
        value: f64,
        expected: String,
    },
}

/// The optical parameters as written by a user (SI units); [`Optics::new`] validates them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OpticsSpec {
    /// Centre wavelength `λ_c` of the lamp × camera spectrum, m (default 550 nm: the
    /// centre of a white-light source seen by a silicon camera, and §12's number).
    pub wavelength_m: f64,
    /// Full width at half maximum of the spectrum in wavelength, m (default 100 nm,
    /// §12's "≈ 100 nm wide" white light).
    pub bandwidth_fwhm_m: f64,
    /// Illumination numerical aperture `INA` (default 0.4: the aperture diaphragm of an
    /// RICM setup is closed well below the objective's aperture to keep the fringe
    /// contrast; a 10× objective of NA 0.3–0.5 gives the paper's ≈ 1 µm pixels).
    pub illumination_na: f64,
    /// Refractive index of the glass substrate `n0` (default 1.52).
    pub substrate_index: f64,
    /// Refractive index of the swollen film `n1 = n_gel` (default 1.42, §12).
    pub film_index: f64,
    /// Refractive index of the water gap `n2` (default 1.333).
    pub water_index: f64,
    /// Refractive index of the glass sphere `n3` (default 1.51, borosilicate).
    pub sphere_index: f64,
    /// Swollen film thickness `e`, m (default 1.5 µm, the paper's `e0`).
    pub film_thickness_m: f64,
}

impl Default for OpticsSpec {
    fn default() -> Self {
        Self {
            wavelength_m: 550e-9,
            bandwidth_fwhm_m: 100e-9,
            illumination_na: 0.4,
            substrate_index: 1.52,
            film_index: 1.42,
            water_index: 1.333,
            sphere_index: 1.51,
            film_thickness_m: 1.5e-6,
        }
    }
}

impl OpticsSpec {
    /// The perturbations of the mis-specified-optics study (docs/validation.md §9):
    /// `n_gel ± 0.04`, centre wavelength ± 30 nm, bandwidth × 2 and ÷ 2, aperture × 2
    /// and ÷ 2, each with its label.
    pub fn perturbations(&self) -> [(&'static str, OpticsSpec); 8] {
        let b = *self;
        [
            (
                "n_gel + 0.04",
                OpticsSpec {
                    film_index: b.film_index + 0.04,
                    ..b
                },
            ),
            (
                "n_gel − 0.04",
                OpticsSpec {
                    film_index: b.film_index - 0.04,
                    ..b
                },
            ),
            (
                "λ + 30 nm",
                OpticsSpec {
                    wavelength_m: b.wavelength_m + 30e-9,
                    ..b
                },
            ),
            (
                "λ − 30 nm",
                OpticsSpec {
                    wavelength_m: b.wavelength_m - 30e-9,
                    ..b
                },
            ),
            (
                "bandwidth × 2",
                OpticsSpec {
                    bandwidth_fwhm_m: 2.0 * b.bandwidth_fwhm_m,
                    ..b
                },
            ),
            (
                "bandwidth ÷ 2",
                OpticsSpec {
                    bandwidth_fwhm_m: 0.5 * b.bandwidth_fwhm_m,
                    ..b
                },
            ),
            (
                "aperture × 2",
                OpticsSpec {
                    illumination_na: 2.0 * b.illumination_na,
                    ..b
                },
            ),
            (
                "aperture ÷ 2",
                OpticsSpec {
                    illumination_na: 0.5 * b.illumination_na,
                    ..b
                },
            ),
        ]
    }
}

/// Validated RICM optics (MODEL.md §12). `Default` is the paper's setup with the
/// defaults of [`OpticsSpec`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "OpticsSpec", into = "OpticsSpec")]
pub struct Optics {
    spec: OpticsSpec,
    amplitudes: Amplitudes,
    sigma_k: f64,
    k_centre: f64,
    aperture_s: f64,
}

impl Default for Optics {
    fn default() -> Self {
        Self::new(OpticsSpec::default()).expect("the default optics are valid")
    }
}

impl TryFrom<OpticsSpec> for Optics {
    type Error = OpticsError;
    fn try_from(spec: OpticsSpec) -> Result<Self, OpticsError> {
        Self::new(spec)
    }
}

impl From<Optics> for OpticsSpec {
    fn from(optics: Optics) -> Self {
        optics.spec
    }
}

/// Where the light meets the sphere: through a water gap, or in contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gap {
    /// Film and sphere touch (`h = 0` and no water interface).
    Contact,
    /// A water gap of thickness `h_m ≥ 0`, m.
    Water { h_m: f64 },
}

/// The first-order amplitudes of the reflected waves, dimensionless (MODEL.md §12).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Amplitudes {
    /// `r01`: substrate | film.
    pub substrate: f64,
    /// `(1 − r01²) r12`: film | water.
    pub film: f64,
    /// `(1 − r01²)(1 − r12²) r23`: water | sphere.
    pub gap: f64,
    /// `(1 − r01²) r13`: film | sphere, in contact.
    pub contact: f64,
}

fn fresnel(ni: f64, nj: f64) -> f64 {
    (ni - nj) / (ni + nj)
}

fn check(field: &'static str, value: f64, ok: bool, expected: &str) -> Result<(), OpticsError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(OpticsError::OutOfRange {
            field,
            value,
            expected: expected.to_string(),
        })
    }
}

/// `value` within the supported range `limit` of [`crate::limits`].
fn within(field: &'static str, value: f64, limit: &Limit) -> Result<(), OpticsError> {
    check(field, value, limit.contains(value), &limit.range_text())
}

/// `sin y / y`, 1 at 0.
fn sinc(y: f64) -> f64 {
    if y.abs() < 1e-4 {
        1.0 - y * y / 6.0
    } else {
        y.sin() / y
    }
}

impl Optics {
    /// Validated optics: wavelength, bandwidth, aperture and indices within their
    /// ranges in [`crate::limits`] (the command line's and the files' too), the
    /// bandwidth below the wavelength, `INA < n2`, film thickness ≥ 0 and ≤ 1 mm.
    pub fn new(spec: OpticsSpec) -> Result<Self, OpticsError> {
        let s = spec;
        within("wavelength_m", s.wavelength_m, &limits::WAVELENGTH)?;
        within("bandwidth_fwhm_m", s.bandwidth_fwhm_m, &limits::BANDWIDTH)?;
        check(
            "bandwidth_fwhm_m",
            s.bandwidth_fwhm_m,
            s.bandwidth_fwhm_m < s.wavelength_m,
            "below the wavelength",
        )?;
        for (field, n) in [
            ("substrate_index", s.substrate_index),
            ("film_index", s.film_index),
            ("water_index", s.water_index),
            ("sphere_index", s.sphere_index),
        ] {
            within(field, n, &limits::REFRACTIVE_INDEX)?;
        }
        within(
            "illumination_na",
            s.illumination_na,
            &limits::ILLUMINATION_NA,
        )?;
        check(
            "illumination_na",
            s.illumination_na,
            s.illumination_na < s.water_index,
            "below the water index",
        )?;
        check(
            "film_thickness_m",
            s.film_thickness_m,
            (0.0..=1e-3).contains(&s.film_thickness_m),
            "0 to 1 mm",
        )?;
        let r01 = fresnel(s.substrate_index, s.film_index);
        let r12 = fresnel(s.film_index, s.water_index);
        let r23 = fresnel(s.water_index, s.sphere_index);
        let r13 = fresnel(s.film_index, s.sphere_index);
        let amplitudes = Amplitudes {
            substrate: r01,
            film: (1.0 - r01 * r01) * r12,
            gap: (1.0 - r01 * r01) * (1.0 - r12 * r12) * r23,
            contact: (1.0 - r01 * r01) * r13,
        };
        let k_centre = 2.0 * std::f64::consts::PI / s.wavelength_m;
        let sigma_k = k_centre / s.wavelength_m * s.bandwidth_fwhm_m / FWHM_PER_SIGMA;
        let half_angle = (s.illumination_na / s.water_index).asin();
        let aperture_s = (0.5 * half_angle).sin().powi(2);
        Ok(Self {
            spec,
            amplitudes,
            sigma_k,
            k_centre,
            aperture_s,
        })
    }

    /// The paper's optics with the film thickness `e0` of `setup`'s film.
    pub fn for_setup(setup: &ContactSetup) -> Result<Self, OpticsError> {
        Self::new(OpticsSpec {
            film_thickness_m: setup.film().thickness_m(),
            ..OpticsSpec::default()
        })
    }

    /// The same layers with another spectrum (centre `wavelength_m`, FWHM
    /// `bandwidth_fwhm_m`, both taken as given in magnitude): the fits vary these.
    pub(crate) fn with_spectrum(&self, wavelength_m: f64, bandwidth_fwhm_m: f64) -> Self {
        let mut o = *self;
        let lambda = wavelength_m.abs().max(1e-9);
        o.spec.wavelength_m = lambda;
        o.spec.bandwidth_fwhm_m = bandwidth_fwhm_m.abs();
        o.k_centre = 2.0 * std::f64::consts::PI / lambda;
        o.sigma_k = o.k_centre / lambda * o.spec.bandwidth_fwhm_m / FWHM_PER_SIGMA;
        o
    }

    /// The parameters as given.
    pub fn spec(&self) -> OpticsSpec {
        self.spec
    }

    /// The first-order amplitudes of the four reflections.
    pub fn amplitudes(&self) -> Amplitudes {
        self.amplitudes
    }

    /// Standard deviation `σ_k` of the spectrum in wavenumber, 1/m.
    pub fn sigma_k_per_m(&self) -> f64 {
        self.sigma_k
    }

    /// `sin²(α/2)` of the illumination cone in water.
    pub fn aperture_factor(&self) -> f64 {
        self.aperture_s
    }

    /// The gap of a fringe of order `m` (`m = 1, 2, …` dark; half-integers bright):
    /// `h_m = m λ_c / (2 n2 (1 − sin²(α/2)))`, m.
    pub fn fringe_gap_m(&self, order: f64) -> f64 {
        order * self.spec.wavelength_m / (2.0 * self.spec.water_index * (1.0 - self.aperture_s))
    }

    /// The complex reflectance `R` at wavelength `wavelength_m`, at normal incidence
    /// (MODEL.md §12, first order in the `r_ij`), as `(re, im)`.
    pub fn reflectance(&self, gap: Gap, wavelength_m: f64) -> (f64, f64) {
        self.reflectance_oblique(gap, 2.0 * std::f64::consts::PI / wavelength_m, 1.0)
    }

    /// `R` at wavenumber `k` for a ray whose direction cosine in water is `cos_water`
    /// (Snell's law gives the film's); normal-incidence amplitudes.
    fn reflectance_oblique(&self, gap: Gap, k: f64, cos_water: f64) -> (f64, f64) {
        let s = &self.spec;
        let a = &self.amplitudes;
        let sin_water2 = 1.0 - cos_water * cos_water;
        let cos_film = (1.0 - sin_water2 * (s.water_index / s.film_index).powi(2))
            .max(0.0)
            .sqrt();
        let film_phase = 2.0 * s.film_index * k * s.film_thickness_m * cos_film;
        let (mut re, mut im) = (a.substrate, 0.0);
        match gap {
            Gap::Contact => {
                re += a.contact * film_phase.cos();
                im -= a.contact * film_phase.sin();
            }
            Gap::Water { h_m } => {
                re += a.film * film_phase.cos();
                im -= a.film * film_phase.sin();
                let phase = film_phase + 2.0 * s.water_index * k * h_m * cos_water;
                re += a.gap * phase.cos();
                im -= a.gap * phase.sin();
            }
        }
        (re, im)
    }

    /// The spectral and cone average of `cos(k P)` over a path `P` made of `film_path`
    /// in the film and `gap_path` in the water: `exp(−(σ_k P)²/2) · sin(k_c L)/(k_c L) ·
    /// cos(k_c (P − L))`, where `L = sin²(α/2) (film_path (n2/n1)² + gap_path)` is the
    /// path's mean shortening over the cone (small-angle Snell's law in the film).
    fn path_average(&self, film_path: f64, gap_path: f64) -> f64 {
        let s = &self.spec;
        let path = film_path + gap_path;
        let shortening =
            self.aperture_s * (film_path * (s.water_index / s.film_index).powi(2) + gap_path);
        (-0.5 * (self.sigma_k * path).powi(2)).exp()
            * sinc(self.k_centre * shortening)
            * (self.k_centre * (path - shortening)).cos()
    }

    /// The gap fringe's normalized modulation `E(h) cos(q h)`: envelope
    /// `exp(−2 (n2 h σ_k)²) · sin y / y` and phase `q h = 2 n2 k_c h (1 − sin²(α/2))`,
    /// `y = 2 n2 k_c h sin²(α/2)` (MODEL.md §12); 1 at `h = 0`.
    pub fn gap_modulation(&self, h_m: f64) -> f64 {
        self.path_average(0.0, 2.0 * self.spec.water_index * h_m)
    }

    /// The spectrally and aperture-averaged intensity `∫ S(λ) |R|² dλ` (spectrum
    /// normalized to 1), closed form (module docs): every pair of reflections
    /// `c_i c_j` contributes `2 c_i c_j` times the average of `cos(k p)` over its path
    /// difference `p` (Gaussian spectrum times the cone's `sin y / y` and stretch).
    pub fn intensity(&self, gap: Gap) -> f64 {
        let s = &self.spec;
        let a = &self.amplitudes;
        let film_path = 2.0 * s.film_index * s.film_thickness_m;
        let film_term = self.path_average(film_path, 0.0);
        match gap {
            Gap::Contact => {
                a.substrate.powi(2) + a.contact.powi(2) + 2.0 * a.substrate * a.contact * film_term
            }
            Gap::Water { h_m } => {
                let gap_path = 2.0 * s.water_index * h_m;
                a.substrate.powi(2)
                    + a.film.powi(2)
                    + a.gap.powi(2)
                    + 2.0 * a.substrate * a.film * film_term
                    + 2.0 * a.substrate * a.gap * self.path_average(film_path, gap_path)
                    + 2.0 * a.film * a.gap * self.path_average(0.0, gap_path)
            }
        }
    }

    /// The mean intensity far from the contact, where every fringe has washed out:
    /// `r01² + c12² + c23²` (the background the camera gain refers to).
    pub fn background_intensity(&self) -> f64 {
        let a = &self.amplitudes;
        a.substrate.powi(2) + a.film.powi(2) + a.gap.powi(2)
    }

    /// The amplitude `2 c12 c23` of the gap fringe at `h = 0` (negative: the zero order
    /// is dark).
    pub fn fringe_amplitude(&self) -> f64 {
        2.0 * self.amplitudes.film * self.amplitudes.gap
    }

    /// The brute-force average of `|R|²` over the Gaussian spectrum (Gauss–Legendre
    /// over ±6 σ_k) and over the illumination cone (Gauss–Legendre in `cos β`, uniform
    /// in solid angle), with Snell's law in the film: the independent check of
    /// [`Optics::intensity`].
    pub fn intensity_quadrature(&self, gap: Gap, nodes: usize) -> f64 {
        use gauss_quad::GaussLegendre;
        use std::num::NonZeroUsize;
        let n = NonZeroUsize::new(nodes.max(2)).expect("at least two nodes");
        let rule = GaussLegendre::new(n);
        let cos_alpha = 1.0 - 2.0 * self.aperture_s;
        let (k0, sk) = (self.k_centre, self.sigma_k);
        let norm = 1.0 / ((2.0 * std::f64::consts::PI).sqrt() * sk.max(f64::MIN_POSITIVE));
        let over_cone = |k: f64| {
            if self.aperture_s <= 0.0 {
                let (re, im) = self.reflectance_oblique(gap, k, 1.0);
                return re * re + im * im;
            }
            rule.integrate(cos_alpha, 1.0, |c| {
                let (re, im) = self.reflectance_oblique(gap, k, c);
                re * re + im * im
            }) / (1.0 - cos_alpha)
        };
        if sk <= 0.0 {
            return over_cone(k0);
        }
        rule.integrate(k0 - 6.0 * sk, k0 + 6.0 * sk, |k| {
            let z = (k - k0) / sk;
            norm * (-0.5 * z * z).exp() * over_cone(k)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn water(h_m: f64) -> Gap {
        Gap::Water { h_m }
    }

    #[test]
    fn the_zero_order_fringe_is_dark_and_the_contact_is_as_dark_as_it() {
        let o = Optics::default();
        let dark = o.intensity(water(0.0));
        let bright = o.intensity(water(o.fringe_gap_m(0.5)));
        let contact = o.intensity(Gap::Contact);
        assert!(dark < 0.3 * bright, "dark {dark} bright {bright}");
        // The contact sits within 2 % of the fringe swing of the zero-order dark level.
        assert!(
            (contact - dark).abs() < 0.02 * (bright - dark),
            "{contact} vs {dark}"
        );
        // The first dark fringe (order 1) is close to the contact level too.
        let first_dark = o.intensity(water(o.fringe_gap_m(1.0)));
        assert!((first_dark - contact).abs() < 0.15 * (bright - dark));
    }

    #[test]
    fn the_fringe_contrast_falls_with_order() {
        let o = Optics::default();
        let swing = |m: f64| {
            o.intensity(water(o.fringe_gap_m(m + 0.5)))
                - o.intensity(water(o.fringe_gap_m(m + 1.0)))
        };
        let swings: Vec<f64> = (0..6).map(|m| swing(m as f64)).collect();
        assert!(swings.windows(2).all(|w| w[1] < w[0]), "{swings:?}");
        assert!(
            swings[4] > 0.05 * swings[0] && swings[5] < 0.5 * swings[0],
            "{swings:?}"
        );
    }

    #[test]
    fn the_closed_form_agrees_with_a_brute_force_quadrature() {
        // The closed form factorizes the spectral and the cone averages (exact each
        // alone); the product is off by a second-order term that grows with the
        // aperture: within 2 % of the fringe swing at the default optics, 5 % at
        // twice the aperture and a narrower spectrum.
        for (spec, tolerance) in [
            (OpticsSpec::default(), 0.02),
            (
                OpticsSpec {
                    illumination_na: 0.8,
                    bandwidth_fwhm_m: 60e-9,
                    ..OpticsSpec::default()
                },
                0.05,
            ),
        ] {
            let o = Optics::new(spec).unwrap();
            let swing = o.fringe_amplitude().abs();
            for i in 0..40 {
                let h = i as f64 * 25e-9;
                let closed = o.intensity(water(h));
                let brute = o.intensity_quadrature(water(h), 96);
                assert!(
                    (closed - brute).abs() < tolerance * swing,
                    "h = {h:e}: closed {closed:e} brute {brute:e} (swing {swing:e})"
                );
            }
            let closed = o.intensity(Gap::Contact);
            let brute = o.intensity_quadrature(Gap::Contact, 96);
            assert!((closed - brute).abs() < 0.01 * swing);
        }
    }

    #[test]
    fn without_bandwidth_and_aperture_the_quadrature_is_the_monochromatic_reflectance() {
        let o = Optics::new(OpticsSpec {
            bandwidth_fwhm_m: 0.0,
            illumination_na: 0.0,
            ..OpticsSpec::default()
        })
        .unwrap();
        let (re, im) = o.reflectance(water(80e-9), 550e-9);
        assert!((o.intensity_quadrature(water(80e-9), 8) - (re * re + im * im)).abs() < 1e-15);
    }

    #[test]
    fn bad_optics_are_refused_by_name() {
        let err = Optics::new(OpticsSpec {
            illumination_na: 1.5,
            ..OpticsSpec::default()
        })
        .unwrap_err();
        assert!(err.to_string().contains("illumination_na"));
        let json = serde_json::to_string(&Optics::default()).unwrap();
        let back: Optics = serde_json::from_str(&json).unwrap();
        assert_eq!(back, Optics::default());
    }
}
