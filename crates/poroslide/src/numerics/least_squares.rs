//! The least-squares step of a Gauss–Newton iteration, factored once for every step
//! that reuses its Jacobian.

use nalgebra::{DMatrix, DVector};

/// The Gauss–Newton step's least-squares solve with a (chord) Jacobian, factored once
/// for all the steps that reuse it: Householder QR, or the SVD (singular values below
/// 1e-13 dropped) where `R`'s diagonal spans more than 1e10 (a nearly rank-deficient
/// Jacobian). The QR is a few times cheaper than the SVD at this size (≈ 49 × 17).
pub(crate) enum LsStep {
    Qr(
        nalgebra::linalg::QR<f64, nalgebra::Dyn, nalgebra::Dyn>,
        DMatrix<f64>,
    ),
    Svd(nalgebra::linalg::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>),
}

impl LsStep {
    pub(crate) fn new(j: &DMatrix<f64>) -> Self {
        let qr = j.clone().qr();
        let r = qr.r();
        let d = r.diagonal().abs();
        let (lo, hi) = (d.min(), d.max());
        if hi > 0.0 && lo > 1e-10 * hi && j.nrows() >= j.ncols() {
            LsStep::Qr(qr, r)
        } else {
            LsStep::Svd(j.clone().svd(true, true))
        }
    }

    pub(crate) fn solve(&self, rhs: &DVector<f64>) -> Option<DVector<f64>> {
        match self {
            LsStep::Qr(qr, r) => {
                let mut b = rhs.clone();
                qr.q_tr_mul(&mut b);
                r.solve_upper_triangular(&b.rows(0, r.ncols()).into_owned())
            }
            LsStep::Svd(svd) => svd.solve(rhs, 1e-13).ok(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight line through exact data, and the minimum-norm step of a rank-deficient
    /// system (two equal columns: the SVD splits the step between them).
    #[test]
    fn steps_of_textbook_systems() {
        let xs = [0.0, 1.0, 2.0, 3.0, 4.0];
        let j = DMatrix::from_fn(5, 2, |i, k| if k == 0 { 1.0 } else { xs[i] });
        let rhs = DVector::from_iterator(5, xs.iter().map(|x| 2.0 - 0.5 * x));
        let s = LsStep::new(&j).solve(&rhs).unwrap();
        assert!(
            (s[0] - 2.0).abs() < 1e-12 && (s[1] + 0.5).abs() < 1e-12,
            "{s}"
        );
        let twin = DMatrix::from_fn(5, 2, |i, _| xs[i] + 1.0);
        let rhs = DVector::from_iterator(5, xs.iter().map(|x| 2.0 * (x + 1.0)));
        let s = LsStep::new(&twin).solve(&rhs).unwrap();
        assert!(
            (s[0] - 1.0).abs() < 1e-9 && (s[1] - 1.0).abs() < 1e-9,
            "{s}"
        );
    }
}
