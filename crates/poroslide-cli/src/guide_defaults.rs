//! The user guide (docs/guide/*.md) quotes option defaults in its prose and in the
//! campaign file's commented keys: these tests read them back and compare each with
//! the default of the binary's own definition (clap introspection), so a default
//! changed in the code cannot leave the guide behind.

use std::path::Path;

use clap::{Arg, Command};

/// The subcommand a guide heading names (`` ## `poroslide images measure STACK` ``):
/// the longest run of words after `poroslide` that are subcommand names.
fn heading_command(root: &Command, heading: &str) -> Option<Command> {
    let start = heading.find("`poroslide ")? + "`poroslide ".len();
    let text = &heading[start..];
    let text = &text[..text.find('`').unwrap_or(text.len())];
    let mut command = root.clone();
    let mut named = false;
    for word in text.split_whitespace() {
        match command.find_subcommand(word) {
            Some(sub) => {
                command = sub.clone();
                named = true;
            }
            None => break,
        }
    }
    named.then_some(command)
}

/// The default of `--long`, where it is one number or quantity (`550nm`, `0.4`); a
/// named choice (`--model free`) is quoted as an example, not as the default.
fn default_of(command: &Command, long: &str) -> Option<String> {
    let arg: &Arg = command
        .get_arguments()
        .find(|a| a.get_long() == Some(long))?;
    let values = arg.get_default_values();
    let value = values.first()?.to_string_lossy().into_owned();
    let numeric = value.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '.');
    (values.len() == 1 && numeric).then_some(value)
}

/// A value that stands for the user's own (`FILE`, `DEG`, `x,y`, `model|threshold`).
fn is_placeholder(value: &str) -> bool {
    value
        .chars()
        .any(|c| c.is_ascii_uppercase() || c == '|' || c == '<')
        || value.contains("x,y")
}

/// Every `--option value` pair of the inline code spans of `line`.
fn quoted_options(line: &str) -> Vec<(String, String)> {
    let mut pairs = Vec::new();
    for (i, span) in line.split('`').enumerate() {
        if i % 2 == 0 || !span.starts_with("--") {
            continue;
        }
        for part in span.split(" --") {
            let mut words = part.trim_start_matches("--").split_whitespace();
            if let (Some(option), Some(value), None) = (words.next(), words.next(), words.next()) {
                pairs.push((option.to_string(), value.to_string()));
            }
        }
    }
    pairs
}

/// For each line of `page`, whether its paragraph (lines between blank ones) says
/// that it quotes defaults: elsewhere `--points 100000` is an example, not a default.
fn paragraphs_naming_defaults(page: &str) -> Vec<bool> {
    let lines: Vec<&str> = page.lines().collect();
    let mut marks = vec![false; lines.len()];
    let mut start = 0;
    for end in 0..=lines.len() {
        if end == lines.len() || lines[end].trim().is_empty() {
            let says = lines[start..end]
                .iter()
                .any(|l| l.to_lowercase().contains("default"));
            marks[start..end].fill(says);
            start = end + 1;
        }
    }
    marks
}

/// The mismatches of one guide page: `(line, option, quoted, default)`.
fn mismatches(root: &Command, page: &str) -> Vec<(usize, String, String, String)> {
    let mut found = Vec::new();
    let mut section: Option<Command> = None;
    let mut fenced = false;
    let (mut stack_keys, mut optics_keys) = (false, false);
    let measure = root
        .find_subcommand("images")
        .and_then(|c| c.find_subcommand("measure"))
        .expect("the images measure subcommand");
    let quotes_defaults = paragraphs_naming_defaults(page);
    for (number, line) in page.lines().enumerate() {
        if line.starts_with("```") {
            fenced = !fenced;
            (stack_keys, optics_keys) = (false, false);
            continue;
        }
        if fenced {
            // a campaign file's `[run.stack]` keys are the options of `images measure`:
            // the commented `[run.stack.optics]` keys quote their defaults, another key
            // may say `(default X)` in its comment
            let key_line = line.trim_start_matches('#').trim();
            if key_line.starts_with('[') {
                stack_keys = key_line.starts_with("[run.stack");
                optics_keys = key_line.starts_with("[run.stack.optics]");
            } else if let (true, Some((key, rest))) = (stack_keys, key_line.split_once('=')) {
                let option = key.trim().replace('_', "-");
                let (value, comment) = rest.split_once('#').unwrap_or((rest, ""));
                let quoted = if optics_keys {
                    Some(value.trim().trim_matches('"').to_string())
                } else {
                    comment
                        .split_once("(default ")
                        .and_then(|(_, d)| d.split_once(')'))
                        .map(|(d, _)| d.trim().to_string())
                };
                if let Some(quoted) = quoted {
                    match default_of(measure, &option) {
                        Some(d) if d == quoted => {}
                        d => found.push((number + 1, option, quoted, d.unwrap_or_default())),
                    }
                }
            }
            continue;
        }
        if line.starts_with('#') {
            section = heading_command(root, line);
            continue;
        }
        let Some(command) = section.as_ref().filter(|_| quotes_defaults[number]) else {
            continue;
        };
        for (option, value) in quoted_options(line) {
            if is_placeholder(&value) {
                continue;
            }
            if let Some(default) = default_of(command, &option) {
                if default != value {
                    found.push((number + 1, option, value, default));
                }
            }
        }
    }
    found
}

#[test]
fn the_guide_quotes_the_binarys_defaults() {
    let root = crate::options::command();
    let guide = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/guide");
    let mut checked = 0;
    let mut wrong = Vec::new();
    for entry in std::fs::read_dir(&guide).expect("docs/guide") {
        let path = entry.expect("a guide page").path();
        if path.extension().is_some_and(|e| e == "md") {
            let page = std::fs::read_to_string(&path).expect("a readable page");
            checked += 1;
            for (line, option, quoted, default) in mismatches(&root, &page) {
                wrong.push(format!(
                    "{}:{line}: --{option} quoted as {quoted:?}, the binary's default is {default:?}",
                    path.display()
                ));
            }
        }
    }
    assert!(checked >= 4, "only {checked} guide pages read");
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn a_changed_default_is_caught() {
    let root = crate::options::command();
    let page = "## `poroslide images measure STACK`\n\nan example: `--level 0.7`\n\nthe defaults: optics `--wavelength 560nm`, `--level 0.5`, `--roi x,y,w,h`\n\n```toml\n[run.stack]\nstart_time = \"1s\" # (default 1s)\n# [run.stack.optics]\n# n_gel = 1.40\n```\n";
    let found = mismatches(&root, page);
    let options: Vec<_> = found.iter().map(|m| m.1.as_str()).collect();
    assert_eq!(options, ["wavelength", "start-time", "n-gel"], "{found:?}");
}
