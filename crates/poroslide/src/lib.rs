//! # poroslide
//!
//! Transient friction of a rigid sphere sliding on a thin poroelastic hydrogel film,
//! after Ciapa et al., "Transient sliding of thin hydrogel films: the role of
//! poroelasticity". The physics is specified in `MODEL.md` (`docs/model.md`); each
//! module implements one of its sections:
//!
//! | module | what (public entry point) | MODEL.md |
//! |---|---|---|
//! | `physics::parameters` | film, probe, load, scales ([`Film`], [`FilmSpec`], [`ContactSetup`], [`Scales`]) | §1, §2, §9 |
//! | `physics::circular` | indentation law P29/P30 and its inverse, P36 ([`indentation_radius`]) | §5 |
//! | `physics::approximate` | the approximate high-Pe law P34, τ_s, P38–P39 ([`approximate_radius_ratio`]) | §6 |
//! | `series` | contact line, pore-pressure series, shape integrals ([`ContactShape`]) | §4, §7 |
//! | `numerical` | steady and instantaneous non-circular states, fields ([`NumericalModel`]) | §7 |
//! | `free` | the free contact line: largest-area admissible line, steady and rate solves ([`FreeModel`]) | §10 |
//! | `model` | the model interface, its state, its choice and the four models ([`ContactModel`], [`ContactState`], [`ModelSpec`]) | §5–§7, §10 |
//! | `dynamics::transient` | integration of `dā/dt̄` ([`evolve`]) | §7 (transient) |
//! | `dynamics::protocol` | holds, slides, load changes ([`Protocol`]) | §8 |
//! | `interfacial` | the optional friction law `c · Ft_poro + A τ_i(v)` ([`InterfacialFriction`], [`apparent_exponent`]) | §11 |
//! | `dynamics::stiction` | critical static time, friction peak, sweeps ([`stiction_point`], [`steady_sweep`]) | §8 |
//! | `units` | quantities with units ([`parse_quantity`]) | — |
//! | `data` | reading measured `a(t)`, `Ft(t)` series ([`read_series`]) | — |
//! | `fit` | fits of indentation, transients, power law, campaigns ([`fit_indentation`]) | §2, §5–§8 |
//! | `synthetic` | model data plus seeded noise ([`synthetic_indentation`]) | §5–§8 |
//! | `interrupt` | cancelling long fits from another thread ([`Interrupt`]) | — |
//! | [`images`] | contact images: optics, synthetic stacks, measurement of the contact ([`images::Frame`]) | §12 |
//!
//! The library prints nothing; the `poroslide` binary is a thin layer over it. Every
//! result is a pure function of its inputs: models keep no state between calls, and
//! what makes repeated calls cheap (warm starts, the ζ table) is explicit.
//!
//! ## Example: an indentation curve and a steady sliding state
//!
//! ```
//! use poroslide::{indentation_radius, ContactSetup, NumericalConfig, NumericalModel};
//!
//! // The paper's experiment: PDMA film, R = 25.9 mm, F = 200 mN (a0 = 138 µm, τ = 19 s).
//! let setup = ContactSetup::paper_default();
//! let scales = setup.scales();
//! assert!((scales.a0_m - 138e-6).abs() < 1e-9 && (scales.tau_s - 19.0).abs() < 1e-9);
//!
//! // Indentation at rest (P30): the radius after a 20 s static hold.
//! let a = scales.a0_m * indentation_radius(20.0 / scales.tau_s).unwrap();
//! assert!(a > 0.9 * scales.a0_m && a < scales.a0_m);
//!
//! // Steady sliding at 45 µm/s (Pe0 ≈ 6.2) with the SI's numerical model (§7).
//! let model = NumericalModel::new(NumericalConfig::default()).unwrap();
//! let steady = model.steady(scales.peclet(45e-6)).unwrap(); // its own solver state
//! assert!(steady.abar < 1.0 && steady.zeta < 1.0); // the contact lifts and shrinks
//! assert!((steady.lift + steady.elastic_load - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
//! ```

mod context;
mod data;
mod dynamics;
mod fit;
mod free;
pub mod images;
mod interfacial;
mod interrupt;
pub mod limits;
mod model;
mod numerical;
mod numerics;
mod physics;
pub mod schema;
mod series;
mod synthetic;
mod units;

pub use context::{ReportContext, Units};
pub use data::{parse_series, read_series, ColumnChoice, DataError, ReadOptions, Series};
pub use dynamics::protocol::{
    Protocol, ProtocolError, ProtocolReport, Sample, Segment, SegmentKind, SlideExperiment,
    SlideStart, Transient, TransientKind, PEAK_THRESHOLD,
};
pub use dynamics::stiction::{
    critical_static_time_bar, steady_sweep, stiction_map, stiction_point, FrictionOnSetup,
    StictionPoint,
};
pub use dynamics::transient::{
    evolve, Evolution, IntegrationStats, IntegratorConfig, TransientMethod,
};
pub use fit::{
    compare_fits, fit_campaign, fit_indentation, fit_power_law, fit_transient, student_t_cdf,
    student_t_quantile, CampaignOptions, CampaignRun, DataSource, DataWindow, Estimate, Extra,
    FitContext, FitDetails, FitError, FitInputs, FitReport, FitSummary, IndentationOptions,
    InterfacialFit, InterfacialShare, ModelComparison, ModelFitInputs, ModelScore, Parameter,
    PowerLawInputs, PowerLawOptions, ResidualRow, RunInputs, RunKind, RunResidual,
    TransientOptions,
};
pub use free::{
    Attempt, ContourLine, FreeConfig, FreeError, FreeModel, FreeState, LineFailure, Strategy,
};
pub use interfacial::{
    apparent_exponent, mixed_friction_ratio, FrictionSplit, InterfacialError, InterfacialFriction,
    INTERFACIAL_EXPONENT, PORO_EXPONENT,
};
pub use interrupt::Interrupt;
pub use model::{
    ApproximateModel, CircularModel, ContactModel, ContactState, ModelError, ModelSpec,
    RateWorkspace, SteadySource,
};
pub use numerical::{
    EdgeMargin, EdgeScope, FieldGrid, FieldProfile, NumericalConfig, NumericalModel, RateState,
    SolverError, SteadyState,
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
    CAVITATION_PECLET, DOMAIN, FILM_PRESETS, PAPER_LOAD_N, PAPER_PROBE_RADIUS_M,
    PDMA_A0_AT_200MN_M, PDMA_TAU_AT_200MN_S, PDMA_THICKNESS_M, THIN_FILM_LIMIT,
};
pub use series::{contact_radius, ContactShape, SeriesError, ShapeSolver};
pub use synthetic::{
    synthetic_indentation, synthetic_sliding, synthetic_transient, IndentationPoint,
    MeasurementNoise, Noise, RelaxationLaw, SlidingPoint,
};
pub use units::{parse_quantity, QuantityKind, UnitError};
