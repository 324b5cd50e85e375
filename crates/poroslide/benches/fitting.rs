//! Fitting benchmarks (performance targets):
//! - an indentation fit of 1000 points (target ≤ 5 ms);
//! - a campaign fit of 10 sliding runs × 200 points with the numerical model
//!   (target ≤ 10 s on one core: run with `RAYON_NUM_THREADS=1`).
//!
//! `cargo bench -p poroslide --bench fitting`

use criterion::{criterion_group, criterion_main, Criterion};
use poroslide::{
    fit::CampaignOptions, fit::CampaignRun, fit::IndentationOptions, fit::RunKind, fit_campaign,
    fit_indentation, numerical::NumericalModel, synthetic::synthetic_indentation,
    synthetic::synthetic_sliding, synthetic::MeasurementNoise, ContactSetup, Film, NumericalConfig,
    Protocol, Series,
};

fn indentation(c: &mut Criterion) {
    let setup = ContactSetup::paper_default();
    let times: Vec<f64> = (1..=1000).map(|i| 60.0 * i as f64 / 1000.0).collect();
    let pts = synthetic_indentation(&setup, &times, 0.0, 0.5e-6, 7);
    let series = Series {
        file: "bench".into(),
        time_s: times,
        radius_m: Some(pts.iter().map(|p| p.a_m).collect()),
        force_n: None,
        radius_stderr_m: None,
        time_column: "t_s".into(),
        warnings: Vec::new(),
    };
    let options = IndentationOptions {
        thickness_m: 1.5e-6,
        probe_radius_m: 25.9e-3,
        load_n: 0.2,
        fit_time_offset: false,
    };
    c.bench_function("indentation fit, 1000 points", |b| {
        b.iter(|| fit_indentation(&series, &options).unwrap())
    });
}

fn campaign(c: &mut Criterion) {
    let truth = Film::new(
        1.5e-6,
        1.3 * Film::pdma().modulus_pa(),
        1.5 * Film::pdma().mobility_m4_per_n_s(),
    )
    .unwrap();
    let model = NumericalModel::new(NumericalConfig::default()).unwrap();
    let runs: Vec<CampaignRun> = (0..10)
        .map(|k| {
            let load = [0.1, 0.2, 0.4][k % 3];
            let velocity = [10e-6, 20e-6, 45e-6, 5e-6, 30e-6][k % 5];
            let static_time = [1.0, 3.0, 10.0, 30.0][k % 4];
            let setup = ContactSetup::new(truth, 25.9e-3, load).unwrap();
            let times = Protocol::uniform_times(0.0, 60.0, 200);
            let pts = synthetic_sliding(
                &setup,
                &model,
                (static_time, velocity),
                &times,
                &MeasurementNoise {
                    radius_m: 0.5e-6,
                    force_n: 0.0,
                    seed: k as u64,
                },
                None,
            )
            .unwrap();
            CampaignRun {
                name: format!("run{k}"),
                series: Series {
                    file: format!("run{k}"),
                    time_s: times,
                    radius_m: Some(pts.iter().map(|p| p.a_m).collect()),
                    force_n: Some(pts.iter().map(|p| p.ft_n).collect()),
                    radius_stderr_m: None,
                    time_column: "t_sli_s".into(),
                    warnings: Vec::new(),
                },
                load_n: load,
                kind: RunKind::Sliding {
                    velocity_m_per_s: velocity,
                    static_time_s: static_time,
                },
                use_force: false,
            }
        })
        .collect();
    // the paper's geometry: e0 = 1.5 µm, R = 25.9 mm
    let options = CampaignOptions::default();
    let mut group = c.benchmark_group("campaign");
    group.sample_size(10);
    group.bench_function("campaign fit, 10 sliding runs x 200 points", |b| {
        b.iter(|| {
            fit_campaign(
                &runs,
                &options,
                &poroslide::fit::InterfacialFit::default(),
                &|| {},
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, indentation, campaign);
criterion_main!(benches);
