//! Rotor failures in flight against the static analysis: for every example platform and every single
//! failure, a hover with rotor i stopping at 2 s and the controller reconfigured 0.05 s later recovers
//! hover (model::simulation::failure's definition: ‖e_p‖ < 5 cm and Ψ < 1e-3 over the last 2 s)
//! exactly when the static analysis of the remaining rotors — `Analysis::with_failures`, the call
//! behind `classify --fail i` — says they are statically hoverable with margin (Prop 4.2, δ b̂ ∈ ℋ).
//!
//! Two set-ups: a 10 s hover with the gains (1, 2, 8, 1) (the README's hexarotor gains), and a 20 s hover
//! with the thesis gains (7.6). With (7.6) the position loop is slow on these 2.5–3 kg vehicles
//! (‖e_p‖ falls below 5 cm only ≈ 7.5 s after the failure), so a 10 s hover cannot meet the criterion
//! with them: measured, not assumed — see `thesis_gains_need_more_than_eight_seconds`.

use std::path::{Path, PathBuf};

use model::analysis::{Analysis, HoverOptions};
use model::simulation::failure::{FailureSpec, ReconfigurationStatus};
use model::simulation::{Scenario, Simulator, Summary};
use model::{Gains, Platform};

fn examples() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/platforms");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// The gains (1, 2, 8, 1) the README uses for the Y hexarotor.
const STIFF: Gains = Gains {
    kp: 1.0,
    kv: 2.0,
    kr: 8.0,
    kw: 1.0,
};

fn hover_with_failure(path: &Path, rotor: usize, delay: Option<f64>) -> Summary {
    fly(path, rotor, delay, 10.0, STIFF)
}

fn fly(path: &Path, rotor: usize, delay: Option<f64>, duration: f64, gains: Gains) -> Summary {
    let mut sc = Scenario::hover(duration);
    sc.gains = gains;
    sc.platform = path.display().to_string();
    let sim = Simulator::new(&sc)
        .unwrap()
        .with_failure(FailureSpec {
            rotor,
            time: 2.0,
            reconfigure_delay: delay,
        })
        .unwrap();
    sim.run_from(&sim.initial, |_| {})
}

#[test]
fn recovery_after_a_single_failure_agrees_with_the_static_analysis() {
    agreement(10.0, STIFF);
}

#[test]
fn recovery_with_the_thesis_gains_agrees_over_a_20_s_hover() {
    agreement(20.0, Gains::THESIS);
}

#[test]
fn thesis_gains_need_more_than_eight_seconds() {
    // Why the 10 s set-up uses stiffer gains: with (7.6) the reconfigured Y hexarotor is still more
    // than 5 cm away 8 s after the failure, although it converges.
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/platforms/y_hexarotor.toml");
    let short = fly(&path, 3, Some(0.05), 10.0, Gains::THESIS);
    assert!(!short.failure.as_ref().unwrap().recovery.recovered);
    let long = fly(&path, 3, Some(0.05), 20.0, Gains::THESIS);
    let f = long.failure.as_ref().unwrap();
    assert!(
        f.recovery.recovered && f.recovery.recovery_time.unwrap() > 6.0,
        "{f:?}"
    );
}

fn agreement(duration: f64, gains: Gains) {
    let mut table = String::new();
    let (mut recovered, mut not_recovered) = (0, 0);
    let files = examples();
    assert!(files.len() >= 7, "{files:?}");
    for path in &files {
        let platform = Platform::from_file(path).unwrap();
        for rotor in 1..=platform.n() {
            let statically =
                Analysis::with_failures(&platform, &[rotor], &HoverOptions::default()).unwrap();
            let hoverable = statically.hover.statically_hoverable;
            let s = fly(path, rotor, Some(0.05), duration, gains);
            let f = s.failure.as_ref().unwrap();
            table += &format!(
                "{} rotor {rotor}: static {hoverable}, recovered {}, peak |e_p| {:.4} m, peak Ψ {:.3e}, recovery {:?}, reconfiguration {:?}\n",
                path.file_name().unwrap().to_string_lossy(),
                f.recovery.recovered,
                f.peak_position_error.value,
                f.peak_psi.value,
                f.recovery.recovery_time,
                f.reconfiguration.status,
            );
            assert_eq!(
                f.recovery.recovered, hoverable,
                "{path:?} rotor {rotor}: recovered = {} but statically hoverable = {hoverable}\n{table}",
                f.recovery.recovered
            );
            // Reconfiguration is applied exactly when the analysis admits the reduced platform.
            let expected = if hoverable {
                ReconfigurationStatus::Applied
            } else {
                ReconfigurationStatus::RefusedOutOfClass
            };
            assert_eq!(f.reconfiguration.status, expected, "{path:?} rotor {rotor}");
            if hoverable {
                recovered += 1;
            } else {
                not_recovered += 1;
            }
        }
    }
    println!("{table}");
    // Both outcomes occur among the examples, so the agreement is not vacuous.
    assert!(recovered > 0 && not_recovered > 0, "{table}");
}

#[test]
fn without_reconfiguration_the_y_hexarotor_does_not_recover() {
    // Negative control of the recovery criterion: the same failure with nothing reacting.
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/platforms/y_hexarotor.toml");
    let kept = hover_with_failure(&path, 3, None);
    let f = kept.failure.as_ref().unwrap();
    assert_eq!(
        f.reconfiguration.status,
        ReconfigurationStatus::NotRequested
    );
    assert!(!f.recovery.recovered, "{f:?}");
    let fixed = hover_with_failure(&path, 3, Some(0.05));
    let g = fixed.failure.as_ref().unwrap();
    assert!(g.recovery.recovered, "{g:?}");
    assert!(g.peak_position_error.value < f.peak_position_error.value);
}

#[test]
fn a_failure_changes_nothing_before_it_happens() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/platforms/y_hexarotor.toml");
    let mut sc = Scenario::hover(3.0);
    sc.platform = path.display().to_string();
    sc.initial.position = [0.5, -0.3, 0.2];
    let plain = Simulator::new(&sc).unwrap();
    let failing = plain
        .clone()
        .with_failure(FailureSpec {
            rotor: 2,
            time: 1.0,
            reconfigure_delay: Some(0.1),
        })
        .unwrap();
    let (a, b) = (plain.run(), failing.run());
    for (x, y) in a.log.iter().zip(&b.log).take(500) {
        assert_eq!(x, y, "t = {}", x.t);
    }
    assert_ne!(
        a.log[501], b.log[501],
        "the failure at 1 s must show at once"
    );
    assert!(b.log[600].thrust[1] == 0.0 && a.log[600].thrust[1] > 0.0);
}
