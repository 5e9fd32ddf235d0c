//! Issue 18, the command-line side: nothing lost, nothing written outside, nothing misleading.
//!
//! One regression test per bug (the bug number of the issue in the name's comment), then a property
//! test over extreme-but-finite scales (10^k, k ∈ [−300, 300]) in every numeric platform field, run
//! through the library entry points of `classify` and `gains` (fast; `simulate`'s are in
//! model/tests/hostile_scales.rs): each case finishes (watchdog) and prints no non-finite number.

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use assert_cmd::Command;
use model::Platform;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

fn hoverproof() -> Command {
    let mut c = Command::cargo_bin("hoverproof").unwrap();
    c.env("HOVERPROOF_THESIS", "/work/shared/thesis.txt");
    c
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hoverproof-i18-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Bug 2 (failed before: keep.json was truncated to 0 bytes and the command exited 2).
#[test]
fn a_failing_second_output_destroys_nothing() {
    let d = tmp("keep");
    let keep = d.join("keep.json");
    std::fs::write(&keep, "precious").unwrap();
    let o = hoverproof()
        .args(["audit", "--budget", "1", "--json"])
        .arg(&keep)
        .args(["--markdown", "/proc/nope/x.md"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&keep).unwrap(), "precious");
    std::fs::remove_dir_all(&d).ok();
}

/// Bug 2 (failed before: `--json R --markdown R` wrote one report over the other).
#[test]
fn the_same_output_file_twice_is_refused() {
    let d = tmp("twice");
    let a = d.join("r.txt");
    let b = d.join("sub").join("..").join("r.txt");
    std::fs::create_dir_all(d.join("sub")).unwrap();
    let o = hoverproof()
        .args(["audit", "--budget", "1", "--json"])
        .arg(&a)
        .arg("--markdown")
        .arg(&b)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("--markdown") && e.contains("same file"), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    std::fs::remove_dir_all(&d).ok();
}

/// Friction 1 (failed before: the README's `--json out/…` needed `out/` to exist).
#[test]
fn output_parents_are_created() {
    let d = tmp("parents");
    let p = d.join("out").join("deeper").join("gains.json");
    let o = hoverproof()
        .args(["gains", "--json"])
        .arg(&p)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    assert!(v.get("tool").is_some());
    std::fs::remove_dir_all(&d).ok();
}

fn scenario_file(dir: &Path, name: &str) -> PathBuf {
    let mut s = model::simulation::Scenario::builtin("7.3.1").unwrap();
    s.name = name.into();
    s.duration = 0.1;
    let p = dir.join("s.toml");
    std::fs::write(&p, s.to_toml()).unwrap();
    p
}

/// Bug 3 (failed before: the run wrote into ../../x and /tmp/…).
#[test]
fn a_scenario_name_cannot_leave_the_output_directory() {
    let d = tmp("name");
    for bad in ["../../x", "/tmp/hoverproof-i18-escape"] {
        let f = scenario_file(&d, bad);
        let o = hoverproof()
            .current_dir(&d)
            .args(["simulate", "--scenario"])
            .arg(&f)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(stderr(&o).contains("name:"), "{}", stderr(&o));
    }
    assert!(!Path::new("/tmp/hoverproof-i18-escape").exists());
    std::fs::remove_dir_all(&d).ok();
}

/// Bug 5 (failed before: `--duration 19999` aborted allocating 5.8 GB).
#[test]
fn a_log_too_large_for_memory_is_refused_with_the_limit() {
    let o = hoverproof()
        .args(["simulate", "--duration", "19999"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("duration") && e.contains("1000000"), "{e}");
}

fn write_platform(dir: &Path, p: &Platform) -> PathBuf {
    let f = dir.join("p.toml");
    std::fs::write(&f, p.to_toml()).unwrap();
    f
}

/// Bug 7 (failed before: classify printed "Def. 4.4 …: yes" and nothing about the capped rotor).
#[test]
fn classify_names_the_rotor_that_cannot_give_its_hover_thrust() {
    let d = tmp("cap");
    let mut p = Platform::thesis_quadrotor();
    p.rotors[2].thrust_max = 0.05;
    let f = write_platform(&d, &p);
    let o = hoverproof()
        .args(["classify", "--platform"])
        .arg(&f)
        .output()
        .unwrap();
    assert!(o.status.success());
    let t = stdout(&o);
    assert!(t.contains("NOT met Sec. 4.1 𝒰 (limits)"), "{t}");
    assert!(
        t.contains("rotor 3") && t.contains("outside its limits [0, 0.05] N"),
        "{t}"
    );
    assert!(t.contains("NOT with the thrust limits"), "{t}");
    std::fs::remove_dir_all(&d).ok();
}

fn horizontal_platform() -> Platform {
    let mut p = Platform::thesis_quadrotor();
    for r in &mut p.rotors {
        r.axis = [1.0, 0.0, 0.0];
    }
    p.name = "horizontal axes".into();
    p
}

/// Bug 8 (failed before: `gains` and `simulate` exited 2 on a platform outside the class).
#[test]
fn out_of_class_is_a_result_for_every_command() {
    let d = tmp("class");
    let f = write_platform(&d, &horizontal_platform());
    for args in [
        vec!["gains"],
        vec!["simulate", "--duration", "0.1", "--no-figures"],
        vec!["classify"],
    ] {
        let o = hoverproof()
            .current_dir(&d)
            .args(&args)
            .arg("--platform")
            .arg(&f)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    }
    let o = hoverproof()
        .args(["gains", "--platform"])
        .arg(&f)
        .output()
        .unwrap();
    assert!(
        stdout(&o).contains("outside the thesis's class"),
        "{}",
        stdout(&o)
    );
    std::fs::remove_dir_all(&d).ok();
}

/// Bug 9 (failed before: files fig_7_6_position.svg titled "Fig. 7.6 … (7.3.1)" for another platform).
#[test]
fn only_thesis_runs_carry_thesis_figure_numbers() {
    let d = tmp("figs");
    let out = d.join("o");
    let platform = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/platforms/star_hexarotor_tilted.toml"
    );
    let o = hoverproof()
        .args([
            "simulate",
            "--duration",
            "0.2",
            "--platform",
            platform,
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.starts_with("fig_7")), "{names:?}");
    let svg = std::fs::read_to_string(out.join("position.svg")).unwrap();
    assert!(
        !svg.contains("Fig. 7.") && !svg.contains("quadrotor"),
        "title"
    );
    // Negative control: the thesis run keeps its numbers.
    let out2 = d.join("t");
    let o = hoverproof()
        .args(["simulate", "--duration", "0.2", "--out"])
        .arg(&out2)
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(out2.join("fig_7_6_position.svg").exists());
    std::fs::remove_dir_all(&d).ok();
}

/// Bug 10 (each failed before).
#[test]
fn the_smaller_ones() {
    let d = tmp("small");
    // --no-figures with --monte-carlo.
    let out = d.join("mc");
    let o = hoverproof()
        .args([
            "simulate",
            "--monte-carlo",
            "2",
            "--duration",
            "0.2",
            "--no-figures",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        out.join("monte_carlo.json").exists() && !out.join("region_of_attraction.svg").exists()
    );
    // --seed without --noise: refused, naming the flag.
    let o = hoverproof()
        .args(["simulate", "--seed", "3", "--duration", "0.1"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--seed"), "{}", stderr(&o));
    // Control characters of a platform name are escaped.
    let mut p = Platform::thesis_quadrotor();
    p.name = "evil\u{1b}[2J\u{7}".into();
    let f = write_platform(&d, &p);
    let o = hoverproof()
        .args(["classify", "--platform"])
        .arg(&f)
        .output()
        .unwrap();
    assert!(o.status.success());
    let t = stdout(&o);
    assert!(
        !t.contains('\u{1b}') && !t.contains('\u{7}') && t.contains("evil\\u{1b}"),
        "{t:?}"
    );
    // A violation prints the relation that holds.
    let t = verify::cmd::fuzz::relation_text(5.4e-5, 3.6e-5, fuzz::Relation::Le);
    assert!(t.contains("> rhs") && t.contains("(claimed ≤)"), "{t}");
    let t = verify::cmd::fuzz::relation_text(1.0, 2.0, fuzz::Relation::Le);
    assert!(t.contains("< rhs") && !t.contains("claimed"), "{t}");
    std::fs::remove_dir_all(&d).ok();
}

/// Bug 4, summaries (failed before: "max ‖ω_d‖ = -inf rad/s" when no instant counted).
#[test]
fn a_summary_never_prints_a_non_finite_number() {
    let mut sc = model::simulation::Scenario::builtin("7.3.3").unwrap();
    sc.duration = 0.1;
    let mut s = model::simulation::Simulator::new(&sc)
        .unwrap()
        .run()
        .summary;
    s.max_desired_angular_speed.value = f64::NEG_INFINITY;
    s.heading_projection_min.value = f64::INFINITY;
    let t = verify::cmd::simulate::render_summary(&s);
    assert!(!t.contains("inf") && !t.contains("NaN"), "{t}");
    assert!(t.contains("max ‖ω_d‖ = none"), "{t}");
    assert!(
        !t.contains("Thesis") && !t.contains("noise false"),
        "no Rust names: {t}"
    );
}

/// Bug 6 (failed before: any file was taken as the thesis; the audit judged text claims on it).
#[test]
fn another_file_as_the_thesis_is_refused_with_a_warning() {
    let d = tmp("thesis");
    let f = d.join("fake.txt");
    std::fs::write(&f, "Nonlinear geometric control of partially-coupled underactuated floating vehicles\nwith g = 9.81 m/s^2\n").unwrap();
    let o = hoverproof()
        .env("HOVERPROOF_THESIS", &f)
        .args(["audit", "--budget", "1", "--json", "-"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("is not the thesis"), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let text = v.to_string();
    assert!(
        text.contains("is not the thesis"),
        "the text claims say why"
    );
    std::fs::remove_dir_all(&d).ok();
}

// ------------------------------------------------------------------------------------------------
// Extreme scales through the library entry points of classify and gains.
// ------------------------------------------------------------------------------------------------

fn finishes_within<T: Send + 'static>(
    seconds: u64,
    what: String,
    f: impl FnOnce() -> T + Send + 'static,
) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(seconds))
        .unwrap_or_else(|_| panic!("{what}: did not finish within {seconds} s"))
}

const FIELDS: [&str; 10] = [
    "mass",
    "gravity",
    "arm_length",
    "alpha_deg",
    "beta_deg",
    "thrust_coefficient",
    "drag_coefficient",
    "thrust_min",
    "thrust_max",
    "inertia",
];

fn layout_with(field: &str, v: f64) -> String {
    let base = r#"
name = "quad"
mass = 3.0
inertia = [[0.05, 0, 0], [0, 0.052, 0], [0, 0, 0.08]]
gravity = 9.81
[layout]
n = 4
arm_length = 0.525
alpha_deg = 35.0
beta_deg = 25.0
thrust_coefficient = 0.01
drag_coefficient = 0.002
thrust_min = 0.0
thrust_max = 15.0
"#;
    if field == "inertia" {
        return base.replace("[0, 0.052, 0]", &format!("[0, {v:e}, 0]"));
    }
    let line = base
        .lines()
        .find(|l| l.starts_with(&format!("{field} =")))
        .unwrap();
    base.replace(line, &format!("{field} = {v:e}"))
}

fn no_non_finite(text: &str) -> bool {
    !text.contains("inf") && !text.contains("NaN")
}

#[test]
fn classify_and_gains_finish_and_stay_finite_at_extreme_scales() {
    let deep = std::env::var_os("HOVERPROOF_DEEP").is_some();
    let mut runner = TestRunner::new(Config {
        cases: if deep { 4096 } else { 48 },
        rng_seed: RngSeed::Fixed(0x4856_5054),
        failure_persistence: None,
        ..Config::default()
    });
    let strategy = (0..FIELDS.len(), -300i32..=300, any::<bool>());
    runner
        .run(&strategy, |(i, k, neg)| {
            let v = if neg { -(10f64.powi(k)) } else { 10f64.powi(k) };
            let text = layout_with(FIELDS[i], v);
            finishes_within(120, format!("{} = {v:e}", FIELDS[i]), move || {
                let Ok(p) = Platform::from_toml(&text) else {
                    return;
                };
                let opts = model::analysis::HoverOptions::default();
                let out = verify::cmd::classify::classify(
                    &p,
                    &[],
                    verify::cmd::classify::FailureTable::Skip,
                    &opts,
                )
                .unwrap();
                let t = verify::cmd::classify::render_text(&out.analysis);
                assert!(no_non_finite(&t), "{t}");
                if let Ok(plant) = bounds::PlantConstants::from_platform(&p) {
                    let an = bounds::Analysis::new(
                        plant,
                        model::Gains::THESIS,
                        bounds::AnalysisParams::thesis_reproduction(),
                    );
                    let r = bounds::report::report(&an, &Default::default());
                    let t = r.render_text();
                    assert!(no_non_finite(&t), "{t}");
                }
            });
            Ok(())
        })
        .unwrap();
}
