//! Tests written for mutants that survived the 2026-12-16 mutation sample (docs/mutants.md): each names
//! the mutant it kills; each kill was checked by applying the mutant by hand.

use verify::bottom_line::{AuditView, summarise};
use verify::proof_graph::ProofGraph;
use verify::registry::{AuditContext, Verdict};

/// Sec 7.3 line of the bottom line: it counts the manoeuvre claims ((7.7), (7.8), "Sec 7.3 …") by
/// verdict, and one finding among them makes it "not established". Kills `bottom_line.rs`
/// `AuditView::verdict -> None` (every count 0, the line "established"); the default audit's
/// snapshots pin the claims' lines, not the bottom line, so they did not see it.
#[test]
fn the_manoeuvre_line_counts_each_verdict() {
    let ctx = AuditContext::thesis_default();
    let verdicts = vec![
        ("(7.7)".to_string(), Verdict::HoldsOnSamples),
        ("(7.8)".to_string(), Verdict::Violated),
        ("Sec 7.3 unchecked".to_string(), Verdict::NotChecked),
    ];
    let ids: Vec<&str> = verdicts.iter().map(|(i, _)| i.as_str()).collect();
    let graph = ProofGraph::build(&ids, &Default::default());
    let analysis = graph.analyse(&verdicts.iter().map(|(_, v)| *v).collect::<Vec<_>>());
    let summary = summarise(&AuditView {
        ctx: &ctx,
        verdicts: &verdicts,
        graph: &graph,
        analysis: &analysis,
    });
    let line = summary
        .main_results
        .iter()
        .find(|m| m.id == "Sec 7.3")
        .expect("a Sec 7.3 line");
    assert_eq!(
        line.because,
        "1 of 3 manoeuvre claims hold, 1 are findings, 1 not checked"
    );
    assert_eq!(line.status, "not_established");
}
