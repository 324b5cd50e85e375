//! Kernels on a general star-shaped contact line (MODEL.md §4, §7, §10): the
//! pore-pressure series by least squares, the shape integrals, the dissipation
//! integral and the edge margin along a ray. They only see `ρ̄(θ)` and the angles
//! where it is not smooth, so the SI ellipse can be fed to them too (a cross-check
//! against [`crate::series`]).

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

use std::f64::consts::PI;

use gauss_quad::legendre::GaussLegendre;
use nalgebra::DMatrix;

use super::FreeError;
use crate::numerical::brent_min;

/// A contact line as the kernels see it: `ρ̄(θ)` on `[0, π]` (even in θ) and the
/// panel boundaries on `[0, π]` between which it is smooth (sorted, with 0 and π).
pub(crate) trait Contour {
    fn rho(&self, theta: f64) -> f64;
    fn panels(&self) -> Vec<f64>;
    /// The angle of the line's slope jump (collocation clusters there on both sides).
    fn kink(&self) -> f64;
}

impl Contour for super::ContourLine {
    fn rho(&self, theta: f64) -> f64 {
        self.radius(theta)
    }

    fn panels(&self) -> Vec<f64> {
        let td = self.detachment_angle();
        // A fixed panel count: the discretization must move smoothly with θ_d.
        let nf = 8;
        let mut p: Vec<f64> = (0..nf).map(|i| td * i as f64 / nf as f64).collect();
        if self.is_circle() {
            p.push(PI);
        } else {
            p.extend(self.node_angles());
        }
        p
    }

    fn kink(&self) -> f64 {
        self.detachment_angle()
    }
}

/// The SI line (circular front, elliptical rear of semi-axis ζ), for cross-checks.
#[cfg(test)]
pub(crate) struct SiEllipse {
    pub zeta: f64,
    pub panels_per_quarter: usize,
}

#[cfg(test)]
impl Contour for SiEllipse {
    fn rho(&self, theta: f64) -> f64 {
        crate::series::contact_radius(self.zeta, theta)
    }

    fn panels(&self) -> Vec<f64> {
        let n = self.panels_per_quarter.max(1);
        (0..=2 * n)
            .map(|i| PI * i as f64 / (2 * n) as f64)
            .collect()
    }

    fn kink(&self) -> f64 {
        0.5 * PI
    }
}

/// Coefficients and exact-radial shape integrals of one line (all over the reduced
/// contact `r̄ ≤ ρ̄(θ)`, `θ ∈ (−π, π]`, area element `r̄ dr̄ dθ`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LineShape {
    pub alpha: Vec<f64>,
    pub beta: Vec<f64>,
    /// `Ā = ∬ r̄ dr̄ dθ`.
    pub area: f64,
    /// `E = ∬ (1 − r̄²) r̄ dr̄ dθ`.
    pub elastic: f64,
    /// `L = ∬ g_adv r̄ dr̄ dθ`.
    pub lift: f64,
    /// `K = ∬ g_ind r̄ dr̄ dθ`.
    pub indentation: f64,
}

impl LineShape {
    pub fn circle(harmonics: usize) -> Self {
        Self {
            alpha: vec![0.0; harmonics + 1],
            beta: vec![0.0; harmonics + 1],
            area: PI,
            elastic: 0.5 * PI,
            lift: 0.0,
            indentation: PI,
        }
    }
}

/// Parameters of the reduced stress along a ray, `m = A g_adv + B g_ind + (1 − r̄²)`
/// (`A = ā Pe0`, `B = ā ā̇`, `m = σ̄/ā²`), and the band depth `D = w̄/ā`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Params {
    pub a: f64,
    pub b: f64,
    pub depth: f64,
}

/// Discretization of the kernels.
#[derive(Debug, Clone)]
pub(crate) struct Kernels {
    pub harmonics: usize,
    pub collocation: usize,
    /// Gauss–Legendre rule on `[−1, 1]` used on every panel.
    quad: Vec<(f64, f64)>,
}

impl Kernels {
    pub fn new(harmonics: usize, collocation: usize, quad_per_panel: usize) -> Self {
        let rule = GaussLegendre::new(quad_per_panel.max(2).try_into().expect(">= 2"));
        Self {
            harmonics,
            collocation,
            quad: rule.as_node_weight_pairs().to_vec(),
        }
    }

    /// Quadrature nodes `(θ, w)` on `[0, π]`, per panel.
    fn nodes<'a>(&'a self, panels: &'a [f64]) -> impl Iterator<Item = (f64, f64)> + 'a {
        panels.windows(2).flat_map(move |p| {
            let (h, c) = (0.5 * (p[1] - p[0]), 0.5 * (p[1] + p[0]));
            self.quad.iter().map(move |&(x, w)| (c + h * x, h * w))
        })
    }

    /// Series coefficients `(α, β)` with `g_adv = g_ind = 0` on the line, by least
    /// squares on `collocation` angles spread uniformly on `[0, π]` plus every panel
    /// boundary (MODEL.md §7 item 1; one Householder QR for both right-hand sides).
    pub fn coefficients(&self, c: &dyn Contour) -> Result<(Vec<f64>, Vec<f64>), FreeError> {
        let n = self.harmonics + 1;
        // Half the points on each side of the slope jump, clustered there by a sine
        // map (as the SI solver does at π/2): the set moves smoothly with the line.
        let tk = c.kink();
        let half = self.collocation / 2;
        let mut angles = Vec::with_capacity(self.collocation + 1);
        for i in 0..half {
            let u = i as f64 / half as f64;
            angles.push(tk * (0.5 * PI * u).sin());
        }
        angles.push(tk);
        let rear = self.collocation - half;
        for i in (0..rear).rev() {
            let u = i as f64 / rear as f64;
            angles.push(PI - (PI - tk) * (0.5 * PI * u).sin());
        }
        let m = angles.len();
        let mut a = vec![0.0; m * n];
        let mut rhs = DMatrix::zeros(m, 2);
        let mut any_off = false;
        for (i, &th) in angles.iter().enumerate() {
            let rho = c.rho(th);
            if !(rho > 0.0 && rho.is_finite()) {
                return Err(FreeError::InvalidLine { theta: th, rho });
            }
            let (s, co) = th.sin_cos();
            let (zr, zi) = (rho * co, rho * s);
            let (mut pr, mut pi) = (1.0, 0.0);
            for j in 0..n {
                a[j * m + i] = pr;
                let nr = pr * zr - pi * zi;
                pi = pr * zi + pi * zr;
                pr = nr;
            }
            let e = (1.0 - rho) * (1.0 + rho);
            any_off |= e != 0.0;
            rhs[(i, 0)] = -rho * co * e;
            rhs[(i, 1)] = -2.0 * e;
        }
        if !any_off {
            return Ok((vec![0.0; n], vec![0.0; n]));
        }
        let mut scale = vec![1.0; n];
        for j in 0..n {
            let col = &mut a[j * m..(j + 1) * m];
            let nrm = col.iter().map(|v| v * v).sum::<f64>().sqrt();
            if nrm > 0.0 {
                scale[j] = 1.0 / nrm;
                col.iter_mut().for_each(|v| *v /= nrm);
            }
        }
        let qr = DMatrix::from_vec(m, n, a).qr();
        qr.q_tr_mul(&mut rhs);
        let r = qr.r();
        let diag = r.diagonal();
        let dmax = diag.amax();
        if dmax == 0.0 || diag.iter().any(|d| d.abs() <= 1e-15 * dmax) {
            return Err(FreeError::LeastSquaresFailed);
        }
        let x = r
            .solve_upper_triangular(&rhs.rows(0, n))
            .ok_or(FreeError::LeastSquaresFailed)?;
        let alpha: Vec<f64> = (0..n).map(|j| x[(j, 0)] * scale[j]).collect();
        let beta: Vec<f64> = (0..n).map(|j| x[(j, 1)] * scale[j]).collect();
        if alpha.iter().chain(&beta).any(|v| !v.is_finite()) {
            return Err(FreeError::LeastSquaresFailed);
        }
        Ok((alpha, beta))
    }

    /// Coefficients and the shape integrals: radial integrals exact (the integrands
    /// are polynomials in `r̄` times `cos nθ`), θ by Gauss–Legendre on each panel.
    pub fn shape(&self, c: &dyn Contour) -> Result<LineShape, FreeError> {
        let (alpha, beta) = self.coefficients(c)?;
        Ok(self.integrals(c, alpha, beta))
    }

    pub fn integrals(&self, c: &dyn Contour, alpha: Vec<f64>, beta: Vec<f64>) -> LineShape {
        let panels = c.panels();
        let (mut ar, mut el, mut li, mut ki) = (0.0, 0.0, 0.0, 0.0);
        for (th, w) in self.nodes(&panels) {
            let rho = c.rho(th);
            let (s, co) = th.sin_cos();
            let r2 = rho * rho;
            ar += w * 0.5 * r2;
            el += w * (0.5 * r2 - 0.25 * r2 * r2);
            let pa = co * (rho * r2 / 3.0 - rho * r2 * r2 / 5.0);
            let pk = r2 - 0.5 * r2 * r2;
            let (zr, zi) = (rho * co, rho * s);
            let (mut pr, mut pim) = (r2, 0.0);
            let (mut sa, mut sk) = (0.0, 0.0);
            for n in 0..alpha.len() {
                let f = pr / (n as f64 + 2.0);
                sa += alpha[n] * f;
                sk += beta[n] * f;
                let nr = pr * zr - pim * zi;
                pim = pr * zi + pim * zr;
                pr = nr;
            }
            li += w * (pa + sa);
            ki += w * (pk + sk);
        }
        LineShape {
            alpha,
            beta,
            area: 2.0 * ar,
            elastic: 2.0 * el,
            lift: 2.0 * li,
            indentation: 2.0 * ki,
        }
    }

    /// Dissipation integral `I = ∬ |r̄² cosθ g_adv| dr̄ dθ` (P27): along each
    /// quadrature ray the integrand is a polynomial; it is split at its sign changes
    /// (bisection on a sample grid) and integrated exactly.
    pub fn dissipation(&self, c: &dyn Contour, alpha: &[f64]) -> f64 {
        let panels = c.panels();
        // Finer panels for the absolute value's kinks in θ (where g_adv changes sign).
        let mut fine = Vec::with_capacity(4 * panels.len());
        for p in panels.windows(2) {
            for i in 0..4 {
                fine.push(p[0] + (p[1] - p[0]) * i as f64 / 4.0);
            }
        }
        fine.push(PI);
        let deg = alpha.len().max(4);
        let mut coef = vec![0.0; deg];
        let samples = deg + 8;
        let mut total = 0.0;
        for (th, w) in self.nodes(&fine) {
            let rho = c.rho(th);
            let co = th.cos();
            coef.iter_mut().for_each(|v| *v = 0.0);
            let (mut cp, mut cc) = (co, 1.0);
            for (j, a) in alpha.iter().enumerate() {
                coef[j] += a * cc;
                let nx = 2.0 * co * cc - cp;
                cp = cc;
                cc = nx;
            }
            coef[1] += co;
            coef[3] -= co;
            let poly = |r: f64| coef.iter().rev().fold(0.0, |acc, &v| acc * r + v);
            let anti = |r: f64| {
                let mut acc = 0.0;
                for (k, &v) in coef.iter().enumerate().rev() {
                    acc = acc * r + v / (k as f64 + 3.0);
                }
                acc * r * r * r
            };
            let mut ray = 0.0;
            let (mut r_lo, mut f_lo, mut a_lo) = (0.0, poly(0.0), 0.0);
            for s in 1..=samples {
                let r_hi = rho * s as f64 / samples as f64;
                let f_hi = poly(r_hi);
                if f_lo * f_hi < 0.0 {
                    let (mut a, mut b, mut fa) = (r_lo, r_hi, f_lo);
                    for _ in 0..60 {
                        let m = 0.5 * (a + b);
                        let fm = poly(m);
                        if fm * fa > 0.0 {
                            a = m;
                            fa = fm;
                        } else {
                            b = m;
                        }
                        if b - a < 1e-15 {
                            break;
                        }
                    }
                    let root = 0.5 * (a + b);
                    let a_root = anti(root);
                    ray += (a_root - a_lo).abs();
                    a_lo = a_root;
                }
                r_lo = r_hi;
                f_lo = f_hi;
            }
            ray += (anti(rho) - a_lo).abs();
            total += w * co.abs() * ray;
        }
        2.0 * total
    }
}

/// The edge margin along the ray at angle `theta` of a line through `rho`: the
/// minimum over the band `0 ≤ d ≤ D` of the rescaled stress
/// `μ = σ̄ / (ā² (1 − r̄))`, `r̄ = ρ̄ − d` (MODEL.md §10: not degenerate at `ρ̄ = 1`,
/// same sign as `σ̄`). The contour value of `σ̄/ā²` is its exact value `1 − ρ̄²`
/// (the least-squares residual there is discarded), so on the footprint `μ` is the
/// inward stress gradient at the edge. `samples ≥ 2` band points, then a Brent
/// refinement of an interior minimum when `refine`.
#[allow(clippy::too_many_arguments)] // the ray, its line and the band, all scalars
pub(crate) fn ray_margin(
    alpha: &[f64],
    beta: &[f64],
    p: Params,
    theta: f64,
    rho: f64,
    samples: usize,
    refine: bool,
    buf: &mut Vec<f64>,
) -> f64 {
    let n1 = alpha.len().max(4);
    buf.clear();
    buf.resize(n1, 0.0);
    let co = theta.cos();
    let (mut cp, mut cc) = (co, 1.0);
    for n in 0..alpha.len() {
        buf[n] = (p.a * alpha[n] + p.b * beta[n]) * cc;
        let nx = 2.0 * co * cc - cp;
        cp = cc;
        cc = nx;
    }
    buf[0] += 2.0 * p.b + 1.0;
    buf[1] += p.a * co;
    buf[2] -= 2.0 * p.b + 1.0;
    buf[3] -= p.a * co;
    // Deflate q(r) = (r − ρ) Q(r) + q(ρ): buf[i] ← coefficient i of Q (Horner).
    let mut acc = 0.0;
    for i in (0..n1).rev() {
        let c = buf[i];
        buf[i] = acc;
        acc = c + rho * acc;
    }
    let q_at = |r: f64| buf.iter().rev().fold(0.0, |s, &v| s * r + v);
    let eps = 1.0 - rho;
    let edge = eps * (1.0 + rho);
    let mu = |d: f64| {
        let den = eps + d;
        if den <= 0.0 {
            -q_at(rho)
        } else {
            (edge - d * q_at(rho - d)) / den
        }
    };
    let depth = p.depth.min(rho);
    if depth <= 0.0 {
        return mu(0.0);
    }
    let ns = samples.max(2);
    let mut best = (0usize, f64::INFINITY);
    for i in 0..ns {
        let v = mu(depth * i as f64 / (ns - 1) as f64);
        if v < best.1 {
            best = (i, v);
        }
    }
    if refine && best.0 > 0 && best.0 < ns - 1 {
        let h = depth / (ns - 1) as f64;
        let c = best.0 as f64 * h;
        let (_, v) = brent_min(mu, c - h, c + h, 1e-9 * depth, 40);
        best.1 = best.1.min(v);
    }
    best.1
}
