//! `hoverproof certify`: certified LES at hover and a certified region of attraction (issue 14).

use std::path::PathBuf;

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
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(|e| CliError::Io {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
    }
    let mut opts = CertifyOptions::default();
    opts.region.max_boxes = args.max_boxes;
    opts.lambda_fraction = args.lambda_fraction;
    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_message("boxes examined (this level)");
    let result = certify(&platform, &gains, &opts, &|n| bar.set_position(n as u64));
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
                "certified: local exponential stability of hover (AᵀP + PA ≺ 0 proved on the interval Jacobian, margin {:.3e})",
                s.les_margin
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
                "  partition: {} boxes ({} examined at the final level)",
                s.boxes, s.boxes_examined
            );
            let json = c.certificate.to_json();
            let mut targets: Vec<PathBuf> = args.json.iter().cloned().collect();
            if let Some(dir) = &args.out {
                targets.push(dir.join("certificate.json"));
            }
            for t in targets {
                std::fs::write(&t, &json).map_err(|e| CliError::Io {
                    path: t.display().to_string(),
                    message: e.to_string(),
                })?;
                println!("certificate: {}", t.display());
            }
            Ok(())
        }
    }
}
