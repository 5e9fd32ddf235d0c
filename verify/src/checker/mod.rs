//! The independent checker of certificate files (issue 14): re-verifies a certificate from the file
//! alone, by a route that shares with the certifier only the model's closed loop itself.
//!
//! Differences from `bounds::certify` on purpose: the exact equilibrium's box is re-proved by this
//! module's own Krawczyk test (its own centre and preconditioner); the LES step is checked in chart coordinates on
//! AᵀP + PA with P = L Lᵀ enclosed entrywise (the certifier works on the whitened Jacobian); every
//! definiteness test is on the midpoint minus a rigorous diagonal (Collatz–Wielandt) radius from this
//! module's own entrywise radius, proved by a floating-point Cholesky factor and a rigorous residual
//! bound, or else exactly (Sylvester's criterion by fraction-free elimination in integers) — the
//! certifier uses interval Cholesky; boxes are checked in parallel, the first failure in file order
//! is reported; the whitening x = L⁻ᵀ y is this module's own; coverage is
//! checked structurally on the listed partition; there is no search of any kind.

mod steps;

use std::path::Path;

use bounds::certify::certificate::{Certificate, FORMAT, FORMATS_READ};

pub use steps::CheckedValues;

/// Why a certificate is not accepted.
#[derive(Clone, Debug, PartialEq)]
pub enum CheckError {
    /// The file cannot be read or parsed (exit 2).
    Unreadable(String),
    /// A step of the proof does not hold (exit 1).
    Failed {
        /// The step's name.
        step: &'static str,
        /// What failed.
        detail: String,
    },
}

impl std::fmt::Display for CheckError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CheckError::Unreadable(m) => write!(f, "unreadable certificate: {m}"),
            CheckError::Failed { step, detail } => write!(f, "step '{step}' fails: {detail}"),
        }
    }
}

pub(crate) fn fail(step: &'static str, detail: impl Into<String>) -> CheckError {
    CheckError::Failed {
        step,
        detail: detail.into(),
    }
}

/// Reads and checks a certificate file.
pub fn check_file(path: &Path) -> Result<CheckedValues, CheckError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CheckError::Unreadable(format!("{}: {e}", path.display())))?;
    let unreadable =
        |e: serde_json::Error| CheckError::Unreadable(format!("{}: {e}", path.display()));
    let value: serde_json::Value = serde_json::from_str(&text).map_err(unreadable)?;
    // The format tag first: an older file lacks fields of this one, and "missing field" would hide why.
    if let Some(tag) = value.get("format").and_then(|f| f.as_str()) {
        check_format(tag)?;
    }
    let cert: Certificate = serde_json::from_value(value).map_err(unreadable)?;
    check(&cert)
}

fn check_format(tag: &str) -> Result<(), CheckError> {
    if FORMATS_READ.contains(&tag) {
        return Ok(());
    }
    let older = tag
        .strip_prefix("hoverproof-certificate/")
        .and_then(|n| n.parse::<u32>().ok())
        .is_some_and(|n| n < 3);
    let why = if older {
        " (an older format: its LES step was proved at the f64 point x = 0, not at the exact equilibrium; re-certify)"
    } else {
        ""
    };
    Err(fail(
        "format",
        format!("expected {FORMAT}, found {tag}{why}"),
    ))
}

/// Checks a parsed certificate: every step must hold; the content hash last (so that a tampered
/// file re-sealed with a fresh hash still fails on the mathematics).
pub fn check(cert: &Certificate) -> Result<CheckedValues, CheckError> {
    check_format(&cert.format)?;
    let values = steps::run(cert)?;
    let h = cert.compute_hash();
    if h != cert.content_hash {
        return Err(fail(
            "content hash",
            format!("file says {}, content hashes to {h}", cert.content_hash),
        ));
    }
    Ok(values)
}

#[cfg(test)]
mod tests;
