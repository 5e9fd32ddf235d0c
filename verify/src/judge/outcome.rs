//! Verdicts and outcomes: what a check found, how strongly, and the evidence.

use serde::Serialize;
use serde_json::{Value, json};

/// How strongly a claim was established (brief: "verdicts honest about strength").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Exact, or to a stated tolerance at every point checked (the count is in the evidence).
    Verified,
    /// An inequality or condition held at every one of N samples (N and the sampler in the evidence).
    HoldsOnSamples,
    /// A concrete counterexample that reproduces.
    Violated,
    /// The text disagrees with itself; both readings are in the evidence.
    Inconsistent,
    /// Needs a value the thesis does not give; the evidence says which and what was assumed.
    Unstated,
    /// An explicit assumption of the thesis ("assume …", "we impose …") that the thesis does not
    /// discharge, with a solution from the stated region that breaks it. Not a refutation of the
    /// assumption (an assumption cannot be false); a gap in every proof that uses it.
    Undischarged,
    /// Our code agrees with the printed formula (a transcription test): kept as a test of the
    /// implementation, counted apart, and never a verified claim of the thesis.
    Conformance,
    /// Not checked, with the reason.
    NotChecked,
}

impl Verdict {
    /// Every verdict, in report order.
    pub const ALL: [Verdict; 8] = [
        Verdict::Verified,
        Verdict::HoldsOnSamples,
        Verdict::Violated,
        Verdict::Inconsistent,
        Verdict::Unstated,
        Verdict::Undischarged,
        Verdict::Conformance,
        Verdict::NotChecked,
    ];

    /// The snake_case name used in JSON and tables.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Verified => "verified",
            Verdict::HoldsOnSamples => "holds_on_samples",
            Verdict::Violated => "violated",
            Verdict::Inconsistent => "inconsistent",
            Verdict::Unstated => "unstated",
            Verdict::Undischarged => "undischarged",
            Verdict::Conformance => "conformance",
            Verdict::NotChecked => "not_checked",
        }
    }
}

/// The result of running one check.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Outcome {
    /// The verdict.
    pub verdict: Verdict,
    /// One line saying what was found.
    pub summary: String,
    /// What the check computed (counts, tolerances, worst residuals, values), as a JSON object.
    pub evidence: Value,
    /// For `violated`: a point that reproduces the failure.
    pub counterexample: Option<Value>,
}

impl Outcome {
    /// `verified`: exact, or to a stated tolerance at every point checked.
    pub fn verified(summary: impl Into<String>, evidence: Value) -> Self {
        Outcome {
            verdict: Verdict::Verified,
            summary: summary.into(),
            evidence,
            counterexample: None,
        }
    }

    /// `holds_on_samples`: the evidence must give N and the sampler.
    pub fn holds_on_samples(summary: impl Into<String>, evidence: Value) -> Self {
        Outcome {
            verdict: Verdict::HoldsOnSamples,
            summary: summary.into(),
            evidence,
            counterexample: None,
        }
    }

    /// `violated`, with a counterexample that reproduces.
    pub fn violated(summary: impl Into<String>, evidence: Value, counterexample: Value) -> Self {
        Outcome {
            verdict: Verdict::Violated,
            summary: summary.into(),
            evidence,
            counterexample: Some(counterexample),
        }
    }

    /// `inconsistent`: the evidence shows both readings.
    pub fn inconsistent(summary: impl Into<String>, evidence: Value) -> Self {
        Outcome {
            verdict: Verdict::Inconsistent,
            summary: summary.into(),
            evidence,
            counterexample: None,
        }
    }

    /// `unstated`: the evidence names the missing value and the value assumed.
    pub fn unstated(summary: impl Into<String>, evidence: Value) -> Self {
        Outcome {
            verdict: Verdict::Unstated,
            summary: summary.into(),
            evidence,
            counterexample: None,
        }
    }

    /// `undischarged`: an explicit assumption the thesis does not discharge; the evidence says where
    /// the thesis uses it and the solution that breaks it.
    pub fn undischarged(summary: impl Into<String>, evidence: Value, breaking: Value) -> Self {
        Outcome {
            verdict: Verdict::Undischarged,
            summary: summary.into(),
            evidence,
            counterexample: Some(breaking),
        }
    }

    /// `conformance`: our code agrees with the printed formula (a test of the implementation).
    pub fn conformance(summary: impl Into<String>, evidence: Value) -> Self {
        Outcome {
            verdict: Verdict::Conformance,
            summary: summary.into(),
            evidence,
            counterexample: None,
        }
    }

    /// The same outcome as conformance: a `verified` agreement of two codings of one printed formula
    /// says nothing about the thesis (verdict rule 4); other verdicts pass through unchanged.
    pub fn as_conformance(mut self) -> Self {
        if self.verdict == Verdict::Verified {
            self.verdict = Verdict::Conformance;
            self.summary = format!(
                "conformance only (our code = the printed formula): {}",
                self.summary
            );
        }
        self
    }

    /// Names what a `verified` definition check established (verdict rule 4: a definition is
    /// verified for what it promises, not for matching its printed formula); other verdicts pass
    /// through unchanged.
    pub fn promised(mut self, what: &str) -> Self {
        if self.verdict == Verdict::Verified {
            self.summary = format!("{what}: {}", self.summary);
        }
        self
    }

    /// `not_checked`, with the reason as the summary.
    pub fn not_checked(reason: impl Into<String>) -> Self {
        let reason = reason.into();
        Outcome {
            verdict: Verdict::NotChecked,
            evidence: json!({ "reason": reason }),
            summary: reason,
            counterexample: None,
        }
    }

    /// Adds a note explaining the finding: into the evidence (`"note"`), and into the summary unless verified.
    pub fn annotate(mut self, note: &str) -> Self {
        if let Value::Object(map) = &mut self.evidence {
            map.insert("note".into(), Value::String(note.into()));
        }
        if self.verdict != Verdict::Verified {
            self.summary = format!("{}; {note}", self.summary);
        }
        self
    }

    /// `background_result` claims: a textbook result quoted as background, with why no check is needed.
    pub fn background(why: impl Into<String>) -> Self {
        Outcome::not_checked(format!(
            "background result, no check needed: {}",
            why.into()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conformance_and_promised_touch_only_verified() {
        let v = Outcome::verified("agrees", json!({}));
        assert_eq!(v.clone().as_conformance().verdict, Verdict::Conformance);
        assert!(v.clone().promised("Ψ ≥ 0").summary.starts_with("Ψ ≥ 0: "));
        let bad = Outcome::violated("fails", json!({}), json!({}));
        assert_eq!(bad.clone().as_conformance().verdict, Verdict::Violated);
        assert_eq!(bad.clone().promised("x").summary, "fails");
    }
}
