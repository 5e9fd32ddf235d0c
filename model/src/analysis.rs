//! Actuation analysis of any GTM, thesis Ch. 3–4, rotor failures included.
//!
//! [`Analysis::of`] computes, for one platform: ranks and singular values of F1, F2, F with the
//! tolerance that decided them ([`rank`]); T = [A2 B2], the force spaces 𝔉, 𝔉_A, 𝔉_B, γ (6.26) and the
//! classification of Def. 3.1/3.2 and Table 3.1 ([`classification`]); every condition of static
//! hoverability, decided by linear programs, with the margin-maximising hover point b̂, d*, δ
//! ([`hover`]). [`failures`] redoes all of it with rotors failed.

pub mod classification;
pub mod failures;
pub mod hover;
pub mod lp;
pub mod rank;
pub mod report;

pub use classification::{
    ActuationStructure, Classification, Coupling, Decoupling, ForceSubspace, TableCell, table_3_1,
};
pub use failures::{FailureRow, failure_table};
pub use hover::{
    DEFAULT_MARGIN_FRACTION, HoverOptions, HoverSolution, Hoverability, InputLimits,
    ThrustLimitsVerdict, hover_direction, hover_direction_with, hover_input_within_thrust_limits,
    hover_with_stuck_rotors, hoverability,
};
pub use rank::RankDecision;

use crate::allocation::Allocation;
use crate::error::ModelError;
use crate::platform::Platform;

/// The Ch. 3–4 analysis of one platform (possibly with rotors failed).
#[derive(Clone, Debug, PartialEq)]
pub struct Analysis {
    /// The analysed platform: the controllable rotors only.
    pub platform: Platform,
    /// Failed rotors (1-based, numbering of the original platform), stuck at zero.
    pub failed: Vec<usize>,
    /// The controllable rotors 𝒞 (1-based, original numbering), in the order of `platform.rotors`.
    pub controllable: Vec<usize>,
    /// F1, F2 of the controllable rotors.
    pub allocation: Allocation,
    /// Ch. 3.
    pub structure: ActuationStructure,
    /// Ch. 4.
    pub hover: Hoverability,
    /// The options used (margin fraction of ℋ).
    pub options: HoverOptions,
}

impl Analysis {
    /// The analysis with the default options.
    pub fn of(platform: &Platform) -> Self {
        Self::with_options(platform, &HoverOptions::default())
    }

    /// The analysis with explicit options.
    pub fn with_options(platform: &Platform, options: &HoverOptions) -> Self {
        let allocation = Allocation::new(platform);
        let structure = ActuationStructure::of(&allocation);
        let hover = hoverability(platform, &allocation, options);
        Analysis {
            platform: platform.clone(),
            failed: Vec::new(),
            controllable: (1..=platform.n()).collect(),
            allocation,
            structure,
            hover,
            options: *options,
        }
    }

    /// The analysis after the rotors `failed` (1-based) stop, i.e. are stuck at zero.
    pub fn with_failures(
        platform: &Platform,
        failed: &[usize],
        options: &HoverOptions,
    ) -> Result<Self, ModelError> {
        let mut failed = failed.to_vec();
        failed.sort_unstable();
        failed.dedup();
        let reduced = platform.without_rotors(&failed)?;
        let mut a = Self::with_options(&reduced, options);
        a.controllable = (1..=platform.n()).filter(|i| !failed.contains(i)).collect();
        a.failed = failed;
        Ok(a)
    }

    /// True if a rank decision of the analysis is near-degenerate.
    pub fn near_degenerate(&self) -> bool {
        self.structure.near_degenerate()
    }
}

#[cfg(test)]
mod tests;
