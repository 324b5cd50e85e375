//! The SI model (MODEL.md §7) and the free contact line (§10) side by side: the
//! panels of `poroslide compare-models --plot` and the `models` figure of
//! `poroslide figures`.
//!
//! Only drawing lives here; the states come from the library.

use std::f64::consts::PI;

use poroslide::{
    free::FreeModel, model::ContactState, numerical::NumericalModel, series::contact_radius,
};

use crate::plot::{ramp, Figure, Legend, Mark, Panel, PanelKind, Series, PALETTE};
use crate::{Made, Quality};

/// The steady states of both models at one Pe0 (`None`: no solution there).
#[derive(Debug, Clone)]
pub struct ModelPair {
    pub pe0: f64,
    pub si: Option<ContactState>,
    pub free: Option<ContactState>,
}

/// Steady states of both models along `pe0` (ascending), each model warm-started
/// from its own previous solution; a failure leaves a gap and is returned as a
/// message (`"SI model at Pe0 = …: …"`) so that callers can warn.
pub fn sweep_both(
    si: &NumericalModel,
    free: &FreeModel,
    pe0: &[f64],
    tick: &dyn Fn(),
) -> (Vec<ModelPair>, Vec<String>) {
    let mut pairs = Vec::with_capacity(pe0.len());
    let mut failures = Vec::new();
    let mut si_prev: Option<ContactState> = None;
    let mut free_prev: Option<ContactState> = None;
    for &p in pe0 {
        let s = si
            .steady_from(p, si_prev.as_ref())
            .map_err(|e| failures.push(format!("SI model at Pe0 = {p}: {e}")))
            .ok();
        let f = free
            .steady_from(p, free_prev.as_ref())
            .map_err(|e| failures.push(format!("free line at Pe0 = {p}: {e}")))
            .ok();
        if s.is_some() {
            si_prev.clone_from(&s);
        }
        if f.is_some() {
            free_prev.clone_from(&f);
        }
        pairs.push(ModelPair {
            pe0: p,
            si: s,
            free: f,
        });
        tick();
    }
    (pairs, failures)
}

/// Contiguous runs of defined values, so that a gap (no solution) is not bridged by
/// a straight line.
fn runs(x: &[f64], y: &[Option<f64>]) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut out: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
    let mut open = false;
    for (&x, y) in x.iter().zip(y) {
        match y {
            Some(y) if y.is_finite() => {
                if !open {
                    out.push((Vec::new(), Vec::new()));
                    open = true;
                }
                let last = out.last_mut().expect("a run was just opened");
                last.0.push(x);
                last.1.push(*y);
            }
            _ => open = false,
        }
    }
    out
}

/// Adds one model's curve to `panel`: solid for the free line, dashed for the SI
/// model, the legend entry on the first run only; SI points on its disconnected
/// branch (MODEL.md §7) are drawn as open circles.
fn add_curve(panel: &mut Panel, x: &[f64], y: &[Option<f64>], free: bool, label: &str) {
    let (color, mark) = if free {
        (PALETTE[0], Mark::Line)
    } else {
        (PALETTE[1], Mark::Dashed)
    };
    for (k, (x, y)) in runs(x, y).into_iter().enumerate() {
        let s = Series::line(x, y, color).mark(mark);
        panel.series.push(if k == 0 { s.label(label) } else { s });
    }
}

/// Three panels over Pe0: steady radius, friction and rear radius of both models.
pub fn comparison_panels(pairs: &[ModelPair]) -> Vec<PanelKind> {
    let x: Vec<f64> = pairs.iter().map(|p| p.pe0).collect();
    let si = |f: &dyn Fn(&ContactState) -> Option<f64>| -> Vec<Option<f64>> {
        pairs
            .iter()
            .map(|p| p.si.as_ref().filter(|s| !s.disconnected_branch).and_then(f))
            .collect()
    };
    let fr = |f: &dyn Fn(&ContactState) -> Option<f64>| -> Vec<Option<f64>> {
        pairs.iter().map(|p| p.free.as_ref().and_then(f)).collect()
    };
    let disconnected: Vec<&ContactState> = pairs
        .iter()
        .filter_map(|p| p.si.as_ref().filter(|s| s.disconnected_branch))
        .collect();
    let panel = |title: &str, y_label: &str, legend: Legend| {
        Panel::new("Pe0 = τ v / a0", y_label)
            .title(title)
            .legend(legend)
    };
    let mut abar = panel("(a) steady radius", "a_s / a0", Legend::LowerLeft);
    add_curve(
        &mut abar,
        &x,
        &fr(&|s| Some(s.abar)),
        true,
        "free line (§10)",
    );
    add_curve(
        &mut abar,
        &x,
        &si(&|s| Some(s.abar)),
        false,
        "SI shape (§7)",
    );
    let mut friction = panel("(b) steady friction", "Ft / F", Legend::LowerRight);
    add_curve(
        &mut friction,
        &x,
        &fr(&|s| s.friction_ratio),
        true,
        "free line",
    );
    add_curve(
        &mut friction,
        &x,
        &si(&|s| s.friction_ratio),
        false,
        "SI shape",
    );
    let mut rear = panel(
        "(c) rear radius on the sliding axis",
        "a_rear / a0",
        Legend::LowerLeft,
    );
    add_curve(
        &mut rear,
        &x,
        &fr(&|s| Some(s.rear_radius_bar)),
        true,
        "free line, ā ρ̄(π)",
    );
    add_curve(
        &mut rear,
        &x,
        &si(&|s| Some(s.abar * s.zeta)),
        false,
        "SI shape, ā ζ",
    );
    if !disconnected.is_empty() {
        let xs: Vec<f64> = disconnected.iter().map(|s| s.pe0).collect();
        let point = |y: Vec<f64>| Series::points(xs.clone(), y, PALETTE[1], Mark::OpenCircle);
        abar.series.push(
            point(disconnected.iter().map(|s| s.abar).collect()).label("SI, disconnected branch"),
        );
        let (xf, yf) = disconnected
            .iter()
            .filter_map(|s| Some((s.pe0, s.friction_ratio?)))
            .unzip();
        friction
            .series
            .push(Series::points(xf, yf, PALETTE[1], Mark::OpenCircle));
        rear.series.push(point(
            disconnected.iter().map(|s| s.abar * s.zeta).collect(),
        ));
    }
    vec![abar.into(), friction.into(), rear.into()]
}

/// Both contact lines at the given states, in units of `a0`, sliding towards +x:
/// solid the free line, dashed the SI shape (circular front, elliptical rear).
pub fn contour_panel(pairs: &[&ModelPair]) -> Panel {
    let mut panel = Panel::new("x / a0  (sliding towards +x)", "y / a0")
        .title("(d) contact lines")
        .legend(Legend::MiddleRight);
    let n = 361;
    let angles: Vec<f64> = (0..n)
        .map(|k| -PI + 2.0 * PI * k as f64 / (n - 1) as f64)
        .collect();
    let xy = |radius: &dyn Fn(f64) -> f64| -> (Vec<f64>, Vec<f64>) {
        angles
            .iter()
            .map(|&t| (radius(t) * t.cos(), radius(t) * t.sin()))
            .unzip()
    };
    for (i, p) in pairs.iter().enumerate() {
        let color = ramp(i, pairs.len());
        if let Some(f) = &p.free {
            let (x, y) = xy(&|t| f.abar * f.rho(t.abs()));
            panel
                .series
                .push(Series::line(x, y, color).label(format!("Pe0 = {}", p.pe0)));
        }
        if let Some(s) = &p.si {
            let (x, y) = xy(&|t| s.abar * contact_radius(s.zeta, t));
            panel
                .series
                .push(Series::line(x, y, color).mark(Mark::Dashed).size(1));
        }
    }
    panel
        .series
        .push(Series::line(vec![], vec![], PALETTE[7]).label("free line (solid)"));
    panel.series.push(
        Series::line(vec![], vec![], PALETTE[7])
            .mark(Mark::Dashed)
            .size(1)
            .label("SI shape (dashed)"),
    );
    // equal scales on both axes for the figure's panel size (a plotting area of
    // ≈ 528 × 448 px), with room on the right for the legend
    panel.x_range = Some((-1.1, 1.9));
    panel.y_range = Some((-1.27, 1.27));
    panel
}

/// The Pe0 values at which the `models` figure draws both contact lines.
pub const CONTOUR_PE0: [f64; 4] = [3.0, 6.0, 10.0, 20.0];

/// `poroslide figures`: the `models` figure.
pub fn models_figure(q: Quality, si: &NumericalModel, free: &FreeModel) -> anyhow::Result<Made> {
    // The free line's validated range, 0 < Pe0 ≤ 25.
    let n = if q.quick { 8 } else { 75 };
    let (lo, hi) = (0.25, 25.0);
    let mut pe: Vec<f64> = (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .chain(CONTOUR_PE0)
        .collect();
    pe.sort_by(f64::total_cmp);
    pe.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let (pairs, failures) = sweep_both(si, free, &pe, &|| {});
    let at: Vec<&ModelPair> = CONTOUR_PE0
        .iter()
        .filter_map(|&c| pairs.iter().find(|p| (p.pe0 - c).abs() < 1e-12))
        .collect();
    let mut panels = comparison_panels(&pairs);
    panels.push(contour_panel(&at).into());
    let mut fig = Figure::new(panels, 2);
    fig.panel_size = (640, 560);
    let gaps = if failures.is_empty() {
        "Both models have a solution at every Pe0 shown.".to_string()
    } else {
        format!(
            "Gaps: no solution found at {} of the {} values of Pe0 ({}).",
            failures.len(),
            pe.len(),
            failures
                .iter()
                .map(|f| f.split(':').next().unwrap_or(f))
                .collect::<Vec<_>>()
                .join("; ")
        )
    };
    Ok(Made {
        name: "models",
        title: "The SI contact shape and the free contact line side by side",
        caption: format!(
            "Steady sliding from the SI model (MODEL.md §7: circular front, half-elliptical rear, dashed) and the free contact line (§10: the admissible line of largest area inside the footprint, solid), {} values of Pe0 from {lo} to {hi}, default criterion (band 0.01 a0 on the whole contour): \
             (a) steady radius a_s/a0; (b) friction Ft/F (scaling law P28 over the actual contact, prefactor as is); (c) rear radius on the sliding axis (ā ζ for the SI shape, ā ρ̄(π) for the free line); (d) the contact lines at Pe0 = {}, in units of a0 (colour, dark to light). Both models coincide with the circle for Pe0 ≤ 1 and part from Pe0 ≈ 3. {gaps}",
            pe.len(),
            CONTOUR_PE0.map(|p| p.to_string()).join(", "),
        ),
        figure: fig,
    })
}
