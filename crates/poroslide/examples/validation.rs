//! Regenerates the numbers of `docs/validation.md`:
//! `cargo run --release -p poroslide --example validation`.
//!
//! Every number is computed here from the library; nothing is tuned to the paper.

use poroslide::{
    dynamics::transient::evolve, dynamics::transient::Evolution,
    dynamics::transient::IntegratorConfig, model::CircularModel, numerical::EdgeScope,
    numerical::NumericalModel, physics::circular::indentation_radius_from,
    physics::parameters::PDMA_A0_AT_200MN_M, physics::parameters::PDMA_TAU_AT_200MN_S,
    NumericalConfig,
};

#[path = "../tests/validation_cases.rs"]
mod validation_cases;

use validation_cases::{
    friction_peak, linearised_relaxation, model, transient, TransientFit, PE0_45,
};

fn main() {
    let tau = PDMA_TAU_AT_200MN_S;
    println!("## Closed form against ODE integration of P29\n");
    let config = IntegratorConfig {
        use_closed_forms: false,
        relative_tolerance: 1e-10,
        absolute_tolerance: 1e-12,
        ..IntegratorConfig::default()
    };
    let times: Vec<f64> = (0..=100).map(|i| 0.05 * i as f64).collect();
    let mut worst: f64 = 0.0;
    for &a0 in &[0.05, 0.3, 0.7, 0.95, 1.05, 1.5] {
        let Evolution { abar: ode, .. } = evolve(&CircularModel, a0, 0.0, &times, &config).unwrap();
        for (t, a) in times.iter().zip(&ode) {
            let exact = indentation_radius_from(a0, *t).unwrap();
            worst = worst.max((a - exact).abs() / exact);
        }
    }
    println!("max relative difference, 6 starts x 101 times, rtol 1e-10: {worst:.2e}\n");

    let m = model(0.01, EdgeScope::Contour);
    println!("## Steady sliding (default: edge band 0.01, contour)\n");
    println!(
        "| Pe0 | a_s/a0 | zeta | Ft/F | I | A/A0 | lift | elastic load | lift + elastic - pi/2 |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for &pe in &[0.5, 1.0, 2.0, 3.0, 6.0, PE0_45, 8.0, 10.0, 15.0] {
        let s = m.steady(pe).unwrap();
        println!(
            "| {pe:.3} | {:.5} | {:.5} | {:.4} | {:.5} | {:.5} | {:.5} | {:.5} | {:.1e} |",
            s.abar,
            s.zeta,
            s.friction_ratio.expect("SI friction"),
            s.dissipation_integral.expect("SI dissipation"),
            s.area_ratio,
            s.lift,
            s.elastic_load,
            s.lift + s.elastic_load - std::f64::consts::FRAC_PI_2
        );
    }

    println!("\n## Sensitivity to the edge criterion\n");
    println!("| edge band | scope | zeta(Pe0=6) | a_s/a0(Pe0=6.2) | a_s(6.2) µm | Pe0 of max Ft/F | max Ft/F | tau_fit/s from 0.89 | from 1.05 | tau a_s^2/a0^2 /s |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for &band in &[0.005, 0.01, 0.02] {
        for scope in [EdgeScope::Contour, EdgeScope::Axis] {
            let m = model(band, scope);
            let z6 = m.steady(6.0).unwrap().zeta;
            let s62 = m.steady(PE0_45).unwrap().abar;
            let (best_pe, best) = friction_peak(&m);
            let fit = |ratio: f64| {
                transient(&m, PE0_45, ratio, 60.0 / tau)
                    .map(|f| format!("{:.2}", f.tau_fit * tau))
                    .unwrap_or_else(|| "no admissible shape".into())
            };
            println!(
                "| {band} | {scope:?} | {z6:.4} | {s62:.4} | {:.1} | {best_pe:.2} | {best:.4} | {} | {} | {:.2} |",
                s62 * PDMA_A0_AT_200MN_M * 1e6,
                fit(0.89),
                fit(1.05),
                tau * s62 * s62
            );
        }
    }

    println!("\n## Linearised relaxation time at the steady state (default criterion)\n");
    println!(
        "| Pe0 | a_s/a0 | zeta | tau_lin/tau = -1/(d abar_dot/d abar) | P34: a_s^2/2 | ratio |"
    );
    println!("|---|---|---|---|---|---|");
    for &pe in &[2.0, 3.0, 6.0, PE0_45, 10.0] {
        let s = m.steady(pe).unwrap();
        let (_, tau_lin) = linearised_relaxation(&m, pe);
        let p34 = s.abar * s.abar / 2.0;
        println!(
            "| {pe:.3} | {:.5} | {:.5} | {tau_lin:.4} | {p34:.4} | {:.3} |",
            s.abar,
            s.zeta,
            tau_lin / p34
        );
    }

    println!("\n## SI Fig. 3: numerical transients at Pe0 = {PE0_45:.3} (v = 45 µm/s), default criterion\n");
    for &ratio in &[0.89, 1.05] {
        let TransientFit {
            steady,
            tau_fit,
            max_dev,
            times,
            abar,
        } = transient(&m, PE0_45, ratio, 60.0 / tau).unwrap();
        println!(
            "start a/a_s = {ratio}: a_s = {:.2} µm; P34 with tau_s = tau a_s^2/a0^2 = {:.2} s deviates by up to {:.2e} a_s; fitted tau_s = {:.2} s",
            steady * PDMA_A0_AT_200MN_M * 1e6,
            tau * steady * steady,
            max_dev,
            tau_fit * tau
        );
        let show: Vec<String> = [0usize, 10, 20, 40, 80, 200]
            .iter()
            .map(|&i| {
                format!(
                    "t = {:.1} s: a/a_s = {:.4}",
                    times[i] * tau,
                    abar[i] / steady
                )
            })
            .collect();
        println!("  {}", show.join("; "));
    }

    println!("\n## Disconnected branch: Pe0 = 10 above the steady radius, convergence in N\n");
    println!(
        "| N | zeta(0.94) | flag | zeta(0.9425) | flag | zeta(0.945) | flag | zeta(0.95) | flag |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for n in [16usize, 24, 32, 48, 64, 96] {
        let m = NumericalModel::new(NumericalConfig {
            harmonics: n,
            collocation_points: 6 * (n + 1),
            ..NumericalConfig::default()
        })
        .unwrap();
        let cells: Vec<String> = [0.94, 0.9425, 0.945, 0.95]
            .iter()
            .map(|&a| match m.rate(a, 10.0) {
                Ok(r) => format!(
                    "{:.4} | {}",
                    r.zeta,
                    if r.disconnected_branch {
                        "disconnected"
                    } else {
                        "from circle"
                    }
                ),
                Err(e) => format!("{e} | -"),
            })
            .collect();
        println!("| {n} | {} |", cells.join(" | "));
    }
}
