//! Each verdict rule of docs/audit-json.md ("Verdict rules") with a negative control.

use verify::judge::{AuditContext, Outcome, Verdict};
use verify::registry::find;

fn ctx() -> AuditContext {
    AuditContext::thesis_default().with_budget(100)
}

fn run(id: &str) -> Outcome {
    find(id)
        .unwrap_or_else(|| panic!("no entry {id}"))
        .run(&ctx())
}

/// Rule 2: an existential claim is violated only by a proof of impossibility; a failed search is
/// `not_checked`, a witness `verified`.
#[test]
fn an_existential_claim_with_a_failed_search_is_not_violated() {
    let o = run("Sec 1.2 hexarotor-failure-robust");
    assert_ne!(o.verdict, Verdict::Violated, "{}", o.summary);
    assert!(matches!(o.verdict, Verdict::Verified | Verdict::NotChecked));
    if o.verdict == Verdict::Verified {
        assert!(
            o.evidence["witness"].is_object(),
            "a verified existential claim names its witness"
        );
    }
    // Negative control: the search record of the cited families alone finds nothing.
    assert!(
        o.evidence["cited_families"]["designs"]
            .as_array()
            .unwrap()
            .iter()
            .all(|d| d["single_failures_survived"] != 6
                || d["design"].as_str().unwrap().starts_with('B'))
    );
}

/// Rule 3: an explicit assumption broken along a solution is `undischarged`, never `violated`.
#[test]
fn an_explicit_assumption_broken_by_a_sample_is_not_violated() {
    for id in [
        "(6.50)",
        "Sec 6.3.1 omega-max-premise",
        "Sec 6.3.1 ep-max-premise",
        "App D fr-min-mg-premise",
        "App D heading-delta-premise",
    ] {
        let o = run(id);
        assert_eq!(o.verdict, Verdict::Undischarged, "{id}: {}", o.summary);
        assert!(
            o.counterexample.is_some(),
            "{id}: the breaking state is reported"
        );
    }
    // Negative control: a bound no solution reaches is not flagged at all.
    let o = verify::checks::region::sec_6_3_1_omega_max_premise_with(&ctx(), 1e3);
    assert_eq!(o.verdict, Verdict::HoldsOnSamples, "{}", o.summary);
}

/// Rule 5: a sampled inequality is at most `holds_on_samples` — never `verified`; and it still
/// fails when it is wrong (the weakened copy of the fuzz claim).
#[test]
fn a_sampled_inequality_cannot_be_verified() {
    for (id, check) in verify::checks::proof_chain::COVERED.iter().take(4) {
        let o = check(&ctx());
        assert_ne!(o.verdict, Verdict::Verified, "{id}");
        assert!(
            o.evidence["samples"].as_u64().unwrap() > 0,
            "{id}: N reported"
        );
        assert!(
            o.evidence["region_sampled"]["v_cap"].is_string(),
            "{id}: the cap on v is said"
        );
        let weak = verify::judge::fuzzed::sampled_with(&ctx(), id, true);
        assert_eq!(
            weak.verdict,
            Verdict::Violated,
            "{id} weakened: {}",
            weak.summary
        );
    }
}

/// Rule 1: judged under the premises the thesis states for the step: (6.36) holds where App. D's
/// premises hold; the premise itself carries the finding.
#[test]
fn a_bound_whose_premise_is_stated_is_judged_under_it() {
    let o = run("(6.36)");
    assert_eq!(o.verdict, Verdict::HoldsOnSamples, "{}", o.summary);
    assert_eq!(
        run("App D fr-min-mg-premise").verdict,
        Verdict::Undischarged
    );
    // Negative control: the weakened (6.36) fails even under the premises.
    let weak = verify::judge::fuzzed::sampled_with(&ctx(), "(6.36)", true);
    assert_eq!(weak.verdict, Verdict::Violated, "{}", weak.summary);
}

/// Rule 4: a conformance outcome is counted apart and never as verified.
#[test]
fn a_conformance_check_is_not_counted_as_verified() {
    let o = Outcome::verified("our code = the printed formula", serde_json::json!({}));
    let c = o.clone().as_conformance();
    assert_eq!(c.verdict, Verdict::Conformance);
    assert!(Verdict::ALL.contains(&Verdict::Conformance));
    // Negative control: a non-verified outcome is not turned into conformance.
    let v = Outcome::not_checked("x").as_conformance();
    assert_eq!(v.verdict, Verdict::NotChecked);
}

/// Rule 6: a condition on the audited gains is judged for those gains: (6.11) is not `verified`
/// by the agreement of two codings.
#[test]
fn a_condition_on_the_gains_is_judged_for_those_gains() {
    let o = run("(6.11)");
    assert_ne!(o.verdict, Verdict::Verified, "{}", o.summary);
    assert!(o.summary.contains("audited gains"), "{}", o.summary);
}
