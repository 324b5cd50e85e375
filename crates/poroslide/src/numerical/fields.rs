//! Pore pressure and contact stress fields of a state (SI Fig. 1, field maps).

use super::*;

impl NumericalModel {
    // ---------------------------- fields --------------------------------

    /// `p̄`, `σ̄` and `ā²(1 − r̄²)` along `y = 0` from `x̄ = −ζ` to `x̄ = 1`
    /// (`points ≥ 2` samples; SI Fig. 1). Uses the direct shape solve.
    pub fn field_axis(
        &self,
        abar: f64,
        abar_dot: f64,
        pe0: f64,
        zeta: f64,
        points: usize,
    ) -> Result<FieldProfile, SolverError> {
        let sh = self.shape(zeta)?;
        let points = points.max(2);
        let mut out = FieldProfile {
            abar,
            abar_dot,
            pe0,
            zeta,
            x: Vec::with_capacity(points),
            pressure: Vec::with_capacity(points),
            stress: Vec::with_capacity(points),
            elastic: Vec::with_capacity(points),
        };
        for k in 0..points {
            let x = -zeta + (1.0 + zeta) * k as f64 / (points - 1) as f64;
            let (r, th) = if x < 0.0 { (-x, PI) } else { (x, 0.0) };
            let (p, s, e) = point_fields(&sh, abar, abar_dot, pe0, r, th);
            out.x.push(x);
            out.pressure.push(p);
            out.stress.push(s);
            out.elastic.push(e);
        }
        Ok(out)
    }

    /// Fields on an `nx × ny` grid over `x̄ ∈ [−ζ, 1]`, `ȳ ∈ [−1, 1]`;
    /// points outside the contact are flagged `inside = false` with zero values.
    pub fn field_grid(
        &self,
        abar: f64,
        abar_dot: f64,
        pe0: f64,
        zeta: f64,
        nx: usize,
        ny: usize,
    ) -> Result<FieldGrid, SolverError> {
        let sh = self.shape(zeta)?;
        let (nx, ny) = (nx.max(2), ny.max(2));
        let x: Vec<f64> = (0..nx)
            .map(|i| -zeta + (1.0 + zeta) * i as f64 / (nx - 1) as f64)
            .collect();
        let y: Vec<f64> = (0..ny)
            .map(|j| -1.0 + 2.0 * j as f64 / (ny - 1) as f64)
            .collect();
        let mut g = FieldGrid {
            abar,
            abar_dot,
            pe0,
            zeta,
            inside: Vec::with_capacity(nx * ny),
            pressure: Vec::with_capacity(nx * ny),
            stress: Vec::with_capacity(nx * ny),
            elastic: Vec::with_capacity(nx * ny),
            x: x.clone(),
            y: y.clone(),
        };
        for &yy in &y {
            for &xx in &x {
                let r = xx.hypot(yy);
                let th = yy.atan2(xx);
                let inside = r <= sh.radius(th) * (1.0 + 1e-12);
                let (p, s, e) = if inside {
                    point_fields(&sh, abar, abar_dot, pe0, r, th)
                } else {
                    (0.0, 0.0, 0.0)
                };
                g.inside.push(inside);
                g.pressure.push(p);
                g.stress.push(s);
                g.elastic.push(e);
            }
        }
        Ok(g)
    }
}
