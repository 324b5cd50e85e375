//! The sliding direction read from the frame
//! ([`SlidingDirection::Auto`](super::SlidingDirection::Auto)): a quick line about the
//! fringes' centre gives the direction to measure along, the measured line's first
//! harmonic confirms it or gives the one to measure along again.

use super::{
    apex, apex_start, apex_variance_along, measure_image, profile, ApexStart, FrameMeasurement,
    Image, MeasureConfig, MeasureError, PolarSpec, RAYS,
};

/// How far the leading edge may lie from the direction measured along before `auto`
/// measures again, rad: at 2° the rear radius of an elliptical rear moves by the
/// fraction `½(1 − ζ²) δ²` ≈ 10⁻⁴ (ζ = 0.9), the front and the apex not at all (their
/// sectors end 15° and 5° short of the rear).
const DIRECTION_TOLERANCE_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;

/// [`SlidingDirection::Auto`](super::SlidingDirection::Auto): the profile's extrema over every direction, the
/// direction estimated from a quick line about the fringes' centre
/// ([`direction_estimate`]), the measurement along it, and a second one along the
/// measured line's first harmonic only when that lies significantly (3σ) and by more
/// than [`DIRECTION_TOLERANCE_RAD`] off the first.
pub(super) fn measure_auto(
    image: &Image,
    config: &MeasureConfig,
) -> Result<FrameMeasurement, MeasureError> {
    let start = apex_start(image, config, 0.0, std::f64::consts::PI)?;
    let guess = direction_estimate(image, config, &start).unwrap_or(0.0);
    let (m, harmonic) = measure_image(image, config, &start, guess)?;
    match harmonic {
        Some(h) if h.significant() && h.offset_rad().abs() > DIRECTION_TOLERANCE_RAD => {
            measure_image(image, config, &start, guess + h.offset_rad()).map(|(m, _)| m)
        }
        _ => Ok(m),
    }
}

/// The leading edge's direction from one polar pass (every other row and column)
/// about the centre of the fringe circles over every direction (one round of
/// [`apex::fringe_centre`]): each sector's line where its profile first crosses
/// half-way from the contact level to its first bright fringe, then the first
/// harmonic of that line. The centre sits off the apex along the sliding axis (the
/// fringes behind a receded edge are not the front's), which moves the line's
/// harmonic but not its direction. None without a line in half the sectors.
fn direction_estimate(image: &Image, config: &MeasureConfig, start: &ApexStart) -> Option<f64> {
    let (coarse, extrema) = (&start.coarse, &start.extrema);
    let (x, y, radii, _) = apex::fringe_centre(
        image,
        coarse.x,
        coarse.y,
        extrema,
        0.0,
        std::f64::consts::PI,
        RAYS,
    )?;
    let a = coarse.radius;
    let first_dark = radii.get(1).copied().filter(|r| r.is_finite())?;
    let spacing = (first_dark - a).max(4.0) / 2.0;
    let n = config.contour_angles;
    let spec = PolarSpec {
        cx: x,
        cy: y,
        direction: 0.0,
        front_half_angle: 0.0,
        r_in: (a - 2.5 * spacing).clamp(0.2 * a, 0.55 * a),
        r_front_out: 0.0,
        r_edge_out: first_dark,
        n_theta: n,
        stride: 2,
    };
    let polar = profile::accumulate(image, &spec);
    let sectors: Vec<Vec<(f64, f64, f64)>> = polar
        .sectors
        .iter()
        .map(|b| b.points(spec.r_in, spec.r_edge_out))
        .collect();
    let (sum, count) = sectors
        .iter()
        .flatten()
        .filter(|p| p.0 < a - spacing)
        .fold((0.0, 0.0), |(s, c), p| (s + p.1 * p.2, c + p.2));
    let level = sum / count;
    let (mut sx, mut sy, mut found) = (0.0, 0.0, 0);
    for (j, points) in sectors.iter().enumerate() {
        let bright = points.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        if let Some(rho) = profile::crossing(points, spec.r_in, 0.5 * (level + bright)) {
            let theta = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
            sx += rho * theta.cos();
            sy += rho * theta.sin();
            found += 1;
        }
    }
    (2 * found >= n && level.is_finite()).then(|| sy.atan2(sx))
}

/// The first harmonic of a measured line `ρ(θ)`, `ρ ≈ ρ0 + c cos θ + s sin θ` (θ from
/// the direction measured along), with the standard errors of `c` and `s` (the edges'
/// own and the apex's, which shifts the whole line).
#[derive(Debug, Clone, Copy)]
pub(super) struct Harmonic {
    mean: f64,
    c: f64,
    s: f64,
    c_stderr: f64,
    s_stderr: f64,
}

impl Harmonic {
    /// The leading edge's angle from the direction measured along (the harmonic
    /// points to the longest radius, opposite the most receded side).
    fn offset_rad(&self) -> f64 {
        self.s.atan2(self.c)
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
        mean: mean / found as f64,
        c: f * c,
        s: f * s,
        c_stderr: (f * f * var_c + apex_variance_along(apex_covariance, direction)).sqrt(),
        s_stderr: (f * f * var_s
            + apex_variance_along(apex_covariance, direction + std::f64::consts::FRAC_PI_2))
        .sqrt(),
    })
}
