//! Reading measured time series: `a(t)` (contact images) and `Ft(t)` (force sensor)
//! from CSV-like text files, for the fits of [`crate::fit`].
//!
//! A file has one header row; columns are found by name, case-insensitively:
//! the files poroslide writes (`t_s`, `t_sli_s`, `t_tot_s`, `a_m`, `ft_n`) and the
//! usual lab spellings with the unit in brackets or parentheses (`t [s]`,
//! `time (s)`, `a [um]`, `radius (µm)`, `Ft [mN]`). Units are read with
//! [`crate::parse_quantity`]. Cells are separated by commas, semicolons or tabs
//! (detected from the header) and split by the `csv` crate, so a quoted cell may
//! contain the separator (`"a, radius [um]"`); lines starting with `#` and blank
//! lines are skipped.
//! With semicolons, a decimal comma (`1,5`) is accepted.
//!
//! Every error names the file and, where it applies, the 1-based line number.

use std::path::Path;

use serde::Serialize;
use thiserror::Error;

use crate::units::{parse_quantity, QuantityKind};

/// Why a data file cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DataError {
    /// The file does not exist.
    #[error("{file}: no such file")]
    Missing { file: String },
    /// The file cannot be read.
    #[error("{file}: cannot read: {message}")]
    Io { file: String, message: String },
    /// No header row (only comments or blank lines).
    #[error("{file}: the file is empty (no header row)")]
    Empty { file: String },
    /// The text cannot be split into cells (the `csv` reader's message).
    #[error("{file}, line {line}: {message}")]
    Malformed {
        file: String,
        line: usize,
        message: String,
    },
    /// A needed column is not there.
    #[error("{file}: no {what} column (looked for {looked_for}); columns found: {found}")]
    MissingColumn {
        file: String,
        what: &'static str,
        looked_for: String,
        found: String,
    },
    /// A column's unit is not one of the expected kind.
    #[error("{file}: column '{column}': {message}")]
    BadUnit {
        file: String,
        column: String,
        message: String,
    },
    /// A cell is not a number (or is missing).
    #[error("{file}, line {line}: column '{column}': '{cell}' is not a number")]
    NotNumber {
        file: String,
        line: usize,
        column: String,
        cell: String,
    },
    /// A NaN or infinite value.
    #[error("{file}, line {line}: column '{column}': '{cell}' is not finite (NaN or infinite)")]
    NotFinite {
        file: String,
        line: usize,
        column: String,
        cell: String,
    },
    /// A finite value beyond any measurement (a time beyond the longest duration,
    /// a radius beyond the largest probe, a force beyond the largest load of
    /// [`crate::limits`]): the fits' scales would overflow.
    #[error("{file}, line {line}: column '{column}': '{cell}' is outside the supported range -{max:e} to {max:e} {unit}")]
    OutOfRange {
        file: String,
        line: usize,
        column: String,
        cell: String,
        max: f64,
        unit: &'static str,
    },
    /// Time does not strictly increase.
    #[error("{file}, line {line}: time is not strictly increasing ({value} s after {previous} s)")]
    NotIncreasing {
        file: String,
        line: usize,
        previous: f64,
        value: f64,
    },
    /// Fewer data points than the fit needs.
    #[error("{file}: {points} data points, but at least {needed} are needed for {parameters} fitted parameters")]
    TooFewPoints {
        file: String,
        points: usize,
        needed: usize,
        parameters: usize,
    },
}

/// Which column to use for one quantity, and in which unit.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ColumnChoice {
    /// Exact header (case-insensitive); `None`: detect by name.
    pub name: Option<String>,
    /// Unit of the column (`um`, `mN`, `min`, ...); `None`: from the header, else SI.
    pub unit: Option<String>,
}

impl ColumnChoice {
    /// The column called `name` (`None`: detected by name) in `unit` (`None`: from
    /// the header, else SI).
    pub fn named(name: &Option<String>, unit: &Option<String>) -> Self {
        ColumnChoice {
            name: name.clone(),
            unit: unit.clone(),
        }
    }
}

/// What to read from a file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadOptions {
    /// Time column.
    pub time: ColumnChoice,
    /// Contact radius column.
    pub radius: ColumnChoice,
    /// Friction force column.
    pub force: ColumnChoice,
    /// Fail if there is no radius column.
    pub need_radius: bool,
    /// Fail if there is no force column.
    pub need_force: bool,
}

/// A measured series in SI units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    /// The file it came from.
    pub file: String,
    /// Time, seconds (strictly increasing).
    pub time_s: Vec<f64>,
    /// Contact radius, metres, if the file has it.
    pub radius_m: Option<Vec<f64>>,
    /// Friction force, newtons, if the file has it.
    pub force_n: Option<Vec<f64>>,
    /// Standard error of each contact radius, metres, if the file has it (the
    /// `a_stderr_m` column of `poroslide images measure`): the fits of `a(t)` weight
    /// the points by it.
    pub radius_stderr_m: Option<Vec<f64>>,
    /// Header of the time column used.
    pub time_column: String,
    /// Plausibility warnings from reading the file (e.g. a radius column without a
    /// unit whose values, read as metres, exceed 1 cm): the data are used as read,
    /// and the caller shows these to the user.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

impl Series {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Fail with [`DataError::TooFewPoints`] unless there are more than `parameters` points.
    pub fn require_points(&self, parameters: usize) -> Result<(), DataError> {
        require_points(&self.file, self.len(), parameters)
    }
}

pub(crate) fn require_points(
    file: &str,
    points: usize,
    parameters: usize,
) -> Result<(), DataError> {
    let needed = parameters + 1;
    if points < needed {
        return Err(DataError::TooFewPoints {
            file: file.to_string(),
            points,
            needed,
            parameters,
        });
    }
    Ok(())
}

/// The largest magnitude of a time cell: the longest duration of
/// [`crate::limits::DURATION`].
const TIME_BOUND: (f64, &str) = (crate::limits::DURATION.max, "s");
/// The largest magnitude of a radius cell: far beyond any contact (a radius in µm
/// read as metres stays below it and is warned about), small enough that the fits'
/// powers of it stay finite.
const RADIUS_BOUND: (f64, &str) = (1e6, "m");
/// The largest magnitude of a force cell, for the same reasons.
const FORCE_BOUND: (f64, &str) = (1e6, "N");

/// Read a series from a file (see the module documentation for the format).
pub fn read_series(path: &Path, options: &ReadOptions) -> Result<Series, DataError> {
    let file = path.display().to_string();
    let text = std::fs::read(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => DataError::Missing { file: file.clone() },
        _ => DataError::Io {
            file: file.clone(),
            message: e.to_string(),
        },
    })?;
    let text = String::from_utf8_lossy(&text);
    parse_series(&text, &file, options)
}

/// A header split into its name (lower case, trimmed) and its unit, if any.
fn split_header(header: &str) -> (String, Option<String>) {
    let h = clean(header);
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let (Some(i), true) = (h.find(open), h.ends_with(close)) {
            let name = h[..i].trim().to_lowercase();
            let unit = h[i + 1..h.len() - 1].trim().to_string();
            return (name, (!unit.is_empty()).then_some(unit));
        }
    }
    let lower = h.to_lowercase();
    // poroslide's own spellings: t_s, t_sli_s, a_m, ft_n
    for (suffix, unit) in [("_s", "s"), ("_m", "m"), ("_n", "N")] {
        if let Some(base) = lower.strip_suffix(suffix) {
            if !base.is_empty() {
                return (base.to_string(), Some(unit.to_string()));
            }
        }
    }
    (lower, None)
}

const TIME_NAMES: &[&str] = &[
    "t_sli",
    "t",
    "time",
    "t_tot",
    "sliding time",
    "t_sliding",
    "elapsed time",
];
const RADIUS_NAMES: &[&str] = &["a", "radius", "contact radius", "contact_radius", "a_c"];
const RADIUS_STDERR_NAMES: &[&str] = &["a_stderr", "a stderr", "radius_stderr", "a_se", "sigma_a"];
const FORCE_NAMES: &[&str] = &[
    "ft",
    "f_t",
    "friction",
    "friction force",
    "friction_force",
    "force",
    "lateral force",
];

struct Column {
    index: usize,
    header: String,
    scale: f64,
    /// Whether neither the header nor an option gave a unit (the column is read in SI).
    assumed_si: bool,
}

fn find_column(
    file: &str,
    headers: &[&str],
    choice: &ColumnChoice,
    names: &[&str],
    kind: QuantityKind,
    what: &'static str,
) -> Result<Option<Column>, DataError> {
    let split: Vec<(String, Option<String>)> = headers.iter().map(|h| split_header(h)).collect();
    let index = match &choice.name {
        Some(wanted) => {
            let w = wanted.trim().to_lowercase();
            headers
                .iter()
                .position(|h| clean(h).to_lowercase() == w)
                .or_else(|| split.iter().position(|(n, _)| *n == w))
        }
        None => names
            .iter()
            .find_map(|name| split.iter().position(|(n, _)| n == name)),
    };
    let Some(index) = index else {
        return Ok(None);
    };
    let header = clean(headers[index]).to_string();
    let unit = choice.unit.clone().or_else(|| split[index].1.clone());
    let assumed_si = unit.is_none();
    let scale = match unit {
        None => 1.0,
        Some(u) => parse_quantity(&format!("1 {u}"), kind).map_err(|e| DataError::BadUnit {
            file: file.to_string(),
            column: header.clone(),
            message: format!("unit '{u}' is not {what}-like: {e}"),
        })?,
    };
    Ok(Some(Column {
        index,
        header,
        scale,
        assumed_si,
    }))
}

fn missing(
    file: &str,
    what: &'static str,
    choice: &ColumnChoice,
    names: &[&str],
    headers: &[&str],
) -> DataError {
    DataError::MissingColumn {
        file: file.to_string(),
        what,
        looked_for: match &choice.name {
            Some(n) => format!("'{n}'"),
            None => names.join(", "),
        },
        found: headers
            .iter()
            .map(|h| format!("'{}'", h.trim()))
            .collect::<Vec<_>>()
            .join(", "),
    }
}

/// The cell separator, from the header line: a tab if it has one outside quotes,
/// else a semicolon, else a comma.
fn detect_separator(header_line: &str) -> u8 {
    let mut quoted = false;
    let (mut tab, mut semicolon) = (false, false);
    for c in header_line.chars() {
        match c {
            '"' => quoted = !quoted,
            '\t' if !quoted => tab = true,
            ';' if !quoted => semicolon = true,
            _ => {}
        }
    }
    if tab {
        b'\t'
    } else if semicolon {
        b';'
    } else {
        b','
    }
}

/// A cell with its surrounding whitespace and any stray quotes removed.
fn clean(cell: &str) -> &str {
    cell.trim().trim_matches('"').trim()
}

/// Parse a series from text; `file` names it in errors.
///
/// The cells are split by the `csv` crate (RFC 4180 quoting: a quoted cell may
/// contain the separator, and `""` stands for a quote); comment and blank lines are
/// dropped first, and the reader's line numbers mapped back to the file's.
pub fn parse_series(text: &str, file: &str, options: &ReadOptions) -> Result<Series, DataError> {
    let kept = |l: &str| !l.trim().is_empty() && !l.trim_start().starts_with('#');
    // The kept lines, and the file's line number of each.
    let mut cleaned = String::with_capacity(text.len());
    let mut line_numbers = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim_start_matches('\u{feff}');
        if kept(line) {
            cleaned.push_str(line);
            cleaned.push('\n');
            line_numbers.push(i + 1);
        }
    }
    let Some(header_line) = cleaned.lines().next() else {
        return Err(DataError::Empty {
            file: file.to_string(),
        });
    };
    // the reader's 1-based line in `cleaned` → the file's
    let file_line = |p: Option<&csv::Position>| {
        p.and_then(|p| line_numbers.get((p.line() as usize).max(1) - 1))
            .copied()
            .unwrap_or(0)
    };
    let separator = detect_separator(header_line);
    let mut reader = csv::ReaderBuilder::new()
        .delimiter(separator)
        .has_headers(false)
        .flexible(true)
        .from_reader(cleaned.as_bytes());
    let malformed = |e: csv::Error| DataError::Malformed {
        file: file.to_string(),
        line: file_line(e.position()),
        message: e.to_string(),
    };
    let mut records = reader.records();
    let header_record = match records.next() {
        Some(record) => record.map_err(malformed)?,
        None => {
            return Err(DataError::Empty {
                file: file.to_string(),
            })
        }
    };
    let headers: Vec<&str> = header_record.iter().collect();
    let time = find_column(
        file,
        &headers,
        &options.time,
        TIME_NAMES,
        QuantityKind::Time,
        "time",
    )?
    .ok_or_else(|| missing(file, "time", &options.time, TIME_NAMES, &headers))?;
    let radius = find_column(
        file,
        &headers,
        &options.radius,
        RADIUS_NAMES,
        QuantityKind::Length,
        "length",
    )?;
    if options.need_radius && radius.is_none() {
        return Err(missing(
            file,
            "contact radius",
            &options.radius,
            RADIUS_NAMES,
            &headers,
        ));
    }
    let force = find_column(
        file,
        &headers,
        &options.force,
        FORCE_NAMES,
        QuantityKind::Force,
        "force",
    )?;
    if options.need_force && force.is_none() {
        return Err(missing(
            file,
            "friction force",
            &options.force,
            FORCE_NAMES,
            &headers,
        ));
    }
    // the radius's standard errors, used only beside a radius column
    let radius_stderr = match &radius {
        Some(_) => find_column(
            file,
            &headers,
            &ColumnChoice::default(),
            RADIUS_STDERR_NAMES,
            QuantityKind::Length,
            "length",
        )?,
        None => None,
    };
    let mut series = Series {
        file: file.to_string(),
        time_s: Vec::new(),
        radius_m: radius.as_ref().map(|_| Vec::new()),
        force_n: force.as_ref().map(|_| Vec::new()),
        radius_stderr_m: None,
        time_column: time.header.clone(),
        warnings: Vec::new(),
    };
    let (mut skipped, mut skipped_rows) = (None, 0usize);
    let mut stderr_cells: Vec<Option<f64>> = Vec::new();
    let mut extra_warnings: Vec<String> = Vec::new();
    for record in records {
        let record = record.map_err(malformed)?;
        let line = file_line(record.position());
        let cell = |c: &Column, (max, unit): (f64, &'static str)| -> Result<f64, DataError> {
            let raw = clean(record.get(c.index).unwrap_or(""));
            let owned;
            let s = if separator == b';' && raw.contains(',') && !raw.contains('.') {
                owned = raw.replace(',', ".");
                owned.as_str()
            } else {
                raw
            };
            let v: f64 = s.parse().map_err(|_| DataError::NotNumber {
                file: file.to_string(),
                line,
                column: c.header.clone(),
                cell: raw.to_string(),
            })?;
            let v = v * c.scale;
            if !v.is_finite() {
                return Err(DataError::NotFinite {
                    file: file.to_string(),
                    line,
                    column: c.header.clone(),
                    cell: raw.to_string(),
                });
            }
            if v.abs() > max {
                return Err(DataError::OutOfRange {
                    file: file.to_string(),
                    line,
                    column: c.header.clone(),
                    cell: crate::limits::shorten(raw, 80),
                    max,
                    unit,
                });
            }
            Ok(v)
        };
        let t = cell(&time, TIME_BOUND)?;
        let empty = |c: &Column| clean(record.get(c.index).unwrap_or("")).is_empty();
        // a row without a radius (a frame the image measurement could not read) is
        // left out, and said
        if radius.as_ref().is_some_and(empty) {
            skipped.get_or_insert(line);
            skipped_rows += 1;
            continue;
        }
        if let Some(&previous) = series.time_s.last() {
            if t <= previous {
                return Err(DataError::NotIncreasing {
                    file: file.to_string(),
                    line,
                    previous,
                    value: t,
                });
            }
        }
        series.time_s.push(t);
        if let (Some(c), Some(v)) = (&radius, series.radius_m.as_mut()) {
            v.push(cell(c, RADIUS_BOUND)?);
        }
        if let (Some(c), Some(v)) = (&force, series.force_n.as_mut()) {
            v.push(cell(c, FORCE_BOUND)?);
        }
        if let Some(c) = &radius_stderr {
            stderr_cells.push(if empty(c) {
                None
            } else {
                Some(cell(c, RADIUS_BOUND)?)
            });
        }
    }
    if let Some(c) = &radius_stderr {
        let values: Option<Vec<f64>> = stderr_cells.into_iter().collect();
        if values.is_none() {
            extra_warnings.push(format!(
                "{file}: column '{}' has empty cells: the radii are not weighted",
                c.header
            ));
        }
        series.radius_stderr_m = values;
    }
    if let Some(line) = skipped {
        extra_warnings.push(format!(
            "{file}: {skipped_rows} row(s) without a contact radius left out (the first at line {line})"
        ));
    }
    if series.time_s.is_empty() {
        return Err(DataError::Empty {
            file: file.to_string(),
        });
    }
    series.warnings = plausibility_warnings(&series, &time, radius.as_ref(), force.as_ref());
    series.warnings.extend(extra_warnings);
    Ok(series)
}

/// Values that are implausible in the unit they were read in (radii written
/// in µm under a header without a unit were read as metres, giving a0 = 150 m
/// without a word). Thresholds: a contact radius above 1 cm, a friction force above
/// 1 kN (the load domain's upper end), a time column spanning less than 1 ms.
fn plausibility_warnings(
    series: &Series,
    time: &Column,
    radius: Option<&Column>,
    force: Option<&Column>,
) -> Vec<String> {
    let file = &series.file;
    let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let how = |c: &Column, option: &str, example: &str| {
        let python = option.trim_start_matches("--").replace('-', "_");
        if c.assumed_si {
            format!(
                "column '{}' has no unit and was read in SI; if it is in {example}, write the unit in its header ('{} [{example}]') or set it ({option} {example} on the command line, {python}=\"{example}\" in Python)",
                c.header, c.header
            )
        } else {
            format!(
                "column '{}' was read with the unit given; check it ({option} on the command line, {python}= in Python, overrides it)",
                c.header
            )
        }
    };
    let mut out = Vec::new();
    if let (Some(c), Some(a)) = (radius, series.radius_m.as_deref()) {
        let m = max_abs(a);
        if m > 1e-2 {
            out.push(format!(
                "{file}: contact radii up to {m:e} m (above 1 cm) are implausible: {}",
                how(c, "--radius-unit", "um")
            ));
        }
    }
    if let (Some(c), Some(f)) = (force, series.force_n.as_deref()) {
        let m = max_abs(f);
        if m > 1e3 {
            out.push(format!(
                "{file}: friction forces up to {m:e} N (above 1 kN) are implausible: {}",
                how(c, "--force-unit", "mN")
            ));
        }
    }
    let span = series.time_s[series.time_s.len() - 1] - series.time_s[0];
    if series.time_s.len() > 1 && span < 1e-3 {
        out.push(format!(
            "{file}: the time column spans only {span:e} s (less than 1 ms) for a poroelastic contact: {}",
            how(time, "--time-unit", "min")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> ReadOptions {
        ReadOptions {
            need_radius: true,
            ..ReadOptions::default()
        }
    }

    #[test]
    fn reads_poroslide_and_lab_spellings() {
        let s = parse_series(
            "# c\nt_sli_s,t_tot_s,a_m,ft_n\n0,5,1e-4,0.01\n1,6,1.1e-4,0.02\n",
            "x",
            &opts(),
        )
        .unwrap();
        assert_eq!(s.time_s, vec![0.0, 1.0]);
        assert_eq!(s.radius_m.unwrap()[1], 1.1e-4);
        assert_eq!(s.force_n.unwrap()[0], 0.01);
        assert_eq!(s.time_column, "t_sli_s");

        let s = parse_series(
            "Time (min);Radius (µm);Ft [mN]\n0;100,5;1\n0,5;120;2\n",
            "x",
            &opts(),
        )
        .unwrap();
        assert_eq!(s.time_s, vec![0.0, 30.0]);
        let r = s.radius_m.unwrap();
        assert!((r[0] - 100.5e-6).abs() < 1e-18);
        assert!((s.force_n.unwrap()[1] - 2e-3).abs() < 1e-15);

        let s = parse_series("t [s]\ta [um]\n1\t2\n2\t3\n", "x", &opts()).unwrap();
        assert!((s.radius_m.unwrap()[1] - 3e-6).abs() < 1e-18);
    }

    #[test]
    fn quoted_cells_may_contain_the_separator() {
        let s = parse_series(
            "# lab export\n\"time, elapsed [s]\",\"contact radius (um)\",note\n\
             0,\"1.5\",\"first, frame\"\n1,2,\"say \"\"hi\"\", ok\"\n",
            "q.csv",
            &opts(),
        );
        // the time header is found by an explicit name that contains the separator
        let o = ReadOptions {
            time: ColumnChoice {
                name: Some("time, elapsed".into()),
                unit: None,
            },
            ..opts()
        };
        assert!(s.is_err(), "'time, elapsed' is not a known time spelling");
        let text = "# lab export\n\"time, elapsed [s]\",\"contact radius (um)\",note\n\
                    0,\"1.5\",\"first, frame\"\n1,2,\"say \"\"hi\"\", ok\"\n";
        let s = parse_series(text, "q.csv", &o).unwrap();
        assert_eq!(s.time_s, vec![0.0, 1.0]);
        assert_eq!(s.time_column, "time, elapsed [s]");
        let r = s.radius_m.unwrap();
        assert!((r[0] - 1.5e-6).abs() < 1e-18 && (r[1] - 2e-6).abs() < 1e-18);
        // semicolons, with the decimal comma and a quoted cell holding a semicolon
        let s = parse_series(
            "t [s];a [um];comment\n0;1,5;\"x; y\"\n1;2,5;z\n",
            "q.csv",
            &opts(),
        )
        .unwrap();
        let r = s.radius_m.unwrap();
        assert!((r[0] - 1.5e-6).abs() < 1e-18 && (r[1] - 2.5e-6).abs() < 1e-18);
        // line numbers stay the file's across comments and blank lines
        let e = parse_series(
            "# c\nt_s,a_m,note\n\n0,1,\"a,b\"\n# c\n1,x,\"c,d\"\n",
            "q.csv",
            &opts(),
        )
        .unwrap_err();
        assert!(matches!(e, DataError::NotNumber { line: 6, .. }), "{e}");
    }

    /// Radii in µm under a header without a unit were read as metres without a word
    ///: the series is kept as read, with a warning naming the assumed unit
    /// and how to set it; a declared unit or plausible values give no warning.
    #[test]
    fn implausible_values_in_an_assumed_unit_are_warned_about() {
        let o = ReadOptions::default();
        let s = parse_series("t,a\n0,150\n1,151\n", "um.csv", &o).unwrap();
        assert_eq!(s.radius_m.as_deref(), Some(&[150.0, 151.0][..]));
        assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
        let w = &s.warnings[0];
        assert!(w.starts_with("um.csv:") && w.contains("no unit"), "{w}");
        assert!(
            w.contains("'a [um]'") && w.contains("--radius-unit um"),
            "{w}"
        );
        let s = parse_series("t,a [um]\n0,150\n1,151\n", "f.csv", &o).unwrap();
        assert!(s.warnings.is_empty(), "{:?}", s.warnings);
        let s = parse_series("t,a\n0,1.5e-4\n1,1.51e-4\n", "f.csv", &o).unwrap();
        assert!(s.warnings.is_empty());
        // forces and a time span of microseconds
        let s = parse_series("t,Ft\n0,2000\n1e-5,2100\n", "f.csv", &o).unwrap();
        assert_eq!(s.warnings.len(), 2, "{:?}", s.warnings);
        assert!(s.warnings[0].contains("--force-unit mN"));
        assert!(s.warnings[1].contains("less than 1 ms") && s.warnings[1].contains("--time-unit"));
        // a unit given by option is named as such
        let o = ReadOptions {
            radius: ColumnChoice {
                name: None,
                unit: Some("mm".into()),
            },
            ..ReadOptions::default()
        };
        let s = parse_series("t,a\n0,150\n1,151\n", "f.csv", &o).unwrap();
        assert!(
            s.warnings[0].contains("with the unit given"),
            "{:?}",
            s.warnings
        );
    }

    #[test]
    fn overrides_pick_columns_and_units() {
        let o = ReadOptions {
            time: ColumnChoice {
                name: Some("frame_time".into()),
                unit: Some("ms".into()),
            },
            radius: ColumnChoice {
                name: Some("R_contact".into()),
                unit: Some("um".into()),
            },
            need_radius: true,
            ..ReadOptions::default()
        };
        let s = parse_series("frame_time,R_contact\n10,5\n20,6\n", "x", &o).unwrap();
        assert_eq!(s.time_s, vec![0.01, 0.02]);
        assert!((s.radius_m.unwrap()[0] - 5e-6).abs() < 1e-18);
    }

    #[test]
    fn errors_name_file_and_line() {
        let e = parse_series("t_s,a_m\n0,1\n1,x\n", "f.csv", &opts()).unwrap_err();
        assert!(matches!(e, DataError::NotNumber { line: 3, .. }), "{e}");
        assert!(e.to_string().starts_with("f.csv, line 3"));
        let e = parse_series("t_s,a_m\n0,1\n1,NaN\n", "f.csv", &opts()).unwrap_err();
        assert!(matches!(e, DataError::NotFinite { line: 3, .. }), "{e}");
        let e = parse_series("t_s,a_m\n0,1\n0,1\n", "f.csv", &opts()).unwrap_err();
        assert!(matches!(e, DataError::NotIncreasing { line: 3, .. }), "{e}");
        let e = parse_series("time,b\n0,1\n", "f.csv", &opts()).unwrap_err();
        assert!(e.to_string().contains("columns found: 'time', 'b'"), "{e}");
        let e = parse_series("# only\n\n", "f.csv", &opts()).unwrap_err();
        assert!(matches!(e, DataError::Empty { .. }));
        let e = parse_series("t_s,a_m\n", "f.csv", &opts()).unwrap_err();
        assert!(matches!(e, DataError::Empty { .. }));
        let e = parse_series("t [s],a [mN]\n0,1\n", "f.csv", &opts()).unwrap_err();
        assert!(matches!(e, DataError::BadUnit { .. }), "{e}");
        let e = read_series(Path::new("/nonexistent/x.csv"), &opts()).unwrap_err();
        assert!(matches!(e, DataError::Missing { .. }));
    }

    /// Times of ~1e300 s were read, and the indentation fit reported
    /// `tau = 1.9e292 Gs ± inf`.
    #[test]
    fn values_beyond_any_measurement_are_refused_with_the_range() {
        let e = parse_series("t_s,a_m\n0,1e-4\n1e300,1e-4\n", "f.csv", &opts()).unwrap_err();
        assert!(matches!(e, DataError::OutOfRange { line: 3, .. }), "{e}");
        assert!(e.to_string().contains("-1e8 to 1e8 s"), "{e}");
        let e = parse_series("t_s,a_m\n0,1e-4\n1,1e20\n", "f.csv", &opts()).unwrap_err();
        assert!(e.to_string().contains("column 'a_m'"), "{e}");
    }

    #[test]
    fn the_image_measurement_csv_is_read_without_column_options() {
        let text = "# poroslide images measure\nframe,t_s,a_m,a_stderr_m,rear_radius_m,rear_radius_stderr_m,zeta,flags\n0,0.5,1.2e-4,2e-7,1.1e-4,3e-7,0.9,\n1,1,1.3e-4,1e-7,1.2e-4,3e-7,0.9,\n";
        let s = parse_series(text, "m.csv", &opts()).unwrap();
        assert_eq!(s.time_s, vec![0.5, 1.0]);
        assert_eq!(s.radius_m, Some(vec![1.2e-4, 1.3e-4]));
        assert_eq!(s.radius_stderr_m, Some(vec![2e-7, 1e-7]));
        // unmeasured frames (empty a_m) are left out; empty errors drop the weights
        let text = "t_s,a_m,a_stderr_m\n0,1e-4,\n1,,\n2,1.2e-4,1e-7\n";
        let s = parse_series(text, "m.csv", &opts()).unwrap();
        assert_eq!(s.time_s, vec![0.0, 2.0]);
        assert_eq!(s.radius_stderr_m, None);
        assert_eq!(s.warnings.len(), 2, "{:?}", s.warnings);
        assert!(s.warnings[1].contains("line 3"), "{:?}", s.warnings);
        // no standard errors in a plain file
        let s = parse_series("t_s,a_m\n0,1\n1,2\n", "f.csv", &opts()).unwrap();
        assert_eq!(s.radius_stderr_m, None);
    }
}
