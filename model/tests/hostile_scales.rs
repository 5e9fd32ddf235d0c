//! Issue 18, the model side: extreme-but-finite scales, names that are paths, logs that do not fit.
//!
//! The regression tests below each failed before the fix (named in the comment). The property test
//! puts 10^k, k ∈ [−300, 300], into every numeric field of a platform file (both forms) and of a
//! scenario file and asserts that loading and analysing finishes (a watchdog, not a timing) and
//! that whatever is accepted gives only finite numbers. 64 cases per field by default; the deep run
//! (`HOVERPROOF_DEEP=1`) takes 4096.

use std::sync::mpsc;
use std::time::Duration;

use model::Platform;
use model::allocation::{Allocation, pseudo_inverse, singular_values};
use model::analysis::{Analysis, hover_input_within_thrust_limits};
use model::simulation::{MAX_LOGGED_STEPS, Scenario, Simulator};
use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

/// Runs `f` on a thread and fails if it has not finished after `seconds` (a hang detector).
fn finishes_within<T: Send + 'static>(
    seconds: u64,
    what: &str,
    f: impl FnOnce() -> T + Send + 'static,
) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    match rx.recv_timeout(Duration::from_secs(seconds)) {
        Ok(v) => v,
        Err(_) => panic!("{what}: did not finish within {seconds} s"),
    }
}

const LAYOUT: &str = r#"
name = "quad"
mass = 3.0
inertia = [[0.05, 0, 0], [0, 0.052, 0], [0, 0, 0.08]]
gravity = 9.81
[layout]
n = 4
arm_length = 0.525
phi_deg = 0.0
alpha_deg = 35.0
beta_deg = 25.0
thrust_coefficient = 0.01
drag_coefficient = 0.002
thrust_min = 0.0
thrust_max = 15.0
"#;

/// Bug 1 (failed before: `classify` with arm_length = 1e160 ran forever in nalgebra's SVD).
#[test]
fn the_rank_analysis_finishes_on_entries_near_1e160() {
    let f = Allocation::new(&Platform::thesis_quadrotor()).f();
    for scale in [1e160, 1e-160, 1e300, 1e-300] {
        let m: DMatrix<f64> = &f * scale;
        let s = finishes_within(30, "singular values", move || singular_values(&m));
        let s0 = singular_values(&f);
        for (a, b) in s.iter().zip(&s0) {
            assert!(
                ((a / scale) - b).abs() <= 1e-9 * s0[0],
                "σ scale {scale}: {a} vs {b}"
            );
        }
        let m: DMatrix<f64> = &f * scale;
        let p = finishes_within(30, "pseudo-inverse", move || pseudo_inverse(&m));
        assert!(
            p.iter().all(|x| x.is_finite()),
            "F† finite at scale {scale}"
        );
    }
    // The platform itself is refused naming the field and the range, before any SVD.
    for (field, text) in [
        (
            "layout.arm_length",
            LAYOUT.replace("arm_length = 0.525", "arm_length = 1e160"),
        ),
        (
            "layout.thrust_coefficient",
            LAYOUT.replace("thrust_coefficient = 0.01", "thrust_coefficient = 1e160"),
        ),
    ] {
        let e = Platform::from_toml(&text).unwrap_err();
        assert_eq!(e.field(), field, "{e}");
        assert!(e.to_string().contains("must be in ["), "{e}");
    }
}

fn scenario(edit: impl FnOnce(&mut Scenario)) -> Scenario {
    let mut s = Scenario::builtin("7.3.1").unwrap();
    edit(&mut s);
    s
}

/// Bug 3 (failed before: a name "../../x" or "/tmp/x" was accepted and became the output path).
#[test]
fn a_scenario_name_is_a_name_not_a_path() {
    for bad in [
        "../../x",
        "/tmp/x",
        "a/b",
        "a\\b",
        "..",
        ".",
        "",
        "x\u{1b}[2J",
    ] {
        let e = scenario(|s| s.name = bad.into()).validate().unwrap_err();
        assert_eq!(e.field(), "name", "{bad:?}: {e}");
    }
    // Negative control: the thesis names and ordinary names pass.
    for good in ["7.3.1", "my run", "hexa-tilt_2"] {
        scenario(|s| s.name = good.into()).validate().unwrap();
    }
}

/// Bug 4 (failed before: reference.position = [1e300, 0, 0] and mass = 1e-320 were accepted).
#[test]
fn out_of_scale_values_name_their_field() {
    let e = scenario(|s| s.reference.position = [1e300, 0.0, 0.0])
        .validate()
        .unwrap_err();
    assert_eq!(e.field(), "reference.position", "{e}");
    let e = scenario(|s| s.initial.velocity = [0.0, 1e300, 0.0])
        .validate()
        .unwrap_err();
    assert_eq!(e.field(), "initial.velocity", "{e}");
    let e = scenario(|s| s.gains.kp = 1e300).validate().unwrap_err();
    assert_eq!(e.field(), "gains.kp", "{e}");
    let e = Platform::from_toml(&LAYOUT.replace("mass = 3.0", "mass = 1e-320")).unwrap_err();
    assert_eq!(e.field(), "mass", "{e}");
    let e = Platform::from_toml(&LAYOUT.replace("[0, 0, 0.08]", "[0, 0, 1e300]")).unwrap_err();
    assert_eq!(e.field(), "inertia", "{e}");
}

/// A duration of 0 breaks the duration's own rule (finite and > 0), named as such, not the control
/// period's "must not exceed duration" that follows it.
#[test]
fn a_zero_duration_is_refused_by_its_own_rule() {
    let e = scenario(|s| s.duration = 0.0).validate().unwrap_err();
    assert_eq!(e.field(), "duration", "{e}");
    assert!(e.to_string().contains("> 0"), "{e}");
}

/// A scenario file that leaves out `control_period` flies at the thesis's 500 Hz (Sec. 7.2: 2 ms).
#[test]
fn an_omitted_control_period_is_the_thesis_s() {
    let s = Scenario::from_toml(
        "name = \"short\"\nduration = 1.0\n[reference]\nposition = [1.0, 0.0, 0.0]\n",
    )
    .unwrap();
    assert_eq!(s.control_period, 0.002);
    assert_eq!(s.steps(), 500);
}

/// Bug 5 (failed before: a 19999 s logged run reserved 5.8 GB up front and aborted).
#[test]
fn a_log_that_would_not_fit_is_refused_naming_the_limit() {
    let sc = scenario(|s| s.duration = 19999.0);
    sc.validate()
        .expect("fine without a log (Monte Carlo keeps none)");
    let e = sc.validate_logged().unwrap_err();
    assert_eq!(e.field(), "duration");
    assert!(e.to_string().contains(&MAX_LOGGED_STEPS.to_string()), "{e}");
    scenario(|s| s.duration = 30.0).validate_logged().unwrap();
}

/// Bug 7, model side (before: the hover analysis had no verdict on the thrust limits beyond ℋ, and
/// Def. 4.4 — which reads 𝒰 as u ≥ 0 — was the only "holds" a user saw).
#[test]
fn a_rotor_capped_below_its_hover_thrust_is_reported_with_the_rotor() {
    let mut p = Platform::thesis_quadrotor();
    p.rotors[2].thrust_max = 0.05;
    let v = hover_input_within_thrust_limits(&p).expect("a hover point exists");
    assert!(!v.within && v.decided, "{v:?}");
    assert_eq!(v.rotor, 3);
    assert!(v.thrust > 0.05, "{v:?}");
    assert!(v.describe().contains("rotor 3") && v.describe().contains("outside"));
    let a = Analysis::of(&p);
    assert!(
        a.hover.definition_4_4,
        "Def. 4.4 is homogeneous: it still holds"
    );
    assert!(!a.hover.statically_hoverable);
    assert!(!a.hover.thrust_limits.as_ref().unwrap().within);
    // Negative control: the thesis platform hovers within its 0–15 N.
    let v = hover_input_within_thrust_limits(&Platform::thesis_quadrotor()).unwrap();
    assert!(v.within, "{v:?}");
}

/// Every numeric field of the platform (layout form) and of the scenario, as (key, TOML line).
const PLATFORM_FIELDS: [&str; 11] = [
    "mass",
    "gravity",
    "arm_length",
    "phi_deg",
    "alpha_deg",
    "beta_deg",
    "thrust_coefficient",
    "drag_coefficient",
    "thrust_min",
    "thrust_max",
    "inertia",
];

fn platform_with(field: &str, v: f64) -> String {
    let line_start = |key: &str| {
        LAYOUT
            .lines()
            .find(|l| l.starts_with(&format!("{key} =")))
            .unwrap()
            .to_string()
    };
    if field == "inertia" {
        return LAYOUT.replace("[0, 0.052, 0]", &format!("[0, {v:e}, 0]"));
    }
    LAYOUT.replace(&line_start(field), &format!("{field} = {v:e}"))
}

fn assert_finite_analysis(p: &Platform) {
    let a = Analysis::of(p);
    let json = serde_json::to_string(&model::analysis::report::AnalysisReport::new(&a)).unwrap();
    // serde_json writes a non-finite f64 as null; the report's fields that may be absent are
    // Options (also null), so check the numbers themselves.
    assert!(
        a.allocation
            .f1
            .iter()
            .chain(a.allocation.f2.iter())
            .all(|x| x.is_finite())
    );
    assert!(a.allocation.f2_pinv.iter().all(|x| x.is_finite()));
    if let Some(h) = &a.hover.solution {
        assert!(
            h.hover_input.iter().all(|x| x.is_finite()) && h.delta.is_finite(),
            "{json}"
        );
    }
    assert!(!json.contains("inf") && !json.contains("NaN"), "{json}");
}

fn config(cases: u32) -> Config {
    let deep = std::env::var_os("HOVERPROOF_DEEP").is_some();
    Config {
        cases: if deep { cases * 64 } else { cases },
        rng_seed: RngSeed::Fixed(0x4856_5053),
        failure_persistence: None,
        ..Config::default()
    }
}

/// 10^k for k in [−300, 300], either sign.
fn extreme() -> impl Strategy<Value = f64> {
    (-300i32..=300, any::<bool>()).prop_map(|(k, neg)| {
        let v = 10f64.powi(k);
        if neg { -v } else { v }
    })
}

#[test]
fn every_platform_field_at_extreme_scales_finishes_and_stays_finite() {
    let mut runner = TestRunner::new(config(64));
    runner
        .run(&(0..PLATFORM_FIELDS.len(), extreme()), |(i, v)| {
            let text = platform_with(PLATFORM_FIELDS[i], v);
            let what = format!("{} = {v:e}", PLATFORM_FIELDS[i]);
            finishes_within(60, &what.clone(), move || {
                if let Ok(p) = Platform::from_toml(&text) {
                    assert_finite_analysis(&p);
                    let _ = Analysis::with_failures(&p, &[1], &Default::default());
                }
            });
            Ok(())
        })
        .unwrap();
}

/// The numeric fields of a scenario and how to set them.
fn set_scenario_field(s: &mut Scenario, i: usize, v: f64) {
    match i {
        0 => s.duration = v,
        1 => s.control_period = v,
        2 => s.initial.position[0] = v,
        3 => s.initial.velocity[1] = v,
        4 => s.initial.angular_velocity[2] = v,
        5 => s.initial.attitude_deg = Some([v, 0.0, 0.0]),
        6 => s.reference.position[2] = v,
        7 => s.reference.heading = [v, v, 0.0],
        8 => s.gains.kp = v,
        9 => s.gains.kw = v,
        10 => {
            s.noise.enabled = true;
            s.noise.decay = v;
        }
        11 => {
            s.noise.enabled = true;
            s.noise.diffusion = v;
        }
        12 => s.lyapunov.c1 = v,
        13 => s.region.omega_max = v,
        _ => s.region.ep_max = v,
    }
}

#[test]
fn every_scenario_field_at_extreme_scales_finishes_and_stays_finite() {
    let mut runner = TestRunner::new(config(64));
    runner
        .run(&(0..15usize, extreme()), |(i, v)| {
            finishes_within(120, &format!("scenario field {i} = {v:e}"), move || {
                let mut s = Scenario::builtin("7.3.3").unwrap();
                set_scenario_field(&mut s, i, v);
                if s.validate_logged().is_err() {
                    return;
                }
                // A short flight: the scales, not the length, are under test.
                s.duration = s.duration.min(0.2).max(s.control_period);
                let Ok(sim) = Simulator::new(&s) else { return };
                let run = sim.run();
                for r in &run.log {
                    let nums = [r.psi, r.v1, r.v2, r.lyapunov, r.heading_projection, r.t];
                    assert!(
                        nums.iter().all(|x| x.is_finite()),
                        "field {i} = {v:e}: {nums:?}"
                    );
                    assert!(
                        r.p.iter()
                            .chain(&r.v)
                            .chain(&r.omega)
                            .chain(&r.omega_d)
                            .all(|x| x.is_finite())
                    );
                }
                let mut csv = Vec::new();
                run.write_csv(&mut csv).unwrap();
                let csv = String::from_utf8(csv).unwrap();
                assert!(
                    !csv.contains("inf") && !csv.contains("NaN"),
                    "field {i} = {v:e}"
                );
                let json = serde_json::to_string(&run.summary).unwrap();
                assert!(!json.contains("inf") && !json.contains("NaN"), "{json}");
            });
            Ok(())
        })
        .unwrap();
}
