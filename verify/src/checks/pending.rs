//! Checks that need machinery other engineers are building. Each returns `not_checked` with
//! "check pending: needs <crate>::<what>"; replace the entry's `check` with the real function.

use crate::judge::{AuditContext, Outcome};

/// Needs the model's geometry: F1, F2 from (2.3)–(2.18).
pub fn model_geometry(_: &AuditContext) -> Outcome {
    Outcome::pending("model::Platform F1/F2 from the geometry (2.3)–(2.18)")
}
/// Needs the model's actuation analysis (ranks, classification, hoverability).
pub fn model_actuation(_: &AuditContext) -> Outcome {
    Outcome::pending(
        "model actuation analysis (rank tests, Def 3.1/3.2 classification, static hoverability)",
    )
}
/// Needs the model's wrench mapper.
pub fn model_allocation(_: &AuditContext) -> Outcome {
    Outcome::pending("model wrench mapper (5.11)–(5.17)")
}
/// Needs the model's controller.
pub fn model_controller(_: &AuditContext) -> Outcome {
    Outcome::pending("model controller (f_r (5.4), R_d (5.5)–(5.6), τ_r (5.10))")
}
/// Needs the model's dynamics.
pub fn model_dynamics(_: &AuditContext) -> Outcome {
    Outcome::pending("model dynamics (2.22) and the closed loop")
}
/// Needs dual-number derivatives along the closed-loop flow.
pub fn dual_flow(_: &AuditContext) -> Outcome {
    Outcome::pending(
        "num-dual derivatives along the closed-loop flow (model controller + dynamics)",
    )
}
/// Needs the Lyapunov-analysis quantities of the bounds crate.
pub fn bounds_lyapunov(_: &AuditContext) -> Outcome {
    Outcome::pending("bounds Lyapunov quantities (γ, α, β, e_R^max, W1, W12, W2, W21, M11–M22)")
}
/// Needs the gain-admissibility machinery of the bounds crate.
pub fn bounds_conditions(_: &AuditContext) -> Outcome {
    Outcome::pending("bounds gain admissibility ((6.8)–(6.11), App. E)")
}
/// Needs the falsification engine over the region 𝒟.
pub fn fuzz_region(_: &AuditContext) -> Outcome {
    Outcome::pending("fuzz falsification engine over the region 𝒟 (model closed loop)")
}
/// Needs closed-loop simulation of the Ch. 7 manoeuvres.
pub fn simulate(_: &AuditContext) -> Outcome {
    Outcome::pending("simulate (Ch. 7 manoeuvres, model dynamics + RK4)")
}
/// Needs Lyapunov's indirect method on the closed loop.
pub fn linearisation(_: &AuditContext) -> Outcome {
    Outcome::pending(
        "the closed-loop Jacobian at hover (num-dual) and its eigenvalues, with bounds admissibility",
    )
}

/// A modelling assumption: a choice of the model, not an assertion code can test.
pub fn sec_2_4_propeller_inertia_neglected(_: &AuditContext) -> Outcome {
    Outcome::not_checked(
        "modelling assumption, adopted by the model; not an assertion code can falsify",
    )
}

/// A textbook definition quoted in App. B.
pub fn eq_b_1(_: &AuditContext) -> Outcome {
    Outcome::background(
        "a standard definition of nonlinear stability theory (Khalil [20]) quoted for reference; the audit checks where the thesis applies it",
    )
}

/// A textbook theorem quoted in App. B.
pub fn thm_b_1(_: &AuditContext) -> Outcome {
    Outcome::background(
        "a standard result of Lyapunov theory (Khalil [20]) quoted for reference; its use in Ch. 6 is audited under (6.1), the Sec. 6.5 claims and Prop 6.1",
    )
}

/// Theorem B.2 as printed concludes global asymptotic stability from V defined only on I_δ.
pub fn thm_b_2(_: &AuditContext) -> Outcome {
    Outcome::background(
        "Khalil's exponential-stability theorem quoted for reference; as printed it concludes global asymptotic stability from V on a ball I_δ only — Prop 6.1 uses just the local exponential part",
    )
}
