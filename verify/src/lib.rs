//! hoverproof's audit: the claim registry of the thesis (one entry per label, each with a check that
//! computes its verdict), the reports, and the `hoverproof` command line.

pub mod bottom_line;
pub mod checker;
pub mod checks;
pub mod cmd;
pub mod judge;
pub mod labels;
pub mod proof_graph;
pub mod registry;
pub mod report;
