//! What `hoverproof gains` reports: for one plant, gains and parameter set, the c1 and c2
//! intervals, (6.11) and the block criterion with tuned multipliers (κ = 1 and κ free), the
//! certificates of impossibility, the implied rate, and on request the Sec. 7.2 reproduction,
//! the gain synthesis and the App. E exact checks.

use serde::Serialize;

use crate::conditions::{C1Empty, C1Interval, C2Empty, C2Interval};
use crate::exact::{AlgebraCheck, check_appendix_e};
use crate::obstruction::Obstruction;
use crate::quantities::{Analysis, W2Variant};
use crate::region::{Criterion, ExponentialRate};
use crate::reproduction::{ThesisReproduction, reproduce_sec72};
use crate::synthesis::{SynthesisConfig, SynthesisResult, synthesize};
use crate::tuning::{Tuning, tune};

pub mod json;
pub mod text;

/// What to compute beyond the intervals and the tuned verdicts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ReportOptions {
    /// Solve for the Sec. 7.2 parameters (meaningful for the thesis platform and gains).
    pub reproduce: bool,
    /// Run the gain synthesis (four searches: (6.11) and block, κ = 1 and κ free).
    pub synthesize: Option<SynthesisConfig>,
    /// App. E checks at this many rational points (0 = skip).
    pub exact_points: usize,
}

/// One criterion's verdict for one W2 statement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CriterionVerdict {
    pub criterion: Criterion,
    pub kappa_free: bool,
    /// None when the (c1, c2) search box is empty.
    pub tuned: Option<Tuning>,
    pub obstruction: Option<Obstruction>,
    pub rate: Option<ExponentialRate>,
}

/// Everything about one W2 statement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VariantReport {
    pub variant: W2Variant,
    pub c2_interval: Result<C2Interval, C2Empty>,
    pub verdicts: Vec<CriterionVerdict>,
}

/// The report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GainsReport {
    pub analysis: Analysis,
    pub attitude_error_max: f64,
    pub alpha: f64,
    pub beta: f64,
    pub c1_interval: Result<C1Interval, C1Empty>,
    pub variants: Vec<VariantReport>,
    pub reproduction: Option<ThesisReproduction>,
    pub synthesis: Vec<SynthesisResult>,
    pub appendix_e: Vec<AlgebraCheck>,
}

/// Computes the report.
pub fn report(an: &Analysis, opts: &ReportOptions) -> GainsReport {
    let variants = W2Variant::ALL
        .iter()
        .map(|&v| {
            let verdicts = [
                (Criterion::Final, false),
                (Criterion::Final, true),
                (Criterion::Block, false),
                (Criterion::Block, true),
            ]
            .iter()
            .map(|&(c, kf)| {
                let tuned = tune(an, v, c, kf, 9);
                let rate = tuned
                    .filter(|t| t.kappa == 1.0)
                    .map(|t| an.exponential_rate(t.c1, t.c2, v, c));
                CriterionVerdict {
                    criterion: c,
                    kappa_free: kf,
                    tuned,
                    obstruction: an.obstruction(v, c, kf),
                    rate,
                }
            })
            .collect();
            VariantReport {
                variant: v,
                c2_interval: an.c2_interval(v),
                verdicts,
            }
        })
        .collect();
    let synthesis = opts.synthesize.map_or_else(Vec::new, |cfg| {
        [
            (Criterion::Final, false),
            (Criterion::Final, true),
            (Criterion::Block, false),
            (Criterion::Block, true),
        ]
        .iter()
        .map(|&(criterion, free_kappa)| {
            synthesize(
                an,
                &SynthesisConfig {
                    criterion,
                    free_kappa,
                    ..cfg
                },
            )
        })
        .collect()
    });
    GainsReport {
        analysis: *an,
        attitude_error_max: an.attitude_error_max(),
        alpha: an.alpha(),
        beta: an.beta(),
        c1_interval: an.c1_interval(),
        variants,
        reproduction: opts.reproduce.then(|| reproduce_sec72(an.plant, an.gains)),
        synthesis,
        appendix_e: if opts.exact_points > 0 {
            check_appendix_e(opts.exact_points, 1)
        } else {
            Vec::new()
        },
    }
}

impl GainsReport {
    /// Human-readable text: the verdict first, then each condition with its label (see
    /// [`text`]).
    pub fn render_text(&self) -> String {
        text::render(self, "this platform")
    }

    /// [`Self::render_text`] naming the platform in the verdict line.
    pub fn render_text_for(&self, platform: &str) -> String {
        text::render(self, platform)
    }

    /// The one-line overall verdict (the first line of the text).
    pub fn verdict_line(&self, platform: &str) -> String {
        text::verdict_line(self, platform)
    }

    /// The report as plain JSON objects with named fields (docs/gains-json.md).
    pub fn to_json_view(&self) -> json::GainsJson {
        json::GainsJson::new(self)
    }

    /// The criterion verdict of `statement` for (criterion, κ free).
    pub fn verdict_of(
        &self,
        statement: W2Variant,
        criterion: Criterion,
        kappa_free: bool,
    ) -> Option<&CriterionVerdict> {
        self.variants
            .iter()
            .find(|v| v.variant == statement)?
            .verdicts
            .iter()
            .find(|c| c.criterion == criterion && c.kappa_free == kappa_free)
    }

    /// Prop 6.1, (6.8)–(6.11): whether the proposition's premises on the gains can hold — some (c1, c2)
    /// meets (6.8)–(6.11), i.e. the gains are in 𝒢 — under the working statement of W2
    /// ([`W2Variant::WORKING`]).
    pub fn admissibility(&self) -> Admissibility {
        if self.c1_interval.is_err() {
            return Admissibility::NoC1;
        }
        let Some(v) = self
            .variants
            .iter()
            .find(|v| v.variant == W2Variant::WORKING)
        else {
            return Admissibility::NotFound;
        };
        if v.c2_interval.is_err() {
            return Admissibility::NoC2;
        }
        match self.verdict_of(W2Variant::WORKING, Criterion::Final, false) {
            Some(c) if c.tuned.is_some_and(|t| t.holds) => Admissibility::Admissible,
            Some(c) if c.obstruction.is_some_and(|o| o.impossible) => Admissibility::CertifiedNot,
            _ => Admissibility::NotFound,
        }
    }
}

/// Whether the gains are admissible (in 𝒢 of Sec. 7.2: some c1, c2 meet (6.8)–(6.11)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Admissibility {
    /// (6.8)–(6.11) hold at the tuned (c1, c2).
    Admissible,
    /// (6.8) leaves no c1.
    NoC1,
    /// (6.9)–(6.10) leave no c2.
    NoC2,
    /// (6.11) fails for every admissible (c1, c2): an optimiser-free certificate.
    CertifiedNot,
    /// The tuner found no (c1, c2) and no certificate rules one out: a failed search, not a proof.
    NotFound,
}

impl Admissibility {
    /// True only for [`Admissibility::Admissible`].
    pub fn is_admissible(self) -> bool {
        self == Admissibility::Admissible
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::thesis_analysis;

    /// `is_admissible` is true for `Admissible` only: a failed search (`NotFound`) or a
    /// certificate against (`CertifiedNot`, `NoC1`, `NoC2`) is never reported as admissible, and an
    /// admissible verdict is never hidden (the JSON report's `admissible` field reads it).
    #[test]
    fn only_admissible_is_admissible() {
        use Admissibility::*;
        for (a, want) in [
            (Admissible, true),
            (NoC1, false),
            (NoC2, false),
            (CertifiedNot, false),
            (NotFound, false),
        ] {
            assert_eq!(a.is_admissible(), want, "{a:?}");
        }
    }

    #[test]
    fn thesis_report_has_the_expected_verdicts() {
        let an = thesis_analysis();
        let r = report(
            &an,
            &ReportOptions {
                exact_points: 20,
                ..Default::default()
            },
        );
        let text = r.render_text();
        assert!(text.contains("(0, 0.346885)"), "{text}");
        // The App. E identities were checked (exact_points > 0), and the text says so.
        assert!(!r.appendix_e.is_empty());
        assert!(
            text.contains("App. E in exact rational arithmetic"),
            "{text}"
        );
        assert!(text.contains("(0.181705, 0.219184)"), "{text}");
        // (6.11) fails for (7.6) under every statement and is certified impossible.
        for v in &r.variants {
            let fin = &v.verdicts[0];
            assert!(!fin.tuned.unwrap().holds && fin.obstruction.unwrap().impossible);
        }
        assert!(r.appendix_e.iter().all(|c| c.holds()));
        // The overall verdict comes first and is computed: certified not admissible.
        assert_eq!(r.admissibility(), Admissibility::CertifiedNot);
        assert!(
            text.starts_with("gains (7.6) on this platform: NOT admissible — (6.11) fails"),
            "{text}"
        );
        // Every statement of W2 and every criterion is named, with its computed status.
        for words in [
            "W2 as printed in (6.41)",
            "W2 as stated in Prop 6.1",
            "W2 re-derived from (6.36)/(6.37)",
        ] {
            assert!(text.contains(words), "{words} in\n{text}");
        }
        assert!(text.contains("(6.11) FAIL (certified)"), "{text}");
        assert!(text.contains("Sec. 8.2 (i) block criterion"), "{text}");
        let fin = text::criterion_words(Criterion::Final, false);
        assert!(
            !fin.is_empty() && text.contains(&format!("  FAIL  {fin}")),
            "{text}"
        );
    }

    #[test]
    fn the_synthesis_runs_each_criterion_with_and_without_kappa() {
        let cfg = SynthesisConfig {
            restarts: 1,
            outer_iters: 2,
            ..Default::default()
        };
        let r = report(
            &thesis_analysis(),
            &ReportOptions {
                synthesize: Some(cfg),
                ..Default::default()
            },
        );
        let runs: Vec<_> = r
            .synthesis
            .iter()
            .map(|s| (s.config.criterion, s.config.free_kappa, s.config.restarts))
            .collect();
        assert_eq!(
            runs,
            [
                (Criterion::Final, false, 1),
                (Criterion::Final, true, 1),
                (Criterion::Block, false, 1),
                (Criterion::Block, true, 1)
            ]
        );
    }

    /// Issue 18: no Rust names in the text, no Ok/Err/Some wrappers or PascalCase enums in the JSON.
    #[test]
    fn text_and_json_speak_the_fields_words() {
        let r = report(&thesis_analysis(), &ReportOptions::default());
        let text = r.render_text();
        for rust in [
            "DetW1",
            "RootMinus",
            "RootPlus",
            "Printed",
            "Rederived",
            "Some(",
            "Ok(",
        ] {
            assert!(!text.contains(rust), "{rust} in\n{text}");
        }
        for unit in ["N/m", "N·s/m", "N·m/rad", "N·m·s/rad", "kg/s", "1/m"] {
            assert!(text.contains(unit), "{unit} missing in\n{text}");
        }
        let json = serde_json::to_string(&r.to_json_view()).unwrap();
        for wrapper in [
            "\"Ok\"",
            "\"Err\"",
            "\"Some\"",
            "\"Final\"",
            "\"Block\"",
            "\"Printed\"",
        ] {
            assert!(!json.contains(wrapper), "{wrapper} in {json}");
        }
        assert!(
            json.contains("\"status\":\"nonempty\"")
                && json.contains("\"admissibility\":\"certified_not\"")
        );
    }

    /// Negative controls of the verdict: the same report with (6.11) holding, with no certificate,
    /// and with an empty c1 interval must each get its own verdict (the verdict is computed).
    #[test]
    fn the_verdict_follows_the_conditions() {
        let base = report(&thesis_analysis(), &ReportOptions::default());
        fn working(r: &mut GainsReport) -> &mut CriterionVerdict {
            let v = r
                .variants
                .iter_mut()
                .find(|v| v.variant == W2Variant::WORKING)
                .unwrap();
            &mut v.verdicts[0]
        }
        assert!(!base.admissibility().is_admissible());
        let mut holds = base.clone();
        if let Some(t) = working(&mut holds).tuned.as_mut() {
            t.holds = true;
        }
        assert_eq!(holds.admissibility(), Admissibility::Admissible);
        assert!(
            holds
                .render_text()
                .contains(": ADMISSIBLE — (6.8)–(6.11) hold at c1 =")
        );
        let mut uncertified = base.clone();
        working(&mut uncertified).obstruction = None;
        assert_eq!(uncertified.admissibility(), Admissibility::NotFound);
        assert!(uncertified.render_text().contains("NOT SHOWN admissible"));
        let mut no_c1 = base.clone();
        no_c1.c1_interval = Err(C1Empty::NonPositiveUpperBound {
            bound: crate::conditions::C1Bound::DetW1,
            value: -1.0,
        });
        assert_eq!(no_c1.admissibility(), Admissibility::NoC1);
        assert!(
            no_c1
                .render_text()
                .contains("(6.8) leaves no multiplier c1")
        );
        // The working statement's c2 interval decides, not the other statement's.
        let mut no_c2 = base.clone();
        for v in &mut no_c2.variants {
            if v.variant == W2Variant::WORKING {
                v.c2_interval = Err(C2Empty::RootsNotPositive { b: -1.0 });
            }
        }
        assert!(no_c2.variants.iter().any(|v| v.c2_interval.is_ok()));
        assert_eq!(no_c2.admissibility(), Admissibility::NoC2);
    }

    /// The words of the text: the platform named in the verdict line, the certificate's inequality
    /// for the thesis gains, and each reason (6.9)–(6.10) can leave no c2.
    #[test]
    fn the_text_names_the_platform_the_certificate_and_why_no_c2() {
        let r = report(&thesis_analysis(), &ReportOptions::default());
        let text = r.render_text_for("the Sec. 7.2 quadrotor");
        assert!(
            text.lines()
                .next()
                .unwrap()
                .contains("the Sec. 7.2 quadrotor"),
            "{text}"
        );
        assert!(text.contains("4 λ_min(W1) λ_min(W2) ≤ "), "{text}");
        for (e, words) in [
            (
                C2Empty::DiscriminantNonPositive { discriminant: -2.0 },
                "Δ = B² − 4AC = -2",
            ),
            (C2Empty::RootsNotPositive { b: -1.0 }, "B = -1 ≤ 0"),
        ] {
            let w = text::c2_empty_words(&e);
            assert!(w.contains(words) && w.contains("(E.6)"), "{w}");
        }
    }
}
