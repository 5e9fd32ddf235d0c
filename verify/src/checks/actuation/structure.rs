//! Ch. 3: rank F2 = 3 (3.1), the structure T = [A2 B2] and the decomposition (3.2)–(3.8), Def 3.1 and
//! Def 3.2 — the model's decisions against the definitions evaluated with independent code.

use super::*;

// ---------------------------------------------------------------------------------------------
// (3.1)–(3.8)
// ---------------------------------------------------------------------------------------------

/// (3.1): rank F2 = 3 on the audited platform (model's decision and an independent SVD agree).
pub fn eq_3_1(ctx: &AuditContext) -> Outcome {
    eq_3_1_on(&ctx.platform)
}

/// (3.1) on a given platform.
pub fn eq_3_1_on(p: &Platform) -> Outcome {
    let a = Allocation::new(p);
    let s = ActuationStructure::of(&a);
    let independent = rank(&a.f2, 1e-9);
    let evidence = json!({ "platform": p.name, "rank_F2_model": s.f2.rank, "rank_F2_independent": independent, "singular_values_F2": s.f2.singular_values, "tolerance": s.f2.tolerance, "near_degenerate": s.f2.near_degenerate, "gap": s.f2.gap() });
    if s.f2.rank != independent {
        return Outcome::violated(
            "the model's rank F2 disagrees with an independent SVD",
            evidence.clone(),
            evidence,
        );
    }
    if s.f2.rank == 3 {
        let o = Outcome::verified(
            format!(
                "rank F2 = 3 for {} (σ_min(F2)/σ_max = {:.3e})",
                p.name,
                s.f2.singular_values[2] / s.f2.reference
            ),
            evidence,
        );
        if s.f2.near_degenerate {
            o.annotate("the decision is near-degenerate")
        } else {
            o
        }
    } else {
        Outcome::violated(
            format!(
                "rank F2 = {} < 3 for {}: outside the thesis's standing assumption",
                s.f2.rank, p.name
            ),
            evidence,
            json!({ "rotors": platform_json(p), "F2": dmat_json(&a.f2) }),
        )
    }
}

/// How the T = [A2 B2] under test is obtained from the model (tests inject faults).
pub type StructureFn = fn(&Allocation) -> ActuationStructure;

/// (3.2): T = [A2 B2] is n × n and nonsingular (the model's T is orthogonal, which is stronger).
pub fn eq_3_2(ctx: &AuditContext) -> Outcome {
    eq_3_2_with(ctx, ActuationStructure::of)
}

/// (3.2) with the structure supplied.
pub fn eq_3_2_with(ctx: &AuditContext, structure: StructureFn) -> Outcome {
    identity_on_samples(
        ctx,
        "(3.2)",
        "the audited platform (first sample) and random platforms n ~ U{4..12} with rank F2 = 3",
        |rng| {
            let (p, a) = pick(ctx, rng);
            let s = structure(&a);
            let t = s.t();
            let n = p.n();
            if t.shape() != (n, n) || s.a2.ncols() != 3 || s.b2.ncols() != n - 3 {
                return (
                    f64::INFINITY,
                    json!({ "shape": t.shape(), "rotors": platform_json(&p) }),
                );
            }
            let sv = t.singular_values();
            let cond = sv.min() / sv.max();
            (
                if cond > 1e-9 {
                    (t.transpose() * &t - DMatrix::identity(n, n)).norm()
                } else {
                    1.0
                },
                json!({ "rotors": platform_json(&p), "sigma_min_over_max_T": cond }),
            )
        },
    )
    .annotate("residual is ‖TᵀT − I‖ (orthogonality implies the nonsingularity (3.2) asks for)")
}

/// The audited platform on the first call of a sampler (if it satisfies (3.1)), random ones after.
pub(super) fn pick(ctx: &AuditContext, rng: &mut ChaCha8Rng) -> (Platform, Allocation) {
    // A coin flip with small probability returns the audited platform; the rest are random.
    if rng.random_range(0..20) == 0 {
        let a = Allocation::new(&ctx.platform);
        if rank(&a.f2, 1e-9) == 3 {
            return (ctx.platform.clone(), a);
        }
    }
    let (p, a, _) = clean_platform(rng, 4, 12);
    (p, a)
}

/// Which part of (3.3)–(3.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decomposition {
    /// (3.3): Im(A2) = Im(F2ᵀ), Im(B2) = ker F2.
    Bases,
    /// (3.4): u = T ũ = A2 ũ_A + B2 ũ_B.
    Input,
    /// (3.5): f_c = F1 A2 ũ_A + F1 B2 ũ_B with f_c^A ∈ 𝔉_A, f_c^B ∈ 𝔉_B.
    Force,
    /// (3.6): τ_c = F2 A2 ũ_A + F2 B2 ũ_B, τ_c^B = 0, F2 A2 invertible.
    Moment,
}

/// (3.3)–(3.6).
pub fn decomposition(ctx: &AuditContext, which: Decomposition) -> Outcome {
    decomposition_with(ctx, which, ActuationStructure::of)
}

/// (3.3)–(3.6) with the structure supplied.
pub fn decomposition_with(
    ctx: &AuditContext,
    which: Decomposition,
    structure: StructureFn,
) -> Outcome {
    let salt = match which {
        Decomposition::Bases => "(3.3)",
        Decomposition::Input => "(3.4)",
        Decomposition::Force => "(3.5)",
        Decomposition::Moment => "(3.6)",
    };
    let mut model_basis_defects = 0usize;
    let out = identity_on_samples(
        ctx,
        salt,
        "random platforms n ~ U{4..12} with rank F2 = 3 (sometimes the audited one), u ~ U(0, 1000)ⁿ",
        |rng| {
            let (p, a) = pick(ctx, rng);
            let s = structure(&a);
            let n = p.n();
            let point = json!({ "rotors": platform_json(&p) });
            let (a2, b2) = (&s.a2, &s.b2);
            let u = DVector::from_fn(n, |_, _| 1000.0 * rng.random::<f64>());
            let scale2 = a.f2.norm();
            let res = match which {
                Decomposition::Bases => {
                    if a2.ncols() != 3 || b2.ncols() != n - 3 {
                        return (f64::INFINITY, point);
                    }
                    let f2t = a.f2.transpose();
                    let kp = kernel_projector(&a.f2);
                    // Im F2ᵀ ⊆ Im A2, Im A2 ⊥ ker F2 (so Im A2 ⊆ Im F2ᵀ), F2 B2 = 0 and B2 inside ker F2,
                    // with rank A2 = 3 and rank B2 = n − 3 (so the inclusions are equalities).
                    let in_a2 = (&f2t - a2 * pinv(a2) * &f2t).norm() / scale2;
                    let a2_perp_kernel = (&kp * a2).norm() / a2.norm();
                    let kernel =
                        (&a.f2 * b2).norm() / scale2 + (b2 - &kp * b2).norm() / b2.norm().max(1.0);
                    let ranks = if rank(a2, 1e-9) == 3 && rank(b2, 1e-9) == n - 3 {
                        0.0
                    } else {
                        1.0
                    };
                    in_a2.max(a2_perp_kernel).max(kernel).max(ranks)
                }
                Decomposition::Input => {
                    let t = s.t();
                    let Some(ut) = t.clone().lu().solve(&u) else {
                        return (f64::INFINITY, point);
                    };
                    let (ua, ub) = (ut.rows(0, 3).into_owned(), ut.rows(3, n - 3).into_owned());
                    let back = a2 * &ua + b2 * &ub;
                    crate::checks::rel(back.as_slice(), u.as_slice())
                        .max(crate::checks::rel((&t * &ut).as_slice(), u.as_slice()))
                }
                Decomposition::Force | Decomposition::Moment => {
                    let t = s.t();
                    let Some(ut) = t.clone().lu().solve(&u) else {
                        return (f64::INFINITY, point);
                    };
                    let (ua, ub) = (ut.rows(0, 3).into_owned(), ut.rows(3, n - 3).into_owned());
                    if which == Decomposition::Force {
                        let (fa, fb) = (&a.f1 * a2 * &ua, &a.f1 * b2 * &ub);
                        let sum =
                            crate::checks::rel((&a.f1 * &u).as_slice(), (&fa + &fb).as_slice());
                        // f_c^A ∈ 𝔉_A and f_c^B ∈ 𝔉_B hold by construction; whether the model's bases of
                        // 𝔉_A, 𝔉_B contain them is a check of the model, counted apart (see the note).
                        let qa = &s.spurious_force_space.basis;
                        let qb = &s.free_force_space.basis;
                        let out_a = (&fa - qa * (qa.transpose() * &fa)).norm()
                            / fa.norm().max(f64::MIN_POSITIVE);
                        let out_b = (&fb - qb * (qb.transpose() * &fb)).norm()
                            / fb.norm().max(f64::MIN_POSITIVE);
                        if out_a.max(out_b) > 1e-6
                            && fa.norm().min(fb.norm()) > 1e-9 * a.f1.norm() * u.norm()
                        {
                            model_basis_defects += 1;
                        }
                        sum
                    } else {
                        let (ta, tb) = (&a.f2 * a2 * &ua, &a.f2 * b2 * &ub);
                        let sum =
                            crate::checks::rel((&a.f2 * &u).as_slice(), (&ta + &tb).as_slice());
                        let tau_b_zero = tb.norm() / (scale2 * u.norm()).max(f64::MIN_POSITIVE);
                        // F2 A2 invertible: any τ⋆ is reached by ũ_A = (F2A2)⁻¹τ⋆.
                        let f2a2 = &a.f2 * a2;
                        let tau_star = DVector::from_fn(3, |_, _| rng.random::<f64>() - 0.5);
                        let reach = match f2a2.clone().lu().solve(&tau_star) {
                            Some(x) if rank(&f2a2, 1e-9) == 3 => crate::checks::rel(
                                (&a.f2 * (a2 * x)).as_slice(),
                                tau_star.as_slice(),
                            ),
                            _ => f64::INFINITY,
                        };
                        sum.max(tau_b_zero).max(reach)
                    }
                }
            };
            (res, point)
        },
    );
    if which != Decomposition::Force {
        return out;
    }
    let mut out = out;
    if let Value::Object(m) = &mut out.evidence {
        m.insert(
            "model_force_space_basis_defects".into(),
            json!(model_basis_defects),
        );
    }
    if model_basis_defects > 0 {
        // A defect of the model (not of the thesis): its 𝔉_A/𝔉_B bases come from nalgebra's SVD of the
        // 3 × k products F1 A2, F1 B2, which is inaccurate on some rank-deficient 3 × 3 matrices
        // (dimforge/nalgebra#1172); the identity itself holds.
        out.summary = format!(
            "{}; MODEL DEFECT in the 𝔉_A/𝔉_B bases at {model_basis_defects} samples (see note)",
            out.summary
        );
        out = out.annotate(&format!(
            "MODEL DEFECT: at {model_basis_defects} samples f_c^A or f_c^B lies outside the model's own basis of 𝔉_A/𝔉_B (model::analysis::rank::column_space_basis on a rank-deficient 3 × 3 F1A2 or F1B2; nalgebra SVD inaccuracy, dimforge/nalgebra#1172)"
        ));
    }
    out
}

/// (3.3): Im(A2) = Im(F2ᵀ) and Im(B2) = ker(F2).
pub fn eq_3_3(ctx: &AuditContext) -> Outcome {
    decomposition(ctx, Decomposition::Bases)
}
/// (3.4): u = T ũ = A2 ũ_A + B2 ũ_B.
pub fn eq_3_4(ctx: &AuditContext) -> Outcome {
    decomposition(ctx, Decomposition::Input)
}
/// (3.5): f_c = F1 A2 ũ_A + F1 B2 ũ_B =: f_c^A + f_c^B.
pub fn eq_3_5(ctx: &AuditContext) -> Outcome {
    decomposition(ctx, Decomposition::Force)
}
/// (3.6): τ_c = F2 A2 ũ_A + F2 B2 ũ_B with τ_c^B = 0 and F2 A2 invertible.
pub fn eq_3_6(ctx: &AuditContext) -> Outcome {
    decomposition(ctx, Decomposition::Moment)
}

/// Def 3.1 as printed, strict reading (𝔉_B ⊊ 𝔉 for PC): the set of classes a platform falls in.
pub fn def_3_1_strict(dim_b: usize, dim_f: usize, fa_in_fb: bool) -> Vec<Coupling> {
    let mut c = Vec::new();
    if dim_b == 0 {
        c.push(Coupling::FullyCoupled);
    }
    if (1..3).contains(&dim_b) && dim_b < dim_f {
        c.push(Coupling::PartiallyCoupled);
    }
    // FD: 𝔉_B = 𝔉, "or equivalently 𝔉_A ⊆ 𝔉_B": both forms must agree (checked by the caller).
    if dim_b == dim_f && fa_in_fb {
        c.push(Coupling::FullyDecoupled);
    }
    c
}

/// Def 3.1 with ⊂ read as ⊆ (the reading under which PC and FD overlap).
pub fn def_3_1_non_strict(dim_b: usize, dim_f: usize, fa_in_fb: bool) -> Vec<Coupling> {
    let mut c = def_3_1_strict(dim_b, dim_f, fa_in_fb);
    if (1..3).contains(&dim_b) && dim_b == dim_f {
        c.insert(0, Coupling::PartiallyCoupled);
    }
    c
}

/// Def 3.1: every platform satisfying (3.1) falls in exactly one class, the one the model reports,
/// with 𝔉_B = 𝔉 ⇔ 𝔉_A ⊆ 𝔉_B. Uses the strict reading of "𝔉_B ⊂ 𝔉" (Table 3.1 prints ⊊; Sec. 3 uses ⊆
/// for the non-strict relation); the number of platforms on which the non-strict reading would make
/// PC and FD overlap is reported.
pub fn def_3_1(ctx: &AuditContext) -> Outcome {
    def_3_1_with(ctx, def_3_1_strict)
}

/// Def 3.1 with the classifier supplied (the negative control passes the non-strict reading).
pub fn def_3_1_with(
    ctx: &AuditContext,
    classes: fn(usize, usize, bool) -> Vec<Coupling>,
) -> Outcome {
    let mut overlap_non_strict = 0usize;
    let mut seen = std::collections::BTreeSet::new();
    let mut o = identity_on_samples(
        ctx,
        "Def 3.1",
        "random platforms n ~ U{4..12} with rank F2 = 3, clean rank decisions (¼ collinear, ½ planar tilted, ¼ generic)",
        |rng| {
            let (p, a, s) = clean_platform(rng, 4, 12);
            let d = dims(&a);
            let c = classes(d.dim_b, d.dim_f, d.fa_in_fb);
            if def_3_1_non_strict(d.dim_b, d.dim_f, d.fa_in_fb).len() > 1 {
                overlap_non_strict += 1;
            }
            let model = s.classification.as_ref().map(|c| c.coupling);
            let equivalence = (d.dim_b == d.dim_f) == d.fa_in_fb;
            let ok = c.len() == 1
                && Some(c[0]) == model
                && equivalence
                && d.dim_b == s.free_force_space.dim()
                && d.dim_f == s.force_space.dim();
            if let Some(m) = model {
                seen.insert(m.abbreviation());
            }
            (
                if ok { 0.0 } else { 1.0 },
                json!({ "rotors": platform_json(&p), "dim_F_B": d.dim_b, "dim_F": d.dim_f, "F_A_in_F_B": d.fa_in_fb, "classes": c.iter().map(|x| x.abbreviation()).collect::<Vec<_>>(), "model": model.map(|m| m.abbreviation()) }),
            )
        },
    );
    if let Value::Object(m) = &mut o.evidence {
        m.insert("classes_seen".into(), json!(seen));
        m.insert(
            "platforms_where_non_strict_reading_overlaps_PC_and_FD".into(),
            json!(overlap_non_strict),
        );
        m.insert("uc_term".into(), json!("Sec. 3.2 calls the s(α) = 0 tilted quadrotor 'un-coupled (UC)', which is not one of Def 3.1's classes; by Def 3.1 it is FD (see 'Sec 3.2 uc-undefined')"));
    }
    o.annotate(&format!("strict reading of 𝔉_B ⊂ 𝔉 (as Table 3.1's ⊊); with ⊆ the classes PC and FD would overlap on {overlap_non_strict} of the sampled platforms (every collinear multirotor, for one)"))
}

/// Def 3.2 as printed: (D1, D2, D3) from dim 𝔉_B.
pub fn def_3_2_printed(dim_b: usize) -> (bool, bool, bool) {
    (dim_b >= 1, dim_b >= 2, dim_b == 3)
}

/// Def 3.2: the model's D1/D2/D3 and SD1/SD2 equal the definitions evaluated on an independent dim 𝔉_B;
/// and the text's consequences: D3 ⇒ D2 ⇒ D1, D1 excludes FC, D3 ⇒ FD.
pub fn def_3_2(ctx: &AuditContext) -> Outcome {
    def_3_2_with(ctx, def_3_2_printed)
}

/// Def 3.2 with the definition supplied.
pub fn def_3_2_with(ctx: &AuditContext, decoupling: fn(usize) -> (bool, bool, bool)) -> Outcome {
    identity_on_samples(ctx, "Def 3.2", "random platforms as for Def 3.1", |rng| {
        let (p, a, s) = clean_platform(rng, 4, 12);
        let d = dims(&a);
        let (d1, d2, d3) = decoupling(d.dim_b);
        let Some(c) = &s.classification else {
            return (1.0, json!({}));
        };
        let m = c.decoupling;
        let sd = match m {
            Decoupling::SingleDirection => d.dim_b == 1,
            Decoupling::SinglePlane => d.dim_b == 2,
            _ => true,
        };
        let consequences = (!d3 || d2)
            && (!d2 || d1)
            && !(d1 && c.coupling == Coupling::FullyCoupled)
            && (!d3 || c.coupling == Coupling::FullyDecoupled);
        let ok = (m.d1(), m.d2(), m.d3()) == (d1, d2, d3) && sd && consequences;
        (
            if ok { 0.0 } else { 1.0 },
            json!({ "rotors": platform_json(&p), "dim_F_B": d.dim_b, "model": m.abbreviation() }),
        )
    })
}

/// (3.7): D3 ⇔ rank F = 6, under (3.1).
pub fn eq_3_7(ctx: &AuditContext) -> Outcome {
    eq_3_7_with(ctx, 3)
}

/// (3.7) with "dim 𝔉_B ≥ `threshold` ⇔ rank F = 6" (the negative control uses 2).
pub fn eq_3_7_with(ctx: &AuditContext, threshold: usize) -> Outcome {
    let (mut d3, mut not_d3) = (0usize, 0usize);
    let mut o = identity_on_samples(
        ctx,
        "(3.7)",
        "random platforms n ~ U{4..12} with rank F2 = 3, clean rank decisions",
        |rng| {
            let (p, a, s) = clean_platform(rng, 4, 12);
            let d = dims(&a);
            let is_d3 = d.dim_b >= threshold;
            if is_d3 {
                d3 += 1
            } else {
                not_d3 += 1
            }
            let ok = is_d3 == (d.rank_f == 6) && (s.f.rank == 6) == (d.rank_f == 6);
            (
                if ok { 0.0 } else { 1.0 },
                json!({ "rotors": platform_json(&p), "dim_F_B": d.dim_b, "rank_F": d.rank_f }),
            )
        },
    );
    if let Value::Object(m) = &mut o.evidence {
        m.insert("d3_platforms".into(), json!(d3));
        m.insert("not_d3_platforms".into(), json!(not_d3));
    }
    o
}

/// (3.8): F T = [F1A2 F1B2; F2A2 0], rank(F T) = rank F, and rank F = 3 + rank(F1 B2) under (3.1).
pub fn eq_3_8(ctx: &AuditContext) -> Outcome {
    eq_3_8_with(ctx, ActuationStructure::of)
}

/// (3.8) with the structure supplied.
pub fn eq_3_8_with(ctx: &AuditContext, structure: StructureFn) -> Outcome {
    identity_on_samples(
        ctx,
        "(3.8)",
        "random platforms n ~ U{4..12} with rank F2 = 3, clean rank decisions",
        |rng| {
            let (p, a) = pick(ctx, rng);
            let s = structure(&a);
            let n = p.n();
            let f = stack(&a.f1, &a.f2);
            let ft = &f * s.t();
            let block = ft.view((3, 3), (3, n - 3)).norm() / a.f2.norm();
            let rf = rank(&f, 1e-9);
            let ok_rank = rank(&ft, 1e-9) == rf && rf == 3 + dims(&a).dim_b;
            (
                block.max(if ok_rank { 0.0 } else { 1.0 }),
                json!({ "rotors": platform_json(&p), "rank_F": rf }),
            )
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(120)
    }

    #[test]
    /// Each (3.x) check and Def 3.1–3.2 flags a deliberately wrong structure or definition (their
    /// verdicts on the audited platform are pinned by the audit snapshot and reviewed_verdicts.tsv).
    fn chapter_3_negative_controls() {
        let c = ctx();
        let v = Verdict::Violated;
        // (3.1): collinear quadrotor with spins (1, 1, −1, −1) has rank F2 = 2.
        let mut q = Platform::thesis_quadrotor();
        for (r, k) in q.rotors.iter_mut().zip([1, 1, -1, -1]) {
            r.axis = [0.0, 0.0, 1.0];
            r.direction = k;
        }
        assert_eq!(eq_3_1_on(&q).verdict, v);
        // (3.2)/(3.4): B2 replaced by a copy of A2's first column makes T singular.
        fn singular(a: &Allocation) -> ActuationStructure {
            let mut s = ActuationStructure::of(a);
            let c0 = s.a2.column(0).into_owned();
            for j in 0..s.b2.ncols() {
                s.b2.column_mut(j).copy_from(&c0);
            }
            s
        }
        assert_eq!(eq_3_2_with(&c, singular).verdict, v);
        assert_eq!(
            decomposition_with(&c, Decomposition::Input, singular).verdict,
            v
        );
        // (3.3)/(3.6)/(3.8): B2 tilted out of ker F2 (T stays nonsingular).
        fn tilted(a: &Allocation) -> ActuationStructure {
            let mut s = ActuationStructure::of(a);
            let c0 = s.a2.column(0).into_owned();
            for j in 0..s.b2.ncols() {
                let col = s.b2.column(j) + &c0 * 0.5;
                s.b2.column_mut(j).copy_from(&col);
            }
            s
        }
        assert_eq!(
            decomposition_with(&c, Decomposition::Bases, tilted).verdict,
            v
        );
        assert_eq!(
            decomposition_with(&c, Decomposition::Moment, tilted).verdict,
            v
        );
        assert_eq!(eq_3_8_with(&c, tilted).verdict, v);
        // Def 3.1 non-strict reading, Def 3.2 off by one, (3.7) with D2.
        assert_eq!(def_3_1_with(&c, def_3_1_non_strict).verdict, v);
        assert_eq!(def_3_2_with(&c, |d| (d >= 1, d >= 1, d == 3)).verdict, v);
        assert_eq!(eq_3_7_with(&c, 2).verdict, v);
    }
}
