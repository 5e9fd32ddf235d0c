//! The controller's printed formulas checked as printed, with linear algebra only:
//! R_b and R_w of Sec. 5.3.1, the wrench mapper (5.17)–(5.19), (6.5), (6.20), and the premises of
//! App. D. (The model's own implementation, which uses the normalised forms, is checked against
//! these under the same labels once it is exported.)

use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Unit, Vector3};
use num_dual::{Dual64, DualNum};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;

use super::attitude::{attitude_error, c_matrix, psi};
use super::sample::{
    angle_for_psi, dmat_json, mat_json, normal, rotation, rotation_up_to, unit_vector, vec_json,
    vector,
};
use super::skew::skew_printed as s;
use super::{identity_on_samples, inequality_on_samples, rel};
use crate::judge::{AuditContext, Outcome};

/// R_b exactly as printed: r = d⋆ × e3 (not normalised), θ_min = min(θ, π − θ), θ = acos⟨d⋆, e3⟩.
pub fn rb_printed(d: &Vector3<f64>) -> Matrix3<f64> {
    let r = d.cross(&Vector3::z());
    let theta = d.dot(&Vector3::z()).clamp(-1.0, 1.0).acos();
    let t = theta.min(std::f64::consts::PI - theta);
    r * r.transpose() + (Matrix3::identity() - r * r.transpose()) * t.cos() + s(&r) * t.sin()
}

/// R_w exactly as printed in (5.5): [(w3 × w1) × w3, w3 × w1, w3] with w1 = R_r e1, w3 = f̂_r.
pub fn rw_printed(w1: &Vector3<f64>, w3: &Vector3<f64>) -> Matrix3<f64> {
    let c2 = w3.cross(w1);
    Matrix3::from_columns(&[c2.cross(w3), c2, *w3])
}

fn so3_defect(m: &Matrix3<f64>) -> f64 {
    (m.transpose() * m - Matrix3::identity()).norm() + (m.determinant() - 1.0).abs()
}

/// (5.5): the printed R_w is a rotation with R_w e3 = f̂_r.
pub fn eq_5_5(ctx: &AuditContext) -> Outcome {
    identity_on_samples(ctx, "(5.5)", "w1 = R_r e1 uniform on S², w3 = f̂_r uniform on S²", |rng| {
        let (w1, w3) = (unit_vector(rng), unit_vector(rng));
        let rw = rw_printed(&w1, &w3);
        (so3_defect(&rw), json!({ "w1": vec_json(&w1), "w3": vec_json(&w3), "R_w": mat_json(&rw), "angle_w1_w3_deg": w1.dot(&w3).clamp(-1.0, 1.0).acos().to_degrees() }))
    })
    .annotate("printed R_w is in SO(3) only when w1 ⊥ w3 (its columns have norm sin∠(w1, w3)); App. D normalises w2 = w3 × r̂1/‖w3 × r̂1‖")
}

/// Sec 5.3.1 Rw-maps-e3-to-fr: R_w e3 = f̂_r (third column w3), for the printed and the normalised R_w.
pub fn sec_5_3_1_rw_maps_e3_to_fr(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "Sec 5.3.1 Rw-maps-e3-to-fr",
        "w1, w3 uniform on S²",
        |rng| {
            let (w1, w3) = (unit_vector(rng), unit_vector(rng));
            let r = rel(
                (rw_printed(&w1, &w3) * Vector3::z()).as_slice(),
                w3.as_slice(),
            );
            (r, json!({ "w1": vec_json(&w1), "w3": vec_json(&w3) }))
        },
    )
}

/// Sec 5.3.1 Rb-maps-dstar-to-e3: "the rotation R_b is such that R_b d⋆ = e3" (printed R_b).
pub fn sec_5_3_1_rb_maps_dstar_to_e3(ctx: &AuditContext) -> Outcome {
    identity_on_samples(ctx, "Sec 5.3.1 Rb-maps-dstar-to-e3", "d⋆ uniform on S²", |rng| {
        let d = unit_vector(rng);
        let rb = rb_printed(&d);
        let r = rel((rb * d).as_slice(), Vector3::z().as_slice()).max(so3_defect(&rb));
        (r, json!({ "d_star": vec_json(&d), "R_b_d_star": vec_json(&(rb * d)), "angle_to_e3_deg": d.z.clamp(-1.0, 1.0).acos().to_degrees() }))
    })
    .annotate("with r = d⋆ × e3 unnormalised, R_b d⋆ = e3 sin θ + d⋆ cos θ (1 − sin θ): exact only at θ ∈ {0, π/2}; θ_min = π − θ also breaks it for θ > π/2")
}

/// Sec 5.3.1 Rd-maps-dstar-to-fr: R_d = R_w R_b (5.6) is such that f̂_r = R_d d⋆ (printed R_b, R_w).
pub fn sec_5_3_1_rd_maps_dstar_to_fr(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "Sec 5.3.1 Rd-maps-dstar-to-fr",
        "d⋆, w1 = R_r e1, w3 = f̂_r uniform on S²",
        |rng| {
            let (d, w1, w3) = (unit_vector(rng), unit_vector(rng), unit_vector(rng));
            let rd = rw_printed(&w1, &w3) * rb_printed(&d);
            (
                rel((rd * d).as_slice(), w3.as_slice()),
                json!({ "d_star": vec_json(&d), "w1": vec_json(&w1), "w3": vec_json(&w3) }),
            )
        },
    )
}

/// (5.17): the least-squares problem (5.16) against its closed form (5.17), c = (f_r − R F1 F2† τ_r)ᵀ R d⋆ / ‖F1 b̂‖.
pub fn eq_5_17(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "(5.17)",
        "n ~ U{4..8}, F1, F2 3×n N(0,1), b̂ unit in ker F2, R Haar, f_r, τ_r ~ N(0, I3)",
        |rng| {
            let w = wrench_setup(rng);
            let a = w.r * w.f1b();
            let y = w.target();
            let c_ls = a.dot(&y) / a.norm_squared();
            let d = w.d_star();
            let c_closed = y.dot(&(w.r * d)) / w.f1b().norm();
            (rel(&[c_ls], &[c_closed]), w.json())
        },
    )
}

/// Sec 5.3.3 closed-loop-force: R F1 u_r = P⋆ f_r + P⋆⊥ R F1 F2† τ_r (the derivation before (5.19)).
pub fn sec_5_3_3_closed_loop_force(ctx: &AuditContext) -> Outcome {
    identity_on_samples(ctx, "Sec 5.3.3 closed-loop-force", "as (5.17)", |rng| {
        let w = wrench_setup(rng);
        let fc = w.r * w.d_star();
        let p = fc * fc.transpose();
        let lhs = w.r * w.force_of_ur();
        let rhs = p * w.f_r + (Matrix3::identity() - p) * w.r * w.f1_f2pinv_tau();
        (rel(lhs.as_slice(), rhs.as_slice()), w.json())
    })
}

/// (5.19): R F1 u_r = f_r + X + P⋆⊥ R F1 F2† τ_r with X of (5.20) and f_r = ‖f_r‖ R_d d⋆.
pub fn eq_5_19(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "(5.19)",
        "as (5.17), with R_d any rotation taking d⋆ to f̂_r",
        |rng| {
            let w = wrench_setup(rng);
            let d = w.d_star();
            let fr_hat = w.f_r.normalize();
            let rd = Rotation3::rotation_between(&d, &fr_hat)
                .map(|r| r.into_inner())
                .unwrap_or_else(Matrix3::identity);
            let fc = w.r * d;
            let x = (fc * (d.dot(&(rd.transpose() * w.r * d))) - rd * d) * w.f_r.norm();
            let p = fc * fc.transpose();
            let lhs = w.r * w.force_of_ur();
            let rhs = w.f_r + x + (Matrix3::identity() - p) * w.r * w.f1_f2pinv_tau();
            (rel(lhs.as_slice(), rhs.as_slice()), w.json())
        },
    )
}

struct Wrench {
    f1: DMatrix<f64>,
    f2: DMatrix<f64>,
    b: DVector<f64>,
    r: Matrix3<f64>,
    f_r: Vector3<f64>,
    tau: Vector3<f64>,
}

impl Wrench {
    fn f1b(&self) -> Vector3<f64> {
        let v = &self.f1 * &self.b;
        Vector3::new(v[0], v[1], v[2])
    }
    fn d_star(&self) -> Vector3<f64> {
        self.f1b().normalize()
    }
    fn pinv2(&self) -> DMatrix<f64> {
        self.f2
            .clone()
            .pseudo_inverse(1e-12)
            .unwrap_or_else(|_| DMatrix::zeros(self.f2.ncols(), 3))
    }
    fn f1_f2pinv_tau(&self) -> Vector3<f64> {
        let v = &self.f1 * (self.pinv2() * DVector::from_column_slice(self.tau.as_slice()));
        Vector3::new(v[0], v[1], v[2])
    }
    /// y = f_r − R F1 F2† τ_r.
    fn target(&self) -> Vector3<f64> {
        self.f_r - self.r * self.f1_f2pinv_tau()
    }
    /// F1 u_r with u_r = F2† τ_r + b̂ c, c from (5.17).
    fn force_of_ur(&self) -> Vector3<f64> {
        let c = self.target().dot(&(self.r * self.d_star())) / self.f1b().norm();
        let u = self.pinv2() * DVector::from_column_slice(self.tau.as_slice()) + &self.b * c;
        let v = &self.f1 * u;
        Vector3::new(v[0], v[1], v[2])
    }
    fn json(&self) -> serde_json::Value {
        json!({ "F1": dmat_json(&self.f1), "F2": dmat_json(&self.f2), "b_hat": self.b.as_slice(), "R": mat_json(&self.r), "f_r": vec_json(&self.f_r), "tau_r": vec_json(&self.tau) })
    }
}

fn wrench_setup(rng: &mut ChaCha8Rng) -> Wrench {
    let n = rng.random_range(4..=8);
    let f1 = DMatrix::from_fn(3, n, |_, _| normal(rng));
    let f2 = DMatrix::from_fn(3, n, |_, _| normal(rng));
    let pinv = f2
        .clone()
        .pseudo_inverse(1e-12)
        .unwrap_or_else(|_| DMatrix::zeros(n, 3));
    let g = DVector::from_fn(n, |_, _| normal(rng));
    let b = ((DMatrix::identity(n, n) - &pinv * &f2) * g).normalize();
    Wrench {
        f1,
        f2,
        b,
        r: rotation(rng).into_inner(),
        f_r: vector(rng, 10.0),
        tau: vector(rng, 1.0),
    }
}

/// (6.5): ḟ_r = −K_p v − K_v v̇ with m v̇ = −K_p e_p − K_v v + X + S expands to
/// (k_v k_p/m) e_p + (k_v²/m − k_p) v − (k_v/m) X − (k_v/m) S.
pub fn eq_6_5(ctx: &AuditContext) -> Outcome {
    let (kp, kv, m) = (ctx.gains.kp, ctx.gains.kv, ctx.platform.mass);
    identity_on_samples(
        ctx,
        "(6.5)",
        "e_p, v, X, S ~ N(0, I3) (S the spurious-force term)",
        |rng| {
            let (ep, v, x, sp) = (
                vector(rng, 1.0),
                vector(rng, 1.0),
                vector(rng, 1.0),
                vector(rng, 1.0),
            );
            let vdot = (-ep * kp - v * kv + x + sp) / m;
            let lhs = -v * kp - vdot * kv;
            let rhs = ep * (kv * kp / m) + v * (kv * kv / m - kp) - x * (kv / m) - sp * (kv / m);
            (
                rel(lhs.as_slice(), rhs.as_slice()),
                json!({ "e_p": vec_json(&ep), "v": vec_json(&v) }),
            )
        },
    )
}

/// (6.20): V̇2 = ωᵀJω̇ + k_R Ψ̇ + c2(e_Rᵀω + e_Rᵀω̇) as printed, against d/dt of (6.17), whose last
/// term is c2(ė_Rᵀω + e_Rᵀω̇); (6.22) uses the dotted reading (its c2 ωᵀCω term).
pub fn eq_6_20(ctx: &AuditContext) -> Outcome {
    let n = ctx.budget.max(1);
    let mut rng = ctx.rng("(6.20)");
    let (mut printed_fails, mut dotted_worst, mut example) = (0usize, 0.0f64, None);
    for _ in 0..n {
        let rd = rotation(&mut rng).into_inner();
        let r = rd * rotation_up_to(&mut rng, angle_for_psi(1.0)).into_inner();
        let (w, wd, wdot) = (
            vector(&mut rng, 1.0),
            vector(&mut rng, 1.0),
            vector(&mut rng, 1.0),
        );
        let e_r = attitude_error(&r, &rd);
        let e_w = w - r.transpose() * rd * wd;
        let e_r_dot = c_matrix(&r, &rd) * e_w; // (C.3), itself verified under its label
        let truth = e_r_dot.dot(&w) + e_r.dot(&wdot);
        let printed = e_r.dot(&w) + e_r.dot(&wdot);
        let dotted = e_r_dot.dot(&w) + e_r.dot(&wdot);
        dotted_worst = dotted_worst.max(rel(&[dotted], &[truth]));
        if rel(&[printed], &[truth]) > 1e-6 {
            printed_fails += 1;
            example.get_or_insert(json!({ "R": mat_json(&r), "R_d": mat_json(&rd), "omega": vec_json(&w), "omega_d": vec_json(&wd), "omega_dot": vec_json(&wdot), "printed": printed, "true_derivative": truth }));
        }
    }
    let evidence = json!({
        "samples": n, "sampler": "R_d Haar, Ψ ≤ 1, ω, ω_d, ω̇ ~ N(0, I3)",
        "printed_reading": { "term": "c2(e_Rᵀω + e_Rᵀω̇)", "samples_differing_from_d/dt": printed_fails, "example": example },
        "dotted_reading": { "term": "c2(ė_Rᵀω + e_Rᵀω̇)", "max_relative_residual": dotted_worst, "used_by": "(6.22)" },
    });
    if printed_fails > 0 && dotted_worst <= 1e-9 {
        Outcome::inconsistent(
            format!(
                "printed (6.20) has e_Rᵀω where d/dt(c2 e_Rᵀω) needs ė_Rᵀω (differs at {printed_fails} of {n} samples); (6.22) follows the dotted reading, which matches d/dt exactly"
            ),
            evidence,
        )
    } else if printed_fails == 0 {
        Outcome::verified("the printed (6.20) matches d/dt of (6.17)", evidence)
    } else {
        Outcome::violated(
            "neither reading of (6.20) matches d/dt of (6.17)",
            evidence.clone(),
            evidence,
        )
    }
}

/// f_r of (5.4) with isotropic gains (Remark 3).
fn f_r(ctx: &AuditContext, ep: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    -ep * ctx.gains.kp - v * ctx.gains.kv + Vector3::z() * ctx.platform.mass * ctx.platform.gravity
}

/// Sec 6.3.1 fr-norm-bound: ‖f_r‖ ≤ k_p‖e_p‖ + k_v‖v‖ + mg.
pub fn sec_6_3_1_fr_norm_bound(ctx: &AuditContext) -> Outcome {
    inequality_on_samples(
        ctx,
        "Sec 6.3.1 fr-norm-bound",
        "e_p, v ~ N(0, 10² I3)",
        |rng| {
            let (ep, v) = (vector(rng, 10.0), vector(rng, 10.0));
            let mg = ctx.platform.mass * ctx.platform.gravity;
            (
                f_r(ctx, &ep, &v).norm(),
                ctx.gains.kp * ep.norm() + ctx.gains.kv * v.norm() + mg,
                json!({ "e_p": vec_json(&ep), "v": vec_json(&v) }),
            )
        },
    )
}

/// App D fr-min-mg-premise: "assuming ‖f_r‖ ≥ f_r^min := mg" — not implied by 𝒟 (6.12): e_p = (0, 0, e_p^max/2), v = 0,
/// R = R_d, ω = 0 is in 𝒟 and has ‖f_r‖ = mg − k_p e_p^max/2.
pub fn app_d_fr_min_mg_premise(ctx: &AuditContext) -> Outcome {
    let mg = ctx.platform.mass * ctx.platform.gravity;
    let ep = Vector3::new(0.0, 0.0, 0.5 * ctx.params.ep_max);
    let v = Vector3::zeros();
    let f = f_r(ctx, &ep, &v).norm();
    let evidence = json!({ "region": "𝒟 of (6.12): ‖e_p‖ < e_p^max, Ψ < 1, ‖ω‖ < ω^max (v unconstrained)", "e_p_max": ctx.params.ep_max, "mg": mg });
    if f < mg {
        // Verdict rule 3: an explicit assumption ("assuming ‖f_r‖ ≥ mg") is not violated by a
        // state that breaks it; the finding is that nothing discharges it on 𝒟.
        Outcome::undischarged(
            format!(
                "explicit assumption of App. D, undischarged: Prop 6.1 does not state it and 𝒟 does not imply it — at e_p = (0, 0, {:.3}), v = 0 (in 𝒟), ‖f_r‖ = {f:.4} < mg = {mg:.4}; (D.11), (6.36), (6.37), (6.40) rest on it",
                ep.z
            ),
            evidence,
            json!({ "e_p": vec_json(&ep), "v": vec_json(&v), "R": "R_d", "omega": [0.0, 0.0, 0.0], "f_r_norm": f, "mg": mg }),
        )
    } else {
        Outcome::holds_on_samples("‖f_r‖ ≥ mg at the probe point", evidence)
    }
}

/// App D heading-delta-premise: |r̂1ᵀ f̂_r| ≤ δ < 1 for all t — an extra premise: 𝒟 does not bound v, and v = (−V, 0, 0)
/// drives f̂_r towards the heading r̂1 = R_r e1 = e1 (Sec. 7.3).
pub fn app_d_heading_delta_premise(ctx: &AuditContext) -> Outcome {
    let r1 = Vector3::x();
    let mg = ctx.platform.mass * ctx.platform.gravity;
    // The smallest speed along −r̂1 for which the projection exceeds δ, doubled.
    let delta = ctx.params.delta;
    let speed = 2.0 * mg * delta / (ctx.gains.kv * (1.0 - delta * delta).sqrt()).max(1e-12);
    let v = Vector3::new(-speed.max(1e-3), 0.0, 0.0);
    let f = f_r(ctx, &Vector3::zeros(), &v);
    let proj = r1.dot(&f.normalize()).abs();
    let evidence = json!({ "delta": delta, "heading": vec_json(&r1), "region": "𝒟 of (6.12) places no bound on v" });
    if proj > delta {
        // Verdict rule 3, as for the ‖f_r‖ ≥ mg premise.
        Outcome::undischarged(
            format!(
                "explicit assumption of App. D, undischarged: Prop 6.1 does not state it and 𝒟 does not imply it — e_p = 0, R = R_d, ω = 0, v = ({:.3}, 0, 0) is in 𝒟 and gives |r̂1ᵀf̂_r| = {proj:.4} > δ = {delta}; (D.8), (D.9), (D.11), (6.36) rest on it",
                v.x
            ),
            evidence,
            json!({ "e_p": [0.0, 0.0, 0.0], "v": vec_json(&v), "f_r": vec_json(&f), "projection": proj }),
        )
    } else {
        Outcome::holds_on_samples("the probe point satisfies the premise", evidence)
    }
}

/// (D.4): with ẇ3 = ω_w × w3, ω_w = w3 × ẇ3 + (w3ᵀω_w) w3.
pub fn eq_d_4(ctx: &AuditContext) -> Outcome {
    identity_on_samples(ctx, "(D.4)", "w3 uniform on S², ω_w ~ N(0, I3)", |rng| {
        let (w3, ww) = (unit_vector(rng), vector(rng, 1.0));
        let w3dot = ww.cross(&w3);
        let rhs = w3.cross(&w3dot) + w3 * w3.dot(&ww);
        (
            rel(ww.as_slice(), rhs.as_slice()),
            json!({ "w3": vec_json(&w3), "omega_w": vec_json(&ww) }),
        )
    })
}

/// (D.10): d/dt (f/‖f‖) = (I − f̂f̂ᵀ) ḟ / ‖f‖, checked with forward-mode dual numbers.
pub fn eq_d_10(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "(D.10)",
        "f ~ N(0, 10² I3), ḟ ~ N(0, I3); derivative by num-dual",
        |rng| {
            let (f, fdot) = (vector(rng, 10.0), vector(rng, 1.0));
            let x: Vec<Dual64> = (0..3).map(|i| Dual64::new(f[i], fdot[i])).collect();
            let norm = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
            let dual: Vec<f64> = x.iter().map(|xi| (*xi / norm).eps).collect();
            let fh = f.normalize();
            let printed = (Matrix3::identity() - fh * fh.transpose()) * fdot / f.norm();
            (
                rel(&dual, printed.as_slice()),
                json!({ "f": vec_json(&f), "f_dot": vec_json(&fdot) }),
            )
        },
    )
}

/// Sec 5.4 spurious-iff-tau-zero: P⋆⊥ R F1 F2† τ̃_r = 0 ⇔ τ̃_r → 0 — the "⇒" fails: P⋆⊥ has rank 2, so P⋆⊥ R F1 F2† has a
/// non-trivial kernel (computed on the printed (7.3), R = I, d⋆ = e3).
pub fn sec_5_4_spurious_iff_tau_zero(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let f = super::rank::printed_f_7_3();
    let (f1, f2) = (f.rows(0, 3).into_owned(), f.rows(3, 3).into_owned());
    let m = {
        let p = DMatrix::from_fn(3, 3, |i, j| {
            f64::from(u8::from(i == j)) - if i == 2 && j == 2 { 1.0 } else { 0.0 }
        });
        p * &f1
            * f2.pseudo_inverse(1e-12)
                .unwrap_or_else(|_| DMatrix::zeros(4, 3))
    };
    let svd = m.clone().svd(false, true);
    let vt = svd.v_t.unwrap_or_else(|| DMatrix::zeros(3, 3));
    let (k, smin) = svd
        .singular_values
        .iter()
        .enumerate()
        .fold(
            (0, f64::INFINITY),
            |a, (i, s)| if *s < a.1 { (i, *s) } else { a },
        );
    let tau = vt.row(k).transpose();
    let spurious = &m * &tau;
    let evidence = json!({ "source": "printed (7.3), R = I, d⋆ = e3", "singular_values_P_perp_F1_F2pinv": svd.singular_values.as_slice() });
    if spurious.norm() < 1e-12 && smin < 1e-12 {
        Outcome::violated(
            "'⇐' holds, '⇒' fails: P⋆⊥ R F1 F2† has rank ≤ 2, so a non-zero τ̃_r produces no spurious force",
            evidence,
            json!({ "tau": tau.as_slice(), "spurious_force": spurious.as_slice(), "R": "I", "d_star": [0.0, 0.0, 1.0] }),
        )
    } else {
        Outcome::verified("P⋆⊥ R F1 F2† is injective here", evidence)
    }
}

/// Sec 6.1 D-a-subset-D: 𝒟_a ⊂ 𝒟 (6.14). True by the set-builder ("∈ 𝒟 : …"); inside L1 the condition
/// ‖e_R(0)‖ < e_R^max is equivalent to Ψ(0) < ψ; on its own it admits Ψ(0) ≈ 2.
pub fn sec_6_1_d_a_subset_d(ctx: &AuditContext) -> Outcome {
    let er_max = ctx.er_max();
    let psi_bound = ctx.params.psi;
    let mut rng = ctx.rng("Sec 6.1 D-a-subset-D");
    let n = ctx.budget.max(1);
    let mut mismatches = 0usize;
    for _ in 0..n {
        let rd = rotation(&mut rng).into_inner();
        let r = rd * rotation_up_to(&mut rng, angle_for_psi(1.0)).into_inner();
        let p = psi(&r, &rd);
        if p < 1.0 && ((attitude_error(&r, &rd).norm() < er_max) != (p < psi_bound)) {
            mismatches += 1;
        }
    }
    let eps: f64 = 0.01;
    let r = Rotation3::from_axis_angle(
        &Unit::new_normalize(Vector3::new(1.0, 2.0, 3.0)),
        std::f64::consts::PI - eps,
    )
    .into_inner();
    let outside = json!({ "R": mat_json(&r), "R_d": "I", "Psi": psi(&r, &Matrix3::identity()), "e_R_norm": attitude_error(&r, &Matrix3::identity()).norm(), "e_R_max": er_max });
    let evidence = json!({
        "inside_L1": { "samples": n, "sampler": "R_d Haar, Ψ ≤ 1", "mismatches_between_eR_lt_eRmax_and_Psi_lt_psi": mismatches },
        "e_R_condition_alone_admits": outside,
        "note": "the invariance of 𝒟 (trajectories from 𝒟_a staying in 𝒟) is assumed, not shown: see (6.7), (6.50)",
    });
    if mismatches == 0 {
        Outcome::verified(
            format!(
                "𝒟_a ⊂ 𝒟 by its set-builder, and inside L1 ‖e_R(0)‖ < e_R^max ⇔ Ψ(0) < ψ ({n} samples); without '∈ 𝒟' the e_R condition admits Ψ(0) = {:.4}",
                psi(&r, &Matrix3::identity())
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!("inside L1, ‖e_R‖ < e_R^max and Ψ < ψ disagree at {mismatches} samples"),
            evidence.clone(),
            evidence,
        )
    }
}

/// Sec 6.4.2 projection-positive-namely-psi: "the projection of f_r along the preferential direction has to be positive, namely
/// Ψ ≤ ψ < 1": Ψ < 1 implies (R d⋆)ᵀ(R_d d⋆) > 0 but not conversely.
pub fn sec_6_4_2_projection_positive_namely_psi(ctx: &AuditContext) -> Outcome {
    let implication = inequality_on_samples(
        ctx,
        "Sec 6.4.2 projection-positive-namely-psi",
        "R_d Haar, Ψ(R, R_d) < 1, d⋆ on S²",
        |rng| {
            let rd = rotation(rng).into_inner();
            let r = rd * rotation_up_to(rng, angle_for_psi(1.0) * (1.0 - 1e-9)).into_inner();
            let d = unit_vector(rng);
            (
                0.0,
                (r * d).dot(&(rd * d)),
                json!({ "R": mat_json(&r), "R_d": mat_json(&rd), "d_star": vec_json(&d) }),
            )
        },
    );
    let d = Vector3::z();
    let r = Rotation3::from_axis_angle(&Unit::new_normalize(d), 2.0).into_inner();
    let p = psi(&r, &Matrix3::identity());
    let proj = (r * d).dot(&d);
    if implication.verdict == crate::judge::Verdict::Violated {
        return implication;
    }
    Outcome::violated(
        format!(
            "Ψ < 1 ⇒ positive projection ({}), but not conversely: a 2 rad rotation about d⋆ has projection {proj:.1} and Ψ = {p:.3} > 1; (6.50) is stronger than the requirement it is introduced for",
            implication.summary
        ),
        json!({ "implication": implication.evidence }),
        json!({ "R": mat_json(&r), "R_d": "I", "d_star": vec_json(&d), "Psi": p, "projection": proj }),
    )
}

/// The two sides of the Sec. 6.3.1 step at ‖e_p‖ = `a`, ‖v‖ = `b`, ‖e_R‖ = `e`, ‖ω‖ = `w`: the first
/// unnumbered bound on V̇1 and the second, hand-expanded after substituting e_R^max, e_p^max and
/// β = λ_max(J) ω^max.
fn v1_sides(ctx: &AuditContext, a: f64, b: f64, e: f64, w: f64, c1: f64, gamma: f64) -> (f64, f64) {
    let (m, g) = (ctx.platform.mass, ctx.platform.gravity);
    let (kp, kv, kr, kw) = (ctx.gains.kp, ctx.gains.kv, ctx.gains.kr, ctx.gains.kw);
    let (_, jmax) = ctx.inertia_extremes();
    let (ermax, epmax, wmax) = (ctx.er_max(), ctx.params.ep_max, ctx.params.omega_max);
    let beta = jmax * wmax;
    let before = -(kv - c1) * b * b - c1 * kp / m * a * a
        + c1 * kv / m * a * b
        + (c1 / m * a + b) * gamma * ((beta + kw) * w + kr * e)
        + (c1 / m * a + b) * (kp * a + kv * b + m * g) * e;
    let after = -(kv * (1.0 - ermax) - c1) * b * b + c1 * kv / m * (1.0 + ermax) * a * b
        - c1 * kp / m * (1.0 - ermax) * a * a
        + c1 * (g + gamma * kr / m) * a * e
        + kp * epmax * b * e
        + (m * g + gamma * kr) * b * e
        + c1 * gamma / m * (beta + kw) * a * w
        + gamma * (beta + kw) * b * w;
    (before, after)
}

/// Sec 6.3.1 v1-bound-after-emax: the step from the first to the second unnumbered bound on V̇1 (using ‖e_R‖ ≤ e_R^max and
/// ‖e_p‖ ≤ e_p^max) never decreases the right-hand side.
pub fn sec_6_3_1_v1_bound_after_emax(ctx: &AuditContext) -> Outcome {
    let kv = ctx.gains.kv;
    let (ermax, epmax, wmax) = (ctx.er_max(), ctx.params.ep_max, ctx.params.omega_max);
    let gamma_note = "γ ~ 10^U(−2,1) (its value does not matter for this step)";
    inequality_on_samples(
        ctx,
        "Sec 6.3.1 v1-bound-after-emax",
        &format!(
            "‖e_p‖ ~ U[0, e_p^max], ‖v‖ ~ |N(0, 10²)|, ‖e_R‖ ~ U[0, e_R^max] (one draw in four at (e_p^max, e_R^max)), ‖ω‖ ~ U[0, ω^max], c1 ~ U[0, k_v(1 − e_R^max)); {gamma_note}"
        ),
        |rng| {
            // One draw in four sits at the tight end (‖e_R‖ = e_R^max, ‖e_p‖ = e_p^max), where the step is an
            // equality: a wrong term on either side shows there, while interior draws have slack to hide it.
            let tight = rng.random_range(0..4) == 0;
            let a = if tight {
                epmax
            } else {
                epmax * rng.random::<f64>()
            };
            let b = (10.0 * normal(rng)).abs();
            let e = if tight {
                ermax
            } else {
                ermax * rng.random::<f64>()
            };
            let w = wmax * rng.random::<f64>();
            let c1 = kv * (1.0 - ermax) * rng.random::<f64>();
            let gamma = 10f64.powf(3.0 * rng.random::<f64>() - 2.0);
            let (before, after) = v1_sides(ctx, a, b, e, w, c1, gamma);
            (
                before,
                after,
                json!({ "e_p": a, "v": b, "e_R": e, "omega": w, "c1": c1, "gamma": gamma }),
            )
        },
    )
}

/// App. E (end): sqrt(λ_min(J) k_R) < sqrt(λ_max(J) k_R · 2/(2 − ψ)) for every k_R > 0 and ψ ∈ (0, 1).
pub fn sqrt_comparison(ctx: &AuditContext) -> Outcome {
    inequality_on_samples(
        ctx,
        "App E sqrt-comparison",
        "J the platform's or random SPD, k_R ~ 10^U(−2,2), ψ ~ U(0, 1)",
        |rng| {
            let j = if rng.random::<bool>() {
                ctx.platform.inertia
            } else {
                super::sample::spd(rng)
            };
            let e = nalgebra::SymmetricEigen::new(j).eigenvalues;
            let kr = 10f64.powf(4.0 * rng.random::<f64>() - 2.0);
            let ps = 1.0 - rng.random::<f64>() * (1.0 - 1e-6);
            // Strict: compare with a margin so that equality counts as failure.
            let lhs = (e.min() * kr).sqrt();
            let rhs = (e.max() * kr * 2.0 / (2.0 - ps)).sqrt();
            (
                lhs * (1.0 + 1e-12),
                rhs,
                json!({ "J": mat_json(&j), "k_R": kr, "psi": ps }),
            )
        },
    )
}

/// Sec 7.3.2 heading-projection-vs-delta: the reported projection of f̂_r on the heading (≈ 0.6, Fig. 7.16) against the δ of (D.8)
/// with which the gains were admitted.
pub fn sec_7_3_2_heading_projection_vs_delta(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let (reported, delta) = (0.6, ctx.params.delta);
    let evidence = json!({ "reported_peak_projection": reported, "delta": delta, "source_of_delta": "the audit's analysis parameters (by default the δ that, with the printed W2 (6.41), reproduces the printed c2 interval; see Sec 7.2 delta-omega-unstated)" });
    if reported > delta {
        Outcome::violated(
            format!(
                "the manoeuvre reports |r̂1ᵀf̂_r| ≈ {reported} while the analysis that admitted the gains assumes |r̂1ᵀf̂_r| ≤ δ = {delta} (D.8)"
            ),
            evidence,
            json!({ "projection": reported, "delta": delta }),
        )
    } else {
        Outcome::holds_on_samples("the reported projection stays below δ", evidence)
    }
}

/// Sec 7.3.3 psi0-within-design-psi: Ψ(0) of the reorienting manoeuvre against the ψ for which c1^max was computed.
pub fn sec_7_3_3_psi0_within_design_psi(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let r0 = Rotation3::from_axis_angle(&Vector3::x_axis(), 89f64.to_radians()).into_inner();
    let p0 = psi(&r0, &Matrix3::identity());
    let design = ctx.params.psi;
    let evidence = json!({ "Psi0": p0, "design_psi": design, "note": "ψ = 0.1 is the value that reproduces c1^max = 0.346885 (Sec 7.2 c1-max)" });
    if p0 > design {
        Outcome::violated(
            format!(
                "Ψ(0) = {p0:.4} > ψ = {design}: the manoeuvre starts outside {{Ψ ≤ ψ}}, the region for which (6.8) gave c1^max, so Prop 6.1 as applied does not cover it"
            ),
            evidence,
            json!({ "R0": mat_json(&r0), "R_d0": "I", "Psi0": p0, "psi": design }),
        )
    } else {
        Outcome::holds_on_samples("Ψ(0) ≤ ψ", evidence)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(300)
    }

    /// App. D's heading premise: the probe speed is twice the speed at which |r̂1ᵀf̂_r| reaches δ
    /// (k_v V = mg δ/√(1 − δ²)), so at half the probe's speed the projection is δ exactly, for any δ.
    #[test]
    fn app_d_heading_probe_is_twice_the_threshold_speed() {
        for delta in [0.3, 0.5, 0.9] {
            let mut c = ctx();
            c.params.delta = delta;
            let o = app_d_heading_delta_premise(&c);
            assert_eq!(o.verdict, Verdict::Undischarged, "{}", o.summary);
            let vx = o.counterexample.as_ref().unwrap()["v"][0].as_f64().unwrap();
            let f = f_r(&c, &Vector3::zeros(), &Vector3::new(vx / 2.0, 0.0, 0.0));
            let proj = f.normalize().x.abs();
            assert!((proj - delta).abs() < 1e-12, "δ = {delta}: {proj}");
        }
    }

    /// The step substitutes ‖e_R‖ ≤ e_R^max and ‖e_p‖ ≤ e_p^max and nothing else, so at the tight end the two
    /// hand-expanded sides agree for every ‖v‖, ‖ω‖, c1, γ: this pins every term of both expansions, including
    /// the ones whose error would only make the sampled inequality easier.
    #[test]
    fn v1_step_is_an_equality_at_the_tight_end() {
        let mut c = ctx();
        let mut rng = c.rng("v1-tight-test");
        for i in 0..200 {
            // e_p^max = 1 in the thesis parameters would hide a k_p e_p^max ↔ k_p / e_p^max slip.
            c.params.ep_max = [1.0, 2.5, 0.3][i % 3];
            let (ermax, epmax) = (c.er_max(), c.params.ep_max);
            let b = 10.0 * rng.random::<f64>();
            let w = c.params.omega_max * rng.random::<f64>();
            let c1 = c.gains.kv * (1.0 - ermax) * rng.random::<f64>();
            let gamma = 10f64.powf(3.0 * rng.random::<f64>() - 2.0);
            let (before, after) = v1_sides(&c, epmax, b, ermax, w, c1, gamma);
            let scale = 1f64.max(before.abs());
            assert!(
                (after - before).abs() <= 1e-12 * scale,
                "{before} vs {after} at v = {b}, c1 = {c1}"
            );
        }
    }

    #[test]
    fn at_the_thesis_d_star_the_printed_rb_is_the_identity() {
        assert!((rb_printed(&Vector3::z()) - Matrix3::identity()).norm() < 1e-15);
        // Normalising the axis and using θ (not θ_min) repairs it.
        let d = Vector3::new(0.3, -0.5, -0.8).normalize();
        let axis = Unit::new_normalize(d.cross(&Vector3::z()));
        let fixed = Rotation3::from_axis_angle(&axis, d.z.acos());
        assert!((fixed * d - Vector3::z()).norm() < 1e-12);
    }

    #[test]
    fn negative_controls_are_flagged() {
        let c = ctx();
        let mut big_psi = c.clone();
        big_psi.params.psi = 0.99;
        assert_eq!(
            sec_7_3_3_psi0_within_design_psi(&big_psi).verdict,
            Verdict::HoldsOnSamples,
            "Ψ(0) ≈ 0.98 is inside ψ = 0.99"
        );
        let mut wide = c.clone();
        wide.params.delta = 0.9;
        assert_eq!(
            sec_7_3_2_heading_projection_vs_delta(&wide).verdict,
            Verdict::HoldsOnSamples
        );
    }
}
