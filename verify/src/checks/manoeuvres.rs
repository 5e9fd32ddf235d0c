//! The control objectives (5.1), (5.3), (5.7), (5.23) and the Ch. 7 manoeuvres (7.7), (7.8), Sec. 7.3.
//!
//! The three built-in manoeuvres (`model::simulation::Scenario::builtin`: thesis law, saturation on,
//! noise off, 2 ms zero-order hold, RKMK4) are flown once per process and shared by every claim;
//! `Section73Evidence` lines the printed numbers up with the computed ones and these checks judge them,
//! each with its tolerance stated. Claims about the thesis's own simulations need the thesis platform.

use std::cmp::Ordering;
use std::sync::OnceLock;

use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use model::controller::Reference;
use model::simulation::{LogRow, Scenario, Section73Evidence, Simulator, Summary};
use model::so3::exp_so3;
use model::{Platform, State};

use super::controller::{Rig, outside_class, random_reference, reference_json, state_json};
use super::sample::mat_json;
use super::{identity_on_samples, rel};
use crate::judge::{AuditContext, Outcome};

/// The three manoeuvres: their summaries, their last logged instants, and the Sec. 7.3 evidence.
pub struct Manoeuvres {
    pub evidence: Section73Evidence,
    pub last: Vec<LogRow>,
    pub scenarios: Vec<Scenario>,
}

static RUNS: OnceLock<Result<Manoeuvres, String>> = OnceLock::new();

/// The manoeuvres, flown on first use (deterministic: no noise, fixed step).
pub fn manoeuvres() -> Result<&'static Manoeuvres, String> {
    RUNS.get_or_init(|| {
        let mut summaries = Vec::new();
        let (mut last, mut scenarios) = (Vec::new(), Vec::new());
        for name in model::simulation::BUILTIN_SCENARIOS {
            let sc =
                Scenario::builtin(name).ok_or_else(|| format!("no built-in scenario {name}"))?;
            let sim = Simulator::new(&sc).map_err(|e| e.to_string())?;
            let mut row: Option<LogRow> = None;
            summaries.push(sim.run_from(&sim.initial, |r| row = Some(*r)));
            last.push(row.ok_or_else(|| format!("{name}: empty log"))?);
            scenarios.push(sc);
        }
        let s3 = summaries.pop().expect("three");
        let s2 = summaries.pop().expect("three");
        let s1 = summaries.pop().expect("three");
        Ok(Manoeuvres {
            evidence: Section73Evidence::from_summaries(s1, s2, s3),
            last,
            scenarios,
        })
    })
    .as_ref()
    .map_err(Clone::clone)
}

fn summary(m: &Manoeuvres, i: usize) -> &Summary {
    &m.evidence.summaries[i]
}

/// The thesis-platform gate and the runs, or the outcome to return instead.
fn thesis_runs(ctx: &AuditContext) -> Result<&'static Manoeuvres, Outcome> {
    if let Some(o) = ctx.require_thesis_platform() {
        return Err(o);
    }
    manoeuvres()
        .map_err(|e| Outcome::not_checked(format!("the Ch. 7 manoeuvres could not be flown: {e}")))
}

/// The final instant of a run as a state, and (p̈, ω̇) there under the applied input.
fn final_rates(m: &Manoeuvres, i: usize) -> (f64, f64) {
    let row = &m.last[i];
    let rig = Rig::new(&Platform::thesis_quadrotor(), &m.scenarios[i].gains)
        .expect("thesis platform is hoverable");
    let s = State {
        p: Vector3::from(row.p),
        v: Vector3::from(row.v),
        r: exp_so3(&Vector3::from(row.rotation_vector)),
        omega: Vector3::from(row.omega),
    };
    let mut u = model::RotorVector::zeros();
    for k in 0..rig.n() {
        u[k] = row.u[k];
    }
    let d = rig.ctrl.plant.derivative(&s, &u);
    (d.v_dot.norm(), d.omega_dot.norm())
}

// ---------------------------------------------------------------------------------------------
// The objectives (5.1), (5.3), (5.7), (5.23)
// ---------------------------------------------------------------------------------------------

/// Tolerances at the last instant of each manoeuvre (after 25, 30, 15 s).
const FINAL_POSITION_FRACTION: f64 = 0.02; // of the largest position error: the simulator's 2 % settling band
const FINAL_SPEED: f64 = 0.01; // m/s
const FINAL_ACCELERATION: f64 = 0.01; // m/s²
const FINAL_PSI: f64 = 1e-4;
const FINAL_ANGULAR_SPEED: f64 = 1e-2; // rad/s
const FINAL_ANGULAR_ACCELERATION: f64 = 1e-2; // rad/s²

/// What an objective asks to vanish.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Objective {
    /// (5.1): p → p_r, R → R_d.
    Pose,
    /// (5.3): (p, ṗ, p̈) → (p_r, 0, 0).
    Translation,
    /// (5.7): (R, ω, ω̇) → (R_d, 0, 0).
    Attitude,
    /// (5.23): (e_p, v, e_R, ω) → 0.
    Errors,
}

/// At the objective point (p_r, 0, R_d, 0) of random references: e_p = 0, Ψ = 0, e_R = 0 and the
/// closed loop is at rest (ṗ = v̇ = ω̇ = 0) — the objective is an equilibrium, so it is attainable.
fn objective_is_equilibrium(ctx: &AuditContext, rig: &Rig, salt: &str) -> Outcome {
    identity_on_samples(
        ctx,
        salt,
        "audited platform and gains; random references p_r, r̂1; state (p_r, 0, R_d(p_r, 0), 0)",
        |rng: &mut ChaCha8Rng| {
            let r = random_reference(rng);
            let s = objective_state(rig, &r);
            let t = rig.ctrl.evaluate(&s, &r, None);
            let d = rig.ctrl.plant.derivative(&s, &t.u_r);
            let g = rig.platform.gravity;
            let res = t
                .e_p
                .norm()
                .max(t.psi.abs())
                .max(t.e_r.norm())
                .max(d.v_dot.norm() / g)
                .max(d.omega_dot.norm());
            (
                res,
                json!({ "reference": reference_json(&r), "state": state_json(&s) }),
            )
        },
    )
}

fn objective_state(rig: &Rig, r: &Reference<f64>) -> State<f64> {
    let mut flags = Default::default();
    let probe = State::at_rest(r.position, nalgebra::Matrix3::identity());
    let (_, r_d) = rig.ctrl.desired_attitude(&probe, r, &mut flags);
    State::at_rest(r.position, r_d)
}

/// A control objective: consistent (its target is a closed-loop equilibrium) and attained at the end
/// of each Ch. 7 manoeuvre to the stated tolerances. (5.23) additionally: its target set
/// {e_R = 0} also holds at R = R_d exp(π S(d⋆)) (Ψ = 2), a closed-loop equilibrium with R ≠ R_d.
pub fn objective(ctx: &AuditContext, which: Objective) -> Outcome {
    let Some(rig) = Rig::of(ctx) else {
        return outside_class();
    };
    let salt = match which {
        Objective::Pose => "(5.1)",
        Objective::Translation => "(5.3)",
        Objective::Attitude => "(5.7)",
        Objective::Errors => "(5.23)",
    };
    let eq = objective_is_equilibrium(ctx, &rig, salt);
    let mut evidence = json!({
        "objective_point_is_equilibrium": { "verdict": eq.verdict.as_str(), "summary": eq.summary, "evidence": eq.evidence },
    });
    if eq.verdict != crate::judge::Verdict::Verified {
        return Outcome::violated(
            format!(
                "the objective's target is not a closed-loop equilibrium: {}",
                eq.summary
            ),
            evidence,
            eq.counterexample.unwrap_or(Value::Null),
        );
    }
    let mut attained = String::from("not simulated (not the thesis platform)");
    let mut failures = Vec::new();
    if ctx.thesis_platform {
        match manoeuvres() {
            Ok(m) => {
                let mut runs = Vec::new();
                for i in 0..3 {
                    let s = summary(m, i);
                    let f = &s.final_errors;
                    let (acc, ang_acc) = final_rates(m, i);
                    let pos_tol = FINAL_POSITION_FRACTION * s.max_position_error.value.max(1e-3);
                    let mut checks: Vec<(&str, f64, f64)> = Vec::new();
                    if matches!(
                        which,
                        Objective::Pose | Objective::Translation | Objective::Errors
                    ) {
                        checks.push(("position_error_m", f.position_error, pos_tol));
                    }
                    if matches!(which, Objective::Translation | Objective::Errors) {
                        checks.push(("speed_m_s", f.speed, FINAL_SPEED));
                    }
                    if which == Objective::Translation {
                        checks.push(("acceleration_m_s2", acc, FINAL_ACCELERATION));
                    }
                    if matches!(which, Objective::Pose | Objective::Attitude) {
                        checks.push(("psi", f.psi, FINAL_PSI));
                    }
                    if which == Objective::Errors {
                        checks.push(("attitude_error_norm", f.attitude_error, FINAL_PSI));
                    }
                    if matches!(which, Objective::Attitude | Objective::Errors) {
                        checks.push(("angular_speed_rad_s", f.angular_speed, FINAL_ANGULAR_SPEED));
                    }
                    if which == Objective::Attitude {
                        checks.push((
                            "angular_acceleration_rad_s2",
                            ang_acc,
                            FINAL_ANGULAR_ACCELERATION,
                        ));
                    }
                    for (name, v, tol) in &checks {
                        // A NaN is a failure too: only v ≤ tol passes.
                        let within =
                            matches!(v.partial_cmp(tol), Some(Ordering::Less | Ordering::Equal));
                        if !within {
                            failures.push(json!({ "scenario": s.scenario, "quantity": name, "value": v, "tolerance": tol }));
                        }
                    }
                    runs.push(json!({
                        "scenario": s.scenario, "t_final": f.t,
                        "final": checks.iter().map(|(n, v, t)| json!({ "quantity": n, "value": v, "tolerance": t })).collect::<Vec<_>>(),
                    }));
                }
                evidence["manoeuvres"] = json!(runs);
                attained = if failures.is_empty() {
                    "attained at the last instant of 7.3.1, 7.3.2 and 7.3.3 to the stated tolerances".into()
                } else {
                    format!("NOT attained in {} case(s)", failures.len())
                };
            }
            Err(e) => attained = format!("manoeuvres not flown: {e}"),
        }
    }
    evidence["tolerances"] = json!({
        "final_position_error": "2 % of the run's largest position error (the settling band of the simulation summary)", "speed_m_s": FINAL_SPEED,
        "acceleration_m_s2": FINAL_ACCELERATION, "psi": FINAL_PSI, "attitude_error": FINAL_PSI,
        "angular_speed_rad_s": FINAL_ANGULAR_SPEED, "angular_acceleration_rad_s2": FINAL_ANGULAR_ACCELERATION,
    });
    if !failures.is_empty() {
        return Outcome::violated(
            format!(
                "the objective's target is an equilibrium, but the manoeuvres do not reach it: {attained}"
            ),
            evidence,
            json!(failures),
        );
    }
    if which == Objective::Errors
        && let Some(half_turn) = half_turn_equilibrium(&rig)
    {
        evidence["half_turn_equilibrium"] = half_turn.clone();
        return Outcome::inconsistent(
            format!(
                "(5.23) is said to formalise (5.3) and (5.7), but its target {{e_R = 0}} also contains R = R_d exp(π S(d⋆)) (Ψ = 2, R ≠ R_d), itself a closed-loop equilibrium \
                     (‖ẋ‖ = {:.1e}); on {{Ψ < 2}} (e.g. L_1 of Ch. 6) the two agree; objective point an equilibrium, {attained}",
                half_turn["closed_loop_derivative_norm"]
                    .as_f64()
                    .unwrap_or(f64::NAN)
            ),
            evidence,
        );
    }
    Outcome::verified(
        format!(
            "the objective's target is a closed-loop equilibrium ({}); {attained}",
            eq.summary
        ),
        evidence,
    )
}

/// The state (p_r, 0, R_d exp(π S(d⋆)), 0) at a fixed reference: e_R = 0, Ψ = 2, and the closed loop at rest.
fn half_turn_equilibrium(rig: &Rig) -> Option<Value> {
    let r = Reference::hover_at(Vector3::new(1.0, 2.0, 3.0));
    let mut s = objective_state(rig, &r);
    let r_d = s.r;
    s.r = r_d * exp_so3(&(rig.hover.d_star * std::f64::consts::PI));
    let t = rig.ctrl.evaluate(&s, &r, None);
    let d = rig.ctrl.plant.derivative(&s, &t.u_r);
    let rate = d
        .v_dot
        .norm()
        .max(d.omega_dot.norm())
        .max(d.p_dot.norm())
        .max(d.omega.norm());
    (t.e_r.norm() < 1e-9 && (t.psi - 2.0).abs() < 1e-9 && rate < 1e-9).then(|| {
        json!({
            "reference": reference_json(&r), "R_d": mat_json(&r_d), "R": mat_json(&s.r),
            "psi": t.psi, "e_R_norm": t.e_r.norm(), "closed_loop_derivative_norm": rate,
        })
    })
}

/// (5.1): Control objective: p(t) → p_r and R(t) → R_d(t).
pub fn eq_5_1(ctx: &AuditContext) -> Outcome {
    objective(ctx, Objective::Pose)
}
/// (5.3): Translational task: (p, ṗ, p̈) → (p_r, 0, 0).
pub fn eq_5_3(ctx: &AuditContext) -> Outcome {
    objective(ctx, Objective::Translation)
}
/// (5.7): Attitude objective: (R, ω, ω̇) → (R_d, 0, 0).
pub fn eq_5_7(ctx: &AuditContext) -> Outcome {
    objective(ctx, Objective::Attitude)
}
/// (5.23): Objective: (e_p, v, e_R, ω) → 0.
pub fn eq_5_23(ctx: &AuditContext) -> Outcome {
    objective(ctx, Objective::Errors)
}

// ---------------------------------------------------------------------------------------------
// The manoeuvres (7.7), (7.8)
// ---------------------------------------------------------------------------------------------

/// A manoeuvre's printed set-up against the built-in scenario, and its end point against p_r.
fn manoeuvre_setup(
    ctx: &AuditContext,
    index: usize,
    printed_p0: [f64; 3],
    printed_pr: [f64; 3],
    printed_duration: f64,
) -> Outcome {
    let m = match thesis_runs(ctx) {
        Ok(m) => m,
        Err(o) => return o,
    };
    let sc = &m.scenarios[index];
    let s = summary(m, index);
    let r0 = sc
        .initial_attitude()
        .map(|r| (r - nalgebra::Matrix3::identity()).norm())
        .unwrap_or(f64::INFINITY);
    let setup = rel(&sc.initial.position, &printed_p0)
        .max(rel(&sc.initial.velocity, &[0.0; 3]))
        .max(rel(&sc.initial.angular_velocity, &[0.0; 3]))
        .max(r0)
        .max(rel(&sc.reference.position, &printed_pr))
        .max(rel(&sc.reference.heading, &[1.0, 0.0, 0.0]))
        .max((sc.duration - printed_duration).abs());
    let tol = FINAL_POSITION_FRACTION * s.initial_position_error;
    let evidence = json!({
        "printed": { "p0": printed_p0, "v0": [0, 0, 0], "R0": "I", "omega0": [0, 0, 0], "p_r": printed_pr, "R_r e1": [1, 0, 0], "duration_s": printed_duration },
        "scenario": { "p0": sc.initial.position, "p_r": sc.reference.position, "heading": sc.reference.heading, "duration_s": sc.duration, "control_period_s": sc.control_period },
        "setup_residual": setup,
        "final_position": s.final_errors.p, "final_position_error_m": s.final_errors.position_error,
        "tolerance_m": tol, "tolerance_rule": "2 % of the initial distance to p_r (the settling band)",
    });
    if setup > 0.0 {
        return Outcome::violated(
            format!(
                "the built-in scenario does not match the printed set-up (residual {setup:.3e})"
            ),
            evidence.clone(),
            evidence,
        );
    }
    if s.final_errors.position_error > tol {
        return Outcome::violated(
            format!(
                "the manoeuvre does not reach p_r: final error {:.3e} m > {tol:.3} m",
                s.final_errors.position_error
            ),
            evidence.clone(),
            evidence,
        );
    }
    Outcome::verified(
        format!(
            "the built-in scenario is the printed set-up, and the simulated flight ends {:.2e} m from p_r after {} s (tolerance {tol:.3} m = 2 % of the initial distance)",
            s.final_errors.position_error, sc.duration
        ),
        evidence,
    )
}

/// (7.7): standard manoeuvre.
pub fn eq_7_7(ctx: &AuditContext) -> Outcome {
    manoeuvre_setup(ctx, 0, [0.0; 3], [15.0, 10.0, 20.0], 25.0)
}
/// (7.8): complex manoeuvre.
pub fn eq_7_8(ctx: &AuditContext) -> Outcome {
    manoeuvre_setup(ctx, 1, [0.0, 0.0, 3.0], [50.0, 50.0, 3.0], 30.0)
}

// ---------------------------------------------------------------------------------------------
// Sec. 7.3 claims
// ---------------------------------------------------------------------------------------------

/// "Ψ stays below `bound` throughout" for manoeuvre `index`, at every logged instant (2 ms).
pub fn psi_below(ctx: &AuditContext, index: usize, bound: f64) -> Outcome {
    let m = match thesis_runs(ctx) {
        Ok(m) => m,
        Err(o) => return o,
    };
    let s = summary(m, index);
    let evidence = json!({
        "scenario": s.scenario, "samples": s.samples, "sampler": "every logged control instant (2 ms) of the simulated manoeuvre (thesis law, saturation on, noise off)",
        "max_psi": s.max_psi.value, "t_max_psi_s": s.max_psi.t, "bound": bound, "psi_initial": s.psi_initial,
        "time_psi_above": s.time_psi_above,
    });
    if s.max_psi.value < bound {
        Outcome::holds_on_samples(
            format!(
                "max Ψ = {:.4} (t = {:.3} s) < {bound} at all {} logged instants of {}",
                s.max_psi.value, s.max_psi.t, s.samples, s.scenario
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "Ψ reaches {:.4} ≥ {bound} at t = {:.3} s in {}",
                s.max_psi.value, s.max_psi.t, s.scenario
            ),
            evidence,
            json!({ "scenario": s.scenario, "t": s.max_psi.t, "psi": s.max_psi.value }),
        )
    }
}

/// Sec 7.3.1 psi-below-1: In the standard manoeuvre Ψ stays below 1 throughout, so (6.7) holds.
pub fn sec_7_3_1_psi_below_1(ctx: &AuditContext) -> Outcome {
    psi_below(ctx, 0, 1.0)
}
/// Sec 7.3.2 psi-below-1: In the complex manoeuvre Ψ stays below 1 (reaching high values early), so the stability condition holds.
pub fn sec_7_3_2_psi_below_1(ctx: &AuditContext) -> Outcome {
    psi_below(ctx, 1, 1.0)
}
/// Sec 7.3.3 psi-below-1: In the reorienting manoeuvre (6.7) is respected throughout (Ψ < 1).
pub fn sec_7_3_3_psi_below_1(ctx: &AuditContext) -> Outcome {
    psi_below(ctx, 2, 1.0)
}

/// Sec 7.3.1 no-saturation: "actuator saturation is not invoked; the control inputs remain well within the
/// saturation limits": the commanded thrusts (before the saturation block) against `max_thrust`.
pub fn sec_7_3_1_no_saturation(ctx: &AuditContext) -> Outcome {
    no_saturation_with(ctx, None)
}

/// The no-saturation claim against another upper limit (a test reads the limit as 20 N).
pub fn no_saturation_with(ctx: &AuditContext, max_thrust: Option<f64>) -> Outcome {
    let m = match thesis_runs(ctx) {
        Ok(m) => m,
        Err(o) => return o,
    };
    let e = &m.evidence.inputs_within_limits_7_3_1;
    let s = summary(m, 0);
    let (lo, hi) = (e.thrust_limits[0], max_thrust.unwrap_or(e.thrust_limits[1]));
    let over: Vec<Value> = s
        .rotors
        .iter()
        .filter(|r| r.commanded_thrust_max > hi || r.commanded_thrust_min < lo)
        .map(|r| json!({ "rotor": r.rotor, "commanded_thrust_min_N": r.commanded_thrust_min, "commanded_thrust_max_N": r.commanded_thrust_max,
                          "at_upper_limit_fraction": r.at_upper_limit_fraction, "at_lower_limit_fraction": r.at_lower_limit_fraction }))
        .collect();
    let evidence = json!({
        "commanded_thrust_range_N": [e.commanded_thrust_min, e.commanded_thrust_max], "thrust_limits_N": [lo, hi],
        "saturated_fraction_of_instants": e.saturated_fraction, "samples": s.samples,
    });
    if over.is_empty() {
        Outcome::holds_on_samples(
            format!(
                "commanded thrusts stayed in [{:.2}, {:.2}] N ⊂ [{lo}, {hi}] N at all {} instants",
                e.commanded_thrust_min, e.commanded_thrust_max, s.samples
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "saturation IS invoked: the commanded thrust peaks at {:.2} N > {hi} N and {} rotor(s) are clamped ({:.2} % of instants)",
                e.commanded_thrust_max,
                over.len(),
                100.0 * e.saturated_fraction
            ),
            evidence,
            json!({ "scenario": "7.3.1", "rotors_outside_limits": over }),
        )
    }
}

/// Half a unit of the printed last decimal of Ψ(0) ≈ 0.985.
const PSI0_TOLERANCE: f64 = 0.0005;

/// Sec 7.3.3 psi0-0.985: "an initial attitude error function value of approximately 0.985", against Ψ(0) of the
/// simulated manoeuvre (R(0) = R_X(89°), R_d(0) from the controller), to ±0.0005 (the printed rounding).
pub fn sec_7_3_3_psi0_0_985(ctx: &AuditContext) -> Outcome {
    let m = match thesis_runs(ctx) {
        Ok(m) => m,
        Err(o) => return o,
    };
    let e = m.evidence.initial_psi_7_3_3;
    let exact = 1.0 - 89f64.to_radians().cos();
    let evidence = json!({
        "printed": e.printed, "computed_psi0": e.computed, "one_minus_cos_89deg": exact, "tolerance": PSI0_TOLERANCE,
        "tolerance_rule": "half a unit of the printed third decimal",
        "readings": { "the text's R(0) (89° about x_B, printed matrix)": e.computed, "the text's Ψ(0)": e.printed },
        "R_d0": "from the controller at t = 0 (f_r = mg e3, d⋆ = e3, heading e1)",
    });
    if (e.computed - e.printed).abs() <= PSI0_TOLERANCE {
        Outcome::verified(
            format!(
                "Ψ(0) = {:.6} ≈ {} to ±{PSI0_TOLERANCE}",
                e.computed, e.printed
            ),
            evidence,
        )
    } else {
        Outcome::inconsistent(
            format!(
                "the text's own R(0) (89° about x_B) gives Ψ(0) = {:.6} (= 1 − cos 89°), off the printed ≈ {} by {:.4} (> ±{PSI0_TOLERANCE}, the printed rounding); the text disagrees with itself",
                e.computed,
                e.printed,
                (e.computed - e.printed).abs()
            ),
            evidence,
        )
    }
}

/// What "a significant portion of the manoeuvre" is taken to mean (the thesis gives no number).
const SIGNIFICANT_FRACTION: f64 = 0.10;

/// Sec 7.3.2 saturation-significant: "the inputs remain at the saturation limits for a significant portion of the manoeuvre".
pub fn sec_7_3_2_saturation_significant(ctx: &AuditContext) -> Outcome {
    saturation_significant_with(ctx, SIGNIFICANT_FRACTION)
}

/// The claim with another reading of "significant".
pub fn saturation_significant_with(ctx: &AuditContext, significant: f64) -> Outcome {
    let m = match thesis_runs(ctx) {
        Ok(m) => m,
        Err(o) => return o,
    };
    let s = summary(m, 1);
    let frac = m.evidence.saturated_fraction_7_3_2;
    let duration = m.scenarios[1].duration;
    let evidence = json!({
        "saturated_fraction_of_instants": frac, "saturated_seconds": frac * duration, "duration_s": duration,
        "assumed_threshold": significant, "assumption": "the thesis gives no number for 'a significant portion'; read as ≥ 10 % of the manoeuvre",
        "per_rotor": s.rotors.iter().map(|r| json!({ "rotor": r.rotor, "at_lower": r.at_lower_limit_fraction, "at_upper": r.at_upper_limit_fraction })).collect::<Vec<_>>(),
        "samples": s.samples,
    });
    if frac >= significant {
        Outcome::holds_on_samples(
            format!(
                "a rotor is at a limit during {:.1} % of the manoeuvre (≥ {:.0} %)",
                100.0 * frac,
                100.0 * significant
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "in the reproduction a rotor is at a limit during only {:.1} % of the manoeuvre ({:.2} s of {duration} s), below the {:.0} % read as 'significant' (the thesis gives no number)",
                100.0 * frac,
                frac * duration,
                100.0 * significant
            ),
            evidence,
            json!({ "scenario": "7.3.2", "saturated_fraction": frac }),
        )
    }
}

/// Half a unit of the printed single decimal of Fig. 7.16's values.
const PROJECTION_TOLERANCE: f64 = 0.05;

/// Sec 7.3.2 projection-0.6-then-minus-0.2: (Fig. 7.16) the projection f̂_r·R_r e1 peaks "close to 0.6" and later becomes negative,
/// "approximately −0.2", to ±0.05 (the printed rounding), the peak before the minimum.
pub fn sec_7_3_2_projection_0_6_then_minus_0_2(ctx: &AuditContext) -> Outcome {
    let m = match thesis_runs(ctx) {
        Ok(m) => m,
        Err(o) => return o,
    };
    let (peak, min) = (
        m.evidence.heading_projection_peak_7_3_2,
        m.evidence.heading_projection_min_7_3_2,
    );
    let evidence = json!({
        "peak": { "printed": peak.printed, "computed": peak.computed, "t_s": peak.t },
        "minimum": { "printed": min.printed, "computed": min.computed, "t_s": min.t },
        "tolerance": PROJECTION_TOLERANCE, "tolerance_rule": "half a unit of the printed single decimal",
    });
    let ok = (peak.computed - peak.printed).abs() <= PROJECTION_TOLERANCE
        && (min.computed - min.printed).abs() <= PROJECTION_TOLERANCE
        && peak.t < min.t;
    if ok {
        Outcome::verified(
            format!(
                "peak {:.4} at t = {:.2} s (printed ≈ 0.6), minimum {:.4} at t = {:.2} s (printed ≈ −0.2), both to ±{PROJECTION_TOLERANCE}",
                peak.computed, peak.t, min.computed, min.t
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "the projection peaks at {:.4} and dips to {:.4} (printed ≈ 0.6, ≈ −0.2, tolerance ±{PROJECTION_TOLERANCE})",
                peak.computed, min.computed
            ),
            evidence.clone(),
            evidence,
        )
    }
}

/// Sec 7.3.3 rotors-2-3-off: (Fig. 7.22) "the control inputs remain within actuator saturation limits, except for
/// rotors 2 and 3, which are initially switched off": which rotors start clamped at zero thrust.
pub fn sec_7_3_3_rotors_2_3_off(ctx: &AuditContext) -> Outcome {
    let m = match thesis_runs(ctx) {
        Ok(m) => m,
        Err(o) => return o,
    };
    let e = &m.evidence.rotors_off_7_3_3;
    let s = summary(m, 2);
    let others_clamped: Vec<Value> = s
        .rotors
        .iter()
        .filter(|r| !e.claimed_off.contains(&r.rotor) && (r.at_lower_limit_fraction > 0.0 || r.at_upper_limit_fraction > 0.0))
        .map(|r| json!({ "rotor": r.rotor, "at_lower": r.at_lower_limit_fraction, "at_upper": r.at_upper_limit_fraction }))
        .collect();
    let evidence = json!({
        "claimed_initially_off": e.claimed_off, "computed_initially_off": e.initially_off, "off_until_s": e.off_until,
        "other_rotors_clamped": others_clamped,
        "per_rotor": s.rotors.iter().map(|r| json!({ "rotor": r.rotor, "at_lower": r.at_lower_limit_fraction, "at_upper": r.at_upper_limit_fraction,
                                                       "commanded_thrust_N": [r.commanded_thrust_min, r.commanded_thrust_max] })).collect::<Vec<_>>(),
    });
    if e.initially_off == e.claimed_off && others_clamped.is_empty() {
        Outcome::verified(
            format!(
                "rotors {:?} start clamped at zero thrust (until t = {:?} s) and no other rotor ever reaches a limit",
                e.initially_off,
                e.claimed_off
                    .iter()
                    .map(|&k| e.off_until[k - 1])
                    .collect::<Vec<_>>()
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "initially clamped rotors {:?} (claimed {:?}); other rotors at a limit: {}",
                e.initially_off,
                e.claimed_off,
                others_clamped.len()
            ),
            evidence.clone(),
            evidence,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(100)
    }

    /// Off the thesis platform the Ch. 7 manoeuvre claims are not checked, while (5.1)'s consistency
    /// part runs on any platform (the verdicts on the thesis platform are pinned by
    /// tests/reviewed_verdicts.tsv and the audit snapshots).
    #[test]
    fn other_platforms() {
        let mut other = ctx();
        other.thesis_platform = false;
        assert_eq!(sec_7_3_1_psi_below_1(&other).verdict, Verdict::NotChecked);
        assert_eq!(
            eq_5_1(&other).verdict,
            Verdict::Verified,
            "the consistency part runs on any platform"
        );
    }

    #[test]
    fn negative_controls_are_flagged() {
        let c = ctx();
        let m = manoeuvres().unwrap();
        for i in 0..3 {
            let half = 0.5 * summary(m, i).max_psi.value;
            assert_eq!(
                psi_below(&c, i, half).verdict,
                Verdict::Violated,
                "bound below the peak"
            );
        }
        assert_eq!(
            no_saturation_with(&c, Some(20.0)).verdict,
            Verdict::HoldsOnSamples,
            "a 20 N limit is never reached"
        );
        assert_eq!(
            saturation_significant_with(&c, 0.01).verdict,
            Verdict::HoldsOnSamples,
            "1.6 % ≥ 1 %"
        );
    }
}
