//! Transients and protocols (issue targets: a full numerical transient from ā_i to
//! within 1e-6 of ā_s ≤ 2 ms). `cargo bench -p poroslide --bench transient`.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use poroslide::{
    dynamics::transient::evolve, dynamics::transient::Evolution,
    dynamics::transient::IntegratorConfig, model::CircularModel, numerical::NumericalModel,
    physics::circular::indentation_radius, ContactSetup, NumericalConfig, Protocol,
};

/// Reduced time after which a transient from `ratio·ā_s` at Pe0 = 6.2 is within
/// 1e-6 of ā_s (found once, outside the timing).
fn settle_time(model: &NumericalModel, pe0: f64, ratio: f64) -> f64 {
    let steady = model.steady(pe0).unwrap().abar;
    let mut t = 1.0;
    loop {
        let Evolution { abar: a, .. } = evolve(
            model,
            ratio * steady,
            pe0,
            &[t],
            &IntegratorConfig::default(),
        )
        .unwrap();
        if (a[0] - steady).abs() < 1e-6 * steady {
            return t;
        }
        t *= 1.25;
    }
}

fn benches(c: &mut Criterion) {
    let pe0 = 19.0 * 45.0 / 138.0;
    let model = NumericalModel::new(NumericalConfig::default()).unwrap();
    for &ratio in &[0.89, 1.05] {
        let t_end = settle_time(&model, pe0, ratio);
        let steady = model.steady(pe0).unwrap().abar;
        let Evolution { stats, .. } = evolve(
            &model,
            ratio * steady,
            pe0,
            &[t_end],
            &IntegratorConfig::default(),
        )
        .unwrap();
        eprintln!(
            "transient from {ratio} a_s: settles by t/tau = {t_end:.2}, {} rate evaluations",
            stats.rhs_evaluations
        );
        c.bench_function(&format!("numerical_transient_{ratio}_as_to_1e-6"), |b| {
            b.iter(|| {
                evolve(
                    &model,
                    black_box(ratio * steady),
                    pe0,
                    &[t_end],
                    &IntegratorConfig::default(),
                )
                .unwrap()
            })
        });
    }
    c.bench_function("indentation_radius_inversion", |b| {
        b.iter(|| indentation_radius(black_box(0.37)).unwrap())
    });
    let setup = ContactSetup::paper_default();
    let protocol = Protocol::static_then_slide(setup, 20.0, 10e-6, 60.0);
    let times = Protocol::uniform_times(20.0, 80.0, 301);
    c.bench_function("slide_circular_301_points", |b| {
        b.iter(|| {
            protocol
                .simulate(
                    &CircularModel,
                    black_box(&times),
                    &IntegratorConfig::default(),
                    None,
                )
                .unwrap()
        })
    });
    let protocol45 = Protocol::static_then_slide(setup, 51.9, 45e-6, 60.0);
    let times45 = Protocol::uniform_times(51.9, 111.9, 301);
    c.bench_function("slide_numerical_301_points_pe6", |b| {
        b.iter(|| {
            protocol45
                .simulate(
                    &model,
                    black_box(&times45),
                    &IntegratorConfig::default(),
                    None,
                )
                .unwrap()
        })
    });
}

criterion_group!(transient, benches);
criterion_main!(transient);
