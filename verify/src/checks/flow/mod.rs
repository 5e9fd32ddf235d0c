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

use crate::checks::rel;
use crate::checks::sample::{in_ball, mat_json, unit_vector, vec_json, vector};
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
    if k.is_multiple_of(2) {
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

mod app_d;
mod omega_d;
mod v_dot;

pub use app_d::*;
pub use omega_d::*;
pub use v_dot::*;
