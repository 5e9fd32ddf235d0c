//! The misalignment term X (5.20), the projector P⊥ and the claims around (6.26)–(6.27) and
//! footnote 1 of Ch. 6.
//!
//! f̂_c = R d⋆ is the thrust direction, f̂_r = R_d d⋆ the reference direction; X = P⋆ f_r − f_r.

use std::f64::consts::{FRAC_1_SQRT_2, PI};

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;

use super::attitude::{attitude_error, psi};
use super::sample::{angle_for_psi, mat_json, rotation, rotation_up_to, unit_vector, vec_json};
use super::{identity_on_samples, inequality_on_samples, rel};
use crate::judge::{AuditContext, Outcome};

/// The misalignment direction term (d⋆ᵀR_dᵀR d⋆) R d⋆ − R_d d⋆ of (5.20) and (6.27).
pub fn misalignment(r: &Matrix3<f64>, rd: &Matrix3<f64>, d: &Vector3<f64>) -> Vector3<f64> {
    let (fc, fr) = (r * d, rd * d);
    fc * fc.dot(&fr) - fr
}

/// X = ‖f_r‖ (misalignment term) of (5.20), for f_r = ‖f_r‖ R_d d⋆.
fn x_term(r: &Matrix3<f64>, rd: &Matrix3<f64>, d: &Vector3<f64>, f_norm: f64) -> Vector3<f64> {
    misalignment(r, rd, d) * f_norm
}

fn triple(rng: &mut ChaCha8Rng) -> (Matrix3<f64>, Matrix3<f64>, Vector3<f64>) {
    (
        rotation(rng).into_inner(),
        rotation(rng).into_inner(),
        unit_vector(rng),
    )
}

/// (5.20): X := P⋆ f_r − f_r = ‖f_r‖ (d⋆ᵀR_dᵀR d⋆ R d⋆ − R_d d⋆), given f_r = ‖f_r‖ R_d d⋆ (5.6).
pub fn eq_5_20(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "(5.20)",
        "R, R_d Haar, d⋆ uniform on S², ‖f_r‖ uniform in (0, 100]",
        |rng| {
            let (r, rd, d) = triple(rng);
            let f_norm = 100.0 * (1.0 - rng.random::<f64>());
            let f_r = rd * d * f_norm;
            let fc = r * d;
            let p_star = fc * fc.transpose();
            let lhs = p_star * f_r - f_r;
            let rhs = x_term(&r, &rd, &d, f_norm);
            (
                rel(lhs.as_slice(), rhs.as_slice()),
                json!({ "R": mat_json(&r), "R_d": mat_json(&rd), "d_star": vec_json(&d), "f_r_norm": f_norm }),
            )
        },
    )
}

/// Sec 6.3.1 misalignment-triple-product: (d⋆ᵀR_dᵀR d⋆) R d⋆ − R_d d⋆ = f̂_c × (f̂_c × f̂_r).
pub fn sec_6_3_1_misalignment_triple_product(ctx: &AuditContext) -> Outcome {
    sec_6_3_1_misalignment_triple_product_with(ctx, |fc, fr| fc.cross(&fc.cross(fr)))
}

/// The triple-product claim with the right-hand side supplied.
pub fn sec_6_3_1_misalignment_triple_product_with(
    ctx: &AuditContext,
    rhs: impl Fn(&Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
) -> Outcome {
    identity_on_samples(
        ctx,
        "Sec 6.3.1 misalignment-triple-product",
        "R, R_d Haar, d⋆ uniform on S²",
        |rng| {
            let (r, rd, d) = triple(rng);
            let lhs = misalignment(&r, &rd, &d);
            let r_ = rhs(&(r * d), &(rd * d));
            (
                rel(lhs.as_slice(), r_.as_slice()),
                json!({ "R": mat_json(&r), "R_d": mat_json(&rd), "d_star": vec_json(&d) }),
            )
        },
    )
}

/// Sec 6.3.1 misalignment-norm-equals-eR: (before (6.27)) ‖(d⋆ᵀR_dᵀR d⋆) R d⋆ − R_d d⋆‖ = sin β = ‖e_R‖ = sqrt(Ψ(2 − Ψ)).
///
/// The first equality (the norm is sin of the angle β between f̂_c and f̂_r) is checked on samples;
/// the second is false: a rotation about d⋆ leaves f̂_c = f̂_r (norm 0) while ‖e_R‖ = sin θ > 0.
pub fn sec_6_3_1_misalignment_norm_equals_er(ctx: &AuditContext) -> Outcome {
    let mut rng = ctx.rng("Sec 6.3.1 misalignment-norm-equals-eR");
    let n = ctx.budget.max(1);
    let (mut worst_sin_beta, mut unequal) = (0.0f64, 0usize);
    for _ in 0..n {
        let (r, rd, d) = triple(&mut rng);
        let m = misalignment(&r, &rd, &d).norm();
        let (fc, fr) = (r * d, rd * d);
        let sin_beta = fc.cross(&fr).norm();
        worst_sin_beta = worst_sin_beta.max((m - sin_beta).abs());
        if (m - attitude_error(&r, &rd).norm()).abs() > 1e-6 {
            unequal += 1;
        }
    }
    // Constructed counterexample: the thesis's d⋆ = e3 (7.5), R_d = I, R a rotation by 0.3 rad about d⋆.
    let d = Vector3::z();
    let theta: f64 = 0.3;
    let rd = Matrix3::identity();
    let r = Rotation3::from_axis_angle(&Unit::new_normalize(d), theta).into_inner();
    let lhs = misalignment(&r, &rd, &d).norm();
    let e_r = attitude_error(&r, &rd).norm();
    let p = psi(&r, &rd);
    let evidence = json!({
        "samples": n, "sampler": "R, R_d Haar, d⋆ uniform on S²",
        "max_abs_residual_norm_vs_sin_beta": worst_sin_beta,
        "samples_where_norm_differs_from_e_R": unequal,
        "first_equality_norm_is_sin_beta": worst_sin_beta <= 1e-9,
    });
    if (lhs - e_r).abs() > 1e-6 {
        Outcome::violated(
            format!(
                "‖…‖ = sin β holds, but sin β = ‖e_R‖ is false: rotation by {theta} rad about d⋆ gives ‖…‖ = {lhs:.3e} vs ‖e_R‖ = {e_r:.4}; \
                 differs at {unequal} of {n} random samples"
            ),
            evidence,
            json!({ "d_star": vec_json(&d), "R_d": mat_json(&rd), "R": mat_json(&r), "lhs_norm": lhs, "e_R_norm": e_r, "Psi": p, "sqrt_Psi_2_minus_Psi": (p * (2.0 - p)).sqrt() }),
        )
    } else {
        Outcome::verified(
            format!("equality held at the constructed point and on {n} samples"),
            evidence,
        )
    }
}

/// Sec 6.3.1 misalignment-norm-le-eR: (what (6.27) actually needs): ‖(d⋆ᵀR_dᵀR d⋆) R d⋆ − R_d d⋆‖ ≤ ‖e_R‖ when Ψ ≤ 1.
pub fn sec_6_3_1_misalignment_norm_le_er(ctx: &AuditContext) -> Outcome {
    sec_6_3_1_misalignment_norm_le_er_on(ctx, 1.0)
}

/// The inequality on {Ψ ≤ psi_max} (the negative control takes psi_max > 1, where it fails).
pub fn sec_6_3_1_misalignment_norm_le_er_on(ctx: &AuditContext, psi_max: f64) -> Outcome {
    let max_angle = angle_for_psi(psi_max);
    let sampler = format!(
        "R_d Haar, R_dᵀR by an angle in [0, {max_angle:.4}] (Ψ ≤ {psi_max}), d⋆ uniform on S²"
    );
    inequality_on_samples(ctx, "Sec 6.3.1 misalignment-norm-le-eR", &sampler, |rng| {
        let rd = rotation(rng).into_inner();
        let r = rd * rotation_up_to(rng, max_angle).into_inner();
        let d = unit_vector(rng);
        let lhs = misalignment(&r, &rd, &d).norm();
        (
            lhs,
            attitude_error(&r, &rd).norm(),
            json!({ "R": mat_json(&r), "R_d": mat_json(&rd), "d_star": vec_json(&d) }),
        )
    })
}

/// Sec 6.1 footnote-equilibrium: "when e_R = 0, also X vanishes".
///
/// e_R = 0 at angle 0 (where X = 0) and also at every half turn (Ψ = 2), where X need not vanish:
/// a half turn about an axis at 45° to d⋆ sends f̂_c ⊥ f̂_r and X = −f_r.
pub fn sec_6_1_footnote_equilibrium(ctx: &AuditContext) -> Outcome {
    let mut rng = ctx.rng("Sec 6.1 footnote-equilibrium");
    let n = ctx.budget.max(1);
    let weight = ctx.platform.mass * ctx.platform.gravity;
    let mut worst_at_identity = 0.0f64;
    for _ in 0..n {
        let rd = rotation(&mut rng).into_inner();
        let d = unit_vector(&mut rng);
        worst_at_identity = worst_at_identity.max(x_term(&rd, &rd, &d, weight).norm());
    }
    // The half turn: d⋆ = e3 (7.5), R_d = I, axis n with n·d⋆ = cos 45°.
    let d = Vector3::z();
    let axis = Vector3::new(FRAC_1_SQRT_2, 0.0, FRAC_1_SQRT_2);
    let rd = Matrix3::identity();
    let r = Rotation3::from_axis_angle(&Unit::new_normalize(axis), PI).into_inner();
    let e_r = attitude_error(&r, &rd);
    let x = x_term(&r, &rd, &d, weight);
    let evidence = json!({
        "samples_at_R_equal_R_d": n, "max_norm_X_at_R_equal_R_d": worst_at_identity,
        "f_r_norm": weight, "note": "holds on L_2 = {Ψ < 2}, where e_R = 0 forces R = R_d",
    });
    if e_r.norm() < 1e-12 && x.norm() > 1e-6 * weight {
        Outcome::violated(
            format!(
                "X = 0 whenever R = R_d (all {n} samples), but e_R = 0 also at Ψ = 2: a half turn about an axis at 45° to d⋆ gives ‖e_R‖ = {:.1e}, X = −f_r (‖X‖ = {:.3})",
                e_r.norm(),
                x.norm()
            ),
            evidence,
            json!({ "d_star": vec_json(&d), "R_d": mat_json(&rd), "R": mat_json(&r), "Psi": psi(&r, &rd), "e_R": vec_json(&e_r), "f_r_norm": weight, "X": vec_json(&x) }),
        )
    } else {
        Outcome::verified(
            format!("X vanished wherever e_R = 0 ({n} samples and the half-turn case)"),
            evidence,
        )
    }
}

/// Sec 6.3.1 p-perp-norm-1: P⋆⊥ = I − R d⋆ (R d⋆)ᵀ has eigenvalues {0, 1, 1}, so ‖P⋆⊥‖₂ = 1.
pub fn sec_6_3_1_p_perp_norm_1(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "Sec 6.3.1 p-perp-norm-1",
        "R Haar, d⋆ uniform on S²",
        |rng| {
            let (r, d) = (rotation(rng).into_inner(), unit_vector(rng));
            let fc = r * d;
            let p_perp = Matrix3::identity() - fc * fc.transpose();
            let mut eig: Vec<f64> = nalgebra::SymmetricEigen::new(p_perp)
                .eigenvalues
                .iter()
                .copied()
                .collect();
            eig.sort_by(f64::total_cmp);
            let norm = p_perp.singular_values().max();
            (
                rel(&eig, &[0.0, 1.0, 1.0]).max((norm - 1.0).abs()),
                json!({ "R": mat_json(&r), "d_star": vec_json(&d) }),
            )
        },
    )
}

/// A half turn about a random axis (used by the tests).
#[cfg(test)]
fn half_turn(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    super::sample::rotation_by(rng, PI).into_inner()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(300)
    }

    /// The claimed ‖X‖ = ‖e_R‖ fails while its first equality (‖X‖ = sin β) holds, as the evidence
    /// records (the verdicts of this file's checks are pinned by tests/reviewed_verdicts.tsv).
    #[test]
    fn misalignment_norm_first_equality_holds() {
        let eq = sec_6_3_1_misalignment_norm_equals_er(&ctx());
        assert_eq!(eq.evidence["first_equality_norm_is_sin_beta"], true);
    }

    #[test]
    fn counterexamples_reproduce() {
        let c = ctx();
        let o = sec_6_1_footnote_equilibrium(&c);
        let cex = o.counterexample.unwrap();
        let r: Vec<Vec<f64>> = serde_json::from_value(cex["R"].clone()).unwrap();
        let r = Matrix3::from_fn(|i, j| r[i][j]);
        assert!(attitude_error(&r, &Matrix3::identity()).norm() < 1e-12);
        assert!(
            (misalignment(&r, &Matrix3::identity(), &Vector3::z()) + Vector3::z()).norm() < 1e-12,
            "X = −f_r"
        );
        // Any half turn has e_R = 0.
        let mut rng = c.rng("test");
        let h = half_turn(&mut rng);
        assert!(attitude_error(&h, &Matrix3::identity()).norm() < 1e-12);
    }

    #[test]
    fn negative_controls_are_flagged() {
        let c = ctx();
        assert_eq!(
            sec_6_3_1_misalignment_triple_product_with(&c, |fc, fr| fr.cross(&fc.cross(fr)))
                .verdict,
            Verdict::Violated
        );
        assert_eq!(
            sec_6_3_1_misalignment_norm_le_er_on(&c, 1.9).verdict,
            Verdict::Violated,
            "beyond Ψ = 1 the bound must fail"
        );
    }
}
