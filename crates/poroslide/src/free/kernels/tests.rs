//! Tests of the kernels on whole lines of the free-line model: the SI ellipse, the
//! linearized coefficients and integrals, the dissipation integral's resolution.

use super::super::*;
use crate::{numerical::NumericalModel, NumericalConfig};

#[test]
fn kernels_reproduce_the_si_model_on_its_ellipse() {
    let si = NumericalModel::new(NumericalConfig {
        interpolate: false,
        ..NumericalConfig::default()
    })
    .unwrap();
    let kernels = Kernels::new(64, 400, 16);
    for zeta in [0.95, 0.8, 0.6] {
        let ell = SiEllipse {
            zeta,
            panels_per_quarter: 8,
        };
        let mine = kernels.shape(&ell).unwrap();
        let theirs = si.shape(zeta).unwrap();
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-3);
        assert!(rel(mine.area, theirs.area) < 1e-12, "area");
        assert!(
            rel(mine.elastic, theirs.elastic_integral) < 1e-12,
            "elastic"
        );
        assert!(
            rel(mine.lift, theirs.lift_integral) < 2e-4,
            "L {zeta}: {} {}",
            mine.lift,
            theirs.lift_integral
        );
        assert!(
            rel(mine.indentation, theirs.indentation_integral) < 2e-4,
            "K {zeta}"
        );
        let i = kernels.dissipation(&ell, &mine.alpha);
        assert!(
            rel(i, theirs.dissipation_integral) < 2e-3,
            "I {zeta}: {i} {}",
            theirs.dissipation_integral
        );
    }
    // The SI's steady root is where its margin vanishes: so does the rescaled one.
    let si = NumericalModel::new(NumericalConfig::default()).unwrap();
    let st = si.steady(3.0).unwrap();
    let p = Params {
        a: st.abar * 3.0,
        b: 0.0,
        depth: 0.01 / st.abar,
    };
    let mut buf = Vec::new();
    let min_mu = |zeta: f64, buf: &mut Vec<f64>| {
        let ell = SiEllipse {
            zeta,
            panels_per_quarter: 8,
        };
        let sh = kernels.shape(&ell).unwrap();
        (0..=2000)
            .map(|i| {
                let t = PI * i as f64 / 2000.0;
                kernels::ray_margin(
                    &kernels::RayCoefficients::new(&sh.alpha, &sh.beta, p),
                    t,
                    ell.rho(t),
                    40,
                    true,
                    buf,
                )
            })
            .fold(f64::INFINITY, f64::min)
    };
    let at_root = min_mu(st.zeta, &mut buf);
    assert!(at_root.abs() < 5e-3, "{at_root}");
    assert!(min_mu(st.zeta + 0.01, &mut buf) < at_root - 1e-3);
}

/// The largest change of the coefficients from `base` to `exact` and the largest error
/// of their first-order estimate `linear` (max norms over α and β).
fn change_and_error(
    base: (&[f64], &[f64]),
    exact: (&[f64], &[f64]),
    linear: &(Vec<f64>, Vec<f64>),
) -> (f64, f64) {
    let max_diff = |a: (&[f64], &[f64]), b: (&[f64], &[f64])| {
        a.0.iter()
            .zip(b.0)
            .chain(a.1.iter().zip(b.1))
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    (
        max_diff(exact, base),
        max_diff(exact, (&linear.0, &linear.1)),
    )
}

/// The Jacobian's coefficients from a reused factorization agree with a fresh least
/// squares to second order in the change of the line.
#[test]
fn linearized_coefficients_match_a_fresh_solve() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let k = m.config().nodes;
    let td = 1.8;
    let arc: Vec<f64> = (1..=k)
        .map(|j| 1.0 - 0.05 * (j as f64 / k as f64).powi(2))
        .collect();
    let base = ContourLine::new(td, &arc);
    let (_, f) = m.kernels.coefficients_factored(&base).unwrap();
    let f = f.unwrap();
    let t = f.tangent();
    for (j, h) in [(0usize, 1e-6), (k / 2, -1e-6), (k - 1, 1e-5)] {
        let mut a = arc.clone();
        a[j] += h;
        let line = ContourLine::new(td, &a);
        let (fa, fb) = m.kernels.coefficients(&base).unwrap();
        let (ea, eb) = m.kernels.coefficients(&line).unwrap();
        let linear = m.kernels.linearized(&f, &t, &line).unwrap().unwrap();
        let (dmax, err) = change_and_error((&fa, &fb), (&ea, &eb), &linear);
        assert!(
            dmax > 0.0 && err < 1e-3 * dmax,
            "node {j}: error {err:e} of a change {dmax:e}"
        );
        // the integrals to first order too
        let sb = m.kernels.shape(&base).unwrap();
        let se = m.kernels.shape(&line).unwrap();
        let ti = m.kernels.integral_tangent(&base, &sb.alpha, &sb.beta);
        let sl = m
            .kernels
            .integrals_near(&ti, &sb, &line, ea.clone(), eb.clone())
            .unwrap();
        for (what, x0, x1, xl) in [
            ("area", sb.area, se.area, sl.area),
            ("elastic", sb.elastic, se.elastic, sl.elastic),
            ("lift", sb.lift, se.lift, sl.lift),
            (
                "indentation",
                sb.indentation,
                se.indentation,
                sl.indentation,
            ),
        ] {
            assert!(
                // second order: δρ̄² (the elastic integral is stationary at ρ̄ = 1)
                (x1 - xl).abs() <= 1e-3 * (x1 - x0).abs() + 10.0 * h * h,
                "{what}: {x0} → {x1}, first order {xl}"
            );
        }
    }
    // another kink: not linearizable
    let other = ContourLine::new(td + 1e-3, &arc);
    assert!(m.kernels.linearized(&f, &t, &other).unwrap().is_none());
}

/// The detachment angle's Jacobian column reuses the factorization too: with the
/// collocation angles moved with the kink, the coefficients of the moved line agree
/// with a fresh least squares to second order in the move (and the linearization at
/// fixed angles refuses it).
#[test]
fn moved_kink_coefficients_match_a_fresh_solve() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    let k = m.config().nodes;
    let arc: Vec<f64> = (1..=k)
        .map(|j| 1.0 - 0.05 * (j as f64 / k as f64).powi(2))
        .collect();
    for td in [1.2, 1.8, 2.6] {
        let base = ContourLine::new(td, &arc);
        let (_, f) = m.kernels.coefficients_factored(&base).unwrap();
        let f = f.unwrap();
        let (fa, fb) = m.kernels.coefficients(&base).unwrap();
        let mut last_ratio = None;
        for h in [1e-5, 1e-6, -1e-7] {
            let line = ContourLine::new(td + h, &arc);
            assert!(m
                .kernels
                .linearized(&f, &f.tangent(), &line)
                .unwrap()
                .is_none());
            let (ea, eb) = m.kernels.coefficients(&line).unwrap();
            let linear = m.kernels.linearized_moved(&f, &line).unwrap();
            let (dmax, err) = change_and_error((&fa, &fb), (&ea, &eb), &linear);
            // second order: the error relative to the change shrinks with the move
            // as its square (measured: 4e-12–5e-11 of a change 2–5e-7 at 1e-5, 3e-16 of 2e-9 at
            // 1e-7), down to rounding
            let scale = fa.iter().chain(&fb).map(|v| v.abs()).fold(0.0, f64::max);
            assert!(
                dmax > 0.0 && err <= 1e-3 * dmax + 1e-12 * scale,
                "θ_d {td} + {h:e}: error {err:e} of a change {dmax:e}"
            );
            if let Some(r) = last_ratio {
                let ratio = err / dmax;
                assert!(
                    ratio <= r * 0.5 + 1e-12 * scale / dmax,
                    "{ratio:e} after {r:e}"
                );
            }
            last_ratio = Some(err / dmax);
        }
    }
}

/// The dissipation integral on the line's own panels (a break at π/2) is resolved:
/// within 2e-7 relative of a 32-sub-panel, 200-bracket reference, steady and for a
/// rate far from steady (measured 3e-10–9.4e-8; docs/validation.md §6).
#[test]
fn the_dissipation_integral_is_resolved() {
    let m = FreeModel::new(FreeConfig::default()).unwrap();
    for (pe, a) in [(6.0, None), (12.4, Some(1.0)), (20.0, None)] {
        let s = match a {
            None => m.steady(pe).unwrap(),
            Some(a) => m.rate(a, pe).unwrap(),
        };
        let (line, alpha) = (s.line.as_ref().unwrap(), &s.free.as_ref().unwrap().alpha);
        let reference = m.kernels.dissipation_with(line, alpha, 32, 200);
        let default = m.kernels.dissipation(line, alpha);
        assert_eq!(Some(default), s.dissipation_integral);
        assert!(
            (default / reference - 1.0).abs() <= 2e-7,
            "Pe0 {pe}: {default} against {reference}"
        );
    }
}
