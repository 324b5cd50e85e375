//! Random valid experiments over the documented input domain must give a clean
//! answer or a clean error — never a panic, a NaN or an unphysical number.
//!
//! Regression for issue 13: about 1 in 100 random `slide` runs (mostly short slides
//! after long holds) panicked inside diffsol's `solve_dense` ("Solver reached stop
//! time before consuming all t_eval points"), because the integrator declares its
//! stop time reached a rounding error *below* it.

use std::sync::Arc;

use poroslide::{
    approximate_from_numerical, CircularModel, ContactModel, ContactSetup, EdgeScope, Film,
    IntegratorConfig, NumericalConfig, NumericalModel, Protocol, PAPER_PROBE_RADIUS_M,
};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

#[derive(Debug, Clone, Copy)]
enum Choice {
    Numerical,
    Approximate,
    Circular,
}

fn model(choice: Choice, band: f64, scope: EdgeScope) -> Box<dyn ContactModel> {
    let config = NumericalConfig {
        edge_band: band,
        edge_scope: scope,
        ..NumericalConfig::default()
    };
    let numerical = NumericalModel::new(config).expect("valid configuration");
    match choice {
        Choice::Numerical => Box::new(numerical),
        Choice::Approximate => Box::new(approximate_from_numerical(Arc::new(numerical))),
        Choice::Circular => Box::new(CircularModel),
    }
}

/// Log-uniform in `[lo, hi]`.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 2000,
        rng_seed: RngSeed::Fixed(13),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// The documented domain (README, "Inputs"): loads 10 mN–1 N, velocities
    /// 0.1–100 µm/s, static times 0.1–1000 s, slides 0.1–100 s, 2–300 points,
    /// films within a factor 5 of the PDMA film (modulus, mobility) and 0.5–5 µm
    /// thick, edge band 1e-3–5e-2 on either scope, every model.
    #[test]
    fn random_slides_answer_cleanly(
        load_n in log_uniform(0.01, 1.0),
        velocity in log_uniform(0.1e-6, 100e-6),
        static_time in log_uniform(0.1, 1000.0),
        duration in log_uniform(0.1, 100.0),
        points in 2usize..300,
        modulus_factor in log_uniform(0.2, 5.0),
        mobility_factor in log_uniform(0.2, 5.0),
        thickness in log_uniform(0.5e-6, 5e-6),
        band in log_uniform(1e-3, 5e-2),
        axis in any::<bool>(),
        choice in prop_oneof![
            6 => Just(Choice::Numerical),
            2 => Just(Choice::Approximate),
            1 => Just(Choice::Circular),
        ],
    ) {
        let pdma = Film::pdma();
        let film = Film::new(
            thickness,
            pdma.modulus_pa() * modulus_factor,
            pdma.mobility_m4_per_n_s() * mobility_factor,
        )
        .unwrap();
        let setup = ContactSetup::new(film, PAPER_PROBE_RADIUS_M, load_n).unwrap();
        let scope = if axis { EdgeScope::Axis } else { EdgeScope::Contour };
        let model = model(choice, band, scope);
        let protocol = Protocol::static_then_slide(setup, static_time, velocity, duration);
        let times = Protocol::uniform_times(static_time, static_time + duration, points);
        match protocol.simulate(model.as_ref(), &times, &IntegratorConfig::default()) {
            Ok(report) => {
                prop_assert_eq!(report.samples.len(), points);
                for s in &report.samples {
                    prop_assert!(s.a_m.is_finite() && s.a_m > 0.0, "{:?}", s);
                    prop_assert!(s.ft_n.is_finite() && s.ft_n >= 0.0, "{:?}", s);
                    prop_assert!(s.abar.is_finite() && s.abar > 0.0 && s.abar < 2.0, "{:?}", s);
                }
            }
            // A clean error: it names the state where it failed, never a NaN.
            Err(e) => {
                let message = e.to_string();
                prop_assert!(!message.to_ascii_lowercase().contains("nan"), "{}", message);
            }
        }
    }
}
