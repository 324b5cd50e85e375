//! The measurement's results and errors.

use serde::{Deserialize, Serialize, Serializer};
use thiserror::Error;

/// Quality flags of a frame's measurement, a bitset (serialized as the names joined by
/// `|`, empty when none).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Flags(pub u32);

impl Flags {
    /// The footprint circle `r = a` about the apex leaves the frame or the ROI.
    pub const OUTSIDE_FRAME: u32 = 1;
    /// The first bright fringe's contrast is below 0.05.
    pub const LOW_CONTRAST: u32 = 2;
    /// Bright pixels inside the contact (gas cavity, trapped water).
    pub const BRIGHT_SPOT: u32 = 4;
    /// A fit stopped without convergence.
    pub const NOT_CONVERGED: u32 = 8;
    /// Some angles of the contact line could not be measured.
    pub const CONTOUR_INCOMPLETE: u32 = 16;
    const NAMES: [(u32, &'static str); 5] = [
        (Self::OUTSIDE_FRAME, "outside_frame"),
        (Self::LOW_CONTRAST, "low_contrast"),
        (Self::BRIGHT_SPOT, "bright_spot"),
        (Self::NOT_CONVERGED, "not_converged"),
        (Self::CONTOUR_INCOMPLETE, "contour_incomplete"),
    ];

    /// Whether `flag` is set.
    pub fn has(&self, flag: u32) -> bool {
        self.0 & flag != 0
    }

    /// The names of the set flags.
    pub fn names(&self) -> Vec<&'static str> {
        Self::NAMES
            .iter()
            .filter(|(f, _)| self.has(*f))
            .map(|(_, n)| *n)
            .collect()
    }
}

impl<'de> Deserialize<'de> for Flags {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        let mut bits = 0;
        for name in text.split('|').map(str::trim).filter(|n| !n.is_empty()) {
            let (flag, _) = Self::NAMES
                .iter()
                .find(|(_, n)| *n == name)
                .ok_or_else(|| serde::de::Error::custom(format!("unknown flag {name:?}")))?;
            bits |= flag;
        }
        Ok(Flags(bits))
    }
}

impl Serialize for Flags {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.names().join("|"))
    }
}

/// The contact line at one angle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContourPoint {
    /// Angle from the leading edge, degrees.
    pub theta_deg: f64,
    /// Distance of the line from the apex, m (`None`: not measurable).
    pub rho_m: Option<f64>,
    /// Its standard error, m.
    pub rho_stderr_m: Option<f64>,
}

/// One frame's measurement (the CSV columns), plus the contact line (not a column).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameMeasurement {
    /// Frame index in the stack (0 from [`measure_frame`](crate::images::measure::measure_frame)).
    pub frame: usize,
    /// Time, s (from [`MeasureConfig::frame_interval_s`](crate::images::measure::MeasureConfig::frame_interval_s) in [`measure_frames`](crate::images::measure::measure_frames)).
    pub t_s: Option<f64>,
    /// Front radius `a`, m.
    pub a_m: Option<f64>,
    /// Standard error of `a`, m (model method only).
    pub a_stderr_m: Option<f64>,
    /// Rear radius on the sliding axis, m.
    pub rear_radius_m: Option<f64>,
    /// Its standard error, m.
    pub rear_radius_stderr_m: Option<f64>,
    /// `rear / a`.
    pub zeta: Option<f64>,
    /// Its standard error.
    pub zeta_stderr: Option<f64>,
    /// Apex column, px (in the frame, ROI offset added).
    pub center_x_px: Option<f64>,
    /// Apex row, px.
    pub center_y_px: Option<f64>,
    /// Direction of the leading edge in the image that the contact line's angles
    /// `θ` are measured from, degrees from `+column` towards `+row` in `[0, 360)`: the
    /// given [`SlidingDirection::Angle`](super::SlidingDirection), or the estimate of
    /// [`SlidingDirection::Auto`](super::SlidingDirection) (the first harmonic of
    /// `ρ(θ)`, within 2° of the measured line's; for a circular contact any direction
    /// is right and the estimate is the noise's).
    pub sliding_direction_deg: Option<f64>,
    /// Area enclosed by the contact line, m² (all angles measured).
    pub area_m2: Option<f64>,
    /// `(I₁ − L)/(I₁ + L)` of the first bright fringe `I₁` and contact level `L`
    /// (counts as recorded).
    pub fringe_contrast: Option<f64>,
    /// RMS residual of the front fit per pixel, counts.
    pub residual: Option<f64>,
    /// Quality flags.
    pub flags: Flags,
    /// The contact line, one point per angle sector.
    #[serde(skip)]
    pub contour: Vec<ContourPoint>,
}

/// Why a frame could not be measured.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MeasureErrorKind {
    /// No dark region large enough for a contact.
    #[error("no contact in view: no dark region of radius ≥ 12 px")]
    NoContact,
    /// Fewer than three fringe extrema around the contact.
    #[error("no fringes: {found} fringe extrema around the contact (need 3)")]
    NoFringes { found: usize },
    /// The fringes cannot be resolved at this pixel size for this probe.
    #[error("implausible pixel size {pixel_size_m:e} m for a probe of radius {probe_radius_m:e} m: the first fringe lies {spacing_px:.2} px beyond the contact (need ≥ 2 px)")]
    ImplausiblePixelSize {
        pixel_size_m: f64,
        probe_radius_m: f64,
        spacing_px: f64,
    },
    /// The front fit could not be evaluated.
    #[error("the front fit failed: {detail}")]
    FitFailed { detail: String },
    /// A configuration value is out of range.
    #[error("{option} = {value}: expected {expected}")]
    InvalidConfig {
        option: &'static str,
        value: f64,
        expected: String,
    },
}

/// A frame's measurement failed (`frame`: its index, when measured in a stack).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("frame {}: {kind}", frame.map_or_else(|| "?".to_string(), |f| f.to_string()))]
pub struct MeasureError {
    pub frame: Option<usize>,
    pub kind: MeasureErrorKind,
}

impl From<MeasureErrorKind> for MeasureError {
    fn from(kind: MeasureErrorKind) -> Self {
        Self { frame: None, kind }
    }
}

/// A frame of a stream could not be read or measured.
#[derive(Debug, Error)]
pub enum StreamError<E: std::error::Error + 'static> {
    /// The source failed to give frame `frame`.
    #[error("frame {frame}: {source}")]
    Read {
        frame: usize,
        #[source]
        source: E,
    },
    /// The frame was read but not measured.
    #[error(transparent)]
    Measure(MeasureError),
}
