//! Roots of a function of one variable on a bracket.

/// A point and the function's value there.
pub(crate) type Point = (f64, f64);

/// Brent's root finder on the bracket `a`, `b` (values of opposite signs, given with
/// them): inverse quadratic interpolation or secant steps, bisection where they would
/// leave the bracket or converge slowly, until the bracket is below
/// `2 ε |b| + tol/2`, `f(b) = 0`, or after `maxit` evaluations. `visit` sees every
/// evaluated point. Returns the final `(b, f(b))` (the best estimate) and the other
/// end of the bracket `(c, f(c))`; an error of `f` ends the search.
pub(crate) fn brent_root<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    (mut a, mut fa): Point,
    (mut b, mut fb): Point,
    tol: f64,
    maxit: usize,
    mut visit: impl FnMut(f64, f64),
) -> Result<(Point, Point), E> {
    let (mut c, mut fc) = (a, fa);
    let mut dstep = b - a;
    let mut e = dstep;
    for _ in 0..maxit {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            dstep = b - a;
            e = dstep;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            break;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            let min1 = 3.0 * xm * q - (tol1 * q).abs();
            let min2 = (e * q).abs();
            if 2.0 * p < min1.min(min2) {
                e = dstep;
                dstep = p / q;
            } else {
                dstep = xm;
                e = dstep;
            }
        } else {
            dstep = xm;
            e = dstep;
        }
        a = b;
        fa = fb;
        b += if dstep.abs() > tol1 {
            dstep
        } else {
            tol1.copysign(xm)
        };
        fb = f(b)?;
        visit(b, fb);
    }
    Ok(((b, fb), (c, fc)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brent finds the roots of textbook functions: `cos` on [0, 2] (π/2), Wallis's
    /// cubic `x³ − 2x − 5` on [2, 3], a root on the bracket's end; errors end it.
    #[test]
    fn brent_finds_textbook_roots() {
        let ok = |x: f64| Ok::<f64, ()>(x);
        let root = |g: fn(f64) -> f64, a: f64, b: f64| {
            brent_root(|x| ok(g(x)), (a, g(a)), (b, g(b)), 1e-14, 100, |_, _| {})
                .unwrap()
                .0
                 .0
        };
        assert!((root(f64::cos, 0.0, 2.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-13);
        let wallis = |x: f64| x * x * x - 2.0 * x - 5.0;
        assert!((root(wallis, 2.0, 3.0) - 2.094_551_481_542_326_5).abs() < 1e-13);
        assert_eq!(root(|x| x - 1.0, 0.0, 1.0), 1.0);
        let mut calls = 0;
        let failing = brent_root(
            |x| if x > 0.5 { Err("stop") } else { Ok(x - 0.7) },
            (0.0, -0.7),
            (1.0, 0.3),
            1e-14,
            100,
            |_, _| calls += 1,
        );
        assert_eq!(failing, Err("stop"));
    }
}
