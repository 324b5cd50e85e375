//! The derived quantities of a contact state (MODEL.md §7, "Derived quantities"),
//! the force balance that closes a shape (P24) and the domain of the reduced state:
//! one definition, used by every model (the circle of §5, the SI shape of §7, the
//! free line of §10).
//!
//! All reduced (MODEL.md §4): lengths in units of `a0` (of `a` inside the shape),
//! forces in units of `2F/π`, so the applied load is `π/2`. A shape enters through
//! its integrals over the contact `r̄ ≤ ρ̄(θ)` in units of `a`: the reduced area
//! `Ā = ∬ r̄ dr̄ dθ`, the elastic integral `E = ∬ (1 − r̄²) r̄ dr̄ dθ`, the lift
//! integral `L = ∬ g_adv r̄ dr̄ dθ`, the indentation integral `K = ∬ g_ind r̄ dr̄ dθ`
//! and the dissipation integral `I` (P27). For a circle `Ā = π`, `E = π/2`,
//! `L = 0`, `K = π`, `I = π/12`.

use std::f64::consts::{FRAC_PI_2, PI};

/// Largest Péclet number `Pe0` the shape solvers accept.
pub const PECLET_MAX: f64 = 100.0;

/// Largest reduced radius `ā = a/a0` the shape solvers accept.
pub const RADIUS_MAX: f64 = 10.0;

/// Dissipation integral of a circle, `I = π/12` (P27).
pub const CIRCLE_DISSIPATION: f64 = PI / 12.0;

/// A reduced state outside the domain of the shape solvers (the SI's and the free
/// line's, which report it as it is).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum DomainError {
    /// `Pe0` negative, non-finite or above [`PECLET_MAX`].
    #[error("invalid Péclet number Pe0 = {pe0}: expected finite 0 ≤ Pe0 ≤ 100")]
    Peclet {
        /// The offending Péclet number.
        pe0: f64,
    },
    /// `ā` non-finite or outside `(0, RADIUS_MAX]`.
    #[error("invalid reduced contact radius ā = {abar}: expected finite 0 < ā ≤ 10")]
    Radius {
        /// The offending reduced radius.
        abar: f64,
    },
}

/// The Péclet number of a shape solve: finite, `0 ≤ Pe0 ≤ 100`.
pub fn check_peclet(pe0: f64) -> Result<(), DomainError> {
    if pe0.is_finite() && (0.0..=PECLET_MAX).contains(&pe0) {
        Ok(())
    } else {
        Err(DomainError::Peclet { pe0 })
    }
}

/// The reduced radius of an instantaneous state: finite, `0 < ā ≤ 10`.
pub fn check_radius(abar: f64) -> Result<(), DomainError> {
    if abar.is_finite() && abar > 0.0 && abar <= RADIUS_MAX {
        Ok(())
    } else {
        Err(DomainError::Radius { abar })
    }
}

/// Friction of the scaling law P28, `Ft/F = √(8/(3π)) · (A/A0) · √(I Pe0) · ā^{5/2}`,
/// from the area ratio `A/A0`, the dissipation integral `I` (a negative `I`, a
/// quadrature's rounding, counts as 0), `Pe0 ≥ 0` and `ā > 0`. For a circle
/// (`A/A0 = ā²`, `I = π/12`) it is P36 (see [`super::circular::circular_friction_ratio`]).
pub fn friction_ratio(area_ratio: f64, dissipation_integral: f64, pe0: f64, abar: f64) -> f64 {
    (8.0 / (3.0 * PI)).sqrt()
        * area_ratio
        * (dissipation_integral.max(0.0) * pe0).sqrt()
        * abar.powf(2.5)
}

/// Contact area over that of the equilibrium circle, `A/A0 = ā² Ā/π` (MODEL.md §7),
/// from `ā` and the reduced area `Ā` of the shape.
pub fn area_ratio(abar: f64, reduced_area: f64) -> f64 {
    abar * abar * reduced_area / PI
}

/// The contact area in m², `A = (A/A0) · π a0²`, from the area ratio and `a0` in
/// metres: the `A` of the interfacial friction (MODEL.md §11).
pub fn contact_area_m2(area_ratio: f64, a0_m: f64) -> f64 {
    area_ratio * (PI * a0_m * a0_m)
}

/// Lift force `F̄_lift = ā² ∬ p̄ᵒ r̄ dr̄ dθ = ā⁵ Pe0 L` (units of `2F/π`; MODEL.md §7),
/// from `ā`, `Pe0` and the shape's lift integral `L`.
pub fn lift(abar: f64, pe0: f64, lift_integral: f64) -> f64 {
    abar.powi(5) * pe0 * lift_integral
}

/// Elastic load `F̄_el = ā⁴ E` (units of `2F/π`; MODEL.md §7), from `ā` and the
/// shape's elastic integral `E` (`π/2` for a circle).
pub fn elastic_load(abar: f64, elastic_integral: f64) -> f64 {
    abar.powi(4) * elastic_integral
}

/// The steady radius of a shape (MODEL.md §7 "Steady sliding", force balance P24 at
/// `ā̇ = 0`): the root of `ā⁴ E + ā⁵ c = π/2` with `c = Pe0 L`, by Newton's method
/// safeguarded by bisection on `[0, 1.5 (π/(2E))^{1/4}]` (narrowed to
/// `(π/(2E))^{1/4}` where `c ≥ 0`, which bounds the root), started from `guess`.
/// `None` where `E ≤ 0` or is NaN, where the bracket holds no root, or after 100
/// steps.
pub fn steady_radius(elastic_integral: f64, lift_coefficient: f64, guess: f64) -> Option<f64> {
    let (e, c) = (elastic_integral, lift_coefficient);
    let f = |a: f64| a.powi(4) * e + a.powi(5) * c - FRAC_PI_2;
    let df = |a: f64| 4.0 * a.powi(3) * e + 5.0 * a.powi(4) * c;
    let mut lo = 0.0;
    let no_lift_radius = (FRAC_PI_2 / e).powf(0.25);
    let mut hi = no_lift_radius * 1.5;
    if e.is_nan() || e <= 0.0 || f(hi) < 0.0 {
        return None;
    }
    if c >= 0.0 {
        hi = hi.min(no_lift_radius * (1.0 + 1e-12));
    }
    let mut x = guess.clamp(lo + 1e-3, hi);
    for _ in 0..100 {
        let fx = f(x);
        if fx > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let step = fx / df(x);
        let mut xn = x - step;
        if !(xn > lo && xn < hi && xn.is_finite()) {
            xn = 0.5 * (lo + hi);
        }
        if (xn - x).abs() <= 1e-15 * x.max(1e-300) + 1e-16 {
            return Some(xn);
        }
        x = xn;
        if hi - lo < 1e-15 {
            return Some(x);
        }
    }
    None
}

/// The rate of an instantaneous state from the force balance P24 on its shape,
/// `ā³ Pe0 L + ā³ ā̇ K + ā² E = π/(2ā²)`, solved for
/// `ā̇ = (π/(2ā²) − ā² E − ā³ Pe0 L)/(ā³ K)`, from `ā > 0`, `Pe0` and the shape's
/// elastic, lift and indentation integrals `E`, `L`, `K`. For a circle it is the
/// indentation law P29 (see [`super::circular::indentation_rate`]).
pub fn rate_from_balance(
    abar: f64,
    pe0: f64,
    elastic_integral: f64,
    lift_integral: f64,
    indentation_integral: f64,
) -> f64 {
    let a2 = abar * abar;
    (FRAC_PI_2 / a2 - a2 * elastic_integral - a2 * abar * pe0 * lift_integral)
        / (a2 * abar * indentation_integral)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::circular::{circular_friction_ratio, indentation_rate};
    use approx::assert_relative_eq;

    /// On a circle (`Ā = π`, `E = π/2`, `L = 0`, `K = π`, `I = π/12`) the general
    /// laws are the closed forms of MODEL.md §5: P36, P29 and `ā_s = 1`.
    #[test]
    fn on_a_circle_the_general_laws_are_the_closed_forms() {
        for (abar, pe0) in [(0.3, 0.5), (1.0, 1.0), (1.4, 0.2), (0.8, 1.9)] {
            let area = area_ratio(abar, PI);
            assert_relative_eq!(area, abar * abar, max_relative = 1e-15);
            assert_relative_eq!(
                friction_ratio(area, CIRCLE_DISSIPATION, pe0, abar),
                circular_friction_ratio(abar, pe0),
                max_relative = 1e-14
            );
            assert_relative_eq!(
                rate_from_balance(abar, pe0, FRAC_PI_2, 0.0, PI),
                indentation_rate(abar),
                max_relative = 1e-13,
                epsilon = 1e-15
            );
            assert_eq!(lift(abar, pe0, 0.0), 0.0);
            assert_relative_eq!(elastic_load(abar, FRAC_PI_2), FRAC_PI_2 * abar.powi(4));
        }
        // (the Newton iteration stops on a relative step of 1e-15: a few ulps)
        assert_relative_eq!(
            steady_radius(FRAC_PI_2, 0.0, 0.7).unwrap(),
            1.0,
            max_relative = 1e-14
        );
    }

    /// The steady radius solves its force balance, from any guess, with lift of
    /// either sign; an elastic integral that is not positive has none.
    #[test]
    fn the_steady_radius_solves_the_force_balance() {
        for (e, c) in [(1.2, 0.4), (0.9, 3.0), (FRAC_PI_2, -0.2), (2.0, 0.0)] {
            for guess in [0.0, 0.5, 1.0, 5.0] {
                let a = steady_radius(e, c, guess).unwrap();
                let balance = a.powi(4) * e + a.powi(5) * c;
                assert_relative_eq!(balance, FRAC_PI_2, max_relative = 1e-14);
            }
        }
        assert_eq!(steady_radius(0.0, 1.0, 1.0), None);
        assert_eq!(steady_radius(f64::NAN, 1.0, 1.0), None);
    }

    /// The rate is the one that closes the force balance P24.
    #[test]
    fn the_rate_closes_the_force_balance() {
        let (abar, pe0, e, l, k) = (0.85, 6.0, 1.3, 0.02, 2.9);
        let rate = rate_from_balance(abar, pe0, e, l, k);
        let a3 = abar.powi(3);
        let lhs = a3 * pe0 * l + a3 * rate * k + abar * abar * e;
        assert_relative_eq!(lhs, FRAC_PI_2 / (abar * abar), max_relative = 1e-14);
    }

    #[test]
    fn the_domain_is_checked_with_its_numbers() {
        assert!(check_peclet(0.0).is_ok() && check_peclet(100.0).is_ok());
        assert_eq!(check_peclet(100.5), Err(DomainError::Peclet { pe0: 100.5 }));
        assert!(check_peclet(f64::NAN).is_err() && check_peclet(-1e-9).is_err());
        assert!(check_radius(10.0).is_ok());
        assert_eq!(check_radius(0.0), Err(DomainError::Radius { abar: 0.0 }));
        assert!(check_radius(f64::INFINITY).is_err());
        assert_relative_eq!(contact_area_m2(0.5, 2.0), 2.0 * PI);
    }
}
