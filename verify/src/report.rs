//! Running the registry and rendering the result: JSON (the stable machine format, documented in
//! docs/audit-json.md), a text table for the terminal, and Markdown (docs/audit-report.md).
//!
//! Deterministic: checks run in parallel but results are kept in registry order, every random
//! stream is seeded, and nothing time- or path-dependent enters the report.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use rayon::prelude::*;
use serde::Serialize;
use serde_json::{Value, json};

use crate::bottom_line::{AuditView, Summary, summarise};
use crate::proof_graph::{EdgeKind, ProofGraph, RootFinding, Support};
use crate::registry::{AuditContext, Claim, Outcome, Verdict, registry, table};

/// The version of the tool and the revision it was built from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ToolInfo {
    /// Crate version.
    pub version: String,
    /// `git rev-parse --short=12 HEAD` at build time, or "unknown".
    pub git_revision: String,
}

impl ToolInfo {
    /// This binary.
    pub fn current() -> Self {
        ToolInfo {
            version: env!("CARGO_PKG_VERSION").into(),
            git_revision: env!("HOVERPROOF_GIT_REVISION").into(),
        }
    }
}

/// The sampling settings of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Settings {
    /// Seed of every sampler.
    pub seed: u64,
    /// Samples per sampled check.
    pub budget: usize,
    /// Relative tolerance of identity checks.
    pub tolerance: f64,
}

/// One claim's line in the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClaimResult {
    /// The thesis label.
    pub id: String,
    /// snake_case kind.
    pub kind: String,
    /// snake_case verdict.
    pub verdict: Verdict,
    /// One line.
    pub summary: String,
    /// What was computed.
    pub evidence: Value,
    /// For violated claims, a point that reproduces.
    pub counterexample: Option<Value>,
    /// Labels its derivation rests on (the proof graph, registry/proof_graph.toml).
    pub uses: Vec<String>,
    /// Labels of the premises the thesis states for it.
    pub premises: Vec<String>,
    /// Those premises in words, if the thesis states them.
    pub premise_text: Option<String>,
    /// The root label when this claim's finding repeats another's.
    pub same_finding_as: Option<String>,
    /// Whether every step it rests on stands.
    pub support: Support,
}

/// The proof graph as data: nodes (every claim in the graph) and edges "used → user".
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraphJson {
    /// The main result at the top.
    pub main_result: String,
    /// One per claim that has a row in the table or an edge.
    pub nodes: Vec<GraphNode>,
    /// Edges from the used label (or premise) to the user.
    pub edges: Vec<GraphEdge>,
    /// True when the graph has a cycle (a defect; the tests forbid it).
    pub cyclic: bool,
}

/// A node of [`GraphJson`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraphNode {
    /// The label.
    pub id: String,
    /// Its verdict.
    pub verdict: Verdict,
    /// For a finding: the root it is counted under (itself for a root).
    pub root: Option<String>,
}

/// An edge of [`GraphJson`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GraphEdge {
    /// The used label or premise.
    pub from: String,
    /// The user.
    pub to: String,
    /// `uses` or `premise`.
    pub kind: EdgeKind,
}

/// The whole audit. Field order is the JSON order; see docs/audit-json.md.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AuditReport {
    /// Title of the audited thesis.
    pub thesis: String,
    /// Tool version and revision.
    pub tool: ToolInfo,
    /// The platform audited.
    pub platform: Value,
    /// The gains audited.
    pub gains: Value,
    /// The analysis parameters.
    pub params: Value,
    /// Seed, budget, tolerance.
    pub settings: Settings,
    /// The bottom line: each main result, the explicit questions, computed.
    pub summary: Summary,
    /// Every claim, in registry (thesis) order.
    pub claims: Vec<ClaimResult>,
    /// Number of claims per verdict (every verdict present, zeros included).
    pub counts: BTreeMap<String, usize>,
    /// Root findings (duplicates counted once), ranked by how much of Prop 6.1 they break.
    pub root_findings: Vec<RootFinding>,
    /// The proof graph.
    pub graph: GraphJson,
}

/// The title used when the thesis text is not available.
pub const THESIS_TITLE: &str =
    "Nonlinear geometric control of partially-coupled underactuated floating vehicles";

fn run_one(claim: &Claim, ctx: &AuditContext) -> Outcome {
    // A panicking check is a bug in the check, not a verdict on the thesis: report it as such.
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| claim.run(ctx))).unwrap_or_else(|e| {
        let msg = e
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| e.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        Outcome::not_checked(format!("check failed to run (bug in the check): {msg}"))
    })
}

/// Runs every check of the registry against `ctx`.
pub fn run_audit(ctx: &AuditContext) -> AuditReport {
    run_claims(ctx, &registry())
}

/// [`run_audit`], calling `done` once per finished claim (the CLI's progress bar; the report is
/// the same, claims are collected in registry order).
pub fn run_audit_observed(ctx: &AuditContext, done: &(dyn Fn() + Sync)) -> AuditReport {
    let claims = registry();
    let outcomes: Vec<Outcome> = claims
        .par_iter()
        .map(|c| {
            let o = run_one(c, ctx);
            done();
            o
        })
        .collect();
    report_from(ctx, &claims, outcomes)
}

/// Runs the given claims (in the given order) against `ctx`.
pub fn run_claims(ctx: &AuditContext, claims: &[Claim]) -> AuditReport {
    let outcomes: Vec<Outcome> = claims.par_iter().map(|c| run_one(c, ctx)).collect();
    report_from(ctx, claims, outcomes)
}

/// The report of `claims` with their computed `outcomes` (same order): the proof graph, support,
/// root findings and the bottom line are computed here.
pub fn report_from(ctx: &AuditContext, claims: &[Claim], outcomes: Vec<Outcome>) -> AuditReport {
    let ids: Vec<&str> = claims.iter().map(|c| c.id.as_str()).collect();
    let steps = claims
        .iter()
        .map(|c| c.kind == crate::registry::ClaimKind::DerivationStep)
        .collect();
    let graph = ProofGraph::build(&ids, table()).with_derivation_steps(steps);
    let verdicts: Vec<Verdict> = outcomes.iter().map(|o| o.verdict).collect();
    let analysis = graph.analyse(&verdicts);
    let pairs: Vec<(String, Verdict)> = ids
        .iter()
        .zip(&verdicts)
        .map(|(i, v)| (i.to_string(), *v))
        .collect();
    let summary = summarise(&AuditView {
        ctx,
        verdicts: &pairs,
        graph: &graph,
        analysis: &analysis,
    });
    let graph_json = graph_json(&graph, &verdicts, &analysis.root_of);
    let results: Vec<ClaimResult> = claims
        .iter()
        .zip(outcomes)
        .zip(analysis.support.iter().cloned())
        .map(|((c, o), support)| {
            let deps = c.dependencies();
            ClaimResult {
                id: c.id.to_string(),
                kind: c.kind.as_str().into(),
                verdict: o.verdict,
                summary: o.summary,
                evidence: o.evidence,
                counterexample: o.counterexample,
                uses: deps.map(|d| d.uses.clone()).unwrap_or_default(),
                premises: deps.map(|d| d.premises.clone()).unwrap_or_default(),
                premise_text: deps.and_then(|d| d.premise_text.clone()),
                same_finding_as: deps.and_then(|d| d.same_finding_as.clone()),
                support,
            }
        })
        .collect();
    let mut counts: BTreeMap<String, usize> = Verdict::ALL
        .iter()
        .map(|v| (v.as_str().to_string(), 0))
        .collect();
    for r in &results {
        *counts.entry(r.verdict.as_str().into()).or_default() += 1;
    }
    let p = &ctx.platform;
    let j = &p.inertia;
    let thesis = ctx
        .thesis_text
        .as_deref()
        .map(crate::labels::thesis_title)
        .filter(|t| !t.is_empty())
        .unwrap_or(THESIS_TITLE);
    AuditReport {
        thesis: thesis.to_string(),
        tool: ToolInfo::current(),
        platform: json!({
            "name": p.name, "mass": p.mass, "gravity": p.gravity, "thesis_platform": ctx.thesis_platform,
            "inertia": [[j[(0, 0)], j[(0, 1)], j[(0, 2)]], [j[(1, 0)], j[(1, 1)], j[(1, 2)]], [j[(2, 0)], j[(2, 1)], j[(2, 2)]]],
        }),
        gains: json!({ "kp": ctx.gains.kp, "kv": ctx.gains.kv, "kR": ctx.gains.kr, "kw": ctx.gains.kw }),
        params: json!({ "psi": ctx.params.psi, "delta": ctx.params.delta, "omega_max": ctx.params.omega_max, "ep_max": ctx.params.ep_max }),
        settings: Settings {
            seed: ctx.seed,
            budget: ctx.budget,
            tolerance: ctx.tolerance,
        },
        summary,
        claims: results,
        counts,
        root_findings: analysis.root_findings,
        graph: graph_json,
    }
}

fn graph_json(
    graph: &ProofGraph,
    verdicts: &[Verdict],
    root_of: &std::collections::HashMap<petgraph::graph::NodeIndex, petgraph::graph::NodeIndex>,
) -> GraphJson {
    use petgraph::visit::EdgeRef;
    let g = &graph.graph;
    let in_graph = |n: petgraph::graph::NodeIndex| {
        graph.declared.contains(graph.label(n)) || g.neighbors_undirected(n).next().is_some()
    };
    GraphJson {
        main_result: crate::proof_graph::MAIN_RESULT.into(),
        nodes: g
            .node_indices()
            .filter(|&n| in_graph(n))
            .map(|n| GraphNode {
                id: graph.label(n).to_string(),
                verdict: verdicts[n.index()],
                root: root_of.get(&n).map(|r| graph.label(*r).to_string()),
            })
            .collect(),
        edges: g
            .edge_references()
            .map(|e| GraphEdge {
                from: graph.label(e.source()).to_string(),
                to: graph.label(e.target()).to_string(),
                kind: *e.weight(),
            })
            .collect(),
        cyclic: graph.is_cyclic(),
    }
}

impl AuditReport {
    /// Pretty JSON with a trailing newline (byte-identical across runs of the same command).
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("the report is plain data");
        s.push('\n');
        s
    }

    /// Number of violated claims.
    pub fn violated(&self) -> usize {
        self.claims
            .iter()
            .filter(|c| c.verdict == Verdict::Violated)
            .count()
    }

    /// The terminal table at the terminal's width (see [`terminal_width`]).
    pub fn to_table(&self) -> String {
        self.to_table_width(terminal_width())
    }

    /// The terminal report: the bottom line first, then id, kind, verdict and the one-line
    /// summary cut to fit `width` columns; then the counts.
    pub fn to_table_width(&self, width: usize) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "hoverproof audit — {}", self.thesis);
        let _ = writeln!(
            out,
            "platform: {} | gains kp={} kv={} kR={} kw={} | seed {} budget {} tolerance {:e}\n",
            self.platform["name"].as_str().unwrap_or("?"),
            self.gains["kp"],
            self.gains["kv"],
            self.gains["kR"],
            self.gains["kw"],
            self.settings.seed,
            self.settings.budget,
            self.settings.tolerance
        );
        let _ = writeln!(out, "BOTTOM LINE");
        for line in self.summary.lines() {
            let _ = writeln!(out, "{line}");
        }
        let _ = writeln!(out);
        let rule = "-".repeat(width.clamp(80, 400));
        let _ = writeln!(out, "{:<44} {:<18} {:<17} summary", "id", "kind", "verdict");
        let _ = writeln!(out, "{rule}");
        for c in &self.claims {
            let row = claim_row(&c.id, &c.kind, c.verdict.as_str(), &c.summary, width);
            let _ = writeln!(out, "{row}");
        }
        let _ = writeln!(out, "{rule}");
        let _ = writeln!(out, "{}", self.counts_line());
        out
    }

    fn counts_line(&self) -> String {
        let parts: Vec<String> = Verdict::ALL
            .iter()
            .map(|v| {
                format!(
                    "{} {}",
                    v.as_str(),
                    self.counts.get(v.as_str()).copied().unwrap_or(0)
                )
            })
            .collect();
        format!("{} claims: {}", self.claims.len(), parts.join(", "))
    }

    /// Markdown: settings, counts, the claim table, then the evidence of every violated and
    /// inconsistent claim.
    pub fn to_markdown(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "# hoverproof audit report\n");
        let _ = writeln!(
            out,
            "<!-- Generated by `hoverproof audit --markdown docs/audit-report.md`. Do not edit by hand. -->\n"
        );
        let _ = writeln!(out, "Thesis: *{}*\n", self.thesis);
        let _ = writeln!(out, "## Bottom line\n");
        for line in self.summary.lines() {
            let (indent, text) = match line.strip_prefix("  ") {
                Some(rest) => ("  ", rest),
                None => ("", line.as_str()),
            };
            let _ = writeln!(out, "{indent}- {}", md(text));
        }
        let _ = writeln!(out);
        let _ = writeln!(
            out,
            "Tool: hoverproof {} (revision `{}`)\n",
            self.tool.version, self.tool.git_revision
        );
        let _ = writeln!(out, "| setting | value |\n|---|---|");
        let _ = writeln!(
            out,
            "| platform | {} |",
            md(self.platform["name"].as_str().unwrap_or("?"))
        );
        let _ = writeln!(
            out,
            "| gains (k_p, k_v, k_R, k_ω) | {}, {}, {}, {} |",
            self.gains["kp"], self.gains["kv"], self.gains["kR"], self.gains["kw"]
        );
        let _ = writeln!(
            out,
            "| params (ψ, δ, ω^max, e_p^max) | {}, {}, {}, {} |",
            self.params["psi"],
            self.params["delta"],
            self.params["omega_max"],
            self.params["ep_max"]
        );
        let _ = writeln!(
            out,
            "| seed / budget / tolerance | {} / {} / {:e} |\n",
            self.settings.seed, self.settings.budget, self.settings.tolerance
        );
        let _ = writeln!(out, "## Counts\n\n| verdict | claims |\n|---|---|");
        for v in Verdict::ALL {
            let _ = writeln!(
                out,
                "| {} | {} |",
                v.as_str(),
                self.counts.get(v.as_str()).copied().unwrap_or(0)
            );
        }
        let _ = writeln!(out, "| **total** | **{}** |\n", self.claims.len());
        if !self.root_findings.is_empty() {
            let _ = writeln!(
                out,
                "## Root findings\n\nRanked: on the path to {} first, then by the number of claims downstream; duplicates are counted once, under their root.\n\n| rank | root | verdict | breaks {} | downstream | duplicates |\n|---|---|---|---|---|---|",
                crate::proof_graph::MAIN_RESULT,
                crate::proof_graph::MAIN_RESULT
            );
            for r in &self.root_findings {
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {} | {} | {} |",
                    r.rank,
                    md(&r.id),
                    r.verdict.as_str(),
                    if r.breaks_main_result { "yes" } else { "no" },
                    r.downstream_count,
                    md(&r.duplicates.join(", "))
                );
            }
            let _ = writeln!(out);
        }
        let _ = writeln!(
            out,
            "## Claims\n\n| id | kind | verdict | summary |\n|---|---|---|---|"
        );
        for c in &self.claims {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} |",
                md(&c.id),
                c.kind,
                verdict_md(c.verdict),
                md(&c.summary)
            );
        }
        let flagged: Vec<&ClaimResult> = self
            .claims
            .iter()
            .filter(|c| {
                matches!(
                    c.verdict,
                    Verdict::Violated
                        | Verdict::Inconsistent
                        | Verdict::Unstated
                        | Verdict::Undischarged
                )
            })
            .collect();
        if !flagged.is_empty() {
            let _ = writeln!(out, "\n## Findings\n");
            for c in flagged {
                let _ = writeln!(
                    out,
                    "### {} — {}\n\n{}\n",
                    md(&c.id),
                    c.verdict.as_str(),
                    c.summary
                );
                if let Some(cex) = &c.counterexample {
                    let _ = writeln!(
                        out,
                        "Counterexample:\n\n```json\n{}\n```\n",
                        serde_json::to_string_pretty(cex).unwrap_or_default()
                    );
                }
                let _ = writeln!(
                    out,
                    "Evidence:\n\n```json\n{}\n```\n",
                    serde_json::to_string_pretty(&c.evidence).unwrap_or_default()
                );
            }
        }
        out
    }
}

/// Columns for the terminal table: `COLUMNS` if set, else the terminal's width (`stty size` on
/// the controlling terminal) when stdout is a terminal, else [`DEFAULT_WIDTH`].
pub fn terminal_width() -> usize {
    use std::io::IsTerminal as _;
    if let Some(w) = std::env::var("COLUMNS")
        .ok()
        .and_then(|c| c.trim().parse::<usize>().ok())
        .filter(|&w| w > 0)
    {
        return w;
    }
    if std::io::stdout().is_terminal() {
        let queried = std::fs::File::open("/dev/tty").ok().and_then(|tty| {
            let out = std::process::Command::new("stty")
                .arg("size")
                .stdin(tty)
                .output()
                .ok()?;
            let text = String::from_utf8(out.stdout).ok()?;
            text.split_whitespace().nth(1)?.parse::<usize>().ok()
        });
        if let Some(w) = queried.filter(|&w| w > 0) {
            return w;
        }
    }
    DEFAULT_WIDTH
}

/// Width of the terminal table when no terminal width is known.
pub const DEFAULT_WIDTH: usize = 160;

fn verdict_md(v: Verdict) -> String {
    match v {
        Verdict::Violated | Verdict::Inconsistent | Verdict::Undischarged => {
            format!("**{}**", v.as_str())
        }
        _ => v.as_str().to_string(),
    }
}

fn md(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// One row of the terminal table: id 44, kind 18, verdict 17 columns and three spaces, then the
/// summary cut so that the row fits `width` (the summary keeps at least 20 columns).
fn claim_row(id: &str, kind: &str, verdict: &str, summary: &str, width: usize) -> String {
    let summary_width = width.saturating_sub(44 + 18 + 17 + 3).max(20);
    format!(
        "{id:<44} {kind:<18} {verdict:<17} {}",
        one_line(summary, summary_width)
    )
}

fn one_line(s: &str, max: usize) -> String {
    let s = s.replace('\n', " ");
    if max == 0 || s.chars().count() <= max {
        s
    } else {
        format!("{}…", s.chars().take(max - 1).collect::<String>())
    }
}

#[cfg(test)]
mod tests {
    use super::{claim_row, one_line};

    /// A table row with a long summary fills `width` columns exactly, and one with a short
    /// summary stays within it; below 102 columns the summary keeps its 20.
    #[test]
    fn a_claim_row_fits_the_terminal_width() {
        let long = "x".repeat(500);
        for width in [102, 120, 200] {
            let row = claim_row("(6.11)", "inequality", "violated", &long, width);
            assert_eq!(row.chars().count(), width, "{row}");
            assert!(
                claim_row("(6.11)", "k", "v", "short", width)
                    .chars()
                    .count()
                    <= width
            );
        }
        assert_eq!(
            claim_row("id", "k", "v", &long, 40).chars().count(),
            44 + 18 + 17 + 3 + 20
        );
    }

    /// A summary longer than the column is cut to it with an ellipsis; a short one, or width 0
    /// (no limit), is kept whole; newlines become spaces.
    #[test]
    fn one_line_cuts_to_the_column_with_an_ellipsis() {
        assert_eq!(one_line("abcdef", 4), "abc…");
        assert_eq!(one_line("abc", 4), "abc");
        assert_eq!(one_line("a\nbcdef", 0), "a bcdef");
        assert_eq!(one_line("αβγδε", 3).chars().count(), 3);
    }
}
