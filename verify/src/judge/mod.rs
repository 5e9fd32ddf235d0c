//! The bottom layer of the audit: what a check reads ([`AuditContext`]), what it returns
//! ([`Outcome`], [`Verdict`]), the signature of a check ([`CheckFn`]), and the harnesses that turn
//! samples into honest verdicts ([`harness`], [`sample`], [`fuzzed`]).
//!
//! Layers (no module cycle; `tests/layers.rs` builds the graph from the `use crate::…` paths):
//! `judge` ← `checks` ← `registry` ← `report` ← `cmd`. `labels` (the thesis text) sits beside
//! `judge` at the bottom.

mod context;
pub mod fuzzed;
pub mod harness;
mod outcome;
pub mod sample;

pub use context::{AnalysisParams, AuditContext, DEFAULT_BUDGET, DEFAULT_SEED, DEFAULT_TOLERANCE};
pub use outcome::{Outcome, Verdict};

/// A check: runs against the audit context and returns the computed outcome. Never panics on
/// any valid context; a check that cannot run says so with [`Outcome::not_checked`].
pub type CheckFn = fn(&AuditContext) -> Outcome;
