//! `poroslide`: the command-line face of the poroslide library. Argument parsing,
//! file I/O and formatting only; the physics lives in the library crate.

mod args;
mod experiment;
mod output;

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::{Parser, Subcommand};
use serde::Serialize;

use args::{ModelChoice, OutputArgs, SetupArgs};
use output::{open_output, si, significant, write_csv, write_json, write_labelled_csv};
use poroslide::{
    indentation_time, ApproximateModel, CircularModel, ContactModel, ContactSetup,
    IntegratorConfig, Protocol, ProtocolReport, Segment, SteadySource, TransientKind,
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
        #[arg(long, value_enum, default_value = "circular")]
        model: ModelChoice,
        /// Steady sliding radius a_s for --model approx (e.g. the measured 128um).
        #[arg(long, value_parser = args::length, allow_hyphen_values = true)]
        steady_radius: Option<f64>,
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
        output: OutputArgs,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match execute(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // A closed pipe (`poroslide slide | head`) is not an error.
            if let Some(io) = e.downcast_ref::<std::io::Error>() {
                if io.kind() == std::io::ErrorKind::BrokenPipe {
                    return ExitCode::SUCCESS;
                }
            }
            eprintln!("error: {}", one_line(&e));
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
            &output,
        ),
        Command::Run {
            file,
            points,
            model,
            output,
        } => run_file(&file, points, model, &output),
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
    let ratio = setup.film.thickness_m / s.a0_m;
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
        modulus_pa: setup.film.modulus_pa,
        mobility_m4_per_n_s: setup.film.mobility_m4_per_n_s,
        thickness_m: setup.film.thickness_m,
        radius_m: setup.radius_m,
        load_n: setup.load_n,
        thickness_over_a0: setup.film.thickness_m / s.a0_m,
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
            si(setup.film.thickness_m, "m"),
            si(setup.film.modulus_pa, "Pa"),
            setup.film.mobility_m4_per_n_s,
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
) -> anyhow::Result<Box<dyn ContactModel>> {
    match choice {
        ModelChoice::Circular => {
            if steady_radius_m.is_some() {
                bail!("--steady-radius is only used by --model approx");
            }
            Ok(Box::new(CircularModel))
        }
        ModelChoice::Approx => {
            let Some(a_s) = steady_radius_m else {
                bail!("--model approx needs the steady sliding radius: give --steady-radius (e.g. 128um, as measured at 45 um/s on the PDMA film)");
            };
            Ok(Box::new(ApproximateModel::new(SteadySource::Given {
                abar: a_s / setup.scales().a0_m,
            })))
        }
    }
}

fn slide(args: &SetupArgs, o: SlideOptions, output: &OutputArgs) -> anyhow::Result<()> {
    let (setup, label) = args.setup()?;
    let scales = setup.scales();
    let model = build_model(o.model, o.steady_radius, &setup)?;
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
    // t_tot counts the static time; with --initial-radius, the equivalent one.
    for s in &mut report.samples {
        s.t_tot_s = s.t_sli_s + t_sta;
    }
    for w in &report.warnings {
        warn(w);
    }
    let mut comments = vec![format!(
        "poroslide slide: model {} (MODEL.md sections {})",
        model.name(),
        if model.name() == "circular" { "5" } else { "6" }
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
                "transient: a from {} to steady a_s = {} (a_ini/a_s = {}); steady Ft = {} (Ft/F = {}); {what}",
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
    output: &OutputArgs,
) -> anyhow::Result<()> {
    let experiment = experiment::load(file)?;
    let choice = match (model_override, experiment.model.as_deref()) {
        (Some(m), _) => m,
        (None, None) => ModelChoice::Circular,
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
        let model = build_model(choice, experiment.steady_radius_m, &protocol.setup)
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
