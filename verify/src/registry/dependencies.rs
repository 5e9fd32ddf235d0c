//! The proof graph's data: for each label, the labels its derivation `uses`, the `premises` the
//! thesis states for it, and `same_finding_as` (a duplicate finding counted once under its root).
//!
//! One declarative table, `proof_graph.toml` beside this file, parsed once. The graph itself, and
//! everything computed from it at run time (support, downstream claims, root findings), is in
//! the `proof_graph` module.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use serde::Deserialize;

/// The table as written, embedded at build time.
pub const PROOF_GRAPH_TOML: &str = include_str!("proof_graph.toml");

/// One label's row of the table.
#[derive(Clone, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dependencies {
    /// Labels the derivation rests on.
    #[serde(default)]
    pub uses: Vec<String>,
    /// Labels of the conditions the thesis states for this claim.
    #[serde(default)]
    pub premises: Vec<String>,
    /// The premises in words.
    #[serde(default)]
    pub premise_text: Option<String>,
    /// The root label when this entry's finding repeats another's.
    #[serde(default)]
    pub same_finding_as: Option<String>,
}

/// The whole table, keyed by label.
pub type DependencyTable = BTreeMap<String, Dependencies>;

/// Parses a table in the `proof_graph.toml` format (an error names the line and the field).
pub fn parse_table(text: &str) -> Result<DependencyTable, String> {
    toml::from_str(text).map_err(|e| format!("proof_graph.toml: {e}"))
}

/// The embedded table, parsed once. A malformed table is a build defect caught by the tests
/// (`tests/claims.rs`); at run time it degrades to an empty table rather than a panic.
pub fn table() -> &'static DependencyTable {
    static TABLE: OnceLock<DependencyTable> = OnceLock::new();
    TABLE.get_or_init(|| parse_table(PROOF_GRAPH_TOML).unwrap_or_default())
}

/// The row of `label`, if the table has one.
pub fn dependencies(label: &str) -> Option<&'static Dependencies> {
    table().get(label)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_table_parses() {
        let t = parse_table(PROOF_GRAPH_TOML).unwrap();
        assert!(t.len() > 150, "{}", t.len());
        assert!(t["(6.40)"].uses.contains(&"(6.37)".to_string()));
        assert!(t["Prop 6.1"].premises.contains(&"(6.11)".to_string()));
    }

    #[test]
    fn an_unknown_field_is_an_error_naming_it() {
        let e = parse_table("[\"(6.1)\"]\nuse = [\"(6.2)\"]\n").unwrap_err();
        assert!(e.contains("use"), "{e}");
    }
}
