//! The `hoverproof` command line: one module per subcommand, each with a `<Name>Args` (clap) and a
//! `run(&<Name>Args) -> Result<(), CliError>`.
//!
//! Exit codes: 0 when the command ran (whatever the audit found), 1 for `audit --strict` with a
//! violated claim, 2 for bad input or usage errors, with a one-line `hoverproof: <msg>`.

pub mod args;
pub mod audit;
pub mod certify;
pub mod check;
pub mod classify;
pub mod fuzz;
pub mod gains;
pub mod gains_map;
pub mod graph;
pub mod graph_render;
pub mod merge;
pub mod output;
pub mod progress;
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
    /// `check`: the certificate does not hold (names the step).
    #[error("{0}")]
    CertificateRejected(String),
    /// `--strict` and at least one claim is violated.
    #[error("{0} claim(s) violated (--strict)")]
    StrictViolations(usize),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::StrictViolations(_) | CliError::CertificateRejected(_) => 1,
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
#[command(
    name = "hoverproof",
    version,
    about,
    long_about = "hoverproof referees, by machine, the stability proof of the thesis \"Nonlinear geometric control of \
partially-coupled underactuated floating vehicles\": every numbered equation, definition, proposition and \
weight-bearing sentence is a claim whose check runs against the model and computes its verdict. It also \
classifies any platform's actuation (Ch. 3-4), checks gains (Ch. 6), flies the manoeuvres of Ch. 7 and \
searches the stability region for counterexamples.",
    after_long_help = "Verdicts: verified (proof-grade: exact, certified or a derived identity); holds_on_samples (N samples, \
the region named); violated (with a reproducing counterexample); inconsistent (the text disagrees with itself); \
unstated (a value the thesis needs but does not give, with the value assumed); not_checked (with why).

Environment: HOVERPROOF_THESIS = the thesis text (default ../shared/thesis.txt beside the checkout). A file \
that is not the thesis (title and label set checked) is refused with a warning; claims about the text are \
then not_checked.

Outputs: --json FILE / --markdown FILE write FILE (parent directories created, written completely or not at \
all); `-` or a bare --json means stdout.

Exit codes: 0 the command ran (a platform outside the thesis's class is a result); 1 audit --strict with a \
violated claim; 2 bad input, one line naming the field and the rule.",
    propagate_version = true
)]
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
    /// Write the proof graph (DOT and SVG, root findings coloured) to --out DIR.
    Graph(graph::GraphArgs),
    /// Certify LES at hover and a region of attraction; write a certificate.
    Certify(certify::CertifyArgs),
    /// Re-verify a certificate file independently (exit 0 only if every step holds).
    Check(check::CheckArgs),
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
        Command::Graph(a) => graph::run(a),
        Command::Certify(a) => certify::run(a),
        Command::Check(a) => check::run(a),
        Command::Merge(a) => merge::run(a),
    }
}
