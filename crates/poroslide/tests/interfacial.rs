//! The interfacial friction law of MODEL.md §11 in the protocol simulation: the
//! default law changes no bit, the interfacial part is `A τ_i(v)` with the actual
//! contact area of each model, and a negative `τ_i` is refused.

use std::f64::consts::PI;

use poroslide::{
    dynamics::protocol::Segment, dynamics::protocol::SlideStart,
    dynamics::transient::IntegratorConfig, model::ApproximateModel, model::CircularModel,
    model::SteadySource, numerical::NumericalModel, ContactModel, ContactSetup,
    InterfacialFriction, NumericalConfig, Protocol, ProtocolError, SlideExperiment,
};

fn models() -> Vec<Box<dyn ContactModel>> {
    let numerical = NumericalModel::new(NumericalConfig::default()).unwrap();
    vec![
        Box::new(CircularModel),
        Box::new(ApproximateModel::new(SteadySource::Model(
            std::sync::Arc::new(numerical.clone()),
        ))),
        Box::new(numerical),
    ]
}

#[test]
fn the_default_law_reproduces_every_number_bit_for_bit() {
    let setup = ContactSetup::paper_default();
    let law = InterfacialFriction::default();
    for model in models() {
        for &(t_sta, v) in &[(3.0, 45e-6), (20.0, 10e-6)] {
            let e = SlideExperiment::new(setup, SlideStart::StaticTime(t_sta), v, 30.0).unwrap();
            let config = IntegratorConfig::default();
            let plain = e.simulate(model.as_ref(), 31, &config, None).unwrap();
            let with = e.simulate(model.as_ref(), 31, &config, Some(&law)).unwrap();
            assert_eq!(plain.transients, with.transients, "{}", model.name());
            for (p, w) in plain.samples.iter().zip(&with.samples) {
                assert_eq!(p.ft_n.to_bits(), w.ft_n.to_bits(), "{}", model.name());
                assert_eq!(p.ft_over_f.to_bits(), w.ft_over_f.to_bits());
                assert_eq!(w.ft_poro_n.unwrap().to_bits(), p.ft_n.to_bits());
                assert_eq!(w.ft_interfacial_n, Some(0.0));
                assert_eq!(p.ft_poro_n, None);
                assert_eq!(p.a_m.to_bits(), w.a_m.to_bits());
            }
        }
    }
}

#[test]
fn the_interfacial_part_is_the_contact_area_times_the_stress() {
    let setup = ContactSetup::paper_default();
    let law = InterfacialFriction::new(0.8, 200e3, 50e3, 1e-6).unwrap();
    let v = 45e-6;
    let tau_i = 200e3 + 50e3 * 45f64.ln();
    for model in models() {
        let e = SlideExperiment::new(setup, SlideStart::StaticTime(3.0), v, 30.0).unwrap();
        let config = IntegratorConfig::default();
        let plain = e.simulate(model.as_ref(), 16, &config, None).unwrap();
        let with = e.simulate(model.as_ref(), 16, &config, Some(&law)).unwrap();
        for (p, w) in plain.samples.iter().zip(&with.samples) {
            let poro = w.ft_poro_n.unwrap();
            let inter = w.ft_interfacial_n.unwrap();
            assert!((poro - 0.8 * p.ft_n).abs() <= 1e-15 * p.ft_n.abs().max(1e-300));
            assert!((inter - w.contact_area_m2 * tau_i).abs() <= 1e-12 * inter);
            assert!((w.ft_n - (poro + inter)).abs() <= 1e-14 * w.ft_n);
            // the actual area: π a² for a circle, less for the SI shape (ζ < 1)
            let circle = PI * w.a_m * w.a_m;
            let shape = PI * w.a_m * w.a_m * (1.0 + w.zeta) / 2.0;
            assert!((w.contact_area_m2 - shape).abs() <= 1e-12 * circle);
            assert!(w.contact_area_m2 <= circle * (1.0 + 1e-12));
        }
    }
}

#[test]
fn a_negative_stress_in_the_velocity_range_is_refused() {
    let setup = ContactSetup::paper_default();
    // τ_i(0.1 µm/s) = 5 kPa + 5 kPa · ln 0.1 < 0
    let law = InterfacialFriction::new(1.0, 5e3, 5e3, 1e-6).unwrap();
    let p = Protocol {
        setup,
        initial_radius_m: 0.0,
        segments: vec![
            Segment::hold(5.0),
            Segment::slide(5.0, 10e-6),
            Segment::slide(5.0, 0.1e-6),
        ],
    };
    let times = Protocol::uniform_times(0.0, 15.0, 11);
    let err = p
        .simulate(
            &CircularModel,
            &times,
            &IntegratorConfig::default(),
            Some(&law),
        )
        .unwrap_err();
    assert!(matches!(err, ProtocolError::Interfacial(_)), "{err}");
    let m = err.to_string();
    assert!(m.contains("1.0000e-7 m/s") && m.contains("negative"), "{m}");
    // the same law is fine above 0.37 µm/s
    let p = Protocol::static_then_slide(setup, 5.0, 10e-6, 5.0);
    let times = Protocol::uniform_times(5.0, 10.0, 6);
    assert!(p
        .simulate(
            &CircularModel,
            &times,
            &IntegratorConfig::default(),
            Some(&law)
        )
        .is_ok());
}
