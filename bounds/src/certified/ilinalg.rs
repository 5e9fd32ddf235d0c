//! Positive definiteness of every symmetric matrix in an interval matrix, by interval Cholesky.
//!
//! If the Cholesky recursion run in interval arithmetic on a symmetric interval matrix [M] meets
//! only pivots whose enclosure is > 0, every symmetric M ∈ [M] is positive definite (each real
//! run of the recursion on a member stays inside the interval run, and a real Cholesky with all
//! pivots > 0 is Sylvester's criterion). A pivot that is not certainly positive fails the proof —
//! no branch is taken on an undecided comparison.

use inari::Interval;

/// Dense n×n interval matrix, row-major.
#[derive(Clone, Debug)]
pub struct IMat {
    pub n: usize,
    pub a: Vec<Interval>,
}

impl IMat {
    pub fn zeros(n: usize) -> Self {
        IMat {
            n,
            a: vec![crate::certified::scalar::point(0.0); n * n],
        }
    }
    pub fn at(&self, i: usize, j: usize) -> Interval {
        self.a[i * self.n + j]
    }
    pub fn set(&mut self, i: usize, j: usize, v: Interval) {
        self.a[i * self.n + j] = v;
    }
    /// Enclosure of an f64 matrix with entrywise radius `r(i, j)`.
    pub fn from_fn(n: usize, f: impl Fn(usize, usize) -> Interval) -> Self {
        let mut m = IMat::zeros(n);
        for i in 0..n {
            for j in 0..n {
                m.set(i, j, f(i, j));
            }
        }
        m
    }
    pub fn mul(&self, o: &IMat) -> IMat {
        IMat::from_fn(self.n, |i, j| {
            (0..self.n).fold(crate::certified::scalar::point(0.0), |s, k| {
                s + self.at(i, k) * o.at(k, j)
            })
        })
    }
    pub fn transpose(&self) -> IMat {
        IMat::from_fn(self.n, |i, j| self.at(j, i))
    }
    pub fn add(&self, o: &IMat) -> IMat {
        IMat::from_fn(self.n, |i, j| self.at(i, j) + o.at(i, j))
    }
    pub fn scale(&self, s: Interval) -> IMat {
        IMat::from_fn(self.n, |i, j| self.at(i, j) * s)
    }
    /// The symmetric part ½(M + Mᵀ) (the quadratic form is that of the symmetric part).
    pub fn sym(&self) -> IMat {
        let h = crate::certified::scalar::point(0.5);
        IMat::from_fn(self.n, |i, j| (self.at(i, j) + self.at(j, i)) * h)
    }
}

/// The certified outcome of an interval Cholesky.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdProof {
    /// Every pivot certainly > 0.
    pub proved: bool,
    /// The smallest lower end of a pivot enclosure (the certified pivots are ≥ this).
    pub min_pivot_lower: f64,
    /// Index of the first undecided pivot, if any.
    pub failed_at: Option<usize>,
}

/// Interval Cholesky of the symmetric part of `m` (the caller passes M − sI to prove λ_min ≥ s).
pub fn prove_pd(m: &IMat) -> PdProof {
    let n = m.n;
    let s = m.sym();
    let zero = crate::certified::scalar::point(0.0);
    let mut l = vec![zero; n * n];
    let mut min_pivot = f64::INFINITY;
    for j in 0..n {
        let mut d = s.at(j, j);
        for k in 0..j {
            d -= l[j * n + k].sqr();
        }
        if d.is_empty() || d.inf().is_nan() || d.inf() <= 0.0 {
            return PdProof {
                proved: false,
                min_pivot_lower: d.inf().min(min_pivot),
                failed_at: Some(j),
            };
        }
        min_pivot = min_pivot.min(d.inf());
        let ljj = d.sqrt();
        l[j * n + j] = ljj;
        for i in j + 1..n {
            let mut t = s.at(i, j);
            for k in 0..j {
                t -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = t / ljj;
        }
    }
    PdProof {
        proved: true,
        min_pivot_lower: min_pivot,
        failed_at: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certified::scalar::{ball, point};

    #[test]
    fn pd_and_indefinite_matrices_are_told_apart() {
        let pd = IMat::from_fn(3, |i, j| point(if i == j { 2.0 } else { 0.5 }));
        assert!(prove_pd(&pd).proved);
        // Negative control: one eigenvalue −0.5.
        let ind = IMat::from_fn(2, |i, j| point(if i == j { 1.0 } else { 1.5 }));
        assert!(!prove_pd(&ind).proved);
        // A singular matrix cannot be proved PD (the pivot is 0, undecided against > 0).
        let sing = IMat::from_fn(2, |_, _| ball(1.0, 1e-15));
        assert!(!prove_pd(&sing).proved);
        // An empty entry (an enclosure of nothing: a domain error upstream) proves nothing, at the
        // first pivot or at a later one.
        for k in 0..2 {
            let empty = IMat::from_fn(2, |i, j| {
                if (i, j) == (k, k) {
                    Interval::EMPTY
                } else {
                    point(if i == j { 2.0 } else { 0.5 })
                }
            });
            let proof = prove_pd(&empty);
            assert!(
                !proof.proved && proof.failed_at == Some(k),
                "{k}: {proof:?}"
            );
        }
    }

    /// A dense SPD matrix of size n with λ_min = `lam`: Qᵀ diag(lam, 1, 2, …) Q for a fixed
    /// rotation-like Q (Householder reflection of a dense vector), so every pivot is coupled.
    fn dense_spd(n: usize, lam: f64) -> nalgebra::DMatrix<f64> {
        let v = nalgebra::DVector::from_fn(n, |i, _| 1.0 + 0.37 * i as f64);
        let h = nalgebra::DMatrix::identity(n, n) - &v * v.transpose() * (2.0 / v.norm_squared());
        let d = nalgebra::DMatrix::from_fn(n, n, |i, j| {
            if i != j {
                0.0
            } else if i == 0 {
                lam
            } else {
                i as f64 + 0.5
            }
        });
        &h * d * &h
    }

    #[test]
    fn prove_pd_decides_the_sign_of_lambda_min_close_to_the_boundary_at_every_size() {
        // Sizes 1..=6 (the 2 × 2 and 4 × 4 blocks of the thesis and the 6 × 6 ones): a PD matrix
        // with λ_min = 1e-6 is proved, its shift by −2e-6 (λ_min = −1e-6) is not, and the certified
        // smallest pivot is a lower bound of the exact LDLᵀ pivots that is tight to round-off.
        for n in 1..=6 {
            for (lam, pd) in [(1e-6, true), (-1e-6, false)] {
                let a = dense_spd(n, lam);
                let m = IMat::from_fn(n, |i, j| point(a[(i, j)]));
                let proof = prove_pd(&m);
                assert_eq!(proof.proved, pd, "n = {n}, λ_min = {lam}: {proof:?}");
                assert_eq!(proof.failed_at.is_none(), pd, "n = {n}: {proof:?}");
                if pd {
                    // Exact pivots d_j = det A[..=j] / det A[..j] in f64 (well conditioned here
                    // except the one carrying λ_min).
                    let chol = a.clone().cholesky().expect("PD");
                    let min_pivot = (0..n)
                        .map(|j| chol.l_dirty()[(j, j)].powi(2))
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        proof.min_pivot_lower <= min_pivot * (1.0 + 1e-6)
                            && proof.min_pivot_lower >= min_pivot * (1.0 - 1e-6),
                        "n = {n}: certified {} vs exact {min_pivot}",
                        proof.min_pivot_lower
                    );
                }
            }
        }
    }
}
