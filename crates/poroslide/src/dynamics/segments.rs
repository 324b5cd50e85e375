//! A protocol's timed segments solved one after the other (MODEL.md §8): the reduced
//! radius at the samples of each segment from the integrator's dense output, and the
//! contact states there (a grid of solved states for long
//! segments), handed on as solved segments. [`Protocol::simulate`] builds its printed samples from them;
//! [`Protocol::model_series`] takes only the radius, friction and area that a fit
//! compares with data, without a per-sample record or decimal.

use serde::Serialize;

use crate::dynamics::protocol::{push_once, Protocol, ProtocolError, SolvedSegment};
use crate::dynamics::sampling::sample_states;
use crate::dynamics::transient::{evolve, Evolution, IntegrationStats, IntegratorConfig};
use crate::model::{ContactModel, ModelError};
use crate::physics::derived;
use crate::physics::parameters::{ContactSetup, Scales, THIN_FILM_LIMIT};

/// What [`Protocol::solve_segments`] calls with each solved segment and the
/// warnings so far.
pub(crate) type SegmentVisitor<'v> =
    dyn FnMut(&SolvedSegment, &mut Vec<String>) -> Result<(), ProtocolError> + 'v;

/// What a fit compares with data at each sample time of a protocol (SI): the model's
/// radius, its poroelastic friction (no interfacial law: MODEL.md §11 adds it
/// linearly) and its contact area. The same numbers, bit for bit, as the
/// `a_m`, `ft_n` and `contact_area_m2` of [`Protocol::simulate`]'s samples without a
/// friction law.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ModelSeries {
    /// Contact radius `a`, m.
    pub a_m: Vec<f64>,
    /// Poroelastic friction force `Ft`, N.
    pub ft_n: Vec<f64>,
    /// Contact area `A` of the model (MODEL.md §7), m².
    pub contact_area_m2: Vec<f64>,
}

impl Protocol {
    /// Solve the segments in order at the sample times `times_s` (checked by the
    /// caller), calling `each` with every timed segment's solution and the warnings
    /// so far; with `warn`, each segment's warnings of the model's assumptions are
    /// added first (each once). Returns the integration counters and the warnings.
    pub(crate) fn solve_segments(
        &self,
        model: &dyn ContactModel,
        times_s: &[f64],
        config: &IntegratorConfig,
        warn: bool,
        each: &mut SegmentVisitor,
    ) -> Result<(IntegrationStats, Vec<String>), ProtocolError> {
        let mut total = IntegrationStats::default();
        let mut warnings = Vec::new();
        let mut setup = self.setup;
        let mut radius = self.initial_radius_m;
        let mut start = 0.0;
        let mut next_sample = 0;
        let last_timed = self
            .segments
            .iter()
            .rposition(|s| s.duration_s > 0.0)
            .expect("validated: one segment has a duration");
        let mut offsets = Vec::new();
        for (index, segment) in self.segments.iter().enumerate() {
            if let Some(load) = segment.load_n {
                setup = setup.with_load(load)?;
            }
            let scales: Scales = setup.scales();
            let pe0 = scales.peclet(segment.velocity_m_per_s);
            if warn {
                for w in segment_warnings(model, &setup, &scales, pe0) {
                    push_once(&mut warnings, w);
                }
            }
            let model_error = |source: ModelError| ProtocolError::Model {
                segment: index,
                start_s: start,
                pe0,
                source,
            };
            if segment.duration_s <= 0.0 {
                continue;
            }
            let end = start + segment.duration_s;
            let abar_start = radius / scales.a0_m;
            // samples in [start, end), and the final end in the last timed segment
            offsets.clear();
            let first_sample = next_sample;
            while next_sample < times_s.len() {
                let t = times_s[next_sample];
                let inside = t < end || (index == last_timed);
                if !inside {
                    break;
                }
                // clamp: `t − start` may exceed the duration by rounding at the end
                offsets.push(
                    ((t - start) / scales.tau_s).clamp(0.0, segment.duration_s / scales.tau_s),
                );
                next_sample += 1;
            }
            offsets.push(segment.duration_s / scales.tau_s);
            let Evolution { abar: abars, stats } =
                evolve(model, abar_start, pe0, &offsets, config).map_err(model_error)?;
            total += stats;
            let samples = &abars[..abars.len() - 1];
            let states = sample_states(model, samples, pe0, config).map_err(model_error)?;
            let solved = SolvedSegment {
                index,
                segment,
                setup,
                scales,
                pe0,
                start_s: start,
                first_sample,
                abar_start,
                radius_start_m: radius,
                abars: samples,
                states: &states,
            };
            each(&solved, &mut warnings)?;
            radius = abars[abars.len() - 1] * scales.a0_m;
            start = end;
        }
        Ok((total, warnings))
    }

    /// The model's radius, poroelastic friction and contact area at the increasing
    /// `times_s` (s, within the protocol): [`Protocol::simulate`]'s numbers without
    /// its per-sample records, warnings and transient summaries, for fits that
    /// evaluate a model at every row of a long record many times.
    pub fn model_series(
        &self,
        model: &dyn ContactModel,
        times_s: &[f64],
        config: &IntegratorConfig,
    ) -> Result<ModelSeries, ProtocolError> {
        self.validate()?;
        crate::dynamics::protocol::check_sample_times(times_s, self.total_duration_s())?;
        let mut series = ModelSeries {
            a_m: Vec::with_capacity(times_s.len()),
            ft_n: Vec::with_capacity(times_s.len()),
            contact_area_m2: Vec::with_capacity(times_s.len()),
        };
        self.solve_segments(model, times_s, config, false, &mut |solved, _| {
            let (a0, load) = (solved.scales.a0_m, solved.setup.load_n());
            for (abar, state) in solved.abars.iter().zip(solved.states) {
                series.a_m.push(abar * a0);
                series.ft_n.push(state.ft_over_f * load);
                series
                    .contact_area_m2
                    .push(derived::contact_area_m2(state.area_ratio, a0));
            }
            Ok(())
        })?;
        Ok(series)
    }
}

/// What a segment at `pe0` on `setup` warns of: a film not thin against the contact,
/// the regime where the paper observed cavitation, and the model's own validity.
fn segment_warnings(
    model: &dyn ContactModel,
    setup: &ContactSetup,
    scales: &Scales,
    pe0: f64,
) -> Vec<String> {
    let mut warnings = Vec::new();
    let thinness = setup.film().thickness_m() / scales.a0_m;
    if thinness > THIN_FILM_LIMIT {
        warnings.push(format!(
            "the film is not thin compared to the contact: e0/a0 = {thinness:.3} > {THIN_FILM_LIMIT} at F = {} N",
            setup.load_n()
        ));
    }
    // the tension of the steady state the segment slides towards
    warnings.extend(crate::model::steady_cavitation_warning(
        model,
        pe0,
        Some(scales.pressure_scale_pa),
    ));
    warnings.extend(model.validity_warning(pe0));
    warnings
}

#[cfg(test)]
mod tests {
    use crate::dynamics::protocol::Protocol;
    use crate::dynamics::transient::IntegratorConfig;
    use crate::numerical::NumericalModel;
    use crate::physics::parameters::ContactSetup;
    use crate::NumericalConfig;

    /// A fit's series are the printed samples' numbers bit for bit, for a long
    /// segment (states interpolated on a grid) as for a short one.
    #[test]
    fn model_series_are_the_samples_numbers() {
        let model = NumericalModel::new(NumericalConfig::default()).unwrap();
        let protocol = Protocol::static_then_slide(ContactSetup::paper_default(), 5.0, 45e-6, 60.0);
        for points in [41, 3000] {
            let times = Protocol::uniform_times(5.0, 65.0, points);
            let config = IntegratorConfig::default();
            let report = protocol.simulate(&model, &times, &config, None).unwrap();
            let series = protocol.model_series(&model, &times, &config).unwrap();
            assert_eq!(series.a_m.len(), points);
            for (k, s) in report.samples.iter().enumerate() {
                assert_eq!(s.a_m.to_bits(), series.a_m[k].to_bits());
                assert_eq!(s.ft_n.to_bits(), series.ft_n[k].to_bits());
                assert_eq!(
                    s.contact_area_m2.to_bits(),
                    series.contact_area_m2[k].to_bits()
                );
            }
        }
    }
}
