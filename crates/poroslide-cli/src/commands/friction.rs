//! The friction law of MODEL.md §11 in the steady and stiction outputs:
//! `Ft = c · Ft_poro + A τ_i(v)`, `τ_i(v) = τ_0 + β ln(v/v_ref)`, on the film, probe
//! and load given (each `Pe0` is a velocity there). Only used when a friction option
//! is given: without one the commands write what they always wrote.

use serde::Serialize;

use super::common::{check_friction, friction_comment, write_json_with_context};
use crate::args::OutputArgs;
use crate::output::{open_output, write_csv};
use poroslide::{ContactSetup, InterfacialFriction, ReportContext};

/// The reduced steady state the rows are made of (every model gives these).
#[derive(Debug, Clone, Copy)]
pub struct SteadyValues {
    pub pe0: f64,
    pub abar: f64,
    pub zeta: f64,
    pub friction_ratio: f64,
    pub dissipation_integral: Option<f64>,
    pub area_ratio: f64,
    pub lift: f64,
    pub elastic_load: f64,
}

/// One steady state with the friction law: the reduced state, then the velocity,
/// the contact area, the friction and its two parts in newtons.
#[derive(Debug, Serialize)]
struct SteadyFrictionRow {
    pe0: f64,
    abar: f64,
    zeta: f64,
    /// Poroelastic `Ft/F` of P28 with prefactor 1 (as without the law).
    friction_ratio: f64,
    dissipation_integral: Option<f64>,
    area_ratio: f64,
    lift: f64,
    elastic_load: f64,
    velocity_m_per_s: f64,
    steady_radius_m: f64,
    contact_area_m2: f64,
    ft_n: f64,
    ft_poro_n: f64,
    ft_interfacial_n: f64,
    /// The whole `Ft/F`.
    ft_over_f: f64,
    /// `A τ_i / Ft`.
    interfacial_share: f64,
}

/// Write steady states with the friction law (CSV, or JSON with `context`: one
/// object for one state, else the list under `states`).
pub fn write_steady(
    states: &[SteadyValues],
    law: &InterfacialFriction,
    setup: &ContactSetup,
    context: &ReportContext,
    output: &OutputArgs,
) -> anyhow::Result<()> {
    let model = context.model.name();
    let scales = setup.scales();
    let load = setup.load_n();
    let velocities: Vec<f64> = states
        .iter()
        .map(|s| scales.velocity_for_peclet(s.pe0))
        .collect();
    check_friction(Some(law), &velocities)?;
    let rows: Vec<SteadyFrictionRow> = states
        .iter()
        .zip(&velocities)
        .map(|(s, &v)| {
            let f = law.of_state(s.friction_ratio, s.area_ratio, scales.a0_m, v, load);
            SteadyFrictionRow {
                pe0: s.pe0,
                abar: s.abar,
                zeta: s.zeta,
                friction_ratio: s.friction_ratio,
                dissipation_integral: s.dissipation_integral,
                area_ratio: s.area_ratio,
                lift: s.lift,
                elastic_load: s.elastic_load,
                velocity_m_per_s: v,
                steady_radius_m: s.abar * scales.a0_m,
                contact_area_m2: f.contact_area_m2,
                ft_n: f.ft_n,
                ft_poro_n: f.split.poro_n,
                ft_interfacial_n: f.split.interfacial_n,
                ft_over_f: f.ft_over_f,
                interfacial_share: f.interfacial_share,
            }
        })
        .collect();
    let mut out = open_output(output.out.as_deref())?;
    if output.json {
        return write_json_with_context(&mut *out, context, "states", &rows);
    }
    let comments = vec![
        format!(
            "poroslide steady: {model} model, {} state(s), with an interfacial friction term; friction_ratio is the poroelastic Ft/F of P28 (prefactor 1), ft_over_f the whole law",
            rows.len()
        ),
        friction_comment(law),
    ];
    write_csv(&mut *out, &comments, &rows)
}
