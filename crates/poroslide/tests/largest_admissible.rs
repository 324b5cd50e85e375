//! Independent check of the edge criterion (MODEL.md §7 item 3) by a dense stress scan.
//!
//! For each state the model's chosen `ζ` (and `ā̇`) is taken from the public API, the
//! shape from the direct series solve (`NumericalModel::shape`), and the contact stress
//! `σ̄ = p̄ + ā²(1 − r̄²)`, `p̄ = ā³[Pe0·g_adv + ā̇·g_ind]` (MODEL.md §4, P22, P26) is
//! evaluated here, on a dense grid of the edge band: angles `θ ∈ [0, π]` (the contact is
//! symmetric in `y`) and depths `0 < d ≤ w̄/ā` inside the contact line, `r̄ = ρ̄(θ) − d`,
//! refined around the grid minimum. Nothing of the library's margin code is used.
//!
//! The series only satisfies `p̄ = 0` on the contact line to its truncation error, and
//! that error (1e-6…1e-4) is larger than the stress change made by moving ζ by 1e-6.
//! So there are two stresses:
//! - `σ̄` itself, which must be ≥ −1.05 × (the largest pressure the series leaves on the
//!   contour, measured here on 4001 contour points) at the chosen ζ;
//! - `σ̄_c(d, θ) = σ̄(ρ̄ − d, θ) − p̄(ρ̄, θ)`, the stress with the contour value of the
//!   truncated pressure removed (the boundary condition enforced pointwise), which must be
//!   ≥ −1e-8 at the chosen ζ and below −1e-14 (rounding) somewhere at ζ + 1e-6 (the
//!   chosen ζ is the largest admissible one).

use std::f64::consts::{FRAC_PI_2, PI};

use poroslide::{numerical::NumericalModel, series::ContactShape, NumericalConfig};

/// Rounding level of `σ̄_c` (differences of O(1) series sums): a violation must exceed it.
const ROUNDING: f64 = 1e-14;
/// Angles on `[0, π]` of the grid (≥ 720).
const ANGLES: usize = 1441;
/// Depths `d = D k / DEPTHS`, `k = 1..=DEPTHS`, plus a few very shallow ones.
const DEPTHS: usize = 40;

struct Stress<'a> {
    sh: &'a ContactShape,
    abar: f64,
    abar_dot: f64,
    pe0: f64,
}

impl Stress<'_> {
    fn pressure(&self, r: f64, th: f64) -> f64 {
        self.abar.powi(3) * (self.pe0 * self.sh.g_adv(r, th) + self.abar_dot * self.sh.g_ind(r, th))
    }
    /// `σ̄` at depth `d` inside the contact line at angle `θ`.
    fn raw(&self, d: f64, th: f64) -> f64 {
        let r = self.sh.radius(th) - d;
        self.pressure(r, th) + self.abar * self.abar * (1.0 - r * r)
    }
    /// `σ̄` with the contour value of the truncated pressure removed.
    fn corrected(&self, d: f64, th: f64) -> f64 {
        self.raw(d, th) - self.pressure(self.sh.radius(th), th)
    }
}

/// Minimum of `f(d, θ)/d` (the stress per depth, to locate the binding point; only its
/// sign is asserted) over the dense grid — `ANGLES` angles × (`DEPTHS` uniform depths and
/// the geometric depths `D·10⁻ᵏ`, `k = 1..8`, since a contact can bind at the very edge,
/// where σ̄ ≈ ā² d · slope) — then over a 201 × 201 refinement around the grid minimum
/// (uniform in `θ`, in `d` uniform or, for a shallow minimum, geometric).
/// Returns `(min f/d, min f, d*, θ*)`.
fn band_min(f: &dyn Fn(f64, f64) -> f64, depth: f64) -> (f64, f64, f64, f64) {
    let mut depths: Vec<f64> = (1..=DEPTHS)
        .map(|k| depth * k as f64 / DEPTHS as f64)
        .collect();
    depths.extend((1..=8).map(|k| depth * 10f64.powi(-k)));
    let mut best = (f64::INFINITY, f64::INFINITY, 0.0, 0.0);
    let visit = |d: f64, th: f64, best: &mut (f64, f64, f64, f64)| {
        let v = f(d, th);
        if v / d < best.0 {
            best.0 = v / d;
            best.2 = d;
            best.3 = th;
        }
        best.1 = best.1.min(v);
    };
    let h = PI / (ANGLES - 1) as f64;
    for j in 0..ANGLES {
        let th = h * j as f64;
        for &d in &depths {
            visit(d, th, &mut best);
        }
    }
    let (d0, t0) = (best.2, best.3);
    let dd = depth / DEPTHS as f64;
    for j in 0..=200 {
        let th = (t0 - h + 2.0 * h * j as f64 / 200.0).clamp(0.0, PI);
        for k in 0..=200 {
            let d = if d0 >= dd {
                (d0 - dd + 2.0 * dd * k as f64 / 200.0).clamp(dd * 1e-3, depth)
            } else {
                (d0 * 10f64.powf(-1.0 + 2.0 * k as f64 / 200.0)).clamp(depth * 1e-8, depth)
            };
            visit(d, th, &mut best);
        }
    }
    best
}

/// The largest pressure the series leaves on the contour (4001 points on [0, π]).
fn contour_pressure(s: &Stress) -> f64 {
    (0..=4000)
        .map(|k| {
            let th = PI * k as f64 / 4000.0;
            s.pressure(s.sh.radius(th), th).abs()
        })
        .fold(0.0, f64::max)
}

/// Steady radius of shape `sh` at `Pe0`: `ā⁴E(ζ) + ā⁵Pe0 L(ζ) = π/2` (MODEL.md §7),
/// `E = (π/4)(1 + ζ(3 − ζ²)/2)`, by bisection on `[0.2, 1.2]`.
fn steady_radius(sh: &ContactShape, pe0: f64) -> f64 {
    let z = sh.zeta;
    let e = 0.25 * PI * (1.0 + 0.5 * z * (3.0 - z * z));
    let f = |a: f64| a.powi(4) * e + a.powi(5) * pe0 * sh.lift_integral - FRAC_PI_2;
    let (mut lo, mut hi) = (0.2, 1.2);
    assert!(f(lo) < 0.0 && f(hi) > 0.0);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if f(m) > 0.0 {
            hi = m;
        } else {
            lo = m;
        }
    }
    0.5 * (lo + hi)
}

/// One state: the chosen `(ζ, ā, ā̇)` and the same at `ζ + 1e-6`.
fn check(
    m: &NumericalModel,
    label: &str,
    pe0: f64,
    chosen: (f64, f64, f64),
    above: (f64, f64, f64),
) {
    let band = m.config().edge.band;
    let (zeta, abar, abar_dot) = chosen;
    assert!(
        zeta < 1.0,
        "{label}: expected a non-circular contact, ζ = {zeta}"
    );
    let sh = m.shape(zeta).unwrap();
    let s = Stress {
        sh: &sh,
        abar,
        abar_dot,
        pe0,
    };
    let depth = band / abar;
    let leak = contour_pressure(&s);
    let raw = band_min(&|d, th| s.raw(d, th), depth);
    let cor = band_min(&|d, th| s.corrected(d, th), depth);

    let (z1, a1, ad1) = above;
    let sh1 = m.shape(z1).unwrap();
    let s1 = Stress {
        sh: &sh1,
        abar: a1,
        abar_dot: ad1,
        pe0,
    };
    let cor1 = band_min(&|d, th| s1.corrected(d, th), band / a1);
    eprintln!(
        "{label}: ζ={zeta:.9} ā={abar:.6} ā̇={abar_dot:.3e} | contour |p̄| ≤ {leak:.1e} | \
         min σ̄ = {:.2e} | min σ̄_c = {:.2e} (σ̄_c/d = {:.2e} at d={:.2e}, θ={:.4}) | \
         ζ+1e-6: min σ̄_c = {:.2e} (σ̄_c/d = {:.2e} at d={:.2e}, θ={:.4})",
        raw.1, cor.1, cor.0, cor.2, cor.3, cor1.1, cor1.0, cor1.2, cor1.3
    );
    assert!(
        raw.1 >= -(1.05 * leak + 1e-9),
        "{label}: σ̄ = {:e} < −{leak:e} in the band at the chosen ζ = {zeta}",
        raw.1
    );
    assert!(
        cor.1 >= -1e-8,
        "{label}: σ̄_c = {:e} in the band at the chosen ζ = {zeta} (θ = {}, d = {})",
        cor.1,
        cor.3,
        cor.2
    );
    assert!(
        cor1.1 < -ROUNDING,
        "{label}: ζ + 1e-6 = {z1} is admissible too (min σ̄_c = {:e}): ζ is not the largest",
        cor1.1
    );
}

fn model() -> NumericalModel {
    NumericalModel::new(NumericalConfig::default()).unwrap()
}

#[test]
fn steady_states_are_the_largest_admissible() {
    let m = model();
    for pe0 in [3.0, 6.0, 10.0] {
        let s = m.steady(pe0).unwrap();
        let z1 = s.zeta + 1e-6;
        let a1 = steady_radius(&m.shape(z1).unwrap(), pe0);
        // Our own steady radius agrees with the library's at the chosen ζ.
        let a0 = steady_radius(&m.shape(s.zeta).unwrap(), pe0);
        assert!(
            (a0 - s.abar).abs() < 1e-9,
            "Pe0={pe0}: ā_s {a0} vs {}",
            s.abar
        );
        check(
            &m,
            &format!("steady Pe0={pe0}"),
            pe0,
            (s.zeta, s.abar, 0.0),
            (z1, a1, 0.0),
        );
    }
}

#[test]
fn transient_states_are_the_largest_admissible() {
    let m = model();
    for (abar, pe0) in [(0.9, 6.0), (0.95, 6.0), (0.85, 10.0), (0.9, 12.4)] {
        let r = m.rate(abar, pe0).unwrap();
        let z1 = r.zeta + 1e-6;
        let scan = m.rate_margin_scan(abar, pe0, &[r.zeta, z1]).unwrap();
        assert!(
            (scan[0].abar_dot - r.abar_dot).abs() < 1e-9 * (1.0 + r.abar_dot.abs()),
            "({abar}, {pe0}): ā̇ {} vs scan {}",
            r.abar_dot,
            scan[0].abar_dot
        );
        check(
            &m,
            &format!("rate ā={abar} Pe0={pe0}"),
            pe0,
            (r.zeta, abar, r.abar_dot),
            (z1, abar, scan[1].abar_dot),
        );
    }
}
