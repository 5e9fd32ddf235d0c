//! The manoeuvres of Sec. 7.3 end to end: pinned summaries, final errors, the noise model, and the
//! thesis law against Lee's (Sec. 5.4).

use model::AttitudeLaw;
use model::simulation::{
    BUILTIN_SCENARIOS, LeeFeedforward, NoiseSpec, OrnsteinUhlenbeck, Scenario, Section73Evidence,
    Simulation, Simulator, Summary,
};
use nalgebra::Vector3;

fn run(name: &str, edit: impl FnOnce(&mut Scenario)) -> Simulation {
    let mut sc = Scenario::builtin(name).expect("built in");
    edit(&mut sc);
    Simulator::new(&sc).expect("valid scenario").run()
}

/// Rounds every number to 6 significant digits and flushes |x| < 1e-8 to 0, so the snapshots pin
/// the physics, not the last bits of libm.
fn rounded(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() => {
                if x.abs() < 1e-8 {
                    return Value::from(0.0);
                }
                let digits = 5 - x.abs().log10().floor() as i32;
                let scale = 10f64.powi(digits);
                Value::from((x * scale).round() / scale)
            }
            _ => Value::Number(n),
        },
        Value::Array(a) => Value::Array(a.into_iter().map(rounded).collect()),
        Value::Object(o) => Value::Object(o.into_iter().map(|(k, v)| (k, rounded(v))).collect()),
        other => other,
    }
}

#[test]
fn manoeuvre_summaries_are_pinned() {
    for name in BUILTIN_SCENARIOS {
        let summary = run(name, |_| {}).summary;
        let value = rounded(serde_json::to_value(&summary).unwrap());
        insta::assert_json_snapshot!(format!("summary_{}", name.replace('.', "_")), value);
    }
}

#[test]
fn each_manoeuvre_ends_at_p_r_with_the_final_error_it_reports() {
    for name in BUILTIN_SCENARIOS {
        let sim = run(name, |_| {});
        let sc = &sim.scenario;
        let last = sim.log.last().unwrap();
        assert_eq!(
            sim.log.len(),
            sc.steps() + 1,
            "{name}: one row per control instant"
        );
        assert!(
            (last.t - sc.duration).abs() < 1e-9,
            "{name}: ends at the duration"
        );
        let error = (Vector3::from(last.p) - Vector3::from(sc.reference.position)).norm();
        let reported = sim.summary.final_errors.position_error;
        assert!(
            (error - reported).abs() < 1e-12,
            "{name}: reported {reported}, log says {error}"
        );
        assert!(error < 0.05, "{name}: final position error {error} m");
        assert!(sim.summary.final_errors.psi < 1e-6, "{name}: final Ψ");
        assert!(sim.summary.diverged_at.is_none());
        // Negative control: the same check rejects a run cut short before it converged.
        let short = run(name, |s| s.duration = 2.0);
        assert!(short.summary.final_errors.position_error > 0.05 || name == "7.3.3");
    }
}

#[test]
fn ou_noise_has_the_stationary_std_the_thesis_prints() {
    // Twelve independent processes at the 2 ms sampling of Sec. 7.2, 50 s burn-in (5 time constants)
    // then 1000 s each: about 12 × 50 effectively independent variance samples, so ±5 % is ~4σ.
    let measure = |spec: &NoiseSpec| {
        let mut ou = OrnsteinUhlenbeck::new(spec, 0.002, 12);
        for _ in 0..25_000 {
            ou.sample();
        }
        let (mut sum, mut sum_sq, mut count) = (0.0, 0.0, 0.0);
        for _ in 0..500_000 {
            let x = ou.sample();
            sum += x.sum();
            sum_sq += x.norm_squared();
            count += 12.0;
        }
        let mean = sum / count;
        (sum_sq / count - mean * mean).sqrt()
    };
    let within_5_percent_of_0_89 = |std: f64| (std / 0.89 - 1.0).abs() < 0.05;
    let spec = NoiseSpec {
        enabled: true,
        ..NoiseSpec::default()
    };
    let std = measure(&spec);
    eprintln!(
        "measured stationary std {std:.4} (theory {:.4})",
        spec.stationary_std()
    );
    assert!(within_5_percent_of_0_89(std), "measured {std}");
    // Negative control: reading the amplitude 0.2 as σ gives 0.447, which the same check rejects.
    let amplitude_only = NoiseSpec {
        diffusion: 0.2,
        ..spec.clone()
    };
    assert!(!within_5_percent_of_0_89(measure(&amplitude_only)));
}

#[test]
fn noise_is_seeded_and_negligible_at_the_scale_of_u() {
    let noisy = |seed| {
        run("7.3.1", |s| {
            s.noise.enabled = true;
            s.noise.seed = seed;
        })
    };
    let (a, b, c) = (noisy(7), noisy(7), noisy(8));
    assert_eq!(a.summary, b.summary, "same seed, same run");
    assert_ne!(a.summary, c.summary, "another seed, another run");
    let clean = run("7.3.1", |_| {});
    let diff =
        (a.summary.final_errors.position_error - clean.summary.final_errors.position_error).abs();
    assert!(
        diff < 1e-2,
        "σ ≈ 0.89 on u ≈ 1000 moves the end point by {diff} m"
    );
    assert!(
        a.log.iter().zip(&clean.log).any(|(x, y)| x.u != y.u),
        "noise reached u"
    );
}

#[test]
fn saturation_clamps_only_when_on() {
    let on = run("7.3.3", |_| {});
    assert!(on.summary.saturated_fraction > 0.0);
    let limits = [0.0, 15.0];
    for row in &on.log {
        assert!(
            row.thrust[..4]
                .iter()
                .all(|&f| f >= limits[0] - 1e-9 && f <= limits[1] + 1e-9)
        );
    }
    let off = run("7.3.3", |s| s.saturation = false);
    assert_eq!(off.summary.saturated_fraction, 0.0);
    assert!(off.log.iter().all(|r| r.u == r.u_commanded));
    assert!(
        off.log.iter().any(|r| r.thrust[1] < 0.0),
        "unsaturated, rotor 2 is commanded below zero"
    );
}

#[test]
fn substeps_converge_to_the_same_flight() {
    let one = run("7.3.2", |_| {}).summary;
    let four = run("7.3.2", |s| s.substeps = 4).summary;
    let d = (Vector3::from(one.final_errors.p) - Vector3::from(four.final_errors.p)).norm();
    assert!(d < 1e-4, "{d}");
    assert!((one.max_psi.value - four.max_psi.value).abs() < 1e-4);
}

/// Sec. 5.4 argues that Lee's law (5.24) keeps exciting the spurious force through the circularity
/// τ̃_r → spurious force → ḟ_r → ω_d, ω̇_d → τ̃_r, while the thesis law (5.10) lets it vanish.
#[test]
fn thesis_law_against_lee_law() {
    let lee = |name, ff| {
        run(name, |s| {
            s.controller = AttitudeLaw::Lee;
            s.lee_feedforward = ff;
        })
        .summary
    };
    for name in BUILTIN_SCENARIOS {
        let thesis = run(name, |_| {}).summary;
        // With ω̇_d by backward difference at 500 Hz the sampled loop closes through the previous
        // input's acceleration and Lee's law loses the hover: saturated most of the time, far from p_r.
        let full = lee(name, LeeFeedforward::BackwardDifference);
        assert!(
            full.saturated_fraction > 0.5,
            "{name}: {}",
            full.saturated_fraction
        );
        assert!(full.final_errors.position_error > 1.0, "{name}");
        assert!(
            full.spurious_force_integral > 10.0 * thesis.spurious_force_integral,
            "{name}"
        );
        // Without ω̇_d, Lee's law converges as well and excites the spurious force only slightly
        // more than the thesis law (a few per cent over the manoeuvre).
        let velocity_only = lee(name, LeeFeedforward::AngularVelocityOnly);
        assert!(velocity_only.final_errors.position_error < 0.05, "{name}");
        let ratio = velocity_only.spurious_force_integral / thesis.spurious_force_integral;
        eprintln!(
            "{name}: ∫‖f_s‖ Lee(ω_d only)/thesis = {ratio:.4}; Lee(full) = {:.1} vs {:.3} N s",
            full.spurious_force_integral, thesis.spurious_force_integral
        );
        assert!(ratio > 1.0 && ratio < 1.1, "{name}: ratio {ratio}");
        assert!(thesis.final_errors.position_error < 0.05);
    }
}

#[test]
fn section_7_3_evidence_is_consistent_with_the_runs() {
    let e = Section73Evidence::compute().unwrap();
    assert!((e.initial_psi_7_3_3.computed - (1.0 - 89f64.to_radians().cos())).abs() < 1e-12);
    assert_eq!(e.max_psi.len(), 3);
    let s3: &Summary = &e.summaries[2];
    assert_eq!(e.max_psi[2].max_psi, s3.max_psi);
    assert_eq!(e.rotors_off_7_3_3.claimed_off, vec![2, 3]);
    assert_eq!(
        e.heading_projection_peak_7_3_2.computed,
        e.summaries[1].heading_projection_max.value
    );
    assert_eq!(e.inputs_within_limits_7_3_1.thrust_limits, [0.0, 15.0]);
    // Sec. 7.3.2 (thesis l. 1584) prints the heading projection's peak "close to 0.6" and its
    // minimum "approximately -0.2" (negative: braking); each beside the computed one of run 2.
    let (peak, min) = (
        &e.heading_projection_peak_7_3_2,
        &e.heading_projection_min_7_3_2,
    );
    assert_eq!((peak.printed, min.printed), (0.6, -0.2));
    assert_eq!(min.computed, e.summaries[1].heading_projection_min.value);
    assert_eq!(e.initial_psi_7_3_3.printed, 0.985);
}

#[test]
fn example_scenario_files_are_the_builtins() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/scenarios");
    for name in BUILTIN_SCENARIOS {
        let path = dir.join(format!("{name}.toml"));
        if std::env::var_os("HOVERPROOF_WRITE_SCENARIOS").is_some() {
            let header = format!(
                "# {}\n# Built into `hoverproof simulate --scenario {name}`; edit a copy to fly your own.\n\n",
                Scenario::builtin(name).unwrap().description
            );
            std::fs::write(&path, header + &Scenario::builtin(name).unwrap().to_toml()).unwrap();
        }
        let mut from_file = Scenario::from_file(&path).unwrap();
        from_file.base_dir = None;
        assert_eq!(
            from_file,
            Scenario::builtin(name).unwrap(),
            "{}",
            path.display()
        );
    }
}

/// The log's CSV carries each rotor's saturation flags as 0/1 columns `sat_low_i`, `sat_high_i`, the
/// bits of the log row (Sec. 7.3.3's start has rotors 2 and 3 at their lower limit, so both values
/// occur), and one line per control instant under the header.
#[test]
fn the_csv_saturation_columns_are_the_log_s_bits() {
    let sim = run("7.3.3", |s| s.duration = 0.1);
    let mut csv = Vec::new();
    sim.write_csv(&mut csv).unwrap();
    let csv = String::from_utf8(csv).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), sim.log.len());
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut seen = [false; 2];
    for (row, r) in rows.iter().zip(&sim.log) {
        for i in 0..4 {
            let low = f64::from((r.saturated_low >> i) & 1);
            let high = f64::from((r.saturated_high >> i) & 1);
            assert_eq!(
                row[column(&format!("sat_low_{}", i + 1))],
                low,
                "t = {}",
                r.t
            );
            assert_eq!(
                row[column(&format!("sat_high_{}", i + 1))],
                high,
                "t = {}",
                r.t
            );
            seen[low as usize] = true;
        }
    }
    assert_eq!(seen, [true, true], "both flag values occur");
}
