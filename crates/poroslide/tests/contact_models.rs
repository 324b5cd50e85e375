//! Conformance of every `ContactModel` implementation to the trait's contract
//! (`crates/poroslide/src/model/`): the circular model (MODEL.md §5), the approximate
//! model relaxing to the numerical steady states (§6) and the numerical model (§7).
//!
//! - at `steady_abar(Pe0)` nothing moves (`ā̇ ≈ 0`) and lift + elastic load = π/2;
//! - `ā̇ > 0` below the steady radius, `< 0` above it (where a shape is admissible);
//! - friction is finite and `≥ 0`, and every other output finite, on a grid of states;
//! - below `circular_below(Pe0)` the model is the circle: `ζ = 1`, `ā̇ = (ā⁻⁴ − 1)/(2ā)` (P29);
//! - `propagate`, where it exists, agrees with integrating `rate` (`evolve` without
//!   closed forms); where it does not, `evolve` with and without closed forms agree;
//! - `rate_with` (warm-started from a `RateWorkspace`) equals `rate` to 1e-9;
//! - bad input is an error, never a NaN.

use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;

use poroslide::{
    dynamics::transient::evolve, dynamics::transient::Evolution,
    dynamics::transient::IntegratorConfig, model::ApproximateModel, model::CircularModel,
    model::RateWorkspace, model::SteadySource, numerical::NumericalModel, numerical::SolverError,
    ContactModel, ContactState, ModelError, NumericalConfig,
};

fn models() -> Vec<Box<dyn ContactModel>> {
    let numerical = Arc::new(NumericalModel::new(NumericalConfig::default()).unwrap());
    vec![
        Box::new(CircularModel),
        Box::new(ApproximateModel::new(SteadySource::Model(
            numerical.clone(),
        ))),
        Box::new((*numerical).clone()),
    ]
}

const PECLETS: [f64; 5] = [0.0, 0.5, 3.0, 6.0, 10.0];

fn close(a: f64, b: f64, abs: f64, rel: f64) -> bool {
    (a - b).abs() <= abs + rel * b.abs()
}

/// The numerical model may find no admissible shape (docs/validation.md §5); that is
/// the only error a physical state may give.
fn inadmissible(e: &ModelError) -> bool {
    matches!(
        e,
        ModelError::Numerical(SolverError::NoAdmissibleShape { .. })
    )
}

fn assert_finite(name: &str, abar: f64, pe0: f64, r: &ContactState) {
    let ctx = format!("{name}: ā = {abar}, Pe0 = {pe0}: {r:?}");
    assert!(r.abar_dot.is_finite(), "{ctx}");
    assert!(
        r.friction_ratio.is_some_and(|f| f.is_finite() && f >= 0.0),
        "{ctx}"
    );
    assert!(r.zeta > 0.0 && r.zeta <= 1.0, "{ctx}");
    assert!(
        r.lift.is_finite() && r.elastic_load.is_finite() && r.elastic_load > 0.0,
        "{ctx}"
    );
}

#[test]
fn nothing_moves_at_the_steady_radius() {
    for m in models() {
        for pe0 in PECLETS {
            let a_s = m.steady_abar(pe0).unwrap();
            assert!(
                a_s > 0.0 && a_s <= 1.0 + 1e-12,
                "{}: ā_s({pe0}) = {a_s}",
                m.name()
            );
            let r = m.rate(a_s, pe0).unwrap();
            assert_finite(m.name(), a_s, pe0, &r);
            assert!(
                r.abar_dot.abs() < 1e-7,
                "{}: Pe0 = {pe0}: ā̇(ā_s) = {:e}",
                m.name(),
                r.abar_dot
            );
            if m.name() != "circular" {
                // The lift and the elastic load carry the load (π/2 in units of 2F/π).
                assert!(
                    (r.lift + r.elastic_load - FRAC_PI_2).abs() < 1e-7,
                    "{}: Pe0 = {pe0}: lift {} + elastic {} ≠ π/2",
                    m.name(),
                    r.lift,
                    r.elastic_load
                );
            }
        }
    }
}

#[test]
fn radius_relaxes_towards_the_steady_radius() {
    for m in models() {
        for pe0 in PECLETS {
            let a_s = m.steady_abar(pe0).unwrap();
            for f in [0.3, 0.7, 0.9, 0.98, 0.999] {
                let a = f * a_s;
                let r = m.rate(a, pe0).unwrap();
                assert!(
                    r.abar_dot > 0.0,
                    "{}: Pe0 = {pe0}, ā = {a} < ā_s = {a_s}: ā̇ = {:e}",
                    m.name(),
                    r.abar_dot
                );
            }
            let mut above = 0;
            for f in [1.001, 1.02, 1.05, 1.2] {
                let a = f * a_s;
                match m.rate(a, pe0) {
                    Ok(r) => {
                        above += 1;
                        assert!(
                            r.abar_dot < 0.0,
                            "{}: Pe0 = {pe0}, ā = {a} > ā_s = {a_s}: ā̇ = {:e}",
                            m.name(),
                            r.abar_dot
                        );
                    }
                    Err(e) => assert!(inadmissible(&e), "{}: Pe0 = {pe0}, ā = {a}: {e}", m.name()),
                }
            }
            // Just above the steady radius a shape always exists.
            assert!(
                above >= 1,
                "{}: Pe0 = {pe0}: no admissible state above ā_s",
                m.name()
            );
        }
    }
}

#[test]
fn outputs_are_finite_and_friction_non_negative() {
    for m in models() {
        for pe0 in [0.0, 0.5, 1.0, 2.0, 3.0, 6.0, 10.0, 20.0, 50.0] {
            for k in 1..=26 {
                let a = 0.05 * k as f64;
                match m.rate(a, pe0) {
                    Ok(r) => assert_finite(m.name(), a, pe0, &r),
                    Err(e) => assert!(inadmissible(&e), "{}: ā = {a}, Pe0 = {pe0}: {e}", m.name()),
                }
            }
        }
    }
}

#[test]
fn circular_below_is_the_indentation_law() {
    for m in models() {
        for pe0 in PECLETS {
            let c = m.circular_below(pe0);
            assert!(c >= 0.0, "{}: circular_below({pe0}) = {c}", m.name());
            let top = c.min(1.5);
            for f in [0.1, 0.5, 0.9, 0.999] {
                let a = f * top;
                if a <= 0.0 {
                    continue;
                }
                let r = m.rate(a, pe0).unwrap();
                let p29 = (a.powi(-4) - 1.0) / (2.0 * a);
                assert_eq!(r.zeta, 1.0, "{}: Pe0 = {pe0}, ā = {a} < {c}", m.name());
                assert!(
                    close(r.abar_dot, p29, 1e-13, 1e-12),
                    "{}: Pe0 = {pe0}, ā = {a}: ā̇ = {} vs P29 {p29}",
                    m.name(),
                    r.abar_dot
                );
            }
        }
    }
    // The numerical model's bound is sharp: just above ā⁵Pe0 = 1 the contact is not a circle.
    let m = NumericalModel::new(NumericalConfig::default()).unwrap();
    for pe0 in [3.0, 6.0, 10.0] {
        let c = ContactModel::circular_below(&m, pe0);
        let r = ContactModel::rate(&m, c * 1.001, pe0).unwrap();
        assert!(r.zeta < 1.0, "Pe0 = {pe0}: ā = 1.001·{c}: ζ = {}", r.zeta);
    }
}

#[test]
fn propagate_agrees_with_integrating_the_rate() {
    let times = [0.0, 0.01, 0.05, 0.2, 0.5, 1.0, 2.0, 4.0];
    let ode = IntegratorConfig {
        use_closed_forms: false,
        relative_tolerance: 1e-10,
        absolute_tolerance: 1e-12,
        ..IntegratorConfig::default()
    };
    let closed = IntegratorConfig {
        relative_tolerance: 1e-10,
        absolute_tolerance: 1e-12,
        ..IntegratorConfig::default()
    };
    for m in models() {
        for pe0 in [0.0, 0.5, 3.0, 6.0] {
            let a_s = m.steady_abar(pe0).unwrap();
            for start in [0.3, 0.8 * a_s, 1.04 * a_s] {
                let Evolution {
                    abar: integrated,
                    stats,
                } = evolve(m.as_ref(), start, pe0, &times, &ode).unwrap();
                assert!(stats.closed_form_samples == 0, "{}: {stats:?}", m.name());
                let reference: Vec<f64> = match m.propagate(start, pe0, 1.0) {
                    Some(_) => times
                        .iter()
                        .map(|&t| m.propagate(start, pe0, t).unwrap().unwrap())
                        .collect(),
                    None => {
                        evolve(m.as_ref(), start, pe0, &times, &closed)
                            .unwrap()
                            .abar
                    }
                };
                for ((t, a), b) in times.iter().zip(&integrated).zip(&reference) {
                    assert!(
                        close(*a, *b, 1e-8, 1e-7),
                        "{}: Pe0 = {pe0}, from {start}, t̄ = {t}: ODE {a} vs closed form {b}",
                        m.name()
                    );
                }
            }
        }
    }
}

#[test]
fn rate_with_a_workspace_equals_rate() {
    for m in models() {
        for pe0 in [0.5, 3.0, 6.0, 10.0] {
            let a_s = m.steady_abar(pe0).unwrap();
            // A path like an ODE solver's: up towards ā_s, beyond it, and back.
            let path: Vec<f64> = (0..=40)
                .map(|k| a_s * (0.6 + 0.45 * k as f64 / 40.0))
                .chain((0..=20).map(|k| a_s * (1.05 - 0.02 * k as f64)))
                .collect();
            let mut ws = RateWorkspace::new();
            for &a in &path {
                let cold = m.rate(a, pe0);
                let warm = m.rate_with(a, pe0, &mut ws);
                match (cold, warm) {
                    (Ok(c), Ok(w)) => {
                        let ctx =
                            format!("{}: Pe0 = {pe0}, ā = {a}: cold {c:?} warm {w:?}", m.name());
                        assert!(close(w.abar_dot, c.abar_dot, 1e-9, 1e-9), "{ctx}");
                        assert!(
                            close(w.friction().unwrap(), c.friction().unwrap(), 1e-9, 1e-9),
                            "{ctx}"
                        );
                        assert!(close(w.zeta, c.zeta, 1e-9, 0.0), "{ctx}");
                        assert!(close(w.lift, c.lift, 1e-9, 1e-9), "{ctx}");
                        assert_eq!(w.disconnected_branch, c.disconnected_branch, "{ctx}");
                    }
                    (Err(c), Err(w)) => assert!(inadmissible(&c) && inadmissible(&w), "{c} / {w}"),
                    (c, w) => panic!(
                        "{}: Pe0 = {pe0}, ā = {a}: cold {c:?} vs warm {w:?}",
                        m.name()
                    ),
                }
            }
        }
    }
}

#[test]
fn bad_input_is_an_error_not_a_nan() {
    let bad = [
        (-0.5, 3.0),
        (f64::NAN, 3.0),
        (f64::INFINITY, 3.0),
        (0.9, -1.0),
        (0.9, f64::NAN),
        (0.9, f64::INFINITY),
        (-0.5, -1.0),
    ];
    for m in models() {
        for (a, pe0) in bad {
            let r = m.rate(a, pe0);
            assert!(r.is_err(), "{}: rate({a}, {pe0}) = {r:?}", m.name());
            let mut ws = RateWorkspace::new();
            let r = m.rate_with(a, pe0, &mut ws);
            assert!(r.is_err(), "{}: rate_with({a}, {pe0}) = {r:?}", m.name());
        }
        if let Some(r) = m.propagate(-0.5, 3.0, 1.0) {
            assert!(r.is_err(), "{}: propagate(-0.5) = {r:?}", m.name());
        }
        if let Some(r) = m.propagate(f64::NAN, 3.0, 1.0) {
            assert!(r.is_err(), "{}: propagate(NaN) = {r:?}", m.name());
        }
        if let Some(r) = m.propagate(0.5, 3.0, -1.0) {
            assert!(
                r.as_ref().map_or(true, |v| v.is_finite()),
                "{}: propagate(dt < 0) = {r:?}",
                m.name()
            );
        }
    }
}

/// `steady_abar` of a negative or NaN Péclet number should be an error.
#[test]
fn steady_radius_of_a_bad_peclet_number_is_an_error() {
    let mut wrong = Vec::new();
    for m in models() {
        for pe0 in [-1.0, f64::NAN, f64::INFINITY] {
            if let Ok(v) = m.steady_abar(pe0) {
                wrong.push(format!("{}: steady_abar({pe0}) = Ok({v})", m.name()));
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
}

/// The trait documents `rate` for `abar > 0`; at `ā = 0` the indentation law is
/// singular (`ā̇ = ∞`), which should be an error too.
#[test]
fn rate_at_zero_radius_is_an_error() {
    let mut wrong = Vec::new();
    for m in models() {
        for pe0 in [0.0, 3.0] {
            if let Ok(r) = m.rate(0.0, pe0) {
                wrong.push(format!(
                    "{}: rate(0, {pe0}) = Ok(abar_dot = {})",
                    m.name(),
                    r.abar_dot
                ));
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
}
