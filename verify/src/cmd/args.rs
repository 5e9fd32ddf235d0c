//! The options several subcommands share, one clap struct each (`#[command(flatten)]`), each with
//! its validation: the platform file, the gains, the analysis parameters ψ, δ, ω^max, e_p^max, and
//! `--json [FILE]`. `--seed` and `--out` stay per command: their defaults and meaning differ
//! (`audit`'s seed feeds every sampler, `simulate`'s only the noise or the Monte-Carlo sampler;
//! `--out` is a directory of figures, maps or graphs).

use std::path::PathBuf;

use model::{Gains, Platform};

use super::CliError;
use super::output::{Outputs, Target};

/// `--platform FILE`.
#[derive(Clone, Debug, Default, clap::Args)]
pub struct PlatformArg {
    /// Platform TOML file (default: the thesis quadrotor of Table 7.1; for `simulate`, the
    /// scenario's platform).
    #[arg(long, value_name = "FILE")]
    pub platform: Option<PathBuf>,
}

impl PlatformArg {
    /// The platform given, read and validated.
    pub fn given(&self) -> Result<Option<Platform>, CliError> {
        self.platform
            .as_deref()
            .map(Platform::from_file)
            .transpose()
            .map_err(CliError::from)
    }

    /// The platform given, or the thesis quadrotor.
    pub fn or_thesis(&self) -> Result<Platform, CliError> {
        Ok(self.given()?.unwrap_or_else(Platform::thesis_quadrotor))
    }
}

/// `--gains KP,KV,KR,KW`.
#[derive(Clone, Debug, Default, clap::Args)]
pub struct GainsArg {
    /// Gains kp,kv,kR,kw (default: (7.6) = 0.55,2.06,8.16,0.7; for `simulate`, the scenario's).
    #[arg(long, value_name = "KP,KV,KR,KW")]
    pub gains: Option<String>,
}

impl GainsArg {
    /// The gains given, parsed and validated.
    pub fn given(&self) -> Result<Option<Gains>, CliError> {
        self.gains
            .as_deref()
            .map(Gains::parse_csv)
            .transpose()
            .map_err(CliError::from)
    }

    /// The gains given, or (7.6).
    pub fn or_thesis(&self) -> Result<Gains, CliError> {
        Ok(self.given()?.unwrap_or(Gains::THESIS))
    }
}

/// `--psi --delta --omega-max --ep-max`: the analysis parameters of Ch. 6.
#[derive(Clone, Debug, Default, clap::Args)]
pub struct ParamsArgs {
    /// ψ of (6.50), 0 < ψ < 1 (default: the value that reproduces c1^max of Sec. 7.2).
    #[arg(long)]
    pub psi: Option<f64>,
    /// δ of (D.8), 0 ≤ δ < 1 (default: the Sec. 7.2 reproduction value).
    #[arg(long)]
    pub delta: Option<f64>,
    /// ω^max of (6.25) [rad/s], > 0 (default: the Sec. 7.2 reproduction value).
    #[arg(long = "omega-max")]
    pub omega_max: Option<f64>,
    /// e_p^max of Sec. 6.3.1 [m], > 0 (default: 1 m, assumed; unstated in the thesis).
    #[arg(long = "ep-max")]
    pub ep_max: Option<f64>,
}

impl ParamsArgs {
    /// The parameters, unset ones from `bounds::AnalysisParams::thesis_reproduction`, validated
    /// (`params.psi: …`).
    pub fn resolve(&self) -> Result<bounds::AnalysisParams, CliError> {
        let d = bounds::AnalysisParams::thesis_reproduction();
        Ok(bounds::AnalysisParams::new(
            self.psi.unwrap_or(d.psi),
            self.delta.unwrap_or(d.delta),
            self.omega_max.unwrap_or(d.omega_max),
            self.ep_max.unwrap_or(d.ep_max),
        )?)
    }
}

/// `--json [FILE]`: JSON instead of text; a bare `--json` or `-` is stdout.
#[derive(Clone, Debug, Default, clap::Args)]
pub struct JsonArg {
    /// JSON instead of text: on stdout, or with FILE written to FILE (`-`: stdout; parent
    /// directories created; written completely or not at all).
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub json: Option<PathBuf>,
}

impl JsonArg {
    /// Plans the JSON output (before the work).
    pub fn plan(&self, outputs: &mut Outputs) -> Result<Option<Target>, CliError> {
        self.json
            .as_deref()
            .map(|p| outputs.plan("--json", p))
            .transpose()
    }
}

/// True when `target` is stdout (the text then stays off stdout).
pub fn is_stdout(target: &Option<Target>) -> bool {
    target.as_ref().is_some_and(Target::is_stdout)
}
