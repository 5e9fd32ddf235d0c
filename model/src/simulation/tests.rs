//! Scenario validation, the log's size cap and the noise of Sec. 7.2.

use super::*;
use crate::platform::MAX_ROTORS;
use crate::so3::orthonormality_defect;

#[test]
fn builtins_validate_and_round_trip_through_toml() {
    for name in BUILTIN_SCENARIOS {
        let s = Scenario::builtin(name).unwrap();
        s.validate().unwrap();
        assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s, "{name}");
    }
    assert!(Scenario::builtin("7.3.4").is_none());
}

/// Sec. 7.2: saturation is on unless a scenario turns it off; a 200-byte name is still a name.
#[test]
fn omitted_fields_take_their_documented_defaults() {
    let base = Scenario::builtin("7.3.1").unwrap();
    let text: String = base
        .to_toml()
        .lines()
        .filter(|l| !l.starts_with("saturation"))
        .collect::<Vec<_>>()
        .join("\n");
    assert!(!text.contains("saturation"));
    assert!(Scenario::from_toml(&text).unwrap().saturation);
    let mut s = base.clone();
    s.name = "x".repeat(200);
    s.validate().unwrap();
}

#[test]
fn bad_fields_are_named() {
    let base = Scenario::builtin("7.3.1").unwrap();
    type Edit = Box<dyn Fn(&mut Scenario)>;
    let cases: Vec<(Edit, &str)> = vec![
        (Box::new(|s| s.duration = -1.0), "duration"),
        (Box::new(|s| s.control_period = f64::NAN), "control_period"),
        (Box::new(|s| s.control_period = 100.0), "control_period"),
        (Box::new(|s| s.substeps = 0), "substeps"),
        (Box::new(|s| s.gains.kr = 0.0), "gains.kr"),
        (
            Box::new(|s| s.initial.velocity[1] = f64::INFINITY),
            "initial.velocity",
        ),
        (
            Box::new(|s| {
                s.initial.attitude_matrix =
                    Some([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 1.0]])
            }),
            "initial.attitude_matrix",
        ),
        (
            Box::new(|s| {
                s.initial.attitude_deg = Some([1.0, 0.0, 0.0]);
                s.initial.attitude_matrix =
                    Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
            }),
            "initial.attitude_deg",
        ),
        (
            Box::new(|s| s.reference.heading = [0.0; 3]),
            "reference.heading",
        ),
        (Box::new(|s| s.noise.decay = 0.0), "noise.decay"),
        (Box::new(|s| s.noise.diffusion = -0.1), "noise.diffusion"),
        (Box::new(|s| s.lyapunov.c2 = -0.2), "lyapunov.c2"),
        (Box::new(|s| s.region.psi = 1.0), "region.psi"),
        (Box::new(|s| s.region.ep_max = 0.0), "region.ep_max"),
        (Box::new(|s| s.name = " ".into()), "name"),
        (Box::new(|s| s.name = "x".repeat(201)), "name"),
        (Box::new(|s| s.region.psi = 0.0), "region.psi"),
        (
            Box::new(|s| {
                s.duration = 0.004;
                s.control_period = 0.005;
            }),
            "control_period",
        ),
    ];
    for (mutate, field) in cases {
        let mut s = base.clone();
        mutate(&mut s);
        let err = s.validate().unwrap_err();
        assert_eq!(err.field(), field, "{err}");
    }
    // "Must not exceed": a duration of exactly one control period is allowed (one step).
    let mut one_step = base.clone();
    (one_step.duration, one_step.control_period) = (0.005, 0.005);
    one_step.validate().unwrap();
    // Unknown and mistyped fields in TOML name the key.
    let text = base
        .to_toml()
        .replace("duration = 25.0", "duration = 25.0\nspeed = 3");
    let err = Scenario::from_toml(&text).unwrap_err();
    assert_eq!(err.field(), "speed", "{err}");
    let text = base
        .to_toml()
        .replace("duration = 25.0", "duration = \"long\"");
    assert_eq!(Scenario::from_toml(&text).unwrap_err().field(), "duration");
    let text = base.to_toml().replace("c2 = 0.2", "c2 = [1]");
    assert_eq!(
        Scenario::from_toml(&text).unwrap_err().field(),
        "lyapunov.c2"
    );
    // A missing platform file is an I/O error naming the path.
    let mut s = base.clone();
    s.platform = "/nonexistent/platform.toml".into();
    assert!(
        Simulator::new(&s)
            .unwrap_err()
            .to_string()
            .contains("/nonexistent")
    );
}

#[test]
fn the_largest_accepted_log_fits_in_memory() {
    let bytes = (MAX_STEPS + 1) * std::mem::size_of::<LogRow>();
    assert!(
        bytes <= 8 << 30,
        "{MAX_STEPS} rows of {} B",
        std::mem::size_of::<LogRow>()
    );
}

#[test]
fn printed_reorienting_matrix_is_89_degrees_about_x() {
    // R(0) as printed in Sec. 7.3.3, to five decimals.
    let mut s = Scenario::builtin("7.3.3").unwrap();
    let exact = s.initial_attitude().unwrap();
    s.initial.attitude_deg = None;
    s.initial.attitude_matrix = Some([
        [1.0, 0.0, 0.0],
        [0.0, 0.01745, -0.99985],
        [0.0, 0.99985, 0.01745],
    ]);
    let printed = s.initial_attitude().unwrap();
    assert!(
        (printed - exact).norm() < 1e-5,
        "{}",
        (printed - exact).norm()
    );
    assert!(orthonormality_defect(&printed) < 1e-12);
}

#[test]
fn noise_reading_gives_the_printed_stationary_std() {
    let spec = NoiseSpec::default();
    assert!((spec.stationary_std() - 0.894_427).abs() < 1e-6);
    assert_eq!((spec.stationary_std() * 100.0).round() / 100.0, 0.89);
}

#[test]
fn the_same_seed_gives_the_same_noise_and_another_seed_does_not() {
    let spec = NoiseSpec {
        enabled: true,
        ..NoiseSpec::default()
    };
    let (mut a, mut b) = (
        OrnsteinUhlenbeck::new(&spec, 0.002, 4),
        OrnsteinUhlenbeck::new(&spec, 0.002, 4),
    );
    let mut c = OrnsteinUhlenbeck::new(&NoiseSpec { seed: 8, ..spec }, 0.002, 4);
    let mut differs = false;
    for _ in 0..100 {
        let (x, y, z) = (a.sample(), b.sample(), c.sample());
        assert_eq!(x, y);
        differs |= x != z;
        assert!(
            x.rows(4, MAX_ROTORS - 4).iter().all(|&v| v == 0.0),
            "padding stays zero"
        );
    }
    assert!(differs);
}

/// A run that starts beyond the divergence radius (10⁶ m) stops after its first period as diverged.
#[test]
fn a_run_beyond_the_divergence_radius_stops_at_once() {
    let mut sc = Scenario::builtin("7.3.1").unwrap();
    sc.duration = 1.0;
    let sim = Simulator::new(&sc).unwrap();
    let start = crate::State::at_rest(
        nalgebra::Vector3::new(2e6, 0.0, 0.0),
        nalgebra::Matrix3::identity(),
    );
    let summary = sim.run_from(&start, |_| {});
    let t = summary.diverged_at.expect("diverged");
    assert!((t - sc.control_period).abs() < 1e-12, "{t}");
}

/// Ψ(0) = 1 − cos 40° ≈ 0.23 for a 40° roll: above a region bound ψ = 0.1 the run leaves 𝒟 (6.12)
/// at t = 0 by "psi"; with ψ = 0.9 it does not leave by Ψ.
#[test]
fn the_region_exit_names_psi_when_psi_exceeds_its_bound() {
    for (bound, out) in [(0.1, true), (0.9, false)] {
        let mut sc = Scenario::builtin("7.3.1").unwrap();
        sc.duration = 0.1;
        sc.initial.attitude_deg = Some([40.0, 0.0, 0.0]);
        sc.initial.attitude_matrix = None;
        sc.region.psi = bound;
        let sim = Simulator::new(&sc).unwrap().run();
        let psi_exit = sim
            .summary
            .region
            .first_exit
            .as_ref()
            .is_some_and(|e| e.violated.contains(&"psi"));
        assert_eq!(
            psi_exit, out,
            "ψ = {bound}: {:?}",
            sim.summary.region.first_exit
        );
    }
}

/// A repeated extreme keeps the first instant it occurred, for the maximum and the minimum alike.
#[test]
fn peaks_keep_the_first_instant_of_a_repeated_extreme() {
    let (mut high, mut low) = (Peak::max(), Peak::min());
    for (t, v) in [(0.0, 1.0), (0.5, 2.0), (1.0, 2.0), (1.5, 0.5), (2.0, 0.5)] {
        high.raise(v, t);
        low.lower(v, t);
    }
    assert_eq!((high.value, high.t), (2.0, 0.5));
    assert_eq!((low.value, low.t), (0.5, 1.5));
}

/// Sec. 7.2's noise is added to the command: with saturation off, the applied input of every logged
/// instant is u_r plus the Ornstein–Uhlenbeck sample of that instant, replayed from the same seed.
#[test]
fn the_noise_is_added_to_the_commanded_input() {
    let mut sc = Scenario::builtin("7.3.1").unwrap();
    (sc.duration, sc.saturation, sc.noise.enabled) = (0.1, false, true);
    let sim = Simulator::new(&sc).unwrap();
    let run = sim.run();
    let n = run.n;
    let mut replay = OrnsteinUhlenbeck::new(&sc.noise, sc.control_period, n);
    let mut nonzero = 0;
    for row in &run.log {
        let x = replay.sample();
        for i in 0..n {
            let applied = row.u_commanded[i] + x[i];
            assert!(
                (row.u[i] - applied).abs() <= 1e-12 * applied.abs().max(1.0),
                "t = {}",
                row.t
            );
            nonzero += usize::from(x[i] != 0.0);
        }
    }
    assert!(nonzero > 100, "{nonzero}");
}

/// A relative platform path in a scenario file names a file beside the scenario (`base_dir`), not
/// beside the working directory: the same text read without a file cannot find it.
#[test]
fn a_relative_platform_path_is_resolved_beside_the_scenario_file() {
    let dir = std::env::temp_dir().join(format!("hoverproof-scenario-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let name = "relative-platform-quad.toml";
    let platform = crate::Platform::thesis_quadrotor();
    std::fs::write(dir.join(name), platform.to_toml()).unwrap();
    let mut s = Scenario::builtin("7.3.1").unwrap();
    s.platform = name.into();
    let file = dir.join("scenario.toml");
    std::fs::write(&file, s.to_toml()).unwrap();
    let loaded = Scenario::from_file(&file).unwrap().load_platform();
    let unanchored = Scenario::from_toml(&s.to_toml()).unwrap().load_platform();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(
        loaded.expect("found beside the scenario").rotors,
        platform.rotors
    );
    assert!(
        unanchored.is_err(),
        "{name} does not exist beside the working directory"
    );
}

/// substeps must be between 1 and 10⁴: both ends accepted, one past either refused, naming the field.
#[test]
fn substeps_are_refused_outside_one_to_ten_thousand() {
    let base = Scenario::builtin("7.3.1").unwrap();
    for (substeps, ok) in [
        (1, true),
        (10_000, true),
        (0, false),
        (10_001, false),
        (20_000, false),
    ] {
        let s = Scenario {
            substeps,
            ..base.clone()
        };
        match s.validate() {
            Ok(()) => assert!(ok, "{substeps} accepted"),
            Err(e) => assert!(!ok && e.field() == "substeps", "{substeps}: {e}"),
        }
    }
}

/// A run that starts spinning faster than the divergence limit on ω diverges at once on ω alone
/// (position and speed are those of rest, and the bounded moments cannot spin it down in one period).
#[test]
fn a_run_spinning_beyond_the_angular_speed_limit_stops_at_once() {
    let mut sc = Scenario::builtin("7.3.1").unwrap();
    sc.duration = 1.0;
    let sim = Simulator::new(&sc).unwrap();
    let mut start =
        crate::State::at_rest(nalgebra::Vector3::zeros(), nalgebra::Matrix3::identity());
    start.omega = nalgebra::Vector3::new(0.0, 0.0, 2e9); // twice the limit, 1e9 rad/s
    let summary = sim.run_from(&start, |_| {});
    let t = summary.diverged_at.expect("diverged");
    assert!((t - sc.control_period).abs() < 1e-12, "{t}");
}
