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
use plotters::prelude::*;

mod draw;

use draw::draw_figure;
pub use draw::subscripts;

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

fn plot_err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("plotting failed: {e}")
}

/// PNG resolution unless told otherwise (`--dpi`). Figures are laid out at
/// [`LAYOUT_DPI`] (a 640 × 480 px panel is 6.4 × 4.8 in) and scaled to the resolution
/// asked for, so a figure looks the same at every resolution.
pub const DEFAULT_DPI: u32 = 200;
/// The resolution at which panel sizes, fonts and line widths are specified.
pub const LAYOUT_DPI: u32 = 100;

/// Draw `figure` into `path` (PNG or SVG from the extension); a PNG at `dpi` dots
/// per inch (see [`DEFAULT_DPI`]), an SVG at its layout size (it is vector graphics).
///
/// PNGs are drawn at twice their size and averaged down 2 × 2 (up to 400 dpi), which
/// anti-aliases lines, markers and text: the bitmap backend draws without it.
pub fn save(figure: &Figure, path: &Path, dpi: u32) -> anyhow::Result<()> {
    if let Err(e) = poroslide::limits::DPI.check(u64::from(dpi)) {
        bail!("--dpi: {e} dots per inch");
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
    // the backends report a file they cannot create as a nested debug value: say
    // what is wrong with the destination before drawing
    if path.is_dir() {
        bail!("cannot write '{}': is a directory", path.display());
    }
    if let Err(e) = std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(path)
    {
        bail!("cannot write '{}': {e}", path.display());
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
