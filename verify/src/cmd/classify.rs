//! `hoverproof classify`: the actuation analysis of thesis Ch. 3–4 on any platform, rotor failures
//! included (see `model::analysis`). A platform that cannot hover is a result (exit 0); a malformed
//! platform file or option is an error (exit 2, the field named).
//!
//! `--json [FILE]` writes one JSON object (`model::analysis::report`, documented in
//! docs/classify-json.md) to stdout or FILE, as every command's `--json` does.
//! `--all-failures --markdown` prints the failure table as Markdown; docs/failure-table.md is
//! regenerated with
//! `hoverproof classify --platform examples/platforms/star_hexarotor_tilted.toml --all-failures --markdown > docs/failure-table.md`.

use std::fmt::Write as _;

use model::Platform;
use model::analysis::report::{AnalysisReport, FailureReport};
use model::analysis::{Analysis, HoverOptions, failure_table};

use super::CliError;
use super::args::{JsonArg, PlatformArg};

/// Arguments of `hoverproof classify`.
#[derive(Debug, clap::Args)]
pub struct ClassifyArgs {
    /// The platform.
    #[command(flatten)]
    pub platform: PlatformArg,
    /// Rotors (1-based) failed, i.e. stuck at zero, e.g. `--fail 3,5`.
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "I,J,..",
        conflicts_with = "all_failures"
    )]
    pub fail: Vec<usize>,
    /// Also analyse every single failure and every pair of failures.
    #[arg(long)]
    pub all_failures: bool,
    /// Margin fraction of the hover set ℋ (4.8), in [0, 0.5).
    #[arg(long, default_value_t = model::analysis::DEFAULT_MARGIN_FRACTION)]
    pub margin: f64,
    /// One JSON object instead of text (docs/classify-json.md).
    #[command(flatten)]
    pub json: JsonArg,
    /// With --all-failures: only the failure table, as a Markdown document.
    #[arg(long, requires = "all_failures", conflicts_with = "json")]
    pub markdown: bool,
}

/// The JSON object `classify --json` prints.
#[derive(Debug, serde::Serialize)]
pub struct ClassifyOutput {
    /// The analysis of the platform (with `--fail` applied).
    pub analysis: AnalysisReport,
    /// With `--all-failures`: one entry per single and pair failure; otherwise absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failures: Option<Vec<FailureReport>>,
}

/// Whether to analyse every single and pair failure too (`--all-failures`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FailureTable {
    /// Only the platform (with `--fail` applied).
    Skip,
    /// Also every single failure and every pair.
    SinglesAndPairs,
}

/// Builds the output for a platform (the library call behind `--json`).
pub fn classify(
    platform: &Platform,
    fail: &[usize],
    table: FailureTable,
    options: &HoverOptions,
) -> Result<ClassifyOutput, CliError> {
    let analysis = Analysis::with_failures(platform, fail, options)?;
    let failures = if table == FailureTable::SinglesAndPairs {
        Some(
            failure_table(platform, 2, options)?
                .iter()
                .map(FailureReport::new)
                .collect(),
        )
    } else {
        None
    };
    Ok(ClassifyOutput {
        analysis: AnalysisReport::new(&analysis),
        failures,
    })
}

/// Runs `hoverproof classify`.
pub fn run(args: &ClassifyArgs) -> Result<(), CliError> {
    let platform = args.platform.or_thesis()?;
    let options = HoverOptions::new(args.margin)?;
    // Planned before the work (cmd::output): parents created, written atomically.
    let json = args.json.plan(&mut super::output::Outputs::new())?;
    let table = if args.all_failures {
        FailureTable::SinglesAndPairs
    } else {
        FailureTable::Skip
    };
    let out = classify(&platform, &args.fail, table, &options)?;
    if let Some(target) = &json {
        let text = serde_json::to_string_pretty(&out)
            .map_err(|e| CliError::input("--json", e.to_string()))?;
        target.write(&format!("{text}\n"))?;
        if target.is_stdout() {
            return Ok(());
        }
    }
    let text = if args.markdown {
        markdown_failure_table(&platform, &out)
    } else {
        let mut t = render_text(&out.analysis);
        if let Some(f) = &out.failures {
            t.push('\n');
            t.push_str(&failure_table_text(f));
        }
        t
    };
    print!("{text}");
    Ok(())
}

fn fmt_vec(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.6}")).collect();
    format!("[{}]", parts.join(", "))
}

fn mark(met: bool) -> &'static str {
    if met { "met    " } else { "NOT met" }
}

/// The human-readable report.
pub fn render_text(r: &AnalysisReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "platform: {} (n = {}, m = {} kg, g = {} m/s²)",
        super::output::escape_controls(&r.platform),
        r.n,
        r.mass,
        r.gravity
    );
    if !r.failed.is_empty() {
        let list = |v: &[usize]| {
            v.iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        };
        let _ = writeln!(
            s,
            "failed rotors (stuck at 0 N): {}; controllable rotors 𝒞 = {{{}}}",
            list(&r.failed),
            list(&r.controllable)
        );
    }
    let _ = writeln!(s, "\nF = [F1; F2] (2.18):");
    for (i, row) in r.f.iter().enumerate() {
        if i == 3 {
            let _ = writeln!(s, "  {}", "-".repeat(row.len() * 11));
        }
        let cells: Vec<String> = row.iter().map(|x| format!("{x:>10.6}")).collect();
        let _ = writeln!(s, "  {}", cells.join(" "));
    }
    let _ = writeln!(
        s,
        "\nranks (tolerance {:e} × σ_max; near-degenerate if a kept σ/σ_max < {:e} or a dropped one > {:e}):",
        r.tolerances.rank_rtol, r.tolerances.near_degenerate_rtol, r.tolerances.dirty_zero_rtol
    );
    for (name, d) in [("F1", &r.rank_f1), ("F2", &r.rank_f2), ("F ", &r.rank_f)] {
        let gap = d.gap.map_or("∞".to_string(), |g| format!("{g:.3e}"));
        let _ = writeln!(
            s,
            "  rank {name} = {}   σ = {}   gap σ_r/σ_(r+1) = {gap}{}",
            d.rank,
            fmt_vec(&d.singular_values),
            if d.near_degenerate {
                "   NEAR-DEGENERATE"
            } else {
                ""
            }
        );
    }
    let _ = writeln!(
        s,
        "  γ = σ_max(F1)/σ_min(F2) (6.26) = {}",
        r.gamma
            .map_or("∞ (rank F2 < 3)".to_string(), |g| format!("{g:.6}"))
    );
    let _ = writeln!(s, "\nforce spaces (3.5), dims relative to σ_max(F1):");
    for (name, sp) in [
        ("𝔉   = Im F1     ", &r.force_space),
        ("𝔉_A = Im(F1 A2) ", &r.spurious_force_space),
        ("𝔉_B = Im(F1 B2) ", &r.free_force_space),
    ] {
        let basis: Vec<String> = sp.basis.iter().map(|b| fmt_vec(b)).collect();
        let _ = writeln!(s, "  {name} dim {}  basis {}", sp.dim, basis.join(" "));
    }
    match &r.classification {
        Some(c) => {
            let _ = writeln!(
                s,
                "\nclassification: {} (Table 3.1)  [D1 {}, D2 {}, D3 {}]",
                c.table_3_1, c.d1, c.d2, c.d3
            );
            let _ = writeln!(s, "  because {}", c.reason);
        }
        None => {
            let _ = writeln!(
                s,
                "\nclassification: none (Def. 3.1/3.2 need (3.1) rank F2 = 3)"
            );
        }
    }
    for c in &r.caveats {
        let _ = writeln!(s, "  note: {c}");
    }
    if r.near_degenerate {
        let _ = writeln!(
            s,
            "  WARNING: a rank decision is near-degenerate; the class may change under a small perturbation"
        );
    }
    let _ = writeln!(s, "\nstatic hoverability (Ch. 4):");
    for c in &r.conditions {
        let v = c.value.map_or(String::new(), |v| {
            format!("\n      decided by {}: {v}", c.method)
        });
        let _ = writeln!(s, "  {} {:<24} {}{}", mark(c.met), c.label, c.statement, v);
    }
    // Def. 4.4 reads 𝒰 as the sign constraint u ≥ 0 and cannot see an upper limit: say so when the
    // limits (Sec. 4.1's 𝒰) are what rules the hover out (issue 18).
    let def_4_4 = match (
        r.definition_4_4,
        r.within_thrust_limits || r.hover.is_none(),
    ) {
        (true, false) => {
            "yes with 𝒰 = {u ≥ 0}, but NOT with the thrust limits of Sec. 4.1 (see above)"
        }
        (true, true) => "yes",
        (false, _) => "no",
    };
    let _ = writeln!(
        s,
        "  => statically hoverable (Prop 4.2): {}; Def. 4.4 ((3.1), (4.2), (4.4)): {def_4_4}",
        if r.statically_hoverable { "YES" } else { "NO" },
    );
    if let Some(h) = &r.hover {
        let _ = writeln!(
            s,
            "\nhover point (4.7), b̂ chosen to maximise the actuator margin (dim ker F2 = {}, dim 𝔉_B = {}, {} directions tried):",
            h.kernel_dim, h.free_dim, h.directions_tried
        );
        let _ = writeln!(s, "  b̂ = {}", fmt_vec(&h.b_hat));
        let _ = writeln!(s, "  d* = {}  (4.9)/(5.2)", fmt_vec(&h.d_star));
        let _ = writeln!(s, "  δ = {:.6}", h.delta);
        let _ = writeln!(
            s,
            "  u = δ b̂ = {}   thrust [N] = {}",
            fmt_vec(&h.hover_input),
            fmt_vec(&h.hover_thrust)
        );
        let _ = writeln!(
            s,
            "  margin = {:.4} of range (rotor {}), ℋ needs ≥ {}; within limits: {}; in ℋ: {}; residual {:.1e}",
            h.margin,
            h.limiting_rotor,
            h.margin_fraction,
            h.within_limits,
            h.in_margin_set,
            h.residual
        );
    }
    s
}

fn failure_rows(rows: &[FailureReport]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| failed | \\|𝒞\\| | rank F1/F2/F | dim 𝔉/𝔉_A/𝔉_B | class | (4.3) t* | (4.6) | margin | hoverable (Prop 4.2) | d* |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let failed: Vec<String> = r.failed.iter().map(|i| i.to_string()).collect();
        let t = r
            .positive_kernel_t
            .map_or("infeasible".to_string(), |t| format!("{t:.2e}"));
        let _ = writeln!(
            s,
            "| {} | {} | {}/{}/{} | {}/{}/{} | {}{} | {} ({}) | {} | {} | {} | {} |",
            failed.join(","),
            r.controllable_rotors,
            r.rank_f1,
            r.rank_f2,
            r.rank_f,
            r.dim_force_space,
            r.dim_spurious,
            r.dim_free,
            r.class,
            if r.near_degenerate {
                " (near-degenerate)"
            } else {
                ""
            },
            if r.positive_kernel { "yes" } else { "no" },
            t,
            if r.kernel_thrust { "yes" } else { "no" },
            r.margin.map_or("—".to_string(), |m| format!("{m:.4}")),
            if r.statically_hoverable {
                "**yes**"
            } else {
                "no"
            },
            r.d_star.as_ref().map_or("—".to_string(), |d| fmt_vec(d)),
        );
    }
    s
}

fn failure_table_text(rows: &[FailureReport]) -> String {
    format!(
        "failures (stuck at zero), every single and every pair:\n{}",
        // Terminal text: the Markdown escapes of the table header are noise here.
        failure_rows(rows).replace("\\|", "|")
    )
}

/// The failure table as a Markdown document (docs/failure-table.md).
pub fn markdown_failure_table(platform: &Platform, out: &ClassifyOutput) -> String {
    let rows = out.failures.as_deref().unwrap_or(&[]);
    let a = &out.analysis;
    let singles: Vec<&FailureReport> = rows.iter().filter(|r| r.failed.len() == 1).collect();
    let survive = singles.iter().filter(|r| r.statically_hoverable).count();
    let pairs = rows.iter().filter(|r| r.failed.len() == 2);
    let pair_survive = pairs.clone().filter(|r| r.statically_hoverable).count();
    let mut s = String::new();
    let _ = writeln!(s, "# Failure table: {}\n", platform.name);
    let _ = writeln!(
        s,
        "Generated by `hoverproof classify --platform <file> --all-failures --markdown`; do not edit by hand.\n"
    );
    let _ = writeln!(
        s,
        "Intact platform: {}; statically hoverable: {}; hover margin {}.\n",
        a.classification
            .as_ref()
            .map_or("unclassified (rank F2 < 3)", |c| c.table_3_1.as_str()),
        if a.statically_hoverable { "yes" } else { "no" },
        a.hover
            .as_ref()
            .map_or("—".to_string(), |h| format!("{:.4}", h.margin)),
    );
    let _ = writeln!(
        s,
        "Single failures survived: {survive} of {}; pairs survived: {pair_survive} of {}.\n",
        singles.len(),
        pairs.count()
    );
    let _ = writeln!(
        s,
        "A failed rotor is stuck at zero and removed; the whole analysis is redone on the remaining rotors. \
         (4.3) is the LP max t s.t. F2 u = 0, Σu = 1, u_i ≥ t (holds iff t* > 0); the margin is the \
         hover input's smallest distance to a thrust limit as a fraction of the range (ℋ needs ≥ {}).\n",
        a.hover
            .as_ref()
            .map_or(model::analysis::DEFAULT_MARGIN_FRACTION, |h| h
                .margin_fraction)
    );
    s.push_str(&failure_rows(rows));
    s
}
