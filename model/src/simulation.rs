//! The closed-loop simulations of Ch. 7: scenarios, the sampled-data runner, its log and summary.
//!
//! Sec. 7.2 runs the controller of Ch. 5 at 500 Hz on the plant (2.22), with the input routed through
//! an Ornstein–Uhlenbeck noise block and a per-rotor saturation block (0 ≤ thrust ≤ 15 N). Here:
//!
//! - a [`Scenario`] (TOML, validated once, errors name the field) says what to fly; the three
//!   manoeuvres of Sec. 7.3 are built in ([`Scenario::builtin`]: "7.3.1", "7.3.2", "7.3.3");
//! - [`Simulator::run`] holds u constant over each control period (zero-order hold), integrates
//!   (2.22) with RKMK4 sub-steps, and logs one [`LogRow`] per control instant, t = 0 … duration;
//! - [`Summary`] condenses a run into the numbers Ch. 7 talks about (max Ψ, saturation, Fig. 7.16's
//!   projection, …) and [`Section73Evidence`] lines them up with the printed claims of Sec. 7.3
//!   (data only; the claim registry computes the verdicts).
//!
//! The per-step work allocates nothing; the only heap traffic is the push of the log row (and of
//! ‖e_p‖ for the settling time).

pub mod failure;

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use crate::allocation::Allocation;
use crate::controller::{
    AttitudeLaw, ControlFlags, HoverController, HoverDirection, Reference, desired_angular_velocity,
};
use crate::error::ModelError;
use crate::gains::Gains;
use crate::integrator::rkmk4_step;
use crate::platform::{MAX_ROTORS, Platform};
use crate::so3::{exp_so3, log_so3, orthonormality_defect};
use crate::state::{RotorVector, State};

pub use failure::{FailurePlan, FailureSpec, FailureSummary};

// ---------------------------------------------------------------------------------------------
// Scenario
// ---------------------------------------------------------------------------------------------

/// The Ψ thresholds the summary reports time above: 0.5, 0.9 and the bound 1 of (6.7).
pub const PSI_THRESHOLDS: [f64; 3] = [0.5, 0.9, 1.0];

/// The sampling time of Sec. 7.2 (500 Hz).
pub const THESIS_CONTROL_PERIOD: f64 = 0.002;

/// What to simulate. Every field but `name`, `duration`, `initial` and `reference` has a default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A name for reports and the default output directory.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// "thesis" (Table 7.1) or a path to a platform TOML file (relative paths are resolved against
    /// the scenario file's directory).
    #[serde(default = "thesis_platform")]
    pub platform: String,
    /// k_p, k_v, k_R, k_ω; default (7.6).
    #[serde(default = "thesis_gains")]
    pub gains: Gains,
    /// The initial state.
    #[serde(default)]
    pub initial: InitialState,
    /// The constant reference p_r, R_r e1.
    pub reference: ReferenceSpec,
    /// Simulated time \[s\].
    pub duration: f64,
    /// The control period \[s\]: u is recomputed every period and held in between (default 0.002 s).
    #[serde(default = "thesis_period")]
    pub control_period: f64,
    /// RKMK4 steps per control period (default 1: the integrator runs at the control rate).
    #[serde(default = "one")]
    pub substeps: usize,
    /// Per-rotor saturation to the platform's thrust limits (Sec. 7.2: on).
    #[serde(default = "yes")]
    pub saturation: bool,
    /// Ornstein–Uhlenbeck noise on u (Sec. 7.2), off by default so runs are reproducible by default.
    #[serde(default)]
    pub noise: NoiseSpec,
    /// The attitude law: "thesis" (5.10) or "lee" (5.24).
    #[serde(default)]
    pub controller: AttitudeLaw,
    /// How Lee's feed-forward (ω_d, ω̇_d) is realised (only read when `controller = "lee"`).
    #[serde(default)]
    pub lee_feedforward: LeeFeedforward,
    /// The multipliers c1, c2 of V1 (6.16) and V2 (6.17) for the log.
    #[serde(default)]
    pub lyapunov: LyapunovMultipliers,
    /// The analysis parameters defining the region 𝒟 (6.12) the summary checks.
    #[serde(default)]
    pub region: RegionParams,
    /// The directory relative platform paths are resolved against (set by [`Scenario::from_file`]).
    #[serde(skip)]
    pub base_dir: Option<PathBuf>,
}

/// The initial state (p, v, R, ω) of (2.22). R is given either as a rotation vector in degrees
/// (angle × unit axis, body axes) or as a matrix (row-major), not both; default I₃.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialState {
    /// p(0) \[m\].
    pub position: [f64; 3],
    /// v(0) \[m/s\].
    pub velocity: [f64; 3],
    /// R(0) = exp(S(ξ)) with ξ in degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attitude_deg: Option<[f64; 3]>,
    /// R(0) as rows; must be a rotation to 1e-3 and is projected onto SO(3).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attitude_matrix: Option<[[f64; 3]; 3]>,
    /// ω(0) \[rad/s\], body frame.
    pub angular_velocity: [f64; 3],
}

/// p_r and the heading r̂1 = R_r e1 (only R_r e1 enters the law, via (5.5)).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// p_r \[m\].
    pub position: [f64; 3],
    /// R_r e1 (normalised on validation); default e1.
    #[serde(default = "e1")]
    pub heading: [f64; 3],
}

/// The Ornstein–Uhlenbeck input noise of Sec. 7.2, one independent process per rotor.
///
/// dx = −θ x dt + σ dW, sampled exactly every control period Δt:
/// x_{k+1} = x_k e^{−θΔt} + σ √((1 − e^{−2θΔt})/(2θ)) N(0, 1), x_0 = 0, added to u_r.
///
/// The thesis gives "exponential decay rate 0.1", "noise amplitude 0.2", "frequency factor 2" and
/// "standard deviation at steady state 0.89" without defining amplitude and frequency factor. The
/// reading θ = 0.1 and σ = amplitude × frequency factor = 0.4 gives the stationary standard
/// deviation σ/√(2θ) = 0.894 ≈ 0.89, the only simple reading that does (σ = 0.2 gives 0.447,
/// σ = 0.2·√2 gives 0.632). This is an interpretation (the thesis leaves it unstated).
///
/// The thesis does not say in which unit the noise acts; added to u = w² ≈ 1000 (rad/s)² at hover a
/// standard deviation of 0.89 is 0.09 % of the hover input: its effect on the flight is negligible.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NoiseSpec {
    /// Whether noise is added.
    pub enabled: bool,
    /// Seed of the ChaCha8 generator.
    pub seed: u64,
    /// θ, the decay rate \[1/s\] (thesis: 0.1).
    pub decay: f64,
    /// σ, the diffusion (thesis reading: amplitude 0.2 × frequency factor 2 = 0.4).
    pub diffusion: f64,
}

impl Default for NoiseSpec {
    fn default() -> Self {
        NoiseSpec {
            enabled: false,
            seed: 7,
            decay: THESIS_NOISE_DECAY,
            diffusion: THESIS_NOISE_DIFFUSION,
        }
    }
}

/// θ of Sec. 7.2.
pub const THESIS_NOISE_DECAY: f64 = 0.1;
/// σ of Sec. 7.2 in the reading of [`NoiseSpec`]: amplitude 0.2 × frequency factor 2.
pub const THESIS_NOISE_DIFFUSION: f64 = 0.2 * 2.0;

impl NoiseSpec {
    /// σ/√(2θ), the stationary standard deviation of the process.
    pub fn stationary_std(&self) -> f64 {
        self.diffusion / (2.0 * self.decay).sqrt()
    }
}

/// The realisation of the feed-forward of Lee's law (5.24), which the thesis does not give (unstated).
///
/// ω_d is always (D.6) with ḟ_r = −k_p v − k_v v̇ (6.4), v̇ being the plant's acceleration under the
/// previously applied input: the acceleration under the input being computed depends on that input
/// (the circularity of Sec. 5.4), so it cannot be used.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LeeFeedforward {
    /// ω̇_d by a backward difference of ω_d over one control period (zero at t = 0).
    #[default]
    BackwardDifference,
    /// ω̇_d = 0: only the ω_d terms of (5.24).
    AngularVelocityOnly,
}

/// c1, c2 of (6.16)–(6.17). Defaults 0.2, 0.2: inside the intervals Sec. 7.2 prints for the gains
/// (7.6), c1 < c1^max = 0.346885 and c2 ∈ [0.181705, 0.219184].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LyapunovMultipliers {
    pub c1: f64,
    pub c2: f64,
}

impl Default for LyapunovMultipliers {
    fn default() -> Self {
        LyapunovMultipliers { c1: 0.2, c2: 0.2 }
    }
}

/// The region 𝒟 of (6.12) with (6.50)'s ψ in place of the bound 1: ‖e_p‖ < e_p^max, Ψ ≤ ψ,
/// ‖ω‖ < ω^max.
///
/// Defaults: ψ = 0.99 (below the 1 of (6.7), and above 7.3.3's Ψ(0) so that manoeuvre can start
/// inside); ω^max = 0.146268561619 rad/s and e_p^max = 1 m, the values the `bounds` crate's
/// `AnalysisParams::thesis_reproduction()` gives (ω^max reproduces the printed c2 interval of
/// Sec. 7.2; e_p^max is assumed there: the thesis does not state it). `bounds` depends on this
/// crate, so the numbers are copied; a test in `verify` checks the copy.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RegionParams {
    /// ψ of (6.50).
    pub psi: f64,
    /// ω^max of (6.25) \[rad/s\].
    pub omega_max: f64,
    /// e_p^max of Sec. 6.3.1 \[m\].
    pub ep_max: f64,
}

/// ω^max of the Sec. 7.2 reproduction in `bounds` (copied; see [`RegionParams`]).
pub const REPRODUCED_OMEGA_MAX: f64 = 0.146_268_561_619_133_62;
/// e_p^max assumed by the Sec. 7.2 reproduction in `bounds`.
pub const ASSUMED_EP_MAX: f64 = 1.0;

impl Default for RegionParams {
    fn default() -> Self {
        RegionParams {
            psi: 0.99,
            omega_max: REPRODUCED_OMEGA_MAX,
            ep_max: ASSUMED_EP_MAX,
        }
    }
}

fn thesis_platform() -> String {
    "thesis".into()
}
fn thesis_gains() -> Gains {
    Gains::THESIS
}
fn thesis_period() -> f64 {
    THESIS_CONTROL_PERIOD
}
fn one() -> usize {
    1
}
fn yes() -> bool {
    true
}
fn e1() -> [f64; 3] {
    [1.0, 0.0, 0.0]
}

/// The names of the built-in scenarios.
pub const BUILTIN_SCENARIOS: [&str; 3] = ["7.3.1", "7.3.2", "7.3.3"];

impl Scenario {
    /// A scenario on the thesis platform with the defaults of Sec. 7.2, at rest at `p0` with
    /// attitude `attitude_deg`, hovering to `p_r` with heading e1.
    fn thesis_manoeuvre(
        name: &str,
        description: &str,
        p0: [f64; 3],
        attitude_deg: Option<[f64; 3]>,
        p_r: [f64; 3],
        duration: f64,
    ) -> Self {
        Scenario {
            name: name.into(),
            description: description.into(),
            platform: thesis_platform(),
            gains: Gains::THESIS,
            initial: InitialState {
                position: p0,
                attitude_deg,
                ..InitialState::default()
            },
            reference: ReferenceSpec {
                position: p_r,
                heading: e1(),
            },
            duration,
            control_period: THESIS_CONTROL_PERIOD,
            substeps: 1,
            saturation: true,
            noise: NoiseSpec::default(),
            controller: AttitudeLaw::Thesis,
            lee_feedforward: LeeFeedforward::BackwardDifference,
            lyapunov: LyapunovMultipliers::default(),
            region: RegionParams::default(),
            base_dir: None,
        }
    }

    /// The manoeuvres of Sec. 7.3: "7.3.1" standard ((7.7): p(0) = 0, p_r = [15, 10, 20], 25 s),
    /// "7.3.2" complex ((7.8): p(0) = [0, 0, 3], p_r = [50, 50, 3], 30 s), "7.3.3" reorienting
    /// (p(0) = 0, R(0) = 89° about x_B, p_r = 0, 15 s); heading e1, at rest, noise off.
    pub fn builtin(name: &str) -> Option<Self> {
        Some(match name {
            "7.3.1" => Scenario::thesis_manoeuvre(
                "7.3.1",
                "Sec. 7.3.1 standard manoeuvre (7.7)",
                [0.0; 3],
                None,
                [15.0, 10.0, 20.0],
                25.0,
            ),
            "7.3.2" => Scenario::thesis_manoeuvre(
                "7.3.2",
                "Sec. 7.3.2 complex manoeuvre (7.8)",
                [0.0, 0.0, 3.0],
                None,
                [50.0, 50.0, 3.0],
                30.0,
            ),
            "7.3.3" => Scenario::thesis_manoeuvre(
                "7.3.3",
                "Sec. 7.3.3 reorienting manoeuvre: R(0) = 89 deg about x_B",
                [0.0; 3],
                Some([89.0, 0.0, 0.0]),
                [0.0; 3],
                15.0,
            ),
            _ => return None,
        })
    }

    /// Reads and validates a scenario from TOML text (relative platform paths resolve against the
    /// working directory).
    pub fn from_toml(text: &str) -> Result<Self, ModelError> {
        let s: Scenario =
            toml::from_str(text).map_err(|e| crate::platform::toml_error(text, &e))?;
        s.validate()?;
        Ok(s)
    }

    /// Reads and validates a scenario file.
    pub fn from_file(path: &Path) -> Result<Self, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let mut s = Scenario::from_toml(&text)?;
        s.base_dir = path.parent().map(Path::to_path_buf);
        Ok(s)
    }

    /// The scenario as TOML that [`Scenario::from_toml`] reads back.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario serialises")
    }

    /// Number of control periods, duration / control period rounded to the nearest integer.
    pub fn steps(&self) -> usize {
        (self.duration / self.control_period).round() as usize
    }

    /// Checks every rule once; the error names the field.
    pub fn validate(&self) -> Result<(), ModelError> {
        validate_name(&self.name)?;
        positive("duration", self.duration)?;
        in_range(
            "control_period",
            self.control_period,
            scales::CONTROL_PERIOD,
            "s",
        )?;
        if self.control_period > self.duration {
            return Err(ModelError::invalid(
                "control_period",
                "must not exceed duration",
                self.control_period,
            ));
        }
        if self.steps() > MAX_STEPS {
            return Err(ModelError::invalid(
                "duration",
                format!("duration / control_period must be at most {MAX_STEPS}"),
                self.duration,
            ));
        }
        if self.substeps == 0 || self.substeps > MAX_SUBSTEPS {
            return Err(ModelError::invalid(
                "substeps",
                format!("must be between 1 and {MAX_SUBSTEPS}"),
                self.substeps,
            ));
        }
        self.gains.validate()?;
        bounded3(
            "initial.position",
            &self.initial.position,
            scales::POSITION_MAX,
            "m",
        )?;
        bounded3(
            "initial.velocity",
            &self.initial.velocity,
            scales::SPEED_MAX,
            "m/s",
        )?;
        bounded3(
            "initial.angular_velocity",
            &self.initial.angular_velocity,
            scales::ANGULAR_SPEED_MAX,
            "rad/s",
        )?;
        if let Some(deg) = &self.initial.attitude_deg {
            bounded3("initial.attitude_deg", deg, scales::ANGLE_MAX_DEG, "deg")?;
        }
        self.initial_attitude()?;
        bounded3(
            "reference.position",
            &self.reference.position,
            scales::POSITION_MAX,
            "m",
        )?;
        finite3("reference.heading", &self.reference.heading)?;
        let heading_norm = Vector3::from(self.reference.heading).norm();
        if !(heading_norm >= 1e-9 && heading_norm.is_finite()) {
            return Err(ModelError::invalid(
                "reference.heading",
                "must be a nonzero vector with a finite norm",
                self.reference.heading,
            ));
        }
        in_range("noise.decay", self.noise.decay, scales::NOISE, "1/s")?;
        in_range(
            "noise.diffusion",
            self.noise.diffusion,
            (0.0, scales::NOISE.1),
            "",
        )?;
        in_range("lyapunov.c1", self.lyapunov.c1, scales::MULTIPLIER, "")?;
        in_range("lyapunov.c2", self.lyapunov.c2, scales::MULTIPLIER, "")?;
        if !(self.region.psi.is_finite() && self.region.psi > 0.0 && self.region.psi < 1.0) {
            return Err(ModelError::invalid(
                "region.psi",
                "must satisfy 0 < psi < 1",
                self.region.psi,
            ));
        }
        in_range(
            "region.omega_max",
            self.region.omega_max,
            scales::REGION,
            "rad/s",
        )?;
        in_range("region.ep_max", self.region.ep_max, scales::REGION, "m")?;
        Ok(())
    }

    /// [`Scenario::validate`] and the rule of a run that keeps its log ([`Simulator::run`]): one
    /// [`LogRow`] per control period, at most [`MAX_LOGGED_STEPS`] of them (issue 18: a 19999 s run
    /// aborted allocating 5.8 GB).
    pub fn validate_logged(&self) -> Result<(), ModelError> {
        self.validate()?;
        if self.steps() > MAX_LOGGED_STEPS {
            let row = std::mem::size_of::<LogRow>();
            return Err(ModelError::invalid(
                "duration",
                format!(
                    "a logged run keeps one {row}-byte row per control period: at most {MAX_LOGGED_STEPS} periods \
                     ({:.0} s at a control period of {} s, {:.1} GB); the Monte-Carlo mode keeps no log",
                    MAX_LOGGED_STEPS as f64 * self.control_period,
                    self.control_period,
                    (MAX_LOGGED_STEPS * row) as f64 / 1e9
                ),
                self.duration,
            ));
        }
        Ok(())
    }

    /// R(0) from the rotation vector or the matrix (projected onto SO(3)); I₃ if neither is given.
    pub fn initial_attitude(&self) -> Result<Matrix3<f64>, ModelError> {
        match (&self.initial.attitude_deg, &self.initial.attitude_matrix) {
            (Some(_), Some(_)) => Err(ModelError::Parse {
                field: "initial.attitude_deg".into(),
                message: "give either attitude_deg or attitude_matrix, not both".into(),
            }),
            (Some(deg), None) => {
                finite3("initial.attitude_deg", deg)?;
                Ok(exp_so3(&Vector3::from(*deg).map(f64::to_radians)))
            }
            (None, Some(rows)) => {
                for row in rows {
                    finite3("initial.attitude_matrix", row)?;
                }
                let m = Matrix3::from_row_slice(&rows.concat());
                if orthonormality_defect(&m) > 1e-3 || m.determinant() <= 0.0 {
                    return Err(ModelError::invalid(
                        "initial.attitude_matrix",
                        "must be a rotation matrix (orthonormal to 1e-3, det > 0)",
                        rows,
                    ));
                }
                // The nearest rotation (polar factor): printed matrices carry only a few decimals.
                let svd = m.svd(true, true);
                let (u, vt) = (svd.u.expect("requested"), svd.v_t.expect("requested"));
                Ok(u * vt)
            }
            (None, None) => Ok(Matrix3::identity()),
        }
    }

    /// The platform this scenario names.
    pub fn load_platform(&self) -> Result<Platform, ModelError> {
        if self.platform == "thesis" {
            return Ok(Platform::thesis_quadrotor());
        }
        let path = Path::new(&self.platform);
        let path = match (&self.base_dir, path.is_relative()) {
            (Some(dir), true) => dir.join(path),
            _ => path.to_path_buf(),
        };
        Platform::from_file(&path)
    }
}

/// The most control periods one run may have: 10⁷ (5.5 h at 500 Hz). A logged run keeps one [`LogRow`] per
/// period, so the cap is what keeps the largest accepted log within a few GB (pinned by a test) —
/// beyond it a scenario is rejected with an error naming `duration`, instead of exhausting memory.
pub const MAX_STEPS: usize = 10_000_000;
/// The most integrator steps per control period.
const MAX_SUBSTEPS: usize = 10_000;

/// The most control periods a run that keeps its log may have: 10⁶ (2000 s at 500 Hz, ≈ 0.6 GB).
pub const MAX_LOGGED_STEPS: usize = 1_000_000;

/// The scales a scenario may use (issue 18, docs/robustness.md): inside them every logged quantity
/// stays finite (positions stay below the divergence radius, kinetic energies and the Lyapunov
/// function far from overflow).
pub mod scales {
    /// |component| of a position (initial or reference) \[m\].
    pub const POSITION_MAX: f64 = 1e5;
    /// |component| of the initial velocity \[m/s\].
    pub const SPEED_MAX: f64 = 1e4;
    /// |component| of the initial angular velocity \[rad/s\].
    pub const ANGULAR_SPEED_MAX: f64 = 1e7;
    /// |component| of the initial rotation vector \[deg\].
    pub const ANGLE_MAX_DEG: f64 = 1e4;
    /// The control period \[s\].
    pub const CONTROL_PERIOD: (f64, f64) = (1e-6, 10.0);
    /// θ and σ of the noise.
    pub const NOISE: (f64, f64) = (1e-6, 1e6);
    /// c1, c2 of (6.16)–(6.17).
    pub const MULTIPLIER: (f64, f64) = (1e-9, 1e9);
    /// ω^max and e_p^max of the region 𝒟.
    pub const REGION: (f64, f64) = (1e-9, 1e9);
}

/// A scenario name is a name, not a path: it becomes the directory `out/<name>` (issue 18: a name
/// `../../x` or `/tmp/x` made `simulate` write there).
pub fn validate_name(name: &str) -> Result<(), ModelError> {
    let rule = if name.trim().is_empty() {
        Some("must not be empty")
    } else if name.contains(['/', '\\']) {
        Some("must be a name, not a path (no / or \\)")
    } else if name == "." || name == ".." {
        Some("must be a name, not . or ..")
    } else if name.chars().any(char::is_control) {
        Some("must not contain control characters")
    } else if name.len() > 200 {
        Some("must be at most 200 bytes")
    } else {
        None
    };
    match rule {
        Some(rule) => Err(ModelError::invalid("name", rule, name)),
        None => Ok(()),
    }
}

fn in_range(field: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<(), ModelError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        Err(ModelError::invalid(
            field,
            format!("must be in [{lo:e}, {hi:e}]{unit} (the scales the model's numerics support)"),
            v,
        ))
    }
}

fn bounded3(field: &str, v: &[f64; 3], max: f64, unit: &str) -> Result<(), ModelError> {
    finite3(field, v)?;
    if v.iter().all(|x| x.abs() <= max) {
        Ok(())
    } else {
        Err(ModelError::invalid(
            field,
            format!(
                "every component must be at most {max:e} {unit} in size (the scales the model's numerics support)"
            ),
            v,
        ))
    }
}

fn positive(field: &str, v: f64) -> Result<(), ModelError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ModelError::invalid(field, "must be finite and > 0", v))
    }
}

fn finite3(field: &str, v: &[f64; 3]) -> Result<(), ModelError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::invalid(
            field,
            "every component must be finite",
            v,
        ))
    }
}

// ---------------------------------------------------------------------------------------------
// Noise
// ---------------------------------------------------------------------------------------------

/// Independent Ornstein–Uhlenbeck processes, one per rotor, sampled exactly (see [`NoiseSpec`]).
#[derive(Clone, Debug)]
pub struct OrnsteinUhlenbeck {
    rng: ChaCha8Rng,
    /// e^{−θΔt}.
    decay_factor: f64,
    /// σ √((1 − e^{−2θΔt})/(2θ)).
    step_std: f64,
    /// The current values x_k.
    pub state: RotorVector<f64>,
    n: usize,
}

impl OrnsteinUhlenbeck {
    /// n processes started at 0, advanced every `dt`.
    pub fn new(spec: &NoiseSpec, dt: f64, n: usize) -> Self {
        let theta = spec.decay;
        let decay_factor = (-theta * dt).exp();
        // 1 − e^{−2θΔt} via exp_m1 keeps precision when θΔt is tiny (2·10⁻⁴ here).
        let variance = -(-2.0 * theta * dt).exp_m1() / (2.0 * theta);
        OrnsteinUhlenbeck {
            rng: ChaCha8Rng::seed_from_u64(spec.seed),
            decay_factor,
            step_std: spec.diffusion * variance.sqrt(),
            state: RotorVector::zeros(),
            n: n.min(MAX_ROTORS),
        }
    }

    /// The current sample, then one step ahead (rotor order, one normal draw per rotor).
    #[inline]
    pub fn sample(&mut self) -> RotorVector<f64> {
        let out = self.state;
        for i in 0..self.n {
            let z: f64 = self.rng.sample(StandardNormal);
            self.state[i] = self.state[i] * self.decay_factor + self.step_std * z;
        }
        out
    }
}

// ---------------------------------------------------------------------------------------------
// The runner
// ---------------------------------------------------------------------------------------------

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
    thrust_coefficients: RotorVector<f64>,
    /// A rotor failing in flight ([`Simulator::with_failure`]; [`failure`]).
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
                "must admit a hover direction b̂ ∈ ker F2 with F1 b̂ ≠ 0 (Prop. 4.2) to be flown by the controller of Ch. 5",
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
            if let Some(f) = failure {
                if f.reconfigure_step == Some(k) {
                    if let Some(rc) = f.reconfigured.as_ref() {
                        c = rc;
                    }
                }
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
                    let w_d_dot = match (sc.lee_feedforward, omega_d_prev) {
                        (LeeFeedforward::BackwardDifference, Some(p)) => (w_d - p) / period,
                        _ => Vector3::zeros(),
                    };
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
            for _ in 0..sc.substeps {
                s = rkmk4_step(&s, h, |x| plant.derivative(x, &u));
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

// ---------------------------------------------------------------------------------------------
// Summary
// ---------------------------------------------------------------------------------------------

/// A value and the time it occurred.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Peak {
    pub value: f64,
    pub t: f64,
}

impl Peak {
    fn max() -> Self {
        Peak {
            value: f64::NEG_INFINITY,
            t: f64::NAN,
        }
    }
    fn min() -> Self {
        Peak {
            value: f64::INFINITY,
            t: f64::NAN,
        }
    }
    #[inline]
    fn raise(&mut self, v: f64, t: f64) {
        if v > self.value {
            *self = Peak { value: v, t };
        }
    }
    #[inline]
    fn lower(&mut self, v: f64, t: f64) {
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
struct SummaryBuilder {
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
    diverged_at: Option<f64>,
    failure: Option<failure::FailureTracker>,
}

impl SummaryBuilder {
    fn new(sim: &Simulator, steps: usize) -> Self {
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

    fn push(&mut self, r: &LogRow, u_commanded: &RotorVector<f64>) {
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

    fn finish(self) -> Summary {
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

// ---------------------------------------------------------------------------------------------
// Sec. 7.3's claims, as data for the audit
// ---------------------------------------------------------------------------------------------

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_validate_and_round_trip_through_toml() {
        for name in BUILTIN_SCENARIOS {
            let s = Scenario::builtin(name).unwrap();
            s.validate().unwrap();
            assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s, "{name}");
        }
        assert!(Scenario::builtin("7.3.4").is_none());
    }

    #[test]
    fn bad_fields_are_named() {
        let base = Scenario::builtin("7.3.1").unwrap();
        let cases: Vec<(Box<dyn Fn(&mut Scenario)>, &str)> = vec![
            (Box::new(|s| s.duration = -1.0), "duration"),
            (Box::new(|s| s.control_period = f64::NAN), "control_period"),
            (Box::new(|s| s.control_period = 100.0), "control_period"),
            (Box::new(|s| s.substeps = 0), "substeps"),
            (Box::new(|s| s.gains.kr = 0.0), "gains.kr"),
            (
                Box::new(|s| s.initial.velocity[1] = f64::INFINITY),
                "initial.velocity",
            ),
            (
                Box::new(|s| {
                    s.initial.attitude_matrix =
                        Some([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 1.0]])
                }),
                "initial.attitude_matrix",
            ),
            (
                Box::new(|s| {
                    s.initial.attitude_deg = Some([1.0, 0.0, 0.0]);
                    s.initial.attitude_matrix =
                        Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
                }),
                "initial.attitude_deg",
            ),
            (
                Box::new(|s| s.reference.heading = [0.0; 3]),
                "reference.heading",
            ),
            (Box::new(|s| s.noise.decay = 0.0), "noise.decay"),
            (Box::new(|s| s.noise.diffusion = -0.1), "noise.diffusion"),
            (Box::new(|s| s.lyapunov.c2 = -0.2), "lyapunov.c2"),
            (Box::new(|s| s.region.psi = 1.0), "region.psi"),
            (Box::new(|s| s.region.ep_max = 0.0), "region.ep_max"),
            (Box::new(|s| s.name = " ".into()), "name"),
        ];
        for (mutate, field) in cases {
            let mut s = base.clone();
            mutate(&mut s);
            let err = s.validate().unwrap_err();
            assert_eq!(err.field(), field, "{err}");
        }
        // Unknown and mistyped fields in TOML name the key.
        let text = base
            .to_toml()
            .replace("duration = 25.0", "duration = 25.0\nspeed = 3");
        let err = Scenario::from_toml(&text).unwrap_err();
        assert_eq!(err.field(), "speed", "{err}");
        let text = base
            .to_toml()
            .replace("duration = 25.0", "duration = \"long\"");
        assert_eq!(Scenario::from_toml(&text).unwrap_err().field(), "duration");
        let text = base.to_toml().replace("c2 = 0.2", "c2 = [1]");
        assert_eq!(
            Scenario::from_toml(&text).unwrap_err().field(),
            "lyapunov.c2"
        );
        // A missing platform file is an I/O error naming the path.
        let mut s = base.clone();
        s.platform = "/nonexistent/platform.toml".into();
        assert!(
            Simulator::new(&s)
                .unwrap_err()
                .to_string()
                .contains("/nonexistent")
        );
    }

    #[test]
    fn the_largest_accepted_log_fits_in_memory() {
        let bytes = (MAX_STEPS + 1) * std::mem::size_of::<LogRow>();
        assert!(
            bytes <= 8 << 30,
            "{MAX_STEPS} rows of {} B",
            std::mem::size_of::<LogRow>()
        );
    }

    #[test]
    fn printed_reorienting_matrix_is_89_degrees_about_x() {
        // R(0) as printed in Sec. 7.3.3, to five decimals.
        let mut s = Scenario::builtin("7.3.3").unwrap();
        let exact = s.initial_attitude().unwrap();
        s.initial.attitude_deg = None;
        s.initial.attitude_matrix = Some([
            [1.0, 0.0, 0.0],
            [0.0, 0.01745, -0.99985],
            [0.0, 0.99985, 0.01745],
        ]);
        let printed = s.initial_attitude().unwrap();
        assert!(
            (printed - exact).norm() < 1e-5,
            "{}",
            (printed - exact).norm()
        );
        assert!(orthonormality_defect(&printed) < 1e-12);
    }

    #[test]
    fn noise_reading_gives_the_printed_stationary_std() {
        let spec = NoiseSpec::default();
        assert!((spec.stationary_std() - 0.894_427).abs() < 1e-6);
        assert_eq!((spec.stationary_std() * 100.0).round() / 100.0, 0.89);
    }

    #[test]
    fn the_same_seed_gives_the_same_noise_and_another_seed_does_not() {
        let spec = NoiseSpec {
            enabled: true,
            ..NoiseSpec::default()
        };
        let (mut a, mut b) = (
            OrnsteinUhlenbeck::new(&spec, 0.002, 4),
            OrnsteinUhlenbeck::new(&spec, 0.002, 4),
        );
        let mut c = OrnsteinUhlenbeck::new(&NoiseSpec { seed: 8, ..spec }, 0.002, 4);
        let mut differs = false;
        for _ in 0..100 {
            let (x, y, z) = (a.sample(), b.sample(), c.sample());
            assert_eq!(x, y);
            differs |= x != z;
            assert!(
                x.rows(4, MAX_ROTORS - 4).iter().all(|&v| v == 0.0),
                "padding stays zero"
            );
        }
        assert!(differs);
    }
}
