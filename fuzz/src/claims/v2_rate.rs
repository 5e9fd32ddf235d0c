//! Sec. 6.3.2: the sub-bounds of V̇2 (6.31)–(6.35) and the bounds (6.37), (6.40).

use nalgebra::Matrix2;

use super::omega_d::rhs_636;
use super::{Chain, Constants, Headline, Step, Value, form, half_if};
use crate::point::Point;

/// (6.31): c2 ωᵀ Cᵀ ω ≤ c2‖ω‖².
pub(crate) fn s631(k: &Constants, p: &Point, w: bool) -> Step {
    let om = p.flow.state.omega;
    let c = p.flow.c_matrix;
    Step::le(
        "(6.31)",
        k.c2 * om.dot(&(c.transpose() * om)),
        k.c2 * p.z2[1].powi(2) * half_if(w),
    )
}

/// (6.32): −c2 k_R e_Rᵀ J⁻¹ e_R ≤ −c2 k_R/λ_max(J) ‖e_R‖² (weakened: λ_min(J), Prop 6.1's entry).
pub(crate) fn s632(k: &Constants, p: &Point, w: bool) -> Step {
    let e_r = p.flow.terms.e_r;
    let jinv = p.flow.terms.e_r.dot(&(k.inertia_inv * e_r));
    let j = if w { k.jmin } else { k.jmax };
    Step::le(
        "(6.32)",
        -k.c2 * k.kr * jinv,
        -k.c2 * k.kr / j * p.z2[0].powi(2),
    )
}

/// (6.33): −c2 k_ω e_Rᵀ J⁻¹ ω ≤ c2 k_ω/λ_min(J) ‖e_R‖‖ω‖ (weakened: λ_max(J)).
pub(crate) fn s633(k: &Constants, p: &Point, w: bool) -> Step {
    let (_, _, e_r, om) = p.vectors();
    let j = if w { k.jmax } else { k.jmin };
    Step::le(
        "(6.33)",
        -k.c2 * k.kw * e_r.dot(&(k.inertia_inv * om)),
        k.c2 * k.kw / j * p.z2[0] * p.z2[1],
    )
}

/// (6.34): −c2 ωᵀ C Rᵀ R_d ω_d ≤ c2 ‖ω‖‖ω_d‖.
pub(crate) fn s634(k: &Constants, p: &Point, w: bool) -> Step {
    let f = &p.flow;
    let om = f.state.omega;
    let lhs = -k.c2 * om.dot(&(f.c_matrix * f.state.r.transpose() * f.terms.r_d * f.omega_d));
    Step::le("(6.34)", lhs, k.c2 * p.z2[1] * p.omega_d_norm * half_if(w))
}

/// (6.35): −k_R e_Rᵀ Rᵀ R_d ω_d ≤ k_R ‖e_R‖‖ω_d‖.
pub(crate) fn s635(k: &Constants, p: &Point, w: bool) -> Step {
    let f = &p.flow;
    let lhs = -k.kr
        * f.terms
            .e_r
            .dot(&(f.state.r.transpose() * f.terms.r_d * f.omega_d));
    Step::le("(6.35)", lhs, k.kr * p.z2[0] * p.omega_d_norm * half_if(w))
}

/// (6.31) as a claim: the step is the headline.
pub(crate) fn h631(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::of(s631(k, p, w))
}
/// (6.32) as a claim.
pub(crate) fn h632(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::of(s632(k, p, w))
}
/// (6.33) as a claim.
pub(crate) fn h633(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::of(s633(k, p, w))
}
/// (6.34) as a claim.
pub(crate) fn h634(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::of(s634(k, p, w))
}
/// (6.35) as a claim.
pub(crate) fn h635(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::of(s635(k, p, w))
}

/// (6.22) expanded from the vectors.
fn expansion_622(k: &Constants, p: &Point) -> f64 {
    let f = &p.flow;
    let (_, _, e_r, om) = p.vectors();
    let jinv = k.inertia_inv;
    let rt_rd_wd = f.state.r.transpose() * f.terms.r_d * f.omega_d;
    -k.kw * om.norm_squared() + k.c2 * om.dot(&(f.c_matrix * om))
        - k.c2 * k.kr * e_r.dot(&(jinv * e_r))
        - k.c2 * k.kw * e_r.dot(&(jinv * om))
        - k.c2 * om.dot(&(f.c_matrix * rt_rd_wd))
        - k.kr * e_r.dot(&rt_rd_wd)
}

/// The display after (6.35), with ‖ω_d‖ still exact.
fn bound_after_635(k: &Constants, p: &Point, omega_d_norm: f64) -> f64 {
    let (er, w) = (p.z2[0], p.z2[1]);
    -(k.kw - k.c2) * w * w - k.c2 * k.kr / k.jmax * er * er
        + k.c2 * k.kw / k.jmin * er * w
        + k.c2 * w * omega_d_norm
        + k.kr * er * omega_d_norm
}

/// (6.37)/(6.40): the chain from the exact V̇2 through (6.22), (6.31)–(6.36) to (6.37)
/// (`rhs_637` is bounds' [`bounds::Analysis::v2_dot_bound`] with the re-derived W2 at the point).
pub(crate) fn steps_v2(k: &Constants, p: &Point, rhs_637: f64) -> [Step; 9] {
    let bound_636 = rhs_636(k, p, false);
    [
        Step::eq("(6.22) = exact V2dot", expansion_622(k, p), p.flow.v2_dot),
        s631(k, p, false),
        s632(k, p, false),
        s633(k, p, false),
        s634(k, p, false),
        s635(k, p, false),
        Step::le(
            "Sec 6.3.2 V2dot <= bound after (6.35)",
            p.flow.v2_dot,
            bound_after_635(k, p, p.omega_d_norm),
        ),
        Step::le("(6.36)", p.omega_d_norm, bound_636),
        // Substituting (6.36) into the display after (6.35) gives (6.37) (an identity).
        Step::eq(
            "Sec 6.3.2 bound after (6.35) with (6.36) = (6.37)",
            bound_after_635(k, p, bound_636),
            rhs_637,
        ),
    ]
}

/// (6.37)/(6.40): −z2ᵀW2 z2 + z1ᵀW21 z2 for a W2 (weakened: the cross term dropped).
pub(crate) fn v2_rhs(k: &Constants, p: &Point, w2: &Matrix2<f64>, w: bool) -> f64 {
    let cross = if w { 0.0 } else { form(&p.z1, &k.w21, &p.z2) };
    -form(&p.z2, w2, &p.z2) + cross
}

/// (6.37): V̇2 ≤ −z2ᵀW2 z2 + z1ᵀW21 z2 with W2 re-derived from (6.36).
pub(crate) fn h637(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::le(p.flow.v2_dot, v2_rhs(k, p, &k.w2_rederived, w))
}

/// (6.37): its chain and terms.
pub(crate) fn d637(_k: &Constants, p: &Point, c: &Chain, _w: bool, v: &mut Value) {
    v.steps_from(&c.v2)
        .term("V2dot (exact)", p.flow.v2_dot)
        .term("|omega_d| (exact)", p.omega_d_norm)
        .term("|f_r|", p.f_norm);
}

/// (6.40): V̇2 ≤ −z2ᵀW2 z2 + z1ᵀW21 z2 with W2 as printed in (6.41).
pub(crate) fn h640(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::le(p.flow.v2_dot, v2_rhs(k, p, &k.w2_printed, w))
}

/// (6.40): the (6.37) chain, then (6.37) ≤ (6.40), and its terms.
pub(crate) fn d640(_k: &Constants, p: &Point, c: &Chain, _w: bool, v: &mut Value) {
    v.steps_from(&c.v2)
        .step(Step::le(
            "(6.37) <= (6.40) with printed (6.41)",
            c.v2_rhs_rederived,
            c.v2_rhs_printed,
        ))
        .term("V2dot (exact)", p.flow.v2_dot)
        .term("|omega_d| (exact)", p.omega_d_norm)
        .term("|f_r|", p.f_norm);
}
