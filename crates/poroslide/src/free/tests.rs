//! Tests of the definition of the free-line model (MODEL.md §10): the criterion on a
//! dense set of angles between the nodes, outward perturbations, the exact limits,
//! and the kernels against the SI model's on the SI ellipse.

use std::f64::consts::FRAC_PI_2;

use super::*;
use crate::physics::circular::circle_admissible_below;
use crate::physics::derived::DomainError;

/// The free solver's part of a state of this model.
fn solution(s: &ContactState) -> &FreeSolution {
    s.free.as_ref().expect("a state of the free-line model")
}

/// The acceptance check's dense minimum of a state of this model.
fn dense(s: &ContactState) -> f64 {
    s.dense_margin.expect("a state of the free-line model")
}

/// A much denser acceptance check than the solver's own.
fn dense_checker() -> FreeModel {
    FreeModel::new(FreeConfig {
        check_samples: 400,
        band_samples: 40,
        ..FreeConfig::default()
    })
    .unwrap()
}

#[test]
fn circle_is_exact_where_admissible() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    for pe in [0.0, 0.3, 1.0] {
        let s = m.steady(pe).unwrap();
        assert!(s.is_circle());
        assert_eq!(s.abar, 1.0);
        assert_eq!(s.friction_ratio, Some(circular_friction_ratio(1.0, pe)));
        assert_eq!(s.lift + s.elastic_load, FRAC_PI_2);
    }
    for pe in [0.5, 3.0, 12.4] {
        let a_c = circle_admissible_below(pe);
        for a in [0.3 * a_c, 0.9 * a_c, 0.999_999 * a_c] {
            let r = m.rate(a, pe).unwrap();
            assert!(r.is_circle());
            assert_eq!(r.abar_dot, indentation_rate(a));
            assert_eq!(r.friction_ratio, Some(circular_friction_ratio(a, pe)));
        }
        // just beyond, the line leaves the footprint
        assert!(!m.rate(1.05 * a_c, pe).unwrap().is_circle());
    }
    assert!(!m.steady(1.1).unwrap().is_circle());
}

#[test]
fn steady_states_obey_the_definition() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let check = dense_checker();
    let mut prev: Option<ContactState> = None;
    for pe in [3.0, 6.0, 10.0] {
        let s = m.steady_from(pe, prev.as_ref()).unwrap();
        // force balance: elastic + lift = π/2
        assert!((s.lift + s.elastic_load - FRAC_PI_2).abs() < 1e-12, "{pe}");
        // the front stays on the footprint, the rear recedes
        assert_eq!(s.front_radius_bar, s.abar);
        assert!(s.rear_radius_bar < s.abar && s.abar < 1.0);
        let s_line = line_of(&s);
        assert!(s_line.max_arc_radius() <= 1.0 + 1e-12);
        // the criterion on a dense set of angles between the nodes
        let (mu, t) = check.dense_margin(&s).unwrap();
        assert!(
            mu >= -1e-6,
            "Pe0 {pe}: μ = {mu:e} at {:.2}°",
            t.to_degrees()
        );
        // Largest area: every outward perturbation violates the criterion somewhere.
        // Amplitude 1e-3 in ρ̄: the uniform offset that lifts the margins between the
        // nodes leaves a slack at the nodes of order 1e-4 (measured: the rear node
        // alone pushed out by 2e-4 at Pe0 = 6 stays admissible, by 1e-3 it does not).
        let k = s_line.arc_values().len();
        let td = s_line.detachment_angle();
        let base = s_line.arc_values().to_vec();
        let bump = |f: &dyn Fn(usize) -> f64| -> Vec<f64> {
            base.iter()
                .enumerate()
                .map(|(j, &v)| v + 1e-3 * f(j))
                .collect()
        };
        let outward: Vec<(String, ContourLine)> = vec![
            ("uniform".into(), ContourLine::new(td, &bump(&|_| 1.0))),
            (
                "node 1".into(),
                ContourLine::new(td, &bump(&|j| (j == 0) as u8 as f64)),
            ),
            (
                "node K/2".into(),
                ContourLine::new(td, &bump(&|j| (j == k / 2) as u8 as f64)),
            ),
            (
                "rear node".into(),
                ContourLine::new(td, &bump(&|j| (j == k - 1) as u8 as f64)),
            ),
            (
                "smooth bump".into(),
                ContourLine::new(td, &bump(&|j| (PI * (j + 1) as f64 / (k + 1) as f64).sin())),
            ),
            (
                "later detachment".into(),
                ContourLine::new(td + 0.3f64.to_radians(), &base),
            ),
        ];
        for (what, line) in outward {
            let p = m.evaluate_line(&s, line).unwrap();
            assert!(
                p.area_ratio > s.area_ratio * (1.0 - 1e-9) || what == "later detachment",
                "{what}"
            );
            let (mu, _) = check.dense_margin(&p).unwrap();
            assert!(
                mu < 0.0,
                "Pe0 {pe}: outward perturbation `{what}` is admissible (μ = {mu:e})"
            );
        }
        prev = Some(s);
    }
}

#[test]
fn rates_obey_the_definition_and_end_at_the_steady_state() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let check = dense_checker();
    let pe = 12.4;
    let s = m.steady(pe).unwrap();
    // at the steady radius nothing moves
    let r = m.rate_from(s.abar, pe, Some(&s)).unwrap();
    assert!(r.abar_dot.abs() < 1e-5, "{}", r.abar_dot);
    let mut hint = Some(r);
    for f in [0.95, 1.05, 1.3] {
        let r = m.rate_from(f * s.abar, pe, hint.as_ref()).unwrap();
        assert_eq!(r.abar_dot > 0.0, f < 1.0, "{f}");
        let (mu, _) = check.dense_margin(&r).unwrap();
        assert!(mu >= -1e-6, "ā/ā_s = {f}: μ = {mu:e}");
        hint = Some(r);
    }
    // ā = 1 at Pe0 = 12.4 (after a long static hold): the SI family has no admissible
    // member there; the free line does.
    let r = m.rate(1.0, pe).unwrap();
    assert!(r.abar_dot < 0.0 && r.front_radius_bar == 1.0);
}

/// Regression: with the criterion collocated at the nodes only, warm chains fell into
/// zig-zag lines (MODEL.md §10 pitfall) near Pe0 = 5.4, 6.7, 12.6, 15.7 and 18.8–19.7,
/// and no steady state was found above Pe0 = 20.
#[test]
fn warm_steady_chain_reaches_pe0_25_without_gaps() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let tol = m.config().check_tolerance;
    let mut prev: Option<ContactState> = None;
    for i in 0..=96 {
        let pe = 1.0 + 0.25 * i as f64;
        let s = m
            .steady_from(pe, prev.as_ref())
            .unwrap_or_else(|e| panic!("Pe0 {pe}: {e}"));
        assert!((s.lift + s.elastic_load - FRAC_PI_2).abs() < 1e-12, "{pe}");
        assert!(dense(&s) >= -tol && dense(&s) <= MAX_SLACK, "{pe}");
        // every non-circular steady state has its offset pinned (no fallback)
        assert!(
            s.is_circle() || (dense(&s) - OFFSET_GOAL).abs() <= PIN_TOLERANCE,
            "Pe0 {pe}: dense minimum {:e}, offset {:e}",
            dense(&s),
            solution(&s).offset
        );
        if let Some(p) = &prev {
            assert!(s.abar < p.abar, "ā_s decreases with Pe0 ({pe})");
            assert!(s.rear_radius_bar < p.rear_radius_bar, "{pe}");
        }
        prev = Some(s);
    }
}

/// Regression: the warm rate chain at Pe0 = 12.4 from ā = 1 stopped near ā = 0.903.
#[test]
fn warm_rate_chain_passes_the_old_trap_at_abar_0_903() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let mut hint: Option<ContactState> = None;
    let mut last = f64::NEG_INFINITY;
    for i in 0..=28 {
        let a = 1.0 - 0.005 * i as f64;
        let r = m
            .rate_from(a, 12.4, hint.as_ref())
            .unwrap_or_else(|e| panic!("ā {a}: {e}"));
        // contracting towards ā_s ≈ 0.859: the rate rises to 0 as ā falls
        assert!(
            r.abar_dot < 0.0 && r.abar_dot > last,
            "ā {a}: {}",
            r.abar_dot
        );
        last = r.abar_dot;
        hint = Some(r);
    }
}

/// The rates' domain at the top of the validated range: 0.3 ≤ ā/ā_s ≤ 1.3 at Pe0 = 25.
#[test]
fn rates_cover_the_domain_at_pe0_25() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let pe = 25.0;
    let s = m.steady(pe).unwrap();
    let mut hint = Some(s.clone());
    for f in [1.0, 1.1, 1.3, 0.95, 0.9, 0.6, 0.3] {
        let r = m
            .rate_from(f * s.abar, pe, hint.as_ref())
            .unwrap_or_else(|e| panic!("ā/ā_s {f}: {e}"));
        if f == 1.0 {
            // the steady state, to the discretization's consistency (docs/validation.md)
            assert!(r.abar_dot.abs() < 1e-3, "{}", r.abar_dot);
        } else {
            assert_eq!(r.abar_dot > 0.0, f < 1.0, "{f}");
        }
        assert!(dense(&r) >= -m.config().check_tolerance, "{f}");
        if !r.is_circle() {
            hint = Some(r);
        }
    }
}

/// Regression: a Gauss–Newton iteration that stopped on a stale (chord) Jacobian ended
/// at that Jacobian's fixed point, not at the least-squares minimum, so the same rate
/// came out 1e-4 apart from different warm starts (ā = 0.93, Pe0 = 12.4: −0.398627
/// from below, −0.398525 from above) and transients were noisy at 1e-6.
#[test]
fn a_rate_does_not_depend_on_the_warm_start() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let (a, pe) = (0.93, 12.4);
    let below = m.rate(a - 0.01, pe).unwrap();
    let above = m.rate(a + 0.01, pe).unwrap();
    let cold = m.rate(a, pe).unwrap().abar_dot;
    for hint in [&below, &above] {
        let warm = m.rate_from(a, pe, Some(hint)).unwrap().abar_dot;
        assert!(
            (warm - cold).abs() <= 1e-7 * cold.abs(),
            "from ā = {}: {warm} against {cold} cold",
            hint.abar
        );
    }
}

/// The offset is defined by the dense minimum of the least-squares line at that offset
/// reaching [`OFFSET_GOAL`]; the pinned iteration computes that root directly. Checked
/// against the nested definition solved by the other algorithm: the fixed-offset
/// Gauss–Newton at the state's offset gives the same line with the goal as its dense
/// minimum, and at a slightly smaller (larger) offset the minimum falls below (rises
/// above) the goal.
#[test]
fn the_pinned_offset_solves_the_nested_definition() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let steady = m.steady(6.0).unwrap();
    let rate = m.rate(0.95, 12.4).unwrap();
    for st in [&steady, &rate] {
        let prob = FreeModel::problem_of(st);
        let offset = solution(st).offset;
        assert!(offset > 0.0 && solution(st).pinned_angle().is_some());
        assert!(
            (dense(st) - OFFSET_GOAL).abs() <= PIN_TOLERANCE,
            "{prob:?}: dense minimum {:e}",
            dense(st)
        );
        let st_line = line_of(st);
        let dense_at = |c: f64| {
            let e = m.evaluate(prob, st_line.clone(), Some(st.abar)).unwrap();
            let mut s = m.newton(prob, e, 1, c, true, None).unwrap();
            let d = m.dense_of(&mut s);
            (d, s.eval.line)
        };
        let (d, line) = dense_at(offset);
        let moved = line
            .arc_values()
            .iter()
            .zip(st_line.arc_values())
            .map(|(a, b)| (a - b).abs())
            .fold(
                (line.detachment_angle() - st_line.detachment_angle()).abs(),
                f64::max,
            );
        assert!(
            moved <= 1e-6,
            "{prob:?}: the fixed-offset line moved by {moved:e}"
        );
        assert!(
            (d - OFFSET_GOAL).abs() <= 2.0 * PIN_TOLERANCE,
            "{prob:?}: dense minimum {d:e} at the state's offset"
        );
        let (below, _) = dense_at(offset - 2e-4);
        let (above, _) = dense_at(offset + 2e-4);
        assert!(
            below < OFFSET_GOAL && above > OFFSET_GOAL,
            "{prob:?}: m(c − δ) = {below:e}, m(c + δ) = {above:e}"
        );
    }
}

/// Regression: the steady and the rate problems carried offsets set by separate secant
/// iterations (accepted anywhere in a window of dense minima), so the rate at the
/// steady radius was −7e-6 at Pe0 = 12.4 and −2.9e-4 at Pe0 = 25 and a transient ended
/// 5.6e-7 (at 25: ≈ 1e-5) away from the steady radius. With both offsets pinned at the
/// same dense minimum it ends within 1e-6 of it everywhere.
#[test]
fn a_transient_ends_at_the_steady_radius() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    for pe in [6.0, 12.4, 25.0] {
        let s = m.steady(pe).unwrap();
        let at = m
            .rate_impl(
                s.abar,
                pe,
                Some(&s),
                Mode {
                    derived: false,
                    ..Mode::FULL
                },
            )
            .unwrap();
        let near = m
            .rate_impl(
                s.abar * 1.001,
                pe,
                Some(&at),
                Mode {
                    derived: false,
                    ..Mode::FULL
                },
            )
            .unwrap();
        // the relaxation rate λ = −∂ā̇/∂ā, and where the rate vanishes
        let lambda = -(near.abar_dot - at.abar_dot) / (0.001 * s.abar);
        assert!(lambda > 1.0, "Pe0 {pe}: λ = {lambda}");
        let end = at.abar_dot / lambda;
        assert!(
            end.abs() <= 1e-6 * s.abar,
            "Pe0 {pe}: ā̇(ā_s) = {:e}, the transient ends {end:e} from ā_s",
            at.abar_dot
        );
    }
}

/// A cold steady solve starts from the built-in state nearest in Pe0
/// (`hints::STEADY_HINTS`); its answer must be the one of the continuation from the
/// circle that it replaces.
#[test]
fn builtin_hints_do_not_change_answers() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    assert!(m.builtin_steady_hint(6.2).is_some());
    for pe in [1.1, 3.0, 6.2, 12.4, 24.7] {
        let hinted = m.steady(pe).unwrap();
        let at = |p: f64| Problem::Steady { pe0: p };
        let p0 = pe.min(1.2);
        let line = m.near_circle_guess(1.0, 0.0, p0);
        let from_circle = m.continuation(at, p0, pe, line, 1.0, Mode::FULL).unwrap();
        // (Both lines are converged to the solver's step tolerance, 1e-7 in ρ̄: they
        // differ by ≈ 1e-8, which the friction's dissipation integral amplifies to
        // ≈ 3e-8 at Pe0 ≳ 23 with N = 60.)
        for (what, a, b, tol) in [
            ("ā_s", hinted.abar, from_circle.abar, 1e-8),
            (
                "Ft/F",
                hinted.friction_ratio.unwrap(),
                from_circle.friction_ratio.unwrap(),
                5e-8,
            ),
            (
                "rear",
                hinted.rear_radius_bar,
                from_circle.rear_radius_bar,
                1e-8,
            ),
        ] {
            assert!(
                (a - b).abs() <= tol * b.abs(),
                "Pe0 {pe}: {what} {a} from the built-in hint, {b} from the circle"
            );
        }
    }
    // another configuration has no built-in hints (their lines are the default's)
    let other = FreeModel::new(FreeConfig {
        edge: EdgeCriterion::new(0.02, EdgeScope::Contour),
        ..FreeConfig::default()
    })
    .unwrap();
    assert!(other.builtin_steady_hint(6.2).is_none());
}

#[test]
fn bad_input_is_an_error_not_nan() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    assert!(matches!(
        m.steady(-1.0),
        Err(FreeError::Domain(DomainError::Peclet { .. }))
    ));
    assert!(matches!(
        m.steady(f64::NAN),
        Err(FreeError::Domain(DomainError::Peclet { .. }))
    ));
    assert!(matches!(
        m.rate(0.0, 3.0),
        Err(FreeError::Domain(DomainError::Radius { .. }))
    ));
    let bad = FreeConfig {
        nodes: 16,
        harmonics: 20,
        ..FreeConfig::default()
    };
    assert!(matches!(
        FreeModel::new(bad),
        Err(FreeError::InvalidConfig {
            option: "harmonics",
            ..
        })
    ));
}

/// The parallel free-line sweep gives the same bits on one or two threads and in any
/// order of the values (fixed chains of the sorted values).
#[test]
fn free_sweep_is_deterministic() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let forward: Vec<f64> = (0..30).map(|i| 1.5 + 0.2 * i as f64).collect();
    let shuffled: Vec<f64> = (0..30).map(|k| forward[(k * 7) % 30]).collect();
    let none = crate::Interrupt::default();
    let by_value = |pes: &[f64], rs: Vec<Result<crate::ContactState, crate::ModelError>>| {
        let mut v: Vec<(u64, u64, u64)> = pes
            .iter()
            .zip(rs)
            .map(|(p, r)| {
                let s = r.unwrap();
                assert_eq!(s.pe0, *p);
                (
                    p.to_bits(),
                    s.abar.to_bits(),
                    s.friction_ratio.unwrap().to_bits(),
                )
            })
            .collect();
        v.sort();
        v
    };
    let mut reference = None;
    for pes in [&forward, &shuffled] {
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let rs = pool.install(|| crate::steady_sweep(&m, pes, &|| {}, &none));
            let got = by_value(pes, rs);
            match &reference {
                None => reference = Some(got),
                Some(r) => assert_eq!(&got, r, "{threads} threads"),
            }
        }
    }
}

/// The free line's transients by the relaxation quadrature (the default) agree with
/// an independent Runge–Kutta integration at 1e-10 to the default tolerance, from
/// below and above the steady radius (docs/validation.md §6).
#[test]
fn free_transients_by_quadrature_match_runge_kutta() {
    use crate::{
        dynamics::transient::evolve, dynamics::transient::IntegratorConfig,
        dynamics::transient::TransientMethod,
    };
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let times: Vec<f64> = (1..=30).map(|i| 0.1 * i as f64).collect();
    let reference_config = IntegratorConfig::reference(TransientMethod::RungeKutta);
    for (pe0, start) in [(12.4, 1.0), (6.0, 0.85)] {
        let reference = evolve(&m, start, pe0, &times, &reference_config).unwrap();
        let run = evolve(&m, start, pe0, &times, &IntegratorConfig::default()).unwrap();
        assert!(run.stats.quadrature_panels > 0);
        for (t, (a, b)) in times.iter().zip(run.abar.iter().zip(&reference.abar)) {
            assert!(
                (a - b).abs() <= 1e-7 * b,
                "Pe0 {pe0} from {start}, t {t}: {a} vs {b}"
            );
        }
    }
}

/// Regression: with N = 40 harmonics the line's corner at θ_d was under-resolved at
/// Pe0 ≳ 20 around 0.8 ā_s, just past the circle's limit, where the free arc is
/// short: the offset jumped between branches from point to point (1e-2 ↔ 8e-2), 3 of
/// 81 cold rates at Pe0 = 25 between 0.80 and 0.85 ā_s failed ("Newton did not
/// converge"), and one came out 13 % off on a line that needed an offset of 1.33
/// (ā = 0.615). Every cold rate of the band answers, with a small offset, and the rate
/// decreases with ā.
#[test]
fn cold_rates_just_past_the_circles_limit_at_pe0_25_answer() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let steady = m.steady(25.0).unwrap().abar;
    let mut previous = f64::INFINITY;
    for i in 0..=8 {
        let frac = 0.78 + 0.01 * i as f64;
        let r = m
            .rate(frac * steady, 25.0)
            .unwrap_or_else(|e| panic!("{frac} ā_s: {e}"));
        assert!(!r.is_circle(), "{frac} ā_s");
        let offset = solution(&r).offset;
        assert!(offset < 0.1, "{frac} ā_s: offset {offset}");
        assert!(dense(&r) >= -m.config().check_tolerance, "{frac} ā_s");
        assert!(
            r.abar_dot > 0.0 && r.abar_dot < previous,
            "{frac} ā_s: ā̇ = {} after {previous}",
            r.abar_dot
        );
        assert!(r.friction_ratio.is_some_and(|f| f.is_finite() && f > 0.0));
        previous = r.abar_dot;
    }
}

/// Regression: slides after a short hold start below the steady radius and cross the
/// band of the test above; at N = 40 both transient methods failed there after 17–30 s
/// (Pe0 = 25 from 0.3–0.8 ā_s, Pe0 = 20 from 0.5 ā_s). They reach the steady radius.
#[test]
fn transients_from_below_the_steady_radius_reach_it() {
    use crate::{dynamics::transient::evolve, dynamics::transient::IntegratorConfig};
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let times: Vec<f64> = (1..=30).map(|i| 0.1 * i as f64).collect();
    for (pe0, frac) in [(25.0, 0.3), (25.0, 0.8), (20.0, 0.5)] {
        let steady = m.steady(pe0).unwrap().abar;
        let run = evolve(&m, frac * steady, pe0, &times, &IntegratorConfig::default())
            .unwrap_or_else(|e| panic!("Pe0 {pe0} from {frac} ā_s: {e}"));
        // (monotone to the integrator's tolerance: near ā_s the outputs scatter by
        // ≈ rtol around it)
        assert!(
            run.abar.windows(2).all(|w| w[1] >= w[0] - 1e-6 * w[0]),
            "Pe0 {pe0} from {frac} ā_s: not monotone"
        );
        let end = run.abar[times.len() - 1];
        assert!(
            (end - steady).abs() <= 1e-6 * steady,
            "Pe0 {pe0} from {frac} ā_s: ā(3) = {end}, ā_s = {steady}"
        );
    }
}
