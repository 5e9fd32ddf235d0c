//! Gain admissibility: App. E ((E.1)–(E.10), Remark 6), the conditions of Prop 6.1
//! ((6.8)–(6.11), Sec. 6.5), the Sec. 7.2 numbers and their unstated parameters, and Sec. 8.2's
//! block criterion and tuning.
//!
//! Each equivalence of App. E is checked twice: by the `bounds` crate's exact rational
//! transcription (`bounds::exact`) and here in f64 against the `bounds` matrices, with the
//! condition typed in from the text. Each check takes the condition as an argument so a test can
//! inject a wrong one (the negative controls at the bottom).

use bounds::conditions::C2Empty;
use bounds::linalg::{lambda_min2, lambda_min4, operator_norm2};
use bounds::region::Criterion;
use bounds::reproduction::{self, PRINTED_C1_MAX, PRINTED_C2_INTERVAL, round6};
use bounds::{Analysis, W2Variant};
use nalgebra::{Matrix2, Matrix4};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use crate::checks::lyapunov_matrices::{Sym, audited_analysis, m2_json, w1_printed, w2_printed};
use crate::judge::{AuditContext, Outcome, Verdict};

const BROAD: &str = "half broad random (plant, gains, params), half the audited ones; c1, c2 on both sides of (E.1)/(E.3), half the c2 near the (6.41) c2 interval";

fn pd(m: &Matrix2<f64>) -> bool {
    lambda_min2(m) > 0.0
}

/// e_R^max-dependent third bound of (6.8), typed from the text.
fn t3(s: &Sym) -> f64 {
    let e = s.e();
    4.0 * s.kp * s.kv * s.m * (e - 1.0).powi(2)
        / (s.kv * s.kv * (e + 1.0).powi(2) + 4.0 * s.kp * s.m * (1.0 - e))
}

/// (E.7)–(E.9) typed from the text.
fn abc_text(s: &Sym) -> (f64, f64, f64) {
    let (a, b) = (s.alpha(), s.beta());
    let mgk = s.m * s.g + s.kr * s.gamma;
    let sv = s.kw / s.jmin + s.kv * s.gamma * a * mgk;
    let d = 1.0 + s.kv * s.gamma * a * (b + s.kw);
    let big_a = 0.25 * sv * sv + s.kr / s.jmax * d;
    let big_b = s.kr * s.kv * a * mgk * d + s.kr * s.kw / s.jmax
        - 0.5 * sv * (s.kr * s.kv * s.gamma * a * (b + s.kw));
    let big_c = s.kr
        * s.kv
        * a
        * (0.25 * s.kr * s.kv * s.gamma * s.gamma * a * (b + s.kw).powi(2) + s.kw * mgk);
    (big_a, big_b, big_c)
}

/// The printed-W2 c2 interval from the text: (max (6.10), min (6.9)), or None when Δ ≤ 0.
fn c2_interval_text(s: &Sym) -> Option<(f64, f64)> {
    let (a, b, c) = abc_text(s);
    let disc = b * b - 4.0 * a * c;
    if disc <= 0.0 {
        return None;
    }
    let (minus, plus) = ((b - disc.sqrt()) / (2.0 * a), (b + disc.sqrt()) / (2.0 * a));
    let al = s.alpha();
    let upper = (s.jmin * s.kr)
        .sqrt()
        .min(s.kw / (1.0 + s.kv * s.gamma * al * (s.beta() + s.kw)))
        .min(plus);
    let lower = (s.kv * s.jmax * al * (s.m * s.g + s.kr * s.gamma)).max(minus);
    Some((lower, upper))
}

/// A point with c2 drawn, half the time, in a window around the printed c2 interval.
fn draw(base: Option<&Analysis>, rng: &mut ChaCha8Rng) -> Sym {
    let mut s = Sym::draw(base, rng);
    if rng.random::<bool>()
        && let Ok(iv) = s.analysis().c2_interval(W2Variant::Printed)
    {
        let w = iv.width().max(1e-9);
        s.c2 = (iv.lower - w + 3.0 * w * rng.random::<f64>()).max(0.0);
    }
    s
}

/// Two statements that must agree (an "iff") at `ctx.budget` points; both sides are counted.
fn equivalence_on_samples(
    ctx: &AuditContext,
    salt: &str,
    what: &str,
    mut sample: impl FnMut(&mut ChaCha8Rng) -> Option<(bool, bool, Value)>,
) -> Outcome {
    let mut rng = ctx.rng(salt);
    let n = ctx.budget.max(1);
    let (mut tried, mut used, mut true_side) = (0usize, 0usize, 0usize);
    while used < n && tried < 20 * n {
        tried += 1;
        let Some((lhs, rhs, p)) = sample(&mut rng) else {
            continue;
        };
        used += 1;
        true_side += lhs as usize;
        if lhs != rhs {
            return Outcome::violated(
                format!(
                    "{what}: the two sides differ (matrix side {lhs}, condition side {rhs}) at point {used} of {n}"
                ),
                json!({ "points_checked": used, "sampler": BROAD, "seed": ctx.seed }),
                json!({ "point": p, "matrix_side": lhs, "condition_side": rhs }),
            );
        }
    }
    let evidence = json!({
        "points": used, "true_side": true_side, "false_side": used - true_side, "sampler": BROAD,
        "seed": ctx.seed, "arithmetic": "f64 (eigenvalues of the bounds crate's matrices)",
    });
    if used == 0 {
        return Outcome::not_checked(format!("{what}: no sample point met the premises"));
    }
    Outcome::verified(
        format!("{what}: agree at all {used} points ({true_side} on the true side)"),
        evidence,
    )
}

/// The exact rational App. E check whose name starts with `prefix`.
fn exact(ctx: &AuditContext, prefix: &str) -> Option<bounds::exact::AlgebraCheck> {
    let points = (ctx.budget / 5).clamp(20, 400);
    bounds::exact::check_appendix_e(points, ctx.seed)
        .into_iter()
        .find(|c| c.claim.starts_with(prefix))
}

/// An App. E equivalence: exact rational check (bounds::exact) and f64 check here.
fn sylvester(
    ctx: &AuditContext,
    id: &str,
    exact_prefix: &str,
    what: &str,
    sample: impl FnMut(&mut ChaCha8Rng) -> Option<(bool, bool, Value)>,
) -> Outcome {
    let f = equivalence_on_samples(ctx, id, what, sample);
    let ex = exact(ctx, exact_prefix);
    let ex_json = ex.as_ref().map(|c| {
        json!({ "claim": c.claim, "points": c.points, "true_side": c.true_side, "mismatch": c.mismatch })
    });
    if f.verdict != Verdict::Verified {
        return f;
    }
    match ex {
        Some(c) if !c.holds() => Outcome::violated(
            format!("{what}: exact rational check fails"),
            json!({ "f64": f.evidence, "exact": ex_json }),
            serde_json::to_value(&c.mismatch).unwrap_or(Value::Null),
        ),
        Some(c) => Outcome::verified(
            format!(
                "{}; exact rational check at {} random rational points ({} on the true side)",
                f.summary, c.points, c.true_side
            ),
            json!({ "f64": f.evidence, "exact": ex_json }),
        ),
        None => f,
    }
}

mod app_e;
mod conditions;
mod sec_7_2;
mod sec_8_2;

pub use app_e::*;
pub use conditions::*;
pub use sec_7_2::*;
pub use sec_8_2::*;
