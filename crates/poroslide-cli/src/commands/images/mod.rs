//! `poroslide images ...`: contact images (RICM, MODEL.md §12). `measure` reads a
//! stack and writes the contact per frame; `synth` renders a synthetic stack of a
//! simulated experiment with its ground truth.

mod measure;

mod synth;

use clap::{Args, Subcommand};

use crate::args;
use poroslide::images::optics::{Optics, OpticsSpec};

/// Contact images: measure a stack, or render a synthetic one.
#[derive(Debug, Args)]
pub struct ImagesCommand {
    #[command(subcommand)]
    kind: ImagesKind,
}

#[derive(Debug, Subcommand)]
enum ImagesKind {
    /// Measure the contact in every frame of a stack: a(t) with its error, rear radius, ζ, apex, area, flags (CSV per frame).
    Measure(Box<measure::MeasureArgs>),
    /// Render a synthetic image stack of a simulated indentation or sliding run, with its ground truth.
    Synth(Box<synth::SynthArgs>),
}

/// Run `poroslide images ...`.
pub fn run(command: ImagesCommand) -> anyhow::Result<()> {
    match command.kind {
        ImagesKind::Measure(a) => measure::run(&a),
        ImagesKind::Synth(a) => synth::run(&a),
    }
}

/// The optical constants of MODEL.md §12, with the defaults of the paper's setup.
#[derive(Debug, Clone, Args)]
pub struct OpticsArgs {
    /// Centre wavelength of the lamp × camera spectrum.
    #[arg(long, value_parser = crate::args::Ranged, default_value = "550nm", allow_hyphen_values = true, help_heading = "Optics (MODEL.md §12)")]
    pub wavelength: f64,
    /// Full width at half maximum of the spectrum (white light ≈ 100 nm).
    #[arg(long, value_parser = crate::args::Ranged, default_value = "100nm", allow_hyphen_values = true, help_heading = "Optics (MODEL.md §12)")]
    pub bandwidth: f64,
    /// Illumination numerical aperture INA.
    #[arg(long, value_parser = crate::args::Ranged, default_value = "0.4", allow_hyphen_values = true, help_heading = "Optics (MODEL.md §12)")]
    pub illumination_na: f64,
    /// Refractive index of the glass substrate n0.
    #[arg(long, value_parser = crate::args::Ranged, default_value = "1.52", allow_hyphen_values = true, help_heading = "Optics (MODEL.md §12)")]
    pub n_glass: f64,
    /// Refractive index of the swollen film n1 (not given by the paper).
    #[arg(long, value_parser = crate::args::Ranged, default_value = "1.42", allow_hyphen_values = true, help_heading = "Optics (MODEL.md §12)")]
    pub n_gel: f64,
    /// Refractive index of the water gap n2.
    #[arg(long, value_parser = crate::args::Ranged, default_value = "1.333", allow_hyphen_values = true, help_heading = "Optics (MODEL.md §12)")]
    pub n_water: f64,
    /// Refractive index of the glass sphere n3 (borosilicate 1.47-1.52).
    #[arg(long, value_parser = crate::args::Ranged, default_value = "1.51", allow_hyphen_values = true, help_heading = "Optics (MODEL.md §12)")]
    pub n_sphere: f64,
}

impl OpticsArgs {
    /// The validated optics, with the film thickness of the setup.
    pub fn optics(&self, film_thickness_m: f64) -> anyhow::Result<Optics> {
        Optics::new(OpticsSpec {
            wavelength_m: self.wavelength,
            bandwidth_fwhm_m: self.bandwidth,
            illumination_na: self.illumination_na,
            substrate_index: self.n_glass,
            film_index: self.n_gel,
            water_index: self.n_water,
            sphere_index: self.n_sphere,
            film_thickness_m,
        })
        .map_err(|e| {
            let poroslide::images::optics::OpticsError::OutOfRange { field, .. } = &e else {
                return anyhow::anyhow!("optics: {e}");
            };
            anyhow::anyhow!("{}: {e}", option_of(field))
        })
    }
}

/// The command-line option of a field of the library's optics or camera (the
/// fields their range errors name).
pub fn option_of(field: &str) -> String {
    let option = match field {
        "wavelength_m" => "wavelength",
        "bandwidth_fwhm_m" => "bandwidth",
        "substrate_index" => "n-glass",
        "film_index" => "n-gel",
        "water_index" => "n-water",
        "sphere_index" => "n-sphere",
        "psf_sigma_px" => "psf-sigma",
        "dark_offset_counts" => "dark-offset",
        "gain_counts_per_electron" => "gain",
        "read_noise_counts" => "read-noise",
        "illumination_gradient" => "gradient",
        "pixel_size_m" => "pixel-size",
        other => return format!("--{}", other.replace('_', "-")),
    };
    format!("--{option}")
}

/// `--frame-size 600x400` or `600`: width × height in pixels, each within
/// [`poroslide::limits::FRAME_SIDE`].
pub fn frame_size(s: &str) -> Result<(usize, usize), String> {
    args::side_pair(s, &poroslide::limits::FRAME_SIDE).map_err(|e| format!("frame size: {e}"))
}

/// The sliding direction in the image: given, or estimated from each frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Direction {
    /// Radians from the `+column` axis towards `+row`; `None`: auto.
    pub rad: Option<f64>,
}

/// `--sliding-direction 30` (degrees from the image's +column axis towards +row) or `auto`.
pub fn direction(s: &str) -> Result<Direction, String> {
    if s.trim().eq_ignore_ascii_case("auto") {
        return Ok(Direction { rad: None });
    }
    let deg = poroslide::limits::SLIDING_DIRECTION
        .parse(s.trim().trim_end_matches("deg").trim_end_matches('°'))
        .map_err(|e| format!("expected an angle in degrees or 'auto': {e}"))?;
    Ok(Direction {
        rad: Some(deg.to_radians()),
    })
}
