//! `poroslide compare-models`: the SI model (MODEL.md §7) and the free contact line
//! (§10) side by side over a Pe0 sweep of steady states.

use serde::Serialize;

use super::common::{progress, warn};
use crate::args::{OutputArgs, PecletRange, SolverArgs};
use crate::compare_figure::{comparison_panels, sweep_both};
use crate::output::{open_output, write_csv, write_json};
use crate::plot::{self, Figure};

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
    let si = solver.model()?;
    // the solver options' own check of the free line's nodes, harmonics and band
    solver.spec(crate::args::ModelChoice::Free, None)?;
    let free = poroslide::free::FreeModel::new(solver.free_config())?;
    let values = pe0.values(points);
    let (bar, tick) = progress(values.len());
    bar.set_message("SI model and free line");
    let (pairs, failures) = sweep_both(&si, &free, &values, &tick);
    bar.finish_and_clear();
    for f in &failures {
        warn(f);
    }
    let rows: Vec<Row> = pairs
        .iter()
        .map(|p| {
            let (s, f) = (p.si.as_ref(), p.free.as_ref());
            Row {
                pe0: p.pe0,
                si_abar: s.map(|s| s.abar),
                si_zeta: s.map(|s| s.zeta),
                si_rear_radius_bar: s.map(|s| s.abar * s.zeta),
                si_friction_ratio: s.and_then(|s| s.friction_ratio),
                si_disconnected_branch: s.map(|s| s.disconnected_branch),
                free_abar: f.map(|f| f.abar),
                free_rear_over_front: f.map(|f| f.zeta),
                free_rear_radius_bar: f.map(|f| f.rear_radius_bar),
                free_friction_ratio: f.and_then(|f| f.friction_ratio),
                free_detachment_angle_deg: f.map(|f| f.detachment_angle_deg),
                free_area_ratio: f.map(|f| f.area_ratio),
                si_area_ratio: s.map(|s| s.area_ratio),
            }
        })
        .collect();
    if let Some(path) = &output.plot {
        let mut figure = Figure::new(comparison_panels(&pairs), 3);
        figure.panel_size = (560, 480);
        plot::save(&figure, path, output.dpi)?;
    }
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
