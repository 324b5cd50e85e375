//! What a result is the answer to: the film, probe and load, their
//! scales, the contact model with its settings and the friction law, carried by the
//! reports of the commands that are not protocols (`steady`, `field`,
//! `stiction-map`) as [`ProtocolReport`](crate::ProtocolReport) carries its
//! protocol and scales.

use serde::Serialize;

use crate::interfacial::InterfacialFriction;
use crate::model::{ContactState, ModelError, ModelSpec};
use crate::physics::approximate::relaxation_time;
use crate::physics::parameters::{ContactSetup, Scales};

/// Whether a result's numbers depend on a film, probe and load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// Reduced units only (`Pe0`, `a/a0`, `p/P`, …): the film, probe and load do not
    /// enter, and the context has none.
    Reduced,
    /// On the film, probe and load of the context (velocities, radii, forces, times).
    Dimensional,
}

/// What a steady, field or stiction-map result was computed for.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReportContext {
    /// Reduced or dimensional (on [`ReportContext::setup`]).
    pub units: Units,
    /// Film, probe and load; `None` (`null`) for a result in reduced units only.
    pub setup: Option<ContactSetup>,
    /// Scales of [`ReportContext::setup`] (MODEL.md §2); `None` with it.
    pub scales: Option<Scales>,
    /// The contact model and its settings.
    pub model: ModelSpec,
    /// The friction law of MODEL.md §11 where one is given (not serialized otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction: Option<InterfacialFriction>,
    /// The sliding velocity given as input, m/s (not serialized where `Pe0` is).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_m_per_s: Option<f64>,
    /// The static contact time given as input, s (not serialized without one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub static_time_s: Option<f64>,
}

impl ReportContext {
    /// The context of a result on `setup` (dimensional, with its scales), or in
    /// reduced units without one; no friction law, velocity or static time.
    pub fn new(setup: Option<&ContactSetup>, model: ModelSpec) -> Self {
        ReportContext {
            units: match setup {
                Some(_) => Units::Dimensional,
                None => Units::Reduced,
            },
            setup: setup.copied(),
            scales: setup.map(ContactSetup::scales),
            model,
            friction: None,
            velocity_m_per_s: None,
            static_time_s: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduced_and_dimensional_contexts_serialize_their_inputs() {
        let model = ModelSpec::default();
        let reduced = serde_json::to_value(ReportContext::new(None, model.clone())).unwrap();
        assert_eq!(reduced["units"], "reduced");
        assert!(reduced["setup"].is_null() && reduced["scales"].is_null());
        assert_eq!(reduced["model"]["kind"], "si");
        assert_eq!(reduced["model"]["harmonics"], 24);
        assert!(reduced.get("friction").is_none());
        let setup = ContactSetup::paper_default();
        let mut context = ReportContext::new(Some(&setup), model);
        context.velocity_m_per_s = Some(45e-6);
        let dimensional = serde_json::to_value(&context).unwrap();
        assert_eq!(dimensional["units"], "dimensional");
        assert_eq!(dimensional["setup"]["film"]["thickness_m"], 1.5e-6);
        assert_eq!(dimensional["setup"]["load_n"], 0.2);
        assert_eq!(dimensional["scales"]["tau_s"], setup.scales().tau_s);
        assert_eq!(dimensional["velocity_m_per_s"], 45e-6);
    }
}

/// The scales of a film, probe and load (MODEL.md §2–§3) as `poroslide describe`
/// reports them: where the film comes from, `a0` (P13), `τ` (P14), the pressure
/// scale `P = 2F/(π a0²)`, the film's properties, the probe and load, `e0/a0`, and
/// with a sliding velocity its Péclet number `Pe0 = τ v/a0`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SetupDescription {
    /// Where the film comes from (`"PDMA (built-in)"`, `"custom"`, …).
    pub film: String,
    /// Equilibrium contact radius `a0`, m.
    pub a0_m: f64,
    /// Poroelastic time `τ`, s.
    pub tau_s: f64,
    /// Pressure scale `P = 2F/(π a0²)`, Pa.
    pub pressure_scale_pa: f64,
    /// Drained oedometric modulus `E`, Pa.
    pub modulus_pa: f64,
    /// Hydraulic mobility `κ`, m⁴/(N·s).
    pub mobility_m4_per_n_s: f64,
    /// Swollen thickness `e0`, m.
    pub thickness_m: f64,
    /// Probe radius `R`, m.
    pub radius_m: f64,
    /// Normal load `F`, N.
    pub load_n: f64,
    /// `e0/a0` (the thin-film theory wants it small).
    pub thickness_over_a0: f64,
    /// The sliding velocity given, m/s (not serialized without one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_m_per_s: Option<f64>,
    /// Its Péclet number `Pe0 = τ v/a0` (not serialized without a velocity).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pe0: Option<f64>,
}

impl SetupDescription {
    /// The description of `setup`, its film labelled `film`, at `velocity_m_per_s`
    /// where given.
    pub fn new(setup: &ContactSetup, film: &str, velocity_m_per_s: Option<f64>) -> Self {
        let s = setup.scales();
        let f = setup.film();
        Self {
            film: film.to_string(),
            a0_m: s.a0_m,
            tau_s: s.tau_s,
            pressure_scale_pa: s.pressure_scale_pa,
            modulus_pa: f.modulus_pa(),
            mobility_m4_per_n_s: f.mobility_m4_per_n_s(),
            thickness_m: f.thickness_m(),
            radius_m: setup.radius_m(),
            load_n: setup.load_n(),
            thickness_over_a0: f.thickness_m() / s.a0_m,
            velocity_m_per_s,
            pe0: velocity_m_per_s.map(|v| s.peclet(v)),
        }
    }
}

/// A steady state on a film, probe and load at the sliding velocity given (MODEL.md
/// §2, §6): the dimensional columns of `poroslide steady --velocity`. Its `Default`
/// (zeros) serves to list them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct SteadyOnSetup {
    /// The sliding velocity `v`, m/s, as given.
    pub velocity_m_per_s: f64,
    /// Steady contact radius `a_s = ā a0`, m.
    pub steady_radius_m: f64,
    /// Equilibrium contact radius `a0` (P13), m.
    pub a0_m: f64,
    /// Poroelastic time `τ` (P14), s.
    pub tau_s: f64,
    /// Friction force `Ft = (Ft/F) F` of the scaling law P28, N.
    pub friction_n: f64,
    /// Relaxation time of the approximate law `τ_s = τ ā_s²` (P34), s.
    pub relaxation_time_s: f64,
}

impl SteadyOnSetup {
    /// The dimensional values of the steady `state` on `setup` at
    /// `velocity_m_per_s`; an error where the state has no friction.
    pub fn new(
        state: &ContactState,
        setup: &ContactSetup,
        velocity_m_per_s: f64,
    ) -> Result<Self, ModelError> {
        let scales = setup.scales();
        Ok(Self {
            velocity_m_per_s,
            steady_radius_m: state.abar * scales.a0_m,
            a0_m: scales.a0_m,
            tau_s: scales.tau_s,
            friction_n: state.friction()? * setup.load_n(),
            relaxation_time_s: relaxation_time(scales.tau_s, state.abar),
        })
    }
}
