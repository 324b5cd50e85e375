//! A transient at constant Pe0 as a quadrature (MODEL.md §7, "Transient sliding").
//!
//! `dā/dt̄ = f(ā)` is autonomous and scalar: from `ā0` the radius moves monotonically
//! towards the nearest fixed point `ā*` (the steady radius), and the time to reach a
//! radius is the integral `t̄(ā) = ∫ dā′ / f(ā′)`. With `d = ā − ā*`, `D = ā0 − ā*` and
//! `s = ln(D/d)` the integrand becomes `dt̄/ds = h(s) = d / (−f(ā* + d))`, which is
//! smooth and tends to `1/λ` (`λ = −f′(ā*)`, the relaxation rate) instead of diverging at
//! the fixed point. Gauss–Legendre panels in `s` integrate it with a fraction of the
//! evaluations of `f` that a Runge–Kutta method needs (a quadrature rule reaches order
//! `2n` with `n` evaluations because the integrand does not depend on the unknown),
//! and each evaluation is a nonlinear solve for the numerical models.
//!
//! The error is controlled like an integrator's local error: on each panel the
//! interpolant of `h` (which also gives `t̄(s)` inside the panel, for the outputs) must
//! be accurate enough that the time error it makes moves the radius by less than half
//! of `rtol |ā| + atol` at the panel's rate. Earlier errors in time are damped by the
//! relaxation itself (they move the radius by `|f| δt̄`, and `|f|` decays along the
//! path), as an integrator's local errors are.
//!
//! Where the method does not apply (no stable fixed point found in the direction of
//! the flow, a non-positive `h`, a fixed point the secant does not pin down), it
//! reports so and the caller integrates with Runge–Kutta instead.

use crate::dynamics::integrator::IntegratorConfig;
use crate::model::ModelError;

/// Gauss–Legendre nodes per panel: order 10 for the panel's integral, an interpolant
/// of degree 4 for the times inside it. (Six nodes cost 10 % more evaluations at
/// Pe0 = 12.4 for the free line: its rate has kinks of ≈ 2e-6, which limit the panels'
/// width whatever their order, so fewer nodes per panel pay.)
const NODES: usize = 5;
/// Gauss–Legendre nodes and weights on [−1, 1], `NODES` = 5.
const GL_X: [f64; NODES] = [
    -0.906_179_845_938_664,
    -0.538_469_310_105_683_1,
    0.0,
    0.538_469_310_105_683_1,
    0.906_179_845_938_664,
];
const GL_W: [f64; NODES] = [
    0.236_926_885_056_189_1,
    0.478_628_670_499_366_5,
    0.568_888_888_888_888_9,
    0.478_628_670_499_366_5,
    0.236_926_885_056_189_1,
];
/// First panel width in `s` (a quarter of an e-fold of the distance to the fixed
/// point); the controller widens the next ones by up to `MAX_GROWTH` each.
const FIRST_WIDTH: f64 = 0.25;
/// Largest widening from one panel to the next (3 costs 10–15 % more evaluations on
/// the free line's transients, in rejected panels).
const MAX_GROWTH: f64 = 2.0;
/// Narrowest panel before the method gives up (in `s`: 1e-6 of an e-fold).
const MIN_WIDTH: f64 = 1e-6;
/// Consecutive rejected panels before the method gives up: a rate rough at the
/// tolerance's scale would otherwise draw ever narrower panels there. (The SI model's
/// first panel from 0.89 ā_s at Pe0 = 3 needs 5; 4 made it fall back.)
const MAX_REJECTIONS: usize = 8;
/// Newton step in a panel's coordinate (`x ∈ [−1, 1]`) below which the inversion of
/// the panel's time has converged: the step after it would be of the order of its
/// square times `h′/h` (of order one on an accepted panel), far below rounding.
const NEWTON_CONVERGED: f64 = 1e-9;
/// Secant iterations allowed for the fixed point.
const SECANT_ITERATIONS: usize = 10;

/// The result of [`relax`].
pub(crate) enum Relaxation {
    /// `ā` at each requested time, and the number of accepted panels.
    Solved(Vec<f64>, usize),
    /// The method does not apply here (the caller falls back to Runge–Kutta).
    NotApplicable,
}

/// The rate of a transient as the quadrature calls it. A model's evaluations are warm
/// started from the previous one; the quadrature saves that state at each accepted
/// panel and restores it before retrying a rejected one, so a retry starts from its
/// neighbour instead of from the far end of the rejected panel.
pub(crate) trait RateSource {
    /// `dā/dt̄` at `abar`.
    fn rate(&mut self, abar: f64) -> Result<f64, ModelError>;
    /// Remember the current warm start.
    fn save(&mut self) {}
    /// Return to the remembered warm start.
    fn restore(&mut self) {}
}

impl<F: FnMut(f64) -> Result<f64, ModelError>> RateSource for F {
    fn rate(&mut self, abar: f64) -> Result<f64, ModelError> {
        self(abar)
    }
}

/// One accepted panel `[s_start, s_start + width]`: Legendre coefficients of `h` in
/// the panel's coordinate `x ∈ [−1, 1]` and the time at its start.
struct Panel {
    s_start: f64,
    width: f64,
    t_start: f64,
    coefficients: [f64; NODES],
}

impl Panel {
    fn duration(&self) -> f64 {
        self.width * self.coefficients[0]
    }

    /// `h` at `x`, and the time from the panel's start to `x` (the interpolant's
    /// integral, `∫P_0 = x + 1`, `∫P_k = (P_{k+1} − P_{k−1})/(2k + 1)`).
    fn h_and_elapsed(&self, x: f64) -> (f64, f64) {
        let mut p = [0.0; NODES + 1];
        p[0] = 1.0;
        p[1] = x;
        for k in 1..NODES {
            p[k + 1] = ((2 * k + 1) as f64 * x * p[k] - k as f64 * p[k - 1]) / (k + 1) as f64;
        }
        let mut h = 0.0;
        let mut integral = self.coefficients[0] * (x + 1.0);
        for (k, c) in self.coefficients.iter().enumerate() {
            h += c * p[k];
            if k > 0 {
                integral += c * (p[k + 1] - p[k - 1]) / (2 * k + 1) as f64;
            }
        }
        (h, 0.5 * self.width * integral)
    }

    /// The elapsed time from the panel's start as a polynomial in the panel's
    /// coordinate, monomial coefficients of `x⁰ … x^NODES` (the integral of the
    /// interpolant of `h`, zero at `x = −1`): [`Panel::coordinate_at`] evaluates it
    /// and its derivative by Horner's rule at each sample, instead of the Legendre
    /// recurrence's chain of divisions.
    fn elapsed_polynomial(&self) -> [f64; NODES + 1] {
        // monomial coefficients of P_0 … P_{NODES−1} by the recurrence (exact
        // binary fractions up to P_4)
        let mut legendre = [[0.0; NODES]; NODES];
        legendre[0][0] = 1.0;
        legendre[1][1] = 1.0;
        for k in 1..NODES - 1 {
            for j in 0..NODES {
                let shifted = if j > 0 { legendre[k][j - 1] } else { 0.0 };
                legendre[k + 1][j] =
                    ((2 * k + 1) as f64 * shifted - k as f64 * legendre[k - 1][j]) / (k + 1) as f64;
            }
        }
        let mut h = [0.0; NODES];
        for (c, p) in self.coefficients.iter().zip(&legendre) {
            for (m, pj) in h.iter_mut().zip(p) {
                *m += c * pj;
            }
        }
        // 0.5 width ∫_{−1}^{x} h
        let mut elapsed = [0.0; NODES + 1];
        for (j, m) in h.iter().enumerate() {
            let term = 0.5 * self.width * m / (j + 1) as f64;
            elapsed[j + 1] = term;
            elapsed[0] -= if j % 2 == 0 { -term } else { term };
        }
        elapsed
    }

    /// The panel coordinate where the time is `t` (`t_start ≤ t ≤ t_start +
    /// duration`), with `elapsed` the panel's [`Panel::elapsed_polynomial`]:
    /// Newton's method on the elapsed time (whose slope is `h > 0`), kept inside a
    /// bisection bracket. A Newton step below [`NEWTON_CONVERGED`] ends the solve:
    /// it converges quadratically, so that step leaves an error of the order of its
    /// square, below rounding (iterating on would only chase the rounding of the
    /// elapsed time, up to the iteration cap).
    fn coordinate_at(&self, elapsed: &[f64; NODES + 1], t: f64) -> f64 {
        let target = t - self.t_start;
        let (mut lo, mut hi) = (-1.0_f64, 1.0_f64);
        let mut x = -1.0 + 2.0 * (target / self.duration()).clamp(0.0, 1.0);
        for _ in 0..64 {
            // the elapsed time and its slope by Horner's rule
            let (mut value, mut slope) = (elapsed[NODES], 0.0);
            for c in elapsed[..NODES].iter().rev() {
                slope = slope * x + value;
                value = value * x + c;
            }
            let residual = value - target;
            if residual < 0.0 {
                lo = x;
            } else {
                hi = x;
            }
            let newton = x - residual / slope;
            // (a converged step may land on the bracket's end: `x` itself, where the
            // residual rounded to the other sign)
            if slope > 0.0 && (newton - x).abs() <= NEWTON_CONVERGED {
                return newton.clamp(lo, hi);
            }
            let next = if slope > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if (next - x).abs() <= 4.0 * f64::EPSILON || hi - lo <= 4.0 * f64::EPSILON {
                return next;
            }
            x = next;
        }
        x
    }
}

/// `ā` at the strictly positive, increasing `times` from `abar_start` at `t̄ = 0`
/// (Pe0 `pe0`, for error messages),
/// for the rate `rate(ā)`, with `fixed_point_guess` (the model's steady radius) as
/// the start of the fixed point's secant. Every call of `rate` is one evaluation of
/// the model, in a deterministic order (fixed point first, then the panels from the
/// start towards the fixed point).
pub(crate) fn relax(
    source: &mut dyn RateSource,
    abar_start: f64,
    pe0: f64,
    fixed_point_guess: f64,
    times: &[f64],
    config: &IntegratorConfig,
) -> Result<Relaxation, ModelError> {
    let tolerance = |abar: f64| config.relative_tolerance * abar.abs() + config.absolute_tolerance;
    if !(fixed_point_guess.is_finite() && fixed_point_guess > 0.0) {
        // No steady radius.
        return Ok(Relaxation::NotApplicable);
    }
    let span = abar_start - fixed_point_guess;
    // The fixed point: secants from the guess and a point just towards the start.
    let (mut x1, mut f1) = (fixed_point_guess, source.rate(fixed_point_guess)?);
    let mut x2 = fixed_point_guess + 1e-3 * span;
    if x2 == x1 {
        x2 = fixed_point_guess + tolerance(fixed_point_guess).copysign(span);
    }
    let mut f2 = source.rate(x2)?;
    let mut fixed_point = None;
    for _ in 0..SECANT_ITERATIONS {
        if f2 == f1 {
            break;
        }
        let x3 = x2 - f2 * (x2 - x1) / (f2 - f1);
        if !x3.is_finite() || x3 <= 0.0 {
            break;
        }
        if (x3 - x2).abs() <= 1e-3 * tolerance(x2) {
            fixed_point = Some(x3);
            break;
        }
        (x1, f1) = (x2, f2);
        x2 = x3;
        f2 = source.rate(x2)?;
    }
    let Some(fixed_point) = fixed_point else {
        // The fixed point's secant did not converge.
        return Ok(Relaxation::NotApplicable);
    };
    let rate_constant = -(f2 - f1) / (x2 - x1);
    if !(rate_constant > 0.0 && rate_constant.is_finite()) {
        // The fixed point is not stable.
        return Ok(Relaxation::NotApplicable);
    }
    let distance = abar_start - fixed_point;
    // Past this distance the linear relaxation takes over: the true and the linear
    // paths both stay between the fixed point and this distance, so they differ by
    // less than it (in fact by ≈ κ d² + λ d δt̄, far less).
    let end_distance = 0.5 * tolerance(fixed_point);
    let last_time = times[times.len() - 1];
    if distance.abs() <= end_distance {
        // Already at the fixed point to within the tolerance: the linear relaxation.
        return Ok(Relaxation::Solved(
            times
                .iter()
                .map(|t| fixed_point + distance * (-rate_constant * t).exp())
                .collect(),
            0,
        ));
    }
    // Panels from the start towards the fixed point, until the last time or the
    // fixed point (to half the tolerance) is reached.
    let mut panels: Vec<Panel> = Vec::new();
    let (mut s_start, mut t_start, mut width) = (0.0_f64, 0.0_f64, FIRST_WIDTH);
    let mut attempts = 0usize;
    let mut rejections = 0usize;
    // The width and estimated error of the last rejected try of the current panel.
    let mut last_rejected: Option<(f64, f64)> = None;
    // The warm start retries go back to: the first panel's first node until a panel is
    // accepted (not the fixed point's state, which is far from the start), then the
    // last accepted panel's end.
    let mut anchored = false;
    loop {
        if rejections > 0 && anchored {
            source.restore();
        }
        if attempts >= config.max_steps {
            return Err(ModelError::Integration {
                pe0,
                abar: abar_start,
                reason: format!(
                    "no convergence of the relaxation quadrature within {} panels (reached \
                     t_bar = {t_start:.6}, asked {last_time:.6})",
                    config.max_steps
                ),
            });
        }
        attempts += 1;
        let mut h = [0.0; NODES];
        let mut admissible = true;
        for (hi, x) in h.iter_mut().zip(GL_X) {
            let d = distance * (-(s_start + 0.5 * width * (x + 1.0))).exp();
            let f = source.rate(fixed_point + d)?;
            if !anchored {
                source.save();
                anchored = true;
            }
            *hi = d / -f;
            if !(*hi > 0.0 && hi.is_finite()) {
                admissible = false;
                break;
            }
        }
        if !admissible {
            rejections += 1;
            last_rejected = None;
            width *= 0.25;
            if width < MIN_WIDTH {
                // The rate does not keep its sign towards the fixed point.
                return Ok(Relaxation::NotApplicable);
            }
            continue;
        }
        let mut coefficients = [0.0; NODES];
        for (k, c) in coefficients.iter_mut().enumerate() {
            let mut sum = 0.0;
            for i in 0..NODES {
                sum += GL_W[i] * h[i] * legendre(k, GL_X[i]);
            }
            *c = 0.5 * (2 * k + 1) as f64 * sum;
        }
        let panel = Panel {
            s_start,
            width,
            t_start,
            coefficients,
        };
        // The interpolant's error over the panel: the size of the first two omitted
        // coefficients, extrapolated from the last two by their decay (squared: two
        // coefficients on) where the coefficients decay geometrically; the last ones
        // themselves where they do not, as across a kink of the rate (decay 1).
        let last = coefficients[NODES - 1].abs() + coefficients[NODES - 2].abs();
        let before = coefficients[NODES - 3].abs() + coefficients[NODES - 4].abs();
        // The larger of the two decay rates: a single small coefficient (a
        // cancellation, as next to a kink) must not pass for convergence.
        let decay = if before > 0.0 && coefficients[NODES - 2] != 0.0 {
            (last / before)
                .max(coefficients[NODES - 1].abs() / coefficients[NODES - 2].abs())
                .min(1.0)
        } else {
            1.0
        };
        let error = width * last * decay * decay;
        let d_start = distance.abs() * (-s_start).exp();
        let h_start = panel.h_and_elapsed(-1.0).0.max(f64::MIN_POSITIVE);
        let allowed = tolerance(fixed_point + distance * (-s_start).exp()) * h_start / d_start;
        let ratio = if error > 0.0 {
            allowed / error
        } else {
            f64::INFINITY
        };
        if ratio < 1.0 {
            // The error's order in the width: NODES + 1 where `h` is smooth, measured
            // from the last rejection of the same panel where it falls slower — down to
            // 1 across a jump of the rate (as where the free line's offset changes
            // branch, 1.6e-4 of ā̇ at Pe0 = 25, ā = 0.642), which would otherwise take
            // many small cuts.
            let order = match last_rejected {
                Some((w0, e0)) if w0 > width && e0 > error && error > 0.0 => {
                    ((e0 / error).ln() / (w0 / width).ln()).clamp(1.0, (NODES + 1) as f64)
                }
                _ => (NODES + 1) as f64,
            };
            last_rejected = Some((width, error));
            width *= (0.9 * ratio.powf(1.0 / order)).max(0.2);
            rejections += 1;
            if width < MIN_WIDTH || rejections > MAX_REJECTIONS {
                // Not resolvable at this tolerance (a rate that vanishes on the way,
                // or whose kinks or noise are above the tolerance there): leave it to
                // Runge–Kutta, whose cost such a stretch does not multiply.
                return Ok(Relaxation::NotApplicable);
            }
            continue;
        }
        rejections = 0;
        last_rejected = None;
        source.save();
        t_start += panel.duration();
        s_start += width;
        panels.push(panel);
        width *= (0.9 * ratio.powf(1.0 / (NODES + 1) as f64)).min(MAX_GROWTH);
        if t_start >= last_time || distance.abs() * (-s_start).exp() <= end_distance {
            break;
        }
    }
    // The outputs: inside a panel from its interpolant, past the last one (the fixed
    // point reached to half the tolerance) the linear relaxation.
    let (t_end, s_end) = (t_start, s_start);
    let mut out = Vec::with_capacity(times.len());
    let mut p = 0;
    let mut elapsed = panels.first().map(Panel::elapsed_polynomial);
    for &t in times {
        let s = if t >= t_end {
            s_end + (t - t_end) * rate_constant
        } else {
            while p + 1 < panels.len() && panels[p + 1].t_start <= t {
                p += 1;
                elapsed = Some(panels[p].elapsed_polynomial());
            }
            let panel = &panels[p];
            let x = panel.coordinate_at(elapsed.as_ref().expect("a panel"), t);
            panel.s_start + 0.5 * panel.width * (x + 1.0)
        };
        out.push(fixed_point + distance * (-s).exp());
    }
    Ok(Relaxation::Solved(out, panels.len()))
}

/// The Legendre polynomial `P_k(x)` by its recurrence.
fn legendre(k: usize, x: f64) -> f64 {
    let (mut p0, mut p1) = (1.0, x);
    if k == 0 {
        return p0;
    }
    for j in 1..k {
        let p2 = ((2 * j + 1) as f64 * x * p1 - j as f64 * p0) / (j + 1) as f64;
        (p0, p1) = (p1, p2);
    }
    p1
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ḋ = −λ d (1 − κ d)` (d = ā − a*), a Bernoulli equation with the closed form
    /// `d(t) = d0 e^{−λt} / (1 − κ d0 (1 − e^{−λt}))`: the quadrature against it, from
    /// below and above the fixed point, at two tolerances.
    #[test]
    fn the_quadrature_reproduces_a_closed_form_relaxation() {
        let (fixed, lambda, kappa) = (0.8, 6.0, 1.9);
        let exact = |d0: f64, t: f64| {
            let e = (-lambda * t).exp();
            fixed + d0 * e / (1.0 - kappa * d0 * (1.0 - e))
        };
        let times: Vec<f64> = (1..=40).map(|i| 0.05 * i as f64).collect();
        for rtol in [1e-7, 1e-10] {
            let config = IntegratorConfig {
                relative_tolerance: rtol,
                absolute_tolerance: rtol * 1e-2,
                ..IntegratorConfig::default()
            };
            for start in [0.3, 0.75, 0.85, 1.0] {
                let d0 = start - fixed;
                let mut evaluations = 0;
                let mut rate = |a: f64| -> Result<f64, ModelError> {
                    evaluations += 1;
                    let d = a - fixed;
                    Ok(-lambda * d * (1.0 - kappa * d))
                };
                // a guess off by 1e-3: the secant finds the fixed point
                let Relaxation::Solved(values, panels) =
                    relax(&mut rate, start, 1.0, fixed + 1e-3, &times, &config).unwrap()
                else {
                    panic!("start {start}: not applicable");
                };
                assert!(panels > 0 && evaluations > 5 * panels);
                for (t, v) in times.iter().zip(&values) {
                    let want = exact(d0, *t);
                    assert!(
                        (v - want).abs() <= rtol * want + 1e-2 * rtol,
                        "rtol {rtol} start {start} t {t}: {v} vs {want}"
                    );
                }
            }
        }
    }

    /// A rate with a small jump on the way (as the free line's, where its offset
    /// changes branch: 1.6e-4 of ā̇ at Pe0 = 25, ā = 0.642) is integrated to the
    /// tolerance: the Bernoulli relaxation of
    /// `the_quadrature_reproduces_a_closed_form_relaxation`, 1e-3 faster past
    /// d = 0.05. (A jump of 1e-2 is not: the panel across it passes its error
    /// estimate and the radius is off by 7e-7 just past it, 9 times the tolerance;
    /// the free line's jumps are far below that.)
    #[test]
    fn the_quadrature_crosses_a_jump_of_the_rate() {
        let (fixed, lambda, kappa, jump_at, jump) = (0.8, 6.0, 1.9, 0.05, 1e-3);
        // d(t) from d0 at rate factor c, and the time to reach d from d0
        let path = |d0: f64, c: f64, t: f64| {
            let e = (-c * lambda * t).exp();
            d0 * e / (1.0 - kappa * d0 * (1.0 - e))
        };
        let time_to =
            |d0: f64, d: f64| -((d * (1.0 - kappa * d0)) / (d0 * (1.0 - kappa * d))).ln() / lambda;
        let d0 = 0.2;
        let t_jump = time_to(d0, jump_at);
        let exact = |t: f64| {
            fixed
                + if t <= t_jump {
                    path(d0, 1.0, t)
                } else {
                    path(jump_at, 1.0 + jump, t - t_jump)
                }
        };
        let times: Vec<f64> = (1..=40).map(|i| 0.05 * i as f64).collect();
        let config = IntegratorConfig::default();
        let mut rate = |a: f64| -> Result<f64, ModelError> {
            let d = a - fixed;
            let c = if d < jump_at { 1.0 + jump } else { 1.0 };
            Ok(-c * lambda * d * (1.0 - kappa * d))
        };
        let Relaxation::Solved(values, panels) =
            relax(&mut rate, fixed + d0, 1.0, fixed, &times, &config).unwrap()
        else {
            panic!("the quadrature gave up at the jump");
        };
        assert!(panels > 0);
        for (t, v) in times.iter().zip(&values) {
            let want = exact(*t);
            let allowed = config.relative_tolerance * want + config.absolute_tolerance;
            assert!((v - want).abs() <= allowed, "t {t}: {v} against {want}");
        }
    }

    /// Outputs far past the fixed point's arrival (1e20) stay finite and at it.
    #[test]
    fn late_times_rest_at_the_fixed_point() {
        let mut rate = |a: f64| -> Result<f64, ModelError> { Ok(-2.0 * (a - 0.5)) };
        let times = [1.0, 1e3, 1e20];
        let Relaxation::Solved(values, _) = relax(
            &mut rate,
            0.9,
            1.0,
            0.5,
            &times,
            &IntegratorConfig::default(),
        )
        .unwrap() else {
            panic!("not applicable");
        };
        assert!((values[0] - (0.5 + 0.4 * (-2.0_f64).exp())).abs() < 1e-8);
        for v in &values[1..] {
            assert!(v.is_finite() && (v - 0.5).abs() < 1e-9, "{v}");
        }
    }

    /// A rate rough far above the tolerance (a ripple of 1 % at a period of 1e-7):
    /// the quadrature gives up after a few rejected panels instead of drawing ever
    /// narrower ones, and leaves the transient to Runge–Kutta.
    #[test]
    fn a_rough_rate_is_left_to_runge_kutta() {
        let mut evaluations = 0;
        let mut rough = |a: f64| -> Result<f64, ModelError> {
            evaluations += 1;
            Ok(-3.0 * (a - 0.8) * (1.0 + 0.01 * (6.3e7 * a).sin()))
        };
        let config = IntegratorConfig {
            relative_tolerance: 1e-10,
            absolute_tolerance: 1e-12,
            ..IntegratorConfig::default()
        };
        assert!(matches!(
            relax(&mut rough, 1.0, 1.0, 0.8, &[1.0, 2.0], &config).unwrap(),
            Relaxation::NotApplicable
        ));
        // (the panels were tried: more than the secant's evaluations)
        assert!(
            evaluations > NODES * MAX_REJECTIONS && evaluations < 100,
            "{evaluations} evaluations"
        );
    }

    /// No fixed point towards which the flow goes: the caller's Runge–Kutta answers.
    #[test]
    fn a_flow_without_a_fixed_point_is_left_to_runge_kutta() {
        let config = IntegratorConfig::default();
        // a constant rate: the secant has no slope
        let mut constant = |_a: f64| -> Result<f64, ModelError> { Ok(0.5) };
        assert!(matches!(
            relax(&mut constant, 0.5, 1.0, 1.0, &[1.0], &config).unwrap(),
            Relaxation::NotApplicable
        ));
        // an unstable fixed point (the flow leaves it)
        let mut unstable = |a: f64| -> Result<f64, ModelError> { Ok(a - 1.0) };
        assert!(matches!(
            relax(&mut unstable, 0.5, 1.0, 1.0, &[1.0], &config).unwrap(),
            Relaxation::NotApplicable
        ));
        // the model's steady radius is a stable fixed point beyond an unstable one:
        // from 2.5 the flow goes to 3, away from the guess at 1
        let mut behind =
            |a: f64| -> Result<f64, ModelError> { Ok(-(a - 1.0) * (a - 2.0) * (a - 3.0)) };
        assert!(matches!(
            relax(&mut behind, 2.5, 1.0, 1.0, &[1.0], &config).unwrap(),
            Relaxation::NotApplicable
        ));
    }

    /// The coordinate of time `t` by bisection on the Legendre form of the elapsed
    /// time down to adjacent floats (a reference for [`Panel::coordinate_at`]).
    fn bracketed_inverse(panel: &Panel, t: f64) -> f64 {
        let (mut lo, mut hi) = (-1.0_f64, 1.0_f64);
        for _ in 0..200 {
            let middle = 0.5 * (lo + hi);
            if middle <= lo || middle >= hi {
                break;
            }
            if panel.t_start + panel.h_and_elapsed(middle).1 < t {
                lo = middle;
            } else {
                hi = middle;
            }
        }
        0.5 * (lo + hi)
    }

    /// The monomial form of a panel's elapsed time agrees with the Legendre
    /// recurrence it is derived from, and its inversion returns the coordinate of a
    /// given time to rounding, also where the time's residual rounds to the wrong
    /// sign at the root (a near-constant `h`, as on the first panels of a transient).
    #[test]
    fn a_panel_inverts_its_elapsed_time_to_rounding() {
        let panels = [
            Panel {
                s_start: 0.0,
                width: 0.7,
                t_start: 2.0,
                coefficients: [1.0, 0.3, -0.2, 0.05, 0.01],
            },
            Panel {
                s_start: 0.0,
                width: 0.25,
                t_start: 0.0,
                coefficients: [
                    0.215_076_983_126_736_62,
                    0.003_447_834_059_425_798,
                    -0.000_161_872_430_615_404_85,
                    4.467_003_434_233_119e-6,
                    -7.343_520_678_267_795e-8,
                ],
            },
        ];
        for panel in &panels {
            let polynomial = panel.elapsed_polynomial();
            let horner = |x: f64| polynomial.iter().rev().fold(0.0, |v, c| v * x + c);
            for k in 0..=40 {
                let x = -1.0 + k as f64 / 20.0;
                let legendre = panel.h_and_elapsed(x).1;
                assert!((horner(x) - legendre).abs() <= 1e-15 * panel.duration());
                let t = panel.t_start + legendre;
                let found = panel.coordinate_at(&polynomial, t);
                assert!((found - x).abs() <= 1e-13, "x {x}: found {found}");
                let bisected = bracketed_inverse(panel, t);
                assert!(
                    (found - bisected).abs() <= 8.0 * f64::EPSILON,
                    "x {x}: {found} against {bisected} by bisection"
                );
            }
        }
    }
}
