//! Synthetic contact images with ground truth (MODEL.md §12).
//!
//! A frame is rendered in three stages:
//!
//! 1. **Gap.** About the apex, in the sliding frame (`θ = 0` the leading edge), the
//!    contact is `r ≤ a ρ̄(θ)`. Outside it on the undisturbed side the gap is the
//!    sphere's, `h = (r² − a²)/(2R)` (§12). Behind a receded rear edge (`ρ̄(θ) < 1`) the
//!    film has not re-swollen (the wake): this renderer takes
//!    `h = (r² − (aρ̄)²)/(2R)`, which starts at 0 on the contact line with the slope
//!    `aρ̄/R`, has the sphere's curvature, and stays above the sphere's gap by the
//!    constant `a²(1 − ρ̄²)/(2R)` (the film behind remains compressed by that much;
//!    it re-swells over `v τ`, far beyond the field). The model does not give the wake;
//!    this profile is a stated stand-in, and the measurement does not assume it (its
//!    local gap slope and curvature are free). A wake with a slope break within the
//!    first fringe would not be followed by that local fit.
//! 2. **Optics.** The spectrally and aperture-averaged intensity of
//!    [`Optics::intensity`], scaled so that the background far from the contact gives
//!    [`Camera::background_counts`], times an illumination gradient and dust specks
//!    (dark blobs, fixed in the field of view across frames), then blurred by a Gaussian
//!    point-spread function (which also stands for the pixels' area).
//! 3. **Camera.** Shot noise (Gaussian approximation of Poisson statistics in
//!    electrons), read noise, dark offset, rounding to integer counts and 12-bit
//!    clipping (0..4095).
//!
//! Pixel `(column, row)` is sampled at its centre, the point `(column, row)` of the
//! image plane; positions are given in that frame (column to the right, row down).
//! All randomness is seeded: the noise of frame `i` comes from the ChaCha stream `i` of
//! [`SynthConfig::seed`], the dust from a stream of its own, so a stack renders to the
//! same bits whatever the thread count.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::optics::{Gap, Optics};
use super::Frame;
use crate::free::ContourLine;
use crate::limits::{self, CountLimit, Limit};

/// The largest count of a 12-bit camera.
pub const MAX_COUNTS: f64 = 4095.0;

/// A synthetic stack cannot be rendered as asked.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SynthError {
    /// An input is out of its domain.
    #[error("synthetic frame {frame:?}: {field} = {} is out of range, expected {expected}", crate::limits::readable(*.value))]
    OutOfRange {
        frame: Option<usize>,
        field: &'static str,
        value: f64,
        expected: String,
    },
    /// A sampled contact line is malformed.
    #[error("synthetic frame {frame:?}: contact line: {detail}")]
    BadLine {
        frame: Option<usize>,
        detail: String,
    },
}

/// The contact line `ρ̄(θ)` in units of the front radius `a`, θ from the leading edge
/// (MODEL.md §7, §10); even in θ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ContactLine {
    /// `ρ̄ ≡ 1`.
    Circle,
    /// The SI's family: circular front, semi-ellipse of semi-axis ζ at the rear
    /// (MODEL.md §7), `0 < ζ ≤ 1`.
    Ellipse { zeta: f64 },
    /// Samples of `ρ̄` at increasing angles from 0 to π (radians), linearly
    /// interpolated, every value in `(0, 1]`; e.g. a free line of §10.
    Sampled {
        theta_rad: Vec<f64>,
        rho_bar: Vec<f64>,
    },
}

impl ContactLine {
    /// The free line of MODEL.md §10 sampled at `samples` (≥ 2) equally spaced angles
    /// over `[0, π]`.
    pub fn from_contour(line: &ContourLine, samples: usize) -> Self {
        let n = samples.max(2);
        let theta_rad: Vec<f64> = (0..n)
            .map(|i| std::f64::consts::PI * i as f64 / (n - 1) as f64)
            .collect();
        let rho_bar = theta_rad.iter().map(|&t| line.radius(t)).collect();
        ContactLine::Sampled { theta_rad, rho_bar }
    }

    /// Checks the line's parameters (`frame` names the frame in the error).
    pub fn validate(&self, frame: Option<usize>) -> Result<(), SynthError> {
        match self {
            ContactLine::Circle => Ok(()),
            ContactLine::Ellipse { zeta } => {
                if zeta.is_finite() && *zeta > 0.0 && *zeta <= 1.0 {
                    Ok(())
                } else {
                    Err(SynthError::OutOfRange {
                        frame,
                        field: "zeta",
                        value: *zeta,
                        expected: "0 < ζ ≤ 1".to_string(),
                    })
                }
            }
            ContactLine::Sampled { theta_rad, rho_bar } => {
                let bad = |detail: String| Err(SynthError::BadLine { frame, detail });
                if theta_rad.len() != rho_bar.len() || theta_rad.len() < 2 {
                    return bad(format!(
                        "{} angles and {} radii: expected as many, at least 2",
                        theta_rad.len(),
                        rho_bar.len()
                    ));
                }
                let pi = std::f64::consts::PI;
                let (first, last) = (theta_rad[0], theta_rad[theta_rad.len() - 1]);
                if first.abs() > 1e-9 || (last - pi).abs() > 1e-9 {
                    return bad(format!("angles span {first} to {last}: expected 0 to π"));
                }
                if let Some(i) = theta_rad
                    .windows(2)
                    .position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
                {
                    return bad(format!("angle {} does not increase", i + 1));
                }
                if let Some(i) = rho_bar
                    .iter()
                    .position(|r| !(r.is_finite() && *r > 0.0 && *r <= 1.0))
                {
                    return bad(format!("radius {i} = {}: expected in (0, 1]", rho_bar[i]));
                }
                Ok(())
            }
        }
    }

    /// `ρ̄(θ)` from the direction cosines `(cos θ, sin θ)` of a point.
    fn radius_cs(&self, c: f64, s: f64) -> f64 {
        match self {
            ContactLine::Circle => 1.0,
            ContactLine::Ellipse { zeta } => {
                if c >= 0.0 {
                    1.0
                } else {
                    1.0 / (c * c / (zeta * zeta) + s * s).sqrt()
                }
            }
            ContactLine::Sampled { .. } => self.radius(s.abs().atan2(c)),
        }
    }

    /// `ρ̄(θ)` at any angle θ (radians from the leading edge).
    pub fn radius(&self, theta: f64) -> f64 {
        match self {
            ContactLine::Sampled { theta_rad, rho_bar } => {
                let t = theta.rem_euclid(2.0 * std::f64::consts::PI);
                let t = if t > std::f64::consts::PI {
                    2.0 * std::f64::consts::PI - t
                } else {
                    t
                };
                let j = theta_rad
                    .partition_point(|&x| x <= t)
                    .clamp(1, theta_rad.len() - 1);
                let (t0, t1) = (theta_rad[j - 1], theta_rad[j]);
                let w = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
                rho_bar[j - 1] * (1.0 - w) + rho_bar[j] * w
            }
            _ => self.radius_cs(theta.cos(), theta.sin()),
        }
    }

    /// The contact area over `a²`: `½ ∮ ρ̄² dθ` (π for a circle, `π/2 + πζ/2` for the
    /// SI's shape).
    pub fn area_factor(&self) -> f64 {
        let pi = std::f64::consts::PI;
        match self {
            ContactLine::Circle => pi,
            ContactLine::Ellipse { zeta } => 0.5 * pi * (1.0 + zeta),
            ContactLine::Sampled { .. } => {
                let n = 2048;
                let h = pi / n as f64;
                (0..=n)
                    .map(|i| {
                        let w = if i == 0 || i == n { 0.5 } else { 1.0 };
                        w * self.radius(i as f64 * h).powi(2)
                    })
                    .sum::<f64>()
                    * h
            }
        }
    }
}

/// One frame's contact, the renderer's input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameContact {
    /// Time of the frame, s.
    pub t_s: f64,
    /// Apex (the fringes' centre) column, px (sub-pixel).
    pub apex_x_px: f64,
    /// Apex row, px.
    pub apex_y_px: f64,
    /// Front (footprint) radius `a`, m.
    pub a_m: f64,
    /// Contact line in units of `a`.
    pub line: ContactLine,
    /// Direction of the leading edge in the image, radians from the `+column` axis
    /// towards `+row`.
    pub sliding_direction_rad: f64,
}

/// A trapped-water patch or gas cavity inside the contact: a disc of water gap.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BrightSpot {
    /// Centre along the sliding direction from the apex, in units of `a`.
    pub offset_x_bar: f64,
    /// Centre across the sliding direction, in units of `a`.
    pub offset_y_bar: f64,
    /// Radius of the patch, m.
    pub radius_m: f64,
    /// Water gap inside the patch, m (≈ 100 nm: a bright fringe).
    pub gap_m: f64,
}

/// The camera and illumination of a synthetic stack.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Camera {
    /// Standard deviation of the Gaussian point-spread function, px (default 1).
    pub psf_sigma_px: f64,
    /// Counts above the dark offset of the background far from the contact (default
    /// 900: the zero-order fringe swings by ≈ 600 counts).
    pub background_counts: f64,
    /// Dark offset, counts (default 100).
    pub dark_offset_counts: f64,
    /// Camera gain, counts per photo-electron (default 0.25: 16 000 e⁻ full well).
    pub gain_counts_per_electron: f64,
    /// Read noise, counts rms (default 2).
    pub read_noise_counts: f64,
    /// Relative change of the illumination across the frame width (default 0.05).
    pub illumination_gradient: f64,
    /// Direction of the illumination gradient, radians from `+column` (default 0.6).
    pub illumination_gradient_angle_rad: f64,
    /// Number of dust specks (default 6), placed at random (seeded) in the field.
    pub dust_specks: usize,
    /// Gaussian radius of a speck, px (default 3).
    pub dust_radius_px: f64,
    /// Fraction of the light a speck removes at its centre (default 0.4).
    pub dust_depth: f64,
    /// An optional bright spot inside the contact (default none).
    pub bright_spot: Option<BrightSpot>,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            psf_sigma_px: 1.0,
            background_counts: 900.0,
            dark_offset_counts: 100.0,
            gain_counts_per_electron: 0.25,
            read_noise_counts: 2.0,
            illumination_gradient: 0.05,
            illumination_gradient_angle_rad: 0.6,
            dust_specks: 6,
            dust_radius_px: 3.0,
            dust_depth: 0.4,
            bright_spot: None,
        }
    }
}

/// Everything a synthetic stack needs besides the contacts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SynthConfig {
    /// Frame width, px (default 600, the paper's camera).
    pub width: usize,
    /// Frame height, px (default 600).
    pub height: usize,
    /// Pixel size in the object plane, m (default 0.95 µm: a 138 µm contact spans
    /// ≈ 290 px as in the paper's images).
    pub pixel_size_m: f64,
    /// Probe radius `R`, m (default 25.9 mm).
    pub probe_radius_m: f64,
    /// Optics (default: the paper's, [`Optics::default`]).
    pub optics: Optics,
    /// Camera and illumination.
    pub camera: Camera,
    /// Seed of every random number.
    pub seed: u64,
}

impl Default for SynthConfig {
    fn default() -> Self {
        Self {
            width: 600,
            height: 600,
            pixel_size_m: 0.95e-6,
            probe_radius_m: 25.9e-3,
            optics: Optics::default(),
            camera: Camera::default(),
            seed: 1,
        }
    }
}

/// What a synthetic frame shows, exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GroundTruth {
    /// Frame index in the stack.
    pub frame: usize,
    /// Time, s.
    pub t_s: f64,
    /// Front (footprint) radius `a`, m.
    pub a_m: f64,
    /// Rear radius on the sliding axis `a ρ̄(π)`, m.
    pub rear_radius_m: f64,
    /// `ρ̄(π)`, the rear/front ratio.
    pub zeta: f64,
    /// Apex column, px.
    pub center_x_px: f64,
    /// Apex row, px.
    pub center_y_px: f64,
    /// Contact area `a² · ½∮ρ̄² dθ`, m².
    pub area_m2: f64,
}

/// A time series point of a simulated experiment: time, front radius and line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesPoint {
    /// Time, s.
    pub t_s: f64,
    /// Front radius `a`, m.
    pub a_m: f64,
    /// Contact line in units of `a`.
    pub line: ContactLine,
}

/// The per-frame contacts of a simulated experiment seen by a fixed camera: the apex
/// stays at `(apex_x_px, apex_y_px)` and the leading edge points along
/// `sliding_direction_rad`. Model-agnostic: any `(t, a, line)` sequence, e.g. the
/// samples of a [`crate::ProtocolReport`] as
/// `SeriesPoint { t_s: s.t_tot_s, a_m: s.a_m, line: ContactLine::Ellipse { zeta: s.zeta } }`.
pub fn contacts_from_series<I>(
    points: I,
    apex_x_px: f64,
    apex_y_px: f64,
    sliding_direction_rad: f64,
) -> Vec<FrameContact>
where
    I: IntoIterator<Item = SeriesPoint>,
{
    points
        .into_iter()
        .map(|p| FrameContact {
            t_s: p.t_s,
            apex_x_px,
            apex_y_px,
            a_m: p.a_m,
            line: p.line,
            sliding_direction_rad,
        })
        .collect()
}

/// The gap at `(x, y)` (m, sliding frame about the apex) of a contact of front radius
/// `a_m` and line `line` under a sphere of radius `radius_m` (module docs, stage 1).
pub fn gap_at(x_m: f64, y_m: f64, a_m: f64, line: &ContactLine, radius_m: f64) -> Gap {
    let r = x_m.hypot(y_m);
    let (c, s) = if r > 0.0 {
        (x_m / r, y_m / r)
    } else {
        (1.0, 0.0)
    };
    let rho_bar = line.radius_cs(c, s);
    let rho = a_m * rho_bar;
    if r <= rho {
        return Gap::Contact;
    }
    let edge = if rho_bar < 1.0 { rho } else { a_m };
    Gap::Water {
        h_m: ((r * r - edge * edge) / (2.0 * radius_m)).max(0.0),
    }
}

fn out_of_range(
    frame: Option<usize>,
    field: &'static str,
    value: f64,
    ok: bool,
    expected: &str,
) -> Result<(), SynthError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(SynthError::OutOfRange {
            frame,
            field,
            value,
            expected: expected.to_string(),
        })
    }
}

/// `value` within the supported range `limit` of [`crate::limits`] (the command
/// line's and the files' too).
fn within(field: &'static str, value: f64, limit: &Limit) -> Result<(), SynthError> {
    out_of_range(
        None,
        field,
        value,
        limit.contains(value),
        &limit.range_text(),
    )
}

/// A whole number within the supported range `limit` of [`crate::limits`].
fn counted(field: &'static str, value: usize, limit: &CountLimit) -> Result<(), SynthError> {
    let ok = limit.check(value as u64).is_ok();
    out_of_range(None, field, value as f64, ok, &limit.range_text())
}

impl SynthConfig {
    /// Checks the configuration.
    pub fn validate(&self) -> Result<(), SynthError> {
        let c = &self.camera;
        let f = None;
        counted("width", self.width, &limits::FRAME_SIDE)?;
        counted("height", self.height, &limits::FRAME_SIDE)?;
        within("pixel_size_m", self.pixel_size_m, &limits::PIXEL_SIZE)?;
        within("probe_radius_m", self.probe_radius_m, &limits::RADIUS)?;
        within("psf_sigma_px", c.psf_sigma_px, &limits::PSF_SIGMA)?;
        within(
            "background_counts",
            c.background_counts,
            &limits::BACKGROUND_COUNTS,
        )?;
        within(
            "dark_offset_counts",
            c.dark_offset_counts,
            &limits::DARK_OFFSET,
        )?;
        within(
            "gain_counts_per_electron",
            c.gain_counts_per_electron,
            &limits::GAIN,
        )?;
        within(
            "read_noise_counts",
            c.read_noise_counts,
            &limits::READ_NOISE,
        )?;
        within(
            "illumination_gradient",
            c.illumination_gradient,
            &limits::GRADIENT,
        )?;
        counted("dust_specks", c.dust_specks, &limits::DUST)?;
        out_of_range(
            f,
            "illumination_gradient_angle_rad",
            c.illumination_gradient_angle_rad,
            true,
            "finite",
        )?;
        out_of_range(
            f,
            "dust_radius_px",
            c.dust_radius_px,
            c.dust_radius_px > 0.0 && c.dust_radius_px < 100.0,
            "0 to 100 px",
        )?;
        out_of_range(
            f,
            "dust_depth",
            c.dust_depth,
            (0.0..=1.0).contains(&c.dust_depth),
            "0 to 1",
        )?;
        if let Some(b) = &c.bright_spot {
            out_of_range(
                f,
                "bright_spot.radius_m",
                b.radius_m,
                b.radius_m > 0.0,
                "positive",
            )?;
            out_of_range(
                f,
                "bright_spot.gap_m",
                b.gap_m,
                b.gap_m >= 0.0 && b.gap_m < 1e-5,
                "0 to 10 µm",
            )?;
            out_of_range(
                f,
                "bright_spot.offset_x_bar",
                b.offset_x_bar,
                true,
                "finite",
            )?;
            out_of_range(
                f,
                "bright_spot.offset_y_bar",
                b.offset_y_bar,
                true,
                "finite",
            )?;
        }
        Ok(())
    }

    /// Dust specks `(column, row)`, the same in every frame.
    fn dust(&self) -> Vec<(f64, f64)> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(u64::MAX);
        (0..self.camera.dust_specks)
            .map(|_| {
                (
                    rng.random::<f64>() * self.width as f64,
                    rng.random::<f64>() * self.height as f64,
                )
            })
            .collect()
    }
}

fn validate_contact(contact: &FrameContact, index: usize) -> Result<(), SynthError> {
    let f = Some(index);
    out_of_range(
        f,
        "a_m",
        contact.a_m,
        // zero: the first frame of a slide from first contact touches at a point
        contact.a_m >= 0.0 && contact.a_m < 0.1,
        "0 (a point contact) to 10 cm",
    )?;
    out_of_range(
        f,
        "apex_x_px",
        contact.apex_x_px,
        contact.apex_x_px.abs() < 1e6,
        "finite",
    )?;
    out_of_range(
        f,
        "apex_y_px",
        contact.apex_y_px,
        contact.apex_y_px.abs() < 1e6,
        "finite",
    )?;
    out_of_range(f, "t_s", contact.t_s, true, "finite")?;
    out_of_range(
        f,
        "sliding_direction_rad",
        contact.sliding_direction_rad,
        true,
        "finite",
    )?;
    contact.line.validate(f)
}

/// The ground truth of `contact` as frame `index`.
pub fn ground_truth(contact: &FrameContact, index: usize) -> GroundTruth {
    let zeta = contact.line.radius(std::f64::consts::PI);
    GroundTruth {
        frame: index,
        t_s: contact.t_s,
        a_m: contact.a_m,
        rear_radius_m: contact.a_m * zeta,
        zeta,
        center_x_px: contact.apex_x_px,
        center_y_px: contact.apex_y_px,
        area_m2: contact.a_m * contact.a_m * contact.line.area_factor(),
    }
}

/// Separable Gaussian blur of `field` (`width × height`, row-major), edges replicated.
fn blur(field: &mut [f64], width: usize, height: usize, sigma: f64) {
    if sigma <= 0.0 {
        return;
    }
    let reach = (4.0 * sigma).ceil() as isize;
    let kernel: Vec<f64> = (-reach..=reach)
        .map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp())
        .collect();
    let total: f64 = kernel.iter().sum();
    let kernel: Vec<f64> = kernel.iter().map(|k| k / total).collect();
    let mut line = vec![0.0; width.max(height)];
    for row in 0..height {
        let src = &field[row * width..(row + 1) * width];
        for (col, out) in line.iter_mut().take(width).enumerate() {
            *out = kernel
                .iter()
                .enumerate()
                .map(|(k, w)| {
                    w * src
                        [(col as isize + k as isize - reach).clamp(0, width as isize - 1) as usize]
                })
                .sum();
        }
        field[row * width..(row + 1) * width].copy_from_slice(&line[..width]);
    }
    for col in 0..width {
        for (row, out) in line.iter_mut().take(height).enumerate() {
            *out = kernel
                .iter()
                .enumerate()
                .map(|(k, w)| {
                    let r =
                        (row as isize + k as isize - reach).clamp(0, height as isize - 1) as usize;
                    w * field[r * width + col]
                })
                .sum();
        }
        for (row, v) in line.iter().take(height).enumerate() {
            field[row * width + col] = *v;
        }
    }
}

/// Renders `contact` as frame `index` of a stack (module docs); pure in its inputs.
pub fn render_frame(
    contact: &FrameContact,
    config: &SynthConfig,
    index: usize,
) -> Result<(Frame, GroundTruth), SynthError> {
    config.validate()?;
    validate_contact(contact, index)?;
    Ok(render_validated(contact, config, index, &config.dust()))
}

fn render_validated(
    contact: &FrameContact,
    config: &SynthConfig,
    index: usize,
    dust: &[(f64, f64)],
) -> (Frame, GroundTruth) {
    let (w, h) = (config.width, config.height);
    let cam = &config.camera;
    let optics = &config.optics;
    let scale = cam.background_counts / optics.background_intensity();
    let (cd, sd) = (
        contact.sliding_direction_rad.cos(),
        contact.sliding_direction_rad.sin(),
    );
    let (cg, sg) = (
        cam.illumination_gradient_angle_rad.cos(),
        cam.illumination_gradient_angle_rad.sin(),
    );
    let px = config.pixel_size_m;
    let spot = cam.bright_spot;
    let mut field = vec![0.0; w * h];
    for row in 0..h {
        for col in 0..w {
            let (dx, dy) = (
                col as f64 - contact.apex_x_px,
                row as f64 - contact.apex_y_px,
            );
            let (x, y) = ((dx * cd + dy * sd) * px, (-dx * sd + dy * cd) * px);
            let mut gap = gap_at(x, y, contact.a_m, &contact.line, config.probe_radius_m);
            if let (Gap::Contact, Some(b)) = (gap, spot) {
                let (sx, sy) = (
                    x - b.offset_x_bar * contact.a_m,
                    y - b.offset_y_bar * contact.a_m,
                );
                if sx.hypot(sy) <= b.radius_m {
                    gap = Gap::Water { h_m: b.gap_m };
                }
            }
            let (gx, gy) = (col as f64 - 0.5 * w as f64, row as f64 - 0.5 * h as f64);
            let light = 1.0 + cam.illumination_gradient * (gx * cg + gy * sg) / w as f64;
            let shade: f64 = dust
                .iter()
                .map(|&(ux, uy)| {
                    let d2 = ((col as f64 - ux).powi(2) + (row as f64 - uy).powi(2))
                        / (cam.dust_radius_px * cam.dust_radius_px);
                    if d2 < 25.0 {
                        1.0 - cam.dust_depth * (-0.5 * d2).exp()
                    } else {
                        1.0
                    }
                })
                .product();
            field[row * w + col] = scale * light * shade * optics.intensity(gap);
        }
    }
    blur(&mut field, w, h, cam.psf_sigma_px);
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    rng.set_stream(index as u64);
    let read2 = cam.read_noise_counts * cam.read_noise_counts;
    let counts: Vec<f32> = field
        .iter()
        .map(|&signal| {
            let z: f64 = rng.sample(StandardNormal);
            let noisy =
                signal + (signal.max(0.0) * cam.gain_counts_per_electron + read2).sqrt() * z;
            (noisy + cam.dark_offset_counts)
                .round()
                .clamp(0.0, MAX_COUNTS) as f32
        })
        .collect();
    let frame = Frame::new(w, h, counts).expect("a rendered frame has finite pixels");
    (frame, ground_truth(contact, index))
}

/// Renders every contact (frame `i` from `contacts[i]`) in parallel; same bits whatever
/// the thread count.
pub fn render_stack(
    contacts: &[FrameContact],
    config: &SynthConfig,
) -> Result<Vec<(Frame, GroundTruth)>, SynthError> {
    config.validate()?;
    for (i, c) in contacts.iter().enumerate() {
        validate_contact(c, i)?;
    }
    let dust = config.dust();
    Ok(contacts
        .par_iter()
        .enumerate()
        .map(|(i, c)| render_validated(c, config, i, &dust))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(zeta: f64) -> FrameContact {
        FrameContact {
            t_s: 0.0,
            apex_x_px: 300.3,
            apex_y_px: 299.6,
            a_m: 138e-6,
            line: ContactLine::Ellipse { zeta },
            sliding_direction_rad: 0.0,
        }
    }

    #[test]
    fn the_gap_is_the_spheres_in_front_and_a_wake_behind() {
        let line = ContactLine::Ellipse { zeta: 0.9 };
        let (a, r) = (138e-6, 25.9e-3);
        assert_eq!(gap_at(100e-6, 0.0, a, &line, r), Gap::Contact);
        assert_eq!(gap_at(-120e-6, 0.0, a, &line, r), Gap::Contact);
        let Gap::Water { h_m } = gap_at(150e-6, 0.0, a, &line, r) else {
            panic!()
        };
        assert!((h_m - (150e-6f64.powi(2) - a * a) / (2.0 * r)).abs() < 1e-15);
        // Behind the receded rear the wake starts at 0 with the slope 0.9 a/R…
        let Gap::Water { h_m } = gap_at(-(0.9 * a + 1e-7), 0.0, a, &line, r) else {
            panic!()
        };
        assert!((h_m - 0.9 * a / r * 1e-7).abs() < 1e-12);
        // …and stays above the sphere's gap by a²(1 − ζ²)/(2R).
        let Gap::Water { h_m } = gap_at(-300e-6, 0.0, a, &line, r) else {
            panic!()
        };
        let sphere = (300e-6f64.powi(2) - a * a) / (2.0 * r);
        assert!((h_m - sphere - a * a * 0.19 / (2.0 * r)).abs() < 1e-15);
    }

    #[test]
    fn a_stack_renders_to_the_same_bits_whatever_the_thread_count() {
        let config = SynthConfig {
            width: 120,
            height: 100,
            pixel_size_m: 3e-6,
            ..SynthConfig::default()
        };
        let contacts = vec![contact(1.0), contact(0.9), contact(0.95)];
        let serial = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| render_stack(&contacts, &config).unwrap());
        let parallel = render_stack(&contacts, &config).unwrap();
        assert_eq!(serial, parallel);
        assert_eq!(render_frame(&contacts[1], &config, 1).unwrap(), serial[1]);
        assert_ne!(serial[0].0, serial[2].0);
        assert!(serial[0]
            .0
            .counts()
            .iter()
            .all(|&c| (0.0..=4095.0).contains(&c)));
    }

    #[test]
    fn a_simulated_series_becomes_one_contact_per_frame() {
        let points = (0..3).map(|i| SeriesPoint {
            t_s: i as f64,
            a_m: 100e-6 + 1e-6 * i as f64,
            line: ContactLine::Ellipse {
                zeta: 1.0 - 0.01 * i as f64,
            },
        });
        let contacts = contacts_from_series(points, 300.0, 290.0, 0.5);
        assert_eq!(contacts.len(), 3);
        assert_eq!(contacts[2].line, ContactLine::Ellipse { zeta: 0.98 });
        assert!(contacts
            .iter()
            .all(|c| c.apex_y_px == 290.0 && c.sliding_direction_rad == 0.5));
        let truth = ground_truth(&contacts[2], 2);
        assert!((truth.rear_radius_m - 102e-6 * 0.98).abs() < 1e-15 && truth.t_s == 2.0);
    }

    #[test]
    fn the_ground_truth_follows_the_line() {
        let t = ground_truth(&contact(0.9), 3);
        assert!((t.zeta - 0.9).abs() < 1e-12 && t.frame == 3);
        let pi = std::f64::consts::PI;
        assert!((t.area_m2 - 138e-6f64.powi(2) * 0.5 * pi * 1.9).abs() < 1e-18);
        let sampled = ContactLine::from_contour(&ContourLine::circle(), 9);
        assert!((sampled.area_factor() - pi).abs() < 1e-9);
        assert!(ContactLine::Ellipse { zeta: 1.2 }
            .validate(Some(4))
            .is_err());
    }
}
