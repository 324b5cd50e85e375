//! The contact states at the samples of one protocol segment (MODEL.md §8).
//!
//! Within a segment `Pe0` is constant, so a sample's state (its friction, area, ζ,
//! lift and elastic load) is a function of `ā` alone. A segment with at most
//! [`IntegratorConfig::max_solved_states`] samples solves the state of every sample.
//! A longer one (a 1 kHz force record has 10⁶ samples) solves that many states on a
//! uniform grid of `ā` over the range the samples visit and takes each sample's
//! quantities from a four-point (cubic) Lagrange interpolant on that grid, so the work
//! of a simulation no longer grows with the number of samples. The grid is split at
//! [`ContactModel::circular_below`], where the state stops being the circle's and its
//! quantities have a kink; the radii themselves always come from the integrator's
//! dense output at every sample.
//!
//! A disconnected solution branch (a jump of ζ between two admissible ranges) cannot
//! be interpolated across: when a grid state lies on one, every sample is solved.

use crate::dynamics::transient::IntegratorConfig;
use crate::model::{ContactModel, ContactState, ModelError, RateWorkspace};

/// What a sample takes from its contact state (poroelastic friction, no friction law).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SampleState {
    /// Poroelastic `Ft/F` (P28).
    pub(crate) ft_over_f: f64,
    /// `A/A0`.
    pub(crate) area_ratio: f64,
    /// The shape's ζ (1 for a circle).
    pub(crate) zeta: f64,
    /// Reduced lift `F̄_lift`.
    pub(crate) lift: f64,
    /// Reduced elastic load `F̄_el`.
    pub(crate) elastic_load: f64,
    /// Whether the state lies on a disconnected solution branch.
    pub(crate) disconnected_branch: bool,
}

impl SampleState {
    /// First contact (`ā = 0`): no contact, no friction.
    const FIRST_CONTACT: SampleState = SampleState {
        ft_over_f: 0.0,
        area_ratio: 0.0,
        zeta: 1.0,
        lift: 0.0,
        elastic_load: 0.0,
        disconnected_branch: false,
    };

    fn of(state: &ContactState) -> Result<Self, ModelError> {
        Ok(SampleState {
            ft_over_f: state.friction()?,
            area_ratio: state.area_ratio,
            zeta: state.zeta,
            lift: state.lift,
            elastic_load: state.elastic_load,
            disconnected_branch: state.disconnected_branch,
        })
    }

    fn values(&self) -> [f64; 5] {
        [
            self.ft_over_f,
            self.area_ratio,
            self.zeta,
            self.lift,
            self.elastic_load,
        ]
    }
}

/// The states at the reduced radii `abars` (in time order) of one segment at `pe0`.
pub(crate) fn sample_states(
    model: &dyn ContactModel,
    abars: &[f64],
    pe0: f64,
    config: &IntegratorConfig,
) -> Result<Vec<SampleState>, ModelError> {
    if abars.len() > config.max_solved_states.max(MIN_GRID) {
        if let Some(grid) = Grid::solve(model, abars, pe0, config.max_solved_states)? {
            return Ok(abars.iter().map(|&abar| grid.at(abar)).collect());
        }
    }
    // the samples are neighbouring states: warm-start each from the previous one (a
    // fresh workspace per segment keeps this a pure function of the protocol)
    let mut workspace = RateWorkspace::new();
    abars
        .iter()
        .map(|&abar| {
            if abar > 0.0 {
                SampleState::of(&model.rate_with(abar, pe0, &mut workspace)?)
            } else {
                Ok(SampleState::FIRST_CONTACT)
            }
        })
        .collect()
}

/// The fewest grid states of an interpolated segment (a cubic stencil per piece).
const MIN_GRID: usize = 8;

/// Solved states on uniform grids of `ā`, one grid per smooth piece.
struct Grid {
    pieces: Vec<Piece>,
}

/// States on a uniform grid of `ā − start`, or of `√(ā − start)` for the piece that
/// starts where the state leaves the circle (ζ − 1 and the quantities that follow it
/// grow there like the square root of the distance: smooth in that coordinate).
struct Piece {
    start: f64,
    step: f64,
    root: bool,
    values: Vec<[f64; 5]>,
}

impl Piece {
    /// The grid coordinate of `abar` (node `j` at coordinate `j`).
    fn coordinate(&self, abar: f64) -> f64 {
        let d = (abar - self.start).max(0.0);
        if self.root {
            d.sqrt() / self.step
        } else {
            d / self.step
        }
    }

    /// The radius of grid coordinate `x`.
    fn radius(&self, x: f64) -> f64 {
        if self.root {
            self.start + (x * self.step) * (x * self.step)
        } else {
            self.start + x * self.step
        }
    }
}

impl Grid {
    /// About `nodes` states over the positive radii of `abars`, or `None` when one
    /// of them lies on a disconnected branch.
    fn solve(
        model: &dyn ContactModel,
        abars: &[f64],
        pe0: f64,
        nodes: usize,
    ) -> Result<Option<Grid>, ModelError> {
        let positive = abars.iter().copied().filter(|a| *a > 0.0);
        let lo = positive.clone().fold(f64::INFINITY, f64::min);
        let hi = positive.fold(0.0, f64::max);
        if lo > hi {
            // no positive radius: every sample is at first contact
            return Ok(Some(Grid { pieces: Vec::new() }));
        }
        let bounds = match departure(model, pe0, lo, hi)? {
            Some(kink) => vec![(lo, kink, false), (kink, hi, true)],
            None => vec![(lo, hi, false)],
        };
        let total = hi - lo;
        let nodes = nodes.max(MIN_GRID);
        let mut workspace = RateWorkspace::new();
        let mut pieces = Vec::with_capacity(bounds.len());
        for (start, end, root) in bounds {
            let share = if total > 0.0 {
                (end - start) / total
            } else {
                1.0
            };
            // one state for a constant radius, else a cubic stencil at least
            let count = if end > start {
                ((nodes as f64 * share).round() as usize).max(4)
            } else {
                1
            };
            let span = if root {
                (end - start).sqrt()
            } else {
                end - start
            };
            let step = if count > 1 {
                span / (count - 1) as f64
            } else {
                0.0
            };
            let mut piece = Piece {
                start,
                step,
                root,
                values: Vec::with_capacity(count),
            };
            for j in 0..count {
                // the last node is the end itself, not a rounded sum
                let abar = if j + 1 == count {
                    end
                } else {
                    piece.radius(j as f64)
                };
                let state = SampleState::of(&model.rate_with(abar, pe0, &mut workspace)?)?;
                if state.disconnected_branch {
                    return Ok(None);
                }
                piece.values.push(state.values());
            }
            pieces.push(piece);
        }
        Ok(Some(Grid { pieces }))
    }

    /// The interpolated state at `abar` (inside the grid's range, or 0).
    fn at(&self, abar: f64) -> SampleState {
        if abar <= 0.0 || self.pieces.is_empty() {
            return SampleState::FIRST_CONTACT;
        }
        let piece = match self.pieces.as_slice() {
            [below, above] if abar > above.start => above,
            [first, ..] => first,
            [] => unreachable!("checked above"),
        };
        let v = piece.interpolate(abar);
        SampleState {
            ft_over_f: v[0].max(0.0),
            area_ratio: v[1].max(0.0),
            zeta: v[2].clamp(f64::MIN_POSITIVE, 1.0),
            lift: v[3],
            elastic_load: v[4],
            disconnected_branch: false,
        }
    }
}

/// The radius in `(lo, hi)` where the state stops being the circle (ζ = 1 below it,
/// ζ < 1 above: a kink of every quantity), by bisection to ~1e-13 relative; `None`
/// when the range does not cross it. Below [`ContactModel::circular_below`] the
/// state is the circle; a rate state (`ā̇ ≠ 0`) may stay circular above it.
fn departure(
    model: &dyn ContactModel,
    pe0: f64,
    lo: f64,
    hi: f64,
) -> Result<Option<f64>, ModelError> {
    let circle = |abar: f64| -> Result<bool, ModelError> { Ok(model.rate(abar, pe0)?.zeta >= 1.0) };
    let mut below = lo.max(model.circular_below(pe0));
    if below >= hi || !circle(below)? || circle(hi)? {
        return Ok(None);
    }
    let mut above = hi;
    for _ in 0..200 {
        if above - below <= 1e-13 * above {
            break;
        }
        let middle = 0.5 * (below + above);
        if circle(middle)? {
            below = middle;
        } else {
            above = middle;
        }
    }
    Ok((below > lo).then_some(below))
}

impl Piece {
    /// Four-point Lagrange interpolation on the uniform grid (the stencil kept inside
    /// the piece; exact at the nodes).
    fn interpolate(&self, abar: f64) -> [f64; 5] {
        let n = self.values.len();
        if self.step == 0.0 {
            return self.values[0];
        }
        let x = self.coordinate(abar);
        let i = (x.floor().max(0.0) as usize).clamp(1, n - 3);
        let s = x - i as f64;
        let weights = [
            -s * (s - 1.0) * (s - 2.0) / 6.0,
            (s + 1.0) * (s - 1.0) * (s - 2.0) / 2.0,
            -(s + 1.0) * s * (s - 2.0) / 2.0,
            (s + 1.0) * s * (s - 1.0) / 6.0,
        ];
        let mut out = [0.0; 5];
        for (w, node) in weights.iter().zip(&self.values[i - 1..i + 3]) {
            for (o, v) in out.iter_mut().zip(node) {
                *o += w * v;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ApproximateModel, CircularModel, SteadySource};
    use crate::numerical::NumericalModel;
    use crate::NumericalConfig;

    /// The interpolated states of a long segment agree with the states solved one by
    /// one, for the SI model across its departure from the circle and for closed
    /// forms: within 3e-7 of each quantity's largest magnitude (1.1e-7 measured for
    /// the SI model at Pe0 = 6, 1024 states, ā from 1 to 0.3).
    #[test]
    fn interpolated_states_agree_with_solved_states() {
        let si = NumericalModel::new(NumericalConfig::default()).unwrap();
        let approximate = ApproximateModel::new(SteadySource::Given { abar: 0.8 });
        let models: [(&dyn ContactModel, f64); 3] =
            [(&si, 6.0), (&approximate, 6.0), (&CircularModel, 0.5)];
        for (model, pe0) in models {
            // a contact from a0 down to below the SI model's circular threshold
            let abars: Vec<f64> = (0..3000)
                .map(|k| 1.0 - 0.7 * (k as f64 / 2999.0).sqrt())
                .collect();
            let grid = IntegratorConfig {
                max_solved_states: 1024,
                ..IntegratorConfig::default()
            };
            let every = IntegratorConfig {
                max_solved_states: usize::MAX,
                ..IntegratorConfig::default()
            };
            let fast = sample_states(model, &abars, pe0, &grid).unwrap();
            let exact = sample_states(model, &abars, pe0, &every).unwrap();
            // each quantity relative to its largest magnitude over the segment
            let mut scale = [f64::MIN_POSITIVE; 5];
            for e in &exact {
                for (m, v) in scale.iter_mut().zip(e.values()) {
                    *m = m.max(v.abs());
                }
            }
            let mut worst = 0.0_f64;
            for (f, e) in fast.iter().zip(&exact) {
                for (q, (a, b)) in f.values().iter().zip(e.values()).enumerate() {
                    worst = worst.max((a - b).abs() / scale[q]);
                }
            }
            assert!(
                worst < 3e-7,
                "{}: worst relative difference {worst:e}",
                model.name()
            );
        }
    }

    #[test]
    fn first_contact_and_a_constant_radius_are_exact() {
        let si = NumericalModel::new(NumericalConfig::default()).unwrap();
        let config = IntegratorConfig {
            max_solved_states: 8,
            ..IntegratorConfig::default()
        };
        let mut abars = vec![0.0];
        abars.extend(std::iter::repeat_n(0.9, 20));
        let states = sample_states(&si, &abars, 6.0, &config).unwrap();
        assert_eq!(states[0], SampleState::FIRST_CONTACT);
        let solved = SampleState::of(&ContactModel::rate(&si, 0.9, 6.0).unwrap()).unwrap();
        for s in &states[1..] {
            assert!((s.ft_over_f - solved.ft_over_f).abs() <= 1e-12 * solved.ft_over_f);
        }
    }
}
