//! Every numeric option at its extremes: each numeric option of each subcommand
//! (the list comes from the binary's own command tree, `poroslide option-ranges
//! --list`) alone, the other options at their defaults plus the inputs the
//! subcommand needs, at 0, -1, 1e-320, 1e-300, 1e300, 1e308, inf, -inf, NaN and a
//! value with a unit of the wrong kind; and the same for every numeric key of the
//! experiment and campaign files (found in templates as `key = value` lines).
//!
//! The contract: exit 0 with finite output (no `nan`, `inf` or `null` in what is
//! printed), or exit 2 with one line that names the option or key. Never a panic,
//! a signal, more than 10 s of CPU time or more than 1 GB of address space (the
//! child runs under `prlimit`), and never a hang (killed after 120 s of wall time).
//!
//! `extremes_of_cheap_commands` runs a subset in the normal test suite; the whole
//! grid is `extremes_of_every_option` (ignored by default, run by `.ci/run`).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use crate::common::workspace_root;

const EXTREMES: [&str; 10] = [
    "0", "-1", "1e-320", "1e-300", "1e300", "1e308", "inf", "-inf", "NaN", "1 kg",
];

/// A whole number for `points` far beyond any use, and one beyond 64 bits.
const HUGE_COUNTS: [&str; 3] = ["10000000", "100000000000", "18446744073709551615"];

fn binary() -> &'static str {
    env!("CARGO_BIN_EXE_poroslide")
}

/// One run of the binary: its arguments and the names one of which its error
/// must contain.
struct Case {
    args: Vec<String>,
    names: Vec<String>,
}

/// Data and files the subcommands need, written once into `dir`.
struct Fixtures {
    dir: PathBuf,
}

impl Fixtures {
    fn new(name: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("poroslide-extremes-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let campaign = workspace_root().join("examples/campaign");
        for file in ["indent_200mN.csv", "slide_200mN_45um_s.csv"] {
            std::fs::copy(campaign.join(file), dir.join(file)).unwrap();
        }
        let fixtures = Fixtures { dir };
        let transient = fixtures.path("transient.csv");
        let stack = fixtures.path("stack.tif");
        for args in [
            vec!["synth", "transient", "--out", &transient],
            vec![
                "images",
                "synth",
                "--frames",
                "3",
                "--frame-size",
                "64",
                "--out",
                &stack,
            ],
        ] {
            let status = Command::new(binary()).args(&args).output().unwrap().status;
            assert!(status.success(), "{args:?}");
        }
        fixtures
    }

    fn path(&self, file: &str) -> String {
        self.dir.join(file).display().to_string()
    }

    /// The inputs `subcommand` needs besides the option under test (positional
    /// files, required options, and settings that keep a default sweep short).
    fn base(&self, subcommand: &str) -> Vec<String> {
        let owned = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        match subcommand {
            "run" => vec![workspace_root()
                .join("examples/hold-then-slide.toml")
                .display()
                .to_string()],
            "steady" | "field" => owned(&["--pe0", "6"]),
            "compare-models" | "stiction-map" => owned(&["--pe0", "2:6", "--points", "3"]),
            "fit indentation" => vec![
                self.path("indent_200mN.csv"),
                "--load".into(),
                "200mN".into(),
            ],
            "fit sliding" => {
                let mut v = vec![self.path("slide_200mN_45um_s.csv")];
                v.extend(owned(&[
                    "--load",
                    "200mN",
                    "--velocity",
                    "45um/s",
                    "--static-time",
                    "3s",
                ]));
                v
            }
            "fit transient" | "fit power-law" => vec![self.path("transient.csv")],
            "fit campaign" => vec![workspace_root()
                .join("examples/campaign/campaign.toml")
                .display()
                .to_string()],
            "images measure" => {
                vec![
                    self.path("stack.tif"),
                    "--pixel-size".into(),
                    "0.95um".into(),
                    "--frame-interval".into(),
                    "1s".into(),
                ]
            }
            "images synth" => {
                let mut v = owned(&["--frames", "3", "--frame-size", "64", "--out"]);
                v.push(self.path("synth.tif"));
                v
            }
            "figures" => vec!["--quick".into(), "--out".into(), self.path("figures")],
            _ => Vec::new(),
        }
    }
}

/// The options an option needs with it (clap's `requires`), at ordinary values.
fn companions(subcommand: &str, option: &str) -> Vec<&'static str> {
    match (subcommand, option) {
        (_, "--shear-modulus") => vec!["--poisson-ratio", "0.3"],
        (_, "--poisson-ratio") => vec!["--shear-modulus", "10MPa"],
        (_, "--permeability") => vec!["--viscosity", "1mPa.s"],
        (_, "--viscosity") => vec!["--permeability", "1e-20"],
        ("field", "--abar-dot") => vec!["--abar", "0.9", "--zeta", "0.95"],
        ("field", "--zeta") => vec!["--abar", "0.9", "--abar-dot", "0"],
        ("fit transient", "--tau") => vec!["--a0", "128um"],
        ("fit transient", "--a0") => vec!["--tau", "7s"],
        ("images synth", "--static-time" | "--initial-radius") => vec!["--velocity", "10um/s"],
        _ => Vec::new(),
    }
}

/// `args` without the option `option` and its value (the option under test
/// replaces the base's; `--velocity` replaces a base `--pe0`).
fn without(mut args: Vec<String>, option: &str) -> Vec<String> {
    let replaced: &[&str] = match option {
        "--velocity" => &["--velocity", "--pe0"],
        "--frame-times" => &["--frame-interval"],
        _ => &[],
    };
    for name in std::iter::once(option).chain(replaced.iter().copied()) {
        if let Some(i) = args.iter().position(|a| a == name) {
            args.drain(i..(i + 2).min(args.len()));
        }
    }
    args
}

/// A numeric option of the command tree, as `poroslide option-ranges --list`
/// prints it.
struct NumericOption {
    /// The subcommand's path (`fit sliding`).
    subcommand: String,
    /// `--option`.
    option: String,
    /// The smallest non-zero and the largest value of its supported range.
    range: Option<(String, String)>,
    /// Whether the subcommand can print JSON.
    json: bool,
}

/// The numeric options of the command tree.
fn numeric_options() -> Vec<NumericOption> {
    let out = Command::new(binary())
        .args(["option-ranges", "--list"])
        .output()
        .unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let cells: Vec<&str> = l.split('\t').collect();
            assert_eq!(cells.len(), 6, "{l}");
            NumericOption {
                subcommand: cells[0].to_string(),
                option: cells[1].to_string(),
                range: (cells[2] == "ranged").then(|| (cells[3].to_string(), cells[4].to_string())),
                json: cells[5] == "json",
            }
        })
        .collect()
}

/// Every numeric option of the subcommands `keep` accepts at both ends of its
/// supported range, printing JSON where the subcommand can (the contract of JSON:
/// no `null` outside [`OPTIONAL_KEYS`]). A fit of the fixtures' data at the end of
/// a range (a load of 1 µN, a 1 nm film) may fail as the fit of inconsistent data
/// does: its one line then names the option or the point the fit reached
/// ([`FIT_STATES`]).
fn boundary_cases(fixtures: &Fixtures, keep: impl Fn(&str) -> bool) -> Vec<Case> {
    let mut cases = Vec::new();
    for o in numeric_options().iter().filter(|o| keep(&o.subcommand)) {
        let (min, max) = o.range.clone().expect("every numeric option has a range");
        for value in [min, max] {
            let mut case = one_case(fixtures, &o.subcommand, &o.option, &value);
            if o.json {
                case.args.push("--json".to_string());
            }
            cases.push(case);
        }
    }
    cases
}

/// How a fit's error names the point it reached: the film parameters of a model
/// fit (`at E = …, kappa = …`), the last state of a closed-form fit.
const FIT_STATES: [&str; 2] = [" at E = ", "last state: "];

/// Every numeric option of the subcommands `keep` accepts at the `values`.
fn option_cases(fixtures: &Fixtures, keep: impl Fn(&str) -> bool, values: &[&str]) -> Vec<Case> {
    let options = numeric_options();
    assert!(options.len() > 50, "{}", options.len());
    let mut cases = Vec::new();
    for o in options.iter().filter(|o| keep(&o.subcommand)) {
        for value in values {
            cases.push(one_case(fixtures, &o.subcommand, &o.option, value));
        }
    }
    cases
}

/// `poroslide SUBCOMMAND … OPTION VALUE` with the inputs the subcommand needs.
fn one_case(fixtures: &Fixtures, subcommand: &str, option: &str, value: &str) -> Case {
    let base = without(fixtures.base(subcommand), option);
    let mut args: Vec<String> = subcommand.split(' ').map(str::to_string).collect();
    args.extend(base);
    let extra = companions(subcommand, option);
    args.extend(extra.iter().map(|s| s.to_string()));
    // as a user types it: a negative value is a separate argument
    args.extend([option.to_string(), value.to_string()]);
    // the option, or its name as the files and the library spell it
    let mut names = vec![option.to_string(), option[2..].replace('-', "_")];
    if subcommand.starts_with("fit ") {
        names.extend(FIT_STATES.iter().map(|s| s.to_string()));
    }
    // a companion's error may be the one reported (e.g. the pair is refused)
    names.extend(
        extra
            .iter()
            .filter(|s| s.starts_with("--"))
            .map(|s| s.to_string()),
    );
    Case { args, names }
}

/// A template file's numeric keys: the `key = value` lines whose value is a number
/// or a quoted quantity.
fn numeric_lines(template: &str) -> Vec<(usize, String, bool)> {
    template
        .lines()
        .enumerate()
        .filter_map(|(i, line)| {
            let (key, value) = line.split_once('=')?;
            let value = value.split('#').next().unwrap().trim();
            let quoted = value.starts_with('"');
            let body = value.trim_matches('"');
            let numeric = body
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_digit() || c == '-' || c == '.');
            numeric.then(|| (i, key.trim().to_string(), quoted))
        })
        .collect()
}

/// Every numeric key of `template` (a file written as `file_name` into the
/// fixtures' directory) at the `values`, for `poroslide <command> FILE`.
fn file_cases(
    fixtures: &Fixtures,
    command: &[&str],
    file_name: &str,
    template: &str,
    values: &[&str],
) -> Vec<Case> {
    let mut cases = Vec::new();
    let lines: Vec<&str> = template.lines().collect();
    for (index, (line, key, quoted)) in numeric_lines(template).into_iter().enumerate() {
        let mut values: Vec<String> = values.iter().map(|v| v.to_string()).collect();
        if key == "points" {
            values.extend(HUGE_COUNTS.iter().map(|v| v.to_string()));
        }
        for (j, value) in values.iter().enumerate() {
            let value = if quoted || value.contains(' ') {
                format!("\"{value}\"")
            } else {
                value.to_lowercase()
            };
            let mut text: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            text[line] = format!("{key} = {value}");
            let path = fixtures.path(&format!("{index}-{j}-{file_name}"));
            std::fs::write(&path, text.join("\n") + "\n").unwrap();
            let mut args: Vec<String> = command.iter().map(|s| s.to_string()).collect();
            args.push(path);
            cases.push(Case {
                args,
                names: vec![key.clone()],
            });
        }
    }
    cases
}

/// The experiment templates: every numeric key once (the two ways of giving the
/// film in two files).
const EXPERIMENTS: [&str; 2] = [
    "points = 21\ninitial_radius = \"0um\"\ninterfacial_stress = \"20kPa\"\n\
     interfacial_log_slope = \"5kPa\"\ninterfacial_reference_velocity = \"1um/s\"\n\
     friction_prefactor = 1.0\n[film]\nthickness = \"1.5um\"\nmodulus = \"27MPa\"\n\
     mobility = \"9.2e-18\"\n[probe]\nradius = \"25.9mm\"\nload = \"200mN\"\n\
     [[segment]]\nkind = \"hold\"\nduration = \"5s\"\n[[segment]]\nkind = \"slide\"\n\
     duration = \"10s\"\nvelocity = \"10um/s\"\nload = \"300mN\"\n[[segment]]\n\
     kind = \"load\"\nload = \"100mN\"\n",
    "model = \"approx\"\nsteady_radius = \"128um\"\npoints = 11\n[film]\n\
     shear_modulus = \"10MPa\"\npoisson_ratio = 0.3\npermeability = \"0.01nm^2\"\n\
     viscosity = \"1mPa.s\"\n[[run]]\nname = \"a\"\ninitial_radius = \"50um\"\n\
     [[run.segment]]\nkind = \"slide\"\nduration = \"5s\"\nvelocity = \"10um/s\"\n",
];

/// The campaign template: every numeric key once (the data files are the
/// fixtures').
const CAMPAIGN: &str = "thickness = \"1.5um\"\nradius = \"25.9mm\"\n\
     start_modulus = \"27MPa\"\nstart_mobility = \"9e-18\"\nedge_band = 0.01\n\
     [[run]]\nfile = \"indent_200mN.csv\"\nkind = \"indentation\"\nload = \"200mN\"\n\
     [[run]]\nfile = \"slide_200mN_45um_s.csv\"\nkind = \"sliding\"\nload = \"200mN\"\n\
     velocity = \"45um/s\"\nstatic_time = \"3s\"\n";

/// Whether `text` prints a non-finite number or a JSON `null`.
fn non_finite(text: &str) -> Option<String> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || "+-._".contains(c)))
        .map(|t| t.to_ascii_lowercase())
        .find(|t| {
            let t = t.trim_start_matches(['+', '-']);
            matches!(t, "nan" | "inf" | "infinity" | "null")
        })
}

/// The places in the JSON reports whose value may be `null` (as the end of the
/// key path, arrays skipped): the `Option` fields of the report types, each "not
/// computed" or "not given" by its doc comment. A number that overflowed would be
/// written as `null` by serde_json too, so a `null` anywhere else breaks the
/// contract.
const OPTIONAL_KEYS: &[&str] = &[
    // a protocol segment at the current load
    "segments.load_n",
    // reduced reports (no film): no setup, no scales
    "context.setup",
    "context.scales",
    // the inputs a command was not given
    "context.inputs.a0_m",
    "context.inputs.tau_s",
    "context.inputs.initial_radius_m",
    "context.inputs.start_modulus_pa",
    "context.inputs.start_mobility_m4_per_n_s",
    "context.inputs.steady_force_n",
    "context.inputs.steady_from_s",
    "context.inputs.steady_radius_m",
    // the free line's dense check, for other models
    "dense_margin",
    // a stiction point without a static time, or whose steady radius is above a0
    // (no critical time: no peak)
    "points.static_time_s",
    "points.initial_abar",
    "points.peak",
    "points.peak_over_steady",
    "points.peak_over_steady_model",
    "points.critical_static_time_bar",
    "points.critical_static_time_s",
    // compare-models: a Pe0 where the free line has no answer
    "free_abar",
    "free_area_ratio",
    "free_detachment_angle_deg",
    "free_friction_ratio",
    "free_rear_over_front",
    "free_rear_radius_bar",
    // images measure: an interval not given, no region of interest, a frame that
    // cannot be measured (its row keeps empty values)
    "config.frame_interval_s",
    "config.roi",
    "measurements.a_m",
    "measurements.a_stderr_m",
    "measurements.area_m2",
    "measurements.center_x_px",
    "measurements.center_y_px",
    "measurements.fringe_contrast",
    "measurements.rear_radius_m",
    "measurements.rear_radius_stderr_m",
    "measurements.residual",
    "measurements.sliding_direction_deg",
    "measurements.zeta",
    "measurements.zeta_stderr",
];

/// A JSON report: valid JSON whose only `null`s are at [`OPTIONAL_KEYS`].
fn json_contract(stdout: &str) -> Result<(), String> {
    fn walk(value: &serde_json::Value, path: &mut Vec<String>, nulls: &mut Vec<String>) {
        match value {
            serde_json::Value::Null => nulls.push(path.join(".")),
            serde_json::Value::Array(items) => {
                for item in items {
                    walk(item, path, nulls);
                }
            }
            serde_json::Value::Object(map) => {
                for (k, v) in map {
                    path.push(k.clone());
                    walk(v, path, nulls);
                    path.pop();
                }
            }
            _ => {}
        }
    }
    let value: serde_json::Value =
        serde_json::from_str(stdout).map_err(|e| format!("exit 0 but prints no JSON: {e}"))?;
    let mut nulls = Vec::new();
    walk(&value, &mut Vec::new(), &mut nulls);
    nulls.retain(|p| {
        !OPTIONAL_KEYS
            .iter()
            .any(|k| p == k || p.ends_with(&format!(".{k}")))
    });
    nulls.dedup();
    if nulls.is_empty() {
        Ok(())
    } else {
        Err(format!("JSON has null at {}", nulls.join(", ")))
    }
}

/// Run one case; `Err` says how it broke the contract.
fn check(case: &Case) -> Result<(), String> {
    let child = Command::new("prlimit")
        .args(["--as=1073741824", "--cpu=10", "--"])
        .arg(binary())
        .args(&case.args)
        .current_dir(workspace_root())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot run prlimit: {e}"))?;
    let pid = child.id();
    let (send, receive) = mpsc::channel();
    std::thread::spawn(move || send.send(child.wait_with_output()));
    let out = match receive.recv_timeout(Duration::from_secs(120)) {
        Ok(out) => out.map_err(|e| e.to_string())?,
        Err(_) => {
            let _ = Command::new("kill").args(["-9", &pid.to_string()]).status();
            return Err("hangs: killed after 120 s".to_string());
        }
    };
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    match out.status.code() {
        Some(0) if case.args.iter().any(|a| a == "--json") => json_contract(&stdout),
        Some(0) => match non_finite(&stdout) {
            Some(token) => Err(format!("exit 0 but prints '{token}'")),
            None => Ok(()),
        },
        Some(2) => {
            let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
            if lines.len() != 1 {
                return Err(format!("exit 2 with {} lines: {stderr}", lines.len()));
            }
            if !case.names.iter().any(|n| lines[0].contains(n.as_str())) {
                return Err(format!(
                    "error does not name {:?}: {}",
                    case.names, lines[0]
                ));
            }
            Ok(())
        }
        code => {
            use std::os::unix::process::ExitStatusExt;
            let tail: String = stderr.lines().rev().take(3).collect::<Vec<_>>().join(" | ");
            Err(format!(
                "exit {code:?} (signal {:?}; SIGXCPU = 24: over 10 s of CPU): {tail}",
                out.status.signal()
            ))
        }
    }
}

/// Run the cases on a few threads; panic listing every broken case.
fn run_all(cases: Vec<Case>) {
    let next = AtomicUsize::new(0);
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..4 {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(case) = cases.get(i) else { break };
                if let Err(e) = check(case) {
                    failures
                        .lock()
                        .unwrap()
                        .push(format!("poroslide {}: {e}", case.args.join(" ")));
                }
            });
        }
    });
    let failures = failures.into_inner().unwrap();
    assert!(
        failures.is_empty(),
        "{} of {} cases break the contract:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

fn cleanup(dir: &Path) {
    let _ = std::fs::remove_dir_all(dir);
}

/// The subset of the normal suite: the cheap commands' options and the experiment
/// file's keys, at the values that broke them, and the closed-form fits' options at
/// both ends of their ranges.
#[test]
fn extremes_of_cheap_commands() {
    let fixtures = Fixtures::new("cheap");
    let values = ["-1", "1e-300", "1e300", "NaN", "1 kg"];
    let mut cases = option_cases(
        &fixtures,
        |s| {
            matches!(
                s,
                "describe" | "indent" | "synth indentation" | "synth transient"
            )
        },
        &values,
    );
    cases.extend(file_cases(
        &fixtures,
        &["run"],
        "experiment.toml",
        EXPERIMENTS[0],
        &["1e300", "-1"],
    ));
    cases.extend(boundary_cases(&fixtures, |s| {
        matches!(
            s,
            "describe"
                | "indent"
                | "synth indentation"
                | "fit indentation"
                | "fit transient"
                | "fit power-law"
        )
    }));
    run_all(cases);
    cleanup(&fixtures.dir);
}

/// The whole grid: every numeric option of every subcommand and every numeric key
/// of the experiment and campaign files at every extreme (`.ci/run` runs it).
#[test]
#[ignore = "the whole grid takes minutes: run by .ci/run"]
fn extremes_of_every_option() {
    let fixtures = Fixtures::new("all");
    let mut cases = option_cases(&fixtures, |_| true, &EXTREMES);
    cases.extend(boundary_cases(&fixtures, |_| true));
    for (i, template) in EXPERIMENTS.iter().enumerate() {
        cases.extend(file_cases(
            &fixtures,
            &["run"],
            &format!("experiment{i}.toml"),
            template,
            &EXTREMES,
        ));
    }
    cases.extend(file_cases(
        &fixtures,
        &["fit", "campaign"],
        "campaign.toml",
        CAMPAIGN,
        &EXTREMES,
    ));
    run_all(cases);
    cleanup(&fixtures.dir);
}

/// docs/option-ranges.md is the output of `poroslide option-ranges`: the table of
/// every dimensional option's range is the code's.
#[test]
fn option_ranges_page_is_current() {
    let out = Command::new(binary())
        .arg("option-ranges")
        .output()
        .unwrap();
    assert!(out.status.success());
    let page = workspace_root().join("docs/option-ranges.md");
    let written = std::fs::read_to_string(&page).unwrap_or_default();
    assert!(
        written == String::from_utf8(out.stdout).unwrap(),
        "{} is stale: regenerate it with `poroslide option-ranges > docs/option-ranges.md`",
        page.display()
    );
}
