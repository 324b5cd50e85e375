//! Reading and writing image stacks: multi-page TIFF, folders or globs of TIFF or PNG
//! frames, streamed one frame at a time; dark- and flat-frame correction.
//!
//! A stack is opened from a path ([`Stack::open`]):
//! - a file: every page of a TIFF, or the one image of a PNG;
//! - a folder: every `.tif`, `.tiff` and `.png` file in it (not in subfolders);
//! - a glob pattern (`frames/img_*.tif`, any of `* ? [`): the files it matches.
//!
//! Files of a folder or glob are taken in **natural order** of their names: runs of
//! digits compare as numbers, so `frame_2.tif` comes before `frame_10.tif` (and
//! `frame_02` equals `frame_2` as a number; the names then break the tie), the rest
//! compares character by character. Each file may itself hold several pages.
//!
//! Frames are decoded as they are asked for ([`Stack::frames`]), so a stack of
//! thousands of frames is read in the memory of one frame. Every frame must have the
//! size of the first. Pixels are grey levels: 8- or 16-bit unsigned samples (12-bit
//! camera data in 16-bit containers are read as they are); colour (RGB, palette),
//! alpha, float or signed samples are refused with the advice to convert the images
//! to 8- or 16-bit grey, rather than guessed at: an interference image's intensity is
//! a physical signal, and a luminance mix of colour channels is not it. The format is
//! recognised by the file's content, not its extension.

mod correction;
mod decode;
mod measured;
mod source;
mod write;

use std::cmp::Ordering;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

use thiserror::Error;

pub use correction::Correction;
pub use decode::{FileFrames, MAX_FRAME_PIXELS};
pub use measured::{contour_rows, measure_stack, ContourRow, StackMeasurement};
pub use source::{corrected_frames, FrameTimes, StackSource};
pub use write::{write_png, write_tiff_stack, PngDepth, TiffStackWriter};

use super::Frame;

/// What went wrong reading or writing a stack; every variant names the file and,
/// where it applies, the frame (0-based, counted over the whole stack).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum StackError {
    /// The path (file or folder) does not exist.
    #[error("{path}: no such file or folder")]
    Missing { path: PathBuf },
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The glob pattern is malformed.
    #[error("'{pattern}': not a valid file pattern: {message}")]
    BadPattern { pattern: String, message: String },
    /// The glob pattern matches no file.
    #[error("'{pattern}': no file matches the pattern")]
    NoMatch { pattern: String },
    /// A folder with no TIFF or PNG file in it.
    #[error("{path}: the folder holds no .tif, .tiff or .png file")]
    Empty { path: PathBuf },
    /// A file that is neither TIFF nor PNG.
    #[error("{path}: not a TIFF or PNG file")]
    NotAnImage { path: PathBuf },
    /// The file is truncated or its structure is broken.
    #[error("{path}, frame {frame}: truncated or corrupt image: {message}")]
    Corrupt {
        path: PathBuf,
        frame: usize,
        message: String,
    },
    /// A pixel format other than 8- or 16-bit unsigned grey.
    #[error("{path}, frame {frame}: unsupported pixel format ({format}); convert the images to 8- or 16-bit grey")]
    Unsupported {
        path: PathBuf,
        frame: usize,
        format: String,
    },
    /// A frame larger than the readers take.
    #[error(
        "{path}, frame {frame}: the image ({width} x {height}) is larger than {max_pixels} pixels"
    )]
    TooLarge {
        path: PathBuf,
        frame: usize,
        width: usize,
        height: usize,
        max_pixels: usize,
    },
    /// A frame whose size differs from the stack's first frame (or from the stack a
    /// dark or flat frame corrects).
    #[error("{path}, frame {frame}: {width} x {height} pixels, but the stack's frames are {expected_width} x {expected_height}")]
    SizeMismatch {
        path: PathBuf,
        frame: usize,
        width: usize,
        height: usize,
        expected_width: usize,
        expected_height: usize,
    },
    /// A flat frame with a pixel at or below the dark level.
    #[error("{path}: the flat frame at pixel ({column}, {row}) is {flat} counts, not above the dark level {dark}")]
    FlatNotAboveDark {
        path: PathBuf,
        column: usize,
        row: usize,
        flat: f32,
        dark: f32,
    },
    /// A stack to write with no frame in it.
    #[error("{path}: no frame to write")]
    NothingToWrite { path: PathBuf },
    /// More frames than frame times.
    #[error("the stack has at least {frames} frames but {times} frame times were given")]
    TooManyFrames { frames: usize, times: usize },
    /// A frame interval that is not a positive time (or a start that is not finite).
    #[error("frame interval {interval_s} s from {start_s} s: expected a positive interval and a finite start")]
    BadFrameInterval { start_s: f64, interval_s: f64 },
    /// The frame-times file cannot be read.
    #[error("frame times: {0}")]
    FrameTimesFile(#[source] crate::DataError),
    /// The frame-times file does not give one time per frame.
    #[error("{path}: {times} times for a stack of {frames} frames; give one time per frame")]
    FrameTimesCount {
        path: PathBuf,
        times: usize,
        frames: usize,
    },
    /// No frame of the stack could be measured.
    #[error("{path}: none of its {frames} frames could be measured{}", first_failure.as_ref().map_or_else(String::new, |e| format!(" (the first: {e})")))]
    NothingMeasured {
        path: PathBuf,
        frames: usize,
        first_failure: Option<String>,
    },
    /// The image encoder failed.
    #[error("{path}, frame {frame}: cannot encode the image: {message}")]
    Encode {
        path: PathBuf,
        frame: usize,
        message: String,
    },
}

/// An opened image stack: which files, in which order. Nothing is decoded until
/// [`Stack::frames`] is iterated.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Stack {
    files: Vec<PathBuf>,
}

impl Stack {
    /// The stack at `path`: a file (TIFF pages or one PNG), a folder of TIFF/PNG
    /// files, or a glob pattern; files in natural order of their names (module doc).
    pub fn open(path: impl AsRef<Path>) -> Result<Stack, StackError> {
        let path = path.as_ref();
        let text = path.to_string_lossy();
        let files = if path.is_dir() {
            let mut files = Vec::new();
            let entries = std::fs::read_dir(path).map_err(|e| StackError::Io {
                path: path.to_path_buf(),
                source: e,
            })?;
            for entry in entries {
                let entry = entry.map_err(|e| StackError::Io {
                    path: path.to_path_buf(),
                    source: e,
                })?;
                let file = entry.path();
                if file.is_file() && has_image_extension(&file) {
                    files.push(file);
                }
            }
            if files.is_empty() {
                return Err(StackError::Empty {
                    path: path.to_path_buf(),
                });
            }
            files
        } else if path.exists() {
            vec![path.to_path_buf()]
        } else if text.contains(['*', '?', '[']) {
            let pattern = text.into_owned();
            let matches = glob::glob(&pattern).map_err(|e| StackError::BadPattern {
                pattern: pattern.clone(),
                message: e.to_string(),
            })?;
            let mut files = Vec::new();
            for m in matches {
                let file = m.map_err(|e| StackError::Io {
                    path: e.path().to_path_buf(),
                    source: std::io::Error::new(e.error().kind(), e.error().to_string()),
                })?;
                if file.is_file() {
                    files.push(file);
                }
            }
            if files.is_empty() {
                return Err(StackError::NoMatch { pattern });
            }
            files
        } else {
            return Err(StackError::Missing {
                path: path.to_path_buf(),
            });
        };
        Ok(Stack::from_files(files))
    }

    /// A stack of these files, taken in natural order of their names.
    pub fn from_files(mut files: Vec<PathBuf>) -> Stack {
        files.sort_by(|a, b| natural_order(&a.to_string_lossy(), &b.to_string_lossy()));
        Stack { files }
    }

    /// The files, in the order their frames come.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }

    /// The number of frames, counted without decoding pixels: the number of files,
    /// plus the extra pages of multi-page TIFFs (their directories are walked).
    pub fn frame_count(&self) -> Result<usize, StackError> {
        let mut total = 0;
        for file in &self.files {
            total += open_file(file, total)?.count()?;
        }
        Ok(total)
    }

    /// The frames, decoded one at a time, each checked to have the first one's size.
    /// After an error the iterator ends.
    pub fn frames(&self) -> Frames {
        Frames {
            files: self.files.clone().into_iter(),
            current: None,
            next_index: 0,
            size: None,
            failed: false,
        }
    }
}

/// The streaming iterator over a [`Stack`]'s frames (one file open at a time).
pub struct Frames {
    files: std::vec::IntoIter<PathBuf>,
    current: Option<(PathBuf, FileFrames<BufReader<File>>)>,
    next_index: usize,
    size: Option<(usize, usize)>,
    failed: bool,
}

impl Frames {
    fn next_frame(&mut self) -> Option<Result<Frame, StackError>> {
        loop {
            if let Some((path, file)) = &mut self.current {
                match file.next() {
                    Some(Ok(frame)) => {
                        let path = path.clone();
                        return Some(self.check_size(path, frame));
                    }
                    Some(Err(e)) => return Some(Err(e)),
                    None => self.current = None,
                }
            }
            let path = self.files.next()?;
            match open_file(&path, self.next_index) {
                Ok(frames) => self.current = Some((path, frames)),
                Err(e) => return Some(Err(e)),
            }
        }
    }

    fn check_size(&self, path: PathBuf, frame: Frame) -> Result<Frame, StackError> {
        let size = (frame.width(), frame.height());
        match self.size {
            Some(expected) if expected != size => Err(StackError::SizeMismatch {
                path,
                frame: self.next_index,
                width: size.0,
                height: size.1,
                expected_width: expected.0,
                expected_height: expected.1,
            }),
            _ => Ok(frame),
        }
    }
}

impl Iterator for Frames {
    type Item = Result<Frame, StackError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        let item = self.next_frame()?;
        match &item {
            Ok(frame) => {
                self.size.get_or_insert((frame.width(), frame.height()));
                self.next_index += 1;
            }
            Err(_) => self.failed = true,
        }
        Some(item)
    }
}

/// Open one image file for decoding; its first frame is frame `first_index`.
fn open_file(path: &Path, first_index: usize) -> Result<FileFrames<BufReader<File>>, StackError> {
    let file = File::open(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            StackError::Missing {
                path: path.to_path_buf(),
            }
        } else {
            StackError::Io {
                path: path.to_path_buf(),
                source: e,
            }
        }
    })?;
    FileFrames::new(BufReader::new(file), path, first_index)
}

/// Every frame of the image file in `bytes` (a TIFF's pages or a PNG), named `name`
/// in errors: the readers of [`Stack`] on a buffer (for tests and fuzzing).
pub fn decode_bytes(bytes: &[u8], name: &str) -> Result<Vec<Frame>, StackError> {
    FileFrames::new(std::io::Cursor::new(bytes), Path::new(name), 0)?.collect()
}

fn has_image_extension(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| matches!(e.to_ascii_lowercase().as_str(), "tif" | "tiff" | "png"))
}

/// Natural order of names: digit runs compare by value (then by length, so that
/// `02` sorts after `2` deterministically), everything else by character.
fn natural_order(a: &str, b: &str) -> Ordering {
    let (mut a, mut b) = (a.chars().peekable(), b.chars().peekable());
    loop {
        match (a.peek().copied(), b.peek().copied()) {
            (None, None) => return Ordering::Equal,
            (None, Some(_)) => return Ordering::Less,
            (Some(_), None) => return Ordering::Greater,
            (Some(x), Some(y)) if x.is_ascii_digit() && y.is_ascii_digit() => {
                let take = |it: &mut std::iter::Peekable<std::str::Chars>| {
                    let mut run = String::new();
                    while let Some(c) = it.next_if(char::is_ascii_digit) {
                        run.push(c);
                    }
                    run
                };
                let (ra, rb) = (take(&mut a), take(&mut b));
                let (ta, tb) = (ra.trim_start_matches('0'), rb.trim_start_matches('0'));
                let by_value = ta.len().cmp(&tb.len()).then_with(|| ta.cmp(tb));
                let order = by_value.then_with(|| ra.len().cmp(&rb.len()));
                if order != Ordering::Equal {
                    return order;
                }
            }
            (Some(x), Some(y)) => {
                if x != y {
                    return x.cmp(&y);
                }
                a.next();
                b.next();
            }
        }
    }
}

#[cfg(test)]
mod tests;
