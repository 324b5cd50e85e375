//! Protocols (MODEL.md section 8): a sequence of holds, slides and load changes
//! applied to one contact, and the time series of `a(t)` and `Ft(t)` it produces.
//!
//! Within a segment the load `F` and velocity `v` are constant, so the reduced law
//! `dā/dt̄ = f(ā; Pe0)` of the model applies with that load's `a0` and `τ`. The
//! dimensional radius is continuous across segments; when the load changes, `ā`
//! jumps because `a0(F)` does (MODEL.md section 8, "general protocols").

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::dynamics::sampling::SampleState;
use crate::dynamics::transient::{IntegrationStats, IntegratorConfig};
use crate::interfacial::{InterfacialError, InterfacialFriction};
use crate::model::{ContactModel, ContactState, ModelError};
use crate::physics::approximate::relaxation_time;
use crate::physics::circular::indentation_time;
use crate::physics::derived;
use crate::physics::parameters::{positive, ContactSetup, ParameterError, Scales};

/// A protocol that cannot be run.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ProtocolError {
    /// A physical parameter is invalid.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The protocol itself is malformed.
    #[error("segment {segment}: {message}")]
    Segment { segment: usize, message: String },
    /// The interfacial friction law is invalid for this protocol (MODEL.md §11).
    #[error(transparent)]
    Interfacial(#[from] InterfacialError),
    /// The protocol has no segment of positive duration.
    #[error("the protocol has no segment of positive duration")]
    Empty,
    /// Sample times outside the protocol or not increasing.
    #[error("sample times must be finite, increasing and within [0, {total_s}] s")]
    SampleTimes { total_s: f64 },
    /// The model failed during a segment.
    #[error("segment {segment} (from t = {start_s} s, Pe0 = {pe0:.4}): {source}")]
    Model {
        segment: usize,
        start_s: f64,
        pe0: f64,
        source: ModelError,
    },
}

/// What a segment does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SegmentKind {
    /// Static contact (`v = 0`).
    Hold,
    /// Sliding at constant velocity.
    Slide,
    /// An instantaneous change of the normal load.
    Load,
}

/// One step of a protocol. `load_n`, when given, is the load from the start of the
/// segment on; otherwise the previous load is kept.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// What it does.
    pub kind: SegmentKind,
    /// Duration, seconds (0 for a load step).
    pub duration_s: f64,
    /// Sliding velocity, m/s (0 for a hold).
    pub velocity_m_per_s: f64,
    /// New normal load, newtons.
    pub load_n: Option<f64>,
}

impl Segment {
    /// Static contact for `duration_s`.
    pub fn hold(duration_s: f64) -> Self {
        Segment {
            kind: SegmentKind::Hold,
            duration_s,
            velocity_m_per_s: 0.0,
            load_n: None,
        }
    }
    /// Sliding at `velocity_m_per_s` for `duration_s`.
    pub fn slide(duration_s: f64, velocity_m_per_s: f64) -> Self {
        Segment {
            kind: SegmentKind::Slide,
            duration_s,
            velocity_m_per_s,
            load_n: None,
        }
    }
    /// Instantaneous change of the load to `load_n`.
    pub fn load_step(load_n: f64) -> Self {
        Segment {
            kind: SegmentKind::Load,
            duration_s: 0.0,
            velocity_m_per_s: 0.0,
            load_n: Some(load_n),
        }
    }
    /// The same segment, starting with load `load_n`.
    pub fn with_load(mut self, load_n: f64) -> Self {
        self.load_n = Some(load_n);
        self
    }
}

/// One timed segment as solved: what the outputs of its samples are built from.
pub(crate) struct SolvedSegment<'a> {
    /// Index of the segment in the protocol.
    pub(crate) index: usize,
    pub(crate) segment: &'a Segment,
    /// Film, probe and the load of this segment.
    pub(crate) setup: ContactSetup,
    pub(crate) scales: Scales,
    pub(crate) pe0: f64,
    /// Time at the segment's start, s.
    pub(crate) start_s: f64,
    /// Index of the segment's first sample in the sample times.
    pub(crate) first_sample: usize,
    /// `ā` and the radius (m) at the segment's start.
    pub(crate) abar_start: f64,
    pub(crate) radius_start_m: f64,
    /// `ā` at the segment's samples.
    pub(crate) abars: &'a [f64],
    /// The contact states at those samples.
    pub(crate) states: &'a [SampleState],
}

/// A sequence of segments applied to one contact from a given initial radius.
/// Deserialization reads a serialized protocol back as it was (the setup is
/// validated, the segments are not: [`Protocol::validate`] checks them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Protocol {
    /// Film, probe and initial load.
    pub setup: ContactSetup,
    /// Contact radius at `t = 0`, metres (0: first contact).
    pub initial_radius_m: f64,
    /// The segments, in order.
    pub segments: Vec<Segment>,
}

/// One row of a simulated time series (SI units, reduced quantities named as such).
/// Its `Default` (zeros, no friction-law parts) serves to list the columns.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Sliding time `t_sli = t_tot − t_sta` (negative before sliding starts), s.
    pub t_sli_s: f64,
    /// Total contact time `t_tot` since the protocol started, s.
    pub t_tot_s: f64,
    /// Contact radius `a`, m.
    pub a_m: f64,
    /// `ā = a/a0(F)`.
    pub abar: f64,
    /// Friction force `Ft`, N (with an interfacial friction law, MODEL.md §11, the
    /// whole `c · Ft_poro + A τ_i`).
    pub ft_n: f64,
    /// With an interfacial friction law ([`Protocol::simulate`]): its
    /// poroelastic part `c · Ft_poro`, N; absent (and not serialized) otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ft_poro_n: Option<f64>,
    /// With an interfacial friction law: its interfacial part `A τ_i(v)`, N.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ft_interfacial_n: Option<f64>,
    /// `Ft/F`.
    pub ft_over_f: f64,
    /// Péclet number `Pe0 = τ v/a0` of the current segment.
    pub pe0: f64,
    /// Rear semi-axis ratio ζ of the contact (1: circle).
    pub zeta: f64,
    /// Lift force normalized by `2F/π`.
    pub lift: f64,
    /// Elastic load normalized by `2F/π`.
    pub elastic_load: f64,
    /// Index of the segment.
    pub segment: usize,
    /// Normal load, N.
    pub load_n: f64,
    /// Sliding velocity, m/s.
    pub velocity_m_per_s: f64,
    /// The actual contact area `A` of the model (MODEL.md §7, §11), m² (not
    /// serialized: the outputs keep their columns).
    #[serde(skip)]
    pub contact_area_m2: f64,
}

/// `value`, the result of adding, subtracting or interpolating times of magnitude
/// up to `scale`, as the shortest decimal within the representation error of those
/// times (ε max(`scale`, |`value`|), about one unit in the last place): the residue
/// goes (`20 − 7.6` gives `12.4`, not `12.399999999999999`), so times print as the
/// user wrote them. Callers pass an operand that needs no arithmetic unchanged. Pure.
fn decimal(value: f64, scale: f64) -> f64 {
    if value == 0.0 || !value.is_finite() || !(scale.is_finite() && scale > 0.0) {
        return value;
    }
    let tolerance = f64::EPSILON * scale.max(value.abs());
    // A d-digit rounding by scaling is within a few ulps of the correctly rounded
    // decimal; below 15 digits half a unit of the last digit is ≥ 50 ulps, so a
    // scaled candidate farther than this from `value` rules the exact one out
    // without formatting it (a sample time costs one format instead of up to 16).
    let margin = tolerance + 16.0 * f64::EPSILON * value.abs();
    let exponent = value.abs().log10().floor() as i32;
    for digits in 1..17 {
        if digits < 15 {
            let shift = digits - 1 - exponent;
            let power = 10f64.powi(shift.abs());
            let scaled = if shift >= 0 {
                (value * power).round() / power
            } else {
                (value / power).round() * power
            };
            if scaled.is_finite() && (scaled - value).abs() > margin {
                continue;
            }
        }
        let candidate: f64 = format!("{value:.*e}", (digits - 1) as usize)
            .parse()
            .unwrap_or(value);
        if (candidate - value).abs() <= tolerance {
            return candidate;
        }
    }
    value
}

/// Relative excess of the initial over the steady friction above which an overshoot
/// is reported as a friction peak ([`Transient::significant_peak`]): 1 %.
pub const PEAK_THRESHOLD: f64 = 0.01;

/// Whether a sliding transient rises or falls to its steady state (MODEL.md §6, §8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TransientKind {
    /// `a_ini < a_s`: monotonic rise, no friction peak.
    Undershoot,
    /// `a_ini > a_s`: a static friction peak.
    Overshoot,
    /// `a_ini = a_s` to 1e-9.
    Steady,
}

/// Summary of one sliding segment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Transient {
    /// Index of the segment.
    pub segment: usize,
    /// Péclet number `Pe0`.
    pub pe0: f64,
    /// Contact radius when sliding starts, m.
    pub initial_radius_m: f64,
    /// Steady sliding radius of the model, m.
    pub steady_radius_m: f64,
    /// Undershoot or overshoot.
    pub kind: TransientKind,
    /// Steady friction `Ft/F` of the model.
    pub steady_friction_ratio: f64,
    /// Friction at the start of sliding over the steady friction (> 1: a peak).
    pub initial_over_steady_friction: f64,
    /// Whether the start of sliding is a friction peak worth the name: an overshoot
    /// whose initial friction exceeds the steady one by more than [`PEAK_THRESHOLD`]
    /// (a 1.001× "peak" is within any measurement's noise).
    pub significant_peak: bool,
    /// Reduced relaxation time `τ_s/τ = ā_s²` of the approximate law P34.
    pub relaxation_time_s: f64,
}

/// The result of simulating a protocol.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProtocolReport {
    /// Model that produced it.
    pub model: String,
    /// What was simulated: film, probe, initial load, initial radius and segments
    /// (so that a saved report says what it is the answer to).
    pub protocol: Protocol,
    /// Scales `a0`, `τ`, pressure of the initial load (MODEL.md §3).
    pub scales: Scales,
    /// The time series.
    pub samples: Vec<Sample>,
    /// One summary per sliding segment.
    pub transients: Vec<Transient>,
    /// Where the inputs leave the model's assumptions.
    pub warnings: Vec<String>,
    /// Integration counters.
    pub stats: IntegrationStats,
}

impl Protocol {
    /// The paper's experiment: indentation from first contact for `static_time_s`,
    /// then sliding at `velocity_m_per_s` for `sliding_duration_s`.
    pub fn static_then_slide(
        setup: ContactSetup,
        static_time_s: f64,
        velocity_m_per_s: f64,
        sliding_duration_s: f64,
    ) -> Self {
        let mut segments = Vec::new();
        if static_time_s > 0.0 {
            segments.push(Segment::hold(static_time_s));
        }
        segments.push(Segment::slide(sliding_duration_s, velocity_m_per_s));
        Protocol {
            setup,
            initial_radius_m: 0.0,
            segments,
        }
    }

    /// Total duration, seconds.
    pub fn total_duration_s(&self) -> f64 {
        self.segments.iter().map(|s| s.duration_s).sum()
    }

    /// Start time of the first sliding segment (the static time `t_sta`), seconds.
    pub fn sliding_start_s(&self) -> Option<f64> {
        let mut t = 0.0;
        for s in &self.segments {
            if s.kind == SegmentKind::Slide && s.velocity_m_per_s > 0.0 {
                return Some(t);
            }
            t += s.duration_s;
        }
        None
    }

    /// Check every segment: durations ≥ 0 (> 0 for holds and slides), velocities
    /// ≥ 0 (> 0 for slides), loads > 0, all finite.
    pub fn validate(&self) -> Result<(), ProtocolError> {
        ContactSetup::new(
            self.setup.film(),
            self.setup.radius_m(),
            self.setup.load_n(),
        )?;
        if !(self.initial_radius_m.is_finite() && self.initial_radius_m >= 0.0) {
            return Err(ProtocolError::Segment {
                segment: 0,
                message: format!("initial radius must be >= 0, got {}", self.initial_radius_m),
            });
        }
        for (i, s) in self.segments.iter().enumerate() {
            let bad = |message: String| ProtocolError::Segment {
                segment: i,
                message,
            };
            match s.kind {
                SegmentKind::Load => {
                    if s.load_n.is_none() {
                        return Err(bad("a load step needs a load".into()));
                    }
                }
                SegmentKind::Hold | SegmentKind::Slide => {
                    if !(s.duration_s.is_finite() && s.duration_s > 0.0) {
                        return Err(bad(format!("duration must be > 0 s, got {}", s.duration_s)));
                    }
                }
            }
            if s.kind == SegmentKind::Slide
                && !(s.velocity_m_per_s.is_finite() && s.velocity_m_per_s > 0.0)
            {
                return Err(bad(format!(
                    "sliding velocity must be > 0 m/s, got {}",
                    s.velocity_m_per_s
                )));
            }
            if let Some(load) = s.load_n {
                positive("load", load).map_err(|e| bad(e.to_string()))?;
            }
        }
        if self.total_duration_s() <= 0.0 {
            return Err(ProtocolError::Empty);
        }
        Ok(())
    }

    /// `points ≥ 2` times spread uniformly over `[start_s, end_s]`, both ends included
    /// (the values of `numpy.linspace`).
    pub fn uniform_times(start_s: f64, end_s: f64, points: usize) -> Vec<f64> {
        let n = points.max(2);
        (0..n)
            .map(|i| {
                if i == n - 1 {
                    end_s
                } else {
                    start_s + (end_s - start_s) * i as f64 / (n - 1) as f64
                }
            })
            .collect()
    }

    /// Sample times for the whole protocol: `points ≥ 2` uniform times over
    /// `[0, total duration]` and, in their order, the start of every segment, so that
    /// the state at each boundary — the onset of sliding, where the friction peak
    /// is, above all — is sampled at its true height and not somewhere between two
    /// uniform samples. A uniform time closer than 1e-9 of the total to a
    /// boundary is replaced by the boundary. A sample at a boundary belongs to the
    /// segment that starts there.
    pub fn sample_times(&self, points: usize) -> Vec<f64> {
        let total = self.total_duration_s();
        let mut boundaries = Vec::new();
        let mut t = 0.0;
        for s in &self.segments {
            if s.duration_s > 0.0 && t > 0.0 && t < total {
                boundaries.push(t);
            }
            t += s.duration_s;
        }
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * total;
        // the uniform times as the decimals they are (12.28, not 12.280000000000001)
        let mut times: Vec<f64> = Protocol::uniform_times(0.0, total, points)
            .into_iter()
            .map(|u| decimal(u, total))
            .filter(|&u| !boundaries.iter().any(|&b| close(u, b)))
            .chain(boundaries.iter().copied())
            .collect();
        times.sort_by(f64::total_cmp);
        times.dedup_by(|a, b| close(*a, *b));
        times
    }

    /// Simulate the protocol with `model`, sampling at `times_s` (increasing, within
    /// `[0, total duration]`, measured from the start of the protocol).
    ///
    /// With a friction law (MODEL.md §11, `Ft = c · Ft_poro + A τ_i(v)`), `ft_n` and
    /// `ft_over_f` are the whole friction, the samples carry its two parts
    /// (`ft_poro_n`, `ft_interfacial_n`), and the transients' friction ratios use the
    /// whole law; refused when `τ_i < 0` at a sliding velocity of the protocol. With
    /// the default law every number is that of `None`, bit for bit.
    ///
    /// ```
    /// use poroslide::{ContactSetup, dynamics::transient::IntegratorConfig, NumericalConfig, numerical::NumericalModel, Protocol};
    /// // the paper's Fig. 4 experiment: a 51.9 s hold, then 60 s at 45 µm/s
    /// let protocol = Protocol::static_then_slide(ContactSetup::paper_default(), 51.9, 45e-6, 60.0);
    /// let times = Protocol::uniform_times(51.9, 111.9, 61);
    /// let model = NumericalModel::new(NumericalConfig::default()).unwrap();
    /// let report = protocol.simulate(&model, &times, &IntegratorConfig::default(), None).unwrap();
    /// let first = report.samples[0].ft_n;
    /// let last = report.samples.last().unwrap().ft_n;
    /// assert!(first > last); // a static friction peak: the hold outgrew the steady contact
    /// ```
    pub fn simulate(
        &self,
        model: &dyn ContactModel,
        times_s: &[f64],
        config: &IntegratorConfig,
        friction: Option<&InterfacialFriction>,
    ) -> Result<ProtocolReport, ProtocolError> {
        if let Some(law) = friction {
            law.check_velocities(&self.sliding_velocities())?;
        }
        self.simulate_inner(model, times_s, config, friction)
    }

    /// The velocities of the sliding segments, in order.
    pub fn sliding_velocities(&self) -> Vec<f64> {
        self.segments
            .iter()
            .filter(|s| s.kind == SegmentKind::Slide)
            .map(|s| s.velocity_m_per_s)
            .collect()
    }

    fn simulate_inner(
        &self,
        model: &dyn ContactModel,
        times_s: &[f64],
        config: &IntegratorConfig,
        friction: Option<&InterfacialFriction>,
    ) -> Result<ProtocolReport, ProtocolError> {
        self.validate()?;
        check_sample_times(times_s, self.total_duration_s())?;
        let sliding_start = self.sliding_start_s().unwrap_or(0.0);
        let mut report = ProtocolReport {
            model: model.name().to_string(),
            protocol: self.clone(),
            scales: self.setup.scales(),
            samples: Vec::with_capacity(times_s.len()),
            transients: Vec::new(),
            warnings: Vec::new(),
            stats: IntegrationStats::default(),
        };
        let (stats, warnings) =
            self.solve_segments(model, times_s, config, true, &mut |solved, warnings| {
                let samples = solved_samples(solved, times_s, sliding_start, friction);
                report.samples.extend(samples);
                if let Some(w) = disconnected_warning(solved, times_s) {
                    push_once(warnings, w);
                }
                if solved.segment.kind == SegmentKind::Slide {
                    report
                        .transients
                        .push(solved_transient(model, solved, friction)?);
                }
                Ok(())
            })?;
        report.stats = stats;
        report.warnings = warnings;
        Ok(report)
    }
}

/// The warning that a segment's states reach a disconnected solution branch.
fn disconnected_warning(solved: &SolvedSegment, times_s: &[f64]) -> Option<String> {
    let (k, s) = solved
        .states
        .iter()
        .enumerate()
        .find(|(_, s)| s.disconnected_branch)?;
    let (index, pe0) = (solved.index, solved.pe0);
    let (abar, t) = (solved.abars[k], times_s[solved.first_sample + k]);
    Some(format!(
        "segment {index}, Pe0 = {pe0:.4}: from a/a0 = {abar:.4} (t = {t:.4} s) the \
         contact shape lies on an admissible range of zeta not connected to \
         the circle (zeta = {:.3}): a second solution branch, poorly \
         converged in the number of harmonics (docs/validation.md, \
         \"Disconnected branch\")",
        s.zeta
    ))
}

/// The printed samples of a solved segment, under the friction law in use.
fn solved_samples<'a>(
    solved: &'a SolvedSegment,
    times_s: &'a [f64],
    sliding_start: f64,
    friction: Option<&'a InterfacialFriction>,
) -> impl Iterator<Item = Sample> + 'a {
    let (scales, setup, segment) = (&solved.scales, &solved.setup, solved.segment);
    solved
        .abars
        .iter()
        .zip(solved.states)
        .enumerate()
        .map(move |(k, (&abar, state))| {
            let t = times_s[solved.first_sample + k];
            let ft_over_f = state.ft_over_f;
            let with_law = friction.map(|law| {
                law.of_state(
                    ft_over_f,
                    state.area_ratio,
                    scales.a0_m,
                    segment.velocity_m_per_s,
                    setup.load_n(),
                )
            });
            let area = with_law.map_or_else(
                || derived::contact_area_m2(state.area_ratio, scales.a0_m),
                |f| f.contact_area_m2,
            );
            // with a law: the whole Ft/F, and the two parts in newtons
            let whole_ratio = with_law.map_or(ft_over_f, |f| f.ft_over_f);
            let split = with_law.map(|f| f.split);
            Sample {
                t_sli_s: if sliding_start == 0.0 {
                    t
                } else {
                    decimal(t - sliding_start, t.abs().max(sliding_start))
                },
                t_tot_s: t,
                a_m: abar * scales.a0_m,
                abar,
                ft_n: whole_ratio * setup.load_n(),
                ft_poro_n: split.map(|s| s.poro_n),
                ft_interfacial_n: split.map(|s| s.interfacial_n),
                ft_over_f: whole_ratio,
                pe0: solved.pe0,
                zeta: state.zeta,
                lift: state.lift,
                elastic_load: state.elastic_load,
                segment: solved.index,
                load_n: setup.load_n(),
                velocity_m_per_s: segment.velocity_m_per_s,
                contact_area_m2: area,
            }
        })
}

/// The summary of a solved sliding segment, under the friction law in use.
fn solved_transient(
    model: &dyn ContactModel,
    solved: &SolvedSegment,
    friction: Option<&InterfacialFriction>,
) -> Result<Transient, ProtocolError> {
    let (scales, setup, segment) = (&solved.scales, &solved.setup, solved.segment);
    // Ft/F of a state under the friction law in use (MODEL.md §11)
    let whole = |r: &ContactState| -> Result<f64, ModelError> {
        let ratio = r.friction()?;
        Ok(friction.map_or(ratio, |law| {
            law.of_state(
                ratio,
                r.area_ratio,
                scales.a0_m,
                segment.velocity_m_per_s,
                setup.load_n(),
            )
            .ft_over_f
        }))
    };
    let at = (solved.index, solved.pe0, scales);
    let start = (solved.abar_start, solved.radius_start_m);
    slide_transient(model, at, start, &whole).map_err(|source| ProtocolError::Model {
        segment: solved.index,
        start_s: solved.start_s,
        pe0: solved.pe0,
        source,
    })
}

/// The samples' times are increasing and inside the protocol's `total_s`.
pub(crate) fn check_sample_times(times_s: &[f64], total_s: f64) -> Result<(), ProtocolError> {
    let increasing = times_s.windows(2).all(|w| w[1] >= w[0]);
    let in_range = times_s
        .iter()
        .all(|t| t.is_finite() && *t >= 0.0 && *t <= total_s * (1.0 + 1e-12));
    if increasing && in_range {
        Ok(())
    } else {
        Err(ProtocolError::SampleTimes { total_s })
    }
}

/// The sliding transient of segment `index` at `pe0` starting from `abar_start`
/// (radius `radius_m`): its steady state, kind and friction peak (MODEL.md §6, §8),
/// `whole` giving the friction of a state under the law in use.
fn slide_transient(
    model: &dyn ContactModel,
    (index, pe0, scales): (usize, f64, &Scales),
    (abar_start, radius): (f64, f64),
    whole: &dyn Fn(&ContactState) -> Result<f64, ModelError>,
) -> Result<Transient, ModelError> {
    let steady = model.steady_abar(pe0)?;
    let steady_state = model.rate(steady, pe0)?;
    let initial_friction = if abar_start > 0.0 {
        whole(&model.rate(abar_start, pe0)?)?
    } else {
        0.0
    };
    let ratio = abar_start / steady;
    let steady_friction = whole(&steady_state)?;
    let initial_over_steady_friction = initial_friction / steady_friction;
    Ok(Transient {
        segment: index,
        pe0,
        initial_radius_m: radius,
        steady_radius_m: steady * scales.a0_m,
        kind: if (ratio - 1.0).abs() <= 1e-9 {
            TransientKind::Steady
        } else if ratio > 1.0 {
            TransientKind::Overshoot
        } else {
            TransientKind::Undershoot
        },
        steady_friction_ratio: steady_friction,
        initial_over_steady_friction,
        significant_peak: ratio > 1.0 && initial_over_steady_friction > 1.0 + PEAK_THRESHOLD,
        relaxation_time_s: relaxation_time(scales.tau_s, steady),
    })
}

/// How the paper's experiment (MODEL.md §8, "static hold then slide") starts sliding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SlideStart {
    /// Indentation from first contact for this static time `t_sta` (s, ≥ 0), then
    /// sliding.
    StaticTime(f64),
    /// Sliding at once from this contact radius (m, > 0). The total contact time
    /// then counts the *equivalent* static time, the indentation time from first
    /// contact to that radius (P30; none, i.e. 0, for a radius ≥ a0).
    InitialRadius(f64),
}

/// The paper's experiment as a protocol: a static hold (or a given starting radius)
/// then sliding at constant velocity, sampled on a uniform grid of sliding time.
/// This is what `poroslide slide` runs, shared with the Python bindings so that
/// both give the same numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct SlideExperiment {
    /// The protocol: an optional hold, then one slide.
    pub protocol: Protocol,
    /// `t_sta`: the static time, or with [`SlideStart::InitialRadius`] the
    /// equivalent static time (0 for a starting radius ≥ a0), s.
    pub static_time_s: f64,
    /// Whether `static_time_s` is an equivalent static time.
    pub equivalent: bool,
    /// Sliding duration, s.
    pub sliding_duration_s: f64,
}

impl SlideExperiment {
    /// The experiment on `setup`: start as `start` says, then slide at
    /// `velocity_m_per_s` for `sliding_duration_s`. The velocity and duration are
    /// checked by [`Protocol::validate`] when simulating; the start here.
    pub fn new(
        setup: ContactSetup,
        start: SlideStart,
        velocity_m_per_s: f64,
        sliding_duration_s: f64,
    ) -> Result<Self, ProtocolError> {
        let bad = |message: String| ProtocolError::Segment {
            segment: 0,
            message,
        };
        Ok(match start {
            SlideStart::InitialRadius(a_i) => {
                if !(a_i.is_finite() && a_i > 0.0) {
                    return Err(bad(format!("initial radius must be > 0 m, got {a_i}")));
                }
                let scales = setup.scales();
                let abar = a_i / scales.a0_m;
                // equivalent static time: the indentation time to reach a_i (if a_i < a0)
                let equivalent = (abar < 1.0).then(|| scales.tau_s * indentation_time(abar));
                SlideExperiment {
                    protocol: Protocol {
                        setup,
                        initial_radius_m: a_i,
                        segments: vec![Segment::slide(sliding_duration_s, velocity_m_per_s)],
                    },
                    static_time_s: equivalent.unwrap_or(0.0),
                    equivalent: true,
                    sliding_duration_s,
                }
            }
            SlideStart::StaticTime(t) => {
                if !(t.is_finite() && t >= 0.0) {
                    return Err(bad(format!("static time must be >= 0 s, got {t}")));
                }
                SlideExperiment {
                    protocol: Protocol::static_then_slide(
                        setup,
                        t,
                        velocity_m_per_s,
                        sliding_duration_s,
                    ),
                    static_time_s: t,
                    equivalent: false,
                    sliding_duration_s,
                }
            }
        })
    }

    /// Simulate with `model`, `points ≥ 2` samples over the sliding: `t_sli` on
    /// the exact uniform grid `[0, duration]`, `t_tot = t_sli + t_sta` (with a given
    /// starting radius, the equivalent static time); with a friction law as
    /// [`Protocol::simulate`].
    pub fn simulate(
        &self,
        model: &dyn ContactModel,
        points: usize,
        config: &IntegratorConfig,
        friction: Option<&InterfacialFriction>,
    ) -> Result<ProtocolReport, ProtocolError> {
        self.simulate_inner(model, points, config, friction)
    }

    fn simulate_inner(
        &self,
        model: &dyn ContactModel,
        points: usize,
        config: &IntegratorConfig,
        friction: Option<&InterfacialFriction>,
    ) -> Result<ProtocolReport, ProtocolError> {
        let start = self.protocol.sliding_start_s().unwrap_or(0.0);
        let times = Protocol::uniform_times(start, start + self.sliding_duration_s, points);
        let mut report = self.protocol.simulate(model, &times, config, friction)?;
        let sliding_times = Protocol::uniform_times(0.0, self.sliding_duration_s, points);
        for (s, t) in report.samples.iter_mut().zip(sliding_times) {
            s.t_sli_s = t;
            s.t_tot_s = if t == 0.0 || self.static_time_s == 0.0 {
                t + self.static_time_s
            } else {
                decimal(t + self.static_time_s, t.abs().max(self.static_time_s))
            };
        }
        Ok(report)
    }
}

/// Add `warning` to `warnings` unless it is there.
pub(crate) fn push_once(warnings: &mut Vec<String>, warning: String) {
    if !warnings.contains(&warning) {
        warnings.push(warning);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ApproximateModel, CircularModel, SteadySource};
    use crate::physics::circular::indentation_radius;
    use approx::assert_relative_eq;

    /// Times printed as `-12.399999999999999` and `10.879999999999999`.
    #[test]
    fn decimal_skips_only_digit_counts_the_exact_search_would_reject() {
        // the search by formatting every digit count, as the definition states it
        fn reference(value: f64, scale: f64) -> f64 {
            if value == 0.0 || !value.is_finite() || !(scale.is_finite() && scale > 0.0) {
                return value;
            }
            let tolerance = f64::EPSILON * scale.max(value.abs());
            for digits in 1..17 {
                let candidate: f64 = format!("{value:.*e}", digits - 1).parse().unwrap_or(value);
                if (candidate - value).abs() <= tolerance {
                    return candidate;
                }
            }
            value
        }
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for k in 0..200_000 {
            let bits = next();
            let (value, scale) = match k % 4 {
                // differences of decimal times, as the samples make them
                0 => {
                    let start = (bits % 100_000) as f64 / 1000.0;
                    let t = start + ((bits >> 20) % 1_000_000) as f64 / 10_000.0;
                    (t - start, t)
                }
                1 => {
                    let t = ((bits >> 3) % 1_000_000_007) as f64 * 1e-7;
                    (t - 51.9, t.max(51.9))
                }
                // arbitrary doubles of every magnitude
                2 => (f64::from_bits(bits >> 2), 1.0),
                _ => {
                    let v =
                        (bits as f64 / u64::MAX as f64 - 0.5) * 10f64.powi((bits % 40) as i32 - 20);
                    (v, v.abs() * 3.0)
                }
            };
            let (fast, exact) = (decimal(value, scale), reference(value, scale));
            assert!(
                fast.to_bits() == exact.to_bits(),
                "decimal({value:e}, {scale:e}) = {fast:e}, the search by formatting gives {exact:e}"
            );
        }
    }

    #[test]
    fn times_are_the_decimals_the_user_wrote() {
        assert_eq!(decimal(7.6 - 20.0, 20.0), -12.4);
        assert_eq!(decimal(0.1 + 0.2, 0.2), 0.3);
        assert_eq!(decimal(1e-300, 1e-300), 1e-300);
        assert_eq!(decimal(5.0, 0.0), 5.0);
        // real digits stay: an equivalent static time plus a sliding time of 0
        assert_eq!(
            decimal(4.38908549865664, 4.38908549865664),
            4.38908549865664
        );
        assert_eq!(decimal(1.0 / 3.0, 1.0), 1.0 / 3.0);
        assert_eq!(decimal(2.0 / 3.0 + 1.0, 1.0), 2.0 / 3.0 + 1.0);
        let p = Protocol::static_then_slide(ContactSetup::paper_default(), 1.4, 10e-6, 121.4);
        let a0 = ContactSetup::paper_default().scales().a0_m;
        let model = ApproximateModel::new(SteadySource::Given { abar: 130e-6 / a0 });
        let r = p
            .simulate(
                &model,
                &p.sample_times(11),
                &IntegratorConfig::default(),
                None,
            )
            .unwrap();
        for s in &r.samples {
            let shortest = format!("{}", s.t_sli_s);
            assert!(shortest.len() <= 8, "{shortest}");
        }
    }

    /// `run` sampled uniformly in total time, so the onset of sliding (the friction
    /// peak) fell between samples and was drawn too low; its times are
    /// the decimals they stand for.
    #[test]
    fn sample_times_include_every_segment_boundary_and_the_peak() {
        let p = Protocol::static_then_slide(ContactSetup::paper_default(), 51.9, 45e-6, 60.0);
        let times = p.sample_times(12);
        assert!(times.contains(&51.9), "{times:?}");
        let r = Protocol::static_then_slide(ContactSetup::paper_default(), 2.8, 45e-6, 120.0);
        assert_eq!(r.sample_times(21)[3], 12.28);
        assert_eq!((times[0], times[times.len() - 1]), (0.0, 111.9));
        assert_eq!(times.len(), 13);
        assert!(times.windows(2).all(|w| w[1] > w[0]));
        // a boundary on a uniform time is not doubled
        let q = Protocol::static_then_slide(ContactSetup::paper_default(), 50.0, 45e-6, 50.0);
        assert_eq!(q.sample_times(11).len(), 11);
        // the sample at the onset of sliding carries the peak: more than any later one
        let a0 = ContactSetup::paper_default().scales().a0_m;
        let model = ApproximateModel::new(SteadySource::Given { abar: 128e-6 / a0 });
        let r = p
            .simulate(&model, &times, &IntegratorConfig::default(), None)
            .unwrap();
        let onset = r.samples.iter().find(|s| s.t_tot_s == 51.9).unwrap();
        let max = r.samples.iter().map(|s| s.ft_n).fold(0.0, f64::max);
        assert_eq!(onset.ft_n, max);
        assert!(onset.ft_n > r.transients[0].steady_friction_ratio * 0.2);
    }

    #[test]
    fn low_pe_master_curve_in_total_contact_time() {
        // MODEL.md §8 / paper Fig. 3: with the circular model a(t_tot) is the static
        // indentation curve whatever the static time.
        let setup = ContactSetup::paper_default();
        let tau = setup.scales().tau_s;
        for &t_sta in &[1.4, 19.1, 58.5] {
            let p = Protocol::static_then_slide(setup, t_sta, 10e-6, 60.0);
            let times = Protocol::uniform_times(t_sta, t_sta + 60.0, 31);
            let r = p
                .simulate(&CircularModel, &times, &IntegratorConfig::default(), None)
                .unwrap();
            assert_eq!(r.samples.len(), 31);
            assert_eq!(r.samples[0].t_sli_s, 0.0);
            for s in &r.samples {
                let a = indentation_radius(s.t_tot_s / tau).unwrap();
                assert_relative_eq!(s.abar, a, max_relative = 1e-12);
                assert!(s.ft_n > 0.0);
            }
            assert_eq!(r.transients[0].kind, TransientKind::Undershoot);
            assert!(
                !r.warnings.is_empty(),
                "Pe0 = 1.38 > 1 must warn for circular"
            );
        }
    }

    #[test]
    fn approximate_model_overshoots_after_long_hold() {
        let setup = ContactSetup::paper_default();
        let a0 = setup.scales().a0_m;
        let model = ApproximateModel::new(SteadySource::Given { abar: 128e-6 / a0 });
        let p = Protocol::static_then_slide(setup, 51.9, 45e-6, 200.0);
        let times = Protocol::uniform_times(51.9, 251.9, 61);
        let r = p
            .simulate(&model, &times, &IntegratorConfig::default(), None)
            .unwrap();
        let t = r.transients[0];
        assert_eq!(t.kind, TransientKind::Overshoot);
        assert!(t.initial_over_steady_friction > 1.0);
        // friction decreases monotonically towards steady
        for w in r.samples.windows(2) {
            assert!(w[1].ft_n <= w[0].ft_n);
        }
        assert_relative_eq!(r.samples.last().unwrap().a_m, 128e-6, max_relative = 1e-3);
    }

    #[test]
    fn load_change_keeps_the_radius_continuous() {
        let setup = ContactSetup::paper_default();
        let p = Protocol {
            setup,
            initial_radius_m: 0.0,
            segments: vec![
                Segment::hold(30.0),
                Segment::load_step(0.4),
                Segment::hold(30.0),
            ],
        };
        let times = Protocol::uniform_times(0.0, 60.0, 61);
        let r = p
            .simulate(&CircularModel, &times, &IntegratorConfig::default(), None)
            .unwrap();
        let at30 = &r.samples[30];
        let before = &r.samples[29];
        assert_eq!(at30.load_n, 0.4);
        assert!((at30.a_m - before.a_m).abs() < 0.02 * before.a_m);
        // final radius approaches a0(400 mN) = a0(200 mN)·2^(1/4)
        let a0_400 = setup.with_load(0.4).unwrap().scales().a0_m;
        assert!(r.samples[60].a_m < a0_400 && r.samples[60].a_m > 0.9 * a0_400);
    }

    #[test]
    fn slide_experiment_counts_the_static_or_equivalent_time() {
        let setup = ContactSetup::paper_default();
        let scales = setup.scales();
        let e = SlideExperiment::new(setup, SlideStart::StaticTime(5.0), 10e-6, 30.0).unwrap();
        let r = e
            .simulate(&CircularModel, 31, &IntegratorConfig::default(), None)
            .unwrap();
        assert_eq!(r.samples.len(), 31);
        for (k, s) in r.samples.iter().enumerate() {
            assert_eq!(s.t_sli_s, Protocol::uniform_times(0.0, 30.0, 31)[k]);
            assert_eq!(s.t_tot_s, s.t_sli_s + 5.0);
        }
        let a_i = 0.9 * scales.a0_m;
        let e = SlideExperiment::new(setup, SlideStart::InitialRadius(a_i), 10e-6, 30.0).unwrap();
        assert!(e.equivalent);
        assert_eq!(
            e.static_time_s,
            scales.tau_s * indentation_time(a_i / scales.a0_m)
        );
        let e = SlideExperiment::new(
            setup,
            SlideStart::InitialRadius(1.1 * scales.a0_m),
            1e-6,
            3.0,
        )
        .unwrap();
        assert_eq!(e.static_time_s, 0.0);
        assert!(SlideExperiment::new(setup, SlideStart::StaticTime(-1.0), 1e-6, 3.0).is_err());
        assert!(SlideExperiment::new(setup, SlideStart::InitialRadius(0.0), 1e-6, 3.0).is_err());
    }

    #[test]
    fn invalid_protocols_are_rejected() {
        let setup = ContactSetup::paper_default();
        let p = Protocol::static_then_slide(setup, 10.0, -1.0, 10.0);
        assert!(p.validate().is_err());
        let p = Protocol::static_then_slide(setup, 10.0, 1e-6, 0.0);
        assert!(p.validate().is_err());
        let p = Protocol::static_then_slide(setup, 10.0, 1e-6, 10.0);
        assert!(matches!(
            p.simulate(&CircularModel, &[30.0], &IntegratorConfig::default(), None),
            Err(ProtocolError::SampleTimes { .. })
        ));
    }
}
