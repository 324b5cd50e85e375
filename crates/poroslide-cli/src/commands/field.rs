//! `poroslide field`: pore pressure, contact stress and elastic stress along the
//! sliding axis or on a 2-D grid, for a steady, transient or given state of any
//! model that has a field (MODEL.md sections 4, 7, 10).

use anyhow::bail;
use serde::Serialize;

use super::common::{peclet_values, report_context, warn_disconnected, write_json_result};
use crate::args::{ModelChoice, OutputArgs, PecletRange, SetupArgs, SolverArgs};
use crate::command_plots;
use crate::output::{open_output, si, significant, write_csv};
use poroslide::model::{ContactField, FieldGrid, FieldProfile};
use poroslide::{ContactState, ModelSpec};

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

/// Run `poroslide field`.
#[allow(clippy::too_many_arguments)]
pub fn run(
    model_choice: ModelChoice,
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
    // the fields are reduced; the film enters only through --velocity
    let spec = super::common::model_spec(model_choice, None, &setup, solver)?;
    let mut context = report_context(&setup, velocity.is_some(), spec.clone(), None);
    context.velocity_m_per_s = velocity;
    if let Some(a) = state.0 {
        if !(a > 0.0 && a <= 10.0) {
            bail!("--abar: the reduced radius a/a0 must be in (0, 10], got {a}");
        }
    }
    let (field, headline) = solve_field(&spec, pe0, state, solver)?;
    let scales = setup.scales();
    let comments = vec![
        headline,
        format!(
            "reduced: x_bar = x/a, p_bar = p/P, sigma_bar = sigma/P with P = 2F/(pi a0^2) = {}; a = {}",
            si(scales.pressure_scale_pa, "Pa"),
            si(field.abar * scales.a0_m, "m")
        ),
    ];
    let mut out = open_output(output.out.as_deref())?;
    match grid {
        None => {
            let f = field.axis(points);
            if let Some(p) = &output.plot {
                let title = format!(
                    "Pe0 = {}, a/a0 = {}, ζ = {}",
                    significant(pe0, 4),
                    significant(f.state.abar, 4),
                    significant(f.state.zeta, 4)
                );
                command_plots::field_axis(
                    p,
                    output.dpi,
                    &f.x,
                    &f.values.pressure,
                    &f.values.stress,
                    &f.values.elastic,
                    &title,
                )?;
            }
            if output.json {
                return write_json_result(&mut out, &context, &f);
            }
            write_csv(&mut *out, &comments, &axis_rows(&f))
        }
        Some((nx, ny)) => {
            let g = field.grid(nx, ny);
            if let Some(p) = &output.plot {
                let mask = |v: &[f64]| -> Vec<f64> {
                    v.iter()
                        .zip(&g.inside)
                        .map(|(v, i)| if *i { *v } else { f64::NAN })
                        .collect()
                };
                command_plots::field_grid(
                    p,
                    output.dpi,
                    &g.x,
                    &g.y,
                    mask(&g.values.pressure),
                    mask(&g.values.stress),
                )?;
            }
            if output.json {
                return write_json_result(&mut out, &context, &g);
            }
            write_csv(&mut *out, &comments, &grid_rows(&g))
        }
    }
}

/// The field of the state asked for — steady (no `--abar`), transient at `--abar`,
/// or given (`--abar`, `--abar-dot`, `--zeta`: a shape of the SI's family) — and the
/// CSV's first comment line, which names it.
fn solve_field(
    spec: &ModelSpec,
    pe0: f64,
    state: (Option<f64>, Option<f64>, Option<f64>),
    solver: &SolverArgs,
) -> anyhow::Result<(ContactField, String)> {
    let (abar, abar_dot, zeta) = match state {
        (Some(a), Some(d), Some(z)) => (a, d, z),
        (abar, _, _) => {
            let model = spec.build()?;
            let (s, what) = match abar {
                None => (model.steady(pe0)?, "steady state".to_string()),
                Some(a) => {
                    let r = model.rate(a, pe0)?;
                    let what = format!(
                        "transient state, da/dt = {} a0/τ",
                        significant(r.abar_dot, 5)
                    );
                    (r, what)
                }
            };
            warn_disconnected(s.disconnected_branch, pe0, s.abar, s.zeta);
            let field = model
                .field(&s)
                .map_err(|e| anyhow::anyhow!("field: --model {}: {e}", spec.name()))?;
            return Ok((field, headline(spec, &s, &what)));
        }
    };
    if !matches!(spec, ModelSpec::Si(_)) {
        bail!(
            "field --model {}: a given state (--abar-dot, --zeta) is a shape of the SI's family; use --model numerical, or give --abar only",
            spec.name()
        );
    }
    if !(zeta > 0.0 && zeta <= 1.0) {
        bail!("--zeta: the shape ratio must be in (0, 1], got {zeta}");
    }
    let field = solver.model()?.field_of(abar, abar_dot, pe0, zeta)?;
    let line = format!(
        "poroslide field: Pe0 = {}, given state (no force balance or edge criterion imposed): a/a0 = {}, zeta = {} (MODEL.md section 7)",
        significant(pe0, 4),
        significant(abar, 6),
        significant(zeta, 6)
    );
    Ok((field, line))
}

/// The first comment line of a solved state's field: the state and its line.
fn headline(spec: &ModelSpec, s: &ContactState, what: &str) -> String {
    match spec {
        ModelSpec::Free(_) => format!(
            "poroslide field --model free: Pe0 = {}, {what}: a/a0 = {}, front rho(0) = {}, rear rho(pi) = {}, leaves the footprint at {} deg (MODEL.md section 10)",
            significant(s.pe0, 4),
            significant(s.abar, 6),
            significant(s.rho(0.0), 6),
            significant(s.zeta, 6),
            significant(s.detachment_angle_deg, 5)
        ),
        ModelSpec::Circular => format!(
            "poroslide field --model circular: Pe0 = {}, {what}: a/a0 = {}, a circle (MODEL.md section 5)",
            significant(s.pe0, 4),
            significant(s.abar, 6)
        ),
        _ => format!(
            "poroslide field: Pe0 = {}, {what}: a/a0 = {}, zeta = {} (MODEL.md section 7)",
            significant(s.pe0, 4),
            significant(s.abar, 6),
            significant(s.zeta, 6)
        ),
    }
}

fn axis_rows(f: &FieldProfile) -> Vec<AxisRow> {
    (0..f.x.len())
        .map(|i| AxisRow {
            x_bar: f.x[i],
            p_bar: f.values.pressure[i],
            sigma_bar: f.values.stress[i],
            elastic_bar: f.values.elastic[i],
        })
        .collect()
}

fn grid_rows(g: &FieldGrid) -> Vec<GridRow> {
    let mut rows = Vec::with_capacity(g.inside.len());
    for (j, &y) in g.y.iter().enumerate() {
        for (i, &x) in g.x.iter().enumerate() {
            let k = j * g.x.len() + i;
            rows.push(GridRow {
                x_bar: x,
                y_bar: y,
                inside: g.inside[k],
                p_bar: g.values.pressure[k],
                sigma_bar: g.values.stress[k],
                elastic_bar: g.values.elastic[k],
            });
        }
    }
    rows
}
