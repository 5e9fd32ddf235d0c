//! `hoverproof audit`: run the registry and report.

use std::path::PathBuf;

use model::Gains;

use super::CliError;
use super::args::{GainsArg, JsonArg, ParamsArgs, PlatformArg};
use crate::registry::{AuditContext, DEFAULT_BUDGET, DEFAULT_SEED, DEFAULT_TOLERANCE};
use crate::report::run_audit_observed;

/// The platform, gains, analysis parameters and sampling settings of an audit (shared by
/// `hoverproof audit` and `hoverproof graph`).
#[derive(Debug, clap::Args)]
pub struct ContextArgs {
    /// The platform.
    #[command(flatten)]
    pub platform: PlatformArg,
    /// The gains.
    #[command(flatten)]
    pub gains: GainsArg,
    /// ψ, δ, ω^max, e_p^max.
    #[command(flatten)]
    pub params: ParamsArgs,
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
    /// The JSON report.
    #[command(flatten)]
    pub json: JsonArg,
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
        if let Some(platform) = self.platform.given()? {
            ctx.platform = platform;
            ctx.thesis_platform = false;
        }
        if let Some(gains) = self.gains.given()? {
            ctx.gains = gains;
            if ctx.gains != Gains::THESIS {
                ctx.thesis_platform = false;
            }
        }
        ctx.params = self.params.resolve()?;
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

/// The audit of `ctx`, with a progress bar (one step per claim) on a terminal: a large
/// `--budget` runs for minutes (issue 18).
pub fn audited(ctx: &AuditContext) -> crate::report::AuditReport {
    let bar = super::progress::bar(crate::registry::registry().len() as u64, "claims");
    let report = run_audit_observed(ctx, &|| bar.inc(1));
    bar.finish_and_clear();
    report
}

/// Runs `hoverproof audit`.
pub fn run(args: &AuditArgs) -> Result<(), CliError> {
    let ctx = args.context()?;
    // Planned before the audit (an unwritable path fails at once, nothing is truncated, the same
    // file twice is refused); written atomically after it (see `cmd::output`).
    let mut outputs = super::output::Outputs::new();
    let json = args.json.plan(&mut outputs)?;
    let markdown = args
        .markdown
        .as_deref()
        .map(|p| outputs.plan("--markdown", p))
        .transpose()?;
    let report = audited(&ctx);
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
