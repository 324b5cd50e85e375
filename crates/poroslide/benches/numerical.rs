//! Performance targets: warm `steady` ≤ 20 µs, cold ≤ 1 ms, warm `rate` ≲ 3 µs,
//! a 200-point warm-started Pe0 sweep ≤ 5 ms, a 300-call hinted transient-like
//! sequence of `rate` ≤ 2 ms.
//!
//! The model keeps no state between calls: "warm" means warm-started from
//! an explicit hint, the solution at the same or a nearby state.
use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};
use poroslide::{model::ContactState, numerical::NumericalModel, steady_sweep, NumericalConfig};

fn benches(c: &mut Criterion) {
    let warm = NumericalModel::new(NumericalConfig::default()).unwrap();
    let pes: Vec<f64> = (0..200).map(|k| 0.5 + 14.5 * k as f64 / 199.0).collect();
    let s6 = warm.steady(6.0).unwrap();
    let r9 = warm.rate(0.9, 6.0).unwrap();
    let path: Vec<f64> = (0..300)
        .map(|k| s6.abar * (1.05 - 0.05 * k as f64 / 299.0))
        .collect();
    for &a in &path {
        warm.rate(a, 6.0).unwrap();
    }
    // Single Pe0 repeated, warm-started from its previous solution.
    c.bench_function("steady_warm_pe6", |b| {
        b.iter(|| warm.steady_from(black_box(6.0), Some(&s6)).unwrap())
    });
    // Same, without any warm start (table built, cold root bracket).
    c.bench_function("steady_nohint_pe6", |b| {
        b.iter(|| warm.steady_from(black_box(6.0), None).unwrap())
    });
    c.bench_function("steady_sweep_200_pe0.5-15", |b| {
        b.iter(|| {
            steady_sweep(
                &warm,
                black_box(&pes),
                &|| {},
                &poroslide::Interrupt::default(),
            )
        })
    });
    // The Python package's reference: `ps.steady(np.linspace(0.5, 15, 10000))`
    // must run at this speed (within 10 %).
    let pes_10k: Vec<f64> = (0..10_000)
        .map(|k| 0.5 + 14.5 * k as f64 / 9_999.0)
        .collect();
    c.bench_function("steady_sweep_10000_pe0.5-15", |b| {
        b.iter(|| {
            steady_sweep(
                &warm,
                black_box(&pes_10k),
                &|| {},
                &poroslide::Interrupt::default(),
            )
        })
    });
    c.bench_function("steady_cold_pe6", |b| {
        b.iter_batched(
            || NumericalModel::new(NumericalConfig::default()).unwrap(),
            |m| m.steady(black_box(6.0)).unwrap(),
            BatchSize::PerIteration,
        )
    });
    c.bench_function("rate_warm_a0.9_pe6", |b| {
        b.iter(|| {
            warm.rate_from(black_box(0.9), black_box(6.0), Some(&r9))
                .unwrap()
        })
    });
    c.bench_function("rate_nohint_a0.9_pe6", |b| {
        b.iter(|| {
            warm.rate_from(black_box(0.9), black_box(6.0), None)
                .unwrap()
        })
    });
    let h = warm.rate_from(0.9005, 6.0, None).unwrap();
    c.bench_function("rate_hint_a0.9_pe6", |b| {
        b.iter(|| {
            warm.rate_from(black_box(0.9), black_box(6.0), Some(&h))
                .unwrap()
        })
    });
    c.bench_function("rate_circle_a0.6_pe6", |b| {
        b.iter(|| warm.rate(black_box(0.6), black_box(6.0)).unwrap())
    });
    c.bench_function("transient_300_rate_hinted_pe6", |b| {
        b.iter(|| {
            let mut hint: Option<ContactState> = None;
            let mut acc = 0.0;
            for &a in &path {
                let r = warm.rate_from(black_box(a), 6.0, hint.as_ref()).unwrap();
                acc += r.abar_dot;
                hint = Some(r);
            }
            acc
        })
    });
}

criterion_group!(numerical, benches);
criterion_main!(numerical);
