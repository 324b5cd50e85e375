//! The figures of poroslide, shared by the `poroslide` command line and the Python
//! bindings so that both draw the same pictures: the paper's figures ([`figures`],
//! with the model comparison of [`compare_figure`]) drawn with the small plotting
//! API of [`plot`] (plotters, bundled font). The data come from library calls; this
//! crate chooses parameters and samples and describes what to draw; [`overlay`] draws
//! what an image measurement found over its frame.

pub mod compare_figure;
pub mod figures;
pub mod overlay;
pub mod plot;

use plot::Figure;

/// One figure: its file stem, caption and drawing.
pub struct Made {
    pub name: &'static str,
    pub title: &'static str,
    pub caption: String,
    pub figure: Figure,
}

/// Sizes of the runs: full quality or the small runs the tests use.
#[derive(Debug, Clone, Copy)]
pub struct Quality {
    pub quick: bool,
}

impl Quality {
    /// `full` samples at full quality, `quick` in the quick runs.
    fn n(&self, full: usize, quick: usize) -> usize {
        if self.quick {
            quick
        } else {
            full
        }
    }
}
