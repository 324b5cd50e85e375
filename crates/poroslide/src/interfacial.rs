//! Interfacial friction beside poroelastic dissipation (MODEL.md §11, optional).
//!
//! The paper attributes all friction to poroelastic dissipation; later work of the
//! same group (Ciapa et al. 2024, arXiv 2407.07819) measured on PDMA films an
//! interfacial shear stress growing linearly with `ln v`. The optional friction law is
//!
//! `Ft = c · Ft_poro + A · τ_i(v)`,  `τ_i(v) = τ_0 + β ln(v / v_ref)`,
//!
//! with `Ft_poro` the scaling law of §7 (P28; P36 for a circle), `c` its unknown
//! prefactor, `A` the actual contact area of the model in use (circle `π a²`, the SI
//! shape's `π a² (1 + ζ)/2`, the free line's area) and `v_ref` a stated reference
//! velocity. `τ_i` must stay `≥ 0` over the velocities simulated.
//!
//! The defaults (`c = 1`, `τ_0 = 0`, `β = 0`, `v_ref = 1 µm/s`) give `Ft = Ft_poro`
//! to the last bit: `1 · x + A · 0 = x`.

use serde::Serialize;
use thiserror::Error;

/// The exponent of the poroelastic friction in the contact radius (P38–P39).
pub const PORO_EXPONENT: f64 = 4.5;
/// The exponent of the interfacial friction `A τ_i` in the contact radius.
pub const INTERFACIAL_EXPONENT: f64 = 2.0;

/// An invalid interfacial friction law.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum InterfacialError {
    /// A parameter is not finite, or out of its range.
    #[error("interfacial friction: {name} must be {expected}, got {value}")]
    Parameter {
        /// Which parameter (`friction prefactor c`, `interfacial stress tau_0`, …).
        name: &'static str,
        /// Its range.
        expected: &'static str,
        /// The value given.
        value: f64,
    },
    /// `τ_i(v) < 0` at a velocity the command simulates.
    #[error(
        "interfacial shear stress tau_i(v) = tau_0 + beta ln(v/v_ref) is negative at \
         v = {velocity_m_per_s:.4e} m/s: tau_i = {stress_pa:.4e} Pa (interfacial_stress tau_0 = \
         {stress_0_pa:e} Pa, interfacial_log_slope beta = {log_slope_pa:e} Pa, \
         interfacial_reference_velocity v_ref = {reference_velocity_m_per_s:e} m/s); the law must \
         stay >= 0 over the velocities simulated (MODEL.md section 11)"
    )]
    NegativeStress {
        /// The offending velocity, m/s.
        velocity_m_per_s: f64,
        /// `τ_i` there, Pa.
        stress_pa: f64,
        /// `τ_0`, Pa.
        stress_0_pa: f64,
        /// `β`, Pa.
        log_slope_pa: f64,
        /// `v_ref`, m/s.
        reference_velocity_m_per_s: f64,
    },
}

/// The friction law of MODEL.md §11: `Ft = c · Ft_poro + A · τ_i(v)`,
/// `τ_i(v) = τ_0 + β ln(v / v_ref)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InterfacialFriction {
    /// `c`: prefactor of the poroelastic scaling law (P28), dimensionless, `≥ 0`.
    pub prefactor: f64,
    /// `τ_0`: interfacial shear stress at `v_ref`, Pa.
    pub stress_pa: f64,
    /// `β`: slope of `τ_i` against `ln v`, Pa.
    pub log_slope_pa: f64,
    /// `v_ref`: the reference velocity of `τ_0`, m/s, `> 0`.
    pub reference_velocity_m_per_s: f64,
}

impl Default for InterfacialFriction {
    /// `c = 1`, `τ_0 = 0`, `β = 0`, `v_ref = 1 µm/s`: the paper's friction, all
    /// poroelastic.
    fn default() -> Self {
        InterfacialFriction {
            prefactor: 1.0,
            stress_pa: 0.0,
            log_slope_pa: 0.0,
            reference_velocity_m_per_s: 1e-6,
        }
    }
}

/// One friction force split into its two terms (N): `total = poro + interfacial`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrictionSplit {
    /// `c · Ft_poro`, N.
    pub poro_n: f64,
    /// `A · τ_i(v)`, N.
    pub interfacial_n: f64,
    /// `Ft`, N.
    pub total_n: f64,
}

/// The friction of one contact state under a law (MODEL.md §11), in newtons and as a
/// ratio: what every table of states with a friction law reports.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StateFriction {
    /// The actual contact area `A = (A/A0) π a0²`, m².
    pub contact_area_m2: f64,
    /// The whole `Ft/F = c · Ft_poro/F + A τ_i(v)/F`
    /// ([`InterfacialFriction::friction_ratio`]).
    pub ft_over_f: f64,
    /// The whole `Ft = (Ft/F) · F`, N.
    pub ft_n: f64,
    /// `c · Ft_poro` and `A · τ_i(v)`, N ([`InterfacialFriction::split`]).
    pub split: FrictionSplit,
    /// The interfacial share of the whole friction, `A τ_i / Ft` (0 where `Ft = 0`).
    pub interfacial_share: f64,
}

impl InterfacialFriction {
    /// The friction of a state of poroelastic friction ratio `ft_poro_ratio` (P28,
    /// prefactor 1) and area ratio `area_ratio = A/A0` on a contact of equilibrium
    /// radius `a0_m`, sliding at `velocity_m_per_s` under `load_n`: the area in m²,
    /// the whole friction and its two terms.
    pub fn of_state(
        &self,
        ft_poro_ratio: f64,
        area_ratio: f64,
        a0_m: f64,
        velocity_m_per_s: f64,
        load_n: f64,
    ) -> StateFriction {
        let contact_area_m2 = crate::physics::derived::contact_area_m2(area_ratio, a0_m);
        let split = self.split(ft_poro_ratio * load_n, contact_area_m2, velocity_m_per_s);
        let ft_over_f =
            self.friction_ratio(ft_poro_ratio, contact_area_m2, velocity_m_per_s, load_n);
        let ft_n = ft_over_f * load_n;
        StateFriction {
            contact_area_m2,
            ft_over_f,
            ft_n,
            split,
            interfacial_share: if ft_over_f > 0.0 {
                split.interfacial_n / ft_n
            } else {
                0.0
            },
        }
    }

    /// A law from its four parameters, checked: `c ≥ 0`, `τ_0` and `β` finite,
    /// `v_ref > 0` (all finite). Whether `τ_i ≥ 0` depends on the velocities used:
    /// [`Self::check_velocities`].
    pub fn new(
        prefactor: f64,
        stress_pa: f64,
        log_slope_pa: f64,
        reference_velocity_m_per_s: f64,
    ) -> Result<Self, InterfacialError> {
        let law = InterfacialFriction {
            prefactor,
            stress_pa,
            log_slope_pa,
            reference_velocity_m_per_s,
        };
        law.validate()?;
        Ok(law)
    }

    /// The law from optional parameters as a command line gives them: `None` when
    /// none is given (the caller then keeps its outputs as they were), else the
    /// default with the given ones replaced, checked as by [`Self::new`].
    pub fn from_options(
        prefactor: Option<f64>,
        stress_pa: Option<f64>,
        log_slope_pa: Option<f64>,
        reference_velocity_m_per_s: Option<f64>,
    ) -> Result<Option<Self>, InterfacialError> {
        if prefactor.is_none()
            && stress_pa.is_none()
            && log_slope_pa.is_none()
            && reference_velocity_m_per_s.is_none()
        {
            return Ok(None);
        }
        let d = Self::default();
        Self::new(
            prefactor.unwrap_or(d.prefactor),
            stress_pa.unwrap_or(d.stress_pa),
            log_slope_pa.unwrap_or(d.log_slope_pa),
            reference_velocity_m_per_s.unwrap_or(d.reference_velocity_m_per_s),
        )
        .map(Some)
    }

    /// Check the parameters (see [`Self::new`]).
    pub fn validate(&self) -> Result<(), InterfacialError> {
        let bad = |name, expected, value| {
            Err(InterfacialError::Parameter {
                name,
                expected,
                value,
            })
        };
        if !(self.prefactor.is_finite() && self.prefactor >= 0.0) {
            return bad("friction prefactor c", "finite and >= 0", self.prefactor);
        }
        if !self.stress_pa.is_finite() {
            return bad("interfacial stress tau_0", "finite", self.stress_pa);
        }
        if !self.log_slope_pa.is_finite() {
            return bad("interfacial log slope beta", "finite", self.log_slope_pa);
        }
        let v = self.reference_velocity_m_per_s;
        if !(v.is_finite() && v > 0.0) {
            return bad("interfacial reference velocity v_ref", "finite and > 0", v);
        }
        Ok(())
    }

    /// Whether this is the default law (`c = 1`, `τ_0 = 0`, `β = 0`): all poroelastic.
    pub fn is_default(&self) -> bool {
        self.prefactor == 1.0 && self.stress_pa == 0.0 && self.log_slope_pa == 0.0
    }

    /// Whether the interfacial term vanishes at every velocity (`τ_0 = β = 0`).
    pub fn has_interfacial_term(&self) -> bool {
        self.stress_pa != 0.0 || self.log_slope_pa != 0.0
    }

    /// `τ_i(v) = τ_0 + β ln(v/v_ref)`, Pa, for a sliding velocity `v > 0`; `0` at rest
    /// (`v ≤ 0`: no sliding, no friction). With `β = 0` it is `τ_0` at every `v`.
    pub fn stress_at(&self, velocity_m_per_s: f64) -> f64 {
        if velocity_m_per_s.is_nan() || velocity_m_per_s <= 0.0 {
            return 0.0;
        }
        if self.log_slope_pa == 0.0 {
            return self.stress_pa;
        }
        self.stress_pa
            + self.log_slope_pa * (velocity_m_per_s / self.reference_velocity_m_per_s).ln()
    }

    /// Refuse a law with `τ_i(v) < 0` at one of `velocities_m_per_s` (non-positive
    /// velocities, holds, are skipped). `τ_i` is linear in `ln v`, so checking the
    /// smallest and largest velocity of a range covers all of it.
    pub fn check_velocities(&self, velocities_m_per_s: &[f64]) -> Result<(), InterfacialError> {
        self.validate()?;
        for &v in velocities_m_per_s.iter().filter(|v| **v > 0.0) {
            let stress = self.stress_at(v);
            if stress.is_nan() || stress < 0.0 {
                return Err(InterfacialError::NegativeStress {
                    velocity_m_per_s: v,
                    stress_pa: stress,
                    stress_0_pa: self.stress_pa,
                    log_slope_pa: self.log_slope_pa,
                    reference_velocity_m_per_s: self.reference_velocity_m_per_s,
                });
            }
        }
        Ok(())
    }

    /// The whole `Ft/F = c · (Ft_poro/F) + A τ_i(v)/F` from the poroelastic friction
    /// ratio `ft_poro_ratio` (P28, prefactor 1), the actual contact area `area_m2`
    /// and the load `load_n`. Computed in ratio space so that the default law
    /// returns `ft_poro_ratio` itself, bit for bit.
    pub fn friction_ratio(
        &self,
        ft_poro_ratio: f64,
        area_m2: f64,
        velocity_m_per_s: f64,
        load_n: f64,
    ) -> f64 {
        self.prefactor * ft_poro_ratio + area_m2 * self.stress_at(velocity_m_per_s) / load_n
    }

    /// The friction of a state: `c · Ft_poro` and `A τ_i(v)` from the poroelastic
    /// friction `ft_poro_n` (P28, prefactor 1) and the actual contact area `area_m2`.
    pub fn split(&self, ft_poro_n: f64, area_m2: f64, velocity_m_per_s: f64) -> FrictionSplit {
        let poro_n = self.prefactor * ft_poro_n;
        let interfacial_n = area_m2 * self.stress_at(velocity_m_per_s);
        FrictionSplit {
            poro_n,
            interfacial_n,
            total_n: poro_n + interfacial_n,
        }
    }
}

/// The mixed law normalized by its steady value, as a function of `x = a/a_s` for a
/// contact whose area scales as `a²` (circle, or a shape that does not change):
/// `Ft/F_s = (1 − s) x^{9/2} + s x²`, with `s` the interfacial share of the steady
/// friction, `s = A_s τ_i / F_s` (MODEL.md §11).
pub fn mixed_friction_ratio(share: f64, x: f64) -> f64 {
    (1.0 - share) * x.powf(PORO_EXPONENT) + share * x.powf(INTERFACIAL_EXPONENT)
}

/// The exponent `n` of the power law `Ft/F_s = (a/a_s)^n` that the regression of
/// `ln(Ft/F_s)` on `ln(a/a_s)` (through the origin, as `fit power-law` does) finds
/// on data that follow the mixed law exactly at the radius ratios `x` (all `> 0`):
/// `n = Σ ln y ln x / Σ (ln x)²` with `y = `[`mixed_friction_ratio`]. `9/2` for
/// `s = 0`, 2 for `s = 1`; `None` when no `x` differs from 1 or the share is outside
/// `[0, 1]`.
pub fn apparent_exponent(share: f64, x: &[f64]) -> Option<f64> {
    if !(0.0..=1.0).contains(&share) {
        return None;
    }
    let x: Vec<f64> = x
        .iter()
        .copied()
        .filter(|v| *v > 0.0 && v.is_finite())
        .collect();
    let y: Vec<f64> = x
        .iter()
        .map(|&xi| mixed_friction_ratio(share, xi))
        .collect();
    power_law_exponent(&x, &y)
}

/// The exponent `n` of a power law `y = xⁿ` fitted to the pairs `(x, y)` as
/// `fit power-law` fits Fig. 5's collapse (MODEL.md §6, P38–P39): least squares of
/// `ln y` on `ln x` through the origin, `n = Σ ln x ln y / Σ (ln x)²`, over the
/// pairs with both values positive and finite. `None` when no such `x` differs
/// from 1.
pub fn power_law_exponent(x: &[f64], y: &[f64]) -> Option<f64> {
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (&xi, &yi) in x
        .iter()
        .zip(y)
        .filter(|(x, y)| **x > 0.0 && x.is_finite() && **y > 0.0 && y.is_finite())
    {
        let lx = xi.ln();
        sxy += yi.ln() * lx;
        sxx += lx * lx;
    }
    (sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_change_nothing() {
        let law = InterfacialFriction::default();
        assert!(law.is_default() && !law.has_interfacial_term());
        for &f in &[0.0, 1.234e-3, 0.16, 7.0e5] {
            let s = law.split(f, 5.1e-8, 45e-6);
            assert_eq!(s.total_n.to_bits(), f.to_bits());
            assert_eq!(s.poro_n.to_bits(), f.to_bits());
            assert_eq!(s.interfacial_n, 0.0);
            let r = law.friction_ratio(f, 5.1e-8, 45e-6, 0.2);
            assert_eq!(r.to_bits(), f.to_bits());
        }
    }

    #[test]
    fn stress_grows_with_ln_v() {
        let law = InterfacialFriction::new(1.0, 20e3, 5e3, 1e-6).unwrap();
        assert_eq!(law.stress_at(1e-6), 20e3);
        assert!((law.stress_at(10e-6) - (20e3 + 5e3 * 10f64.ln())).abs() < 1e-9);
        assert_eq!(law.stress_at(0.0), 0.0);
        let s = law.split(0.1, 2e-8, 10e-6);
        assert!((s.total_n - (0.1 + 2e-8 * law.stress_at(10e-6))).abs() < 1e-15);
    }

    #[test]
    fn negative_stress_is_refused_with_the_velocity() {
        let law = InterfacialFriction::new(1.0, 5e3, 5e3, 1e-6).unwrap();
        assert!(law.check_velocities(&[1e-6, 45e-6]).is_ok());
        // 5 kPa + 5 kPa ln(0.1) < 0 at 0.1 µm/s
        let e = law.check_velocities(&[45e-6, 0.1e-6]).unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("1.0000e-7 m/s") && m.contains("tau_0") && m.contains("v_ref"),
            "{m}"
        );
        assert!(InterfacialFriction::new(-1.0, 0.0, 0.0, 1e-6).is_err());
        assert!(InterfacialFriction::new(1.0, f64::NAN, 0.0, 1e-6).is_err());
        assert!(InterfacialFriction::new(1.0, 0.0, 0.0, 0.0).is_err());
    }

    /// On exact power laws the fitted exponent is theirs; pairs that have no
    /// logarithm are left out; nothing to fit gives none.
    #[test]
    fn power_law_exponent_recovers_exact_power_laws() {
        let x = [0.5, 0.8, 1.0, 1.3, 2.0];
        for n in [-1.5, 2.0, 4.5] {
            let y: Vec<f64> = x.iter().map(|v: &f64| v.powf(n)).collect();
            let fitted = power_law_exponent(&x, &y).unwrap();
            assert!((fitted - n).abs() < 1e-14, "{n}: {fitted}");
        }
        let fitted = power_law_exponent(&[0.5, -1.0, 2.0, 3.0], &[0.25, 1.0, 4.0, 0.0]);
        assert!((fitted.unwrap() - 2.0).abs() < 1e-14);
        assert_eq!(power_law_exponent(&[1.0, 1.0], &[2.0, 3.0]), None);
        assert_eq!(power_law_exponent(&[], &[]), None);
    }

    #[test]
    fn apparent_exponent_falls_from_nine_halves_to_two() {
        let x: Vec<f64> = (0..41).map(|i| 0.85 + 0.3 * i as f64 / 40.0).collect();
        assert!((apparent_exponent(0.0, &x).unwrap() - 4.5).abs() < 1e-12);
        assert!((apparent_exponent(1.0, &x).unwrap() - 2.0).abs() < 1e-12);
        let mid = apparent_exponent(0.3, &x).unwrap();
        // to first order in ln x: n ≈ 4.5 (1 − s) + 2 s
        assert!((mid - (4.5 * 0.7 + 2.0 * 0.3)).abs() < 0.05, "{mid}");
        assert!(apparent_exponent(0.3, &[1.0, 1.0]).is_none());
        assert!(apparent_exponent(1.5, &x).is_none());
    }
}
