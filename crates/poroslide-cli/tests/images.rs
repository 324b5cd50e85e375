//! Integration tests of `poroslide images synth|measure` on the real binary: the
//! synth → measure round trip, bad stacks (exit 2, file and frame named), overlays,
//! plots, contours, and the measure CSV read by `fit` without column options.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::*;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Columns of a CSV (comments dropped) by header, empty cells as None.
fn columns(text: &str) -> std::collections::BTreeMap<String, Vec<Option<f64>>> {
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let mut cols: std::collections::BTreeMap<String, Vec<Option<f64>>> =
        header.iter().map(|h| (h.clone(), Vec::new())).collect();
    for l in lines {
        for (h, cell) in header.iter().zip(l.split(',')) {
            cols.get_mut(h).unwrap().push(cell.parse().ok());
        }
    }
    cols
}

/// A synthetic indentation stack at the paper's defaults: 600 × 600 px of 0.95 µm,
/// 200 mN on a 25.9 mm sphere (a0 = 138 µm ≈ 145 px, four dark fringes in view).
fn synth_indentation(dir: &Path, frames: usize) -> (PathBuf, PathBuf) {
    let stack = dir.join("stack.tif");
    let truth = dir.join("truth.csv");
    let o = poroslide(&[
        "images",
        "synth",
        "--out",
        s(&stack),
        "--truth",
        s(&truth),
        "--duration",
        "30s",
        "--frames",
        &frames.to_string(),
        "--seed",
        "3",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    (stack, truth)
}

/// `images measure <stack> --pixel-size 0.95um --frame-interval <frame_interval>`
/// (the pixel size of the synthetic stacks) with the options `extra`.
fn measure_stack(stack: &str, frame_interval: &str, extra: &[&str]) -> Output {
    let mut args = vec![
        "images",
        "measure",
        stack,
        "--pixel-size",
        "0.95um",
        "--frame-interval",
        frame_interval,
    ];
    args.extend_from_slice(extra);
    poroslide(&args)
}

#[test]
fn synth_then_measure_recovers_the_radii_and_fit_reads_the_csv() {
    let dir = scratch_dir("images-roundtrip");
    let (stack, truth) = synth_indentation(&dir, 12);
    let measured = dir.join("measured.csv");
    let contour = dir.join("contour.csv");
    let plot = dir.join("radii.png");
    let o = measure_stack(
        s(&stack),
        "2.5s",
        &[
            "--start-time",
            "2.5s",
            "--sliding-direction",
            "0",
            "--out",
            s(&measured),
            "--contour",
            s(&contour),
            "--plot",
            s(&plot),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let m = columns(&std::fs::read_to_string(&measured).unwrap());
    for key in [
        "frame",
        "t_s",
        "a_m",
        "a_stderr_m",
        "rear_radius_m",
        "rear_radius_stderr_m",
        "zeta",
        "zeta_stderr",
        "center_x_px",
        "center_y_px",
        "sliding_direction_deg",
        "area_m2",
        "fringe_contrast",
        "residual",
        "flags",
    ] {
        assert!(m.contains_key(key), "no column {key}: {:?}", m.keys());
    }
    let t = columns(&std::fs::read_to_string(&truth).unwrap());
    assert_eq!(m["a_m"].len(), 12);
    for (i, (am, at)) in m["a_m"].iter().zip(&t["a_m"]).enumerate() {
        let (am, at) = (am.expect("measured"), at.unwrap());
        // within a pixel of the truth
        assert!((am - at).abs() < 0.95e-6, "frame {i}: {am} vs {at}");
        assert!((m["t_s"][i].unwrap() - t["t_s"][i].unwrap()).abs() < 1e-9);
    }
    let contour_text = std::fs::read_to_string(&contour).unwrap();
    assert!(contour_text
        .lines()
        .any(|l| l.starts_with("frame,theta_deg,rho_m,rho_stderr_m")));
    assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
    // the fit reads t_s and a_m (and weights by a_stderr_m) without column options
    let o = poroslide(&[
        "fit",
        "indentation",
        s(&measured),
        "--load",
        "200mN",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("\"tau_s\""));
}

/// `fit campaign --json` of the campaign file `toml` written into `dir`.
fn fit_campaign(dir: &Path, name: &str, toml: &str) -> serde_json::Value {
    let file = dir.join(name);
    std::fs::write(&file, toml).unwrap();
    let o = poroslide(&["fit", "campaign", s(&file), "--json"]);
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

#[test]
fn a_campaign_naming_a_stack_fits_as_its_measured_csv() {
    let dir = scratch_dir("images-campaign");
    let (_, _) = synth_indentation(&dir, 8);
    let o = measure_stack(
        s(&dir.join("stack.tif")),
        "3.75s",
        &[
            "--start-time",
            "3.75s",
            "--sliding-direction",
            "0",
            "--out",
            s(&dir.join("measured.csv")),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let from_csv = fit_campaign(
        &dir,
        "csv.toml",
        "[[run]]\nfile = \"measured.csv\"\nkind = \"indentation\"\nload = \"200mN\"\n",
    );
    let from_stack = fit_campaign(
        &dir,
        "stack.toml",
        "[[run]]\nkind = \"indentation\"\nload = \"200mN\"\n\
         [run.stack]\npath = \"stack.tif\"\npixel_size = \"0.95um\"\n\
         frame_interval = \"3.75s\"\nstart_time = \"3.75s\"\nsliding_direction = 0\n",
    );
    for key in [
        "modulus_pa",
        "modulus_stderr_pa",
        "mobility_m4_per_n_s",
        "mobility_stderr_m4_per_n_s",
        "rms_residual_m",
    ] {
        let (a, b) = (from_csv[key].as_f64(), from_stack[key].as_f64());
        assert!(a.is_some() && a == b, "{key}: {a:?} (csv) vs {b:?} (stack)");
    }
    // the same points, weighted alike (the CSV's radii are weighted by a_stderr_m: an
    // unweighted stack fit would differ in every digit above)
    assert_eq!(from_csv["points"], from_stack["points"]);
    // a stack's options are checked by name
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "[[run]]\nkind = \"indentation\"\nload = \"200mN\"\n\
         [run.stack]\npath = \"stack.tif\"\npixel_size = \"0.95um\"\n",
    )
    .unwrap();
    let o = poroslide(&["fit", "campaign", s(&bad)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("frame_interval and frame_times"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn measure_json_matches_the_csv() {
    let dir = scratch_dir("images-json");
    let (stack, _) = synth_indentation(&dir, 3);
    let csv = measure_stack(s(&stack), "1s", &[]);
    assert!(csv.status.success(), "{}", stderr(&csv));
    let json = measure_stack(s(&stack), "1s", &["--json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&json)).unwrap();
    let a = columns(&stdout(&csv))["a_m"].clone();
    let rows = v["measurements"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    for (row, a) in rows.iter().zip(a) {
        assert_eq!(row["a_m"].as_f64(), a);
    }
    assert!(v["contours"].as_array().unwrap().len() >= 3);
}

#[test]
fn overlays_are_written_for_the_chosen_frames() {
    let dir = scratch_dir("images-overlay");
    let (stack, _) = synth_indentation(&dir, 4);
    let out = dir.join("overlays");
    let o = measure_stack(
        s(&stack),
        "1s",
        &[
            "--sliding-direction",
            "0",
            "--overlay",
            s(&out),
            "--overlay-frames",
            "0,-1",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, vec!["frame_00000.png", "frame_00003.png"]);
    let png = std::fs::read(out.join("frame_00003.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
}

#[test]
fn the_threshold_method_warns_that_it_is_biased() {
    let dir = scratch_dir("images-threshold");
    let (stack, _) = synth_indentation(&dir, 2);
    let o = measure_stack(s(&stack), "1s", &["--method", "threshold"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("biased"), "{}", stderr(&o));
}

fn assert_exit_2(args: &[&str], needles: &[&str]) {
    let o = poroslide(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    // warnings about frames measured before the error may come first
    let e = stderr(&o);
    let errors: Vec<&str> = e.lines().filter(|l| l.starts_with("error: ")).collect();
    assert_eq!(errors.len(), 1, "one error line: {e}");
    let e = errors[0];
    for n in needles {
        assert!(e.contains(n), "{args:?}: '{n}' not in {e}");
    }
}

#[test]
fn bad_stacks_exit_2_naming_file_and_frame() {
    let dir = scratch_dir("images-bad");
    let (stack, _) = synth_indentation(&dir, 3);
    let base = ["--pixel-size", "0.95um", "--frame-interval", "1s"];
    let measure = |path: &str, extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = ["images", "measure", path]
            .iter()
            .map(|x| x.to_string())
            .collect();
        v.extend(base.iter().chain(extra).map(|x| x.to_string()));
        v
    };
    let run = |v: Vec<String>, needles: &[&str]| {
        let refs: Vec<&str> = v.iter().map(String::as_str).collect();
        assert_exit_2(&refs, needles);
    };
    // truncated: the last page cut short
    let bytes = std::fs::read(&stack).unwrap();
    let cut = dir.join("cut.tif");
    std::fs::write(&cut, &bytes[..bytes.len() - 1000]).unwrap();
    run(measure(s(&cut), &[]), &["cut.tif", "frame"]);
    // not an image at all
    let text = dir.join("notes.tif");
    std::fs::write(&text, "t_s,a_m\n").unwrap();
    run(measure(s(&text), &[]), &["notes.tif", "not a TIFF or PNG"]);
    // an RGB PNG and a missing file
    let rgb = dir.join("colour");
    std::fs::create_dir_all(&rgb).unwrap();
    std::fs::write(rgb.join("frame_1.png"), rgb_png()).unwrap();
    run(
        measure(s(&rgb), &[]),
        &["frame_1.png", "frame 0", "8- or 16-bit grey"],
    );
    run(
        measure(s(&dir.join("nope.tif")), &[]),
        &["nope.tif", "no such file"],
    );
    // an empty folder, a glob without a match
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    run(measure(s(&empty), &[]), &["empty", "no .tif"]);
    run(
        measure(s(&dir.join("img_*.tif")), &[]),
        &["img_*.tif", "no file matches"],
    );
    // frames of different sizes in a folder
    let sizes = dir.join("sizes");
    std::fs::create_dir_all(&sizes).unwrap();
    std::fs::copy(&stack, sizes.join("a_1.tif")).unwrap();
    let o = poroslide(&[
        "images",
        "synth",
        "--out",
        s(&sizes.join("a_2.tif")),
        "--frames",
        "2",
        "--frame-size",
        "180",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    run(
        measure(s(&sizes), &[]),
        &["a_2.tif", "frame 3", "180 x 180"],
    );
    // frame times: a file with too few, and none at all
    let times = dir.join("times.csv");
    std::fs::write(&times, "t_s\n0\n1\n").unwrap();
    let mut v: Vec<String> = [
        "images",
        "measure",
        s(&stack),
        "--pixel-size",
        "0.95um",
        "--frame-times",
        s(&times),
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    run(v.clone(), &["times.csv", "2 times", "3 frames"]);
    v.truncate(5);
    let refs: Vec<&str> = v.iter().map(String::as_str).collect();
    let o = poroslide(&refs);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--frame-interval"), "{}", stderr(&o));
}

/// A 1 × 1 RGB PNG.
fn rgb_png() -> Vec<u8> {
    let mut v = Vec::new();
    let mut encoder = png::Encoder::new(&mut v, 1, 1);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().unwrap();
    writer.write_image_data(&[1, 2, 3]).unwrap();
    writer.finish().unwrap();
    v
}
