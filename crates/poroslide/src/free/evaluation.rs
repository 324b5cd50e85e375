//! One line evaluated: its series, integrals and force balance (`ā` in steady state,
//! `ā̇` for a rate), and the state it gives.

use super::*;
use crate::physics::derived;

impl FreeModel {
    pub(super) fn params(&self, prob: Problem, abar: f64, abar_dot: f64) -> Params {
        Params {
            a: abar * prob.pe0(),
            b: match prob {
                Problem::Steady { .. } => 0.0,
                Problem::Rate { .. } => abar * abar_dot,
            },
            depth: self.config.edge.depth(abar),
        }
    }

    /// The series coefficients `(α_n, β_n)` of `line` (MODEL.md §10: `g_adv = g_ind
    /// = 0` on it in the least-squares sense), what its fields are made of.
    pub(crate) fn line_coefficients(
        &self,
        line: &ContourLine,
    ) -> Result<(Vec<f64>, Vec<f64>), LineFailure> {
        self.kernels.coefficients_factored(line).map(|(ab, _)| ab)
    }

    /// Series, integrals and force balance of a line.
    pub(super) fn evaluate(
        &self,
        prob: Problem,
        line: ContourLine,
        guess: Option<f64>,
    ) -> Result<Eval, LineFailure> {
        let (shape, factor) = if line.is_circle() {
            (LineShape::circle(self.config.harmonics), None)
        } else {
            let ((alpha, beta), factor) = self.kernels.coefficients_factored(&line)?;
            (
                self.kernels.integrals(&line, alpha, beta),
                factor.map(Arc::new),
            )
        };
        self.balance(prob, line, shape, factor, guess)
    }

    /// A line near `base` (a Jacobian column): its coefficients from `base`'s
    /// least-squares factorization to first order ([`Kernels::linearized`] at the same
    /// detachment angle, [`Kernels::linearized_moved`] within 1e-5 rad of it),
    /// everything else (integrals, force balance, margins) exact on the new line.
    /// Falls back to [`Self::evaluate`].
    pub(super) fn evaluate_near(
        &self,
        prob: Problem,
        base: &Eval,
        tangent: Option<&(LsTangent, IntTangent)>,
        line: ContourLine,
        guess: Option<f64>,
    ) -> Result<Eval, LineFailure> {
        if let (Some(f), Some((t, ti))) = (base.factor.as_deref(), tangent) {
            if !line.is_circle() {
                if let Some((alpha, beta)) = self.kernels.linearized(f, t, &line)? {
                    if let Some(shape) =
                        self.kernels
                            .integrals_near(ti, &base.shape, &line, alpha, beta)
                    {
                        return self.balance(prob, line, shape, None, guess);
                    }
                } else if (line.detachment_angle() - base.line.detachment_angle()).abs() <= 1e-5 {
                    // The detachment angle moved (its Jacobian column): the collocation
                    // moved with it, the integrals' panels too (computed afresh).
                    let (alpha, beta) = self.kernels.linearized_moved(f, &line)?;
                    let shape = self.kernels.integrals(&line, alpha, beta);
                    return self.balance(prob, line, shape, None, guess);
                }
            }
        }
        self.evaluate(prob, line, guess)
    }

    /// The force balance on an evaluated line: `ā` (steady) or `ā̇` (rate).
    pub(super) fn balance(
        &self,
        prob: Problem,
        line: ContourLine,
        shape: LineShape,
        factor: Option<Arc<LsFactor>>,
        guess: Option<f64>,
    ) -> Result<Eval, LineFailure> {
        let (abar, abar_dot) = match prob {
            Problem::Steady { pe0 } => {
                let a =
                    derived::steady_radius(shape.elastic, pe0 * shape.lift, guess.unwrap_or(1.0))
                        .ok_or(LineFailure::NoSteadyRadius)?;
                (a, 0.0)
            }
            Problem::Rate { abar, pe0, .. } => {
                let rate = derived::rate_from_balance(
                    abar,
                    pe0,
                    shape.elastic,
                    shape.lift,
                    shape.indentation,
                );
                (abar, rate)
            }
        };
        if !(abar.is_finite() && abar_dot.is_finite()) {
            return Err(LineFailure::NonFiniteBalance);
        }
        let params = self.params(prob, abar, abar_dot);
        Ok(Eval {
            rays: RayCoefficients::new(&shape.alpha, &shape.beta, params),
            line,
            shape,
            abar,
            abar_dot,
            params,
            factor,
        })
    }

    /// The state of an evaluated line, with the dense margin of its acceptance check
    /// (MODEL.md §10 on the whole contour) and its friction where `with_friction`
    /// (the dissipation integral, skipped for an ODE right-hand side); the offset and
    /// the warm-start data are the caller's to fill.
    pub(super) fn state_of(
        &self,
        prob: Problem,
        e: &Eval,
        (iterations, evaluations): (usize, usize),
        dense_margin: f64,
        with_friction: bool,
    ) -> ContactState {
        let pe0 = prob.pe0();
        let dissipation = with_friction.then(|| self.kernels.dissipation(&e.line, &e.shape.alpha));
        let area_ratio = derived::area_ratio(e.abar, e.shape.area);
        let friction = dissipation.map(|i| derived::friction_ratio(area_ratio, i, pe0, e.abar));
        ContactState {
            pe0,
            abar: e.abar,
            zeta: e.line.radius(PI),
            friction_ratio: friction,
            dissipation_integral: dissipation,
            area_ratio,
            lift: derived::lift(e.abar, pe0, e.shape.lift),
            elastic_load: derived::elastic_load(e.abar, e.shape.elastic),
            evaluations,
            binding_angle: None,
            margin_slope: None,
            disconnected_branch: false,
            front_radius_bar: e.abar * e.line.radius(0.0),
            rear_radius_bar: e.abar * e.line.radius(PI),
            detachment_angle_deg: e.line.detachment_angle().to_degrees(),
            dense_margin: Some(dense_margin),
            abar_dot: e.abar_dot,
            line: (!e.line.is_circle()).then(|| e.line.clone()),
            free: Some(FreeSolution {
                alpha: e.shape.alpha.clone(),
                beta: e.shape.beta.clone(),
                offset: 0.0,
                iterations,
                warm: WarmStart {
                    line_evaluation: e.kept(),
                    ..WarmStart::default()
                },
            }),
        }
    }
}
