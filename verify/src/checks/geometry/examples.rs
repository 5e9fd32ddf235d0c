//! The example platforms: collinear multirotors (3.9)–(3.10), the tilted quadrotor's closed forms
//! (3.12)–(3.13), and Sec. 7.1's tilted quadrotor with (7.3).

use super::*;

// ---------------------------------------------------------------------------------------------
// (3.9)–(3.10): collinear multirotors
// ---------------------------------------------------------------------------------------------

/// (3.9): a collinear multirotor (all z_Pi = z_P; α_i = β_i = 0 in (2.4) gives z_P = e3) has
/// F1 = [c_f1 z_P … c_fn z_P], rank 1.
pub fn eq_3_9(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "(3.9)",
        "collinear platforms: half explicit with a random common z_P and per-rotor c_fi, half (2.3)–(2.4) layouts with α = β = 0",
        |rng| {
            let p = collinear_sample(rng);
            let a = Allocation::new(&p);
            let z = p.rotors[0].axis();
            let expected = DMatrix::from_fn(3, p.n(), |i, j| p.rotors[j].thrust_coefficient * z[i]);
            let rank_one = model::allocation::rank(&a.f1) == 1;
            (
                if rank_one {
                    rel(a.f1.as_slice(), expected.as_slice())
                } else {
                    1.0
                },
                json!({ "rotors": platform_json(&p) }),
            )
        },
    )
}

pub(super) fn collinear_sample(rng: &mut ChaCha8Rng) -> Platform {
    if rng.random::<bool>() {
        let n = rng.random_range(1..=MAX_ROTORS);
        random_platform_with(rng, n, Orientation::Collinear)
    } else {
        loop {
            let mut l = random_layout(rng);
            l.alpha_deg = 0.0;
            l.beta_deg = 0.0;
            if let Ok(p) = Platform::from_layout(
                "collinear layout",
                1.0,
                Matrix3::identity() * 0.05,
                9.81,
                &l,
            ) {
                return p;
            }
        }
    }
}

/// (3.10): F2 = [c_fi r_i × z_P] + [c_τi z_P] — the general (2.17) with a common z_P, provided the
/// printed c_τi is the signed coefficient −k_i c⁺_τi (the reading Sec. 3.1's balance condition
/// c_τi = −c_τj requires). With the unsigned c⁺_τi of (2.7) the printed drag column has the wrong
/// sign for every CCW (k_i = +1) rotor; both readings are evaluated.
pub fn eq_3_10(ctx: &AuditContext) -> Outcome {
    let mut rng = ctx.rng("(3.10)");
    let n = ctx.budget.max(1);
    let (mut worst_signed, mut unsigned_mismatch, mut ccw_rotors) = (0.0f64, 0usize, 0usize);
    let mut worst_point = Value::Null;
    for _ in 0..n {
        let p = collinear_sample(&mut rng);
        let a = Allocation::new(&p);
        let z = p.rotors[0].axis();
        let printed = |signed: bool| {
            DMatrix::from_fn(3, p.n(), |i, j| {
                let r = &p.rotors[j];
                let c_tau = if signed {
                    -f64::from(r.direction) * r.drag_coefficient
                } else {
                    r.drag_coefficient
                };
                (r.position().cross(&z) * r.thrust_coefficient + z * c_tau)[i]
            })
        };
        let res = rel(a.f2.as_slice(), printed(true).as_slice());
        if res > worst_signed {
            worst_signed = res;
            worst_point = json!({ "rotors": platform_json(&p) });
        }
        let ccw = p.rotors.iter().filter(|r| r.direction == 1).count();
        ccw_rotors += ccw;
        if ccw > 0 && rel(a.f2.as_slice(), printed(false).as_slice()) > 1e-6 {
            unsigned_mismatch += 1;
        }
    }
    let evidence = json!({
        "samples": n, "sampler": "collinear platforms as for (3.9)", "tolerance": ctx.tolerance,
        "max_relative_residual_signed_reading": worst_signed,
        "unsigned_reading_mismatches": unsigned_mismatch, "ccw_rotors_seen": ccw_rotors,
    });
    if worst_signed > ctx.tolerance {
        return Outcome::violated(
            format!("(3.10) with c_τi = −k_i c⁺_τi differs from (2.17) by {worst_signed:.3e}"),
            evidence,
            worst_point,
        );
    }
    Outcome::verified(
        format!("(3.10) equals the general (2.16)–(2.17) at all {n} collinear platforms (worst {worst_signed:.1e}) with c_τi read as the signed −k_i c⁺_τi; read as the unsigned c⁺_τi of (2.7) it fails on {unsigned_mismatch} of them (every platform with a CCW rotor)"),
        evidence,
    )
    .annotate("(3.10) writes c_τi without the + of (2.7); Sec. 3.1's balance condition c_τi = −c_τj only makes sense for the signed coefficient c_τi = −k_i c⁺_τi, under which (3.10) agrees with (2.17)")
}

// ---------------------------------------------------------------------------------------------
// (3.12)–(3.13): the tilted quadrotor against (2.4)
// ---------------------------------------------------------------------------------------------

/// The tilted quadrotor of Sec. 3.2 built with the general construction (2.3)–(2.4) (φ = 0, β = 0,
/// α_i = (−1)^(i−1) α, alternating k_i) by the model.
pub(super) fn tilted_quadrotor(alpha: f64, l: f64, cf: f64, ct: f64) -> Allocation {
    let layout = Layout {
        n: 4,
        arm_length: l,
        phi_deg: 0.0,
        alpha_deg: alpha.to_degrees(),
        beta_deg: 0.0,
        thrust_coefficient: cf,
        drag_coefficient: ct,
        directions: None,
        thrust_min: 0.0,
        thrust_max: f64::INFINITY,
    };
    Allocation::new(
        &Platform::from_layout(
            "tilted quadrotor",
            1.0,
            Matrix3::identity() * 0.05,
            9.81,
            &layout,
        )
        .expect("valid layout"),
    )
}

/// Which printed closed form.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClosedForm {
    /// (3.12), F1.
    F1,
    /// (3.13), F2.
    F2,
}

/// (3.12) or (3.13) against (2.4).
pub fn tilted_closed_form(ctx: &AuditContext, which: ClosedForm) -> Outcome {
    tilted_closed_form_with(ctx, which, |alpha, l, cf, ct| {
        let a = tilted_quadrotor(alpha, l, cf, ct);
        (a.f1, a.f2)
    })
}

/// (3.12)/(3.13) with the general construction supplied (α, l, c_f, c_τ) → (F1, F2).
///
/// Two readings: (A) α_1 = α_3 = α as the text says, i.e. the construction at +α equals the printed
/// matrix at +α; (B) the construction at +α equals the printed matrix at −α. The verdict is
/// `inconsistent` when only (B) holds (the closed form uses the opposite tilt sign to (2.4)).
pub fn tilted_closed_form_with(
    ctx: &AuditContext,
    which: ClosedForm,
    construct: impl Fn(f64, f64, f64, f64) -> (DMatrix<f64>, DMatrix<f64>),
) -> Outcome {
    let salt = match which {
        ClosedForm::F1 => "(3.12)",
        ClosedForm::F2 => "(3.13)",
    };
    let mut rng = ctx.rng(salt);
    let n = ctx.budget.max(1);
    let (mut worst_a, mut worst_b, mut min_a) = (0.0f64, 0.0f64, f64::INFINITY);
    let mut point_a = Value::Null;
    for _ in 0..n {
        // α ∈ (0, π/2) away from 0 (where both readings coincide), l, c_f, c_τ log-uniform.
        let alpha = (0.02 + 0.96 * rng.random::<f64>()) * FRAC_PI_2;
        let l = 0.1 + 0.9 * rng.random::<f64>();
        let cf = log_uniform(&mut rng, -3.0, -1.0);
        let ct = log_uniform(&mut rng, -4.0, -2.0);
        let (f1, f2) = construct(alpha, l, cf, ct);
        let (got, printed_plus, printed_minus) = match which {
            ClosedForm::F1 => (
                f1,
                crate::checks::tilted_quadrotor::f1_printed(cf, alpha),
                crate::checks::tilted_quadrotor::f1_printed(cf, -alpha),
            ),
            ClosedForm::F2 => {
                let r = l * cf / ct;
                (
                    f2,
                    crate::checks::tilted_quadrotor::f2_printed(ct, alpha, r),
                    crate::checks::tilted_quadrotor::f2_printed(ct, -alpha, r),
                )
            }
        };
        let scale = got.norm().max(f64::MIN_POSITIVE);
        let ra = (&got - &printed_plus).norm() / scale;
        let rb = (&got - &printed_minus).norm() / scale;
        if ra > worst_a {
            worst_a = ra;
            point_a = json!({ "alpha": alpha, "l": l, "c_f": cf, "c_tau": ct, "construction_2_4": dmat_json(&got), "printed_at_alpha": dmat_json(&printed_plus), "printed_at_minus_alpha": dmat_json(&printed_minus) });
        }
        min_a = min_a.min(ra);
        worst_b = worst_b.max(rb);
    }
    let tol = ctx.tolerance;
    let evidence = json!({
        "samples": n, "sampler": "α ~ U(0.02, 0.98)·π/2, l ~ U(0.1, 1), c_f ~ 10^U(−3,−1), c_τ ~ 10^U(−4,−2); (2.3)–(2.4) with α_i = (−1)^(i−1) α, β = 0, k_i = (−1)^(i−1)",
        "tolerance": tol,
        "reading_A_printed_at_plus_alpha": { "max_relative_residual": worst_a, "min_relative_residual": min_a },
        "reading_B_printed_at_minus_alpha": { "max_relative_residual": worst_b },
        "worst_point_reading_A": point_a,
    });
    match (worst_a <= tol, worst_b <= tol) {
        (true, _) => Outcome::verified(
            format!("{salt} equals the general construction (2.4) with α_1 = α at all {n} samples"),
            evidence,
        ),
        (false, true) => Outcome::inconsistent(
            format!(
                "{salt} as printed is the construction (2.4) at −α: with α_1 = α_3 = α as the text states the residual is ≥ {min_a:.2e} at every sample, at −α it is ≤ {worst_b:.1e}; Sec. 3.2 uses the opposite tilt sign to (2.4) (the model follows (2.4), which reproduces (7.3))"
            ),
            evidence,
        ),
        (false, false) => Outcome::violated(
            format!(
                "{salt} matches (2.4) at neither +α nor −α (worst {worst_a:.3e} / {worst_b:.3e})"
            ),
            evidence,
            point_a,
        ),
    }
}

/// (3.12): Tilted quadrotor: F1 = c_f [[0, s, 0, −s], [s, 0, −s, 0], [c, c, c, c]] with s = sin α, c = cos α (to agree with the general construction (2.4) for α_1 = α_3 = α, α_2 = α_4 = −α).
pub fn eq_3_12(ctx: &AuditContext) -> Outcome {
    tilted_closed_form(ctx, ClosedForm::F1)
}
/// (3.13): Tilted quadrotor: F2 = c_τ [[0, s + rc, 0, −s − rc], [−s − rc, 0, s + rc, 0], [−c + rs, c − rs, −c + rs, c − rs]] with r = l c_f/c_τ (against (2.17)).
pub fn eq_3_13(ctx: &AuditContext) -> Outcome {
    tilted_closed_form(ctx, ClosedForm::F2)
}

// ---------------------------------------------------------------------------------------------
// Sec 7.1: tilted quadrotors carry a spurious force; (7.3)
// ---------------------------------------------------------------------------------------------

/// Sec 7.1 quadrotor-spurious: a tilted quadrotor (n = 4, rank F = 4, rank F2 = 3) with rank F1 ≥ 2 is certainly
/// subject to the spurious force. Checked in the strong sense: F1 F2† ≠ 0 (what (7.2) gives) and the
/// spurious force map P⋆⊥ F1 F2† = (I − d⋆d⋆ᵀ) F1 F2† itself is nonzero (so some τ_r produces it).
pub fn sec_7_1_quadrotor_spurious(ctx: &AuditContext) -> Outcome {
    sec_7_1_quadrotor_spurious_with(ctx, 2)
}

/// The claim with the premise "rank F1 ≥ `min_rank_f1`" (the negative control drops it to 1).
pub fn sec_7_1_quadrotor_spurious_with(ctx: &AuditContext, min_rank_f1: usize) -> Outcome {
    let mut rng = ctx.rng("Sec 7.1 quadrotor-spurious");
    let n = ctx.budget.max(1);
    let mut platforms: Vec<Platform> = vec![Platform::thesis_quadrotor()];
    for k in 0..n {
        // A quarter collinear (rank F1 = 1, outside the premise), the rest planar-tilted or generic.
        let orientation = match k % 4 {
            0 => Orientation::Collinear,
            3 => Orientation::Generic,
            _ => Orientation::PlanarTilted,
        };
        platforms.push(random_platform_with(&mut rng, 4, orientation));
    }
    let (mut premise, mut skipped_degenerate, mut min_ratio, mut min_f1f2) =
        (0usize, 0usize, f64::INFINITY, f64::INFINITY);
    for p in &platforms {
        let an = Analysis::of(p);
        let s = &an.structure;
        if s.near_degenerate() {
            skipped_degenerate += 1;
            continue;
        }
        if !(s.f2.rank == 3 && s.f.rank == 4 && s.f1.rank >= min_rank_f1) {
            continue;
        }
        premise += 1;
        let a = &an.allocation;
        let f1f2 = &a.f1 * &a.f2_pinv;
        // rank F = 4, rank F2 = 3 ⇒ ker F2 = span{b}, 𝔉_B = span{F1 b}: d⋆ = F1 b/‖F1 b‖.
        let b = s.b2.column(0).into_owned();
        let d = v3(&(&a.f1 * &b)).normalize();
        let p_perp = DMatrix::from_fn(3, 3, |i, j| (if i == j { 1.0 } else { 0.0 }) - d[i] * d[j]);
        let spurious = &p_perp * &f1f2;
        let scale = s.f1.reference / s.f2.singular_values[2];
        let ratio = spurious.norm() / scale;
        min_f1f2 = min_f1f2.min(f1f2.norm() / scale);
        if ratio < 1e-9 {
            return Outcome::violated(
                format!(
                    "a quadrotor with rank F1 = {}, rank F2 = 3, rank F = 4 has no spurious force: ‖(I − d⋆d⋆ᵀ)F1F2†‖/γ = {ratio:.2e}",
                    s.f1.rank
                ),
                json!({ "premise_min_rank_F1": min_rank_f1, "platforms": platforms.len() }),
                json!({ "rotors": platform_json(p), "rank_F1": s.f1.rank, "F1": dmat_json(&a.f1), "F2": dmat_json(&a.f2), "d_star": vec_json(&d), "norm_F1_F2pinv": f1f2.norm() }),
            );
        }
        min_ratio = min_ratio.min(ratio);
    }
    let evidence = json!({
        "platforms": platforms.len(), "sampler": "the thesis quadrotor + random 4-rotor platforms (¼ collinear, ½ planar tilted, ¼ generic axes)",
        "meeting_premise": premise, "skipped_near_degenerate": skipped_degenerate,
        "min_relative_spurious_map_norm": min_ratio, "min_relative_norm_F1_F2pinv": min_f1f2,
        "argument": "ker F2 = span{b} and dim 𝔉_B = rank F − 3 = 1; 𝔉 = 𝔉_A + 𝔉_B has dim ≥ 2, so 𝔉_A = Im(F1 F2†) ⊄ span{d⋆}: PC, and (I − d⋆d⋆ᵀ)F1F2† ≠ 0",
    });
    if premise == 0 {
        return Outcome::not_checked("no sampled quadrotor met the premise");
    }
    Outcome::verified(
        format!(
            "at all {premise} sampled quadrotors with rank F1 ≥ 2, rank F2 = 3, rank F = 4 the spurious force map (I − d⋆d⋆ᵀ)F1F2† is nonzero (smallest ‖·‖/γ = {min_ratio:.3e}), as is F1F2† (the weaker (7.2) form)"
        ),
        evidence,
    )
}

/// (7.3): the model's F for the thesis platform (2.3)–(2.4), Table 7.1, k_i = (−1)^(i−1), rounded to
/// 4 decimals, equals the printed matrix entry by entry.
pub fn eq_7_3(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    eq_7_3_on(&Platform::thesis_quadrotor())
}

/// (7.3) against a given platform's F (the negative control flips k_1).
pub fn eq_7_3_on(platform: &Platform) -> Outcome {
    let printed = crate::checks::rank::printed_f_7_3();
    let f = Allocation::new(platform).f();
    if f.shape() != printed.shape() {
        return Outcome::violated(
            "F has the wrong shape",
            json!({ "shape": f.shape() }),
            json!({ "F": dmat_json(&f) }),
        );
    }
    let mut mismatches = Vec::new();
    let mut max_diff = 0.0f64;
    for r in 0..6 {
        for c in 0..4 {
            let rounded = (f[(r, c)] * 1e4).round() / 1e4;
            max_diff = max_diff.max((f[(r, c)] - printed[(r, c)]).abs());
            if (rounded - printed[(r, c)]).abs() > 1e-12 {
                mismatches.push(json!({ "row": r + 1, "column": c + 1, "model": f[(r, c)], "printed": printed[(r, c)] }));
            }
        }
    }
    let evidence = json!({ "model_F": dmat_json(&f), "printed_F": dmat_json(&printed), "max_abs_difference": max_diff, "entries": 24, "directions_k": platform.rotors.iter().map(|r| r.direction).collect::<Vec<_>>() });
    if mismatches.is_empty() {
        Outcome::verified(
            format!(
                "all 24 entries of the model's F (2.3)–(2.18), Table 7.1, k = (1, −1, 1, −1), round to the printed (7.3) (max |difference| {max_diff:.2e} ≤ half a unit in the 4th decimal)"
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "{} of 24 entries differ from the printed (7.3) after rounding to 4 decimals",
                mismatches.len()
            ),
            evidence,
            json!({ "mismatches": mismatches }),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(150)
    }

    /// (3.12), (3.13): the printed closed form fed as the "construction" verifies, a garbage one fails
    /// (the verdicts of eq_3_12, eq_3_13 themselves are pinned by tests/reviewed_verdicts.tsv).
    #[test]
    fn closed_form_check_accepts_the_printed_form_and_flags_a_wrong_one() {
        let c = ctx();
        let printed = |a: f64, l: f64, cf: f64, ct: f64| {
            (
                crate::checks::tilted_quadrotor::f1_printed(cf, a),
                crate::checks::tilted_quadrotor::f2_printed(ct, a, l * cf / ct),
            )
        };
        assert_eq!(
            tilted_closed_form_with(&c, ClosedForm::F1, printed).verdict,
            Verdict::Verified
        );
        assert_eq!(
            tilted_closed_form_with(&c, ClosedForm::F2, printed).verdict,
            Verdict::Verified
        );
        let garbage = |a: f64, l: f64, cf: f64, ct: f64| {
            let t = tilted_quadrotor(a, l, cf, ct);
            (t.f1.map(|x| x * 1.1), t.f2.map(|x| x * 1.1))
        };
        assert_eq!(
            tilted_closed_form_with(&c, ClosedForm::F1, garbage).verdict,
            Verdict::Violated
        );
    }

    /// (3.12), (3.13): the points the check evaluates are those of the sampler its evidence names
    /// (α ∈ [0.02, 0.98]·π/2, l ∈ [0.1, 1], c_f ∈ [1e-3, 1e-1], c_τ ∈ [1e-4, 1e-2]).
    #[test]
    fn closed_form_points_lie_in_the_stated_sampler() {
        let seen = std::cell::RefCell::new(Vec::new());
        let record = |a: f64, l: f64, cf: f64, ct: f64| {
            seen.borrow_mut().push([a, l, cf, ct]);
            let t = tilted_quadrotor(a, l, cf, ct);
            (t.f1, t.f2)
        };
        tilted_closed_form_with(&ctx(), ClosedForm::F2, record);
        let seen = seen.into_inner();
        assert_eq!(seen.len(), 150);
        let within =
            |x: f64, lo: f64, hi: f64| (lo * (1.0 - 1e-12)..=hi * (1.0 + 1e-12)).contains(&x);
        for [a, l, cf, ct] in seen {
            assert!(within(a, 0.02 * FRAC_PI_2, 0.98 * FRAC_PI_2), "α {a}");
            assert!(within(l, 0.1, 1.0), "l {l}");
            assert!(within(cf, 1e-3, 1e-1), "c_f {cf}");
            assert!(within(ct, 1e-4, 1e-2), "c_τ {ct}");
        }
    }

    #[test]
    fn negative_controls() {
        let c = ctx();
        // Sec 7.1: with collinear quadrotors admitted, a counterexample appears.
        assert_eq!(
            sec_7_1_quadrotor_spurious_with(&c, 1).verdict,
            Verdict::Violated
        );
        // (7.3): k_1 = −1 must not reproduce the printed matrix.
        let mut wrong = Platform::thesis_quadrotor();
        wrong.rotors[0].direction = -1;
        assert_eq!(eq_7_3_on(&wrong).verdict, Verdict::Violated);
    }

    #[test]
    fn off_thesis_platform_skips_7_3() {
        let mut c = ctx();
        c.thesis_platform = false;
        assert_eq!(eq_7_3(&c).verdict, Verdict::NotChecked);
    }
}
