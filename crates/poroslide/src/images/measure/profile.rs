//! Radial profiles about the apex and the fits on them: the front radius from the
//! forward model on the leading sector, and the contact line angle by angle from the
//! departure from the contact level with a local, fitted gap (MODEL.md §12).

use super::lsq::{fit, Fitted, Model};
use super::Image;
use crate::images::optics::Optics;

/// Radial bin width, px.
pub(super) const STEP: f64 = 0.5;

/// Sums per radial bin from the radius `r_in` they were made from (the polar pass's).
#[derive(Debug, Clone)]
pub(super) struct Bins {
    /// Per bin: the sum of the values, the sum of the radii and the count, side by
    /// side (the polar pass adds to all three of one bin at each pixel).
    bins: Vec<Bin>,
}

#[derive(Debug, Clone, Copy, Default)]
struct Bin {
    sum: f64,
    sum_r: f64,
    count: u32,
}

impl Bins {
    fn new(r_in: f64, r_out: f64) -> Self {
        let n = (((r_out - r_in) / STEP).ceil().max(1.0)) as usize;
        Self {
            bins: vec![Bin::default(); n],
        }
    }

    /// The bin of radius `r` ≥ `r_in` (less a rounding) of bins starting at `r_in`.
    fn index(r_in: f64, r: f64) -> usize {
        // `× (1/STEP)` is the division exactly: STEP is a power of two. Through `i64`,
        // whose truncation of values above −1 is `usize`'s, in fewer instructions.
        ((r - r_in) * (1.0 / STEP)) as i64 as usize
    }

    /// Adds the value `v` at radius `r` to bin `k` (of [`Bins::index`]), if there is one.
    fn add_at(&mut self, k: usize, r: f64, v: f64) {
        if let Some(bin) = self.bins.get_mut(k) {
            bin.sum += v;
            bin.sum_r += r;
            bin.count += 1;
        }
    }

    /// `(mean radius, mean value, count)` of the filled bins with radius in `[lo, hi]`.
    pub fn points(&self, lo: f64, hi: f64) -> Vec<(f64, f64, f64)> {
        self.bins
            .iter()
            .filter(|b| b.count > 0)
            .map(|b| {
                let n = b.count as f64;
                (b.sum_r / n, b.sum / n, n)
            })
            .filter(|(r, _, _)| *r >= lo && *r <= hi)
            .collect()
    }

    /// The mean value per bin (bins without pixels take the previous value), from
    /// radius `r_in`, box-smoothed over `2 half + 1` bins.
    pub fn smoothed(&self, half: usize) -> Vec<f64> {
        let mut filled = Vec::with_capacity(self.bins.len());
        let mut last = None;
        for b in &self.bins {
            let v = if b.count > 0 {
                Some(b.sum / b.count as f64)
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

/// The front sector's wedge, within `half` of `direction`, as two half-planes through
/// the centre (None for a half-angle of 90° or more, which is not convex).
struct Wedge {
    /// The inward normals of the boundary rays at `direction ± half`.
    normals: Option<[(f64, f64); 2]>,
}

impl Wedge {
    fn new(direction: f64, half: f64) -> Self {
        let normals = (half < std::f64::consts::FRAC_PI_2).then(|| {
            let (upper, lower) = ((direction + half).sin_cos(), (direction - half).sin_cos());
            [(upper.0, -upper.1), (-lower.0, lower.1)]
        });
        Self { normals }
    }

    /// The columns `dx` (from the centre) of the row `dy` that can hold a pixel of the
    /// wedge, a superset (the half-planes widened by 1.5 px); `(−∞, ∞)` for a wedge that
    /// is not convex.
    fn columns(&self, dy: f64) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for (nx, ny) in self.normals.into_iter().flatten() {
            let bound = -1.5 - ny * dy;
            if nx > 1e-9 {
                lo = lo.max(bound / nx);
            } else if nx < -1e-9 {
                hi = hi.min(bound / nx);
            } else if bound > 0.5 {
                return (1.0, -1.0);
            }
        }
        (lo, hi)
    }
}

/// The spans of columns `[first, last]` of a row to visit, in increasing order: the
/// row's columns `[x_lo, x_hi]` within `edge_reach` of `cx` (the angle sectors' disc)
/// or within `front` (offsets from `cx`; the front sector's part of the row).
fn row_spans(
    (x_lo, x_hi): (usize, usize),
    cx: f64,
    edge_reach: Option<f64>,
    front: Option<(f64, f64)>,
) -> ([(usize, usize); 2], usize) {
    let columns = |(lo, hi): (f64, f64)| {
        let first = (cx + lo - 1.0).max(x_lo as f64);
        let last = (cx + hi + 1.0).min(x_hi as f64);
        // Truncation is the floor and the ceiling here within the 1 px of margin.
        (first <= last).then(|| (first as usize, (last as usize + 1).min(x_hi)))
    };
    let edge = edge_reach.and_then(|reach| columns((-reach, reach)));
    let front = front.and_then(columns);
    match (edge, front) {
        (Some(e), Some(f)) if f.0 <= e.1 + 1 && e.0 <= f.1 + 1 => {
            ([(e.0.min(f.0), e.1.max(f.1)), (0, 0)], 1)
        }
        (Some(e), Some(f)) if e.0 < f.0 => ([e, f], 2),
        (Some(e), Some(f)) => ([f, e], 2),
        (Some(only), None) | (None, Some(only)) => ([only, (0, 0)], 1),
        (None, None) => ([(0, 0); 2], 0),
    }
}

/// One pass over the pixels within `max(r_front_out, r_edge_out)` of the apex, each
/// row only where the front sector or the angle sectors' disc can reach.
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
    let wedge = Wedge::new(s.direction, s.front_half_angle);
    for y in (y_lo..=y_hi).step_by(stride) {
        let dy = y as f64 - s.cy;
        let dy2 = dy * dy;
        // Only the columns within r_out of the apex on this row.
        let reach = (out2 - dy2).max(0.0).sqrt();
        let x_lo = x_lo.max((s.cx - reach).floor().max(0.0) as usize);
        let x_hi = x_hi.min((s.cx + reach).ceil().max(0.0) as usize);
        if x_lo > x_hi {
            continue;
        }
        // Beyond the sectors' disc only the front sector's pixels count.
        let edge_reach = (dy2 <= edge2).then(|| (edge2 - dy2).sqrt());
        let front_columns = (dy2 <= front2)
            .then(|| {
                let reach = (front2 - dy2).sqrt();
                let (lo, hi) = wedge.columns(dy);
                (lo.max(-reach), hi.min(reach))
            })
            .filter(|(lo, hi)| lo <= hi);
        let (spans, count) = row_spans((x_lo, x_hi), s.cx, edge_reach, front_columns);
        let row = &image.data[y * image.width..(y + 1) * image.width];
        let (dy_sd, dy_cd) = (dy * sd, dy * cd);
        for &(first, last) in &spans[..count] {
            // The columns of the row's lattice `x_lo + i · stride` (the bins' sums
            // take the pixels in the same order whatever the spans).
            let mut x = x_lo + (first.saturating_sub(x_lo)).div_ceil(stride) * stride;
            // Columns as floats by exact increments (no integer conversion a pixel).
            let mut column = x as f64;
            while x <= last {
                let value = row[x];
                let dx = column - s.cx;
                x += stride;
                column += stride as f64;
                let r2 = dx * dx + dy2;
                if r2 < in2 || (r2 > front2 && r2 > edge2) {
                    continue;
                }
                let (along, across) = (dx * cd + dy_sd, -dx * sd + dy_cd);
                // `along ≥ r cos φ` without the square root.
                let in_front = r2 <= front2 && along * along.abs() >= r2 * cos2_front;
                if !in_front && r2 > edge2 {
                    continue;
                }
                let r = r2.sqrt();
                let v = value as f64;
                // The front and the sectors start at the same radius: one bin index.
                let k = Bins::index(s.r_in, r);
                if in_front {
                    front.add_at(k, r, v);
                }
                if r2 <= edge2 {
                    // The nearest sector centre: `θ n/2π ∈ [−n/2, n/2]`, shifted
                    // positive so that truncation rounds it (no libm call, no integer
                    // division).
                    let j = (fast_atan2(across, along) * per_sector + shift) as i64 as usize;
                    let j = if j >= n_theta { j - n_theta } else { j };
                    sectors[j].add_at(k, r, v);
                }
            }
        }
    }
    Polar { front, sectors }
}

/// The optics' point-spread function as the radial fits see it: a Gaussian of
/// standard deviation `sigma_px` over the image plane.
///
/// Blurred in 2-D, a profile `f(r)` about the apex becomes
/// `f + (σ²/2)(f″ + f′/r) + O(σ⁴)`: the blur along the radius plus the shift
/// `σ²/(2r)` of the ring's curvature (`f′/r`, which reads a contact `σ²/(2a)` short if
/// left out: 0.012 px at a 42 px contact). The radial models are a level inside an
/// edge and a deviation `D(x)` from it outside, which may start with a jump `D(edge⁺)`
/// (the zero-order dark fringe is not exactly the contact's level, MODEL.md §12): the
/// jump is blurred exactly (`Φ`, the Gaussian's distribution function), the rest
/// — continuous, `∝ (x − edge)²` at the edge — with the 3-point Gauss–Hermite rule
/// of the Gaussian (exact for quintics), both at the radius `r + σ²/(2r)`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Psf {
    pub sigma_px: f64,
}

impl Psf {
    /// The radii (px) and weights at which the continuous part of a model is averaged
    /// to be seen at `r`.
    pub fn nodes(&self, r: f64) -> [(f64, f64); 3] {
        let s = self.sigma_px;
        if s <= 0.0 {
            return [(r, 1.0), (r, 0.0), (r, 0.0)];
        }
        let centre = self.centre(r);
        let u = 3f64.sqrt() * s;
        [
            (centre - u, 1.0 / 6.0),
            (centre, 4.0 / 6.0),
            (centre + u, 1.0 / 6.0),
        ]
    }

    fn centre(&self, r: f64) -> f64 {
        let s = self.sigma_px;
        r + 0.5 * s * s / r.max(s)
    }

    /// The share of a unit jump at `edge` seen at `r` (`Φ((r − edge)/σ)` at the
    /// shifted radius; a step without blur). Beyond 8σ it is 0 or 1 to rounding, and
    /// most radii of a fit lie there: no `erfc` for them.
    pub fn jump(&self, r: f64, edge: f64) -> f64 {
        let s = self.sigma_px;
        if s <= 0.0 {
            return if r > edge { 1.0 } else { 0.0 };
        }
        let z = (self.centre(r) - edge) / s;
        if z.abs() > 8.0 {
            return if z > 0.0 { 1.0 } else { 0.0 };
        }
        0.5 * statrs::function::erf::erfc(-z / std::f64::consts::SQRT_2)
    }

    /// The derivative of [`Psf::jump`] with respect to `edge` (0 without blur).
    pub fn jump_slope(&self, r: f64, edge: f64) -> f64 {
        let s = self.sigma_px;
        if s <= 0.0 {
            return 0.0;
        }
        let z = (self.centre(r) - edge) / s;
        if z.abs() > 8.0 {
            return 0.0;
        }
        -(-0.5 * z * z).exp() / ((2.0 * std::f64::consts::PI).sqrt() * s)
    }

    /// The model `level` inside `edge`, `level + outside(x)` beyond it, seen at `r`;
    /// `jump` is `outside(edge⁺)`.
    pub fn seen(
        &self,
        r: f64,
        (edge, level, jump): (f64, f64, f64),
        outside: impl Fn(f64) -> f64,
    ) -> f64 {
        let continuous: f64 = self
            .nodes(r)
            .iter()
            .filter(|&&(x, w)| w > 0.0 && x > edge)
            .map(|&(x, w)| w * (outside(x) - jump))
            .sum();
        level + jump * self.jump(r, edge) + continuous
    }
}

/// What the front fit knows besides the data.
pub(super) struct FrontContext<'a> {
    pub pixel_m: f64,
    pub probe_radius_m: f64,
    pub optics: &'a Optics,
    /// The PSF the profile was recorded through.
    pub psf: Psf,
}

/// Front fit parameters: `[a (px), B, C, L (counts), λ (nm), FWHM (nm), β (1/px)]`.
pub(super) const FRONT_PARAMETERS: usize = 7;

/// The forward model of the leading profile at radius `r` px as recorded: the sharp
/// model — the contact level `L` inside `a`, `(1 + β (r − a)) (B + C · E(h) cos(q h))`
/// outside with `h = (r² − a²)/(2R)`, the spectrum `(λ, FWHM)` of the parameters and
/// `β` the illumination's radial trend over the sector (a lamp is never uniform over
/// the hundreds of µm the fringes span) — seen through the PSF ([`Psf`]). Through the
/// PSF its contrast and spectrum are the sharp fringe's, the ones the contact line
/// fits blur again, and its edge is not pulled inwards by the blur lifting the
/// profile's foot.
pub(super) fn front_model(r: f64, p: &[f64], optics: &Optics, ctx: &FrontContext) -> f64 {
    front_model_given(r, p, ctx, |x| front_modulation(x, p[0], optics, ctx))
}

/// The gap fringe's modulation `E(h) cos(q h)` of [`front_model`] at `x` px outside
/// the edge `a` px.
fn front_modulation(x: f64, a: f64, optics: &Optics, ctx: &FrontContext) -> f64 {
    let (rm, am) = (x * ctx.pixel_m, a * ctx.pixel_m);
    let h = (rm * rm - am * am) / (2.0 * ctx.probe_radius_m);
    optics.gap_modulation(h)
}

/// [`front_model`] with the modulation at each PSF node given by `modulation(x)`.
fn front_model_given(
    r: f64,
    p: &[f64],
    ctx: &FrontContext,
    modulation: impl Fn(f64) -> f64,
) -> f64 {
    let outside = |x: f64| (1.0 + p[6] * (x - p[0])) * (p[1] + p[2] * modulation(x)) - p[3];
    ctx.psf.seen(r, (p[0], p[3], p[1] + p[2] - p[3]), outside)
}

/// A data point's PSF nodes `(x px, modulation)`, in [`Psf::nodes`]' order.
type NodeModulations = [(f64, f64); 3];

/// The front model's modulation at every point's PSF nodes for the last few
/// `(a, λ, FWHM)` it was asked for: the modulation depends on those three
/// parameters only, so the Jacobian's columns of `B`, `C`, `L` and `β` (and the
/// optimizer's return to an accepted point) reuse the values of the point they
/// differ from, the same bits without the optics' sines and cosines.
struct ModulationCache {
    /// `(a, λ, FWHM)` as bits, and per data point its nodes' `(x, modulation)`.
    entries: Vec<([u64; 3], Vec<NodeModulations>)>,
    /// The entry replaced next once all are filled.
    next: usize,
}

impl ModulationCache {
    /// Entries kept: a forward-difference Jacobian asks for its point and the three
    /// points of `a`, `λ` and `FWHM` moved.
    const ENTRIES: usize = 4;

    /// The index of the entry for `p`, filled for `points` if it was not there.
    fn entry(&mut self, p: &[f64], points: &[(f64, f64, f64)], ctx: &FrontContext) -> usize {
        let key = [p[0].to_bits(), p[4].to_bits(), p[5].to_bits()];
        if let Some(i) = self.entries.iter().position(|e| e.0 == key) {
            return i;
        }
        let optics = ctx.optics.with_spectrum(p[4] * 1e-9, p[5] * 1e-9);
        let values = points
            .iter()
            .map(|&(r, _, _)| {
                ctx.psf.nodes(r).map(|(x, w)| {
                    let m = if w > 0.0 && x > p[0] {
                        front_modulation(x, p[0], &optics, ctx)
                    } else {
                        0.0
                    };
                    (x, m)
                })
            })
            .collect();
        if self.entries.len() < Self::ENTRIES {
            self.entries.push((key, values));
            self.entries.len() - 1
        } else {
            let i = self.next;
            self.entries[i] = (key, values);
            self.next = (i + 1) % Self::ENTRIES;
            i
        }
    }
}

/// Fits the front model to `points` (mean radius, mean value, count) from `p0`.
pub(super) fn fit_front(
    points: &[(f64, f64, f64)],
    p0: &[f64; FRONT_PARAMETERS],
    ctx: &FrontContext,
) -> Option<Fitted<FRONT_PARAMETERS>> {
    let weights: Vec<f64> = points.iter().map(|p| p.2.sqrt()).collect();
    let cache = std::cell::RefCell::new(ModulationCache {
        entries: Vec::with_capacity(ModulationCache::ENTRIES),
        next: 0,
    });
    let residuals = |p: &[f64; FRONT_PARAMETERS], out: &mut Vec<f64>| {
        let mut cache = cache.borrow_mut();
        let i = cache.entry(p, points, ctx);
        let values = &cache.entries[i].1;
        out.clear();
        out.extend(
            points
                .iter()
                .zip(&weights)
                .zip(values)
                .map(|((&(r, v, _), w), nodes)| {
                    let modulation = |x: f64| {
                        nodes
                            .iter()
                            .find(|node| node.0 == x)
                            .map_or(0.0, |node| node.1)
                    };
                    w * (v - front_model_given(r, p, ctx, modulation))
                }),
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
    let model = Model::Differences {
        residuals: &residuals,
        steps: &steps,
    };
    fit(&model, p0, 200, 1e-6)
}

/// How far the fitted front radius moves, px, per px that the recorded pattern moves
/// inwards (`∂a/∂u` for the profile `v(r + u)`), to first order at the optimum
/// `fitted` of [`fit_front`] on `points`. An apex error `δ` along the sliding axis
/// moves the averaged pattern inwards by `m δ` (`m = sin φ/φ` over the sector): the
/// edge alone would follow it one for one, but the fringes fix `a` through
/// `r_m² = a² + 2R h_m` with the centre wavelength free, so `a` moves by more (by
/// ≈ 1.5 at a 40 µm contact, whose fringes lie at several times `a`).
pub(super) fn front_shift_response(
    points: &[(f64, f64, f64)],
    fitted: &Fitted<FRONT_PARAMETERS>,
    ctx: &FrontContext,
) -> Option<f64> {
    let p = &fitted.params;
    let optics = ctx.optics.with_spectrum(p[4] * 1e-9, p[5] * 1e-9);
    let u = 1e-2;
    let delta: Vec<f64> = points
        .iter()
        .map(|&(r, _, n)| {
            n.sqrt() * (front_model(r + u, p, &optics, ctx) - front_model(r, p, &optics, ctx))
        })
        .collect();
    let step = fitted.response(&delta)?;
    let k = -step[0] / u;
    k.is_finite().then_some(k)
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
    /// The front fit's jump at its edge, `B + C − L`, counts.
    pub jump: f64,
    /// The front fit's fringe.
    pub table: &'a ModulationTable,
    /// Pixel size, m.
    pub pixel_m: f64,
    /// The PSF the profiles were recorded through.
    pub psf: Psf,
}

/// Edge fit parameters: `[ρ (px), slope s, curvature c (1/m), L, g]`.
pub(super) const EDGE_PARAMETERS: usize = 5;

/// The local edge model at radius `r` px and its derivatives with respect to the
/// parameters: the level `L` inside `ρ`, beyond it `L + g · (J + C · (E(h) cos(q h) −
/// 1))` with the local gap `h = s d + c d²`, `d = (x − ρ)` in m, and the front fit's
/// fringe (jump `J`, contrast `C`, spectrum) — only the edge, the gap's slope and
/// curvature, the level and the gain `g` are local — seen through the PSF ([`Psf`]:
/// the kink and the jump at `ρ` would otherwise pull the fitted edge by a fraction of
/// the blur). The derivatives are piecewise exact (the gap's clamp at 0 and the
/// table's linear pieces). One pass over the PSF's nodes for both: the jump's share
/// and each node's fringe are the value's and the derivatives' alike.
pub(super) fn edge_model(r: f64, p: &[f64], ctx: &EdgeContext) -> (f64, [f64; EDGE_PARAMETERS]) {
    let (share, d_share) = (ctx.psf.jump(r, p[0]), ctx.psf.jump_slope(r, p[0]));
    let jump = p[4] * ctx.jump;
    let mut gradient = [p[4] * ctx.jump * d_share, 0.0, 0.0, 1.0, ctx.jump * share];
    // [`Psf::seen`]'s sum over the nodes beyond the edge, term by term.
    let continuous: f64 = ctx
        .psf
        .nodes(r)
        .iter()
        .filter(|&&(x, w)| w > 0.0 && x > p[0])
        .map(|&(x, weight)| {
            let d = (x - p[0]) * ctx.pixel_m;
            let h = (p[1] * d + p[2] * d * d).max(0.0);
            let (t, slope) = ctx.table.at_with_slope(h);
            let dh = p[4] * ctx.contrast * slope;
            let node = [
                -dh * ctx.pixel_m * (p[1] + 2.0 * p[2] * d),
                dh * d,
                dh * d * d,
                0.0,
                ctx.contrast * (t - 1.0),
            ];
            for (total, gk) in gradient.iter_mut().zip(node) {
                *total += weight * gk;
            }
            weight * (p[4] * (ctx.jump + ctx.contrast * (t - 1.0)) - jump)
        })
        .sum();
    (p[3] + jump * share + continuous, gradient)
}

/// Fits the local edge model to `points` from `p0`, with the model's analytic
/// derivatives.
pub(super) fn fit_edge(
    points: &[(f64, f64, f64)],
    p0: &[f64; EDGE_PARAMETERS],
    ctx: &EdgeContext,
) -> Option<Fitted<EDGE_PARAMETERS>> {
    let weights: Vec<f64> = points.iter().map(|p| p.2.sqrt()).collect();
    let both =
        |p: &[f64; EDGE_PARAMETERS], out: &mut Vec<f64>, rows: &mut Vec<[f64; EDGE_PARAMETERS]>| {
            out.clear();
            rows.clear();
            for (&(r, v, _), w) in points.iter().zip(&weights) {
                let (value, gradient) = edge_model(r, p, ctx);
                out.push(w * (v - value));
                rows.push(gradient.map(|gk| -w * gk));
            }
        };
    fit(&Model::Analytic(&both), p0, 100, 1e-6)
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
        for sigma_px in [0.0, 1.0] {
            let ctx = EdgeContext {
                contrast: -600.0,
                jump: -4.0,
                table: &table,
                pixel_m: 0.95e-6,
                psf: Psf { sigma_px },
            };
            let p = [140.3, 5.3e-3, 19.0, 310.0, 1.02];
            let steps = [1e-5, 1e-9, 1e-3, 1e-4, 1e-7];
            for i in 0..60 {
                // Radii off the edge by more than a difference step (the sharp model's
                // jump has no derivative there).
                let r = 138.01 + 0.37 * i as f64;
                let gradient = edge_model(r, &p, &ctx).1;
                for k in 0..EDGE_PARAMETERS {
                    let (mut up, mut down) = (p, p);
                    up[k] += steps[k];
                    down[k] -= steps[k];
                    let difference = (edge_model(r, &up, &ctx).0 - edge_model(r, &down, &ctx).0)
                        / (2.0 * steps[k]);
                    let scale = difference.abs().max(gradient[k].abs()).max(1e-9);
                    assert!(
                        (difference - gradient[k]).abs() <= 1e-3 * scale,
                        "σ = {sigma_px} px, r = {r}, parameter {k}: {difference} against {}",
                        gradient[k]
                    );
                }
            }
        }
    }

    #[test]
    fn a_blurred_jump_and_kink_are_the_gaussians_convolution() {
        // L inside 0, L + J + K x² beyond: the convolution with a Gaussian of σ is
        // L + J Φ(z) + K σ² ((z² + 1) Φ(z) + z φ(z)), z = r/σ (closed form), at the
        // radius shifted by σ²/(2r).
        let psf = Psf { sigma_px: 1.0 };
        let (level, jump, k) = (300.0, -2.0, 5.0);
        for i in 0..41 {
            let r = 40.0 - 4.0 + 0.2 * i as f64;
            let seen = psf.seen(r, (40.0, level, jump), |x| jump + k * (x - 40.0).powi(2));
            let z = psf.centre(r) - 40.0;
            let phi = (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt();
            let cdf = 0.5 * statrs::function::erf::erfc(-z / std::f64::consts::SQRT_2);
            let exact = level + jump * cdf + k * ((z * z + 1.0) * cdf + z * phi);
            // The 3-point rule's error on the kink: below 5 % of K σ² (4 % at 0.6 σ inside).
            assert!(
                (seen - exact).abs() < 0.05 * k,
                "r = {r}: {seen} against {exact}"
            );
        }
    }
}
