//! What the numerical model returns: its states (one [`ContactState`] for steady
//! and instantaneous solves) and its edge margins.

use super::*;

impl NumericalModel {
    /// The state of the SI shape at its root (MODEL.md §7): circular front of radius
    /// `ā`, elliptical rear of ratio ζ from θ = 90° (a circle leaves the footprint
    /// nowhere: 180°), with the derived quantities of `data`, the shape at the root.
    pub(super) fn state_at_root(
        &self,
        (pe0, abar, abar_dot): (f64, f64, f64),
        root: &Root,
        data: &ShapeData,
    ) -> ContactState {
        let d = self.derived(abar, pe0, data);
        let zeta = root.zeta;
        ContactState {
            pe0,
            abar,
            zeta,
            friction_ratio: Some(d.friction_ratio),
            dissipation_integral: Some(d.dissipation_integral),
            area_ratio: d.area_ratio,
            lift: d.lift,
            elastic_load: d.elastic_load,
            evaluations: root.evals,
            binding_angle: root.theta,
            margin_slope: root.slope.filter(|s| s.is_finite()),
            disconnected_branch: root.disconnected,
            front_radius_bar: abar,
            rear_radius_bar: abar * zeta,
            detachment_angle_deg: if zeta < 1.0 { 90.0 } else { 180.0 },
            dense_margin: None,
            abar_dot,
            line: None,
            free: None,
        }
    }
}

/// The edge criterion's margin at one shape (MODEL.md §7 item 3): the minimum `M`
/// over the edge band and the scope of the rescaled contact stress
/// ([`crate::physics::edge::band_margin`], ≥ 0: admissible) and where it is reached.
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
