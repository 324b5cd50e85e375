//! Comparing contact models on the same data: every model fitted to the same runs
//! (a sliding or campaign fit, [`fit_campaign`]) and ranked by information criteria.
//!
//! The likelihood is Gaussian with one unknown noise variance per (run, quantity)
//! block, maximized over the variances: `−2 ln L = Σ_b n_b ln(RSS_b / n_b)` plus a
//! constant shared by every model. Hence `AIC = Σ_b n_b ln(RSS_b/n_b) + 2k` and
//! `BIC = Σ_b n_b ln(RSS_b/n_b) + k ln n`, `k` the fitted parameters (the block
//! variances are the same number for every model and drop out of the differences).
//! `χ²` weighs each block by the smallest noise level any model reaches on it
//! (`RSS_b,min / n_b`): a common yardstick, so that the `χ²` of different models can
//! be compared, not a goodness of fit in absolute terms.

use serde::Serialize;

use super::model_fit::{fit_campaign, CampaignOptions, CampaignRun, InterfacialFit};
use super::{Estimate, FitError, FitReport};
use crate::model::ModelSpec;

/// One model's fit and its criteria.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelScore {
    /// The model (its `kind`).
    pub model: String,
    /// The fitted parameters (E, κ, …) with their 95 % intervals; derived values too.
    pub estimates: Vec<Estimate>,
    /// `χ²` on the common yardstick (see the module's documentation).
    pub chi_squared: f64,
    /// Akaike's criterion `Σ_b n_b ln(RSS_b/n_b) + 2k`.
    pub aic: f64,
    /// Schwarz's criterion `Σ_b n_b ln(RSS_b/n_b) + k ln n`.
    pub bic: f64,
    /// `AIC − min AIC` over the models compared (0 for the preferred one).
    pub delta_aic: f64,
    /// Akaike weight `exp(−ΔAIC/2) / Σ exp(−ΔAIC/2)`: the relative support.
    pub akaike_weight: f64,
    /// Fitted parameters `k`.
    pub parameters: usize,
    /// Per (run, quantity): its label, points and RMS residual (SI).
    pub runs: Vec<super::RunResidual>,
}

/// Several models fitted to the same data, best first by AIC.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelComparison {
    /// The model with the smallest AIC.
    pub preferred: String,
    /// Data points (all blocks).
    pub points: usize,
    /// One score per model, in the order the models were given.
    pub scores: Vec<ModelScore>,
    /// Each model's whole report, in the same order (not serialized).
    #[serde(skip)]
    pub reports: Vec<FitReport>,
}

/// Fit each model of `models` to the same `runs` (the options' model is replaced by
/// each in turn) and compare them. A model that cannot be fitted is an error naming
/// it. Fits run one after the other, each parallel over its runs.
pub fn compare_fits(
    runs: &[CampaignRun],
    options: &CampaignOptions,
    friction: &InterfacialFit,
    models: &[ModelSpec],
    progress: &(dyn Fn() + Sync),
) -> Result<ModelComparison, FitError> {
    if models.is_empty() {
        return Err(FitError::Input {
            file: "model comparison".into(),
            message: "no model to compare".into(),
        });
    }
    let mut reports = Vec::with_capacity(models.len());
    for spec in models {
        let options = CampaignOptions {
            model: spec.clone(),
            ..options.clone()
        };
        let report = fit_campaign(runs, &options, friction, progress).map_err(|e| match e {
            FitError::Interrupted => FitError::Interrupted,
            e => FitError::Input {
                file: format!("{} model", spec.name()),
                message: e.to_string(),
            },
        })?;
        reports.push(report);
    }
    Ok(compare(models, reports))
}

/// `Σ_b n_b ln(RSS_b / n_b)` over the (run, quantity) blocks of `runs`: `−2 ln L` of
/// the Gaussian likelihood maximized over one noise variance per block, less the
/// constant every model shares (see the module's documentation).
fn log_likelihood_term(runs: &[super::RunResidual]) -> f64 {
    runs.iter()
        .map(|run| {
            let mean_square = (run.rms_residual * run.rms_residual).max(f64::MIN_POSITIVE);
            run.points as f64 * mean_square.ln()
        })
        .sum()
}

impl FitReport {
    /// Akaike's and Schwarz's criteria `(AIC, BIC)` of a sliding or campaign fit,
    /// `Σ_b n_b ln(RSS_b/n_b) + 2k` and `… + k ln n` over its (run, quantity)
    /// blocks, `k` the fitted parameters, `n` the points of all blocks (the
    /// numbers [`compare_fits`] ranks models by); `None` for a report without
    /// per-run blocks (the closed-form fits).
    pub fn information_criteria(&self) -> Option<(f64, f64)> {
        if self.runs.is_empty() {
            return None;
        }
        let k = self.summary.parameters as f64;
        let points: usize = self.runs.iter().map(|r| r.points).sum();
        let log_likelihood = log_likelihood_term(&self.runs);
        Some((
            log_likelihood + 2.0 * k,
            log_likelihood + k * (points as f64).ln(),
        ))
    }
}

/// The scores of reports fitted to the same data (`reports[i]` with `models[i]`).
fn compare(models: &[ModelSpec], reports: Vec<FitReport>) -> ModelComparison {
    let blocks = reports[0].runs.len();
    // the smallest mean square any model reaches on each block
    let floor: Vec<f64> = (0..blocks)
        .map(|b| {
            reports
                .iter()
                .filter_map(|r| r.runs.get(b))
                .map(|r| r.rms_residual * r.rms_residual)
                .fold(f64::INFINITY, f64::min)
                .max(f64::MIN_POSITIVE)
        })
        .collect();
    let points: usize = reports[0].runs.iter().map(|r| r.points).sum();
    let mut scores: Vec<ModelScore> = models
        .iter()
        .zip(&reports)
        .map(|(spec, report)| {
            let k = report.summary.parameters;
            let mut chi_squared = 0.0;
            for (b, run) in report.runs.iter().enumerate() {
                let mean_square = (run.rms_residual * run.rms_residual).max(f64::MIN_POSITIVE);
                chi_squared += run.points as f64 * mean_square / floor[b];
            }
            let (aic, bic) = report
                .information_criteria()
                .unwrap_or((2.0 * k as f64, k as f64 * (points as f64).ln()));
            ModelScore {
                model: spec.name().into(),
                estimates: report.estimates.clone(),
                chi_squared,
                aic,
                bic,
                delta_aic: 0.0,
                akaike_weight: 0.0,
                parameters: k,
                runs: report.runs.clone(),
            }
        })
        .collect();
    let best = scores.iter().map(|s| s.aic).fold(f64::INFINITY, f64::min);
    let total: f64 = scores.iter().map(|s| (-(s.aic - best) / 2.0).exp()).sum();
    for s in &mut scores {
        s.delta_aic = s.aic - best;
        s.akaike_weight = (-s.delta_aic / 2.0).exp() / total;
    }
    let preferred = scores
        .iter()
        .find(|s| s.delta_aic == 0.0)
        .map_or_else(String::new, |s| s.model.clone());
    ModelComparison {
        preferred,
        points,
        scores,
        reports,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::{FitDetails, FitSummary, RunResidual};

    fn report(rms: &[f64], parameters: usize) -> FitReport {
        FitReport {
            fit: "campaign".into(),
            estimates: Vec::new(),
            rms_residual: rms[0],
            rms_unit_key: "m".into(),
            summary: FitSummary {
                r_squared: 0.9,
                points: 20 * rms.len(),
                parameters,
                degrees_of_freedom: 20 * rms.len() - parameters,
                t_quantile_95: 2.0,
                iterations: 1,
                evaluations: 1,
                termination: String::new(),
                converged: true,
            },
            extra: Default::default(),
            runs: rms
                .iter()
                .enumerate()
                .map(|(i, r)| RunResidual {
                    run: format!("run{i}"),
                    kind: "sliding".into(),
                    quantity: "a_m".into(),
                    points: 20,
                    rms_residual: *r,
                    r_squared: 0.9,
                })
                .collect(),
            residuals: Vec::new(),
            warnings: Vec::new(),
            details: FitDetails::default(),
            context: Default::default(),
        }
    }

    #[test]
    fn the_smaller_residual_wins_and_an_extra_parameter_costs_two() {
        let models = [ModelSpec::default(), ModelSpec::Circular];
        let c = compare(
            &models,
            vec![report(&[1e-6, 2e-6], 2), report(&[2e-6, 2e-6], 2)],
        );
        assert_eq!(c.preferred, "si");
        assert_eq!(c.points, 40);
        let (si, circle) = (&c.scores[0], &c.scores[1]);
        // ΔAIC = 20 ln(4) from the first block alone
        assert!((circle.delta_aic - 20.0 * 4f64.ln()).abs() < 1e-9);
        assert_eq!(si.delta_aic, 0.0);
        // the yardstick: the best model's χ² is the number of points
        assert!((si.chi_squared - 40.0).abs() < 1e-9);
        assert!((circle.chi_squared - 100.0).abs() < 1e-9);
        assert!((si.akaike_weight + circle.akaike_weight - 1.0).abs() < 1e-12);
        // equal residuals, one more parameter: ΔAIC = 2
        let c = compare(&models, vec![report(&[1e-6], 3), report(&[1e-6], 2)]);
        assert_eq!(c.preferred, "circular");
        assert!((c.scores[0].delta_aic - 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_report_alone_has_the_criteria_of_its_score() {
        // two blocks of 20 points, rms 1 µm and 2 µm, 2 parameters
        let alone = report(&[1e-6, 2e-6], 2);
        let (aic, bic) = alone
            .information_criteria()
            .expect("a model fit has blocks");
        let expected = 20.0 * (1e-12f64).ln() + 20.0 * (4e-12f64).ln();
        assert!((aic - (expected + 4.0)).abs() < 1e-9);
        assert!((bic - (expected + 2.0 * 40f64.ln())).abs() < 1e-9);
        let c = compare(
            &[ModelSpec::default(), ModelSpec::Circular],
            vec![alone.clone(), report(&[2e-6, 2e-6], 2)],
        );
        assert_eq!((c.scores[0].aic, c.scores[0].bic), (aic, bic));
        // a closed-form fit has no blocks
        let mut closed = alone;
        closed.runs.clear();
        assert_eq!(closed.information_criteria(), None);
    }
}
