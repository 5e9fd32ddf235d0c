//! Ch. 4: moments, forces and static hoverability — Def 4.2–4.4, (4.2)–(4.9), Prop 4.1–4.4 — each
//! decided by the model and again by the independent LPs of [`super::lp`].

use super::*;

// ---------------------------------------------------------------------------------------------
// Ch. 4: moments, forces, hoverability
// ---------------------------------------------------------------------------------------------

/// The number of random platforms an LP-heavy check visits (each costs tens of LPs).
pub(super) fn lp_platforms(ctx: &AuditContext) -> usize {
    (ctx.budget / 25).clamp(4, 200)
}

/// Random platforms for the hover checks: n ~ U{4..8}, with some 1–3 rotor ones and some with a
/// rotor failed, so that every hover condition is seen both holding and failing.
pub(super) fn hover_platform(rng: &mut ChaCha8Rng) -> Platform {
    match rng.random_range(0..6) {
        0 => random_platform(rng, 1, 3),
        1 => {
            let n = rng.random_range(4..=8);
            random_platform_with(rng, n, Orientation::Collinear)
        }
        _ => random_platform(rng, 4, 8),
    }
}

/// Def 4.2: (4.2) as decided by the model agrees with the independent LPs; `model_any_moment` is the
/// model-side decision under test.
pub fn def_4_2(ctx: &AuditContext) -> Outcome {
    def_4_2_with(ctx, |p| Analysis::of(p).hover.any_moment.holds)
}

/// Def 4.2 with the model's decision supplied.
pub fn def_4_2_with(ctx: &AuditContext, model_any_moment: impl Fn(&Platform) -> bool) -> Outcome {
    let independent = |a: &Allocation| rank(&a.f2, 1e-9) == 3 && any_moment(&a.f2).is_ok();
    let mismatch = "the model's (4.2) decision differs from an independent LP evaluation";
    let n = match model_vs_independent(ctx, "Def 4.2", mismatch, independent, model_any_moment) {
        Ok(n) => n,
        Err(o) => return o,
    };
    Outcome::verified(
        format!(
            "the model's decision of Def 4.2 agrees with an independent evaluation (six certified moment LPs ±e_j, conic combination) on all {} platforms ({} realise every moment, {} do not)",
            n.platforms, n.holding, n.failing
        ),
        json!({ "platforms": n.platforms, "sampler": "the audited platform + random platforms (n ~ U{1..8}; collinear, planar tilted, generic)", "holding": n.holding, "failing": n.failing }),
    )
}

/// How often a decision held on the platforms where the model and the independent code agreed.
pub(super) struct Agreement {
    platforms: usize,
    holding: usize,
    failing: usize,
}

/// The model's decision against an independent one (our LPs, re-verified as certificates) on the
/// audited platform and `lp_platforms` random ones from the check's own stream `salt`. The first
/// platform where they differ is the counterexample (`violated`, summary `mismatch`).
pub(super) fn model_vs_independent(
    ctx: &AuditContext,
    salt: &str,
    mismatch: &str,
    independent: impl Fn(&Allocation) -> bool,
    model: impl Fn(&Platform) -> bool,
) -> Result<Agreement, Outcome> {
    let mut rng = ctx.rng(salt);
    let n = lp_platforms(ctx);
    let mut platforms = vec![ctx.platform.clone()];
    platforms.extend((0..n).map(|_| hover_platform(&mut rng)));
    let mut holding = 0;
    for p in &platforms {
        let independent = independent(&Allocation::new(p));
        let model = model(p);
        holding += usize::from(independent);
        if independent != model {
            return Err(Outcome::violated(
                mismatch,
                json!({ "platforms": platforms.len() }),
                json!({ "rotors": platform_json(p), "independent": independent, "model": model }),
            ));
        }
    }
    Ok(Agreement {
        platforms: platforms.len(),
        holding,
        failing: platforms.len() - holding,
    })
}

/// (4.2): on the audited platform, every τ_c ∈ ℝ³ is F2 u with u ≥ 0, shown constructively (six certified
/// LP solutions for ±e_j, their conic combination for N random τ).
pub fn eq_4_2(ctx: &AuditContext) -> Outcome {
    eq_4_2_on(ctx, &ctx.platform)
}

/// (4.2) on a given platform.
pub fn eq_4_2_on(ctx: &AuditContext, p: &Platform) -> Outcome {
    let a = Allocation::new(p);
    if rank(&a.f2, 1e-9) < 3 {
        let svd = a.f2.clone().svd(true, false);
        let u = svd.u.expect("U");
        let i = (0..3)
            .min_by(|&x, &y| svd.singular_values[x].total_cmp(&svd.singular_values[y]))
            .unwrap_or(2);
        let tau = Vector3::new(u[(0, i)], u[(1, i)], u[(2, i)]);
        return Outcome::violated(
            format!("rank F2 < 3 on {}: τ ⊥ Im F2 is not realisable", p.name),
            json!({ "rank_F2": rank(&a.f2, 1e-9) }),
            json!({ "tau": vec_json(&tau), "rotors": platform_json(p) }),
        );
    }
    match any_moment(&a.f2) {
        Err(tau) => Outcome::violated(
            format!(
                "no u ≥ 0 gives F2 u = {:?} on {} (LP infeasible)",
                tau.as_slice(),
                p.name
            ),
            json!({ "platform": p.name }),
            json!({ "tau": vec_json(&tau), "rotors": platform_json(p) }),
        ),
        Ok(sols) => identity_on_samples(
            ctx,
            "(4.2)",
            "τ ~ N(0, I3) and unit τ; u = conic combination of six certified LP solutions",
            |rng| {
                let tau = crate::checks::sample::vector(rng, 1.0);
                let u = conic_combination(&sols, &tau);
                let res = (&a.f2 * &u - DVector::from_column_slice(tau.as_slice())).norm()
                    / (tau.norm() + a.f2.norm() * u.norm() * 1e-9);
                let neg = if u.min() < 0.0 { 1.0 } else { 0.0 };
                ((res * 1e-7).max(neg), json!({ "tau": vec_json(&tau) }))
            },
        )
        .annotate(&format!(
            "on {}; residual scaled so that ‖F2 u − τ‖ ≤ 1e-7(‖τ‖ + 1e-9‖F2‖‖u‖) passes",
            p.name
        )),
    }
}

/// (4.3): on the audited platform (a verified u > 0 in ker F2), and [11]'s equivalence (4.2) ⇔ (3.1) ∧ (4.3)
/// on random platforms (both sides by independent LPs).
pub fn eq_4_3(ctx: &AuditContext) -> Outcome {
    eq_4_3_on(ctx, &ctx.platform)
}

/// (4.3) on a given platform.
pub fn eq_4_3_on(ctx: &AuditContext, p: &Platform) -> Outcome {
    let mut rng = ctx.rng("(4.3)");
    let n = lp_platforms(ctx);
    let (mut both, mut neither) = (0usize, 0usize);
    for _ in 0..n {
        let q = hover_platform(&mut rng);
        let a = Allocation::new(&q);
        let lhs = rank(&a.f2, 1e-9) == 3 && any_moment(&a.f2).is_ok();
        let rhs = rank(&a.f2, 1e-9) == 3 && positive_kernel_holds(&a.f2);
        if lhs != rhs {
            return Outcome::violated(
                "[11]'s equivalence (4.2) ⇔ (3.1) ∧ (4.3) fails on a sampled platform",
                json!({}),
                json!({ "rotors": platform_json(&q), "eq_4_2": lhs, "eq_3_1_and_4_3": rhs }),
            );
        }
        if lhs { both += 1 } else { neither += 1 }
    }
    let a = Allocation::new(p);
    let eq = json!({ "platforms": n, "both_hold": both, "both_fail": neither, "sampler": "random platforms n ~ U{1..8}" });
    match positive_kernel(&a.f2) {
        Some((t, u))
            if t > CERT_TOL
                && u.min() > 0.0
                && (&a.f2 * &u).norm() <= 1e-9 * a.f2.norm() * u.norm() =>
        {
            Outcome::verified(
                format!(
                    "{} has u > 0 in ker F2 (max-min LP t* = {t:.4}, min u_i/Σu = {:.4}); [11]'s equivalence with (4.2) held on all {n} sampled platforms ({both} both true, {neither} both false)",
                    p.name,
                    u.min() / u.sum()
                ),
                json!({ "u": u.as_slice(), "t_star": t, "equivalence_with_4_2": eq }),
            )
        }
        other => Outcome::violated(
            format!(
                "{} has no strictly positive u in ker F2 (t* = {:?})",
                p.name,
                other.as_ref().map(|x| x.0)
            ),
            json!({ "equivalence_with_4_2": eq }),
            json!({ "rotors": platform_json(p), "t_star": other.map(|x| x.0) }),
        ),
    }
}

/// Def 4.3: the model's decision of (4.4) (via (4.5), Prop 4.1) agrees with an independent LP.
pub fn def_4_3(ctx: &AuditContext) -> Outcome {
    let n = match model_vs_independent(
        ctx,
        "Def 4.3",
        "the model's (4.4)/(4.5) decision differs from an independent LP",
        |a| kernel_thrust_certificate(&a.f1, &a.f2).is_some(),
        |p| Analysis::of(p).hover.nonnegative_kernel_thrust.holds,
    ) {
        Ok(n) => n,
        Err(o) => return o,
    };
    Outcome::verified(
        format!(
            "the model's decision of Def 4.3 agrees with independent certified LPs on all {} platforms ({} hold, {} fail)",
            n.platforms, n.holding, n.failing
        ),
        json!({ "platforms": n.platforms, "holding": n.holding, "failing": n.failing }),
    )
}

/// (4.4): on the audited platform, for N random f_c ∈ 10^U(−3, 3) a u ≥ 0 with F2 u = 0, ‖F1 u‖ = f_c.
pub fn eq_4_4(ctx: &AuditContext) -> Outcome {
    eq_4_4_on(ctx, &ctx.platform)
}

/// (4.4) on a given platform.
pub fn eq_4_4_on(ctx: &AuditContext, p: &Platform) -> Outcome {
    let a = Allocation::new(p);
    let Some(u0) = kernel_thrust_certificate(&a.f1, &a.f2) else {
        return Outcome::violated(
            format!(
                "{}: no u ≥ 0 in ker F2 with F1 u ≠ 0, so no force intensity is realisable while hovering",
                p.name
            ),
            json!({}),
            json!({ "rotors": platform_json(p) }),
        );
    };
    eq_4_4_by_scaling(ctx, &a, &u0)
}

/// (4.4) at random force intensities f_c, each realised by scaling the one ū: ‖F1 u‖ = f_c, F2 u = 0
/// and u ≥ 0 (the negative control passes a ū outside ker F2).
fn eq_4_4_by_scaling(ctx: &AuditContext, a: &Allocation, u0: &DVector<f64>) -> Outcome {
    let f0 = (&a.f1 * u0).norm();
    identity_on_samples(
        ctx,
        "(4.4)",
        "f_c ~ 10^U(−3, 3) N; u = f_c/‖F1 ū‖ ū for a certified ū of (4.5)",
        |rng| {
            let fc = 10f64.powf(6.0 * rng.random::<f64>() - 3.0);
            let u = u0 * (fc / f0);
            let res = ((&a.f1 * &u).norm() - fc).abs() / fc
                + (&a.f2 * &u).norm() / (a.f2.norm() * u.norm()) * 1e-3
                + if u.min() < 0.0 { 1.0 } else { 0.0 };
            (res, json!({ "f_c": fc }))
        },
    )
}

/// Prop 4.1: (4.4) ⇔ (4.5), on random platforms: where (4.5) has a certified ū, (4.4) holds at random f_c
/// by scaling; where the (4.5) LP optimum is 0, no u ≥ 0 in ker F2 produces any force, so (4.4) fails.
pub fn prop_4_1(ctx: &AuditContext) -> Outcome {
    let mut rng = ctx.rng("Prop 4.1");
    let n = lp_platforms(ctx);
    let (mut yes, mut no) = (0usize, 0usize);
    for _ in 0..n {
        let p = hover_platform(&mut rng);
        let a = Allocation::new(&p);
        match kernel_thrust_certificate(&a.f1, &a.f2) {
            Some(u0) => {
                yes += 1;
                let f0 = (&a.f1 * &u0).norm();
                for _ in 0..10 {
                    let fc = 10f64.powf(6.0 * rng.random::<f64>() - 3.0);
                    let u = &u0 * (fc / f0);
                    if ((&a.f1 * &u).norm() - fc).abs() > 1e-9 * fc || u.min() < 0.0 {
                        return Outcome::violated(
                            "(4.5) holds but scaling fails to give (4.4)",
                            json!({}),
                            json!({ "rotors": platform_json(&p), "f_c": fc }),
                        );
                    }
                }
            }
            None => {
                no += 1;
                // (4.5) fails: the LP says max |e_jᵀF1u| over the kernel simplex is ≤ 1e-7 σ_max(F1), so
                // any u ≥ 0 in ker F2 has ‖F1 u‖ ≤ √3·1e-7 σ_max(F1) Σu: no positive intensity f_c exactly.
                let best = kernel_thrust(&a.f1, &a.f2).map(|x| x.0);
                if best.is_some_and(|b| b > 1e-6) {
                    return Outcome::violated(
                        "(4.5) LP positive but no certificate survived",
                        json!({}),
                        json!({ "rotors": platform_json(&p), "lp_value": best }),
                    );
                }
            }
        }
    }
    Outcome::verified(
        format!(
            "on all {n} sampled platforms (4.4) and (4.5) agree: {yes} satisfy both (10 intensities each, by scaling), {no} neither"
        ),
        json!({ "platforms": n, "both": yes, "neither": no, "sampler": "random platforms n ~ U{1..8}" }),
    )
}

/// (4.5): on the audited platform, a certified u ≥ 0 with F2 u = 0 and F1 u ≠ 0.
pub fn eq_4_5(ctx: &AuditContext) -> Outcome {
    eq_4_5_on(&ctx.platform)
}

/// (4.5) on a given platform.
pub fn eq_4_5_on(p: &Platform) -> Outcome {
    let a = Allocation::new(p);
    match kernel_thrust_certificate(&a.f1, &a.f2) {
        Some(u) => Outcome::verified(
            format!(
                "{}: u ≥ 0 with ‖F2 u‖/(‖F2‖‖u‖) = {:.1e} and ‖F1 u‖ = {:.4e} (u normalised Σu = 1)",
                p.name,
                (&a.f2 * &u).norm() / (a.f2.norm() * u.norm()),
                (&a.f1 * &u).norm() / u.sum()
            ),
            json!({ "u": u.as_slice(), "F1_u": (&a.f1 * &u).as_slice() }),
        ),
        None => Outcome::violated(
            format!("{}: no u ≥ 0 in ker F2 produces a force", p.name),
            json!({}),
            json!({ "rotors": platform_json(p), "lp_value": kernel_thrust(&a.f1, &a.f2).map(|x| x.0) }),
        ),
    }
}

/// (4.6): on the audited platform (a b̂ ∈ ker F2 with F1 b̂ ≠ 0) and, on random platforms with (3.1),
/// (4.6) ⇔ rank [F1; F2] ≥ 4.
pub fn eq_4_6(ctx: &AuditContext) -> Outcome {
    eq_4_6_on(ctx, &ctx.platform)
}

/// (4.6) on a given platform.
pub fn eq_4_6_on(ctx: &AuditContext, p: &Platform) -> Outcome {
    let equivalence = identity_on_samples(
        ctx,
        "(4.6)",
        "random platforms n ~ U{4..12} with rank F2 = 3, clean rank decisions",
        |rng| {
            let (q, a, _) = clean_platform(rng, 4, 12);
            let d = dims(&a);
            (
                if (d.dim_b >= 1) == (d.rank_f >= 4) {
                    0.0
                } else {
                    1.0
                },
                json!({ "rotors": platform_json(&q) }),
            )
        },
    );
    if equivalence.verdict != crate::judge::Verdict::Verified {
        return equivalence;
    }
    let a = Allocation::new(p);
    let projector = kernel_projector(&a.f2);
    let f1b = &a.f1 * &projector;
    let s1 = a.f1.singular_values().max();
    // The kernel direction with the largest thrust: the top right-singular vector of F1 (I − F2†F2).
    let svd = f1b.clone().svd(false, true);
    let vt = svd.v_t.expect("Vᵀ");
    let i = (0..svd.singular_values.len())
        .max_by(|&x, &y| svd.singular_values[x].total_cmp(&svd.singular_values[y]))
        .unwrap_or(0);
    let b = projector * vt.row(i).transpose();
    let ok = rank(&a.f2, 1e-9) == 3 && b.norm() > 0.5 && (&a.f1 * &b).norm() > 1e-9 * s1;
    let evidence = json!({ "b_hat": b.as_slice(), "F2_b": (&a.f2 * &b).as_slice(), "F1_b": (&a.f1 * &b).as_slice(), "equivalence_rank_F_ge_4": equivalence.evidence });
    if ok {
        Outcome::verified(
            format!(
                "{}: b̂ ∈ ker F2 with ‖F1 b̂‖ = {:.4e} (‖F2 b̂‖ = {:.1e}); (4.6) ⇔ rank F ≥ 4 on all sampled (3.1) platforms",
                p.name,
                (&a.f1 * &b).norm(),
                (&a.f2 * &b).norm()
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "{}: no kernel direction of F2 produces a force (or rank F2 < 3)",
                p.name
            ),
            evidence,
            json!({ "rotors": platform_json(p) }),
        )
    }
}

/// Def 4.4: the model's "statically hoverable per Def 4.4" equals (3.1) ∧ (4.2) ∧ (4.4) decided independently.
pub fn def_4_4(ctx: &AuditContext) -> Outcome {
    let n = match model_vs_independent(
        ctx,
        "Def 4.4",
        "the model's Def 4.4 decision differs from (3.1) ∧ (4.2) ∧ (4.4) decided independently",
        |a| {
            rank(&a.f2, 1e-9) == 3
                && any_moment(&a.f2).is_ok()
                && kernel_thrust_certificate(&a.f1, &a.f2).is_some()
        },
        |p| Analysis::of(p).hover.definition_4_4,
    ) {
        Ok(n) => n,
        Err(o) => return o,
    };
    Outcome::verified(
        format!(
            "the model's Def 4.4 decision equals (3.1) ∧ (4.2) ∧ (4.4) (independent LPs) on all {} platforms ({} hoverable, {} not)",
            n.platforms, n.holding, n.failing
        ),
        json!({ "platforms": n.platforms, "hoverable": n.holding, "not": n.failing }),
    )
}

/// The smallest distance of `u` to a rotor limit, as a fraction of that rotor's input range (finite limits).
pub(super) fn range_margin(p: &Platform, u: &DVector<f64>) -> f64 {
    p.rotors
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let (lo, hi) = r.input_limits();
            (u[i] - lo).min(hi - u[i]) / (hi - lo)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The hover input δ b̂ computed independently (dim ker F2 = 1 only: then it is unique up to sign):
/// returns (u, margin) with the margin measured as the model defines it.
pub(super) fn unique_hover_input(p: &Platform) -> Option<(DVector<f64>, f64)> {
    let a = Allocation::new(p);
    if rank(&a.f2, 1e-9) != 3 || p.n() != 4 {
        return None;
    }
    let projector = kernel_projector(&a.f2);
    let ones = DVector::from_element(4, 1.0);
    let mut b = &projector * ones;
    if b.norm() < 1e-9 {
        return None;
    }
    b /= b.norm();
    if p.rotors.iter().any(|r| !r.input_limits().1.is_finite()) {
        return None;
    }
    // The sign of b̂ that keeps the hover input farthest inside the limits (as the model chooses it).
    let candidate = |b: &DVector<f64>| {
        let delta = p.mass * p.gravity / (&a.f1 * b).norm();
        let u = b * delta;
        let margin = range_margin(p, &u);
        (u, margin)
    };
    let (plus, minus) = (candidate(&b), candidate(&-&b));
    Some(if plus.1 >= minus.1 { plus } else { minus })
}

/// (4.8): δ b̂ ∈ ℋ. The thesis never specifies ℋ beyond ℋ_i ⊂ 𝒰_i with "some operational margin":
/// `unstated`, with the largest margin fraction for which it holds (and `violated` if δ b̂ is outside
/// the actuator limits, where no ℋ ⊂ 𝒰 can contain it).
pub fn eq_4_8(ctx: &AuditContext) -> Outcome {
    eq_4_8_on(&ctx.platform)
}

/// (4.8) on a given platform.
pub fn eq_4_8_on(p: &Platform) -> Outcome {
    let an = Analysis::of(p);
    let Some(s) = &an.hover.solution else {
        return Outcome::violated(
            format!(
                "{}: no hover input δ b̂ exists ((4.6) or (3.1) fails)",
                p.name
            ),
            json!({}),
            json!({ "rotors": platform_json(p) }),
        );
    };
    let independent = unique_hover_input(p);
    if let Some((u, m)) = &independent
        && ((m - s.margin).abs() > 1e-6 || (u - &s.hover_input).norm() > 1e-6 * u.norm())
    {
        return Outcome::violated(
            "the model's hover input or margin differs from an independent computation",
            json!({ "model_margin": s.margin, "independent_margin": m }),
            json!({ "model_u": s.hover_input.as_slice(), "independent_u": u.as_slice() }),
        );
    }
    let limits: Vec<(f64, f64)> = p.rotors.iter().map(Rotor::input_limits).collect();
    let evidence = json!({
        "hover_input": s.hover_input.as_slice(), "delta": s.delta, "b_hat": s.b_hat.as_slice(),
        "input_limits": limits.iter().map(|(a, b)| json!([a, if b.is_finite() { json!(b) } else { json!("inf") }])).collect::<Vec<_>>(),
        "margin": s.margin, "limiting_rotor": s.limiting_rotor, "assumed_margin_fraction": s.margin_fraction,
        "independent_check": independent.as_ref().map(|x| x.1),
    });
    if s.margin < 0.0 {
        return Outcome::violated(
            format!(
                "{}: the hover input is outside the actuator limits (margin {:.3})",
                p.name, s.margin
            ),
            evidence.clone(),
            evidence,
        );
    }
    Outcome::unstated(
        format!(
            "ℋ is not specified (only ℋ_i ⊂ 𝒰_i with a margin); {}: δ = {:.2}, u_i = δ b̂_i within the limits with margin {:.3} of the range (rotor {}), so (4.8) holds for every margin fraction < {:.3}; assumed 10 %: {}",
            p.name,
            s.delta,
            s.margin,
            s.limiting_rotor,
            s.margin,
            if s.in_margin_set { "holds" } else { "fails" }
        ),
        evidence,
    )
}

/// Prop 4.2: the SHC (rank F2 = 3, b̂ ∈ ker F2, F1 b̂ ≠ 0, δ b̂ ∈ ℋ) implies Def 4.4, for ℋ with margin
/// fraction `margin` > 0. With ℋ = 𝒰 (margin 0) it does not: a hover input with a rotor at exactly zero
/// satisfies the SHC while (4.3), hence (4.2), fails (the star hexarotor after a rotor failure).
pub fn prop_4_2(ctx: &AuditContext) -> Outcome {
    prop_4_2_with(ctx, model::analysis::DEFAULT_MARGIN_FRACTION)
}

/// Prop 4.2 with the margin fraction of ℋ supplied.
pub fn prop_4_2_with(ctx: &AuditContext, margin: f64) -> Outcome {
    let options = HoverOptions {
        margin_fraction: margin,
    };
    let mut rng = ctx.rng("Prop 4.2");
    let n = lp_platforms(ctx);
    let mut platforms = vec![ctx.platform.clone()];
    // The star hexarotor of (2.3)–(2.4) with each rotor failed in turn: hover inputs on the boundary of 𝒰.
    let star = star_hexarotor(20.0, 0.0);
    platforms.extend((1..=6).filter_map(|i| star.without_rotors(&[i]).ok()));
    platforms.extend((0..n).map(|_| hover_platform(&mut rng)));
    let (mut shc, mut not_shc) = (0usize, 0usize);
    for p in &platforms {
        let an = Analysis::with_options(p, &options);
        let h = &an.hover;
        // The SHC, each condition as the proposition states it; 2.2 with a 1e-9 rounding allowance.
        let conditions = h.rank_f2_full
            && h.kernel_thrust
            && h.solution
                .as_ref()
                .is_some_and(|s| s.margin >= margin - 1e-9);
        if !conditions {
            not_shc += 1;
            continue;
        }
        shc += 1;
        let a = &an.allocation;
        let def_4_4 = rank(&a.f2, 1e-9) == 3
            && any_moment(&a.f2).is_ok()
            && kernel_thrust_certificate(&a.f1, &a.f2).is_some();
        if !def_4_4 {
            let s = h.solution.as_ref().expect("solution");
            return Outcome::violated(
                format!(
                    "{}: the SHC holds with ℋ of margin fraction {margin} (hover margin {:.2e}) but the platform is not statically hoverable by Def 4.4 ((4.3)/(4.2) fail)",
                    p.name, s.margin
                ),
                json!({ "margin_fraction": margin, "platforms_checked": platforms.len() }),
                json!({ "rotors": platform_json(p), "hover_input": s.hover_input.as_slice(), "positive_kernel_t_star": h.positive_kernel.value }),
            );
        }
    }
    Outcome::holds_on_samples(
        format!("SHC ⇒ Def 4.4 on all {shc} of {} platforms meeting the SHC (ℋ margin fraction {margin}; {not_shc} did not meet it)", platforms.len()),
        json!({ "samples": platforms.len(), "platforms": platforms.len(), "meeting_shc": shc, "not_meeting": not_shc, "margin_fraction": margin, "sampler": "the audited platform, the (2.3)–(2.4) star hexarotor with each rotor failed, random platforms n ~ U{1..8}" }),
    )
    .annotate("the implication needs ℋ_i to exclude u_i = 0 (any positive margin): with ℋ = 𝒰 the failed star hexarotor meets the SHC with a rotor at zero while (4.3) fails (negative control in the tests)")
}

/// Prop 4.3: a statically hoverable GTM has a decoupled direction: d⋆ = F1 ũ/‖F1 ũ‖ for ũ of Prop 4.2;
/// u = λ ũ/‖F1 ũ‖ gives F1 u = λ d⋆, F2 u = 0, u ≥ 0 for every λ > 0, and d⋆ ∈ 𝔉_B.
pub fn prop_4_3(ctx: &AuditContext) -> Outcome {
    let mut rng = ctx.rng("Prop 4.3");
    let n = lp_platforms(ctx);
    let mut platforms = vec![ctx.platform.clone(), star_hexarotor(20.0, 60.0)];
    platforms.extend((0..n).map(|_| hover_platform(&mut rng)));
    let (mut checked, mut worst) = (0usize, 0.0f64);
    for p in &platforms {
        let an = Analysis::of(p);
        if !an.hover.statically_hoverable {
            continue;
        }
        let s = an
            .hover
            .solution
            .as_ref()
            .expect("hoverable has a solution");
        let a = &an.allocation;
        let u_t = &s.hover_input;
        let d = v3(&(&a.f1 * u_t)) / (&a.f1 * u_t).norm();
        let qb = &an.structure.free_force_space.basis;
        let dd = DVector::from_column_slice(d.as_slice());
        let out_of_fb = (&dd - qb * (qb.transpose() * &dd)).norm();
        for _ in 0..10 {
            let lambda = 10f64.powf(4.0 * rng.random::<f64>() - 2.0);
            let u = u_t * (lambda / (&a.f1 * u_t).norm());
            let r = ((&a.f1 * &u) - &dd * lambda).norm() / lambda
                + (&a.f2 * &u).norm() / (a.f2.norm() * u.norm())
                + if u.min() < 0.0 { 1.0 } else { 0.0 };
            worst = worst.max(r);
        }
        worst = worst.max(out_of_fb).max((d - s.d_star).norm());
        checked += 1;
    }
    let evidence = json!({ "platforms": platforms.len(), "hoverable_checked": checked, "max_residual": worst, "tolerance": 1e-9 });
    if worst > 1e-9 {
        return Outcome::violated(
            format!("d⋆ is not a decoupled direction (residual {worst:.3e})"),
            evidence.clone(),
            evidence,
        );
    }
    Outcome::verified(
        format!(
            "on all {checked} statically hoverable platforms d⋆ = F1ũ/‖F1ũ‖ lies in 𝔉_B and λ d⋆ is produced with zero moment and u ≥ 0 for λ ∈ 10^U(−2,2) (worst residual {worst:.1e})"
        ),
        evidence,
    )
}

/// (4.9) at one hover input: None when d⋆ = F1 ũ/‖F1 ũ‖ (to 1e-12), else the (4.9) direction.
fn eq_4_9_mismatch(
    f1: &DMatrix<f64>,
    hover_input: &DVector<f64>,
    d_star: &Vector3<f64>,
) -> Option<Vector3<f64>> {
    let d = v3(&(f1 * hover_input)).normalize();
    ((d - d_star).norm() > 1e-12).then_some(d)
}

/// (4.9): d⋆ = F1 ũ/‖F1 ũ‖ — the model's d⋆ is (4.9) at its hover input. The sentence after (4.9) says
/// d⋆ is "independent of the specific hovering configuration": true when dim 𝔉_B = 1 (d⋆ unique up to
/// sign), not when dim 𝔉_B ≥ 2, where other admissible ũ give other d⋆ (evidence: the Y hexarotor).
pub fn eq_4_9(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    let an = Analysis::of(&ctx.platform);
    let mut evidence = serde_json::Map::new();
    if let Some(s) = &an.hover.solution {
        let a = &an.allocation;
        evidence.insert("audited_platform_d_star".into(), vec_json(&s.d_star));
        evidence.insert(
            "audited_platform_dim_F_B".into(),
            json!(an.structure.free_force_space.dim()),
        );
        if let Some(d) = eq_4_9_mismatch(&a.f1, &s.hover_input, &s.d_star) {
            return Outcome::violated(
                "the model's d⋆ is not F1ũ/‖F1ũ‖ at its hover input",
                Value::Object(evidence),
                json!({ "d_star": vec_json(&s.d_star), "eq_4_9": vec_json(&d) }),
            );
        }
    }
    // Non-uniqueness when dim 𝔉_B ≥ 2: perturb the Y hexarotor's hover input inside ker F2 ∩ ℋ.
    let y = star_hexarotor(20.0, 60.0);
    let an_y = Analysis::of(&y);
    let mut angle = 0.0f64;
    if let Some(s) = &an_y.hover.solution {
        let a = &an_y.allocation;
        let b2 = &an_y.structure.b2;
        let d0 = v3(&(&a.f1 * &s.hover_input)).normalize();
        for j in 0..b2.ncols() {
            let u = &s.hover_input + b2.column(j) * (0.05 * s.hover_input.norm());
            if u.min() > 0.0 {
                let d = v3(&(&a.f1 * &u)).normalize();
                angle = angle.max(d0.angle(&d));
            }
        }
        evidence.insert(
            "y_hexarotor_dim_F_B".into(),
            json!(an_y.structure.free_force_space.dim()),
        );
    }
    evidence.insert(
        "y_hexarotor_max_angle_between_admissible_d_star_rad".into(),
        json!(angle),
    );
    let mut out = Outcome::verified(
        format!(
            "the model's d⋆ is (4.9) at its hover input; but d⋆ is not 'independent of the hovering configuration' (text after (4.9)) when dim 𝔉_B ≥ 2: two hover inputs of the Y hexarotor give d⋆ {angle:.3} rad apart"
        ),
        Value::Object(evidence),
    );
    out = out.annotate(&format!(
        "the text after (4.9) calls d⋆ independent of the hovering configuration; with dim 𝔉_B ≥ 2 it is not: on the Y hexarotor two positive hover inputs in ker F2 give d⋆ {angle:.3} rad apart"
    ));
    out.as_conformance()
}

/// Prop 4.4: a GTM with |𝒞| < 4 controllable rotors is never statically hoverable — random 1–3 rotor
/// platforms, and every failure set of the audited platform leaving fewer than 4 rotors.
pub fn prop_4_4(ctx: &AuditContext) -> Outcome {
    prop_4_4_with(ctx, 4)
}

/// Prop 4.4 with the bound supplied ("never hoverable with fewer than `bound` rotors").
pub fn prop_4_4_with(ctx: &AuditContext, bound: usize) -> Outcome {
    let mut rng = ctx.rng("Prop 4.4");
    let n = ctx.budget.clamp(1, 500);
    let mut platforms: Vec<Platform> = (0..n)
        .map(|_| random_platform(&mut rng, 1, bound - 1))
        .collect();
    let base = &ctx.platform;
    let mut failure_sets = 0usize;
    if base.n() >= 2 {
        let k = base.n().saturating_sub(bound - 1).max(1);
        for size in k..base.n() {
            for f in model::analysis::failures::combinations(base.n(), size)
                .into_iter()
                .take(50)
            {
                if let Ok(q) = base.without_rotors(&f) {
                    platforms.push(q);
                    failure_sets += 1;
                }
            }
        }
    }
    platforms.push(Platform::thesis_quadrotor());
    for p in platforms.iter().filter(|p| p.n() < bound) {
        let h = Analysis::of(p).hover;
        let a = Allocation::new(p);
        // Independently: (3.1) ∧ (4.6) needs rank F2 = 3 and dim ker F2 = n − 3 ≥ 1.
        let possible = rank(&a.f2, 1e-9) == 3 && p.n() >= 4;
        if h.statically_hoverable || h.definition_4_4 || possible {
            return Outcome::violated(
                format!(
                    "a platform with {} < {bound} rotors is statically hoverable",
                    p.n()
                ),
                json!({}),
                json!({ "rotors": platform_json(p), "prop_4_2": h.statically_hoverable, "def_4_4": h.definition_4_4 }),
            );
        }
    }
    Outcome::verified(
        format!(
            "none of {n} random platforms with 1–3 rotors nor the {failure_sets} failure sets of {} leaving < 4 rotors is statically hoverable (Prop 4.2 or Def 4.4); with rank F2 = 3 and n ≤ 3, ker F2 = {{0}}",
            base.name
        ),
        json!({ "random_platforms": n, "failure_sets": failure_sets, "sampler": "random explicit platforms n ~ U{1..3}" }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(120)
    }

    /// Negative controls of (4.4) and (4.9): a ū moved out of ker F2 by 1e-3 of its size fails
    /// (4.4)'s F2 u = 0 even where every ‖F1 u‖ = f_c; a d⋆ turned by ~1e-9 rad is not (4.9)'s.
    #[test]
    fn eq_4_4_and_eq_4_9_flag_a_wrong_input_or_direction() {
        let c = ctx();
        let a = Allocation::new(&c.platform);
        let u0 = kernel_thrust_certificate(&a.f1, &a.f2).unwrap();
        assert_eq!(eq_4_4_by_scaling(&c, &a, &u0).verdict, Verdict::Verified);
        let mut off = u0.clone();
        off[0] += 1e-3 * u0.norm();
        assert_eq!(eq_4_4_by_scaling(&c, &a, &off).verdict, Verdict::Violated);
        let an = Analysis::of(&c.platform);
        let s = an.hover.solution.as_ref().unwrap();
        assert!(eq_4_9_mismatch(&a.f1, &s.hover_input, &s.d_star).is_none());
        let turned = (s.d_star + Vector3::new(1e-9, -2e-9, 1e-9)).normalize();
        assert!(eq_4_9_mismatch(&a.f1, &s.hover_input, &turned).is_some());
    }

    /// (4.8)'s evidence names the largest margin fraction of ℋ that holds δ b̂, and δ (the verdicts of
    /// Ch. 4 are pinned by the audit snapshot and reviewed_verdicts.tsv).
    #[test]
    fn eq_4_8_reports_margin_and_delta() {
        let c = ctx();
        let o = eq_4_8(&c);
        assert!(
            (o.evidence["margin"].as_f64().unwrap() - 0.339).abs() < 1e-3,
            "{}",
            o.summary
        );
        assert!((o.evidence["delta"].as_f64().unwrap() - 1982.07).abs() < 0.01);
    }

    #[test]
    fn chapter_4_negative_controls() {
        let c = ctx();
        let v = Verdict::Violated;
        let failed_star = star_hexarotor(20.0, 0.0).without_rotors(&[1]).unwrap();
        assert_eq!(eq_4_2_on(&c, &failed_star).verdict, v);
        assert_eq!(eq_4_3_on(&c, &failed_star).verdict, v);
        let three = Platform::thesis_quadrotor().without_rotors(&[4]).unwrap();
        assert_eq!(eq_4_4_on(&c, &three).verdict, v);
        assert_eq!(eq_4_5_on(&three).verdict, v);
        assert_eq!(sec_5_1_platform_class_on(&three).verdict, v);
        // FC tilted quadrotor: α = 90° (c(α) = 0) has F1 B2 = 0.
        let layout = Layout {
            n: 4,
            arm_length: 0.5,
            phi_deg: 0.0,
            alpha_deg: 90.0,
            beta_deg: 0.0,
            thrust_coefficient: 0.01,
            drag_coefficient: 0.002,
            directions: None,
            thrust_min: 0.0,
            thrust_max: f64::INFINITY,
        };
        let fc = Platform::from_layout("fc", 1.0, Matrix3::identity(), 9.81, &layout).unwrap();
        assert_eq!(eq_4_6_on(&c, &fc).verdict, v);
        // (4.8): 7 N per rotor puts the hover input (9.9 N per rotor) outside the limits.
        let mut weak = Platform::thesis_quadrotor();
        for r in &mut weak.rotors {
            r.thrust_max = 7.0;
        }
        assert_eq!(eq_4_8_on(&weak).verdict, v);
        // Prop 4.2 with ℋ = 𝒰 (margin 0): the failed star hexarotor is a counterexample.
        assert_eq!(prop_4_2_with(&c, 0.0).verdict, v);
        // Prop 4.4 with bound 5: the thesis quadrotor (4 rotors) is hoverable.
        assert_eq!(prop_4_4_with(&c, 5).verdict, v);
        // Def 4.2: a model decision that always says "yes".
        assert_eq!(def_4_2_with(&c, |_| true).verdict, v);
        // Sec 5.3.3: the hover input exactly at the upper limit leaves 𝒰 arbitrarily close to equilibrium.
        let mut tight = Platform::thesis_quadrotor();
        let u = Analysis::of(&tight).hover.solution.unwrap().hover_input[0];
        for r in &mut tight.rotors {
            r.thrust_max = u * r.thrust_coefficient;
        }
        assert_eq!(
            sec_5_3_3_feasible_near_equilibrium_on(&c, &tight, 0.01).verdict,
            v
        );
    }

    #[test]
    fn unique_hover_input_of_thesis_platform() {
        let (u, m) = unique_hover_input(&Platform::thesis_quadrotor()).unwrap();
        assert!((u[0] - 991.03).abs() < 0.1, "{u}");
        assert!((m - 0.339).abs() < 1e-3);
    }
}
