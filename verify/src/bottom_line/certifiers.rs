//! The certified lines of the bottom line: what the certificates (`bounds::certify`,
//! `bounds::certified::thesis_v`) establish for the audited platform and gains, computed at run time.

use bounds::certified::thesis_v::{LmiVerdict, ThesisVVerdict, thesis_v_near_hover};
use bounds::certify::{CertifyOptions, certify};
use serde_json::json;

use super::{Answer, CertifiedLine, Q_V_DECREASES};
use crate::registry::AuditContext;

/// LES at hover and a certified region of attraction (interval branch-and-bound over the model's own
/// closed loop, small budget: the full run is `hoverproof certify`).
pub fn region_of_attraction(ctx: &AuditContext) -> Option<CertifiedLine> {
    let statement = match certify(&ctx.platform, &ctx.gains, &CertifyOptions::audit(), &|_| {}) {
        Ok(c) => {
            let s = &c.summary;
            format!(
                "LES at hover: certified (the exact equilibrium exists and is unique in a box of half-width {:.1e} — Krawczyk; P ≻ 0 and AᵀP + PA ≺ 0 for every A in a rigorous interval enclosure of the Jacobian over that box, margin {:.3}); certified region of attraction {{ρ² ≤ V ≤ c}}, c = {:.3e}: at rest an attitude error up to {:.4}° or a position error up to {:.3e} m decays, V at rate ≥ {:.3} 1/s, until V ≤ ρ² = {:.1e} ({} boxes; small audit budget — `hoverproof certify` for the full run, `hoverproof check` to re-verify)",
                s.equilibrium_radius,
                s.les_margin,
                s.c,
                s.attitude_error_deg,
                s.position_error_m,
                s.lambda,
                s.inner_radius * s.inner_radius,
                s.boxes
            )
        }
        Err(e) => format!("no certificate of LES at hover: {e}"),
    };
    Some(CertifiedLine {
        statement,
        certificate: json!({ "kind": "region_of_attraction", "budget": "CertifyOptions::audit()",
            "recheck": "hoverproof certify --json CERT && hoverproof check CERT" }),
    })
}

/// Whether V of (6.15)–(6.17), and V1 + κV2 (Sec. 8.2), decrease near hover for some admissible
/// (c1, c2): the LMI of `bounds::certified::thesis_v`, certified either way.
pub fn thesis_v(ctx: &AuditContext) -> Option<CertifiedLine> {
    let v = thesis_v_near_hover(&ctx.platform, &ctx.gains, &ctx.params)?;
    Some(CertifiedLine {
        statement: format!(
            "V of (6.15)–(6.17) near hover: {}; with a weight κ on V2 (Sec. 8.2): {}",
            kappa_one_text(&v),
            free_kappa_text(&v)
        ),
        certificate: json!({ "kind": "thesis_v_near_hover", "enclosure": v.enclosure,
            "registry": ["Sec 6.5 thesis-V-near-hover", "Sec 8.2 weighted-V-near-hover"] }),
    })
}

/// The certified answer to [`Q_V_DECREASES`], when the LMI decides it; `None` to fall back.
pub fn v_decreases_answer(ctx: &AuditContext) -> Option<Answer> {
    let v = thesis_v_near_hover(&ctx.platform, &ctx.gains, &ctx.params)?;
    let answer = match &v.kappa_one {
        LmiVerdict::Infeasible(_) => "no",
        LmiVerdict::Feasible(_) => "yes",
        LmiVerdict::Inconclusive { .. } => return None,
    };
    Some(Answer {
        question: Q_V_DECREASES.into(),
        answer,
        because: format!(
            "{}; with a weight κ on V2 (Sec. 8.2): {} — {}",
            kappa_one_text(&v),
            free_kappa_text(&v),
            enclosure_words(&v)
        ),
        evidence: serde_json::to_value(&v).unwrap_or_default(),
    })
}

/// How A and V's Hessians were enclosed, in a few words when both are rigorous (the full text, with
/// the Krawczyk box or the premises and their measured defects, is in the evidence); the whole text
/// when not (it then says PENDING).
fn enclosure_words(v: &ThesisVVerdict) -> String {
    if v.enclosure.contains("PENDING") {
        v.enclosure.clone()
    } else if let Some(e) = &v.equilibrium {
        format!(
            "A and V's Hessians enclosed rigorously over the Krawczyk box (radius {:.1e}) of the exact equilibrium (interval dual numbers and interval Taylor jets over the model's closed loop and its R_d)",
            e.krawczyk.test.radius
        )
    } else {
        "A and V's Hessians enclosed rigorously at the chart point x = 0, which is not the exact equilibrium (no Krawczyk box was found; interval dual numbers over the model's closed loop and its R_d)".into()
    }
}

fn kappa_one_text(v: &ThesisVVerdict) -> String {
    match &v.kappa_one {
        LmiVerdict::Infeasible(c) => format!(
            "for no admissible (c1, c2) does V decrease (certificate: {} directions, certified sup {:.3e} < 0)",
            c.directions.len(),
            c.certified_sup
        ),
        LmiVerdict::Feasible(f) => format!(
            "V decreases at (c1, c2) = ({:.4}, {:.4}) (interval Cholesky)",
            f.c1, f.c2
        ),
        LmiVerdict::Inconclusive { why, .. } => format!("undecided ({why})"),
    }
}

fn free_kappa_text(v: &ThesisVVerdict) -> String {
    match &v.free_kappa {
        LmiVerdict::Feasible(f) => format!(
            "V1 + κV2 decreases at (c1, c2, κ) = ({:.4}, {:.4}, {:.3})",
            f.c1, f.c2, f.kappa
        ),
        LmiVerdict::Infeasible(c) => format!(
            "no κ repairs it (certified sup {:.3e} < 0)",
            c.certified_sup
        ),
        LmiVerdict::Inconclusive { why, .. } => format!("undecided ({why})"),
    }
}
