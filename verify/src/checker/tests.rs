//! Tampering tests: each edit must be rejected, naming the step; re-sealed edits (a fresh content
//! hash) must still fail on the mathematics.

use std::sync::OnceLock;

use bounds::certify::certificate::Certificate;
use bounds::certify::region::{Leaf, LeafVerdict};
use bounds::certify::{CertifyOptions, certify};
use model::{Gains, Platform};

use super::*;

fn cert() -> Certificate {
    static CERT: OnceLock<Certificate> = OnceLock::new();
    CERT.get_or_init(|| {
        certify(
            &Platform::thesis_quadrotor(),
            &Gains::THESIS,
            &CertifyOptions::small(),
            &|_| {},
        )
        .expect("certified")
        .certificate
    })
    .clone()
}

fn step_of(r: Result<CheckedValues, CheckError>) -> &'static str {
    match r {
        Err(CheckError::Failed { step, .. }) => step,
        other => panic!("expected a failed step, got {other:?}"),
    }
}

#[test]
fn the_certifiers_file_passes() {
    let v = check(&cert()).expect("the certificate holds");
    assert!(v.c > 0.0 && v.boxes >= 1);
}

/// The checker's first-order path (the mean-value matrix Σ_k Δt_k Dh(t_k-piece) of each box, summed
/// over the t pieces): a certificate made without the second-order test lists only first-order
/// boxes, and the checker re-proves each of them.
#[test]
fn a_first_order_certificate_passes() {
    let mut opts = CertifyOptions::small();
    opts.region.second_order = false;
    let c = certify(
        &Platform::thesis_quadrotor(),
        &Gains::THESIS,
        &opts,
        &|_| {},
    )
    .expect("certified")
    .certificate;
    assert!(c.boxes.iter().any(|b| b.verdict == LeafVerdict::Decreasing));
    assert!(
        c.boxes
            .iter()
            .all(|b| b.verdict != LeafVerdict::DecreasingSecondOrder)
    );
    let v = check(&c).expect("the first-order certificate holds");
    assert!(v.c > 0.0);
}

#[test]
fn an_edit_without_a_new_hash_is_caught_by_the_hash() {
    let mut c = cert();
    c.tool_version = "0.0.0".into();
    assert_eq!(step_of(check(&c)), "content hash");
}

#[test]
fn a_changed_entry_of_p_is_rejected() {
    let mut c = cert();
    let v: f64 = c.lyapunov_factor[11][11].parse().unwrap();
    c.lyapunov_factor[11][11] = format!("{:?}", v * 100.0);
    let c = c.seal();
    let s = step_of(check(&c));
    assert!(["LES", "decreasing boxes"].contains(&s), "{s}");
}

#[test]
fn an_entry_above_the_diagonal_is_rejected() {
    let mut c = cert();
    c.lyapunov_factor[0][5] = "0.5".into();
    assert_eq!(step_of(check(&c.seal())), "P positive definite");
}

#[test]
fn a_larger_c_is_rejected() {
    let mut c = cert();
    let v: f64 = c.c.parse().unwrap();
    c.c = format!("{:?}", 2.0 * v);
    assert_eq!(step_of(check(&c.seal())), "coverage");
    // Enlarging the root cube too: the boxes no longer prove the decrease.
    let mut c = cert();
    c.c = format!("{:?}", 1e4 * v);
    c.root_half_width = format!("{:?}", (1e4 * v).sqrt() * 1.001);
    assert!(check(&c.seal()).is_err());
}

#[test]
fn a_sign_flip_is_rejected() {
    let mut c = cert();
    let v: f64 = c.lyapunov_factor[3][3].parse().unwrap();
    c.lyapunov_factor[3][3] = format!("{:?}", -v);
    assert_eq!(step_of(check(&c.seal())), "P positive definite");
    let mut c = cert();
    c.lambda = format!("-{}", c.lambda);
    assert_eq!(step_of(check(&c.seal())), "decay rate");
}

#[test]
fn a_missing_box_is_rejected() {
    let mut c = cert();
    // Replace the partition by one half of its first box: the other half is a hole.
    let mut path = c.boxes[0].path.clone();
    path.push(0);
    c.boxes = vec![Leaf {
        path,
        verdict: LeafVerdict::Decreasing,
    }];
    if c.boxes.len() == 1 {
        assert_eq!(step_of(check(&c.clone().seal())), "coverage");
    }
    let mut c = cert();
    c.boxes.clear();
    assert_eq!(step_of(check(&c.seal())), "coverage");
}

#[test]
fn a_second_order_box_relabelled_first_order_is_rejected() {
    // Negative control of the second-order step: the first-order test does not close where only the
    // centred form does, so the same partition with the labels swapped fails.
    let mut c = cert();
    let mut swapped = 0;
    for b in c.boxes.iter_mut() {
        if b.verdict == LeafVerdict::DecreasingSecondOrder {
            b.verdict = LeafVerdict::Decreasing;
            swapped += 1;
        }
    }
    assert!(swapped > 0, "the test certificate has second-order boxes");
    assert_eq!(step_of(check(&c.seal())), "decreasing boxes");
}

#[test]
fn a_box_falsely_listed_outside_is_rejected() {
    let mut c = cert();
    for b in c.boxes.iter_mut() {
        b.verdict = LeafVerdict::Outside;
    }
    assert_eq!(step_of(check(&c.seal())), "outside boxes");
}

#[test]
fn a_changed_gain_or_platform_is_rejected() {
    let mut c = cert();
    c.gains[3] = "-0.7".into();
    assert_eq!(step_of(check(&c.seal())), "gains");
    let mut c = cert();
    c.gains[3] = "0.07".into();
    let s = step_of(check(&c.seal()));
    assert!(["LES", "decreasing boxes"].contains(&s), "{s}");
    let mut c = cert();
    c.platform_toml = c.platform_toml.replacen("mass = ", "mass = 1", 1);
    let s = step_of(check(&c.seal()));
    assert!(
        [
            "platform",
            "equilibrium",
            "equilibrium box",
            "LES",
            "decreasing boxes"
        ]
        .contains(&s),
        "{s}"
    );
    let mut c = cert();
    c.gains[0] = "0.56".into();
    assert_eq!(step_of(check(&c)), "content hash");
}

#[test]
fn an_unreadable_file_is_not_a_failed_certificate() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("c.json");
    std::fs::write(&p, "{ not json").unwrap();
    assert!(matches!(check_file(&p), Err(CheckError::Unreadable(_))));
    assert!(matches!(
        check_file(&dir.path().join("missing.json")),
        Err(CheckError::Unreadable(_))
    ));
    std::fs::write(&p, cert().to_json()).unwrap();
    assert!(check_file(&p).is_ok());
}

/// The equilibrium box must be re-proved by the checker's own Krawczyk test: moved off the zero by
/// three of its widths, collapsed to the f64 point x = 0 (which is an equilibrium only up to
/// rounding), or turned inside out, it is rejected at that step.
#[test]
fn a_moved_or_collapsed_equilibrium_box_is_rejected() {
    let parse = |s: &str| s.parse::<f64>().unwrap();
    let mut moved = cert();
    for i in 0..12 {
        let (lo, hi) = (
            parse(&moved.equilibrium_box.lower[i]),
            parse(&moved.equilibrium_box.upper[i]),
        );
        let shift = 3.0 * (hi - lo);
        moved.equilibrium_box.lower[i] = format!("{:?}", lo + shift);
        moved.equilibrium_box.upper[i] = format!("{:?}", hi + shift);
    }
    assert_eq!(step_of(check(&moved.seal())), "equilibrium box");
    let mut point = cert();
    point.equilibrium_box.lower = vec!["0.0".into(); 12];
    point.equilibrium_box.upper = vec!["0.0".into(); 12];
    assert_eq!(step_of(check(&point.seal())), "equilibrium box");
    let mut inverted = cert();
    std::mem::swap(
        &mut inverted.equilibrium_box.lower,
        &mut inverted.equilibrium_box.upper,
    );
    assert_eq!(step_of(check(&inverted.seal())), "equilibrium box");
}

/// A file of an older format is refused at the format step, with the reason, before its fields are
/// parsed.
#[test]
fn an_older_format_is_refused_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("old.json");
    let mut v: serde_json::Value = serde_json::from_str(&cert().to_json()).unwrap();
    v["format"] = "hoverproof-certificate/2".into();
    v.as_object_mut().unwrap().remove("equilibrium_box");
    std::fs::write(&p, v.to_string()).unwrap();
    match check_file(&p) {
        Err(CheckError::Failed { step, detail }) => {
            assert_eq!(step, "format");
            assert!(detail.contains("older format"), "{detail}");
        }
        other => panic!("{other:?}"),
    }
    // A newer tag is refused too, but not called older.
    v["format"] = "hoverproof-certificate/9".into();
    std::fs::write(&p, v.to_string()).unwrap();
    match check_file(&p) {
        Err(CheckError::Failed { step, detail }) => {
            assert_eq!(step, "format");
            assert!(!detail.contains("older"), "{detail}");
        }
        other => panic!("{other:?}"),
    }
}

/// The inner radius must pay for the residual h(0) ≠ 0: each box's margin must exceed 2‖h(0)‖/ρ. A
/// file claiming the decrease down to a far smaller ρ (1e-200) is rejected at the boxes — which a
/// checker that bounded ‖h(0)‖ by 0 would accept (a pass-1 mutation survivor, 2026-12-17).
#[test]
fn an_inner_radius_too_small_for_the_residual_is_rejected() {
    let mut c = cert();
    c.inner_radius = "1e-200".into();
    assert_eq!(step_of(check(&c.seal())), "decreasing boxes");
}

/// The message a user reads names the failing step and says what failed.
#[test]
fn a_failure_message_names_the_step_and_the_reason() {
    let mut c = cert();
    c.lambda = format!("{:?}", -1.0);
    let e = check(&c.seal()).unwrap_err();
    let text = e.to_string();
    assert!(text.starts_with("step 'decay rate' fails: "), "{text}");
    assert!(text.contains("λ must be > 0"), "{text}");
    let u = CheckError::Unreadable("x.json: nope".into()).to_string();
    assert_eq!(u, "unreadable certificate: x.json: nope");
}
