//! Sec. 3.1–3.2: the collinear multirotor (3.9)–(3.11) and the tilted quadrotor (3.12)–(3.13),
//! checked on the matrices exactly as printed (whether the printed matrices agree with the general
//! construction (2.4)–(2.17) is a model-backed check under the labels (3.9), (3.12), (3.13)).

use nalgebra::{DMatrix, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;

use super::identity_on_samples;
use super::rank::{rank, rank_relative_to};
use super::sample::dmat_json;
use crate::judge::{AuditContext, Outcome};

/// (3.12) as printed, for c_f and α.
pub fn f1_printed(cf: f64, alpha: f64) -> DMatrix<f64> {
    let (s, c) = alpha.sin_cos();
    DMatrix::from_row_slice(3, 4, &[0.0, s, 0.0, -s, s, 0.0, -s, 0.0, c, c, c, c]) * cf
}

/// (3.13) as printed, for c_τ, α and r = l c_f / c_τ.
pub fn f2_printed(ct: f64, alpha: f64, r: f64) -> DMatrix<f64> {
    let (s, c) = alpha.sin_cos();
    let a = s + r * c;
    let b = -c + r * s;
    DMatrix::from_row_slice(3, 4, &[0.0, a, 0.0, -a, -a, 0.0, a, 0.0, b, -b, b, -b]) * ct
}

/// The transformation T printed in Sec. 3.2.
pub fn t_printed() -> DMatrix<f64> {
    DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0, -1.0, -1.0, 1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0, -1.0, 1.0, -1.0, 0.0, 1.0, 1.0,
        ],
    )
}

/// dim 𝔉_B and whether 𝔉_B = 𝔉, from F1, F2 (Def. 3.1 via (3.3): B2 spans ker F2).
fn classify(f1: &DMatrix<f64>, f2: &DMatrix<f64>) -> (usize, usize) {
    let n = f1.ncols();
    let pinv = f2
        .clone()
        .pseudo_inverse(1e-12)
        .unwrap_or_else(|_| DMatrix::zeros(n, 3));
    let kernel_projector = DMatrix::identity(n, n) - &pinv * f2;
    (
        rank_relative_to(&(f1 * kernel_projector), f1.norm(), 1e-9),
        rank(f1, 1e-9),
    )
}

/// Sec 3.2 tilted-quadrotor-claims: The claims of Sec. 3.2 about (3.12)–(3.13) and T, at sampled α and at the special angles.
pub fn sec_3_2_tilted_quadrotor_claims(ctx: &AuditContext) -> Outcome {
    // How often each special case was examined (rank F2 = 1, rank F2 = 2, s(α) = 0, c(α) = 0): the claims
    // differ there, so a sampler that stopped reaching one would leave that branch unchecked.
    let mut special = [0usize; 4];
    let mut out = identity_on_samples(
        ctx,
        "Sec 3.2 tilted-quadrotor-claims",
        "α ~ U[0, π/2] plus α ∈ {0, π/2, atan(1/r), atan(−r)}, r ~ 10^U(−1,1), c_f, c_τ ~ 10^U(−3,−1)",
        |rng| {
            let (alpha, r, cf, ct) = draw(rng);
            let (s, c) = alpha.sin_cos();
            let rank2 = expected_f2_rank(alpha, r);
            for (k, hit) in [rank2 == 1, rank2 == 2, is_zero(s), is_zero(c)]
                .into_iter()
                .enumerate()
            {
                special[k] += usize::from(hit);
            }
            let failures = check_point(alpha, r, cf, ct);
            (
                if failures.is_empty() { 0.0 } else { 1.0 },
                json!({ "alpha": alpha, "r": r, "c_f": cf, "c_tau": ct, "failed": failures }),
            )
        },
    );
    if let serde_json::Value::Object(map) = &mut out.evidence {
        map.insert(
            "special_cases".into(),
            json!({ "rank_f2_1": special[0], "rank_f2_2": special[1], "sin_alpha_0": special[2], "cos_alpha_0": special[3] }),
        );
    }
    out
}

fn is_zero(x: f64) -> bool {
    x.abs() < 1e-12
}

/// rank F2 of (3.13) by the text: 1 at tan α = −r, 2 at tan α = 1/r, 3 otherwise.
fn expected_f2_rank(alpha: f64, r: f64) -> usize {
    let near = |x: f64, y: f64| (x - y).abs() < 1e-9 * 1f64.max(y.abs());
    if near(alpha.tan(), -r) {
        1
    } else if near(alpha.tan(), 1.0 / r) {
        2
    } else {
        3
    }
}

fn draw(rng: &mut ChaCha8Rng) -> (f64, f64, f64, f64) {
    let r = 10f64.powf(2.0 * rng.random::<f64>() - 1.0);
    let cf = 10f64.powf(2.0 * rng.random::<f64>() - 3.0);
    let ct = 10f64.powf(2.0 * rng.random::<f64>() - 3.0);
    let alpha = match rng.random_range(0..8) {
        0 => 0.0,
        1 => std::f64::consts::FRAC_PI_2,
        2 => (1.0 / r).atan(),
        3 => (-r).atan(),
        _ => rng.random::<f64>() * std::f64::consts::FRAC_PI_2,
    };
    (alpha, r, cf, ct)
}

/// The sub-claims that fail at one point (empty: all hold).
fn check_point(alpha: f64, r: f64, cf: f64, ct: f64) -> Vec<&'static str> {
    let (s, c) = alpha.sin_cos();
    let zero = is_zero;
    let f1 = f1_printed(cf, alpha);
    let f2 = f2_printed(ct, alpha, r);
    let mut failed = Vec::new();
    // Force space.
    let r1 = rank(&f1, 1e-9);
    let expected_r1 = if zero(s) || zero(c) {
        if zero(s) { 1 } else { 2 }
    } else {
        3
    };
    if r1 != expected_r1 {
        failed.push("rank F1 / force space 𝔉");
    }
    if zero(s) && (f1.row(0).norm() + f1.row(1).norm()) > 1e-12 * cf {
        failed.push("s(α) = 0 ⇒ 𝔉 = span{e3}");
    }
    if zero(c) && f1.row(2).norm() > 1e-12 * cf {
        failed.push("c(α) = 0 ⇒ 𝔉 = span{e1, e2}");
    }
    // Rank of F2.
    let expected_r2 = expected_f2_rank(alpha, r);
    if rank(&f2, 1e-9) != expected_r2 {
        failed.push("rank F2 vs tan α ∈ {−r, 1/r}");
    }
    // T and F1 T.
    let t = t_printed();
    let f1t = &f1 * &t;
    let printed_f1t = DMatrix::from_row_slice(
        3,
        4,
        &[s, 0.0, 0.0, 0.0, 0.0, -s, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0 * c],
    ) * (2.0 * cf);
    if (&f1t - printed_f1t).norm() > 1e-12 * 1f64.max(f1t.norm()) {
        failed.push("F1 T as printed");
    }
    if expected_r2 == 3 {
        let f2t = &f2 * &t;
        if f2t.column(3).norm() > 1e-12 * f2.norm() {
            failed.push("T column 4 ∈ ker F2 (3.3)");
        }
        let gram = t.columns(0, 3).transpose() * t.column(3);
        if gram.norm() > 1e-12 {
            failed.push("T columns 1–3 ⊥ ker F2 (3.3)");
        }
        // Classification: c = 0 ⇒ FC; c ≠ 0 ⇒ dim 𝔉_B = 1 along e3; FD iff s = 0; PC otherwise.
        let (dim_fb, dim_f) = classify(&f1, &f2);
        let ok = if zero(c) {
            dim_fb == 0
        } else {
            dim_fb == 1 && ((dim_fb == dim_f) == zero(s))
        };
        if !ok {
            failed.push("FC / SD1 / FD iff s(α) = 0 / PC classification");
        }
        if !zero(c) {
            let b2 = t.column(3).into_owned();
            let dir = &f1 * b2;
            if dir.rows(0, 2).norm() > 1e-12 * dir.norm() {
                failed.push("decoupled direction is e3");
            }
        }
    }
    failed
}

/// (3.11): A collinear multirotor (3.9)–(3.10) with n = 2k rotors balanced in pairs (r_i = −r_j,
/// c_fi = c_fj, c_τi = −c_τj): F2 F1ᵀ = C_f + C_τ with both zero, F1 A2 = 0 (3.11), FD and SD1.
pub fn eq_3_11(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "(3.11)",
        "k ~ U{2..4}, n = 2k, r_i ~ N(0, I) in the rotor plane ⊥ z_P (pairs r_j = −r_i), z_P on S², c_f ~ U(0.005, 0.02), c_τ ~ U(0.001, 0.005) with pair signs ±",
        |rng| {
            let (f1, f2, z) = balanced(rng);
            let f2f1t = &f2 * f1.transpose();
            let a2 = f2.transpose(); // Im(A2) = Im(F2ᵀ)
            let f1a2 = &f1 * &a2;
            let (dim_fb, dim_f) = classify(&f1, &f2);
            let scale = f1.norm() * f2.norm();
            let mut residual = (f2f1t.norm() + f1a2.norm()) / scale;
            if !(dim_fb == 1 && dim_f == 1) {
                residual += 1.0;
            }
            (
                residual,
                json!({ "F1": dmat_json(&f1), "F2": dmat_json(&f2), "z_P": [z.x, z.y, z.z] }),
            )
        },
    )
}

/// Sec 3.1 F2F1T-decomposition: F2 F1ᵀ = C_f + C_τ with C_f = ((Σ c_fi² r_i) × z_P) z_Pᵀ, C_τ = (Σ c_fi c_τi) z_P z_Pᵀ (any collinear platform).
pub fn sec_3_1_f2f1t_decomposition(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "Sec 3.1 F2F1T-decomposition",
        "n ~ U{4..8}, r_i ⊥ z_P random, z_P on S², c_f ~ U(0.005, 0.02), signed c_τ ~ ±U(0.001, 0.005)",
        |rng| {
            let n = rng.random_range(4..=8);
            let z = super::sample::unit_vector(rng);
            let (cf, ctau, rs) = collinear_params(rng, n, &z);
            let (f1, f2) = collinear(&cf, &ctau, &rs, &z);
            let lhs = &f2 * f1.transpose();
            let sum_r: Vector3<f64> = rs.iter().zip(&cf).map(|(r, c)| r * (*c * *c)).sum();
            let cf_term = sum_r.cross(&z) * z.transpose();
            let ct_term = z * z.transpose() * cf.iter().zip(&ctau).map(|(a, b)| a * b).sum::<f64>();
            let rhs = DMatrix::from_fn(3, 3, |i, j| cf_term[(i, j)] + ct_term[(i, j)]);
            (
                (&lhs - &rhs).norm() / lhs.norm().max(rhs.norm()).max(f64::MIN_POSITIVE),
                json!({ "F1": dmat_json(&f1), "F2": dmat_json(&f2) }),
            )
        },
    )
}

fn collinear_params(
    rng: &mut ChaCha8Rng,
    n: usize,
    z: &Vector3<f64>,
) -> (Vec<f64>, Vec<f64>, Vec<Vector3<f64>>) {
    let cf: Vec<f64> = (0..n).map(|_| rng.random_range(0.005..0.02)).collect();
    let ctau: Vec<f64> = (0..n)
        .map(|_| rng.random_range(0.001..0.005) * if rng.random::<bool>() { 1.0 } else { -1.0 })
        .collect();
    let rs: Vec<Vector3<f64>> = (0..n)
        .map(|_| {
            let v = super::sample::vector(rng, 0.5);
            v - z * z.dot(&v)
        })
        .collect();
    (cf, ctau, rs)
}

/// (3.9)–(3.10): F1 = [c_fi z_P], F2 = [c_fi r_i × z_P] + [c_τi z_P].
fn collinear(
    cf: &[f64],
    ctau: &[f64],
    rs: &[Vector3<f64>],
    z: &Vector3<f64>,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = cf.len();
    let f1 = DMatrix::from_fn(3, n, |i, j| cf[j] * z[i]);
    let f2 = DMatrix::from_fn(3, n, |i, j| (rs[j].cross(z) * cf[j] + z * ctau[j])[i]);
    (f1, f2)
}

fn balanced(rng: &mut ChaCha8Rng) -> (DMatrix<f64>, DMatrix<f64>, Vector3<f64>) {
    let k = rng.random_range(2..=4);
    let z = super::sample::unit_vector(rng);
    let (cf_half, ct_half, r_half) = collinear_params(rng, k, &z);
    let cf: Vec<f64> = cf_half.iter().chain(&cf_half).copied().collect();
    let ct: Vec<f64> = ct_half
        .iter()
        .chain(ct_half.iter().map(|c| -c).collect::<Vec<_>>().iter())
        .copied()
        .collect();
    let rs: Vec<Vector3<f64>> = r_half
        .iter()
        .copied()
        .chain(r_half.iter().map(|r| -r))
        .collect();
    let (f1, f2) = collinear(&cf, &ct, &rs, &z);
    (f1, f2, z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sec_3_2_examines_every_special_case() {
        let c = AuditContext::thesis_default().with_budget(400);
        let o = sec_3_2_tilted_quadrotor_claims(&c);
        // Every special case of the text was examined, not only the generic α.
        for case in ["rank_f2_1", "rank_f2_2", "sin_alpha_0", "cos_alpha_0"] {
            let hits = o.evidence["special_cases"][case].as_u64().unwrap();
            assert!(hits >= 10, "{case}: {hits} of 400");
        }
    }

    #[test]
    fn negative_control_wrong_classification_is_caught() {
        // At c(α) = 0 the platform is FC; the printed T's 4th column is then not a decoupled direction.
        let f1 = f1_printed(0.01, std::f64::consts::FRAC_PI_2);
        let f2 = f2_printed(0.002, std::f64::consts::FRAC_PI_2, 2.0);
        assert_eq!(classify(&f1, &f2).0, 0);
        // A wrong printed F1T (sign flipped in entry (2,2)) would be flagged by check_point.
        let (s, c) = 0.3f64.sin_cos();
        let wrong = DMatrix::from_row_slice(
            3,
            4,
            &[s, 0.0, 0.0, 0.0, 0.0, s, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0 * c],
        ) * 0.02;
        assert!((&f1_printed(0.01, 0.3) * t_printed() - wrong).norm() > 1e-6);
    }
}
