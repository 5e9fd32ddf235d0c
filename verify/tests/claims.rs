//! `cargo test -p verify --test claims` is the proof audit: one test per registry entry, named by
//! its label, passing when the computed verdict equals the reviewed verdict
//! (`tests/reviewed_verdicts.tsv`), and printing the verdict and the summary.
//!
//! `cargo test -p verify --test claims -- "(6.40)"` runs one claim; `-- --list` lists the thesis;
//! `-- --exact "(6.4)"` runs exactly (6.4). The checks share one `AuditContext` (built once). The
//! structural tests of the proof graph (`registry/proof_graph.toml`) run here too.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::OnceLock;

use libtest_mimic::{Arguments, Failed, Trial};
use verify::proof_graph::ProofGraph;
use verify::registry::{AuditContext, Claim, PROOF_GRAPH_TOML, parse_table, registry};

const REVIEWED: &str = include_str!("reviewed_verdicts.tsv");

fn context() -> &'static AuditContext {
    static CTX: OnceLock<AuditContext> = OnceLock::new();
    CTX.get_or_init(AuditContext::thesis_default)
}

/// label → (verdict, reason); an error names the line.
fn reviewed(text: &str) -> Result<BTreeMap<String, (String, String)>, String> {
    let mut out = BTreeMap::new();
    for (k, line) in text.lines().enumerate() {
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split('\t').collect();
        let [label, verdict, reason] = f[..] else {
            return Err(format!(
                "line {}: want label<TAB>verdict<TAB>reason, got {line:?}",
                k + 1
            ));
        };
        if out
            .insert(label.to_string(), (verdict.to_string(), reason.to_string()))
            .is_some()
        {
            return Err(format!("line {}: {label} reviewed twice", k + 1));
        }
    }
    Ok(out)
}

fn claim_trial(claim: Claim, expected: Option<(String, String)>) -> Trial {
    Trial::test(claim.id.0.clone(), move || {
        let outcome = claim.run(context());
        let got = outcome.verdict.as_str();
        println!("{}: {got} — {}", claim.id, outcome.summary);
        match expected {
            None => Err(format!("{} has no reviewed verdict in tests/reviewed_verdicts.tsv (computed {got})", claim.id).into()),
            Some((want, reason)) if want != got => Err(format!(
                "{}: computed {got}, reviewed {want} ({reason}); if the change is right, edit tests/reviewed_verdicts.tsv",
                claim.id
            )
            .into()),
            Some(_) => Ok(()),
        }
    })
}

fn check(ok: bool, msg: impl FnOnce() -> String) -> Result<(), Failed> {
    if ok { Ok(()) } else { Err(msg().into()) }
}

/// The labels the table names that are not registry ids.
fn unknown_labels(table_text: &str, ids: &[String]) -> Result<Vec<String>, String> {
    let table = parse_table(table_text)?;
    let refs: Vec<&str> = ids.iter().map(String::as_str).collect();
    let g = ProofGraph::build(&refs, &table);
    Ok(g.unknown_labels
        .iter()
        .map(|(l, w)| format!("{l} ({w})"))
        .collect())
}

fn structural_trials(ids: Vec<String>, reviewed: BTreeMap<String, (String, String)>) -> Vec<Trial> {
    let ids2 = ids.clone();
    let ids3 = ids.clone();
    let ids4 = ids.clone();
    vec![
        Trial::test("reviewed verdicts cover exactly the registry", move || {
            let reg: BTreeSet<&String> = ids.iter().collect();
            let rev: BTreeSet<&String> = reviewed.keys().collect();
            let missing: Vec<_> = reg.difference(&rev).collect();
            let extra: Vec<_> = rev.difference(&reg).collect();
            check(missing.is_empty() && extra.is_empty(), || {
                format!("not reviewed: {missing:?}; reviewed but not in the registry: {extra:?}")
            })
        }),
        Trial::test("proof graph: every label is a registry id", move || {
            let unknown = unknown_labels(PROOF_GRAPH_TOML, &ids2)?;
            check(unknown.is_empty(), || {
                format!("not registry ids: {unknown:?}")
            })
        }),
        Trial::test(
            "proof graph: a label missing from the registry fails (negative control)",
            move || {
                let planted = format!("{PROOF_GRAPH_TOML}\n[\"(6.40)b\"]\nuses = [\"(6.99)\"]\n");
                let unknown = unknown_labels(&planted, &ids3)?;
                check(
                    unknown.iter().any(|u| u.starts_with("(6.40)b"))
                        && unknown.iter().any(|u| u.starts_with("(6.99)")),
                    || format!("the planted labels were not caught: {unknown:?}"),
                )
            },
        ),
        Trial::test(
            "proof graph: every claim of Ch. 4–6 and App. C–E has a row",
            move || {
                let table = parse_table(PROOF_GRAPH_TOML)?;
                let wanted = |section: &str| {
                    ["4", "5", "6"]
                        .iter()
                        .any(|c| section == *c || section.starts_with(&format!("{c}.")))
                        || ["App. C", "App. D", "App. E"].contains(&section)
                };
                let missing: Vec<String> = registry()
                    .into_iter()
                    .filter(|c| wanted(c.section) && !table.contains_key(c.id.as_str()))
                    .map(|c| c.id.0)
                    .collect();
                check(missing.is_empty(), || {
                    format!("no proof-graph row: {missing:?}")
                })
            },
        ),
        Trial::test("proof graph: acyclic", move || {
            let table = parse_table(PROOF_GRAPH_TOML)?;
            let refs: Vec<&str> = ids4.iter().map(String::as_str).collect();
            check(!ProofGraph::build(&refs, &table).is_cyclic(), || {
                "the proof graph has a cycle".into()
            })?;
            // Negative control: (6.38) using (6.40) closes a cycle.
            let cyclic =
                PROOF_GRAPH_TOML.replace("[\"(6.38)\"]", "[\"(6.38)\"]\nuses = [\"(6.40)\"]");
            let t = parse_table(&cyclic)?;
            check(ProofGraph::build(&refs, &t).is_cyclic(), || {
                "a planted cycle was not detected".into()
            })
        }),
    ]
}

fn main() {
    let args = Arguments::from_args();
    let reviewed = match reviewed(REVIEWED) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("tests/reviewed_verdicts.tsv: {e}");
            std::process::exit(101);
        }
    };
    let claims = registry();
    let ids: Vec<String> = claims.iter().map(|c| c.id.0.clone()).collect();
    let mut trials: Vec<Trial> = claims
        .into_iter()
        .map(|c| {
            let expected = reviewed.get(c.id.as_str()).cloned();
            claim_trial(c, expected)
        })
        .collect();
    trials.extend(structural_trials(ids, reviewed));
    libtest_mimic::run(&args, trials).exit();
}
