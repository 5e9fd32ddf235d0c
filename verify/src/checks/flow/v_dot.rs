//! Sec. 6.2: the rate of V along the closed loop, (6.18)–(6.22).

use super::*;

// ---- Sec. 6.2: V̇ --------------------------------------------------------------------------

/// V = V1 + V2 of (6.15)–(6.17) at a state.
pub(super) fn lyapunov_v(a: &At, s: &State<f64>) -> f64 {
    let c = &a.setup.controller;
    let t = c.evaluate(s, &a.setup.reference, None);
    lyapunov_v1(c.plant.mass, c.gains.kp, a.setup.c1, &t.e_p, &s.v)
        + lyapunov_v2(
            &c.plant.inertia,
            c.gains.kr,
            a.setup.c2,
            t.psi,
            &t.e_r,
            &s.omega,
        )
}

/// Relative tolerance of the finite-difference comparison in (6.18) (Richardson, O(h⁴) error).
pub(super) const FD_TOL: f64 = 1e-6;

/// (6.18): V̇ = V̇1 + V̇2 along the closed loop: the exact rates (dual numbers) against a central
/// difference of V along RKMK4 steps of ±h of the actual closed loop (Richardson-extrapolated).
pub fn eq_6_18(ctx: &AuditContext) -> Outcome {
    eq_6_18_with(ctx, 1.0)
}

/// (6.18) with the sign of V̇2 given (−1 is the negative control).
pub fn eq_6_18_with(ctx: &AuditContext, v2_sign: f64) -> Outcome {
    let mut o = flow_identity_tol(ctx, "(6.18)", ctx.tolerance.max(FD_TOL), move |a, _| {
        let c = a.setup.controller;
        let reference = a.setup.reference;
        let field = |x: &State<f64>| c.plant.derivative(x, &c.control(x, &reference));
        let h = 1e-3;
        let central = |h: f64| {
            let fwd = rkmk4_step(&a.state, h, field);
            let back = rkmk4_step(&a.state, -h, field);
            (lyapunov_v(a, &fwd) - lyapunov_v(a, &back)) / (2.0 * h)
        };
        // Richardson: the O(h²) terms of the central difference cancel.
        let fd = (4.0 * central(h / 2.0) - central(h)) / 3.0;
        let sum = a.flow.v1_dot + v2_sign * a.flow.v2_dot;
        (
            vec![sum],
            vec![fd],
            json!({ "V1dot": a.flow.v1_dot, "V2dot": a.flow.v2_dot, "central_difference": fd, "h": h }),
        )
    });
    if let Value::Object(m) = &mut o.evidence {
        m.insert("method".into(), json!("exact V1dot + V2dot (dual numbers) vs the Richardson-extrapolated central difference of V(s(t)) (steps h = 1e-3 and h/2), s(t) by model::integrator::rkmk4_step of the closed loop"));
    }
    o
}

/// (6.19): V̇1 = m vᵀv̇ + k_p e_pᵀv + c1 e_pᵀv̇ + c1‖v‖², against the exact V̇1.
pub fn eq_6_19(ctx: &AuditContext) -> Outcome {
    eq_6_19_with(ctx, true)
}

/// (6.19), with or without the c1‖v‖² term (dropping it is the negative control).
pub fn eq_6_19_with(ctx: &AuditContext, keep_c1_v2: bool) -> Outcome {
    flow_identity(ctx, "(6.19)", move |a, _| {
        let c = &a.setup.controller;
        let (v, vd) = (a.state.v, a.flow.tangent.v_dot);
        let e_p = a.state.p - a.setup.reference.position;
        let c1 = a.setup.c1;
        let last = if keep_c1_v2 {
            c1 * v.norm_squared()
        } else {
            0.0
        };
        let formula =
            c.plant.mass * v.dot(&vd) + c.gains.kp * e_p.dot(&v) + c1 * e_p.dot(&vd) + last;
        (vec![a.flow.v1_dot], vec![formula], json!({ "c1": c1 }))
    })
}

/// (6.21) from the vectors: −(k_v − c1)‖v‖² − c1(k_p/m)‖e_p‖² − c1(k_v/m)e_pᵀv
/// + ((c1/m)e_p + v)ᵀP⋆⊥RF1F2†[(S(ω)J − k_ωI)ω − k_R e_R] + x_sign ((c1/m)e_p + v)ᵀX.
pub(super) fn expansion_6_21(a: &At, x_sign: f64) -> f64 {
    let c = &a.setup.controller;
    let g = c.gains;
    let m = c.plant.mass;
    let s = &a.state;
    let c1 = a.setup.c1;
    let e_p = s.p - a.setup.reference.position;
    let r_d = a.flow.terms.r_d;
    let e_r = attitude_error(&s.r, &r_d);
    let fc = s.r * c.d_star;
    let f_r = a.flow.terms.f_r;
    let x = fc * fc.dot(&f_r) - f_r;
    let p_perp = Matrix3::identity() - fc * fc.transpose();
    let spur = p_perp
        * s.r
        * c.f1_f2_pinv
        * ((skew(&s.omega) * c.plant.inertia - Matrix3::identity() * g.kw) * s.omega - e_r * g.kr);
    let w = e_p * (c1 / m) + s.v;
    -(g.kv - c1) * s.v.norm_squared()
        - c1 * g.kp / m * e_p.norm_squared()
        - c1 * g.kv / m * e_p.dot(&s.v)
        + w.dot(&spur)
        + x_sign * w.dot(&x)
}

/// (6.21): the expansion of V̇1 after substituting (6.2), against the exact V̇1.
pub fn eq_6_21(ctx: &AuditContext) -> Outcome {
    eq_6_21_with(ctx, 1.0)
}

/// (6.21) with the sign of the X term given (−1 is the negative control).
pub fn eq_6_21_with(ctx: &AuditContext, x_sign: f64) -> Outcome {
    flow_identity(ctx, "(6.21)", move |a, _| {
        (
            vec![a.flow.v1_dot],
            vec![expansion_6_21(a, x_sign)],
            json!({ "c1": a.setup.c1 }),
        )
    })
}

/// (6.22): V̇2 = −k_ω‖ω‖² + c2ωᵀCω − c2k_R e_RᵀJ⁻¹e_R − c2k_ω e_RᵀJ⁻¹ω − c2ωᵀCRᵀR_dω_d
/// − k_R e_RᵀRᵀR_dω_d, with the exact ω_d, against the exact V̇2.
pub fn eq_6_22(ctx: &AuditContext) -> Outcome {
    eq_6_22_with(ctx, true)
}

/// (6.22), with or without its last term (dropping it is the negative control).
pub fn eq_6_22_with(ctx: &AuditContext, keep_last: bool) -> Outcome {
    flow_identity(ctx, "(6.22)", move |a, _| {
        let c = &a.setup.controller;
        let g = c.gains;
        let c2 = a.setup.c2;
        let s = &a.state;
        let r_d = a.flow.terms.r_d;
        let e_r = attitude_error(&s.r, &r_d);
        let cm = a.flow.c_matrix;
        let jinv = c.plant.inertia_inv;
        let w = s.omega;
        let ff = s.r.transpose() * r_d * a.flow.omega_d;
        let last = if keep_last { -g.kr * e_r.dot(&ff) } else { 0.0 };
        let formula = -g.kw * w.norm_squared() + c2 * w.dot(&(cm * w))
            - c2 * g.kr * e_r.dot(&(jinv * e_r))
            - c2 * g.kw * e_r.dot(&(jinv * w))
            - c2 * w.dot(&(cm * ff))
            + last;
        (vec![a.flow.v2_dot], vec![formula], json!({ "c2": c2 }))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(120)
    }

    /// (6.18)–(6.22) with a sign flipped or a term dropped are flagged (the verdicts of the real
    /// checks are pinned once, by tests/reviewed_verdicts.tsv and the audit snapshots).
    #[test]
    fn lyapunov_rate_negative_controls() {
        let c = ctx();
        assert_eq!(eq_6_18_with(&c, -1.0).verdict, Verdict::Violated);
        assert_eq!(eq_6_19_with(&c, false).verdict, Verdict::Violated);
        assert_eq!(eq_6_21_with(&c, -1.0).verdict, Verdict::Violated);
        assert_eq!(eq_6_22_with(&c, false).verdict, Verdict::Violated);
    }
}
