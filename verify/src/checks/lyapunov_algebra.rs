//! The scalar inequalities of the Lyapunov analysis that need only linear algebra:
//! (6.23)–(6.25), (6.31)–(6.35), (6.43), (6.44), (6.47)–(6.54), (6.57), Remark 4 and Sec. 6.5.
//!
//! V1, V2 are evaluated from (6.16)–(6.17) as printed. Points are drawn with e_p, v, ω ~ N(0, I3),
//! R_d Haar and R_dᵀR by an angle with Ψ ≤ ψ (ψ from the analysis parameters); the slack
//! parameters c1, c2 are drawn in [0, sqrt(m k_p)) and [0, sqrt(λ_min(J) k_R)), where M11 and M21
//! are positive definite ((E.1), (E.3)).

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use super::attitude::{attitude_error, psi};
use super::sample::{angle_for_psi, mat_json, rotation, rotation_up_to, vec_json, vector};
use super::{identity_on_samples, inequality_on_samples, rel};
use crate::judge::{AuditContext, Outcome};

/// One point of the error state with the constants the bounds use.
struct Point {
    ep: Vector3<f64>,
    v: Vector3<f64>,
    r: Matrix3<f64>,
    rd: Matrix3<f64>,
    w: Vector3<f64>,
    c1: f64,
    c2: f64,
}

impl Point {
    fn draw(ctx: &AuditContext, rng: &mut ChaCha8Rng, psi_max: f64) -> Point {
        let (m, kp, kr) = (ctx.platform.mass, ctx.gains.kp, ctx.gains.kr);
        let (jmin, _) = ctx.inertia_extremes();
        let rd = rotation(rng).into_inner();
        Point {
            ep: vector(rng, 1.0),
            v: vector(rng, 1.0),
            r: rd * rotation_up_to(rng, angle_for_psi(psi_max)).into_inner(),
            rd,
            w: vector(rng, 1.0),
            c1: (m * kp).sqrt() * rng.random::<f64>(),
            c2: (jmin * kr).sqrt() * rng.random::<f64>(),
        }
    }

    fn z1(&self) -> Vector2<f64> {
        Vector2::new(self.ep.norm(), self.v.norm())
    }

    fn z2(&self) -> Vector2<f64> {
        Vector2::new(attitude_error(&self.r, &self.rd).norm(), self.w.norm())
    }

    fn json(&self) -> Value {
        json!({
            "e_p": vec_json(&self.ep), "v": vec_json(&self.v), "R": mat_json(&self.r), "R_d": mat_json(&self.rd),
            "omega": vec_json(&self.w), "c1": self.c1, "c2": self.c2, "Psi": psi(&self.r, &self.rd),
        })
    }
}

/// V1 of (6.16).
fn v1(ctx: &AuditContext, p: &Point) -> f64 {
    0.5 * ctx.platform.mass * p.v.norm_squared()
        + 0.5 * ctx.gains.kp * p.ep.norm_squared()
        + p.c1 * p.ep.dot(&p.v)
}

/// V2 of (6.17).
fn v2(ctx: &AuditContext, p: &Point) -> f64 {
    0.5 * p.w.dot(&(ctx.platform.inertia * p.w))
        + ctx.gains.kr * psi(&p.r, &p.rd)
        + p.c2 * attitude_error(&p.r, &p.rd).dot(&p.w)
}

fn m11(ctx: &AuditContext, c1: f64) -> Matrix2<f64> {
    Matrix2::new(ctx.gains.kp, -c1, -c1, ctx.platform.mass)
}
fn m21(ctx: &AuditContext, c2: f64) -> Matrix2<f64> {
    Matrix2::new(ctx.gains.kr, -c2, -c2, ctx.inertia_extremes().0)
}

fn quad(m: &Matrix2<f64>, z: &Vector2<f64>) -> f64 {
    z.dot(&(m * z))
}

fn eig2(m: &Matrix2<f64>) -> (f64, f64) {
    let e = nalgebra::SymmetricEigen::new(*m).eigenvalues;
    (e.min(), e.max())
}

const STATE: &str = "e_p, v, ω ~ N(0, I3); R_d Haar, Ψ(R, R_d) ≤ ψ; c1 ~ U[0, sqrt(m k_p)), c2 ~ U[0, sqrt(λ_min(J) k_R))";

/// (6.43): summing (6.28) and (6.40) gives −z1ᵀW1z1 + z1ᵀ(W12 + W21)z2 − z2ᵀW2z2 (the combining step
/// on random 2×2 matrices; the two bounds themselves are separate claims).
pub fn eq_6_43(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "(6.43)",
        "W1, W12, W2, W21 with N(0,1) entries, z1, z2 with |N(0,1)| entries",
        |rng| {
            let m = |rng: &mut ChaCha8Rng| Matrix2::from_fn(|_, _| super::sample::normal(rng));
            let (w1, w12, w2, w21) = (m(rng), m(rng), m(rng), m(rng));
            let z = |rng: &mut ChaCha8Rng| {
                Vector2::new(
                    super::sample::normal(rng).abs(),
                    super::sample::normal(rng).abs(),
                )
            };
            let (z1, z2) = (z(rng), z(rng));
            let separate =
                (-quad(&w1, &z1) + z1.dot(&(w12 * z2))) + (-quad(&w2, &z2) + z1.dot(&(w21 * z2)));
            let combined = -quad(&w1, &z1) + z1.dot(&((w12 + w21) * z2)) - quad(&w2, &z2);
            (
                rel(&[separate], &[combined]),
                json!({ "z1": [z1.x, z1.y], "z2": [z2.x, z2.y] }),
            )
        },
    )
}

/// Remark 4: e_R^max = sqrt(ψ(2 − ψ)) is attained (at Ψ = ψ), so it is the maximum of ‖e_R‖ on {Ψ ≤ ψ}.
pub fn remark_4(ctx: &AuditContext) -> Outcome {
    let er_max = ctx.er_max();
    let angle = angle_for_psi(ctx.params.psi);
    identity_on_samples(
        ctx,
        "Remark 4",
        &format!(
            "R_d Haar, R_dᵀR by the angle {angle:.6} where Ψ = ψ = {}",
            ctx.params.psi
        ),
        |rng| {
            let rd = rotation(rng).into_inner();
            let r = rd * super::sample::rotation_by(rng, angle).into_inner();
            let e = attitude_error(&r, &rd).norm();
            (
                rel(&[e], &[er_max]),
                json!({ "R": mat_json(&r), "R_d": mat_json(&rd), "e_R_max": er_max }),
            )
        },
    )
}

/// Sec. 6.5: λ_min(M11)‖z1‖² + λ_min(M21)‖z2‖² ≤ V (the ½ of (6.57) is dropped).
///
/// Sampled, and then a constructed point: e_p and v antiparallel with (‖e_p‖, ‖v‖) the eigenvector
/// of λ_min(M11), R = R_d, ω = 0, where V = ½ λ_min(M11)‖z1‖² < λ_min(M11)‖z1‖².
pub fn v_lower_bound(ctx: &AuditContext) -> Outcome {
    v_lower_bound_with(ctx, 1.0)
}

/// The Sec. 6.5 lower bound with the factor in front supplied (½ is what (6.57) supports).
pub fn v_lower_bound_with(ctx: &AuditContext, factor: f64) -> Outcome {
    let sampled = inequality_on_samples(ctx, "Sec 6.5 v-lower-bound", STATE, |rng| {
        let p = Point::draw(ctx, rng, ctx.params.psi);
        let (z1, z2) = (p.z1(), p.z2());
        let lower = factor
            * (eig2(&m11(ctx, p.c1)).0 * z1.norm_squared()
                + eig2(&m21(ctx, p.c2)).0 * z2.norm_squared());
        (lower, v1(ctx, &p) + v2(ctx, &p), p.json())
    });
    let c1 = 0.5 * (ctx.platform.mass * ctx.gains.kp).sqrt();
    let m = m11(ctx, c1);
    let eig = nalgebra::SymmetricEigen::new(m);
    let k = if eig.eigenvalues[0] <= eig.eigenvalues[1] {
        0
    } else {
        1
    };
    let u = eig.eigenvectors.column(k).map(f64::abs); // M11 has a negative off-diagonal: the λ_min eigenvector has entries of one sign
    let dir = Vector3::x();
    let p = Point {
        ep: dir * u[0],
        v: -dir * u[1],
        r: Matrix3::identity(),
        rd: Matrix3::identity(),
        w: Vector3::zeros(),
        c1,
        c2: 0.0,
    };
    let v = v1(ctx, &p) + v2(ctx, &p);
    let lower = factor * eig.eigenvalues[k] * p.z1().norm_squared();
    let constructed = json!({ "point": p.json(), "V": v, "claimed_lower_bound": lower, "lambda_min_M11": eig.eigenvalues[k] });
    if lower > v * (1.0 + 1e-12) {
        Outcome::violated(
            format!(
                "V = {v:.4} < claimed lower bound {lower:.4} at e_p = −v along the λ_min(M11) eigenvector (ω = 0, R = R_d); (6.57) supports only half the bound"
            ),
            json!({ "sampled": { "verdict": sampled.verdict, "summary": sampled.summary, "evidence": sampled.evidence } }),
            constructed,
        )
    } else if sampled.verdict == crate::judge::Verdict::Violated {
        Outcome {
            summary: format!("sampled: {}", sampled.summary),
            ..sampled
        }
    } else {
        Outcome::holds_on_samples(
            format!(
                "{}; constructed extremal point also satisfies it",
                sampled.summary
            ),
            sampled.evidence,
        )
    }
}

fn random_sym(rng: &mut ChaCha8Rng) -> Matrix2<f64> {
    let a = Matrix2::from_fn(|_, _| super::sample::normal(rng));
    a * a.transpose() + Matrix2::identity() * 0.01
}

/// Sec 6.5 vdot-bound, sampled: from (6.43), V̇ ≤ −λ_min(W1)‖z1‖² + ‖W̃‖‖z1‖‖z2‖ − λ_min(W2)‖z2‖² for
/// random symmetric PD W1, W2 and any W̃ — the fallback of the certified check
/// (`checks::certified::sec_6_5_vdot_bound`) where its prover is inconclusive.
pub fn sec_6_5_vdot_bound_sampled(ctx: &AuditContext) -> Outcome {
    sec_6_5_vdot_bound_with(ctx, |m| eig2(m).0)
}

/// The step with the eigenvalue supplied (the negative control passes λ_max).
pub fn sec_6_5_vdot_bound_with(
    ctx: &AuditContext,
    lambda: impl Fn(&Matrix2<f64>) -> f64,
) -> Outcome {
    inequality_on_samples(
        ctx,
        "Sec 6.5 vdot-bound",
        "W1, W2 = AAᵀ + 0.01 I with A ~ N(0,1), W̃ ~ N(0,1), z1, z2 with |N(0,1)| entries",
        |rng| {
            let (w1, w2) = (random_sym(rng), random_sym(rng));
            let wt = Matrix2::from_fn(|_, _| super::sample::normal(rng));
            let z = |rng: &mut ChaCha8Rng| {
                Vector2::new(
                    super::sample::normal(rng).abs(),
                    super::sample::normal(rng).abs(),
                )
            };
            let (z1, z2) = (z(rng), z(rng));
            let lhs = -quad(&w1, &z1) + z1.dot(&(wt * z2)) - quad(&w2, &z2);
            let norm_wt = wt.singular_values().max();
            let rhs = -lambda(&w1) * z1.norm_squared() + norm_wt * z1.norm() * z2.norm()
                - lambda(&w2) * z2.norm_squared();
            (lhs, rhs, json!({ "z1": [z1.x, z1.y], "z2": [z2.x, z2.y] }))
        },
    )
}

/// Sec 6.5 vdot-quadratic-form: the bound equals −[‖z1‖ ‖z2‖] [[λ_min(W1), −‖W̃‖/2], [−‖W̃‖/2, λ_min(W2)]] [‖z1‖ ‖z2‖]ᵀ, and
/// that matrix is positive definite iff ‖W̃‖² < 4 λ_min(W1) λ_min(W2) (given λ_min(W1), λ_min(W2) > 0).
pub fn sec_6_5_vdot_quadratic_form(ctx: &AuditContext) -> Outcome {
    sec_6_5_vdot_quadratic_form_with(ctx, 4.0)
}

/// The quadratic-form claim with the constant of the criterion supplied (the negative control passes 1).
pub fn sec_6_5_vdot_quadratic_form_with(ctx: &AuditContext, four: f64) -> Outcome {
    identity_on_samples(
        ctx,
        "Sec 6.5 vdot-quadratic-form",
        "a, b ~ 10^U(−2,1) (λ_min's), w ~ 10^U(−2,1) (‖W̃‖), x, y ~ |N(0,1)|",
        |rng| {
            let (a, b, w) = (
                10f64.powf(3.0 * rng.random::<f64>() - 2.0),
                10f64.powf(3.0 * rng.random::<f64>() - 2.0),
                10f64.powf(3.0 * rng.random::<f64>() - 2.0),
            );
            let (x, y) = (
                super::sample::normal(rng).abs(),
                super::sample::normal(rng).abs(),
            );
            let expanded = -a * x * x + w * x * y - b * y * y;
            let m = Matrix2::new(a, -w / 2.0, -w / 2.0, b);
            let compact = -Vector2::new(x, y).dot(&(m * Vector2::new(x, y)));
            let pd = nalgebra::SymmetricEigen::new(m).eigenvalues.min() > 0.0;
            let criterion = w * w < four * a * b;
            let mismatch = if pd == criterion { 0.0 } else { 1.0 };
            (
                rel(&[expanded], &[compact]).max(mismatch),
                json!({ "lambda_min_W1": a, "lambda_min_W2": b, "norm_W_tilde": w }),
            )
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(400)
    }

    /// The sampler draws where the module says it does: c1 ∈ [0, √(m k_p)), c2 ∈ [0, √(λ_min(J) k_R))
    /// (M11, M21 ≻ 0 by (E.1), (E.3)) and Ψ(R, R_d) ≤ ψ, and it covers both ranges.
    #[test]
    fn points_are_drawn_inside_the_stated_region() {
        let c = ctx();
        let (m, kp, kr) = (c.platform.mass, c.gains.kp, c.gains.kr);
        let (c1_max, c2_max) = ((m * kp).sqrt(), (c.inertia_extremes().0 * kr).sqrt());
        let mut rng = c.rng("draw");
        let (mut top1, mut top2) = (0.0f64, 0.0f64);
        for _ in 0..500 {
            let p = Point::draw(&c, &mut rng, c.params.psi);
            assert!((0.0..c1_max).contains(&p.c1), "c1 = {} ≥ {c1_max}", p.c1);
            assert!((0.0..c2_max).contains(&p.c2), "c2 = {} ≥ {c2_max}", p.c2);
            assert!(psi(&p.r, &p.rd) <= c.params.psi + 1e-12);
            (top1, top2) = (top1.max(p.c1 / c1_max), top2.max(p.c2 / c2_max));
        }
        assert!(top1 > 0.9 && top2 > 0.9, "{top1} {top2}");
    }

    #[test]
    fn printed_lower_bound_is_violated_and_the_halved_one_holds() {
        let c = ctx();
        let o = v_lower_bound(&c);
        assert_eq!(o.verdict, Verdict::Violated, "{}", o.summary);
        assert!(o.counterexample.unwrap()["V"].as_f64().unwrap() > 0.0);
        assert_eq!(v_lower_bound_with(&c, 0.5).verdict, Verdict::HoldsOnSamples);
    }

    #[test]
    fn negative_controls_are_flagged() {
        let c = ctx();
        let wrong = [
            ("vdot", sec_6_5_vdot_bound_with(&c, |m| eig2(m).1)),
            ("quad", sec_6_5_vdot_quadratic_form_with(&c, 1.0)),
        ];
        for (name, o) in wrong {
            assert_eq!(
                o.verdict,
                Verdict::Violated,
                "negative control {name} not flagged: {}",
                o.summary
            );
        }
    }
}
