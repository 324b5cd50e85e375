//! The command tree seen as data: which options take a number (recognised from the
//! type their value parser produces), the command the binary parses with (numeric
//! options take negative values, so that `--modulus -1` is refused by the option's
//! own check), and the hidden `option-ranges` table of every dimensional option's
//! supported range (docs/option-ranges.md; `--list` gives the numeric options one a
//! line for the extremes harness of the integration tests).

use std::any::TypeId;
use std::collections::BTreeMap;

use clap::{Arg, CommandFactory};

use crate::args::PecletRange;
use crate::cli::Cli;

/// Whether `arg` takes a number: its value parser produces a float, a whole number,
/// a Péclet range or a grid size.
pub fn is_numeric(arg: &Arg) -> bool {
    let produced = arg.get_value_parser().type_id();
    [
        TypeId::of::<f64>(),
        TypeId::of::<usize>(),
        TypeId::of::<u32>(),
        TypeId::of::<u64>(),
        TypeId::of::<PecletRange>(),
        TypeId::of::<(usize, usize)>(),
    ]
    .into_iter()
    .any(|t| produced == t)
}

/// The command line the binary parses: [`Cli`], whose numeric options each take
/// values that start with `-` (`allow_hyphen_values` on every one, checked by the
/// test `every_numeric_option_takes_values_with_a_hyphen`): a negative number reaches
/// the option's check, which names the option and its range, instead of being read
/// as an unknown flag. Set where each option is declared, not by a pass over the
/// whole tree at start-up, which cost more than a steady state's solve.
pub fn command() -> clap::Command {
    Cli::command()
}

/// Every numeric option of every (leaf) subcommand: the subcommand's path and the
/// option.
fn numeric_options() -> Vec<(Vec<String>, Arg)> {
    fn walk(cmd: &clap::Command, path: &mut Vec<String>, out: &mut Vec<(Vec<String>, Arg)>) {
        if cmd.is_hide_set() {
            return;
        }
        if cmd.has_subcommands() {
            for sub in cmd.get_subcommands() {
                path.push(sub.get_name().to_string());
                walk(sub, path, out);
                path.pop();
            }
            return;
        }
        for arg in cmd.get_arguments().filter(|a| is_numeric(a)) {
            out.push((path.clone(), arg.clone()));
        }
    }
    let mut out = Vec::new();
    walk(&command(), &mut Vec::new(), &mut out);
    out
}

/// The supported range of a numeric option, found by its id in
/// [`poroslide::limits`]: a quantity's (`load`, `pe0`) or a whole number's
/// (`points`, `sweep_points`, `grid`).
pub enum OptionRange {
    /// A quantity: a number with a unit (a bare number is SI).
    Quantity(&'static poroslide::limits::Limit),
    /// A whole number.
    Count(&'static poroslide::limits::CountLimit),
}

impl OptionRange {
    /// The range of the option `arg`, if one is defined.
    pub fn of(arg: &Arg) -> Option<Self> {
        let id = arg.get_id().as_str();
        poroslide::limits::quantity_named(id)
            .map(OptionRange::Quantity)
            .or_else(|| poroslide::limits::count_named(id).map(OptionRange::Count))
    }

    /// The range's name in [`poroslide::limits`].
    fn name(&self) -> &'static str {
        match self {
            OptionRange::Quantity(l) => l.name,
            OptionRange::Count(l) => l.name,
        }
    }
}

/// One line per numeric option, tab-separated: the subcommand path, `--option`,
/// `ranged` (every option has a supported range: a test checks it; `number`
/// otherwise), the range's smallest non-zero and largest values, and `json` when
/// the subcommand can print its report as JSON (`-` otherwise). The extremes
/// harness of the integration tests reads it.
pub fn list() -> String {
    numeric_options()
        .into_iter()
        .filter_map(|(path, arg)| {
            let long = arg.get_long()?;
            let (ranged, min, max) = match OptionRange::of(&arg) {
                Some(OptionRange::Quantity(l)) => {
                    ("ranged", format!("{:e}", l.min), format!("{:e}", l.max))
                }
                Some(OptionRange::Count(l)) => ("ranged", l.min.to_string(), l.max.to_string()),
                None => ("number", "-".to_string(), "-".to_string()),
            };
            let json = if has_json(&path) { "json" } else { "-" };
            Some(format!(
                "{}\t--{long}\t{ranged}\t{min}\t{max}\t{json}\n",
                path.join(" ")
            ))
        })
        .collect()
}

/// Whether the subcommand at `path` has a `--json` option.
fn has_json(path: &[String]) -> bool {
    let root = command();
    let mut cmd = &root;
    for name in path {
        match cmd.find_subcommand(name) {
            Some(sub) => cmd = sub,
            None => return false,
        }
    }
    for arg in cmd.get_arguments() {
        if arg.get_long() == Some("json") {
            return true;
        }
    }
    false
}

/// The Markdown tables of every numeric option: option, the commands that take it,
/// unit and supported range (quantities), or range (whole numbers), from the
/// command tree and [`poroslide::limits`].
pub fn ranges_table() -> String {
    let mut commands: BTreeMap<String, (Vec<String>, OptionRange)> = BTreeMap::new();
    for (path, arg) in numeric_options() {
        let (Some(long), Some(range)) = (arg.get_long(), OptionRange::of(&arg)) else {
            continue;
        };
        // one row per option and range (`--initial-radius` may be zero where it
        // means first contact, and is positive where a contact must exist;
        // `--points` of a run and of a sweep)
        let entry = commands
            .entry(format!("--{long}\t{}", range.name()))
            .or_insert_with(|| (Vec::new(), range));
        let name = path.join(" ");
        if !entry.0.contains(&name) {
            entry.0.push(name);
        }
    }
    let listed = |names: &[String]| {
        names
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut quantities = String::new();
    let mut counts = String::new();
    for (key, (names, range)) in &commands {
        let option = key.split('\t').next().unwrap_or(key);
        match range {
            OptionRange::Quantity(limit) => {
                let unit = if limit.unit.is_empty() {
                    "1"
                } else {
                    limit.unit
                };
                quantities.push_str(&format!(
                    "| `{option}` | {} | {unit} | {} |\n",
                    listed(names),
                    limit.range_text()
                ));
            }
            OptionRange::Count(limit) => counts.push_str(&format!(
                "| `{option}` | {} | {} |\n",
                listed(names),
                limit.range_text()
            )),
        }
    }
    format!(
        "# Supported ranges of the options\n\n\
         Every numeric option has a supported range, defined once in the library \
         (`poroslide::limits`) and shared by the command line, the experiment and \
         campaign files' keys of the same names (`static_time` for `--static-time`, \
         `points`) and the Python package; a value outside it is refused with the \
         range in the message (exit status 2). Generated by `poroslide option-ranges` \
         from the code; a test fails when this file is stale.\n\n\
         ## Quantities\n\n\
         A number with a unit (a bare number is SI; unit 1: a pure number).\n\n\
         | option | commands | unit | range |\n|---|---|---|---|\n{quantities}\n\
         ## Whole numbers\n\n\
         | option | commands | range |\n|---|---|---|\n{counts}"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_dimensional_option_refuses_values_outside_its_range() {
        // clap checks a value as it reads it, before required options and conflicts
        let refused = |path: &[String], long: &str, value: String| {
            let mut argv = vec!["poroslide".to_string()];
            argv.extend(path.iter().cloned());
            argv.extend([format!("--{long}"), value]);
            matches!(
                command().try_get_matches_from(argv),
                Err(e) if e.kind() == clap::error::ErrorKind::ValueValidation
            )
        };
        for (path, arg) in numeric_options() {
            let long = arg.get_long().unwrap();
            let limit = match OptionRange::of(&arg) {
                Some(OptionRange::Quantity(limit)) => *limit,
                Some(OptionRange::Count(count)) => {
                    let name = format!("{path:?} --{long}");
                    assert!(!refused(&path, long, count.min.to_string()), "{name}");
                    assert!(!refused(&path, long, count.max.to_string()), "{name}");
                    if count.max < u64::MAX {
                        assert!(refused(&path, long, (count.max + 1).to_string()), "{name}");
                    }
                    assert!(refused(&path, long, "-1".to_string()), "{name}");
                    continue;
                }
                None => panic!("{path:?} --{long} has no supported range in poroslide::limits"),
            };
            let name = format!("{path:?} --{long}");
            assert!(!refused(&path, long, limit.max.to_string()), "{name}");
            assert!(!refused(&path, long, limit.min.to_string()), "{name}");
            assert!(
                refused(&path, long, (limit.max * 10.0).to_string()),
                "{name}"
            );
            assert!(refused(&path, long, "-1e300".to_string()), "{name}");
        }
    }

    #[test]
    fn every_numeric_option_takes_values_with_a_hyphen() {
        fn walk(cmd: &clap::Command, path: &str, missing: &mut Vec<String>) {
            for arg in cmd.get_arguments() {
                if is_numeric(arg) && !arg.is_allow_hyphen_values_set() {
                    missing.push(format!("{path} --{}", arg.get_long().unwrap_or("?")));
                }
            }
            for sub in cmd.get_subcommands() {
                walk(sub, &format!("{path} {}", sub.get_name()), missing);
            }
        }
        let mut missing = Vec::new();
        walk(&command(), "poroslide", &mut missing);
        assert!(
            missing.is_empty(),
            "without allow_hyphen_values: {missing:?}"
        );
    }

    #[test]
    fn the_table_lists_the_load_with_its_commands() {
        let table = ranges_table();
        let load = table.lines().find(|l| l.starts_with("| `--load`")).unwrap();
        assert!(
            load.contains("`slide`") && load.contains("`fit indentation`"),
            "{load}"
        );
        assert!(load.contains("1e-6 to 1e3 N"), "{load}");
    }
}
