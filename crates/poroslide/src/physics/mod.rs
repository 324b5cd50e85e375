//! The physics in closed form (MODEL.md §1–§2, §5, §6): physical inputs and scales,
//! the circular indentation law and its inverse, the approximate high-Pe law, and the
//! derived quantities, force balance and edge criterion every contact model shares (§7).

pub mod approximate;
pub mod circular;
pub mod derived;
pub mod edge;
pub mod parameters;
