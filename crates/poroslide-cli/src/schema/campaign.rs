//! Campaign files for `poroslide fit campaign`: film geometry, starting values and
//! one `[[run]]` table per data file, read into the library's [`CampaignRun`]s and
//! [`CampaignOptions`] (MODEL.md sections 7-8; see examples/campaign/).

use std::path::Path;

use serde::Deserialize;

use poroslide::{
    parse_quantity, read_series, CampaignOptions, CampaignRun, ColumnChoice, QuantityKind,
    ReadOptions, RunKind,
};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CampaignFile {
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

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CampaignEntry {
    /// The data file (CSV), or with `stack` its name in the report.
    #[serde(default)]
    file: String,
    /// An image stack measured in place of a data file (MODEL.md §12), with the
    /// options of `poroslide images measure`.
    stack: Option<String>,
    pixel_size: Option<String>,
    frame_interval: Option<String>,
    start_time: Option<String>,
    /// Degrees from +x towards +y; absent: estimated per frame.
    sliding_direction: Option<f64>,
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

/// A quantity with a unit, positive (a time may be zero); errors name the file.
fn quantity(value: &str, kind: QuantityKind, what: &str, path: &Path) -> anyhow::Result<f64> {
    let v = parse_quantity(value, kind)
        .map_err(|e| anyhow::anyhow!("{}: {what}: {e}", path.display()))?;
    if v < 0.0 || (v == 0.0 && kind != QuantityKind::Time) {
        anyhow::bail!("{}: {what} must be positive, got '{value}'", path.display());
    }
    Ok(v)
}

/// Read and validate a campaign file: its runs (data series read relative to the
/// file's directory) and the fit options.
pub fn load(path: &Path, fit_force: bool) -> anyhow::Result<(Vec<CampaignRun>, CampaignOptions)> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            anyhow::anyhow!("{}: no such file", path.display())
        } else {
            anyhow::anyhow!("{}: cannot read: {e}", path.display())
        }
    })?;
    parse(path, &text, fit_force)
}

/// Parse and validate a campaign from its TOML `text`; `path` names it in errors and
/// its directory is where the runs' data files are read from (as [`load`] does).
pub fn parse(
    path: &Path,
    text: &str,
    fit_force: bool,
) -> anyhow::Result<(Vec<CampaignRun>, CampaignOptions)> {
    let raw: CampaignFile = toml::from_str(text)
        .map_err(|e| anyhow::anyhow!("{}: {}", path.display(), e.to_string().replace('\n', " ")))?;
    if raw.run.is_empty() {
        anyhow::bail!("{}: no [[run]] entries", path.display());
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let fit_force = fit_force || raw.fit_force;
    let mut runs = Vec::new();
    for (i, r) in raw.run.iter().enumerate() {
        let label = r.stack.as_deref().unwrap_or(&r.file);
        let what = |s: &str| format!("run {} ({label}): {s}", i + 1);
        let load = quantity(&r.load, QuantityKind::Force, &what("load"), path)?;
        let kind = match r.kind.trim().to_lowercase().as_str() {
            "indentation" => RunKind::Indentation,
            "sliding" => {
                let v = r.velocity.as_deref().ok_or_else(|| {
                    anyhow::anyhow!(
                        "{}: {}",
                        path.display(),
                        what("a sliding run needs 'velocity'")
                    )
                })?;
                let ts = r.static_time.as_deref().ok_or_else(|| {
                    anyhow::anyhow!(
                        "{}: {}",
                        path.display(),
                        what("a sliding run needs 'static_time'")
                    )
                })?;
                RunKind::Sliding {
                    velocity_m_per_s: quantity(v, QuantityKind::Velocity, &what("velocity"), path)?,
                    static_time_s: quantity(ts, QuantityKind::Time, &what("static_time"), path)?,
                }
            }
            other => anyhow::bail!(
                "{}: {}",
                path.display(),
                what(&format!(
                    "kind must be 'indentation' or 'sliding', got '{other}'"
                ))
            ),
        };
        let use_force = fit_force && matches!(kind, RunKind::Sliding { .. });
        let columns = ReadOptions {
            time: ColumnChoice {
                name: r.time_column.clone(),
                unit: r.time_unit.clone(),
            },
            radius: ColumnChoice {
                name: r.radius_column.clone(),
                unit: r.radius_unit.clone(),
            },
            force: ColumnChoice {
                name: r.force_column.clone(),
                unit: r.force_unit.clone(),
            },
            need_radius: true,
            need_force: use_force,
        };
        let (series, name) = match (&r.stack, r.file.is_empty()) {
            (Some(stack), true) => (
                measured_series(path, dir, r, stack, &raw, &what)?,
                stack.clone(),
            ),
            (None, false) => (read_series(&dir.join(&r.file), &columns)?, r.file.clone()),
            _ => anyhow::bail!(
                "{}: {}",
                path.display(),
                what("give either 'file' (a data file) or 'stack' (an image stack)")
            ),
        };
        runs.push(CampaignRun {
            name,
            series,
            load_n: load,
            kind,
            use_force,
        });
    }
    let mut numerical = poroslide::NumericalConfig::default();
    if let Some(w) = raw.edge_band {
        if !(w > 0.0 && w <= 0.5) {
            anyhow::bail!("{}: edge_band must be in (0, 0.5], got {w}", path.display());
        }
        numerical.edge_band = w;
    }
    let options = CampaignOptions {
        thickness_m: match &raw.thickness {
            Some(t) => quantity(t, QuantityKind::Length, "thickness", path)?,
            None => 1.5e-6,
        },
        probe_radius_m: match &raw.radius {
            Some(t) => quantity(t, QuantityKind::Length, "radius", path)?,
            None => 25.9e-3,
        },
        start_modulus_pa: raw
            .start_modulus
            .as_deref()
            .map(|s| quantity(s, QuantityKind::Pressure, "start_modulus", path))
            .transpose()?,
        start_mobility_m4_per_n_s: raw
            .start_mobility
            .as_deref()
            .map(|s| quantity(s, QuantityKind::Mobility, "start_mobility", path))
            .transpose()?,
        fit_edge_band: raw.fit_edge_band,
        numerical,
        free_line: None,
        interrupt: poroslide::Interrupt::default(),
    };
    Ok((runs, options))
}

/// The radius series of an image stack: measured frame by frame as `poroslide
/// images measure` does (the model method), frames that cannot be measured left out.
fn measured_series(
    path: &Path,
    dir: &Path,
    r: &CampaignEntry,
    stack: &str,
    raw: &CampaignFile,
    what: &dyn Fn(&str) -> String,
) -> anyhow::Result<poroslide::Series> {
    use poroslide::images::measure::{measure_frames, MeasureConfig, SlidingDirection};
    let need = |v: &Option<String>, key: &str, kind: QuantityKind| -> anyhow::Result<f64> {
        let v = v.as_deref().ok_or_else(|| {
            anyhow::anyhow!(
                "{}: {}",
                path.display(),
                what(&format!("a stack needs '{key}'"))
            )
        })?;
        quantity(v, kind, &what(key), path)
    };
    let pixel_size_m = need(&r.pixel_size, "pixel_size", QuantityKind::Length)?;
    let interval = need(&r.frame_interval, "frame_interval", QuantityKind::Time)?;
    let start = match &r.start_time {
        Some(t) => quantity(t, QuantityKind::Time, &what("start_time"), path)?,
        None => 0.0,
    };
    let thickness_m = match &raw.thickness {
        Some(t) => quantity(t, QuantityKind::Length, "thickness", path)?,
        None => 1.5e-6,
    };
    let config = MeasureConfig {
        pixel_size_m,
        probe_radius_m: match &raw.radius {
            Some(t) => quantity(t, QuantityKind::Length, "radius", path)?,
            None => 25.9e-3,
        },
        optics: poroslide::images::optics::Optics::new(poroslide::images::optics::OpticsSpec {
            film_thickness_m: thickness_m,
            ..Default::default()
        })?,
        sliding_direction: match r.sliding_direction {
            Some(deg) => SlidingDirection::Angle {
                rad: deg.to_radians(),
            },
            None => SlidingDirection::Auto,
        },
        ..MeasureConfig::default()
    };
    config
        .validate()
        .map_err(|e| anyhow::anyhow!("{}: {}", path.display(), what(&e.kind.to_string())))?;
    let file = dir.join(stack);
    let frames = poroslide::images::stack::Stack::open(&file)?.frames();
    let (mut t, mut a, mut sa) = (Vec::new(), Vec::new(), Vec::new());
    for m in measure_frames(frames, &config) {
        match m {
            Ok(m) => {
                if let Some(am) = m.a_m {
                    t.push(start + interval * m.frame as f64);
                    a.push(am);
                    sa.push(m.a_stderr_m);
                }
            }
            Err(poroslide::images::measure::StreamError::Read { source, .. }) => {
                return Err(source.into())
            }
            Err(poroslide::images::measure::StreamError::Measure(_)) => {}
        }
    }
    if t.is_empty() {
        anyhow::bail!(
            "{}: {}",
            path.display(),
            what("no frame of the stack could be measured")
        );
    }
    Ok(poroslide::Series {
        file: file.display().to_string(),
        time_s: t,
        radius_m: Some(a),
        force_n: None,
        radius_stderr_m: sa.into_iter().collect(),
        time_column: "t_s".into(),
        warnings: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_reads_what_load_reads() {
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/campaign/campaign.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        let loaded = load(&path, false).unwrap();
        let parsed = parse(&path, &text, false).unwrap();
        assert_eq!(loaded.0, parsed.0);
        assert_eq!(loaded.1.thickness_m, parsed.1.thickness_m);
        assert_eq!(loaded.1.probe_radius_m, parsed.1.probe_radius_m);
        assert_eq!(loaded.0.len(), 3);
    }

    #[test]
    fn parse_names_the_file_in_errors() {
        let e = parse(Path::new("dir/c.toml"), "thickness = \"nan\"\n", false).unwrap_err();
        assert!(e.to_string().starts_with("dir/c.toml: "), "{e}");
    }
}
