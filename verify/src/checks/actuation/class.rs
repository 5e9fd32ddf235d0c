//! Ch. 5's premises on the platform: the class of Sec. 5.1 and the feasibility of u_r near the
//! equilibrium (Sec. 5.3.3).

use super::*;

// ---------------------------------------------------------------------------------------------
// Ch. 5
// ---------------------------------------------------------------------------------------------

/// Sec 5.1 platform-class: the class n ≥ 4, rank F2 = 3, rank [F1; F2] ≥ 4 — the audited platform is in it.
pub fn sec_5_1_platform_class(ctx: &AuditContext) -> Outcome {
    sec_5_1_platform_class_on(&ctx.platform)
}

/// Sec. 5.1 on a given platform.
pub fn sec_5_1_platform_class_on(p: &Platform) -> Outcome {
    let a = Allocation::new(p);
    let (r2, rf) = (rank(&a.f2, 1e-9), rank(&stack(&a.f1, &a.f2), 1e-9));
    let an = Analysis::of(p);
    let evidence = json!({ "n": p.n(), "rank_F2": r2, "rank_F": rf, "statically_hoverable": an.hover.statically_hoverable,
        "note_class_vs_hover": "the class asks for no sign condition: the (2.3)–(2.4) star hexarotor with one rotor failed is in it (n = 5, rank F2 = 3, rank F ≥ 4) yet loses (4.3), so the class alone does not give the b̂ of Prop 4.2 that (5.2) needs" });
    if p.n() >= 4 && r2 == 3 && rf >= 4 {
        Outcome::verified(
            format!("{}: n = {}, rank F2 = 3, rank F = {rf}", p.name, p.n()),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "{} is outside the class of Sec. 5.1 (n = {}, rank F2 = {r2}, rank F = {rf})",
                p.name,
                p.n()
            ),
            evidence,
            json!({ "rotors": platform_json(p) }),
        )
    }
}

/// Sec 5.3.3 feasible-near-equilibrium: u_r stays feasible near the equilibrium because the hover input is inside 𝒰 (Prop 4.2).
/// At the equilibrium u_r = δ b̂; at states sampled within a small ball around it (‖e_p‖, ‖v‖ ≤ ε m(/s),
/// rotation ≤ ε rad, ‖ω‖ ≤ ε rad/s with ε = 0.01) u_r must stay within the actuator limits.
pub fn sec_5_3_3_feasible_near_equilibrium(ctx: &AuditContext) -> Outcome {
    sec_5_3_3_feasible_near_equilibrium_on(ctx, &ctx.platform, 0.01)
}

/// Sec. 5.3.3 on a given platform and ball radius ε.
pub fn sec_5_3_3_feasible_near_equilibrium_on(
    ctx: &AuditContext,
    p: &Platform,
    eps: f64,
) -> Outcome {
    let a = Allocation::new(p);
    let Some(h) = HoverDirection::default_for(&a) else {
        return Outcome::not_checked(format!(
            "{} has no hover direction (outside Sec. 5.1's class)",
            p.name
        ));
    };
    let ctrl = HoverController::new(p, &a, &h, &ctx.gains);
    let reference = Reference::hover_at(Vector3::zeros());
    // The equilibrium attitude: R with R d⋆ = e3 and the heading of the reference, i.e. R_d at e_p = v = 0.
    let mut flags = Default::default();
    let (_, r_eq) = ctrl.desired_attitude(
        &State::at_rest(Vector3::zeros(), Matrix3::identity()),
        &reference,
        &mut flags,
    );
    let eq_state = State::at_rest(Vector3::zeros(), r_eq);
    let u_eq = ctrl.control(&eq_state, &reference);
    let limits: Vec<(f64, f64)> = p.rotors.iter().map(Rotor::input_limits).collect();
    let n = p.n();
    let hover = h.b_hat.clone() * h.hover_scale(p);
    // Margins as fractions of each rotor's range (of its hover input when the range is unlimited).
    let scale: Vec<f64> = (0..n)
        .map(|i| {
            let r = limits[i].1 - limits[i].0;
            if r.is_finite() && r > 0.0 {
                r
            } else {
                hover[i].abs().max(1.0)
            }
        })
        .collect();
    let margin = |u: &model::RotorVector<f64>| {
        (0..n)
            .map(|i| (u[i] - limits[i].0).min(limits[i].1 - u[i]) / scale[i])
            .fold(f64::INFINITY, f64::min)
    };
    let eq_residual = (0..n)
        .map(|i| (u_eq[i] - hover[i]).abs())
        .fold(0.0, f64::max)
        / hover.norm();
    let m_eq = margin(&u_eq);
    let mut rng = ctx.rng("Sec 5.3.3 feasible-near-equilibrium");
    let samples = ctx.budget.max(1);
    let (mut worst, mut worst_point) = (f64::INFINITY, Value::Null);
    for _ in 0..samples {
        let e_p = unit_vector(&mut rng) * (eps * rng.random::<f64>());
        let v = unit_vector(&mut rng) * (eps * rng.random::<f64>());
        let w = unit_vector(&mut rng) * (eps * rng.random::<f64>());
        let angle = eps * rng.random::<f64>();
        let r = rotation_by(&mut rng, angle).into_inner() * r_eq;
        let s = State {
            p: e_p,
            v,
            r,
            omega: w,
        };
        let m = margin(&ctrl.control(&s, &reference));
        if m < worst {
            worst = m;
            worst_point =
                json!({ "e_p": vec_json(&e_p), "v": vec_json(&v), "omega": vec_json(&w) });
        }
    }
    let evidence = json!({ "platform": p.name, "epsilon": eps, "samples": samples, "sampler": "e_p, v, ω uniform in radius ε balls, R = rotation by U[0, ε] about a random axis times R_eq",
        "equilibrium_margin": m_eq, "u_r_at_equilibrium_minus_hover_input": eq_residual, "min_margin_near_equilibrium": worst, "gains": [ctx.gains.kp, ctx.gains.kv, ctx.gains.kr, ctx.gains.kw] });
    if eq_residual > 1e-9 {
        return Outcome::violated(
            "u_r at the equilibrium is not the hover input δ b̂",
            evidence.clone(),
            evidence,
        );
    }
    if worst < 0.0 {
        return Outcome::violated(
            format!(
                "u_r leaves the actuator limits within ε = {eps} of the equilibrium (margin {worst:.3e})"
            ),
            evidence,
            worst_point,
        );
    }
    Outcome::holds_on_samples(
        format!(
            "{}: u_r = δ b̂ at the equilibrium (margin {m_eq:.3}); at all {samples} states within ε = {eps} it stays within the limits (smallest margin {worst:.3})",
            p.name
        ),
        evidence,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(120)
    }

    /// The equilibrium margin is the smallest distance of the hover input δ b̂ to a limit, as a fraction of
    /// that rotor's input range (recomputed here from the platform's limits).
    #[test]
    fn equilibrium_margin_is_a_fraction_of_each_rotor_range() {
        let c = ctx();
        let p = &c.platform;
        let a = Allocation::new(p);
        let h = HoverDirection::default_for(&a).unwrap();
        let expected = range_margin(p, &(h.b_hat.clone() * h.hover_scale(p)));
        let o = sec_5_3_3_feasible_near_equilibrium(&c);
        let got = o.evidence["equilibrium_margin"].as_f64().unwrap();
        assert!((got - expected).abs() < 1e-9, "{got} vs {expected}");
    }
}
