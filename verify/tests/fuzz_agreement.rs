//! The fuzz claims are the one sampler of the proof chain: every fuzz claim id is a registry id,
//! and the default `hoverproof fuzz` campaign (seed 1, 20 000 samples, 4 × 400 Nelder–Mead) and
//! the default audit give the same verdict, claim for claim. A proof-grade `verified` in the audit
//! agrees with `holds_on_samples` in the campaign.

use verify::judge::fuzzed::verdict_of;
use verify::judge::{AuditContext, Verdict};
use verify::registry::{find, registry};

fn agrees(audit: Verdict, campaign: Verdict) -> bool {
    audit == campaign || (audit == Verdict::Verified && campaign == Verdict::HoldsOnSamples)
}

#[test]
fn every_fuzz_claim_is_a_registry_entry() {
    let ids: Vec<String> = registry().into_iter().map(|c| c.id.0).collect();
    for c in fuzz::CLAIMS {
        assert!(
            ids.iter().any(|i| i == c.id),
            "fuzz claim {} has no registry entry",
            c.id
        );
    }
}

#[test]
fn the_default_fuzz_campaign_and_the_audit_agree_claim_for_claim() {
    let ctx = AuditContext::thesis_default();
    let setup = fuzz::Setup::thesis().unwrap();
    let budget = fuzz::Budget {
        samples: 20_000,
        seconds: None,
        local_starts: 4,
        local_iters: 400,
        progress: false,
    };
    let mut disagreements = Vec::new();
    for c in fuzz::CLAIMS {
        let report = fuzz::engine::run_claim(c, &setup, &budget, 1, false).unwrap();
        let campaign = verdict_of(&report);
        let audit = find(c.id).unwrap().run(&ctx).verdict;
        println!(
            "{:40} audit {:18} fuzz {}",
            c.id,
            audit.as_str(),
            campaign.as_str()
        );
        if !agrees(audit, campaign) {
            disagreements.push(format!(
                "{}: audit {} vs fuzz {}",
                c.id,
                audit.as_str(),
                campaign.as_str()
            ));
        }
    }
    assert!(disagreements.is_empty(), "{disagreements:#?}");
}

/// The audit's default run gives the verdict a 100× larger run gives (run once by hand:
/// `cargo test --release -p verify --test fuzz_agreement -- --ignored`).
#[test]
#[ignore]
fn the_default_audit_verdicts_are_those_of_a_100x_run() {
    let small = AuditContext::thesis_default();
    let big = AuditContext::thesis_default().with_budget(small.budget * 100);
    let mut changed = Vec::new();
    for (id, check) in verify::checks::proof_chain::COVERED {
        let (a, b) = (check(&small), check(&big));
        println!(
            "{id:30} default {:18} 100x {}",
            a.verdict.as_str(),
            b.verdict.as_str()
        );
        if a.verdict != b.verdict {
            changed.push(format!(
                "{id}: {} at 1x, {} at 100x",
                a.verdict.as_str(),
                b.verdict.as_str()
            ));
        }
    }
    for id in [
        "(6.27)", "(6.28)", "(6.36)", "(6.37)", "(6.40)", "(D.9)", "(D.11)",
    ] {
        let c = find(id).unwrap();
        let (a, b) = (c.run(&small), c.run(&big));
        println!(
            "{id:30} default {:18} 100x {}",
            a.verdict.as_str(),
            b.verdict.as_str()
        );
        if a.verdict != b.verdict {
            changed.push(format!(
                "{id}: {} at 1x, {} at 100x",
                a.verdict.as_str(),
                b.verdict.as_str()
            ));
        }
    }
    assert!(changed.is_empty(), "{changed:#?}");
}
