//! Where a contact is in tension: the most tensile contact stress `σ̄_min` and the
//! lowest pore pressure `p̄_min` over the contact, and where they sit (MODEL.md §4).
//!
//! The fields are polynomials in `(x̄, ȳ)` inside the contact (P26: a cubic plus the
//! real part of a power series in `z = x̄ + iȳ`), so their gradient and Hessian are
//! exact: a coarse polar grid over the contact picks the basin, and Newton's method
//! on the analytic gradient, kept inside the contact by halving its step, converges
//! on the minimum. On the line `p̄ = 0` (to the series residual); a minimum that the
//! iteration pushes against the line is reported as such (`on_line`).

use std::f64::consts::PI;

use serde::Serialize;

use super::field::ContactField;
use super::{ContactModel, ContactState, ModelError};
use crate::physics::parameters::CAVITATION_PECLET;

/// Solver knobs of the search for the minima of a field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtremaConfig {
    /// Angles of the coarse polar grid on `θ ∈ [0, π]` (the fields are even in θ).
    pub angles: usize,
    /// Radii of the coarse grid on each ray, from the centre to the line.
    pub radii: usize,
    /// Newton stops when its step is shorter than this (units of `a`).
    pub step_tolerance: f64,
    /// Newton iterations at most.
    pub max_iterations: usize,
}

impl Default for ExtremaConfig {
    fn default() -> Self {
        Self {
            angles: 33,
            radii: 17,
            step_tolerance: 1e-13,
            max_iterations: 100,
        }
    }
}

/// Which field to minimize.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldQuantity {
    /// The pore pressure `p̄`.
    Pressure = 0,
    /// The contact stress `σ̄ = p̄ + ā²(1 − r̄²)`.
    Stress = 1,
}

/// The lowest value of a field over the contact and where it sits (units of `P`
/// and `a`; on the half `ȳ ≥ 0`, the fields being even in `ȳ`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FieldExtremum {
    /// The value (units of `P = 2F/(π a0²)`).
    pub value: f64,
    /// Polar radius `r̄ = r/a`.
    pub r_bar: f64,
    /// Polar angle θ in radians, in `[0, π]` (π: on the axis behind the centre).
    pub theta: f64,
    /// `x̄ = r̄ cos θ` (the sliding direction).
    pub x_bar: f64,
    /// `ȳ = r̄ sin θ ≥ 0`.
    pub y_bar: f64,
    /// The minimum lies on the contact line (within 1e-9 of it): the field is
    /// nowhere inside lower than on its line.
    pub on_line: bool,
}

/// The tension a contact sustains (MODEL.md §4): its most tensile contact stress
/// and lowest pore pressure, reduced and, with the pressure scale of a setup, in MPa
/// (`None` without one). Serialized flat: the cavitation columns of a sweep. Its
/// `Default` (zeros, no MPa) serves to list those columns.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct CavitationReport {
    /// `σ̄_min`, units of `P`.
    pub min_stress_bar: f64,
    /// `σ_min` in MPa.
    pub min_stress_mpa: Option<f64>,
    /// Where: `x̄ = x/a`.
    pub min_stress_x_bar: f64,
    /// Where: `ȳ = y/a ≥ 0`.
    pub min_stress_y_bar: f64,
    /// `σ̄_min` sits on the contact line (no tension inside the contact).
    pub min_stress_on_line: bool,
    /// `p̄_min`, units of `P`.
    pub min_pressure_bar: f64,
    /// `p_min` in MPa.
    pub min_pressure_mpa: Option<f64>,
    /// Where: `x̄ = x/a`.
    pub min_pressure_x_bar: f64,
    /// Where: `ȳ = y/a ≥ 0`.
    pub min_pressure_y_bar: f64,
    /// `p̄_min` sits on the contact line.
    pub min_pressure_on_line: bool,
}

impl CavitationReport {
    /// The report of `field`; `pressure_scale_pa` is `P = 2F/(π a0²)` of a setup
    /// (Pa), for the values in MPa.
    pub fn of(field: &ContactField, pressure_scale_pa: Option<f64>) -> Self {
        let config = ExtremaConfig::default();
        let (s, p) = field.minima(&config);
        let mpa = |v: f64| pressure_scale_pa.map(|scale| v * scale * 1e-6);
        Self {
            min_stress_bar: s.value,
            min_stress_mpa: mpa(s.value),
            min_stress_x_bar: s.x_bar,
            min_stress_y_bar: s.y_bar,
            min_stress_on_line: s.on_line,
            min_pressure_bar: p.value,
            min_pressure_mpa: mpa(p.value),
            min_pressure_x_bar: p.x_bar,
            min_pressure_y_bar: p.y_bar,
            min_pressure_on_line: p.on_line,
        }
    }

    /// A sentence for a warning: the tension at `pe0` beside the paper's
    /// observation (cavitation in every experiment above Pe ≈ 10 at F = 200 mN).
    pub fn statement(&self, pe0: f64) -> String {
        let where_ = |x: f64, y: f64| {
            if y == 0.0 {
                format!("on the sliding axis at x/a = {x:.3}")
            } else {
                format!("at x/a = {x:.3}, y/a = ±{y:.3}")
            }
        };
        let value = |bar: f64, mpa: Option<f64>| match mpa {
            Some(m) => format!("{m:.3} MPa ({bar:.4} P)"),
            None => format!("{bar:.4} P"),
        };
        let tension = if self.min_stress_bar < 0.0 {
            format!(
                "the contact sustains a tension, σ_min = {} {}",
                value(self.min_stress_bar, self.min_stress_mpa),
                where_(self.min_stress_x_bar, self.min_stress_y_bar)
            )
        } else {
            "the contact stress is nowhere tensile".to_string()
        };
        format!(
            "Pe0 = {pe0:.3}: {tension}; lowest pore pressure {} {}; the paper observed \
             cavitation in every experiment above Pe ≈ 10 (F = 200 mN)",
            value(self.min_pressure_bar, self.min_pressure_mpa),
            where_(self.min_pressure_x_bar, self.min_pressure_y_bar)
        )
    }
}

/// The [`CavitationReport`] of each state (each solved by `model`), computed in
/// parallel and returned in order; `pressure_scale_pa` as in
/// [`CavitationReport::of`]. A state whose model has no field gives that error.
pub fn cavitation_reports(
    model: &dyn ContactModel,
    states: &[ContactState],
    pressure_scale_pa: Option<f64>,
) -> Vec<Result<CavitationReport, ModelError>> {
    use rayon::prelude::*;
    states
        .par_iter()
        .map(|s| Ok(CavitationReport::of(&model.field(s)?, pressure_scale_pa)))
        .collect()
}

/// The warning for a state above the Péclet number where the paper observed
/// cavitation ([`CAVITATION_PECLET`]): the tension computed from the state
/// ([`CavitationReport::statement`]), or, for a model without a field, the paper's
/// observation and why no tension is given. `None` at or below that Péclet number.
pub fn cavitation_warning(
    model: &dyn ContactModel,
    state: &ContactState,
    pressure_scale_pa: Option<f64>,
) -> Option<String> {
    if state.pe0 <= CAVITATION_PECLET {
        return None;
    }
    Some(match model.field(state) {
        Ok(field) => CavitationReport::of(&field, pressure_scale_pa).statement(state.pe0),
        Err(e) => format!(
            "Pe0 = {:.3} > {CAVITATION_PECLET}: the paper observed cavitation in this regime \
             (no tension computed: {e})",
            state.pe0
        ),
    })
}

/// [`cavitation_warning`] for the steady state of `model` at `pe0` (solved here
/// only above [`CAVITATION_PECLET`]); where it has none, the paper's observation
/// and why no tension is given.
pub fn steady_cavitation_warning(
    model: &dyn ContactModel,
    pe0: f64,
    pressure_scale_pa: Option<f64>,
) -> Option<String> {
    if pe0 <= CAVITATION_PECLET {
        return None;
    }
    match model.steady(pe0) {
        Ok(s) => cavitation_warning(model, &s, pressure_scale_pa),
        Err(e) => Some(format!(
            "Pe0 = {pe0:.3} > {CAVITATION_PECLET}: the paper observed cavitation in this \
             regime (no steady state to compute the tension from: {e})"
        )),
    }
}

/// Value, gradient and Hessian of a field at `(x̄, ȳ)`.
type Jet = (f64, [f64; 2], [f64; 3]);

impl ContactField {
    /// The lowest value of `quantity` over the closed contact and where it sits: the
    /// best point of a coarse polar grid (`config.angles × config.radii`), refined by
    /// Newton's method on the exact gradient and Hessian, each step halved until it
    /// stays inside the contact and does not raise the field.
    pub fn minimum(&self, quantity: FieldQuantity, config: &ExtremaConfig) -> FieldExtremum {
        let starts = self.coarse_minima(config);
        self.refine(quantity, starts[quantity as usize], config)
    }

    /// [`Self::minimum`] of the contact stress and of the pore pressure, from one
    /// pass of the coarse grid: `(σ̄_min, p̄_min)`.
    pub fn minima(&self, config: &ExtremaConfig) -> (FieldExtremum, FieldExtremum) {
        let starts = self.coarse_minima(config);
        (
            self.refine(
                FieldQuantity::Stress,
                starts[FieldQuantity::Stress as usize],
                config,
            ),
            self.refine(
                FieldQuantity::Pressure,
                starts[FieldQuantity::Pressure as usize],
                config,
            ),
        )
    }

    /// The lowest point `(value, x̄, ȳ)` of each quantity (indexed by
    /// [`FieldQuantity`]) on the coarse polar grid, the series summed once per
    /// point with the combined coefficients `ā³(Pe0 α_n + ā̇ β_n)`. The axis rays
    /// get `ȳ = 0` exactly, which Newton keeps (the fields are even in `ȳ`), so a
    /// minimum on the axis is reported at θ = 0 or π.
    fn coarse_minima(&self, config: &ExtremaConfig) -> [(f64, f64, f64); 2] {
        let a3 = self.abar.powi(3);
        let (adv, ind) = (a3 * self.pe0, a3 * self.abar_dot);
        let n = self.alpha.len().max(self.beta.len());
        let combined: Vec<f64> = (0..n)
            .map(|k| {
                adv * self.alpha.get(k).copied().unwrap_or(0.0)
                    + ind * self.beta.get(k).copied().unwrap_or(0.0)
            })
            .collect();
        let elastic = self.abar * self.abar;
        let (na, nr) = (config.angles.max(2), config.radii.max(2));
        let mut best = [(f64::INFINITY, 0.0, 0.0); 2];
        for i in 0..na {
            let t = PI * i as f64 / (na - 1) as f64;
            let (sin, cos) = if i == 0 {
                (0.0, 1.0)
            } else if i == na - 1 {
                (0.0, -1.0)
            } else {
                t.sin_cos()
            };
            let rho = self.rho(t);
            for j in 0..nr {
                let r = rho * j as f64 / (nr - 1) as f64;
                let (x, y) = (r * cos, r * sin);
                let s = 1.0 - r * r;
                let pressure = adv * x * s
                    + 2.0 * ind * s
                    + crate::series::harmonic_sum(&combined, r, cos, sin);
                for (k, v) in [pressure, pressure + elastic * s].into_iter().enumerate() {
                    if v < best[k].0 {
                        best[k] = (v, x, y);
                    }
                }
            }
        }
        best
    }

    /// Newton's method from `start` (a point of the coarse grid) on `quantity`.
    fn refine(
        &self,
        quantity: FieldQuantity,
        start: (f64, f64, f64),
        config: &ExtremaConfig,
    ) -> FieldExtremum {
        let value = |r: f64, t: f64| {
            let v = self.at(r, t);
            match quantity {
                FieldQuantity::Pressure => v.pressure,
                FieldQuantity::Stress => v.stress,
            }
        };
        let best = start;
        let (mut x, mut y) = (best.1, best.2);
        // strictly inside (no slack), so that the iteration never steps beyond the line
        let inside = |x: f64, y: f64| x.hypot(y) <= self.rho(y.atan2(x));
        for _ in 0..config.max_iterations {
            let (f, g, h) = self.jet(quantity, x, y);
            let [hxx, hxy, hyy] = h;
            let det = hxx * hyy - hxy * hxy;
            // Newton where the Hessian is positive definite, else steepest descent
            // over a tenth of the contact.
            let step = if hxx > 0.0 && det > 0.0 {
                [
                    (-g[0] * hyy + g[1] * hxy) / det,
                    (g[0] * hxy - g[1] * hxx) / det,
                ]
            } else {
                let norm = g[0].hypot(g[1]);
                if norm == 0.0 {
                    break;
                }
                [-0.1 * g[0] / norm, -0.1 * g[1] / norm]
            };
            let mut scale = 1.0;
            let accepted = loop {
                let (nx, ny) = (x + scale * step[0], y + scale * step[1]);
                let length = scale * step[0].hypot(step[1]);
                // a short step is in Newton's quadratic basin: the change of the
                // field is then below its rounding, and only the inside test counts
                if inside(nx, ny) && (length < 1e-6 || self.jet(quantity, nx, ny).0 <= f) {
                    break Some((nx, ny, length));
                }
                scale *= 0.5;
                if scale < 1e-12 {
                    break None;
                }
            };
            let Some((nx, ny, length)) = accepted else {
                break;
            };
            (x, y) = (nx, ny);
            if length < config.step_tolerance {
                break;
            }
        }
        let (r, t) = (x.hypot(y), y.atan2(x).abs());
        FieldExtremum {
            value: value(r, t),
            r_bar: r,
            theta: t,
            x_bar: x,
            y_bar: y.abs(),
            on_line: r >= self.rho(t) * (1.0 - 1e-9),
        }
    }

    /// `(f, ∇f, [f_xx, f_xy, f_yy])` of `quantity` at `(x̄, ȳ)`: the cubic parts of
    /// P26 and P22 by hand, the harmonic part `Re P(z)` from `P`, `P'`, `P''` by
    /// complex Horner (`∂x Re P = Re P'`, `∂y Re P = −Im P'`).
    fn jet(&self, quantity: FieldQuantity, x: f64, y: f64) -> Jet {
        let a3 = self.abar.powi(3);
        let (adv, ind) = (a3 * self.pe0, a3 * self.abar_dot);
        let elastic = match quantity {
            FieldQuantity::Pressure => 0.0,
            FieldQuantity::Stress => self.abar * self.abar,
        };
        let q = 2.0 * ind + elastic; // coefficient of (1 − x² − y²)
        let s = 1.0 - x * x - y * y;
        let mut f = adv * x * s + q * s;
        let mut g = [
            adv * (1.0 - 3.0 * x * x - y * y) - 2.0 * q * x,
            -2.0 * adv * x * y - 2.0 * q * y,
        ];
        let mut h = [
            -6.0 * adv * x - 2.0 * q,
            -2.0 * adv * y,
            -2.0 * adv * x - 2.0 * q,
        ];
        // P = Σ c_n zⁿ with c_n = ā³(Pe0 α_n + ā̇ β_n): Horner for P, P', P''
        let n = self.alpha.len().max(self.beta.len());
        let coefficient = |k: usize| {
            adv * self.alpha.get(k).copied().unwrap_or(0.0)
                + ind * self.beta.get(k).copied().unwrap_or(0.0)
        };
        let (mut p, mut d1, mut d2) = ((0.0, 0.0), (0.0, 0.0), (0.0, 0.0));
        let mul = |(ar, ai): (f64, f64)| (ar * x - ai * y, ar * y + ai * x);
        for k in (0..n).rev() {
            let m2 = mul(d2);
            d2 = (m2.0 + 2.0 * d1.0, m2.1 + 2.0 * d1.1);
            let m1 = mul(d1);
            d1 = (m1.0 + p.0, m1.1 + p.1);
            let m0 = mul(p);
            p = (m0.0 + coefficient(k), m0.1);
        }
        f += p.0;
        g[0] += d1.0;
        g[1] -= d1.1;
        h[0] += d2.0;
        h[1] -= d2.1;
        h[2] -= d2.0;
        (f, g, h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The circle in steady state at `Pe0 > 1` (ā = 1 as the circular model has it):
    /// on the rear axis `σ̄ = (1 − r̄²)(1 − Pe0 r̄)`, least where
    /// `3 Pe0 r̄² − 2 r̄ − Pe0 = 0`, `r̄* = (1 + √(1 + 3 Pe0²))/(3 Pe0)`; and
    /// `p̄ = −Pe0 r̄(1 − r̄²)`, least at `r̄ = 1/√3`, `−2 Pe0/(3√3)` (MODEL.md §4–§5,
    /// α = β = 0, by hand).
    #[test]
    fn the_circle_minima_are_the_closed_forms() {
        for pe0 in [1.5, 3.0, 8.0] {
            let f = ContactField::circle(pe0, 1.0, 0.0);
            let c = ExtremaConfig::default();
            let s = f.minimum(FieldQuantity::Stress, &c);
            let r = (1.0 + (1.0 + 3.0 * pe0 * pe0).sqrt()) / (3.0 * pe0);
            assert!((s.r_bar - r).abs() < 1e-9, "{pe0}: {} vs {r}", s.r_bar);
            assert_eq!((s.theta, s.y_bar, s.on_line), (PI, 0.0, false));
            assert_relative_eq!(
                s.value,
                (1.0 - r * r) * (1.0 - pe0 * r),
                max_relative = 1e-12
            );
            let p = f.minimum(FieldQuantity::Pressure, &c);
            assert!((p.r_bar - 1.0 / 3f64.sqrt()).abs() < 1e-9);
            assert_eq!(p.theta, PI);
            assert_relative_eq!(
                p.value,
                -2.0 * pe0 / (3.0 * 3f64.sqrt()),
                max_relative = 1e-12
            );
        }
    }

    /// A shrinking circle (`ā̇ < 0`) off the steady state: the minimum moves along
    /// the rear axis, found against a brute-force scan of it.
    #[test]
    fn a_transient_circle_minimum_matches_a_scan_of_the_axis() {
        let f = ContactField::circle(4.0, 0.9, -0.3);
        let m = f.minimum(FieldQuantity::Pressure, &ExtremaConfig::default());
        let scan = (0..=200_000)
            .map(|i| f.at(i as f64 / 200_000.0, PI).pressure)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(m.theta, PI);
        assert!(
            m.value <= scan && scan - m.value < 1e-9,
            "{} vs {scan}",
            m.value
        );
    }

    /// Without tension (a circle at rest, Pe0 < 1) the stress is least on the line.
    #[test]
    fn a_circle_below_pe_one_has_its_least_stress_on_the_line() {
        let f = ContactField::circle(0.5, 1.0, 0.0);
        let s = f.minimum(FieldQuantity::Stress, &ExtremaConfig::default());
        assert!(s.on_line);
        assert!(s.value.abs() < 1e-12);
        let report = CavitationReport::of(&f, Some(2e6));
        assert!(report.min_stress_on_line);
        assert!(report.statement(0.5).contains("nowhere tensile"));
    }

    /// The exact gradient and Hessian against central differences of the field.
    #[test]
    fn the_jet_is_the_derivative_of_the_field() {
        let alpha = vec![0.01, -0.02, 0.03, 0.005, -0.004];
        let beta = vec![-0.2, 0.1, 0.02, -0.01, 0.003];
        let f = ContactField::ellipse((6.0, 0.95, -0.1, 0.8), alpha, beta);
        for quantity in [FieldQuantity::Pressure, FieldQuantity::Stress] {
            let (x, y, h) = (-0.3, 0.25, 1e-5);
            let (v, g, hh) = f.jet(quantity, x, y);
            let value = |x: f64, y: f64| {
                let w = f.at(x.hypot(y), y.atan2(x));
                match quantity {
                    FieldQuantity::Pressure => w.pressure,
                    FieldQuantity::Stress => w.stress,
                }
            };
            assert_relative_eq!(v, value(x, y), max_relative = 1e-12);
            let gx = (f.jet(quantity, x + h, y).0 - f.jet(quantity, x - h, y).0) / (2.0 * h);
            let gy = (f.jet(quantity, x, y + h).0 - f.jet(quantity, x, y - h).0) / (2.0 * h);
            assert_relative_eq!(g[0], gx, max_relative = 1e-7);
            assert_relative_eq!(g[1], gy, max_relative = 1e-7);
            let hxy = (f.jet(quantity, x, y + h).1[0] - f.jet(quantity, x, y - h).1[0]) / (2.0 * h);
            let hyy = (f.jet(quantity, x, y + h).1[1] - f.jet(quantity, x, y - h).1[1]) / (2.0 * h);
            let hxx = (f.jet(quantity, x + h, y).1[0] - f.jet(quantity, x - h, y).1[0]) / (2.0 * h);
            assert_relative_eq!(hh[0], hxx, max_relative = 1e-6);
            assert_relative_eq!(hh[1], hxy, max_relative = 1e-6);
            assert_relative_eq!(hh[2], hyy, max_relative = 1e-6);
        }
    }

    /// The smallest value of `quantity` on a fine polar grid (`n × n`, θ ∈ [0, π]):
    /// `(value, r̄, θ)`.
    fn scan(f: &ContactField, quantity: FieldQuantity, n: usize) -> (f64, f64, f64) {
        let mut best = (f64::INFINITY, 0.0, 0.0);
        for i in 0..=n {
            let t = PI * i as f64 / n as f64;
            let rho = f.rho(t);
            for j in 0..=n {
                let r = rho * j as f64 / n as f64;
                let w = f.at(r, t);
                let v = match quantity {
                    FieldQuantity::Pressure => w.pressure,
                    FieldQuantity::Stress => w.stress,
                };
                if v < best.0 {
                    best = (v, r, t);
                }
            }
        }
        best
    }

    /// The refined minimum is never above the scan's lowest point, and within 1e-5
    /// of it (the scan's own resolution).
    fn assert_below_the_scan(min: &FieldExtremum, scan_value: f64, what: &str) {
        assert!(
            min.value <= scan_value + 1e-15,
            "{what}: {min:?} vs {scan_value}"
        );
        assert!(
            scan_value - min.value < 1e-5,
            "{what}: {min:?} vs {scan_value}"
        );
    }

    /// The SI's steady and transient states (MODEL.md §7) against a brute-force fine
    /// grid; the position does not depend on the coarse grid that starts Newton
    /// (converged to 1e-9), and a minimum the scan finds on the rear axis is reported
    /// exactly there (θ = π, by symmetry).
    #[test]
    fn the_si_minima_match_a_brute_force_grid() {
        use crate::model::ContactModel;
        let m = crate::numerical::NumericalModel::new(Default::default()).unwrap();
        let states = [
            ContactModel::steady(&m, 3.0).unwrap(),
            ContactModel::steady(&m, 9.0).unwrap(),
            ContactModel::rate(&m, 0.8, 9.0).unwrap(),
        ];
        let coarse = ExtremaConfig {
            angles: 21,
            radii: 9,
            ..ExtremaConfig::default()
        };
        for s in &states {
            let f = m.field(s).unwrap();
            for quantity in [FieldQuantity::Pressure, FieldQuantity::Stress] {
                let min = f.minimum(quantity, &ExtremaConfig::default());
                let (scan_value, scan_r, scan_t) = scan(&f, quantity, 1200);
                let what = format!("Pe0 = {}, abar = {}, {quantity:?}", s.pe0, s.abar);
                assert_below_the_scan(&min, scan_value, &what);
                let (sx, sy) = (scan_r * scan_t.cos(), scan_r * scan_t.sin());
                assert!((sx - min.x_bar).hypot(sy - min.y_bar) < 5e-3, "{what}");
                if scan_t == PI {
                    assert_eq!((min.theta, min.y_bar), (PI, 0.0), "{what}");
                }
                let other = f.minimum(quantity, &coarse);
                let moved = (other.x_bar - min.x_bar).hypot(other.y_bar - min.y_bar);
                assert!(moved < 1e-9, "{what}: {moved}");
                assert!(!min.on_line, "{what}");
            }
        }
    }

    /// The free line's field (MODEL.md §10): `p̄ = 0` on its line to the series
    /// residual, and its minima against a brute-force grid.
    #[test]
    fn the_free_line_field_vanishes_on_its_line_and_its_minima_match_a_grid() {
        use crate::model::ContactModel;
        let m = crate::free::FreeModel::new(Default::default()).unwrap();
        let s = ContactModel::steady(&m, 8.0).unwrap();
        assert!(s.line.is_some());
        let f = m.field(&s).unwrap();
        assert_eq!(f.zeta, s.zeta);
        for i in 0..=36 {
            let t = PI * i as f64 / 36.0;
            assert!(f.at(f.rho(t), t).pressure.abs() < 1e-3, "θ = {t}");
        }
        for quantity in [FieldQuantity::Pressure, FieldQuantity::Stress] {
            let min = f.minimum(quantity, &ExtremaConfig::default());
            let (scan_value, ..) = scan(&f, quantity, 800);
            assert_below_the_scan(&min, scan_value, &format!("{quantity:?}"));
        }
    }

    /// The approximate law has no field while sliding; the circle has its closed form.
    #[test]
    fn the_approximate_law_has_no_field_while_sliding() {
        use crate::model::{ApproximateModel, CircularModel, ContactModel, SteadySource};
        let m = ApproximateModel::new(SteadySource::Given { abar: 0.9 });
        let s = m.steady(6.0).unwrap();
        assert!(matches!(
            m.field(&s),
            Err(crate::model::ModelError::NoField { .. })
        ));
        let c = CircularModel.rate(0.7, 0.5).unwrap();
        let f = CircularModel.field(&c).unwrap();
        assert_eq!(f, ContactField::circle(0.5, 0.7, c.abar_dot));
    }
}
