//! What the numerical model returns: steady and instantaneous states, fields.

use super::*;

/// Steady sliding solution (MODEL.md §7 "Steady sliding", `ā̇ = 0`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteadyState {
    /// Péclet number on `a0`.
    pub pe0: f64,
    /// Steady reduced radius `ā_s = a_s/a0` (front semi-axis).
    pub abar: f64,
    /// Rear semi-axis ratio `ζ` (1 = circle).
    pub zeta: f64,
    /// `Ft/F = √(8/(3π)) (A/A0) √(I Pe0) ā^{5/2}` (P28).
    pub friction_ratio: f64,
    /// `I(ζ)` (P27).
    pub dissipation_integral: f64,
    /// `A/A0 = ā² Ā/π`.
    pub area_ratio: f64,
    /// `F̄_lift = ā⁵ Pe0 L(ζ)` (units of `2F/π`).
    pub lift: f64,
    /// `F̄_el = ā⁴ E(ζ)` (units of `2F/π`); `lift + elastic_load = π/2`.
    pub elastic_load: f64,
    /// Number of margin evaluations `M(ζ)` used.
    pub evaluations: usize,
    /// Binding angle `θ*` of the edge criterion at the root (`π`, the trailing
    /// edge, for a circle).
    pub binding_angle: f64,
    /// Slope `dM/dζ` of the admissibility margin at the root (0 for a circle;
    /// NaN if not estimated); with `binding_angle` it makes a state a
    /// warm-start hint.
    pub margin_slope: f64,
    /// Whether ζ lies on an admissible range *not connected to the circle*: the
    /// margin `M` rises again somewhere between ζ and 1 (a hump of a range that has
    /// vanished), so the largest admissible ζ has jumped to a second, disconnected
    /// range (docs/validation.md shows that ζ there is poorly converged in
    /// the number of harmonics). False on the branch that leaves the circle.
    pub disconnected_branch: bool,
}

/// Instantaneous transient solution at given `(ā, Pe0)` (MODEL.md §7 "Transient sliding").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateState {
    /// Reduced radius `ā` (input).
    pub abar: f64,
    /// Péclet number on `a0` (input).
    pub pe0: f64,
    /// `ā̇ = dā/dt̄` from the force balance (P24).
    pub abar_dot: f64,
    /// Rear semi-axis ratio `ζ` (1 = circle).
    pub zeta: f64,
    /// `Ft/F` (P28).
    pub friction_ratio: f64,
    /// `I(ζ)` (P27).
    pub dissipation_integral: f64,
    /// `A/A0 = ā² Ā/π`.
    pub area_ratio: f64,
    /// `F̄_lift = ā⁵ Pe0 L(ζ)`.
    pub lift: f64,
    /// `F̄_el = ā⁴ E(ζ)`.
    pub elastic_load: f64,
    /// Number of margin evaluations `M(ζ)` used.
    pub evaluations: usize,
    /// Binding angle `θ*` of the edge criterion at the root (`π`, the trailing
    /// edge, for a circle).
    pub binding_angle: f64,
    /// Slope `dM/dζ` of the admissibility margin at the root (0 for a circle;
    /// NaN if not estimated); with `binding_angle` it makes a state a
    /// warm-start hint.
    pub margin_slope: f64,
    /// Whether ζ lies on an admissible range *not connected to the circle*: the
    /// margin `M` rises again somewhere between ζ and 1 (a hump of a range that has
    /// vanished), so the largest admissible ζ has jumped to a second, disconnected
    /// range (docs/validation.md shows that ζ there is poorly converged in
    /// the number of harmonics). False on the branch that leaves the circle.
    pub disconnected_branch: bool,
}

/// The edge criterion's margin at one shape (MODEL.md §7 item 3): the
/// depth-normalized minimum `M` of the contact stress over the edge band (≥ 0:
/// admissible) and where it is reached.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EdgeMargin {
    /// The shape's rear semi-axis ratio ζ.
    pub zeta: f64,
    /// The margin `M(ζ)`.
    pub margin: f64,
    /// The angle θ* (radians) of the binding point.
    pub binding_angle: f64,
    /// The `ā̇` used (given, or from the force balance at this ζ).
    pub abar_dot: f64,
}
