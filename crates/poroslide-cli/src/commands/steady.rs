//! `poroslide steady`: steady sliding with the numerical model, a_s, ζ, friction
//! and lift at one Pe0 or over a range (MODEL.md section 7).

use std::io::Write;

use serde::Serialize;

use super::common::{
    peclet_values, progress, report_context, warn, warn_disconnected, write_json_with_context,
    WithContext,
};
use super::friction::SteadyValues;
use crate::args::{ModelChoice, OutputArgs, PecletRange, SetupArgs, SolverArgs};
use crate::command_plots;
use crate::output::{open_output, si, significant, write_csv, write_json};
use poroslide::{
    free_steady_sweep, steady_sweep, ContactSetup, InterfacialFriction, Interrupt, ReportContext,
    SteadyState, CAVITATION_PECLET,
};

/// The context of a steady report: on the film with `--velocity` or a friction law
/// (each Pe0 is then a velocity), else in reduced units.
fn steady_context(
    setup: &ContactSetup,
    velocity: Option<f64>,
    friction: Option<&InterfacialFriction>,
    solver: &SolverArgs,
    choice: ModelChoice,
) -> ReportContext {
    let dimensional = velocity.is_some() || friction.is_some();
    let mut context = report_context(setup, dimensional, solver.model_settings(choice), friction);
    context.velocity_m_per_s = velocity;
    context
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

/// Run `poroslide steady`.
pub fn run(
    pe0: Option<PecletRange>,
    velocity: Option<f64>,
    points: usize,
    (setup_args, friction): (&SetupArgs, Option<InterfacialFriction>),
    solver: &SolverArgs,
    output: &OutputArgs,
) -> anyhow::Result<()> {
    command_plots::check(output)?;
    let (setup, label) = setup_args.setup()?;
    let model = solver.model()?;
    let values = peclet_values(pe0, velocity, points, &setup)?;
    let context = steady_context(
        &setup,
        velocity,
        friction.as_ref(),
        solver,
        ModelChoice::Numerical,
    );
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
        command_plots::steady(p, output.dpi, &states)?;
    }
    if let Some(law) = &friction {
        let values: Vec<SteadyValues> = states
            .iter()
            .map(|s| SteadyValues {
                pe0: s.pe0,
                abar: s.abar,
                zeta: s.zeta,
                friction_ratio: s.friction_ratio,
                dissipation_integral: s.dissipation_integral,
                area_ratio: s.area_ratio,
                lift: s.lift,
                elastic_load: s.elastic_load,
            })
            .collect();
        return super::friction::write_steady(&values, law, &setup, &context, output);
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
                return write_json_with_context(&mut *out, &context, "states", &[d]);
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
            return write_json_with_context(&mut *out, &context, "states", &states);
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
        return write_json_with_context(&mut *out, &context, "states", &states);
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

/// One steady state of the free-line model, with the SI model's keys (ζ is the
/// rear radius `ρ̄(π)` in units of `a`, the ζ-equivalent) and the line's own.
#[derive(Debug, Serialize)]
struct FreeSteadyRow {
    pe0: f64,
    abar: f64,
    zeta: f64,
    friction_ratio: f64,
    dissipation_integral: f64,
    area_ratio: f64,
    lift: f64,
    elastic_load: f64,
    evaluations: usize,
    /// Angle of the smallest margin of the dense check (radians).
    binding_angle: f64,
    /// Not defined for the free line (no single shape parameter).
    margin_slope: Option<f64>,
    disconnected_branch: bool,
    front_radius_bar: f64,
    rear_radius_bar: f64,
    detachment_angle_deg: f64,
    /// Smallest rescaled band margin of the dense check (≥ −1e-6).
    dense_margin: f64,
}

impl FreeSteadyRow {
    fn of(s: &poroslide::FreeState, model: &poroslide::FreeModel) -> Self {
        let (dense, binding) = model.dense_margin(s);
        Self {
            pe0: s.pe0,
            abar: s.abar,
            zeta: s.rear_rho(),
            friction_ratio: s.friction_ratio,
            dissipation_integral: s.dissipation_integral,
            area_ratio: s.area_ratio,
            lift: s.lift,
            elastic_load: s.elastic_load,
            evaluations: s.evaluations,
            binding_angle: binding,
            margin_slope: None,
            disconnected_branch: false,
            front_radius_bar: s.front_radius_bar,
            rear_radius_bar: s.rear_radius_bar,
            detachment_angle_deg: s.detachment_angle.to_degrees(),
            dense_margin: dense,
        }
    }
}

#[derive(Debug, Serialize)]
struct FreeSteadyJson {
    #[serde(flatten)]
    row: FreeSteadyRow,
    #[serde(skip_serializing_if = "Option::is_none")]
    velocity_m_per_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    steady_radius_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    friction_n: Option<f64>,
    a0_m: f64,
    tau_s: f64,
    contour_theta_deg: Vec<f64>,
    contour_rho_bar: Vec<f64>,
    model: &'static str,
    note: &'static str,
}

/// Run `poroslide steady --model free` (MODEL.md §10).
pub fn run_free(
    pe0: Option<PecletRange>,
    velocity: Option<f64>,
    points: usize,
    (setup_args, friction): (&SetupArgs, Option<InterfacialFriction>),
    solver: &SolverArgs,
    output: &OutputArgs,
) -> anyhow::Result<()> {
    if output.plot.is_some() {
        anyhow::bail!("steady --model free: --plot is not available yet (use the CSV)");
    }
    let (setup, label) = setup_args.setup()?;
    let model = solver.free_model()?;
    let values = peclet_values(pe0, velocity, points, &setup)?;
    let context = steady_context(
        &setup,
        velocity,
        friction.as_ref(),
        solver,
        ModelChoice::Free,
    );
    if let Some(p) = values.iter().find(|p| **p > 25.0) {
        warn(&format!(
            "Pe0 = {p:.3}: the free-line model is validated for Pe0 <= 25 (docs/validation.md)"
        ));
    }
    let (bar, tick) = progress(values.len());
    bar.set_message("steady sweep (free line)");
    // Parallel chains of warm-started solves (fixed chains of the sorted values: the
    // same bits on any number of threads).
    let results = free_steady_sweep(&model, &values, &tick, &Interrupt::default());
    bar.finish_and_clear();
    let mut states: Vec<poroslide::FreeState> = Vec::with_capacity(values.len());
    for (r, &p) in results.into_iter().zip(&values) {
        states.push(r.map_err(|e| anyhow::anyhow!("free line at Pe0 = {p}: {e}"))?);
    }
    if let Some(law) = &friction {
        let values: Vec<SteadyValues> = states
            .iter()
            .map(|s| SteadyValues {
                pe0: s.pe0,
                abar: s.abar,
                zeta: s.rear_rho(),
                friction_ratio: s.friction_ratio,
                dissipation_integral: s.dissipation_integral,
                area_ratio: s.area_ratio,
                lift: s.lift,
                elastic_load: s.elastic_load,
            })
            .collect();
        return super::friction::write_steady(&values, law, &setup, &context, output);
    }
    let rows: Vec<FreeSteadyRow> = states
        .iter()
        .map(|s| FreeSteadyRow::of(s, &model))
        .collect();
    let mut out = open_output(output.out.as_deref())?;
    let scales = setup.scales();
    if states.len() == 1 {
        let s = &states[0];
        let (theta, rho) = s.contour(181);
        let row = FreeSteadyRow::of(s, &model);
        if output.json {
            let j = FreeSteadyJson {
                row,
                velocity_m_per_s: velocity,
                steady_radius_m: velocity.map(|_| s.abar * scales.a0_m),
                friction_n: velocity.map(|_| s.friction_ratio * setup.load_n()),
                a0_m: scales.a0_m,
                tau_s: scales.tau_s,
                contour_theta_deg: theta,
                contour_rho_bar: rho,
                model: "free",
                note: PREFACTOR_NOTE,
            };
            return write_json(
                &mut out,
                &WithContext {
                    context: &context,
                    result: &j,
                },
            );
        }
        match velocity {
            Some(v) => writeln!(
                out,
                "steady sliding (free contact line) at v = {}/s on {label}: Pe0 = {}",
                si(v, "m"),
                significant(s.pe0, 4)
            )?,
            None => writeln!(
                out,
                "steady sliding (free contact line) at Pe0 = {}",
                significant(s.pe0, 4)
            )?,
        }
        writeln!(
            out,
            "  footprint a/a0 = {} (a = {})",
            significant(s.abar, 6),
            si(s.abar * scales.a0_m, "m")
        )?;
        writeln!(
            out,
            "  front a ρ̄(0) = {}   rear a ρ̄(π) = {}   (units of a0; rear/front = {})",
            significant(s.front_radius_bar, 6),
            significant(s.rear_radius_bar, 6),
            significant(s.rear_rho(), 6)
        )?;
        writeln!(
            out,
            "  the line leaves the footprint at θ = {}°",
            significant(s.detachment_angle.to_degrees(), 5)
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
        return write_json_with_context(&mut *out, &context, "states", &rows);
    }
    let comments = vec![
        format!(
            "poroslide steady --model free: free contact line (MODEL.md section 10), {} Pe0 values from {} to {}",
            rows.len(),
            values[0],
            values[values.len() - 1]
        ),
        format!(
            "solver: edge band {} a0 ({:?}), line nodes {}, harmonics {}; zeta = rear radius rho(pi) in units of a; {PREFACTOR_NOTE}",
            solver.edge_band, solver.edge_scope, solver.line_nodes, solver.line_harmonics
        ),
    ];
    write_csv(&mut *out, &comments, &rows)
}
