//! One-dimensional minimization: Brent's method on a bracket, and successive
//! parabolic interpolation from three points in hand.

/// The bookkeeping of Brent's minimizer: a bracket `[a, b]` of the minimum and
/// the three best points `x` (best), `w`, `v` with their values.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Best3 {
    pub a: f64,
    pub b: f64,
    pub x: f64,
    pub fx: f64,
    pub w: f64,
    pub fw: f64,
    pub v: f64,
    pub fv: f64,
}

impl Best3 {
    /// The vertex of the parabola through the three best points as `x + p/q`
    /// (`q ≥ 0`; `q = 0` when they are collinear).
    pub fn parabola(&self) -> (f64, f64) {
        let (x, w, v) = (self.x, self.w, self.v);
        let r = (x - w) * (self.fx - self.fv);
        let q = (x - v) * (self.fx - self.fw);
        let mut p = (x - v) * q - (x - w) * r;
        let q = 2.0 * (q - r);
        if q > 0.0 {
            p = -p;
        }
        (p, q.abs())
    }

    /// Take a new point `u` with value `fu`: shrink the bracket towards the best
    /// point and keep the three best (Brent's rules).
    pub fn update(&mut self, u: f64, fu: f64) {
        if fu <= self.fx {
            if u >= self.x {
                self.a = self.x;
            } else {
                self.b = self.x;
            }
            self.v = self.w;
            self.fv = self.fw;
            self.w = self.x;
            self.fw = self.fx;
            self.x = u;
            self.fx = fu;
        } else {
            if u < self.x {
                self.a = u;
            } else {
                self.b = u;
            }
            if fu <= self.fw || self.w == self.x {
                self.v = self.w;
                self.fv = self.fw;
                self.w = u;
                self.fw = fu;
            } else if fu <= self.fv || self.v == self.x || self.v == self.w {
                self.v = u;
                self.fv = fu;
            }
        }
    }
}

/// Brent minimization of `f` on `[a, b]`; returns `(x*, f(x*))`. Used for the
/// binding angle of the edge margin, in the innermost loop: an allocation-free
/// closure-based minimizer with an iteration cap (`argmin`'s solver framework costs more
/// than the dozen evaluations it saves here). Tested through the margin tests and the
/// independent stress scans.
pub(crate) fn brent_min<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    tol: f64,
    maxit: usize,
) -> (f64, f64) {
    const CG: f64 = 0.381_966_011_250_105;
    let (a, b) = (a.min(b), a.max(b));
    let x = a + CG * (b - a);
    let fx = f(x);
    let mut s = Best3 {
        a,
        b,
        x,
        fx,
        w: x,
        fw: fx,
        v: x,
        fv: fx,
    };
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..maxit {
        let Best3 { a, b, x, .. } = s;
        let xm = 0.5 * (a + b);
        let tol1 = tol + 1e-12 * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let (p, q) = s.parabola();
            let etemp = e;
            if p.abs() < (0.5 * q * etemp).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = CG * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        s.update(u, f(u));
    }
    let Best3 { a, b, x, fx, .. } = s;
    // Also compare the endpoints (minimum may sit on the boundary).
    let fa = f(a);
    let fb = f(b);
    if fa < fx && fa <= fb {
        (a, fa)
    } else if fb < fx {
        (b, fb)
    } else {
        (x, fx)
    }
}

/// The minimum value of `f` bracketed by three points `lo < x < hi` with
/// `f(x) ≤ f(lo), f(hi)` (the sampled minimum and its neighbours): successive
/// parabolic interpolation through the three best points, kept inside the bracket
/// (a bisection of the larger side where the parabola leaves it), until the abscissa
/// moves by less than `tol`. On a smooth minimum it converges superlinearly from the
/// samples already in hand — a few evaluations where a fresh Brent search, which
/// also shrinks the bracket to `tol` from both sides, needs 10–20; the value is then
/// exact to `O(f'' tol²)`.
pub(crate) fn parabolic_min(
    mut f: impl FnMut(f64) -> f64,
    lo: (f64, f64),
    mid: (f64, f64),
    hi: (f64, f64),
    tol: f64,
    maxit: usize,
) -> (f64, f64) {
    let ((w, fw), (v, fv)) = if lo.1 <= hi.1 { (lo, hi) } else { (hi, lo) };
    let mut s = Best3 {
        a: lo.0,
        b: hi.0,
        x: mid.0,
        fx: mid.1,
        w,
        fw,
        v,
        fv,
    };
    for _ in 0..maxit {
        let (p, q) = s.parabola();
        let Best3 { a, b, x, .. } = s;
        let mut u = if q > 0.0 { x + p / q } else { f64::NAN };
        if !(u > a && u < b) {
            // no usable parabola: bisect the larger side
            u = if x - a > b - x {
                0.5 * (a + x)
            } else {
                0.5 * (x + b)
            };
        }
        let converged = (u - x).abs() < tol;
        s.update(u, f(u));
        if converged || s.b - s.a < tol {
            break;
        }
    }
    (s.x, s.fx)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brent finds the minima of textbook functions, inside and on the bracket's ends.
    #[test]
    fn brent_finds_textbook_minima() {
        let (x, f) = brent_min(|x| (x - 2.0).powi(2) + 1.0, 0.0, 5.0, 1e-10, 100);
        assert!((x - 2.0).abs() < 1e-8 && (f - 1.0).abs() < 1e-15, "{x} {f}");
        let (x, _) = brent_min(f64::cos, 2.0, 4.0, 1e-10, 100);
        assert!((x - std::f64::consts::PI).abs() < 1e-8, "{x}");
        // monotone: the minimum on the boundary
        let (x, f) = brent_min(|x| x * x, 1.0, 3.0, 1e-10, 100);
        assert_eq!((x, f), (1.0, 1.0));
    }

    /// Parabolic interpolation from three samples converges on a smooth minimum.
    #[test]
    fn parabolic_interpolation_finds_a_smooth_minimum() {
        let f = |x: f64| (x - 0.3).powi(2) * (1.0 + x * x) - 2.0;
        let at = |x: f64| (x, f(x));
        let (x, v) = parabolic_min(f, at(0.0), at(0.25), at(1.0), 1e-10, 40);
        assert!((x - 0.3).abs() < 1e-6 && (v + 2.0).abs() < 1e-12, "{x} {v}");
    }
}
