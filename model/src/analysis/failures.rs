//! Rotor failures: the analysis redone on the controllable rotors 𝒞 (Prop 4.4), for one failure set or
//! for every single and every pair of failures.
//!
//! A rotor stuck at zero contributes nothing to F, so the platform without it is analysed from scratch
//! (Ch. 3 and Ch. 4 alike). A rotor stuck at a nonzero u_i* adds a constant wrench; that case is
//! [`super::hover::hover_with_stuck_rotors`].

use super::Analysis;
use super::hover::HoverOptions;
use crate::error::ModelError;
use crate::platform::Platform;

/// One row of a failure table.
#[derive(Clone, Debug, PartialEq)]
pub struct FailureRow {
    /// The failed rotors (1-based, original numbering).
    pub failed: Vec<usize>,
    /// The analysis of the remaining rotors.
    pub analysis: Analysis,
}

/// Every set of up to `max_failures` failed rotors (sizes 1..=max, lexicographic), each analysed with
/// the failed rotors stuck at zero. Sets that would leave no rotor are skipped.
pub fn failure_table(
    platform: &Platform,
    max_failures: usize,
    options: &HoverOptions,
) -> Result<Vec<FailureRow>, ModelError> {
    let n = platform.n();
    let mut rows = Vec::new();
    for size in 1..=max_failures.min(n.saturating_sub(1)) {
        for failed in combinations(n, size) {
            let analysis = Analysis::with_failures(platform, &failed, options)?;
            rows.push(FailureRow { failed, analysis });
        }
    }
    Ok(rows)
}

/// The `size`-subsets of {1..n}, lexicographic.
pub fn combinations(n: usize, size: usize) -> Vec<Vec<usize>> {
    fn rec(start: usize, n: usize, size: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == size {
            out.push(cur.clone());
            return;
        }
        for i in start..=n {
            cur.push(i);
            rec(i + 1, n, size, cur, out);
            cur.pop();
        }
    }
    let mut out = Vec::new();
    rec(1, n, size, &mut Vec::new(), &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_count() {
        assert_eq!(combinations(6, 1).len(), 6);
        assert_eq!(combinations(6, 2).len(), 15);
        assert_eq!(combinations(4, 2)[0], vec![1, 2]);
    }
}
