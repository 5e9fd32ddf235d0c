//! The sampling harnesses: a sampled residual or a sampled pair (lhs, rhs) turned into an honest
//! verdict (an identity to tolerance at every point evaluated is `verified`; a sampled inequality is
//! at most `holds_on_samples`).

use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use crate::judge::{AuditContext, Outcome};

/// Checks an identity `residual == 0` at `ctx.budget` seeded samples.
///
/// `sample` returns the residual, already relative (|lhs − rhs| / max(1, |lhs|, |rhs|)), and the
/// point as JSON. All residuals ≤ `ctx.tolerance` → `verified` with the count and the worst
/// residual; otherwise `violated` with the worst point.
pub fn identity_on_samples(
    ctx: &AuditContext,
    salt: &str,
    sampler: &str,
    mut sample: impl FnMut(&mut ChaCha8Rng) -> (f64, Value),
) -> Outcome {
    let mut rng = ctx.rng(salt);
    let n = ctx.budget.max(1);
    let mut worst = (f64::NEG_INFINITY, Value::Null);
    for _ in 0..n {
        let (r, p) = sample(&mut rng);
        let r = if r.is_nan() { f64::INFINITY } else { r };
        if r > worst.0 {
            worst = (r, p);
        }
    }
    let evidence = json!({
        "samples": n, "sampler": sampler, "tolerance": ctx.tolerance,
        "max_relative_residual": worst.0, "seed": ctx.seed,
    });
    if worst.0 <= ctx.tolerance {
        Outcome::verified(
            format!(
                "holds to relative tolerance {:e} at all {n} points ({sampler}); worst residual {:.1e}",
                ctx.tolerance, worst.0
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "fails: relative residual {:.3e} > tolerance {:e} ({sampler})",
                worst.0, ctx.tolerance
            ),
            evidence,
            worst.1,
        )
    }
}

/// Checks an inequality `lhs <= rhs` at `ctx.budget` seeded samples.
///
/// A sample violates when lhs − rhs > tolerance · max(1, |lhs|, |rhs|) (rounding is not a
/// counterexample). No violation → `holds_on_samples` with N, the sampler and the smallest
/// slack; otherwise `violated` with the worst point (largest excess).
pub fn inequality_on_samples(
    ctx: &AuditContext,
    salt: &str,
    sampler: &str,
    mut sample: impl FnMut(&mut ChaCha8Rng) -> (f64, f64, Value),
) -> Outcome {
    let mut rng = ctx.rng(salt);
    let n = ctx.budget.max(1);
    let mut worst = (f64::NEG_INFINITY, Value::Null);
    let mut violations = 0usize;
    let mut min_slack = f64::INFINITY;
    for _ in 0..n {
        let (lhs, rhs, p) = sample(&mut rng);
        let scale = 1f64.max(lhs.abs()).max(rhs.abs());
        let excess = if lhs.is_nan() || rhs.is_nan() {
            f64::INFINITY
        } else {
            (lhs - rhs) / scale
        };
        min_slack = min_slack.min(-excess);
        if excess > ctx.tolerance {
            violations += 1;
        }
        if excess > worst.0 {
            worst = (excess, json!({ "point": p, "lhs": lhs, "rhs": rhs }));
        }
    }
    let evidence = json!({
        "samples": n, "sampler": sampler, "tolerance": ctx.tolerance, "violations": violations,
        "min_relative_slack": min_slack, "seed": ctx.seed,
    });
    if violations == 0 {
        Outcome::holds_on_samples(
            format!(
                "holds at all {n} samples ({sampler}); smallest relative slack {min_slack:.3e}"
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "fails at {violations} of {n} samples ({sampler}); worst relative excess {:.3e}",
                worst.0
            ),
            evidence,
            worst.1,
        )
    }
}

/// Relative residual of two matrices or vectors given as slices: ‖a − b‖ / max(1, ‖a‖, ‖b‖).
pub fn rel(a: &[f64], b: &[f64]) -> f64 {
    let d: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt();
    let na: f64 = a.iter().map(|x| x * x).sum::<f64>().sqrt();
    let nb: f64 = b.iter().map(|x| x * x).sum::<f64>().sqrt();
    d / 1f64.max(na).max(nb)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(10)
    }

    /// Sample k of the inequality harness: lhs = k, rhs = 4.5 — samples 5..9 violate (excess
    /// (k − 4.5)/k), 0..4 hold; the worst is k = 9.
    fn counting(k: &mut usize) -> (f64, f64, Value) {
        let x = *k as f64;
        *k += 1;
        (x, 4.5, json!(x))
    }

    #[test]
    fn an_inequality_counts_its_violations_and_keeps_the_worst() {
        let mut k = 0;
        let o = inequality_on_samples(&ctx(), "t", "counting", |_| counting(&mut k));
        assert_eq!(o.verdict, Verdict::Violated);
        assert_eq!(o.evidence["violations"], 5, "{}", o.evidence);
        assert_eq!(o.evidence["samples"], 10);
        assert!(
            o.summary.starts_with("fails at 5 of 10 samples"),
            "{}",
            o.summary
        );
        assert_eq!(o.counterexample.as_ref().unwrap()["point"], 9.0);
        // Control: the same samples against rhs = 20 all hold, slack min over k of (20 − k)/20.
        let o = inequality_on_samples(&ctx(), "t", "counting", |_| {
            let (l, _, p) = counting(&mut k);
            (l - 10.0, 20.0, p)
        });
        assert_eq!(o.verdict, Verdict::HoldsOnSamples);
        assert_eq!(o.evidence["violations"], 0);
        assert!((o.evidence["min_relative_slack"].as_f64().unwrap() - 11.0 / 20.0).abs() < 1e-15);
    }

    #[test]
    fn a_nan_side_or_residual_is_a_violation_and_rounding_is_not() {
        let o = inequality_on_samples(&ctx(), "t", "nan", |_| (f64::NAN, 1.0, json!(0)));
        assert_eq!(o.verdict, Verdict::Violated);
        let tol = ctx().tolerance;
        let o = inequality_on_samples(&ctx(), "t", "rounding", |_| {
            (1.0 + 0.5 * tol, 1.0, json!(0))
        });
        assert_eq!(o.verdict, Verdict::HoldsOnSamples, "{}", o.summary);
        let o = identity_on_samples(&ctx(), "t", "nan", |_| (f64::NAN, json!(0)));
        assert_eq!(o.verdict, Verdict::Violated);
        let o = identity_on_samples(&ctx(), "t", "rounding", |_| (0.5 * tol, json!(0)));
        assert_eq!(o.verdict, Verdict::Verified);
        let o = identity_on_samples(&ctx(), "t", "off", |_| (2.0 * tol, json!(1)));
        assert_eq!(
            (o.verdict, o.counterexample),
            (Verdict::Violated, Some(json!(1)))
        );
    }
}
