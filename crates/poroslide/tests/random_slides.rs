//! Random valid experiments over the documented input domain must give a clean
//! answer or a clean error — never a panic, a NaN or an unphysical number.
//!
//! Regression: about 1 in 100 random `slide` runs (mostly short slides after long
//! holds) end their integration a rounding error *below* the last output time; every
//! output time in that gap must still get a radius, not a panic.

use std::sync::Arc;

use poroslide::{
    dynamics::transient::IntegratorConfig, model::ApproximateModel, model::CircularModel,
    model::SteadySource, numerical::EdgeScope, numerical::NumericalModel,
    physics::edge::EdgeCriterion, physics::parameters::PAPER_PROBE_RADIUS_M, ContactModel,
    ContactSetup, Film, NumericalConfig, Protocol,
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
        edge: EdgeCriterion::new(band, scope),
        ..NumericalConfig::default()
    };
    let numerical = NumericalModel::new(config).expect("valid configuration");
    match choice {
        Choice::Numerical => Box::new(numerical),
        Choice::Approximate => Box::new(ApproximateModel::new(SteadySource::Model(Arc::new(
            numerical,
        )))),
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
        match protocol.simulate(model.as_ref(), &times, &IntegratorConfig::default(), None) {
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

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 400,
        rng_seed: RngSeed::Fixed(11),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// The whole documented domain (`poroslide::physics::parameters::DOMAIN`, README "Domain"):
    /// loads 1 µN–1 kN, probe radii 1 µm–10 m, films 1 nm–1 cm thick, moduli
    /// 1 Pa–1 TPa, mobilities 1e-30–1e-6, holds of 1e-3 to 1e9 τ, Péclet numbers
    /// 1e-3–20. A setup is accepted or refused with a message (a film thicker than
    /// the probe, …); an accepted one never panics nor gives a non-finite or
    /// unphysical number, a long hold ends at its equilibrium (ā → 1 at rest), and a
    /// slide answers cleanly or with a clean error.
    #[test]
    fn whole_domain_answers_cleanly_and_rests_at_equilibrium(
        load_n in log_uniform(1e-6, 1e3),
        radius_m in log_uniform(1e-6, 10.0),
        thickness_m in log_uniform(1e-9, 1e-2),
        modulus_pa in log_uniform(1.0, 1e12),
        mobility in log_uniform(1e-30, 1e-6),
        hold_over_tau in log_uniform(1e-3, 1e9),
        pe0 in log_uniform(1e-3, 20.0),
        approximate in any::<bool>(),
    ) {
        let setup = Film::new(thickness_m, modulus_pa, mobility)
            .map_err(|e| e.to_string())
            .and_then(|film| {
                ContactSetup::new(film, radius_m, load_n).map_err(|e| e.to_string())
            });
        let setup = match setup {
            Ok(s) => s,
            Err(message) => {
                prop_assert!(!message.is_empty());
                return Ok(());
            }
        };
        let scales = setup.scales();
        prop_assert!(scales.a0_m.is_finite() && scales.a0_m > 0.0, "{:?}", scales);
        prop_assert!(scales.tau_s.is_finite() && scales.tau_s > 0.0, "{:?}", scales);
        let hold = hold_over_tau * scales.tau_s;
        let velocity = pe0 * scales.a0_m / scales.tau_s;
        prop_assume!(hold.is_finite() && velocity.is_finite() && velocity > 0.0);
        // the indentation law: a long hold ends at a0 to machine precision
        let circle = CircularModel;
        let rest = Protocol::static_then_slide(setup, hold, velocity, 0.0);
        let times = rest.sample_times(5);
        match rest.simulate(&circle, &times, &IntegratorConfig::default(), None) {
            Ok(r) => {
                for s in &r.samples {
                    prop_assert!(s.abar.is_finite() && (0.0..=1.0 + 1e-12).contains(&s.abar), "{:?}", s);
                }
                let last = r.samples.last().unwrap();
                if hold_over_tau > 50.0 {
                    prop_assert!((last.abar - 1.0).abs() < 1e-9, "{:?}", last);
                }
            }
            Err(e) => prop_assert!(!e.to_string().to_ascii_lowercase().contains("nan")),
        }
        // then a short slide with a cheap model of either kind
        let model: Box<dyn ContactModel> = if approximate {
            Box::new(poroslide::model::ApproximateModel::new(poroslide::model::SteadySource::Given { abar: 0.9 }))
        } else {
            Box::new(CircularModel)
        };
        let slide = Protocol::static_then_slide(setup, hold, velocity, 5.0 * scales.tau_s);
        match slide.simulate(model.as_ref(), &slide.sample_times(9), &IntegratorConfig::default(), None) {
            Ok(r) => {
                for s in &r.samples {
                    prop_assert!(s.a_m.is_finite() && s.a_m >= 0.0, "{:?}", s);
                    prop_assert!(s.ft_n.is_finite() && s.ft_n >= 0.0, "{:?}", s);
                    prop_assert!(s.t_tot_s.is_finite() && s.t_sli_s.is_finite(), "{:?}", s);
                }
            }
            Err(e) => prop_assert!(!e.to_string().to_ascii_lowercase().contains("nan")),
        }
    }
}
