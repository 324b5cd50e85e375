//! Physical quantities written by people: `25.9mm`, `10 µm/s`, `200mN`, `2min`.
//!
//! Parsing is delegated to [`uom`], which expects `"<value> <abbreviation>"` with the
//! SI abbreviations (`µm`, `mN`, `MPa`, `Pa · s`, `nm²`). This module only normalises
//! the spellings people actually type (`10um/s`, `1.5 um`, `1 mPa.s`, `nm^2`) onto
//! those, checks that the value is finite, and reports a quantity of the wrong kind
//! by naming the kind that was given. A bare number is taken as SI.
//!
//! The hydraulic mobility κ (m⁴/(N·s)) has no `uom` quantity; its few spellings are
//! recognised here.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use thiserror::Error;
use uom::si::f64 as si;

/// The kind of physical quantity an option expects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum QuantityKind {
    /// metres
    Length,
    /// metres per second
    Velocity,
    /// newtons
    Force,
    /// pascals
    Pressure,
    /// seconds
    Time,
    /// m⁴/(N·s): permeability over viscosity
    Mobility,
    /// m²
    Permeability,
    /// Pa·s
    Viscosity,
    /// pure number
    Dimensionless,
}

impl QuantityKind {
    const ALL: [QuantityKind; 8] = [
        QuantityKind::Length,
        QuantityKind::Velocity,
        QuantityKind::Force,
        QuantityKind::Pressure,
        QuantityKind::Time,
        QuantityKind::Mobility,
        QuantityKind::Permeability,
        QuantityKind::Viscosity,
    ];

    /// Human name with an example, for error messages.
    pub fn describe(self) -> &'static str {
        match self {
            QuantityKind::Length => "a length (e.g. 25.9mm, 1.5 µm)",
            QuantityKind::Velocity => "a velocity (e.g. 10um/s)",
            QuantityKind::Force => "a force (e.g. 200mN)",
            QuantityKind::Pressure => "a pressure or modulus (e.g. 27MPa)",
            QuantityKind::Time => "a time (e.g. 19s, 2min)",
            QuantityKind::Mobility => "a hydraulic mobility in m^4/(N s) (e.g. 9.2e-18)",
            QuantityKind::Permeability => "a permeability, an area (e.g. 0.01nm^2)",
            QuantityKind::Viscosity => "a viscosity (e.g. 1mPa.s)",
            QuantityKind::Dimensionless => "a pure number",
        }
    }

    fn name(self) -> &'static str {
        match self {
            QuantityKind::Length => "a length",
            QuantityKind::Velocity => "a velocity",
            QuantityKind::Force => "a force",
            QuantityKind::Pressure => "a pressure",
            QuantityKind::Time => "a time",
            QuantityKind::Mobility => "a mobility",
            QuantityKind::Permeability => "an area",
            QuantityKind::Viscosity => "a viscosity",
            QuantityKind::Dimensionless => "a pure number",
        }
    }
}

impl fmt::Display for QuantityKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a quantity could not be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum UnitError {
    /// Nothing that looks like a number at the start.
    #[error("'{input}' is not a number with a unit; expected {}", expected.describe())]
    Malformed {
        input: String,
        expected: QuantityKind,
    },
    /// The number is NaN, infinite, or overflows once converted.
    #[error("'{input}' is not a finite number; expected {}", expected.describe())]
    NotFinite {
        input: String,
        expected: QuantityKind,
    },
    /// The unit is known but measures something else.
    #[error("'{input}' is {found}, but {} was expected", expected.describe())]
    WrongKind {
        input: String,
        expected: QuantityKind,
        found: QuantityKind,
    },
    /// The unit is not known at all.
    #[error("unknown unit '{unit}' in '{input}'; expected {}", expected.describe())]
    UnknownUnit {
        input: String,
        unit: String,
        expected: QuantityKind,
    },
}

/// Split `"25.9mm"` into `("25.9", "mm")`. The numeric part follows Rust's float
/// syntax (sign, digits, point, exponent) and also catches `nan`/`inf` so that they
/// are reported as non-finite rather than as unknown units.
fn split_number(input: &str) -> (&str, &str) {
    let s = input.trim();
    let lower = s.to_ascii_lowercase();
    for special in [
        "+infinity",
        "-infinity",
        "infinity",
        "+inf",
        "-inf",
        "inf",
        "nan",
    ] {
        if lower.starts_with(special) {
            return (&s[..special.len()], s[special.len()..].trim());
        }
    }
    let bytes = s.as_bytes();
    let mut i = 0;
    if i < bytes.len() && (bytes[i] == b'+' || bytes[i] == b'-') {
        i += 1;
    }
    let mut digits = 0;
    while i < bytes.len() && bytes[i].is_ascii_digit() {
        i += 1;
        digits += 1;
    }
    if i < bytes.len() && bytes[i] == b'.' {
        i += 1;
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            i += 1;
            digits += 1;
        }
    }
    if digits == 0 {
        return ("", s);
    }
    // An exponent only if digits follow it: `2e3` is a number, `2em` is not.
    if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
        let mut j = i + 1;
        if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
            j += 1;
        }
        let start = j;
        while j < bytes.len() && bytes[j].is_ascii_digit() {
            j += 1;
        }
        if j > start {
            i = j;
        }
    }
    (&s[..i], s[i..].trim())
}

/// Map the spellings people type onto `uom`'s abbreviations.
fn normalise_unit(unit: &str) -> String {
    let mut u: String = unit
        .trim()
        .replace('\u{3bc}', "\u{b5}") // Greek mu -> micro sign
        .replace("^2", "²")
        .replace("^3", "³")
        .replace("sec", "s")
        .replace(['*', '·', '.'], " · ");
    // collapse runs of spaces
    while u.contains("  ") {
        u = u.replace("  ", " ");
    }
    let u = u.trim().to_string();
    // "um", "um/s", "um²" -> micro sign; only as a prefix of the unit, so "mum" is untouched
    let u = if let Some(rest) = u.strip_prefix('u') {
        format!("\u{b5}{rest}")
    } else {
        u
    };
    // "Pa s" / "mPa s" (space, no dot) -> uom's "Pa · s"
    let u = match u.as_str() {
        "Pa s" | "Pas" => "Pa · s".to_string(),
        "mPa s" | "mPas" => "mPa · s".to_string(),
        "minutes" | "mins" => "min".to_string(),
        _ => u,
    };
    u
}

fn canonical_mobility(unit: &str) -> bool {
    let squashed: String = unit
        .chars()
        .filter(|c| !c.is_whitespace() && !matches!(c, '·' | '*' | '.' | '^' | '(' | ')'))
        .collect::<String>()
        .replace('⁴', "4")
        .replace('²', "2");
    matches!(
        squashed.as_str(),
        "m4/Ns" | "m4/N/s" | "m4N-1s-1" | "m2/Pas" | "m2/Pa/s" | "m2Pa-1s-1"
    )
}

fn try_kind(value: &str, unit: &str, kind: QuantityKind) -> Option<f64> {
    let text = format!("{value} {unit}");
    match kind {
        QuantityKind::Length => si::Length::from_str(&text).ok().map(|q| q.value),
        QuantityKind::Velocity => si::Velocity::from_str(&text).ok().map(|q| q.value),
        QuantityKind::Force => si::Force::from_str(&text).ok().map(|q| q.value),
        QuantityKind::Pressure => si::Pressure::from_str(&text).ok().map(|q| q.value),
        QuantityKind::Time => si::Time::from_str(&text).ok().map(|q| q.value),
        QuantityKind::Permeability => si::Area::from_str(&text).ok().map(|q| q.value),
        QuantityKind::Viscosity => si::DynamicViscosity::from_str(&text).ok().map(|q| q.value),
        QuantityKind::Mobility => {
            if canonical_mobility(unit) {
                value.parse::<f64>().ok()
            } else {
                None
            }
        }
        QuantityKind::Dimensionless => None,
    }
}

/// Parse a quantity of the expected kind and return its value in SI units.
///
/// Accepts `25.9mm`, `25.9 mm`, `10um/s`, `10 µm/s`, `200mN`, `27MPa`, `19s`,
/// `2min`, `1mPa.s`, `0.01nm^2`, and bare numbers (SI). The value must be finite
/// after conversion (`1e400` and `nan` are rejected). Signs are *not* checked here:
/// positivity is a property of the physical parameter, checked where it is used.
pub fn parse_quantity(input: &str, expected: QuantityKind) -> Result<f64, UnitError> {
    let (number, unit) = split_number(input);
    if number.is_empty() {
        return Err(UnitError::Malformed {
            input: input.to_string(),
            expected,
        });
    }
    let raw: f64 = number.parse().map_err(|_| UnitError::Malformed {
        input: input.to_string(),
        expected,
    })?;
    if !raw.is_finite() {
        return Err(UnitError::NotFinite {
            input: input.to_string(),
            expected,
        });
    }
    if unit.is_empty() || expected == QuantityKind::Dimensionless {
        if !unit.is_empty() {
            return Err(UnitError::UnknownUnit {
                input: input.to_string(),
                unit: unit.to_string(),
                expected,
            });
        }
        return Ok(raw);
    }
    let unit_norm = normalise_unit(unit);
    if let Some(factor) = try_kind("1", &unit_norm, expected) {
        // Divide by an exact power of ten where the unit is a sub-multiple, so that
        // `45um/s` is 4.5e-5 and not 4.4999999999999996e-5.
        let inverse = 1.0 / factor;
        let v = if factor < 1.0 && (inverse - inverse.round()).abs() < 1e-9 * inverse {
            raw / inverse.round()
        } else {
            raw * factor
        };
        if !v.is_finite() {
            return Err(UnitError::NotFinite {
                input: input.to_string(),
                expected,
            });
        }
        return Ok(v);
    }
    for kind in QuantityKind::ALL {
        if kind != expected && try_kind(number, &unit_norm, kind).is_some() {
            return Err(UnitError::WrongKind {
                input: input.to_string(),
                expected,
                found: kind,
            });
        }
    }
    Err(UnitError::UnknownUnit {
        input: input.to_string(),
        unit: unit.to_string(),
        expected,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn q(s: &str, k: QuantityKind) -> f64 {
        parse_quantity(s, k).unwrap_or_else(|e| panic!("{s}: {e}"))
    }

    #[test]
    fn spellings_of_the_interface_contract() {
        use QuantityKind::*;
        assert_relative_eq!(q("25.9mm", Length), 25.9e-3, max_relative = 1e-14);
        assert_relative_eq!(q("25.9 mm", Length), 25.9e-3, max_relative = 1e-14);
        assert_relative_eq!(q("10um/s", Velocity), 10e-6, max_relative = 1e-14);
        assert_relative_eq!(q("10 µm/s", Velocity), 10e-6, max_relative = 1e-14);
        assert_relative_eq!(q("10 μm/s", Velocity), 10e-6, max_relative = 1e-14);
        assert_relative_eq!(q("200mN", Force), 0.2, max_relative = 1e-14);
        assert_relative_eq!(q("27MPa", Pressure), 27e6, max_relative = 1e-14);
        assert_relative_eq!(q("19s", Time), 19.0, max_relative = 1e-14);
        assert_relative_eq!(q("2min", Time), 120.0, max_relative = 1e-14);
        assert_relative_eq!(q("9.2e-18", Mobility), 9.2e-18, max_relative = 1e-14);
        assert_relative_eq!(
            q("9.2e-18 m^4/(N s)", Mobility),
            9.2e-18,
            max_relative = 1e-14
        );
        assert_relative_eq!(q("1.5um", Length), 1.5e-6, max_relative = 1e-14);
        assert_relative_eq!(q("1mPa.s", Viscosity), 1e-3, max_relative = 1e-14);
        assert_relative_eq!(q("1 mPa s", Viscosity), 1e-3, max_relative = 1e-14);
        assert_relative_eq!(q("0.01nm^2", Permeability), 1e-20, max_relative = 1e-12);
        assert_relative_eq!(q("2e3", Force), 2e3, max_relative = 1e-14);
        assert_relative_eq!(q("-1mN", Force), -1e-3, max_relative = 1e-14);
        // sub-multiples are exact divisions: no 4.4999999999999996e-5
        assert_eq!(q("45um/s", Velocity), 4.5e-5);
        assert_eq!(q("138um", Length), 138e-6);
    }

    #[test]
    fn wrong_kind_names_both_kinds() {
        let e = parse_quantity("5mm", QuantityKind::Force).unwrap_err();
        assert!(matches!(
            e,
            UnitError::WrongKind {
                found: QuantityKind::Length,
                ..
            }
        ));
        assert!(e.to_string().contains("a force"), "{e}");
    }

    #[test]
    fn non_finite_and_malformed_are_rejected() {
        for bad in ["nan", "NaN mN", "inf", "1e400", "-inf s"] {
            assert!(
                matches!(
                    parse_quantity(bad, QuantityKind::Force),
                    Err(UnitError::NotFinite { .. })
                ),
                "{bad}"
            );
        }
        for bad in ["", "abc", "mN", ".e5"] {
            assert!(
                matches!(
                    parse_quantity(bad, QuantityKind::Force),
                    Err(UnitError::Malformed { .. })
                ),
                "{bad}"
            );
        }
        assert!(matches!(
            parse_quantity("3 furlongs", QuantityKind::Length),
            Err(UnitError::UnknownUnit { .. })
        ));
    }
}
