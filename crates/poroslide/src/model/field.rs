//! The fields inside a solved contact, one type for every model (MODEL.md §4, P21–P26):
//! the contact line and the harmonic coefficients `α_n`, `β_n` with `ā`, `ā̇` and
//! `Pe0` give the pore pressure `p̄`, the contact stress `σ̄` (P22) and the elastic
//! stress `ā²(1 − r̄²)` at any reduced point, along the sliding axis, on a grid, and
//! their lowest values over the contact (where the film is in tension).

use std::f64::consts::PI;

use serde::Serialize;

use crate::free::line::ContourLine;
use crate::series::contact_radius;

/// Relative slack of the inside test: a point on the contact line computed in
/// another way (the ends of the sliding axis, a grid point on the line) counts as
/// inside.
const INSIDE_SLACK: f64 = 1e-12;

/// The contact line of a field.
#[derive(Debug, Clone, PartialEq)]
enum FieldLine {
    /// The SI's family (MODEL.md §7): circular front, elliptical rear of ratio ζ
    /// (the circle for ζ = 1).
    Ellipse,
    /// A free line (MODEL.md §10).
    Free(ContourLine),
}

/// The pore pressure and stress fields of one contact state (MODEL.md §4):
/// `p̄ = ā³ [Pe0 g_adv + ā̇ g_ind]` with `g_adv = r̄ cosθ (1 − r̄²) + Σ α_n r̄ⁿ cos nθ`,
/// `g_ind = 2(1 − r̄²) + Σ β_n r̄ⁿ cos nθ` (P26), `σ̄ = p̄ + ā²(1 − r̄²)` (P22), in units
/// of `P = 2F/(π a0²)`, at reduced points `r̄ = r/a` inside the contact
/// `r̄ ≤ ρ̄(θ)`. Obtained from a state through
/// [`super::ContactModel::field`]; the circle's coefficients are all zero.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactField {
    /// Péclet number on `a0`.
    pub pe0: f64,
    /// Reduced radius `ā = a/a0`.
    pub abar: f64,
    /// `ā̇ = dā/dt̄` (0 in steady state).
    pub abar_dot: f64,
    /// Rear radius on the sliding axis in units of `a`, `ρ̄(π)` (the SI's ζ).
    pub zeta: f64,
    /// Harmonic coefficients `α_0..α_N` of `g_adv` (empty for a circle).
    pub alpha: Vec<f64>,
    /// Harmonic coefficients `β_0..β_N` of `g_ind` (empty for a circle).
    pub beta: Vec<f64>,
    line: FieldLine,
}

/// `p̄`, `σ̄` and `ā²(1 − r̄²)` at one reduced point (units of `P`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FieldValues {
    /// Pore pressure `p̄` (P26).
    pub pressure: f64,
    /// Contact stress `σ̄ = p̄ + ā²(1 − r̄²)` (P22).
    pub stress: f64,
    /// Elastic stress `ā²(1 − r̄²)`.
    pub elastic: f64,
}

/// The reduced contact state a field was evaluated at (MODEL.md §4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FieldState {
    /// `ā`.
    pub abar: f64,
    /// `ā̇`.
    pub abar_dot: f64,
    /// `Pe0`.
    pub pe0: f64,
    /// `ζ = ρ̄(π)`.
    pub zeta: f64,
}

/// `p̄`, `σ̄` and `ā²(1 − r̄²)` at a list of points (units of `P`), one column each.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct FieldColumns {
    /// Pore pressure `p̄` (P26).
    pub pressure: Vec<f64>,
    /// Contact stress `σ̄ = p̄ + ā²(1 − r̄²)` (P22).
    pub stress: Vec<f64>,
    /// Elastic stress `ā²(1 − r̄²)`.
    pub elastic: Vec<f64>,
}

impl FieldColumns {
    fn with_capacity(points: usize) -> Self {
        FieldColumns {
            pressure: Vec::with_capacity(points),
            stress: Vec::with_capacity(points),
            elastic: Vec::with_capacity(points),
        }
    }

    fn push(&mut self, v: FieldValues) {
        self.pressure.push(v.pressure);
        self.stress.push(v.stress);
        self.elastic.push(v.elastic);
    }
}

/// Fields along the sliding axis `y = 0` (SI Fig. 1), reduced `x̄ = x/a` from
/// the trailing edge `x̄ = −ζ` to the leading edge `x̄ = 1`. Serialized flat: the
/// state's fields, `x`, then the columns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldProfile {
    /// The state of the contact.
    #[serde(flatten)]
    pub state: FieldState,
    /// Positions `x̄`.
    pub x: Vec<f64>,
    /// The fields at each position.
    #[serde(flatten)]
    pub values: FieldColumns,
}

/// Fields on a rectangular grid from the rearmost point of the line to `x̄ = 1`,
/// `ȳ ∈ [−1, 1]`, row-major (`index = j·nx + i` for `y[j]`, `x[i]`). Points outside
/// the contact have `inside = false` and zero field values (never NaN). Serialized
/// flat: the state's fields, `x`, `y`, `inside`, then the columns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldGrid {
    /// The state of the contact.
    #[serde(flatten)]
    pub state: FieldState,
    /// Grid abscissae `x̄` (nx).
    pub x: Vec<f64>,
    /// Grid ordinates `ȳ` (ny).
    pub y: Vec<f64>,
    /// Whether each point is inside the closed contact.
    pub inside: Vec<bool>,
    /// The fields at each point (zero outside the contact).
    #[serde(flatten)]
    pub values: FieldColumns,
}

impl ContactField {
    /// The circle `ρ̄ ≡ 1` (MODEL.md §4: all harmonic coefficients zero), closed form.
    pub fn circle(pe0: f64, abar: f64, abar_dot: f64) -> Self {
        Self {
            pe0,
            abar,
            abar_dot,
            zeta: 1.0,
            alpha: Vec::new(),
            beta: Vec::new(),
            line: FieldLine::Ellipse,
        }
    }

    /// A contact of the SI's family with rear ratio `zeta` and the series
    /// coefficients of that shape (MODEL.md §7).
    pub(crate) fn ellipse(
        (pe0, abar, abar_dot, zeta): (f64, f64, f64, f64),
        alpha: Vec<f64>,
        beta: Vec<f64>,
    ) -> Self {
        Self {
            pe0,
            abar,
            abar_dot,
            zeta,
            alpha,
            beta,
            line: FieldLine::Ellipse,
        }
    }

    /// A free contact line with the coefficients of its series (MODEL.md §10).
    pub(crate) fn free(
        (pe0, abar, abar_dot): (f64, f64, f64),
        line: ContourLine,
        alpha: Vec<f64>,
        beta: Vec<f64>,
    ) -> Self {
        Self {
            pe0,
            abar,
            abar_dot,
            zeta: line.radius(PI),
            alpha,
            beta,
            line: FieldLine::Free(line),
        }
    }

    /// The contact line `ρ̄(θ)` in units of `a` at `theta` (radians).
    pub fn rho(&self, theta: f64) -> f64 {
        match &self.line {
            FieldLine::Ellipse => contact_radius(self.zeta, theta),
            FieldLine::Free(line) => line.radius(theta),
        }
    }

    /// Whether the reduced point `(r̄, θ)` lies in the closed contact (a relative
    /// slack of 1e-12 keeps points computed on the line inside).
    pub fn contains(&self, r: f64, theta: f64) -> bool {
        r <= self.rho(theta) * (1.0 + INSIDE_SLACK)
    }

    /// `p̄`, `σ̄` and `ā²(1 − r̄²)` at the reduced point `(r̄, θ)` (P26, P22); zeros
    /// outside the contact.
    pub fn at(&self, r: f64, theta: f64) -> FieldValues {
        if !self.contains(r, theta) {
            return FieldValues {
                pressure: 0.0,
                stress: 0.0,
                elastic: 0.0,
            };
        }
        let (s, c) = theta.sin_cos();
        let g_adv = r * c * (1.0 - r * r) + crate::series::harmonic_sum(&self.alpha, r, c, s);
        let g_ind = 2.0 * (1.0 - r * r) + crate::series::harmonic_sum(&self.beta, r, c, s);
        let pressure = self.abar.powi(3) * (self.pe0 * g_adv + self.abar_dot * g_ind);
        let elastic = self.abar * self.abar * (1.0 - r * r);
        FieldValues {
            pressure,
            stress: pressure + elastic,
            elastic,
        }
    }

    /// How far the contact reaches behind the origin, `−min x̄` over the line: ζ for
    /// the SI's family, the rearmost of 721 points of a free line.
    pub fn rear_extent(&self) -> f64 {
        match &self.line {
            FieldLine::Ellipse => self.zeta,
            FieldLine::Free(line) => -(0..=720)
                .map(|i| {
                    let t = PI * i as f64 / 720.0;
                    line.radius(t) * t.cos()
                })
                .fold(f64::INFINITY, f64::min),
        }
    }

    /// The fields at `points ≥ 2` equally spaced positions along the sliding axis,
    /// from the trailing edge `x̄ = −ζ` to the leading edge `x̄ = 1` (SI Fig. 1).
    pub fn axis(&self, points: usize) -> FieldProfile {
        let points = points.max(2);
        let mut out = FieldProfile {
            state: self.state(),
            x: Vec::with_capacity(points),
            values: FieldColumns::with_capacity(points),
        };
        let (lo, hi) = (-self.zeta, 1.0);
        for k in 0..points {
            let x = lo + (hi - lo) * k as f64 / (points - 1) as f64;
            let (r, theta) = if x < 0.0 { (-x, PI) } else { (x, 0.0) };
            out.x.push(x);
            out.values.push(self.at(r, theta));
        }
        out
    }

    /// The fields on an `nx × ny` grid (each ≥ 2) over `x̄` from the rearmost point
    /// of the line ([`Self::rear_extent`]) to 1 and `ȳ ∈ [−1, 1]`.
    pub fn grid(&self, nx: usize, ny: usize) -> FieldGrid {
        let (nx, ny) = (nx.max(2), ny.max(2));
        let x_min = -self.rear_extent();
        let x: Vec<f64> = (0..nx)
            .map(|i| x_min + (1.0 - x_min) * i as f64 / (nx - 1) as f64)
            .collect();
        let y: Vec<f64> = (0..ny)
            .map(|j| -1.0 + 2.0 * j as f64 / (ny - 1) as f64)
            .collect();
        let mut g = FieldGrid {
            state: self.state(),
            inside: Vec::with_capacity(nx * ny),
            values: FieldColumns::with_capacity(nx * ny),
            x: x.clone(),
            y: y.clone(),
        };
        for &yy in &y {
            for &xx in &x {
                let (r, theta) = (xx.hypot(yy), yy.atan2(xx));
                g.inside.push(self.contains(r, theta));
                g.values.push(self.at(r, theta));
            }
        }
        g
    }

    /// The state the field was evaluated at.
    fn state(&self) -> FieldState {
        FieldState {
            abar: self.abar,
            abar_dot: self.abar_dot,
            pe0: self.pe0,
            zeta: self.zeta,
        }
    }
}
