//! Rank decisions with a stated, scale-aware tolerance, reported with the gap that decided them.
//!
//! Every dimension in Ch. 3–4 (rank F1, rank F2, rank F, dim 𝔉_A, dim 𝔉_B) is a numerical rank. A rank
//! decision counts the singular values above `RANK_RTOL × reference`, where the reference is the largest
//! singular value of the matrix the subspace lives in (σ_max(F1) for the force spaces, so that F1 B2 ≈ 0
//! is judged against the size of F1, not against its own noise). The two singular values either side of
//! the cut are reported, so a platform whose answer hangs on a near-zero singular value is flagged.

use nalgebra::DMatrix;

use crate::allocation::{RANK_RTOL, singular_values};

/// A "nonzero" singular value below this fraction of the reference makes the decision near-degenerate.
pub const NEAR_DEGENERATE_RTOL: f64 = 1e-6;

/// A "zero" singular value above this fraction of the reference is not a clean floating-point zero
/// (those sit near 1e-16); such a decision is also flagged near-degenerate.
pub const DIRTY_ZERO_RTOL: f64 = 1e-12;

/// The numerical rank of one matrix and the evidence for it.
#[derive(Clone, Debug, PartialEq)]
pub struct RankDecision {
    /// The decided rank.
    pub rank: usize,
    /// All singular values, decreasing.
    pub singular_values: Vec<f64>,
    /// The scale the tolerance is relative to (σ_max of this matrix or of its parent).
    pub reference: f64,
    /// The absolute threshold `RANK_RTOL × reference`: singular values above it count.
    pub tolerance: f64,
    /// Smallest counted singular value over the reference (None if the rank is 0).
    pub smallest_kept: Option<f64>,
    /// Largest discarded singular value over the reference (None if nothing was discarded).
    pub largest_dropped: Option<f64>,
    /// True when the decision is fragile: a kept σ below [`NEAR_DEGENERATE_RTOL`] or a dropped σ above
    /// [`DIRTY_ZERO_RTOL`] (both relative to the reference).
    pub near_degenerate: bool,
}

impl RankDecision {
    /// Decides the rank of `m` relative to its own σ_max.
    pub fn of(m: &DMatrix<f64>) -> Self {
        let s = singular_values(m);
        let reference = s.first().copied().unwrap_or(0.0);
        Self::from_singular_values(s, reference)
    }

    /// Decides the rank of `m` relative to an outside scale (for example σ_max(F1) for F1 B2).
    pub fn relative_to(m: &DMatrix<f64>, reference: f64) -> Self {
        Self::from_singular_values(singular_values(m), reference)
    }

    fn from_singular_values(singular_values: Vec<f64>, reference: f64) -> Self {
        let tolerance = RANK_RTOL * reference;
        let rank = if reference > 0.0 {
            singular_values.iter().filter(|&&x| x > tolerance).count()
        } else {
            0
        };
        let rel = |x: f64| if reference > 0.0 { x / reference } else { 0.0 };
        let smallest_kept = rank.checked_sub(1).map(|i| rel(singular_values[i]));
        let largest_dropped = singular_values.get(rank).map(|&x| rel(x));
        let near_degenerate = smallest_kept.is_some_and(|x| x < NEAR_DEGENERATE_RTOL)
            || largest_dropped.is_some_and(|x| x > DIRTY_ZERO_RTOL);
        RankDecision {
            rank,
            singular_values,
            reference,
            tolerance,
            smallest_kept,
            largest_dropped,
            near_degenerate,
        }
    }

    /// The ratio σ_r / σ_{r+1} of the singular values either side of the cut (∞ if nothing was
    /// dropped or the dropped one is exactly zero; None if the rank is 0).
    pub fn gap(&self) -> Option<f64> {
        let kept = self.smallest_kept?;
        Some(match self.largest_dropped {
            Some(d) if d > 0.0 => kept / d,
            _ => f64::INFINITY,
        })
    }
}

/// An orthonormal basis (columns) of Im(M) ⊂ ℝᵐ, using the left singular vectors whose singular values
/// exceed `RANK_RTOL × reference`.
pub fn column_space_basis(m: &DMatrix<f64>, reference: f64) -> DMatrix<f64> {
    let rows = m.nrows();
    if m.ncols() == 0 || reference <= 0.0 {
        return DMatrix::zeros(rows, 0);
    }
    let tol = RANK_RTOL * reference;
    let r = crate::allocation::singular_values(m)
        .iter()
        .filter(|&&s| s > tol)
        .count();
    // The SVD decides the rank; the basis comes from the symmetric eigensolver (see `range_basis`).
    crate::allocation::range_basis(m, r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rank_and_gap_of_a_diagonal_matrix() {
        let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![2.0, 1.0, 0.0]));
        let d = RankDecision::of(&m);
        assert_eq!(d.rank, 2);
        assert_eq!(d.smallest_kept, Some(0.5));
        assert_eq!(d.largest_dropped, Some(0.0));
        assert_eq!(d.gap(), Some(f64::INFINITY));
        assert!(!d.near_degenerate);
    }

    #[test]
    fn tiny_but_counted_singular_value_is_flagged() {
        // Negative control for the flag: 1e-8 is above the rank tolerance (1e-9) but below 1e-6.
        let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 1e-8]));
        let d = RankDecision::of(&m);
        assert_eq!(d.rank, 2);
        assert!(d.near_degenerate);
        let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 1e-10]));
        let d = RankDecision::of(&m);
        assert_eq!(d.rank, 1);
        assert!(d.near_degenerate, "a dropped 1e-10 is not a clean zero");
    }

    /// The rule is strict: a singular value exactly at `RANK_RTOL × reference` is dropped (only values
    /// above the tolerance count), one just above it is kept.
    #[test]
    fn a_singular_value_at_the_tolerance_is_dropped() {
        let at = RankDecision::from_singular_values(vec![1.0, RANK_RTOL], 1.0);
        assert_eq!(at.rank, 1);
        let above = RankDecision::from_singular_values(vec![1.0, RANK_RTOL * (1.0 + 1e-12)], 1.0);
        assert_eq!(above.rank, 2);
    }

    #[test]
    fn relative_reference_decides_small_products() {
        let m = DMatrix::from_row_slice(1, 1, &[1e-12]);
        assert_eq!(RankDecision::of(&m).rank, 1, "alone, any nonzero counts");
        assert_eq!(
            RankDecision::relative_to(&m, 1.0).rank,
            0,
            "against its parent it is zero"
        );
    }

    #[test]
    fn column_space_basis_is_orthonormal_and_spans() {
        let m = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        let q = column_space_basis(&m, 1.0);
        assert_eq!(q.ncols(), 1);
        assert!((q[(0, 0)].abs() - 1.0).abs() < 1e-14);
    }
}
