//! The numbers Ch. 7 talks about, accumulated while a run streams: [`Summary`] and its parts.

use nalgebra::Vector3;
use serde::Serialize;

use super::{
    FailureSummary, LogRow, LyapunovMultipliers, PSI_THRESHOLDS, RegionParams, Simulator, failure,
};
use crate::controller::AttitudeLaw;
use crate::platform::MAX_ROTORS;
use crate::state::RotorVector;

/// A value and the time it occurred (the first such time, if the extreme repeats).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Peak {
    pub value: f64,
    pub t: f64,
}

impl Peak {
    pub(super) fn max() -> Self {
        Peak {
            value: f64::NEG_INFINITY,
            t: f64::NAN,
        }
    }
    pub(super) fn min() -> Self {
        Peak {
            value: f64::INFINITY,
            t: f64::NAN,
        }
    }
    #[inline]
    pub(super) fn raise(&mut self, v: f64, t: f64) {
        if v > self.value {
            *self = Peak { value: v, t };
        }
    }
    #[inline]
    pub(super) fn lower(&mut self, v: f64, t: f64) {
        if v < self.value {
            *self = Peak { value: v, t };
        }
    }
}

/// Time spent with Ψ above a threshold.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TimeAbove {
    pub threshold: f64,
    /// Number of control instants with Ψ > threshold × control period \[s\].
    pub seconds: f64,
}

/// The errors at the last logged instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FinalErrors {
    pub t: f64,
    pub p: [f64; 3],
    /// ‖e_p‖ \[m\].
    pub position_error: f64,
    /// ‖v‖ \[m/s\].
    pub speed: f64,
    pub psi: f64,
    /// ‖e_R‖.
    pub attitude_error: f64,
    /// ‖ω‖ \[rad/s\].
    pub angular_speed: f64,
}

/// What the actuators did, per rotor (index i is rotor i+1).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RotorSummary {
    pub rotor: usize,
    /// Fraction of control instants clamped at the lower limit.
    pub at_lower_limit_fraction: f64,
    /// Fraction of control instants clamped at the upper limit.
    pub at_upper_limit_fraction: f64,
    /// If clamped at the lower limit from t = 0: the first instant it was not (None if never clamped
    /// at t = 0; the duration if it stayed clamped).
    pub initially_at_lower_limit_until: Option<f64>,
    /// Smallest and largest commanded thrust c_f u_r,i \[N\] (before noise and saturation).
    pub commanded_thrust_min: f64,
    pub commanded_thrust_max: f64,
    /// The thrust limits \[N\].
    pub thrust_limits: [f64; 2],
}

/// Whether the run stayed in 𝒟 (6.12) with Ψ ≤ ψ (6.50).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RegionSummary {
    pub params: RegionParams,
    pub inside_throughout: bool,
    /// Fraction of control instants inside.
    pub fraction_inside: f64,
    /// The first instant outside, if any, and which bounds it broke ("e_p", "psi", "omega").
    pub first_exit: Option<RegionExit>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RegionExit {
    pub t: f64,
    pub violated: Vec<&'static str>,
}

/// V along the run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LyapunovSummary {
    pub c1: f64,
    pub c2: f64,
    pub initial: f64,
    pub max: Peak,
    pub last: f64,
    /// Number of control periods over which V increased by more than 1e-12 (1 + |V|).
    pub increasing_steps: usize,
    /// The largest such increase.
    pub largest_increase: f64,
}

/// The numbers Ch. 7 discusses, for one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub scenario: String,
    pub controller: AttitudeLaw,
    pub noise: bool,
    pub saturation: bool,
    /// Logged instants (duration / control period + 1 unless the run diverged).
    pub samples: usize,
    /// Ψ(R(0), R_d(0)).
    pub psi_initial: f64,
    pub max_psi: Peak,
    pub time_psi_above: Vec<TimeAbove>,
    /// max ‖ω‖ \[rad/s\].
    pub max_angular_speed: Peak,
    /// max ‖e_p‖ \[m\].
    pub max_position_error: Peak,
    /// ‖e_p(0)‖ \[m\].
    pub initial_position_error: f64,
    /// The last instant at which ‖e_p‖ exceeded 2 % of max_t ‖e_p‖ (the band of the largest error,
    /// which is the initial error when the vehicle starts away from p_r, and the excursion in
    /// 7.3.3, where it starts at p_r); 0 if never; None if it was still outside at the end.
    pub settling_time: Option<f64>,
    pub final_errors: FinalErrors,
    /// Fraction of control instants with at least one rotor clamped.
    pub saturated_fraction: f64,
    pub rotors: Vec<RotorSummary>,
    /// max ‖P*⊥ R F1 F2† τ_r‖ (5.21) \[N\].
    pub max_spurious_force: Peak,
    /// ∫ ‖spurious force‖ dt \[N s\] (rectangle rule on the control instants).
    pub spurious_force_integral: f64,
    /// max ‖ω_d‖ \[rad/s\].
    pub max_desired_angular_speed: Peak,
    /// ∫ ‖ω_d‖ dt \[rad\].
    pub desired_angular_speed_integral: f64,
    /// max and min of f̂_r · R_r e1 (Fig. 7.16).
    pub heading_projection_max: Peak,
    pub heading_projection_min: Peak,
    pub region: RegionSummary,
    pub lyapunov: LyapunovSummary,
    /// Control instants at which the controller met a degenerate case.
    pub degenerate_steps: usize,
    /// If the state became non-finite or left a 10⁶ m ball: when (the run stopped there).
    pub diverged_at: Option<f64>,
    /// The rotor failure, the reconfiguration and the recovery ([`failure`]); absent without a failure.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<FailureSummary>,
}

/// Streaming accumulation of a [`Summary`]: fixed-size state plus one f64 per instant (‖e_p‖).
pub(super) struct SummaryBuilder {
    scenario: String,
    controller: AttitudeLaw,
    noise: bool,
    saturation: bool,
    period: f64,
    n: usize,
    region: RegionParams,
    lyap: LyapunovMultipliers,
    samples: usize,
    psi_initial: f64,
    initial_position_error: f64,
    max_psi: Peak,
    above: [usize; PSI_THRESHOLDS.len()],
    max_omega: Peak,
    max_ep: Peak,
    ep_history: Vec<f64>,
    last: Option<LogRow>,
    any_saturated: usize,
    low_count: [usize; MAX_ROTORS],
    high_count: [usize; MAX_ROTORS],
    initially_low: [bool; MAX_ROTORS],
    low_until: [Option<f64>; MAX_ROTORS],
    cmd_min: [f64; MAX_ROTORS],
    cmd_max: [f64; MAX_ROTORS],
    cf: RotorVector<f64>,
    limits: [[f64; 2]; MAX_ROTORS],
    max_spurious: Peak,
    spurious_integral: f64,
    max_omega_d: Peak,
    omega_d_integral: f64,
    proj_max: Peak,
    proj_min: Peak,
    inside: usize,
    first_exit: Option<RegionExit>,
    v_initial: f64,
    v_max: Peak,
    v_prev: f64,
    v_increasing: usize,
    v_largest_increase: f64,
    degenerate: usize,
    pub(super) diverged_at: Option<f64>,
    failure: Option<failure::FailureTracker>,
}

impl SummaryBuilder {
    pub(super) fn new(sim: &Simulator, steps: usize) -> Self {
        let sc = &sim.scenario;
        let n = sim.platform.n();
        let mut limits = [[0.0; 2]; MAX_ROTORS];
        for (i, r) in sim.platform.rotors.iter().enumerate() {
            limits[i] = [r.thrust_min, r.thrust_max];
        }
        SummaryBuilder {
            scenario: sc.name.clone(),
            controller: sc.controller,
            noise: sc.noise.enabled,
            saturation: sc.saturation,
            period: sc.control_period,
            n,
            region: sc.region,
            lyap: sc.lyapunov,
            samples: 0,
            psi_initial: f64::NAN,
            initial_position_error: f64::NAN,
            max_psi: Peak::max(),
            above: [0; PSI_THRESHOLDS.len()],
            max_omega: Peak::max(),
            max_ep: Peak::max(),
            ep_history: Vec::with_capacity(steps + 1),
            last: None,
            any_saturated: 0,
            low_count: [0; MAX_ROTORS],
            high_count: [0; MAX_ROTORS],
            initially_low: [false; MAX_ROTORS],
            low_until: [None; MAX_ROTORS],
            cmd_min: [f64::INFINITY; MAX_ROTORS],
            cmd_max: [f64::NEG_INFINITY; MAX_ROTORS],
            cf: sim.thrust_coefficients,
            limits,
            max_spurious: Peak::max(),
            spurious_integral: 0.0,
            max_omega_d: Peak::max(),
            omega_d_integral: 0.0,
            proj_max: Peak::max(),
            proj_min: Peak::min(),
            inside: 0,
            first_exit: None,
            v_initial: f64::NAN,
            v_max: Peak::max(),
            v_prev: f64::NAN,
            v_increasing: 0,
            v_largest_increase: 0.0,
            degenerate: 0,
            diverged_at: None,
            failure: sim
                .failure
                .as_ref()
                .map(|f| failure::FailureTracker::new(f, n, steps)),
        }
    }

    pub(super) fn push(&mut self, r: &LogRow, u_commanded: &RotorVector<f64>) {
        let t = r.t;
        let ep = Vector3::from(r.e_p).norm();
        let omega = Vector3::from(r.omega).norm();
        if self.samples == 0 {
            self.psi_initial = r.psi;
            self.initial_position_error = ep;
            self.v_initial = r.lyapunov;
            for i in 0..self.n {
                self.initially_low[i] = (r.saturated_low >> i) & 1 == 1;
            }
        } else {
            let rise = r.lyapunov - self.v_prev;
            if rise > 1e-12 * (1.0 + self.v_prev.abs()) {
                self.v_increasing += 1;
                self.v_largest_increase = self.v_largest_increase.max(rise);
            }
        }
        self.v_prev = r.lyapunov;
        self.samples += 1;
        self.max_psi.raise(r.psi, t);
        for (count, thr) in self.above.iter_mut().zip(PSI_THRESHOLDS) {
            *count += usize::from(r.psi > thr);
        }
        self.max_omega.raise(omega, t);
        self.max_ep.raise(ep, t);
        self.ep_history.push(ep);
        if (r.saturated_low | r.saturated_high) != 0 {
            self.any_saturated += 1;
        }
        for i in 0..self.n {
            let low = (r.saturated_low >> i) & 1 == 1;
            self.low_count[i] += usize::from(low);
            self.high_count[i] += usize::from((r.saturated_high >> i) & 1 == 1);
            if self.initially_low[i] && !low && self.low_until[i].is_none() {
                self.low_until[i] = Some(t);
            }
            let cmd = self.cf[i] * u_commanded[i];
            self.cmd_min[i] = self.cmd_min[i].min(cmd);
            self.cmd_max[i] = self.cmd_max[i].max(cmd);
        }
        let spurious = Vector3::from(r.spurious_force).norm();
        self.max_spurious.raise(spurious, t);
        self.spurious_integral += spurious * self.period;
        let omega_d = Vector3::from(r.omega_d).norm();
        if omega_d.is_finite() {
            self.max_omega_d.raise(omega_d, t);
            self.omega_d_integral += omega_d * self.period;
        }
        self.proj_max.raise(r.heading_projection, t);
        self.proj_min.lower(r.heading_projection, t);
        let (ep_out, psi_out, omega_out) = (
            ep >= self.region.ep_max,
            r.psi > self.region.psi,
            omega >= self.region.omega_max,
        );
        if ep_out || psi_out || omega_out {
            if self.first_exit.is_none() {
                let violated = [(ep_out, "e_p"), (psi_out, "psi"), (omega_out, "omega")]
                    .into_iter()
                    .filter_map(|(out, name)| out.then_some(name))
                    .collect();
                self.first_exit = Some(RegionExit { t, violated });
            }
        } else {
            self.inside += 1;
        }
        self.v_max.raise(r.lyapunov, t);
        self.degenerate += usize::from(r.degenerate);
        if let Some(f) = self.failure.as_mut() {
            f.push(r);
        }
        self.last = Some(*r);
    }

    pub(super) fn finish(self) -> Summary {
        let last = self.last.expect("every run logs t = 0");
        let failure = self
            .failure
            .as_ref()
            .map(|f| f.finish(self.diverged_at.is_some()));
        let samples = self.samples as f64;
        let band = 0.02 * self.max_ep.value;
        let settling_time = match self.ep_history.iter().rposition(|&e| e > band) {
            None => Some(0.0),
            Some(k) if k + 1 == self.ep_history.len() => None,
            Some(k) => Some((k + 1) as f64 * self.period),
        };
        let rotors = (0..self.n)
            .map(|i| RotorSummary {
                rotor: i + 1,
                at_lower_limit_fraction: self.low_count[i] as f64 / samples,
                at_upper_limit_fraction: self.high_count[i] as f64 / samples,
                initially_at_lower_limit_until: self.initially_low[i]
                    .then(|| self.low_until[i].unwrap_or(last.t)),
                commanded_thrust_min: self.cmd_min[i],
                commanded_thrust_max: self.cmd_max[i],
                thrust_limits: self.limits[i],
            })
            .collect();
        Summary {
            scenario: self.scenario,
            controller: self.controller,
            noise: self.noise,
            saturation: self.saturation,
            samples: self.samples,
            psi_initial: self.psi_initial,
            max_psi: self.max_psi,
            time_psi_above: PSI_THRESHOLDS
                .iter()
                .zip(self.above)
                .map(|(&threshold, count)| TimeAbove {
                    threshold,
                    seconds: count as f64 * self.period,
                })
                .collect(),
            max_angular_speed: self.max_omega,
            max_position_error: self.max_ep,
            initial_position_error: self.initial_position_error,
            settling_time,
            final_errors: FinalErrors {
                t: last.t,
                p: last.p,
                position_error: Vector3::from(last.e_p).norm(),
                speed: Vector3::from(last.v).norm(),
                psi: last.psi,
                attitude_error: Vector3::from(last.e_r).norm(),
                angular_speed: Vector3::from(last.omega).norm(),
            },
            saturated_fraction: self.any_saturated as f64 / samples,
            rotors,
            max_spurious_force: self.max_spurious,
            spurious_force_integral: self.spurious_integral,
            max_desired_angular_speed: self.max_omega_d,
            desired_angular_speed_integral: self.omega_d_integral,
            heading_projection_max: self.proj_max,
            heading_projection_min: self.proj_min,
            region: RegionSummary {
                params: self.region,
                inside_throughout: self.first_exit.is_none(),
                fraction_inside: self.inside as f64 / samples,
                first_exit: self.first_exit,
            },
            lyapunov: LyapunovSummary {
                c1: self.lyap.c1,
                c2: self.lyap.c2,
                initial: self.v_initial,
                max: self.v_max,
                last: last.lyapunov,
                increasing_steps: self.v_increasing,
                largest_increase: self.v_largest_increase,
            },
            degenerate_steps: self.degenerate,
            diverged_at: self.diverged_at,
            failure,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::{LogRow, Scenario, Simulator};

    /// A step counts as an increase of V only above its relative rounding floor 1e-12 (1 + |V|): at
    /// V = 100 a rise of 1e-11 (1e-13 V) is rounding, a rise of 1e-9 is an increase.
    #[test]
    fn a_rise_of_v_counts_only_above_its_relative_rounding_floor() {
        let sim = Simulator::new(&Scenario::builtin("7.3.1").unwrap()).unwrap();
        let mut b = SummaryBuilder::new(&sim, 3);
        let u = RotorVector::zeros();
        for (k, v) in [100.0, 100.0 + 1e-11, 100.0 + 1e-11 + 1e-9]
            .into_iter()
            .enumerate()
        {
            let row = LogRow {
                lyapunov: v,
                ..LogRow::at_rest(k as f64 * 0.002)
            };
            b.push(&row, &u);
        }
        assert_eq!(b.finish().lyapunov.increasing_steps, 1);
    }

    /// The settling time is the instant after the last sample outside 2 % of the largest error; 0 if
    /// none is outside, and None if the last sample itself is still outside the band.
    #[test]
    fn the_settling_time_is_none_while_the_last_sample_is_outside_the_band() {
        let sim = Simulator::new(&Scenario::builtin("7.3.1").unwrap()).unwrap();
        let settle = |errors: &[f64]| {
            let mut b = SummaryBuilder::new(&sim, errors.len());
            for (k, &e) in errors.iter().enumerate() {
                let row = LogRow {
                    e_p: [e, 0.0, 0.0],
                    ..LogRow::at_rest(k as f64 * 0.002)
                };
                b.push(&row, &RotorVector::zeros());
            }
            b.finish().settling_time
        };
        assert_eq!(settle(&[1.0, 0.5, 0.001, 0.0]), Some(2.0 * 0.002));
        assert_eq!(settle(&[1.0, 0.001, 0.5]), None);
    }
}
