//! The verdict snapshot for one module, for mutation testing (`scripts/mutants.sh`, docs/mutants.md).
//!
//! `tests/audit.rs::summaries_match_the_reviewed_snapshot` runs all claims (≈ 14 s of CPU unoptimised),
//! which is most of a verify mutant's cost. A mutant in `verify/src/checks/flow.rs` can only move the
//! claims whose check is defined in `checks::flow` — or, through a call from another module, a claim
//! elsewhere. So with `MUTANTS_MODULE=checks::flow` this test runs only the claims whose check function
//! lives in that module (read from the registry's source, `src/registry/entries/*.rs`) and compares their
//! summary lines with the same lines of the reviewed snapshot `audit__default_audit_summaries.snap`. A
//! module that defines no check (a helper such as `checks::numbers`, the judge, the report) gets every
//! claim. The cross-module case is covered by re-running every survivor with the full audit
//! (`scripts/mutants.sh` does), so a mutant counts as missed only if the whole audit misses it.
//!
//! It is a unit test of the lib (not an integration test) so that a verify mutant's pass 1 builds
//! verify once, as the lib's test harness, instead of twice (the harness and the plain lib that an
//! integration test links): 2026-12-17, the build of a pass-1 mutant is most of its cost.
//!
//! Without `MUTANTS_MODULE` (plain `cargo test`) it runs no claim: it checks what the filter relies on —
//! every registry claim is found in the entries' source with a check module that exists, and the snapshot
//! has one line per claim, in registry order.

use std::collections::BTreeMap;
use std::path::Path;

use crate::registry::{AuditContext, registry};
use crate::report::run_claims;

#[path = "../tests/support/stable_numbers.rs"]
mod support;
use support::stable_numbers;

const SNAPSHOT: &str = "tests/snapshots/audit__default_audit_summaries.snap";

#[test]
fn module_claims_match_the_reviewed_summaries() {
    let claims = registry();
    let modules = check_modules();
    let expected = snapshot_lines();
    assert_eq!(expected.len(), claims.len(), "one snapshot line per claim");
    for (claim, line) in claims.iter().zip(&expected) {
        let id = claim.id.as_str();
        assert!(
            line.starts_with(&format!("{id} [")),
            "{line:?} is not {id}'s line"
        );
        let module = modules
            .get(id)
            .unwrap_or_else(|| panic!("{id}: no entry found in src/registry/entries"));
        let file = Path::new("src").join(module.replace("::", "/"));
        assert!(
            file.with_extension("rs").is_file() || file.join("mod.rs").is_file(),
            "{id}: check module {module} has no file"
        );
    }
    let Ok(target) = std::env::var("MUTANTS_MODULE") else {
        return;
    };
    let owns = |m: &str| m == target || m.starts_with(&format!("{target}::"));
    let mut chosen: Vec<usize> = (0..claims.len())
        .filter(|&i| owns(&modules[claims[i].id.as_str()]))
        .collect();
    if chosen.is_empty() {
        chosen = (0..claims.len()).collect();
    }
    let subset: Vec<_> = chosen.iter().map(|&i| claims[i].clone()).collect();
    let report = run_claims(&AuditContext::thesis_default(), &subset);
    for (c, &i) in report.claims.iter().zip(&chosen) {
        let line = format!(
            "{} [{}] {}",
            c.id,
            c.verdict.as_str(),
            stable_numbers(&c.summary)
        );
        assert_eq!(
            line, expected[i],
            "{} moved (MUTANTS_MODULE={target})",
            c.id
        );
    }
    eprintln!(
        "MUTANTS_MODULE={target}: {} of {} claims",
        chosen.len(),
        claims.len()
    );
}

/// The reviewed summary lines, in registry order (the body of the insta snapshot).
fn snapshot_lines() -> Vec<String> {
    let text = std::fs::read_to_string(SNAPSHOT).expect("the audit summaries snapshot");
    let body = text.splitn(3, "---\n").nth(2).expect("an insta header");
    body.lines().map(str::to_string).collect()
}

/// Claim id → the module (`checks::flow`) that defines its check, from the `c(id, kind, section,
/// statement, check)` calls of `src/registry/entries/*.rs` and their `use crate::checks::…` aliases.
fn check_modules() -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for entry in std::fs::read_dir("src/registry/entries").unwrap() {
        let src = std::fs::read_to_string(entry.unwrap().path()).unwrap();
        let aliases = aliases(&src);
        for args in calls(&src) {
            let (Some(id), Some(check)) = (args.first(), args.last()) else {
                continue;
            };
            let Some(id) = id.strip_prefix('"').and_then(|s| s.strip_suffix('"')) else {
                continue;
            };
            // Entries name their check as `check!(module::name)` (the doc-line test reads the name).
            let check = check
                .strip_prefix("check!(")
                .and_then(|c| c.strip_suffix(')'))
                .unwrap_or(check)
                .trim();
            let path: Vec<&str> = check.split("::").collect();
            let module = if path[0] == "crate" {
                path[1..path.len() - 1].join("::")
            } else {
                let head = aliases
                    .get(path[0])
                    .cloned()
                    .unwrap_or(format!("checks::{}", path[0]));
                [head.as_str()]
                    .into_iter()
                    .chain(path[1..path.len() - 1].iter().copied())
                    .collect::<Vec<_>>()
                    .join("::")
            };
            out.insert(id.to_string(), module);
        }
    }
    out
}

/// `use crate::checks::{a as b, c};` and `use crate::checks::a as b;`: local name → `checks::a`.
fn aliases(src: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let re = regex::Regex::new(r"use crate::checks::(\{[^}]*\}|[\w]+(?: as \w+)?);").unwrap();
    for caps in re.captures_iter(src) {
        for item in caps[1].trim_matches(|c| c == '{' || c == '}').split(',') {
            let mut words = item.split_whitespace();
            let (Some(name), alias) = (words.next(), words.nth(1)) else {
                continue;
            };
            out.insert(alias.unwrap_or(name).to_string(), format!("checks::{name}"));
        }
    }
    out
}

/// The argument lists of every `c(` call, each argument trimmed (string literals kept whole).
fn calls(src: &str) -> Vec<Vec<String>> {
    let bytes = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(at) = src[i..].find("c(") {
        let start = i + at;
        i = start + 2;
        if start > 0 && (bytes[start - 1].is_ascii_alphanumeric() || bytes[start - 1] == b'_') {
            continue;
        }
        let (mut depth, mut args, mut cur, mut in_str) = (0usize, Vec::new(), String::new(), false);
        let mut chars = src[i..].char_indices();
        while let Some((k, ch)) = chars.next() {
            if in_str {
                cur.push(ch);
                if ch == '\\' {
                    cur.extend(chars.next().map(|(_, c)| c));
                } else if ch == '"' {
                    in_str = false;
                }
                continue;
            }
            match ch {
                '"' => {
                    in_str = true;
                    cur.push(ch);
                }
                '(' | '[' | '{' => {
                    depth += 1;
                    cur.push(ch);
                }
                ')' | ']' | '}' if depth > 0 => {
                    depth -= 1;
                    cur.push(ch);
                }
                ')' => {
                    args.push(cur.trim().to_string());
                    i += k + 1;
                    break;
                }
                ',' if depth == 0 => args.push(std::mem::take(&mut cur).trim().to_string()),
                _ => cur.push(ch),
            }
        }
        args.retain(|a| !a.is_empty());
        if args.len() == 5 {
            out.push(args);
        }
    }
    out
}
