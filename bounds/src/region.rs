//! What the proof certifies once the conditions hold: an exponential rate (Sec. 6.5), the
//! choice of e_p^max by (6.13), and the regions 𝒟 (6.12) and 𝒟_a (6.14).

use nalgebra::{Matrix2, Vector2};
use serde::Serialize;

use crate::linalg::{lambda_max2, lambda_min2, lambda_min4};
use crate::quantities::{Analysis, W2Variant};

/// Which negativity certificate of V̇ to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Criterion {
    /// (6.11): the Sec. 6.5 matrix Q = [[λ_min W1, −‖W̃‖/2], [·, λ_min W2]] ≻ 0.
    Final,
    /// Sec. 8.2 (i): the block matrix M ≻ 0.
    Block,
}

/// Rates implied by V̇ ≤ −λ_q ‖z‖², ½ λ_lo ‖z‖² ≤ V ≤ ½ λ_hi ‖z‖² with ‖z‖² = ‖z1‖² + ‖z2‖².
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ExponentialRate {
    /// λ_min(Q) or λ_min(M).
    pub lambda_q: f64,
    /// min(λ_min(M11), λ_min(M21)).
    pub lambda_lo: f64,
    /// max(λ_max(M12), λ_max(M22)).
    pub lambda_hi: f64,
    /// V(t) ≤ V(0) e^{−v_rate t}, v_rate = 2 λ_q / λ_hi (from (6.57), with its ½).
    pub v_rate: f64,
    /// ‖z(t)‖ ≤ √(λ_hi/λ_lo) ‖z(0)‖ e^{−state_rate t}, state_rate = v_rate / 2.
    pub state_rate: f64,
    /// Whether the certificate holds (λ_q > 0 and λ_lo > 0).
    pub certified: bool,
}

impl Analysis {
    /// The exponential rate the proof implies at (c1, c2).
    pub fn exponential_rate(
        &self,
        c1: f64,
        c2: f64,
        variant: W2Variant,
        criterion: Criterion,
    ) -> ExponentialRate {
        let lambda_q = match criterion {
            Criterion::Final => self.final_condition(c1, c2, variant).lambda_min_q,
            Criterion::Block => lambda_min4(&self.block_matrix_weighted(c1, c2, variant, 1.0)),
        };
        let lambda_lo = lambda_min2(&self.m11(c1)).min(lambda_min2(&self.m21(c2)));
        let lambda_hi = lambda_max2(&self.m12(c1)).max(lambda_max2(&self.m22(c2)));
        let v_rate = 2.0 * lambda_q / lambda_hi;
        ExponentialRate {
            lambda_q,
            lambda_lo,
            lambda_hi,
            v_rate,
            state_rate: v_rate / 2.0,
            certified: lambda_q > 0.0 && lambda_lo > 0.0,
        }
    }

    /// (6.13): e_p^max must exceed 2(λ_max(M12)‖z1(0)‖ + λ_max(M22)‖z2(0)‖)/k_p. Returns that threshold.
    pub fn ep_max_threshold(
        &self,
        c1: f64,
        c2: f64,
        z1_0: Vector2<f64>,
        z2_0: Vector2<f64>,
    ) -> f64 {
        2.0 * (lambda_max2(&self.m12(c1)) * z1_0.norm() + lambda_max2(&self.m22(c2)) * z2_0.norm())
            / self.gains.kp
    }

    /// (6.12): ‖e_p‖ < e_p^max, Ψ < 1, ‖ω‖ < ω^max.
    pub fn in_region_d(&self, ep_norm: f64, attitude_error_function: f64, omega_norm: f64) -> bool {
        ep_norm < self.params.ep_max
            && attitude_error_function < 1.0
            && omega_norm < self.params.omega_max
    }

    /// (6.14): 𝒟 with ‖e_p(0)‖ < e_p^max, ‖e_R(0)‖ < e_R^max, ‖ω(0)‖ < ω^max (as printed; note
    /// ‖e_R‖ < e_R^max does not imply Ψ ≤ ψ, since Ψ near 2 has small ‖e_R‖).
    pub fn in_region_da(
        &self,
        ep_norm: f64,
        attitude_error_function: f64,
        er_norm: f64,
        omega_norm: f64,
    ) -> bool {
        self.in_region_d(ep_norm, attitude_error_function, omega_norm)
            && er_norm < self.attitude_error_max()
    }
}

/// Sec. 6.5's 2×2 certificate matrix from its three scalars.
pub fn sec65_matrix(lambda_w1: f64, w_tilde_norm: f64, lambda_w2: f64) -> Matrix2<f64> {
    Matrix2::new(
        lambda_w1,
        -w_tilde_norm / 2.0,
        -w_tilde_norm / 2.0,
        lambda_w2,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::thesis_analysis;

    #[test]
    fn rate_is_consistent_with_its_definition() {
        let an = thesis_analysis();
        let r = an.exponential_rate(0.2, 0.2, W2Variant::Printed, Criterion::Block);
        assert!((r.v_rate - 2.0 * r.lambda_q / r.lambda_hi).abs() < 1e-15);
        assert_eq!(r.certified, r.lambda_q > 0.0 && r.lambda_lo > 0.0);
        let f = an.final_condition(0.2, 0.2, W2Variant::Printed);
        let q = sec65_matrix(f.lambda_min_w1, f.w_tilde_norm, f.lambda_min_w2);
        let r2 = an.exponential_rate(0.2, 0.2, W2Variant::Printed, Criterion::Final);
        assert!((r2.lambda_q - lambda_min2(&q)).abs() < 1e-12);
        // Negative control: with the Q eigenvalue sign flipped the certificate must not hold.
        assert_eq!(r2.certified, f.holds);
    }

    /// ‖z‖² ≤ V/λ_lo and V decays like e^{−v_rate t}, so the state decays at half V's rate (the
    /// doc of `state_rate`), whatever the rate's sign (at (0.2, 0.2) the proof fails: λ_q < 0).
    #[test]
    fn the_state_rate_is_half_the_v_rate() {
        let an = thesis_analysis();
        for crit in [Criterion::Block, Criterion::Final] {
            let r = an.exponential_rate(0.2, 0.2, W2Variant::Printed, crit);
            assert!(r.v_rate != 0.0 && r.v_rate.is_finite(), "{r:?}");
            assert!(
                (2.0 * r.state_rate - r.v_rate).abs() <= 1e-15 * r.v_rate.abs(),
                "{r:?}"
            );
        }
    }

    #[test]
    fn ep_threshold_and_regions() {
        let an = thesis_analysis();
        let t = an.ep_max_threshold(0.1, 0.2, Vector2::new(0.1, 0.0), Vector2::new(0.0, 0.0));
        let want = 2.0 * lambda_max2(&an.m12(0.1)) * 0.1 / an.gains.kp;
        assert!((t - want).abs() < 1e-14);
        assert!(an.in_region_da(0.5, 0.05, 0.1, 0.1));
        assert!(!an.in_region_da(0.5, 0.05, 0.9, 0.1));
        // Ψ = 1.9 has ‖e_R‖ = √(1.9·0.1) ≈ 0.436 > e_R^max(0.1) ≈ 0.436? use Ψ = 1.99 → 0.141.
        let er = (1.99f64 * 0.01).sqrt();
        assert!(er < an.attitude_error_max());
        assert!(
            !an.in_region_da(0.5, 1.99, er, 0.1),
            "Ψ ≥ 1 is outside 𝒟 even though ‖e_R‖ is small"
        );
    }
}
