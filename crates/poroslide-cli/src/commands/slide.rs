//! `poroslide slide`: the paper's experiment, a static hold then sliding at
//! constant velocity, with the circular, approximate or numerical model
//! (MODEL.md sections 5-7).

use std::io::Write;

use super::common::{
    build_model, check_friction, film_comments, friction_comment, transient_comments, warn,
};
use crate::args::{ModelChoice, OutputArgs, SetupArgs, SolverArgs};
use crate::command_plots;
use crate::output::{open_output, si, significant, write_csv, write_json};
use poroslide::{
    dynamics::protocol::SlideStart, dynamics::transient::IntegratorConfig, InterfacialFriction,
    SlideExperiment,
};

/// The `slide` options that are not shared with other commands.
pub struct SlideOptions {
    pub velocity: f64,
    pub static_time: Option<f64>,
    pub initial_radius: Option<f64>,
    pub duration: f64,
    pub points: usize,
    pub model: ModelChoice,
    pub steady_radius: Option<f64>,
    /// The friction law of MODEL.md §11 (`None`: all poroelastic, columns as before).
    pub friction: Option<InterfacialFriction>,
}

/// The MODEL.md section of a model, by name.
fn model_section(name: &str) -> &'static str {
    match name {
        "circular" => "5",
        "approximate" => "6",
        "free" => "10",
        _ => "7",
    }
}

/// Run `poroslide slide`.
pub fn run(
    args: &SetupArgs,
    o: SlideOptions,
    solver: &SolverArgs,
    output: &OutputArgs,
) -> anyhow::Result<()> {
    command_plots::check(output)?;
    let (setup, label) = args.setup()?;
    args.check_sliding(&setup, o.velocity, o.initial_radius)?;
    let scales = setup.scales();
    let model = build_model(o.model, o.steady_radius, &setup, solver)?;
    let start = match (o.static_time, o.initial_radius) {
        (_, Some(a_i)) => SlideStart::InitialRadius(a_i),
        (static_time, None) => SlideStart::StaticTime(static_time.unwrap_or(0.0)),
    };
    // Sliding time on the exact uniform grid; t_tot counts the static time (with
    // --initial-radius, the equivalent one): the library's SlideExperiment.
    let experiment = SlideExperiment::new(setup, start, o.velocity, o.duration)?;
    check_friction(o.friction.as_ref(), &[o.velocity])?;
    let config = IntegratorConfig::default();
    let report = experiment.simulate(model.as_ref(), o.points, &config, o.friction.as_ref())?;
    let (protocol, t_sta, equivalent) = (
        &experiment.protocol,
        experiment.static_time_s,
        experiment.equivalent,
    );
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
    } else if o.static_time.is_none() {
        // said in the summary: a = 0 at the start is a choice the user did not make
        let note = "start: no static time or initial radius given, so sliding starts at first contact (t_sta = 0, a = 0 at t = 0)";
        warn(note);
        comments.push(note.to_string());
    } else {
        comments.push(format!(
            "static time before sliding: t_sta = {}",
            si(t_sta, "s")
        ));
    }
    comments.extend(o.friction.as_ref().map(friction_comment));
    comments.extend(transient_comments(&report, setup.load_n()));
    if let Some(p) = &output.plot {
        let title = format!(
            "v = {}/s, t_sta = {}, model {}",
            si(o.velocity, "m"),
            si(t_sta, "s"),
            model.name()
        );
        command_plots::transients(p, output.dpi, &[(String::new(), &report)], true, &title)?;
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
