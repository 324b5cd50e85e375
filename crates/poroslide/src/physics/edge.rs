//! The edge criterion of MODEL.md §7 item 3, one type for every shape solver (the SI
//! shape of §7, the free line of §10): the band `w̄` in which the contact may not
//! sustain suction, where along the line it is checked, one validation, and the
//! band's depth along a ray.

use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// Where the edge criterion (MODEL.md §7 item 3) is checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EdgeScope {
    /// Whole contact line `θ ∈ [0, π]` (default; MODEL.md's reading).
    #[default]
    Contour,
    /// Sliding axis only: `θ = 0` and `θ = π`.
    Axis,
}

/// An edge scope other than `contour` or `axis`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown edge scope \"{given}\": expected \"contour\" or \"axis\"")]
pub struct UnknownEdgeScope {
    /// What was given.
    pub given: String,
}

impl FromStr for EdgeScope {
    type Err = UnknownEdgeScope;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "contour" => Ok(Self::Contour),
            "axis" => Ok(Self::Axis),
            _ => Err(UnknownEdgeScope {
                given: s.to_string(),
            }),
        }
    }
}

/// An edge band outside its range, as [`EdgeCriterion::validate`] reports it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InvalidEdgeBand {
    /// The offending band `w̄`.
    pub band: f64,
}

impl InvalidEdgeBand {
    /// The option's name, as users write it.
    pub const OPTION: &'static str = "edge_band";
    /// The range expected.
    pub const EXPECTED: &'static str = "finite 0 < edge_band ≤ 0.5";
}

/// The edge criterion (MODEL.md §7 item 3): for every angle θ of the scope and every
/// radial depth `0 < d ≤ w̄/ā` (in units of `a`) the contact stress
/// `σ̄(ρ̄(θ) − d, θ) ≥ 0`. Serialized flat in the model's settings, under the names
/// users write: `edge_band`, `edge_scope`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct EdgeCriterion {
    /// Band width `w̄` in units of `a0`. Default 0.01 (≈ one film thickness);
    /// `0 < w̄ ≤ 0.5`.
    #[serde(rename = "edge_band")]
    pub band: f64,
    /// Where the criterion is checked. Default [`EdgeScope::Contour`].
    #[serde(rename = "edge_scope")]
    pub scope: EdgeScope,
}

impl Default for EdgeCriterion {
    fn default() -> Self {
        EdgeCriterion {
            band: 0.01,
            scope: EdgeScope::Contour,
        }
    }
}

impl EdgeCriterion {
    /// A criterion of band `w̄ = band` (units of `a0`) checked on `scope`.
    pub fn new(band: f64, scope: EdgeScope) -> Self {
        EdgeCriterion { band, scope }
    }

    /// The band's range: finite, `0 < w̄ ≤ 0.5` (a band deeper than half the
    /// equilibrium radius is no edge).
    pub fn validate(&self) -> Result<(), InvalidEdgeBand> {
        if self.band.is_finite() && self.band > 0.0 && self.band <= 0.5 {
            Ok(())
        } else {
            Err(InvalidEdgeBand { band: self.band })
        }
    }

    /// The band's depth along a ray in units of `a` for a contact of reduced radius
    /// `ā`: `w̄/ā` (the band is a length in units of `a0`, the line's radius is
    /// `ā ρ̄(θ)`).
    pub fn depth(&self, abar: f64) -> f64 {
        self.band / abar
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scopes_parse_and_default() {
        assert_eq!(EdgeScope::default(), EdgeScope::Contour);
        assert_eq!("Axis".parse::<EdgeScope>(), Ok(EdgeScope::Axis));
        assert_eq!(" contour".parse::<EdgeScope>(), Ok(EdgeScope::Contour));
        assert_eq!(
            "rim".parse::<EdgeScope>().unwrap_err().to_string(),
            "unknown edge scope \"rim\": expected \"contour\" or \"axis\""
        );
    }

    #[test]
    fn one_validation_of_the_band() {
        assert!(EdgeCriterion::default().validate().is_ok());
        assert!(EdgeCriterion::new(0.5, EdgeScope::Axis).validate().is_ok());
        for band in [0.0, -0.01, 0.51, f64::NAN, f64::INFINITY] {
            let e = EdgeCriterion::new(band, EdgeScope::Contour).validate();
            assert!(
                e.is_err_and(|e| e.band.to_bits() == band.to_bits()),
                "{band}"
            );
        }
        assert_eq!(
            EdgeCriterion::new(0.02, EdgeScope::Contour).depth(0.5),
            0.04
        );
    }

    /// The criterion reads and writes the names users write.
    #[test]
    fn the_criterion_is_written_under_the_users_names() {
        let c: EdgeCriterion =
            serde_json::from_str(r#"{"edge_band": 0.02, "edge_scope": "axis"}"#).unwrap();
        assert_eq!(c, EdgeCriterion::new(0.02, EdgeScope::Axis));
        let json = serde_json::to_value(c).unwrap();
        assert_eq!(json["edge_band"], 0.02);
        assert_eq!(json["edge_scope"], "axis");
        let c: EdgeCriterion = serde_json::from_str("{}").unwrap();
        assert_eq!(c, EdgeCriterion::default());
    }
}
