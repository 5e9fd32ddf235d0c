//! What `hoverproof gains` reports: for one plant, gains and parameter set, the c1 and c2
//! intervals, (6.11) and the block criterion with tuned multipliers (κ = 1 and κ free), the
//! certificates of impossibility, the implied rate, and on request the Sec. 7.2 reproduction,
//! the gain synthesis and the App. E exact checks.

use std::fmt::Write as _;

use serde::Serialize;

use crate::conditions::{C1Empty, C1Interval, C2Empty, C2Interval};
use crate::exact::{AlgebraCheck, check_appendix_e};
use crate::obstruction::Obstruction;
use crate::quantities::{Analysis, W2Variant};
use crate::region::{Criterion, ExponentialRate};
use crate::reproduction::{ThesisReproduction, reproduce_sec72};
use crate::synthesis::{SynthesisConfig, SynthesisResult, synthesize};
use crate::tuning::{Tuning, tune};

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
    /// Human-readable text.
    pub fn render_text(&self) -> String {
        let mut s = String::new();
        let a = &self.analysis;
        let (p, g, k) = (a.plant, a.gains, a.params);
        let _ = writeln!(s, "Gain admissibility (Prop. 6.1, App. E, Sec. 8.2)");
        let _ = writeln!(
            s,
            "plant: m = {}, g = {}, λmin(J) = {}, λmax(J) = {}, γ (6.26) = {:.9}",
            p.mass, p.gravity, p.j_min, p.j_max, p.gamma
        );
        let _ = writeln!(
            s,
            "gains: kp = {}, kv = {}, kR = {}, kω = {}",
            g.kp, g.kv, g.kr, g.kw
        );
        let _ = writeln!(
            s,
            "params: ψ = {}, δ = {}, ω^max = {}, e_p^max = {}",
            k.psi, k.delta, k.omega_max, k.ep_max
        );
        let _ = writeln!(
            s,
            "e_R^max (6.53) = {:.9}, α (6.38) = {:.9}, β (6.39) = {:.9}",
            self.attitude_error_max, self.alpha, self.beta
        );
        match &self.c1_interval {
            Ok(iv) => {
                let _ = writeln!(
                    s,
                    "c1 interval (6.8): (0, {:.6}), active bound {:?}",
                    iv.upper, iv.active
                );
            }
            Err(e) => {
                let _ = writeln!(s, "c1 interval (6.8): EMPTY ({e:?})");
            }
        }
        for v in &self.variants {
            let _ = writeln!(s, "\nW2 statement {:?}:", v.variant);
            match &v.c2_interval {
                Ok(iv) => {
                    let _ = writeln!(
                        s,
                        "  c2 interval (6.9)-(6.10): ({:.6}, {:.6}), active {:?} / {:?}; Δ = {:.6e}, B = {:.6e}",
                        iv.lower,
                        iv.upper,
                        iv.lower_active,
                        iv.upper_active,
                        iv.quadratic.discriminant,
                        iv.quadratic.b
                    );
                }
                Err(e) => {
                    let _ = writeln!(s, "  c2 interval (6.9)-(6.10): EMPTY ({e:?})");
                }
            }
            for c in &v.verdicts {
                let name = match c.criterion {
                    Criterion::Final => "(6.11)",
                    Criterion::Block => "block M ≻ 0 (Sec. 8.2 i)",
                };
                let kappa = if c.kappa_free {
                    ", V1 + κV2 with κ free"
                } else {
                    ""
                };
                match &c.tuned {
                    Some(t) => {
                        let _ = writeln!(
                            s,
                            "  {name}{kappa}: {} — best at c1 = {:.6e}, c2 = {:.6}, κ = {:.4e}, objective = {:.6e}",
                            if t.holds { "HOLDS" } else { "fails" },
                            t.c1,
                            t.c2,
                            t.kappa,
                            t.objective
                        );
                    }
                    None => {
                        let _ =
                            writeln!(s, "  {name}{kappa}: not applicable (empty multiplier box)");
                    }
                }
                if let Some(o) = &c.obstruction
                    && o.impossible
                {
                    let _ = writeln!(
                        s,
                        "    certified impossible for every admissible (c1, c2{}): bound {:.6e} ≤ {:.6e}",
                        if c.kappa_free { ", κ" } else { "" },
                        o.good_upper,
                        o.bad_lower
                    );
                }
                if let Some(r) = &c.rate
                    && r.certified
                {
                    let _ = writeln!(
                        s,
                        "    exponential rate: V decays at {:.6e}/s, ‖z‖ at {:.6e}/s",
                        r.v_rate, r.state_rate
                    );
                }
            }
        }
        if let Some(r) = &self.reproduction {
            let _ = writeln!(
                s,
                "\nSec. 7.2 reproduction (c1^max = 0.346885, c2 ∈ [0.181705, 0.219184]):"
            );
            let _ = writeln!(
                s,
                "  ψ roots: {:?} (rounding interval {:?})",
                r.psi.roots, r.psi.rounding_interval
            );
            for c in &r.c2 {
                let sols: Vec<String> = c
                    .solutions
                    .iter()
                    .map(|x| {
                        format!(
                            "δ = {:.9}, ω^max = {:.9} ({}{})",
                            x.delta,
                            x.omega_max,
                            if x.admissible {
                                "admissible"
                            } else {
                                "δ < 0: inadmissible"
                            },
                            if x.rounds_to_target {
                                ", reproduces"
                            } else {
                                ""
                            }
                        )
                    })
                    .collect();
                let _ = writeln!(
                    s,
                    "  {:?}: {}",
                    c.variant,
                    if sols.is_empty() {
                        "no solution".into()
                    } else {
                        sols.join("; ")
                    }
                );
            }
        }
        for r in &self.synthesis {
            let _ = writeln!(
                s,
                "\nsynthesis {:?}{} over [{:?}, {:?}], {} restarts, seed {}: {}",
                r.config.criterion,
                if r.config.free_kappa {
                    " (κ free)"
                } else {
                    ""
                },
                r.config.lower,
                r.config.upper,
                r.config.restarts,
                r.config.seed,
                if r.found {
                    "ADMISSIBLE GAINS FOUND"
                } else {
                    "no admissible gains found in this box"
                }
            );
            let _ = writeln!(
                s,
                "  best: kp = {:.6}, kv = {:.6}, kR = {:.6}, kω = {:.6}; c1 = {:.4e}, c2 = {:.4e}, κ = {:.4e}; score {:.6e}",
                r.best_gains.kp,
                r.best_gains.kv,
                r.best_gains.kr,
                r.best_gains.kw,
                r.best.c1,
                r.best.c2,
                r.best.kappa,
                r.best.score
            );
        }
        if !self.appendix_e.is_empty() {
            let _ = writeln!(s, "\nApp. E in exact rational arithmetic:");
            for c in &self.appendix_e {
                let _ = writeln!(
                    s,
                    "  {} at {} points: {}",
                    c.claim,
                    c.points,
                    if c.holds() { "verified" } else { "MISMATCH" }
                );
                if let Some(m) = &c.mismatch {
                    let _ = writeln!(s, "    at {:?}", m.values);
                }
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::thesis_analysis;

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
        assert!(text.contains("(0.181705, 0.219184)"), "{text}");
        // (6.11) fails for (7.6) under every statement and is certified impossible.
        for v in &r.variants {
            let fin = &v.verdicts[0];
            assert!(!fin.tuned.unwrap().holds && fin.obstruction.unwrap().impossible);
        }
        assert!(r.appendix_e.iter().all(|c| c.holds()));
    }
}
