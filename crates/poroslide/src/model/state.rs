//! The state of the contact, one type for every model: what a steady or an
//! instantaneous solve returns (MODEL.md §4–§7, §10).

use serde::Serialize;

use crate::free::line::ContourLine;
use crate::free::solution::FreeSolution;

/// A steady (`ā̇ = 0`) or instantaneous state of the contact at `(ā, Pe0)`, all
/// reduced (MODEL.md §7, "Derived quantities": forces in units of `2F/π`, lengths in
/// units of `a0`). Every model returns this type; what a model does not compute is
/// `None`, never NaN; what only one model computes is an `Option` of that model's
/// type ([`Self::free`]).
///
/// Serialized flat (one CSV column per field, the same columns for every model, so
/// tables of different models concatenate); the contact line and the free solver's
/// extras are not serialized.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactState {
    /// Péclet number on `a0`, `Pe0 = τ v/a0`.
    pub pe0: f64,
    /// Reduced footprint radius `ā = a/a0` (`a² = 2Rδ`; the SI's front radius).
    pub abar: f64,
    /// ζ-equivalent: the rear radius on the sliding axis in units of `a`, `ρ̄(π)`
    /// (the SI's ζ; 1 for a circle).
    pub zeta: f64,
    /// `Ft/F` of the scaling law P28 (P36 for a circle, P38–P39 for the approximate
    /// law); `None` where the caller asked for `ā̇` only
    /// ([`super::RateWorkspace::for_rates_only`]).
    pub friction_ratio: Option<f64>,
    /// Dissipation integral `I` (P27, `π/12` for a circle); `None` for the
    /// approximate law (it has none) and with `ā̇` only.
    pub dissipation_integral: Option<f64>,
    /// Contact area over that of the equilibrium circle, `A/A0 = ā² Ā/π` (the `A`
    /// of the interfacial friction, MODEL.md §11).
    pub area_ratio: f64,
    /// Lift force `F̄_lift` (units of `2F/π`).
    pub lift: f64,
    /// Elastic load `F̄_el = ā⁴ ∬(1 − r̄²) r̄ dr̄ dθ` (units of `2F/π`); equals
    /// `π/2 − F̄_lift` in steady state.
    pub elastic_load: f64,
    /// Solver evaluations used (margin evaluations of the SI model, line
    /// evaluations of the free line; 0 for closed forms).
    pub evaluations: usize,
    /// Angle where the edge criterion binds on the state's contact line, radians, for
    /// steady states and rates alike: the SI shape's θ* at its root, the free line's
    /// dense-check minimum, and π, the trailing edge, for a circle of any model (the
    /// circle's margin `2(1 + 2B + A cos θ)` is lowest there; the closed forms'
    /// states are circles). `None` only where a solve does not locate it (an SI root
    /// accepted before any margin was evaluated).
    pub binding_angle: Option<f64>,
    /// Slope `dM/dζ` of the SI model's admissibility margin at its root, `M` the
    /// edge margin of every model ([`crate::physics::edge::band_margin`] minimized over
    /// the band and the scope); `None` for other models (no single shape parameter)
    /// and where it was not estimated.
    pub margin_slope: Option<f64>,
    /// The SI shape lies on an admissible range of ζ not connected to the circle (a
    /// second, poorly converged branch: docs/validation.md); false for other models.
    pub disconnected_branch: bool,
    /// Front radius on the sliding axis, `ā ρ̄(0)` (units of `a0`).
    pub front_radius_bar: f64,
    /// Rear radius on the sliding axis, `ā ρ̄(π)` (units of `a0`).
    pub rear_radius_bar: f64,
    /// Where the contact line leaves the footprint, degrees (90 for the SI's
    /// ellipse, 180 for a circle).
    pub detachment_angle_deg: f64,
    /// The edge margin of the state's line, the same `M` as the SI model's
    /// ([`crate::physics::edge::band_margin`] minimized over the band and the scope),
    /// as the free line's dense check of the whole contour evaluates it (MODEL.md §10;
    /// ≥ 0 within the check's tolerance, the pinned offset above zero); `None` for the
    /// other models (the SI shape's margin vanishes at a root below the circle by
    /// construction; its slope there is `margin_slope`).
    pub dense_margin: Option<f64>,
    /// `ā̇ = dā/dt̄` (0 in steady state).
    pub abar_dot: f64,
    /// The free contact line `ρ̄(θ)` (MODEL.md §10); `None` for the circle, the
    /// approximate law and the SI shape (whose line is given by ζ, §7).
    #[serde(skip)]
    pub line: Option<ContourLine>,
    /// What the free-line solver adds (its series, offset, iterations and warm-start
    /// data: [`FreeSolution`]); `Some` for every state of the free-line model
    /// (its circles too), `None` for the other models. A state of the free-line
    /// model handed back to it as a hint warm-starts the next solve
    /// ([`crate::free::FreeModel::steady_from`]).
    #[serde(skip)]
    pub free: Option<FreeSolution>,
}

/// The warning for a state on the disconnected branch
/// ([`ContactState::disconnected_branch`]) at `(pe0, ā, ζ)`: the text the CLI and the
/// Python package both print.
pub fn disconnected_branch_warning(pe0: f64, abar: f64, zeta: f64) -> String {
    format!(
        "Pe0 = {pe0:.4}, a/a0 = {abar:.4}: the contact shape lies on an admissible range of \
         zeta not connected to the circle (zeta = {zeta:.3}): a second solution branch, \
         poorly converged in the number of harmonics (docs/validation.md, \"Disconnected \
         branch\")"
    )
}

impl ContactState {
    /// A circular contact of radius `abar` at `pe0` with rate `abar_dot`, friction
    /// `friction_ratio` and lift `lift`: everything the closed forms of MODEL.md §5–§6
    /// give (`ζ = 1`, `A/A0 = ā²`, `F̄_el = π ā⁴/2`).
    pub(crate) fn circle(
        pe0: f64,
        abar: f64,
        abar_dot: f64,
        friction_ratio: f64,
        dissipation_integral: Option<f64>,
        lift: f64,
    ) -> Self {
        ContactState {
            pe0,
            abar,
            zeta: 1.0,
            friction_ratio: Some(friction_ratio),
            dissipation_integral,
            area_ratio: abar * abar,
            lift,
            elastic_load: crate::physics::derived::elastic_load(abar, std::f64::consts::FRAC_PI_2),
            evaluations: 0,
            binding_angle: Some(std::f64::consts::PI),
            margin_slope: None,
            disconnected_branch: false,
            front_radius_bar: abar,
            rear_radius_bar: abar,
            detachment_angle_deg: 180.0,
            dense_margin: None,
            abar_dot,
            line: None,
            free: None,
        }
    }

    /// Whether the contact is a circle: no free line and `ζ = 1`.
    pub fn is_circle(&self) -> bool {
        self.line.is_none() && self.zeta == 1.0
    }

    /// The contact line sampled at `n ≥ 2` angles on `[0°, 180°]`:
    /// `(θ in degrees, ρ̄)`, for every model (the SI's ellipse from ζ, MODEL.md §7).
    pub fn contour(&self, n: usize) -> (Vec<f64>, Vec<f64>) {
        let n = n.max(2);
        (0..n)
            .map(|i| {
                let theta = std::f64::consts::PI * i as f64 / (n - 1) as f64;
                (theta.to_degrees(), self.rho(theta))
            })
            .unzip()
    }

    /// The contact line `ρ̄(θ)` in units of `a` at `theta` (radians).
    pub fn rho(&self, theta: f64) -> f64 {
        match &self.line {
            Some(line) => line.radius(theta),
            None => crate::series::contact_radius(self.zeta, theta),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use crate::free::FreeModel;
    use crate::model::{ApproximateModel, CircularModel, ContactModel, SteadySource};
    use crate::numerical::NumericalModel;
    use crate::{FreeConfig, NumericalConfig};

    /// One rule for `binding_angle` in every model: reported for steady states and
    /// rates alike, π for a circle, and for the free line the angle of its own dense
    /// check (the steady states' values were reported before; the free rates' are new).
    #[test]
    fn the_binding_angle_is_reported_for_steady_states_and_rates_of_every_model() {
        let free = FreeModel::new(FreeConfig::default()).unwrap();
        let si = NumericalModel::new(NumericalConfig::default()).unwrap();
        let approximate = ApproximateModel::new(SteadySource::Given { abar: 0.9 });
        let models: [&dyn ContactModel; 4] = [&CircularModel, &approximate, &si, &free];
        for model in models {
            let name = model.name();
            // a circle, sliding (ā⁵Pe0 = 0.19) and at rest
            for state in [model.rate(0.5, 6.0).unwrap(), model.steady(0.5).unwrap()] {
                assert!(state.is_circle(), "{name}");
                assert_eq!(
                    state.binding_angle,
                    Some(PI),
                    "{name} at ā = {}",
                    state.abar
                );
            }
            if name == "si" || name == "free" {
                let steady = model.steady(6.0).unwrap();
                let rate = model.rate(0.9 * steady.abar, 6.0).unwrap();
                for state in [steady, rate] {
                    assert!(!state.is_circle(), "{name}");
                    let theta = state.binding_angle.expect("located");
                    assert!(theta > 0.0 && theta < PI, "{name}: θ* = {theta}");
                }
            }
        }
        // the free line's rates: where the dense check of the returned line binds
        for abar in [1.0, 0.9] {
            let rate = free.rate(abar, 12.4).unwrap();
            let (_, theta) = free.dense_margin(&rate).unwrap();
            let reported = rate.binding_angle.expect("located");
            assert!((reported - theta).abs() <= 1e-9, "{reported} vs {theta}");
        }
    }
}
