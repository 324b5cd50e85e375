//! The stiction map (MODEL.md section 8): after a static hold of `t_sta` a friction
//! peak (overshoot) appears iff the contact grew larger than its steady sliding size,
//! `a(t_sta) > a_s`, i.e. iff `t_sta > t_c(Pe0) = τ [artanh(ā_s²) − ā_s²]`; none is
//! possible for `Pe0 ≤ 1` (`ā_s = 1`). The peak height is
//! `F_peak/F_s ≈ (a(t_sta)/a_s)^{9/2}` (P38–P39).

use crate::Interrupt;
use serde::Serialize;

use crate::free::{FreeModel, FreeState};
use crate::interfacial::{mixed_friction_ratio, InterfacialError, InterfacialFriction};
use crate::model::ModelError;
use crate::numerical::NumericalModel;
use crate::physics::approximate::approximate_friction_ratio;
use crate::physics::circular::{indentation_radius, indentation_time};
use crate::physics::parameters::ContactSetup;

/// Where friction peaks appear at one Péclet number, all reduced (`t̄ = t/τ`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StictionPoint {
    /// Péclet number `Pe0`.
    pub pe0: f64,
    /// Steady sliding radius `ā_s`.
    pub steady_abar: f64,
    /// Steady contact asymmetry ζ.
    pub zeta: f64,
    /// Steady `Ft/F`.
    pub steady_friction_ratio: f64,
    /// Critical static time `t_c/τ`; `None` when no peak is possible (`ā_s ≥ 1`).
    pub critical_static_time_bar: Option<f64>,
    /// The static time asked about, `t_sta/τ`.
    pub static_time_bar: Option<f64>,
    /// Radius at the start of sliding, `ā(t_sta)`.
    pub initial_abar: Option<f64>,
    /// Whether that static time gives a friction peak.
    pub peak: Option<bool>,
    /// Peak height of the approximate law, `(a(t_sta)/a_s)^{9/2}` (1 if no peak).
    pub peak_over_steady: Option<f64>,
    /// Peak height from the numerical model's friction at `a(t_sta)` over its steady
    /// friction (includes the shape factors `A` and `I`); `None` where that state has
    /// no admissible shape.
    pub peak_over_steady_model: Option<f64>,
}

/// The critical static time `t_c/τ = artanh(ā_s²) − ā_s²` (MODEL.md §8): a hold
/// longer than that leaves the contact larger than its steady sliding radius `ā_s`,
/// so sliding starts with a friction peak. `None` when `ā_s ≥ 1` (Pe0 ≤ 1): no peak
/// is possible.
pub fn critical_static_time_bar(steady_abar: f64) -> Option<f64> {
    (steady_abar < 1.0).then(|| indentation_time(steady_abar))
}

/// The stiction point at `pe0`, and with `static_time_bar = t_sta/τ` the predicted
/// peak after that hold.
pub fn stiction_point(
    model: &NumericalModel,
    pe0: f64,
    static_time_bar: Option<f64>,
) -> Result<StictionPoint, ModelError> {
    let steady = model.steady(pe0)?;
    point_from(
        pe0,
        (steady.abar, steady.zeta, steady.friction_ratio),
        static_time_bar,
        approximate_friction_ratio,
        |a_i| model.rate(a_i, pe0).ok().map(|r| r.friction_ratio),
    )
}

/// [`stiction_point`] with the free-contact-line model (MODEL.md §10); `zeta` is the
/// rear radius `ρ̄(π)` of the steady line.
pub fn stiction_point_free(
    model: &crate::free::FreeModel,
    pe0: f64,
    static_time_bar: Option<f64>,
) -> Result<StictionPoint, ModelError> {
    let steady = model.steady(pe0)?;
    point_from(
        pe0,
        (steady.abar, steady.rear_rho(), steady.friction_ratio),
        static_time_bar,
        approximate_friction_ratio,
        |a_i| {
            model
                .rate_from(a_i, pe0, None)
                .ok()
                .map(|r| r.friction_ratio)
        },
    )
}

/// The stiction map of the free-contact-line model (see [`stiction_point_free`]).
pub fn stiction_map_free(
    model: &crate::free::FreeModel,
    pe0: &[f64],
    static_time_bar: Option<f64>,
    progress: &(dyn Fn() + Sync),
) -> Vec<Result<StictionPoint, ModelError>> {
    use rayon::prelude::*;
    pe0.par_iter()
        .map(|&p| {
            let r = stiction_point_free(model, p, static_time_bar);
            progress();
            r
        })
        .collect()
}

/// A steady solver for a stiction map with the friction law of MODEL.md §11: the
/// SI model or the free contact line.
#[derive(Debug, Clone, Copy)]
pub enum StictionModel<'a> {
    /// The numerical model of §7.
    Numerical(&'a NumericalModel),
    /// The free contact line of §10.
    Free(&'a crate::free::FreeModel),
}

impl StictionModel<'_> {
    /// Steady `(ā_s, ζ or ρ̄(π), Ft/F, A/A0)`.
    fn steady(&self, pe0: f64) -> Result<(f64, f64, f64, f64), ModelError> {
        Ok(match self {
            StictionModel::Numerical(m) => {
                let s = m.steady(pe0)?;
                (s.abar, s.zeta, s.friction_ratio, s.area_ratio)
            }
            StictionModel::Free(m) => {
                let s = m.steady(pe0)?;
                (s.abar, s.rear_rho(), s.friction_ratio, s.area_ratio)
            }
        })
    }

    /// `(Ft/F, A/A0)` of the instantaneous state at `abar`, if admissible.
    fn rate(&self, abar: f64, pe0: f64) -> Option<(f64, f64)> {
        match self {
            StictionModel::Numerical(m) => m
                .rate(abar, pe0)
                .ok()
                .map(|r| (r.friction_ratio, r.area_ratio)),
            StictionModel::Free(m) => m
                .rate_from(abar, pe0, None)
                .ok()
                .map(|r| (r.friction_ratio, r.area_ratio)),
        }
    }
}

/// The stiction map with the friction law `Ft = c · Ft_poro + A τ_i(v)` of MODEL.md
/// §11 on the film, probe and load of `setup` (each `Pe0` is a velocity there):
/// `steady_friction_ratio` and `peak_over_steady_model` use the whole law with the
/// model's areas, and `peak_over_steady` is the mixed approximate law
/// `(1 − s)(a/a_s)^{9/2} + s (a/a_s)²`, `s = A_s τ_i / F_s` the interfacial share of
/// the steady friction. Refused when `τ_i < 0` at one of the velocities. With the
/// default law the points are those of [`stiction_map`] / [`stiction_map_free`].
pub fn stiction_map_with_friction(
    model: StictionModel<'_>,
    pe0: &[f64],
    static_time_bar: Option<f64>,
    friction: &InterfacialFriction,
    setup: &ContactSetup,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Result<StictionPoint, ModelError>>, InterfacialError> {
    use rayon::prelude::*;
    let scales = setup.scales();
    let velocities: Vec<f64> = pe0.iter().map(|p| scales.velocity_for_peclet(*p)).collect();
    friction.check_velocities(&velocities)?;
    let load = setup.load_n();
    let area0 = std::f64::consts::PI * scales.a0_m * scales.a0_m;
    Ok(pe0
        .par_iter()
        .zip(&velocities)
        .map(|(&p, &v)| {
            let whole =
                |(ratio, area): (f64, f64)| friction.friction_ratio(ratio, area * area0, v, load);
            let r = model.steady(p).and_then(|(a_s, zeta, ratio, area)| {
                let steady = whole((ratio, area));
                let share = if steady > 0.0 {
                    area * area0 * friction.stress_at(v) / load / steady
                } else {
                    0.0
                };
                point_from(
                    p,
                    (a_s, zeta, steady),
                    static_time_bar,
                    |x| mixed_friction_ratio(share, x),
                    |a_i| model.rate(a_i, p).map(whole),
                )
            });
            progress();
            r
        })
        .collect())
}

fn point_from(
    pe0: f64,
    (a_s, zeta, steady_friction): (f64, f64, f64),
    static_time_bar: Option<f64>,
    approximate_peak: impl Fn(f64) -> f64,
    rate_friction: impl Fn(f64) -> Option<f64>,
) -> Result<StictionPoint, ModelError> {
    let critical = critical_static_time_bar(a_s);
    let mut point = StictionPoint {
        pe0,
        steady_abar: a_s,
        zeta,
        steady_friction_ratio: steady_friction,
        critical_static_time_bar: critical,
        static_time_bar,
        initial_abar: None,
        peak: None,
        peak_over_steady: None,
        peak_over_steady_model: None,
    };
    if let Some(t) = static_time_bar {
        let a_i = indentation_radius(t)?;
        let peak = a_i > a_s;
        point.initial_abar = Some(a_i);
        point.peak = Some(peak);
        point.peak_over_steady = Some(if peak {
            approximate_peak(a_i / a_s)
        } else {
            1.0
        });
        point.peak_over_steady_model = if peak {
            rate_friction(a_i).map(|f| f / steady_friction)
        } else {
            Some(1.0)
        };
    }
    Ok(point)
}

/// Points per warm-started chain of a sweep. Fixed (not derived from the number of
/// threads) so that a sweep gives the same bits on any machine.
const SWEEP_CHAIN: usize = 8;

/// Steady solutions over a list of Péclet numbers, returned in the order given.
///
/// Deterministic: the values are sorted, cut into fixed chains of 8
/// points solved in parallel (rayon), and within a chain each solve is warm-started
/// from the previous one ([`NumericalModel::steady_from`]), which is what makes a
/// sweep cheap. The answers therefore depend on the set of values only — not on
/// their order, the number of threads or earlier calls — and differ from cold
/// solves within the ζ root tolerance. `progress` is called once per finished point
/// (from worker threads).
pub fn steady_sweep(
    model: &NumericalModel,
    pe0: &[f64],
    progress: &(dyn Fn() + Sync),
) -> Vec<Result<crate::numerical::SteadyState, ModelError>> {
    steady_sweep_with(model, pe0, progress, &Interrupt::default())
}

/// [`steady_sweep`] that stops early once `interrupt` is triggered: chains not yet
/// started are skipped and their points are `Err(ModelError::Interrupted)` (a
/// chain in progress finishes its current point). Untriggered, the results are
/// those of [`steady_sweep`], bit for bit.
pub fn steady_sweep_with(
    model: &NumericalModel,
    pe0: &[f64],
    progress: &(dyn Fn() + Sync),
    interrupt: &Interrupt,
) -> Vec<Result<crate::numerical::SteadyState, ModelError>> {
    chained_sweep(
        pe0,
        SWEEP_CHAIN,
        |p, hint| model.steady_from(p, hint).map_err(ModelError::from),
        progress,
        interrupt,
    )
}

/// Points per warm-started chain of a free-line sweep ([`free_steady_sweep`]). Fixed,
/// as [`SWEEP_CHAIN`]; longer, because the first point of a chain is a cold solve
/// (continuation from the circle, 50–200 ms) and a warm one a few milliseconds.
const FREE_SWEEP_CHAIN: usize = 25;

/// Steady states of the free-line model (MODEL.md §10) over a list of Péclet
/// numbers, returned in the order given: the values are sorted and cut into fixed
/// chains of 25, solved in parallel (rayon), each solve within a chain warm-started
/// from the previous state when it is near ([`FreeModel::steady_from`]). The answers
/// depend on the set of values only — not on their order or the number of threads.
/// `progress` is called once per finished point (from worker threads). Once
/// `interrupt` is triggered, points not yet started are
/// `Err(ModelError::Interrupted)` (pass `&Interrupt::default()` for none).
pub fn free_steady_sweep(
    model: &FreeModel,
    pe0: &[f64],
    progress: &(dyn Fn() + Sync),
    interrupt: &Interrupt,
) -> Vec<Result<FreeState, ModelError>> {
    chained_sweep(
        pe0,
        FREE_SWEEP_CHAIN,
        |p, hint: Option<&FreeState>| {
            // A far hint costs more than it saves (and may lead astray).
            let hint = hint.filter(|s| (s.pe0 - p).abs() <= 0.5 * p.max(1.0));
            model.steady_from(p, hint).map_err(ModelError::from)
        },
        progress,
        interrupt,
    )
}

/// A sweep in warm-started chains: the values sorted, cut into chains of `chain`
/// points solved in parallel, each point of a chain started from the previous
/// success (`solve(value, hint)`). The bits depend on the set of values and on
/// `chain` only, never on scheduling.
fn chained_sweep<S: Clone + Send, F: Fn(f64, Option<&S>) -> Result<S, ModelError> + Sync>(
    pe0: &[f64],
    chain: usize,
    solve: F,
    progress: &(dyn Fn() + Sync),
    interrupt: &Interrupt,
) -> Vec<Result<S, ModelError>> {
    use rayon::prelude::*;
    let mut order: Vec<usize> = (0..pe0.len()).collect();
    order.sort_by(|&i, &j| pe0[i].total_cmp(&pe0[j]).then(i.cmp(&j)));
    let sorted: Vec<Result<S, ModelError>> = order
        .par_chunks(chain)
        .flat_map_iter(|chain| {
            let mut hint: Option<S> = None;
            chain
                .iter()
                .map(|&i| {
                    if interrupt.is_triggered() {
                        return Err(ModelError::Interrupted);
                    }
                    let r = solve(pe0[i], hint.as_ref());
                    if let Ok(s) = &r {
                        hint = Some(s.clone());
                    }
                    progress();
                    r
                })
                .collect::<Vec<_>>()
        })
        .collect();
    let mut out: Vec<Option<Result<S, ModelError>>> = (0..pe0.len()).map(|_| None).collect();
    for (&i, r) in order.iter().zip(sorted) {
        out[i] = Some(r);
    }
    out.into_iter()
        .map(|r| r.expect("every index is filled once"))
        .collect()
}

/// The stiction map over a list of Péclet numbers (see [`stiction_point`]).
pub fn stiction_map(
    model: &NumericalModel,
    pe0: &[f64],
    static_time_bar: Option<f64>,
    progress: &(dyn Fn() + Sync),
) -> Vec<Result<StictionPoint, ModelError>> {
    stiction_map_with(model, pe0, static_time_bar, progress, &Interrupt::default())
}

/// [`stiction_map`] that stops early once `interrupt` is triggered: points not yet
/// started are `Err(ModelError::Interrupted)`. Untriggered, the results are those
/// of [`stiction_map`] (every point is independent).
pub fn stiction_map_with(
    model: &NumericalModel,
    pe0: &[f64],
    static_time_bar: Option<f64>,
    progress: &(dyn Fn() + Sync),
    interrupt: &Interrupt,
) -> Vec<Result<StictionPoint, ModelError>> {
    use rayon::prelude::*;
    pe0.par_iter()
        .map(|&p| {
            if interrupt.is_triggered() {
                return Err(ModelError::Interrupted);
            }
            let r = stiction_point(model, p, static_time_bar);
            progress();
            r
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerical::NumericalConfig;

    #[test]
    fn interruptible_sweeps_equal_the_plain_ones_and_stop_when_triggered() {
        let m = NumericalModel::new(NumericalConfig::default()).unwrap();
        let pe0: Vec<f64> = (0..40).map(|k| 0.5 + 0.3 * k as f64).collect();
        let token = Interrupt::new();
        assert_eq!(
            steady_sweep_with(&m, &pe0, &|| {}, &token),
            steady_sweep(&m, &pe0, &|| {})
        );
        assert_eq!(
            stiction_map_with(&m, &pe0, Some(3.0), &|| {}, &token),
            stiction_map(&m, &pe0, Some(3.0), &|| {})
        );
        token.trigger();
        let stopped = steady_sweep_with(&m, &pe0, &|| {}, &token);
        assert!(stopped
            .iter()
            .all(|r| matches!(r, Err(ModelError::Interrupted))));
        let stopped = stiction_map_with(&m, &pe0, None, &|| {}, &token);
        assert!(stopped
            .iter()
            .all(|r| matches!(r, Err(ModelError::Interrupted))));
    }

    #[test]
    fn the_default_friction_law_gives_the_plain_map_and_a_stress_lowers_the_peak() {
        let m = NumericalModel::new(NumericalConfig::default()).unwrap();
        let setup = ContactSetup::paper_default();
        let pe0 = [0.5, 3.0, 6.0, 9.0];
        let plain = stiction_map(&m, &pe0, Some(3.0), &|| {});
        let map = |law: &InterfacialFriction, t: Option<f64>| {
            stiction_map_with_friction(StictionModel::Numerical(&m), &pe0, t, law, &setup, &|| {})
        };
        assert_eq!(
            plain,
            map(&InterfacialFriction::default(), Some(3.0)).unwrap()
        );
        let law = InterfacialFriction::new(1.0, 1e6, 0.0, 1e-6).unwrap();
        let mixed = map(&law, Some(3.0)).unwrap();
        for (p, q) in plain.iter().zip(&mixed) {
            let (p, q) = (p.as_ref().unwrap(), q.as_ref().unwrap());
            assert!(q.steady_friction_ratio > p.steady_friction_ratio);
            if p.peak == Some(true) {
                // a² grows more slowly than a^{9/2}: a smaller peak
                assert!(q.peak_over_steady.unwrap() < p.peak_over_steady.unwrap());
                assert!(q.peak_over_steady.unwrap() > 1.0);
                if let (Some(pm), Some(qm)) = (p.peak_over_steady_model, q.peak_over_steady_model) {
                    assert!(qm < pm);
                }
            }
        }
        let negative = InterfacialFriction::new(1.0, 0.0, 1e3, 1e-3).unwrap();
        assert!(map(&negative, None).is_err());
    }

    #[test]
    fn no_peak_below_pe_one_and_a_critical_time_above() {
        let m = NumericalModel::new(NumericalConfig::default()).unwrap();
        let low = stiction_point(&m, 0.8, Some(10.0)).unwrap();
        assert_eq!(low.critical_static_time_bar, None);
        assert_eq!(low.peak, Some(false));
        let high = stiction_point(&m, 6.0, Some(3.0)).unwrap();
        let tc = high.critical_static_time_bar.unwrap();
        // a(t_c) = a_s by construction
        let a_c = crate::physics::circular::indentation_radius(tc).unwrap();
        assert!((a_c - high.steady_abar).abs() < 1e-12);
        assert_eq!(high.peak, Some(3.0 > tc));
        assert!(high.peak_over_steady.unwrap() > 1.0);
        // the map is ordered like its input
        let pe = [0.5, 2.0, 6.0];
        let map = stiction_map(&m, &pe, None, &|| {});
        for (p, r) in pe.iter().zip(&map) {
            assert_eq!(r.as_ref().unwrap().pe0, *p);
        }
    }
}
