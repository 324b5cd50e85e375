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

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};

/// Runs `poroslide` with the words of `line` (as a shell splits them; the scratch
/// folder's path has no spaces) to completion, its standard output discarded; a
/// failure stops the bench (a timing of an error message is no timing of the command).
fn run(line: &str) {
    let out = Command::new(env!("CARGO_BIN_EXE_poroslide"))
        .args(line.split_whitespace())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .expect("the poroslide binary starts");
    assert!(
        out.status.success(),
        "poroslide {line} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A scratch folder with the inputs of the fit and image benches.
fn inputs() -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("poroslide-command-benches-{}", std::process::id()));
    assert!(
        !dir.to_string_lossy().contains(char::is_whitespace),
        "a scratch folder without spaces: {}",
        dir.display()
    );
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let d = dir.display();
    run(&format!(
        "synth indentation --load 200mN --noise 0.5um --seed 7 --out {d}/indentation.csv"
    ));
    run(&format!(
        "synth sliding --velocity 45um/s --static-time 3s --duration 40s --points 30 \
         --out {d}/sliding.csv"
    ));
    run(&format!(
        "images synth --out {d}/stack.tif --load 200mN --duration 20s --frames 20"
    ));
    dir
}

/// One bench per command line, `{d}` standing for the scratch folder.
fn commands(c: &mut Criterion, group: &str, samples: usize, seconds: u64, lines: &[(&str, &str)]) {
    let dir = inputs();
    let mut g = c.benchmark_group(group);
    g.sample_size(samples)
        .measurement_time(Duration::from_secs(seconds));
    for (name, line) in lines {
        let line = line.replace("{d}", &dir.display().to_string());
        g.bench_function(*name, |b| b.iter(|| run(&line)));
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

fn benches(c: &mut Criterion) {
    commands(
        c,
        "command",
        15,
        4,
        &[
            // process start-up and argument parsing: the floor under every command
            ("version", "--version"),
            ("steady_pe0_6", "steady --pe0 6"),
            (
                "steady_pe0_1.5-20_200_points",
                "steady --pe0 1.5:20 --points 200",
            ),
            (
                "steady_pe0_0.5-15_30_points_readme",
                "steady --pe0 0.5:15 --points 30",
            ),
            (
                "slide_45um_s_after_51.9s_readme",
                "slide --velocity 45um/s --static-time 51.9s",
            ),
            (
                "fit_indentation_readme",
                "fit indentation {d}/indentation.csv --load 200mN",
            ),
            (
                "images_measure_20_frames",
                "images measure {d}/stack.tif --pixel-size 0.95um --frame-interval 1s \
                 --start-time 1s --out {d}/a.csv",
            ),
        ],
    );
    // the slow ones: fewer samples
    commands(
        c,
        "command_slow",
        10,
        20,
        &[
            (
                "steady_free_pe0_1.5-20_200_points",
                "steady --model free --pe0 1.5:20 --points 200",
            ),
            (
                "fit_sliding_si",
                "fit sliding {d}/sliding.csv --load 200mN --velocity 45um/s --static-time 3s",
            ),
        ],
    );
}

criterion_group!(command_benches, benches);
criterion_main!(command_benches);
