//! Integration tests of `poroslide fit ...` and `poroslide synth ...`: the real binary.

use std::path::Path;
use std::process::Command;

use crate::common::*;

#[test]
fn synth_then_fit_indentation_recovers_the_film() {
    let d = scratch_dir("fit-indent");
    let file = d.join("ind.csv").display().to_string();
    synth_to(
        &file,
        &[
            "indentation",
            "--load",
            "200mN",
            "--noise",
            "0.5um",
            "--seed",
            "7",
        ],
    );
    let res = d.join("res.csv").display().to_string();
    let out = poroslide(&[
        "fit",
        "indentation",
        &file,
        "--load",
        "200mN",
        "--radius",
        "25.9mm",
        "--thickness",
        "1.5um",
        "--json",
        "--residuals",
        &res,
    ]);
    let v = json_stdout(&out);
    for key in [
        "a0_m",
        "tau_s",
        "a0_stderr_m",
        "tau_stderr_s",
        "modulus_pa",
        "mobility_m4_per_n_s",
        "rms_residual_m",
        "r_squared",
        "points",
        "iterations",
        "termination",
        "a0_ci95_m",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    let a0 = v["a0_m"].as_f64().unwrap();
    let se = v["a0_stderr_m"].as_f64().unwrap();
    assert!((a0 - 138e-6).abs() < 4.0 * se, "{a0} ± {se}");
    assert!(
        (v["tau_s"].as_f64().unwrap() - 19.0).abs() < 4.0 * v["tau_stderr_s"].as_f64().unwrap()
    );
    assert_eq!(v["points"], 200);
    let residuals = std::fs::read_to_string(&res).unwrap();
    assert!(residuals.contains("run,quantity,x,observed,fitted,residual"));
    assert_eq!(
        residuals.lines().filter(|l| !l.starts_with('#')).count(),
        201
    );
    // human-readable
    let out = poroslide(&[
        "fit",
        "indentation",
        &file,
        "--load",
        "200mN",
        "--fit-time-offset",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(
        text.contains("a0")
            && text.contains("µm")
            && text.contains("95 % CI")
            && text.contains("t0"),
        "{text}"
    );
}

#[test]
fn transient_and_power_law_fits() {
    let d = scratch_dir("fit-transient");
    let file = d.join("tr.csv").display().to_string();
    synth_to(
        &file,
        &[
            "transient",
            "--initial-radius",
            "140um",
            "--force-noise",
            "0.3mN",
        ],
    );
    let v = json_stdout(&poroslide(&[
        "fit",
        "transient",
        &file,
        "--tau",
        "19s",
        "--a0",
        "138um",
        "--json",
    ]));
    for key in [
        "steady_radius_m",
        "relaxation_time_s",
        "initial_radius_m",
        "steady_radius_stderr_m",
        "relaxation_time_stderr_s",
        "initial_radius_stderr_m",
        "rms_residual_m",
        "r_squared",
        "points",
        "predicted_relaxation_time_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["transient"], "overshoot");
    assert!(
        (v["relaxation_time_s"].as_f64().unwrap() - 7.0).abs()
            < 4.0 * v["relaxation_time_stderr_s"].as_f64().unwrap()
    );
    let v = json_stdout(&poroslide(&[
        "fit",
        "transient",
        &file,
        "--initial-radius",
        "140um",
        "--json",
    ]));
    assert_eq!(v["parameters"], 2);
    let v = json_stdout(&poroslide(&[
        "fit",
        "power-law",
        &file,
        "--steady-from",
        "30s",
        "--json",
    ]));
    let n = v["exponent"].as_f64().unwrap();
    assert!(
        (n - 4.5).abs() < 4.0 * v["exponent_stderr"].as_f64().unwrap() + 0.05,
        "{v}"
    );
}

#[test]
fn lab_spellings_are_read() {
    let d = scratch_dir("fit-lab");
    // semicolons, decimal commas, units in parentheses, minutes and micrometres
    let mut text = String::from("# exported by the lab software\nTime (min);Radius (µm)\n");
    let out = poroslide(&["synth", "indentation", "--points", "40", "--noise", "0.2um"]);
    for line in String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
    {
        let (t, a) = line.split_once(',').unwrap();
        let t: f64 = t.parse().unwrap();
        let a: f64 = a.parse().unwrap();
        text += &format!(
            "{};{}\n",
            format!("{}", t / 60.0).replace('.', ","),
            format!("{}", a * 1e6).replace('.', ",")
        );
    }
    let file = write_file(&d, "lab.csv", &text);
    let v = json_stdout(&poroslide(&[
        "fit",
        "indentation",
        &file,
        "--load",
        "200mN",
        "--json",
    ]));
    assert!(
        (v["a0_m"].as_f64().unwrap() / 138e-6 - 1.0).abs() < 0.01,
        "{v}"
    );
    // explicit columns and units, tab separated
    let mut text = String::from("frame\tR\n");
    for line in String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
    {
        let (t, a) = line.split_once(',').unwrap();
        let t: f64 = t.parse().unwrap();
        let a: f64 = a.parse().unwrap();
        text += &format!("{}\t{}\n", t * 1e3, a * 1e6);
    }
    let file = write_file(&d, "cols.csv", &text);
    let v = json_stdout(&poroslide(&[
        "fit",
        "indentation",
        &file,
        "--load",
        "200mN",
        "--time-column",
        "frame",
        "--time-unit",
        "ms",
        "--radius-column",
        "R",
        "--radius-unit",
        "um",
        "--json",
    ]));
    assert!(
        (v["a0_m"].as_f64().unwrap() / 138e-6 - 1.0).abs() < 0.01,
        "{v}"
    );
}

fn bad(args: &[&str], expect: &[&str]) {
    let out = poroslide(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        out.stdout.is_empty(),
        "no answer on stdout: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    for e in expect {
        assert!(err.contains(e), "{args:?}: expected '{e}' in: {err}");
    }
}

#[test]
fn bad_files_exit_2_with_file_and_line() {
    let d = scratch_dir("fit-bad");
    let ind = |f: &str| {
        vec![
            "fit".to_string(),
            "indentation".into(),
            f.to_string(),
            "--load".into(),
            "200mN".into(),
        ]
    };
    let call = |f: &str, expect: &[&str]| {
        let a = ind(f);
        let a: Vec<&str> = a.iter().map(|s| s.as_str()).collect();
        bad(&a, expect);
    };
    let f = write_file(&d, "text.csv", "t_s,a_m\n1,1e-5\n2,abc\n3,3e-5\n");
    call(&f, &["text.csv", "line 3", "'abc' is not a number"]);
    let f = write_file(&d, "nan.csv", "t_s,a_m\n1,1e-5\n2,NaN\n3,3e-5\n");
    call(&f, &["nan.csv", "line 3", "not finite"]);
    let f = write_file(&d, "inf.csv", "t_s,a_m\n1,1e-5\n2,2e-5\n3,inf\n");
    call(&f, &["inf.csv", "line 4", "not finite"]);
    let f = write_file(&d, "order.csv", "t_s,a_m\n1,1e-5\n3,2e-5\n2,3e-5\n");
    call(&f, &["order.csv", "line 4", "not strictly increasing"]);
    let f = write_file(&d, "cols.csv", "time,width\n1,1e-5\n2,2e-5\n");
    call(
        &f,
        &[
            "cols.csv",
            "no contact radius column",
            "columns found: 'time', 'width'",
        ],
    );
    let f = write_file(&d, "notime.csv", "x,a_m\n1,1e-5\n2,2e-5\n");
    call(&f, &["notime.csv", "no time column", "columns found"]);
    let f = write_file(&d, "few.csv", "t_s,a_m\n1,1e-5\n2,2e-5\n");
    call(&f, &["few.csv", "2 data points", "at least 3"]);
    let f = write_file(&d, "empty.csv", "");
    call(&f, &["empty.csv", "empty"]);
    let f = write_file(&d, "header.csv", "# comment\nt_s,a_m\n");
    call(&f, &["header.csv", "empty"]);
    let f = write_file(&d, "unit.csv", "t [s],a [mN]\n1,1\n2,2\n3,3\n");
    call(&f, &["unit.csv", "a [mN]"]);
    let missing = d.join("nope.csv").display().to_string();
    call(&missing, &["nope.csv", "no such file"]);
    // power law needs a force column
    let f = write_file(&d, "noforce.csv", "t_s,a_m\n1,1e-5\n2,2e-5\n3,3e-5\n");
    bad(
        &["fit", "power-law", &f],
        &["noforce.csv", "friction force"],
    );
    // a flat record cannot give a relaxation time: say so, no confident answer
    let f = write_file(
        &d,
        "flat.csv",
        &(String::from("t_s,a_m\n") + &(0..30).map(|i| format!("{i},1e-4\n")).collect::<String>()),
    );
    bad(&["fit", "transient", &f], &["cannot be determined"]);
    // campaign errors name the file
    let c = write_file(&d, "bad.toml", "thickness = \"1.5um\"\n[[run]]\nfile = \"nope.csv\"\nkind = \"sliding\"\nload = \"200mN\"\n");
    bad(&["fit", "campaign", &c], &["bad.toml", "velocity"]);
    let c = write_file(
        &d,
        "bad2.toml",
        "[[run]]\nfile = \"text.csv\"\nkind = \"indentation\"\nload = \"200mN\"\n",
    );
    bad(&["fit", "campaign", &c], &["text.csv", "line 3"]);
}

#[test]
fn example_campaign_fits() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/campaign/campaign.toml");
    let v = json_stdout(&poroslide(&[
        "fit",
        "campaign",
        root.to_str().unwrap(),
        "--json",
    ]));
    for key in [
        "modulus_pa",
        "modulus_stderr_pa",
        "mobility_m4_per_n_s",
        "mobility_stderr_m4_per_n_s",
        "rms_residual_m",
        "r_squared",
        "points",
        "runs",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["runs"].as_array().unwrap().len(), 3);
    // truth: the PDMA film
    let e = v["modulus_pa"].as_f64().unwrap();
    assert!(
        (e / 27.278e6 - 1.0).abs() < 4.0 * v["modulus_stderr_pa"].as_f64().unwrap() / e + 1e-3,
        "{e}"
    );
}

/// Independent check with scipy's `curve_fit` (python3 with scipy required).
/// Ignored by a plain `cargo test`; `.ci/run` installs scipy and runs it with
/// `--ignored`, and then a missing scipy is a failure, not a skip.
#[test]
#[ignore = "needs python3 with scipy; .ci/run runs it"]
fn indentation_agrees_with_scipy_curve_fit() {
    let probe = Command::new("python3")
        .args(["-c", "import scipy"])
        .output();
    match probe {
        Ok(o) if o.status.success() => {}
        Ok(o) => panic!(
            "python3 cannot import scipy (install it: python3 -m pip install scipy): {}",
            String::from_utf8_lossy(&o.stderr)
        ),
        Err(e) => panic!("python3 is not available: {e}"),
    }
    let d = scratch_dir("fit-scipy");
    let file = d.join("ind.csv").display().to_string();
    synth_to(&file, &["indentation", "--noise", "0.8um", "--seed", "3"]);
    let v = json_stdout(&poroslide(&[
        "fit",
        "indentation",
        &file,
        "--load",
        "200mN",
        "--json",
    ]));
    let script = r#"
import sys, json, numpy as np
from scipy.optimize import curve_fit, brentq
d = np.loadtxt(sys.argv[1], delimiter=',', comments='#', skiprows=4)
t, a = d[:, 0], d[:, 1]
def abar(tb):
    if tb <= 0: return 0.0
    f = lambda x: np.arctanh(x*x) - x*x - tb
    return brentq(f, 0.0, 1.0 - 1e-16, xtol=1e-15, rtol=1e-15)
def model(t, a0, tau):
    return np.array([a0 * abar(ti / tau) for ti in t])
p, cov = curve_fit(model, t, a, p0=[1.05 * a.max(), 10.0], xtol=1e-14, ftol=1e-14)
print(json.dumps({"a0": p[0], "tau": p[1], "a0_se": float(np.sqrt(cov[0, 0])), "tau_se": float(np.sqrt(cov[1, 1]))}))
"#;
    let out = Command::new("python3")
        .args(["-c", script, &file])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rel = |a: &serde_json::Value, b: &serde_json::Value| {
        (a.as_f64().unwrap() / b.as_f64().unwrap() - 1.0).abs()
    };
    assert!(rel(&v["a0_m"], &s["a0"]) < 1e-4);
    assert!(rel(&v["tau_s"], &s["tau"]) < 1e-4);
    assert!(rel(&v["a0_stderr_m"], &s["a0_se"]) < 0.1);
    assert!(rel(&v["tau_stderr_s"], &s["tau_se"]) < 0.1);
}

#[test]
fn every_fit_takes_plot() {
    let d = scratch_dir("fit-plot");
    let ind = d.join("ind.csv").display().to_string();
    synth_to(&ind, &["indentation", "--seed", "5"]);
    let png = d.join("ind.png");
    let o = poroslide(&[
        "fit",
        "indentation",
        &ind,
        "--load",
        "200mN",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.starts_with(b"\x89PNG") && bytes.len() > 10_000);
    let tr = d.join("tr.csv").display().to_string();
    synth_to(&tr, &["transient", "--seed", "5"]);
    let svg = d.join("tr.svg");
    let o = poroslide(&["fit", "transient", &tr, "--plot", svg.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let o = poroslide(&[
        "fit",
        "transient",
        &tr,
        "--plot",
        d.join("tr.pdf").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
}

/// `fit sliding --model free`: the free contact line fitted to synthetic
/// SI-model data at Pe0 = 0.69, where both models are the exact circle, recovers
/// the film within its 95 % intervals.
#[test]
fn free_line_sliding_fit_recovers_the_film_in_the_circle_regime() {
    let d = scratch_dir("fit-free-fit");
    let synth = poroslide(&[
        "synth",
        "sliding",
        "--velocity",
        "5um/s",
        "--static-time",
        "10s",
        "--duration",
        "30s",
        "--points",
        "16",
        "--noise",
        "0.1um",
        "--seed",
        "3",
    ]);
    assert!(
        synth.status.success(),
        "{}",
        String::from_utf8_lossy(&synth.stderr)
    );
    let file = write_file(&d, "s5.csv", &String::from_utf8_lossy(&synth.stdout));
    let o = poroslide(&[
        "fit",
        "sliding",
        &file,
        "--load",
        "200mN",
        "--velocity",
        "5um/s",
        "--static-time",
        "10s",
        "--model",
        "free",
        "--json",
    ]);
    let j = json_stdout(&o);
    for (key, truth) in [
        ("modulus_ci95_pa", 2.727814e7),
        ("mobility_ci95_m4_per_n_s", 9.186071e-18),
    ] {
        let (lo, hi) = (j[key][0].as_f64().unwrap(), j[key][1].as_f64().unwrap());
        assert!(
            lo <= truth && truth <= hi,
            "{key}: {lo} .. {hi} misses {truth}"
        );
    }
    std::fs::remove_dir_all(&d).ok();
}

/// `fit sliding --model si,circular` fits both models to one record and prefers the one
/// that made it; every score is finite and the Akaike weights sum to one.
#[test]
fn a_model_comparison_prefers_the_model_that_made_the_data() {
    let d = scratch_dir("fit-compare");
    let file = d.join("sliding.csv").display().to_string();
    synth_to(
        &file,
        &[
            "sliding",
            "--velocity",
            "45um/s",
            "--static-time",
            "3s",
            "--duration",
            "30s",
            "--points",
            "40",
            "--noise",
            "0.3um",
        ],
    );
    let base = [
        "fit",
        "sliding",
        file.as_str(),
        "--load",
        "200mN",
        "--velocity",
        "45um/s",
        "--static-time",
        "3s",
    ];
    let mut args = base.to_vec();
    args.extend(["--model", "si,circular", "--json"]);
    let v = json_stdout(&poroslide(&args));
    assert_eq!(v["preferred"], "si", "{v}");
    let scores = v["scores"].as_array().unwrap();
    assert_eq!(scores.len(), 2);
    let weights: f64 = scores
        .iter()
        .map(|s| s["akaike_weight"].as_f64().unwrap())
        .sum();
    assert!((weights - 1.0).abs() < 1e-9);
    for s in scores {
        for key in ["aic", "bic", "chi_squared", "delta_aic"] {
            assert!(s[key].as_f64().unwrap().is_finite(), "{key}: {s}");
        }
    }
    assert!(scores[1]["delta_aic"].as_f64().unwrap() > 10.0, "{v}");
    // the text table names both and the preferred one
    let mut args = base.to_vec();
    args.extend(["--model", "si,circular"]);
    let out = poroslide(&args);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("model si:") && text.contains("model circular:"),
        "{text}"
    );
    assert!(text.contains("preferred: the si model"), "{text}");
}
