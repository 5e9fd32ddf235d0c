//! `hoverproof merge PARTS… --json OUT`: combine the partial results of `fuzz --shard K/N` or
//! `simulate --monte-carlo N --shard K/N` into the report one machine would have written, byte for
//! byte.
//!
//! Why it is exact: both campaigns cut their samples into index-ordered chunks, each seeded by its
//! own index; a shard K/N runs the chunks c with c mod N = K. A fuzz partial keeps, per claim, the
//! counts of the random phase and its worst points with their sample indices (IEEE bits, so JSON
//! cannot round them); the top-k under (ratio, then lower index) of the union of the shards' top-k is
//! the one-machine top-k, and the adversarial phase, shrinking and report then run here from it as
//! they would there. A Monte-Carlo partial keeps its samples as samples.csv rows (Rust prints the
//! shortest decimal that parses back to the same f64); the merge folds them in index order through
//! the same [`monte_carlo::Fold`]. Each partial also stores the command line that made it (without
//! `--shard`, `--json`, `--out`), from which the merge rebuilds the setup: run it where the
//! platform/scenario files are at the same paths.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Parser;
use fuzz::{Budget, RandomPhase, Setup, Shard};
use model::simulation::Simulator;
use serde::{Deserialize, Serialize};

use super::fuzz::{FuzzArgs, Prepared};
use super::output::{Outputs, Target};
use super::simulate::figures::Figures;
use super::simulate::monte_carlo::{self, Sample};
use super::simulate::{Law, SimulateArgs};
use super::{Cli, CliError, Command};

/// Arguments of `hoverproof merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The partial results (every shard K/N of one campaign, in any order).
    #[arg(required = true, value_name = "PARTS")]
    pub parts: Vec<PathBuf>,
    /// Where to write the merged JSON (what `fuzz --json` prints, or monte_carlo.json).
    #[arg(long, value_name = "OUT")]
    pub json: PathBuf,
    /// Monte Carlo: also write samples.csv, region_of_attraction.csv/.svg and monte_carlo.json here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

const FUZZ_KIND: &str = "fuzz-partial";
const MONTE_CARLO_KIND: &str = "monte-carlo-partial";

/// What every partial carries to be checked against the others.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PartHeader {
    /// "fuzz-partial" or "monte-carlo-partial".
    pub kind: String,
    pub version: String,
    pub git_revision: String,
    pub seed: u64,
    /// Samples (per claim for fuzz).
    pub samples: usize,
    /// The rest of the budget as the command line gave it (adversarial starts and iterations).
    pub budget: String,
    pub shard: Shard,
    /// The command line (arguments after the subcommand) without --shard, --json, --out.
    pub argv: Vec<String>,
}

/// One claim's random phase in a fuzz partial.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ClaimPhase {
    pub claim: String,
    pub phase: RandomPhase,
}

/// A fuzz partial (`fuzz --shard K/N --json`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FuzzPartial {
    #[serde(flatten)]
    pub header: PartHeader,
    pub claims: Vec<ClaimPhase>,
}

/// A Monte-Carlo partial (`simulate --monte-carlo N --shard K/N`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MonteCarloPartial {
    #[serde(flatten)]
    pub header: PartHeader,
    /// The shard's samples as samples.csv rows, in index order.
    pub rows: Vec<String>,
}

fn header(
    kind: &str,
    seed: u64,
    samples: usize,
    budget: String,
    shard: Shard,
    argv: Vec<String>,
) -> PartHeader {
    let tool = crate::report::ToolInfo::current();
    PartHeader {
        kind: kind.into(),
        version: tool.version,
        git_revision: tool.git_revision,
        seed,
        samples,
        budget,
        shard,
        argv,
    }
}

/// `--name value` pairs of the options that are set (f64 in Rust's shortest round-trip form).
fn push(argv: &mut Vec<String>, name: &str, value: Option<String>) {
    if let Some(v) = value {
        argv.push(format!("--{name}"));
        argv.push(v);
    }
}

fn fuzz_argv(a: &FuzzArgs) -> Vec<String> {
    let mut v = Vec::new();
    let f = |x: Option<f64>| x.map(|x| x.to_string());
    push(
        &mut v,
        "platform",
        a.platform
            .platform
            .as_ref()
            .map(|p| p.display().to_string()),
    );
    push(&mut v, "gains", a.gains.gains.clone());
    push(&mut v, "claim", a.claim.clone());
    push(&mut v, "samples", Some(a.samples.to_string()));
    push(&mut v, "seconds", f(a.seconds));
    push(&mut v, "seed", Some(a.seed.to_string()));
    push(&mut v, "psi", f(a.params.psi));
    push(&mut v, "delta", f(a.params.delta));
    push(&mut v, "omega-max", f(a.params.omega_max));
    push(&mut v, "ep-max", f(a.params.ep_max));
    push(&mut v, "v-max", f(Some(a.v_max)));
    push(&mut v, "local-starts", Some(a.local_starts.to_string()));
    push(&mut v, "local-iters", Some(a.local_iters.to_string()));
    if a.negative_controls {
        v.push("--negative-controls".into());
    }
    v
}

fn simulate_argv(a: &SimulateArgs) -> Vec<String> {
    let mut v = Vec::new();
    push(&mut v, "scenario", a.scenario.clone());
    push(
        &mut v,
        "platform",
        a.platform
            .platform
            .as_ref()
            .map(|p| p.display().to_string()),
    );
    push(&mut v, "gains", a.gains.gains.clone());
    push(
        &mut v,
        "controller",
        a.controller.map(|l| match l {
            Law::Thesis => "thesis".to_string(),
            Law::Lee => "lee".to_string(),
        }),
    );
    if a.noise {
        v.push("--noise".into());
    }
    push(&mut v, "seed", a.seed.map(|s| s.to_string()));
    if a.no_saturation {
        v.push("--no-saturation".into());
    }
    push(&mut v, "duration", a.duration.map(|d| d.to_string()));
    push(&mut v, "monte-carlo", a.monte_carlo.map(|n| n.to_string()));
    push(&mut v, "max-angle", Some(a.max_angle.to_string()));
    push(&mut v, "radius", Some(a.radius.to_string()));
    v
}

fn parse_command(sub: &str, argv: &[String]) -> Result<Command, CliError> {
    let line = ["hoverproof", sub]
        .into_iter()
        .map(String::from)
        .chain(argv.iter().cloned());
    Cli::try_parse_from(line).map(|c| c.command).map_err(|e| {
        CliError::input(
            "merge",
            format!(
                "the parts' command line does not parse: {}",
                super::usage_error_line(&e)
            ),
        )
    })
}

/// The partial result of `fuzz --shard K/N` (the JSON text).
pub(crate) fn fuzz_partial(
    args: &FuzzArgs,
    shard: Shard,
    setup: &Setup,
    claims: &[&'static fuzz::Claim],
    budget: &Budget,
) -> Result<String, CliError> {
    let mut phases = Vec::with_capacity(claims.len());
    for c in claims {
        let phase = fuzz::random_phase(c, setup, budget, args.seed, args.negative_controls, shard)
            .map_err(|e| CliError::input("fuzz", e.to_string()))?;
        phases.push(ClaimPhase {
            claim: c.id.into(),
            phase,
        });
    }
    let part = FuzzPartial {
        header: header(
            FUZZ_KIND,
            args.seed,
            args.samples,
            fuzz_budget(args),
            shard,
            fuzz_argv(args),
        ),
        claims: phases,
    };
    serde_json::to_string(&part).map_err(|e| CliError::input("json", e.to_string()))
}

fn fuzz_budget(a: &FuzzArgs) -> String {
    format!(
        "local_starts {} local_iters {} seconds {:?}",
        a.local_starts, a.local_iters, a.seconds
    )
}

/// Flies shard `shard` of a Monte-Carlo campaign and writes `dir/partial-K-of-N.json`.
pub(crate) fn monte_carlo_partial(
    args: &SimulateArgs,
    sim: &Simulator,
    sampler: &monte_carlo::Sampler,
    shard: Shard,
    dir: &Path,
    progress: &indicatif::ProgressBar,
) -> Result<PathBuf, CliError> {
    let samples = monte_carlo::shard_samples(sim, sampler, shard, progress);
    let rows = samples
        .iter()
        .map(|s| {
            let mut line = Vec::new();
            monte_carlo::write_sample_row(&mut line, s).expect("writes to memory");
            String::from_utf8(line)
                .expect("ASCII")
                .trim_end()
                .to_string()
        })
        .collect();
    let part = MonteCarloPartial {
        header: header(
            MONTE_CARLO_KIND,
            sampler.seed,
            sampler.samples,
            format!(
                "max_angle {} radius {}",
                sampler.max_angle_deg, sampler.radius
            ),
            shard,
            simulate_argv(args),
        ),
        rows,
    };
    let path = dir.join(format!("partial-{}-of-{}.json", shard.index, shard.count));
    let text = serde_json::to_string(&part).map_err(|e| CliError::input("json", e.to_string()))?;
    std::fs::write(&path, text).map_err(|e| CliError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    Ok(path)
}

fn read(path: &Path) -> Result<(String, PartHeader), CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| CliError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let h: PartHeader = serde_json::from_str(&text).map_err(|e| {
        CliError::input(
            "merge",
            format!(
                "{} is not a partial result of a sharded campaign: {e}",
                path.display()
            ),
        )
    })?;
    Ok((text, h))
}

/// Checks that the headers are one campaign's shards 0..N, each once; returns them in shard order.
fn check_parts(parts: &[(PathBuf, String, PartHeader)]) -> Result<Vec<usize>, CliError> {
    let first = &parts[0].2;
    let name = |i: usize| parts[i].0.display().to_string();
    for (i, (_, _, h)) in parts.iter().enumerate() {
        let differ = |what: &str| {
            CliError::input(
                "merge",
                format!(
                    "{} and {} differ in {what}: not shards of one campaign",
                    name(0),
                    name(i)
                ),
            )
        };
        if h.kind != first.kind {
            return Err(differ("kind"));
        }
        if h.seed != first.seed {
            return Err(differ("seed"));
        }
        if h.samples != first.samples || h.budget != first.budget {
            return Err(differ("budget"));
        }
        if (&h.version, &h.git_revision) != (&first.version, &first.git_revision) {
            return Err(differ("tool version"));
        }
        if h.argv != first.argv {
            return Err(differ("command line"));
        }
        if h.shard.count != first.shard.count {
            return Err(differ("shard count N"));
        }
    }
    let n = first.shard.count;
    let mut order = vec![None; n];
    for (i, (_, _, h)) in parts.iter().enumerate() {
        if let Some(j) = order[h.shard.index] {
            return Err(CliError::input(
                "merge",
                format!(
                    "shard {} given twice ({} and {})",
                    h.shard,
                    name(j),
                    name(i)
                ),
            ));
        }
        order[h.shard.index] = Some(i);
    }
    let missing: Vec<String> = (0..n)
        .filter(|&k| order[k].is_none())
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(CliError::input(
            "merge",
            format!("missing shard(s) {}", missing.join(", ")),
        ));
    }
    Ok(order.into_iter().flatten().collect())
}

/// Plans `--json` (and `--out`) before the merge: parents created, the same file twice refused,
/// `-` = stdout; written atomically after (cmd::output).
fn plan(args: &MergeArgs) -> Result<Target, CliError> {
    let mut outputs = Outputs::new();
    if let Some(dir) = &args.out {
        outputs.plan_dir("--out", dir)?;
    }
    outputs.plan("--json", &args.json)
}

fn malformed(e: serde_json::Error) -> CliError {
    CliError::input("merge", format!("malformed partial result: {e}"))
}

/// Runs `hoverproof merge`.
pub fn run(args: &MergeArgs) -> Result<(), CliError> {
    let mut parts = Vec::new();
    for p in &args.parts {
        let (text, h) = read(p)?;
        parts.push((p.clone(), text, h));
    }
    let order = check_parts(&parts)?;
    let first = parts[0].2.clone();
    match first.kind.as_str() {
        FUZZ_KIND => merge_fuzz(args, &parts, &order, &first),
        MONTE_CARLO_KIND => merge_monte_carlo(args, &parts, &order, &first),
        other => Err(CliError::input(
            "merge",
            format!("unknown kind {other:?} of partial result"),
        )),
    }
}

fn merge_fuzz(
    args: &MergeArgs,
    parts: &[(PathBuf, String, PartHeader)],
    order: &[usize],
    first: &PartHeader,
) -> Result<(), CliError> {
    let Command::Fuzz(fa) = parse_command("fuzz", &first.argv)? else {
        unreachable!("parsed as fuzz")
    };
    let Some(Prepared {
        setup,
        claims,
        budget,
    }) = super::fuzz::prepare(&fa)?
    else {
        return Err(CliError::input(
            "merge",
            "the parts' platform has nothing to fuzz",
        ));
    };
    let partials: Vec<FuzzPartial> = order
        .iter()
        .map(|&i| serde_json::from_str(&parts[i].1).map_err(malformed))
        .collect::<Result<_, _>>()?;
    let target = plan(args)?;
    // The adversarial phase and shrinking run here, per claim: seconds each on a terminal.
    let bar = super::progress::bar(claims.len() as u64, "claims");
    let mut reports = Vec::with_capacity(claims.len());
    for (j, c) in claims.iter().enumerate() {
        let mut phase = RandomPhase::default();
        for p in &partials {
            let cp = p
                .claims
                .get(j)
                .filter(|cp| cp.claim == c.id)
                .ok_or_else(|| {
                    CliError::input(
                        "merge",
                        format!("shard {} lacks claim {}", p.header.shard, c.id),
                    )
                })?;
            phase.merge(cp.phase.clone());
        }
        let r = fuzz::finish_claim(
            c,
            &setup,
            &budget,
            fa.seed,
            fa.negative_controls,
            phase,
            Instant::now(),
        )
        .map_err(|e| CliError::input("fuzz", e.to_string()))?;
        reports.push(r);
        bar.inc(1);
    }
    bar.finish_and_clear();
    target.write(&(super::fuzz::json_text(&fa, reports)? + "\n"))
}

fn merge_monte_carlo(
    args: &MergeArgs,
    parts: &[(PathBuf, String, PartHeader)],
    order: &[usize],
    first: &PartHeader,
) -> Result<(), CliError> {
    let Command::Simulate(sa) = parse_command("simulate", &first.argv)? else {
        unreachable!("parsed as simulate")
    };
    let sc = super::simulate::scenario_from_args(&sa)?;
    let sim = Simulator::new(&sc)?;
    let sampler = monte_carlo::Sampler {
        samples: sa.monte_carlo.unwrap_or(0),
        seed: sa.seed.unwrap_or(7),
        max_angle_deg: sa.max_angle,
        radius: sa.radius,
    };
    let mut samples: Vec<Sample> = Vec::with_capacity(sampler.samples);
    for &i in order {
        let p: MonteCarloPartial = serde_json::from_str(&parts[i].1).map_err(malformed)?;
        for row in &p.rows {
            samples.push(monte_carlo::parse_sample_row(row).ok_or_else(|| {
                CliError::input(
                    "merge",
                    format!("{}: bad sample row {row:?}", parts[i].0.display()),
                )
            })?);
        }
    }
    samples.sort_by_key(|s| s.index);
    if samples.len() != sampler.samples || samples.iter().enumerate().any(|(i, s)| s.index != i) {
        return Err(CliError::input(
            "merge",
            format!(
                "the parts do not hold samples 0..{} exactly once",
                sampler.samples
            ),
        ));
    }
    let mut fold = monte_carlo::Fold::new(&sampler);
    for s in &samples {
        fold.add(s);
    }
    let target = plan(args)?;
    let campaign = fold.finish(&sim, &sampler);
    if let Some(dir) = &args.out {
        monte_carlo::write_all(dir, &samples, &campaign, Figures::Draw)?;
    }
    // As before the shared output: no trailing newline (the bytes of `merge` are pinned).
    target.write(&serde_json::to_string_pretty(&campaign.report).expect("serialises"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cli(line: &[&str]) -> Result<(), CliError> {
        let mut full = vec!["hoverproof"];
        full.extend_from_slice(line);
        super::super::run(&Cli::try_parse_from(full).expect("parses"))
    }

    #[test]
    fn shard_option_is_validated() {
        for bad in ["4/4", "1/0", "a/2", "3", "-1/2"] {
            let shard = format!("--shard={bad}");
            let e = Cli::try_parse_from(["hoverproof", "fuzz", "--json", &shard]).unwrap_err();
            let line = super::super::usage_error_line(&e);
            assert!(
                line.contains("--shard") && !line.contains('\n'),
                "{bad}: {line}"
            );
        }
        assert_eq!(Shard::parse("3/4"), Ok(Shard { index: 3, count: 4 }));
    }

    fn fuzz_args(extra: &[&str]) -> FuzzArgs {
        let mut line = vec![
            "hoverproof",
            "fuzz",
            "--samples",
            "300",
            "--local-starts",
            "1",
            "--local-iters",
            "15",
            "--json",
        ];
        line.extend_from_slice(extra);
        match Cli::try_parse_from(line).unwrap().command {
            Command::Fuzz(a) => a,
            _ => unreachable!(),
        }
    }

    /// 300 samples = 3 chunks of 128: with 4 shards one shard is empty, one holds the short chunk.
    #[test]
    fn four_fuzz_shards_merge_to_the_single_machine_json() {
        let dir = tempfile::tempdir().unwrap();
        let single = fuzz_args(&["--seed", "5"]);
        let Some(p) = super::super::fuzz::prepare(&single).unwrap() else {
            panic!()
        };
        let reports: Vec<_> = p
            .claims
            .iter()
            .map(|c| fuzz::engine::run_claim(c, &p.setup, &p.budget, single.seed, false).unwrap())
            .collect();
        let expected = super::super::fuzz::json_text(&single, reports).unwrap() + "\n";
        let mut parts = Vec::new();
        for k in [2, 0, 3, 1] {
            let a = fuzz_args(&["--seed", "5", "--shard", &format!("{k}/4")]);
            let text = fuzz_partial(&a, a.shard.unwrap(), &p.setup, &p.claims, &p.budget).unwrap();
            let path = dir.path().join(format!("part{k}.json"));
            std::fs::write(&path, text).unwrap();
            parts.push(path.display().to_string());
        }
        let out = dir.path().join("merged.json");
        let mut line = vec!["merge"];
        line.extend(parts.iter().map(String::as_str));
        line.extend(["--json", out.to_str().unwrap()]);
        cli(&line).unwrap();
        assert!(
            std::fs::read_to_string(&out).unwrap() == expected,
            "merged JSON differs"
        );

        // A missing shard, a duplicate, and a mismatched seed are refused in one line.
        let e = cli(&[
            "merge",
            &parts[0],
            &parts[1],
            &parts[2],
            "--json",
            out.to_str().unwrap(),
        ])
        .unwrap_err();
        assert!(e.to_string().contains("missing shard(s) 1/4"), "{e}");
        let e = cli(&[
            "merge",
            &parts[0],
            &parts[0],
            &parts[1],
            &parts[2],
            &parts[3],
            "--json",
            out.to_str().unwrap(),
        ])
        .unwrap_err();
        assert!(e.to_string().contains("given twice"), "{e}");
        let other = fuzz_args(&["--seed", "6", "--shard", "1/4"]);
        let text =
            fuzz_partial(&other, other.shard.unwrap(), &p.setup, &p.claims, &p.budget).unwrap();
        let odd = dir.path().join("odd.json");
        std::fs::write(&odd, text).unwrap();
        let e = cli(&[
            "merge",
            &parts[0],
            odd.to_str().unwrap(),
            &parts[2],
            &parts[3],
            "--json",
            out.to_str().unwrap(),
        ])
        .unwrap_err();
        assert!(e.to_string().contains("differ in seed"), "{e}");
    }

    /// 2100 samples = 3 chunks of 1024: 4 shards, one empty; the merged monte_carlo.json and
    /// samples.csv equal the single-machine ones byte for byte.
    #[test]
    fn four_monte_carlo_shards_merge_to_the_single_machine_files() {
        let dir = tempfile::tempdir().unwrap();
        let base = [
            "simulate",
            "--monte-carlo",
            "2100",
            "--duration",
            "0.02",
            "--seed",
            "3",
            "--radius",
            "1.5",
        ];
        let single = dir.path().join("single");
        let mut line = base.to_vec();
        line.extend(["--out", single.to_str().unwrap()]);
        cli(&line).unwrap();
        let mut parts = Vec::new();
        for k in 0..4 {
            let d = dir.path().join(format!("s{k}"));
            let shard = format!("{k}/4");
            let mut line = base.to_vec();
            line.extend(["--out", d.to_str().unwrap(), "--shard", &shard]);
            cli(&line).unwrap();
            parts.push(
                d.join(format!("partial-{k}-of-4.json"))
                    .display()
                    .to_string(),
            );
        }
        let merged = dir.path().join("merged");
        let out = dir.path().join("merged.json");
        let mut line = vec!["merge"];
        line.extend(parts.iter().rev().map(String::as_str));
        line.extend([
            "--json",
            out.to_str().unwrap(),
            "--out",
            merged.to_str().unwrap(),
        ]);
        cli(&line).unwrap();
        let read = |p: PathBuf| std::fs::read(p).unwrap();
        assert!(read(out.clone()) == read(single.join("monte_carlo.json")));
        for f in [
            "monte_carlo.json",
            "samples.csv",
            "region_of_attraction.csv",
            "region_of_attraction.svg",
        ] {
            assert!(read(merged.join(f)) == read(single.join(f)), "{f} differs");
        }
        // A fuzz part and a Monte-Carlo part are not one campaign.
        let fa = fuzz_args(&["--claim", "(6.23)", "--shard", "0/1"]);
        let Some(p) = super::super::fuzz::prepare(&fa).unwrap() else {
            panic!()
        };
        let fz = dir.path().join("fz.json");
        std::fs::write(
            &fz,
            fuzz_partial(&fa, fa.shard.unwrap(), &p.setup, &p.claims, &p.budget).unwrap(),
        )
        .unwrap();
        let e = cli(&[
            "merge",
            &parts[0],
            fz.to_str().unwrap(),
            "--json",
            out.to_str().unwrap(),
        ])
        .unwrap_err();
        assert!(e.to_string().contains("differ in kind"), "{e}");
    }
}
