//! The bounds code against the printed matrices and scalars: W1, W12, W2, W21, M11–M22
//! ((6.29)–(6.56)) and α, β ((6.38)–(6.39)).

use super::*;

// ---- Definitions: the bounds code against the printed formula ----------------------------------

/// A matrix the `bounds` crate computes and the printed formula it must equal.
pub(crate) type CodeFn = fn(&Analysis, &Sym) -> Matrix2<f64>;
pub(crate) type PrintedFn = fn(&Sym) -> Matrix2<f64>;

/// Compares `code` with `printed` at `ctx.budget` points (identity to `ctx.tolerance`).
pub(crate) fn matrix_definition(
    ctx: &AuditContext,
    salt: &str,
    code: CodeFn,
    printed: PrintedFn,
) -> Outcome {
    let base = audited_analysis(ctx).ok();
    identity_on_samples(ctx, salt, BROAD, |rng| {
        let s = Sym::draw(base.as_ref(), rng);
        let (a, b) = (code(&s.analysis(), &s), printed(&s));
        (
            rel(a.as_slice(), b.as_slice()),
            json!({ "point": s.json(), "code": m2_json(&a), "printed": m2_json(&b) }),
        )
    })
}

pub(crate) fn m2_json(m: &Matrix2<f64>) -> Value {
    json!([[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]])
}

/// (6.29): W1.
pub fn eq_6_29(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(ctx, "(6.29)", |an, s| an.w1(s.c1), w1_printed)).as_conformance()
}

/// (6.30): W12 (Prop 6.1 writes β + k_ω for λ_max(J)ω^max + k_ω: the same matrix by (6.39)).
pub fn eq_6_30(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(ctx, "(6.30)", |an, s| an.w12(s.c1), w12_printed)).as_conformance()
}

/// (6.41): W2 as printed (λ_max(J) in entry (0,0), σ as printed).
pub fn eq_6_41(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(
        ctx,
        "(6.41)",
        |an, s| an.w2(s.c2, W2Variant::Printed),
        w2_printed,
    )
    .annotate("the bounds code computes (6.41) exactly as printed; that the printed σ_{R,ω} does not follow from (6.37) is audited under Sec 6.3.2 sigma-consistency, and Prop 6.1's different W2[0,0] under Prop 6.1 W2-statement"))
    .as_conformance()
}

/// (6.42): W21, and that z1ᵀW21z2 is exactly the four cross terms of (6.37).
pub fn eq_6_42(ctx: &AuditContext) -> Outcome {
    let def = matrix_definition(ctx, "(6.42)", |an, s| an.w21(s.c2), w21_printed);
    if def.verdict != crate::judge::Verdict::Verified {
        return def;
    }
    let base = audited_analysis(ctx).ok();
    let cross = identity_on_samples(ctx, "(6.42) cross terms", BROAD, |rng| {
        let s = Sym::draw(base.as_ref(), rng);
        let (z1, z2) = (z(rng), z(rng));
        let form = z1.dot(&(s.analysis().w21(s.c2) * z2));
        let hand = cross_terms_637(&s, z1, z2);
        (
            rel(&[form], &[hand]),
            json!({ "point": s.json(), "z1": [z1[0], z1[1]], "z2": [z2[0], z2[1]] }),
        )
    });
    if cross.verdict != crate::judge::Verdict::Verified {
        return cross;
    }
    Outcome::verified(
        format!(
            "{}; and z1ᵀW21z2 equals the four ‖e_R‖‖e_p‖, ‖e_R‖‖v‖, ‖ω‖‖e_p‖, ‖ω‖‖v‖ terms of (6.37)",
            def.summary
        ),
        json!({ "definition": def.evidence, "cross_terms_of_6_37": cross.evidence }),
    )
}

/// (6.45): M11.
pub fn eq_6_45(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(ctx, "(6.45)", |an, s| an.m11(s.c1), m11_printed)).as_conformance()
}

/// (6.46): M12 (identical in Prop 6.1).
pub fn eq_6_46(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(ctx, "(6.46)", |an, s| an.m12(s.c1), m12_printed)).as_conformance()
}

/// (6.55): M21.
pub fn eq_6_55(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(ctx, "(6.55)", |an, s| an.m21(s.c2), m21_printed)).as_conformance()
}

/// (6.56): M22 (identical in Prop 6.1, where the text calls the pair "M12 and M21" but prints M12, M22).
pub fn eq_6_56(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(ctx, "(6.56)", |an, s| an.m22(s.c2), m22_printed)).as_conformance()
}

/// A scalar the `bounds` crate computes and the printed formula.
pub(super) fn scalar_definition(
    ctx: &AuditContext,
    salt: &str,
    code: fn(&Analysis) -> f64,
    printed: fn(&Sym) -> f64,
) -> Outcome {
    let base = audited_analysis(ctx).ok();
    identity_on_samples(ctx, salt, BROAD, |rng| {
        let s = Sym::draw(base.as_ref(), rng);
        let (a, b) = (code(&s.analysis()), printed(&s));
        (
            rel(&[a], &[b]),
            json!({ "point": s.json(), "code": a, "printed": b }),
        )
    })
}

/// (6.38): α = (1 + δ/(1 − δ²))/(m² g).
pub fn eq_6_38(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (scalar_definition(ctx, "(6.38)", Analysis::alpha, |s| {
        (1.0 + s.delta / (1.0 - s.delta * s.delta)) / (s.m * s.m * s.g)
    }))
    .as_conformance()
}

/// (6.39): β = λ_max(J) ω^max.
pub fn eq_6_39(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (scalar_definition(ctx, "(6.39)", Analysis::beta, |s| s.jmax * s.wmax)).as_conformance()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
    }

    #[test]
    fn wrong_printed_matrix_is_flagged() {
        // Negative controls: a sign slip, a dropped e_p^max term, λ_min for λ_max, a lost ½.
        let c = ctx();
        let wrong: [(CodeFn, PrintedFn); 4] = [
            (|an, s| an.w1(s.c1), |s| w1_printed(s).map(|x| x.abs())),
            (
                |an, s| an.w12(s.c1),
                |s| {
                    let mut m = w12_printed(s);
                    m[(1, 0)] -= s.kp * s.epmax;
                    m
                },
            ),
            (|an, s| an.w2(s.c2, W2Variant::Printed), w2_proposition),
            (
                |an, s| an.m22(s.c2),
                |s| {
                    let mut m = m22_printed(s);
                    m[(0, 0)] = s.kr / (2.0 - s.psi);
                    m
                },
            ),
        ];
        for (i, (code, printed)) in wrong.into_iter().enumerate() {
            let o = matrix_definition(&c, "neg", code, printed);
            assert_eq!(o.verdict, Verdict::Violated, "control {i}");
            assert!(o.counterexample.is_some());
        }
    }
}
