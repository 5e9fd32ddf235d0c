//! The gain conditions of Prop 6.1: (6.8)–(6.11) and Sec. 6.5's positive-definiteness premise.

use super::*;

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

pub(super) fn c1_max_text(s: &Sym) -> f64 {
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
    let def = crate::checks::identity_on_samples(ctx, "(6.11)", BROAD, |rng| {
        let s = draw(base.as_ref(), rng);
        let an = s.analysis();
        let f = an.final_condition(s.c1, s.c2, W2Variant::Printed);
        let l1 = closed_min(&w1_printed(&s));
        let l2 = closed_min(&w2_printed(&s));
        let wt = crate::checks::lyapunov_matrices::w12_printed(&s)
            + crate::checks::lyapunov_matrices::w21_printed(&s);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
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

    /// Sec 6.5 pd-conditions: the evidence's "why" — the re-derived σ is below the printed one only
    /// when γ ≥ 1 — is what the counts show: no sampled point with γ < 1 has a re-derived W2 that is
    /// not positive definite.
    #[test]
    fn the_rederived_w2_fails_only_at_gamma_at_least_1() {
        let o = sec_6_5_pd_conditions(&ctx());
        assert_eq!(o.verdict, Verdict::HoldsOnSamples, "{}", o.summary);
        let e = &o.evidence;
        assert_eq!(e["w2_rederived_not_pd_with_gamma_below_1"], 0, "{e}");
        let used = e["samples"].as_u64().unwrap();
        let rederived = e["w2_rederived_pd"].as_u64().unwrap();
        assert!(rederived > 0 && rederived <= used, "{e}");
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
        // Each endpoint is compared on its own: a text interval off by 1e-6 (relative) at one end
        // only, too thin a sliver for the sampled equivalence, still differs from the code's.
        let nudge_lower = |s: &Sym| c2_interval_text(s).map(|(lo, hi)| (lo * (1.0 + 1e-6), hi));
        let nudge_upper = |s: &Sym| c2_interval_text(s).map(|(lo, hi)| (lo, hi * (1.0 - 1e-6)));
        for (salt, nudged) in [
            ("nudge-", nudge_lower as fn(&Sym) -> Option<(f64, f64)>),
            ("nudge+", nudge_upper),
        ] {
            let o = check_c2_conditions(&c, salt, nudged);
            assert_eq!(o.verdict, Verdict::Violated, "{salt}: {}", o.summary);
            let cx = o.counterexample.as_ref().unwrap();
            assert!(cx["point"].get("code").is_some(), "{salt}: {cx}");
        }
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
}
