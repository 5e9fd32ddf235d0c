//! Ch. 4: static hoverability.

use super::kind::*;
use super::{Claim, c};
use crate::checks::actuation as act;
use crate::checks::rank;

pub(super) fn claims() -> Vec<Claim> {
    vec![
        c(
            "Def 4.1",
            DEF,
            "4",
            "Static hover: (p, v, R, ω) = (0, 0, R, 0) is kept constant, a locally stable forced equilibrium of (2.22) for some R and constant u.",
            check!(crate::checks::dynamics::def_4_1),
        ),
        c(
            "(4.1)",
            IDENT,
            "4",
            "Equilibrium ⇔ v = 0, F1 u = mg Rᵀ e3, ω = 0, F2 u = 0.",
            check!(crate::checks::dynamics::eq_4_1),
        ),
        c(
            "Def 4.2",
            DEF,
            "4",
            "A GTM can realise any control moment if every τ_c ∈ R³ equals F2 u for some u ∈ 𝒰.",
            check!(act::def_4_2),
        ),
        c(
            "(4.2)",
            DEF,
            "4",
            "∀ τ_c ∈ R³ ∃ u ∈ 𝒰 : τ_c = F2 u.",
            check!(act::eq_4_2),
        ),
        c(
            "(4.3)",
            COND,
            "4",
            "∃ u ∈ 𝒰₊ with F2 u = 0 (with (3.1), equivalent to (4.2) by [11]).",
            check!(act::eq_4_3),
        ),
        c(
            "Def 4.3",
            DEF,
            "4",
            "A GTM can realise any control force intensity while hovering: (4.4).",
            check!(act::def_4_3),
        ),
        c(
            "(4.4)",
            DEF,
            "4",
            "∀ f_c > 0 ∃ u ∈ 𝒰 : F2 u = 0 and ‖F1 u‖ = f_c.",
            check!(act::eq_4_4),
        ),
        c(
            "Prop 4.1",
            IDENT,
            "4",
            "(4.4) is equivalent to (4.5).",
            check!(act::prop_4_1),
        ),
        c(
            "(4.5)",
            COND,
            "4",
            "∃ u ∈ 𝒰 : F2 u = 0 and F1 u ≠ 0.",
            check!(act::eq_4_5),
        ),
        c(
            "(4.6)",
            COND,
            "4.1",
            "∃ b̂ ∈ ker F2 with F1 b̂ ≠ 0 (D1; with (3.1) equivalent to rank[F1ᵀ F2ᵀ] ≥ 4).",
            check!(act::eq_4_6),
        ),
        c(
            "Sec 4.1 4.6-equivalent-4.5",
            IDENT,
            "4.1",
            "'Choosing û ∈ ker F2 ensures τ_c = 0, so (4.6) is equivalent to (4.5).'",
            check!(rank::sec_4_1_4_6_equivalent_4_5),
        ),
        c(
            "Def 4.4",
            DEF,
            "4.1",
            "A GTM is statically hoverable if it satisfies (3.1), (4.2) and (4.4).",
            check!(act::def_4_4),
        ),
        c(
            "(4.7)",
            DEF,
            "4.1",
            "Hover input u = δ b̂ with δ = mg/‖F1 b̂‖, b̂ ∈ ker F2, and R chosen with R F1 b̂ ∝ e3.",
            check!(crate::checks::controller::eq_4_7),
        ),
        c(
            "Sec 4.2 hover-input-line",
            IDENT,
            "4.2",
            "u = δ b̂ 'imposes a geometric constraint, defining a line in the input space along which u must lie to maintain hovering' (stated for every GTM).",
            check!(crate::checks::coverage::sec_4_2_hover_input_line),
        ),
        c(
            "(4.8)",
            COND,
            "4.1",
            "The hover input keeps a margin: δ b̂ ∈ ℋ ⊂ 𝒰 (for the thesis platform, every u_i below 15 N / c_f).",
            check!(act::eq_4_8),
        ),
        c(
            "Prop 4.2",
            COND,
            "4.1",
            "SHC: rank F2 = 3 and ∃ b̂ ∈ ker F2 with F1 b̂ ≠ 0 and δ b̂ ∈ ℋ for δ = mg/‖F1 b̂‖ ⇒ statically hoverable.",
            check!(act::prop_4_2),
        ),
        c(
            "Prop 4.3",
            IDENT,
            "4.1",
            "A statically hoverable GTM has a decoupled direction, e.g. d⋆ = F1 ũ/‖F1 ũ‖ (4.9) for ũ satisfying Prop 4.2.",
            check!(act::prop_4_3),
        ),
        c(
            "(4.9)",
            DEF,
            "4.1",
            "d⋆ = F1 ũ / ‖F1 ũ‖.",
            check!(act::eq_4_9),
        ),
        c(
            "Prop 4.4",
            IDENT,
            "4.1",
            "A GTM can be statically hoverable only if |𝒞| ≥ 4 (at least four controllable rotors).",
            check!(act::prop_4_4),
        ),
    ]
}
