//! Synthetic measurements: the model's `a(t)` and `Ft(t)` plus seeded Gaussian
//! noise, for trying the fits and for their tests.
//!
//! The noise is white and Gaussian with a given standard deviation, drawn from a
//! ChaCha8 generator seeded by the caller, so a seed always gives the same file.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;

use crate::dynamics::protocol::{Protocol, ProtocolError};
use crate::dynamics::transient::IntegratorConfig;
use crate::interfacial::InterfacialFriction;
use crate::model::ContactModel;
use crate::physics::approximate::{approximate_friction_ratio, approximate_radius_ratio};
use crate::physics::circular::indentation_radius;
use crate::physics::parameters::{ContactSetup, ParameterError};

/// Seeded white Gaussian noise.
#[derive(Debug, Clone)]
pub struct Noise {
    rng: ChaCha8Rng,
}

impl Noise {
    /// A generator for `seed`.
    pub fn new(seed: u64) -> Self {
        Noise {
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// One draw with standard deviation `sigma` (0: exactly 0).
    pub fn draw(&mut self, sigma: f64) -> f64 {
        if sigma > 0.0 && sigma.is_finite() {
            Normal::new(0.0, sigma)
                .map(|d| d.sample(&mut self.rng))
                .unwrap_or(0.0)
        } else {
            0.0
        }
    }
}

/// One sample of a synthetic indentation (columns `t_s`, `a_m`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IndentationPoint {
    /// Time since the start of the record, s.
    pub t_s: f64,
    /// Measured contact radius, m.
    pub a_m: f64,
}

/// One sample of a synthetic sliding run (columns `t_sli_s`, `t_tot_s`, `a_m`, `ft_n`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SlidingPoint {
    /// Sliding time (negative during the static hold), s.
    pub t_sli_s: f64,
    /// Total contact time, s.
    pub t_tot_s: f64,
    /// Measured contact radius, m.
    pub a_m: f64,
    /// Measured friction force, N.
    pub ft_n: f64,
}

/// A noisy indentation `a(t) = a0 ā((t − t0)/τ)` (MODEL.md §5, P30) at `times_s`,
/// first contact at `time_offset_s`, noise of standard deviation `noise_m`.
pub fn synthetic_indentation(
    setup: &ContactSetup,
    times_s: &[f64],
    time_offset_s: f64,
    noise_m: f64,
    seed: u64,
) -> Vec<IndentationPoint> {
    let s = setup.scales();
    let mut noise = Noise::new(seed);
    times_s
        .iter()
        .map(|&t| {
            let tb = ((t - time_offset_s) / s.tau_s).max(0.0);
            let a = s.a0_m * indentation_radius(tb).unwrap_or(1.0);
            IndentationPoint {
                t_s: t,
                a_m: a + noise.draw(noise_m),
            }
        })
        .collect()
}

/// Gaussian measurement noise of synthetic data (standard deviations, SI) and the
/// seed of its generator (the same seed gives the same data on every machine).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeasurementNoise {
    /// On the contact radius, m.
    pub radius_m: f64,
    /// On the friction force, N.
    pub force_n: f64,
    /// Seed of the ChaCha generator.
    pub seed: u64,
}

/// The relaxation law P34 of a synthetic transient (MODEL.md §6), all SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelaxationLaw {
    /// Steady sliding radius `a_s`, m.
    pub steady_radius_m: f64,
    /// Relaxation time `τ_s`, s.
    pub relaxation_time_s: f64,
    /// Radius when sliding starts, `a_ini`, m.
    pub initial_radius_m: f64,
    /// Steady friction `F_s`, N.
    pub steady_force_n: f64,
}

/// A noisy sliding transient under the relaxation law P34 (MODEL.md §6):
/// `a = a_s ã(t/τ_s)` from `ã(0) = a_ini/a_s`, columns `t_sli_s`, `a_m`
/// (`t_tot_s` = `t_sli_s`, `ft_n = (a/a_s)^{9/2}` × `steady_force_n`, P38–P39,
/// with relative noise `noise_m / a_s`).
///
/// With a friction law of MODEL.md §11 and the velocity of the slide (`friction`),
/// the friction of a circular contact is `Ft = c F_s (a/a_s)^{9/2} + π a² τ_i(v)`,
/// `F_s` (`law.steady_force_n`) the poroelastic steady friction with prefactor 1;
/// refused when `τ_i(v) < 0`. The default law changes no bit.
pub fn synthetic_transient(
    law: &RelaxationLaw,
    times_s: &[f64],
    measurement: &MeasurementNoise,
    friction: Option<(&InterfacialFriction, f64)>,
) -> Result<Vec<SlidingPoint>, ProtocolError> {
    let (friction, velocity_m_per_s) = match friction {
        Some((law, v)) => {
            law.check_velocities(&[v])?;
            (*law, v)
        }
        None => (InterfacialFriction::default(), 0.0),
    };
    Ok(transient_inner(
        law,
        times_s,
        measurement,
        &friction,
        velocity_m_per_s,
    )?)
}

fn transient_inner(
    law: &RelaxationLaw,
    times_s: &[f64],
    measurement: &MeasurementNoise,
    friction: &InterfacialFriction,
    velocity_m_per_s: f64,
) -> Result<Vec<SlidingPoint>, ParameterError> {
    let a_s = crate::physics::parameters::positive("steady radius", law.steady_radius_m)?;
    let tau_s = crate::physics::parameters::positive("relaxation time", law.relaxation_time_s)?;
    let a_i = crate::physics::parameters::positive("initial radius", law.initial_radius_m)?;
    let (noise_m, force_noise_n, steady_force_n) = (
        measurement.radius_m,
        measurement.force_n,
        law.steady_force_n,
    );
    let mut noise = Noise::new(measurement.seed);
    Ok(times_s
        .iter()
        .map(|&t| {
            let at = approximate_radius_ratio(a_i / a_s, (t / tau_s).max(0.0)).unwrap_or(1.0);
            SlidingPoint {
                t_sli_s: t,
                t_tot_s: t,
                a_m: a_s * at + noise.draw(noise_m),
                ft_n: friction
                    .split(
                        steady_force_n * approximate_friction_ratio(at),
                        std::f64::consts::PI * (a_s * at).powi(2),
                        velocity_m_per_s,
                    )
                    .total_n
                    + noise.draw(force_noise_n),
            }
        })
        .collect())
}

/// A noisy static-then-slide run (MODEL.md §8) simulated with `model`: static time
/// `static_time_s`, then sliding at `velocity_m_per_s`, sampled at sliding times
/// `sliding_times_s` (negative values fall in the static hold); with a friction law
/// `Ft = c · Ft_poro + A τ_i(v)` of MODEL.md §11 where given (refused when
/// `τ_i(v) < 0`; the default law gives the same file as none).
pub fn synthetic_sliding(
    setup: &ContactSetup,
    model: &dyn ContactModel,
    (static_time_s, velocity_m_per_s): (f64, f64),
    sliding_times_s: &[f64],
    measurement: &MeasurementNoise,
    friction: Option<&InterfacialFriction>,
) -> Result<Vec<SlidingPoint>, ProtocolError> {
    let (noise_m, force_noise_n) = (measurement.radius_m, measurement.force_n);
    let last = sliding_times_s.last().copied().unwrap_or(0.0).max(1e-9);
    let protocol = Protocol::static_then_slide(*setup, static_time_s, velocity_m_per_s, last);
    let times: Vec<f64> = sliding_times_s.iter().map(|t| t + static_time_s).collect();
    let config = IntegratorConfig::default();
    let report = protocol.simulate(model, &times, &config, friction)?;
    let mut noise = Noise::new(measurement.seed);
    Ok(report
        .samples
        .iter()
        .map(|s| SlidingPoint {
            t_sli_s: s.t_tot_s - static_time_s,
            t_tot_s: s.t_tot_s,
            a_m: s.a_m + noise.draw(noise_m),
            ft_n: s.ft_n + noise.draw(force_noise_n),
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_data() {
        let setup = ContactSetup::paper_default();
        let t: Vec<f64> = (0..50).map(|i| i as f64).collect();
        let a = synthetic_indentation(&setup, &t, 0.0, 0.5e-6, 7);
        let b = synthetic_indentation(&setup, &t, 0.0, 0.5e-6, 7);
        let c = synthetic_indentation(&setup, &t, 0.0, 0.5e-6, 8);
        assert_eq!(a, b);
        assert_ne!(a, c);
        let clean = synthetic_indentation(&setup, &t, 0.0, 0.0, 7);
        let sd = (a
            .iter()
            .zip(&clean)
            .map(|(x, y)| (x.a_m - y.a_m).powi(2))
            .sum::<f64>()
            / 50.0)
            .sqrt();
        assert!((sd / 0.5e-6 - 1.0).abs() < 0.3, "{sd}");
        assert!((clean[49].a_m / 138e-6 - 1.0).abs() < 0.01);
    }
}
