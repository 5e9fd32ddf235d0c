//! The default audit as a test: its verdict list is pinned by a snapshot (any change in a verdict
//! is a reviewed diff), it is deterministic, and every verdict is consistent with its evidence.

use verify::registry::{AuditContext, Verdict};
use verify::report::run_audit;

#[path = "support/stable_numbers.rs"]
mod support;
use support::stable_numbers;

/// The audit the snapshot pins: thesis platform, gains (7.6), default seed and budget — run once
/// for the tests of this file that only read it (`two_runs_give_byte_identical_json` runs its own two).
fn default_audit() -> &'static verify::report::AuditReport {
    static REPORT: std::sync::OnceLock<verify::report::AuditReport> = std::sync::OnceLock::new();
    REPORT.get_or_init(|| run_audit(&AuditContext::thesis_default()))
}

#[test]
fn verdicts_match_the_reviewed_snapshot() {
    let report = default_audit();
    let lines: Vec<String> = report
        .claims
        .iter()
        .map(|c| format!("{:<46} {}", c.id, c.verdict.as_str()))
        .collect();
    let mut text = lines.join("\n");
    text.push_str(&format!("\n\ncounts: {:?}", report.counts));
    insta::assert_snapshot!("default_audit_verdicts", text);
}

/// Every claim's one-line finding, numbers included, with round-off collapsed: residuals below 1e-12
/// print as "≈0" and other numbers keep 3 significant digits. A change in what a check samples or
/// computes (a sampler's range, a tolerance, a term) moves a slack, a worst point or a count, so it
/// shows here as a reviewed diff even when the verdict stays the same.
#[test]
fn summaries_match_the_reviewed_snapshot() {
    let report = default_audit();
    let text: Vec<String> = report
        .claims
        .iter()
        .map(|c| {
            format!(
                "{} [{}] {}",
                c.id,
                c.verdict.as_str(),
                stable_numbers(&c.summary)
            )
        })
        .collect();
    insta::assert_snapshot!("default_audit_summaries", text.join("\n"));
}

/// The bottom line — the first thing a referee reads — with its numbers made stable as above. The
/// claims' snapshots do not see it: a wrong answer of the bottom line's own logic (a flipped test in
/// "gains sufficient", a wrong factor in "V decreases near hover") survived the whole suite as
/// mutants until this snapshot (docs/mutants.md, verify 0/50 pass 2).
#[test]
fn bottom_line_matches_the_reviewed_snapshot() {
    let report = default_audit();
    let text: Vec<String> = report
        .summary
        .lines()
        .iter()
        .map(|l| stable_numbers(l))
        .collect();
    insta::assert_snapshot!("default_audit_bottom_line", text.join("\n"));
}

#[test]
fn two_runs_give_byte_identical_json() {
    let a = run_audit(&AuditContext::thesis_default()).to_json();
    let b = run_audit(&AuditContext::thesis_default()).to_json();
    assert_eq!(a, b);
    let v: serde_json::Value = serde_json::from_str(&a).unwrap();
    for key in [
        "thesis", "tool", "platform", "gains", "params", "settings", "claims", "counts",
    ] {
        assert!(v.get(key).is_some(), "missing top-level key {key}");
    }
    assert!(!a.contains("/work/"), "no absolute paths in the report");
}

#[test]
fn outcomes_are_honest() {
    for c in &default_audit().claims {
        match c.verdict {
            Verdict::Violated | Verdict::Undischarged => assert!(
                c.counterexample.is_some(),
                "{}: {} without a counterexample (or breaking solution)",
                c.id,
                c.verdict.as_str()
            ),
            _ => assert!(
                c.counterexample.is_none(),
                "{}: counterexample on a {} claim",
                c.id,
                c.verdict.as_str()
            ),
        }
        assert!(
            c.evidence.is_object(),
            "{}: evidence must be a JSON object",
            c.id
        );
        assert!(!c.summary.is_empty(), "{}: empty summary", c.id);
        if c.verdict == Verdict::HoldsOnSamples {
            let samples = c.evidence.get("samples").and_then(|s| s.as_u64());
            let nested = c.evidence.to_string().contains("\"samples\"");
            assert!(
                samples.is_some()
                    || nested
                    || c.evidence.get("reported_peak_projection").is_some()
                    || c.evidence.get("Psi0").is_some(),
                "{}: holds_on_samples must say N",
                c.id
            );
        }
    }
}

#[test]
fn another_platform_makes_thesis_number_claims_not_checked() {
    let mut ctx = AuditContext::thesis_default().with_budget(50);
    ctx.thesis_platform = false;
    let report = run_audit(&ctx);
    for id in [
        "Sec 7.2 ranks",
        "Table 7.1",
        "Sec 7.3.3 psi0-0.985",
        "(7.4)",
    ] {
        let c = report.claims.iter().find(|c| c.id == id).unwrap();
        assert_eq!(c.verdict, Verdict::NotChecked, "{id}");
    }
}
