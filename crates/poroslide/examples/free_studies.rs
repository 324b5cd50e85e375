//! The studies of the free contact line (docs/validation.md §6) and of the SI model's
//! resolution (§2), one subcommand each:
//! `cargo run --release -p poroslide --example free_studies -- <STUDY> [OPTIONS]`
//! (`--help` lists them). Each prints what it measures; nothing here asserts — the
//! claims they support are tests of the library.

use std::f64::consts::PI;
use std::time::Instant;

use clap::{Args, Parser, Subcommand};
use poroslide::{
    dynamics::transient::evolve, dynamics::transient::IntegratorConfig,
    dynamics::transient::TransientMethod, free::FreeModel, free::FreeSolution, model::ContactState,
    numerical::NumericalModel, physics::approximate::approximate_radius_ratio, FreeConfig,
    NumericalConfig,
};

#[derive(Parser)]
#[command(about = "Studies of the free contact line (docs/validation.md §6)")]
struct Cli {
    #[command(subcommand)]
    study: Study,
}

#[derive(Subcommand)]
enum Study {
    /// Steady states and the rate at ā = 1, Pe0 = 12.4 over the line's resolution (K, N).
    ConvergenceTable,
    /// Transients: ā = 1 → ā_s at Pe0 = 12.4, a(t) at Pe0 = 6.196 and the fitted P34
    /// time, the local relaxation times, warm solve timings.
    TransientTable,
    /// A warm steady chain over a Pe0 range, then cold steady states.
    SweepRange(SweepRange),
    /// A Chebyshev interpolant of ā̇(ā) on [ā_s, 1]: the error against its degree.
    ChebyshevRate {
        /// Péclet number Pe0.
        #[arg(long, default_value_t = 12.4)]
        pe0: f64,
    },
    /// The rate at one ā from a hint below, one above, and cold (Pe0 = 12.4).
    RatePathDependence,
    /// A transient from ā = 1 at Pe0 = 12.4 against the integrator's tolerance.
    TransientTolerances,
    /// The relaxation quadrature against Runge–Kutta at rtol 1e-10.
    TransientMethods,
    /// The states not answered by the pinned-offset iteration (steady chain Pe0 1…25,
    /// rate chains 1.3 → 0.3 ā_s at Pe0 = 3, 12.4, 25).
    PinnedCoverage,
    /// Transients from below the steady radius (a slide after a short hold).
    TransientsFromBelow(FromBelow),
    /// Transients over a grid of Pe0 and starts, to t̄ = 3: one `ROW` each.
    TransientGrid(Grid),
    /// Cold rates at Pe0 = 25 over ā = 0.59–0.63 (0.80–0.85 ā_s), every 5e-4.
    ColdRatesInTheOffsetJumps,
    /// Rates across the domain, cold or along a warm chain: one `ROW` each.
    RateScan(RateScan),
    /// Warm solves repeated, for instruction counts (`valgrind --tool=callgrind`).
    CountWarm(CountWarm),
    /// Writes `crates/poroslide/src/free/hints.rs`, the built-in steady warm starts.
    WriteSteadyHints,
    /// The SI model's convergence in its harmonics and quadrature (docs/validation.md §2).
    SiConvergenceTable,
}

/// The line's resolution, where a study lets it vary.
#[derive(Args, Clone, Copy)]
struct Resolution {
    /// Spline nodes K on the free arc (default: the model's).
    #[arg(long)]
    nodes: Option<usize>,
    /// Harmonics N of the series (default: the model's).
    #[arg(long)]
    harmonics: Option<usize>,
    /// Collocation points of the series' least squares (default: the model's).
    #[arg(long)]
    collocation_points: Option<usize>,
}

impl Resolution {
    fn model(self) -> FreeModel {
        let d = FreeConfig::default();
        FreeModel::new(FreeConfig {
            nodes: self.nodes.unwrap_or(d.nodes),
            harmonics: self.harmonics.unwrap_or(d.harmonics),
            collocation_points: self.collocation_points.unwrap_or(d.collocation_points),
            ..d
        })
        .expect("a valid free-line configuration")
    }
}

#[derive(Args)]
struct SweepRange {
    /// First Pe0 of the warm chain.
    #[arg(long, default_value_t = 1.0)]
    from: f64,
    /// Last Pe0 of the warm chain.
    #[arg(long, default_value_t = 25.0)]
    to: f64,
    /// Step in Pe0.
    #[arg(long, default_value_t = 0.1)]
    step: f64,
    /// Pe0 of the cold steady states solved after the chain.
    #[arg(long, value_delimiter = ',', default_values_t = [20.0, 22.5, 25.0])]
    cold: Vec<f64>,
    #[command(flatten)]
    resolution: Resolution,
}

#[derive(Args)]
struct FromBelow {
    /// Péclet number Pe0.
    #[arg(long, default_value_t = 25.0)]
    pe0: f64,
    /// Starts as fractions of ā_s.
    #[arg(long, value_delimiter = ',', default_values_t = [0.3, 0.5, 0.7, 0.8])]
    fractions: Vec<f64>,
    /// Integrate by Runge–Kutta instead of the default relaxation quadrature.
    #[arg(long)]
    runge_kutta: bool,
    #[command(flatten)]
    resolution: Resolution,
}

#[derive(Args)]
struct Grid {
    /// Péclet numbers.
    #[arg(long, value_delimiter = ',',
          default_values_t = [2.0, 4.0, 6.0, 8.0, 10.0, 12.4, 15.0, 17.5, 20.0, 22.5, 25.0])]
    pe0: Vec<f64>,
    /// Starts as fractions of ā_s (ā ≤ 1.3 ā_s covers a long hold, ā = 1).
    #[arg(long, value_delimiter = ',', default_values_t = [0.3, 0.5, 0.7, 0.9, 1.1, 1.3])]
    fractions: Vec<f64>,
}

#[derive(Args)]
struct RateScan {
    /// Péclet numbers.
    #[arg(long, value_delimiter = ',', default_values_t = [25.0])]
    pe0: Vec<f64>,
    /// First ā/ā_s.
    #[arg(long, default_value_t = 0.3)]
    from: f64,
    /// Last ā/ā_s.
    #[arg(long, default_value_t = 1.3)]
    to: f64,
    /// Number of steps from `from` to `to`.
    #[arg(long, default_value_t = 100)]
    steps: usize,
    /// Each rate from the previous state (as an integration's are), not cold.
    #[arg(long)]
    warm: bool,
    #[command(flatten)]
    resolution: Resolution,
}

#[derive(Args)]
struct CountWarm {
    /// Warm solves after the cold one (0: the cold solve alone).
    #[arg(long, default_value_t = 20)]
    repetitions: usize,
    /// Warm rates at ā = 0.995 from the cold rate at ā = 1, Pe0 = 12.4, instead of warm
    /// steady states at Pe0 = 6.05 from the one at 6.
    #[arg(long)]
    rate: bool,
    #[command(flatten)]
    resolution: Resolution,
}

fn main() {
    match Cli::parse().study {
        Study::ConvergenceTable => convergence_table(),
        Study::TransientTable => transient_table(),
        Study::SweepRange(a) => sweep_range(&a),
        Study::ChebyshevRate { pe0 } => chebyshev_rate(pe0),
        Study::RatePathDependence => rate_path_dependence(),
        Study::TransientTolerances => transient_tolerances(),
        Study::TransientMethods => transient_methods(),
        Study::PinnedCoverage => pinned_coverage(),
        Study::TransientsFromBelow(a) => transients_from_below(&a),
        Study::TransientGrid(a) => transient_grid(&a),
        Study::ColdRatesInTheOffsetJumps => cold_rates_in_the_offset_jumps(),
        Study::RateScan(a) => rate_scan(&a),
        Study::CountWarm(a) => count_warm(&a),
        Study::WriteSteadyHints => write_steady_hints(),
        Study::SiConvergenceTable => si_convergence_table(),
    }
}

fn default_model() -> FreeModel {
    FreeModel::new(FreeConfig::default()).expect("the default configuration is valid")
}

/// The output times t̄ = 0.1, 0.2, …, 3.
fn times_to_3() -> Vec<f64> {
    (1..=30).map(|i| 0.1 * i as f64).collect()
}

fn convergence_table() {
    let si = NumericalModel::new(NumericalConfig::default()).expect("default SI model");
    println!("| model | K | N | Pe0 | a_s/a0 | Ft/F | rear a ρ̄(π)/a0 | θ_d (°) | dense μ | time |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for pe in [3.0, 6.0, 10.0, 20.0] {
        match si.steady(pe) {
            Ok(s) => println!(
                "| SI (ζ) | – | 24 | {pe} | {:.6} | {:.5} | {:.6} | 90 (fixed) | – | – |",
                s.abar,
                s.friction().expect("the SI model computes its friction"),
                s.abar * s.zeta
            ),
            Err(e) => println!("| SI (ζ) | – | 24 | {pe} | {e} |"),
        }
    }
    // Nodes and harmonics together (N = 2K + 8), the harmonics alone at the default
    // K = 16, then the nodes alone at the default N = 60.
    for (k, n) in [
        (8usize, 24usize),
        (12, 32),
        (16, 40),
        (20, 48),
        (24, 56),
        (16, 24),
        (16, 32),
        (16, 56),
        (16, 60),
        (16, 72),
        (16, 88),
        (12, 60),
        (20, 60),
        (24, 60),
    ] {
        let m = Resolution {
            nodes: Some(k),
            harmonics: Some(n),
            collocation_points: None,
        }
        .model();
        let mut prev: Option<ContactState> = None;
        for pe in [3.0, 6.0, 10.0, 20.0] {
            let t = Instant::now();
            match m.steady_from(pe, prev.as_ref()) {
                Ok(s) => {
                    println!(
                        "| free | {k} | {n} | {pe} | {:.6} | {:.5} | {:.6} | {:.2} | {:.1e} | {:.0?} |",
                        s.abar, friction(&s), s.rear_radius_bar, s.detachment_angle_deg,
                        dense(&s), t.elapsed()
                    );
                    prev = Some(s);
                }
                Err(e) => println!("| free | {k} | {n} | {pe} | failed: {e} |"),
            }
        }
        let t = Instant::now();
        match m.rate(1.0, 12.4) {
            Ok(r) => println!(
                "| free rate ā = 1 | {k} | {n} | 12.4 | ā̇ = {:.6} | {:.5} | {:.6} | {:.2} | {:.1e} | {:.0?} |",
                r.abar_dot, friction(&r), r.rear_radius_bar, r.detachment_angle_deg,
                dense(&r), t.elapsed()
            ),
            Err(e) => println!("| free rate ā = 1 | {k} | {n} | 12.4 | failed: {e} |"),
        }
    }
    match si.rate(1.0, 12.4) {
        Ok(r) => println!(
            "| SI rate ā = 1 | – | 24 | 12.4 | ā̇ = {:.6} | {:.5} | ζ = {:.4} |",
            r.abar_dot,
            r.friction().expect("the SI model computes its friction"),
            r.zeta
        ),
        Err(e) => println!("| SI rate ā = 1 | – | 24 | 12.4 | {e} |"),
    }
}

/// The minimum of `f` on `[lo, hi]` by golden-section search (to `tol` in x).
fn golden_min(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, tol: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    while hi - lo > tol {
        if f1 < f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    0.5 * (lo + hi)
}

fn transient_table() {
    let m = default_model();
    let cfg = IntegratorConfig::default();
    // a full transient at Pe0 = 12.4 from ā = 1 (long static hold) to the steady state
    let pe = 12.4;
    let t = Instant::now();
    let s = m.steady(pe).expect("steady state");
    let t_steady = t.elapsed();
    let times: Vec<f64> = (0..=60).map(|i| 0.05 * i as f64).collect();
    let t = Instant::now();
    let ev = evolve(&m, 1.0, pe, &times, &cfg).expect("transient");
    let dt = t.elapsed();
    let last = *ev.abar.last().expect("samples");
    println!(
        "Pe0 = {pe}: ā from 1 to {last:.9} at t̄ = {} (steady {:.9}, |diff| {:.1e}); evolve {dt:?} ({:?}), cold steady {t_steady:?}",
        times[times.len() - 1], s.abar, (last - s.abar).abs(), ev.stats
    );
    for i in [1, 2, 5, 10, 20, 40, 60] {
        println!("   t̄ = {:.2}: ā = {:.6}", times[i], ev.abar[i]);
    }
    // Pe0 = 6.196 (45 µm/s on the paper's film, τ = 19 s): a(t) from 0.89 and 1.05 a_s,
    // and the P34 relaxation time fitted to it (least squares on the samples).
    let pe = 6.195652173913044;
    let s = m.steady(pe).expect("steady state");
    let tau = 19.0;
    let times: Vec<f64> = (0..=120).map(|i| 60.0 / tau * i as f64 / 120.0).collect();
    for start in [0.89, 1.05] {
        let t = Instant::now();
        let ev = evolve(&m, start * s.abar, pe, &times, &cfg).expect("transient");
        let dt = t.elapsed();
        let sse = |tau_s: f64| -> f64 {
            times
                .iter()
                .zip(&ev.abar)
                .map(|(&tb, &a)| {
                    let p = approximate_radius_ratio(start, tb * tau / tau_s).expect("P34");
                    (p - a / s.abar).powi(2)
                })
                .sum()
        };
        let tau_fit = golden_min(sse, 0.5, 40.0, 1e-6);
        let at = |sec: f64| {
            let i = ((sec / tau) / times[1]).round() as usize;
            ev.abar[i] / s.abar
        };
        println!(
            "Pe0 = {pe:.4}, start {start} a_s: a/a_s at 3 s {:.4}, 6 s {:.4}, 12 s {:.4}, 24 s {:.4}, 60 s {:.4}; P34 τ_s fitted {tau_fit:.2} s (predicted τ a_s²/a0² = {:.1} s); evolve {dt:?}",
            at(3.0), at(6.0), at(12.0), at(24.0), at(60.0), tau * s.abar * s.abar
        );
    }
    // local relaxation time −1/(dā̇/dā) at the steady radius
    for pe in [3.0, 6.195652173913044, 10.0] {
        let s = m.steady(pe).expect("steady state");
        let h = 2e-3 * s.abar;
        let up = m.rate_from(s.abar + h, pe, Some(&s)).expect("rate");
        let dn = m.rate_from(s.abar - h, pe, Some(&s)).expect("rate");
        let slope = (up.abar_dot - dn.abar_dot) / (2.0 * h);
        println!(
            "Pe0 = {pe:.4}: a_s/a0 = {:.5}, τ_lin/τ = {:.4}, P34 ā_s²/2 = {:.4}, ratio {:.3}",
            s.abar,
            -1.0 / slope,
            s.abar * s.abar / 2.0,
            -1.0 / slope / (s.abar * s.abar / 2.0)
        );
    }
    // timings of warm solves
    let s = m.steady(6.0).expect("steady state");
    let t = Instant::now();
    for i in 0..10 {
        std::hint::black_box(
            m.steady_from(6.0 + 0.01 * (i + 1) as f64, Some(&s))
                .expect("steady"),
        );
    }
    println!(
        "warm steady (Pe0 6 → 6.01..6.1): {:?} each",
        t.elapsed() / 10
    );
    let r = m.rate(1.0, 12.4).expect("rate");
    let t = Instant::now();
    for i in 0..10 {
        std::hint::black_box(
            m.rate_from(1.0 - 0.001 * (i + 1) as f64, 12.4, Some(&r))
                .expect("rate"),
        );
    }
    println!(
        "warm rate (ā 1 → 0.999..0.99, Pe0 12.4): {:?} each",
        t.elapsed() / 10
    );
    let t = Instant::now();
    let mut prev: Option<ContactState> = None;
    for i in 0..200 {
        let p = 1.0 + 19.0 * i as f64 / 199.0;
        prev = Some(m.steady_from(p, prev.as_ref()).expect("steady"));
    }
    println!("200-point warm steady sweep Pe0 1..20: {:?}", t.elapsed());
}

fn sweep_range(a: &SweepRange) {
    let m = a.resolution.model();
    let n = ((a.to - a.from) / a.step).round() as usize;
    let mut prev: Option<ContactState> = None;
    let t = Instant::now();
    let mut fails = 0;
    for i in 0..=n {
        let p = a.from + a.step * i as f64;
        let t1 = Instant::now();
        match m.steady_from(p, prev.as_ref()) {
            Ok(s) => {
                if i % 20 == 0 || t1.elapsed().as_millis() > 30 {
                    println!(
                        "Pe0 {p:.2}: abar {:.6} F {:.5} rear {:.5} td {:.2} dense {:.1e} ev {} {:?}",
                        s.abar,
                        friction(&s),
                        s.rear_radius_bar,
                        s.detachment_angle_deg,
                        dense(&s),
                        s.evaluations,
                        t1.elapsed()
                    );
                }
                prev = Some(s);
            }
            Err(e) => {
                fails += 1;
                println!("Pe0 {p:.2}: {e} {:?}", t1.elapsed());
            }
        }
    }
    println!("chain: {fails} failures, {:?}", t.elapsed());
    for &p in &a.cold {
        let t1 = Instant::now();
        let r = m.steady(p);
        println!(
            "cold {p}: {:?} {:?}",
            r.map(|s| (s.abar, dense(&s))),
            t1.elapsed()
        );
    }
}

/// The Chebyshev interpolant through `values` at the `n` Chebyshev points of the first
/// kind on `[lo, hi]`, evaluated at `x` (Clenshaw's recurrence).
struct Chebyshev {
    lo: f64,
    hi: f64,
    coefficients: Vec<f64>,
}

impl Chebyshev {
    /// The points `x_k = cos(π (k + ½)/n)` mapped onto `[lo, hi]`.
    fn points(lo: f64, hi: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| lo + (hi - lo) * 0.5 * ((PI * (k as f64 + 0.5) / n as f64).cos() + 1.0))
            .collect()
    }

    fn new(lo: f64, hi: f64, values: &[f64]) -> Self {
        let n = values.len();
        let coefficients = (0..n)
            .map(|j| {
                2.0 / n as f64
                    * (0..n)
                        .map(|k| values[k] * (PI * j as f64 * (k as f64 + 0.5) / n as f64).cos())
                        .sum::<f64>()
            })
            .collect();
        Self {
            lo,
            hi,
            coefficients,
        }
    }

    fn eval(&self, a: f64) -> f64 {
        let x = 2.0 * (a - self.lo) / (self.hi - self.lo) - 1.0;
        let c = &self.coefficients;
        let (mut b1, mut b2) = (0.0, 0.0);
        for j in (1..c.len()).rev() {
            let b0 = 2.0 * x * b1 - b2 + c[j];
            b2 = b1;
            b1 = b0;
        }
        x * b1 - b2 + 0.5 * c[0]
    }
}

fn chebyshev_rate(pe: f64) {
    let m = default_model();
    let s = m.steady(pe).expect("steady state");
    let (lo, hi) = (s.abar - 0.02 * (1.0 - s.abar), 1.0);
    let rate = |a: f64, h: &mut Option<ContactState>| {
        let r = m.rate_from(a, pe, h.as_ref()).expect("rate");
        let v = r.abar_dot;
        *h = Some(r);
        v
    };
    let mut h = Some(s.clone());
    let fine: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let a = lo + (hi - lo) * i as f64 / 200.0;
            (a, rate(a, &mut h))
        })
        .collect();
    let fmax = fine.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    for n in [6usize, 8, 12, 16, 24, 32] {
        let t = Instant::now();
        let mut h = Some(s.clone());
        // from ā_s upwards (the points run from hi to lo), each rate warm from the last
        let points = Chebyshev::points(lo, hi, n);
        let mut values: Vec<f64> = points.iter().rev().map(|&a| rate(a, &mut h)).collect();
        values.reverse();
        let dt = t.elapsed();
        let cheb = Chebyshev::new(lo, hi, &values);
        let err = fine
            .iter()
            .map(|&(a, v)| (cheb.eval(a) - v).abs())
            .fold(0.0, f64::max);
        println!(
            "n {n}: max error {err:.2e} (|f|max {fmax:.3}) tail coef {:.1e} {dt:?}",
            cheb.coefficients[n - 1].abs()
        );
    }
}

fn rate_path_dependence() {
    let m = default_model();
    let pe = 12.4;
    let show = |s: &ContactState| {
        format!(
            "{:.9} (c {:.3e} d {:.2e})",
            s.abar_dot,
            solution(s).offset,
            dense(s)
        )
    };
    for a in [0.88, 0.9, 0.93, 0.96, 0.99] {
        let below = m.rate(a - 0.01, pe).expect("rate");
        let above = m.rate(a + 0.01, pe).expect("rate");
        let cold = m.rate(a, pe).expect("rate");
        let fb = m.rate_from(a, pe, Some(&below)).expect("rate");
        let fa = m.rate_from(a, pe, Some(&above)).expect("rate");
        println!(
            "ā {a}: cold {} from below {} from above {}",
            show(&cold),
            show(&fb),
            show(&fa)
        );
    }
}

fn transient_tolerances() {
    let m = default_model();
    let s = m.steady(12.4).expect("steady state");
    let times: Vec<f64> = (0..=30).map(|i| 0.1 * i as f64).collect();
    let mut reference: Option<Vec<f64>> = None;
    for rtol in [1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4] {
        let cfg = IntegratorConfig {
            relative_tolerance: rtol,
            absolute_tolerance: rtol * 1e-2,
            ..IntegratorConfig::default()
        };
        let t = Instant::now();
        let ev = evolve(&m, 1.0, 12.4, &times, &cfg).expect("transient");
        let err = reference.as_ref().map(|r| max_deviation(r, &ev.abar));
        println!(
            "rtol {rtol:e}: {:?} rhs {} last-steady {:.1e} max dev from rtol 1e-9 {:?}",
            t.elapsed(),
            ev.stats.rhs_evaluations,
            ev.abar[ev.abar.len() - 1] - s.abar,
            err
        );
        if reference.is_none() {
            reference = Some(ev.abar.clone());
        }
    }
}

fn max_deviation(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn transient_methods() {
    let m = default_model();
    for (pe0, a0) in [
        (12.4, 1.0),
        (6.0, 0.89 * 0.9505),
        (25.0, 1.3 * 0.738),
        (3.0, 1.2),
    ] {
        let times: Vec<f64> = (0..=30).map(|i| 0.1 * i as f64).collect();
        let rk = |rtol: f64| IntegratorConfig {
            relative_tolerance: rtol,
            absolute_tolerance: rtol * 1e-2,
            method: TransientMethod::RungeKutta,
            ..IntegratorConfig::default()
        };
        let reference = evolve(&m, a0, pe0, &times, &rk(1e-10))
            .expect("reference")
            .abar;
        let t = Instant::now();
        let default_rk = evolve(
            &m,
            a0,
            pe0,
            &times,
            &IntegratorConfig {
                method: TransientMethod::RungeKutta,
                ..IntegratorConfig::default()
            },
        )
        .expect("Runge–Kutta");
        let t_rk = t.elapsed();
        let t = Instant::now();
        let q = evolve(&m, a0, pe0, &times, &IntegratorConfig::default()).expect("quadrature");
        let t_q = t.elapsed();
        println!(
            "Pe0 {pe0} a0 {a0:.4}: RK rhs {} dev {:.2e} ({t_rk:?}); quadrature rhs {} panels {} dev {:.2e} ({t_q:?})",
            default_rk.stats.rhs_evaluations,
            max_deviation(&default_rk.abar, &reference),
            q.stats.rhs_evaluations,
            q.stats.quadrature_panels,
            max_deviation(&q.abar, &reference),
        );
        for rtol in [1e-9, 1e-8, 1e-6] {
            let cfg = IntegratorConfig {
                relative_tolerance: rtol,
                absolute_tolerance: rtol * 1e-2,
                ..IntegratorConfig::default()
            };
            let q = evolve(&m, a0, pe0, &times, &cfg).expect("quadrature");
            let r = evolve(&m, a0, pe0, &times, &rk(rtol)).expect("Runge–Kutta");
            let worst = q
                .abar
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).abs())
                .enumerate()
                .fold((0, 0.0), |acc, (i, v)| if v > acc.1 { (i, v) } else { acc });
            println!(
                "   rtol {rtol:e}: quadrature rhs {} panels {} dev {:.2e} (at t {:.1}, a - a_end {:.1e}); RK rhs {} dev {:.2e}",
                q.stats.rhs_evaluations,
                q.stats.quadrature_panels,
                max_deviation(&q.abar, &reference),
                times[worst.0],
                reference[worst.0] - reference[30],
                r.stats.rhs_evaluations,
                max_deviation(&r.abar, &reference)
            );
        }
    }
}

fn pinned_coverage() {
    let m = default_model();
    // Reports a non-circular state whose offset the pinned iteration did not give
    // (offset-free, or by the fallback secant); counts it.
    let report = |what: String, s: &ContactState, n: &mut usize| {
        if !s.is_circle() && solution(s).pinned_angle().is_none() {
            *n += 1;
            println!(
                "{what}: offset {:e} dense {:e}",
                solution(s).offset,
                dense(s)
            );
        }
    };
    let mut prev: Option<ContactState> = None;
    let t = Instant::now();
    let mut n = 0;
    for i in 0..=96 {
        let p = 1.0 + 0.25 * i as f64;
        let s = m.steady_from(p, prev.as_ref()).expect("steady state");
        report(format!("steady {p}"), &s, &mut n);
        prev = Some(s);
    }
    println!("steady chain {:?}, {n} not pinned", t.elapsed());
    for pe in [3.0, 12.4, 25.0] {
        let s = m.steady(pe).expect("steady state");
        let mut h = Some(s.clone());
        let t = Instant::now();
        let mut n = 0;
        for i in 0..=100 {
            let a = s.abar * (1.3 - 0.01 * i as f64);
            let r = m.rate_from(a, pe, h.as_ref()).expect("rate");
            report(format!("rate {pe} {a}"), &r, &mut n);
            h = Some(r);
        }
        println!("rate chain {pe} {:?}, {n} not pinned", t.elapsed());
    }
}

fn transients_from_below(a: &FromBelow) {
    let m = a.resolution.model();
    let steady = m.steady(a.pe0).expect("steady state").abar;
    let times = times_to_3();
    let method = if a.runge_kutta {
        TransientMethod::RungeKutta
    } else {
        TransientMethod::Quadrature
    };
    let cfg = IntegratorConfig {
        method,
        ..IntegratorConfig::default()
    };
    for &frac in &a.fractions {
        let t0 = Instant::now();
        let r = evolve(&m, frac * steady, a.pe0, &times, &cfg);
        println!(
            "Pe0 {} from {frac} a_s, {method:?}: {:?} in {:?}",
            a.pe0,
            r.map(|e| (e.abar[29], e.stats.rhs_evaluations)),
            t0.elapsed()
        );
    }
}

/// One `ROW` per transient: Pe0, start, evaluations, panels, seconds,
/// |ā(3) − ā_s|/ā_s — or FAIL and the error.
fn transient_grid(a: &Grid) {
    let m = default_model();
    let times = times_to_3();
    let mut failed = 0;
    for &pe in &a.pe0 {
        let steady = m.steady(pe).expect("steady state").abar;
        for &frac in &a.fractions {
            let t = Instant::now();
            match evolve(&m, frac * steady, pe, &times, &IntegratorConfig::default()) {
                Ok(run) => println!(
                    "ROW {pe} {frac} {} {} {:.3} {:.1e}",
                    run.stats.rhs_evaluations,
                    run.stats.quadrature_panels,
                    t.elapsed().as_secs_f64(),
                    (run.abar[29] - steady).abs() / steady
                ),
                Err(e) => {
                    failed += 1;
                    println!("ROW {pe} {frac} FAIL {:.3} {e}", t.elapsed().as_secs_f64());
                }
            }
        }
    }
    println!("{failed} failed");
}

fn cold_rates_in_the_offset_jumps() {
    let m = default_model();
    let mut failed = 0;
    for i in 0..=80 {
        let a = 0.59 + 0.04 * i as f64 / 80.0;
        match m.rate(a, 25.0) {
            Ok(s) => println!(
                "ā {a:.5}: rate {:.6} offset {:.3e} pinned {}",
                s.abar_dot,
                solution(&s).offset,
                solution(&s).pinned_angle().is_some()
            ),
            Err(e) => {
                failed += 1;
                println!("ā {a:.5}: {e}");
            }
        }
    }
    println!("{failed} of 81 failed");
}

/// One `ROW` per state: Pe0, ā/ā_s, ā, ā̇, offset, pinned, θ_d (°), ρ̄(π), seconds —
/// or FAIL and the error.
fn rate_scan(a: &RateScan) {
    let m = a.resolution.model();
    for &pe in &a.pe0 {
        let s = m.steady(pe).expect("steady state");
        let mut prev: Option<ContactState> = None;
        for i in 0..=a.steps {
            let f = a.from + (a.to - a.from) * i as f64 / a.steps as f64;
            let abar = f * s.abar;
            let t = Instant::now();
            let hint = if a.warm { prev.as_ref() } else { None };
            match m.rate_from(abar, pe, hint) {
                Ok(st) => {
                    println!(
                        "ROW {pe} {f:.4} {abar:.6} {:.8e} {:.4e} {} {:.4} {:.5} {:.3}",
                        st.abar_dot,
                        solution(&st).offset,
                        solution(&st).pinned_angle().is_some() as u8,
                        st.detachment_angle_deg,
                        st.rear_radius_bar / abar,
                        t.elapsed().as_secs_f64()
                    );
                    prev = Some(st);
                }
                Err(e) => println!(
                    "ROW {pe} {f:.4} {abar:.6} FAIL {:.3} {e}",
                    t.elapsed().as_secs_f64()
                ),
            }
        }
    }
}

/// Run with `--repetitions 0` and `--repetitions 20` under callgrind: the difference
/// over 20 is one warm solve (docs/performance.md).
fn count_warm(a: &CountWarm) {
    let m = a.resolution.model();
    if a.rate {
        let r1 = m.rate(1.0, 12.4).expect("rate");
        for _ in 0..a.repetitions {
            std::hint::black_box(m.rate_from(0.995, 12.4, Some(&r1)).expect("rate"));
        }
    } else {
        let s6 = m.steady(6.0).expect("steady state");
        for _ in 0..a.repetitions {
            std::hint::black_box(m.steady_from(6.05, Some(&s6)).expect("steady state"));
        }
    }
}

fn write_steady_hints() {
    let source = default_model()
        .steady_hints_source()
        .expect("the warm chain of the built-in hints");
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/src/free/hints.rs");
    std::fs::write(path, source).expect("hints.rs written");
    println!("wrote {path}");
}

fn si_convergence_table() {
    println!("| N | colloc | quad | Pe0 | zeta | abar_s | Ft/F |");
    println!("|---|---|---|---|---|---|---|");
    for (n, q) in [
        (8, 32),
        (12, 32),
        (16, 48),
        (24, 48),
        (32, 48),
        (48, 64),
        (64, 96),
    ] {
        let m = NumericalModel::new(NumericalConfig {
            harmonics: n,
            collocation_points: 6 * (n + 1),
            theta_quadrature: q,
            interpolate: false,
            ..NumericalConfig::default()
        })
        .expect("valid SI configuration");
        for pe in [3.0, 6.0, 10.0] {
            match m.steady(pe) {
                Ok(s) => println!(
                    "| {n} | {} | {q} | {pe} | {:.8} | {:.8} | {:.8} |",
                    6 * (n + 1),
                    s.zeta,
                    s.abar,
                    s.friction().expect("the SI model computes its friction")
                ),
                Err(e) => println!("| {n} | {} | {q} | {pe} | {e} |", 6 * (n + 1)),
            }
        }
    }
}

/// The free solver's part of a state of the free-line model.
fn solution(s: &ContactState) -> &FreeSolution {
    s.free.as_ref().expect("a state of the free-line model")
}

/// The acceptance check's dense minimum of a state of the free-line model.
fn dense(s: &ContactState) -> f64 {
    s.dense_margin.expect("a state of the free-line model")
}

/// `Ft/F` of a free-line state of a full solve (only a rate solved for `ā̇` alone, an
/// ODE right-hand side, leaves it out).
fn friction(s: &ContactState) -> f64 {
    s.friction_ratio
        .expect("a full solve computes the friction")
}
