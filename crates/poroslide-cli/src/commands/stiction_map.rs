//! `poroslide stiction-map`: the critical static time above which a friction
//! peak appears, over a range of Pe0 (MODEL.md section 8).

use serde::Serialize;

use super::common::{
    check_friction, film_comments, friction_comment, progress, report_context, sweep_options,
    with_cavitation, ListWithContext,
};
use crate::args::{PecletRange, SweepArgs};
use crate::command_plots;
use crate::output::{open_output, si, write_csv, write_csv_side_by_side, write_json};
use poroslide::context::ReportContext;
use poroslide::{
    dynamics::stiction::FrictionOnSetup, dynamics::stiction::StictionPoint,
    dynamics::stiction::StictionRow, steady_sweep, stiction_map, Interrupt,
};

/// Run `poroslide stiction-map`.
pub fn run(
    model_choice: crate::args::ModelChoice,
    pe0: PecletRange,
    points: usize,
    static_time: Option<f64>,
    sweep: &SweepArgs,
) -> anyhow::Result<()> {
    let (setup, label, friction, cavitation, solver, output) = sweep_options(sweep)?;
    let scales = setup.scales();
    if let Err(e) = poroslide::limits::SWEEP_POINTS.check(points as u64) {
        anyhow::bail!("--points: {e} states per sweep; split the range into several runs");
    }
    let values = pe0.values(points);
    let (bar, tick) = progress(values.len());
    bar.set_message("stiction map");
    let t_bar = static_time.map(|t| t / scales.tau_s);
    let velocities: Vec<f64> = values
        .iter()
        .map(|p| scales.velocity_for_peclet(*p))
        .collect();
    check_friction(friction.as_ref(), &velocities)?;
    let spec = super::common::model_spec(model_choice, None, &setup, solver)?;
    let model = spec.build()?;
    let friction_on_setup = friction.map(|law| FrictionOnSetup { law, setup });
    let results = stiction_map(
        model.as_ref(),
        &values,
        t_bar,
        friction_on_setup.as_ref(),
        &tick,
        &Interrupt::default(),
    )?;
    // the tension of each steady state: the steady sweep again (the map keeps only
    // what it needs of the states), so the map without the option costs what it did
    let reports = if cavitation {
        let states = steady_sweep(model.as_ref(), &values, &|| {}, &Interrupt::default())
            .into_iter()
            .collect::<Result<Vec<_>, _>>()?;
        Some(super::steady::tensions(
            model.as_ref(),
            &states,
            &scales,
            &spec,
        )?)
    } else {
        None
    };
    bar.finish_and_clear();
    let mut rows = Vec::with_capacity(results.len());
    for r in results {
        let p: StictionPoint = r?;
        rows.push(StictionRow::new(&p, &scales, static_time));
    }
    if let Some(p) = &output.plot {
        let pe: Vec<f64> = rows.iter().map(|r| r.point.pe0).collect();
        let tc: Vec<Option<f64>> = rows.iter().map(|r| r.critical_static_time_s).collect();
        let heights: Vec<Option<f64>> = rows.iter().map(|r| r.point.peak_over_steady).collect();
        command_plots::stiction(
            p,
            output.dpi,
            &pe,
            &tc,
            static_time.map(|t| (heights.as_slice(), t)),
        )?;
    }
    let mut out = open_output(output.out.as_deref())?;
    if output.json {
        // every row is dimensional (velocity, a_s in metres, t_c in seconds)
        let mut context = report_context(&setup, true, spec, friction.as_ref());
        context.static_time_s = static_time;
        return match &reports {
            Some(r) => write_points(&mut out, &context, &with_cavitation(&rows, r)),
            None => write_points(&mut out, &context, &rows),
        };
    }
    let mut comments = vec![
        "poroslide stiction-map: a friction peak appears iff t_sta > t_c = tau [artanh(a_s^2/a0^2) - a_s^2/a0^2] (MODEL.md section 8); empty t_c: no peak possible (Pe0 <= 1)".to_string(),
    ];
    comments.extend(film_comments(&setup, &label));
    if let Some(law) = &friction {
        comments.push(friction_comment(law));
        comments.push("with the friction law: steady_friction_ratio is the whole Ft/F; peak_over_steady = (1 - s)(a/a_s)^(9/2) + s (a/a_s)^2 with s = A_s tau_i / F_s; peak_over_steady_model uses the whole law with the model's areas".to_string());
    }
    if let Some(t) = static_time {
        comments.push(format!(
            "static time {}: peak_over_steady = (a(t_sta)/a_s)^(9/2) (P38-P39); peak_over_steady_model uses the numerical friction at a(t_sta), empty where that state has no admissible shape",
            si(t, "s")
        ));
    }
    match &reports {
        Some(r) => {
            comments.push(super::steady::cavitation_comment(&scales));
            write_csv_side_by_side(&mut *out, &comments, &rows, r)
        }
        None => write_csv(&mut *out, &comments, &rows),
    }
}

/// The JSON report of a map: its context and its points (a list, whatever their
/// number).
fn write_points<T: Serialize>(
    out: &mut dyn std::io::Write,
    context: &ReportContext,
    rows: &[T],
) -> anyhow::Result<()> {
    write_json(
        out,
        &ListWithContext {
            context,
            key: "points",
            rows,
        },
    )
}
