//! Measuring a stream of frames in parallel chunks, in order.

use std::collections::VecDeque;

use super::{measure_frame, FrameMeasurement, MeasureConfig, MeasureError, StreamError};
use crate::images::Frame;

/// Measures a stream of frames in order, `2 × threads` frames at a time in parallel
/// (bounded memory); frame `i` gets `frame = i` and, with
/// [`MeasureConfig::frame_interval_s`], `t_s = i · interval`. Same results whatever the
/// thread count.
pub fn measure_frames<'a, I, E>(
    frames: I,
    config: &'a MeasureConfig,
) -> MeasuredFrames<'a, I::IntoIter, E>
where
    I: IntoIterator<Item = Result<Frame, E>>,
    E: std::error::Error + Send + 'static,
{
    MeasuredFrames {
        frames: frames.into_iter(),
        config,
        ready: VecDeque::new(),
        next: 0,
    }
}

/// The iterator of [`measure_frames`].
pub struct MeasuredFrames<'a, I, E: std::error::Error + 'static> {
    frames: I,
    config: &'a MeasureConfig,
    ready: VecDeque<Result<FrameMeasurement, StreamError<E>>>,
    next: usize,
}

impl<I, E> Iterator for MeasuredFrames<'_, I, E>
where
    I: Iterator<Item = Result<Frame, E>>,
    E: std::error::Error + Send + 'static,
{
    type Item = Result<FrameMeasurement, StreamError<E>>;

    fn next(&mut self) -> Option<Self::Item> {
        use rayon::prelude::*;
        if self.ready.is_empty() {
            let chunk = 2 * rayon::current_num_threads().max(1);
            let batch: Vec<(usize, Result<Frame, E>)> = self
                .frames
                .by_ref()
                .take(chunk)
                .map(|f| {
                    self.next += 1;
                    (self.next - 1, f)
                })
                .collect();
            let config = self.config;
            let results: Vec<Result<FrameMeasurement, StreamError<E>>> = batch
                .into_par_iter()
                .map(|(i, f)| match f {
                    Err(source) => Err(StreamError::Read { frame: i, source }),
                    Ok(frame) => measure_frame(&frame, config)
                        .map(|mut m| {
                            m.frame = i;
                            m.t_s = config.frame_interval_s.map(|dt| dt * i as f64);
                            m
                        })
                        .map_err(|e| {
                            StreamError::Measure(MeasureError {
                                frame: Some(i),
                                kind: e.kind,
                            })
                        }),
                })
                .collect();
            self.ready.extend(results);
        }
        self.ready.pop_front()
    }
}
