//! Single-rotor-failure scans of the tilted star hexarotor (Ch. 4): for each tilt (α, β) and shape φ,
//! whether every one-rotor failure leaves a positive kernel (`+`/`-`) and the worst hover margin over
//! the six failures. `cargo run --release -p model --example scan_star_hexarotor`.

use model::analysis::{Analysis, HoverOptions};
use model::platform::{Layout, Platform};

fn example(name: &str) -> Platform {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/platforms")
        .join(format!("{name}.toml"));
    Platform::from_file(&path).unwrap()
}

fn main() {
    println!("star/Y hexarotor, α_i = ±α, β_i = ±β, alternating k_i:");
    scan_star_hex();
    println!("star hexarotor, β = 0, direction and tilt patterns:");
    scan_star_hex_patterns();
}

fn scan_star_hex() {
    let base = example("star_hexarotor_tilted");
    for phi in [0.0, 60.0] {
        for beta in [-30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0] {
            let mut line = format!("phi {phi} beta {beta:>5}:");
            for alpha in [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0] {
                let layout = Layout {
                    n: 6,
                    arm_length: 0.4,
                    phi_deg: phi,
                    alpha_deg: alpha,
                    beta_deg: beta,
                    thrust_coefficient: 0.01,
                    drag_coefficient: 0.002,
                    directions: None,
                    thrust_min: 0.0,
                    thrust_max: 12.0,
                };
                let p = Platform::from_layout("s", base.mass, base.inertia, 9.81, &layout).unwrap();
                let mut worst = f64::INFINITY;
                let mut pos = true;
                for i in 1..=6 {
                    let a = Analysis::with_failures(&p, &[i], &HoverOptions::default()).unwrap();
                    pos &= a.hover.positive_kernel.holds;
                    worst = worst.min(
                        a.hover
                            .solution
                            .as_ref()
                            .map_or(f64::NEG_INFINITY, |s| s.margin),
                    );
                }
                line.push_str(&format!(
                    " a{alpha}:{}{:.3}",
                    if pos { "+" } else { "-" },
                    worst
                ));
            }
            println!("{line}");
        }
    }
}

fn scan_star_hex_patterns() {
    let base = example("star_hexarotor_tilted");
    for (label, dirs, same_tilt) in [
        ("alt k, alt tilt", None, false),
        ("PPNNPN, alt tilt", Some(vec![1, 1, -1, -1, 1, -1]), false),
        ("alt k, same tilt", None, true),
        ("PPNNPN, same tilt", Some(vec![1, 1, -1, -1, 1, -1]), true),
    ] {
        let mut line = format!("{label:>20}:");
        for alpha in [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0] {
            let layout = Layout {
                n: 6,
                arm_length: 0.4,
                phi_deg: 0.0,
                alpha_deg: alpha,
                beta_deg: 0.0,
                thrust_coefficient: 0.01,
                drag_coefficient: 0.002,
                directions: dirs.clone(),
                thrust_min: 0.0,
                thrust_max: 12.0,
            };
            let mut rotors = layout.rotors().unwrap();
            if same_tilt {
                let l2 = Layout {
                    alpha_deg: -alpha,
                    ..layout.clone()
                };
                let r2 = l2.rotors().unwrap();
                for i in (1..6).step_by(2) {
                    rotors[i].axis = r2[i].axis;
                }
            }
            let p = Platform::new("s", base.mass, base.inertia, 9.81, rotors).unwrap();
            let mut worst = f64::INFINITY;
            let mut pos = true;
            for i in 1..=6 {
                let a = Analysis::with_failures(&p, &[i], &HoverOptions::default()).unwrap();
                pos &= a.hover.positive_kernel.holds;
                worst = worst.min(
                    a.hover
                        .solution
                        .as_ref()
                        .map_or(f64::NEG_INFINITY, |s| s.margin),
                );
            }
            line.push_str(&format!(
                " a{alpha}:{}{:.3}",
                if pos { "+" } else { "-" },
                worst
            ));
        }
        println!("{line}");
    }
}
