//! The sliding-transient fit of the relaxation law P34 (MODEL.md §6): `a_s`,
//! `τ_s` and `a_ini`.

use super::*;
/// What is known about a sliding transient besides the data.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct TransientOptions {
    /// Fix the initial radius `a_ini` instead of fitting it, m.
    pub initial_radius_m: Option<f64>,
    /// Poroelastic time τ of the film at this load (with `a0`: adds `τ a_s²/a0²`), s.
    pub tau_s: Option<f64>,
    /// Equilibrium radius `a0` at this load, m.
    pub a0_m: Option<f64>,
}

/// `a(t) = a_s · ã(t/τ_s)` with `ã` the solution of P34 from `ã_ini = a_ini/a_s`;
/// internal parameters `q = [ln a_s, ln τ_s, ln a_ini]` (the last one unless fixed).
pub(super) struct TransientProblem<'a> {
    pub(super) t: &'a [f64],
    pub(super) a: &'a [f64],
    /// Per-point residual scale (see [`point_scales`]).
    pub(super) scales: Vec<f64>,
    pub(super) fixed_initial: Option<f64>,
}

impl TransientProblem<'_> {
    fn unpack(&self, q: &[f64]) -> (f64, f64, f64) {
        (
            q[0].exp(),
            q[1].exp(),
            self.fixed_initial.unwrap_or_else(|| q[2].exp()),
        )
    }

    fn model(&self, q: &[f64]) -> Option<Vec<f64>> {
        let (a_s, tau_s, a_ini) = self.unpack(q);
        if !(a_s.is_finite() && tau_s.is_finite() && a_ini.is_finite()) {
            return None;
        }
        let xi = a_ini / a_s;
        self.t
            .iter()
            .map(|&t| Some(a_s * approximate_radius_ratio(xi, (t / tau_s).max(0.0)).ok()?))
            .collect()
    }
}

impl Residuals for TransientProblem<'_> {
    fn residuals(&self, q: &[f64]) -> Option<Vec<f64>> {
        Some(
            self.model(q)?
                .iter()
                .zip(self.a)
                .zip(&self.scales)
                .map(|((m, y), s)| (m - y) / s)
                .collect(),
        )
    }

    /// Implicit differentiation of `H(x) = H(x_i) + t/τ_s` (x = ã², H the
    /// indentation potential, `H'(x) = x²/(1 − x²)`).
    fn jacobian(&self, q: &[f64]) -> Option<nalgebra::DMatrix<f64>> {
        let (a_s, tau_s, a_ini) = self.unpack(q);
        let m = self.model(q)?;
        let xi = (a_ini / a_s).powi(2);
        let p = q.len();
        let mut jac = nalgebra::DMatrix::zeros(self.t.len(), p);
        for (i, (&t, &am)) in self.t.iter().zip(&m).enumerate() {
            let x = (am / a_s).powi(2);
            // 1/H'(x) = (1 − x²)/x²; H'(x_i)/H'(x)
            let inv_h = (1.0 - x * x) / (x * x);
            let ratio = if (1.0 - xi * xi).abs() > 0.0 {
                xi * xi / (1.0 - xi * xi) * inv_h
            } else {
                1.0
            };
            let da_dx = a_s / (2.0 * x.sqrt());
            let tt = (t / tau_s).max(0.0);
            jac[(i, 0)] = am + da_dx * ratio * (-2.0 * xi);
            jac[(i, 1)] = da_dx * (-tt * inv_h);
            if p > 2 {
                jac[(i, 2)] = da_dx * ratio * 2.0 * xi;
            }
        }
        for (mut row, s) in jac.row_iter_mut().zip(&self.scales) {
            row /= *s;
        }
        jac.iter().all(|v| v.is_finite()).then_some(jac)
    }
}

/// Fit a sliding transient `a(t_sli)` with the relaxation law P34 (MODEL.md §6):
/// steady radius `a_s`, relaxation time `τ_s` and initial radius `a_ini` (fixed if
/// given). With τ and a0, adds the prediction `τ a_s²/a0²` of §6. Points before
/// sliding starts (`t < 0`) are ignored.
pub fn fit_transient(series: &Series, options: &TransientOptions) -> Result<FitReport, FitError> {
    let a_all = radius_of(series)?;
    let (t, a): (Vec<f64>, Vec<f64>) = series
        .time_s
        .iter()
        .zip(a_all)
        .filter(|(t, _)| **t >= 0.0)
        .map(|(t, a)| (*t, *a))
        .unzip();
    let p = if options.initial_radius_m.is_some() {
        2
    } else {
        3
    };
    require_points(&series.file, t.len(), p)?;
    if a.iter().any(|v| *v <= 0.0) {
        return Err(FitError::Input {
            file: series.file.clone(),
            message: "contact radii must be positive during sliding".into(),
        });
    }
    if let Some(ai) = options.initial_radius_m {
        positive("initial radius", ai)?;
    }
    let n = t.len();
    let tail = (n / 10).max(3).min(n);
    let a_s0 = a[n - tail..].iter().sum::<f64>() / tail as f64;
    let a_ini0 = options.initial_radius_m.unwrap_or(a[0]);
    let amax = a.iter().copied().fold(f64::MIN, f64::max);
    // the scales of the points kept (t >= 0)
    let scales: Vec<f64> = point_scales(series, amax)?
        .into_iter()
        .zip(&series.time_s)
        .filter(|(_, t)| **t >= 0.0)
        .map(|(s, _)| s)
        .collect();
    let problem = TransientProblem {
        t: &t,
        a: &a,
        scales,
        fixed_initial: options.initial_radius_m,
    };
    let span = t[n - 1] - t[0];
    let starts = [0.02, 0.05, 0.1, 0.2, 0.4, 0.8, 1.5].map(|frac| {
        let mut q = vec![a_s0.ln(), (span * frac).max(1e-300).ln()];
        if options.initial_radius_m.is_none() {
            q.push(a_ini0.ln());
        }
        q
    });
    let q0 = best_start(starts, |q| problem.residuals(q))?;
    let fixed = options.initial_radius_m;
    let display = move |q: &[f64]| {
        format!(
            "a_s = {:.6e} m, tau_s = {:.6e} s, a_ini = {:.6e} m",
            q[0].exp(),
            q[1].exp(),
            fixed.unwrap_or_else(|| q.get(2).map_or(f64::NAN, |v| v.exp()))
        )
    };
    let names = ["a_s", "tau_s", "a_ini"];
    let sol = solve(&problem, &q0, 200 * (p + 1), &display, &names[..p])?;
    let (a_s, tau_s, a_ini) = problem.unpack(&sol.q);
    let mut estimates = EstimateSet::new(&sol);
    estimates.push(Parameter::SteadyRadius, a_s, &[a_s], true);
    estimates.push(Parameter::RelaxationTime, tau_s, &[0.0, tau_s], true);
    let mut start = vec![
        (Parameter::SteadyRadius, q0[0].exp()),
        (Parameter::RelaxationTime, q0[1].exp()),
    ];
    if p == 3 {
        estimates.push(Parameter::InitialRadius, a_ini, &[0.0, 0.0, a_ini], true);
        start.push((Parameter::InitialRadius, q0[2].exp()));
    } else {
        estimates.push_fixed(Parameter::InitialRadius, a_ini);
    }
    let mut report = finish(
        "transient",
        &sol,
        estimates.finish(),
        start,
        vec![DataWindow::of(&series.file, &t)],
        "m",
        &series.file,
        "a_m",
        &t,
        &a,
        &problem.scales,
    )?;
    let kind = if a_ini > a_s {
        "overshoot"
    } else {
        "undershoot"
    };
    report
        .extra
        .insert("transient".into(), Extra::Text(kind.into()));
    if let (Some(tau), Some(a0)) = (options.tau_s, options.a0_m) {
        let predicted = relaxation_time(tau, a_s / a0);
        report.extra.insert(
            "predicted_relaxation_time_s".into(),
            Extra::Number(predicted),
        );
        report.extra.insert(
            "relaxation_time_over_predicted".into(),
            Extra::Number(tau_s / predicted),
        );
    }
    report.context = FitContext {
        inputs: FitInputs::Transient(*options),
        data: vec![DataSource::of(series)],
    };
    Ok(report)
}
