//! `poroslide::data::parse_series` on arbitrary CSV text, with the column options a
//! campaign or the CLI can set taken from the first bytes: never a panic, an `Ok`
//! series has finite values, strictly increasing times and columns of one length, an
//! error has a non-empty message.
#![no_main]

use libfuzzer_sys::fuzz_target;
use poroslide::{data::parse_series, data::ColumnChoice, data::ReadOptions};

const UNITS: [Option<&str>; 8] = [
    None,
    Some("um"),
    Some("mN"),
    Some("min"),
    Some("ms"),
    Some("nm"),
    Some("kN"),
    Some("furlong"),
];

fuzz_target!(|data: &[u8]| {
    let (flags, rest) = match data.split_first() {
        Some((f, r)) => (*f, r),
        None => (0, data),
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    let unit = |shift: u32| UNITS[((flags >> shift) & 7) as usize].map(str::to_string);
    let options = ReadOptions {
        time: ColumnChoice {
            name: None,
            unit: unit(0),
        },
        radius: ColumnChoice {
            name: None,
            unit: if flags & 0x40 != 0 { unit(3) } else { None },
        },
        force: ColumnChoice {
            name: None,
            unit: None,
        },
        need_radius: flags & 0x40 != 0,
        need_force: flags & 0x80 != 0,
    };
    match parse_series(text, "fuzz.csv", &options) {
        Ok(s) => {
            let n = s.time_s.len();
            assert!(
                s.time_s.iter().all(|t| t.is_finite()),
                "time {:?}",
                s.time_s
            );
            assert!(
                s.time_s.windows(2).all(|w| w[0] < w[1]),
                "times not increasing: {:?}",
                s.time_s
            );
            for col in [&s.radius_m, &s.force_n].into_iter().flatten() {
                assert_eq!(col.len(), n);
                assert!(col.iter().all(|v| v.is_finite()), "column {col:?}");
            }
            if options.need_radius {
                assert!(s.radius_m.is_some());
            }
            if options.need_force {
                assert!(s.force_n.is_some());
            }
        }
        Err(e) => assert!(!e.to_string().trim().is_empty(), "empty error"),
    }
});
