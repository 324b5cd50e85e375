//! Fitting the film's modulus `E` and mobility `κ` (optionally the edge band `w̄`
//! and a friction prefactor) to sliding runs with the numerical model of MODEL.md
//! §7 driven by the static-then-slide protocol of §8, and to mixed campaigns of
//! indentation (closed form, §5) and sliding runs with one set of film parameters.
//!
//! Each (run, quantity) block of residuals is weighted by its noise level: a first
//! solve uses `1 %` of the block's largest value, a second one — started from the
//! first optimum — the RMS residual of the block found by the first. The reported
//! covariance is that of the second solve.

use std::collections::BTreeMap;
use std::sync::Arc;

use rayon::prelude::*;
use serde::Serialize;

use super::core::{r_squared, rms, solve, EstimateSet, FitSummary, ResidualRow, Residuals};
use super::{
    DataSource, DataWindow, Extra, FitContext, FitDetails, FitError, FitInputs, FitReport,
    Parameter,
};
use crate::context::ModelSettings;
use crate::data::{require_points, Series};
use crate::dynamics::protocol::Protocol;
use crate::dynamics::transient::IntegratorConfig;
use crate::free::{FreeConfig, FreeModel};
use crate::interfacial::InterfacialFriction;
use crate::interrupt::Interrupt;
use crate::model::ContactModel;
use crate::numerical::{EdgeScope, NumericalConfig, NumericalModel};
use crate::physics::circular::indentation_radius;
use crate::physics::parameters::{positive, ContactSetup, Film};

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
    /// Fit the edge band `w̄` of the numerical model (start: `numerical.edge_band`).
    pub fit_edge_band: bool,
    /// The numerical model's configuration (its edge band and scope also set the
    /// free line's).
    pub numerical: NumericalConfig,
    /// Fit with the free contact line (MODEL.md §10) instead of the SI model: its
    /// line resolution (`edge_band` and `edge_scope` come from `numerical`). `None`
    /// (the default): the SI model.
    pub free_line: Option<FreeConfig>,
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
            numerical: NumericalConfig::default(),
            free_line: None,
            interrupt: Interrupt::default(),
        }
    }
}

/// The contact model a fit simulates its sliding runs with, built once per fit.
#[derive(Clone)]
enum FitModel {
    /// The SI model (MODEL.md §7).
    Numerical(Arc<NumericalModel>),
    /// The free contact line (MODEL.md §10).
    Free(Arc<FreeModel>),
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
    /// Whether the edge band is fitted (from `model.edge_band`).
    pub fit_edge_band: bool,
    /// The contact model of the sliding runs and its settings.
    pub model: ModelSettings,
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
    fn of(
        runs: &[CampaignRun],
        options: &CampaignOptions,
        friction: &InterfacialFit,
        model: &FitModel,
    ) -> Self {
        ModelFitInputs {
            thickness_m: options.thickness_m,
            probe_radius_m: options.probe_radius_m,
            start_modulus_pa: options.start_modulus_pa,
            start_mobility_m4_per_n_s: options.start_mobility_m4_per_n_s,
            fit_edge_band: options.fit_edge_band,
            model: match model {
                FitModel::Numerical(m) => ModelSettings::Numerical(m.config().clone()),
                FitModel::Free(m) => ModelSettings::Free(m.config().clone()),
            },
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

impl FitModel {
    fn new(options: &CampaignOptions) -> Result<Self, String> {
        Ok(match &options.free_line {
            None => FitModel::Numerical(Arc::new(
                NumericalModel::new(options.numerical.clone())
                    .map_err(|e| format!("numerical model: {e}"))?,
            )),
            Some(line) => FitModel::Free(Arc::new(
                FreeModel::new(FreeConfig {
                    edge_band: options.numerical.edge_band,
                    edge_scope: options.numerical.edge_scope,
                    ..line.clone()
                })
                .map_err(|e| format!("free-line model: {e}"))?,
            )),
        })
    }

    /// The model, or the same discretization with another edge band (the SI
    /// model's ζ table is shared).
    fn with_band(
        &self,
        band: Option<f64>,
        scope: EdgeScope,
    ) -> Result<Arc<dyn ContactModel>, String> {
        Ok(match (self, band) {
            (FitModel::Numerical(m), None) => m.clone(),
            (FitModel::Free(m), None) => m.clone(),
            (FitModel::Numerical(m), Some(w)) => {
                Arc::new(m.with_edge(w, scope).map_err(|e| e.to_string())?)
            }
            (FitModel::Free(m), Some(w)) => {
                Arc::new(m.with_edge(w, scope).map_err(|e| e.to_string())?)
            }
        })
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
#[derive(Debug, Clone, PartialEq, Serialize)]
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

struct Block {
    run: usize,
    force: bool,
    y: Vec<f64>,
    sigma: f64,
}

struct PreparedRun {
    name: String,
    times: Vec<f64>,
    load_n: f64,
    kind: RunKind,
    duration: f64,
}

struct CampaignProblem<'a> {
    runs: Vec<PreparedRun>,
    blocks: Vec<Block>,
    options: &'a CampaignOptions,
    shared_model: FitModel,
    any_force: bool,
    progress: &'a (dyn Fn() + Sync),
    /// Why the model could not be evaluated at the last parameters where it failed
    /// (the first failing run in run order, so the same whatever the threads): what
    /// the fit reports instead of "the model could not be evaluated".
    last_failure: std::sync::Mutex<Option<ModelFailure>>,
    /// The friction law: fixed values, starting values, what is fitted.
    friction: InterfacialFit,
    /// Scale of the internal interfacial parameters, Pa (`τ_0 = S q`).
    stress_scale: f64,
    /// The last simulations, keyed by the bits of `(E, κ, w̄)`: `c`, `τ_0` and `β`
    /// do not change them (a pure memo within one fit: the same numbers, fewer runs).
    memo: std::sync::Mutex<Vec<(SimulationKey, Arc<Vec<RunSimulation>>)>>,
}

/// Model values of one run: radii and friction forces at its times (SI).
type RunValues = (Vec<f64>, Vec<f64>);

/// The bits of the parameters a simulation depends on.
type SimulationKey = (u64, u64, Option<u64>);

/// One run simulated: radii, poroelastic friction (prefactor 1) and contact areas at
/// its times (SI), and its sliding velocity.
#[derive(Debug, Clone)]
struct RunSimulation {
    a: Vec<f64>,
    ft_poro: Vec<f64>,
    area: Vec<f64>,
    velocity: f64,
}

/// Simulations kept by the memo (a Jacobian's columns share one base point).
const MEMO_SIZE: usize = 4;

/// A run the model could not simulate, and why.
#[derive(Debug, Clone)]
struct ModelFailure {
    run: String,
    reason: String,
}

struct Params {
    modulus: f64,
    mobility: f64,
    edge_band: Option<f64>,
    prefactor: f64,
    /// The friction law at these parameters (its `c` is `prefactor`).
    law: InterfacialFriction,
}

impl CampaignProblem<'_> {
    fn unpack(&self, q: &[f64]) -> Params {
        let mut k = 2;
        let edge_band = self.options.fit_edge_band.then(|| {
            k += 1;
            q[k - 1].exp()
        });
        let prefactor = if self.any_force { q[k].exp() } else { 1.0 };
        k += usize::from(self.any_force);
        let mut law = self.friction.law;
        law.prefactor = prefactor;
        if self.friction.fit_stress {
            law.stress_pa = self.stress_scale * q[k];
            k += 1;
        }
        if self.friction.fit_log_slope {
            law.log_slope_pa = self.stress_scale * q[k];
        }
        Params {
            modulus: q[0].exp(),
            mobility: q[1].exp(),
            edge_band,
            prefactor,
            law,
        }
    }

    /// Model `(a, Ft)` of every run, or `None` after recording why it failed.
    fn evaluate(&self, q: &[f64]) -> Option<Vec<RunValues>> {
        let outcome = self.try_evaluate(q);
        match outcome {
            Ok(values) => Some(values),
            Err(failure) => {
                if let Ok(mut slot) = self.last_failure.lock() {
                    *slot = Some(failure);
                }
                None
            }
        }
    }

    fn try_evaluate(&self, q: &[f64]) -> Result<Vec<RunValues>, ModelFailure> {
        let p = self.unpack(q);
        let runs = self.simulate_memo(&p)?;
        // Ft = c Ft_poro + A τ_i(v) (MODEL.md §11); by default A · 0 adds nothing
        Ok(runs
            .iter()
            .map(|r| {
                let stress = p.law.stress_at(r.velocity);
                let ft = r
                    .ft_poro
                    .iter()
                    .zip(&r.area)
                    .map(|(f, area)| f * p.prefactor + area * stress)
                    .collect();
                (r.a.clone(), ft)
            })
            .collect())
    }

    /// The simulations at `p`'s film parameters, from the memo when they were run.
    fn simulate_memo(&self, p: &Params) -> Result<Arc<Vec<RunSimulation>>, ModelFailure> {
        let key = (
            p.modulus.to_bits(),
            p.mobility.to_bits(),
            p.edge_band.map(f64::to_bits),
        );
        let hit = self
            .memo
            .lock()
            .ok()
            .and_then(|memo| memo.iter().find(|(k, _)| *k == key).map(|(_, v)| v.clone()));
        if let Some(runs) = hit {
            for _ in &self.runs {
                (self.progress)();
            }
            return Ok(runs);
        }
        let runs = Arc::new(self.simulate(p)?);
        if let Ok(mut memo) = self.memo.lock() {
            if memo.len() >= MEMO_SIZE {
                memo.remove(0);
            }
            memo.push((key, runs.clone()));
        }
        Ok(runs)
    }

    fn simulate(&self, p: &Params) -> Result<Vec<RunSimulation>, ModelFailure> {
        let all = |reason: String| ModelFailure {
            run: "all runs".into(),
            reason,
        };
        let interrupted = || ModelFailure {
            run: "all runs".into(),
            reason: "interrupted".into(),
        };
        if self.options.interrupt.is_triggered() {
            return Err(interrupted());
        }
        let film = Film::new(self.options.thickness_m, p.modulus, p.mobility)
            .map_err(|e| all(e.to_string()))?;
        let model = self
            .shared_model
            .with_band(p.edge_band, self.options.numerical.edge_scope)
            .map_err(all)?;
        self.runs
            .par_iter()
            .map(|run| {
                let failed = |reason: String| ModelFailure {
                    run: run.name.clone(),
                    reason,
                };
                if self.options.interrupt.is_triggered() {
                    return Err(interrupted());
                }
                let setup = ContactSetup::new(film, self.options.probe_radius_m, run.load_n)
                    .map_err(|e| failed(e.to_string()))?;
                let out = match run.kind {
                    RunKind::Indentation => {
                        let s = setup.scales();
                        let a = run
                            .times
                            .iter()
                            .map(|t| {
                                indentation_radius((t / s.tau_s).max(0.0))
                                    .map(|abar| s.a0_m * abar)
                                    .map_err(|e| failed(e.to_string()))
                            })
                            .collect::<Result<Vec<f64>, _>>()?;
                        RunSimulation {
                            a,
                            ft_poro: Vec::new(),
                            area: Vec::new(),
                            velocity: 0.0,
                        }
                    }
                    RunKind::Sliding {
                        velocity_m_per_s,
                        static_time_s,
                    } => {
                        let protocol = Protocol::static_then_slide(
                            setup,
                            static_time_s,
                            velocity_m_per_s,
                            run.duration,
                        );
                        let report = protocol
                            .simulate(model.as_ref(), &run.times, &IntegratorConfig::default())
                            .map_err(|e| failed(e.to_string()))?;
                        RunSimulation {
                            a: report.samples.iter().map(|s| s.a_m).collect(),
                            ft_poro: report.samples.iter().map(|s| s.ft_n).collect(),
                            area: report.samples.iter().map(|s| s.contact_area_m2).collect(),
                            velocity: velocity_m_per_s,
                        }
                    }
                };
                (self.progress)();
                Ok(out)
            })
            .collect()
    }

    /// An optimizer error, with the model's own reason when the model failed
    /// ([`FitError::Interrupted`] once the caller's token is triggered).
    fn explain(&self, error: FitError) -> FitError {
        if self.options.interrupt.is_triggered() {
            return FitError::Interrupted;
        }
        let failure = self.last_failure.lock().ok().and_then(|f| f.clone());
        match (error, failure) {
            (FitError::BadStart { state }, Some(f))
            | (FitError::NotConverged { state, .. }, Some(f)) => FitError::Model {
                run: f.run,
                reason: f.reason,
                state,
            },
            (error, _) => error,
        }
    }

    /// The weighted linear least-squares problem of the force data in `c`, `τ_0`
    /// (and `β`) at fixed film parameters: the columns `Ft_poro/σ`, `A/σ` (and
    /// `A ln(v/v_ref)/σ`), the right-hand side (data minus any fixed `β` term, over
    /// `σ`) and the model's radii at those points.
    fn force_design(
        &self,
        p: &Params,
        sims: &[RunSimulation],
    ) -> (Vec<Vec<f64>>, Vec<f64>, Vec<f64>) {
        let mut columns: Vec<Vec<f64>> =
            vec![Vec::new(); 2 + usize::from(self.friction.fit_log_slope)];
        let (mut rhs, mut radius) = (Vec::new(), Vec::new());
        // the interfacial stress not fitted: a fixed β ln(v/v_ref)
        let mut fixed = p.law;
        fixed.stress_pa = 0.0;
        if self.friction.fit_log_slope {
            fixed.log_slope_pa = 0.0;
        }
        for b in self.blocks.iter().filter(|b| b.force) {
            let r = &sims[b.run];
            let log_v = (r.velocity / p.law.reference_velocity_m_per_s).ln();
            let fixed_stress = fixed.stress_at(r.velocity);
            for (((f, area), a), y) in r.ft_poro.iter().zip(&r.area).zip(&r.a).zip(&b.y) {
                columns[0].push(f / b.sigma);
                columns[1].push(area / b.sigma);
                if let Some(c) = columns.get_mut(2) {
                    c.push(area * log_v / b.sigma);
                }
                rhs.push((y - area * fixed_stress) / b.sigma);
                radius.push(*a);
            }
        }
        (columns, rhs, radius)
    }

    /// Start `c`, `τ_0` (and `β`) at their linear least-squares values for the
    /// starting film parameters (they enter `Ft` linearly), so that the optimizer
    /// does not have to walk along their weakly determined combination; unchanged
    /// where that solution has `c ≤ 0` or is not finite.
    fn linear_start(&self, q: &mut [f64]) {
        let p = self.unpack(q);
        let Ok(sims) = self.simulate_memo(&p) else {
            return;
        };
        let (columns, rhs, _) = self.force_design(&p, &sims);
        let m = nalgebra::DMatrix::from_fn(rhs.len(), columns.len(), |i, j| columns[j][i]);
        let Ok(x) = m
            .svd(true, true)
            .solve(&nalgebra::DVector::from_vec(rhs), 1e-12)
        else {
            return;
        };
        if !(x.iter().all(|v| v.is_finite()) && x[0] > 0.0) {
            return;
        }
        let k = 2 + usize::from(self.options.fit_edge_band);
        q[k] = x[0].ln();
        q[k + 1] = x[1] / self.stress_scale;
        if self.friction.fit_log_slope {
            q[k + 2] = x[2] / self.stress_scale;
        }
    }

    /// `c` and `τ_0` (and `β`) are told apart only where the radius changes:
    /// refuse force data on which their weighted columns `c Ft_poro`, `A` (and
    /// `A ln(v/v_ref)`) are parallel, e.g. a steady-state file.
    fn check_separable(&self, q: &[f64]) -> Result<(), FitError> {
        let p = self.unpack(q);
        let Ok(sims) = self.simulate_memo(&p) else {
            return Ok(()); // the solve reports why the model fails
        };
        let (columns, _, radius) = self.force_design(&p, &sims);
        let n = columns[0].len();
        let m = nalgebra::DMatrix::from_fn(n, columns.len(), |i, j| {
            let norm = columns[j].iter().map(|v| v * v).sum::<f64>().sqrt();
            columns[j][i] / norm.max(1e-300)
        });
        let sigma = m.singular_values();
        let (smin, smax) = (sigma.min(), sigma.max());
        if smin.is_nan() || smin <= SEPARATION_TOLERANCE * smax {
            let (lo, hi) = radius
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(l, h), a| (l.min(*a), h.max(*a)));
            let names = if self.friction.fit_log_slope {
                "c, tau_0 and beta"
            } else {
                "c and tau_0"
            };
            return Err(FitError::NotIdentifiable {
                state: format!(
                    "E = {:.6e} Pa, kappa = {:.6e} m^4/(N s)",
                    p.modulus, p.mobility
                ),
                detail: format!(
                    "{names} cannot be told apart by these friction data: over them the \
                     model's contact radius changes by {:.1e} (relative), so c Ft_poro \
                     (~ a^9/2) and A tau_i (~ a^2) have the same shape (smallest singular \
                     value {:.1e} of the largest); fit data that contain the sliding \
                     transient, or hold tau_0 fixed (MODEL.md section 11)",
                    (hi - lo) / hi.max(1e-300),
                    smin / smax.max(1e-300)
                ),
            });
        }
        Ok(())
    }

    fn split(&self, q: &[f64]) -> Option<Vec<Vec<f64>>> {
        let model = self.evaluate(q)?;
        Some(
            self.blocks
                .iter()
                .map(|b| {
                    let (a, f) = &model[b.run];
                    let m = if b.force { f } else { a };
                    m.iter().zip(&b.y).map(|(m, y)| m - y).collect()
                })
                .collect(),
        )
    }
}

impl Residuals for CampaignProblem<'_> {
    fn residuals(&self, q: &[f64]) -> Option<Vec<f64>> {
        let blocks = self.split(q)?;
        Some(
            blocks
                .iter()
                .zip(&self.blocks)
                .flat_map(|(r, b)| r.iter().map(move |v| v / b.sigma))
                .collect(),
        )
    }

    fn step(&self) -> f64 {
        1e-5
    }
}

/// Fit one set of film parameters (`E`, `κ`, optionally `w̄` and a friction
/// prefactor shared by all runs with force data) to every run at once: indentation
/// runs with the closed form of MODEL.md §5, sliding runs with the numerical model
/// (§7) under the static-then-slide protocol (§8). `progress` is called once per
/// run evaluated. Once `options.interrupt` is triggered the fit stops before the
/// next run's simulation and returns [`FitError::Interrupted`].
pub fn fit_campaign(
    runs: &[CampaignRun],
    options: &CampaignOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<FitReport, FitError> {
    fit_campaign_with_friction(runs, options, &InterfacialFit::default(), progress)
}

/// Smallest singular value, relative to the largest, of the unit-normalized force
/// columns of `c`, `τ_0` (and `β`) below which they are declared inseparable: the
/// relative change of `a^{5/2}` (the ratio of the two terms' shapes) over the data
/// is then below about 1e-4, far below any measured transient.
const SEPARATION_TOLERANCE: f64 = 1e-4;

/// [`fit_campaign`] with the friction law of MODEL.md §11,
/// `Ft = c · Ft_poro + A τ_i(v)`, `τ_i(v) = τ_0 + β ln(v/v_ref)`: `friction` fixes
/// `τ_0`, `β` and `v_ref` or fits `τ_0` (one run with a transient suffices) and `β`
/// (force data at two velocities or more). Reports `tau_0`, `beta` with their
/// standard errors and intervals, their correlations with `c`
/// (`correlation_c_tau_0`, …) and the interfacial share of the fitted friction.
/// Force data without a transient (a steady-state file) cannot tell `c` from `τ_0`:
/// [`FitError::NotIdentifiable`]. With the default (`InterfacialFit::default()`)
/// the report is that of [`fit_campaign`], bit for bit.
pub fn fit_campaign_with_friction(
    runs: &[CampaignRun],
    options: &CampaignOptions,
    friction: &InterfacialFit,
    progress: &(dyn Fn() + Sync),
) -> Result<FitReport, FitError> {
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
    let n_params = 2
        + usize::from(options.fit_edge_band)
        + usize::from(any_force)
        + usize::from(friction.fit_stress)
        + usize::from(friction.fit_log_slope);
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
    let total: usize = blocks.iter().map(|b| b.y.len()).sum();
    let label = runs
        .iter()
        .map(|r| r.name.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    require_points(&label, total, n_params)?;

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
        q0.push(positive("edge band", options.numerical.edge_band)?.ln());
        start_values.push((Parameter::EdgeBand, options.numerical.edge_band));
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
    let shared_model = FitModel::new(options).map_err(|message| FitError::Input {
        file: label.clone(),
        message,
    })?;
    let inputs = ModelFitInputs::of(runs, options, friction, &shared_model);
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
    let fe = options.fit_edge_band;
    let (fs, fb) = (friction.fit_stress, friction.fit_log_slope);
    let display = move |q: &[f64]| {
        let mut s = format!(
            "E = {:.6e} Pa, kappa = {:.6e} m^4/(N s)",
            q[0].exp(),
            q[1].exp()
        );
        let mut k = 2;
        if fe {
            s += &format!(", edge band = {:.4e}", q[k].exp());
            k += 1;
        }
        if any_force {
            s += &format!(", friction prefactor = {:.6}", q[k].exp());
            k += 1;
        }
        if fs {
            s += &format!(", tau_0 = {:.6e} Pa", q[k] * stress_scale);
            k += 1;
        }
        if fb {
            s += &format!(", beta = {:.6e} Pa", q[k] * stress_scale);
        }
        s
    };
    let mut names = vec!["E", "kappa"];
    if fe {
        names.push("edge band");
    }
    if any_force {
        names.push("friction prefactor");
    }
    if fs {
        names.push("tau_0");
    }
    if fb {
        names.push("beta");
    }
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

    let p = problem.unpack(&sol.q);
    let g = |v: &[(usize, f64)]| {
        let mut g = vec![0.0; n_params];
        for &(i, x) in v {
            g[i] = x;
        }
        g
    };
    let mut estimates = EstimateSet::new(&sol);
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

    let mut residual_rows = Vec::new();
    let mut run_summaries = Vec::new();
    let (mut a_obs, mut a_res, mut f_res) = (Vec::new(), Vec::new(), Vec::new());
    for (b, r) in problem.blocks.iter().zip(&blocks_res) {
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
            &problem,
            &sol.q,
            &mut extra,
            &mut warnings,
        );
    }
    let summary = FitSummary {
        iterations: first.iterations + sol.iterations,
        evaluations: first.evaluations + sol.evaluations,
        r_squared: r_squared(&a_obs, &a_res),
        ..sol.summary(&a_obs, &a_res)
    };
    Ok(FitReport {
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
    })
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
