//! Regenerates the checked-in ζ table of the default discretization,
//! `crates/poroslide/data/shape_table.bin`:
//!
//! ```sh
//! cargo run --release -p poroslide --example shape_table
//! ```
//!
//! The test `checked_in_table_matches_a_fresh_build` fails when the file and a fresh
//! build disagree (after a change of the shape solver or of the defaults).
use poroslide::{numerical::NumericalModel, NumericalConfig};

fn main() {
    // A fresh build: `interpolate` with a key that differs from the checked-in one
    // only if the file is stale, so build explicitly from the solver.
    let bytes = NumericalModel::fresh_table_bytes(&NumericalConfig::default())
        .expect("the default discretization builds");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/shape_table.bin");
    std::fs::write(&path, &bytes).expect("write the table");
    eprintln!("wrote {} ({} bytes)", path.display(), bytes.len());
    let model = NumericalModel::new(NumericalConfig::default()).unwrap();
    for (lo, hi, degree) in model.table_panels() {
        eprintln!("  panel [{lo}, {hi}]: degree {degree}");
    }
}
