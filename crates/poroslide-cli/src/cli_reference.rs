//! `poroslide cli-reference` (hidden): the command-line reference as Markdown, read
//! from the clap definition itself (`clap::Command` introspection), so the documentation
//! site's CLI page lists every subcommand and option with its help text, default and
//! accepted values, and can never drift from the binary.

use std::fmt::Write as _;

use clap::{Arg, Command};

/// The Markdown reference of `root` and of every visible subcommand under it, depth first.
pub fn markdown(root: &Command) -> String {
    let mut out = String::new();
    let name = root.get_name().to_string();
    let _ = writeln!(out, "# Command-line reference\n");
    let _ = writeln!(
        out,
        "Generated from the command-line definition of `{name}` {} (`{name} cli-reference`); \
         `{name} <command> --help` prints the same texts.\n",
        root.get_version().unwrap_or("")
    );
    let mut stack = vec![(name, root.clone())];
    // depth first, in the order the binary lists its subcommands
    while let Some((path, command)) = stack.pop() {
        section(&mut out, &path, &command);
        let children: Vec<_> = visible_subcommands(&command)
            .map(|c| (format!("{path} {}", c.get_name()), c.clone()))
            .collect();
        stack.extend(children.into_iter().rev());
    }
    out
}

/// The subcommands a user sees in `--help`: neither hidden ones nor clap's `help`.
fn visible_subcommands(command: &Command) -> impl Iterator<Item = &Command> {
    command
        .get_subcommands()
        .filter(|c| !c.is_hide_set() && c.get_name() != "help")
}

fn section(out: &mut String, path: &str, command: &Command) {
    let depth = path.matches(' ').count();
    let hashes = "#".repeat((depth + 2).min(6));
    let _ = writeln!(out, "{hashes} `{path}`\n");
    let about = command
        .get_long_about()
        .or_else(|| command.get_about())
        .map(|s| s.to_string());
    if let Some(about) = about {
        let _ = writeln!(out, "{}\n", escape(&about));
    }
    let mut usage = command.clone().bin_name(path);
    let _ = writeln!(
        out,
        "```text\n{}\n```\n",
        usage
            .render_usage()
            .to_string()
            .trim_start_matches("Usage: ")
    );
    let subcommands: Vec<_> = visible_subcommands(command).collect();
    if !subcommands.is_empty() {
        let _ = writeln!(out, "| subcommand | what it does |\n|---|---|");
        for sub in subcommands {
            let about = sub.get_about().map(|s| s.to_string()).unwrap_or_default();
            let _ = writeln!(out, "| `{path} {}` | {} |", sub.get_name(), cell(&about));
        }
        out.push('\n');
    }
    let arguments: Vec<&Arg> = command
        .get_arguments()
        .filter(|a| !a.is_hide_set() && !matches!(a.get_id().as_str(), "help" | "version"))
        .collect();
    if !arguments.is_empty() {
        let _ = writeln!(
            out,
            "| argument | meaning | default | values |\n|---|---|---|---|"
        );
        for arg in arguments {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} |",
                flag(arg),
                cell(&help(arg)),
                defaults(arg),
                possible_values(arg)
            );
        }
        out.push('\n');
    }
}

/// `--load <LOAD>`, `-o, --out <FILE>` or `<FILE>` for a positional argument.
fn flag(arg: &Arg) -> String {
    let value = arg
        .get_value_names()
        .map(|names| {
            names
                .iter()
                .map(|n| format!("<{n}>"))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .unwrap_or_else(|| format!("<{}>", arg.get_id().as_str().to_uppercase()));
    let takes_value = arg.get_action().takes_values();
    let mut names = Vec::new();
    if let Some(short) = arg.get_short() {
        names.push(format!("-{short}"));
    }
    if let Some(long) = arg.get_long() {
        names.push(format!("--{long}"));
    }
    let text = if names.is_empty() {
        value
    } else if takes_value {
        format!("{} {value}", names.join(", "))
    } else {
        names.join(", ")
    };
    let required = if arg.is_required_set() {
        " (required)"
    } else {
        ""
    };
    format!("`{}`{required}", text.replace('|', "\\|"))
}

fn help(arg: &Arg) -> String {
    arg.get_long_help()
        .or_else(|| arg.get_help())
        .map(|s| s.to_string())
        .unwrap_or_default()
}

fn defaults(arg: &Arg) -> String {
    let values: Vec<_> = arg
        .get_default_values()
        .iter()
        .map(|v| v.to_string_lossy().into_owned())
        .collect();
    if values.is_empty() || !arg.get_action().takes_values() {
        String::new()
    } else {
        format!("`{}`", values.join(" ").replace('|', "\\|"))
    }
}

fn possible_values(arg: &Arg) -> String {
    if !arg.get_action().takes_values() {
        return String::new();
    }
    arg.get_possible_values()
        .iter()
        .filter(|v| !v.is_hide_set())
        .map(|v| format!("`{}`", v.get_name().replace('|', "\\|")))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A table cell: one line, Markdown and MyST punctuation escaped.
fn cell(text: &str) -> String {
    escape(&text.split_whitespace().collect::<Vec<_>>().join(" "))
}

/// Backslash-escapes the ASCII punctuation that Markdown (and MyST's `$` math and
/// `{role}` syntax) would otherwise read as markup: help texts are plain text.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if matches!(
            c,
            '\\' | '`' | '*' | '_' | '{' | '}' | '[' | ']' | '<' | '>' | '|' | '$' | '#'
        ) {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    fn walk<'a>(path: String, command: &'a Command, found: &mut Vec<(String, &'a Command)>) {
        for sub in visible_subcommands(command) {
            walk(format!("{path} {}", sub.get_name()), sub, found);
        }
        found.push((path, command));
    }

    #[test]
    fn every_visible_subcommand_and_option_is_listed() {
        let root = crate::cli::Cli::command();
        let text = markdown(&root);
        let mut commands = Vec::new();
        walk("poroslide".to_string(), &root, &mut commands);
        assert!(
            commands.len() > 20,
            "only {} commands found",
            commands.len()
        );
        for (path, command) in commands {
            assert!(
                text.contains(&format!("`{path}`\n")),
                "no section for {path}"
            );
            for arg in command.get_arguments().filter(|a| !a.is_hide_set()) {
                if let Some(long) = arg.get_long().filter(|l| *l != "help" && *l != "version") {
                    assert!(
                        text.contains(&format!("`--{long}")),
                        "{path}: --{long} missing"
                    );
                }
            }
        }
    }

    #[test]
    fn hidden_subcommands_are_left_out() {
        let text = markdown(&crate::cli::Cli::command());
        assert!(!text.contains("## `poroslide cli-reference`"));
        assert!(!text.contains("## `poroslide help`"));
    }

    #[test]
    fn help_text_is_escaped_for_markdown() {
        assert_eq!(cell("a  <run>\n|x| $y$"), r"a \<run\> \|x\| \$y\$");
    }
}
