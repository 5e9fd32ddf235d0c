//! The attitude error function and errors: (5.8), (5.9), App. C (C.1)–(C.7).
//!
//! Derivatives are exact here, not finite differences: every quantity is linear in Ṙ and Ṙ_d,
//! so d/dt at (R, R_d) along Ṙ = R S(ω), Ṙ_d = R_d S(ω_d) is obtained by substituting them.
//! Rotations are drawn Haar-uniform, and additionally with angles near π where App. C's
//! expressions degenerate.

use nalgebra::{Matrix3, Rotation3, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;

use super::sample::{mat_json, rotation, rotation_by, vec_json, vector};
use super::skew::{skew_printed as s, vee_printed as vee};
use super::{identity_on_samples, inequality_on_samples, rel};
use crate::judge::{AuditContext, Outcome};

const PAIRS: &str = "R, R_d Haar-uniform on SO(3) (one in ten with angle(R_dᵀR) within 1e-3 of π), ω, ω_d ~ N(0, I3)";

/// Ψ(R, R_d) = ½ Tr[I − R_dᵀ R] (5.8).
pub fn psi(r: &Matrix3<f64>, rd: &Matrix3<f64>) -> f64 {
    0.5 * (Matrix3::identity() - rd.transpose() * r).trace()
}

/// e_R = ½ S⁻¹(R_dᵀ R − Rᵀ R_d) (5.9).
pub fn attitude_error(r: &Matrix3<f64>, rd: &Matrix3<f64>) -> Vector3<f64> {
    let q = rd.transpose() * r;
    0.5 * vee(&(q - q.transpose()))
}

/// C(R_dᵀ R) = ½ (Tr[Rᵀ R_d] I − Rᵀ R_d) as printed in (C.2).
pub fn c_matrix(r: &Matrix3<f64>, rd: &Matrix3<f64>) -> Matrix3<f64> {
    let p = r.transpose() * rd;
    0.5 * (Matrix3::identity() * p.trace() - p)
}

/// A pair (R, R_d), with R_dᵀR sometimes close to a half turn.
fn pair(rng: &mut ChaCha8Rng) -> (Matrix3<f64>, Matrix3<f64>) {
    let rd = rotation(rng).into_inner();
    let q = if rng.random_range(0..10) == 0 {
        let angle = std::f64::consts::PI - 1e-3 * rng.random::<f64>();
        rotation_by(rng, angle)
    } else {
        rotation(rng)
    };
    (rd * q.into_inner(), rd)
}

/// (5.8): Ψ ≥ 0 on SO(3)×SO(3), Ψ = 0 only at R = R_d, and {Ψ < 2} is the set of rotation angles < π.
pub fn eq_5_8(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "(5.8)",
        "R_d Haar, R_dᵀR by an angle uniform in [0, π] (and exactly 0 and π)",
        |rng| {
            let rd = rotation(rng).into_inner();
            let angle = match rng.random_range(0..10) {
                0 => 0.0,
                1 => std::f64::consts::PI,
                _ => rng.random::<f64>() * std::f64::consts::PI,
            };
            let r = rd * rotation_by(rng, angle).into_inner();
            let p = psi(&r, &rd);
            let tol = 1e-12;
            let nonneg = p >= -tol;
            let zero_iff_identity = (p.abs() <= tol) == (angle <= 1e-6);
            let below_two_iff_less_than_pi =
                (p < 2.0 - tol) == (angle < std::f64::consts::PI - 1e-6);
            let failed = !(nonneg && zero_iff_identity && below_two_iff_less_than_pi);
            (
                if failed { 1.0 } else { 0.0 },
                json!({ "angle": angle, "Psi": p }),
            )
        },
    )
}

/// (5.9): the derivative of Ψ along R S(η) is −½ Tr[R_dᵀ R S(η)] = ½ S⁻¹(R_dᵀR − RᵀR_d)·η = e_R·η.
pub fn eq_5_9(ctx: &AuditContext) -> Outcome {
    identity_on_samples(ctx, "(5.9)", PAIRS, |rng| {
        let (r, rd) = pair(rng);
        let eta = vector(rng, 1.0);
        // d/dt ½ Tr[I − R_dᵀ R] with Ṙ = R S(η), R_d fixed.
        let dpsi = -0.5 * (rd.transpose() * r * s(&eta)).trace();
        let e_r = attitude_error(&r, &rd);
        (
            rel(&[dpsi], &[e_r.dot(&eta)]),
            json!({ "R": mat_json(&r), "R_d": mat_json(&rd), "eta": vec_json(&eta) }),
        )
    })
}

/// (C.1): Ψ̇ = ⟨e_ω, e_R⟩ with e_ω = ω − RᵀR_d ω_d (C.7).
pub fn eq_c_1(ctx: &AuditContext) -> Outcome {
    identity_on_samples(ctx, "(C.1)", PAIRS, |rng| {
        let (r, rd) = pair(rng);
        let (w, wd) = (vector(rng, 1.0), vector(rng, 1.0));
        let (rdot, rddot) = (r * s(&w), rd * s(&wd));
        let psi_dot = 0.5 * (-rddot.transpose() * r - rd.transpose() * rdot).trace();
        let e_w = w - r.transpose() * rd * wd;
        let rhs = e_w.dot(&attitude_error(&r, &rd));
        (
            rel(&[psi_dot], &[rhs]),
            json!({ "R": mat_json(&r), "R_d": mat_json(&rd), "omega": vec_json(&w), "omega_d": vec_json(&wd) }),
        )
    })
}

/// (C.2): the step before it, ½ S⁻¹(R_dᵀR S(e_ω) + S(e_ω) RᵀR_d) = C(R_dᵀR) e_ω via (A.6).
pub fn eq_c_2(ctx: &AuditContext) -> Outcome {
    eq_c_2_with(ctx, c_matrix)
}

/// (C.2) with the matrix C supplied.
pub fn eq_c_2_with(
    ctx: &AuditContext,
    c: impl Fn(&Matrix3<f64>, &Matrix3<f64>) -> Matrix3<f64>,
) -> Outcome {
    identity_on_samples(ctx, "(C.2)", PAIRS, |rng| {
        let (r, rd) = pair(rng);
        let e = vector(rng, 1.0);
        let q = rd.transpose() * r;
        let lhs = 0.5 * vee(&(q * s(&e) + s(&e) * q.transpose()));
        let rhs = c(&r, &rd) * e;
        (
            rel(lhs.as_slice(), rhs.as_slice()),
            json!({ "R": mat_json(&r), "R_d": mat_json(&rd), "e_omega": vec_json(&e) }),
        )
    })
}

/// (C.3): ė_R = C(R_dᵀR) e_ω along Ṙ = R S(ω), Ṙ_d = R_d S(ω_d).
pub fn eq_c_3(ctx: &AuditContext) -> Outcome {
    identity_on_samples(ctx, "(C.3)", PAIRS, |rng| {
        let (r, rd) = pair(rng);
        let (w, wd) = (vector(rng, 1.0), vector(rng, 1.0));
        let qdot = (rd * s(&wd)).transpose() * r + rd.transpose() * r * s(&w);
        let e_r_dot = 0.5 * vee(&(qdot - qdot.transpose()));
        let e_w = w - r.transpose() * rd * wd;
        let rhs = c_matrix(&r, &rd) * e_w;
        (
            rel(e_r_dot.as_slice(), rhs.as_slice()),
            json!({ "R": mat_json(&r), "R_d": mat_json(&rd), "omega": vec_json(&w), "omega_d": vec_json(&wd) }),
        )
    })
}

/// (C.4): ‖C(R_dᵀR)‖₂ ≤ 1 for every R_dᵀR ∈ SO(3).
pub fn eq_c_4(ctx: &AuditContext) -> Outcome {
    eq_c_4_with(ctx, 1.0)
}

/// (C.4) against the bound supplied (the negative control passes a bound below the true sup).
pub fn eq_c_4_with(ctx: &AuditContext, bound: f64) -> Outcome {
    inequality_on_samples(ctx, "(C.4)", PAIRS, |rng| {
        let (r, rd) = pair(rng);
        let norm = c_matrix(&r, &rd).singular_values().max();
        (
            norm,
            bound,
            json!({ "R_dT_R": mat_json(&(rd.transpose() * r)) }),
        )
    })
}

/// App C C-rodrigues: C(e^{S(x)}) = ½(2cos‖x‖ I + sin‖x‖ S(x̂) − (1 − cos‖x‖) S²(x̂)) (Rodrigues form before (C.4)).
pub fn app_c_c_rodrigues(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "App C C-rodrigues",
        "x = θ x̂, x̂ uniform on S², θ uniform in (0, π]",
        |rng| {
            let (x_hat, theta) = axis_angle(rng);
            let q = Rotation3::new(x_hat * theta).into_inner();
            let qt = q.transpose();
            let c_def = 0.5 * (Matrix3::identity() * qt.trace() - qt);
            let sx = s(&x_hat);
            let printed = 0.5
                * (Matrix3::identity() * 2.0 * theta.cos() + sx * theta.sin()
                    - sx * sx * (1.0 - theta.cos()));
            (
                rel(c_def.as_slice(), printed.as_slice()),
                json!({ "x_hat": vec_json(&x_hat), "theta": theta }),
            )
        },
    )
}

/// App C CtC-eigenvalues: CᵀC = cos²‖x‖ I − (½ + ½cos‖x‖ − cos²‖x‖) S²(x̂), eigenvalues cos²‖x‖ and ½ + ½cos‖x‖ (twice).
pub fn app_c_ctc_eigenvalues(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "App C CtC-eigenvalues",
        "x = θ x̂, x̂ uniform on S², θ uniform in (0, π]",
        |rng| {
            let (x_hat, theta) = axis_angle(rng);
            let q = Rotation3::new(x_hat * theta).into_inner();
            let qt = q.transpose();
            let c = 0.5 * (Matrix3::identity() * qt.trace() - qt);
            let ctc = c.transpose() * c;
            let (co, sx) = (theta.cos(), s(&x_hat));
            let printed = Matrix3::identity() * co * co - sx * sx * (0.5 + 0.5 * co - co * co);
            let mut eig: Vec<f64> = nalgebra::SymmetricEigen::new(ctc)
                .eigenvalues
                .iter()
                .copied()
                .collect();
            eig.sort_by(f64::total_cmp);
            let mut claimed = vec![co * co, 0.5 + 0.5 * co, 0.5 + 0.5 * co];
            claimed.sort_by(f64::total_cmp);
            let r = rel(ctc.as_slice(), printed.as_slice()).max(rel(&eig, &claimed));
            (r, json!({ "x_hat": vec_json(&x_hat), "theta": theta }))
        },
    )
}

/// (C.5): Ψ = 1 − cos‖x‖ for R_dᵀR = e^{S(x)}, hence 0 ≤ Ψ ≤ 2.
pub fn eq_c_5(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "(C.5)",
        "x = θ x̂, x̂ uniform on S², θ uniform in (0, π]; R_d Haar",
        |rng| {
            let (x_hat, theta) = axis_angle(rng);
            let rd = rotation(rng).into_inner();
            let r = rd * Rotation3::new(x_hat * theta).into_inner();
            let p = psi(&r, &rd);
            let out_of_range = if (0.0..=2.0 + 1e-12).contains(&p) {
                0.0
            } else {
                1.0
            };
            (
                rel(&[p], &[1.0 - theta.cos()]).max(out_of_range),
                json!({ "x_hat": vec_json(&x_hat), "theta": theta }),
            )
        },
    )
}

/// (C.6): R_dᵀR − RᵀR_d = 2 sin‖x‖ S(x̂) and ‖e_R‖² = sin²‖x‖ = (2 − Ψ)Ψ.
pub fn eq_c_6(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "(C.6)",
        "x = θ x̂, x̂ uniform on S², θ uniform in (0, π]; R_d Haar",
        |rng| {
            let (x_hat, theta) = axis_angle(rng);
            let rd = rotation(rng).into_inner();
            let q = Rotation3::new(x_hat * theta).into_inner();
            let r = rd * q;
            let diff = q - q.transpose();
            let step = rel(diff.as_slice(), (s(&x_hat) * 2.0 * theta.sin()).as_slice());
            let e2 = attitude_error(&r, &rd).norm_squared();
            let p = psi(&r, &rd);
            let r1 = rel(&[e2], &[theta.sin().powi(2)]);
            let r2 = rel(&[e2], &[(2.0 - p) * p]);
            (
                step.max(r1).max(r2),
                json!({ "x_hat": vec_json(&x_hat), "theta": theta }),
            )
        },
    )
}

/// (C.7): with e_ω = ω − RᵀR_d ω_d, d/dt(R_dᵀR) = R_dᵀR S(e_ω) (and Ṙ − Ṙ_d R_dᵀR = R S(e_ω)).
pub fn eq_c_7(ctx: &AuditContext) -> Outcome {
    identity_on_samples(ctx, "(C.7)", PAIRS, |rng| {
        let (r, rd) = pair(rng);
        let (w, wd) = (vector(rng, 1.0), vector(rng, 1.0));
        let (rdot, rddot) = (r * s(&w), rd * s(&wd));
        let e_w = w - r.transpose() * rd * wd;
        let q = rd.transpose() * r;
        let qdot = rddot.transpose() * r + rd.transpose() * rdot;
        let r1 = rel(qdot.as_slice(), (q * s(&e_w)).as_slice());
        let transported = rdot - rddot * rd.transpose() * r;
        let r2 = rel(transported.as_slice(), (r * s(&e_w)).as_slice());
        (
            r1.max(r2),
            json!({ "R": mat_json(&r), "R_d": mat_json(&rd), "omega": vec_json(&w), "omega_d": vec_json(&wd) }),
        )
    })
}

fn axis_angle(rng: &mut ChaCha8Rng) -> (Vector3<f64>, f64) {
    let x_hat = super::sample::unit_vector(rng);
    let theta = std::f64::consts::PI * (1.0 - rng.random::<f64>()); // (0, π]
    (x_hat, theta)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(300)
    }

    #[test]
    fn negative_controls_are_flagged() {
        let c = ctx();
        // C without the transpose on R_dᵀR (i.e. built from R_dᵀR instead of RᵀR_d).
        let wrong_c = eq_c_2_with(&c, |r, rd| {
            let q = rd.transpose() * r;
            0.5 * (Matrix3::identity() * q.trace() - q)
        });
        assert_eq!(wrong_c.verdict, Verdict::Violated, "{}", wrong_c.summary);
        // ‖C‖ reaches 1 at the identity, so any bound below 1 must fail.
        let wrong_bound = eq_c_4_with(&c, 0.95);
        assert_eq!(
            wrong_bound.verdict,
            Verdict::Violated,
            "{}",
            wrong_bound.summary
        );
    }
}
