//! The friction–radius power law (MODEL.md §6, P38–P39; §11 for the mixed law):
//! `Ft/F_s = (a/a_s)^n` pooled over sliding series.

use super::*;
/// How the steady values of each sliding series are found.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PowerLawOptions {
    /// Average the tail from this sliding time on (default: the last 20 % of the series), s.
    pub steady_from_s: Option<f64>,
    /// Steady radius, if known (same for every series), m.
    pub steady_radius_m: Option<f64>,
    /// Steady friction, if known (same for every series), N.
    pub steady_force_n: Option<f64>,
    /// The interfacial share of the steady friction (MODEL.md §11), given or from a
    /// friction law: the report then also gives the exponent the mixed law predicts
    /// for the same radius ratios. `None`: the poroelastic law alone.
    #[serde(skip)]
    pub interfacial_share: Option<InterfacialShare>,
}

struct PowerLawProblem {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl Residuals for PowerLawProblem {
    fn residuals(&self, q: &[f64]) -> Option<Vec<f64>> {
        Some(
            self.x
                .iter()
                .zip(&self.y)
                .map(|(x, y)| q[0] * x - y)
                .collect(),
        )
    }
    fn jacobian(&self, _q: &[f64]) -> Option<nalgebra::DMatrix<f64>> {
        Some(nalgebra::DMatrix::from_column_slice(
            self.x.len(),
            1,
            &self.x,
        ))
    }
}

/// One sliding row of a series: `(t, a, Ft)`, SI.
type SlidingRow = (f64, f64, f64);

/// A series' sliding rows `(t, a, Ft)` (`t ≥ 0`) and its steady values `a_s`, `F_s`
/// (given, or the average from `steady_from_s`, by default over the last 20 %).
fn steady_values(
    s: &Series,
    options: &PowerLawOptions,
) -> Result<(Vec<SlidingRow>, f64, f64), FitError> {
    let a = radius_of(s)?;
    let ft = s.force_n.as_deref().ok_or_else(|| FitError::Input {
        file: s.file.clone(),
        message: "no friction force column".into(),
    })?;
    let rows: Vec<(f64, f64, f64)> = s
        .time_s
        .iter()
        .zip(a)
        .zip(ft)
        .filter(|((t, _), _)| **t >= 0.0)
        .map(|((t, a), f)| (*t, *a, *f))
        .collect();
    require_points(&s.file, rows.len(), 2)?;
    let (t_first, t_last) = (rows[0].0, rows[rows.len() - 1].0);
    let from = options
        .steady_from_s
        .unwrap_or(t_first + 0.8 * (t_last - t_first));
    let tail: Vec<&(f64, f64, f64)> = rows.iter().filter(|r| r.0 >= from).collect();
    if tail.is_empty() {
        return Err(FitError::Input {
            file: s.file.clone(),
            message: format!(
                "no points after the steady-state start steady_from = {from} s (the last \
                 point is at {t_last} s)"
            ),
        });
    }
    let mean = |k: usize| {
        tail.iter()
            .map(|r| if k == 0 { r.1 } else { r.2 })
            .sum::<f64>()
            / tail.len() as f64
    };
    let a_s = options.steady_radius_m.unwrap_or_else(|| mean(0));
    let f_s = options.steady_force_n.unwrap_or_else(|| mean(1));
    if !(a_s > 0.0 && f_s > 0.0) {
        return Err(FitError::Input {
            file: s.file.clone(),
            message: format!("steady values must be positive (a_s = {a_s} m, F_s = {f_s} N)"),
        });
    }
    Ok((rows, a_s, f_s))
}

/// Where the interfacial share of the steady friction comes from, for the exponent
/// the mixed law of MODEL.md §11 predicts in a power-law fit
/// ([`PowerLawOptions::interfacial_share`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InterfacialShare {
    /// A given share `s = A_s τ_i / F_s` in `[0, 1]` for every file (e.g. the
    /// `interfacial_share` of a sliding fit).
    Given(f64),
    /// From the law at a sliding velocity: `s = π a_s² τ_i(v) / F_s` per file, with
    /// each file's steady values.
    Law {
        /// `τ_0`, `β`, `v_ref` (the prefactor is not used).
        law: crate::interfacial::InterfacialFriction,
        /// Sliding velocity of the runs, m/s.
        velocity_m_per_s: f64,
    },
}

/// The exponent the mixed law `Ft/F_s = (1 − s)(a/a_s)^{9/2} + s (a/a_s)²` (MODEL.md
/// §11) gives on the radius ratios of a power-law fit's `report`: extra fields
/// `exponent_mixed_law`, `interfacial_share` (the mean over files) and
/// `exponent_shift_interfacial` (`exponent_mixed_law − 9/2`).
fn add_mixed_law_exponent(
    mut report: FitReport,
    series: &[Series],
    options: &PowerLawOptions,
    share: &InterfacialShare,
) -> Result<FitReport, FitError> {
    let bad = |message: String| FitError::Input {
        file: "interfacial share".into(),
        message,
    };
    let (mut sxy, mut sxx, mut shares) = (0.0, 0.0, Vec::new());
    let share_kind = share;
    for s in series {
        let (_, a_s, f_s) = steady_values(s, options)?;
        let share = match share {
            InterfacialShare::Given(v) => *v,
            InterfacialShare::Law {
                law,
                velocity_m_per_s,
            } => {
                law.check_velocities(&[*velocity_m_per_s])
                    .map_err(|e| bad(e.to_string()))?;
                std::f64::consts::PI * a_s * a_s * law.stress_at(*velocity_m_per_s) / f_s
            }
        };
        if !(0.0..=1.0).contains(&share) {
            let from = match share_kind {
                InterfacialShare::Given(_) => "interfacial_share",
                InterfacialShare::Law { .. } => {
                    "pi a_s^2 tau_i(v) / F_s of the law's interfacial_stress and \
                     interfacial_log_slope: tau_i too large for the measured F_s?"
                }
            };
            return Err(bad(format!(
                "{}: the interfacial share of the steady friction must lie in [0, 1], got \
                 {share:.4} ({from})",
                s.file
            )));
        }
        shares.push(share);
        for row in report.residuals.iter().filter(|r| r.run == s.file) {
            let y = crate::interfacial::mixed_friction_ratio(share, row.x.exp()).ln();
            sxy += y * row.x;
            sxx += row.x * row.x;
        }
    }
    if sxx > 0.0 {
        let n = sxy / sxx;
        report
            .extra
            .insert("exponent_mixed_law".into(), Extra::Number(n));
        report.extra.insert(
            "exponent_shift_interfacial".into(),
            Extra::Number(n - crate::interfacial::PORO_EXPONENT),
        );
    }
    let mean = shares.iter().sum::<f64>() / shares.len().max(1) as f64;
    report
        .extra
        .insert("interfacial_share".into(), Extra::Number(mean));
    if let FitInputs::PowerLaw(inputs) = &mut report.context.inputs {
        match share {
            InterfacialShare::Given(v) => inputs.interfacial_share = Some(*v),
            InterfacialShare::Law {
                law,
                velocity_m_per_s,
            } => {
                inputs.friction = Some(*law);
                inputs.velocity_m_per_s = Some(*velocity_m_per_s);
            }
        }
    }
    Ok(report)
}

/// Pool sliding series, normalize each by its steady values (tail average or
/// given) and fit `Ft/F_s = (a/a_s)^n` on log-log axes (MODEL.md §6, P38–P39: the
/// approximate law predicts `n = 9/2`). Points before sliding (`t < 0`) and with
/// non-positive `a` or `Ft` are left out. With
/// [`PowerLawOptions::interfacial_share`] the report also gives the exponent the
/// mixed law of MODEL.md §11 predicts for the same radius ratios
/// (`exponent_mixed_law`, `interfacial_share`, `exponent_shift_interfacial`).
pub fn fit_power_law(series: &[Series], options: &PowerLawOptions) -> Result<FitReport, FitError> {
    let report = fit_power_law_alone(series, options)?;
    match &options.interfacial_share {
        None => Ok(report),
        Some(share) => add_mixed_law_exponent(report, series, options, share),
    }
}

fn fit_power_law_alone(
    series: &[Series],
    options: &PowerLawOptions,
) -> Result<FitReport, FitError> {
    let mut x = Vec::new();
    let mut y = Vec::new();
    let mut labels = Vec::new();
    let mut files = Vec::new();
    let mut windows = Vec::new();
    for s in series {
        let (rows, a_s, f_s) = steady_values(s, options)?;
        let mut used = Vec::new();
        for r in &rows {
            if r.1 > 0.0 && r.2 > 0.0 {
                x.push((r.1 / a_s).ln());
                y.push((r.2 / f_s).ln());
                labels.push(s.file.clone());
                used.push(r.0);
            }
        }
        windows.push(DataWindow::of(&s.file, &used));
        files.push(s.file.clone());
    }
    let name = files.join(", ");
    require_points(&name, x.len(), 1)?;
    if x.iter().all(|v| v.abs() < 1e-12) {
        return Err(FitError::Input {
            file: name,
            message: "the radius never leaves its steady value: the exponent is undetermined"
                .into(),
        });
    }
    let problem = PowerLawProblem { x, y };
    let sol = solve(&problem, &[4.5], 100, &|q| format!("n = {}", q[0]), &["n"])?;
    let n = sol.q[0];
    let mut estimates = EstimateSet::new(&sol);
    estimates.push(Parameter::Exponent, n, &[1.0], true);
    let mut report = finish(
        "power-law",
        &sol,
        estimates.finish(),
        vec![(Parameter::Exponent, 4.5)],
        windows,
        "",
        &name,
        "ln_ft_over_fs",
        &problem.x,
        &problem.y,
        &vec![1.0; problem.y.len()],
    )?;
    for (row, label) in report.residuals.iter_mut().zip(labels) {
        row.run = label;
    }
    report
        .extra
        .insert("files".into(), Extra::Number(series.len() as f64));
    report
        .extra
        .insert("exponent_expected".into(), Extra::Number(4.5));
    report.context = FitContext {
        inputs: FitInputs::PowerLaw(PowerLawInputs {
            options: *options,
            interfacial_share: None,
            friction: None,
            velocity_m_per_s: None,
        }),
        data: series.iter().map(DataSource::of).collect(),
    };
    Ok(report)
}
