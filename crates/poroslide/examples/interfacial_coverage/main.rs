//! The seeded coverage study of the interfacial-friction fits (docs/validation.md §8):
//! `cargo run --release -p poroslide --example interfacial_coverage -- --seeds 100
//! --seeds-campaign 40` — single-run fits (c, τ_0) and three-velocity campaigns
//! (c, τ_0, β), each fit's 95 % intervals against the truth. Prints a table.

mod experiment;

use clap::Parser;
use experiment::{fit_stress, run, truth, TRUTH_BETA, TRUTH_C, TRUTH_TAU0};
use poroslide::{fit::CampaignRun, fit::Parameter, FitError, FitReport};

#[derive(Parser)]
#[command(about = "Coverage of the interfacial-friction fits on seeded synthetic data")]
struct Cli {
    /// Seeds of single-run fits (c, τ_0) at 45 µm/s.
    #[arg(long, default_value_t = 100)]
    seeds: u64,
    /// Seeds of three-velocity campaigns (c, τ_0, β) at 10, 20, 45 µm/s.
    #[arg(long, default_value_t = 40)]
    seeds_campaign: u64,
}

fn main() {
    let Cli {
        seeds,
        seeds_campaign,
    } = Cli::parse();
    let single = [
        (Parameter::FrictionPrefactor, TRUTH_C),
        (Parameter::InterfacialStress, TRUTH_TAU0),
    ];
    report(
        "single run, 45 um/s: c, tau_0",
        &single,
        (1..=seeds).map(|seed| fit_stress(&[run(45e-6, &truth(0.0), seed, 0.0)], false)),
    );
    let campaign = [
        (Parameter::FrictionPrefactor, TRUTH_C),
        (Parameter::InterfacialStress, TRUTH_TAU0),
        (Parameter::InterfacialLogSlope, TRUTH_BETA),
    ];
    report(
        "campaign, 10, 20, 45 um/s: c, tau_0, beta",
        &campaign,
        (1..=seeds_campaign).map(|seed| {
            let data: Vec<CampaignRun> = [10e-6, 20e-6, 45e-6]
                .iter()
                .enumerate()
                .map(|(k, v)| run(*v, &truth(TRUTH_BETA), 1000 * seed + k as u64, 0.0))
                .collect();
            fit_stress(&data, true)
        }),
    );
}

fn report(
    title: &str,
    truths: &[(Parameter, f64)],
    fits: impl Iterator<Item = Result<FitReport, FitError>>,
) {
    let mut n = 0usize;
    let mut failed = 0usize;
    let mut hits = vec![0usize; truths.len()];
    let mut errors = vec![Vec::new(); truths.len()];
    let mut stderrs = vec![Vec::new(); truths.len()];
    let mut correlations: std::collections::BTreeMap<String, Vec<f64>> = Default::default();
    for fit in fits {
        n += 1;
        let Ok(fit) = fit else {
            failed += 1;
            continue;
        };
        for (k, v) in &fit.extra {
            if let (true, poroslide::fit::Extra::Number(x)) = (k.starts_with("correlation"), v) {
                correlations.entry(k.clone()).or_default().push(*x);
            }
        }
        for (k, &(p, t)) in truths.iter().enumerate() {
            let e = fit.estimate(p).unwrap();
            hits[k] += usize::from(e.covers(t));
            errors[k].push((e.value - t) / t);
            stderrs[k].push(e.stderr / t);
        }
    }
    println!("{title}: {n} seeds, {failed} fits failed");
    for (k, (p, _)) in truths.iter().enumerate() {
        let m = errors[k].len().max(1) as f64;
        let bias = errors[k].iter().sum::<f64>() / m;
        let rms = (errors[k].iter().map(|e| e * e).sum::<f64>() / m).sqrt();
        let se = stderrs[k].iter().sum::<f64>() / m;
        println!(
            "  {:6} coverage {}/{} = {:.3}; relative error: mean {:+.4}, rms {:.4}; mean stderr {:.4}",
            p.name(),
            hits[k],
            errors[k].len(),
            hits[k] as f64 / m,
            bias,
            rms,
            se
        );
    }
    for (k, v) in &correlations {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        println!("  mean {k} = {mean:+.3}");
    }
}
