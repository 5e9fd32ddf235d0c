//! `hoverproof graph --out DIR`: the proof graph of one audit as DOT and SVG.
//!
//! Writes `proof_graph.dot` / `proof_graph.svg` (the proof of Prop 6.1: the main result at the
//! top and every label it rests on) and `proof_graph_full.dot` / `proof_graph_full.svg` (every
//! claim of the table), root findings coloured by verdict. The SVG is laid out by `layout-rs`, so
//! no system Graphviz is needed. DIR is created if missing; every file is written atomically.

use std::path::PathBuf;

use super::CliError;
use super::audit::ContextArgs;
use super::graph_render::{Scope, to_dot, to_svg};
use super::output::write_atomic;

/// Arguments of `hoverproof graph`.
#[derive(Debug, clap::Args)]
pub struct GraphArgs {
    /// Platform, gains, parameters, seed and budget (as for `audit`).
    #[command(flatten)]
    pub context: ContextArgs,
    /// Directory for proof_graph.{dot,svg} and proof_graph_full.{dot,svg} (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `hoverproof graph`.
pub fn run(args: &GraphArgs) -> Result<(), CliError> {
    let ctx = args.context.context()?;
    super::output::Outputs::new().plan_dir("--out", &args.out)?;
    let report = super::audit::audited(&ctx);
    for (stem, scope) in [
        ("proof_graph", Scope::MainProof),
        ("proof_graph_full", Scope::Full),
    ] {
        write_atomic(
            &args.out.join(format!("{stem}.dot")),
            to_dot(&report, scope).as_bytes(),
        )?;
        write_atomic(
            &args.out.join(format!("{stem}.svg")),
            to_svg(&report, scope).as_bytes(),
        )?;
    }
    println!(
        "wrote {}/proof_graph.{{dot,svg}} (the proof of {}: {} root findings) and proof_graph_full.{{dot,svg}} ({} nodes, {} edges)",
        args.out.display(),
        crate::proof_graph::MAIN_RESULT,
        report.root_findings.len(),
        report.graph.nodes.len(),
        report.graph.edges.len()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "two");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }
}
