//! `poroslide fit ...`: fitting measured a(t), Ft(t) (indentation, transient,
//! power-law, sliding, campaign; MODEL.md sections 5-8). The fits themselves live
//! in the library; campaign files are read by [`crate::schema::campaign`].

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Args, Subcommand};

use super::common::warn;
use crate::args::{self, FrictionArgs, ModelChoice, SolverArgs};
use crate::output::{open_output, si, significant, write_csv, write_json};
use crate::schema::campaign;
use poroslide::{
    compare_fits, data::ColumnChoice, data::ReadOptions, fit::fit_power_law, fit::CampaignOptions,
    fit::CampaignRun, fit::Estimate, fit::Extra, fit::FitError, fit::IndentationOptions,
    fit::InterfacialFit, fit::InterfacialShare, fit::ModelComparison, fit::PowerLawOptions,
    fit::RunKind, fit::TransientOptions, fit_campaign, fit_indentation, fit_transient, read_series,
    FitReport, ModelSpec, Series,
};

/// Fit measured curves.
#[derive(Debug, Args)]
pub struct FitCommand {
    #[command(subcommand)]
    kind: FitKind,
}

/// Which columns hold what (default: detected by name, unit from the header).
#[derive(Debug, Clone, Args)]
pub struct ColumnArgs {
    /// Header of the time column (default: t_sli_s, t_s, t [s], time (s), ...).
    #[arg(long, help_heading = "Columns")]
    time_column: Option<String>,
    /// Unit of the time column, overriding the header's (e.g. ms, min).
    #[arg(long, help_heading = "Columns")]
    time_unit: Option<String>,
    /// Header of the contact-radius column (default: a_m, a [um], radius (µm), ...).
    #[arg(long, help_heading = "Columns")]
    radius_column: Option<String>,
    /// Unit of the radius column (e.g. um).
    #[arg(long, help_heading = "Columns")]
    radius_unit: Option<String>,
    /// Header of the friction-force column (default: ft_n, Ft [mN], friction, ...).
    #[arg(long, help_heading = "Columns")]
    force_column: Option<String>,
    /// Unit of the force column (e.g. mN).
    #[arg(long, help_heading = "Columns")]
    force_unit: Option<String>,
}

impl ColumnArgs {
    fn options(&self, need_force: bool) -> ReadOptions {
        ReadOptions {
            time: ColumnChoice::named(&self.time_column, &self.time_unit),
            radius: ColumnChoice::named(&self.radius_column, &self.radius_unit),
            force: ColumnChoice::named(&self.force_column, &self.force_unit),
            need_radius: true,
            need_force,
        }
    }
}

/// Where a fit's results go.
#[derive(Debug, Clone, Args)]
pub struct FitOutputArgs {
    /// Print the report as JSON (SI units) instead of text.
    #[arg(long)]
    json: bool,
    /// Write the residual series (observed, fitted, residual) to this CSV file.
    #[arg(long, value_name = "FILE")]
    residuals: Option<PathBuf>,
    /// Plot data, fitted curve and residuals to FILE.png or FILE.svg (one file per run
    /// and quantity when there are several: FILE-<run>-<quantity>.png).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Resolution of a --plot PNG in dots per inch (50 to 600).
    #[arg(long, value_parser = crate::args::dpi, default_value = "200", value_name = "DPI", allow_hyphen_values = true)]
    dpi: u32,
}

/// Plot every (run, quantity) group of a fit's residual series.
fn plot_report(report: &FitReport, path: &std::path::Path, dpi: u32) -> anyhow::Result<()> {
    crate::plot::format_of(path)?;
    let mut groups: Vec<(String, String)> = Vec::new();
    for r in &report.residuals {
        let key = (r.run.clone(), r.quantity.clone());
        if !groups.contains(&key) {
            groups.push(key);
        }
    }
    for (run, quantity) in &groups {
        let (scale, y_label) = match quantity.as_str() {
            "a_m" => (1e6, "contact radius a (µm)".to_string()),
            "ft_n" => (1e3, "friction force Ft (mN)".to_string()),
            "ln_ft_over_fs" => (1.0, "ln(Ft/F_s)".to_string()),
            other => (1.0, other.to_string()),
        };
        let x_label = if quantity == "ln_ft_over_fs" {
            "ln(a/a_s)".to_string()
        } else {
            "time (s)".to_string()
        };
        let mut rows: Vec<&poroslide::fit::ResidualRow> = report
            .residuals
            .iter()
            .filter(|r| &r.run == run && &r.quantity == quantity)
            .collect();
        rows.sort_by(|a, b| a.x.total_cmp(&b.x));
        let data: Vec<(f64, f64)> = rows.iter().map(|r| (r.x, r.observed * scale)).collect();
        let fitted: Vec<(f64, f64)> = rows.iter().map(|r| (r.x, r.fitted * scale)).collect();
        let residuals: Vec<(f64, f64)> = rows.iter().map(|r| (r.x, r.residual * scale)).collect();
        let target = if groups.len() == 1 {
            path.to_path_buf()
        } else {
            let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("fit");
            let ext = path.extension().and_then(|s| s.to_str()).unwrap_or("png");
            let safe: String = format!("{run}-{quantity}")
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.' {
                        c
                    } else {
                        '_'
                    }
                })
                .collect();
            path.with_file_name(format!("{stem}-{safe}.{ext}"))
        };
        crate::plot::plot_fit(
            &target,
            &data,
            &fitted,
            &residuals,
            &crate::plot::FitLabels {
                title: format!("fit {}: {run}", report.fit),
                x: x_label,
                y: y_label,
                data: "data".to_string(),
                fitted: "fit".to_string(),
                residual_unit: match quantity.as_str() {
                    "a_m" => "µm".to_string(),
                    "ft_n" => "mN".to_string(),
                    _ => String::new(),
                },
            },
            dpi,
        )?;
    }
    Ok(())
}

#[derive(Debug, Subcommand)]
enum FitKind {
    /// a(t) at zero velocity with the indentation law (MODEL.md §5): a0, τ, and the film's E and κ.
    Indentation {
        /// Data file (CSV with a header; time and contact radius columns).
        file: PathBuf,
        /// Normal load F of the indentation.
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        load: f64,
        /// Probe (sphere) radius R.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "25.9mm", allow_hyphen_values = true)]
        radius: f64,
        /// Swollen film thickness e0.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "1.5um", allow_hyphen_values = true)]
        thickness: f64,
        /// Also fit the unknown instant of first contact t0.
        #[arg(long)]
        fit_time_offset: bool,
        #[command(flatten)]
        columns: ColumnArgs,
        #[command(flatten)]
        output: FitOutputArgs,
    },
    /// a(t_sli) of a sliding transient with the relaxation law P34 (MODEL.md §6): a_s, τ_s, a_ini.
    Transient {
        /// Data file (time since sliding started, contact radius).
        file: PathBuf,
        /// Fix the initial radius a_ini instead of fitting it.
        #[arg(long = "initial-radius", id = "start_radius", value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        initial_radius: Option<f64>,
        /// Poroelastic time τ at this load (with --a0: also report τ a_s²/a0²).
        #[arg(long, value_parser = crate::args::Ranged, requires = "a0", allow_hyphen_values = true)]
        tau: Option<f64>,
        /// Equilibrium radius a0 at this load (with --tau).
        #[arg(long, value_parser = crate::args::Ranged, requires = "tau", allow_hyphen_values = true)]
        a0: Option<f64>,
        #[command(flatten)]
        columns: ColumnArgs,
        #[command(flatten)]
        output: FitOutputArgs,
    },
    /// Ft/F_s = (a/a_s)^n over pooled sliding series (MODEL.md §6, P38–P39; paper: n ≈ 9/2).
    PowerLaw {
        /// Data files (time, contact radius and friction force columns).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Steady values are the average from this sliding time on (default: the last 20 % of each series).
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        steady_from: Option<f64>,
        /// Steady radius a_s, if known (same for every file).
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        steady_radius: Option<f64>,
        /// Steady friction F_s, if known (same for every file).
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        steady_force: Option<f64>,
        /// Interfacial share s = A_s τ_i / F_s of the steady friction (e.g. a sliding fit's interfacial_share): also report the exponent the mixed law (1 − s)(a/a_s)^(9/2) + s (a/a_s)² predicts for these data (MODEL.md §11).
        #[arg(long, value_parser = args::Ranged, conflicts_with = "interfacial_stress", allow_hyphen_values = true, help_heading = "Friction law (MODEL.md §11)")]
        interfacial_share: Option<f64>,
        /// Sliding velocity of the runs, for τ_i(v) with --interfacial-stress (default v_ref).
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true, help_heading = "Friction law (MODEL.md §11)")]
        velocity: Option<f64>,
        /// With --interfacial-stress: s = π a_s² τ_i(v) / F_s per file.
        #[command(flatten)]
        friction: FrictionArgs,
        #[command(flatten)]
        columns: ColumnArgs,
        #[command(flatten)]
        output: FitOutputArgs,
    },
    /// E and κ of the film from one static-then-slide run with the numerical model (MODEL.md §7, §8).
    Sliding {
        /// Data file (sliding time t_sli, or total time t_tot; contact radius; optionally friction).
        file: PathBuf,
        /// Normal load F.
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        load: f64,
        /// Sliding velocity v.
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        velocity: f64,
        /// Static contact time before sliding.
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        static_time: f64,
        #[command(flatten)]
        film: ModelFitArgs,
        /// Fixed values, or with --fit-interfacial starting values, of the friction law.
        #[command(flatten)]
        friction: FrictionArgs,
        #[command(flatten)]
        columns: ColumnArgs,
        #[command(flatten)]
        output: FitOutputArgs,
    },
    /// One set of film parameters fitted to every run of a campaign file (see examples/campaign/).
    Campaign {
        /// The campaign TOML file.
        file: PathBuf,
        /// Fit the edge band w̄ too (overrides the file).
        #[arg(long)]
        fit_edge_band: bool,
        /// Also fit the friction force of sliding runs with a free prefactor (overrides the file).
        #[arg(long)]
        fit_force: bool,
        /// Also fit the interfacial stress τ_0 and, with force data at two velocities or more (and no --interfacial-log-slope), its slope β against ln v (MODEL.md §11; needs --fit-force or the file's fit_force).
        #[arg(long)]
        fit_interfacial: bool,
        /// Contact model of the sliding runs: numerical (si, the SI's, default), free (the free contact line, MODEL.md §10, default line resolution), approx or circular; several, comma-separated (--model si,free,approx), fit each and compare them (AIC, BIC, χ²).
        #[arg(long, value_enum, value_delimiter = ',', default_value = "numerical")]
        model: Vec<ModelChoice>,
        /// Fixed values, or with --fit-interfacial starting values, of the friction law.
        #[command(flatten)]
        friction: FrictionArgs,
        #[command(flatten)]
        output: FitOutputArgs,
    },
}

/// Geometry, starting values and free parameters of a numerical-model fit.
#[derive(Debug, Clone, Args)]
pub struct ModelFitArgs {
    /// Probe (sphere) radius R.
    #[arg(long, value_parser = crate::args::Ranged, default_value = "25.9mm", allow_hyphen_values = true, help_heading = "Model fit")]
    radius: f64,
    /// Swollen film thickness e0.
    #[arg(long, value_parser = crate::args::Ranged, default_value = "1.5um", allow_hyphen_values = true, help_heading = "Model fit")]
    thickness: f64,
    /// Starting modulus E (default: the PDMA film's).
    #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true, help_heading = "Model fit")]
    start_modulus: Option<f64>,
    /// Starting mobility κ in m^4/(N s) (default: the PDMA film's).
    #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true, help_heading = "Model fit")]
    start_mobility: Option<f64>,
    /// Also fit the friction force with a free prefactor.
    #[arg(long, help_heading = "Model fit")]
    fit_force: bool,
    /// With --fit-force: also fit the interfacial shear stress τ_0 of Ft = c Ft_poro + A τ_i(v) (MODEL.md §11); needs data with the sliding transient.
    #[arg(long, requires = "fit_force", help_heading = "Model fit")]
    fit_interfacial: bool,
    /// Also fit the edge band w̄ of the numerical model (start: --edge-band).
    #[arg(long, help_heading = "Model fit")]
    fit_edge_band: bool,
    /// Contact model simulated: numerical (si, the SI's, default), free (the free contact line, MODEL.md §10; line resolution from --line-nodes/--line-harmonics; 0.2–1 s per model run at high Pe0), approx or circular; several, comma-separated (--model si,free,approx), fit each and compare them (AIC, BIC, χ²).
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "numerical",
        help_heading = "Model fit"
    )]
    model: Vec<ModelChoice>,
    #[command(flatten)]
    solver: SolverArgs,
}

/// Fit the runs with one model and print its report, or with several and print
/// their comparison.
fn fit_models(
    runs: &[CampaignRun],
    mut options: CampaignOptions,
    fit: &InterfacialFit,
    models: &[ModelSpec],
    output: &FitOutputArgs,
    label: &str,
) -> anyhow::Result<()> {
    options.interrupt = crate::output::interrupt();
    if let [model] = models {
        options.model = model.clone();
        let report = with_progress(|tick| fit_campaign(runs, &options, fit, tick))?;
        return emit(&report, output, label);
    }
    let comparison = with_progress(|tick| compare_fits(runs, &options, fit, models, tick))?;
    emit_comparison(&comparison, output, label)
}

/// The comparison of several models fitted to the same data: a table of their
/// parameters with 95 % intervals, χ², AIC, BIC and RMS residual per run, and the
/// model the data prefer (`--json`: the comparison; `--plot`, `--residuals`: one
/// file per model, `FILE-<model>.png`).
fn emit_comparison(
    comparison: &ModelComparison,
    output: &FitOutputArgs,
    source: &str,
) -> anyhow::Result<()> {
    let per_model = |path: &Path, model: &str| {
        let stem = path
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        let extension = path
            .extension()
            .map_or_else(String::new, |e| format!(".{}", e.to_string_lossy()));
        path.with_file_name(format!("{stem}-{model}{extension}"))
    };
    for (score, report) in comparison.scores.iter().zip(&comparison.reports) {
        if let Some(path) = &output.plot {
            plot_report(report, &per_model(path, &score.model), output.dpi)?;
        }
        if let Some(path) = &output.residuals {
            let mut out = open_output(Some(&per_model(path, &score.model)))?;
            let comments = vec![format!(
                "poroslide fit {}: residuals of {source} with the {} model; residual = observed - fitted (SI)",
                report.fit, score.model
            )];
            write_csv(&mut *out, &comments, &report.residuals)?;
        }
    }
    let mut out = std::io::stdout().lock();
    if output.json {
        return write_json(&mut out, comparison);
    }
    writeln!(
        out,
        "poroslide fit {}: {source}: {} models compared on {} points",
        comparison.reports[0].fit,
        comparison.scores.len(),
        comparison.points
    )?;
    for score in &comparison.scores {
        writeln!(
            out,
            "model {}: χ² = {}, AIC = {} (ΔAIC = {}, Akaike weight {}), BIC = {}, {} parameters",
            score.model,
            significant(score.chi_squared, 4),
            significant(score.aic, 6),
            significant(score.delta_aic, 3),
            significant(score.akaike_weight, 3),
            significant(score.bic, 6),
            score.parameters
        )?;
        for e in score.estimates.iter().filter(|e| e.fitted) {
            writeln!(out, "  {} = {}", e.name, with_interval(e))?;
        }
        for r in &score.runs {
            let unit = if r.quantity == "ft_n" { "N" } else { "m" };
            writeln!(
                out,
                "  {} ({}, {}): rms {}",
                r.run,
                r.kind,
                r.quantity,
                si(r.rms_residual, unit)
            )?;
        }
    }
    let best = comparison
        .scores
        .iter()
        .find(|s| s.model == comparison.preferred);
    if let Some(best) = best {
        writeln!(
            out,
            "preferred: the {} model (smallest AIC; Akaike weight {}). χ² uses each block's smallest noise over the models as its yardstick (docs/validation.md).",
            best.model,
            significant(best.akaike_weight, 3)
        )?;
    }
    Ok(())
}

/// The model `choice` of `fit campaign --model`, with the campaign file's edge
/// criterion (band, scope) and otherwise default settings.
fn campaign_model(choice: ModelChoice, file: &ModelSpec) -> anyhow::Result<ModelSpec> {
    let edge = file.edge().unwrap_or_default();
    let si = poroslide::NumericalConfig {
        edge,
        ..poroslide::NumericalConfig::default()
    };
    Ok(match choice {
        ModelChoice::Auto | ModelChoice::Numerical => file.clone(),
        ModelChoice::Circular => ModelSpec::Circular,
        ModelChoice::Approx => ModelSpec::Approximate {
            steady_abar: None,
            si,
        },
        ModelChoice::Free => ModelSpec::Free(poroslide::FreeConfig {
            edge,
            ..poroslide::FreeConfig::default()
        }),
    })
}

fn read(file: &Path, columns: &ColumnArgs, need_force: bool) -> anyhow::Result<Series> {
    let series = read_series(file, &columns.options(need_force))?;
    for w in &series.warnings {
        warn(w);
    }
    Ok(series)
}

/// The fits of one radius series (indentation, transient): read `file`, fit it,
/// write the report.
fn fit_file(
    file: &Path,
    columns: &ColumnArgs,
    output: &FitOutputArgs,
    fit: impl FnOnce(&Series) -> Result<FitReport, FitError>,
) -> anyhow::Result<()> {
    let series = read(file, columns, false)?;
    let report = fit(&series).with_context(|| format!("fit of {}", file.display()))?;
    emit(&report, output, &file.display().to_string())
}

/// Run `poroslide fit ...`.
pub fn run(command: FitCommand) -> anyhow::Result<()> {
    match command.kind {
        FitKind::Indentation {
            file,
            load,
            radius,
            thickness,
            fit_time_offset,
            columns,
            output,
        } => {
            let options = IndentationOptions {
                thickness_m: thickness,
                probe_radius_m: radius,
                load_n: load,
                fit_time_offset,
            };
            fit_file(&file, &columns, &output, |s| fit_indentation(s, &options))
        }
        FitKind::Transient {
            file,
            initial_radius,
            tau,
            a0,
            columns,
            output,
        } => {
            let options = TransientOptions {
                initial_radius_m: initial_radius,
                tau_s: tau,
                a0_m: a0,
            };
            fit_file(&file, &columns, &output, |s| fit_transient(s, &options))
        }
        FitKind::PowerLaw {
            files,
            steady_from,
            steady_radius,
            steady_force,
            interfacial_share,
            velocity,
            friction,
            columns,
            output,
        } => {
            let series = files
                .iter()
                .map(|f| read(f, &columns, true))
                .collect::<anyhow::Result<Vec<_>>>()?;
            let share = match (interfacial_share, friction.law()?) {
                (Some(s), _) => Some(InterfacialShare::Given(s)),
                (None, Some(law)) => Some(InterfacialShare::Law {
                    law,
                    velocity_m_per_s: velocity.unwrap_or(law.reference_velocity_m_per_s),
                }),
                (None, None) => None,
            };
            let options = PowerLawOptions {
                steady_from_s: steady_from,
                steady_radius_m: steady_radius,
                steady_force_n: steady_force,
                interfacial_share: share,
            };
            let report = fit_power_law(&series, &options)?;
            let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
            emit(&report, &output, &names.join(", "))
        }
        FitKind::Sliding {
            file,
            load,
            velocity,
            static_time,
            film,
            friction,
            columns,
            output,
        } => {
            let series = read(&file, &columns, film.fit_force)?;
            let run = CampaignRun {
                name: file.display().to_string(),
                series,
                load_n: load,
                kind: RunKind::Sliding {
                    velocity_m_per_s: velocity,
                    static_time_s: static_time,
                },
                use_force: film.fit_force,
            };
            let options = CampaignOptions {
                thickness_m: film.thickness,
                probe_radius_m: film.radius,
                start_modulus_pa: film.start_modulus,
                start_mobility_m4_per_n_s: film.start_mobility,
                fit_edge_band: film.fit_edge_band,
                model: poroslide::ModelSpec::default(),
                interrupt: poroslide::Interrupt::default(),
            };
            let fit = InterfacialFit {
                law: friction.law()?.unwrap_or_default(),
                fit_stress: film.fit_interfacial,
                fit_log_slope: false,
            };
            let models = film
                .model
                .iter()
                .map(|m| film.solver.spec(*m, None))
                .collect::<anyhow::Result<Vec<_>>>()?;
            let label = file.display().to_string();
            fit_models(&[run], options, &fit, &models, &output, &label)
                .with_context(|| format!("fit of {}", file.display()))
        }
        FitKind::Campaign {
            file,
            fit_edge_band,
            fit_force,
            fit_interfacial,
            model,
            friction,
            output,
        } => {
            let (runs, mut options) = campaign::load(&file, fit_force)?;
            let models = model
                .iter()
                .map(|m| campaign_model(*m, &options.model))
                .collect::<anyhow::Result<Vec<_>>>()?;
            for w in runs.iter().flat_map(|r| &r.series.warnings) {
                warn(w);
            }
            options.fit_edge_band |= fit_edge_band;
            // β needs force data at two velocities or more, and no fixed β
            let fit = InterfacialFit::for_runs(
                friction.law()?.unwrap_or_default(),
                fit_interfacial,
                friction.interfacial_log_slope.is_some(),
                &runs,
            );
            let label = file.display().to_string();
            fit_models(&runs, options, &fit, &models, &output, &label)
                .with_context(|| format!("campaign {}", file.display()))
        }
    }
}

/// A spinner on stderr counting model runs; shown only on a terminal, after a second.
fn with_progress<T>(job: impl FnOnce(&(dyn Fn() + Sync)) -> T) -> T {
    let (bar, tick) =
        crate::output::delayed_progress(None, "{spinner} fitting: {pos} model runs ({elapsed})");
    let out = job(&tick);
    bar.finish_and_clear();
    out
}

/// An estimate with its standard error and 95 % interval, as the report and the
/// model comparison print it: `value ± stderr   (95 % CI low … high)`.
fn with_interval(e: &Estimate) -> String {
    format!(
        "{} ± {}   (95 % CI {} … {})",
        show(e),
        show_value(e.stderr, &e.unit),
        show_value(e.ci95_low, &e.unit),
        show_value(e.ci95_high, &e.unit),
    )
}

fn show(e: &Estimate) -> String {
    if e.unit.contains('/') {
        format!("{:.4e} {}", e.value, e.unit)
    } else if e.unit.is_empty() {
        significant(e.value, 5)
    } else {
        si(e.value, &e.unit)
    }
}

fn show_value(v: f64, unit: &str) -> String {
    if unit.contains('/') {
        format!("{v:.3e} {unit}")
    } else if unit.is_empty() {
        significant(v, 3)
    } else {
        si(v, unit)
    }
}

fn emit(report: &FitReport, output: &FitOutputArgs, source: &str) -> anyhow::Result<()> {
    if let Some(path) = &output.plot {
        plot_report(report, path, output.dpi)?;
    }
    if let Some(path) = &output.residuals {
        let mut out = open_output(Some(path))?;
        let comments = vec![
            format!("poroslide fit {}: residuals of {source}", report.fit),
            "x is the time in s (sliding time for sliding runs), or ln(a/a_s) for the power law; residual = observed - fitted (SI)".to_string(),
        ];
        write_csv(&mut *out, &comments, &report.residuals)?;
    }
    let mut out = std::io::stdout().lock();
    if output.json {
        return write_json(&mut out, report);
    }
    let s = &report.summary;
    writeln!(out, "poroslide fit {}: {source}", report.fit)?;
    let width = report
        .estimates
        .iter()
        .map(|e| e.name.len())
        .max()
        .unwrap_or(1);
    for e in &report.estimates {
        writeln!(
            out,
            "  {:width$} = {}{}",
            e.name,
            with_interval(e),
            if e.fitted { "" } else { "   [derived]" },
        )?;
    }
    for (k, v) in &report.extra {
        match v {
            Extra::Number(x) if x.fract() == 0.0 && x.abs() < 1e9 => writeln!(out, "  {k} = {x}")?,
            Extra::Number(x) => writeln!(out, "  {k} = {}", significant(*x, 4))?,
            Extra::Text(t) => writeln!(out, "  {k}: {t}")?,
        }
    }
    let rms = if report.rms_unit_key.is_empty() {
        significant(report.rms_residual, 3)
    } else {
        si(report.rms_residual, &report.rms_unit_key)
    };
    writeln!(
        out,
        "fit: rms residual {rms}, R² = {}, {} points, {} parameters, {} dof (t95 = {})",
        significant(s.r_squared, 6),
        s.points,
        s.parameters,
        s.degrees_of_freedom,
        significant(s.t_quantile_95, 4)
    )?;
    writeln!(
        out,
        "optimizer: {} iterations, {} evaluations; {}",
        s.iterations, s.evaluations, s.termination
    )?;
    if !report.runs.is_empty() {
        writeln!(out, "per-run residuals:")?;
        for r in &report.runs {
            let unit = if r.quantity == "ft_n" { "N" } else { "m" };
            writeln!(
                out,
                "  {} ({}, {}): {} points, rms {}, R² = {}",
                r.run,
                r.kind,
                r.quantity,
                r.points,
                si(r.rms_residual, unit),
                significant(r.r_squared, 5)
            )?;
        }
    }
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
