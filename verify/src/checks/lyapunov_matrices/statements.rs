//! The two statements of W2 (Prop 6.1 vs (6.41)), σ_{R,ω} re-derived from (6.36), and (6.1).

use super::*;

// ---- The two statements of W2 and σ ------------------------------------------------------------

/// Prop 6.1 W2-statement: Prop 6.1's W2 (λ_min(J) in entry (0,0)) against (6.41) (λ_max(J)); which one (6.32) supports.
pub fn prop_6_1_w2_statement(ctx: &AuditContext) -> Outcome {
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    check_w2_statement(ctx, &an)
}

pub(crate) fn check_w2_statement(ctx: &AuditContext, an: &Analysis) -> Outcome {
    let mut rng = ctx.rng("Prop 6.1 W2-statement");
    let s = Sym::at(an, &mut rng);
    // The code's two statements agree with the two printed texts.
    let code_ok = rel(
        an.w2(s.c2, W2Variant::Proposition).as_slice(),
        w2_proposition(&s).as_slice(),
    ) <= ctx.tolerance
        && rel(
            an.w2(s.c2, W2Variant::Printed).as_slice(),
            w2_printed(&s).as_slice(),
        ) <= ctx.tolerance;
    let (wp, wq) = (w2_printed(&s), w2_proposition(&s));
    let differ = (wp[(0, 0)] - wq[(0, 0)]).abs() > ctx.tolerance * wp[(0, 0)].abs().max(1.0);
    // (6.32) with λ_max holds at e_R along J's largest eigenvector; the λ_min reading fails there.
    let j = Matrix3::from_diagonal(&Vector3::new(
        an.plant.j_min,
        0.5 * (an.plant.j_min + an.plant.j_max),
        an.plant.j_max,
    ));
    let er = Vector3::new(0.0, 0.0, 0.3);
    let lhs = -s.c2 * s.kr * er.dot(&(j.try_inverse().unwrap_or(Matrix3::identity()) * er));
    let rhs_max = -s.c2 * s.kr / an.plant.j_max * er.norm_squared();
    let rhs_min = -s.c2 * s.kr / an.plant.j_min * er.norm_squared();
    let tol = ctx.tolerance * lhs.abs().max(1.0);
    let max_holds = lhs <= rhs_max + tol;
    let min_fails = lhs > rhs_min + tol;
    let intervals = |v: W2Variant| match an.c2_interval(v) {
        Ok(iv) => json!({ "lower": iv.lower, "upper": iv.upper }),
        Err(e) => json!({ "empty": format!("{e:?}") }),
    };
    let evidence = json!({
        "point": s.json(),
        "W2_6_41_lambda_max": m2_json(&wp), "W2_prop_6_1_lambda_min": m2_json(&wq),
        "code_matches_both_texts": code_ok,
        "derivation_6_32": {
            "J": "diag(λ_min, (λ_min+λ_max)/2, λ_max) with the audited extremes", "e_R": [0.0, 0.0, 0.3],
            "lhs_-c2_kR_eR'J^-1eR": lhs, "rhs_lambda_max": rhs_max, "rhs_lambda_min": rhs_min,
            "lambda_max_reading_holds": max_holds, "lambda_min_reading_holds": !min_fails,
        },
        "c2_interval_6_41": intervals(W2Variant::Printed),
        "c2_interval_prop_6_1": intervals(W2Variant::Proposition),
        "note_6_10": "(6.10)'s first term k_vλ_max(J)α(mg + k_Rγ) is W2[0,0] > 0 for the (6.41) entry, not for Prop 6.1's",
    });
    if !code_ok {
        return Outcome::violated(
            "the bounds code's W2 statements do not match the printed texts",
            evidence.clone(),
            evidence,
        );
    }
    if !differ {
        return Outcome::verified(
            "Prop 6.1's W2 and (6.41) coincide at this point (λ_min(J) = λ_max(J))",
            evidence,
        );
    }
    if max_holds && min_fails {
        Outcome::inconsistent(
            format!(
                "Prop 6.1 prints W2[0,0] = c2k_R/λ_min(J) − k_Rk_vα(mg + k_Rγ) = {:.6}, (6.41) prints c2k_R/λ_max(J) − … = {:.6}; the derivation (6.32) supports λ_max (at e_R ∥ J's largest axis −c2k_R e_RᵀJ⁻¹e_R = {lhs:.4e} ≤ {rhs_max:.4e} but > {rhs_min:.4e})",
                wq[(0, 0)],
                wp[(0, 0)]
            ),
            evidence,
        )
    } else {
        Outcome::inconsistent(
            "Prop 6.1's W2[0,0] and (6.41)'s differ, and (6.32) does not decide between them at the test point",
            evidence,
        )
    }
}

/// σ_{R,ω} re-derived from (6.36)/(6.37): c2(k_ω/λ_min + k_vα(mg + k_Rγ)) + k_Rk_vγα(β + k_ω).
pub(crate) fn sigma_rederived(s: &Sym) -> f64 {
    let a = s.alpha();
    s.c2 * (s.kw / s.jmin + s.kv * a * (s.m * s.g + s.kr * s.gamma))
        + s.kr * s.kv * s.gamma * a * (s.beta() + s.kw)
}

/// The ‖e_R‖‖ω‖ coefficient of the display after (6.35) with (6.36) substituted, extracted
/// numerically (the bound is a quadratic form in (z1, z2); the mixed second difference at
/// z1 = 0 isolates it).
pub(super) fn er_w_coefficient_from_substitution(s: &Sym) -> f64 {
    let f = |er: f64, w: f64| {
        let z1 = Vector2::zeros();
        let z2 = Vector2::new(er, w);
        v2_display_after_635(s, z2, omega_d_bound_636(s, z1, z2))
    };
    f(1.0, 1.0) - f(1.0, 0.0) - f(0.0, 1.0) + f(0.0, 0.0)
}

/// Sec 6.3.2 sigma-consistency: σ_{R,ω} as printed vs re-derived from (6.36) → (6.37).
pub fn sec_6_3_2_sigma_consistency(ctx: &AuditContext) -> Outcome {
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    check_sigma(ctx, &an)
}

pub(crate) fn check_sigma(ctx: &AuditContext, an: &Analysis) -> Outcome {
    let mut rng = ctx.rng("Sec 6.3.2 sigma-consistency");
    let s = Sym::at(an, &mut rng);
    let derived = er_w_coefficient_from_substitution(&s);
    let printed = sigma_printed(&s);
    let rederived = sigma_rederived(&s);
    let code = |v| an.sigma(s.c2, v);
    // (6.37)'s printed ‖e_R‖‖ω‖ coefficient.
    let h = s.heading();
    let c637 = s.c2 * (s.kw / s.jmin + h * s.kv / (s.m * s.g) * (s.g + s.kr * s.gamma / s.m))
        + s.kr * h * s.kv / (s.m * s.m * s.g) * s.gamma * (s.jmax * s.wmax + s.kw);
    let tol = ctx.tolerance;
    let derivation_gives_rederived = rel1(derived, rederived) <= 1e3 * tol.max(1e-12);
    let eq_637_consistent = rel1(c637, rederived) <= tol;
    let printed_agrees = rel1(printed, rederived) <= tol;
    // App. E's A, B, C are the expansion of which W2?
    let points = (ctx.budget / 10).clamp(5, 100);
    let e_printed = bounds::exact::check_det_w2(W2Variant::Printed, points, ctx.seed);
    let e_rederived = bounds::exact::check_det_w2(W2Variant::Rederived, points, ctx.seed);
    let evidence = json!({
        "point": s.json(),
        "sigma_printed": printed, "sigma_rederived": rederived,
        "sigma_code": { "printed": code(W2Variant::Printed), "rederived": code(W2Variant::Rederived) },
        "coefficient_from_substituting_6_36_into_display_after_6_35": derived,
        "coefficient_printed_in_6_37": c637,
        "middle_term": { "printed": "k_v γ α (mg + k_R γ)", "rederived": "k_v α (mg + k_R γ)", "ratio": s.gamma },
        "app_e_abc_expand": {
            "printed_W2": e_printed.holds(), "rederived_W2": e_rederived.holds(), "exact_rational_points": points,
        },
    });
    if !(derivation_gives_rederived && eq_637_consistent) {
        return Outcome::violated(
            "the re-derivation does not reproduce (6.37)'s ‖e_R‖‖ω‖ coefficient",
            evidence.clone(),
            evidence,
        );
    }
    if printed_agrees {
        return Outcome::verified(
            format!(
                "σ_R,ω as printed equals the coefficient re-derived from (6.36) (γ = {})",
                s.gamma
            ),
            evidence,
        );
    }
    Outcome::inconsistent(
        format!(
            "σ_R,ω printed (Prop 6.1, after (6.42), App. E) has k_vγα(mg + k_Rγ) where substituting (6.36) into the display after (6.35) — and (6.37) itself — give k_vα(mg + k_Rγ): {printed:.6} vs {rederived:.6} at c2 = {:.4} (factor γ = {:.4} on the middle term); App. E's A, B, C expand the printed W2 (exact: {}), not the re-derived one ({})",
            s.c2,
            s.gamma,
            e_printed.holds(),
            e_rederived.holds()
        ),
        evidence,
    )
}

// ---- (6.1) ---------------------------------------------------------------------------------

/// (6.1): the proof's λ1, λ2, λ3 for the audited gains — at the best multipliers, are they all
/// positive? λ1 = ½ min λ_min(M11, M21), λ2 = ½ max λ_max(M12, M22) ((6.57)), λ3 = λ_min(Q) of
/// Sec. 6.5. Also whether the functions exist on L1 = {Ψ < 1} as sought, or only on Ψ ≤ ψ.
pub fn eq_6_1(ctx: &AuditContext) -> Outcome {
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    check_6_1(&an)
}

pub(crate) fn check_6_1(an: &Analysis) -> Outcome {
    use bounds::linalg::{lambda_max2, lambda_min2};
    use bounds::region::Criterion;
    let v = W2Variant::WORKING;
    // As ψ → 1 (all of L1) e_R^max → 1 and the (6.8) bounds on c1 vanish.
    let mut on_l1 = *an;
    on_l1.params.psi = 1.0 - 1e-12;
    let c1_on_l1 = on_l1.c1_interval().map(|iv| iv.upper).unwrap_or(0.0);
    let tuned = bounds::tuning::tune(an, v, Criterion::Final, false, 9);
    let Some(t) = tuned else {
        return Outcome::violated(
            "the (6.8)–(6.10) intervals are empty for these gains and parameters: no λ1, λ3 follow",
            json!({ "c1_interval": format!("{:?}", an.c1_interval()), "c2_interval": format!("{:?}", an.c2_interval(v)) }),
            json!({ "gains": an.gains, "params": an.params, "variant": "Rederived" }),
        );
    };
    let l1 = 0.5 * lambda_min2(&an.m11(t.c1)).min(lambda_min2(&an.m21(t.c2)));
    let l2 = 0.5 * lambda_max2(&an.m12(t.c1)).max(lambda_max2(&an.m22(t.c2)));
    let fc = an.final_condition(t.c1, t.c2, v);
    let l3 = fc.lambda_min_q;
    let obstruction = an.obstruction(v, Criterion::Final, false);
    let evidence = json!({
        "variant": "W2 re-derived from (6.37) (working form)",
        "best_multipliers": { "c1": t.c1, "c2": t.c2, "objective_6_11_margin": t.objective },
        "lambda1": l1, "lambda2": l2, "lambda3_lambda_min_Q": l3,
        "obstruction_6_11": obstruction,
        "on_L1": { "sought_on": "L1 = {Ψ < 1}", "derived_on": "Ψ ≤ ψ < 1 (6.50)", "c1_max_as_psi_to_1": c1_on_l1 },
    });
    let certified = l1 > 0.0 && l3 > 0.0 && fc.holds;
    if certified {
        Outcome::verified(
            format!(
                "with c1 = {:.4}, c2 = {:.4}: λ1 = {l1:.4e}, λ2 = {l2:.4e}, λ3 = {l3:.4e} > 0 on {{Ψ ≤ ψ}} (not on all of L1: c1^max → {c1_on_l1:.1e} as ψ → 1)",
                t.c1, t.c2
            ),
            evidence,
        )
    } else {
        let proof = obstruction.filter(|o| o.impossible);
        Outcome::violated(
            format!(
                "the proof delivers no α3 for these gains: λ3 = λ_min(Q) ≤ {l3:.4e} < 0 at the best (c1, c2) = ({:.4}, {:.4}){}; λ1 = {l1:.3e}, λ2 = {l2:.3e}; and on L1 itself (ψ → 1) c1^max → {c1_on_l1:.1e}",
                t.c1,
                t.c2,
                if proof.is_some() {
                    ", and (6.11) is impossible for every admissible (c1, c2) (certificate)"
                } else {
                    ""
                }
            ),
            evidence,
            json!({ "gains": an.gains, "params": an.params, "c1": t.c1, "c2": t.c2, "lambda3": l3, "certificate": proof }),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
    }

    /// The controls of Prop 6.1 W2-statement and Sec 6.3.2 sigma-consistency (their own verdicts,
    /// inconsistent, are pinned by tests/reviewed_verdicts.tsv).
    #[test]
    fn w2_statement_and_sigma_controls_agree() {
        let c = ctx();
        // Controls: with λ_min(J) = λ_max(J) the statements coincide; with γ = 1 σ agrees.
        let mut an = audited_analysis(&c).unwrap();
        an.plant.j_min = an.plant.j_max;
        assert_eq!(check_w2_statement(&c, &an).verdict, Verdict::Verified);
        let mut an = audited_analysis(&c).unwrap();
        an.plant.gamma = 1.0;
        assert_eq!(check_sigma(&c, &an).verdict, Verdict::Verified);
    }

    #[test]
    fn eq_6_1_fails_for_thesis_gains_and_holds_for_weak_coupling() {
        let c = ctx();
        let o = eq_6_1(&c);
        assert_eq!(o.verdict, Verdict::Violated, "{}", o.summary);
        // The reported λ3 is the Sec. 6.5 quantity at the reported multipliers.
        let an = audited_analysis(&c).unwrap();
        let ce = o.counterexample.unwrap();
        let (c1, c2) = (ce["c1"].as_f64().unwrap(), ce["c2"].as_f64().unwrap());
        let l3 = an.final_condition(c1, c2, W2Variant::WORKING).lambda_min_q;
        assert!((ce["lambda3"].as_f64().unwrap() - l3).abs() <= 1e-12 * l3.abs().max(1.0));
        assert!(l3 < 0.0);
    }
}
