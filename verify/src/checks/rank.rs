//! Ranks and the spurious force: (7.2), the "iff" of Sec. 7.1, and the printed (7.3)–(7.5).

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;

use super::identity_on_samples;
use super::sample::{dmat_json, normal, rotation, vec_json, vector};
use crate::judge::{AuditContext, Outcome};

/// Numerical rank: singular values above `tol` × `scale`.
pub fn rank_relative_to(m: &DMatrix<f64>, scale: f64, tol: f64) -> usize {
    m.singular_values()
        .iter()
        .filter(|s| **s > tol * scale)
        .count()
}

/// Numerical rank: singular values above `rel_tol` × the largest.
pub fn rank(m: &DMatrix<f64>, rel_tol: f64) -> usize {
    let sv = m.singular_values();
    let max = sv.max();
    if max == 0.0 {
        return 0;
    }
    sv.iter().filter(|s| **s > rel_tol * max).count()
}

fn stack(f1: &DMatrix<f64>, f2: &DMatrix<f64>) -> DMatrix<f64> {
    let n = f1.ncols();
    DMatrix::from_fn(6, n, |i, j| if i < 3 { f1[(i, j)] } else { f2[(i - 3, j)] })
}

fn pinv(m: &DMatrix<f64>) -> DMatrix<f64> {
    m.clone()
        .pseudo_inverse(1e-12)
        .unwrap_or_else(|_| DMatrix::zeros(m.ncols(), m.nrows()))
}

/// A random F2 (3×n, rank 3) and an F1 whose rows are orthogonal to the rows of F2 (rank 1..=3,
/// bounded by n − 3), or, for the negative control, a generic F1.
fn draw(rng: &mut ChaCha8Rng, orthogonal: bool) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = rng.random_range(4..=9);
    let f2 = DMatrix::from_fn(3, n, |_, _| normal(rng));
    let r1 = rng.random_range(1..=3);
    let g =
        DMatrix::from_fn(3, r1, |_, _| normal(rng)) * DMatrix::from_fn(r1, n, |_, _| normal(rng));
    let f1 = if orthogonal {
        &g - &g * pinv(&f2) * &f2
    } else {
        g
    };
    (f1, f2)
}

/// (7.2): F1 F2† = 0 ⇒ rank(F) = rank(F1) + rank(F2).
pub fn eq_7_2(ctx: &AuditContext) -> Outcome {
    eq_7_2_with(ctx, true)
}

/// (7.2) on pairs drawn with orthogonal rows (`true`) or generic ones (the negative control).
pub fn eq_7_2_with(ctx: &AuditContext, orthogonal: bool) -> Outcome {
    let sampler = if orthogonal {
        "n ~ U{4..9}, F2 3×n N(0,1), F1 = G(I − F2†F2) with G of rank U{1..3}"
    } else {
        "n ~ U{4..9}, F2 3×n N(0,1), F1 = G of rank U{1..3} (rows not orthogonal to F2's)"
    };
    identity_on_samples(ctx, "(7.2)", sampler, |rng| {
        let (f1, f2) = draw(rng, orthogonal);
        let premise = (&f1 * pinv(&f2)).norm() <= 1e-9 * 1f64.max(f1.norm());
        let (r1, r2, r) = (
            rank(&f1, 1e-9),
            rank(&f2, 1e-9),
            rank(&stack(&f1, &f2), 1e-9),
        );
        // The implication: only samples meeting the premise can falsify it; generic samples are
        // treated as claiming the conclusion, which is what the negative control tests.
        let fails = (premise || !orthogonal) && r != r1 + r2;
        (
            if fails { 1.0 } else { 0.0 },
            json!({ "F1": dmat_json(&f1), "F2": dmat_json(&f2), "ranks": [r1, r2, r] }),
        )
    })
}

/// Sec 7.1 spurious-iff: "the spurious force is absent from the closed-loop system iff F1 F2† = 0".
///
/// "If" is checked on samples (F1F2† = 0 gives P⋆⊥ R F1 F2† τ = 0). "Only if" is false: a collinear
/// quadrotor (3.9)–(3.10) with unequal thrust coefficients has F1 F2† ≠ 0, yet every column of F1 is
/// along d⋆ = e3, so P⋆⊥ R F1 = R (I − d⋆d⋆ᵀ) F1 = 0 and the spurious force vanishes for every τ and R.
pub fn sec_7_1_spurious_iff(ctx: &AuditContext) -> Outcome {
    let n = ctx.budget.max(1);
    let mut rng = ctx.rng("Sec 7.1 spurious-iff");
    let mut worst_if = 0.0f64;
    for _ in 0..n {
        let (f1, f2) = draw(&mut rng, true);
        let r = rotation(&mut rng).into_inner();
        let d = super::sample::unit_vector(&mut rng);
        let tau = vector(&mut rng, 1.0);
        worst_if = worst_if.max(spurious(&f1, &f2, &r, &d, &tau).norm() / 1f64.max(f1.norm()));
    }
    // The collinear counterexample: (3.9)–(3.10), z_P = e3, l = 0.525, r_i = l R_Z((i−1)π/2) e1,
    // k = (1, −1, 1, −1), c_τ = 0.002, c_f = (0.010, 0.010, 0.012, 0.010).
    let l = 0.525;
    let cf = [0.010, 0.010, 0.012, 0.010];
    let k = [1.0, -1.0, 1.0, -1.0];
    let ct = 0.002;
    let z = Vector3::z();
    let f1 = DMatrix::from_fn(3, 4, |i, j| cf[j] * z[i]);
    let f2 = DMatrix::from_fn(3, 4, |i, j| {
        let angle = j as f64 * std::f64::consts::FRAC_PI_2;
        let ri = Vector3::new(angle.cos(), angle.sin(), 0.0) * l;
        (ri.cross(&z) * cf[j] - z * (k[j] * ct))[i]
    });
    let f1_f2pinv = &f1 * pinv(&f2);
    // ker F2 is one-dimensional (rank F2 = 3, n = 4): project the all-ones vector onto it.
    let kernel = (DMatrix::identity(4, 4) - pinv(&f2) * &f2) * DVector::from_element(4, 1.0);
    let kernel = kernel.normalize();
    let d_star = (&f1 * &kernel).normalize();
    let mut worst_cex = 0.0f64;
    for _ in 0..n.min(200) {
        let r = rotation(&mut rng).into_inner();
        let tau = vector(&mut rng, 10.0);
        worst_cex = worst_cex.max(
            spurious(
                &f1,
                &f2,
                &r,
                &Vector3::new(d_star[0], d_star[1], d_star[2]),
                &tau,
            )
            .norm(),
        );
    }
    let evidence = json!({
        "if_direction": { "samples": n, "sampler": "F1 rows ⊥ F2 rows (as in (7.2)), R Haar, d⋆ on S², τ ~ N(0, I3)", "max_relative_spurious_force": worst_if },
    });
    let cex = json!({
        "platform": "collinear quadrotor (3.9)–(3.10), z_P = e3, l = 0.525, k = (1,−1,1,−1), c_τ = 0.002",
        "c_f": cf, "F1": dmat_json(&f1), "F2": dmat_json(&f2), "rank_F2": rank(&f2, 1e-9),
        "norm_F1_F2_pinv": f1_f2pinv.norm(), "b_hat_in_ker_F2": kernel.as_slice(), "d_star": d_star.as_slice(),
        "max_spurious_force_over_random_R_tau": worst_cex,
    });
    if worst_if > 1e-9 {
        return Outcome::violated(
            "the 'if' direction failed: F1F2† = 0 but a spurious force appeared",
            evidence,
            json!({ "max": worst_if }),
        );
    }
    if f1_f2pinv.norm() > 1e-6 && worst_cex < 1e-12 && rank(&f2, 1e-9) == 3 {
        Outcome::violated(
            format!(
                "'if' holds ({n} samples) but 'only if' fails: collinear quadrotor with unequal c_f has ‖F1F2†‖ = {:.3e} ≠ 0 and no spurious force (max {:.1e}); absence needs (I − d⋆d⋆ᵀ)F1F2† = 0",
                f1_f2pinv.norm(),
                worst_cex
            ),
            evidence,
            cex,
        )
    } else {
        Outcome::verified(
            "no counterexample to 'only if' from the collinear construction",
            evidence,
        )
    }
}

/// The spurious force (5.21): P⋆⊥ R F1 F2† τ with P⋆⊥ = I − R d⋆ (R d⋆)ᵀ.
fn spurious(
    f1: &DMatrix<f64>,
    f2: &DMatrix<f64>,
    r: &Matrix3<f64>,
    d: &Vector3<f64>,
    tau: &Vector3<f64>,
) -> Vector3<f64> {
    let fc = r * d;
    let p_perp = Matrix3::identity() - fc * fc.transpose();
    let t = DVector::from_column_slice(tau.as_slice());
    let f = f1 * (pinv(f2) * t);
    p_perp * r * Vector3::new(f[0], f[1], f[2])
}

/// The input matrix F as printed in (7.3) (4 decimals).
pub fn printed_f_7_3() -> DMatrix<f64> {
    DMatrix::from_row_slice(
        6,
        4,
        &[
            0.0042, -0.0052, -0.0042, 0.0052, //
            -0.0052, -0.0042, 0.0052, 0.0042, //
            0.0074, 0.0074, 0.0074, 0.0074, //
            -0.0008, 0.0029, 0.0008, -0.0029, //
            -0.0029, -0.0008, 0.0029, 0.0008, //
            -0.0042, 0.0042, -0.0042, 0.0042,
        ],
    )
}

/// Half a unit in the last printed place of (7.3).
const PRINTED_HALF_ULP: f64 = 0.5e-4;

/// Sec 7.2 ranks: rank(F1) = 3, rank(F2) = 3, rank(F) = 4 — on the printed (7.3) (singular values
/// compared with the printing error); the model's F is compared with (7.3) under that label.
pub fn sec_7_2_ranks(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let f = printed_f_7_3();
    let f1 = f.rows(0, 3).into_owned();
    let f2 = f.rows(3, 3).into_owned();
    // A perturbation of each entry by at most half a unit in the last place moves singular values
    // by at most its Frobenius norm: sqrt(#entries) × 0.5e-4.
    let noise = |m: &DMatrix<f64>| (m.len() as f64).sqrt() * PRINTED_HALF_ULP;
    let count = |m: &DMatrix<f64>| {
        m.singular_values()
            .iter()
            .filter(|s| **s > noise(m))
            .count()
    };
    let (r1, r2, r) = (count(&f1), count(&f2), count(&f));
    let evidence = json!({
        "source": "printed (7.3)", "singular_values_F1": f1.singular_values().as_slice(),
        "singular_values_F2": f2.singular_values().as_slice(), "singular_values_F": f.singular_values().as_slice(),
        "printing_noise_bound": { "F1": noise(&f1), "F2": noise(&f2), "F": noise(&f) },
        "ranks": { "F1": r1, "F2": r2, "F": r },
    });
    if (r1, r2, r) == (3, 3, 4) {
        Outcome::verified(
            "printed (7.3) has rank F1 = 3, rank F2 = 3, rank F = 4 (every singular value above the printing error)",
            evidence,
        )
    } else {
        Outcome::violated(
            format!("printed (7.3) gives ranks F1 = {r1}, F2 = {r2}, F = {r} instead of 3, 3, 4"),
            evidence.clone(),
            evidence,
        )
    }
}

/// (7.4): b̂ = ½[1 1 1 1]ᵀ is a unit vector in ker F2 with F1 b̂ ≠ 0 — on the printed (7.3).
pub fn eq_7_4(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let f = printed_f_7_3();
    let b = DVector::from_element(4, 0.5);
    let f2b = f.rows(3, 3) * &b;
    let f1b = f.rows(0, 3) * &b;
    // |F2 b̂|_i ≤ Σ_j |b̂_j| × half-ulp = 2 × 0.5e-4 per component from printing alone.
    let allowed = 4.0 * 0.5 * PRINTED_HALF_ULP * 3f64.sqrt();
    let evidence = json!({ "source": "printed (7.3)", "norm_b_hat": b.norm(), "F2_b_hat": f2b.as_slice(), "F1_b_hat": f1b.as_slice(), "printing_bound_on_norm_F2_b": allowed });
    if (b.norm() - 1.0).abs() < 1e-15 && f2b.norm() <= allowed && f1b.norm() > 10.0 * allowed {
        Outcome::verified(
            format!(
                "‖b̂‖ = 1, ‖F2 b̂‖ = {:.1e} (within printing error {allowed:.1e}), ‖F1 b̂‖ = {:.4}",
                f2b.norm(),
                f1b.norm()
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            "b̂ is not a unit vector of ker F2 with F1 b̂ ≠ 0 on the printed (7.3)",
            evidence.clone(),
            evidence,
        )
    }
}

/// (7.5): d⋆ = F1 b̂ / ‖F1 b̂‖ = e3 — on the printed (7.3).
pub fn eq_7_5(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let f = printed_f_7_3();
    let b = DVector::from_element(4, 0.5);
    let f1b = f.rows(0, 3) * &b;
    let d = f1b.normalize();
    let d = Vector3::new(d[0], d[1], d[2]);
    let err = (d - Vector3::z()).norm();
    let allowed = 4.0 * 0.5 * PRINTED_HALF_ULP * 3f64.sqrt() / f1b.norm();
    let evidence = json!({ "source": "printed (7.3)", "d_star": vec_json(&d), "distance_to_e3": err, "printing_bound": allowed });
    if err <= allowed {
        Outcome::verified(
            format!("F1 b̂/‖F1 b̂‖ = e3 to {err:.1e} (printing error {allowed:.1e})"),
            evidence,
        )
    } else {
        Outcome::violated(
            format!("F1 b̂/‖F1 b̂‖ is {err:.3e} away from e3"),
            evidence,
            json!({ "d_star": vec_json(&d) }),
        )
    }
}

/// Table 3.1: over pairs (F1, F2) with rank F2 = 3, the cells marked N/A never occur
/// (dim 𝔉_B = 0 with 𝔉_B = 𝔉; dim 𝔉_B = 3 with 𝔉_B ⊊ 𝔉), dim 𝔉_B = 2 forces dim 𝔉 ≥ 2 and
/// dim 𝔉_B = 3 forces dim 𝔉 = 3.
pub fn table_3_1(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "Table 3.1",
        "n ~ U{4..9}, F2 3×n N(0,1), F1 = G1 + G2 F2 with rank G1 ~ U{0..3} (rows of F1 partly in the row space of F2)",
        |rng| {
            let n = rng.random_range(4..=9);
            let f2 = DMatrix::from_fn(3, n, |_, _| normal(rng));
            let r = rng.random_range(0..=3);
            let g1 = DMatrix::from_fn(3, r, |_, _| normal(rng))
                * DMatrix::from_fn(r, n, |_, _| normal(rng));
            let g2 = if rng.random::<bool>() {
                DMatrix::from_fn(3, 3, |_, _| normal(rng))
            } else {
                DMatrix::zeros(3, 3)
            };
            let f1 = &g1 + g2 * &f2;
            if f1.norm() < 1e-9 {
                return (
                    0.0,
                    json!({ "skipped": "F1 = 0 (outside the model: rank F1 ≥ 1 by construction)" }),
                );
            }
            let projector = DMatrix::identity(n, n) - pinv(&f2) * &f2;
            let dim_fb = rank_relative_to(&(&f1 * projector), f1.norm(), 1e-9);
            let dim_f = rank(&f1, 1e-9);
            let equal = dim_fb == dim_f;
            let na = (dim_fb == 0 && equal) || (dim_fb == 3 && !equal);
            let implied = (dim_fb < 2 || dim_f >= 2) && (dim_fb < 3 || dim_f == 3);
            (
                if !na && implied { 0.0 } else { 1.0 },
                json!({ "dim_F_B": dim_fb, "dim_F": dim_f, "F1": dmat_json(&f1), "F2": dmat_json(&f2) }),
            )
        },
    )
}

/// Sec 4.1 4.6-equivalent-4.5: "(4.6) is equivalent to (4.5)": (4.6) asks for any b̂ ∈ ker F2 with F1 b̂ ≠ 0, (4.5) for
/// one with nonnegative entries (u ∈ 𝒰). A kernel direction of mixed sign satisfies (4.6) but not (4.5).
pub fn sec_4_1_4_6_equivalent_4_5(ctx: &AuditContext) -> Outcome {
    // n = 4, ker F2 = span{(1, −1, 1, −2)}: F2 has rows orthogonal to it.
    let k = DVector::from_row_slice(&[1.0, -1.0, 1.0, -2.0]);
    let f2 = DMatrix::from_row_slice(
        3,
        4,
        &[1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 2.0, 0.0, 0.0, 1.0],
    );
    let f1 = DMatrix::from_row_slice(
        3,
        4,
        &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
    );
    let kernel_ok = (&f2 * &k).norm() < 1e-12 && rank(&f2, 1e-12) == 3;
    let f1k = &f1 * &k;
    let mixed = k.iter().any(|x| *x > 0.0) && k.iter().any(|x| *x < 0.0);
    let _ = ctx;
    if kernel_ok && f1k.norm() > 0.0 && mixed {
        Outcome::violated(
            "not equivalent: with ker F2 = span{b} of mixed sign and F1 b ≠ 0, (4.6) holds but no u ∈ 𝒰 \\ {0} has F2 u = 0, so (4.5) fails; (4.6) ⇔ (4.5) needs a nonnegative kernel direction",
            json!({ "argument": "ker F2 is one-dimensional, so u ∈ ker F2 ∩ 𝒰 means u = t b with t b ≥ 0 entrywise, forcing t = 0" }),
            json!({ "F1": dmat_json(&f1), "F2": dmat_json(&f2), "b": k.as_slice(), "F1_b": f1k.as_slice() }),
        )
    } else {
        Outcome::verified(
            "the constructed pair does not separate (4.5) from (4.6)",
            json!({}),
        )
    }
}

/// Sec 2.4 rank-ge-1: no column of F1 or F2 is zero (rank F1 ≥ 1, rank F2 ≥ 1 by construction): ‖ν_2i‖ ≥ c_τ > 0.
pub fn sec_2_4_rank_ge_1(ctx: &AuditContext) -> Outcome {
    super::inequality_on_samples(
        ctx,
        "Sec 2.4 rank-ge-1",
        "p_i ~ N(0, I3), z_Pi on S², c_f, c_τ ~ 10^U(−4,0), k_i = ±1",
        |rng| {
            let (p, z) = (vector(rng, 1.0), super::sample::unit_vector(rng));
            let cf = 10f64.powf(-4.0 * rng.random::<f64>());
            let ct = 10f64.powf(-4.0 * rng.random::<f64>());
            let k = if rng.random::<bool>() { 1.0 } else { -1.0 };
            let nu = super::skew::skew_printed(&p) * z * cf - z * (k * ct); // (2.17)
            let mu = z * cf; // (2.15)
            (
                ct.min(cf) * (1.0 - 1e-12),
                nu.norm().min(mu.norm()),
                json!({ "p": vec_json(&p), "z": vec_json(&z), "c_f": cf, "c_tau": ct, "k": k }),
            )
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    /// A generic F1 breaks (7.2)'s rank sum; Sec 7.2's ranks are not checked off the thesis platform
    /// (the verdicts on it are pinned by tests/reviewed_verdicts.tsv and the audit snapshots).
    #[test]
    fn negative_control_and_other_platform() {
        let c = AuditContext::thesis_default().with_budget(200);
        assert_eq!(
            eq_7_2_with(&c, false).verdict,
            Verdict::Violated,
            "generic F1 must break the rank sum"
        );
        let mut other = c.clone();
        other.thesis_platform = false;
        assert_eq!(sec_7_2_ranks(&other).verdict, Verdict::NotChecked);
    }

    #[test]
    fn the_collinear_counterexample_reproduces() {
        let c = AuditContext::thesis_default().with_budget(50);
        let cex = sec_7_1_spurious_iff(&c).counterexample.unwrap();
        assert!(cex["norm_F1_F2_pinv"].as_f64().unwrap() > 1e-4);
        assert_eq!(cex["rank_F2"], 3);
        let b: Vec<f64> = serde_json::from_value(cex["b_hat_in_ker_F2"].clone()).unwrap();
        assert!(
            b.iter().all(|x| *x > 0.0),
            "the counterexample is hoverable: a positive b̂ in ker F2 exists"
        );
    }

    #[test]
    fn generic_f1_has_nonzero_product() {
        let mut rng = AuditContext::thesis_default().rng("t");
        let (f1, f2) = draw(&mut rng, false);
        assert!((&f1 * pinv(&f2)).norm() > 1e-6);
        let _ = Matrix3::<f64>::identity();
    }
}
