//! `hoverproof gains` as a user runs it: the text (verdict first, labels, units) and the JSON
//! (named fields, explicit status; docs/gains-json.md) pinned by snapshots, and `--map` writing
//! what it says.

use assert_cmd::Command;

fn hoverproof() -> Command {
    let mut c = Command::cargo_bin("hoverproof").unwrap();
    c.env("HOVERPROOF_THESIS", "/work/shared/thesis.txt");
    c
}

fn run(args: &[&str]) -> String {
    let o = hoverproof().args(args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

#[test]
fn gains_text_speaks_the_fields_words() {
    let text = run(&["gains"]);
    assert!(
        text.starts_with(
            "gains (7.6) on the thesis quadrotor (Table 7.1): NOT admissible — (6.11) fails"
        ),
        "{text}"
    );
    insta::assert_snapshot!("gains_text_thesis", text);
}

#[test]
fn gains_json_is_plain_objects() {
    let text = run(&["gains", "--json"]);
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    // The revision changes with every commit: not part of the snapshot.
    v["tool"] = serde_json::json!("<redacted>");
    assert_eq!(v["verdict"]["admissibility"], "certified_not");
    assert_eq!(v["c1_interval"]["status"], "nonempty");
    assert_eq!(v["statements"][0]["w2_statement"], "rederived");
    for wrapper in [
        "\"Ok\"",
        "\"Err\"",
        "\"Some\"",
        "\"Final\"",
        "\"Printed\"",
        "\"DetW1\"",
    ] {
        assert!(!text.contains(wrapper), "{wrapper} in the JSON");
    }
    insta::assert_snapshot!(
        "gains_json_thesis",
        serde_json::to_string_pretty(&v).unwrap()
    );
}

#[test]
fn gains_json_file_and_text() {
    let d = tempfile::tempdir().unwrap();
    let f = d.path().join("deep").join("g.json");
    let text = run(&["gains", "--json", f.to_str().unwrap()]);
    assert!(text.starts_with("gains (7.6)"), "the text stays on stdout");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&f).unwrap()).unwrap();
    assert_eq!(v["verdict"]["admissible"], false);
}

#[test]
fn gains_map_says_what_it_wrote_and_draws_axes() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("maps");
    let text = run(&["gains", "--map", "c1", "--out", out.to_str().unwrap()]);
    for f in ["c1_0.csv", "c1_0.svg"] {
        assert!(
            text.contains(&format!("wrote {}", out.join(f).display())),
            "{text}"
        );
    }
    let svg = std::fs::read_to_string(out.join("c1_0.svg")).unwrap();
    for needle in [
        "k_p [N/m]",
        "k_v [N·s/m]",
        "c1^max [kg/s]",
        "grey: interval empty",
    ] {
        assert!(svg.contains(needle), "{needle} missing from the map");
    }
    // --json naming one of the map's own files is refused before the work.
    let o = hoverproof()
        .args([
            "gains",
            "--map",
            "c1",
            "--out",
            out.to_str().unwrap(),
            "--json",
        ])
        .arg(out.join("c1_0.svg"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("same file"));
}

#[test]
fn classify_json_takes_a_file_like_every_command() {
    let d = tempfile::tempdir().unwrap();
    let f = d.path().join("a").join("c.json");
    let text = run(&["classify", "--json", f.to_str().unwrap()]);
    assert!(text.contains("platform:"), "text on stdout: {text}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&f).unwrap()).unwrap();
    assert!(v["analysis"].is_object());
    // Bare --json and `-` are stdout, text off.
    for args in [
        &["classify", "--json"][..],
        &["classify", "--json", "-"][..],
    ] {
        let out = run(args);
        assert!(
            serde_json::from_str::<serde_json::Value>(&out).is_ok(),
            "{out}"
        );
    }
}
