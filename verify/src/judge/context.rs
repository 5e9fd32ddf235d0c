//! What the checks need: the platform, the gains, the analysis parameters, and the sampling settings.

use std::sync::Arc;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

pub use bounds::AnalysisParams;
use model::{Gains, Platform};

/// Seed of the default audit.
pub const DEFAULT_SEED: u64 = 20_250_601;
/// Samples per sampled check in the default audit (`--budget` raises it).
pub const DEFAULT_BUDGET: usize = 1_000;
/// Relative tolerance of identity checks in the default audit.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// Everything a check may read. Built once at the edge (the CLI or a test), immutable afterwards.
#[derive(Clone, Debug)]
pub struct AuditContext {
    /// The platform under audit.
    pub platform: Platform,
    /// The controller gains (default: (7.6)).
    pub gains: Gains,
    /// ψ, δ, ω^max, e_p^max.
    pub params: AnalysisParams,
    /// Seed of every random sampler (each check derives its own stream from it and a salt).
    pub seed: u64,
    /// Samples per sampled check.
    pub budget: usize,
    /// Relative tolerance of identity checks.
    pub tolerance: f64,
    /// True when auditing the thesis's own platform and gains (7.6); claims tied to the thesis's
    /// printed numbers return `not_checked` when false.
    pub thesis_platform: bool,
    /// The thesis text, for checks about what the text states; `None` if it was not found.
    pub thesis_text: Option<Arc<str>>,
}

impl AuditContext {
    /// The default audit: thesis platform, gains (7.6), reproduction parameters, default settings.
    pub fn thesis_default() -> Self {
        AuditContext {
            platform: Platform::thesis_quadrotor(),
            gains: Gains::THESIS,
            params: AnalysisParams::thesis_reproduction(),
            seed: DEFAULT_SEED,
            budget: DEFAULT_BUDGET,
            tolerance: DEFAULT_TOLERANCE,
            thesis_platform: true,
            thesis_text: crate::labels::load_thesis().ok().map(Arc::from),
        }
    }

    /// λ_min(J), λ_max(J) of the platform.
    pub fn inertia_extremes(&self) -> (f64, f64) {
        let e = self.platform.inertia_eigenvalues();
        (e[0], e[2])
    }

    /// e_R^max = sqrt(ψ(2 − ψ)) of (6.53).
    pub fn er_max(&self) -> f64 {
        (self.params.psi * (2.0 - self.params.psi)).sqrt()
    }

    /// The same context with another budget.
    pub fn with_budget(mut self, budget: usize) -> Self {
        self.budget = budget;
        self
    }

    /// A random stream for one check: the same (seed, salt) always gives the same stream, and
    /// different checks (salts) get independent streams, so adding a check changes no other verdict.
    pub fn rng(&self, salt: &str) -> ChaCha8Rng {
        ChaCha8Rng::seed_from_u64(self.seed ^ fnv1a(salt.as_bytes()))
    }

    /// `Some(not_checked)` when the claim is about the thesis's own numbers and this audit is not
    /// on the thesis platform and gains.
    pub fn require_thesis_platform(&self) -> Option<super::Outcome> {
        (!self.thesis_platform).then(|| {
            super::Outcome::not_checked(
                "claim about the thesis's own platform/gains; this audit runs on another platform or gains",
            )
        })
    }
}

/// 64-bit FNV-1a: a stable hash (std's hasher is not stable across releases).
pub(crate) fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}
