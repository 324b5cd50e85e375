//! # poroslide
//!
//! Transient friction of a rigid sphere sliding on a thin poroelastic hydrogel film,
//! after Ciapa et al., "Transient sliding of thin hydrogel films: the role of
//! poroelasticity". The physics is specified in `MODEL.md` (`docs/model.md`); each
//! public module implements one of its sections, and the root re-exports only the
//! types and functions of the common path (a setup, a model spec, a protocol, a fit):
//!
//! | module | what (public entry point) | MODEL.md |
//! |---|---|---|
//! | [`physics::parameters`] | film, probe, load, scales ([`Film`], [`FilmSpec`], [`ContactSetup`], [`Scales`]) | §1, §2, §9 |
//! | [`physics::circular`] | indentation law P29/P30 and its inverse, P36 ([`indentation_radius`](physics::circular::indentation_radius)) | §5 |
//! | [`physics::approximate`] | the approximate high-Pe law P34, τ_s, P38–P39 ([`approximate_radius_ratio`](physics::approximate::approximate_radius_ratio)) | §6 |
//! | [`series`] | contact line, pore-pressure series, shape integrals ([`ContactShape`](series::ContactShape)) | §4, §7 |
//! | [`numerical`] | steady and instantaneous non-circular states, fields ([`NumericalModel`](numerical::NumericalModel)) | §7 |
//! | [`free`] | the free contact line: largest-area admissible line, steady and rate solves ([`FreeModel`](free::FreeModel)) | §10 |
//! | [`model`] | the model interface, its state, its choice and the four models ([`ContactModel`], [`ContactState`], [`ModelSpec`]) | §5–§7, §10 |
//! | [`dynamics::transient`] | integration of `dā/dt̄` ([`evolve`](dynamics::transient::evolve)) | §7 (transient) |
//! | [`dynamics::protocol`] | holds, slides, load changes ([`Protocol`]) | §8 |
//! | [`interfacial`] | the optional friction law `c · Ft_poro + A τ_i(v)` ([`InterfacialFriction`], [`apparent_exponent`](interfacial::apparent_exponent)) | §11 |
//! | [`dynamics::stiction`] | critical static time, friction peak, sweeps ([`stiction_point`], [`steady_sweep`]) | §8 |
//! | [`units`] | quantities with units ([`parse_quantity`]) | — |
//! | [`data`] | reading measured `a(t)`, `Ft(t)` series ([`read_series`]) | — |
//! | [`fit`] | fits of indentation, transients, power law, campaigns ([`fit_indentation`]) | §2, §5–§8 |
//! | [`synthetic`] | model data plus seeded noise ([`synthetic_indentation`](synthetic::synthetic_indentation)) | §5–§8 |
//! | — | cancelling long fits from another thread ([`Interrupt`]) | — |
//! | [`images`] | contact images: optics, synthetic stacks, measurement of the contact ([`images::Frame`]) | §12 |
//!
//! The library prints nothing; the `poroslide` binary is a thin layer over it. Every
//! result is a pure function of its inputs: models keep no state between calls, and
//! what makes repeated calls cheap (warm starts, the ζ table) is explicit.
//!
//! ## Example: an indentation curve and a steady sliding state
//!
//! ```
//! use poroslide::numerical::NumericalModel;
//! use poroslide::physics::circular::indentation_radius;
//! use poroslide::{ContactSetup, NumericalConfig};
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
#![forbid(unsafe_code)]

pub mod context;
pub mod data;
pub mod dynamics;
pub mod fit;
pub mod free;
pub mod images;
pub mod interfacial;
mod interrupt;
pub mod limits;
pub mod model;
pub mod numerical;
mod numerics;
pub mod physics;
pub mod schema;
pub mod series;
pub mod synthetic;
pub mod units;

// The root holds the types and functions of the common path (a setup, a model, a
// protocol, a fit); everything else is reached through its module.
pub use context::ReportContext;
pub use data::{read_series, DataError, Series};
pub use dynamics::protocol::{Protocol, ProtocolError, ProtocolReport, SlideExperiment};
pub use dynamics::stiction::{steady_sweep, stiction_map, stiction_point};
pub use fit::{compare_fits, fit_campaign, fit_indentation, fit_transient, FitError, FitReport};
pub use free::FreeConfig;
pub use interfacial::InterfacialFriction;
pub use interrupt::Interrupt;
pub use model::{ContactModel, ContactState, ModelError, ModelSpec};
pub use numerical::NumericalConfig;
pub use physics::parameters::{ContactSetup, Film, FilmSpec, ParameterError, Scales};
pub use units::{parse_quantity, UnitError};
