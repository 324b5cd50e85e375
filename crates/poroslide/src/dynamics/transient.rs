//! Transient evolution of the reduced contact radius at constant load and velocity:
//! `dā/dt̄ = ā̇(ā; Pe0)` (MODEL.md section 7, "Transient sliding").
//!
//! Models with a closed form (circular, approximate) are propagated exactly. For the
//! others the relaxation towards the steady radius is a quadrature of `dt̄ = dā/ā̇`
//! (`relaxation.rs`, [`TransientMethod::Quadrature`], 2–3 times fewer evaluations of
//! the rate); where that does not apply, or on request
//! ([`TransientMethod::RungeKutta`]), they are integrated with Verner's adaptive 6(5)
//! Runge–Kutta pair (RKV65e of the `differential-equations` crate) and its dense
//! output. From first contact (`ā = 0`, where the rate is
//! singular) the circular indentation law is used up to the radius where the model
//! stops being circular ([`ContactModel::circular_below`]).

use std::cell::{Cell, RefCell};

use differential_equations::{
    error::Error as OdeError,
    interpolate::Interpolation,
    methods::{Adaptive, ExplicitRungeKutta, Ordinary},
    ode::{OrdinaryNumericalMethod, ODE},
    status::Status,
};
use serde::{Deserialize, Serialize};

pub use crate::dynamics::integrator::{IntegratorConfig, TransientMethod};
use crate::dynamics::relaxation::{relax, RateSource, Relaxation};
use crate::model::{ContactModel, ModelError, RateWorkspace};
use crate::physics::circular::{indentation_radius_from, indentation_time_between};

/// Counters of one evolution.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct IntegrationStats {
    /// Right-hand-side evaluations of the ODE (0 for closed forms).
    pub rhs_evaluations: usize,
    /// Samples given by a closed form.
    pub closed_form_samples: usize,
    /// Samples given by the ODE integrator (quadrature or Runge–Kutta).
    pub integrated_samples: usize,
    /// Accepted panels of the relaxation quadrature (0 when Runge–Kutta integrated).
    pub quadrature_panels: usize,
}

impl std::ops::AddAssign for IntegrationStats {
    fn add_assign(&mut self, o: Self) {
        self.rhs_evaluations += o.rhs_evaluations;
        self.closed_form_samples += o.closed_form_samples;
        self.integrated_samples += o.integrated_samples;
        self.quadrature_panels += o.quadrature_panels;
    }
}

/// The result of [`evolve`]: the reduced radius at each requested time and how it
/// was obtained.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evolution {
    /// `ā` at each requested reduced time.
    pub abar: Vec<f64>,
    /// Counters (closed-form and integrated samples, right-hand-side evaluations).
    pub stats: IntegrationStats,
}

/// Reduced radius at each of the reduced times `t_bar` (offsets from the start,
/// non-decreasing, ≥ 0), starting from `abar_start ≥ 0` at constant `pe0`.
///
/// ```
/// use poroslide::{dynamics::transient::evolve, model::CircularModel, dynamics::transient::IntegratorConfig};
/// // indentation from first contact (P30): ā(t̄) rises towards 1
/// let run = evolve(&CircularModel, 0.0, 0.0, &[0.1, 1.0, 10.0], &IntegratorConfig::default())
///     .unwrap();
/// assert!(run.abar[0] < run.abar[1] && run.abar[1] < run.abar[2] && run.abar[2] < 1.0);
/// assert_eq!(run.stats.rhs_evaluations, 0); // a closed form, no integration
/// ```
pub fn evolve(
    model: &dyn ContactModel,
    abar_start: f64,
    pe0: f64,
    t_bar: &[f64],
    config: &IntegratorConfig,
) -> Result<Evolution, ModelError> {
    evolve_samples(model, abar_start, pe0, t_bar, config)
        .map(|(abar, stats)| Evolution { abar, stats })
}

fn evolve_samples(
    model: &dyn ContactModel,
    abar_start: f64,
    pe0: f64,
    t_bar: &[f64],
    config: &IntegratorConfig,
) -> Result<(Vec<f64>, IntegrationStats), ModelError> {
    let mut stats = IntegrationStats::default();
    if t_bar.is_empty() {
        return Ok((Vec::new(), stats));
    }
    if config.use_closed_forms {
        if let Some(first) = model.propagate(abar_start, pe0, t_bar[0]) {
            let mut out = Vec::with_capacity(t_bar.len());
            out.push(first?);
            for &t in &t_bar[1..] {
                out.push(model.propagate(abar_start, pe0, t).expect("same model")?);
            }
            stats.closed_form_samples = t_bar.len();
            return Ok((out, stats));
        }
    }
    // Phase 1: exactly circular below `circular_below` (needed to leave ā = 0).
    let limit = model.circular_below(pe0);
    // a sample's radius, once one of the phases has computed it
    let mut out: Vec<Option<f64>> = vec![None; t_bar.len()];
    let mut ode_start_abar = abar_start;
    let mut ode_start_time = 0.0;
    let starts_singular = abar_start < 1e-3;
    // Above equilibrium the indentation law contracts towards 1: if the start is
    // still circular, the whole path is.
    if config.use_closed_forms && abar_start >= 1.0 && abar_start <= limit {
        let mut out = Vec::with_capacity(t_bar.len());
        for &t in t_bar {
            out.push(indentation_radius_from(abar_start, t)?);
        }
        stats.closed_form_samples = t_bar.len();
        return Ok((out, stats));
    }
    let done = |out: Vec<Option<f64>>, stats| {
        let abar: Option<Vec<f64>> = out.into_iter().collect();
        abar.map(|a| (a, stats))
            .ok_or_else(|| ModelError::Integration {
                pe0,
                abar: abar_start,
                reason: "a sample time was left without a radius".into(),
            })
    };
    if (config.use_closed_forms || starts_singular) && abar_start < limit.min(1.0) {
        let switch = if limit >= 1.0 { f64::INFINITY } else { limit };
        let time_to_switch = if switch.is_finite() {
            indentation_time_between(abar_start, switch).unwrap_or(f64::INFINITY)
        } else {
            f64::INFINITY
        };
        for (o, &t) in out.iter_mut().zip(t_bar) {
            if t <= time_to_switch {
                *o = Some(indentation_radius_from(abar_start, t)?);
                stats.closed_form_samples += 1;
            }
        }
        if time_to_switch.is_infinite() {
            return done(out, stats);
        }
        ode_start_abar = switch;
        ode_start_time = time_to_switch;
    } else if starts_singular {
        return Err(ModelError::InvalidState {
            abar: abar_start,
            pe0,
        });
    }
    // Phase 2: adaptive ODE integration of the model's rate.
    let pending: Vec<(usize, f64)> = t_bar
        .iter()
        .enumerate()
        .filter(|(i, _)| out[*i].is_none())
        .map(|(i, &t)| (i, t - ode_start_time))
        .collect();
    if pending.is_empty() {
        return done(out, stats);
    }
    let mut eval_times: Vec<f64> = Vec::with_capacity(pending.len());
    let mut at_start = Vec::new();
    for &(i, dt) in &pending {
        if dt <= 0.0 {
            at_start.push(i);
        } else {
            eval_times.push(dt);
        }
    }
    for i in at_start {
        out[i] = Some(ode_start_abar);
        stats.integrated_samples += 1;
    }
    if eval_times.is_empty() {
        return done(out, stats);
    }
    // Both methods take strictly increasing output times: integrate the distinct ones.
    let mut distinct = eval_times.clone();
    distinct.dedup();
    let (distinct_values, rhs_evaluations, panels) =
        integrate(model, ode_start_abar, pe0, &distinct, config)?;
    stats.quadrature_panels += panels;
    let mut values = Vec::with_capacity(eval_times.len());
    let mut j = 0;
    for &t in &eval_times {
        while distinct[j] < t {
            j += 1;
        }
        values.push(distinct_values[j]);
    }
    stats.rhs_evaluations += rhs_evaluations;
    let mut k = 0;
    for &(i, dt) in &pending {
        if dt > 0.0 {
            out[i] = Some(values[k]);
            k += 1;
            stats.integrated_samples += 1;
        }
    }
    done(out, stats)
}

/// `ā` at the strictly positive, increasing `times` from `abar0` at `t̄ = 0`: by the
/// relaxation quadrature where it applies and is asked for, else by Runge–Kutta; with
/// the rate evaluations of both and the quadrature's panels.
fn integrate(
    model: &dyn ContactModel,
    abar0: f64,
    pe0: f64,
    times: &[f64],
    config: &IntegratorConfig,
) -> Result<(Vec<f64>, usize, usize), ModelError> {
    let mut evaluations = 0usize;
    if config.method == TransientMethod::Quadrature {
        if let Ok(steady) = model.steady_abar(pe0) {
            let mut source = ModelRate {
                model,
                pe0,
                abar0,
                // One workspace for the whole quadrature: its warm starts follow the
                // method's own (deterministic) sequence of evaluations.
                workspace: RateWorkspace::for_rates_only(),
                saved: None,
                evaluations: 0,
            };
            // A model failure at one of the quadrature's nodes is left to Runge–Kutta
            // too, which samples other radii and reports its own failure.
            let relaxed = match relax(&mut source, abar0, pe0, steady, times, config) {
                Err(ModelError::Interrupted) => return Err(ModelError::Interrupted),
                Err(_) => Relaxation::NotApplicable,
                Ok(r) => r,
            };
            evaluations = source.evaluations;
            if let Relaxation::Solved(values, panels) = relaxed {
                if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
                    return Err(ModelError::Integration {
                        pe0,
                        abar: abar0,
                        reason: format!("non-finite radius {bad}"),
                    });
                }
                return Ok((values, evaluations, panels));
            }
        }
    }
    let (values, rk_evaluations) = integrate_rate(model, abar0, pe0, times, config)?;
    Ok((values, evaluations + rk_evaluations, 0))
}

/// A model's rate for the relaxation quadrature, with its warm-start workspace.
struct ModelRate<'a> {
    model: &'a dyn ContactModel,
    pe0: f64,
    abar0: f64,
    workspace: RateWorkspace,
    saved: Option<RateWorkspace>,
    evaluations: usize,
}

impl RateSource for ModelRate<'_> {
    fn rate(&mut self, abar: f64) -> Result<f64, ModelError> {
        self.evaluations += 1;
        let pe0 = self.pe0;
        if !(abar > 0.0 && abar.is_finite()) {
            return Err(ModelError::InvalidState { abar, pe0 });
        }
        let v = self
            .model
            .rate_with(abar, pe0, &mut self.workspace)?
            .abar_dot;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(ModelError::Integration {
                pe0,
                abar: self.abar0,
                reason: format!("the model's rate is not finite ({v}) at abar = {abar}"),
            })
        }
    }

    fn save(&mut self) {
        self.saved = Some(self.workspace.clone());
    }

    fn restore(&mut self) {
        if let Some(w) = &self.saved {
            self.workspace = w.clone();
        }
    }
}

/// Consecutive rejected Runge–Kutta steps before the integration gives up (each one
/// shortens the step at least fivefold).
const MAX_REJECTED_STEPS: usize = 100;

/// `dā/dt̄ = model.rate(ā, pe0).abar_dot` as the Runge–Kutta method calls it: its
/// `diff` cannot fail, so the first model error (or non-finite rate) at a radius of
/// the domain is kept here and the rate reads 0 until the integration loop sees it
/// and stops.
struct RateOde<'a> {
    model: &'a dyn ContactModel,
    pe0: f64,
    // One workspace per integration: its warm starts follow the integrator's own
    // (deterministic) sequence of evaluations.
    workspace: RefCell<RateWorkspace>,
    evaluations: Cell<usize>,
    failure: RefCell<Option<ModelError>>,
}

impl ODE<f64, f64> for RateOde<'_> {
    fn diff(&self, _t: f64, abar: &f64, rate: &mut f64) {
        let (abar, pe0) = (*abar, self.pe0);
        if !(abar > 0.0 && abar.is_finite()) {
            // A stage of a trial step too long for the flow, beyond the domain ā > 0 (the
            // radius never reaches 0 from above: the rate diverges there). NaN fails the
            // step's error test, and the method retries a shorter one.
            *rate = f64::NAN;
            return;
        }
        self.evaluations.set(self.evaluations.get() + 1);
        let value = self
            .model
            .rate_with(abar, pe0, &mut self.workspace.borrow_mut())
            .map(|r| r.abar_dot);
        *rate = match value {
            Ok(v) if v.is_finite() => v,
            Ok(v) => {
                self.failure
                    .borrow_mut()
                    .get_or_insert(ModelError::Integration {
                        pe0,
                        abar,
                        reason: format!("the model's rate is not finite ({v}) at abar = {abar}"),
                    });
                0.0
            }
            Err(e) => {
                self.failure.borrow_mut().get_or_insert(e);
                0.0
            }
        };
    }
}

/// Integrate `dā/dt̄ = model.rate(ā, pe0).abar_dot` from `abar0` at `t̄ = 0` with
/// Verner's adaptive 6(5) pair (RKV65e of `differential-equations`: nine stages, the
/// last one the next step's first, local extrapolation, the step controlled by the
/// embedded order-5 solution) and return `ā` at the strictly positive, increasing
/// `times` from the method's own order-5 dense output (one more stage per step).
/// The crate's Dormand–Prince methods are not used: their dense outputs lose orders
/// (docs/validation.md, "Transients").
fn integrate_rate(
    model: &dyn ContactModel,
    abar0: f64,
    pe0: f64,
    times: &[f64],
    config: &IntegratorConfig,
) -> Result<(Vec<f64>, usize), ModelError> {
    let ode = RateOde {
        model,
        pe0,
        // Rates converged for this tolerance: the pair's error estimate takes a warm
        // start's scatter in the rate for a truncation error (docs/validation.md §13).
        workspace: RefCell::new(
            RateWorkspace::for_rates_only().with_relative_tolerance(config.relative_tolerance),
        ),
        evaluations: Cell::new(0),
        failure: RefCell::new(None),
    };
    let integration_error = |reason: String| ModelError::Integration {
        pe0,
        abar: abar0,
        reason,
    };
    let final_time = times[times.len() - 1];
    // The loop below is the bound on the work (it counts rejected steps too).
    let mut solver: ExplicitRungeKutta<Ordinary, Adaptive, f64, f64, 6, 9, 10> =
        ExplicitRungeKutta::rkv655e()
            .rtol(config.relative_tolerance)
            .atol(config.absolute_tolerance)
            .max_rejects(MAX_REJECTED_STEPS)
            .max_steps(usize::MAX);
    // Within this of the final time the integration has arrived: a last step that
    // short would be refused by the method (a step below 1e-14 of the previous one),
    // and the output times in the gap take the final state, which is their value to
    // rounding (|ā̇| · 64 ε t̄ ≪ the tolerances).
    let arrival_gap = 64.0 * f64::EPSILON * final_time;
    let outcome = (|| -> Result<Vec<f64>, ModelError> {
        solver
            .init(&ode, 0.0, final_time, &abar0)
            .map_err(|e| integration_error(e.to_string()))?;
        solver.set_status(Status::Solving);
        let mut values = Vec::with_capacity(times.len());
        let mut steps = 0usize;
        while values.len() < times.len() && ode.failure.borrow().is_none() {
            let remaining = final_time - solver.t();
            if remaining <= arrival_gap {
                values.resize(times.len(), *solver.y());
                break;
            }
            if steps >= config.max_steps {
                return Err(integration_error(format!(
                    "no convergence within {} steps (reached t_bar = {:.6}, asked {:.6})",
                    config.max_steps,
                    solver.t(),
                    final_time
                )));
            }
            if solver.h() > remaining {
                solver.set_h(remaining);
            }
            solver
                .step(&ode)
                .map_err(|e| integration_error(step_failure(&e)))?;
            steps += 1;
            if ode.failure.borrow().is_some() || *solver.status() == Status::RejectedStep {
                continue;
            }
            let reached = solver.t();
            while values.len() < times.len() && times[values.len()] <= reached {
                let t = times[values.len()];
                values.push(if t == reached {
                    *solver.y()
                } else {
                    solver
                        .interpolate(t)
                        .map_err(|e| integration_error(e.to_string()))?
                });
            }
        }
        Ok(values)
    })();
    if let Some(e) = ode.failure.borrow_mut().take() {
        return Err(e);
    }
    let values = outcome?;
    if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
        return Err(integration_error(format!("non-finite radius {bad}")));
    }
    Ok((values, ode.evaluations.get()))
}

/// Why the Runge–Kutta method refused a step, in this problem's terms.
fn step_failure(error: &OdeError<f64, f64>) -> String {
    match error {
        OdeError::StepSize { t, y } => format!(
            "the Runge–Kutta step fell below 1e-14 of the previous one at t_bar = {t:.6}, \
             abar = {y}"
        ),
        OdeError::Stiffness { t, y } => format!(
            "{MAX_REJECTED_STEPS} Runge–Kutta steps in a row were rejected at t_bar = {t:.6}, \
             abar = {y}"
        ),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::CircularModel;
    use crate::physics::circular::indentation_radius;

    /// The closed form of P29/P30 against an independent adaptive ODE integration of
    /// the indentation law itself (MODEL.md section 5).
    #[test]
    fn closed_form_agrees_with_ode_integration_of_p29() {
        for method in [TransientMethod::Quadrature, TransientMethod::RungeKutta] {
            closed_form_agrees_with(method);
        }
    }

    fn closed_form_agrees_with(method: TransientMethod) {
        let config = IntegratorConfig {
            use_closed_forms: false,
            ..IntegratorConfig::reference(method)
        };
        let times: Vec<f64> = (0..=60).map(|i| 0.05 * i as f64).collect();
        for &a0 in &[0.05, 0.4, 0.95, 1.05, 1.6] {
            let Evolution { abar: ode, stats } =
                evolve(&CircularModel, a0, 0.0, &times, &config).unwrap();
            assert!(stats.rhs_evaluations > 10);
            assert_eq!(
                stats.quadrature_panels > 0,
                method == TransientMethod::Quadrature,
                "{method:?}"
            );
            for (t, a) in times.iter().zip(&ode) {
                let exact = indentation_radius_from(a0, *t).unwrap();
                assert!(
                    (a - exact).abs() <= 1e-8 * exact + 1e-10,
                    "{method:?} a0={a0} t={t}: ode {a} vs closed form {exact}"
                );
            }
        }
    }

    /// MODEL.md §7 quality bar: for Pe0 ≤ 1 the numerical transient equals the
    /// closed form of §5, here integrated through the numerical model's rate.
    #[test]
    fn numerical_transient_equals_closed_form_at_low_peclet() {
        let model =
            crate::numerical::NumericalModel::new(crate::NumericalConfig::default()).unwrap();
        for method in [TransientMethod::Quadrature, TransientMethod::RungeKutta] {
            let config = IntegratorConfig {
                use_closed_forms: false,
                ..IntegratorConfig::reference(method)
            };
            let times: Vec<f64> = (0..=40).map(|i| 0.1 * i as f64).collect();
            for &(a0, pe0) in &[(0.3, 0.5), (0.7, 1.0), (0.95, 0.2)] {
                let Evolution { abar: ode, .. } = evolve(&model, a0, pe0, &times, &config).unwrap();
                for (t, a) in times.iter().zip(&ode) {
                    let exact = indentation_radius_from(a0, *t).unwrap();
                    assert!(
                        (a - exact).abs() <= 1e-8 * exact,
                        "{method:?} pe0={pe0} t={t}: {a} vs {exact}"
                    );
                }
            }
        }
    }

    /// The SI model's transients by the two methods agree to the tolerance (the
    /// quadrature against an independent Runge–Kutta integration at 1e-10).
    #[test]
    fn numerical_transients_by_quadrature_match_runge_kutta() {
        let model =
            crate::numerical::NumericalModel::new(crate::NumericalConfig::default()).unwrap();
        let times: Vec<f64> = (1..=30).map(|i| 0.2 * i as f64).collect();
        let reference_config = IntegratorConfig::reference(TransientMethod::RungeKutta);
        for &pe0 in &[3.0, 6.0] {
            let steady = model.steady(pe0).unwrap().abar;
            for &start in &[0.89 * steady, 1.04 * steady] {
                let reference = evolve(&model, start, pe0, &times, &reference_config).unwrap();
                let run = evolve(&model, start, pe0, &times, &IntegratorConfig::default()).unwrap();
                assert!(run.stats.quadrature_panels > 0);
                assert!(run.stats.rhs_evaluations < reference.stats.rhs_evaluations);
                for (a, b) in run.abar.iter().zip(&reference.abar) {
                    assert!(
                        (a - b).abs() <= 1e-7 * b,
                        "pe0 {pe0} start {start}: {a} vs {b}"
                    );
                }
            }
        }
    }

    /// A transient started below or above the steady radius ends at the steady
    /// solution of the numerical model (MODEL.md §7).
    #[test]
    fn numerical_transient_ends_at_the_steady_solution() {
        let model =
            crate::numerical::NumericalModel::new(crate::NumericalConfig::default()).unwrap();
        let config = IntegratorConfig::default();
        for &pe0 in &[3.0, 6.0] {
            let steady = model.steady(pe0).unwrap().abar;
            for &start in &[0.6 * steady, 0.89 * steady, 1.04 * steady] {
                let Evolution { abar: a, stats } =
                    evolve(&model, start, pe0, &[0.5, 20.0], &config).unwrap();
                assert!(stats.rhs_evaluations > 0);
                assert!(
                    (a[1] - steady).abs() < 1e-6 * steady,
                    "pe0={pe0} start={start}: {} vs {steady}",
                    a[1]
                );
                // monotone approach
                assert!((a[0] - steady).abs() < (start - steady).abs());
            }
        }
    }

    #[test]
    fn first_contact_uses_the_circular_law() {
        let times = [0.0, 1e-6, 0.1, 1.0, 10.0];
        let config = IntegratorConfig {
            use_closed_forms: false,
            ..IntegratorConfig::default()
        };
        let Evolution { abar: a, .. } = evolve(&CircularModel, 0.0, 0.5, &times, &config).unwrap();
        for (t, v) in times.iter().zip(&a) {
            assert!((v - indentation_radius(*t).unwrap()).abs() < 1e-12);
        }
    }
}
