//! Certified verdicts (issue 14, parts 5–6): the scalar claims proved or refuted by interval
//! branch-and-bound (`bounds::certified::claims`), and the thesis's V near hover
//! (`bounds::certified::thesis_v`). A certificate is only trusted when its negative control
//! behaves (the weakened form is refuted, or the corrected control is proved); an inconclusive
//! run falls back to the sampled check, annotated.

use bounds::certified::claims::{ClaimCertificate, certified_claim, certify};
use bounds::certified::prover::{Budget, ProofOutcome};
use bounds::certified::thesis_v::{LmiVerdict, ThesisVVerdict, thesis_v_near_hover};
use serde_json::{Value, json};

use crate::checks::lyapunov_matrices::audited_analysis;
use crate::checks::{lyapunov_algebra as la, printed_controller as pc};
use crate::judge::{AuditContext, Outcome};

/// The sampled inequality claims of the proof chain that are not written in the scalar form of
/// `bounds::certified::claims`, with the reason each stays sampled (said in its evidence).
pub const STAYS_SAMPLED: &[(&str, &str)] = &[
    (
        "(6.25)",
        "an operator norm of the 3×3 S(ω)J − k_ω I over ‖ω‖ ≤ ω^max (needs a certified largest singular value of a matrix family; not in the scalar form)",
    ),
    (
        "(6.26)",
        "a claim about the full state: ‖P⋆⊥ R F1 F2†‖ over R ∈ SO(3)",
    ),
    (
        "(6.27)",
        "a claim about the full state: X through R, R_d and f_r",
    ),
    (
        "(6.28)",
        "a claim about the full state: V̇1 along the closed loop",
    ),
    ("(6.31)", "a claim about the full state: C(R, R_d) and ω"),
    (
        "(6.32)",
        "a quadratic form in J⁻¹ over e_R ∈ ℝ³: J's eigenvalues are f64 (not enclosed)",
    ),
    (
        "(6.33)",
        "a bilinear form in J⁻¹ over (e_R, ω): J's eigenvalues are f64 (not enclosed)",
    ),
    ("(6.34)", "a claim about the full state: C, RᵀR_d and ω_d"),
    ("(6.35)", "a claim about the full state: RᵀR_d and ω_d"),
    ("(6.36)", "a claim about the full state: ω_d through ḟ_r"),
    (
        "(6.37)",
        "a claim about the full state: V̇2 along the closed loop",
    ),
    (
        "(6.40)",
        "a claim about the full state: V̇2 along the closed loop",
    ),
    (
        "(6.43)",
        "a claim about the full state: V̇ along the closed loop",
    ),
    (
        "(6.47)",
        "Rayleigh's bounds for J over ω ∈ ℝ³: λ_min(J), λ_max(J) are f64 eigenvalues (not enclosed), so a certificate would be about those numbers, not about J",
    ),
    (
        "(C.4)",
        "a claim about the full state: R, R_d and their rates",
    ),
    (
        "(D.8)",
        "a claim about the full state: the matrix I + (r̂1ᵀw3)/‖w3 × r̂1‖² w3 r̂1ᵀ over unit w3",
    ),
    ("(D.9)", "a claim about the full state: ω_d through ḟ̂_r"),
    ("(D.11)", "a claim about the full state: ω_d through ḟ_r"),
];

/// The claims that stay sampled (labels of [`STAYS_SAMPLED`]).
pub fn full_state_claims() -> Vec<&'static str> {
    STAYS_SAMPLED.iter().map(|&(l, _)| l).collect()
}

/// Annotates a sampled outcome of `label` with why it is not certified (a no-op for claims the
/// certified prover decides: their sampled check is only the fallback, annotated there).
pub fn why_sampled(label: &str, o: Outcome) -> Outcome {
    let Some((_, why)) = STAYS_SAMPLED.iter().find(|&&(l, _)| l == label) else {
        return o;
    };
    let mut o = o;
    if let Value::Object(map) = &mut o.evidence {
        map.insert("stays_sampled".into(), Value::String((*why).into()));
    }
    o.summary = format!("{}; stays sampled: {why}", o.summary);
    o
}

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
        "claims_that_stay_sampled": full_state_claims(),
    })
}

/// What a claim's negative control must do for the prover to be trusted on the claim.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Control {
    /// A weakened (false) form: the prover must refute it.
    MustRefute,
    /// A corrected form (true with room to spare): the prover must prove it.
    MustProve,
}

/// Runs the certified prover on `label`; `control` says whether the control is a corrected form
/// (must prove) or a weakened one (must be refuted). `fallback` is the sampled check used when the
/// prover is inconclusive or its control misbehaves.
fn certified(
    ctx: &AuditContext,
    label: &str,
    control: Control,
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
    let control_ok = match control {
        Control::MustProve => cert.control.proved(),
        Control::MustRefute => cert.control.refuted(),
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

macro_rules! certified_checks {
    ($($(#[$doc:meta])* $name:ident => $label:literal, $fallback:path;)*) => {
        $( $(#[$doc])* pub fn $name(ctx: &AuditContext) -> Outcome {
            certified(ctx, $label, Control::MustRefute, $fallback)
        } )*
    };
}

certified_checks! {
    /// (6.23): −c1(k_v/m)e_pᵀv ≤ c1(k_v/m)‖e_p‖‖v‖, certified (vector form).
    eq_6_23 => "(6.23)", crate::checks::proof_chain::eq_6_23_sampled;
    /// (6.24): ‖(c1/m)e_p + v‖ ≤ (c1/m)‖e_p‖ + ‖v‖, certified (vector form, squared).
    eq_6_24 => "(6.24)", crate::checks::proof_chain::eq_6_24_sampled;
    /// (6.44): ½z1ᵀM11z1 ≤ V1 ≤ ½z1ᵀM12z1, certified (vector form).
    eq_6_44 => "(6.44)", crate::checks::proof_chain::eq_6_44_sampled;
    /// (6.48): −c2‖e_R‖‖ω‖ ≤ c2e_Rᵀω ≤ c2‖e_R‖‖ω‖, certified (vector form).
    eq_6_48 => "(6.48)", crate::checks::proof_chain::eq_6_48_sampled;
    /// (6.49): ½‖e_R‖² ≤ Ψ, certified in Ψ (via (C.5), (C.6)).
    eq_6_49 => "(6.49)", crate::checks::proof_chain::eq_6_49_sampled;
    /// (6.51): Ψ ≤ ‖e_R‖²/(2 − ψ) under (6.50), certified in Ψ (via (C.6)).
    eq_6_51 => "(6.51)", crate::checks::proof_chain::eq_6_51_sampled;
    /// (6.52): ½‖e_R‖² ≤ Ψ ≤ ‖e_R‖²/(2 − ψ) under (6.50), certified in Ψ (via (C.6)).
    eq_6_52 => "(6.52)", crate::checks::proof_chain::eq_6_52_sampled;
    /// (6.53): ‖e_R‖ = sqrt(Ψ(2 − Ψ)) ≤ e_R^max under (6.50), certified in Ψ (the equality is (C.6)).
    eq_6_53 => "(6.53)", crate::checks::proof_chain::eq_6_53_sampled;
    /// (6.54): ½z2ᵀM21z2 ≤ V2 ≤ ½z2ᵀM22z2 under (6.50), certified (reduced variables).
    eq_6_54 => "(6.54)", crate::checks::proof_chain::eq_6_54_sampled;
    /// (6.57): ½z1ᵀM11z1 + ½z2ᵀM21z2 ≤ V ≤ ½z1ᵀM12z1 + ½z2ᵀM22z2 under (6.50), certified (both sides, reduced variables).
    eq_6_57 => "(6.57)", crate::checks::proof_chain::eq_6_57_sampled;
}

/// Sec 6.5 v-upper-bound: V ≤ λ_max(M12)‖z1‖² + λ_max(M22)‖z2‖², certified.
pub fn sec_6_5_v_upper_bound(ctx: &AuditContext) -> Outcome {
    certified(
        ctx,
        "Sec 6.5 v-upper-bound",
        Control::MustRefute,
        crate::checks::proof_chain::v_upper_bound,
    )
}

/// Sec 6.5 v-lower-bound: λ_min(M11)‖z1‖² + λ_min(M21)‖z2‖² ≤ V, certified (the control is the bound with 0.1 in front, which must prove).
pub fn sec_6_5_v_lower_bound(ctx: &AuditContext) -> Outcome {
    certified(
        ctx,
        "Sec 6.5 v-lower-bound",
        Control::MustProve,
        la::v_lower_bound,
    )
}

/// Sec 6.5 vdot-bound: V̇ ≤ −λ_min(W1)‖z1‖² + ‖W̃‖‖z1‖‖z2‖ − λ_min(W2)‖z2‖² at the audited W1, W̃, W2
/// over (6.8)–(6.10), certified (the three gaps factored as squares, `bounds::certified::claims`); the
/// sampled check over random matrices is the fallback.
pub fn sec_6_5_vdot_bound(ctx: &AuditContext) -> Outcome {
    certified(
        ctx,
        "Sec 6.5 vdot-bound",
        Control::MustRefute,
        la::sec_6_5_vdot_bound_sampled,
    )
}

/// App E sqrt-comparison: sqrt(λ_min(J)k_R) < sqrt(λ_max(J)k_R·2/(2 − ψ)) at the audited J and ψ, every k_R > 0, certified.
pub fn app_e_sqrt_comparison(ctx: &AuditContext) -> Outcome {
    certified(
        ctx,
        "App E sqrt-comparison",
        Control::MustRefute,
        pc::sqrt_comparison,
    )
}

fn lmi_json(v: &LmiVerdict) -> Value {
    serde_json::to_value(v).unwrap_or(Value::Null)
}

/// What the κ-verdicts rest on, in words: the exact equilibrium (Krawczyk box) or, in the
/// fallback, the chart point x = 0.
fn premise(v: &ThesisVVerdict) -> String {
    match &v.equilibrium {
        Some(e) => format!(
            "at the exact equilibrium x*, enclosed with its Jacobian and V's Hessians in a Krawczyk box of radius δ = {:.1e} (Cayley chart)",
            e.krawczyk.test.radius
        ),
        None => format!("not proof-grade: {FALLBACK_NOT_PROOF_GRADE}"),
    }
}

/// Why a feasible κ-free witness is not `verified`.
fn not_verified_because(v: &ThesisVVerdict) -> String {
    if v.equilibrium.is_none() {
        format!("not proof-grade: {FALLBACK_NOT_PROOF_GRADE}")
    } else {
        "not verified: the witness is not certainly inside (6.8)–(6.10) by interval evaluation of the intervals' ends".into()
    }
}

/// Evidence common to both κ-verdicts.
fn thesis_v_evidence(v: &ThesisVVerdict) -> Value {
    json!({ "kappa_one": lmi_json(&v.kappa_one), "free_kappa": lmi_json(&v.free_kappa),
        "admissible": v.admissible, "spectral_abscissa": v.spectral_abscissa,
        "enclosure": v.enclosure, "equilibrium": v.equilibrium, "negative_control": v.controls,
        "admissible_enclosure": v.admissible_enclosure, "witness_admissible": v.witness_admissible,
        "kappa_one_box": v.kappa_one_box })
}

/// Sec 6.5 thesis-V-near-hover: Part 5, κ = 1 (the thesis's V, Prop 6.1): does any admissible (c1, c2)
/// make V decrease near hover? Violated with the Farkas certificate when no (c1, c2) does. The
/// certificate is evaluated on A and V's Hessians enclosed over the Krawczyk box of the exact
/// equilibrium x* (so at Df(x*), Hess V(x*)): for every admissible (c1, c2) some listed u has
/// uᵀ(AᵀP_V + P_V A)u > 0 at x*, i.e. V̇ — less the rounding-level linear part of V at x* — is
/// positive along x* + εu for small ε. Without that box (the fallback) the summary says it is not
/// proof-grade.
pub fn sec_6_5_thesis_v_near_hover(ctx: &AuditContext) -> Outcome {
    match thesis_v_near_hover(&ctx.platform, &ctx.gains, &ctx.params) {
        Some(v) => thesis_v_outcome(&v),
        None => Outcome::not_checked("the platform is not hoverable or has no γ: no V to test"),
    }
}

/// The verdict of [`sec_6_5_thesis_v_near_hover`] for a computed [`ThesisVVerdict`].
fn thesis_v_outcome(v: &ThesisVVerdict) -> Outcome {
    let ev = thesis_v_evidence(v);
    if let Some(c) = v.controls.filter(|c| !c.all_rejected()) {
        return Outcome::not_checked(format!(
            "a negative control of the near-hover LMI was not rejected: {c:?}"
        ));
    }
    match &v.kappa_one {
        LmiVerdict::Infeasible(c) => Outcome::violated(
            format!(
                "for no (c1, c2) in (6.8)–(6.10) is V̇ < 0 near hover: Farkas certificate with {} directions, certified sup {:.3e} < 0 (best λ-margin {:.3e}), {}{}; {}",
                c.directions.len(),
                c.certified_sup,
                c.best_margin,
                premise(v),
                if v.equilibrium.is_some() && v.admissible_enclosure.is_some() {
                    ", on a (c1, c2) box enclosing (6.8)–(6.10) in interval arithmetic"
                } else {
                    ""
                },
                if v.free_kappa.is_feasible() {
                    "a weight κ on V2 repairs it (Sec 8.2)"
                } else {
                    "no κ repairs it either"
                }
            ),
            ev,
            json!({ "directions_with_Vdot_positive": c.directions, "enclosure": v.enclosure,
                "equilibrium": v.equilibrium }),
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

/// Why a κ-verdict is not proof-grade when the exact equilibrium could not be enclosed (the
/// fallback of `thesis_v_near_hover`; said in the summary and the evidence).
pub const FALLBACK_NOT_PROOF_GRADE: &str = "no Krawczyk box of the exact equilibrium was found, so A and the Hessians are enclosed at the chart point based at R_eq (the f64 R_d at rest), not at the exact equilibrium R_d(0), which differs by the measured base-point defect; that offset is not propagated into the enclosures (the Hessian derivation assumes R_d(0) = R_eq)";

/// Sec 8.2 weighted-V-near-hover: Part 5, κ free (Sec 8.2): some admissible (c1, c2) and κ ∈ [1e-4, 1e4]
/// make V decrease near hover. `verified` when the witness is certified on enclosures over the
/// Krawczyk box of the exact equilibrium x* of the chart closed loop (f64 platform data, exact
/// arithmetic) and every run-time negative control is rejected: then P_V(x*) = Hess V(x*) ≻ 0 and
/// Hess V(x*) Df(x*) + Df(x*)ᵀ Hess V(x*) ≺ 0, i.e. Ṽ = V − ∇V(x*)ᵀ(x − x*) (V less its linear
/// part at x*, which is rounding: x* and V's minimiser differ because the f64 data satisfy the
/// thesis's identities only to ≈ 1e-15) is a strict local Lyapunov function of x* (∇Ṽ(x*) = 0,
/// Hess Ṽ̇(x*) = P_V A + AᵀP_V exactly). `holds_on_samples` in the fallback (enclosures at x = 0,
/// [`FALLBACK_NOT_PROOF_GRADE`]).
pub fn sec_8_2_weighted_v_near_hover(ctx: &AuditContext) -> Outcome {
    match thesis_v_near_hover(&ctx.platform, &ctx.gains, &ctx.params) {
        Some(v) => weighted_v_outcome(&v),
        None => Outcome::not_checked("the platform is not hoverable or has no γ: no V to test"),
    }
}

/// The verdict of [`sec_8_2_weighted_v_near_hover`] for a computed [`ThesisVVerdict`].
fn weighted_v_outcome(v: &ThesisVVerdict) -> Outcome {
    let ev = thesis_v_evidence(v);
    if let Some(c) = v.controls.filter(|c| !c.all_rejected()) {
        return Outcome::not_checked(format!(
            "a negative control of the near-hover LMI was not rejected: {c:?}"
        ));
    }
    match (&v.free_kappa, &v.equilibrium) {
        (LmiVerdict::Feasible(f), Some(e)) if v.witness_admissible == Some(true) => {
            Outcome::verified(
                format!(
                    "V = V1 + κV2 decreases near hover at c1 = {:.4}, c2 = {:.4}, κ = {:.3}: P_V ≻ 0 and AᵀP_V + P_V A ≺ 0 by interval Cholesky (pivots ≥ {:.3e}, {:.3e}) {} — Hess V(x*), Df(x*) enclosed over it (widths ≤ {:.1e}, {:.1e}); witness inside (6.8)–(6.10) by interval evaluation; to second order at x*, V less its rounding-level linear part there (|∇ of V's pieces| ≤ {:.1e} on the box) is a strict local Lyapunov function",
                    f.c1,
                    f.c2,
                    f.kappa,
                    f.p_pivot,
                    f.vdot_pivot,
                    premise(v),
                    e.h_width,
                    e.a_width,
                    e.piece_gradient_bound
                ),
                ev,
            )
        }
        // One witness point at x = 0, which is not the exact equilibrium, or a witness whose
        // membership in (6.8)–(6.10) is not decided in intervals: not `verified`.
        (LmiVerdict::Feasible(f), _) => Outcome::holds_on_samples(
            format!(
                "V = V1 + κV2 decreases near hover at c1 = {:.4}, c2 = {:.4}, κ = {:.3}: P_V ≻ 0 and AᵀP_V + P_V A ≺ 0 by interval Cholesky (pivots ≥ {:.3e}, {:.3e}) at 1 witness point — {}; {}",
                f.c1,
                f.c2,
                f.kappa,
                f.p_pivot,
                f.vdot_pivot,
                v.enclosure,
                not_verified_because(v)
            ),
            {
                let mut ev = ev;
                ev["not_verified_because"] = json!(not_verified_because(v));
                ev["samples"] = json!(1);
                ev["sampler"] = json!(
                    "one witness (c1, c2, κ) found by a zooming grid of the admissible box, checked by interval Cholesky"
                );
                ev
            },
        ),
        (LmiVerdict::Infeasible(c), _) => Outcome::violated(
            format!(
                "no admissible (c1, c2, κ) makes V decrease near hover: Farkas certificate, sup {:.3e} < 0, {}",
                c.certified_sup,
                premise(v)
            ),
            ev,
            json!({ "directions": c.directions, "equilibrium": v.equilibrium }),
        ),
        (LmiVerdict::Inconclusive { why, .. }, _) => {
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
        for check in [
            eq_6_23, eq_6_24, eq_6_44, eq_6_48, eq_6_49, eq_6_51, eq_6_52, eq_6_53, eq_6_54,
            eq_6_57,
        ] {
            let o = check(&ctx);
            assert_eq!(o.verdict, Verdict::Verified, "{}", o.summary);
            assert!(o.evidence["negative_control"]["outcome"]["result"] == "refuted");
        }
        assert_eq!(sec_6_5_thesis_v_near_hover(&ctx).verdict, Verdict::Violated);
        assert_eq!(sec_6_5_vdot_bound(&ctx).verdict, Verdict::Verified);
        let w = sec_8_2_weighted_v_near_hover(&ctx);
        assert_eq!(w.verdict, Verdict::Verified, "{}", w.summary);
        assert!(w.summary.contains("exact equilibrium"), "{}", w.summary);
        let t = sec_6_5_thesis_v_near_hover(&ctx);
        assert!(t.summary.contains("exact equilibrium"), "{}", t.summary);
        for o in [&w, &t] {
            let k = &o.evidence["equilibrium"]["krawczyk"]["test"];
            assert_eq!(k["contained"], true);
            assert!(k["radius"].as_f64().unwrap() < 1e-12);
            for c in ["small_box_rejected", "moved_box_rejected"] {
                assert_eq!(o.evidence["negative_control"][c], true, "{c}");
            }
        }
    }

    /// The verdict logic's negative controls, on the thesis verdict with one premise removed: without
    /// the Krawczyk box (the fallback at x = 0) Sec 8.2 is not `verified` and both summaries say
    /// "not proof-grade"; a witness not certainly inside (6.8)–(6.10) is not `verified`; a negative
    /// control that was not rejected makes both `not_checked`.
    #[test]
    fn the_near_hover_verdicts_need_every_premise() {
        let ctx = AuditContext::thesis_default();
        let v = thesis_v_near_hover(&ctx.platform, &ctx.gains, &ctx.params).unwrap();
        assert_eq!(weighted_v_outcome(&v).verdict, Verdict::Verified);
        let mut fallback = v.clone();
        fallback.equilibrium = None;
        let w = weighted_v_outcome(&fallback);
        assert_eq!(w.verdict, Verdict::HoldsOnSamples);
        assert!(w.summary.contains("not proof-grade"), "{}", w.summary);
        let t = thesis_v_outcome(&fallback);
        assert!(t.summary.contains("not proof-grade"), "{}", t.summary);
        let mut outside = v.clone();
        outside.witness_admissible = Some(false);
        assert_eq!(
            weighted_v_outcome(&outside).verdict,
            Verdict::HoldsOnSamples
        );
        outside.witness_admissible = None;
        assert_eq!(
            weighted_v_outcome(&outside).verdict,
            Verdict::HoldsOnSamples
        );
        let mut broken = v.clone();
        if let Some(c) = broken.controls.as_mut() {
            c.moved_box_rejected = false;
        }
        assert_eq!(weighted_v_outcome(&broken).verdict, Verdict::NotChecked);
        assert_eq!(thesis_v_outcome(&broken).verdict, Verdict::NotChecked);
    }

    /// A claim that stays sampled says why; a certified claim's sampled fallback does not.
    #[test]
    fn sampled_claims_say_why() {
        let o = Outcome::holds_on_samples("x", json!({}));
        let a = why_sampled("(6.26)", o.clone());
        assert!(a.evidence["stays_sampled"].is_string() && a.summary.contains("stays sampled"));
        assert_eq!(why_sampled("(6.57)", o.clone()).summary, o.summary);
    }
}
