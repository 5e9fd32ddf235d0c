//! `hoverproof simulate`: fly a scenario (the manoeuvres of Sec. 7.3 are built in) and write its
//! log (log.csv), summary (summary.json) and figures (SVG) into a directory; or, with
//! `--monte-carlo N`, fly N seeded initial conditions and estimate a region of attraction.
//!
//! The simulation itself is `model::simulation`; this module only validates the command line,
//! writes files and draws.

pub mod figures;
pub mod monte_carlo;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use model::simulation::{Scenario, Simulator, Summary};
use model::{AttitudeLaw, Gains};

use crate::cmd::CliError;

/// Arguments of `hoverproof simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// A built-in manoeuvre (7.3.1, 7.3.2, 7.3.3) or a scenario TOML file (see examples/scenarios/);
    /// default 7.3.1 (7.3.3 with --monte-carlo).
    #[arg(long, value_name = "NAME|FILE")]
    pub scenario: Option<String>,
    /// Platform TOML file, replacing the scenario's platform.
    #[arg(long, value_name = "FILE")]
    pub platform: Option<PathBuf>,
    /// Gains kp,kv,kR,kw, replacing the scenario's.
    #[arg(long, value_name = "KP,KV,KR,KW")]
    pub gains: Option<String>,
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
    /// Print the summary as JSON instead of text.
    #[arg(long)]
    pub json: bool,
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
    /// Monte Carlo: fly only shard K of N (0 <= K < N: every N-th chunk of samples, from K) and write
    /// its partial result, DIR/partial-K-of-N.json, for `hoverproof merge`.
    #[arg(long, value_name = "K/N", value_parser = fuzz::Shard::parse, requires = "monte_carlo")]
    pub shard: Option<fuzz::Shard>,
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
    let mut sc = match Scenario::builtin(name) {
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
    if let Some(p) = &args.platform {
        sc.platform = p.display().to_string();
        sc.base_dir = None;
    }
    if let Some(g) = &args.gains {
        sc.gains = Gains::parse_csv(g)?;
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

fn create_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| CliError::Io {
        path: dir.display().to_string(),
        message: e.to_string(),
    })
}

/// What `run.json` records next to a run's outputs: enough to fly it again.
#[derive(Debug, serde::Serialize)]
pub struct RunRecord<'a> {
    /// Tool version and git revision.
    pub tool: crate::report::ToolInfo,
    /// The scenario as flown (every field, defaults included; seeds in `noise`).
    pub scenario: &'a Scenario,
}

fn run_single(args: &SimulateArgs, sc: Scenario) -> Result<(), CliError> {
    let simulator = Simulator::new(&sc)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&sc.name));
    // Before the run, so that an unwritable --out fails at once.
    create_dir(&dir)?;
    let sim = simulator.run();
    let io_err = |path: &Path, e: std::io::Error| CliError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let record = RunRecord {
        tool: crate::report::ToolInfo::current(),
        scenario: &sc,
    };
    let path = dir.join("run.json");
    let text = serde_json::to_string_pretty(&record).expect("a scenario serialises");
    std::fs::write(&path, text).map_err(|e| io_err(&path, e))?;
    let path = dir.join("log.csv");
    let file = std::fs::File::create(&path).map_err(|e| io_err(&path, e))?;
    sim.write_csv(std::io::BufWriter::new(file))
        .map_err(|e| io_err(&path, e))?;
    let json = serde_json::to_string_pretty(&sim.summary).expect("a summary serialises");
    let path = dir.join("summary.json");
    std::fs::write(&path, &json).map_err(|e| io_err(&path, e))?;
    let figures = if args.no_figures {
        Vec::new()
    } else {
        figures::write_figures(&sim, &dir, &variant(&sc))?
    };
    if args.json {
        println!("{json}");
    } else {
        print!("{}", render_summary(&sim.summary));
        println!(
            "wrote {} (run.json, log.csv, summary.json, {} figures)",
            dir.display(),
            figures.len()
        );
    }
    Ok(())
}

/// The summary as a few lines of text.
pub fn render_summary(s: &Summary) -> String {
    let f = &s.final_errors;
    let mut out = format!(
        "scenario {} · controller {:?} · noise {} · saturation {}\n",
        s.scenario, s.controller, s.noise, s.saturation
    );
    out += &format!(
        "  Ψ(0) = {:.6}; max Ψ = {:.6} at t = {:.3} s\n",
        s.psi_initial, s.max_psi.value, s.max_psi.t
    );
    for a in &s.time_psi_above {
        out += &format!("  time with Ψ > {}: {:.3} s\n", a.threshold, a.seconds);
    }
    out += &format!(
        "  max ‖ω‖ = {:.4} rad/s at {:.3} s; max ‖e_p‖ = {:.4} m at {:.3} s; settling (2 % of peak ‖e_p‖): {}\n",
        s.max_angular_speed.value,
        s.max_angular_speed.t,
        s.max_position_error.value,
        s.max_position_error.t,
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
    out += &format!(
        "  max ‖spurious force‖ = {:.4} N, ∫ = {:.4} N s; max ‖ω_d‖ = {:.4} rad/s; f̂_r·R_r e1 ∈ [{:.4}, {:.4}]\n",
        s.max_spurious_force.value,
        s.spurious_force_integral,
        s.max_desired_angular_speed.value,
        s.heading_projection_min.value,
        s.heading_projection_max.value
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
    out
}

fn run_monte_carlo(args: &SimulateArgs, sc: Scenario, n: usize) -> Result<(), CliError> {
    if n == 0 {
        return Err(CliError::input("--monte-carlo", "must be at least 1"));
    }
    let sim = Simulator::new(&sc)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join("monte-carlo"));
    // Before the campaign, so that an unwritable --out fails at once.
    create_dir(&dir)?;
    let sampler = monte_carlo::Sampler {
        samples: n,
        seed: args.seed.unwrap_or(7),
        max_angle_deg: args.max_angle,
        radius: args.radius,
    };
    let target = if std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let progress = ProgressBar::with_draw_target(Some(n as u64), target);
    progress.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs · {elapsed} · eta {eta}")
            .expect("valid template"),
    );
    if let Some(shard) = args.shard {
        let path =
            crate::cmd::merge::monte_carlo_partial(args, &sim, &sampler, shard, &dir, &progress)?;
        progress.finish_and_clear();
        println!("wrote {}", path.display());
        return Ok(());
    }
    let report = monte_carlo::run_and_write(&dir, &sim, &sampler, &progress)?;
    progress.finish_and_clear();
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).expect("serialises")
        );
    } else {
        println!(
            "Monte Carlo on {} ({} s, controller {:?}): {} samples, seed {}, angle ≤ {}°, ‖e_p(0)‖ ≤ {} m",
            sc.name,
            sc.duration,
            sc.controller,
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
            "wrote {} (samples.csv, region_of_attraction.csv, monte_carlo.json, region_of_attraction.svg)",
            dir.display()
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
        let hidden = ProgressBar::hidden();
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
