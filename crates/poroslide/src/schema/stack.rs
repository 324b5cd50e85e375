//! The `[run.stack]` table of a campaign file: a contact-image stack measured in
//! place of a radius file, with the options of `poroslide images measure` (MODEL.md
//! §12). Quantities are strings with units as elsewhere in the file; the optics
//! default to the paper's setup, the probe radius and film thickness are the
//! campaign's.

use std::path::Path;

use serde::Deserialize;

use super::{KeyPath, SchemaError};
use crate::images::measure::{MeasureConfig, MeasureErrorKind, Method, SlidingDirection};
use crate::images::optics::{Optics, OpticsSpec};
use crate::images::stack::{FrameTimes, StackSource};
use crate::{parse_quantity, units::QuantityKind, Series};

/// A stack to measure, as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StackEntry {
    /// The stack: a multi-page TIFF, a folder of TIFF/PNG frames or a glob, relative
    /// to the campaign file.
    path: String,
    /// Pixel size in the object plane (`"0.95um"`).
    pixel_size: String,
    /// Time between frames (`"0.5s"`); exactly one of this and `frame_times`.
    frame_interval: Option<String>,
    /// A CSV file of one time per frame, relative to the campaign file.
    frame_times: Option<String>,
    /// Time of the first frame with `frame_interval` (default `"0s"`).
    start_time: Option<String>,
    /// Leading-edge direction in the image, degrees from +column towards +row, or
    /// `"auto"` (the default).
    sliding_direction: Option<DirectionValue>,
    /// Region of interest `[x, y, w, h]`, px.
    roi: Option<[usize; 4]>,
    /// Dark frame (or stack, averaged), relative to the campaign file.
    dark: Option<String>,
    /// Flat frame (or stack, averaged), relative to the campaign file.
    flat: Option<String>,
    /// `"model"` (default) or `"threshold"` (biased; for comparison).
    method: Option<String>,
    /// The threshold method's grey level, 0 < level < 1 (default 0.5).
    level: Option<f64>,
    /// The optical constants (defaults: the paper's setup).
    optics: Option<OpticsEntry>,
}

/// `sliding_direction = 30` or `"auto"`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum DirectionValue {
    Degrees(f64),
    Text(String),
}

/// The `[run.stack.optics]` table: the names of the `images measure` options.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct OpticsEntry {
    wavelength: Option<String>,
    bandwidth: Option<String>,
    illumination_na: Option<f64>,
    n_glass: Option<f64>,
    n_gel: Option<f64>,
    n_water: Option<f64>,
    n_sphere: Option<f64>,
}

/// A value at `at` is not usable: the message starts with the key path
/// (`run[0].stack.pixel_size: …`), since a campaign's errors are reported without a line.
fn named(at: KeyPath, message: impl Into<String>) -> SchemaError {
    let message = format!("{at}: {}", message.into());
    SchemaError::at(at, message)
}

/// A quantity of `kind` written at `at`, positive (or zero where `zero_ok`).
fn quantity(
    text: &str,
    kind: QuantityKind,
    zero_ok: bool,
    at: KeyPath,
) -> Result<f64, SchemaError> {
    let v = parse_quantity(text, kind).map_err(|e| named(at.clone(), e.to_string()))?;
    if v > 0.0 || (zero_ok && v == 0.0) {
        Ok(v)
    } else {
        Err(named(
            at,
            format!("expected a positive value, got '{text}'"),
        ))
    }
}

impl StackEntry {
    /// The stack's path, as written.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The measurement options, with the campaign's probe radius and film thickness.
    fn config(
        &self,
        probe_radius_m: f64,
        thickness_m: f64,
        at: &KeyPath,
    ) -> Result<MeasureConfig, SchemaError> {
        let pixel_size_m = quantity(
            &self.pixel_size,
            QuantityKind::Length,
            false,
            at.key("pixel_size"),
        )?;
        let sliding_direction = match &self.sliding_direction {
            None => SlidingDirection::Auto,
            Some(DirectionValue::Degrees(deg)) => SlidingDirection::Angle {
                rad: deg.to_radians(),
            },
            Some(DirectionValue::Text(t)) if t.trim().eq_ignore_ascii_case("auto") => {
                SlidingDirection::Auto
            }
            Some(DirectionValue::Text(t)) => {
                return Err(named(
                    at.key("sliding_direction"),
                    format!("expected an angle in degrees or \"auto\", got '{t}'"),
                ))
            }
        };
        let method = match self.method.as_deref().map(|m| m.trim().to_lowercase()) {
            None => Method::Model,
            Some(m) if m == "model" => Method::Model,
            Some(m) if m == "threshold" => Method::Threshold {
                level: self.level.unwrap_or(0.5),
            },
            Some(m) => {
                return Err(named(
                    at.key("method"),
                    format!("expected \"model\" or \"threshold\", got '{m}'"),
                ))
            }
        };
        if self.level.is_some() && method == Method::Model {
            return Err(named(
                at.key("level"),
                "level is the threshold method's: give method = \"threshold\" with it",
            ));
        }
        let optics = self.optics(thickness_m, at)?;
        MeasureConfig::from_options(
            pixel_size_m,
            probe_radius_m,
            optics,
            sliding_direction,
            self.roi,
            method,
        )
        .map_err(|e| {
            let at = match &e.kind {
                MeasureErrorKind::InvalidConfig { option, .. } => match *option {
                    "roi" => at.key("roi"),
                    "method.level" => at.key("level"),
                    "probe_radius_m" => KeyPath::root().key("radius"),
                    _ => at.key("pixel_size"),
                },
                _ => at.clone(),
            };
            named(at, e.kind.to_string())
        })
    }

    /// The optics of `[run.stack.optics]` over the paper's defaults.
    fn optics(&self, thickness_m: f64, at: &KeyPath) -> Result<Optics, SchemaError> {
        let o = self.optics.as_ref();
        let at = at.key("optics");
        let d = OpticsSpec::default();
        let length = |v: Option<&String>, key: &'static str, zero_ok: bool, default: f64| {
            v.map_or(Ok(default), |t| {
                quantity(t, QuantityKind::Length, zero_ok, at.key(key))
            })
        };
        let spec = OpticsSpec {
            wavelength_m: length(
                o.and_then(|o| o.wavelength.as_ref()),
                "wavelength",
                false,
                d.wavelength_m,
            )?,
            bandwidth_fwhm_m: length(
                o.and_then(|o| o.bandwidth.as_ref()),
                "bandwidth",
                true,
                d.bandwidth_fwhm_m,
            )?,
            illumination_na: o
                .and_then(|o| o.illumination_na)
                .unwrap_or(d.illumination_na),
            substrate_index: o.and_then(|o| o.n_glass).unwrap_or(d.substrate_index),
            film_index: o.and_then(|o| o.n_gel).unwrap_or(d.film_index),
            water_index: o.and_then(|o| o.n_water).unwrap_or(d.water_index),
            sphere_index: o.and_then(|o| o.n_sphere).unwrap_or(d.sphere_index),
            film_thickness_m: thickness_m,
        };
        Optics::new(spec).map_err(|e| named(at, e.to_string()))
    }

    /// The frames' source, paths relative to `dir`.
    fn source(&self, dir: &Path, at: &KeyPath) -> Result<StackSource, SchemaError> {
        let times = match (&self.frame_interval, &self.frame_times) {
            (Some(interval), None) => FrameTimes::Interval {
                start_s: self.start_time.as_deref().map_or(Ok(0.0), |t| {
                    quantity(t, QuantityKind::Time, true, at.key("start_time"))
                })?,
                interval_s: quantity(
                    interval,
                    QuantityKind::Time,
                    false,
                    at.key("frame_interval"),
                )?,
            },
            (None, Some(file)) => {
                if self.start_time.is_some() {
                    return Err(named(
                        at.key("start_time"),
                        "start_time goes with frame_interval, not frame_times",
                    ));
                }
                FrameTimes::File(dir.join(file))
            }
            _ => {
                return Err(named(
                    at.clone(),
                    "give exactly one of frame_interval and frame_times",
                ))
            }
        };
        let join = |p: &Option<String>| p.as_ref().map(|p| dir.join(p));
        Ok(StackSource {
            path: dir.join(&self.path),
            times,
            dark: join(&self.dark),
            flat: join(&self.flat),
        })
    }

    /// Measure the stack (paths relative to `dir`) into the series a fit reads.
    pub(super) fn measure(
        &self,
        dir: &Path,
        probe_radius_m: f64,
        thickness_m: f64,
        at: &KeyPath,
    ) -> Result<Series, SchemaError> {
        let config = self.config(probe_radius_m, thickness_m, at)?;
        let source = self.source(dir, at)?;
        let measured = source.measure(&config, &|| {})?;
        Ok(measured.series(&source.path.to_string_lossy())?)
    }
}
