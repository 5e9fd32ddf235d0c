//! Every scalar and matrix of the Lyapunov analysis, Sec. 6.3–6.4, in the order the thesis
//! introduces them. z1 = [‖e_p‖, ‖v‖], z2 = [‖e_R‖, ‖ω‖].

use model::Gains;
use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::params::AnalysisParams;
use crate::plant::PlantConstants;

/// Which of the thesis's statements of W2 and σ_{R,ω} to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum W2Variant {
    /// (6.41) as printed: λ_max(J) in entry (0,0), σ with the factor γ on its middle term.
    Printed,
    /// Prop 6.1: the statement's W2, λ_min(J) in entry (0,0), σ as printed.
    Proposition,
    /// Re-derived from (6.36)/(6.37): λ_max(J) in (0,0) as (6.32) gives, and σ without the
    /// extra γ, i.e. c2(k_ω/λ_min(J) + k_v α(mg + k_R γ)) + k_R k_v γ α(β + k_ω).
    Rederived,
}

impl W2Variant {
    /// All variants, for side-by-side reports.
    pub const ALL: [W2Variant; 3] = [
        W2Variant::Printed,
        W2Variant::Proposition,
        W2Variant::Rederived,
    ];
    /// The form the derivation supports, used for working verdicts.
    pub const WORKING: W2Variant = W2Variant::Rederived;
}

/// W2 is affine in c2: W2 = [[a c2 − b, −(s1 c2 + s0)/2], [·, k_ω − d c2]]. Every condition on
/// c2 (E.5)–(E.10) is a statement about these five numbers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct W2Coefficients {
    /// k_R/λ(J) of entry (0,0).
    pub a: f64,
    /// k_R k_v α (mg + k_R γ) of entry (0,0).
    pub b: f64,
    /// Coefficient of c2 in σ_{R,ω}.
    pub s1: f64,
    /// Constant term of σ_{R,ω}: k_R k_v γ α (β + k_ω).
    pub s0: f64,
    /// 1 + k_v γ α (β + k_ω) of entry (1,1).
    pub d: f64,
    /// k_ω of entry (1,1).
    pub kw: f64,
}

impl W2Coefficients {
    /// (E.6): det W2 = −A c2² + B c2 − C, from the affine structure (not from (E.7)–(E.9)).
    pub fn quadratic(&self) -> (f64, f64, f64) {
        let a = self.s1 * self.s1 / 4.0 + self.a * self.d;
        let b = self.a * self.kw + self.b * self.d - self.s1 * self.s0 / 2.0;
        let c = self.b * self.kw + self.s0 * self.s0 / 4.0;
        (a, b, c)
    }
}

/// One analysis problem: plant, gains (Remark 3, isotropic) and parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Analysis {
    /// Plant constants.
    pub plant: PlantConstants,
    /// Gains k_p, k_v, k_R, k_ω.
    pub gains: Gains,
    /// ψ, δ, ω^max, e_p^max.
    pub params: AnalysisParams,
}

impl Analysis {
    /// Bundles the three inputs (each validated at its own edge).
    pub fn new(plant: PlantConstants, gains: Gains, params: AnalysisParams) -> Self {
        Analysis {
            plant,
            gains,
            params,
        }
    }

    /// (6.53): e_R^max = √(ψ(2 − ψ)).
    pub fn attitude_error_max(&self) -> f64 {
        attitude_error_max(self.params.psi)
    }

    /// (6.38): α = (1 + δ/(1 − δ²)) / (m² g).
    pub fn alpha(&self) -> f64 {
        alpha(self.params.delta, self.plant.mass, self.plant.gravity)
    }

    /// (6.39): β = λ_max(J) ω^max.
    pub fn beta(&self) -> f64 {
        self.plant.j_max * self.params.omega_max
    }

    /// (6.29), Prop 6.1: W1 (the same matrix in both).
    pub fn w1(&self, c1: f64) -> Matrix2<f64> {
        let (m, kp, kv, e) = (
            self.plant.mass,
            self.gains.kp,
            self.gains.kv,
            self.attitude_error_max(),
        );
        let off = -c1 * kv / (2.0 * m) * (1.0 + e);
        Matrix2::new(c1 * kp / m * (1.0 - e), off, off, kv * (1.0 - e) - c1)
    }

    /// (6.30), Prop 6.1: W12 (Prop 6.1 writes β + k_ω for λ_max(J)ω^max + k_ω: the same matrix).
    pub fn w12(&self, c1: f64) -> Matrix2<f64> {
        let p = self.plant;
        let Gains { kp, kr, kw, .. } = self.gains;
        let spin = self.beta() + kw;
        Matrix2::new(
            c1 * (p.gravity + kr * p.gamma / p.mass),
            c1 * p.gamma / p.mass * spin,
            kp * self.params.ep_max + p.weight() + p.gamma * kr,
            p.gamma * spin,
        )
    }

    /// The affine coefficients of W2 in c2 for a variant (see [`W2Variant`]).
    pub fn w2_coefficients(&self, variant: W2Variant) -> W2Coefficients {
        let p = self.plant;
        let Gains { kv, kr, kw, .. } = self.gains;
        let (al, be, g) = (self.alpha(), self.beta(), p.gamma);
        let j00 = match variant {
            W2Variant::Proposition => p.j_min,
            W2Variant::Printed | W2Variant::Rederived => p.j_max,
        };
        let middle = match variant {
            W2Variant::Printed | W2Variant::Proposition => kv * g * al * (p.weight() + kr * g),
            W2Variant::Rederived => kv * al * (p.weight() + kr * g),
        };
        W2Coefficients {
            a: kr / j00,
            b: kr * kv * al * (p.weight() + kr * g),
            s1: kw / p.j_min + middle,
            s0: kr * kv * g * al * (be + kw),
            d: 1.0 + kv * g * al * (be + kw),
            kw,
        }
    }

    /// (6.41), Prop 6.1, (6.37): σ_{R,ω} as printed after (6.42) and in Prop 6.1, or re-derived from (6.37).
    pub fn sigma(&self, c2: f64, variant: W2Variant) -> f64 {
        let k = self.w2_coefficients(variant);
        k.s1 * c2 + k.s0
    }

    /// (6.41), Prop 6.1: W2 as printed in either, or re-derived, per `variant`.
    pub fn w2(&self, c2: f64, variant: W2Variant) -> Matrix2<f64> {
        let k = self.w2_coefficients(variant);
        let off = -(k.s1 * c2 + k.s0) / 2.0;
        Matrix2::new(k.a * c2 - k.b, off, off, k.kw - k.d * c2)
    }

    /// (6.42), Prop 6.1: W21 (the same matrix in both).
    pub fn w21(&self, c2: f64) -> Matrix2<f64> {
        let (m, kp, kv, kr) = (self.plant.mass, self.gains.kp, self.gains.kv, self.gains.kr);
        let (al, e) = (self.alpha(), self.attitude_error_max());
        let pos = kp * kv * al * (1.0 + e);
        let vel = al * m * ((kv * kv / m - kp).abs() + kv * kv / m * e);
        Matrix2::new(kr * pos, c2 * pos, kr * vel, c2 * vel)
    }

    /// (6.43), Prop 6.1: W̃ = W12 + W21.
    pub fn w_tilde(&self, c1: f64, c2: f64) -> Matrix2<f64> {
        self.w_tilde_weighted(c1, c2, 1.0)
    }

    /// W̃_κ = W12 + κ W21 for the generalisation V = V1 + κ V2, κ > 0: V̇2's bound (6.40)
    /// scales by κ, so W2 → κ W2 and W21 → κ W21 while W1, W12 are unchanged.
    pub fn w_tilde_weighted(&self, c1: f64, c2: f64, kappa: f64) -> Matrix2<f64> {
        self.w12(c1) + self.w21(c2) * kappa
    }

    /// (6.45): M11, with ½ z1ᵀ M11 z1 ≤ V1.
    pub fn m11(&self, c1: f64) -> Matrix2<f64> {
        Matrix2::new(self.gains.kp, -c1, -c1, self.plant.mass)
    }

    /// (6.46), Prop 6.1: M12, with V1 ≤ ½ z1ᵀ M12 z1.
    pub fn m12(&self, c1: f64) -> Matrix2<f64> {
        Matrix2::new(self.gains.kp, c1, c1, self.plant.mass)
    }

    /// (6.55): M21, with ½ z2ᵀ M21 z2 ≤ V2.
    pub fn m21(&self, c2: f64) -> Matrix2<f64> {
        Matrix2::new(self.gains.kr, -c2, -c2, self.plant.j_min)
    }

    /// (6.56), Prop 6.1: M22, with V2 ≤ ½ z2ᵀ M22 z2.
    pub fn m22(&self, c2: f64) -> Matrix2<f64> {
        Matrix2::new(
            2.0 * self.gains.kr / (2.0 - self.params.psi),
            c2,
            c2,
            self.plant.j_max,
        )
    }

    /// (6.36): ‖ω_d‖ ≤ (1 + δ/(1 − δ²)) [a_p‖e_p‖ + a_v‖v‖ + a_R‖e_R‖ + a_ω‖ω‖] on 𝒟, with
    /// a_p = k_p k_v (1 + e_R^max)/(m² g), a_v = (|k_v²/m − k_p| + k_v² e_R^max/m)/(mg),
    /// a_R = k_v (g + γ k_R/m)/(mg), a_ω = k_v γ (λ_max(J) ω^max + k_ω)/(m² g).
    pub fn omega_d_bound(&self) -> OmegaDBound {
        let (m, g, gamma) = (self.plant.mass, self.plant.gravity, self.plant.gamma);
        let mg = self.plant.weight();
        let Gains { kp, kv, kr, kw } = self.gains;
        let (e, d) = (self.attitude_error_max(), self.params.delta);
        // The same grouping as the printed formula, so callers that used to inline it get the same bits.
        OmegaDBound {
            heading_factor: 1.0 + d / (1.0 - d * d),
            e_p: kp * kv / (m * mg) * (1.0 + e),
            v: 1.0 / mg * ((kv * kv / m - kp).abs() + kv * kv / m * e),
            e_r: kv / mg * (g + gamma * kr / m),
            omega: kv / (m * mg) * gamma * (self.plant.j_max * self.params.omega_max + kw),
        }
    }
}

/// (6.36): the bound on ‖ω_d‖ over 𝒟 as its heading factor and four coefficients
/// (see [`Analysis::omega_d_bound`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct OmegaDBound {
    /// 1 + δ/(1 − δ²), from |r̂1ᵀ f̂_r| ≤ δ (D.8).
    pub heading_factor: f64,
    /// Coefficient of ‖e_p‖.
    pub e_p: f64,
    /// Coefficient of ‖v‖.
    pub v: f64,
    /// Coefficient of ‖e_R‖.
    pub e_r: f64,
    /// Coefficient of ‖ω‖.
    pub omega: f64,
}

impl OmegaDBound {
    /// (6.36): the right-hand side at z1 = [‖e_p‖, ‖v‖], z2 = [‖e_R‖, ‖ω‖].
    pub fn at(&self, z1: &Vector2<f64>, z2: &Vector2<f64>) -> f64 {
        self.heading_factor
            * (self.e_p * z1[0] + self.v * z1[1] + self.e_r * z2[0] + self.omega * z2[1])
    }
}

/// (6.53): e_R^max = √(ψ(2 − ψ)).
pub fn attitude_error_max(psi: f64) -> f64 {
    (psi * (2.0 - psi)).sqrt()
}

/// (6.38): α = (1 + δ/(1 − δ²)) / (m² g).
pub fn alpha(delta: f64, mass: f64, gravity: f64) -> f64 {
    (1.0 + delta / (1.0 - delta * delta)) / (mass * mass * gravity)
}

/// (E.7) as printed: A = ¼(k_ω/λ_min + k_v γ α(mg + k_R γ))² + k_R/λ_max [1 + k_v γ α(β + k_ω)].
pub fn printed_a(an: &Analysis) -> f64 {
    let (p, k, al, be) = (an.plant, an.gains, an.alpha(), an.beta());
    let s = k.kw / p.j_min + k.kv * p.gamma * al * (p.weight() + k.kr * p.gamma);
    s * s / 4.0 + k.kr / p.j_max * (1.0 + k.kv * p.gamma * al * (be + k.kw))
}

/// (E.8) as printed.
pub fn printed_b(an: &Analysis) -> f64 {
    let (p, k, al, be) = (an.plant, an.gains, an.alpha(), an.beta());
    let s = k.kw / p.j_min + k.kv * p.gamma * al * (p.weight() + k.kr * p.gamma);
    k.kr * k.kv * al * (p.weight() + k.kr * p.gamma) * (1.0 + k.kv * p.gamma * al * (be + k.kw))
        + k.kr * k.kw / p.j_max
        - 0.5 * s * (k.kr * k.kv * p.gamma * al * (be + k.kw))
}

/// (E.9) as printed: C = k_R k_v α(¼ k_R k_v γ² α (β + k_ω)² + k_ω (mg + k_R γ)).
pub fn printed_c(an: &Analysis) -> f64 {
    let (p, k, al, be) = (an.plant, an.gains, an.alpha(), an.beta());
    k.kr * k.kv
        * al
        * (0.25 * k.kr * k.kv * p.gamma * p.gamma * al * (be + k.kw).powi(2)
            + k.kw * (p.weight() + k.kr * p.gamma))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::test_support::thesis_analysis;
    use approx::assert_relative_eq;

    /// σ_{R,ω} is the cross term of W2: W2[0,1] = W2[1,0] = −σ/2 for every variant and c2.
    #[test]
    fn sigma_is_minus_twice_the_w2_off_diagonal() {
        let an = thesis_analysis();
        for v in W2Variant::ALL {
            for c2 in [0.05, 0.2, 1.3] {
                let w = an.w2(c2, v);
                assert_relative_eq!(an.sigma(c2, v), -2.0 * w[(0, 1)], max_relative = 1e-14);
                assert_eq!(w[(0, 1)], w[(1, 0)]);
            }
        }
    }

    #[test]
    fn attitude_error_max_solves_psi_two_minus_psi() {
        // Independent: e² = 1 − (1 − ψ)² since ψ(2 − ψ) = 1 − (1 − ψ)².
        for psi in [0.01, 0.3, 0.9] {
            let e = attitude_error_max(psi);
            assert_relative_eq!(e * e, 1.0 - (1.0 - psi) * (1.0 - psi), epsilon = 1e-14);
        }
    }

    #[test]
    fn alpha_at_zero_delta_is_inverse_weight_over_mass() {
        assert_relative_eq!(alpha(0.0, 3.0, 9.81), 1.0 / (3.0 * 3.0 * 9.81));
        // δ = 0.5: 1 + 0.5/0.75 = 5/3.
        assert_relative_eq!(alpha(0.5, 2.0, 10.0), (5.0 / 3.0) / 40.0, epsilon = 1e-15);
    }

    #[test]
    fn w1_w12_match_hand_expansion_of_v1_bound() {
        // The quadratic form −z1ᵀW1z1 + z1ᵀW12z2 must equal the bound printed before (6.28),
        // expanded term by term.
        let an = thesis_analysis();
        let (c1, e) = (0.2, an.attitude_error_max());
        let (m, g, gam) = (an.plant.mass, an.plant.gravity, an.plant.gamma);
        let k = an.gains;
        let spin = an.plant.j_max * an.params.omega_max + k.kw;
        let (ep, v, er, w) = (0.3, 0.7, 0.2, 1.1);
        let hand = -(k.kv * (1.0 - e) - c1) * v * v + c1 * k.kv / m * (1.0 + e) * ep * v
            - c1 * k.kp / m * (1.0 - e) * ep * ep
            + c1 * (g + gam * k.kr / m) * ep * er
            + k.kp * an.params.ep_max * v * er
            + (m * g + gam * k.kr) * v * er
            + c1 * gam / m * spin * ep * w
            + gam * spin * v * w;
        let z1 = nalgebra::Vector2::new(ep, v);
        let z2 = nalgebra::Vector2::new(er, w);
        let form = -(z1.transpose() * an.w1(c1) * z1)[0] + (z1.transpose() * an.w12(c1) * z2)[0];
        assert_relative_eq!(form, hand, epsilon = 1e-12);
    }

    /// The bound (6.37), typed in term by term from the thesis text.
    fn bound_637(an: &Analysis, c2: f64, z1: [f64; 2], z2: [f64; 2]) -> f64 {
        let (m, g, gam, jmin, jmax) = (
            an.plant.mass,
            an.plant.gravity,
            an.plant.gamma,
            an.plant.j_min,
            an.plant.j_max,
        );
        let k = an.gains;
        let f = 1.0 + an.params.delta / (1.0 - an.params.delta.powi(2));
        let spin = jmax * an.params.omega_max + k.kw;
        let e = an.attitude_error_max();
        let vel = (k.kv * k.kv / m - k.kp).abs() + k.kv * k.kv / m * e;
        let ([ep, v], [er, w]) = (z1, z2);
        -(k.kw - c2 * (1.0 + f * k.kv / (m * m * g) * gam * spin)) * w * w
            + (f * k.kr * k.kv / (m * g) * (g + k.kr * gam / m) - c2 * k.kr / jmax) * er * er
            + (c2 * (k.kw / jmin + f * k.kv / (m * g) * (g + k.kr * gam / m))
                + k.kr * f * k.kv / (m * m * g) * gam * spin)
                * er
                * w
            + f * k.kr * k.kp * k.kv / (m * m * g) * (1.0 + e) * er * ep
            + f * k.kr / (m * g) * vel * er * v
            + c2 * f * k.kp * k.kv / (m * m * g) * (1.0 + e) * w * ep
            + c2 * f / (m * g) * vel * w * v
    }

    fn form_640(an: &Analysis, c2: f64, variant: W2Variant, z1: [f64; 2], z2: [f64; 2]) -> f64 {
        let z1 = nalgebra::Vector2::from(z1);
        let z2 = nalgebra::Vector2::from(z2);
        -(z2.transpose() * an.w2(c2, variant) * z2)[0] + (z1.transpose() * an.w21(c2) * z2)[0]
    }

    /// (6.36) typed in from the thesis text: (1 + δ/(1−δ²)) [k_p k_v/(m²g) (1 + e_R^max)‖e_p‖
    /// + 1/(mg)(|k_v²/m − k_p| + k_v²/m e_R^max)‖v‖ + k_v/(mg)(g + γk_R/m)‖e_R‖
    /// + k_v/(m²g) γ (λ_max(J)ω^max + k_ω)‖ω‖]; `skip` drops the term with that index (negative control).
    fn bound_636(an: &Analysis, z1: [f64; 2], z2: [f64; 2], skip: Option<usize>) -> f64 {
        let (m, g, gam, jmax) = (
            an.plant.mass,
            an.plant.gravity,
            an.plant.gamma,
            an.plant.j_max,
        );
        let k = an.gains;
        let (d, e) = (an.params.delta, an.attitude_error_max());
        let terms = [
            k.kp * k.kv / (m * m * g) * (1.0 + e) * z1[0],
            ((k.kv * k.kv / m - k.kp).abs() + k.kv * k.kv / m * e) / (m * g) * z1[1],
            k.kv / (m * g) * (g + gam * k.kr / m) * z2[0],
            k.kv / (m * m * g) * gam * (jmax * an.params.omega_max + k.kw) * z2[1],
        ];
        let sum: f64 = (0..4).filter(|&i| Some(i) != skip).map(|i| terms[i]).sum();
        (1.0 + d / (1.0 - d * d)) * sum
    }

    #[test]
    fn omega_d_bound_is_636_term_by_term() {
        let an = thesis_analysis();
        let (z1, z2) = ([0.3, 0.7], [0.2, 1.1]);
        let b = an.omega_d_bound();
        let at = b.at(&Vector2::from(z1), &Vector2::from(z2));
        assert_relative_eq!(at, bound_636(&an, z1, z2, None), max_relative = 1e-13);
        // Negative control: dropping any one term changes the value.
        for skip in 0..4 {
            assert!(
                (at - bound_636(&an, z1, z2, Some(skip))).abs() > 1e-6 * at,
                "{skip}"
            );
        }
        // α of (6.38) is the heading factor over m²g.
        let (m, g) = (an.plant.mass, an.plant.gravity);
        assert_relative_eq!(
            b.heading_factor / (m * m * g),
            an.alpha(),
            max_relative = 1e-14
        );
    }

    #[test]
    fn rederived_w2_reproduces_637_and_printed_does_not() {
        let an = thesis_analysis();
        let (z1, z2) = ([0.3, 0.7], [0.2, 1.1]);
        let hand = bound_637(&an, 0.2, z1, z2);
        assert_relative_eq!(
            form_640(&an, 0.2, W2Variant::Rederived, z1, z2),
            hand,
            epsilon = 1e-12
        );
        // Negative control: the printed σ (extra γ) and Prop 6.1's λ_min do not give (6.37).
        for v in [W2Variant::Printed, W2Variant::Proposition] {
            assert!((form_640(&an, 0.2, v, z1, z2) - hand).abs() > 1e-6, "{v:?}");
        }
    }

    #[test]
    fn printed_e7_e9_match_affine_structure_of_printed_w2_only() {
        let an = thesis_analysis();
        let (a, b, c) = an.w2_coefficients(W2Variant::Printed).quadratic();
        assert_relative_eq!(a, printed_a(&an), max_relative = 1e-12);
        assert_relative_eq!(b, printed_b(&an), max_relative = 1e-12);
        assert_relative_eq!(c, printed_c(&an), max_relative = 1e-12);
        // det W2 from the matrix itself, at a c2 value.
        let c2 = 0.2;
        assert_relative_eq!(
            an.w2(c2, W2Variant::Printed).determinant(),
            -a * c2 * c2 + b * c2 - c,
            epsilon = 1e-12
        );
        let (a2, ..) = an.w2_coefficients(W2Variant::Rederived).quadratic();
        assert!((a2 - printed_a(&an)).abs() > 1e-9);
    }

    #[test]
    fn m_matrices_bound_v_along_hand_values() {
        let an = thesis_analysis();
        let (c1, c2) = (0.1, 0.05);
        // ½ z1ᵀ M11 z1 = ½(k_p ep² − 2 c1 ep v + m v²).
        let z = nalgebra::Vector2::new(0.4, 0.9);
        let q = |m: Matrix2<f64>| (z.transpose() * m * z)[0] / 2.0;
        let (kp, m) = (an.gains.kp, an.plant.mass);
        assert_relative_eq!(
            q(an.m11(c1)),
            0.5 * (kp * 0.16 - 2.0 * c1 * 0.36 + m * 0.81),
            epsilon = 1e-14
        );
        assert_relative_eq!(
            q(an.m12(c1)),
            0.5 * (kp * 0.16 + 2.0 * c1 * 0.36 + m * 0.81),
            epsilon = 1e-14
        );
        let (kr, jmin, jmax, psi) = (an.gains.kr, an.plant.j_min, an.plant.j_max, an.params.psi);
        assert_relative_eq!(
            q(an.m21(c2)),
            0.5 * (kr * 0.16 - 2.0 * c2 * 0.36 + jmin * 0.81),
            epsilon = 1e-14
        );
        assert_relative_eq!(
            q(an.m22(c2)),
            0.5 * (2.0 * kr / (2.0 - psi) * 0.16 + 2.0 * c2 * 0.36 + jmax * 0.81),
            epsilon = 1e-14
        );
    }

    #[test]
    fn w_tilde_is_sum_and_kappa_scales_w21() {
        let an = thesis_analysis();
        assert_relative_eq!(
            an.w_tilde(0.1, 0.2),
            an.w12(0.1) + an.w21(0.2),
            epsilon = 1e-14
        );
        assert_relative_eq!(
            an.w_tilde_weighted(0.1, 0.2, 2.0) - an.w12(0.1),
            an.w21(0.2) * 2.0,
            epsilon = 1e-12
        );
        assert_relative_eq!(an.beta(), an.plant.j_max * an.params.omega_max);
    }
}
