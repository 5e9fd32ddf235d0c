//! (6.43) and Sec. 6.5: the bound on V̇ = V̇1 + V̇2 and its eigenvalue form.

use super::{Chain, Constants, Headline, Step, Value, form};
use crate::point::Point;

/// (6.43): −z1ᵀW1 z1 + z1ᵀW̃ z2 − z2ᵀW2 z2 with the printed W2 (weakened: the cross term dropped).
pub(crate) fn v_dot_rhs(k: &Constants, p: &Point, w: bool) -> f64 {
    let cross = if w {
        0.0
    } else {
        form(&p.z1, &k.w_tilde, &p.z2)
    };
    -form(&p.z1, &k.w1, &p.z1) + cross - form(&p.z2, &k.w2_printed, &p.z2)
}

/// (6.43): V̇ ≤ −z1ᵀW1 z1 + z1ᵀW̃ z2 − z2ᵀW2 z2.
pub(crate) fn h643(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::le(p.v_dot, v_dot_rhs(k, p, w))
}

/// (6.43): its two halves (6.28), (6.40), and its terms.
pub(crate) fn d643(_k: &Constants, p: &Point, c: &Chain, _w: bool, v: &mut Value) {
    v.step(Step::le("(6.28)", p.flow.v1_dot, c.v1_dot_bound))
        .step(Step::le("(6.40)", p.flow.v2_dot, c.v2_rhs_printed))
        .term("Vdot (exact)", p.v_dot)
        .term("V1dot", p.flow.v1_dot)
        .term("V2dot", p.flow.v2_dot);
}

/// Sec. 6.5 vdot-bound: V̇ ≤ −λ_min(W1)‖z1‖² + ‖W̃‖‖z1‖‖z2‖ − λ_min(W2)‖z2‖².
pub(crate) fn h_sec65_vdot(k: &Constants, p: &Point, w: bool) -> Headline {
    let (n1, n2) = (p.z1.norm(), p.z2.norm());
    let (l1, l2, wn) = (k.lmin_w1, k.lmin_w2, k.norm_w_tilde);
    let rhs = -l1 * n1 * n1 + if w { 0.0 } else { wn * n1 * n2 } - l2 * n2 * n2;
    Headline::le(p.v_dot, rhs)
}

/// Sec. 6.5 vdot-bound: (6.43) and the three eigenvalue steps, and its terms.
pub(crate) fn d_sec65_vdot(k: &Constants, p: &Point, c: &Chain, _w: bool, v: &mut Value) {
    let (n1, n2) = (p.z1.norm(), p.z2.norm());
    let (l1, l2, wn) = (k.lmin_w1, k.lmin_w2, k.norm_w_tilde);
    v.step(Step::le("(6.43)", p.v_dot, c.v_dot_rhs))
        .step(Step::le(
            "Sec 6.5 -z1'W1z1 <= -lmin(W1)|z1|^2",
            -form(&p.z1, &k.w1, &p.z1),
            -l1 * n1 * n1,
        ))
        .step(Step::le(
            "Sec 6.5 z1'W~z2 <= |W~||z1||z2|",
            form(&p.z1, &k.w_tilde, &p.z2),
            wn * n1 * n2,
        ))
        .step(Step::le(
            "Sec 6.5 -z2'W2z2 <= -lmin(W2)|z2|^2",
            -form(&p.z2, &k.w2_printed, &p.z2),
            -l2 * n2 * n2,
        ))
        .term("Vdot (exact)", p.v_dot)
        .term("lmin(W1)", l1)
        .term("lmin(W2)", l2)
        .term("|W~|", wn);
}
