//! The approximate high-Pe transient law (MODEL.md section 6, main text P31–P34 and
//! P38–P39): the lift is lumped into a constant effective load reached as soon as
//! sliding starts, so the contact relaxes to its steady radius `a_s` by the
//! indentation law of section 5 written in `ã = a/a_s`, `t̃ = t/τ_s`.
//!
//! Each formula lives here once; the approximate contact model, the synthetic data,
//! the transient fit and the figures all call these.

use crate::physics::circular::{indentation_radius_from, CircularError};

/// The relaxation time of P34, `τ_s = τ(a_s) = τ a_s²/a0² = τ ā_s²` (MODEL.md §6):
/// the poroelastic time of a contact of radius `a_s`. Seconds if `tau_s` is; the
/// paper's prediction for Fig. 4 is ≈ 17 s (it fits 7 s).
pub fn relaxation_time(tau_s: f64, steady_abar: f64) -> f64 {
    tau_s * steady_abar * steady_abar
}

/// P34: the radius over the steady radius, `ã = a/a_s`, a reduced time
/// `t̃ = t/τ_s ≥ 0` after sliding started from `ã_ini = a_ini/a_s` — the indentation
/// law (P29) in tilde variables, solved in closed form (MODEL.md §5, §6). `ã_ini < 1`
/// rises monotonically (undershoot), `ã_ini > 1` falls (overshoot: a friction peak).
pub fn approximate_radius_ratio(
    initial_over_steady: f64,
    t_over_relaxation: f64,
) -> Result<f64, CircularError> {
    indentation_radius_from(initial_over_steady, t_over_relaxation)
}

/// P38–P39: friction relative to its steady value, `Ft/F_s ≈ (a/a_s)^{9/2}`
/// (MODEL.md §6); also the peak height `F_peak/F_s` after a hold that left the
/// contact at `a(t_sta)/a_s > 1` (§8).
pub fn approximate_friction_ratio(radius_over_steady: f64) -> f64 {
    radius_over_steady.powf(4.5)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::circular::indentation_rate;

    /// P34 solves `ã⁴(1 + 2ã dã/dt̃) = 1`: a centred difference of the closed form
    /// against the law's rate.
    #[test]
    fn p34_solves_its_own_law() {
        for &start in &[0.5, 0.89, 1.05, 1.3] {
            for &t in &[0.05, 0.3, 1.0, 2.5] {
                let h = 1e-5;
                let d = (approximate_radius_ratio(start, t + h).unwrap()
                    - approximate_radius_ratio(start, t - h).unwrap())
                    / (2.0 * h);
                let a = approximate_radius_ratio(start, t).unwrap();
                assert!((d - indentation_rate(a)).abs() <= 1e-6 * (1.0 + d.abs()));
            }
        }
    }

    #[test]
    fn relaxation_time_and_friction_scale_as_stated() {
        assert_eq!(relaxation_time(19.0, 0.5), 4.75);
        assert!((approximate_friction_ratio(1.1) - 1.1f64.powf(4.5)).abs() < 1e-15);
        assert_eq!(approximate_friction_ratio(1.0), 1.0);
    }
}
