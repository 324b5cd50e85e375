//! The accuracy study of the contact-image measurement (docs/validation.md, "Contact
//! images"): synthetic 600×600 frames through the paper's optics and camera noise,
//! measured with the default configuration, errors against the ground truth.
//!
//! ```sh
//! cargo run --release -p poroslide --example image_accuracy -- [--frames N] [--seed S] \
//!     [--only radii] [--no-gradient] [--no-dust] [--no-psf] [--no-noise]
//! ```
//!
//! `--only radii` prints the radii table alone; the `--no-…` switches render without
//! the illumination gradient, the dust specks, the point-spread function or the shot
//! and read noise, to isolate what limits a case. Prints markdown tables: the accuracy per case (median and maximum |error| in px,
//! share of frames whose error is within 2 standard errors), the same with the optics
//! mis-specified, the threshold reading's bias, and the measurement time per frame.

use clap::Parser;
use poroslide::images::measure::{measure_frame, threshold_offset_m, MeasureConfig, Method};
use poroslide::images::optics::{Optics, OpticsSpec};
use poroslide::images::synth::{render_frame, Camera, ContactLine, FrameContact, SynthConfig};

/// The accuracy study of the contact-image measurement on synthetic frames.
#[derive(Parser)]
struct Cli {
    /// Frames per case.
    #[arg(long, default_value_t = 12, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    frames: u64,
    /// Seed of the synthetic frames' noise and apex motion.
    #[arg(long, default_value_t = 7)]
    seed: u64,
    /// Print one table alone.
    #[arg(long, value_enum)]
    only: Option<Table>,
    /// Render without the illumination gradient.
    #[arg(long)]
    no_gradient: bool,
    /// Render without dust specks.
    #[arg(long)]
    no_dust: bool,
    /// Render without the point-spread function.
    #[arg(long)]
    no_psf: bool,
    /// Render without shot and read noise.
    #[arg(long)]
    no_noise: bool,
}

#[derive(Clone, Copy, PartialEq, clap::ValueEnum)]
enum Table {
    /// The accuracy per contact radius and pixel size.
    Radii,
}

struct Args {
    frames: usize,
    seed: u64,
    only_radii: bool,
    /// The camera of every synthetic frame (the defaults less what was switched off).
    camera: Camera,
}

fn parse_args() -> Args {
    let cli = Cli::parse();
    let mut camera = Camera::default();
    if cli.no_gradient {
        camera.illumination_gradient = 0.0;
    }
    if cli.no_dust {
        camera.dust_specks = 0;
    }
    if cli.no_psf {
        camera.psf_sigma_px = 0.0;
    }
    if cli.no_noise {
        // Many electrons per count: shot noise far below a count.
        camera.gain_counts_per_electron = 1e-4;
        camera.read_noise_counts = 0.0;
    }
    Args {
        frames: cli.frames as usize,
        seed: cli.seed,
        only_radii: cli.only == Some(Table::Radii),
        camera,
    }
}

#[derive(Default)]
struct Stats {
    a: Vec<f64>,
    apex: Vec<f64>,
    rear: Vec<f64>,
    zeta: Vec<f64>,
    a_within: usize,
    rear_within: usize,
    zeta_within: usize,
    failed: usize,
    seconds: f64,
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(0.0, f64::max)
}

fn run(
    synth: &SynthConfig,
    config: &MeasureConfig,
    a_m: f64,
    zeta: f64,
    frames: usize,
    seed: u64,
) -> Stats {
    let mut s = Stats::default();
    let px = synth.pixel_size_m;
    let synth = SynthConfig {
        seed,
        ..synth.clone()
    };
    for k in 0..frames {
        let c = FrameContact {
            t_s: 0.0,
            apex_x_px: 0.5 * synth.width as f64 + 0.137 * k as f64,
            apex_y_px: 0.5 * synth.height as f64 - 0.291 * k as f64,
            a_m,
            line: ContactLine::Ellipse { zeta },
            sliding_direction_rad: 0.0,
        };
        let (frame, truth) = render_frame(&c, &synth, k).expect("a valid synthetic frame");
        let t0 = std::time::Instant::now();
        let measured = measure_frame(&frame, config);
        s.seconds += t0.elapsed().as_secs_f64();
        let Ok(m) = measured else {
            s.failed += 1;
            continue;
        };
        let (Some(a), Some(cx), Some(cy)) = (m.a_m, m.center_x_px, m.center_y_px) else {
            s.failed += 1;
            continue;
        };
        let da = (a - truth.a_m) / px;
        s.a.push(da.abs());
        s.apex
            .push((cx - truth.center_x_px).hypot(cy - truth.center_y_px));
        if m.a_stderr_m.is_some_and(|se| da.abs() <= 2.0 * se / px) {
            s.a_within += 1;
        }
        if let (Some(r), Some(z)) = (m.rear_radius_m, m.zeta) {
            s.rear.push(((r - truth.rear_radius_m) / px).abs());
            if m.rear_radius_stderr_m
                .is_some_and(|se| (r - truth.rear_radius_m).abs() <= 2.0 * se)
            {
                s.rear_within += 1;
            }
            s.zeta.push((z - truth.zeta).abs());
            if m.zeta_stderr
                .is_some_and(|se| (z - truth.zeta).abs() <= 2.0 * se)
            {
                s.zeta_within += 1;
            }
        }
    }
    s
}

fn row(label: &str, s: &Stats, frames: usize) {
    let n = s.a.len().max(1) as f64;
    println!(
        "| {label} | {:.3} / {:.3} | {:.3} / {:.3} | {:.3} / {:.3} | {:.4} / {:.4} | {:.0} % | {:.0} % | {:.0} % | {} | {:.1} |",
        median(&s.a),
        max(&s.a),
        median(&s.apex),
        max(&s.apex),
        median(&s.rear),
        max(&s.rear),
        median(&s.zeta),
        max(&s.zeta),
        100.0 * s.a_within as f64 / n,
        100.0 * s.rear_within as f64 / s.rear.len().max(1) as f64,
        100.0 * s.zeta_within as f64 / s.zeta.len().max(1) as f64,
        s.failed,
        1e3 * s.seconds / frames as f64,
    );
}

fn header(title: &str) {
    println!("\n### {title}\n");
    println!("| case | \\|Δa\\| px median / max | \\|Δapex\\| px | \\|Δrear\\| px | \\|Δζ\\| | a within 2σ | rear within 2σ | ζ within 2σ | failed | ms/frame |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
}

fn main() {
    let args = parse_args();
    let n = args.frames;
    let base = SynthConfig {
        camera: args.camera.clone(),
        ..SynthConfig::default()
    };
    if !args.only_radii {
        header("Paper optics (600×600 px, 0.95 µm/px, a = 138 µm)");
        let config = MeasureConfig::default();
        for zeta in [1.0, 0.97, 0.9] {
            row(
                &format!("ζ = {zeta}"),
                &run(&base, &config, 138e-6, zeta, n, args.seed),
                n,
            );
        }
    }
    header("Radii and pixel sizes (ζ = 0.95)");
    for (a_m, pixel_m) in [
        (40e-6, 0.5e-6),
        (40e-6, 1e-6),
        (90e-6, 1.2e-6),
        (138e-6, 0.95e-6),
        (200e-6, 1.2e-6),
        (300e-6, 2e-6),
    ] {
        let synth = SynthConfig {
            pixel_size_m: pixel_m,
            ..base.clone()
        };
        let config = MeasureConfig {
            pixel_size_m: pixel_m,
            ..MeasureConfig::default()
        };
        row(
            &format!("a = {:.0} µm, {:.2} µm/px", a_m * 1e6, pixel_m * 1e6),
            &run(&synth, &config, a_m, 0.95, n, args.seed),
            n,
        );
    }
    if args.only_radii {
        return;
    }
    header(
        "Optics mis-specified (truth differs from the measurement's optics; a = 138 µm, ζ = 0.9)",
    );
    for (label, spec) in OpticsSpec::default().perturbations() {
        let synth = SynthConfig {
            optics: Optics::new(spec).expect("valid optics"),
            ..base.clone()
        };
        row(
            label,
            &run(&synth, &MeasureConfig::default(), 138e-6, 0.9, n, args.seed),
            n,
        );
    }
    println!("\n### Threshold reading: offset of the grey level `L + level (I₁ − L)` outside the true edge\n");
    println!("Computed from the optics (`threshold_offset_m`), R = 25.9 mm, default optics; in parentheses the");
    println!(
        "mean offset read by `Method::Threshold` on synthetic frames (ζ = 1, {} frames).\n",
        n.min(4)
    );
    println!("| a (µm) | level 0.25 | level 0.5 | level 0.75 | E bias at 0.5 (∝ a⁻⁴) | τ bias at 0.5 (∝ a²) |");
    println!("|---|---|---|---|---|---|");
    let optics = Optics::default();
    for a_m in [40e-6, 80e-6, 138e-6, 200e-6, 300e-6] {
        let mut cells = Vec::new();
        let mut half = 0.0;
        for level in [0.25, 0.5, 0.75] {
            let offset = threshold_offset_m(&optics, a_m, 25.9e-3, level).expect("valid inputs");
            if level == 0.5 {
                half = offset;
            }
            let pixel_m = if a_m > 200e-6 {
                2e-6
            } else if a_m < 60e-6 {
                0.5e-6
            } else {
                0.95e-6
            };
            let synth = SynthConfig {
                pixel_size_m: pixel_m,
                ..base.clone()
            };
            let config = MeasureConfig {
                pixel_size_m: pixel_m,
                method: Method::Threshold { level },
                ..MeasureConfig::default()
            };
            let mut read = Vec::new();
            for k in 0..n.min(4) {
                let c = FrameContact {
                    t_s: 0.0,
                    apex_x_px: 300.0 + 0.3 * k as f64,
                    apex_y_px: 300.0,
                    a_m,
                    line: ContactLine::Circle,
                    sliding_direction_rad: 0.0,
                };
                let (frame, truth) = render_frame(&c, &synth, k).expect("a valid synthetic frame");
                if let Ok(Some(a)) = measure_frame(&frame, &config).map(|m| m.a_m) {
                    read.push(a - truth.a_m);
                }
            }
            let mean = read.iter().sum::<f64>() / read.len().max(1) as f64;
            cells.push(format!("{:+.2} µm ({:+.2})", offset * 1e6, mean * 1e6));
        }
        let ratio = (a_m + half) / a_m;
        println!(
            "| {:.0} | {} | {:+.1} % | {:+.1} % |",
            a_m * 1e6,
            cells.join(" | "),
            100.0 * (ratio.powi(-4) - 1.0),
            100.0 * (ratio.powi(2) - 1.0),
        );
    }
}
