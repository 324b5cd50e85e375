//! `poroslide field`: pore pressure, contact stress and elastic stress along the
//! sliding axis or on a 2-D grid, for a steady, transient or given state
//! (MODEL.md section 7).

use anyhow::bail;
use serde::Serialize;

use super::common::{peclet_values, report_context, warn_disconnected, WithContext};
use crate::args::{ModelChoice, OutputArgs, PecletRange, SetupArgs, SolverArgs};
use crate::command_plots;
use crate::output::{open_output, si, significant, write_csv, write_json};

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
    let mut context = report_context(&setup, velocity.is_some(), spec, None);
    context.velocity_m_per_s = velocity;
    match model_choice {
        ModelChoice::Auto | ModelChoice::Numerical => {}
        ModelChoice::Free => {
            return run_free(pe0, state, points, grid, (&setup, &context), solver, output)
        }
        other => bail!(
            "field: --model {} has no contact fields; use numerical or free",
            format!("{other:?}").to_lowercase()
        ),
    }
    let model = solver.model()?;
    if let Some(a) = state.0 {
        if !(a > 0.0 && a <= 10.0) {
            bail!("--abar: the reduced radius a/a0 must be in (0, 10], got {a}");
        }
    }
    let (abar, abar_dot, zeta, what) = match state {
        (None, _, _) => {
            let s = model.steady(pe0)?;
            warn_disconnected(s.disconnected_branch, pe0, s.abar, s.zeta);
            (s.abar, 0.0, s.zeta, "steady state".to_string())
        }
        (Some(a), None, _) => {
            let r = model.rate(a, pe0)?;
            warn_disconnected(r.disconnected_branch, pe0, a, r.zeta);
            (
                a,
                r.abar_dot,
                r.zeta,
                format!(
                    "transient state, da/dt = {} a0/τ",
                    significant(r.abar_dot, 5)
                ),
            )
        }
        (Some(a), Some(d), Some(z)) => {
            if !(z > 0.0 && z <= 1.0) {
                bail!("--zeta: the shape ratio must be in (0, 1], got {z}");
            }
            (
                a,
                d,
                z,
                "given state (no force balance or edge criterion imposed)".to_string(),
            )
        }
        (Some(_), Some(_), None) => bail!("--abar-dot needs --zeta"),
    };
    let scales = setup.scales();
    let comments = vec![
        format!(
            "poroslide field: Pe0 = {}, {what}: a/a0 = {}, zeta = {} (MODEL.md section 7)",
            significant(pe0, 4),
            significant(abar, 6),
            significant(zeta, 6)
        ),
        format!(
            "reduced: x_bar = x/a, p_bar = p/P, sigma_bar = sigma/P with P = 2F/(pi a0^2) = {}; a = {}",
            si(scales.pressure_scale_pa, "Pa"),
            si(abar * scales.a0_m, "m")
        ),
    ];
    let mut out = open_output(output.out.as_deref())?;
    match grid {
        None => {
            let f = model.field_axis(abar, abar_dot, pe0, zeta, points)?;
            if let Some(p) = &output.plot {
                let title = format!(
                    "Pe0 = {}, a/a0 = {}, ζ = {}",
                    significant(pe0, 4),
                    significant(abar, 4),
                    significant(zeta, 4)
                );
                command_plots::field_axis(
                    p,
                    output.dpi,
                    &f.x,
                    &f.pressure,
                    &f.stress,
                    &f.elastic,
                    &title,
                )?;
            }
            if output.json {
                return write_json(
                    &mut out,
                    &WithContext {
                        context: &context,
                        result: &f,
                    },
                );
            }
            let rows: Vec<AxisRow> = (0..f.x.len())
                .map(|i| AxisRow {
                    x_bar: f.x[i],
                    p_bar: f.pressure[i],
                    sigma_bar: f.stress[i],
                    elastic_bar: f.elastic[i],
                })
                .collect();
            write_csv(&mut *out, &comments, &rows)
        }
        Some((nx, ny)) => {
            let g = model.field_grid(abar, abar_dot, pe0, zeta, nx, ny)?;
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
                    mask(&g.pressure),
                    mask(&g.stress),
                )?;
            }
            if output.json {
                return write_json(
                    &mut out,
                    &WithContext {
                        context: &context,
                        result: &g,
                    },
                );
            }
            let mut rows = Vec::with_capacity(g.inside.len());
            for (j, &y) in g.y.iter().enumerate() {
                for (i, &x) in g.x.iter().enumerate() {
                    let k = j * g.x.len() + i;
                    rows.push(GridRow {
                        x_bar: x,
                        y_bar: y,
                        inside: g.inside[k],
                        p_bar: g.pressure[k],
                        sigma_bar: g.stress[k],
                        elastic_bar: g.elastic[k],
                    });
                }
            }
            write_csv(&mut *out, &comments, &rows)
        }
    }
}

/// `poroslide field --model free`: the fields of the free-line model's contact
/// (MODEL.md §10), steady or at a given `--abar` (rate and line from the model).
fn run_free(
    pe0: f64,
    state: (Option<f64>, Option<f64>, Option<f64>),
    points: usize,
    grid: Option<(usize, usize)>,
    (setup, context): (&poroslide::ContactSetup, &poroslide::ReportContext),
    solver: &SolverArgs,
    output: &OutputArgs,
) -> anyhow::Result<()> {
    if output.plot.is_some() {
        bail!("field --model free: --plot is not available yet (use the CSV)");
    }
    let model = poroslide::free::FreeModel::new(solver.free_config())?;
    let (s, what) = match state {
        (None, _, _) => (model.steady(pe0)?, "steady state".to_string()),
        (Some(a), None, None) => {
            if !(a > 0.0 && a <= 10.0) {
                bail!("--abar: the reduced radius a/a0 must be in (0, 10], got {a}");
            }
            let r = model.rate(a, pe0)?;
            let w = format!(
                "transient state, da/dt = {} a0/τ",
                significant(r.abar_dot, 5)
            );
            (r, w)
        }
        _ => bail!("field --model free: a given state (--abar-dot, --zeta) has no meaning for a free line; give --abar only"),
    };
    let scales = setup.scales();
    let comments = vec![
        format!(
            "poroslide field --model free: Pe0 = {}, {what}: a/a0 = {}, front rho(0) = {}, rear rho(pi) = {}, leaves the footprint at {} deg (MODEL.md section 10)",
            significant(pe0, 4),
            significant(s.abar, 6),
            significant(s.line.radius(0.0), 6),
            significant(s.rear_rho(), 6),
            significant(s.detachment_angle.to_degrees(), 5)
        ),
        format!(
            "reduced: x_bar = x/a, p_bar = p/P, sigma_bar = sigma/P with P = 2F/(pi a0^2) = {}; a = {}",
            si(scales.pressure_scale_pa, "Pa"),
            si(s.abar * scales.a0_m, "m")
        ),
    ];
    let mut out = open_output(output.out.as_deref())?;
    let x_min = (0..=720)
        .map(|i| {
            let t = std::f64::consts::PI * i as f64 / 720.0;
            s.line.radius(t) * t.cos()
        })
        .fold(f64::INFINITY, f64::min);
    match grid {
        None => {
            let (lo, hi) = (-s.rear_rho(), s.line.radius(0.0));
            let n = points.max(2);
            let mut f = poroslide::numerical::FieldProfile {
                abar: s.abar,
                abar_dot: s.abar_dot,
                pe0,
                zeta: s.rear_rho(),
                x: Vec::with_capacity(n),
                pressure: Vec::with_capacity(n),
                stress: Vec::with_capacity(n),
                elastic: Vec::with_capacity(n),
            };
            for i in 0..n {
                let x = lo + (hi - lo) * i as f64 / (n - 1) as f64;
                let (r, t) = (x.abs(), if x < 0.0 { std::f64::consts::PI } else { 0.0 });
                let (p, sig, el) = s.fields_at(r, t);
                f.x.push(x);
                f.pressure.push(p);
                f.stress.push(sig);
                f.elastic.push(el);
            }
            if output.json {
                return write_json(
                    &mut out,
                    &WithContext {
                        context,
                        result: &f,
                    },
                );
            }
            let rows: Vec<AxisRow> = (0..f.x.len())
                .map(|i| AxisRow {
                    x_bar: f.x[i],
                    p_bar: f.pressure[i],
                    sigma_bar: f.stress[i],
                    elastic_bar: f.elastic[i],
                })
                .collect();
            write_csv(&mut *out, &comments, &rows)
        }
        Some((nx, ny)) => {
            let xs: Vec<f64> = (0..nx)
                .map(|i| x_min + (1.0 - x_min) * i as f64 / (nx - 1).max(1) as f64)
                .collect();
            let ys: Vec<f64> = (0..ny)
                .map(|j| -1.0 + 2.0 * j as f64 / (ny - 1).max(1) as f64)
                .collect();
            let mut g = poroslide::numerical::FieldGrid {
                abar: s.abar,
                abar_dot: s.abar_dot,
                pe0,
                zeta: s.rear_rho(),
                x: xs.clone(),
                y: ys.clone(),
                inside: Vec::with_capacity(nx * ny),
                pressure: Vec::with_capacity(nx * ny),
                stress: Vec::with_capacity(nx * ny),
                elastic: Vec::with_capacity(nx * ny),
            };
            let mut rows = Vec::with_capacity(nx * ny);
            for &y in &ys {
                for &x in &xs {
                    let (r, t) = (x.hypot(y), y.atan2(x));
                    let inside = r <= s.line.radius(t);
                    let (p, sig, el) = s.fields_at(r, t);
                    g.inside.push(inside);
                    g.pressure.push(p);
                    g.stress.push(sig);
                    g.elastic.push(el);
                    rows.push(GridRow {
                        x_bar: x,
                        y_bar: y,
                        inside,
                        p_bar: p,
                        sigma_bar: sig,
                        elastic_bar: el,
                    });
                }
            }
            if output.json {
                return write_json(
                    &mut out,
                    &WithContext {
                        context,
                        result: &g,
                    },
                );
            }
            write_csv(&mut *out, &comments, &rows)
        }
    }
}
