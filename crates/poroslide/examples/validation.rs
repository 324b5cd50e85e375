//! Regenerates the numbers of `docs/validation.md`:
//! `cargo run --release -p poroslide --example validation`.
//!
//! Every number is computed here from the library; nothing is tuned to the paper.

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{storage::Owned, DMatrix, DVector, Dyn, U1};
use poroslide::{
    dynamics::transient::evolve, dynamics::transient::Evolution,
    dynamics::transient::IntegratorConfig, model::CircularModel, numerical::EdgeScope,
    numerical::NumericalModel, physics::circular::indentation_radius_from,
    physics::edge::EdgeCriterion, physics::parameters::PDMA_A0_AT_200MN_M,
    physics::parameters::PDMA_TAU_AT_200MN_S, NumericalConfig,
};

/// Pe0 of the paper's v = 45 µm/s experiment on the PDMA film at 200 mN.
const PE0_45: f64 = PDMA_TAU_AT_200MN_S * 45e-6 / PDMA_A0_AT_200MN_M;

fn model(band: f64, scope: EdgeScope) -> NumericalModel {
    NumericalModel::new(NumericalConfig {
        edge: EdgeCriterion::new(band, scope),
        ..NumericalConfig::default()
    })
    .expect("valid config")
}

/// Fit the approximate law P34, ā = ā_s ã(t̄/ã_s²·τ/τ_s), to a numerical transient for the
/// single parameter τ_s/τ (ā_s and ā_ini known), as the paper fitted its Fig. 4 data.
struct RelaxationFit<'a> {
    times: &'a [f64],
    abar: &'a [f64],
    steady: f64,
    initial: f64,
    log_tau_s: f64,
}

impl RelaxationFit<'_> {
    fn predict(&self, log_tau_s: f64, t: f64) -> f64 {
        let tau_s = log_tau_s.exp();
        self.steady * indentation_radius_from(self.initial / self.steady, t / tau_s).unwrap()
    }
}

impl LeastSquaresProblem<f64, Dyn, U1> for RelaxationFit<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, U1>;
    type ParameterStorage = Owned<f64, U1>;
    fn set_params(&mut self, x: &nalgebra::Vector1<f64>) {
        self.log_tau_s = x[0];
    }
    fn params(&self) -> nalgebra::Vector1<f64> {
        nalgebra::Vector1::new(self.log_tau_s)
    }
    fn residuals(&self) -> Option<DVector<f64>> {
        Some(DVector::from_iterator(
            self.times.len(),
            self.times
                .iter()
                .zip(self.abar)
                .map(|(t, a)| self.predict(self.log_tau_s, *t) - a),
        ))
    }
    fn jacobian(&self) -> Option<nalgebra::Matrix<f64, Dyn, U1, Owned<f64, Dyn, U1>>> {
        let h = 1e-6;
        let col = self.times.iter().map(|t| {
            (self.predict(self.log_tau_s + h, *t) - self.predict(self.log_tau_s - h, *t))
                / (2.0 * h)
        });
        let m = DMatrix::from_iterator(self.times.len(), 1, col);
        Some(nalgebra::Matrix::<f64, Dyn, U1, _>::from_column_slice(
            m.as_slice(),
        ))
    }
}

/// A numerical transient and its P34 fit.
struct TransientFit {
    /// ā_s
    steady: f64,
    /// fitted τ_s/τ
    tau_fit: f64,
    /// max |ā − ā_P34(τ_s = τ ā_s²)| / ā_s
    max_dev: f64,
    times: Vec<f64>,
    abar: Vec<f64>,
}

/// Numerical transient at `pe0` from `ratio · ā_s`, sampled over `duration_bar`.
fn transient(m: &NumericalModel, pe0: f64, ratio: f64, duration_bar: f64) -> Option<TransientFit> {
    let steady = m.steady(pe0).ok()?.abar;
    let initial = ratio * steady;
    let times: Vec<f64> = (0..=200).map(|i| duration_bar * i as f64 / 200.0).collect();
    let Evolution { abar, .. } =
        evolve(m, initial, pe0, &times, &IntegratorConfig::default()).ok()?;
    let problem = RelaxationFit {
        times: &times,
        abar: &abar,
        steady,
        initial,
        log_tau_s: (steady * steady).ln(),
    };
    let predicted = problem.log_tau_s;
    let max_dev = times
        .iter()
        .zip(&abar)
        .map(|(t, a)| (problem.predict(predicted, *t) - a).abs() / steady)
        .fold(0.0, f64::max);
    let (fitted, _report) = LevenbergMarquardt::new().minimize(problem);
    let tau_fit = fitted.log_tau_s.exp();
    Some(TransientFit {
        steady,
        tau_fit,
        max_dev,
        times,
        abar,
    })
}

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
            let (mut best_pe, mut best) = (0.0, 0.0);
            let mut pe = 1.0;
            while pe <= 30.0 {
                let f = m.steady(pe).unwrap().friction_ratio.expect("SI friction");
                if f > best {
                    best = f;
                    best_pe = pe;
                }
                pe += 0.05;
            }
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
        let h = 1e-5 * s.abar;
        let up = m.rate(s.abar + h, pe).unwrap().abar_dot;
        let down = m.rate(s.abar - h, pe).unwrap().abar_dot;
        let slope = (up - down) / (2.0 * h);
        let tau_lin = -1.0 / slope;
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
