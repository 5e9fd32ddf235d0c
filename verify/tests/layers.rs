//! No module cycle inside `verify`: the graph of its top-level modules, built from the
//! `crate::…` paths of every source file, must be acyclic, with `judge` at the bottom (it uses no
//! other module but `labels`) and `checks` never reaching up into `registry`, `report` or `cmd`.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use petgraph::algo::{is_cyclic_directed, toposort};
use petgraph::graphmap::DiGraphMap;

/// The top-level module a source file belongs to: `src/checks/flow.rs` → "checks".
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel
        .components()
        .next()
        .unwrap()
        .as_os_str()
        .to_string_lossy();
    first.trim_end_matches(".rs").to_string()
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Every `crate::<module>` mentioned in `text`, outside `#[cfg(test)]` blocks' `use` of the
/// registry (tests may look at the whole crate) — kept simple: lines after `#[cfg(test)]` are
/// ignored.
fn used_modules(text: &str) -> BTreeSet<String> {
    let body = text.split("#[cfg(test)]").next().unwrap_or("");
    let mut out = BTreeSet::new();
    for (i, _) in body.match_indices("crate::") {
        // Skip `$crate::` and other crates' paths (`fuzz::…` has no `crate::` prefix).
        if i > 0 && body.as_bytes()[i - 1] == b'$' {
            continue;
        }
        if i > 0
            && (body.as_bytes()[i - 1].is_ascii_alphanumeric() || body.as_bytes()[i - 1] == b'_')
        {
            continue;
        }
        let name: String = body[i + 7..]
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if !name.is_empty() {
            out.insert(name);
        }
    }
    out
}

/// The module graph: an edge a → b when a file of module a names `crate::b`.
fn module_graph(files: &[(String, String)]) -> DiGraphMap<&str, ()> {
    let mut g = DiGraphMap::new();
    for (m, text) in files {
        g.add_node(m.as_str());
        for used in used_modules(text) {
            if let Some((target, _)) = files.iter().find(|(n, _)| *n == used)
                && target != m
            {
                g.add_edge(m.as_str(), target.as_str(), ());
            }
        }
    }
    g
}

fn verify_sources() -> Vec<(String, String)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    files
        .iter()
        .filter(|f| {
            f.file_name()
                .is_some_and(|n| n != "main.rs" && n != "lib.rs")
        })
        .map(|f| (module_of(&src, f), std::fs::read_to_string(f).unwrap()))
        .collect()
}

#[test]
fn verify_has_no_module_cycle_and_judge_is_the_bottom_layer() {
    let files = verify_sources();
    let g = module_graph(&files);
    assert!(
        !is_cyclic_directed(&g),
        "module cycle in verify: {:?}",
        g.all_edges()
            .map(|(a, b, _)| format!("{a} -> {b}"))
            .collect::<Vec<_>>()
    );
    let order = toposort(&g, None).unwrap();
    println!("layers (top first): {order:?}");
    let out = |m: &'static str| {
        g.neighbors(m)
            .map(str::to_string)
            .collect::<BTreeSet<String>>()
    };
    for m in out("judge") {
        assert_eq!(m, "labels", "judge may use only labels, uses {m}");
    }
    for up in ["registry", "report", "cmd"] {
        assert!(!out("checks").contains(up), "checks uses {up}");
    }
    assert!(out("registry").contains("checks"));
    assert!(!out("registry").contains("report") && !out("registry").contains("cmd"));
}

#[test]
fn negative_control_a_synthetic_cycle_is_detected() {
    let files = vec![
        ("judge".to_string(), "use crate::checks::x;".to_string()),
        (
            "checks".to_string(),
            "use crate::judge::Outcome;".to_string(),
        ),
        ("registry".to_string(), "use crate::checks::y;".to_string()),
    ];
    let g = module_graph(&files);
    assert!(is_cyclic_directed(&g));
    // And the same files without the back edge are acyclic.
    let files = vec![
        ("judge".to_string(), "// crate-free".to_string()),
        (
            "checks".to_string(),
            "use crate::judge::Outcome;".to_string(),
        ),
        ("registry".to_string(), "use crate::checks::y;".to_string()),
    ];
    assert!(!is_cyclic_directed(&module_graph(&files)));
}
