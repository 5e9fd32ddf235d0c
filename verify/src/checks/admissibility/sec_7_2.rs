//! Sec. 7.2: the gains (7.6), the printed c1^max and c2 interval, the unstated ψ, δ, ω^max, and the
//! design ψ against the simulated manoeuvres.

use super::*;

// ---- Sec. 7.2 ----------------------------------------------------------------------------------

/// Whether (6.11) (κ = 1) can hold for the audited gains: a certificate that it cannot
/// (bounds::obstruction, optimiser-free), else the tuned witness, else no decision.
pub(crate) type Tuner = fn(&Analysis, W2Variant) -> Option<bounds::tuning::Tuning>;

pub(super) fn tune_final(an: &Analysis, v: W2Variant) -> Option<bounds::tuning::Tuning> {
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
pub(super) fn c2_reproductions(an: &Analysis) -> Vec<reproduction::C2Reproduction> {
    W2Variant::ALL
        .iter()
        .map(|&v| reproduction::solve_c2(an.plant, an.gains, v, PRINTED_C2_INTERVAL))
        .collect()
}

pub(super) fn reproductions_json(rs: &[reproduction::C2Reproduction]) -> Value {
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
pub(super) fn text_states_value(text: &str, symbol: &str) -> bool {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// What "the text states a value" means (the verdicts of the Sec 7.2 checks are pinned by
    /// tests/reviewed_verdicts.tsv and the audit snapshots).
    #[test]
    fn a_stated_value_is_found_and_a_subscripted_one_is_not() {
        assert!(!text_states_value("where \\psi_1 = 3 and \\psi^2", "\\psi"));
        assert!(text_states_value("we take \\psi = 0.1 here", "\\psi"));
    }
}
