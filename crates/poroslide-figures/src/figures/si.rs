//! The figures of the paper's supplementary information (MODEL.md §7): the stress
//! along the sliding axis and its edge (SI Fig. 1), the shape and friction against
//! Pe0 (SI Fig. 2), transients from both sides of the steady radius (SI Fig. 3) and
//! the elastic load during transients (SI Fig. 4).

use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;

use poroslide::{dynamics::transient::IntegratorConfig, numerical::NumericalModel};

use super::{pdma, Made, Quality};
use crate::plot::{Figure, Legend, Mark, Panel, Series, PALETTE};

/// SI Fig. 1: p̄, σ̄ and the elastic stress along the sliding axis, edge inset.
pub(super) fn si_fig1(q: Quality, model: &NumericalModel) -> anyhow::Result<Made> {
    let pe0 = 6.0;
    let st = model.steady(pe0)?;
    let f = model
        .field_of(st.abar, 0.0, pe0, st.zeta)?
        .axis(q.n(801, 201));
    let series = |lo: f64| {
        let keep: Vec<usize> = (0..f.x.len()).filter(|&i| f.x[i] >= lo).collect();
        let pick = |v: &Vec<f64>| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let x = pick(&f.x);
        vec![
            Series::line(x.clone(), pick(&f.values.pressure), PALETTE[0])
                .label("pore pressure p/P"),
            Series::line(x.clone(), pick(&f.values.stress), PALETTE[1]).label("contact stress σ/P"),
            Series::line(x, pick(&f.values.elastic), PALETTE[2])
                .label("elastic stress (a/a0)²(1 − r²/a²)"),
        ]
    };
    let mut main = Panel::new("x / a  (y = 0; sliding towards +x)", "stress / P")
        .title(format!(
            "Pe0 = {pe0}, steady state: a_s/a0 = {:.3}, ζ = {:.3}",
            st.abar, st.zeta
        ))
        .legend(Legend::LowerLeft);
    main.series = series(f64::NEG_INFINITY);
    // Room below the curves for the legend and the inset, so neither hides data.
    let (y_min, y_max) = main
        .series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let span = y_max - y_min;
    main.y_range = Some((y_min - 0.85 * span, y_max + 0.05 * span));
    let band = model.config().edge.depth(st.abar);
    let mut inset = Panel::new("x / a", "");
    let lo = 1.0 - 4.0 * band;
    inset.series = series(lo);
    let y_hi = inset
        .series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .fold(0.0f64, f64::max);
    let y_lo = inset
        .series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .fold(0.0f64, f64::min);
    inset.series.push(
        Series::line(vec![1.0 - band, 1.0 - band], vec![y_lo, y_hi], PALETTE[7])
            .mark(Mark::Dotted)
            .size(1),
    );
    inset.legend = Legend::None;
    inset.title = Some(format!(
        "leading edge; dotted: edge band, x/a = 1 − {band:.4}"
    ));
    main.inset = Some((Box::new(inset), [0.52, 0.6, 0.46, 0.38]));
    let mut fig = Figure::single(main);
    fig.panel_size = (900, 640);
    Ok(Made {
        name: "si-fig1",
        title: "SI Fig. 1: pore pressure, contact stress and elastic stress on the sliding axis",
        caption: format!(
            "Reduced pore pressure p̄ = p/P, contact stress σ̄ and elastic stress ā²(1 − r̄²) along the sliding axis (y = 0) of the steady contact at Pe0 = {pe0} (a_s/a0 = {:.4}, ζ = {:.4}); P = 2F/(π a0²). \
             Inset: the leading edge, where σ̄ must stay ≥ 0 over the band w̄ = {} a0 (dotted line, x/a = 1 − w̄/ā). Model: numerical, default criterion (whole contour).",
            st.abar,
            st.zeta,
            model.config().edge.band
        ),
        figure: fig,
    })
}

/// SI Fig. 2: ā_s and ζ against Pe0; Ft/F against Pe0.
pub(super) fn si_fig2(q: Quality, model: &NumericalModel) -> anyhow::Result<Made> {
    let n = q.n(150, 30);
    let pe: Vec<f64> = (0..n)
        .map(|k| 0.1 + 14.9 * k as f64 / (n - 1) as f64)
        .collect();
    let states: Vec<_> =
        poroslide::steady_sweep(model, &pe, &|| {}, &poroslide::Interrupt::default())
            .into_iter()
            .collect::<Result<_, _>>()?;
    let x: Vec<f64> = states.iter().map(|s| s.pe0).collect();
    let shape = Panel::new("Pe0 = τ v / a0", "a_s / a0,  ζ")
        .title("(a) steady contact shape")
        .legend(Legend::LowerLeft)
        .with(
            Series::line(
                x.clone(),
                states.iter().map(|s| s.abar).collect(),
                PALETTE[0],
            )
            .label("a_s / a0"),
        )
        .with(
            Series::line(
                x.clone(),
                states.iter().map(|s| s.zeta).collect(),
                PALETTE[1],
            )
            .label("ζ (rear semi-axis / a)"),
        );
    let (imax, fmax) = states
        .iter()
        .enumerate()
        .map(|(i, s)| (i, s.friction_ratio.unwrap_or_default()))
        .fold((0, 0.0), |b, c| if c.1 > b.1 { c } else { b });
    let fric = Panel::new("Pe0 = τ v / a0", "Ft / F")
        .title("(b) steady friction")
        .legend(Legend::LowerRight)
        .with(
            Series::line(
                x.clone(),
                states
                    .iter()
                    .map(|s| s.friction_ratio.unwrap_or_default())
                    .collect(),
                PALETTE[0],
            )
            .label("numerical"),
        )
        .with(
            Series::line(
                x.iter().copied().filter(|p| *p <= 2.5).collect(),
                x.iter()
                    .copied()
                    .filter(|p| *p <= 2.5)
                    .map(|p| poroslide::physics::circular::circular_friction_ratio(1.0, p))
                    .collect(),
                PALETTE[2],
            )
            .mark(Mark::Dashed)
            .label("circle, P36 (exact for Pe0 ≤ 1)"),
        )
        .with(
            Series::points(vec![x[imax]], vec![fmax], PALETTE[1], Mark::Circle)
                .label(format!("maximum at Pe0 = {:.2}", x[imax])),
        );
    Ok(Made {
        name: "si-fig2",
        title: "SI Fig. 2: steady shape and friction against Pe0",
        caption: format!(
            "Steady sliding from the numerical model (MODEL.md §7, default criterion: band 0.01 a0 on the whole contour), {n} values of Pe0 from 0.1 to 15: (a) steady radius a_s/a0 and rear semi-axis ratio ζ (ζ = 1: circle, for Pe0 ≤ 1); (b) friction Ft/F (scaling law P28, prefactor as is), maximal at Pe0 = {:.2}; dashed: the circular law P36 at a = a0, exact for Pe0 ≤ 1 and drawn to Pe0 = 2.5 for comparison. The paper reports a maximum near Pe0 = 8.",
            x[imax]
        ),
        figure: Figure::new(vec![shape.into(), fric.into()], 2),
    })
}

/// SI Fig. 3: numerical a(t) at Pe0 = 6 from a/a_s = 0.89 and 1.05.
pub(super) fn si_fig3(q: Quality, model: &Arc<NumericalModel>) -> anyhow::Result<Made> {
    let pe0 = 6.0;
    let tau = pdma(0.2)?.scales().tau_s;
    let st = model.steady(pe0)?;
    let n = q.n(201, 41);
    let t_s: Vec<f64> = (0..n).map(|k| 60.0 * k as f64 / (n - 1) as f64).collect();
    let t_bar: Vec<f64> = t_s.iter().map(|t| t / tau).collect();
    let mut panel = Panel::new("sliding time t_sli (s)", "a / a_s")
        .title(format!(
            "Pe0 = {pe0}: a_s/a0 = {:.4}, ζ_s = {:.4}",
            st.abar, st.zeta
        ))
        .legend(Legend::UpperRight);
    for (i, ratio) in [0.89, 1.05].into_iter().enumerate() {
        let poroslide::dynamics::transient::Evolution { abar: a, .. } =
            poroslide::dynamics::transient::evolve(
                model.as_ref(),
                ratio * st.abar,
                pe0,
                &t_bar,
                &IntegratorConfig::default(),
            )?;
        panel.series.push(
            Series::line(
                t_s.clone(),
                a.iter().map(|a| a / st.abar).collect(),
                PALETTE[i],
            )
            .label(format!("numerical, from a/a_s = {ratio}")),
        );
        // P34 with tau_s = tau a_s^2/a0^2
        let p34: Vec<f64> = t_bar
            .iter()
            .map(|t| {
                poroslide::physics::approximate::approximate_radius_ratio(
                    ratio,
                    t / poroslide::physics::approximate::relaxation_time(1.0, st.abar),
                )
                .unwrap_or(f64::NAN)
            })
            .collect();
        panel.series.push(
            Series::line(t_s.clone(), p34, PALETTE[i])
                .mark(Mark::Dashed)
                .label(format!("P34, from a/a_s = {ratio}")),
        );
    }
    Ok(Made {
        name: "si-fig3",
        title: "SI Fig. 3: numerical transients at Pe = 6",
        caption: format!(
            "Contact radius against sliding time at Pe0 = {pe0} (PDMA, F = 200 mN: τ = {tau:.1} s) from a/a_s = 0.89 (undershoot) and 1.05 (overshoot). Solid: numerical model (MODEL.md §7, default criterion) integrated with an adaptive ODE solver; dashed: approximate law P34 with τ_s = τ a_s²/a0² = {:.1} s.",
            tau * st.abar * st.abar
        ),
        figure: Figure::single(panel),
    })
}

/// SI Fig. 4: elastic load against a/a_s during transients at Pe = 3, 6, 10, 15.
pub(super) fn si_fig4(
    q: Quality,
    model: &NumericalModel,
    axis: &NumericalModel,
) -> anyhow::Result<Made> {
    let pes = [3.0, 6.0, 10.0, 15.0];
    let colors = [PALETTE[0], PALETTE[3], PALETTE[1], PALETTE[4]];
    let n = q.n(24, 10);
    let mut panel = Panel::new("a / a_s", "elastic load F_el (units of 2F/π)")
        .title("transients at Pe0 = 3, 6, 10, 15")
        .legend(Legend::UpperLeft);
    let mut notes = Vec::new();
    let (mut xmin, mut xmax) = (1.0f64, 1.0f64);
    for (k, &pe) in pes.iter().enumerate() {
        let st = model.steady(pe)?;
        for (start, open) in [(0.8, true), (1.1, false)] {
            // above a_s at high Pe the whole-contour criterion has no admissible shape: axis scope
            let use_axis = !open && pe > 8.0;
            let m = if use_axis { axis } else { model };
            let st_m = m.steady(pe)?;
            let (mut x, mut y) = (Vec::new(), Vec::new());
            let mut failed = None;
            for i in 0..n {
                let r = start + (1.0 - start) * i as f64 / n as f64;
                match m.rate(r * st_m.abar, pe) {
                    Ok(s) => {
                        x.push(r);
                        y.push(s.elastic_load);
                    }
                    Err(e) => {
                        failed.get_or_insert((r, e.to_string()));
                    }
                }
            }
            x.push(1.0);
            y.push(st_m.elastic_load);
            for xi in &x {
                xmin = xmin.min(*xi);
                xmax = xmax.max(*xi);
            }
            if let Some((r, e)) = failed {
                notes.push(format!("Pe0 = {pe}, from a/a_s = {start}: no admissible shape at a/a_s = {r:.3} and others ({e}); those points are missing"));
            }
            if use_axis {
                notes.push(format!("Pe0 = {pe} above a_s (a/a_s > 1): edge criterion on the sliding axis only (whole-contour criterion has no admissible shape there)"));
            }
            let s = Series::points(
                x,
                y,
                colors[k],
                if open { Mark::OpenCircle } else { Mark::Circle },
            );
            panel.series.push(if open {
                s.label(format!("Pe0 = {pe}"))
            } else {
                s
            });
        }
        panel.series.push(
            Series::line(
                vec![0.0, 2.0],
                vec![st.elastic_load, st.elastic_load],
                colors[k],
            )
            .mark(Mark::Dotted)
            .size(1),
        );
    }
    panel.series.push(
        Series::line(vec![0.0, 2.0], vec![FRAC_PI_2, FRAC_PI_2], PALETTE[7])
            .mark(Mark::Dashed)
            .size(1)
            .label("applied load π/2"),
    );
    panel.x_range = Some((xmin - 0.02, xmax + 0.02));
    Ok(Made {
        name: "si-fig4",
        title: "SI Fig. 4: elastic load against a/a_s during transients",
        caption: format!(
            "Elastic load F̄_el = (π/4) ā⁴ (1 + ζ(3 − ζ²)/2) (units of 2F/π) of the transient states between a/a_s = 0.8 (open symbols) or 1.1 (filled symbols) and the steady state, at Pe0 = 3, 6, 10, 15. Dotted: steady elastic load (= effective load F̄_eq); dashed: the applied load π/2. \
             Model: numerical, default criterion (band 0.01 a0, whole contour){}.{}",
            " except where stated",
            if notes.is_empty() { String::new() } else { format!(" {}", notes.join("; ")) }
        ),
        figure: Figure::single(panel),
    })
}
