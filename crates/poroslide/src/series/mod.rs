//! Contact shape and series solution of the reduced pore pressure.
//!
//! Implements MODEL.md §4 (reduced problem, general solution P26) and §7
//! ("Contact line", "Boundary conditions" item 1, "Derived quantities").
//!
//! All quantities are reduced: lengths in units of the current contact radius
//! `a` (`r̄ = r/a`), pressures in units of `P = 2F/(π a0²)`. The contact line is
//! circular at the front and half an ellipse of rear semi-axis `ζ` at the back:
//! `ρ̄(θ) = 1` for `|θ| ≤ π/2`, `ρ̄(θ) = 1/sqrt(cos²θ/ζ² + sin²θ)` for `|θ| ≥ π/2`,
//! with `0 < ζ ≤ 1`. The leading edge is `θ = 0`, the trailing edge `θ = π`.
//!
//! The two shape functions
//! `g_adv = r̄ cosθ (1 − r̄²) + Σ_{n=0..N} α_n r̄ⁿ cos nθ` and
//! `g_ind = 2 (1 − r̄²) + Σ_{n=0..N} β_n r̄ⁿ cos nθ`
//! solve `Δg_adv = −8 r̄ cosθ`, `Δg_ind = −8` and vanish on the contact line; the
//! harmonic coefficients are found by least squares on the contour. Everything
//! here depends on `ζ` only.

#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

use std::f64::consts::{FRAC_PI_2, PI};

use gauss_quad::legendre::GaussLegendre;
use nalgebra::DMatrix;
use serde::Serialize;

/// The series solution could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SeriesError {
    /// The collocation least-squares problem is rank deficient or non-finite.
    #[error("least-squares series solve failed for ζ = {zeta}")]
    LeastSquaresFailed {
        /// ζ of the failing shape.
        zeta: f64,
    },
}

/// Reduced contact-line radius `ρ̄(θ)` (MODEL.md §7 "Contact line").
///
/// `θ` may be any real angle (the line is even and 2π-periodic); `0 < ζ ≤ 1`.
/// Returns `1` on the front half `|θ| ≤ π/2` and the ellipse `x̄²/ζ² + ȳ² = 1`
/// on the rear half.
pub fn contact_radius(zeta: f64, theta: f64) -> f64 {
    contact_radius_at(zeta, theta.cos(), || theta.sin())
}

/// [`contact_radius`] from `cos θ`, with `sin θ` asked for only on the rear half
/// (for callers that hold them already).
#[inline]
pub(crate) fn contact_radius_at(zeta: f64, cos_theta: f64, sin_theta: impl FnOnce() -> f64) -> f64 {
    let c = cos_theta;
    if c >= 0.0 || zeta >= 1.0 {
        1.0
    } else {
        let s = sin_theta();
        1.0 / (c * c / (zeta * zeta) + s * s).sqrt()
    }
}

/// `Σ_{n} c_n r̄ⁿ cos nθ`, evaluated as `Re Σ c_n zⁿ` (complex Horner, `z = r̄ e^{iθ}`).
#[inline]
pub(crate) fn harmonic_sum(coeffs: &[f64], r: f64, cos_t: f64, sin_t: f64) -> f64 {
    let (zr, zi) = (r * cos_t, r * sin_t);
    let (mut pr, mut pi) = (0.0, 0.0);
    for &c in coeffs.iter().rev() {
        let nr = pr * zr - pi * zi + c;
        let ni = pr * zi + pi * zr;
        pr = nr;
        pi = ni;
    }
    pr
}

/// A solved contact shape: harmonic coefficients and shape integrals for one `ζ`.
///
/// MODEL.md §4 (P26) and §7. All integrals are over the reduced contact
/// `r̄ ≤ ρ̄(θ)`, `θ ∈ (−π, π]`, with area element `r̄ dr̄ dθ` unless noted.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactShape {
    /// Rear semi-axis `ζ ∈ (0, 1]` of the contact line (units of `a`).
    pub zeta: f64,
    /// Harmonic coefficients `α_0..α_N` of `g_adv`.
    pub alpha: Vec<f64>,
    /// Harmonic coefficients `β_0..β_N` of `g_ind`.
    pub beta: Vec<f64>,
    /// `E(ζ) = ∬ (1 − r̄²) r̄ dr̄ dθ = (π/4)(1 + ζ(3 − ζ²)/2)` (closed form).
    pub elastic_integral: f64,
    /// `L(ζ) = ∬ g_adv r̄ dr̄ dθ` (zero for a circle).
    pub lift_integral: f64,
    /// `K(ζ) = ∬ g_ind r̄ dr̄ dθ` (`π` for a circle).
    pub indentation_integral: f64,
    /// `Ā(ζ) = ∬ r̄ dr̄ dθ = π/2 + πζ/2`.
    pub area: f64,
    /// Dissipation integral `I(ζ) = ∬ |r̄² cosθ g_adv| dr̄ dθ` (P27; `π/12` for a circle).
    pub dissipation_integral: f64,
    /// Largest contour residual `max |g_adv|` at the collocation points; `None` for a
    /// shape interpolated from the ζ table, which keeps no residuals.
    pub residual_adv: Option<f64>,
    /// Largest contour residual `max |g_ind|` at the collocation points; `None` as
    /// `residual_adv`.
    pub residual_ind: Option<f64>,
}

impl ContactShape {
    /// Exact circle (`ζ = 1`, all coefficients zero) with `N + 1` coefficients.
    pub fn circle(harmonics: usize) -> Self {
        Self {
            zeta: 1.0,
            alpha: vec![0.0; harmonics + 1],
            beta: vec![0.0; harmonics + 1],
            elastic_integral: FRAC_PI_2,
            lift_integral: 0.0,
            indentation_integral: PI,
            area: PI,
            dissipation_integral: PI / 12.0,
            residual_adv: Some(0.0),
            residual_ind: Some(0.0),
        }
    }

    /// Contact-line radius `ρ̄(θ)` of this shape.
    pub fn radius(&self, theta: f64) -> f64 {
        contact_radius(self.zeta, theta)
    }

    /// Whether the reduced point `(r̄, θ)` lies in the closed contact.
    pub fn contains(&self, r: f64, theta: f64) -> bool {
        r <= self.radius(theta)
    }

    /// Advective shape function `g_adv(r̄, θ)` (P26); `p̄ᵒ = ā³ Pe0 g_adv`.
    pub fn g_adv(&self, r: f64, theta: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        r * c * (1.0 - r * r) + harmonic_sum(&self.alpha, r, c, s)
    }

    /// Indentation shape function `g_ind(r̄, θ)` (P26).
    pub fn g_ind(&self, r: f64, theta: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        2.0 * (1.0 - r * r) + harmonic_sum(&self.beta, r, c, s)
    }
}

/// Closed form of `E(ζ) = ∬(1 − r̄²) r̄ dr̄ dθ = (π/4)(1 + ζ(3 − ζ²)/2)` (MODEL.md §7).
pub fn elastic_integral_exact(zeta: f64) -> f64 {
    0.25 * PI * (1.0 + 0.5 * zeta * (3.0 - zeta * zeta))
}

/// Closed form of the reduced area `Ā(ζ) = π/2 + πζ/2` (MODEL.md §7).
pub fn area_exact(zeta: f64) -> f64 {
    FRAC_PI_2 * (1.0 + zeta)
}

/// Least-squares series solver for the contact shape (MODEL.md §7 item 1).
///
/// Holds the discretization: `N` harmonics, the collocation angles on
/// `θ ∈ [0, π]` (clustered at the curvature jump `θ = π/2`) and the
/// Gauss–Legendre rule used on each quarter `[0, π/2]`, `[π/2, π]`.
#[derive(Debug, Clone)]
pub struct ShapeSolver {
    harmonics: usize,
    collocation: Vec<f64>,
    quad: Vec<(f64, f64)>,
    /// `∫_{−π/2}^{π/2} cos nθ dθ / (n + 2)`: exact front-half radial-angular integrals.
    front_moments: Vec<f64>,
    /// Number of leading collocation points on the front half `θ ≤ π/2`, where
    /// `ρ̄ = 1` whatever ζ.
    front_count: usize,
    /// The R factor (column-major, `(N+1)²`) of the front rows of the collocation
    /// matrix. Those rows and their right-hand sides (zero) do not depend on ζ, so
    /// replacing them by R (an orthogonal transformation) leaves the least-squares
    /// solution unchanged and makes every solve a third smaller.
    front_r: Option<Vec<f64>>,
}

/// Stopping rule of the sign-change search along a ray: an exact zero, a bracket
/// narrower than the tolerance, or 60 iterations.
struct RayTolerance(f64);

impl roots::Convergency<f64> for RayTolerance {
    fn is_root_found(&mut self, y: f64) -> bool {
        y == 0.0
    }

    fn is_converged(&mut self, x1: f64, x2: f64) -> bool {
        (x1 - x2).abs() < self.0
    }

    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter >= 60
    }
}

impl ShapeSolver {
    /// New solver with `harmonics = N ≥ 1`, `collocation_points ≥ N + 1` points on
    /// `[0, π]` and a `theta_quadrature`-point Gauss–Legendre rule per quarter.
    pub fn new(harmonics: usize, collocation_points: usize, theta_quadrature: usize) -> Self {
        let m = collocation_points.max(harmonics + 2);
        // Half the points on each side of π/2, clustered there by a sine map.
        let half = m / 2;
        let mut collocation = Vec::with_capacity(m + 1);
        for k in 0..half {
            let t = k as f64 / half as f64;
            collocation.push(FRAC_PI_2 * (0.5 * PI * t).sin());
        }
        collocation.push(FRAC_PI_2);
        let rear = m - half;
        for k in (0..rear).rev() {
            let t = k as f64 / rear as f64;
            collocation.push(PI - FRAC_PI_2 * (0.5 * PI * t).sin());
        }
        let q = theta_quadrature.max(1);
        let rule = GaussLegendre::new(q.try_into().expect("q >= 1"));
        let quad = rule
            .as_node_weight_pairs()
            .iter()
            .map(|&(x, w)| (x, w))
            .collect();
        let front_moments = (0..=harmonics)
            .map(|n| {
                let ang = if n == 0 {
                    PI
                } else {
                    2.0 * (n as f64 * FRAC_PI_2).sin() / n as f64
                };
                ang / (n as f64 + 2.0)
            })
            .collect();
        let n = harmonics + 1;
        let front_count = half + 1;
        let front_r = (front_count >= n).then(|| {
            let mut af = vec![0.0; front_count * n];
            for (i, &th) in collocation[..front_count].iter().enumerate() {
                let (s, c) = th.sin_cos();
                let (mut pr, mut pi) = (1.0, 0.0);
                for j in 0..n {
                    af[j * front_count + i] = pr;
                    let nr = pr * c - pi * s;
                    pi = pr * s + pi * c;
                    pr = nr;
                }
            }
            let r = nalgebra::DMatrix::from_column_slice(front_count, n, &af)
                .qr()
                .r();
            r.as_slice().to_vec()
        });
        Self {
            harmonics,
            collocation,
            quad,
            front_moments,
            front_count,
            front_r,
        }
    }

    /// Number of harmonics `N` (coefficients `0..=N`).
    pub fn harmonics(&self) -> usize {
        self.harmonics
    }

    /// Collocation angles on `[0, π]`.
    pub fn collocation_angles(&self) -> &[f64] {
        &self.collocation
    }

    /// Gauss–Legendre nodes/weights mapped to `[a, b]`.
    fn mapped(&self, a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let h = 0.5 * (b - a);
        let c = 0.5 * (b + a);
        self.quad.iter().map(move |&(x, w)| (c + h * x, h * w))
    }

    /// Least-squares coefficients `(α, β)` for `ζ` (MODEL.md §7 item 1).
    ///
    /// One Householder QR (nalgebra's, with column equilibration) serves both right-hand
    /// sides. Returns the coefficients and the largest contour residuals.
    /// `ζ = 1` short-circuits to exact zeros.
    #[allow(clippy::type_complexity)]
    pub fn coefficients(&self, zeta: f64) -> Result<(Vec<f64>, Vec<f64>, f64, f64), SeriesError> {
        let n = self.harmonics + 1;
        if zeta >= 1.0 {
            return Ok((vec![0.0; n], vec![0.0; n], 0.0, 0.0));
        }
        if !(zeta > 0.0 && zeta.is_finite()) {
            return Err(SeriesError::LeastSquaresFailed { zeta });
        }
        // The ζ-independent front rows enter through their R factor (zero
        // right-hand sides), followed by the rear rows.
        let (rows, skip) = match &self.front_r {
            Some(_) => (self.collocation[self.front_count..].to_vec(), n),
            None => (self.collocation.clone(), 0),
        };
        let m = skip + rows.len();
        // Column-major m×n matrix, two right-hand sides.
        let mut a = vec![0.0; m * n];
        let mut b0 = vec![0.0; m];
        let mut b1 = vec![0.0; m];
        if let Some(r) = &self.front_r {
            for j in 0..n {
                a[j * m..j * m + n].copy_from_slice(&r[j * n..(j + 1) * n]);
            }
        }
        for (k, &th) in rows.iter().enumerate() {
            let i = skip + k;
            let rho = contact_radius(zeta, th);
            let (s, c) = th.sin_cos();
            let (zr, zi) = (rho * c, rho * s);
            let (mut pr, mut pi) = (1.0, 0.0);
            for j in 0..n {
                a[j * m + i] = pr;
                let nr = pr * zr - pi * zi;
                pi = pr * zi + pi * zr;
                pr = nr;
            }
            let e = 1.0 - rho * rho;
            b0[i] = -rho * c * e;
            b1[i] = -2.0 * e;
        }
        // Column equilibration.
        let mut scale = vec![1.0; n];
        for j in 0..n {
            let col = &mut a[j * m..(j + 1) * m];
            let nrm = col.iter().map(|v| v * v).sum::<f64>().sqrt();
            if nrm > 0.0 {
                scale[j] = 1.0 / nrm;
                col.iter_mut().for_each(|v| *v /= nrm);
            }
        }
        // nalgebra's Householder QR; Qᵀ applied to both right-hand sides at once.
        let mut rhs = DMatrix::from_fn(m, 2, |i, k| if k == 0 { b0[i] } else { b1[i] });
        let qr = DMatrix::from_vec(m, n, a).qr();
        qr.q_tr_mul(&mut rhs);
        let r = qr.r();
        let diag = r.diagonal();
        let dmax = diag.amax();
        if diag.iter().any(|d| d.abs() <= 1e-15 * dmax) || dmax == 0.0 {
            return Err(SeriesError::LeastSquaresFailed { zeta });
        }
        let x = r
            .solve_upper_triangular(&rhs.rows(0, n))
            .ok_or(SeriesError::LeastSquaresFailed { zeta })?;
        let x0: Vec<f64> = (0..n).map(|j| x[(j, 0)] * scale[j]).collect();
        let x1: Vec<f64> = (0..n).map(|j| x[(j, 1)] * scale[j]).collect();
        if x0.iter().chain(x1.iter()).any(|v| !v.is_finite()) {
            return Err(SeriesError::LeastSquaresFailed { zeta });
        }
        // Contour residuals at the collocation points.
        let (mut ra, mut ri) = (0.0f64, 0.0f64);
        for &th in &self.collocation {
            let rho = contact_radius(zeta, th);
            let (s, c) = th.sin_cos();
            let e = 1.0 - rho * rho;
            ra = ra.max((rho * c * e + harmonic_sum(&x0, rho, c, s)).abs());
            ri = ri.max((2.0 * e + harmonic_sum(&x1, rho, c, s)).abs());
        }
        Ok((x0, x1, ra, ri))
    }

    /// `(L, K)` for given coefficients: radial integrals exact, front half
    /// analytic, rear quarter by Gauss–Legendre (doubled for symmetry).
    pub fn lift_and_indentation(&self, zeta: f64, alpha: &[f64], beta: &[f64]) -> (f64, f64) {
        // Front half: particular parts 4/15 (adv) and π/2 (ind).
        let mut l = 4.0 / 15.0;
        let mut k = FRAC_PI_2;
        for (n, fm) in self.front_moments.iter().enumerate() {
            l += alpha[n] * fm;
            k += beta[n] * fm;
        }
        {
            let (mut lr, mut kr) = (0.0, 0.0);
            for (th, w) in self.mapped(FRAC_PI_2, PI) {
                let rho = contact_radius(zeta, th);
                let (s, c) = th.sin_cos();
                let r2 = rho * rho;
                let pa = c * (rho * r2 / 3.0 - rho * r2 * r2 / 5.0);
                let pk = r2 - 0.5 * r2 * r2;
                // Σ c_n ρ^{n+2}/(n+2) cos nθ
                let (zr, zi) = (rho * c, rho * s);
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
                lr += w * (pa + sa);
                kr += w * (pk + sk);
            }
            l += 2.0 * lr;
            k += 2.0 * kr;
        }
        (l, k)
    }

    /// `E(ζ)` and `Ā(ζ)` by the same quadrature (to test against the closed forms).
    pub fn elastic_and_area_quadrature(&self, zeta: f64) -> (f64, f64) {
        let (mut e, mut ar) = (0.0, 0.0);
        for (th, w) in self.mapped(FRAC_PI_2, PI) {
            let r2 = contact_radius(zeta, th).powi(2);
            e += w * (0.5 * r2 - 0.25 * r2 * r2);
            ar += w * 0.5 * r2;
        }
        (0.25 * PI + 2.0 * e, FRAC_PI_2 + 2.0 * ar)
    }

    /// Dissipation integral `I = ∬ |r̄² cosθ g_adv| dr̄ dθ` (P27).
    ///
    /// Along each quadrature ray `r̄² g_adv` is a polynomial; the radial interval
    /// is split at its sign changes (bracketed on a sample grid, refined by
    /// the Illinois method of the `roots` crate) and each piece is integrated exactly. The θ-integral uses a
    /// composite Gauss–Legendre rule on four panels of `[0, π]`, doubled.
    pub fn dissipation(&self, zeta: f64, alpha: &[f64]) -> f64 {
        let n = alpha.len();
        let deg = n.max(4);
        let mut coef = vec![0.0; deg];
        let samples = deg + 8;
        let mut total = 0.0;
        let panels = [0.0, 0.25 * PI, FRAC_PI_2, 0.75 * PI, PI];
        for p in 0..4 {
            for (th, w) in self.mapped(panels[p], panels[p + 1]) {
                let rho = contact_radius(zeta, th);
                let c = th.cos();
                // Radial polynomial of g_adv along the ray.
                coef.iter_mut().for_each(|v| *v = 0.0);
                let mut cn_prev = 1.0; // cos 0θ
                let mut cn = c; // cos 1θ
                for (j, a) in alpha.iter().enumerate() {
                    let cj = if j == 0 {
                        1.0
                    } else if j == 1 {
                        c
                    } else {
                        let next = 2.0 * c * cn - cn_prev;
                        cn_prev = cn;
                        cn = next;
                        next
                    };
                    coef[j] += a * cj;
                }
                coef[1] += c;
                coef[3] -= c;
                let poly = |r: f64| coef.iter().rev().fold(0.0, |acc, &v| acc * r + v);
                // Antiderivative of r² g(r).
                let anti = |r: f64| {
                    let mut acc = 0.0;
                    for (k, &v) in coef.iter().enumerate().rev() {
                        acc = acc * r + v / (k as f64 + 3.0);
                    }
                    acc * r * r * r
                };
                let mut ray = 0.0;
                let mut r_lo = 0.0;
                let mut f_lo = poly(0.0);
                let mut a_lo = 0.0;
                for s in 1..=samples {
                    let r_hi = rho * s as f64 / samples as f64;
                    let f_hi = poly(r_hi);
                    if f_lo * f_hi < 0.0 {
                        // Illinois (bracketed secant, the `roots` crate's regula
                        // falsi) for the sign change.
                        let mut tolerance = RayTolerance(1e-14 * rho);
                        // Brent if that stalls (never seen); the bracket's middle last.
                        let root = roots::find_root_regula_falsi(r_lo, r_hi, poly, &mut tolerance)
                            .or_else(|_| roots::find_root_brent(r_lo, r_hi, poly, &mut tolerance))
                            .unwrap_or(0.5 * (r_lo + r_hi));
                        let a_root = anti(root);
                        ray += (a_root - a_lo).abs();
                        a_lo = a_root;
                    }
                    r_lo = r_hi;
                    f_lo = f_hi;
                }
                ray += (anti(rho) - a_lo).abs();
                total += w * c.abs() * ray;
            }
        }
        2.0 * total
    }

    /// Full shape for `ζ`: coefficients, integrals, residuals (direct path).
    pub fn solve(&self, zeta: f64) -> Result<ContactShape, SeriesError> {
        if zeta >= 1.0 {
            return Ok(ContactShape::circle(self.harmonics));
        }
        let (alpha, beta, ra, ri) = self.coefficients(zeta)?;
        let (l, k) = self.lift_and_indentation(zeta, &alpha, &beta);
        let dissipation_integral = self.dissipation(zeta, &alpha);
        Ok(ContactShape {
            zeta,
            elastic_integral: elastic_integral_exact(zeta),
            lift_integral: l,
            indentation_integral: k,
            area: area_exact(zeta),
            dissipation_integral,
            residual_adv: Some(ra),
            residual_ind: Some(ri),
            alpha,
            beta,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent Cartesian finite-difference solve (Shortley–Weller stencils at
    /// the curved boundary, SOR) of `Δg = f`, `g = 0` on the contact line, on the
    /// half domain `ȳ ≥ 0` with mirror symmetry. Returns `(h, nodes, values)`.
    fn fd_solve(
        zeta: f64,
        n_per_unit: usize,
        rhs: &dyn Fn(f64, f64) -> f64,
    ) -> Vec<(f64, f64, f64)> {
        let h = 1.0 / n_per_unit as f64;
        let nx = 2 * n_per_unit + 1; // x ∈ [−1, 1]
        let ny = n_per_unit + 1; // y ∈ [0, 1]
        let xy = |i: usize, j: usize| (-1.0 + i as f64 * h, j as f64 * h);
        let phi = |x: f64, y: f64| {
            let r = x.hypot(y);
            r - contact_radius(zeta, y.atan2(x))
        };
        let inside = |x: f64, y: f64| phi(x, y) < 0.0;
        let mut idx = vec![usize::MAX; nx * ny];
        let mut nodes = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = xy(i, j);
                if inside(x, y) {
                    idx[j * nx + i] = nodes.len();
                    nodes.push((i, j));
                }
            }
        }
        // Distance to the boundary from (x, y) along (dx, dy), assuming the
        // neighbour at distance h is outside.
        let dist = |x: f64, y: f64, dx: f64, dy: f64| {
            let (mut a, mut b) = (0.0, h);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if inside(x + m * dx, y + m * dy) {
                    a = m;
                } else {
                    b = m;
                }
            }
            0.5 * (a + b)
        };
        // Stencil: value = (Σ c_k u_k − f) / c_p.
        struct St {
            nb: [usize; 4],
            c: [f64; 4],
            cp: f64,
            f: f64,
        }
        let mut st = Vec::with_capacity(nodes.len());
        for &(i, j) in &nodes {
            let (x, y) = xy(i, j);
            let mut nb = [usize::MAX; 4];
            let mut c = [0.0; 4];
            let mut cp = 0.0;
            // x direction
            let look = |ii: isize, jj: isize| -> Option<usize> {
                if ii < 0 || jj < 0 || ii as usize >= nx || jj as usize >= ny {
                    return None;
                }
                let k = idx[jj as usize * nx + ii as usize];
                (k != usize::MAX).then_some(k)
            };
            for (axis, (d1, d2)) in [((1isize, 0isize), (-1isize, 0isize)), ((0, 1), (0, -1))]
                .into_iter()
                .enumerate()
            {
                let mut hs = [h, h];
                let mut ks = [None, None];
                for (s, d) in [d1, d2].into_iter().enumerate() {
                    let (ii, mut jj) = (i as isize + d.0, j as isize + d.1);
                    if jj < 0 {
                        jj = 1; // mirror at y = 0
                    }
                    match look(ii, jj) {
                        Some(k) => ks[s] = Some(k),
                        None => hs[s] = dist(x, y, d.0 as f64, d.1 as f64),
                    }
                }
                let denom = hs[0] + hs[1];
                let a0 = 2.0 / (denom * hs[0]);
                let a1 = 2.0 / (denom * hs[1]);
                cp += a0 + a1;
                for (s, a) in [a0, a1].into_iter().enumerate() {
                    if let Some(k) = ks[s] {
                        nb[2 * axis + s] = k;
                        c[2 * axis + s] = a;
                    }
                }
            }
            st.push(St {
                nb,
                c,
                cp,
                f: rhs(x, y),
            });
        }
        let mut u = vec![0.0; nodes.len()];
        let omega = 2.0 / (1.0 + (PI * h).sin() * 0.9);
        for _sweep in 0..200_000 {
            let mut change = 0.0f64;
            for k in 0..u.len() {
                let s = &st[k];
                let mut acc = -s.f;
                for m in 0..4 {
                    if s.nb[m] != usize::MAX {
                        acc += s.c[m] * u[s.nb[m]];
                    }
                }
                let new = acc / s.cp;
                let du = omega * (new - u[k]);
                u[k] += du;
                change = change.max(du.abs());
            }
            if change < 1e-13 {
                break;
            }
        }
        nodes
            .iter()
            .zip(u)
            .map(|(&(i, j), v)| {
                let (x, y) = xy(i, j);
                (x, y, v)
            })
            .collect()
    }

    #[test]
    #[ignore = "slow (~1 min): run with --ignored; result recorded in the report"]
    fn series_matches_finite_differences() {
        // Richardson-extrapolated FD on h = 1/200 and 1/400 vs the series (N = 64). The
        // eight relaxation solves are independent: rayon spreads them over the cores.
        use rayon::prelude::*;
        let solver = ShapeSolver::new(64, 6 * 65, 64);
        type Rhs = fn(f64, f64) -> f64;
        let cases: [(&str, Rhs); 2] = [("adv", |x, _y| -8.0 * x), ("ind", |_x, _y| -8.0)];
        let jobs: Vec<(f64, &str, Rhs)> = [0.9, 0.7]
            .into_iter()
            .flat_map(|zeta| cases.map(|(name, f)| (zeta, name, f)))
            .collect();
        let errors: Vec<(f64, &str, f64)> = jobs
            .par_iter()
            .map(|&(zeta, name, f)| {
                let sh = solver.solve(zeta).unwrap();
                let (coarse, fine) =
                    rayon::join(|| fd_solve(zeta, 200, &f), || fd_solve(zeta, 400, &f));
                let mut map = std::collections::HashMap::new();
                for &(x, y, v) in &fine {
                    map.insert(((x * 400.0).round() as i64, (y * 400.0).round() as i64), v);
                }
                let mut err = 0.0f64;
                for &(x, y, vc) in &coarse {
                    let vf = map[&((x * 400.0).round() as i64, (y * 400.0).round() as i64)];
                    let rich = (4.0 * vf - vc) / 3.0;
                    let (r, th) = (x.hypot(y), y.atan2(x));
                    let g = if name == "adv" {
                        sh.g_adv(r, th)
                    } else {
                        sh.g_ind(r, th)
                    };
                    err = err.max((g - rich).abs());
                }
                (zeta, name, err)
            })
            .collect();
        for (zeta, name, err) in errors {
            eprintln!("zeta={zeta} {name}: max |series - FD| = {err:.3e}");
            assert!(err < 1e-4, "zeta={zeta} {name}: {err}");
        }
    }

    #[test]
    fn circle_is_exact() {
        let s = ShapeSolver::new(16, 80, 32);
        let sh = s.solve(1.0).unwrap();
        assert!(sh.alpha.iter().chain(&sh.beta).all(|&v| v == 0.0));
        assert!((sh.dissipation_integral - PI / 12.0).abs() < 1e-15);
        // Quadrature of the circle agrees with the closed forms.
        let (l, k) = s.lift_and_indentation(1.0, &sh.alpha, &sh.beta);
        assert!(l.abs() < 1e-14 && (k - PI).abs() < 1e-13, "{l} {k}");
        assert!((s.dissipation(1.0, &sh.alpha) - PI / 12.0).abs() < 1e-12);
        let (e, a) = s.elastic_and_area_quadrature(1.0);
        assert!((e - FRAC_PI_2).abs() < 1e-13 && (a - PI).abs() < 1e-13);
    }

    #[test]
    fn elastic_and_area_quadrature_match_closed_forms() {
        let s = ShapeSolver::new(16, 80, 48);
        for &z in &[0.2, 0.35, 0.5, 0.77, 0.9, 0.99] {
            let (e, a) = s.elastic_and_area_quadrature(z);
            let (ee, ae) = (elastic_integral_exact(z), area_exact(z));
            assert!((e - ee).abs() < 1e-12 + 1e-12 * ee, "E({z}) {e} vs {ee}");
            assert!((a - ae).abs() < 1e-12 + 1e-12 * ae, "A({z}) {a} vs {ae}");
        }
    }

    /// `Δ̄g_adv = −8 r̄ cosθ`, `Δ̄g_ind = −8` (MODEL.md §4: `p̄ = ā³[Pe0 g_adv + ā̇ g_ind]`
    /// solves `Δ̄p̄ = −8ā³ā̇ − 8ā³Pe0 r̄ cosθ`; the harmonic series adds nothing) for the
    /// library's own `ContactShape::g_adv`/`g_ind`, by a Richardson-extrapolated
    /// 5-point Laplacian in Cartesian coordinates, and both vanish on the contact line.
    #[test]
    fn laplacian_of_particular_parts() {
        let solver = ShapeSolver::new(24, 150, 48);
        let mut shapes = vec![ContactShape::circle(24)];
        for z in [0.97, 0.8, 0.5] {
            shapes.push(solver.solve(z).unwrap());
        }
        let lap5 = |g: &dyn Fn(f64, f64) -> f64, x: f64, y: f64, h: f64| {
            (g(x + h, y) + g(x - h, y) + g(x, y + h) + g(x, y - h) - 4.0 * g(x, y)) / (h * h)
        };
        // (4 L(h/2) − L(h))/3: O(h⁴) truncation.
        let lap = |g: &dyn Fn(f64, f64) -> f64, x: f64, y: f64| {
            let h = 4e-3;
            (4.0 * lap5(g, x, y, 0.5 * h) - lap5(g, x, y, h)) / 3.0
        };
        for sh in &shapes {
            assert!(sh.alpha.len() == 25 && sh.beta.len() == 25);
            if sh.zeta < 1.0 {
                // Not a trivially zero series: the test exercises the harmonics.
                assert!(sh.alpha.iter().any(|v| v.abs() > 1e-6));
                assert!(sh.beta.iter().any(|v| v.abs() > 1e-6));
            }
            let ga = |x: f64, y: f64| sh.g_adv(x.hypot(y), y.atan2(x));
            let gi = |x: f64, y: f64| sh.g_ind(x.hypot(y), y.atan2(x));
            let mut worst = (0.0f64, 0.0f64);
            for k in 0..24 {
                let th = -PI + 2.0 * PI * (k as f64 + 0.37) / 24.0;
                for s in [0.15, 0.5, 0.85] {
                    let r = s * sh.radius(th);
                    let (x, y) = (r * th.cos(), r * th.sin());
                    let ea = (lap(&ga, x, y) + 8.0 * x).abs();
                    let ei = (lap(&gi, x, y) + 8.0).abs();
                    worst = (worst.0.max(ea), worst.1.max(ei));
                    assert!(
                        ea < 1e-7 + 1e-7 * (8.0 * x).abs(),
                        "ζ={} ({x},{y}): Δg_adv off by {ea:e}",
                        sh.zeta
                    );
                    assert!(
                        ei < 1e-7 + 1e-7 * 8.0,
                        "ζ={} ({x},{y}): Δg_ind off by {ei:e}",
                        sh.zeta
                    );
                }
            }
            eprintln!(
                "ζ={}: max |Δg_adv + 8x| = {:.2e}, max |Δg_ind + 8| = {:.2e}",
                sh.zeta, worst.0, worst.1
            );
            // Zero on the contact line, also between collocation points.
            // The series converges algebraically (curvature jump at ±π/2): the
            // residual is bounded relative to the particular parts it cancels
            // (measured with N = 24: 3.6e-4 of max 2(1 − ρ̄²) for g_ind, less for g_adv).
            let mut edge = (0.0f64, 0.0f64);
            let mut part = (0.0f64, 0.0f64);
            for k in 0..=2001 {
                let th = PI * k as f64 / 2001.0;
                let r = sh.radius(th);
                part.0 = part.0.max((r * th.cos() * (1.0 - r * r)).abs());
                part.1 = part.1.max(2.0 * (1.0 - r * r));
                edge.0 = edge
                    .0
                    .max(sh.g_adv(r, th).abs())
                    .max(sh.g_adv(r, -th).abs());
                edge.1 = edge
                    .1
                    .max(sh.g_ind(r, th).abs())
                    .max(sh.g_ind(r, -th).abs());
            }
            eprintln!(
                "ζ={}: max contour |g_adv| = {:.2e}, |g_ind| = {:.2e}",
                sh.zeta, edge.0, edge.1
            );
            assert!(
                edge.0 <= 1e-3 * part.0 && edge.1 <= 1e-3 * part.1,
                "ζ={}: contour values {edge:?}, particular parts {part:?}",
                sh.zeta
            );
            // Inside, g_ind > 0 (a positive source, zero boundary values: maximum principle).
            assert!(sh.g_ind(0.0, 0.0) > 0.0);
        }
    }

    #[test]
    fn series_vanishes_on_contour() {
        let s = ShapeSolver::new(32, 6 * 33, 48);
        for &z in &[0.95, 0.8] {
            let sh = s.solve(z).unwrap();
            // Between collocation points too.
            let mut worst = (0.0f64, 0.0f64);
            for k in 0..=997 {
                let th = PI * k as f64 / 997.0;
                let r = sh.radius(th);
                worst.0 = worst.0.max(sh.g_adv(r, th).abs());
                worst.1 = worst.1.max(sh.g_ind(r, th).abs());
            }
            assert!(worst.0 < 1e-4 && worst.1 < 1e-3, "{z}: {worst:?}");
            assert!(sh.lift_integral > 0.0);
            assert!(sh.dissipation_integral > 0.0 && sh.dissipation_integral.is_finite());
        }
    }
}
