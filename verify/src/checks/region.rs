//! The region 𝒟 (6.12), the region of attraction 𝒟_a (6.14), the choice (6.13) of e_p^max, the
//! premises the proof assumes along solutions ((6.7), (6.50), ‖ω‖ ≤ ω^max, ‖e_p‖ ≤ e_p^max), and
//! the bounds of Sec. 6.3 and App. D that the falsification engine covers.
//!
//! Premises are not consequences: each premise check simulates the closed loop (thesis law (5.10),
//! (5.12), no saturation, `model::integrator::rkmk4_step`) from initial conditions inside 𝒟 or 𝒟_a
//! and reports whether the premise survives along the solution. Bounds go to `fuzz::check_claim`
//! (random + Nelder–Mead search over 𝒟 with the exact closed-loop rates).

use std::f64::consts::FRAC_PI_2;

use fuzz::point::Point;
use fuzz::sampler::{Domain, ErrorState, Mode, haar_angle, sample};
use fuzz::setup::Setup;
use model::controller::attitude_error_function;
use model::integrator::rkmk4_step;
use model::{Reference, State};
use nalgebra::{SymmetricEigen, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use super::flow::{setup_for, setup_or_return, state_json};
use super::inequality_on_samples;
use super::sample::{in_ball, unit_vector};
use crate::judge::{AuditContext, Outcome, Verdict};

// ---- the falsification engine ---------------------------------------------------------------

/// Runs fuzz claim `id` (or its weakened copy, the negative control) through the audit's one
/// sampler of the proof chain ([`crate::judge::fuzzed`]: growing budget, adversarial search, the
/// verdict rules of docs/audit-json.md).
pub fn fuzz_claim(ctx: &AuditContext, id: &str, weakened: bool) -> Outcome {
    crate::judge::fuzzed::sampled_with(ctx, id, weakened)
}

/// (D.9): ‖ω_d‖ ≤ (1 + δ/(1 − δ²)) ‖ḟ̂_r‖ (premise |r̂1ᵀf̂_r| ≤ δ).
pub fn eq_d_9(ctx: &AuditContext) -> Outcome {
    crate::checks::certified::why_sampled(
        "(D.9)",
        fuzz_claim(ctx, "(D.9)", false).annotate("(D.9) is read with the rate of the unit vector f̂_r, as the line above it (‖w3 × ẇ3‖ ≤ ‖ẇ3‖ = ‖ḟ̂_r‖) and (D.10) require; the OCR shows ḟ_r"),
    )
}

/// (D.11): the bound on ‖ω_d‖ through ḟ_r (premises |r̂1ᵀf̂_r| ≤ δ and ‖f_r‖ ≥ mg).
pub fn eq_d_11(ctx: &AuditContext) -> Outcome {
    crate::checks::certified::why_sampled("(D.11)", fuzz_claim(ctx, "(D.11)", false))
}

/// (6.27): ‖X‖ ≤ (k_p‖e_p‖ + k_v‖v‖ + mg)‖e_R‖ ≤ (…) e_R^max, on 𝒟 under (6.50).
pub fn eq_6_27(ctx: &AuditContext) -> Outcome {
    crate::checks::certified::why_sampled(
        "(6.27)",
        fuzz_claim(ctx, "(6.27)", false).annotate("sampled on D under (6.50), where e_R^max of (6.53) is defined; the first inequality needs only Psi <= 1"),
    )
}

/// (6.36): the bound on ‖ω_d‖ in the state norms.
pub fn eq_6_36(ctx: &AuditContext) -> Outcome {
    crate::checks::certified::why_sampled("(6.36)", fuzz_claim(ctx, "(6.36)", false))
}

// ---- samples of 𝒟 as printed -----------------------------------------------------------------

/// A state of 𝒟 (6.12) as printed: ‖e_p‖ < e_p^max, R_dᵀR Haar on {Ψ < 1}, ‖ω‖ < ω^max, and
/// ‖v‖ < v_max (𝒟 leaves v free); radii alternate between uniform and near the outer boundary.
fn printed_d_sample(setup: &Setup, rng: &mut ChaCha8Rng, k: usize) -> ErrorState {
    let p = setup.analysis.params;
    let r = |rng: &mut ChaCha8Rng, radius: f64| {
        if k.is_multiple_of(2) {
            radius * rng.random::<f64>().cbrt()
        } else {
            radius * (1.0 - 1e-3 * rng.random::<f64>())
        }
    };
    let (ep, v, w) = (r(rng, p.ep_max), r(rng, setup.v_max), r(rng, p.omega_max));
    let theta = haar_angle(0.0, FRAC_PI_2 * (1.0 - 1e-9), rng.random());
    ErrorState {
        e_p: (unit_vector(rng) * ep).into(),
        v: (unit_vector(rng) * v).into(),
        attitude: (unit_vector(rng) * theta).into(),
        omega: (unit_vector(rng) * w).into(),
    }
}

const PRINTED_D: &str = "D (6.12) as printed: |e_p| < e_p^max, R_d'R Haar on Psi < 1, |w| < w_max, |v| < v_max = 12 m/s (sampler bound); radii uniform or within 0.1% of the boundary, alternately";

/// Sec 6.3.1 v1-bound-before-emax: the bound on V̇1 before e_p^max and e_R^max are used (exact V̇1 by dual numbers).
pub fn sec_6_3_1_v1_bound_before_emax(ctx: &AuditContext) -> Outcome {
    sec_6_3_1_v1_bound_before_emax_with(ctx, true)
}

/// The same bound, with or without its misalignment (X) term (dropping it is the negative control).
/// The bound is fuzz's one implementation of the display ([`fuzz::claims::v1_rate::bound_before_628`]);
/// this check evaluates it on the printed 𝒟 with the exact V̇1.
pub fn sec_6_3_1_v1_bound_before_emax_with(ctx: &AuditContext, keep_x_term: bool) -> Outcome {
    use fuzz::claims::v1_rate::{bound_before_628, x_term_bound};
    let setup = setup_or_return!(ctx);
    let constants = fuzz::claims::Constants::new(&setup);
    let mut k = 0usize;
    inequality_on_samples(ctx, "Sec 6.3.1 v1-bound-before-emax", PRINTED_D, |rng| {
        let x = printed_d_sample(&setup, rng, k);
        k += 1;
        let p = Point::new(&setup, &x);
        let mut bound = bound_before_628(&constants, &p);
        if !keep_x_term {
            bound -= x_term_bound(&constants, &p);
        }
        (
            p.flow.v1_dot,
            bound,
            json!({ "error_state": x, "V1dot_exact": p.flow.v1_dot, "bound": bound, "c1": setup.c1 }),
        )
    })
}

// ---- closed-loop simulation ------------------------------------------------------------------

/// Peaks of one simulated solution.
#[derive(Clone, Debug)]
pub(crate) struct Run {
    pub h: f64,
    pub t_end: f64,
    pub max_psi: (f64, f64),
    pub max_omega: (f64, f64),
    pub max_ep: (f64, f64),
    pub v0: f64,
    pub v_end: f64,
    /// First time the solution left 𝒟 (6.12): which bound, when.
    pub left_d: Option<(&'static str, f64)>,
}

impl Run {
    fn json(&self) -> Value {
        json!({
            "integrator": "model::integrator::rkmk4_step, thesis law (5.4)-(5.17) unsaturated", "h": self.h, "t_end": self.t_end,
            "max_Psi": self.max_psi.0, "t_max_Psi": self.max_psi.1,
            "max_omega_norm": self.max_omega.0, "t_max_omega": self.max_omega.1,
            "max_e_p_norm": self.max_ep.0, "t_max_e_p": self.max_ep.1,
            "V_initial": self.v0, "V_final": self.v_end,
            "left_D": self.left_d.map(|(w, t)| json!({ "bound": w, "t": t })),
        })
    }
}

/// Integrates the closed loop from `s0` for `t_end` seconds with step `h`.
pub(crate) fn simulate(setup: &Setup, s0: &State<f64>, h: f64, t_end: f64) -> Run {
    let c = setup.controller;
    let reference: Reference<f64> = setup.reference;
    let p = setup.analysis.params;
    let field = |x: &State<f64>| c.plant.derivative(x, &c.control(x, &reference));
    let lyap = |s: &State<f64>| {
        let t = c.evaluate(s, &reference, None);
        fuzz::flow::lyapunov_v1(c.plant.mass, c.gains.kp, setup.c1, &t.e_p, &s.v)
            + fuzz::flow::lyapunov_v2(
                &c.plant.inertia,
                c.gains.kr,
                setup.c2,
                t.psi,
                &t.e_r,
                &s.omega,
            )
    };
    let psi_of = |s: &State<f64>| {
        let mut flags = model::controller::ControlFlags::default();
        let (_, r_d) = c.desired_attitude(s, &reference, &mut flags);
        attitude_error_function(&s.r, &r_d)
    };
    let steps = (t_end / h).ceil() as usize;
    let mut s = *s0;
    let mut run = Run {
        h,
        t_end,
        max_psi: (f64::NEG_INFINITY, 0.0),
        max_omega: (f64::NEG_INFINITY, 0.0),
        max_ep: (f64::NEG_INFINITY, 0.0),
        v0: lyap(s0),
        v_end: 0.0,
        left_d: None,
    };
    for i in 0..=steps {
        let t = i as f64 * h;
        let (psi, w, ep) = (
            psi_of(&s),
            s.omega.norm(),
            (s.p - reference.position).norm(),
        );
        if psi > run.max_psi.0 {
            run.max_psi = (psi, t);
        }
        if w > run.max_omega.0 {
            run.max_omega = (w, t);
        }
        if ep > run.max_ep.0 {
            run.max_ep = (ep, t);
        }
        if run.left_d.is_none() {
            run.left_d = if psi >= 1.0 {
                Some(("Psi < 1", t))
            } else if w >= p.omega_max {
                Some(("|w| < w_max", t))
            } else if ep >= p.ep_max {
                Some(("|e_p| < e_p^max", t))
            } else {
                None
            };
        }
        if i < steps {
            s = rkmk4_step(&s, h, field);
            if !s.is_finite() {
                break;
            }
        }
    }
    run.v_end = lyap(&s);
    run
}

/// Unit eigenvector of J for λ_max(J) (the body axis about which the attitude loop is slowest).
fn slow_axis(setup: &Setup) -> Vector3<f64> {
    let e = SymmetricEigen::new(setup.controller.plant.inertia);
    let i = e.eigenvalues.imax();
    e.eigenvectors.column(i).into_owned()
}

/// Initial conditions built from the plant and gains (nothing copied from the thesis).
pub(crate) mod initial {
    use super::*;

    /// e_p = 0, R = R_d, ω = 0 and v such that f_r (5.4) is 20 % of mg tilted by 60°: the
    /// reference direction f̂_r then swings fast (𝒟 and 𝒟_a leave v free).
    pub fn fast_reference_swing(setup: &Setup) -> ErrorState {
        let mg = setup.weight();
        let target =
            Vector3::new(60f64.to_radians().sin(), 0.0, 60f64.to_radians().cos()) * (0.2 * mg);
        let v = (Vector3::z() * mg - target) / setup.controller.gains.kv;
        ErrorState {
            e_p: [0.0; 3],
            v: v.into(),
            attitude: [0.0; 3],
            omega: [0.0; 3],
        }
    }

    /// Ψ(0) = psi0 about the slow body axis, ω(0) = 0.99 ω^max along the same axis (growing the error).
    pub fn spin_at_edge(setup: &Setup, psi0: f64) -> ErrorState {
        let axis = slow_axis(setup);
        let theta = (1.0 - psi0).clamp(-1.0, 1.0).acos();
        let w = 0.99 * setup.analysis.params.omega_max;
        ErrorState {
            e_p: [0.0; 3],
            v: [0.0; 3],
            attitude: (axis * theta).into(),
            omega: (axis * w).into(),
        }
    }

    /// The overshoot of Ψ the edge spin produces, ≈ ω² λ_max(J)/(2 k_R) (energy balance).
    pub fn edge_overshoot(setup: &Setup) -> f64 {
        let w = 0.99 * setup.analysis.params.omega_max;
        w * w * setup.analysis.plant.j_max / (2.0 * setup.controller.gains.kr)
    }

    /// Ψ(0) = 0.9 ψ about the slow axis, at rest: the attitude loop alone accelerates ω.
    pub fn attitude_step(setup: &Setup) -> ErrorState {
        let theta = (1.0 - 0.9 * setup.analysis.params.psi).acos();
        ErrorState {
            e_p: [0.0; 3],
            v: [0.0; 3],
            attitude: (slow_axis(setup) * theta).into(),
            omega: [0.0; 3],
        }
    }

    /// ‖e_p(0)‖ = 0.9 e_p^max along e1 with v(0) = 3 m/s outward, R = R_d, ω = 0.
    pub fn outward_drift(setup: &Setup) -> ErrorState {
        let ep = 0.9 * setup.analysis.params.ep_max;
        ErrorState {
            e_p: [ep, 0.0, 0.0],
            v: [3.0, 0.0, 0.0],
            attitude: [0.0; 3],
            omega: [0.0; 3],
        }
    }
}

/// Which premise a trajectory check watches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Watched {
    /// Ψ < bound (6.7) or Ψ ≤ bound (6.50).
    Psi,
    /// ‖ω‖ ≤ bound.
    Omega,
    /// ‖e_p‖ ≤ bound.
    PositionError,
}

/// One named initial condition with its simulation.
struct Trial {
    name: &'static str,
    x0: ErrorState,
    run: Run,
}

fn peak(run: &Run, w: Watched) -> (f64, f64) {
    match w {
        Watched::Psi => run.max_psi,
        Watched::Omega => run.max_omega,
        Watched::PositionError => run.max_ep,
    }
}

/// How a premise's bound is stated: `< bound` (a violation is reaching it) or `≤ bound`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum BoundKind {
    /// The premise says `< bound`.
    Strict,
    /// The premise says `≤ bound`.
    Inclusive,
}

/// The region the initial conditions of a premise are drawn from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum InitialRegion {
    /// 𝒟 (6.12).
    D,
    /// 𝒟 with (6.14)'s ‖e_R(0)‖ < e_R^max (i.e. Ψ(0) < ψ): 𝒟_a.
    Da,
}

/// Whether `x0` lies in 𝒟 (6.12), or in 𝒟_a (6.14) too.
fn in_region(setup: &Setup, x0: &ErrorState, region: InitialRegion) -> bool {
    let in_da = region == InitialRegion::Da;
    let p = setup.analysis.params;
    let n = |a: &[f64; 3]| Vector3::from(*a).norm();
    let psi = 1.0 - x0.angle().cos();
    n(&x0.e_p) < p.ep_max
        && n(&x0.omega) < p.omega_max
        && psi < 1.0
        && (!in_da || x0.angle().sin() < setup.attitude_error_max())
}

/// A premise along solutions: simulate each initial condition, and report whether the watched
/// quantity stays within `bound` (strict or not by `kind`). A premise that fails along a solution from
/// inside the stated region is `violated` (it is assumed, not implied); otherwise `holds_on_samples`
/// on the simulated solutions.
#[expect(
    clippy::too_many_arguments,
    reason = "one call per premise, each argument a different part of the premise's statement"
)]
fn premise_along_solutions(
    ctx: &AuditContext,
    setup: &Setup,
    label: &str,
    watched: Watched,
    bound: f64,
    kind: BoundKind,
    region: InitialRegion,
    trials: Vec<(&'static str, ErrorState, f64, f64)>,
) -> Outcome {
    let mut done: Vec<Trial> = Vec::new();
    for (name, x0, h, t_end) in trials {
        if !in_region(setup, &x0, region) {
            continue;
        }
        let run = simulate(setup, &x0.to_state(setup), h, t_end);
        done.push(Trial { name, x0, run });
    }
    let exceeds = |v: f64| match kind {
        BoundKind::Strict => v >= bound,
        BoundKind::Inclusive => v > bound,
    };
    let region = match region {
        InitialRegion::Da => "D_a (6.14)",
        InitialRegion::D => "D (6.12)",
    };
    let evidence = json!({
        "premise": label, "bound": bound, "region_of_initial_conditions": region,
        "trajectories": done.iter().map(|t| json!({ "name": t.name, "initial_error_state": t.x0, "initial_state": state_json(&t.x0.to_state(setup)), "run": t.run.json() })).collect::<Vec<_>>(),
        "note": "Prop 6.1 assumes this along solutions; nothing in the proof derives it from the initial conditions",
    });
    let Some(bad) = done.iter().find(|t| exceeds(peak(&t.run, watched).0)) else {
        return Outcome::holds_on_samples(
            format!(
                "held along all {} simulated solutions from {region} (assumed in the proof, not derived)",
                done.len()
            ),
            evidence,
        );
    };
    let (v, t) = peak(&bad.run, watched);
    let _ = ctx;
    // Verdict rule 3: an explicit assumption is not violated by a state that breaks it. The thesis
    // assumes it along solutions and never derives it from the initial conditions, so the finding
    // is that the assumption is undischarged, with the solution that breaks the would-be discharge.
    Outcome::undischarged(
        format!(
            "explicit assumption, undischarged: the thesis assumes it along solutions and never derives it; from '{}' in {region} the solution reaches {v:.6} > {bound:.6} at t = {t:.4} s ({} of {} simulated solutions leave the bound)",
            bad.name,
            done.iter()
                .filter(|t| exceeds(peak(&t.run, watched).0))
                .count(),
            done.len()
        ),
        evidence,
        json!({ "initial_error_state": bad.x0, "initial_state": state_json(&bad.x0.to_state(setup)), "peak": v, "t_peak": t, "run": bad.run.json(), "reproduce": "simulate the closed loop (thesis law, unsaturated) from the initial state with RKMK4 step h" }),
    )
}

/// (6.7): Ψ(R(t), R_d(t)) < 1 for all t — assumed; does it follow from starting in 𝒟?
pub fn eq_6_7(ctx: &AuditContext) -> Outcome {
    eq_6_7_with(ctx, 1.0)
}

/// (6.7) with the bound given (a bound no solution reaches is the control that it can hold).
pub fn eq_6_7_with(ctx: &AuditContext, bound: f64) -> Outcome {
    let setup = setup_or_return!(ctx);
    let eta = 0.25 * initial::edge_overshoot(&setup);
    let trials = vec![
        (
            "fast reference swing (Psi(0) = 0, large v)",
            initial::fast_reference_swing(&setup),
            1e-3,
            2.0,
        ),
        (
            "spin at the edge of L1 (Psi(0) = 1 - overshoot/4, w(0) = 0.99 w_max growing it)",
            initial::spin_at_edge(&setup, 1.0 - eta),
            1e-5,
            0.02,
        ),
    ];
    premise_along_solutions(
        ctx,
        &setup,
        "(6.7) Psi(R(t), R_d(t)) < 1 for all t >= 0",
        Watched::Psi,
        bound,
        BoundKind::Strict,
        InitialRegion::D,
        trials,
    )
}

/// (6.50): Ψ(R(t), R_d(t)) ≤ ψ < 1 for all t — assumed; does it follow from starting in 𝒟_a?
pub fn eq_6_50(ctx: &AuditContext) -> Outcome {
    let psi = ctx.params.psi;
    eq_6_50_with(ctx, psi)
}

/// (6.50) with the bound given.
pub fn eq_6_50_with(ctx: &AuditContext, bound: f64) -> Outcome {
    let setup = setup_or_return!(ctx);
    let psi = setup.analysis.params.psi;
    let eta = 0.25 * initial::edge_overshoot(&setup);
    let trials = vec![
        (
            "fast reference swing (Psi(0) = 0, large v)",
            initial::fast_reference_swing(&setup),
            1e-3,
            2.0,
        ),
        (
            "spin at the edge of (6.50) (Psi(0) = psi - overshoot/4, w(0) = 0.99 w_max growing it)",
            initial::spin_at_edge(&setup, psi - eta),
            1e-5,
            0.02,
        ),
    ];
    premise_along_solutions(
        ctx,
        &setup,
        "(6.50) Psi(R(t), R_d(t)) <= psi for all t >= 0",
        Watched::Psi,
        bound,
        BoundKind::Inclusive,
        InitialRegion::Da,
        trials,
    )
}

/// Sec 6.3.1 omega-max-premise: ‖ω(t)‖ ≤ ω^max along solutions ("uniformly globally bounded") — assumed.
pub fn sec_6_3_1_omega_max_premise(ctx: &AuditContext) -> Outcome {
    let w = ctx.params.omega_max;
    sec_6_3_1_omega_max_premise_with(ctx, w)
}

/// The ω premise with the bound given.
pub fn sec_6_3_1_omega_max_premise_with(ctx: &AuditContext, bound: f64) -> Outcome {
    let setup = setup_or_return!(ctx);
    let mut trials = vec![(
        "attitude step (Psi(0) = 0.9 psi, at rest)",
        initial::attitude_step(&setup),
        1e-3,
        3.0,
    )];
    if let Some(x) = sublevel::worst_initial(ctx, &setup) {
        trials.push(("an initial condition meeting (6.13)", x, 1e-3, 3.0));
    }
    premise_along_solutions(
        ctx,
        &setup,
        "|w(t)| <= w_max for all t >= 0",
        Watched::Omega,
        bound,
        BoundKind::Inclusive,
        InitialRegion::Da,
        trials,
    )
}

/// Sec 6.3.1 ep-max-premise: ‖e_p(t)‖ ≤ e_p^max imposed as a design parameter — assumed along solutions.
pub fn sec_6_3_1_ep_max_premise(ctx: &AuditContext) -> Outcome {
    let e = ctx.params.ep_max;
    sec_6_3_1_ep_max_premise_with(ctx, e)
}

/// The e_p premise with the bound given.
pub fn sec_6_3_1_ep_max_premise_with(ctx: &AuditContext, bound: f64) -> Outcome {
    let setup = setup_or_return!(ctx);
    let mut trials = vec![(
        "outward drift (|e_p(0)| = 0.9 e_p^max, v(0) = 3 m/s outward)",
        initial::outward_drift(&setup),
        2e-3,
        5.0,
    )];
    if let Some(x) = sublevel::worst_initial(ctx, &setup) {
        trials.push(("an initial condition meeting (6.13)", x, 2e-3, 10.0));
    }
    premise_along_solutions(
        ctx,
        &setup,
        "|e_p(t)| <= e_p^max for all t >= 0",
        Watched::PositionError,
        bound,
        BoundKind::Inclusive,
        InitialRegion::Da,
        trials,
    )
}

// ---- (6.12), (6.13), (6.14) -------------------------------------------------------------------

/// (6.12): 𝒟 and L1. Checks that L1 = {Ψ < 1} is "attitude errors less than 90°" (Ψ = 1 − cos θ
/// from the controller's Ψ at R = R_d exp(S(θ â))), and that every state the fuzz sampler of 𝒟
/// draws meets the printed membership (‖e_p‖ < e_p^max, Ψ < 1 from the controller, ‖ω‖ < ω^max).
pub fn eq_6_12(ctx: &AuditContext) -> Outcome {
    eq_6_12_with(ctx, 1.0)
}

/// (6.12) with L1's threshold on Ψ given (2 is the negative control: all angles below 180°).
pub fn eq_6_12_with(ctx: &AuditContext, psi_threshold: f64) -> Outcome {
    let setup = setup_or_return!(ctx);
    let mut rng = ctx.rng("(6.12)");
    let n = ctx.budget.max(1);
    let p = setup.analysis.params;
    let (mut angle_mismatch, mut sampler_outside) = (0usize, 0usize);
    let mut example = Value::Null;
    for k in 0..n {
        // (a) L1 ⇔ angle < 90°, at angles uniform in [0, π] (and exactly 90°).
        let angle = if k == 0 {
            FRAC_PI_2
        } else {
            std::f64::consts::PI * rng.random::<f64>()
        };
        let x = ErrorState {
            e_p: in_ball(&mut rng, p.ep_max).into(),
            v: in_ball(&mut rng, setup.v_max).into(),
            attitude: (unit_vector(&mut rng) * angle).into(),
            omega: [0.0; 3],
        };
        let s = x.to_state(&setup);
        let psi = setup.controller.evaluate(&s, &setup.reference, None).psi;
        let in_l1 = psi < psi_threshold - 1e-12;
        if in_l1 != (angle < FRAC_PI_2 - 1e-9) && (angle - FRAC_PI_2).abs() > 1e-9 {
            angle_mismatch += 1;
            if example.is_null() {
                example = json!({ "angle_deg": angle.to_degrees(), "Psi": psi, "in_L1": in_l1, "state": state_json(&s) });
            }
        }
        // (b) the sampler the engine uses lies in 𝒟 as printed.
        let mode = [Mode::Uniform, Mode::Boundary, Mode::Premises][k % 3];
        let y = sample(&setup, Domain::Region, mode, &mut rng);
        let sy = y.to_state(&setup);
        let t = setup.controller.evaluate(&sy, &setup.reference, None);
        if !(t.e_p.norm() < p.ep_max && t.psi < 1.0 && sy.omega.norm() < p.omega_max) {
            sampler_outside += 1;
        }
    }
    let evidence = json!({
        "samples": n, "sampler": "angle of R_d'R uniform in [0, pi] (first sample exactly 90 deg); fuzz::sampler Domain::Region in all modes",
        "L1_threshold_checked": psi_threshold, "angle_vs_L1_mismatches": angle_mismatch, "fuzz_sampler_points_outside_printed_D": sampler_outside,
        "v_bound": "none in (6.12); the samplers use |v| < v_max as a stated extra parameter",
    });
    if angle_mismatch == 0 && sampler_outside == 0 {
        Outcome::verified(
            format!(
                "L1 = {{Psi < 1}} is exactly the attitude errors below 90 deg at all {n} angles, and all {n} sampler points meet the printed membership of D (v is unconstrained in (6.12))"
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "{angle_mismatch} angles disagree with 'L1 = attitude errors below 90 deg', {sampler_outside} sampler points outside D"
            ),
            evidence,
            example,
        )
    }
}

/// The sublevel-set argument behind (6.13).
pub(crate) mod sublevel {
    use super::*;

    /// Largest ‖e_p‖ on {V ≤ V0}: V1 ≥ ½(k_p − c1²/m)‖e_p‖² after minimising over v, and V2 ≥ 0.
    pub fn ep_bound(setup: &Setup, v0: f64) -> f64 {
        let a = setup.analysis;
        (2.0 * v0 / (a.gains.kp - setup.c1 * setup.c1 / a.plant.mass))
            .max(0.0)
            .sqrt()
    }

    /// Largest ‖ω‖ on {V ≤ V0}: V2 ≥ ½(λ_min(J) − c2²/k_R)‖ω‖² after minimising over e_R, V1 ≥ 0.
    pub fn omega_bound(setup: &Setup, v0: f64) -> f64 {
        let a = setup.analysis;
        (2.0 * v0 / (a.plant.j_min - setup.c2 * setup.c2 / a.gains.kr))
            .max(0.0)
            .sqrt()
    }

    /// λ_max(M12), λ_max(M22).
    pub fn lambdas(setup: &Setup) -> (f64, f64) {
        let a = setup.analysis;
        let l = |m: nalgebra::Matrix2<f64>| SymmetricEigen::new(m).eigenvalues.max();
        (l(a.m12(setup.c1)), l(a.m22(setup.c2)))
    }

    /// An initial condition meeting (6.13) (with factor `scale` on its right-hand side), in 𝒟 under
    /// (6.50), or `None` after a few attempts.
    pub fn draw(setup: &Setup, rng: &mut ChaCha8Rng, scale: f64) -> Option<ErrorState> {
        let a = setup.analysis;
        let p = a.params;
        let (l12, l22) = lambdas(setup);
        let budget = scale * 0.5 * a.gains.kp * p.ep_max;
        for _ in 0..32 {
            let u: f64 = rng.random();
            let total = budget
                * (1.0 - 1e-9)
                * if rng.random_range(0..2) == 0 {
                    1.0 - 1e-3 * u
                } else {
                    u
                };
            let t: f64 = rng.random();
            let (n1, n2) = (t * total / l12, (1.0 - t) * total / l22);
            let (phi, chi) = (
                FRAC_PI_2 * rng.random::<f64>(),
                FRAC_PI_2 * rng.random::<f64>(),
            );
            let (ep, v) = (n1 * phi.cos(), n1 * phi.sin());
            let (er, w) = (n2 * chi.cos(), n2 * chi.sin());
            if !(ep < p.ep_max && er < setup.attitude_error_max() && w < p.omega_max) {
                continue;
            }
            let d = unit_vector(rng);
            // Aligned directions make V(0) largest for given norms (c1, c2 > 0).
            let aligned = rng.random_range(0..2) == 0;
            let dv = if aligned { d } else { unit_vector(rng) };
            let axis = unit_vector(rng);
            let dw = if aligned { axis } else { unit_vector(rng) };
            return Some(ErrorState {
                e_p: (d * ep).into(),
                v: (dv * v).into(),
                attitude: (axis * er.asin()).into(),
                omega: (dw * w).into(),
            });
        }
        None
    }

    /// The (6.13) initial condition with the largest sublevel bound on ‖e_p‖ among a few draws.
    pub fn worst_initial(ctx: &AuditContext, setup: &Setup) -> Option<ErrorState> {
        let mut rng = ctx.rng("(6.13) worst initial");
        (0..64)
            .filter_map(|_| draw(setup, &mut rng, 1.0))
            .map(|x| (ep_bound(setup, Point::new(setup, &x).v), x))
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, x)| x)
    }
}

/// (6.13): e_p^max chosen with λ_max(M12)‖z1(0)‖ + λ_max(M22)‖z2(0)‖ < ½ k_p e_p^max. The honest
/// test: does it confine the sublevel set {V ≤ V(0)} to ‖e_p‖ < e_p^max (what the invariance
/// argument needs)? Sampled over initial conditions meeting (6.13) in 𝒟 under (6.50), with V(0)
/// exact; the evidence adds the analytic worst case and simulations.
pub fn eq_6_13(ctx: &AuditContext) -> Outcome {
    eq_6_13_with(ctx, 1.0)
}

/// (6.13) with its right-hand side scaled by `scale` (a large scale is the negative control).
pub fn eq_6_13_with(ctx: &AuditContext, scale: f64) -> Outcome {
    let setup = setup_or_return!(ctx);
    let a = setup.analysis;
    let p = a.params;
    let (l12, l22) = sublevel::lambdas(&setup);
    let kp_eff = a.gains.kp - setup.c1 * setup.c1 / a.plant.mass;
    // sup of (sublevel bound / e_p^max)² under (6.13) with V(0) ≤ ½λmax(M12)‖z1‖² + ½λmax(M22)‖z2‖²,
    // ignoring 𝒟's caps on ‖e_R‖, ‖ω‖: (scale k_p)² / (4 (k_p − c1²/m) min(λ12, λ22)).
    let analytic = (scale * a.gains.kp).powi(2) / (4.0 * kp_eff * l12.min(l22));
    let mut omega_ratio = 0.0f64;
    let mut o = inequality_on_samples(
        ctx,
        "(6.13)",
        "initial conditions meeting (6.13) in D under (6.50): budget split at random between |z1| and |z2| (half within 0.1% of the (6.13) boundary), directions aligned (largest V(0)) or random",
        |rng| {
            let Some(x) = sublevel::draw(&setup, rng, scale) else {
                return (0.0, 1.0, json!("no draw"));
            };
            let v0 = Point::new(&setup, &x).v;
            let b = sublevel::ep_bound(&setup, v0);
            omega_ratio = omega_ratio.max(sublevel::omega_bound(&setup, v0) / p.omega_max);
            (
                b,
                p.ep_max,
                json!({ "initial_error_state": x, "V0": v0, "sublevel_bound_on_e_p": b }),
            )
        },
    );
    let sims: Vec<Value> = {
        let mut rng = ctx.rng("(6.13) simulations");
        (0..3)
            .filter_map(|_| sublevel::draw(&setup, &mut rng, scale))
            .chain(sublevel::worst_initial(ctx, &setup).filter(|_| scale == 1.0))
            .map(|x| {
                let run = simulate(&setup, &x.to_state(&setup), 2e-3, 10.0);
                json!({ "initial_error_state": x, "max_e_p_norm": run.max_ep.0, "exceeds_e_p_max": run.max_ep.0 >= p.ep_max, "max_omega_norm": run.max_omega.0, "exceeds_omega_max": run.max_omega.0 >= p.omega_max, "max_Psi": run.max_psi.0 })
            })
            .collect()
    };
    if let Value::Object(m) = &mut o.evidence {
        m.insert("argument".into(), json!("V(t) <= V(0) and V >= 1/2 (k_p - c1^2/m)|e_p|^2 give |e_p(t)| <= sqrt(2 V(0)/(k_p - c1^2/m)); this sublevel bound is compared with e_p^max"));
        m.insert("lambda_max_M12".into(), json!(l12));
        m.insert("lambda_max_M22".into(), json!(l22));
        m.insert("analytic_worst_ratio_squared".into(), json!(analytic));
        m.insert("analytic_note".into(), json!("sup over (6.13) of (bound/e_p^max)^2 = (k_p)^2/(4 (k_p - c1^2/m) min(lambda12, lambda22)): (6.13) compares norms (not squares) with k_p e_p^max, so whether it implies the bound depends on the gains, not on e_p^max; > 1 means some gains/initial conditions escape"));
        m.insert(
            "max_sublevel_omega_bound_over_omega_max".into(),
            json!(omega_ratio),
        );
        m.insert("simulations".into(), json!(sims));
    }
    let note = format!(
        "(6.13) bounds only e_p: the same sublevel set allows |w| up to {omega_ratio:.1} x w_max, and nothing confines Psi to (6.50)"
    );
    if o.verdict == Verdict::HoldsOnSamples {
        o = o.annotate(&format!("for these gains (6.13) does confine the sublevel set in e_p (analytic worst (bound/e_p^max)^2 = {analytic:.3}); {note}"));
    } else {
        o = o.annotate(&note);
    }
    o
}

/// (6.14): 𝒟_a is "the set of initial conditions from which trajectories remain within 𝒟 for all
/// future times and converge": simulate solutions from samples of 𝒟_a.
pub fn eq_6_14(ctx: &AuditContext) -> Outcome {
    let setup = setup_or_return!(ctx);
    let mut rng = ctx.rng("(6.14)");
    let lin = model::linearization::linearize(&setup.controller, &setup.reference);
    let rate = lin.slowest_rate();
    let t_end = if rate > 0.0 {
        (6.0 / rate).clamp(5.0, 30.0)
    } else {
        30.0
    };
    let n = (ctx.budget / 125).clamp(4, 16);
    let mut runs = Vec::new();
    for k in 0..n {
        let mode = if k % 2 == 0 {
            Mode::Uniform
        } else {
            Mode::Boundary
        };
        let x = sample(&setup, Domain::Region, mode, &mut rng);
        if !in_region(&setup, &x, InitialRegion::Da) {
            continue;
        }
        let run = simulate(&setup, &x.to_state(&setup), 5e-3, t_end);
        runs.push((x, run));
    }
    let converged = runs
        .iter()
        .filter(|(_, r)| r.v_end <= 1e-3 * r.v0.max(1e-300))
        .count();
    let stayed = runs.iter().filter(|(_, r)| r.left_d.is_none()).count();
    let evidence = json!({
        "solutions": runs.len(), "samples": runs.len(), "sampler": Domain::Region.describe(), "t_end": t_end, "h": 5e-3,
        "linearization_slowest_rate": rate, "converged_V_end_below_1e-3_V0": converged, "stayed_in_D": stayed,
        "left_D_by": runs.iter().filter_map(|(_, r)| r.left_d.map(|(w, t)| json!({ "bound": w, "t": t }))).collect::<Vec<_>>(),
    });
    match runs.iter().find(|(_, r)| r.left_d.is_some()) {
        // (6.14) defines the region of attraction: what it promises is convergence. Leaving 𝒟 on
        // the way breaks the discharge of the assumptions ‖ω‖ ≤ ω^max and (6.50) along solutions —
        // one finding, counted at those entries (undischarged), not again here.
        Some((x, r)) if converged == runs.len() => Outcome::holds_on_samples(
            format!(
                "all {} simulated solutions from D_a converge (what a region of attraction promises); {} of them leave D on the way (first: {} at t = {:.3} s), the undischarged assumption counted at Sec 6.3.1 omega-max-premise and (6.50)",
                runs.len(),
                runs.len() - stayed,
                r.left_d.map(|l| l.0).unwrap_or(""),
                r.left_d.map(|l| l.1).unwrap_or(0.0)
            ),
            {
                let mut e = evidence;
                e["first_leaving_D"] = json!({ "initial_error_state": x, "initial_state": state_json(&x.to_state(&setup)), "run": r.json() });
                e
            },
        ),
        Some(_) | None if converged < runs.len() => Outcome::violated(
            format!(
                "{} of {} solutions from D_a did not converge within {t_end:.1} s",
                runs.len() - converged,
                runs.len()
            ),
            evidence.clone(),
            evidence,
        ),
        _ => Outcome::holds_on_samples(
            format!(
                "all {} simulated solutions from D_a stay in D and converge",
                runs.len()
            ),
            evidence,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
    }

    #[test]
    fn app_d_bounds_hold_under_their_stated_premises() {
        // Verdict rule 1: judged under the premises App. D states; violations where a stated
        // premise fails are recorded, not a violation. Negative control: the weakened copy fails
        // while meeting every premise.
        let c = ctx();
        for id in ["(D.9)", "(D.11)", "(6.36)"] {
            let o = fuzz_claim(&c, id, false);
            assert_eq!(o.verdict, Verdict::HoldsOnSamples, "{id}: {}", o.summary);
            assert!(
                o.summary.contains("premises the thesis states")
                    || o.evidence.get("outside_the_premises").is_none(),
                "{id}: {}",
                o.summary
            );
            assert_eq!(
                fuzz_claim(&c, id, true).verdict,
                Verdict::Violated,
                "{id} weakened"
            );
        }
    }

    #[test]
    fn eq_6_27_holds_and_its_weakened_copy_fails() {
        let c = ctx();
        assert_eq!(eq_6_27(&c).verdict, Verdict::HoldsOnSamples);
        assert_eq!(fuzz_claim(&c, "(6.27)", true).verdict, Verdict::Violated);
    }

    #[test]
    fn v1_bound_before_emax_holds_and_needs_its_x_term() {
        let c = ctx();
        assert_eq!(
            sec_6_3_1_v1_bound_before_emax(&c).verdict,
            Verdict::HoldsOnSamples
        );
        assert_eq!(
            sec_6_3_1_v1_bound_before_emax_with(&c, false).verdict,
            Verdict::Violated
        );
    }

    #[test]
    fn region_definition_and_its_negative_control() {
        let c = ctx();
        assert_eq!(eq_6_12(&c).verdict, Verdict::Verified);
        assert_eq!(eq_6_12_with(&c, 2.0).verdict, Verdict::Violated);
    }

    #[test]
    fn premises_are_not_implied_and_generous_bounds_are_not_flagged() {
        let c = ctx();
        let psi = c.params.psi;
        for (name, o) in [
            ("6.7", eq_6_7(&c)),
            ("6.50", eq_6_50(&c)),
            ("omega", sec_6_3_1_omega_max_premise(&c)),
            ("ep", sec_6_3_1_ep_max_premise(&c)),
        ] {
            // Verdict rule 3: an explicit assumption broken along a solution is undischarged,
            // never violated.
            assert_eq!(o.verdict, Verdict::Undischarged, "{name}: {}", o.summary);
            assert_ne!(o.verdict, Verdict::Violated);
            assert!(o.counterexample.is_some(), "{name}: the breaking solution");
        }
        // The same checks come out holding for bounds far beyond the peaks.
        assert_eq!(eq_6_7_with(&c, 3.0).verdict, Verdict::HoldsOnSamples);
        assert_eq!(eq_6_50_with(&c, 2.5 + psi).verdict, Verdict::HoldsOnSamples);
        assert_eq!(
            sec_6_3_1_omega_max_premise_with(&c, 1e3).verdict,
            Verdict::HoldsOnSamples
        );
        assert_eq!(
            sec_6_3_1_ep_max_premise_with(&c, 1e3).verdict,
            Verdict::HoldsOnSamples
        );
    }

    #[test]
    fn eq_6_13_and_its_negative_control() {
        let c = ctx();
        let o = eq_6_13(&c);
        assert_eq!(o.verdict, Verdict::HoldsOnSamples, "{}", o.summary);
        assert_eq!(eq_6_13_with(&c, 20.0).verdict, Verdict::Violated);
    }

    #[test]
    fn region_of_attraction_leaves_d() {
        let c = ctx();
        let o = eq_6_14(&c);
        assert_eq!(o.verdict, Verdict::HoldsOnSamples, "{}", o.summary);
        assert!(o.summary.contains("leave D"), "{}", o.summary);
    }

    #[test]
    fn premise_counterexample_reproduces() {
        let c = ctx();
        let o = sec_6_3_1_omega_max_premise(&c);
        let cx = o.counterexample.unwrap();
        let x: ErrorState = serde_json::from_value(cx["initial_error_state"].clone()).unwrap();
        let setup = setup_for(&c).unwrap();
        let h = cx["run"]["h"].as_f64().unwrap();
        let run = simulate(
            &setup,
            &x.to_state(&setup),
            h,
            cx["run"]["t_end"].as_f64().unwrap(),
        );
        assert!(run.max_omega.0 > c.params.omega_max);
    }
}
