//! The sliding direction read from the frame
//! ([`SlidingDirection::Auto`](super::SlidingDirection::Auto)): a quick line about the
//! dark contact's centre gives the direction to measure along (its symmetry axis, at its
//! round end), the frame is measured as along that direction, and the measured line's
//! axis confirms it or, where it lies off beyond its own noise, gives the one to
//! measure along again.

use super::{
    apex, apex_start, apex_variance_along, extrema_start, measure_image, profile, ApexStart,
    FrameMeasurement, Image, MeasureConfig, MeasureError,
};

/// How far the leading edge may lie from the direction measured along before `auto`
/// measures again, rad: at 2° the rear radius of an elliptical rear moves by the
/// fraction `½(1 − ζ²) δ²` ≈ 10⁻⁴ (ζ = 0.9), the front and the apex not at all (their
/// sectors end 15° and 5° short of the rear).
const DIRECTION_TOLERANCE_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;

/// [`SlidingDirection::Auto`](super::SlidingDirection::Auto): the direction estimated
/// from a quick line about the dark contact's centre ([`direction_estimate`]), then the
/// frame measured as along a given direction: the apex search started from the
/// profile's extrema over the estimated leading half-plane ([`leading_start`]). A
/// second measurement along the measured line's symmetry axis only where that axis lies
/// off the first beyond the tolerance and beyond its own noise
/// ([`Harmonic::correction_rad`]).
pub(super) fn measure_auto(
    image: &Image,
    config: &MeasureConfig,
) -> Result<FrameMeasurement, MeasureError> {
    let (start, guess) = auto_start(image, config)?;
    let (m, harmonic) = measure_image(image, config, &start, guess)?;
    match harmonic.and_then(|h| h.correction_rad()) {
        Some(offset) => {
            let direction = guess + offset;
            let start = leading_start(image, config, start.coarse, direction)?;
            measure_image(image, config, &start, direction).map(|(m, _)| m)
        }
        None => Ok(m),
    }
}

/// The estimated direction ([`direction_estimate`], 0 without a quick line) and the
/// apex search's start over its leading half-plane.
fn auto_start(image: &Image, config: &MeasureConfig) -> Result<(ApexStart, f64), MeasureError> {
    let all = apex_start(
        image,
        config,
        (0.0, std::f64::consts::PI),
        config.contour_angles,
    )?;
    let guess = direction_estimate(config, &all).unwrap_or(0.0);
    Ok((leading_start(image, config, all.coarse, guess)?, guess))
}

/// The apex search's start over the half-plane ahead of `direction`, as along a
/// given direction: behind a receded rear the wake's fringes are not the front's, and
/// started from the extrema of the profile over every direction, which mix the two,
/// the apex search of a ζ = 0.6 frame (138 µm) read the front radius 24 px off and ζ
/// as 0.98–1.04.
fn leading_start(
    image: &Image,
    config: &MeasureConfig,
    coarse: apex::Coarse,
    direction: f64,
) -> Result<ApexStart, MeasureError> {
    let half = config.apex_half_angle_deg.to_radians();
    extrema_start(image, config, coarse, (direction, half), 0)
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

/// The variance of a line's radii (px, per sector, as for [`harmonics`]) about its
/// mean and first three harmonics `h`, px² (0 with fewer than eight radii).
fn scatter_variance(rho_px: &[Option<f64>], h: &[f64; 6]) -> f64 {
    let n = rho_px.len();
    let found: Vec<(f64, f64)> = rho_px
        .iter()
        .enumerate()
        .filter_map(|(j, rho)| rho.map(|r| (2.0 * std::f64::consts::PI * j as f64 / n as f64, r)))
        .collect();
    if found.len() < 8 {
        return 0.0;
    }
    let mean = found.iter().map(|p| p.1).sum::<f64>() / found.len() as f64;
    let squares: f64 = found
        .iter()
        .map(|&(theta, rho)| {
            let model = (0..3).fold(mean, |m, k| {
                let (sin, cos) = ((k + 1) as f64 * theta).sin_cos();
                m + h[2 * k] * cos + h[2 * k + 1] * sin
            });
            (rho - model).powi(2)
        })
        .sum();
    squares / (found.len() - 7) as f64
}

/// The leading edge's direction from a line's harmonics `[c1, s1, c2, s2, c3, s3]`
/// ([`harmonics`]), rad in `(−π, π]` from the direction it was read along: the
/// sliding axis — the second harmonic's minimum ([`sliding_half_axes`]) — at the end
/// where the third harmonic is positive.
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
/// harmonic positive towards the front, nought across. A free line (MODEL.md §10)
/// has a smaller one, of either sign about the apex (−0.0021 a at ā = 1, Pe0 = 25,
/// which leaves the footprint at 87°); the quick line's, read at the half-way
/// crossing about the fringes' centre, pointed to the front on every free line tried
/// (docs/validation.md §9), by 0.04 px at its thinnest: too thin to tell the axis
/// from the cross-axis, whose third harmonic is the noise's, so the third harmonic
/// only chooses between the two ends of the axis the second gives.
fn line_direction(h: &[f64; 6]) -> f64 {
    let third = |psi: f64| h[4] * (3.0 * psi).cos() + h[5] * (3.0 * psi).sin();
    let [one, other] = sliding_half_axes(h);
    if third(other) > third(one) {
        other
    } else {
        one
    }
}

/// The two half-axes of the sliding axis, rad in `(−π, π]`: where the line's second
/// harmonic (of [`harmonics`]) is smallest. The line is shorter along the sliding
/// axis than across it: it lies inside the footprint (`ρ̄ ≤ 1`, MODEL.md §7, §10)
/// and reaches it at ±90° (the SI's line; a free line leaves it between 87° and
/// 121°, `ρ̄(90°) ≥ 0.99`), while its rear recedes most on the axis, so that
/// `c2 = −(1/π) ∫ (a − ρ) cos 2θ dθ` is negative along the axis (the solver's free
/// lines: −0.0027 a to −0.044 a, five to fifty times their third harmonic).
fn sliding_half_axes(h: &[f64; 6]) -> [f64; 2] {
    // `half_axes` starts at `½ atan2(s2, c2)`, the second harmonic's maximum.
    let axes = half_axes(h);
    [axes[1], axes[3]]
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
/// edges' own and the apex's, which shifts the whole line), the first three of
/// [`harmonics`] for its direction, and the standard error of its second harmonic's
/// axis.
#[derive(Debug, Clone, Copy)]
pub(super) struct Harmonic {
    mean: f64,
    c: f64,
    s: f64,
    c_stderr: f64,
    s_stderr: f64,
    /// The harmonics of [`harmonics`], px.
    all: [f64; 6],
    /// The standard error of the second harmonic's axis `½ atan2(s2, c2)`, rad, from
    /// the edges' own errors (an apex shift `d` moves the second harmonic by
    /// `d²/(4ρ)`, second order).
    axis_stderr_rad: f64,
}

impl Harmonic {
    /// The leading edge's angle from the direction measured along: the line's
    /// sliding axis (its second harmonic's minimum, [`sliding_half_axes`]) nearest
    /// that direction.
    /// The end is the quick line's ([`line_direction`]): measured about an apex
    /// found over the leading half-plane, a line's harmonics confirm the axis they
    /// were read along, not which end leads.
    fn offset_rad(&self) -> f64 {
        sliding_half_axes(&self.all)
            .into_iter()
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(0.0)
    }

    /// The turn to measure along again, rad: [`Self::offset_rad`] where the line has
    /// a direction ([`Self::significant`]) and its axis lies off the direction
    /// measured along by more than [`DIRECTION_TOLERANCE_RAD`] and by more than three
    /// of its own standard errors; None where the measurement stands. Near ζ = 1 the
    /// second harmonic is small (1.1 px at ζ = 0.97 on a 145 px contact) and the
    /// edges' noise turns its axis by ≈ 1°–4°: without its error the test sent
    /// noisy frames whose quick direction was within 1.7° along an axis 2.4°–4° off.
    fn correction_rad(&self) -> Option<f64> {
        let offset = self.offset_rad();
        (self.significant()
            && offset.abs() > DIRECTION_TOLERANCE_RAD.max(3.0 * self.axis_stderr_rad))
        .then_some(offset)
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

/// The harmonics of `contour` (radii px, with the edges' own standard errors
/// `edge_se_px`) and the apex covariance `apex_covariance` along `direction`
/// ([`Harmonic`]); None without a line in half the sectors.
pub(super) fn first_harmonic(
    rho_px: &[Option<f64>],
    edge_se_px: &[Option<f64>],
    apex_covariance: &[f64; 3],
    direction: f64,
) -> Option<Harmonic> {
    let n = rho_px.len();
    let (mut mean, mut c, mut s) = (0.0, 0.0, 0.0);
    // Variances of (c1, s1, c2, s2) from the edges' own errors, and the sums of the
    // squared weights of (c2, s2) for the line's scatter.
    let (mut var, mut weights, mut found) = ([0.0f64; 4], [0.0f64; 2], 0usize);
    for (j, (rho, se)) in rho_px.iter().zip(edge_se_px).enumerate() {
        let (Some(rho), Some(se)) = (rho, se) else {
            continue;
        };
        let theta = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
        let (sin, cos) = theta.sin_cos();
        let (sin2, cos2) = (2.0 * theta).sin_cos();
        mean += rho;
        c += rho * cos;
        s += rho * sin;
        for (v, w) in var.iter_mut().zip([cos, sin, cos2, sin2]) {
            *v += (se * w).powi(2);
        }
        weights[0] += cos2 * cos2;
        weights[1] += sin2 * sin2;
        found += 1;
    }
    if 2 * found < n {
        return None;
    }
    let f = 2.0 / found as f64;
    let all = harmonics(rho_px);
    // The line's scatter about its first three harmonics stands for the edges' errors
    // where it is larger: a dust speck on the line moves one edge by a pixel or more,
    // which that edge's fit does not see.
    let scatter = scatter_variance(rho_px, &all);
    let (var_c2, var_s2) = (
        var[2].max(scatter * weights[0]),
        var[3].max(scatter * weights[1]),
    );
    let (c2, s2) = (all[2], all[3]);
    let axis_stderr_rad =
        0.5 * f * (s2 * s2 * var_c2 + c2 * c2 * var_s2).sqrt() / (c2 * c2 + s2 * s2);
    Some(Harmonic {
        all,
        mean: mean / found as f64,
        c: f * c,
        s: f * s,
        c_stderr: (f * f * var[0] + apex_variance_along(apex_covariance, direction)).sqrt(),
        s_stderr: (f * f * var[1]
            + apex_variance_along(apex_covariance, direction + std::f64::consts::FRAC_PI_2))
        .sqrt(),
        axis_stderr_rad,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::images::synth::{render_frame, ContactLine, FrameContact, SynthConfig};

    /// A 138 µm contact with `line`, its leading edge at `degrees`, its apex moved by
    /// (0.137, −0.291) px per step `j` from (300.2, 299.7).
    fn contact_at(j: usize, degrees: f64, line: ContactLine) -> FrameContact {
        FrameContact {
            t_s: 0.0,
            apex_x_px: 300.2 + 0.137 * j as f64,
            apex_y_px: 299.7 - 0.291 * j as f64,
            a_m: 138e-6,
            line,
            sliding_direction_rad: degrees.to_radians(),
        }
    }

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
                    let contact = contact_at(j, degrees, ContactLine::Ellipse { zeta });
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

    /// Measures `frame` with `auto`, checks that it was measured once (the measured
    /// line confirms the quick direction: the same bits as [`measure_auto`]) and
    /// returns the measurement with its direction's error from `degrees`, degrees.
    fn measured_once(
        frame: &crate::images::Frame,
        degrees: f64,
        label: &str,
    ) -> (FrameMeasurement, f64) {
        let config = MeasureConfig::default();
        let image = config.image(frame).unwrap();
        let (start, guess) = auto_start(&image, &config).unwrap();
        let (m, harmonic) = measure_image(&image, &config, &start, guess).unwrap();
        let h = harmonic.unwrap();
        assert!(
            h.correction_rad().is_none(),
            "{label}: measured again, {:.2}° from {:.2}° (3σ {:.2}°)",
            h.offset_rad().to_degrees(),
            guess.to_degrees(),
            3.0 * h.axis_stderr_rad.to_degrees()
        );
        assert_eq!(measure_auto(&image, &config).unwrap(), m, "{label}");
        let found = m.sliding_direction_deg.unwrap();
        (m, (found - degrees + 540.0).rem_euclid(360.0) - 180.0)
    }

    /// ζ = 0.6: started from the extrema over every direction, which mix the front's
    /// fringes with the wake's, the apex search read the front 24 px off (ζ ≈ 1) and
    /// the measured line sent some frames along a second direction, 2°–3° off. The
    /// ζ = 0.97 frames of seed 5 (a dust speck on the line) were measured again along
    /// an axis 2.3°–3.8° off by the edges' noise.
    #[test]
    fn a_receded_contact_is_measured_once_along_its_direction() {
        let synth = SynthConfig::default();
        let mut frames = Vec::new();
        for seed in [4, 5] {
            for (j, degrees) in [0.0f64, 57.0, 130.0, 200.0, 301.0].into_iter().enumerate() {
                frames.push((0.6, seed, j, degrees));
            }
        }
        frames.extend([(0.97, 5, 0, 0.0), (0.97, 5, 1, 57.0)]);
        for (zeta, seed, j, degrees) in frames {
            let synth = SynthConfig {
                seed,
                ..synth.clone()
            };
            let contact = contact_at(j, degrees, ContactLine::Ellipse { zeta });
            let (frame, truth) = render_frame(&contact, &synth, j).unwrap();
            let label = format!("ζ = {zeta}, seed {seed}, {degrees}°");
            let (m, off) = measured_once(&frame, degrees, &label);
            assert!(off.abs() < 1.5, "{label}: {off:.2}° off");
            let da_px = (m.a_m.unwrap() - truth.a_m) / synth.pixel_size_m;
            assert!(da_px.abs() < 0.5, "{label}: a {da_px:.2} px off");
            assert!(
                (m.zeta.unwrap() - truth.zeta).abs() < 0.005,
                "{label}: ζ {:?}",
                m.zeta
            );
        }
    }

    /// Free lines (MODEL.md §10) leave the footprint at 87°–106° rather than 90° and
    /// recede less on the axis than the SI's semi-ellipse of the same ζ: the third
    /// harmonic of the quick line still points to the front (0.04–1.7 px on these
    /// lines), the second gives the axis, and every frame is measured once.
    #[test]
    fn free_lines_lead_at_their_round_end() {
        let free = crate::free::FreeModel::new(crate::FreeConfig::default()).unwrap();
        let states = [
            free.steady(4.0).unwrap(),
            free.steady(25.0).unwrap(),
            free.rate(1.0, 25.0).unwrap(),
            free.rate(1.2, 4.0).unwrap(),
        ];
        // Seed 5 (dust on the line) at every direction; seed 14 at 301° read the
        // ā = 1.2 line's cross-axis when the third harmonic chose among all four
        // half-axes of the second.
        let mut frames: Vec<(usize, u64, usize, f64)> = Vec::new();
        for k in 0..states.len() {
            for (j, degrees) in [0.0f64, 57.0, 130.0, 200.0, 301.0].into_iter().enumerate() {
                frames.push((k, 5, j, degrees));
            }
        }
        frames.push((3, 14, 4, 301.0));
        for (k, seed, j, degrees) in frames {
            let state = &states[k];
            let synth = SynthConfig {
                seed,
                ..SynthConfig::default()
            };
            let line = ContactLine::from_contour(state.line.as_ref().unwrap(), 181);
            let (frame, truth) = render_frame(&contact_at(j, degrees, line), &synth, j).unwrap();
            let label = format!(
                "ā = {:.3}, Pe0 = {}, seed {seed}, {degrees}°",
                state.abar, state.pe0
            );
            let (m, off) = measured_once(&frame, degrees, &label);
            assert!(off.abs() < 2.0, "{label}: {off:.2}° off");
            assert!(
                (m.zeta.unwrap() - truth.zeta).abs() < 0.005,
                "{label}: ζ {:?}",
                m.zeta
            );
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
