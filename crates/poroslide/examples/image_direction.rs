//! The sliding direction read from the frames (`--sliding-direction auto`,
//! docs/validation.md, "Contact images"): 138 µm contacts at the paper's optics with
//! the SI's semi-elliptical rear and with free lines (MODEL.md §10), the leading edge
//! at 0°, 57°, 130°, 200° and 301°, noise-free and with the default camera, measured
//! with `auto`; errors against the ground truth.
//!
//! ```sh
//! cargo run --release -p poroslide --example image_direction -- [--seeds 4]
//! ```
//!
//! Prints a markdown table: per case the direction's error (median and maximum
//! |error|, degrees), the largest |Δa| (px) and |Δζ|, and the frames that failed.

use clap::Parser;
use poroslide::free::FreeModel;
use poroslide::images::measure::{measure_frame, MeasureConfig, SlidingDirection};
use poroslide::images::synth::{render_frame, Camera, ContactLine, FrameContact, SynthConfig};
use poroslide::FreeConfig;

/// The sliding direction read from synthetic frames.
#[derive(Parser)]
struct Cli {
    /// Seeds per case (3, 4, …): five frames (directions) each.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u64).range(1..=100))]
    seeds: u64,
}

const DIRECTIONS_DEG: [f64; 5] = [0.0, 57.0, 130.0, 200.0, 301.0];

fn noise_free() -> Camera {
    Camera {
        illumination_gradient: 0.0,
        dust_specks: 0,
        psf_sigma_px: 0.0,
        // Many electrons per count: shot noise far below a count.
        gain_counts_per_electron: 1e-4,
        read_noise_counts: 0.0,
        ..Camera::default()
    }
}

fn row(label: &str, line: &ContactLine, camera: &Camera, seeds: u64) {
    let config = MeasureConfig {
        sliding_direction: SlidingDirection::Auto,
        ..MeasureConfig::default()
    };
    let (mut off, mut da, mut dz, mut failed) = (Vec::new(), 0.0f64, 0.0f64, 0);
    for seed in 3..3 + seeds {
        let synth = SynthConfig {
            seed,
            camera: camera.clone(),
            ..SynthConfig::default()
        };
        for (j, degrees) in DIRECTIONS_DEG.into_iter().enumerate() {
            let contact = FrameContact {
                t_s: 0.0,
                apex_x_px: 300.2 + 0.137 * j as f64,
                apex_y_px: 299.7 - 0.291 * j as f64,
                a_m: 138e-6,
                line: line.clone(),
                sliding_direction_rad: degrees.to_radians(),
            };
            let (frame, truth) = render_frame(&contact, &synth, j).expect("a valid frame");
            let Ok(m) = measure_frame(&frame, &config) else {
                failed += 1;
                continue;
            };
            let (Some(found), Some(a), Some(zeta)) = (m.sliding_direction_deg, m.a_m, m.zeta)
            else {
                failed += 1;
                continue;
            };
            off.push(((found - degrees + 540.0).rem_euclid(360.0) - 180.0).abs());
            da = da.max(((a - truth.a_m) / synth.pixel_size_m).abs());
            dz = dz.max((zeta - truth.zeta).abs());
        }
    }
    off.sort_by(f64::total_cmp);
    let median = off.get(off.len() / 2).copied().unwrap_or(f64::NAN);
    let max = off.last().copied().unwrap_or(f64::NAN);
    println!("| {label} | {median:.2} / {max:.2} | {da:.2} | {dz:.4} | {failed} |");
}

fn main() {
    let cli = Cli::parse();
    let free = FreeModel::new(FreeConfig::default()).expect("the default free model");
    let mut lines: Vec<(String, ContactLine)> = [0.6, 0.8, 0.9, 0.97]
        .into_iter()
        .map(|zeta| (format!("SI, ζ = {zeta}"), ContactLine::Ellipse { zeta }))
        .collect();
    let steady = [4.0, 8.0, 16.0, 25.0].map(|pe0| free.steady(pe0));
    let rate = [(1.0, 8.0), (1.0, 25.0), (1.2, 4.0)].map(|(abar, pe0)| free.rate(abar, pe0));
    for state in steady.into_iter().chain(rate) {
        let state = state.expect("a free line");
        let Some(line) = &state.line else { continue };
        let kind = if state.abar_dot == 0.0 {
            "steady"
        } else {
            "transient"
        };
        lines.push((
            format!(
                "free, {kind} ā = {:.3}, Pe0 = {}, ζ = {:.3}, leaves at {:.0}°",
                state.abar,
                state.pe0,
                state.zeta,
                line.detachment_angle().to_degrees()
            ),
            ContactLine::from_contour(line, 181),
        ));
    }
    for (title, camera) in [
        ("noise-free", noise_free()),
        ("default camera", Camera::default()),
    ] {
        println!("\n{title}, {} frames per case\n", 5 * cli.seeds);
        println!(
            "| line | \\|Δdirection\\| ° median / max | max \\|Δa\\| px | max \\|Δζ\\| | failed |"
        );
        println!("|---|---|---|---|---|");
        for (label, line) in &lines {
            row(label, line, &camera, cli.seeds);
        }
    }
}
