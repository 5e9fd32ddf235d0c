//! `hoverproof audit`: run the registry and report.

use std::path::PathBuf;

use model::Gains;

use super::CliError;
use crate::registry::{
    AnalysisParams, AuditContext, DEFAULT_BUDGET, DEFAULT_SEED, DEFAULT_TOLERANCE,
};
use crate::report::run_audit;
use model::Platform;

/// The platform, gains, analysis parameters and sampling settings of an audit (shared by
/// `hoverproof audit` and `hoverproof graph`).
#[derive(Debug, clap::Args)]
pub struct ContextArgs {
    /// Platform TOML file (default: the thesis quadrotor of Table 7.1).
    #[arg(long)]
    pub platform: Option<PathBuf>,
    /// Gains "kp,kv,kR,kw" (default: (7.6) = 0.55,2.06,8.16,0.7).
    #[arg(long)]
    pub gains: Option<String>,
    /// ψ of (6.50), 0 < ψ < 1 (default: the value that reproduces c1^max, bounds::AnalysisParams::thesis_reproduction).
    #[arg(long)]
    pub psi: Option<f64>,
    /// δ of (D.8), 0 ≤ δ < 1 (default: the reproduction value).
    #[arg(long)]
    pub delta: Option<f64>,
    /// ω^max of (6.25), rad/s (default: the reproduction value).
    #[arg(long = "omega-max")]
    pub omega_max: Option<f64>,
    /// e_p^max of Sec. 6.3.1, m (default: the assumed value; unstated in the thesis).
    #[arg(long = "ep-max")]
    pub ep_max: Option<f64>,
    /// Seed of every sampler.
    #[arg(long, default_value_t = DEFAULT_SEED)]
    pub seed: u64,
    /// Samples per sampled check.
    #[arg(long, default_value_t = DEFAULT_BUDGET)]
    pub budget: usize,
}

/// Arguments of `hoverproof audit`.
#[derive(Debug, clap::Args)]
pub struct AuditArgs {
    /// Platform, gains, parameters, seed and budget.
    #[command(flatten)]
    pub context: ContextArgs,
    /// Write the Markdown report to FILE (`-`: stdout, instead of the table).
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub markdown: Option<PathBuf>,
    /// Write the JSON report to FILE (`-`: stdout, instead of the table).
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub json: Option<PathBuf>,
    /// Exit with code 1 if any claim is violated.
    #[arg(long)]
    pub strict: bool,
}

impl AuditArgs {
    /// The audit context these arguments describe, validated.
    pub fn context(&self) -> Result<AuditContext, CliError> {
        self.context.context()
    }
}

impl ContextArgs {
    /// The audit context these arguments describe, validated.
    pub fn context(&self) -> Result<AuditContext, CliError> {
        let mut ctx = AuditContext::thesis_default();
        if let Some(path) = &self.platform {
            ctx.platform = Platform::from_file(path)?;
            ctx.thesis_platform = false;
        }
        if let Some(g) = &self.gains {
            ctx.gains = Gains::parse_csv(g)?;
            if ctx.gains != Gains::THESIS {
                ctx.thesis_platform = false;
            }
        }
        let d = AnalysisParams::thesis_reproduction();
        ctx.params = AnalysisParams {
            psi: self.psi.unwrap_or(d.psi),
            delta: self.delta.unwrap_or(d.delta),
            omega_max: self.omega_max.unwrap_or(d.omega_max),
            ep_max: self.ep_max.unwrap_or(d.ep_max),
        };
        ctx.params.validate()?;
        if self.budget == 0 {
            return Err(CliError::input("budget", "must be at least 1"));
        }
        ctx.seed = self.seed;
        ctx.budget = self.budget;
        ctx.tolerance = DEFAULT_TOLERANCE;
        if ctx.thesis_text.is_none() {
            eprintln!(
                "hoverproof: warning: thesis text not found at {} (set HOVERPROOF_THESIS); text claims are not_checked",
                crate::labels::thesis_path().display()
            );
        }
        Ok(ctx)
    }
}

/// Runs `hoverproof audit`.
pub fn run(args: &AuditArgs) -> Result<(), CliError> {
    let ctx = args.context()?;
    // Planned before the audit (an unwritable path fails at once, nothing is truncated, the same
    // file twice is refused); written atomically after it (see `cmd::output`).
    let mut outputs = super::output::Outputs::new();
    let json = args
        .json
        .as_deref()
        .map(|p| outputs.plan("--json", p))
        .transpose()?;
    let markdown = args
        .markdown
        .as_deref()
        .map(|p| outputs.plan("--markdown", p))
        .transpose()?;
    let report = run_audit(&ctx);
    if !json
        .iter()
        .chain(&markdown)
        .any(super::output::Target::is_stdout)
    {
        print!("{}", report.to_table());
    }
    if let Some(t) = &json {
        t.write(&report.to_json())?;
    }
    if let Some(t) = &markdown {
        t.write(&report.to_markdown())?;
    }
    if args.strict && report.violated() > 0 {
        return Err(CliError::StrictViolations(report.violated()));
    }
    Ok(())
}
