//! every `--json` report says what it is the answer to — film, probe,
//! load, scales, model and its settings, friction law, and the inputs.

use std::process::Command;

use serde_json::Value;

use crate::common::*;

fn json(args: &[&str]) -> Value {
    let mut args = args.to_vec();
    args.push("--json");
    let o = poroslide(&args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    serde_json::from_slice(&o.stdout).expect("JSON")
}

#[test]
fn steady_on_the_film_carries_the_describe_film_and_scales() {
    let d = json(&["describe", "--velocity", "45um/s"]);
    let v = json(&["steady", "--velocity", "45um/s"]);
    let c = &v["context"];
    assert_eq!(c["units"], "dimensional");
    assert_eq!(c["setup"]["film"]["thickness_m"], d["thickness_m"]);
    assert_eq!(c["setup"]["film"]["thickness_m"], 1.5e-6);
    assert_eq!(c["setup"]["film"]["modulus_pa"], d["modulus_pa"]);
    assert_eq!(
        c["setup"]["film"]["mobility_m4_per_n_s"],
        d["mobility_m4_per_n_s"]
    );
    assert_eq!(c["setup"]["radius_m"], 0.0259);
    assert_eq!(c["setup"]["load_n"], 0.2);
    for k in ["a0_m", "tau_s", "pressure_scale_pa"] {
        assert_eq!(c["scales"][k], d[k], "{k}");
    }
    assert_eq!(c["velocity_m_per_s"], 45e-6);
    assert_eq!(c["model"]["kind"], "si");
    assert_eq!(c["model"]["edge_band"], 0.01);
    assert_eq!(c["model"]["edge_scope"], "contour");
    assert_eq!(c["model"]["harmonics"], 24);
    assert!(c.get("friction").is_none());
    // the result's own keys are where they were
    assert_eq!(v["pe0"], d["pe0"]);
    assert_eq!(v["a0_m"], d["a0_m"]);
}

#[test]
fn steady_in_reduced_units_says_so_and_has_no_film() {
    let v = json(&["steady", "--pe0", "6", "--edge-band", "0.02"]);
    let c = &v["context"];
    assert_eq!(c["units"], "reduced");
    assert!(c["setup"].is_null() && c["scales"].is_null());
    assert!(c.get("velocity_m_per_s").is_none());
    assert_eq!(c["model"]["edge_band"], 0.02);
    assert_eq!(v["pe0"], 6.0);
    // a sweep: the states under "states", one context
    let v = json(&["steady", "--pe0", "2:4", "--points", "3"]);
    assert_eq!(v["states"].as_array().unwrap().len(), 3);
    assert_eq!(v["states"][2]["pe0"], 4.0);
    assert_eq!(v["context"]["units"], "reduced");
}

#[test]
fn a_friction_law_puts_steady_on_the_film_and_is_recorded() {
    let v = json(&[
        "steady",
        "--pe0",
        "6",
        "--interfacial-stress",
        "20kPa",
        "--load",
        "100mN",
    ]);
    let c = &v["context"];
    assert_eq!(c["units"], "dimensional");
    assert_eq!(c["setup"]["load_n"], 0.1);
    assert_eq!(c["friction"]["stress_pa"], 20e3);
    assert_eq!(c["friction"]["prefactor"], 1.0);
    assert_eq!(c["friction"]["reference_velocity_m_per_s"], 1e-6);
    assert!(v["ft_n"].is_number());
}

#[test]
fn stiction_map_and_field_carry_their_context() {
    let v = json(&[
        "stiction-map",
        "--pe0",
        "2:6",
        "--points",
        "3",
        "--static-time",
        "20s",
        "--thickness",
        "2um",
    ]);
    let c = &v["context"];
    assert_eq!(c["units"], "dimensional");
    assert_eq!(c["setup"]["film"]["thickness_m"], 2e-6);
    assert_eq!(c["static_time_s"], 20.0);
    let a0 = c["scales"]["a0_m"].as_f64().unwrap();
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    let row = &points[1];
    assert_eq!(
        row["steady_radius_m"].as_f64().unwrap(),
        row["steady_abar"].as_f64().unwrap() * a0
    );

    let f = json(&["field", "--pe0", "6", "--points", "5"]);
    assert_eq!(f["context"]["units"], "reduced");
    assert!(f["context"]["setup"].is_null());
    assert_eq!(f["x"].as_array().unwrap().len(), 5);
    let f = json(&["field", "--velocity", "45um/s", "--points", "5"]);
    assert_eq!(f["context"]["units"], "dimensional");
    assert_eq!(f["context"]["velocity_m_per_s"], 45e-6);
    assert_eq!(f["context"]["scales"]["tau_s"], 19.0);
}

#[test]
fn fits_carry_their_inputs_data_and_starting_values() {
    let dir = scratch_dir("context");
    let file = dir.join("indentation.csv");
    let f = file.to_str().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_poroslide"))
        .args([
            "synth",
            "indentation",
            "--load",
            "100mN",
            "--seed",
            "3",
            "--out",
            f,
        ])
        .output()
        .unwrap();
    assert!(o.status.success());
    let v = json(&[
        "fit",
        "indentation",
        f,
        "--load",
        "100mN",
        "--thickness",
        "2um",
    ]);
    let c = &v["context"];
    assert_eq!(c["inputs"]["load_n"], 0.1);
    assert_eq!(c["inputs"]["thickness_m"], 2e-6);
    assert_eq!(c["inputs"]["probe_radius_m"], 0.0259);
    assert_eq!(c["inputs"]["fit_time_offset"], false);
    assert_eq!(c["data"][0]["file"], f);
    assert_eq!(c["data"][0]["time_column"], "t_s");
    assert_eq!(c["data"][0]["rows"], v["points"]);
    assert!(c["start"]["a0_m"].as_f64().unwrap() > 0.0);
    assert!(c["start"]["tau_s"].as_f64().unwrap() > 0.0);
    std::fs::remove_dir_all(&dir).unwrap();

    let v = json(&["fit", "campaign", "examples/campaign/campaign.toml"]);
    let c = &v["context"]["inputs"];
    assert_eq!(c["model"]["kind"], "si");
    assert_eq!(c["model"]["edge_band"], 0.01);
    assert_eq!(c["friction"]["prefactor"], 1.0);
    let runs = c["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3);
    assert_eq!(runs[1]["kind"], "sliding");
    assert_eq!(runs[1]["velocity_m_per_s"], 45e-6);
    assert_eq!(runs[1]["static_time_s"], 3.0);
    assert_eq!(runs[2]["load_n"], 0.1);
    assert_eq!(v["context"]["data"].as_array().unwrap().len(), 3);
    assert!(v["context"]["start"]["modulus_pa"].is_number());
}
