//! `hoverproof certify` and `hoverproof check` as a user runs them (issue 14): exit codes and one-line
//! messages. Tiny budgets only.

use assert_cmd::Command;

fn hoverproof() -> Command {
    Command::cargo_bin("hoverproof").unwrap()
}

#[test]
fn certify_writes_a_certificate_that_check_accepts_and_a_tampered_one_it_rejects() {
    let dir = tempfile::tempdir().unwrap();
    let cert = dir.path().join("c.json");
    let out = hoverproof()
        .args(["certify", "--max-boxes", "4", "--samples", "2000", "--json"])
        .arg(&cert)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("largest attitude error at rest"),
        "{stdout}"
    );
    assert!(
        stdout.contains("vs sampled c") && stdout.contains("2000 samples"),
        "the sampled comparison is printed: {stdout}"
    );
    let ok = hoverproof().arg("check").arg(&cert).output().unwrap();
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    // A larger c (the hash is left stale: some step must fail, with exit 1 and one line).
    let text = std::fs::read_to_string(&cert).unwrap();
    let tampered = dir.path().join("t.json");
    std::fs::write(&tampered, text.replacen("\"c\": \"", "\"c\": \"9", 1)).unwrap();
    let bad = hoverproof().arg("check").arg(&tampered).output().unwrap();
    assert_eq!(bad.status.code(), Some(1));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("step '"), "{err}");
}

#[test]
fn misuse_exits_2_naming_the_argument() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.json");
    let out = hoverproof().arg("check").arg(&missing).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.json"));
    let out = hoverproof()
        .args(["certify", "--lambda-fraction", "2"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--lambda-fraction"));
    let out = hoverproof()
        .args(["certify", "--gains", "1,2"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// The certificates the test suite produces: `CertifyOptions::small()` (the bounds tests, the
/// checker's tamper tests), `CertifyOptions::audit()` (the audit's bottom line) and the CLI's
/// `--max-boxes 4` of this file.
fn certificates_of_the_tests() -> Vec<(&'static str, bounds::certify::certificate::Certificate)> {
    use bounds::certify::{CertifyOptions, certify};
    let mut tiny = CertifyOptions::default();
    tiny.region.max_boxes = 4;
    [
        ("small", CertifyOptions::small()),
        ("audit", CertifyOptions::audit()),
        ("--max-boxes 4", tiny),
    ]
    .into_iter()
    .map(|(name, o)| {
        let c = certify(
            &model::Platform::thesis_quadrotor(),
            &model::Gains::THESIS,
            &o,
            &|_| {},
        )
        .expect("certified");
        (name, c.certificate)
    })
    .collect()
}

fn simulator(
    set: &verify::cmd::certify::flight::CertifiedSet,
    duration: f64,
) -> model::simulation::Simulator {
    use verify::cmd::certify::flight::hover_scenario;
    let mut stable = set.clone();
    stable.gains = model::Gains::THESIS;
    let mut sim =
        model::simulation::Simulator::new(&hover_scenario(&stable, "thesis", duration)).unwrap();
    // A scenario refuses k ≤ 0; the negative controls swap such gains into the built controller.
    sim.controller = sim.controller.with_gains(&set.gains);
    sim
}

/// Issue 14: every certificate the tests produce passes the independent simulation test — seeded
/// starts on V = c, just inside and throughout {V ≤ c}, flown by the model's simulator, converge
/// with V non-increasing at every step and within the certified rate V(0)e^(−λt).
#[test]
fn every_certificate_the_tests_produce_passes_the_simulation_test() {
    use verify::cmd::certify::flight::{CertifiedSet, fly};
    for (name, cert) in certificates_of_the_tests() {
        let set = CertifiedSet::from_certificate(&cert).unwrap();
        let report = fly(&simulator(&set, 10.0), &set, 9, 5).unwrap();
        assert_eq!(report.flights.len(), 9);
        assert!(
            report.failures().is_empty(),
            "{name}: {:?}",
            report.failures()
        );
        for f in &report.flights {
            assert!(f.v_final_ratio < (-5.0 * set.lambda).exp(), "{name}: {f:?}");
        }
    }
}

/// Negative control of the simulation test: the same set claimed for a destabilising gain set
/// (k_ω < 0) fails it.
#[test]
fn a_set_claimed_for_an_unstable_loop_fails_the_simulation_test() {
    use verify::cmd::certify::flight::{CertifiedSet, fly};
    let (_, cert) = certificates_of_the_tests().remove(0);
    let mut set = CertifiedSet::from_certificate(&cert).unwrap();
    set.gains.kw = -0.7;
    let report = fly(&simulator(&set, 10.0), &set, 6, 5).unwrap();
    assert!(!report.failures().is_empty());
}

/// Issue 14 §7: on the sampled points of the zoomed slices, every Monte-Carlo start inside the
/// certified set converges (the certified set sits inside the converged one); negative control:
/// with k_ω < 0 the same check finds certified starts that do not converge.
#[test]
fn the_certified_set_sits_inside_the_converged_one_on_the_sampled_points() {
    use verify::cmd::certify::figure::{SliceKind, panel};
    use verify::cmd::certify::flight::CertifiedSet;
    let (_, cert) = certificates_of_the_tests().remove(0);
    let set = CertifiedSet::from_certificate(&cert).unwrap();
    let sim = simulator(&set, 30.0);
    let hidden = indicatif::ProgressBar::hidden();
    for slice in [SliceKind::Attitude, SliceKind::Position] {
        let p = panel(&sim, &set, slice, true, 24, 3, &hidden);
        let (n, _, inside, inside_converged) = p.counts();
        assert_eq!(n, 24);
        assert!(inside >= 3, "{slice:?}: only {inside} starts inside");
        assert_eq!(inside_converged, inside, "{slice:?}");
        assert!(inside < n, "{slice:?}: the panel must show the boundary");
    }
    let mut unstable = set.clone();
    unstable.gains.kw = -0.7;
    let sim = simulator(&unstable, 30.0);
    let p = panel(&sim, &unstable, SliceKind::Attitude, true, 24, 3, &hidden);
    let (_, _, inside, inside_converged) = p.counts();
    assert!(inside > 0 && inside_converged < inside);
}

/// `certify --out DIR` writes the certificate and certified_region.svg and prints both paths and
/// the simulation test's verdict.
#[test]
fn certify_out_writes_the_figure_and_the_simulation_test() {
    let dir = tempfile::tempdir().unwrap();
    let out = hoverproof()
        .args([
            "certify",
            "--max-boxes",
            "4",
            "--samples",
            "0",
            "--mc-samples",
            "6",
            "--flights",
            "3",
            "--duration",
            "5",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let svg = dir.path().join("certified_region.svg");
    assert!(
        stdout.contains(&format!("figure: {}", svg.display())),
        "{stdout}"
    );
    assert!(stdout.contains("simulation test: 3 starts"), "{stdout}");
    assert!(stdout.contains("all converge"), "{stdout}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("drawn to scale") && text.contains("<svg"));
    assert!(dir.path().join("certificate.json").exists());
}
