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

use super::lyapunov_matrices::{Sym, audited_analysis, m2_json, w1_printed, w2_printed};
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

// ---- App. E ------------------------------------------------------------------------------------

/// (E.1) with the bound on c1 as a parameter (the negative control passes a wrong one).
pub(crate) fn check_e1(ctx: &AuditContext, bound: fn(&Sym) -> f64) -> Outcome {
    let base = audited_analysis(ctx).ok();
    sylvester(
        ctx,
        "(E.1)",
        "(E.1)",
        "M11 ≻ 0 ∧ M12 ≻ 0 ⇔ c1 < √(m k_p)",
        |rng| {
            let s = draw(base.as_ref(), rng);
            let an = s.analysis();
            Some((
                pd(&an.m11(s.c1)) && pd(&an.m12(s.c1)),
                s.c1 < bound(&s),
                s.json(),
            ))
        },
    )
}

/// (E.1): M11, M12 positive definite iff k_p > 0 and c1 < sqrt(m k_p).
pub fn eq_e_1(ctx: &AuditContext) -> Outcome {
    check_e1(ctx, |s| (s.m * s.kp).sqrt())
}

pub(crate) fn check_e2(ctx: &AuditContext, cond: fn(&Sym) -> bool) -> Outcome {
    let base = audited_analysis(ctx).ok();
    sylvester(
        ctx,
        "(E.2)",
        "(E.2): W1 PD",
        "W1 ≻ 0 ⇔ c1 < k_v(1 − e_R^max) ∧ c1 < 4k_pk_vm(e_R^max − 1)²/(k_v²(e_R^max + 1)² + 4k_pm(1 − e_R^max))",
        |rng| {
            let mut s = draw(base.as_ref(), rng);
            // Half the draws near the det W1 bound, so both sides are exercised.
            if rng.random::<bool>() {
                s.c1 = 2.0 * t3(&s) * rng.random::<f64>();
            }
            Some((pd(&s.analysis().w1(s.c1)), cond(&s), s.json()))
        },
    )
}

/// (E.2): W1 positive definite iff c1 < k_v(1 − e_R^max) and c1 < 4k_pk_vm(e_R^max − 1)²/(k_v²(e_R^max + 1)² + 4k_pm(1 − e_R^max)).
pub fn eq_e_2(ctx: &AuditContext) -> Outcome {
    let o = check_e2(ctx, |s| s.c1 < s.kv * (1.0 - s.e()) && s.c1 < t3(s));
    let det = exact(ctx, "(E.2): det W1");
    o.annotate(&format!(
        "the determinant expansion det W1 = c1(k_v²(1+e)² + 4k_pm(1−e))(T3 − c1)/(4m²) behind the third term holds exactly: {}",
        det.map(|c| c.holds()).unwrap_or(false)
    ))
}

pub(crate) fn check_e3(ctx: &AuditContext, bound: fn(&Sym) -> f64) -> Outcome {
    let base = audited_analysis(ctx).ok();
    sylvester(
        ctx,
        "(E.3)",
        "(E.3)",
        "M21 ≻ 0 ⇔ c2 < √(λ_min(J) k_R)",
        |rng| {
            let s = draw(base.as_ref(), rng);
            Some((pd(&s.analysis().m21(s.c2)), s.c2 < bound(&s), s.json()))
        },
    )
}

/// (E.3): M21 positive definite iff k_R > 0 and c2 < sqrt(λ_min(J) k_R).
pub fn eq_e_3(ctx: &AuditContext) -> Outcome {
    check_e3(ctx, |s| (s.jmin * s.kr).sqrt())
}

pub(crate) fn check_e4(ctx: &AuditContext, bound: fn(&Sym) -> f64) -> Outcome {
    let base = audited_analysis(ctx).ok();
    sylvester(
        ctx,
        "(E.4)",
        "(E.4)",
        "M22 ≻ 0 ⇔ c2 < √(λ_max(J) k_R · 2/(2 − ψ))",
        |rng| {
            let mut s = draw(base.as_ref(), rng);
            s.c2 *= 3.0 * rng.random::<f64>(); // reach past the larger M22 bound too
            Some((pd(&s.analysis().m22(s.c2)), s.c2 < bound(&s), s.json()))
        },
    )
}

/// (E.4): M22 positive definite iff k_R > 0 and c2 < sqrt(λ_max(J) k_R · 2/(2 − ψ)).
pub fn eq_e_4(ctx: &AuditContext) -> Outcome {
    check_e4(ctx, |s| (s.jmax * s.kr * 2.0 / (2.0 - s.psi)).sqrt()).annotate(
        "never active after (E.3): √(λ_min k_R) < √(λ_max k_R 2/(2 − ψ)) (App E sqrt-comparison)",
    )
}

pub(crate) fn check_e5(ctx: &AuditContext, cond: fn(&Sym) -> bool) -> Outcome {
    let base = audited_analysis(ctx).ok();
    sylvester(
        ctx,
        "(E.5)",
        "(E.5)",
        "W2 (6.41) ≻ 0 ⇔ c2 > k_vλ_max(J)α(mg + k_Rγ) ∧ c2 < k_ω/(1 + k_vγα(β + k_ω)) ∧ det W2 > 0",
        |rng| {
            let s = draw(base.as_ref(), rng);
            Some((
                pd(&s.analysis().w2(s.c2, W2Variant::Printed)),
                cond(&s),
                s.json(),
            ))
        },
    )
}

fn e5_condition(s: &Sym) -> bool {
    let al = s.alpha();
    s.c2 > s.kv * s.jmax * al * (s.m * s.g + s.kr * s.gamma)
        && s.c2 < s.kw / (1.0 + s.kv * s.gamma * al * (s.beta() + s.kw))
        && w2_printed(s).determinant() > 0.0
}

/// (E.5): W2 positive definite iff c2 > k_vλ_max(J)α(mg + k_Rγ), c2 < k_ω/(1 + k_vγα(β + k_ω)) and det W2 > 0.
pub fn eq_e_5(ctx: &AuditContext) -> Outcome {
    check_e5(ctx, e5_condition).annotate(
        "for W2 as printed in (6.41); Prop 6.1's W2 has λ_min(J) in W2[0,0] (see Prop 6.1 W2-statement)",
    )
}

/// (E.6): det W2 = −Ac2² + Bc2 − C for W2 of `variant`, exactly (bounds::exact) and in f64.
pub(crate) fn check_e6(ctx: &AuditContext, variant: W2Variant) -> Outcome {
    let points = (ctx.budget / 5).clamp(20, 400);
    let ex = bounds::exact::check_det_w2(variant, points, ctx.seed);
    let base = audited_analysis(ctx).ok();
    let mut rng = ctx.rng("(E.6)");
    let mut worst = (0.0f64, Value::Null);
    let n = ctx.budget.max(1);
    for _ in 0..n {
        let s = draw(base.as_ref(), &mut rng);
        let (a, b, c) = abc_text(&s);
        let det = s.analysis().w2(s.c2, variant).determinant();
        let q = -a * s.c2 * s.c2 + b * s.c2 - c;
        let scale = 1f64
            .max((a * s.c2 * s.c2).abs())
            .max((b * s.c2).abs())
            .max(c.abs());
        let r = (det - q).abs() / scale;
        if r > worst.0 || r.is_nan() {
            worst = (
                if r.is_nan() { f64::INFINITY } else { r },
                json!({ "point": s.json(), "det": det, "quadratic": q }),
            );
        }
    }
    let evidence = json!({
        "variant": format!("{variant:?}"), "exact_points": ex.points, "exact_mismatch": ex.mismatch,
        "f64_points": n, "f64_max_relative_residual": worst.0, "tolerance": ctx.tolerance, "sampler": BROAD,
    });
    if ex.holds() && worst.0 <= ctx.tolerance {
        Outcome::verified(
            format!(
                "det W2 = −A c2² + B c2 − C with the printed (E.7)–(E.9): exact at {} rational points, f64 at {n} points (worst {:.1e}); so det W2 > 0 ⇔ −A c2² + B c2 − C > 0",
                ex.points, worst.0
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!("det W2 ({variant:?}) ≠ −A c2² + B c2 − C with the printed A, B, C"),
            evidence,
            if ex.holds() {
                worst.1
            } else {
                serde_json::to_value(&ex.mismatch).unwrap_or(Value::Null)
            },
        )
    }
}

/// (E.6): det W2 > 0 ⇔ −A c2² + B c2 − C > 0.
pub fn eq_e_6(ctx: &AuditContext) -> Outcome {
    check_e6(ctx, W2Variant::Printed).annotate(
        "(E.6)–(E.9) expand the printed W2 (6.41); with W2 re-derived from (6.37) the same check fails (Sec 6.3.2 sigma-consistency)",
    )
}

/// (E.7)–(E.9): the bounds code's printed A, B, C against the text and against the quadratic of
/// `variant`'s affine W2 structure. `which` = 0, 1, 2 for A, B, C.
pub(crate) fn check_abc(ctx: &AuditContext, id: &str, which: usize, variant: W2Variant) -> Outcome {
    let base = audited_analysis(ctx).ok();
    super::identity_on_samples(ctx, id, BROAD, |rng| {
        let s = draw(base.as_ref(), rng);
        let an = s.analysis();
        let text = abc_text(&s);
        let code = [
            bounds::quantities::printed_a(&an),
            bounds::quantities::printed_b(&an),
            bounds::quantities::printed_c(&an),
        ];
        let q = an.w2_coefficients(variant).quadratic();
        let structure = [q.0, q.1, q.2];
        let t = [text.0, text.1, text.2];
        let r = super::rel(&[code[which]], &[t[which]])
            .max(super::rel(&[structure[which]], &[t[which]]));
        (
            r,
            json!({ "point": s.json(), "text": t[which], "bounds_printed": code[which], "from_W2_structure": structure[which] }),
        )
    })
}

/// (E.7): A = ¼(k_ω/λ_min(J) + k_vγα(mg + k_Rγ))² + (k_R/λ_max(J))[1 + k_vγα(β + k_ω)].
pub fn eq_e_7(ctx: &AuditContext) -> Outcome {
    check_abc(ctx, "(E.7)", 0, W2Variant::Printed)
        .annotate("A is the c2² coefficient of −det W2 for the printed W2 (6.41)")
}
/// (E.8): B = k_Rk_vα(mg + k_Rγ)[1 + k_vγα(β + k_ω)] + k_Rk_ω/λ_max(J) − ½(k_ω/λ_min(J) + k_vγα(mg + k_Rγ))[k_Rk_vγα(β + k_ω)].
pub fn eq_e_8(ctx: &AuditContext) -> Outcome {
    check_abc(ctx, "(E.8)", 1, W2Variant::Printed)
        .annotate("B is the c2 coefficient of det W2 for the printed W2 (6.41)")
}
/// (E.9): C = k_Rk_vα(¼k_Rk_vγ²α(β + k_ω)² + k_ω(mg + k_Rγ)).
pub fn eq_e_9(ctx: &AuditContext) -> Outcome {
    check_abc(ctx, "(E.9)", 2, W2Variant::Printed)
        .annotate("C is minus the constant term of det W2 for the printed W2 (6.41)")
}

/// (E.10): for Δ > 0, det W2 > 0 ⇔ c2 ∈ (c2,−, c2,+); roots as a parameter.
pub(crate) fn check_e10(ctx: &AuditContext, roots: fn(f64, f64, f64) -> (f64, f64)) -> Outcome {
    let base = audited_analysis(ctx).ok();
    equivalence_on_samples(
        ctx,
        "(E.10)",
        "det W2 > 0 ⇔ c2 ∈ ((B − √Δ)/2A, (B + √Δ)/2A) when Δ > 0",
        |rng| {
            let mut s = draw(base.as_ref(), rng);
            let (a, b, c) = abc_text(&s);
            let disc = b * b - 4.0 * a * c;
            if disc <= 0.0 {
                return None;
            }
            let (lo, hi) = roots(a, b, disc);
            let w = (hi - lo).abs().max(1e-9);
            s.c2 = lo - w + 3.0 * w * rng.random::<f64>();
            let det = s.analysis().w2(s.c2, W2Variant::Printed).determinant();
            Some((
                det > 0.0,
                lo < s.c2 && s.c2 < hi,
                json!({ "point": s.json(), "A": a, "B": b, "Delta": disc, "roots": [lo, hi] }),
            ))
        },
    )
}

/// (E.10): If B > 0 (and Δ = B² − 4AC > 0), (E.6) holds iff c2 ∈ (c2,−, c2,+) = ((B ∓ sqrt Δ)/(2A)).
pub fn eq_e_10(ctx: &AuditContext) -> Outcome {
    check_e10(ctx, |a, b, d| ((b - d.sqrt()) / (2.0 * a), (b + d.sqrt()) / (2.0 * a)))
        .annotate("the equivalence needs only Δ > 0 (A > 0 always); B > 0 is what makes the interval positive (Remark 6)")
}

/// Remark 6: (i) Δ ≤ 0 ⇒ det W2 ≤ 0 for every c2; (ii) for Δ > 0, both roots > 0 ⇔ B > 0.
/// `select` picks the points of part (i) (the negative control selects Δ > 0).
pub(crate) fn check_remark6(ctx: &AuditContext, select: fn(f64) -> bool) -> Outcome {
    let base = audited_analysis(ctx).ok();
    let part1 = equivalence_on_samples(
        ctx,
        "Remark 6 (i)",
        "Δ ≤ 0 ⇒ det W2 ≤ 0 for every c2",
        |rng| {
            let mut s = Sym::draw(base.as_ref(), rng);
            let (a, b, c) = abc_text(&s);
            let disc = b * b - 4.0 * a * c;
            if !select(disc) {
                return None;
            }
            // c2 over a wide range around the vertex B/2A of the quadratic.
            s.c2 = b / (2.0 * a) * (4.0 * rng.random::<f64>() - 1.0);
            let det = s.analysis().w2(s.c2, W2Variant::Printed).determinant();
            let scale = 1f64
                .max((a * s.c2 * s.c2).abs())
                .max((b * s.c2).abs())
                .max(c.abs());
            Some((
                det <= ctx.tolerance * scale,
                true,
                json!({ "point": s.json(), "Delta": disc, "det_W2": det }),
            ))
        },
    );
    if part1.verdict == Verdict::Violated || part1.verdict == Verdict::NotChecked {
        return part1;
    }
    let part2 = equivalence_on_samples(
        ctx,
        "Remark 6 (ii)",
        "Δ > 0: both roots > 0 ⇔ B > 0",
        |rng| {
            let s = Sym::draw(base.as_ref(), rng);
            let (a, b, c) = abc_text(&s);
            let disc = b * b - 4.0 * a * c;
            if disc <= 0.0 {
                return None;
            }
            let (lo, hi) = ((b - disc.sqrt()) / (2.0 * a), (b + disc.sqrt()) / (2.0 * a));
            Some((
                lo > 0.0 && hi > 0.0,
                b > 0.0,
                json!({ "point": s.json(), "A": a, "B": b, "C": c }),
            ))
        },
    );
    if part2.verdict != Verdict::Verified {
        return part2;
    }
    Outcome::verified(
        format!("{}; {}", part1.summary, part2.summary),
        json!({ "delta_nonpositive": part1.evidence, "roots_positive_iff_B_positive": part2.evidence, "why": "A > 0 and C > 0 always, so the roots have product C/A > 0 and sum B/A" }),
    )
}

/// Remark 6: If Δ ≤ 0, W2 cannot be positive definite; B > 0 is needed for both roots to be positive.
pub fn remark_6(ctx: &AuditContext) -> Outcome {
    check_remark6(ctx, |d| d <= 0.0)
}

// ---- (6.8)–(6.11) ------------------------------------------------------------------------------

/// (6.8): the bounds code's c1^max equals the printed min of three, and (0, c1^max) is exactly
/// where M11, M12, W1 ≻ 0. `upper` is the text's c1^max (the negative control passes a wrong one).
pub(crate) fn check_6_8(ctx: &AuditContext, upper: fn(&Sym) -> f64) -> Outcome {
    let base = audited_analysis(ctx).ok();
    let mut second_active = 0usize;
    let mut worst_gap = f64::INFINITY; // min over points of T3 − k_v(1 − e) ≤ 0 always
    let out = equivalence_on_samples(
        ctx,
        "(6.8)",
        "c1 ∈ (0, min{√(mk_p), k_v(1−e_R^max), T3}) ⇔ M11, M12, W1 ≻ 0",
        |rng| {
            let mut s = draw(base.as_ref(), rng);
            let text = upper(&s);
            let an = s.analysis();
            let code = an.c1_interval().map(|iv| iv.upper).unwrap_or(0.0);
            if (code - text).abs() > 1e-12 * code.abs().max(1.0) {
                return Some((
                    true,
                    false,
                    json!({ "point": s.json(), "c1_max_code": code, "c1_max_text": text }),
                ));
            }
            let second = s.kv * (1.0 - s.e());
            if second < t3(&s) && second < (s.m * s.kp).sqrt() {
                second_active += 1;
            }
            worst_gap = worst_gap.min(second - t3(&s));
            s.c1 = 2.0 * text * rng.random::<f64>();
            let all_pd = pd(&an.m11(s.c1)) && pd(&an.m12(s.c1)) && pd(&an.w1(s.c1));
            Some((all_pd, s.c1 > 0.0 && s.c1 < text, s.json()))
        },
    );
    let note = format!(
        "the second term k_v(1 − e_R^max) is redundant: T3 ≤ k_v(1 − e_R^max) always (the denominator exceeds 4k_pm(1 − e)), and it was the active bound at {second_active} points (smallest k_v(1−e) − T3 = {worst_gap:.3e})"
    );
    out.annotate(&note)
}

fn c1_max_text(s: &Sym) -> f64 {
    (s.m * s.kp).sqrt().min(s.kv * (1.0 - s.e())).min(t3(s))
}

/// (6.8): c1 < min{sqrt(m k_p), k_v(1 − e_R^max), 4k_pk_vm(e_R^max − 1)²/(k_v²(e_R^max + 1)² + 4k_pm(1 − e_R^max))}.
pub fn eq_6_8(ctx: &AuditContext) -> Outcome {
    check_6_8(ctx, c1_max_text)
}

/// (6.9)–(6.10): the bounds code's printed-W2 c2 interval equals the text's, and it is exactly
/// where M21, M22 and W2 (6.41) are positive definite (at points with Δ > 0, B > 0).
pub(crate) fn check_c2_conditions(
    ctx: &AuditContext,
    salt: &str,
    interval: fn(&Sym) -> Option<(f64, f64)>,
) -> Outcome {
    let base = audited_analysis(ctx).ok();
    equivalence_on_samples(
        ctx,
        salt,
        "c2 ∈ (max (6.10), min (6.9)) ⇔ M21, M22, W2 (6.41) ≻ 0",
        |rng| {
            let mut s = draw(base.as_ref(), rng);
            let (_, b, _) = abc_text(&s);
            let text = interval(&s)?;
            if b <= 0.0 {
                return None;
            }
            let an = s.analysis();
            let code = an.c2_interval(W2Variant::Printed);
            let agree = match code {
                Ok(iv) => {
                    (iv.lower - text.0).abs() <= 1e-9 * text.0.abs().max(1e-12)
                        && (iv.upper - text.1).abs() <= 1e-9 * text.1.abs().max(1e-12)
                }
                Err(C2Empty::BoundsCross { .. }) => text.0 >= text.1,
                Err(_) => false,
            };
            if !agree {
                return Some((
                    true,
                    false,
                    json!({ "point": s.json(), "code": format!("{code:?}"), "text": [text.0, text.1] }),
                ));
            }
            let w = (text.1 - text.0).abs().max(1e-6);
            s.c2 = (text.0.min(text.1) - w + 3.0 * w * rng.random::<f64>()).max(0.0);
            let all_pd =
                pd(&an.m21(s.c2)) && pd(&an.m22(s.c2)) && pd(&an.w2(s.c2, W2Variant::Printed));
            Some((
                all_pd,
                text.0 < s.c2 && s.c2 < text.1,
                json!({ "point": s.json(), "interval_text": [text.0, text.1] }),
            ))
        },
    )
}

/// (6.9): c2 < min{sqrt(λ_min(J)k_R), k_ω/(1 + k_vγα(β + k_ω)), c2,+}.
pub fn eq_6_9(ctx: &AuditContext) -> Outcome {
    check_c2_conditions(ctx, "(6.9)", c2_interval_text).annotate(
        "(6.9)'s terms are (E.3), W2[1,1] > 0 and c2 < c2,+; the upper bound of (E.4) is never active",
    )
}

/// (6.10): c2 > max{k_v λ_max(J) α (mg + k_Rγ), c2,−}.
pub fn eq_6_10(ctx: &AuditContext) -> Outcome {
    // How often the first term of (6.10) is the active lower bound of a non-empty interval: a
    // symmetric 2×2 matrix with det > 0 and one positive diagonal entry is positive definite, so
    // with (6.9)'s W2[1,1] > 0 and c2 ∈ (c2,−, c2,+) the term W2[0,0] > 0 is implied.
    let base = audited_analysis(ctx).ok();
    let mut rng = ctx.rng("(6.10) redundancy");
    let (mut nonempty, mut first_active) = (0usize, 0usize);
    for _ in 0..ctx.budget.max(1) {
        let s = Sym::draw(base.as_ref(), &mut rng);
        if let Ok(iv) = s.analysis().c2_interval(W2Variant::Printed) {
            nonempty += 1;
            first_active +=
                (iv.lower_active == bounds::conditions::C2Bound::AttitudeDiagonal) as usize;
        }
    }
    let mut o = check_c2_conditions(ctx, "(6.10)", c2_interval_text);
    if let Value::Object(m) = &mut o.evidence {
        m.insert(
            "first_term_redundancy".into(),
            json!({ "nonempty_intervals": nonempty, "first_term_active": first_active }),
        );
    }
    o.annotate(&format!(
        "(6.10)'s first term is W2[0,0] > 0 with λ_max(J) as in (6.41) (Prop 6.1's λ_min(J) would give k_vλ_min(J)α(mg + k_Rγ), see Prop 6.1 W2-statement); it is redundant given (6.9)'s W2[1,1] > 0 and det W2 > 0, and was the active bound in {first_active} of {nonempty} non-empty intervals sampled"
    ))
}

/// (6.11): evaluated two ways at random points, the bounds code's margin 4λ_min(W1)λ_min(W2) − ‖W̃‖²
/// and a closed-form 2×2 computation; and (6.11) ∧ W1, W2 ≻ 0 ⇔ Q ≻ 0 (the Sec. 6.5 use).
pub fn eq_6_11(ctx: &AuditContext) -> Outcome {
    let closed_min = |m: &Matrix2<f64>| {
        let (tr, det) = (m.trace(), m.determinant());
        tr / 2.0 - (tr * tr / 4.0 - det).max(0.0).sqrt()
    };
    let closed_norm = |m: &Matrix2<f64>| {
        let g = m.transpose() * m;
        let (tr, det) = (g.trace(), g.determinant());
        (tr / 2.0 + (tr * tr / 4.0 - det).max(0.0).sqrt()).sqrt()
    };
    let base = audited_analysis(ctx).ok();
    let def = super::identity_on_samples(ctx, "(6.11)", BROAD, |rng| {
        let s = draw(base.as_ref(), rng);
        let an = s.analysis();
        let f = an.final_condition(s.c1, s.c2, W2Variant::Printed);
        let l1 = closed_min(&w1_printed(&s));
        let l2 = closed_min(&w2_printed(&s));
        let wt =
            super::lyapunov_matrices::w12_printed(&s) + super::lyapunov_matrices::w21_printed(&s);
        let n = closed_norm(&wt);
        let hand = 4.0 * l1 * l2 - n * n;
        let scale = 1f64.max((4.0 * l1 * l2).abs()).max(n * n);
        (
            (f.margin - hand).abs() / scale,
            json!({ "point": s.json(), "margin_code": f.margin, "margin_hand": hand }),
        )
    });
    if def.verdict != Verdict::Verified {
        return def;
    }
    let q = equivalence_on_samples(
        ctx,
        "(6.11) Q",
        "(6.11) ∧ λ_min(W1), λ_min(W2) > 0 ⇔ Q = [[λ1, −‖W̃‖/2], [·, λ2]] ≻ 0",
        |rng| {
            let (l1, l2, n) = (
                rng.random_range(-1.0..2.0),
                rng.random_range(-1.0..2.0),
                rng.random_range(0.0..3.0),
            );
            let cond = l1 > 0.0 && l2 > 0.0 && n * n < 4.0 * l1 * l2;
            Some((
                pd(&Matrix2::new(l1, -n / 2.0, -n / 2.0, l2)),
                cond,
                json!({ "lambda1": l1, "lambda2": l2, "norm": n }),
            ))
        },
    );
    if q.verdict != Verdict::Verified {
        return q;
    }
    let conformance = json!({ "definition": def.evidence, "sec65_equivalence": q.evidence,
        "what": "our code of (6.11) agrees with a hand expansion and with the Sec. 6.5 Q-matrix reading: a conformance test, not a claim of the thesis" });
    eq_6_11_for_gains(ctx, base, conformance)
}

/// (6.11) judged for the audited gains (verdict rule 6): is there an admissible (c1, c2) — inside
/// (6.8) and the (6.9)–(6.10) interval of the printed W2 (6.41) — with ‖W̃‖² < 4λ_min(W1)λ_min(W2)?
/// A witness (re-evaluated at the tuned (c1, c2)) → verified; the bounds obstruction certificate
/// (good_upper ≤ bad_lower over the whole box) → violated; neither → not_checked with what was tried.
pub(crate) fn eq_6_11_for_gains(
    ctx: &AuditContext,
    base: Option<bounds::Analysis>,
    conformance: Value,
) -> Outcome {
    let Some(an) = base else {
        return Outcome::not_checked(
            "(6.11) for the audited gains needs γ (6.26), which this platform lacks",
        );
    };
    let v = W2Variant::Printed;
    let tuned = bounds::tuning::tune(&an, v, Criterion::Final, false, 9);
    let obstruction = an.obstruction(v, Criterion::Final, false);
    let all = json!(W2Variant::ALL.iter().map(|&w| {
        json!({ "variant": format!("{w:?}"), "best": bounds::tuning::tune(&an, w, Criterion::Final, false, 9), "obstruction": an.obstruction(w, Criterion::Final, false) })
    }).collect::<Vec<_>>());
    let gains =
        json!({ "kp": ctx.gains.kp, "kv": ctx.gains.kv, "kR": ctx.gains.kr, "kw": ctx.gains.kw });
    let evidence = json!({ "gains": gains, "w2": "printed (6.41)", "best_tuning": tuned, "obstruction": obstruction,
        "all_w2_statements": all, "conformance": conformance, "root_of": ["(6.1)", "(7.6)", "Sec 7.2 gains-sufficient"] });
    if let Some(t) = tuned.filter(|t| t.holds) {
        let f = an.final_condition(t.c1, t.c2, v);
        if f.holds && f.margin > 0.0 {
            return Outcome::verified(
                format!(
                    "(6.11) holds for the audited gains at the witness (c1, c2) = ({:.6}, {:.6}): margin 4λ_min(W1)λ_min(W2) − ‖W̃‖² = {:.4e} > 0",
                    t.c1, t.c2, f.margin
                ),
                evidence,
            );
        }
    }
    match obstruction {
        Some(o) if o.impossible => Outcome::violated(
            format!(
                "(6.11) fails for the audited gains at every admissible (c1, c2): over the whole (6.8)×(6.9)–(6.10) box 4λ_min(W1)λ_min(W2) ≤ {:.4e} ≤ {:.4e} ≤ ‖W̃‖² (bounds obstruction certificate); the same root as (7.6) and Sec 7.2 gains-sufficient",
                o.good_upper, o.bad_lower
            ),
            evidence.clone(),
            json!({ "gains": evidence["gains"], "certificate": o }),
        ),
        _ => Outcome::not_checked(format!(
            "(6.11) for the audited gains: no admissible (c1, c2) found by the tuner (grid 9, Nelder–Mead; best margin {}) and no impossibility certificate",
            tuned.map_or("none".to_string(), |t| format!("{:.4e}", t.objective))
        )),
    }
}

/// Sec. 6.5: (6.8)–(6.10) ⇒ M11, M12, M21, M22, W1, W2 ≻ 0. `interval` gives the c2 interval
/// (the negative control drops a term).
pub(crate) fn check_pd_conditions(
    ctx: &AuditContext,
    interval: fn(&Sym) -> Option<(f64, f64)>,
) -> Outcome {
    let base = audited_analysis(ctx).ok();
    let mut rng = ctx.rng("Sec 6.5 pd-conditions");
    let n = ctx.budget.max(1);
    let (mut used, mut tried) = (0usize, 0usize);
    let (mut prop_pd, mut rederived_pd, mut rederived_fail_gamma_lt_1) = (0usize, 0usize, 0usize);
    while used < n && tried < 50 * n {
        tried += 1;
        let mut s = Sym::draw(base.as_ref(), &mut rng);
        let Some((lo, hi)) = interval(&s) else {
            continue;
        };
        let c1max = c1_max_text(&s);
        let (_, b, _) = abc_text(&s);
        if lo >= hi || c1max <= 0.0 || b <= 0.0 {
            continue;
        }
        used += 1;
        s.c1 = c1max * rng.random::<f64>();
        s.c2 = lo + (hi - lo) * rng.random::<f64>();
        let an = s.analysis();
        let mats = [
            ("M11", an.m11(s.c1)),
            ("M12", an.m12(s.c1)),
            ("M21", an.m21(s.c2)),
            ("M22", an.m22(s.c2)),
            ("W1", an.w1(s.c1)),
            ("W2 (6.41)", an.w2(s.c2, W2Variant::Printed)),
        ];
        if let Some((name, m)) = mats.iter().find(|(_, m)| !pd(m)) {
            return Outcome::violated(
                format!(
                    "(6.8)–(6.10) hold but {name} is not positive definite (λ_min = {:.3e})",
                    lambda_min2(m)
                ),
                json!({ "points_checked": used, "sampler": BROAD }),
                json!({ "point": s.json(), "matrix": name, "value": m2_json(m), "c2_interval": [lo, hi] }),
            );
        }
        prop_pd += pd(&an.w2(s.c2, W2Variant::Proposition)) as usize;
        let r = pd(&an.w2(s.c2, W2Variant::Rederived));
        rederived_pd += r as usize;
        if !r && s.gamma < 1.0 {
            rederived_fail_gamma_lt_1 += 1;
        }
    }
    if used == 0 {
        return Outcome::not_checked("no sampled point had non-empty (6.8)–(6.10) intervals");
    }
    Outcome::holds_on_samples(
        format!(
            "M11, M12, M21, M22, W1, W2 (6.41) ≻ 0 at all {used} points satisfying (6.8)–(6.10) (of {tried} drawn; {BROAD}); Prop 6.1's W2 ≻ 0 at {prop_pd}, the re-derived W2 at {rederived_pd}"
        ),
        json!({
            "samples": used, "points": used, "drawn": tried, "sampler": BROAD, "seed": ctx.seed,
            "w2_proposition_pd": prop_pd, "w2_rederived_pd": rederived_pd,
            "w2_rederived_not_pd_with_gamma_below_1": rederived_fail_gamma_lt_1,
            "why": "App. E's conditions are Sylvester's criterion for the printed matrices; Prop 6.1's W2 adds c2k_R(1/λ_min − 1/λ_max) ≥ 0 to W2[0,0]; the re-derived σ is smaller than the printed one only when γ ≥ 1",
        }),
    )
}

/// Sec 6.5 pd-conditions: It suffices that M11, M12, M21, M22, W1, W2 be positive definite, which (6.8)–(6.10) ensure (App. E).
pub fn sec_6_5_pd_conditions(ctx: &AuditContext) -> Outcome {
    check_pd_conditions(ctx, c2_interval_text)
}

// ---- Sec. 7.2 ----------------------------------------------------------------------------------

/// Whether (6.11) (κ = 1) can hold for the audited gains: a certificate that it cannot
/// (bounds::obstruction, optimiser-free), else the tuned witness, else no decision.
pub(crate) type Tuner = fn(&Analysis, W2Variant) -> Option<bounds::tuning::Tuning>;

fn tune_final(an: &Analysis, v: W2Variant) -> Option<bounds::tuning::Tuning> {
    bounds::tuning::tune(an, v, Criterion::Final, false, 9)
}

pub(crate) fn check_gains_admissible(an: &Analysis, what: &str, tuner: Tuner) -> Outcome {
    let per: Vec<Value> = W2Variant::ALL
        .iter()
        .map(|&v| {
            let t = tuner(an, v);
            let ob = an.obstruction(v, Criterion::Final, false);
            json!({ "variant": format!("{v:?}"), "tuned": t, "obstruction": ob,
                    "c1_interval": an.c1_interval().ok().map(|i| i.upper), "c2_interval": an.c2_interval(v).ok().map(|i| (i.lower, i.upper)) })
        })
        .collect();
    let v = W2Variant::WORKING;
    let evidence = json!({ "gains": an.gains, "params": an.params, "per_W2_statement": per });
    if an.c1_interval().is_err() || an.c2_interval(v).is_err() {
        return Outcome::violated(
            format!(
                "{what}: no (c1, c2) satisfies (6.8)–(6.10) (c1 interval {:?}, c2 interval {:?})",
                an.c1_interval().err(),
                an.c2_interval(v).err()
            ),
            evidence.clone(),
            json!({ "gains": an.gains, "params": an.params }),
        );
    }
    if let Some(t) = tuner(an, v)
        && t.holds
    {
        return Outcome::verified(
            format!(
                "{what}: (c1, c2) = ({:.5}, {:.5}) satisfies (6.8)–(6.11) with margin {:.3e} (re-derived W2)",
                t.c1, t.c2, t.objective
            ),
            evidence,
        );
    }
    let impossible: Vec<_> = W2Variant::ALL
        .iter()
        .filter_map(|&w| {
            an.obstruction(w, Criterion::Final, false)
                .filter(|o| o.impossible)
                .map(|o| (w, o))
        })
        .collect();
    match impossible.iter().find(|(w, _)| *w == v) {
        Some((_, o)) => {
            let wt = an.w12(0.0)[(1, 0)] + an.w21(0.0)[(1, 0)];
            Outcome::violated(
                format!(
                    "{what}: (6.11) fails for every admissible (c1, c2): ‖W̃‖ ≥ W̃[v, e_R] = k_pe_p^max + mg + γk_R + W21[1,0] = {wt:.3} for any c1, c2, so ‖W̃‖² ≥ {:.3}, while 4λ_min(W1)λ_min(W2) ≤ 4·W1[0,0]·W2[1,1] ≤ {:.4} over the intervals (certificate, no optimiser); impossible under {} of 3 W2 statements",
                    o.bad_lower,
                    o.good_upper,
                    impossible.len()
                ),
                evidence,
                json!({ "gains": an.gains, "params": an.params, "certificate": o,
                        "w_tilde_v_eR_entry": wt, "reproduce": "bounds::Analysis::obstruction(W2Variant::Rederived, Criterion::Final, false)" }),
            )
        }
        None => Outcome::not_checked(format!(
            "{what}: the tuner found no (c1, c2) satisfying (6.11) but no certificate rules it out; undecided"
        )),
    }
}

/// (7.6): Gains k_p = 0.55, k_v = 2.06, k_R = 8.16, k_ω = 0.7 lie in the admissible set 𝒢 ((6.8)–(6.11) satisfiable by some c1, c2).
pub fn eq_7_6(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    match audited_analysis(ctx) {
        Ok(an) => check_gains_admissible(&an, "(7.6) ∈ 𝒢", tune_final),
        Err(o) => o,
    }
}

/// Sec 7.2 gains-sufficient: 'The gains selected in (7.6) are sufficient to guarantee closed-loop stability in accordance with Proposition 6.1' (c1, c2 satisfying (6.11) exist).
pub fn sec_7_2_gains_sufficient(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    let mut o = check_gains_admissible(&an, "gains (7.6) sufficient by Prop 6.1", tune_final);
    let block = an.obstruction(W2Variant::WORKING, Criterion::Block, false);
    let free = an.obstruction(W2Variant::WORKING, Criterion::Final, true);
    if let Value::Object(m) = &mut o.evidence {
        m.insert("block_criterion_obstruction".into(), json!(block));
        m.insert("kappa_free_obstruction".into(), json!(free));
    }
    o.annotate("not even Sec. 8.2's block criterion or a weight κ on V2 rescues (6.11) for these gains (certificates in evidence); whether the equilibrium is nonetheless stable is a separate question (linearisation)")
}

/// Sec 7.2 c1-max: c1^max = 0.346885 — reproduced only with an unstated ψ.
pub fn sec_7_2_c1_max(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    let at_params = an.c1_interval().map(|iv| iv.upper).ok();
    let at_01 = {
        let mut a = an;
        a.params.psi = 0.1;
        a.c1_interval().ok().map(|i| i.upper)
    };
    let sol = reproduction::solve_psi(an.plant, an.gains, PRINTED_C1_MAX);
    let evidence = json!({
        "printed": PRINTED_C1_MAX, "c1_max_at_audit_params": at_params, "psi_audit": an.params.psi,
        "psi_roots": sol.roots, "psi_rounding_interval": sol.rounding_interval,
        "gravity_assumed": an.plant.gravity,
        "c1_max_at_psi_0.1": at_01,
    });
    match sol.roots.first() {
        Some(&r) => Outcome::unstated(
            format!(
                "c1^max = {PRINTED_C1_MAX} is reproduced (to 6 decimals) only with ψ = {r:.10} ({} root in (0,1); rounding interval {:?}, which contains ψ = 0.1), but the thesis never states ψ; with the audit's ψ = {} c1^max = {}",
                if sol.unique() {
                    "unique"
                } else {
                    "not a unique"
                },
                sol.rounding_interval,
                an.params.psi,
                at_params.map_or("none".into(), |x| format!("{x:.6}"))
            ),
            evidence,
        ),
        None => Outcome::violated(
            format!("no ψ ∈ (0, 1) gives c1^max = {PRINTED_C1_MAX} for the gains (7.6)"),
            evidence.clone(),
            evidence,
        ),
    }
}

/// Runs the (δ, ω^max) solver under each W2 statement.
fn c2_reproductions(an: &Analysis) -> Vec<reproduction::C2Reproduction> {
    W2Variant::ALL
        .iter()
        .map(|&v| reproduction::solve_c2(an.plant, an.gains, v, PRINTED_C2_INTERVAL))
        .collect()
}

fn reproductions_json(rs: &[reproduction::C2Reproduction]) -> Value {
    json!(rs.iter().map(|r| json!({
        "variant": format!("{:?}", r.variant),
        "reproducing_admissible": r.reproducing().map(|s| json!({ "delta": s.delta, "omega_max": s.omega_max, "lower": s.lower, "upper": s.upper, "rounding_half_width": s.rounding_half_width })).collect::<Vec<_>>(),
        "all_solutions": r.solutions.iter().map(|s| json!({ "delta": s.delta, "omega_max": s.omega_max, "admissible": s.admissible, "rounds_to_target": s.rounds_to_target })).collect::<Vec<_>>(),
    })).collect::<Vec<_>>())
}

/// Sec 7.2 c2-interval: [c2^min, c2^max] = [0.181705, 0.219184] — reproduced only with unstated δ, ω^max.
pub fn sec_7_2_c2_interval(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    let rs = c2_reproductions(&an);
    let at = |v: W2Variant| {
        an.c2_interval(v)
            .ok()
            .map(|iv| (round6(iv.lower), round6(iv.upper)))
    };
    let evidence = json!({
        "printed": PRINTED_C2_INTERVAL,
        "at_audit_params": { "printed_W2": at(W2Variant::Printed), "prop_6_1_W2": at(W2Variant::Proposition), "rederived_W2": at(W2Variant::Rederived), "delta": an.params.delta, "omega_max": an.params.omega_max },
        "solutions": reproductions_json(&rs),
    });
    let reproducing: Vec<String> = rs
        .iter()
        .flat_map(|r| {
            r.reproducing().map(move |s| {
                format!(
                    "{:?} W2: δ = {:.5e}, ω^max = {:.5}",
                    r.variant, s.delta, s.omega_max
                )
            })
        })
        .collect();
    if reproducing.is_empty() {
        return Outcome::violated(
            "no admissible (δ, ω^max) reproduces the printed c2 interval under any W2 statement",
            evidence.clone(),
            evidence,
        );
    }
    Outcome::unstated(
        format!(
            "[{}, {}] is reproduced only with unstated δ, ω^max: {}; the re-derived W2 would need δ < 0",
            PRINTED_C2_INTERVAL.0,
            PRINTED_C2_INTERVAL.1,
            reproducing.join("; ")
        ),
        evidence,
    )
}

/// Does the thesis text state a value "<symbol> = <digit>" anywhere?
fn text_states_value(text: &str, symbol: &str) -> bool {
    text.match_indices(symbol).any(|(i, _)| {
        let rest = text[i + symbol.len()..].trim_start();
        // "\psi_" or "\psi^" is another symbol; only a bare "\psi = 0.1" counts.
        rest.strip_prefix('=')
            .map(|r| r.trim_start().starts_with(|c: char| c.is_ascii_digit()))
            .unwrap_or(false)
    })
}

/// Sec 7.2 psi-unstated: ψ is not stated; which ψ the printed c1^max needs.
pub fn sec_7_2_psi_unstated(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    let sol = reproduction::solve_psi(an.plant, an.gains, PRINTED_C1_MAX);
    let stated = ctx
        .thesis_text
        .as_deref()
        .map(|t| text_states_value(t, "\\psi"));
    let evidence = json!({
        "text_states_psi_value": stated, "psi_roots": sol.roots, "unique": sol.unique(),
        "rounding_interval": sol.rounding_interval, "assumed_in_audit": an.params.psi,
        "solver": "bounds::reproduction::solve_psi (4000-point grid over (0,1), bisection)",
    });
    if stated == Some(true) {
        return Outcome::verified("the thesis states a value of ψ", evidence);
    }
    match sol.roots.first() {
        Some(&r) => Outcome::unstated(
            format!(
                "ψ is never given a value; ψ = {r:.10} ({}) reproduces c1^max = {PRINTED_C1_MAX}, and ψ = 0.1 lies in its rounding interval {:?}; the audit assumes ψ = {}",
                if sol.unique() {
                    "unique root"
                } else {
                    "several roots"
                },
                sol.rounding_interval,
                an.params.psi
            ),
            evidence,
        ),
        None => Outcome::unstated(
            "ψ is never given a value, and no ψ ∈ (0,1) reproduces the printed c1^max",
            evidence,
        ),
    }
}

/// Sec 7.2 delta-omega-unstated: δ and ω^max are not stated; which values the printed c2 interval needs.
pub fn sec_7_2_delta_omega_unstated(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    let rs = c2_reproductions(&an);
    let text = ctx.thesis_text.as_deref();
    let stated = text.map(|t| {
        (
            text_states_value(t, "\\delta"),
            text_states_value(t, "\\omega^{\\max}"),
        )
    });
    let summary: Vec<String> = rs
        .iter()
        .map(|r| {
            let s: Vec<_> = r.reproducing().collect();
            match s.len() {
                0 => format!(
                    "{:?} W2: none admissible ({} with δ < 0)",
                    r.variant,
                    r.solutions.iter().filter(|s| !s.admissible).count()
                ),
                1 => format!(
                    "{:?} W2: unique (δ, ω^max) = ({:.5e}, {:.5})",
                    r.variant, s[0].delta, s[0].omega_max
                ),
                k => format!("{:?} W2: {k} solutions", r.variant),
            }
        })
        .collect();
    Outcome::unstated(
        format!(
            "δ and ω^max are never given values (text scan: {}); the printed c2 interval needs {}; the audit assumes δ = {:.5e}, ω^max = {:.5}",
            match stated {
                Some((false, false)) => "none stated",
                Some(_) => "a value appears",
                None => "thesis text not loaded",
            },
            summary.join("; "),
            an.params.delta,
            an.params.omega_max
        ),
        json!({ "text_states": stated, "solutions": reproductions_json(&rs), "solver": "bounds::reproduction::solve_c2 (120×120 grid over δ ∈ (−1,1) × ω^max ∈ [1e-4, 1e3], Newton)" }),
    )
}

/// Sec 7.2 design-psi-vs-simulations: the gains were designed for Ψ ≤ ψ (ψ from c1^max), but the manoeuvres reach
/// Ψ far above ψ while the text says "(6.7) holds".
pub fn sec_7_2_design_psi_vs_simulations(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    let sol = reproduction::solve_psi(an.plant, an.gains, PRINTED_C1_MAX);
    let design = sol.roots.first().copied().unwrap_or(an.params.psi);
    let ev = match model::simulation::Section73Evidence::compute() {
        Ok(e) => e,
        Err(e) => return Outcome::not_checked(format!("simulations could not run: {e}")),
    };
    let peaks: Vec<Value> = ev
        .max_psi
        .iter()
        .map(|m| json!({ "scenario": m.scenario, "max_psi": m.max_psi.value, "t": m.max_psi.t }))
        .collect();
    let worst = ev
        .max_psi
        .iter()
        .map(|m| m.max_psi.value)
        .fold(f64::NEG_INFINITY, f64::max);
    let evidence = json!({
        "design_psi_from_c1_max": design, "audit_psi": an.params.psi, "peaks": peaks,
        "psi_initial_7_3_3": ev.initial_psi_7_3_3.computed,
        "texts": { "7.2": "c1^max = 0.346885 (needs ψ ≈ 0.1: Ψ ≤ 0.1 for the design)", "7.3": "Ψ < 1 throughout, so (6.7) holds" },
    });
    if worst > design {
        Outcome::inconsistent(
            format!(
                "the gains were admitted for Ψ ≤ ψ = {design:.4} (the ψ behind c1^max), but the Sec. 7.3 manoeuvres reach Ψ = {worst:.3} (max over 7.3.1–7.3.3, simulated) while the text cites only (6.7) Ψ < 1 as the condition that holds; Prop 6.1's bounds with ψ = {design:.2} do not cover those states"
            ),
            evidence,
        )
    } else {
        Outcome::verified(
            format!("the simulated Ψ stays below the design ψ = {design:.4}"),
            evidence,
        )
    }
}

// ---- Sec. 8.2 ----------------------------------------------------------------------------------

/// Sec. 8.2 (i): M ≻ 0 is sufficient (−zᵀMz is the (6.43) bound) and less conservative than
/// (6.11): (6.11) ∧ W1, W2 ≻ 0 ⇒ M ≻ 0 on random matrices, with strict examples; then M at the
/// audited gains with tuned (c1, c2). `implication` is the claimed implication (the control flips it).
pub(crate) fn check_block(ctx: &AuditContext, implication: fn(bool, bool) -> bool) -> Outcome {
    let mut rng = ctx.rng("Sec 8.2 block-criterion");
    let n = ctx.budget.max(1);
    let (mut premise, mut strict) = (0usize, 0usize);
    let mut counter = None;
    let sym_pd = |rng: &mut ChaCha8Rng| {
        let t: f64 = rng.random_range(0.0..std::f64::consts::PI);
        let q = Matrix2::new(t.cos(), -t.sin(), t.sin(), t.cos());
        let l = Matrix2::new(
            10f64.powf(rng.random_range(-2.0..2.0)),
            0.0,
            0.0,
            10f64.powf(rng.random_range(-2.0..2.0)),
        );
        q * l * q.transpose()
    };
    for _ in 0..n {
        let w1 = sym_pd(&mut rng);
        let w2 = sym_pd(&mut rng);
        let wt = Matrix2::from_fn(|_, _| super::sample::normal(&mut rng))
            * 10f64.powf(rng.random_range(-2.0..1.0));
        let (l1, l2, nn) = (lambda_min2(&w1), lambda_min2(&w2), operator_norm2(&wt));
        let final_holds = l1 > 0.0 && l2 > 0.0 && nn * nn < 4.0 * l1 * l2;
        let m = block(&w1, &wt, &w2);
        let block_holds = lambda_min4(&m) > 0.0;
        premise += final_holds as usize;
        strict += (block_holds && !final_holds) as usize;
        if !implication(final_holds, block_holds) && counter.is_none() {
            counter = Some(
                json!({ "W1": m2_json(&w1), "W2": m2_json(&w2), "W_tilde": m2_json(&wt), "final_6_11": final_holds, "block": block_holds }),
            );
        }
    }
    // Sufficiency: −[z1; z2]ᵀ M [z1; z2] equals the (6.43) right-hand side (bounds code).
    let base = audited_analysis(ctx).ok();
    let mut worst = 0.0f64;
    for _ in 0..n {
        let s = draw(base.as_ref(), &mut rng);
        let an = s.analysis();
        let (z1, z2) = (
            nalgebra::Vector2::new(rng.random_range(0.0..2.0), rng.random_range(0.0..2.0)),
            nalgebra::Vector2::new(rng.random_range(0.0..2.0), rng.random_range(0.0..2.0)),
        );
        let z = nalgebra::Vector4::new(z1[0], z1[1], z2[0], z2[1]);
        let m = an.block_matrix_weighted(s.c1, s.c2, W2Variant::Printed, 1.0);
        let lhs = -(z.transpose() * m * z)[0];
        let rhs = an.v_dot_bound(z1, z2, s.c1, s.c2, W2Variant::Printed);
        worst = worst.max(super::rel(&[lhs], &[rhs]));
    }
    let mut evidence = json!({
        "samples": n, "random_matrices": n, "sampler": "W1, W2 = Q diag(10^U[-2,2]) Qᵀ (Q a random planar rotation), W̃ ~ N(0,1)·10^U[-2,1]",
        "satisfying_6_11": premise, "block_only_strict": strict,
        "quadratic_form_identity": { "points": n, "max_relative_residual": worst, "tolerance": ctx.tolerance },
    });
    if let Some(an) = base {
        let per: Vec<Value> = [W2Variant::Printed, W2Variant::WORKING].iter().map(|&v| {
            let t = bounds::tuning::tune(&an, v, Criterion::Block, false, 9);
            let ob = an.obstruction(v, Criterion::Block, false);
            json!({ "variant": format!("{v:?}"), "tuned": t, "lambda_min_M": t.map(|t| lambda_min4(&an.block_matrix_weighted(t.c1, t.c2, v, 1.0))), "obstruction": ob })
        }).collect();
        evidence["audited_gains"] = json!(per);
    }
    if let Some(c) = counter {
        return Outcome::violated(
            "(6.11) ∧ W1, W2 ≻ 0 holds but M is not positive definite",
            evidence,
            c,
        );
    }
    if worst > ctx.tolerance {
        return Outcome::violated(
            format!("−zᵀMz differs from the (6.43) bound (relative residual {worst:.3e})"),
            evidence.clone(),
            evidence,
        );
    }
    let at_gains = base.map(|an| {
        let t = bounds::tuning::tune(&an, W2Variant::WORKING, Criterion::Block, false, 9);
        match t {
            Some(t) => format!(
                "for the audited gains the best λ_min(M) = {:.4e} at (c1, c2) = ({:.4}, {:.4}): {}",
                t.objective,
                t.c1,
                t.c2,
                if t.holds {
                    "M ≻ 0"
                } else {
                    "M is not positive definite either"
                }
            ),
            None => "no search box for the audited gains".into(),
        }
    });
    Outcome::holds_on_samples(
        format!(
            "−[z1;z2]ᵀM[z1;z2] equals the (6.43) bound at {n} points (tol {:e}); (6.11) ∧ W1, W2 ≻ 0 ⇒ M ≻ 0 at all {premise} of {n} random matrix triples meeting (6.11), and M ≻ 0 without (6.11) at {strict} (strictly less conservative); {}",
            ctx.tolerance,
            at_gains.unwrap_or_default()
        ),
        evidence,
    )
}

fn block(w1: &Matrix2<f64>, wt: &Matrix2<f64>, w2: &Matrix2<f64>) -> Matrix4<f64> {
    let mut m = Matrix4::zeros();
    let half = wt * -0.5;
    m.fixed_view_mut::<2, 2>(0, 0).copy_from(w1);
    m.fixed_view_mut::<2, 2>(0, 2).copy_from(&half);
    m.fixed_view_mut::<2, 2>(2, 0).copy_from(&half.transpose());
    m.fixed_view_mut::<2, 2>(2, 2).copy_from(w2);
    m
}

/// Sec 8.2 block-criterion: M = [[W1, −W̃/2], [−W̃ᵀ/2, W2]] ≻ 0 is a single sufficient test for V̇ < 0, less conservative than W1, W2 ≻ 0 with (6.11).
pub fn sec_8_2_block_criterion(ctx: &AuditContext) -> Outcome {
    check_block(ctx, |final_holds, block_holds| !final_holds || block_holds)
}

/// Sec. 8.2 (ii): tune (c1, c2) for the (6.11) margin within (6.8)–(6.10); the returned pair is
/// legal and no point of a fine grid beats it. `tuner` is the tuner (the control passes a bad one).
pub(crate) fn check_tuning(
    ctx: &AuditContext,
    tuner: fn(&Analysis, W2Variant) -> Option<bounds::tuning::Tuning>,
) -> Outcome {
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    let v = W2Variant::WORKING;
    let Some(t) = tuner(&an, v) else {
        return Outcome::not_checked(
            "(6.8)–(6.10) leave no (c1, c2) box to tune over for these gains",
        );
    };
    let Some(bx) = bounds::tuning::search_box(&an, v, Criterion::Final) else {
        return Outcome::not_checked("no search box");
    };
    let legal = t.c1 > bx[0].0 && t.c1 < bx[0].1 && t.c2 > bx[1].0 && t.c2 < bx[1].1;
    let g = 40usize;
    let mut best_grid = (f64::NEG_INFINITY, 0.0, 0.0);
    for i in 1..g {
        for j in 1..g {
            let c1 = bx[0].0 + (bx[0].1 - bx[0].0) * i as f64 / g as f64;
            let c2 = bx[1].0 + (bx[1].1 - bx[1].0) * j as f64 / g as f64;
            let m = an.final_condition(c1, c2, v).margin;
            if m > best_grid.0 {
                best_grid = (m, c1, c2);
            }
        }
    }
    let beaten = best_grid.0 > t.objective + 1e-9 * t.objective.abs().max(1.0);
    let evidence = json!({
        "variant": "re-derived W2 (working)", "samples": (g - 1) * (g - 1), "tuned": t, "box": bx, "legal": legal,
        "grid": { "points": (g - 1) * (g - 1), "best": best_grid.0, "at": [best_grid.1, best_grid.2] },
        "block_criterion_tuned": bounds::tuning::tune(&an, v, Criterion::Block, false, 9),
    });
    if !legal || beaten {
        return Outcome::violated(
            format!(
                "the tuned (c1, c2) = ({:.5}, {:.5}) is {}",
                t.c1,
                t.c2,
                if !legal {
                    "outside (6.8)–(6.10)"
                } else {
                    "beaten by a grid point"
                }
            ),
            evidence,
            json!({ "tuned": t, "grid_best": [best_grid.1, best_grid.2, best_grid.0] }),
        );
    }
    Outcome::holds_on_samples(
        format!(
            "tuning (grid + Nelder–Mead) returns a legal (c1, c2) = ({:.5}, {:.5}) with (6.11) margin {:.4e}, unbeaten by a {}-point grid; (6.11) {} at the optimum",
            t.c1,
            t.c2,
            t.objective,
            (g - 1) * (g - 1),
            if t.holds { "holds" } else { "still fails" }
        ),
        evidence,
    )
}

/// Sec 8.2 tuning: c1, c2 can be tuned automatically: maximise the (6.11) margin subject to (6.8)–(6.10); the result is legal and as close as possible to (6.11).
pub fn sec_8_2_tuning(ctx: &AuditContext) -> Outcome {
    check_tuning(ctx, |an, v| {
        bounds::tuning::tune(an, v, Criterion::Final, false, 9)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
    }

    #[test]
    fn appendix_e_verdicts() {
        let c = ctx();
        for (id, f) in [
            ("(E.1)", eq_e_1 as fn(&AuditContext) -> Outcome),
            ("(E.2)", eq_e_2),
            ("(E.3)", eq_e_3),
            ("(E.4)", eq_e_4),
            ("(E.5)", eq_e_5),
            ("(E.6)", eq_e_6),
            ("(E.7)", eq_e_7),
            ("(E.8)", eq_e_8),
            ("(E.9)", eq_e_9),
            ("(E.10)", eq_e_10),
            ("Remark 6", remark_6),
            ("(6.8)", eq_6_8),
            ("(6.9)", eq_6_9),
            ("(6.10)", eq_6_10),
        ] {
            let o = f(&c);
            assert_eq!(o.verdict, Verdict::Verified, "{id}: {}", o.summary);
        }
        assert_eq!(sec_6_5_pd_conditions(&c).verdict, Verdict::HoldsOnSamples);
    }

    #[test]
    fn eq_6_11_is_judged_for_the_audited_gains_not_by_its_coding() {
        // Verdict rule 6: the two codings agree (conformance), yet the verdict is the condition's
        // for the gains (7.6) — a certified failure, so not `verified`.
        let c = ctx();
        let o = eq_6_11(&c);
        assert_eq!(o.verdict, Verdict::Violated, "{}", o.summary);
        assert!(o.evidence["obstruction"]["impossible"].as_bool().unwrap());
        assert!(o.evidence["conformance"].is_object());
    }

    #[test]
    fn negative_controls_of_appendix_e() {
        let c = ctx();
        let v = |o: Outcome| o.verdict;
        assert_eq!(
            v(check_e1(&c, |s| (2.0 * s.m * s.kp).sqrt())),
            Verdict::Violated
        );
        assert_eq!(
            v(check_e2(&c, |s| s.c1 < s.kv * (1.0 - s.e()))),
            Verdict::Violated
        );
        assert_eq!(
            v(check_e3(&c, |s| (s.jmax * s.kr).sqrt())),
            Verdict::Violated
        );
        assert_eq!(
            v(check_e4(&c, |s| (s.jmin * s.kr).sqrt())),
            Verdict::Violated
        );
        assert_eq!(
            v(check_e5(&c, |s| s.c2
                < s.kw
                    / (1.0
                        + s.kv * s.gamma * s.alpha() * (s.beta() + s.kw)))),
            Verdict::Violated
        );
        assert_eq!(v(check_e6(&c, W2Variant::Rederived)), Verdict::Violated);
        assert_eq!(v(check_e6(&c, W2Variant::Proposition)), Verdict::Violated);
        assert_eq!(
            v(check_abc(&c, "neg", 0, W2Variant::Rederived)),
            Verdict::Violated
        );
        assert_eq!(
            v(check_e10(&c, |a, b, d| (
                (b - d.sqrt()) / a,
                (b + d.sqrt()) / a
            ))),
            Verdict::Violated
        );
        assert_eq!(v(check_remark6(&c, |d| d > 0.0)), Verdict::Violated);
    }

    #[test]
    fn negative_controls_of_prop_6_1_conditions() {
        let c = ctx();
        // (6.8) with the det W1 term dropped admits c1 where W1 is indefinite.
        let o = check_6_8(&c, |s| (s.m * s.kp).sqrt().min(s.kv * (1.0 - s.e())));
        assert_eq!(o.verdict, Verdict::Violated);
        // (6.10) without c2,− (only W2[0,0] > 0) admits c2 with det W2 ≤ 0.
        let no_minus = |s: &Sym| {
            c2_interval_text(s).map(|(_, hi)| {
                let al = s.alpha();
                (s.kv * s.jmax * al * (s.m * s.g + s.kr * s.gamma), hi)
            })
        };
        assert_eq!(
            check_c2_conditions(&c, "neg", no_minus).verdict,
            Verdict::Violated
        );
        assert_eq!(check_pd_conditions(&c, no_minus).verdict, Verdict::Violated);
        // (6.9) without c2,+ likewise.
        let no_plus = |s: &Sym| {
            c2_interval_text(s).map(|(lo, _)| {
                let al = s.alpha();
                let hi = (s.jmin * s.kr)
                    .sqrt()
                    .min(s.kw / (1.0 + s.kv * s.gamma * al * (s.beta() + s.kw)));
                (lo, hi)
            })
        };
        assert_eq!(
            check_c2_conditions(&c, "neg+", no_plus).verdict,
            Verdict::Violated
        );
    }

    #[test]
    fn thesis_gains_fail_6_11_with_a_certificate() {
        let c = ctx();
        for f in [
            eq_7_6 as fn(&AuditContext) -> Outcome,
            sec_7_2_gains_sufficient,
        ] {
            let o = f(&c);
            assert_eq!(o.verdict, Verdict::Violated, "{}", o.summary);
            assert!(o.counterexample.as_ref().unwrap()["certificate"]["impossible"] == json!(true));
        }
        // Controls of the verdict logic (no admissible gains are known for any plant: a random
        // search of 2e5 broad points found none): a witness is accepted.
        let an = audited_analysis(&c).unwrap();
        let witness: Tuner = |an, v| {
            let mut t = tune_final(an, v)?;
            t.holds = true;
            Some(t)
        };
        assert_eq!(
            check_gains_admissible(&an, "control", witness).verdict,
            Verdict::Verified
        );
    }

    #[test]
    fn sec72_numbers_are_unstated() {
        let c = ctx();
        for f in [
            sec_7_2_c1_max as fn(&AuditContext) -> Outcome,
            sec_7_2_psi_unstated,
        ] {
            let o = f(&c);
            assert_eq!(o.verdict, Verdict::Unstated, "{}", o.summary);
        }
        assert!(!text_states_value("where \\psi_1 = 3 and \\psi^2", "\\psi"));
        assert!(text_states_value("we take \\psi = 0.1 here", "\\psi"));
    }

    #[test]
    fn sec72_solvers_and_simulations() {
        let c = ctx();
        assert_eq!(sec_7_2_c2_interval(&c).verdict, Verdict::Unstated);
        assert_eq!(sec_7_2_delta_omega_unstated(&c).verdict, Verdict::Unstated);
        assert_eq!(
            sec_7_2_design_psi_vs_simulations(&c).verdict,
            Verdict::Inconsistent
        );
    }

    #[test]
    fn block_criterion_and_tuning() {
        let c = ctx();
        let o = sec_8_2_block_criterion(&c);
        assert_eq!(o.verdict, Verdict::HoldsOnSamples, "{}", o.summary);
        // Control: the converse (M ≻ 0 ⇒ (6.11)) is false and must be flagged.
        let o = check_block(&c, |final_holds, block_holds| !block_holds || final_holds);
        assert_eq!(o.verdict, Verdict::Violated);
        assert_eq!(sec_8_2_tuning(&c).verdict, Verdict::HoldsOnSamples);
        // Control: a "tuner" that returns a corner of the box is beaten by the grid or illegal.
        let o = check_tuning(&c, |an, v| {
            let bx = bounds::tuning::search_box(an, v, Criterion::Final)?;
            let (c1, c2) = (bx[0].1 * 0.99, bx[1].1 - 0.01 * (bx[1].1 - bx[1].0));
            Some(bounds::tuning::Tuning {
                criterion: Criterion::Final,
                c1,
                c2,
                kappa: 1.0,
                objective: an.final_condition(c1, c2, v).margin,
                holds: false,
            })
        });
        assert_eq!(o.verdict, Verdict::Violated);
    }
}
