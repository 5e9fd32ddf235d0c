//! `hoverproof gains`: gain admissibility for a platform (default: the thesis quadrotor), gains
//! (default (7.6)) and analysis parameters (default: those that reproduce Sec. 7.2). A thin
//! wrapper over `bounds::report`; validation happens here, at the edge.

use std::path::PathBuf;

use bounds::maps::{c1_map, c2_maps};
use bounds::report::{ReportOptions, report};
use bounds::synthesis::SynthesisConfig;
use bounds::{Analysis, AnalysisParams, PlantConstants, W2Variant};
use model::Gains;

use crate::cmd::CliError;

/// Which Fig. 7.3/7.4-like map to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MapKind {
    C1,
    C2,
}

/// Arguments of `hoverproof gains`.
#[derive(Clone, Debug, clap::Args)]
pub struct GainsArgs {
    /// Platform TOML file (default: the thesis quadrotor of Table 7.1).
    #[arg(long, value_name = "FILE")]
    pub platform: Option<PathBuf>,
    /// Gains kp,kv,kR,kw (default: (7.6)).
    #[arg(long, value_name = "KP,KV,KR,KW")]
    pub gains: Option<String>,
    /// ψ of (6.50), 0 < ψ < 1.
    #[arg(long)]
    pub psi: Option<f64>,
    /// δ of (D.8), 0 ≤ δ < 1.
    #[arg(long)]
    pub delta: Option<f64>,
    /// ω^max of (6.25), > 0.
    #[arg(long = "omega-max")]
    pub omega_max: Option<f64>,
    /// e_p^max of Sec. 6.3.1, > 0.
    #[arg(long = "ep-max")]
    pub ep_max: Option<f64>,
    /// Also solve for the parameters that reproduce Sec. 7.2 and check App. E exactly.
    #[arg(long)]
    pub tune: bool,
    /// Search the gain box for admissible gains.
    #[arg(long)]
    pub synthesize: bool,
    /// Write a map (CSV + SVG) to --out.
    #[arg(long, value_enum, requires = "out")]
    pub map: Option<MapKind>,
    /// Output directory for --map.
    #[arg(long, value_name = "DIR", requires = "map")]
    pub out: Option<PathBuf>,
    /// JSON instead of text: on stdout, or with FILE written to FILE (`-`: stdout).
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub json: Option<PathBuf>,
}

// The one adaptation point to the CLI error type of `crate::cmd`.
fn invalid(message: String) -> CliError {
    CliError::from(anyhow_like(message))
}

fn anyhow_like(message: String) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidInput, message)
}

/// The plant constants of Prop. 6.1, or (Err(message)) why the platform is outside the thesis's
/// class — a result, not an error (README; issue 18: `gains` exited 2 where `classify` exits 0).
fn plant_constants(platform: &model::Platform) -> Result<Result<PlantConstants, String>, CliError> {
    let alloc = model::allocation::Allocation::new(platform);
    let name = super::output::escape_controls(&platform.name);
    if model::controller::HoverDirection::default_for(&alloc).is_none() {
        return Ok(Err(format!(
            "platform {name} is outside the thesis's class: no hover direction b̂ ∈ ker F2 with F1 b̂ ≠ 0 (Prop. 4.2); the gain conditions of Prop. 6.1 do not apply (see `hoverproof classify`)"
        )));
    }
    let Some(gamma) = bounds::gamma(&alloc.f1, &alloc.f2) else {
        return Ok(Err(format!(
            "platform {name} is outside the thesis's class: rank F2 < 3, so γ of (6.26) does not exist; the gain conditions of Prop. 6.1 do not apply"
        )));
    };
    let [j_min, _, j_max] = platform.inertia_eigenvalues();
    PlantConstants::new(platform.mass, platform.gravity, j_min, j_max, gamma)
        .map(Ok)
        .map_err(|e| invalid(e.to_string()))
}

/// A spinner on stderr while a long computation runs, drawn only to a terminal.
fn spinner(message: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal as _;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let p = indicatif::ProgressBar::new_spinner();
    p.set_message(message.to_string());
    p.enable_steady_tick(std::time::Duration::from_millis(120));
    p
}

/// What `gains --json` prints: the report's fields plus the tool and the options that produced it.
#[derive(serde::Serialize)]
struct GainsOutput<'a> {
    tool: crate::report::ToolInfo,
    options: &'a ReportOptions,
    #[serde(flatten)]
    report: &'a bounds::report::GainsReport,
}

/// Runs the command.
pub fn run(args: &GainsArgs) -> Result<(), CliError> {
    let platform = match &args.platform {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| invalid(format!("platform: {}: {e}", path.display())))?;
            model::Platform::from_toml(&text).map_err(|e| invalid(e.to_string()))?
        }
        None => model::Platform::thesis_quadrotor(),
    };
    let plant = match plant_constants(&platform)? {
        Ok(p) => p,
        Err(outside) => {
            println!("{outside}");
            return Ok(());
        }
    };
    let gains = match &args.gains {
        Some(s) => Gains::parse_csv(s).map_err(|e| invalid(e.to_string()))?,
        None => Gains::THESIS,
    };
    let d = AnalysisParams::thesis_reproduction();
    let params = AnalysisParams::new(
        args.psi.unwrap_or(d.psi),
        args.delta.unwrap_or(d.delta),
        args.omega_max.unwrap_or(d.omega_max),
        args.ep_max.unwrap_or(d.ep_max),
    )
    .map_err(|e| invalid(e.to_string()))?;
    // Before the work, so that an unwritable --out or --json fails at once (cmd::output).
    let mut outputs = super::output::Outputs::new();
    if let Some(dir) = &args.out {
        outputs.plan_dir("--out", dir)?;
    }
    let json = args
        .json
        .as_deref()
        .map(|p| outputs.plan("--json", p))
        .transpose()?;
    let an = Analysis::new(plant, gains, params);
    let opts = ReportOptions {
        reproduce: args.tune,
        synthesize: args.synthesize.then(SynthesisConfig::default),
        exact_points: if args.tune { 200 } else { 0 },
    };
    let progress = spinner(if args.synthesize {
        "searching the gain box (--synthesize)…"
    } else {
        "checking the gain conditions…"
    });
    let r = report(&an, &opts);
    progress.finish_and_clear();
    if let Some(target) = &json {
        let out = GainsOutput {
            tool: crate::report::ToolInfo::current(),
            options: &opts,
            report: &r,
        };
        let text = serde_json::to_string_pretty(&out).map_err(|e| invalid(e.to_string()))?;
        target.write(&format!("{text}\n"))?;
    }
    if !json.as_ref().is_some_and(super::output::Target::is_stdout) {
        print!("{}", r.render_text());
    }
    if let (Some(kind), Some(dir)) = (args.map, &args.out) {
        let maps = match kind {
            MapKind::C1 => vec![c1_map(&an, (0.05, 5.0), (0.05, 5.0), 80)],
            MapKind::C2 => c2_maps(
                &an,
                W2Variant::Printed,
                (0.05, 5.0),
                (0.05, 5.0),
                &[2.0, 4.0, 8.16, 16.0],
                80,
            ),
        };
        for (i, m) in maps.iter().enumerate() {
            let stem = dir.join(format!(
                "{}_{i}",
                if kind == MapKind::C1 { "c1" } else { "c2" }
            ));
            let svg = m.to_svg().map_err(invalid)?;
            for (ext, text) in [("csv", m.to_csv()), ("svg", svg)] {
                let path = stem.with_extension(ext);
                super::output::write_atomic(&path, text.as_bytes())?;
                if !json.as_ref().is_some_and(super::output::Target::is_stdout) {
                    println!("wrote {}", path.display());
                }
            }
        }
    }
    Ok(())
}
