//! The contacts a synthetic stack shows: a simulated indentation or static-then-slide
//! run sampled at the frames' times, with the contact line of the SI (MODEL.md §7) or
//! free (§10) model. What `poroslide images synth` and Python's `synth_images` render.

use thiserror::Error;

use super::synth::{ContactLine, SeriesPoint};
use crate::{
    dynamics::protocol::Segment, dynamics::protocol::SlideStart,
    dynamics::transient::IntegratorConfig, free::ContourLine, free::FreeError, free::FreeModel,
    model::CircularModel, ContactModel, ContactSetup, FreeConfig, ModelError, ModelSpec,
    NumericalConfig, Protocol, ProtocolError, SlideExperiment,
};

/// The contact line while sliding, and the model that moves the contact.
#[derive(Debug, Clone, PartialEq)]
pub enum LineModel {
    /// The SI's shape: circular front, elliptical rear of semi-axis `ζa` (§7).
    Si(NumericalConfig),
    /// The free contact line of largest admissible area (§10), sampled at 1° steps.
    Free(FreeConfig),
}

/// The experiment a synthetic stack records.
#[derive(Debug, Clone, PartialEq)]
pub enum SynthRun {
    /// A static indentation from first contact; frame `i = 1..N` at `duration_s · i/N`.
    Indentation { duration_s: f64 },
    /// Sliding at `velocity_m_per_s` after `start`, for `duration_s`; frames uniform
    /// from the onset of sliding (`t = 0`) to `duration_s`.
    Sliding {
        velocity_m_per_s: f64,
        start: SlideStart,
        duration_s: f64,
        line: LineModel,
    },
}

/// The simulated record: one point per frame, and what the simulation warned about.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatedRecord {
    /// Time (indentation: since first contact; sliding: since its onset), front
    /// radius and contact line of every frame.
    pub points: Vec<SeriesPoint>,
    /// The static time before sliding (the equivalent one from an initial radius),
    /// s; `None` for an indentation.
    pub static_time_s: Option<f64>,
    /// The simulation's warnings.
    pub warnings: Vec<String>,
}

/// The experiment could not be simulated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimulationError {
    /// The protocol is invalid or the model failed during it.
    #[error(transparent)]
    Protocol(#[from] ProtocolError),
    /// The contact model could not be built.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The free contact line of a frame could not be found.
    #[error("the free contact line at abar = {abar}, Pe0 = {pe0}: {source}")]
    FreeLine {
        abar: f64,
        pe0: f64,
        #[source]
        source: FreeError,
    },
}

impl SynthRun {
    /// Simulate the run on `setup` at `frames` frames (≥ 2), with the default
    /// integrator.
    pub fn simulate(
        &self,
        setup: &ContactSetup,
        frames: usize,
    ) -> Result<SimulatedRecord, SimulationError> {
        let config = IntegratorConfig::default();
        let (velocity_m_per_s, start, duration_s, line) = match self {
            SynthRun::Indentation { duration_s } => {
                let protocol = Protocol {
                    setup: *setup,
                    initial_radius_m: 0.0,
                    segments: vec![Segment::hold(*duration_s)],
                };
                let times: Vec<f64> = (1..=frames)
                    .map(|i| duration_s * i as f64 / frames as f64)
                    .collect();
                let report = protocol.simulate(&CircularModel, &times, &config, None)?;
                let points = report
                    .samples
                    .iter()
                    .map(|s| SeriesPoint {
                        t_s: s.t_tot_s,
                        a_m: s.a_m,
                        line: ContactLine::Circle,
                    })
                    .collect();
                return Ok(SimulatedRecord {
                    points,
                    static_time_s: None,
                    warnings: report.warnings,
                });
            }
            SynthRun::Sliding {
                velocity_m_per_s,
                start,
                duration_s,
                line,
            } => (*velocity_m_per_s, *start, *duration_s, line),
        };
        let experiment = SlideExperiment::new(*setup, start, velocity_m_per_s, duration_s)?;
        let (spec, free) = match line {
            LineModel::Si(c) => (ModelSpec::Si(c.clone()), None),
            LineModel::Free(c) => (
                ModelSpec::Free(c.clone()),
                Some(FreeModel::new(c.clone()).map_err(ModelError::from)?),
            ),
        };
        let model: std::sync::Arc<dyn ContactModel> = spec.build()?;
        let report = experiment.simulate(model.as_ref(), frames, &config, None)?;
        let points = report
            .samples
            .iter()
            .map(|s| {
                let line = match &free {
                    Some(m) if s.pe0 > 0.0 => {
                        let state =
                            m.rate(s.abar, s.pe0)
                                .map_err(|source| SimulationError::FreeLine {
                                    abar: s.abar,
                                    pe0: s.pe0,
                                    source,
                                })?;
                        let line = state.line.unwrap_or_else(ContourLine::circle);
                        ContactLine::from_contour(&line, 181)
                    }
                    _ if s.zeta < 1.0 => ContactLine::Ellipse { zeta: s.zeta },
                    _ => ContactLine::Circle,
                };
                Ok(SeriesPoint {
                    t_s: s.t_sli_s,
                    a_m: s.a_m,
                    line,
                })
            })
            .collect::<Result<Vec<_>, SimulationError>>()?;
        Ok(SimulatedRecord {
            points,
            static_time_s: Some(experiment.static_time_s),
            warnings: report.warnings,
        })
    }
}
