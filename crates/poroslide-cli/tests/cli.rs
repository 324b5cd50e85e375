//! Integration tests: the real `poroslide` binary, as a user runs it.

use std::path::PathBuf;
use std::process::{Command, Output};

fn poroslide(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_poroslide"))
        .args(args)
        .current_dir(workspace_root())
        .output()
        .expect("run poroslide")
}

fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

/// CSV body (comment lines dropped) as header + rows of cells.
fn csv_table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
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

fn column(header: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter().map(|r| r[i].parse().unwrap()).collect()
}

fn assert_no_nan(text: &str) {
    for l in text.lines().filter(|l| !l.starts_with('#')) {
        let lower = l.to_ascii_lowercase();
        assert!(!lower.contains("nan") && !lower.contains("inf"), "{l}");
    }
}

#[test]
fn describe_default_film_prints_the_paper_scales() {
    let o = poroslide(&["describe"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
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
    let o = poroslide(&["indent", "--duration", "60s", "--points", "301"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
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
    let o = poroslide(&[
        "slide",
        "--model",
        "approx",
        "--steady-radius",
        "128um",
        "--velocity",
        "45um/s",
        "--static-time",
        "51.9s",
        "--points",
        "11",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("OVERSHOOT"));
    let o = poroslide(&[
        "slide",
        "--model",
        "approx",
        "--steady-radius",
        "128um",
        "--velocity",
        "45um/s",
        "--initial-radius",
        "100um",
        "--points",
        "11",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("undershoot"));
}

#[test]
fn slide_writes_to_a_file_and_json() {
    let dir = std::env::temp_dir().join(format!("poroslide-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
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
    let o = poroslide(&["run", "examples/fig2-static-times.toml", "--points", "11"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let (h, rows) = csv_table(&text);
    assert_eq!(h[0], "run");
    let mut names: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    names.dedup();
    assert_eq!(names.len(), 5);
    assert!(text.contains("t_sta=58.5s"));
}

fn assert_bad_input(args: &[&str], needle: &str) {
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
    let dir = std::env::temp_dir().join(format!("poroslide-toml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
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

#[test]
fn default_slide_uses_the_numerical_model_and_no_nan() {
    let o = poroslide(&[
        "slide",
        "--velocity",
        "45um/s",
        "--static-time",
        "51.9s",
        "--points",
        "21",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert_no_nan(&text);
    assert!(text.contains("model si"), "{text}");
    assert!(text.contains("OVERSHOOT"), "{text}");
    let (h, rows) = csv_table(&text);
    for c in ["zeta", "lift", "elastic_load"] {
        assert!(h.iter().any(|x| x == c), "missing {c}");
    }
    let zeta = column(&h, &rows, "zeta");
    assert!(zeta.iter().all(|z| *z > 0.0 && *z < 1.0));
    let a = column(&h, &rows, "a_m");
    assert!(
        a.windows(2).all(|w| w[1] <= w[0]),
        "overshoot relaxes downwards"
    );
}

#[test]
fn steady_json_has_the_contract_keys_and_circle_below_pe_one() {
    let o = poroslide(&["steady", "--pe0", "6", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "pe0",
        "abar",
        "zeta",
        "friction_ratio",
        "dissipation_integral",
        "area_ratio",
        "lift",
        "elastic_load",
    ] {
        assert!(v[key].is_number(), "missing {key}: {v}");
    }
    let sum = v["lift"].as_f64().unwrap() + v["elastic_load"].as_f64().unwrap();
    assert!((sum - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    let o = poroslide(&["steady", "--pe0", "0.7", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["abar"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert_eq!(v["zeta"].as_f64().unwrap(), 1.0);
}

#[test]
fn steady_sweep_and_dimensional_steady() {
    let o = poroslide(&["steady", "--pe0", "2:12", "--points", "11"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert_no_nan(&text);
    let (h, rows) = csv_table(&text);
    assert_eq!(rows.len(), 11);
    let pe = column(&h, &rows, "pe0");
    assert_eq!(pe[0], 2.0);
    assert_eq!(pe[10], 12.0);
    let a = column(&h, &rows, "abar");
    assert!(a.windows(2).all(|w| w[1] < w[0]), "a_s decreases with Pe0");
    let o = poroslide(&["steady", "--velocity", "45um/s", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let a_s = v["steady_radius_m"].as_f64().unwrap();
    assert!(a_s > 100e-6 && a_s < 138e-6, "{a_s}");
    assert!(v["friction_n"].as_f64().unwrap() > 0.0);
    assert!(v["note"].as_str().unwrap().contains("prefactor"));
}

#[test]
fn field_profiles_and_grid() {
    let o = poroslide(&["field", "--pe0", "6", "--points", "101"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert_no_nan(&text);
    let (h, rows) = csv_table(&text);
    assert_eq!(rows.len(), 101);
    let x = column(&h, &rows, "x_bar");
    let p = column(&h, &rows, "p_bar");
    assert!(x[0] < 0.0 && (x[100] - 1.0).abs() < 1e-12);
    // p = 0 on the contact line, > 0 near the leading edge, < 0 near the trailing edge
    // (to the least-squares residual of the series on the contour)
    assert!(
        p[0].abs() < 1e-4 && p[100].abs() < 1e-4,
        "{} {}",
        p[0],
        p[100]
    );
    assert!(p[90] > 0.0 && p[10] < 0.0);
    let o = poroslide(&["field", "--pe0", "6", "--grid", "21x11"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert_no_nan(&text);
    let (header, rows) = csv_table(&text);
    assert_eq!(rows.len(), 231);
    // booleans as 0/1 in CSV (`inside` was true/false)
    let inside = header.iter().position(|h| h == "inside").unwrap();
    assert!(rows.iter().all(|r| r[inside] == "0" || r[inside] == "1"));
    assert!(rows.iter().any(|r| r[inside] == "1") && rows.iter().any(|r| r[inside] == "0"));
    let o = poroslide(&["field", "--pe0", "6", "--abar", "0.9"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("transient state"));
    let o = poroslide(&[
        "field",
        "--pe0",
        "6",
        "--abar",
        "0.9",
        "--abar-dot",
        "0.1",
        "--zeta",
        "0.95",
        "--points",
        "11",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("given state"));
    assert_bad_input(
        &[
            "field",
            "--pe0",
            "6",
            "--abar",
            "0.9",
            "--abar-dot",
            "0.1",
            "--zeta",
            "1.5",
        ],
        "--zeta",
    );
}

#[test]
fn stiction_map_has_no_peak_below_pe_one() {
    let o = poroslide(&[
        "stiction-map",
        "--pe0",
        "0.5:15",
        "--points",
        "8",
        "--static-time",
        "20s",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert_no_nan(&text);
    let (h, rows) = csv_table(&text);
    assert_eq!(rows.len(), 8);
    let i = h
        .iter()
        .position(|c| c == "critical_static_time_s")
        .unwrap();
    assert_eq!(rows[0][i], "", "no critical time at Pe0 = 0.5");
    let tc: Vec<f64> = rows[1..].iter().map(|r| r[i].parse().unwrap()).collect();
    assert!(
        tc.windows(2).all(|w| w[1] < w[0]),
        "t_c decreases with Pe0: {tc:?}"
    );
}

/// `steady --model free` (MODEL.md §10): the SI model's keys plus the line's.
#[test]
fn steady_with_the_free_line() {
    let o = poroslide(&["steady", "--model", "free", "--pe0", "6", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in [
        "pe0",
        "abar",
        "zeta",
        "friction_ratio",
        "lift",
        "elastic_load",
        "front_radius_bar",
        "rear_radius_bar",
        "detachment_angle_deg",
        "contour_theta_deg",
        "contour_rho_bar",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let abar = v["abar"].as_f64().unwrap();
    let rear = v["rear_radius_bar"].as_f64().unwrap();
    assert!(abar < 1.0 && rear < abar);
    assert_eq!(v["front_radius_bar"].as_f64().unwrap(), abar);
    let det = v["detachment_angle_deg"].as_f64().unwrap();
    assert!((95.0..=125.0).contains(&det), "{det}");
    let sum = v["lift"].as_f64().unwrap() + v["elastic_load"].as_f64().unwrap();
    assert!((sum - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    let rho = v["contour_rho_bar"].as_array().unwrap();
    assert!(rho.iter().all(|r| r.as_f64().unwrap() <= 1.0));
    // the circle below Pe0 = 1, the model's own options validated
    let o = poroslide(&["steady", "--model", "free", "--pe0", "0.8"]);
    assert!(
        o.status.success() && stdout(&o).contains("θ = 180"),
        "{}",
        stdout(&o)
    );
    let o = poroslide(&[
        "steady",
        "--model",
        "free",
        "--pe0",
        "3",
        "--line-nodes",
        "16",
        "--line-harmonics",
        "20",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("harmonics"), "{}", stderr(&o));
    // every model has a steady state; the circle says where it leaves its validity
    let o = poroslide(&["steady", "--model", "circular", "--pe0", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("Pe0 <= 1"), "{}", stderr(&o));
}

/// Where the SI family has no admissible shape the error suggests --model free.
#[test]
fn no_admissible_shape_suggests_the_free_line() {
    let o = poroslide(&[
        "slide",
        "--velocity",
        "90um/s",
        "--static-time",
        "60s",
        "--duration",
        "5s",
        "--points",
        "3",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stdout(&o));
    assert!(stderr(&o).contains("--model free"), "{}", stderr(&o));
}

/// `field --model free --grid` maps the free line's contact; zeros outside, never NaN.
#[test]
fn field_of_the_free_line() {
    let o = poroslide(&["field", "--model", "free", "--pe0", "10", "--grid", "41x31"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("MODEL.md section 10"));
    let (header, rows) = csv_table(&text);
    assert_eq!(
        header,
        [
            "x_bar",
            "y_bar",
            "inside",
            "p_bar",
            "sigma_bar",
            "elastic_bar"
        ]
    );
    assert_eq!(rows.len(), 41 * 31);
    let mut inside = 0;
    for r in &rows {
        let v: Vec<f64> = [3, 4, 5].iter().map(|&i| r[i].parse().unwrap()).collect();
        assert!(v.iter().all(|x| x.is_finite()));
        if r[2] == "1" {
            inside += 1;
        } else {
            assert!(v.iter().all(|&x| x == 0.0));
        }
    }
    assert!(inside > 41 * 31 / 2, "{inside}");
    let o = poroslide(&["field", "--model", "free", "--pe0", "10", "--points", "11"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = poroslide(&[
        "field",
        "--model",
        "free",
        "--pe0",
        "10",
        "--abar",
        "0.9",
        "--abar-dot",
        "0",
        "--zeta",
        "0.9",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

/// `field` is one path for every model with a field: the free line plots too, the
/// circle has its closed form (α = β = 0: `p̄ = Pe0 x̄(1 − x̄²)` on the axis at ā = 1),
/// the approximate law has none and says why (exit 2).
#[test]
fn field_of_every_model() {
    let png = std::env::temp_dir().join(format!("poroslide-field-{}.png", std::process::id()));
    let o = poroslide(&[
        "field",
        "--model",
        "free",
        "--pe0",
        "6",
        "--points",
        "21",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    let _ = std::fs::remove_file(&png);
    let o = poroslide(&[
        "field", "--model", "circular", "--pe0", "0.5", "--points", "5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("MODEL.md section 5"), "{text}");
    let (header, rows) = csv_table(&text);
    let (x, p) = (
        column(&header, &rows, "x_bar"),
        column(&header, &rows, "p_bar"),
    );
    for (x, p) in x.iter().zip(&p) {
        assert!((p - 0.5 * x * (1.0 - x * x)).abs() < 1e-15, "{x}: {p}");
    }
    let o = poroslide(&["field", "--model", "approx", "--pe0", "6"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("no pore pressure field"),
        "{}",
        stderr(&o)
    );
}

/// `steady --cavitation`: the tension columns beside the state's, reduced and in MPa
/// (on P = 2F/(π a0²)), the rear of the SI's contact in tension on the sliding axis;
/// the warning above Pe0 = 10 names the tension in MPa. Without the option the
/// columns are those of every model, unchanged.
#[test]
fn steady_cavitation_columns_and_warning() {
    let o = poroslide(&["steady", "--pe0", "4:12", "--points", "3", "--cavitation"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert_no_nan(&text);
    let (header, rows) = csv_table(&text);
    assert_eq!(header[0], "pe0");
    assert_eq!(header.len(), 17 + 10, "{header:?}");
    let (bar, mpa) = (
        column(&header, &rows, "min_stress_bar"),
        column(&header, &rows, "min_stress_mpa"),
    );
    let scale_mpa = 2.0 * 0.2 / (std::f64::consts::PI * 138.0e-6f64.powi(2)) * 1e-6;
    for (b, m) in bar.iter().zip(&mpa) {
        assert!(*b < 0.0, "{b}");
        assert!((m / b - scale_mpa).abs() < 0.01 * scale_mpa, "{m} / {b}");
    }
    // more tension as the contact slides faster; behind the centre, on the axis
    assert!(bar[2] < bar[1] && bar[1] < bar[0], "{bar:?}");
    assert!(column(&header, &rows, "min_stress_x_bar")
        .iter()
        .all(|&x| x < 0.0));
    assert!(column(&header, &rows, "min_stress_y_bar")
        .iter()
        .all(|&y| y == 0.0));
    let err = stderr(&o);
    assert!(
        err.contains("Pe0 = 12.000") && err.contains("MPa") && err.contains("cavitation"),
        "{err}"
    );
    let plain = poroslide(&["steady", "--pe0", "4:12", "--points", "3"]);
    let (plain_header, plain_rows) = csv_table(&stdout(&plain));
    assert_eq!(plain_header[..], header[..17]);
    for (a, b) in plain_rows.iter().zip(&rows) {
        assert_eq!(a[..], b[..17]);
    }
    // one state: text lines, and JSON with the same columns flat
    let o = poroslide(&["steady", "--pe0", "12", "--cavitation"]);
    assert!(
        stdout(&o).contains("tension         σ_min = -"),
        "{}",
        stdout(&o)
    );
    let o = poroslide(&["steady", "--pe0", "12", "--cavitation", "--json"]);
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(json["min_pressure_bar"].as_f64().unwrap() < 0.0);
    let o = poroslide(&[
        "steady",
        "--pe0",
        "6",
        "--cavitation",
        "--interfacial-stress",
        "10kPa",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

/// `stiction-map --cavitation`: the tension of each steady state beside the map's
/// columns (CSV and JSON), for the free line too.
#[test]
fn stiction_map_cavitation_columns() {
    let o = poroslide(&[
        "stiction-map",
        "--pe0",
        "2:8",
        "--points",
        "3",
        "--cavitation",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = csv_table(&stdout(&o));
    assert_eq!(rows.len(), 3);
    let stress = column(&header, &rows, "min_stress_bar");
    assert!(stress.iter().all(|&s| s < 0.0), "{stress:?}");
    assert!(column(&header, &rows, "steady_abar")
        .iter()
        .all(|&a| a < 1.0));
    let o = poroslide(&[
        "stiction-map",
        "--model",
        "free",
        "--pe0",
        "6:8",
        "--points",
        "2",
        "--cavitation",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let point = &json["points"][0];
    assert!(point["min_stress_mpa"].as_f64().unwrap() < 0.0, "{point}");
    assert!(point["steady_abar"].as_f64().is_some());
}

/// `compare-models`: both models side by side, one row per Pe0.
#[test]
fn compare_models_side_by_side() {
    let png = std::env::temp_dir().join(format!("poroslide-compare-{}.png", std::process::id()));
    let o = poroslide(&[
        "compare-models",
        "--pe0",
        "0.5:6",
        "--points",
        "3",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // --plot draws the three panels (a PNG much larger than an empty canvas)
    let bytes = std::fs::read(&png).unwrap();
    std::fs::remove_file(&png).ok();
    assert!(
        bytes.starts_with(b"\x89PNG") && bytes.len() > 20_000,
        "{}",
        bytes.len()
    );
    let (header, rows) = csv_table(&stdout(&o));
    assert_eq!(rows.len(), 3);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    // the circle for both below Pe0 = 1
    let a: f64 = rows[0][col("si_abar")].parse().unwrap();
    assert!((a - 1.0).abs() < 1e-12);
    assert_eq!(rows[0][col("free_abar")], "1.0");
    // at Pe0 = 6 the free line keeps more contact than the SI family
    let si: f64 = rows[2][col("si_abar")].parse().unwrap();
    let fr: f64 = rows[2][col("free_abar")].parse().unwrap();
    assert!(fr > si && fr < 1.0, "{fr} {si}");
}

/// `stiction-map --model free`: the free line's critical static times and peaks.
#[test]
fn stiction_map_with_the_free_line() {
    let o = poroslide(&[
        "stiction-map",
        "--model",
        "free",
        "--pe0",
        "0.5:12.4",
        "--points",
        "3",
        "--static-time",
        "60s",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = csv_table(&stdout(&o));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[0][col("peak")], "0");
    // at Pe0 = 12.4 after 60 s: a peak, and the model's own peak ratio exists (the SI
    // family has no admissible shape there)
    assert_eq!(rows[2][col("peak")], "1");
    let model_peak: f64 = rows[2][col("peak_over_steady_model")].parse().unwrap();
    assert!(model_peak > 1.0, "{model_peak}");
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
