//! `poroslide run FILE.toml`: the protocols (holds, slides, load changes) of an
//! experiment file (schema in [`crate::schema::experiment`]), one or more runs.

use anyhow::Context;

use super::common::{
    build_model, check_friction, film_comments, friction_comment, transient_comments, warn,
};
use crate::args::{FrictionArgs, ModelChoice, OutputArgs, SolverArgs};
use crate::command_plots;
use crate::output::{open_output, write_csv, write_json, write_labelled_csv};
use crate::schema::experiment;
use poroslide::{dynamics::transient::IntegratorConfig, InterfacialFriction, ProtocolReport};

/// Run `poroslide run FILE.toml`.
pub fn run(
    file: &std::path::Path,
    points: Option<usize>,
    model_override: Option<ModelChoice>,
    (friction_args, solver): (&FrictionArgs, &SolverArgs),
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
                    "{}: unknown model '{name}'; expected auto, numerical, free, circular or approx",
                    file.display()
                )
            })?
        }
    };
    let points = points.or(experiment.points).unwrap_or(301);
    // the file's friction keys, each overridden by the option of the same name
    let keys = experiment.friction.unwrap_or_default();
    let friction = InterfacialFriction::from_options(
        friction_args.friction_prefactor.or(keys.friction_prefactor),
        friction_args
            .interfacial_stress
            .or(keys.interfacial_stress_pa),
        friction_args
            .interfacial_log_slope
            .or(keys.interfacial_log_slope_pa),
        friction_args
            .interfacial_reference_velocity
            .or(keys.interfacial_reference_velocity_m_per_s),
    )
    .with_context(|| format!("{}", file.display()))?;
    let mut reports = Vec::new();
    for (name, protocol) in &experiment.runs {
        let model = build_model(choice, experiment.steady_radius_m, &protocol.setup, solver)
            .with_context(|| format!("{}", file.display()))?;
        let times = protocol.sample_times(points);
        check_friction(friction.as_ref(), &protocol.sliding_velocities())
            .with_context(|| format!("{}: run '{name}'", file.display()))?;
        let config = IntegratorConfig::default();
        let report = protocol
            .simulate(model.as_ref(), &times, &config, friction.as_ref())
            .with_context(|| format!("{}: run '{name}'", file.display()))?;
        for w in &report.warnings {
            warn(&format!("run '{name}': {w}"));
        }
        reports.push((name.clone(), protocol.setup.load_n(), report));
    }
    if let Some(p) = &output.plot {
        let runs: Vec<(String, &ProtocolReport)> =
            reports.iter().map(|(n, _, r)| (n.clone(), r)).collect();
        let title = experiment
            .title
            .clone()
            .unwrap_or_else(|| format!("{}", file.display()));
        command_plots::transients(p, output.dpi, &runs, false, &title)?;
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
    comments.extend(friction.as_ref().map(friction_comment));
    for (name, load, r) in &reports {
        for c in transient_comments(r, *load) {
            comments.push(format!("run '{name}': {c}"));
        }
    }
    // a `run` column only when there is more than one run to tell apart (
    // single-run files got a column filled with the literal "run")
    if let [(_, _, only)] = reports.as_slice() {
        return write_csv(&mut *out, &comments, &only.samples);
    }
    let rows: Vec<(&str, &poroslide::dynamics::protocol::Sample)> = reports
        .iter()
        .flat_map(|(name, _, r)| r.samples.iter().map(move |s| (name.as_str(), s)))
        .collect();
    write_labelled_csv(&mut *out, &comments, "run", &rows)
}
