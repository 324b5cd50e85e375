//! Circular contacts: the indentation law and its closed-form solution
//! (MODEL.md section 5).
//!
//! In reduced variables (`ā = a/a0`, `t̄ = t/τ`) the force balance of a circular
//! contact is the indentation law (P29) `ā⁴ (1 + 2 ā dā/dt̄) = 1`. With `x = ā²` it
//! integrates to `t̄ − t̄_i = H(x) − H(x_i)` where
//! `H(x) = ½ ln|(1 + x)/(1 − x)| − x` — the "indentation potential" below —
//! which gives P30 (`t̄ = artanh(ā²) − ā²` from first contact) and the general form
//! from any initial radius on either side of equilibrium.

use thiserror::Error;

/// Why a closed-form evaluation was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CircularError {
    /// The reduced radius is negative or not finite.
    #[error("reduced contact radius must be finite and >= 0, got {abar}")]
    InvalidRadius { abar: f64 },
    /// The reduced time is negative or not finite.
    #[error("reduced time must be finite and >= 0, got {t_bar}")]
    InvalidTime { t_bar: f64 },
    /// The inversion of the indentation potential did not converge.
    #[error("inversion of the indentation law did not converge (abar_i = {abar_initial}, t_bar = {t_bar})")]
    NotConverged { abar_initial: f64, t_bar: f64 },
}

/// Rate of the indentation law (P29): `dā/dt̄ = (ā⁻⁴ − 1) / (2ā)`.
///
/// Valid for any `ā > 0` (contracting for `ā > 1`); singular at first contact.
pub fn indentation_rate(abar: f64) -> f64 {
    (abar.powi(-4) - 1.0) / (2.0 * abar)
}

/// `artanh(x) − x` for `0 ≤ x < 1`, accurate to rounding also for small `x`
/// (where the two terms cancel).
fn artanh_minus_identity(x: f64) -> f64 {
    if x < 0.3 {
        // Σ_{k≥1} x^(2k+1)/(2k+1): x² ≤ 0.09, so 18 terms reach 1e-19 relative.
        let x2 = x * x;
        let mut term = x * x2;
        let mut sum = 0.0;
        let mut k = 1.0;
        while k < 40.0 {
            let add = term / (2.0 * k + 1.0);
            sum += add;
            if add < sum * 1e-18 {
                break;
            }
            term *= x2;
            k += 1.0;
        }
        sum
    } else {
        0.5 * (x.ln_1p() - (-x).ln_1p()) - x
    }
}

/// The indentation potential `H(x) = ½ ln|(1 + x)/(1 − x)| − x` of `x = ā²`
/// (MODEL.md section 5): the indentation law is `dH/dt̄ = 1`.
///
/// `H` increases from 0 to +∞ on `[0, 1)` and from −∞ to +∞ on `(1, ∞)`; it is
/// infinite at the equilibrium `x = 1`.
pub fn indentation_potential(x: f64) -> f64 {
    if x < 1.0 {
        artanh_minus_identity(x)
    } else if x > 1.0 {
        0.5 * ((x + 1.0) / (x - 1.0)).ln() - x
    } else {
        f64::INFINITY
    }
}

/// P30: reduced time from first contact (`ā = 0`) to reach `ā < 1`:
/// `t̄ = artanh(ā²) − ā²`. (The paper prints `Argth(x) = ½ln((x+1)/(x−1))`; for
/// `x < 1` the correct form is `½ln((1+x)/(1−x))`, MODEL.md section 5.)
pub fn indentation_time(abar: f64) -> f64 {
    indentation_potential(abar * abar)
}

/// Reduced time to go from `abar_initial` to `abar` under the indentation law, or
/// `None` if `abar` is not on the path (other side of 1, or behind the start).
pub fn indentation_time_between(abar_initial: f64, abar: f64) -> Option<f64> {
    let (xi, x) = (abar_initial * abar_initial, abar * abar);
    let same_side = (xi < 1.0 && x < 1.0 && x >= xi) || (xi > 1.0 && x > 1.0 && x <= xi);
    if !same_side {
        return (xi == 1.0 && x == 1.0).then_some(0.0);
    }
    // H(x) − H(xi) in a form that does not lose digits near 1: for x on the far
    // side the difference of logs is taken as one log.
    if xi > 0.3 && x > 0.3 {
        let log_part =
            0.5 * (((x + 1.0) / (xi + 1.0)).ln() + ((xi - 1.0).abs().ln() - (x - 1.0).abs().ln()));
        Some(log_part - (x - xi))
    } else {
        Some(indentation_potential(x) - indentation_potential(xi))
    }
}

/// Iteration cap of the monotone Newton inversions below. From the starting
/// bounds they converge quadratically in a handful of steps; the cap only turns a
/// numerical accident into an error instead of a loop.
const MAX_NEWTON_ITERATIONS: usize = 100;

/// A deficit (`1 − x` below equilibrium, `x − 1` above) under which `x` rounds to
/// 1 and the deficit equals its leading asymptotic term to relative 1e-30.
const NEGLIGIBLE_DEFICIT: f64 = 1e-30;

/// Newton iterations on a convex, monotone `g` started on the side of the root
/// where they approach it monotonically (`g(x0) ≥ 0` for decreasing `g` from
/// below; `x0` an upper bound for increasing `g`). `f` returns `(g, g')`.
/// Stops when a step is below `4e-16 · x` or does not move towards the root any
/// more (rounding), and gives up after [`MAX_NEWTON_ITERATIONS`].
fn monotone_newton(mut x: f64, f: impl Fn(f64) -> (f64, f64)) -> Option<f64> {
    let mut previous_step = f64::INFINITY;
    for _ in 0..MAX_NEWTON_ITERATIONS {
        let (value, slope) = f(x);
        if value == 0.0 {
            return Some(x);
        }
        if !(value.is_finite() && slope.is_finite() && slope != 0.0) {
            return None;
        }
        let step = value / slope;
        // Monotone convergence: steps shrink. A step that does not is rounding noise
        // at the root (or the iteration left the side it started on).
        if step.abs() >= previous_step.abs() && step.abs() <= 1e-12 * x.abs() {
            return Some(x);
        }
        let next = x - step;
        if !(next.is_finite() && next > 0.0) {
            return None;
        }
        if step.abs() <= 4e-16 * x.abs() || next == x {
            return Some(next);
        }
        previous_step = step;
        x = next;
    }
    None
}

/// Solve `H(x) = h` for `x ∈ (0, 1)` (the side below equilibrium), `h > 0`:
/// finite and exact for every `h`, `x = 1` once the deficit `1 − x` is below
/// rounding.
fn invert_below(h: f64) -> Option<f64> {
    const SMALL: f64 = 0.5;
    if h <= artanh_minus_identity(SMALL) {
        // H(x) = x³/3 (1 + O(x²)) ≥ x³/3: (3h)^⅓ is an upper bound of the root, and
        // H is convex and increasing (H' = x²/(1 − x²)), so Newton descends onto it.
        let x0 = (3.0 * h).cbrt().min(SMALL);
        return monotone_newton(x0, |x| {
            (artanh_minus_identity(x) - h, x * x / (1.0 - x * x))
        });
    }
    // On the deficit u = 1 − x, which can be far below machine epsilon relative to
    // 1: g(u) = ½ ln((2 − u)/u) − 1 + u − h, convex and decreasing. The exact law
    // u = 2/(1 + e^{2(h + 1 − u)}) gives the lower bound u₀ = 2e/(1 + e) with
    // e = e^{−2(h+1)} (no overflow: e underflows to 0 for large h).
    let e = (-2.0 * (h + 1.0)).exp();
    let u0 = 2.0 * e / (1.0 + e);
    if u0 < NEGLIGIBLE_DEFICIT {
        // u = u₀ (1 + O(u)): x = 1 to machine precision (the asymptotic branch
        // 1 − ā² ≈ 2 e^{−2(t̄+1)} of MODEL.md section 5).
        return Some(1.0 - u0);
    }
    let u = monotone_newton(u0, |u| {
        (
            0.5 * ((2.0 - u) / u).ln() - 1.0 + u - h,
            1.0 - 1.0 / (u * (2.0 - u)),
        )
    })?;
    Some(1.0 - u)
}

/// Solve `H(x) = h` for `x > 1` (above equilibrium), any real `h`.
fn invert_above(h: f64) -> Option<f64> {
    // With w = x − 1 > 0: g(w) = ½ ln(1 + 2/w) − 1 − w − h, convex and decreasing.
    // Lower bounds of the root (g ≥ 0), from which Newton climbs monotonically:
    // - h < −1: ½ ln(1 + 2/w) > 0, so g(−1 − h) > 0;
    // - h < −½: ½ ln(1 + 2/w) ≥ 1/(w + 2), so g ≥ 0 up to the positive root of
    //   (w + 2)(1 + w + h) = 1;
    // - h > −1: the exact law w = 2/(e^{2(h + 1 + w)} − 1) is below
    //   w⁺ = 2/(e^{2(h+1)} − 1), hence above 2/(e^{2(h + 1 + w⁺)} − 1) (sharp for
    //   large h, where w⁺ is small).
    // Each is poor somewhere in [−1, −½]; the largest of the valid ones is not.
    let w0 = if h < -2.0 {
        -1.0 - h
    } else {
        let quadratic = if h < -0.5 {
            0.5 * (-(3.0 + h) + (h * h - 2.0 * h + 5.0).sqrt())
        } else {
            0.0
        };
        let law = if h > -1.0 {
            let upper = 2.0 / (2.0 * (h + 1.0)).exp_m1();
            let e = (-2.0 * (h + 1.0 + upper)).exp();
            2.0 * e / (1.0 - e)
        } else {
            0.0
        };
        if h >= -0.5 && law < NEGLIGIBLE_DEFICIT {
            // w = w₀ (1 + O(w)): x = 1 to machine precision.
            return Some(1.0 + law);
        }
        quadratic.max(law).max((-1.0 - h).max(0.0))
    };
    let w = monotone_newton(w0, |w| {
        (
            0.5 * (2.0 / w).ln_1p() - 1.0 - w - h,
            -1.0 / (w * (2.0 + w)) - 1.0,
        )
    })?;
    Some(1.0 + w)
}

/// Inverse of P30: the reduced contact radius `ā(t̄)` reached `t̄ ≥ 0` after first
/// contact under the indentation law. Accurate to ~1e-15 relative and finite for
/// every finite `t̄ ≥ 0`: exactly 1 once `1 − ā²` is below rounding (`t̄ ≳ 18`).
pub fn indentation_radius(t_bar: f64) -> Result<f64, CircularError> {
    indentation_radius_from(0.0, t_bar)
}

/// The reduced contact radius reached `t_bar ≥ 0` after starting from
/// `abar_initial ≥ 0` under the indentation law (MODEL.md section 5, general form).
/// Works on either side of the equilibrium `ā = 1`; `ā = 1` stays put.
pub fn indentation_radius_from(abar_initial: f64, t_bar: f64) -> Result<f64, CircularError> {
    if !(abar_initial.is_finite() && abar_initial >= 0.0) {
        return Err(CircularError::InvalidRadius { abar: abar_initial });
    }
    if !(t_bar.is_finite() && t_bar >= 0.0) {
        return Err(CircularError::InvalidTime { t_bar });
    }
    if t_bar == 0.0 || abar_initial == 1.0 {
        return Ok(abar_initial);
    }
    let xi = abar_initial * abar_initial;
    let fail = CircularError::NotConverged {
        abar_initial,
        t_bar,
    };
    let x = if xi < 1.0 {
        invert_below(indentation_potential(xi) + t_bar).ok_or(fail)?
    } else {
        invert_above(indentation_potential(xi) + t_bar).ok_or(fail)?
    };
    Ok(x.sqrt())
}

/// Friction of a circular contact (P36): `Ft/F = (√2/3) √Pe0 ā^{9/2}`.
pub fn circular_friction_ratio(abar: f64, pe0: f64) -> f64 {
    std::f64::consts::SQRT_2 / 3.0 * pe0.sqrt() * abar.powf(4.5)
}

/// Whether a circular contact of reduced radius `abar` keeps a non-negative stress
/// at its trailing edge while indenting at `pe0` (MODEL.md section 5):
/// `ā⁵ Pe0 ≤ 1`.
pub fn circle_admissible(abar: f64, pe0: f64) -> bool {
    abar.powi(5) * pe0 <= 1.0
}

/// The largest radius at which a circular contact is admissible while sliding at
/// `pe0` (MODEL.md section 5): `ā = Pe0^{−1/5}`, where `ā⁵ Pe0 = 1`; infinite at
/// `Pe0 = 0` (no sliding: always circular).
pub fn circle_admissible_below(pe0: f64) -> f64 {
    if pe0 > 0.0 {
        pe0.powf(-0.2)
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    #[test]
    fn potential_matches_textbook_forms() {
        for &x in &[1e-4f64, 0.01, 0.2, 0.29, 0.31, 0.5, 0.9, 0.999] {
            let direct = 0.5 * ((1.0 + x) / (1.0 - x)).ln() - x;
            let tol = if x < 0.05 { 1e-6 } else { 1e-13 };
            assert_relative_eq!(indentation_potential(x), direct, max_relative = tol);
        }
        // small-x series: t̄ ≈ ā⁶/3
        assert_relative_eq!(indentation_time(1e-3), 1e-18 / 3.0, max_relative = 1e-6);
    }

    /// Relative accuracy of ā(t̄) from first contact over t̄ ∈ [1e-10, 50]:
    /// against the forward map where it is well conditioned (ā² < 0.9), and against
    /// an independent fixed-point solution of `1 − ā² = 2/(1 + e^{2(t̄ + 1 − (1−ā²))})`
    /// (the exact law written for the deficit) at late times.
    #[test]
    fn inversion_is_accurate_from_first_contact() {
        let mut t = 1e-10;
        while t <= 50.0 {
            let a = indentation_radius(t).unwrap();
            let x = a * a;
            if x < 0.9 {
                // δā/ā = (ā̇/ā) δt̄: convert the residual in time into one in radius
                let residual = (indentation_time(a) - t).abs();
                let relative_radius_error = residual * indentation_rate(a) / a;
                assert!(
                    relative_radius_error < 1e-12,
                    "t={t}: {relative_radius_error}"
                );
            }
            if t > 1.0 {
                let mut u: f64 = 0.5;
                for _ in 0..200 {
                    u = 2.0 / (1.0 + (2.0 * (t + 1.0 - u)).exp());
                }
                let reference = (1.0 - u).sqrt();
                assert_relative_eq!(a, reference, max_relative = 1e-12);
                assert_relative_eq!(1.0 - x, u, max_relative = 1e-6, epsilon = 1e-15);
            }
            t *= 1.7;
        }
    }

    /// Regression: beyond t̄ ≈ 354 the bracket of the old inversion
    /// overflowed and its search never ended. On a logarithmic grid of t̄ from 1e-12
    /// to 1e12 the inverse is finite, monotone, at most 1 and exactly 1 at the top.
    #[test]
    fn inversion_is_finite_and_monotone_from_1e_minus_12_to_1e12() {
        let mut previous = 0.0;
        for k in 0..=2400 {
            let t = 10f64.powf(-12.0 + 24.0 * k as f64 / 2400.0);
            let a = indentation_radius(t).unwrap();
            assert!(a.is_finite() && a > 0.0 && a <= 1.0, "t={t}: {a}");
            assert!(a >= previous, "t={t}: {a} < {previous}");
            previous = a;
        }
        assert_eq!(indentation_radius(1e12).unwrap(), 1.0);
        for &t in &[354.0, 355.0, 400.0, 1e6, 1e20, 1e300, f64::MAX] {
            assert_eq!(indentation_radius(t).unwrap(), 1.0, "t = {t}");
        }
        // the same from above equilibrium and from any start below it
        for &ai in &[1e-300, 1e-3, 0.5, 0.999_999, 1.000_001, 1.5, 10.0] {
            let mut previous_gap = f64::INFINITY;
            for k in 0..=240 {
                let t = 10f64.powf(-12.0 + 24.0 * k as f64 / 240.0);
                let a = indentation_radius_from(ai, t).unwrap();
                assert!(a.is_finite() && a > 0.0, "ai={ai} t={t}: {a}");
                // on the side it started, or exactly at equilibrium once the gap rounds away
                assert!(
                    if ai < 1.0 { a <= 1.0 } else { a >= 1.0 },
                    "ai={ai} t={t}: {a}"
                );
                let gap = (a - 1.0).abs();
                assert!(gap <= previous_gap, "ai={ai} t={t}: {a}");
                previous_gap = gap;
            }
            assert_eq!(indentation_radius_from(ai, 1e12).unwrap(), 1.0, "ai={ai}");
        }
        // far above, H(x) ≈ −x: x = ā² falls by t̄ (a slow contraction)
        let a = indentation_radius_from(1e10, 1e12).unwrap();
        assert_relative_eq!(a * a, 1e20 - 1e12, max_relative = 1e-12);
    }

    /// Around the switch between the inversion's branches (x = ½, the asymptotic
    /// branch, the three lower bounds above equilibrium) the inverse still round-trips.
    #[test]
    fn inversion_round_trips_across_its_branches() {
        let half = indentation_potential(0.5);
        // (the forward map is ill-conditioned as x → 1: checked where 1 − x ≳ 1e-8)
        for &h in &[half * 0.999, half, half * 1.001, 1.0, 3.0, 8.0] {
            let x = indentation_radius(h).unwrap().powi(2);
            assert_relative_eq!(indentation_potential(x), h, max_relative = 1e-9);
        }
        // the asymptotic branch: 1 − x = 2 e^{−2(h+1)} (1 + O(1 − x))
        for &h in &[40.0, 100.0, 354.0, 400.0] {
            let deficit = 1.0 - invert_below(h).unwrap();
            assert_eq!(deficit, 0.0, "h = {h}");
        }
        // above: H(x) = h for h around −2, −1, −½ (x − 1 of order one)
        for &x in &[1.01f64, 1.1, 1.3, 1.6, 2.0, 3.0, 5.0, 50.0, 1e6] {
            let h = indentation_potential(x);
            assert_relative_eq!(invert_above(h).unwrap(), x, max_relative = 1e-13);
        }
    }

    #[test]
    fn inversion_from_any_initial_radius_round_trips() {
        // well separated start and end radii on both sides of equilibrium
        for &(ai, a) in &[
            (0.1, 0.5),
            (0.5, 0.9),
            (0.9, 0.999),
            (0.3, 0.3001),
            (1.0001, 1.00001),
            (1.05, 1.01),
            (1.3, 1.1),
            (2.0, 1.2),
            (5.0, 1.5),
        ] {
            let dt = indentation_time_between(ai, a).unwrap();
            assert!(dt > 0.0);
            let back = indentation_radius_from(ai, dt).unwrap();
            assert_relative_eq!(back, a, max_relative = 1e-12);
        }
        assert!(indentation_time_between(0.5, 1.2).is_none());
        assert!(indentation_time_between(0.5, 0.4).is_none());
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert!(indentation_radius(-1.0).is_err());
        assert!(indentation_radius(f64::NAN).is_err());
        assert!(indentation_radius_from(-0.1, 1.0).is_err());
        assert_eq!(indentation_radius_from(1.0, 3.0).unwrap(), 1.0);
    }

    #[test]
    fn circular_friction_is_the_general_law_for_a_circle() {
        // P28 with A/A0 = ā², I = π/12 gives P36.
        let (a, pe) = (0.8, 2.5);
        let general = (8.0 / (3.0 * std::f64::consts::PI)).sqrt()
            * a
            * a
            * (std::f64::consts::PI / 12.0 * pe).sqrt()
            * a.powf(2.5);
        assert_relative_eq!(
            circular_friction_ratio(a, pe),
            general,
            max_relative = 1e-14
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, rng_seed: proptest::test_runner::RngSeed::Fixed(11), ..ProptestConfig::default() })]

        /// Monotone approach to ā = 1 from both sides.
        #[test]
        fn monotone_approach(ai in 0.0f64..2.5, t1 in 0.0f64..5.0, dt in 1e-6f64..5.0) {
            let a1 = indentation_radius_from(ai, t1).unwrap();
            let a2 = indentation_radius_from(ai, t1 + dt).unwrap();
            if ai < 1.0 {
                prop_assert!(a1 <= a2 && a2 < 1.0);
            } else if ai > 1.0 {
                prop_assert!(a1 >= a2 && a2 > 1.0);
            }
            prop_assert!((1.0 - a2).abs() <= (1.0 - a1).abs());
        }

        /// Semigroup: going t1 then t2 equals going t1 + t2.
        #[test]
        fn semigroup(ai in 0.01f64..2.0, t1 in 0.0f64..2.0, t2 in 0.0f64..2.0) {
            let direct = indentation_radius_from(ai, t1 + t2).unwrap();
            let split = indentation_radius_from(indentation_radius_from(ai, t1).unwrap(), t2).unwrap();
            prop_assert!((direct - split).abs() <= 1e-12 * direct + 1e-15);
        }

        /// Friction ∝ ā^(9/2) for circular contacts.
        #[test]
        fn friction_power_law(a in 0.05f64..1.5, k in 1.01f64..2.0, pe in 0.01f64..10.0) {
            let ratio = circular_friction_ratio(a * k, pe) / circular_friction_ratio(a, pe);
            prop_assert!((ratio / k.powf(4.5) - 1.0).abs() < 1e-12);
        }
    }
}
