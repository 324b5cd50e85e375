//! The interfacial-friction figure (MODEL.md §11): the Fig. 5 collapse with and
//! without an interfacial term, and the apparent exponent of the power law against
//! the interfacial share of the steady friction.

use anyhow::Context;
use poroslide::{
    dynamics::transient::IntegratorConfig, interfacial::apparent_exponent,
    interfacial::power_law_exponent, interfacial::PORO_EXPONENT, numerical::NumericalModel,
    InterfacialFriction, Protocol, ProtocolReport,
};

use super::{pdma, Made, Quality};
use crate::plot::{Figure, Legend, Mark, Panel, Series, PALETTE};

/// The interfacial law of the left panel: τ_0 = 0.4 MPa at 1 µm/s, β = 0.1 MPa.
const STRESS_PA: f64 = 0.4e6;
const LOG_SLOPE_PA: f64 = 0.1e6;

/// A static hold, then sliding, with the friction law `law` (none: all poroelastic).
fn run(
    model: &NumericalModel,
    t_sta: f64,
    v: f64,
    law: Option<&InterfacialFriction>,
) -> anyhow::Result<ProtocolReport> {
    let setup = pdma(0.2)?;
    let protocol = Protocol::static_then_slide(setup, t_sta, v, 60.0);
    let times = Protocol::uniform_times(t_sta, t_sta + 60.0, 61);
    let config = IntegratorConfig::default();
    protocol
        .simulate(model, &times, &config, law)
        .with_context(|| format!("slide after t_sta = {t_sta} s at v = {v} m/s"))
}

/// `(a/a_s, Ft/F_s)` of a run, each normalized by its own steady values, on
/// log-spaced samples (the start carries the transient).
fn normalized(r: &ProtocolReport, points: usize) -> anyhow::Result<(Vec<f64>, Vec<f64>)> {
    let tr = r.transients.first().context("a sliding transient")?;
    let f_s = tr.steady_friction_ratio * r.samples[0].load_n;
    Ok((0..points)
        .map(|k| {
            let i = ((61f64).powf(k as f64 / (points - 1) as f64) - 1.0).round() as usize;
            let s = &r.samples[i.min(60)];
            (s.a_m / tr.steady_radius_m, s.ft_n / f_s)
        })
        .unzip())
}

/// The exponent `fit power-law` finds on the pairs (`ln(Ft/F_s)` on `ln(a/a_s)`
/// through the origin).
fn fitted_exponent(x: &[f64], y: &[f64]) -> anyhow::Result<f64> {
    power_law_exponent(x, y).context("a power-law exponent needs a radius ratio other than 1")
}

pub(super) fn figure(q: Quality, model: &NumericalModel) -> anyhow::Result<Made> {
    let velocities = [(10e-6, PALETTE[1]), (45e-6, PALETTE[0])];
    let t_sta: &[f64] = if q.quick {
        &[1.0, 60.0]
    } else {
        &[1.0, 5.0, 20.0, 60.0]
    };
    let points = q.n(15, 6);
    let law = InterfacialFriction::new(1.0, STRESS_PA, LOG_SLOPE_PA, 1e-6)?;
    // (a) the collapse, without and with the interfacial term
    let mut left = Panel::new("a / a_s", "Ft / F_s")
        .log_x()
        .log_y()
        .legend(Legend::UpperLeft)
        .title("(a) Fig. 5 collapse, without and with A τ_i(v)");
    let (mut all_x, mut mixed_x, mut mixed_y) = (Vec::new(), Vec::new(), Vec::new());
    let mut shares = Vec::new();
    for &(v, color) in &velocities {
        for (with, mark) in [(false, Mark::Circle), (true, Mark::OpenCircle)] {
            let (mut x, mut y) = (Vec::new(), Vec::new());
            for &t in t_sta {
                let r = run(model, t, v, with.then_some(&law))?;
                let (xi, yi) = normalized(&r, points)?;
                if with {
                    let plain = run(model, t, v, None)?;
                    let (p, m) = (&plain.transients[0], &r.transients[0]);
                    shares.push((v, 1.0 - p.steady_friction_ratio / m.steady_friction_ratio));
                }
                x.extend(xi);
                y.extend(yi);
            }
            all_x.extend(x.iter().copied());
            if with {
                mixed_x.extend(x.iter().copied());
                mixed_y.extend(y.iter().copied());
            }
            let what = if with {
                "with τ_i"
            } else {
                "poroelastic only"
            };
            left.series.push(
                Series::points(x, y, color, mark).label(format!("{:.0} µm/s, {what}", v * 1e6)),
            );
        }
    }
    let lo = all_x.iter().copied().fold(f64::INFINITY, f64::min) * 0.97;
    let hi = all_x.iter().copied().fold(0.0, f64::max) * 1.03;
    let xs: Vec<f64> = (0..=50)
        .map(|k| lo * (hi / lo).powf(k as f64 / 50.0))
        .collect();
    let n_mixed = fitted_exponent(&mixed_x, &mixed_y)?;
    for (n, mark, label) in [
        (PORO_EXPONENT, Mark::Dashed, "(a/a_s)^(9/2)".to_string()),
        (
            n_mixed,
            Mark::Dotted,
            format!("(a/a_s)^{n_mixed:.2}: fit to the open points"),
        ),
    ] {
        let ys = xs.iter().map(|x| x.powf(n)).collect();
        left.series.insert(
            0,
            Series::line(xs.clone(), ys, PALETTE[6])
                .mark(mark)
                .label(label),
        );
    }
    // (b) the apparent exponent against the interfacial share
    let mut right = Panel::new(
        "interfacial share s = A_s τ_i / F_s of the steady friction",
        "apparent exponent n",
    )
    .legend(Legend::UpperRight)
    .y_range(1.8, 4.7)
    .title("(b) apparent exponent of Ft/F_s = (a/a_s)^n");
    let s_grid: Vec<f64> = (0..=50).map(|k| k as f64 / 50.0).collect();
    let exact: Vec<f64> = s_grid
        .iter()
        .map(|&s| apparent_exponent(s, &all_x).unwrap_or(f64::NAN))
        .collect();
    right.series.push(
        Series::line(s_grid.clone(), exact, PALETTE[6])
            .label("mixed law (1 − s)(a/a_s)^(9/2) + s (a/a_s)², same a/a_s as (a)"),
    );
    let first_order: Vec<f64> = s_grid.iter().map(|s| 4.5 - 2.5 * s).collect();
    right.series.push(
        Series::line(s_grid, first_order, PALETTE[7])
            .mark(Mark::Dashed)
            .label("first order: n = 9/2 − 5s/2"),
    );
    // numerical transients at several τ_0: fitted exponent against their share
    let stresses: &[f64] = if q.quick {
        &[0.0, 1e6]
    } else {
        &[0.0, 0.1e6, 0.25e6, 0.5e6, 1e6, 2e6, 4e6]
    };
    for &(v, color) in &velocities {
        let (mut sx, mut ny) = (Vec::new(), Vec::new());
        for &tau0 in stresses {
            let law = InterfacialFriction::new(1.0, tau0, 0.0, 1e-6)?;
            let (mut x, mut y) = (Vec::new(), Vec::new());
            let mut share = 0.0;
            for &t in t_sta {
                let r = run(model, t, v, Some(&law))?;
                let plain = run(model, t, v, None)?;
                share = 1.0
                    - plain.transients[0].steady_friction_ratio
                        / r.transients[0].steady_friction_ratio;
                let (xi, yi) = normalized(&r, points)?;
                x.extend(xi);
                y.extend(yi);
            }
            sx.push(share);
            ny.push(fitted_exponent(&x, &y)?);
        }
        right
            .series
            .push(Series::points(sx, ny, color, Mark::Diamond).label(format!(
                "numerical model, {:.0} µm/s, τ_0 = 0–4 MPa",
                v * 1e6
            )));
    }
    let share_text = shares
        .iter()
        .map(|(v, s)| format!("{:.0} µm/s: {:.2}", v * 1e6, s))
        .collect::<Vec<_>>();
    let mut fig = Figure::new(vec![left.into(), right.into()], 2);
    fig.panel_size = (760, 620);
    Ok(Made {
        name: "interfacial",
        title: "Interfacial friction beside poroelastic dissipation (MODEL.md §11)",
        caption: format!(
            "PDMA film, F = 200 mN, slide transients after static times {} s at 10 and 45 µm/s, numerical model (MODEL.md §7, default criterion), friction law Ft = c·Ft_poro + A·τ_i(v) with c = 1 and A the model's contact area (§11). \
             (a) Each run normalized by its own steady a_s and F_s: filled, all poroelastic (τ_i = 0); open, with τ_i = τ_0 + β ln(v/v_ref), τ_0 = {:.1} MPa, β = {:.1} MPa, v_ref = 1 µm/s (interfacial share of the steady friction s = {}); dashed: (a/a_s)^(9/2) (P38–P39); dotted: the power law fitted to the open points (as `fit power-law` does, ln Ft/F_s on ln a/a_s through the origin), n = {:.2}. \
             (b) The exponent such a fit finds against s: solid, the mixed law (1 − s)(a/a_s)^(9/2) + s(a/a_s)² on the a/a_s values of (a); dashed, its first order 9/2 − 5s/2; diamonds, the numerical transients with τ_0 from 0 to 4 MPa (β = 0), each point one τ_0 and velocity. \
             At 45 µm/s (Pe0 ≈ 6) the points start below 9/2 already at s = 0: the non-circular model's own poroelastic friction departs from (a/a_s)^(9/2) along the transient (its shape factors A and I change), and the interfacial term lowers the exponent further by about the same amount per unit share. \
             An interfacial term lowers the apparent exponent below 9/2 roughly in proportion to its share; a prefactor-only fit of such data would attribute it to c.",
            t_sta.iter().map(|t| t.to_string()).collect::<Vec<_>>().join(", "),
            STRESS_PA / 1e6,
            LOG_SLOPE_PA / 1e6,
            share_text.join(", "),
            n_mixed
        ),
        figure: fig,
    })
}
