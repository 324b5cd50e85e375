//! The friction law of MODEL.md §11 on the command line: the default law changes
//! no number, every friction-reporting command takes the options and gains the
//! `ft_poro_n`/`ft_interfacial_n` columns, bad values exit 2 naming the option, and
//! a steady-state file cannot tell `c` from `τ_0`.

use std::process::Output;

use crate::common::*;

/// Standard output and standard error as text.
fn text(o: &Output) -> (String, String) {
    (stdout(o), stderr(o))
}

/// The table without the given columns.
fn without(t: &(Vec<String>, Vec<Vec<String>>), drop: &[&str]) -> Vec<Vec<String>> {
    let keep: Vec<usize> = (0..t.0.len())
        .filter(|&i| !drop.contains(&t.0[i].as_str()))
        .collect();
    std::iter::once(&t.0)
        .chain(&t.1)
        .map(|r| keep.iter().map(|&i| r[i].clone()).collect())
        .collect()
}

/// The column `name` of a table, parsed as numbers.
fn numbers(t: &(Vec<String>, Vec<Vec<String>>), name: &str) -> Vec<f64> {
    column(&t.0, &t.1, name)
}

const PARTS: [&str; 2] = ["ft_poro_n", "ft_interfacial_n"];

#[test]
fn the_default_law_reproduces_slide_and_run_exactly() {
    let base = [
        "slide",
        "--velocity",
        "45um/s",
        "--static-time",
        "3s",
        "--duration",
        "20s",
        "--points",
        "11",
    ];
    let plain = poroslide(&base);
    assert!(plain.status.success());
    let mut with: Vec<&str> = base.to_vec();
    with.extend(["--friction-prefactor", "1", "--interfacial-stress", "0Pa"]);
    let law = poroslide(&with);
    assert!(law.status.success(), "{}", text(&law).1);
    let (p, l) = (csv_table(&text(&plain).0), csv_table(&text(&law).0));
    // the same header without the two new columns, which sit beside ft_n
    assert!(!p.0.iter().any(|h| PARTS.contains(&h.as_str())));
    let i = l.0.iter().position(|h| h == "ft_n").unwrap();
    assert_eq!(l.0[i + 1..i + 3], PARTS);
    assert_eq!(without(&p, &[]), without(&l, &PARTS));
    assert_eq!(numbers(&l, "ft_poro_n"), numbers(&p, "ft_n"));
    assert!(numbers(&l, "ft_interfacial_n").iter().all(|v| *v == 0.0));
    // and `run` without friction keys writes what it always wrote
    let run = poroslide(&["run", "examples/hold-then-slide.toml", "--points", "7"]);
    let (out, _) = text(&run);
    assert!(run.status.success() && !out.contains("ft_poro_n"));
}

#[test]
fn every_friction_command_takes_the_law() {
    let law = [
        "--interfacial-stress",
        "20kPa",
        "--interfacial-log-slope",
        "5kPa",
    ];
    let cases: Vec<Vec<&str>> = vec![
        vec![
            "slide",
            "--velocity",
            "10um/s",
            "--points",
            "5",
            "--model",
            "circular",
        ],
        vec![
            "slide",
            "--velocity",
            "45um/s",
            "--points",
            "5",
            "--model",
            "approx",
            "--steady-radius",
            "128um",
        ],
        vec!["run", "examples/velocity-steps.toml", "--points", "9"],
        vec!["steady", "--pe0", "1:6", "--points", "3"],
        vec!["steady", "--velocity", "45um/s"],
    ];
    for args in cases {
        let mut a = args.clone();
        a.extend(law);
        let o = poroslide(&a);
        let (out, err) = text(&o);
        assert!(o.status.success(), "{a:?}: {err}");
        let t = csv_table(&out);
        let (ft, poro, inter) = (
            numbers(&t, "ft_n"),
            numbers(&t, "ft_poro_n"),
            numbers(&t, "ft_interfacial_n"),
        );
        for k in 0..ft.len() {
            assert!((ft[k] - poro[k] - inter[k]).abs() <= 1e-12 * ft[k].abs().max(1e-30));
        }
        // sliding at v > v_ref: τ_i > 20 kPa, a positive interfacial part
        assert!(inter.iter().any(|v| *v > 0.0), "{a:?}");
        assert!(
            out.contains("friction: Ft = c Ft_poro + A tau_i(v)"),
            "{a:?}"
        );
    }
    // the stiction map's peak height with the whole law: smaller than without
    let map = |extra: &[&str]| {
        let mut a = vec!["stiction-map", "--pe0", "6", "--static-time", "30s"];
        a.extend(extra);
        let o = poroslide(&a);
        assert!(o.status.success(), "{}", text(&o).1);
        numbers(&csv_table(&text(&o).0), "peak_over_steady")[0]
    };
    let (plain, mixed) = (map(&[]), map(&["--interfacial-stress", "1MPa"]));
    assert!(mixed < plain && mixed > 1.0, "{plain} {mixed}");
    // synth sliding and transient record the truth of the law
    for args in [
        vec!["synth", "sliding", "--points", "5", "--duration", "5s"],
        vec![
            "synth",
            "transient",
            "--points",
            "5",
            "--velocity",
            "10um/s",
        ],
    ] {
        let mut a = args.clone();
        a.extend(law);
        let o = poroslide(&a);
        let (out, err) = text(&o);
        assert!(o.status.success(), "{a:?}: {err}");
        assert!(out.contains("truth (friction law"), "{out}");
    }
}

#[test]
fn bad_friction_values_exit_2_naming_the_option() {
    for (args, needle) in [
        (
            vec!["slide", "--interfacial-stress", "abc"],
            "--interfacial-stress",
        ),
        (
            vec!["slide", "--interfacial-stress", "5mm"],
            "--interfacial-stress",
        ),
        (
            vec!["slide", "--friction-prefactor", "-1"],
            "--friction-prefactor",
        ),
        (
            vec!["slide", "--interfacial-reference-velocity", "0um/s"],
            "--interfacial-reference-velocity",
        ),
        (
            // τ_i(0.1 µm/s) = 5 kPa + 5 kPa ln 0.1 < 0
            vec![
                "slide",
                "--velocity",
                "0.1um/s",
                "--interfacial-stress",
                "5kPa",
                "--interfacial-log-slope",
                "5kPa",
            ],
            "--interfacial-log-slope",
        ),
        (
            vec![
                "steady",
                "--pe0",
                "0.01:1",
                "--interfacial-stress",
                "1kPa",
                "--interfacial-log-slope",
                "1kPa",
            ],
            "negative",
        ),
        (
            vec!["synth", "transient", "--interfacial-log-slope", "1kPa"],
            "--velocity",
        ),
    ] {
        let o = poroslide(&args);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(
            !err.contains("panicked") && !err.to_lowercase().contains("nan"),
            "{err}"
        );
    }
}

#[test]
fn fit_sliding_separates_c_from_tau0_only_with_a_transient() {
    let dir = scratch_dir("interfacial-fit");
    let file = |name: &str| dir.join(name).display().to_string();
    let synth = |duration: &str, out: &str| {
        synth_to(
            out,
            &[
                "sliding",
                "--velocity",
                "45um/s",
                "--static-time",
                "3s",
                "--duration",
                duration,
                "--points",
                "80",
                "--force-noise",
                "0.5mN",
                "--interfacial-stress",
                "500kPa",
                "--seed",
                "5",
            ],
        )
    };
    let fit = |data: &str| {
        poroslide(&[
            "fit",
            "sliding",
            data,
            "--load",
            "200mN",
            "--velocity",
            "45um/s",
            "--static-time",
            "3s",
            "--fit-force",
            "--fit-interfacial",
            "--json",
        ])
    };
    synth("40s", &file("transient.csv"));
    let o = fit(&file("transient.csv"));
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let tau0 = j["interfacial_stress_pa"].as_f64().unwrap();
    let ci = &j["interfacial_stress_ci95_pa"];
    assert!(
        ci[0].as_f64().unwrap() < 500e3 && 500e3 < ci[1].as_f64().unwrap(),
        "{tau0} {ci}"
    );
    assert!(j["correlation_c_tau_0"].as_f64().unwrap() < 0.0);
    assert!(j["interfacial_share"].as_f64().unwrap() > 0.05);
    // the same run recorded only once steady (t_sli >= 150 s)
    synth("300s", &file("long.csv"));
    let long = std::fs::read_to_string(file("long.csv")).unwrap();
    let steady: String = long
        .lines()
        .filter(|l| {
            l.starts_with('#')
                || l.starts_with("t_sli_s")
                || l.split(',').next().unwrap().parse::<f64>().unwrap() >= 150.0
        })
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(file("steady.csv"), steady).unwrap();
    let o = fit(&file("steady.csv"));
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{out}");
    assert!(err.contains("c and tau_0 cannot be told apart"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn power_law_reports_the_exponent_of_the_mixed_law() {
    let dir = scratch_dir("interf-pl");
    let mut files = Vec::new();
    for (a_ini, seed) in [("110um", "8"), ("140um", "9")] {
        let f = dir.join(format!("{a_ini}.csv")).display().to_string();
        let o = poroslide(&[
            "synth",
            "transient",
            "--initial-radius",
            a_ini,
            "--force-noise",
            "0.05mN",
            "--interfacial-stress",
            "200kPa",
            "--seed",
            seed,
            "--out",
            &f,
        ]);
        assert!(o.status.success(), "{}", text(&o).1);
        files.push(f);
    }
    let mut args = vec!["fit", "power-law"];
    args.extend(files.iter().map(String::as_str));
    args.extend([
        "--steady-from",
        "30s",
        "--interfacial-stress",
        "200kPa",
        "--json",
    ]);
    let o = poroslide(&args);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let n = j["exponent"].as_f64().unwrap();
    let mixed = j["exponent_mixed_law"].as_f64().unwrap();
    let share = j["interfacial_share"].as_f64().unwrap();
    // π (128 µm)² · 200 kPa / 30 mN ≈ 0.34 of the steady friction is interfacial
    assert!(share > 0.2 && share < 0.5, "{share}");
    assert!(mixed < 4.2, "{mixed}");
    // the fitted exponent is the one the mixed law predicts, not 9/2
    assert!((n - mixed).abs() < 0.1, "{n} vs {mixed}");
    std::fs::remove_dir_all(&dir).ok();
}
