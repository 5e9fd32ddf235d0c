//! The claim registry: one entry per label the thesis prints, plus the unnumbered claims that
//! carry weight, each with the check that computes its verdict.
//!
//! The registry is the audit's table of contents. Its order is the thesis's order (chapters, then
//! appendices), and a report lists claims in exactly this order.

mod dependencies;
mod entries;

use std::fmt;

use serde::{Serialize, Serializer};

pub use crate::judge::{
    AnalysisParams, AuditContext, CheckFn, DEFAULT_BUDGET, DEFAULT_SEED, DEFAULT_TOLERANCE,
    Outcome, Verdict,
};
pub use dependencies::{
    Dependencies, DependencyTable, PROOF_GRAPH_TOML, dependencies, parse_table, table,
};

/// A claim's identifier, exactly the thesis label: "(6.28)", "(D.6)", "Prop 6.1", "Def 3.1",
/// "Table 3.1", "Remark 4", "Theorem B.1"; an unnumbered claim is "Sec <number> <slug>".
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ClaimId(pub String);

impl ClaimId {
    /// The label as text.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl fmt::Display for ClaimId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl Serialize for ClaimId {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.0)
    }
}

impl From<&str> for ClaimId {
    fn from(s: &str) -> Self {
        ClaimId(s.to_string())
    }
}

/// What sort of assertion a claim is; decides what "checking" it means.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ClaimKind {
    /// Introduces a symbol or a construction; checked by testing that the code computing it has
    /// the property the text claims for it.
    Definition,
    /// An equality that should hold at every point of its domain.
    Identity,
    /// A bound that should hold at every point of its domain.
    Inequality,
    /// One line of a derivation following from the previous ones.
    DerivationStep,
    /// A hypothesis or requirement the argument imposes ("assume", "we impose", "bounded by").
    Condition,
    /// A number or matrix the thesis prints for its own platform, gains or simulations.
    NumericClaim,
    /// A textbook result quoted as background (App. B); needs no check, and says why.
    BackgroundResult,
}

impl ClaimKind {
    /// The snake_case name used in JSON and tables.
    pub fn as_str(self) -> &'static str {
        match self {
            ClaimKind::Definition => "definition",
            ClaimKind::Identity => "identity",
            ClaimKind::Inequality => "inequality",
            ClaimKind::DerivationStep => "derivation_step",
            ClaimKind::Condition => "condition",
            ClaimKind::NumericClaim => "numeric_claim",
            ClaimKind::BackgroundResult => "background_result",
        }
    }
}

/// A check function with the name it is written under (the last path segment), e.g. `eq_d_6`.
#[derive(Clone, Copy)]
pub struct Check {
    /// The function.
    pub run: CheckFn,
    /// Its name, derived from the label of the first claim it checks (`(D.6)` → `eq_d_6`).
    pub name: &'static str,
}

impl Check {
    /// A check from a function and its path as written (`stringify!` of `flow::eq_d_6`).
    pub fn new(run: CheckFn, path: &'static str) -> Self {
        let name = path.rsplit(':').next().unwrap_or(path).trim();
        Check { run, name }
    }
}

/// One registry entry.
#[derive(Clone)]
pub struct Claim {
    /// The thesis label.
    pub id: ClaimId,
    /// What sort of assertion it is.
    pub kind: ClaimKind,
    /// Where it is: "6.3.1", "App. D", ...
    pub section: &'static str,
    /// What the thesis asserts, in one sentence, with the formula in plain text.
    pub statement: &'static str,
    /// The check that computes the verdict.
    pub check: CheckFn,
    /// The check's function name (`eq_6_28`, `prop_6_1`, `sec_5_3_1_rb_maps_dstar_to_e3`); its `///`
    /// line starts with this claim's label (`tests/check_names.rs`).
    pub check_name: &'static str,
}

impl fmt::Debug for Claim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Claim")
            .field("id", &self.id)
            .field("kind", &self.kind)
            .field("section", &self.section)
            .field("check", &self.check_name)
            .finish_non_exhaustive()
    }
}

impl Claim {
    /// A registry entry (the constructor every `entries` module uses).
    pub fn new(
        id: &str,
        kind: ClaimKind,
        section: &'static str,
        statement: &'static str,
        check: Check,
    ) -> Self {
        Claim {
            id: ClaimId(id.to_string()),
            kind,
            section,
            statement,
            check: check.run,
            check_name: check.name,
        }
    }

    /// Runs the check.
    pub fn run(&self, ctx: &AuditContext) -> Outcome {
        (self.check)(ctx)
    }

    /// What the claim rests on (the proof graph's row for its label), if the table has one.
    pub fn dependencies(&self) -> Option<&'static Dependencies> {
        dependencies::dependencies(self.id.as_str())
    }
}

/// The whole registry, in thesis order.
pub fn registry() -> Vec<Claim> {
    entries::all()
}

/// The registry's ids, in thesis order.
pub fn ids() -> Vec<String> {
    registry().into_iter().map(|c| c.id.0).collect()
}

/// The entry with this id, if any.
pub fn find(id: &str) -> Option<Claim> {
    registry().into_iter().find(|c| c.id.as_str() == id)
}
