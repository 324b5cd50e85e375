//! The stiction map (MODEL.md section 8): after a static hold of `t_sta` a friction
//! peak (overshoot) appears iff the contact grew larger than its steady sliding size,
//! `a(t_sta) > a_s`, i.e. iff `t_sta > t_c(Pe0) = τ [artanh(ā_s²) − ā_s²]`; none is
//! possible for `Pe0 ≤ 1` (`ā_s = 1`). The peak height is
//! `F_peak/F_s ≈ (a(t_sta)/a_s)^{9/2}` (P38–P39).

use crate::physics::derived;
use crate::Interrupt;
use serde::ser::{SerializeStruct, Serializer};
use serde::Serialize;

use crate::interfacial::{mixed_friction_ratio, InterfacialError, InterfacialFriction};
use crate::model::{ContactModel, ContactState, ModelError, RateWorkspace};
use crate::physics::approximate::approximate_friction_ratio;
use crate::physics::circular::{indentation_radius, indentation_time};
use crate::physics::parameters::{ContactSetup, Scales};

/// Where friction peaks appear at one Péclet number, all reduced (`t̄ = t/τ`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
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

/// One row of a stiction map on a setup: the point with the velocity, the steady
/// radius and the times in SI. Serialized flat as the columns of `poroslide
/// stiction-map`, in this order: `pe0`, `velocity_m_per_s`, `steady_abar`,
/// `steady_radius_m`, `zeta`, `steady_friction_ratio`, `critical_static_time_bar`,
/// `critical_static_time_s`, `static_time_s`, `initial_abar`, `peak`,
/// `peak_over_steady`, `peak_over_steady_model` (the point's fields and the SI
/// values beside the reduced ones; the hold is written in seconds only). `None`
/// where a value does not exist; the `Default` (zeros and `None`) serves to list
/// the columns.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StictionRow {
    /// The point's reduced values.
    pub point: StictionPoint,
    /// Sliding velocity `v = Pe0 a0/τ`, m/s.
    pub velocity_m_per_s: f64,
    /// Steady sliding radius `a_s`, m.
    pub steady_radius_m: f64,
    /// Critical static time `t_c`, s (`None`: no peak possible, Pe0 ≤ 1).
    pub critical_static_time_s: Option<f64>,
    /// The static time asked about, `t_sta`, s.
    pub static_time_s: Option<f64>,
}

impl StictionRow {
    /// The row of `point` on the setup of `scales`; `static_time_s` is the hold the
    /// map was asked about (s), as given.
    pub fn new(point: &StictionPoint, scales: &Scales, static_time_s: Option<f64>) -> Self {
        Self {
            point: *point,
            velocity_m_per_s: scales.velocity_for_peclet(point.pe0),
            steady_radius_m: point.steady_abar * scales.a0_m,
            critical_static_time_s: point.critical_static_time_bar.map(|t| t * scales.tau_s),
            static_time_s,
        }
    }
}

impl Serialize for StictionRow {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let p = &self.point;
        let mut row = serializer.serialize_struct("StictionRow", 13)?;
        row.serialize_field("pe0", &p.pe0)?;
        row.serialize_field("velocity_m_per_s", &self.velocity_m_per_s)?;
        row.serialize_field("steady_abar", &p.steady_abar)?;
        row.serialize_field("steady_radius_m", &self.steady_radius_m)?;
        row.serialize_field("zeta", &p.zeta)?;
        row.serialize_field("steady_friction_ratio", &p.steady_friction_ratio)?;
        row.serialize_field("critical_static_time_bar", &p.critical_static_time_bar)?;
        row.serialize_field("critical_static_time_s", &self.critical_static_time_s)?;
        row.serialize_field("static_time_s", &self.static_time_s)?;
        row.serialize_field("initial_abar", &p.initial_abar)?;
        row.serialize_field("peak", &p.peak)?;
        row.serialize_field("peak_over_steady", &p.peak_over_steady)?;
        row.serialize_field("peak_over_steady_model", &p.peak_over_steady_model)?;
        row.end()
    }
}

/// The critical static time `t_c/τ = artanh(ā_s²) − ā_s²` (MODEL.md §8): a hold
/// longer than that leaves the contact larger than its steady sliding radius `ā_s`,
/// so sliding starts with a friction peak. `None` when `ā_s ≥ 1` (Pe0 ≤ 1): no peak
/// is possible.
pub fn critical_static_time_bar(steady_abar: f64) -> Option<f64> {
    (steady_abar < 1.0).then(|| indentation_time(steady_abar))
}

/// The friction law of MODEL.md §11 on the film, probe and load where it acts: each
/// `Pe0` of a stiction map is then a velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionOnSetup {
    /// `Ft = c · Ft_poro + A τ_i(v)`.
    pub law: InterfacialFriction,
    /// Film, probe and load (the velocity of each `Pe0`, the load, the area `A0`).
    pub setup: ContactSetup,
}

/// The stiction point at `pe0` with any contact model, and with `static_time_bar =
/// t_sta/τ` the predicted peak after that hold.
///
/// Without a friction law the friction is the model's scaling law and
/// `peak_over_steady` the approximate law `(a/a_s)^{9/2}` (P38–P39). With one
/// (`friction`), `steady_friction_ratio` and `peak_over_steady_model` use the whole
/// law `Ft = c · Ft_poro + A τ_i(v)` with the model's areas, and `peak_over_steady`
/// is the mixed approximate law `(1 − s)(a/a_s)^{9/2} + s (a/a_s)²`, `s = A_s τ_i /
/// F_s` the interfacial share of the steady friction. `zeta` is the ζ-equivalent
/// `ρ̄(π)` of the steady line.
pub fn stiction_point(
    model: &dyn ContactModel,
    pe0: f64,
    static_time_bar: Option<f64>,
    friction: Option<&FrictionOnSetup>,
) -> Result<StictionPoint, ModelError> {
    let steady = model.steady(pe0)?;
    let ratio = steady.friction()?;
    let Some(f) = friction else {
        return point_from(
            pe0,
            (steady.abar, steady.zeta, ratio),
            static_time_bar,
            approximate_friction_ratio,
            |a_i| model.rate(a_i, pe0).ok().and_then(|r| r.friction_ratio),
        );
    };
    let scales = f.setup.scales();
    let (v, load) = (scales.velocity_for_peclet(pe0), f.setup.load_n());
    let area_m2 = |area_ratio: f64| derived::contact_area_m2(area_ratio, scales.a0_m);
    let whole = |ratio: f64, area: f64| f.law.friction_ratio(ratio, area_m2(area), v, load);
    let steady_whole = whole(ratio, steady.area_ratio);
    let share = if steady_whole > 0.0 {
        area_m2(steady.area_ratio) * f.law.stress_at(v) / load / steady_whole
    } else {
        0.0
    };
    point_from(
        pe0,
        (steady.abar, steady.zeta, steady_whole),
        static_time_bar,
        |x| mixed_friction_ratio(share, x),
        |a_i| {
            let r = model.rate(a_i, pe0).ok()?;
            Some(whole(r.friction_ratio?, r.area_ratio))
        },
    )
}

/// The stiction map over a list of Péclet numbers (see [`stiction_point`]), in the
/// order given, every point independent and solved in parallel. Refused whole when
/// the friction law has `τ_i < 0` at one of the velocities. Once `interrupt` is
/// triggered, points not yet started are `Err(ModelError::Interrupted)` (pass
/// `&Interrupt::default()` for none). `progress` is called once per finished point
/// (from worker threads).
pub fn stiction_map(
    model: &dyn ContactModel,
    pe0: &[f64],
    static_time_bar: Option<f64>,
    friction: Option<&FrictionOnSetup>,
    progress: &(dyn Fn() + Sync),
    interrupt: &Interrupt,
) -> Result<Vec<Result<StictionPoint, ModelError>>, InterfacialError> {
    use rayon::prelude::*;
    if let Some(f) = friction {
        let scales = f.setup.scales();
        let velocities: Vec<f64> = pe0.iter().map(|p| scales.velocity_for_peclet(*p)).collect();
        f.law.check_velocities(&velocities)?;
    }
    Ok(pe0
        .par_iter()
        .map(|&p| {
            if interrupt.is_triggered() {
                return Err(ModelError::Interrupted);
            }
            let r = stiction_point(model, p, static_time_bar, friction);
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

/// Steady states of any contact model over a list of Péclet numbers, returned in
/// the order given.
///
/// Deterministic: the values are sorted, cut into fixed chains of
/// [`ContactModel::sweep_chain`] points solved in parallel (rayon), and within a
/// chain each solve is warm-started from the previous one
/// ([`ContactModel::steady_with`] with one workspace per chain), which is what makes
/// a sweep cheap. The answers depend on the set of values only — not on their
/// order, the number of threads or earlier calls. The SI model's rows, and the free
/// line's where its built-in hints reach (the default configuration), are the single
/// solves bit for bit (only `evaluations` differs); elsewhere the free line's rows
/// agree with single solves within its tolerance. `progress` is called once per finished
/// point (from worker threads). Once `interrupt` is triggered, chains not yet
/// started are skipped and their points are `Err(ModelError::Interrupted)` (a chain
/// in progress finishes its current point; pass `&Interrupt::default()` for none).
pub fn steady_sweep(
    model: &dyn ContactModel,
    pe0: &[f64],
    progress: &(dyn Fn() + Sync),
    interrupt: &Interrupt,
) -> Vec<Result<ContactState, ModelError>> {
    chained_sweep(
        pe0,
        model.sweep_chain(),
        |p, workspace| model.steady_with(p, workspace),
        progress,
        interrupt,
    )
}

/// A sweep in warm-started chains: the values sorted, cut into chains of `chain`
/// points solved in parallel, each point of a chain solved with the chain's one
/// workspace (`solve(value, workspace)`). The bits depend on the set of values and
/// on `chain` only, never on scheduling.
fn chained_sweep<F: Fn(f64, &mut RateWorkspace) -> Result<ContactState, ModelError> + Sync>(
    pe0: &[f64],
    chain: usize,
    solve: F,
    progress: &(dyn Fn() + Sync),
    interrupt: &Interrupt,
) -> Vec<Result<ContactState, ModelError>> {
    use rayon::prelude::*;
    let mut order: Vec<usize> = (0..pe0.len()).collect();
    order.sort_by(|&i, &j| pe0[i].total_cmp(&pe0[j]).then(i.cmp(&j)));
    let sorted: Vec<Result<ContactState, ModelError>> = order
        .par_chunks(chain.max(1))
        .flat_map_iter(|chain| {
            // once interrupted, the chains not begun cost nothing (not even their
            // workspace, whose tables a model may build when it is made)
            if interrupt.is_triggered() {
                return chain.iter().map(|_| Err(ModelError::Interrupted)).collect();
            }
            let mut workspace = RateWorkspace::new();
            chain
                .iter()
                .map(|&i| {
                    if interrupt.is_triggered() {
                        return Err(ModelError::Interrupted);
                    }
                    let r = solve(pe0[i], &mut workspace);
                    progress();
                    r
                })
                .collect::<Vec<_>>()
        })
        .collect();
    let mut out: Vec<Option<Result<ContactState, ModelError>>> =
        (0..pe0.len()).map(|_| None).collect();
    for (&i, r) in order.iter().zip(sorted) {
        out[i] = Some(r);
    }
    out.into_iter()
        .map(|r| r.expect("every index is filled once"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerical::{NumericalConfig, NumericalModel};

    fn map(
        m: &dyn ContactModel,
        pe0: &[f64],
        t: Option<f64>,
        friction: Option<&FrictionOnSetup>,
    ) -> Vec<Result<StictionPoint, ModelError>> {
        stiction_map(m, pe0, t, friction, &|| {}, &Interrupt::default()).unwrap()
    }

    #[test]
    fn interrupted_sweeps_stop_and_untriggered_ones_do_not_depend_on_order() {
        let m = NumericalModel::new(NumericalConfig::default()).unwrap();
        let pe0: Vec<f64> = (0..40).map(|k| 0.5 + 0.3 * k as f64).collect();
        let token = Interrupt::new();
        let forward = steady_sweep(&m, &pe0, &|| {}, &token);
        let reversed: Vec<f64> = pe0.iter().rev().copied().collect();
        let mut backward = steady_sweep(&m, &reversed, &|| {}, &token);
        backward.reverse();
        assert_eq!(forward, backward);
        token.trigger();
        let stopped = steady_sweep(&m, &pe0, &|| {}, &token);
        assert!(stopped
            .iter()
            .all(|r| matches!(r, Err(ModelError::Interrupted))));
        let stopped = stiction_map(&m, &pe0, None, None, &|| {}, &token).unwrap();
        assert!(stopped
            .iter()
            .all(|r| matches!(r, Err(ModelError::Interrupted))));
    }

    #[test]
    fn the_default_friction_law_gives_the_plain_map_and_a_stress_lowers_the_peak() {
        let m = NumericalModel::new(NumericalConfig::default()).unwrap();
        let setup = ContactSetup::paper_default();
        let pe0 = [0.5, 3.0, 6.0, 9.0];
        let plain = map(&m, &pe0, Some(3.0), None);
        let with = |law: InterfacialFriction, t: Option<f64>| {
            stiction_map(
                &m,
                &pe0,
                t,
                Some(&FrictionOnSetup { law, setup }),
                &|| {},
                &Interrupt::default(),
            )
        };
        assert_eq!(
            plain,
            with(InterfacialFriction::default(), Some(3.0)).unwrap()
        );
        let law = InterfacialFriction::new(1.0, 1e6, 0.0, 1e-6).unwrap();
        let mixed = with(law, Some(3.0)).unwrap();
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
        assert!(with(negative, None).is_err());
    }

    #[test]
    fn no_peak_below_pe_one_and_a_critical_time_above() {
        let m = NumericalModel::new(NumericalConfig::default()).unwrap();
        let low = stiction_point(&m, 0.8, Some(10.0), None).unwrap();
        assert_eq!(low.critical_static_time_bar, None);
        assert_eq!(low.peak, Some(false));
        let high = stiction_point(&m, 6.0, Some(3.0), None).unwrap();
        let tc = high.critical_static_time_bar.unwrap();
        // a(t_c) = a_s by construction
        let a_c = crate::physics::circular::indentation_radius(tc).unwrap();
        assert!((a_c - high.steady_abar).abs() < 1e-12);
        assert_eq!(high.peak, Some(3.0 > tc));
        assert!(high.peak_over_steady.unwrap() > 1.0);
        // the map is ordered like its input
        let pe = [0.5, 2.0, 6.0];
        for (p, r) in pe.iter().zip(&map(&m, &pe, None, None)) {
            assert_eq!(r.as_ref().unwrap().pe0, *p);
        }
    }
}
