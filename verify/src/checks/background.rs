//! The claims no code can falsify: the modelling assumptions the model adopts, and the textbook
//! definitions and theorems App. B quotes for reference (their use in Ch. 6 is audited elsewhere).

use crate::judge::{AuditContext, Outcome};

/// Sec 2.4 propeller-inertia-neglected, Remark 3: a modelling assumption — a choice of the model, not an assertion code can test.
pub fn sec_2_4_propeller_inertia_neglected(_: &AuditContext) -> Outcome {
    Outcome::not_checked(
        "modelling assumption, adopted by the model; not an assertion code can falsify",
    )
}

/// (B.1), Def B.1, (B.2), Def B.2, (B.3), Def B.3, (B.4), Def B.4, Def B.5, (B.5), Def B.6, (B.6), Def B.7, (B.13): a textbook definition quoted in App. B.
pub fn eq_b_1(_: &AuditContext) -> Outcome {
    Outcome::background(
        "a standard definition of nonlinear stability theory (Khalil [20]) quoted for reference; the audit checks where the thesis applies it",
    )
}

/// Theorem B.1, (B.7), (B.8), (B.9): a textbook theorem quoted in App. B.
pub fn thm_b_1(_: &AuditContext) -> Outcome {
    Outcome::background(
        "a standard result of Lyapunov theory (Khalil [20]) quoted for reference; its use in Ch. 6 is audited under (6.1), the Sec. 6.5 claims and Prop 6.1",
    )
}

/// Theorem B.2, (B.10), (B.11), (B.12): Theorem B.2 as printed concludes global asymptotic stability from V defined only on I_δ.
pub fn thm_b_2(_: &AuditContext) -> Outcome {
    Outcome::background(
        "Khalil's exponential-stability theorem quoted for reference; as printed it concludes global asymptotic stability from V on a ball I_δ only — Prop 6.1 uses just the local exponential part",
    )
}
