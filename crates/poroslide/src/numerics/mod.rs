//! Physics-free numerics shared by the solvers: polynomials in power form, one-dimensional
//! minimization and root finding, the Gauss–Newton least-squares step. Each is tested on textbook
//! functions here; the physics tests exercise them through the models.

mod least_squares;
mod minimize;
mod polynomial;
mod root;

pub(crate) use least_squares::LsStep;
pub(crate) use minimize::{brent_min, parabolic_min};
pub(crate) use polynomial::{
    bracketed_root, horner_many, poly, poly_and_slope, poly_and_slope_interleaved,
    poly_interleaved, CosMultiples,
};
pub(crate) use root::brent_root;
