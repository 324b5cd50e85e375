//! The part of the `poroslide` command line that the Python bindings share, so that
//! both read the same files: the experiment and campaign TOML schemas ([`schema`]).
//! Everything else of the CLI (argument parsing, output formatting) stays in the
//! binary; the figures are the crate `poroslide-figures`.

pub mod schema;
