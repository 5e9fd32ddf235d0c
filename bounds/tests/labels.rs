//! The label is the grep key: a function of `model`, `bounds` or `fuzz` that implements a printed
//! formula starts its `///` line with the label(s) the thesis prints — `/// (6.3), (D.6): ω_d = …` —
//! so that one grep of a label finds the formula (and, in `verify`, its check).
//!
//! This test reads the sources of the three crates and fails if one of the labels below is not the
//! leading label of some doc-comment line.

use std::path::{Path, PathBuf};

/// Labels a newcomer should find with one grep each (the list of the "label is the key" issue).
const LABELS: [&str; 9] = [
    "(2.15)", "(4.7)", "(5.11)", "(6.3)", "(6.36)", "(6.57)", "(D.6)", "(E.5)", "Prop 6.1",
];

/// Words that open a label that is not an equation number.
const LABEL_WORDS: [&str; 9] = [
    "Prop ",
    "Definition ",
    "Remark ",
    "Table ",
    "Theorem ",
    "Lemma ",
    "Assumption ",
    "Sec. ",
    "App. ",
];

/// The leading label list of a doc-comment line — the text before the first ": " when the doc
/// text opens with a label — or `None` for a line that is not a doc comment or does not open with one.
fn leading_labels(line: &str) -> Option<&str> {
    let text = line.trim_start().strip_prefix("///")?.trim_start();
    let opens_with_label = text.starts_with('(') || LABEL_WORDS.iter().any(|w| text.starts_with(w));
    if !opens_with_label {
        return None;
    }
    text.split_once(": ").map(|(head, _)| head)
}

/// Whether `label` is one of the labels in a leading label list ("(6.3), (D.6)", "(6.9)–(6.10)").
fn names(head: &str, label: &str) -> bool {
    head.match_indices(label).any(|(i, _)| {
        // "Prop 6.1" must not match inside "Prop 6.10" ("(6.3)" cannot match "(6.36)": its ')' differs).
        let after = head[i + label.len()..].chars().next();
        !after.is_some_and(|c| c.is_ascii_digit())
    })
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("source directory is readable") {
        let path = entry.expect("directory entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Every (file, line) of model/bounds/fuzz sources whose leading doc label names `label`.
fn doc_lines_naming(label: &str) -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut files = Vec::new();
    for krate in ["model", "bounds", "fuzz"] {
        rust_files(&root.join(krate).join("src"), &mut files);
    }
    files.sort();
    let mut hits = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).expect("source file is UTF-8");
        for (i, line) in text.lines().enumerate() {
            if leading_labels(line).is_some_and(|head| names(head, label)) {
                hits.push(format!("{}:{}", f.display(), i + 1));
            }
        }
    }
    hits
}

#[test]
fn every_listed_label_leads_a_doc_line() {
    let missing: Vec<&str> = LABELS
        .iter()
        .copied()
        .filter(|l| doc_lines_naming(l).is_empty())
        .collect();
    assert!(
        missing.is_empty(),
        "no `/// <label>: …` line in model/bounds/fuzz for {missing:?}"
    );
}

#[test]
fn negative_control_an_absent_label_is_not_found() {
    assert!(doc_lines_naming("(9.99)").is_empty());
    // A label is not found inside a longer one.
    assert!(!names("(6.36), (6.30)", "(6.3)"));
    assert!(!names("Prop 6.10", "Prop 6.1"));
    assert!(names("(6.3), (D.6)", "(6.3)"));
}

#[test]
fn negative_control_a_label_in_mid_sentence_does_not_count() {
    assert_eq!(
        leading_labels("/// δ = m g / ‖F1 b̂‖ of (4.7): the hover input"),
        None
    );
    assert_eq!(
        leading_labels("    /// (4.7): δ = m g / ‖F1 b̂‖"),
        Some("(4.7)")
    );
    assert_eq!(leading_labels("// (4.7): not a doc comment"), None);
    assert_eq!(leading_labels("/// Prop 6.1: W2"), Some("Prop 6.1"));
}
