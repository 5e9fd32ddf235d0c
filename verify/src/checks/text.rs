//! Claims about what the text itself states or leaves out (needs the thesis text).

use serde_json::json;

use crate::judge::{AuditContext, Outcome};

fn text(ctx: &AuditContext) -> Result<&str, Outcome> {
    ctx.thesis_text
        .as_deref()
        .ok_or_else(|| Outcome::not_checked(crate::labels::unavailable_reason()))
}

/// Lines (1-based) containing `needle`.
fn lines_with(text: &str, needle: &str) -> Vec<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.contains(needle))
        .map(|(i, _)| i + 1)
        .collect()
}

/// Sec 7.2 g-unstated: g is used (mg in (5.4), α (6.38), the printed c-intervals) but never given a value.
pub fn sec_7_2_g_unstated(ctx: &AuditContext) -> Outcome {
    let t = match text(ctx) {
        Ok(t) => t,
        Err(o) => return o,
    };
    let patterns = [
        "g = 9",
        "g=9",
        "9.81",
        "9.80",
        "9.8 ",
        "m/s^2",
        "m/s²",
        "\\mathrm{m/s}^2",
    ];
    let hits: Vec<serde_json::Value> = patterns
        .iter()
        .filter_map(|p| {
            let l = lines_with(t, p);
            (!l.is_empty()).then(|| json!({ "pattern": p, "lines": l }))
        })
        .collect();
    let evidence =
        json!({ "searched_for": patterns, "hits": hits, "assumed_g": ctx.platform.gravity });
    if hits.is_empty() {
        Outcome::unstated(
            format!(
                "no value of g appears in the thesis; g = {} m/s² assumed for every number that needs it",
                ctx.platform.gravity
            ),
            evidence,
        )
    } else {
        Outcome::verified("the thesis states a value for g", evidence)
    }
}

/// Sec 3.2 uc-undefined: Sec. 3.2 calls the platform "un-coupled (UC)" when s(α) = 0, a class Def. 3.1 does not define
/// (Def. 3.1 has FC, PC, FD; the case meant is FD).
pub fn sec_3_2_uc_undefined(ctx: &AuditContext) -> Outcome {
    let t = match text(ctx) {
        Ok(t) => t,
        Err(o) => return o,
    };
    let uses = lines_with(t, "un-coupled (UC)");
    let def_line = lines_with(t, "Definition 3.1 (");
    let def_text: String = def_line
        .first()
        .map(|&l| t.lines().skip(l - 1).take(8).collect::<Vec<_>>().join("\n"))
        .unwrap_or_default();
    let defined = def_text.contains("(UC)") || def_text.contains("un-coupled");
    let evidence = json!({ "uses_of_UC": uses, "definition_3_1_line": def_line, "defined_in_def_3_1": defined, "classes_in_def_3_1": ["FC", "PC", "FD"] });
    match (uses.is_empty(), defined) {
        (true, _) => Outcome::verified("the text does not use the undefined class UC", evidence),
        (false, true) => Outcome::verified("UC is defined in Def. 3.1", evidence),
        (false, false) => Outcome::inconsistent(
            format!(
                "Sec. 3.2 (line {}) classifies the s(α) = 0 case as 'un-coupled (UC)', a class Def. 3.1 does not define; Def. 3.1's name for it is FD",
                uses[0]
            ),
            evidence,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    #[test]
    fn a_text_that_states_g_and_no_text() {
        let c = AuditContext::thesis_default();
        assert!(
            c.thesis_text.is_some(),
            "thesis text must be found for the audit tests"
        );
        // The verdicts on the thesis text are pinned by tests/reviewed_verdicts.tsv.
        let mut stated = c.clone();
        stated.thesis_text = Some("with g = 9.81 m/s^2 the gravity".into());
        assert_eq!(
            sec_7_2_g_unstated(&stated).verdict,
            Verdict::Verified,
            "negative control: a stated g is found"
        );
        stated.thesis_text = None;
        assert_eq!(sec_3_2_uc_undefined(&stated).verdict, Verdict::NotChecked);
    }
}
