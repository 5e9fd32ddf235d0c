//! Sec. 2.1–2.4, one rotor at a time: Def 2.1, the layout (2.3) and Sec. 2.3's coplanar premise, the
//! orientation (2.4), spin, thrust, drag and thrust moment (2.5)–(2.8).

use super::*;

// ---------------------------------------------------------------------------------------------
// Def 2.1 and Sec 2.3
// ---------------------------------------------------------------------------------------------

/// Def 2.1: a GTM is fully described by its n propellers and their arrangement. The model's input
/// matrices must therefore be a per-rotor function of the rotor data only: permuting the rotors
/// permutes the columns of F (and nothing else changes).
pub fn def_2_1(ctx: &AuditContext) -> Outcome {
    def_2_1_with(ctx, |p| Allocation::new(p).f()).promised(
        "F is a per-rotor function of the rotor data (permuting rotors permutes its columns)",
    )
}

/// Def 2.1 with the model's F supplied.
pub fn def_2_1_with(ctx: &AuditContext, f_of: impl Fn(&Platform) -> DMatrix<f64>) -> Outcome {
    identity_on_samples(
        ctx,
        "Def 2.1",
        "random explicit platforms n ~ U{1..12} (collinear/planar/generic) and a random permutation of the rotors",
        |rng| {
            let p = random_platform(rng, 1, MAX_ROTORS);
            let n = p.n();
            let mut perm: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                perm.swap(i, rng.random_range(0..=i));
            }
            let mut q = p.clone();
            q.rotors = perm.iter().map(|&j| p.rotors[j].clone()).collect();
            let (fp, fq) = (f_of(&p), f_of(&q));
            let permuted = DMatrix::from_fn(6, n, |r, c| fp[(r, perm[c])]);
            (
                rel(permuted.as_slice(), fq.as_slice()),
                json!({ "rotors": platform_json(&p), "permutation": perm }),
            )
        },
    )
}

/// (2.3): ᴮp_i = l R_Z(θ_i) e1 with the printed θ_i.
pub fn eq_2_3(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_3_with(ctx, theta_printed).as_conformance()
}

/// (2.3) with θ_i supplied (the negative control passes a wrong θ).
pub fn eq_2_3_with(ctx: &AuditContext, theta: impl Fn(usize, usize, f64) -> f64) -> Outcome {
    identity_on_samples(ctx, "(2.3)", "random layouts (2.3)–(2.4): n ~ U{1..12}, l ~ U(0.1,1), φ ~ U[0,60°], α, β ~ U[−90°,90°]", |rng| {
        let (l, p) = random_layout_platform(rng);
        let mut worst = 0.0f64;
        for (i, r) in p.rotors.iter().enumerate() {
            let th = theta(i + 1, l.n, l.phi_deg.to_radians());
            let expected = rot(Vector3::z(), th) * Vector3::x() * l.arm_length;
            worst = worst.max(rel(r.position().as_slice(), expected.as_slice()));
        }
        (worst, json!({ "layout": layout_json(&l) }))
    })
    .annotate("the model's Layout positions equal l R_Z(θ_i) e1 with θ_i as printed; φ = 0 is the regular star, φ = 60° pairs rotors 1–2, 3–4, 5–6 on one arm (the Y shape)")
}

pub(super) fn layout_json(l: &Layout) -> Value {
    json!({ "n": l.n, "l": l.arm_length, "phi_deg": l.phi_deg, "alpha_deg": l.alpha_deg, "beta_deg": l.beta_deg, "c_f": l.thrust_coefficient, "c_tau": l.drag_coefficient, "directions": l.directions })
}

/// Sec 2.3 coplanar-premise: the propeller centres and the CoM lie in one plane. Checked two ways: every
/// (2.3) layout satisfies it (positions in z_B = 0), and the audited platform does (rank of its
/// position matrix ≤ 2, i.e. a plane through the CoM).
pub fn sec_2_3_coplanar_premise(ctx: &AuditContext) -> Outcome {
    sec_2_3_coplanar_premise_on(ctx, &ctx.platform)
}

/// The coplanarity premise on a given platform (the negative control lifts one rotor).
pub fn sec_2_3_coplanar_premise_on(ctx: &AuditContext, platform: &Platform) -> Outcome {
    let mut rng = ctx.rng("Sec 2.3 coplanar-premise");
    let n = ctx.budget.max(1);
    let mut worst_layout = 0.0f64;
    for _ in 0..n {
        let (l, p) = random_layout_platform(&mut rng);
        for r in &p.rotors {
            worst_layout = worst_layout.max(r.position[2].abs() / l.arm_length);
        }
    }
    let positions = DMatrix::from_fn(3, platform.n(), |i, j| platform.rotors[j].position[i]);
    let sv = positions.clone().svd(false, false).singular_values;
    let mut s: Vec<f64> = sv.iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    let scale = s.first().copied().unwrap_or(0.0).max(f64::MIN_POSITIVE);
    let out_of_plane = s.get(2).copied().unwrap_or(0.0) / scale;
    let evidence = json!({
        "layouts_sampled": n, "max_relative_height_in_layouts": worst_layout,
        "platform": platform.name, "position_singular_values": s, "relative_out_of_plane": out_of_plane,
        "tolerance": ctx.tolerance,
    });
    if worst_layout > ctx.tolerance {
        return Outcome::violated(
            "a (2.3) layout put a propeller centre off the plane z_B = 0",
            evidence.clone(),
            evidence,
        );
    }
    if out_of_plane > 1e-9 {
        return Outcome::violated(
            format!(
                "the audited platform's propeller centres and CoM are not coplanar (σ₃/σ₁ of the positions = {out_of_plane:.3e}); it is outside the premise of Sec. 2.3"
            ),
            evidence,
            json!({ "positions": dmat_json(&positions) }),
        );
    }
    Outcome::verified(
        format!(
            "every one of {n} sampled (2.3) layouts is planar (max |z|/l = {worst_layout:.1e}) and the audited platform's centres and CoM span a plane (σ₃/σ₁ = {out_of_plane:.1e})"
        ),
        evidence,
    )
}

// ---------------------------------------------------------------------------------------------
// (2.4)–(2.8): one rotor
// ---------------------------------------------------------------------------------------------

/// (2.4): ᴮz_Pi = R_Z(θ_i) R_X(α_i) R_Y(β_i) e3 with α_i = (−1)^(i−1) α, β_i = (−1)^(i−1) β, and the
/// text's verbal description (rotations about the moved axes) equals the printed product.
pub fn eq_2_4(ctx: &AuditContext) -> Outcome {
    eq_2_4_with(ctx, r_p_printed)
    .promised("R_Pi is a rotation (RᵀR = I, det 1) and equals the verbal description (rotations about the moved axes)")
}

/// (2.4) with the composition supplied (the negative control passes another order).
pub fn eq_2_4_with(ctx: &AuditContext, compose: impl Fn(f64, f64, f64) -> Matrix3<f64>) -> Outcome {
    identity_on_samples(
        ctx,
        "(2.4)",
        "random layouts (2.3)–(2.4) as for (2.3); also random (θ, α, β) for the verbal description",
        |rng| {
            let (l, p) = random_layout_platform(rng);
            let mut worst = 0.0f64;
            for (k, r) in p.rotors.iter().enumerate() {
                let i = k + 1;
                let th = theta_printed(i, l.n, l.phi_deg.to_radians());
                let (a, b) = (
                    alternate(i) * l.alpha_deg.to_radians(),
                    alternate(i) * l.beta_deg.to_radians(),
                );
                let m = compose(th, a, b);
                worst = worst.max(rel(r.axis.as_slice(), (m * Vector3::z()).as_slice()));
                // The verbal description of the three rotations (about z_B, then x_Pi, then y′_Pi).
                worst = worst.max(rel(m.as_slice(), r_p_described(th, a, b).as_slice()));
                worst = worst.max(
                    (m.transpose() * m - Matrix3::identity()).norm()
                        + (m.determinant() - 1.0).abs(),
                );
            }
            (worst, json!({ "layout": layout_json(&l) }))
        },
    )
}

/// (2.5): w_i = ‖w_i‖ ŵ_i = k_i w_i z_Pi with k_i ∈ {−1, 1}: needs a unit z_Pi (the model normalises
/// the axis on validation) and rejects any other k_i.
pub fn eq_2_5(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_5_with(ctx, |validated, _raw| validated.axis()).as_conformance()
}

/// (2.5) with the axis used for z_Pi supplied (validated rotor, raw rotor) → axis.
pub fn eq_2_5_with(ctx: &AuditContext, axis: impl Fn(&Rotor, &Rotor) -> Vector3<f64>) -> Outcome {
    let bad_direction = {
        let mut r = random_rotor(&mut ctx.rng("(2.5) k"), Orientation::Generic, &Vector3::z());
        r.direction = 0;
        Platform::new("bad k", 1.0, Matrix3::identity(), 9.81, vec![r])
            .err()
            .map(|e| e.field().to_string())
    };
    if bad_direction.as_deref() != Some("rotor[1].direction") {
        return Outcome::violated(
            "a rotor with k_i = 0 was not rejected by the name of its field",
            json!({ "error_field": bad_direction }),
            json!({ "direction": 0 }),
        );
    }
    identity_on_samples(
        ctx,
        "(2.5)",
        "random rotors with non-unit axes (norm U(0.1, 10)), w_i ~ U(0, 1000], k_i = ±1",
        |rng| {
            let mut raw = random_rotor(rng, Orientation::Generic, &Vector3::z());
            let scale = 0.1 + 9.9 * rng.random::<f64>();
            raw.axis = (raw.axis() * scale).into();
            let p = Platform::new("r", 1.0, Matrix3::identity(), 9.81, vec![raw.clone()])
                .expect("valid rotor");
            let z = axis(&p.rotors[0], &raw);
            let k = f64::from(raw.direction);
            let w = 1000.0 * (1.0 - rng.random::<f64>());
            let w_vec = z * (k * w);
            let r1 = (w_vec.norm() - w).abs() / w;
            let r2 = rel((w_vec / w_vec.norm()).as_slice(), (z * k).as_slice());
            (
                r1.max(r2),
                json!({ "raw_axis": raw.axis, "k": raw.direction, "w": w }),
            )
        },
    )
}

/// (2.6): f_i = k_i c_f ‖w_i‖² ŵ_i = c_f w_i² z_Pi, against the model's force column μ_1i u_i.
pub fn eq_2_6(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_6_with(ctx, |cf, z, _k| force_column(cf, z)).as_conformance()
}

/// (2.6) with the model's thrust per unit input supplied (c_f, z, k) → f_i / u_i.
pub fn eq_2_6_with(
    ctx: &AuditContext,
    thrust: impl Fn(f64, &Vector3<f64>, f64) -> Vector3<f64>,
) -> Outcome {
    identity_on_samples(
        ctx,
        "(2.6)",
        "random rotors (axis on S², c_f ~ 10^U(−2.5,−1.5), k = ±1), u_i ~ U(0, 1000)",
        |rng| {
            let r = random_rotor(rng, Orientation::Generic, &Vector3::z());
            let u = 1000.0 * rng.random::<f64>();
            let both_forms = thrust_2_6(&r, u);
            let second_form = r.axis() * (r.thrust_coefficient * u);
            let model = thrust(r.thrust_coefficient, &r.axis(), f64::from(r.direction)) * u;
            let res = rel(both_forms.as_slice(), second_form.as_slice())
                .max(rel(model.as_slice(), both_forms.as_slice()));
            (
                res,
                json!({ "axis": r.axis, "c_f": r.thrust_coefficient, "k": r.direction, "u": u }),
            )
        },
    )
}

/// (2.7): τ_i^d = −c⁺_τ ‖w_i‖² ŵ_i = −k_i c⁺_τ w_i² z_Pi, against the model's moment column with c_f = 0.
pub fn eq_2_7(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_7_with(ctx, |ct, k, p, z| moment_column(0.0, ct, k, p, z)).as_conformance()
}

/// (2.7) with the model's drag per unit input supplied (c⁺_τ, k, p, z) → τ_i^d / u_i.
pub fn eq_2_7_with(
    ctx: &AuditContext,
    drag: impl Fn(f64, f64, &Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
) -> Outcome {
    identity_on_samples(ctx, "(2.7)", "random rotors, u_i ~ U(0, 1000)", |rng| {
        let r = random_rotor(rng, Orientation::Generic, &Vector3::z());
        let u = 1000.0 * rng.random::<f64>();
        let k = f64::from(r.direction);
        let first = drag_2_7(&r, u);
        let second = -r.axis() * (k * r.drag_coefficient * u);
        let model = drag(r.drag_coefficient, k, &r.position(), &r.axis()) * u;
        (
            rel(first.as_slice(), second.as_slice()).max(rel(model.as_slice(), first.as_slice())),
            json!({ "axis": r.axis, "c_tau": r.drag_coefficient, "k": r.direction, "u": u }),
        )
    })
}

/// (2.8): τ_i^t = r_Pi × f_i, against the model's moment column with c⁺_τ = 0.
pub fn eq_2_8(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_8_with(ctx, |cf, k, p, z| moment_column(cf, 0.0, k, p, z)).as_conformance()
}

/// (2.8) with the model's thrust moment per unit input supplied (c_f, k, p, z) → τ_i^t / u_i.
pub fn eq_2_8_with(
    ctx: &AuditContext,
    moment: impl Fn(f64, f64, &Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
) -> Outcome {
    identity_on_samples(
        ctx,
        "(2.8)",
        "random rotors (positions N(0, 0.4² I)), u_i ~ U(0, 1000)",
        |rng| {
            let r = random_rotor(rng, Orientation::Generic, &Vector3::z());
            let u = 1000.0 * rng.random::<f64>();
            let expected = thrust_moment_2_8(&r, u);
            let model = moment(
                r.thrust_coefficient,
                f64::from(r.direction),
                &r.position(),
                &r.axis(),
            ) * u;
            (
                rel(model.as_slice(), expected.as_slice()),
                json!({ "position": r.position, "axis": r.axis, "c_f": r.thrust_coefficient, "u": u }),
            )
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(150)
    }

    /// Each check of this file flags a deliberately wrong construction (the verdicts of the real
    /// checks are pinned once, by tests/reviewed_verdicts.tsv and the audit snapshots).
    #[test]
    fn negative_controls() {
        let c = ctx();
        let v = Verdict::Violated;
        // Def 2.1: a column that depends on another rotor.
        assert_eq!(
            def_2_1_with(&c, |p| {
                let mut f = Allocation::new(p).f();
                let first = f.column(0).into_owned();
                for j in 0..f.ncols() {
                    f.column_mut(j).copy_from(&first);
                    f[(0, j)] += j as f64;
                }
                f
            })
            .verdict,
            v
        );
        // (2.3): the φ shift on the wrong rotors.
        assert_eq!(
            eq_2_3_with(&c, |i, n, phi| theta_printed(i + 1, n, phi)
                - 2.0 * PI / n as f64)
            .verdict,
            v
        );
        // (2.4): the wrong order R_Z R_Y R_X.
        assert_eq!(
            eq_2_4_with(&c, |t, a, b| rot(Vector3::z(), t)
                * rot(Vector3::y(), b)
                * rot(Vector3::x(), a))
            .verdict,
            v
        );
        // (2.5): the unnormalised axis.
        assert_eq!(eq_2_5_with(&c, |_, raw| raw.axis()).verdict, v);
        // (2.6): thrust along k z.
        assert_eq!(eq_2_6_with(&c, |cf, z, k| z * (cf * k)).verdict, v);
        // (2.7): drag with the wrong sign.
        assert_eq!(eq_2_7_with(&c, |ct, k, _, z| z * (k * ct)).verdict, v);
        // (2.8): f × r.
        assert_eq!(eq_2_8_with(&c, |cf, _, p, z| (z * cf).cross(p)).verdict, v);
        // Coplanarity: lift one rotor.
        let mut lifted = Platform::thesis_quadrotor();
        lifted.rotors[0].position[2] = 0.1;
        assert_eq!(sec_2_3_coplanar_premise_on(&c, &lifted).verdict, v);
    }
}
