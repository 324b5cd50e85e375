//! The contact models through the binary: `steady`, `field`, `stiction-map` and
//! `compare-models` with the SI shape, the free line and the closed forms, their
//! contract columns, the cavitation columns, and no NaN anywhere.

use crate::common::*;

#[test]
fn default_slide_uses_the_numerical_model_and_no_nan() {
    let text = stdout_of(&[
        "slide",
        "--velocity",
        "45um/s",
        "--static-time",
        "51.9s",
        "--points",
        "21",
    ]);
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
    let text = stdout_of(&["steady", "--pe0", "2:12", "--points", "11"]);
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
    let text = stdout_of(&["field", "--pe0", "6", "--points", "101"]);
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
    let text = stdout_of(&["field", "--pe0", "6", "--grid", "21x11"]);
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
    assert!(stdout_of(&[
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
    ])
    .contains("given state"));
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
    let text = stdout_of(&[
        "stiction-map",
        "--pe0",
        "0.5:15",
        "--points",
        "8",
        "--static-time",
        "20s",
    ]);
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
    let text = stdout_of(&["field", "--model", "free", "--pe0", "10", "--grid", "41x31"]);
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
    let text = stdout_of(&[
        "field", "--model", "circular", "--pe0", "0.5", "--points", "5",
    ]);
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
