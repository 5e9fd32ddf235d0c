//! `hoverproof simulate --fail ROTOR@T [--reconfigure DELAY]` through the binary: the Y hexarotor run
//! of issue 17 recovers and draws its failure figures; misuse of the new flags exits 2 with one line
//! naming the flag. (The agreement with the static analysis over every example platform and every
//! single failure runs through the library: model/tests/failure_agreement.rs.)

use assert_cmd::Command;

fn hoverproof() -> Command {
    let mut c = Command::cargo_bin("hoverproof").unwrap();
    c.env("HOVERPROOF_THESIS", "/work/shared/thesis.txt");
    c.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    c
}

const Y_HEX: &str = "examples/platforms/y_hexarotor.toml";

#[test]
fn y_hexarotor_recovers_from_rotor_3_with_reconfiguration() {
    let dir = std::env::temp_dir().join(format!("hoverproof-fail-{}", std::process::id()));
    let out = dir.display().to_string();
    let run = hoverproof()
        .args(["simulate", "--platform", Y_HEX, "--fail", "3@2"])
        .args(["--reconfigure", "0.05", "--out", &out, "--json"])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let f = &summary["failure"];
    assert_eq!(f["rotor"], 3);
    assert_eq!(f["reconfiguration"]["status"], "applied");
    assert_eq!(f["recovery"]["recovered"], true);
    assert!(f["recovery"]["recovery_time"].as_f64().unwrap() > 0.0);
    assert_eq!(f["reduced_platform"]["b_hat"][2], 0.0);
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(record["failure"]["rotor"], 3);
    for name in ["failure_position", "failure_attitude", "failure_inputs"] {
        let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
        assert!(
            svg.contains("not a thesis figure") && svg.contains("rotor 3 fails"),
            "{name}"
        );
        assert!(svg.contains("reconfigured"), "{name}");
    }
    // The log shows rotor 3 at zero thrust from the failure on.
    let csv = std::fs::read_to_string(dir.join("log.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "thrust_3").unwrap();
    let at = |t: f64| -> f64 {
        let line = csv
            .lines()
            .skip(1)
            .find(|l| l.split(',').next().unwrap().parse::<f64>().unwrap() >= t)
            .unwrap();
        line.split(',').nth(col).unwrap().parse().unwrap()
    };
    assert!(at(1.0) > 1.0 && at(2.0) == 0.0 && at(15.0) == 0.0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn without_reconfiguration_the_same_failure_is_not_recovered() {
    let dir = std::env::temp_dir().join(format!("hoverproof-fail-kept-{}", std::process::id()));
    let out = dir.display().to_string();
    let run = hoverproof()
        .args([
            "simulate",
            "--platform",
            Y_HEX,
            "--fail",
            "3@2",
            "--duration",
            "10",
        ])
        .args(["--out", &out, "--json", "--no-figures"])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(
        summary["failure"]["reconfiguration"]["status"],
        "not_requested"
    );
    assert_eq!(summary["failure"]["recovery"]["recovered"], false);
    std::fs::remove_dir_all(&dir).ok();
}

/// Expects exit 2 and one `hoverproof:` line naming `flag`.
fn misuse(args: &[&str], flag: &str) {
    let out = hoverproof().args(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{args:?}: {stderr}");
    assert!(
        lines[0].starts_with("hoverproof: ") && lines[0].contains(flag),
        "{args:?}: {stderr}"
    );
}

#[test]
fn bad_failure_flags_exit_2_naming_the_flag() {
    fn sim<'a>(extra: &[&'a str]) -> Vec<&'a str> {
        let mut v = vec!["simulate", "--platform", Y_HEX, "--no-figures"];
        v.extend_from_slice(&["--out", "/tmp/hoverproof-fail-misuse"]);
        v.extend_from_slice(extra);
        v
    }
    misuse(&sim(&["--fail", "7@2"]), "--fail");
    misuse(&sim(&["--fail", "0@2"]), "--fail");
    misuse(&sim(&["--fail", "3@-1"]), "--fail");
    misuse(&sim(&["--fail", "3@nan"]), "--fail");
    misuse(&sim(&["--fail", "3@inf"]), "--fail");
    misuse(&sim(&["--fail", "3@100"]), "--fail");
    misuse(&sim(&["--fail", "3"]), "--fail");
    misuse(&sim(&["--fail", "x@2"]), "--fail");
    misuse(
        &sim(&["--fail", "3@2", "--reconfigure=-1"]),
        "--reconfigure",
    );
    misuse(
        &sim(&["--fail", "3@2", "--reconfigure", "nan"]),
        "--reconfigure",
    );
    misuse(&sim(&["--reconfigure", "0.05"]), "--fail");
    misuse(&sim(&["--fail", "3@2", "--monte-carlo", "3"]), "--fail");
}
