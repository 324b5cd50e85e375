//! Fitting the film's modulus `E` and mobility `κ` (optionally the edge band `w̄`,
//! a friction prefactor and the interfacial stress of MODEL.md §11) to sliding runs
//! with any contact model driven by the static-then-slide protocol of §8, and to
//! mixed campaigns of indentation (closed form, §5) and sliding runs with one set of
//! film parameters.
//!
//! Each (run, quantity) block of residuals is weighted by its noise level: a first
//! solve uses `1 %` of the block's largest value, a second one — started from the
//! first optimum — the RMS residual of the block found by the first. The reported
//! covariance is that of the second solve.

use crate::physics::edge::EdgeCriterion;
use std::collections::BTreeMap;
use std::sync::Arc;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::core::{r_squared, rms, solve, EstimateSet, FitSummary, ResidualRow, Residuals};
use super::{
    DataSource, DataWindow, Extra, FitContext, FitDetails, FitError, FitInputs, FitReport,
    Parameter,
};
use crate::data::{require_points, Series};
use crate::dynamics::protocol::Protocol;
use crate::dynamics::transient::IntegratorConfig;
use crate::interfacial::InterfacialFriction;
use crate::interrupt::Interrupt;
use crate::model::{ContactModel, ModelSpec};
use crate::physics::circular::indentation_radius;
use crate::physics::parameters::{positive, ContactSetup, Film};

mod problem;

use problem::*;

/// What kind of run a data file holds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "lowercase", tag = "kind")]
pub enum RunKind {
    /// Static indentation from first contact at `t = 0` (MODEL.md §5).
    Indentation,
    /// Static hold for `static_time_s`, then sliding at `velocity_m_per_s` (MODEL.md §8).
    Sliding {
        /// Sliding velocity, m/s.
        velocity_m_per_s: f64,
        /// Static contact time before sliding, s.
        static_time_s: f64,
    },
}

/// One run of a campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignRun {
    /// Label in reports (usually the file name).
    pub name: String,
    /// The measured series (time: sliding time, or total time if its column is `t_tot`).
    pub series: Series,
    /// Normal load, N.
    pub load_n: f64,
    /// Indentation or sliding.
    pub kind: RunKind,
    /// Also fit the friction force (sliding runs with a force column).
    pub use_force: bool,
}

/// Fixed geometry, starting values and what is free.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignOptions {
    /// Film thickness `e0`, m.
    pub thickness_m: f64,
    /// Probe radius `R`, m.
    pub probe_radius_m: f64,
    /// Starting modulus, Pa (default: from an indentation run, else the PDMA film).
    pub start_modulus_pa: Option<f64>,
    /// Starting mobility, m⁴/(N·s).
    pub start_mobility_m4_per_n_s: Option<f64>,
    /// Fit the edge band `w̄` of the model's edge criterion (start: the model's
    /// band; MODEL.md §7 item 3). Only for the models that have one.
    pub fit_edge_band: bool,
    /// The contact model of the sliding runs (the SI model by default).
    pub model: ModelSpec,
    /// Polled before each run's simulation: once triggered, the fit stops within
    /// one run's simulation and returns [`FitError::Interrupted`]. The default token
    /// is never triggered (and changes no result).
    pub interrupt: Interrupt,
}

/// The friction law of a sliding or campaign fit (MODEL.md §11):
/// `Ft = c · Ft_poro + A τ_i(v)`, `τ_i(v) = τ_0 + β ln(v/v_ref)`. `law` holds the
/// values of what is not fitted and the starting values of what is (`c` is fitted
/// whenever a run's force is, from `law.prefactor`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InterfacialFit {
    /// Fixed and starting values; `v_ref` is always fixed.
    pub law: InterfacialFriction,
    /// Fit `τ_0` (needs force data with a transient: [`FitError::NotIdentifiable`]
    /// otherwise, since `c Ft_poro ∝ a^{9/2}` and `A τ_0 ∝ a²` are told apart only by
    /// a changing radius).
    pub fit_stress: bool,
    /// Fit `β` as well (needs force data at two velocities or more).
    pub fit_log_slope: bool,
}

impl Default for CampaignOptions {
    /// The paper's geometry (PDMA film thickness, 25.9 mm probe), starting values
    /// from the data, the default numerical model, no edge band fitted.
    fn default() -> Self {
        CampaignOptions {
            thickness_m: crate::physics::parameters::PDMA_THICKNESS_M,
            probe_radius_m: crate::physics::parameters::PAPER_PROBE_RADIUS_M,
            start_modulus_pa: None,
            start_mobility_m4_per_n_s: None,
            fit_edge_band: false,
            model: ModelSpec::default(),
            interrupt: Interrupt::default(),
        }
    }
}

/// The inputs of a sliding or campaign fit, for its report's context.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelFitInputs {
    /// Film thickness `e0`, m.
    pub thickness_m: f64,
    /// Probe radius `R`, m.
    pub probe_radius_m: f64,
    /// Starting modulus given, Pa (`None`: from the data).
    pub start_modulus_pa: Option<f64>,
    /// Starting mobility given, m⁴/(N·s).
    pub start_mobility_m4_per_n_s: Option<f64>,
    /// Whether the edge band is fitted (from the model's band).
    pub fit_edge_band: bool,
    /// The contact model of the sliding runs and its settings.
    pub model: ModelSpec,
    /// The friction law: fixed values, and starting values of what is fitted.
    pub friction: InterfacialFriction,
    /// Whether `τ_0` is fitted.
    pub fit_interfacial_stress: bool,
    /// Whether `β` is fitted.
    pub fit_interfacial_log_slope: bool,
    /// The runs: name, load, kind and protocol, whether their force is fitted.
    pub runs: Vec<RunInputs>,
}

/// One run of a sliding or campaign fit, without its data.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunInputs {
    /// Its label (usually the file name).
    pub name: String,
    /// Normal load, N.
    pub load_n: f64,
    /// Indentation, or sliding with its velocity and static time.
    #[serde(flatten)]
    pub kind: RunKind,
    /// Whether its friction force is fitted.
    pub use_force: bool,
}

impl ModelFitInputs {
    fn of(runs: &[CampaignRun], options: &CampaignOptions, friction: &InterfacialFit) -> Self {
        ModelFitInputs {
            thickness_m: options.thickness_m,
            probe_radius_m: options.probe_radius_m,
            start_modulus_pa: options.start_modulus_pa,
            start_mobility_m4_per_n_s: options.start_mobility_m4_per_n_s,
            fit_edge_band: options.fit_edge_band,
            model: options.model.clone(),
            friction: friction.law,
            fit_interfacial_stress: friction.fit_stress,
            fit_interfacial_log_slope: friction.fit_log_slope,
            runs: runs
                .iter()
                .map(|r| RunInputs {
                    name: r.name.clone(),
                    load_n: r.load_n,
                    kind: r.kind,
                    use_force: r.use_force,
                })
                .collect(),
        }
    }
}

impl InterfacialFit {
    /// What `poroslide fit sliding|campaign --fit-interfacial` fits: `τ_0` when
    /// `fit_interfacial`, and `β` too when the runs hold force data at two
    /// velocities or more and no `β` was given (`slope_given`); `law` gives the
    /// fixed and starting values.
    pub fn for_runs(
        law: InterfacialFriction,
        fit_interfacial: bool,
        slope_given: bool,
        runs: &[CampaignRun],
    ) -> Self {
        let velocities: Vec<f64> = runs
            .iter()
            .filter(|r| r.use_force)
            .filter_map(|r| match r.kind {
                RunKind::Sliding {
                    velocity_m_per_s, ..
                } => Some(velocity_m_per_s),
                RunKind::Indentation => None,
            })
            .collect();
        let several = velocities
            .iter()
            .any(|v| (v / velocities[0] - 1.0).abs() > 1e-9);
        InterfacialFit {
            law,
            fit_stress: fit_interfacial,
            fit_log_slope: fit_interfacial && several && !slope_given,
        }
    }
}

/// Residual summary of one (run, quantity) block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResidual {
    /// Run label.
    pub run: String,
    /// `indentation` or `sliding`.
    pub kind: String,
    /// `a_m` or `ft_n`.
    pub quantity: String,
    /// Number of points.
    pub points: usize,
    /// RMS residual, SI (m or N).
    pub rms_residual: f64,
    /// R² of this block.
    pub r_squared: f64,
}

/// Fit one set of film parameters (`E`, `κ`, optionally `w̄` and a friction
/// prefactor shared by all runs with force data) to every run at once: indentation
/// runs with the closed form of MODEL.md §5, sliding runs with the contact model of
/// `options.model` (any model, §5–§7, §10) under the static-then-slide protocol
/// (§8). `progress` is called once per run evaluated. Once `options.interrupt` is
/// triggered the fit stops before the next run's simulation and returns
/// [`FitError::Interrupted`].
///
/// The friction law of MODEL.md §11, `Ft = c · Ft_poro + A τ_i(v)`,
/// `τ_i(v) = τ_0 + β ln(v/v_ref)`: `friction` fixes `τ_0`, `β` and `v_ref` or fits
/// `τ_0` (one run with a transient suffices) and `β` (force data at two velocities
/// or more). Reports `tau_0`, `beta` with their standard errors and intervals,
/// their correlations with `c` (`correlation_c_tau_0`, …) and the interfacial share
/// of the fitted friction. Force data without a transient (a steady-state file)
/// cannot tell `c` from `τ_0`: [`FitError::NotIdentifiable`].
/// `InterfacialFit::default()` is the poroelastic friction alone.
pub fn fit_campaign(
    runs: &[CampaignRun],
    options: &CampaignOptions,
    friction: &InterfacialFit,
    progress: &(dyn Fn() + Sync),
) -> Result<FitReport, FitError> {
    let (any_force, fitting_interfacial) = check_inputs(runs, options, friction)?;
    let layout = Layout {
        edge_band: options.fit_edge_band,
        force: any_force,
        stress: friction.fit_stress,
        log_slope: friction.fit_log_slope,
        stress_scale: 1.0,
    };
    let n_params = layout.names().len();
    let (prepared, blocks, windows) = prepare_runs(runs)?;
    let total: usize = blocks.iter().map(|b| b.y.len()).sum();
    let label = runs
        .iter()
        .map(|r| r.name.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    require_points(&label, total, n_params)?;
    let (mut q0, mut start_values, stress_scale) =
        starting_point(runs, options, friction, any_force, &blocks, &label)?;
    let layout = Layout {
        stress_scale,
        ..layout
    };
    let shared_model = options.model.build().map_err(|e| FitError::Input {
        file: label.clone(),
        message: format!("{} model: {e}", options.model.name()),
    })?;
    let inputs = ModelFitInputs::of(runs, options, friction);
    if options.interrupt.is_triggered() {
        return Err(FitError::Interrupted);
    }
    let mut problem = CampaignProblem {
        runs: prepared,
        blocks,
        options,
        shared_model,
        any_force,
        progress,
        last_failure: std::sync::Mutex::new(None),
        friction: *friction,
        stress_scale,
        memo: std::sync::Mutex::new(Vec::new()),
    };
    if friction.fit_stress {
        problem.check_separable(&q0)?;
        problem.linear_start(&mut q0);
        let k = 2 + usize::from(options.fit_edge_band);
        for (parameter, value) in start_values.iter_mut() {
            match parameter {
                Parameter::FrictionPrefactor => *value = q0[k].exp(),
                Parameter::InterfacialStress => *value = q0[k + 1] * stress_scale,
                Parameter::InterfacialLogSlope => *value = q0[k + 2] * stress_scale,
                _ => {}
            }
        }
    }
    let display = |q: &[f64]| layout.display(q);
    let names = layout.names();
    // pass 1: scale weights; pass 2: noise weights from pass 1
    let first = solve(&problem, &q0, 100 * (n_params + 1), &display, &names)
        .map_err(|e| interfacial_hint(problem.explain(e), friction))?;
    let blocks_res = problem.split(&first.q).ok_or_else(|| {
        problem.explain(FitError::BadStart {
            state: display(&first.q),
        })
    })?;
    for (b, r) in problem.blocks.iter_mut().zip(&blocks_res) {
        let s = rms(r);
        if s > 0.0 {
            b.sigma = s;
        }
    }
    let sol = solve(&problem, &first.q, 100 * (n_params + 1), &display, &names)
        .map_err(|e| interfacial_hint(problem.explain(e), friction))?;
    let blocks_res = problem.split(&sol.q).ok_or_else(|| {
        problem.explain(FitError::BadStart {
            state: display(&sol.q),
        })
    })?;
    if friction.fit_stress {
        problem.check_separable(&sol.q)?;
    }
    let (estimates, covariance) = estimates_at(&problem, &sol, n_params, runs)?;
    let fitted = Fitted {
        problem: &problem,
        sol: &sol,
        first_counts: (first.iterations, first.evaluations),
        blocks_res: &blocks_res,
        fitting_interfacial,
    };
    Ok(fitted.report(runs, estimates, covariance, (start_values, windows), inputs))
}

/// The campaign's inputs checked: returns whether a run's force is fitted and
/// whether the interfacial stress is.
fn check_inputs(
    runs: &[CampaignRun],
    options: &CampaignOptions,
    friction: &InterfacialFit,
) -> Result<(bool, bool), FitError> {
    positive("thickness", options.thickness_m)?;
    friction.law.validate().map_err(|e| FitError::Input {
        file: "friction law".into(),
        message: e.to_string(),
    })?;
    positive("probe radius", options.probe_radius_m)?;
    if runs.is_empty() {
        return Err(FitError::Input {
            file: "campaign".into(),
            message: "no runs".into(),
        });
    }
    let any_force = runs
        .iter()
        .any(|r| r.use_force && matches!(r.kind, RunKind::Sliding { .. }));
    let fitting_interfacial = friction.fit_stress || friction.fit_log_slope;
    if fitting_interfacial && !any_force {
        return Err(FitError::Input {
            file: "interfacial fit".into(),
            message: "fitting the interfacial stress needs friction data (fit the force too)"
                .into(),
        });
    }
    let sliding_velocities = |force_only: bool| -> Vec<f64> {
        runs.iter()
            .filter(|r| r.use_force || !force_only)
            .filter_map(|r| match r.kind {
                RunKind::Sliding {
                    velocity_m_per_s, ..
                } => Some(velocity_m_per_s),
                RunKind::Indentation => None,
            })
            .collect()
    };
    let force_velocities = sliding_velocities(true);
    if friction.fit_log_slope
        && !force_velocities
            .iter()
            .any(|v| (v / force_velocities[0] - 1.0).abs() > 1e-9)
    {
        return Err(FitError::Input {
            file: "interfacial fit".into(),
            message: "the slope beta of the interfacial stress against ln v needs friction \
                      data at two velocities or more"
                .into(),
        });
    }
    if !fitting_interfacial {
        friction
            .law
            .check_velocities(&sliding_velocities(false))
            .map_err(|e| FitError::Input {
                file: runs[0].name.clone(),
                message: e.to_string(),
            })?;
    }
    Ok((any_force, fitting_interfacial))
}

/// The runs on the protocol's clock, their residual blocks and data windows.
type PreparedRuns = (Vec<PreparedRun>, Vec<Block>, Vec<DataWindow>);

/// Each run's times on the protocol's clock, its residual blocks (radius, and
/// force where fitted) with their first weights, and its data window.
fn prepare_runs(runs: &[CampaignRun]) -> Result<PreparedRuns, FitError> {
    let mut prepared = Vec::new();
    let mut blocks = Vec::new();
    let mut windows = Vec::new();
    for (index, run) in runs.iter().enumerate() {
        positive("load", run.load_n)?;
        let s = &run.series;
        let a = s.radius_m.as_deref().ok_or_else(|| FitError::Input {
            file: s.file.clone(),
            message: "no contact radius column".into(),
        })?;
        let total_time = s.time_column.to_lowercase().starts_with("t_tot");
        let offset = match run.kind {
            RunKind::Indentation => 0.0,
            RunKind::Sliding { static_time_s, .. } => {
                if total_time {
                    0.0
                } else {
                    static_time_s
                }
            }
        };
        let keep: Vec<usize> = (0..s.len())
            .filter(|&i| s.time_s[i] + offset >= 0.0)
            .collect();
        require_points(&s.file, keep.len(), 1)?;
        let times: Vec<f64> = keep.iter().map(|&i| s.time_s[i] + offset).collect();
        let own_clock: Vec<f64> = keep.iter().map(|&i| s.time_s[i]).collect();
        windows.push(DataWindow::of(&run.name, &own_clock));
        let duration = match run.kind {
            RunKind::Indentation => 0.0,
            RunKind::Sliding { static_time_s, .. } => {
                (times[times.len() - 1] - static_time_s).max(1e-9)
            }
        };
        let ya: Vec<f64> = keep.iter().map(|&i| a[i]).collect();
        let scale = ya.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
        blocks.push(Block {
            run: index,
            force: false,
            y: ya,
            sigma: 0.01 * scale,
        });
        if run.use_force && matches!(run.kind, RunKind::Sliding { .. }) {
            let f = s.force_n.as_deref().ok_or_else(|| FitError::Input {
                file: s.file.clone(),
                message: "no friction force column (needed to fit the force)".into(),
            })?;
            let yf: Vec<f64> = keep.iter().map(|&i| f[i]).collect();
            let scale = yf.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
            blocks.push(Block {
                run: index,
                force: true,
                y: yf,
                sigma: 0.01 * scale,
            });
        }
        prepared.push(PreparedRun {
            name: run.name.clone(),
            times,
            load_n: run.load_n,
            kind: run.kind,
            duration,
        });
    }
    Ok((prepared, blocks, windows))
}

/// Internal starting parameters, the starting values in SI by parameter, and the
/// scale of the interfacial stresses (Pa).
type StartingPoint = (Vec<f64>, Vec<(Parameter, f64)>, f64);

/// The starting point: an indentation run's own fit, else the options, else the
/// PDMA film; the edge band and friction parameters from the options and the law.
fn starting_point(
    runs: &[CampaignRun],
    options: &CampaignOptions,
    friction: &InterfacialFit,
    any_force: bool,
    blocks: &[Block],
    label: &str,
) -> Result<StartingPoint, FitError> {
    // starting values: an indentation run's own fit, else the options, else PDMA
    let pdma = Film::pdma();
    let mut start = (pdma.modulus_pa(), pdma.mobility_m4_per_n_s());
    if let Some(run) = runs.iter().find(|r| r.kind == RunKind::Indentation) {
        let fit = super::fit_indentation(
            &run.series,
            &super::IndentationOptions {
                thickness_m: options.thickness_m,
                probe_radius_m: options.probe_radius_m,
                load_n: run.load_n,
                fit_time_offset: false,
            },
        );
        if let Ok(fit) = fit {
            if let (Some(e), Some(k)) = (
                fit.estimate(Parameter::Modulus),
                fit.estimate(Parameter::Mobility),
            ) {
                start = (e.value, k.value);
            }
        }
    }
    let start = (
        options.start_modulus_pa.unwrap_or(start.0),
        options.start_mobility_m4_per_n_s.unwrap_or(start.1),
    );
    let mut q0 = vec![start.0.ln(), start.1.ln()];
    let mut start_values = vec![
        (Parameter::Modulus, start.0),
        (Parameter::Mobility, start.1),
    ];
    if options.fit_edge_band {
        let Some(EdgeCriterion { band, .. }) = options.model.edge() else {
            return Err(FitError::Input {
                file: label.to_string(),
                message: format!("the {} model has no edge band to fit", options.model.name()),
            });
        };
        q0.push(positive("edge band", band)?.ln());
        start_values.push((Parameter::EdgeBand, band));
    }
    if any_force {
        q0.push(friction.law.prefactor.max(1e-6).ln());
        start_values.push((Parameter::FrictionPrefactor, friction.law.prefactor));
    }
    // a stress scale from the data: the largest friction over the largest area
    let stress_scale = blocks
        .iter()
        .filter(|b| b.force)
        .map(|b| {
            let a = blocks
                .iter()
                .find(|a| a.run == b.run && !a.force)
                .map_or(0.0, |a| a.y.iter().fold(0.0f64, |m, v| m.max(v.abs())));
            let f = b.y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            f / (std::f64::consts::PI * a * a).max(1e-300)
        })
        .fold(0.0f64, f64::max);
    let stress_scale = if stress_scale.is_finite() && stress_scale > 0.0 {
        stress_scale
    } else {
        1e6
    };
    if friction.fit_stress {
        q0.push(friction.law.stress_pa / stress_scale);
        start_values.push((Parameter::InterfacialStress, friction.law.stress_pa));
    }
    if friction.fit_log_slope {
        q0.push(friction.law.log_slope_pa / stress_scale);
        start_values.push((Parameter::InterfacialLogSlope, friction.law.log_slope_pa));
    }
    Ok((q0, start_values, stress_scale))
}

/// Which parameters a campaign fit has, in the order of its internal vector:
/// `ln E`, `ln κ`, then `ln w̄`, `ln c`, `τ_0/S`, `β/S` where fitted.
#[derive(Debug, Clone, Copy)]
struct Layout {
    edge_band: bool,
    force: bool,
    stress: bool,
    log_slope: bool,
    /// `S`, the scale of the interfacial stresses, Pa.
    stress_scale: f64,
}

impl Layout {
    /// The parameters' names, for the optimizer's reports.
    fn names(&self) -> Vec<&'static str> {
        let mut names = vec!["E", "kappa"];
        for (fitted, name) in [
            (self.edge_band, "edge band"),
            (self.force, "friction prefactor"),
            (self.stress, "tau_0"),
            (self.log_slope, "beta"),
        ] {
            if fitted {
                names.push(name);
            }
        }
        names
    }

    /// The internal parameters `q` in SI, for messages.
    fn display(&self, q: &[f64]) -> String {
        let mut s = format!(
            "E = {:.6e} Pa, kappa = {:.6e} m^4/(N s)",
            q[0].exp(),
            q[1].exp()
        );
        let mut k = 2;
        if self.edge_band {
            s += &format!(", edge band = {:.4e}", q[k].exp());
            k += 1;
        }
        if self.force {
            s += &format!(", friction prefactor = {:.6}", q[k].exp());
            k += 1;
        }
        if self.stress {
            s += &format!(", tau_0 = {:.6e} Pa", q[k] * self.stress_scale);
            k += 1;
        }
        if self.log_slope {
            s += &format!(", beta = {:.6e} Pa", q[k] * self.stress_scale);
        }
        s
    }
}

/// The estimates in SI with their standard errors (delta method), and derived
/// `a0` and `τ` at the first run's load, with the covariance.
fn estimates_at(
    problem: &CampaignProblem<'_>,
    sol: &super::core::Solution,
    n_params: usize,
    runs: &[CampaignRun],
) -> Result<(Vec<super::Estimate>, Vec<Vec<f64>>), FitError> {
    let (options, friction) = (problem.options, &problem.friction);
    let stress_scale = problem.stress_scale;
    let any_force = problem.any_force;
    let p = problem.unpack(&sol.q);
    let g = |v: &[(usize, f64)]| {
        let mut g = vec![0.0; n_params];
        for &(i, x) in v {
            g[i] = x;
        }
        g
    };
    let mut estimates = EstimateSet::new(sol);
    estimates.push(Parameter::Modulus, p.modulus, &g(&[(0, p.modulus)]), true);
    estimates.push(
        Parameter::Mobility,
        p.mobility,
        &g(&[(1, p.mobility)]),
        true,
    );
    let mut k = 2;
    if let Some(w) = p.edge_band {
        estimates.push(Parameter::EdgeBand, w, &g(&[(k, w)]), true);
        k += 1;
    }
    // c (log-parametrized), then τ_0 and β (linear, in units of the stress scale)
    let friction_estimates = [
        (
            any_force,
            Parameter::FrictionPrefactor,
            p.prefactor,
            p.prefactor,
        ),
        (
            friction.fit_stress,
            Parameter::InterfacialStress,
            p.law.stress_pa,
            stress_scale,
        ),
        (
            friction.fit_log_slope,
            Parameter::InterfacialLogSlope,
            p.law.log_slope_pa,
            stress_scale,
        ),
    ];
    for (fitted, parameter, value, derivative) in friction_estimates {
        if fitted {
            estimates.push(parameter, value, &g(&[(k, derivative)]), true);
            k += 1;
        }
    }
    // a0 and τ at the first run's load: ln a0 = −¼ ln E + const, ln τ = 2 ln a0 − ln κ − ln E + const
    let film = Film::new(options.thickness_m, p.modulus, p.mobility)?;
    let scales = ContactSetup::new(film, options.probe_radius_m, runs[0].load_n)?.scales();
    estimates.push(
        Parameter::A0,
        scales.a0_m,
        &g(&[(0, -0.25 * scales.a0_m)]),
        false,
    );
    estimates.push(
        Parameter::Tau,
        scales.tau_s,
        &g(&[(0, -1.5 * scales.tau_s), (1, -scales.tau_s)]),
        false,
    );
    let (estimates, covariance) = estimates.finish();

    Ok((estimates, covariance))
}

/// A solved campaign fit, for its report.
struct Fitted<'a, 'b> {
    problem: &'a CampaignProblem<'b>,
    sol: &'a super::core::Solution,
    /// Iterations and evaluations of the first (scale-weighted) solve.
    first_counts: (usize, usize),
    /// Residuals per block at the optimum (model − data, unweighted).
    blocks_res: &'a [Vec<f64>],
    fitting_interfacial: bool,
}

impl Fitted<'_, '_> {
    /// The report: residual rows and summaries per run, the extras of the friction
    /// law, the optimizer's summary and the context.
    fn report(
        &self,
        runs: &[CampaignRun],
        estimates: Vec<super::Estimate>,
        covariance: Vec<Vec<f64>>,
        (start_values, windows): (Vec<(Parameter, f64)>, Vec<DataWindow>),
        inputs: ModelFitInputs,
    ) -> FitReport {
        let (problem, sol, blocks_res) = (self.problem, self.sol, self.blocks_res);
        let (any_force, fitting_interfacial) = (problem.any_force, self.fitting_interfacial);
        let mut residual_rows = Vec::new();
        let mut run_summaries = Vec::new();
        let (mut a_obs, mut a_res, mut f_res) = (Vec::new(), Vec::new(), Vec::new());
        for (b, r) in problem.blocks.iter().zip(blocks_res) {
            let run = &runs[b.run];
            let quantity = if b.force { "ft_n" } else { "a_m" };
            // residual = observed − fitted
            let res: Vec<f64> = r.iter().map(|v| -v).collect();
            for ((t, y), e) in problem.runs[b.run].times.iter().zip(&b.y).zip(&res) {
                let x = match run.kind {
                    RunKind::Indentation => *t,
                    RunKind::Sliding { static_time_s, .. } => t - static_time_s,
                };
                residual_rows.push(ResidualRow {
                    run: run.name.clone(),
                    quantity: quantity.into(),
                    x,
                    observed: *y,
                    fitted: y - e,
                    residual: *e,
                });
            }
            run_summaries.push(RunResidual {
                run: run.name.clone(),
                kind: match run.kind {
                    RunKind::Indentation => "indentation".into(),
                    RunKind::Sliding { .. } => "sliding".into(),
                },
                quantity: quantity.into(),
                points: b.y.len(),
                rms_residual: rms(&res),
                r_squared: r_squared(&b.y, &res),
            });
            if b.force {
                f_res.extend(res);
            } else {
                a_obs.extend(b.y.iter().copied());
                a_res.extend(res);
            }
        }
        let mut extra = BTreeMap::new();
        if any_force {
            extra.insert("rms_residual_force_n".into(), Extra::Number(rms(&f_res)));
        }
        extra.insert("runs_count".into(), Extra::Number(runs.len() as f64));
        let mut warnings = Vec::new();
        if fitting_interfacial {
            interfacial_extras(
                &estimates,
                &covariance,
                problem,
                &sol.q,
                &mut extra,
                &mut warnings,
            );
        }
        let summary = FitSummary {
            iterations: self.first_counts.0 + sol.iterations,
            evaluations: self.first_counts.1 + sol.evaluations,
            r_squared: r_squared(&a_obs, &a_res),
            ..sol.summary(&a_obs, &a_res)
        };
        FitReport {
            fit: if runs.len() == 1 {
                "sliding"
            } else {
                "campaign"
            }
            .into(),
            estimates,
            rms_residual: rms(&a_res),
            rms_unit_key: "m".into(),
            summary,
            extra,
            runs: run_summaries,
            residuals: residual_rows,
            warnings,
            details: FitDetails {
                covariance,
                start: start_values,
                windows,
            },
            context: FitContext {
                inputs: FitInputs::Model(Box::new(inputs)),
                data: runs.iter().map(|r| DataSource::of(&r.series)).collect(),
            },
        }
    }
}

/// With `τ_0` fitted, a fit that fails or wanders off is most often one whose data
/// hold too little of the transient to tell `c` from `τ_0`: say so.
fn interfacial_hint(error: FitError, friction: &InterfacialFit) -> FitError {
    if !friction.fit_stress {
        return error;
    }
    const HINT: &str = "with tau_0 fitted this often means that the friction data hold too \
                        little of the sliding transient to tell c from tau_0 (MODEL.md \
                        section 11): fit a record from the start of sliding, or hold tau_0 \
                        fixed";
    match error {
        FitError::Model { run, reason, state } => FitError::Model {
            run,
            reason: format!("{reason}; {HINT}"),
            state,
        },
        FitError::NotConverged {
            reason,
            iterations,
            evaluations,
            state,
        } => FitError::NotConverged {
            reason: format!("{reason}; {HINT}"),
            iterations,
            evaluations,
            state,
        },
        other => other,
    }
}

/// Correlations of `c` with `τ_0` and `β` (and of `τ_0` with `β`), the interfacial
/// share of the fitted friction over all force data, and a warning where the
/// fitted `τ_i` is negative at a run's velocity.
fn interfacial_extras(
    estimates: &[super::Estimate],
    covariance: &[Vec<f64>],
    problem: &CampaignProblem<'_>,
    q: &[f64],
    extra: &mut BTreeMap<String, Extra>,
    warnings: &mut Vec<String>,
) {
    let index = |p: Parameter| estimates.iter().position(|e| e.parameter == p);
    let pairs = [
        (
            Parameter::FrictionPrefactor,
            Parameter::InterfacialStress,
            "correlation_c_tau_0",
        ),
        (
            Parameter::FrictionPrefactor,
            Parameter::InterfacialLogSlope,
            "correlation_c_beta",
        ),
        (
            Parameter::InterfacialStress,
            Parameter::InterfacialLogSlope,
            "correlation_tau_0_beta",
        ),
    ];
    for (a, b, key) in pairs {
        if let (Some(i), Some(j)) = (index(a), index(b)) {
            let d = (covariance[i][i] * covariance[j][j]).sqrt();
            if d > 0.0 {
                extra.insert(key.into(), Extra::Number(covariance[i][j] / d));
            }
        }
    }
    let p = problem.unpack(q);
    let Ok(sims) = problem.simulate_memo(&p) else {
        return;
    };
    let (mut interfacial, mut total) = (0.0, 0.0);
    for b in problem.blocks.iter().filter(|b| b.force) {
        let r = &sims[b.run];
        let stress = p.law.stress_at(r.velocity);
        if stress < 0.0 {
            let w = format!(
                "{}: the fitted interfacial stress is negative at v = {:e} m/s (tau_i = {:.4e} Pa)",
                problem.runs[b.run].name, r.velocity, stress
            );
            if !warnings.contains(&w) {
                warnings.push(w);
            }
        }
        for (f, area) in r.ft_poro.iter().zip(&r.area) {
            interfacial += area * stress;
            total += f * p.prefactor + area * stress;
        }
    }
    if total != 0.0 {
        extra.insert(
            "interfacial_share".into(),
            Extra::Number(interfacial / total),
        );
    }
    extra.insert(
        "interfacial_reference_velocity_m_per_s".into(),
        Extra::Number(p.law.reference_velocity_m_per_s),
    );
}
