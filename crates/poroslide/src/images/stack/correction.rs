//! Dark- and flat-frame correction of camera counts.

use std::path::{Path, PathBuf};

use super::{Stack, StackError};
use crate::images::Frame;

/// The standard correction of a camera image for its offset and its uneven
/// illumination: `I = (raw − dark) · mean(flat − dark) / (flat − dark)`, pixel by
/// pixel. Without a flat frame it only subtracts the dark frame; without a dark frame
/// the dark level is 0. Corrected counts keep the raw image's scale (the flat
/// frame's mean gain is 1), so they stay camera counts.
///
/// Dark and flat frames are read as the mean of every frame of their file or stack
/// (a single frame, or a series averaged to lower its noise).
#[derive(Debug, Clone, PartialEq)]
pub struct Correction {
    width: usize,
    height: usize,
    dark: Option<Vec<f32>>,
    /// `mean(flat − dark) / (flat − dark)` per pixel.
    gain: Option<Vec<f32>>,
    source: PathBuf,
}

impl Correction {
    /// The correction from a dark frame, a flat frame, or both (named in errors by
    /// `dark_path`, `flat_path`). Fails if both are given with different sizes, or
    /// if a flat pixel is not above the dark level. `None` if neither is given.
    pub fn new(
        dark: Option<(&Frame, &Path)>,
        flat: Option<(&Frame, &Path)>,
    ) -> Result<Option<Correction>, StackError> {
        let (width, height, source) = match (dark, flat) {
            (None, None) => return Ok(None),
            (Some((d, p)), None) | (None, Some((d, p))) => (d.width(), d.height(), p),
            (Some((d, dp)), Some((f, fp))) => {
                if (f.width(), f.height()) != (d.width(), d.height()) {
                    return Err(StackError::SizeMismatch {
                        path: fp.to_path_buf(),
                        frame: 0,
                        width: f.width(),
                        height: f.height(),
                        expected_width: d.width(),
                        expected_height: d.height(),
                    });
                }
                (d.width(), d.height(), dp)
            }
        };
        let gain = match flat {
            None => None,
            Some((f, path)) => {
                let mut signal: Vec<f64> = Vec::with_capacity(f.counts().len());
                for (i, &c) in f.counts().iter().enumerate() {
                    let d = dark.map_or(0.0, |(d, _)| d.counts()[i]);
                    if c <= d {
                        return Err(StackError::FlatNotAboveDark {
                            path: path.to_path_buf(),
                            column: i % width,
                            row: i / width,
                            flat: c,
                            dark: d,
                        });
                    }
                    signal.push(f64::from(c) - f64::from(d));
                }
                let mean = signal.iter().sum::<f64>() / signal.len() as f64;
                Some(signal.iter().map(|&s| (mean / s) as f32).collect())
            }
        };
        Ok(Some(Correction {
            width,
            height,
            dark: dark.map(|(d, _)| d.counts().to_vec()),
            gain,
            source: source.to_path_buf(),
        }))
    }

    /// Read the dark and flat frames (each the mean of its stack's frames) and make
    /// the correction.
    pub fn open(
        dark: Option<&Path>,
        flat: Option<&Path>,
    ) -> Result<Option<Correction>, StackError> {
        let dark_frame = dark.map(mean_frame).transpose()?;
        let flat_frame = flat.map(mean_frame).transpose()?;
        Correction::new(dark_frame.as_ref().zip(dark), flat_frame.as_ref().zip(flat))
    }

    /// Correct `frame` (frame number `index` of the stack file `path`, for errors).
    pub fn apply(&self, frame: Frame, path: &Path, index: usize) -> Result<Frame, StackError> {
        if (frame.width(), frame.height()) != (self.width, self.height) {
            return Err(StackError::SizeMismatch {
                path: path.to_path_buf(),
                frame: index,
                width: frame.width(),
                height: frame.height(),
                expected_width: self.width,
                expected_height: self.height,
            });
        }
        let (width, height) = (frame.width(), frame.height());
        let mut counts = frame.into_counts();
        if let Some(dark) = &self.dark {
            counts.iter_mut().zip(dark).for_each(|(c, d)| *c -= d);
        }
        if let Some(gain) = &self.gain {
            counts.iter_mut().zip(gain).for_each(|(c, g)| *c *= g);
        }
        Frame::new(width, height, counts).map_err(|e| StackError::Corrupt {
            path: self.source.clone(),
            frame: index,
            message: e.to_string(),
        })
    }
}

/// The pixel-wise mean of every frame of the stack at `path`.
fn mean_frame(path: &Path) -> Result<Frame, StackError> {
    let mut sum: Vec<f64> = Vec::new();
    let mut size = (0, 0);
    let mut n = 0usize;
    for frame in Stack::open(path)?.frames() {
        let frame = frame?;
        if n == 0 {
            size = (frame.width(), frame.height());
            sum = vec![0.0; frame.counts().len()];
        }
        sum.iter_mut()
            .zip(frame.counts())
            .for_each(|(s, &c)| *s += f64::from(c));
        n += 1;
    }
    let counts = sum.iter().map(|s| (s / n as f64) as f32).collect();
    Frame::new(size.0, size.1, counts).map_err(|e| StackError::Corrupt {
        path: path.to_path_buf(),
        frame: 0,
        message: e.to_string(),
    })
}
