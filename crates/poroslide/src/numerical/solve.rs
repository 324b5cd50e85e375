//! Steady sliding (`ā̇ = 0`, unknowns `ā_s, ζ`) and instantaneous transient
//! states (unknowns `ā̇, ζ`) of MODEL.md §7, with the derived quantities.

use super::*;

impl NumericalModel {
    // ---------------------------- steady --------------------------------

    /// Steady sliding at `Pe0` (MODEL.md §7 "Steady sliding"): the largest
    /// admissible `ζ` with `ā_s(ζ)` from `ā⁴E + ā⁵Pe0 L = π/2`.
    ///
    /// Domain: `0 ≤ Pe0 ≤ 100`. Circle (`ζ = 1`, `ā_s = 1`) iff `Pe0 ≤ 1`.
    ///
    /// A cold solve: see [`Self::steady_from`] for the warm-started one.
    ///
    /// ```
    /// use poroslide::{NumericalConfig, numerical::NumericalModel};
    /// let model = NumericalModel::new(NumericalConfig::default()).unwrap();
    /// assert_eq!(model.steady(0.8).unwrap().zeta, 1.0); // Pe0 ≤ 1: a circle
    /// let s = model.steady(6.0).unwrap();
    /// assert!(s.abar < 1.0 && s.zeta < 1.0 && !s.disconnected_branch);
    /// ```
    pub fn steady(&self, pe0: f64) -> Result<ContactState, SolverError> {
        self.steady_impl(pe0, None)
    }

    /// [`Self::steady`] started from an explicit `hint` (typically the solution
    /// at a nearby `Pe0`, e.g. the previous point of a sweep). `None` gives a
    /// cold solve. The answer is the cold one, bit for bit (the root's last bits
    /// come from a finish that ignores the hint); only `evaluations` depends on
    /// the hint, and a poor hint only costs evaluations.
    pub fn steady_from(
        &self,
        pe0: f64,
        hint: Option<&ContactState>,
    ) -> Result<ContactState, SolverError> {
        self.steady_impl(pe0, hint.and_then(Warm::from_state))
    }

    pub(super) fn steady_impl(
        &self,
        pe0: f64,
        warm: Option<Warm>,
    ) -> Result<ContactState, SolverError> {
        check_pe0(pe0)?;
        let w = self.config.edge.band;
        let no_radius = SolverError::RootNotConverged {
            pe0,
            abar: None,
            what: "steady radius",
        };
        // Initial step from the near-circle estimate 1 − ζ² ≈ 2(Pe0 − 1) w̄, i.e.
        // 1 − ζ ≈ (Pe0 − 1) w̄; the converged roots lie 1.0–1.25 times beyond it
        // (Pe0 = 3…15, docs/validation.md), so the first trial is just short of it.
        let step = (1.1 * (pe0 - 1.0) * w).min(0.5) + 1e-4;
        // The radius at each ζ is solved from the same start (not the previous
        // ζ's radius), so that the margin is a function of ζ alone: the root's
        // finish depends on that (`finish_root`).
        let (root, data) = self.root_state(
            (pe0, None),
            pe0 <= 1.0,
            |d| {
                let abar = steady_radius(d, pe0, 1.0).ok_or(no_radius.clone())?;
                Ok(MarginParams {
                    a: abar * pe0,
                    b: 0.0,
                    depth: w / abar,
                })
            },
            step,
            warm,
        )?;
        let abar = steady_radius(&data, pe0, 1.0).ok_or(no_radius)?;
        Ok(self.state_at_root((pe0, abar, 0.0), &root, &data))
    }

    /// The largest admissible ζ of one state (`(Pe0, ā)`, `ā` `None` for a steady
    /// state), the circle where `circular`; returns the root and the shape data at
    /// it. A search that fails is the typed error naming the state.
    fn root_state<P>(
        &self,
        (pe0, abar): (f64, Option<f64>),
        circular: bool,
        params: P,
        step: f64,
        warm: Option<Warm>,
    ) -> Result<(Root, ShapeData), SolverError>
    where
        P: FnMut(&ShapeData) -> Result<MarginParams, SolverError>,
    {
        // A steady state (no ā) has ā̇ = 0: its margins need no β.
        let mut data = self.empty_data(if abar.is_some() {
            Columns::All
        } else {
            Columns::WithoutBeta
        });
        let root = if circular {
            Root::circle()
        } else {
            let mut buf = self.margin_scratch();
            let res = self.solve_root(
                params,
                step,
                warm.filter(|w| w.zeta < 1.0),
                &mut data,
                &mut buf,
            );
            match res {
                Ok(r) => r,
                Err(RootErr::NoAdmissible) => {
                    return Err(SolverError::NoAdmissibleShape {
                        pe0,
                        abar,
                        zeta_min: self.config.zeta_min,
                    })
                }
                Err(RootErr::Solver(e)) => return Err(e),
                Err(RootErr::Bracket) => {
                    return Err(SolverError::RootNotConverged {
                        pe0,
                        abar,
                        what: "bracket of the largest admissible zeta",
                    })
                }
            }
        };
        // What the state needs at its root: the integrals of the force balance and
        // the derived quantities.
        if data.zeta != root.zeta {
            data.columns = Columns::Integrals;
            self.shape_data(root.zeta, &mut data)?;
        }
        Ok((root, data))
    }

    /// The derived quantities of MODEL.md §7 for a contact of reduced radius `abar`
    /// with the shape in `data`, forces in units of `2F/π`: area
    /// `A/A0 = ā² Ā(ζ)/π`, dissipation integral `I` (P27), friction (P28), lift
    /// `ā⁵ Pe0 L(ζ)` and elastic load `ā⁴ E(ζ)`.
    pub(super) fn derived(&self, abar: f64, pe0: f64, data: &ShapeData) -> Derived {
        let dissipation_integral = self.dissipation_of(data);
        let area_ratio = derived::area_ratio(abar, area_exact(data.zeta));
        Derived {
            friction_ratio: derived::friction_ratio(area_ratio, dissipation_integral, pe0, abar),
            dissipation_integral,
            area_ratio,
            lift: derived::lift(abar, pe0, data.l),
            elastic_load: derived::elastic_load(abar, elastic_integral_exact(data.zeta)),
        }
    }

    // ---------------------------- rate ----------------------------------

    /// Instantaneous transient solution at `(ā, Pe0)` (MODEL.md §7 "Transient
    /// sliding"): the largest admissible `ζ` with `ā̇(ζ)` from the force balance
    /// `ā̇ = (π/(2ā²) − ā²E − ā³Pe0 L)/(ā³K)`. The circle (`ā̇ = (ā⁻⁴ − 1)/(2ā)`,
    /// P29) is used iff `ā⁵Pe0 ≤ 1`.
    ///
    /// This is the right-hand side of `dā/dt̄ = ā̇(ā; Pe0)`; domain
    /// `0 < ā ≤ 10`, `0 ≤ Pe0 ≤ 100`.
    ///
    /// A cold solve: see [`Self::rate_from`] for the warm-started one (what an
    /// ODE integration uses, through [`crate::model::RateWorkspace`]).
    ///
    /// ```
    /// use poroslide::{NumericalConfig, numerical::NumericalModel};
    /// let model = NumericalModel::new(NumericalConfig::default()).unwrap();
    /// let steady = model.steady(6.0).unwrap();
    /// // above its steady size the contact lifts (ā̇ < 0), below it grows
    /// assert!(model.rate(1.02 * steady.abar, 6.0).unwrap().abar_dot < 0.0);
    /// assert!(model.rate(0.9 * steady.abar, 6.0).unwrap().abar_dot > 0.0);
    /// ```
    pub fn rate(&self, abar: f64, pe0: f64) -> Result<ContactState, SolverError> {
        self.rate_impl(abar, pe0, None)
    }

    /// [`Self::rate`] started from an explicit `hint` (a solution at a nearby
    /// `(ā, Pe0)`, e.g. the previous right-hand-side call of an ODE solver).
    /// `None` gives a cold solve. The answer is the cold one, bit for bit; only the
    /// number of evaluations depends on the hint.
    pub fn rate_from(
        &self,
        abar: f64,
        pe0: f64,
        hint: Option<&ContactState>,
    ) -> Result<ContactState, SolverError> {
        self.rate_impl(abar, pe0, hint.and_then(Warm::from_state))
    }

    pub(super) fn rate_impl(
        &self,
        abar: f64,
        pe0: f64,
        warm: Option<Warm>,
    ) -> Result<ContactState, SolverError> {
        check_pe0(pe0)?;
        derived::check_radius(abar)?;
        let w = self.config.edge.band;
        let rate_of = |d: &ShapeData| balance_rate(abar, pe0, d);
        let step = 0.5 * (2.0 * (abar * pe0 - abar.powi(-4)) * w / abar).min(0.5) + 1e-4;
        let (root, data) = self.root_state(
            (pe0, Some(abar)),
            crate::physics::circular::circle_admissible(abar, pe0),
            |d| {
                Ok(MarginParams {
                    a: abar * pe0,
                    b: abar * rate_of(d),
                    depth: w / abar,
                })
            },
            step,
            warm,
        )?;
        let abar_dot = if root.zeta >= 1.0 {
            crate::physics::circular::indentation_rate(abar)
        } else {
            rate_of(&data)
        };
        Ok(self.state_at_root((pe0, abar, abar_dot), &root, &data))
    }

    /// The normalized edge margin `M(ζ)` of the instantaneous state `(ā, Pe0)` at
    /// each of `zetas`, with `ā̇(ζ)` from the force balance (MODEL.md §7): the
    /// function whose largest non-negative point [`Self::rate`] selects. Full scans
    /// (no hints); for diagnostics, branch detection and tests.
    pub fn rate_margin_scan(
        &self,
        abar: f64,
        pe0: f64,
        zetas: &[f64],
    ) -> Result<Vec<EdgeMargin>, SolverError> {
        check_pe0(pe0)?;
        derived::check_radius(abar)?;
        let mut data = self.empty_data(Columns::All);
        let mut buf = self.margin_scratch();
        zetas
            .iter()
            .map(|&z| {
                check_zeta(z)?;
                self.shape_data(z, &mut data)?;
                let abar_dot = balance_rate(abar, pe0, &data);
                Ok(self.full_margin(&data, (abar, abar_dot, pe0), &mut buf))
            })
            .collect()
    }

    /// Margin `M(ζ)` of the edge criterion for given `(ā, ā̇, Pe0)` (for tests
    /// and diagnostics; full contour scan), with `ā̇` given rather than solved.
    pub fn edge_margin(
        &self,
        abar: f64,
        abar_dot: f64,
        pe0: f64,
        zeta: f64,
    ) -> Result<EdgeMargin, SolverError> {
        check_zeta(zeta)?;
        let mut data = self.empty_data(Columns::All);
        self.shape_data(zeta, &mut data)?;
        let mut buf = self.margin_scratch();
        Ok(self.full_margin(&data, (abar, abar_dot, pe0), &mut buf))
    }

    /// The margin of the shape in `data` at `(ā, ā̇, Pe0)` from a full-contour scan.
    fn full_margin(
        &self,
        data: &ShapeData,
        (abar, abar_dot, pe0): (f64, f64, f64),
        buf: &mut [f64],
    ) -> EdgeMargin {
        let mp = MarginParams {
            a: abar * pe0,
            b: abar * abar_dot,
            depth: self.config.edge.depth(abar),
        };
        let (margin, binding_angle) = self.margin(data, mp, None, buf);
        EdgeMargin {
            zeta: data.zeta,
            margin,
            binding_angle,
            abar_dot,
        }
    }
}

/// `ā̇` of the shape in `d` from the force balance ([`derived::rate_from_balance`]).
fn balance_rate(abar: f64, pe0: f64, d: &ShapeData) -> f64 {
    derived::rate_from_balance(abar, pe0, elastic_integral_exact(d.zeta), d.l, d.k)
}
