//! The right-hand sides of the Lyapunov bounds as functions of z1 = [‖e_p‖, ‖v‖] and
//! z2 = [‖e_R‖, ‖ω‖]: what the fuzzer compares with the exact V, V̇ along the flow.

use nalgebra::Vector2;

use crate::linalg::{lambda_max2, lambda_min2, operator_norm2};
use crate::quantities::{Analysis, W2Variant};

fn form(a: &Vector2<f64>, m: &nalgebra::Matrix2<f64>, b: &Vector2<f64>) -> f64 {
    (a.transpose() * m * b)[0]
}

impl Analysis {
    /// (6.28): V̇1 ≤ −z1ᵀ W1 z1 + z1ᵀ W12 z2.
    pub fn v1_dot_bound(&self, z1: Vector2<f64>, z2: Vector2<f64>, c1: f64) -> f64 {
        -form(&z1, &self.w1(c1), &z1) + form(&z1, &self.w12(c1), &z2)
    }

    /// (6.40): V̇2 ≤ −z2ᵀ W2 z2 + z1ᵀ W21 z2.
    pub fn v2_dot_bound(
        &self,
        z1: Vector2<f64>,
        z2: Vector2<f64>,
        c2: f64,
        variant: W2Variant,
    ) -> f64 {
        -form(&z2, &self.w2(c2, variant), &z2) + form(&z1, &self.w21(c2), &z2)
    }

    /// (6.43): V̇ ≤ −z1ᵀ W1 z1 + z1ᵀ W̃ z2 − z2ᵀ W2 z2.
    pub fn v_dot_bound(
        &self,
        z1: Vector2<f64>,
        z2: Vector2<f64>,
        c1: f64,
        c2: f64,
        variant: W2Variant,
    ) -> f64 {
        -form(&z1, &self.w1(c1), &z1) + form(&z1, &self.w_tilde(c1, c2), &z2)
            - form(&z2, &self.w2(c2, variant), &z2)
    }

    /// Sec. 6.5: V̇ ≤ −λ_min(W1)‖z1‖² + ‖W̃‖ ‖z1‖ ‖z2‖ − λ_min(W2)‖z2‖².
    pub fn final_v_dot_bound(
        &self,
        z1: Vector2<f64>,
        z2: Vector2<f64>,
        c1: f64,
        c2: f64,
        variant: W2Variant,
    ) -> f64 {
        let (n1, n2) = (z1.norm(), z2.norm());
        -lambda_min2(&self.w1(c1)) * n1 * n1 + operator_norm2(&self.w_tilde(c1, c2)) * n1 * n2
            - lambda_min2(&self.w2(c2, variant)) * n2 * n2
    }

    /// (6.57): ½ z1ᵀM11z1 + ½ z2ᵀM21z2 ≤ V ≤ ½ z1ᵀM12z1 + ½ z2ᵀM22z2, as (lower, upper).
    pub fn lyapunov_bounds(
        &self,
        z1: Vector2<f64>,
        z2: Vector2<f64>,
        c1: f64,
        c2: f64,
    ) -> (f64, f64) {
        (
            0.5 * (form(&z1, &self.m11(c1), &z1) + form(&z2, &self.m21(c2), &z2)),
            0.5 * (form(&z1, &self.m12(c1), &z1) + form(&z2, &self.m22(c2), &z2)),
        )
    }

    /// Sec. 6.5 as printed: λ_min(M11)‖z1‖² + λ_min(M21)‖z2‖² ≤ V ≤ λ_max(M12)‖z1‖² + λ_max(M22)‖z2‖².
    /// The printed lower bound drops the ½ of (6.57) (the fuzzer shows it is violated).
    pub fn sec65_lyapunov_bounds(
        &self,
        z1: Vector2<f64>,
        z2: Vector2<f64>,
        c1: f64,
        c2: f64,
    ) -> (f64, f64) {
        let (s1, s2) = (z1.norm_squared(), z2.norm_squared());
        (
            lambda_min2(&self.m11(c1)) * s1 + lambda_min2(&self.m21(c2)) * s2,
            lambda_max2(&self.m12(c1)) * s1 + lambda_max2(&self.m22(c2)) * s2,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::thesis_analysis;
    use nalgebra::Vector3;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn sec65_lyapunov_bounds_are_the_printed_quadratic_bounds() {
        // λ_min(M11)‖z1‖² + λ_min(M21)‖z2‖² and λ_max(M12)‖z1‖² + λ_max(M22)‖z2‖²: each term
        // homogeneous of degree 2 in its own z, checked against nalgebra's eigenvalues.
        let an = thesis_analysis();
        let (c1, c2) = (0.7, 0.05);
        let eig = |m: nalgebra::Matrix2<f64>| m.symmetric_eigenvalues();
        for (z1, z2) in [
            (Vector2::new(0.3, -1.2), Vector2::new(0.0, 0.0)),
            (Vector2::new(0.0, 0.0), Vector2::new(0.4, 2.0)),
            (Vector2::new(2.0, 0.5), Vector2::new(-0.1, 0.7)),
        ] {
            let (lo, hi) = an.sec65_lyapunov_bounds(z1, z2, c1, c2);
            let (s1, s2) = (z1.norm_squared(), z2.norm_squared());
            let want_lo = eig(an.m11(c1)).min() * s1 + eig(an.m21(c2)).min() * s2;
            let want_hi = eig(an.m12(c1)).max() * s1 + eig(an.m22(c2)).max() * s2;
            assert!(
                (lo - want_lo).abs() <= 1e-12 * (1.0 + want_lo.abs()),
                "{lo} vs {want_lo}"
            );
            assert!(
                (hi - want_hi).abs() <= 1e-12 * (1.0 + want_hi.abs()),
                "{hi} vs {want_hi}"
            );
        }
    }

    fn z(rng: &mut ChaCha8Rng) -> Vector2<f64> {
        Vector2::new(rng.random_range(0.0..2.0), rng.random_range(0.0..2.0))
    }

    #[test]
    fn bounds_chain_in_the_order_the_proof_uses() {
        let an = thesis_analysis();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (c1, c2) = (0.2, 0.2);
        for _ in 0..200 {
            let (z1, z2) = (z(&mut rng), z(&mut rng));
            for v in W2Variant::ALL {
                let sum = an.v1_dot_bound(z1, z2, c1) + an.v2_dot_bound(z1, z2, c2, v);
                assert!((sum - an.v_dot_bound(z1, z2, c1, c2, v)).abs() < 1e-9);
                assert!(
                    an.v_dot_bound(z1, z2, c1, c2, v)
                        <= an.final_v_dot_bound(z1, z2, c1, c2, v) + 1e-9
                );
            }
            let (lo, hi) = an.lyapunov_bounds(z1, z2, c1, c2);
            let (_, hi65) = an.sec65_lyapunov_bounds(z1, z2, c1, c2);
            assert!(lo <= hi + 1e-12 && hi <= hi65 + 1e-12);
        }
    }

    /// Sec. 6.5's bound is −λ_min(W1)‖z1‖² + ‖W̃‖‖z1‖‖z2‖ − λ_min(W2)‖z2‖², recomputed with nalgebra's
    /// symmetric eigenvalues and singular values, at norms away from 1 (where ‖z‖² and ‖z‖ differ).
    #[test]
    fn final_v_dot_bound_is_the_sec_6_5_quadratic_in_the_norms() {
        let an = thesis_analysis();
        let mut rng = ChaCha8Rng::seed_from_u64(65);
        let (c1, c2) = (0.2, 0.2);
        for _ in 0..50 {
            let (z1, z2) = (z(&mut rng) * 3.0, z(&mut rng) * 3.0);
            for v in W2Variant::ALL {
                let l1 = an.w1(c1).symmetric_eigenvalues().min();
                let l2 = an.w2(c2, v).symmetric_eigenvalues().min();
                let n = an.w_tilde(c1, c2).singular_values().max();
                let (a, b) = (z1.norm(), z2.norm());
                let expect = -l1 * a * a + n * a * b - l2 * b * b;
                let got = an.final_v_dot_bound(z1, z2, c1, c2, v);
                let scale = l1.abs() * a * a + n * a * b + l2.abs() * b * b;
                assert!(
                    (got - expect).abs() <= 1e-9 * scale.max(1e-12),
                    "{got} vs {expect}"
                );
            }
        }
    }

    #[test]
    fn v1_bounds_hold_on_vectors_and_printed_sec65_lower_bound_fails() {
        // Independent: V1 of (6.16) on actual vectors, e_p antiparallel to v along the minimal
        // eigenvector of M11 (the worst case for the lower bound).
        let an = thesis_analysis();
        let c1 = 0.3;
        let m11 = an.m11(c1);
        let eig = nalgebra::SymmetricEigen::new(m11);
        let k = eig.eigenvalues.imin();
        let u = eig.eigenvectors.column(k).abs();
        let ep = Vector3::new(u[0], 0.0, 0.0);
        let v = Vector3::new(-u[1], 0.0, 0.0);
        let v1 = 0.5 * an.plant.mass * v.norm_squared()
            + 0.5 * an.gains.kp * ep.norm_squared()
            + c1 * ep.dot(&v);
        let z1 = Vector2::new(ep.norm(), v.norm());
        let zero = Vector2::zeros();
        let (lo, hi) = an.lyapunov_bounds(z1, zero, c1, 0.0);
        assert!(lo <= v1 + 1e-12 && v1 <= hi);
        let (lo65, _) = an.sec65_lyapunov_bounds(z1, zero, c1, 0.0);
        assert!(
            lo65 > v1 * 1.5,
            "the printed Sec. 6.5 lower bound must exceed V here: {lo65} vs {v1}"
        );
    }
}
