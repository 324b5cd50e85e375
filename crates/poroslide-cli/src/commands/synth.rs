//! `poroslide synth ...`: synthetic noisy data from the model (indentation law,
//! sliding with any contact model, relaxation law P34; MODEL.md sections 5-7), for trying
//! the fits.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::common::{build_model, check_friction};
use crate::args::{self, FrictionArgs, ModelChoice, SetupArgs, SolverArgs};
use crate::output::{open_output, si, write_csv};
use poroslide::{
    synthetic::synthetic_indentation, synthetic::synthetic_sliding, synthetic::synthetic_transient,
    synthetic::MeasurementNoise, synthetic::RelaxationLaw, Protocol,
};

/// Write synthetic noisy data from the model.
#[derive(Debug, Args)]
pub struct SynthCommand {
    #[command(subcommand)]
    kind: SynthKind,
}

#[derive(Debug, Subcommand)]
enum SynthKind {
    /// A static indentation a(t) (columns t_s, a_m) under the indentation law, plus noise.
    Indentation {
        #[command(flatten)]
        setup: SetupArgs,
        /// Duration of the record.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "60s", allow_hyphen_values = true)]
        duration: f64,
        /// Number of samples (uniform, from duration/points to duration).
        #[arg(long, value_parser = args::points, default_value = "200", allow_hyphen_values = true)]
        points: usize,
        /// Instant of first contact within the record.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "0s", allow_hyphen_values = true)]
        time_offset: f64,
        #[command(flatten)]
        noise: NoiseArgs,
    },
    /// A static-then-slide run (columns t_sli_s, t_tot_s, a_m, ft_n) with any contact model (the numerical one by default), plus noise.
    Sliding {
        #[command(flatten)]
        setup: SetupArgs,
        /// Contact model.
        #[arg(long, value_enum, default_value = "auto")]
        model: ModelChoice,
        /// Steady sliding radius a_s for --model approx (e.g. the measured 128um); default: the numerical model's.
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        steady_radius: Option<f64>,
        /// Sliding velocity v.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "45um/s", allow_hyphen_values = true)]
        velocity: f64,
        /// Static contact time before sliding.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "5s", allow_hyphen_values = true)]
        static_time: f64,
        /// Sliding duration (samples from 0 to this).
        #[arg(long, value_parser = crate::args::Ranged, default_value = "60s", allow_hyphen_values = true)]
        duration: f64,
        /// Number of samples, both ends included.
        #[arg(long, value_parser = args::points, default_value = "200", allow_hyphen_values = true)]
        points: usize,
        /// Standard deviation of the friction noise.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "0N", allow_hyphen_values = true)]
        force_noise: f64,
        #[command(flatten)]
        friction: FrictionArgs,
        #[command(flatten)]
        solver: SolverArgs,
        #[command(flatten)]
        noise: NoiseArgs,
    },
    /// A sliding transient under the relaxation law P34 (columns t_sli_s, t_tot_s, a_m, ft_n = F_s (a/a_s)^(9/2)).
    Transient {
        /// Steady radius a_s.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "128um", allow_hyphen_values = true)]
        steady_radius: f64,
        /// Relaxation time τ_s.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "7s", allow_hyphen_values = true)]
        relaxation_time: f64,
        /// Initial radius a_ini (below a_s: undershoot; above: overshoot).
        #[arg(long = "initial-radius", id = "start_radius", value_parser = crate::args::Ranged, default_value = "110um", allow_hyphen_values = true)]
        initial_radius: f64,
        /// Steady friction F_s.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "30mN", allow_hyphen_values = true)]
        steady_force: f64,
        /// Duration (samples from 0 to this).
        #[arg(long, value_parser = crate::args::Ranged, default_value = "40s", allow_hyphen_values = true)]
        duration: f64,
        /// Number of samples, both ends included.
        #[arg(long, value_parser = args::points, default_value = "200", allow_hyphen_values = true)]
        points: usize,
        /// Standard deviation of the friction noise.
        #[arg(long, value_parser = crate::args::Ranged, default_value = "0N", allow_hyphen_values = true)]
        force_noise: f64,
        /// Sliding velocity, for the interfacial stress τ_i(v) (needed with --interfacial-log-slope; default v_ref).
        #[arg(long, value_parser = crate::args::Ranged, allow_hyphen_values = true)]
        velocity: Option<f64>,
        /// With the friction law: Ft = c F_s (a/a_s)^(9/2) + π a² τ_i(v), F_s the poroelastic part.
        #[command(flatten)]
        friction: FrictionArgs,
        #[command(flatten)]
        noise: NoiseArgs,
    },
}

/// Noise, seed and destination of synthetic data.
#[derive(Debug, Clone, Args)]
pub struct NoiseArgs {
    /// Standard deviation of the contact-radius noise (white, Gaussian).
    #[arg(long, value_parser = crate::args::Ranged, default_value = "0.5um", allow_hyphen_values = true)]
    noise: f64,
    /// Seed of the noise generator.
    #[arg(long, value_parser = crate::args::seed, default_value = "7", allow_hyphen_values = true)]
    seed: u64,
    /// Write the CSV to this file instead of standard output.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

/// The `#` line recording the friction law's truth (MODEL.md §11).
fn truth_of_law(l: &poroslide::InterfacialFriction) -> String {
    format!(
        "truth (friction law, MODEL.md section 11): c = {:.6e}, tau_0 = {:.6e} Pa, beta = {:.6e} Pa, v_ref = {:.6e} m/s",
        l.prefactor, l.stress_pa, l.log_slope_pa, l.reference_velocity_m_per_s
    )
}

/// Run `poroslide synth ...`.
pub fn run(command: SynthCommand) -> anyhow::Result<()> {
    match command.kind {
        SynthKind::Indentation {
            setup,
            duration,
            points,
            time_offset,
            noise,
        } => {
            let (setup, label) = setup.setup()?;
            let times: Vec<f64> = (1..=points)
                .map(|i| duration * i as f64 / points as f64)
                .collect();
            let rows = synthetic_indentation(&setup, &times, time_offset, noise.noise, noise.seed);
            let s = setup.scales();
            let comments = vec![
                format!("poroslide synth indentation: film {label}, e0 = {}, R = {}, F = {}", si(setup.film().thickness_m(), "m"), si(setup.radius_m(), "m"), si(setup.load_n(), "N")),
                format!("truth: a0 = {:.6e} m, tau = {:.6e} s, E = {:.6e} Pa, kappa = {:.6e} m^4/(N s), first contact at t = {} s", s.a0_m, s.tau_s, setup.film().modulus_pa(), setup.film().mobility_m4_per_n_s(), time_offset),
                format!("noise: sd {} m on a, seed {}", noise.noise, noise.seed),
            ];
            let mut out = open_output(noise.out.as_deref())?;
            write_csv(&mut *out, &comments, &rows)
        }
        SynthKind::Sliding {
            setup: setup_args,
            model,
            steady_radius,
            velocity,
            static_time,
            duration,
            points,
            force_noise,
            friction,
            solver,
            noise,
        } => {
            let (setup, label) = setup_args.setup()?;
            setup_args.check_sliding(&setup, velocity, None)?;
            let model = build_model(model, steady_radius, &setup, &solver)?;
            let times = Protocol::uniform_times(0.0, duration, points);
            let law = friction.law()?;
            check_friction(law.as_ref(), &[velocity])?;
            let rows = synthetic_sliding(
                &setup,
                model.as_ref(),
                (static_time, velocity),
                &times,
                &MeasurementNoise {
                    radius_m: noise.noise,
                    force_n: force_noise,
                    seed: noise.seed,
                },
                law.as_ref(),
            )?;
            let s = setup.scales();
            let mut comments = vec![
                format!("poroslide synth sliding: model {}, film {label}, e0 = {}, R = {}, F = {}, v = {}/s, t_sta = {} s", model.name(), si(setup.film().thickness_m(), "m"), si(setup.radius_m(), "m"), si(setup.load_n(), "N"), si(velocity, "m"), static_time),
                format!("truth: E = {:.6e} Pa, kappa = {:.6e} m^4/(N s), a0 = {:.6e} m, tau = {:.6e} s, Pe0 = {:.4}", setup.film().modulus_pa(), setup.film().mobility_m4_per_n_s(), s.a0_m, s.tau_s, s.peclet(velocity)),
                format!("noise: sd {} m on a, {} N on Ft, seed {}", noise.noise, force_noise, noise.seed),
            ];
            comments.extend(law.as_ref().map(truth_of_law));
            let mut out = open_output(noise.out.as_deref())?;
            write_csv(&mut *out, &comments, &rows)
        }
        SynthKind::Transient {
            steady_radius,
            relaxation_time,
            initial_radius,
            steady_force,
            duration,
            points,
            force_noise,
            velocity,
            friction,
            noise,
        } => {
            let times = Protocol::uniform_times(0.0, duration, points);
            let law = friction.law()?;
            let v = match (velocity, &law) {
                (Some(v), _) => v,
                (None, Some(l)) if l.log_slope_pa != 0.0 => {
                    anyhow::bail!("--interfacial-log-slope needs --velocity (tau_i depends on v)")
                }
                (None, l) => l.unwrap_or_default().reference_velocity_m_per_s,
            };
            check_friction(law.as_ref(), &[v])?;
            let law_or_default = law.unwrap_or_default();
            let rows = synthetic_transient(
                &RelaxationLaw {
                    steady_radius_m: steady_radius,
                    relaxation_time_s: relaxation_time,
                    initial_radius_m: initial_radius,
                    steady_force_n: steady_force,
                },
                &times,
                &MeasurementNoise {
                    radius_m: noise.noise,
                    force_n: force_noise,
                    seed: noise.seed,
                },
                Some((&law_or_default, v)),
            )?;
            let mut comments = vec![
                "poroslide synth transient: relaxation law P34 (MODEL.md section 6), Ft = F_s (a/a_s)^(9/2)".to_string(),
                format!("truth: a_s = {steady_radius:.6e} m, tau_s = {relaxation_time:.6e} s, a_ini = {initial_radius:.6e} m, F_s = {steady_force:.6e} N"),
                format!("noise: sd {} m on a, {} N on Ft, seed {}", noise.noise, force_noise, noise.seed),
            ];
            if let Some(l) = &law {
                comments.push(truth_of_law(l));
                comments.push(format!("interfacial term of a circle: pi a^2 tau_i(v) at v = {v:.6e} m/s; F_s is the poroelastic part"));
            }
            let mut out = open_output(noise.out.as_deref())?;
            write_csv(&mut *out, &comments, &rows)
        }
    }
}
