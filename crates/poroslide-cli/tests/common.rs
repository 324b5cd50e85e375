//! What the integration tests of the binary share: running it from the workspace's
//! root, its output as text or JSON, the CSV tables it prints, scratch directories
//! and files for its inputs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the binary with `args` from the workspace root.
pub fn poroslide(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_poroslide"))
        .args(args)
        .current_dir(workspace_root())
        .output()
        .expect("run poroslide")
}

/// The workspace root (where the examples and docs live).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// Standard output as UTF-8 text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// Standard error as UTF-8 text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

/// CSV body (comment lines dropped) as header + rows of cells.
pub fn csv_table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

/// The column `name` of a CSV table, parsed as numbers.
pub fn column(header: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter().map(|r| r[i].parse().unwrap()).collect()
}

/// No NaN or inf in any data line of `text`.
pub fn assert_no_nan(text: &str) {
    for l in text.lines().filter(|l| !l.starts_with('#')) {
        let lower = l.to_ascii_lowercase();
        assert!(!lower.contains("nan") && !lower.contains("inf"), "{l}");
    }
}

/// `args` exit 2 with one message mentioning `needle`, and no panic or NaN.
pub fn assert_bad_input(args: &[&str], needle: &str) {
    let o = poroslide(args);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{args:?} should exit 2; stderr: {}",
        stderr(&o)
    );
    let err = stderr(&o);
    assert!(
        err.to_lowercase().contains(&needle.to_lowercase()),
        "{args:?}: stderr should mention '{needle}': {err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(o.stdout.is_empty() || !stdout(&o).to_lowercase().contains("nan"));
}

/// The JSON document on standard output of a run that succeeded.
pub fn json_stdout(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "stderr: {}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("valid JSON")
}

/// A fresh, empty scratch directory of one test, `name` unique across the tests.
pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("poroslide-tests-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `text` to `dir/name`; returns the path as an argument of the binary.
pub fn write_file(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// Runs `poroslide synth <args> --out <out>` and asserts that it succeeded.
pub fn synth_to(out: &str, args: &[&str]) {
    let mut all = vec!["synth"];
    all.extend_from_slice(args);
    all.extend(["--out", out]);
    let o = poroslide(&all);
    assert!(o.status.success(), "{all:?}: {}", stderr(&o));
}

/// Runs the binary with `args`, asserts that it succeeded and returns its standard
/// output.
pub fn stdout_of(args: &[&str]) -> String {
    let o = poroslide(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    stdout(&o)
}
