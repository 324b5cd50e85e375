//! Plotting: a small figure description (panels of line/marker series, maps) rendered
//! with `plotters` to PNG or SVG, chosen by the file extension. The text is drawn with
//! the bundled DejaVu Sans (`assets/fonts`, licence beside it), so no system font is needed.
//!
//! Physics stays in the library: callers compute the data and describe what to draw.

// A small plotting API shared by the commands: some builders and `plot_fit` (for the
// `fit` commands of another branch) are not used by every build yet.
#![allow(dead_code)]

use std::path::Path;

use anyhow::{anyhow, bail, Context};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The bundled font (DejaVu Sans, Bitstream Vera licence: `assets/fonts/LICENSE-DejaVu.txt`).
static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType file compiled in; failure would be a packaging bug.
        if plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_err() {
            panic!("the bundled font could not be loaded");
        }
    });
}

/// Output format, from the file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Png,
    Svg,
}

/// PNG or SVG from `path`'s extension; anything else is an error naming the choices.
pub fn format_of(path: &Path) -> anyhow::Result<Format> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .as_deref()
    {
        Some("png") => Ok(Format::Png),
        Some("svg") => Ok(Format::Svg),
        _ => bail!(
            "--plot '{}': unknown image format; the file name must end in .png or .svg",
            path.display()
        ),
    }
}

/// A colour-blind-friendly categorical palette (Okabe–Ito, with black last).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(120, 94, 60),   // brown
    RGBColor(0, 0, 0),       // black
];

/// Colour `i` of `n` on a sequential dark-blue → yellow ramp (viridis-like), for
/// families ordered by a parameter (static times, Péclet numbers).
pub fn ramp(i: usize, n: usize) -> RGBColor {
    let t = if n <= 1 {
        0.0
    } else {
        i as f64 / (n - 1) as f64
    };
    // a perceptually ordered ramp, stopping short of pale yellow so lines stay visible
    colormap(0.05 + 0.8 * t)
}

/// Viridis-like colour map on [0, 1].
pub fn colormap(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 6] = [
        (68.0, 1.0, 84.0),
        (65.0, 68.0, 135.0),
        (42.0, 120.0, 142.0),
        (34.0, 168.0, 132.0),
        (122.0, 209.0, 81.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Diverging blue–white–red map on [-1, 1], for signed fields (pore pressure).
pub fn diverging(t: f64) -> RGBColor {
    let t = t.clamp(-1.0, 1.0);
    let (white, blue, red) = (
        (247.0, 247.0, 247.0),
        (33.0, 102.0, 172.0),
        (178.0, 24.0, 43.0),
    );
    let (end, f) = if t < 0.0 { (blue, -t) } else { (red, t) };
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(
        mix(white.0, end.0),
        mix(white.1, end.1),
        mix(white.2, end.2),
    )
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    Line,
    Dashed,
    Dotted,
    Circle,
    OpenCircle,
    Square,
    Diamond,
    Triangle,
    Cross,
}

/// One curve or set of points.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: Option<String>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub color: RGBColor,
    pub mark: Mark,
    /// Line width or marker size in pixels.
    pub size: u32,
}

impl Series {
    /// A solid line.
    pub fn line(x: Vec<f64>, y: Vec<f64>, color: RGBColor) -> Self {
        Series {
            label: None,
            x,
            y,
            color,
            mark: Mark::Line,
            size: 2,
        }
    }
    /// Markers.
    pub fn points(x: Vec<f64>, y: Vec<f64>, color: RGBColor, mark: Mark) -> Self {
        Series {
            label: None,
            x,
            y,
            color,
            mark,
            size: 4,
        }
    }
    /// With a legend entry.
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }
    /// With another mark.
    pub fn mark(mut self, mark: Mark) -> Self {
        self.mark = mark;
        self
    }
    /// With another line width / marker size.
    pub fn size(mut self, size: u32) -> Self {
        self.size = size;
        self
    }
}

/// Where the legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Legend {
    None,
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
    MiddleRight,
}

/// A text placed at data coordinates.
#[derive(Debug, Clone)]
pub struct Note {
    pub x: f64,
    pub y: f64,
    pub text: String,
}

/// An x–y panel.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Caption above the panel, e.g. "(a) contact radius".
    pub title: Option<String>,
    pub x_label: String,
    pub y_label: String,
    pub x_log: bool,
    pub y_log: bool,
    /// Axis limits; default: the data's, with a margin.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    pub series: Vec<Series>,
    pub legend: Legend,
    pub notes: Vec<Note>,
    /// A smaller panel drawn inside this one: (panel, [left, top, width, height] as fractions of the plot area).
    pub inset: Option<(Box<Panel>, [f64; 4])>,
}

impl Panel {
    pub fn new(x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Panel {
            title: None,
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_log: false,
            y_log: false,
            x_range: None,
            y_range: None,
            series: Vec::new(),
            legend: Legend::UpperRight,
            notes: Vec::new(),
            inset: None,
        }
    }
    pub fn title(mut self, t: impl Into<String>) -> Self {
        self.title = Some(t.into());
        self
    }
    pub fn log_x(mut self) -> Self {
        self.x_log = true;
        self
    }
    pub fn log_y(mut self) -> Self {
        self.y_log = true;
        self
    }
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }
    pub fn legend(mut self, l: Legend) -> Self {
        self.legend = l;
        self
    }
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
    pub fn note(mut self, x: f64, y: f64, text: impl Into<String>) -> Self {
        self.notes.push(Note {
            x,
            y,
            text: text.into(),
        });
        self
    }
}

/// A colour map of a scalar on a regular grid (NaN cells are left blank), with a colour bar.
#[derive(Debug, Clone)]
pub struct MapPanel {
    pub title: Option<String>,
    pub x_label: String,
    pub y_label: String,
    /// Cell centres (uniform spacing).
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Row-major values, `values[j * x.len() + i]`.
    pub values: Vec<f64>,
    /// Label of the colour bar.
    pub value_label: String,
    /// Diverging map symmetric around zero (else sequential).
    pub diverging: bool,
    /// A line drawn on top (e.g. the contact line), in data coordinates.
    pub outline: Vec<(f64, f64)>,
    /// Close the outline into a loop.
    pub outline_closed: bool,
}

/// A panel of a figure.
#[derive(Debug, Clone)]
pub enum PanelKind {
    Xy(Panel),
    Map(MapPanel),
}

impl From<Panel> for PanelKind {
    fn from(p: Panel) -> Self {
        PanelKind::Xy(p)
    }
}
impl From<MapPanel> for PanelKind {
    fn from(p: MapPanel) -> Self {
        PanelKind::Map(p)
    }
}

/// Panels on a grid.
#[derive(Debug, Clone)]
pub struct Figure {
    pub panels: Vec<PanelKind>,
    pub columns: usize,
    /// Size of one panel in pixels.
    pub panel_size: (u32, u32),
}

impl Figure {
    pub fn new(panels: Vec<PanelKind>, columns: usize) -> Self {
        Figure {
            panels,
            columns: columns.max(1),
            panel_size: (640, 480),
        }
    }
    pub fn single(panel: impl Into<PanelKind>) -> Self {
        Figure::new(vec![panel.into()], 1)
    }
}

fn plot_err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("plotting failed: {e:?}")
}

/// Draw `figure` into `path` (PNG or SVG from the extension).
pub fn save(figure: &Figure, path: &Path) -> anyhow::Result<()> {
    let format = format_of(path)?;
    register_font();
    if figure.panels.is_empty() {
        bail!("a figure needs at least one panel");
    }
    let rows = figure.panels.len().div_ceil(figure.columns);
    let cols = figure.columns.min(figure.panels.len());
    let size = (
        figure.panel_size.0 * cols as u32,
        figure.panel_size.1 * rows as u32,
    );
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        if !dir.is_dir() {
            bail!(
                "cannot write '{}': no directory '{}'",
                path.display(),
                dir.display()
            );
        }
    }
    match format {
        Format::Png => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            draw_figure(&root, figure, rows, cols)?;
            root.present()
                .map_err(plot_err)
                .with_context(|| format!("cannot write '{}'", path.display()))?;
        }
        Format::Svg => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            draw_figure(&root, figure, rows, cols)?;
            root.present()
                .map_err(plot_err)
                .with_context(|| format!("cannot write '{}'", path.display()))?;
        }
    }
    Ok(())
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
    rows: usize,
    cols: usize,
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(plot_err)?;
    let areas = root.split_evenly((rows, cols));
    for (area, panel) in areas.iter().zip(&figure.panels) {
        match panel {
            PanelKind::Xy(p) => draw_xy(area, p)?,
            PanelKind::Map(m) => draw_map(area, m)?,
        }
    }
    Ok(())
}

fn data_range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        let (l, h) = (lo.log10(), hi.log10());
        let pad = ((h - l) * 0.05).max(0.05);
        (10f64.powf(l - pad), 10f64.powf(h + pad))
    } else {
        let span = hi - lo;
        let pad = if span > 0.0 {
            span * 0.05
        } else {
            lo.abs().max(1.0) * 0.05
        };
        (lo - pad, hi + pad)
    }
}

fn draw_xy<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> anyhow::Result<()> {
    let xs = p
        .x_range
        .unwrap_or_else(|| data_range(p.series.iter().flat_map(|s| s.x.iter().copied()), p.x_log));
    let ys = p
        .y_range
        .unwrap_or_else(|| data_range(p.series.iter().flat_map(|s| s.y.iter().copied()), p.y_log));
    let lx = || {
        (xs.0..xs.1)
            .log_scale()
            .with_key_points(log_ticks(xs.0, xs.1))
    };
    let ly = || {
        (ys.0..ys.1)
            .log_scale()
            .with_key_points(log_ticks(ys.0, ys.1))
    };
    match (p.x_log, p.y_log) {
        (false, false) => chart(area, p, xs.0..xs.1, ys.0..ys.1),
        (true, false) => chart(area, p, lx(), ys.0..ys.1),
        (false, true) => chart(area, p, xs.0..xs.1, ly()),
        (true, true) => chart(area, p, lx(), ly()),
    }
}

/// Tick positions of a log axis: 1-2-5 per decade, or every 1..9 (and halves) on short ranges.
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let pick = |mantissas: &[f64]| -> Vec<f64> {
        let (d0, d1) = (lo.log10().floor() as i32 - 1, hi.log10().ceil() as i32 + 1);
        let mut v = Vec::new();
        for d in d0..=d1 {
            for m in mantissas {
                let t = m * 10f64.powi(d);
                if t >= lo && t <= hi {
                    v.push(t);
                }
            }
        }
        v
    };
    for set in [
        &[1.0][..],
        &[1.0, 2.0, 5.0][..],
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0][..],
        &[1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0][..],
    ] {
        let v = pick(set);
        if v.len() >= 4 {
            return v;
        }
    }
    let mut v: Vec<f64> = (0..=20)
        .map(|k| 10f64.powf(lo.log10() + (hi / lo).log10() * k as f64 / 20.0))
        .map(|t| (t * 100.0).round() / 100.0)
        .filter(|t| *t >= lo && *t <= hi)
        .collect();
    v.dedup();
    v.retain({
        let mut k = 0;
        move |_| {
            k += 1;
            k % 4 == 1
        }
    });
    v
}

/// Tick label: short, without trailing zeros.
fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.0e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

fn chart<DB, X, Y>(area: &DrawingArea<DB, Shift>, p: &Panel, x: X, y: Y) -> anyhow::Result<()>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    chart_sized(area, p, x, y, 1.0)
}

fn chart_sized<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    x: X,
    y: Y,
    scale: f64,
) -> anyhow::Result<()>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let px = |v: f64| ((v * scale).round() as u32).max(8);
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(px(12.0))
        .margin_right(px(22.0))
        .x_label_area_size(px(if scale < 1.0 { 30.0 } else { 58.0 }))
        .y_label_area_size(px(if scale < 1.0 { 44.0 } else { 78.0 }));
    if let Some(t) = &p.title {
        builder.caption(t, (FAMILY, px(21.0)));
    }
    let mut c = builder.build_cartesian_2d(x, y).map_err(plot_err)?;
    let mut mesh = c.configure_mesh();
    mesh.light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(215, 215, 215))
        .axis_style(BLACK.stroke_width(1))
        .label_style((FAMILY, px(16.0)))
        .axis_desc_style((FAMILY, px(19.0)))
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v));
    if scale >= 1.0 {
        mesh.x_desc(p.x_label.as_str()).y_desc(p.y_label.as_str());
    }
    mesh.draw().map_err(plot_err)?;

    let mut any_label = false;
    for s in &p.series {
        let color = s.color;
        let style = ShapeStyle::from(&color).stroke_width(s.size);
        let pts: Vec<(f64, f64)> =
            s.x.iter()
                .zip(&s.y)
                .map(|(a, b)| (*a, *b))
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .collect();
        let size = px(s.size as f64).min(px(s.size as f64)) as i32;
        let size = if scale < 1.0 { size.max(2) } else { size };
        let s_ = size;
        let d = size + 1;
        let fill = ShapeStyle::from(&color).filled();
        let open = ShapeStyle::from(&color).stroke_width(2);
        let square = move |s: i32| vec![(-s, -s), (s, -s), (s, s), (-s, s), (-s, -s)];
        let diamond = move |d: i32| vec![(0, -d), (d, 0), (0, d), (-d, 0), (0, -d)];
        let triangle = move |d: i32| vec![(0, -d), (d, d * 3 / 4), (-d, d * 3 / 4), (0, -d)];
        let pts = pts.into_iter();
        let anno = match s.mark {
            Mark::Line => c.draw_series(LineSeries::new(pts, style)),
            Mark::Dashed => c.draw_series(DashedLineSeries::new(pts, 10, 6, style)),
            Mark::Dotted => c.draw_series(DashedLineSeries::new(pts, 3, 5, style)),
            Mark::Circle => c.draw_series(pts.map(|q| Circle::new(q, s_, fill))),
            Mark::OpenCircle => c.draw_series(pts.map(|q| Circle::new(q, s_, open))),
            Mark::Cross => c.draw_series(pts.map(|q| Cross::new(q, s_, open))),
            Mark::Square => {
                c.draw_series(pts.map(|q| EmptyElement::at(q) + PathElement::new(square(s_), open)))
            }
            Mark::Diamond => {
                c.draw_series(pts.map(|q| EmptyElement::at(q) + PathElement::new(diamond(d), open)))
            }
            Mark::Triangle => c.draw_series(
                pts.map(|q| EmptyElement::at(q) + PathElement::new(triangle(d), open)),
            ),
        }
        .map_err(plot_err)?;
        if let Some(l) = &s.label {
            any_label = true;
            let width = s.size;
            let a = anno.label(l.as_str());
            let line = ShapeStyle::from(&color).stroke_width(width);
            match s.mark {
                Mark::Line | Mark::Dashed | Mark::Dotted => {
                    a.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], line))
                }
                Mark::Circle => a.legend(move |(x, y)| Circle::new((x + 12, y), 5, fill)),
                Mark::OpenCircle => a.legend(move |(x, y)| Circle::new((x + 12, y), 5, open)),
                Mark::Cross => a.legend(move |(x, y)| Cross::new((x + 12, y), 5, open)),
                Mark::Square => a.legend(move |(x, y)| {
                    EmptyElement::at((x + 12, y)) + PathElement::new(square(5), open)
                }),
                Mark::Diamond => a.legend(move |(x, y)| {
                    EmptyElement::at((x + 12, y)) + PathElement::new(diamond(6), open)
                }),
                Mark::Triangle => a.legend(move |(x, y)| {
                    EmptyElement::at((x + 12, y)) + PathElement::new(triangle(6), open)
                }),
            };
        }
    }
    for n in &p.notes {
        c.draw_series(std::iter::once(Text::new(
            n.text.clone(),
            (n.x, n.y),
            (FAMILY, px(16.0)).into_font().color(&BLACK),
        )))
        .map_err(plot_err)?;
    }
    if any_label && p.legend != Legend::None {
        let pos = match p.legend {
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
            Legend::MiddleRight => SeriesLabelPosition::MiddleRight,
            _ => SeriesLabelPosition::UpperRight,
        };
        c.configure_series_labels()
            .position(pos)
            .label_font((FAMILY, px(15.0)))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .margin(px(8.0))
            .draw()
            .map_err(plot_err)?;
    }
    if let Some((inset, [left, top, width, height])) = &p.inset {
        let plot = c.plotting_area();
        let (w, h) = plot.dim_in_pixel();
        let (ox, oy) = (
            plot.get_base_pixel().0 - area.get_base_pixel().0,
            plot.get_base_pixel().1 - area.get_base_pixel().1,
        );
        let x0 = ox + (left * w as f64) as i32;
        let y0 = oy + (top * h as f64) as i32;
        let sub = area.clone().shrink(
            (x0, y0),
            ((width * w as f64) as u32, (height * h as f64) as u32),
        );
        sub.fill(&WHITE).map_err(plot_err)?;
        let xs = inset.x_range.unwrap_or_else(|| {
            data_range(inset.series.iter().flat_map(|s| s.x.iter().copied()), false)
        });
        let ys = inset.y_range.unwrap_or_else(|| {
            data_range(inset.series.iter().flat_map(|s| s.y.iter().copied()), false)
        });
        chart_sized(&sub, inset, xs.0..xs.1, ys.0..ys.1, 0.75)?;
        let (sw, sh) = sub.dim_in_pixel();
        sub.draw(&Rectangle::new(
            [(0, 0), (sw as i32 - 1, sh as i32 - 1)],
            RGBColor(120, 120, 120).stroke_width(1),
        ))
        .map_err(plot_err)?;
    }
    Ok(())
}

fn draw_map<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, m: &MapPanel) -> anyhow::Result<()> {
    let (nx, ny) = (m.x.len(), m.y.len());
    if nx < 2 || ny < 2 || m.values.len() != nx * ny {
        bail!("a map needs at least 2 x 2 cells and one value per cell");
    }
    let (dx, dy) = ((m.x[1] - m.x[0]).abs(), (m.y[1] - m.y[0]).abs());
    let (lo, hi) = data_range(m.values.iter().copied(), false);
    let (lo, hi) = if m.diverging {
        let b = lo.abs().max(hi.abs());
        (-b, b)
    } else {
        (lo, hi)
    };
    let color_of = |v: f64| {
        if m.diverging {
            diverging(v / hi)
        } else {
            colormap((v - lo) / (hi - lo))
        }
    };
    let (w, _h) = area.dim_in_pixel();
    let bar_width = 150u32.min(w / 4);
    let (main, bar) = area.split_horizontally(w - bar_width);
    let xr = (m.x[0] - dx / 2.0)..(m.x[nx - 1] + dx / 2.0);
    let yr = (m.y[0] - dy / 2.0)..(m.y[ny - 1] + dy / 2.0);
    let mut builder = ChartBuilder::on(&main);
    builder
        .margin(12)
        .x_label_area_size(58)
        .y_label_area_size(70);
    if let Some(t) = &m.title {
        builder.caption(t, (FAMILY, 21));
    }
    let mut c = builder.build_cartesian_2d(xr, yr).map_err(plot_err)?;
    c.configure_mesh()
        .disable_mesh()
        .axis_style(BLACK.stroke_width(1))
        .label_style((FAMILY, 16))
        .axis_desc_style((FAMILY, 19))
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .x_desc(m.x_label.as_str())
        .y_desc(m.y_label.as_str())
        .draw()
        .map_err(plot_err)?;
    c.draw_series(m.y.iter().enumerate().flat_map(|(j, &y)| {
        let values = &m.values;
        let xs = &m.x;
        xs.iter().enumerate().filter_map(move |(i, &x)| {
            let v = values[j * nx + i];
            v.is_finite().then(|| {
                Rectangle::new(
                    [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                    color_of(v).filled(),
                )
            })
        })
    }))
    .map_err(plot_err)?;
    if m.outline.len() > 1 {
        let mut pts = m.outline.clone();
        if m.outline_closed {
            pts.push(pts[0]);
        }
        c.draw_series(LineSeries::new(pts, BLACK.stroke_width(2)))
            .map_err(plot_err)?;
    }
    // colour bar
    let mut bb = ChartBuilder::on(&bar);
    bb.margin_top(if m.title.is_some() { 46 } else { 14 })
        .margin_bottom(70)
        .margin_right(14)
        .margin_left(24)
        .caption(m.value_label.as_str(), (FAMILY, 17));
    let mut cb = bb
        .set_label_area_size(LabelAreaPosition::Right, 52)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(plot_err)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style((FAMILY, 14))
        .y_labels(6)
        .y_label_formatter(&|v| tick(*v))
        .draw()
        .map_err(plot_err)?;
    let steps = 100;
    cb.draw_series((0..steps).map(|k| {
        let a = lo + (hi - lo) * k as f64 / steps as f64;
        let b = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
        Rectangle::new([(0.0, a), (1.0, b)], color_of(0.5 * (a + b)).filled())
    }))
    .map_err(plot_err)?;
    Ok(())
}

/// Data, fitted curve and residuals of a fit: two stacked panels (top: data as
/// markers and the fitted curve as a line; bottom: residuals against x with a zero line).
///
/// For the `fit` commands: `data` and `fitted` are (x, y) samples (the fitted curve may
/// be sampled more finely than the data), `residuals` are (x, data − model), and `labels`
/// gives the axis titles and the legend entries. Writes PNG or SVG from `path`'s extension.
pub fn plot_fit(
    path: &Path,
    data: &[(f64, f64)],
    fitted: &[(f64, f64)],
    residuals: &[(f64, f64)],
    labels: &FitLabels,
) -> anyhow::Result<()> {
    let split = |v: &[(f64, f64)]| -> (Vec<f64>, Vec<f64>) { v.iter().copied().unzip() };
    let (dx, dy) = split(data);
    let (fx, fy) = split(fitted);
    let (rx, ry) = split(residuals);
    let top = Panel::new(labels.x.as_str(), labels.y.as_str())
        .title(labels.title.as_str())
        .with(Series::points(dx, dy, PALETTE[7], Mark::OpenCircle).label(labels.data.as_str()))
        .with(Series::line(fx, fy, PALETTE[1]).label(labels.fitted.as_str()))
        .legend(Legend::LowerRight);
    let x0 = rx.iter().copied().fold(f64::INFINITY, f64::min);
    let x1 = rx.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let bottom = Panel::new(
        labels.x.as_str(),
        format!("residual ({})", labels.residual_unit),
    )
    .title("residuals: data − fit")
    .with(Series::line(vec![x0, x1], vec![0.0, 0.0], RGBColor(150, 150, 150)).mark(Mark::Dashed))
    .with(Series::points(rx, ry, PALETTE[0], Mark::Circle).size(3))
    .legend(Legend::None);
    let mut fig = Figure::new(vec![top.into(), bottom.into()], 1);
    fig.panel_size = (720, 420);
    save(&fig, path)
}

/// Texts of a fit plot (see [`plot_fit`]).
#[derive(Debug, Clone)]
pub struct FitLabels {
    pub title: String,
    pub x: String,
    pub y: String,
    pub data: String,
    pub fitted: String,
    pub residual_unit: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension() {
        assert_eq!(format_of(Path::new("a.png")).unwrap(), Format::Png);
        assert_eq!(format_of(Path::new("a.SVG")).unwrap(), Format::Svg);
        assert!(format_of(Path::new("a.pdf")).is_err());
        assert!(format_of(Path::new("a")).is_err());
    }

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(0.5), "0.5");
        assert_eq!(tick(10.0), "10");
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(1.25), "1.25");
    }

    #[test]
    fn fit_plot_writes_png_and_svg() {
        let dir = std::env::temp_dir().join(format!("poroslide-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let data: Vec<(f64, f64)> = (0..20).map(|i| (i as f64, (i as f64).sqrt())).collect();
        let fitted: Vec<(f64, f64)> = (0..200)
            .map(|i| (i as f64 / 10.0, (i as f64 / 10.0).sqrt()))
            .collect();
        let res: Vec<(f64, f64)> = data.iter().map(|(x, _)| (*x, 0.01 * x.sin())).collect();
        let labels = FitLabels {
            title: "fit".into(),
            x: "t (s)".into(),
            y: "a (µm)".into(),
            data: "data".into(),
            fitted: "fit".into(),
            residual_unit: "µm".into(),
        };
        for name in ["fit.png", "fit.svg"] {
            let p = dir.join(name);
            plot_fit(&p, &data, &fitted, &res, &labels).unwrap();
            assert!(std::fs::metadata(&p).unwrap().len() > 1000);
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
