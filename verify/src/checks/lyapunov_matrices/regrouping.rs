//! The regrouping steps (6.28), (6.37), (6.40): each display against the next at random points.

use super::*;

// ---- Regrouping steps (6.28), (6.37), (6.40) ---------------------------------------------------

pub(super) fn z(rng: &mut ChaCha8Rng) -> Vector2<f64> {
    Vector2::new(rng.random_range(0.0..3.0), rng.random_range(0.0..3.0))
}

/// The display before (6.28) ("with this restriction and rearranging the terms"), term by term.
pub(crate) fn v1_display_after_emax(s: &Sym, z1: Vector2<f64>, z2: Vector2<f64>) -> f64 {
    let (e, spin) = (s.e(), s.jmax * s.wmax + s.kw);
    let ([ep, v], [er, w]) = ([z1[0], z1[1]], [z2[0], z2[1]]);
    -(s.kv * (1.0 - e) - s.c1) * v * v + s.c1 * s.kv / s.m * (1.0 + e) * ep * v
        - s.c1 * s.kp / s.m * (1.0 - e) * ep * ep
        + s.c1 * (s.g + s.gamma * s.kr / s.m) * ep * er
        + s.kp * s.epmax * v * er
        + (s.m * s.g + s.gamma * s.kr) * v * er
        + s.c1 * s.gamma / s.m * spin * ep * w
        + s.gamma * spin * v * w
}

/// The display after (6.35): V̇2 ≤ −(k_ω − c2)‖ω‖² − c2 k_R/λ_max ‖e_R‖² + c2 k_ω/λ_min ‖e_R‖‖ω‖
/// + c2‖ω‖‖ω_d‖ + k_R‖e_R‖‖ω_d‖, with ‖ω_d‖ given.
pub(crate) fn v2_display_after_635(s: &Sym, z2: Vector2<f64>, wd: f64) -> f64 {
    let (er, w) = (z2[0], z2[1]);
    -(s.kw - s.c2) * w * w - s.c2 * s.kr / s.jmax * er * er
        + s.c2 * s.kw / s.jmin * er * w
        + s.c2 * w * wd
        + s.kr * er * wd
}

/// The right-hand side of (6.36), term by term.
pub(crate) fn omega_d_bound_636(s: &Sym, z1: Vector2<f64>, z2: Vector2<f64>) -> f64 {
    let e = s.e();
    let vel = (s.kv * s.kv / s.m - s.kp).abs() + s.kv * s.kv / s.m * e;
    s.heading()
        * (s.kp * s.kv / (s.m * s.m * s.g) * (1.0 + e) * z1[0]
            + 1.0 / (s.m * s.g) * vel * z1[1]
            + s.kv / (s.m * s.g) * (s.g + s.gamma * s.kr / s.m) * z2[0]
            + s.kv / (s.m * s.m * s.g) * s.gamma * (s.jmax * s.wmax + s.kw) * z2[1])
}

/// The four cross terms (z1 × z2) of (6.37), as printed.
pub(super) fn cross_terms_637(s: &Sym, z1: Vector2<f64>, z2: Vector2<f64>) -> f64 {
    let (h, e) = (s.heading(), s.e());
    let vel = (s.kv * s.kv / s.m - s.kp).abs() + s.kv * s.kv / s.m * e;
    let ([ep, v], [er, w]) = ([z1[0], z1[1]], [z2[0], z2[1]]);
    h * s.kr * s.kp * s.kv / (s.m * s.m * s.g) * (1.0 + e) * er * ep
        + h * s.kr / (s.m * s.g) * vel * er * v
        + s.c2 * h * s.kp * s.kv / (s.m * s.m * s.g) * (1.0 + e) * w * ep
        + s.c2 * h / (s.m * s.g) * vel * w * v
}

/// (6.37) as printed, every coefficient typed from the text.
pub(crate) fn bound_637_printed(s: &Sym, z1: Vector2<f64>, z2: Vector2<f64>) -> f64 {
    let h = s.heading();
    let spin = s.jmax * s.wmax + s.kw;
    let (er, w) = (z2[0], z2[1]);
    -(s.kw - s.c2 * (1.0 + h * s.kv / (s.m * s.m * s.g) * s.gamma * spin)) * w * w
        + (h * s.kr * s.kv / (s.m * s.g) * (s.g + s.kr * s.gamma / s.m) - s.c2 * s.kr / s.jmax)
            * er
            * er
        + (s.c2 * (s.kw / s.jmin + h * s.kv / (s.m * s.g) * (s.g + s.kr * s.gamma / s.m))
            + s.kr * h * s.kv / (s.m * s.m * s.g) * s.gamma * spin)
            * er
            * w
        + cross_terms_637(s, z1, z2)
}

/// The worst relative residual over `n` broad/audited points of `residual`.
pub(super) fn worst_residual(
    ctx: &AuditContext,
    salt: &str,
    mut residual: impl FnMut(&Sym, Vector2<f64>, Vector2<f64>) -> f64,
) -> (f64, usize, Value) {
    let base = audited_analysis(ctx).ok();
    let mut rng = ctx.rng(salt);
    let n = ctx.budget.max(1);
    let mut worst = (f64::NEG_INFINITY, Value::Null);
    for _ in 0..n {
        let s = Sym::draw(base.as_ref(), &mut rng);
        let (z1, z2) = (z(&mut rng), z(&mut rng));
        let r = residual(&s, z1, z2);
        let r = if r.is_nan() { f64::INFINITY } else { r };
        if r > worst.0 {
            worst = (
                r,
                json!({ "point": s.json(), "z1": [z1[0], z1[1]], "z2": [z2[0], z2[1]] }),
            );
        }
    }
    (worst.0, n, worst.1)
}

/// Which fuzz campaign backs the inequality part, and how the regrouping is computed.
pub(crate) struct Regrouping {
    /// The claim id the fuzzer knows.
    pub fuzz_id: &'static str,
    /// What the regrouping identity says.
    pub what: &'static str,
    /// Residual of the regrouping identity at a point (relative).
    pub residual: fn(&Sym, Vector2<f64>, Vector2<f64>) -> f64,
}

pub(super) fn rel1(a: f64, b: f64) -> f64 {
    (a - b).abs() / 1f64.max(a.abs()).max(b.abs())
}

/// (6.28): the display before it equals −z1ᵀW1z1 + z1ᵀW12z2 (bounds code).
pub(crate) const REGROUP_6_28: Regrouping = Regrouping {
    fuzz_id: "(6.28)",
    what: "the display before (6.28), typed term by term, equals −z1ᵀW1z1 + z1ᵀW12z2 as the bounds code computes it (Analysis::v1_dot_bound)",
    residual: |s, z1, z2| {
        rel1(
            v1_display_after_emax(s, z1, z2),
            s.analysis().v1_dot_bound(z1, z2, s.c1),
        )
    },
};

/// (6.37): substituting (6.36) into the display after (6.35) gives the printed (6.37), which is
/// −z2ᵀW2z2 + z1ᵀW21z2 with the re-derived W2.
pub(crate) const REGROUP_6_37: Regrouping = Regrouping {
    fuzz_id: "(6.37)",
    what: "the display after (6.35) with ‖ω_d‖ replaced by the right side of (6.36) equals the printed (6.37) term by term, and equals −z2ᵀW2z2 + z1ᵀW21z2 with W2 re-derived (W2Variant::Rederived)",
    residual: |s, z1, z2| {
        let sub = v2_display_after_635(s, z2, omega_d_bound_636(s, z1, z2));
        let printed = bound_637_printed(s, z1, z2);
        let code = s
            .analysis()
            .v2_dot_bound(z1, z2, s.c2, W2Variant::Rederived);
        rel1(sub, printed).max(rel1(printed, code))
    },
};

/// (6.40) with the printed (6.41): "the previous bound can thus be rewritten" — is (6.37) equal
/// to −z2ᵀW2z2 + z1ᵀW21z2 with the printed W2?
pub(crate) const REGROUP_6_40: Regrouping = Regrouping {
    fuzz_id: "(6.40)",
    what: "the printed (6.37) equals −z2ᵀW2z2 + z1ᵀW21z2 with W2 as printed in (6.41) (\"can thus be rewritten\")",
    residual: |s, z1, z2| {
        rel1(
            bound_637_printed(s, z1, z2),
            s.analysis().v2_dot_bound(z1, z2, s.c2, W2Variant::Printed),
        )
    },
};

/// A regrouping step (identity at random points) combined with the fuzzer's verdict on the
/// inequality over 𝒟.
pub(crate) fn regrouped_inequality(ctx: &AuditContext, step: &Regrouping) -> Outcome {
    let (worst, n, at) = worst_residual(ctx, step.fuzz_id, step.residual);
    let regroup = json!({
        "what": step.what, "points": n, "sampler": BROAD, "tolerance": ctx.tolerance,
        "max_relative_residual": worst,
    });
    if worst > ctx.tolerance {
        return Outcome::violated(
            format!(
                "regrouping fails: {} — relative residual {worst:.3e} > {:e} (of {n} points)",
                step.what, ctx.tolerance
            ),
            json!({ "regrouping": regroup }),
            at,
        );
    }
    // The inequality over 𝒟 is the fuzz claim of the same label (the one sampler of the chain).
    let ineq = crate::judge::fuzzed::sampled(ctx, step.fuzz_id);
    let evidence = json!({ "regrouping": regroup, "inequality_over_D": ineq.evidence });
    let summary = format!(
        "regrouping verified at {n} points (tol {:e}); the inequality over 𝒟: {}",
        ctx.tolerance, ineq.summary
    );
    match ineq.verdict {
        crate::judge::Verdict::HoldsOnSamples => Outcome::holds_on_samples(summary, evidence),
        crate::judge::Verdict::Violated => Outcome::violated(
            summary,
            evidence,
            ineq.counterexample.unwrap_or(Value::Null),
        ),
        _ => Outcome::not_checked(summary),
    }
}

/// (6.28): V̇1 ≤ −z1ᵀW1z1 + z1ᵀW12z2.
pub fn eq_6_28(ctx: &AuditContext) -> Outcome {
    regrouped_inequality(ctx, &REGROUP_6_28)
}

/// (6.37): the V̇2 bound after substituting (6.36).
pub fn eq_6_37(ctx: &AuditContext) -> Outcome {
    regrouped_inequality(ctx, &REGROUP_6_37)
}

/// (6.40): V̇2 ≤ −z2ᵀW2z2 + z1ᵀW21z2 with the printed W2. The "rewriting" of (6.37) into this form
/// is not exact (σ carries an extra γ), so the regrouping part reports the size of the difference
/// and the inequality part is the fuzzer's.
pub fn eq_6_40(ctx: &AuditContext) -> Outcome {
    let (worst, n, at) = worst_residual(ctx, "(6.40)", REGROUP_6_40.residual);
    let mut out = if worst > ctx.tolerance {
        // Not an identity: what remains is the inequality, which the fuzzer decides.
        let step = Regrouping {
            fuzz_id: "(6.40)",
            what: "(6.40) is its own inequality (the rewriting of (6.37) is not exact)",
            residual: |_, _, _| 0.0,
        };
        regrouped_inequality(ctx, &step)
    } else {
        regrouped_inequality(ctx, &REGROUP_6_40)
    };
    if let Value::Object(map) = &mut out.evidence {
        map.insert(
            "rewriting_of_6_37".into(),
            json!({
                "claim": REGROUP_6_40.what, "points": n, "max_relative_residual": worst,
                "exact": worst <= ctx.tolerance, "worst_point": at,
            }),
        );
    }
    if worst > ctx.tolerance {
        out.annotate(&format!(
            "\"can thus be rewritten\" is not exact: the printed σ_{{R,ω}} of (6.41) differs from the coefficient in (6.37) (relative residual up to {worst:.2e} over {n} points; see Sec 6.3.2 sigma-consistency); for γ ≥ 1 the printed form is only looser"
        ))
    } else {
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
    }

    #[test]
    fn regrouping_identities() {
        let c = ctx();
        for step in [&REGROUP_6_28, &REGROUP_6_37] {
            let (w, ..) = worst_residual(&c, step.fuzz_id, step.residual);
            assert!(w <= c.tolerance, "{}: {w}", step.fuzz_id);
        }
        // (6.37) → (6.40) with the printed σ is not an identity.
        let (w, ..) = worst_residual(&c, "(6.40)", REGROUP_6_40.residual);
        assert!(w > 1e-6, "{w}");
        // Negative control: (6.37) against the printed W2 in place of the re-derived one.
        let wrong = Regrouping {
            fuzz_id: "(6.37)",
            what: "wrong",
            residual: |s, z1, z2| {
                rel1(
                    bound_637_printed(s, z1, z2),
                    s.analysis().v2_dot_bound(z1, z2, s.c2, W2Variant::Printed),
                )
            },
        };
        let o = regrouped_inequality(&c, &wrong);
        assert_eq!(o.verdict, Verdict::Violated);
    }

    #[test]
    fn inequality_steps_use_the_fuzzer() {
        let c = AuditContext::thesis_default().with_budget(100);
        for f in [eq_6_28 as fn(&AuditContext) -> Outcome, eq_6_37, eq_6_40] {
            let o = f(&c);
            assert!(
                matches!(o.verdict, Verdict::HoldsOnSamples | Verdict::Violated),
                "{}",
                o.summary
            );
            assert!(
                o.evidence.get("inequality_over_D").is_some(),
                "{}",
                o.summary
            );
        }
    }
}
