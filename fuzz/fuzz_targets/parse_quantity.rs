//! `poroslide::parse_quantity` on arbitrary text, for every `QuantityKind`: never a
//! panic, an `Ok` value is finite, an error has a non-empty message.
#![no_main]

use libfuzzer_sys::fuzz_target;
use poroslide::{parse_quantity, units::QuantityKind};

const KINDS: [QuantityKind; 9] = [
    QuantityKind::Length,
    QuantityKind::Velocity,
    QuantityKind::Force,
    QuantityKind::Pressure,
    QuantityKind::Time,
    QuantityKind::Mobility,
    QuantityKind::Permeability,
    QuantityKind::Viscosity,
    QuantityKind::Dimensionless,
];

fuzz_target!(|text: &str| {
    for kind in KINDS {
        match parse_quantity(text, kind) {
            Ok(v) => assert!(v.is_finite(), "{text:?} as {kind:?} gave {v}"),
            Err(e) => assert!(!e.to_string().trim().is_empty(), "{text:?}: empty error"),
        }
    }
});
