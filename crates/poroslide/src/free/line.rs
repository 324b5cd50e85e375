//! The free contact line of MODEL.md §10: on the footprint `ρ̄ = 1` from the leading
//! edge to the detachment angle `θ_d`, then a cubic spline on the free arc
//! `[θ_d, π]` through `K + 1` equally spaced nodes (the first at `ρ̄ = 1`), even in θ.
//!
//! The spline is C² on the free arc (the series converges on it; a C¹ interpolant
//! such as PCHIP spoils the convergence, MODEL.md §10); it is natural (zero curvature)
//! at `θ_d` and has zero slope at the trailing edge `θ = π` (evenness). The slope jumps
//! at `θ_d`, where the line leaves the footprint, as §10 expects. Making `θ_d` an
//! explicit unknown, rather than clipping a periodic spline at `ρ̄ = 1`, keeps the
//! line a smooth function of its parameters: a clipped spline rings around the
//! footprint and its crossings of `ρ̄ = 1` appear and vanish, which makes the
//! margins non-Lipschitz in the node values.

use std::f64::consts::PI;

use serde::Serialize;

/// A contact line: `ρ̄ = 1` on `|θ| ≤ θ_d`, a cubic spline through
/// `values[j]` at `t_j = θ_d + (π − θ_d) u_j` on `θ_d ≤ |θ| ≤ π` (`values[0] = 1`),
/// the nodes clustered towards the slope jump at `θ_d`:
/// `u_j = ½ [j/K + 1 − cos(πj/(2K))]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContourLine {
    detach: f64,
    values: Vec<f64>,
    #[serde(skip)]
    second: Vec<f64>,
    #[serde(skip)]
    h: f64,
    #[serde(skip)]
    knots: Vec<f64>,
}

/// The node map `u_j ∈ [0, 1]` of the free arc.
fn node_map(j: usize, k: usize) -> f64 {
    if j >= k {
        return 1.0;
    }
    let x = j as f64 / k as f64;
    0.5 * (x + 1.0 - (0.5 * std::f64::consts::PI * x).cos())
}

impl ContourLine {
    /// The line leaving the footprint at `detach ∈ (0, π)` with free-arc node values
    /// `arc` (`K ≥ 1` values at `t_1..t_K`, the last at the trailing edge).
    pub fn new(detach: f64, arc: &[f64]) -> Self {
        assert!(!arc.is_empty(), "a free arc needs at least one node");
        let mut values = Vec::with_capacity(arc.len() + 1);
        values.push(1.0);
        values.extend_from_slice(arc);
        let k = arc.len();
        let h = (PI - detach) / k as f64;
        let knots: Vec<f64> = (0..=k)
            .map(|j| {
                if j == k {
                    PI
                } else {
                    detach + (PI - detach) * node_map(j, k)
                }
            })
            .collect();
        let second = arc_second_derivatives(&values, &knots);
        Self {
            detach,
            values,
            second,
            h,
            knots,
        }
    }

    /// The circle `ρ̄ ≡ 1`.
    pub fn circle() -> Self {
        Self {
            detach: PI,
            values: vec![1.0],
            second: vec![0.0],
            h: 0.0,
            knots: vec![PI],
        }
    }

    /// Whether the line is the circle.
    pub fn is_circle(&self) -> bool {
        self.detach >= PI
    }

    /// The detachment angle `θ_d` (radians; π for a circle).
    pub fn detachment_angle(&self) -> f64 {
        self.detach
    }

    /// Free-arc node values `ρ̄(t_1..t_K)` (empty for a circle).
    pub fn arc_values(&self) -> &[f64] {
        &self.values[1..]
    }

    /// Node angles `t_0 = θ_d, …, t_K = π` of the free arc (`[π]` for a circle).
    pub fn node_angles(&self) -> Vec<f64> {
        self.knots.clone()
    }

    /// Mean node spacing on the free arc.
    pub fn spacing(&self) -> f64 {
        self.h
    }

    /// `ρ̄(θ)` at any real θ (even, 2π-periodic).
    pub fn radius(&self, theta: f64) -> f64 {
        let t = fold(theta);
        if t <= self.detach || self.is_circle() {
            return 1.0;
        }
        let (j, a, b, h) = self.interval(t);
        let (m0, m1) = (self.second[j], self.second[j + 1]);
        a * self.values[j]
            + b * self.values[j + 1]
            + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0
    }

    /// The derivatives `∂ρ̄(θ)/∂v_j` of the line at each angle of `thetas` with respect
    /// to its free-arc node values `v_1..v_K` (the spline is linear in them; zero on the
    /// footprint), row-major `thetas.len() × K`: what the analytic Jacobian of the
    /// line solve needs at the collocation, quadrature and margin angles.
    #[cfg(test)]
    pub(crate) fn arc_basis(&self, thetas: &[f64]) -> Vec<f64> {
        self.arc_basis_with(&self.unit_second_derivatives(), thetas)
    }

    /// The second derivatives of the splines through the unit node vectors:
    /// `m[i * K + j]` is `M_i` of the spline with `v_j = 1`, all other values 0 (what
    /// [`Self::arc_basis_with`] combines; computed once for several angle sets).
    pub(crate) fn unit_second_derivatives(&self) -> Vec<f64> {
        let k = self.values.len() - 1;
        let mut m = vec![0.0; (k + 1) * k];
        if self.is_circle() || k == 0 {
            return m;
        }
        let mut y = vec![0.0; k + 1];
        for j in 0..k {
            y.iter_mut().for_each(|v| *v = 0.0);
            y[j + 1] = 1.0;
            let mj = arc_second_derivatives(&y, &self.knots);
            for i in 0..=k {
                m[i * k + j] = mj[i];
            }
        }
        m
    }

    /// [`Self::arc_basis`] from [`Self::unit_second_derivatives`].
    pub(crate) fn arc_basis_with(&self, m: &[f64], thetas: &[f64]) -> Vec<f64> {
        let k = self.values.len() - 1;
        let mut out = vec![0.0; thetas.len() * k];
        if self.is_circle() || k == 0 {
            return out;
        }
        for (row, &theta) in out.chunks_exact_mut(k).zip(thetas) {
            let t = fold(theta);
            if t <= self.detach {
                continue;
            }
            let (i, a, b, h) = self.interval(t);
            let (c0, c1) = ((a * a * a - a) * h * h / 6.0, (b * b * b - b) * h * h / 6.0);
            for j in 0..k {
                row[j] = c0 * m[i * k + j] + c1 * m[(i + 1) * k + j];
            }
            // The node values themselves (node 0 is the fixed ρ̄ = 1).
            if i >= 1 {
                row[i - 1] += a;
            }
            row[i] += b;
        }
        out
    }

    /// The spline interval `j` holding `t` (on the free arc, folded), the weights
    /// `a = 1 − b`, `b = (t − t_j)/h` and the interval's width `h` (bisection on the
    /// knots).
    fn interval(&self, t: f64) -> (usize, f64, f64, f64) {
        let k = self.values.len() - 1;
        let (mut lo, mut hi) = (0usize, k);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if self.knots[mid] <= t {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let j = lo.min(k - 1);
        let h = self.knots[j + 1] - self.knots[j];
        let b = (t - self.knots[j]) / h;
        (j, 1.0 - b, b, h)
    }

    /// Largest `ρ̄` on the free arc (sampled 64 times per interval): a line is only
    /// inside the footprint if this is ≤ 1.
    pub fn max_arc_radius(&self) -> f64 {
        if self.is_circle() {
            return 1.0;
        }
        self.knots
            .windows(2)
            .flat_map(|w| (1..=64).map(move |i| w[0] + (w[1] - w[0]) * i as f64 / 64.0))
            .map(|t| self.radius(t))
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// θ folded onto `[0, π]` (even, 2π-periodic).
fn fold(theta: f64) -> f64 {
    if (0.0..=PI).contains(&theta) {
        return theta; // (what the remainder gives, without its division)
    }
    let t = theta.rem_euclid(2.0 * PI);
    if t > PI {
        2.0 * PI - t
    } else {
        t
    }
}

/// Second derivatives `M_0..M_K` of the cubic spline through `y` at the knots `x`,
/// natural at the first knot (`M_0 = 0`) and with zero slope at the last:
/// `h (M_{K−1} + 2 M_K)/6 = −(y_K − y_{K−1})/h`.
fn arc_second_derivatives(y: &[f64], x: &[f64]) -> Vec<f64> {
    let k = y.len() - 1;
    let mut m = vec![0.0; k + 1];
    let n = k; // unknowns M_1..M_K
    let mut sub = vec![0.0; n];
    let mut diag = vec![0.0; n];
    let mut sup = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    for r in 0..n {
        let j = r + 1;
        if j < k {
            let (h0, h1) = (x[j] - x[j - 1], x[j + 1] - x[j]);
            sub[r] = h0;
            diag[r] = 2.0 * (h0 + h1);
            sup[r] = h1;
            rhs[r] = 6.0 * ((y[j + 1] - y[j]) / h1 - (y[j] - y[j - 1]) / h0);
        } else {
            let h = x[k] - x[k - 1];
            sub[r] = h;
            diag[r] = 2.0 * h;
            rhs[r] = -6.0 * (y[k] - y[k - 1]) / h;
        }
    }
    sub[0] = 0.0; // M_0 = 0
    for r in 1..n {
        let f = sub[r] / diag[r - 1];
        diag[r] -= f * sup[r - 1];
        rhs[r] -= f * rhs[r - 1];
    }
    m[n] = rhs[n - 1] / diag[n - 1];
    for r in (0..n - 1).rev() {
        m[r + 1] = (rhs[r] - sup[r] * m[r + 2]) / diag[r];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spline_interpolates_with_its_end_conditions() {
        let td = 0.6 * PI;
        let arc: Vec<f64> = (1..=8)
            .map(|j| 1.0 - 0.02 * (j as f64 / 8.0).powi(2))
            .collect();
        let l = ContourLine::new(td, &arc);
        let t = l.node_angles();
        assert_eq!(t.len(), 9);
        assert!((l.radius(t[0]) - 1.0).abs() < 1e-15);
        for j in 1..=8 {
            assert!((l.radius(t[j]) - arc[j - 1]).abs() < 1e-14, "{j}");
            assert!((l.radius(-t[j]) - arc[j - 1]).abs() < 1e-14);
        }
        let e = 1e-5;
        // zero slope at π, zero curvature just after θ_d, C² at an interior node
        assert!(((l.radius(PI) - l.radius(PI - e)) / e).abs() < 1e-5);
        let c0 =
            (l.radius(td + 3.0 * e) - 2.0 * l.radius(td + 2.0 * e) + l.radius(td + e)) / (e * e);
        assert!(c0.abs() < 1e-2, "{c0}");
        assert_eq!(l.radius(0.3), 1.0);
        // a smooth function is reproduced to O(h⁴) away from the natural end
        let f = |x: f64| 0.9 + 0.05 * (x - PI).powi(2) * (x - PI).cos();
        let k = 32;
        let td = 0.5 * PI;
        let arc: Vec<f64> = (1..=k)
            .map(|j| f(td + j as f64 * (PI - td) / k as f64))
            .collect();
        let mut l = ContourLine::new(td, &arc);
        let arc: Vec<f64> = l.knots[1..].iter().map(|&t| f(t)).collect();
        l = ContourLine::new(td, &arc);
        l.values[0] = f(td);
        l.second = arc_second_derivatives(&l.values, &l.knots);
        let err = (0..1000)
            .map(|i| {
                let t = td + 0.3 + (PI - td - 0.3) * i as f64 / 999.0;
                (l.radius(t) - f(t)).abs()
            })
            .fold(0.0, f64::max);
        assert!(err < 1e-6, "{err}");
    }

    #[test]
    fn arc_basis_is_the_derivative_in_the_node_values() {
        let td = 0.55 * PI;
        let arc: Vec<f64> = (1..=10)
            .map(|j| 1.0 - 0.03 * (j as f64 / 10.0).powi(2) + 0.002 * (j as f64).sin())
            .collect();
        let l = ContourLine::new(td, &arc);
        let thetas: Vec<f64> = (0..=200).map(|i| PI * i as f64 / 200.0).collect();
        let basis = l.arc_basis(&thetas);
        for j in 0..10 {
            let mut p = arc.clone();
            p[j] += 1.0; // linear: a unit step is exact
            let lp = ContourLine::new(td, &p);
            for (i, &t) in thetas.iter().enumerate() {
                let fd = lp.radius(t) - l.radius(t);
                assert!((basis[i * 10 + j] - fd).abs() < 1e-12, "{j} {t}: {fd}");
            }
        }
    }

    #[test]
    fn circle() {
        let c = ContourLine::circle();
        assert!(c.is_circle());
        assert_eq!(c.radius(PI), 1.0);
        assert_eq!(c.detachment_angle(), PI);
    }
}
