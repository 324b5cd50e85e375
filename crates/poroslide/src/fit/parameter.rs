//! The quantities a fit estimates, named once: their display name, the stem and
//! unit suffix of their JSON/CSV keys, and their SI unit.

use serde::{Deserialize, Serialize};

/// A fitted or derived quantity of a fit report (see [`super::FitReport::estimate`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Parameter {
    /// Equilibrium contact radius `a0` (MODEL.md §2), m.
    A0,
    /// Poroelastic time `τ` (§2), s.
    Tau,
    /// Instant of first contact `t0` in the data's clock, s.
    TimeOffset,
    /// Oedometric modulus `E` (§1), Pa.
    Modulus,
    /// Hydraulic mobility `κ` (§1), m⁴/(N·s).
    Mobility,
    /// Edge band `w̄` of the criterion (§7 item 3), units of `a0`.
    EdgeBand,
    /// Prefactor `c` of the friction law (P28), dimensionless.
    FrictionPrefactor,
    /// Steady sliding radius `a_s` (§6, §7), m.
    SteadyRadius,
    /// Relaxation time `τ_s` of P34 (§6), s.
    RelaxationTime,
    /// Radius when sliding starts, `a_ini` (§6), m.
    InitialRadius,
    /// Exponent of the power law `Ft/F_s = (a/a_s)^n` (P38–P39, Fig. 5).
    Exponent,
    /// Interfacial shear stress `τ_0` at the reference velocity (MODEL.md §11), Pa.
    InterfacialStress,
    /// Slope `β` of the interfacial shear stress against `ln v` (§11), Pa.
    InterfacialLogSlope,
}

impl Parameter {
    /// Display name (`E`, `tau_s`, …).
    pub fn name(self) -> &'static str {
        self.parts().0
    }

    /// Stem of the JSON keys (`modulus` gives `modulus_pa`, `modulus_stderr_pa`, …).
    pub fn key(self) -> &'static str {
        self.parts().1
    }

    /// SI unit as printed (`Pa`, `m^4/(N s)`; empty for pure numbers).
    pub fn unit(self) -> &'static str {
        self.parts().2
    }

    /// Unit suffix of the JSON keys (`pa`, `m4_per_n_s`; empty for pure numbers).
    pub fn unit_key(self) -> &'static str {
        self.parts().3
    }

    fn parts(self) -> (&'static str, &'static str, &'static str, &'static str) {
        match self {
            Parameter::A0 => ("a0", "a0", "m", "m"),
            Parameter::Tau => ("tau", "tau", "s", "s"),
            Parameter::TimeOffset => ("t0", "time_offset", "s", "s"),
            Parameter::Modulus => ("E", "modulus", "Pa", "pa"),
            Parameter::Mobility => ("kappa", "mobility", "m^4/(N s)", "m4_per_n_s"),
            Parameter::EdgeBand => ("w", "edge_band", "", ""),
            Parameter::FrictionPrefactor => ("c", "friction_prefactor", "", ""),
            Parameter::SteadyRadius => ("a_s", "steady_radius", "m", "m"),
            Parameter::RelaxationTime => ("tau_s", "relaxation_time", "s", "s"),
            Parameter::InitialRadius => ("a_ini", "initial_radius", "m", "m"),
            Parameter::Exponent => ("n", "exponent", "", ""),
            Parameter::InterfacialStress => ("tau_0", "interfacial_stress", "Pa", "pa"),
            Parameter::InterfacialLogSlope => ("beta", "interfacial_log_slope", "Pa", "pa"),
        }
    }
}

impl std::fmt::Display for Parameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
