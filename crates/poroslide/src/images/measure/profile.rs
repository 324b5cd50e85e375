//! Radial profiles about the apex and the fits on them: the front radius from the
//! forward model on the leading sector, and the contact line angle by angle from the
//! departure from the contact level with a local, fitted gap (MODEL.md §12).

use super::lsq::{fit, Fitted, Jacobian};
use super::Image;
use crate::images::optics::Optics;

/// Radial bin width, px.
pub(super) const STEP: f64 = 0.5;

/// Sums per radial bin.
#[derive(Debug, Clone)]
pub(super) struct Bins {
    pub r_in: f64,
    pub sum: Vec<f64>,
    pub sum_r: Vec<f64>,
    pub count: Vec<u32>,
}

impl Bins {
    fn new(r_in: f64, r_out: f64) -> Self {
        let n = (((r_out - r_in) / STEP).ceil().max(1.0)) as usize;
        Self {
            r_in,
            sum: vec![0.0; n],
            sum_r: vec![0.0; n],
            count: vec![0; n],
        }
    }

    fn add(&mut self, r: f64, v: f64) {
        let k = ((r - self.r_in) / STEP) as usize;
        if k < self.count.len() {
            self.sum[k] += v;
            self.sum_r[k] += r;
            self.count[k] += 1;
        }
    }

    /// `(mean radius, mean value, count)` of the filled bins with radius in `[lo, hi]`.
    pub fn points(&self, lo: f64, hi: f64) -> Vec<(f64, f64, f64)> {
        (0..self.count.len())
            .filter(|&k| self.count[k] > 0)
            .map(|k| {
                let n = self.count[k] as f64;
                (self.sum_r[k] / n, self.sum[k] / n, n)
            })
            .filter(|(r, _, _)| *r >= lo && *r <= hi)
            .collect()
    }

    /// The mean value per bin (bins without pixels take the previous value), from
    /// radius `r_in`, box-smoothed over `2 half + 1` bins.
    pub fn smoothed(&self, half: usize) -> Vec<f64> {
        let mut filled = Vec::with_capacity(self.count.len());
        let mut last = None;
        for k in 0..self.count.len() {
            let v = if self.count[k] > 0 {
                Some(self.sum[k] / self.count[k] as f64)
            } else {
                last
            };
            last = v;
            filled.push(v);
        }
        let first = filled.iter().flatten().next().copied().unwrap_or(0.0);
        let filled: Vec<f64> = filled.iter().map(|v| v.unwrap_or(first)).collect();
        let n = filled.len();
        (0..n)
            .map(|k| {
                let (lo, hi) = (k.saturating_sub(half), (k + half).min(n - 1));
                filled[lo..=hi].iter().sum::<f64>() / (hi - lo + 1) as f64
            })
            .collect()
    }
}

/// A polar table about the apex: the leading sector's radial bins out to `r_front_out`,
/// and `n_theta` angle sectors (centred on `j · 2π/n_theta` from the leading edge) out
/// to `r_edge_out`.
pub(super) struct Polar {
    pub front: Bins,
    pub sectors: Vec<Bins>,
}

/// `atan2` within 1e-5 rad (a 7th-order minimax polynomial on [0, 1]): the angle
/// sector of a pixel, not a measured quantity.
fn fast_atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let (num, den, swap) = if ay > ax {
        (ax, ay, true)
    } else {
        (ay, ax, false)
    };
    if den == 0.0 {
        return 0.0;
    }
    let t = num / den;
    let t2 = t * t;
    let mut a = t
        * (0.999_866_0
            + t2 * (-0.330_299_5 + t2 * (0.180_141_0 + t2 * (-0.085_133_0 + t2 * 0.020_835_1))));
    if swap {
        a = std::f64::consts::FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = std::f64::consts::PI - a;
    }
    if y < 0.0 {
        -a
    } else {
        a
    }
}

/// Parameters of a polar accumulation.
pub(super) struct PolarSpec {
    pub cx: f64,
    pub cy: f64,
    pub direction: f64,
    pub front_half_angle: f64,
    pub r_in: f64,
    pub r_front_out: f64,
    pub r_edge_out: f64,
    pub n_theta: usize,
    /// Every `stride`-th row and column only (1: every pixel).
    pub stride: usize,
}

/// One pass over the pixels within `max(r_front_out, r_edge_out)` of the apex.
pub(super) fn accumulate(image: &Image, s: &PolarSpec) -> Polar {
    let mut front = Bins::new(s.r_in, s.r_front_out);
    let mut sectors: Vec<Bins> = (0..s.n_theta)
        .map(|_| Bins::new(s.r_in, s.r_edge_out))
        .collect();
    let (cd, sd) = (s.direction.cos(), s.direction.sin());
    let cos_front = s.front_half_angle.cos();
    let r_out = s.r_front_out.max(s.r_edge_out);
    let x_lo = (s.cx - r_out).floor().max(0.0) as usize;
    let x_hi = ((s.cx + r_out).ceil().max(0.0) as usize).min(image.width.saturating_sub(1));
    let y_lo = (s.cy - r_out).floor().max(0.0) as usize;
    let y_hi = ((s.cy + r_out).ceil().max(0.0) as usize).min(image.height.saturating_sub(1));
    let (in2, front2, edge2) = (s.r_in * s.r_in, s.r_front_out.powi(2), s.r_edge_out.powi(2));
    let per_sector = s.n_theta as f64 / (2.0 * std::f64::consts::PI);
    let n_theta = s.n_theta;
    let shift = n_theta as f64 + 0.5;
    let out2 = r_out * r_out;
    let stride = s.stride.max(1);
    let cos2_front = cos_front * cos_front.abs();
    for y in (y_lo..=y_hi).step_by(stride) {
        let dy = y as f64 - s.cy;
        // Only the columns within r_out of the apex on this row.
        let reach = (out2 - dy * dy).max(0.0).sqrt();
        let x_lo = x_lo.max((s.cx - reach).floor().max(0.0) as usize);
        let x_hi = x_hi.min((s.cx + reach).ceil().max(0.0) as usize);
        if x_lo > x_hi {
            continue;
        }
        let row = &image.data[y * image.width..(y + 1) * image.width];
        for (x, &value) in row
            .iter()
            .enumerate()
            .take(x_hi + 1)
            .skip(x_lo)
            .step_by(stride)
        {
            let dx = x as f64 - s.cx;
            let r2 = dx * dx + dy * dy;
            if r2 < in2 || (r2 > front2 && r2 > edge2) {
                continue;
            }
            let (along, across) = (dx * cd + dy * sd, -dx * sd + dy * cd);
            // `along ≥ r cos φ` without the square root.
            let in_front = r2 <= front2 && along * along.abs() >= r2 * cos2_front;
            if !in_front && r2 > edge2 {
                continue;
            }
            let r = r2.sqrt();
            let v = value as f64;
            if in_front {
                front.add(r, v);
            }
            if r2 <= edge2 {
                // The nearest sector centre: `θ n/2π ∈ [−n/2, n/2]`, shifted positive
                // so that truncation rounds it (no libm call, no integer division).
                let k = (fast_atan2(across, along) * per_sector + shift) as usize;
                let j = if k >= n_theta { k - n_theta } else { k };
                sectors[j].add(r, v);
            }
        }
    }
    Polar { front, sectors }
}

/// The leading sector's profile about a provisional centre (no angle sectors).
pub(super) fn sector_profile(
    image: &Image,
    cx: f64,
    cy: f64,
    direction: f64,
    half_angle: f64,
    r_out: f64,
) -> Bins {
    let polar = accumulate(
        image,
        &PolarSpec {
            cx,
            cy,
            direction,
            front_half_angle: half_angle,
            r_in: 0.0,
            r_front_out: r_out,
            r_edge_out: 0.0,
            n_theta: 1,
            stride: 2,
        },
    );
    polar.front
}

/// What the front fit knows besides the data.
pub(super) struct FrontContext<'a> {
    pub pixel_m: f64,
    pub probe_radius_m: f64,
    pub optics: &'a Optics,
}

/// Front fit parameters: `[a (px), B, C, L (counts), λ (nm), FWHM (nm), β (1/px)]`.
pub(super) const FRONT_PARAMETERS: usize = 7;

/// The forward model of the leading profile at radius `r` px: the contact level `L`
/// inside `a`, `(1 + β (r − a)) (B + C · E(h) cos(q h))` outside with
/// `h = (r² − a²)/(2R)`, the spectrum `(λ, FWHM)` of the parameters and `β` the
/// illumination's radial trend over the sector (a lamp is never uniform over the
/// hundreds of µm the fringes span).
pub(super) fn front_model(r: f64, p: &[f64], optics: &Optics, ctx: &FrontContext) -> f64 {
    if r <= p[0] {
        return p[3];
    }
    let (rm, am) = (r * ctx.pixel_m, p[0] * ctx.pixel_m);
    let h = (rm * rm - am * am) / (2.0 * ctx.probe_radius_m);
    (1.0 + p[6] * (r - p[0])) * (p[1] + p[2] * optics.gap_modulation(h))
}

/// Fits the front model to `points` (mean radius, mean value, count) from `p0`.
pub(super) fn fit_front(
    points: &[(f64, f64, f64)],
    p0: &[f64; FRONT_PARAMETERS],
    ctx: &FrontContext,
) -> Option<Fitted> {
    let weights: Vec<f64> = points.iter().map(|p| p.2.sqrt()).collect();
    let residuals = |p: &[f64], out: &mut Vec<f64>| {
        let optics = ctx.optics.with_spectrum(p[4] * 1e-9, p[5] * 1e-9);
        out.clear();
        out.extend(
            points
                .iter()
                .zip(&weights)
                .map(|(&(r, v, _), w)| w * (v - front_model(r, p, &optics, ctx))),
        );
    };
    let scale = p0[1].abs().max(1.0);
    let steps = [
        1e-4,
        1e-4 * scale,
        1e-4 * scale,
        1e-4 * scale,
        1e-3,
        1e-2,
        1e-7,
    ];
    fit(&residuals, p0, &Jacobian::Differences(&steps), 200, 1e-6)
}

/// `E(h) cos(q h)` of fixed optics tabulated every `step` m from 0 (linear
/// interpolation; the edge fits evaluate it millions of times per frame).
pub(super) struct ModulationTable {
    step: f64,
    values: Vec<f64>,
}

impl ModulationTable {
    /// The table over `[0, h_max]` at 0.25 nm.
    pub fn new(optics: &Optics, h_max: f64) -> Self {
        let step = 0.25e-9;
        let n = (h_max / step).ceil().max(2.0) as usize + 1;
        Self {
            step,
            values: (0..n)
                .map(|i| optics.gap_modulation(i as f64 * step))
                .collect(),
        }
    }

    fn at(&self, h: f64) -> f64 {
        let u = (h / self.step).max(0.0);
        let i = u as usize;
        if i + 1 >= self.values.len() {
            return self.values[self.values.len() - 1];
        }
        let f = u - i as f64;
        self.values[i] * (1.0 - f) + self.values[i + 1] * f
    }

    /// The interpolated value at `h` and its slope there (per m; 0 outside the table).
    fn at_with_slope(&self, h: f64) -> (f64, f64) {
        let u = (h / self.step).max(0.0);
        let i = u as usize;
        if i + 1 >= self.values.len() {
            return (self.values[self.values.len() - 1], 0.0);
        }
        let f = u - i as f64;
        let (lo, hi) = (self.values[i], self.values[i + 1]);
        let slope = if h > 0.0 { (hi - lo) / self.step } else { 0.0 };
        (lo * (1.0 - f) + hi * f, slope)
    }
}

/// What a local edge fit knows besides the data.
pub(super) struct EdgeContext<'a> {
    /// The front fit's contrast `C`, counts.
    pub contrast: f64,
    /// The front fit's fringe.
    pub table: &'a ModulationTable,
    /// Pixel size, m.
    pub pixel_m: f64,
    /// Standard deviation of the point-spread function, px.
    pub psf_sigma_px: f64,
}

/// Edge fit parameters: `[ρ (px), slope s, curvature c (1/m), L, g]`.
pub(super) const EDGE_PARAMETERS: usize = 5;

/// The sharp local edge model at radius `r` px: `L` inside `ρ`; outside,
/// `L + g · C · (E(h) cos(q h) − 1)` with the local gap `h = s d + c d²`,
/// `d = (r − ρ)` in m, and the front fit's fringe (`C`, spectrum) — only the edge,
/// the gap's slope and curvature, the level and the gain are local.
fn edge_sharp(r: f64, p: &[f64], ctx: &EdgeContext) -> f64 {
    if r <= p[0] {
        return p[3];
    }
    let d = (r - p[0]) * ctx.pixel_m;
    let h = (p[1] * d + p[2] * d * d).max(0.0);
    p[3] + p[4] * ctx.contrast * (ctx.table.at(h) - 1.0)
}

/// The derivatives of [`edge_sharp`] with respect to the parameters (piecewise
/// exact: the gap's clamp at 0 and the table's linear pieces).
fn edge_sharp_gradient(r: f64, p: &[f64], ctx: &EdgeContext) -> [f64; EDGE_PARAMETERS] {
    if r <= p[0] {
        return [0.0, 0.0, 0.0, 1.0, 0.0];
    }
    let d = (r - p[0]) * ctx.pixel_m;
    let h = (p[1] * d + p[2] * d * d).max(0.0);
    let (t, slope) = ctx.table.at_with_slope(h);
    let dh = p[4] * ctx.contrast * slope;
    [
        -dh * ctx.pixel_m * (p[1] + 2.0 * p[2] * d),
        dh * d,
        dh * d * d,
        1.0,
        ctx.contrast * (t - 1.0),
    ]
}

/// The edge model seen through the point-spread function: the sharp model averaged
/// along the radius with the 3-point Gauss–Hermite rule of the Gaussian PSF (exact
/// for quintics; the kink at `ρ` would otherwise pull the fitted edge inwards by a
/// fraction of the blur).
pub(super) fn edge_model(r: f64, p: &[f64], ctx: &EdgeContext) -> f64 {
    if ctx.psf_sigma_px <= 0.0 {
        return edge_sharp(r, p, ctx);
    }
    let u = 3f64.sqrt() * ctx.psf_sigma_px;
    (edge_sharp(r - u, p, ctx) + 4.0 * edge_sharp(r, p, ctx) + edge_sharp(r + u, p, ctx)) / 6.0
}

/// The PSF's 3-point Gauss–Hermite nodes along the radius (offsets, px, and weights).
fn psf_nodes(ctx: &EdgeContext) -> [(f64, f64); 3] {
    let u = 3f64.sqrt() * ctx.psf_sigma_px;
    [(-u, 1.0 / 6.0), (0.0, 4.0 / 6.0), (u, 1.0 / 6.0)]
}

/// Fits the local edge model to `points` from `p0`, with the model's analytic
/// derivatives.
pub(super) fn fit_edge(
    points: &[(f64, f64, f64)],
    p0: &[f64; EDGE_PARAMETERS],
    ctx: &EdgeContext,
) -> Option<Fitted> {
    let weights: Vec<f64> = points.iter().map(|p| p.2.sqrt()).collect();
    let residuals = |p: &[f64], out: &mut Vec<f64>| {
        out.clear();
        out.extend(
            points
                .iter()
                .zip(&weights)
                .map(|(&(r, v, _), w)| w * (v - edge_model(r, p, ctx))),
        );
    };
    let nodes = psf_nodes(ctx);
    let derivatives = |p: &[f64], j: &mut nalgebra::DMatrix<f64>| {
        for (i, (&(r, _, _), w)) in points.iter().zip(&weights).enumerate() {
            let mut gradient = [0.0; EDGE_PARAMETERS];
            if ctx.psf_sigma_px <= 0.0 {
                gradient = edge_sharp_gradient(r, p, ctx);
            } else {
                for (offset, weight) in nodes {
                    let g = edge_sharp_gradient(r + offset, p, ctx);
                    for (total, gk) in gradient.iter_mut().zip(g) {
                        *total += weight * gk;
                    }
                }
            }
            for (k, gk) in gradient.iter().enumerate() {
                j[(i, k)] = -w * gk;
            }
        }
    };
    fit(&residuals, p0, &Jacobian::Analytic(&derivatives), 100, 1e-6)
}

/// The first radius beyond `from` where the profile `points` (sorted by radius) rises
/// through `level`, linearly interpolated.
pub(super) fn crossing(points: &[(f64, f64, f64)], from: f64, level: f64) -> Option<f64> {
    points
        .windows(2)
        .filter(|w| w[0].0 >= from)
        .find(|w| w[0].1 < level && w[1].1 >= level)
        .map(|w| w[0].0 + (level - w[0].1) / (w[1].1 - w[0].1) * (w[1].0 - w[0].0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fast_atan2_is_atan2() {
        for i in 0..1000 {
            let t = -3.1 + 6.2 * i as f64 / 999.0;
            let (y, x) = (t.sin() * 2.0, t.cos() * 2.0);
            assert!((fast_atan2(y, x) - y.atan2(x)).abs() < 2e-5, "{t}");
        }
    }

    #[test]
    fn the_edge_models_derivatives_are_its_differences() {
        let optics = Optics::default();
        let table = ModulationTable::new(&optics, 2.0 * optics.fringe_gap_m(1.5));
        let ctx = EdgeContext {
            contrast: -600.0,
            table: &table,
            pixel_m: 0.95e-6,
            psf_sigma_px: 1.0,
        };
        let p = [140.3, 5.3e-3, 19.0, 310.0, 1.02];
        let steps = [1e-5, 1e-9, 1e-3, 1e-4, 1e-7];
        for i in 0..60 {
            let r = 138.0 + 0.37 * i as f64;
            let gradient = edge_sharp_gradient(r, &p, &ctx);
            for k in 0..EDGE_PARAMETERS {
                let (mut up, mut down) = (p, p);
                up[k] += steps[k];
                down[k] -= steps[k];
                let difference =
                    (edge_sharp(r, &up, &ctx) - edge_sharp(r, &down, &ctx)) / (2.0 * steps[k]);
                let scale = difference.abs().max(gradient[k].abs()).max(1e-9);
                assert!(
                    (difference - gradient[k]).abs() <= 1e-3 * scale,
                    "r = {r}, parameter {k}: {difference} against {}",
                    gradient[k]
                );
            }
        }
    }
}
