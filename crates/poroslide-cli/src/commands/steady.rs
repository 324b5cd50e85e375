//! `poroslide steady`: steady sliding with the numerical model, a_s, ζ, friction
//! and lift at one Pe0 or over a range (MODEL.md section 7).

use std::io::Write;

use serde::Serialize;

use super::common::{peclet_values, progress, warn, warn_disconnected};
use crate::args::{OutputArgs, PecletRange, SetupArgs, SolverArgs};
use crate::command_plots;
use crate::output::{open_output, si, significant, write_csv, write_json};
use poroslide::{steady_sweep, SteadyState, CAVITATION_PECLET};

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

/// Run `poroslide steady`.
pub fn run(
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
                friction_n: s.friction_ratio * setup.load_n(),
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
