//! What to simulate: the [`Scenario`] (TOML, validated once, errors name the field), its parts and
//! the three manoeuvres of Sec. 7.3 built in ([`Scenario::builtin`]).

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::LogRow;
use crate::controller::AttitudeLaw;
use crate::error::ModelError;
use crate::gains::Gains;
use crate::platform::Platform;
use crate::so3::{exp_so3, orthonormality_defect};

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
    pub(super) fn thesis_manoeuvre(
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
