//! Contact images (RICM, MODEL.md §12): from pictures of the contact to the contact
//! radius `a(t)` and the contact line, and back (synthetic stacks rendered through the
//! same optics).
//!
//! | module | what | MODEL.md |
//! |---|---|---|
//! | [`optics`] | layers, reflectance `R(h)`, spectrum and aperture | §12 |
//! | [`synth`] | synthetic stacks with ground truth | §12 |
//! | [`simulated`] | the simulated experiment a synthetic stack shows | §5, §7, §10 |
//! | [`measure`] | apex, front radius, rear radius, contact line per frame | §12 |
//! | [`stack`] | reading and writing image stacks (TIFF, PNG) | — |

pub mod measure;
pub mod optics;
pub mod simulated;
pub mod stack;
pub mod synth;

mod frame;

pub use frame::{Frame, FrameError};
