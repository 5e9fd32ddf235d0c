//! App. C and Sec. 6.1: the attitude-error matrix bound (C.4), 𝒟_a ⊂ 𝒟 (6.14), and the equilibrium
//! of footnote 1.

use super::{Chain, Constants, Headline, Value, half_if};
use crate::point::Point;

/// (C.4): ‖C(R_dᵀR)‖₂ ≤ 1.
pub(crate) fn h_c4(_k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::le(p.c_norm, half_if(w))
}

/// (C.4): Ψ.
pub(crate) fn d_c4(_k: &Constants, p: &Point, _c: &Chain, _w: bool, v: &mut Value) {
    v.term("Psi", p.flow.terms.psi);
}

/// Sec. 6.1: 𝒟_a ⊂ 𝒟. (6.14) defines 𝒟_a = {x ∈ 𝒟 : ‖e_p(0)‖ < e_p^max, ‖e_R(0)‖ < e_R^max, …},
/// so a state with Ψ ≥ 1 (outside L1, hence outside 𝒟) is not in 𝒟_a and the claim is vacuous
/// there; inside L1 the e_R condition gives (6.50) Ψ < ψ (‖e_R‖² = Ψ(2 − Ψ) is increasing on
/// [0, 1]). The weakened copy drops "x ∈ 𝒟" (R anywhere on SO(3)), the reading that fails.
pub(crate) fn h_da_subset_d(k: &Constants, p: &Point, w: bool) -> Headline {
    let psi = p.flow.terms.psi;
    let in_d = psi < 1.0;
    let lhs = if in_d || w { psi } else { 0.0 };
    Headline::le(lhs, k.psi)
}

/// Sec. 6.1 D-a-subset-D: Ψ, ‖e_R‖, e_R^max.
pub(crate) fn d_da_subset_d(k: &Constants, p: &Point, _c: &Chain, _w: bool, v: &mut Value) {
    v.term("Psi", p.flow.terms.psi)
        .term("|e_R|", p.z2[0])
        .term("e_R^max", k.e);
}

/// Sec. 6.1 footnote 1: X vanishes when e_R = 0, ‖X‖ ≤ ‖f_r‖‖e_R‖ on all of SO(3).
pub(crate) fn h_footnote1(_k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::le(p.x_norm, p.f_norm * p.z2[0] * half_if(w))
}

/// Sec. 6.1 footnote-equilibrium: ‖X‖, ‖e_R‖, Ψ.
pub(crate) fn d_footnote1(_k: &Constants, p: &Point, _c: &Chain, _w: bool, v: &mut Value) {
    v.term("|X|", p.x_norm)
        .term("|e_R|", p.z2[0])
        .term("Psi", p.flow.terms.psi);
}
