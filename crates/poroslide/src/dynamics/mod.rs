//! Time evolution (MODEL.md §7 "Transient sliding", §8): the integration of
//! `dā/dt̄`, protocols of holds, slides and load steps, and the stiction map.

mod integrator;
pub mod protocol;
mod relaxation;
mod sampling;
pub mod segments;
pub mod stiction;
pub mod transient;
