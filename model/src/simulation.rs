//! The closed-loop simulations of Ch. 7: scenarios, the sampled-data runner, its log and summary.
//!
//! Sec. 7.2 runs the controller of Ch. 5 at 500 Hz on the plant (2.22), with the input routed through
//! an Ornstein–Uhlenbeck noise block and a per-rotor saturation block (0 ≤ thrust ≤ 15 N). Here:
//!
//! - a [`Scenario`] (TOML, validated once, errors name the field) says what to fly; the three
//!   manoeuvres of Sec. 7.3 are built in ([`Scenario::builtin`]: "7.3.1", "7.3.2", "7.3.3");
//! - [`Simulator::run`] holds u constant over each control period (zero-order hold), integrates
//!   (2.22) with RKMK4 sub-steps, and logs one [`LogRow`] per control instant, t = 0 … duration;
//! - [`Summary`] condenses a run into the numbers Ch. 7 talks about (max Ψ, saturation, Fig. 7.16's
//!   projection, …) and [`Section73Evidence`] lines them up with the printed claims of Sec. 7.3
//!   (data only; the claim registry computes the verdicts).
//!
//! The per-step work allocates nothing; the only heap traffic is the push of the log row (and of
//! ‖e_p‖ for the settling time).

mod evidence;
pub mod failure;
mod noise;
mod run;
mod scenario;
mod summary;
#[cfg(test)]
mod tests;

pub use evidence::{
    InputsWithinLimitsEvidence, MaxPsiEvidence, PrintedVsComputed, RotorsOffEvidence,
    Section73Evidence,
};
pub use failure::{FailurePlan, FailureSpec, FailureSummary};
pub use noise::OrnsteinUhlenbeck;
pub use run::{LogRow, Simulation, Simulator};
pub use scenario::{
    ASSUMED_EP_MAX, BUILTIN_SCENARIOS, InitialState, LeeFeedforward, LyapunovMultipliers,
    MAX_LOGGED_STEPS, MAX_STEPS, NoiseSpec, PSI_THRESHOLDS, REPRODUCED_OMEGA_MAX, ReferenceSpec,
    RegionParams, Scenario, THESIS_CONTROL_PERIOD, THESIS_NOISE_DECAY, THESIS_NOISE_DIFFUSION,
    scales, validate_name,
};
pub use summary::{
    FinalErrors, LyapunovSummary, Peak, RegionExit, RegionSummary, RotorSummary, Summary, TimeAbove,
};
