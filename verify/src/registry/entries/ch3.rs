//! Ch. 3: actuation properties.

use super::kind::*;
use super::{Claim, c};
use crate::checks::actuation as act;
use crate::checks::geometry as geo;
use crate::checks::{rank, text, tilted_quadrotor as tq};

pub(super) fn claims() -> Vec<Claim> {
    vec![
        c(
            "(3.1)",
            COND,
            "3",
            "Standing assumption: rank(F2) = 3.",
            check!(act::eq_3_1),
        ),
        c(
            "(3.2)",
            DEF,
            "3",
            "T = [A2 B2] ∈ R^(n×n) nonsingular.",
            check!(act::eq_3_2),
        ),
        c(
            "(3.3)",
            DEF,
            "3",
            "Im(A2) = Im(F2ᵀ) and Im(B2) = ker(F2).",
            check!(act::eq_3_3),
        ),
        c(
            "(3.4)",
            IDENT,
            "3",
            "u = T ũ = A2 ũ_A + B2 ũ_B.",
            check!(act::eq_3_4),
        ),
        c(
            "(3.5)",
            IDENT,
            "3",
            "f_c = F1 A2 ũ_A + F1 B2 ũ_B =: f_c^A + f_c^B.",
            check!(act::eq_3_5),
        ),
        c(
            "(3.6)",
            IDENT,
            "3",
            "τ_c = F2 A2 ũ_A + F2 B2 ũ_B with τ_c^B = 0 and F2 A2 invertible.",
            check!(act::eq_3_6),
        ),
        c(
            "Def 3.1",
            DEF,
            "3",
            "FC if dim 𝔉_B = 0 (F1 B2 = 0); PC if 1 ≤ dim 𝔉_B < 3 and 𝔉_B ⊂ 𝔉; FD if 𝔉_B = 𝔉 (⇔ 𝔉_A ⊆ 𝔉_B).",
            check!(act::def_3_1),
        ),
        c(
            "Def 3.2",
            DEF,
            "3",
            "D1 if dim 𝔉_B ≥ 1, D2 if ≥ 2, D3 if = 3; SD1 / SD2 if exactly 1 / 2.",
            check!(act::def_3_2),
        ),
        c(
            "(3.7)",
            IDENT,
            "3",
            "D3 is equivalent to rank(F) = 6.",
            check!(act::eq_3_7),
        ),
        c(
            "(3.8)",
            STEP,
            "3",
            "rank(F T) = rank([F1A2 F1B2; F2A2 0]) = 6, so rank F = 6 iff rank(F1 B2) = 3.",
            check!(act::eq_3_8),
        ),
        c(
            "Table 3.1",
            NUM,
            "3",
            "The classification table over dim 𝔉_B ∈ {0..3} and 𝔉_B ⊊ 𝔉 vs 𝔉_B = 𝔉: FC, PC & SD1/SD2, FD & SD1/SD2, D3; the two N/A cells cannot occur; dim 𝔉_B = 2 ⇒ dim 𝔉 ≥ 2, = 3 ⇒ dim 𝔉 = 3.",
            check!(rank::table_3_1),
        ),
        c(
            "(3.9)",
            DEF,
            "3.1",
            "Collinear multirotor: F1 = [c_f1 z_P … c_fn z_P] (the general (2.14)–(2.15) with α_i = β_i = 0).",
            check!(geo::eq_3_9),
        ),
        c(
            "(3.10)",
            DEF,
            "3.1",
            "Collinear multirotor: F2 = [c_fi r_i × z_P] + [c_τi z_P] (the general (2.16)–(2.17) with α_i = β_i = 0).",
            check!(geo::eq_3_10),
        ),
        c(
            "Sec 3.1 F2F1T-decomposition",
            IDENT,
            "3.1",
            "For a collinear multirotor F2 F1ᵀ = C_f + C_τ with C_f = ((Σ c_fi² r_i) × z_P) z_Pᵀ and C_τ = (Σ c_fi c_τi) z_P z_Pᵀ.",
            check!(tq::sec_3_1_f2f1t_decomposition),
        ),
        c(
            "(3.11)",
            IDENT,
            "3.1",
            "For a collinear multirotor balanced in pairs (r_i = −r_j, c_fi = c_fj, c_τi = −c_τj): F1 A2 = 0, hence FD with a single decoupled direction (SD1).",
            check!(tq::eq_3_11),
        ),
        c(
            "(3.12)",
            DEF,
            "3.2",
            "Tilted quadrotor: F1 = c_f [[0, s, 0, −s], [s, 0, −s, 0], [c, c, c, c]] with s = sin α, c = cos α (to agree with the general construction (2.4) for α_1 = α_3 = α, α_2 = α_4 = −α).",
            check!(geo::eq_3_12),
        ),
        c(
            "(3.13)",
            DEF,
            "3.2",
            "Tilted quadrotor: F2 = c_τ [[0, s + rc, 0, −s − rc], [−s − rc, 0, s + rc, 0], [−c + rs, c − rs, −c + rs, c − rs]] with r = l c_f/c_τ (against (2.17)).",
            check!(geo::eq_3_13),
        ),
        c(
            "Sec 3.2 tilted-quadrotor-claims",
            IDENT,
            "3.2",
            "From (3.12)–(3.13): 𝔉 = R³ if s, c ≠ 0, span{e3} if s = 0, span{e1, e2} if c = 0; rank F2 = 3 unless tan α ∈ {−r, 1/r} (rank 2 at 1/r, 1 at −r); F1 T = 2c_f diag-like [[s,0,0,0],[0,−s,0,0],[0,0,0,2c]]; c = 0 ⇒ FC; c ≠ 0 ⇒ SD1 along e3, FD iff s = 0, PC otherwise.",
            check!(tq::sec_3_2_tilted_quadrotor_claims),
        ),
        c(
            "Sec 3.2 uc-undefined",
            DEF,
            "3.2",
            "Sec. 3.2 names the s(α) = 0 case 'un-coupled (UC)', a class Def 3.1 does not define (its name there is FD).",
            check!(text::sec_3_2_uc_undefined),
        ),
    ]
}
