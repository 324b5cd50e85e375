//! Rendering of a [`Figure`](super::Figure) with plotters: the panels, axes, ticks,
//! legends and maps, drawn at a scale of device pixels per layout pixel.

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::*;

/// `scale`: device pixels per layout pixel (1 for SVG).
pub(super) fn draw_figure<DB: DrawingBackend>(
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(0.5, 1.0), "0.5");
        assert_eq!(tick(10.0, 1.0), "10");
        assert_eq!(tick(0.0, 1.0), "0");
        assert_eq!(tick(1.25, 1.0), "1.25");
    }

    /// Fit plots showed a residual axis tick "-1e-16" and rounded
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
}
