//! The pore pressure and contact stress fields of a state of the SI's family (SI
//! Fig. 1, field maps).

use super::*;
use crate::model::field::ContactField;

impl NumericalModel {
    /// The fields of the contact of rear ratio `zeta ∈ (0, 1]` at `(ā, ā̇, Pe0)`
    /// (MODEL.md §4, §7), from the series solved directly at that ζ (the
    /// coefficients of [`Self::shape`], without its integrals); a given state, not
    /// necessarily one the force balance and the edge criterion select.
    pub fn field_of(
        &self,
        abar: f64,
        abar_dot: f64,
        pe0: f64,
        zeta: f64,
    ) -> Result<ContactField, SolverError> {
        check_zeta(zeta)?;
        let (alpha, beta, _, _) = self.solver().coefficients(zeta)?;
        Ok(ContactField::ellipse(
            (pe0, abar, abar_dot, zeta),
            alpha,
            beta,
        ))
    }
}
