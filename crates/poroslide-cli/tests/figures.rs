//! `poroslide figures` and `--plot`: the real binary writes valid, non-trivial images.

use std::path::Path;
use std::process::Command;

use crate::common::scratch_dir;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_poroslide"))
}

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

fn assert_png(p: &Path) {
    let bytes = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    assert!(
        bytes.starts_with(&PNG_SIGNATURE),
        "{} is not a PNG",
        p.display()
    );
    assert!(
        bytes.len() > 10_000,
        "{} is nearly empty ({} bytes)",
        p.display(),
        bytes.len()
    );
}

fn assert_svg(p: &Path) {
    let text = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    assert!(text.contains("<svg"), "{} has no <svg", p.display());
    assert!(
        text.trim_end().ends_with("</svg>"),
        "{} is not closed",
        p.display()
    );
    assert!(
        text.contains("<text"),
        "{} has no text (axis labels)",
        p.display()
    );
    assert!(text.len() > 5_000, "{} is nearly empty", p.display());
}

/// Runs `command`, which must exit 0 (else the failure shows its stderr).
fn succeeds(command: &mut std::process::Command) {
    let out = command.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn figures_quick_writes_every_figure_with_data_and_index() {
    let dir = scratch_dir("figures-figures");
    succeeds(
        bin()
            .args(["figures", "--quick", "--data", "--out"])
            .arg(&dir),
    );
    let names = [
        "fig2",
        "fig3",
        "fig4",
        "fig5",
        "si-fig1",
        "si-fig2",
        "si-fig3",
        "si-fig4",
        "stiction-map",
        "field-map",
        "models",
        "interfacial",
    ];
    let index = std::fs::read_to_string(dir.join("index.md")).unwrap();
    for n in names {
        assert_png(&dir.join(format!("{n}.png")));
        assert_svg(&dir.join(format!("{n}.svg")));
        let csv = std::fs::read_to_string(dir.join(format!("{n}.csv"))).unwrap();
        let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
        assert_eq!(
            lines.next(),
            Some("panel,series,x_label,y_label,x,y,value"),
            "{n}.csv"
        );
        assert!(lines.count() > 10, "{n}.csv has too few rows");
        assert!(index.contains(&format!("({n}.png)")), "index.md misses {n}");
    }
    // every link of index.md opens a file that exists (links pointed to
    // missing files)
    let mut links = 0;
    for part in index.split("](").skip(1) {
        let target = part.split(')').next().unwrap();
        assert!(
            dir.join(target).is_file(),
            "index.md links to '{target}', which was not written"
        );
        links += 1;
    }
    assert!(links >= 3 * names.len(), "{links} links");
    // PNGs at the default 200 dpi: twice the layout size (fig4 is 2 × 640 px wide)
    let png = std::fs::read(dir.join("fig4.png")).unwrap();
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 2560);
    // the captions say which model and criterion
    assert!(index.contains("default criterion"));
    assert!(index.contains("sliding axis only") || index.contains("axis"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plot_flag_on_every_command() {
    let dir = scratch_dir("figures-plot");
    let examples =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/fig2-static-times.toml");
    let cases: Vec<(&str, Vec<String>)> = vec![
        (
            "indent.png",
            vec!["indent".into(), "--points".into(), "50".into()],
        ),
        (
            "slide.svg",
            vec![
                "slide".into(),
                "--velocity".into(),
                "45um/s".into(),
                "--static-time".into(),
                "30s".into(),
                "--points".into(),
                "50".into(),
            ],
        ),
        (
            "slide.png",
            vec!["slide".into(), "--points".into(), "50".into()],
        ),
        (
            "run.png",
            vec![
                "run".into(),
                examples.display().to_string(),
                "--points".into(),
                "50".into(),
            ],
        ),
        (
            "steady.png",
            vec![
                "steady".into(),
                "--pe0".into(),
                "0.5:10".into(),
                "--points".into(),
                "12".into(),
            ],
        ),
        (
            "steady1.svg",
            vec!["steady".into(), "--pe0".into(), "6".into()],
        ),
        (
            "stiction.png",
            vec![
                "stiction-map".into(),
                "--points".into(),
                "12".into(),
                "--static-time".into(),
                "20s".into(),
            ],
        ),
        (
            "field.png",
            vec![
                "field".into(),
                "--pe0".into(),
                "6".into(),
                "--points".into(),
                "101".into(),
            ],
        ),
        (
            "grid.png",
            vec![
                "field".into(),
                "--pe0".into(),
                "6".into(),
                "--grid".into(),
                "30".into(),
            ],
        ),
    ];
    for (file, args) in cases {
        let p = dir.join(file);
        let out = bin().args(&args).arg("--plot").arg(&p).output().unwrap();
        assert!(
            out.status.success(),
            "{file}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        if file.ends_with(".png") {
            assert_png(&p);
        } else {
            assert_svg(&p);
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plot_with_unknown_extension_exits_2() {
    let dir = scratch_dir("figures-badplot");
    let p = dir.join("x.pdf");
    let out = bin().args(["slide", "--plot"]).arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(".png or .svg"), "{err}");
    assert!(!p.exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// `--dpi` sets the PNG resolution (figures were ~100 dpi only), and an
/// out-of-range value is refused at parse time with the range.
#[test]
fn dpi_sets_the_png_size_and_is_validated() {
    let dir = scratch_dir("figures-dpi");
    let p = dir.join("indent.png");
    succeeds(
        bin()
            .args(["indent", "--points", "20", "--dpi", "300", "--plot"])
            .arg(&p),
    );
    let png = std::fs::read(&p).unwrap();
    // one 640 × 480 layout panel at 300 dpi
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 1920);
    assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 1440);
    for bad in ["0", "1000", "abc", "150.5"] {
        let out = bin()
            .args(["indent", "--dpi", bad, "--plot"])
            .arg(&p)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "--dpi {bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--dpi") && err.contains("50 to 600"), "{err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
