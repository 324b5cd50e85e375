//! The edge margin along one ray of the contact: the rescaled band stress
//! `μ = σ̄/(ā²(1 − r̄))` of [`band_margin`] (the one margin of the SI shape and the
//! free line, MODEL.md §7 item 3, §10) minimized over the band's depths, one ray or
//! four at a time, its gradient in the line's nodes, and the band sampling.

use super::*;
use crate::physics::edge::band_margin;

/// The edge margin along the ray at angle `theta` of a line through `rho`: the
/// minimum over the band `0 ≤ d ≤ D` of the rescaled stress
/// `μ = σ̄ / (ā² (1 − r̄))`, `r̄ = ρ̄ − d` ([`band_margin`]: not degenerate at
/// `ρ̄ = 1`, same sign as `σ̄`). The contour value of `σ̄/ā²` is its exact value
/// `1 − ρ̄²` (the least-squares residual there is discarded), so on the footprint `μ`
/// is the inward stress gradient at the edge. `samples ≥ 2` band points, then a parabolic
/// refinement of an interior minimum when `refine`.
pub(crate) fn ray_margin(
    rc: &RayCoefficients,
    theta: f64,
    rho: f64,
    samples: usize,
    refine: bool,
    buf: &mut Vec<f64>,
) -> f64 {
    ray_margin_arg(rc, theta, rho, samples, refine, buf).0
}

/// The coefficients of `Q` with `q(r) = (r − ρ) Q(r) + q(ρ)` along the ray at `theta`
/// into `buf[..n1]` (returns `n1`): what [`ray_margin`] evaluates at the band depths.
pub(crate) fn ray_quotient(
    rc: &RayCoefficients,
    theta: f64,
    rho: f64,
    buf: &mut Vec<f64>,
) -> usize {
    let p = rc.p;
    let n1 = rc.gamma.len().max(4);
    // Layout: q's coefficients in buf[n1..2n1 + 2] (two zeros of padding), then Q's
    // into buf[..n1]. Every loop below carries its dependency over two indices (two
    // independent chains), half the latency of the one-step recurrences.
    buf.clear();
    buf.resize(2 * n1 + 2, 0.0);
    let (out, c) = buf.split_at_mut(n1);
    let co = theta.cos();
    // cos nθ from cos((n + 2)θ) = 2 cos 2θ cos nθ − cos((n − 2)θ), even and odd n apart.
    let mut chebyshev = CosMultiples::new(co);
    for (pair, g) in c.chunks_mut(2).zip(rc.gamma.chunks(2)) {
        let (even, odd) = chebyshev.next_pair();
        pair[0] = g[0] * even;
        if let (Some(cn), Some(gn)) = (pair.get_mut(1), g.get(1)) {
            *cn = gn * odd;
        }
    }
    c[0] += 2.0 * p.b + 1.0;
    c[1] += p.a * co;
    c[2] -= 2.0 * p.b + 1.0;
    c[3] -= p.a * co;
    // Deflate q(r) = (r − ρ) Q(r) + q(ρ): Q_i = c_{i+1} + ρ Q_{i+1}, taken two at a
    // time, Q_i = (c_{i+1} + ρ c_{i+2}) + ρ² Q_{i+2} (Q_{n1−1} = Q_{n1} = 0 by the
    // padding).
    let r2 = rho * rho;
    let (mut q_hi, mut q_lo) = (0.0, 0.0); // Q_{i+2}, Q_{i+1}
    for i in (0..n1).rev() {
        let qi = (c[i + 1] + rho * c[i + 2]) + r2 * q_hi;
        out[i] = qi;
        q_hi = q_lo;
        q_lo = qi;
    }
    n1
}

/// `μ` at one band depth `d` (clamped to the band `[0, min(D, ρ)]`) of the ray at
/// `theta`: at the minimizing depth of [`ray_margin_arg`] it is the ray's margin, and
/// its change with the line at that fixed depth is the margin's derivative (envelope
/// theorem) — what the Jacobian columns use.
pub(crate) fn ray_margin_at_depth(
    rc: &RayCoefficients,
    theta: f64,
    rho: f64,
    d: f64,
    buf: &mut Vec<f64>,
) -> f64 {
    let n1 = ray_quotient(rc, theta, rho, buf);
    let p = rc.p;
    let d = d.clamp(0.0, p.depth.min(rho).max(0.0));
    let r = rho - d;
    let q = poly(&buf[..n1], r);
    band_margin(rho, d, q)
}

/// The derivatives of [`ray_margin_at_depth`] (same ray, same fixed depth `d`) with
/// respect to the line's radius there, the stress parameters `A`, `B`, the band
/// depth `D` (when the depth is the band's end) and, through `g`, the coefficients:
/// `∂μ/∂α_n = A g[n]`, `∂μ/∂β_n = B g[n]`. From `μ = (1 − ρ² − q(ρ) + q(ρ − d))/(1 − ρ + d)`
/// (`d Q(ρ − d) = q(ρ) − q(ρ − d)`), with the monomials' quotients
/// `S_n = (ρⁿ − rⁿ)/(ρ − r)` by their recurrence (no cancellation at small `d`).
/// What the analytic Jacobian rows use (envelope theorem: at the minimizing depth the
/// margin's derivative is the fixed-depth one).
#[allow(clippy::too_many_arguments)] // the ray, its line and the depth, all scalars
pub(crate) fn ray_margin_gradient(
    alpha: &[f64],
    beta: &[f64],
    p: Params,
    theta: f64,
    rho: f64,
    d: f64,
    g: &mut Vec<f64>,
) -> RayGradient {
    let n1 = alpha.len().max(4);
    g.clear();
    g.resize(n1, 0.0);
    let co = theta.cos();
    // q's coefficients (as ray_quotient, before the deflation) and cos nθ.
    let mut coef = vec![0.0; n1];
    let mut cosn = vec![0.0; n1];
    let (mut cp, mut cc) = (co, 1.0);
    for n in 0..n1 {
        cosn[n] = cc;
        if n < alpha.len() {
            coef[n] = (p.a * alpha[n] + p.b * beta[n]) * cc;
        }
        let nx = 2.0 * co * cc - cp;
        cp = cc;
        cc = nx;
    }
    coef[0] += 2.0 * p.b + 1.0;
    coef[1] += p.a * co;
    coef[2] -= 2.0 * p.b + 1.0;
    coef[3] -= p.a * co;
    let slope_at = |x: f64| poly_and_slope(&coef, x).1;
    let eps = 1.0 - rho;
    let dmax = p.depth.min(rho).max(0.0);
    let dc = d.clamp(0.0, dmax);
    let at_end = d >= dmax;
    let den = eps + dc;
    let mut grad = RayGradient {
        d_rho: 0.0,
        d_a: 0.0,
        d_b: 0.0,
        d_depth: 0.0,
    };
    // ∂μ/∂c_n (c_n the coefficient of rⁿ in q).
    let mut gc = vec![0.0; n1];
    if den <= 0.0 {
        // On the footprint's edge itself: μ = −Q(ρ) = −q'(ρ).
        let mut pw = 1.0;
        for n in 1..n1 {
            gc[n] = -(n as f64) * pw;
            pw *= rho;
        }
    } else {
        let r = rho - dc;
        let (mut sn, mut rn) = (0.0, 1.0); // S_0 = 0, r⁰
        let mut qv = 0.0;
        for n in 0..n1 {
            gc[n] = -dc * sn / den;
            qv += coef[n] * sn;
            sn = rho * sn + rn;
            rn *= r;
        }
        let mu = band_margin(rho, dc, qv);
        let (s_rho, s_r) = (slope_at(rho), slope_at(r));
        grad.d_rho = (-2.0 * rho - s_rho + s_r + mu) / den;
        let d_dc = (-s_r - mu) / den;
        if at_end {
            if p.depth <= rho {
                grad.d_depth = d_dc;
            } else {
                grad.d_rho += d_dc;
            }
        }
    }
    for n in 0..n1 {
        g[n] = gc[n] * cosn[n];
        if n < alpha.len() {
            grad.d_a += alpha[n] * g[n];
            grad.d_b += beta[n] * g[n];
        }
    }
    grad.d_a += co * (gc[1] - gc[3]);
    grad.d_b += 2.0 * (gc[0] - gc[2]);
    grad
}

/// The derivatives of a ray's margin at a fixed depth ([`ray_margin_gradient`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RayGradient {
    /// `∂μ/∂ρ̄` (the line's radius on the ray).
    pub d_rho: f64,
    /// `∂μ/∂A`, `A = ā Pe0`.
    pub d_a: f64,
    /// `∂μ/∂B`, `B = ā ā̇`.
    pub d_b: f64,
    /// `∂μ/∂D` (the band depth; nonzero only for a minimum at the band's end).
    pub d_depth: f64,
}

/// [`ray_margin`] and the band depth `d` where the minimum is (∞ at the band's end).
pub(crate) fn ray_margin_arg(
    rc: &RayCoefficients,
    theta: f64,
    rho: f64,
    samples: usize,
    refine: bool,
    buf: &mut Vec<f64>,
) -> (f64, f64) {
    let n1 = ray_quotient(rc, theta, rho, buf);
    let need = n1 + 2 * samples.max(2);
    if buf.len() < need {
        buf.resize(need, 0.0);
    }
    let (coef, scratch) = buf.split_at_mut(n1);
    band_minimum(coef, rc.p, rho, samples, refine, scratch)
}

/// [`ray_margin_arg`] for four rays at once: their quotients `Q` side by side (four
/// independent chains in each recurrence), then each ray's band as
/// [`ray_margin_arg`] does it (the same operations: the results are identical).
#[inline(always)]
pub(crate) fn ray_margin_arg_x4(
    rc: &RayCoefficients,
    theta: [f64; 4],
    rho: [f64; 4],
    samples: usize,
    refine: bool,
    buf: &mut Vec<f64>,
) -> [(f64, f64); 4] {
    let p = rc.p;
    let g = &rc.gamma;
    let n1 = g.len().max(4);
    let ns = samples.max(2);
    // Q of lane l in buf[l n1..(l + 1) n1]; c (lane-interleaved, two zero rows of
    // padding) after them; then the band scratch. Only c's rows past the
    // coefficients are zeroed (every other value is written before it is read): the
    // whole buffer's zeroing cost as much as a tenth of a free-line solve.
    let need = 4 * n1 + 4 * (n1 + 2) + 8 * ns;
    if buf.len() < need {
        buf.resize(need, 0.0);
    }
    let (qs, rest) = buf.split_at_mut(4 * n1);
    let (c, scratch) = rest.split_at_mut(4 * (n1 + 2));
    c[4 * g.len()..].fill(0.0);
    let co = theta.map(f64::cos);
    let mut cos = co.map(CosMultiples::new);
    for (k, gp) in g.chunks(2).enumerate() {
        let n = 2 * k;
        for l in 0..4 {
            let (even, odd) = cos[l].next_pair();
            c[4 * n + l] = gp[0] * even;
            if let Some(gn) = gp.get(1) {
                c[4 * (n + 1) + l] = gn * odd;
            }
        }
    }
    for l in 0..4 {
        c[l] += 2.0 * p.b + 1.0;
        c[4 + l] += p.a * co[l];
        c[8 + l] -= 2.0 * p.b + 1.0;
        c[12 + l] -= p.a * co[l];
    }
    let r2 = rho.map(|r| r * r);
    let (mut q_hi, mut q_lo) = ([0.0; 4], [0.0; 4]);
    for i in (0..n1).rev() {
        for l in 0..4 {
            let qi = (c[4 * (i + 1) + l] + rho[l] * c[4 * (i + 2) + l]) + r2[l] * q_hi[l];
            qs[l * n1 + i] = qi;
            q_hi[l] = q_lo[l];
            q_lo[l] = qi;
        }
    }
    let mut out = [(0.0, 0.0); 4];
    let extent = rho.map(|r| band_extent(p, r, samples));
    let ns = extent[0].1;
    if ns % PAIR_POINTS == 0 && extent.iter().all(|e| e.1 == ns) {
        // The bands of two rays at a time, PAIR_POINTS depths each, in one Horner
        // sweep (four rays' ten-point sweeps would not fit in the registers; one
        // ray's five-point one is bound by the chains' latency). The same sums as
        // `horner_many`, so the same values.
        let (xs, qv) = scratch.split_at_mut(4 * ns);
        let qv = &mut qv[..4 * ns];
        for l in 0..4 {
            band_points(rho[l], extent[l].0, &mut xs[l * ns..(l + 1) * ns]);
        }
        for pair in [0, 2] {
            let (c0, c1) = (
                &qs[pair * n1..(pair + 1) * n1],
                &qs[(pair + 1) * n1..(pair + 2) * n1],
            );
            for chunk in (0..ns).step_by(PAIR_POINTS) {
                let at = |l: usize| -> [f64; PAIR_POINTS] {
                    xs[l * ns + chunk..l * ns + chunk + PAIR_POINTS]
                        .try_into()
                        .expect("PAIR_POINTS values")
                };
                let (v0, v1) = horner_pair(c0, c1, &at(pair), &at(pair + 1));
                qv[pair * ns + chunk..pair * ns + chunk + PAIR_POINTS].copy_from_slice(&v0);
                qv[(pair + 1) * ns + chunk..(pair + 1) * ns + chunk + PAIR_POINTS]
                    .copy_from_slice(&v1);
            }
        }
        for l in 0..4 {
            out[l] = band_select(
                &qs[l * n1..(l + 1) * n1],
                rho[l],
                extent[l].0,
                refine,
                &qv[l * ns..(l + 1) * ns],
            );
        }
        return out;
    }
    for l in 0..4 {
        out[l] = band_minimum(
            &qs[l * n1..(l + 1) * n1],
            p,
            rho[l],
            samples,
            refine,
            scratch,
        );
    }
    out
}

/// Band depths per ray of one sweep of [`horner_pair`].
pub(crate) const PAIR_POINTS: usize = 5;

/// [`poly`] of two polynomials of the same length at `PAIR_POINTS` points each, in one
/// sweep over the coefficients (`4 PAIR_POINTS` independent chains, the same
/// operations per point as [`poly`]).
#[inline(always)]
pub(crate) fn horner_pair(
    c0: &[f64],
    c1: &[f64],
    x0: &[f64; PAIR_POINTS],
    x1: &[f64; PAIR_POINTS],
) -> ([f64; PAIR_POINTS], [f64; PAIR_POINTS]) {
    const P: usize = PAIR_POINTS;
    debug_assert_eq!(c0.len(), c1.len());
    let y0 = x0.map(|x| x * x);
    let y1 = x1.map(|x| x * x);
    let (p0, p1) = (c0.chunks_exact(2), c1.chunks_exact(2));
    let (init0, init1) = match (p0.remainder(), p1.remainder()) {
        ([a], [b]) => (*a, *b),
        _ => (0.0, 0.0),
    };
    let (mut e0, mut o0) = ([init0; P], [0.0; P]);
    let (mut e1, mut o1) = ([init1; P], [0.0; P]);
    for (q0, q1) in p0.rev().zip(p1.rev()) {
        for l in 0..P {
            e0[l] = e0[l] * y0[l] + q0[0];
            o0[l] = o0[l] * y0[l] + q0[1];
            e1[l] = e1[l] * y1[l] + q1[0];
            o1[l] = o1[l] * y1[l] + q1[1];
        }
    }
    let mut out = ([0.0; P], [0.0; P]);
    for l in 0..P {
        out.0[l] = e0[l] + x0[l] * o0[l];
        out.1[l] = e1[l] + x1[l] * o1[l];
    }
    out
}

/// [`ray_margin_arg`] at every angle of `thetas` (radii `rhos`), four at a time
/// ([`ray_margin_arg_x4`], identical values).
pub(crate) fn ray_margins(
    rc: &RayCoefficients,
    thetas: &[f64],
    rhos: &[f64],
    samples: usize,
    refine: bool,
    buf: &mut Vec<f64>,
) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(thetas.len());
    let (mut tq, mut rq) = (thetas.chunks_exact(4), rhos.chunks_exact(4));
    for (t, r) in (&mut tq).zip(&mut rq) {
        out.extend(ray_margin_arg_x4(
            rc,
            [t[0], t[1], t[2], t[3]],
            [r[0], r[1], r[2], r[3]],
            samples,
            refine,
            buf,
        ));
    }
    for (&t, &r) in tq.remainder().iter().zip(rq.remainder()) {
        out.push(ray_margin_arg(rc, t, r, samples, refine, buf));
    }
    out
}

/// The band depth `min(D, ρ̄)` of a ray and its number of sample points (one where
/// the band is empty).
pub(crate) fn band_extent(p: Params, rho: f64, samples: usize) -> (f64, usize) {
    let depth = p.depth.min(rho);
    (depth, if depth <= 0.0 { 1 } else { samples.max(2) })
}

/// The band's sample radii `r̄ = ρ̄ − d_i`, `d_i = depth i/(ns − 1)`, into `xs`
/// (`ns = xs.len()`).
pub(crate) fn band_points(rho: f64, depth: f64, xs: &mut [f64]) {
    let ns = xs.len();
    for (i, x) in xs.iter_mut().enumerate() {
        *x = rho - band_depth(depth, ns, i);
    }
}

pub(crate) fn band_depth(depth: f64, ns: usize, i: usize) -> f64 {
    if ns == 1 {
        0.0
    } else {
        depth * i as f64 / (ns - 1) as f64
    }
}

/// The band part of [`ray_margin_arg`] from the ray's quotient `coef` (`scratch`: at
/// least `2 samples` values).
pub(crate) fn band_minimum(
    coef: &[f64],
    p: Params,
    rho: f64,
    samples: usize,
    refine: bool,
    scratch: &mut [f64],
) -> (f64, f64) {
    let (depth, ns) = band_extent(p, rho, samples);
    // The band points and Q there, all evaluated in one Horner sweep (the same sums
    // as one at a time).
    let (xs, rest) = scratch.split_at_mut(ns);
    let qs = &mut rest[..ns];
    band_points(rho, depth, xs);
    horner_many(coef, xs, qs);
    band_select(coef, rho, depth, refine, qs)
}

/// The smallest `μ` over the band from `Q` at its sample points (`qs`, from
/// [`band_points`]), refined where it is interior: the rest of [`band_minimum`].
pub(crate) fn band_select(
    coef: &[f64],
    rho: f64,
    depth: f64,
    refine: bool,
    qs: &[f64],
) -> (f64, f64) {
    let ns = qs.len();
    let eps = 1.0 - rho;
    let d_of = |i: usize| band_depth(depth, ns, i);
    let q_at = |r: f64| poly(coef, r);
    let mu_with = |d: f64, q: f64| band_margin(rho, d, q);
    let mu = |d: f64| {
        if eps + d <= 0.0 {
            mu_with(d, q_at(rho))
        } else {
            mu_with(d, q_at(rho - d))
        }
    };
    if depth <= 0.0 {
        return (mu_with(0.0, qs[0]), 0.0);
    }
    let mut best = (0usize, f64::INFINITY);
    for i in 0..ns {
        let v = mu_with(d_of(i), qs[i]);
        if v < best.1 {
            best = (i, v);
        }
    }
    // A minimum at the band's inner end is reported as ∞ ("at the end", wherever a
    // nearby line's band ends), as the envelope theorem then follows the end.
    let mut arg = if best.0 == ns - 1 {
        f64::INFINITY
    } else {
        d_of(best.0)
    };
    if refine && best.0 > 0 && best.0 < ns - 1 {
        let i = best.0;
        let at = |j: usize| (d_of(j), mu_with(d_of(j), qs[j]));
        let (x, v) = parabolic_min(mu, at(i - 1), at(i), at(i + 1), 1e-9 * depth, 40);
        if v < best.1 {
            best.1 = v;
            arg = x;
        }
    }
    (best.1, arg)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Four rays at a time give the one-at-a-time values bit for bit.
    #[test]
    fn four_rays_at_once_equal_one_at_a_time() {
        let alpha: Vec<f64> = (0..41)
            .map(|n| 0.3 * (-0.7f64).powi(n) / (1.0 + n as f64))
            .collect();
        let beta: Vec<f64> = (0..41).map(|n| -0.2 * 0.6f64.powi(n)).collect();
        let p = Params {
            a: 5.7,
            b: -0.4,
            depth: 0.0125,
        };
        let rc = RayCoefficients::new(&alpha, &beta, p);
        let thetas: Vec<f64> = (0..23).map(|i| 0.137 * i as f64).collect();
        let rhos: Vec<f64> = thetas
            .iter()
            .map(|t| 1.0 - 0.04 * (t / PI).powi(2))
            .collect();
        let mut buf = Vec::new();
        for (samples, refine) in [(5, true), (10, true), (3, false)] {
            let batch = ray_margins(&rc, &thetas, &rhos, samples, refine, &mut buf);
            for ((&t, &r), &b) in thetas.iter().zip(&rhos).zip(&batch) {
                let one = ray_margin_arg(&rc, t, r, samples, refine, &mut buf);
                assert_eq!(one.0.to_bits(), b.0.to_bits(), "θ = {t}");
                assert_eq!(one.1.to_bits(), b.1.to_bits(), "θ = {t}");
            }
        }
    }
}
