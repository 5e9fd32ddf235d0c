//! The label is the grep key: every registry entry's check is named after a label
//! (`(6.28)` → `eq_6_28`, `(D.6)` → `eq_d_6`, `Prop 6.1` → `prop_6_1`,
//! `Sec 5.3.1 Rb-maps-dstar-to-e3` → `sec_5_3_1_rb_maps_dstar_to_e3`), and its `///` line starts
//! with the labels of every claim it checks: `/// (6.3), (D.6): ω_d = …`. This test walks the
//! registry, reads `src/checks/**` and fails on any entry whose id is not in its check's doc line,
//! whose check is not defined exactly once, or whose check's name is not derived from the first
//! label. The negative controls feed the same logic deliberately mismatched entries.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use verify::registry::registry;

/// The function name a label gives: `(6.28)` → `eq_6_28`, `(D.6)` → `eq_d_6`, `Def 4.2` →
/// `def_4_2`, `Theorem B.1` → `thm_b_1`, `Sec 7.2 noise-std-0.89` → `sec_7_2_noise_std_0_89`.
fn name_of(label: &str) -> String {
    let words = |s: &str| -> String {
        let s = s.replace('*', "star").to_lowercase();
        let parts: Vec<&str> = s
            .split(|c: char| !c.is_ascii_alphanumeric())
            .filter(|p| !p.is_empty())
            .collect();
        parts.join("_")
    };
    if let Some(inner) = label.strip_prefix('(').and_then(|l| l.strip_suffix(')')) {
        return format!("eq_{}", words(inner));
    }
    let (head, rest) = label.split_once(' ').unwrap_or((label, ""));
    let prefix = match head {
        "Prop" => "prop",
        "Def" => "def",
        "Remark" => "remark",
        "Table" => "table",
        "Fig" => "fig",
        "Lemma" => "lemma",
        "Theorem" => "thm",
        "Corollary" => "cor",
        "Sec" => "sec",
        "App" => "app",
        other => return format!("unknown_label_kind_{}", words(other)),
    };
    format!("{prefix}_{}", words(rest))
}

/// One definition of a public function (or a `name => "label"` row of a check-defining macro) with
/// the first line of the `///` block above it.
#[derive(Debug, Clone)]
struct Def {
    place: String,
    doc: Option<String>,
}

/// Every public definition in the given sources, by name.
fn definitions(sources: &[(String, String)]) -> BTreeMap<String, Vec<Def>> {
    let mut defs: BTreeMap<String, Vec<Def>> = BTreeMap::new();
    for (path, text) in sources {
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let t = line.trim_start();
            let name = if let Some(rest) = t.strip_prefix("pub fn ") {
                rest.split(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .next()
            } else if let Some((name, _)) = t.split_once(" => \"") {
                // The rows of `sampled_checks!` in proof_chain.rs.
                Some(name).filter(|n| n.chars().all(|c| c.is_alphanumeric() || c == '_'))
            } else {
                None
            };
            let Some(name) = name.filter(|n| !n.is_empty()) else {
                continue;
            };
            let mut first_doc = None;
            for above in lines[..i].iter().rev() {
                let a = above.trim_start();
                if let Some(doc) = a.strip_prefix("///") {
                    first_doc = Some(doc.trim().to_string());
                } else if !a.starts_with("#[") {
                    break;
                }
            }
            defs.entry(name.to_string()).or_default().push(Def {
                place: format!("{path}:{}", i + 1),
                doc: first_doc,
            });
        }
    }
    defs
}

/// What is wrong with the entries `(id, check name)` against the definitions, one line each.
fn problems(entries: &[(String, String)], defs: &BTreeMap<String, Vec<Def>>) -> Vec<String> {
    let mut by_check: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for (id, name) in entries {
        by_check.entry(name).or_default().push(id);
    }
    let mut out = Vec::new();
    for (name, ids) in by_check {
        let found = defs.get(name).map(Vec::as_slice).unwrap_or(&[]);
        let def = match found {
            [d] => d,
            [] => {
                out.push(format!("{ids:?}: no `pub fn {name}` in src/checks"));
                continue;
            }
            many => {
                let places: Vec<&str> = many.iter().map(|d| d.place.as_str()).collect();
                out.push(format!(
                    "{ids:?}: `{name}` defined {} times: {places:?}",
                    many.len()
                ));
                continue;
            }
        };
        let Some(doc) = &def.doc else {
            out.push(format!(
                "{ids:?}: `{name}` ({}) has no `///` line",
                def.place
            ));
            continue;
        };
        let Some((head, claim)) = doc.split_once(": ") else {
            out.push(format!(
                "{ids:?}: `{name}` ({}): doc line is not `<labels>: <claim>`: {doc:?}",
                def.place
            ));
            continue;
        };
        let labels: Vec<&str> = head.split(", ").collect();
        for id in &ids {
            if !labels.contains(id) {
                out.push(format!(
                    "{id}: not among the labels {labels:?} of `{name}`'s doc line ({})",
                    def.place
                ));
            }
        }
        if claim.trim().is_empty() {
            out.push(format!(
                "{ids:?}: `{name}` ({}): the doc line states no claim",
                def.place
            ));
        }
        if labels[0] != ids[0] {
            out.push(format!(
                "{}: `{name}`'s doc line ({}) starts with {:?}, not with its first claim",
                ids[0], def.place, labels[0]
            ));
        }
        let want = name_of(ids[0]);
        if name != want {
            out.push(format!(
                "{}: check is `{name}`, the label gives `{want}`",
                ids[0]
            ));
        }
    }
    out
}

/// The sources of `src/checks/**`, with paths relative to the crate.
fn check_sources() -> Vec<(String, String)> {
    fn walk(dir: &Path, out: &mut Vec<(String, String)>) {
        let mut entries: Vec<_> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "rs") {
                let rel = p
                    .strip_prefix(env!("CARGO_MANIFEST_DIR"))
                    .unwrap()
                    .display()
                    .to_string();
                out.push((rel, fs::read_to_string(&p).unwrap()));
            }
        }
    }
    let mut out = Vec::new();
    walk(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src/checks"),
        &mut out,
    );
    out
}

fn registry_entries() -> Vec<(String, String)> {
    registry()
        .into_iter()
        .map(|c| (c.id.0, c.check_name.to_string()))
        .collect()
}

#[test]
fn every_claim_id_is_in_its_checks_doc_line() {
    let defs = definitions(&check_sources());
    let found = problems(&registry_entries(), &defs);
    assert!(
        found.is_empty(),
        "{} problem(s):\n{}",
        found.len(),
        found.join("\n")
    );
}

#[test]
fn names_follow_the_label() {
    for (label, name) in [
        ("(6.28)", "eq_6_28"),
        ("(D.6)", "eq_d_6"),
        ("(E.5)", "eq_e_5"),
        ("Prop 6.1", "prop_6_1"),
        ("Def 4.2", "def_4_2"),
        ("Remark 2", "remark_2"),
        ("Table 7.1", "table_7_1"),
        ("Fig 7.6", "fig_7_6"),
        ("Theorem B.1", "thm_b_1"),
        (
            "Sec 5.3.1 Rb-maps-dstar-to-e3",
            "sec_5_3_1_rb_maps_dstar_to_e3",
        ),
        (
            "Sec 5.3.1 R_b-maps-d*-to-e3",
            "sec_5_3_1_r_b_maps_dstar_to_e3",
        ),
        ("Prop 6.1 W2-statement", "prop_6_1_w2_statement"),
        ("Sec 7.2 noise-std-0.89", "sec_7_2_noise_std_0_89"),
    ] {
        assert_eq!(name_of(label), name, "{label}");
    }
}

/// Negative controls: the same logic flags an entry pointing at another label's check, a check that
/// does not exist, a doc line without the label, and a check named after no label.
#[test]
fn mismatched_entries_are_flagged() {
    let defs = definitions(&check_sources());
    let e = |id: &str, name: &str| vec![(id.to_string(), name.to_string())];
    let wrong_label = problems(&e("(6.3)", "eq_6_28"), &defs);
    assert!(
        wrong_label
            .iter()
            .any(|p| p.starts_with("(6.3): not among the labels")),
        "{wrong_label:?}"
    );
    assert!(
        wrong_label
            .iter()
            .any(|p| p.contains("the label gives `eq_6_3`")),
        "{wrong_label:?}"
    );
    assert!(!problems(&e("(6.28)", "eq_6_28_missing"), &defs).is_empty());

    let synthetic = |doc: &str, name: &str| {
        definitions(&[(
            "synthetic.rs".into(),
            format!("{doc}\npub fn {name}(ctx: &AuditContext) -> Outcome {{}}\n"),
        )])
    };
    let no_label = synthetic("/// ω_d as printed, (6.3).", "eq_6_3");
    assert!(!problems(&e("(6.3)", "eq_6_3"), &no_label).is_empty());
    let prose = synthetic("/// (6.3) and (D.6) give ω_d.", "eq_6_3");
    assert!(!problems(&e("(6.3)", "eq_6_3"), &prose).is_empty());
    let second_label_missing = synthetic("/// (6.3): ω_d = R_dᵀ[…].", "eq_6_3");
    let two = vec![
        ("(6.3)".to_string(), "eq_6_3".to_string()),
        ("(D.6)".to_string(), "eq_6_3".to_string()),
    ];
    assert_eq!(problems(&two, &second_label_missing).len(), 1);
    let old_scheme = synthetic("/// (D.6): ω_d in components.", "d6");
    assert!(
        problems(&e("(D.6)", "d6"), &old_scheme)
            .iter()
            .any(|p| p.contains("gives `eq_d_6`"))
    );
    // The control for the controls: a well-formed doc line passes.
    let good = synthetic("/// (6.3), (D.6): ω_d = R_dᵀ[…].", "eq_6_3");
    assert!(problems(&two, &good).is_empty());
}
