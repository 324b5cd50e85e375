//! A stack as a user names it for a measurement: its path, the time of each frame and
//! the dark/flat correction; measured into the [`Series`] the fits read, as the
//! `poroslide images measure` CSV is.

use std::path::{Path, PathBuf};

use super::{measure_stack, Correction, Stack, StackError, StackMeasurement};
use crate::data::{read_series, ReadOptions, Series};
use crate::images::measure::MeasureConfig;
use crate::images::Frame;

/// When each frame was taken.
#[derive(Debug, Clone, PartialEq)]
pub enum FrameTimes {
    /// Frame `i` at `start_s + i · interval_s`, s (`interval_s > 0`).
    Interval { start_s: f64, interval_s: f64 },
    /// One time per frame from the time column of a CSV file (read as
    /// [`read_series`] reads a time column: `t_s`, `time (s)`, …, strictly increasing).
    File(PathBuf),
}

impl FrameTimes {
    /// The times of a stack of `frames` frames, s, strictly increasing. A file must
    /// give exactly one time per frame.
    pub fn times(&self, frames: usize) -> Result<Vec<f64>, StackError> {
        match self {
            FrameTimes::Interval {
                start_s,
                interval_s,
            } => {
                if !(interval_s.is_finite() && *interval_s > 0.0 && start_s.is_finite()) {
                    return Err(StackError::BadFrameInterval {
                        start_s: *start_s,
                        interval_s: *interval_s,
                    });
                }
                Ok((0..frames)
                    .map(|i| start_s + interval_s * i as f64)
                    .collect())
            }
            FrameTimes::File(path) => {
                let series = read_series(path, &ReadOptions::default())
                    .map_err(StackError::FrameTimesFile)?;
                if series.len() != frames {
                    return Err(StackError::FrameTimesCount {
                        path: path.clone(),
                        times: series.len(),
                        frames,
                    });
                }
                Ok(series.time_s)
            }
        }
    }
}

/// The frames of `stack` in order, each corrected by `correction` when given (frame
/// indices and `path` name them in errors).
pub fn corrected_frames<'a>(
    stack: &'a Stack,
    correction: Option<&'a Correction>,
    path: &'a Path,
) -> impl Iterator<Item = Result<Frame, StackError>> + 'a {
    stack
        .frames()
        .enumerate()
        .map(move |(i, frame)| match correction {
            Some(c) => c.apply(frame?, path, i),
            None => frame,
        })
}

/// A stack to measure: where it is, when its frames were taken, and the dark and flat
/// frames that correct it.
#[derive(Debug, Clone, PartialEq)]
pub struct StackSource {
    /// The stack (a file, a folder or a glob, as [`Stack::open`] takes).
    pub path: PathBuf,
    /// The frame times.
    pub times: FrameTimes,
    /// Dark frame (or stack, averaged).
    pub dark: Option<PathBuf>,
    /// Flat frame (or stack, averaged).
    pub flat: Option<PathBuf>,
}

impl StackSource {
    /// Open, correct and measure every frame (streamed: bounded memory), calling
    /// `on_frame` once per frame.
    pub fn measure(
        &self,
        config: &MeasureConfig,
        on_frame: &(dyn Fn() + Sync),
    ) -> Result<StackMeasurement, StackError> {
        let stack = Stack::open(&self.path)?;
        let times = self.times.times(stack.frame_count()?)?;
        let correction = Correction::open(self.dark.as_deref(), self.flat.as_deref())?;
        measure_stack(
            corrected_frames(&stack, correction.as_ref(), &self.path),
            &times,
            config,
            on_frame,
        )
    }
}

impl StackMeasurement {
    /// The measured radii as the series the fits read (`name`: the stack, in reports),
    /// as `read_series` reads the `images measure` CSV: time `t_s`, radius `a_m`, each
    /// radius weighted by `a_stderr_m` when every measured frame has one; frames that
    /// could not be measured are left out and said in the warnings. Fails when no
    /// frame was measured.
    pub fn series(&self, name: &str) -> Result<Series, StackError> {
        let measured: Vec<_> = self
            .measurements
            .iter()
            .filter_map(|m| Some((m.t_s?, m.a_m?, m.a_stderr_m)))
            .collect();
        if measured.is_empty() {
            return Err(StackError::NothingMeasured {
                path: PathBuf::from(name),
                frames: self.measurements.len(),
                first_failure: self.failures.first().map(|e| e.to_string()),
            });
        }
        let mut warnings = Vec::new();
        let left_out = self.measurements.len() - measured.len();
        if left_out > 0 {
            let first = self
                .failures
                .first()
                .map_or_else(String::new, |e| format!(" (the first: {e})"));
            warnings.push(format!(
                "{name}: {left_out} frame(s) without a contact radius left out{first}"
            ));
        }
        let radius_stderr_m: Option<Vec<f64>> = measured.iter().map(|m| m.2).collect();
        if radius_stderr_m.is_none() {
            warnings.push(format!(
                "{name}: some frames have no a_stderr_m: the radii are not weighted"
            ));
        }
        Ok(Series {
            file: name.to_string(),
            time_s: measured.iter().map(|m| m.0).collect(),
            radius_m: Some(measured.iter().map(|m| m.1).collect()),
            force_n: None,
            radius_stderr_m,
            time_column: "t_s".to_string(),
            warnings,
        })
    }
}
