//! `hoverproof simulate`: fly a scenario (the manoeuvres of Sec. 7.3 are built in) and write its
//! log (log.csv), summary (summary.json) and figures (SVG) into a directory; or, with
//! `--monte-carlo N`, fly N seeded initial conditions and estimate a region of attraction.
//!
//! The simulation itself is `model::simulation`; this module only validates the command line,
//! writes files and draws.

pub mod figures;
pub mod monte_carlo;

use std::path::{Path, PathBuf};

use model::AttitudeLaw;
use model::simulation::{Scenario, Simulator, Summary};

use self::figures::{Figures, Numbering};
use crate::cmd::CliError;
use crate::cmd::args::{GainsArg, JsonArg, PlatformArg, is_stdout};
use crate::cmd::output::{Outputs, Target, write_atomic, write_atomic_with};

/// Arguments of `hoverproof simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// A built-in manoeuvre (7.3.1, 7.3.2, 7.3.3) or a scenario TOML file (see examples/scenarios/);
    /// default 7.3.1 (7.3.3 with --monte-carlo).
    #[arg(long, value_name = "NAME|FILE")]
    pub scenario: Option<String>,
    /// The platform, replacing the scenario's.
    #[command(flatten)]
    pub platform: PlatformArg,
    /// The gains, replacing the scenario's.
    #[command(flatten)]
    pub gains: GainsArg,
    /// The attitude law: thesis (5.10) or lee (5.24).
    #[arg(long, value_enum)]
    pub controller: Option<Law>,
    /// Add the Ornstein–Uhlenbeck input noise of Sec. 7.2.
    #[arg(long)]
    pub noise: bool,
    /// Seed of the noise (with --noise) or of the Monte-Carlo sampler.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Turn the per-rotor thrust saturation off.
    #[arg(long)]
    pub no_saturation: bool,
    /// Simulated time [s], replacing the scenario's.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Output directory (default out/<scenario>, or out/monte-carlo).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Skip the figures.
    #[arg(long)]
    pub no_figures: bool,
    /// The summary (or the Monte-Carlo report) as JSON.
    #[command(flatten)]
    pub json: JsonArg,
    /// Fly N seeded random initial conditions instead (default base scenario: 7.3.3's hover at the
    /// origin, 30 s).
    #[arg(long, value_name = "N")]
    pub monte_carlo: Option<usize>,
    /// Monte Carlo: largest initial attitude error angle [deg].
    #[arg(long, default_value_t = 180.0, requires = "monte_carlo")]
    pub max_angle: f64,
    /// Monte Carlo: radius of the ball of initial positions around p_r [m].
    #[arg(long, default_value_t = 10.0, requires = "monte_carlo")]
    pub radius: f64,
    /// Stop rotor ROTOR (1-based) at time T [s]: its thrust is zero from then on. Without --scenario the
    /// run is a 20 s hover at the origin (`failure_hover`).
    #[arg(long, value_name = "ROTOR@T", conflicts_with = "monte_carlo")]
    pub fail: Option<String>,
    /// With --fail: rebuild the controller for the remaining rotors DELAY seconds after the failure
    /// (refused, and reported, when they are not statically hoverable).
    #[arg(long, value_name = "DELAY", requires = "fail")]
    pub reconfigure: Option<f64>,
    /// Monte Carlo: fly only shard K of N (0 <= K < N: every N-th chunk of samples, from K) and write
    /// its partial result, DIR/partial-K-of-N.json, for `hoverproof merge`.
    #[arg(long, value_name = "K/N", value_parser = fuzz::Shard::parse, requires = "monte_carlo")]
    pub shard: Option<fuzz::Shard>,
}

/// The hover flown by `--fail` without `--scenario` \[s\]: long enough for the thesis gains (7.6) to
/// bring a 2.5–3 kg multirotor back within 5 cm (≈ 8 s after a failure at 2 s).
pub const FAILURE_HOVER_DURATION: f64 = 20.0;

/// `--fail ROTOR@T` and `--reconfigure DELAY`, validated against the scenario's platform.
pub fn failure_from_args(
    args: &SimulateArgs,
    sc: &Scenario,
) -> Result<Option<model::simulation::FailureSpec>, CliError> {
    let Some(text) = &args.fail else {
        return Ok(None);
    };
    let bad = |rule: String| CliError::input("--fail", rule);
    let (rotor, time) = text
        .split_once('@')
        .ok_or_else(|| bad(format!("must be ROTOR@T, e.g. 3@2, got {text:?}")))?;
    let rotor: usize = rotor
        .trim()
        .parse()
        .map_err(|_| bad(format!("ROTOR must be a rotor index, got {rotor:?}")))?;
    let time: f64 = time
        .trim()
        .parse()
        .map_err(|_| bad(format!("T must be a number of seconds, got {time:?}")))?;
    let n = sc.load_platform()?.n();
    if rotor == 0 || rotor > n {
        return Err(bad(format!(
            "ROTOR must be in 1..={n} (the platform has {n} rotors), got {rotor}"
        )));
    }
    if !(time.is_finite() && time >= 0.0 && time <= sc.duration) {
        return Err(bad(format!(
            "T must be finite, >= 0 and at most the duration {} s, got {time}",
            sc.duration
        )));
    }
    if let Some(d) = args.reconfigure
        && !(d.is_finite() && d >= 0.0)
    {
        return Err(CliError::input(
            "--reconfigure",
            format!("DELAY must be finite and >= 0, got {d}"),
        ));
    }
    Ok(Some(model::simulation::FailureSpec {
        rotor,
        time,
        reconfigure_delay: args.reconfigure,
    }))
}

/// The attitude law on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Law {
    Thesis,
    Lee,
}

/// Runs `hoverproof simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    let scenario = scenario_from_args(args)?;
    match args.monte_carlo {
        Some(n) => run_monte_carlo(args, scenario, n),
        None => run_single(args, scenario),
    }
}

/// The scenario the arguments describe (validated).
pub fn scenario_from_args(args: &SimulateArgs) -> Result<Scenario, CliError> {
    let monte_carlo = args.monte_carlo.is_some();
    let name = args
        .scenario
        .as_deref()
        .unwrap_or(if monte_carlo { "7.3.3" } else { "7.3.1" });
    let failure_hover = args.fail.is_some() && args.scenario.is_none();
    let mut sc = match Scenario::builtin(name) {
        _ if failure_hover => {
            let mut s = Scenario::hover(FAILURE_HOVER_DURATION);
            s.name = "failure_hover".into();
            s
        }
        Some(s) => s,
        None => {
            let path = Path::new(name);
            if !path.exists() {
                return Err(CliError::input(
                    "--scenario",
                    format!(
                        "{name:?} is neither a built-in manoeuvre (7.3.1, 7.3.2, 7.3.3) nor an existing file"
                    ),
                ));
            }
            Scenario::from_file(path)?
        }
    };
    if monte_carlo && args.duration.is_none() {
        sc.duration = 30.0;
    }
    if let Some(p) = &args.platform.platform {
        sc.platform = p.display().to_string();
        sc.base_dir = None;
    }
    if let Some(g) = args.gains.given()? {
        sc.gains = g;
    }
    if let Some(law) = args.controller {
        sc.controller = match law {
            Law::Thesis => AttitudeLaw::Thesis,
            Law::Lee => AttitudeLaw::Lee,
        };
    }
    if args.noise {
        sc.noise.enabled = true;
    }
    if let Some(seed) = args.seed {
        // A seed nothing reads is refused rather than ignored (issue 18): it would suggest a
        // randomised run where the run is deterministic.
        if !monte_carlo && !sc.noise.enabled {
            return Err(CliError::input(
                "--seed",
                "seeds the input noise or the Monte-Carlo sampler: give --noise or --monte-carlo (this run has no randomness)",
            ));
        }
        sc.noise.seed = seed;
    }
    if args.no_saturation {
        sc.saturation = false;
    }
    if let Some(d) = args.duration {
        sc.duration = d;
    }
    if monte_carlo {
        if !(args.max_angle.is_finite() && (0.0..=180.0).contains(&args.max_angle)) {
            return Err(CliError::input(
                "--max-angle",
                format!("must be in [0, 180], got {}", args.max_angle),
            ));
        }
        if !(args.radius.is_finite() && args.radius >= 0.0) {
            return Err(CliError::input(
                "--radius",
                format!("must be finite and >= 0, got {}", args.radius),
            ));
        }
    }
    sc.validate()?;
    Ok(sc)
}

/// A short tag for titles when the run is not the thesis set-up.
fn variant(sc: &Scenario) -> String {
    let mut v = Vec::new();
    if sc.controller == AttitudeLaw::Lee {
        v.push("Lee law (5.24)".to_string());
    }
    if sc.noise.enabled {
        v.push(format!("noise, seed {}", sc.noise.seed));
    }
    if !sc.saturation {
        v.push("no saturation".into());
    }
    v.join(", ")
}

/// True when the run is one of the thesis's manoeuvres as printed (the built-in scenario of that
/// name on the thesis platform, with its gains, initial state and reference): only those carry the
/// thesis's figure numbers (issue 18: `--platform other.toml` was titled "Fig. 7.6 … quadrotor").
/// The law, noise, saturation and duration may differ: they are named in the title as a variant.
pub fn is_thesis_run(sc: &Scenario) -> bool {
    Scenario::builtin(&sc.name).is_some_and(|b| {
        b.platform == sc.platform
            && sc.base_dir.is_none()
            && b.gains == sc.gains
            && b.initial == sc.initial
            && b.reference == sc.reference
    })
}

/// Before the work: the platform of a scenario must be one the controller of Ch. 5 can fly. A
/// platform outside the class (no hover direction) is a result, not an error (README): say so.
fn outside_class(sc: &Scenario) -> Result<Option<String>, CliError> {
    let platform = sc.load_platform()?;
    let alloc = model::allocation::Allocation::new(&platform);
    Ok(model::controller::HoverDirection::default_for(&alloc)
        .is_none()
        .then(|| {
            format!(
                "not flown: platform {} is outside the thesis's class — it admits no hover direction b̂ ∈ ker F2 with F1 b̂ ≠ 0 (Prop 4.2), so the controller of Ch. 5 is not defined for it (see `hoverproof classify`)",
                super::output::escape_controls(&platform.name)
            )
        }))
}

/// What `run.json` records next to a run's outputs: enough to fly it again.
#[derive(Debug, serde::Serialize)]
pub struct RunRecord<'a> {
    /// Tool version and git revision.
    pub tool: crate::report::ToolInfo,
    /// The scenario as flown (every field, defaults included; seeds in `noise`).
    pub scenario: &'a Scenario,
    /// `--fail` / `--reconfigure`, if given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<model::simulation::FailureSpec>,
}

/// The output directory (`--out`, else `default_dir`), the `--json` target and the files the run
/// writes into the directory (`files(dir)`), planned together (cmd::output) so that a bad or
/// repeated path — `--json` naming one of the run's own files, figures included — fails before
/// any work.
fn plan_outputs(
    args: &SimulateArgs,
    default_dir: &Path,
    files: impl Fn(&Path) -> Vec<PathBuf>,
) -> Result<(PathBuf, Option<Target>), CliError> {
    let mut outputs = Outputs::new();
    let dir = outputs.plan_dir("--out", args.out.as_deref().unwrap_or(default_dir))?;
    let json = args.json.plan(&mut outputs)?;
    for f in files(&dir) {
        outputs.plan("--out", &f)?;
    }
    Ok((dir, json))
}

/// Whether `--no-figures` was given.
fn figures_wanted(args: &SimulateArgs) -> Figures {
    if args.no_figures {
        Figures::Skip
    } else {
        Figures::Draw
    }
}

fn numbering(sc: &Scenario) -> Numbering {
    if is_thesis_run(sc) {
        Numbering::Thesis
    } else {
        Numbering::Own
    }
}

fn run_single(args: &SimulateArgs, sc: Scenario) -> Result<(), CliError> {
    // The log is kept in memory: refuse, naming the limit, what would not fit (issue 18).
    sc.validate_logged()?;
    if let Some(message) = outside_class(&sc)? {
        println!("{message}");
        return Ok(());
    }
    let failure = failure_from_args(args, &sc)?;
    let simulator = match failure {
        Some(spec) => Simulator::new(&sc)?.with_failure(spec)?,
        None => Simulator::new(&sc)?,
    };
    // Before the run, so that an unwritable --out fails at once; every file is written atomically.
    let figures = figures_wanted(args);
    let (dir, json_target) = plan_outputs(args, &Path::new("out").join(&sc.name), |dir| {
        let mut files: Vec<PathBuf> = ["run.json", "log.csv", "summary.json"]
            .iter()
            .map(|f| dir.join(f))
            .collect();
        if figures == Figures::Draw {
            files.extend(figures::planned_files(
                &sc.name,
                numbering(&sc),
                failure.is_some(),
                dir,
            ));
        }
        files
    })?;
    let sim = simulator.run();
    let record = RunRecord {
        tool: crate::report::ToolInfo::current(),
        scenario: &sc,
        failure,
    };
    let text = serde_json::to_string_pretty(&record).expect("a scenario serialises");
    write_atomic(&dir.join("run.json"), text.as_bytes())?;
    write_atomic_with(&dir.join("log.csv"), |w| sim.write_csv(w))?;
    let json = serde_json::to_string_pretty(&sim.summary).expect("a summary serialises");
    write_atomic(&dir.join("summary.json"), json.as_bytes())?;
    let figures = match figures {
        Figures::Skip => Vec::new(),
        Figures::Draw => {
            let mut written = figures::write_figures(&sim, &dir, &variant(&sc), numbering(&sc))?;
            written.extend(figures::write_failure_figures(&sim, &dir)?);
            written
        }
    };
    if let Some(target) = &json_target {
        target.write(&format!("{json}\n"))?;
    }
    if !is_stdout(&json_target) {
        print!("{}", render_summary(&sim.summary));
        println!(
            "wrote {} (run.json, log.csv, summary.json, {} figures)",
            dir.display(),
            figures.len()
        );
    }
    Ok(())
}

/// A number, or "none" for a non-finite one (a max over an empty set is not −inf: issue 18).
fn finite_or_none(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        "none".into()
    }
}

/// "value unit at t = … s", or "none (no instant counted)" for a peak over an empty set (every
/// instant degenerate, for ω_d).
fn peak(p: &model::simulation::Peak, decimals: usize, unit: &str) -> String {
    if p.value.is_finite() {
        format!("{:.decimals$}{unit} at t = {:.3} s", p.value, p.t)
    } else {
        "none (no instant counted)".into()
    }
}

/// The summary as a few lines of text.
pub fn render_summary(s: &Summary) -> String {
    let f = &s.final_errors;
    let law = match s.controller {
        AttitudeLaw::Thesis => "the thesis's (5.10)",
        AttitudeLaw::Lee => "Lee's (5.24)",
    };
    let mut out = format!(
        "scenario {} · attitude law {law} · input noise {} · saturation {}\n",
        super::output::escape_controls(&s.scenario),
        if s.noise { "on" } else { "off" },
        if s.saturation { "on" } else { "off" }
    );
    out += &format!(
        "  Ψ(0) = {:.6}; max Ψ = {}\n",
        s.psi_initial,
        peak(&s.max_psi, 6, "")
    );
    for a in &s.time_psi_above {
        out += &format!("  time with Ψ > {}: {:.3} s\n", a.threshold, a.seconds);
    }
    out += &format!(
        "  max ‖ω‖ = {}; max ‖e_p‖ = {}; settling (2 % of peak ‖e_p‖): {}\n",
        peak(&s.max_angular_speed, 4, " rad/s"),
        peak(&s.max_position_error, 4, " m"),
        s.settling_time
            .map_or("not settled".into(), |t| format!("{t:.3} s"))
    );
    out += &format!(
        "  final (t = {:.3} s): ‖e_p‖ = {:.3e} m, ‖v‖ = {:.3e} m/s, Ψ = {:.3e}, ‖e_R‖ = {:.3e}, ‖ω‖ = {:.3e} rad/s\n",
        f.t, f.position_error, f.speed, f.psi, f.attitude_error, f.angular_speed
    );
    out += &format!(
        "  saturated {:.3} % of the time",
        100.0 * s.saturated_fraction
    );
    for r in &s.rotors {
        if let Some(until) = r.initially_at_lower_limit_until {
            out += &format!("; rotor {} at its lower limit until {until:.3} s", r.rotor);
        }
    }
    out += "\n";
    let range = if s.heading_projection_min.value.is_finite()
        && s.heading_projection_max.value.is_finite()
    {
        format!(
            "∈ [{:.4}, {:.4}]",
            s.heading_projection_min.value, s.heading_projection_max.value
        )
    } else {
        "none (no instant with f_r ≠ 0)".to_string()
    };
    out += &format!(
        "  max ‖spurious force‖ = {}, ∫ = {} N s; max ‖ω_d‖ = {}; f̂_r·R_r e1 {range}\n",
        peak(&s.max_spurious_force, 4, " N"),
        finite_or_none(s.spurious_force_integral, 4),
        peak(&s.max_desired_angular_speed, 4, " rad/s"),
    );
    let r = &s.region;
    out += &format!(
        "  region 𝒟 (ψ = {}, ω^max = {:.4}, e_p^max = {}): {} ({:.1} % of the time inside)\n",
        r.params.psi,
        r.params.omega_max,
        r.params.ep_max,
        match &r.first_exit {
            None => "inside throughout".to_string(),
            Some(e) => format!("left at t = {:.3} s ({})", e.t, e.violated.join(", ")),
        },
        100.0 * r.fraction_inside
    );
    out += &format!(
        "  V (c1 = {}, c2 = {}): {:.4} → {:.3e}, increased over {} control periods\n",
        s.lyapunov.c1,
        s.lyapunov.c2,
        s.lyapunov.initial,
        s.lyapunov.last,
        s.lyapunov.increasing_steps
    );
    if let Some(t) = s.diverged_at {
        out += &format!("  DIVERGED at t = {t:.3} s\n");
    }
    if let Some(f) = &s.failure {
        out += &render_failure(f);
    }
    out
}

/// The failure part of the summary as text.
fn render_failure(f: &model::simulation::FailureSummary) -> String {
    use model::simulation::failure::ReconfigurationStatus as S;
    let r = &f.reconfiguration;
    let mut out = format!("  rotor {} failed at t = {:.3} s; ", f.rotor, f.time);
    out += &match r.status {
        S::NotRequested => "no reconfiguration (the controller kept its allocation)".to_string(),
        S::Applied => format!(
            "controller reconfigured for the remaining rotors at t = {:.3} s",
            r.time.unwrap_or(f64::NAN)
        ),
        S::RefusedOutOfClass => format!(
            "reconfiguration refused, old allocation kept: {}",
            r.reason.as_deref().unwrap_or("out of class")
        ),
        S::AfterEnd => "reconfiguration scheduled after the end of the run".to_string(),
    };
    let p = &f.reduced_platform;
    out += &format!(
        "\n  remaining {} rotors: rank F2 = {}, dim ker F2 = {}, statically hoverable (Prop 4.2, ℋ margin {}): {}{}\n",
        p.rotors,
        p.rank_f2,
        p.kernel_dim,
        p.margin_fraction,
        if p.statically_hoverable { "yes" } else { "no" },
        p.margin
            .map_or(String::new(), |m| format!(" (margin {m:.4})"))
    );
    out += &format!(
        "  after the failure: max ‖e_p‖ = {:.4} m at {:.3} s, max Ψ = {:.3e} at {:.3} s, max ‖ω‖ = {:.4} rad/s\n",
        f.peak_position_error.value,
        f.peak_position_error.t,
        f.peak_psi.value,
        f.peak_psi.t,
        f.peak_angular_speed.value
    );
    let rec = &f.recovery;
    out += &format!(
        "  hover recovered (‖e_p‖ < {} m and Ψ < {} over the last {} s): {}\n",
        rec.position_tolerance,
        rec.psi_tolerance,
        rec.window,
        match rec.recovery_time {
            Some(t) => format!("yes, {t:.3} s after the failure"),
            None => "no".into(),
        }
    );
    if !f.rotors_saturated.is_empty() {
        let list: Vec<String> = f
            .rotors_saturated
            .iter()
            .map(|r| {
                format!(
                    "{} ({:.1} % low, {:.1} % high)",
                    r.rotor,
                    100.0 * r.at_lower_limit_fraction,
                    100.0 * r.at_upper_limit_fraction
                )
            })
            .collect();
        out += &format!(
            "  rotors saturated after the failure: {}\n",
            list.join(", ")
        );
    }
    out
}

fn run_monte_carlo(args: &SimulateArgs, sc: Scenario, n: usize) -> Result<(), CliError> {
    if n == 0 {
        return Err(CliError::input("--monte-carlo", "must be at least 1"));
    }
    if let Some(message) = outside_class(&sc)? {
        println!("{message}");
        return Ok(());
    }
    let sim = Simulator::new(&sc)?;
    // Before the campaign, so that an unwritable --out fails at once.
    let figures = figures_wanted(args);
    let (dir, json_target) = plan_outputs(args, &Path::new("out").join("monte-carlo"), |dir| {
        let mut files: Vec<PathBuf> = [
            "samples.csv",
            "region_of_attraction.csv",
            "monte_carlo.json",
        ]
        .iter()
        .map(|f| dir.join(f))
        .collect();
        if figures == Figures::Draw {
            files.push(dir.join("region_of_attraction.svg"));
        }
        files
    })?;
    let sampler = monte_carlo::Sampler {
        samples: n,
        seed: args.seed.unwrap_or(7),
        max_angle_deg: args.max_angle,
        radius: args.radius,
    };
    let progress = crate::cmd::progress::bar(n as u64, "runs");
    if let Some(shard) = args.shard {
        let path =
            crate::cmd::merge::monte_carlo_partial(args, &sim, &sampler, shard, &dir, &progress)?;
        progress.finish_and_clear();
        println!("wrote {}", path.display());
        return Ok(());
    }
    let report = monte_carlo::run_and_write(&dir, &sim, &sampler, &progress, figures)?;
    progress.finish_and_clear();
    if let Some(target) = &json_target {
        target.write(&format!(
            "{}\n",
            serde_json::to_string_pretty(&report).expect("serialises")
        ))?;
    }
    if !is_stdout(&json_target) {
        println!(
            "Monte Carlo on {} ({} s, attitude law {}): {} samples, seed {}, angle ≤ {}°, ‖e_p(0)‖ ≤ {} m",
            super::output::escape_controls(&sc.name),
            sc.duration,
            match sc.controller {
                AttitudeLaw::Thesis => "(5.10)",
                AttitudeLaw::Lee => "Lee (5.24)",
            },
            n,
            sampler.seed,
            sampler.max_angle_deg,
            sampler.radius
        );
        println!(
            "  converged {:.1} % (final ‖e_p‖ ≤ {} m, Ψ ≤ {}, ‖ω‖ ≤ {} rad/s)",
            100.0 * report.converged_fraction,
            monte_carlo::CONVERGED_POSITION_ERROR,
            monte_carlo::CONVERGED_PSI,
            monte_carlo::CONVERGED_ANGULAR_SPEED
        );
        for b in report
            .bins
            .iter()
            .filter(|b| b.variable == "psi_initial" && b.count > 0)
        {
            println!(
                "  Ψ(0) ∈ [{:.1}, {:.1}): {}/{} converged",
                b.lo, b.hi, b.converged, b.count
            );
        }
        println!(
            "wrote {} (samples.csv, region_of_attraction.csv, monte_carlo.json{})",
            dir.display(),
            if args.no_figures {
                ""
            } else {
                ", region_of_attraction.svg"
            }
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    fn args(line: &[&str]) -> SimulateArgs {
        let mut full = vec!["hoverproof", "simulate"];
        full.extend_from_slice(line);
        match crate::cmd::Cli::try_parse_from(full).unwrap().command {
            crate::cmd::Command::Simulate(a) => a,
            _ => unreachable!(),
        }
    }

    #[test]
    fn flags_edit_the_scenario() {
        let sc = scenario_from_args(&args(&[
            "--scenario",
            "7.3.2",
            "--controller",
            "lee",
            "--noise",
            "--seed",
            "9",
            "--no-saturation",
        ]))
        .unwrap();
        assert_eq!(sc.name, "7.3.2");
        assert_eq!(sc.controller, AttitudeLaw::Lee);
        assert!(sc.noise.enabled && !sc.saturation);
        assert_eq!(sc.noise.seed, 9);
        assert!(variant(&sc).contains("Lee"));
    }

    #[test]
    fn bad_input_names_the_field() {
        let e = scenario_from_args(&args(&["--scenario", "7.9.9"])).unwrap_err();
        assert!(e.to_string().contains("--scenario"), "{e}");
        assert_eq!(e.exit_code(), 2);
        let e = scenario_from_args(&args(&["--duration=-1"])).unwrap_err();
        assert!(e.to_string().contains("duration"), "{e}");
        let e = scenario_from_args(&args(&["--gains", "1,2,3,0"])).unwrap_err();
        assert!(e.to_string().contains("gains.kw"), "{e}");
        let e =
            scenario_from_args(&args(&["--monte-carlo", "3", "--max-angle", "200"])).unwrap_err();
        assert!(e.to_string().contains("--max-angle"), "{e}");
    }

    #[test]
    fn region_defaults_are_the_bounds_reproduction() {
        let bounds = bounds::AnalysisParams::thesis_reproduction();
        let region = model::simulation::RegionParams::default();
        assert_eq!(region.omega_max, bounds.omega_max);
        assert_eq!(region.ep_max, bounds.ep_max);
    }

    #[test]
    fn monte_carlo_is_deterministic_and_order_independent() {
        let mut sc = Scenario::builtin("7.3.3").unwrap();
        sc.duration = 3.0;
        let sim = Simulator::new(&sc).unwrap();
        let sampler = monte_carlo::Sampler {
            samples: 4,
            seed: 3,
            max_angle_deg: 180.0,
            radius: 2.0,
        };
        let hidden = indicatif::ProgressBar::hidden();
        let campaign = |kept: &mut Vec<monte_carlo::Sample>| {
            monte_carlo::run_campaign(&sim, &sampler, &hidden, |s| {
                kept.push(s.clone());
                Ok::<(), ()>(())
            })
            .unwrap()
        };
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let ra = campaign(&mut a).report;
        campaign(&mut b);
        assert_eq!(
            serde_json::to_string(&a).unwrap(),
            serde_json::to_string(&b).unwrap()
        );
        // Sample 2 drawn alone equals sample 2 of the campaign.
        let (s2, ..) = monte_carlo::initial_state(&sim, &sampler, 2);
        assert_eq!(
            sim.run_from(&s2, |_| {}).initial_position_error,
            a[2].position_error_initial
        );
        assert!(
            a.iter()
                .all(|s| s.position_error_initial <= 2.0 + 1e-12 && s.angle_deg <= 180.0)
        );
        assert_eq!(
            ra.bins
                .iter()
                .filter(|b| b.variable == "psi_initial")
                .map(|b| b.count)
                .sum::<usize>(),
            4
        );
    }

    #[test]
    fn simulate_writes_log_summary_and_figures() {
        let dir = std::env::temp_dir().join(format!("hoverproof-sim-{}", std::process::id()));
        let out = dir.display().to_string();
        run(&args(&[
            "--scenario",
            "7.3.3",
            "--duration",
            "1",
            "--out",
            &out,
        ]))
        .unwrap();
        let csv = std::fs::read_to_string(dir.join("log.csv")).unwrap();
        assert_eq!(
            csv.lines().count(),
            1 + 501,
            "header + one row per 2 ms over 1 s"
        );
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(summary["scenario"], "7.3.3");
        for n in [
            "7_19_position",
            "7_20_velocities",
            "7_21_attitude",
            "7_22_inputs",
            "7_23_spurious_force",
        ] {
            let svg = std::fs::read_to_string(dir.join(format!("fig_{n}.svg"))).unwrap();
            assert!(
                svg.contains("<text") && svg.contains("Fig. 7."),
                "{n} has titled text"
            );
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
