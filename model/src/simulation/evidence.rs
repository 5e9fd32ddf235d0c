//! Sec. 7.3's printed claims lined up with the simulation's numbers, as data for the audit (the
//! claim registry computes the verdicts).

use serde::Serialize;

use super::{Peak, RotorSummary, Scenario, Simulator, Summary};
use crate::error::ModelError;

/// A number the thesis prints and the one the simulation gives.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PrintedVsComputed {
    pub printed: f64,
    pub computed: f64,
    /// When the computed value occurs \[s\] (NaN for initial values).
    pub t: f64,
}

/// "Ψ remains below 1 throughout" (Secs. 7.3.1–7.3.3), per manoeuvre.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MaxPsiEvidence {
    pub scenario: String,
    pub max_psi: Peak,
    pub bound: f64,
}

/// "rotors 2 and 3 … are initially switched off" (Sec. 7.3.3, Fig. 7.22): per rotor, whether it was
/// clamped at its lower (zero-thrust) limit from t = 0 and until when.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RotorsOffEvidence {
    /// The rotors the thesis names (1-based): [2, 3].
    pub claimed_off: Vec<usize>,
    /// The rotors clamped at their lower limit at t = 0 (1-based).
    pub initially_off: Vec<usize>,
    /// Per rotor: how long it stayed at the lower limit from t = 0 \[s\] (0 if it was not).
    pub off_until: Vec<f64>,
}

/// "actuator saturation is not invoked; the control inputs remain well within the saturation
/// limits" (Sec. 7.3.1, Fig. 7.9): the commanded thrust range against the limits.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InputsWithinLimitsEvidence {
    pub scenario: String,
    /// Smallest and largest commanded thrust over all rotors and instants \[N\].
    pub commanded_thrust_min: f64,
    pub commanded_thrust_max: f64,
    /// The thrust limits \[N\].
    pub thrust_limits: [f64; 2],
    /// Fraction of instants with a rotor clamped.
    pub saturated_fraction: f64,
}

/// The data behind the printed claims of Sec. 7.3 (no verdicts: the registry judges).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Section73Evidence {
    /// "an initial attitude error function value of approximately 0.985" (7.3.3).
    pub initial_psi_7_3_3: PrintedVsComputed,
    /// max Ψ < 1 in each manoeuvre.
    pub max_psi: Vec<MaxPsiEvidence>,
    /// Rotors 2 and 3 initially switched off in 7.3.3.
    pub rotors_off_7_3_3: RotorsOffEvidence,
    /// Inputs within limits in 7.3.1.
    pub inputs_within_limits_7_3_1: InputsWithinLimitsEvidence,
    /// Fig. 7.16: the projection f̂_r · R_r e1 peaks "close to 0.6" …
    pub heading_projection_peak_7_3_2: PrintedVsComputed,
    /// … and becomes negative, "approximately −0.2".
    pub heading_projection_min_7_3_2: PrintedVsComputed,
    /// "the inputs remain at the saturation limits for a significant portion of the manoeuvre" (7.3.2).
    pub saturated_fraction_7_3_2: f64,
    /// The three summaries the evidence comes from.
    pub summaries: Vec<Summary>,
}

impl Section73Evidence {
    /// Runs the three built-in manoeuvres (thesis law, saturation on, no noise) and collects the data.
    pub fn compute() -> Result<Self, ModelError> {
        let run = |name: &str| -> Result<Summary, ModelError> {
            let sc = Scenario::builtin(name).expect("built in");
            let sim = Simulator::new(&sc)?;
            Ok(sim.run_from(&sim.initial, |_| {}))
        };
        Ok(Section73Evidence::from_summaries(
            run("7.3.1")?,
            run("7.3.2")?,
            run("7.3.3")?,
        ))
    }

    /// The evidence from the summaries of 7.3.1, 7.3.2 and 7.3.3 (in that order).
    pub fn from_summaries(s1: Summary, s2: Summary, s3: Summary) -> Self {
        let off: Vec<&RotorSummary> = s3
            .rotors
            .iter()
            .filter(|r| r.initially_at_lower_limit_until.is_some())
            .collect();
        let limits = s1
            .rotors
            .iter()
            .fold([f64::INFINITY, f64::NEG_INFINITY], |a, r| {
                [a[0].min(r.thrust_limits[0]), a[1].max(r.thrust_limits[1])]
            });
        Section73Evidence {
            initial_psi_7_3_3: PrintedVsComputed {
                printed: 0.985,
                computed: s3.psi_initial,
                t: f64::NAN,
            },
            max_psi: [&s1, &s2, &s3]
                .iter()
                .map(|s| MaxPsiEvidence {
                    scenario: s.scenario.clone(),
                    max_psi: s.max_psi,
                    bound: 1.0,
                })
                .collect(),
            rotors_off_7_3_3: RotorsOffEvidence {
                claimed_off: vec![2, 3],
                initially_off: off.iter().map(|r| r.rotor).collect(),
                off_until: s3
                    .rotors
                    .iter()
                    .map(|r| r.initially_at_lower_limit_until.unwrap_or(0.0))
                    .collect(),
            },
            inputs_within_limits_7_3_1: InputsWithinLimitsEvidence {
                scenario: s1.scenario.clone(),
                commanded_thrust_min: s1
                    .rotors
                    .iter()
                    .map(|r| r.commanded_thrust_min)
                    .fold(f64::INFINITY, f64::min),
                commanded_thrust_max: s1
                    .rotors
                    .iter()
                    .map(|r| r.commanded_thrust_max)
                    .fold(f64::NEG_INFINITY, f64::max),
                thrust_limits: limits,
                saturated_fraction: s1.saturated_fraction,
            },
            heading_projection_peak_7_3_2: PrintedVsComputed {
                printed: 0.6,
                computed: s2.heading_projection_max.value,
                t: s2.heading_projection_max.t,
            },
            heading_projection_min_7_3_2: PrintedVsComputed {
                printed: -0.2,
                computed: s2.heading_projection_min.value,
                t: s2.heading_projection_min.t,
            },
            saturated_fraction_7_3_2: s2.saturated_fraction,
            summaries: vec![s1, s2, s3],
        }
    }
}
