//! One grey-level image, as the camera recorded it.

use thiserror::Error;

/// A frame's pixels do not make an image.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum FrameError {
    /// Zero width or height, or more pixels than memory can address.
    #[error("invalid frame size {width} x {height}: expected both at least 1")]
    InvalidSize { width: usize, height: usize },
    /// The pixel buffer does not hold `width × height` values.
    #[error("a {width} x {height} frame needs {expected} pixels, got {actual}")]
    WrongLength {
        width: usize,
        height: usize,
        expected: usize,
        actual: usize,
    },
    /// A pixel is NaN or infinite.
    #[error("pixel ({column}, {row}) is not a finite number")]
    NonFinite { column: usize, row: usize },
}

/// A grey-level image in camera counts (raw digital numbers, not normalized), stored
/// row-major: pixel `(column, row)` is `counts[row * width + column]`. Column grows to
/// the right and row downwards, as in the stored file.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    width: usize,
    height: usize,
    counts: Vec<f32>,
}

impl Frame {
    /// A frame of `width × height` pixels from row-major `counts`, every one finite.
    pub fn new(width: usize, height: usize, counts: Vec<f32>) -> Result<Self, FrameError> {
        let expected = width
            .checked_mul(height)
            .filter(|_| width > 0 && height > 0)
            .ok_or(FrameError::InvalidSize { width, height })?;
        if counts.len() != expected {
            return Err(FrameError::WrongLength {
                width,
                height,
                expected,
                actual: counts.len(),
            });
        }
        // All-ones exponent bits are the infinities and NaNs: an OR over the frame,
        // without a branch a pixel, then the position only when there is one.
        let non_finite = counts.iter().fold(0u32, |any, c| {
            any | u32::from((c.to_bits() >> 23) & 0xff == 0xff)
        });
        if let Some(i) = (non_finite != 0)
            .then(|| counts.iter().position(|c| !c.is_finite()))
            .flatten()
        {
            return Err(FrameError::NonFinite {
                column: i % width,
                row: i / width,
            });
        }
        Ok(Frame {
            width,
            height,
            counts,
        })
    }

    /// Width in pixels (number of columns).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in pixels (number of rows).
    pub fn height(&self) -> usize {
        self.height
    }

    /// The pixels, row-major.
    pub fn counts(&self) -> &[f32] {
        &self.counts
    }

    /// The pixel at `(column, row)`, `None` outside the frame.
    pub fn get(&self, column: usize, row: usize) -> Option<f32> {
        (column < self.width && row < self.height).then(|| self.counts[row * self.width + column])
    }

    /// The pixels, row-major, given back.
    pub fn into_counts(self) -> Vec<f32> {
        self.counts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_refuses_a_buffer_of_the_wrong_length() {
        assert!(matches!(
            Frame::new(3, 2, vec![0.0; 5]),
            Err(FrameError::WrongLength {
                expected: 6,
                actual: 5,
                ..
            })
        ));
        assert!(matches!(
            Frame::new(0, 2, vec![]),
            Err(FrameError::InvalidSize { .. })
        ));
    }

    #[test]
    fn a_frame_names_its_first_non_finite_pixel() {
        let mut counts = vec![1.0; 6];
        counts[4] = f32::NAN;
        assert_eq!(
            Frame::new(3, 2, counts),
            Err(FrameError::NonFinite { column: 1, row: 1 })
        );
    }

    #[test]
    fn pixels_are_row_major() {
        let f = Frame::new(3, 2, vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!(f.get(2, 1), Some(5.0));
        assert_eq!(f.get(1, 0), Some(1.0));
        assert_eq!(f.get(3, 0), None);
    }
}
