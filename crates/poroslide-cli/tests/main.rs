//! The integration tests of the `poroslide` binary as one test binary (each linked
//! binary costs build time): the real binary as a user runs it, one module per file
//! of this directory.

mod cli;
mod common;
mod context;
mod extremes;
mod figures;
mod fit;
mod images;
mod interfacial;
mod models;
mod regressions;
