//! Fitting the interfacial friction of MODEL.md §11 beside the poroelastic one:
//! parameter recovery on seeded synthetic data (`c`, `τ_0` from one sliding run;
//! `β` from a campaign at three velocities), the default changing nothing, and a
//! steady-state file refused as not identifiable.
//!
//! The seeded coverage study of docs/validation.md is the example
//! `interfacial_coverage` (`cargo run --release -p poroslide --example
//! interfacial_coverage -- --seeds 100 --seeds-campaign 40`); these tests use a few
//! seeds of the same experiment, shared with it.

#[path = "../examples/interfacial_coverage/experiment.rs"]
mod experiment;

use experiment::{fit_stress, options, run, truth, TRUTH_BETA, TRUTH_C, TRUTH_TAU0};
use poroslide::{
    fit::CampaignRun, fit::InterfacialFit, fit::Parameter, fit_campaign, FitError, FitReport,
    InterfacialFriction,
};

/// Whether each of `parameters` covers its truth in the report's 95 % interval.
fn covered(report: &FitReport, truths: &[(Parameter, f64)]) -> Vec<bool> {
    truths
        .iter()
        .map(|&(p, t)| report.estimate(p).unwrap().covers(t))
        .collect()
}

#[test]
fn the_default_friction_fit_is_the_plain_fit() {
    let data = [run(45e-6, &InterfacialFriction::default(), 3, 0.0)];
    let plain = fit_campaign(
        &data,
        &options(),
        &poroslide::fit::InterfacialFit::default(),
        &|| {},
    )
    .unwrap();
    let with = fit_campaign(&data, &options(), &InterfacialFit::default(), &|| {}).unwrap();
    assert_eq!(plain, with);
}

#[test]
fn one_run_with_a_transient_recovers_c_and_tau0() {
    let seeds = 1..=6u64;
    let mut hits = [0usize; 2];
    for seed in seeds.clone() {
        let data = [run(45e-6, &truth(0.0), seed, 0.0)];
        let fit = fit_stress(&data, false).unwrap();
        let c = fit.estimate(Parameter::FrictionPrefactor).unwrap();
        let t = fit.estimate(Parameter::InterfacialStress).unwrap();
        // a usable precision, not only a covering interval
        assert!(t.stderr < 0.2 * TRUTH_TAU0, "{t:?}");
        assert!((c.value - TRUTH_C).abs() < 5.0 * c.stderr, "{c:?}");
        let rho = match fit.extra.get("correlation_c_tau_0") {
            Some(poroslide::fit::Extra::Number(r)) => *r,
            other => panic!("no correlation: {other:?}"),
        };
        assert!(rho < 0.0 && rho > -1.0, "{rho}");
        for (h, c) in hits.iter_mut().zip(covered(
            &fit,
            &[
                (Parameter::FrictionPrefactor, TRUTH_C),
                (Parameter::InterfacialStress, TRUTH_TAU0),
            ],
        )) {
            *h += usize::from(c);
        }
    }
    // 95 % intervals: at least 5 of 6 cover (probability 0.97 for exact intervals)
    assert!(hits.iter().all(|h| *h >= 5), "{hits:?}");
}

#[test]
fn a_steady_state_file_cannot_tell_c_from_tau0() {
    // the same experiment, recorded from 150 s of sliding on (τ_s ≈ 17 s)
    let data = [run(45e-6, &truth(0.0), 1, 150.0)];
    match fit_stress(&data, false) {
        Err(FitError::NotIdentifiable { detail, .. }) => {
            assert!(
                detail.contains("c and tau_0 cannot be told apart"),
                "{detail}"
            )
        }
        other => panic!("expected NotIdentifiable, got {other:?}"),
    }
}

#[test]
fn three_velocities_recover_beta() {
    let data: Vec<CampaignRun> = [10e-6, 20e-6, 45e-6]
        .iter()
        .enumerate()
        .map(|(k, v)| run(*v, &truth(TRUTH_BETA), 100 + k as u64, 0.0))
        .collect();
    let fit = fit_stress(&data, true).unwrap();
    let b = fit.estimate(Parameter::InterfacialLogSlope).unwrap();
    assert!(b.covers(TRUTH_BETA), "{b:?}");
    assert!(b.stderr < 0.5 * TRUTH_BETA, "{b:?}");
    assert!(fit.extra.contains_key("correlation_c_beta"));
    // one velocity has no information on β
    let one = [data[2].clone()];
    assert!(matches!(
        fit_stress(&one, true),
        Err(FitError::Input { .. })
    ));
}
