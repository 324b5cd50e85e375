//! The edge criterion of MODEL.md §7 item 3, one type for every shape solver (the SI
//! shape of §7, the free line of §10): the band `w̄` in which the contact may not
//! sustain suction, where along the line it is checked, one validation, the band's
//! depth along a ray, and the one margin both solvers find the root of or check
//! ([`band_margin`]).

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

/// The edge margin at one point of the band (MODEL.md §7 item 3, §10): the contact
/// stress rescaled by the footprint's local depth,
///
/// `μ(d) = σ̄(ρ̄ − d, θ) / (ā² (1 − ρ̄ + d))`, `0 ≤ d ≤ min(w̄/ā, ρ̄)`,
///
/// written, with `m = σ̄/ā² = (1 − ρ̄²) + q(r̄) − q(ρ̄)` the reduced stress along the
/// ray (`q` the series part, the contour value of `m` taken as its exact value
/// `1 − ρ̄²`), through the quotient `Q = (q(ρ̄) − q(ρ̄ − d))/d` (`Q = q'(ρ̄)` at
/// `d = 0`), which has no cancellation at small depths:
///
/// `μ = ((1 − ρ̄²) − d Q) / (1 − ρ̄ + d)`, and `μ = −Q` where `1 − ρ̄ + d = 0`
/// (`ρ̄ = 1`, `d = 0`: the inward stress gradient at the footprint's edge, the limit of
/// `μ` there).
///
/// The margin of a ray is the minimum of `μ` over the band, that of a contact line
/// the minimum over the criterion's scope; `≥ 0` is admissible. The divisor is
/// positive on the whole band, so `μ` has the sign of `σ̄` and its zero set (the
/// admissibility boundary) is that of the stress itself. Why this rescaling, the
/// same for the SI shape and the free line:
/// - it is bounded and continuous on the closed band for every `ρ̄ ∈ (0, 1]`: at
///   `ρ̄ = 1` it tends to the edge's inward stress gradient, and where the line lies
///   inside the footprint (`ρ̄ < 1`) its value at the contour is `1 + ρ̄`, the strain's
///   (a stress divided by the depth `d` instead diverges there, so its band minimum
///   changes character where the line leaves the footprint, and a minimizer along
///   the band must start off the contour);
/// - the weight `1/(1 − r̄)` belongs to the point `r̄`, not to the ray's edge, so
///   margins of rays with and without their edge on the footprint compare on one
///   scale (the strain part of `m` is `(1 − r̄)(1 + r̄)`: `μ` of an unloaded contact is
///   `1 + r̄ ∈ [1, 2]`), which keeps the contour's minimum and the root's slope
///   `dM/dζ` of order one;
/// - it costs one division per band point, nothing over the stress itself.
///
/// `rho` is `ρ̄(θ)` (units of `a`, `0 < ρ̄ ≤ 1`), `depth` the band depth `d` (units of
/// `a`), `quotient` the `Q` above (dimensionless, units of the reduced stress per `a`).
pub fn band_margin(rho: f64, depth: f64, quotient: f64) -> f64 {
    let eps = 1.0 - rho;
    let den = eps + depth;
    if den <= 0.0 {
        -quotient
    } else {
        (eps * (1.0 + rho) - depth * quotient) / den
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

    /// The margin of a stress known in closed form, `q(r̄) = k r̄ − r̄²`, so
    /// `m(r̄) = (1 − r̄²) + k (r̄ − ρ̄)` along a ray through `ρ̄` (`Q` computed here from
    /// `q` directly): `μ = m(ρ̄ − d)/(1 − ρ̄ + d)`, and at the footprint's edge
    /// `μ(0) = −q'(1)`, the limit of `m(1 − d)/d`.
    #[test]
    fn the_margin_is_the_stress_over_the_local_depth() {
        let k = 0.7;
        let q = |r: f64| k * r - r * r;
        for (rho, depth) in [(1.0, 0.02), (0.93, 0.02), (0.93, 0.0), (0.5, 0.3)] {
            let r: f64 = rho - depth;
            let quotient = if depth > 0.0 {
                (q(rho) - q(r)) / depth
            } else {
                k - 2.0 * rho
            };
            let m = (1.0 - rho * rho) + q(r) - q(rho);
            let expected = m / (1.0 - r);
            let mu = band_margin(rho, depth, quotient);
            assert!(
                (mu - expected).abs() <= 1e-14,
                "{rho} {depth}: {mu} {expected}"
            );
        }
        // ρ̄ = 1, d = 0: the inward gradient −q'(1), the limit of m(1 − d)/d.
        assert_eq!(band_margin(1.0, 0.0, k - 2.0), 2.0 - k);
        let d = 1e-7;
        let limit = (q(1.0 - d) - q(1.0)) / d;
        assert!((band_margin(1.0, 0.0, k - 2.0) - limit).abs() < 1e-6);
        // An unloaded contact (k = 0, Q = d − 2ρ̄): μ = 1 + r̄.
        let mu = band_margin(0.9, 0.1, 0.1 - 2.0 * 0.9);
        assert!((mu - 1.8).abs() < 1e-15, "{mu}");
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
