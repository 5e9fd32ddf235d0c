//! Sec. 8.2: the block criterion and the automatic tuning of c1, c2.

use super::*;

// ---- Sec. 8.2 ----------------------------------------------------------------------------------

/// Sec. 8.2 (i): M ≻ 0 is sufficient (−zᵀMz is the (6.43) bound) and less conservative than
/// (6.11): (6.11) ∧ W1, W2 ≻ 0 ⇒ M ≻ 0 on random matrices, with strict examples; then M at the
/// audited gains with tuned (c1, c2). `implication` is the claimed implication (the control flips it).
pub(crate) fn check_block(ctx: &AuditContext, implication: fn(bool, bool) -> bool) -> Outcome {
    let mut rng = ctx.rng("Sec 8.2 block-criterion");
    let n = ctx.budget.max(1);
    let (mut premise, mut strict) = (0usize, 0usize);
    let mut counter = None;
    let sym_pd = |rng: &mut ChaCha8Rng| {
        let t: f64 = rng.random_range(0.0..std::f64::consts::PI);
        let q = Matrix2::new(t.cos(), -t.sin(), t.sin(), t.cos());
        let l = Matrix2::new(
            10f64.powf(rng.random_range(-2.0..2.0)),
            0.0,
            0.0,
            10f64.powf(rng.random_range(-2.0..2.0)),
        );
        q * l * q.transpose()
    };
    for _ in 0..n {
        let w1 = sym_pd(&mut rng);
        let w2 = sym_pd(&mut rng);
        let wt = Matrix2::from_fn(|_, _| crate::checks::sample::normal(&mut rng))
            * 10f64.powf(rng.random_range(-2.0..1.0));
        let (l1, l2, nn) = (lambda_min2(&w1), lambda_min2(&w2), operator_norm2(&wt));
        let final_holds = l1 > 0.0 && l2 > 0.0 && nn * nn < 4.0 * l1 * l2;
        let m = block(&w1, &wt, &w2);
        let block_holds = lambda_min4(&m) > 0.0;
        premise += final_holds as usize;
        strict += (block_holds && !final_holds) as usize;
        if !implication(final_holds, block_holds) && counter.is_none() {
            counter = Some(
                json!({ "W1": m2_json(&w1), "W2": m2_json(&w2), "W_tilde": m2_json(&wt), "final_6_11": final_holds, "block": block_holds }),
            );
        }
    }
    // Sufficiency: −[z1; z2]ᵀ M [z1; z2] equals the (6.43) right-hand side (bounds code).
    let base = audited_analysis(ctx).ok();
    let mut worst = 0.0f64;
    for _ in 0..n {
        let s = draw(base.as_ref(), &mut rng);
        let an = s.analysis();
        let (z1, z2) = (
            nalgebra::Vector2::new(rng.random_range(0.0..2.0), rng.random_range(0.0..2.0)),
            nalgebra::Vector2::new(rng.random_range(0.0..2.0), rng.random_range(0.0..2.0)),
        );
        let z = nalgebra::Vector4::new(z1[0], z1[1], z2[0], z2[1]);
        let m = an.block_matrix_weighted(s.c1, s.c2, W2Variant::Printed, 1.0);
        let lhs = -(z.transpose() * m * z)[0];
        let rhs = an.v_dot_bound(z1, z2, s.c1, s.c2, W2Variant::Printed);
        worst = worst.max(crate::checks::rel(&[lhs], &[rhs]));
    }
    let mut evidence = json!({
        "samples": n, "random_matrices": n, "sampler": "W1, W2 = Q diag(10^U[-2,2]) Qᵀ (Q a random planar rotation), W̃ ~ N(0,1)·10^U[-2,1]",
        "satisfying_6_11": premise, "block_only_strict": strict,
        "quadratic_form_identity": { "points": n, "max_relative_residual": worst, "tolerance": ctx.tolerance },
    });
    if let Some(an) = base {
        let per: Vec<Value> = [W2Variant::Printed, W2Variant::WORKING].iter().map(|&v| {
            let t = bounds::tuning::tune(&an, v, Criterion::Block, false, 9);
            let ob = an.obstruction(v, Criterion::Block, false);
            json!({ "variant": format!("{v:?}"), "tuned": t, "lambda_min_M": t.map(|t| lambda_min4(&an.block_matrix_weighted(t.c1, t.c2, v, 1.0))), "obstruction": ob })
        }).collect();
        evidence["audited_gains"] = json!(per);
    }
    if let Some(c) = counter {
        return Outcome::violated(
            "(6.11) ∧ W1, W2 ≻ 0 holds but M is not positive definite",
            evidence,
            c,
        );
    }
    if worst > ctx.tolerance {
        return Outcome::violated(
            format!("−zᵀMz differs from the (6.43) bound (relative residual {worst:.3e})"),
            evidence.clone(),
            evidence,
        );
    }
    let at_gains = base.map(|an| {
        let t = bounds::tuning::tune(&an, W2Variant::WORKING, Criterion::Block, false, 9);
        match t {
            Some(t) => format!(
                "for the audited gains the best λ_min(M) = {:.4e} at (c1, c2) = ({:.4}, {:.4}): {}",
                t.objective,
                t.c1,
                t.c2,
                if t.holds {
                    "M ≻ 0"
                } else {
                    "M is not positive definite either"
                }
            ),
            None => "no search box for the audited gains".into(),
        }
    });
    Outcome::holds_on_samples(
        format!(
            "−[z1;z2]ᵀM[z1;z2] equals the (6.43) bound at {n} points (tol {:e}); (6.11) ∧ W1, W2 ≻ 0 ⇒ M ≻ 0 at all {premise} of {n} random matrix triples meeting (6.11), and M ≻ 0 without (6.11) at {strict} (strictly less conservative); {}",
            ctx.tolerance,
            at_gains.unwrap_or_default()
        ),
        evidence,
    )
}

pub(super) fn block(w1: &Matrix2<f64>, wt: &Matrix2<f64>, w2: &Matrix2<f64>) -> Matrix4<f64> {
    let mut m = Matrix4::zeros();
    let half = wt * -0.5;
    m.fixed_view_mut::<2, 2>(0, 0).copy_from(w1);
    m.fixed_view_mut::<2, 2>(0, 2).copy_from(&half);
    m.fixed_view_mut::<2, 2>(2, 0).copy_from(&half.transpose());
    m.fixed_view_mut::<2, 2>(2, 2).copy_from(w2);
    m
}

/// Sec 8.2 block-criterion: M = [[W1, −W̃/2], [−W̃ᵀ/2, W2]] ≻ 0 is a single sufficient test for V̇ < 0, less conservative than W1, W2 ≻ 0 with (6.11).
pub fn sec_8_2_block_criterion(ctx: &AuditContext) -> Outcome {
    check_block(ctx, |final_holds, block_holds| !final_holds || block_holds)
}

/// Sec. 8.2 (ii): tune (c1, c2) for the (6.11) margin within (6.8)–(6.10); the returned pair is
/// legal and no point of a fine grid beats it. `tuner` is the tuner (the control passes a bad one).
pub(crate) fn check_tuning(
    ctx: &AuditContext,
    tuner: fn(&Analysis, W2Variant) -> Option<bounds::tuning::Tuning>,
) -> Outcome {
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    let v = W2Variant::WORKING;
    let Some(t) = tuner(&an, v) else {
        return Outcome::not_checked(
            "(6.8)–(6.10) leave no (c1, c2) box to tune over for these gains",
        );
    };
    let Some(bx) = bounds::tuning::search_box(&an, v, Criterion::Final) else {
        return Outcome::not_checked("no search box");
    };
    let legal = t.c1 > bx[0].0 && t.c1 < bx[0].1 && t.c2 > bx[1].0 && t.c2 < bx[1].1;
    let g = 40usize;
    let mut best_grid = (f64::NEG_INFINITY, 0.0, 0.0);
    for i in 1..g {
        for j in 1..g {
            let c1 = bx[0].0 + (bx[0].1 - bx[0].0) * i as f64 / g as f64;
            let c2 = bx[1].0 + (bx[1].1 - bx[1].0) * j as f64 / g as f64;
            let m = an.final_condition(c1, c2, v).margin;
            if m > best_grid.0 {
                best_grid = (m, c1, c2);
            }
        }
    }
    let beaten = best_grid.0 > t.objective + 1e-9 * t.objective.abs().max(1.0);
    let evidence = json!({
        "variant": "re-derived W2 (working)", "samples": (g - 1) * (g - 1), "tuned": t, "box": bx, "legal": legal,
        "grid": { "points": (g - 1) * (g - 1), "best": best_grid.0, "at": [best_grid.1, best_grid.2] },
        "block_criterion_tuned": bounds::tuning::tune(&an, v, Criterion::Block, false, 9),
    });
    if !legal || beaten {
        return Outcome::violated(
            format!(
                "the tuned (c1, c2) = ({:.5}, {:.5}) is {}",
                t.c1,
                t.c2,
                if !legal {
                    "outside (6.8)–(6.10)"
                } else {
                    "beaten by a grid point"
                }
            ),
            evidence,
            json!({ "tuned": t, "grid_best": [best_grid.1, best_grid.2, best_grid.0] }),
        );
    }
    Outcome::holds_on_samples(
        format!(
            "tuning (grid + Nelder–Mead) returns a legal (c1, c2) = ({:.5}, {:.5}) with (6.11) margin {:.4e}, unbeaten by a {}-point grid; (6.11) {} at the optimum",
            t.c1,
            t.c2,
            t.objective,
            (g - 1) * (g - 1),
            if t.holds { "holds" } else { "still fails" }
        ),
        evidence,
    )
}

/// Sec 8.2 tuning: c1, c2 can be tuned automatically: maximise the (6.11) margin subject to (6.8)–(6.10); the result is legal and as close as possible to (6.11).
pub fn sec_8_2_tuning(ctx: &AuditContext) -> Outcome {
    check_tuning(ctx, |an, v| {
        bounds::tuning::tune(an, v, Criterion::Final, false, 9)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
    }

    #[test]
    fn block_criterion_and_tuning() {
        let c = ctx();
        // Control: the converse (M ≻ 0 ⇒ (6.11)) is false and must be flagged.
        let o = check_block(&c, |final_holds, block_holds| !block_holds || final_holds);
        assert_eq!(o.verdict, Verdict::Violated);
        // Control: a "tuner" that returns a corner of the box is beaten by the grid or illegal.
        let o = check_tuning(&c, |an, v| {
            let bx = bounds::tuning::search_box(an, v, Criterion::Final)?;
            let (c1, c2) = (bx[0].1 * 0.99, bx[1].1 - 0.01 * (bx[1].1 - bx[1].0));
            Some(bounds::tuning::Tuning {
                criterion: Criterion::Final,
                c1,
                c2,
                kappa: 1.0,
                objective: an.final_condition(c1, c2, v).margin,
                holds: false,
            })
        });
        assert_eq!(o.verdict, Verdict::Violated);
    }

    /// A "tuner" that returns a point outside the search box: pick 0/1 moves c2 above/below it, 2/3
    /// moves c1 above/below it (the other multiplier at the box's middle), claiming an unbeatable
    /// objective.
    fn outside_the_box(an: &Analysis, v: W2Variant, pick: usize) -> Option<bounds::tuning::Tuning> {
        let bx = bounds::tuning::search_box(an, v, Criterion::Final)?;
        let mid = |k: usize| 0.5 * (bx[k].0 + bx[k].1);
        let out = |k: usize, above: bool| {
            let w = 0.1 * (bx[k].1 - bx[k].0);
            if above { bx[k].1 + w } else { bx[k].0 - w }
        };
        let (c1, c2) = match pick {
            0 => (mid(0), out(1, true)),
            1 => (mid(0), out(1, false)),
            2 => (out(0, true), mid(1)),
            _ => (out(0, false), mid(1)),
        };
        Some(bounds::tuning::Tuning {
            criterion: Criterion::Final,
            c1,
            c2,
            kappa: 1.0,
            objective: f64::INFINITY,
            holds: true,
        })
    }

    /// Sec 8.2 tuning: the result must lie inside (6.8)–(6.10) in *both* multipliers — a tuner
    /// whose c1 or c2 leaves the box is flagged "outside" even when its claimed objective is
    /// unbeatable (so the grid comparison cannot be what flags it).
    #[test]
    fn a_tuned_point_outside_the_box_in_either_multiplier_is_flagged() {
        let c = ctx();
        let outcomes = [
            check_tuning(&c, |an, v| outside_the_box(an, v, 0)),
            check_tuning(&c, |an, v| outside_the_box(an, v, 1)),
            check_tuning(&c, |an, v| outside_the_box(an, v, 2)),
            check_tuning(&c, |an, v| outside_the_box(an, v, 3)),
        ];
        for (i, o) in outcomes.iter().enumerate() {
            assert_eq!(o.verdict, Verdict::Violated, "pick {i}: {}", o.summary);
            assert!(
                o.summary.contains("outside (6.8)–(6.10)"),
                "pick {i}: {}",
                o.summary
            );
        }
    }
}
