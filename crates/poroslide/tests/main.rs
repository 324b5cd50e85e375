//! The library's integration tests as one test binary (each linked binary costs
//! build time): the cross-checks, one module per file of this directory.

mod contact_models;
mod dissipation;
mod golden;
mod interfacial;
mod interfacial_fit;
mod largest_admissible;
mod random_slides;
mod validation_cases;
