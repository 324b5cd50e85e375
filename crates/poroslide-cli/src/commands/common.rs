//! Helpers shared by several commands: warnings on stderr, the CSV comment lines
//! describing a film and a transient, the model choice, progress bars, Pe0 from
//! `--pe0` or `--velocity`, and the context of a JSON report.

use anyhow::bail;
use serde::ser::{Serialize, SerializeMap, Serializer};

use crate::args::{ModelChoice, PecletRange, SolverArgs};
use crate::output::{self, si, significant};
use std::sync::Arc;

use poroslide::{
    dynamics::protocol::TransientKind, physics::parameters::THIN_FILM_LIMIT, ContactModel,
    ContactSetup, InterfacialFriction, ModelSpec, ProtocolReport, ReportContext,
};

/// The context of a `steady`, `field` or `stiction-map` report: the film,
/// probe and load with their scales where the result uses them (`dimensional`),
/// else reduced units (no setup: the built-in film the options resolve to does not
/// enter the numbers); the model and its settings; the friction law if one is given.
pub fn report_context(
    setup: &ContactSetup,
    dimensional: bool,
    model: ModelSpec,
    friction: Option<&InterfacialFriction>,
) -> ReportContext {
    let mut context = ReportContext::new(dimensional.then_some(setup), model);
    context.friction = friction.copied();
    context
}

/// A JSON report of one result with its context: `{"context": …, <its fields>}`.
#[derive(Debug, serde::Serialize)]
pub struct WithContext<'a, T: Serialize> {
    /// What the result is the answer to.
    pub context: &'a ReportContext,
    /// The result, its fields at the top level.
    #[serde(flatten)]
    pub result: &'a T,
}

/// The resolved options of a sweep: film, probe and load; the film's label; the
/// friction law; whether the tension is added; the solver and output options.
pub type SweepOptions<'a> = (
    poroslide::ContactSetup,
    String,
    Option<poroslide::InterfacialFriction>,
    bool,
    &'a SolverArgs,
    &'a crate::args::OutputArgs,
);

/// The options shared by the sweep commands (`steady`, `stiction-map`) checked and
/// resolved: the friction law, then the plot's format, then the film and probe (the
/// order in which their errors are reported). Returns the film, probe and load, the
/// film's label for the CSV comments, the friction law if one is given, whether the
/// tension of each state is added, the solver options and the output options.
pub fn sweep_options(sweep: &crate::args::SweepArgs) -> anyhow::Result<SweepOptions<'_>> {
    let friction = sweep.friction.law()?;
    crate::command_plots::check(&sweep.output)?;
    let (setup, label) = sweep.setup.setup()?;
    Ok((
        setup,
        label,
        friction,
        sweep.cavitation,
        &sweep.solver,
        &sweep.output,
    ))
}

/// A row of a sweep as `--json --cavitation` writes it: its columns, then the
/// cavitation columns of its steady state (MODEL.md §4).
#[derive(Debug, serde::Serialize)]
pub struct WithCavitation<'a, T: Serialize> {
    #[serde(flatten)]
    row: &'a T,
    #[serde(flatten)]
    cavitation: &'a poroslide::model::CavitationReport,
}

/// Each of `rows` beside its cavitation report (`reports` in the same order).
pub fn with_cavitation<'a, T: Serialize>(
    rows: &'a [T],
    reports: &'a [poroslide::model::CavitationReport],
) -> Vec<WithCavitation<'a, T>> {
    rows.iter()
        .zip(reports)
        .map(|(row, cavitation)| WithCavitation { row, cavitation })
        .collect()
}

/// A JSON report of a list of results with their context: `{"context": …, <key>: […]}`.
#[derive(Debug)]
pub struct ListWithContext<'a, T: Serialize> {
    /// What the results are the answer to.
    pub context: &'a ReportContext,
    /// The key of the list (`states`, `points`).
    pub key: &'static str,
    /// The results.
    pub rows: &'a [T],
}

impl<T: Serialize> Serialize for ListWithContext<'_, T> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(2))?;
        map.serialize_entry("context", self.context)?;
        map.serialize_entry(self.key, self.rows)?;
        map.end()
    }
}

/// Write `rows` as JSON with their context: one row as [`WithContext`], several (or
/// none) as [`ListWithContext`] under `key`.
pub fn write_json_with_context<T: Serialize>(
    out: &mut dyn std::io::Write,
    context: &ReportContext,
    key: &'static str,
    rows: &[T],
) -> anyhow::Result<()> {
    match rows {
        [one] => write_json_result(out, context, one),
        _ => output::write_json(out, &ListWithContext { context, key, rows }),
    }
}

/// Writes one result with its context: `{"context": …, <its fields>}`.
pub fn write_json_result<T: Serialize>(
    out: &mut dyn std::io::Write,
    context: &ReportContext,
    result: &T,
) -> anyhow::Result<()> {
    output::write_json(out, &WithContext { context, result })
}

/// The numerical model's shape lies on a range of ζ not connected to the circle
/// (a second branch): say so, never silently.
pub fn warn_disconnected(disconnected: bool, pe0: f64, abar: f64, zeta: f64) {
    if disconnected {
        warn(&poroslide::model::disconnected_branch_warning(
            pe0, abar, zeta,
        ));
    }
}

/// Print a warning on stderr.
pub fn warn(message: &str) {
    eprintln!("warning: {message}");
}

/// Warnings about the setup itself (a film not thin compared to the contact).
pub fn setup_warnings(setup: &ContactSetup) -> Vec<String> {
    let s = setup.scales();
    let ratio = setup.film().thickness_m() / s.a0_m;
    let mut w = Vec::new();
    if ratio > THIN_FILM_LIMIT {
        w.push(format!(
            "the film is not thin compared to the contact: e0/a0 = {ratio:.3} > {THIN_FILM_LIMIT}; the thin-film model assumes e0 << a0"
        ));
    }
    w
}

/// CSV comment lines describing the film, probe, load and scales.
pub fn film_comments(setup: &ContactSetup, label: &str) -> Vec<String> {
    let s = setup.scales();
    vec![
        format!(
            "film {label}: e0 = {}, E = {}, kappa = {:.4e} m^4/(N s); probe R = {}; load F = {}",
            si(setup.film().thickness_m(), "m"),
            si(setup.film().modulus_pa(), "Pa"),
            setup.film().mobility_m4_per_n_s(),
            si(setup.radius_m(), "m"),
            si(setup.load_n(), "N"),
        ),
        format!(
            "scales: a0 = {}, tau = {}",
            si(s.a0_m, "m"),
            si(s.tau_s, "s")
        ),
    ]
}

/// The contact model chosen by `--model` (or an experiment file's `model`), with the
/// approximate model's `--steady-radius` (m) checked against this setup's `a0`.
pub fn model_spec(
    choice: ModelChoice,
    steady_radius_m: Option<f64>,
    setup: &ContactSetup,
    solver: &SolverArgs,
) -> anyhow::Result<ModelSpec> {
    let a0 = setup.scales().a0_m;
    let steady_abar = match steady_radius_m {
        // a steady sliding contact is smaller than a0 (lift); allow a calibration
        // margin, refuse the absurd (no overflow in P34)
        Some(a_s) if !(a_s > 0.0 && a_s <= 10.0 * a0) => bail!(
            "--steady-radius: {a_s:e} m is outside (0, 10 a0] = (0, {:e}] m for this film, probe and load (a0 = {a0:e} m)",
            10.0 * a0
        ),
        given => given.map(|a_s| a_s / a0),
    };
    solver.spec(choice, steady_abar)
}

/// The model of [`model_spec`], built.
pub fn build_model(
    choice: ModelChoice,
    steady_radius_m: Option<f64>,
    setup: &ContactSetup,
    solver: &SolverArgs,
) -> anyhow::Result<Arc<dyn ContactModel>> {
    Ok(model_spec(choice, steady_radius_m, setup, solver)?.build()?)
}

/// Refuse a friction law with `τ_i < 0` at one of `velocities` (m/s), naming the
/// options.
pub fn check_friction(law: Option<&InterfacialFriction>, velocities: &[f64]) -> anyhow::Result<()> {
    if let Some(law) = law {
        law.check_velocities(velocities).map_err(|e| {
            anyhow::anyhow!(
                "--interfacial-stress / --interfacial-log-slope / --interfacial-reference-velocity: {e}"
            )
        })?;
    }
    Ok(())
}

/// The CSV comment line describing the friction law of MODEL.md §11.
pub fn friction_comment(law: &InterfacialFriction) -> String {
    format!(
        "friction: Ft = c Ft_poro + A tau_i(v), tau_i = tau_0 + beta ln(v/v_ref) (MODEL.md section 11): c = {}, tau_0 = {}, beta = {}, v_ref = {}/s, A the model's contact area; ft_n = ft_poro_n + ft_interfacial_n",
        significant(law.prefactor, 4),
        si(law.stress_pa, "Pa"),
        si(law.log_slope_pa, "Pa"),
        si(law.reference_velocity_m_per_s, "m"),
    )
}

/// CSV comment lines describing each sliding transient of a report.
pub fn transient_comments(report: &ProtocolReport, load_n: f64) -> Vec<String> {
    report
        .transients
        .iter()
        .map(|t| {
            let what = match t.kind {
                TransientKind::Overshoot if t.significant_peak => format!(
                    "OVERSHOOT: a friction peak, Ft starts at {} x the steady friction and relaxes down",
                    significant(t.initial_over_steady_friction, 4)
                ),
                TransientKind::Overshoot => format!(
                    "overshoot without a significant friction peak: Ft starts at {} x the steady friction, within the {} % threshold",
                    significant(t.initial_over_steady_friction, 4),
                    poroslide::dynamics::protocol::PEAK_THRESHOLD * 100.0
                ),
                TransientKind::Undershoot => format!(
                    "undershoot: no friction peak, Ft rises from {} x the steady friction",
                    significant(t.initial_over_steady_friction, 4)
                ),
                TransientKind::Steady => "already steady".to_string(),
            };
            format!(
                "transient: a from {} to steady a_s = {} (a_ini/a_s = {}); steady Ft = {} (Ft/F = {}, scaling law with unknown prefactor); {what}",
                si(t.initial_radius_m, "m"),
                si(t.steady_radius_m, "m"),
                significant(t.initial_radius_m / t.steady_radius_m, 4),
                si(t.steady_friction_ratio * load_n, "N"),
                significant(t.steady_friction_ratio, 4),
            )
        })
        .collect()
}

/// A bar on stderr for a job of `len` steps, shown after a second (see
/// [`output::delayed_progress`]).
pub fn progress(len: usize) -> (indicatif::ProgressBar, impl Fn() + Sync) {
    output::delayed_progress(Some(len), "{msg} [{bar:40}] {pos}/{len} ({eta} left)")
}

/// Pe0 from `--pe0` or from `--velocity` on the film.
pub fn peclet_values(
    pe0: Option<PecletRange>,
    velocity: Option<f64>,
    points: usize,
    setup: &ContactSetup,
) -> anyhow::Result<Vec<f64>> {
    if let Err(e) = poroslide::limits::SWEEP_POINTS.check(points as u64) {
        bail!("--points: {e} states per sweep; split the range into several runs");
    }
    match (pe0, velocity) {
        (Some(r), _) => Ok(r.values(points)),
        (None, Some(v)) => {
            let p = setup.scales().peclet(v);
            if !poroslide::limits::PECLET.contains(p) {
                bail!(
                    "--velocity: Pe0 = {p:.4} on this film is outside {}",
                    poroslide::limits::PECLET.range_text()
                );
            }
            Ok(vec![p])
        }
        (None, None) => bail!("give --pe0 or --velocity"),
    }
}
