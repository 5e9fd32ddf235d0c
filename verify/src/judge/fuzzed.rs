//! The one sampler of the proof chain of Ch. 6 / App. C–D: the audit's checks for the labels that
//! `fuzz::CLAIMS` covers call the fuzz claim here (random search + Nelder–Mead + shrinking), with
//! the audit's seed and a budget that grows until the verdict is stable, and turn its report into
//! an [`Outcome`]. `hoverproof fuzz` runs the same claims; `tests/fuzz_agreement.rs` checks that the
//! two give the same verdict, claim for claim.
//!
//! Verdict rules applied here (docs/audit-json.md, "Verdict rules"):
//! - a sampled inequality is at most `holds_on_samples` (N, the sampler and the region in the
//!   evidence);
//! - a claim is judged under the premises the thesis states for it: a violation found only where a
//!   premise stated for the step (App. D's |r̂1ᵀf̂_r| ≤ δ, ‖f_r‖ ≥ mg) fails is not a violation of the
//!   step — it is recorded in the evidence, and the finding that 𝒟 does not imply the premise sits
//!   at the premise's own entry (`App D heading-delta-premise`, `App D fr-min-mg-premise`).

use fuzz::engine::run_claim;
use fuzz::report::{ClaimReport, Verdict as FuzzVerdict};
use fuzz::{Budget, Setup};
use serde_json::{Value, json};

use super::{AnalysisParams, AuditContext, Outcome, Verdict};

/// Base random samples per claim = this × `ctx.budget` (the default audit: 10 000 per claim).
pub const SAMPLES_PER_BUDGET_UNIT: usize = 10;
/// The budget doubles at most this many times (so at most 2^k × the base).
pub const MAX_DOUBLINGS: u32 = 4;
/// Adversarial phase of every audit run: the `hoverproof fuzz` defaults (4 starts × 400 iterations).
pub const LOCAL_STARTS: usize = 4;
/// Nelder–Mead iterations per start.
pub const LOCAL_ITERS: u64 = 400;

/// The fuzz budget with `samples` random samples and the default adversarial phase.
pub fn budget(samples: usize) -> Budget {
    Budget {
        samples: samples.max(1),
        seconds: None,
        local_starts: LOCAL_STARTS,
        local_iters: LOCAL_ITERS,
        progress: false,
    }
}

/// The fuzz setup of the audited platform, gains and parameters (the thesis setup, exactly what
/// `hoverproof fuzz` uses, when the audit is on the thesis platform with the reproduction params).
pub fn setup(ctx: &AuditContext) -> Result<Setup, String> {
    if ctx.thesis_platform && ctx.params == AnalysisParams::thesis_reproduction() {
        return Setup::thesis().map_err(|e| e.to_string());
    }
    Setup::new(
        &ctx.platform,
        &ctx.gains,
        ctx.params,
        fuzz::DEFAULT_V_MAX,
        fuzz::setup::ParamsProvenance {
            source: "audit context".into(),
            assumed: vec![format!(
                "sampler bound |v| < {} m/s (D leaves v free)",
                fuzz::DEFAULT_V_MAX
            )],
        },
    )
    .map_err(|e| e.to_string())
}

/// The speed at which the controller stops being defined on the sampled ball: f_r = −k_p e_p −
/// k_v v + mg e3 can vanish once k_p e_p^max + k_v ‖v‖ ≥ mg, where R_d (5.5) is undefined. The
/// sampler's cap on ‖v‖ (𝒟 does not bound v) is reported beside it.
pub fn controller_defined_speed(s: &Setup) -> f64 {
    let a = &s.analysis;
    ((a.plant.weight() - a.gains.kp * a.params.ep_max) / a.gains.kv).max(0.0)
}

/// The verdict the audit gives a fuzz report (the rule shared by the audit and the agreement test).
pub fn verdict_of(r: &ClaimReport) -> Verdict {
    match &r.verdict {
        FuzzVerdict::HoldsOnSamples { .. } => Verdict::HoldsOnSamples,
        FuzzVerdict::Violated {
            under_premises: true,
            ..
        } => Verdict::Violated,
        FuzzVerdict::Violated {
            under_premises: false,
            ..
        } => {
            if r.assumptions_met.all_premises > 0 && r.violations_under_premises == 0 {
                Verdict::HoldsOnSamples
            } else {
                Verdict::NotChecked
            }
        }
    }
}

/// One run of fuzz claim `id` (or its weakened copy) with `samples` random samples.
pub fn run(
    ctx: &AuditContext,
    setup: &Setup,
    id: &str,
    samples: usize,
    weakened: bool,
) -> Result<ClaimReport, String> {
    let claim = fuzz::claim(id).ok_or_else(|| format!("fuzz has no claim {id}"))?;
    run_claim(claim, setup, &budget(samples), ctx.seed, weakened)
        .map(ClaimReport::without_timing)
        .map_err(|e| e.to_string())
}

/// Runs claim `id` with a growing budget: base N = 10 × `ctx.budget`, doubled until two successive
/// budgets give the same verdict (at most [`MAX_DOUBLINGS`] times). A reproduced counterexample
/// meeting every stated premise is final. Returns the last report and the budgets tried.
pub fn stable_report(
    ctx: &AuditContext,
    setup: &Setup,
    id: &str,
    weakened: bool,
) -> Result<(ClaimReport, Vec<(usize, Verdict)>), String> {
    let mut n = ctx.budget.max(1) * SAMPLES_PER_BUDGET_UNIT;
    let mut report = run(ctx, setup, id, n, weakened)?;
    let mut tried = vec![(n, verdict_of(&report))];
    for _ in 0..MAX_DOUBLINGS {
        if verdict_of(&report) == Verdict::Violated {
            break;
        }
        n *= 2;
        let next = run(ctx, setup, id, n, weakened)?;
        let (prev, cur) = (verdict_of(&report), verdict_of(&next));
        tried.push((n, cur));
        report = next;
        if prev == cur {
            break;
        }
    }
    Ok((report, tried))
}

/// The audit's outcome for fuzz claim `id`: the stable report turned into a verdict.
pub fn sampled(ctx: &AuditContext, id: &str) -> Outcome {
    sampled_with(ctx, id, false)
}

/// [`sampled`], or (`weakened`) its negative control: the claim's deliberately weakened copy.
pub fn sampled_with(ctx: &AuditContext, id: &str, weakened: bool) -> Outcome {
    let setup = match setup(ctx) {
        Ok(s) => s,
        Err(e) => {
            return Outcome::not_checked(format!(
                "no closed-loop setup for this platform/gains: {e}"
            ));
        }
    };
    match stable_report(ctx, &setup, id, weakened) {
        Ok((report, tried)) => outcome(&setup, &report, &tried),
        Err(e) => Outcome::not_checked(format!("fuzz engine: {e}")),
    }
}

/// A fuzz report (with the budgets tried) as an audit outcome.
pub fn outcome(setup: &Setup, r: &ClaimReport, tried: &[(usize, Verdict)]) -> Outcome {
    let under = r.assumptions_met.all_premises;
    let v_def = controller_defined_speed(setup);
    let evidence = json!({
        "engine": "fuzz::engine::run_claim: random samples (half uniform, a quarter boundary-biased, a quarter conditioned on the premises) + Nelder-Mead from the worst points, shrinking",
        "sampler": r.sampler, "samples": r.samples_tried, "adversarial_evaluations": r.adversarial_evaluations,
        "region_sampled": {
            "description": r.sampler,
            "ep_max": setup.analysis.params.ep_max, "psi": setup.analysis.params.psi,
            "omega_max": setup.analysis.params.omega_max,
            "omega_cap": "omega_max of the analysis (6.25): part of D (6.12), not a sampler choice",
            "v_max": setup.v_max,
            "v_cap": format!("D (6.12) leaves v free; the sampler caps |v| < {} m/s, below {:.3} m/s = (mg - k_p e_p^max)/k_v, beyond which f_r can vanish and R_d (5.5) is undefined", setup.v_max, v_def),
            "controller_defined_speed": v_def,
        },
        "budgets_tried": tried.iter().map(|(n, v)| json!({ "samples": n, "verdict": v.as_str() })).collect::<Vec<_>>(),
        "premises_stated_for_the_step": r.premises, "samples_meeting_all_premises": under,
        "violations": r.violations, "violations_meeting_all_premises": r.violations_under_premises,
        "worst_ratio": r.worst_ratio, "worst_ratio_meeting_premises": r.worst_ratio_under_premises,
        "setup": r.setup, "budget": r.budget, "weakened": r.weakened, "weakening": r.weakening,
    });
    let n = r.samples_tried;
    let adv = r.adversarial_evaluations;
    match (&r.verdict, verdict_of(r)) {
        (
            FuzzVerdict::Violated {
                first_failing_step, ..
            },
            Verdict::Violated,
        ) => Outcome::violated(
            format!(
                "violated while meeting every premise the thesis states for it ({} of {n} samples + {adv} adversarial evaluations); first failing step {}",
                r.violations,
                first_failing_step.as_deref().unwrap_or("none")
            ),
            evidence,
            r.counterexample
                .as_ref()
                .and_then(|c| serde_json::to_value(c).ok())
                .unwrap_or(Value::Null),
        ),
        (
            FuzzVerdict::Violated {
                broken_premises, ..
            },
            Verdict::HoldsOnSamples,
        ) => {
            let mut evidence = evidence;
            evidence["outside_the_premises"] = json!({
                "violations": r.violations, "broken_premises": broken_premises,
                "counterexample": r.counterexample,
                "finding_at": "the premise's own entry (App D heading-delta-premise / App D fr-min-mg-premise): D does not imply it",
            });
            Outcome::holds_on_samples(
                format!(
                    "holds on the {under} of {n} samples (+{adv} adversarial evaluations) meeting the premises the thesis states for it ({}); the {} violations found lie where a stated premise fails ({}), a finding at that premise",
                    r.premises.join(" & "),
                    r.violations,
                    broken_premises.join(" & ")
                ),
                evidence,
            )
        }
        (_, Verdict::HoldsOnSamples) => Outcome::holds_on_samples(
            format!(
                "holds on {n} samples + {adv} adversarial evaluations ({}); worst ratio {:.3e}",
                r.sampler, r.worst_ratio
            ),
            evidence,
        ),
        _ => Outcome::not_checked(format!(
            "no sample met every premise stated for the step ({}); violations only where one fails",
            r.premises.join(" & ")
        )),
    }
}
