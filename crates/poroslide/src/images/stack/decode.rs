//! Decoding the frames of one image file (a multi-page TIFF or a PNG) from any
//! `Read + Seek` source, one frame at a time, within fixed memory limits.

use std::io::{BufRead, Read, Seek};
use std::path::{Path, PathBuf};

use tiff::decoder::{Decoder as TiffDecoder, DecodingResult, Limits as TiffLimits};
use tiff::ColorType as TiffColor;

use super::StackError;
use crate::images::Frame;

/// The largest frame the readers decode, in pixels (64 Mpx: 8192 × 8192). A file
/// that declares more is refused before anything is allocated for it, so a hostile
/// header cannot make the readers allocate unbounded memory.
pub const MAX_FRAME_PIXELS: usize = 1 << 26;

/// Bytes of one decoded frame at 16 bits per pixel, the largest the readers take.
const MAX_FRAME_BYTES: usize = MAX_FRAME_PIXELS * 2;

/// Which container a file is, from its first bytes (not from its name).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Container {
    Tiff,
    Png,
}

impl Container {
    /// The container of a file starting with `magic`, `None` if it is neither.
    pub(super) fn sniff(magic: &[u8]) -> Option<Container> {
        if magic.starts_with(b"II*\0")
            || magic.starts_with(b"MM\0*")
            || magic.starts_with(b"II+\0")
            || magic.starts_with(b"MM\0+")
        {
            Some(Container::Tiff)
        } else if magic.starts_with(b"\x89PNG\r\n\x1a\n") {
            Some(Container::Png)
        } else {
            None
        }
    }
}

/// The frames of one image file, decoded one at a time: every page of a TIFF
/// (8- or 16-bit unsigned grey, any bit depth up to 16 in its container, e.g. 12-bit
/// camera data in 16-bit samples; uncompressed, LZW or Deflate), or the one image of
/// a PNG (8- or 16-bit grey). Counts are the stored integers as `f32`, exactly.
///
/// Frame indices in errors count from `first_index` (the position of the file's first
/// frame in its stack), 0-based.
pub struct FileFrames<R: BufRead + Seek> {
    path: PathBuf,
    next_index: usize,
    state: State<R>,
}

enum State<R: BufRead + Seek> {
    /// A TIFF whose current page is the next frame to decode.
    Tiff(Box<TiffDecoder<R>>),
    /// A PNG not yet decoded.
    Png(R),
    /// The next frame cannot be reached: this error, then nothing.
    Failed(StackError),
    /// Every frame given, or an error ended the file.
    Done,
}

impl<R: BufRead + Seek> FileFrames<R> {
    /// Start decoding `reader`, a TIFF or PNG file named `path` (for errors), whose
    /// first frame is frame `first_index` of its stack. Fails on a file that is
    /// neither, or whose TIFF header cannot be read.
    pub fn new(mut reader: R, path: &Path, first_index: usize) -> Result<Self, StackError> {
        let mut magic = [0u8; 8];
        let read = read_up_to(&mut reader, &mut magic).map_err(|e| StackError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        reader.rewind().map_err(|e| StackError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        let corrupt = |message: String| StackError::Corrupt {
            path: path.to_path_buf(),
            frame: first_index,
            message,
        };
        let state = match Container::sniff(&magic[..read]) {
            Some(Container::Tiff) => {
                let decoder = TiffDecoder::new(reader)
                    .map_err(|e| corrupt(e.to_string()))?
                    .with_limits(tiff_limits());
                State::Tiff(Box::new(decoder))
            }
            Some(Container::Png) => State::Png(reader),
            None => {
                return Err(StackError::NotAnImage {
                    path: path.to_path_buf(),
                })
            }
        };
        Ok(FileFrames {
            path: path.to_path_buf(),
            next_index: first_index,
            state,
        })
    }

    /// Count the frames left without decoding their pixels (walks the TIFF's
    /// directories; a PNG has one). Consumes the reader.
    pub fn count(self) -> Result<usize, StackError> {
        match self.state {
            State::Done => Ok(0),
            State::Failed(e) => Err(e),
            State::Png(_) => Ok(1),
            State::Tiff(mut decoder) => {
                let mut n = 1usize;
                while decoder.more_images() {
                    decoder.next_image().map_err(|e| StackError::Corrupt {
                        path: self.path.clone(),
                        frame: self.next_index + n,
                        message: e.to_string(),
                    })?;
                    n += 1;
                }
                Ok(n)
            }
        }
    }

    fn tiff_frame(&mut self, decoder: &mut TiffDecoder<R>) -> Result<Frame, StackError> {
        let frame = self.next_index;
        let corrupt = |message: String| StackError::Corrupt {
            path: self.path.clone(),
            frame,
            message,
        };
        let color = decoder.colortype().map_err(|e| corrupt(e.to_string()))?;
        match color {
            TiffColor::Gray(bits) if bits <= 16 => {}
            other => {
                return Err(StackError::Unsupported {
                    path: self.path.clone(),
                    frame,
                    format: format!("TIFF {other:?}"),
                })
            }
        }
        let (width, height) = decoder.dimensions().map_err(|e| corrupt(e.to_string()))?;
        let (width, height) = self.checked_size(frame, width, height)?;
        let data = decoder.read_image().map_err(|e| match e {
            tiff::TiffError::UnsupportedError(u) => StackError::Unsupported {
                path: self.path.clone(),
                frame,
                format: format!("TIFF {u}"),
            },
            tiff::TiffError::LimitsExceeded => self.too_large(frame, width, height),
            e => corrupt(e.to_string()),
        })?;
        let counts: Vec<f32> = match data {
            DecodingResult::U8(v) => v.into_iter().map(f32::from).collect(),
            DecodingResult::U16(v) => v.into_iter().map(f32::from).collect(),
            other => {
                return Err(StackError::Unsupported {
                    path: self.path.clone(),
                    frame,
                    format: format!("TIFF samples {}", sample_kind(&other)),
                })
            }
        };
        self.frame(frame, width, height, counts)
    }

    fn png_frame(&mut self, reader: R) -> Result<Frame, StackError> {
        let frame = self.next_index;
        let corrupt = |message: String| StackError::Corrupt {
            path: self.path.clone(),
            frame,
            message,
        };
        // The decoder's own limit caps what it allocates for chunks and rows; the
        // frame buffer below is sized only after the header's size was checked.
        let decoder = png::Decoder::new_with_limits(
            reader,
            png::Limits {
                bytes: MAX_FRAME_BYTES + (1 << 20),
            },
        );
        let mut png = decoder.read_info().map_err(|e| match e {
            png::DecodingError::LimitsExceeded => self.too_large(frame, 0, 0),
            e => corrupt(e.to_string()),
        })?;
        let (color, depth, width, height) = {
            let info = png.info();
            (info.color_type, info.bit_depth, info.width, info.height)
        };
        let bytes_per_pixel = match (color, depth) {
            (png::ColorType::Grayscale, png::BitDepth::Eight) => 1,
            (png::ColorType::Grayscale, png::BitDepth::Sixteen) => 2,
            (c, d) => {
                return Err(StackError::Unsupported {
                    path: self.path.clone(),
                    frame,
                    format: format!("PNG {c:?} at {} bits", d as u8),
                })
            }
        };
        let (width, height) = self.checked_size(frame, width, height)?;
        let mut buffer = vec![0u8; width * height * bytes_per_pixel];
        png.next_frame(&mut buffer)
            .map_err(|e| corrupt(e.to_string()))?;
        let counts: Vec<f32> = if bytes_per_pixel == 1 {
            buffer.into_iter().map(f32::from).collect()
        } else {
            buffer
                .chunks_exact(2)
                .map(|b| f32::from(u16::from_be_bytes([b[0], b[1]])))
                .collect()
        };
        self.frame(frame, width, height, counts)
    }

    /// The header's size as `usize`, refused above [`MAX_FRAME_PIXELS`] or when empty.
    fn checked_size(
        &self,
        frame: usize,
        width: u32,
        height: u32,
    ) -> Result<(usize, usize), StackError> {
        let (w, h) = (width as usize, height as usize);
        match w.checked_mul(h) {
            Some(0) => Err(StackError::Corrupt {
                path: self.path.clone(),
                frame,
                message: format!("the image is {w} x {h} pixels"),
            }),
            Some(n) if n <= MAX_FRAME_PIXELS => Ok((w, h)),
            _ => Err(self.too_large(frame, w, h)),
        }
    }

    fn too_large(&self, frame: usize, width: usize, height: usize) -> StackError {
        StackError::TooLarge {
            path: self.path.clone(),
            frame,
            width,
            height,
            max_pixels: MAX_FRAME_PIXELS,
        }
    }

    fn frame(
        &self,
        frame: usize,
        width: usize,
        height: usize,
        counts: Vec<f32>,
    ) -> Result<Frame, StackError> {
        Frame::new(width, height, counts).map_err(|e| StackError::Corrupt {
            path: self.path.clone(),
            frame,
            message: e.to_string(),
        })
    }
}

impl<R: BufRead + Seek> Iterator for FileFrames<R> {
    type Item = Result<Frame, StackError>;

    fn next(&mut self) -> Option<Self::Item> {
        let result = match std::mem::replace(&mut self.state, State::Done) {
            State::Done => return None,
            State::Failed(e) => Err(e),
            State::Png(reader) => self.png_frame(reader),
            State::Tiff(mut decoder) => {
                let frame = self.tiff_frame(&mut decoder);
                if frame.is_ok() && decoder.more_images() {
                    // A broken directory after a good frame is the next frame's error.
                    self.state = match decoder.next_image() {
                        Ok(()) => State::Tiff(decoder),
                        Err(e) => State::Failed(StackError::Corrupt {
                            path: self.path.clone(),
                            frame: self.next_index + 1,
                            message: e.to_string(),
                        }),
                    };
                }
                frame
            }
        };
        self.next_index += 1;
        Some(result)
    }
}

/// Decoder limits of the TIFF reader: one decoded frame at most [`MAX_FRAME_BYTES`]
/// (any sample type), 16 MiB of compressed data per strip, 1 MiB per tag value.
fn tiff_limits() -> TiffLimits {
    let mut limits = TiffLimits::default();
    limits.decoding_buffer_size = MAX_FRAME_BYTES;
    limits.intermediate_buffer_size = 16 << 20;
    limits.ifd_value_size = 1 << 20;
    limits
}

fn sample_kind(d: &DecodingResult) -> &'static str {
    match d {
        DecodingResult::U8(_) => "8-bit unsigned",
        DecodingResult::U16(_) => "16-bit unsigned",
        DecodingResult::U32(_) => "32-bit unsigned",
        DecodingResult::U64(_) => "64-bit unsigned",
        DecodingResult::F16(_) => "16-bit float",
        DecodingResult::F32(_) => "32-bit float",
        DecodingResult::F64(_) => "64-bit float",
        DecodingResult::I8(_) => "8-bit signed",
        DecodingResult::I16(_) => "16-bit signed",
        DecodingResult::I32(_) => "32-bit signed",
        DecodingResult::I64(_) => "64-bit signed",
    }
}

/// Read as many bytes as there are, up to `buf.len()`.
fn read_up_to<R: Read>(reader: &mut R, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut filled = 0;
    while filled < buf.len() {
        match reader.read(&mut buf[filled..]) {
            Ok(0) => break,
            Ok(n) => filled += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(filled)
}
