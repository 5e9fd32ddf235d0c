//! `hoverproof check CERT.json`: re-verifies a certificate from the file alone (exit 0 only if every
//! step holds; 1 for a failed certificate, naming the step; 2 for an unreadable file).

use std::path::PathBuf;

use clap::Args;

use super::CliError;
use crate::checker::{CheckError, check_file};

/// Arguments of `hoverproof check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The certificate (JSON, as written by `hoverproof certify --json`).
    #[arg(value_name = "CERT")]
    pub cert: PathBuf,
}

/// Runs the command.
pub fn run(args: &CheckArgs) -> Result<(), CliError> {
    // `verify::checker` reports no progress of its own: a spinner with the elapsed time (on a
    // terminal only) says the run is alive; a per-box bar needs a callback in the checker.
    let bar = super::certify::progress_bar(None, "check {spinner} [{elapsed_precise}] {msg}");
    bar.set_message(format!("re-verifying {}", args.cert.display()));
    let result = check_file(&args.cert);
    bar.finish_and_clear();
    match result {
        Ok(v) => {
            println!(
                "certificate holds: c = {:e}, λ = {:e}, {} boxes ({} decreasing, {} outside), the exact equilibrium re-proved in its box (Krawczyk), LES proved over it",
                v.c,
                v.lambda,
                v.boxes,
                v.decreasing,
                v.boxes - v.decreasing
            );
            Ok(())
        }
        Err(e @ CheckError::Unreadable(_)) => Err(CliError::Io {
            path: args.cert.display().to_string(),
            message: e.to_string(),
        }),
        Err(e) => Err(CliError::CertificateRejected(e.to_string())),
    }
}
