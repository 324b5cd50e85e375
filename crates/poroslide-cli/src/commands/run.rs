//! `poroslide run FILE.toml`: the protocols (holds, slides, load changes) of an
//! experiment file (schema in [`crate::schema::experiment`]), one or more runs.

use anyhow::Context;

use super::common::{build_model, film_comments, transient_comments, warn};
use crate::args::{ModelChoice, OutputArgs, SolverArgs};
use crate::command_plots;
use crate::output::{open_output, write_csv, write_json, write_labelled_csv};
use crate::schema::experiment;
use poroslide::{IntegratorConfig, ProtocolReport};

/// Run `poroslide run FILE.toml`.
pub fn run(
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
                    "{}: unknown model '{name}'; expected auto, numerical, free, circular or approx",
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
        let times = protocol.sample_times(points);
        let report = protocol
            .simulate(model.as_ref(), &times, &IntegratorConfig::default())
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
    for (name, load, r) in &reports {
        for c in transient_comments(r, *load) {
            comments.push(format!("run '{name}': {c}"));
        }
    }
    // a `run` column only when there is more than one run to tell apart (issue 11:
    // single-run files got a column filled with the literal "run")
    if let [(_, _, only)] = reports.as_slice() {
        return write_csv(&mut *out, &comments, &only.samples);
    }
    let rows: Vec<(&str, &poroslide::Sample)> = reports
        .iter()
        .flat_map(|(name, _, r)| r.samples.iter().map(move |s| (name.as_str(), s)))
        .collect();
    write_labelled_csv(&mut *out, &comments, "run", &rows)
}
