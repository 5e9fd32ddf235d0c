//! App. D: the rates of f̂_r, R_w and ω_d in components, (D.1)–(D.7) and Remark 5.

use super::*;

// ---- App. D --------------------------------------------------------------------------------

/// (D.1): with R_b constant, ω_d = S⁻¹(R_bᵀR_wᵀṘ_wR_b) equals the exact S⁻¹(R_dᵀṘ_d), and the
/// argument is skew-symmetric.
pub fn eq_d_1(ctx: &AuditContext) -> Outcome {
    flow_identity(ctx, "(D.1)", |a, _| {
        let rb = a.setup.controller.r_b;
        let m = rb.transpose() * a.r_w.transpose() * a.r_w_dot * rb;
        let skew_defect = (m + m.transpose()).norm();
        let rd_defect = (a.r_w * rb - a.flow.terms.r_d).norm();
        let mut lhs = v3(&vee(&m));
        lhs.extend([skew_defect, rd_defect]);
        let mut rhs = v3(&a.flow.omega_d);
        rhs.extend([0.0, 0.0]);
        (
            lhs,
            rhs,
            json!({ "skew_defect": skew_defect, "R_d_minus_R_w_R_b": rd_defect }),
        )
    })
}

/// (D.2): ω_w := S⁻¹(Ṙ_wR_wᵀ) satisfies Ṙ_w = S(ω_w)R_w, and ω_d = R_dᵀω_w.
pub fn eq_d_2(ctx: &AuditContext) -> Outcome {
    flow_identity(ctx, "(D.2)", |a, _| {
        let ww = vee(&(a.r_w_dot * a.r_w.transpose()));
        let mut lhs = v3(&(a.flow.terms.r_d.transpose() * ww));
        lhs.extend(a.r_w_dot.iter().copied());
        let mut rhs = v3(&a.flow.omega_d);
        rhs.extend((skew(&ww) * a.r_w).iter().copied());
        (lhs, rhs, json!({ "omega_w": vec_json(&ww) }))
    })
}

/// (D.3): ẇ_i = ω_w × w_i for the three columns of R_w.
pub fn eq_d_3(ctx: &AuditContext) -> Outcome {
    flow_identity(ctx, "(D.3)", |a, _| {
        let ww = vee(&(a.r_w_dot * a.r_w.transpose()));
        let (mut lhs, mut rhs) = (Vec::new(), Vec::new());
        for i in 0..3 {
            lhs.extend(v3(&a.r_w_dot.column(i).into_owned()));
            rhs.extend(v3(&ww.cross(&a.r_w.column(i).into_owned())));
        }
        (lhs, rhs, json!({ "omega_w": vec_json(&ww) }))
    })
}

/// (D.5): ω_w = [I + (r̂1ᵀw3/‖w3 × r̂1‖²) w3 r̂1ᵀ](w3 × ẇ3).
pub fn eq_d_5(ctx: &AuditContext) -> Outcome {
    eq_d_5_with(ctx, 1.0)
}

/// (D.5) with the sign of the bracket term given (−1 and 0 are the negative controls).
pub fn eq_d_5_with(ctx: &AuditContext, sign: f64) -> Outcome {
    flow_identity(ctx, "(D.5)", move |a, _| {
        let ww = vee(&(a.r_w_dot * a.r_w.transpose()));
        let formula = heading_matrix(&a.w3(), &a.heading(), sign) * a.w3().cross(&a.w3_dot());
        (v3(&ww), v3(&formula), json!({}))
    })
}

/// (D.6): ω_d = R_dᵀ[I + …](w3 × ẇ3) against the exact ω_d; and the model's implementation of
/// (D.6) with ḟ_r from (6.4) (`desired_angular_velocity`) agrees with both.
pub fn eq_d_6(ctx: &AuditContext) -> Outcome {
    eq_d_6_with(ctx, 1.0)
}

/// (D.6) with the sign of the bracket term given.
pub fn eq_d_6_with(ctx: &AuditContext, sign: f64) -> Outcome {
    flow_identity(ctx, "(D.6)", move |a, _| {
        let rd = a.flow.terms.r_d;
        let formula = rd.transpose()
            * heading_matrix(&a.w3(), &a.heading(), sign)
            * a.w3().cross(&a.w3_dot());
        let mut lhs = v3(&a.flow.omega_d);
        lhs.extend(v3(&a.flow.omega_d));
        let mut rhs = v3(&formula);
        rhs.extend(v3(&a.flow.omega_d_formula));
        (
            lhs,
            rhs,
            json!({ "model_desired_angular_velocity": vec_json(&a.flow.omega_d_formula) }),
        )
    })
}

/// How the heading term of (D.7) is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeadingTerm {
    /// As printed: ṙ1ᵀ(w3 × r̂1) w3.
    Printed,
    /// Re-derived: ṙ1ᵀ(w3 × r̂1)/‖w3 × r̂1‖² w3 (from w3ᵀω_w = w2ᵀẇ1 with ẇ2's ṙ1 part).
    Derived,
    /// Dropped (i.e. (D.6) used with a moving heading).
    Dropped,
    /// Printed with the sign flipped.
    SignFlipped,
}

impl HeadingTerm {
    fn factor(self, w3: &Vector3<f64>, r1: &Vector3<f64>) -> f64 {
        match self {
            HeadingTerm::Printed => 1.0,
            HeadingTerm::Derived => 1.0 / w3.cross(r1).norm_squared(),
            HeadingTerm::Dropped => 0.0,
            HeadingTerm::SignFlipped => -1.0,
        }
    }
}

/// One point with a moving heading r̂1 + ε ṙ1 (ṙ1 ⊥ r̂1): the exact ω_d and the three formulas.
pub(super) struct MovingHeading {
    pub(super) exact: Vector3<f64>,
    pub(super) constant_heading_part: Vector3<f64>,
    pub(super) r_d: Matrix3<f64>,
    pub(super) w3: Vector3<f64>,
    pub(super) r1: Vector3<f64>,
    pub(super) r1_dot: Vector3<f64>,
}

impl MovingHeading {
    fn new(a: &At, rng: &mut ChaCha8Rng) -> Self {
        let r1 = a.heading();
        let raw = vector(rng, 1.0);
        let r1_dot = raw - r1 * r1.dot(&raw);
        let cd = &a.setup.controller_dual;
        let ds = dual_state(&a.state, &a.flow.tangent);
        let reference = Reference {
            position: a.setup.reference.position.map(Dual64::from),
            heading: dvec(&r1, &r1_dot),
        };
        let mut flags = ControlFlags::default();
        let (_, rd) = cd.desired_attitude(&ds, &reference, &mut flags);
        let (rd_re, rd_dot) = (re_m(&rd), eps_m(&rd));
        let w3 = a.w3();
        MovingHeading {
            exact: vee(&(rd_re.transpose() * rd_dot)),
            constant_heading_part: heading_matrix(&w3, &r1, 1.0) * w3.cross(&a.w3_dot()),
            r_d: rd_re,
            w3,
            r1,
            r1_dot,
        }
    }

    fn formula(&self, term: HeadingTerm) -> Vector3<f64> {
        let extra = self.r1_dot.dot(&self.w3.cross(&self.r1)) * term.factor(&self.w3, &self.r1);
        self.r_d.transpose() * (self.constant_heading_part + self.w3 * extra)
    }
}

/// (D.7): ω_d for a time-varying heading (with Remark 5), printed term ṙ1ᵀ(w3 × r̂1) w3.
pub fn eq_d_7(ctx: &AuditContext) -> Outcome {
    eq_d_7_with(ctx, "(D.7)", HeadingTerm::Printed)
}

/// Remark 5: a time-varying heading gives ω_d of (D.7); the same computation as (D.7).
pub fn remark_5(ctx: &AuditContext) -> Outcome {
    eq_d_7_with(ctx, "Remark 5", HeadingTerm::Printed)
}

/// (D.7) with the heading term written as `term`; the evidence always shows all four forms.
pub fn eq_d_7_with(ctx: &AuditContext, salt: &str, term: HeadingTerm) -> Outcome {
    let base = setup_or_return!(ctx);
    let mut rng = ctx.rng(salt);
    let n = ctx.budget.max(1);
    let forms = [
        HeadingTerm::Printed,
        HeadingTerm::Derived,
        HeadingTerm::Dropped,
        HeadingTerm::SignFlipped,
    ];
    let mut worst = [0.0f64; 4];
    let mut worst_point: Option<(f64, Value)> = None;
    for k in 0..n {
        let a = draw(&base, &mut rng, k);
        let mh = MovingHeading::new(&a, &mut rng);
        for (i, f) in forms.iter().enumerate() {
            worst[i] = worst[i].max(rel(mh.exact.as_slice(), mh.formula(*f).as_slice()));
        }
        let r = rel(mh.exact.as_slice(), mh.formula(term).as_slice());
        if worst_point.as_ref().is_none_or(|w| r > w.0) {
            let mut p = a.json();
            p["heading_rate_r1_dot"] = vec_json(&mh.r1_dot);
            p["omega_d_exact"] = vec_json(&mh.exact);
            p["omega_d_checked_form"] = vec_json(&mh.formula(term));
            p["omega_d_printed_D7"] = vec_json(&mh.formula(HeadingTerm::Printed));
            p["omega_d_rederived"] = vec_json(&mh.formula(HeadingTerm::Derived));
            p["norm_w3_cross_r1_squared"] = json!(mh.w3.cross(&mh.r1).norm_squared());
            worst_point = Some((r, p));
        }
    }
    let tol = ctx.tolerance;
    let evidence = json!({
        "samples": n, "sampler": format!("{SAMPLER}; heading rate r1_dot = P_perp(r1) N(0, I), heading differentiated as a dual number r1 + eps r1_dot"),
        "tolerance": tol, "seed": ctx.seed,
        "max_relative_residual": {
            "printed_D7_term r1dot'(w3 x r1) w3": worst[0],
            "rederived_term r1dot'(w3 x r1)/|w3 x r1|^2 w3": worst[1],
            "D6_without_heading_term": worst[2],
            "printed_term_sign_flipped": worst[3],
        },
        "derivation": "w3'omega_w = w2'w1dot = -w1'w2dot; the r1dot part of w2dot = (I - w2 w2')(w3 x r1dot)/|w3 x r1| contributes -(w1'(w3 x r1dot))/|w3 x r1| = r1dot'w2/|w3 x r1| = r1dot'(w3 x r1)/|w3 x r1|^2",
    });
    let (r, point) = worst_point.unwrap_or((f64::INFINITY, Value::Null));
    if r <= tol {
        Outcome::verified(
            format!(
                "matches the exact ω_d (dual numbers, moving heading) at all {n} points to relative {tol:e}; worst {r:.1e}"
            ),
            evidence,
        )
    } else {
        let note = if term == HeadingTerm::Printed && worst[1] <= tol {
            format!(
                "the printed heading term ṙ1ᵀ(w3 × r̂1) w3 lacks the factor 1/‖w3 × r̂1‖²; with it the formula matches the exact ω_d at all {n} points (worst {:.1e}); the two agree only where r̂1 ⊥ f̂_r",
                worst[1]
            )
        } else {
            "the checked form does not give the exact ω_d".to_string()
        };
        Outcome::violated(
            format!("relative residual {r:.3e} > {tol:e} against the exact ω_d; {note}"),
            evidence,
            point,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(120)
    }

    /// (D.5), (D.6) with the bracket term's sign flipped or dropped are flagged (the verdicts of the
    /// real checks are pinned once, by tests/reviewed_verdicts.tsv and the audit snapshots).
    #[test]
    fn app_d_negative_controls_fail() {
        let c = ctx();
        for sign in [-1.0, 0.0] {
            assert_eq!(
                eq_d_5_with(&c, sign).verdict,
                Verdict::Violated,
                "(D.5) sign {sign}"
            );
            assert_eq!(
                eq_d_6_with(&c, sign).verdict,
                Verdict::Violated,
                "(D.6) sign {sign}"
            );
        }
    }

    #[test]
    fn d7_printed_term_lacks_the_normalisation_and_the_rederived_one_matches() {
        let c = ctx();
        let printed = eq_d_7(&c);
        assert!(
            printed.summary.contains("lacks the factor"),
            "{}",
            printed.summary
        );
        assert_eq!(
            eq_d_7_with(&c, "(D.7)", HeadingTerm::Derived).verdict,
            Verdict::Verified
        );
        assert_eq!(
            eq_d_7_with(&c, "(D.7)", HeadingTerm::Dropped).verdict,
            Verdict::Violated
        );
        assert_eq!(
            eq_d_7_with(&c, "(D.7)", HeadingTerm::SignFlipped).verdict,
            Verdict::Violated
        );
    }

    #[test]
    fn counterexample_of_d7_reproduces() {
        let c = ctx();
        let o = eq_d_7(&c);
        let cx = o.counterexample.expect("violated");
        let exact: Vec<f64> = serde_json::from_value(cx["omega_d_exact"].clone()).unwrap();
        let printed: Vec<f64> = serde_json::from_value(cx["omega_d_printed_D7"].clone()).unwrap();
        let derived: Vec<f64> = serde_json::from_value(cx["omega_d_rederived"].clone()).unwrap();
        assert!(rel(&exact, &printed) > 1e-6);
        assert!(rel(&exact, &derived) < 1e-9);
    }
}
