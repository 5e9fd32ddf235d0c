//! Derivatives along the closed-loop flow by dual numbers: App. D (D.1)–(D.7), Remark 5, and
//! Ch. 6 (6.3), (6.4), (6.6), the origin as equilibrium, (6.18), (6.19), (6.21), (6.22).
//!
//! The reference for every printed formula is the exact rate: the controller (5.4)–(5.17) and the
//! plant (2.22) are evaluated at the dual state s + ε ṡ (`fuzz::flow`), so the ε-part of R_d is Ṙ_d
//! and ω_d = S⁻¹(R_dᵀṘ_d) exactly, without (D.6) or (6.4). Samples are drawn half inside 𝒟 under
//! (6.50) (`fuzz::sampler`, the thesis reference) and half beyond it: any attitude error, larger
//! e_p and ω, random reference position and heading. Points where f_r vanishes or the heading is
//! parallel to f̂_r (where App. D's formulas are undefined) are redrawn.

use fuzz::flow::{Flow, flow, lyapunov_v1, lyapunov_v2};
use fuzz::sampler::{Domain, ErrorState, Mode, haar_angle, sample};
use fuzz::setup::{DEFAULT_V_MAX, ParamsProvenance, Setup};
use model::controller::{
    ControlFlags, attitude_error, attitude_error_function, heading_frame, reference_force,
};
use model::integrator::rkmk4_step;
use model::linearization::linearize;
use model::so3::{exp_so3, skew, vee};
use model::{Reference, State, Tangent};
use nalgebra::{Matrix3, Vector3};
use num_dual::Dual64;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use super::rel;
use super::sample::{in_ball, mat_json, unit_vector, vec_json, vector};
use crate::judge::{AuditContext, Outcome, Verdict};

/// The fuzz campaign setup for the audited platform, gains and parameters.
pub(crate) fn setup_for(ctx: &AuditContext) -> Result<Setup, String> {
    let provenance = ParamsProvenance {
        source: "audit context (platform, gains, params)".into(),
        assumed: vec![format!(
            "sampler bound |v| < {DEFAULT_V_MAX} m/s (D leaves v free)"
        )],
    };
    Setup::new(
        &ctx.platform,
        &ctx.gains,
        ctx.params,
        DEFAULT_V_MAX,
        provenance,
    )
    .map_err(|e| e.to_string())
}

/// `not_checked` when no setup exists (platform outside the class, no admissible c1, c2).
macro_rules! setup_or_return {
    ($ctx:expr) => {
        match setup_for($ctx) {
            Ok(s) => s,
            Err(e) => {
                return Outcome::not_checked(format!(
                    "no closed-loop setup for this platform/gains: {e}"
                ));
            }
        }
    };
}
pub(crate) use setup_or_return;

/// The world-frame state as JSON (R by rows).
pub(crate) fn state_json(s: &State<f64>) -> Value {
    json!({ "p": vec_json(&s.p), "v": vec_json(&s.v), "R": mat_json(&s.r), "omega": vec_json(&s.omega) })
}

fn dvec(re: &Vector3<f64>, eps: &Vector3<f64>) -> Vector3<Dual64> {
    Vector3::from_fn(|i, _| Dual64::new(re[i], eps[i]))
}

fn dmat(re: &Matrix3<f64>, eps: &Matrix3<f64>) -> Matrix3<Dual64> {
    Matrix3::from_fn(|i, j| Dual64::new(re[(i, j)], eps[(i, j)]))
}

fn re_m(m: &Matrix3<Dual64>) -> Matrix3<f64> {
    m.map(|d| d.re)
}

fn eps_m(m: &Matrix3<Dual64>) -> Matrix3<f64> {
    m.map(|d| d.eps)
}

/// s + ε ṡ: the ε-part of anything computed from it is its rate along the flow.
fn dual_state(s: &State<f64>, t: &Tangent<f64>) -> State<Dual64> {
    State {
        p: dvec(&s.p, &t.p_dot),
        v: dvec(&s.v, &t.v_dot),
        r: dmat(&s.r, &(s.r * skew(&s.omega))),
        omega: dvec(&s.omega, &t.omega_dot),
    }
}

/// One closed-loop point with the exact rates of R_w (5.5) and w3 = f̂_r.
pub(crate) struct At {
    /// The setup, with the reference this point uses.
    pub setup: Setup,
    pub state: State<f64>,
    pub flow: Flow,
    /// R_w and Ṙ_w (App. D form of (5.5)).
    pub r_w: Matrix3<f64>,
    pub r_w_dot: Matrix3<f64>,
    /// Where it was drawn.
    pub origin: &'static str,
}

impl At {
    fn new(setup: Setup, state: State<f64>, origin: &'static str) -> Option<Self> {
        let fl = flow(&setup, &state);
        if fl.flags.any() || !fl.omega_d.iter().all(|x| x.is_finite()) {
            return None;
        }
        let cd = &setup.controller_dual;
        let ds = dual_state(&state, &fl.tangent);
        let p_r = setup.reference.position.map(Dual64::from);
        let heading = setup.reference.heading.map(Dual64::from);
        let f_r = reference_force(
            &cd.gains,
            cd.plant.mass,
            cd.plant.gravity,
            &(ds.p - p_r),
            &ds.v,
        );
        let mut flags = ControlFlags::default();
        let r_w = heading_frame(
            &f_r,
            &heading,
            &(ds.r * cd.d_star),
            || ds.r.column(0).into_owned(),
            cd.plant.mass * cd.plant.gravity,
            &mut flags,
        );
        if flags.any() {
            return None;
        }
        Some(At {
            r_w: re_m(&r_w),
            r_w_dot: eps_m(&r_w),
            setup,
            state,
            flow: fl,
            origin,
        })
    }

    pub fn heading(&self) -> Vector3<f64> {
        self.setup.reference.heading
    }
    pub fn w3(&self) -> Vector3<f64> {
        self.r_w.column(2).into_owned()
    }
    pub fn w3_dot(&self) -> Vector3<f64> {
        self.r_w_dot.column(2).into_owned()
    }
    /// The point as JSON: enough to rebuild it (state, reference).
    pub fn json(&self) -> Value {
        json!({
            "state": state_json(&self.state),
            "reference_position": vec_json(&self.setup.reference.position),
            "heading_r1": vec_json(&self.heading()),
            "drawn": self.origin,
        })
    }
}

/// Sampler description for the evidence.
pub(crate) const SAMPLER: &str = "alternately (a) D (6.12) under (6.50) by fuzz::sampler (uniform/boundary/premise modes, thesis reference p_r = 0, r1 = e1) and (b) beyond D: p_r ~ N(0, 9 I), heading uniform on S^2, |e_p| < 3 e_p^max, |v| < v_max, R_d'R Haar on all of SO(3), |w| < 3 rad/s; redrawn where |f_r| < 0.05 mg or |r1'f_r_hat| > 0.99";

/// A state drawn inside 𝒟 (even k) or beyond it (odd k); `None` if degenerate (the caller redraws).
fn draw_once(base: &Setup, rng: &mut ChaCha8Rng, k: usize) -> Option<At> {
    if k % 2 == 0 {
        let mode = [Mode::Uniform, Mode::Boundary, Mode::Premises][(k / 2) % 3];
        let x = sample(base, Domain::Region, mode, rng);
        let s = x.to_state(base);
        return At::new(base.clone(), s, "D under (6.50)");
    }
    let mut setup = base.clone();
    let heading = unit_vector(rng);
    setup.reference = Reference {
        position: vector(rng, 3.0),
        heading,
    };
    let p = setup.analysis.params;
    let xi = unit_vector(rng) * haar_angle(0.0, std::f64::consts::PI * (1.0 - 1e-6), rng.random());
    let x = ErrorState {
        e_p: in_ball(rng, 3.0 * p.ep_max).into(),
        v: in_ball(rng, setup.v_max).into(),
        attitude: xi.into(),
        omega: in_ball(rng, 3.0).into(),
    };
    let s = x.to_state(&setup);
    let g = setup.controller.gains;
    let f_r = Vector3::z() * setup.weight() - (s.p - setup.reference.position) * g.kp - s.v * g.kv;
    if f_r.norm() < 0.05 * setup.weight() || heading.dot(&f_r.normalize()).abs() > 0.99 {
        return None;
    }
    At::new(setup, s, "beyond D")
}

/// A closed-loop point, redrawn until non-degenerate.
pub(crate) fn draw(base: &Setup, rng: &mut ChaCha8Rng, k: usize) -> At {
    loop {
        if let Some(a) = draw_once(base, rng, k) {
            return a;
        }
    }
}

/// An identity along the flow at `ctx.budget` points, to relative tolerance `ctx.tolerance`.
fn flow_identity(
    ctx: &AuditContext,
    salt: &str,
    residual: impl FnMut(&At, &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>, Value),
) -> Outcome {
    flow_identity_tol(ctx, salt, ctx.tolerance, residual)
}

/// An identity along the flow: `residual` gives (lhs, rhs); relative residual
/// ‖lhs − rhs‖ / max(1, ‖lhs‖, ‖rhs‖) ≤ `tol` at every point → verified, else violated at the worst.
fn flow_identity_tol(
    ctx: &AuditContext,
    salt: &str,
    tol: f64,
    mut residual: impl FnMut(&At, &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>, Value),
) -> Outcome {
    let base = setup_or_return!(ctx);
    let mut rng = ctx.rng(salt);
    let n = ctx.budget.max(1);
    let mut worst = (f64::NEG_INFINITY, Value::Null);
    let mut beyond = 0usize;
    for k in 0..n {
        let a = draw(&base, &mut rng, k);
        beyond += usize::from(a.origin == "beyond D");
        let (lhs, rhs, extra) = residual(&a, &mut rng);
        let r = rel(&lhs, &rhs);
        let r = if r.is_nan() { f64::INFINITY } else { r };
        if r > worst.0 {
            let mut point = a.json();
            point["lhs"] = json!(lhs);
            point["rhs"] = json!(rhs);
            point["detail"] = extra;
            worst = (r, point);
        }
    }
    let evidence = json!({
        "samples": n, "samples_beyond_D": beyond, "sampler": SAMPLER, "tolerance": tol,
        "max_relative_residual": worst.0, "seed": ctx.seed,
        "reference": "exact rates by forward-mode dual numbers along the closed loop (fuzz::flow)",
    });
    if worst.0 <= tol {
        Outcome::verified(
            format!(
                "holds to relative tolerance {tol:e} at all {n} closed-loop points ({} inside D, {beyond} beyond); worst residual {:.1e}",
                n - beyond,
                worst.0
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "fails: relative residual {:.3e} > tolerance {tol:e} against the exact closed-loop rate",
                worst.0
            ),
            evidence,
            worst.1,
        )
    }
}

fn v3(v: &Vector3<f64>) -> Vec<f64> {
    v.as_slice().to_vec()
}

/// [I + (r̂1ᵀw3/‖w3 × r̂1‖²) w3 r̂1ᵀ] of (D.5)–(D.8), with the sign of the bracket term given.
pub fn heading_matrix(w3: &Vector3<f64>, r1: &Vector3<f64>, sign: f64) -> Matrix3<f64> {
    Matrix3::identity() + w3 * r1.transpose() * (sign * r1.dot(w3) / w3.cross(r1).norm_squared())
}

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
struct MovingHeading {
    exact: Vector3<f64>,
    constant_heading_part: Vector3<f64>,
    r_d: Matrix3<f64>,
    w3: Vector3<f64>,
    r1: Vector3<f64>,
    r1_dot: Vector3<f64>,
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

fn unit_rate(a: &At, reading: RateReading) -> Vector3<f64> {
    let f = a.flow.terms.f_r;
    let fh = f.normalize();
    let proj = Matrix3::identity() - fh * fh.transpose();
    match reading {
        RateReading::PrintedHats => proj * a.flow.f_hat_dot / fh.norm(),
        RateReading::D10 => proj * a.flow.f_r_dot / f.norm(),
        RateReading::HatNormForceRate => proj * a.flow.f_r_dot / fh.norm(),
    }
}

fn omega_d_63(a: &At, reading: RateReading) -> Vector3<f64> {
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

fn with_readings(mut o: Outcome, readings: Value) -> Outcome {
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
struct ClosedLoop66 {
    m_v_dot: Vector3<f64>,
    e_r_dot: Vector3<f64>,
    j_omega_dot: Vector3<f64>,
}

fn closed_loop_66(a: &At, reading: RateReading, x_sign: f64) -> ClosedLoop66 {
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

// ---- Sec. 6.2: V̇ --------------------------------------------------------------------------

/// V = V1 + V2 of (6.15)–(6.17) at a state.
fn lyapunov_v(a: &At, s: &State<f64>) -> f64 {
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
const FD_TOL: f64 = 1e-6;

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
fn expansion_6_21(a: &At, x_sign: f64) -> f64 {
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

    #[test]
    fn app_d_identities_hold_and_their_negative_controls_fail() {
        let c = ctx();
        for (name, o) in [
            ("D.1", eq_d_1(&c)),
            ("D.2", eq_d_2(&c)),
            ("D.3", eq_d_3(&c)),
            ("D.5", eq_d_5(&c)),
            ("D.6", eq_d_6(&c)),
        ] {
            assert_eq!(o.verdict, Verdict::Verified, "{name}: {}", o.summary);
        }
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
        assert_eq!(printed.verdict, Verdict::Violated, "{}", printed.summary);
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
        assert_eq!(remark_5(&c).verdict, Verdict::Violated);
    }

    #[test]
    fn ch6_rates() {
        let c = ctx();
        assert_eq!(eq_6_3(&c).verdict, Verdict::Verified);
        assert_eq!(eq_6_3_with(&c, RateReading::D10).verdict, Verdict::Verified);
        assert_eq!(
            eq_6_3_with(&c, RateReading::HatNormForceRate).verdict,
            Verdict::Violated
        );
        assert_eq!(eq_6_4(&c).verdict, Verdict::Verified);
        assert_eq!(eq_6_4_with(&c, -1.0).verdict, Verdict::Violated);
        let printed = eq_6_6(&c);
        assert_eq!(printed.verdict, Verdict::Violated, "{}", printed.summary);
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
    fn origin_is_an_equilibrium_and_an_offset_is_not() {
        let c = ctx();
        let o = sec_6_1_origin_equilibrium(&c);
        assert_eq!(o.verdict, Verdict::Verified, "{}", o.summary);
        let off = sec_6_1_origin_equilibrium_with(&c, Vector3::new(0.05, 0.0, 0.0));
        assert_eq!(off.verdict, Verdict::Violated);
    }

    #[test]
    fn lyapunov_rates() {
        let c = ctx();
        for (name, o) in [
            ("6.18", eq_6_18(&c)),
            ("6.19", eq_6_19(&c)),
            ("6.21", eq_6_21(&c)),
            ("6.22", eq_6_22(&c)),
        ] {
            assert_eq!(o.verdict, Verdict::Verified, "{name}: {}", o.summary);
        }
        assert_eq!(eq_6_18_with(&c, -1.0).verdict, Verdict::Violated);
        assert_eq!(eq_6_19_with(&c, false).verdict, Verdict::Violated);
        assert_eq!(eq_6_21_with(&c, -1.0).verdict, Verdict::Violated);
        assert_eq!(eq_6_22_with(&c, false).verdict, Verdict::Violated);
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
