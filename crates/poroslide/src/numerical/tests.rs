//! Unit tests of the numerical model.

use super::*;
use crate::physics::derived::DomainError;
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;
use std::sync::OnceLock;

fn model() -> &'static NumericalModel {
    static M: OnceLock<NumericalModel> = OnceLock::new();
    M.get_or_init(|| NumericalModel::new(NumericalConfig::default()).unwrap())
}

fn close(a: f64, b: f64, abs: f64, rel: f64) -> bool {
    (a - b).abs() <= abs + rel * b.abs()
}

#[test]
fn send_sync() {
    fn is<T: Send + Sync>() {}
    is::<NumericalModel>();
}

#[test]
fn config_validation() {
    assert!(NumericalConfig::default().validate().is_ok());
    let bad = NumericalConfig {
        harmonics: 0,
        ..Default::default()
    };
    assert!(matches!(
        bad.validate(),
        Err(SolverError::InvalidConfig {
            option: "harmonics",
            ..
        })
    ));
    let bad = NumericalConfig {
        edge: EdgeCriterion::new(f64::NAN, EdgeScope::Contour),
        ..Default::default()
    };
    assert!(NumericalModel::new(bad).is_err());
    let bad = NumericalConfig {
        edge: EdgeCriterion::new(-0.1, EdgeScope::Contour),
        ..Default::default()
    };
    assert!(bad.validate().is_err());
}

#[test]
fn invalid_inputs() {
    let m = model();
    assert!(matches!(
        m.steady(-1.0),
        Err(SolverError::Domain(DomainError::Peclet { .. }))
    ));
    assert!(matches!(
        m.steady(f64::NAN),
        Err(SolverError::Domain(DomainError::Peclet { .. }))
    ));
    assert!(matches!(
        m.steady(101.0),
        Err(SolverError::Domain(DomainError::Peclet { .. }))
    ));
    assert!(matches!(
        m.rate(0.0, 1.0),
        Err(SolverError::Domain(DomainError::Radius { .. }))
    ));
    assert!(matches!(m.shape(1.5), Err(SolverError::InvalidZeta { .. })));
}

#[test]
fn circle_steady_for_small_peclet() {
    let m = model();
    for &pe in &[0.0, 0.3, 1.0] {
        let s = m.steady(pe).unwrap();
        assert_eq!(s.zeta, 1.0);
        assert!((s.abar - 1.0).abs() < 1e-14);
        let ft = 2f64.sqrt() / 3.0 * pe.sqrt();
        assert!(close(s.friction_ratio.unwrap(), ft, 1e-14, 1e-12));
        assert!((s.dissipation_integral.unwrap() - PI / 12.0).abs() < 1e-15);
    }
    let s = m.steady(1.05).unwrap();
    assert!(s.zeta < 1.0 && s.abar < 1.0);
}

#[test]
fn circle_rate_threshold() {
    let m = model();
    for &(a, pe) in &[(0.5, 6.0), (0.3, 100.0), (0.9, 1.0), (1.2, 0.5), (0.7, 2.0)] {
        let r = m.rate(a, pe).unwrap();
        let circ = a.powi(5) * pe <= 1.0;
        assert_eq!(r.zeta == 1.0, circ, "a={a} pe={pe} zeta={}", r.zeta);
        if circ {
            let ad = (a.powi(-4) - 1.0) / (2.0 * a);
            assert!(close(r.abar_dot, ad, 1e-14, 1e-12));
            // Circle margin consistent with ā⁵Pe0 ≤ 1.
            let mg = m.edge_margin(a, ad, pe, 1.0).unwrap().margin;
            assert!(mg >= -1e-9, "{mg}");
        }
    }
    // Just above the threshold the circle is not admissible.
    let a: f64 = 0.8;
    let pe = 1.001 / a.powi(5);
    let ad = (a.powi(-4) - 1.0) / (2.0 * a);
    assert!(m.edge_margin(a, ad, pe, 1.0).unwrap().margin < 0.0);
    assert!(m.rate(a, pe).unwrap().zeta < 1.0);
}

#[test]
fn steady_force_balance() {
    let m = model();
    for &pe in &[1.5, 3.0, 6.0, 10.0, 15.0, 40.0] {
        let s = m.steady(pe).unwrap();
        assert!(
            (s.elastic_load + s.lift - FRAC_PI_2).abs() < 1e-9,
            "pe={pe}: {}",
            s.elastic_load + s.lift
        );
        assert!(s.zeta < 1.0 && s.zeta > 0.2);
        let rs = m.rate(s.abar, pe).unwrap();
        assert!(rs.abar_dot.abs() < 1e-7, "pe={pe}: {}", rs.abar_dot);
        // The returned ζ is admissible and a slightly larger one is not: the
        // steady margin at ζ' uses the steady radius ā_s(ζ') of ζ' (ā̇ = 0).
        let steady_margin = |z: f64| {
            let mut d = m.empty_data(Columns::All);
            m.shape_data(z, &mut d).unwrap();
            let a = steady_radius(&d, pe, s.abar).unwrap();
            m.edge_margin(a, 0.0, pe, z).unwrap().margin
        };
        let at_root = steady_margin(s.zeta);
        assert!(at_root >= -1e-8, "pe={pe}: M(ζ={}) = {at_root:e}", s.zeta);
        let above = steady_margin(s.zeta + 1e-6);
        assert!(
            above < 0.0,
            "pe={pe}: ζ + 1e-6 = {} is admissible, M = {above:e}",
            s.zeta + 1e-6
        );
        // ... and so is every larger ζ (the largest admissible one, MODEL.md §7).
        for k in 1..=40 {
            let z = s.zeta + (1.0 - s.zeta) * k as f64 / 40.0;
            let mz = steady_margin(z);
            assert!(
                mz < 0.0,
                "pe={pe}: ζ = {z} > {} is admissible, M = {mz:e}",
                s.zeta
            );
        }
        eprintln!(
            "pe={pe}: zeta={:.9} M(zeta)={at_root:.2e} M(zeta+1e-6)={above:.2e}",
            s.zeta
        );
    }
}

#[test]
fn interpolated_table_matches_direct() {
    let m = model();
    for &z in &[0.31, 0.45, 0.62, 0.8, 0.9, 0.95, 0.97, 0.995] {
        let a = m.shape(z).unwrap();
        let b = m.shape_interpolated(z).unwrap();
        let mut worst = 0.0f64;
        for k in 0..40 {
            let th = PI * k as f64 / 39.0;
            for &s in &[0.0, 0.5, 0.9, 1.0] {
                let r = s * a.radius(th);
                worst = worst.max((a.g_adv(r, th) - b.g_adv(r, th)).abs());
                worst = worst.max((a.g_ind(r, th) - b.g_ind(r, th)).abs());
            }
        }
        assert!(worst < 1e-10, "ζ={z}: fields {worst:e}");
        assert!(close(a.lift_integral, b.lift_integral, 1e-11, 1e-10));
        assert!(close(
            a.indentation_integral,
            b.indentation_integral,
            1e-11,
            1e-10
        ));
        assert!(close(
            a.dissipation_integral,
            b.dissipation_integral,
            1e-8,
            1e-7
        ));
    }
}

#[test]
fn direct_and_interpolated_solves_agree() {
    let direct = NumericalModel::new(NumericalConfig {
        interpolate: false,
        ..Default::default()
    })
    .unwrap();
    let m = model();
    for &pe in &[3.0, 6.0, 10.0] {
        for _ in 0..10 {
            m.steady(pe).unwrap();
        }
        let a = direct.steady(pe).unwrap();
        let b = m.steady(pe).unwrap();
        assert!(close(a.zeta, b.zeta, 1e-9, 0.0), "{} {}", a.zeta, b.zeta);
        assert!(close(a.abar, b.abar, 1e-9, 0.0));
        assert!(close(
            a.friction_ratio.unwrap(),
            b.friction_ratio.unwrap(),
            1e-8,
            1e-7
        ));
    }
}

#[test]
fn fields_are_finite_and_consistent() {
    let m = model();
    let s = m.steady(6.0).unwrap();
    let field = m.field_of(s.abar, 0.0, 6.0, s.zeta).unwrap();
    let prof = field.axis(201);
    assert!((prof.x[0] + s.zeta).abs() < 1e-15 && (prof.x[200] - 1.0).abs() < 1e-15);
    assert!(prof
        .values
        .pressure
        .iter()
        .chain(&prof.values.stress)
        .all(|v| v.is_finite()));
    // p̄ vanishes at both ends of the axis; positive at the front inside.
    assert!(prof.values.pressure[0].abs() < 1e-4 && prof.values.pressure[200].abs() < 1e-4);
    assert!(prof.values.pressure[190] > 0.0 && prof.values.pressure[10] < 0.0);
    let g = field.grid(41, 31);
    assert_eq!(g.inside.len(), 41 * 31);
    assert!(g
        .values
        .pressure
        .iter()
        .chain(&g.values.stress)
        .chain(&g.values.elastic)
        .all(|v| v.is_finite()));
    assert!(g.inside.iter().any(|&b| !b) && g.inside.iter().any(|&b| b));
}

#[test]
fn axis_scope_is_less_restrictive() {
    let axis = NumericalModel::new(NumericalConfig {
        edge: EdgeCriterion::new(0.01, EdgeScope::Axis),
        ..Default::default()
    })
    .unwrap();
    let a = axis.steady(6.0).unwrap();
    let c = model().steady(6.0).unwrap();
    assert!(a.zeta >= c.zeta - 1e-9);
}

/// Steady `(ζ, ā_s, Ft/F)` at `Pe0` = 3, 6, 10 for `N` harmonics (direct solves,
/// `6(N + 1)` collocation points, `q` quadrature points per quarter).
fn convergence_rows(n: usize, q: usize) -> Vec<(f64, f64, f64)> {
    let m = NumericalModel::new(NumericalConfig {
        harmonics: n,
        collocation_points: 6 * (n + 1),
        theta_quadrature: q,
        interpolate: false,
        ..Default::default()
    })
    .unwrap();
    [3.0, 6.0, 10.0]
        .iter()
        .map(|&pe| {
            let s = m.steady(pe).unwrap();
            (s.zeta, s.abar, s.friction_ratio.unwrap())
        })
        .collect()
}

/// What the convergence study claims (NumericalConfig docs, docs/validation.md §2):
/// the change from N = 48 to 64 is smaller than from 16 to 24 (convergence), and the
/// default N = 24 is within 2e-5 of N = 64 in ζ and ā_s (1e-4 in Ft/F).
fn assert_converged(
    r16: &[(f64, f64, f64)],
    r24: &[(f64, f64, f64)],
    r48: &[(f64, f64, f64)],
    r64: &[(f64, f64, f64)],
) {
    for (i, pe) in [3.0, 6.0, 10.0].iter().enumerate() {
        let (a, b, c, d) = (r16[i], r24[i], r48[i], r64[i]);
        let coarse = ((a.0 - b.0).abs(), (a.1 - b.1).abs());
        let fine = ((c.0 - d.0).abs(), (c.1 - d.1).abs());
        assert!(
            fine.0 < coarse.0,
            "Pe0={pe}: ζ changes by {:e} (48→64) vs {:e} (16→24)",
            fine.0,
            coarse.0
        );
        assert!(
            fine.1 < coarse.1,
            "Pe0={pe}: ā_s changes by {:e} (48→64) vs {:e} (16→24)",
            fine.1,
            coarse.1
        );
        assert!(
            (b.0 - d.0).abs() < 2e-5,
            "Pe0={pe}: ζ(24) − ζ(64) = {:e}",
            b.0 - d.0
        );
        assert!(
            (b.1 - d.1).abs() < 2e-5,
            "Pe0={pe}: ā_s(24) − ā_s(64) = {:e}",
            b.1 - d.1
        );
        assert!(
            close(b.2, d.2, 1e-4, 0.0),
            "Pe0={pe}: Ft/F(24) − Ft/F(64) = {:e}",
            b.2 - d.2
        );
    }
}

/// The convergence in the harmonics (the table itself: example `free_studies
/// si-convergence-table`; the four discretizations take well under a second).
#[test]
fn convergence_in_harmonics() {
    assert_converged(
        &convergence_rows(16, 48),
        &convergence_rows(24, 48),
        &convergence_rows(48, 64),
        &convergence_rows(64, 96),
    );
}

/// The state's bits, whatever number of evaluations found it (Debug prints each
/// float's shortest round-trip form, so equal text is equal bits).
fn state_bits(s: &ContactState) -> String {
    format!(
        "{:?}",
        ContactState {
            evaluations: 0,
            ..s.clone()
        }
    )
}

/// An ODE's hinted right-hand side used to differ from the cold solve of the same
/// `(ā, Pe0)` within the ζ tolerance (up to 5e-12): the root's finish now makes them
/// the same bits, whatever the hint.
#[test]
fn hinted_rate_is_the_cold_solve_bit_for_bit() {
    let m = NumericalModel::new(NumericalConfig::default()).unwrap();
    let s = m.steady_from(6.0, None).unwrap();
    let mut hint: Option<ContactState> = None;
    for k in 0..60 {
        let a = s.abar * (1.05 - 0.05 * k as f64 / 59.0);
        let h = m.rate_from(a, 6.0, hint.as_ref()).unwrap();
        let c = m.rate_from(a, 6.0, None).unwrap();
        let w = m.rate(a, 6.0).unwrap();
        assert_eq!(state_bits(&h), state_bits(&c), "a={a}");
        assert_eq!(w, c, "a={a}");
        assert!(h.binding_angle.is_some_and(f64::is_finite));
        assert!(h.margin_slope.is_some_and(|slope| slope < 0.0));
        hint = Some(h);
    }
    // A poor hint (other ā, other Pe0) costs evaluations, not bits.
    let far = m.rate_from(0.8, 12.0, None).unwrap();
    for &(a, pe) in &[(0.9, 6.0), (1.1, 3.0), (0.6, 30.0)] {
        let c = m.rate_from(a, pe, None).unwrap();
        let h = m.rate_from(a, pe, Some(&far)).unwrap();
        assert_eq!(state_bits(&h), state_bits(&c), "a={a}, Pe0={pe}");
    }
    // Circle hint or circle answer.
    let circ = m.rate_from(0.5, 6.0, None).unwrap();
    assert_eq!(circ.zeta, 1.0);
    let h = m.rate_from(0.9, 6.0, Some(&circ)).unwrap();
    assert_eq!(
        state_bits(&h),
        state_bits(&m.rate_from(0.9, 6.0, None).unwrap())
    );
    assert_eq!(m.rate_from(0.5, 6.0, Some(&h)).unwrap(), circ);
}

/// A 38-point sweep used to differ from single `steady` solves by up to 5e-12 in
/// most rows (its chains are warm-started): a state is now the same bits alone, in
/// a sweep or from any hint.
#[test]
fn sweep_rows_are_single_solves_bit_for_bit() {
    let m = NumericalModel::new(NumericalConfig::default()).unwrap();
    let pes: Vec<f64> = (0..38).map(|k| 1.5 + 18.5 * k as f64 / 37.0).collect();
    let sweep =
        crate::dynamics::stiction::steady_sweep(&m, &pes, &|| {}, &crate::Interrupt::default());
    for (pe, r) in pes.iter().zip(&sweep) {
        let mut r = r.clone().unwrap();
        let single = crate::model::ContactModel::steady(&m, *pe).unwrap();
        r.evaluations = single.evaluations;
        assert_eq!(format!("{r:?}"), format!("{single:?}"), "Pe0 = {pe}");
        let c = m.steady_from(*pe, None).unwrap();
        assert_eq!(state_bits(&m.steady(*pe).unwrap()), state_bits(&c));
        assert_eq!((r.zeta, r.abar), (c.zeta, c.abar), "Pe0 = {pe}");
    }
    let far = m.steady_from(14.0, None).unwrap();
    let c = m.steady_from(2.0, None).unwrap();
    let h = m.steady_from(2.0, Some(&far)).unwrap();
    assert_eq!(state_bits(&h), state_bits(&c));
}

/// at Pe0 = 10 above the steady radius the largest admissible ζ
/// jumped, with no word, from the range that leaves the circle (ζ ≈ 0.75 at
/// ā = 0.9425) to a disconnected one (ζ ≈ 0.35 at ā = 0.945). The jump is
/// flagged — on cold solves, along a warm-started path, by the definition checked
/// on a dense scan of M — and nowhere on the branch from the circle.
#[test]
fn disconnected_branch_is_flagged() {
    let m = model();
    let near = m.rate(0.9425, 10.0).unwrap();
    assert!(!near.disconnected_branch && near.zeta > 0.7, "{near:?}");
    let far = m.rate(0.945, 10.0).unwrap();
    assert!(far.disconnected_branch && far.zeta < 0.4, "{far:?}");
    for (abar, expected) in [
        (0.9, false),
        (0.93, false),
        (0.9425, false),
        (0.945, true),
        (0.97, true),
    ] {
        let r = m.rate(abar, 10.0).unwrap();
        let zs: Vec<f64> = (0..=400)
            .map(|j| (r.zeta + (1.0 - r.zeta) * j as f64 / 400.0).min(1.0))
            .collect();
        let scan = m.rate_margin_scan(abar, 10.0, &zs).unwrap();
        assert!(
            scan[0].margin >= -1e-9,
            "abar {abar}: M(zeta*) = {}",
            scan[0].margin
        );
        let rises = scan.windows(2).any(|w| w[1].margin > w[0].margin + 1e-9);
        assert_eq!(rises, expected, "abar {abar}: dense scan");
        // and ζ* is the largest admissible ζ on that grid
        assert!(
            scan[1..].iter().all(|v| v.margin < 0.0),
            "abar {abar}: admissible above"
        );
        assert_eq!(r.disconnected_branch, expected, "abar {abar}: flag");
    }
    // warm-started along a path across the jump, both ways: the cold flags
    for direction in [1.0, -1.0] {
        let mut hint: Option<ContactState> = None;
        for k in 0..=16 {
            let abar = if direction > 0.0 {
                0.93 + 0.0025 * k as f64
            } else {
                0.97 - 0.0025 * k as f64
            };
            let warm = m.rate_from(abar, 10.0, hint.as_ref()).unwrap();
            let cold = m.rate(abar, 10.0).unwrap();
            assert_eq!(
                warm.disconnected_branch, cold.disconnected_branch,
                "abar {abar}, direction {direction}: warm {warm:?} cold {cold:?}"
            );
            assert!((warm.zeta - cold.zeta).abs() < 1e-9, "abar {abar}");
            hint = Some(warm);
        }
    }
    // steady states lie on the branch from the circle
    for pe in [1.5, 3.0, 6.0, 10.0, 15.0, 20.0, 25.0] {
        assert!(!m.steady(pe).unwrap().disconnected_branch, "Pe0 {pe}");
    }
}

/// a model used to keep warm starts behind a mutex and to build its
/// table lazily after the 40th solve, so answers depended on call history (at
/// ~1e-10). A fresh model and one that has solved many other states give the
/// same bits.
#[test]
fn answers_do_not_depend_on_call_history() {
    let used = NumericalModel::new(NumericalConfig::default()).unwrap();
    for k in 0..200 {
        let pe = 1.5 + 0.07 * k as f64;
        used.steady(pe).unwrap();
        let _ = used.rate(0.9, pe);
    }
    for &pe in &[1.5, 6.0, 12.0] {
        let fresh = NumericalModel::new(NumericalConfig::default()).unwrap();
        assert_eq!(
            fresh.steady(pe).unwrap(),
            used.steady(pe).unwrap(),
            "pe={pe}"
        );
        let a = 0.95 * fresh.steady(pe).unwrap().abar;
        assert_eq!(
            fresh.rate(a, pe).unwrap(),
            used.rate(a, pe).unwrap(),
            "pe={pe}"
        );
    }
}

/// A sweep depends on its set of Péclet numbers only: forward, backward,
/// shuffled, on 1 or 2 threads, twice in a row — the same bits for each value.
#[test]
fn sweeps_are_bit_identical_in_any_order_and_on_any_thread_count() {
    let m = model();
    let forward: Vec<f64> = (0..61).map(|k| 0.5 + 19.5 * k as f64 / 60.0).collect();
    let reference =
        crate::dynamics::stiction::steady_sweep(m, &forward, &|| {}, &crate::Interrupt::default());
    let by_value = |pes: &[f64], results: &[Result<crate::ContactState, crate::ModelError>]| {
        let mut v: Vec<(u64, crate::ContactState)> = pes
            .iter()
            .zip(results)
            .map(|(p, r)| (p.to_bits(), r.clone().unwrap()))
            .collect();
        v.sort_by_key(|(p, _)| *p);
        v
    };
    let expected = by_value(&forward, &reference);
    let backward: Vec<f64> = forward.iter().rev().copied().collect();
    // a fixed permutation (multiplicative step coprime with 61)
    let shuffled: Vec<f64> = (0..61).map(|k| forward[(k * 17) % 61]).collect();
    for pes in [&forward, &backward, &shuffled] {
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let results = pool.install(|| {
                crate::dynamics::stiction::steady_sweep(
                    m,
                    pes,
                    &|| {},
                    &crate::Interrupt::default(),
                )
            });
            assert_eq!(by_value(pes, &results), expected, "{threads} threads");
            for (p, r) in pes.iter().zip(&results) {
                assert_eq!(r.as_ref().unwrap().pe0, *p);
            }
        }
    }
}

/// The table file reads back to the same words, and an empty, foreign or truncated
/// one is refused.
#[test]
fn table_file_round_trips_and_refuses_truncated_files() {
    let table = ShapeTable::from_bytes(DEFAULT_TABLE_BYTES).unwrap();
    assert_eq!(table.to_bytes(), DEFAULT_TABLE_BYTES);
    let bytes = DEFAULT_TABLE_BYTES;
    assert!(ShapeTable::from_bytes(&[]).is_none());
    assert!(ShapeTable::from_bytes(&bytes[..bytes.len() - 8]).is_none());
    assert!(ShapeTable::from_bytes(&bytes[..bytes.len() - 1]).is_none());
    assert!(ShapeTable::from_bytes(&bytes[..100]).is_none());
    let mut foreign = bytes.to_vec();
    foreign[0] ^= 1;
    assert!(ShapeTable::from_bytes(&foreign).is_none());
}

/// The checked-in table of the default discretization is what a fresh build
/// gives (regenerate it with `cargo run -p poroslide --example shape_table`).
#[test]
fn checked_in_table_matches_a_fresh_build() {
    let config = NumericalConfig::default();
    let checked_in =
        ShapeTable::from_bytes(DEFAULT_TABLE_BYTES).expect("data/shape_table.bin parses");
    assert_eq!(checked_in.key, TableKey::of(&config), "stale key");
    let bytes = NumericalModel::fresh_table_bytes(&config).unwrap();
    let fresh = ShapeTable::from_bytes(&bytes).unwrap();
    assert_eq!(fresh.panels.len(), checked_in.panels.len());
    for (a, b) in fresh.panels.iter().zip(&checked_in.panels) {
        assert_eq!(a.degree, b.degree, "panel [{}, {}]", a.lo, a.hi);
        let scale = b.coef.iter().fold(1e-300f64, |m, c| m.max(c.abs()));
        for (x, y) in a.coef.iter().zip(&b.coef) {
            assert!(
                (x - y).abs() <= 1e-13 * scale,
                "panel [{}, {}]: {x} vs {y}",
                a.lo,
                a.hi
            );
        }
    }
    // the default model uses it
    let m = NumericalModel::new(config.clone()).unwrap();
    assert!(Arc::ptr_eq(
        m.table.as_ref().unwrap(),
        &ShapeTable::for_key(TableKey::of(&config), || m.solver()).unwrap()
    ));
}

/// Another band or scope reuses the table and answers as a model built from
/// scratch with that configuration does.
#[test]
fn with_edge_reuses_the_table() {
    let base = NumericalModel::new(NumericalConfig {
        harmonics: 12,
        collocation_points: 78,
        ..NumericalConfig::default()
    })
    .unwrap();
    let other = base
        .with_edge(EdgeCriterion::new(0.02, EdgeScope::Axis))
        .unwrap();
    assert!(Arc::ptr_eq(
        base.table.as_ref().unwrap(),
        other.table.as_ref().unwrap()
    ));
    let scratch = NumericalModel::new(NumericalConfig {
        edge: EdgeCriterion::new(0.02, EdgeScope::Axis),
        ..base.config().clone()
    })
    .unwrap();
    assert_eq!(other.steady(6.0).unwrap(), scratch.steady(6.0).unwrap());
    assert!(base
        .with_edge(EdgeCriterion::new(-1.0, EdgeScope::Axis))
        .is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

    #[test]
    fn steady_is_a_fixed_point_and_rate_sign(pe in 1.2f64..40.0, frac in 0.02f64..0.3) {
        let m = model();
        let s = m.steady(pe).unwrap();
        let r0 = m.rate(s.abar, pe).unwrap();
        prop_assert!(r0.abar_dot.abs() < 1e-7);
        let below = m.rate(s.abar * (1.0 - frac), pe).unwrap();
        prop_assert!(below.abar_dot > 0.0, "below {}", below.abar_dot);
        let mut states = vec![r0, below];
        // Above ā_s at large Pe0 no shape may be admissible (documented).
        match m.rate(s.abar * (1.0 + frac), pe) {
            Ok(above) => {
                prop_assert!(above.abar_dot < 0.0, "above {}", above.abar_dot);
                states.push(above);
            }
            Err(SolverError::NoAdmissibleShape { .. }) => {}
            Err(e) => prop_assert!(false, "{e}"),
        }
        for st in &states {
            prop_assert!(st.friction_ratio.is_some_and(|f| f > 0.0 && f.is_finite()));
            prop_assert!(st.zeta.is_finite() && st.lift.is_finite() && st.elastic_load.is_finite());
        }
        prop_assert!(s.friction_ratio.is_some_and(|f| f > 0.0));
    }

    #[test]
    fn rate_is_finite(a in 0.05f64..1.6, pe in 0.0f64..100.0) {
        match model().rate(a, pe) {
            Ok(r) => {
                prop_assert!(r.abar_dot.is_finite() && r.zeta > 0.0 && r.zeta <= 1.0);
                prop_assert!(r.friction_ratio.is_some_and(|f| f >= 0.0 && f.is_finite()));
            }
            Err(SolverError::NoAdmissibleShape { .. }) => {}
            Err(e) => prop_assert!(false, "{e}"),
        }
    }
}

/// The margin of the instantaneous state `(ā, Pe0)` at `zeta` by a dense uniform scan
/// of the ray margins (the band minimum at each of 40001 angles), independent of the
/// solver's sample angles and contour search: `(M, θ)`.
fn dense_rate_margin(m: &NumericalModel, abar: f64, pe0: f64, zeta: f64) -> (f64, f64) {
    let abar_dot = m.rate_margin_scan(abar, pe0, &[zeta]).unwrap()[0].abar_dot;
    let mut data = m.empty_data(Columns::All);
    m.shape_data(zeta, &mut data).unwrap();
    let mp = MarginParams {
        a: abar * pe0,
        b: abar * abar_dot,
        depth: m.config.edge.depth(abar),
    };
    let mut coef = vec![0.0; m.config.harmonics + 1];
    m.ray_coefficients(&data, mp, &mut coef);
    let mut buf = m.margin_scratch();
    let n = 40_000;
    (0..=n)
        .map(|j| {
            let theta = PI * j as f64 / n as f64;
            (m.ray_min(&data, &coef, theta, None, mp, &mut buf), theta)
        })
        .fold(
            (f64::INFINITY, 0.0),
            |best, p| if p.0 < best.0 { p } else { best },
        )
}

/// The contour search used to refine only its lowest sample, with windows that
/// crossed the kink of the ray margin at the front–rear junction θ = π/2: at
/// Pe0 = 8.61, ā = 0.9825 it missed a dip at θ ≈ 1.54 (dense margin −0.049) and
/// returned the inadmissible ζ = 0.3241.
#[test]
fn rate_root_is_admissible_next_to_the_junction_dip() {
    let m = model();
    let r = m.rate(0.9825, 8.61).unwrap();
    let (margin, theta) = dense_rate_margin(m, 0.9825, 8.61, r.zeta);
    assert!(
        margin >= -1e-9,
        "zeta {}: dense margin {margin} at {theta}",
        r.zeta
    );
    assert!(r.zeta < 0.3241, "zeta {}", r.zeta);
}

/// Over the disconnected branch of the stiction map's model peak (Pe0 8.5–9.5 at
/// ā = 0.97, 0.9825 (the static radius at 20 s) and 0.99), no returned root is
/// inadmissible by a dense scan.
#[test]
fn disconnected_branch_roots_are_admissible_by_a_dense_scan() {
    let m = model();
    for abar in [0.97, 0.9825, 0.99] {
        for k in 0..=20 {
            let pe0 = 8.5 + 0.05 * k as f64;
            let r = match m.rate(abar, pe0) {
                Ok(r) => r,
                Err(SolverError::NoAdmissibleShape { zeta_min, .. }) => {
                    // no admissible ζ is an answer where ζ_min is not admissible
                    let (margin, _) = dense_rate_margin(m, abar, pe0, zeta_min);
                    assert!(margin < 0.0, "abar {abar}, Pe0 {pe0}: M(zeta_min) {margin}");
                    continue;
                }
                Err(e) => panic!("abar {abar}, Pe0 {pe0}: {e}"),
            };
            let (margin, theta) = dense_rate_margin(m, abar, pe0, r.zeta);
            assert!(
                margin >= -1e-9,
                "abar {abar}, Pe0 {pe0}: zeta {} has dense margin {margin} at {theta}",
                r.zeta
            );
        }
    }
}

/// The table's columns are the same bits whichever of them an evaluation computes
/// (the steady search leaves β out, a root evaluates only the integrals), and a
/// steady margin's coefficients without β are the ones with β to the bit.
#[test]
fn table_columns_are_the_same_bits_whichever_are_computed() {
    let m = model();
    for zeta in [0.2, 0.3137, 0.55, 0.8, 0.9731, 0.999] {
        let mut all = m.empty_data(Columns::All);
        m.shape_data(zeta, &mut all).unwrap();
        let mut without_beta = m.empty_data(Columns::WithoutBeta);
        m.shape_data(zeta, &mut without_beta).unwrap();
        let mut integrals = m.empty_data(Columns::Integrals);
        m.shape_data(zeta, &mut integrals).unwrap();
        assert_eq!(all.beta.len(), m.config.harmonics + 1);
        assert!(without_beta.beta.is_empty() && integrals.alpha.is_empty());
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&all.alpha), bits(&without_beta.alpha));
        for d in [&without_beta, &integrals] {
            assert_eq!(
                (all.l.to_bits(), all.k.to_bits(), all.i.map(f64::to_bits)),
                (d.l.to_bits(), d.k.to_bits(), d.i.map(f64::to_bits))
            );
        }
        // The steady margin's coefficient `a α_n` is `a α_n + 0 β_n` to the bit
        // (no α_n is −0), so leaving β out moves nothing.
        let a = 6.0 * 0.9;
        for (alpha, beta) in all.alpha.iter().zip(&all.beta) {
            assert_eq!((a * alpha + 0.0 * beta).to_bits(), (a * alpha).to_bits());
        }
    }
}
