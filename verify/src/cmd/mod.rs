//! The `hoverproof` command line: one module per subcommand, each with a `<Name>Args` (clap) and a
//! `run(&<Name>Args) -> Result<(), CliError>`.
//!
//! Exit codes: 0 when the command ran (whatever the audit found), 1 for `audit --strict` with a
//! violated claim, 2 for bad input or usage errors, with a one-line `hoverproof: <msg>`.

pub mod audit;
pub mod classify;
pub mod fuzz;
pub mod gains;
pub mod merge;
pub mod simulate;

use clap::{Parser, Subcommand};
use thiserror::Error;

/// Everything that makes a command fail. Validated once at the edge; maps to exit code 2
/// (except [`CliError::StrictViolations`], exit code 1).
#[derive(Debug, Error)]
pub enum CliError {
    /// Bad platform, gains or scenario (names the field and the rule).
    #[error(transparent)]
    Model(#[from] model::ModelError),
    /// Bad analysis parameters (names the field and the rule).
    #[error(transparent)]
    Bounds(#[from] bounds::BoundsError),
    /// A bad command-line value.
    #[error("{field}: {message}")]
    Input { field: String, message: String },
    /// A file could not be written or read.
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    /// Invalid input reported as an I/O-style error by a subcommand (message names the field).
    #[error("{0}")]
    Invalid(#[from] std::io::Error),
    /// The subcommand exists but is not built yet.
    #[error("{0}: not built yet")]
    NotBuilt(&'static str),
    /// `--strict` and at least one claim is violated.
    #[error("{0} claim(s) violated (--strict)")]
    StrictViolations(usize),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::StrictViolations(_) => 1,
            _ => 2,
        }
    }

    /// A bad command-line value.
    pub fn input(field: impl Into<String>, message: impl Into<String>) -> Self {
        CliError::Input {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// A clap usage error as one line (its first, without the `error: ` prefix), pointing at `--help`
/// for the usage clap would print in full.
pub fn usage_error_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next().unwrap_or("invalid command line");
    let mut line = first.strip_prefix("error: ").unwrap_or(first).to_string();
    // "the following required arguments were not provided:" lists them on the lines below.
    if line.ends_with(':') {
        let listed: Vec<&str> = lines.take_while(|l| !l.starts_with("Usage:")).collect();
        line = format!("{} {}", line, listed.join(", "));
    }
    format!("{line} (see --help)")
}

/// hoverproof: a machine audit of the thesis's stability proof.
#[derive(Debug, Parser)]
#[command(name = "hoverproof", version, about, propagate_version = true)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Audit the thesis claim by claim (table on stdout; --json, --markdown files).
    Audit(audit::AuditArgs),
    /// Classify a platform's actuation (FC/PC/FD, D1/D2/D3, hoverability).
    Classify(classify::ClassifyArgs),
    /// Check gains against the admissibility conditions of Prop 6.1.
    Gains(gains::GainsArgs),
    /// Simulate the closed loop.
    Simulate(simulate::SimulateArgs),
    /// Search the stability region for counterexamples.
    Fuzz(fuzz::FuzzArgs),
    /// Combine the partial results of `fuzz --shard` or `simulate --monte-carlo --shard`.
    Merge(merge::MergeArgs),
}

/// Runs a parsed command line.
pub fn run(cli: &Cli) -> Result<(), CliError> {
    match &cli.command {
        Command::Audit(a) => audit::run(a),
        Command::Classify(a) => classify::run(a),
        Command::Gains(a) => gains::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Fuzz(a) => fuzz::run(a),
        Command::Merge(a) => merge::run(a),
    }
}
