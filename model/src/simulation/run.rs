//! The sampled-data runner: u held over each control period, (2.22) integrated by RKMK4, one
//! [`LogRow`] per control instant, and the finished [`Simulation`] with its CSV log.

use nalgebra::Vector3;
use serde::Serialize;

use super::summary::SummaryBuilder;
use super::{FailurePlan, LeeFeedforward, MAX_LOGGED_STEPS, OrnsteinUhlenbeck, Scenario, Summary};
use crate::allocation::Allocation;
use crate::controller::{
    AttitudeLaw, ControlFlags, HoverController, HoverDirection, Reference, desired_angular_velocity,
};
use crate::error::ModelError;
use crate::integrator::rkmk4_step;
use crate::platform::{MAX_ROTORS, Platform};
use crate::so3::log_so3;
use crate::state::{RotorVector, State};

/// One control instant of a run. Rotor arrays are padded to [`MAX_ROTORS`]; the first n count.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LogRow {
    /// t \[s\].
    pub t: f64,
    /// p \[m\].
    pub p: [f64; 3],
    /// v \[m/s\].
    pub v: [f64; 3],
    /// R as a rotation vector (angle × axis) \[rad\].
    pub rotation_vector: [f64; 3],
    /// ω \[rad/s\].
    pub omega: [f64; 3],
    /// e_p = p − p_r \[m\].
    pub e_p: [f64; 3],
    /// e_R (5.9).
    pub e_r: [f64; 3],
    /// Ψ(R, R_d) (5.8).
    pub psi: f64,
    /// u_r, the controller's command \[(rad/s)²\].
    pub u_commanded: [f64; MAX_ROTORS],
    /// u applied to the plant over the next period (after noise and saturation) \[(rad/s)²\].
    pub u: [f64; MAX_ROTORS],
    /// c_f,i u_i, the applied thrust per rotor \[N\].
    pub thrust: [f64; MAX_ROTORS],
    /// Bit i set: rotor i+1 was clamped at its lower limit.
    pub saturated_low: u16,
    /// Bit i set: rotor i+1 was clamped at its upper limit.
    pub saturated_high: u16,
    /// f_r (5.4) \[N\].
    pub f_r: [f64; 3],
    /// P*⊥ R F1 F2† τ_r (5.21) \[N\].
    pub spurious_force: [f64; 3],
    /// X = P* f_r − f_r (5.20) \[N\].
    pub misalignment: [f64; 3],
    /// ω_d (D.6) with ḟ_r (6.4) from the actual acceleration under the applied u \[rad/s\].
    pub omega_d: [f64; 3],
    /// f̂_r · R_r e1 (Fig. 7.16).
    pub heading_projection: f64,
    /// V1 (6.16).
    pub v1: f64,
    /// V2 (6.17).
    pub v2: f64,
    /// V = V1 + V2 (6.15).
    pub lyapunov: f64,
    /// The controller met a degenerate case (f_r ≈ 0 or f̂_r ∥ R_r e1).
    pub degenerate: bool,
}

#[cfg(test)]
impl LogRow {
    /// A row at time t with every other field zero: the base of the tests' synthetic logs.
    pub(crate) fn at_rest(t: f64) -> Self {
        LogRow {
            t,
            p: [0.0; 3],
            v: [0.0; 3],
            rotation_vector: [0.0; 3],
            omega: [0.0; 3],
            e_p: [0.0; 3],
            e_r: [0.0; 3],
            psi: 0.0,
            u_commanded: [0.0; MAX_ROTORS],
            u: [0.0; MAX_ROTORS],
            thrust: [0.0; MAX_ROTORS],
            saturated_low: 0,
            saturated_high: 0,
            f_r: [0.0; 3],
            spurious_force: [0.0; 3],
            misalignment: [0.0; 3],
            omega_d: [0.0; 3],
            heading_projection: 0.0,
            v1: 0.0,
            v2: 0.0,
            lyapunov: 0.0,
            degenerate: false,
        }
    }
}

/// A validated scenario, ready to run.
#[derive(Clone, Debug)]
pub struct Simulator {
    /// The scenario (validated).
    pub scenario: Scenario,
    /// The platform it flies.
    pub platform: Platform,
    /// The controller (its `law` is the scenario's).
    pub controller: HoverController<f64>,
    /// p_r and r̂1.
    pub reference: Reference<f64>,
    /// The initial state.
    pub initial: State<f64>,
    pub(super) thrust_coefficients: RotorVector<f64>,
    /// A rotor failing in flight ([`Simulator::with_failure`]; [`failure`](super::failure)).
    pub failure: Option<FailurePlan>,
}

impl Simulator {
    /// Validates `scenario`, loads its platform and builds the controller. A platform without a
    /// hover direction (outside the class of Sec. 5.1) cannot be flown by this controller: that is
    /// reported as an error on the field `platform`.
    pub fn new(scenario: &Scenario) -> Result<Self, ModelError> {
        scenario.validate()?;
        let platform = scenario.load_platform()?;
        let alloc = Allocation::new(&platform);
        // dim ker F2 = 1: the default b̂ (unchanged); ≥ 2: the margin LP of (4.8).
        let hover = HoverDirection::preferential(&platform, &alloc).ok_or_else(|| {
            ModelError::invalid(
                "platform",
                "must admit a hover direction b̂ ∈ ker F2 with F1 b̂ ≠ 0 (Prop 4.2) to be flown by the controller of Ch. 5",
                &platform.name,
            )
        })?;
        let mut controller = HoverController::new(&platform, &alloc, &hover, &scenario.gains);
        controller.law = scenario.controller;
        let reference = Reference {
            position: Vector3::from(scenario.reference.position),
            heading: Vector3::from(scenario.reference.heading).normalize(),
        };
        let initial = State {
            p: Vector3::from(scenario.initial.position),
            v: Vector3::from(scenario.initial.velocity),
            r: scenario.initial_attitude()?,
            omega: Vector3::from(scenario.initial.angular_velocity),
        };
        let mut thrust_coefficients = RotorVector::zeros();
        for (i, r) in platform.rotors.iter().enumerate() {
            thrust_coefficients[i] = r.thrust_coefficient;
        }
        Ok(Simulator {
            scenario: scenario.clone(),
            platform,
            controller,
            reference,
            initial,
            thrust_coefficients,
            failure: None,
        })
    }

    /// Runs the scenario and keeps the log.
    pub fn run(&self) -> Simulation {
        // Reserved up to the logged-run cap only: a longer run grows the log as it goes.
        let mut log = Vec::with_capacity(self.scenario.steps().min(MAX_LOGGED_STEPS) + 1);
        let summary = self.run_from(&self.initial, |row| log.push(*row));
        Simulation {
            scenario: self.scenario.clone(),
            n: self.platform.n(),
            log,
            summary,
        }
    }

    /// Runs from `initial` (instead of the scenario's), handing each row to `observe`; returns the
    /// summary. This is the loop the Monte-Carlo mode uses without a log.
    pub fn run_from<F: FnMut(&LogRow)>(&self, initial: &State<f64>, mut observe: F) -> Summary {
        let sc = &self.scenario;
        // The plant is always the intact vehicle; after a reconfiguration `c` is the controller of the
        // remaining rotors (built in `FailurePlan::new`, swapped here by reference: no allocation).
        let mut c = &self.controller;
        let plant = &self.controller.plant;
        let failure = self.failure.as_ref();
        let period = sc.control_period;
        let h = period / sc.substeps as f64;
        let steps = sc.steps();
        let n = self.platform.n();
        let mut noise = sc
            .noise
            .enabled
            .then(|| OrnsteinUhlenbeck::new(&sc.noise, period, n));
        let mut acc = SummaryBuilder::new(self, steps);

        let mut s = *initial;
        // Lee's feed-forward needs v̇ for ḟ_r (6.4); v̇ depends on the input being computed (the
        // circularity of Sec. 5.4), so it is taken under the previously applied input. At t = 0 that
        // is the thesis law's (saturated) command. ω̇_d is a backward difference over one period
        // (zero at t = 0). The thesis gives no implementation of this feed-forward (unstated).
        let mut u_prev = {
            let u0 = c.control(&s, &self.reference);
            if sc.saturation {
                plant.saturate(&u0)
            } else {
                u0
            }
        };
        let mut omega_d_prev: Option<Vector3<f64>> = None;

        for k in 0..=steps {
            let t = k as f64 * period;
            if let Some(f) = failure
                && f.reconfigure_step == Some(k)
                && let Some(rc) = f.reconfigured.as_ref()
            {
                c = rc;
            }
            let feedforward = match sc.controller {
                AttitudeLaw::Thesis => None,
                AttitudeLaw::Lee => {
                    let mut flags = ControlFlags::default();
                    let (f_r, r_d) = c.desired_attitude(&s, &self.reference, &mut flags);
                    let v_dot = plant.derivative(&s, &u_prev).v_dot;
                    let f_r_dot = c.reference_force_rate(&s.v, &v_dot);
                    let w_d = finite_or_zero(desired_angular_velocity(
                        &r_d,
                        &f_r,
                        &f_r_dot,
                        &self.reference.heading,
                    ));
                    let w_d_dot = omega_d_rate(sc.lee_feedforward, &w_d, omega_d_prev, period);
                    omega_d_prev = Some(w_d);
                    Some((w_d, w_d_dot))
                }
            };
            let terms = c.evaluate(&s, &self.reference, feedforward);

            let mut u = terms.u_r;
            if let Some(ou) = noise.as_mut() {
                u += ou.sample();
            }
            let (mut low, mut high) = (0u16, 0u16);
            if sc.saturation {
                for i in 0..n {
                    if u[i] < plant.u_min[i] {
                        low |= 1 << i;
                    } else if u[i] > plant.u_max[i] {
                        high |= 1 << i;
                    }
                }
                u = plant.saturate(&u);
            }
            if let Some(f) = failure {
                f.apply(k, &mut u, &mut low, &mut high);
            }

            // ω_d as the audit computes it: (D.6) with ḟ_r from the acceleration actually produced.
            let v_dot = plant.derivative(&s, &u).v_dot;
            let f_r_dot = c.reference_force_rate(&s.v, &v_dot);
            // (D.6) divides by ‖f_r‖ and ‖f̂_r × r̂1‖²: at the degenerate cases the controller flags it is
            // undefined (NaN or ~1e18), so it is logged as 0 with the row's `degenerate` flag set.
            let degenerate = terms.flags.any();
            let omega_d = if degenerate {
                Vector3::zeros()
            } else {
                desired_angular_velocity(&terms.r_d, &terms.f_r, &f_r_dot, &self.reference.heading)
            };

            let (c1, c2) = (sc.lyapunov.c1, sc.lyapunov.c2);
            let (kp, kr) = (c.gains.kp, c.gains.kr);
            let v1 = 0.5 * plant.mass * s.v.norm_squared()
                + 0.5 * kp * terms.e_p.norm_squared()
                + c1 * terms.e_p.dot(&s.v);
            let v2 = 0.5 * s.omega.dot(&(plant.inertia * s.omega))
                + kr * terms.psi
                + c2 * terms.e_r.dot(&s.omega);

            let f_norm = terms.f_r.norm();
            // At f_r = 0 the controller's w3 is its fallback R d*, the third column of R_w (5.5).
            let heading_projection = if f_norm > 0.0 {
                terms.f_r.dot(&self.reference.heading) / f_norm
            } else {
                terms.r_w.column(2).dot(&self.reference.heading)
            };
            let mut row = LogRow {
                t,
                p: s.p.into(),
                v: s.v.into(),
                rotation_vector: log_so3(&s.r).into(),
                omega: s.omega.into(),
                e_p: terms.e_p.into(),
                e_r: terms.e_r.into(),
                psi: terms.psi,
                u_commanded: [0.0; MAX_ROTORS],
                u: [0.0; MAX_ROTORS],
                thrust: [0.0; MAX_ROTORS],
                saturated_low: low,
                saturated_high: high,
                f_r: terms.f_r.into(),
                spurious_force: terms.spurious_force.into(),
                misalignment: terms.misalignment.into(),
                omega_d: omega_d.into(),
                heading_projection,
                v1,
                v2,
                lyapunov: v1 + v2,
                degenerate,
            };
            for i in 0..n {
                row.u_commanded[i] = terms.u_r[i];
                row.u[i] = u[i];
                row.thrust[i] = self.thrust_coefficients[i] * u[i];
            }
            acc.push(&row, &terms.u_r);
            observe(&row);

            if k == steps {
                break;
            }
            // Zero-order hold: F1 u and F2 u are constant over the period, so formed once (the same bits
            // as `plant.derivative` forming them per stage). The closure is inlined into the four stages.
            let (force, moment) = plant.body_wrench(&u);
            for _ in 0..sc.substeps {
                s = rkmk4_step(
                    &s,
                    h,
                    #[inline(always)]
                    |x| plant.derivative_from_wrench(x, &force, &moment),
                );
            }
            if !s.is_finite()
                || s.p.norm() > DIVERGENCE_RADIUS
                || s.v.norm() > DIVERGENCE_SPEED
                || s.omega.norm() > DIVERGENCE_ANGULAR_SPEED
            {
                acc.diverged_at = Some(t + period);
                break;
            }
            u_prev = u;
        }
        acc.finish()
    }
}

/// Beyond this distance from the origin \[m\] a run counts as diverged and stops.
const DIVERGENCE_RADIUS: f64 = 1e6;
/// Beyond this speed \[m/s\] a run counts as diverged and stops (m ‖v‖² and k_v ‖v‖ stay finite).
const DIVERGENCE_SPEED: f64 = 1e7;
/// Beyond this angular speed \[rad/s\] a run counts as diverged and stops (ωᵀ J ω stays finite).
const DIVERGENCE_ANGULAR_SPEED: f64 = 1e9;

/// (5.24)'s ω̇_d as [`LeeFeedforward`] realises it: the backward difference (ω_d(t_k) − ω_d(t_{k−1}))/T of
/// ω_d over one control period T (zero at the first step), or zero.
fn omega_d_rate(
    feedforward: LeeFeedforward,
    omega_d: &Vector3<f64>,
    previous: Option<Vector3<f64>>,
    period: f64,
) -> Vector3<f64> {
    match (feedforward, previous) {
        (LeeFeedforward::BackwardDifference, Some(p)) => (omega_d - p) / period,
        _ => Vector3::zeros(),
    }
}

fn finite_or_zero(v: Vector3<f64>) -> Vector3<f64> {
    if v.iter().all(|x| x.is_finite()) {
        v
    } else {
        Vector3::zeros()
    }
}

/// A finished run: the scenario, the log and its summary.
#[derive(Clone, Debug)]
pub struct Simulation {
    pub scenario: Scenario,
    /// Number of rotors (columns of the rotor arrays that count).
    pub n: usize,
    pub log: Vec<LogRow>,
    pub summary: Summary,
}

impl Simulation {
    /// Writes the log as CSV (one header line, one line per control instant).
    pub fn write_csv<W: std::io::Write>(&self, mut w: W) -> std::io::Result<()> {
        let mut header: Vec<String> = vec!["t".into()];
        let v3 = |name: &str| ["x", "y", "z"].map(|c| format!("{name}_{c}"));
        for name in ["p", "v", "rotvec", "omega", "e_p", "e_R"] {
            header.extend(v3(name));
        }
        header.push("psi".into());
        for name in ["u_cmd", "u", "thrust", "sat_low", "sat_high"] {
            header.extend((1..=self.n).map(|i| format!("{name}_{i}")));
        }
        for name in ["f_r", "f_spurious", "X", "omega_d"] {
            header.extend(v3(name));
        }
        header.extend(["heading_projection", "V1", "V2", "V", "degenerate"].map(String::from));
        writeln!(w, "{}", header.join(","))?;
        let mut line = String::with_capacity(1024);
        for r in &self.log {
            line.clear();
            let mut put = |x: f64| {
                use std::fmt::Write as _;
                if !line.is_empty() {
                    line.push(',');
                }
                let _ = write!(line, "{x}");
            };
            put(r.t);
            for a in [&r.p, &r.v, &r.rotation_vector, &r.omega, &r.e_p, &r.e_r] {
                a.iter().for_each(|&x| put(x));
            }
            put(r.psi);
            for a in [&r.u_commanded, &r.u, &r.thrust] {
                a[..self.n].iter().for_each(|&x| put(x));
            }
            for bits in [r.saturated_low, r.saturated_high] {
                (0..self.n).for_each(|i| put(f64::from((bits >> i) & 1)));
            }
            for a in [&r.f_r, &r.spurious_force, &r.misalignment, &r.omega_d] {
                a.iter().for_each(|&x| put(x));
            }
            for x in [r.heading_projection, r.v1, r.v2, r.lyapunov] {
                put(x);
            }
            put(f64::from(u8::from(r.degenerate)));
            writeln!(w, "{line}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The backward difference has the sign of the derivative: ω_d(t) = a t sampled at T gives
    /// ω̇_d = a, not −a (the flights diverge either way, so no flight pins it); zero at the first
    /// step and without the feed-forward.
    #[test]
    fn omega_d_rate_is_the_backward_difference() {
        let (a, period) = (Vector3::new(0.3, -2.0, 5.0), 0.002);
        let (prev, now) = (a * (7.0 * period), a * (8.0 * period));
        let rate = omega_d_rate(LeeFeedforward::BackwardDifference, &now, Some(prev), period);
        assert!((rate - a).norm() < 1e-12 * a.norm(), "{rate}");
        assert_eq!(
            omega_d_rate(LeeFeedforward::BackwardDifference, &now, None, period),
            Vector3::zeros()
        );
        let off = omega_d_rate(
            LeeFeedforward::AngularVelocityOnly,
            &now,
            Some(prev),
            period,
        );
        assert_eq!(off, Vector3::zeros());
    }
}
