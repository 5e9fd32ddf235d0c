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
        .args(["certify", "--max-boxes", "4", "--json"])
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
