//! App. E: the positive-definiteness conditions (E.1)–(E.10) and Remark 6, each against Sylvester's
//! criterion on the printed matrices.

use super::*;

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

pub(super) fn e5_condition(s: &Sym) -> bool {
    e5_conjuncts(s).iter().all(|&c| c)
}

/// (E.5)'s three conditions in print order: the lower bound on c2 (Sylvester's W2[0,0] > 0), the
/// upper bound (W2[1,1] > 0, implied by the other two, so only testable one by one) and det W2 > 0.
fn e5_conjuncts(s: &Sym) -> [bool; 3] {
    let al = s.alpha();
    [
        s.c2 > s.kv * s.jmax * al * (s.m * s.g + s.kr * s.gamma),
        s.c2 < s.kw / (1.0 + s.kv * s.gamma * al * (s.beta() + s.kw)),
        w2_printed(s).determinant() > 0.0,
    ]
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
    crate::checks::identity_on_samples(ctx, id, BROAD, |rng| {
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
        let r = crate::checks::rel(&[code[which]], &[t[which]])
            .max(crate::checks::rel(&[structure[which]], &[t[which]]));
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

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
    }

    /// (E.5) condition by condition: the first is W2[0,0] > 0 and the second W2[1,1] > 0 of the
    /// printed W2 (6.41), at broad points where the entry is not within rounding of 0. The (E.5)
    /// check itself cannot see the second: with the other two it is implied.
    #[test]
    fn eq_e_5_conditions_are_the_diagonal_minors_of_the_printed_w2() {
        let mut rng = ctx().rng("E.5 conjuncts");
        let (mut seen, mut upper_binding) = (0, 0);
        for _ in 0..2000 {
            let s = Sym::random(&mut rng);
            let w = w2_printed(&s);
            let [lower, upper, _] = e5_conjuncts(&s);
            for (k, cond) in [(0, lower), (1, upper)] {
                if w[(k, k)].abs() > 1e-9 * (s.kw + s.c2) {
                    assert_eq!(
                        cond,
                        w[(k, k)] > 0.0,
                        "W2[{k},{k}] = {} at {s:?}",
                        w[(k, k)]
                    );
                    seen += 1;
                }
            }
            upper_binding += usize::from(!upper);
        }
        assert!(seen > 3000 && upper_binding > 100, "{seen} {upper_binding}");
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
}
