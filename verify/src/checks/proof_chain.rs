//! The sampled inequalities of the proof chain of Ch. 6 and App. C–D, one check per label, each the
//! fuzz claim of the same label run by [`crate::judge::fuzzed`] (the one sampler of the chain:
//! `hoverproof fuzz` runs exactly these claims). Nothing is sampled here. The rows named
//! `…_sampled` are the fallbacks of claims the registry decides by a certified proof
//! (`checks::certified`); the others say in their evidence why they stay sampled.

use crate::checks::certified::why_sampled;
use crate::judge::fuzzed::sampled;
use crate::judge::{AuditContext, Outcome};

macro_rules! sampled_checks {
    ($($(#[$doc:meta])* $name:ident => $label:literal;)*) => {
        $( $(#[$doc])* pub fn $name(ctx: &AuditContext) -> Outcome { why_sampled($label, sampled(ctx, $label)) } )*
        /// Every label covered here, with its check (for the tests).
        pub const COVERED: &[(&str, crate::judge::CheckFn)] = &[$(($label, $name)),*];
    };
}

sampled_checks! {
    /// (6.23): −c1 (k_v/m) e_pᵀv ≤ c1 (k_v/m) ‖e_p‖‖v‖.
    eq_6_23_sampled => "(6.23)";
    /// (6.24): ‖(c1/m) e_p + v‖ ≤ (c1/m)‖e_p‖ + ‖v‖.
    eq_6_24_sampled => "(6.24)";
    /// (6.25): ‖S(ω)J − k_ω I‖ ≤ λ_max(J) ω^max + k_ω.
    eq_6_25 => "(6.25)";
    /// (6.26): ‖P⋆⊥ R F1 F2†‖ ≤ γ.
    eq_6_26 => "(6.26)";
    /// (6.31): c2 ωᵀCᵀω ≤ c2‖ω‖².
    eq_6_31 => "(6.31)";
    /// (6.32): −c2 k_R e_RᵀJ⁻¹e_R ≤ −c2 k_R/λ_max(J) ‖e_R‖².
    eq_6_32 => "(6.32)";
    /// (6.33): −c2 k_ω e_RᵀJ⁻¹ω ≤ c2 k_ω/λ_min(J) ‖e_R‖‖ω‖.
    eq_6_33 => "(6.33)";
    /// (6.34): −c2 ωᵀC RᵀR_d ω_d ≤ c2‖ω‖‖ω_d‖.
    eq_6_34 => "(6.34)";
    /// (6.35): −k_R e_RᵀRᵀR_d ω_d ≤ k_R‖e_R‖‖ω_d‖.
    eq_6_35 => "(6.35)";
    /// (6.44): ½z1ᵀM11z1 ≤ V1 ≤ ½z1ᵀM12z1.
    eq_6_44_sampled => "(6.44)";
    /// (6.47): ½λ_min(J)‖ω‖² ≤ ½ωᵀJω ≤ ½λ_max(J)‖ω‖².
    eq_6_47 => "(6.47)";
    /// (6.48): −c2‖e_R‖‖ω‖ ≤ c2 e_Rᵀω ≤ c2‖e_R‖‖ω‖.
    eq_6_48_sampled => "(6.48)";
    /// (6.49): ½‖e_R‖² ≤ Ψ.
    eq_6_49_sampled => "(6.49)";
    /// (6.51): Ψ ≤ ‖e_R‖²/(2 − ψ) under (6.50).
    eq_6_51_sampled => "(6.51)";
    /// (6.52): ½‖e_R‖² ≤ Ψ ≤ ‖e_R‖²/(2 − ψ).
    eq_6_52_sampled => "(6.52)";
    /// (6.53): ‖e_R‖ ≤ e_R^max = sqrt(ψ(2 − ψ)).
    eq_6_53_sampled => "(6.53)";
    /// (6.54): ½z2ᵀM21z2 ≤ V2 ≤ ½z2ᵀM22z2.
    eq_6_54_sampled => "(6.54)";
    /// (6.57): the two-sided quadratic bounds on V.
    eq_6_57_sampled => "(6.57)";
    /// Sec. 6.5: V ≤ λ_max(M12)‖z1‖² + λ_max(M22)‖z2‖².
    v_upper_bound => "Sec 6.5 v-upper-bound";
    /// (D.8): ‖I + (r̂1ᵀw3)/‖w3 × r̂1‖² w3 r̂1ᵀ‖ ≤ 1 + δ/(1 − δ²) under |r̂1ᵀw3| ≤ δ.
    eq_d_8 => "(D.8)";
}
