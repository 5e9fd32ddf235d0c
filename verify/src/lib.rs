//! hoverproof's audit: the claim registry of the thesis (one entry per label, each with a check that
//! computes its verdict), the reports, and the `hoverproof` command line.

// `!(x > 0.0)` is deliberate throughout: it is true for NaN, so a NaN fails the test it guards
// (`x <= 0.0` would let it through). Index loops over small fixed matrices read like the formulas.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod bottom_line;
pub mod checker;
pub mod checks;
pub mod cmd;
pub mod judge;
pub mod labels;
#[cfg(test)]
mod mutants_snapshot;
pub mod proof_graph;
pub mod registry;
pub mod report;
