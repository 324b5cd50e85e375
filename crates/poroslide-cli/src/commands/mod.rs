//! One module per subcommand, each with a `run` function called from `main`'s
//! dispatch; helpers shared by several commands are in [`common`].

pub mod common;
pub mod compare;
pub mod describe;
pub mod field;
pub mod figures;
pub mod fit;
pub mod friction;
pub mod images;
pub mod indent;
pub mod run;
pub mod slide;
pub mod steady;
pub mod stiction_map;
pub mod synth;
