//! The edge criterion of MODEL.md §7 item 3 on the SI shape: the admissibility
//! margin `M(ζ)`, the minimum of the rescaled band stress of [`band_margin`] (the
//! free line's margin too) along rays of the contour (whole contour or axis), its
//! local and verified minima.

use super::*;
use crate::numerics::{poly, poly_and_slope, poly_and_slope_interleaved, poly_interleaved};
use crate::physics::edge::band_margin;
use std::f64::consts::FRAC_PI_2;

impl NumericalModel {
    // ---------------------------- margin ---------------------------------

    /// The ray's margin: the minimum over the band `0 ≤ d ≤ min(w̄/ā, ρ̄)` of the
    /// rescaled stress `μ(d)` of [`band_margin`] (MODEL.md §7 item 3), to the
    /// tolerance of a Brent search along the band where its minimum is interior.
    /// `coef`: the ray-independent coefficients `A α_n + B β_n` of
    /// [`Self::ray_coefficients`]; `sample`: the index `j` when `theta` is the sample
    /// angle `samples[j]`, whose `cos nθ` and `sin θ` are tabulated; `buf`: scratch of
    /// length ≥ 2 max(N + 1, 4).
    pub(super) fn ray_min(
        &self,
        d: &ShapeData,
        coef: &[f64],
        theta: f64,
        sample: Option<usize>,
        mp: MarginParams,
        buf: &mut [f64],
    ) -> f64 {
        self.ray_min_lanes(d, coef, [theta], [sample], mp, buf)[0]
    }

    /// [`Self::ray_min`] of `L` rays at once (`buf`: scratch of length
    /// ≥ `(L + 1) max(N + 1, 4)`). Each ray takes the operations it takes alone, in the same
    /// order (the same bits); what the lanes share is the loops: a ray's deflation and
    /// Horner sums are chains of dependent steps, and `L` independent rays interleaved
    /// run in about the time of one.
    pub(super) fn ray_min_lanes<const L: usize>(
        &self,
        d: &ShapeData,
        coef: &[f64],
        theta: [f64; L],
        sample: [Option<usize>; L],
        mp: MarginParams,
        buf: &mut [f64],
    ) -> [f64; L] {
        let n1 = self.config.harmonics + 1;
        let width = n1.max(4);
        let (mut cos_t, mut rho) = ([0.0; L], [0.0; L]);
        for l in 0..L {
            (cos_t[l], rho[l]) = match sample[l] {
                Some(j) => {
                    let c = self.sample_cos[j * n1 + 1];
                    (c, contact_radius_at(d.zeta, c, || self.sample_sin[j]))
                }
                None => {
                    let c = theta[l].cos();
                    (c, contact_radius_at(d.zeta, c, || theta[l].sin()))
                }
            };
        }
        // The rays' polynomials interleaved, q[n L + l] the coefficient n of ray l;
        // after them, one ray's quotient laid out alone for a search along its band.
        let (lanes, single) = buf[..(L + 1) * width].split_at_mut(L * width);
        for n in n1..width {
            lanes[n * L..(n + 1) * L].fill(0.0);
        }
        // `cos nθ` tabulated at the sample angles, by its recurrence elsewhere (the
        // rays' recurrences side by side: each is a chain of dependent steps).
        for l in 0..L {
            if let Some(j) = sample[l] {
                let cs = &self.sample_cos[j * n1..(j + 1) * n1];
                for n in 0..n1 {
                    lanes[n * L + l] = coef[n] * cs[n];
                }
            }
        }
        let (mut cp, mut cc) = (cos_t, [1.0; L]);
        for n in 0..n1 {
            for l in 0..L {
                if sample[l].is_none() {
                    lanes[n * L + l] = coef[n] * cc[l];
                    let nx = 2.0 * cos_t[l] * cc[l] - cp[l];
                    cp[l] = cc[l];
                    cc[l] = nx;
                }
            }
        }
        for l in 0..L {
            lanes[l] += 2.0 * mp.b + 1.0;
            lanes[L + l] += mp.a * cos_t[l];
            lanes[2 * L + l] -= 2.0 * mp.b + 1.0;
            lanes[3 * L + l] -= mp.a * cos_t[l];
        }
        // Deflate in place, q(r) = (r − ρ̄) Q(r) + q(ρ̄): afterwards q[0] = q(ρ̄) and
        // q[1..] holds Q, whose values give μ without cancellation at small depths.
        let mut rows = lanes.rchunks_exact_mut(L);
        let mut carry: [f64; L] = rows
            .next()
            .and_then(|row| <[f64; L]>::try_from(&*row).ok())
            .expect("a row of L");
        for row in rows {
            for l in 0..L {
                let v = row[l] + rho[l] * carry[l];
                row[l] = v;
                carry[l] = v;
            }
        }
        let quotients = &lanes[L..];
        // The contour end (d = 0: Q(ρ̄) = q'(ρ̄)) and the band's inner end, with the
        // slope dμ/dd = (−q'(ρ̄ − d) − μ)/(1 − ρ̄ + d), q'(r) = Q(r) + (r − ρ̄) Q'(r).
        let q_contour = poly_interleaved(quotients, rho);
        let depth: [f64; L] = std::array::from_fn(|l| mp.depth.min(rho[l]));
        let inner_points: [f64; L] = std::array::from_fn(|l| rho[l] - depth[l]);
        let inner = poly_and_slope_interleaved(quotients, inner_points);
        std::array::from_fn(|l| {
            let (rho, depth) = (rho[l], depth[l]);
            let at_contour = band_margin(rho, 0.0, q_contour[l]);
            if depth <= 0.0 {
                return at_contour;
            }
            let (q_in, dq_in) = inner[l];
            let at_end = band_margin(rho, depth, q_in);
            let slope_at_end = (depth * dq_in - q_in - at_end) / (1.0 - rho + depth);
            let mut best = at_end.min(at_contour);
            if slope_at_end > 0.0 {
                let quotient = &mut single[..width - 1];
                for (k, v) in quotient.iter_mut().enumerate() {
                    *v = quotients[k * L + l];
                }
                let quotient = &*quotient;
                if !falls_from_contour(quotient, rho, q_contour[l], at_contour) {
                    return best;
                }
                // Interior minimum: golden/parabolic search on [0, D].
                let mu = |dd: f64| band_margin(rho, dd, poly(quotient, rho - dd));
                let (_, interior) = brent_min(mu, 0.0, depth, 1e-10 * depth, 60);
                best = best.min(interior);
            }
            best
        })
    }

    /// The harmonic coefficients of the ray polynomial that do not depend on the
    /// ray, `A α_n + B β_n` (n = 0…N), written to `coef[..N + 1]`: computed once a
    /// margin evaluation, the same products every ray of it used to form. A steady
    /// state (ā̇ = 0: B = 0) has no g_ind term, and its shape data no β
    /// (`ShapeData::with_beta`); `A α_n + 0 β_n` is `A α_n` to the bit, the table's
    /// α_n being sums from +0, never −0.
    pub(super) fn ray_coefficients(&self, d: &ShapeData, mp: MarginParams, coef: &mut [f64]) {
        let n1 = self.config.harmonics + 1;
        let (a, b) = (mp.a, mp.b);
        if b == 0.0 {
            for n in 0..n1 {
                coef[n] = a * d.alpha[n];
            }
        } else {
            for n in 0..n1 {
                coef[n] = a * d.alpha[n] + b * d.beta[n];
            }
        }
    }

    /// Scratch for [`Self::margin`]: the ray coefficients, then the ray polynomials
    /// of four rays and one ray's quotient.
    pub(super) fn margin_scratch(&self) -> Vec<f64> {
        let n1 = self.config.harmonics + 1;
        vec![0.0; n1 + 5 * n1.max(4)]
    }

    /// `M(ζ)`: the band minimum over the scope (MODEL.md §7 item 3). With a
    /// `hint` angle only its neighbourhood is refined; without, every local
    /// minimum of the margin at the sample angles is; returns `(M, θ*)`.
    pub(super) fn margin(
        &self,
        d: &ShapeData,
        mp: MarginParams,
        hint: Option<f64>,
        buf: &mut [f64],
    ) -> (f64, f64) {
        let (coef, buf) = buf.split_at_mut(self.config.harmonics + 1);
        self.ray_coefficients(d, mp, coef);
        let coef = &*coef;
        let ns = self.samples.len();
        let h = PI / (2 * self.config.contour_samples) as f64;
        match (self.config.edge.scope, hint) {
            (EdgeScope::Axis, _) => {
                let [m0, m1] = self.ray_min_lanes(d, coef, [0.0, PI], [Some(0), Some(1)], mp, buf);
                if m1 <= m0 {
                    (m1, PI)
                } else {
                    (m0, 0.0)
                }
            }
            (EdgeScope::Contour, Some(th)) => {
                let (t, v) = self.local_min(d, coef, mp, th, (th - h, th + h), buf);
                (v, t)
            }
            (EdgeScope::Contour, None) => {
                // The sample rays four at a time (the same values as one at a time).
                let mut values = vec![0.0; ns];
                let mut quads = values.chunks_exact_mut(4);
                for (k, v) in (&mut quads).enumerate() {
                    let j: [usize; 4] = std::array::from_fn(|l| 4 * k + l);
                    v.copy_from_slice(&self.ray_min_lanes(
                        d,
                        coef,
                        j.map(|j| self.samples[j]),
                        j.map(Some),
                        mp,
                        buf,
                    ));
                }
                let rest = ns - quads.into_remainder().len();
                for j in rest..ns {
                    values[j] = self.ray_min(d, coef, self.samples[j], Some(j), mp, buf);
                }
                let mut best = (f64::INFINITY, 0.0);
                for (j, &v) in values.iter().enumerate() {
                    if v < best.0 {
                        best = (v, self.samples[j]);
                    }
                }
                // Every local minimum of the sampled margin is bracketed by its
                // neighbours and refined, not only the lowest: a dip whose samples are
                // not the lowest can still be the deepest. The ray margin is smooth
                // on each side of the junction π/2 (where the line's curvature jumps)
                // and has a kink there, so no bracket crosses it; a minimum at the
                // junction itself is refined on each side. The contour's ends θ = 0
                // and π are mirror lines of the margin: their brackets reach across.
                for j in 0..ns {
                    let th = self.samples[j];
                    let left = if j > 0 { values[j - 1] } else { values[1] };
                    let right = if j + 1 < ns {
                        values[j + 1]
                    } else {
                        values[ns - 2]
                    };
                    if !(values[j] <= left && values[j] <= right) {
                        continue;
                    }
                    let lo = if j > 0 { self.samples[j - 1] } else { -h };
                    let hi = if j + 1 < ns {
                        self.samples[j + 1]
                    } else {
                        PI + h
                    };
                    let brackets: [Option<(f64, f64)>; 2] = if th == FRAC_PI_2 {
                        [Some((lo, th)), Some((th, hi))]
                    } else {
                        [Some((lo, hi)), None]
                    };
                    for (lo, hi) in brackets.into_iter().flatten() {
                        let (t, v) = if th == FRAC_PI_2 {
                            let mut f = |t: f64| self.ray_min(d, coef, t, None, mp, buf);
                            brent_min(&mut f, lo, hi, 1e-6, 40)
                        } else {
                            self.local_min(d, coef, mp, th, (lo, hi), buf)
                        };
                        if v < best.0 {
                            best = (v, t);
                        }
                    }
                }
                best
            }
        }
    }

    /// Local minimum of the ray minimum `F(θ)` near `th0` within the bracket
    /// `(lo, hi)` around it.
    ///
    /// Parabolic (three-point Newton) steps with a fixed small spacing, which
    /// converge in one or two steps when `th0` is a good guess (the binding
    /// angle moves continuously with ζ); falls back to Brent on the bracket
    /// when the local model is not convex or the step leaves the bracket.
    /// Returns `(θ*, F(θ*))`, the best point evaluated.
    pub(super) fn local_min(
        &self,
        d: &ShapeData,
        coef: &[f64],
        mp: MarginParams,
        th0: f64,
        (lo, hi): (f64, f64),
        buf: &mut [f64],
    ) -> (f64, f64) {
        let eps = (2e-4f64).min(0.25 * (th0 - lo).min(hi - th0));
        let mut c = th0;
        // The start and its first two neighbours are known at once: one call of
        // three rays (the same values as three calls).
        let (mut fc, mut first_pair) = if eps > 0.0 {
            let [fc, fm, fp] =
                self.ray_min_lanes(d, coef, [c, c - eps, c + eps], [None; 3], mp, buf);
            (fc, Some([fm, fp]))
        } else {
            (self.ray_min(d, coef, c, None, mp, buf), None)
        };
        let mut best = (c, fc);
        let upd = |best: &mut (f64, f64), t: f64, v: f64| {
            if v < best.1 {
                *best = (t, v);
            }
        };
        let mut converged = false;
        if eps > 0.0 {
            for _ in 0..8 {
                let [fm, fp] = first_pair.take().unwrap_or_else(|| {
                    self.ray_min_lanes(d, coef, [c - eps, c + eps], [None, None], mp, buf)
                });
                upd(&mut best, c - eps, fm);
                upd(&mut best, c + eps, fp);
                let c2 = fp + fm - 2.0 * fc;
                if !(c2 > 0.0 && c2.is_finite()) {
                    break;
                }
                let step = 0.5 * eps * (fm - fp) / c2;
                if !step.is_finite() || !(lo..=hi).contains(&(c + step)) {
                    break;
                }
                let t = c + step;
                let ft = self.ray_min(d, coef, t, None, mp, buf);
                upd(&mut best, t, ft);
                if step.abs() <= eps {
                    converged = true;
                    break;
                }
                c = t;
                fc = ft;
            }
        }
        if !converged {
            let f = |t: f64| self.ray_min(d, coef, t, None, mp, buf);
            let (t, v) = brent_min(f, lo, hi, 1e-6, 40);
            upd(&mut best, t, v);
        }
        best
    }
}

/// Whether the band margin `μ(d)` of a ray (MODEL.md §7 item 3) falls as it leaves
/// the contour, `dμ/dd < 0` at `d = 0`: with `μ` rising at the band's inner end too,
/// only such a ray has its minimum inside the band. Where `μ` rises at both ends the
/// contour's value is the band's minimum, the one a Brent search along the band
/// converges on (a search that costs 43 evaluations of the ray polynomial). With `Q`
/// the quotient of [`band_margin`] and `ε = 1 − ρ̄`, the slope is
/// `(−Q(ρ̄) − μ(0))/ε` (`q_contour = Q(ρ̄)`, `at_contour = μ(0)`); on the footprint's
/// edge (`ε = 0`, where `μ(d) = −Q(ρ̄ − d)`) it is `Q'(ρ̄)`.
fn falls_from_contour(quotient: &[f64], rho: f64, q_contour: f64, at_contour: f64) -> bool {
    let eps = 1.0 - rho;
    let slope = if eps > 0.0 {
        (-q_contour - at_contour) / eps
    } else {
        poly_and_slope(quotient, rho).1
    };
    // (a NaN slope keeps the search)
    slope < 0.0 || slope.is_nan()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The slope's sign against a finite difference of the band margin itself, on
    /// quotients `Q(r) = c0 + c1 r + c2 r²`, inside the footprint and on its edge.
    #[test]
    fn the_contour_slope_is_the_band_margins() {
        let mut verdicts = [0; 2];
        for rho in [1.0, 0.999, 0.97, 0.8] {
            for quotient in [
                [0.5, -3.0, 1.0],
                [-2.0, 0.3, 0.0],
                [-2.2, 0.3, 0.1],
                [4.0, 1.0, -2.0],
                [-3.5, 0.2, 0.0],
                [-4.0, 1.0, -0.5],
            ] {
                let mu = |d: f64| band_margin(rho, d, poly(&quotient, rho - d));
                let h = 1e-7;
                let slope = (mu(2.0 * h) - mu(h)) / h;
                let q_contour = poly(&quotient, rho);
                let falls = falls_from_contour(&quotient, rho, q_contour, mu(0.0));
                assert_eq!(falls, slope < 0.0, "ρ̄ = {rho}, Q = {quotient:?}: {slope}");
                verdicts[usize::from(falls)] += 1;
            }
        }
        assert!(verdicts.iter().all(|&n| n > 0), "{verdicts:?}");
    }
}
