//! `poroslide figures`: regenerate the model side of the paper's figures; the
//! figure definitions live in [`poroslide_figures::figures`].

use super::common::progress;
use crate::figures;

/// Run `poroslide figures`.
pub fn run(dir: &std::path::Path, data: bool, quick: bool, dpi: u32) -> anyhow::Result<()> {
    let (bar, tick) = progress(figures::STEPS);
    bar.set_message("figures");
    let made = figures::make_all(figures::Quality { quick }, &tick)?;
    bar.set_message("writing");
    let written = figures::write_all(&made, dir, data, dpi)?;
    bar.finish_and_clear();
    println!(
        "wrote {} figures ({} files) to {}; captions in {}",
        made.len(),
        written.len(),
        dir.display(),
        dir.join("index.md").display()
    );
    Ok(())
}
