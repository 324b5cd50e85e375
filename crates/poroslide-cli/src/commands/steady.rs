//! `poroslide steady`: steady sliding with any contact model — a_s, the shape, the
//! friction and the lift at one Pe0 or over a range (MODEL.md sections 5–7, 10).

use std::io::Write;

use serde::Serialize;

use super::common::{
    model_spec, peclet_values, progress, report_context, sweep_options, warn, warn_disconnected,
    with_cavitation, write_json_result, write_json_with_context,
};
use super::friction::SteadyValues;
use crate::args::{ModelChoice, PecletRange, SweepArgs};
use crate::command_plots;
use crate::output::{open_output, si, significant, write_csv, write_csv_side_by_side};
use poroslide::context::SteadyOnSetup;
use poroslide::model::{cavitation_reports, cavitation_warning, CavitationReport};
use poroslide::{steady_sweep, ContactModel, ContactState, ModelSpec, Scales};

/// One steady state as `--json` writes it alone: the state, its dimensional values
/// where a velocity was given, the scales and the contact line.
#[derive(Debug, Serialize)]
struct SteadyJson<'a> {
    #[serde(flatten)]
    state: &'a ContactState,
    #[serde(skip_serializing_if = "Option::is_none")]
    velocity_m_per_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    steady_radius_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    friction_n: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    relaxation_time_s: Option<f64>,
    a0_m: f64,
    tau_s: f64,
    contour_theta_deg: Vec<f64>,
    contour_rho_bar: Vec<f64>,
    model: &'static str,
    note: &'static str,
    /// The cavitation columns (`--cavitation`), beside the state's.
    #[serde(flatten)]
    cavitation: Option<&'a CavitationReport>,
}

const PREFACTOR_NOTE: &str = "friction from the scaling law P28: its Pe0, radius and shape dependence is predicted, its prefactor is not";

/// Angles of the contact line in a one-state JSON report (every degree).
const CONTOUR_POINTS: usize = 181;

/// Run `poroslide steady`.
pub fn run(
    choice: ModelChoice,
    (pe0, velocity, points): (Option<PecletRange>, Option<f64>, usize),
    sweep: &SweepArgs,
) -> anyhow::Result<()> {
    let (setup, label, friction, cavitation, solver, output) = sweep_options(sweep)?;
    let spec = model_spec(choice, None, &setup, solver)?;
    let model = spec.build()?;
    let values = peclet_values(pe0, velocity, points, &setup)?;
    // on the film with --velocity or a friction law (each Pe0 is then a velocity)
    let dimensional = velocity.is_some() || friction.is_some();
    let mut context = report_context(&setup, dimensional, spec.clone(), friction.as_ref());
    context.velocity_m_per_s = velocity;
    if cavitation && friction.is_some() {
        anyhow::bail!(
            "--cavitation: not with the interfacial friction options (run the sweep without them for the tension)"
        );
    }
    if let Some(w) = values
        .iter()
        .copied()
        .reduce(f64::max)
        .and_then(|p| model.validity_warning(p))
    {
        warn(&w);
    }
    let (bar, tick) = progress(values.len());
    bar.set_message("steady sweep");
    let results = steady_sweep(model.as_ref(), &values, &tick, &crate::output::interrupt());
    bar.finish_and_clear();
    if results
        .iter()
        .any(|r| matches!(r, Err(poroslide::model::ModelError::Interrupted)))
    {
        let solved = results.iter().filter(|r| r.is_ok()).count();
        anyhow::bail!(
            "the steady sweep was interrupted ({solved} of {} points solved)",
            values.len()
        );
    }
    let mut states = Vec::with_capacity(results.len());
    for (r, p) in results.into_iter().zip(&values) {
        states.push(r.map_err(|e| anyhow::anyhow!("{} model at Pe0 = {p}: {e}", spec.name()))?);
    }
    if let Some(s) = states.iter().find(|s| s.disconnected_branch) {
        warn_disconnected(true, s.pe0, s.abar, s.zeta);
    }
    let scales = setup.scales();
    // the tension at the fastest state, where the paper saw cavitation
    if let Some(w) = states
        .iter()
        .max_by(|a, b| a.pe0.total_cmp(&b.pe0))
        .and_then(|s| cavitation_warning(model.as_ref(), s, Some(scales.pressure_scale_pa)))
    {
        warn(&w);
    }
    let reports = if cavitation {
        Some(tensions(model.as_ref(), &states, &scales, &spec)?)
    } else {
        None
    };
    if let Some(p) = &output.plot {
        command_plots::steady(p, output.dpi, &states)?;
    }
    if let Some(law) = &friction {
        let values = states
            .iter()
            .map(|s| {
                Ok(SteadyValues {
                    pe0: s.pe0,
                    abar: s.abar,
                    zeta: s.zeta,
                    friction_ratio: s.friction()?,
                    dissipation_integral: s.dissipation_integral,
                    area_ratio: s.area_ratio,
                    lift: s.lift,
                    elastic_load: s.elastic_load,
                })
            })
            .collect::<Result<Vec<_>, poroslide::ModelError>>()?;
        return super::friction::write_steady(&values, law, &setup, &context, output);
    }
    let mut out = open_output(output.out.as_deref())?;
    if let [s] = states.as_slice() {
        let cavitation = reports.as_ref().map(|r| &r[0]);
        if output.json {
            let (contour_theta_deg, contour_rho_bar) = s.contour(CONTOUR_POINTS);
            let on = velocity
                .map(|v| SteadyOnSetup::new(s, &setup, v))
                .transpose()?;
            let json = SteadyJson {
                state: s,
                velocity_m_per_s: on.map(|d| d.velocity_m_per_s),
                steady_radius_m: on.map(|d| d.steady_radius_m),
                friction_n: on.map(|d| d.friction_n),
                relaxation_time_s: on.map(|d| d.relaxation_time_s),
                a0_m: scales.a0_m,
                tau_s: scales.tau_s,
                contour_theta_deg,
                contour_rho_bar,
                model: spec.name(),
                note: PREFACTOR_NOTE,
                cavitation,
            };
            return write_json_result(&mut out, &context, &json);
        }
        let on = velocity.map(|v| (v, label.as_str(), setup.load_n()));
        describe(&mut *out, s, &spec, on, &scales)?;
        return match cavitation {
            Some(c) => describe_tension(&mut *out, c),
            None => Ok(()),
        };
    }
    if output.json {
        return match &reports {
            Some(r) => {
                write_json_with_context(&mut *out, &context, "states", &with_cavitation(&states, r))
            }
            None => write_json_with_context(&mut *out, &context, "states", &states),
        };
    }
    let comments = vec![
        format!(
            "poroslide steady: {} model (MODEL.md section {}), {} Pe0 values from {} to {}",
            spec.name(),
            model_section(&spec),
            states.len(),
            values[0],
            values[values.len() - 1]
        ),
        format!(
            "solver: {}; zeta = rear radius rho(pi) in units of a (the SI's zeta); {PREFACTOR_NOTE}",
            solver_settings(&spec)
        ),
    ];
    match &reports {
        Some(r) => {
            let mut comments = comments;
            comments.push(cavitation_comment(&scales));
            write_csv_side_by_side(&mut *out, &comments, &states, r)
        }
        None => write_csv(&mut *out, &comments, &states),
    }
}

/// The [`CavitationReport`] of each state, in MPa on the setup's pressure scale.
pub(super) fn tensions(
    model: &dyn ContactModel,
    states: &[ContactState],
    scales: &Scales,
    spec: &ModelSpec,
) -> anyhow::Result<Vec<CavitationReport>> {
    cavitation_reports(model, states, Some(scales.pressure_scale_pa))
        .into_iter()
        .zip(states)
        .map(|(r, s)| {
            r.map_err(|e| {
                anyhow::anyhow!(
                    "--cavitation: {} model at Pe0 = {}: {e}",
                    spec.name(),
                    s.pe0
                )
            })
        })
        .collect()
}

/// The CSV comment that explains the cavitation columns.
pub(super) fn cavitation_comment(scales: &Scales) -> String {
    format!(
        "cavitation columns (MODEL.md section 4): min_stress = the most tensile contact stress sigma_min, min_pressure = the lowest pore pressure p_min over the contact, in units of P = 2F/(pi a0^2) = {} (_bar) and in MPa, at (x_bar, y_bar) = (x/a, y/a), y >= 0; on_line = 1: no lower value inside the contact than on its line; the paper observed cavitation in every experiment above Pe ~ 10 (F = 200 mN)",
        si(scales.pressure_scale_pa, "Pa")
    )
}

/// The tension lines of the one-state text report.
fn describe_tension(out: &mut dyn Write, c: &CavitationReport) -> anyhow::Result<()> {
    let lines = [
        (
            "tension         σ_min",
            c.min_stress_bar,
            c.min_stress_mpa,
            c.min_stress_x_bar,
            c.min_stress_y_bar,
        ),
        (
            "pore pressure   p_min",
            c.min_pressure_bar,
            c.min_pressure_mpa,
            c.min_pressure_x_bar,
            c.min_pressure_y_bar,
        ),
    ];
    for (label, bar, mpa, x, y) in lines {
        let mpa = mpa.map_or(String::new(), |m| format!("{} MPa, ", significant(m, 4)));
        writeln!(
            out,
            "  {label} = {mpa}{} P at x/a = {}, y/a = {}",
            significant(bar, 5),
            significant(x, 5),
            significant(y, 5)
        )?;
    }
    Ok(())
}

/// The MODEL.md section of a model.
fn model_section(spec: &ModelSpec) -> &'static str {
    match spec {
        ModelSpec::Circular => "5",
        ModelSpec::Approximate { .. } => "6",
        ModelSpec::Si(_) => "7",
        ModelSpec::Free(_) => "10",
    }
}

/// The solver settings of a model, for a CSV comment.
fn solver_settings(spec: &ModelSpec) -> String {
    match spec {
        ModelSpec::Circular => "closed form (indentation law P29, friction P36)".into(),
        ModelSpec::Approximate {
            steady_abar: Some(a),
            ..
        } => format!("approximate law P34 relaxing to a_s/a0 = {a}"),
        ModelSpec::Approximate {
            steady_abar: None,
            si: c,
        }
        | ModelSpec::Si(c) => format!(
            "edge band {} a0 ({:?}), {} harmonics",
            c.edge.band, c.edge.scope, c.harmonics
        ),
        ModelSpec::Free(c) => format!(
            "edge band {} a0 ({:?}), line nodes {}, harmonics {}",
            c.edge.band, c.edge.scope, c.nodes, c.harmonics
        ),
    }
}

/// The one-state text report; `on` is the velocity, film label and load where the
/// state was asked for by velocity.
fn describe(
    out: &mut dyn Write,
    s: &ContactState,
    spec: &ModelSpec,
    on: Option<(f64, &str, f64)>,
    scales: &Scales,
) -> anyhow::Result<()> {
    let what = match spec {
        ModelSpec::Si(_) => "",
        ModelSpec::Free(_) => " (free contact line)",
        ModelSpec::Circular => " (circular model)",
        ModelSpec::Approximate { .. } => " (approximate law P34)",
    };
    let friction = s.friction()?;
    match on {
        Some((v, label, _)) => writeln!(
            out,
            "steady sliding{what} at v = {}/s on {label}: Pe0 = {}",
            si(v, "m"),
            significant(s.pe0, 4)
        )?,
        None => writeln!(
            out,
            "steady sliding{what} at Pe0 = {}",
            significant(s.pe0, 4)
        )?,
    }
    writeln!(
        out,
        "  steady radius   a_s = {} (a_s/a0 = {}, a0 = {})",
        si(s.abar * scales.a0_m, "m"),
        significant(s.abar, 6),
        si(scales.a0_m, "m")
    )?;
    if matches!(spec, ModelSpec::Free(_)) {
        writeln!(
            out,
            "  front a ρ̄(0) = {}   rear a ρ̄(π) = {}   (units of a0; rear/front = {})",
            significant(s.front_radius_bar, 6),
            significant(s.rear_radius_bar, 6),
            significant(s.zeta, 6)
        )?;
        writeln!(
            out,
            "  the line leaves the footprint at θ = {}°",
            significant(s.detachment_angle_deg, 5)
        )?;
    } else {
        writeln!(out, "  asymmetry       ζ = {}", significant(s.zeta, 6))?;
    }
    match on {
        Some((_, _, load)) => writeln!(
            out,
            "  friction        Ft = {} (Ft/F = {}; {PREFACTOR_NOTE})",
            si(friction * load, "N"),
            significant(friction, 4),
        )?,
        None => writeln!(
            out,
            "  friction        Ft/F = {}   ({PREFACTOR_NOTE})",
            significant(friction, 5)
        )?,
    }
    if let Some(i) = s.dissipation_integral {
        writeln!(
            out,
            "  dissipation     I = {}   A/A0 = {}",
            significant(i, 6),
            significant(s.area_ratio, 6)
        )?;
    }
    writeln!(
        out,
        "  lift            F_lift = {} x 2F/π, elastic load {} x 2F/π (sum π/2)",
        significant(s.lift, 6),
        significant(s.elastic_load, 6)
    )?;
    if on.is_some() {
        writeln!(
            out,
            "  relaxation time τ a_s²/a0² = {}",
            si(
                poroslide::physics::approximate::relaxation_time(scales.tau_s, s.abar),
                "s"
            )
        )?;
    }
    Ok(())
}
