//! The top-level command line: the clap [`Cli`] and its [`Command`] list, one
//! variant per subcommand (each implemented in `commands/<name>.rs`).

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::args::{
    self, FrictionArgs, ModelChoice, OutputArgs, PecletRange, SetupArgs, SolverArgs, SweepArgs,
};
use crate::commands::{fit, images, synth};

/// `poroslide --version`: the package version and the model specification's
/// (`0.1.0+spec1`), the same string as the Python package's `__version__`.
static VERSION: std::sync::LazyLock<String> = std::sync::LazyLock::new(poroslide::schema::version);

#[derive(Debug, Parser)]
#[command(
    name = "poroslide",
    version = VERSION.as_str(),
    about = "Friction of a rigid sphere sliding on a thin poroelastic hydrogel film",
    long_about = "Simulates the contact radius a(t) and friction Ft(t) of a sphere pressed on a thin \
                  poroelastic film and then slid (Ciapa et al., 'Transient sliding of thin hydrogel \
                  films: the role of poroelasticity'). Every dimensional option takes a number with a \
                  unit (25.9mm, 10um/s, 200mN, 27MPa, 2min); a bare number is SI."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the scales of a film, probe and load: a0, τ, pressure scale, and Pe0.
    Describe {
        #[command(flatten)]
        setup: SetupArgs,
        /// Sliding velocity, to get the Péclet number Pe0 = τ v / a0.
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        velocity: Option<f64>,
        /// Machine-readable output (SI units).
        #[arg(long)]
        json: bool,
    },
    /// Static indentation from first contact: a(t) under the indentation law.
    Indent {
        #[command(flatten)]
        setup: SetupArgs,
        /// Duration of the indentation.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "60s", allow_hyphen_values = true)]
        duration: f64,
        /// Number of samples, both ends included.
        #[arg(long, value_parser = args::points, default_value = "301", allow_hyphen_values = true)]
        points: usize,
        /// Start from this contact radius instead of first contact.
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        initial_radius: Option<f64>,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// The paper's experiment: static hold, then sliding at constant velocity.
    Slide {
        #[command(flatten)]
        setup: SetupArgs,
        /// Sliding velocity v.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "10um/s", allow_hyphen_values = true)]
        velocity: f64,
        /// Static contact time before sliding starts (indentation from first contact).
        #[arg(long, value_parser = crate::args::Ranged, conflicts_with = "start_radius", allow_hyphen_values = true)]
        static_time: Option<f64>,
        /// Start sliding from this contact radius instead of after a static time.
        #[arg(long = "initial-radius", id = "start_radius", value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        initial_radius: Option<f64>,
        /// Sliding duration (the series runs from t_sli = 0 to this).
        #[arg(long, value_parser = crate::args::Ranged, default_value = "60s", allow_hyphen_values = true)]
        duration: f64,
        /// Number of samples, both ends included.
        #[arg(long, value_parser = args::points, default_value = "301", allow_hyphen_values = true)]
        points: usize,
        /// Contact model.
        #[arg(long, value_enum, default_value = "auto")]
        model: ModelChoice,
        /// Steady sliding radius a_s for --model approx (e.g. the measured 128um); default: the numerical model's.
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        steady_radius: Option<f64>,
        #[command(flatten)]
        friction: FrictionArgs,
        #[command(flatten)]
        solver: SolverArgs,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Run a protocol (holds, slides, load changes) described in a TOML file.
    Run {
        /// The experiment file (see examples/).
        file: PathBuf,
        /// Uniform samples per run (overrides the file's 'points'); every segment boundary is sampled too.
        #[arg(long, value_parser = args::points, allow_hyphen_values = true)]
        points: Option<usize>,
        /// Contact model (overrides the file's 'model').
        #[arg(long, value_enum)]
        model: Option<ModelChoice>,
        #[command(flatten)]
        friction: FrictionArgs,
        #[command(flatten)]
        solver: SolverArgs,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Steady sliding with the numerical model (or the free line): a_s, ζ, friction, lift at one Pe0 or over a range.
    Steady {
        /// Contact model: numerical (the SI's, default; also `auto`) or free (MODEL.md §10).
        #[arg(long, value_enum, default_value = "numerical")]
        model: ModelChoice,
        /// Péclet number Pe0 = τv/a0, or a range 2:12 swept over --points values.
        #[arg(long, value_parser = args::peclet_range, conflicts_with = "velocity", required_unless_present = "velocity", allow_hyphen_values = true)]
        pe0: Option<PecletRange>,
        /// A sliding velocity on the film instead of --pe0: adds a_s in metres and Ft in newtons.
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        velocity: Option<f64>,
        /// Points of a Pe0 sweep, both ends included.
        #[arg(long = "points", id = "sweep_points", value_name = "POINTS", value_parser = args::Counted, default_value = "101", allow_hyphen_values = true)]
        points: usize,
        #[command(flatten)]
        sweep: SweepArgs,
    },
    /// Pore pressure, contact stress and elastic stress along the sliding axis (or on a 2-D grid).
    Field {
        /// Contact model: numerical (the SI's, default; also `auto`), free (MODEL.md §10: the non-elliptical contact) or circular (closed form, MODEL.md §5); the approximate law has no field (it lumps the lift into a constant load).
        #[arg(long, value_enum, default_value = "numerical")]
        model: ModelChoice,
        /// Péclet number Pe0.
        #[arg(long, value_parser = args::peclet_range, conflicts_with = "velocity", required_unless_present = "velocity", allow_hyphen_values = true)]
        pe0: Option<PecletRange>,
        /// A sliding velocity on the film instead of --pe0.
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        velocity: Option<f64>,
        /// A transient state: reduced radius a/a0 (its rate and shape follow from the model); default the steady state.
        #[arg(long, value_parser = args::Ranged, allow_hyphen_values = true)]
        abar: Option<f64>,
        /// With --abar and --zeta: a fully given state (rate da/dt in a0/τ), fields evaluated without solving.
        #[arg(long, value_parser = args::Ranged, allow_hyphen_values = true, requires_all = ["abar", "zeta"])]
        abar_dot: Option<f64>,
        /// With --abar and --abar-dot: the contact's rear semi-axis ratio ζ in (0, 1].
        #[arg(long, value_parser = args::Ranged, allow_hyphen_values = true, requires = "abar_dot")]
        zeta: Option<f64>,
        /// Points along the axis, from the trailing to the leading edge.
        #[arg(long, value_parser = args::points, default_value = "401", allow_hyphen_values = true)]
        points: usize,
        /// A 2-D grid over the contact instead of the axis: N (N x N) or NXxNY.
        #[arg(long, value_parser = grid_size, allow_hyphen_values = true)]
        grid: Option<(usize, usize)>,
        #[command(flatten)]
        setup: SetupArgs,
        #[command(flatten)]
        solver: SolverArgs,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// The SI model and the free contact line side by side over a Pe0 sweep (steady states).
    CompareModels {
        /// Péclet number Pe0 or a range 2:20 swept over --points values.
        #[arg(long, value_parser = args::peclet_range, allow_hyphen_values = true)]
        pe0: PecletRange,
        /// Points of the sweep, both ends included.
        #[arg(long = "points", id = "compare_points", value_name = "POINTS", value_parser = args::Counted, default_value = "19", allow_hyphen_values = true)]
        points: usize,
        #[command(flatten)]
        solver: SolverArgs,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Critical static time above which a friction peak appears, over a range of Pe0.
    StictionMap {
        /// Contact model: numerical (the SI's, default; also `auto`) or free (MODEL.md §10).
        #[arg(long, value_enum, default_value = "numerical")]
        model: ModelChoice,
        /// Péclet range, e.g. 0.5:15 (or one value).
        #[arg(long, value_parser = args::peclet_range, default_value = "0.5:15", allow_hyphen_values = true)]
        pe0: PecletRange,
        /// Points of the sweep, both ends included.
        #[arg(long = "points", id = "sweep_points", value_name = "POINTS", value_parser = args::Counted, default_value = "60", allow_hyphen_values = true)]
        points: usize,
        /// A static time: adds whether it gives a peak and the peak height Ft_peak/F_s.
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        static_time: Option<f64>,
        #[command(flatten)]
        sweep: SweepArgs,
    },
    /// Print the supported range of every dimensional option as a Markdown table (docs/option-ranges.md).
    #[command(hide = true)]
    OptionRanges {
        /// Instead: every numeric option of every subcommand, one a line (subcommand, option, ranged or number).
        #[arg(long)]
        list: bool,
    },
    /// Fit measured a(t), Ft(t): indentation, transient, power-law, sliding, campaign.
    Fit(fit::FitCommand),
    /// Write synthetic noisy data from the model (for trying the fits).
    Synth(synth::SynthCommand),
    /// Contact images (RICM, MODEL.md §12): measure a stack frame by frame, or render a synthetic one.
    Images(images::ImagesCommand),
    /// Regenerate the model side of the paper's figures (and two more) as PNG + SVG, with an index.
    Figures {
        /// Directory to write into (created if missing).
        #[arg(long, value_name = "DIR", default_value = "figures")]
        out: PathBuf,
        /// Also write the plotted numbers of each figure as CSV.
        #[arg(long)]
        data: bool,
        /// Small runs (fewer points and curves): for tests and previews.
        #[arg(long)]
        quick: bool,
        /// Resolution of the PNG files in dots per inch (50 to 600; the SVGs are vector).
        #[arg(long, value_parser = args::dpi, default_value = "200", value_name = "DPI", allow_hyphen_values = true)]
        dpi: u32,
    },
    /// Print the command-line reference (every subcommand and option) as Markdown.
    #[command(hide = true)]
    CliReference,
}

/// `--grid N` or `--grid NXxNY`, each within [`poroslide::limits::GRID`].
fn grid_size(s: &str) -> Result<(usize, usize), String> {
    args::side_pair(s, &poroslide::limits::GRID).map_err(|e| format!("grid size: {e}"))
}
