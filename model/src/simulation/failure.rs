//! Rotor failures in flight, and the controller's reconfiguration (Prop 4.4, Sec. 4 with rotors lost).
//!
//! A [`FailureSpec`] stops one rotor (1-based, as in the thesis and `classify --fail`) at a time T: from
//! the first control instant t_k ≥ T on, its applied input (after noise and saturation) is zero, so its
//! thrust is zero (the resolution is one control period; exact when T is a multiple of it). Two
//! behaviours:
//!
//! - no reconfiguration: the controller keeps F1, F2, F2†, b̂, d* of the intact platform (what happens
//!   when nothing reacts);
//! - `reconfigure_delay = D`: at the first instant ≥ T + D the controller is swapped for one built for
//!   the remaining rotors — F1, F2 and F2† of the reduced platform, its preferential direction
//!   ([`HoverDirection::preferential`]: the margin LP of (4.8) when dim ker F2 ≥ 2), d* and R_b — embedded
//!   back in the original rotor numbering with a zero column (F1, F2) and a zero row (F2†, b̂) for the
//!   failed rotor. It is built once, in [`FailurePlan::new`], outside the step: the swap in the loop is
//!   a pointer change and allocates nothing.
//!
//! The reduced platform is judged by the static analysis, [`Analysis::with_failures`] — the library
//! call behind `classify --fail i`. Reconfiguration is applied only when it says the reduced platform is
//! statically hoverable (Prop 4.2 with δ b̂ ∈ ℋ); otherwise (rank F2 < 3, no hover direction, or a hover
//! input outside the margin set ℋ) the summary says so and the old allocation stays.
//!
//! **Recovered** (the summary's definition): the run did not diverge, the last [`RECOVERY_WINDOW`]
//! seconds of the run start at or after the failure, and throughout them ‖e_p‖ < [`RECOVERY_POSITION`]
//! and Ψ(R, R_d) < [`RECOVERY_PSI`]. The **recovery time** is measured from the failure instant to the
//! first instant after which both thresholds hold until the end of the run (0 if they never broke).

use serde::{Deserialize, Serialize};

use super::{Peak, Scenario, Simulator};
use crate::allocation::Allocation;
use crate::analysis::{Analysis, HoverOptions};
use crate::controller::{AttitudeLaw, HoverController, HoverDirection};
use crate::error::ModelError;
use crate::gains::Gains;
use crate::platform::{MAX_ROTORS, Platform};
use crate::state::RotorVector;

/// ‖e_p‖ below this \[m\] counts as hovering at p_r.
pub const RECOVERY_POSITION: f64 = 0.05;
/// Ψ below this counts as the attitude recovered.
pub const RECOVERY_PSI: f64 = 1e-3;
/// The thresholds must hold over the last this many seconds of the run.
pub const RECOVERY_WINDOW: f64 = 2.0;

/// One rotor stopping in flight.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FailureSpec {
    /// The rotor, 1-based (thesis numbering).
    pub rotor: usize,
    /// When it stops \[s\].
    pub time: f64,
    /// Reconfigure the controller this many seconds after the failure; `None`: never.
    pub reconfigure_delay: Option<f64>,
}

impl FailureSpec {
    /// Checks the spec against a platform of `n` rotors and a run of `duration` seconds.
    pub fn validate(&self, n: usize, duration: f64) -> Result<(), ModelError> {
        if self.rotor == 0 || self.rotor > n {
            return Err(ModelError::invalid(
                "failure.rotor",
                format!("rotor indices are 1..={n}"),
                self.rotor,
            ));
        }
        if !(self.time.is_finite() && self.time >= 0.0 && self.time <= duration) {
            return Err(ModelError::invalid(
                "failure.time",
                format!("must be finite, >= 0 and at most the duration {duration} s"),
                self.time,
            ));
        }
        if let Some(d) = self.reconfigure_delay
            && !(d.is_finite() && d >= 0.0)
        {
            return Err(ModelError::invalid(
                "failure.reconfigure_delay",
                "must be finite and >= 0",
                d,
            ));
        }
        Ok(())
    }
}

impl Scenario {
    /// A hover at the origin on the thesis platform: at rest at p_r = 0, R(0) = I, heading e1, thesis
    /// law, saturation on, noise off — the set-up of the failure runs (not a thesis manoeuvre).
    pub fn hover(duration: f64) -> Self {
        Scenario::thesis_manoeuvre(
            "hover",
            "hover at the origin (failure runs; not a thesis manoeuvre)",
            [0.0; 3],
            None,
            [0.0; 3],
            duration,
        )
    }
}

/// What the static analysis says about the platform without the failed rotor.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReducedPlatform {
    /// Rotors left.
    pub rotors: usize,
    /// rank F2 of the remaining rotors.
    pub rank_f2: usize,
    /// dim ker F2 of the remaining rotors.
    pub kernel_dim: usize,
    /// Prop 4.2 with δ b̂ ∈ ℋ, as `classify --fail` reports it.
    pub statically_hoverable: bool,
    /// The best hover margin of the static analysis (fraction of the range; None without a hover point).
    pub margin: Option<f64>,
    /// The margin fraction ℋ needs.
    pub margin_fraction: f64,
    /// b̂ the reconfigured controller uses, in the original numbering (0 for the failed rotor).
    pub b_hat: Option<Vec<f64>>,
    /// d* of the reconfigured controller (body frame).
    pub d_star: Option<[f64; 3]>,
    /// δ b̂ (4.7) in the original numbering \[(rad/s)²\].
    pub hover_input: Option<Vec<f64>>,
}

/// What became of the reconfiguration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReconfigurationStatus {
    /// No `reconfigure_delay`: the controller kept its allocation.
    NotRequested,
    /// The controller was swapped at `time`.
    Applied,
    /// Requested, but the reduced platform is out of class (not statically hoverable): old allocation kept.
    RefusedOutOfClass,
    /// Requested for an instant after the end of the run.
    AfterEnd,
}

/// The reconfiguration as the summary records it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Reconfiguration {
    pub status: ReconfigurationStatus,
    /// The requested delay \[s\].
    pub delay: Option<f64>,
    /// The control instant at which the new controller took over \[s\].
    pub time: Option<f64>,
    /// Why it was refused, if it was.
    pub reason: Option<String>,
}

/// A failure prepared for a run: the step indices and the reconfigured controller, built once.
#[derive(Clone, Debug)]
pub struct FailurePlan {
    pub spec: FailureSpec,
    /// 0-based index of the failed rotor.
    pub index: usize,
    /// The first control instant at which the rotor is off.
    pub fail_step: usize,
    /// The control instant at which `reconfigured` takes over (None: never).
    pub reconfigure_step: Option<usize>,
    /// The controller for the remaining rotors, in the original numbering.
    pub reconfigured: Option<HoverController<f64>>,
    pub reduced: ReducedPlatform,
    pub reconfiguration: Reconfiguration,
    period: f64,
}

/// The first control instant k with k·period ≥ t (to within rounding of t/period).
fn first_step_at(t: f64, period: f64) -> usize {
    (t / period - 1e-9).ceil().max(0.0) as usize
}

impl FailurePlan {
    /// Validates `spec` and prepares it for `platform` flown with `gains` and `law` at `period` for
    /// `steps` control periods of `duration` seconds.
    pub fn new(
        platform: &Platform,
        gains: &Gains,
        law: AttitudeLaw,
        spec: FailureSpec,
        period: f64,
        steps: usize,
        duration: f64,
    ) -> Result<Self, ModelError> {
        spec.validate(platform.n(), duration)?;
        let index = spec.rotor - 1;
        let analysis = Analysis::with_failures(platform, &[spec.rotor], &HoverOptions::default())?;
        let reduced_alloc = &analysis.allocation;
        let hover = analysis
            .hover
            .statically_hoverable
            .then(|| HoverDirection::preferential(&analysis.platform, reduced_alloc))
            .flatten();
        let embedded = hover
            .as_ref()
            .map(|h| embed(platform, reduced_alloc, h, index, gains, law));
        let mass_g = platform.mass * platform.gravity;
        let reduced = ReducedPlatform {
            rotors: analysis.platform.n(),
            rank_f2: crate::allocation::rank(&reduced_alloc.f2),
            kernel_dim: reduced_alloc.kernel_dim(),
            statically_hoverable: analysis.hover.statically_hoverable,
            margin: analysis.hover.solution.as_ref().map(|s| s.margin),
            margin_fraction: analysis.options.margin_fraction,
            b_hat: hover
                .as_ref()
                .map(|h| insert_zero(h.b_hat.as_slice(), index)),
            d_star: hover.as_ref().map(|h| h.d_star.into()),
            hover_input: hover.as_ref().map(|h| {
                let delta = mass_g / h.f1_b_norm;
                insert_zero(
                    &h.b_hat.iter().map(|b| b * delta).collect::<Vec<_>>(),
                    index,
                )
            }),
        };
        let fail_step = first_step_at(spec.time, period);
        let (reconfiguration, reconfigure_step, reconfigured) = match spec.reconfigure_delay {
            None => (
                Reconfiguration {
                    status: ReconfigurationStatus::NotRequested,
                    delay: None,
                    time: None,
                    reason: None,
                },
                None,
                None,
            ),
            Some(delay) => {
                let step = first_step_at(spec.time + delay, period).max(fail_step);
                let mut r = Reconfiguration {
                    status: ReconfigurationStatus::Applied,
                    delay: Some(delay),
                    time: Some(step as f64 * period),
                    reason: None,
                };
                match embedded {
                    None => {
                        r.status = ReconfigurationStatus::RefusedOutOfClass;
                        r.time = None;
                        r.reason = Some(out_of_class_reason(&reduced));
                        (r, None, None)
                    }
                    Some(_) if step > steps => {
                        r.status = ReconfigurationStatus::AfterEnd;
                        r.time = None;
                        (r, None, None)
                    }
                    Some(c) => (r, Some(step), Some(c)),
                }
            }
        };
        Ok(FailurePlan {
            spec,
            index,
            fail_step,
            reconfigure_step,
            reconfigured,
            reduced,
            reconfiguration,
            period,
        })
    }

    /// The failure instant actually simulated (the first control instant ≥ T).
    pub fn fail_time(&self) -> f64 {
        self.fail_step as f64 * self.period
    }

    /// At control instant `k`: zero the failed rotor's applied input and clear its saturation bits (a
    /// stopped rotor is failed, not saturated). Allocation-free.
    #[inline]
    pub fn apply(&self, k: usize, u: &mut RotorVector<f64>, low: &mut u16, high: &mut u16) {
        if k >= self.fail_step {
            u[self.index] = 0.0;
            *low &= !(1 << self.index);
            *high &= !(1 << self.index);
        }
    }
}

fn out_of_class_reason(r: &ReducedPlatform) -> String {
    if r.rank_f2 < 3 {
        format!("rank F2 = {} < 3 without the failed rotor", r.rank_f2)
    } else {
        match r.margin {
            None => "no hover direction b̂ ∈ ker F2 with F1 b̂ ≠ 0 (Prop 4.2.2.1) without the failed rotor"
                .into(),
            Some(m) => format!(
                "not statically hoverable without the failed rotor: best hover margin {m:.4} < {} (δ b̂ ∉ ℋ, (4.8))",
                r.margin_fraction
            ),
        }
    }
}

fn insert_zero(v: &[f64], index: usize) -> Vec<f64> {
    let mut out = v.to_vec();
    out.insert(index, 0.0);
    out
}

/// The reduced controller in the original numbering: F1, F2 with a zero column and F2†, b̂ with a zero
/// row at `index`. (F2 with a zero column has exactly this pseudo-inverse.)
fn embed(
    platform: &Platform,
    reduced: &Allocation,
    hover: &HoverDirection,
    index: usize,
    gains: &Gains,
    law: AttitudeLaw,
) -> HoverController<f64> {
    let n = platform.n();
    let k = reduced.n();
    debug_assert!(n <= MAX_ROTORS && k + 1 == n);
    let full = |i: usize| if i < index { i } else { i + 1 };
    let mut f1 = nalgebra::DMatrix::zeros(3, n);
    let mut f2 = nalgebra::DMatrix::zeros(3, n);
    let mut f2_pinv = nalgebra::DMatrix::zeros(n, 3);
    let mut b_hat = nalgebra::DVector::zeros(n);
    for j in 0..k {
        f1.set_column(full(j), &reduced.f1.column(j));
        f2.set_column(full(j), &reduced.f2.column(j));
        f2_pinv.set_row(full(j), &reduced.f2_pinv.row(j));
        b_hat[full(j)] = hover.b_hat[j];
    }
    let alloc = Allocation { f1, f2, f2_pinv };
    let hover = HoverDirection {
        b_hat,
        d_star: hover.d_star,
        f1_b_norm: hover.f1_b_norm,
    };
    let mut c = HoverController::new(platform, &alloc, &hover, gains);
    c.law = law;
    c
}

impl Simulator {
    /// The same run with `spec`'s rotor failing in flight (and the controller reconfigured if asked).
    pub fn with_failure(mut self, spec: FailureSpec) -> Result<Self, ModelError> {
        let sc = &self.scenario;
        self.failure = Some(FailurePlan::new(
            &self.platform,
            &sc.gains,
            sc.controller,
            spec,
            sc.control_period,
            sc.steps(),
            sc.duration,
        )?);
        Ok(self)
    }
}

/// A rotor clamped at a limit after the failure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SaturatedRotor {
    /// 1-based.
    pub rotor: usize,
    /// Fraction of the instants from the failure on at the lower limit.
    pub at_lower_limit_fraction: f64,
    /// … at the upper limit.
    pub at_upper_limit_fraction: f64,
}

/// The recovery criterion and its outcome.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Recovery {
    /// ‖e_p‖ tolerance \[m\].
    pub position_tolerance: f64,
    /// Ψ tolerance.
    pub psi_tolerance: f64,
    /// The final window over which both must hold \[s\].
    pub window: f64,
    /// See the module docs.
    pub recovered: bool,
    /// From the failure instant to the start of the final stretch inside both tolerances \[s\]; None
    /// unless recovered.
    pub recovery_time: Option<f64>,
}

/// The failure part of the summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FailureSummary {
    /// The failed rotor, 1-based.
    pub rotor: usize,
    /// The requested failure time \[s\].
    pub requested_time: f64,
    /// The control instant from which the rotor was off \[s\].
    pub time: f64,
    pub reconfiguration: Reconfiguration,
    /// The static analysis of the remaining rotors.
    pub reduced_platform: ReducedPlatform,
    /// max ‖e_p‖ from the failure on \[m\].
    pub peak_position_error: Peak,
    /// max Ψ from the failure on.
    pub peak_psi: Peak,
    /// max ‖e_R‖ from the failure on.
    pub peak_attitude_error: Peak,
    /// max ‖ω‖ from the failure on \[rad/s\].
    pub peak_angular_speed: Peak,
    pub recovery: Recovery,
    /// Rotors (other than the failed one) clamped at a limit at some instant from the failure on.
    pub rotors_saturated: Vec<SaturatedRotor>,
}

/// Streaming accumulation of a [`FailureSummary`] (fixed-size state, no heap per step).
#[derive(Clone, Debug)]
pub(super) struct FailureTracker {
    plan_summary: (FailureSpec, Reconfiguration, ReducedPlatform),
    fail_t: f64,
    period: f64,
    window_start: f64,
    n: usize,
    samples: usize,
    peak_ep: Peak,
    peak_psi: Peak,
    peak_er: Peak,
    peak_omega: Peak,
    last_bad: Option<f64>,
    low: [usize; MAX_ROTORS],
    high: [usize; MAX_ROTORS],
}

impl FailureTracker {
    pub(super) fn new(plan: &FailurePlan, n: usize, steps: usize) -> Self {
        FailureTracker {
            plan_summary: (
                plan.spec,
                plan.reconfiguration.clone(),
                plan.reduced.clone(),
            ),
            fail_t: plan.fail_time(),
            period: plan.period,
            window_start: steps as f64 * plan.period - RECOVERY_WINDOW,
            n,
            samples: 0,
            peak_ep: Peak::max(),
            peak_psi: Peak::max(),
            peak_er: Peak::max(),
            peak_omega: Peak::max(),
            last_bad: None,
            low: [0; MAX_ROTORS],
            high: [0; MAX_ROTORS],
        }
    }

    #[inline]
    pub(super) fn push(&mut self, r: &super::LogRow) {
        if r.t < self.fail_t - 0.5 * self.period {
            return;
        }
        let t = r.t;
        let ep = nalgebra::Vector3::from(r.e_p).norm();
        self.samples += 1;
        self.peak_ep.raise(ep, t);
        self.peak_psi.raise(r.psi, t);
        self.peak_er.raise(nalgebra::Vector3::from(r.e_r).norm(), t);
        self.peak_omega
            .raise(nalgebra::Vector3::from(r.omega).norm(), t);
        if !(ep < RECOVERY_POSITION && r.psi < RECOVERY_PSI) {
            self.last_bad = Some(t);
        }
        for i in 0..self.n {
            self.low[i] += usize::from((r.saturated_low >> i) & 1 == 1);
            self.high[i] += usize::from((r.saturated_high >> i) & 1 == 1);
        }
    }

    pub(super) fn finish(&self, diverged: bool) -> FailureSummary {
        let (spec, reconfiguration, reduced) = self.plan_summary.clone();
        let window_after_failure = self.window_start >= self.fail_t - 0.5 * self.period;
        let quiet_window = self
            .last_bad
            .is_none_or(|t| t < self.window_start - 0.5 * self.period);
        let recovered = !diverged && window_after_failure && quiet_window && self.samples > 0;
        let recovery_time =
            recovered.then(|| self.last_bad.map_or(0.0, |t| t + self.period - self.fail_t));
        let samples = self.samples.max(1) as f64;
        let rotors_saturated = (0..self.n)
            .filter(|&i| self.low[i] + self.high[i] > 0)
            .map(|i| SaturatedRotor {
                rotor: i + 1,
                at_lower_limit_fraction: self.low[i] as f64 / samples,
                at_upper_limit_fraction: self.high[i] as f64 / samples,
            })
            .collect();
        FailureSummary {
            rotor: spec.rotor,
            requested_time: spec.time,
            time: self.fail_t,
            reconfiguration,
            reduced_platform: reduced,
            peak_position_error: self.peak_ep,
            peak_psi: self.peak_psi,
            peak_attitude_error: self.peak_er,
            peak_angular_speed: self.peak_omega,
            recovery: Recovery {
                position_tolerance: RECOVERY_POSITION,
                psi_tolerance: RECOVERY_PSI,
                window: RECOVERY_WINDOW,
                recovered,
                recovery_time,
            },
            rotors_saturated,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn y_hexarotor() -> Platform {
        let text = include_str!("../../../examples/platforms/y_hexarotor.toml");
        Platform::from_toml(text).unwrap()
    }

    #[test]
    fn bad_specs_name_the_field() {
        let ok = FailureSpec {
            rotor: 3,
            time: 2.0,
            reconfigure_delay: Some(0.05),
        };
        ok.validate(6, 10.0).unwrap();
        let cases = [
            (FailureSpec { rotor: 0, ..ok }, "failure.rotor"),
            (FailureSpec { rotor: 7, ..ok }, "failure.rotor"),
            (FailureSpec { time: -1.0, ..ok }, "failure.time"),
            (
                FailureSpec {
                    time: f64::NAN,
                    ..ok
                },
                "failure.time",
            ),
            (FailureSpec { time: 11.0, ..ok }, "failure.time"),
            (
                FailureSpec {
                    reconfigure_delay: Some(f64::INFINITY),
                    ..ok
                },
                "failure.reconfigure_delay",
            ),
        ];
        for (spec, field) in cases {
            assert_eq!(spec.validate(6, 10.0).unwrap_err().field(), field);
        }
    }

    #[test]
    fn the_embedded_controller_has_a_zero_column_and_row_for_the_failed_rotor() {
        let plan = rotor_3_at_2_s();
        assert_eq!(plan.fail_step, 1000);
        assert_eq!(plan.reconfigure_step, Some(1025));
        assert_eq!(plan.reconfiguration.status, ReconfigurationStatus::Applied);
        let c = plan.reconfigured.unwrap();
        assert_eq!(c.b_hat[2], 0.0);
        for col in 0..3 {
            assert_eq!(c.f2_pinv[(2, col)], 0.0);
            assert_eq!(c.plant.f2[(col, 2)], 0.0);
        }
        // F2 F2† = I on the remaining rotors, and b̂ ∈ ker F2.
        let f2_f2p = c.plant.f2 * c.f2_pinv;
        assert!((f2_f2p - nalgebra::Matrix3::identity()).norm() < 1e-9);
        assert!((c.plant.f2 * c.b_hat).norm() < 1e-12);
        // The hover input is inside ℋ, the margin the analysis reported.
        assert!(plan.reduced.statically_hoverable && plan.reduced.margin.unwrap() >= 0.1);
    }

    #[test]
    fn a_quadrotor_failure_is_refused_as_out_of_class() {
        let p = Platform::thesis_quadrotor();
        let spec = FailureSpec {
            rotor: 1,
            time: 1.0,
            reconfigure_delay: Some(0.0),
        };
        let plan = FailurePlan::new(
            &p,
            &Gains::THESIS,
            AttitudeLaw::Thesis,
            spec,
            0.002,
            1000,
            2.0,
        )
        .unwrap();
        assert_eq!(
            plan.reconfiguration.status,
            ReconfigurationStatus::RefusedOutOfClass
        );
        assert!(plan.reconfigured.is_none() && plan.reconfigure_step.is_none());
        assert!(!plan.reduced.statically_hoverable);
        // Three tilted rotors keep rank F2 = 3: the reason is the missing hover direction, not rank.
        assert_eq!(plan.reduced.rank_f2, 3);
        let reason = plan.reconfiguration.reason.as_deref().unwrap();
        assert!(
            !reason.starts_with("rank F2") && reason.contains("Prop 4.2.2.1"),
            "{reason}"
        );
    }

    /// A failure inside the final recovery window (at 9 s or 8.01 s of a 10 s run, window 8–10 s)
    /// cannot be called a recovery, however quiet the rest of the run: the window must lie after the
    /// failure (to half a control period). A failure at 7.99 s, just before the window, can.
    #[test]
    fn a_failure_inside_the_final_window_is_no_recovery() {
        let quiet_run_recovers = |time: f64| {
            let plan = rotor_3_at(time);
            let mut tracker = FailureTracker::new(&plan, 6, 5000);
            for k in 0..=5000 {
                tracker.push(&row(k as f64 * 0.002, 0.0, 0, 0));
            }
            assert!(tracker.samples > 0);
            tracker.finish(false).recovery.recovered
        };
        assert!(!quiet_run_recovers(9.0) && !quiet_run_recovers(8.01));
        assert!(quiet_run_recovers(7.99));
    }

    /// The out-of-class reason names rank F2 first when the remaining rotors lose it.
    #[test]
    fn the_out_of_class_reason_names_a_lost_rank_first() {
        let reduced = |rank_f2: usize| ReducedPlatform {
            rotors: 3,
            rank_f2,
            kernel_dim: 3 - rank_f2,
            statically_hoverable: false,
            margin: None,
            margin_fraction: 0.1,
            b_hat: None,
            d_star: None,
            hover_input: None,
        };
        assert_eq!(
            out_of_class_reason(&reduced(2)),
            "rank F2 = 2 < 3 without the failed rotor"
        );
        assert!(out_of_class_reason(&reduced(3)).contains("Prop 4.2.2.1"));
    }

    /// The recovery window is closed at its start: one instant outside the tolerances at the window's
    /// first sample (t = 8 s of a 10 s run, window 2 s) is no recovery; the same instant one control
    /// period earlier is one.
    #[test]
    fn the_recovery_window_includes_its_first_instant() {
        let plan = rotor_3_at_2_s();
        let recovered_with_bad_at = |bad: usize| {
            let mut tracker = FailureTracker::new(&plan, 6, 5000);
            for k in 0..=5000 {
                let ep = if k == bad { 1.0 } else { 0.0 };
                tracker.push(&row(k as f64 * 0.002, ep, 0, 0));
            }
            tracker.finish(false).recovery.recovered
        };
        assert!(!recovered_with_bad_at(4000));
        assert!(recovered_with_bad_at(3999));
    }

    /// Rotor 3 of the Y hexarotor fails at T = 2 s (control period 2 ms, 10 s).
    fn rotor_3_at_2_s() -> FailurePlan {
        rotor_3_at(2.0)
    }

    /// Rotor 3 of the Y hexarotor fails at `time`, reconfigured 50 ms later (2 ms, 10 s).
    fn rotor_3_at(time: f64) -> FailurePlan {
        let spec = FailureSpec {
            rotor: 3,
            time,
            reconfigure_delay: Some(0.05),
        };
        FailurePlan::new(
            &y_hexarotor(),
            &Gains::THESIS,
            AttitudeLaw::Thesis,
            spec,
            0.002,
            5000,
            10.0,
        )
        .unwrap()
    }

    /// The reduced platform's b̂ and hover input δ b̂ are given in the original numbering (a 0 for the
    /// failed rotor), and δ b̂ hovers the full platform: F2 u = 0, ‖F1 u‖ = mg along d*.
    #[test]
    fn the_reduced_hover_is_reported_in_the_original_numbering() {
        let p = y_hexarotor();
        let plan = rotor_3_at_2_s();
        let b = plan.reduced.b_hat.as_ref().unwrap();
        assert_eq!((b.len(), b[2]), (6, 0.0));
        let u = nalgebra::DVector::from_vec(plan.reduced.hover_input.clone().unwrap());
        assert_eq!((u.len(), u[2]), (6, 0.0));
        let alloc = Allocation::new(&p);
        let mg = p.mass * p.gravity;
        let f = &alloc.f1 * &u;
        let d = plan.reduced.d_star.unwrap();
        assert!((&alloc.f2 * &u).norm() < 1e-9 * mg);
        for k in 0..3 {
            assert!((f[k] - mg * d[k]).abs() < 1e-9 * mg, "{f} vs mg {d:?}");
        }
    }

    /// From the failure step on, the failed rotor's input is 0 and its saturation bits are cleared
    /// (a stopped rotor is failed, not saturated); before, nothing changes.
    #[test]
    fn the_failed_rotor_is_stopped_from_the_failure_step_on() {
        let plan = rotor_3_at_2_s();
        let all = 0b11_1111u16;
        let (mut u, mut low, mut high) = (RotorVector::from_element(5.0), all, all);
        plan.apply(plan.fail_step - 1, &mut u, &mut low, &mut high);
        assert_eq!((u, low, high), (RotorVector::from_element(5.0), all, all));
        plan.apply(plan.fail_step, &mut u, &mut low, &mut high);
        let mut expected = RotorVector::from_element(5.0);
        expected[2] = 0.0;
        assert_eq!((u, low, high), (expected, 0b11_1011, 0b11_1011));
    }

    fn row(t: f64, ep: f64, low: u16, high: u16) -> super::super::LogRow {
        super::super::LogRow {
            e_p: [ep, 0.0, 0.0],
            saturated_low: low,
            saturated_high: high,
            ..super::super::LogRow::at_rest(t)
        }
    }

    /// The tracker counts the control instants from the failure instant on (the row at T itself
    /// included), gives each rotor's time at a limit as a fraction of them (only rotors that were at a
    /// limit are listed), and times the recovery from the last instant outside the tolerances.
    #[test]
    fn the_tracker_counts_from_the_failure_instant_and_reports_limit_fractions() {
        let plan = rotor_3_at_2_s();
        let mut tracker = FailureTracker::new(&plan, 6, 5000);
        for k in 0..=5000 {
            let low = if k % 4 == 0 { 1 << 2 } else { 0 };
            let high = if k % 2 == 0 { 1 | 1 << 5 } else { 0 };
            let ep = if k == 1500 { 1.0 } else { 0.0 };
            tracker.push(&row(k as f64 * 0.002, ep, low, high));
        }
        // k = 1000..=5000: 4001 instants; rotors 1 and 6 at their upper limits on the even ones (2001),
        // rotor 3 at its lower limit on the multiples of 4 (1001).
        assert_eq!(tracker.samples, 4001);
        let s = tracker.finish(false);
        let saturated: Vec<(usize, f64, f64)> = s
            .rotors_saturated
            .iter()
            .map(|r| {
                (
                    r.rotor,
                    r.at_lower_limit_fraction,
                    r.at_upper_limit_fraction,
                )
            })
            .collect();
        assert_eq!(
            saturated,
            vec![
                (1, 0.0, 2001.0 / 4001.0),
                (3, 1001.0 / 4001.0, 0.0),
                (6, 0.0, 2001.0 / 4001.0)
            ]
        );
        assert!(s.recovery.recovered);
        let recovery = s.recovery.recovery_time.unwrap();
        assert!((recovery - (3.0 + 0.002 - 2.0)).abs() < 1e-9, "{recovery}");
        assert!(!tracker.finish(true).recovery.recovered);
    }
}
