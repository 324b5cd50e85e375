//! Fitting the interfacial friction of MODEL.md §11 beside the poroelastic one:
//! parameter recovery on seeded synthetic data (`c`, `τ_0` from one sliding run;
//! `β` from a campaign at three velocities), the default changing nothing, and a
//! steady-state file refused as not identifiable.
//!
//! The seeded coverage study of docs/validation.md is the ignored test
//! `coverage_study` (`cargo test -p poroslide --test interfacial_fit -- --ignored
//! --nocapture`); the non-ignored tests use a few seeds of the same experiment.

use poroslide::{
    fit_campaign, fit_campaign_with_friction, synthetic_sliding_with_friction, CampaignOptions,
    CampaignRun, ContactSetup, FitError, FitReport, InterfacialFit, InterfacialFriction,
    MeasurementNoise, NumericalConfig, NumericalModel, Parameter, Protocol, RunKind, Series,
};

/// The truth of the synthetic experiments: PDMA film, 200 mN, `c = 1`,
/// `τ_0 = 0.5 MPa` at `v_ref = 1 µm/s`, `β = 0.1 MPa` (about a fifth of the friction
/// at 45 µm/s is interfacial).
const TRUTH_C: f64 = 1.0;
const TRUTH_TAU0: f64 = 0.5e6;
const TRUTH_BETA: f64 = 0.1e6;
const RADIUS_NOISE_M: f64 = 0.5e-6;
const FORCE_NOISE_N: f64 = 0.5e-3;

fn truth(beta: f64) -> InterfacialFriction {
    InterfacialFriction::new(TRUTH_C, TRUTH_TAU0, beta, 1e-6).unwrap()
}

fn options() -> CampaignOptions {
    // PDMA thickness, 25.9 mm probe, default numerical model
    CampaignOptions::default()
}

/// A synthetic static-then-slide run (3 s hold, 40 s of sliding, 80 points) with
/// the law `law`, keeping the samples from `from_s` of sliding on.
fn run(velocity: f64, law: &InterfacialFriction, seed: u64, from_s: f64) -> CampaignRun {
    let setup = ContactSetup::paper_default();
    let model = NumericalModel::new(NumericalConfig::default()).unwrap();
    let static_time = 3.0;
    let times = Protocol::uniform_times(0.0, from_s + 40.0, 80);
    let points = synthetic_sliding_with_friction(
        &setup,
        &model,
        static_time,
        velocity,
        &times,
        &MeasurementNoise {
            radius_m: RADIUS_NOISE_M,
            force_n: FORCE_NOISE_N,
            seed,
        },
        law,
    )
    .unwrap();
    let points: Vec<_> = points.into_iter().filter(|p| p.t_sli_s >= from_s).collect();
    CampaignRun {
        name: format!("{} um/s, seed {seed}", velocity * 1e6),
        series: Series {
            file: format!("synthetic-{seed}.csv"),
            time_s: points.iter().map(|p| p.t_sli_s).collect(),
            radius_m: Some(points.iter().map(|p| p.a_m).collect()),
            force_n: Some(points.iter().map(|p| p.ft_n).collect()),
            radius_stderr_m: None,
            time_column: "t_sli_s".into(),
            warnings: Vec::new(),
        },
        load_n: 0.2,
        kind: RunKind::Sliding {
            velocity_m_per_s: velocity,
            static_time_s: static_time,
        },
        use_force: true,
    }
}

fn fit_stress(runs: &[CampaignRun], slope: bool) -> Result<FitReport, FitError> {
    let friction = InterfacialFit {
        law: InterfacialFriction::default(),
        fit_stress: true,
        fit_log_slope: slope,
    };
    fit_campaign_with_friction(runs, &options(), &friction, &|| {})
}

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
    let plain = fit_campaign(&data, &options(), &|| {}).unwrap();
    let with =
        fit_campaign_with_friction(&data, &options(), &InterfacialFit::default(), &|| {}).unwrap();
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
            Some(poroslide::Extra::Number(r)) => *r,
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

/// The coverage study of docs/validation.md: `SEEDS` single-run fits (c, τ_0) and
/// `SEEDS_CAMPAIGN` three-velocity campaigns (c, τ_0, β). Prints a table.
#[test]
#[ignore = "slow: the seeded coverage study of docs/validation.md (minutes)"]
fn coverage_study() {
    let seeds: u64 = std::env::var("SEEDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100);
    let seeds_campaign: u64 = std::env::var("SEEDS_CAMPAIGN")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40);
    let single = [
        (Parameter::FrictionPrefactor, TRUTH_C),
        (Parameter::InterfacialStress, TRUTH_TAU0),
    ];
    report(
        "single run, 45 um/s: c, tau_0",
        &single,
        (1..=seeds).map(|seed| fit_stress(&[run(45e-6, &truth(0.0), seed, 0.0)], false)),
    );
    let campaign = [
        (Parameter::FrictionPrefactor, TRUTH_C),
        (Parameter::InterfacialStress, TRUTH_TAU0),
        (Parameter::InterfacialLogSlope, TRUTH_BETA),
    ];
    report(
        "campaign, 10, 20, 45 um/s: c, tau_0, beta",
        &campaign,
        (1..=seeds_campaign).map(|seed| {
            let data: Vec<CampaignRun> = [10e-6, 20e-6, 45e-6]
                .iter()
                .enumerate()
                .map(|(k, v)| run(*v, &truth(TRUTH_BETA), 1000 * seed + k as u64, 0.0))
                .collect();
            fit_stress(&data, true)
        }),
    );
}

fn report(
    title: &str,
    truths: &[(Parameter, f64)],
    fits: impl Iterator<Item = Result<FitReport, FitError>>,
) {
    let mut n = 0usize;
    let mut failed = 0usize;
    let mut hits = vec![0usize; truths.len()];
    let mut errors = vec![Vec::new(); truths.len()];
    let mut stderrs = vec![Vec::new(); truths.len()];
    let mut correlations: std::collections::BTreeMap<String, Vec<f64>> = Default::default();
    for fit in fits {
        n += 1;
        let Ok(fit) = fit else {
            failed += 1;
            continue;
        };
        for (k, v) in &fit.extra {
            if let (true, poroslide::Extra::Number(x)) = (k.starts_with("correlation"), v) {
                correlations.entry(k.clone()).or_default().push(*x);
            }
        }
        for (k, &(p, t)) in truths.iter().enumerate() {
            let e = fit.estimate(p).unwrap();
            hits[k] += usize::from(e.covers(t));
            errors[k].push((e.value - t) / t);
            stderrs[k].push(e.stderr / t);
        }
    }
    println!("{title}: {n} seeds, {failed} fits failed");
    for (k, (p, _)) in truths.iter().enumerate() {
        let m = errors[k].len().max(1) as f64;
        let bias = errors[k].iter().sum::<f64>() / m;
        let rms = (errors[k].iter().map(|e| e * e).sum::<f64>() / m).sqrt();
        let se = stderrs[k].iter().sum::<f64>() / m;
        println!(
            "  {:6} coverage {}/{} = {:.3}; relative error: mean {:+.4}, rms {:.4}; mean stderr {:.4}",
            p.name(),
            hits[k],
            errors[k].len(),
            hits[k] as f64 / m,
            bias,
            rms,
            se
        );
    }
    for (k, v) in &correlations {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        println!("  mean {k} = {mean:+.3}");
    }
}
