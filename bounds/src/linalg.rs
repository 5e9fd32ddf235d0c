//! The three spectral quantities the proof uses, on small stack matrices.

use nalgebra::{Matrix2, Matrix4, SymmetricEigen};

// The 2×2 quantities are closed forms: the fuzzer evaluates them millions of times per second, where an
// iterative eigen-solver or SVD per call would dominate the cost. Tests compare them with nalgebra.

/// Smallest eigenvalue of a symmetric 2×2 matrix (the mean minus the half-gap; when both roots have
/// the sign of the mean, det/λ_max instead, which does not cancel).
pub fn lambda_min2(m: &Matrix2<f64>) -> f64 {
    let (mean, gap) = mean_and_half_gap(m);
    let hi = mean + gap;
    let lo = mean - gap;
    if mean > 0.0 && lo > 0.0 {
        m.determinant() / hi
    } else {
        lo
    }
}

/// Largest eigenvalue of a symmetric 2×2 matrix.
pub fn lambda_max2(m: &Matrix2<f64>) -> f64 {
    let (mean, gap) = mean_and_half_gap(m);
    let hi = mean + gap;
    let lo = mean - gap;
    if mean < 0.0 && hi < 0.0 {
        m.determinant() / lo
    } else {
        hi
    }
}

/// ((a + d)/2, √(((a − d)/2)² + b²)) of [[a, b], [b, d]] (the symmetric part is used).
fn mean_and_half_gap(m: &Matrix2<f64>) -> (f64, f64) {
    let (a, d) = (m[(0, 0)], m[(1, 1)]);
    let b = 0.5 * (m[(0, 1)] + m[(1, 0)]);
    (0.5 * (a + d), (0.5 * (a - d)).hypot(b))
}

/// Smallest eigenvalue of a symmetric 4×4 matrix (the block matrix of Sec. 8.2 (i)).
pub fn lambda_min4(m: &Matrix4<f64>) -> f64 {
    SymmetricEigen::new(*m).eigenvalues.min()
}

/// (6.11): the spectral (operator 2-) norm ‖·‖; σ_max of [[a, b], [c, d]] is
/// (√((a + d)² + (b − c)²) + √((a − d)² + (b + c)²))/2 (no cancellation: a sum of two norms).
pub fn operator_norm2(m: &Matrix2<f64>) -> f64 {
    let (a, b, c, d) = (m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
    0.5 * ((a + d).hypot(b - c) + (a - d).hypot(b + c))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn closed_forms_match_nalgebra_on_random_and_hard_matrices() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut cases: Vec<Matrix2<f64>> = (0..5000)
            .map(|_| {
                let scale = 10f64.powf(rng.random_range(-6.0..6.0));
                Matrix2::from_fn(|_, _| rng.random_range(-1.0..1.0) * scale)
            })
            .collect();
        cases.push(Matrix2::new(1e8, 1.0, 1.0, 1e-8));
        cases.push(Matrix2::new(1.0, 0.0, 0.0, 1.0));
        cases.push(Matrix2::zeros());
        for m in cases {
            let sym = (m + m.transpose()) * 0.5;
            let e = SymmetricEigen::new(sym).eigenvalues;
            let scale = sym.norm().max(1e-300);
            assert!(
                (lambda_min2(&sym) - e.min()).abs() <= 1e-13 * scale,
                "{sym}"
            );
            assert!(
                (lambda_max2(&sym) - e.max()).abs() <= 1e-13 * scale,
                "{sym}"
            );
            let s = m.svd(false, false).singular_values.max();
            assert!(
                (operator_norm2(&m) - s).abs() <= 1e-13 * s.max(1e-300),
                "{m}"
            );
        }
    }

    #[test]
    fn eigenvalues_match_closed_form_of_2x2() {
        let m: Matrix2<f64> = Matrix2::new(3.0, -1.5, -1.5, 0.5);
        let (tr, det) = (m.trace(), m.determinant());
        let disc = (tr * tr / 4.0 - det).sqrt();
        assert_relative_eq!(lambda_min2(&m), tr / 2.0 - disc, epsilon = 1e-12);
        assert_relative_eq!(lambda_max2(&m), tr / 2.0 + disc, epsilon = 1e-12);
        let mut big = Matrix4::identity() * 10.0;
        big.fixed_view_mut::<2, 2>(1, 1).copy_from(&m);
        assert_relative_eq!(lambda_min4(&big), tr / 2.0 - disc, epsilon = 1e-12);
    }

    /// The closed forms keep their relative accuracy where the mean minus the half-gap cancels: on
    /// [[1, 1], [1, 1 + 2⁻³³]] (det = 2⁻³³ exactly, λ_min ≈ 5.8e-11) λ_min = det/λ_max to 1e-12,
    /// where mean − gap would lose six digits; likewise λ_max of the negated matrix.
    #[test]
    fn near_singular_eigenvalues_keep_their_relative_accuracy() {
        let d = 1.0 + 2f64.powi(-33);
        let m = Matrix2::new(1.0, 1.0, 1.0, d);
        let want = (d - 1.0) / lambda_max2(&m);
        let got = lambda_min2(&m);
        assert!(((got - want) / want).abs() < 1e-12, "{got} vs {want}");
        let got = lambda_max2(&(-m));
        assert!(((got + want) / want).abs() < 1e-12, "{got} vs {}", -want);
    }

    #[test]
    fn operator_norm_is_sqrt_of_largest_eigenvalue_of_gram() {
        let m = Matrix2::new(1.0, 2.0, -3.0, 0.25);
        let gram = m.transpose() * m;
        assert_relative_eq!(
            operator_norm2(&m),
            lambda_max2(&gram).sqrt(),
            epsilon = 1e-12
        );
    }
}
