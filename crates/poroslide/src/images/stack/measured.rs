//! Measuring a whole stack: the frames streamed through
//! [`measure_frames`](crate::images::measure::measure_frames), timed, with the frames
//! that cannot be measured kept as empty rows (what the CLI and Python report).

use crate::images::measure::{
    measure_frames, FrameMeasurement, MeasureConfig, MeasureError, StreamError,
};
use crate::images::Frame;
use serde::Serialize;

use super::StackError;

/// One point of a frame's contact line, as a row (the `--contour` file's columns).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContourRow {
    /// Frame index.
    pub frame: usize,
    /// Angle from the leading edge, degrees.
    pub theta_deg: f64,
    /// Distance of the line from the apex, m (`None`: not measured).
    pub rho_m: Option<f64>,
    /// Its standard error, m.
    pub rho_stderr_m: Option<f64>,
}

/// The contact lines of `measurements`, one row per frame and angle.
pub fn contour_rows(measurements: &[FrameMeasurement]) -> Vec<ContourRow> {
    measurements
        .iter()
        .flat_map(|m| {
            m.contour.iter().map(move |p| ContourRow {
                frame: m.frame,
                theta_deg: p.theta_deg,
                rho_m: p.rho_m,
                rho_stderr_m: p.rho_stderr_m,
            })
        })
        .collect()
}

/// The rows of a stack, one per frame in order, and why the empty ones are empty.
#[derive(Debug, Clone, PartialEq)]
pub struct StackMeasurement {
    /// One row per frame; a frame that could not be measured has only `frame` and `t_s`.
    pub measurements: Vec<FrameMeasurement>,
    /// The measurement errors of the empty rows (each names its frame).
    pub failures: Vec<MeasureError>,
}

/// A row with only the frame index and time.
fn unmeasured(frame: usize, t_s: f64) -> FrameMeasurement {
    FrameMeasurement {
        frame,
        t_s: Some(t_s),
        a_m: None,
        a_stderr_m: None,
        rear_radius_m: None,
        rear_radius_stderr_m: None,
        zeta: None,
        zeta_stderr: None,
        center_x_px: None,
        center_y_px: None,
        sliding_direction_deg: None,
        area_m2: None,
        fringe_contrast: None,
        residual: None,
        flags: Default::default(),
        contour: Vec::new(),
    }
}

/// Measure `frames` (frame `i` at time `times[i]`) with `config`, in parallel chunks in
/// frame order (bounded memory; the same bits whatever the thread count);
/// `on_frame` is called once per frame (a progress bar). A frame that cannot be read
/// ends the measurement with its error; one that cannot be measured gets an empty
/// row. Fails if the stack has more frames than `times`.
pub fn measure_stack<I>(
    frames: I,
    times: &[f64],
    config: &MeasureConfig,
    on_frame: &(dyn Fn() + Sync),
) -> Result<StackMeasurement, StackError>
where
    I: IntoIterator<Item = Result<Frame, StackError>>,
{
    let mut out = StackMeasurement {
        measurements: Vec::with_capacity(times.len()),
        failures: Vec::new(),
    };
    let time = |i: usize| {
        times.get(i).copied().ok_or(StackError::TooManyFrames {
            frames: i + 1,
            times: times.len(),
        })
    };
    for result in measure_frames(frames, config) {
        on_frame();
        match result {
            Ok(mut m) => {
                m.t_s = Some(time(m.frame)?);
                out.measurements.push(m);
            }
            Err(StreamError::Read { source, .. }) => return Err(source),
            Err(StreamError::Measure(e)) => {
                let frame = e.frame.unwrap_or(out.measurements.len());
                out.measurements.push(unmeasured(frame, time(frame)?));
                out.failures.push(e);
            }
        }
    }
    Ok(out)
}
