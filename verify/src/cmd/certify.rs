//! `hoverproof certify`: certified LES at hover and a certified region of attraction (issue 14).
//! With `--out DIR`: the certificate, certified_region.svg ([`figure`]) and the simulation test of
//! the certified set ([`flight`]).

pub mod figure;
pub mod flight;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use bounds::certify::{CertifyFailure, CertifyOptions, certify};
use clap::Args;
use model::Gains;

use super::CliError;

/// Arguments of `hoverproof certify`.
#[derive(Debug, Args)]
pub struct CertifyArgs {
    /// Platform TOML file (default: the thesis quadrotor of Table 7.1).
    #[arg(long, value_name = "FILE")]
    pub platform: Option<PathBuf>,
    /// Gains kp,kv,kR,kw (default: (7.6)).
    #[arg(long, value_name = "KP,KV,KR,KW")]
    pub gains: Option<String>,
    /// Write the certificate here (JSON).
    #[arg(long, value_name = "CERT")]
    pub json: Option<PathBuf>,
    /// Write certificate.json into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// At most this many boxes per level of the branch-and-bound.
    #[arg(long, default_value_t = 4000)]
    pub max_boxes: usize,
    /// λ as a fraction of the linear decay rate of V, in (0, 1).
    #[arg(long, default_value_t = 0.5)]
    pub lambda_fraction: f64,
    /// Samples of {V ≤ c} per tested level of the sampled comparison (same P); 0 = no comparison.
    #[arg(long, default_value_t = 1_000_000, value_name = "N")]
    pub samples: usize,
    /// With --out: Monte-Carlo starts per panel of certified_region.svg (4 panels).
    #[arg(long, default_value_t = 300, value_name = "N")]
    pub mc_samples: usize,
    /// With --out: starts from the certified set flown by the simulation test.
    #[arg(long, default_value_t = 30, value_name = "N")]
    pub flights: usize,
    /// With --out: simulated duration of every Monte-Carlo start and flight [s].
    #[arg(long, default_value_t = 30.0, value_name = "S")]
    pub duration: f64,
    /// With --out: seed of the Monte-Carlo starts and of the flights.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// A progress bar on stderr when it is a terminal, else hidden.
pub fn progress_bar(len: Option<u64>, template: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = match len {
        Some(n) => indicatif::ProgressBar::new(n),
        None => indicatif::ProgressBar::new_spinner(),
    };
    if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
        bar.set_style(style);
    }
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar
}

fn invalid(m: String) -> CliError {
    CliError::Invalid(std::io::Error::new(std::io::ErrorKind::InvalidInput, m))
}

/// Runs the command.
pub fn run(args: &CertifyArgs) -> Result<(), CliError> {
    let platform = match &args.platform {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| invalid(format!("platform: {}: {e}", path.display())))?;
            model::Platform::from_toml(&text).map_err(|e| invalid(e.to_string()))?
        }
        None => model::Platform::thesis_quadrotor(),
    };
    let gains = match &args.gains {
        Some(s) => Gains::parse_csv(s).map_err(|e| invalid(e.to_string()))?,
        None => Gains::THESIS,
    };
    if !(args.lambda_fraction > 0.0 && args.lambda_fraction < 1.0) {
        return Err(CliError::input("--lambda-fraction", "must lie in (0, 1)"));
    }
    if args.max_boxes == 0 {
        return Err(CliError::input("--max-boxes", "must be ≥ 1"));
    }
    if !(args.duration.is_finite() && args.duration > 0.0 && args.duration <= 3600.0) {
        return Err(CliError::input("--duration", "must lie in (0, 3600] s"));
    }
    if args.mc_samples > 1_000_000 {
        return Err(CliError::input("--mc-samples", "must be at most 1000000"));
    }
    if args.samples > 100_000_000 {
        return Err(CliError::input("--samples", "must be at most 100000000"));
    }
    if args.flights > 1_000_000 {
        return Err(CliError::input("--flights", "must be at most 1000000"));
    }
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(|e| CliError::Io {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
    }
    let mut opts = CertifyOptions::default();
    opts.region.max_boxes = args.max_boxes;
    opts.lambda_fraction = args.lambda_fraction;
    opts.sampling = match (opts.sampling.take(), args.samples) {
        (_, 0) => None,
        (Some(mut o), n) => {
            o.samples = n;
            Some(o)
        }
        (None, _) => None,
    };
    // One bar per level of the bisection on c, up to the box budget (a count that does not grow
    // starts a new level: within a level it grows); the callback only reads and
    // writes atomics and the (Sync) bar, so it also serves a parallel branch-and-bound.
    let bar = progress_bar(
        Some(args.max_boxes as u64),
        "certify {msg} [{elapsed_precise}] {wide_bar} {pos}/{len} boxes",
    );
    let (level, last) = (AtomicUsize::new(1), AtomicUsize::new(0));
    bar.set_message("level 1");
    let tick = |n: usize| {
        if n <= last.swap(n, Ordering::Relaxed) {
            let k = level.fetch_add(1, Ordering::Relaxed) + 1;
            bar.set_message(format!("level {k}"));
        }
        bar.set_position(n as u64);
    };
    let result = certify(&platform, &gains, &opts, &tick);
    bar.finish_and_clear();
    match result {
        Err(CertifyFailure::NotHoverable) => {
            println!("not certified: {}", CertifyFailure::NotHoverable);
            Ok(())
        }
        Err(e) => {
            println!("not certified: {e}");
            Ok(())
        }
        Ok(c) => {
            let s = &c.summary;
            println!(
                "certified: local exponential stability of hover — the exact equilibrium exists and is unique in a box of half-width {:.1e} at {:.1e} from x = 0 (Krawczyk), and AᵀP + PA ≺ 0 is proved on the interval Jacobian over that box (margin {:.3e})",
                s.equilibrium_radius, s.equilibrium_offset, s.les_margin
            );
            println!(
                "certified region of attraction {{V ≤ c}}, V = xᵀPx, c = {:.6e}, in which V̇ ≤ −λV with λ = {:.4e} /s (states decay at least like e^(−{:.4e} t)) down to V = {:.1e}",
                s.c,
                s.lambda,
                s.state_decay_rate,
                s.inner_radius * s.inner_radius
            );
            println!(
                "  largest attitude error at rest (at the hover position): {:.4} deg",
                s.attitude_error_deg
            );
            println!(
                "  largest position error at rest (level attitude):        {:.4e} m",
                s.position_error_m
            );
            println!(
                "  largest speed at hover:                                 {:.4e} m/s",
                s.speed_m_s
            );
            println!(
                "  largest angular rate at hover:                          {:.4e} rad/s",
                s.rate_rad_s
            );
            println!(
                "  partition: {} boxes ({} examined at the final level); P: {}",
                s.boxes, s.boxes_examined, s.p_choice
            );
            if let Some(line) = s.comparison_line() {
                println!("  {line}");
            }
            let json = c.certificate.to_json();
            let mut targets: Vec<PathBuf> = args.json.iter().cloned().collect();
            if let Some(dir) = &args.out {
                targets.push(dir.join("certificate.json"));
            }
            for t in targets {
                crate::cmd::output::write_atomic(&t, json.as_bytes())?;
                println!("certificate: {}", t.display());
            }
            if let Some(dir) = &args.out {
                let platform_arg = match &args.platform {
                    Some(p) => p.display().to_string(),
                    None => "thesis".to_string(),
                };
                simulate_and_draw(args, &c.certificate, &platform_arg, dir)?;
            }
            Ok(())
        }
    }
}

/// The simulation test of the certified set and certified_region.svg, printed.
fn simulate_and_draw(
    args: &CertifyArgs,
    cert: &bounds::certify::certificate::Certificate,
    platform: &str,
    dir: &Path,
) -> Result<(), CliError> {
    let set = flight::CertifiedSet::from_certificate(cert).map_err(invalid)?;
    let sim =
        model::simulation::Simulator::new(&flight::hover_scenario(&set, platform, args.duration))?;
    // On a platform whose simulator picks another hover direction (dim ker F2 ≥ 2, Sec. 4.2) the
    // simulator does not fly the certified loop: nothing to compare, said so.
    if let Err(why) = set.matches(&sim) {
        println!("simulation test and figure skipped: {why}");
        return Ok(());
    }
    let bar = progress_bar(
        Some((args.flights + 4 * args.mc_samples) as u64),
        "simulate [{elapsed_precise}] {wide_bar} {pos}/{len} runs",
    );
    let report = flight::fly(&sim, &set, args.flights, args.seed).map_err(invalid)?;
    bar.inc(args.flights as u64);
    let panels = figure::panels(&sim, &set, args.mc_samples, args.seed, &bar);
    bar.finish_and_clear();
    let failures = report.failures();
    let worst_step = report
        .flights
        .iter()
        .map(|f| f.largest_step_ratio)
        .fold(0.0f64, f64::max);
    let worst_end = report
        .flights
        .iter()
        .map(|f| f.v_final_ratio)
        .fold(0.0f64, f64::max);
    if failures.is_empty() {
        println!(
            "simulation test: {} starts of {{V ≤ c}} (a third on V = c) flown {} s by the simulator: all converge, V never rises (largest step ratio {:.9}), V(T)/V(0) ≤ {:.3e}",
            report.flights.len(),
            args.duration,
            worst_step,
            worst_end
        );
    } else {
        println!(
            "simulation test FAILS for {} of {} starts: {}",
            failures.len(),
            report.flights.len(),
            failures[0]
        );
    }
    let path = dir.join(figure::FILE);
    figure::write(&path, &set, &panels, args.duration)?;
    for p in &panels {
        let (n, conv, inside, inside_conv) = p.counts();
        println!(
            "  {:?}{}: {conv}/{n} Monte-Carlo starts converge; {inside_conv}/{inside} inside the certified set",
            p.slice,
            if p.zoomed { " (zoomed)" } else { "" }
        );
    }
    println!("figure: {}", path.display());
    Ok(())
}
