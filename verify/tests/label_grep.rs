//! One grep of a label finds the formula and its check, as a newcomer would look for them:
//!
//! ```sh
//! grep -rn "(6.36)" model bounds fuzz verify --include=*.rs
//! ```
//!
//! For every claim of the registry the hits must include its check's `///` line (the line above
//! `pub fn <check>` in `verify/src/checks/**`, whose leading labels name the claim) and the registry
//! entry (`"(6.36)",` in `verify/src/registry/entries/`). For the labels of [`FORMULA_LABELS`] they must
//! also include the `///` line of a function of `model`, `bounds` or `fuzz` that implements the
//! formula: the first line of the doc block above a `fn`, opening with a label list that names it
//! (`/// (6.3), (D.6): ω_d = …`, `/// (5.11), (5.12)–(5.17): …`). The search is `grep -F`'s: a plain
//! substring of a line, over every `.rs` file under the four crate directories.
//!
//! `tests/check_names.rs` checks the check side's names; `bounds/tests/labels.rs` that the listed
//! labels lead some doc line (of any item) in model/bounds/fuzz. This test asks what the newcomer
//! needs: one grep, both ends, and a function at the formula end.

use std::fs;
use std::path::Path;

use verify::registry::registry;

/// Labels whose implementing formula must be found by the same grep (the "Done when" list of the
/// label-is-the-key issue). Every registry label gets the check side.
const FORMULA_LABELS: [&str; 9] = [
    "(2.15)", "(4.7)", "(5.11)", "(6.3)", "(6.36)", "(6.57)", "(D.6)", "(E.5)", "Prop 6.1",
];

/// Words that open a label that is not an equation number.
const LABEL_WORDS: [&str; 14] = [
    "Prop ",
    "Def ",
    "Remark ",
    "Table ",
    "Fig ",
    "Lemma ",
    "Theorem ",
    "Corollary ",
    "Sec ",
    "Sec. ",
    "App ",
    "App. ",
    "Definition ",
    "Assumption ",
];

/// One source file: its path from the workspace root and its lines.
struct Source {
    path: String,
    lines: Vec<String>,
}

/// Every `.rs` file under the crate directories (what `grep -rn … --include=*.rs` reads).
fn sources(root: &Path, crates: &[&str]) -> Vec<Source> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<Source>) {
        let mut entries: Vec<_> = fs::read_dir(dir)
            .expect("a readable source directory")
            .map(|e| e.expect("a directory entry").path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() && !p.ends_with("target") {
                walk(root, &p, out);
            } else if p.extension().is_some_and(|e| e == "rs") {
                let text = fs::read_to_string(&p).expect("UTF-8 source");
                out.push(Source {
                    path: p.strip_prefix(root).unwrap().display().to_string(),
                    lines: text.lines().map(str::to_string).collect(),
                });
            }
        }
    }
    let mut out = Vec::new();
    for c in crates {
        walk(root, &root.join(c), &mut out);
    }
    out
}

fn workspace_sources() -> Vec<Source> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let root = root.canonicalize().unwrap();
    sources(&root, &["model", "bounds", "fuzz", "verify"])
}

/// `grep -F label`: (source, line index) of every line containing the label.
fn grep<'a>(label: &str, sources: &'a [Source]) -> Vec<(&'a Source, usize)> {
    sources
        .iter()
        .flat_map(|s| {
            s.lines
                .iter()
                .enumerate()
                .filter(move |(_, l)| l.contains(label))
                .map(move |(i, _)| (s, i))
        })
        .collect()
}

/// The label list a doc-comment line opens with (the text before the first ": "), if it opens with one.
fn leading_labels(line: &str) -> Option<&str> {
    let text = line.trim_start().strip_prefix("///")?.trim_start();
    let opens = text.starts_with('(') || LABEL_WORDS.iter().any(|w| text.starts_with(w));
    if !opens {
        return None;
    }
    text.split_once(": ").map(|(head, _)| head)
}

/// Whether a leading label list names `label`: one of its comma-separated items, or an end of a
/// range item ("(5.12)–(5.17)" names (5.12) and (5.17)). "(6.3)" is not named by "(6.36)".
fn names(head: &str, label: &str) -> bool {
    head.split(", ")
        .any(|item| item == label || item.split('–').any(|end| end == label))
}

/// The item a doc block documents, if line `i` is the first line of a `///` block: the first line
/// below the block that is not an attribute.
fn documented_item(src: &Source, i: usize) -> Option<&str> {
    let is_doc = |l: &str| l.trim_start().starts_with("///");
    if !is_doc(&src.lines[i]) || (i > 0 && is_doc(&src.lines[i - 1])) {
        return None;
    }
    src.lines[i + 1..]
        .iter()
        .map(|l| l.trim_start())
        .find(|l| !l.starts_with("///") && !l.starts_with("#["))
}

/// The name of the function an item line defines (`pub fn`, `pub(crate) fn`, `const fn`, …), or of
/// a check-defining macro row (`eq_6_57 => "(6.57)";` in checks/proof_chain.rs).
fn defined_fn(item: &str) -> Option<&str> {
    let ident = |s: &str| -> Option<usize> {
        let end = s
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(s.len());
        (end > 0).then_some(end)
    };
    if let Some(at) = item.find("fn ") {
        let before = &item[..at];
        let modifiers = before
            .split_whitespace()
            .all(|w| w.starts_with("pub") || ["const", "unsafe", "async", "extern"].contains(&w));
        if modifiers {
            let rest = &item[at + 3..];
            return ident(rest).map(|e| &rest[..e]);
        }
    }
    let (name, _) = item.split_once(" => \"")?;
    (ident(name) == Some(name.len())).then_some(name)
}

/// The formula end: "path:line fn" for each `///` line of model/bounds/fuzz `src/` found by the grep
/// that opens a function's doc block with a label list naming `label`.
fn formula_hits(label: &str, sources: &[Source]) -> Vec<String> {
    grep(label, sources)
        .into_iter()
        .filter(|(s, _)| {
            ["model/src/", "bounds/src/", "fuzz/src/"]
                .iter()
                .any(|p| s.path.starts_with(p))
        })
        .filter(|(s, i)| leading_labels(&s.lines[*i]).is_some_and(|h| names(h, label)))
        .filter_map(|(s, i)| {
            let f = documented_item(s, i).and_then(defined_fn)?;
            Some(format!("{}:{} {f}", s.path, i + 1))
        })
        .collect()
}

/// The check end: the `///` line found by the grep above `check` in verify/src/checks, naming `label`.
fn check_hit(label: &str, check: &str, sources: &[Source]) -> Option<String> {
    grep(label, sources)
        .into_iter()
        .filter(|(s, _)| s.path.starts_with("verify/src/checks/"))
        .filter(|(s, i)| leading_labels(&s.lines[*i]).is_some_and(|h| names(h, label)))
        .find(|(s, i)| documented_item(s, *i).and_then(defined_fn) == Some(check))
        .map(|(s, i)| format!("{}:{}", s.path, i + 1))
}

/// The registry end: the entry's id line (`"(6.36)",`) found by the grep.
fn entry_hit(label: &str, sources: &[Source]) -> bool {
    let quoted = format!("\"{label}\"");
    grep(label, sources).into_iter().any(|(s, i)| {
        s.path.starts_with("verify/src/registry/entries/") && s.lines[i].contains(&quoted)
    })
}

/// What one grep of each (label, check) misses, one line each; `formula` lists the labels that need
/// the formula end too.
fn missing(claims: &[(String, String)], formula: &[&str], sources: &[Source]) -> Vec<String> {
    let mut out = Vec::new();
    for (label, check) in claims {
        if check_hit(label, check, sources).is_none() {
            out.push(format!(
                "{label}: the grep finds no `/// {label}…: …` line above `pub fn {check}` in verify/src/checks"
            ));
        }
        if !entry_hit(label, sources) {
            out.push(format!(
                "{label}: the grep finds no registry entry in verify/src/registry/entries"
            ));
        }
    }
    for label in formula {
        if formula_hits(label, sources).is_empty() {
            out.push(format!(
                "{label}: the grep finds no function of model/bounds/fuzz whose `///` line opens with it"
            ));
        }
    }
    out
}

fn registry_claims() -> Vec<(String, String)> {
    registry()
        .into_iter()
        .map(|c| (c.id.0, c.check_name.to_string()))
        .collect()
}

#[test]
fn one_grep_finds_the_check_of_every_claim_and_the_formula_of_the_listed_labels() {
    let sources = workspace_sources();
    let claims = registry_claims();
    for label in FORMULA_LABELS {
        assert!(
            claims.iter().any(|(l, _)| l == label),
            "{label} is not a registry label"
        );
    }
    let found = missing(&claims, &FORMULA_LABELS, &sources);
    assert!(
        found.is_empty(),
        "{} problem(s):\n{}",
        found.len(),
        found.join("\n")
    );
}

/// Where the nine are, as `--nocapture` shows (and a check that each resolves to one place per end
/// at least; the formula end may be several functions, e.g. (6.36)'s bound and its evaluation).
#[test]
fn the_listed_labels_resolve_to_functions() {
    let sources = workspace_sources();
    let claims = registry_claims();
    for label in FORMULA_LABELS {
        let formulas = formula_hits(label, &sources);
        let check = claims
            .iter()
            .find(|(l, _)| l == label)
            .and_then(|(l, c)| check_hit(l, c, &sources));
        println!("{label}: formula {formulas:?}, check {check:?}");
        assert!(!formulas.is_empty() && check.is_some(), "{label}");
    }
}

/// Negative controls: the same logic flags what a newcomer would not find.
#[test]
fn what_one_grep_would_miss_is_flagged() {
    let real = workspace_sources();
    // An absent label: neither end.
    let absent = missing(&[("(9.99)".into(), "eq_9_99".into())], &["(9.99)"], &real);
    assert_eq!(absent.len(), 3, "{absent:?}");
    // A registry label pointed at another label's check: its doc line does not name it.
    let wrong = missing(&[("(6.3)".into(), "eq_6_28".into())], &[], &real);
    assert_eq!(wrong.len(), 1, "{wrong:?}");
    // (6.3) is not found inside (6.36), nor Prop 6.1 inside "Prop 6.1 W2-statement".
    assert!(!names("(6.36), (6.30)", "(6.3)"));
    assert!(!names("Prop 6.1 W2-statement", "Prop 6.1"));
    assert!(names("(6.3), (D.6)", "(6.3)"));
    assert!(names("(5.11), (5.12)–(5.17)", "(5.17)"));

    let synthetic = |text: &str| {
        vec![Source {
            path: "model/src/synthetic.rs".into(),
            lines: text.lines().map(str::to_string).collect(),
        }]
    };
    // The label in mid-sentence, not opening the doc line.
    let prose = synthetic("/// δ = mg/‖F1 b̂‖ of (4.7): the hover scale.\npub fn hover_scale() {}");
    assert!(formula_hits("(4.7)", &prose).is_empty());
    // A doc line above a struct, not a function.
    let not_fn = synthetic("/// (4.7): the hover input.\npub struct Hover;");
    assert!(formula_hits("(4.7)", &not_fn).is_empty());
    // The label on the second line of the block, not the doc line.
    let second =
        synthetic("/// The hover scale.\n/// (4.7): δ = mg/‖F1 b̂‖.\npub fn hover_scale() {}");
    assert!(formula_hits("(4.7)", &second).is_empty());
    // A plain comment.
    let comment = synthetic("// (4.7): δ = mg/‖F1 b̂‖.\npub fn hover_scale() {}");
    assert!(formula_hits("(4.7)", &comment).is_empty());
    // The control for the controls: a well-formed one is found, through an attribute.
    let good = synthetic("/// (4.7): δ = mg/‖F1 b̂‖.\n#[inline]\npub fn hover_scale() {}");
    assert_eq!(formula_hits("(4.7)", &good).len(), 1);

    // The real sources with (6.3)'s formula line stripped of its labels: (6.3) is then missing at
    // the formula end.
    let mut stripped = workspace_sources();
    let mut removed = 0;
    for s in stripped
        .iter_mut()
        .filter(|s| s.path.starts_with("model/src/"))
    {
        for l in &mut s.lines {
            if l.trim_start().starts_with("/// (6.3), (D.6):") {
                *l = l.replacen("(6.3), (D.6):", "ω_d:", 1);
                removed += 1;
            }
        }
    }
    assert_eq!(
        removed, 1,
        "the (6.3) formula line moved: update this control"
    );
    assert!(formula_hits("(6.3)", &stripped).is_empty());
    assert!(!formula_hits("(6.3)", &real).is_empty());
}
