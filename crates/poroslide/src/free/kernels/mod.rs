//! Kernels on a general star-shaped contact line (MODEL.md §4, §7, §10): the
//! pore-pressure series by least squares, the shape integrals, the dissipation
//! integral and the edge margin along a ray. They only see `ρ̄(θ)` and the angles
//! where it is not smooth, so the SI ellipse can be fed to them too (a cross-check
//! against [`crate::series`]).

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

use std::f64::consts::PI;

use gauss_quad::legendre::GaussLegendre;
use nalgebra::DMatrix;

use crate::numerics::{
    bracketed_root, horner_many, parabolic_min, poly, poly_and_slope, CosMultiples,
};

use super::LineFailure;

mod rays;

pub(crate) use rays::*;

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

/// Series coefficients `(α, β)`.
pub(crate) type Coefficients = (Vec<f64>, Vec<f64>);

/// The least-squares system of one line, kept to give the coefficients of nearby
/// lines ([`Kernels::linearized`]): collocation angles and radii there, the
/// column-scaled matrix `Ã = A S`, its R factor, the scaled solution `x̃` (two
/// right-hand sides) and the right-hand sides `b`.
#[derive(Debug, Clone)]
pub(crate) struct LsFactor {
    kink: f64,
    angles: Vec<f64>,
    rho: Vec<f64>,
    amat: DMatrix<f64>,
    r: DMatrix<f64>,
    scale: Vec<f64>,
    x: DMatrix<f64>,
    b: DMatrix<f64>,
}

/// Per-row derivatives of the factored system, shared by all the columns of one
/// Jacobian: `∂b/∂ρ − (∂A/∂ρ) x` and `(b − A x)/ρ` (the latter multiplied by the
/// harmonic order inside [`Kernels::linearized`], as `∂A_in/∂ρ = n A_in/ρ`).
#[derive(Debug, Clone)]
pub(crate) struct LsTangent {
    slope: DMatrix<f64>,
    resid: DMatrix<f64>,
}

impl LsFactor {
    /// The collocation angles of this system.
    pub fn angles(&self) -> &[f64] {
        &self.angles
    }

    /// The row derivatives of this system.
    pub fn tangent(&self) -> LsTangent {
        let (m, n) = self.amat.shape();
        let mut nx = self.x.clone();
        for j in 0..n {
            for k in 0..2 {
                nx[(j, k)] *= j as f64;
            }
        }
        // (∂A/∂ρ) x, row i: Σ_n n A_in x_n / ρ_i = (Ã (N x̃))_i / ρ_i.
        let gx = mul_narrow(&self.amat, &nx);
        let resid0 = &self.b - mul_narrow(&self.amat, &self.x);
        let mut slope = DMatrix::zeros(m, 2);
        let mut resid = DMatrix::zeros(m, 2);
        for i in 0..m {
            let (rho, co) = (self.rho[i], self.angles[i].cos());
            let db = [-co * (1.0 - 3.0 * rho * rho), 4.0 * rho];
            for k in 0..2 {
                slope[(i, k)] = db[k] - gx[(i, k)] / rho;
                resid[(i, k)] = resid0[(i, k)] / rho;
            }
        }
        LsTangent { slope, resid }
    }
}

/// First-order sensitivities of the shape integrals of one line
/// ([`Kernels::integral_tangent`]): quadrature angles and radii, per node the weights
/// of `δρ̄` in `(Ā, E, L, K)`/2, per harmonic those of `δα_n` in `L`/2, `δβ_n` in `K`/2.
#[derive(Debug, Clone)]
pub(crate) struct IntTangent {
    kink: f64,
    angles: Vec<f64>,
    rho: Vec<f64>,
    d_rho: Vec<[f64; 4]>,
    d_alpha: Vec<f64>,
    d_beta: Vec<f64>,
}

impl IntTangent {
    /// The quadrature angles of these sensitivities.
    pub fn angles(&self) -> &[f64] {
        &self.angles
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

/// Quadrature nodes on a line ([`Kernels::node_values`]).
#[derive(Debug, Default)]
struct NodeValues {
    theta: Vec<f64>,
    weight: Vec<f64>,
    rho: Vec<f64>,
    cos: Vec<f64>,
    zr: Vec<f64>,
    zi: Vec<f64>,
}

/// The stress along the rays of one state: `q(r) = Σ γ_n cos nθ rⁿ + (2B + 1)(1 − r²)
/// + A cos θ (r − r³)` with `γ_n = A α_n + B β_n` combined once for all the rays (the
/// margin functions below take it instead of `α`, `β` and the parameters apart).
#[derive(Debug, Clone)]
pub(crate) struct RayCoefficients {
    gamma: Vec<f64>,
    pub p: Params,
}

impl RayCoefficients {
    pub fn new(alpha: &[f64], beta: &[f64], p: Params) -> Self {
        Self {
            gamma: alpha
                .iter()
                .zip(beta)
                .map(|(&a, &b)| p.a * a + p.b * b)
                .collect(),
            p,
        }
    }
}

/// Discretization of the kernels.
#[derive(Debug, Clone)]
pub(crate) struct Kernels {
    pub harmonics: usize,
    pub collocation: usize,
    /// `1/(n + 2)` (the radial moments of the harmonics) and `1/(k + 3)` (the
    /// dissipation's antiderivative), `n, k ≤ max(N, 3)`.
    inv_n2: Vec<f64>,
    inv_k3: Vec<f64>,
    /// Gauss–Legendre rule on `[−1, 1]` used on every panel.
    quad: Vec<(f64, f64)>,
}

impl Kernels {
    pub fn new(harmonics: usize, collocation: usize, quad_per_panel: usize) -> Self {
        let rule = GaussLegendre::new(quad_per_panel.max(2).try_into().expect(">= 2"));
        let len = (harmonics + 1).max(4);
        Self {
            harmonics,
            collocation,
            inv_n2: (0..len).map(|n| 1.0 / (n as f64 + 2.0)).collect(),
            inv_k3: (0..len).map(|k| 1.0 / (k as f64 + 3.0)).collect(),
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

    /// The quadrature nodes of `panels` with the line's radius and `z = ρ̄ e^{iθ}`
    /// there.
    fn node_values(&self, c: &dyn Contour, panels: &[f64]) -> NodeValues {
        let mut q = NodeValues::default();
        for (th, w) in self.nodes(panels) {
            let rho = c.rho(th);
            let (s, co) = th.sin_cos();
            q.theta.push(th);
            q.weight.push(w);
            q.rho.push(rho);
            q.cos.push(co);
            q.zr.push(rho * co);
            q.zi.push(rho * s);
        }
        q
    }

    /// The collocation angles of a line: half on each side of the slope jump,
    /// clustered there by a sine map (as the SI solver does at π/2), so the set moves
    /// smoothly with the line and depends on nothing but the kink.
    fn collocation_angles(&self, tk: f64) -> Vec<f64> {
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
        angles
    }

    /// Series coefficients `(α, β)` with `g_adv = g_ind = 0` on the line, by least
    /// squares on `collocation` angles spread on `[0, π]`, clustered at the kink
    /// (MODEL.md §7 item 1; both right-hand sides by the corrected semi-normal
    /// equations, [`Self::semi_normal`], or a Householder QR where those are
    /// ill-conditioned).
    #[cfg(test)]
    pub fn coefficients(&self, c: &dyn Contour) -> Result<(Vec<f64>, Vec<f64>), LineFailure> {
        self.coefficients_factored(c).map(|(ab, _)| ab)
    }

    /// [`Self::coefficients`] and, for a line off the circle, the factorization
    /// that gives the coefficients of nearby lines with the same kink
    /// ([`Self::linearized`]).
    pub fn coefficients_factored(
        &self,
        c: &dyn Contour,
    ) -> Result<(Coefficients, Option<LsFactor>), LineFailure> {
        let n = self.harmonics + 1;
        let tk = c.kink();
        let angles = self.collocation_angles(tk);
        let m = angles.len();
        let mut rhs = DMatrix::zeros(m, 2);
        let mut rhos = Vec::with_capacity(m);
        let (mut zr, mut zi) = (Vec::with_capacity(m), Vec::with_capacity(m));
        let mut any_off = false;
        for (i, &th) in angles.iter().enumerate() {
            let rho = c.rho(th);
            if !(rho > 0.0 && rho.is_finite()) {
                return Err(LineFailure::InvalidLine { theta: th, rho });
            }
            rhos.push(rho);
            let (s, co) = th.sin_cos();
            zr.push(rho * co);
            zi.push(rho * s);
            let e = (1.0 - rho) * (1.0 + rho);
            any_off |= e != 0.0;
            rhs[(i, 0)] = -rho * co * e;
            rhs[(i, 1)] = -2.0 * e;
        }
        if !any_off {
            return Ok(((vec![0.0; n], vec![0.0; n]), None));
        }
        // Column j is Re zʲ at every angle, scaled to unit norm.
        let (a, scale) = collocation_columns(&zr, &zi, n);
        let amat = DMatrix::from_vec(m, n, a);
        let b = rhs.clone();
        let (r, x) = match Self::semi_normal(&amat, &b) {
            Some(rx) => rx,
            None => {
                // Ill-conditioned Gram matrix: Householder QR.
                let qr = amat.clone().qr();
                qr.q_tr_mul(&mut rhs);
                let r = qr.r();
                let diag = r.diagonal();
                let dmax = diag.amax();
                if dmax == 0.0 || diag.iter().any(|d| d.abs() <= 1e-15 * dmax) {
                    return Err(LineFailure::LeastSquares);
                }
                let x = r
                    .solve_upper_triangular(&rhs.rows(0, n))
                    .ok_or(LineFailure::LeastSquares)?;
                (r, x)
            }
        };
        let alpha: Vec<f64> = (0..n).map(|j| x[(j, 0)] * scale[j]).collect();
        let beta: Vec<f64> = (0..n).map(|j| x[(j, 1)] * scale[j]).collect();
        if alpha.iter().chain(&beta).any(|v| !v.is_finite()) {
            return Err(LineFailure::LeastSquares);
        }
        let factor = LsFactor {
            kink: tk,
            angles,
            rho: rhos,
            amat,
            r,
            scale,
            x,
            b,
        };
        Ok(((alpha, beta), Some(factor)))
    }

    /// The least-squares solution of `Ã x = b` by the corrected semi-normal equations:
    /// `R` the Cholesky factor of the Gram matrix `ÃᵀÃ` (`RᵀR = ÃᵀÃ`, the same `R` as a
    /// QR's up to signs), `x` from `RᵀR x = Ãᵀb`, then one refinement on the true
    /// residual, `x += (RᵀR)⁻¹ Ãᵀ(b − Ãx)`, which makes it as accurate as the QR
    /// while `cond(Ã)² ε ≪ 1` (measured `cond(Ã)` of the unit-column collocation
    /// matrix: 4 at Pe0 = 3, 8e2 at Pe0 = 25, 4e3 for a rate at 1.3 ā_s there). The
    /// Gram matrix is one matrix product, about a third of the Householder
    /// reflections' time at this size (170 × 41). `None` when the Cholesky factor's
    /// diagonal spans more than 1e5 (`cond(Ã)` ≳ 1e5): the caller falls back to QR.
    fn semi_normal(amat: &DMatrix<f64>, b: &DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
        // (The Gram product on a transposed copy, which the packed matrix product
        // takes fastest; the two-column products as column dot products and axpys,
        // which nalgebra's generic product runs element by element.)
        let at = amat.transpose();
        let gram = &at * amat;
        let chol = gram.cholesky()?;
        let l = chol.l();
        let diag = l.diagonal();
        let (dmin, dmax) = (diag.min(), diag.max());
        if dmin.is_nan() || dmin <= 1e-5 * dmax {
            return None;
        }
        let mut x = chol.solve(&tr_mul_narrow(amat, b));
        let res = b - mul_narrow(amat, &x);
        x += chol.solve(&tr_mul_narrow(amat, &res));
        if x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        Some((l.transpose(), x))
    }

    /// Coefficients of a line near the factored one, with the same kink (so the same
    /// collocation angles), to first order in the change of `ρ̄` at those angles:
    /// the least-squares solution of `A(ρ) x = b(ρ)` moves by
    /// `dx = (AᵀA)⁻¹ [Aᵀ(db − dA x) + dAᵀ(b − A x)]`, and every row of `dA`, `db`
    /// is the row's `∂/∂ρ` times its `δρ`. One QR is reused for all of a Jacobian's
    /// columns instead of a fresh one per column (the coefficients are then exact to
    /// `O(δρ²)`, far below a finite-difference step's own error). `None` if the kink
    /// differs.
    pub fn linearized(
        &self,
        f: &LsFactor,
        t: &LsTangent,
        c: &dyn Contour,
    ) -> Result<Option<Coefficients>, LineFailure> {
        if c.kink() != f.kink {
            return Ok(None);
        }
        let (m, n) = f.amat.shape();
        let mut u = DMatrix::zeros(m, 2);
        let mut w = DMatrix::zeros(m, 2);
        let mut moved = false;
        for (i, &th) in f.angles.iter().enumerate() {
            let rho = c.rho(th);
            if !(rho > 0.0 && rho.is_finite()) {
                return Err(LineFailure::InvalidLine { theta: th, rho });
            }
            let d = rho - f.rho[i];
            if d != 0.0 {
                moved = true;
                for k in 0..2 {
                    u[(i, k)] = d * t.slope[(i, k)];
                    w[(i, k)] = d * t.resid[(i, k)];
                }
            }
        }
        let unscale = |x: &DMatrix<f64>, k: usize| -> Vec<f64> {
            (0..n).map(|j| x[(j, k)] * f.scale[j]).collect()
        };
        if !moved {
            return Ok(Some((unscale(&f.x, 0), unscale(&f.x, 1))));
        }
        let mut y = tr_mul_narrow(&f.amat, &u);
        let yw = tr_mul_narrow(&f.amat, &w);
        for j in 0..n {
            for k in 0..2 {
                y[(j, k)] += j as f64 * yw[(j, k)];
            }
        }
        let z =
            f.r.tr_solve_upper_triangular(&y)
                .and_then(|z| f.r.solve_upper_triangular(&z))
                .ok_or(LineFailure::LeastSquares)?;
        let x = &f.x + z;
        let (alpha, beta) = (unscale(&x, 0), unscale(&x, 1));
        if alpha.iter().chain(&beta).any(|v| !v.is_finite()) {
            return Err(LineFailure::LeastSquares);
        }
        Ok(Some((alpha, beta)))
    }

    /// Coefficients of a line whose kink moved a little from the factored one's (the
    /// detachment angle's Jacobian column): the least-squares system at the new line's
    /// own collocation angles (they move with the kink), solved to first order in its
    /// change from the factored one, `dx = (ÃᵀÃ)⁻¹ [Ãᵀ(Δb − ΔÃ x) + ΔÃᵀ(b − Ã x)]`
    /// with the full row differences `ΔÃ`, `Δb` (the same formula as
    /// [`Self::linearized`], whose rows move only through `ρ̄`). Exact to second order
    /// in the change, as a finite difference needs; it replaces a fresh Gram matrix and
    /// Cholesky factor by two products with the old factor.
    pub fn linearized_moved(
        &self,
        f: &LsFactor,
        c: &dyn Contour,
    ) -> Result<Coefficients, LineFailure> {
        let (m, n) = f.amat.shape();
        let angles = self.collocation_angles(c.kink());
        if angles.len() != m {
            return Err(LineFailure::LeastSquares);
        }
        let mut zr = Vec::with_capacity(m);
        let mut zi = Vec::with_capacity(m);
        let mut db = DMatrix::zeros(m, 2);
        for (i, &th) in angles.iter().enumerate() {
            let rho = c.rho(th);
            if !(rho > 0.0 && rho.is_finite()) {
                return Err(LineFailure::InvalidLine { theta: th, rho });
            }
            let (sn, co) = th.sin_cos();
            zr.push(rho * co);
            zi.push(rho * sn);
            let e = (1.0 - rho) * (1.0 + rho);
            db[(i, 0)] = -rho * co * e - f.b[(i, 0)];
            db[(i, 1)] = -2.0 * e - f.b[(i, 1)];
        }
        // ΔÃ column by column (the factored system's column scaling), the powers of
        // all the angles advancing together as in `coefficients_factored`.
        let mut da = DMatrix::zeros(m, n);
        let (mut pr, mut pi) = (vec![1.0; m], vec![0.0; m]);
        let columns = da
            .as_mut_slice()
            .chunks_exact_mut(m)
            .zip(f.amat.as_slice().chunks_exact(m));
        for ((new, old), &sj) in columns.zip(&f.scale) {
            for i in 0..m {
                new[i] = pr[i] * sj - old[i];
                let nr = pr[i] * zr[i] - pi[i] * zi[i];
                pi[i] = pr[i] * zi[i] + pi[i] * zr[i];
                pr[i] = nr;
            }
        }
        let resid = &f.b - mul_narrow(&f.amat, &f.x);
        let y = tr_mul_narrow(&f.amat, &(db - mul_narrow(&da, &f.x))) + tr_mul_narrow(&da, &resid);
        let z =
            f.r.tr_solve_upper_triangular(&y)
                .and_then(|z| f.r.solve_upper_triangular(&z))
                .ok_or(LineFailure::LeastSquares)?;
        let x = &f.x + z;
        let alpha: Vec<f64> = (0..n).map(|j| x[(j, 0)] * f.scale[j]).collect();
        let beta: Vec<f64> = (0..n).map(|j| x[(j, 1)] * f.scale[j]).collect();
        if alpha.iter().chain(&beta).any(|v| !v.is_finite()) {
            return Err(LineFailure::LeastSquares);
        }
        Ok((alpha, beta))
    }

    /// The derivatives of the coefficients with respect to `K` parameters of the line
    /// at once (its node values), at fixed kink: `basis` holds `∂ρ̄/∂v_j` at the
    /// factor's collocation angles (row-major `m × K`). The same first-order formula
    /// as [`Self::linearized`] (which is linear in `δρ̄`), one matrix product for all
    /// the columns of a Jacobian instead of one least-squares update per column.
    /// Returns `(∂α/∂v, ∂β/∂v)`, each `(N + 1) × K`.
    pub fn coefficient_jacobian(
        &self,
        f: &LsFactor,
        t: &LsTangent,
        basis: &[f64],
        k: usize,
    ) -> Result<(DMatrix<f64>, DMatrix<f64>), LineFailure> {
        let (m, n) = f.amat.shape();
        // Only the rows on the free arc move with the nodes (the footprint half of the
        // collocation angles has ρ̄ = 1 whatever they are): the product over those.
        let moving: Vec<usize> = (0..m)
            .filter(|&i| basis[i * k..(i + 1) * k].iter().any(|&s| s != 0.0))
            .collect();
        let rows = moving.len();
        // Columns: [u_α | u_β | w_α | w_β], each K wide.
        let mut uw = DMatrix::zeros(rows, 4 * k);
        for (c, &i) in moving.iter().enumerate() {
            let row = &basis[i * k..(i + 1) * k];
            for (j, &s) in row.iter().enumerate() {
                uw[(c, j)] = s * t.slope[(i, 0)];
                uw[(c, k + j)] = s * t.slope[(i, 1)];
                uw[(c, 2 * k + j)] = s * t.resid[(i, 0)];
                uw[(c, 3 * k + j)] = s * t.resid[(i, 1)];
            }
        }
        let amat = f.amat.select_rows(&moving);
        let prod = amat.transpose() * uw;
        let mut y = DMatrix::zeros(n, 2 * k);
        for r in 0..n {
            for j in 0..2 * k {
                y[(r, j)] = prod[(r, j)] + r as f64 * prod[(r, 2 * k + j)];
            }
        }
        let z =
            f.r.tr_solve_upper_triangular(&y)
                .and_then(|z| f.r.solve_upper_triangular(&z))
                .ok_or(LineFailure::LeastSquares)?;
        let da = DMatrix::from_fn(n, k, |r, j| z[(r, j)] * f.scale[r]);
        let db = DMatrix::from_fn(n, k, |r, j| z[(r, k + j)] * f.scale[r]);
        if da.iter().chain(db.iter()).any(|v| !v.is_finite()) {
            return Err(LineFailure::LeastSquares);
        }
        Ok((da, db))
    }

    /// The derivatives of the shape integrals `(Ā, E, L, K)` with respect to the `K`
    /// node values (first order, as [`Self::integrals_near`]): `basis` holds
    /// `∂ρ̄/∂v_j` at the tangent's quadrature angles (row-major), `da`, `db` the
    /// coefficients' derivatives ([`Self::coefficient_jacobian`]).
    pub fn integral_jacobian(
        &self,
        t: &IntTangent,
        basis: &[f64],
        k: usize,
        da: &DMatrix<f64>,
        db: &DMatrix<f64>,
    ) -> Vec<[f64; 4]> {
        let mut out = vec![[0.0; 4]; k];
        for (q, w) in t.d_rho.iter().enumerate() {
            for (j, &s) in basis[q * k..(q + 1) * k].iter().enumerate() {
                if s != 0.0 {
                    for c in 0..4 {
                        out[j][c] += w[c] * s;
                    }
                }
            }
        }
        for (j, d) in out.iter_mut().enumerate() {
            for n in 0..t.d_alpha.len() {
                d[2] += t.d_alpha[n] * da[(n, j)];
                d[3] += t.d_beta[n] * db[(n, j)];
            }
            d.iter_mut().for_each(|v| *v *= 2.0);
        }
        out
    }

    /// Coefficients and the shape integrals: radial integrals exact (the integrands
    /// are polynomials in `r̄` times `cos nθ`), θ by Gauss–Legendre on each panel.
    #[cfg(test)]
    pub fn shape(&self, c: &dyn Contour) -> Result<LineShape, LineFailure> {
        let (alpha, beta) = self.coefficients(c)?;
        Ok(self.integrals(c, alpha, beta))
    }

    pub fn integrals(&self, c: &dyn Contour, alpha: Vec<f64>, beta: Vec<f64>) -> LineShape {
        let panels = c.panels();
        let q = self.node_values(c, &panels);
        let nq = q.theta.len();
        // Σ_n (α_n, β_n) Re zⁿ ρ̄²/(n + 2) at every node, the harmonics advancing
        // together over the nodes (the same sums, in the same order, per node).
        let (sa, sk) = harmonic_sums(alpha.as_slice(), beta.as_slice(), &self.inv_n2, &q);
        let (mut ar, mut el, mut li, mut ki) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..nq {
            let (rho, co, w) = (q.rho[i], q.cos[i], q.weight[i]);
            let r2 = rho * rho;
            ar += w * 0.5 * r2;
            el += w * (0.5 * r2 - 0.25 * r2 * r2);
            let pa = co * (rho * r2 / 3.0 - rho * r2 * r2 / 5.0);
            let pk = r2 - 0.5 * r2 * r2;
            li += w * (pa + sa[i]);
            ki += w * (pk + sk[i]);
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

    /// The first-order change of [`Self::integrals`] with the line (at fixed panels,
    /// i.e. fixed detachment angle) and with the coefficients, at one line: per
    /// quadrature node the weight of `δρ̄` there, per harmonic the weight of `δα_n`,
    /// `δβ_n` (the integrals are linear in the coefficients). For Jacobian columns.
    pub fn integral_tangent(&self, c: &dyn Contour, alpha: &[f64], beta: &[f64]) -> IntTangent {
        let panels = c.panels();
        let n1 = alpha.len();
        let mut t = IntTangent {
            kink: c.kink(),
            angles: Vec::new(),
            rho: Vec::new(),
            d_rho: Vec::new(),
            d_alpha: vec![0.0; n1],
            d_beta: vec![0.0; n1],
        };
        let q = self.node_values(c, &panels);
        let nq = q.theta.len();
        // Re zⁿ ρ̄ (n ≥ 0): ∂/∂ρ̄ of Re zⁿ ρ̄²/(n + 2); the harmonics advance together
        // over the nodes (the same sums, in the same order, per node and per harmonic).
        let (mut pr, mut pim) = (q.rho.clone(), vec![0.0; nq]);
        let (mut sa, mut sk) = (vec![0.0; nq], vec![0.0; nq]);
        for n in 0..n1 {
            let (an, bn, inv) = (alpha[n], beta[n], self.inv_n2[n]);
            let mut dn = t.d_alpha[n];
            for i in 0..nq {
                sa[i] += an * pr[i];
                sk[i] += bn * pr[i];
                dn += q.weight[i] * pr[i] * q.rho[i] * inv;
                let nr = pr[i] * q.zr[i] - pim[i] * q.zi[i];
                pim[i] = pr[i] * q.zi[i] + pim[i] * q.zr[i];
                pr[i] = nr;
            }
            t.d_alpha[n] = dn;
        }
        for i in 0..nq {
            let (rho, co, w) = (q.rho[i], q.cos[i], q.weight[i]);
            let r2 = rho * rho;
            let d_area = w * rho;
            let d_elastic = w * (rho - rho * r2);
            let d_lift = w * (co * (r2 - r2 * r2) + sa[i]);
            let d_ind = w * (2.0 * rho - 2.0 * rho * r2 + sk[i]);
            t.d_rho.push([d_area, d_elastic, d_lift, d_ind]);
        }
        t.angles = q.theta;
        t.rho = q.rho;
        t.d_beta.copy_from_slice(&t.d_alpha);
        t
    }

    /// [`Self::integrals`] of a line near the one of `t` (same kink) with
    /// coefficients `alpha`, `beta`, to first order from `base` (that line's
    /// integrals); `None` if the kink differs.
    pub fn integrals_near(
        &self,
        t: &IntTangent,
        base: &LineShape,
        c: &dyn Contour,
        alpha: Vec<f64>,
        beta: Vec<f64>,
    ) -> Option<LineShape> {
        if c.kink() != t.kink {
            return None;
        }
        let mut d = [0.0; 4];
        for (q, &th) in t.angles.iter().enumerate() {
            let dr = c.rho(th) - t.rho[q];
            if dr != 0.0 {
                for k in 0..4 {
                    d[k] += t.d_rho[q][k] * dr;
                }
            }
        }
        for n in 0..alpha.len() {
            d[2] += t.d_alpha[n] * (alpha[n] - base.alpha[n]);
            d[3] += t.d_beta[n] * (beta[n] - base.beta[n]);
        }
        Some(LineShape {
            alpha,
            beta,
            area: base.area + 2.0 * d[0],
            elastic: base.elastic + 2.0 * d[1],
            lift: base.lift + 2.0 * d[2],
            indentation: base.indentation + 2.0 * d[3],
        })
    }

    /// Dissipation integral `I = ∬ |r̄² cosθ g_adv| dr̄ dθ` (P27): along each
    /// quadrature ray the integrand is a polynomial; it is split at its sign changes
    /// (bisection on a sample grid) and integrated exactly.
    pub fn dissipation(&self, c: &dyn Contour, alpha: &[f64]) -> f64 {
        // The line's own panels with a break at π/2: 3e-10–9.4e-8 relative to a
        // 32-sub-panel, 200-bracket reference at Pe0 6–20 (test
        // `the_dissipation_integral_is_resolved`; 4 sub-panels without the break gave 1e-7–6e-7 at
        // 4.7 times the cost). The brackets only find the sign changes (the
        // antiderivative is exact between them): half the degree gives the same digits
        // as twice that.
        self.dissipation_with(c, alpha, 1, alpha.len().max(4) / 2 + 4)
    }

    /// [`Self::dissipation`] with `split` sub-panels per panel and `samples` root
    /// brackets per ray (resolution study).
    pub(crate) fn dissipation_with(
        &self,
        c: &dyn Contour,
        alpha: &[f64],
        split: usize,
        samples: usize,
    ) -> f64 {
        dissipation_sum(self, c, alpha, split, samples)
    }
}

/// The series' share of the lift and indentation integrands at every quadrature
/// node, `Σ_n (α_n, β_n) Re zⁿ ρ̄²/(n + 2)`, the harmonics advancing together over
/// the nodes (the same sums, in the same order, per node).
fn harmonic_sums(
    alpha: &[f64],
    beta: &[f64],
    inv_n2: &[f64],
    q: &NodeValues,
) -> (Vec<f64>, Vec<f64>) {
    let nq = q.theta.len();
    let (mut pr, mut pim) = (
        q.rho.iter().map(|r| r * r).collect::<Vec<_>>(),
        vec![0.0; nq],
    );
    let (mut sa, mut sk) = (vec![0.0; nq], vec![0.0; nq]);
    for n in 0..alpha.len() {
        let (an, bn, inv) = (alpha[n], beta[n], inv_n2[n]);
        for i in 0..nq {
            let f = pr[i] * inv;
            sa[i] += an * f;
            sk[i] += bn * f;
            let nr = pr[i] * q.zr[i] - pim[i] * q.zi[i];
            pim[i] = pr[i] * q.zi[i] + pim[i] * q.zr[i];
            pr[i] = nr;
        }
    }
    (sa, sk)
}

/// The unit-norm columns `Re zʲ / ‖Re zʲ‖` of the collocation matrix (column-major,
/// `m × n`) and their scales: the powers of all the angles advance together
/// (independent chains, contiguous columns).
fn collocation_columns(zr: &[f64], zi: &[f64], n: usize) -> (Vec<f64>, Vec<f64>) {
    let m = zr.len();
    let mut a = Vec::with_capacity(m * n);
    let mut scale = vec![1.0; n];
    let (mut pr, mut pi) = (vec![1.0; m], vec![0.0; m]);
    for sj in scale.iter_mut() {
        // (four partial sums: a single running sum is bound by its latency)
        let nrm = dot4(&pr, &pr).sqrt();
        if nrm > 0.0 {
            *sj = 1.0 / nrm;
            let inv = *sj;
            a.extend(pr.iter().map(|v| v * inv));
        } else {
            a.extend_from_slice(&pr);
        }
        for i in 0..m {
            let nr = pr[i] * zr[i] - pi[i] * zi[i];
            pi[i] = pr[i] * zi[i] + pi[i] * zr[i];
            pr[i] = nr;
        }
    }
    (a, scale)
}

/// `A x` for a tall `A` (m × n) and a narrow `x` (n × k, k = 2 here): one axpy per
/// column of `A` and of `x` over contiguous columns (nalgebra's generic product runs
/// these shapes element by element).
fn mul_narrow(a: &DMatrix<f64>, x: &DMatrix<f64>) -> DMatrix<f64> {
    let m = a.nrows();
    debug_assert_eq!(x.nrows(), a.ncols());
    let mut out = DMatrix::zeros(m, x.ncols());
    let columns = out.as_mut_slice().chunks_exact_mut(m);
    for (oc, xc) in columns.zip(x.as_slice().chunks_exact(x.nrows())) {
        // out_k = Σ_j x_jk A_j, column after column of A
        for (ac, &s) in a.as_slice().chunks_exact(m).zip(xc) {
            oc.iter_mut().zip(ac).for_each(|(o, &v)| *o += v * s);
        }
    }
    out
}

/// `Aᵀ b` for a tall `A` (m × n) and a narrow `b` (m × k): dot products of contiguous
/// columns, four partial sums each (independent chains).
fn tr_mul_narrow(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let (m, n) = a.shape();
    debug_assert_eq!(b.nrows(), m);
    let mut out = DMatrix::zeros(n, b.ncols());
    for (k, bc) in b.as_slice().chunks_exact(m).enumerate() {
        for (j, ac) in a.as_slice().chunks_exact(m).enumerate() {
            out[(j, k)] = dot4(ac, bc);
        }
    }
    out
}

/// `Σ a_i b_i` in four interleaved partial sums.
#[inline(always)]
fn dot4(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    for (x, y) in ra.iter().zip(rb) {
        acc[0] += x * y;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// The body of [`Kernels::dissipation_with`].
fn dissipation_sum(
    k: &Kernels,
    c: &dyn Contour,
    alpha: &[f64],
    split: usize,
    samples: usize,
) -> f64 {
    let panels = c.panels();
    // Finer panels for the absolute value's kinks in θ (where g_adv changes sign).
    let mut fine = Vec::with_capacity(split * panels.len());
    for p in panels.windows(2) {
        for i in 0..split {
            fine.push(p[0] + (p[1] - p[0]) * i as f64 / split as f64);
        }
    }
    fine.push(PI);
    // |cos θ| has its kink at θ = π/2, where g_adv does not vanish off the circle:
    // a panel break there (without it, 4 sub-panels reached 1e-7–6e-7, converging
    // only algebraically; with it one reaches 1e-9–1e-7).
    if let Some(i) = fine.iter().position(|&t| t >= 0.5 * PI) {
        if fine[i] != 0.5 * PI {
            fine.insert(i, 0.5 * PI);
        }
    }
    let deg = alpha.len().max(4);
    let mut coef = vec![0.0; deg];
    let (mut rs, mut fs) = (vec![0.0; samples + 1], vec![0.0; samples + 1]);
    let mut anti_coef = vec![0.0; deg];
    let mut total = 0.0;
    for (th, w) in k.nodes(&fine) {
        let rho = c.rho(th);
        let co = th.cos();
        coef.iter_mut().for_each(|v| *v = 0.0);
        // cos nθ by two interleaved recurrences (as in `ray_quotient`).
        let mut chebyshev = CosMultiples::new(co);
        for (pair, a) in coef.chunks_mut(2).zip(alpha.chunks(2)) {
            let (even, odd) = chebyshev.next_pair();
            pair[0] += a[0] * even;
            if let (Some(cn), Some(an)) = (pair.get_mut(1), a.get(1)) {
                *cn += an * odd;
            }
        }
        coef[1] += co;
        coef[3] -= co;
        for ((q, &v), &inv) in anti_coef.iter_mut().zip(&coef).zip(&k.inv_k3) {
            *q = v * inv;
        }
        let anti = |r: f64| poly(&anti_coef, r) * r * r * r;
        // All samples of the ray at once (the same Horner sums, independent
        // chains: the latency of one overlaps the others).
        for (s, r) in rs.iter_mut().enumerate() {
            *r = rho * s as f64 / samples as f64;
        }
        horner_many(&coef, &rs, &mut fs);
        let mut ray = 0.0;
        let mut a_lo = 0.0;
        for s in 1..=samples {
            let (r_lo, f_lo, r_hi, f_hi) = (rs[s - 1], fs[s - 1], rs[s], fs[s]);
            if f_lo * f_hi < 0.0 {
                let root = bracketed_root(&coef, r_lo, f_lo, r_hi, f_hi);
                let a_root = anti(root);
                ray += (a_root - a_lo).abs();
                a_lo = a_root;
            }
        }
        ray += (anti(rho) - a_lo).abs();
        total += w * co.abs() * ray;
    }
    2.0 * total
}

#[cfg(test)]
mod tests;
