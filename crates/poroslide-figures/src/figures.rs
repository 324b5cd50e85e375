//! `poroslide figures`: the model side of every figure of the paper (and two more),
//! at the paper's parameters (MODEL.md section 9), as PNG + SVG, with an index of
//! captions and, with `--data`, the plotted numbers as CSV.
//!
//! All physics comes from the library; this file only chooses parameters, samples
//! and describes the plots.

use std::f64::consts::PI;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::Context;
use poroslide::{
    dynamics::transient::IntegratorConfig, free::FreeModel, model::ApproximateModel,
    model::SteadySource, numerical::EdgeScope, numerical::NumericalModel,
    physics::circular::indentation_radius, physics::edge::EdgeCriterion,
    physics::parameters::PAPER_PROBE_RADIUS_M, series::contact_radius, ContactModel, ContactSetup,
    Film, FreeConfig, NumericalConfig, Protocol, ProtocolReport,
};

use crate::plot::{ramp, Figure, Legend, MapPanel, Mark, Panel, PanelKind, Series, PALETTE};
pub use crate::{Made, Quality};

mod interfacial;
mod si;

use si::{si_fig1, si_fig2, si_fig3, si_fig4};

fn pdma(load_n: f64) -> anyhow::Result<ContactSetup> {
    let film = Film::preset("pdma")?;
    Ok(ContactSetup::new(film, PAPER_PROBE_RADIUS_M, load_n)?)
}

fn numerical(scope: EdgeScope) -> anyhow::Result<NumericalModel> {
    Ok(NumericalModel::new(NumericalConfig {
        edge: EdgeCriterion {
            scope,
            ..EdgeCriterion::default()
        },
        ..NumericalConfig::default()
    })?)
}

const FRICTION_NOTE: &str = "Ft is the model's scaling law P28 with its prefactor as is (the paper does not give it): its shape and trends are predicted, not its absolute value";

/// The steady friction of a run's first sliding transient, N (the normalization of
/// friction plots: the scaling law's unknown prefactor cancels in Ft/F_s).
fn steady_friction_n(r: &ProtocolReport) -> anyhow::Result<f64> {
    let t = r
        .transients
        .first()
        .context("a run with a sliding transient")?;
    let load = r.samples.first().context("a run with samples")?.load_n;
    Ok(t.steady_friction_ratio * load)
}

/// Static hold for `t_sta`, then sliding at `v` for `duration`, sampled on `points` sliding times.
fn slide_run(
    model: &dyn ContactModel,
    setup: ContactSetup,
    t_sta: f64,
    v: f64,
    duration: f64,
    points: usize,
) -> anyhow::Result<ProtocolReport> {
    let protocol = Protocol::static_then_slide(setup, t_sta, v, duration);
    let times = Protocol::uniform_times(t_sta, t_sta + duration, points);
    protocol
        .simulate(model, &times, &IntegratorConfig::default(), None)
        .with_context(|| format!("slide after t_sta = {t_sta} s at v = {v} m/s"))
}

fn um(a_m: f64) -> f64 {
    a_m * 1e6
}

/// Fig. 2 and Fig. 3 (same runs: v = 10 µm/s, F = 200 mN, five static times).
fn fig2_fig3(q: Quality, model: &NumericalModel) -> anyhow::Result<Vec<Made>> {
    let setup = pdma(0.2)?;
    let s = setup.scales();
    let v = 10e-6;
    let t_sta = [1.4, 8.9, 19.1, 38.8, 58.5];
    let duration = 120.0;
    let points = q.n(241, 41);
    let mut runs = Vec::new();
    for &t in &t_sta {
        runs.push((t, slide_run(model, setup, t, v, duration, points)?));
    }
    let label = |t: f64| format!("t_sta = {t} s");
    let (mut a_sli, mut f_sli, mut a_tot, mut f_tot) = (
        Panel::new("sliding time t_sli (s)", "contact radius a (µm)")
            .title("(a) contact radius")
            .legend(Legend::LowerRight),
        Panel::new("sliding time t_sli (s)", "Ft / F_s")
            .title("(b) friction over its steady value")
            .legend(Legend::LowerRight),
        Panel::new("total contact time t_tot (s)", "contact radius a (µm)")
            .title("(a) contact radius")
            .legend(Legend::LowerRight),
        Panel::new("total contact time t_tot (s)", "Ft / F_s")
            .title("(b) friction over its steady value")
            .legend(Legend::LowerRight),
    );
    for (i, (t, r)) in runs.iter().enumerate() {
        let c = ramp(i, t_sta.len());
        let x: Vec<f64> = r.samples.iter().map(|p| p.t_sli_s).collect();
        let xt: Vec<f64> = r.samples.iter().map(|p| p.t_tot_s).collect();
        let a: Vec<f64> = r.samples.iter().map(|p| um(p.a_m)).collect();
        let f_s = steady_friction_n(r)?;
        let f: Vec<f64> = r.samples.iter().map(|p| p.ft_n / f_s).collect();
        a_sli
            .series
            .push(Series::line(x.clone(), a.clone(), c).label(label(*t)));
        f_sli
            .series
            .push(Series::line(x, f.clone(), c).label(label(*t)));
        a_tot
            .series
            .push(Series::line(xt.clone(), a, c).label(label(*t)));
        f_tot.series.push(Series::line(xt, f, c).label(label(*t)));
    }
    // static indentation master curve
    let t_max = t_sta[t_sta.len() - 1] + duration;
    let n = q.n(400, 60);
    let (mut ti, mut ai) = (Vec::new(), Vec::new());
    for k in 1..=n {
        let t = t_max * k as f64 / n as f64;
        ti.push(t);
        ai.push(um(s.a0_m * indentation_radius(t / s.tau_s)?));
    }
    a_tot.series.push(
        Series::line(ti, ai, PALETTE[7])
            .mark(Mark::Dashed)
            .label("static indentation (P30)"),
    );
    let pe0 = s.peclet(v);
    let a_s = runs[0].1.transients.first().map(|t| um(t.steady_radius_m));
    let f_s_mn = 1e3 * steady_friction_n(&runs[0].1)?;
    let common = format!(
        "PDMA film, F = 200 mN, v = 10 µm/s (a0 = {:.1} µm, τ = {:.1} s, Pe0 = {pe0:.3}); static times 1.4, 8.9, 19.1, 38.8, 58.5 s (colour, dark to light). \
         Model: numerical non-circular contact (MODEL.md §7, default edge criterion: band 0.01 a0 on the whole contour), circular where that is admissible; steady radius a_s = {} µm. Friction over its steady value F_s = {f_s_mn:.1} mN, in which the unknown prefactor cancels ({FRICTION_NOTE}).",
        um(s.a0_m),
        s.tau_s,
        a_s.map_or("?".into(), |a| format!("{a:.1}"))
    );
    Ok(vec![
        Made {
            name: "fig2",
            title: "Fig. 2: a and Ft against sliding time, v = 10 µm/s",
            caption: format!("Contact radius (a) and friction force (b) against sliding time t_sli. {common}"),
            figure: Figure::new(vec![a_sli.into(), f_sli.into()], 2),
        },
        Made {
            name: "fig3",
            title: "Fig. 3: the same against total contact time",
            caption: format!(
                "The runs of Fig. 2 against total contact time t_tot = t_sta + t_sli; dashed: static indentation a(t) from first contact (P30, no sliding). {common}"
            ),
            figure: Figure::new(vec![a_tot.into(), f_tot.into()], 2),
        },
    ])
}

/// Fig. 4: v = 45 µm/s, ten static times, numerical model and P34.
fn fig4(q: Quality, model: &Arc<NumericalModel>) -> anyhow::Result<Made> {
    let setup = pdma(0.2)?;
    let s = setup.scales();
    let v = 45e-6;
    let all = [0.8, 1.8, 3.0, 4.0, 4.7, 6.9, 12.1, 16.9, 29.9, 51.9];
    let t_sta: Vec<f64> = if q.quick {
        vec![0.8, 4.7, 51.9]
    } else {
        all.to_vec()
    };
    let duration = 40.0;
    let points = q.n(161, 41);
    let approx = ApproximateModel::new(SteadySource::Model(model.clone()));
    let mut pa = Panel::new("sliding time t_sli (s)", "a / a_s")
        .title("(a) normalized contact radius")
        .legend(Legend::LowerRight);
    let mut pf = Panel::new("sliding time t_sli (s)", "Ft / F_s")
        .title("(b) friction over its steady value")
        .legend(Legend::LowerRight);
    let mut a_s_um = 0.0;
    let mut tau_s = 0.0;
    for (i, &t) in t_sta.iter().enumerate() {
        let c = ramp(i, t_sta.len());
        let r = slide_run(model.as_ref(), setup, t, v, duration, points)?;
        let p = slide_run(&approx, setup, t, v, duration, points)?;
        let a_s = r.transients.first().map_or(s.a0_m, |t| t.steady_radius_m);
        a_s_um = um(a_s);
        tau_s = s.tau_s * (a_s / s.a0_m).powi(2);
        let x: Vec<f64> = r.samples.iter().map(|p| p.t_sli_s).collect();
        let lab = format!("t_sta = {t} s");
        pa.series.push(
            Series::line(
                x.clone(),
                r.samples.iter().map(|p| p.a_m / a_s).collect(),
                c,
            )
            .label(lab.clone()),
        );
        pa.series.push(
            Series::line(
                x.clone(),
                p.samples.iter().map(|p| p.a_m / a_s).collect(),
                c,
            )
            .mark(Mark::Dashed)
            .size(1)
            .name(format!("{lab}, P34")),
        );
        let (f_s, f_s_p34) = (steady_friction_n(&r)?, steady_friction_n(&p)?);
        pf.series.push(
            Series::line(
                x.clone(),
                r.samples.iter().map(|p| p.ft_n / f_s).collect(),
                c,
            )
            .label(lab.clone()),
        );
        pf.series.push(
            Series::line(x, p.samples.iter().map(|p| p.ft_n / f_s_p34).collect(), c)
                .mark(Mark::Dashed)
                .size(1)
                .name(format!("{lab}, P34")),
        );
    }
    // legend entries for the line styles
    pa.series
        .push(Series::line(vec![], vec![], PALETTE[7]).label("numerical (solid)"));
    pa.series.push(
        Series::line(vec![], vec![], PALETTE[7])
            .mark(Mark::Dashed)
            .size(1)
            .label("P34 (dashed)"),
    );
    Ok(Made {
        name: "fig4",
        title: "Fig. 4: a/a_s and Ft against sliding time, v = 45 µm/s",
        caption: format!(
            "Normalized contact radius a/a_s (a) and friction force (b) against sliding time at v = 45 µm/s, F = 200 mN (Pe0 = {:.3}), after static times {} s (colour, dark to light). \
             Solid: numerical non-circular model (MODEL.md §7, default criterion); dashed: approximate law P34 with the numerical steady radius a_s = {a_s_um:.1} µm and τ_s = τ a_s²/a0² = {tau_s:.1} s (the paper fitted τ_s = 7 s to its data). Friction over the steady value F_s of each model, in which the unknown prefactor cancels ({FRICTION_NOTE}).",
            s.peclet(v),
            t_sta.iter().map(|t| t.to_string()).collect::<Vec<_>>().join(", ")
        ),
        figure: Figure::new(vec![pa.into(), pf.into()], 2),
    })
}

/// Fig. 5: Ft/F_s against a/a_s, log-log, loads x velocities x static times.
fn fig5(q: Quality, model: &NumericalModel) -> anyhow::Result<Made> {
    let loads: &[(f64, Mark)] = &[
        (0.5, Mark::Square),
        (0.3, Mark::Diamond),
        (0.2, Mark::OpenCircle),
        (0.1, Mark::Triangle),
    ];
    // the paper's colours: blue 45, purple 10, black 5, red 3, green 1 µm/s
    let velocities: &[(f64, plotters::style::RGBColor)] = &[
        (45e-6, plotters::style::RGBColor(0, 90, 200)),
        (10e-6, plotters::style::RGBColor(140, 40, 160)),
        (5e-6, plotters::style::RGBColor(0, 0, 0)),
        (3e-6, plotters::style::RGBColor(210, 30, 30)),
        (1e-6, plotters::style::RGBColor(0, 150, 60)),
    ];
    let t_sta: &[f64] = if q.quick {
        &[1.0, 60.0]
    } else {
        &[1.0, 5.0, 20.0, 60.0]
    };
    let (loads, velocities) = if q.quick {
        (&loads[1..3], &velocities[..2])
    } else {
        (loads, velocities)
    };
    let points = q.n(15, 6);
    let mut panel = Panel::new("a / a_s", "Ft / F_s")
        .log_x()
        .log_y()
        .legend(Legend::UpperLeft);
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    let mut pe_range = (f64::INFINITY, 0.0f64);
    for &(load, mark) in loads {
        let setup = pdma(load)?;
        for &(v, color) in velocities {
            let pe0 = setup.scales().peclet(v);
            pe_range = (pe_range.0.min(pe0), pe_range.1.max(pe0));
            let (mut x, mut y) = (Vec::new(), Vec::new());
            // Each velocity samples its runs at its own phase of the log-spaced times:
            // at low Pe0 the runs at 5, 3 and 1 µm/s follow the same curve, and at
            // common times their markers would hide one another.
            let phase = velocities.iter().position(|w| w.0 == v).unwrap_or(0) as f64
                / velocities.len() as f64;
            for &t in t_sta {
                let r = slide_run(model, setup, t, v, 60.0, 61)?;
                let tr = r.transients.first().context("a sliding transient")?;
                let f_s = tr.steady_friction_ratio * load;
                // log-spaced subsample: the start carries the transient
                for k in 0..points {
                    let e = ((k as f64 + phase) / (points - 1) as f64).min(1.0);
                    let i = ((61f64).powf(e) - 1.0).round() as usize;
                    let smp = &r.samples[i.min(60)];
                    x.push(smp.a_m / tr.steady_radius_m);
                    y.push(smp.ft_n / f_s);
                }
            }
            for &xi in &x {
                lo = lo.min(xi);
                hi = hi.max(xi);
            }
            panel
                .series
                .push(Series::points(x, y, color, mark).name(format!(
                    "F = {:.0} mN, v = {:.0} µm/s",
                    load * 1e3,
                    v * 1e6
                )));
        }
    }
    let (lo, hi) = (lo * 0.97, hi * 1.03);
    let xs: Vec<f64> = (0..=50)
        .map(|k| lo * (hi / lo).powf(k as f64 / 50.0))
        .collect();
    let ys: Vec<f64> = xs
        .iter()
        .map(|&x| poroslide::physics::approximate::approximate_friction_ratio(x))
        .collect();
    panel.series.insert(
        0,
        Series::line(xs, ys, PALETTE[6])
            .mark(Mark::Dashed)
            .label("(a/a_s)^(9/2)"),
    );
    for &(v, color) in velocities {
        panel.series.push(
            Series::points(vec![], vec![], color, Mark::Circle)
                .label(format!("v = {:.0} µm/s", v * 1e6)),
        );
    }
    for &(load, mark) in loads {
        panel.series.push(
            Series::points(vec![], vec![], PALETTE[7], mark)
                .label(format!("F = {:.0} mN", load * 1e3)),
        );
    }
    let mut fig = Figure::single(panel);
    fig.panel_size = (860, 680);
    Ok(Made {
        name: "fig5",
        title: "Fig. 5: Ft/F_s against a/a_s (log-log)",
        caption: format!(
            "Friction normalized by its steady value against contact radius normalized by the steady radius, during slide transients after static times {} s, for loads {} mN (markers: □ 500, ◇ 300, ○ 200, △ 100) and velocities {} µm/s (colours: blue 45, purple 10, black 5, red 3, green 1); Pe0 from {:.2} to {:.2}. \
             Model: numerical (MODEL.md §7, default criterion), each run normalized by its own a_s and F_s; dashed: the power law (a/a_s)^(9/2) (P38–P39). Points are log-spaced in sliding time over 60 s, each velocity at its own phase of the spacing so that coinciding curves do not hide one another.",
            t_sta.iter().map(|t| t.to_string()).collect::<Vec<_>>().join(", "),
            loads.iter().map(|l| format!("{:.0}", l.0 * 1e3)).collect::<Vec<_>>().join(", "),
            velocities.iter().map(|v| format!("{:.0}", v.0 * 1e6)).collect::<Vec<_>>().join(", "),
            pe_range.0,
            pe_range.1
        ),
        figure: fig,
    })
}

/// Stiction map: static time against Pe0, where a friction peak appears and its height.
fn stiction(q: Quality, model: &NumericalModel) -> anyhow::Result<Made> {
    let setup = pdma(0.2)?;
    let s = setup.scales();
    let (npe, nt) = (q.n(90, 20), q.n(80, 20));
    let pe: Vec<f64> = (0..npe)
        .map(|k| 0.5 + 14.5 * (k as f64 + 0.5) / npe as f64)
        .collect();
    let steady: Vec<_> =
        poroslide::steady_sweep(model, &pe, &|| {}, &poroslide::Interrupt::default())
            .into_iter()
            .collect::<Result<_, _>>()?;
    let t: Vec<f64> = (0..nt)
        .map(|k| 60.0 * (k as f64 + 0.5) / nt as f64)
        .collect();
    let mut values = Vec::with_capacity(npe * nt);
    for &ti in &t {
        let a = indentation_radius(ti / s.tau_s)?;
        for st in &steady {
            let ratio = a / st.abar;
            values.push(if ratio > 1.0 {
                poroslide::physics::approximate::approximate_friction_ratio(ratio)
            } else {
                f64::NAN
            });
        }
    }
    // critical static time t_c(Pe0)
    let outline: Vec<(f64, f64)> = steady
        .iter()
        .filter_map(|st| {
            poroslide::dynamics::stiction::critical_static_time_bar(st.abar)
                .map(|tc| (st.pe0, s.tau_s * tc))
        })
        .filter(|(_, tc)| *tc <= 60.0)
        .collect();
    let map = MapPanel {
        title: Some("friction peak height Ft_peak / F_s".into()),
        x_label: "Pe0 = τ v / a0".into(),
        y_label: "static time t_sta (s)".into(),
        x: pe,
        y: t,
        values,
        value_label: "Ft_peak/F_s".into(),
        diverging: false,
        outline,
        outline_closed: false,
    };
    let mut fig = Figure::single(map);
    fig.panel_size = (860, 600);
    Ok(Made {
        name: "stiction-map",
        title: "Stiction map: where a friction peak appears, and its height",
        caption: format!(
            "PDMA film, F = 200 mN (τ = {:.1} s, a0 = {:.1} µm). Colour: the height of the static friction peak, Ft_peak/F_s = (a(t_sta)/a_s)^(9/2) (P38–P39), with a(t_sta) from static indentation (P30) and a_s from the numerical steady state (MODEL.md §7, default criterion); blank: no peak (a(t_sta) ≤ a_s, always for Pe0 ≤ 1). \
             Black line: the critical static time t_c = τ[artanh(ā_s²) − ā_s²] above which a peak appears (MODEL.md §8).",
            s.tau_s,
            um(s.a0_m)
        ),
        figure: fig,
    })
}

/// 2-D maps of p̄ and σ̄ over a non-circular contact.
fn field_map(q: Quality, model: &NumericalModel) -> anyhow::Result<Made> {
    let pe0 = 10.0;
    let st = model.steady(pe0)?;
    let n = q.n(161, 41);
    let g = model.field_of(st.abar, 0.0, pe0, st.zeta)?.grid(n, n);
    let outline: Vec<(f64, f64)> = (0..361)
        .map(|k| {
            let th = -PI + 2.0 * PI * k as f64 / 360.0;
            let r = contact_radius(st.zeta, th);
            (r * th.cos(), r * th.sin())
        })
        .collect();
    let mask = |v: &Vec<f64>| -> Vec<f64> {
        v.iter()
            .zip(&g.inside)
            .map(|(v, inside)| if *inside { *v } else { f64::NAN })
            .collect()
    };
    let mk = |title: &str, values: Vec<f64>, label: &str, diverging: bool| MapPanel {
        title: Some(title.into()),
        x_label: "x / a  (sliding towards +x)".into(),
        y_label: "y / a".into(),
        x: g.x.clone(),
        y: g.y.clone(),
        values,
        value_label: label.into(),
        diverging,
        outline: outline.clone(),
        outline_closed: true,
    };
    let p = mk(
        "(a) pore pressure p/P",
        mask(&g.values.pressure),
        "p/P",
        true,
    );
    let sg = mk(
        "(b) contact stress σ/P",
        mask(&g.values.stress),
        "σ/P",
        true,
    );
    let mut fig = Figure::new(vec![PanelKind::Map(p), PanelKind::Map(sg)], 2);
    fig.panel_size = (700, 560);
    Ok(Made {
        name: "field-map",
        title: "2-D maps of pore pressure and contact stress over a non-circular contact",
        caption: format!(
            "Reduced pore pressure p̄ (a) and contact stress σ̄ (b) over the steady contact at Pe0 = {pe0} (a_s/a0 = {:.4}, ζ = {:.4}: circular front, half-elliptical rear receding to x/a = −ζ); black: the contact line. Diverging colours centred on 0 (red > 0, blue < 0): squeeze pressure at the leading edge, suction at the trailing edge. Model: numerical, default criterion; {n} × {n} grid.",
            st.abar, st.zeta
        ),
        figure: fig,
    })
}

/// Make every figure; `tick` is called after each step ([`STEPS`] steps).
pub fn make_all(q: Quality, tick: &(dyn Fn() + Sync)) -> anyhow::Result<Vec<Made>> {
    let model = Arc::new(numerical(EdgeScope::Contour)?);
    let axis = numerical(EdgeScope::Axis)?;
    let mut out = Vec::new();
    let mut step = |m: anyhow::Result<Vec<Made>>, what: &str| -> anyhow::Result<()> {
        out.extend(m.with_context(|| format!("figure {what}"))?);
        tick();
        Ok(())
    };
    step(fig2_fig3(q, &model), "fig2/fig3")?;
    step(fig4(q, &model).map(|m| vec![m]), "fig4")?;
    step(fig5(q, &model).map(|m| vec![m]), "fig5")?;
    step(si_fig1(q, &model).map(|m| vec![m]), "si-fig1")?;
    step(si_fig2(q, &model).map(|m| vec![m]), "si-fig2")?;
    step(si_fig3(q, &model).map(|m| vec![m]), "si-fig3")?;
    step(si_fig4(q, &model, &axis).map(|m| vec![m]), "si-fig4")?;
    step(stiction(q, &model).map(|m| vec![m]), "stiction-map")?;
    step(field_map(q, &model).map(|m| vec![m]), "field-map")?;
    let free = FreeModel::new(FreeConfig::default())?;
    step(
        crate::compare_figure::models_figure(q, &model, &free).map(|m| vec![m]),
        "models",
    )?;
    step(
        interfacial::figure(q, &model).map(|m| vec![m]),
        "interfacial",
    )?;
    Ok(out)
}

/// Number of progress steps of [`make_all`].
pub const STEPS: usize = 11;

/// Write PNG + SVG (+ CSV) of each figure and the index into `dir`.
pub fn write_all(made: &[Made], dir: &Path, data: bool, dpi: u32) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create '{}'", dir.display()))?;
    let mut written = Vec::new();
    let mut index = String::from(
        "# poroslide figures\n\nThe model side of the figures of Ciapa et al., \"Transient sliding of thin hydrogel films: the role of poroelasticity\", at the paper's parameters (PDMA film, R = 25.9 mm; MODEL.md section 9), regenerated by `poroslide figures`. Each figure is given as PNG and SVG",
    );
    index.push_str(if data {
        ", with the plotted numbers as CSV.\n\n"
    } else {
        " (add `--data` for the plotted numbers as CSV).\n\n"
    });
    for m in made {
        for ext in ["png", "svg"] {
            let p = dir.join(format!("{}.{ext}", m.name));
            crate::plot::save(&m.figure, &p, dpi)?;
            written.push(p);
        }
        // named arguments: a positional `{0}` here once pointed the file links at the
        // title
        index.push_str(&format!(
            "## {title}\n\n![{name}]({name}.png)\n\n{caption}\n\nFiles: [`{name}.png`]({name}.png), [`{name}.svg`]({name}.svg)",
            title = m.title,
            name = m.name,
            caption = m.caption
        ));
        if data {
            let p = dir.join(format!("{}.csv", m.name));
            write_data(&m.figure, &m.caption, &p)?;
            index.push_str(&format!(", [`{0}.csv`]({0}.csv)", m.name));
            written.push(p);
        }
        index.push_str("\n\n");
    }
    let p = dir.join("index.md");
    std::fs::write(&p, index).with_context(|| format!("cannot write '{}'", p.display()))?;
    written.push(p);
    Ok(written)
}

/// The data behind a figure, long format: one row per plotted point.
pub fn write_data(figure: &Figure, caption: &str, path: &Path) -> anyhow::Result<()> {
    let file = std::fs::File::create(path)
        .with_context(|| format!("cannot write '{}'", path.display()))?;
    let mut out = std::io::BufWriter::new(file);
    writeln!(out, "# {}", caption.replace(['\r', '\n'], " "))?;
    // the csv writer quotes titles and labels that hold commas, quotes or newlines
    let mut out = csv::Writer::from_writer(out);
    out.write_record(["panel", "series", "x_label", "y_label", "x", "y", "value"])?;
    for (k, panel) in figure.panels.iter().enumerate() {
        match panel {
            PanelKind::Xy(p) => {
                let title = p
                    .title
                    .clone()
                    .unwrap_or_else(|| format!("panel {}", k + 1));
                let mut all: Vec<(&Series, &str)> = p.series.iter().map(|s| (s, "")).collect();
                if let Some((inset, _)) = &p.inset {
                    all.extend(inset.series.iter().map(|s| (s, "inset")));
                }
                for (j, (s, tag)) in all.iter().enumerate() {
                    let name = s
                        .name
                        .clone()
                        .or_else(|| s.label.clone())
                        .unwrap_or_else(|| format!("series {}", j + 1));
                    let name = if tag.is_empty() {
                        name
                    } else {
                        format!("{tag}: {name}")
                    };
                    for (x, y) in s.x.iter().zip(&s.y) {
                        out.write_record([
                            title.as_str(),
                            &name,
                            &p.x_label,
                            &p.y_label,
                            &x.to_string(),
                            &y.to_string(),
                            "",
                        ])?;
                    }
                }
            }
            PanelKind::Map(m) => {
                let title = m
                    .title
                    .clone()
                    .unwrap_or_else(|| format!("panel {}", k + 1));
                for (j, y) in m.y.iter().enumerate() {
                    for (i, x) in m.x.iter().enumerate() {
                        let v = m.values[j * m.x.len() + i];
                        let v = if v.is_finite() {
                            v.to_string()
                        } else {
                            String::new()
                        };
                        out.write_record([
                            title.as_str(),
                            &m.value_label,
                            &m.x_label,
                            &m.y_label,
                            &x.to_string(),
                            &y.to_string(),
                            &v,
                        ])?;
                    }
                }
                for (x, y) in &m.outline {
                    out.write_record([
                        title.as_str(),
                        "outline",
                        &m.x_label,
                        &m.y_label,
                        &x.to_string(),
                        &y.to_string(),
                        "",
                    ])?;
                }
            }
        }
    }
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figure_data_quotes_labels_with_commas_and_quotes() {
        let mut panel = Panel::new("t, s", "say \"a\"");
        panel.title = Some("(a) radius, fitted".into());
        let mut series = Series::line(vec![0.0, 1.5], vec![2.0, 3.0], PALETTE[0]);
        series.label = Some("fit, n = 4.5".into());
        panel.series.push(series);
        let figure = Figure::new(vec![PanelKind::Xy(panel)], 1);
        let path =
            std::env::temp_dir().join(format!("poroslide-figdata-{}.csv", std::process::id()));
        write_data(&figure, "line one\nline two", &path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).ok();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("# line one line two"));
        assert_eq!(lines.next(), Some("panel,series,x_label,y_label,x,y,value"));
        assert_eq!(
            lines.next(),
            Some(r#""(a) radius, fitted","fit, n = 4.5","t, s","say ""a""",0,2,"#)
        );
        let rows: Vec<csv::StringRecord> = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .from_reader(text.as_bytes())
            .records()
            .collect::<Result<_, _>>()
            .unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(&rows[1][1], "fit, n = 4.5");
        assert_eq!(&rows[1][3], "say \"a\"");
        assert_eq!(&rows[1][4], "1.5");
    }
}
