//! Writing results: CSV with `#` comment lines before the header, JSON, and
//! human-readable numbers with SI prefixes.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use anyhow::Context;
use serde::Serialize;

/// The process's cancellation token, with Ctrl-C (SIGINT) set to trigger it: the
/// long computations given it (the fits, the steady sweeps) poll it and end with
/// their "interrupted" error, which the CLI prints as one line. The handler is
/// installed at the first call, so Ctrl-C ends the process at once (its default)
/// until a computation that polls the token starts; a second Ctrl-C ends it at once
/// too (exit 130).
pub fn interrupt() -> poroslide::Interrupt {
    static TOKEN: std::sync::OnceLock<poroslide::Interrupt> = std::sync::OnceLock::new();
    TOKEN
        .get_or_init(|| {
            let token = poroslide::Interrupt::new();
            let handler = token.clone();
            // without a handler (one could not be installed) Ctrl-C keeps its
            // default action, ending the process
            let _ = ctrlc::set_handler(move || {
                if handler.is_triggered() {
                    std::process::exit(130);
                }
                handler.trigger();
            });
            token
        })
        .clone()
}

/// A progress indicator on stderr that appears only once a job has run for a second
/// (and only on a terminal, as indicatif decides), and the callback that advances it:
/// a bar when the number of steps is known, a spinner counting steps otherwise.
pub fn delayed_progress(
    len: Option<usize>,
    template: &str,
) -> (indicatif::ProgressBar, impl Fn() + Sync) {
    let bar = indicatif::ProgressBar::with_draw_target(
        len.map(|n| n as u64),
        indicatif::ProgressDrawTarget::hidden(),
    );
    if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
        bar.set_style(style.progress_chars("=> "));
    }
    let start = std::time::Instant::now();
    let shown = std::sync::atomic::AtomicBool::new(false);
    let handle = bar.clone();
    let tick = move || {
        handle.inc(1);
        if start.elapsed().as_secs_f64() > 1.0
            && !shown.swap(true, std::sync::atomic::Ordering::Relaxed)
        {
            handle.set_draw_target(indicatif::ProgressDrawTarget::stderr());
        }
    };
    (bar, tick)
}

/// `138e-6, "m"` → `"138.0 µm"`: four significant digits with an SI prefix.
pub fn si(value: f64, unit: &str) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value} {unit}");
    }
    let prefixes = [
        (1e9, "G"),
        (1e6, "M"),
        (1e3, "k"),
        (1.0, ""),
        (1e-3, "m"),
        (1e-6, "µ"),
        (1e-9, "n"),
        (1e-12, "p"),
    ];
    let magnitude = value.abs();
    for (scale, prefix) in prefixes {
        if magnitude >= scale * 0.9995 {
            return format!("{} {prefix}{unit}", significant(value / scale, 4));
        }
    }
    format!("{value:.3e} {unit}")
}

pub use poroslide::limits::significant;

/// Where a time series goes: a file or standard output.
pub fn open_output(path: Option<&Path>) -> anyhow::Result<Box<dyn Write>> {
    Ok(match path {
        Some(p) => Box::new(BufWriter::new(
            File::create(p).with_context(|| format!("cannot write '{}'", p.display()))?,
        )),
        None => Box::new(BufWriter::new(io::stdout().lock())),
    })
}

/// Write `rows` as CSV, preceded by `comments` (each prefixed with `# `).
pub fn write_csv<T: Serialize>(
    out: &mut dyn Write,
    comments: &[String],
    rows: &[T],
) -> anyhow::Result<()> {
    for c in comments {
        writeln!(out, "# {c}")?;
    }
    let mut w = csv::Writer::from_writer(out);
    for r in rows {
        w.serialize(crate::csv_bool::Row01(r))?;
    }
    w.flush()?;
    Ok(())
}

/// Write `rows` and `extra` side by side as one CSV: the columns of `T`, then those
/// of `U` (row `i` of each on line `i`; booleans as 1/0), preceded by `comments`.
pub fn write_csv_side_by_side<T: Serialize, U: Serialize>(
    out: &mut dyn Write,
    comments: &[String],
    rows: &[T],
    extra: &[U],
) -> anyhow::Result<()> {
    anyhow::ensure!(rows.len() == extra.len(), "one extra row per row");
    for c in comments {
        writeln!(out, "# {c}")?;
    }
    for (a, b) in csv_lines(rows)?.iter().zip(csv_lines(extra)?) {
        writeln!(out, "{a},{b}")?;
    }
    Ok(())
}

/// The lines (header first) of `rows` written as CSV.
fn csv_lines<T: Serialize>(rows: &[T]) -> anyhow::Result<Vec<String>> {
    let mut buf = Vec::new();
    {
        let mut w = csv::Writer::from_writer(&mut buf);
        for r in rows {
            w.serialize(crate::csv_bool::Row01(r))?;
        }
        w.flush()?;
    }
    Ok(String::from_utf8(buf)?
        .lines()
        .map(str::to_string)
        .collect())
}

/// Write `rows` as CSV with a leading text column `label` (e.g. the run name):
/// header `label,<fields of T>`, preceded by `comments`.
pub fn write_labelled_csv<T: Serialize>(
    out: &mut dyn Write,
    comments: &[String],
    label: &str,
    rows: &[(&str, &T)],
) -> anyhow::Result<()> {
    for c in comments {
        writeln!(out, "# {c}")?;
    }
    // The field names of T, from a header-writing serialization of one row.
    let mut header = Vec::new();
    if let Some((_, first)) = rows.first() {
        let mut w = csv::Writer::from_writer(&mut header);
        w.serialize(first)?;
        w.flush()?;
    }
    let header = String::from_utf8(header)?;
    let fields = header.lines().next().unwrap_or("");
    writeln!(out, "{label},{fields}")?;
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(out);
    for r in rows {
        w.serialize(crate::csv_bool::Row01(r))?;
    }
    w.flush()?;
    Ok(())
}

/// Pretty JSON followed by a newline.
pub fn write_json<T: Serialize>(out: &mut dyn Write, value: &T) -> anyhow::Result<()> {
    // an I/O failure (a closed pipe: `poroslide slide --json | head`) stays an
    // io::Error, which main recognises; serde_json would hide it in its own type
    serde_json::to_writer_pretty(&mut *out, value).map_err(|e| match e.io_error_kind() {
        Some(kind) => anyhow::Error::from(io::Error::new(kind, e)),
        None => anyhow::Error::from(e),
    })?;
    writeln!(out)?;
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn si_prefixes() {
        assert_eq!(si(138e-6, "m"), "138.0 µm");
        assert_eq!(si(0.2, "N"), "200.0 mN");
        assert_eq!(si(27.28e6, "Pa"), "27.28 MPa");
        assert_eq!(si(19.0, "s"), "19.00 s");
        assert_eq!(si(1.5e-6, "m"), "1.500 µm");
    }
}
