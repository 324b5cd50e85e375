//! Time evolution (MODEL.md §7 "Transient sliding", §8): the integration of
//! `dā/dt̄`, protocols of holds, slides and load steps, and the stiction map.

pub(crate) mod protocol;
mod relaxation;
pub(crate) mod stiction;
pub(crate) mod transient;
