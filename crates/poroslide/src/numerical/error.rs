//! Errors of the numerical model.

/// Errors of the numerical model. Every variant carries the offending numbers (an
/// `Option` where a number is not defined, never NaN).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SolverError {
    /// A configuration option is out of range.
    #[error("invalid config option `{option}` = {value}: expected {expected}")]
    InvalidConfig {
        /// Option name.
        option: &'static str,
        /// Offending value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// An edge scope other than `contour` or `axis`.
    #[error("unknown edge scope \"{given}\": expected \"contour\" or \"axis\"")]
    UnknownEdgeScope {
        /// What was given.
        given: String,
    },
    /// `Pe0` or `ā` outside the domain of the shape solvers (`0 ≤ Pe0 ≤ 100`,
    /// `0 < ā ≤ 10`).
    #[error(transparent)]
    Domain(#[from] crate::physics::derived::DomainError),
    /// Shape parameter `ζ` not in `(0, 1]`.
    #[error("invalid shape parameter ζ = {zeta}: expected 0 < ζ ≤ 1")]
    InvalidZeta {
        /// Offending ζ.
        zeta: f64,
    },
    /// No `ζ ∈ [ζ_min, 1]` satisfies the edge criterion.
    #[error("no admissible contact shape for Pe0 = {pe0}, {} down to ζ_min = {zeta_min}", radius_text(*abar))]
    NoAdmissibleShape {
        /// Péclet number.
        pe0: f64,
        /// Reduced radius; `None` in steady state, where it is an unknown.
        abar: Option<f64>,
        /// Smallest ζ that was tried.
        zeta_min: f64,
    },
    /// The collocation least-squares problem is rank deficient or non-finite.
    #[error("least-squares series solve failed for ζ = {zeta}")]
    LeastSquaresFailed {
        /// ζ of the failing shape.
        zeta: f64,
    },
    /// A scalar root solve did not converge.
    #[error("root solve for {what} did not converge (Pe0 = {pe0}, {})", radius_text(*abar))]
    RootNotConverged {
        /// Péclet number.
        pe0: f64,
        /// Reduced radius; `None` when it is the unknown.
        abar: Option<f64>,
        /// Which root.
        what: &'static str,
    },
}

/// `ā = …` for error messages, or the steady state where the radius is the unknown.
fn radius_text(abar: Option<f64>) -> String {
    match abar {
        Some(abar) => format!("ā = {abar}"),
        None => "steady state (ā unknown)".to_string(),
    }
}

impl From<crate::series::SeriesError> for SolverError {
    fn from(e: crate::series::SeriesError) -> Self {
        match e {
            crate::series::SeriesError::LeastSquaresFailed { zeta } => {
                SolverError::LeastSquaresFailed { zeta }
            }
        }
    }
}

impl From<crate::physics::edge::UnknownEdgeScope> for SolverError {
    fn from(e: crate::physics::edge::UnknownEdgeScope) -> Self {
        SolverError::UnknownEdgeScope { given: e.given }
    }
}

impl From<crate::physics::edge::InvalidEdgeBand> for SolverError {
    fn from(e: crate::physics::edge::InvalidEdgeBand) -> Self {
        SolverError::InvalidConfig {
            option: crate::physics::edge::InvalidEdgeBand::OPTION,
            value: e.band,
            expected: crate::physics::edge::InvalidEdgeBand::EXPECTED,
        }
    }
}
