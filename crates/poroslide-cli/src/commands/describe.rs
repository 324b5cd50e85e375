//! `poroslide describe`: the scales of a film, probe and load (a0, τ, pressure
//! scale, Pe0; MODEL.md sections 2-3).

use std::io::Write;

use super::common::{setup_warnings, warn};
use crate::args::SetupArgs;
use crate::output::{si, significant, write_json};
use poroslide::context::SetupDescription;

/// Run `poroslide describe`.
pub fn run(args: &SetupArgs, velocity: Option<f64>, json: bool) -> anyhow::Result<()> {
    let (setup, label) = args.setup()?;
    let s = setup.scales();
    let pe0 = velocity.map(|v| s.peclet(v));
    for w in setup_warnings(&setup) {
        warn(&w);
    }
    if let Some(p) = pe0 {
        // the tension of the SI model's steady state (default settings) at this Pe0
        let model = poroslide::numerical::NumericalModel::new(Default::default())?;
        if let Some(w) =
            poroslide::model::steady_cavitation_warning(&model, p, Some(s.pressure_scale_pa))
        {
            warn(&w);
        }
    }
    let d = SetupDescription::new(&setup, &label, velocity);
    let mut out = std::io::stdout().lock();
    if json {
        return write_json(&mut out, &d);
    }
    writeln!(out, "film          {}", d.film)?;
    writeln!(out, "  thickness   e0 = {}", si(d.thickness_m, "m"))?;
    writeln!(
        out,
        "  modulus     E  = {} (drained, oedometric)",
        si(d.modulus_pa, "Pa")
    )?;
    writeln!(
        out,
        "  mobility    κ  = {:.3e} m⁴/(N·s)",
        d.mobility_m4_per_n_s
    )?;
    writeln!(out, "probe         R  = {}", si(d.radius_m, "m"))?;
    writeln!(out, "load          F  = {}", si(d.load_n, "N"))?;
    writeln!(out, "scales")?;
    writeln!(out, "  contact radius    a0 = {}", si(d.a0_m, "m"))?;
    writeln!(out, "  poroelastic time  τ  = {}", si(d.tau_s, "s"))?;
    writeln!(
        out,
        "  pressure scale    P  = {}",
        si(d.pressure_scale_pa, "Pa")
    )?;
    writeln!(
        out,
        "  thinness          e0/a0 = {}",
        significant(d.thickness_over_a0, 3)
    )?;
    if let (Some(v), Some(p)) = (velocity, pe0) {
        writeln!(out, "sliding       v  = {}/s", si(v, "m"))?;
        writeln!(
            out,
            "  Péclet number     Pe0 = τv/a0 = {}",
            significant(p, 4)
        )?;
        writeln!(
            out,
            "  regime            {}",
            if p <= 1.0 {
                "Pe0 <= 1: circular contact, a relaxes to a0 as in static indentation"
            } else {
                "Pe0 > 1: lift shrinks the contact (a_s < a0); friction peaks possible after long holds"
            }
        )?;
    }
    Ok(())
}
