//! Sec. 6.1: ω_d (6.3), ḟ_r (6.4), the closed loop (6.6) and its equilibrium at the origin.

use super::*;

// ---- Ch. 6 ----------------------------------------------------------------------------------

/// How (6.3)'s "(1/‖f̂_r‖)(I − f̂_r f̂_rᵀ) ḟ̂_r" is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RateReading {
    /// As printed: hats everywhere, so 1/‖f̂_r‖ = 1 acting on the unit vector's rate d/dt f̂_r.
    PrintedHats,
    /// (D.10): (1/‖f_r‖)(I − f̂_r f̂_rᵀ) ḟ_r with ḟ_r the force rate.
    D10,
    /// 1/‖f̂_r‖ = 1 acting on the force rate ḟ_r (how (6.6) substitutes (6.5)).
    HatNormForceRate,
}

pub(super) fn unit_rate(a: &At, reading: RateReading) -> Vector3<f64> {
    let f = a.flow.terms.f_r;
    let fh = f.normalize();
    let proj = Matrix3::identity() - fh * fh.transpose();
    match reading {
        RateReading::PrintedHats => proj * a.flow.f_hat_dot / fh.norm(),
        RateReading::D10 => proj * a.flow.f_r_dot / f.norm(),
        RateReading::HatNormForceRate => proj * a.flow.f_r_dot / fh.norm(),
    }
}

pub(super) fn omega_d_63(a: &At, reading: RateReading) -> Vector3<f64> {
    let fh = a.flow.terms.f_r.normalize();
    a.flow.terms.r_d.transpose()
        * heading_matrix(&fh, &a.heading(), 1.0)
        * fh.cross(&unit_rate(a, reading))
}

/// (6.3): ω_d = R_dᵀ[I + …](f̂_r × (1/‖f̂_r‖)(I − f̂_r f̂_rᵀ) ḟ̂_r), as printed.
pub fn eq_6_3(ctx: &AuditContext) -> Outcome {
    eq_6_3_with(ctx, RateReading::PrintedHats)
}

/// (6.3) under a reading of its rate term; the evidence compares all three.
pub fn eq_6_3_with(ctx: &AuditContext, reading: RateReading) -> Outcome {
    let mut worst = [0.0f64; 3];
    let readings = [
        RateReading::PrintedHats,
        RateReading::D10,
        RateReading::HatNormForceRate,
    ];
    let o = flow_identity(ctx, "(6.3)", |a, _| {
        for (i, r) in readings.iter().enumerate() {
            worst[i] = worst[i].max(rel(a.flow.omega_d.as_slice(), omega_d_63(a, *r).as_slice()));
        }
        (
            v3(&a.flow.omega_d),
            v3(&omega_d_63(a, reading)),
            json!({ "f_r_norm": a.flow.terms.f_r.norm() }),
        )
    });
    with_readings(
        o,
        json!({
            "printed_hats (1/|f_r_hat|)(I - f_hat f_hat') d/dt f_r_hat": worst[0],
            "D.10 (1/|f_r|)(I - f_hat f_hat') f_r_dot": worst[1],
            "hat norm on the force rate (1/|f_r_hat|)(I - f_hat f_hat') f_r_dot, as (6.6) substitutes (6.5)": worst[2],
        }),
    )
}

pub(super) fn with_readings(mut o: Outcome, readings: Value) -> Outcome {
    if let Value::Object(m) = &mut o.evidence {
        m.insert("max_relative_residual_by_reading".into(), readings);
    }
    o
}

/// (6.4): ḟ_r = −K_p ė_p − K_v v̇ with ė_p = v, against the exact rate of f_r (5.4).
pub fn eq_6_4(ctx: &AuditContext) -> Outcome {
    eq_6_4_with(ctx, 1.0)
}

/// (6.4) with the sign of the K_v term given (−1 is the negative control).
pub fn eq_6_4_with(ctx: &AuditContext, kv_sign: f64) -> Outcome {
    flow_identity(ctx, "(6.4)", move |a, _| {
        let g = a.setup.controller.gains;
        let t = &a.flow.tangent;
        let formula = -t.p_dot * g.kp - t.v_dot * (kv_sign * g.kv);
        (v3(&a.flow.f_r_dot), v3(&formula), json!({}))
    })
}

/// The printed right-hand sides of (6.6), line by line, at one point.
pub(super) struct ClosedLoop66 {
    pub(super) m_v_dot: Vector3<f64>,
    pub(super) e_r_dot: Vector3<f64>,
    pub(super) j_omega_dot: Vector3<f64>,
}

pub(super) fn closed_loop_66(a: &At, reading: RateReading, x_sign: f64) -> ClosedLoop66 {
    let c = &a.setup.controller;
    let g = c.gains;
    let m = c.plant.mass;
    let s = &a.state;
    let f_r = a.flow.terms.f_r;
    let e_p = s.p - a.setup.reference.position;
    let e_r = attitude_error(&s.r, &a.flow.terms.r_d);
    let fc = s.r * c.d_star;
    let x = fc * fc.dot(&f_r) - f_r; // (5.20)
    let tau = s.omega.cross(&(c.plant.inertia * s.omega)) - e_r * g.kr - s.omega * g.kw;
    let spurious = (Matrix3::identity() - fc * fc.transpose()) * s.r * c.f1_f2_pinv * tau;
    let m_v_dot = -e_p * g.kp - s.v * g.kv + x * x_sign + spurious;
    // (6.5), the printed expansion of ḟ_r.
    let f_r_dot = e_p * (g.kv * g.kp / m) + s.v * (g.kv * g.kv / m - g.kp)
        - x * (g.kv / m)
        - spurious * (g.kv / m);
    let fh = f_r.normalize();
    let proj = Matrix3::identity() - fh * fh.transpose();
    let scale = match reading {
        RateReading::D10 => f_r.norm(),
        RateReading::PrintedHats | RateReading::HatNormForceRate => fh.norm(),
    };
    let inner = fh.cross(&(proj * f_r_dot / scale));
    let rt_m = s.r.transpose() * heading_matrix(&fh, &a.heading(), 1.0);
    let e_r_dot = a.flow.c_matrix * (s.omega - rt_m * inner);
    ClosedLoop66 {
        m_v_dot,
        e_r_dot,
        j_omega_dot: -e_r * g.kr - s.omega * g.kw,
    }
}

/// (6.6): the closed loop with ω_d from (6.3) and ḟ_r from (6.5), against the exact flow.
pub fn eq_6_6(ctx: &AuditContext) -> Outcome {
    eq_6_6_with(ctx, RateReading::PrintedHats, 1.0)
}

/// (6.6) under a reading of the 1/‖f̂_r‖ factor, with the sign of X given (negative control).
pub fn eq_6_6_with(ctx: &AuditContext, reading: RateReading, x_sign: f64) -> Outcome {
    let mut worst_d10 = 0.0f64;
    let mut worst_lines = [0.0f64; 3];
    let o = flow_identity(ctx, "(6.6)", |a, _| {
        let printed = closed_loop_66(a, reading, x_sign);
        let d10 = closed_loop_66(a, RateReading::D10, x_sign);
        let c = &a.setup.controller;
        let t = &a.flow.tangent;
        let exact_mv = t.v_dot * c.plant.mass;
        let exact_jw = c.plant.inertia * t.omega_dot;
        let exact_er = a.flow.e_r_dot;
        worst_lines[0] = worst_lines[0].max(rel(exact_mv.as_slice(), printed.m_v_dot.as_slice()));
        worst_lines[1] = worst_lines[1].max(rel(exact_er.as_slice(), printed.e_r_dot.as_slice()));
        worst_lines[2] =
            worst_lines[2].max(rel(exact_jw.as_slice(), printed.j_omega_dot.as_slice()));
        worst_d10 = worst_d10.max(rel(exact_er.as_slice(), d10.e_r_dot.as_slice()));
        let mut lhs = v3(&t.p_dot);
        lhs.extend(v3(&exact_mv));
        lhs.extend(v3(&exact_er));
        lhs.extend(v3(&exact_jw));
        let mut rhs = v3(&a.state.v);
        rhs.extend(v3(&printed.m_v_dot));
        rhs.extend(v3(&printed.e_r_dot));
        rhs.extend(v3(&printed.j_omega_dot));
        (
            lhs,
            rhs,
            json!({
                "e_R_dot_exact": vec_json(&exact_er), "e_R_dot_printed": vec_json(&printed.e_r_dot),
                "e_R_dot_with_1_over_norm_f_r": vec_json(&d10.e_r_dot), "f_r_norm": a.flow.terms.f_r.norm(),
            }),
        )
    });
    let tol = ctx.tolerance;
    let mut o = with_readings(
        o,
        json!({
            "line m vdot": worst_lines[0], "line e_R dot (as checked)": worst_lines[1], "line J wdot": worst_lines[2],
            "line e_R dot with 1/|f_r| (D.10) instead of the printed 1/|f_r_hat| = 1": worst_d10,
        }),
    );
    if o.verdict == Verdict::Violated
        && reading == RateReading::PrintedHats
        && worst_d10 <= tol
        && worst_lines[0] <= tol
        && worst_lines[2] <= tol
    {
        o = o.annotate("only the e_R-dot line fails: it substitutes the force rate (6.5) where (6.3) has the unit vector's rate, keeping 1/‖f̂_r‖ = 1, so its ω_d is ‖f_r‖ times too large; with 1/‖f_r‖ (D.10) every line matches the exact flow");
    }
    o
}

/// Sec 6.1 origin-equilibrium: the origin (e_p, v, e_R, ω) = 0 is an equilibrium of (6.6): the closed-loop field
/// vanishes there, for several reference positions and headings (by `linearize`'s residual and by
/// evaluating the plant under the law directly).
pub fn sec_6_1_origin_equilibrium(ctx: &AuditContext) -> Outcome {
    sec_6_1_origin_equilibrium_with(ctx, Vector3::zeros())
}

/// The same with the attitude offset ξ from R_d (a nonzero offset is the negative control).
pub fn sec_6_1_origin_equilibrium_with(ctx: &AuditContext, offset: Vector3<f64>) -> Outcome {
    let base = setup_or_return!(ctx);
    let mut rng = ctx.rng("Sec 6.1 origin-equilibrium");
    let c = &base.controller;
    let n = 8usize;
    let (mut worst, mut worst_point) = (0.0f64, Value::Null);
    let mut linearize_worst = 0.0f64;
    for k in 0..n {
        let (position, heading) = match k {
            0 => (Vector3::zeros(), Vector3::x()),
            1 => (Vector3::new(1.0, 2.0, 3.0), Vector3::y()),
            _ => {
                let h = loop {
                    let h = unit_vector(&mut rng);
                    if h.z.abs() < 0.95 {
                        break h;
                    }
                };
                (vector(&mut rng, 5.0), h)
            }
        };
        let reference = Reference { position, heading };
        let lin = linearize(c, &reference);
        linearize_worst = linearize_worst.max(lin.residual_at_origin);
        let mut flags = ControlFlags::default();
        let (_, r_d) = c.desired_attitude(
            &State::at_rest(position, Matrix3::identity()),
            &reference,
            &mut flags,
        );
        let s = State::at_rest(position, r_d * exp_so3(&offset));
        let t = c.plant.derivative(&s, &c.control(&s, &reference));
        let field = [t.p_dot.norm(), t.v_dot.norm(), t.omega_dot.norm()];
        let r = field
            .iter()
            .fold(0.0f64, |m, x| m.max(*x))
            .max(if offset == Vector3::zeros() {
                lin.residual_at_origin
            } else {
                0.0
            });
        if r > worst {
            worst = r;
            worst_point = json!({ "reference_position": vec_json(&position), "heading_r1": vec_json(&heading), "state": state_json(&s), "v_dot": vec_json(&t.v_dot), "omega_dot": vec_json(&t.omega_dot), "e_R": vec_json(&attitude_error(&s.r, &r_d)), "Psi": attitude_error_function(&s.r, &r_d) });
        }
    }
    let tol = ctx.tolerance * base.weight().max(1.0);
    let evidence = json!({
        "references": n, "sampler": "p_r in {0, (1,2,3), N(0, 25 I)}, heading in {e1, e2, uniform with |r1_z| < 0.95}",
        "max_field_norm_at_origin": worst, "max_linearize_residual_at_origin": linearize_worst,
        "tolerance_absolute": tol, "attitude_offset": vec_json(&offset),
    });
    if worst <= tol {
        Outcome::verified(
            format!(
                "the closed-loop field vanishes at (e_p, v, e_R, ω) = 0 for all {n} references (|ẋ| ≤ {worst:.1e}, model::linearization residual ≤ {linearize_worst:.1e})"
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!("the field does not vanish: |ẋ| = {worst:.3e}"),
            evidence,
            worst_point,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(120)
    }

    /// (6.3), (6.4), (6.6) under the other readings of the rate term and with wrong signs (the verdicts
    /// of the real checks are pinned once, by tests/reviewed_verdicts.tsv and the audit snapshots).
    #[test]
    fn ch6_rates_readings_and_negative_controls() {
        let c = ctx();
        assert_eq!(eq_6_3_with(&c, RateReading::D10).verdict, Verdict::Verified);
        assert_eq!(
            eq_6_3_with(&c, RateReading::HatNormForceRate).verdict,
            Verdict::Violated
        );
        assert_eq!(eq_6_4_with(&c, -1.0).verdict, Verdict::Violated);
        let printed = eq_6_6(&c);
        assert!(
            printed.summary.contains("only the e_R-dot line fails"),
            "{}",
            printed.summary
        );
        assert_eq!(
            eq_6_6_with(&c, RateReading::D10, 1.0).verdict,
            Verdict::Verified
        );
        assert_eq!(
            eq_6_6_with(&c, RateReading::D10, -1.0).verdict,
            Verdict::Violated
        );
    }

    #[test]
    fn an_offset_origin_is_not_an_equilibrium() {
        let off = sec_6_1_origin_equilibrium_with(&ctx(), Vector3::new(0.05, 0.0, 0.0));
        assert_eq!(off.verdict, Verdict::Violated);
    }
}
