//! The experiment schema (`poroslide::schema::experiment`) on arbitrary TOML text, read
//! as the CLI reads it: never a panic, every number of an `Ok` experiment is finite,
//! an error has a non-empty message.
#![no_main]

use libfuzzer_sys::fuzz_target;
use poroslide::schema::experiment::ExperimentFile;

fuzz_target!(|text: &str| {
    let Ok(raw) = toml::from_str::<ExperimentFile>(text) else {
        return;
    };
    match raw.validate() {
        Ok(e) => {
            if let Some(a) = e.steady_radius_m {
                assert!(a.is_finite() && a > 0.0, "steady_radius {a}");
            }
            for (name, p) in &e.runs {
                let s = &p.setup;
                let f = s.film();
                for v in [
                    s.radius_m(),
                    s.load_n(),
                    f.thickness_m(),
                    f.modulus_pa(),
                    f.mobility_m4_per_n_s(),
                    p.initial_radius_m,
                ] {
                    assert!(v.is_finite(), "run {name}: {v} in {p:?}");
                }
                for seg in &p.segments {
                    assert!(
                        seg.duration_s.is_finite()
                            && seg.velocity_m_per_s.is_finite()
                            && seg.load_n.map_or(true, f64::is_finite),
                        "run {name}: {seg:?}"
                    );
                }
            }
        }
        Err(e) => assert!(!e.to_string().trim().is_empty(), "empty error"),
    }
});
