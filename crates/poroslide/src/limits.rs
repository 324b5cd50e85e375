//! The supported range of every numeric input, one definition each: the CLI's
//! options and the keys of the experiment and campaign files
//! ([`crate::schema`]) are checked against the same [`Limit`] or [`CountLimit`],
//! found by the input's name (`load`, `static_time`; the CLI spells it
//! `--static-time`).
//!
//! The ranges are far wider than any hydrogel experiment and narrow enough that
//! every scale built from them (a0, τ, the pressure scale, Pe0, the sampled times)
//! stays a finite, normal number and every run does bounded work. The physical
//! parameters' ranges are those of [`crate::physics::parameters::DOMAIN`].

use thiserror::Error;

use crate::{parse_quantity, units::QuantityKind, UnitError};

/// The supported range of one quantity: a value in `[min, max]` (SI), or zero
/// where `zero` allows it (`min` is then the smallest non-zero value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// The input's name as a file key (`static_time`; the CLI option `--static-time`).
    pub name: &'static str,
    /// What kind of quantity it is (the unit it is read with).
    pub kind: QuantityKind,
    /// Smallest accepted value (smallest non-zero one when `zero`), SI.
    pub min: f64,
    /// Largest accepted value, SI.
    pub max: f64,
    /// Whether zero is accepted too (a static time, a noise level).
    pub zero: bool,
    /// The SI unit of `min` and `max` (empty for a pure number).
    pub unit: &'static str,
}

/// The supported range of a whole number (`points`, `harmonics`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CountLimit {
    /// The input's name as a file key.
    pub name: &'static str,
    /// Smallest accepted value.
    pub min: u64,
    /// Largest accepted value.
    pub max: u64,
}

/// A value outside its supported range, or not readable as its kind.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LimitError {
    /// Not a number of the expected kind (the unit error says what was given).
    #[error(transparent)]
    Unit(#[from] UnitError),
    /// A finite value outside the range.
    #[error("{}", out_of_range_text(*.value, *.min, *.max, *.zero, .unit))]
    OutOfRange {
        /// The value given, SI.
        value: f64,
        /// Smallest accepted non-zero value.
        min: f64,
        /// Largest accepted value.
        max: f64,
        /// Whether zero is accepted.
        zero: bool,
        /// The SI unit.
        unit: &'static str,
    },
    /// A whole number outside its range, or not a whole number.
    #[error("expected a whole number from {min} to {max}, got '{given}'")]
    Count {
        /// The text given (cut to a readable length).
        given: String,
        /// Smallest accepted value.
        min: u64,
        /// Largest accepted value.
        max: u64,
    },
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// `-1 Pa: must be positive (supported range …)`, `5e3 N is outside the supported
/// range 1e-6 to 1e3 N`.
fn out_of_range_text(value: f64, min: f64, max: f64, zero: bool, unit: &str) -> String {
    let range = range_text(min, max, zero, unit);
    let given = format!("{value:e}{}", unit_suffix(unit));
    if value <= 0.0 && min > 0.0 && !zero {
        format!("must be positive (supported range {range}), got {given}")
    } else if value < 0.0 && min >= 0.0 {
        format!("must not be negative (supported range {range}), got {given}")
    } else {
        format!("{given} is outside the supported range {range}")
    }
}

/// `0 or 1e-6 to 1e8 s`, `1e-6 to 1e3 N`.
fn range_text(min: f64, max: f64, zero: bool, unit: &str) -> String {
    let zero = if zero && min > 0.0 { "0 or " } else { "" };
    let min = if min == 0.0 {
        "0".to_string()
    } else {
        format!("{min:e}")
    };
    format!("{zero}{min} to {max:e}{}", unit_suffix(unit))
}

/// At most `max_chars` characters of `text`, with an ellipsis when cut: an invalid
/// value is quoted in an error message, and a value of 100 000 characters is not
/// read back on one line.
pub fn shorten(text: &str, max_chars: usize) -> String {
    if text.chars().count() <= max_chars {
        text.to_string()
    } else {
        let head: String = text.chars().take(max_chars).collect();
        format!("{head}…")
    }
}

/// `value` as a short decimal: plain between 1e-4 and 1e6, in exponent form
/// outside (a value of 1e300 is not written out in 301 digits).
pub fn readable(value: f64) -> String {
    let magnitude = value.abs();
    if value == 0.0 || (1e-4..1e6).contains(&magnitude) || !value.is_finite() {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

/// `value` with `digits` significant digits, plain for magnitudes 1e-3 to 1e6 and
/// in exponent form outside: the numbers of the CLI's tables and of the messages both
/// the CLI and the Python package print (`5.234`, `0.01234`, `1.234e7`).
pub fn significant(value: f64, digits: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let magnitude = value.abs().log10().floor() as i32;
    if !(-3..6).contains(&magnitude) {
        return format!("{value:.*e}", digits.saturating_sub(1));
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    format!("{value:.decimals$}")
}

impl Limit {
    /// Whether `value` is in the range (finite, in `[min, max]`, or zero where
    /// allowed).
    pub fn contains(&self, value: f64) -> bool {
        (self.zero && value == 0.0) || (self.min..=self.max).contains(&value)
    }

    /// `value` (SI) if it is in the range.
    pub fn check(&self, value: f64) -> Result<f64, LimitError> {
        if !value.is_finite() {
            return Err(LimitError::Unit(UnitError::NotFinite {
                input: value.to_string(),
                expected: self.kind,
            }));
        }
        if self.contains(value) {
            Ok(value)
        } else {
            Err(LimitError::OutOfRange {
                value,
                min: self.min,
                max: self.max,
                zero: self.zero,
                unit: self.unit,
            })
        }
    }

    /// Read `text` as a quantity of this kind (`10um/s`; a bare number is SI) and
    /// check it.
    pub fn parse(&self, text: &str) -> Result<f64, LimitError> {
        let value = parse_quantity(text, self.kind).map_err(|e| shorten_unit_error(e, 80))?;
        self.check(value)
    }

    /// The range as text, `1e-6 to 1e3 N` (`0 or …` where zero is accepted).
    pub fn range_text(&self) -> String {
        range_text(self.min, self.max, self.zero, self.unit)
    }
}

/// The unit error with its quoted input cut to `max_chars` characters.
fn shorten_unit_error(e: UnitError, max_chars: usize) -> UnitError {
    let cut = |s: String| shorten(&s, max_chars);
    match e {
        UnitError::Malformed { input, expected } => UnitError::Malformed {
            input: cut(input),
            expected,
        },
        UnitError::NotFinite { input, expected } => UnitError::NotFinite {
            input: cut(input),
            expected,
        },
        UnitError::WrongKind {
            input,
            expected,
            found,
        } => UnitError::WrongKind {
            input: cut(input),
            expected,
            found,
        },
        UnitError::UnknownUnit {
            input,
            unit,
            expected,
        } => UnitError::UnknownUnit {
            input: cut(input),
            unit: cut(unit),
            expected,
        },
    }
}

impl CountLimit {
    /// `value` if it is in the range.
    pub fn check(&self, value: u64) -> Result<u64, LimitError> {
        if (self.min..=self.max).contains(&value) {
            Ok(value)
        } else {
            Err(self.refuse(&value.to_string()))
        }
    }

    /// Read `text` as a whole number in the range.
    pub fn parse(&self, text: &str) -> Result<u64, LimitError> {
        match text.trim().parse::<u64>() {
            Ok(n) => self.check(n),
            Err(_) => Err(self.refuse(text)),
        }
    }

    /// Check a signed whole number (a TOML integer).
    pub fn check_signed(&self, value: i64) -> Result<u64, LimitError> {
        u64::try_from(value)
            .map_err(|_| self.refuse(&value.to_string()))
            .and_then(|n| self.check(n))
    }

    /// The range as text, `2 to 1000000`.
    pub fn range_text(&self) -> String {
        format!("{} to {}", self.min, self.max)
    }

    fn refuse(&self, given: &str) -> LimitError {
        LimitError::Count {
            given: shorten(given, 80),
            min: self.min,
            max: self.max,
        }
    }
}

const fn quantity(
    name: &'static str,
    kind: QuantityKind,
    min: f64,
    max: f64,
    unit: &'static str,
) -> Limit {
    Limit {
        name,
        kind,
        min,
        max,
        zero: false,
        unit,
    }
}

/// The same range under another name (`shear_modulus` reads like `modulus`).
const fn renamed(limit: Limit, name: &'static str) -> Limit {
    Limit { name, ..limit }
}

/// The same range, zero accepted too.
const fn or_zero(limit: Limit, name: &'static str) -> Limit {
    Limit {
        name,
        zero: true,
        ..limit
    }
}

/// Normal load F, N.
pub const LOAD: Limit = quantity("load", QuantityKind::Force, 1e-6, 1e3, "N");
/// Probe radius R, m.
pub const RADIUS: Limit = quantity("radius", QuantityKind::Length, 1e-6, 10.0, "m");
/// Film thickness e0, m.
pub const THICKNESS: Limit = quantity("thickness", QuantityKind::Length, 1e-9, 1e-2, "m");
/// Oedometric modulus E, Pa.
pub const MODULUS: Limit = quantity("modulus", QuantityKind::Pressure, 1.0, 1e12, "Pa");
/// Hydraulic mobility κ, m⁴/(N·s).
pub const MOBILITY: Limit = quantity("mobility", QuantityKind::Mobility, 1e-30, 1e-6, "m^4/(N s)");
/// Permeability Dp of the network, m².
pub const PERMEABILITY: Limit = quantity(
    "permeability",
    QuantityKind::Permeability,
    1e-36,
    1e-6,
    "m^2",
);
/// Solvent viscosity η, Pa·s.
pub const VISCOSITY: Limit = quantity("viscosity", QuantityKind::Viscosity, 1e-6, 1e6, "Pa s");
/// A sliding velocity v, m/s.
pub const VELOCITY: Limit = quantity("velocity", QuantityKind::Velocity, 1e-12, 10.0, "m/s");
/// A duration (of a run, a segment, a relaxation), s.
pub const DURATION: Limit = quantity("duration", QuantityKind::Time, 1e-6, 1e8, "s");
/// Time between the frames of an image stack, s.
pub const FRAME_INTERVAL: Limit = renamed(DURATION, "frame_interval");
/// A contact radius given as a length (steady, transient radii), m.
pub const CONTACT_RADIUS: Limit = renamed(RADIUS, "contact_radius");
/// A force other than the load (a steady friction force), N.
pub const FORCE: Limit = renamed(LOAD, "force");

/// Pixel size in the object plane of a contact image, m (MODEL.md §12): 10 nm to
/// 100 µm spans every microscope objective and camera.
pub const PIXEL_SIZE: Limit = quantity("pixel_size", QuantityKind::Length, 1e-8, 1e-4, "m");
/// Centre wavelength of the RICM illumination, m (MODEL.md §12): near UV to near IR.
pub const WAVELENGTH: Limit = quantity("wavelength", QuantityKind::Length, 2e-7, 2e-6, "m");
/// Spectral full width at half maximum of the illumination, m (0: monochromatic);
/// it must also stay below the wavelength.
pub const BANDWIDTH: Limit = or_zero(
    quantity("bandwidth", QuantityKind::Length, 1e-12, 2e-6, "m"),
    "bandwidth",
);
/// Illumination numerical aperture INA (MODEL.md §12); it must also stay below the
/// water gap's index.
pub const ILLUMINATION_NA: Limit =
    quantity("illumination_na", QuantityKind::Dimensionless, 0.0, 1.5, "");
/// A refractive index of the RICM stack (glass, film, water, sphere).
pub const REFRACTIVE_INDEX: Limit = quantity(
    "refractive_index",
    QuantityKind::Dimensionless,
    1.0,
    3.0,
    "",
);
/// Grey level of the threshold method, a fraction of the swing between the contact's
/// and the background's levels.
pub const LEVEL: Limit = quantity("level", QuantityKind::Dimensionless, 1e-3, 0.999, "");
/// Direction of sliding in a contact image, degrees from the +column axis towards +row.
pub const SLIDING_DIRECTION: Limit = quantity(
    "sliding_direction",
    QuantityKind::Dimensionless,
    -360.0,
    360.0,
    "",
);
/// Standard deviation of a synthetic camera's Gaussian point-spread function, px.
pub const PSF_SIGMA: Limit = quantity("psf_sigma", QuantityKind::Dimensionless, 0.0, 20.0, "");
/// Background level of a synthetic 12-bit camera above its dark offset, counts.
pub const BACKGROUND_COUNTS: Limit = quantity(
    "background_counts",
    QuantityKind::Dimensionless,
    1.0,
    4000.0,
    "",
);
/// Dark offset of a synthetic 12-bit camera, counts.
pub const DARK_OFFSET: Limit =
    quantity("dark_offset", QuantityKind::Dimensionless, 0.0, 4000.0, "");
/// Read noise of a synthetic camera, counts rms.
pub const READ_NOISE: Limit = quantity("read_noise", QuantityKind::Dimensionless, 0.0, 1000.0, "");
/// Gain of a synthetic camera, counts per photo-electron (0: no shot noise).
pub const GAIN: Limit = quantity("gain", QuantityKind::Dimensionless, 0.0, 100.0, "");
/// Relative change of a synthetic camera's illumination across the frame.
pub const GRADIENT: Limit = quantity("gradient", QuantityKind::Dimensionless, -0.99, 0.99, "");
/// Drained Poisson ratio ν of the network (P7): `E = 2G(1−ν)/(1−2ν)` stays within
/// 501 G.
pub const POISSON_RATIO: Limit = quantity(
    "poisson_ratio",
    QuantityKind::Dimensionless,
    -0.999,
    0.499,
    "",
);
/// Péclet number `Pe0 = τ v/a0` of a state or a sweep: the numerical models'
/// validated range (the paper saw cavitation above 10).
pub const PECLET: Limit = quantity("pe0", QuantityKind::Dimensionless, 0.0, 100.0, "");

/// Every quantity's range, by name.
pub const QUANTITIES: &[Limit] = &[
    LOAD,
    RADIUS,
    THICKNESS,
    MODULUS,
    renamed(MODULUS, "shear_modulus"),
    renamed(MODULUS, "start_modulus"),
    MOBILITY,
    renamed(MOBILITY, "start_mobility"),
    PERMEABILITY,
    VISCOSITY,
    VELOCITY,
    renamed(VELOCITY, "interfacial_reference_velocity"),
    DURATION,
    renamed(DURATION, "tau"),
    renamed(DURATION, "relaxation_time"),
    FRAME_INTERVAL,
    or_zero(DURATION, "static_time"),
    or_zero(DURATION, "time_offset"),
    or_zero(DURATION, "start_time"),
    or_zero(DURATION, "steady_from"),
    or_zero(CONTACT_RADIUS, "initial_radius"),
    renamed(CONTACT_RADIUS, "start_radius"),
    renamed(CONTACT_RADIUS, "steady_radius"),
    renamed(CONTACT_RADIUS, "a0"),
    or_zero(
        quantity("noise", QuantityKind::Length, 1e-12, 1.0, "m"),
        "noise",
    ),
    or_zero(FORCE, "force_noise"),
    renamed(FORCE, "steady_force"),
    PIXEL_SIZE,
    WAVELENGTH,
    BANDWIDTH,
    ILLUMINATION_NA,
    renamed(REFRACTIVE_INDEX, "n_glass"),
    renamed(REFRACTIVE_INDEX, "n_gel"),
    renamed(REFRACTIVE_INDEX, "n_water"),
    renamed(REFRACTIVE_INDEX, "n_sphere"),
    LEVEL,
    SLIDING_DIRECTION,
    PSF_SIGMA,
    BACKGROUND_COUNTS,
    DARK_OFFSET,
    READ_NOISE,
    GAIN,
    GRADIENT,
    POISSON_RATIO,
    PECLET,
    quantity(
        "interfacial_stress",
        QuantityKind::Pressure,
        -1e12,
        1e12,
        "Pa",
    ),
    quantity(
        "interfacial_log_slope",
        QuantityKind::Pressure,
        -1e12,
        1e12,
        "Pa",
    ),
    EDGE_BAND,
    quantity("abar", QuantityKind::Dimensionless, 1e-3, 1e3, ""),
    quantity("abar_dot", QuantityKind::Dimensionless, -1e6, 1e6, ""),
    quantity("zeta", QuantityKind::Dimensionless, 1e-3, 1.0, ""),
    // zero would leave no friction to share between the two terms (their shares
    // would be 0/0)
    quantity(
        "friction_prefactor",
        QuantityKind::Dimensionless,
        1e-6,
        1e6,
        "",
    ),
    quantity(
        "interfacial_share",
        QuantityKind::Dimensionless,
        0.0,
        1.0,
        "",
    ),
];

/// The edge band w̄ of the numerical and free-line models, in units of a0
/// (MODEL.md §7, criterion 3): a band of zero width has no margin to measure.
pub const EDGE_BAND: Limit = quantity("edge_band", QuantityKind::Dimensionless, 1e-4, 0.5, "");

/// Samples of a run: enough for a curve (a 1 kHz record of 100 s), few enough that
/// every run is computed and written in seconds.
pub const POINTS: CountLimit = count("points", 2, 100_000);

/// States of a sweep (`steady`, `stiction-map`): each is a solve (about 1 s of CPU
/// time per 100 000 SI states).
pub const SWEEP_POINTS: CountLimit = count("sweep_points", 2, 100_000);
/// Péclet numbers of `compare-models`: each is a solve of both models, the free
/// line's taking milliseconds.
pub const COMPARE_POINTS: CountLimit = count("compare_points", 2, 1_000);

/// Harmonics N of the numerical model's pore-pressure series (MODEL.md §7): the
/// cost of one state grows as N³ (100 harmonics take about 2 s of CPU time per
/// state, 200 took 30 s).
pub const HARMONICS: CountLimit = count("harmonics", 1, 100);

/// Harmonics of the free line's pore-pressure series (MODEL.md §10).
pub const LINE_HARMONICS: CountLimit = count("line_harmonics", 1, 200);
/// Spline nodes on the free arc of the free contact line (MODEL.md §10).
pub const LINE_NODES: CountLimit = count("line_nodes", 2, 200);
/// Frames of a synthetic image stack.
pub const FRAMES: CountLimit = count("frames", 2, 10_000);
/// One side of a synthetic frame, px.
pub const FRAME_SIDE: CountLimit = count("frame_size", 16, 2048);
/// One side of a field grid.
pub const GRID: CountLimit = count("grid", 2, 2000);
/// Dots per inch of a PNG plot.
pub const DPI: CountLimit = count("dpi", 50, 600);
/// Every Nth frame of a stack drawn as an overlay.
pub const OVERLAY_EVERY: CountLimit = count("overlay_every", 1, 100_000);
/// Dust specks of a synthetic camera.
pub const DUST: CountLimit = count("dust", 0, 1000);
/// A seed of the noise generator: any 64-bit whole number.
pub const SEED: CountLimit = count("seed", 0, u64::MAX);

/// Every whole-number input's range, by name.
pub const COUNTS: &[CountLimit] = &[
    POINTS,
    SWEEP_POINTS,
    COMPARE_POINTS,
    HARMONICS,
    LINE_HARMONICS,
    LINE_NODES,
    FRAMES,
    FRAME_SIDE,
    GRID,
    DPI,
    OVERLAY_EVERY,
    DUST,
    SEED,
];

const fn count(name: &'static str, min: u64, max: u64) -> CountLimit {
    CountLimit { name, min, max }
}

/// The range of the quantity called `name` (a file key, or a CLI option with `_`
/// for `-`).
pub fn quantity_named(name: &str) -> Option<&'static Limit> {
    QUANTITIES.iter().find(|l| l.name == name)
}

/// The range of the whole number called `name` (a file key, or a CLI option with
/// `_` for `-`).
pub fn count_named(name: &str) -> Option<&'static CountLimit> {
    COUNTS.iter().find(|l| l.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_plain_in_range_and_exponent_outside() {
        assert_eq!(significant(5.23449, 4), "5.234");
        assert_eq!(significant(0.0123449, 4), "0.01234");
        assert_eq!(significant(12345.0, 3), "12345");
        assert_eq!(significant(1.23456e7, 4), "1.235e7");
        assert_eq!(significant(-2.5e-4, 2), "-2.5e-4");
        assert_eq!(significant(0.0, 4), "0");
    }

    #[test]
    fn names_are_unique() {
        for (i, a) in QUANTITIES.iter().enumerate() {
            assert!(
                QUANTITIES[i + 1..].iter().all(|b| b.name != a.name),
                "{}",
                a.name
            );
            assert!(a.min <= a.max && a.max.is_finite(), "{}", a.name);
        }
        for (i, a) in COUNTS.iter().enumerate() {
            assert!(
                COUNTS[i + 1..].iter().all(|b| b.name != a.name),
                "{}",
                a.name
            );
            assert!(a.min <= a.max, "{}", a.name);
            assert!(quantity_named(a.name).is_none(), "{}", a.name);
        }
        assert_eq!(count_named("line_nodes"), Some(&LINE_NODES));
    }

    #[test]
    fn out_of_range_values_name_the_range() {
        let e = LOAD.parse("5kN").unwrap_err().to_string();
        assert_eq!(e, "5e3 N is outside the supported range 1e-6 to 1e3 N");
        let static_time = quantity_named("static_time").unwrap();
        assert_eq!(static_time.parse("0s").unwrap(), 0.0);
        assert!(static_time.parse("1e300s").is_err());
        assert!(static_time.range_text().starts_with("0 or 1e-6 to"));
        assert!(DURATION.parse("0s").is_err());
        assert!(DURATION.check(f64::NAN).is_err());
    }

    #[test]
    fn counts_refuse_what_does_not_fit() {
        assert_eq!(POINTS.parse("301").unwrap(), 301);
        for bad in [
            "1",
            "2.5",
            "-1",
            "100000000000",
            "18446744073709551616",
            "abc",
        ] {
            assert!(POINTS.parse(bad).is_err(), "{bad}");
        }
        assert!(POINTS.check_signed(-5).is_err());
        assert!(POINTS.check_signed(100_000_000_000).is_err());
    }

    #[test]
    fn long_values_are_cut() {
        let long = "x".repeat(100_000);
        let e = LOAD.parse(&long).unwrap_err().to_string();
        assert!(e.chars().count() < 200, "{}", e.len());
        assert!(e.contains('…'));
    }
}
