//! Integration tests: the real `poroslide` binary, as a user runs it.

use std::process::Command;

use crate::common::*;

#[test]
fn describe_default_film_prints_the_paper_scales() {
    let s = stdout_of(&["describe"]);
    assert!(s.contains("a0 = 138.0 µm"), "{s}");
    assert!(s.contains("τ  = 19.00 s"), "{s}");
}

#[test]
fn describe_json_has_the_contract_keys() {
    let o = poroslide(&["describe", "--json", "--velocity", "45um/s"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "a0_m",
        "tau_s",
        "pressure_scale_pa",
        "modulus_pa",
        "mobility_m4_per_n_s",
        "thickness_m",
        "radius_m",
        "load_n",
        "velocity_m_per_s",
        "pe0",
    ] {
        assert!(v[key].is_number(), "missing {key}: {v}");
    }
    assert!((v["a0_m"].as_f64().unwrap() - 138e-6).abs() < 1e-12);
    assert!((v["tau_s"].as_f64().unwrap() - 19.0).abs() < 1e-9);
    assert!((v["pe0"].as_f64().unwrap() - 19.0 * 45.0 / 138.0).abs() < 1e-9);
    let o = poroslide(&["describe", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v.get("pe0").is_none());
}

#[test]
fn describe_from_microscopic_parameters() {
    let o = poroslide(&[
        "describe",
        "--json",
        "--shear-modulus",
        "9MPa",
        "--poisson-ratio",
        "0.25",
        "--permeability",
        "0.01nm^2",
        "--viscosity",
        "1mPa.s",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["modulus_pa"].as_f64().unwrap() - 27e6).abs() < 1.0);
    assert!((v["mobility_m4_per_n_s"].as_f64().unwrap() / 1e-17 - 1.0).abs() < 1e-9);
}

#[test]
fn indent_samples_uniformly_and_matches_p30() {
    let text = stdout_of(&["indent", "--duration", "60s", "--points", "301"]);
    assert_no_nan(&text);
    let (h, rows) = csv_table(&text);
    assert_eq!(rows.len(), 301);
    let t = column(&h, &rows, "t_s");
    let a = column(&h, &rows, "a_m");
    let abar = column(&h, &rows, "abar");
    assert_eq!(t[0], 0.0);
    assert_eq!(*t.last().unwrap(), 60.0);
    assert!((t[1] - 0.2).abs() < 1e-12);
    for i in 1..rows.len() {
        assert!(a[i] > a[i - 1]);
        // P30: t/τ = artanh(ā²) − ā²
        let x = abar[i] * abar[i];
        let tbar = 0.5 * ((1.0 + x) / (1.0 - x)).ln() - x;
        assert!(
            (tbar * 19.0 - t[i]).abs() < 1e-6 * t[i].max(1.0) / (1.0 - x),
            "{}",
            t[i]
        );
    }
}

#[test]
fn slide_series_runs_in_sliding_time_with_the_contract_columns() {
    let o = poroslide(&[
        "slide",
        "--velocity",
        "10um/s",
        "--static-time",
        "20s",
        "--duration",
        "60s",
        "--points",
        "61",
        "--model",
        "circular",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert_no_nan(&text);
    assert!(text.contains("undershoot"), "{text}");
    // Pe0 = 1.38 > 1 with the circular model: warned on stderr, still exit 0
    assert!(stderr(&o).contains("Pe0"), "{}", stderr(&o));
    let (h, rows) = csv_table(&text);
    for c in [
        "t_sli_s",
        "t_tot_s",
        "a_m",
        "abar",
        "ft_n",
        "ft_over_f",
        "pe0",
    ] {
        assert!(h.iter().any(|x| x == c), "missing {c}");
    }
    let t_sli = column(&h, &rows, "t_sli_s");
    let t_tot = column(&h, &rows, "t_tot_s");
    assert_eq!(rows.len(), 61);
    assert_eq!(t_sli[0], 0.0);
    assert_eq!(t_tot[0], 20.0);
    assert_eq!(*t_sli.last().unwrap(), 60.0);
    let ft = column(&h, &rows, "ft_n");
    assert!(ft.windows(2).all(|w| w[1] >= w[0]));
}

#[test]
fn slide_approx_overshoots_after_a_long_hold() {
    let slide_from = |start: [&str; 2]| {
        stdout_of(&[
            "slide",
            "--model",
            "approx",
            "--steady-radius",
            "128um",
            "--velocity",
            "45um/s",
            start[0],
            start[1],
            "--points",
            "11",
        ])
    };
    assert!(slide_from(["--static-time", "51.9s"]).contains("OVERSHOOT"));
    assert!(slide_from(["--initial-radius", "100um"]).contains("undershoot"));
}

#[test]
fn slide_writes_to_a_file_and_json() {
    let dir = scratch_dir("cli");
    let file = dir.join("slide.csv");
    let o = poroslide(&[
        "slide",
        "--static-time",
        "5s",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&file).unwrap();
    let (_, rows) = csv_table(&text);
    assert_eq!(rows.len(), 301);
    let o = poroslide(&["slide", "--static-time", "5s", "--points", "3", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["samples"].as_array().unwrap().len(), 3);
}

#[test]
fn every_example_file_runs() {
    let dir = workspace_root().join("examples");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml")
            && !path.to_string_lossy().contains("campaign")
        {
            let o = poroslide(&["run", path.to_str().unwrap(), "--points", "21"]);
            assert!(o.status.success(), "{}: {}", path.display(), stderr(&o));
            assert_no_nan(&stdout(&o));
            count += 1;
        }
    }
    assert!(count >= 5);
}

#[test]
fn fig2_example_has_the_five_static_times() {
    let text = stdout_of(&["run", "examples/fig2-static-times.toml", "--points", "11"]);
    let (h, rows) = csv_table(&text);
    assert_eq!(h[0], "run");
    let mut names: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    names.dedup();
    assert_eq!(names.len(), 5);
    assert!(text.contains("t_sta=58.5s"));
}

#[test]
fn bad_input_exits_2_and_names_the_problem() {
    assert_bad_input(&["describe", "--load", "-1mN"], "--load");
    assert_bad_input(&["describe", "--load", "nan"], "finite");
    assert_bad_input(&["describe", "--load", "1e400"], "finite");
    assert_bad_input(&["describe", "--thickness", "0um"], "--thickness");
    assert_bad_input(&["describe", "--load", "5mm"], "a force");
    assert_bad_input(&["describe", "--load", "abc"], "--load");
    assert_bad_input(&["describe", "--film", "agarose"], "agarose");
    assert_bad_input(
        &[
            "describe",
            "--modulus",
            "27MPa",
            "--shear-modulus",
            "9MPa",
            "--poisson-ratio",
            "0.3",
        ],
        "cannot be used",
    );
    assert_bad_input(
        &[
            "describe",
            "--shear-modulus",
            "9MPa",
            "--poisson-ratio",
            "0.5",
        ],
        "poisson",
    );
    assert_bad_input(&["indent", "--duration", "-5s"], "--duration");
    assert_bad_input(&["indent", "--duration", "0s"], "--duration");
    assert_bad_input(&["indent", "--points", "1"], "--points");
    assert_bad_input(&["slide", "--velocity", "0um/s"], "--velocity");
    assert_bad_input(&["slide", "--velocity", "10mN"], "a velocity");
    assert_bad_input(
        &["slide", "--model", "circular", "--steady-radius", "128um"],
        "--steady-radius",
    );
    assert_bad_input(&["steady", "--pe0", "-1"], "--pe0");
    assert_bad_input(&["steady", "--pe0", "nan"], "finite");
    assert_bad_input(&["steady", "--pe0", "150"], "0 to 1e2");
    assert_bad_input(
        &["steady", "--pe0", "6", "--edge-band", "-0.01"],
        "--edge-band",
    );
    assert_bad_input(&["steady", "--pe0", "6", "--harmonics", "0"], "--harmonics");
    assert_bad_input(&["steady"], "--pe0");
    assert_bad_input(&["field", "--pe0", "2:6"], "range");
    assert_bad_input(&["field", "--pe0", "6", "--abar", "-1"], "--abar");
    assert_bad_input(&["field", "--pe0", "6", "--grid", "1"], "--grid");
    assert_bad_input(&["stiction-map", "--pe0", "5:2"], "--pe0");
    assert_bad_input(
        &["slide", "--static-time", "5s", "--initial-radius", "100um"],
        "cannot be used",
    );
    assert_bad_input(&["run", "no-such-file.toml"], "no-such-file.toml");
}

#[test]
fn bad_experiment_files_name_file_line_and_key() {
    let dir = scratch_dir("toml");
    let cases = [
        (
            "malformed.toml",
            "[[segment]\nkind = \"hold\"\n",
            "malformed.toml:1",
        ),
        (
            "missing.toml",
            "[[segment]]\nkind = \"slide\"\nduration = \"5s\"\n",
            "velocity",
        ),
        (
            "kind.toml",
            "[[segment]]\nkind = \"hold\"\nduration = \"5mm\"\n",
            "kind.toml:3",
        ),
        (
            "unknown.toml",
            "[[segment]]\nkind = \"hold\"\nduraton = \"5s\"\n",
            "duraton",
        ),
        (
            "negative.toml",
            "[[segment]]\nkind = \"hold\"\nduration = \"-5s\"\n",
            "positive",
        ),
        ("empty.toml", "", "no protocol"),
        (
            "model.toml",
            "model = \"magic\"\n[[segment]]\nkind = \"hold\"\nduration = \"5s\"\n",
            "magic",
        ),
        (
            "film.toml",
            "[film]\nmodulus = \"0Pa\"\n[[segment]]\nkind = \"hold\"\nduration = \"5s\"\n",
            "modulus",
        ),
    ];
    for (name, text, needle) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        assert_bad_input(&["run", path.to_str().unwrap()], needle);
    }
}

/// A single-run file has no `run` column (it was filled with "run"), its
/// samples include the onset of sliding (the peak) and every segment boundary, and
/// times print as written (`12.4`, not `12.399999999999999`).
#[test]
fn run_output_is_script_friendly() {
    // the paper's Fig. 4 overshoot: 51.9 s, then 45 µm/s; 7 uniform samples over
    // 111.9 s would miss the onset of sliding by 4 s
    let path = std::env::temp_dir().join(format!("poroslide-run-{}.toml", std::process::id()));
    std::fs::write(
        &path,
        "[probe]\nload = \"200mN\"\n[[segment]]\nkind = \"hold\"\nduration = \"51.9s\"\n[[segment]]\nkind = \"slide\"\nduration = \"60s\"\nvelocity = \"45um/s\"\n",
    )
    .unwrap();
    let o = poroslide(&["run", path.to_str().unwrap(), "--points", "7"]);
    std::fs::remove_file(&path).ok();
    assert!(o.status.success(), "{}", stderr(&o));
    let (h, rows) = csv_table(&stdout(&o));
    assert_eq!(h[0], "t_sli_s", "{h:?}");
    assert!(!h.contains(&"run".to_string()));
    let col = |name: &str| h.iter().position(|x| x == name).unwrap();
    // the onset of sliding is a sample, and its friction is the largest
    let onset = rows
        .iter()
        .position(|r| r[col("t_sli_s")] == "0.0")
        .expect("a sample at t_sli = 0");
    let ft: Vec<f64> = rows
        .iter()
        .map(|r| r[col("ft_n")].parse().unwrap())
        .collect();
    assert!(ft.iter().all(|f| *f <= ft[onset]), "{ft:?}");
    for r in &rows {
        for c in ["t_sli_s", "t_tot_s"] {
            assert!(r[col(c)].len() <= 10, "{c} = {}", r[col(c)]);
        }
    }
}

/// The hidden `cli-reference` prints the Markdown reference of every visible
/// subcommand (the documentation site's CLI page) and is itself not listed in --help.
#[test]
fn cli_reference_lists_the_visible_commands_and_hides_itself() {
    let out = poroslide(&["cli-reference"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.starts_with("# Command-line reference\n"));
    for section in [
        "### `poroslide slide`",
        "#### `poroslide fit campaign`",
        "#### `poroslide images measure`",
    ] {
        assert!(text.contains(section), "missing {section}");
    }
    assert!(text.contains("| `--velocity <VELOCITY>` |"));
    let help = stdout(&poroslide(&["--help"]));
    assert!(help.contains("stiction-map") && !help.contains("cli-reference"));
}

/// Ctrl-C (SIGINT) stops a long steady sweep with one line saying so and exit 2,
/// not a trace or a death by the signal (the sweep takes minutes; the signal comes
/// after two seconds, once the sweep is running).
#[test]
fn ctrl_c_stops_a_long_sweep_with_one_line() {
    let child = Command::new(env!("CARGO_BIN_EXE_poroslide"))
        .args([
            "steady", "--model", "free", "--pe0", "1:20", "--points", "100000",
        ])
        .current_dir(workspace_root())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_secs(2));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("error")).collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(
        lines[0].contains("the steady sweep was interrupted (") && lines[0].contains("of 100000"),
        "{err}"
    );
}
