//! V = V1 + V2 (6.15)–(6.17): the bounds code against the printed formula.

use super::*;

// ---- V (6.15)–(6.17) ---------------------------------------------------------------------------

/// One error state with an inertia, for V.
pub(super) struct State {
    pub(super) ep: Vector3<f64>,
    pub(super) v: Vector3<f64>,
    pub(super) r: Matrix3<f64>,
    pub(super) rd: Matrix3<f64>,
    pub(super) w: Vector3<f64>,
    pub(super) c1: f64,
    pub(super) c2: f64,
}

impl State {
    fn draw(ctx: &AuditContext, rng: &mut ChaCha8Rng) -> State {
        let rd = rotation(rng).into_inner();
        let (jmin, _) = ctx.inertia_extremes();
        State {
            ep: vector(rng, 1.0),
            v: vector(rng, 1.0),
            r: rd * rotation_up_to(rng, angle_for_psi(ctx.params.psi)).into_inner(),
            rd,
            w: vector(rng, 1.0),
            c1: 2.0 * (ctx.platform.mass * ctx.gains.kp).sqrt() * rng.random::<f64>(),
            c2: 2.0 * (jmin * ctx.gains.kr).sqrt() * rng.random::<f64>(),
        }
    }

    fn json(&self) -> Value {
        use crate::checks::sample::{mat_json, vec_json};
        json!({
            "e_p": vec_json(&self.ep), "v": vec_json(&self.v), "R": mat_json(&self.r),
            "R_d": mat_json(&self.rd), "omega": vec_json(&self.w), "c1": self.c1, "c2": self.c2,
        })
    }
}

pub(super) const STATE: &str = "e_p, v, ω ~ N(0, I3); R_d Haar, R_dᵀR by an angle with Ψ ≤ ψ; c1 ~ U[0, 2√(m k_p)), c2 ~ U[0, 2√(λ_min(J) k_R)); the audited m, J, gains";

/// V1 (6.16), typed from the text.
pub(super) fn v1_printed(m: f64, kp: f64, st: &State) -> f64 {
    0.5 * m * st.v.norm_squared() + 0.5 * kp * st.ep.norm_squared() + st.c1 * st.ep.dot(&st.v)
}

/// V2 (6.17), typed from the text (Ψ = ½ tr(I − R_dᵀR), e_R = ½ vee(R_dᵀR − RᵀR_d)).
pub(super) fn v2_printed(j: &Matrix3<f64>, kr: f64, st: &State) -> f64 {
    0.5 * st.w.dot(&(j * st.w))
        + kr * psi(&st.r, &st.rd)
        + st.c2 * attitude_error(&st.r, &st.rd).dot(&st.w)
}

pub(super) fn v1_code(ctx: &AuditContext, st: &State) -> f64 {
    fuzz::flow::lyapunov_v1(ctx.platform.mass, ctx.gains.kp, st.c1, &st.ep, &st.v)
}

pub(super) fn v2_code(ctx: &AuditContext, st: &State) -> f64 {
    fuzz::flow::lyapunov_v2(
        &ctx.platform.inertia,
        ctx.gains.kr,
        st.c2,
        model::controller::attitude_error_function(&st.r, &st.rd),
        &model::controller::attitude_error(&st.r, &st.rd),
        &st.w,
    )
}

/// (6.16): the V1 the fuzzer differentiates equals the printed V1.
pub fn eq_6_16(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_6_16_with(ctx, v1_printed).as_conformance()
}

/// (6.16) against a supplied V1 (the negative control drops a ½).
pub(super) fn eq_6_16_with(ctx: &AuditContext, printed: fn(f64, f64, &State) -> f64) -> Outcome {
    identity_on_samples(ctx, "(6.16)", STATE, |rng| {
        let st = State::draw(ctx, rng);
        let (a, b) = (
            v1_code(ctx, &st),
            printed(ctx.platform.mass, ctx.gains.kp, &st),
        );
        (rel(&[a], &[b]), st.json())
    })
}

/// (6.17): the V2 the fuzzer differentiates (model's Ψ, e_R) equals the printed V2.
pub fn eq_6_17(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_6_17_with(ctx, v2_printed).as_conformance()
}

/// (6.17) against a supplied V2 (the negative control flips the cross term).
pub(super) fn eq_6_17_with(
    ctx: &AuditContext,
    printed: fn(&Matrix3<f64>, f64, &State) -> f64,
) -> Outcome {
    identity_on_samples(ctx, "(6.17)", STATE, |rng| {
        let st = State::draw(ctx, rng);
        let (a, b) = (
            v2_code(ctx, &st),
            printed(&ctx.platform.inertia, ctx.gains.kr, &st),
        );
        (rel(&[a], &[b]), st.json())
    })
}

/// (6.15): V = V1 + V2, and its (6.57) bounds in the bounds crate bracket it (with the audited
/// multipliers drawn on both sides of (E.1)/(E.3) the bracket needs M11, M21 ≻ 0 only for the
/// lower side; here only the identity is claimed).
pub fn eq_6_15(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    identity_on_samples(ctx, "(6.15)", STATE, |rng| {
        let st = State::draw(ctx, rng);
        let code = v1_code(ctx, &st) + v2_code(ctx, &st);
        let printed = v1_printed(ctx.platform.mass, ctx.gains.kp, &st)
            + v2_printed(&ctx.platform.inertia, ctx.gains.kr, &st);
        (rel(&[code], &[printed]), st.json())
    })
    .as_conformance()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
    }

    #[test]
    fn wrong_printed_v_is_flagged() {
        // Negative controls of the (6.16), (6.17) conformance checks: a lost ½, a flipped cross term.
        let c = ctx();
        let v1_wrong =
            |m: f64, kp: f64, st: &State| v1_printed(m, kp, st) + 0.5 * kp * st.ep.norm_squared();
        assert_eq!(eq_6_16_with(&c, v1_wrong).verdict, Verdict::Violated);
        let v2_wrong = |j: &Matrix3<f64>, kr: f64, st: &State| {
            v2_printed(j, kr, st) - 2.0 * st.c2 * attitude_error(&st.r, &st.rd).dot(&st.w)
        };
        assert_eq!(eq_6_17_with(&c, v2_wrong).verdict, Verdict::Violated);
    }
}
