//! The commands as a user runs them: the `poroslide` binary of this build (the bench
//! profile, i.e. release) spawned with the README's arguments, timed as whole processes
//! (start-up, parsing, solving, formatting, writing). What a user waits for; the kernel
//! benches of `crates/poroslide/benches` time the library calls inside them.
//!
//! ```sh
//! cargo bench -p poroslide-cli --bench commands
//! ```
//!
//! The input files (a synthetic indentation record, a sliding record, an image stack)
//! are written once by the binary's own `synth` commands into a scratch folder, so the
//! benches need nothing checked in.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};

/// Runs `poroslide args…` to completion, its standard output discarded; a failure
/// stops the bench (a timing of an error message is no timing of the command).
fn run(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_poroslide"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .expect("the poroslide binary starts");
    assert!(
        out.status.success(),
        "poroslide {} failed: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A scratch folder with the inputs of the fit and image benches.
fn inputs() -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("poroslide-command-benches-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let path = |name: &str| dir.join(name).to_str().expect("UTF-8 path").to_string();
    run(&[
        "synth",
        "indentation",
        "--load",
        "200mN",
        "--noise",
        "0.5um",
        "--seed",
        "7",
        "--out",
        &path("indentation.csv"),
    ]);
    run(&[
        "synth",
        "sliding",
        "--velocity",
        "45um/s",
        "--static-time",
        "3s",
        "--duration",
        "40s",
        "--points",
        "30",
        "--out",
        &path("sliding.csv"),
    ]);
    run(&[
        "images",
        "synth",
        "--out",
        &path("stack.tif"),
        "--load",
        "200mN",
        "--duration",
        "20s",
        "--frames",
        "20",
    ]);
    dir
}

fn file(dir: &Path, name: &str) -> String {
    dir.join(name).to_str().expect("UTF-8 path").to_string()
}

fn benches(c: &mut Criterion) {
    let dir = inputs();
    let mut g = c.benchmark_group("command");
    g.sample_size(15).measurement_time(Duration::from_secs(4));
    // Process start-up and argument parsing: the floor under every command.
    g.bench_function("version", |b| b.iter(|| run(&["--version"])));
    g.bench_function("steady_pe0_6", |b| {
        b.iter(|| run(&["steady", "--pe0", "6"]))
    });
    g.bench_function("steady_pe0_1.5-20_200_points", |b| {
        b.iter(|| run(&["steady", "--pe0", "1.5:20", "--points", "200"]))
    });
    g.bench_function("steady_pe0_0.5-15_30_points_readme", |b| {
        b.iter(|| run(&["steady", "--pe0", "0.5:15", "--points", "30"]))
    });
    g.bench_function("slide_45um_s_after_51.9s_readme", |b| {
        b.iter(|| run(&["slide", "--velocity", "45um/s", "--static-time", "51.9s"]))
    });
    let indentation = file(&dir, "indentation.csv");
    g.bench_function("fit_indentation_readme", |b| {
        b.iter(|| run(&["fit", "indentation", &indentation, "--load", "200mN"]))
    });
    let stack = file(&dir, "stack.tif");
    let measured = file(&dir, "a.csv");
    g.bench_function("images_measure_20_frames", |b| {
        b.iter(|| {
            run(&[
                "images",
                "measure",
                &stack,
                "--pixel-size",
                "0.95um",
                "--frame-interval",
                "1s",
                "--start-time",
                "1s",
                "--out",
                &measured,
            ])
        })
    });
    g.finish();
    // The slow ones: fewer samples.
    let mut g = c.benchmark_group("command_slow");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("steady_free_pe0_1.5-20_200_points", |b| {
        b.iter(|| {
            run(&[
                "steady", "--model", "free", "--pe0", "1.5:20", "--points", "200",
            ])
        })
    });
    let sliding = file(&dir, "sliding.csv");
    g.bench_function("fit_sliding_si", |b| {
        b.iter(|| {
            run(&[
                "fit",
                "sliding",
                &sliding,
                "--load",
                "200mN",
                "--velocity",
                "45um/s",
                "--static-time",
                "3s",
            ])
        })
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(command_benches, benches);
criterion_main!(command_benches);
