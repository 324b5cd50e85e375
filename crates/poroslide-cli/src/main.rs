//! `poroslide`: the command-line face of the poroslide library. Argument parsing,
//! file I/O and formatting only; the physics lives in the library crate.

// The doc comments of the clap structs are the `--help` texts (units in brackets,
// `<run>` placeholders), not rustdoc markup.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

mod args;
mod cli;
mod cli_reference;
mod command_plots;
mod commands;
mod csv_bool;
#[cfg(test)]
mod guide_defaults;
mod options;
mod output;

mod schema;

// shared with the Python bindings (crates/poroslide-figures)
use poroslide_figures::{compare_figure, figures, plot};

use std::process::ExitCode;

use clap::FromArgMatches;

use cli::{Cli, Command};

/// Keeps glibc's malloc from handing freed blocks back to the kernel: a streamed image
/// stack frees and allocates a frame's megabyte buffers every frame, and with glibc's
/// defaults each of them is unmapped (or trimmed from the heap's top) and faulted in
/// again, ≈ 40 000 page faults and a quarter of the CPU time of a 100-frame stack.
/// Blocks below 32 MiB come from the heap, and up to 128 MiB of free heap is kept.
/// Other allocators (other targets) keep freed memory on their own.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn keep_freed_memory() {
    // SAFETY: `mallopt` only sets the allocator's parameters; it is called first in
    // `main`, before any other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 128 << 20);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn keep_freed_memory() {}

fn main() -> ExitCode {
    keep_freed_memory();
    let mut command = options::command();
    let parsed = command
        .try_get_matches_from_mut(std::env::args_os())
        .and_then(|m| Cli::from_arg_matches(&m));
    // The command tree (every subcommand's options, ~400 of them) is left to the
    // end of the process, one command later, instead of being freed here: freeing it
    // costs more instructions than solving a steady state.
    std::mem::forget(command);
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) => return clap_error(e),
    };
    match execute(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // A closed pipe (`poroslide slide | head`) is not an error.
            let broken_pipe = e.chain().any(|c| {
                let io = c.downcast_ref::<std::io::Error>().or_else(|| {
                    c.downcast_ref::<csv::Error>().and_then(|c| match c.kind() {
                        csv::ErrorKind::Io(io) => Some(io),
                        _ => None,
                    })
                });
                io.is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            });
            if broken_pipe {
                return ExitCode::SUCCESS;
            }
            eprintln!(
                "error: {}{}",
                poroslide::limits::shorten(&one_line(&e), 400),
                hint(&e)
            );
            ExitCode::from(2)
        }
    }
}

/// A command-line error as one line (`--help` and `--version` print as clap has
/// them): clap's message without its usage lines, the value it quotes cut to a
/// readable length.
fn clap_error(e: clap::Error) -> ExitCode {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let _ = e.print();
        return ExitCode::from(e.exit_code().clamp(0, 255) as u8);
    }
    let rendered = e.render().to_string();
    // clap's message, without the usage and the tip that follow it
    let mut line = rendered
        .lines()
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    if let Some(ContextValue::String(value)) = e.get(ContextKind::InvalidValue) {
        line = line.replace(value.as_str(), &poroslide::limits::shorten(value, 80));
    }
    eprintln!("{}", poroslide::limits::shorten(&line, 400));
    ExitCode::from(2)
}

fn one_line(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for cause in e.chain() {
        let s = cause.to_string();
        if !parts.iter().any(|p| p.contains(&s)) {
            parts.push(s);
        }
    }
    parts.join(": ").replace('\n', " ")
}

/// Advice for errors a user can do something about.
fn hint(e: &anyhow::Error) -> &'static str {
    let no_shape = e.chain().any(|c| {
        matches!(
            c.downcast_ref::<poroslide::ModelError>(),
            Some(poroslide::ModelError::Numerical(
                poroslide::numerical::SolverError::NoAdmissibleShape { .. }
            ))
        ) || matches!(
            c.downcast_ref::<poroslide::numerical::SolverError>(),
            Some(poroslide::numerical::SolverError::NoAdmissibleShape { .. })
        )
    });
    if no_shape {
        " (the contact is too far above its steady sliding size for this shape family to keep a \
         non-negative edge stress; --model free frees the whole contact line and has an answer there \
         (MODEL.md §10); a narrower --edge-band, --edge-scope axis, or --model approx may also apply)"
    } else {
        ""
    }
}

/// Run one command.
fn execute(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Describe {
            setup,
            velocity,
            json,
        } => commands::describe::run(&setup, velocity, json),
        Command::Indent {
            setup,
            duration,
            points,
            initial_radius,
            output,
        } => commands::indent::run(&setup, duration, points, initial_radius, &output),
        Command::Slide {
            setup,
            velocity,
            static_time,
            initial_radius,
            duration,
            points,
            model,
            steady_radius,
            friction,
            solver,
            output,
        } => commands::slide::run(
            &setup,
            commands::slide::SlideOptions {
                velocity,
                static_time,
                initial_radius,
                duration,
                points,
                model,
                steady_radius,
                friction: friction.law()?,
            },
            &solver,
            &output,
        ),
        Command::Run {
            file,
            points,
            model,
            friction,
            solver,
            output,
        } => commands::run::run(&file, points, model, (&friction, &solver), &output),
        Command::Steady {
            model,
            pe0,
            velocity,
            points,
            sweep,
        } => commands::steady::run(model, (pe0, velocity, points), &sweep),
        Command::Field {
            model,
            pe0,
            velocity,
            abar,
            abar_dot,
            zeta,
            points,
            grid,
            setup,
            solver,
            output,
        } => commands::field::run(
            model,
            pe0,
            velocity,
            (abar, abar_dot, zeta),
            points,
            grid,
            &setup,
            &solver,
            &output,
        ),
        Command::CompareModels {
            pe0,
            points,
            solver,
            output,
        } => commands::compare::run(pe0, points, &solver, &output),
        Command::StictionMap {
            model,
            pe0,
            points,
            static_time,
            sweep,
        } => commands::stiction_map::run(model, pe0, points, static_time, &sweep),
        Command::OptionRanges { list } => {
            print!(
                "{}",
                if list {
                    options::list()
                } else {
                    options::ranges_table()
                }
            );
            Ok(())
        }
        Command::Fit(command) => commands::fit::run(command),
        Command::Synth(command) => commands::synth::run(command),
        Command::Images(command) => commands::images::run(command),
        Command::Figures {
            out,
            data,
            quick,
            dpi,
        } => commands::figures::run(&out, data, quick, dpi),
        Command::CliReference => {
            use clap::CommandFactory;
            use std::io::Write;
            let text = cli_reference::markdown(&Cli::command());
            std::io::stdout().lock().write_all(text.as_bytes())?;
            Ok(())
        }
    }
}
