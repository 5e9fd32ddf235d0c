//! What a campaign reports per claim, serialisable (and snapshotted without its timing).

use serde::{Deserialize, Serialize};

use crate::claims::{Relation, Value};
use crate::point::{Assumptions, Point};
use crate::sampler::ErrorState;
use crate::setup::{Setup, SetupSummary};

/// The computed verdict of one claim.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "verdict", rename_all = "snake_case")]
pub enum Verdict {
    /// No violation among the random samples and the adversarial search.
    HoldsOnSamples {
        samples: usize,
        adversarial_evaluations: usize,
        sampler: String,
        /// How many of the samples met all of the claim's extra premises.
        samples_meeting_premises: usize,
    },
    /// A violation, shrunk and reproduced: see the report's counterexample.
    Violated {
        /// True when the counterexample meets every premise the proof step states (the step is
        /// wrong as written); false when it sits where a premise that 𝒟 does not imply fails.
        under_premises: bool,
        broken_premises: Vec<String>,
        first_failing_step: Option<String>,
    },
}

/// The sample and search budget, and the seed: everything that determines the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BudgetSummary {
    pub samples: usize,
    pub local_starts: usize,
    pub local_iters: u64,
    pub seed: u64,
    pub seconds: Option<f64>,
}

/// How many samples met each extra assumption.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct AssumptionCounts {
    /// |r̂1ᵀ f̂_r| ≤ δ (D.8).
    pub heading: usize,
    /// ‖f_r‖ ≥ mg (App. D).
    pub force_min: usize,
    /// Every premise of this claim.
    pub all_premises: usize,
}

/// How the samples were drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ModeCounts {
    pub uniform: usize,
    pub boundary: usize,
    pub premise_conditioned: usize,
}

/// A named intermediate bound at the counterexample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepReport {
    pub name: String,
    pub lhs: f64,
    pub rhs: f64,
    pub relation: Relation,
    pub holds: bool,
}

/// A named term.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Term {
    pub name: String,
    pub value: f64,
}

/// The world-frame state (p, v, R, ω) of a counterexample, R by rows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PrintedState {
    pub p: [f64; 3],
    pub v: [f64; 3],
    pub r: [[f64; 3]; 3],
    pub omega: [f64; 3],
    pub psi: f64,
}

/// A shrunk, reproduced counterexample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Counterexample {
    /// The printed values: re-evaluating exactly these reproduces the violation.
    pub error_state: ErrorState,
    pub state: PrintedState,
    pub lhs: f64,
    pub rhs: f64,
    pub relation: Relation,
    pub ratio: f64,
    pub steps: Vec<StepReport>,
    pub first_failing_step: Option<String>,
    pub terms: Vec<Term>,
    pub assumptions: Assumptions,
    pub broken_premises: Vec<String>,
    /// Boundaries of 𝒟 (or premises) it sits near.
    pub sits_on: Vec<String>,
    /// "random" or "adversarial".
    pub found_by: String,
    /// The violation ratio before shrinking.
    pub ratio_before_shrinking: f64,
    /// Parsed back from JSON and re-evaluated: still violated, same both sides.
    pub reproduces: bool,
}

impl Counterexample {
    pub(crate) fn build(
        setup: &Setup,
        p: &Point,
        v: &Value,
        broken: Vec<String>,
        found_by: &str,
        before: f64,
    ) -> Self {
        let s = &p.flow.state;
        let rows = |i: usize| [s.r[(i, 0)], s.r[(i, 1)], s.r[(i, 2)]];
        let prm = setup.analysis.params;
        let n = |a: &[f64; 3]| nalgebra::Vector3::from(*a).norm();
        let mut sits_on = Vec::new();
        let x = &p.x;
        let near = |a: f64, b: f64| a >= 0.99 * b;
        if near(n(&x.e_p), prm.ep_max) {
            sits_on.push("|e_p| near ep_max".to_string());
        }
        if near(n(&x.v), setup.v_max) {
            sits_on.push("|v| near the sampler's v_max".to_string());
        }
        if near(p.flow.terms.psi, prm.psi) && p.flow.terms.psi <= prm.psi + 1e-12 {
            sits_on.push("Psi near psi (6.50)".to_string());
        }
        if p.flow.terms.psi > 1.0 {
            sits_on.push("Psi > 1 (outside L1 of (6.12))".to_string());
        }
        if near(n(&x.omega), prm.omega_max) {
            sits_on.push("|w| near w_max".to_string());
        }
        let small = |a: f64, b: f64| a <= 1e-2 * b;
        if small(n(&x.e_p), prm.ep_max)
            && small(n(&x.v), setup.v_max)
            && small(x.angle(), 1.0)
            && small(n(&x.omega), prm.omega_max)
        {
            sits_on.push("near the origin".to_string());
        }
        if (p.heading_cos.abs() - prm.delta).abs() <= 0.01 * prm.delta {
            sits_on.push("|r1' f_r_hat| near delta (D.8)".to_string());
        }
        if (p.f_norm - setup.weight()).abs() <= 0.01 * setup.weight() {
            sits_on.push("|f_r| near mg".to_string());
        }
        Counterexample {
            error_state: p.x,
            state: PrintedState {
                p: s.p.into(),
                v: s.v.into(),
                r: [rows(0), rows(1), rows(2)],
                omega: s.omega.into(),
                psi: p.flow.terms.psi,
            },
            lhs: v.lhs,
            rhs: v.rhs,
            relation: v.relation,
            ratio: v.ratio(),
            steps: v
                .steps
                .iter()
                .map(|st| StepReport {
                    name: st.name.into(),
                    lhs: st.lhs,
                    rhs: st.rhs,
                    relation: st.relation,
                    holds: !st.violated(),
                })
                .collect(),
            first_failing_step: v.first_failing_step().map(|st| st.name.to_string()),
            terms: v
                .terms
                .iter()
                .map(|(name, value)| Term {
                    name: (*name).into(),
                    value: *value,
                })
                .collect(),
            assumptions: p.assumptions(setup),
            broken_premises: broken,
            sits_on,
            found_by: found_by.into(),
            ratio_before_shrinking: before,
            reproduces: false,
        }
    }
}

/// Everything a campaign found about one claim.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClaimReport {
    pub claim: String,
    pub statement: String,
    /// True for the negative control (the deliberately weakened copy).
    pub weakened: bool,
    pub weakening: Option<String>,
    pub sampler: String,
    pub premises: Vec<String>,
    pub setup: SetupSummary,
    pub budget: BudgetSummary,
    pub samples_tried: usize,
    pub modes: ModeCounts,
    pub assumptions_met: AssumptionCounts,
    /// Random samples that violate the claim.
    pub violations: usize,
    /// Random samples that violate it while meeting every premise.
    pub violations_under_premises: usize,
    /// Objective evaluations spent by the adversarial search.
    pub adversarial_evaluations: usize,
    /// Largest violation ratio seen (random and adversarial); ≤ 0 means the claim held everywhere.
    pub worst_ratio: f64,
    /// Largest ratio among points meeting every premise.
    pub worst_ratio_under_premises: Option<f64>,
    pub counterexample: Option<Counterexample>,
    pub verdict: Verdict,
    /// Wall-clock seconds; `None` in snapshotted reports (not reproducible).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elapsed_seconds: Option<f64>,
}

impl ClaimReport {
    /// The same report without wall-clock timing (what snapshots store).
    pub fn without_timing(mut self) -> Self {
        self.elapsed_seconds = None;
        self
    }

    /// One line for humans.
    pub fn summary_line(&self) -> String {
        match &self.verdict {
            Verdict::HoldsOnSamples {
                samples,
                adversarial_evaluations,
                ..
            } => format!(
                "{:<40} holds on {samples} samples (+{adversarial_evaluations} adversarial); worst ratio {:.3e}",
                self.claim, self.worst_ratio
            ),
            Verdict::Violated {
                under_premises,
                broken_premises,
                first_failing_step,
            } => format!(
                "{:<40} VIOLATED ({}); {} of {} samples; worst ratio {:.3e}{}",
                self.claim,
                if *under_premises {
                    "premises met".to_string()
                } else {
                    format!("breaks {}", broken_premises.join(" & "))
                },
                self.violations,
                self.samples_tried,
                self.worst_ratio,
                first_failing_step
                    .as_ref()
                    .map(|s| format!("; first failing step {s}"))
                    .unwrap_or_default()
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::claim;
    use crate::engine::{Budget, run_claim};

    fn state(e_p: f64, v: f64, angle: f64, omega: f64) -> ErrorState {
        ErrorState {
            e_p: [0.0, e_p, 0.0],
            v: [0.0, 0.0, v],
            attitude: [angle, 0.0, 0.0],
            omega: [0.0, omega, 0.0],
        }
    }

    /// A counterexample names the boundaries of 𝒟 it sits near — within 1 % of e_p^max, the
    /// sampler's v_max, ψ (6.50) (from below), ω^max, of δ in |r̂1ᵀf̂_r| (D.8), of mg in ‖f_r‖ — or
    /// Ψ > 1 (outside L1), or the origin (every block within 1 % of its scale); each label exactly
    /// when its rule holds, on hand-chosen states where each rule is true and false at least once.
    /// It copies the value's sides, steps and terms.
    #[test]
    fn a_counterexample_names_the_boundaries_it_sits_on_and_copies_the_value() {
        let setup = Setup::thesis().unwrap();
        let prm = setup.analysis.params;
        let (mg, kv) = (setup.weight(), setup.controller.gains.kv);
        let c = claim("(6.28)").unwrap();
        // v_x that tilts f_r = (−k_v v_x, 0, mg) to |r̂1ᵀf̂_r| = t (e_p = 0, R = R_d).
        let tilt = |t: f64| -t / (1.0 - t * t).sqrt() * mg / kv;
        let (ep, vm, th, wm) = (prm.ep_max, setup.v_max, setup.angle_max(), prm.omega_max);
        let mut states = vec![
            state(0.995 * ep, 0.995 * vm, 0.999 * th, 0.995 * wm),
            state(0.9 * ep, 0.9 * vm, 0.9 * th, 0.9 * wm),
            state(1e-3 * ep, 1e-3 * vm, 1e-3, 1e-3 * wm),
            state(0.5 * ep, 1e-3 * vm, 1e-3, 1e-3 * wm),
            state(0.0, 0.0, 2.0, 0.0),
        ];
        for t in [prm.delta, 0.995 * prm.delta, 0.5 * prm.delta, 0.3] {
            let mut x = state(0.0, 0.0, 0.0, 0.0);
            x.v[0] = tilt(t);
            states.push(x);
        }
        let mut seen = std::collections::HashMap::new();
        for x in &states {
            let p = Point::new(&setup, x);
            let v = c.evaluate(&setup, &p, false);
            let cx = Counterexample::build(&setup, &p, &v, vec![], "random", 0.5);
            let n = |a: &[f64; 3]| nalgebra::Vector3::from(*a).norm();
            let psi = p.flow.terms.psi;
            let small = |a: f64, b: f64| a <= 0.01 * b;
            let rules = [
                ("|e_p| near ep_max", n(&x.e_p) >= 0.99 * ep),
                ("|v| near the sampler's v_max", n(&x.v) >= 0.99 * vm),
                (
                    "Psi near psi (6.50)",
                    psi >= 0.99 * prm.psi && psi <= prm.psi,
                ),
                ("Psi > 1 (outside L1 of (6.12))", psi > 1.0),
                ("|w| near w_max", n(&x.omega) >= 0.99 * wm),
                (
                    "near the origin",
                    small(n(&x.e_p), ep)
                        && small(n(&x.v), vm)
                        && small(x.angle(), 1.0)
                        && small(n(&x.omega), wm),
                ),
                (
                    "|r1' f_r_hat| near delta (D.8)",
                    (p.heading_cos.abs() - prm.delta).abs() <= 0.01 * prm.delta,
                ),
                ("|f_r| near mg", (p.f_norm - mg).abs() <= 0.01 * mg),
            ];
            for (label, holds) in rules {
                let listed = cx.sits_on.iter().any(|t| t == label);
                assert_eq!(listed, holds, "{label} at {x:?}: {:?}", cx.sits_on);
                *seen.entry((label, holds)).or_insert(0) += 1;
            }
            assert_eq!((cx.lhs, cx.rhs), (v.lhs, v.rhs));
            assert_eq!(cx.steps.len(), v.steps.len());
            assert_eq!(cx.terms.len(), v.terms.len());
            assert_eq!(cx.ratio_before_shrinking, 0.5);
            assert_eq!(cx.found_by, "random");
        }
        assert_eq!(
            seen.len(),
            16,
            "each rule true and false somewhere: {seen:?}"
        );
    }

    /// The one-line summary names the claim, the verdict and the counts of the report, for a claim
    /// that holds ((6.23)) and for its weakened copy, which a tiny campaign falsifies.
    #[test]
    fn the_summary_line_states_the_verdict_and_the_counts() {
        let setup = Setup::thesis().unwrap();
        let budget = Budget {
            samples: 256,
            local_starts: 1,
            local_iters: 20,
            ..Budget::default()
        };
        let c = claim("(6.23)").unwrap();
        let holds = run_claim(c, &setup, &budget, 1, false).unwrap();
        let line = holds.summary_line();
        assert!(
            line.starts_with(&format!("{:<40} holds on 256 samples (+", "(6.23)")),
            "{line}"
        );
        let worst = format!("worst ratio {:.3e}", holds.worst_ratio);
        assert!(line.ends_with(&worst), "{line}");
        let broken = run_claim(c, &setup, &budget, 1, true).unwrap();
        assert!(matches!(broken.verdict, Verdict::Violated { .. }));
        let line = broken.summary_line();
        let counts = format!("{} of 256 samples", broken.violations);
        assert!(
            line.starts_with(&format!("{:<40} VIOLATED (", "(6.23)")),
            "{line}"
        );
        assert!(line.contains(&counts), "{line}");
    }
}
