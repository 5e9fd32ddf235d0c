//! Test support shared by `tests/audit.rs` (the reviewed snapshots) and the lib's
//! `mutants_snapshot` module (one file, included by both with `#[path]`, so the two rewritings
//! cannot drift apart: a divergence would fail the mutation snapshot on clean code).

/// Rewrites the computed numbers of `s` (those printed with an exponent or three or more decimals; labels
/// such as "(4.3)" or "7.3.1" stay) in a platform-stable form: |x| < 1e-12 as "≈0", others to 3
/// significant digits.
pub fn stable_numbers(s: &str) -> String {
    let number = regex::Regex::new(r"-?\d+(\.\d+)?(e[-+]?\d+)?").unwrap();
    number
        .replace_all(s, |caps: &regex::Captures| {
            let text = &caps[0];
            let decimals = caps.get(1).map_or(0, |f| f.as_str().len() - 1);
            let computed = caps.get(2).is_some() || decimals >= 3;
            match text.parse::<f64>() {
                Ok(x) if computed && x.abs() < 1e-12 => "≈0".to_string(),
                Ok(x) if computed => format!("{x:.2e}"),
                _ => text.to_string(),
            }
        })
        .into_owned()
}
