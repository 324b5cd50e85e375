//! Contact images: measuring one 600×600 synthetic frame at the paper's optics (target
//! ≥ 100 frames/s on one core, i.e. ≤ 10 ms) along a given direction and with the
//! direction found from the frame (`auto`, on a receded and on a circular contact),
//! and rendering one.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use poroslide::images::measure::{measure_frame, MeasureConfig, SlidingDirection};
use poroslide::images::synth::{render_frame, ContactLine, FrameContact, SynthConfig};

fn benches(c: &mut Criterion) {
    let synth = SynthConfig::default();
    let contact = FrameContact {
        t_s: 0.0,
        apex_x_px: 300.3,
        apex_y_px: 299.6,
        a_m: 138e-6,
        line: ContactLine::Ellipse { zeta: 0.95 },
        sliding_direction_rad: 0.0,
    };
    let (frame, _) = render_frame(&contact, &synth, 0).unwrap();
    let config = MeasureConfig::default();
    let mut g = c.benchmark_group("images");
    g.sample_size(20);
    g.bench_function("measure_frame_600x600", |b| {
        b.iter(|| measure_frame(black_box(&frame), &config).unwrap())
    });
    let auto = MeasureConfig {
        sliding_direction: SlidingDirection::Auto,
        ..MeasureConfig::default()
    };
    g.bench_function("measure_frame_600x600_auto", |b| {
        b.iter(|| measure_frame(black_box(&frame), &auto).unwrap())
    });
    let circle = FrameContact {
        line: ContactLine::Circle,
        ..contact.clone()
    };
    let (round, _) = render_frame(&circle, &synth, 2).unwrap();
    g.bench_function("measure_frame_600x600_auto_circle", |b| {
        b.iter(|| measure_frame(black_box(&round), &auto).unwrap())
    });
    g.bench_function("render_frame_600x600", |b| {
        b.iter(|| render_frame(black_box(&contact), &synth, 1).unwrap())
    });
    g.finish();
}

criterion_group!(images, benches);
criterion_main!(images);
