//! Overlay PNGs: a frame with what the measurement found drawn over it — the
//! contact line, the apex, the fitted fringe radii and a scale bar.

use std::path::Path;

use anyhow::{anyhow, Context};
use plotters::prelude::*;

use crate::plot::{register_font, FAMILY};
use poroslide::images::Frame;

/// What to draw over a frame, in the frame's pixel coordinates (column, row).
pub struct Marks {
    /// The contact line, a closed polygon.
    pub contact_line_px: Vec<(f64, f64)>,
    /// The apex (centre of the fringes).
    pub apex_px: Option<(f64, f64)>,
    /// An arrow from the first point to the second: the sliding direction the contact
    /// line's angles are measured from (given or estimated).
    pub direction_arrow_px: Option<[(f64, f64); 2]>,
    /// Circles about the apex of these radii: the fitted fringe radii.
    pub fringe_radii_px: Vec<f64>,
    /// Pixel size, m (for the scale bar).
    pub pixel_size_m: f64,
    /// A caption in the top-left corner (frame, time, a).
    pub caption: String,
}

fn draw_err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing the overlay failed: {e:?}")
}

/// The grey levels of `frame` stretched between its 0.5 % and 99.5 % quantiles, as RGB.
fn grey_rgb(frame: &Frame) -> Vec<u8> {
    let mut sorted: Vec<f32> = frame.counts().to_vec();
    sorted.sort_by(f32::total_cmp);
    let q = |p: f64| sorted[((sorted.len() - 1) as f64 * p).round() as usize];
    let (lo, hi) = (q(0.005), q(0.995));
    let span = if hi > lo { hi - lo } else { 1.0 };
    frame
        .counts()
        .iter()
        .flat_map(|&c| {
            let g = (((c - lo) / span).clamp(0.0, 1.0) * 255.0).round() as u8;
            [g, g, g]
        })
        .collect()
}

/// A round scale-bar length near a fifth of the frame's width, µm.
fn scale_bar_um(width_um: f64) -> f64 {
    let target = width_um / 5.0;
    [
        1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0, 5000.0,
    ]
    .into_iter()
    .rev()
    .find(|&l| l <= target)
    .unwrap_or(1.0)
}

/// Write `frame` with `marks` over it as an RGB PNG at `path`.
pub fn write(path: &Path, frame: &Frame, marks: &Marks) -> anyhow::Result<()> {
    register_font();
    let (w, h) = (frame.width() as u32, frame.height() as u32);
    let mut rgb = grey_rgb(frame);
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        let px = |(x, y): (f64, f64)| (x.round() as i32, y.round() as i32);
        let line_width = (w.min(h) / 300).max(1);
        if !marks.contact_line_px.is_empty() {
            let mut points: Vec<(i32, i32)> =
                marks.contact_line_px.iter().map(|&p| px(p)).collect();
            points.push(points[0]);
            root.draw(&PathElement::new(points, RED.stroke_width(line_width)))
                .map_err(draw_err)?;
        }
        if let Some([tail, head]) = marks.direction_arrow_px {
            let (dx, dy) = (head.0 - tail.0, head.1 - tail.1);
            let length = dx.hypot(dy);
            if length > 0.0 {
                // two barbs at ±25° from the shaft, a fifth of its length
                let barb = |turn: f64| {
                    let (c, s) = (turn.cos(), turn.sin());
                    let k = -0.2;
                    (
                        head.0 + k * (c * dx - s * dy),
                        head.1 + k * (s * dx + c * dy),
                    )
                };
                let head_turn = 25f64.to_radians();
                for seg in [
                    [tail, head],
                    [head, barb(head_turn)],
                    [head, barb(-head_turn)],
                ] {
                    root.draw(&PathElement::new(
                        vec![px(seg[0]), px(seg[1])],
                        GREEN.stroke_width(line_width),
                    ))
                    .map_err(draw_err)?;
                }
            }
        }
        if let Some(apex) = marks.apex_px {
            let (x, y) = px(apex);
            let arm = (w.min(h) / 60).max(3) as i32;
            for seg in [[(x - arm, y), (x + arm, y)], [(x, y - arm), (x, y + arm)]] {
                root.draw(&PathElement::new(
                    seg.to_vec(),
                    YELLOW.stroke_width(line_width),
                ))
                .map_err(draw_err)?;
            }
            for &r in &marks.fringe_radii_px {
                root.draw(&Circle::new(
                    (x, y),
                    r.round() as i32,
                    CYAN.mix(0.8).stroke_width(1),
                ))
                .map_err(draw_err)?;
            }
        }
        let width_um = f64::from(w) * marks.pixel_size_m * 1e6;
        let bar_um = scale_bar_um(width_um);
        let bar_px = (bar_um / (marks.pixel_size_m * 1e6)).round() as i32;
        let margin = (h / 20).max(4) as i32;
        let thick = (h / 100).max(2) as i32;
        let (x0, y0) = (margin, h as i32 - margin);
        root.draw(&Rectangle::new(
            [(x0 - 1, y0 - thick - 1), (x0 + bar_px + 1, y0 + 1)],
            BLACK.filled(),
        ))
        .map_err(draw_err)?;
        root.draw(&Rectangle::new(
            [(x0, y0 - thick), (x0 + bar_px, y0)],
            WHITE.filled(),
        ))
        .map_err(draw_err)?;
        let font_px = f64::from((h / 28).max(10));
        let style = (FAMILY, font_px).into_font().color(&WHITE);
        root.draw(&Text::new(
            format!("{bar_um} µm"),
            (x0, y0 - thick - font_px as i32 - 2),
            style.clone(),
        ))
        .map_err(draw_err)?;
        root.draw(&Text::new(
            marks.caption.clone(),
            (margin, margin / 2),
            style,
        ))
        .map_err(draw_err)?;
        root.present().map_err(draw_err)?;
    }
    let mut out = BitMapBackend::new(path, (w, h));
    out.blit_bitmap((0, 0), (w, h), &rgb).map_err(draw_err)?;
    out.present()
        .map_err(draw_err)
        .with_context(|| format!("cannot write '{}'", path.display()))
}
