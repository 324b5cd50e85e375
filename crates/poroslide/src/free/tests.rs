//! Tests of the definition of the free-line model (MODEL.md §10): the criterion on a
//! dense set of angles between the nodes, outward perturbations, the exact limits,
//! and the kernels against the SI model's on the SI ellipse.

use super::*;
use crate::physics::circular::circle_admissible_below;
use crate::{NumericalConfig, NumericalModel};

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
        assert_eq!(s.friction_ratio, circular_friction_ratio(1.0, pe));
        assert_eq!(s.lift + s.elastic_load, FRAC_PI_2);
    }
    for pe in [0.5, 3.0, 12.4] {
        let a_c = circle_admissible_below(pe);
        for a in [0.3 * a_c, 0.9 * a_c, 0.999_999 * a_c] {
            let r = m.rate(a, pe).unwrap();
            assert!(r.is_circle());
            assert_eq!(r.abar_dot, indentation_rate(a));
            assert_eq!(r.friction_ratio, circular_friction_ratio(a, pe));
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
    let mut prev: Option<FreeState> = None;
    for pe in [3.0, 6.0, 10.0] {
        let s = m.steady_from(pe, prev.as_ref()).unwrap();
        // force balance: elastic + lift = π/2
        assert!((s.lift + s.elastic_load - FRAC_PI_2).abs() < 1e-12, "{pe}");
        // the front stays on the footprint, the rear recedes
        assert_eq!(s.front_radius_bar, s.abar);
        assert!(s.rear_radius_bar < s.abar && s.abar < 1.0);
        assert!(s.line.max_arc_radius() <= 1.0 + 1e-12);
        // the criterion on a dense set of angles between the nodes
        let (mu, t) = check.dense_margin(&s);
        assert!(
            mu >= -1e-6,
            "Pe0 {pe}: μ = {mu:e} at {:.2}°",
            t.to_degrees()
        );
        // Largest area: every outward perturbation violates the criterion somewhere.
        // Amplitude 1e-3 in ρ̄: the uniform offset that lifts the margins between the
        // nodes leaves a slack at the nodes of order 1e-4 (measured: the rear node
        // alone pushed out by 2e-4 at Pe0 = 6 stays admissible, by 1e-3 it does not).
        let k = s.line.arc_values().len();
        let td = s.detachment_angle;
        let base = s.line.arc_values().to_vec();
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
            let (mu, _) = check.dense_margin(&p);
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
        let (mu, _) = check.dense_margin(&r);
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
    let mut prev: Option<FreeState> = None;
    for i in 0..=96 {
        let pe = 1.0 + 0.25 * i as f64;
        let s = m
            .steady_from(pe, prev.as_ref())
            .unwrap_or_else(|e| panic!("Pe0 {pe}: {e}"));
        assert!((s.lift + s.elastic_load - FRAC_PI_2).abs() < 1e-12, "{pe}");
        assert!(
            s.dense_margin >= -tol && s.dense_margin <= MAX_SLACK,
            "{pe}"
        );
        // every non-circular steady state has its offset pinned (no fallback)
        assert!(
            s.is_circle() || (s.dense_margin - OFFSET_GOAL).abs() <= PIN_TOLERANCE,
            "Pe0 {pe}: dense minimum {:e}, offset {:e}",
            s.dense_margin,
            s.offset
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
    let mut hint: Option<FreeState> = None;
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
        assert!(r.dense_margin >= -m.config().check_tolerance, "{f}");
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
        assert!(st.offset > 0.0 && st.pin.is_some());
        assert!(
            (st.dense_margin - OFFSET_GOAL).abs() <= PIN_TOLERANCE,
            "{prob:?}: dense minimum {:e}",
            st.dense_margin
        );
        let dense_at = |c: f64| {
            let e = m.evaluate(prob, st.line.clone(), Some(st.abar)).unwrap();
            let mut s = m.newton(prob, e, 1, c, true, None).unwrap();
            let d = m.dense_of(&mut s);
            (d, s.eval.line)
        };
        let (d, line) = dense_at(st.offset);
        let moved = line
            .arc_values()
            .iter()
            .zip(st.line.arc_values())
            .map(|(a, b)| (a - b).abs())
            .fold(
                (line.detachment_angle() - st.line.detachment_angle()).abs(),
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
        let (below, _) = dense_at(st.offset - 2e-4);
        let (above, _) = dense_at(st.offset + 2e-4);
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
        let at = m.rate_impl(s.abar, pe, Some(&s), false).unwrap();
        let near = m.rate_impl(s.abar * 1.001, pe, Some(&at), false).unwrap();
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
                hinted.friction_ratio,
                from_circle.friction_ratio,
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
        edge_band: 0.02,
        ..FreeConfig::default()
    })
    .unwrap();
    assert!(other.builtin_steady_hint(6.2).is_none());
}

#[test]
fn kernels_reproduce_the_si_model_on_its_ellipse() {
    let si = NumericalModel::new(NumericalConfig {
        interpolate: false,
        ..NumericalConfig::default()
    })
    .unwrap();
    let kernels = Kernels::new(64, 400, 16);
    for zeta in [0.95, 0.8, 0.6] {
        let ell = SiEllipse {
            zeta,
            panels_per_quarter: 8,
        };
        let mine = kernels.shape(&ell).unwrap();
        let theirs = si.shape(zeta).unwrap();
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-3);
        assert!(rel(mine.area, theirs.area) < 1e-12, "area");
        assert!(
            rel(mine.elastic, theirs.elastic_integral) < 1e-12,
            "elastic"
        );
        assert!(
            rel(mine.lift, theirs.lift_integral) < 2e-4,
            "L {zeta}: {} {}",
            mine.lift,
            theirs.lift_integral
        );
        assert!(
            rel(mine.indentation, theirs.indentation_integral) < 2e-4,
            "K {zeta}"
        );
        let i = kernels.dissipation(&ell, &mine.alpha);
        assert!(
            rel(i, theirs.dissipation_integral) < 2e-3,
            "I {zeta}: {i} {}",
            theirs.dissipation_integral
        );
    }
    // The SI's steady root is where its margin vanishes: so does the rescaled one.
    let si = NumericalModel::new(NumericalConfig::default()).unwrap();
    let st = si.steady(3.0).unwrap();
    let p = Params {
        a: st.abar * 3.0,
        b: 0.0,
        depth: 0.01 / st.abar,
    };
    let mut buf = Vec::new();
    let min_mu = |zeta: f64, buf: &mut Vec<f64>| {
        let ell = SiEllipse {
            zeta,
            panels_per_quarter: 8,
        };
        let sh = kernels.shape(&ell).unwrap();
        (0..=2000)
            .map(|i| {
                let t = PI * i as f64 / 2000.0;
                kernels::ray_margin(
                    &kernels::RayCoefficients::new(&sh.alpha, &sh.beta, p),
                    t,
                    ell.rho(t),
                    40,
                    true,
                    buf,
                )
            })
            .fold(f64::INFINITY, f64::min)
    };
    let at_root = min_mu(st.zeta, &mut buf);
    assert!(at_root.abs() < 5e-3, "{at_root}");
    assert!(min_mu(st.zeta + 0.01, &mut buf) < at_root - 1e-3);
}

#[test]
fn bad_input_is_an_error_not_nan() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    assert!(matches!(
        m.steady(-1.0),
        Err(FreeError::InvalidPeclet { .. })
    ));
    assert!(matches!(
        m.steady(f64::NAN),
        Err(FreeError::InvalidPeclet { .. })
    ));
    assert!(matches!(
        m.rate(0.0, 3.0),
        Err(FreeError::InvalidRadius { .. })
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

fn model() -> FreeModel {
    let env = |k: &str, d: usize| {
        std::env::var(k)
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let d = FreeConfig::default();
    FreeModel::new(FreeConfig {
        nodes: env("NODES", d.nodes),
        harmonics: env("HARM", d.harmonics),
        ..d
    })
    .unwrap()
}

#[test]
#[ignore]
fn explore() {
    let m = model();
    for pe in [1.5, 3.0, 6.0, 10.0, 20.0] {
        let t = std::time::Instant::now();
        let s = m.steady(pe);
        let dt = t.elapsed();
        match s {
            Ok(s) => eprintln!(
                "Pe0={pe}: abar={:.6} F={:.6} front={:.6} rear={:.6} det={:.2} dense={:.2e} it={} ev={} lift+el-pi/2={:.1e} {:?}",
                s.abar, s.friction_ratio, s.front_radius_bar, s.rear_radius_bar,
                s.detachment_angle.to_degrees(), s.dense_margin, s.iterations, s.evaluations,
                s.lift + s.elastic_load - FRAC_PI_2, dt
            ),
            Err(e) => eprintln!("Pe0={pe}: {e} {dt:?}"),
        }
    }
    for pe in [3.0, 12.4, 25.0] {
        let s = m.steady(pe).unwrap();
        let mut hint: Option<FreeState> = None;
        for f in [0.3, 0.6, 0.9, 1.0, 1.1, 1.3] {
            let a = f * s.abar;
            let t = std::time::Instant::now();
            let r = m.rate_from(a, pe, hint.as_ref());
            let dt = t.elapsed();
            match r {
                Ok(r) => {
                    eprintln!("rate Pe0={pe} a/as={f}: adot={:.6e} F={:.5} front={:.5} rear={:.5} det={:.2} dense={:.1e} it={} {dt:?}", r.abar_dot, r.friction_ratio, r.front_radius_bar, r.rear_radius_bar, r.detachment_angle.to_degrees(), r.dense_margin, r.iterations);
                    hint = Some(r);
                }
                Err(e) => eprintln!("rate Pe0={pe} a/as={f}: {e} {dt:?}"),
            }
            let t = std::time::Instant::now();
            let r = m.rate(a, pe);
            eprintln!("   cold: {:?} {:?}", r.map(|r| r.abar_dot), t.elapsed());
        }
    }
}

#[test]
#[ignore]
fn probe_pe() {
    let m = model();
    let pe: f64 = std::env::var("PE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7.0);
    let s6 = m
        .steady(
            std::env::var("FROM")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(6.0),
        )
        .unwrap();
    let t = std::time::Instant::now();
    let r = m.steady_from(pe, Some(&s6));
    eprintln!(
        "{:?} {:?}",
        r.as_ref().map(|s| (
            s.abar,
            s.detachment_angle.to_degrees(),
            s.rear_radius_bar,
            s.dense_margin
        )),
        t.elapsed()
    );
}

#[test]
#[ignore]
fn convergence_table() {
    let si = NumericalModel::new(NumericalConfig::default()).unwrap();
    println!("| model | K | N | Pe0 | a_s/a0 | Ft/F | rear a ρ̄(π)/a0 | θ_d (°) | dense μ | time |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for pe in [3.0, 6.0, 10.0, 20.0] {
        match si.steady(pe) {
            Ok(s) => println!(
                "| SI (ζ) | – | 24 | {pe} | {:.6} | {:.5} | {:.6} | 90 (fixed) | – | – |",
                s.abar,
                s.friction_ratio,
                s.abar * s.zeta
            ),
            Err(e) => println!("| SI (ζ) | – | 24 | {pe} | {e} |"),
        }
    }
    // Nodes and harmonics together (N = 2K + 8), the harmonics alone at the default
    // K = 16, then the nodes alone at the default N = 60.
    for (k, n) in [
        (8usize, 24usize),
        (12, 32),
        (16, 40),
        (20, 48),
        (24, 56),
        (16, 24),
        (16, 32),
        (16, 56),
        (16, 60),
        (16, 72),
        (16, 88),
        (12, 60),
        (20, 60),
        (24, 60),
    ] {
        let m = FreeModel::new(FreeConfig {
            nodes: k,
            harmonics: n,
            ..FreeConfig::default()
        })
        .unwrap();
        let mut prev: Option<FreeState> = None;
        for pe in [3.0, 6.0, 10.0, 20.0] {
            let t = std::time::Instant::now();
            match m.steady_from(pe, prev.as_ref()) {
                Ok(s) => {
                    println!(
                        "| free | {k} | {n} | {pe} | {:.6} | {:.5} | {:.6} | {:.2} | {:.1e} | {:.0?} |",
                        s.abar, s.friction_ratio, s.rear_radius_bar, s.detachment_angle.to_degrees(),
                        s.dense_margin, t.elapsed()
                    );
                    prev = Some(s);
                }
                Err(e) => println!("| free | {k} | {n} | {pe} | failed: {e} |"),
            }
        }
        let t = std::time::Instant::now();
        match m.rate(1.0, 12.4) {
            Ok(r) => println!(
                "| free rate ā = 1 | {k} | {n} | 12.4 | ā̇ = {:.6} | {:.5} | {:.6} | {:.2} | {:.1e} | {:.0?} |",
                r.abar_dot, r.friction_ratio, r.rear_radius_bar, r.detachment_angle.to_degrees(),
                r.dense_margin, t.elapsed()
            ),
            Err(e) => println!("| free rate ā = 1 | {k} | {n} | 12.4 | failed: {e} |"),
        }
    }
    match si.rate(1.0, 12.4) {
        Ok(r) => println!(
            "| SI rate ā = 1 | – | 24 | 12.4 | ā̇ = {:.6} | {:.5} | ζ = {:.4} |",
            r.abar_dot, r.friction_ratio, r.zeta
        ),
        Err(e) => println!("| SI rate ā = 1 | – | 24 | 12.4 | {e} |"),
    }
}

/// Transients with the free line (docs/validation.md, docs/performance.md):
/// `cargo test -p poroslide --lib free::tests::transient_table -- --ignored --nocapture`.
#[test]
#[ignore]
fn transient_table() {
    use crate::{approximate_radius_ratio, evolve, ContactModel, IntegratorConfig};
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let cfg = IntegratorConfig::default();
    // a full transient at Pe0 = 12.4 from ā = 1 (long static hold) to the steady state
    let pe = 12.4;
    let t = std::time::Instant::now();
    let s = m.steady(pe).unwrap();
    let t_steady = t.elapsed();
    let times: Vec<f64> = (0..=60).map(|i| 0.05 * i as f64).collect();
    let t = std::time::Instant::now();
    let ev = evolve(&m, 1.0, pe, &times, &cfg).unwrap();
    let dt = t.elapsed();
    let last = *ev.abar.last().unwrap();
    println!(
        "Pe0 = {pe}: ā from 1 to {last:.9} at t̄ = {} (steady {:.9}, |diff| {:.1e}); evolve {dt:?} ({:?}), cold steady {t_steady:?}",
        times.last().unwrap(), s.abar, (last - s.abar).abs(), ev.stats
    );
    for i in [1, 2, 5, 10, 20, 40, 60] {
        println!("   t̄ = {:.2}: ā = {:.6}", times[i], ev.abar[i]);
    }
    // Pe0 = 6.196 (45 µm/s on the paper's film, τ = 19 s): a(t) from 0.89 and 1.05 a_s,
    // and the P34 relaxation time fitted to it (least squares on the samples).
    let pe = 6.195652173913044;
    let s = m.steady(pe).unwrap();
    let tau = 19.0;
    let times: Vec<f64> = (0..=120).map(|i| 60.0 / tau * i as f64 / 120.0).collect();
    for start in [0.89, 1.05] {
        let t = std::time::Instant::now();
        let ev = evolve(&m, start * s.abar, pe, &times, &cfg).unwrap();
        let dt = t.elapsed();
        let sse = |tau_s: f64| -> f64 {
            times
                .iter()
                .zip(&ev.abar)
                .map(|(&tb, &a)| {
                    let p = approximate_radius_ratio(start, tb * tau / tau_s).unwrap();
                    (p - a / s.abar).powi(2)
                })
                .sum()
        };
        let (tau_fit, _) = brent_min(sse, 0.5, 40.0, 1e-6, 200);
        let at = |sec: f64| {
            let i = ((sec / tau) / times[1]).round() as usize;
            ev.abar[i] / s.abar
        };
        println!(
            "Pe0 = {pe:.4}, start {start} a_s: a/a_s at 3 s {:.4}, 6 s {:.4}, 12 s {:.4}, 24 s {:.4}, 60 s {:.4}; P34 τ_s fitted {tau_fit:.2} s (predicted τ a_s²/a0² = {:.1} s); evolve {dt:?}",
            at(3.0), at(6.0), at(12.0), at(24.0), at(60.0), tau * s.abar * s.abar
        );
    }
    // local relaxation time −1/(dā̇/dā) at the steady radius
    for pe in [3.0, 6.195652173913044, 10.0] {
        let s = m.steady(pe).unwrap();
        let h = 2e-3 * s.abar;
        let up = m.rate_from(s.abar + h, pe, Some(&s)).unwrap();
        let dn = m.rate_from(s.abar - h, pe, Some(&s)).unwrap();
        let slope = (up.abar_dot - dn.abar_dot) / (2.0 * h);
        println!(
            "Pe0 = {pe:.4}: a_s/a0 = {:.5}, τ_lin/τ = {:.4}, P34 ā_s²/2 = {:.4}, ratio {:.3}",
            s.abar,
            -1.0 / slope,
            s.abar * s.abar / 2.0,
            -1.0 / slope / (s.abar * s.abar / 2.0)
        );
    }
    // timings of warm solves
    let s = m.steady(6.0).unwrap();
    let t = std::time::Instant::now();
    for i in 0..10 {
        std::hint::black_box(
            m.steady_from(6.0 + 0.01 * (i + 1) as f64, Some(&s))
                .unwrap(),
        );
    }
    println!(
        "warm steady (Pe0 6 → 6.01..6.1): {:?} each",
        t.elapsed() / 10
    );
    let r = m.rate(1.0, 12.4).unwrap();
    let t = std::time::Instant::now();
    for i in 0..10 {
        std::hint::black_box(
            m.rate_from(1.0 - 0.001 * (i + 1) as f64, 12.4, Some(&r))
                .unwrap(),
        );
    }
    println!(
        "warm rate (ā 1 → 0.999..0.99, Pe0 12.4): {:?} each",
        t.elapsed() / 10
    );
    let t = std::time::Instant::now();
    let mut prev: Option<FreeState> = None;
    for i in 0..200 {
        let p = 1.0 + 19.0 * i as f64 / 199.0;
        prev = Some(m.steady_from(p, prev.as_ref()).unwrap());
    }
    println!("200-point warm steady sweep Pe0 1..20: {:?}", t.elapsed());
    let _ = ContactModel::name(&m);
}

/// Timing probe (scratch): `PROBE=1 cargo test --release -p poroslide --lib free::tests::perf_probe -- --ignored --nocapture`.
#[test]
#[ignore]
fn perf_probe() {
    use crate::{evolve, IntegratorConfig};
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let s6 = m.steady(6.0).unwrap();
    let r1 = m.rate(1.0, 12.4).unwrap();
    let best = |f: &dyn Fn() -> FreeState| {
        let mut b = std::time::Duration::MAX;
        let mut st = None;
        for _ in 0..20 {
            let t = std::time::Instant::now();
            st = Some(f());
            b = b.min(t.elapsed());
        }
        (b, st.unwrap())
    };
    let (dt, w) = best(&|| m.steady_from(6.05, Some(&s6)).unwrap());
    println!(
        "warm steady 6.05: {dt:?} (best of 20) it {} ev {} abar {:.12} dense {:.3e}",
        w.iterations, w.evaluations, w.abar, w.dense_margin
    );
    let (dt, w) = best(&|| m.rate_from(0.995, 12.4, Some(&r1)).unwrap());
    println!(
        "warm rate 0.995: {dt:?} (best of 20) it {} ev {} adot {:.12} dense {:.3e}",
        w.iterations, w.evaluations, w.abar_dot, w.dense_margin
    );
    for i in 1..=10 {
        let p = 6.0 + 0.01 * i as f64;
        let t = std::time::Instant::now();
        let w = m.steady_from(p, Some(&s6)).unwrap();
        println!(
            "  steady {p:.2}: {:?} it {} ev {} dense {:.2e}",
            t.elapsed(),
            w.iterations,
            w.evaluations,
            w.dense_margin
        );
        let a = 1.0 - 0.001 * i as f64;
        let t = std::time::Instant::now();
        let w = m.rate_from(a, 12.4, Some(&r1)).unwrap();
        println!(
            "  rate {a:.3}: {:?} it {} ev {} dense {:.2e}",
            t.elapsed(),
            w.iterations,
            w.evaluations,
            w.dense_margin
        );
    }
    if std::env::var("PROBE").is_err() {
        return;
    }
    let mut hint = Some(r1.clone());
    let mut hist = std::collections::BTreeMap::new();
    let t = std::time::Instant::now();
    for i in 1..=140 {
        let a = 1.0 - 0.001 * i as f64;
        let t1 = std::time::Instant::now();
        match m.rate_from(a, 12.4, hint.as_ref()) {
            Ok(r) => hint = Some(r),
            Err(e) => println!("rate chain at ā = {a}: {e}"),
        }
        *hist
            .entry((t1.elapsed().as_micros() / 1000) as u64)
            .or_insert(0) += 1;
    }
    println!(
        "rate chain 1 → 0.86 step 1e-3: {:?} per call; ms histogram {hist:?}",
        t.elapsed() / 140
    );
    if std::env::var("PROBE").as_deref() == Ok("chain") {
        return;
    }
    let times: Vec<f64> = (0..=30).map(|i| 0.1 * i as f64).collect();
    let t0 = std::time::Instant::now();
    let s = m.steady(12.4).unwrap();
    println!("cold steady 12.4: {:?}", t0.elapsed());
    let t = std::time::Instant::now();
    let ev = evolve(&m, 1.0, 12.4, &times, &IntegratorConfig::default()).unwrap();
    println!(
        "transient: {:?} {:?} last {:.9} steady {:.9} diff {:.1e}",
        t.elapsed(),
        ev.stats,
        ev.abar.last().unwrap(),
        s.abar,
        (ev.abar.last().unwrap() - s.abar).abs()
    );
    let t = std::time::Instant::now();
    let mut prev: Option<FreeState> = None;
    let (mut slow, mut evs) = (0, 0);
    for i in 0..200 {
        let p = 1.0 + 19.0 * i as f64 / 199.0;
        let t1 = std::time::Instant::now();
        match m.steady_from(p, prev.as_ref()) {
            Ok(s) => {
                evs += s.evaluations;
                prev = Some(s);
            }
            Err(e) => println!("sweep at Pe0 = {p}: {e}"),
        }
        if t1.elapsed().as_millis() > 20 {
            slow += 1;
        }
    }
    println!(
        "sweep: {:?} slow(>20ms) {slow} evaluations {evs} last abar {:.9}",
        t.elapsed(),
        prev.unwrap().abar
    );
}

/// The largest change of the coefficients from `base` to `exact` and the largest error
/// of their first-order estimate `linear` (max norms over α and β).
fn change_and_error(
    base: (&[f64], &[f64]),
    exact: (&[f64], &[f64]),
    linear: &(Vec<f64>, Vec<f64>),
) -> (f64, f64) {
    let max_diff = |a: (&[f64], &[f64]), b: (&[f64], &[f64])| {
        a.0.iter()
            .zip(b.0)
            .chain(a.1.iter().zip(b.1))
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    (
        max_diff(exact, base),
        max_diff(exact, (&linear.0, &linear.1)),
    )
}

/// The Jacobian's coefficients from a reused factorization agree with a fresh least
/// squares to second order in the change of the line.
#[test]
fn linearized_coefficients_match_a_fresh_solve() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let k = m.config().nodes;
    let td = 1.8;
    let arc: Vec<f64> = (1..=k)
        .map(|j| 1.0 - 0.05 * (j as f64 / k as f64).powi(2))
        .collect();
    let base = ContourLine::new(td, &arc);
    let (_, f) = m.kernels.coefficients_factored(&base).unwrap();
    let f = f.unwrap();
    let t = f.tangent();
    for (j, h) in [(0usize, 1e-6), (k / 2, -1e-6), (k - 1, 1e-5)] {
        let mut a = arc.clone();
        a[j] += h;
        let line = ContourLine::new(td, &a);
        let (fa, fb) = m.kernels.coefficients(&base).unwrap();
        let (ea, eb) = m.kernels.coefficients(&line).unwrap();
        let linear = m.kernels.linearized(&f, &t, &line).unwrap().unwrap();
        let (dmax, err) = change_and_error((&fa, &fb), (&ea, &eb), &linear);
        assert!(
            dmax > 0.0 && err < 1e-3 * dmax,
            "node {j}: error {err:e} of a change {dmax:e}"
        );
        // the integrals to first order too
        let sb = m.kernels.shape(&base).unwrap();
        let se = m.kernels.shape(&line).unwrap();
        let ti = m.kernels.integral_tangent(&base, &sb.alpha, &sb.beta);
        let sl = m
            .kernels
            .integrals_near(&ti, &sb, &line, ea.clone(), eb.clone())
            .unwrap();
        for (what, x0, x1, xl) in [
            ("area", sb.area, se.area, sl.area),
            ("elastic", sb.elastic, se.elastic, sl.elastic),
            ("lift", sb.lift, se.lift, sl.lift),
            (
                "indentation",
                sb.indentation,
                se.indentation,
                sl.indentation,
            ),
        ] {
            assert!(
                // second order: δρ̄² (the elastic integral is stationary at ρ̄ = 1)
                (x1 - xl).abs() <= 1e-3 * (x1 - x0).abs() + 10.0 * h * h,
                "{what}: {x0} → {x1}, first order {xl}"
            );
        }
    }
    // another kink: not linearizable
    let other = ContourLine::new(td + 1e-3, &arc);
    assert!(m.kernels.linearized(&f, &t, &other).unwrap().is_none());
}

/// The detachment angle's Jacobian column reuses the factorization too: with the
/// collocation angles moved with the kink, the coefficients of the moved line agree
/// with a fresh least squares to second order in the move (and the linearization at
/// fixed angles refuses it).
#[test]
fn moved_kink_coefficients_match_a_fresh_solve() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let k = m.config().nodes;
    let arc: Vec<f64> = (1..=k)
        .map(|j| 1.0 - 0.05 * (j as f64 / k as f64).powi(2))
        .collect();
    for td in [1.2, 1.8, 2.6] {
        let base = ContourLine::new(td, &arc);
        let (_, f) = m.kernels.coefficients_factored(&base).unwrap();
        let f = f.unwrap();
        let (fa, fb) = m.kernels.coefficients(&base).unwrap();
        let mut last_ratio = None;
        for h in [1e-5, 1e-6, -1e-7] {
            let line = ContourLine::new(td + h, &arc);
            assert!(m
                .kernels
                .linearized(&f, &f.tangent(), &line)
                .unwrap()
                .is_none());
            let (ea, eb) = m.kernels.coefficients(&line).unwrap();
            let linear = m.kernels.linearized_moved(&f, &line).unwrap();
            let (dmax, err) = change_and_error((&fa, &fb), (&ea, &eb), &linear);
            // second order: the error relative to the change shrinks with the move
            // as its square (measured: 4e-12–5e-11 of a change 2–5e-7 at 1e-5, 3e-16 of 2e-9 at
            // 1e-7), down to rounding
            let scale = fa.iter().chain(&fb).map(|v| v.abs()).fold(0.0, f64::max);
            assert!(
                dmax > 0.0 && err <= 1e-3 * dmax + 1e-12 * scale,
                "θ_d {td} + {h:e}: error {err:e} of a change {dmax:e}"
            );
            if let Some(r) = last_ratio {
                let ratio = err / dmax;
                assert!(
                    ratio <= r * 0.5 + 1e-12 * scale / dmax,
                    "{ratio:e} after {r:e}"
                );
            }
            last_ratio = Some(err / dmax);
        }
    }
}

/// The analytic node columns of the line solve's Jacobian agree with central
/// differences of fresh evaluations (full least squares, integrals, force balance,
/// margins at the same fixed band depths), in steady state and for a rate, with the
/// footprint row (joint) and without.
#[test]
fn analytic_node_jacobian_matches_central_differences() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let steady = m.steady(6.0).unwrap();
    let rate = m.rate(0.95, 12.4).unwrap();
    for (state, prob) in [
        (&steady, Problem::Steady { pe0: 6.0 }),
        (
            &rate,
            Problem::Rate {
                abar: 0.95,
                pe0: 12.4,
            },
        ),
    ] {
        let e = m
            .evaluate(prob, state.line.clone(), Some(state.abar))
            .unwrap();
        let tg = (
            e.factor.as_ref().unwrap().tangent(),
            m.kernels
                .integral_tangent(&e.line, &e.shape.alpha, &e.shape.beta),
        );
        for joint in [false, true] {
            let mut buf = Vec::new();
            let c = state.offset;
            let depths = m.residuals_and_depths(&e, c, joint, &mut buf).1;
            let jm = m
                .node_jacobian(prob, &e, joint, &depths, &tg, None)
                .unwrap()
                .unwrap();
            let arc = e.line.arc_values().to_vec();
            let td = e.line.detachment_angle();
            let h = 1e-6;
            let mut worst: f64 = 0.0;
            let scale = jm.amax();
            for j in 0..arc.len() {
                let mut at = |dv: f64| {
                    let mut a = arc.clone();
                    a[j] += dv;
                    let ej = m
                        .evaluate(prob, ContourLine::new(td, &a), Some(e.abar))
                        .unwrap();
                    m.residuals_at_depths(&ej, c, joint, &depths, &mut buf)
                };
                let (up, down) = (at(h), at(-h));
                let fd = (up - down) / (2.0 * h);
                for i in 0..fd.len() {
                    worst = worst.max((fd[i] - jm[(i, j)]).abs());
                }
            }
            assert!(
                worst <= 1e-5 * scale,
                "{prob:?} joint {joint}: worst difference {worst:e} of {scale:e}"
            );
        }
    }
}

/// Costs of the parts of a solve (scratch timing).
#[test]
#[ignore]
fn part_costs() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let s = m.steady(6.0).unwrap();
    let prob = Problem::Steady { pe0: 6.0 };
    let n: u32 = std::env::var("N")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(200);
    let part = std::env::var("PART").unwrap_or_default();
    let time = |what: &str, f: &mut dyn FnMut()| {
        if !part.is_empty() && part != what {
            return;
        }
        let t = std::time::Instant::now();
        for _ in 0..n {
            f();
        }
        println!("{what}: {:?}", t.elapsed() / n);
    };
    let e = m.evaluate(prob, s.line.clone(), Some(s.abar)).unwrap();
    time("evaluate", &mut || {
        std::hint::black_box(m.evaluate(prob, s.line.clone(), Some(s.abar)).unwrap());
    });
    time("coefficients", &mut || {
        std::hint::black_box(m.kernels.coefficients_factored(&s.line).unwrap());
    });
    time("integrals", &mut || {
        std::hint::black_box(m.kernels.integrals(
            &s.line,
            e.shape.alpha.clone(),
            e.shape.beta.clone(),
        ));
    });
    let t = (
        e.factor.as_ref().unwrap().tangent(),
        m.kernels
            .integral_tangent(&e.line, &e.shape.alpha, &e.shape.beta),
    );
    time("tangent", &mut || {
        std::hint::black_box(e.factor.as_ref().unwrap().tangent());
    });
    let mut v = s.line.arc_values().to_vec();
    v[3] += 1e-7;
    let l2 = ContourLine::new(s.detachment_angle, &v);
    time("evaluate_near", &mut || {
        std::hint::black_box(
            m.evaluate_near(prob, &e, Some(&t), l2.clone(), Some(s.abar))
                .unwrap(),
        );
    });
    let mut buf = Vec::new();
    time("residuals", &mut || {
        std::hint::black_box(m.residuals(&e, 0.0, true, &mut buf));
    });
    time("dense", &mut || {
        std::hint::black_box(m.dense_margin_of(&e.line, &e.shape.alpha, &e.shape.beta, e.params));
    });
    time("footprint_min", &mut || {
        std::hint::black_box(m.footprint_min(&e, &mut buf));
    });
    time("dissipation", &mut || {
        std::hint::black_box(m.kernels.dissipation(&e.line, &e.shape.alpha));
    });
    let (_, depths) = m.residuals_and_depths(&e, s.offset, true, &mut buf);
    let pin = s.pin.expect("a pinned steady state");
    let (_, pin_depth, _) = m.pin_margin(&e, pin, &mut buf);
    time("pinned_jacobian", &mut || {
        std::hint::black_box(
            m.pinned_jacobian(prob, &e, s.offset, &depths, (pin_depth, pin))
                .unwrap(),
        );
    });
    let (jm, _) = m
        .pinned_jacobian(prob, &e, s.offset, &depths, (pin_depth, pin))
        .unwrap();
    let rows = depths.len();
    time("ls_step", &mut || {
        std::hint::black_box(LsStep::new(&jm.rows(0, rows).into_owned()));
    });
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

/// Scratch: one cold rate, `NODES=20 HARM=48 … free::tests::probe_rate -- --ignored`.
#[test]
#[ignore]
fn probe_rate() {
    let m = model();
    let t = std::time::Instant::now();
    let r = m.rate(1.0, 12.4);
    println!(
        "{:?} {:?}",
        r.map(|r| (r.abar_dot, r.dense_margin, r.evaluations)),
        t.elapsed()
    );
}

/// Scratch: a warm steady chain and cold solves, `LO=1 HI=25 STEP=0.1 … free::tests::sweep_range -- --ignored --nocapture`.
#[test]
#[ignore]
fn sweep_range() {
    let m = model();
    let g = |k: &str, d: f64| {
        std::env::var(k)
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let (lo, hi, step) = (g("LO", 1.0), g("HI", 25.0), g("STEP", 0.1));
    let n = ((hi - lo) / step).round() as usize;
    let mut prev: Option<FreeState> = None;
    let t = std::time::Instant::now();
    let mut fails = 0;
    for i in 0..=n {
        let p = lo + step * i as f64;
        let t1 = std::time::Instant::now();
        match m.steady_from(p, prev.as_ref()) {
            Ok(s) => {
                if i % 20 == 0 || t1.elapsed().as_millis() > 30 {
                    eprintln!("Pe0 {p:.2}: abar {:.6} F {:.5} rear {:.5} td {:.2} dense {:.1e} ev {} {:?}", s.abar, s.friction_ratio, s.rear_radius_bar, s.detachment_angle.to_degrees(), s.dense_margin, s.evaluations, t1.elapsed());
                }
                prev = Some(s);
            }
            Err(e) => {
                fails += 1;
                eprintln!("Pe0 {p:.2}: {e} {:?}", t1.elapsed());
            }
        }
    }
    eprintln!("chain: {fails} failures, {:?}", t.elapsed());
    for p in [g("C1", 20.0), g("C2", 22.5), g("C3", 25.0)] {
        let t1 = std::time::Instant::now();
        let r = m.steady(p);
        eprintln!(
            "cold {p}: {:?} {:?}",
            r.map(|s| (s.abar, s.dense_margin)),
            t1.elapsed()
        );
    }
}

/// Scratch: how well a Chebyshev interpolant of ā̇(ā) on [ā_s, 1] at Pe0 = 12.4 does.
#[test]
#[ignore]
fn chebyshev_rate() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let pe = std::env::var("PE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(12.4);
    let s = m.steady(pe).unwrap();
    let (lo, hi) = (s.abar - 0.02 * (1.0 - s.abar), 1.0);
    let f = |a: f64, h: &mut Option<FreeState>| {
        let r = m.rate_impl(a, pe, h.as_ref(), false).unwrap();
        let v = r.abar_dot;
        *h = Some(r);
        v
    };
    let mut h = Some(s.clone());
    let fine: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let a = lo + (hi - lo) * i as f64 / 200.0;
            (a, f(a, &mut h))
        })
        .collect();
    let fmax = fine.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    for n in [6usize, 8, 12, 16, 24, 32] {
        let t = std::time::Instant::now();
        let mut h = Some(s.clone());
        let nodes: Vec<f64> = (0..n)
            .map(|k| (PI * (k as f64 + 0.5) / n as f64).cos())
            .collect();
        let vals: Vec<f64> = nodes
            .iter()
            .rev()
            .map(|&x| f(lo + (hi - lo) * 0.5 * (x + 1.0), &mut h))
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect();
        let dt = t.elapsed();
        // Chebyshev coefficients
        let c: Vec<f64> = (0..n)
            .map(|j| {
                2.0 / n as f64
                    * (0..n)
                        .map(|k| vals[k] * (PI * j as f64 * (k as f64 + 0.5) / n as f64).cos())
                        .sum::<f64>()
            })
            .collect();
        let eval = |a: f64| {
            let x = 2.0 * (a - lo) / (hi - lo) - 1.0;
            let (mut b1, mut b2) = (0.0, 0.0);
            for j in (1..n).rev() {
                let b0 = 2.0 * x * b1 - b2 + c[j];
                b2 = b1;
                b1 = b0;
            }
            x * b1 - b2 + 0.5 * c[0]
        };
        let err = fine
            .iter()
            .map(|&(a, v)| (eval(a) - v).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "n {n}: max error {err:.2e} (|f|max {fmax:.3}) tail coef {:.1e} {dt:?}",
            c[n - 1].abs()
        );
    }
}

/// Scratch: path dependence of ā̇ at one ā (hints from below and above; cold).
#[test]
#[ignore]
fn rate_path_dependence() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let pe = 12.4;
    for a in [0.88, 0.9, 0.93, 0.96, 0.99] {
        let below = m.rate_impl(a - 0.01, pe, None, false).unwrap();
        let above = m.rate_impl(a + 0.01, pe, None, false).unwrap();
        let cold = m.rate_impl(a, pe, None, false).unwrap();
        let fb = m.rate_impl(a, pe, Some(&below), false).unwrap();
        let fa = m.rate_impl(a, pe, Some(&above), false).unwrap();
        eprintln!("ā {a}: cold {:.9} (c {:.3e} d {:.2e}) from below {:.9} (c {:.3e} d {:.2e}) from above {:.9} (c {:.3e} d {:.2e})", cold.abar_dot, cold.offset, cold.dense_margin, fb.abar_dot, fb.offset, fb.dense_margin, fa.abar_dot, fa.offset, fa.dense_margin);
    }
}

/// Scratch: transient RHS counts against the integrator's tolerance.
#[test]
#[ignore]
fn transient_tolerances() {
    use crate::{evolve, IntegratorConfig};
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let s = m.steady(12.4).unwrap();
    let times: Vec<f64> = (0..=30).map(|i| 0.1 * i as f64).collect();
    let mut reference: Option<Vec<f64>> = None;
    for rtol in [1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4] {
        let cfg = IntegratorConfig {
            relative_tolerance: rtol,
            absolute_tolerance: rtol * 1e-2,
            ..IntegratorConfig::default()
        };
        let t = std::time::Instant::now();
        let ev = evolve(&m, 1.0, 12.4, &times, &cfg).unwrap();
        let err = reference.as_ref().map(|r| {
            r.iter()
                .zip(&ev.abar)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        });
        eprintln!(
            "rtol {rtol:e}: {:?} rhs {} last-steady {:.1e} max dev from rtol 1e-9 {:?}",
            t.elapsed(),
            ev.stats.rhs_evaluations,
            ev.abar.last().unwrap() - s.abar,
            err
        );
        if reference.is_none() {
            reference = Some(ev.abar.clone());
        }
    }
}

/// Scratch: resolution of the dissipation integral (sub-panels, root brackets).
#[test]
#[ignore]
fn dissipation_resolution() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    for (pe, a) in [(6.0, None), (12.4, Some(1.0)), (20.0, None)] {
        let s = match a {
            None => m.steady(pe).unwrap(),
            Some(a) => m.rate(a, pe).unwrap(),
        };
        let reference = m.kernels.dissipation_with(&s.line, &s.alpha, 32, 200);
        for (split, samples) in [
            (4, 49),
            (2, 49),
            (1, 49),
            (4, 25),
            (2, 25),
            (1, 25),
            (1, 13),
            (1, 7),
            (8, 49),
            (16, 49),
        ] {
            let t = std::time::Instant::now();
            let v = m
                .kernels
                .dissipation_with(&s.line, &s.alpha, split, samples);
            eprintln!(
                "Pe0 {pe} split {split} samples {samples}: rel err {:.1e} ({:?})",
                v / reference - 1.0,
                t.elapsed()
            );
        }
    }
}

/// Instruction counts of warm steady solves (`valgrind --tool=callgrind`, repeatable
/// where wall-clock times on a shared machine are not): run with `N=0` and `N=20`, the
/// difference over 20 is one warm solve (docs/performance.md).
#[test]
#[ignore]
fn count_warm() {
    let n = repetitions(20);
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let s6 = m.steady(6.0).unwrap();
    for _ in 0..n {
        std::hint::black_box(m.steady_from(6.05, Some(&s6)).unwrap());
    }
}

/// The studies' repetition count: the environment's `N`, else `default`.
fn repetitions(default: usize) -> usize {
    std::env::var("N")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Instruction counts of the warm rate bench (callgrind, as `count_warm`): the cold
/// rate at ā = 1, Pe0 = 12.4, then `N` warm rates at 0.995 from it, with friction.
#[test]
#[ignore]
fn count_warm_rate() {
    let n = repetitions(20);
    let mut fc = FreeConfig::default();
    if let Ok(v) = std::env::var("NH") {
        fc.harmonics = v.parse().unwrap();
    }
    let m = FreeModel::new(fc).unwrap();
    let r1 = m.rate(1.0, 12.4).unwrap();
    for _ in 0..n {
        let r = m.rate_from(0.995, 12.4, Some(&r1)).unwrap();
        if n == 1 {
            eprintln!("iterations {} evaluations {}", r.iterations, r.evaluations);
        }
        std::hint::black_box(r);
    }
}

/// The condition number of the unit-column collocation matrix across the domain (what
/// the semi-normal least squares relies on, `Kernels::semi_normal`).
#[test]
#[ignore]
fn collocation_condition() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    for (name, st) in [
        ("steady 3", m.steady(3.0).unwrap()),
        ("steady 6", m.steady(6.0).unwrap()),
        ("steady 12.4", m.steady(12.4).unwrap()),
        ("steady 25", m.steady(25.0).unwrap()),
        ("rate 1 @12.4", m.rate(1.0, 12.4).unwrap()),
        ("rate 1.3as @25", {
            let s = m.steady(25.0).unwrap();
            m.rate(1.3 * s.abar, 25.0).unwrap()
        }),
    ] {
        let (_, f) = m.kernels.coefficients_factored(&st.line).unwrap();
        let f = f.unwrap();
        let sv = f.amat_for_tests().clone().singular_values();
        println!(
            "{name}: cond {:.3e} (smax {:.3e} smin {:.3e})",
            sv.max() / sv.min(),
            sv.max(),
            sv.min()
        );
    }
}

#[test]
#[ignore]
fn cold_rate_probe() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let t = std::time::Instant::now();
    let r = m.rate(1.0, 12.4).unwrap();
    println!(
        "cold rate 1.0 @ 12.4: {:?} it {} ev {}",
        t.elapsed(),
        r.iterations,
        r.evaluations
    );
    let t = std::time::Instant::now();
    let r = m.rate_impl(1.0, 12.4, None, false).unwrap();
    println!(
        "cold rate (no derived): {:?} it {} ev {}",
        t.elapsed(),
        r.iterations,
        r.evaluations
    );
}

/// The cost of one ray's margin, one at a time and four at a time (the numbers of
/// docs/performance.md, third pass).
#[test]
#[ignore]
fn ray_cost_probe() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let s = m.steady(6.0).unwrap();
    let p = Params {
        a: s.abar * s.pe0,
        b: 0.0,
        depth: 0.01 / s.abar,
    };
    let rc = kernels::RayCoefficients::new(&s.alpha, &s.beta, p);
    let angles: Vec<f64> = (0..1000).map(|i| PI * i as f64 / 999.0).collect();
    let rhos: Vec<f64> = angles.iter().map(|&t| s.line.radius(t)).collect();
    let mut buf = Vec::new();
    let reps = 200;
    let mut time = |what: &str, f: &mut dyn FnMut(&mut Vec<f64>) -> f64| {
        let t = std::time::Instant::now();
        let acc: f64 = (0..reps).map(|_| f(&mut buf)).sum();
        println!("{what}: {:?} per ray ({acc})", t.elapsed() / (reps * 1000));
    };
    let one = |refine: bool| {
        let (angles, rhos, rc) = (&angles, &rhos, &rc);
        move |buf: &mut Vec<f64>| -> f64 {
            angles
                .iter()
                .zip(rhos)
                .map(|(&t, &r)| kernels::ray_margin(rc, t, r, 5, refine, buf))
                .sum()
        }
    };
    time("ray_margin (5 samples, refined)", &mut one(true));
    time("ray_margin (5 samples)", &mut one(false));
    time("ray_margins, four at a time", &mut |buf| {
        kernels::ray_margins(&rc, &angles, &rhos, 5, true, buf)
            .iter()
            .map(|v| v.0)
            .sum()
    });
}

/// Study: which states fall back from the pinned offset to the secant (steady chain
/// 1…25, rate chains 1.3 → 0.3 ā_s at Pe0 3, 12.4, 25):
/// `cargo test --release -p poroslide --lib free::tests::pinned_coverage -- --ignored --nocapture`.
#[test]
#[ignore]
fn pinned_coverage() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    // Reports a state that is not pinned; counts it.
    let report = |what: String, s: &FreeState, n: &mut usize| {
        let off_goal = (s.dense_margin - OFFSET_GOAL).abs() > PIN_TOLERANCE;
        if !s.is_circle() && (s.offset == 0.0 || off_goal) {
            *n += 1;
            println!("{what}: offset {:e} dense {:e}", s.offset, s.dense_margin);
        }
    };
    let mut prev: Option<FreeState> = None;
    let t = std::time::Instant::now();
    let mut n = 0;
    for i in 0..=96 {
        let p = 1.0 + 0.25 * i as f64;
        let s = m.steady_from(p, prev.as_ref()).unwrap();
        report(format!("steady {p}"), &s, &mut n);
        prev = Some(s);
    }
    println!("steady chain {:?}, {n} unpinned", t.elapsed());
    for pe in [3.0, 12.4, 25.0] {
        let s = m.steady(pe).unwrap();
        let mut h = Some(s.clone());
        let t = std::time::Instant::now();
        let mut n = 0;
        for i in 0..=100 {
            let a = s.abar * (1.3 - 0.01 * i as f64);
            let r = m.rate_impl(a, pe, h.as_ref(), false).unwrap();
            report(format!("rate {pe} {a}"), &r, &mut n);
            h = Some(r);
        }
        println!("rate chain {pe} {:?}, {n} unpinned", t.elapsed());
    }
}

/// Writes `hints.rs`, the built-in warm starts of the default configuration (steady
/// states at Pe0 = 1.5, 2, …, 25 along a warm chain from the circle's limit):
/// `cargo test --release -p poroslide --lib free::tests::write_steady_hints -- --ignored`.
/// They only start solves (every answer is solved and accepted as without them), so a
/// stale table costs time, never accuracy; regenerate it when the discrete problem
/// changes.
#[test]
#[ignore]
fn write_steady_hints() {
    use std::fmt::Write as _;
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let mut out = String::from(
        "//! Built-in warm starts of the free-line model's default configuration: steady\n\
         //! states at Pe0 = 1.5, 2, …, 25, written by `free::tests::write_steady_hints`\n\
         //! (a warm chain from the circle's limit). A cold steady solve starts from the\n\
         //! nearest one instead of continuing from the circle; its answer is solved and\n\
         //! accepted exactly as without it (test `builtin_hints_do_not_change_answers`).\n\n\
         /// One steady state: Pe0, ā_s, θ_d, the free arc's node values, the offset and the\n\
         /// dense check's pinned angle number.\n\
         pub(super) type SteadyHint = (f64, f64, f64, [f64; 16], f64, usize);\n\n\
         #[rustfmt::skip]\n\
         pub(super) const STEADY_HINTS: &[SteadyHint] = &[\n",
    );
    // The chain's first state by continuation from the circle, not from the table
    // being rewritten (the same bits whatever it holds).
    let at = |p: f64| Problem::Steady { pe0: p };
    let start = m.near_circle_guess(1.0, 0.0, 1.2);
    let mut prev = Some(
        m.continuation(at, 1.2, 1.25, start, 1.0, Mode::FULL)
            .unwrap(),
    );
    for i in 1..=95 {
        let pe = 1.25 + 0.25 * i as f64;
        let s = m.steady_from(pe, prev.as_ref()).unwrap();
        if i % 2 == 1 {
            let arc: Vec<String> = s
                .line
                .arc_values()
                .iter()
                .map(|v| format!("{v:?}"))
                .collect();
            writeln!(
                out,
                "    ({pe:?}, {:?}, {:?}, [{}], {:?}, {}),",
                s.abar,
                s.detachment_angle,
                arc.join(", "),
                s.offset,
                s.pin.expect("pinned")
            )
            .unwrap();
        }
        prev = Some(s);
    }
    out.push_str("];\n");
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/src/free/hints.rs");
    std::fs::write(path, out).unwrap();
}

/// Scratch: the relaxation quadrature against Runge–Kutta.
#[test]
#[ignore]
fn transient_methods() {
    use crate::{evolve, IntegratorConfig, TransientMethod};
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    for (pe0, a0) in [
        (12.4, 1.0),
        (6.0, 0.89 * 0.9505),
        (25.0, 1.3 * 0.738),
        (3.0, 1.2),
    ] {
        let times: Vec<f64> = (0..=30).map(|i| 0.1 * i as f64).collect();
        let rk = |rtol: f64| IntegratorConfig {
            relative_tolerance: rtol,
            absolute_tolerance: rtol * 1e-2,
            method: TransientMethod::RungeKutta,
            ..IntegratorConfig::default()
        };
        let reference = evolve(&m, a0, pe0, &times, &rk(1e-10)).unwrap().abar;
        let dev = |v: &[f64]| {
            v.iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        let t = std::time::Instant::now();
        let default_rk = evolve(
            &m,
            a0,
            pe0,
            &times,
            &IntegratorConfig {
                method: TransientMethod::RungeKutta,
                ..IntegratorConfig::default()
            },
        )
        .unwrap();
        let t_rk = t.elapsed();
        let t = std::time::Instant::now();
        let q = evolve(&m, a0, pe0, &times, &IntegratorConfig::default()).unwrap();
        let t_q = t.elapsed();
        eprintln!(
            "Pe0 {pe0} a0 {a0:.4}: RK rhs {} dev {:.2e} ({t_rk:?}); quadrature rhs {} panels {} dev {:.2e} ({t_q:?})",
            default_rk.stats.rhs_evaluations,
            dev(&default_rk.abar),
            q.stats.rhs_evaluations,
            q.stats.quadrature_panels,
            dev(&q.abar),
        );
        for rtol in [1e-9, 1e-8, 1e-6] {
            let cfg = IntegratorConfig {
                relative_tolerance: rtol,
                absolute_tolerance: rtol * 1e-2,
                ..IntegratorConfig::default()
            };
            let q = evolve(&m, a0, pe0, &times, &cfg).unwrap();
            let r = evolve(&m, a0, pe0, &times, &rk(rtol)).unwrap();
            let worst = q
                .abar
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).abs())
                .enumerate()
                .fold((0, 0.0), |acc, (i, v)| if v > acc.1 { (i, v) } else { acc });
            eprintln!("   rtol {rtol:e}: quadrature rhs {} panels {} dev {:.2e} (at t {:.1}, a - a_end {:.1e}); RK rhs {} dev {:.2e}", q.stats.rhs_evaluations, q.stats.quadrature_panels, dev(&q.abar), times[worst.0], reference[worst.0] - reference[30], r.stats.rhs_evaluations, dev(&r.abar));
        }
    }
}

/// The free line's transients by the relaxation quadrature (the default) agree with
/// an independent Runge–Kutta integration at 1e-10 to the default tolerance, from
/// below and above the steady radius (docs/validation.md §6).
#[test]
fn free_transients_by_quadrature_match_runge_kutta() {
    use crate::{evolve, IntegratorConfig, TransientMethod};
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
        assert!(r.offset < 0.1, "{frac} ā_s: offset {}", r.offset);
        assert!(r.dense_margin >= -m.config().check_tolerance, "{frac} ā_s");
        assert!(
            r.abar_dot > 0.0 && r.abar_dot < previous,
            "{frac} ā_s: ā̇ = {} after {previous}",
            r.abar_dot
        );
        assert!(r.friction_ratio.is_finite() && r.friction_ratio > 0.0);
        previous = r.abar_dot;
    }
}

/// Regression: slides after a short hold start below the steady radius and cross the
/// band of the test above; at N = 40 both transient methods failed there after 17–30 s
/// (Pe0 = 25 from 0.3–0.8 ā_s, Pe0 = 20 from 0.5 ā_s). They reach the steady radius.
#[test]
fn transients_from_below_the_steady_radius_reach_it() {
    use crate::{evolve, IntegratorConfig};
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

/// Study: transients from below the steady radius (a slide after a short hold) at
/// high Pe0, by the default method or (`RK=1`) Runge–Kutta: `PE` (default 25) and
/// `FRACS` (starts over ā_s, default 0.3,0.5,0.7,0.8); `NH`, `COL` override the
/// harmonics and collocation points. With N = 40 harmonics, at Pe0 ≥ 20 from below
/// ≈ 0.8 ā_s both methods failed where the free line's offset jumped; with the default
/// N = 60 they take 0.5–1.8 s (docs/validation.md §6, "Failures found at N = 40").
#[test]
#[ignore]
fn transients_from_below() {
    use crate::{evolve, IntegratorConfig, TransientMethod};
    let mut fc = FreeConfig::default();
    if let Ok(v) = std::env::var("NH") {
        fc.harmonics = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("COL") {
        fc.collocation_points = v.parse().unwrap();
    }
    let m = FreeModel::new(fc).unwrap();
    let pe: f64 = std::env::var("PE")
        .map(|v| v.parse().unwrap())
        .unwrap_or(25.0);
    let steady = m.steady(pe).unwrap().abar;
    let times: Vec<f64> = (1..=30).map(|i| 0.1 * i as f64).collect();
    let fracs: Vec<f64> = std::env::var("FRACS")
        .map(|v| v.split(',').map(|x| x.parse().unwrap()).collect())
        .unwrap_or(vec![0.3, 0.5, 0.7, 0.8]);
    let method = if std::env::var("RK").is_ok() {
        TransientMethod::RungeKutta
    } else {
        TransientMethod::Quadrature
    };
    let cfg = IntegratorConfig {
        method,
        ..IntegratorConfig::default()
    };
    for &frac in &fracs {
        let t0 = std::time::Instant::now();
        let r = evolve(&m, frac * steady, pe, &times, &cfg);
        eprintln!(
            "Pe0 {pe} from {frac} a_s, {method:?}: {:?} in {:?}",
            r.map(|e| (e.abar[29], e.stats.rhs_evaluations)),
            t0.elapsed()
        );
    }
}

/// Study: transients over the domain, the default method: every Pe0 of `PES` (default
/// 2, 4, 6, 8, 10, 12.4, 15, 17.5, 20, 22.5, 25) from every start of `FRACS` over ā_s
/// (default 0.3, 0.5, 0.7, 0.9, 1.1, 1.3; ā ≤ 1.3 ā_s covers a long hold, ā = 1),
/// to t̄ = 3. One `ROW` per transient: Pe0, start, evaluations, panels, seconds,
/// |ā(3) − ā_s|/ā_s — or FAIL and the error (docs/validation.md §6).
#[test]
#[ignore]
fn transient_grid() {
    use crate::{evolve, IntegratorConfig};
    let list = |name: &str, default: &[f64]| -> Vec<f64> {
        std::env::var(name)
            .map(|v| v.split(',').map(|x| x.parse().unwrap()).collect())
            .unwrap_or(default.to_vec())
    };
    let pes = list(
        "PES",
        &[2.0, 4.0, 6.0, 8.0, 10.0, 12.4, 15.0, 17.5, 20.0, 22.5, 25.0],
    );
    let fracs = list("FRACS", &[0.3, 0.5, 0.7, 0.9, 1.1, 1.3]);
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let times: Vec<f64> = (1..=30).map(|i| 0.1 * i as f64).collect();
    let mut failed = 0;
    for &pe in &pes {
        let steady = m.steady(pe).unwrap().abar;
        for &frac in &fracs {
            let t = std::time::Instant::now();
            match evolve(&m, frac * steady, pe, &times, &IntegratorConfig::default()) {
                Ok(run) => eprintln!(
                    "ROW {pe} {frac} {} {} {:.3} {:.1e}",
                    run.stats.rhs_evaluations,
                    run.stats.quadrature_panels,
                    t.elapsed().as_secs_f64(),
                    (run.abar[29] - steady).abs() / steady
                ),
                Err(e) => {
                    failed += 1;
                    eprintln!("ROW {pe} {frac} FAIL {:.3} {e}", t.elapsed().as_secs_f64());
                }
            }
        }
    }
    eprintln!("{failed} failed");
}

/// Study: cold rates at Pe0 = 25 on 0.59–0.63 (0.80–0.85 ā_s), every 5e-4: with N = 40
/// harmonics the offset jumped between 2e-2 and 8e-2 there and 3 of the 81 failed; with
/// N = 60 all are pinned, with offsets 1.6e-2–4.5e-2 (docs/validation.md §6).
#[test]
#[ignore]
fn cold_rates_in_the_offset_jumps() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let mut failed = 0;
    for i in 0..=80 {
        let a = 0.59 + 0.04 * i as f64 / 80.0;
        match m.rate_impl(a, 25.0, None, false) {
            Ok(s) => eprintln!(
                "ā {a:.5}: rate {:.6} offset {:.3e} pinned {}",
                s.abar_dot,
                s.offset,
                s.pin.is_some()
            ),
            Err(e) => {
                failed += 1;
                eprintln!("ā {a:.5}: {e}");
            }
        }
    }
    eprintln!("{failed} of 81 failed");
}

/// Study: rates across the domain, cold (each from nothing) or along a warm chain
/// (`WARM=1`, each from the previous state, as an integration's are): `PES` (Péclet
/// numbers, default 25), `F0`, `F1`, `NF` (ā/ā_s from F0 to F1 in NF steps, default
/// 0.3, 1.3, 100), and `NH`, `K`, `COL` (harmonics, nodes, collocation points; default
/// configuration otherwise). One `ROW` per state: Pe0, ā/ā_s, ā, ā̇, offset, pinned,
/// θ_d (°), ρ̄(π), seconds — or FAIL and the error (docs/validation.md §6).
#[test]
#[ignore]
fn rate_scan() {
    let pes: Vec<f64> = std::env::var("PES")
        .unwrap_or("25".into())
        .split(',')
        .map(|s| s.parse().unwrap())
        .collect();
    let f0: f64 = std::env::var("F0")
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.3);
    let f1: f64 = std::env::var("F1")
        .map(|s| s.parse().unwrap())
        .unwrap_or(1.3);
    let n: usize = std::env::var("NF")
        .map(|s| s.parse().unwrap())
        .unwrap_or(100);
    let warm = std::env::var("WARM").is_ok();
    let mut cfg = FreeConfig::default();
    if let Ok(v) = std::env::var("NH") {
        cfg.harmonics = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("K") {
        cfg.nodes = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("COL") {
        cfg.collocation_points = v.parse().unwrap();
    }
    let m = FreeModel::new(cfg).unwrap();
    for &pe in &pes {
        let s = m.steady(pe).unwrap();
        let mut prev: Option<FreeState> = None;
        for i in 0..=n {
            let f = f0 + (f1 - f0) * i as f64 / n as f64;
            let a = f * s.abar;
            let t = std::time::Instant::now();
            let hint = if warm { prev.as_ref() } else { None };
            match m.rate_impl(a, pe, hint, false) {
                Ok(st) => {
                    eprintln!(
                        "ROW {pe} {f:.4} {a:.6} {:.8e} {:.4e} {} {:.4} {:.5} {:.3}",
                        st.abar_dot,
                        st.offset,
                        st.pin.is_some() as u8,
                        st.detachment_angle.to_degrees(),
                        st.rear_radius_bar / a,
                        t.elapsed().as_secs_f64()
                    );
                    prev = Some(st);
                }
                Err(e) => {
                    eprintln!(
                        "ROW {pe} {f:.4} {a:.6} FAIL {:.3} {e}",
                        t.elapsed().as_secs_f64()
                    );
                }
            }
        }
    }
}

/// Study: the two cold paths of a rate, by continuation from the steady state and from
/// the circle's limit, timed side by side (`PE`, default 12.4) over 0.705–0.9 ā_s
/// (docs/performance.md, sixth pass).
#[test]
#[ignore]
fn cold_rate_paths() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let pe: f64 = std::env::var("PE")
        .map(|v| v.parse().unwrap())
        .unwrap_or(12.4);
    let s = m.steady(pe).unwrap();
    let a_c = pe.powf(-0.2);
    eprintln!(
        "Pe0 {pe}: a_s {:.5} a_c {a_c:.5} = {:.4} a_s",
        s.abar,
        a_c / s.abar
    );
    let at = |a: f64| Problem::Rate { abar: a, pe0: pe };
    for frac in [0.705, 0.71, 0.72, 0.74, 0.77, 0.8, 0.85, 0.9] {
        let abar = frac * s.abar;
        if abar <= a_c {
            continue;
        }
        let t = std::time::Instant::now();
        let r1 = m.continuation(
            at,
            s.abar,
            abar,
            s.line.clone(),
            s.abar,
            Mode { derived: false },
        );
        let t1 = t.elapsed();
        let t = std::time::Instant::now();
        let a0 = abar.min(a_c * 1.03);
        let b = a0 * indentation_rate(a0);
        let line = m.near_circle_guess(a0, b, pe);
        let r2 = m.continuation(at, a0, abar, line, a0, Mode { derived: false });
        let t2 = t.elapsed();
        eprintln!(
            "{frac}: from steady {:?} {t1:.2?}; from circle {:?} {t2:.2?}",
            r1.map(|r| r.abar_dot),
            r2.map(|r| r.abar_dot)
        );
    }
}
