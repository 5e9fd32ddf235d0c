//! The constants of Ch. 6 in the thesis's symbols, and the per-campaign matrices of (6.28)–(6.57),
//! built once from a [`Setup`] (not stored in it: callers may change c1, c2 on a setup).

use bounds::W2Variant;
use bounds::linalg::{lambda_max2, lambda_min2, operator_norm2};
use nalgebra::{Matrix2, Matrix3};

use crate::setup::Setup;

/// What the claims read that does not depend on the point. Every matrix comes from `bounds`
/// ([`bounds::Analysis`]), so the fuzzer and the bounds crate share one implementation of each.
#[derive(Clone, Copy, Debug)]
pub struct Constants<'a> {
    pub(crate) s: &'a Setup,
    pub(crate) m: f64,
    pub(crate) mg: f64,
    pub(crate) kp: f64,
    pub(crate) kv: f64,
    pub(crate) kr: f64,
    pub(crate) kw: f64,
    pub(crate) jmin: f64,
    pub(crate) jmax: f64,
    pub(crate) gamma: f64,
    pub(crate) psi: f64,
    pub(crate) wmax: f64,
    /// (6.53): e_R^max.
    pub(crate) e: f64,
    /// (D.8): 1 + δ/(1 − δ²).
    pub(crate) hf: f64,
    pub(crate) c1: f64,
    pub(crate) c2: f64,
    /// J and J⁻¹ of the plant.
    pub(crate) inertia: Matrix3<f64>,
    pub(crate) inertia_inv: Matrix3<f64>,
    /// (6.36).
    pub(crate) omega_d_636: bounds::quantities::OmegaDBound,
    /// (6.29): W1(c1).
    pub(crate) w1: Matrix2<f64>,
    /// (6.30): W12(c1).
    pub(crate) w12: Matrix2<f64>,
    /// (6.41): W2(c2) as printed, and as re-derived from (6.36) (see [`W2Variant`]).
    pub(crate) w2_printed: Matrix2<f64>,
    pub(crate) w2_rederived: Matrix2<f64>,
    /// (6.42): W21(c2).
    pub(crate) w21: Matrix2<f64>,
    /// (6.43): W̃ = W12 + W21.
    pub(crate) w_tilde: Matrix2<f64>,
    /// (6.45), (6.46), (6.55), (6.56): M11, M12, M21, M22.
    pub(crate) m11: Matrix2<f64>,
    pub(crate) m12: Matrix2<f64>,
    pub(crate) m21: Matrix2<f64>,
    pub(crate) m22: Matrix2<f64>,
    /// Sec. 6.5: λ_min(W1), λ_min(W2 printed), ‖W̃‖.
    pub(crate) lmin_w1: f64,
    pub(crate) lmin_w2: f64,
    pub(crate) norm_w_tilde: f64,
    /// Sec. 6.5: λ_min(M11), λ_min(M21), λ_max(M12), λ_max(M22).
    pub(crate) lmin_m11: f64,
    pub(crate) lmin_m21: f64,
    pub(crate) lmax_m12: f64,
    pub(crate) lmax_m22: f64,
}

impl<'a> Constants<'a> {
    /// The constants of `s` at its current c1, c2.
    pub fn new(s: &'a Setup) -> Self {
        let a = &s.analysis;
        let (c1, c2) = (s.c1, s.c2);
        let w1 = a.w1(c1);
        let w2_printed = a.w2(c2, W2Variant::Printed);
        let w_tilde = a.w_tilde(c1, c2);
        let (m11, m12, m21, m22) = (a.m11(c1), a.m12(c1), a.m21(c2), a.m22(c2));
        Constants {
            s,
            m: a.plant.mass,
            mg: a.plant.weight(),
            kp: a.gains.kp,
            kv: a.gains.kv,
            kr: a.gains.kr,
            kw: a.gains.kw,
            jmin: a.plant.j_min,
            jmax: a.plant.j_max,
            gamma: a.plant.gamma,
            psi: a.params.psi,
            wmax: a.params.omega_max,
            e: a.attitude_error_max(),
            hf: s.heading_factor(),
            c1,
            c2,
            inertia: s.controller.plant.inertia,
            inertia_inv: s.controller.plant.inertia_inv,
            omega_d_636: a.omega_d_bound(),
            w1,
            w12: a.w12(c1),
            w2_printed,
            w2_rederived: a.w2(c2, W2Variant::Rederived),
            w21: a.w21(c2),
            w_tilde,
            m11,
            m12,
            m21,
            m22,
            lmin_w1: lambda_min2(&w1),
            lmin_w2: lambda_min2(&w2_printed),
            norm_w_tilde: operator_norm2(&w_tilde),
            lmin_m11: lambda_min2(&m11),
            lmin_m21: lambda_min2(&m21),
            lmax_m12: lambda_max2(&m12),
            lmax_m22: lambda_max2(&m22),
        }
    }

    /// The setup they were built from.
    pub fn setup(&self) -> &'a Setup {
        self.s
    }
}
