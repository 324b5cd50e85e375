//! Campaign files for `poroslide fit campaign` (and `fit_campaign` of the Python
//! package): film geometry, starting values and one `[[run]]` table per data file
//! (MODEL.md sections 7-8; see examples/campaign/). The CLI reads them from TOML,
//! the Python package from the dict of `tomllib`; both deserialize into
//! [`CampaignFile`] and turn it into the library's [`CampaignRun`]s and
//! [`CampaignOptions`] with [`CampaignFile::into_inputs`].

use std::path::Path;

use serde::Deserialize;

use super::stack::StackEntry;
use super::{KeyPath, SchemaError};
use crate::limits::{self, Limit};
use crate::{
    data::ColumnChoice, data::ReadOptions, fit::CampaignOptions, fit::CampaignRun, fit::RunKind,
    read_series,
};

/// A campaign file as written, before validation.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignFile {
    /// Film thickness e0 (default 1.5um).
    thickness: Option<String>,
    /// Probe radius R (default 25.9mm).
    radius: Option<String>,
    start_modulus: Option<String>,
    start_mobility: Option<String>,
    #[serde(default)]
    fit_edge_band: bool,
    #[serde(default)]
    fit_force: bool,
    edge_band: Option<f64>,
    #[serde(default)]
    run: Vec<CampaignEntry>,
}

/// One `[[run]]`: a data file (or an image stack, [`StackEntry`]), its kind, load and
/// columns.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignEntry {
    /// The radius (and force) data file, relative to the campaign file.
    file: Option<String>,
    /// An image stack measured for the radii instead of `file`.
    stack: Option<StackEntry>,
    kind: String,
    load: String,
    velocity: Option<String>,
    static_time: Option<String>,
    time_column: Option<String>,
    time_unit: Option<String>,
    radius_column: Option<String>,
    radius_unit: Option<String>,
    force_column: Option<String>,
    force_unit: Option<String>,
}

/// A quantity with a unit, checked against the range of `limit` (the range of
/// its key, [`crate::limits`]); `what` names it in errors.
fn quantity(value: &str, limit: &Limit, what: &str, at: KeyPath) -> Result<f64, SchemaError> {
    limit
        .parse(value)
        .map_err(|e| SchemaError::at(at, format!("{what}: {e}")))
}

/// The range of the key `name` (every quantity key of the file has one).
fn range(name: &str) -> &'static Limit {
    limits::quantity_named(name).expect("every quantity key of the campaign has a range")
}

impl CampaignFile {
    /// Validate the campaign into its runs (data series read relative to `dir`, the
    /// directory of the file) and the fit options; `fit_force` adds the friction
    /// force to the sliding runs' data as the file's `fit_force` does.
    pub fn into_inputs(
        self,
        dir: &Path,
        fit_force: bool,
    ) -> Result<(Vec<CampaignRun>, CampaignOptions), SchemaError> {
        if self.run.is_empty() {
            return Err(SchemaError::file("no [[run]] entries"));
        }
        let root = KeyPath::root();
        let fit_force = fit_force || self.fit_force;
        let optional = |s: &Option<String>, key: &'static str| {
            s.as_deref()
                .map(|s| quantity(s, range(key), key, root.key(key)))
                .transpose()
        };
        let thickness_m = optional(&self.thickness, "thickness")?.unwrap_or(1.5e-6);
        let probe_radius_m = optional(&self.radius, "radius")?.unwrap_or(25.9e-3);
        let mut runs = Vec::new();
        for (i, r) in self.run.iter().enumerate() {
            let at = root.key("run").index(i);
            let name = match (&r.file, &r.stack) {
                (Some(file), None) => file.clone(),
                (None, Some(stack)) => stack.path().to_string(),
                _ => {
                    return Err(SchemaError::at(
                        at,
                        format!("run {}: give exactly one of 'file' and 'stack'", i + 1),
                    ))
                }
            };
            let what = |s: &str| format!("run {} ({name}): {s}", i + 1);
            let load = quantity(&r.load, &limits::LOAD, &what("load"), at.key("load"))?;
            let kind = match r.kind.trim().to_lowercase().as_str() {
                "indentation" => RunKind::Indentation,
                "sliding" => {
                    let v = r.velocity.as_deref().ok_or_else(|| {
                        SchemaError::at(at.clone(), what("a sliding run needs 'velocity'"))
                    })?;
                    let ts = r.static_time.as_deref().ok_or_else(|| {
                        SchemaError::at(at.clone(), what("a sliding run needs 'static_time'"))
                    })?;
                    RunKind::Sliding {
                        velocity_m_per_s: quantity(
                            v,
                            &limits::VELOCITY,
                            &what("velocity"),
                            at.key("velocity"),
                        )?,
                        static_time_s: quantity(
                            ts,
                            range("static_time"),
                            &what("static_time"),
                            at.key("static_time"),
                        )?,
                    }
                }
                other => {
                    return Err(SchemaError::at(
                        at.key("kind"),
                        what(&format!(
                            "kind must be 'indentation' or 'sliding', got '{other}'"
                        )),
                    ))
                }
            };
            let use_force = fit_force && matches!(kind, RunKind::Sliding { .. });
            let series = match &r.stack {
                Some(stack) => {
                    let columns_given = [&r.time_column, &r.time_unit, &r.radius_column]
                        .into_iter()
                        .chain([&r.radius_unit, &r.force_column, &r.force_unit])
                        .any(Option::is_some);
                    if columns_given {
                        return Err(SchemaError::at(
                            at,
                            what("the columns and units are a data file's: a stack's measurement has t_s and a_m"),
                        ));
                    }
                    if use_force {
                        return Err(SchemaError::at(
                            at,
                            what("fit_force needs the friction force, which an image stack does not record: give the run as a file with a force column"),
                        ));
                    }
                    stack.measure(dir, probe_radius_m, thickness_m, &at.key("stack"))?
                }
                None => read_series(&dir.join(&name), &r.columns(use_force))?,
            };
            runs.push(CampaignRun {
                name,
                series,
                load_n: load,
                kind,
                use_force,
            });
        }
        let mut numerical = crate::NumericalConfig::default();
        if let Some(w) = self.edge_band {
            numerical.edge.band = limits::EDGE_BAND
                .check(w)
                .map_err(|e| SchemaError::at(root.key("edge_band"), format!("edge_band: {e}")))?;
        }
        let options = CampaignOptions {
            thickness_m,
            probe_radius_m,
            start_modulus_pa: optional(&self.start_modulus, "start_modulus")?,
            start_mobility_m4_per_n_s: optional(&self.start_mobility, "start_mobility")?,
            fit_edge_band: self.fit_edge_band,
            model: crate::ModelSpec::Si(numerical),
            interrupt: crate::Interrupt::default(),
        };
        Ok((runs, options))
    }
}

impl CampaignEntry {
    /// The columns to read from the run's data file.
    fn columns(&self, use_force: bool) -> ReadOptions {
        ReadOptions {
            time: ColumnChoice::named(&self.time_column, &self.time_unit),
            radius: ColumnChoice::named(&self.radius_column, &self.radius_unit),
            force: ColumnChoice::named(&self.force_column, &self.force_unit),
            need_radius: true,
            need_force: use_force,
        }
    }
}
