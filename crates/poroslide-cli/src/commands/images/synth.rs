//! `poroslide images synth`: a synthetic RICM stack (16-bit multi-page TIFF) of a
//! simulated indentation or static-then-slide run, and its ground truth per frame.

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, ValueEnum};
use rayon::prelude::*;

use super::OpticsArgs;
use crate::args::{self, ModelChoice, SetupArgs, SolverArgs};
use crate::commands::common::{progress, warn};
use crate::output::{open_output, si, write_csv};
use poroslide::dynamics::protocol::SlideStart;
use poroslide::images::simulated::{LineModel as SimulatedLine, SynthRun};
use poroslide::images::stack::TiffStackWriter;
use poroslide::images::synth::{
    contacts_from_series, render_frame, Camera, FrameContact, GroundTruth, SeriesPoint, SynthConfig,
};

/// Which contact line the frames show while sliding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LineModel {
    /// The SI's shape: circular front, elliptical rear of semi-axis ζa (MODEL.md §7).
    Si,
    /// The free contact line (MODEL.md §10).
    Free,
}

/// Options of `poroslide images synth`.
#[derive(Debug, Args)]
pub struct SynthArgs {
    /// The TIFF stack to write (16-bit grey, one page per frame).
    #[arg(long, value_name = "FILE.tif")]
    out: PathBuf,
    /// Write the ground truth per frame (frame, t_s, a_m, rear_radius_m, zeta, center_x_px, center_y_px, area_m2) to this CSV.
    #[arg(long, value_name = "FILE.csv")]
    truth: Option<PathBuf>,
    #[command(flatten)]
    setup: SetupArgs,
    /// Sliding velocity; without it the run is a static indentation from first contact.
    #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true, help_heading = "Protocol")]
    velocity: Option<f64>,
    /// Static contact time before sliding (with --velocity).
    #[arg(long, value_parser = crate::args::Ranged, requires = "velocity", conflicts_with = "start_radius", allow_hyphen_values = true, help_heading = "Protocol")]
    static_time: Option<f64>,
    /// Start sliding from this contact radius (with --velocity).
    #[arg(long = "initial-radius", id = "start_radius", value_parser = crate::args::Ranged, requires = "velocity", allow_hyphen_values = true, help_heading = "Protocol")]
    initial_radius: Option<f64>,
    /// Duration of the record: the indentation, or the sliding from its onset.
    #[arg(long, value_parser = crate::args::Ranged, default_value = "60s", allow_hyphen_values = true, help_heading = "Protocol")]
    duration: f64,
    /// Number of frames (indentation: at duration·i/N, i = 1..N; sliding: uniform from 0 to the duration).
    #[arg(long, value_parser = args::Counted, default_value = "61", allow_hyphen_values = true, help_heading = "Protocol")]
    frames: usize,
    /// Contact line while sliding.
    #[arg(long, value_enum, default_value = "si", help_heading = "Protocol")]
    model: LineModel,
    #[command(flatten)]
    solver: SolverArgs,
    /// Pixel size in the object plane.
    #[arg(long, value_parser = crate::args::Ranged, default_value = "0.95um", allow_hyphen_values = true, help_heading = "Camera")]
    pixel_size: f64,
    /// Frame size in pixels, N or WxH.
    #[arg(long, value_parser = super::frame_size, default_value = "600", help_heading = "Camera", allow_hyphen_values = true)]
    frame_size: (usize, usize),
    /// Apex position in pixels, x,y (default the frame's centre).
    #[arg(long, value_parser = apex, help_heading = "Camera")]
    apex: Option<(f64, f64)>,
    /// Direction of sliding in the image, degrees from +x (columns) towards +y (rows).
    #[arg(long, value_parser = args::Ranged, default_value = "0", allow_hyphen_values = true, help_heading = "Camera")]
    sliding_direction: f64,
    /// Standard deviation of the Gaussian point-spread function, pixels.
    #[arg(long, value_parser = args::Ranged, default_value = "1", allow_hyphen_values = true, help_heading = "Camera")]
    psf_sigma: f64,
    /// Counts of the background above the dark offset (sets the fringes' swing, about 2/3 of it).
    #[arg(long, value_parser = args::Ranged, default_value = "900", allow_hyphen_values = true, help_heading = "Camera")]
    background_counts: f64,
    /// Dark offset of the camera, counts.
    #[arg(long, value_parser = args::Ranged, default_value = "100", allow_hyphen_values = true, help_heading = "Camera")]
    dark_offset: f64,
    /// Read noise, counts rms (shot noise follows from --gain).
    #[arg(long, value_parser = args::Ranged, default_value = "2", allow_hyphen_values = true, help_heading = "Camera")]
    read_noise: f64,
    /// Camera gain, counts per photo-electron.
    #[arg(long, value_parser = args::Ranged, default_value = "0.25", allow_hyphen_values = true, help_heading = "Camera")]
    gain: f64,
    /// Relative change of the illumination across the frame.
    #[arg(long, value_parser = args::Ranged, default_value = "0.05", allow_hyphen_values = true, help_heading = "Camera")]
    gradient: f64,
    /// Number of dust specks (dark blobs fixed in the field of view).
    #[arg(long, value_parser = args::Counted, default_value = "6", allow_hyphen_values = true, help_heading = "Camera")]
    dust: usize,
    /// Seed of the camera noise and dust.
    #[arg(long, value_parser = crate::args::seed, default_value = "1", help_heading = "Camera", allow_hyphen_values = true)]
    seed: u64,
    #[command(flatten)]
    optics: OpticsArgs,
}

/// `--apex 300,300` in pixels.
fn apex(s: &str) -> Result<(f64, f64), String> {
    let (x, y) = s
        .split_once(',')
        .ok_or_else(|| format!("expected x,y in pixels, got '{s}'"))?;
    Ok((args::number(x.trim())?, args::number(y.trim())?))
}

/// The simulated record: time since the record started, front radius and line.
fn simulate(a: &SynthArgs) -> anyhow::Result<(Vec<SeriesPoint>, String)> {
    let (setup, label) = a.setup.setup()?;
    let Some(velocity) = a.velocity else {
        let record = SynthRun::Indentation {
            duration_s: a.duration,
        }
        .simulate(&setup, a.frames)?;
        let what = format!(
            "static indentation from first contact, film {label}, F = {}",
            si(setup.load_n(), "N")
        );
        return Ok((record.points, what));
    };
    a.setup.check_sliding(&setup, velocity, a.initial_radius)?;
    let start = match (a.static_time, a.initial_radius) {
        (_, Some(r)) => SlideStart::InitialRadius(r),
        (t, None) => SlideStart::StaticTime(t.unwrap_or(0.0)),
    };
    let line = match a.model {
        LineModel::Si => SimulatedLine::Si(a.solver.config()),
        LineModel::Free => {
            // the solver options' own check of the free model's edge band
            a.solver.spec(ModelChoice::Free, None)?;
            SimulatedLine::Free(a.solver.free_config())
        }
    };
    let record = SynthRun::Sliding {
        velocity_m_per_s: velocity,
        start,
        duration_s: a.duration,
        line,
    }
    .simulate(&setup, a.frames)?;
    for w in &record.warnings {
        warn(w);
    }
    let what = format!(
        "sliding at v = {}/s after t_sta = {}, model {}, film {label}, F = {}; t_s counts from the onset of sliding",
        si(velocity, "m"),
        si(record.static_time_s.unwrap_or(0.0), "s"),
        match a.model {
            LineModel::Si => "si (MODEL.md section 7)",
            LineModel::Free => "free (MODEL.md section 10)",
        },
        si(setup.load_n(), "N")
    );
    Ok((record.points, what))
}

/// Frames rendered in parallel per chunk, then written in order: bounded memory
/// whatever the number of frames, and the same bits whatever the thread count
/// (every frame's noise is seeded by its index).
const CHUNK: usize = 32;

/// Run `poroslide images synth`.
pub fn run(a: &SynthArgs) -> anyhow::Result<()> {
    if a.static_time == Some(0.0) {
        anyhow::bail!(
            "--static-time: an image needs a contact at its first frame: give a static time > 0 \
             (0 slides from first contact, a = 0)"
        );
    }
    let (points, what) = simulate(a)?;
    let (width, height) = a.frame_size;
    let (x0, y0) = a
        .apex
        .unwrap_or(((width as f64 - 1.0) / 2.0, (height as f64 - 1.0) / 2.0));
    let contacts: Vec<FrameContact> =
        contacts_from_series(points, x0, y0, a.sliding_direction.to_radians());
    let config = SynthConfig {
        width,
        height,
        pixel_size_m: a.pixel_size,
        probe_radius_m: a.setup.radius,
        optics: a.optics.optics(a.setup.setup()?.0.film().thickness_m())?,
        camera: Camera {
            psf_sigma_px: a.psf_sigma,
            background_counts: a.background_counts,
            dark_offset_counts: a.dark_offset,
            gain_counts_per_electron: a.gain,
            read_noise_counts: a.read_noise,
            illumination_gradient: a.gradient,
            dust_specks: a.dust,
            ..Camera::default()
        },
        seed: a.seed,
    };
    config.validate().map_err(|e| match &e {
        poroslide::images::synth::SynthError::OutOfRange { field, .. } => {
            anyhow::anyhow!("{}: {e}", super::option_of(field))
        }
        _ => anyhow::Error::from(e),
    })?;
    let mut writer = TiffStackWriter::create(&a.out)?;
    let mut truth: Vec<GroundTruth> = Vec::with_capacity(contacts.len());
    let (bar, tick) = progress(contacts.len());
    bar.set_message("rendering");
    for (c, chunk) in contacts.chunks(CHUNK).enumerate() {
        let rendered = chunk
            .par_iter()
            .enumerate()
            .map(|(i, contact)| {
                let r = render_frame(contact, &config, c * CHUNK + i);
                tick();
                r
            })
            .collect::<Result<Vec<_>, _>>()?;
        for (frame, t) in rendered {
            writer.push(&frame)?;
            truth.push(t);
        }
    }
    bar.finish_and_clear();
    let n = writer.finish()?;
    if let Some(path) = &a.truth {
        let comments = vec![
            format!("poroslide images synth: ground truth of {} ({n} frames)", a.out.display()),
            format!("run: {what}"),
            format!(
                "camera: {width} x {height} px of {}, apex at ({x0}, {y0}) px, sliding direction {} deg, PSF sigma {} px, seed {}",
                si(a.pixel_size, "m"),
                a.sliding_direction,
                a.psf_sigma,
                a.seed
            ),
            format!("probe radius R = {}", si(a.setup.radius, "m")),
        ];
        let mut out = open_output(Some(path))?;
        write_csv(&mut *out, &comments, &truth)
            .with_context(|| format!("cannot write '{}'", path.display()))?;
    }
    Ok(())
}
