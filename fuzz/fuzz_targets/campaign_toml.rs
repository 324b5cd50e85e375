//! The campaign schema (`poroslide::schema::campaign`) on arbitrary TOML text, read as
//! the CLI reads it: never a panic, every number of an `Ok` campaign is finite, an
//! error has a non-empty message.
//! The runs' data files are looked up next to a campaign file in a directory that
//! does not exist (so they are missing unless given as absolute paths); inputs that
//! name device or kernel files are skipped, since reading `/dev/zero` never ends, and
//! so are those with a recursive glob `**` (an image stack named as `/**/*` would walk
//! the whole file system).
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use poroslide::fit::RunKind;
use poroslide::schema::campaign::CampaignFile;

fuzz_target!(|text: &str| {
    if ["/dev", "/proc", "/sys", "**"].iter().any(|d| text.contains(d)) {
        return;
    }
    let dir = Path::new("/nonexistent-poroslide-fuzz");
    for fit_force in [false, true] {
        let Ok(raw) = toml::from_str::<CampaignFile>(text) else {
            return;
        };
        match raw.into_inputs(dir, fit_force) {
            Ok((runs, o)) => {
                let band = o.model.edge().map_or(0.0, |edge| edge.band);
                let mut values = vec![o.thickness_m, o.probe_radius_m, band];
                values.extend(o.start_modulus_pa);
                values.extend(o.start_mobility_m4_per_n_s);
                for r in &runs {
                    values.push(r.load_n);
                    if let RunKind::Sliding {
                        velocity_m_per_s,
                        static_time_s,
                    } = r.kind
                    {
                        values.extend([velocity_m_per_s, static_time_s]);
                    }
                    values.extend(&r.series.time_s);
                    values.extend(r.series.radius_m.iter().flatten());
                    values.extend(r.series.force_n.iter().flatten());
                }
                assert!(values.iter().all(|v| v.is_finite()), "{values:?}");
            }
            Err(e) => assert!(!e.to_string().trim().is_empty(), "empty error"),
        }
    }
});
