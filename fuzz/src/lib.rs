//! Falsification of the stability proof of thesis Ch. 6 (with App. C–D) over the region 𝒟.
//!
//! - [`flow`]: exact V̇1, V̇2, Ψ̇, ė_R, Ṙ_d, ω_d along the closed loop by dual numbers;
//! - [`sampler`]: Haar-honest samplers of 𝒟 (6.12) under (6.50), uniform and boundary-biased;
//! - [`strategy`]: proptest strategies of the same states, shrinking toward the origin;
//! - [`claims`]: each thesis label as a property with its intermediate bounds;
//! - [`engine`]: random + adversarial (Nelder–Mead) search, shrinking, reports;
//! - [`check_claim`]: the verdict-ready entry point the audit registry calls.

pub mod claims;
pub mod engine;
pub mod error;
pub mod flow;
pub mod point;
pub mod report;
pub mod sampler;
pub mod setup;
pub mod strategy;

pub use claims::{CLAIMS, Claim, Relation, claim};
pub use engine::{
    Budget, RandomPhase, Ranked, Shard, check_claim, check_claim_with_params, finish_claim,
    random_phase, run_all,
};
pub use error::FuzzError;
pub use report::{ClaimReport, Verdict};
pub use sampler::{Domain, ErrorState, Mode};
pub use setup::{DEFAULT_V_MAX, Setup};
