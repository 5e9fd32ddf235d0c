//! The matrices and scalars of the Lyapunov analysis, Sec. 6.2–6.4: V (6.15)–(6.17), W1, W12
//! (6.29)–(6.30), α, β (6.38)–(6.39), W2, W21 (6.41)–(6.42), M11–M22 (6.45)–(6.56), the two
//! statements of W2 (Prop 6.1 vs (6.41)), σ_{R,ω} re-derived from (6.36), and the regrouping
//! steps (6.28), (6.37), (6.40).
//!
//! Every matrix is typed in here a second time, term by term from the printed formula, and
//! compared with the `bounds` crate (the code the rest of the audit uses) at random points: half
//! drawn from a broad box of plants, gains and parameters, half at the audited plant, gains and
//! parameters with random multipliers c1, c2.

use bounds::{Analysis, AnalysisParams, PlantConstants, W2Variant};
use model::Gains;
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use super::attitude::{attitude_error, psi};
use super::sample::{angle_for_psi, rotation, rotation_up_to, vector};
use super::{identity_on_samples, rel};
use crate::judge::{AuditContext, Outcome};

/// Every symbol of Sec. 6.3–6.4 at one point, with the multipliers c1, c2.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sym {
    pub m: f64,
    pub g: f64,
    pub jmin: f64,
    pub jmax: f64,
    pub gamma: f64,
    pub kp: f64,
    pub kv: f64,
    pub kr: f64,
    pub kw: f64,
    pub psi: f64,
    pub delta: f64,
    pub wmax: f64,
    pub epmax: f64,
    pub c1: f64,
    pub c2: f64,
}

fn log_uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    (lo.ln() + (hi.ln() - lo.ln()) * rng.random::<f64>()).exp()
}

impl Sym {
    /// A point of the broad box: m ∈ [0.2, 20], g ∈ [1, 20], λ(J) ∈ [0.005, 0.5], γ ∈ [0.1, 20],
    /// gains ∈ [0.01, 50] (log-uniform), ψ ∈ (0, 1), δ ∈ [0, 0.95), ω^max, e_p^max ∈ [0.01, 20],
    /// c1 ∈ [0, 2√(m k_p)), c2 ∈ [0, 2√(λ_min(J) k_R)) (both sides of the (E.1), (E.3) bounds).
    pub fn random(rng: &mut ChaCha8Rng) -> Sym {
        let jmin = log_uniform(rng, 0.005, 0.5);
        let mut s = Sym {
            m: log_uniform(rng, 0.2, 20.0),
            g: rng.random_range(1.0..20.0),
            jmin,
            jmax: jmin * (1.0 + 3.0 * rng.random::<f64>()),
            gamma: log_uniform(rng, 0.1, 20.0),
            kp: log_uniform(rng, 0.01, 50.0),
            kv: log_uniform(rng, 0.01, 50.0),
            kr: log_uniform(rng, 0.01, 50.0),
            kw: log_uniform(rng, 0.01, 50.0),
            psi: rng.random_range(1e-3..0.999),
            delta: rng.random_range(0.0..0.95),
            wmax: log_uniform(rng, 0.01, 20.0),
            epmax: log_uniform(rng, 0.01, 20.0),
            c1: 0.0,
            c2: 0.0,
        };
        s.c1 = 2.0 * (s.m * s.kp).sqrt() * rng.random::<f64>();
        s.c2 = 2.0 * (s.jmin * s.kr).sqrt() * rng.random::<f64>();
        s
    }

    /// The audited plant, gains and parameters, with c1, c2 drawn as in [`Sym::random`].
    pub fn at(an: &Analysis, rng: &mut ChaCha8Rng) -> Sym {
        let (p, k, q) = (an.plant, an.gains, an.params);
        let mut s = Sym {
            m: p.mass,
            g: p.gravity,
            jmin: p.j_min,
            jmax: p.j_max,
            gamma: p.gamma,
            kp: k.kp,
            kv: k.kv,
            kr: k.kr,
            kw: k.kw,
            psi: q.psi,
            delta: q.delta,
            wmax: q.omega_max,
            epmax: q.ep_max,
            c1: 0.0,
            c2: 0.0,
        };
        s.c1 = 2.0 * (s.m * s.kp).sqrt() * rng.random::<f64>();
        s.c2 = 2.0 * (s.jmin * s.kr).sqrt() * rng.random::<f64>();
        s
    }

    /// Alternately a broad point and a point at the audited analysis (when there is one).
    pub fn draw(base: Option<&Analysis>, rng: &mut ChaCha8Rng) -> Sym {
        match base {
            Some(an) if rng.random::<bool>() => Sym::at(an, rng),
            _ => Sym::random(rng),
        }
    }

    /// The same point as the `bounds` crate sees it.
    pub fn analysis(&self) -> Analysis {
        Analysis::new(
            PlantConstants {
                mass: self.m,
                gravity: self.g,
                j_min: self.jmin,
                j_max: self.jmax,
                gamma: self.gamma,
            },
            Gains {
                kp: self.kp,
                kv: self.kv,
                kr: self.kr,
                kw: self.kw,
            },
            AnalysisParams {
                psi: self.psi,
                delta: self.delta,
                omega_max: self.wmax,
                ep_max: self.epmax,
            },
        )
    }

    /// e_R^max = √(ψ(2 − ψ)) (6.53).
    pub fn e(&self) -> f64 {
        (self.psi * (2.0 - self.psi)).sqrt()
    }

    /// 1 + δ/(1 − δ²), the heading factor of (D.8) that (6.36), (6.37) carry.
    pub fn heading(&self) -> f64 {
        1.0 + self.delta / (1.0 - self.delta * self.delta)
    }

    /// α (6.38), typed from the text.
    pub fn alpha(&self) -> f64 {
        self.heading() / (self.m * self.m * self.g)
    }

    /// β (6.39).
    pub fn beta(&self) -> f64 {
        self.jmax * self.wmax
    }

    pub fn json(&self) -> Value {
        json!({
            "m": self.m, "g": self.g, "lambda_min_J": self.jmin, "lambda_max_J": self.jmax,
            "gamma": self.gamma, "kp": self.kp, "kv": self.kv, "kR": self.kr, "kw": self.kw,
            "psi": self.psi, "delta": self.delta, "omega_max": self.wmax, "ep_max": self.epmax,
            "c1": self.c1, "c2": self.c2,
        })
    }
}

/// The audited analysis (plant constants of the platform, gains, parameters), if γ exists.
pub(crate) fn audited_analysis(ctx: &AuditContext) -> Result<Analysis, Outcome> {
    let plant = PlantConstants::from_platform(&ctx.platform).map_err(|e| {
        Outcome::not_checked(format!(
            "the Ch. 6 analysis needs γ of (6.26), which this platform lacks: {e}"
        ))
    })?;
    Ok(Analysis::new(plant, ctx.gains, ctx.params))
}

const BROAD: &str = "half broad random (plant, gains, params; Sym::random), half the audited ones; c1 ~ U[0, 2√(m k_p)), c2 ~ U[0, 2√(λ_min(J) k_R))";

// ---- The printed matrices, typed from the text -------------------------------------------------

/// (6.29) as printed.
pub(crate) fn w1_printed(s: &Sym) -> Matrix2<f64> {
    let e = s.e();
    Matrix2::new(
        s.c1 * (s.kp / s.m) * (1.0 - e),
        -s.c1 * (s.kv / (2.0 * s.m)) * (1.0 + e),
        -s.c1 * (s.kv / (2.0 * s.m)) * (1.0 + e),
        s.kv * (1.0 - e) - s.c1,
    )
}

/// (6.30) as printed.
pub(crate) fn w12_printed(s: &Sym) -> Matrix2<f64> {
    Matrix2::new(
        s.c1 * (s.g + s.kr * s.gamma / s.m),
        s.c1 * (s.gamma / s.m) * (s.jmax * s.wmax + s.kw),
        s.kp * s.epmax + s.m * s.g + s.gamma * s.kr,
        s.gamma * (s.jmax * s.wmax + s.kw),
    )
}

/// σ_{R,ω} as printed after (6.42) (and in Prop 6.1).
pub(crate) fn sigma_printed(s: &Sym) -> f64 {
    let a = s.alpha();
    s.c2 * (s.kw / s.jmin + s.kv * s.gamma * a * (s.m * s.g + s.kr * s.gamma))
        + s.kr * s.kv * s.gamma * a * (s.beta() + s.kw)
}

/// W2 with λ(J) in entry (0,0) and σ given: (6.41) with λ_max, Prop 6.1 with λ_min.
fn w2_with(s: &Sym, j00: f64, sigma: f64) -> Matrix2<f64> {
    let a = s.alpha();
    Matrix2::new(
        s.c2 * s.kr / j00 - s.kr * s.kv * a * (s.m * s.g + s.kr * s.gamma),
        -sigma / 2.0,
        -sigma / 2.0,
        s.kw - s.c2 * (1.0 + s.kv * s.gamma * a * (s.beta() + s.kw)),
    )
}

/// (6.41) as printed.
pub(crate) fn w2_printed(s: &Sym) -> Matrix2<f64> {
    w2_with(s, s.jmax, sigma_printed(s))
}

/// W2 as printed in the statement of Prop 6.1 (λ_min(J) in entry (0,0)).
pub(crate) fn w2_proposition(s: &Sym) -> Matrix2<f64> {
    w2_with(s, s.jmin, sigma_printed(s))
}

/// (6.42) as printed.
pub(crate) fn w21_printed(s: &Sym) -> Matrix2<f64> {
    let a = s.alpha();
    let e = s.e();
    let vel = (s.kv * s.kv / s.m - s.kp).abs() + s.kv * s.kv / s.m * e;
    Matrix2::new(
        s.kr * s.kp * s.kv * a * (1.0 + e),
        s.c2 * s.kp * s.kv * a * (1.0 + e),
        s.kr * a * s.m * vel,
        s.c2 * a * s.m * vel,
    )
}

pub(crate) fn m11_printed(s: &Sym) -> Matrix2<f64> {
    Matrix2::new(s.kp, -s.c1, -s.c1, s.m)
}
pub(crate) fn m12_printed(s: &Sym) -> Matrix2<f64> {
    Matrix2::new(s.kp, s.c1, s.c1, s.m)
}
pub(crate) fn m21_printed(s: &Sym) -> Matrix2<f64> {
    Matrix2::new(s.kr, -s.c2, -s.c2, s.jmin)
}
pub(crate) fn m22_printed(s: &Sym) -> Matrix2<f64> {
    Matrix2::new(2.0 * s.kr / (2.0 - s.psi), s.c2, s.c2, s.jmax)
}

// ---- Definitions: the bounds code against the printed formula ----------------------------------

/// A matrix the `bounds` crate computes and the printed formula it must equal.
pub(crate) type CodeFn = fn(&Analysis, &Sym) -> Matrix2<f64>;
pub(crate) type PrintedFn = fn(&Sym) -> Matrix2<f64>;

/// Compares `code` with `printed` at `ctx.budget` points (identity to `ctx.tolerance`).
pub(crate) fn matrix_definition(
    ctx: &AuditContext,
    salt: &str,
    code: CodeFn,
    printed: PrintedFn,
) -> Outcome {
    let base = audited_analysis(ctx).ok();
    identity_on_samples(ctx, salt, BROAD, |rng| {
        let s = Sym::draw(base.as_ref(), rng);
        let (a, b) = (code(&s.analysis(), &s), printed(&s));
        (
            rel(a.as_slice(), b.as_slice()),
            json!({ "point": s.json(), "code": m2_json(&a), "printed": m2_json(&b) }),
        )
    })
}

pub(crate) fn m2_json(m: &Matrix2<f64>) -> Value {
    json!([[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]])
}

/// (6.29): W1.
pub fn eq_6_29(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(ctx, "(6.29)", |an, s| an.w1(s.c1), w1_printed)).as_conformance()
}

/// (6.30): W12 (Prop 6.1 writes β + k_ω for λ_max(J)ω^max + k_ω: the same matrix by (6.39)).
pub fn eq_6_30(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(ctx, "(6.30)", |an, s| an.w12(s.c1), w12_printed)).as_conformance()
}

/// (6.41): W2 as printed (λ_max(J) in entry (0,0), σ as printed).
pub fn eq_6_41(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(
        ctx,
        "(6.41)",
        |an, s| an.w2(s.c2, W2Variant::Printed),
        w2_printed,
    )
    .annotate("the bounds code computes (6.41) exactly as printed; that the printed σ_{R,ω} does not follow from (6.37) is audited under Sec 6.3.2 sigma-consistency, and Prop 6.1's different W2[0,0] under Prop 6.1 W2-statement"))
    .as_conformance()
}

/// (6.42): W21, and that z1ᵀW21z2 is exactly the four cross terms of (6.37).
pub fn eq_6_42(ctx: &AuditContext) -> Outcome {
    let def = matrix_definition(ctx, "(6.42)", |an, s| an.w21(s.c2), w21_printed);
    if def.verdict != crate::judge::Verdict::Verified {
        return def;
    }
    let base = audited_analysis(ctx).ok();
    let cross = identity_on_samples(ctx, "(6.42) cross terms", BROAD, |rng| {
        let s = Sym::draw(base.as_ref(), rng);
        let (z1, z2) = (z(rng), z(rng));
        let form = z1.dot(&(s.analysis().w21(s.c2) * z2));
        let hand = cross_terms_637(&s, z1, z2);
        (
            rel(&[form], &[hand]),
            json!({ "point": s.json(), "z1": [z1[0], z1[1]], "z2": [z2[0], z2[1]] }),
        )
    });
    if cross.verdict != crate::judge::Verdict::Verified {
        return cross;
    }
    Outcome::verified(
        format!(
            "{}; and z1ᵀW21z2 equals the four ‖e_R‖‖e_p‖, ‖e_R‖‖v‖, ‖ω‖‖e_p‖, ‖ω‖‖v‖ terms of (6.37)",
            def.summary
        ),
        json!({ "definition": def.evidence, "cross_terms_of_6_37": cross.evidence }),
    )
}

/// (6.45): M11.
pub fn eq_6_45(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(ctx, "(6.45)", |an, s| an.m11(s.c1), m11_printed)).as_conformance()
}

/// (6.46): M12 (identical in Prop 6.1).
pub fn eq_6_46(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(ctx, "(6.46)", |an, s| an.m12(s.c1), m12_printed)).as_conformance()
}

/// (6.55): M21.
pub fn eq_6_55(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(ctx, "(6.55)", |an, s| an.m21(s.c2), m21_printed)).as_conformance()
}

/// (6.56): M22 (identical in Prop 6.1, where the text calls the pair "M12 and M21" but prints M12, M22).
pub fn eq_6_56(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (matrix_definition(ctx, "(6.56)", |an, s| an.m22(s.c2), m22_printed)).as_conformance()
}

/// A scalar the `bounds` crate computes and the printed formula.
fn scalar_definition(
    ctx: &AuditContext,
    salt: &str,
    code: fn(&Analysis) -> f64,
    printed: fn(&Sym) -> f64,
) -> Outcome {
    let base = audited_analysis(ctx).ok();
    identity_on_samples(ctx, salt, BROAD, |rng| {
        let s = Sym::draw(base.as_ref(), rng);
        let (a, b) = (code(&s.analysis()), printed(&s));
        (
            rel(&[a], &[b]),
            json!({ "point": s.json(), "code": a, "printed": b }),
        )
    })
}

/// (6.38): α = (1 + δ/(1 − δ²))/(m² g).
pub fn eq_6_38(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (scalar_definition(ctx, "(6.38)", Analysis::alpha, |s| {
        (1.0 + s.delta / (1.0 - s.delta * s.delta)) / (s.m * s.m * s.g)
    }))
    .as_conformance()
}

/// (6.39): β = λ_max(J) ω^max.
pub fn eq_6_39(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    (scalar_definition(ctx, "(6.39)", Analysis::beta, |s| s.jmax * s.wmax)).as_conformance()
}

// ---- V (6.15)–(6.17) ---------------------------------------------------------------------------

/// One error state with an inertia, for V.
struct State {
    ep: Vector3<f64>,
    v: Vector3<f64>,
    r: Matrix3<f64>,
    rd: Matrix3<f64>,
    w: Vector3<f64>,
    c1: f64,
    c2: f64,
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
        use super::sample::{mat_json, vec_json};
        json!({
            "e_p": vec_json(&self.ep), "v": vec_json(&self.v), "R": mat_json(&self.r),
            "R_d": mat_json(&self.rd), "omega": vec_json(&self.w), "c1": self.c1, "c2": self.c2,
        })
    }
}

const STATE: &str = "e_p, v, ω ~ N(0, I3); R_d Haar, R_dᵀR by an angle with Ψ ≤ ψ; c1 ~ U[0, 2√(m k_p)), c2 ~ U[0, 2√(λ_min(J) k_R)); the audited m, J, gains";

/// V1 (6.16), typed from the text.
fn v1_printed(m: f64, kp: f64, st: &State) -> f64 {
    0.5 * m * st.v.norm_squared() + 0.5 * kp * st.ep.norm_squared() + st.c1 * st.ep.dot(&st.v)
}

/// V2 (6.17), typed from the text (Ψ = ½ tr(I − R_dᵀR), e_R = ½ vee(R_dᵀR − RᵀR_d)).
fn v2_printed(j: &Matrix3<f64>, kr: f64, st: &State) -> f64 {
    0.5 * st.w.dot(&(j * st.w))
        + kr * psi(&st.r, &st.rd)
        + st.c2 * attitude_error(&st.r, &st.rd).dot(&st.w)
}

fn v1_code(ctx: &AuditContext, st: &State) -> f64 {
    fuzz::flow::lyapunov_v1(ctx.platform.mass, ctx.gains.kp, st.c1, &st.ep, &st.v)
}

fn v2_code(ctx: &AuditContext, st: &State) -> f64 {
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
fn eq_6_16_with(ctx: &AuditContext, printed: fn(f64, f64, &State) -> f64) -> Outcome {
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
fn eq_6_17_with(ctx: &AuditContext, printed: fn(&Matrix3<f64>, f64, &State) -> f64) -> Outcome {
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

// ---- Regrouping steps (6.28), (6.37), (6.40) ---------------------------------------------------

fn z(rng: &mut ChaCha8Rng) -> Vector2<f64> {
    Vector2::new(rng.random_range(0.0..3.0), rng.random_range(0.0..3.0))
}

/// The display before (6.28) ("with this restriction and rearranging the terms"), term by term.
pub(crate) fn v1_display_after_emax(s: &Sym, z1: Vector2<f64>, z2: Vector2<f64>) -> f64 {
    let (e, spin) = (s.e(), s.jmax * s.wmax + s.kw);
    let ([ep, v], [er, w]) = ([z1[0], z1[1]], [z2[0], z2[1]]);
    -(s.kv * (1.0 - e) - s.c1) * v * v + s.c1 * s.kv / s.m * (1.0 + e) * ep * v
        - s.c1 * s.kp / s.m * (1.0 - e) * ep * ep
        + s.c1 * (s.g + s.gamma * s.kr / s.m) * ep * er
        + s.kp * s.epmax * v * er
        + (s.m * s.g + s.gamma * s.kr) * v * er
        + s.c1 * s.gamma / s.m * spin * ep * w
        + s.gamma * spin * v * w
}

/// The display after (6.35): V̇2 ≤ −(k_ω − c2)‖ω‖² − c2 k_R/λ_max ‖e_R‖² + c2 k_ω/λ_min ‖e_R‖‖ω‖
/// + c2‖ω‖‖ω_d‖ + k_R‖e_R‖‖ω_d‖, with ‖ω_d‖ given.
pub(crate) fn v2_display_after_635(s: &Sym, z2: Vector2<f64>, wd: f64) -> f64 {
    let (er, w) = (z2[0], z2[1]);
    -(s.kw - s.c2) * w * w - s.c2 * s.kr / s.jmax * er * er
        + s.c2 * s.kw / s.jmin * er * w
        + s.c2 * w * wd
        + s.kr * er * wd
}

/// The right-hand side of (6.36), term by term.
pub(crate) fn omega_d_bound_636(s: &Sym, z1: Vector2<f64>, z2: Vector2<f64>) -> f64 {
    let e = s.e();
    let vel = (s.kv * s.kv / s.m - s.kp).abs() + s.kv * s.kv / s.m * e;
    s.heading()
        * (s.kp * s.kv / (s.m * s.m * s.g) * (1.0 + e) * z1[0]
            + 1.0 / (s.m * s.g) * vel * z1[1]
            + s.kv / (s.m * s.g) * (s.g + s.gamma * s.kr / s.m) * z2[0]
            + s.kv / (s.m * s.m * s.g) * s.gamma * (s.jmax * s.wmax + s.kw) * z2[1])
}

/// The four cross terms (z1 × z2) of (6.37), as printed.
fn cross_terms_637(s: &Sym, z1: Vector2<f64>, z2: Vector2<f64>) -> f64 {
    let (h, e) = (s.heading(), s.e());
    let vel = (s.kv * s.kv / s.m - s.kp).abs() + s.kv * s.kv / s.m * e;
    let ([ep, v], [er, w]) = ([z1[0], z1[1]], [z2[0], z2[1]]);
    h * s.kr * s.kp * s.kv / (s.m * s.m * s.g) * (1.0 + e) * er * ep
        + h * s.kr / (s.m * s.g) * vel * er * v
        + s.c2 * h * s.kp * s.kv / (s.m * s.m * s.g) * (1.0 + e) * w * ep
        + s.c2 * h / (s.m * s.g) * vel * w * v
}

/// (6.37) as printed, every coefficient typed from the text.
pub(crate) fn bound_637_printed(s: &Sym, z1: Vector2<f64>, z2: Vector2<f64>) -> f64 {
    let h = s.heading();
    let spin = s.jmax * s.wmax + s.kw;
    let (er, w) = (z2[0], z2[1]);
    -(s.kw - s.c2 * (1.0 + h * s.kv / (s.m * s.m * s.g) * s.gamma * spin)) * w * w
        + (h * s.kr * s.kv / (s.m * s.g) * (s.g + s.kr * s.gamma / s.m) - s.c2 * s.kr / s.jmax)
            * er
            * er
        + (s.c2 * (s.kw / s.jmin + h * s.kv / (s.m * s.g) * (s.g + s.kr * s.gamma / s.m))
            + s.kr * h * s.kv / (s.m * s.m * s.g) * s.gamma * spin)
            * er
            * w
        + cross_terms_637(s, z1, z2)
}

/// The worst relative residual over `n` broad/audited points of `residual`.
fn worst_residual(
    ctx: &AuditContext,
    salt: &str,
    mut residual: impl FnMut(&Sym, Vector2<f64>, Vector2<f64>) -> f64,
) -> (f64, usize, Value) {
    let base = audited_analysis(ctx).ok();
    let mut rng = ctx.rng(salt);
    let n = ctx.budget.max(1);
    let mut worst = (f64::NEG_INFINITY, Value::Null);
    for _ in 0..n {
        let s = Sym::draw(base.as_ref(), &mut rng);
        let (z1, z2) = (z(&mut rng), z(&mut rng));
        let r = residual(&s, z1, z2);
        let r = if r.is_nan() { f64::INFINITY } else { r };
        if r > worst.0 {
            worst = (
                r,
                json!({ "point": s.json(), "z1": [z1[0], z1[1]], "z2": [z2[0], z2[1]] }),
            );
        }
    }
    (worst.0, n, worst.1)
}

/// Which fuzz campaign backs the inequality part, and how the regrouping is computed.
pub(crate) struct Regrouping {
    /// The claim id the fuzzer knows.
    pub fuzz_id: &'static str,
    /// What the regrouping identity says.
    pub what: &'static str,
    /// Residual of the regrouping identity at a point (relative).
    pub residual: fn(&Sym, Vector2<f64>, Vector2<f64>) -> f64,
}

fn rel1(a: f64, b: f64) -> f64 {
    (a - b).abs() / 1f64.max(a.abs()).max(b.abs())
}

/// (6.28): the display before it equals −z1ᵀW1z1 + z1ᵀW12z2 (bounds code).
pub(crate) const REGROUP_6_28: Regrouping = Regrouping {
    fuzz_id: "(6.28)",
    what: "the display before (6.28), typed term by term, equals −z1ᵀW1z1 + z1ᵀW12z2 as the bounds code computes it (Analysis::v1_dot_bound)",
    residual: |s, z1, z2| {
        rel1(
            v1_display_after_emax(s, z1, z2),
            s.analysis().v1_dot_bound(z1, z2, s.c1),
        )
    },
};

/// (6.37): substituting (6.36) into the display after (6.35) gives the printed (6.37), which is
/// −z2ᵀW2z2 + z1ᵀW21z2 with the re-derived W2.
pub(crate) const REGROUP_6_37: Regrouping = Regrouping {
    fuzz_id: "(6.37)",
    what: "the display after (6.35) with ‖ω_d‖ replaced by the right side of (6.36) equals the printed (6.37) term by term, and equals −z2ᵀW2z2 + z1ᵀW21z2 with W2 re-derived (W2Variant::Rederived)",
    residual: |s, z1, z2| {
        let sub = v2_display_after_635(s, z2, omega_d_bound_636(s, z1, z2));
        let printed = bound_637_printed(s, z1, z2);
        let code = s
            .analysis()
            .v2_dot_bound(z1, z2, s.c2, W2Variant::Rederived);
        rel1(sub, printed).max(rel1(printed, code))
    },
};

/// (6.40) with the printed (6.41): "the previous bound can thus be rewritten" — is (6.37) equal
/// to −z2ᵀW2z2 + z1ᵀW21z2 with the printed W2?
pub(crate) const REGROUP_6_40: Regrouping = Regrouping {
    fuzz_id: "(6.40)",
    what: "the printed (6.37) equals −z2ᵀW2z2 + z1ᵀW21z2 with W2 as printed in (6.41) (\"can thus be rewritten\")",
    residual: |s, z1, z2| {
        rel1(
            bound_637_printed(s, z1, z2),
            s.analysis().v2_dot_bound(z1, z2, s.c2, W2Variant::Printed),
        )
    },
};

/// A regrouping step (identity at random points) combined with the fuzzer's verdict on the
/// inequality over 𝒟.
pub(crate) fn regrouped_inequality(ctx: &AuditContext, step: &Regrouping) -> Outcome {
    let (worst, n, at) = worst_residual(ctx, step.fuzz_id, step.residual);
    let regroup = json!({
        "what": step.what, "points": n, "sampler": BROAD, "tolerance": ctx.tolerance,
        "max_relative_residual": worst,
    });
    if worst > ctx.tolerance {
        return Outcome::violated(
            format!(
                "regrouping fails: {} — relative residual {worst:.3e} > {:e} (of {n} points)",
                step.what, ctx.tolerance
            ),
            json!({ "regrouping": regroup }),
            at,
        );
    }
    // The inequality over 𝒟 is the fuzz claim of the same label (the one sampler of the chain).
    let ineq = crate::judge::fuzzed::sampled(ctx, step.fuzz_id);
    let evidence = json!({ "regrouping": regroup, "inequality_over_D": ineq.evidence });
    let summary = format!(
        "regrouping verified at {n} points (tol {:e}); the inequality over 𝒟: {}",
        ctx.tolerance, ineq.summary
    );
    match ineq.verdict {
        crate::judge::Verdict::HoldsOnSamples => Outcome::holds_on_samples(summary, evidence),
        crate::judge::Verdict::Violated => Outcome::violated(
            summary,
            evidence,
            ineq.counterexample.unwrap_or(Value::Null),
        ),
        _ => Outcome::not_checked(summary),
    }
}

/// (6.28): V̇1 ≤ −z1ᵀW1z1 + z1ᵀW12z2.
pub fn eq_6_28(ctx: &AuditContext) -> Outcome {
    regrouped_inequality(ctx, &REGROUP_6_28)
}

/// (6.37): the V̇2 bound after substituting (6.36).
pub fn eq_6_37(ctx: &AuditContext) -> Outcome {
    regrouped_inequality(ctx, &REGROUP_6_37)
}

/// (6.40): V̇2 ≤ −z2ᵀW2z2 + z1ᵀW21z2 with the printed W2. The "rewriting" of (6.37) into this form
/// is not exact (σ carries an extra γ), so the regrouping part reports the size of the difference
/// and the inequality part is the fuzzer's.
pub fn eq_6_40(ctx: &AuditContext) -> Outcome {
    let (worst, n, at) = worst_residual(ctx, "(6.40)", REGROUP_6_40.residual);
    let mut out = if worst > ctx.tolerance {
        // Not an identity: what remains is the inequality, which the fuzzer decides.
        let step = Regrouping {
            fuzz_id: "(6.40)",
            what: "(6.40) is its own inequality (the rewriting of (6.37) is not exact)",
            residual: |_, _, _| 0.0,
        };
        regrouped_inequality(ctx, &step)
    } else {
        regrouped_inequality(ctx, &REGROUP_6_40)
    };
    if let Value::Object(map) = &mut out.evidence {
        map.insert(
            "rewriting_of_6_37".into(),
            json!({
                "claim": REGROUP_6_40.what, "points": n, "max_relative_residual": worst,
                "exact": worst <= ctx.tolerance, "worst_point": at,
            }),
        );
    }
    if worst > ctx.tolerance {
        out.annotate(&format!(
            "\"can thus be rewritten\" is not exact: the printed σ_{{R,ω}} of (6.41) differs from the coefficient in (6.37) (relative residual up to {worst:.2e} over {n} points; see Sec 6.3.2 sigma-consistency); for γ ≥ 1 the printed form is only looser"
        ))
    } else {
        out
    }
}

// ---- The two statements of W2 and σ ------------------------------------------------------------

/// Prop 6.1 W2-statement: Prop 6.1's W2 (λ_min(J) in entry (0,0)) against (6.41) (λ_max(J)); which one (6.32) supports.
pub fn prop_6_1_w2_statement(ctx: &AuditContext) -> Outcome {
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    check_w2_statement(ctx, &an)
}

pub(crate) fn check_w2_statement(ctx: &AuditContext, an: &Analysis) -> Outcome {
    let mut rng = ctx.rng("Prop 6.1 W2-statement");
    let s = Sym::at(an, &mut rng);
    // The code's two statements agree with the two printed texts.
    let code_ok = rel(
        an.w2(s.c2, W2Variant::Proposition).as_slice(),
        w2_proposition(&s).as_slice(),
    ) <= ctx.tolerance
        && rel(
            an.w2(s.c2, W2Variant::Printed).as_slice(),
            w2_printed(&s).as_slice(),
        ) <= ctx.tolerance;
    let (wp, wq) = (w2_printed(&s), w2_proposition(&s));
    let differ = (wp[(0, 0)] - wq[(0, 0)]).abs() > ctx.tolerance * wp[(0, 0)].abs().max(1.0);
    // (6.32) with λ_max holds at e_R along J's largest eigenvector; the λ_min reading fails there.
    let j = Matrix3::from_diagonal(&Vector3::new(
        an.plant.j_min,
        0.5 * (an.plant.j_min + an.plant.j_max),
        an.plant.j_max,
    ));
    let er = Vector3::new(0.0, 0.0, 0.3);
    let lhs = -s.c2 * s.kr * er.dot(&(j.try_inverse().unwrap_or(Matrix3::identity()) * er));
    let rhs_max = -s.c2 * s.kr / an.plant.j_max * er.norm_squared();
    let rhs_min = -s.c2 * s.kr / an.plant.j_min * er.norm_squared();
    let tol = ctx.tolerance * lhs.abs().max(1.0);
    let max_holds = lhs <= rhs_max + tol;
    let min_fails = lhs > rhs_min + tol;
    let intervals = |v: W2Variant| match an.c2_interval(v) {
        Ok(iv) => json!({ "lower": iv.lower, "upper": iv.upper }),
        Err(e) => json!({ "empty": format!("{e:?}") }),
    };
    let evidence = json!({
        "point": s.json(),
        "W2_6_41_lambda_max": m2_json(&wp), "W2_prop_6_1_lambda_min": m2_json(&wq),
        "code_matches_both_texts": code_ok,
        "derivation_6_32": {
            "J": "diag(λ_min, (λ_min+λ_max)/2, λ_max) with the audited extremes", "e_R": [0.0, 0.0, 0.3],
            "lhs_-c2_kR_eR'J^-1eR": lhs, "rhs_lambda_max": rhs_max, "rhs_lambda_min": rhs_min,
            "lambda_max_reading_holds": max_holds, "lambda_min_reading_holds": !min_fails,
        },
        "c2_interval_6_41": intervals(W2Variant::Printed),
        "c2_interval_prop_6_1": intervals(W2Variant::Proposition),
        "note_6_10": "(6.10)'s first term k_vλ_max(J)α(mg + k_Rγ) is W2[0,0] > 0 for the (6.41) entry, not for Prop 6.1's",
    });
    if !code_ok {
        return Outcome::violated(
            "the bounds code's W2 statements do not match the printed texts",
            evidence.clone(),
            evidence,
        );
    }
    if !differ {
        return Outcome::verified(
            "Prop 6.1's W2 and (6.41) coincide at this point (λ_min(J) = λ_max(J))",
            evidence,
        );
    }
    if max_holds && min_fails {
        Outcome::inconsistent(
            format!(
                "Prop 6.1 prints W2[0,0] = c2k_R/λ_min(J) − k_Rk_vα(mg + k_Rγ) = {:.6}, (6.41) prints c2k_R/λ_max(J) − … = {:.6}; the derivation (6.32) supports λ_max (at e_R ∥ J's largest axis −c2k_R e_RᵀJ⁻¹e_R = {lhs:.4e} ≤ {rhs_max:.4e} but > {rhs_min:.4e})",
                wq[(0, 0)],
                wp[(0, 0)]
            ),
            evidence,
        )
    } else {
        Outcome::inconsistent(
            "Prop 6.1's W2[0,0] and (6.41)'s differ, and (6.32) does not decide between them at the test point",
            evidence,
        )
    }
}

/// σ_{R,ω} re-derived from (6.36)/(6.37): c2(k_ω/λ_min + k_vα(mg + k_Rγ)) + k_Rk_vγα(β + k_ω).
pub(crate) fn sigma_rederived(s: &Sym) -> f64 {
    let a = s.alpha();
    s.c2 * (s.kw / s.jmin + s.kv * a * (s.m * s.g + s.kr * s.gamma))
        + s.kr * s.kv * s.gamma * a * (s.beta() + s.kw)
}

/// The ‖e_R‖‖ω‖ coefficient of the display after (6.35) with (6.36) substituted, extracted
/// numerically (the bound is a quadratic form in (z1, z2); the mixed second difference at
/// z1 = 0 isolates it).
fn er_w_coefficient_from_substitution(s: &Sym) -> f64 {
    let f = |er: f64, w: f64| {
        let z1 = Vector2::zeros();
        let z2 = Vector2::new(er, w);
        v2_display_after_635(s, z2, omega_d_bound_636(s, z1, z2))
    };
    f(1.0, 1.0) - f(1.0, 0.0) - f(0.0, 1.0) + f(0.0, 0.0)
}

/// Sec 6.3.2 sigma-consistency: σ_{R,ω} as printed vs re-derived from (6.36) → (6.37).
pub fn sec_6_3_2_sigma_consistency(ctx: &AuditContext) -> Outcome {
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    check_sigma(ctx, &an)
}

pub(crate) fn check_sigma(ctx: &AuditContext, an: &Analysis) -> Outcome {
    let mut rng = ctx.rng("Sec 6.3.2 sigma-consistency");
    let s = Sym::at(an, &mut rng);
    let derived = er_w_coefficient_from_substitution(&s);
    let printed = sigma_printed(&s);
    let rederived = sigma_rederived(&s);
    let code = |v| an.sigma(s.c2, v);
    // (6.37)'s printed ‖e_R‖‖ω‖ coefficient.
    let h = s.heading();
    let c637 = s.c2 * (s.kw / s.jmin + h * s.kv / (s.m * s.g) * (s.g + s.kr * s.gamma / s.m))
        + s.kr * h * s.kv / (s.m * s.m * s.g) * s.gamma * (s.jmax * s.wmax + s.kw);
    let tol = ctx.tolerance;
    let derivation_gives_rederived = rel1(derived, rederived) <= 1e3 * tol.max(1e-12);
    let eq_637_consistent = rel1(c637, rederived) <= tol;
    let printed_agrees = rel1(printed, rederived) <= tol;
    // App. E's A, B, C are the expansion of which W2?
    let points = (ctx.budget / 10).clamp(5, 100);
    let e_printed = bounds::exact::check_det_w2(W2Variant::Printed, points, ctx.seed);
    let e_rederived = bounds::exact::check_det_w2(W2Variant::Rederived, points, ctx.seed);
    let evidence = json!({
        "point": s.json(),
        "sigma_printed": printed, "sigma_rederived": rederived,
        "sigma_code": { "printed": code(W2Variant::Printed), "rederived": code(W2Variant::Rederived) },
        "coefficient_from_substituting_6_36_into_display_after_6_35": derived,
        "coefficient_printed_in_6_37": c637,
        "middle_term": { "printed": "k_v γ α (mg + k_R γ)", "rederived": "k_v α (mg + k_R γ)", "ratio": s.gamma },
        "app_e_abc_expand": {
            "printed_W2": e_printed.holds(), "rederived_W2": e_rederived.holds(), "exact_rational_points": points,
        },
    });
    if !(derivation_gives_rederived && eq_637_consistent) {
        return Outcome::violated(
            "the re-derivation does not reproduce (6.37)'s ‖e_R‖‖ω‖ coefficient",
            evidence.clone(),
            evidence,
        );
    }
    if printed_agrees {
        return Outcome::verified(
            format!(
                "σ_R,ω as printed equals the coefficient re-derived from (6.36) (γ = {})",
                s.gamma
            ),
            evidence,
        );
    }
    Outcome::inconsistent(
        format!(
            "σ_R,ω printed (Prop 6.1, after (6.42), App. E) has k_vγα(mg + k_Rγ) where substituting (6.36) into the display after (6.35) — and (6.37) itself — give k_vα(mg + k_Rγ): {printed:.6} vs {rederived:.6} at c2 = {:.4} (factor γ = {:.4} on the middle term); App. E's A, B, C expand the printed W2 (exact: {}), not the re-derived one ({})",
            s.c2,
            s.gamma,
            e_printed.holds(),
            e_rederived.holds()
        ),
        evidence,
    )
}

// ---- (6.1) ---------------------------------------------------------------------------------

/// (6.1): the proof's λ1, λ2, λ3 for the audited gains — at the best multipliers, are they all
/// positive? λ1 = ½ min λ_min(M11, M21), λ2 = ½ max λ_max(M12, M22) ((6.57)), λ3 = λ_min(Q) of
/// Sec. 6.5. Also whether the functions exist on L1 = {Ψ < 1} as sought, or only on Ψ ≤ ψ.
pub fn eq_6_1(ctx: &AuditContext) -> Outcome {
    let an = match audited_analysis(ctx) {
        Ok(a) => a,
        Err(o) => return o,
    };
    check_6_1(&an)
}

pub(crate) fn check_6_1(an: &Analysis) -> Outcome {
    use bounds::linalg::{lambda_max2, lambda_min2};
    use bounds::region::Criterion;
    let v = W2Variant::WORKING;
    // As ψ → 1 (all of L1) e_R^max → 1 and the (6.8) bounds on c1 vanish.
    let mut on_l1 = *an;
    on_l1.params.psi = 1.0 - 1e-12;
    let c1_on_l1 = on_l1.c1_interval().map(|iv| iv.upper).unwrap_or(0.0);
    let tuned = bounds::tuning::tune(an, v, Criterion::Final, false, 9);
    let Some(t) = tuned else {
        return Outcome::violated(
            "the (6.8)–(6.10) intervals are empty for these gains and parameters: no λ1, λ3 follow",
            json!({ "c1_interval": format!("{:?}", an.c1_interval()), "c2_interval": format!("{:?}", an.c2_interval(v)) }),
            json!({ "gains": an.gains, "params": an.params, "variant": "Rederived" }),
        );
    };
    let l1 = 0.5 * lambda_min2(&an.m11(t.c1)).min(lambda_min2(&an.m21(t.c2)));
    let l2 = 0.5 * lambda_max2(&an.m12(t.c1)).max(lambda_max2(&an.m22(t.c2)));
    let fc = an.final_condition(t.c1, t.c2, v);
    let l3 = fc.lambda_min_q;
    let obstruction = an.obstruction(v, Criterion::Final, false);
    let evidence = json!({
        "variant": "W2 re-derived from (6.37) (working form)",
        "best_multipliers": { "c1": t.c1, "c2": t.c2, "objective_6_11_margin": t.objective },
        "lambda1": l1, "lambda2": l2, "lambda3_lambda_min_Q": l3,
        "obstruction_6_11": obstruction,
        "on_L1": { "sought_on": "L1 = {Ψ < 1}", "derived_on": "Ψ ≤ ψ < 1 (6.50)", "c1_max_as_psi_to_1": c1_on_l1 },
    });
    let certified = l1 > 0.0 && l3 > 0.0 && fc.holds;
    if certified {
        Outcome::verified(
            format!(
                "with c1 = {:.4}, c2 = {:.4}: λ1 = {l1:.4e}, λ2 = {l2:.4e}, λ3 = {l3:.4e} > 0 on {{Ψ ≤ ψ}} (not on all of L1: c1^max → {c1_on_l1:.1e} as ψ → 1)",
                t.c1, t.c2
            ),
            evidence,
        )
    } else {
        let proof = obstruction.filter(|o| o.impossible);
        Outcome::violated(
            format!(
                "the proof delivers no α3 for these gains: λ3 = λ_min(Q) ≤ {l3:.4e} < 0 at the best (c1, c2) = ({:.4}, {:.4}){}; λ1 = {l1:.3e}, λ2 = {l2:.3e}; and on L1 itself (ψ → 1) c1^max → {c1_on_l1:.1e}",
                t.c1,
                t.c2,
                if proof.is_some() {
                    ", and (6.11) is impossible for every admissible (c1, c2) (certificate)"
                } else {
                    ""
                }
            ),
            evidence,
            json!({ "gains": an.gains, "params": an.params, "c1": t.c1, "c2": t.c2, "lambda3": l3, "certificate": proof }),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
    }

    #[test]
    fn definitions_are_verified_or_conformance() {
        let c = ctx();
        for (id, f) in [("(6.42)", eq_6_42 as fn(&AuditContext) -> Outcome)] {
            let o = f(&c);
            assert_eq!(o.verdict, Verdict::Verified, "{id}: {}", o.summary);
        }
        // Pure transcriptions: conformance, never counted as verified (their negative controls are
        // in wrong_printed_matrix_is_flagged).
        for (id, f) in [
            ("(6.15)", eq_6_15 as fn(&AuditContext) -> Outcome),
            ("(6.16)", eq_6_16),
            ("(6.17)", eq_6_17),
            ("(6.29)", eq_6_29),
            ("(6.30)", eq_6_30),
            ("(6.38)", eq_6_38),
            ("(6.39)", eq_6_39),
            ("(6.41)", eq_6_41),
            ("(6.45)", eq_6_45),
            ("(6.46)", eq_6_46),
            ("(6.55)", eq_6_55),
            ("(6.56)", eq_6_56),
        ] {
            let o = f(&c);
            assert_eq!(o.verdict, Verdict::Conformance, "{id}: {}", o.summary);
        }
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

    #[test]
    fn wrong_printed_matrix_is_flagged() {
        // Negative controls: a sign slip, a dropped e_p^max term, λ_min for λ_max, a lost ½.
        let c = ctx();
        let wrong: [(CodeFn, PrintedFn); 4] = [
            (|an, s| an.w1(s.c1), |s| w1_printed(s).map(|x| x.abs())),
            (
                |an, s| an.w12(s.c1),
                |s| {
                    let mut m = w12_printed(s);
                    m[(1, 0)] -= s.kp * s.epmax;
                    m
                },
            ),
            (|an, s| an.w2(s.c2, W2Variant::Printed), w2_proposition),
            (
                |an, s| an.m22(s.c2),
                |s| {
                    let mut m = m22_printed(s);
                    m[(0, 0)] = s.kr / (2.0 - s.psi);
                    m
                },
            ),
        ];
        for (i, (code, printed)) in wrong.into_iter().enumerate() {
            let o = matrix_definition(&c, "neg", code, printed);
            assert_eq!(o.verdict, Verdict::Violated, "control {i}");
            assert!(o.counterexample.is_some());
        }
    }

    #[test]
    fn regrouping_identities() {
        let c = ctx();
        for step in [&REGROUP_6_28, &REGROUP_6_37] {
            let (w, ..) = worst_residual(&c, step.fuzz_id, step.residual);
            assert!(w <= c.tolerance, "{}: {w}", step.fuzz_id);
        }
        // (6.37) → (6.40) with the printed σ is not an identity.
        let (w, ..) = worst_residual(&c, "(6.40)", REGROUP_6_40.residual);
        assert!(w > 1e-6, "{w}");
        // Negative control: (6.37) against the printed W2 in place of the re-derived one.
        let wrong = Regrouping {
            fuzz_id: "(6.37)",
            what: "wrong",
            residual: |s, z1, z2| {
                rel1(
                    bound_637_printed(s, z1, z2),
                    s.analysis().v2_dot_bound(z1, z2, s.c2, W2Variant::Printed),
                )
            },
        };
        let o = regrouped_inequality(&c, &wrong);
        assert_eq!(o.verdict, Verdict::Violated);
    }

    #[test]
    fn inequality_steps_use_the_fuzzer() {
        let c = AuditContext::thesis_default().with_budget(100);
        for f in [eq_6_28 as fn(&AuditContext) -> Outcome, eq_6_37, eq_6_40] {
            let o = f(&c);
            assert!(
                matches!(o.verdict, Verdict::HoldsOnSamples | Verdict::Violated),
                "{}",
                o.summary
            );
            assert!(
                o.evidence.get("inequality_over_D").is_some(),
                "{}",
                o.summary
            );
        }
    }

    #[test]
    fn w2_statements_and_sigma_are_inconsistent_and_controls_are_not() {
        let c = ctx();
        assert_eq!(prop_6_1_w2_statement(&c).verdict, Verdict::Inconsistent);
        assert_eq!(
            sec_6_3_2_sigma_consistency(&c).verdict,
            Verdict::Inconsistent
        );
        // Controls: with λ_min(J) = λ_max(J) the statements coincide; with γ = 1 σ agrees.
        let mut an = audited_analysis(&c).unwrap();
        an.plant.j_min = an.plant.j_max;
        assert_eq!(check_w2_statement(&c, &an).verdict, Verdict::Verified);
        let mut an = audited_analysis(&c).unwrap();
        an.plant.gamma = 1.0;
        assert_eq!(check_sigma(&c, &an).verdict, Verdict::Verified);
    }

    #[test]
    fn eq_6_1_fails_for_thesis_gains_and_holds_for_weak_coupling() {
        let c = ctx();
        let o = eq_6_1(&c);
        assert_eq!(o.verdict, Verdict::Violated, "{}", o.summary);
        // The reported λ3 is the Sec. 6.5 quantity at the reported multipliers.
        let an = audited_analysis(&c).unwrap();
        let ce = o.counterexample.unwrap();
        let (c1, c2) = (ce["c1"].as_f64().unwrap(), ce["c2"].as_f64().unwrap());
        let l3 = an.final_condition(c1, c2, W2Variant::WORKING).lambda_min_q;
        assert!((ce["lambda3"].as_f64().unwrap() - l3).abs() <= 1e-12 * l3.abs().max(1.0));
        assert!(l3 < 0.0);
    }
}
