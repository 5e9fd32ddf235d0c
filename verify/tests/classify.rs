//! Pins `hoverproof classify --json` for every example platform: the JSON is built by the library call
//! behind `--json` (`verify::cmd::classify::classify`), so a change in any rank, classification, hover
//! condition or hover point shows up as a snapshot diff.

use model::Platform;
use model::analysis::HoverOptions;
use serde_json::{Value, json};
use verify::cmd::classify::{FailureTable, classify};

fn example(name: &str) -> Platform {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/platforms")
        .join(format!("{name}.toml"));
    Platform::from_file(&path).unwrap()
}

fn report(name: &str) -> serde_json::Value {
    let out = classify(
        &example(name),
        &[],
        FailureTable::Skip,
        &HoverOptions::default(),
    )
    .unwrap();
    basis_invariant(serde_json::to_value(out).unwrap())
}

/// The snapshot pins what the analysis means, not how the eigensolver happened to pick a basis: a basis of
/// a subspace is only defined up to rotation (and order) when singular values repeat, so every `basis` and
/// the two blocks of `t = [A2 B2]` (3.2) are replaced by their orthogonal projectors, and round-off
/// (|x| < 1e-12) is written as 0.
fn basis_invariant(mut v: Value) -> Value {
    normalise(&mut v);
    v
}

fn normalise(v: &mut Value) {
    match v {
        Value::Number(x) if x.as_f64().is_some_and(|f| f.abs() < 1e-12 && f != 0.0) => {
            *v = json!(0.0);
        }
        Value::Array(items) => items.iter_mut().for_each(normalise),
        Value::Object(map) => {
            if let Some(basis) = map.get("basis").map(rows) {
                map.insert("basis".into(), projector(&basis));
            }
            if let (Some(t), Some(a2)) = (map.get("t").map(rows), map.get("a2_columns")) {
                let a2 = a2.as_u64().unwrap() as usize;
                let columns = |range: std::ops::Range<usize>| -> Vec<Vec<f64>> {
                    range
                        .map(|j| t.iter().map(|row| row[j]).collect())
                        .collect()
                };
                let n = t.first().map_or(0, Vec::len);
                map.remove("t");
                map.insert("t_a2_projector".into(), projector(&columns(0..a2)));
                map.insert("t_b2_projector".into(), projector(&columns(a2..n)));
            }
            map.values_mut().for_each(normalise);
        }
        _ => {}
    }
}

fn rows(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

/// Σ v vᵀ over the basis vectors, rounded to 9 decimals so round-off in the basis does not show.
fn projector(basis: &[Vec<f64>]) -> Value {
    let dim = basis.first().map_or(0, Vec::len);
    let entry = |i: usize, j: usize| {
        let p: f64 = basis.iter().map(|b| b[i] * b[j]).sum();
        let r = (p * 1e9).round() / 1e9;
        if r == 0.0 { 0.0 } else { r }
    };
    json!(
        (0..dim)
            .map(|i| (0..dim).map(|j| entry(i, j)).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    )
}

#[test]
fn thesis_quadrotor() {
    let r = report("thesis_quadrotor");
    assert_eq!(r["analysis"]["classification"]["table_3_1"], "PC & SD1");
    insta::assert_json_snapshot!("classify_thesis_quadrotor", r);
}

#[test]
fn standard_quadrotor() {
    insta::assert_json_snapshot!("classify_standard_quadrotor", report("standard_quadrotor"));
}

#[test]
fn standard_hexarotor() {
    insta::assert_json_snapshot!("classify_standard_hexarotor", report("standard_hexarotor"));
}

#[test]
fn star_hexarotor_tilted() {
    insta::assert_json_snapshot!(
        "classify_star_hexarotor_tilted",
        report("star_hexarotor_tilted")
    );
}

#[test]
fn y_hexarotor() {
    insta::assert_json_snapshot!("classify_y_hexarotor", report("y_hexarotor"));
}

#[test]
fn tilted_pentarotor() {
    insta::assert_json_snapshot!("classify_tilted_pentarotor", report("tilted_pentarotor"));
}

#[test]
fn star_hexarotor_failure_table() {
    let out = classify(
        &example("star_hexarotor_tilted"),
        &[],
        FailureTable::SinglesAndPairs,
        &HoverOptions::default(),
    )
    .unwrap();
    let rows = out.failures.as_ref().unwrap();
    assert_eq!(rows.len(), 6 + 15);
    insta::assert_json_snapshot!(
        "failures_star_hexarotor_tilted",
        basis_invariant(serde_json::to_value(rows).unwrap())
    );
}

#[test]
fn failed_rotors_and_bad_input() {
    let p = Platform::thesis_quadrotor();
    let out = classify(&p, &[3], FailureTable::Skip, &HoverOptions::default()).unwrap();
    assert_eq!(out.analysis.controllable, vec![1, 2, 4]);
    assert!(!out.analysis.statically_hoverable, "a result, not an error");
    let e = classify(&p, &[7], FailureTable::Skip, &HoverOptions::default()).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().starts_with("fail:"), "{e}");
}
