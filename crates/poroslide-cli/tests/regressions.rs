//! Regression tests named after what broke: the real binary on the inputs of the
//! bug reports, each of which must answer (exit 0, finite numbers) or fail cleanly
//! (exit 2, one line naming the cause) — never panic or hang.

use std::process::Command;

use crate::common::*;

/// Exit 0 and a CSV body without NaN or inf; returns the data rows.
fn answers(args: &[&str]) -> Vec<Vec<String>> {
    let out = poroslide(args);
    assert!(
        out.status.success(),
        "{args:?}: exit {:?}, stderr: {}",
        out.status.code(),
        stderr(&out)
    );
    let text = stdout(&out);
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines.next().unwrap().split(',').map(Into::into).collect();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(Into::into).collect())
        .collect();
    for row in &rows {
        assert_eq!(row.len(), header.len());
        for cell in row {
            let lower = cell.to_ascii_lowercase();
            assert!(
                !lower.contains("nan") && !lower.contains("inf"),
                "{args:?}: {row:?}"
            );
        }
    }
    let mut all = vec![header];
    all.extend(rows);
    all
}

fn column(table: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = table[0].iter().position(|h| h == name).unwrap();
    table[1..].iter().map(|r| r[i].parse().unwrap()).collect()
}

/// Short slides after long holds: an integrator that declares its stop time reached a
/// rounding error below it must still give every output time in that gap a radius
/// (a dense-output driver that asserted otherwise made each of these commands panic,
/// exit 101).
#[test]
fn short_slides_after_long_holds_do_not_panic_in_the_integrator() {
    let cases: &[&[&str]] = &[
        &[
            "--velocity",
            "21.91um/s",
            "--static-time",
            "112.2s",
            "--duration",
            "1.063s",
            "--points",
            "112",
        ],
        &[
            "--velocity",
            "13.51um/s",
            "--static-time",
            "60.58s",
            "--duration",
            "0.5488s",
            "--points",
            "254",
        ],
        &[
            "--velocity",
            "24.08um/s",
            "--static-time",
            "41.21s",
            "--duration",
            "1.154s",
            "--points",
            "270",
        ],
        &[
            "--velocity",
            "32.26um/s",
            "--static-time",
            "70.03s",
            "--duration",
            "0.9107s",
            "--points",
            "184",
            "--edge-scope",
            "axis",
            "--edge-band",
            "0.0118",
        ],
        &[
            "--velocity",
            "41.34um/s",
            "--static-time",
            "518.2s",
            "--duration",
            "1.086s",
            "--points",
            "184",
            "--edge-band",
            "0.00291",
        ],
        &[
            "--velocity",
            "8.143um/s",
            "--static-time",
            "440.7s",
            "--duration",
            "0.5109s",
            "--points",
            "100",
            "--edge-band",
            "0.00186",
        ],
        &[
            "--velocity",
            "0.9083um/s",
            "--static-time",
            "119.9s",
            "--duration",
            "4.451s",
            "--points",
            "50",
            "--shear-modulus",
            "57.45 MPa",
            "--poisson-ratio",
            "0.063",
        ],
    ];
    for case in cases {
        let mut args = vec!["slide"];
        args.extend_from_slice(case);
        let table = answers(&args);
        let points: usize = case[case.iter().position(|a| *a == "--points").unwrap() + 1]
            .parse()
            .unwrap();
        assert_eq!(table.len() - 1, points, "{case:?}");
        let abar = column(&table, "abar");
        assert!(
            abar.iter().all(|a| *a > 0.9 && *a <= 1.0),
            "{case:?}: {abar:?}"
        );
    }
}

/// beyond t/τ ≈ 354 the inversion of P30 overflowed its bracket and
/// looped forever; just below, it failed with "did not converge". A two-hour
/// indentation ends at a = a0 to machine precision.
#[test]
fn indentation_beyond_354_poroelastic_times_ends_at_equilibrium() {
    let table = answers(&["indent", "--duration", "7000s", "--points", "11"]);
    let abar = column(&table, "abar");
    assert_eq!(abar.len(), 11);
    assert!(abar.windows(2).all(|w| w[1] >= w[0]));
    assert_eq!(*abar.last().unwrap(), 1.0);
    // just below the old threshold (t/τ ≈ 345–354 at τ = 19 s), where it failed
    let table = answers(&["indent", "--duration", "6650s", "--points", "41"]);
    assert_eq!(*column(&table, "abar").last().unwrap(), 1.0);
}

/// at 1 mN (τ ≈ 1.3 s) any hold beyond ~475 s hung.
#[test]
fn low_load_long_hold_slide_answers() {
    let table = answers(&[
        "slide",
        "--load",
        "1mN",
        "--velocity",
        "1um/s",
        "--static-time",
        "600s",
        "--points",
        "5",
    ]);
    assert_eq!(column(&table, "abar")[0], 1.0);
}

/// an hour-long synthetic transient hung.
#[test]
fn hour_long_synthetic_transient_answers() {
    let table = answers(&["synth", "transient", "--duration", "1h", "--points", "7"]);
    assert_eq!(table.len() - 1, 7);
}

/// a fit of constant radii drove τ towards 0 (t/τ beyond the overflow)
/// and hung; once that was fixed it returned a τ bound as if it were an estimate.
/// It must end at once with a clear "no information on tau" error (exit 2).
#[test]
fn indentation_fit_of_constant_or_noisy_radii_says_no_information_on_tau() {
    let dir = scratch_dir("regressions");
    let constant = dir.join("constant.csv");
    let mut text = String::from("t_s,a_m\n");
    for i in 1..60 {
        text += &format!("{i},138e-6\n");
    }
    std::fs::write(&constant, text).unwrap();
    // noise without a trend (seeded linear congruential generator)
    let noisy = dir.join("noise.csv");
    let mut text = String::from("t_s,a_m\n");
    let mut state: u64 = 12345;
    for i in 1..60 {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (state >> 11) as f64 / (1u64 << 53) as f64;
        text += &format!("{i},{}\n", 138e-6 * (1.0 + 0.05 * (u - 0.5)));
    }
    std::fs::write(&noisy, text).unwrap();
    for file in [&constant, &noisy] {
        let out = poroslide(&[
            "fit",
            "indentation",
            file.to_str().unwrap(),
            "--load",
            "200mN",
        ]);
        assert_eq!(out.status.code(), Some(2), "{}", stdout(&out));
        let message = stderr(&out);
        assert!(message.contains("no information on tau"), "{message}");
        assert_eq!(message.trim().lines().count(), 1, "{message}");
    }
}

/// inputs outside the supported domain gave inf and NaN scales
/// (`describe --load 1e308N --radius 1e308m`, `--modulus 1e-320Pa`, a 1e-320 N load)
/// and a 1 pN load an unbounded run; now each is refused naming the option and the
/// range.
#[test]
fn absurd_film_probe_and_load_are_refused_with_their_range() {
    for (args, option) in [
        (
            &["describe", "--load", "1e308N", "--radius", "1e308m"][..],
            "--load",
        ),
        (&["describe", "--modulus", "1e-320Pa"][..], "--modulus"),
        (
            &["describe", "--load", "1e-320N", "--velocity", "10um/s"][..],
            "--load",
        ),
        (&["describe", "--thickness", "3cm"][..], "--thickness"),
        (&["describe", "--mobility", "1e-40"][..], "--mobility"),
        (
            &[
                "slide",
                "--load",
                "1e-12N",
                "--velocity",
                "10um/s",
                "--static-time",
                "5s",
            ][..],
            "--load",
        ),
        (
            &["describe", "--radius", "1um", "--thickness", "2um"][..],
            "smaller than the probe radius",
        ),
    ] {
        let out = poroslide(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let e = stderr(&out);
        assert!(
            e.contains(option) && !e.contains("panicked"),
            "{args:?}: {e}"
        );
        assert!(
            !stdout(&out).to_ascii_lowercase().contains("inf"),
            "{args:?}"
        );
    }
    // the edges of the domain answer with finite numbers
    let out = poroslide(&["describe", "--load", "1kN", "--radius", "10m", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out).to_ascii_lowercase();
    assert!(!text.contains("nan") && !text.contains("inf"), "{text}");
}

/// `steady --pe0 0:100 --points 10000000` ran for minutes; sweeps are
/// bounded with an error naming the limit.
#[test]
fn sweep_sizes_are_bounded() {
    for cmd in ["steady", "stiction-map"] {
        let out = poroslide(&[cmd, "--pe0", "0.5:100", "--points", "10000000"]);
        assert_eq!(out.status.code(), Some(2), "{cmd}");
        let e = stderr(&out);
        assert!(e.contains("--points") && e.contains("2 to 100000,"), "{e}");
    }
}

/// `slide --model approx --steady-radius 1e300m` printed NaN.
#[test]
fn absurd_steady_radius_is_refused() {
    let out = poroslide(&[
        "slide",
        "--model",
        "approx",
        "--steady-radius",
        "1e300m",
        "--velocity",
        "45um/s",
        "--static-time",
        "5s",
        "--points",
        "5",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--steady-radius"), "{}", stderr(&out));
}

/// `slide --json | head` ended with "error: Broken pipe" and exit 2; a
/// reader that stops early is not an error.
#[test]
fn closed_pipe_after_json_is_not_an_error() {
    use std::io::Read;
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_poroslide"))
        .args([
            "slide",
            "--velocity",
            "10um/s",
            "--static-time",
            "5s",
            "--points",
            "3000",
            "--json",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary runs");
    let mut first = [0u8; 64];
    child
        .stdout
        .as_mut()
        .unwrap()
        .read_exact(&mut first)
        .unwrap();
    drop(child.stdout.take()); // close the pipe, as `head` does
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "stderr: {}", stderr(&out));
    assert!(stderr(&out).is_empty(), "{}", stderr(&out));
}

/// A 1.001× "peak" was announced as "OVERSHOOT: a friction peak": below
/// the 1 % threshold the summary says there is no significant peak, and the JSON
/// carries `significant_peak`.
#[test]
fn a_peak_below_one_percent_is_not_called_a_peak() {
    fn slide_after(static_time: &str, extra: &[&str]) -> std::process::Output {
        let mut args = vec![
            "slide",
            "--velocity",
            "45um/s",
            "--static-time",
            static_time,
            "--points",
            "3",
        ];
        args.extend_from_slice(extra);
        poroslide(&args)
    }
    let o = slide_after("9.5s", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(!text.contains("OVERSHOOT"), "{text}");
    assert!(
        text.contains("without a significant friction peak"),
        "{text}"
    );
    let o = slide_after("30s", &[]);
    assert!(stdout(&o).contains("OVERSHOOT: a friction peak"));
    let o = slide_after("9.5s", &["--json"]);
    let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(j["transients"][0]["kind"], "overshoot");
    assert_eq!(j["transients"][0]["significant_peak"], false);
}

/// `slide` with neither --static-time nor --initial-radius silently started from
/// a = 0: it now says so, on stderr and in the summary.
#[test]
fn slide_without_an_initial_state_says_it_starts_at_first_contact() {
    let o = poroslide(&["slide", "--points", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("starts at first contact"),
        "{}",
        stderr(&o)
    );
    assert!(stdout(&o).contains("# start: no static time or initial radius given"));
    let o = poroslide(&["slide", "--points", "3", "--static-time", "0s"]);
    assert!(!stderr(&o).contains("first contact"), "{}", stderr(&o));
}

/// Radii in µm under a header without a unit were read as metres without a word
///: the fit warns, naming the assumed unit and how to set it.
#[test]
fn a_radius_column_read_as_metres_with_implausible_values_is_warned_about() {
    let path = std::env::temp_dir().join(format!("poroslide-um-{}.csv", std::process::id()));
    std::fs::write(
        &path,
        "t,a\n0,100\n1,110\n2,118\n4,125\n8,132\n16,136\n32,138\n",
    )
    .unwrap();
    let o = poroslide(&[
        "fit",
        "indentation",
        path.to_str().unwrap(),
        "--load",
        "200mN",
    ]);
    std::fs::remove_file(&path).ok();
    let err = stderr(&o);
    assert!(
        err.contains("warning:") && err.contains("has no unit"),
        "{err}"
    );
    assert!(err.contains("--radius-unit um"), "{err}");
}

/// Exit 2 with one line containing every one of `needles`.
fn refuses(args: &[&str], needles: &[&str]) {
    let out = poroslide(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    for needle in needles {
        assert!(
            err.contains(needle),
            "{args:?} should say '{needle}': {err}"
        );
    }
}

/// `describe --modulus -1` said "unexpected argument '-1' found": a negative
/// number was read as a flag.
#[test]
fn negative_values_reach_the_options_check() {
    refuses(
        &["describe", "--modulus", "-1"],
        &["--modulus", "must be positive"],
    );
    refuses(
        &["describe", "--mobility", "-inf"],
        &["--mobility", "not a finite number"],
    );
    refuses(&["field", "--pe0", "6", "--grid", "-5"], &["--grid"]);
    refuses(
        &["synth", "indentation", "--seed", "-1"],
        &["--seed", "whole number"],
    );
}

/// `--noise 1e308m`, `--steady-force 1e300N` and `field --abar-dot 1e308` printed
/// inf; `--edge-band 0` printed NaN in margin_slope: each is now outside its range.
#[test]
fn extreme_values_are_outside_the_ranges() {
    refuses(
        &["synth", "indentation", "--noise", "1e308m"],
        &["--noise", "supported range"],
    );
    refuses(
        &["synth", "transient", "--steady-force", "1e300N"],
        &["--steady-force", "1e-6 to 1e3 N"],
    );
    refuses(
        &[
            "field",
            "--pe0",
            "6",
            "--abar",
            "0.9",
            "--abar-dot",
            "1e308",
            "--zeta",
            "0.95",
        ],
        &["--abar-dot", "supported range"],
    );
    refuses(&["field", "--pe0", "6", "--abar", "1e-300"], &["--abar"]);
    refuses(
        &[
            "steady",
            "--pe0",
            "2:60",
            "--points",
            "5",
            "--edge-band",
            "0",
        ],
        &["--edge-band", "must be positive"],
    );
    refuses(
        &["steady", "--pe0", "6", "--harmonics", "200"],
        &["--harmonics", "1 to 100"],
    );
    refuses(
        &[
            "fit",
            "indentation",
            "x.csv",
            "--load",
            "200mN",
            "--thickness",
            "1e300m",
        ],
        &["--thickness"],
    );
}

/// A plot that could not be written printed `DrawingError(ImageError(IoError(…)))`;
/// a 100 000-character value was echoed whole.
#[test]
fn write_failures_and_long_values_read_as_one_short_line() {
    let dir = std::env::temp_dir().join(format!("poroslide-plot-{}.png", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    refuses(
        &["indent", "--points", "5", "--plot", dir.to_str().unwrap()],
        &["cannot write", "is a directory"],
    );
    std::fs::remove_dir_all(&dir).unwrap();
    let long = "7".repeat(100_000);
    let out = poroslide(&["slide", "--load", &long]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).len() < 600, "{}", stderr(&out).len());
}

/// A 38-point `steady` sweep used to differ from single `steady --pe0` solves by up
/// to 5e-12 (SI) and 3e-7 (free line) in most rows, its chains being warm-started:
/// each row of the sweep's JSON is now the single solve's state to the bit (only the
/// `evaluations` counter differs), for both models.
#[test]
fn steady_sweep_rows_are_single_solves_bit_for_bit() {
    let json = |args: &[&str]| -> serde_json::Value {
        let out = poroslide(args);
        assert!(out.status.success(), "{args:?}: {}", stderr(&out));
        serde_json::from_slice(&out.stdout).expect("JSON report")
    };
    for model in ["si", "free"] {
        let sweep = json(&[
            "steady", "--model", model, "--pe0", "1.5:20", "--points", "38", "--json",
        ]);
        let rows = sweep["states"].as_array().expect("states");
        assert_eq!(rows.len(), 38);
        // every fifth row, the ends included: single solves cost a process each
        for row in rows.iter().step_by(5).chain(rows.last()) {
            let pe0 = row["pe0"].as_f64().unwrap();
            let single = json(&[
                "steady",
                "--model",
                model,
                "--pe0",
                &format!("{pe0:?}"),
                "--json",
            ]);
            let row = row.as_object().unwrap();
            for (key, value) in row {
                if key != "evaluations" {
                    assert_eq!(Some(value), single.get(key), "{model}, Pe0 = {pe0}: {key}");
                }
            }
        }
    }
}
