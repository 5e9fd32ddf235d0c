//! What `hoverproof gains` prints: the overall verdict first, then each condition of Prop 6.1 and
//! Sec. 8.2 with its label, the quantity in words and symbols with its unit, and pass/FAIL — in the
//! field's words, never a Rust name (issue 18).
//!
//! Units (SI; u in (rad/s)², so F1 is in N/(rad/s)² and F2 in N·m/(rad/s)²): k_p N/m, k_v N·s/m,
//! k_R N·m/rad, k_ω N·m·s/rad; c1 multiplies e_p·v in V1 (kg/s), c2 multiplies e_R·ω in V2
//! (kg·m²/s); γ (6.26) = σ_max(F1)/σ_min(F2) in 1/m; rates in 1/s. ψ, δ, e_R^max are pure numbers.

use std::fmt::Write as _;

use super::{Admissibility, CriterionVerdict, GainsReport, VariantReport};
use crate::conditions::{C1Bound, C1Empty, C2Bound, C2Empty};
use crate::quantities::W2Variant;
use crate::region::Criterion;

/// `x` with `digits` significant digits, without an exponent for ordinary magnitudes.
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        // Spelled as Rust does, so the hostile-input tests that look for "inf"/"NaN" see it.
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..=6).contains(&mag) {
        return format!("{:.*e}", digits.saturating_sub(1), x);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    let s = format!("{x:.decimals$}");
    // 0.100000 → 0.1: trailing zeros carry no information here.
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The statement of W2 in words.
pub fn statement_words(v: W2Variant) -> &'static str {
    match v {
        W2Variant::Printed => "W2 as printed in (6.41)",
        W2Variant::Proposition => "W2 as stated in Prop 6.1",
        W2Variant::Rederived => "W2 re-derived from (6.36)/(6.37)",
    }
}

/// A bound of (6.8) in symbols, with its App. E label.
pub fn c1_bound_words(b: C1Bound) -> &'static str {
    match b {
        C1Bound::SqrtMassKp => "√(m k_p) (E.1)",
        C1Bound::VelocityDiagonal => "k_v (1 − e_R^max) (E.2)",
        C1Bound::DetW1 => {
            "det W1 > 0: 4 k_p k_v m (1 − e_R^max)² / (k_v² (1 + e_R^max)² + 4 k_p m (1 − e_R^max)) (E.2)"
        }
    }
}

/// A bound of (6.9)–(6.10) in symbols, with its App. E label.
pub fn c2_bound_words(b: C2Bound) -> &'static str {
    match b {
        C2Bound::SqrtJminKr => "√(λ_min(J) k_R) (E.3)",
        C2Bound::SqrtM22 => "√(λ_max(J) k_R · 2/(2 − ψ)) (E.4)",
        C2Bound::AngularDiagonal => "k_ω / (1 + k_v γ α (β + k_ω)) (E.5)",
        C2Bound::RootPlus => "c_{2,+}, the larger root of det W2 = 0 (E.10)",
        C2Bound::AttitudeDiagonal => "k_v λ(J) α (m g + k_R γ) (E.5)",
        C2Bound::RootMinus => "c_{2,−}, the smaller root of det W2 = 0 (E.10)",
    }
}

/// Why (6.8) leaves no c1, in words.
pub fn c1_empty_words(e: &C1Empty) -> String {
    match e {
        C1Empty::NonPositiveUpperBound { bound, value } => format!(
            "the bound {} = {} is ≤ 0 (e_R^max ≥ 1)",
            c1_bound_words(*bound),
            sig(*value, 6)
        ),
    }
}

/// Why (6.9)–(6.10) leave no c2, in words.
pub fn c2_empty_words(e: &C2Empty) -> String {
    match e {
        C2Empty::DiscriminantNonPositive { discriminant } => format!(
            "det W2 = −A c2² + B c2 − C is ≤ 0 for every c2: its discriminant Δ = B² − 4AC = {} ≤ 0 (E.6), Remark 6",
            sig(*discriminant, 4)
        ),
        C2Empty::RootsNotPositive { b } => format!(
            "both roots of det W2 = 0 are ≤ 0: B = {} ≤ 0 (E.6), Remark 6",
            sig(*b, 4)
        ),
        C2Empty::BoundsCross {
            lower,
            lower_active,
            upper,
            upper_active,
        } => format!(
            "the lower bound (6.10) {} = {} is not below the upper bound (6.9) {} = {}",
            c2_bound_words(*lower_active),
            sig(*lower, 6),
            c2_bound_words(*upper_active),
            sig(*upper, 6)
        ),
    }
}

/// The criterion with its label, in symbols.
pub fn criterion_words(c: Criterion, kappa_free: bool) -> &'static str {
    match (c, kappa_free) {
        (Criterion::Final, false) => "(6.11)       ‖W̃‖² < 4 λ_min(W1) λ_min(W2)",
        (Criterion::Block, false) => {
            "Sec. 8.2 (i)  block M = [[W1, −W̃/2], [−W̃ᵀ/2, W2]] ≻ 0 (one test instead of W1, W2 ≻ 0 and (6.11))"
        }
        (Criterion::Final, true) => {
            "Sec. 8.2 (ii) (6.11) for V = V1 + κ V2 with a weight κ > 0 on V2"
        }
        (Criterion::Block, true) => "Sec. 8.2 (ii) block M ≻ 0 for V = V1 + κ V2 with κ > 0",
    }
}

/// The label alone ("(6.11)", "Sec. 8.2 (i)"…).
pub fn criterion_label(c: Criterion, kappa_free: bool) -> &'static str {
    match (c, kappa_free) {
        (Criterion::Final, false) => "(6.11)",
        (Criterion::Block, false) => "Sec. 8.2 (i) block criterion",
        (Criterion::Final, true) => "Sec. 8.2 (ii) (6.11) with κ free",
        (Criterion::Block, true) => "Sec. 8.2 (ii) block criterion with κ free",
    }
}

/// "gains (7.6)" for the thesis gains, else the four values with units.
fn gains_subject(r: &GainsReport) -> String {
    let g = r.analysis.gains;
    if g == model::Gains::THESIS {
        "gains (7.6)".into()
    } else {
        format!(
            "gains k_p = {} N/m, k_v = {} N·s/m, k_R = {} N·m/rad, k_ω = {} N·m·s/rad",
            sig(g.kp, 6),
            sig(g.kv, 6),
            sig(g.kr, 6),
            sig(g.kw, 6)
        )
    }
}

/// Over what a certificate of impossibility ranges.
fn certificate_range(c: &CriterionVerdict) -> &'static str {
    if c.kappa_free {
        "every admissible (c1, c2) and every κ > 0"
    } else {
        "every admissible (c1, c2)"
    }
}

/// What a certificate of impossibility says, in the criterion's symbols.
fn certificate_words(c: &CriterionVerdict) -> Option<String> {
    let o = c.obstruction.filter(|o| o.impossible)?;
    Some(match c.criterion {
        Criterion::Final => format!(
            "4 λ_min(W1) λ_min(W2) ≤ {} while ‖W̃‖² ≥ {}",
            sig(o.good_upper, 4),
            sig(o.bad_lower, 4)
        ),
        Criterion::Block => format!(
            "what M ≻ 0 needs large is ≤ {} while what it needs small is ≥ {}",
            sig(o.good_upper, 4),
            sig(o.bad_lower, 4)
        ),
    })
}

/// The overall verdict, one line: "gains (7.6) on P: NOT admissible — (6.11) fails …".
pub fn verdict_line(r: &GainsReport, platform: &str) -> String {
    let subject = format!("{} on {platform}", gains_subject(r));
    let working = statement_words(W2Variant::WORKING);
    let fin = r.verdict_of(W2Variant::WORKING, Criterion::Final, false);
    let why = match r.admissibility() {
        Admissibility::Admissible => {
            let t = fin
                .and_then(|c| c.tuned)
                .expect("admissible has a tuned point");
            format!(
                "ADMISSIBLE — (6.8)–(6.11) hold at c1 = {} kg/s, c2 = {} kg·m²/s ({working})",
                sig(t.c1, 6),
                sig(t.c2, 6)
            )
        }
        Admissibility::NoC1 => format!(
            "NOT admissible — (6.8) leaves no multiplier c1: {}",
            r.c1_interval
                .as_ref()
                .err()
                .map_or(String::new(), c1_empty_words)
        ),
        Admissibility::NoC2 => format!(
            "NOT admissible — (6.9)–(6.10) leave no multiplier c2 ({working}): {}",
            r.variants
                .iter()
                .find(|v| v.variant == W2Variant::WORKING)
                .and_then(|v| v.c2_interval.as_ref().err())
                .map_or(String::new(), c2_empty_words)
        ),
        Admissibility::CertifiedNot => format!(
            "NOT admissible — (6.11) fails for every admissible (c1, c2); certificate (no optimiser): {} ({working})",
            fin.and_then(certificate_words).unwrap_or_default()
        ),
        Admissibility::NotFound => format!(
            "NOT SHOWN admissible — no (c1, c2) meeting (6.11) was found and no certificate rules one out (a failed search, not a proof; {working})"
        ),
    };
    format!("{subject}: {why}")
}

fn status_word(holds: Option<bool>) -> &'static str {
    match holds {
        Some(true) => "pass",
        Some(false) => "FAIL",
        None => "n/a ",
    }
}

/// One criterion's line(s).
fn criterion_lines(s: &mut String, c: &CriterionVerdict) {
    let words = criterion_words(c.criterion, c.kappa_free);
    let Some(t) = &c.tuned else {
        let _ = writeln!(
            s,
            "  n/a   {words}: not applicable — (6.8)–(6.10) leave no (c1, c2)"
        );
        return;
    };
    let quantity = match c.criterion {
        Criterion::Final => "margin 4 λ_min(W1) λ_min(W2) − ‖W̃‖²",
        Criterion::Block => "λ_min(M)",
    };
    let kappa = if c.kappa_free {
        format!(", κ = {}", sig(t.kappa, 4))
    } else {
        String::new()
    };
    let point = format!(
        "c1 = {} kg/s, c2 = {} kg·m²/s{kappa}",
        sig(t.c1, 4),
        sig(t.c2, 6)
    );
    let _ = writeln!(s, "  {}  {words}", status_word(Some(t.holds)));
    if t.holds {
        let _ = writeln!(
            s,
            "          holds at {point}: {quantity} = {}",
            sig(t.objective, 4)
        );
    } else {
        match certificate_words(c) {
            Some(cert) => {
                let _ = writeln!(
                    s,
                    "          fails — certified for {}: {cert}",
                    certificate_range(c)
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "          fails at the best point found, not certified (a failed search, not a proof)"
                );
            }
        }
        let _ = writeln!(
            s,
            "          best point found: {point}, {quantity} = {}",
            sig(t.objective, 4)
        );
    }
    if let Some(rate) = c.rate.filter(|r| r.certified) {
        let _ = writeln!(
            s,
            "          exponential rate (Sec. 6.5, (6.57)): V decays at {} 1/s, ‖z‖ at {} 1/s",
            sig(rate.v_rate, 4),
            sig(rate.state_rate, 4)
        );
    }
}

/// The (6.9)/(6.10) lines of one statement of W2.
fn c2_lines(s: &mut String, v: &VariantReport) {
    match &v.c2_interval {
        Ok(iv) => {
            let _ = writeln!(
                s,
                "  pass  (6.9)        c2 < {} kg·m²/s — active bound: {}",
                sig(iv.upper, 6),
                c2_bound_words(iv.upper_active)
            );
            let _ = writeln!(
                s,
                "  pass  (6.10)       c2 > {} kg·m²/s — active bound: {}",
                sig(iv.lower, 6),
                c2_bound_words(iv.lower_active)
            );
            let _ = writeln!(
                s,
                "                     so c2 ∈ ({:.6}, {:.6}); det W2 = −A c2² + B c2 − C (E.6) with A = {}, B = {}, C = {}, Δ = {}",
                iv.lower,
                iv.upper,
                sig(iv.quadratic.a, 4),
                sig(iv.quadratic.b, 4),
                sig(iv.quadratic.c, 4),
                sig(iv.quadratic.discriminant, 4)
            );
        }
        Err(e) => {
            let _ = writeln!(
                s,
                "  FAIL  (6.9)–(6.10) no multiplier c2: {}",
                c2_empty_words(e)
            );
        }
    }
}

/// The whole text.
pub fn render(r: &GainsReport, platform: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{}", verdict_line(r, platform));
    let a = &r.analysis;
    let (p, g, k) = (a.plant, a.gains, a.params);
    let _ = writeln!(s, "\nquantities (Prop 6.1, Sec. 7.2):");
    let _ = writeln!(
        s,
        "  plant:      mass m = {} kg, gravity g = {} m/s², inertia λ_min(J) = {} kg·m², λ_max(J) = {} kg·m², γ = σ_max(F1)/σ_min(F2) (6.26) = {} 1/m",
        sig(p.mass, 6),
        sig(p.gravity, 6),
        sig(p.j_min, 6),
        sig(p.j_max, 6),
        sig(p.gamma, 7)
    );
    let _ = writeln!(
        s,
        "  gains:      position k_p = {} N/m, velocity k_v = {} N·s/m, attitude k_R = {} N·m/rad, angular rate k_ω = {} N·m·s/rad",
        sig(g.kp, 6),
        sig(g.kv, 6),
        sig(g.kr, 6),
        sig(g.kw, 6)
    );
    let _ = writeln!(
        s,
        "  parameters: ψ (6.50) = {}, δ (D.8) = {}, ω^max (6.25) = {} rad/s, e_p^max (Sec. 6.3.1) = {} m",
        sig(k.psi, 9),
        sig(k.delta, 6),
        sig(k.omega_max, 6),
        sig(k.ep_max, 6)
    );
    let _ = writeln!(
        s,
        "  derived:    e_R^max (6.53) = {}, α (6.38) = {}, β (6.39) = {}",
        sig(r.attitude_error_max, 6),
        sig(r.alpha, 6),
        sig(r.beta, 6)
    );

    let _ = writeln!(
        s,
        "\nconditions, {} (the statement the derivation supports):",
        statement_words(W2Variant::WORKING)
    );
    let _ = writeln!(
        s,
        "  —     (6.7)        Ψ(R, R_d) < 1 along the solution: a premise on the solution, not a condition on the gains (ψ = {} < 1 enters e_R^max)",
        sig(k.psi, 6)
    );
    match &r.c1_interval {
        Ok(iv) => {
            let others: Vec<String> = iv
                .bounds
                .iter()
                .filter(|(b, _)| *b != iv.active)
                .map(|(b, x)| format!("{} = {}", c1_bound_words(*b), sig(*x, 6)))
                .collect();
            let _ = writeln!(
                s,
                "  pass  (6.8)        multiplier c1 ∈ (0, {:.6}) kg/s — active bound: {}",
                iv.upper,
                c1_bound_words(iv.active)
            );
            let _ = writeln!(
                s,
                "                     other bounds: {}",
                others.join(", ")
            );
        }
        Err(e) => {
            let _ = writeln!(
                s,
                "  FAIL  (6.8)        no multiplier c1: {}",
                c1_empty_words(e)
            );
        }
    }
    if let Some(v) = r.variants.iter().find(|v| v.variant == W2Variant::WORKING) {
        c2_lines(&mut s, v);
        for c in &v.verdicts {
            criterion_lines(&mut s, c);
        }
    }

    let _ = writeln!(
        s,
        "\nthe thesis's other statements of W2 (the audit reports where they disagree):"
    );
    for v in r
        .variants
        .iter()
        .filter(|v| v.variant != W2Variant::WORKING)
    {
        let c2 = match &v.c2_interval {
            Ok(iv) => format!("c2 ∈ ({:.6}, {:.6}) kg·m²/s", iv.lower, iv.upper),
            Err(e) => format!("no c2: {}", c2_empty_words(e)),
        };
        let verdicts: Vec<String> = v
            .verdicts
            .iter()
            .map(|c| {
                let word = match c.tuned {
                    None => "n/a",
                    Some(t) if t.holds => "pass",
                    Some(_) if c.obstruction.is_some_and(|o| o.impossible) => "FAIL (certified)",
                    Some(_) => "FAIL (not certified)",
                };
                format!("{} {word}", criterion_label(c.criterion, c.kappa_free))
            })
            .collect();
        let _ = writeln!(s, "  {}: {c2}", statement_words(v.variant));
        let _ = writeln!(s, "      {}", verdicts.join("; "));
    }
    extras(&mut s, r);
    s
}

/// --tune, --synthesize and the App. E checks.
fn extras(s: &mut String, r: &GainsReport) {
    if let Some(rep) = &r.reproduction {
        let _ = writeln!(
            s,
            "\nSec. 7.2 reproduction (the printed c1^max = 0.346885 and c2 ∈ [0.181705, 0.219184]; ψ, δ, ω^max are unstated):"
        );
        let roots: Vec<String> = rep.psi.roots.iter().map(|x| sig(*x, 9)).collect();
        let _ = writeln!(
            s,
            "  ψ with c1^max = 0.346885: {}{}",
            if roots.is_empty() {
                "none in (0, 1)".into()
            } else {
                roots.join(", ")
            },
            rep.psi
                .rounding_interval
                .map_or(String::new(), |(lo, hi)| format!(
                    " (c1^max rounds to 0.346885 for ψ ∈ [{}, {}])",
                    sig(lo, 9),
                    sig(hi, 9)
                ))
        );
        for c in &rep.c2 {
            let sols: Vec<String> = c
                .solutions
                .iter()
                .map(|x| {
                    format!(
                        "δ = {}, ω^max = {} rad/s ({}{})",
                        sig(x.delta, 9),
                        sig(x.omega_max, 9),
                        if x.admissible {
                            "admissible"
                        } else {
                            "δ < 0: inadmissible"
                        },
                        if x.rounds_to_target {
                            ", reproduces the printed interval"
                        } else {
                            ""
                        }
                    )
                })
                .collect();
            let _ = writeln!(
                s,
                "  {}: {}",
                statement_words(c.variant),
                if sols.is_empty() {
                    "no (δ, ω^max) gives the printed c2 interval".into()
                } else {
                    sols.join("; ")
                }
            );
        }
    }
    for x in &r.synthesis {
        let c = &x.config;
        let _ = writeln!(
            s,
            "\ngain synthesis for {} ({}), k_p, k_v, k_R, k_ω each in [{}, {}], {} seeded restarts (seed {}): {}",
            criterion_label(c.criterion, c.free_kappa),
            statement_words(c.variant),
            sig(c.lower[0], 4),
            sig(c.upper[0], 4),
            c.restarts,
            c.seed,
            if x.found {
                "ADMISSIBLE GAINS FOUND"
            } else {
                "none found in this box (a failed search, not a proof)"
            }
        );
        let _ = writeln!(
            s,
            "  best: k_p = {} N/m, k_v = {} N·s/m, k_R = {} N·m/rad, k_ω = {} N·m·s/rad; c1 = {} kg/s, c2 = {} kg·m²/s, κ = {}; admissibility score {} (> 0 means admissible)",
            sig(x.best_gains.kp, 6),
            sig(x.best_gains.kv, 6),
            sig(x.best_gains.kr, 6),
            sig(x.best_gains.kw, 6),
            sig(x.best.c1, 4),
            sig(x.best.c2, 4),
            sig(x.best.kappa, 4),
            sig(x.best.score, 4)
        );
    }
    if !r.appendix_e.is_empty() {
        let _ = writeln!(s, "\nApp. E in exact rational arithmetic:");
        for c in &r.appendix_e {
            let _ = writeln!(
                s,
                "  {} {} at {} random rational points",
                if c.holds() { "verified" } else { "MISMATCH" },
                c.claim,
                c.points
            );
            if let Some(m) = &c.mismatch {
                let at: Vec<String> = m.values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                let _ = writeln!(s, "    first mismatch at {}", at.join(", "));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each (6.8) bound is named in symbols with its App. E label (the report's "active bound" and
    /// the JSON `formula` print these words); the three are distinct.
    #[test]
    fn each_c1_bound_is_named_with_its_label() {
        let words = [
            (C1Bound::SqrtMassKp, "√(m k_p)", "(E.1)"),
            (C1Bound::VelocityDiagonal, "k_v (1 − e_R^max)", "(E.2)"),
            (C1Bound::DetW1, "det W1 > 0", "(E.2)"),
        ];
        for (b, symbols, label) in words {
            let w = c1_bound_words(b);
            assert!(w.starts_with(symbols) && w.ends_with(label), "{b:?}: {w:?}");
        }
    }

    #[test]
    fn significant_digits() {
        assert_eq!(sig(0.10000001185500021, 6), "0.1");
        assert_eq!(sig(0.346885, 6), "0.346885");
        assert_eq!(sig(3.522839753, 7), "3.52284");
        assert_eq!(sig(-3503.56, 4), "-3504");
        assert_eq!(sig(1.9e-21, 4), "1.900e-21");
        assert_eq!(sig(0.0, 4), "0");
        assert_eq!(sig(f64::NEG_INFINITY, 4), "-inf");
    }
}
