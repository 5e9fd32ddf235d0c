//! App. A: the skew map S : R³ → so(3) and its properties (A.1)–(A.8).
//!
//! Each property is checked at `budget` seeded random points (vectors N(0,1)³, matrices with
//! N(0,1) entries, Haar rotations). Each check is `<claim>_with(ctx, rhs)`: the registry passes the
//! printed right-hand side, the negative-control tests pass a deliberately wrong one.

use nalgebra::{Matrix3, Vector3};
use serde_json::json;

use super::sample::{mat_json, matrix, rotation, vec_json, vector};
use super::{identity_on_samples, rel};
use crate::judge::{AuditContext, Outcome};

const VECTORS: &str = "v, w ~ N(0, I3)";
const VECTOR_MATRIX: &str = "v ~ N(0, I3), A with i.i.d. N(0,1) entries";
const VECTOR_ROTATION: &str = "v ~ N(0, I3), R Haar-uniform on SO(3)";

/// S(v) exactly as printed in (A.1).
pub fn skew_printed(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// S⁻¹ of a skew-symmetric matrix, read off the entries that (A.1) fills.
pub fn vee_printed(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)])
}

/// (A.1): S(v) w = v × w for all v, w (the property that defines S).
pub fn eq_a_1(ctx: &AuditContext) -> Outcome {
    eq_a_1_with(ctx, |v, w| v.cross(w)).promised("S(v) w = v × w")
}

/// (A.1) with the right-hand side supplied.
pub fn eq_a_1_with(
    ctx: &AuditContext,
    rhs: impl Fn(&Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
) -> Outcome {
    identity_on_samples(ctx, "(A.1)", VECTORS, |rng| {
        let (v, w) = (vector(rng, 1.0), vector(rng, 1.0));
        let lhs = skew_printed(&v) * w;
        let r = rhs(&v, &w);
        (
            rel(lhs.as_slice(), r.as_slice()),
            json!({ "v": vec_json(&v), "w": vec_json(&w) }),
        )
    })
}

/// (A.2): S(v + w) = S(v) + S(w).
pub fn eq_a_2(ctx: &AuditContext) -> Outcome {
    eq_a_2_with(ctx, |v, w| skew_printed(v) + skew_printed(w))
}

/// (A.2) with the right-hand side supplied.
pub fn eq_a_2_with(
    ctx: &AuditContext,
    rhs: impl Fn(&Vector3<f64>, &Vector3<f64>) -> Matrix3<f64>,
) -> Outcome {
    identity_on_samples(ctx, "(A.2)", VECTORS, |rng| {
        let (v, w) = (vector(rng, 1.0), vector(rng, 1.0));
        let lhs = skew_printed(&(v + w));
        (
            rel(lhs.as_slice(), rhs(&v, &w).as_slice()),
            json!({ "v": vec_json(&v), "w": vec_json(&w) }),
        )
    })
}

/// (A.3): S(v) w = v × w = −w × v = −S(w) v (every member of the chain against the first).
pub fn eq_a_3(ctx: &AuditContext) -> Outcome {
    eq_a_3_with(ctx, |v, w| -skew_printed(w) * v)
}

/// (A.3) with the last member of the chain supplied.
pub fn eq_a_3_with(
    ctx: &AuditContext,
    last: impl Fn(&Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
) -> Outcome {
    identity_on_samples(ctx, "(A.3)", VECTORS, |rng| {
        let (v, w) = (vector(rng, 1.0), vector(rng, 1.0));
        let first = skew_printed(&v) * w;
        let chain = [v.cross(&w), -w.cross(&v), last(&v, &w)];
        let r = chain
            .iter()
            .map(|c| rel(first.as_slice(), c.as_slice()))
            .fold(0.0, f64::max);
        (r, json!({ "v": vec_json(&v), "w": vec_json(&w) }))
    })
}

/// (A.4): −½ Tr[S(v) S(w)] = vᵀ w.
pub fn eq_a_4(ctx: &AuditContext) -> Outcome {
    eq_a_4_with(ctx, |v, w| v.dot(w))
}

/// (A.4) with the right-hand side supplied.
pub fn eq_a_4_with(
    ctx: &AuditContext,
    rhs: impl Fn(&Vector3<f64>, &Vector3<f64>) -> f64,
) -> Outcome {
    identity_on_samples(ctx, "(A.4)", VECTORS, |rng| {
        let (v, w) = (vector(rng, 1.0), vector(rng, 1.0));
        let lhs = -0.5 * (skew_printed(&v) * skew_printed(&w)).trace();
        (
            rel(&[lhs], &[rhs(&v, &w)]),
            json!({ "v": vec_json(&v), "w": vec_json(&w) }),
        )
    })
}

/// (A.5): Tr[S(v)A] = Tr[A S(v)] = ½ Tr[S(v)(A − Aᵀ)] = −vᵀ S⁻¹(A − Aᵀ).
pub fn eq_a_5(ctx: &AuditContext) -> Outcome {
    eq_a_5_with(ctx, |v, a| -v.dot(&vee_printed(&(a - a.transpose()))))
}

/// (A.5) with the last member of the chain supplied.
pub fn eq_a_5_with(
    ctx: &AuditContext,
    last: impl Fn(&Vector3<f64>, &Matrix3<f64>) -> f64,
) -> Outcome {
    identity_on_samples(ctx, "(A.5)", VECTOR_MATRIX, |rng| {
        let (v, a) = (vector(rng, 1.0), matrix(rng));
        let s = skew_printed(&v);
        let first = (s * a).trace();
        let chain = [
            (a * s).trace(),
            0.5 * (s * (a - a.transpose())).trace(),
            last(&v, &a),
        ];
        let r = chain
            .iter()
            .map(|c| rel(&[first], &[*c]))
            .fold(0.0, f64::max);
        (r, json!({ "v": vec_json(&v), "A": mat_json(&a) }))
    })
}

/// (A.6): S(v)A + AᵀS(v) = S((Tr[A] I − A) v).
pub fn eq_a_6(ctx: &AuditContext) -> Outcome {
    eq_a_6_with(ctx, |v, a| {
        skew_printed(&((Matrix3::identity() * a.trace() - a) * v))
    })
}

/// (A.6) with the right-hand side supplied.
pub fn eq_a_6_with(
    ctx: &AuditContext,
    rhs: impl Fn(&Vector3<f64>, &Matrix3<f64>) -> Matrix3<f64>,
) -> Outcome {
    identity_on_samples(ctx, "(A.6)", VECTOR_MATRIX, |rng| {
        let (v, a) = (vector(rng, 1.0), matrix(rng));
        let lhs = skew_printed(&v) * a + a.transpose() * skew_printed(&v);
        (
            rel(lhs.as_slice(), rhs(&v, &a).as_slice()),
            json!({ "v": vec_json(&v), "A": mat_json(&a) }),
        )
    })
}

/// (A.7): R S(v) Rᵀ = S(R v) for R ∈ SO(3).
pub fn eq_a_7(ctx: &AuditContext) -> Outcome {
    eq_a_7_with(ctx, |v, r| skew_printed(&(r * v)))
}

/// (A.7) with the right-hand side supplied.
pub fn eq_a_7_with(
    ctx: &AuditContext,
    rhs: impl Fn(&Vector3<f64>, &Matrix3<f64>) -> Matrix3<f64>,
) -> Outcome {
    identity_on_samples(ctx, "(A.7)", VECTOR_ROTATION, |rng| {
        let (v, r) = (vector(rng, 1.0), rotation(rng).into_inner());
        let lhs = r * skew_printed(&v) * r.transpose();
        (
            rel(lhs.as_slice(), rhs(&v, &r).as_slice()),
            json!({ "v": vec_json(&v), "R": mat_json(&r) }),
        )
    })
}

/// (A.8): S(x) x = 0.
pub fn eq_a_8(ctx: &AuditContext) -> Outcome {
    eq_a_8_with(ctx, |x| skew_printed(x) * x)
}

/// (A.8) with the left-hand side supplied (the negative control passes a non-zero map).
pub fn eq_a_8_with(ctx: &AuditContext, lhs: impl Fn(&Vector3<f64>) -> Vector3<f64>) -> Outcome {
    identity_on_samples(ctx, "(A.8)", "x ~ N(0, I3)", |rng| {
        let x = vector(rng, 1.0);
        // Relative to ‖x‖²: S(x)x is quadratic in x.
        let r = lhs(&x).norm() / 1f64.max(x.norm_squared());
        (r, json!({ "x": vec_json(&x) }))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
    }

    #[test]
    fn negative_controls_are_flagged() {
        let c = ctx();
        let wrong = [
            eq_a_1_with(&c, |v, w| w.cross(v)),
            eq_a_2_with(&c, |v, w| skew_printed(v) - skew_printed(w)),
            eq_a_3_with(&c, |v, w| skew_printed(w) * v),
            eq_a_4_with(&c, |v, w| -v.dot(w)),
            eq_a_5_with(&c, |v, a| v.dot(&vee_printed(&(a - a.transpose())))),
            eq_a_6_with(&c, |v, a| {
                skew_printed(&((a - Matrix3::identity() * a.trace()) * v))
            }),
            eq_a_7_with(&c, |v, r| skew_printed(&(r.transpose() * v))),
            eq_a_8_with(&c, |x| skew_printed(x) * Vector3::new(x.y, x.z, x.x)),
        ];
        for (i, o) in wrong.iter().enumerate() {
            assert_eq!(
                o.verdict,
                Verdict::Violated,
                "wrong (A.{}) not flagged: {}",
                i + 1,
                o.summary
            );
            assert!(o.counterexample.is_some());
        }
    }
}
