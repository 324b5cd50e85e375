//! `poroslide compare-models`: the SI model (MODEL.md §7) and the free contact line
//! (§10) side by side over a Pe0 sweep of steady states.

use serde::Serialize;

use super::common::{progress, warn};
use crate::args::{OutputArgs, PecletRange, SolverArgs};
use crate::output::{open_output, write_csv, write_json};

#[derive(Debug, Serialize)]
struct Row {
    pe0: f64,
    si_abar: Option<f64>,
    si_zeta: Option<f64>,
    si_rear_radius_bar: Option<f64>,
    si_friction_ratio: Option<f64>,
    si_disconnected_branch: Option<bool>,
    free_abar: Option<f64>,
    free_rear_over_front: Option<f64>,
    free_rear_radius_bar: Option<f64>,
    free_friction_ratio: Option<f64>,
    free_detachment_angle_deg: Option<f64>,
    free_area_ratio: Option<f64>,
    si_area_ratio: Option<f64>,
}

/// Run `poroslide compare-models`.
pub fn run(
    pe0: PecletRange,
    points: usize,
    solver: &SolverArgs,
    output: &OutputArgs,
) -> anyhow::Result<()> {
    if output.plot.is_some() {
        anyhow::bail!("compare-models: --plot is not available yet (use the CSV)");
    }
    let si = solver.model()?;
    let free = solver.free_model()?;
    let values = pe0.values(points);
    let (bar, tick) = progress(values.len());
    bar.set_message("SI model and free line");
    let mut rows = Vec::with_capacity(values.len());
    let mut si_prev: Option<poroslide::SteadyState> = None;
    let mut free_prev: Option<poroslide::FreeState> = None;
    for &p in &values {
        let s = si.steady_from(p, si_prev.as_ref());
        if let Err(e) = &s {
            warn(&format!("SI model at Pe0 = {p}: {e}"));
        }
        let f = free.steady_from(p, free_prev.as_ref());
        if let Err(e) = &f {
            warn(&format!("free line at Pe0 = {p}: {e}"));
        }
        let s = s.ok();
        let f = f.ok();
        rows.push(Row {
            pe0: p,
            si_abar: s.as_ref().map(|s| s.abar),
            si_zeta: s.as_ref().map(|s| s.zeta),
            si_rear_radius_bar: s.as_ref().map(|s| s.abar * s.zeta),
            si_friction_ratio: s.as_ref().map(|s| s.friction_ratio),
            si_disconnected_branch: s.as_ref().map(|s| s.disconnected_branch),
            free_abar: f.as_ref().map(|f| f.abar),
            free_rear_over_front: f.as_ref().map(|f| f.rear_rho()),
            free_rear_radius_bar: f.as_ref().map(|f| f.rear_radius_bar),
            free_friction_ratio: f.as_ref().map(|f| f.friction_ratio),
            free_detachment_angle_deg: f.as_ref().map(|f| f.detachment_angle.to_degrees()),
            free_area_ratio: f.as_ref().map(|f| f.area_ratio),
            si_area_ratio: s.as_ref().map(|s| s.area_ratio),
        });
        if s.is_some() {
            si_prev = s;
        }
        if f.is_some() {
            free_prev = f;
        }
        tick();
    }
    bar.finish_and_clear();
    let mut out = open_output(output.out.as_deref())?;
    if output.json {
        return write_json(&mut out, &rows);
    }
    let comments = vec![
        format!(
            "poroslide compare-models: steady states of the SI model (MODEL.md section 7) and the free contact line (section 10), {} Pe0 values from {} to {}",
            rows.len(),
            values[0],
            values[values.len() - 1]
        ),
        format!(
            "edge band {} a0 ({:?}); SI harmonics {}; free line nodes {}, harmonics {}; radii in units of a0; empty cells: no solution (see stderr)",
            solver.edge_band, solver.edge_scope, solver.harmonics, solver.line_nodes, solver.line_harmonics
        ),
    ];
    write_csv(&mut *out, &comments, &rows)
}
