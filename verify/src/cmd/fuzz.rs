//! `hoverproof fuzz`: search the stability region 𝒟 for counterexamples to the claims of Ch. 6
//! and App. C–D (random + adversarial search, shrunk and reproduced counterexamples).

use bounds::AnalysisParams;
use fuzz::engine::run_claim;
use fuzz::setup::ParamsProvenance;
use fuzz::{Budget, CLAIMS, ClaimReport, FuzzError, Setup};

use super::CliError;
use super::args::{GainsArg, JsonArg, ParamsArgs, PlatformArg};

/// Arguments of `hoverproof fuzz`.
#[derive(Debug, clap::Args)]
pub struct FuzzArgs {
    /// The platform.
    #[command(flatten)]
    pub platform: PlatformArg,
    /// The gains.
    #[command(flatten)]
    pub gains: GainsArg,
    /// One claim label, e.g. "(6.40)" (default: every claim).
    #[arg(long)]
    pub claim: Option<String>,
    /// Random samples per claim (the deep-campaign knob).
    #[arg(long, default_value_t = 20_000)]
    pub samples: usize,
    /// Wall-clock limit per claim for the random phase (makes the report time-dependent).
    #[arg(long)]
    pub seconds: Option<f64>,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// ψ, δ, ω^max, e_p^max.
    #[command(flatten)]
    pub params: ParamsArgs,
    /// Sampler bound on ‖v‖ [m/s] (𝒟 itself does not bound v).
    #[arg(long = "v-max", default_value_t = fuzz::DEFAULT_V_MAX)]
    pub v_max: f64,
    /// Adversarial (Nelder–Mead) starts per claim.
    #[arg(long = "local-starts", default_value_t = 4)]
    pub local_starts: usize,
    /// Nelder–Mead iterations per start.
    #[arg(long = "local-iters", default_value_t = 400)]
    pub local_iters: u64,
    /// Run the deliberately weakened copies instead (negative controls: all must be violated).
    #[arg(long = "negative-controls")]
    pub negative_controls: bool,
    /// The reports as JSON.
    #[command(flatten)]
    pub json: JsonArg,
    /// Run only shard K of N (0 <= K < N: every N-th chunk of each claim's random phase, from K) and
    /// print its partial result (JSON, needs --json) for `hoverproof merge`.
    #[arg(long, value_name = "K/N", value_parser = fuzz::Shard::parse)]
    pub shard: Option<fuzz::Shard>,
}

fn from_fuzz(e: FuzzError) -> CliError {
    match e {
        FuzzError::Bounds(b) => CliError::Bounds(b),
        FuzzError::Model(m) => CliError::Model(m),
        FuzzError::Invalid { field, rule, value } => {
            CliError::input(field, format!("{rule} (got {value})"))
        }
        other => CliError::input("fuzz", other.to_string()),
    }
}

fn params(args: &FuzzArgs) -> Result<(AnalysisParams, ParamsProvenance), CliError> {
    let a = &args.params;
    let p = a.resolve()?;
    let mut assumed = Vec::new();
    if a.ep_max.is_none() {
        assumed.push("ep_max = 1 m (unstated)".to_string());
    }
    let given = [a.psi, a.delta, a.omega_max]
        .iter()
        .filter(|x| x.is_some())
        .count();
    let source = if given == 0 {
        "bounds::AnalysisParams::thesis_reproduction (psi, delta, omega_max solved from the printed c1^max and c2 interval of Sec 7.2)".to_string()
    } else {
        "command line (unset fields from the Sec 7.2 reproduction)".to_string()
    };
    assumed.push("c1, c2 = midpoints of (6.8) and (6.9)-(6.10) with printed W2 (6.41)".into());
    Ok((p, ParamsProvenance { source, assumed }))
}

/// The relation that holds between lhs and rhs, and the claimed one when they differ, e.g.
/// "lhs 5.4e-5 > rhs 3.6e-5 (claimed ≤)" (issue 18: a violation was printed as "lhs … <= rhs …").
pub fn relation_text(lhs: f64, rhs: f64, claimed: fuzz::Relation) -> String {
    let actual = if lhs < rhs {
        "<"
    } else if lhs > rhs {
        ">"
    } else if lhs == rhs {
        "="
    } else {
        "?"
    };
    let claimed_holds = match claimed {
        fuzz::Relation::Le => lhs <= rhs,
        fuzz::Relation::Eq => lhs == rhs,
    };
    let claimed_word = match claimed {
        fuzz::Relation::Le => "≤",
        fuzz::Relation::Eq => "=",
    };
    let mut t = format!("lhs {lhs:.6e} {actual} rhs {rhs:.6e}");
    if !claimed_holds {
        t += &format!(" (claimed {claimed_word})");
    }
    t
}

fn print_human(r: &ClaimReport) {
    println!("{}", r.summary_line());
    // The verdict the audit gives the same report: judged under the premises the thesis states for
    // the claim, so a violation only outside them is not a violation of the claim (issue 13).
    let audit = crate::judge::fuzzed::verdict_of(r);
    if matches!(
        r.verdict,
        fuzz::Verdict::Violated {
            under_premises: false,
            ..
        }
    ) {
        println!(
            "    under the premises the thesis states for it: {} ({} samples met every premise, {} violations there) — the audit's verdict",
            audit.as_str(),
            r.assumptions_met.all_premises,
            r.violations_under_premises
        );
    }
    if let Some(cx) = &r.counterexample {
        let x = &cx.error_state;
        println!(
            "    counterexample e_p = {} m, v = {} m/s, ξ = {} rad, ω = {} rad/s: {} (ratio {:.3e}, found by {}, reproduces: {})",
            vec3(&x.e_p),
            vec3(&x.v),
            vec3(&x.attitude),
            vec3(&x.omega),
            relation_text(cx.lhs, cx.rhs, cx.relation),
            cx.ratio,
            cx.found_by,
            if cx.reproduces { "yes" } else { "no" }
        );
        if !cx.sits_on.is_empty() {
            println!("    sits on: {}", cx.sits_on.join(", "));
        }
    }
}

fn vec3(v: &[f64; 3]) -> String {
    format!("({:.4e}, {:.4e}, {:.4e})", v[0], v[1], v[2])
}

/// What a command line asks for: the setup, the claims (in `fuzz::CLAIMS` order) and the budget.
pub(crate) struct Prepared {
    pub setup: Setup,
    pub claims: Vec<&'static fuzz::Claim>,
    pub budget: Budget,
}

/// Validates the command line and builds the setup; `None` (after printing why) when there is
/// nothing to fuzz. Shared by `fuzz` and `merge`, so a merge rebuilds exactly the shards' setup.
pub(crate) fn prepare(args: &FuzzArgs) -> Result<Option<Prepared>, CliError> {
    let platform = args.platform.or_thesis()?;
    let gains = args.gains.or_thesis()?;
    let (params, provenance) = params(args)?;
    let budget = Budget {
        samples: args.samples,
        seconds: args.seconds,
        local_starts: args.local_starts,
        local_iters: args.local_iters,
        // Drawn only on a terminal (the engine checks stderr), so pipes and files are unchanged.
        progress: true,
    };
    budget.validate().map_err(from_fuzz)?;
    let claims: Vec<&fuzz::Claim> = match &args.claim {
        Some(id) => vec![fuzz::claim(id).ok_or_else(|| {
            CliError::input(
                "claim",
                format!("unknown claim {id:?}; known: {}", fuzz::claims::known_ids()),
            )
        })?],
        None => CLAIMS.iter().collect(),
    };
    let setup = match Setup::new(&platform, &gains, params, args.v_max, provenance) {
        Ok(mut s) => {
            if args.platform.platform.is_none() {
                s.platform_name = "thesis quadrotor (Table 7.1)".into();
            } else if let Some(p) = &args.platform.platform {
                s.platform_name = super::output::escape_controls(&p.display().to_string());
            }
            s
        }
        // Outside the thesis class or no admissible multipliers: a result, not an error.
        Err(e @ (FuzzError::OutsideClass(_) | FuzzError::NoMultiplier(_))) => {
            // (With --json FILE the file is not written: there is no report.)
            println!("nothing to fuzz: {e}");
            return Ok(None);
        }
        Err(e) => return Err(from_fuzz(e)),
    };
    Ok(Some(Prepared {
        setup,
        claims,
        budget,
    }))
}

/// Runs `hoverproof fuzz`.
pub fn run(args: &FuzzArgs) -> Result<(), CliError> {
    let Some(Prepared {
        setup,
        claims,
        budget,
    }) = prepare(args)?
    else {
        return Ok(());
    };
    // Planned before the campaign (cmd::output): an unwritable file fails at once.
    let mut outputs = super::output::Outputs::new();
    let json = args.json.plan(&mut outputs)?;
    if let Some(shard) = args.shard {
        let Some(target) = &json else {
            return Err(CliError::input(
                "--shard",
                "the partial result is JSON: add --json [FILE]",
            ));
        };
        let part = super::merge::fuzz_partial(args, shard, &setup, &claims, &budget)?;
        target.write(&format!("{part}\n"))?;
        return Ok(());
    }
    let human = !super::args::is_stdout(&json);
    if human {
        let s = setup.summary();
        println!(
            "fuzz: {} | gains kp={} kv={} kR={} kw={} | psi={:.6} delta={:.6} w_max={:.6} ep_max={} | v_max={} (sampler bound, not part of D) | c1={:.6} c2={:.6} | seed {} | {} samples/claim",
            s.platform,
            s.gains.kp,
            s.gains.kv,
            s.gains.kr,
            s.gains.kw,
            s.params.psi,
            s.params.delta,
            s.params.omega_max,
            s.params.ep_max,
            s.v_max,
            s.c1,
            s.c2,
            args.seed,
            budget.samples
        );
        println!(
            "params: {}; assumed: {}",
            s.provenance.source,
            s.provenance.assumed.join("; ")
        );
    }
    let mut reports = Vec::with_capacity(claims.len());
    for c in claims {
        let r =
            run_claim(c, &setup, &budget, args.seed, args.negative_controls).map_err(from_fuzz)?;
        if human {
            print_human(&r);
        }
        reports.push(r);
    }
    if let Some(target) = &json {
        target.write(&format!("{}\n", json_text(args, reports)?))?;
    }
    Ok(())
}

/// The JSON of `fuzz --json` (and of `merge` of fuzz shards). Wall-clock time is left out so the
/// same command prints the same bytes (the human output keeps it); every claim report carries the
/// setup, parameters, seed and budget.
pub(crate) fn json_text(args: &FuzzArgs, reports: Vec<ClaimReport>) -> Result<String, CliError> {
    let out = FuzzOutput {
        tool: crate::report::ToolInfo::current(),
        seed: args.seed,
        negative_controls: args.negative_controls,
        claims: reports
            .into_iter()
            .map(ClaimReport::without_timing)
            .collect(),
    };
    serde_json::to_string_pretty(&out).map_err(|e| CliError::input("json", e.to_string()))
}

/// What `fuzz --json` prints.
#[derive(Debug, serde::Serialize)]
pub struct FuzzOutput {
    /// Tool version and git revision.
    pub tool: crate::report::ToolInfo,
    /// The seed of every random choice.
    pub seed: u64,
    /// Whether the weakened copies (negative controls) were run.
    pub negative_controls: bool,
    /// One report per claim, in the order of `fuzz::CLAIMS`.
    pub claims: Vec<ClaimReport>,
}
