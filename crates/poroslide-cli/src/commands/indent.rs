//! `poroslide indent`: static indentation from first contact, a(t) under the
//! indentation law P29 (MODEL.md section 5).

use serde::Serialize;

use super::common::{film_comments, setup_warnings, warn};
use crate::args::{OutputArgs, SetupArgs};
use crate::command_plots;
use crate::output::{open_output, si, significant, write_csv, write_json};
use poroslide::{
    dynamics::protocol::Segment, dynamics::transient::IntegratorConfig, model::CircularModel,
    Protocol,
};

#[derive(Debug, Serialize)]
struct IndentRow {
    t_s: f64,
    a_m: f64,
    abar: f64,
    elastic_load: f64,
}

/// Run `poroslide indent`.
pub fn run(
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
    let report = protocol.simulate(&CircularModel, &times, &IntegratorConfig::default(), None)?;
    if let Some(p) = &output.plot {
        let t: Vec<f64> = report.samples.iter().map(|s| s.t_tot_s).collect();
        let a: Vec<f64> = report.samples.iter().map(|s| s.a_m).collect();
        command_plots::indent(
            p,
            output.dpi,
            &t,
            &a,
            &format!("static indentation, F = {}", si(setup.load_n(), "N")),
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
