//! What the free-line solver keeps of a solution beside the contact state it returns
//! (MODEL.md §10): the series, the offset, the iterations and the data a warm start
//! reuses. A file of its own, importing nothing of the model interface, so that the
//! interface's state can hold it.

use std::sync::Arc;

use nalgebra::DMatrix;

use super::kernels::{LineShape, LsFactor};

/// What the free-line solver adds to the [`ContactState`](crate::model::ContactState) it returns (MODEL.md §10),
/// held in [`ContactState::free`](crate::model::ContactState::free): the series of the line, the offset the
/// discretization needed, the iterations, and the data a warm start from the state
/// reuses. Equality ignores the warm-start data (the answer does not depend on it).
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSolution {
    /// Series coefficients `α_n` of `g_adv` (`n = 0..=N`; zero for a circle).
    pub alpha: Vec<f64>,
    /// Series coefficients `β_n` of `g_ind` (`n = 0..=N`; zero for a circle).
    pub beta: Vec<f64>,
    /// The uniform offset `c ≥ 0` of the margins at the fit points that makes the line
    /// admissible between them (0 for a circle): the slack the discretization needs,
    /// defined as the offset at which the dense minimum of the least-squares line is
    /// 1e-5 (0 where the offset-free line already has that margin), so that it does
    /// not depend on the path (warm start or cold) that reached the state.
    pub offset: f64,
    /// Newton iterations used (0 for an exact circle).
    pub iterations: usize,
    /// What a warm start from the state reuses.
    pub(crate) warm: WarmStart,
}

impl FreeSolution {
    /// The solution of an exact circle: `N + 1` zero coefficients of each series.
    pub(super) fn circle(harmonics: usize) -> Self {
        FreeSolution {
            alpha: vec![0.0; harmonics + 1],
            beta: vec![0.0; harmonics + 1],
            offset: 0.0,
            iterations: 0,
            warm: WarmStart::default(),
        }
    }

    /// The number of the dense check's angle whose margin fixed the offset (the
    /// offset was solved for with that angle's margin at its goal, 1e-5), `None`
    /// where no offset was needed, on the circle, and where the fallback secant on
    /// the offset answered. Angles are numbered along the dense check of
    /// [`FreeModel::dense_margin`](super::FreeModel::dense_margin), from θ = 0.
    pub fn pinned_angle(&self) -> Option<usize> {
        self.warm.pin
    }
}

/// The solver's data a warm start from a state starts with; the answer does not
/// depend on it (convergence is confirmed on a Jacobian computed at the final line),
/// so states compare equal whatever they hold here.
#[derive(Debug, Clone, Default)]
pub(crate) struct WarmStart {
    /// The solver's last Jacobian at this line: a warm start starts its iteration
    /// with it.
    pub(crate) jacobian: Option<Arc<DMatrix<f64>>>,
    /// The dense check's angle number whose margin pinned the offset (a warm start
    /// pins the same one first).
    pub(crate) pin: Option<usize>,
    /// The state's line evaluated (series, integrals and their factorization), which a
    /// warm start would otherwise recompute bit for bit: its first iterate is this
    /// line at the new problem, and only the force balance changes.
    pub(crate) line_evaluation: Option<LineEvaluation>,
}

impl PartialEq for WarmStart {
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}

/// A line's evaluation kept in a state's [`WarmStart`]: data of the line alone (the
/// same bits as evaluating it again).
#[derive(Debug, Clone)]
pub(crate) struct LineEvaluation(pub(super) Arc<(LineShape, Arc<LsFactor>)>);
