//! The Runge–Kutta method of the transients step by step (docs/validation.md §13):
//! `cargo run --release -p poroslide --example runge_kutta_steps -- steps [OPTIONS]`
//! counts the accepted and rejected steps of Verner's 6(5) pair (the crate's RKV65e,
//! as `dynamics::transient` drives it) and their sizes over time, and `… -- scatter`
//! measures how smooth a model's rate is at a given spacing of `ā`. Nothing here
//! asserts: the claims are tests of the library.

use std::cell::{Cell, RefCell};
use std::time::Instant;

use clap::{Args, Parser, Subcommand, ValueEnum};
use differential_equations::{
    methods::{Adaptive, ExplicitRungeKutta, Ordinary},
    ode::{OrdinaryNumericalMethod, ODE},
    status::Status,
};
use nalgebra::{DMatrix, DVector};
use poroslide::{
    free::FreeModel,
    model::{ApproximateModel, CircularModel, ContactModel, RateWorkspace, SteadySource},
    numerical::NumericalModel,
    FreeConfig, NumericalConfig,
};

#[derive(Parser)]
#[command(about = "Runge–Kutta steps and rate smoothness (docs/validation.md §13)")]
struct Cli {
    #[command(subcommand)]
    study: Study,
}

#[derive(Subcommand)]
enum Study {
    /// One transient by RKV65e: steps accepted and rejected, their sizes by time window.
    Steps(Steps),
    /// The rate on 41 radii `centre + k·spacing`, cold, along warm chains up and down,
    /// and from one hint at the centre: residuals of a degree-6 least-squares fit.
    Scatter(Scatter),
}

#[derive(Clone, Copy, ValueEnum)]
enum Model {
    Free,
    Si,
    Circular,
    /// P34 relaxing to ā_s = 0.87.
    Approximate,
}

/// How each rate evaluation is warm-started.
#[derive(Clone, Copy, PartialEq, ValueEnum)]
enum Warm {
    /// From the previous evaluation, at the model's own convergence (before the
    /// integrator passed its tolerance on).
    Plain,
    /// From the previous evaluation, converged for the tolerance (what
    /// `dynamics::transient` does).
    Converged,
    /// Every evaluation cold.
    Cold,
}

#[derive(Args)]
struct Steps {
    #[arg(long, value_enum, default_value = "free")]
    model: Model,
    /// Péclet number Pe0.
    #[arg(long, default_value_t = 12.4)]
    pe0: f64,
    /// Starting radius ā.
    #[arg(long, default_value_t = 1.0)]
    start: f64,
    /// Relative tolerance.
    #[arg(long, default_value_t = 1e-10)]
    rtol: f64,
    /// Absolute tolerance.
    #[arg(long, default_value_t = 1e-12)]
    atol: f64,
    /// Final reduced time.
    #[arg(long, default_value_t = 3.0)]
    until: f64,
    #[arg(long, value_enum, default_value = "converged")]
    warm: Warm,
}

#[derive(Args)]
struct Scatter {
    #[arg(long, value_enum, default_value = "free")]
    model: Model,
    /// Péclet number Pe0.
    #[arg(long, default_value_t = 12.4)]
    pe0: f64,
    #[arg(long, default_value_t = 0.95)]
    centre: f64,
    #[arg(long, default_value_t = 1e-5)]
    spacing: f64,
    /// Integrator tolerance the warm rates are converged for (none: the model's own).
    #[arg(long)]
    rtol: Option<f64>,
}

fn main() {
    match Cli::parse().study {
        Study::Steps(a) => steps(&a),
        Study::Scatter(a) => scatter(&a),
    }
}

fn model(m: Model) -> Box<dyn ContactModel> {
    match m {
        Model::Free => Box::new(FreeModel::new(FreeConfig::default()).expect("default")),
        Model::Si => Box::new(NumericalModel::new(NumericalConfig::default()).expect("default")),
        Model::Circular => Box::new(CircularModel),
        Model::Approximate => Box::new(ApproximateModel::new(SteadySource::Given { abar: 0.87 })),
    }
}

/// The rate as the integrator sees it, counting its evaluations.
struct Rate<'a> {
    model: &'a dyn ContactModel,
    pe0: f64,
    cold: bool,
    workspace: RefCell<RateWorkspace>,
    evaluations: Cell<usize>,
}

impl ODE<f64, f64> for Rate<'_> {
    fn diff(&self, _t: f64, abar: &f64, rate: &mut f64) {
        if abar.is_nan() || *abar <= 0.0 {
            *rate = f64::NAN;
            return;
        }
        self.evaluations.set(self.evaluations.get() + 1);
        let mut fresh = RateWorkspace::for_rates_only();
        let mut warm = self.workspace.borrow_mut();
        let workspace = if self.cold { &mut fresh } else { &mut *warm };
        *rate = self
            .model
            .rate_with(*abar, self.pe0, workspace)
            .map_or(f64::NAN, |s| s.abar_dot);
    }
}

fn steps(a: &Steps) {
    let m = model(a.model);
    let workspace = match a.warm {
        Warm::Converged => RateWorkspace::for_rates_only().with_relative_tolerance(a.rtol),
        Warm::Plain | Warm::Cold => RateWorkspace::for_rates_only(),
    };
    let ode = Rate {
        model: m.as_ref(),
        pe0: a.pe0,
        cold: a.warm == Warm::Cold,
        workspace: RefCell::new(workspace),
        evaluations: Cell::new(0),
    };
    let mut solver: ExplicitRungeKutta<Ordinary, Adaptive, f64, f64, 6, 9, 10> =
        ExplicitRungeKutta::rkv655e()
            .rtol(a.rtol)
            .atol(a.atol)
            .max_steps(usize::MAX);
    let clock = Instant::now();
    solver.init(&ode, 0.0, a.until, &a.start).expect("init");
    solver.set_status(Status::Solving);
    // (start time, step, accepted)
    let mut log: Vec<(f64, f64, bool)> = Vec::new();
    while solver.t() < a.until * (1.0 - 1e-14) {
        let remaining = a.until - solver.t();
        if solver.h() > remaining {
            solver.set_h(remaining);
        }
        let (t, h) = (solver.t(), solver.h());
        if let Err(e) = solver.step(&ode) {
            println!("failed: {e}");
            break;
        }
        log.push((t, h, *solver.status() != Status::RejectedStep));
    }
    let accepted = log.iter().filter(|s| s.2).count();
    println!(
        "Pe0 {} from ā = {} to t̄ = {}, rtol {:e}: {} rate evaluations, {accepted} steps \
         accepted, {} rejected, ā = {:.12} at the end ({:.2?})",
        a.pe0,
        a.start,
        a.until,
        a.rtol,
        ode.evaluations.get(),
        log.len() - accepted,
        solver.y(),
        clock.elapsed()
    );
    let edges = [0.0, 0.01, 0.03, 0.1, 0.3, 0.6, 1.0, 1.5, 2.0, 2.5, 3.0];
    println!("| t̄ | accepted | rejected | smallest step | median | largest |");
    println!("|---|---|---|---|---|---|");
    for w in edges.windows(2) {
        let inside = |s: &&(f64, f64, bool)| s.0 >= w[0] && s.0 < w[1];
        let mut h: Vec<f64> = log
            .iter()
            .filter(inside)
            .filter(|s| s.2)
            .map(|s| s.1)
            .collect();
        if h.is_empty() {
            continue;
        }
        h.sort_by(f64::total_cmp);
        let rejected = log.iter().filter(inside).filter(|s| !s.2).count();
        println!(
            "| {}–{} | {} | {rejected} | {:.2e} | {:.2e} | {:.2e} |",
            w[0],
            w[1],
            h.len(),
            h[0],
            h[h.len() / 2],
            h[h.len() - 1]
        );
    }
}

fn scatter(a: &Scatter) {
    let m = model(a.model);
    let fresh = || match a.rtol {
        Some(r) => RateWorkspace::for_rates_only().with_relative_tolerance(r),
        None => RateWorkspace::for_rates_only(),
    };
    let xs: Vec<f64> = (-20..=20)
        .map(|k| a.centre + k as f64 * a.spacing)
        .collect();
    let eval = |abar: f64, w: &mut RateWorkspace| {
        m.rate_with(abar, a.pe0, w).map_or(f64::NAN, |s| s.abar_dot)
    };
    let cold: Vec<f64> = xs.iter().map(|&x| eval(x, &mut fresh())).collect();
    let mut w = fresh();
    let up: Vec<f64> = xs.iter().map(|&x| eval(x, &mut w)).collect();
    let mut w = fresh();
    let mut down: Vec<f64> = xs.iter().rev().map(|&x| eval(x, &mut w)).collect();
    down.reverse();
    let mut at_centre = fresh();
    eval(a.centre, &mut at_centre);
    let hinted: Vec<f64> = xs
        .iter()
        .map(|&x| eval(x, &mut at_centre.clone()))
        .collect();
    println!("| rates | fit residual rms | largest | largest from the cold ones |");
    println!("|---|---|---|---|");
    for (name, v) in [
        ("cold", &cold),
        ("warm chain up", &up),
        ("warm chain down", &down),
        ("from the centre's state", &hinted),
    ] {
        let r = fit_residuals(&xs, v, a.centre, 20.0 * a.spacing);
        let rms = (r.iter().map(|x| x * x).sum::<f64>() / r.len() as f64).sqrt();
        let largest = r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let from_cold = v
            .iter()
            .zip(&cold)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        println!("| {name} | {rms:.2e} | {largest:.2e} | {from_cold:.2e} |");
    }
}

/// Residuals of the least-squares polynomial of degree 6 in `(x − c)/s`.
fn fit_residuals(xs: &[f64], ys: &[f64], c: f64, s: f64) -> Vec<f64> {
    let a = DMatrix::from_fn(xs.len(), 7, |i, j| ((xs[i] - c) / s).powi(j as i32));
    let y = DVector::from_column_slice(ys);
    let coefficients = a.clone().svd(true, true).solve(&y, 1e-14).expect("svd");
    let fit = &a * coefficients;
    (0..xs.len()).map(|i| ys[i] - fit[i]).collect()
}
