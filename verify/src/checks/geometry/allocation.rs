//! Sec. 2.4, all rotors together: the sums (2.9)–(2.13), the matrices F1, F2, F (2.14)–(2.18),
//! Remark 1 and the thrust direction (2.19).

use super::*;

// ---------------------------------------------------------------------------------------------
// (2.9)–(2.13): sums over the rotors of the audited platform
// ---------------------------------------------------------------------------------------------

/// Which sum of (2.9)–(2.12) to compare.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sum {
    /// (2.9): F1 u = Σ f_i.
    Force,
    /// (2.10): the drag part of F2 u = Σ τ_i^d.
    Drag,
    /// (2.11): Σ p_i × f_i = Σ c_f S(p_i) z_Pi u_i (the model's skew matrix).
    ThrustMoment,
    /// (2.12): F2 u = Σ (τ_i^d + τ_i^t).
    Moment,
}

pub(super) fn sum_salt(which: Sum) -> &'static str {
    match which {
        Sum::Force => "(2.9)",
        Sum::Drag => "(2.10)",
        Sum::ThrustMoment => "(2.11)",
        Sum::Moment => "(2.12)",
    }
}

/// (2.9)–(2.12) on the audited platform.
pub fn sum_check(ctx: &AuditContext, which: Sum) -> Outcome {
    sum_check_with(ctx, which, Allocation::new)
}

/// (2.9)–(2.12) with the model's allocation supplied.
pub fn sum_check_with(
    ctx: &AuditContext,
    which: Sum,
    alloc_of: impl Fn(&Platform) -> Allocation,
) -> Outcome {
    let p = &ctx.platform;
    let a = alloc_of(p);
    let sampler = format!(
        "the audited platform ({}), u ~ U(0, 1000)ⁿ with 10 % zeros",
        p.name
    );
    identity_on_samples(ctx, sum_salt(which), &sampler, |rng| {
        let u = random_input(rng, p.n());
        let (lhs, rhs) = match which {
            Sum::Force => (
                v3(&(&a.f1 * &u)),
                p.rotors
                    .iter()
                    .zip(u.iter())
                    .map(|(r, &ui)| thrust_2_6(r, ui))
                    .sum::<Vector3<f64>>(),
            ),
            Sum::Drag => {
                // The drag part of the model's F2 u: F2 u minus the thrust moments of (2.8).
                let thrust: Vector3<f64> = p
                    .rotors
                    .iter()
                    .zip(u.iter())
                    .map(|(r, &ui)| thrust_moment_2_8(r, ui))
                    .sum();
                (
                    v3(&(&a.f2 * &u)) - thrust,
                    p.rotors
                        .iter()
                        .zip(u.iter())
                        .map(|(r, &ui)| drag_2_7(r, ui))
                        .sum::<Vector3<f64>>(),
                )
            }
            Sum::ThrustMoment => (
                p.rotors
                    .iter()
                    .zip(u.iter())
                    .map(|(r, &ui)| {
                        model::so3::skew(&r.position()) * r.axis() * (r.thrust_coefficient * ui)
                    })
                    .sum::<Vector3<f64>>(),
                p.rotors
                    .iter()
                    .zip(u.iter())
                    .map(|(r, &ui)| thrust_moment_2_8(r, ui))
                    .sum(),
            ),
            Sum::Moment => (
                v3(&(&a.f2 * &u)),
                p.rotors
                    .iter()
                    .zip(u.iter())
                    .map(|(r, &ui)| drag_2_7(r, ui) + thrust_moment_2_8(r, ui))
                    .sum::<Vector3<f64>>(),
            ),
        };
        (
            rel(lhs.as_slice(), rhs.as_slice()),
            json!({ "u": u.as_slice() }),
        )
    })
}

/// (2.9): Total force f_c = Σ c_fi R_Pi e3 w_i² (from (2.6)).
pub fn eq_2_9(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    sum_check(ctx, Sum::Force).as_conformance()
}
/// (2.10): Total drag moment τ^d = −Σ k_i c_τi R_Pi e3 w_i² (from (2.7)).
pub fn eq_2_10(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    sum_check(ctx, Sum::Drag).as_conformance()
}
/// (2.11): Total thrust moment τ^t = Σ c_fi S(p_i) R_Pi e3 w_i² (from (2.8)).
pub fn eq_2_11(ctx: &AuditContext) -> Outcome {
    sum_check(ctx, Sum::ThrustMoment).promised("S(p_i) z_Pi = p_i × z_Pi summed over the rotors")
}
/// (2.12): the total moment two ways (the model's F2 u, and Σ of (2.7) + (2.8) per rotor).
pub fn eq_2_12(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    sum_check(ctx, Sum::Moment).as_conformance()
}

/// (2.13): f_c = F1 u, τ_c = F2 u (the model's wrench) equal the per-rotor sums of (2.6)–(2.8), on
/// random platforms and inputs.
pub fn eq_2_13(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_13_with(ctx, Allocation::new).as_conformance()
}

/// (2.13) with the model's allocation supplied.
pub fn eq_2_13_with(ctx: &AuditContext, alloc_of: impl Fn(&Platform) -> Allocation) -> Outcome {
    identity_on_samples(
        ctx,
        "(2.13)",
        "random explicit platforms n ~ U{1..12} (collinear/planar/generic), u ~ U(0, 1000)ⁿ with 10 % zeros",
        |rng| {
            let p = random_platform(rng, 1, MAX_ROTORS);
            let a = alloc_of(&p);
            let u = random_input(rng, p.n());
            let (f, t) = a.wrench(&u);
            let f_sum: Vector3<f64> = p
                .rotors
                .iter()
                .zip(u.iter())
                .map(|(r, &ui)| thrust_2_6(r, ui))
                .sum();
            let t_sum: Vector3<f64> = p
                .rotors
                .iter()
                .zip(u.iter())
                .map(|(r, &ui)| drag_2_7(r, ui) + thrust_moment_2_8(r, ui))
                .sum();
            (
                rel(f.as_slice(), f_sum.as_slice()).max(rel(t.as_slice(), t_sum.as_slice())),
                json!({ "rotors": platform_json(&p), "u": u.as_slice() }),
            )
        },
    )
}

// ---------------------------------------------------------------------------------------------
// (2.14)–(2.18): the matrices
// ---------------------------------------------------------------------------------------------

/// Which matrix definition to compare.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Matrices {
    /// (2.14): F1 is 3 × n with column i = c_fi z_Pi.
    F1Columns,
    /// (2.15): μ_1i = c_fi ᴮR_Pi e3 with R_Pi of (2.4) (layouts).
    Mu,
    /// (2.16): F2 is 3 × n with column i = c_fi p_i × z_Pi − k_i c⁺_τi z_Pi.
    F2Columns,
    /// (2.17): ν_2i = (c_fi S(p_i) − k_i c⁺_τi I) ᴮR_Pi e3 with R_Pi of (2.4) (layouts).
    Nu,
    /// (2.18): F = [F1; F2] is 6 × n.
    Stacked,
}

/// (2.14)–(2.18).
pub fn matrices(ctx: &AuditContext, which: Matrices) -> Outcome {
    matrices_with(ctx, which, Allocation::new)
}

/// (2.14)–(2.18) with the model's allocation supplied.
pub fn matrices_with(
    ctx: &AuditContext,
    which: Matrices,
    alloc_of: impl Fn(&Platform) -> Allocation,
) -> Outcome {
    let (salt, sampler) = match which {
        Matrices::F1Columns => ("(2.14)", "random explicit platforms n ~ U{1..12}"),
        Matrices::Mu => (
            "(2.15)",
            "random layouts (2.3)–(2.4), R_Pi from nalgebra axis–angle rotations",
        ),
        Matrices::F2Columns => ("(2.16)", "random explicit platforms n ~ U{1..12}"),
        Matrices::Nu => (
            "(2.17)",
            "random layouts (2.3)–(2.4), R_Pi from nalgebra axis–angle rotations, S(p) written out",
        ),
        Matrices::Stacked => (
            "(2.18)",
            "random explicit platforms n ~ U{1..12}, u ~ U(0, 1000)ⁿ",
        ),
    };
    identity_on_samples(ctx, salt, sampler, |rng| {
        let (p, layout) = match which {
            Matrices::Mu | Matrices::Nu => {
                let (l, p) = random_layout_platform(rng);
                (p, Some(l))
            }
            _ => (random_platform(rng, 1, MAX_ROTORS), None),
        };
        let a = alloc_of(&p);
        let n = p.n();
        let point = json!({ "rotors": platform_json(&p) });
        let shape_ok = match which {
            Matrices::Stacked => a.f().shape() == (6, n),
            _ => a.f1.shape() == (3, n) && a.f2.shape() == (3, n),
        };
        if !shape_ok {
            return (f64::INFINITY, point);
        }
        let mut worst = 0.0f64;
        for (j, r) in p.rotors.iter().enumerate() {
            let i = j + 1;
            let z = match &layout {
                Some(l) => {
                    let th = theta_printed(i, l.n, l.phi_deg.to_radians());
                    r_p_printed(
                        th,
                        alternate(i) * l.alpha_deg.to_radians(),
                        alternate(i) * l.beta_deg.to_radians(),
                    ) * Vector3::z()
                }
                None => r.axis(),
            };
            let (cf, ct, k, pos) = (
                r.thrust_coefficient,
                r.drag_coefficient,
                f64::from(r.direction),
                r.position(),
            );
            let expected = match which {
                Matrices::F1Columns | Matrices::Mu => z * cf,
                Matrices::F2Columns => pos.cross(&z) * cf - z * (k * ct),
                Matrices::Nu => {
                    let s =
                        Matrix3::new(0.0, -pos.z, pos.y, pos.z, 0.0, -pos.x, -pos.y, pos.x, 0.0);
                    (s * cf - Matrix3::identity() * (k * ct)) * z
                }
                Matrices::Stacked => Vector3::zeros(),
            };
            let got = match which {
                Matrices::F1Columns | Matrices::Mu => a.f1.column(j).into_owned(),
                Matrices::F2Columns | Matrices::Nu => a.f2.column(j).into_owned(),
                Matrices::Stacked => DVector::zeros(3),
            };
            if which != Matrices::Stacked {
                worst = worst.max(rel(got.as_slice(), expected.as_slice()));
            }
        }
        if which == Matrices::Stacked {
            let u = random_input(rng, n);
            let fu = a.f() * &u;
            let stacked: Vec<f64> = (&a.f1 * &u)
                .iter()
                .chain((&a.f2 * &u).iter())
                .copied()
                .collect();
            let f_sum: Vector3<f64> = p
                .rotors
                .iter()
                .zip(u.iter())
                .map(|(r, &ui)| thrust_2_6(r, ui))
                .sum();
            let t_sum: Vector3<f64> = p
                .rotors
                .iter()
                .zip(u.iter())
                .map(|(r, &ui)| drag_2_7(r, ui) + thrust_moment_2_8(r, ui))
                .sum();
            let wrench: Vec<f64> = f_sum.iter().chain(t_sum.iter()).copied().collect();
            worst = rel(fu.as_slice(), &stacked).max(rel(fu.as_slice(), &wrench));
        }
        (worst, point)
    })
}

/// (2.14): F1 = [μ_11 … μ_1n] ∈ R^(3×n).
pub fn eq_2_14(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    matrices(ctx, Matrices::F1Columns).as_conformance()
}
/// (2.15): μ_1i = c_fi R_Pi e3.
pub fn eq_2_15(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    matrices(ctx, Matrices::Mu).as_conformance()
}
/// (2.16): F2 = [ν_21 … ν_2n] ∈ R^(3×n).
pub fn eq_2_16(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    matrices(ctx, Matrices::F2Columns).as_conformance()
}
/// (2.17): ν_2i = (c_fi S(p_i) − k_i c_τi I) R_Pi e3.
pub fn eq_2_17(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    matrices(ctx, Matrices::Nu).as_conformance()
}
/// (2.18): F = [F1; F2] ∈ R^(6×n).
pub fn eq_2_18(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    matrices(ctx, Matrices::Stacked).as_conformance()
}

// ---------------------------------------------------------------------------------------------
// Remark 1 and (2.19): the thrust direction
// ---------------------------------------------------------------------------------------------

/// Remark 1: the thrust direction f̂_c = f_c/‖f_c‖ of a feasible ū is (2.19) F1 ū/‖F1 ū‖: the unit vector
/// of the per-rotor sum of (2.6) forces, on the audited platform at random feasible inputs.
pub fn remark_1(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    let p = &ctx.platform;
    let a = Allocation::new(p);
    let sampler = format!(
        "the audited platform ({}), ū ~ U(0, 1000)ⁿ with 10 % zeros (skipping F1 ū = 0)",
        p.name
    );
    identity_on_samples(ctx, "Remark 1", &sampler, |rng| {
        let u = random_input(rng, p.n());
        let f: Vector3<f64> = p
            .rotors
            .iter()
            .zip(u.iter())
            .map(|(r, &ui)| thrust_2_6(r, ui))
            .sum();
        if f.norm() == 0.0 {
            return (0.0, json!({ "skipped": "ū = 0" }));
        }
        let f_hat = f / f.norm();
        let f1u = v3(&(&a.f1 * &u));
        let eq_2_19 = f1u / f1u.norm();
        (
            rel(f_hat.as_slice(), eq_2_19.as_slice()).max((eq_2_19.norm() - 1.0).abs()),
            json!({ "u": u.as_slice() }),
        )
    })
    .as_conformance()
}

/// (2.19): f̂_c = F1 ū/‖F1 ū‖ — the model's hover direction d* (analysis and controller) is (2.19)
/// evaluated at its own hover input; at random feasible inputs the model's wrench gives (2.19).
pub fn eq_2_19(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_19_with(ctx, |f1, u| {
        let f = f1 * u;
        v3(&(&f / f.norm()))
    })
    .as_conformance()
}

/// (2.19) with the formula under test supplied (F1, ū) → f̂_c.
pub fn eq_2_19_with(
    ctx: &AuditContext,
    f_hat: impl Fn(&DMatrix<f64>, &DVector<f64>) -> Vector3<f64>,
) -> Outcome {
    let p = &ctx.platform;
    let analysis = Analysis::of(p);
    let a = &analysis.allocation;
    let mut hover = Vec::new();
    if let Some(s) = &analysis.hover.solution {
        hover.push(("analysis hover input δ b̂", s.hover_input.clone(), s.d_star));
    }
    if let Some(h) = model::HoverDirection::default_for(a) {
        hover.push((
            "controller b̂ (HoverDirection::default_for)",
            h.b_hat.clone(),
            h.d_star,
        ));
    }
    let mut worst_hover = 0.0f64;
    for (_, u, d) in &hover {
        worst_hover = worst_hover.max(rel(f_hat(&a.f1, u).as_slice(), d.as_slice()));
    }
    let sampled = identity_on_samples(
        ctx,
        "(2.19)",
        "the audited platform, ū ~ U(0, 1000)ⁿ with 10 % zeros, against the normalised wrench of the model",
        |rng| {
            let u = random_input(rng, p.n());
            let (f, _) = a.wrench(&u);
            if f.norm() == 0.0 {
                return (0.0, json!({ "skipped": "F1 ū = 0" }));
            }
            (
                rel(f_hat(&a.f1, &u).as_slice(), (f / f.norm()).as_slice()),
                json!({ "u": u.as_slice() }),
            )
        },
    );
    if worst_hover > ctx.tolerance {
        return Outcome::violated(
            format!("the model's d* differs from (2.19) at its hover input by {worst_hover:.3e}"),
            json!({ "hover_points": hover.len(), "max_relative_residual": worst_hover }),
            json!({ "points": hover.iter().map(|(w, u, d)| json!({ "which": w, "u": u.as_slice(), "d_star": vec_json(d) })).collect::<Vec<_>>() }),
        );
    }
    let mut out = sampled;
    if let Value::Object(m) = &mut out.evidence {
        m.insert(
            "hover_points_checked".into(),
            json!(
                hover
                    .iter()
                    .map(|(w, _, d)| json!({ "which": w, "d_star": vec_json(d) }))
                    .collect::<Vec<_>>()
            ),
        );
        m.insert(
            "max_relative_residual_at_hover_points".into(),
            json!(worst_hover),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(150)
    }

    /// Each check of this file flags an allocation with the drag sign flipped and F1 scaled, or a wrong
    /// normalisation (the verdicts of the real checks are pinned once, by tests/reviewed_verdicts.tsv
    /// and the audit snapshots).
    #[test]
    fn negative_controls() {
        let c = ctx();
        let v = Verdict::Violated;
        // (2.9)–(2.18): an allocation with the drag sign flipped / F1 scaled.
        let flipped = |p: &Platform| {
            let mut q = p.clone();
            for r in &mut q.rotors {
                r.direction = -r.direction;
            }
            let mut a = Allocation::new(&q);
            a.f1 = Allocation::new(p).f1 * 1.01;
            a
        };
        for which in [Sum::Force, Sum::Drag, Sum::Moment] {
            assert_eq!(sum_check_with(&c, which, flipped).verdict, v, "{which:?}");
        }
        assert_eq!(eq_2_13_with(&c, flipped).verdict, v);
        for which in [
            Matrices::F1Columns,
            Matrices::Mu,
            Matrices::F2Columns,
            Matrices::Nu,
        ] {
            assert_eq!(matrices_with(&c, which, flipped).verdict, v, "{which:?}");
        }
        // (2.19): normalising with the wrong norm.
        assert_eq!(eq_2_19_with(&c, |f1, u| v3(&(f1 * u)) / 2.0).verdict, v);
    }
}
