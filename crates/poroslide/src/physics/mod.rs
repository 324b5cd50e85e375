//! The physics in closed form (MODEL.md §1–§2, §5, §6): physical inputs and scales,
//! the circular indentation law and its inverse, the approximate high-Pe law.

pub mod approximate;
pub mod circular;
pub mod parameters;
