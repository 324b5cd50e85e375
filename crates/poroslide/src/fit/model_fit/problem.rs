//! The campaign fit's least-squares problem: the runs and residual blocks, the
//! simulations at given film parameters (memoized within one fit), the linear
//! friction parameters' start and their separability.

use super::*;
use crate::physics::edge::EdgeCriterion;

pub(super) struct Block {
    pub(super) run: usize,
    pub(super) force: bool,
    pub(super) y: Vec<f64>,
    pub(super) sigma: f64,
}

pub(super) struct PreparedRun {
    pub(super) name: String,
    pub(super) times: Vec<f64>,
    pub(super) load_n: f64,
    pub(super) kind: RunKind,
    pub(super) duration: f64,
}

pub(super) struct CampaignProblem<'a> {
    pub(super) runs: Vec<PreparedRun>,
    pub(super) blocks: Vec<Block>,
    pub(super) options: &'a CampaignOptions,
    pub(super) shared_model: Arc<dyn ContactModel>,
    pub(super) any_force: bool,
    pub(super) progress: &'a (dyn Fn() + Sync),
    /// Why the model could not be evaluated at the last parameters where it failed
    /// (the first failing run in run order, so the same whatever the threads): what
    /// the fit reports instead of "the model could not be evaluated".
    pub(super) last_failure: std::sync::Mutex<Option<ModelFailure>>,
    /// The friction law: fixed values, starting values, what is fitted.
    pub(super) friction: InterfacialFit,
    /// Scale of the internal interfacial parameters, Pa (`τ_0 = S q`).
    pub(super) stress_scale: f64,
    /// The last simulations, keyed by the bits of `(E, κ, w̄)`: `c`, `τ_0` and `β`
    /// do not change them (a pure memo within one fit: the same numbers, fewer runs).
    pub(super) memo: std::sync::Mutex<Vec<(SimulationKey, Arc<Vec<RunSimulation>>)>>,
}

/// Model values of one run: radii and friction forces at its times (SI).
pub(super) type RunValues = (Vec<f64>, Vec<f64>);

/// The bits of the parameters a simulation depends on.
pub(super) type SimulationKey = (u64, u64, Option<u64>);

/// One run simulated: radii, poroelastic friction (prefactor 1) and contact areas at
/// its times (SI), and its sliding velocity.
#[derive(Debug, Clone)]
pub(super) struct RunSimulation {
    pub(super) a: Vec<f64>,
    pub(super) ft_poro: Vec<f64>,
    pub(super) area: Vec<f64>,
    pub(super) velocity: f64,
}

/// Simulations kept by the memo (a Jacobian's columns share one base point).
pub(super) const MEMO_SIZE: usize = 4;

/// A run the model could not simulate, and why.
#[derive(Debug, Clone)]
pub(super) struct ModelFailure {
    pub(super) run: String,
    pub(super) reason: String,
}

pub(super) struct Params {
    pub(super) modulus: f64,
    pub(super) mobility: f64,
    pub(super) edge_band: Option<f64>,
    pub(super) prefactor: f64,
    /// The friction law at these parameters (its `c` is `prefactor`).
    pub(super) law: InterfacialFriction,
}

impl CampaignProblem<'_> {
    pub(super) fn unpack(&self, q: &[f64]) -> Params {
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
    pub(super) fn evaluate(&self, q: &[f64]) -> Option<Vec<RunValues>> {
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

    pub(super) fn try_evaluate(&self, q: &[f64]) -> Result<Vec<RunValues>, ModelFailure> {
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
    pub(super) fn simulate_memo(
        &self,
        p: &Params,
    ) -> Result<Arc<Vec<RunSimulation>>, ModelFailure> {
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

    pub(super) fn simulate(&self, p: &Params) -> Result<Vec<RunSimulation>, ModelFailure> {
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
        let model = match (p.edge_band, self.options.model.edge()) {
            (Some(band), Some(edge)) => self
                .shared_model
                .with_edge(EdgeCriterion { band, ..edge })
                .map_err(|e| all(e.to_string()))?,
            _ => self.shared_model.clone(),
        };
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
                        let series = protocol
                            .model_series(model.as_ref(), &run.times, &IntegratorConfig::default())
                            .map_err(|e| failed(e.to_string()))?;
                        RunSimulation {
                            a: series.a_m,
                            ft_poro: series.ft_n,
                            area: series.contact_area_m2,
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
    pub(super) fn explain(&self, error: FitError) -> FitError {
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
    pub(super) fn force_design(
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
    pub(super) fn linear_start(&self, q: &mut [f64]) {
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
    pub(super) fn check_separable(&self, q: &[f64]) -> Result<(), FitError> {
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

    pub(super) fn split(&self, q: &[f64]) -> Option<Vec<Vec<f64>>> {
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

/// Smallest singular value, relative to the largest, of the unit-normalized force
/// columns of `c`, `τ_0` (and `β`) below which they are declared inseparable: the
/// relative change of `a^{5/2}` (the ratio of the two terms' shapes) over the data
/// is then below about 1e-4, far below any measured transient.
pub(super) const SEPARATION_TOLERANCE: f64 = 1e-4;
