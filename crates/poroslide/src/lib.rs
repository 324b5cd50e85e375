//! # poroslide
//!
//! Transient friction of a rigid sphere sliding on a thin poroelastic hydrogel film,
//! after Ciapa et al., "Transient sliding of thin hydrogel films: the role of
//! poroelasticity". The physics is specified in `MODEL.md`; each module below
//! implements one of its sections:
//!
//! | module | MODEL.md |
//! |---|---|
//! | [`parameters`](Film) — film, probe, load, scales | §1, §2, §9 |
//! | [`circular`](indentation_radius) — indentation law P29/P30, friction P36 | §5 |
//! | [`approximate`](approximate_radius_ratio) — the approximate high-Pe law P34, τ_s, P38–P39 | §6 |
//! | [`model`](ContactModel) — the model interface; circular and approximate (P34) models | §5, §6 |
//! | [`transient`](evolve) — integration of `dā/dt̄` | §7 (transient) |
//! | [`shape`](ContactShape) — contact line, pore-pressure series, shape integrals | §4, §7 |
//! | [`numerical`](NumericalModel) — steady and transient non-circular solver, fields | §7 |
//! | [`protocol`](Protocol) — holds, slides, load changes | §8 |
//! | [`stiction`](stiction_point) — critical static time and friction peak | §8 |
//! | [`units`](parse_quantity) — quantities with units | — |
//! | [`data`](read_series) — reading measured `a(t)`, `Ft(t)` series | — |
//! | [`fitting`](fit_indentation) — fits of indentation, transients, power law, campaigns | §2, §5–§8 |
//! | [`synthetic`](synthetic_indentation) — model data plus seeded noise | §5–§8 |
//!
//! The library prints nothing; the `poroslide` binary is a thin layer over it.

mod data;
mod dynamics;
mod fit;
mod model;
mod numerical;
mod physics;
mod series;
mod synthetic;
mod units;

pub use data::{parse_series, read_series, ColumnChoice, DataError, ReadOptions, Series};
pub use dynamics::protocol::{
    Protocol, ProtocolError, ProtocolReport, Sample, Segment, SegmentKind, Transient, TransientKind,
};
pub use dynamics::stiction::{
    critical_static_time_bar, steady_sweep, stiction_map, stiction_point, StictionPoint,
};
pub use dynamics::transient::{evolve, IntegrationStats, IntegratorConfig};
pub use fit::{
    fit_campaign, fit_indentation, fit_power_law, fit_transient, student_t_cdf, student_t_quantile,
    CampaignOptions, CampaignRun, Estimate, Extra, FitError, FitReport, FitSummary,
    IndentationOptions, PowerLawOptions, ResidualRow, RunKind, RunResidual, TransientOptions,
};
pub use model::{
    approximate_from_numerical, ApproximateModel, CircularModel, ContactModel, ContactRate,
    ModelError, RateWorkspace, SteadySource, SteadyTarget,
};
pub use numerical::{
    EdgeScope, FieldGrid, FieldProfile, NumericalConfig, NumericalModel, RateState, SolverError,
    SteadyState,
};
pub use physics::approximate::{
    approximate_friction_ratio, approximate_radius_ratio, relaxation_time,
};
pub use physics::circular::{
    circle_admissible, circle_admissible_below, circular_friction_ratio, indentation_potential,
    indentation_radius, indentation_radius_from, indentation_rate, indentation_time,
    indentation_time_between, CircularError,
};
pub use physics::parameters::{
    hydraulic_mobility, oedometric_modulus, ContactSetup, Film, FilmSpec, ParameterError, Scales,
    CAVITATION_PECLET, FILM_PRESETS, PAPER_LOAD_N, PAPER_PROBE_RADIUS_M, PDMA_A0_AT_200MN_M,
    PDMA_TAU_AT_200MN_S, PDMA_THICKNESS_M, THIN_FILM_LIMIT,
};
pub use series::{contact_radius, ContactShape, ShapeSolver};
pub use synthetic::{
    synthetic_indentation, synthetic_sliding, synthetic_transient, IndentationPoint, Noise,
    SlidingPoint,
};
pub use units::{parse_quantity, QuantityKind, UnitError};
