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
/// The font family name the bundled font is registered under.
pub const FAMILY: &str = "sans-serif";

/// Register the bundled font with plotters (once per process).
pub fn register_font() {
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
    /// Legend entry (none: not in the legend).
    pub label: Option<String>,
    /// Name in figure data files when it differs from the legend entry (e.g. a
    /// series described by a combined legend); default: the label.
    pub name: Option<String>,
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
            name: None,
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
            name: None,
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
    /// With a name in figure data files (see [`Series::name`]).
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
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

/// PNG resolution unless told otherwise (`--dpi`). Figures are laid out at
/// [`LAYOUT_DPI`] (a 640 × 480 px panel is 6.4 × 4.8 in) and scaled to the resolution
/// asked for, so a figure looks the same at every resolution.
pub const DEFAULT_DPI: u32 = 200;
/// The resolution at which panel sizes, fonts and line widths are specified.
pub const LAYOUT_DPI: u32 = 100;
/// Accepted PNG resolutions.
pub const DPI_RANGE: std::ops::RangeInclusive<u32> = 50..=600;

/// Draw `figure` into `path` (PNG or SVG from the extension); a PNG at `dpi` dots
/// per inch (see [`DEFAULT_DPI`]), an SVG at its layout size (it is vector graphics).
///
/// PNGs are drawn at twice their size and averaged down 2 × 2 (up to 400 dpi), which
/// anti-aliases lines, markers and text: the bitmap backend draws without it.
pub fn save(figure: &Figure, path: &Path, dpi: u32) -> anyhow::Result<()> {
    if !DPI_RANGE.contains(&dpi) {
        bail!(
            "--dpi: expected {} to {} dots per inch, got {dpi}",
            DPI_RANGE.start(),
            DPI_RANGE.end()
        );
    }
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
            let scale = f64::from(dpi) / f64::from(LAYOUT_DPI);
            let supersample: u32 = if dpi <= 400 { 2 } else { 1 };
            let scaled = |n: u32| ((f64::from(n) * scale).round() as u32).max(1);
            let (w, h) = (scaled(size.0), scaled(size.1));
            let (bw, bh) = (w * supersample, h * supersample);
            let mut big = vec![0u8; bw as usize * bh as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut big, (bw, bh)).into_drawing_area();
                draw_figure(&root, figure, rows, cols, scale * f64::from(supersample))?;
                root.present().map_err(plot_err)?;
            }
            let small = downsample(&big, (bw, bh), supersample);
            let mut out = BitMapBackend::new(path, (w, h));
            out.blit_bitmap((0, 0), (w, h), &small).map_err(plot_err)?;
            out.present()
                .map_err(plot_err)
                .with_context(|| format!("cannot write '{}'", path.display()))?;
        }
        Format::Svg => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            draw_figure(&root, figure, rows, cols, 1.0)?;
            root.present()
                .map_err(plot_err)
                .with_context(|| format!("cannot write '{}'", path.display()))?;
        }
    }
    Ok(())
}

/// Averages `factor × factor` blocks of an RGB buffer of `size` pixels.
fn downsample(rgb: &[u8], size: (u32, u32), factor: u32) -> Vec<u8> {
    if factor == 1 {
        return rgb.to_vec();
    }
    let (w, h) = (size.0 / factor, size.1 / factor);
    let (f, bw) = (factor as usize, size.0 as usize);
    let mut out = vec![0u8; w as usize * h as usize * 3];
    for y in 0..h as usize {
        for x in 0..w as usize {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..f {
                    for dx in 0..f {
                        sum += u32::from(rgb[((y * f + dy) * bw + x * f + dx) * 3 + c]);
                    }
                }
                let n = (f * f) as u32;
                out[(y * w as usize + x) * 3 + c] = ((sum + n / 2) / n) as u8;
            }
        }
    }
    out
}

/// `scale`: device pixels per layout pixel (1 for SVG).
fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
    rows: usize,
    cols: usize,
    scale: f64,
) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(plot_err)?;
    let areas = root.split_evenly((rows, cols));
    for (area, panel) in areas.iter().zip(&figure.panels) {
        match panel {
            PanelKind::Xy(p) => draw_xy(area, p, scale)?,
            PanelKind::Map(m) => draw_map(area, m, scale)?,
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

fn draw_xy<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    scale: f64,
) -> anyhow::Result<()> {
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
    let spans = (xs.1 - xs.0, ys.1 - ys.0);
    match (p.x_log, p.y_log) {
        (false, false) => chart_sized(area, p, xs.0..xs.1, ys.0..ys.1, scale, false, spans),
        (true, false) => chart_sized(area, p, lx(), ys.0..ys.1, scale, false, spans),
        (false, true) => chart_sized(area, p, xs.0..xs.1, ly(), scale, false, spans),
        (true, true) => chart_sized(area, p, lx(), ly(), scale, false, spans),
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

/// Tick label: short, without trailing zeros; `span` is the axis range, below whose
/// 1e-9 a value is a rounding residue of zero (a tick at −1e-16 is labelled 0).
fn tick(v: f64, span: f64) -> String {
    if v == 0.0 || v.abs() <= 1e-9 * span.abs() {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        // up to three significant digits: 2.5e-7, not a rounded 2e-7 beside 3e-7
        let s = format!("{v:.2e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// One x–y chart; `scale` converts layout pixels to device pixels, `inset` drops the
/// axis titles and shrinks the label areas, `spans` are the axis ranges (for ticks).
fn chart_sized<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    x: X,
    y: Y,
    scale: f64,
    inset: bool,
    spans: (f64, f64),
) -> anyhow::Result<()>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let px = |v: f64| ((v * scale).round() as u32).max(1);
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(px(12.0))
        .margin_right(px(22.0))
        .x_label_area_size(px(if inset { 30.0 } else { 58.0 }))
        .y_label_area_size(px(if inset { 44.0 } else { 78.0 }));
    if let Some(t) = &p.title {
        builder.caption(subscripts(t), (FAMILY, px(21.0)));
    }
    let mut c = builder.build_cartesian_2d(x, y).map_err(plot_err)?;
    let mut mesh = c.configure_mesh();
    let (x_desc, y_desc) = (subscripts(&p.x_label), subscripts(&p.y_label));
    let x_tick = |v: &f64| tick(*v, spans.0);
    let y_tick = |v: &f64| tick(*v, spans.1);
    mesh.light_line_style(RGBColor(235, 235, 235).stroke_width(px(1.0)))
        .bold_line_style(RGBColor(215, 215, 215).stroke_width(px(1.0)))
        .axis_style(BLACK.stroke_width(px(1.0)))
        .set_all_tick_mark_size(px(5.0))
        .label_style((FAMILY, px(16.0)))
        .axis_desc_style((FAMILY, px(19.0)))
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick);
    if !inset {
        mesh.x_desc(x_desc.as_str()).y_desc(y_desc.as_str());
    }
    mesh.draw().map_err(plot_err)?;

    // Draw order: lines first, then markers, so that markers are never hidden
    // under a line; within each, in the order given.
    let is_line = |m: Mark| matches!(m, Mark::Line | Mark::Dashed | Mark::Dotted);
    let order: Vec<&Series> = p
        .series
        .iter()
        .filter(|s| is_line(s.mark))
        .chain(p.series.iter().filter(|s| !is_line(s.mark)))
        .collect();
    let mut legend_entries: Vec<(usize, String)> = Vec::new();
    let mut drawn_points: Vec<(f64, f64)> = Vec::new();
    for s in order {
        let color = s.color;
        let width = px(f64::from(s.size));
        let style = ShapeStyle::from(&color).stroke_width(width);
        let pts: Vec<(f64, f64)> =
            s.x.iter()
                .zip(&s.y)
                .map(|(a, b)| (*a, *b))
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .collect();
        drawn_points.extend(pts.iter().copied());
        if is_line(s.mark) {
            // midpoints too, so that a legend box across a long segment counts as covering it
            drawn_points.extend(
                pts.windows(2)
                    .map(|w| (0.5 * (w[0].0 + w[1].0), 0.5 * (w[0].1 + w[1].1))),
            );
        }
        let marker = (f64::from(s.size) * scale).round().max(2.0) as i32;
        let d = marker + (scale.round() as i32).max(1);
        let fill = ShapeStyle::from(&color).filled();
        let open = ShapeStyle::from(&color).stroke_width(px(2.0));
        let square = move |s: i32| vec![(-s, -s), (s, -s), (s, s), (-s, s), (-s, -s)];
        let diamond = move |d: i32| vec![(0, -d), (d, 0), (0, d), (-d, 0), (0, -d)];
        let triangle = move |d: i32| vec![(0, -d), (d, d * 3 / 4), (-d, d * 3 / 4), (0, -d)];
        let (dash, gap) = match s.mark {
            Mark::Dotted => (px(3.0), px(5.0)),
            _ => (px(10.0), px(6.0)),
        };
        let it = pts.into_iter();
        let anno = match s.mark {
            Mark::Line => c.draw_series(LineSeries::new(it, style)),
            Mark::Dashed | Mark::Dotted => {
                c.draw_series(DashedLineSeries::new(it, dash, gap, style))
            }
            Mark::Circle => c.draw_series(it.map(|q| Circle::new(q, marker, fill))),
            Mark::OpenCircle => c.draw_series(it.map(|q| Circle::new(q, marker, open))),
            Mark::Cross => c.draw_series(it.map(|q| Cross::new(q, marker, open))),
            Mark::Square => c.draw_series(
                it.map(|q| EmptyElement::at(q) + PathElement::new(square(marker), open)),
            ),
            Mark::Diamond => {
                c.draw_series(it.map(|q| EmptyElement::at(q) + PathElement::new(diamond(d), open)))
            }
            Mark::Triangle => {
                c.draw_series(it.map(|q| EmptyElement::at(q) + PathElement::new(triangle(d), open)))
            }
        }
        .map_err(plot_err)?;
        let Some(label) = &s.label else { continue };
        // legends keep the order the caller gave, whatever the draw order
        let position = p
            .series
            .iter()
            .position(|t| std::ptr::eq(t, s))
            .unwrap_or(0);
        legend_entries.push((position, label.clone()));
        let a = anno.label(subscripts(label));
        let (len, r) = (px(24.0) as i32, px(5.0) as i32);
        match s.mark {
            Mark::Line => {
                a.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + len, y)], style))
            }
            // the legend shows the dash pattern of its series
            Mark::Dashed => {
                let (d, g) = (dash as i32, gap as i32);
                a.legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (d, 0)], style)
                        + PathElement::new(vec![(d + g, 0), ((2 * d + g).min(len), 0)], style)
                })
            }
            Mark::Dotted => {
                let (d, g) = (dash as i32, gap as i32);
                a.legend(move |(x, y)| {
                    let dot = |k: i32| {
                        PathElement::new(vec![(k * (d + g), 0), (k * (d + g) + d, 0)], style)
                    };
                    EmptyElement::at((x, y)) + dot(0) + dot(1) + dot(2)
                })
            }
            Mark::Circle => a.legend(move |(x, y)| Circle::new((x + len / 2, y), r, fill)),
            Mark::OpenCircle => a.legend(move |(x, y)| Circle::new((x + len / 2, y), r, open)),
            Mark::Cross => a.legend(move |(x, y)| Cross::new((x + len / 2, y), r, open)),
            Mark::Square => a.legend(move |(x, y)| {
                EmptyElement::at((x + len / 2, y)) + PathElement::new(square(r), open)
            }),
            Mark::Diamond => a.legend(move |(x, y)| {
                EmptyElement::at((x + len / 2, y)) + PathElement::new(diamond(r + 1), open)
            }),
            Mark::Triangle => a.legend(move |(x, y)| {
                EmptyElement::at((x + len / 2, y)) + PathElement::new(triangle(r + 1), open)
            }),
        };
    }
    for n in &p.notes {
        c.draw_series(std::iter::once(Text::new(
            subscripts(&n.text),
            (n.x, n.y),
            (FAMILY, px(16.0)).into_font().color(&BLACK),
        )))
        .map_err(plot_err)?;
    }
    if !legend_entries.is_empty() && p.legend != Legend::None {
        let font = (FAMILY, px(15.0)).into_font();
        let (margin, entry) = (px(8.0), px(30.0));
        // the box plotters draws: the text block, the legend entry and the margins
        let mut block = MultiLineText::<_, String>::new((0, 0), font.clone());
        legend_entries.sort_by_key(|e| e.0);
        for (_, l) in &legend_entries {
            block.push_line(subscripts(l));
        }
        let (w, h) = block.estimate_dimension().map_err(plot_err)?;
        let size = (w + (entry + 2 * margin) as i32, h + 2 * margin as i32);
        let screen: Vec<(i32, i32)> = drawn_points.iter().map(|q| c.backend_coord(q)).collect();
        let corner = legend_corner(
            &c.plotting_area().get_pixel_range(),
            size,
            p.legend,
            &screen,
        );
        c.configure_series_labels()
            .position(SeriesLabelPosition::Coordinate(corner.0, corner.1))
            .legend_area_size(entry)
            .label_font(font.clone())
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(160, 160, 160))
            .margin(margin)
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
        chart_sized(
            &sub,
            inset,
            xs.0..xs.1,
            ys.0..ys.1,
            0.75 * scale,
            true,
            (xs.1 - xs.0, ys.1 - ys.0),
        )?;
        let (sw, sh) = sub.dim_in_pixel();
        sub.draw(&Rectangle::new(
            [(0, 0), (sw as i32 - 1, sh as i32 - 1)],
            RGBColor(120, 120, 120).stroke_width(px(1.0)),
        ))
        .map_err(plot_err)?;
    }
    Ok(())
}

/// Where the legend box of `size` (pixels) goes inside the plotting area `range`:
/// the preferred corner if the box covers none of the drawn `points` (device
/// pixels), else the first other place that covers none (corners, then edge
/// middles), else the place that covers fewest. Returns the box's top-left corner
/// relative to the plotting area.
fn legend_corner(
    range: &(std::ops::Range<i32>, std::ops::Range<i32>),
    size: (i32, i32),
    preferred: Legend,
    points: &[(i32, i32)],
) -> (i32, i32) {
    let (w, h) = (range.0.end - range.0.start, range.1.end - range.1.start);
    let pad = 5;
    let (left, right, middle_x) = (pad, w - size.0 - pad, (w - size.0) / 2);
    let (top, bottom, middle_y) = (pad, h - size.1 - pad, (h - size.1) / 2);
    let corner = |l: Legend| match l {
        Legend::UpperLeft => (left, top),
        Legend::LowerLeft => (left, bottom),
        Legend::LowerRight => (right, bottom),
        Legend::MiddleRight => (right, middle_y),
        Legend::UpperRight | Legend::None => (right, top),
    };
    let candidates = [
        corner(preferred),
        corner(Legend::UpperRight),
        corner(Legend::UpperLeft),
        corner(Legend::LowerRight),
        corner(Legend::LowerLeft),
        corner(Legend::MiddleRight),
        (middle_x, top),
        (middle_x, bottom),
        (left, middle_y),
    ];
    let covered = |(x0, y0): (i32, i32)| {
        let slack = 3;
        points
            .iter()
            .map(|&(x, y)| (x - range.0.start, y - range.1.start))
            .filter(|&(x, y)| {
                x >= x0 - slack
                    && x <= x0 + size.0 + slack
                    && y >= y0 - slack
                    && y <= y0 + size.1 + slack
            })
            .count()
    };
    let mut best = (usize::MAX, candidates[0]);
    for c in candidates {
        let n = covered(c);
        if n == 0 {
            return c;
        }
        if n < best.0 {
            best = (n, c);
        }
    }
    best.1
}

/// Subscripts as subscript glyphs for drawing: `a_s` → aₛ, `t_sli` → tₛₗᵢ, `a0` →
/// a₀, `Pe0` → Pe₀. A `_` run with a letter that has no subscript glyph stays as
/// written; data files keep the plain spelling.
pub fn subscripts(text: &str) -> String {
    fn sub(c: char) -> Option<char> {
        Some(match c {
            '0'..='9' => char::from_u32(0x2080 + (c as u32 - '0' as u32))?,
            'a' => 'ₐ',
            'e' => 'ₑ',
            'o' => 'ₒ',
            'x' => 'ₓ',
            'h' => 'ₕ',
            'k' => 'ₖ',
            'l' => 'ₗ',
            'm' => 'ₘ',
            'n' => 'ₙ',
            'p' => 'ₚ',
            's' => 'ₛ',
            't' => 'ₜ',
            'i' => 'ᵢ',
            'r' => 'ᵣ',
            'u' => 'ᵤ',
            'v' => 'ᵥ',
            _ => return None,
        })
    }
    let chars: Vec<char> = text.chars().collect();
    let word = |c: char| c.is_alphanumeric();
    let mut out = String::with_capacity(text.len() + 8);
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let after_letter = i > 0 && chars[i - 1].is_alphabetic();
        if c == '_' && after_letter {
            let run: Vec<char> = chars[i + 1..]
                .iter()
                .copied()
                .take_while(|c| c.is_ascii_alphanumeric())
                .collect();
            let glyphs: Option<String> = run.iter().map(|&c| sub(c)).collect();
            if let (false, Some(g)) = (run.is_empty(), glyphs) {
                out.push_str(&g);
                i += 1 + run.len();
                continue;
            }
        }
        // a trailing 0 of a word that starts with a letter: a0, Pe0, e0
        if c == '0' && after_letter && !chars.get(i + 1).is_some_and(|&n| word(n)) {
            let start = chars[..i]
                .iter()
                .rposition(|&c| !word(c))
                .map_or(0, |k| k + 1);
            if chars[start].is_alphabetic() && chars[start..i].iter().all(|c| c.is_alphabetic()) {
                out.push('₀');
                i += 1;
                continue;
            }
        }
        out.push(c);
        i += 1;
    }
    out
}

fn draw_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    m: &MapPanel,
    scale: f64,
) -> anyhow::Result<()> {
    let px = |v: f64| ((v * scale).round() as u32).max(1);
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
    let bar_width = px(150.0).min(w / 4);
    let (main, bar) = area.split_horizontally(w - bar_width);
    let xr = (m.x[0] - dx / 2.0)..(m.x[nx - 1] + dx / 2.0);
    let yr = (m.y[0] - dy / 2.0)..(m.y[ny - 1] + dy / 2.0);
    let mut builder = ChartBuilder::on(&main);
    builder
        .margin(px(12.0))
        .x_label_area_size(px(58.0))
        .y_label_area_size(px(70.0));
    if let Some(t) = &m.title {
        builder.caption(subscripts(t), (FAMILY, px(21.0)));
    }
    let (x_span, y_span) = (xr.end - xr.start, yr.end - yr.start);
    let x_tick = |v: &f64| tick(*v, x_span);
    let y_tick = |v: &f64| tick(*v, y_span);
    let (x_desc, y_desc) = (subscripts(&m.x_label), subscripts(&m.y_label));
    let mut c = builder.build_cartesian_2d(xr, yr).map_err(plot_err)?;
    c.configure_mesh()
        .disable_mesh()
        .axis_style(BLACK.stroke_width(px(1.0)))
        .set_all_tick_mark_size(px(5.0))
        .label_style((FAMILY, px(16.0)))
        .axis_desc_style((FAMILY, px(19.0)))
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick)
        .x_desc(x_desc.as_str())
        .y_desc(y_desc.as_str())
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
        c.draw_series(LineSeries::new(pts, BLACK.stroke_width(px(2.0))))
            .map_err(plot_err)?;
    }
    // colour bar
    let mut bb = ChartBuilder::on(&bar);
    bb.margin_top(px(if m.title.is_some() { 46.0 } else { 14.0 }))
        .margin_bottom(px(70.0))
        .margin_right(px(14.0))
        .margin_left(px(24.0))
        .caption(subscripts(&m.value_label), (FAMILY, px(17.0)));
    let bar_span = hi - lo;
    let bar_tick = |v: &f64| tick(*v, bar_span);
    let mut cb = bb
        .set_label_area_size(LabelAreaPosition::Right, px(52.0))
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(plot_err)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style((FAMILY, px(14.0)))
        .y_labels(6)
        .y_label_formatter(&bar_tick)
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
    dpi: u32,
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
    save(&fig, path, dpi)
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
        assert_eq!(tick(0.5, 1.0), "0.5");
        assert_eq!(tick(10.0, 1.0), "10");
        assert_eq!(tick(0.0, 1.0), "0");
        assert_eq!(tick(1.25, 1.0), "1.25");
    }

    /// Fit plots showed a residual axis tick "-1e-16" (issue 11) and rounded
    /// mantissas (2.5e-7 drawn as "2e-7" beside a real 2e-7).
    #[test]
    fn tick_noise_is_zero_and_mantissas_keep_their_digits() {
        assert_eq!(tick(-1.1e-16, 2e-6), "0");
        assert_eq!(tick(2.5e-7, 2e-6), "2.5e-7");
        assert_eq!(tick(-3e-7, 2e-6), "-3e-7");
        assert_eq!(tick(1.0e-16, 1e-15), "1e-16");
    }

    #[test]
    fn subscripts_are_glyphs() {
        assert_eq!(subscripts("a / a_s"), "a / aₛ");
        assert_eq!(
            subscripts("sliding time t_sli (s)"),
            "sliding time tₛₗᵢ (s)"
        );
        assert_eq!(subscripts("Pe0 = τ v / a0"), "Pe₀ = τ v / a₀");
        assert_eq!(subscripts("Ft / F_s, 10 s"), "Ft / Fₛ, 10 s");
        // no subscript glyph for c, and numbers and ids stay
        assert_eq!(
            subscripts("t_c 100 x10 snake_case"),
            "t_c 100 x10 snake_case"
        );
    }

    #[test]
    fn legend_goes_where_it_covers_no_data() {
        let range = (0..400, 0..300);
        // data in the upper right: the preferred corner is taken, the next free one is used
        let points: Vec<(i32, i32)> = (0..50).map(|k| (300 + k, 10 + k)).collect();
        let c = legend_corner(&range, (100, 60), Legend::UpperRight, &points);
        assert_eq!(c, (5, 5), "upper left");
        // nothing covered: the preferred corner
        let c = legend_corner(&range, (100, 60), Legend::LowerLeft, &[]);
        assert_eq!(c, (5, 235));
    }

    #[test]
    fn png_resolution_scales_the_image_and_is_checked() {
        let dir = std::env::temp_dir().join(format!("poroslide-dpi-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let panel =
            Panel::new("x", "y").with(Series::line(vec![0.0, 1.0], vec![0.0, 1.0], PALETTE[0]));
        let fig = Figure::single(panel);
        for (dpi, width) in [(100, 640), (200, 1280), (300, 1920)] {
            let p = dir.join(format!("f{dpi}.png"));
            save(&fig, &p, dpi).unwrap();
            let bytes = std::fs::read(&p).unwrap();
            let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
            assert_eq!(w, width, "{dpi} dpi");
        }
        let e = save(&fig, &dir.join("x.png"), 20).unwrap_err().to_string();
        assert!(e.contains("--dpi") && e.contains("50 to 600"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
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
            plot_fit(&p, &data, &fitted, &res, &labels, DEFAULT_DPI).unwrap();
            assert!(std::fs::metadata(&p).unwrap().len() > 1000);
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
