//! Polynomials `Σ_k c_k x^k` in power form: Horner sums split into even and odd
//! chains (half the latency of one), their slopes, many points at once, a bracketed
//! root, and the cosine multiples `cos nθ` by their recurrence.

/// `Σ_k coef[k] x^k` as `E(x²) + x O(x²)` (even and odd coefficients): two
/// independent Horner chains, half the latency of one ([`poly_interleaved`] of one
/// polynomial).
#[inline]
pub(crate) fn poly(coef: &[f64], x: f64) -> f64 {
    poly_interleaved(coef, [x])[0]
}

/// [`poly`] and its derivative, `f = E + x O`, `f' = 2x E' + O + 2y O'` (`y = x²`):
/// four chains of half the length instead of one Horner sweep's two dependent ones
/// ([`poly_and_slope_interleaved`] of one polynomial).
#[inline]
pub(crate) fn poly_and_slope(coef: &[f64], x: f64) -> (f64, f64) {
    poly_and_slope_interleaved(coef, [x])[0]
}

/// `out[i] = Σ_k coef[k] x[i]^k`, all points in one sweep over the coefficients (bit
/// for bit the same as [`poly`] per point).
pub(crate) fn horner_many(coef: &[f64], x: &[f64], out: &mut [f64]) {
    const L: usize = 8;
    let out = &mut out[..x.len()];
    // Blocks of L points held in registers through the whole coefficient sweep, each
    // point as `E(x²) + x O(x²)`: 2L independent chains of half the length.
    let mut xc = x.chunks_exact(L);
    let mut oc = out.chunks_exact_mut(L);
    for (xs, os) in (&mut xc).zip(&mut oc) {
        let xs: &[f64; L] = xs.try_into().expect("chunk of L");
        os.copy_from_slice(&horner_block(coef, xs));
    }
    // The rest: a block of four (padded) for three or four points, one at a time for
    // fewer (each point's sum is independent of the others and the same either way).
    let (xr, or) = (xc.remainder(), oc.into_remainder());
    let mut at = 0;
    if xr.len() >= 3 {
        let mut xs = [xr[xr.len() - 1]; 4];
        let k = xr.len().min(4);
        xs[..k].copy_from_slice(&xr[..k]);
        or[..k].copy_from_slice(&horner_block(coef, &xs)[..k]);
        at = k;
    }
    for (o, &x) in or[at..].iter_mut().zip(&xr[at..]) {
        *o = poly(coef, x);
    }
}

/// [`poly`] at `L` points at once.
#[inline(always)]
pub(crate) fn horner_block<const L: usize>(coef: &[f64], xs: &[f64; L]) -> [f64; L] {
    let mut y = [0.0; L];
    for l in 0..L {
        y[l] = xs[l] * xs[l];
    }
    let mut pairs = coef.chunks_exact(2);
    let (mut e, mut o) = match pairs.remainder() {
        [last] => ([*last; L], [0.0; L]),
        _ => ([0.0; L], [0.0; L]),
    };
    for pr in pairs.by_ref().rev() {
        for l in 0..L {
            e[l] = e[l] * y[l] + pr[0];
            o[l] = o[l] * y[l] + pr[1];
        }
    }
    let mut out = [0.0; L];
    for l in 0..L {
        out[l] = e[l] + xs[l] * o[l];
    }
    out
}

/// [`poly`] of `L` polynomials of one length, each at its own point, their
/// coefficients interleaved (`coef[k L + l]`: coefficient `k` of polynomial `l`): the
/// same operations per polynomial as [`poly`] (the same bits), their chains side by
/// side.
#[inline(always)]
pub(crate) fn poly_interleaved<const L: usize>(coef: &[f64], xs: [f64; L]) -> [f64; L] {
    let y = xs.map(|x| x * x);
    let mut pairs = coef.chunks_exact(2 * L);
    // (an odd count leaves the top coefficients, an even one nothing, as E's start)
    let mut e = [0.0; L];
    if let Ok(last) = <&[f64; L]>::try_from(pairs.remainder()) {
        e = *last;
    }
    let mut o = [0.0; L];
    for pr in pairs.by_ref().rev() {
        let (even, odd) = pr.split_at(L);
        for l in 0..L {
            e[l] = e[l] * y[l] + even[l];
            o[l] = o[l] * y[l] + odd[l];
        }
    }
    std::array::from_fn(|l| e[l] + xs[l] * o[l])
}

/// [`poly_and_slope`] of `L` polynomials of one length, each at its own point, their
/// coefficients interleaved as in [`poly_interleaved`] (the same bits as one at a
/// time).
#[inline(always)]
pub(crate) fn poly_and_slope_interleaved<const L: usize>(
    coef: &[f64],
    xs: [f64; L],
) -> [(f64, f64); L] {
    let y = xs.map(|x| x * x);
    let mut pairs = coef.chunks_exact(2 * L);
    let mut e = [0.0; L];
    if let Ok(last) = <&[f64; L]>::try_from(pairs.remainder()) {
        e = *last;
    }
    let (mut o, mut de, mut d_o) = ([0.0; L], [0.0; L], [0.0; L]);
    for pr in pairs.by_ref().rev() {
        let (even, odd) = pr.split_at(L);
        for l in 0..L {
            de[l] = de[l] * y[l] + e[l];
            e[l] = e[l] * y[l] + even[l];
            d_o[l] = d_o[l] * y[l] + o[l];
            o[l] = o[l] * y[l] + odd[l];
        }
    }
    std::array::from_fn(|l| {
        (
            e[l] + xs[l] * o[l],
            2.0 * xs[l] * de[l] + o[l] + 2.0 * y[l] * d_o[l],
        )
    })
}

/// The root of the polynomial `coef` in `[a, b]` where it changes sign (`fa`, `fb` of
/// opposite signs): Newton from the secant point, kept in the bracket by bisection,
/// to ~1e-15 (the integral of `|f|` depends on the root only to second order).
pub(crate) fn bracketed_root(coef: &[f64], mut a: f64, mut fa: f64, mut b: f64, fb: f64) -> f64 {
    let mut x = a - fa * (b - a) / (fb - fa);
    if !(x > a && x < b) {
        x = 0.5 * (a + b);
    }
    for _ in 0..60 {
        let (f, df) = poly_and_slope(coef, x);
        if f == 0.0 {
            return x;
        }
        if (f > 0.0) == (fa > 0.0) {
            a = x;
            fa = f;
        } else {
            b = x;
        }
        let mut xn = x - f / df;
        if !(xn > a && xn < b && xn.is_finite()) {
            xn = 0.5 * (a + b);
        }
        // Quadratic convergence: a step below 1e-6 leaves an error of order 1e-12 in
        // the root, which enters ∫|f| at second order (≈ 1e-24).
        if (xn - x).abs() < 1e-6 || b - a < 1e-15 {
            return xn;
        }
        x = xn;
    }
    0.5 * (a + b)
}

/// `cos nθ` for `n = 0, 1, 2, …` in pairs `(cos 2kθ, cos (2k+1)θ)`, from
/// `cos((n + 2)θ) = 2 cos 2θ cos nθ − cos((n − 2)θ)`: the even and the odd multiples
/// are two independent recurrences (half the latency of the one-step Chebyshev
/// recurrence), held in registers.
pub(crate) struct CosMultiples {
    two_c2: f64,
    even: (f64, f64),
    odd: (f64, f64),
}

impl CosMultiples {
    pub(crate) fn new(co: f64) -> Self {
        let two_c2 = 2.0 * (2.0 * co * co - 1.0);
        Self {
            two_c2,
            even: (1.0, 0.5 * two_c2),
            odd: (co, co * (two_c2 - 1.0)),
        }
    }

    #[inline(always)]
    pub(crate) fn next_pair(&mut self) -> (f64, f64) {
        let out = (self.even.0, self.odd.0);
        self.even = (self.even.1, self.two_c2 * self.even.1 - self.even.0);
        self.odd = (self.odd.1, self.two_c2 * self.odd.1 - self.odd.0);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Interleaved polynomials give each polynomial's own sums, bit for bit.
    #[test]
    fn interleaved_polynomials_are_each_polynomials_sums() {
        for n in [1usize, 2, 5, 8, 41] {
            let coefs: Vec<Vec<f64>> = (0..3)
                .map(|l| (0..n).map(|k| ((k * 7 + l * 3) as f64).sin()).collect())
                .collect();
            let interleaved: Vec<f64> = (0..n)
                .flat_map(|k| coefs.iter().map(move |c| c[k]))
                .collect();
            let xs = [0.93, -0.41, 1.07];
            let values = poly_interleaved(&interleaved, xs);
            let with_slopes = poly_and_slope_interleaved(&interleaved, xs);
            for l in 0..3 {
                assert_eq!(values[l].to_bits(), poly(&coefs[l], xs[l]).to_bits());
                let (v, s) = poly_and_slope(&coefs[l], xs[l]);
                assert_eq!(with_slopes[l].0.to_bits(), v.to_bits());
                assert_eq!(with_slopes[l].1.to_bits(), s.to_bits());
            }
        }
    }

    /// The split Horner sums agree with the plain one (value, slope, many points).
    #[test]
    fn split_horner_sums_agree_with_plain_horner() {
        for len in [1usize, 2, 3, 4, 5, 8, 41, 42] {
            let coef: Vec<f64> = (0..len).map(|k| ((k * 7 + 3) % 11) as f64 - 5.0).collect();
            let xs: Vec<f64> = (0..19).map(|i| -1.1 + 0.12 * i as f64).collect();
            let mut many = vec![0.0; xs.len()];
            horner_many(&coef, &xs, &mut many);
            for (&x, &m) in xs.iter().zip(&many) {
                let (mut f, mut df) = (0.0, 0.0);
                for &c in coef.iter().rev() {
                    df = df * x + f;
                    f = f * x + c;
                }
                let scale = coef.iter().map(|c| c.abs()).sum::<f64>() * 1e-13;
                let (p, dp) = poly_and_slope(&coef, x);
                assert!((poly(&coef, x) - f).abs() <= scale, "{len} {x}");
                assert!((m - f).abs() <= scale, "{len} {x}");
                assert!(
                    (p - f).abs() <= scale && (dp - df).abs() <= 50.0 * scale,
                    "{len} {x}"
                );
            }
        }
    }

    /// `(1 + x)^5` expanded: its value and slope, and its root `x = −1` bracketed.
    #[test]
    fn binomial_values_slopes_and_root() {
        let coef = [1.0, 5.0, 10.0, 10.0, 5.0, 1.0];
        for x in [-1.5, -0.3, 0.0, 0.7, 2.0] {
            let (f, df) = poly_and_slope(&coef, x);
            let exact = (1.0f64 + x).powi(5);
            assert!((poly(&coef, x) - exact).abs() <= 1e-13 * (1.0 + exact.abs()));
            assert!((f - exact).abs() <= 1e-13 * (1.0 + exact.abs()));
            assert!((df - 5.0 * (1.0f64 + x).powi(4)).abs() <= 1e-12 * (1.0 + df.abs()));
        }
        // x² − 2 on [1, 2]: √2
        let q = [-2.0, 0.0, 1.0];
        let r = bracketed_root(&q, 1.0, -1.0, 2.0, 2.0);
        assert!((r - std::f64::consts::SQRT_2).abs() < 1e-12, "{r}");
        // a cubic with roots 0.5, 1, 3: the one in [0.8, 2]
        let c = [-1.5, 5.0, -4.5, 1.0];
        let (fa, fb) = (poly(&c, 0.8), poly(&c, 2.0));
        assert!(fa * fb < 0.0);
        assert!((bracketed_root(&c, 0.8, fa, 2.0, fb) - 1.0).abs() < 1e-12);
    }

    /// The recurrence gives `cos nθ` for n = 0…40 in pairs.
    #[test]
    fn cosine_multiples_follow_the_recurrence() {
        for theta in [0.0, 0.3, 1.2, 2.9] {
            let mut m = CosMultiples::new(f64::cos(theta));
            for k in 0..20 {
                let (even, odd) = m.next_pair();
                let n = 2 * k;
                assert!(
                    (even - (n as f64 * theta).cos()).abs() < 1e-12,
                    "θ {theta} n {n}"
                );
                assert!(
                    (odd - ((n + 1) as f64 * theta).cos()).abs() < 1e-12,
                    "θ {theta} n {n}"
                );
            }
        }
    }
}
