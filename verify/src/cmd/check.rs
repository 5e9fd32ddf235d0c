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
    match check_file(&args.cert) {
        Ok(v) => {
            println!(
                "certificate holds: c = {:e}, λ = {:e}, {} boxes ({} decreasing, {} outside), LES proved",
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
