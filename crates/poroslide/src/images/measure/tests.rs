use super::*;
use crate::images::optics::OpticsSpec;
use crate::images::synth::{render_frame, BrightSpot, ContactLine, FrameContact, SynthConfig};

fn contact(a_m: f64, zeta: f64, x: f64, y: f64, direction: f64) -> FrameContact {
    FrameContact {
        t_s: 0.0,
        apex_x_px: x,
        apex_y_px: y,
        a_m,
        line: ContactLine::Ellipse { zeta },
        sliding_direction_rad: direction,
    }
}

/// Errors of one measured frame, px (ζ unitless), and whether they sit within 2 σ.
struct Errors {
    a: f64,
    apex: f64,
    rear: f64,
    zeta: f64,
    /// Errors over their standard errors.
    z_a: f64,
    z_zeta: f64,
}

fn measure_case(
    synth: &SynthConfig,
    config: &MeasureConfig,
    c: &FrameContact,
    index: usize,
) -> (FrameMeasurement, Errors) {
    let (frame, truth) = render_frame(c, synth, index).unwrap();
    let m = measure_frame(&frame, config).unwrap();
    let px = synth.pixel_size_m;
    let a = (m.a_m.unwrap() - truth.a_m) / px;
    let zeta = m.zeta.unwrap() - truth.zeta;
    let errors = Errors {
        a,
        apex: (m.center_x_px.unwrap() - truth.center_x_px)
            .hypot(m.center_y_px.unwrap() - truth.center_y_px),
        rear: (m.rear_radius_m.unwrap() - truth.rear_radius_m) / px,
        zeta,
        z_a: a / (m.a_stderr_m.unwrap() / px),
        z_zeta: zeta / m.zeta_stderr.unwrap(),
    };
    (m, errors)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The quality bar on a set of frames: median |Δa| and |Δapex| ≤ 0.3 px, none beyond
/// 1 px, |Δζ| ≤ 0.005, |Δrear| ≤ 0.5 px, errors within 2 σ in ≥ 90 % of the frames.
fn check(errors: &[Errors], label: &str) {
    check_accuracy(errors, label);
    check_coverage(errors, label);
}

fn check_accuracy(errors: &[Errors], label: &str) {
    let a: Vec<f64> = errors.iter().map(|e| e.a.abs()).collect();
    let apex: Vec<f64> = errors.iter().map(|e| e.apex).collect();
    assert!(
        median(a.clone()) <= 0.3 && a.iter().all(|&x| x < 1.0),
        "{label}: |Δa| {a:?} px"
    );
    assert!(
        median(apex.clone()) <= 0.3 && apex.iter().all(|&x| x < 1.0),
        "{label}: |Δapex| {apex:?} px"
    );
    for e in errors {
        assert!(e.zeta.abs() <= 0.005, "{label}: Δζ {}", e.zeta);
        assert!(e.rear.abs() <= 0.5, "{label}: Δrear {} px", e.rear);
    }
}

/// Honest standard errors: errors within 2 σ in ≥ 90 % of the frames — with fewer
/// than 20 frames, where a calibrated σ misses that share by chance, at most two
/// outside 2 σ and none beyond 3.5 σ — and an RMS of error/σ between 0.5 and 1.5.
fn check_coverage(errors: &[Errors], label: &str) {
    for (name, z) in [
        ("a", errors.iter().map(|e| e.z_a).collect::<Vec<f64>>()),
        ("ζ", errors.iter().map(|e| e.z_zeta).collect()),
    ] {
        let n = z.len();
        let outside = z.iter().filter(|z| z.abs() > 2.0).count();
        let rms = (z.iter().map(|z| z * z).sum::<f64>() / n as f64).sqrt();
        let honest = if n >= 20 {
            outside as f64 <= 0.1 * n as f64
        } else {
            outside <= 2 && z.iter().all(|z| z.abs() <= 3.5)
        };
        assert!(
            honest && (0.5..=1.5).contains(&rms),
            "{label}: {name} error/σ {z:?} (rms {rms:.2})"
        );
    }
}

#[test]
fn the_paper_contact_is_measured_within_the_quality_bar() {
    let synth = SynthConfig::default();
    let config = MeasureConfig::default();
    let mut errors = Vec::new();
    for (i, zeta) in [1.0, 0.97, 0.9].into_iter().enumerate() {
        for k in 0..4 {
            let c = contact(
                138e-6,
                zeta,
                300.0 + 0.37 * k as f64,
                298.4 - 0.29 * k as f64,
                0.0,
            );
            let (m, e) = measure_case(&synth, &config, &c, 10 * i + k);
            assert_eq!(m.flags, Flags::default(), "{:?}", m.flags.names());
            assert!(m.fringe_contrast.unwrap() > 0.3);
            errors.push(e);
        }
    }
    check(&errors, "paper optics");
}

#[test]
fn mis_specified_optics_are_absorbed_by_the_fitted_spectrum() {
    let config = MeasureConfig::default();
    // Half the bandwidth lets the film's own fringes through: a documented limit
    // (docs/validation.md §9), not part of the bar.
    let cases = OpticsSpec::default()
        .perturbations()
        .into_iter()
        .filter(|(label, _)| *label != "bandwidth ÷ 2");
    let mut all = Vec::new();
    for (label, spec) in cases {
        let synth = SynthConfig {
            optics: Optics::new(spec).unwrap(),
            ..SynthConfig::default()
        };
        let errors: Vec<Errors> = [1.0, 0.9]
            .iter()
            .enumerate()
            .map(|(k, &zeta)| {
                measure_case(
                    &synth,
                    &config,
                    &contact(138e-6, zeta, 301.2 + 0.4 * k as f64, 299.7, 0.0),
                    40 + k,
                )
                .1
            })
            .collect();
        check_accuracy(&errors, label);
        all.extend(errors);
    }
    check(&all, "mis-specified optics");
}

/// The film's and the sphere's indices, the substrate's and the film's thickness
/// enter the image only through the amplitudes of the four reflections, i.e. the
/// background, the contact level and the contrast — all three fitted — while the gap
/// fringe `E(h) cos(q h)` the measurement fits depends on the water's index, the
/// spectrum and the aperture alone: the measurement is deliberately the same bits
/// whatever they are. The centre wavelength and the bandwidth are fitted too (the
/// fit starts from the wavelength the fringe radii give, and from the bandwidth
/// given); the given wavelength only sizes the fringe search: they move the result
/// by less than its standard errors, often not at all.
/// A named change of the optics the measurement assumes.
type OpticsChange<'a> = (&'a str, &'a dyn Fn(&mut OpticsSpec));

#[test]
fn the_indices_cancel_exactly_and_the_spectrum_is_fitted() {
    let synth = SynthConfig::default();
    let c = contact(138e-6, 0.9, 300.4, 299.3, 0.0);
    let (frame, _) = render_frame(&c, &synth, 3).unwrap();
    let reference = measure_frame(&frame, &MeasureConfig::default()).unwrap();
    let measured_with = |change: &dyn Fn(&mut OpticsSpec)| {
        let mut spec = OpticsSpec::default();
        change(&mut spec);
        let config = MeasureConfig {
            optics: Optics::new(spec).unwrap(),
            ..MeasureConfig::default()
        };
        measure_frame(&frame, &config).unwrap()
    };
    let invariant: [OpticsChange; 6] = [
        ("n_gel + 0.04", &|s| s.film_index += 0.04),
        ("n_gel − 0.04", &|s| s.film_index -= 0.04),
        ("n_glass", &|s| s.substrate_index = 1.50),
        ("n_sphere", &|s| s.sphere_index = 1.47),
        ("thickness", &|s| s.film_thickness_m *= 2.0),
        ("n_gel and n_sphere", &|s| {
            s.film_index = 1.38;
            s.sphere_index = 1.51;
        }),
    ];
    for (label, change) in invariant {
        assert_eq!(measured_with(change), reference, "{label}");
    }
    let fitted: [OpticsChange; 3] = [
        ("λ + 30 nm", &|s| s.wavelength_m += 30e-9),
        ("λ − 30 nm", &|s| s.wavelength_m -= 30e-9),
        ("bandwidth × 2", &|s| s.bandwidth_fwhm_m *= 2.0),
    ];
    for (label, change) in fitted {
        let m = measured_with(change);
        let (da, se_a) = (
            m.a_m.unwrap() - reference.a_m.unwrap(),
            reference.a_stderr_m.unwrap(),
        );
        let (dz, se_z) = (
            m.zeta.unwrap() - reference.zeta.unwrap(),
            reference.zeta_stderr.unwrap(),
        );
        assert!(
            da.abs() < se_a && dz.abs() < se_z,
            "{label}: Δa {da:e} m (σ {se_a:e}), Δζ {dz:e} (σ {se_z:e})"
        );
    }
}

#[test]
fn radii_and_pixel_sizes_across_the_range() {
    for (a_m, pixel_m, zeta) in [
        (40e-6, 0.5e-6, 0.95),
        (300e-6, 2e-6, 0.9),
        (90e-6, 1.2e-6, 1.0),
        (200e-6, 1.2e-6, 0.97),
    ] {
        let synth = SynthConfig {
            pixel_size_m: pixel_m,
            ..SynthConfig::default()
        };
        let config = MeasureConfig {
            pixel_size_m: pixel_m,
            ..MeasureConfig::default()
        };
        let (_, e) = measure_case(&synth, &config, &contact(a_m, zeta, 299.6, 300.8, 0.0), 60);
        check_accuracy(&[e], &format!("a = {a_m:e} m, pixel {pixel_m:e} m"));
    }
}

#[test]
fn a_contact_partly_outside_the_frame_is_flagged() {
    let synth = SynthConfig::default();
    let c = contact(138e-6, 1.0, 480.0, 300.0, std::f64::consts::PI);
    let (frame, truth) = render_frame(&c, &synth, 70).unwrap();
    let config = MeasureConfig {
        sliding_direction: SlidingDirection::Angle {
            rad: std::f64::consts::PI,
        },
        ..MeasureConfig::default()
    };
    let m = measure_frame(&frame, &config).unwrap();
    assert!(m.flags.has(Flags::OUTSIDE_FRAME), "{:?}", m.flags.names());
    assert!((m.a_m.unwrap() - truth.a_m).abs() < 1.0 * synth.pixel_size_m);
}

#[test]
fn a_bright_spot_inside_the_contact_is_flagged() {
    let synth = SynthConfig {
        camera: crate::images::synth::Camera {
            bright_spot: Some(BrightSpot {
                offset_x_bar: -0.3,
                offset_y_bar: 0.2,
                radius_m: 12e-6,
                gap_m: 100e-9,
            }),
            ..Default::default()
        },
        ..SynthConfig::default()
    };
    let (frame, _) = render_frame(&contact(138e-6, 1.0, 300.0, 300.0, 0.0), &synth, 71).unwrap();
    let m = measure_frame(&frame, &MeasureConfig::default()).unwrap();
    assert!(
        m.flags.has(Flags::BRIGHT_SPOT),
        "{:?} {m:?}",
        m.flags.names()
    );
}

#[test]
fn the_sliding_direction_is_found_from_the_line_and_reported() {
    let synth = SynthConfig::default();
    let auto = MeasureConfig {
        sliding_direction: SlidingDirection::Auto,
        ..MeasureConfig::default()
    };
    for (k, degrees) in [0.0, 57.0, 114.6, 200.0, 301.0].into_iter().enumerate() {
        let direction = f64::to_radians(degrees);
        let c = contact(138e-6, 0.9, 300.2, 299.7, direction);
        let (frame, truth) = render_frame(&c, &synth, 72 + k).unwrap();
        let m = measure_frame(&frame, &auto).unwrap();
        let found = m.sliding_direction_deg.unwrap();
        assert!((0.0..360.0).contains(&found), "{found}");
        // the smallest angle between the estimate and the truth
        let off = (found - degrees + 540.0).rem_euclid(360.0) - 180.0;
        assert!(off.abs() < 3.0, "{degrees}°: estimated {found}°");
        assert!(
            (m.zeta.unwrap() - truth.zeta).abs() < 0.01,
            "{degrees}°: ζ {:?}",
            m.zeta
        );
        assert!(
            (m.a_m.unwrap() - truth.a_m).abs() < synth.pixel_size_m,
            "{degrees}°"
        );
    }
    // A circular contact has no direction: auto reports the quick line's (the
    // noise's), and what it measures along it agrees with a given direction's
    // reading within the errors.
    let c = contact(138e-6, 1.0, 300.2, 299.7, 0.0);
    let (frame, truth) = render_frame(&c, &synth, 79).unwrap();
    let found = measure_frame(&frame, &auto).unwrap();
    let given = measure_frame(&frame, &MeasureConfig::default()).unwrap();
    assert!((0.0..360.0).contains(&found.sliding_direction_deg.unwrap()));
    let se_a = given.a_stderr_m.unwrap();
    assert!((found.a_m.unwrap() - given.a_m.unwrap()).abs() < 2.0 * se_a);
    assert!((found.a_m.unwrap() - truth.a_m).abs() < 3.0 * se_a);
    assert!((found.zeta.unwrap() - 1.0).abs() < 3.0 * found.zeta_stderr.unwrap());
    // a given direction is reported as given, in [0, 360)
    let given = MeasureConfig {
        sliding_direction: SlidingDirection::Angle {
            rad: f64::to_radians(-30.0),
        },
        ..MeasureConfig::default()
    };
    let c = contact(138e-6, 0.9, 300.0, 300.0, f64::to_radians(330.0));
    let (frame, _) = render_frame(&c, &synth, 80).unwrap();
    let m = measure_frame(&frame, &given).unwrap();
    assert!((m.sliding_direction_deg.unwrap() - 330.0).abs() < 1e-9);
}

#[test]
fn the_threshold_reading_sits_outside_the_edge_as_the_optics_say() {
    let optics = Optics::default();
    let offset = threshold_offset_m(&optics, 138e-6, 25.9e-3, 0.5).unwrap();
    // MODEL.md §12: ≈ 9 µm; from h½ = λ/(8 n2) alone: √(a² + 2R h½) − a = 9.4 µm.
    assert!((8e-6..11e-6).contains(&offset), "{offset:e}");
    assert!(threshold_offset_m(&optics, 138e-6, 25.9e-3, 0.25).unwrap() < offset);
    assert!(threshold_offset_m(&optics, 60e-6, 25.9e-3, 0.5).unwrap() > offset);
    // The threshold method on a synthetic frame reads that offset.
    let synth = SynthConfig::default();
    let (frame, truth) =
        render_frame(&contact(138e-6, 1.0, 300.0, 300.0, 0.0), &synth, 73).unwrap();
    let config = MeasureConfig {
        method: Method::Threshold { level: 0.5 },
        ..MeasureConfig::default()
    };
    let m = measure_frame(&frame, &config).unwrap();
    let read = m.a_m.unwrap() - truth.a_m;
    assert!(
        (read - offset).abs() < 1.5e-6,
        "read {read:e}, optics {offset:e}"
    );
    assert!(m.a_stderr_m.is_none());
}

#[test]
fn frames_without_a_contact_or_with_bad_options_are_refused_by_name() {
    let flat = Frame::new(200, 200, vec![800.0; 40_000]).unwrap();
    let err = measure_frame(&flat, &MeasureConfig::default()).unwrap_err();
    assert!(matches!(err.kind, MeasureErrorKind::NoContact), "{err}");
    let bad = MeasureConfig {
        contour_angles: 7,
        ..MeasureConfig::default()
    };
    assert!(measure_frame(&flat, &bad)
        .unwrap_err()
        .to_string()
        .contains("contour_angles"));
    // Pixels far too large for this probe: the first fringe falls within a pixel.
    let synth = SynthConfig {
        pixel_size_m: 20e-6,
        probe_radius_m: 0.5e-3,
        width: 100,
        height: 100,
        ..SynthConfig::default()
    };
    let (frame, _) = render_frame(&contact(400e-6, 1.0, 50.0, 50.0, 0.0), &synth, 0).unwrap();
    let config = MeasureConfig {
        pixel_size_m: 20e-6,
        probe_radius_m: 0.5e-3,
        ..MeasureConfig::default()
    };
    let err = measure_frame(&frame, &config).unwrap_err();
    assert!(
        matches!(
            err.kind,
            MeasureErrorKind::ImplausiblePixelSize { .. } | MeasureErrorKind::NoFringes { .. }
        ),
        "{err}"
    );
}

#[derive(Debug, thiserror::Error)]
#[error("unreadable page")]
struct Unreadable;

#[test]
fn a_stream_is_measured_in_order_with_the_same_bits_whatever_the_thread_count() {
    let synth = SynthConfig {
        width: 300,
        height: 300,
        pixel_size_m: 1.9e-6,
        ..SynthConfig::default()
    };
    let config = MeasureConfig {
        pixel_size_m: 1.9e-6,
        frame_interval_s: Some(0.5),
        ..MeasureConfig::default()
    };
    let frames: Vec<Result<Frame, Unreadable>> = (0..5)
        .map(|i| {
            if i == 3 {
                Err(Unreadable)
            } else {
                Ok(render_frame(
                    &contact(120e-6 + 2e-6 * i as f64, 1.0, 150.0, 150.0, 0.0),
                    &synth,
                    i,
                )
                .unwrap()
                .0)
            }
        })
        .collect();
    let run = |threads: usize| -> Vec<String> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let frames: Vec<Result<Frame, Unreadable>> = frames
            .iter()
            .map(|f| match f {
                Ok(f) => Ok(f.clone()),
                Err(_) => Err(Unreadable),
            })
            .collect();
        pool.install(|| {
            measure_frames(frames, &config)
                .map(|r| match r {
                    Ok(m) => format!("{m:?}"),
                    Err(e) => e.to_string(),
                })
                .collect()
        })
    };
    let one = run(1);
    assert_eq!(one, run(3));
    assert_eq!(one.len(), 5);
    assert!(one[3].starts_with("frame 3:"), "{}", one[3]);
    assert!(
        one[4].contains("frame: 4") && one[4].contains("t_s: Some(2.0)"),
        "{}",
        one[4]
    );
}
