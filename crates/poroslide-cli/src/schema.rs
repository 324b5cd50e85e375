//! The experiment and campaign files read from TOML: the text is deserialized into
//! the library's schemas ([`poroslide::schema`]) and validated there; errors name
//! the file and, from the spans of the TOML document, the line of the value.

use std::path::Path;

use anyhow::{anyhow, Context};
use poroslide::schema::{Key, KeyPath, SchemaError};

/// The line (from 1) of byte `offset` of `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())]
        .bytes()
        .filter(|&b| b == b'\n')
        .count()
        + 1
}

/// The line of the value at `at` in the TOML `text` (`None` for the root, or when
/// the path names no value of the text).
fn line_at(text: &str, at: &KeyPath) -> Option<usize> {
    if at.is_root() {
        return None;
    }
    let doc = toml_edit::ImDocument::parse(text).ok()?;
    let mut item = doc.as_item();
    for key in &at.0 {
        item = match key {
            Key::Name(name) => item.get(*name)?,
            Key::Index(index) => item.get(*index)?,
        };
    }
    item.span().map(|span| line_of(text, span.start))
}

/// A schema error as the CLI reports it: `file:line: message` (the line of the value
/// looked up in `text`), the library's own errors as they are.
fn schema_error(file: &str, text: Option<&str>, e: SchemaError) -> anyhow::Error {
    match e {
        SchemaError::Invalid { at, message } => match text.and_then(|t| line_at(t, &at)) {
            Some(line) => anyhow!("{file}:{line}: {message}"),
            None => anyhow!("{file}: {message}"),
        },
        SchemaError::Parameter(e) => e.into(),
        SchemaError::Data(e) => e.into(),
        SchemaError::Stack(e) => e.into(),
    }
}

/// The key of the `key = value` line `line` (from 1) of `text`, if it is one: a
/// value the deserializer refuses (an integer too large for `points`) is reported
/// with its key and range.
fn key_on_line(text: &str, line: usize) -> Option<String> {
    let (key, _) = text.lines().nth(line.checked_sub(1)?)?.split_once('=')?;
    let key = key.trim().trim_matches('"');
    (!key.is_empty() && !key.starts_with('[')).then(|| key.to_string())
}

/// Deserialize TOML `text` into `T`; a syntax or schema error names `file` and the
/// line (`file:line: message`), and the key of a refused value with its range.
fn from_toml<T: serde::de::DeserializeOwned>(file: &str, text: &str) -> anyhow::Result<T> {
    toml::from_str(text).map_err(|e| {
        let message = e.message().trim().to_string();
        let Some(span) = e.span() else {
            return anyhow!("{file}: {message}");
        };
        let line = line_of(text, span.start);
        let Some(key) = key_on_line(text, line) else {
            return anyhow!("{file}:{line}: {message}");
        };
        let last = key.rsplit('.').next().unwrap_or(&key).trim();
        let range = match last {
            "points" => Some(poroslide::limits::POINTS.range_text()),
            name => poroslide::limits::quantity_named(name).map(|l| l.range_text()),
        };
        match range {
            Some(range) => {
                anyhow!("{file}:{line}: '{key}': {message} (supported range {range})")
            }
            None => anyhow!("{file}:{line}: '{key}': {message}"),
        }
    })
}

pub mod experiment {
    //! Experiment files for `poroslide run` (the schema: [`poroslide::schema::experiment`]).

    use super::*;
    use poroslide::schema::experiment::{Experiment, ExperimentFile};

    /// Read and validate an experiment file.
    pub fn load(path: &Path) -> anyhow::Result<Experiment> {
        let file = path.display().to_string();
        let text =
            std::fs::read_to_string(path).with_context(|| format!("cannot read '{file}'"))?;
        parse(&file, &text)
    }

    /// Parse an experiment from TOML text; `file` names it in errors, with the line
    /// of the offending value.
    pub fn parse(file: &str, text: &str) -> anyhow::Result<Experiment> {
        let raw: ExperimentFile = from_toml(file, text)?;
        raw.validate()
            .map_err(|e| schema_error(file, Some(text), e))
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn single_protocol() {
            let e = parse(
                "x.toml",
                r#"
model = "circular"
[probe]
load = "200mN"
[[segment]]
kind = "hold"
duration = "20s"
[[segment]]
kind = "slide"
duration = "1min"
velocity = "10um/s"
"#,
            )
            .unwrap();
            assert_eq!(e.runs.len(), 1);
            let p = &e.runs[0].1;
            assert_eq!(p.segments.len(), 2);
            assert_eq!(p.segments[1].duration_s, 60.0);
            assert!((p.segments[1].velocity_m_per_s - 1e-5).abs() < 1e-18);
        }

        #[test]
        fn errors_name_the_file_line_and_key() {
            let e = parse(
                "x.toml",
                "[[segment]]\nkind = \"slide\"\nduration = \"5s\"\n",
            )
            .unwrap_err();
            assert!(
                e.to_string().contains("x.toml:2") && e.to_string().contains("velocity"),
                "{e}"
            );
            let e = parse(
                "x.toml",
                "[[segment]]\nkind = \"hold\"\nduration = \"5mm\"\n",
            )
            .unwrap_err();
            assert!(
                e.to_string().contains("x.toml:3") && e.to_string().contains("a time"),
                "{e}"
            );
            let e =
                parse("x.toml", "[[segment]]\nkind = \"hold\"\nduraton = \"5s\"\n").unwrap_err();
            assert!(e.to_string().contains("duraton"), "{e}");
            let e = parse("x.toml", "[[segment]]\n").unwrap_err();
            assert!(e.to_string().starts_with("x.toml:1"), "{e}");
            let e = parse("x.toml", "model = \"circular\"\n").unwrap_err();
            assert!(e.to_string().contains("no protocol"), "{e}");
        }

        /// `points = 100000000000` aborted on an allocation of 800 GB,
        /// `points = 18446744073709551615` panicked, `points = 10000000` ran for
        /// minutes: each is refused with the key, its line and the range.
        #[test]
        fn huge_points_are_refused_with_the_key_and_range() {
            let protocol = "[[segment]]\nkind = \"hold\"\nduration = \"20s\"\n";
            for points in [
                "100000000000",
                "18446744073709551615",
                "10000000",
                "-1",
                "0",
            ] {
                let text = format!("title = \"x\"\npoints = {points}\n{protocol}");
                let e = parse("x.toml", &text).unwrap_err().to_string();
                assert!(e.starts_with("x.toml:2: 'points': "), "{e}");
                assert!(e.contains("2 to 100000"), "{e}");
            }
        }

        /// A duration of 1e300 s was accepted and overflowed the sampled times.
        #[test]
        fn huge_durations_and_velocities_are_refused_with_the_range() {
            let e = parse(
                "x.toml",
                "[[segment]]\nkind = \"slide\"\nduration = 1e300\nvelocity = \"1um/s\"\n",
            )
            .unwrap_err()
            .to_string();
            assert_eq!(
                e,
                "x.toml:3: 'duration': 1e300 s is outside the supported range 1e-6 to 1e8 s"
            );
            let e = parse(
                "x.toml",
                "[[segment]]\nkind = \"slide\"\nduration = \"1s\"\nvelocity = \"1e300m/s\"\n",
            )
            .unwrap_err()
            .to_string();
            assert!(
                e.starts_with("x.toml:4: 'velocity': 1e300 m/s is outside"),
                "{e}"
            );
        }

        #[test]
        fn values_in_runs_and_tables_have_their_lines() {
            let text = "[film]\nthickness = \"-1um\"\n[[run]]\n[[run.segment]]\nkind = \"hold\"\nduration = \"1s\"\n";
            let e = parse("x.toml", text).unwrap_err();
            assert!(e.to_string().starts_with("x.toml:2: 'thickness'"), "{e}");
            let text = "[[run]]\nname = \"a\"\n[[run.segment]]\nkind = \"hold\"\nduration = \"1s\"\n[[run]]\n[[run.segment]]\nkind = \"slide\"\nduration = \"1s\"\nvelocity = \"0um/s\"\n";
            let e = parse("x.toml", text).unwrap_err();
            assert!(e.to_string().starts_with("x.toml:10: 'velocity'"), "{e}");
        }
    }
}

pub mod campaign {
    //! Campaign files for `poroslide fit campaign` (the schema:
    //! [`poroslide::schema::campaign`]).

    use super::*;
    use poroslide::schema::campaign::CampaignFile;
    use poroslide::{fit::CampaignOptions, fit::CampaignRun};

    /// Read and validate a campaign file: its runs (data series read relative to the
    /// file's directory) and the fit options.
    pub fn load(
        path: &Path,
        fit_force: bool,
    ) -> anyhow::Result<(Vec<CampaignRun>, CampaignOptions)> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                anyhow!("{}: no such file", path.display())
            } else {
                anyhow!("{}: cannot read: {e}", path.display())
            }
        })?;
        parse(path, &text, fit_force)
    }

    /// Parse and validate a campaign from its TOML `text`; `path` names it in errors
    /// and its directory is where the runs' data files are read from (as [`load`]
    /// does).
    pub fn parse(
        path: &Path,
        text: &str,
        fit_force: bool,
    ) -> anyhow::Result<(Vec<CampaignRun>, CampaignOptions)> {
        let file = path.display().to_string();
        let raw: CampaignFile = from_toml(&file, text)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        raw.into_inputs(dir, fit_force)
            .map_err(|e| schema_error(&file, Some(text), e))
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

        /// A campaign's `static_time = "1e300s"` was accepted.
        #[test]
        fn huge_campaign_times_are_refused_with_the_key_and_line() {
            let text = "[[run]]\nfile = \"a.csv\"\nkind = \"sliding\"\nload = \"200mN\"\nvelocity = \"1um/s\"\nstatic_time = \"1e300s\"\n";
            let e = parse(Path::new("c.toml"), text, false)
                .unwrap_err()
                .to_string();
            assert!(e.starts_with("c.toml:6: "), "{e}");
            assert!(
                e.contains("static_time: 1e300 s is outside the supported range"),
                "{e}"
            );
        }

        /// A model's settings written as a TOML table, with the edge criterion under
        /// the names users write, still read (and an unknown key refused).
        #[test]
        fn a_model_table_reads_its_edge_criterion() {
            use poroslide::physics::edge::{EdgeCriterion, EdgeScope};
            let text = "kind = \"free\"\nharmonics = 60\nedge_band = 0.02\nedge_scope = \"axis\"\n";
            let spec: poroslide::ModelSpec = toml::from_str(text).unwrap();
            assert_eq!(spec.edge(), Some(EdgeCriterion::new(0.02, EdgeScope::Axis)));
            let si: poroslide::ModelSpec =
                toml::from_str("kind = \"si\"\nedge_band = 0.005\n").unwrap();
            assert_eq!(
                si.edge(),
                Some(EdgeCriterion::new(0.005, EdgeScope::Contour))
            );
            assert!(
                toml::from_str::<poroslide::ModelSpec>("kind = \"si\"\nedge = 0.01\n").is_err()
            );
        }

        #[test]
        fn parse_names_the_file_in_errors() {
            let e = parse(Path::new("dir/c.toml"), "thickness = \"nan\"\n", false).unwrap_err();
            assert!(e.to_string().starts_with("dir/c.toml: "), "{e}");
        }
    }
}
