//! `poroslide`: the command-line face of the poroslide library. Argument parsing,
//! file I/O and formatting only; the physics lives in the library crate.

mod args;
mod command_plots;
mod experiment;
mod figures;
mod fit;
mod output;
mod plot;

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::{Parser, Subcommand};
use serde::Serialize;

use args::{ModelChoice, OutputArgs, PecletRange, SetupArgs, SolverArgs};
use output::{open_output, si, significant, write_csv, write_json, write_labelled_csv};
use poroslide::{
    approximate_from_numerical, indentation_time, steady_sweep, stiction_map, ApproximateModel,
    CircularModel, ContactModel, ContactSetup, IntegratorConfig, NumericalModel, Protocol,
    ProtocolReport, Segment, SteadySource, SteadyState, StictionPoint, TransientKind,
    CAVITATION_PECLET, THIN_FILM_LIMIT,
};

#[derive(Debug, Parser)]
#[command(
    name = "poroslide",
    version,
    about = "Friction of a rigid sphere sliding on a thin poroelastic hydrogel film",
    long_about = "Simulates the contact radius a(t) and friction Ft(t) of a sphere pressed on a thin \
                  poroelastic film and then slid (Ciapa et al., 'Transient sliding of thin hydrogel \
                  films: the role of poroelasticity'). Every dimensional option takes a number with a \
                  unit (25.9mm, 10um/s, 200mN, 27MPa, 2min); a bare number is SI."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the scales of a film, probe and load: a0, τ, pressure scale, and Pe0.
    Describe {
        #[command(flatten)]
        setup: SetupArgs,
        /// Sliding velocity, to get the Péclet number Pe0 = τ v / a0.
        #[arg(long, value_parser = args::velocity, allow_hyphen_values = true)]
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
        #[arg(long, value_parser = args::duration, default_value = "60s", allow_hyphen_values = true)]
        duration: f64,
        /// Number of samples, both ends included.
        #[arg(long, value_parser = args::points, default_value = "301", allow_hyphen_values = true)]
        points: usize,
        /// Start from this contact radius instead of first contact.
        #[arg(long, value_parser = args::length_or_zero, allow_hyphen_values = true)]
        initial_radius: Option<f64>,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// The paper's experiment: static hold, then sliding at constant velocity.
    Slide {
        #[command(flatten)]
        setup: SetupArgs,
        /// Sliding velocity v.
        #[arg(long, value_parser = args::velocity, default_value = "10um/s", allow_hyphen_values = true)]
        velocity: f64,
        /// Static contact time before sliding starts (indentation from first contact).
        #[arg(long, value_parser = args::time_or_zero, conflicts_with = "initial_radius", allow_hyphen_values = true)]
        static_time: Option<f64>,
        /// Start sliding from this contact radius instead of after a static time.
        #[arg(long, value_parser = args::length, allow_hyphen_values = true)]
        initial_radius: Option<f64>,
        /// Sliding duration (the series runs from t_sli = 0 to this).
        #[arg(long, value_parser = args::duration, default_value = "60s", allow_hyphen_values = true)]
        duration: f64,
        /// Number of samples, both ends included.
        #[arg(long, value_parser = args::points, default_value = "301", allow_hyphen_values = true)]
        points: usize,
        /// Contact model.
        #[arg(long, value_enum, default_value = "auto")]
        model: ModelChoice,
        /// Steady sliding radius a_s for --model approx (e.g. the measured 128um); default: the numerical model's.
        #[arg(long, value_parser = args::length, allow_hyphen_values = true)]
        steady_radius: Option<f64>,
        #[command(flatten)]
        solver: SolverArgs,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Run a protocol (holds, slides, load changes) described in a TOML file.
    Run {
        /// The experiment file (see examples/).
        file: PathBuf,
        /// Samples per run (overrides the file's 'points').
        #[arg(long, value_parser = args::points, allow_hyphen_values = true)]
        points: Option<usize>,
        /// Contact model (overrides the file's 'model').
        #[arg(long, value_enum)]
        model: Option<ModelChoice>,
        #[command(flatten)]
        solver: SolverArgs,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Steady sliding with the numerical model: a_s, ζ, friction, lift at one Pe0 or over a range.
    Steady {
        /// Péclet number Pe0 = τv/a0, or a range 2:12 swept over --points values.
        #[arg(long, value_parser = args::peclet_range, conflicts_with = "velocity", required_unless_present = "velocity", allow_hyphen_values = true)]
        pe0: Option<PecletRange>,
        /// A sliding velocity on the film instead of --pe0: adds a_s in metres and Ft in newtons.
        #[arg(long, value_parser = args::velocity, allow_hyphen_values = true)]
        velocity: Option<f64>,
        /// Points of a Pe0 sweep, both ends included.
        #[arg(long, value_parser = args::points, default_value = "101", allow_hyphen_values = true)]
        points: usize,
        #[command(flatten)]
        setup: SetupArgs,
        #[command(flatten)]
        solver: SolverArgs,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Pore pressure, contact stress and elastic stress along the sliding axis (or on a 2-D grid).
    Field {
        /// Péclet number Pe0.
        #[arg(long, value_parser = args::peclet_range, conflicts_with = "velocity", required_unless_present = "velocity", allow_hyphen_values = true)]
        pe0: Option<PecletRange>,
        /// A sliding velocity on the film instead of --pe0.
        #[arg(long, value_parser = args::velocity, allow_hyphen_values = true)]
        velocity: Option<f64>,
        /// A transient state: reduced radius a/a0 (its rate and shape follow from the model); default the steady state.
        #[arg(long, value_parser = args::number, allow_hyphen_values = true)]
        abar: Option<f64>,
        /// With --abar and --zeta: a fully given state (rate da/dt in a0/τ), fields evaluated without solving.
        #[arg(long, value_parser = args::number, allow_hyphen_values = true, requires_all = ["abar", "zeta"])]
        abar_dot: Option<f64>,
        /// With --abar and --abar-dot: the contact's rear semi-axis ratio ζ in (0, 1].
        #[arg(long, value_parser = args::number, allow_hyphen_values = true, requires = "abar_dot")]
        zeta: Option<f64>,
        /// Points along the axis, from the trailing to the leading edge.
        #[arg(long, value_parser = args::points, default_value = "401", allow_hyphen_values = true)]
        points: usize,
        /// A 2-D grid over the contact instead of the axis: N (N x N) or NXxNY.
        #[arg(long, value_parser = grid_size)]
        grid: Option<(usize, usize)>,
        #[command(flatten)]
        setup: SetupArgs,
        #[command(flatten)]
        solver: SolverArgs,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Critical static time above which a friction peak appears, over a range of Pe0.
    StictionMap {
        /// Péclet range, e.g. 0.5:15 (or one value).
        #[arg(long, value_parser = args::peclet_range, default_value = "0.5:15", allow_hyphen_values = true)]
        pe0: PecletRange,
        /// Points of the sweep, both ends included.
        #[arg(long, value_parser = args::points, default_value = "60", allow_hyphen_values = true)]
        points: usize,
        /// A static time: adds whether it gives a peak and the peak height Ft_peak/F_s.
        #[arg(long, value_parser = args::time_or_zero, allow_hyphen_values = true)]
        static_time: Option<f64>,
        #[command(flatten)]
        setup: SetupArgs,
        #[command(flatten)]
        solver: SolverArgs,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Fit measured a(t), Ft(t): indentation, transient, power-law, sliding, campaign.
    Fit(fit::FitCommand),
    /// Write synthetic noisy data from the model (for trying the fits).
    Synth(fit::SynthCommand),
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
    },
}

fn grid_size(s: &str) -> Result<(usize, usize), String> {
    let parse = |t: &str| -> Result<usize, String> {
        let n: usize = t
            .trim()
            .parse()
            .map_err(|_| format!("expected a grid size N or NXxNY, got '{s}'"))?;
        if !(2..=2000).contains(&n) {
            return Err(format!("grid sizes must be between 2 and 2000, got {n}"));
        }
        Ok(n)
    };
    match s.split_once(['x', 'X']) {
        Some((a, b)) => Ok((parse(a)?, parse(b)?)),
        None => {
            let n = parse(s)?;
            Ok((n, n))
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match execute(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // A closed pipe (`poroslide slide | head`) is not an error.
            let broken_pipe = e.chain().any(|c| {
                let io = c.downcast_ref::<std::io::Error>().or_else(|| {
                    c.downcast_ref::<csv::Error>().and_then(|c| match c.kind() {
                        csv::ErrorKind::Io(io) => Some(io),
                        _ => None,
                    })
                });
                io.is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            });
            if broken_pipe {
                return ExitCode::SUCCESS;
            }
            eprintln!("error: {}{}", one_line(&e), hint(&e));
            ExitCode::from(2)
        }
    }
}

fn one_line(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for cause in e.chain() {
        let s = cause.to_string();
        if !parts.iter().any(|p| p.contains(&s)) {
            parts.push(s);
        }
    }
    parts.join(": ").replace('\n', " ")
}

/// Advice for errors a user can do something about.
fn hint(e: &anyhow::Error) -> &'static str {
    let no_shape = e.chain().any(|c| {
        matches!(
            c.downcast_ref::<poroslide::ModelError>(),
            Some(poroslide::ModelError::Numerical(
                poroslide::SolverError::NoAdmissibleShape { .. }
            ))
        ) || matches!(
            c.downcast_ref::<poroslide::SolverError>(),
            Some(poroslide::SolverError::NoAdmissibleShape { .. })
        )
    });
    if no_shape {
        " (the contact is too far above its steady sliding size for this shape family to keep a \
         non-negative edge stress; a narrower --edge-band, --edge-scope axis, or --model approx may apply)"
    } else {
        ""
    }
}

/// The numerical model's shape lies on a range of ζ not connected to the circle
/// (issue 8): say so, never silently.
fn warn_disconnected(disconnected: bool, pe0: f64, abar: f64, zeta: f64) {
    if disconnected {
        warn(&format!(
            "Pe0 = {pe0:.4}, a/a0 = {abar:.4}: the contact shape lies on an admissible range of \
             zeta not connected to the circle (zeta = {zeta:.3}): a second solution branch, \
             poorly converged in the number of harmonics (docs/validation.md, \"Disconnected \
             branch\")"
        ));
    }
}

fn warn(message: &str) {
    eprintln!("warning: {message}");
}

fn execute(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Describe {
            setup,
            velocity,
            json,
        } => describe(&setup, velocity, json),
        Command::Indent {
            setup,
            duration,
            points,
            initial_radius,
            output,
        } => indent(&setup, duration, points, initial_radius, &output),
        Command::Slide {
            setup,
            velocity,
            static_time,
            initial_radius,
            duration,
            points,
            model,
            steady_radius,
            solver,
            output,
        } => slide(
            &setup,
            SlideOptions {
                velocity,
                static_time,
                initial_radius,
                duration,
                points,
                model,
                steady_radius,
            },
            &solver,
            &output,
        ),
        Command::Run {
            file,
            points,
            model,
            solver,
            output,
        } => run_file(&file, points, model, &solver, &output),
        Command::Steady {
            pe0,
            velocity,
            points,
            setup,
            solver,
            output,
        } => steady(pe0, velocity, points, &setup, &solver, &output),
        Command::Field {
            pe0,
            velocity,
            abar,
            abar_dot,
            zeta,
            points,
            grid,
            setup,
            solver,
            output,
        } => field(
            pe0,
            velocity,
            (abar, abar_dot, zeta),
            points,
            grid,
            &setup,
            &solver,
            &output,
        ),
        Command::StictionMap {
            pe0,
            points,
            static_time,
            setup,
            solver,
            output,
        } => stiction(pe0, points, static_time, &setup, &solver, &output),
        Command::Fit(command) => fit::run_fit(command),
        Command::Synth(command) => fit::run_synth(command),
        Command::Figures { out, data, quick } => figures_command(&out, data, quick),
    }
}

#[derive(Debug, Serialize)]
struct Description {
    film: String,
    a0_m: f64,
    tau_s: f64,
    pressure_scale_pa: f64,
    modulus_pa: f64,
    mobility_m4_per_n_s: f64,
    thickness_m: f64,
    radius_m: f64,
    load_n: f64,
    thickness_over_a0: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    velocity_m_per_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pe0: Option<f64>,
}

fn setup_warnings(setup: &ContactSetup) -> Vec<String> {
    let s = setup.scales();
    let ratio = setup.film.thickness_m() / s.a0_m;
    let mut w = Vec::new();
    if ratio > THIN_FILM_LIMIT {
        w.push(format!(
            "the film is not thin compared to the contact: e0/a0 = {ratio:.3} > {THIN_FILM_LIMIT}; the thin-film model assumes e0 << a0"
        ));
    }
    w
}

fn describe(args: &SetupArgs, velocity: Option<f64>, json: bool) -> anyhow::Result<()> {
    let (setup, label) = args.setup()?;
    let s = setup.scales();
    let pe0 = velocity.map(|v| s.peclet(v));
    for w in setup_warnings(&setup) {
        warn(&w);
    }
    if let Some(p) = pe0 {
        if p > CAVITATION_PECLET {
            warn(&format!(
                "Pe0 = {p:.3} > {CAVITATION_PECLET}: the paper observed cavitation in this regime"
            ));
        }
    }
    let d = Description {
        film: label,
        a0_m: s.a0_m,
        tau_s: s.tau_s,
        pressure_scale_pa: s.pressure_scale_pa,
        modulus_pa: setup.film.modulus_pa(),
        mobility_m4_per_n_s: setup.film.mobility_m4_per_n_s(),
        thickness_m: setup.film.thickness_m(),
        radius_m: setup.radius_m,
        load_n: setup.load_n,
        thickness_over_a0: setup.film.thickness_m() / s.a0_m,
        velocity_m_per_s: velocity,
        pe0,
    };
    let mut out = std::io::stdout().lock();
    if json {
        return write_json(&mut out, &d);
    }
    writeln!(out, "film          {}", d.film)?;
    writeln!(out, "  thickness   e0 = {}", si(d.thickness_m, "m"))?;
    writeln!(
        out,
        "  modulus     E  = {} (drained, oedometric)",
        si(d.modulus_pa, "Pa")
    )?;
    writeln!(
        out,
        "  mobility    κ  = {:.3e} m⁴/(N·s)",
        d.mobility_m4_per_n_s
    )?;
    writeln!(out, "probe         R  = {}", si(d.radius_m, "m"))?;
    writeln!(out, "load          F  = {}", si(d.load_n, "N"))?;
    writeln!(out, "scales")?;
    writeln!(out, "  contact radius    a0 = {}", si(d.a0_m, "m"))?;
    writeln!(out, "  poroelastic time  τ  = {}", si(d.tau_s, "s"))?;
    writeln!(
        out,
        "  pressure scale    P  = {}",
        si(d.pressure_scale_pa, "Pa")
    )?;
    writeln!(
        out,
        "  thinness          e0/a0 = {}",
        significant(d.thickness_over_a0, 3)
    )?;
    if let (Some(v), Some(p)) = (velocity, pe0) {
        writeln!(out, "sliding       v  = {}/s", si(v, "m"))?;
        writeln!(
            out,
            "  Péclet number     Pe0 = τv/a0 = {}",
            significant(p, 4)
        )?;
        writeln!(
            out,
            "  regime            {}",
            if p <= 1.0 {
                "Pe0 <= 1: circular contact, a relaxes to a0 as in static indentation"
            } else {
                "Pe0 > 1: lift shrinks the contact (a_s < a0); friction peaks possible after long holds"
            }
        )?;
    }
    Ok(())
}

#[derive(Debug, Serialize)]
struct IndentRow {
    t_s: f64,
    a_m: f64,
    abar: f64,
    elastic_load: f64,
}

fn film_comments(setup: &ContactSetup, label: &str) -> Vec<String> {
    let s = setup.scales();
    vec![
        format!(
            "film {label}: e0 = {}, E = {}, kappa = {:.4e} m^4/(N s); probe R = {}; load F = {}",
            si(setup.film.thickness_m(), "m"),
            si(setup.film.modulus_pa(), "Pa"),
            setup.film.mobility_m4_per_n_s(),
            si(setup.radius_m, "m"),
            si(setup.load_n, "N"),
        ),
        format!(
            "scales: a0 = {}, tau = {}",
            si(s.a0_m, "m"),
            si(s.tau_s, "s")
        ),
    ]
}

fn indent(
    args: &SetupArgs,
    duration: f64,
    points: usize,
    initial_radius: Option<f64>,
    output: &OutputArgs,
) -> anyhow::Result<()> {
    command_plots::check(output)?;
    let (setup, label) = args.setup()?;
    for w in setup_warnings(&setup) {
        warn(&w);
    }
    let protocol = Protocol {
        setup,
        initial_radius_m: initial_radius.unwrap_or(0.0),
        segments: vec![Segment::hold(duration)],
    };
    let times = Protocol::uniform_times(0.0, duration, points);
    let report = protocol.simulate(&CircularModel, &times, &IntegratorConfig::default())?;
    if let Some(p) = &output.plot {
        let t: Vec<f64> = report.samples.iter().map(|s| s.t_tot_s).collect();
        let a: Vec<f64> = report.samples.iter().map(|s| s.a_m).collect();
        command_plots::indent(
            p,
            &t,
            &a,
            &format!("static indentation, F = {}", si(setup.load_n, "N")),
        )?;
    }
    let mut out = open_output(output.out.as_deref())?;
    if output.json {
        return write_json(&mut out, &report);
    }
    let rows: Vec<IndentRow> = report
        .samples
        .iter()
        .map(|s| IndentRow {
            t_s: s.t_tot_s,
            a_m: s.a_m,
            abar: s.abar,
            elastic_load: s.elastic_load,
        })
        .collect();
    let mut comments =
        vec!["poroslide indent: static indentation, law P29 (MODEL.md section 5)".to_string()];
    comments.extend(film_comments(&setup, &label));
    let last = rows.last().expect("at least two points");
    comments.push(format!(
        "after {}: a = {} (a/a0 = {})",
        si(duration, "s"),
        si(last.a_m, "m"),
        significant(last.abar, 5)
    ));
    write_csv(&mut *out, &comments, &rows)
}

struct SlideOptions {
    velocity: f64,
    static_time: Option<f64>,
    initial_radius: Option<f64>,
    duration: f64,
    points: usize,
    model: ModelChoice,
    steady_radius: Option<f64>,
}

fn build_model(
    choice: ModelChoice,
    steady_radius_m: Option<f64>,
    setup: &ContactSetup,
    solver: &SolverArgs,
) -> anyhow::Result<Box<dyn ContactModel>> {
    if steady_radius_m.is_some() && choice != ModelChoice::Approx {
        bail!("--steady-radius is only used by --model approx");
    }
    match choice {
        ModelChoice::Circular => Ok(Box::new(CircularModel)),
        ModelChoice::Auto | ModelChoice::Numerical => Ok(Box::new(solver.model()?)),
        ModelChoice::Approx => Ok(match steady_radius_m {
            Some(a_s) => Box::new(ApproximateModel::new(SteadySource::Given {
                abar: a_s / setup.scales().a0_m,
            })),
            None => Box::new(approximate_from_numerical(std::sync::Arc::new(
                solver.model()?,
            ))),
        }),
    }
}

fn model_section(name: &str) -> &'static str {
    match name {
        "circular" => "5",
        "approx" => "6",
        _ => "7",
    }
}

fn slide(
    args: &SetupArgs,
    o: SlideOptions,
    solver: &SolverArgs,
    output: &OutputArgs,
) -> anyhow::Result<()> {
    command_plots::check(output)?;
    let (setup, label) = args.setup()?;
    let scales = setup.scales();
    let model = build_model(o.model, o.steady_radius, &setup, solver)?;
    let (protocol, t_sta, equivalent) = match (o.static_time, o.initial_radius) {
        (_, Some(a_i)) => {
            let abar = a_i / scales.a0_m;
            // equivalent static time: the indentation time to reach a_i (if a_i < a0)
            let equivalent = (abar < 1.0).then(|| scales.tau_s * indentation_time(abar));
            (
                Protocol {
                    setup,
                    initial_radius_m: a_i,
                    segments: vec![Segment::slide(o.duration, o.velocity)],
                },
                equivalent.unwrap_or(0.0),
                true,
            )
        }
        (static_time, None) => {
            let t = static_time.unwrap_or(0.0);
            (
                Protocol::static_then_slide(setup, t, o.velocity, o.duration),
                t,
                false,
            )
        }
    };
    let start = protocol.sliding_start_s().unwrap_or(0.0);
    let times = Protocol::uniform_times(start, start + o.duration, o.points);
    let mut report = protocol.simulate(model.as_ref(), &times, &IntegratorConfig::default())?;
    // Sliding time on the exact uniform grid; t_tot counts the static time (with
    // --initial-radius, the equivalent one).
    let sliding_times = Protocol::uniform_times(0.0, o.duration, o.points);
    for (s, t) in report.samples.iter_mut().zip(sliding_times) {
        s.t_sli_s = t;
        s.t_tot_s = t + t_sta;
    }
    for w in &report.warnings {
        warn(w);
    }
    let mut comments = vec![format!(
        "poroslide slide: model {} (MODEL.md section {})",
        model.name(),
        model_section(model.name())
    )];
    comments.extend(film_comments(&setup, &label));
    comments.push(format!(
        "sliding: v = {}/s, Pe0 = tau v / a0 = {}",
        si(o.velocity, "m"),
        significant(scales.peclet(o.velocity), 4)
    ));
    if equivalent {
        comments.push(format!(
            "start: a = {} given{}",
            si(protocol.initial_radius_m, "m"),
            if t_sta > 0.0 {
                format!(
                    "; t_tot counts the equivalent static time {}",
                    si(t_sta, "s")
                )
            } else {
                "; a >= a0 has no equivalent static time: t_tot = t_sli".to_string()
            }
        ));
    } else {
        comments.push(format!(
            "static time before sliding: t_sta = {}",
            si(t_sta, "s")
        ));
    }
    comments.extend(transient_comments(&report, setup.load_n));
    if let Some(p) = &output.plot {
        let title = format!(
            "v = {}/s, t_sta = {}, model {}",
            si(o.velocity, "m"),
            si(t_sta, "s"),
            model.name()
        );
        command_plots::transients(p, &[(String::new(), &report)], true, &title)?;
    }
    let mut out = open_output(output.out.as_deref())?;
    if output.json {
        return write_json(&mut out, &report);
    }
    if output.out.is_some() {
        let mut stdout = std::io::stdout().lock();
        for c in &comments {
            writeln!(stdout, "{c}")?;
        }
    }
    write_csv(&mut *out, &comments, &report.samples)
}

fn transient_comments(report: &ProtocolReport, load_n: f64) -> Vec<String> {
    report
        .transients
        .iter()
        .map(|t| {
            let what = match t.kind {
                TransientKind::Overshoot => format!(
                    "OVERSHOOT: a friction peak, Ft starts at {} x the steady friction and relaxes down",
                    significant(t.initial_over_steady_friction, 4)
                ),
                TransientKind::Undershoot => format!(
                    "undershoot: no friction peak, Ft rises from {} x the steady friction",
                    significant(t.initial_over_steady_friction, 4)
                ),
                TransientKind::Steady => "already steady".to_string(),
            };
            format!(
                "transient: a from {} to steady a_s = {} (a_ini/a_s = {}); steady Ft = {} (Ft/F = {}, scaling law with unknown prefactor); {what}",
                si(t.initial_radius_m, "m"),
                si(t.steady_radius_m, "m"),
                significant(t.initial_radius_m / t.steady_radius_m, 4),
                si(t.steady_friction_ratio * load_n, "N"),
                significant(t.steady_friction_ratio, 4),
            )
        })
        .collect()
}

fn run_file(
    file: &std::path::Path,
    points: Option<usize>,
    model_override: Option<ModelChoice>,
    solver: &SolverArgs,
    output: &OutputArgs,
) -> anyhow::Result<()> {
    command_plots::check(output)?;
    let experiment = experiment::load(file)?;
    let choice = match (model_override, experiment.model.as_deref()) {
        (Some(m), _) => m,
        (None, None) => ModelChoice::Auto,
        (None, Some(name)) => {
            <ModelChoice as clap::ValueEnum>::from_str(name, true).map_err(|_| {
                anyhow::anyhow!(
                    "{}: unknown model '{name}'; expected circular or approx",
                    file.display()
                )
            })?
        }
    };
    let points = points.or(experiment.points).unwrap_or(301);
    let mut reports = Vec::new();
    for (name, protocol) in &experiment.runs {
        let model = build_model(choice, experiment.steady_radius_m, &protocol.setup, solver)
            .with_context(|| format!("{}", file.display()))?;
        let times = Protocol::uniform_times(0.0, protocol.total_duration_s(), points);
        let report = protocol
            .simulate(model.as_ref(), &times, &IntegratorConfig::default())
            .with_context(|| format!("{}: run '{name}'", file.display()))?;
        for w in &report.warnings {
            warn(&format!("run '{name}': {w}"));
        }
        reports.push((name.clone(), protocol.setup.load_n, report));
    }
    if let Some(p) = &output.plot {
        let runs: Vec<(String, &ProtocolReport)> =
            reports.iter().map(|(n, _, r)| (n.clone(), r)).collect();
        let title = experiment
            .title
            .clone()
            .unwrap_or_else(|| format!("{}", file.display()));
        command_plots::transients(p, &runs, false, &title)?;
    }
    let mut out = open_output(output.out.as_deref())?;
    if output.json {
        let runs: Vec<_> = reports
            .iter()
            .map(|(n, _, r)| serde_json::json!({"run": n, "report": r}))
            .collect();
        return write_json(
            &mut out,
            &serde_json::json!({"title": experiment.title, "runs": runs}),
        );
    }
    let mut comments = vec![format!(
        "poroslide run {}: {} run(s), model {}",
        file.display(),
        reports.len(),
        reports.first().map_or("", |r| r.2.model.as_str())
    )];
    if let Some(t) = &experiment.title {
        comments.push(t.clone());
    }
    if let Some((_, protocol)) = experiment.runs.first() {
        comments.extend(film_comments(&protocol.setup, "from file"));
    }
    for (name, load, r) in &reports {
        for c in transient_comments(r, *load) {
            comments.push(format!("run '{name}': {c}"));
        }
    }
    let rows: Vec<(&str, &poroslide::Sample)> = reports
        .iter()
        .flat_map(|(name, _, r)| r.samples.iter().map(move |s| (name.as_str(), s)))
        .collect();
    write_labelled_csv(&mut *out, &comments, "run", &rows)
}

fn figures_command(dir: &std::path::Path, data: bool, quick: bool) -> anyhow::Result<()> {
    let (bar, tick) = progress(figures::STEPS);
    bar.set_message("figures");
    let made = figures::make_all(figures::Quality { quick }, &tick)?;
    bar.set_message("writing");
    let written = figures::write_all(&made, dir, data)?;
    bar.finish_and_clear();
    println!(
        "wrote {} figures ({} files) to {}; captions in {}",
        made.len(),
        written.len(),
        dir.display(),
        dir.join("index.md").display()
    );
    Ok(())
}

/// A bar on stderr for a job of `len` steps, shown after a second (see
/// [`output::delayed_progress`]).
fn progress(len: usize) -> (indicatif::ProgressBar, impl Fn() + Sync) {
    output::delayed_progress(Some(len), "{msg} [{bar:40}] {pos}/{len} ({eta} left)")
}

/// Pe0 from `--pe0` or from `--velocity` on the film.
fn peclet_values(
    pe0: Option<PecletRange>,
    velocity: Option<f64>,
    points: usize,
    setup: &ContactSetup,
) -> anyhow::Result<Vec<f64>> {
    match (pe0, velocity) {
        (Some(r), _) => Ok(r.values(points)),
        (None, Some(v)) => {
            let p = setup.scales().peclet(v);
            if p > args::MAX_PECLET {
                bail!(
                    "--velocity: Pe0 = {p:.4} on this film exceeds {}",
                    args::MAX_PECLET
                );
            }
            Ok(vec![p])
        }
        (None, None) => bail!("give --pe0 or --velocity"),
    }
}

#[derive(Debug, Serialize)]
struct DimensionalSteady<'a> {
    #[serde(flatten)]
    steady: &'a SteadyState,
    velocity_m_per_s: f64,
    steady_radius_m: f64,
    a0_m: f64,
    tau_s: f64,
    friction_n: f64,
    relaxation_time_s: f64,
    note: &'static str,
}

const PREFACTOR_NOTE: &str = "friction from the scaling law P28: its Pe0, radius and shape dependence is predicted, its prefactor is not";

fn steady(
    pe0: Option<PecletRange>,
    velocity: Option<f64>,
    points: usize,
    setup_args: &SetupArgs,
    solver: &SolverArgs,
    output: &OutputArgs,
) -> anyhow::Result<()> {
    command_plots::check(output)?;
    let (setup, label) = setup_args.setup()?;
    let model = solver.model()?;
    let values = peclet_values(pe0, velocity, points, &setup)?;
    for p in values.iter().filter(|p| **p > CAVITATION_PECLET).take(1) {
        warn(&format!(
            "Pe0 = {p:.3} > {CAVITATION_PECLET}: the paper observed cavitation in this regime"
        ));
    }
    let (bar, tick) = progress(values.len());
    bar.set_message("steady sweep");
    let results = steady_sweep(&model, &values, &tick);
    bar.finish_and_clear();
    let mut states = Vec::with_capacity(results.len());
    for r in results {
        states.push(r?);
    }
    if let Some(s) = states.iter().find(|s| s.disconnected_branch) {
        warn_disconnected(true, s.pe0, s.abar, s.zeta);
    }
    if let Some(p) = &output.plot {
        command_plots::steady(p, &states)?;
    }
    let mut out = open_output(output.out.as_deref())?;
    let scales = setup.scales();
    if states.len() == 1 {
        let s = &states[0];
        if let Some(v) = velocity {
            let d = DimensionalSteady {
                steady: s,
                velocity_m_per_s: v,
                steady_radius_m: s.abar * scales.a0_m,
                a0_m: scales.a0_m,
                tau_s: scales.tau_s,
                friction_n: s.friction_ratio * setup.load_n,
                relaxation_time_s: poroslide::relaxation_time(scales.tau_s, s.abar),
                note: PREFACTOR_NOTE,
            };
            if output.json {
                return write_json(&mut out, &d);
            }
            writeln!(
                out,
                "steady sliding at v = {}/s on {label}: Pe0 = {}",
                si(v, "m"),
                significant(s.pe0, 4)
            )?;
            writeln!(
                out,
                "  steady radius   a_s = {} (a_s/a0 = {}, a0 = {})",
                si(d.steady_radius_m, "m"),
                significant(s.abar, 6),
                si(scales.a0_m, "m")
            )?;
            writeln!(out, "  asymmetry       ζ = {}", significant(s.zeta, 6))?;
            writeln!(
                out,
                "  friction        Ft = {} (Ft/F = {}; {})",
                si(d.friction_n, "N"),
                significant(s.friction_ratio, 4),
                PREFACTOR_NOTE
            )?;
            writeln!(
                out,
                "  lift            F_lift = {} x 2F/π, elastic load {} x 2F/π",
                significant(s.lift, 5),
                significant(s.elastic_load, 5)
            )?;
            writeln!(
                out,
                "  relaxation time τ a_s²/a0² = {}",
                si(d.relaxation_time_s, "s")
            )?;
            return Ok(());
        }
        if output.json {
            return write_json(&mut out, s);
        }
        writeln!(out, "steady sliding at Pe0 = {}", significant(s.pe0, 4))?;
        writeln!(
            out,
            "  a_s/a0 = {}   ζ = {}",
            significant(s.abar, 6),
            significant(s.zeta, 6)
        )?;
        writeln!(
            out,
            "  Ft/F = {}   ({PREFACTOR_NOTE})",
            significant(s.friction_ratio, 5)
        )?;
        writeln!(
            out,
            "  I = {}   A/A0 = {}",
            significant(s.dissipation_integral, 6),
            significant(s.area_ratio, 6)
        )?;
        writeln!(
            out,
            "  lift = {}   elastic load = {}   (units of 2F/π; sum π/2)",
            significant(s.lift, 6),
            significant(s.elastic_load, 6)
        )?;
        return Ok(());
    }
    if output.json {
        return write_json(&mut out, &states);
    }
    let comments = vec![
        format!(
            "poroslide steady: numerical model (MODEL.md section 7), {} Pe0 values from {} to {}",
            states.len(),
            values[0],
            values[values.len() - 1]
        ),
        format!(
            "solver: edge band {} a0 ({:?}), {} harmonics; {PREFACTOR_NOTE}",
            solver.edge_band, solver.edge_scope, solver.harmonics
        ),
    ];
    write_csv(&mut *out, &comments, &states)
}

#[derive(Debug, Serialize)]
struct AxisRow {
    x_bar: f64,
    p_bar: f64,
    sigma_bar: f64,
    elastic_bar: f64,
}

#[derive(Debug, Serialize)]
struct GridRow {
    x_bar: f64,
    y_bar: f64,
    inside: bool,
    p_bar: f64,
    sigma_bar: f64,
    elastic_bar: f64,
}

#[allow(clippy::too_many_arguments)]
fn field(
    pe0: Option<PecletRange>,
    velocity: Option<f64>,
    state: (Option<f64>, Option<f64>, Option<f64>),

    points: usize,
    grid: Option<(usize, usize)>,
    setup_args: &SetupArgs,
    solver: &SolverArgs,
    output: &OutputArgs,
) -> anyhow::Result<()> {
    command_plots::check(output)?;
    let (setup, _) = setup_args.setup()?;
    if matches!(pe0, Some(r) if r.start != r.end) {
        bail!("--pe0: field takes one Péclet number, not a range");
    }
    let pe0 = peclet_values(pe0, velocity, 2, &setup)?[0];
    let model = solver.model()?;
    if let Some(a) = state.0 {
        if !(a > 0.0 && a <= 10.0) {
            bail!("--abar: the reduced radius a/a0 must be in (0, 10], got {a}");
        }
    }
    let (abar, abar_dot, zeta, what) = match state {
        (None, _, _) => {
            let s = model.steady(pe0)?;
            warn_disconnected(s.disconnected_branch, pe0, s.abar, s.zeta);
            (s.abar, 0.0, s.zeta, "steady state".to_string())
        }
        (Some(a), None, _) => {
            let r = model.rate(a, pe0)?;
            warn_disconnected(r.disconnected_branch, pe0, a, r.zeta);
            (
                a,
                r.abar_dot,
                r.zeta,
                format!(
                    "transient state, da/dt = {} a0/τ",
                    significant(r.abar_dot, 5)
                ),
            )
        }
        (Some(a), Some(d), Some(z)) => {
            if !(z > 0.0 && z <= 1.0) {
                bail!("--zeta: the shape ratio must be in (0, 1], got {z}");
            }
            (
                a,
                d,
                z,
                "given state (no force balance or edge criterion imposed)".to_string(),
            )
        }
        (Some(_), Some(_), None) => bail!("--abar-dot needs --zeta"),
    };
    let scales = setup.scales();
    let comments = vec![
        format!(
            "poroslide field: Pe0 = {}, {what}: a/a0 = {}, zeta = {} (MODEL.md section 7)",
            significant(pe0, 4),
            significant(abar, 6),
            significant(zeta, 6)
        ),
        format!(
            "reduced: x_bar = x/a, p_bar = p/P, sigma_bar = sigma/P with P = 2F/(pi a0^2) = {}; a = {}",
            si(scales.pressure_scale_pa, "Pa"),
            si(abar * scales.a0_m, "m")
        ),
    ];
    let mut out = open_output(output.out.as_deref())?;
    match grid {
        None => {
            let f = model.field_axis(abar, abar_dot, pe0, zeta, points)?;
            if let Some(p) = &output.plot {
                let title = format!(
                    "Pe0 = {}, a/a0 = {}, ζ = {}",
                    significant(pe0, 4),
                    significant(abar, 4),
                    significant(zeta, 4)
                );
                command_plots::field_axis(p, &f.x, &f.pressure, &f.stress, &f.elastic, &title)?;
            }
            if output.json {
                return write_json(&mut out, &f);
            }
            let rows: Vec<AxisRow> = (0..f.x.len())
                .map(|i| AxisRow {
                    x_bar: f.x[i],
                    p_bar: f.pressure[i],
                    sigma_bar: f.stress[i],
                    elastic_bar: f.elastic[i],
                })
                .collect();
            write_csv(&mut *out, &comments, &rows)
        }
        Some((nx, ny)) => {
            let g = model.field_grid(abar, abar_dot, pe0, zeta, nx, ny)?;
            if let Some(p) = &output.plot {
                let mask = |v: &[f64]| -> Vec<f64> {
                    v.iter()
                        .zip(&g.inside)
                        .map(|(v, i)| if *i { *v } else { f64::NAN })
                        .collect()
                };
                command_plots::field_grid(p, &g.x, &g.y, mask(&g.pressure), mask(&g.stress))?;
            }
            if output.json {
                return write_json(&mut out, &g);
            }
            let mut rows = Vec::with_capacity(g.inside.len());
            for (j, &y) in g.y.iter().enumerate() {
                for (i, &x) in g.x.iter().enumerate() {
                    let k = j * g.x.len() + i;
                    rows.push(GridRow {
                        x_bar: x,
                        y_bar: y,
                        inside: g.inside[k],
                        p_bar: g.pressure[k],
                        sigma_bar: g.stress[k],
                        elastic_bar: g.elastic[k],
                    });
                }
            }
            write_csv(&mut *out, &comments, &rows)
        }
    }
}

#[derive(Debug, Serialize)]
struct StictionRow {
    pe0: f64,
    velocity_m_per_s: f64,
    steady_abar: f64,
    steady_radius_m: f64,
    zeta: f64,
    steady_friction_ratio: f64,
    critical_static_time_bar: Option<f64>,
    critical_static_time_s: Option<f64>,
    static_time_s: Option<f64>,
    initial_abar: Option<f64>,
    peak: Option<bool>,
    peak_over_steady: Option<f64>,
    peak_over_steady_model: Option<f64>,
}

fn stiction(
    pe0: PecletRange,
    points: usize,
    static_time: Option<f64>,
    setup_args: &SetupArgs,
    solver: &SolverArgs,
    output: &OutputArgs,
) -> anyhow::Result<()> {
    command_plots::check(output)?;
    let (setup, label) = setup_args.setup()?;
    let scales = setup.scales();
    let model: NumericalModel = solver.model()?;
    let values = pe0.values(points);
    let (bar, tick) = progress(values.len());
    bar.set_message("stiction map");
    let results = stiction_map(
        &model,
        &values,
        static_time.map(|t| t / scales.tau_s),
        &tick,
    );
    bar.finish_and_clear();
    let mut rows = Vec::with_capacity(results.len());
    for r in results {
        let p: StictionPoint = r?;
        rows.push(StictionRow {
            pe0: p.pe0,
            velocity_m_per_s: scales.velocity_for_peclet(p.pe0),
            steady_abar: p.steady_abar,
            steady_radius_m: p.steady_abar * scales.a0_m,
            zeta: p.zeta,
            steady_friction_ratio: p.steady_friction_ratio,
            critical_static_time_bar: p.critical_static_time_bar,
            critical_static_time_s: p.critical_static_time_bar.map(|t| t * scales.tau_s),
            static_time_s: static_time,
            initial_abar: p.initial_abar,
            peak: p.peak,
            peak_over_steady: p.peak_over_steady,
            peak_over_steady_model: p.peak_over_steady_model,
        });
    }
    if let Some(p) = &output.plot {
        let pe: Vec<f64> = rows.iter().map(|r| r.pe0).collect();
        let tc: Vec<Option<f64>> = rows.iter().map(|r| r.critical_static_time_s).collect();
        let heights: Vec<Option<f64>> = rows.iter().map(|r| r.peak_over_steady).collect();
        command_plots::stiction(p, &pe, &tc, static_time.map(|t| (heights.as_slice(), t)))?;
    }
    let mut out = open_output(output.out.as_deref())?;
    if output.json {
        return write_json(&mut out, &rows);
    }
    let mut comments = vec![
        "poroslide stiction-map: a friction peak appears iff t_sta > t_c = tau [artanh(a_s^2/a0^2) - a_s^2/a0^2] (MODEL.md section 8); empty t_c: no peak possible (Pe0 <= 1)".to_string(),
    ];
    comments.extend(film_comments(&setup, &label));
    if let Some(t) = static_time {
        comments.push(format!(
            "static time {}: peak_over_steady = (a(t_sta)/a_s)^(9/2) (P38-P39); peak_over_steady_model uses the numerical friction at a(t_sta), empty where that state has no admissible shape",
            si(t, "s")
        ));
    }
    write_csv(&mut *out, &comments, &rows)
}
