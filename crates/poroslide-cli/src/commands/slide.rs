//! `poroslide slide`: the paper's experiment, a static hold then sliding at
//! constant velocity, with the circular, approximate or numerical model
//! (MODEL.md sections 5-7).

use std::io::Write;

use super::common::{build_model, film_comments, transient_comments, warn};
use crate::args::{ModelChoice, OutputArgs, SetupArgs, SolverArgs};
use crate::command_plots;
use crate::output::{open_output, si, significant, write_csv, write_json};
use poroslide::{indentation_time, IntegratorConfig, Protocol, Segment};

/// The `slide` options that are not shared with other commands.
pub struct SlideOptions {
    pub velocity: f64,
    pub static_time: Option<f64>,
    pub initial_radius: Option<f64>,
    pub duration: f64,
    pub points: usize,
    pub model: ModelChoice,
    pub steady_radius: Option<f64>,
}

/// The MODEL.md section of a model, by name.
fn model_section(name: &str) -> &'static str {
    match name {
        "circular" => "5",
        "approx" => "6",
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
    comments.extend(transient_comments(&report, setup.load_n()));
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
