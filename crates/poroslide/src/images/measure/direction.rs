//! The sliding direction read from the frame
//! ([`SlidingDirection::Auto`](super::SlidingDirection::Auto)): a quick line about the
//! dark contact's centre gives the direction to measure along (its symmetry axis, at its
//! round end), the measured line's axis confirms it or gives the one to measure along
//! again.

use super::{
    apex_start, apex_variance_along, measure_image, profile, ApexStart, FrameMeasurement, Image,
    MeasureConfig, MeasureError,
};

/// How far the leading edge may lie from the direction measured along before `auto`
/// measures again, rad: at 2° the rear radius of an elliptical rear moves by the
/// fraction `½(1 − ζ²) δ²` ≈ 10⁻⁴ (ζ = 0.9), the front and the apex not at all (their
/// sectors end 15° and 5° short of the rear).
const DIRECTION_TOLERANCE_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;

/// [`SlidingDirection::Auto`](super::SlidingDirection::Auto): the profile's extrema over every direction, the
/// direction estimated from a quick line about the dark contact's centre
/// ([`direction_estimate`]), the measurement along it, and a second one along the
/// measured line's symmetry axis only when the line has a direction (its first
/// harmonic 3σ out of the noise, [`Harmonic::significant`]) and that axis lies more
/// than [`DIRECTION_TOLERANCE_RAD`] off the first.
pub(super) fn measure_auto(
    image: &Image,
    config: &MeasureConfig,
) -> Result<FrameMeasurement, MeasureError> {
    let start = apex_start(
        image,
        config,
        (0.0, std::f64::consts::PI),
        config.contour_angles,
    )?;
    let guess = direction_estimate(config, &start).unwrap_or(0.0);
    let (m, harmonic) = measure_image(image, config, &start, guess)?;
    match harmonic {
        Some(h) if h.significant() && h.offset_rad().abs() > DIRECTION_TOLERANCE_RAD => {
            measure_image(image, config, &start, guess + h.offset_rad()).map(|(m, _)| m)
        }
        _ => Ok(m),
    }
}

/// The leading edge's direction from a quick line about the coarse centre (the dark
/// contact's), read from the sectors its start's pass over the pixels filled (every
/// other row and column): each sector's line where its profile first crosses half-way
/// from the contact level to its first bright fringe, and that line's direction
/// ([`line_direction`]). The coarse centre sits off the apex along the sliding axis
/// (the dark region's centroid, behind a receded rear), which moves the line's first
/// harmonic but, to first order, neither its second nor its third. None without a
/// line in half the sectors.
fn direction_estimate(config: &MeasureConfig, start: &ApexStart) -> Option<f64> {
    let a = start.coarse.radius;
    let first_dark = start.extrema.get(1).map(|e| e.radius)?;
    let spacing = (first_dark - a).max(4.0) / 2.0;
    let n = config.contour_angles;
    let r_in = (a - 2.5 * spacing).clamp(0.2 * a, 0.55 * a);
    let sectors: Vec<Vec<(f64, f64, f64)>> = start
        .sectors
        .iter()
        .map(|b| b.points(r_in, first_dark))
        .collect();
    let (sum, count) = sectors
        .iter()
        .flatten()
        .filter(|p| p.0 < a - spacing)
        .fold((0.0, 0.0), |(s, c), p| (s + p.1 * p.2, c + p.2));
    let level = sum / count;
    if !level.is_finite() {
        return None;
    }
    let rho: Vec<Option<f64>> = sectors
        .iter()
        .map(|points| {
            let bright = points.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
            profile::crossing(points, r_in, 0.5 * (level + bright))
        })
        .collect();
    let found = rho.iter().flatten().count();
    (2 * found >= n).then(|| line_direction(&harmonics(&rho)))
}

/// A line's harmonics `ρ ≈ ρ0 + Σ_k (c_k cos kθ + s_k sin kθ)`, k = 1, 2, 3, over the
/// sectors that have an edge (θ from the direction the sectors were read along):
/// `[c1, s1, c2, s2, c3, s3]`, px.
fn harmonics(rho_px: &[Option<f64>]) -> [f64; 6] {
    let n = rho_px.len();
    let mut sums = [0.0; 6];
    let mut found = 0usize;
    for (j, rho) in rho_px.iter().enumerate() {
        let Some(rho) = rho else {
            continue;
        };
        let theta = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
        for k in 0..3 {
            let (sin, cos) = ((k + 1) as f64 * theta).sin_cos();
            sums[2 * k] += rho * cos;
            sums[2 * k + 1] += rho * sin;
        }
        found += 1;
    }
    let f = 2.0 / found.max(1) as f64;
    sums.map(|s| f * s)
}

/// The leading edge's direction from a line's harmonics `[c1, s1, c2, s2, c3, s3]`
/// ([`harmonics`]), rad in `(−π, π]` from the direction it was read along: the
/// line's symmetry axis — the second harmonic's axes, `½ atan2(s2, c2)` modulo a
/// quarter turn ([`half_axes`]) — on the half-axis where the third harmonic is
/// largest.
///
/// Neither depends on the centre the line is read about to first order, unlike the
/// first harmonic, which gains the centre's offset: about the centre of the fringe
/// circles over every direction, which sits off the apex along the sliding axis by
/// most of the first harmonic (4.4 px of its 5.9 px at a 138 µm contact, ζ = 0.9:
/// the fringes behind a receded edge are not the front's), the first harmonic shrinks
/// to a quarter, and the sectors' tenths of a pixel of scatter turned it by 3°–10°
/// (at ζ = 0.6 it points backwards). A line symmetric about the sliding axis has its
/// second harmonic's axes along and across it; a front circular to ±90° and a rear
/// receded most on the axis (the SI's semi-ellipse: `c3 ≈ 0.085 a (1 − ζ)` towards
/// the front for ζ near 1, 1.8 px at ζ = 0.6 and a = 145 px) make the third
/// harmonic positive towards the front, nought across.
fn line_direction(h: &[f64; 6]) -> f64 {
    let third = |psi: f64| h[4] * (3.0 * psi).cos() + h[5] * (3.0 * psi).sin();
    half_axes(h)
        .into_iter()
        .max_by(|a, b| third(*a).total_cmp(&third(*b)))
        .unwrap_or(0.0)
}

/// The four half-axes of a line's second harmonic (of [`harmonics`]), rad in
/// `(−π, π]`.
fn half_axes(h: &[f64; 6]) -> [f64; 4] {
    let axis = 0.5 * h[3].atan2(h[2]);
    [0.0, 1.0, 2.0, 3.0].map(|k| {
        let (sin, cos) = (axis + k * std::f64::consts::FRAC_PI_2).sin_cos();
        sin.atan2(cos)
    })
}

/// The harmonics of a measured line `ρ(θ)` (θ from the direction measured along): the
/// first, `ρ ≈ ρ0 + c cos θ + s sin θ`, with the standard errors of `c` and `s` (the
/// edges' own and the apex's, which shifts the whole line), and the first three of
/// [`harmonics`] for its direction.
#[derive(Debug, Clone, Copy)]
pub(super) struct Harmonic {
    mean: f64,
    c: f64,
    s: f64,
    c_stderr: f64,
    s_stderr: f64,
    /// The harmonics of [`harmonics`], px.
    all: [f64; 6],
}

impl Harmonic {
    /// The leading edge's angle from the direction measured along: the line's
    /// symmetry axis (its second harmonic's, [`half_axes`]) nearest that direction.
    /// The end is the quick line's ([`line_direction`]): measured about an apex
    /// found over the leading half-plane, a line's harmonics confirm the axis they
    /// were read along, not which end leads.
    fn offset_rad(&self) -> f64 {
        half_axes(&self.all)
            .into_iter()
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(0.0)
    }

    /// Whether the line has a direction: its harmonic stands 3σ out of the noise and
    /// above 1 % of its mean radius (`ζ ≲ 0.98`; the apex and the line of a circular
    /// contact differ by a few tenths of a pixel, which is not a direction, and a
    /// rounder line's rear radius moves by less than `½(1 − ζ²) δ²` ≈ 2·10⁻⁴ of
    /// itself for a direction `δ` off by 5°).
    fn significant(&self) -> bool {
        let amplitude = self.c.hypot(self.s);
        amplitude > 3.0 * self.c_stderr.hypot(self.s_stderr) / std::f64::consts::SQRT_2
            && amplitude > 0.01 * self.mean
    }
}

/// The first harmonic of `contour` (radii px, with the edges' own standard errors
/// `edge_se_px`) and the apex covariance `apex_covariance` along `direction`; None
/// without a line in half the sectors.
pub(super) fn first_harmonic(
    rho_px: &[Option<f64>],
    edge_se_px: &[Option<f64>],
    apex_covariance: &[f64; 3],
    direction: f64,
) -> Option<Harmonic> {
    let n = rho_px.len();
    let (mut mean, mut c, mut s) = (0.0, 0.0, 0.0);
    let (mut var_c, mut var_s, mut found) = (0.0, 0.0, 0usize);
    for (j, (rho, se)) in rho_px.iter().zip(edge_se_px).enumerate() {
        let (Some(rho), Some(se)) = (rho, se) else {
            continue;
        };
        let theta = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
        let (cos, sin) = (theta.cos(), theta.sin());
        mean += rho;
        c += rho * cos;
        s += rho * sin;
        var_c += (se * cos).powi(2);
        var_s += (se * sin).powi(2);
        found += 1;
    }
    if 2 * found < n {
        return None;
    }
    let f = 2.0 / found as f64;
    Some(Harmonic {
        all: harmonics(rho_px),
        mean: mean / found as f64,
        c: f * c,
        s: f * s,
        c_stderr: (f * f * var_c + apex_variance_along(apex_covariance, direction)).sqrt(),
        s_stderr: (f * f * var_s
            + apex_variance_along(apex_covariance, direction + std::f64::consts::FRAC_PI_2))
        .sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::images::synth::{render_frame, ContactLine, FrameContact, SynthConfig};

    /// The quick line's direction was its first harmonic about the all-direction
    /// fringe centre, which sits off the apex by most of that harmonic: 3°–10° off on
    /// receded contacts. Its symmetry axis is not moved by the centre.
    #[test]
    fn the_quick_direction_is_not_turned_by_the_fringe_centres_offset() {
        let config = MeasureConfig::default();
        let noisy = SynthConfig::default();
        let mut clean = SynthConfig::default();
        clean.camera.illumination_gradient = 0.0;
        clean.camera.dust_specks = 0;
        clean.camera.psf_sigma_px = 0.0;
        clean.camera.gain_counts_per_electron = 1e-4;
        clean.camera.read_noise_counts = 0.0;
        for (label, synth) in [("noise-free", &clean), ("noisy", &noisy)] {
            for (k, zeta) in [0.9, 0.97].into_iter().enumerate() {
                for (j, degrees) in [0.0f64, 57.0, 130.0, 200.0, 301.0].into_iter().enumerate() {
                    let contact = FrameContact {
                        t_s: 0.0,
                        apex_x_px: 300.2 + 0.137 * j as f64,
                        apex_y_px: 299.7 - 0.291 * j as f64,
                        a_m: 138e-6,
                        line: ContactLine::Ellipse { zeta },
                        sliding_direction_rad: degrees.to_radians(),
                    };
                    let (frame, _) = render_frame(&contact, synth, 5 * k + j).unwrap();
                    let image = config.image(&frame).unwrap();
                    let start = apex_start(
                        &image,
                        &config,
                        (0.0, std::f64::consts::PI),
                        config.contour_angles,
                    )
                    .unwrap();
                    let found = direction_estimate(&config, &start).unwrap();
                    let off = (found.to_degrees() - degrees + 540.0).rem_euclid(360.0) - 180.0;
                    assert!(
                        off.abs() < 2.0,
                        "{label}, ζ = {zeta}, {degrees}°: the quick line reads {:.2}°",
                        found.to_degrees()
                    );
                }
            }
        }
    }

    #[test]
    fn a_lines_direction_is_its_symmetry_axis_towards_its_round_end() {
        // ρ(θ) of a semi-elliptical rear (ζ = 0.8) turned to 40°, read about a centre
        // 15 px ahead of the apex: the first harmonic about it points backwards.
        let (zeta, a, turn, ahead) = (0.8f64, 145.0, 40f64.to_radians(), 15.0);
        let rho: Vec<Option<f64>> = (0..36)
            .map(|j| {
                let theta = 2.0 * std::f64::consts::PI * j as f64 / 36.0;
                // The line point seen from the centre along θ: bisection on the ray.
                let on_line = |t: f64| {
                    let (x, y) = (ahead + t * (theta - turn).cos(), t * (theta - turn).sin());
                    let phi = y.atan2(x);
                    let (c, s) = (phi.cos(), phi.sin());
                    let r = if c >= 0.0 {
                        a
                    } else {
                        a / (c * c / (zeta * zeta) + s * s).sqrt()
                    };
                    x.hypot(y) - r
                };
                let (mut lo, mut hi) = (1.0, 2.0 * a);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if on_line(mid) > 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                Some(0.5 * (lo + hi))
            })
            .collect();
        let h = harmonics(&rho);
        let first = h[1].atan2(h[0]);
        assert!((first - turn).cos() < 0.0, "first harmonic {first}");
        assert!((line_direction(&h) - turn).abs() < 0.2f64.to_radians());
    }
}
