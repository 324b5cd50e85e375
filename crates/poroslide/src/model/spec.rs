//! How a contact model is chosen: one serde type that the command line, the
//! experiment and campaign files, the reports and the Python package share.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::closed_form::{ApproximateModel, CircularModel, SteadySource};
use super::{ContactModel, ModelError};
use crate::free::{FreeConfig, FreeModel};
use crate::numerical::{NumericalConfig, NumericalModel};
use crate::physics::edge::EdgeCriterion;

/// A contact model and its settings (MODEL.md §5–§7, §10). Serialized with its
/// `kind` beside the fields of its configuration:
/// `{"kind": "si", "harmonics": 24, "edge_band": 0.01, …}`, in TOML
/// `[model]` / `kind = "free"` / `harmonics = 60`.
///
/// ```
/// use poroslide::ModelSpec;
/// let spec: ModelSpec = serde_json::from_str(r#"{"kind": "free", "harmonics": 64}"#).unwrap();
/// let model = spec.build().unwrap();
/// assert_eq!(model.name(), "free");
/// assert_eq!(model.spec(), spec);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum ModelSpec {
    /// The circular contact of the indentation law P29 whatever the sliding, friction
    /// P36 (§5; valid for `Pe0 ≤ 1`).
    Circular,
    /// The approximate high-Pe law P34 (§6), relaxing to the steady radius
    /// `steady_abar = a_s/a0` where given, else to the SI model's (with `si`).
    #[serde(alias = "approx")]
    Approximate {
        /// The steady sliding radius `ā_s` used at every sliding velocity; `None`:
        /// the SI model's `ā_s(Pe0)`.
        #[serde(default)]
        steady_abar: Option<f64>,
        /// The SI model giving `ā_s(Pe0)` where `steady_abar` is `None`.
        #[serde(default)]
        si: NumericalConfig,
    },
    /// The SI's numerical model: circular front, elliptical rear of ratio ζ (§7).
    #[serde(alias = "numerical")]
    Si(NumericalConfig),
    /// The free contact line of largest admissible area (§10).
    Free(FreeConfig),
}

impl Default for ModelSpec {
    /// The SI model with its default discretization.
    fn default() -> Self {
        ModelSpec::Si(NumericalConfig::default())
    }
}

impl ModelSpec {
    /// The model's name, as its `kind` is serialized (`circular`, `approximate`,
    /// `si`, `free`).
    pub fn name(&self) -> &'static str {
        match self {
            ModelSpec::Circular => "circular",
            ModelSpec::Approximate { .. } => "approximate",
            ModelSpec::Si(_) => "si",
            ModelSpec::Free(_) => "free",
        }
    }

    /// The edge criterion of the model's shape solver (MODEL.md §7 item 3, §10);
    /// `None` for the closed forms.
    pub fn edge(&self) -> Option<EdgeCriterion> {
        match self {
            ModelSpec::Circular => None,
            ModelSpec::Approximate { steady_abar, si } => steady_abar.is_none().then_some(si.edge),
            ModelSpec::Si(c) => Some(c.edge),
            ModelSpec::Free(c) => Some(c.edge),
        }
    }

    /// Build the model: validates the settings (and for the SI model reads or builds
    /// its ζ table, MODEL.md §7).
    pub fn build(&self) -> Result<Arc<dyn ContactModel>, ModelError> {
        Ok(match self {
            ModelSpec::Circular => Arc::new(CircularModel),
            ModelSpec::Approximate { steady_abar, si } => match steady_abar {
                Some(abar) => {
                    if !(abar.is_finite() && *abar > 0.0 && *abar <= 10.0) {
                        return Err(ModelError::InvalidSteadyRadius { abar: *abar });
                    }
                    Arc::new(ApproximateModel::new(SteadySource::Given { abar: *abar }))
                }
                None => Arc::new(ApproximateModel::new(SteadySource::Model(Arc::new(
                    NumericalModel::new(si.clone())?,
                )))),
            },
            ModelSpec::Si(c) => Arc::new(NumericalModel::new(c.clone())?),
            ModelSpec::Free(c) => Arc::new(FreeModel::new(c.clone())?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_read_their_kind_and_the_old_names() {
        let si: ModelSpec =
            serde_json::from_str(r#"{"kind": "numerical", "harmonics": 30}"#).unwrap();
        assert_eq!(
            si,
            ModelSpec::Si(NumericalConfig {
                harmonics: 30,
                ..NumericalConfig::default()
            })
        );
        let approx: ModelSpec =
            serde_json::from_str(r#"{"kind": "approx", "steady_abar": 0.93}"#).unwrap();
        assert_eq!(approx.name(), "approximate");
        assert_eq!(approx.edge(), None);
        let json = serde_json::to_value(ModelSpec::Free(FreeConfig::default())).unwrap();
        assert_eq!(json["kind"], "free");
        assert_eq!(json["harmonics"], 60);
        assert!(serde_json::from_str::<ModelSpec>(r#"{"kind": "si", "harmonic": 3}"#).is_err());
        assert!(serde_json::from_str::<ModelSpec>(r#"{"kind": "elastic"}"#).is_err());
    }

    /// The edge criterion is one type in the configurations, read and written flat
    /// under the names users write (`edge_band`, `edge_scope`), at their old place.
    #[test]
    fn the_edge_criterion_keeps_its_flat_names() {
        use crate::physics::edge::EdgeScope;
        let read = |text: &str| serde_json::from_str::<ModelSpec>(text);
        let si =
            read(r#"{"kind": "si", "harmonics": 24, "edge_band": 0.02, "edge_scope": "axis"}"#);
        assert_eq!(
            si.unwrap().edge(),
            Some(EdgeCriterion::new(0.02, EdgeScope::Axis))
        );
        let free = read(r#"{"kind": "free", "nodes": 12, "edge_band": 0.015}"#).unwrap();
        assert_eq!(
            free.edge(),
            Some(EdgeCriterion::new(0.015, EdgeScope::Contour))
        );
        let approx = read(r#"{"kind": "approximate", "si": {"edge_scope": "axis"}}"#).unwrap();
        assert_eq!(
            approx.edge(),
            Some(EdgeCriterion::new(0.01, EdgeScope::Axis))
        );
        let written = serde_json::to_string(&ModelSpec::default()).unwrap();
        assert_eq!(
            written,
            r#"{"kind":"si","harmonics":24,"collocation_points":150,"theta_quadrature":48,"edge_band":0.01,"edge_scope":"contour","zeta_min":0.2,"zeta_tolerance":1e-11,"contour_samples":16,"interpolate":true}"#
        );
        assert_eq!(read(&written).unwrap(), ModelSpec::default());
        let free_written = serde_json::to_value(ModelSpec::Free(FreeConfig::default())).unwrap();
        assert_eq!(free_written["edge_band"], 0.01);
        assert_eq!(free_written["edge_scope"], "contour");
        // unknown names are still refused, and the bad value of a choice too
        for bad in [
            r#"{"kind": "si", "edge_width": 0.02}"#,
            r#"{"kind": "free", "edge": {"band": 0.02}}"#,
            r#"{"kind": "si", "edge_scope": "everywhere"}"#,
        ] {
            assert!(read(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn every_spec_builds_a_model_that_gives_it_back() {
        for spec in [
            ModelSpec::Circular,
            ModelSpec::Approximate {
                steady_abar: Some(0.9),
                si: NumericalConfig::default(),
            },
            ModelSpec::Approximate {
                steady_abar: None,
                si: NumericalConfig::default(),
            },
            ModelSpec::default(),
            ModelSpec::Free(FreeConfig::default()),
        ] {
            let model = spec.build().unwrap();
            assert_eq!(model.spec(), spec);
            assert_eq!(model.name(), spec.name());
        }
        let bad = ModelSpec::Approximate {
            steady_abar: Some(-1.0),
            si: NumericalConfig::default(),
        };
        assert!(matches!(
            bad.build().err(),
            Some(ModelError::InvalidSteadyRadius { .. })
        ));
    }
}
