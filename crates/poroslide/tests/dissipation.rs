//! Independent quadrature of the dissipation integral (MODEL.md §7, P27):
//! `I(ζ) = ∬ |r̄² cosθ · g_adv| dr̄ dθ` over the contact, `I = π/12` for a circle.
//!
//! Here: `r̄ = s ρ̄(θ)` (Jacobian `ρ̄`), the full contour `θ ∈ (−π, π]` folded onto
//! `[0, π]` (the integrand is even in θ), composite Gauss–Legendre in θ on 2 × 64
//! panels split at `θ = π/2` (where `cos θ` and the curvature of the contact line have
//! kinks), and in `s` Gauss–Legendre on the pieces between the sign changes of `g_adv`
//! along the ray (found by sampling and bisection), so `|·|` has no kink inside a piece.
//! Gauss–Legendre nodes are computed here (Newton on the Legendre recurrence); only
//! `ContactShape::g_adv`, `radius` and `dissipation_integral` come from the library.

use std::f64::consts::{FRAC_PI_2, PI};

use poroslide::{numerical::NumericalModel, series::ContactShape, NumericalConfig};

/// Gauss–Legendre nodes and weights on [−1, 1].
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// `∫_0^1 |s² ρ² cosθ g_adv(sρ, θ)| ρ ds` along the ray at θ.
fn ray(sh: &ContactShape, th: f64, rule: &[(f64, f64)]) -> f64 {
    let rho = sh.radius(th);
    let c = th.cos();
    let g = |s: f64| sh.g_adv(s * rho, th);
    // Sign changes of g on (0, 1): 400 samples, bisection to 1e-15.
    let samples = 400;
    let mut cuts = vec![0.0];
    let mut s_lo = 1e-9;
    let mut g_lo = g(s_lo);
    for k in 1..=samples {
        let s_hi = k as f64 / samples as f64;
        let g_hi = g(s_hi);
        if g_lo * g_hi < 0.0 {
            let (mut a, mut b, mut ga) = (s_lo, s_hi, g_lo);
            while b - a > 1e-15 {
                let m = 0.5 * (a + b);
                let gm = g(m);
                if gm * ga > 0.0 {
                    a = m;
                    ga = gm;
                } else {
                    b = m;
                }
            }
            cuts.push(0.5 * (a + b));
        }
        s_lo = s_hi;
        g_lo = g_hi;
    }
    cuts.push(1.0);
    let mut total = 0.0;
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (h, mid) = (0.5 * (b - a), 0.5 * (a + b));
        let piece: f64 = rule
            .iter()
            .map(|&(x, wt)| {
                let s = mid + h * x;
                wt * s * s * g(s)
            })
            .sum();
        total += (h * piece).abs();
    }
    total * rho * rho * rho * c.abs()
}

fn dissipation(sh: &ContactShape) -> f64 {
    let s_rule = gauss_legendre(20);
    let t_rule = gauss_legendre(16);
    let panels = 64;
    let mut total = 0.0;
    for (lo, hi) in [(0.0, FRAC_PI_2), (FRAC_PI_2, PI)] {
        let width = (hi - lo) / panels as f64;
        for p in 0..panels {
            let a = lo + width * p as f64;
            let (h, mid) = (0.5 * width, a + 0.5 * width);
            for &(x, w) in &t_rule {
                total += h * w * ray(sh, mid + h * x, &s_rule);
            }
        }
    }
    2.0 * total
}

#[test]
fn gauss_legendre_is_exact_for_polynomials() {
    let rule = gauss_legendre(20);
    let w: f64 = rule.iter().map(|p| p.1).sum();
    assert!((w - 2.0).abs() < 1e-14);
    let m38: f64 = rule.iter().map(|&(x, w)| w * x.powi(38)).sum();
    assert!((m38 - 2.0 / 39.0).abs() < 1e-14, "{m38}");
}

#[test]
fn dissipation_integral_matches_an_independent_quadrature() {
    let m = NumericalModel::new(NumericalConfig::default()).unwrap();
    for zeta in [1.0, 0.95, 0.8, 0.6, 0.4] {
        let sh = m.shape(zeta).unwrap();
        let ours = dissipation(&sh);
        let lib = sh.dissipation_integral;
        let rel = (ours - lib).abs() / lib;
        eprintln!("ζ={zeta}: independent {ours:.12}, library {lib:.12}, rel diff {rel:.2e}");
        if zeta == 1.0 {
            assert!((ours - PI / 12.0).abs() < 1e-13, "circle: {ours} vs π/12");
        }
        assert!(
            (ours - lib).abs() <= 1e-12 + 1e-6 * lib,
            "ζ={zeta}: I independent {ours} vs library {lib} (rel {rel:e})"
        );
        // The interpolated table's I is the same quantity.
        let tab = m.shape_interpolated(zeta).unwrap().dissipation_integral;
        assert!(
            (ours - tab).abs() <= 1e-12 + 1e-6 * lib,
            "ζ={zeta}: I independent {ours} vs table {tab}"
        );
    }
}
