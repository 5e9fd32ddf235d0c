//! One evaluated state: the exact flow plus every norm the bounds of Ch. 6 and App. D are
//! written in, computed once and read by every claim.

use nalgebra::{Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::flow::{Flow, flow};
use crate::sampler::ErrorState;
use crate::setup::Setup;

/// Spectral norm of a 3 × 3 matrix.
pub fn norm2(m: &Matrix3<f64>) -> f64 {
    // ‖M‖₂ = sqrt(λ_max(MᵀM)) by the closed-form eigenvalues of a symmetric 3 × 3 matrix (Smith 1961):
    // an SVD per evaluation would dominate the fuzzer's cost. The largest root is well conditioned in
    // this form (acos near ±1 perturbs it only linearly); a test compares it with nalgebra's SVD.
    let a = m.transpose() * m;
    let p1 = a[(0, 1)] * a[(0, 1)] + a[(0, 2)] * a[(0, 2)] + a[(1, 2)] * a[(1, 2)];
    let q = a.trace() / 3.0;
    let (d0, d1, d2) = (a[(0, 0)] - q, a[(1, 1)] - q, a[(2, 2)] - q);
    let p2 = d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1;
    if p2 <= 1e-30 * q * q {
        return q.max(0.0).sqrt();
    }
    let p = (p2 / 6.0).sqrt();
    let b = (a - Matrix3::identity() * q) / p;
    let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let lambda0 = q + 2.0 * p * phi.cos();
    // The trigonometric root carries an O(√ε) error when the top eigenvalue is double (r ≈ −1).
    // Refine by the Rayleigh quotient of an eigenvector estimate — the largest cross product of two
    // rows of A − λ0 I, which lies in the top eigenspace even then — whose error is O(ε).
    let shifted = a - Matrix3::identity() * lambda0;
    let (r0, r1, r2) = (
        shifted.row(0).transpose(),
        shifted.row(1).transpose(),
        shifted.row(2).transpose(),
    );
    let x = [r0.cross(&r1), r0.cross(&r2), r1.cross(&r2)]
        .into_iter()
        .max_by(|u, v| u.norm_squared().total_cmp(&v.norm_squared()))
        .expect("three candidates");
    let xx = x.norm_squared();
    let lambda = if xx > 0.0 {
        x.dot(&(a * x)) / xx
    } else {
        lambda0
    };
    lambda.max(0.0).sqrt()
}

#[cfg(test)]
mod norm_tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A double top singular value with exact entries (diagonal matrices, in every position): the
    /// case the Rayleigh refinement is for, where A − λ0 I can have rank 1 exactly (every cross
    /// product of its rows vanishes) and the trigonometric root must be kept.
    #[test]
    fn spectral_norm_of_a_double_top_singular_value_is_exact() {
        for (d, want) in [
            ([2.0, 2.0, 1.0], 2.0),
            ([1.0, 2.0, 2.0], 2.0),
            ([2.0, 1.0, 2.0], 2.0),
            ([3.0, 3.0, 1.0], 3.0),
            ([4.0, 4.0, 2.0], 4.0),
            ([0.5, 0.5, 0.25], 0.5),
        ] {
            let m = Matrix3::from_diagonal(&nalgebra::Vector3::from(d));
            let n = norm2(&m);
            assert!((n - want).abs() <= 1e-15 * want, "{d:?}: {n} vs {want}");
        }
    }

    #[test]
    fn closed_form_spectral_norm_matches_svd() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut cases: Vec<Matrix3<f64>> = (0..2000)
            .map(|_| Matrix3::from_fn(|_, _| rng.random_range(-3.0..3.0)))
            .collect();
        cases.push(Matrix3::identity());
        cases.push(Matrix3::zeros());
        cases.push(Matrix3::from_diagonal(&nalgebra::Vector3::new(
            2.0, 2.0, 1e-9,
        )));
        cases.push(model::so3::exp_so3(&nalgebra::Vector3::new(0.3, 0.2, 0.1)));
        for m in cases {
            let svd = m.svd(false, false).singular_values.max();
            assert!(
                (norm2(&m) - svd).abs() <= 1e-12 * (1.0 + svd),
                "{m}: {} vs {svd}",
                norm2(&m)
            );
        }
    }
}

/// The state, its flow, and the scalar quantities of the analysis.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    /// The error coordinates it was built from.
    pub x: ErrorState,
    /// Exact derivatives along the closed loop.
    pub flow: Flow,
    /// z1 = [‖e_p‖, ‖v‖].
    pub z1: Vector2<f64>,
    /// z2 = [‖e_R‖, ‖ω‖].
    pub z2: Vector2<f64>,
    /// ‖f_r‖.
    pub f_norm: f64,
    /// ‖X‖ (5.20).
    pub x_norm: f64,
    /// ‖(d*ᵀ R_dᵀ R d*) R d* − R_d d*‖, the "sin β" of Sec. 6.3.1.
    pub sin_beta: f64,
    /// ‖P*⊥ R F1 F2†‖ (6.26).
    pub spurious_gain: f64,
    /// ‖P*⊥ R F1 F2† τ_r‖.
    pub spurious_norm: f64,
    /// ‖τ_r‖.
    pub tau_norm: f64,
    /// ‖S(ω) J − k_ω I‖ (6.25).
    pub spin_gain: f64,
    /// r̂1ᵀ f̂_r (signed), the heading cosine of (D.8).
    pub heading_cos: f64,
    /// ‖I + (r̂1ᵀ w3)/‖w3 × r̂1‖² w3 r̂1ᵀ‖ (D.8).
    pub heading_gain: f64,
    /// ‖ω_d‖ (exact).
    pub omega_d_norm: f64,
    /// ‖w3 × ẇ3‖.
    pub w3_cross_norm: f64,
    /// ‖d/dt f̂_r‖.
    pub f_hat_dot_norm: f64,
    /// ‖ḟ_r‖.
    pub f_dot_norm: f64,
    /// ‖C(R_dᵀR)‖₂ (C.4).
    pub c_norm: f64,
    /// V = V1 + V2 and V̇ (exact).
    pub v: f64,
    pub v_dot: f64,
}

/// Which of the proof's extra assumptions a point meets (𝒟 membership is the sampler's business).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Assumptions {
    /// |r̂1ᵀ f̂_r| ≤ δ, the heading condition of (D.8).
    pub heading: bool,
    /// ‖f_r‖ ≥ f_r^min := mg, App. D before (D.11).
    pub force_min: bool,
    /// Ψ(R, R_d) ≤ ψ (6.50).
    pub psi_bound: bool,
}

/// An extra assumption of a proof step, not implied by 𝒟.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Assumption {
    /// |r̂1ᵀ f̂_r| ≤ δ (D.8).
    Heading,
    /// ‖f_r‖ ≥ mg (App. D).
    ForceMin,
}

impl Assumption {
    /// How the report names it.
    pub fn describe(&self) -> &'static str {
        match self {
            Assumption::Heading => "heading |r1' f_r_hat| <= delta (D.8)",
            Assumption::ForceMin => "|f_r| >= f_r^min := mg (App. D)",
        }
    }

    /// Whether `a` meets it.
    pub fn met(&self, a: &Assumptions) -> bool {
        match self {
            Assumption::Heading => a.heading,
            Assumption::ForceMin => a.force_min,
        }
    }
}

impl Point {
    /// Evaluates `x` under `setup`.
    pub fn new(setup: &Setup, x: &ErrorState) -> Self {
        let state = x.to_state(setup);
        let flow = flow(setup, &state);
        let c = &setup.controller;
        let t = &flow.terms;
        let r = state.r;
        let d = c.d_star;
        let fc = r * d;
        let fr_dir = t.r_d * d;
        let sin_beta = (fc * fr_dir.dot(&fc) - fr_dir).norm();
        let p_perp = Matrix3::identity() - fc * fc.transpose();
        let spurious_gain = norm2(&(p_perp * r * c.f1_f2_pinv));
        let kw = c.gains.kw;
        let spin_gain =
            norm2(&(model::so3::skew(&state.omega) * c.plant.inertia - Matrix3::identity() * kw));
        let heading = setup.reference.heading;
        let f_norm = t.f_r.norm();
        let w3 = t.f_r / f_norm;
        let heading_cos = heading.dot(&w3);
        let denom = w3.cross(&heading).norm_squared();
        let heading_gain =
            norm2(&(Matrix3::identity() + w3 * heading.transpose() * (heading_cos / denom)));
        Point {
            x: *x,
            z1: Vector2::new(t.e_p.norm(), state.v.norm()),
            z2: Vector2::new(t.e_r.norm(), state.omega.norm()),
            f_norm,
            x_norm: t.misalignment.norm(),
            sin_beta,
            spurious_gain,
            spurious_norm: t.spurious_force.norm(),
            tau_norm: t.tau_r.norm(),
            spin_gain,
            heading_cos,
            heading_gain,
            omega_d_norm: flow.omega_d.norm(),
            w3_cross_norm: w3.cross(&flow.f_hat_dot).norm(),
            f_hat_dot_norm: flow.f_hat_dot.norm(),
            f_dot_norm: flow.f_r_dot.norm(),
            c_norm: norm2(&flow.c_matrix),
            v: flow.v1 + flow.v2,
            v_dot: flow.v1_dot + flow.v2_dot,
            flow,
        }
    }

    /// The extra assumptions this point meets.
    pub fn assumptions(&self, setup: &Setup) -> Assumptions {
        let p = setup.analysis.params;
        Assumptions {
            heading: self.heading_cos.abs() <= p.delta,
            force_min: self.f_norm >= setup.weight(),
            psi_bound: self.flow.terms.psi <= p.psi + 1e-12,
        }
    }

    /// e_p, v, e_R, ω as vectors.
    pub fn vectors(&self) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let t = &self.flow.terms;
        (t.e_p, self.flow.state.v, t.e_r, self.flow.state.omega)
    }
}
