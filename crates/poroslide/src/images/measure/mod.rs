//! Measuring the contact in an image: apex, front and rear radius, contact line (MODEL.md §12).
//!
//! Per frame ([`measure_frame`]):
//!
//! 1. **Apex.** A coarse centre from the dark contact (largest inscribed disc of the
//!    dark region), then the common centre of the outer fringes: their extrema along
//!    rays over the leading and side directions lie on circles centred on the apex
//!    (§12), fitted by linear least squares (module `apex`).
//! 2. **Front radius `a`** ([`Method::Model`]): the forward model
//!    `I(r) = L (r ≤ a); B + C · E(h) cos(q h), h = (r² − a²)/(2R) (r > a)` of
//!    [`Optics::gap_modulation`] fitted by Levenberg–Marquardt to the azimuthally averaged
//!    profile of the leading sector, with the background `B`, contrast `C`, contact level
//!    `L`, centre wavelength and bandwidth free, `R` and the aperture given, seen
//!    through the point-spread function (`psf_sigma_px`). Its standard error is the
//!    covariance's, scaled by the residual, and the apex's along the sliding axis
//!    through the fit's response to a shift of the pattern.
//! 3. **Contact line** on `contour_angles` sectors: each sector's profile is fitted with
//!    the level `L` inside the line `ρ` and, outside, the front's fringe (its jump at the
//!    edge, contrast and spectrum) over a local gap `h = s d + c d²`, `d = r − ρ`, seen
//!    through the same PSF, with `ρ`, the slope `s`, the curvature `c`, a local level and
//!    gain free: the wake behind a receded edge is not assumed. The rear radius is the
//!    sector on the trailing axis; `ζ = rear/a`.
//!
//! With [`SlidingDirection::Auto`] the direction comes from the frame (module
//! `direction`): measured once along a quick line's symmetry axis, as along a given
//! direction, again only when the measured line's axis lies more than 2° and three of
//! its standard errors elsewhere.
//!
//! [`Method::Threshold`] reads every radius at the grey level `L + level (I₁ − L)`
//! between the contact and the first bright fringe, as an ImageJ threshold would: it
//! exists to show that reading's bias (≈ +9 µm at the paper's contact at level ½, see
//! [`threshold_offset_m`]), not to be used.

mod apex;
mod direction;
mod lsq;
mod profile;
mod stream;
mod types;

use serde::{Deserialize, Serialize};

use super::optics::{Gap, Optics};
use super::Frame;
use crate::limits::{self, Limit};
use profile::{FrontContext, PolarSpec, STEP};
pub use stream::{measure_frames, MeasuredFrames};
pub use types::{
    ContourPoint, Flags, FrameMeasurement, MeasureError, MeasureErrorKind, StreamError,
};

/// How the radii are read.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Method {
    /// The forward model of §12 fitted to the profiles (the measurement).
    Model,
    /// The grey level `L + level (I₁ − L)`, `0 < level < 1` (biased; for comparison).
    Threshold { level: f64 },
}

/// The direction of the leading edge in the image.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum SlidingDirection {
    /// Radians from the `+column` axis towards `+row`.
    Angle { rad: f64 },
    /// Estimated from the frame: the leading edge lies on the contact line's symmetry
    /// axis, at its round end (the line's second and third harmonics of `ρ(θ)`, which
    /// the centre they are read about does not move). A quick line gives the
    /// direction, and the frame is measured as along that direction; again along the
    /// measured line's axis only when that lies more than 2° and three of its
    /// standard errors off and the line has a direction (a circular contact has
    /// none: any direction is right, and the one reported is the quick line's, i.e.
    /// the noise's).
    Auto,
}

/// A rectangle of the frame, px.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Roi {
    pub column: usize,
    pub row: usize,
    pub width: usize,
    pub height: usize,
}

/// Inputs and knobs of the measurement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MeasureConfig {
    /// Pixel size in the object plane, m (default 0.95 µm).
    pub pixel_size_m: f64,
    /// Probe radius `R`, m (default 25.9 mm).
    pub probe_radius_m: f64,
    /// The optics as known (the fit frees the spectrum; default: the paper's).
    pub optics: Optics,
    /// Sliding direction (default: `Angle { rad: 0 }`, leading edge towards `+column`).
    pub sliding_direction: SlidingDirection,
    /// Region of the frame to measure (default: all of it).
    pub roi: Option<Roi>,
    /// Reading method (default [`Method::Model`]).
    pub method: Method,
    /// Number of angle sectors of the contact line (even, 8 to 720; default 36).
    pub contour_angles: usize,
    /// Half-angle of the leading sector of the front fit, degrees (default 75).
    pub front_sector_half_angle_deg: f64,
    /// Half-angle of the directions used for the apex, degrees (default 85: the
    /// leading half-plane, clear of any wake).
    pub apex_half_angle_deg: f64,
    /// Fringe orders (dark fringes) used by the apex and the front fit (2 to 8;
    /// default 4).
    pub fringe_orders: usize,
    /// Standard deviation of the optics' point-spread function, px (default 1): the
    /// front fit and the contact line fits see their sharp models through it.
    pub psf_sigma_px: f64,
    /// Time between frames, s, for [`measure_frames`]'s `t_s` (default none).
    pub frame_interval_s: Option<f64>,
}

impl Default for MeasureConfig {
    fn default() -> Self {
        Self {
            pixel_size_m: 0.95e-6,
            probe_radius_m: 25.9e-3,
            optics: Optics::default(),
            sliding_direction: SlidingDirection::Angle { rad: 0.0 },
            roi: None,
            method: Method::Model,
            contour_angles: 36,
            front_sector_half_angle_deg: 75.0,
            apex_half_angle_deg: 85.0,
            fringe_orders: 4,
            psf_sigma_px: 1.0,
            frame_interval_s: None,
        }
    }
}

/// The measured region's pixels (the frame's own, or a copy of the ROI) with its
/// offset in the frame.
pub(crate) struct Image<'a> {
    width: usize,
    height: usize,
    data: std::borrow::Cow<'a, [f32]>,
    column: usize,
    row: usize,
}

impl Image<'_> {
    fn at(&self, x: usize, y: usize) -> f64 {
        self.data[y * self.width + x] as f64
    }

    /// Bilinear interpolation at `(x, y)`, `None` outside the pixel centres' hull.
    fn bilinear(&self, x: f64, y: f64) -> Option<f64> {
        if !(x >= 0.0 && y >= 0.0 && x <= (self.width - 1) as f64 && y <= (self.height - 1) as f64)
        {
            return None;
        }
        // Truncation is the floor here (both are ≥ 0), without libm's `floor` call;
        // through `i64`, whose conversions both ways are single instructions.
        let (xi, yi) = (x as i64, y as i64);
        let (fx, fy) = (x - xi as f64, y - yi as f64);
        let (x0, y0) = (xi as usize, yi as usize);
        let dx = usize::from(x0 + 1 < self.width);
        let row0 = y0 * self.width + x0;
        let row1 = if y0 + 1 < self.height {
            row0 + self.width
        } else {
            row0
        };
        let at = |i: usize| self.data[i] as f64;
        let top = at(row0) * (1.0 - fx) + at(row0 + dx) * fx;
        let bottom = at(row1) * (1.0 - fx) + at(row1 + dx) * fx;
        Some(top * (1.0 - fy) + bottom * fy)
    }
}

fn invalid(option: &'static str, value: f64, ok: bool, expected: &str) -> Result<(), MeasureError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(MeasureErrorKind::InvalidConfig {
            option,
            value,
            expected: expected.to_string(),
        }
        .into())
    }
}

/// `value` within the supported range `limit` of [`crate::limits`] (the command
/// line's and the files' too).
fn within(option: &'static str, value: f64, limit: &Limit) -> Result<(), MeasureError> {
    invalid(option, value, limit.contains(value), &limit.range_text())
}

impl MeasureConfig {
    /// The options of `poroslide images measure` (and of a campaign's `[run.stack]`,
    /// and the Python package's `measure_contact`) over the defaults, validated: the
    /// one place where those options become a configuration. `roi` is
    /// `[x, y, w, h]`, px.
    pub fn from_options(
        pixel_size_m: f64,
        probe_radius_m: f64,
        optics: Optics,
        sliding_direction: SlidingDirection,
        roi: Option<[usize; 4]>,
        method: Method,
    ) -> Result<Self, MeasureError> {
        let config = MeasureConfig {
            pixel_size_m,
            probe_radius_m,
            optics,
            sliding_direction,
            roi: roi.map(|[column, row, width, height]| Roi {
                column,
                row,
                width,
                height,
            }),
            method,
            ..MeasureConfig::default()
        };
        config.validate()?;
        Ok(config)
    }

    /// Checks the configuration.
    pub fn validate(&self) -> Result<(), MeasureError> {
        within("pixel_size_m", self.pixel_size_m, &limits::PIXEL_SIZE)?;
        within("probe_radius_m", self.probe_radius_m, &limits::RADIUS)?;
        let n = self.contour_angles;
        invalid(
            "contour_angles",
            n as f64,
            (8..=720).contains(&n) && (n & 1) == 0,
            "an even number from 8 to 720",
        )?;
        invalid(
            "front_sector_half_angle_deg",
            self.front_sector_half_angle_deg,
            self.front_sector_half_angle_deg >= 10.0 && self.front_sector_half_angle_deg <= 90.0,
            "10 to 90°",
        )?;
        invalid(
            "apex_half_angle_deg",
            self.apex_half_angle_deg,
            self.apex_half_angle_deg >= 30.0 && self.apex_half_angle_deg <= 180.0,
            "30 to 180°",
        )?;
        invalid(
            "fringe_orders",
            self.fringe_orders as f64,
            (2..=8).contains(&self.fringe_orders),
            "2 to 8",
        )?;
        invalid(
            "psf_sigma_px",
            self.psf_sigma_px,
            (0.0..=10.0).contains(&self.psf_sigma_px),
            "0 to 10 px",
        )?;
        if let Method::Threshold { level } = self.method {
            within("method.level", level, &limits::LEVEL)?;
        }
        if let SlidingDirection::Angle { rad } = self.sliding_direction {
            let deg = rad.to_degrees();
            let ok = limits::SLIDING_DIRECTION.contains(deg);
            let range = limits::SLIDING_DIRECTION.range_text();
            invalid("sliding_direction", deg, ok, &format!("{range} degrees"))?;
        }
        if let Some(dt) = self.frame_interval_s {
            within("frame_interval_s", dt, &limits::FRAME_INTERVAL)?;
        }
        Ok(())
    }

    fn image<'a>(&self, frame: &'a Frame) -> Result<Image<'a>, MeasureError> {
        let Some(roi) = self.roi else {
            return Ok(Image {
                width: frame.width(),
                height: frame.height(),
                data: std::borrow::Cow::Borrowed(frame.counts()),
                column: 0,
                row: 0,
            });
        };
        let fits = roi.width >= 16
            && roi.height >= 16
            && roi.column + roi.width <= frame.width()
            && roi.row + roi.height <= frame.height();
        invalid(
            "roi",
            roi.width as f64,
            fits,
            "a rectangle of at least 16 × 16 px inside the frame",
        )?;
        let mut data = Vec::with_capacity(roi.width * roi.height);
        for y in roi.row..roi.row + roi.height {
            let start = y * frame.width() + roi.column;
            data.extend_from_slice(&frame.counts()[start..start + roi.width]);
        }
        Ok(Image {
            width: roi.width,
            height: roi.height,
            data: std::borrow::Cow::Owned(data),
            column: roi.column,
            row: roi.row,
        })
    }
}

/// The apex and the fringe radii (px) about it.
struct Apex {
    x: f64,
    y: f64,
    /// Covariance of `(x, y)`: `[xx, xy, yy]`, px².
    covariance: [f64; 3],
    radii: Vec<f64>,
    extrema: Vec<apex::Extremum>,
}

fn fringe_order(index: usize) -> f64 {
    0.5 * (index + 1) as f64
}

/// Rays of the apex search over its sector.
const RAYS: usize = 96;

/// Where the apex search starts: the dark contact and the fringe extrema of the
/// radial profile about its centre over the directions `direction ± half_angle`.
struct ApexStart {
    coarse: apex::Coarse,
    extrema: Vec<apex::Extremum>,
    /// The angle sectors about the coarse centre (centred on `direction + j · 2π/n`,
    /// radial bins from 0 out to beyond the first dark fringe) that the same pass over
    /// the pixels filled when asked for (empty otherwise).
    sectors: Vec<profile::Bins>,
}

/// The coarse centre and the profile's extrema (module docs, step 1), and `sectors`
/// angle sectors about the coarse centre, or why there is no contact with fringes to
/// measure.
fn apex_start(
    image: &Image,
    config: &MeasureConfig,
    (direction, half_angle): (f64, f64),
    sectors: usize,
) -> Result<ApexStart, MeasureError> {
    let coarse = apex::coarse_centre(image).ok_or(MeasureErrorKind::NoContact)?;
    extrema_start(image, config, coarse, (direction, half_angle), sectors)
}

/// [`apex_start`] from the coarse centre `coarse` already found.
fn extrema_start(
    image: &Image,
    config: &MeasureConfig,
    coarse: apex::Coarse,
    (direction, half_angle): (f64, f64),
    sectors: usize,
) -> Result<ApexStart, MeasureError> {
    let o = &config.optics;
    let px = config.pixel_size_m;
    let a0 = coarse.radius * px;
    let first = ((a0 * a0 + 2.0 * config.probe_radius_m * o.fringe_gap_m(0.5)).sqrt() - a0) / px;
    if first < 2.0 {
        return Err(MeasureErrorKind::ImplausiblePixelSize {
            pixel_size_m: px,
            probe_radius_m: config.probe_radius_m,
            spacing_px: first,
        }
        .into());
    }
    let count = 2 * config.fringe_orders;
    let fringe_radius =
        |order: f64| (a0 * a0 + 2.0 * config.probe_radius_m * o.fringe_gap_m(order)).sqrt() / px;
    let r_last = fringe_radius(fringe_order(count) + 0.5);
    // The extrema of the profile about the coarse centre locate each order within a
    // fraction of its spacing; the rays then find them exactly. The sectors reach the
    // first dark fringe with 10 % to spare for the wavelength's error.
    let polar = profile::accumulate(
        image,
        &PolarSpec {
            cx: coarse.x,
            cy: coarse.y,
            direction,
            front_half_angle: half_angle,
            r_in: 0.0,
            r_front_out: r_last * 1.1,
            r_edge_out: if sectors > 0 {
                1.1 * fringe_radius(1.0)
            } else {
                0.0
            },
            n_theta: sectors.max(1),
            stride: 2,
        },
    );
    let smoothed = polar.front.smoothed(2);
    let tail = &smoothed[((0.9 * coarse.radius / STEP) as usize).min(smoothed.len())..];
    let (lo, hi) = tail
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    let swing = 0.08 * (hi - lo).max(0.0);
    let extrema = apex::profile_extrema(&smoothed, STEP, 0.9 * coarse.radius, count, swing);
    if extrema.len() < 3 {
        return Err(MeasureErrorKind::NoFringes {
            found: extrema.len(),
        }
        .into());
    }
    let sectors = if sectors > 0 {
        polar.sectors
    } else {
        Vec::new()
    };
    Ok(ApexStart {
        coarse,
        extrema,
        sectors,
    })
}

/// Finds the apex from `start` over the directions `direction ±` the configured
/// half-angle: the fringe circles twice, the second time from the first centre.
fn find_apex(
    image: &Image,
    config: &MeasureConfig,
    start: &ApexStart,
    direction: f64,
) -> Result<Apex, MeasureError> {
    let half = config.apex_half_angle_deg.to_radians();
    let (coarse, extrema) = (&start.coarse, &start.extrema);
    let no_fringes = MeasureErrorKind::NoFringes {
        found: extrema.len(),
    };
    let (x, y, first_radii, _) =
        apex::fringe_centre(image, coarse.x, coarse.y, extrema, direction, half, RAYS)
            .ok_or(no_fringes.clone())?;
    // The fringe radii about the better centre, for the second round's windows.
    let extrema: Vec<apex::Extremum> = extrema
        .iter()
        .zip(&first_radii)
        .map(|(e, r)| apex::Extremum {
            radius: if r.is_finite() { *r } else { e.radius },
            bright: e.bright,
        })
        .collect();
    let (x, y, radii, covariance) =
        apex::fringe_centre(image, x, y, &extrema, direction, half, RAYS).ok_or(no_fringes)?;
    Ok(Apex {
        x,
        y,
        covariance,
        radii,
        extrema,
    })
}

/// `(a, λ)` from the fringe radii: `r_m² = a² + 2R h_m`, `h_m = m λ/(2 n2 (1 − s))`.
fn radius_from_fringes(apex: &Apex, config: &MeasureConfig) -> Option<(f64, f64)> {
    let px = config.pixel_size_m;
    let pts: Vec<(f64, f64)> = apex
        .radii
        .iter()
        .enumerate()
        .filter(|(_, r)| r.is_finite())
        .map(|(i, r)| (fringe_order(i), (r * px).powi(2)))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let slope = sxy / sxx;
    let a2 = my - slope * mx;
    let o = config.optics.spec();
    let lambda =
        slope * o.water_index * (1.0 - config.optics.aperture_factor()) / config.probe_radius_m;
    (a2 > 0.0 && lambda > 0.0).then(|| (a2.sqrt() / px, lambda))
}

/// Measures one frame (module docs); pure in its inputs.
pub fn measure_frame(
    frame: &Frame,
    config: &MeasureConfig,
) -> Result<FrameMeasurement, MeasureError> {
    config.validate()?;
    let image = config.image(frame)?;
    let direction = match config.sliding_direction {
        SlidingDirection::Angle { rad } => rad,
        SlidingDirection::Auto => return direction::measure_auto(&image, config),
    };
    let start = apex_start(
        &image,
        config,
        (direction, config.apex_half_angle_deg.to_radians()),
        0,
    )?;
    measure_image(&image, config, &start, direction).map(|(m, _)| m)
}

/// The front reading: the fitted (or threshold) front radius and what the contact line
/// fits reuse of it.
struct Front {
    a_px: f64,
    a_stderr_px: Option<f64>,
    params: Vec<f64>,
    residual: Option<f64>,
    optics: Optics,
    contact_level: f64,
    bright: f64,
    contrast: f64,
    /// The grey level of the threshold method.
    grey: Option<f64>,
    /// `∂a/∂u` of [`profile::front_shift_response`] (1 for the threshold reading).
    shift_response: f64,
    flags: u32,
}

/// Reads the front radius from the leading sector's profile (module docs, step 2).
fn read_front(
    front_points: &[(f64, f64, f64)],
    (a_start, lambda_start): (f64, f64),
    (r_first_bright, spacing): (f64, f64),
    config: &MeasureConfig,
) -> Result<Front, MeasureError> {
    let px = config.pixel_size_m;
    let inside: Vec<f64> = front_points
        .iter()
        .filter(|p| p.0 < a_start - spacing)
        .map(|p| p.1)
        .collect();
    let outside: Vec<f64> = front_points
        .iter()
        .filter(|p| p.0 > r_first_bright)
        .map(|p| p.1)
        .collect();
    let level = if inside.is_empty() {
        front_points.first().map_or(0.0, |p| p.1)
    } else {
        inside.iter().sum::<f64>() / inside.len() as f64
    };
    let background = outside.iter().sum::<f64>() / outside.len().max(1) as f64;
    let mut flags = 0u32;
    let ctx = FrontContext {
        pixel_m: px,
        probe_radius_m: config.probe_radius_m,
        optics: &config.optics,
        psf: profile::Psf {
            sigma_px: config.psf_sigma_px,
        },
    };
    let bandwidth = config.optics.spec().bandwidth_fwhm_m;
    let p0 = [
        a_start,
        background,
        level - background,
        level,
        lambda_start * 1e9,
        bandwidth * 1e9,
        0.0,
    ];
    let (a_px, a_stderr_px, front, residual) = match config.method {
        Method::Model => {
            let fitted = profile::fit_front(front_points, &p0, &ctx).ok_or_else(|| {
                MeasureErrorKind::FitFailed {
                    detail: format!(
                        "the model could not be evaluated from a = {:.2} px, λ = {:.1} nm",
                        a_start,
                        lambda_start * 1e9
                    ),
                }
            })?;
            if !fitted.converged {
                flags |= Flags::NOT_CONVERGED;
            }
            let mean_weight =
                (front_points.iter().map(|p| p.2).sum::<f64>() / front_points.len() as f64).sqrt();
            let se = fitted.stderr.as_ref().map(|s| s[0]);
            (
                fitted.params[0],
                se.zip(profile::front_shift_response(front_points, &fitted, &ctx)),
                fitted.params.to_vec(),
                Some(fitted.rms / mean_weight),
            )
        }
        Method::Threshold { .. } => (a_start, None, p0.to_vec(), None),
    };
    let optics = config
        .optics
        .with_spectrum(front[4] * 1e-9, front[5] * 1e-9);
    let contact_level = front[3];
    let bright = profile::front_model(
        ((a_px * px).powi(2) + 2.0 * config.probe_radius_m * optics.fringe_gap_m(0.5)).sqrt() / px,
        &front,
        &optics,
        &ctx,
    );
    let contrast = (bright - contact_level) / (bright + contact_level);
    if contrast.is_nan() || contrast <= 0.05 {
        flags |= Flags::LOW_CONTRAST;
    }
    // The threshold reading: every radius at the same grey level.
    let threshold = match config.method {
        Method::Threshold { level } => {
            let bright_data = front_points
                .iter()
                .filter(|p| p.0 < r_first_bright + 0.5 * spacing)
                .map(|p| p.1)
                .fold(f64::NEG_INFINITY, f64::max);
            Some(level_between(
                level,
                front_points,
                a_start - spacing,
                bright_data,
            ))
        }
        Method::Model => None,
    };
    let (a_px, a_stderr_px) = match threshold {
        Some((_, grey)) => (
            profile::crossing(front_points, a_start - spacing, grey).unwrap_or(a_px),
            None,
        ),
        None => (a_px, a_stderr_px),
    };
    let (a_stderr_px, shift_response) = match a_stderr_px {
        Some((se, k)) => (Some(se), k),
        None => (None, 1.0),
    };
    Ok(Front {
        a_px,
        a_stderr_px,
        params: front,
        residual,
        optics,
        contact_level,
        bright,
        contrast,
        grey: threshold.map(|t| t.1),
        shift_response,
        flags,
    })
}

/// The contact line, sector by sector, and the rear edge's own standard error.
struct Edges {
    contour: Vec<ContourPoint>,
    /// Each sector's edge (px) and its own standard error (px, without the apex's).
    rho_px: Vec<Option<f64>>,
    edge_se_px: Vec<Option<f64>>,
    flags: u32,
}

/// Reads the contact line on every sector of `polar` (module docs, step 3).
fn read_contour(
    polar: &profile::Polar,
    spec: &PolarSpec,
    front: &Front,
    apex: &Apex,
    spacing: f64,
    config: &MeasureConfig,
) -> Edges {
    let px = config.pixel_size_m;
    let (optics, contact_level, bright, a_px) =
        (&front.optics, front.contact_level, front.bright, front.a_px);
    let threshold = front.grey.map(|g| ((), g));
    let direction = spec.direction;
    let mut flags = 0u32;
    let table = profile::ModulationTable::new(optics, 2.0 * optics.fringe_gap_m(1.5));
    let edge_context = profile::EdgeContext {
        contrast: front.params[2],
        jump: front.params[1] + front.params[2] - front.params[3],
        table: &table,
        pixel_m: px,
        psf: profile::Psf {
            sigma_px: config.psf_sigma_px,
        },
    };
    let mut contour = Vec::with_capacity(config.contour_angles);
    let mut rho_px = Vec::with_capacity(config.contour_angles);
    let mut edge_se_px = Vec::with_capacity(config.contour_angles);
    for (j, sector) in polar.sectors.iter().enumerate() {
        let theta = 2.0 * std::f64::consts::PI * j as f64 / config.contour_angles as f64;
        let points = sector.points(spec.r_in, spec.r_edge_out);
        let edge = match threshold {
            Some((_, grey)) => profile::crossing(&points, spec.r_in, grey).map(|r| (r, None)),
            None => edge_at(
                &points,
                (contact_level, bright),
                &edge_context,
                a_px,
                spacing,
                config,
            ),
        };
        if let Some((rho, _)) = edge {
            let interior = points
                .iter()
                .filter(|p| p.0 < rho - spacing)
                .map(|p| p.1)
                .fold(f64::NEG_INFINITY, f64::max);
            if interior > contact_level + 0.5 * (bright - contact_level) {
                flags |= Flags::BRIGHT_SPOT;
            }
        }
        rho_px.push(edge.map(|e| e.0));
        edge_se_px.push(edge.and_then(|e| e.1));
        let along_theta = apex_variance_along(&apex.covariance, direction + theta);
        contour.push(ContourPoint {
            theta_deg: theta.to_degrees(),
            rho_m: edge.map(|e| e.0 * px),
            rho_stderr_m: edge
                .and_then(|e| e.1)
                .map(|s| (s * s + along_theta).sqrt() * px),
        });
    }
    Edges {
        contour,
        rho_px,
        edge_se_px,
        flags,
    }
}

/// Measures the image along `direction` from the apex search's `start`; with the
/// measured line's first harmonic (None for the threshold reading, whose radii have
/// no standard errors).
fn measure_image(
    image: &Image,
    config: &MeasureConfig,
    start: &ApexStart,
    direction: f64,
) -> Result<(FrameMeasurement, Option<direction::Harmonic>), MeasureError> {
    let apex = find_apex(image, config, start, direction)?;
    let coarse = &start.coarse;
    let px = config.pixel_size_m;
    let (a_start, lambda_start) = radius_from_fringes(&apex, config)
        .unwrap_or((coarse.radius, config.optics.spec().wavelength_m));
    let extrema = &apex.extrema;
    let r_first_bright = extrema[0].radius.max(a_start + 2.0);
    let spacing = (r_first_bright - a_start).max(2.0);
    let r_last = extrema.last().map_or(r_first_bright, |e| e.radius);
    let spec = PolarSpec {
        cx: apex.x,
        cy: apex.y,
        direction,
        front_half_angle: config.front_sector_half_angle_deg.to_radians(),
        r_in: (a_start - 2.5 * spacing).clamp(0.2 * a_start, 0.55 * a_start),
        r_front_out: r_last + 0.5 * spacing.min(r_last - extrema[extrema.len() - 2].radius),
        r_edge_out: extrema
            .get(1)
            .map_or(r_first_bright + spacing, |e| e.radius),
        n_theta: config.contour_angles,
        stride: 1,
    };
    let polar = profile::accumulate(image, &spec);
    let polar_points = polar.front.points(spec.r_in, spec.r_front_out);
    let front = read_front(
        &polar_points,
        (a_start, lambda_start),
        (r_first_bright, spacing),
        config,
    )?;
    let edges = read_contour(&polar, &spec, &front, &apex, spacing, config);
    let harmonic = direction::first_harmonic(
        &edges.rho_px,
        &edges.edge_se_px,
        &apex.covariance,
        direction,
    );
    let contour = edges.contour;
    let rear_edge_se_px = edges.edge_se_px[config.contour_angles / 2];
    let mut flags = front.flags | edges.flags;
    let (a_px, a_stderr_px, contact_level, bright, contrast, residual) = (
        front.a_px,
        front.a_stderr_px,
        front.contact_level,
        front.bright,
        front.contrast,
        front.residual,
    );
    let rear = &contour[config.contour_angles / 2];
    if contour.iter().any(|p| p.rho_m.is_none()) {
        flags |= Flags::CONTOUR_INCOMPLETE;
    }
    let (cx, cy) = (apex.x, apex.y);
    if bright_pixels(
        image,
        cx,
        cy,
        spec.r_in,
        contact_level + 0.5 * (bright - contact_level),
    ) >= 8
    {
        flags |= Flags::BRIGHT_SPOT;
    }
    if cx - a_px < 0.0
        || cy - a_px < 0.0
        || cx + a_px > (image.width - 1) as f64
        || cy + a_px > (image.height - 1) as f64
    {
        flags |= Flags::OUTSIDE_FRAME;
    }
    let area = contour
        .iter()
        .map(|p| p.rho_m)
        .collect::<Option<Vec<f64>>>()
        .map(|rho| {
            0.5 * rho.iter().map(|r| r * r).sum::<f64>() * 2.0 * std::f64::consts::PI
                / rho.len() as f64
        });
    let a_m = a_px * px;
    let zeta = rear.rho_m.map(|r| r / a_m);
    // An apex error δ along the sliding axis moves the averaged front pattern inwards
    // by m δ (m = sin φ/φ over the sector ±φ), hence the fitted front by −k m δ (k the
    // fit's response to that shift), and the rear by +δ: the two are correlated.
    let half = config.front_sector_half_angle_deg.to_radians();
    let m = front.shift_response * half.sin() / half;
    let along = apex_variance_along(&apex.covariance, direction);
    let rear_edge_se = rear_edge_se_px;
    let zeta_stderr = match (zeta, rear_edge_se, a_stderr_px) {
        (Some(z), Some(se_rear), Some(se_front)) => Some(
            (se_rear.powi(2) + along * (1.0 + z * m).powi(2) + (z * se_front).powi(2)).sqrt()
                / a_px,
        ),
        _ => None,
    };
    let a_stderr_px = a_stderr_px.map(|s| (s * s + m * m * along).sqrt());
    let measurement = FrameMeasurement {
        frame: 0,
        t_s: None,
        a_m: Some(a_m),
        a_stderr_m: a_stderr_px.map(|s| s * px),
        rear_radius_m: rear.rho_m,
        rear_radius_stderr_m: rear.rho_stderr_m,
        zeta,
        zeta_stderr,
        center_x_px: Some(cx + image.column as f64),
        center_y_px: Some(cy + image.row as f64),
        sliding_direction_deg: Some(direction.to_degrees().rem_euclid(360.0)),
        area_m2: area,
        fringe_contrast: contrast.is_finite().then_some(contrast),
        residual: residual.filter(|r| r.is_finite()),
        flags: Flags(flags),
        contour,
    };
    Ok((measurement, harmonic))
}

/// The number of pixels brighter than `grey` within `radius` of `(cx, cy)` (inside the
/// contact, a gas cavity or trapped water).
fn bright_pixels(image: &Image, cx: f64, cy: f64, radius: f64, grey: f64) -> usize {
    let y_lo = (cy - radius).ceil().max(0.0) as usize;
    let y_hi = ((cy + radius).floor().max(0.0) as usize).min(image.height - 1);
    let mut n = 0;
    for y in y_lo..=y_hi {
        let dy = y as f64 - cy;
        let half = (radius * radius - dy * dy).max(0.0).sqrt();
        let x_lo = (cx - half).ceil().max(0.0) as usize;
        let x_hi = ((cx + half).floor().max(0.0) as usize).min(image.width - 1);
        n += (x_lo..=x_hi).filter(|&x| image.at(x, y) > grey).count();
    }
    n
}

/// The variance of the apex along the direction `angle`, px².
fn apex_variance_along(c: &[f64; 3], angle: f64) -> f64 {
    let (u, v) = (angle.cos(), angle.sin());
    (c[0] * u * u + 2.0 * c[1] * u * v + c[2] * v * v).max(0.0)
}

/// The contact level (mean inside `inside_below`) and the grey level a fraction
/// `level` of the way to `bright`.
fn level_between(
    level: f64,
    points: &[(f64, f64, f64)],
    inside_below: f64,
    bright: f64,
) -> (f64, f64) {
    let inside: Vec<f64> = points
        .iter()
        .filter(|p| p.0 < inside_below)
        .map(|p| p.1)
        .collect();
    let contact = inside.iter().sum::<f64>() / inside.len().max(1) as f64;
    (contact, contact + level * (bright - contact))
}

/// The contact line in one sector: `(ρ, stderr)` px from the local edge fit, started at
/// the half-way crossing between the contact level and the first bright fringe.
fn edge_at(
    points: &[(f64, f64, f64)],
    (level, bright): (f64, f64),
    ctx: &profile::EdgeContext,
    a_px: f64,
    spacing: f64,
    config: &MeasureConfig,
) -> Option<(f64, Option<f64>)> {
    let half = profile::crossing(points, 0.0, level + 0.5 * (bright - level))?;
    let rho0 = half - 0.5 * spacing;
    let window: Vec<(f64, f64, f64)> = points
        .iter()
        .copied()
        .filter(|p| p.0 >= rho0 - 1.2 * spacing && p.0 <= rho0 + 1.5 * spacing)
        .collect();
    if window.len() < 12
        || window.first()?.0 > rho0 - 0.5 * spacing
        || window.last()?.0 < rho0 + 1.2 * spacing
    {
        return None;
    }
    let slope = a_px * config.pixel_size_m / config.probe_radius_m;
    let p0 = [rho0, slope, 0.5 / config.probe_radius_m, level, 1.0];
    let fitted = profile::fit_edge(&window, &p0, ctx)?;
    let rho = fitted.params[0];
    (rho.is_finite() && (rho - rho0).abs() < 2.0 * spacing)
        .then(|| (rho, fitted.stderr.map(|s| s[0])))
}

/// The threshold reading's offset from the true edge, m: where the optics' radial
/// profile `I(h(r))`, `h = (r² − a²)/(2R)`, first reaches `L + level (I₁ − L)` between
/// the contact level `L` and the first bright fringe `I₁` (MODEL.md §12: ≈ +9 µm at
/// `a = 138 µm`, `R = 25.9 mm`, 550 nm, level ½). `0 < level < 1`.
pub fn threshold_offset_m(
    optics: &Optics,
    a_m: f64,
    probe_radius_m: f64,
    level: f64,
) -> Result<f64, MeasureError> {
    invalid("level", level, level > 0.0 && level < 1.0, "0 < level < 1")?;
    invalid("a_m", a_m, a_m > 0.0 && a_m < 0.1, "0 to 10 cm")?;
    invalid(
        "probe_radius_m",
        probe_radius_m,
        probe_radius_m > 0.0 && probe_radius_m < 10.0,
        "0 to 10 m",
    )?;
    let contact = optics.intensity(Gap::Contact);
    let h_bright = optics.fringe_gap_m(0.5);
    let intensity = |h: f64| optics.intensity(Gap::Water { h_m: h });
    // The first bright fringe's peak, then the crossing below it (monotonic there).
    let peak = (0..=400)
        .map(|i| 2.0 * h_bright * i as f64 / 400.0)
        .max_by(|a, b| intensity(*a).total_cmp(&intensity(*b)))
        .unwrap_or(h_bright);
    let grey = contact + level * (intensity(peak) - contact);
    let f = |h: f64| intensity(h) - grey;
    let h = if f(0.0) >= 0.0 {
        0.0
    } else {
        roots::find_root_brent(0.0, peak, f, &mut 1e-15f64).map_err(|e| {
            MeasureErrorKind::FitFailed {
                detail: format!(
                    "the grey level {grey:e} is not crossed below the first bright fringe ({e})"
                ),
            }
        })?
    };
    Ok((a_m * a_m + 2.0 * probe_radius_m * h).sqrt() - a_m)
}

#[cfg(test)]
mod tests;
