//! The free-contact-line model. Targets: warm steady ≤ 2 ms, warm rate
//! ≤ 1 ms, a full transient at Pe0 = 12.4 from ā = 1 to within 1e-6 of steady
//! ≤ 100 ms, a 200-point warm steady sweep ≤ 0.5 s (docs/performance.md has the
//! measured numbers).
use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};
use poroslide::{
    dynamics::transient::evolve, dynamics::transient::IntegratorConfig, free::FreeModel,
    model::ContactState, model::RateWorkspace, ContactModel, FreeConfig,
};

fn benches(c: &mut Criterion) {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let s6 = m.steady(6.0).unwrap();
    let r1 = m.rate(1.0, 12.4).unwrap();
    let mut g = c.benchmark_group("free");
    g.sample_size(10);
    g.bench_function("steady_warm_pe6.05_from_6", |b| {
        b.iter(|| m.steady_from(black_box(6.05), Some(&s6)).unwrap())
    });
    g.bench_function("rate_warm_abar0.995_from_1_pe12.4", |b| {
        b.iter(|| m.rate_from(black_box(0.995), 12.4, Some(&r1)).unwrap())
    });
    // The same rate as an ODE right-hand side uses it (ā̇ only, no dissipation
    // integral), warm-started from the state at ā = 1 (the workspace's copy is made
    // outside the timing).
    let mut seeded = RateWorkspace::for_rates_only();
    m.rate_with(1.0, 12.4, &mut seeded).unwrap();
    g.bench_function("rate_warm_abar0.995_from_1_pe12.4_without_friction", |b| {
        b.iter_batched(
            || seeded.clone(),
            |mut ws| m.rate_with(black_box(0.995), 12.4, &mut ws).unwrap(),
            BatchSize::SmallInput,
        )
    });
    g.bench_function("steady_cold_pe6", |b| {
        b.iter(|| m.steady(black_box(6.0)).unwrap())
    });
    let times: Vec<f64> = (0..=30).map(|i| 0.1 * i as f64).collect();
    g.bench_function("transient_pe12.4_from_1", |b| {
        b.iter(|| {
            evolve(
                &m,
                1.0,
                12.4,
                black_box(&times),
                &IntegratorConfig::default(),
            )
            .unwrap()
        })
    });
    // One chain, each point from the previous one (one core; the CLI's sweep cuts it
    // into parallel chains of 25).
    g.bench_function("steady_sweep_200_pe1-20_warm", |b| {
        b.iter(|| {
            let mut prev: Option<ContactState> = None;
            for i in 0..200 {
                let p = 1.0 + 19.0 * i as f64 / 199.0;
                prev = Some(m.steady_from(black_box(p), prev.as_ref()).unwrap());
            }
        })
    });
    // What `poroslide steady --model free --pe0 1.5:20 --points 200` and
    // `ps.steady(np.linspace(1.5, 20, 200), model="free")` run: the model interface's
    // sweep (each state with its dense check of the whole contour, chains in parallel).
    let pes: Vec<f64> = (0..200).map(|i| 1.5 + 18.5 * i as f64 / 199.0).collect();
    g.bench_function("steady_sweep_200_pe1.5-20_model_interface", |b| {
        b.iter(|| {
            poroslide::steady_sweep(
                &m,
                black_box(&pes),
                &|| {},
                &poroslide::Interrupt::default(),
            )
        })
    });
    g.finish();
}

criterion_group!(free, benches);
criterion_main!(free);
