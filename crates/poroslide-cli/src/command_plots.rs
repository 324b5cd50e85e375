//! `--plot FILE.png|FILE.svg` of the simulation commands: what each command draws.

use std::path::Path;

use poroslide::{ContactState, ProtocolReport};

use crate::args::OutputArgs;
use crate::plot::{ramp, save, Figure, Legend, MapPanel, Mark, Panel, Series, PALETTE};

/// Fail early (exit 2) on a `--plot` file name that is neither .png nor .svg.
pub fn check(output: &OutputArgs) -> anyhow::Result<()> {
    if let Some(p) = &output.plot {
        crate::plot::format_of(p)?;
    }
    Ok(())
}

/// `indent`: a(t).
pub fn indent(path: &Path, dpi: u32, t_s: &[f64], a_m: &[f64], title: &str) -> anyhow::Result<()> {
    let panel = Panel::new("time t (s)", "contact radius a (µm)")
        .title(title)
        .legend(Legend::None)
        .with(Series::line(
            t_s.to_vec(),
            a_m.iter().map(|a| a * 1e6).collect(),
            PALETTE[0],
        ));
    save(&Figure::single(panel), path, dpi)
}

/// `slide` and `run`: a(t) and Ft(t), one curve per run; `sliding` picks t_sli (else t_tot).
pub fn transients(
    path: &Path,
    dpi: u32,
    runs: &[(String, &ProtocolReport)],
    sliding: bool,
    title: &str,
) -> anyhow::Result<()> {
    let x_label = if sliding {
        "sliding time t_sli (s)"
    } else {
        "time t (s)"
    };
    let mut pa = Panel::new(x_label, "contact radius a (µm)")
        .title(format!("(a) {title}"))
        .legend(Legend::LowerRight);
    // Ft/F: the scaling law's prefactor is unknown, so the absolute friction is not a
    // prediction (the CSV has ft_n)
    let mut pf = Panel::new(x_label, "Ft / F  (friction over normal load)")
        .title("(b) friction (scaling law P28, prefactor as is)")
        .legend(Legend::LowerRight);
    let n = runs.len();
    for (i, (name, r)) in runs.iter().enumerate() {
        let c = if n <= 1 { PALETTE[0] } else { ramp(i, n) };
        let x: Vec<f64> = r
            .samples
            .iter()
            .map(|s| if sliding { s.t_sli_s } else { s.t_tot_s })
            .collect();
        let a = Series::line(
            x.clone(),
            r.samples.iter().map(|s| s.a_m * 1e6).collect(),
            c,
        );
        let f = Series::line(x, r.samples.iter().map(|s| s.ft_over_f).collect(), c);
        if n > 1 {
            pa.series.push(a.label(name.as_str()));
            pf.series.push(f.label(name.as_str()));
        } else {
            pa.series.push(a);
            pf.series.push(f);
        }
    }
    save(&Figure::new(vec![pa.into(), pf.into()], 2), path, dpi)
}

/// `steady`: a_s/a0 and ζ, and Ft/F, against Pe0.
pub fn steady(path: &Path, dpi: u32, states: &[ContactState]) -> anyhow::Result<()> {
    let x: Vec<f64> = states.iter().map(|s| s.pe0).collect();
    let single = states.len() == 1;
    let mk = |y: Vec<f64>, c| {
        if single {
            Series::points(x.clone(), y, c, Mark::Circle)
        } else {
            Series::line(x.clone(), y, c)
        }
    };
    let shape = Panel::new("Pe0 = τ v / a0", "a_s / a0,  ζ")
        .title("(a) steady contact shape")
        .legend(Legend::LowerLeft)
        .with(mk(states.iter().map(|s| s.abar).collect(), PALETTE[0]).label("a_s / a0"))
        .with(mk(states.iter().map(|s| s.zeta).collect(), PALETTE[1]).label("ζ"));
    let fric = Panel::new("Pe0 = τ v / a0", "Ft / F")
        .title("(b) steady friction (P28, prefactor as is)")
        .legend(Legend::None)
        .with(mk(
            states
                .iter()
                .map(|s| s.friction_ratio.unwrap_or(0.0))
                .collect(),
            PALETTE[0],
        ));
    save(&Figure::new(vec![shape.into(), fric.into()], 2), path, dpi)
}

/// `stiction-map`: critical static time against Pe0, and the peak height at a given static time.
pub fn stiction(
    path: &Path,
    dpi: u32,
    pe0: &[f64],
    critical_s: &[Option<f64>],
    peak: Option<(&[Option<f64>], f64)>,
) -> anyhow::Result<()> {
    let (x, y): (Vec<f64>, Vec<f64>) = pe0
        .iter()
        .zip(critical_s)
        .filter_map(|(p, t)| t.map(|t| (*p, t)))
        .unzip();
    let tc = Panel::new("Pe0 = τ v / a0", "critical static time t_c (s)")
        .title("(a) a friction peak appears for t_sta > t_c")
        .log_y()
        .legend(Legend::None)
        .with(Series::line(x, y, PALETTE[0]));
    let mut panels = vec![tc.into()];
    if let Some((heights, t_sta)) = peak {
        let (x, y): (Vec<f64>, Vec<f64>) = pe0
            .iter()
            .zip(heights)
            .map(|(p, h)| (*p, h.unwrap_or(1.0)))
            .unzip();
        panels.push(
            Panel::new("Pe0 = τ v / a0", "peak height Ft_peak / F_s")
                .title(format!("(b) after t_sta = {t_sta} s (1: no peak)"))
                .legend(Legend::None)
                .with(Series::line(x, y, PALETTE[1]))
                .into(),
        );
    }
    let cols = panels.len();
    save(&Figure::new(panels, cols), path, dpi)
}

/// `field`: the axis profile.
pub fn field_axis(
    path: &Path,
    dpi: u32,
    x: &[f64],
    p: &[f64],
    s: &[f64],
    e: &[f64],
    title: &str,
) -> anyhow::Result<()> {
    let panel = Panel::new("x / a  (y = 0; sliding towards +x)", "stress / P")
        .title(title)
        .legend(Legend::LowerLeft)
        .with(Series::line(x.to_vec(), p.to_vec(), PALETTE[0]).label("pore pressure p/P"))
        .with(Series::line(x.to_vec(), s.to_vec(), PALETTE[1]).label("contact stress σ/P"))
        .with(Series::line(x.to_vec(), e.to_vec(), PALETTE[2]).label("elastic stress"));
    save(&Figure::single(panel), path, dpi)
}

/// `field --grid`: maps of p/P and σ/P (NaN outside the contact).
pub fn field_grid(
    path: &Path,
    dpi: u32,
    x: &[f64],
    y: &[f64],
    p: Vec<f64>,
    s: Vec<f64>,
) -> anyhow::Result<()> {
    let mk = |title: &str, values: Vec<f64>, label: &str| MapPanel {
        title: Some(title.into()),
        x_label: "x / a".into(),
        y_label: "y / a".into(),
        x: x.to_vec(),
        y: y.to_vec(),
        values,
        value_label: label.into(),
        diverging: true,
        outline: Vec::new(),
        outline_closed: false,
    };
    let mut fig = Figure::new(
        vec![
            mk("(a) pore pressure", p, "p/P").into(),
            mk("(b) contact stress", s, "σ/P").into(),
        ],
        2,
    );
    fig.panel_size = (700, 560);
    save(&fig, path, dpi)
}

/// `images measure`: the front radius a(t) and the rear radius on the sliding axis
/// (µm), and ζ = rear/front, against time; frames without a value are left out.
pub fn images(
    path: &Path,
    dpi: u32,
    t_s: &[f64],
    a_m: &[Option<f64>],
    rear_m: &[Option<f64>],
    zeta: &[Option<f64>],
    title: &str,
) -> anyhow::Result<()> {
    let pick = |v: &[Option<f64>], scale: f64| -> (Vec<f64>, Vec<f64>) {
        t_s.iter()
            .zip(v)
            .filter_map(|(&t, y)| y.map(|y| (t, y * scale)))
            .unzip()
    };
    let (ta, a) = pick(a_m, 1e6);
    let (tr, r) = pick(rear_m, 1e6);
    let (tz, z) = pick(zeta, 1.0);
    let pa = Panel::new("time t (s)", "radius (µm)")
        .title(format!("(a) {title}"))
        .legend(Legend::LowerRight)
        .with(Series::points(ta, a, PALETTE[0], Mark::Circle).label("front radius a"))
        .with(Series::points(tr, r, PALETTE[1], Mark::OpenCircle).label("rear radius"));
    let pz = Panel::new("time t (s)", "ζ = rear / front radius")
        .title("(b) asymmetry of the contact")
        .legend(Legend::None)
        .with(Series::points(tz, z, PALETTE[2], Mark::Diamond));
    save(&Figure::new(vec![pa.into(), pz.into()], 2), path, dpi)
}
