//! The apex: a coarse centre from the dark contact, then the common centre of the
//! circular outer fringes (MODEL.md §12) from their extrema along rays.
//!
//! Along any ray from any point, the profile of a radial pattern `f(|p − c|)` has an
//! extremum where the ray crosses a circle `f′ = 0`, so the extrema found on rays from a
//! provisional centre lie on the fringe circles whatever that centre's error: a fit of
//! circles of common centre and one radius per order (linear least squares, refined on
//! the geometric distances; with one round of outlier rejection) gives the apex to a
//! fraction of a pixel.

use super::Image;

/// The dark contact, coarse: centre and inscribed radius (px).
pub(super) struct Coarse {
    pub x: f64,
    pub y: f64,
    pub radius: f64,
}

/// Binning factor of the coarse search.
const BIN: usize = 4;

/// The centre of the largest disc inscribed in the dark region (below half-way between
/// the 2nd percentile and the median) of the 4×4-binned image.
pub(super) fn coarse_centre(image: &Image) -> Option<Coarse> {
    let (w, h) = (image.width / BIN, image.height / BIN);
    if w < 4 || h < 4 {
        return None;
    }
    // Each bin's sum in the order pixel by pixel along the rows (counts are exact in
    // f64 sums, so the grouping by four does not change the bits).
    let mut small = vec![0.0f64; w * h];
    for y in 0..h * BIN {
        let row = &image.data[y * image.width..y * image.width + w * BIN];
        let bins = &mut small[(y / BIN) * w..(y / BIN + 1) * w];
        for (bin, pixels) in bins.iter_mut().zip(row.chunks_exact(BIN)) {
            *bin += pixels.iter().map(|&v| v as f64).sum::<f64>();
        }
    }
    let mut sorted = small.clone();
    let n = sorted.len();
    let median = *sorted.select_nth_unstable_by(n / 2, f64::total_cmp).1;
    let low = *sorted[..n / 2]
        .select_nth_unstable_by(n / 50, f64::total_cmp)
        .1;
    let threshold = 0.5 * (low + median);
    // Two-pass chamfer distance (3-4) to the nearest bright pixel or the frame border,
    // on the grid padded by a border of bright pixels (no bounds checks a pixel).
    let big = u32::MAX / 2;
    let stride = w + 2;
    let mut padded = vec![0u32; stride * (h + 2)];
    for (y, bins) in small.chunks_exact(w).enumerate() {
        let row = &mut padded[(y + 1) * stride + 1..(y + 1) * stride + 1 + w];
        for (p, &v) in row.iter_mut().zip(bins) {
            *p = if v < threshold { big } else { 0 };
        }
    }
    for y in 1..=h {
        for i in y * stride + 1..y * stride + 1 + w {
            if padded[i] == 0 {
                continue;
            }
            let m = (padded[i - 1] + 3)
                .min(padded[i - stride] + 3)
                .min(padded[i - stride - 1] + 4)
                .min(padded[i - stride + 1] + 4);
            padded[i] = padded[i].min(m);
        }
    }
    for y in (1..=h).rev() {
        for i in (y * stride + 1..y * stride + 1 + w).rev() {
            if padded[i] == 0 {
                continue;
            }
            let m = (padded[i + 1] + 3)
                .min(padded[i + stride] + 3)
                .min(padded[i + stride + 1] + 4)
                .min(padded[i + stride - 1] + 4);
            padded[i] = padded[i].min(m);
        }
    }
    let d: Vec<u32> = padded
        .chunks_exact(stride)
        .skip(1)
        .take(h)
        .flat_map(|row| row[1..=w].iter().copied())
        .collect();
    let (best, &dist) = d.iter().enumerate().max_by_key(|(_, v)| **v)?;
    let radius = dist as f64 / 3.0 * BIN as f64;
    if radius < 3.0 * BIN as f64 {
        return None;
    }
    // The centroid and area of the dark component around the deepest pixel (a
    // bright spot inside the contact only makes a hole in it).
    let mut seen = vec![false; w * h];
    let mut stack = vec![best];
    seen[best] = true;
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
    while let Some(i) = stack.pop() {
        let (x, y) = (i % w, i / w);
        sx += x as f64;
        sy += y as f64;
        n += 1.0;
        let neighbours = [
            (x > 0).then(|| i - 1),
            (x + 1 < w).then(|| i + 1),
            (y > 0).then(|| i - w),
            (y + 1 < h).then(|| i + w),
        ];
        for j in neighbours.into_iter().flatten() {
            if !seen[j] && d[j] > 0 {
                seen[j] = true;
                stack.push(j);
            }
        }
    }
    let scale = BIN as f64;
    Some(Coarse {
        x: (sx / n + 0.5) * scale - 0.5,
        y: (sy / n + 0.5) * scale - 0.5,
        radius: radius.max((n / std::f64::consts::PI).sqrt() * scale),
    })
}

/// An extremum of the radial profile: radius (px) and kind (`true`: bright).
#[derive(Debug, Clone, Copy)]
pub(super) struct Extremum {
    pub radius: f64,
    pub bright: bool,
}

/// The first `count` alternating extrema (bright first) beyond `start` of a profile
/// sampled at `step` px from radius 0, smoothed over `smooth` samples; a swing must
/// exceed `min_swing` counts to count.
pub(super) fn profile_extrema(
    profile: &[f64],
    step: f64,
    start: f64,
    count: usize,
    min_swing: f64,
) -> Vec<Extremum> {
    let n = profile.len();
    let mut out = Vec::new();
    let mut i = ((start / step) as usize).min(n);
    let mut bright = true;
    // Track the running extremum; accept it once the profile turned back by min_swing.
    let mut best_i = i;
    while i < n && out.len() < count {
        let v = profile[i];
        let b = profile[best_i];
        if (bright && v > b) || (!bright && v < b) {
            best_i = i;
        } else if (bright && b - v > min_swing) || (!bright && v - b > min_swing) {
            out.push(Extremum {
                radius: best_i as f64 * step,
                bright,
            });
            bright = !bright;
            best_i = i;
        }
        i += 1;
    }
    out
}

/// A fringe extremum found on a ray: image point and order index.
struct RayPoint {
    x: f64,
    y: f64,
    order: usize,
    ray: usize,
}

/// The sub-sample position of the extremum of `samples` near index `k`: vertex of a
/// least-squares parabola over `k ± half` (None when it falls outside).
fn parabola_vertex(samples: &[f64], k: usize, half: usize) -> Option<f64> {
    if k < half || k + half >= samples.len() || half == 0 {
        return None;
    }
    // Fit v = c0 + c1 u + c2 u² with u = i − k (symmetric abscissae: closed form).
    let (mut s0, mut s1, mut s2) = (0.0, 0.0, 0.0);
    let (mut u2, mut u4) = (0.0, 0.0);
    for i in 0..=2 * half {
        let u = i as f64 - half as f64;
        let v = samples[k - half + i];
        s0 += v;
        s1 += u * v;
        s2 += u * u * v;
        u2 += u * u;
        u4 += u * u * u * u;
    }
    let m = (2 * half + 1) as f64;
    let c1 = s1 / u2;
    let c2 = (s2 - u2 * s0 / m) / (u4 - u2 * u2 / m);
    if c2 == 0.0 {
        return None;
    }
    let vertex = -c1 / (2.0 * c2);
    (vertex.abs() <= half as f64).then_some(k as f64 + vertex)
}

/// The apex from the fringe extrema on `rays` rays over the directions
/// `direction ± half_angle` (radians; `π` for every direction), from the provisional
/// centre `(cx, cy)` and the extrema `extrema` of its radial profile. Returns the
/// centre, one radius per order (px, NaN for an order without points) and the centre's
/// covariance `[xx, xy, yy]` (px²), or None with fewer than two usable orders.
pub(super) fn fringe_centre(
    image: &Image,
    cx: f64,
    cy: f64,
    extrema: &[Extremum],
    direction: f64,
    half_angle: f64,
    rays: usize,
) -> Option<(f64, f64, Vec<f64>, [f64; 3])> {
    let step = 0.5;
    let mut points = Vec::new();
    let mut samples = Vec::new();
    // Each order's search window: ±0.35 of its distance to the neighbouring orders.
    let windows: Vec<(f64, f64)> = (0..extrema.len())
        .map(|order| {
            let e = extrema[order].radius;
            let next = extrema.get(order + 1).map(|n| n.radius);
            let prev = if order == 0 {
                None
            } else {
                Some(extrema[order - 1].radius)
            };
            let gap = match (prev, next) {
                (Some(p), Some(n)) => (e - p).min(n - e),
                (Some(p), None) => e - p,
                (None, Some(n)) => n - e,
                (None, None) => 10.0,
            };
            (e - 0.35 * gap, e + 0.35 * gap)
        })
        .collect();
    for i in 0..rays {
        let phi = direction + half_angle * (2.0 * (i as f64 + 0.5) / rays as f64 - 1.0);
        let (ux, uy) = (phi.cos(), phi.sin());
        for (order, (e, &(lo, hi))) in extrema.iter().zip(&windows).enumerate() {
            // Samples over the window, at 0.5 px from the ray's origin.
            let k0 = (lo / step).ceil().max(0.0) as usize;
            let k1 = (hi / step).floor().max(0.0) as usize;
            samples.clear();
            for k in k0..=k1 {
                // Through `u32` (window indices are small): one conversion instruction.
                let t = f64::from(k as u32) * step;
                match image.bilinear(cx + t * ux, cy + t * uy) {
                    Some(v) => samples.push(v),
                    None => break,
                }
            }
            if samples.len() < 5 || samples.len() < k1 - k0 + 1 {
                continue;
            }
            let last = samples.len() - 1;
            let k = (0..=last)
                .max_by(|&a, &b| {
                    let (va, vb) = (samples[a], samples[b]);
                    if e.bright {
                        va.total_cmp(&vb)
                    } else {
                        vb.total_cmp(&va)
                    }
                })
                .expect("a non-empty window");
            if k == 0 || k == last {
                continue;
            }
            let half = ((0.3 * (hi - lo) / 2.0 / step) as usize).max(2);
            if let Some(u) = parabola_vertex(&samples, k, half) {
                let t = (k0 as f64 + u) * step;
                points.push(RayPoint {
                    x: t * ux,
                    y: t * uy,
                    order,
                    ray: i,
                });
            }
        }
    }
    let orders = extrema.len();
    // Round 1 unweighted; round 2 without outliers and weighted by each order's
    // scatter (the outer fringes, of lower contrast, scatter more).
    let mut weights = vec![1.0; points.len()];
    let mut solution = None;
    for _round in 0..2 {
        let (x0, y0, radii, cov) = circle_fit(&points, &weights, orders)?;
        let distances: Vec<f64> = points
            .iter()
            .map(|p| (p.x - x0).hypot(p.y - y0) - radii[p.order])
            .collect();
        let mut variance = vec![(0.0f64, 0.0f64); orders];
        for (p, d) in points.iter().zip(&distances) {
            variance[p.order].0 += d * d;
            variance[p.order].1 += 1.0;
        }
        let mut abs: Vec<f64> = distances.iter().map(|d| d.abs()).collect();
        let middle = abs.len() / 2;
        let mad = abs
            .select_nth_unstable_by(middle, f64::total_cmp)
            .1
            .max(0.02);
        for ((w, d), p) in weights.iter_mut().zip(&distances).zip(&points) {
            let (sum, n) = variance[p.order];
            let var_d = (sum / n.max(1.0)).max(1e-4);
            let r = radii[p.order].max(1.0);
            *w = if d.abs() < 3.0 * 1.4826 * mad {
                1.0 / (4.0 * r * r * var_d)
            } else {
                0.0
            };
        }
        solution = Some((cx + x0, cy + y0, radii, cov));
    }
    let (x, y, radii, cov) = solution?;
    let jackknife = jackknife_covariance(&points, &weights, orders, rays);
    // The larger of the two: neighbouring points share errors (dust, a noisy patch)
    // that the scatter of independent points misses, and the jackknife catches.
    let cov = match jackknife {
        Some(j) if j[0] + j[2] > cov[0] + cov[2] => j,
        _ => cov,
    };
    Some((x, y, radii, cov))
}

/// Delete-one-block jackknife covariance of the centre over 8 blocks of adjacent rays.
fn jackknife_covariance(
    points: &[RayPoint],
    weights: &[f64],
    orders: usize,
    rays: usize,
) -> Option<[f64; 3]> {
    let blocks = 8;
    let mut estimates = Vec::with_capacity(blocks);
    for b in 0..blocks {
        let w: Vec<f64> = points
            .iter()
            .zip(weights)
            .map(|(p, &w)| {
                if p.ray * blocks / rays.max(1) == b {
                    0.0
                } else {
                    w
                }
            })
            .collect();
        // The linear fit suffices here: its bias is common to every block and
        // cancels in their spread.
        let (x0, y0, _) = algebraic_circle_fit(points, &w, orders)?;
        estimates.push((x0, y0));
    }
    let k = blocks as f64;
    let (mx, my) = (
        estimates.iter().map(|e| e.0).sum::<f64>() / k,
        estimates.iter().map(|e| e.1).sum::<f64>() / k,
    );
    let f = (k - 1.0) / k;
    Some([
        f * estimates.iter().map(|e| (e.0 - mx).powi(2)).sum::<f64>(),
        f * estimates
            .iter()
            .map(|e| (e.0 - mx) * (e.1 - my))
            .sum::<f64>(),
        f * estimates.iter().map(|e| (e.1 - my).powi(2)).sum::<f64>(),
    ])
}

/// Circles of common centre `(x0, y0)` and radii `r_j` through `points`, weighted (weight
/// 0 drops a point), with the covariance of `(x0, y0)` from the weighted scatter.
///
/// First linear least squares on `2x x0 + 2y y0 − c_j = x² + y²`, `c_j = x0² + y0² −
/// r_j²` (the algebraic fit), then Gauss–Newton on the geometric distances
/// `|p − c| − r_j` from there, weighted by `w (2 r_j)²` (the algebraic weight carried to
/// distances): on an arc — the leading half-plane — the algebraic fit is biased towards
/// the arc by the points' scatter (by ≈ 0.03 px of a 40 µm contact's apex at the
/// default noise), the geometric one is not.
fn circle_fit(
    points: &[RayPoint],
    weights: &[f64],
    orders: usize,
) -> Option<(f64, f64, Vec<f64>, [f64; 3])> {
    let (x0, y0, radii) = algebraic_circle_fit(points, weights, orders)?;
    let n = 2 + orders;
    let mut per_order = vec![0usize; orders];
    for (p, _) in points.iter().zip(weights).filter(|(_, w)| **w > 0.0) {
        per_order[p.order] += 1;
    }
    let used = per_order.iter().filter(|&&c| c >= 3).count();
    let geometric: Vec<f64> = points
        .iter()
        .zip(weights)
        .map(|(p, &w)| {
            let r = radii[p.order];
            if r.is_finite() {
                w * 4.0 * r * r
            } else {
                0.0
            }
        })
        .collect();
    let mut solution: Vec<f64> = [x0, y0]
        .into_iter()
        .chain(radii.iter().map(|r| if r.is_finite() { *r } else { 0.0 }))
        .collect();
    let mut inverse = nalgebra::DMatrix::<f64>::zeros(n, n);
    let mut ssr = 0.0;
    let mut m = 0usize;
    // Gauss–Newton from a start within a fraction of a pixel: three steps reach the
    // optimum to rounding; the last normal matrix gives the covariance.
    for _ in 0..3 {
        let mut ata = nalgebra::DMatrix::<f64>::zeros(n, n);
        let mut atb = nalgebra::DVector::<f64>::zeros(n);
        (ssr, m) = (0.0, 0);
        for (p, &w) in points.iter().zip(&geometric).filter(|(_, w)| **w > 0.0) {
            let (dx, dy) = (p.x - solution[0], p.y - solution[1]);
            let d = (dx * dx + dy * dy).sqrt().max(1e-9);
            let e = d - solution[2 + p.order];
            let row = [(0, -dx / d), (1, -dy / d), (2 + p.order, -1.0)];
            for &(i, vi) in &row {
                atb[i] -= w * vi * e;
                for &(j, vj) in &row {
                    ata[(i, j)] += w * vi * vj;
                }
            }
            ssr += w * e * e;
            m += 1;
        }
        for (j, &c) in per_order.iter().enumerate() {
            if c == 0 {
                ata[(2 + j, 2 + j)] = 1.0;
            }
        }
        inverse = ata.try_inverse()?;
        let step = &inverse * &atb;
        for (s, d) in solution.iter_mut().zip(step.iter()) {
            *s += d;
        }
    }
    let dof = m.saturating_sub(2 + used).max(1) as f64;
    let s2 = ssr / dof;
    let cov = [
        inverse[(0, 0)] * s2,
        inverse[(0, 1)] * s2,
        inverse[(1, 1)] * s2,
    ];
    let radii = (0..orders)
        .map(|j| {
            if per_order[j] == 0 {
                f64::NAN
            } else {
                solution[2 + j].max(0.0)
            }
        })
        .collect();
    Some((solution[0], solution[1], radii, cov))
}

/// The algebraic circle fit of [`circle_fit`]: centre and radii (NaN for an order
/// without points), or None with fewer than two orders of three points.
fn algebraic_circle_fit(
    points: &[RayPoint],
    weights: &[f64],
    orders: usize,
) -> Option<(f64, f64, Vec<f64>)> {
    let n = 2 + orders;
    let mut ata = nalgebra::DMatrix::<f64>::zeros(n, n);
    let mut atb = nalgebra::DVector::<f64>::zeros(n);
    let mut per_order = vec![0usize; orders];
    for (p, &w) in points.iter().zip(weights).filter(|(_, w)| **w > 0.0) {
        let row = [(0, 2.0 * p.x), (1, 2.0 * p.y), (2 + p.order, -1.0)];
        let b = p.x * p.x + p.y * p.y;
        for &(i, vi) in &row {
            atb[i] += w * vi * b;
            for &(j, vj) in &row {
                ata[(i, j)] += w * vi * vj;
            }
        }
        per_order[p.order] += 1;
    }
    // Orders without points would make the system singular: pin their c_j.
    let used = per_order.iter().filter(|&&c| c >= 3).count();
    if used < 2 {
        return None;
    }
    for (j, &c) in per_order.iter().enumerate() {
        if c == 0 {
            ata[(2 + j, 2 + j)] = 1.0;
        }
    }
    let solution = ata.try_inverse()? * atb;
    let (x0, y0) = (solution[0], solution[1]);
    let radii = (0..orders)
        .map(|j| {
            if per_order[j] == 0 {
                f64::NAN
            } else {
                (x0 * x0 + y0 * y0 - solution[2 + j]).max(0.0).sqrt()
            }
        })
        .collect();
    Some((x0, y0, radii))
}
