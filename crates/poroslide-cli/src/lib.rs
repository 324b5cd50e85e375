//! The parts of the `poroslide` command line that the Python bindings share, so
//! that both read the same files and draw the same figures: the experiment and
//! campaign TOML schemas ([`schema`]) and the figures ([`figures`], drawn with
//! [`plot`]). Everything else of the CLI (argument parsing, output formatting) stays
//! in the binary.

pub mod compare_figure;
pub mod figures;
pub mod plot;
pub mod schema;
