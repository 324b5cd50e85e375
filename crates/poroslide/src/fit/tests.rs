use super::core::finite_difference_jacobian;
use super::indentation::IndentationProblem;
use super::transient::TransientProblem;
use super::*;
use crate::fit::InterfacialFit;
use crate::physics::parameters::{ContactSetup, Film};
use crate::synthetic::{
    synthetic_indentation, synthetic_transient, MeasurementNoise, RelaxationLaw,
};
use nalgebra::{DMatrix, DVector};

fn series(t: Vec<f64>, a: Vec<f64>, f: Option<Vec<f64>>) -> Series {
    Series {
        file: "synthetic".into(),
        time_s: t,
        radius_m: Some(a),
        force_n: f,
        radius_stderr_m: None,
        time_column: "t_s".into(),
        warnings: Vec::new(),
    }
}

fn indentation_data(
    setup: &ContactSetup,
    n: usize,
    end: f64,
    offset: f64,
    noise: f64,
    seed: u64,
) -> Series {
    let times: Vec<f64> = (0..n).map(|i| end * (i as f64 + 0.5) / n as f64).collect();
    let pts = synthetic_indentation(setup, &times, offset, noise, seed);
    series(
        pts.iter().map(|p| p.t_s).collect(),
        pts.iter().map(|p| p.a_m).collect(),
        None,
    )
}

fn paper_options(fit_time_offset: bool) -> IndentationOptions {
    IndentationOptions {
        thickness_m: 1.5e-6,
        probe_radius_m: 25.9e-3,
        load_n: 0.2,
        fit_time_offset,
    }
}

#[test]
fn indentation_recovers_the_paper_film() {
    let setup = ContactSetup::paper_default();
    let s = indentation_data(&setup, 300, 60.0, 0.0, 0.5e-6, 7);
    let fit = fit_indentation(&s, &paper_options(false)).unwrap();
    let a0 = fit.estimate(Parameter::A0).unwrap();
    let tau = fit.estimate(Parameter::Tau).unwrap();
    assert!((a0.value / 138e-6 - 1.0).abs() < 4.0 * a0.stderr / a0.value);
    assert!((tau.value / 19.0 - 1.0).abs() < 4.0 * tau.stderr / tau.value);
    let e = fit.estimate(Parameter::Modulus).unwrap();
    assert!((e.value / Film::pdma().modulus_pa() - 1.0).abs() < 0.02);
    assert!(fit.rms_residual > 0.3e-6 && fit.rms_residual < 0.7e-6);
    assert!(fit.summary.r_squared > 0.99);
    assert_eq!(fit.summary.points, 300);
}

#[test]
fn indentation_with_time_offset() {
    let setup = ContactSetup::paper_default();
    let times: Vec<f64> = (0..300).map(|i| 2.0 + i as f64 * 0.2).collect();
    let pts = synthetic_indentation(&setup, &times, 1.3, 0.3e-6, 3);
    let s = series(
        pts.iter().map(|p| p.t_s).collect(),
        pts.iter().map(|p| p.a_m).collect(),
        None,
    );
    let fit = fit_indentation(&s, &paper_options(true)).unwrap();
    let t0 = fit.estimate(Parameter::TimeOffset).unwrap();
    assert!((t0.value - 1.3).abs() < 4.0 * t0.stderr, "{t0:?}");
    let tau = fit.estimate(Parameter::Tau).unwrap();
    assert!((tau.value - 19.0).abs() < 4.0 * tau.stderr, "{tau:?}");
}

#[test]
fn analytic_jacobians_match_finite_differences() {
    let t: Vec<f64> = (1..60).map(|i| i as f64).collect();
    let a: Vec<f64> = t.iter().map(|_| 1e-4).collect();
    for offset in [None, Some(19.0)] {
        // per-point scales that differ, as weights from standard errors give
        let scales: Vec<f64> = t.iter().map(|t| 1e-4 * (1.0 + 0.01 * t)).collect();
        let mut p = IndentationProblem::new(&t, &a, scales);
        p.offset_unit = offset;
        let mut q = vec![(138e-6f64).ln(), 19f64.ln()];
        if offset.is_some() {
            q.push(0.02);
        }
        let ja = p.jacobian(&q).unwrap();
        let jn = finite_difference_jacobian(&p, &q, 1e-7).unwrap();
        assert!(
            (&ja - &jn).abs().max() < 1e-5 * ja.abs().max(),
            "{}",
            (&ja - &jn).abs().max()
        );
    }
    for (ai, fixed) in [(0.8e-4f64, None), (1.3e-4, None), (0.9e-4, Some(0.9e-4))] {
        let p = TransientProblem {
            t: &t,
            a: &a,
            scales: t.iter().map(|t| 1e-4 * (1.0 + 0.01 * t)).collect(),
            fixed_initial: fixed,
        };
        let mut q = vec![(1e-4f64).ln(), 7f64.ln()];
        if fixed.is_none() {
            q.push(ai.ln());
        }
        let ja = p.jacobian(&q).unwrap();
        let jn = finite_difference_jacobian(&p, &q, 1e-7).unwrap();
        assert!(
            (&ja - &jn).abs().max() < 1e-5 * ja.abs().max(),
            "{}",
            (&ja - &jn).abs().max()
        );
    }
}

/// Over many seeds the 95 % intervals contain the truth about 95 % of the time.
#[test]
fn indentation_coverage_over_200_seeds() {
    let setup = ContactSetup::paper_default();
    let (mut a0_in, mut tau_in, mut e_in) = (0, 0, 0);
    let seeds = 200;
    for seed in 0..seeds {
        let s = indentation_data(&setup, 60, 40.0, 0.0, 1e-6, 1000 + seed);
        let fit = fit_indentation(&s, &paper_options(false)).unwrap();
        a0_in += usize::from(fit.estimate(Parameter::A0).unwrap().covers(138e-6));
        tau_in += usize::from(fit.estimate(Parameter::Tau).unwrap().covers(19.0));
        e_in += usize::from(
            fit.estimate(Parameter::Modulus)
                .unwrap()
                .covers(Film::pdma().modulus_pa()),
        );
    }
    for (name, k) in [("a0", a0_in), ("tau", tau_in), ("E", e_in)] {
        let frac = k as f64 / seeds as f64;
        eprintln!("indentation coverage {name}: {frac}");
        assert!((0.9..=0.99).contains(&frac), "{name}: {frac}");
    }
}

#[test]
fn transient_coverage_over_200_seeds() {
    let (a_s, tau_s) = (128e-6, 7.0);
    let mut inside = [0usize; 3];
    let seeds = 200;
    let times: Vec<f64> = (0..80).map(|i| i as f64 * 0.5).collect();
    for seed in 0..seeds {
        let a_ini = if seed % 2 == 0 { 110e-6 } else { 140e-6 };
        let pts = synthetic_transient(
            &RelaxationLaw {
                steady_radius_m: a_s,
                relaxation_time_s: tau_s,
                initial_radius_m: a_ini,
                steady_force_n: 0.1,
            },
            &times,
            &MeasurementNoise {
                radius_m: 0.7e-6,
                force_n: 0.0,
                seed,
            },
            None,
        )
        .unwrap();
        let s = series(times.clone(), pts.iter().map(|p| p.a_m).collect(), None);
        let fit = fit_transient(&s, &TransientOptions::default()).unwrap();
        inside[0] += usize::from(fit.estimate(Parameter::SteadyRadius).unwrap().covers(a_s));
        inside[1] += usize::from(
            fit.estimate(Parameter::RelaxationTime)
                .unwrap()
                .covers(tau_s),
        );
        inside[2] += usize::from(
            fit.estimate(Parameter::InitialRadius)
                .unwrap()
                .covers(a_ini),
        );
    }
    for (name, k) in ["a_s", "tau_s", "a_ini"].iter().zip(inside) {
        let frac = k as f64 / seeds as f64;
        eprintln!("transient coverage {name}: {frac}");
        assert!((0.9..=0.99).contains(&frac), "{name}: {frac}");
    }
}

#[test]
fn transient_reports_prediction_and_kind() {
    let times: Vec<f64> = (0..100).map(|i| i as f64 * 0.4).collect();
    let pts = synthetic_transient(
        &RelaxationLaw {
            steady_radius_m: 128e-6,
            relaxation_time_s: 7.0,
            initial_radius_m: 140e-6,
            steady_force_n: 0.1,
        },
        &times,
        &MeasurementNoise {
            radius_m: 0.3e-6,
            force_n: 0.0,
            seed: 1,
        },
        None,
    )
    .unwrap();
    let s = series(times.clone(), pts.iter().map(|p| p.a_m).collect(), None);
    let fit = fit_transient(
        &s,
        &TransientOptions {
            initial_radius_m: None,
            tau_s: Some(19.0),
            a0_m: Some(138e-6),
        },
    )
    .unwrap();
    assert_eq!(fit.extra["transient"], Extra::Text("overshoot".into()));
    let Extra::Number(pred) = fit.extra["predicted_relaxation_time_s"] else {
        panic!()
    };
    assert!((pred - 19.0 * (128.0f64 / 138.0).powi(2)).abs() < 0.5);
    // fixed initial radius: two parameters
    let fit = fit_transient(
        &s,
        &TransientOptions {
            initial_radius_m: Some(140e-6),
            ..TransientOptions::default()
        },
    )
    .unwrap();
    assert_eq!(fit.summary.parameters, 2);
    assert!((fit.estimate(Parameter::RelaxationTime).unwrap().value - 7.0).abs() < 0.2);
}

/// Independent least squares: Gauss–Newton in SI parameters with an SVD solve and a
/// finite-difference Jacobian (no log parameters, no analytic derivatives, no LM).
fn gauss_newton(
    f: &dyn Fn(&[f64]) -> Vec<f64>,
    y: &[f64],
    mut p: Vec<f64>,
) -> (Vec<f64>, Vec<f64>) {
    let n = y.len();
    let jac = |p: &[f64]| {
        let columns: Vec<Vec<f64>> = (0..p.len())
            .map(|j| {
                let h = 1e-6 * p[j].abs().max(1e-3);
                let mut pp = p.to_vec();
                let mut pm = p.to_vec();
                pp[j] += h;
                pm[j] -= h;
                let (fp, fm) = (f(&pp), f(&pm));
                fp.iter()
                    .zip(&fm)
                    .map(|(a, b)| (a - b) / (2.0 * h))
                    .collect()
            })
            .collect();
        DMatrix::from_fn(n, p.len(), |i, j| columns[j][i])
    };
    for _ in 0..100 {
        let r = DVector::from_iterator(n, f(&p).iter().zip(y).map(|(m, y)| y - m));
        let j = jac(&p);
        let step = j.svd(true, true).solve(&r, 1e-14).unwrap();
        for (pi, s) in p.iter_mut().zip(step.iter()) {
            *pi += s;
        }
        if step.iter().zip(&p).all(|(s, p)| s.abs() < 1e-13 * p.abs()) {
            break;
        }
    }
    let r: Vec<f64> = f(&p).iter().zip(y).map(|(m, y)| y - m).collect();
    let s2 = r.iter().map(|v| v * v).sum::<f64>() / (n - p.len()) as f64;
    let j = jac(&p);
    let cov = (j.transpose() * &j).try_inverse().unwrap() * s2;
    let se = (0..p.len()).map(|i| cov[(i, i)].sqrt()).collect();
    (p, se)
}

#[test]
fn indentation_agrees_with_an_independent_gauss_newton() {
    let setup = ContactSetup::paper_default();
    for (seed, fit_offset) in [(11, false), (12, false), (13, true)] {
        let s = indentation_data(
            &setup,
            200,
            50.0,
            if fit_offset { 0.4 } else { 0.0 },
            0.8e-6,
            seed,
        );
        let fit = fit_indentation(&s, &paper_options(fit_offset)).unwrap();
        let t = s.time_s.clone();
        let model = move |p: &[f64]| -> Vec<f64> {
            let t0 = p.get(2).copied().unwrap_or(0.0);
            t.iter()
                .map(|&t| {
                    p[0] * crate::physics::circular::indentation_radius(((t - t0) / p[1]).max(0.0))
                        .unwrap()
                })
                .collect()
        };
        let mut start = vec![
            fit.estimate(Parameter::A0).unwrap().value * 1.03,
            fit.estimate(Parameter::Tau).unwrap().value * 0.95,
        ];
        let mut keys = vec![Parameter::A0, Parameter::Tau];
        if fit_offset {
            start.push(fit.estimate(Parameter::TimeOffset).unwrap().value + 0.1);
            keys.push(Parameter::TimeOffset);
        }
        let (p, se) = gauss_newton(&model, s.radius_m.as_ref().unwrap(), start);
        for (k, &key) in keys.iter().enumerate() {
            let e = fit.estimate(key).unwrap();
            let rel = (e.value - p[k]).abs() / p[k].abs().max(e.stderr);
            assert!(rel < 1e-4, "{key:?}: {} vs {}", e.value, p[k]);
            let rel_se = (e.stderr / se[k] - 1.0).abs();
            eprintln!(
                "independent check {key:?}: value rel diff {rel:.2e}, stderr rel diff {rel_se:.2e}"
            );
            assert!(rel_se < 0.1, "{key:?} stderr: {} vs {}", e.stderr, se[k]);
        }
    }
}

#[test]
fn transient_agrees_with_an_independent_gauss_newton() {
    let times: Vec<f64> = (0..120).map(|i| i as f64 * 0.3).collect();
    let pts = synthetic_transient(
        &RelaxationLaw {
            steady_radius_m: 128e-6,
            relaxation_time_s: 7.0,
            initial_radius_m: 112e-6,
            steady_force_n: 0.1,
        },
        &times,
        &MeasurementNoise {
            radius_m: 0.5e-6,
            force_n: 0.0,
            seed: 5,
        },
        None,
    )
    .unwrap();
    let s = series(times.clone(), pts.iter().map(|p| p.a_m).collect(), None);
    let fit = fit_transient(&s, &TransientOptions::default()).unwrap();
    let model = move |p: &[f64]| -> Vec<f64> {
        times
            .iter()
            .map(|&t| {
                p[0] * crate::physics::circular::indentation_radius_from(p[2] / p[0], t / p[1])
                    .unwrap()
            })
            .collect()
    };
    let keys = [
        Parameter::SteadyRadius,
        Parameter::RelaxationTime,
        Parameter::InitialRadius,
    ];
    let start: Vec<f64> = keys
        .iter()
        .map(|&k| fit.estimate(k).unwrap().value * 1.02)
        .collect();
    let (p, se) = gauss_newton(&model, s.radius_m.as_ref().unwrap(), start);
    for (k, &key) in keys.iter().enumerate() {
        let e = fit.estimate(key).unwrap();
        assert!((e.value / p[k] - 1.0).abs() < 1e-4, "{key:?}");
        assert!(
            (e.stderr / se[k] - 1.0).abs() < 0.1,
            "{key} stderr {} vs {}",
            e.stderr,
            se[k]
        );
    }
}

#[test]
fn power_law_of_circular_contacts_is_nine_halves() {
    // P36: Ft/F ∝ ā^{9/2} for a circular contact, so Ft/F_s = (a/a_s)^{9/2} exactly.
    let mut all = Vec::new();
    for (k, a_s) in [100e-6, 130e-6].iter().enumerate() {
        let times: Vec<f64> = (0..60).map(|i| i as f64).collect();
        let pts = synthetic_transient(
            &RelaxationLaw {
                steady_radius_m: *a_s,
                relaxation_time_s: 5.0,
                initial_radius_m: a_s * 0.8,
                steady_force_n: 0.05,
            },
            &times,
            &MeasurementNoise {
                radius_m: 0.0,
                force_n: 0.0,
                seed: k as u64,
            },
            None,
        )
        .unwrap();
        let mut s = series(
            times,
            pts.iter().map(|p| p.a_m).collect(),
            Some(pts.iter().map(|p| p.ft_n).collect()),
        );
        // add multiplicative noise to the force
        let mut noise = crate::synthetic::Noise::new(k as u64 + 10);
        for f in s.force_n.as_mut().unwrap() {
            *f *= (noise.draw(0.02)).exp();
        }
        all.push(s);
    }
    let fit = fit_power_law(
        &all,
        &PowerLawOptions {
            steady_from_s: Some(40.0),
            ..PowerLawOptions::default()
        },
    )
    .unwrap();
    let n = fit.estimate(Parameter::Exponent).unwrap();
    assert!((n.value - 4.5).abs() < 4.0 * n.stderr + 0.02, "{n:?}");
    assert!(n.stderr > 0.0 && n.stderr < 0.1);
}

#[test]
fn flat_data_is_not_identifiable_and_says_so() {
    let times: Vec<f64> = (0..30).map(|i| i as f64).collect();
    let s = series(times, vec![1e-4; 30], None);
    let e = fit_transient(&s, &TransientOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            FitError::NotIdentifiable { .. } | FitError::NotConverged { .. }
        ),
        "{e}"
    );
    let too_few = series(vec![1.0, 2.0], vec![1e-5, 2e-5], None);
    assert!(matches!(
        fit_indentation(&too_few, &paper_options(false)),
        Err(FitError::Data(DataError::TooFewPoints { .. }))
    ));
}

#[test]
fn campaign_recovers_a_film_from_sliding_and_indentation_runs() {
    // a film 1.5x stiffer and 2x more permeable than PDMA
    let truth = Film::new(
        1.5e-6,
        1.5 * Film::pdma().modulus_pa(),
        2.0 * Film::pdma().mobility_m4_per_n_s(),
    )
    .unwrap();
    let model = NumericalModel::new(NumericalConfig::default()).unwrap();
    let mut runs = Vec::new();
    for (k, (load, v, tsta)) in [(0.2, 45e-6, 3.0), (0.1, 20e-6, 10.0)].iter().enumerate() {
        let setup = ContactSetup::new(truth, 25.9e-3, *load).unwrap();
        let times: Vec<f64> = (0..40).map(|i| i as f64 * 0.75).collect();
        let pts = crate::synthetic::synthetic_sliding(
            &setup,
            &model,
            (*tsta, *v),
            &times,
            &MeasurementNoise {
                radius_m: 0.5e-6,
                force_n: 0.0,
                seed: k as u64,
            },
            None,
        )
        .unwrap();
        runs.push(CampaignRun {
            name: format!("run{k}"),
            series: Series {
                file: format!("run{k}"),
                time_s: pts.iter().map(|p| p.t_sli_s).collect(),
                radius_m: Some(pts.iter().map(|p| p.a_m).collect()),
                force_n: Some(pts.iter().map(|p| p.ft_n).collect()),
                radius_stderr_m: None,
                time_column: "t_sli_s".into(),
                warnings: Vec::new(),
            },
            load_n: *load,
            kind: RunKind::Sliding {
                velocity_m_per_s: *v,
                static_time_s: *tsta,
            },
            use_force: false,
        });
    }
    // the paper's geometry: e0 = 1.5 µm, R = 25.9 mm
    let options = CampaignOptions::default();
    let fit = fit_campaign(&runs, &options, &InterfacialFit::default(), &|| {}).unwrap();
    let e = fit.estimate(Parameter::Modulus).unwrap();
    let k = fit.estimate(Parameter::Mobility).unwrap();
    assert!(
        (e.value - truth.modulus_pa()).abs() < 4.0 * e.stderr,
        "{e:?}"
    );
    assert!(
        (k.value - truth.mobility_m4_per_n_s()).abs() < 4.0 * k.stderr,
        "{k:?}"
    );
    assert_eq!(fit.runs.len(), 2);
    assert!(fit.rms_residual < 0.8e-6);
}

use crate::numerical::{NumericalConfig, NumericalModel};

/// flat data (constant, or recorded only after the contact equilibrated)
/// carry no information on τ; the fit must say so instead of returning the bound the
/// optimizer stops at, with and without a fitted time offset.
#[test]
fn flat_indentation_data_have_no_information_on_tau() {
    let t: Vec<f64> = (1..60).map(f64::from).collect();
    let late: Vec<f64> = t.iter().map(|x| x + 2000.0).collect();
    for (times, radii) in [
        (t.clone(), vec![138e-6; t.len()]),
        // a real film, but 100 τ after contact: a(t) = a0 to rounding
        (late.clone(), vec![138e-6; late.len()]),
    ] {
        for offset in [false, true] {
            let data = series(times.clone(), radii.clone(), None);
            match fit_indentation(&data, &paper_options(offset)) {
                Err(FitError::NotIdentifiable { detail, .. }) => {
                    assert!(detail.contains("no information on tau"), "{detail}")
                }
                other => panic!("offset {offset}: expected no information on tau, got {other:?}"),
            }
        }
    }
}

/// a model failure inside a fit used to reach the user as "the model
/// cannot be evaluated". A sliding run at 90 µm/s after a 60 s hold has no
/// admissible SI shape at the PDMA film (Pe0 = 12.4, ā ≈ 1): the fit names the run
/// and the model's own reason (Pe0 and ā).
#[test]
fn campaign_fit_says_why_the_model_failed() {
    let times: Vec<f64> = (0..20).map(|i| i as f64).collect();
    let runs = vec![CampaignRun {
        name: "fast after a long hold".into(),
        series: Series {
            file: "fast.csv".into(),
            time_s: times.clone(),
            radius_m: Some(vec![130e-6; times.len()]),
            force_n: None,
            radius_stderr_m: None,
            time_column: "t_sli_s".into(),
            warnings: Vec::new(),
        },
        load_n: 0.2,
        kind: RunKind::Sliding {
            velocity_m_per_s: 90e-6,
            static_time_s: 60.0,
        },
        use_force: false,
    }];
    // the paper's geometry: e0 = 1.5 µm, R = 25.9 mm
    let options = CampaignOptions::default();
    match fit_campaign(&runs, &options, &InterfacialFit::default(), &|| {}) {
        Err(FitError::Model { run, reason, .. }) => {
            assert_eq!(run, "fast after a long hold");
            assert!(reason.contains("no admissible contact shape"), "{reason}");
            assert!(reason.contains("Pe0 = 12.3"), "{reason}");
        }
        other => panic!("expected a model error, got {other:?}"),
    }
}

/// One sliding run of synthetic radii (noise 0.5 µm, seed 3) of `model` at `setup`:
/// a 5 s hold, then sliding at 45 µm/s, sampled at the sliding times `times`.
fn sliding_run_after_5s_at_45um_per_s(
    setup: &ContactSetup,
    model: &NumericalModel,
    times: &[f64],
) -> CampaignRun {
    let pts = crate::synthetic::synthetic_sliding(
        setup,
        model,
        (5.0, 45e-6),
        times,
        &MeasurementNoise {
            radius_m: 0.5e-6,
            force_n: 0.0,
            seed: 3,
        },
        None,
    )
    .unwrap();
    CampaignRun {
        name: "run".into(),
        series: Series {
            file: "run".into(),
            time_s: pts.iter().map(|p| p.t_sli_s).collect(),
            radius_m: Some(pts.iter().map(|p| p.a_m).collect()),
            force_n: None,
            radius_stderr_m: None,
            time_column: "t_sli_s".into(),
            warnings: Vec::new(),
        },
        load_n: 0.2,
        kind: RunKind::Sliding {
            velocity_m_per_s: 45e-6,
            static_time_s: 5.0,
        },
        use_force: false,
    }
}

/// results are pure functions of their inputs. A model fit run twice in one
/// process, and on 1 or 2 threads, gives bit-identical reports (the finite-difference
/// Jacobian used to amplify the history dependence of the old warm starts).
#[test]
fn model_fits_are_bit_identical_when_repeated_and_on_any_thread_count() {
    let truth = Film::new(
        1.5e-6,
        1.2 * Film::pdma().modulus_pa(),
        1.5 * Film::pdma().mobility_m4_per_n_s(),
    )
    .unwrap();
    let model = NumericalModel::new(NumericalConfig::default()).unwrap();
    let setup = ContactSetup::new(truth, 25.9e-3, 0.2).unwrap();
    let times: Vec<f64> = (0..25).map(|i| i as f64 * 1.2).collect();
    let runs = vec![sliding_run_after_5s_at_45um_per_s(&setup, &model, &times)];
    // the paper's geometry: e0 = 1.5 µm, R = 25.9 mm
    let options = CampaignOptions::default();
    let first = fit_campaign(&runs, &options, &InterfacialFit::default(), &|| {}).unwrap();
    let again = fit_campaign(&runs, &options, &InterfacialFit::default(), &|| {}).unwrap();
    assert_eq!(first, again);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let other = pool
            .install(|| fit_campaign(&runs, &options, &InterfacialFit::default(), &|| {}).unwrap());
        assert_eq!(first, other, "{threads} threads");
    }
}

/// The covariance of the estimates in `details` has the squared standard errors on
/// its diagonal, is symmetric, and is zero for a value held fixed; the starting
/// values and the data window are those of the fit.
#[test]
fn details_carry_the_covariance_start_and_window() {
    let setup = ContactSetup::paper_default();
    let data = indentation_data(&setup, 80, 60.0, 0.0, 0.3e-6, 11);
    let fit = fit_indentation(&data, &paper_options(false)).unwrap();
    let c = &fit.details.covariance;
    assert_eq!(c.len(), fit.estimates.len());
    for (i, e) in fit.estimates.iter().enumerate() {
        assert_eq!(c[i].len(), fit.estimates.len());
        assert_eq!(c[i][i].max(0.0).sqrt(), e.stderr, "{}", e.name);
        for j in 0..i {
            assert!((c[i][j] - c[j][i]).abs() <= 1e-12 * (c[i][i] * c[j][j]).sqrt());
        }
    }
    // E = 4 R e0 F/(π a0⁴) is perfectly anticorrelated with a0
    let (ia, ie) = (0, 2);
    assert_eq!(fit.estimates[ie].parameter, Parameter::Modulus);
    let rho = c[ia][ie] / (c[ia][ia] * c[ie][ie]).sqrt();
    assert!((rho + 1.0).abs() < 1e-9, "{rho}");
    assert_eq!(
        fit.details.start.iter().map(|s| s.0).collect::<Vec<_>>(),
        vec![Parameter::A0, Parameter::Tau]
    );
    let w = &fit.details.windows[0];
    assert_eq!(
        (w.first_s, w.last_s, w.points),
        (Some(data.time_s[0]), Some(data.time_s[79]), 80)
    );

    let law = RelaxationLaw {
        steady_radius_m: 128e-6,
        relaxation_time_s: 7.0,
        initial_radius_m: 110e-6,
        steady_force_n: 0.03,
    };
    let times: Vec<f64> = (-5..40).map(f64::from).collect();
    let pts = synthetic_transient(
        &law,
        &times,
        &MeasurementNoise {
            radius_m: 0.5e-6,
            force_n: 0.0,
            seed: 5,
        },
        None,
    )
    .unwrap();
    let data = series(times, pts.iter().map(|p| p.a_m).collect(), None);
    let options = TransientOptions {
        initial_radius_m: Some(110e-6),
        ..TransientOptions::default()
    };
    let fit = fit_transient(&data, &options).unwrap();
    let c = &fit.details.covariance;
    assert_eq!(fit.estimates[2].parameter, Parameter::InitialRadius);
    assert!(c[2].iter().all(|v| *v == 0.0) && c.iter().all(|row| row[2] == 0.0));
    assert_eq!(fit.details.start.len(), 2);
    // points before sliding are left out
    let w = &fit.details.windows[0];
    assert_eq!((w.first_s, w.last_s, w.points), (Some(0.0), Some(39.0), 40));
}

/// A triggered interrupt stops a model fit with `FitError::Interrupted`; an
/// untriggered token gives the same report as any other.
#[test]
fn campaign_fit_stops_when_interrupted() {
    let model = NumericalModel::new(NumericalConfig::default()).unwrap();
    let setup = ContactSetup::paper_default();
    let times: Vec<f64> = (0..20).map(|i| i as f64 * 1.5).collect();
    let runs = vec![sliding_run_after_5s_at_45um_per_s(&setup, &model, &times)];
    let options = CampaignOptions {
        start_modulus_pa: Some(0.5 * Film::pdma().modulus_pa()),
        ..CampaignOptions::default()
    };
    let plain = fit_campaign(&runs, &options, &InterfacialFit::default(), &|| {}).unwrap();
    let token = crate::Interrupt::new();
    let watched = CampaignOptions {
        interrupt: token.clone(),
        ..options.clone()
    };
    assert_eq!(
        fit_campaign(&runs, &watched, &InterfacialFit::default(), &|| {}).unwrap(),
        plain
    );
    // triggered from the progress callback after a few run simulations
    let count = std::sync::atomic::AtomicUsize::new(0);
    let progress = || {
        if count.fetch_add(1, std::sync::atomic::Ordering::Relaxed) == 3 {
            token.trigger();
        }
    };
    assert_eq!(
        fit_campaign(&runs, &watched, &InterfacialFit::default(), &progress),
        Err(FitError::Interrupted)
    );
    assert!(count.load(std::sync::atomic::Ordering::Relaxed) < plain.summary.evaluations);
    // a token triggered before the start stops the fit at once
    assert_eq!(
        fit_campaign(&runs, &watched, &InterfacialFit::default(), &|| {}),
        Err(FitError::Interrupted)
    );
}

#[test]
fn radius_standard_errors_weight_the_indentation_fit() {
    // A clean indentation with five points pushed 20 µm off: given large standard
    // errors they barely count, and the fit finds the truth; unweighted it does not.
    let setup = crate::ContactSetup::paper_default();
    let times: Vec<f64> = (1..=60).map(f64::from).collect();
    let data = crate::synthetic::synthetic_indentation(&setup, &times, 0.0, 0.05e-6, 3);
    let mut a: Vec<f64> = data.iter().map(|p| p.a_m).collect();
    let mut stderr = vec![0.05e-6; a.len()];
    for i in [5, 6, 7, 8, 9] {
        a[i] += 20e-6;
        stderr[i] = 50e-6;
    }
    let options = IndentationOptions {
        thickness_m: 1.5e-6,
        probe_radius_m: 25.9e-3,
        load_n: 0.2,
        fit_time_offset: false,
    };
    let mut s = series(times, a, None);
    let unweighted = fit_indentation(&s, &options).unwrap();
    s.radius_stderr_m = Some(stderr);
    let weighted = fit_indentation(&s, &options).unwrap();
    let tau = |r: &FitReport| r.estimate(Parameter::Tau).unwrap().value;
    assert!((tau(&weighted) - 19.0).abs() < 0.1, "{}", tau(&weighted));
    assert!(
        (tau(&unweighted) - 19.0).abs() > 0.5,
        "{}",
        tau(&unweighted)
    );
    // the residuals reported stay in metres, unweighted
    let r = &weighted.residuals[5];
    assert!((r.observed - r.fitted - r.residual).abs() < 1e-12);
    assert!(r.residual.abs() > 15e-6);
    s.radius_stderr_m.as_mut().unwrap()[0] = 0.0;
    assert!(matches!(
        fit_indentation(&s, &options),
        Err(FitError::Input { .. })
    ));
}
