//! Writing frames: a multi-page 16-bit grey TIFF, streamed frame by frame, and
//! single 8- or 16-bit grey PNGs.
//!
//! Counts are stored as a camera's converter would: rounded to the nearest integer
//! and clipped to the bit depth's range (0–255 or 0–65535). Integer counts in range
//! are therefore written exactly, and read back bit for bit.

use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

use tiff::encoder::{colortype::Gray16, TiffEncoder};

use super::StackError;
use crate::images::Frame;

/// Round and clip a count to `0..=max`.
fn quantize(count: f32, max: f32) -> f32 {
    count.round().clamp(0.0, max)
}

/// A multi-page 16-bit grey TIFF written one frame at a time (uncompressed, one
/// strip per page as the encoder chooses): each [`push`](Self::push) appends a page,
/// so a long stack is written in the memory of one frame.
pub struct TiffStackWriter<W: Write + Seek> {
    path: PathBuf,
    encoder: TiffEncoder<W>,
    frames: usize,
    buffer: Vec<u16>,
}

impl TiffStackWriter<File> {
    /// A writer creating (or replacing) the file at `path`. The file is not buffered
    /// in user space: the encoder seeks back to link every page, which would flush a
    /// buffer anyway, and pixel data goes out in one write per page.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, StackError> {
        let path = path.as_ref();
        let file = File::create(path).map_err(|e| StackError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        TiffStackWriter::new(file, path)
    }
}

impl<W: Write + Seek> TiffStackWriter<W> {
    /// A writer on `writer`, named `path` in errors.
    pub fn new(writer: W, path: &Path) -> Result<Self, StackError> {
        let encoder = TiffEncoder::new(writer).map_err(|e| StackError::Encode {
            path: path.to_path_buf(),
            frame: 0,
            message: e.to_string(),
        })?;
        Ok(TiffStackWriter {
            path: path.to_path_buf(),
            encoder,
            frames: 0,
            buffer: Vec::new(),
        })
    }

    /// Append `frame` as the next page (counts rounded and clipped to 0–65535).
    pub fn push(&mut self, frame: &Frame) -> Result<(), StackError> {
        let encode = |message: String| StackError::Encode {
            path: self.path.clone(),
            frame: self.frames,
            message,
        };
        let width = u32::try_from(frame.width()).map_err(|e| encode(e.to_string()))?;
        let height = u32::try_from(frame.height()).map_err(|e| encode(e.to_string()))?;
        self.buffer.clear();
        self.buffer.extend(
            frame
                .counts()
                .iter()
                .map(|&c| quantize(c, f32::from(u16::MAX)) as u16),
        );
        self.encoder
            .write_image::<Gray16>(width, height, &self.buffer)
            .map_err(|e| encode(e.to_string()))?;
        self.frames += 1;
        Ok(())
    }

    /// The number of pages written so far.
    pub fn frames_written(&self) -> usize {
        self.frames
    }

    /// End the stack; fails if no frame was written (an empty TIFF is not valid).
    /// Each page is complete in the file once pushed; this only checks that there
    /// is one.
    pub fn finish(self) -> Result<usize, StackError> {
        if self.frames == 0 {
            return Err(StackError::NothingToWrite { path: self.path });
        }
        Ok(self.frames)
    }
}

/// Write `frames` as a multi-page 16-bit grey TIFF at `path`, streamed (the
/// iterator's frames are encoded as they come); returns the number of pages.
pub fn write_tiff_stack<'a>(
    path: impl AsRef<Path>,
    frames: impl IntoIterator<Item = &'a Frame>,
) -> Result<usize, StackError> {
    let mut writer = TiffStackWriter::create(path)?;
    for frame in frames {
        writer.push(frame)?;
    }
    writer.finish()
}

/// Bit depth of a grey PNG.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PngDepth {
    /// 8 bits, counts 0–255.
    Eight,
    /// 16 bits, counts 0–65535.
    Sixteen,
}

/// Write one frame as a grey PNG at `path` (counts rounded and clipped to the depth).
pub fn write_png(path: impl AsRef<Path>, frame: &Frame, depth: PngDepth) -> Result<(), StackError> {
    let path = path.as_ref();
    let file = File::create(path).map_err(|e| StackError::Io {
        path: path.to_path_buf(),
        source: e,
    })?;
    let mut out = BufWriter::new(file);
    encode_png(&mut out, frame, depth).map_err(|e| StackError::Encode {
        path: path.to_path_buf(),
        frame: 0,
        message: e.to_string(),
    })?;
    out.flush().map_err(|e| StackError::Io {
        path: path.to_path_buf(),
        source: e,
    })
}

/// Encode `frame` as a grey PNG into `out`.
pub(super) fn encode_png<W: Write>(
    out: W,
    frame: &Frame,
    depth: PngDepth,
) -> Result<(), png::EncodingError> {
    let too_large = || png::EncodingError::LimitsExceeded;
    let width = u32::try_from(frame.width()).map_err(|_| too_large())?;
    let height = u32::try_from(frame.height()).map_err(|_| too_large())?;
    let mut encoder = png::Encoder::new(out, width, height);
    encoder.set_color(png::ColorType::Grayscale);
    let data: Vec<u8> = match depth {
        PngDepth::Eight => {
            encoder.set_depth(png::BitDepth::Eight);
            frame
                .counts()
                .iter()
                .map(|&c| quantize(c, 255.0) as u8)
                .collect()
        }
        PngDepth::Sixteen => {
            encoder.set_depth(png::BitDepth::Sixteen);
            frame
                .counts()
                .iter()
                .flat_map(|&c| (quantize(c, 65535.0) as u16).to_be_bytes())
                .collect()
        }
    };
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&data)?;
    writer.finish()
}
