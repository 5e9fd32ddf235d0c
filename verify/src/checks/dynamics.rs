//! The GTM model (2.1)–(2.22), static hover (Def 4.1, (4.1)), the closed loops (5.18), (5.22), (6.2),
//! (7.1), and Prop 6.1's conclusion by Lyapunov's indirect method.
//!
//! The plant (`model::dynamics::Plant`) is compared with an independent Newton–Euler implementation
//! written here in the world frame from the rotors themselves (thrust c_f u_i z_i at p_i, drag moment
//! −k_i c_τ u_i z_i), and the integrator with central differences. The closed-loop forms are the
//! open-loop plant under u_r, compared with the printed right-hand sides; ė_R is the exact derivative
//! of the controller's e_R along the flow (forward-mode dual numbers), ω_d = (R_dᵀṘ_d)^∨ likewise.

use nalgebra::{Matrix3, Vector3};
use num_dual::Dual64;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use bounds::{Analysis, PlantConstants, W2Variant};
use model::controller::{ControlTerms, Reference, rb_rotation};
use model::integrator::rkmk4_step;
use model::linearization::linearize;
use model::so3::{log_so3, skew, vee};
use model::{HoverController, RotorVector, State, Tangent};

use super::controller::{
    Rig, attitude_error_from_text, desired_attitude_from_text, outside_class, random_reference,
    random_state, reference_moment_from_text, spurious_force_from_text, state_json,
};
use super::sample::{mat_json, vec_json};
use super::{identity_on_samples, rel};
use crate::judge::{AuditContext, Outcome};

// ---------------------------------------------------------------------------------------------
// Open loop (2.1)–(2.22)
// ---------------------------------------------------------------------------------------------

/// A random input: u_i uniform in [0, 3 δ_hover] (rotor-wise), the hover scale of the platform.
fn random_input(rig: &Rig, rng: &mut ChaCha8Rng) -> RotorVector<f64> {
    let top = 3.0 * rig.hover.hover_scale(&rig.platform) * rig.hover.b_hat.amax().max(0.1);
    let mut u = RotorVector::zeros();
    for i in 0..rig.n() {
        u[i] = rng.random_range(0.0..top);
    }
    u
}

/// Newton–Euler in the world frame, from the rotors: m v̇ = Σ R c_f,i u_i z_i − mg e3;
/// d/dt(J_W ω_W) = Σ R(p_i × c_f,i u_i z_i − k_i c_τ,i u_i z_i) with J_W = R J Rᵀ, ω_W = R ω,
/// so J_W ω̇_W = τ_W − ω_W × J_W ω_W and ω̇ = Rᵀ ω̇_W (Ṙ ω = R S(ω) ω = 0).
fn newton_euler(rig: &Rig, s: &State<f64>, u: &RotorVector<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let (m, g) = (rig.platform.mass, rig.platform.gravity);
    let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
    for (i, rotor) in rig.platform.rotors.iter().enumerate() {
        let thrust = rotor.axis() * (rotor.thrust_coefficient * u[i]);
        force += s.r * thrust;
        let drag = rotor.axis() * (f64::from(rotor.direction) * rotor.drag_coefficient * u[i]);
        moment += s.r * (rotor.position().cross(&thrust) - drag);
    }
    let v_dot = force / m - g * Vector3::z();
    let j_w = s.r * rig.platform.inertia * s.r.transpose();
    let w_w = s.r * s.omega;
    let w_w_dot =
        j_w.try_inverse().unwrap_or_else(Matrix3::zeros) * (moment - w_w.cross(&(j_w * w_w)));
    (v_dot, s.r.transpose() * w_w_dot)
}

fn open_loop_point(rig: &Rig, s: &State<f64>, u: &RotorVector<f64>) -> Value {
    json!({ "platform": super::controller::platform_json(rig), "state": state_json(s), "u": &u.as_slice()[..rig.n()] })
}

/// Which equation of (2.22) an open-loop check compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelPart {
    /// (2.20) m v̇ = −mg e3 + R F1 u.
    LinearDynamics,
    /// (2.21) J ω̇ = −ω × Jω + F2 u.
    AngularDynamics,
    /// (2.22): all four equations (ṗ = v, v̇, Ṙ = R S(ω) as the body rate the integrator uses, ω̇).
    Model,
}

/// (2.20), (2.21), (2.22): the plant's derivative against Newton–Euler in the world frame.
pub fn open_loop(ctx: &AuditContext, part: ModelPart) -> Outcome {
    open_loop_with(ctx, part, |rig, s, u| rig.ctrl.plant.derivative(s, u))
}

/// The open-loop check with the plant's field supplied (the negative control drops the gyroscopic term).
pub fn open_loop_with(
    ctx: &AuditContext,
    part: ModelPart,
    field: impl Fn(&Rig, &State<f64>, &RotorVector<f64>) -> Tangent<f64>,
) -> Outcome {
    let Some(rig) = Rig::of(ctx) else {
        return outside_class();
    };
    let salt = match part {
        ModelPart::LinearDynamics => "(2.20)",
        ModelPart::AngularDynamics => "(2.21)",
        ModelPart::Model => "(2.22)",
    };
    identity_on_samples(
        ctx,
        salt,
        "audited platform; random states (R Haar, ω ~ N(0, 1)) and inputs u_i ~ U[0, 3δ max b̂]",
        |rng| {
            let (s, u) = (random_state(rng), random_input(&rig, rng));
            let d = field(&rig, &s, &u);
            let (v_dot, w_dot) = newton_euler(&rig, &s, &u);
            let lin = rel(d.v_dot.as_slice(), v_dot.as_slice());
            let ang = rel(d.omega_dot.as_slice(), w_dot.as_slice());
            let res = match part {
                ModelPart::LinearDynamics => lin,
                ModelPart::AngularDynamics => ang,
                ModelPart::Model => lin
                    .max(ang)
                    .max(rel(d.p_dot.as_slice(), s.v.as_slice()))
                    .max(rel(d.omega.as_slice(), s.omega.as_slice())),
            };
            (res, open_loop_point(&rig, &s, &u))
        },
    )
}

/// Tolerance of the kinematics checks: central differences with h = 1e-5 are exact to O(h²) (≈ 1e-7 at the sampled ω̇), rounding ≈ 1e-11.
const KINEMATICS_TOLERANCE: f64 = 1e-6;
const KINEMATICS_STEP: f64 = 1e-5;

/// (2.1) ṗ = v and (2.2) Ṙ = R S(ω) as realised by the simulator: central differences of one RKMK4
/// step forward and one backward of the plant under a constant input, to relative tolerance 1e-6.
pub fn kinematics(ctx: &AuditContext, translational: bool) -> Outcome {
    let Some(rig) = Rig::of(ctx) else {
        return outside_class();
    };
    let mut loose = ctx.clone();
    loose.tolerance = KINEMATICS_TOLERANCE;
    let salt = if translational { "(2.1)" } else { "(2.2)" };
    identity_on_samples(
        &loose,
        salt,
        "audited platform; random states and inputs; central difference of RKMK4 steps h = ±1e-5",
        |rng| {
            let (s, u) = (random_state(rng), random_input(&rig, rng));
            let plant = rig.ctrl.plant;
            let h = KINEMATICS_STEP;
            let fwd = rkmk4_step(&s, h, |x| plant.derivative(x, &u));
            let bwd = rkmk4_step(&s, -h, |x| plant.derivative(x, &u));
            let res = if translational {
                rel(((fwd.p - bwd.p) / (2.0 * h)).as_slice(), s.v.as_slice())
            } else {
                let r_dot = (fwd.r - bwd.r) / (2.0 * h);
                rel(r_dot.as_slice(), (s.r * skew(&s.omega)).as_slice())
            };
            (res, open_loop_point(&rig, &s, &u))
        },
    )
}

/// (2.1): v = ṗ.
pub fn eq_2_1(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    kinematics(ctx, true).as_conformance()
}
/// (2.2): Ṙ = R S(ω), ω in the body frame.
pub fn eq_2_2(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    kinematics(ctx, false).as_conformance()
}
/// (2.20): Linear dynamics m v̇ = −mg e3 + R F1 u.
pub fn eq_2_20(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    open_loop(ctx, ModelPart::LinearDynamics).as_conformance()
}
/// (2.21): Angular dynamics J ω̇ = −ω × Jω + F2 u.
pub fn eq_2_21(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    open_loop(ctx, ModelPart::AngularDynamics).as_conformance()
}
/// (2.22): The GTM model: ṗ = v, m v̇ = −mg e3 + R F1 u, Ṙ = R S(ω), J ω̇ = −ω × Jω + F2 u.
pub fn eq_2_22(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    open_loop(ctx, ModelPart::Model).as_conformance()
}

// ---------------------------------------------------------------------------------------------
// Static hover: (4.1) and Def 4.1
// ---------------------------------------------------------------------------------------------

/// The hover equilibrium of (4.7): u = scale·δ b̂, R = R_Z(yaw) R_b (so R d⋆ = e3), v = ω = 0.
fn hover_state(rig: &Rig, yaw: f64, scale: f64) -> (State<f64>, RotorVector<f64>) {
    let r = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), yaw).into_inner()
        * rb_rotation(&rig.hover.d_star);
    let delta = scale * rig.hover.hover_scale(&rig.platform);
    let mut u = RotorVector::zeros();
    for i in 0..rig.n() {
        u[i] = delta * rig.hover.b_hat[i];
    }
    (State::at_rest(Vector3::zeros(), r), u)
}

/// (4.1): at v = 0, ω = 0, the plant gives m v̇ = R(F1 u − mg Rᵀe3) and J ω̇ = F2 u for every (R, u),
/// so "equilibrium ⇔ F1 u = mg Rᵀe3 and F2 u = 0"; and the hover input (4.7) is an equilibrium.
pub fn eq_4_1(ctx: &AuditContext) -> Outcome {
    eq_4_1_scaled(ctx, 1.0)
}

/// (4.1) with the hover input scaled (the negative control uses 1.01: a 1 % thrust excess).
pub fn eq_4_1_scaled(ctx: &AuditContext, scale: f64) -> Outcome {
    let Some(rig) = Rig::of(ctx) else {
        return outside_class();
    };
    let (m, g) = (rig.platform.mass, rig.platform.gravity);
    identity_on_samples(
        ctx,
        "(4.1)",
        "audited platform; random R (Haar) and u ~ U[0, 3δ]; plus the hover input δ b̂ at a random yaw",
        |rng| {
            let s = State::at_rest(Vector3::zeros(), super::sample::rotation(rng).into_inner());
            let u = random_input(&rig, rng);
            let d = rig.ctrl.plant.derivative(&s, &u);
            let f1u = rig.f1_times(u.as_slice());
            let lin = rel(
                (d.v_dot * m).as_slice(),
                (s.r * (f1u - m * g * s.r.transpose() * Vector3::z())).as_slice(),
            );
            let ang = rel(
                (rig.platform.inertia * d.omega_dot).as_slice(),
                rig.f2_times(u.as_slice()).as_slice(),
            );
            let (h, uh) = hover_state(&rig, rng.random_range(0.0..std::f64::consts::TAU), scale);
            let dh = rig.ctrl.plant.derivative(&h, &uh);
            let eq = (dh.v_dot.norm() / g)
                .max(dh.omega_dot.norm())
                .max(dh.p_dot.norm())
                .max(dh.omega.norm());
            let mut p = open_loop_point(&rig, &s, &u);
            p["hover_state"] = state_json(&h);
            p["hover_input"] = json!(&uh.as_slice()[..rig.n()]);
            p["hover_v_dot"] = vec_json(&dh.v_dot);
            (lin.max(ang).max(eq), p)
        },
    )
}

/// Def 4.1: static hover is "a locally stable forced equilibrium of (2.22) for some R and constant u".
///
/// The equilibrium exists ((4.1) with (4.7)), but under a constant u it is not stable: a tiny
/// angular-velocity perturbation is never corrected (ω̇ = J⁻¹(−ω × Jω) ≈ 0), the thrust direction
/// drifts and the position diverges. Stability needs feedback (Ch. 5–6); (4.1), which the text calls
/// an equivalent definition, states only the equilibrium.
pub fn def_4_1(ctx: &AuditContext) -> Outcome {
    let Some(rig) = Rig::of(ctx) else {
        return outside_class();
    };
    let eq = eq_4_1(ctx);
    let (h, u) = hover_state(&rig, 0.0, 1.0);
    let eps = 1e-6;
    let mut s0 = h;
    s0.omega = Vector3::new(eps, 0.0, 0.0);
    let (dt, steps) = (0.01, 2000);
    let plant = rig.ctrl.plant;
    let deviation = |s: &State<f64>| {
        s.p.norm() + s.v.norm() + log_so3(&(h.r.transpose() * s.r)).norm() + s.omega.norm()
    };
    let mut open = s0;
    let reference = Reference::hover_at(Vector3::zeros());
    let mut closed = s0;
    for _ in 0..steps {
        open = rkmk4_step(&open, dt, |x| plant.derivative(x, &u));
        let uc = rig.ctrl.control(&closed, &reference);
        closed = rkmk4_step(&closed, dt, |x| plant.derivative(x, &uc));
    }
    let t = dt * steps as f64;
    let (open_growth, closed_growth) = (deviation(&open) / eps, deviation(&closed) / eps);
    let lin = linearize(&rig.ctrl, &reference);
    let evidence = json!({
        "equilibrium_check_4_1": { "verdict": eq.verdict.as_str(), "summary": eq.summary },
        "perturbation": "ω(0) = 1e-6 e1 rad/s at the hover equilibrium (4.7), R(0) = R_b",
        "horizon_s": t, "step_s": dt,
        "open_loop_constant_u_deviation_growth": open_growth,
        "closed_loop_thesis_law_deviation_growth": closed_growth,
        "closed_loop_linearisation_hurwitz": lin.is_hurwitz(),
        "closed_loop_slowest_rate": lin.slowest_rate(),
        "readings": {
            "Def 4.1 literal": "locally stable equilibrium of (2.22) under a constant input u",
            "(4.1), called equivalent": "equilibrium conditions only (v = 0, F1u = mgRᵀe3, ω = 0, F2u = 0); stability comes from the feedback of Ch. 5",
        },
    });
    if eq.verdict != crate::judge::Verdict::Verified {
        return Outcome::violated(
            "the hover input (4.7) is not an equilibrium of the plant".to_string(),
            evidence.clone(),
            eq.counterexample.unwrap_or(evidence),
        );
    }
    if open_growth > 10.0 {
        Outcome::inconsistent(
            format!(
                "the hover equilibrium exists ((4.1), (4.7)), but it is not stable under a constant u: a 1e-6 rad/s perturbation grows {open_growth:.1e}-fold in {t} s open loop \
                 (closed loop under the thesis law: {closed_growth:.2e}-fold; linearisation Hurwitz = {}); (4.1), the 'equivalent definition', has no stability — the stability in Def 4.1 can only mean under feedback",
                lin.is_hurwitz()
            ),
            evidence,
        )
    } else {
        Outcome::verified(
            format!(
                "the hover equilibrium exists and stayed within {open_growth:.2}× a 1e-6 perturbation open loop over {t} s"
            ),
            evidence,
        )
    }
}

// ---------------------------------------------------------------------------------------------
// Closed loops (5.18), (5.22), (6.2), (7.1)
// ---------------------------------------------------------------------------------------------

/// The closed loop at one state: the plant under u_r, the controller's terms, and the exact time
/// derivatives of e_R and R_d along the flow (dual numbers through the controller).
struct ClosedLoop {
    t: ControlTerms<f64>,
    d: Tangent<f64>,
    e_r_dot: Vector3<f64>,
    omega_d: Vector3<f64>,
    /// ‖R_dᵀṘ_d + (R_dᵀṘ_d)ᵀ‖: zero when Ṙ_d is tangent to SO(3).
    rd_skew_defect: f64,
}

fn closed_loop(rig: &Rig, s: &State<f64>, r: &Reference<f64>) -> ClosedLoop {
    let t = rig.ctrl.evaluate(s, r, None);
    let d = rig.ctrl.plant.derivative(s, &t.u_r);
    let cd: HoverController<Dual64> = rig.ctrl.cast();
    let rd: Reference<Dual64> = r.cast();
    let r_dot = s.r * skew(&s.omega);
    let dual = |x: f64, e: f64| Dual64::new(x, e);
    let sd = State {
        p: Vector3::from_fn(|i, _| dual(s.p[i], d.p_dot[i])),
        v: Vector3::from_fn(|i, _| dual(s.v[i], d.v_dot[i])),
        r: Matrix3::from_fn(|i, j| dual(s.r[(i, j)], r_dot[(i, j)])),
        omega: Vector3::from_fn(|i, _| dual(s.omega[i], d.omega_dot[i])),
    };
    let td = cd.evaluate(&sd, &rd, None);
    let r_d = td.r_d.map(|x| x.re);
    let r_d_dot = td.r_d.map(|x| x.eps);
    let w = r_d.transpose() * r_d_dot;
    ClosedLoop {
        t,
        d,
        e_r_dot: td.e_r.map(|x| x.eps),
        omega_d: vee(&w),
        rd_skew_defect: (w + w.transpose()).norm(),
    }
}

/// ė_R = C(R_dᵀR) e_ω with C = ½(Tr[RᵀR_d] I − RᵀR_d) (C.2), e_ω = ω − RᵀR_d ω_d (C.7).
fn attitude_error_rate_from_text(
    r: &Matrix3<f64>,
    r_d: &Matrix3<f64>,
    omega: &Vector3<f64>,
    omega_d: &Vector3<f64>,
) -> Vector3<f64> {
    let q = r.transpose() * r_d;
    let c = (Matrix3::identity() * q.trace() - q) * 0.5;
    c * (omega - q * omega_d)
}

/// Which printed closed loop to compare with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClosedLoopForm {
    /// (5.18): J ω̇ = −ω × Jω + τ_r.
    Attitude,
    /// (5.22): ė_p = v, v̇ = (−mg e3 + f_r + X + P⋆⊥RF1F2†τ_r)/m, ė_R = C e_ω, ω̇ = J⁻¹(−ω × Jω + τ_r).
    ErrorCoordinates,
    /// (6.2): m v̇ = −K_p e_p − K_v v + X + P⋆⊥RF1F2†(S(ω)Jω − K_R e_R − K_ω ω), ė_R = C(ω − RᵀR_dω_d), Jω̇ = −K_R e_R − K_ω ω.
    Substituted,
    /// (7.1): ṗ = v, m v̇ = −mg e3 + f_r + X + P⋆⊥RF1F2†τ_r, Ṙ = R S(ω), J ω̇ = −ω × Jω + τ_r.
    Manifold,
}

/// A closed-loop form against the plant under u_r. `tau_map` transforms the τ_r that enters the
/// printed right-hand side (identity for the check; the negative control flips its sign).
pub fn closed_loop_form(
    ctx: &AuditContext,
    form: ClosedLoopForm,
    tau_map: impl Fn(Vector3<f64>) -> Vector3<f64>,
) -> Outcome {
    let Some(rig) = Rig::of(ctx) else {
        return outside_class();
    };
    let (m, g, j) = (
        rig.platform.mass,
        rig.platform.gravity,
        rig.platform.inertia,
    );
    let gains = ctx.gains;
    let salt = match form {
        ClosedLoopForm::Attitude => "(5.18)",
        ClosedLoopForm::ErrorCoordinates => "(5.22)",
        ClosedLoopForm::Substituted => "(6.2)",
        ClosedLoopForm::Manifold => "(7.1)",
    };
    identity_on_samples(
        ctx,
        salt,
        "audited platform and gains, thesis law (5.10), no saturation; random states (R Haar) and references; ė_R and ω_d = (R_dᵀṘ_d)^∨ exact by dual numbers",
        |rng| {
            let (s, r) = (random_state(rng), random_reference(rng));
            let cl = closed_loop(&rig, &s, &r);
            let Some(rd) = desired_attitude_from_text(&cl.t.f_r, &r.heading, &rig.hover.d_star)
            else {
                return (
                    f64::INFINITY,
                    json!({ "state": state_json(&s), "degenerate": true }),
                );
            };
            let e_p = s.p - r.position;
            let e_r = attitude_error_from_text(&s.r, &rd);
            let tau = tau_map(reference_moment_from_text(&gains, &j, &s.omega, &e_r));
            let f_r = super::controller::reference_force_from_text(&gains, m, g, &e_p, &s.v);
            let fc = s.r * rig.hover.d_star;
            let x = fc * fc.dot(&f_r) - f_r;
            let spurious = spurious_force_from_text(&rig, &s.r, &tau);
            let (d, jw) = (&cl.d, j * cl.d.omega_dot);
            let attitude = rel(
                jw.as_slice(),
                (-s.omega.cross(&(j * s.omega)) + tau).as_slice(),
            );
            let force = rel(
                (d.v_dot * m).as_slice(),
                (-m * g * Vector3::z() + f_r + x + spurious).as_slice(),
            );
            let e_r_rate = rel(
                cl.e_r_dot.as_slice(),
                attitude_error_rate_from_text(&s.r, &rd, &s.omega, &cl.omega_d).as_slice(),
            )
            .max(cl.rd_skew_defect / (1.0 + cl.omega_d.norm()));
            let res = match form {
                ClosedLoopForm::Attitude => attitude,
                ClosedLoopForm::ErrorCoordinates => attitude
                    .max(force)
                    .max(e_r_rate)
                    .max(rel(d.p_dot.as_slice(), s.v.as_slice())),
                ClosedLoopForm::Substituted => {
                    let rhs_v = -gains.kp * e_p - gains.kv * s.v + x + spurious;
                    let rhs_w = tau_map(-gains.kr * e_r - gains.kw * s.omega);
                    rel((d.v_dot * m).as_slice(), rhs_v.as_slice())
                        .max(e_r_rate)
                        .max(rel(jw.as_slice(), rhs_w.as_slice()))
                }
                ClosedLoopForm::Manifold => attitude
                    .max(force)
                    .max(rel(d.p_dot.as_slice(), s.v.as_slice()))
                    .max(rel(d.omega.as_slice(), s.omega.as_slice())),
            };
            let mut p = json!({ "state": state_json(&s), "reference": super::controller::reference_json(&r) });
            p["R_d"] = mat_json(&rd);
            p["tau_r"] = vec_json(&tau);
            p["omega_d"] = vec_json(&cl.omega_d);
            (res, p)
        },
    )
}

/// (5.18): Attitude closed loop J ω̇ = −ω × Jω + τ_r.
pub fn eq_5_18(ctx: &AuditContext) -> Outcome {
    closed_loop_form(ctx, ClosedLoopForm::Attitude, |t| t)
}
/// (5.22): Closed loop: ė_p = v, v̇ = (−mg e3 + f_r + X + P⋆⊥RF1F2†τ_r)/m, ė_R = C e_ω, ω̇ = J⁻¹(−ω × Jω + τ_r).
pub fn eq_5_22(ctx: &AuditContext) -> Outcome {
    closed_loop_form(ctx, ClosedLoopForm::ErrorCoordinates, |t| t)
}
/// (6.2): Closed loop with (5.4), (5.10): m v̇ = −K_p e_p − K_v v + X + P⋆⊥RF1F2†(S(ω)Jω − K_R e_R − K_ω ω), ė_R = C(ω − RᵀR_dω_d), J ω̇ = −K_R e_R − K_ω ω.
pub fn eq_6_2(ctx: &AuditContext) -> Outcome {
    closed_loop_form(ctx, ClosedLoopForm::Substituted, |t| t)
}
/// (7.1): Closed loop of (2.22) under u_r: ṗ = v, m v̇ = −mg e3 + f_r + X + P⋆⊥RF1F2†τ_r, Ṙ = R S(ω), J ω̇ = −ω × Jω + τ_r.
pub fn eq_7_1(ctx: &AuditContext) -> Outcome {
    closed_loop_form(ctx, ClosedLoopForm::Manifold, |t| t)
}

// ---------------------------------------------------------------------------------------------
// Prop 6.1 by Lyapunov's indirect method
// ---------------------------------------------------------------------------------------------

/// Prop 6.1: "under (6.7) and (6.8)–(6.11) the origin of (6.6) is locally exponentially stable".
///
/// The conclusion is checked independently of the thesis's proof: the exact 12 × 12 Jacobian of the
/// closed loop at hover (dual numbers through the controller and plant) is Hurwitz ⇒ local
/// exponential stability (Lyapunov's indirect method). The premises are evaluated by `bounds`: for
/// the thesis gains (6.11) cannot be met (obstruction certificate), so the conclusion holds for
/// these gains although the proof does not cover them.
pub fn prop_6_1(ctx: &AuditContext) -> Outcome {
    prop_6_1_with(ctx, |_| {})
}

/// Prop 6.1 with the controller modified before linearising (the negative control destabilises it).
pub fn prop_6_1_with(ctx: &AuditContext, modify: impl Fn(&mut HoverController<f64>)) -> Outcome {
    let Some(rig) = Rig::of(ctx) else {
        return outside_class();
    };
    let mut ctrl = rig.ctrl;
    modify(&mut ctrl);
    let reference = Reference::hover_at(Vector3::new(1.0, -2.0, 3.0));
    let lin = linearize(&ctrl, &reference);
    let eig: Vec<[f64; 2]> = lin.eigenvalues.iter().map(|l| [l.re, l.im]).collect();
    let premises = premises_json(ctx);
    let premises_feasible = premises["final_condition_6_11_satisfiable"].as_bool();
    let evidence = json!({
        "method": "Lyapunov's indirect method: exact Jacobian (num-dual DualSVec64<12>) of the closed loop (thesis law, no saturation) at hover, coordinates (e_p, v, ξ, ω) with R = R_eq exp(S(ξ))",
        "eigenvalues_re_im": eig,
        "spectral_abscissa": lin.spectral_abscissa(),
        "slowest_rate": lin.slowest_rate(),
        "hurwitz": lin.is_hurwitz(),
        "residual_at_origin": lin.residual_at_origin,
        "gains": { "kp": ctrl.gains.kp, "kv": ctrl.gains.kv, "kR": ctrl.gains.kr, "kw": ctrl.gains.kw },
        "premises": premises,
        "not_established_here": "that 𝒟 (6.12) is a region where stability is guaranteed (audited by the Sec. 6.5 / region claims)",
    });
    if lin.residual_at_origin > 1e-9 || !lin.is_hurwitz() {
        let worst = lin
            .eigenvalues
            .first()
            .map_or([f64::NAN, f64::NAN], |l| [l.re, l.im]);
        return Outcome::violated(
            format!(
                "the closed-loop Jacobian at hover is not Hurwitz (max Re λ = {:.4}; residual at origin {:.1e}): the origin is not locally exponentially stable for these gains",
                lin.spectral_abscissa(),
                lin.residual_at_origin
            ),
            evidence,
            json!({ "gains": { "kp": ctrl.gains.kp, "kv": ctrl.gains.kv, "kR": ctrl.gains.kr, "kw": ctrl.gains.kw }, "eigenvalue": worst, "reference": [1.0, -2.0, 3.0] }),
        );
    }
    // Sec. 4.1's 𝒰 (thrust limits): an equilibrium the saturated plant cannot hold is not called
    // stable, whatever the unsaturated linearisation says (issue 18, bug 7).
    if let Some(t) = model::analysis::hover_input_within_thrust_limits(&ctx.platform)
        && !t.within
    {
        return Outcome::not_checked(format!(
            "{}: the saturated plant cannot hold the hover equilibrium{}, so Prop 6.1 (analysed without saturation) says nothing about this platform",
            t.describe(),
            if t.decided {
                ""
            } else {
                " (no in-limits hover input found by the direction search)"
            }
        ));
    }
    if premises_feasible == Some(false) {
        // The proposition is an implication: with (6.11) unsatisfiable for the audited gains it does
        // not apply to them (not violated); the conclusion holds for another reason.
        return Outcome::undischarged(
            format!(
                "premise (6.11) cannot be met for these gains (bounds obstruction certificate over every admissible c1, c2), so the proposition does not cover them; its conclusion, LES at hover, holds by linearisation instead (Jacobian Hurwitz, slowest rate {:.4} 1/s), with no region established",
                lin.slowest_rate()
            ),
            evidence.clone(),
            json!({ "premise": "(6.11)", "gains": { "kp": ctrl.gains.kp, "kv": ctrl.gains.kv, "kR": ctrl.gains.kr, "kw": ctrl.gains.kw }, "premises": evidence["premises"].clone() }),
        );
    }
    let caveat = match premises_feasible {
        Some(true) => "and the premises (6.8)–(6.11) are satisfiable for these gains",
        _ => "the premises could not be evaluated (see evidence)",
    };
    Outcome::verified(
        format!(
            "conclusion (local exponential stability at hover) verified by linearisation: Jacobian Hurwitz, slowest rate {:.4} 1/s; {caveat}; the region-𝒟 part is not established by this check",
            lin.slowest_rate()
        ),
        evidence,
    )
}

/// The premises (6.8)–(6.11) as `bounds` evaluates them (working W2 form).
fn premises_json(ctx: &AuditContext) -> Value {
    let plant = match PlantConstants::from_platform(&ctx.platform) {
        Ok(p) => p,
        Err(e) => return json!({ "error": e.to_string() }),
    };
    let an = Analysis::new(plant, ctx.gains, ctx.params);
    let variant = W2Variant::WORKING;
    let c1 = an.c1_interval();
    let c2 = an.c2_interval(variant);
    let obstruction = an.obstruction(variant, bounds::region::Criterion::Final, false);
    let satisfiable = match (&c1, &c2, &obstruction) {
        (Err(_), _, _) | (_, Err(_), _) => Some(false),
        (_, _, Some(o)) if o.impossible => Some(false),
        (Ok(a), Ok(b), _) => {
            // Not certified impossible: try a grid of (c1, c2).
            let mut found = false;
            for i in 1..40 {
                for k in 0..=40 {
                    let c1v = a.upper * f64::from(i) / 40.0;
                    let c2v = b.lower + (b.upper - b.lower) * f64::from(k) / 40.0;
                    if an.final_condition(c1v, c2v, variant).holds {
                        found = true;
                    }
                }
            }
            found.then_some(true)
        }
    };
    json!({
        "w2_variant": format!("{variant:?}"),
        "c1_interval_6_8": c1.as_ref().map(|i| json!([0.0, i.upper])).unwrap_or_else(|e| json!(format!("{e:?}"))),
        "c2_interval_6_9_6_10": c2.as_ref().map(|i| json!([i.lower, i.upper])).unwrap_or_else(|e| json!(format!("{e:?}"))),
        "obstruction_6_11": obstruction,
        "final_condition_6_11_satisfiable": satisfiable,
        "params": { "psi": ctx.params.psi, "delta": ctx.params.delta, "omega_max": ctx.params.omega_max, "ep_max": ctx.params.ep_max },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
    }

    /// Prop 6.1's evidence: the slowest rate of the exact linearisation at hover (its verdict is pinned
    /// by tests/reviewed_verdicts.tsv).
    #[test]
    fn prop_6_1_reports_the_slowest_rate() {
        let p = prop_6_1(&ctx());
        assert!((p.evidence["slowest_rate"].as_f64().unwrap() - 0.3433).abs() < 1e-3);
    }

    #[test]
    fn negative_controls_are_flagged() {
        let c = ctx();
        assert_eq!(
            closed_loop_form(&c, ClosedLoopForm::Attitude, |t| -t).verdict,
            Verdict::Violated,
            "sign-flipped τ_r"
        );
        assert_eq!(
            closed_loop_form(&c, ClosedLoopForm::Substituted, |t| -t).verdict,
            Verdict::Violated
        );
        assert_eq!(
            closed_loop_form(&c, ClosedLoopForm::ErrorCoordinates, |t| t * 1.01).verdict,
            Verdict::Violated
        );
        assert_eq!(
            eq_4_1_scaled(&c, 1.01).verdict,
            Verdict::Violated,
            "1 % thrust excess"
        );
        let no_gyro = open_loop_with(&c, ModelPart::AngularDynamics, |rig, s, u| {
            let mut d = rig.ctrl.plant.derivative(s, u);
            d.omega_dot +=
                rig.ctrl.plant.inertia_inv * s.omega.cross(&(rig.ctrl.plant.inertia * s.omega));
            d
        });
        assert_eq!(no_gyro.verdict, Verdict::Violated, "dropping −ω × Jω");
        let unstable = prop_6_1_with(&c, |k| k.gains.kw = -0.7);
        assert_eq!(unstable.verdict, Verdict::Violated, "a destabilising k_ω");
        assert!(unstable.counterexample.is_some());
    }
}
