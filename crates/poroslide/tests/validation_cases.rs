//! The computations behind the tables of `docs/validation.md`, once: the example
//! `validation` prints them, the golden tests of this directory (`golden.rs`)
//! compare them with the printed digits. The example includes this file by path.

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{storage::Owned, DMatrix, DVector, Dyn, U1};
use poroslide::{
    dynamics::transient::evolve, dynamics::transient::Evolution,
    dynamics::transient::IntegratorConfig, numerical::EdgeScope, numerical::NumericalModel,
    physics::circular::indentation_radius_from, physics::edge::EdgeCriterion,
    physics::parameters::PDMA_A0_AT_200MN_M, physics::parameters::PDMA_TAU_AT_200MN_S,
    NumericalConfig,
};

/// Pe0 of the paper's v = 45 µm/s experiment on the PDMA film at 200 mN.
pub const PE0_45: f64 = PDMA_TAU_AT_200MN_S * 45e-6 / PDMA_A0_AT_200MN_M;

/// The SI model with the edge criterion `(band, scope)` and the default numerics.
pub fn model(band: f64, scope: EdgeScope) -> NumericalModel {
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
pub struct TransientFit {
    /// ā_s
    pub steady: f64,
    /// fitted τ_s/τ
    pub tau_fit: f64,
    /// max |ā − ā_P34(τ_s = τ ā_s²)| / ā_s
    pub max_dev: f64,
    /// The sample times, units of τ.
    pub times: Vec<f64>,
    /// ā at `times`.
    pub abar: Vec<f64>,
}

/// Numerical transient at `pe0` from `ratio · ā_s`, sampled over `duration_bar`.
pub fn transient(
    m: &NumericalModel,
    pe0: f64,
    ratio: f64,
    duration_bar: f64,
) -> Option<TransientFit> {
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

/// The peak of the steady friction `Ft/F` over Pe0 = 1, 1.05, … ≤ 30 (accumulated
/// steps of 0.05): `(Pe0 of the peak, peak Ft/F)`.
pub fn friction_peak(m: &NumericalModel) -> (f64, f64) {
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
    (best_pe, best)
}

/// The linearised relaxation time at the steady state of `pe`, in units of τ:
/// `τ_lin/τ = −1/(dā̇/dā)` by a central difference of step `1e-5 ā_s`, with `ā_s`.
pub fn linearised_relaxation(m: &NumericalModel, pe: f64) -> (f64, f64) {
    let s = m.steady(pe).unwrap();
    let h = 1e-5 * s.abar;
    let up = m.rate(s.abar + h, pe).unwrap().abar_dot;
    let down = m.rate(s.abar - h, pe).unwrap().abar_dot;
    let slope = (up - down) / (2.0 * h);
    (s.abar, -1.0 / slope)
}
