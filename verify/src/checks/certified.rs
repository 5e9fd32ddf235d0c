//! Certified verdicts (issue 14, parts 5–6): the scalar claims proved or refuted by interval
//! branch-and-bound (`bounds::certified::claims`), and the thesis's V near hover
//! (`bounds::certified::thesis_v`). A certificate is only trusted when its negative control
//! behaves (the weakened form is refuted, or the corrected control is proved); an inconclusive
//! run falls back to the sampled check, annotated.

use bounds::certified::claims::{ClaimCertificate, certified_claim, certify};
use bounds::certified::prover::{Budget, ProofOutcome};
use bounds::certified::thesis_v::{LmiVerdict, thesis_v_near_hover};
use serde_json::{Value, json};

use crate::checks::lyapunov_matrices::audited_analysis;
use crate::checks::{lyapunov_algebra as la, printed_controller as pc};
use crate::judge::{AuditContext, Outcome};

/// The claims whose variables are the whole state (vectors, R, R_d, ω_d): not reducible to a few
/// scalars, they stay sampled.
pub const FULL_STATE_CLAIMS: &[&str] = &[
    "(6.23)", "(6.24)", "(6.25)", "(6.26)", "(6.27)", "(6.28)", "(6.31)", "(6.32)", "(6.33)",
    "(6.34)", "(6.35)", "(6.36)", "(6.37)", "(6.40)", "(6.43)", "(C.4)", "(D.8)", "(D.9)",
    "(D.11)",
];

fn evidence(cert: &ClaimCertificate) -> Value {
    json!({
        "method": "interval branch-and-bound (inari, outward rounding), split widest variable",
        "statement": cert.proof.statement,
        "variables": cert.proof.variables,
        "region_boxes": cert.proof.region,
        "budget": cert.proof.budget,
        "outcome": cert.proof.outcome,
        "reduction": cert.reduction,
        "negative_control": { "weakening": cert.weakening, "statement": cert.control.statement, "outcome": cert.control.outcome },
        "full_state_claims_stay_sampled": FULL_STATE_CLAIMS,
    })
}

/// Runs the certified prover on `label`; `control_must_prove` says whether the control is a
/// corrected form (must prove) or a weakened one (must be refuted). `fallback` is the sampled
/// check used when the prover is inconclusive or its control misbehaves.
fn certified(
    ctx: &AuditContext,
    label: &str,
    control_must_prove: bool,
    fallback: fn(&AuditContext) -> Outcome,
) -> Outcome {
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    let Some(claim) = certified_claim(label) else {
        return fallback(ctx);
    };
    let cert = certify(&claim, &an, Budget::default());
    let control_ok = if control_must_prove {
        cert.control.proved()
    } else {
        cert.control.refuted()
    };
    if !control_ok {
        return fallback(ctx).annotate(&format!(
            "certified prover not trusted here: its negative control ({}) did not behave",
            cert.weakening
        ));
    }
    match &cert.proof.outcome {
        ProofOutcome::Proved {
            boxes,
            max_depth,
            min_slack,
        } => Outcome::verified(
            format!(
                "proved by interval branch-and-bound: {boxes} boxes, depth ≤ {max_depth}, smallest certified slack {min_slack:.3e}; control ({}) refuted",
                cert.weakening
            ),
            evidence(&cert),
        ),
        ProofOutcome::Refuted {
            point,
            slack_upper,
            lhs,
            rhs,
            ..
        } => Outcome::violated(
            format!(
                "certified counterexample: rhs − lhs ≤ {slack_upper:.3e} < 0 (lhs ≈ {lhs:.4}, rhs ≈ {rhs:.4}) at a realisable point"
            ),
            evidence(&cert),
            json!({ "variables": cert.proof.variables, "point": point, "certified_slack_upper": slack_upper }),
        ),
        ProofOutcome::Inconclusive {
            boxes, undecided, ..
        } => fallback(ctx).annotate(&format!(
            "certified prover inconclusive ({boxes} boxes, {undecided} undecided): stays sampled"
        )),
    }
}

/// Sec 6.5 v-upper-bound: V ≤ λ_max(M12)‖z1‖² + λ_max(M22)‖z2‖², certified.
pub fn sec_6_5_v_upper_bound(ctx: &AuditContext) -> Outcome {
    certified(
        ctx,
        "Sec 6.5 v-upper-bound",
        false,
        crate::checks::proof_chain::v_upper_bound,
    )
}

/// Sec 6.5 v-lower-bound: λ_min(M11)‖z1‖² + λ_min(M21)‖z2‖² ≤ V, certified (the control is the bound with 0.1 in front, which must prove).
pub fn sec_6_5_v_lower_bound(ctx: &AuditContext) -> Outcome {
    certified(ctx, "Sec 6.5 v-lower-bound", true, la::v_lower_bound)
}

/// App E sqrt-comparison: sqrt(λ_min(J)k_R) < sqrt(λ_max(J)k_R·2/(2 − ψ)) at the audited J and ψ, every k_R > 0, certified.
pub fn app_e_sqrt_comparison(ctx: &AuditContext) -> Outcome {
    certified(ctx, "App E sqrt-comparison", false, pc::sqrt_comparison)
}

fn lmi_json(v: &LmiVerdict) -> Value {
    serde_json::to_value(v).unwrap_or(Value::Null)
}

/// Sec 6.5 thesis-V-near-hover: Part 5, κ = 1 (the thesis's V, Prop 6.1): does any admissible (c1, c2) make V decrease near
/// hover? Violated with the Farkas certificate when no (c1, c2) does.
pub fn sec_6_5_thesis_v_near_hover(ctx: &AuditContext) -> Outcome {
    let Some(v) = thesis_v_near_hover(&ctx.platform, &ctx.gains, &ctx.params) else {
        return Outcome::not_checked("the platform is not hoverable or has no γ: no V to test");
    };
    let ev = json!({ "kappa_one": lmi_json(&v.kappa_one), "free_kappa": lmi_json(&v.free_kappa),
        "admissible": v.admissible, "spectral_abscissa": v.spectral_abscissa, "enclosure": v.enclosure });
    match &v.kappa_one {
        LmiVerdict::Infeasible(c) => Outcome::violated(
            format!(
                "for no (c1, c2) in (6.8)–(6.10) is V̇ < 0 near hover: Farkas certificate with {} directions, certified sup {:.3e} < 0 (best λ-margin {:.3e}); {}",
                c.directions.len(),
                c.certified_sup,
                c.best_margin,
                if v.free_kappa.is_feasible() {
                    "a weight κ on V2 repairs it (Sec 8.2)"
                } else {
                    "no κ repairs it either"
                }
            ),
            ev.clone(),
            json!({ "directions_with_Vdot_positive": c.directions, "enclosure": v.enclosure }),
        ),
        LmiVerdict::Feasible(f) => Outcome::holds_on_samples(
            format!(
                "V̇ < 0 near hover at c1 = {:.4}, c2 = {:.4} (κ = 1), certified by interval Cholesky for every A in the enclosure ({})",
                f.c1, f.c2, v.enclosure
            ),
            ev,
        ),
        LmiVerdict::Inconclusive { why, .. } => {
            Outcome::not_checked(format!("inconclusive: {why}"))
        }
    }
}

/// Sec 8.2 weighted-V-near-hover: Part 5, κ free (Sec 8.2): some admissible (c1, c2) and κ ∈ [1e-4, 1e4] make V decrease near hover.
/// `holds_on_samples`-grade until the Jacobian enclosure is rigorous (see the evidence).
pub fn sec_8_2_weighted_v_near_hover(ctx: &AuditContext) -> Outcome {
    let Some(v) = thesis_v_near_hover(&ctx.platform, &ctx.gains, &ctx.params) else {
        return Outcome::not_checked("the platform is not hoverable or has no γ: no V to test");
    };
    let ev = json!({ "free_kappa": lmi_json(&v.free_kappa), "admissible": v.admissible,
        "spectral_abscissa": v.spectral_abscissa, "enclosure": v.enclosure });
    match &v.free_kappa {
        // One witness point, checked by interval Cholesky; not `verified` while the Hessians of V
        // are enclosed by an f64 radius rather than rigorously (see the evidence).
        LmiVerdict::Feasible(f) => Outcome::holds_on_samples(
            format!(
                "V = V1 + κV2 decreases near hover at c1 = {:.4}, c2 = {:.4}, κ = {:.3}: P_V ≻ 0 and AᵀP_V + P_V A ≺ 0 by interval Cholesky (pivots ≥ {:.3e}, {:.3e}) at 1 witness point — {}",
                f.c1, f.c2, f.kappa, f.p_pivot, f.vdot_pivot, v.enclosure
            ),
            {
                let mut ev = ev;
                ev["samples"] = json!(1);
                ev["sampler"] = json!(
                    "one witness (c1, c2, κ) found by a zooming grid of the admissible box, checked by interval Cholesky"
                );
                ev
            },
        ),
        LmiVerdict::Infeasible(c) => Outcome::violated(
            format!(
                "no admissible (c1, c2, κ) makes V decrease near hover: Farkas certificate, sup {:.3e} < 0",
                c.certified_sup
            ),
            ev.clone(),
            json!({ "directions": c.directions }),
        ),
        LmiVerdict::Inconclusive { why, .. } => {
            Outcome::not_checked(format!("inconclusive: {why}"))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    #[test]
    fn certified_verdicts_on_the_thesis_platform() {
        let ctx = AuditContext::thesis_default();
        assert_eq!(sec_6_5_v_upper_bound(&ctx).verdict, Verdict::Verified);
        assert_eq!(sec_6_5_v_lower_bound(&ctx).verdict, Verdict::Violated);
        assert_eq!(app_e_sqrt_comparison(&ctx).verdict, Verdict::Verified);
        assert_eq!(sec_6_5_thesis_v_near_hover(&ctx).verdict, Verdict::Violated);
        assert_eq!(
            sec_8_2_weighted_v_near_hover(&ctx).verdict,
            Verdict::HoldsOnSamples
        );
    }
}
