//! Weight-bearing sentences that had no entry: dimension counts, memberships ("must lie in") and
//! properties stated for every GTM where only the thesis's quadrotor bears them out.

use model::Platform;
use model::allocation::{Allocation, kernel_basis};
use model::analysis::Analysis;
use nalgebra::DVector;
use serde_json::json;

use super::actuation::star_hexarotor;
use crate::judge::{AuditContext, Outcome};

/// Two hover inputs of `p` that are not collinear, if the hover set is more than a line: u1 = the
/// LP's hover input (4.7), u2 = u1 moved along a kernel direction orthogonal to it, kept in the
/// rotor limits and rescaled to ‖F1 u2‖ = mg. Both satisfy F2 u = 0 (residuals returned).
fn two_hover_inputs(p: &Platform) -> Option<(DVector<f64>, DVector<f64>, f64)> {
    let a = Allocation::new(p);
    let k = kernel_basis(&a.f2);
    if k.ncols() < 2 {
        return None;
    }
    let sol = Analysis::of(p).hover.solution?;
    let u1 = sol.hover_input.clone();
    let mg = p.mass * p.gravity;
    // A kernel direction orthogonal to u1.
    let mut w = k.column(0).into_owned();
    for j in 0..k.ncols() {
        let c = k.column(j).into_owned();
        let cand = &c - &u1 * (u1.dot(&c) / u1.norm_squared());
        if cand.norm() > w.norm() * 0.5 || j == 0 {
            w = cand;
        }
    }
    let w = w.normalize();
    let eps = 0.05 * u1.min().max(1e-3);
    let u2 = &u1 + &w * eps;
    let u2 = &u2 * (mg / (&a.f1 * &u2).norm());
    let residual = (&a.f2 * &u1).norm().max((&a.f2 * &u2).norm());
    Some((u1, u2, residual))
}

/// Sec 4.2 hover-input-line: "[u = δ b̂, (4.7)] … defining a line in the input space along which u must lie to
/// maintain hovering" — a membership stated for every GTM. The hover inputs are
/// {u ∈ ker F2 ∩ 𝒰 : ‖F1 u‖ = mg}, of dimension dim ker F2 − 1: a line (span b̂) only when
/// dim ker F2 = 1 (n = 4 with (3.1)). Checked on the audited platform and on a statically hoverable
/// hexarotor of the thesis's class (Sec. 1.2's Y hexarotor).
pub fn sec_4_2_hover_input_line(ctx: &AuditContext) -> Outcome {
    sec_4_2_hover_input_line_on(&[ctx.platform.clone(), star_hexarotor(20.0, 60.0)])
}

/// The check on the given platforms (the negative control passes the quadrotor alone).
pub fn sec_4_2_hover_input_line_on(platforms: &[Platform]) -> Outcome {
    let mut rows = Vec::new();
    for p in platforms {
        let a = Allocation::new(p);
        let dim = kernel_basis(&a.f2).ncols();
        let hoverable = Analysis::of(p).hover.statically_hoverable;
        rows.push(json!({ "platform": p.name, "n": p.rotors.len(), "dim_ker_F2": dim, "statically_hoverable": hoverable }));
        if !hoverable {
            continue;
        }
        if let Some((u1, u2, res)) = two_hover_inputs(p) {
            let mg = p.mass * p.gravity;
            let f1 = (&a.f1 * &u1).norm();
            let f2 = (&a.f1 * &u2).norm();
            let cos = u1.dot(&u2) / (u1.norm() * u2.norm());
            let tol = 1e-9 * (1.0 + u1.norm());
            if res <= tol
                && (f1 - mg).abs() <= 1e-9 * mg
                && (f2 - mg).abs() <= 1e-9 * mg
                && cos < 1.0 - 1e-9
                && u2.min() >= 0.0
            {
                return Outcome::violated(
                    format!(
                        "not a line for every GTM: {} (n = {}, dim ker F2 = {dim}) has two non-collinear hover inputs in ker F2 with ‖F1 u‖ = mg (cos = {cos:.9}); the hover set has dimension dim ker F2 − 1, a line only for n = 4",
                        p.name,
                        p.rotors.len()
                    ),
                    json!({ "platforms": rows }),
                    json!({ "platform": p.name, "u1": u1.as_slice(), "u2": u2.as_slice(), "max_residual_F2u": res, "F1u_norms": [f1, f2], "mg": mg }),
                );
            }
        }
    }
    let ok = rows
        .iter()
        .all(|r| r["dim_ker_F2"] == 1 || r["statically_hoverable"] == false);
    if ok {
        Outcome::verified(
            "dim ker F2 = 1 on every hoverable platform checked: the hover inputs lie on the line span b̂ (4.7)",
            json!({ "platforms": rows }),
        )
    } else {
        Outcome::not_checked(format!(
            "dim ker F2 > 1 but no second hover input within the limits was constructed: {rows:?}"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    #[test]
    fn hover_inputs_form_a_line_only_for_four_rotors() {
        let o = sec_4_2_hover_input_line(&AuditContext::thesis_default());
        assert_eq!(o.verdict, Verdict::Violated, "{}", o.summary);
        // Negative control: on the thesis quadrotor alone the sentence holds.
        let q = sec_4_2_hover_input_line_on(&[Platform::thesis_quadrotor()]);
        assert_eq!(q.verdict, Verdict::Verified, "{}", q.summary);
    }
}
