//! `hoverproof gains`: gain admissibility for a platform (default: the thesis quadrotor), gains
//! (default (7.6)) and analysis parameters (default: those that reproduce Sec. 7.2). A thin
//! wrapper over `bounds::report` (text and JSON, docs/gains-json.md); validation happens here, at
//! the edge. `--map` draws Fig. 7.3/7.4-like heat maps (cmd/gains_map.rs).

use std::path::PathBuf;

use bounds::PlantConstants;
use bounds::report::{ReportOptions, report};
use bounds::synthesis::SynthesisConfig;
use bounds::{Analysis, W2Variant};

use super::args::{GainsArg, JsonArg, ParamsArgs, PlatformArg, is_stdout};
use super::gains_map::{MapKind, write_maps};
use crate::cmd::CliError;

/// Arguments of `hoverproof gains`.
#[derive(Clone, Debug, clap::Args)]
pub struct GainsArgs {
    /// The platform.
    #[command(flatten)]
    pub platform: PlatformArg,
    /// The gains.
    #[command(flatten)]
    pub gains: GainsArg,
    /// ψ, δ, ω^max, e_p^max.
    #[command(flatten)]
    pub params: ParamsArgs,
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
    /// The report as JSON (docs/gains-json.md).
    #[command(flatten)]
    pub json: JsonArg,
}

/// The plant constants of Prop 6.1, or (Err(message)) why the platform is outside the thesis's
/// class — a result, not an error (README; issue 18: `gains` exited 2 where `classify` exits 0).
fn plant_constants(platform: &model::Platform) -> Result<Result<PlantConstants, String>, CliError> {
    let alloc = model::allocation::Allocation::new(platform);
    let name = super::output::escape_controls(&platform.name);
    if model::controller::HoverDirection::default_for(&alloc).is_none() {
        return Ok(Err(format!(
            "platform {name} is outside the thesis's class: no hover direction b̂ ∈ ker F2 with F1 b̂ ≠ 0 (Prop 4.2); the gain conditions of Prop 6.1 do not apply (see `hoverproof classify`)"
        )));
    }
    let Some(gamma) = bounds::gamma(&alloc.f1, &alloc.f2) else {
        return Ok(Err(format!(
            "platform {name} is outside the thesis's class: rank F2 < 3, so γ of (6.26) does not exist; the gain conditions of Prop 6.1 do not apply"
        )));
    };
    let [j_min, _, j_max] = platform.inertia_eigenvalues();
    Ok(Ok(PlantConstants::new(
        platform.mass,
        platform.gravity,
        j_min,
        j_max,
        gamma,
    )?))
}

/// What `gains --json` prints: the tool, the options that produced it, and the report
/// (docs/gains-json.md).
#[derive(serde::Serialize)]
struct GainsOutput {
    tool: crate::report::ToolInfo,
    /// The platform's name as the text prints it.
    platform: String,
    options: OptionsJson,
    #[serde(flatten)]
    report: bounds::report::json::GainsJson,
}

/// The options of one `gains` run.
#[derive(serde::Serialize)]
struct OptionsJson {
    /// --tune: the Sec. 7.2 reproduction and the App. E checks.
    tune: bool,
    /// --synthesize: the gain search (its settings are in each `synthesis` entry).
    synthesize: bool,
    /// App. E points checked (0 = skipped).
    exact_points: usize,
}

/// Runs the command.
pub fn run(args: &GainsArgs) -> Result<(), CliError> {
    let platform = args.platform.or_thesis()?;
    let platform_name = if args.platform.platform.is_none() {
        "the thesis quadrotor (Table 7.1)".to_string()
    } else {
        format!(
            "platform {}",
            super::output::escape_controls(&platform.name)
        )
    };
    let plant = match plant_constants(&platform)? {
        Ok(p) => p,
        Err(outside) => {
            println!("{outside}");
            return Ok(());
        }
    };
    let gains = args.gains.or_thesis()?;
    let params = args.params.resolve()?;
    // Before the work, so that an unwritable --out or --json fails at once and the same file is
    // not named twice (cmd::output).
    let mut outputs = super::output::Outputs::new();
    if let Some(dir) = &args.out {
        outputs.plan_dir("--out", dir)?;
    }
    let json = args.json.plan(&mut outputs)?;
    if let (Some(kind), Some(dir)) = (args.map, &args.out) {
        for path in super::gains_map::files(kind, dir) {
            outputs.plan("--map", &path)?;
        }
    }
    let an = Analysis::new(plant, gains, params);
    let opts = ReportOptions {
        reproduce: args.tune,
        synthesize: args.synthesize.then(SynthesisConfig::default),
        exact_points: if args.tune { 200 } else { 0 },
    };
    let progress = super::progress::spinner(if args.synthesize {
        "searching the gain box (--synthesize: 4 × 48 restarts)…"
    } else {
        "checking the gain conditions…"
    });
    let r = report(&an, &opts);
    progress.finish_and_clear();
    if let Some(target) = &json {
        let mut view = r.to_json_view();
        view.verdict.text = r.verdict_line(&platform_name);
        let out = GainsOutput {
            tool: crate::report::ToolInfo::current(),
            platform: platform_name.clone(),
            options: OptionsJson {
                tune: opts.reproduce,
                synthesize: opts.synthesize.is_some(),
                exact_points: opts.exact_points,
            },
            report: view,
        };
        let text = serde_json::to_string_pretty(&out)
            .map_err(|e| CliError::input("--json", e.to_string()))?;
        target.write(&format!("{text}\n"))?;
    }
    let text_on_stdout = !is_stdout(&json);
    if text_on_stdout {
        print!("{}", r.render_text_for(&platform_name));
    }
    if let (Some(kind), Some(dir)) = (args.map, &args.out) {
        let progress = super::progress::spinner("computing the map…");
        let written = write_maps(&an, kind, W2Variant::Printed, dir)?;
        progress.finish_and_clear();
        // Say what was written: on stdout with the text, on stderr when stdout is the JSON.
        for path in written {
            if text_on_stdout {
                println!("wrote {}", path.display());
            } else {
                eprintln!("hoverproof: wrote {}", path.display());
            }
        }
    }
    Ok(())
}
