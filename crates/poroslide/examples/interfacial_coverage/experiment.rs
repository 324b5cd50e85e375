//! The seeded synthetic experiment of the interfacial-friction fits (MODEL.md §11):
//! a PDMA film at 200 mN with a known interfacial law, its sliding runs with noise,
//! and the fit of the interfacial stress. Shared by the example and by
//! `tests/interfacial_fit.rs`.

use poroslide::{
    fit::CampaignOptions, fit::CampaignRun, fit::InterfacialFit, fit::RunKind, fit_campaign,
    numerical::NumericalModel, synthetic::synthetic_sliding, synthetic::MeasurementNoise,
    ContactSetup, FitError, FitReport, InterfacialFriction, NumericalConfig, Protocol, Series,
};

/// The truth of the synthetic experiments: PDMA film, 200 mN, `c = 1`,
/// `τ_0 = 0.5 MPa` at `v_ref = 1 µm/s`, `β = 0.1 MPa` (about a fifth of the friction
/// at 45 µm/s is interfacial).
pub const TRUTH_C: f64 = 1.0;
pub const TRUTH_TAU0: f64 = 0.5e6;
pub const TRUTH_BETA: f64 = 0.1e6;
pub const RADIUS_NOISE_M: f64 = 0.5e-6;
pub const FORCE_NOISE_N: f64 = 0.5e-3;

pub fn truth(beta: f64) -> InterfacialFriction {
    InterfacialFriction::new(TRUTH_C, TRUTH_TAU0, beta, 1e-6).unwrap()
}

pub fn options() -> CampaignOptions {
    // PDMA thickness, 25.9 mm probe, default numerical model
    CampaignOptions::default()
}

/// A synthetic static-then-slide run (3 s hold, 40 s of sliding, 80 points) with
/// the law `law`, keeping the samples from `from_s` of sliding on.
pub fn run(velocity: f64, law: &InterfacialFriction, seed: u64, from_s: f64) -> CampaignRun {
    let setup = ContactSetup::paper_default();
    let model = NumericalModel::new(NumericalConfig::default()).unwrap();
    let static_time = 3.0;
    let times = Protocol::uniform_times(0.0, from_s + 40.0, 80);
    let points = synthetic_sliding(
        &setup,
        &model,
        (static_time, velocity),
        &times,
        &MeasurementNoise {
            radius_m: RADIUS_NOISE_M,
            force_n: FORCE_NOISE_N,
            seed,
        },
        Some(law),
    )
    .unwrap();
    let points: Vec<_> = points.into_iter().filter(|p| p.t_sli_s >= from_s).collect();
    CampaignRun {
        name: format!("{} um/s, seed {seed}", velocity * 1e6),
        series: Series {
            file: format!("synthetic-{seed}.csv"),
            time_s: points.iter().map(|p| p.t_sli_s).collect(),
            radius_m: Some(points.iter().map(|p| p.a_m).collect()),
            force_n: Some(points.iter().map(|p| p.ft_n).collect()),
            radius_stderr_m: None,
            time_column: "t_sli_s".into(),
            warnings: Vec::new(),
        },
        load_n: 0.2,
        kind: RunKind::Sliding {
            velocity_m_per_s: velocity,
            static_time_s: static_time,
        },
        use_force: true,
    }
}

pub fn fit_stress(runs: &[CampaignRun], slope: bool) -> Result<FitReport, FitError> {
    let friction = InterfacialFit {
        law: InterfacialFriction::default(),
        fit_stress: true,
        fit_log_slope: slope,
    };
    fit_campaign(runs, &options(), &friction, &|| {})
}
