//! `poroslide images measure`: the contact per frame of an image stack (MODEL.md
//! §12), as CSV or JSON, with the contact lines, overlays and a plot on request.

use std::path::PathBuf;

use anyhow::{bail, Context};
use clap::{Args, ValueEnum};
use serde::Serialize;

use super::OpticsArgs;
use crate::args::{self, OutputArgs};
use crate::commands::common::warn;
use crate::output::{delayed_progress, open_output, si, write_csv, write_json};
use poroslide::images::measure::{
    FrameMeasurement, MeasureConfig, Method as MeasureMethod, SlidingDirection,
};
use poroslide::images::stack::{
    contour_rows, corrected_frames, measure_stack, ContourRow, Correction, FrameTimes, Stack,
};
use poroslide::images::Frame;
use poroslide_figures::overlay;

/// How the edge is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// Fit of the RICM forward model to the fringes (MODEL.md §12): unbiased.
    Model,
    /// Grey-level threshold between the contact and the first bright fringe: biased outwards by several µm.
    Threshold,
}

/// Options of `poroslide images measure`.
#[derive(Debug, Args)]
pub struct MeasureArgs {
    /// The stack: a multi-page TIFF, a folder of TIFF/PNG frames (natural order: frame_2 before frame_10), or a glob ('frames/*.png').
    stack: PathBuf,
    /// Pixel size in the object plane (e.g. 0.95um).
    #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
    pixel_size: f64,
    /// Time between frames (frame i at start + i·interval).
    #[arg(long, value_parser = crate::args::Ranged, required_unless_present = "frame_times", conflicts_with = "frame_times", allow_hyphen_values = true)]
    frame_interval: Option<f64>,
    /// A CSV file of frame times instead of --frame-interval (a time column: t_s, time (s), ...; one row per frame).
    #[arg(long, value_name = "FILE")]
    frame_times: Option<PathBuf>,
    /// Time of the first frame (with --frame-interval).
    #[arg(long, value_parser = crate::args::Ranged, default_value = "0s", allow_hyphen_values = true)]
    start_time: f64,
    /// Probe (sphere) radius R.
    #[arg(long, value_parser = crate::args::Ranged, default_value = "25.9mm", allow_hyphen_values = true)]
    radius: f64,
    /// Swollen film thickness e0 (its reflection is part of the background).
    #[arg(long, value_parser = crate::args::Ranged, default_value = "1.5um", allow_hyphen_values = true)]
    thickness: f64,
    /// Direction of sliding in the image, degrees from +x (columns) towards +y (rows), or auto (from the contact's asymmetry).
    #[arg(long, value_parser = super::direction, default_value = "auto", allow_hyphen_values = true)]
    sliding_direction: super::Direction,
    /// Region of interest x,y,w,h in pixels (default the whole frame).
    #[arg(long, value_parser = roi)]
    roi: Option<[usize; 4]>,
    /// Dark frame (or stack, averaged) subtracted from every frame.
    #[arg(long, value_name = "FILE")]
    dark: Option<PathBuf>,
    /// Flat frame (or stack, averaged): I = (raw − dark)·mean(flat − dark)/(flat − dark).
    #[arg(long, value_name = "FILE")]
    flat: Option<PathBuf>,
    /// How the edge is read.
    #[arg(long, value_enum, default_value = "model")]
    method: Method,
    /// With --method threshold: the grey level between the contact's (0) and the first bright fringe's (1).
    #[arg(long, value_parser = args::Ranged, default_value = "0.5", allow_hyphen_values = true)]
    level: f64,
    /// Write the contact line of every frame (frame, theta_deg, rho_m, rho_stderr_m) to this CSV.
    #[arg(long, value_name = "FILE")]
    contour: Option<PathBuf>,
    /// Write overlay PNGs (frame, contact line, apex, fringe radii, scale bar) into this folder.
    #[arg(long, value_name = "DIR")]
    overlay: Option<PathBuf>,
    /// Frames to overlay, 0-based; negative counts from the end (default 0,-1).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        conflicts_with = "overlay_every"
    )]
    overlay_frames: Option<Vec<i64>>,
    /// Overlay every N-th frame instead.
    #[arg(long, value_parser = args::Counted, allow_hyphen_values = true)]
    overlay_every: Option<usize>,
    #[command(flatten)]
    optics: OpticsArgs,
    #[command(flatten)]
    output: OutputArgs,
}

/// `--roi x,y,w,h`.
fn roi(s: &str) -> Result<[usize; 4], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let bad = || format!("expected x,y,w,h in whole pixels, got '{s}'");
    if parts.len() != 4 {
        return Err(bad());
    }
    let mut v = [0usize; 4];
    for (slot, p) in v.iter_mut().zip(&parts) {
        *slot = p.parse().map_err(|_| bad())?;
    }
    if v[2] < 16 || v[3] < 16 {
        return Err(format!(
            "the region must be at least 16 x 16 pixels, got {} x {}",
            v[2], v[3]
        ));
    }
    Ok(v)
}

/// The frame times: from the file, or the interval.
fn frame_times(a: &MeasureArgs, frames: usize) -> anyhow::Result<Vec<f64>> {
    let times = match (&a.frame_times, a.frame_interval) {
        (Some(path), _) => FrameTimes::File(path.clone()),
        (None, Some(interval_s)) => FrameTimes::Interval {
            start_s: a.start_time,
            interval_s,
        },
        (None, None) => bail!("give --frame-interval or --frame-times"),
    };
    times.times(frames).with_context(|| {
        format!(
            "{} for the stack {}",
            if a.frame_times.is_some() {
                "--frame-times"
            } else {
                "--frame-interval"
            },
            a.stack.display()
        )
    })
}

/// Which frames get an overlay, of `n`.
fn overlay_set(a: &MeasureArgs, n: usize) -> Vec<usize> {
    if a.overlay.is_none() || n == 0 {
        return Vec::new();
    }
    let mut v: Vec<usize> = match (&a.overlay_frames, a.overlay_every) {
        (_, Some(k)) => (0..n).step_by(k.max(1)).collect(),
        (Some(list), None) => list
            .iter()
            .filter_map(|&i| {
                let j = if i < 0 { n as i64 + i } else { i };
                (0..n as i64).contains(&j).then_some(j as usize)
            })
            .collect(),
        (None, None) => vec![0, n - 1],
    };
    v.sort_unstable();
    v.dedup();
    v
}

/// The whole report of `--json`.
#[derive(Debug, Serialize)]
struct MeasureReport<'a> {
    stack: String,
    frames: usize,
    pixel_size_m: f64,
    method: &'static str,
    config: &'a MeasureConfig,
    warnings: Vec<String>,
    measurements: &'a [FrameMeasurement],
    /// The contact lines, one row per frame and angle.
    contours: Vec<ContourRow>,
}

/// The rows of a stack and the frames kept for overlays (index, corrected frame).
type MeasuredStack = (Vec<FrameMeasurement>, Vec<(usize, Frame)>);

/// The measurement options as the library's configuration.
fn config(a: &MeasureArgs) -> anyhow::Result<MeasureConfig> {
    let optics = a.optics.optics(a.thickness)?;
    let method = match a.method {
        Method::Model => MeasureMethod::Model,
        Method::Threshold => {
            if !(a.level > 0.0 && a.level < 1.0) {
                bail!(
                    "--level: expected a grey level between 0 and 1 (exclusive), got {}",
                    a.level
                );
            }
            MeasureMethod::Threshold { level: a.level }
        }
    };
    let sliding_direction = match a.sliding_direction.rad {
        Some(rad) => SlidingDirection::Angle { rad },
        None => SlidingDirection::Auto,
    };
    MeasureConfig::from_options(
        a.pixel_size,
        a.radius,
        optics,
        sliding_direction,
        a.roi,
        method,
    )
    .map_err(|e| anyhow::anyhow!("the measurement options: {}", e.kind))
}

/// Measure every frame in order (decoded, corrected and measured in parallel chunks
/// by the library: bounded memory); keeps the frames to overlay.
fn measure_all(
    a: &MeasureArgs,
    stack: &Stack,
    times: &[f64],
    config: &MeasureConfig,
    overlays: &[usize],
    warnings: &mut Vec<String>,
) -> anyhow::Result<MeasuredStack> {
    let correction = Correction::open(a.dark.as_deref(), a.flat.as_deref())?;
    let mut kept: Vec<(usize, Frame)> = Vec::new();
    let frames = corrected_frames(stack, correction.as_ref(), &a.stack)
        .enumerate()
        .map(|(i, frame)| {
            if let Ok(frame) = &frame {
                if overlays.binary_search(&i).is_ok() {
                    kept.push((i, frame.clone()));
                }
            }
            frame
        });
    let (bar, tick) = delayed_progress(
        Some(times.len()),
        "measuring [{bar:40}] {pos}/{len} frames ({eta} left)",
    );
    let result = measure_stack(frames, times, config, &tick);
    bar.finish_and_clear();
    let result = result?;
    for e in &result.failures {
        let w = format!("{}, {e} (its row is left empty)", a.stack.display());
        warn(&w);
        warnings.push(w);
    }
    let measurements = result.measurements;
    Ok((measurements, kept))
}

/// What an overlay shows of a measurement: the contact line about the apex, the
/// sliding direction its angles are measured from (an arrow from the apex to the
/// leading edge, given or estimated), the apex, and the dark-fringe radii
/// `r_m² = a² + 2R h_m` of the fitted `a` (§12).
fn overlay_marks(m: &FrameMeasurement, a: &MeasureArgs, config: &MeasureConfig) -> overlay::Marks {
    let px = a.pixel_size;
    let apex = m.center_x_px.zip(m.center_y_px);
    let direction = m.sliding_direction_deg.map(f64::to_radians);
    let contact_line_px = match (apex, direction) {
        (Some((cx, cy)), Some(direction)) => m
            .contour
            .iter()
            .filter_map(|p| {
                let rho = p.rho_m? / px;
                let phi = direction + p.theta_deg.to_radians();
                Some((cx + rho * phi.cos(), cy + rho * phi.sin()))
            })
            .collect(),
        _ => Vec::new(),
    };
    let direction_arrow_px = match (apex, direction, m.a_m) {
        (Some((cx, cy)), Some(direction), Some(a_m)) => {
            let length = a_m / px;
            Some([
                (cx, cy),
                (cx + length * direction.cos(), cy + length * direction.sin()),
            ])
        }
        _ => None,
    };
    let fringe_radii_px = m
        .a_m
        .map(|a_m| {
            (1..=config.fringe_orders)
                .map(|order| {
                    let h = config.optics.fringe_gap_m(order as f64);
                    (a_m * a_m + 2.0 * config.probe_radius_m * h).sqrt() / px
                })
                .chain(std::iter::once(a_m / px))
                .collect()
        })
        .unwrap_or_default();
    let caption = match (m.a_m, m.sliding_direction_deg) {
        (Some(a_m), Some(deg)) => format!(
            "frame {}, t = {} s, a = {}, sliding {deg:.1}°{}",
            m.frame,
            m.t_s.unwrap_or(0.0),
            si(a_m, "m"),
            if a.sliding_direction.rad.is_none() {
                " (auto)"
            } else {
                ""
            }
        ),
        _ => format!("frame {}: not measured", m.frame),
    };
    overlay::Marks {
        contact_line_px,
        apex_px: apex,
        direction_arrow_px,
        fringe_radii_px,
        pixel_size_m: px,
        caption,
    }
}

/// Run `poroslide images measure`.
pub fn run(a: &MeasureArgs) -> anyhow::Result<()> {
    crate::command_plots::check(&a.output)?;
    let config = config(a)?;
    if let Some(dir) = &a.overlay {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("--overlay: cannot create '{}'", dir.display()))?;
    }
    let mut warnings = Vec::new();
    if a.method == Method::Threshold {
        let w = format!(
            "--method threshold reads the edge at grey level {} between the contact and the first bright fringe: biased outwards by several µm (≈ 9 µm at a = 138 µm, R = 25.9 mm, 550 nm: −23 % in E, MODEL.md §12); use --method model for fits",
            a.level
        );
        warn(&w);
        warnings.push(w);
    }
    let stack = Stack::open(&a.stack)?;
    let n = stack.frame_count()?;
    let times = frame_times(a, n)?;
    let overlays = overlay_set(a, n);
    let (measurements, kept) = measure_all(a, &stack, &times, &config, &overlays, &mut warnings)?;
    if let Some(dir) = &a.overlay {
        for (i, frame) in &kept {
            let target = dir.join(format!("frame_{i:05}.png"));
            overlay::write(
                &target,
                frame,
                &overlay_marks(&measurements[*i], a, &config),
            )?;
        }
    }
    let contours = contour_rows(&measurements);
    if let Some(path) = &a.contour {
        let mut out = open_output(Some(path))?;
        let comment = format!(
            "poroslide images measure: contact lines of {} (theta from the leading edge, rho from the apex)",
            a.stack.display()
        );
        write_csv(&mut *out, &[comment], &contours)?;
    }
    if let Some(p) = &a.output.plot {
        let t: Vec<f64> = measurements.iter().map(|m| m.t_s.unwrap_or(0.0)).collect();
        let pick = |f: fn(&FrameMeasurement) -> Option<f64>| {
            measurements.iter().map(f).collect::<Vec<_>>()
        };
        crate::command_plots::images(
            p,
            a.output.dpi,
            &t,
            &pick(|m| m.a_m),
            &pick(|m| m.rear_radius_m),
            &pick(|m| m.zeta),
            &format!("contact radii, {}", a.stack.display()),
        )?;
    }
    let method = match a.method {
        Method::Model => "model",
        Method::Threshold => "threshold",
    };
    let mut out = open_output(a.output.out.as_deref())?;
    if a.output.json {
        return write_json(
            &mut out,
            &MeasureReport {
                stack: a.stack.display().to_string(),
                frames: n,
                pixel_size_m: a.pixel_size,
                method,
                config: &config,
                warnings,
                measurements: &measurements,
                contours,
            },
        );
    }
    let mut comments = vec![
        format!(
            "poroslide images measure: {} ({n} frames), method {method} (MODEL.md section 12)",
            a.stack.display()
        ),
        format!(
            "pixel size {}, R = {}, e0 = {}; frame, t_s, radii in m, center in px of the full frame",
            si(a.pixel_size, "m"),
            si(a.radius, "m"),
            si(a.thickness, "m")
        ),
    ];
    comments.extend(warnings);
    write_csv(&mut *out, &comments, &measurements)
}
