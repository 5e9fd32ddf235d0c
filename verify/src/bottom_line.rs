//! The bottom line of the audit: for each main result of the thesis — Prop 6.1, the static-hover
//! results of Ch. 4, the Ch. 7 claims — whether it is established for the audited platform and
//! gains, the root findings that decide it (from the proof graph), and what holds instead, with
//! its evidence. Every sentence is computed at run time from the model (linearisation, Ch. 4
//! LPs), the bounds (c1/c2 intervals, the (6.11) obstruction certificate, gain synthesis) and the
//! audit's verdicts; nothing is written in advance.
//!
//! Certificates (a certified region of attraction, a certified answer on whether V decreases near
//! hover) plug in as [`CertifiedLine`]s through [`CERTIFIERS`].

use bounds::region::Criterion;
use bounds::synthesis::{SynthesisConfig, synthesize};
use bounds::{Analysis, PlantConstants, W2Variant};
use model::controller::{ControlFlags, attitude_error, attitude_error_function};
use model::linearization::{Linearization, linearize};
use model::so3::exp_so3;
use model::{Allocation, HoverController, HoverDirection, Reference, State};
use nalgebra::{SMatrix, SVector, SymmetricEigen, Vector3};
use serde::Serialize;
use serde_json::{Value, json};

mod certifiers;

use crate::proof_graph::{GraphAnalysis, MAIN_RESULT, ProofGraph, is_finding};
use crate::registry::{AuditContext, Verdict};

/// One main result's line.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MainResult {
    /// The label(s) of the result.
    pub id: String,
    /// What the thesis asserts, in words.
    pub statement: String,
    /// `established`, `not_established` or `not_applicable` (a claim about the thesis's own numbers
    /// on another platform or gains).
    pub status: &'static str,
    /// Why, in one computed sentence.
    pub because: String,
    /// The root findings that decide it, ranked (from the proof graph).
    pub deciding_findings: Vec<String>,
    /// What does hold instead, with its evidence (None when the result itself is established).
    pub holds_instead: Option<String>,
    /// The computed numbers behind the line.
    pub evidence: Value,
}

/// An explicit question and its computed answer.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Answer {
    /// The question.
    pub question: String,
    /// `yes`, `no` (proved: certificate or exact), `not_found` (a search that found nothing; not a
    /// proof) or `not_decided`.
    pub answer: &'static str,
    /// One computed sentence.
    pub because: String,
    /// The numbers.
    pub evidence: Value,
}

/// A line a certificate contributes (e.g. "LES at hover: certified region …").
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CertifiedLine {
    /// What is certified, in one line.
    pub statement: String,
    /// Path or digest of the certificate file and how to re-check it.
    pub certificate: Value,
}

/// A certifier: returns its line for the audited platform and gains, or None if it has nothing.
pub type Certifier = fn(&AuditContext) -> Option<CertifiedLine>;

/// The certifiers whose lines join the bottom line: each line is printed under Prop 6.1 and
/// written to `summary.certified` in the JSON.
pub const CERTIFIERS: &[Certifier] = &[certifiers::region_of_attraction, certifiers::thesis_v];

/// The `summary` object of the JSON and the first lines of every report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Prop 6.1, Ch. 4 static hover, the Ch. 7 claims.
    pub main_results: Vec<MainResult>,
    /// The explicit questions.
    pub questions: Vec<Answer>,
    /// Lines from certificates ([`CERTIFIERS`]).
    pub certified: Vec<CertifiedLine>,
    /// Root findings (duplicates counted once) and all findings.
    pub root_findings: usize,
    /// Claims whose verdict is a finding (violated, inconsistent, unstated).
    pub findings: usize,
}

/// What the bottom line reads from one audit.
pub struct AuditView<'a> {
    /// The audited context.
    pub ctx: &'a AuditContext,
    /// (id, verdict) per claim, registry order.
    pub verdicts: &'a [(String, Verdict)],
    /// The proof graph.
    pub graph: &'a ProofGraph,
    /// Support and root findings.
    pub analysis: &'a GraphAnalysis,
}

impl AuditView<'_> {
    fn verdict(&self, id: &str) -> Option<Verdict> {
        self.verdicts.iter().find(|(i, _)| i == id).map(|(_, v)| *v)
    }

    /// The ranked root findings that decide `ids`: their own finding roots, then the roots of
    /// whatever they rest on (uses and premises), in the global rank order.
    fn deciders(&self, ids: &[&str]) -> Vec<String> {
        let mut set = std::collections::BTreeSet::new();
        for id in ids {
            let Some(n) = self.graph.node(id) else {
                continue;
            };
            if let Some(r) = self.analysis.root_of.get(&n) {
                set.insert(self.graph.label(*r).to_string());
            }
            let s = &self.analysis.support[n.index()];
            set.extend(s.unsupported_by.iter().cloned());
            set.extend(s.premises_not_discharged.iter().cloned());
        }
        // A result is not its own decider (Prop 6.1 is itself undischarged: its premises are listed).
        for id in ids {
            set.remove(*id);
        }
        // Closest to the result first (edges from it backwards), then the global rank.
        let mut dist: std::collections::HashMap<String, usize> = Default::default();
        let mut frontier: Vec<String> = ids.iter().map(|s| s.to_string()).collect();
        for d in 0..=self.graph.graph.node_count() {
            let mut next = Vec::new();
            for id in frontier {
                if dist.contains_key(&id) {
                    continue;
                }
                dist.insert(id.clone(), d);
                if let Some(n) = self.graph.node(&id) {
                    next.extend(
                        self.graph
                            .graph
                            .neighbors_directed(n, petgraph::Direction::Incoming)
                            .map(|p| self.graph.label(p).to_string()),
                    );
                }
            }
            if next.is_empty() {
                break;
            }
            frontier = next;
        }
        let mut ranked: Vec<(usize, usize, String)> = self
            .analysis
            .root_findings
            .iter()
            .filter(|r| set.contains(&r.id))
            .map(|r| {
                // A root's distance: the nearest of its group (its duplicates count as itself).
                let d = std::iter::once(&r.id)
                    .chain(&r.duplicates)
                    .filter_map(|m| dist.get(m))
                    .min()
                    .copied()
                    .unwrap_or(usize::MAX);
                (d, r.rank, r.id.clone())
            })
            .collect();
        ranked.sort();
        ranked.into_iter().map(|(_, _, id)| id).collect()
    }

    fn with_verdicts(&self, ids: &[String]) -> String {
        ids.iter()
            .map(|id| {
                let v = self.verdict(id).map_or("?", Verdict::as_str);
                format!("{id} [{v}]")
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Computes the bottom line.
pub fn summarise(view: &AuditView) -> Summary {
    let ctx = view.ctx;
    let local = LocalFacts::of(ctx);
    let admissible = admissibility(ctx);
    // The certified LMI answer when it decides; else the floating-point grid.
    let near_hover = certifiers::v_decreases_answer(ctx)
        .or_else(|| local.as_ref().map(|l| v_decrease_near_hover(ctx, l)));
    let some_gains = gains_exist(ctx);
    let mut questions = vec![
        near_hover.clone().unwrap_or_else(|| Answer {
            question: Q_V_DECREASES.into(),
            answer: "not_decided",
            because: "the platform is outside the class of Sec. 5.1 (no hover direction): no closed loop to linearise".into(),
            evidence: json!({}),
        }),
        admissible.answer.clone(),
        some_gains,
    ];
    questions.dedup();
    let main_results = vec![
        prop_6_1(view, local.as_ref(), &admissible),
        static_hover(view),
        gains_sufficient(view, &admissible),
        simulations(view),
    ];
    Summary {
        main_results,
        questions,
        certified: CERTIFIERS.iter().filter_map(|c| c(ctx)).collect(),
        root_findings: view.analysis.root_findings.len(),
        findings: view.analysis.findings_total,
    }
}

const Q_V_DECREASES: &str = "Does V of (6.15)–(6.17) decrease along the closed loop near hover for the audited gains, for some admissible c1, c2?";
const Q_6_11_GAINS: &str =
    "Can (6.11) hold for the audited gains, for some admissible c1, c2 ((6.8)–(6.10))?";
const Q_6_11_ANY: &str = "Can (6.11) hold for some gains on this platform at all?";

/// The closed loop at hover: the controller, its Jacobian and the reference.
struct LocalFacts {
    ctrl: HoverController<f64>,
    reference: Reference<f64>,
    lin: Linearization,
}

impl LocalFacts {
    fn of(ctx: &AuditContext) -> Option<Self> {
        let alloc = Allocation::new(&ctx.platform);
        let hover = HoverDirection::default_for(&alloc)?;
        let ctrl = HoverController::new(&ctx.platform, &alloc, &hover, &ctx.gains);
        let reference = Reference::hover_at(Vector3::zeros());
        let lin = linearize(&ctrl, &reference);
        Some(LocalFacts {
            ctrl,
            reference,
            lin,
        })
    }

    fn hurwitz(&self) -> bool {
        self.lin.residual_at_origin <= 1e-9 && self.lin.is_hurwitz()
    }
}

/// (6.11) for the audited gains: the obstruction certificate, else the tuned margin.
struct Admissibility {
    /// Some(true) satisfiable, Some(false) proved impossible, None not decided.
    satisfiable: Option<bool>,
    answer: Answer,
}

fn analysis_of(ctx: &AuditContext) -> Option<Analysis> {
    let plant = PlantConstants::from_platform(&ctx.platform).ok()?;
    Some(Analysis::new(plant, ctx.gains, ctx.params))
}

fn admissibility(ctx: &AuditContext) -> Admissibility {
    let question = Q_6_11_GAINS.to_string();
    let Some(an) = analysis_of(ctx) else {
        return Admissibility {
            satisfiable: None,
            answer: Answer {
                question,
                answer: "not_decided",
                because:
                    "the plant constants (γ = σ_max(F1)/σ_min(F2)) are undefined for this platform"
                        .into(),
                evidence: json!({}),
            },
        };
    };
    let v = W2Variant::WORKING;
    let (c1, c2) = (an.c1_interval(), an.c2_interval(v));
    let obstruction = an.obstruction(v, Criterion::Final, false);
    let tuned = bounds::tuning::tune(&an, v, Criterion::Final, false, 39);
    let evidence = json!({
        "w2_variant": format!("{v:?}"),
        "c1_interval": c1.as_ref().ok().map(|c| [0.0, c.upper]),
        "c2_interval": c2.as_ref().ok().map(|c| [c.lower, c.upper]),
        "obstruction": obstruction,
        "tuned": tuned,
    });
    let (satisfiable, answer, because) = match (&c1, &c2, &obstruction, &tuned) {
        (Err(e), _, _, _) => (Some(false), "no", format!("(6.8) admits no c1 ({e:?})")),
        (_, Err(e), _, _) => (
            Some(false),
            "no",
            format!("(6.9)–(6.10) admit no c2 ({e:?})"),
        ),
        (_, _, Some(o), _) if o.impossible => (
            Some(false),
            "no",
            format!(
                "certificate (no optimiser): over the whole admissible (c1, c2) box 4λ_min(W1)λ_min(W2) ≤ {} while ‖W̃‖² ≥ {}",
                sci(o.good_upper),
                sci(o.bad_lower)
            ),
        ),
        (_, _, _, Some(t)) if t.holds => (
            Some(true),
            "yes",
            format!(
                "at (c1, c2) = ({}, {}) the (6.11) margin 4λ_min(W1)λ_min(W2) − ‖W̃‖² = {} > 0",
                sci(t.c1),
                sci(t.c2),
                sci(t.objective)
            ),
        ),
        (_, _, _, t) => (
            None,
            "not_found",
            format!(
                "no certificate of impossibility, and the tuned (c1, c2) misses (6.11) (best margin {}): a failed search, not a proof",
                t.map_or("n/a".into(), |t| sci(t.objective))
            ),
        ),
    };
    Admissibility {
        satisfiable,
        answer: Answer {
            question,
            answer,
            because,
            evidence,
        },
    }
}

/// Searches the gain box for gains admitting (6.11) (bounds::synthesis, seeded).
fn gains_exist(ctx: &AuditContext) -> Answer {
    let question = Q_6_11_ANY.to_string();
    let Some(an) = analysis_of(ctx) else {
        return Answer {
            question,
            answer: "not_decided",
            because: "the plant constants are undefined for this platform".into(),
            evidence: json!({}),
        };
    };
    let cfg = SynthesisConfig::default();
    let r = synthesize(&an, &cfg);
    let evidence = json!({ "search": "bounds::synthesis::synthesize (seeded random restarts + Nelder–Mead over log-scale gains, best (c1, c2) per gain)", "result": r });
    if r.found {
        let g = r.best_gains;
        Answer {
            question,
            answer: "yes",
            because: format!(
                "gains (k_p, k_v, k_R, k_ω) = ({}, {}, {}, {}) with (c1, c2) = ({}, {}) satisfy (6.8)–(6.11) (score {})",
                sci(g.kp),
                sci(g.kv),
                sci(g.kr),
                sci(g.kw),
                sci(r.best.c1),
                sci(r.best.c2),
                sci(r.best.score)
            ),
            evidence,
        }
    } else {
        Answer {
            question,
            answer: "not_found",
            because: format!(
                "no gains in [{}, {}]⁴ found by {} seeded restarts (best score {} < 0); a failed search, not a proof of impossibility",
                cfg.lower[0],
                cfg.upper[0],
                cfg.restarts,
                sci(r.best.score)
            ),
            evidence,
        }
    }
}

/// V of (6.15)–(6.17) at the local coordinates x = (e_p, v, ξ, ω) of the linearisation
/// (R = R_eq exp(S(ξ))), with multipliers (c1, c2).
fn lyapunov_at(l: &LocalFacts, x: &SVector<f64, 12>, c1: f64, c2: f64) -> f64 {
    let e_p = Vector3::new(x[0], x[1], x[2]);
    let v = Vector3::new(x[3], x[4], x[5]);
    let xi = Vector3::new(x[6], x[7], x[8]);
    let omega = Vector3::new(x[9], x[10], x[11]);
    let s = State {
        p: l.reference.position + e_p,
        v,
        r: l.lin.equilibrium_attitude * exp_so3(&xi),
        omega,
    };
    let mut flags = ControlFlags::default();
    let (_, r_d) = l.ctrl.desired_attitude(&s, &l.reference, &mut flags);
    let psi = attitude_error_function(&s.r, &r_d);
    let e_r = attitude_error(&s.r, &r_d);
    let p = &l.ctrl.plant;
    fuzz::flow::lyapunov_v1(p.mass, l.ctrl.gains.kp, c1, &e_p, &v)
        + fuzz::flow::lyapunov_v2(&p.inertia, l.ctrl.gains.kr, c2, psi, &e_r, &omega)
}

/// The Hessian of V at hover by central differences (V is smooth there; step 1e-4, error O(h²)).
fn hessian(l: &LocalFacts, c1: f64, c2: f64) -> SMatrix<f64, 12, 12> {
    let h = 1e-4;
    let f = |dx: SVector<f64, 12>| lyapunov_at(l, &dx, c1, c2);
    let e = |i: usize| SVector::<f64, 12>::from_fn(|k, _| if k == i { h } else { 0.0 });
    let mut out = SMatrix::<f64, 12, 12>::zeros();
    for i in 0..12 {
        for j in i..12 {
            let (a, b) = (e(i), e(j));
            let v = (f(a + b) - f(a - b) - f(b - a) + f(-a - b)) / (4.0 * h * h);
            out[(i, j)] = v;
            out[(j, i)] = v;
        }
    }
    out
}

/// Near hover V ≈ ½xᵀPx and V̇ ≈ xᵀ sym(PA) x (A the Jacobian): V decreases along every solution
/// near hover (x ≠ 0) if P ≻ 0 and sym(PA) ≺ 0; if sym(PA) has a positive eigenvalue V increases
/// along that direction arbitrarily close to hover. V is affine in (c1, c2), so three Hessians
/// give P(c1, c2) everywhere; the (c1, c2) scanned are a grid of the admissible intervals
/// (6.8)–(6.10) (else of the V ≻ 0 box c1 < √(m k_p), c2 < √(λ_min(J) k_R)).
fn v_decrease_near_hover(ctx: &AuditContext, l: &LocalFacts) -> Answer {
    let p0 = hessian(l, 0.0, 0.0);
    let p1 = hessian(l, 1.0, 0.0) - p0;
    let p2 = hessian(l, 0.0, 1.0) - p0;
    let a = l.lin.jacobian;
    let (m, kp, kr) = (ctx.platform.mass, ctx.gains.kp, ctx.gains.kr);
    let (jmin, _) = ctx.inertia_extremes();
    let intervals = analysis_of(ctx).and_then(|an| {
        let c1 = an.c1_interval().ok()?;
        let c2 = an.c2_interval(W2Variant::WORKING).ok()?;
        Some(((0.0, c1.upper), (c2.lower, c2.upper)))
    });
    let (region, (r1, r2)) = match intervals {
        Some(b) => ("the admissible intervals (6.8)–(6.10) (working W2)", b),
        None => (
            "the V ≻ 0 box c1 < √(m k_p), c2 < √(λ_min(J) k_R) ((6.8)–(6.10) admit none)",
            ((0.0, (m * kp).sqrt()), (0.0, (jmin * kr).sqrt())),
        ),
    };
    let n = 24;
    let mut best: Option<(f64, f64, f64, f64)> = None; // (c1, c2, λ_max(sym PA), λ_min(P))
    let mut decreasing = 0;
    for i in 1..=n {
        for k in 1..=n {
            let c1 = r1.0 + (r1.1 - r1.0) * i as f64 / (n + 1) as f64;
            let c2 = r2.0 + (r2.1 - r2.0) * k as f64 / (n + 1) as f64;
            let p = p0 + p1 * c1 + p2 * c2;
            let s = (p * a + a.transpose() * p) * 0.5;
            let lmax_s = SymmetricEigen::new(s).eigenvalues.max();
            let lmin_p = SymmetricEigen::new(p).eigenvalues.min();
            let scale = s.norm().max(f64::MIN_POSITIVE);
            if lmin_p > 1e-9 * p.norm() && lmax_s < -1e-9 * scale {
                decreasing += 1;
            }
            // Rank: V ≻ 0 first, then the most negative relative λ_max(sym PA).
            let key = |b: &(f64, f64, f64, f64)| (b.3 > 0.0, -b.2);
            let cand = (c1, c2, lmax_s / scale, lmin_p);
            if best.is_none_or(|b| key(&cand) > key(&b)) {
                best = Some(cand);
            }
        }
    }
    let (c1, c2, rel, lmin_p) = best.unwrap_or((f64::NAN, f64::NAN, f64::NAN, f64::NAN));
    let evidence = json!({
        "method": "V ≈ ½xᵀPx (P: central-difference Hessian of V at hover, step 1e-4, affine in c1, c2) and V̇ ≈ xᵀ·sym(PA)·x with A the exact closed-loop Jacobian (model::linearization); floating-point eigenvalues, not a certificate",
        "region": region,
        "c1_range": [r1.0, r1.1], "c2_range": [r2.0, r2.1],
        "grid": format!("{n} × {n} interior points"),
        "points_where_v_decreases": decreasing,
        "best": { "c1": c1, "c2": c2, "lambda_max_sym_PA_relative": rel, "lambda_min_P": lmin_p },
        "jacobian_hurwitz": l.hurwitz(),
    });
    let (answer, because) = if decreasing > 0 {
        (
            "yes",
            format!(
                "at {decreasing} of {} grid points of {region}, e.g. (c1, c2) = ({}, {}): P ≻ 0 and λ_max(sym(PA)) = {} ‖sym(PA)‖ < 0 (floating point; a certificate is i14b's)",
                n * n,
                sci(c1),
                sci(c2),
                sci(rel)
            ),
        )
    } else {
        (
            "not_found",
            format!(
                "at none of {} grid points of {region}: the best, (c1, c2) = ({}, {}), has λ_max(sym(PA)) = {} ‖sym(PA)‖ ≥ 0, so V̇ > 0 along some direction arbitrarily near hover there; a grid, not a proof over all (c1, c2)",
                n * n,
                sci(c1),
                sci(c2),
                sci(rel)
            ),
        )
    };
    Answer {
        question: Q_V_DECREASES.into(),
        answer,
        because,
        evidence,
    }
}

fn prop_6_1(view: &AuditView, local: Option<&LocalFacts>, adm: &Admissibility) -> MainResult {
    let deciding = view.deciders(&[MAIN_RESULT]);
    let support = view
        .graph
        .node(MAIN_RESULT)
        .map(|n| view.analysis.support[n.index()].clone());
    let derivation_broken = support
        .as_ref()
        .is_some_and(|s| !s.unsupported_by.is_empty());
    let premises_fail = adm.satisfiable == Some(false);
    let established = !derivation_broken && !premises_fail && adm.satisfiable == Some(true);
    let mut because = Vec::new();
    if premises_fail {
        because.push(format!(
            "its premise (6.11) cannot hold for these gains — {}",
            adm.answer.because
        ));
    } else if adm.satisfiable.is_none() {
        because.push(format!(
            "(6.11) undecided for these gains — {}",
            adm.answer.because
        ));
    }
    if let Some(s) = &support
        && !s.unsupported_by.is_empty()
    {
        because.push(format!(
            "its derivation rests on {} root finding(s)",
            s.unsupported_by.len()
        ));
    }
    if because.is_empty() {
        because.push("its premises hold for these gains and every step it rests on stands".into());
    }
    let holds_instead = local.map(|l| {
        if l.hurwitz() {
            format!(
                "local exponential stability of hover by Lyapunov's indirect method: the exact closed-loop Jacobian is Hurwitz, slowest rate {} 1/s (max Re λ = {}) — a region of attraction only from the certificate below, if any",
                fixed(l.lin.slowest_rate()),
                fixed(l.lin.spectral_abscissa())
            )
        } else {
            format!(
                "nothing: the closed-loop Jacobian at hover is not Hurwitz (max Re λ = {}, residual at origin {}), so hover is not locally exponentially stable for these gains",
                fixed(l.lin.spectral_abscissa()),
                sci(l.lin.residual_at_origin)
            )
        }
    });
    MainResult {
        id: MAIN_RESULT.into(),
        statement: "LES of hover with the Lyapunov function V of (6.15)–(6.17) on 𝒟 (6.12) under (6.7)–(6.11)".into(),
        status: if established { "established" } else { "not_established" },
        because: because.join("; "),
        deciding_findings: deciding,
        holds_instead: if established { None } else { holds_instead },
        evidence: json!({
            "support": support,
            "jacobian_hurwitz": local.map(LocalFacts::hurwitz),
            "slowest_rate": local.map(|l| l.lin.slowest_rate()),
            "eigenvalues_re_im": local.map(|l| l.lin.eigenvalues.iter().map(|e| [e.re, e.im]).collect::<Vec<_>>()),
            "condition_6_11": adm.answer.evidence,
        }),
    }
}

const STATIC_HOVER: [&str; 4] = ["Def 4.4", "Prop 4.2", "Prop 4.3", "Prop 4.4"];

fn static_hover(view: &AuditView) -> MainResult {
    let a = model::analysis::Analysis::of(&view.ctx.platform);
    let h = &a.hover;
    let deciding = view.deciders(&STATIC_HOVER);
    let failing: Vec<String> = STATIC_HOVER
        .iter()
        .filter(|id| view.verdict(id).is_some_and(is_finding))
        .map(|s| s.to_string())
        .collect();
    let established = h.statically_hoverable && h.definition_4_4 && failing.is_empty();
    let margin = h.solution.as_ref().map(|s| s.margin);
    let because = format!(
        "on {}: SHC of Prop 4.2 {} (rank F2 = 3: {}, (4.6): {}, δb̂ ∈ ℋ: {}{}), Def 4.4 by independent LPs {}, |𝒞| = {}{}",
        view.ctx.platform.name,
        if h.statically_hoverable {
            "met"
        } else {
            "not met"
        },
        h.rank_f2_full,
        h.kernel_thrust,
        h.in_margin_set,
        margin.map_or(String::new(), |m| format!(
            ", hover margin {} of the range",
            fixed(m)
        )),
        if h.definition_4_4 { "holds" } else { "fails" },
        h.controllable_rotors,
        if failing.is_empty() {
            String::new()
        } else {
            format!("; but {} are findings", view.with_verdicts(&failing))
        }
    );
    MainResult {
        id: STATIC_HOVER.join(", "),
        statement: "the audited platform is statically hoverable (Def 4.4) by the SHC (Prop 4.2), with a decoupled direction d⋆ (Prop 4.3)".into(),
        status: if established { "established" } else { "not_established" },
        because,
        deciding_findings: deciding,
        holds_instead: None,
        evidence: json!({
            "statically_hoverable_prop_4_2": h.statically_hoverable,
            "definition_4_4": h.definition_4_4,
            "hover_margin": margin,
            "d_star": h.solution.as_ref().map(|s| [s.d_star.x, s.d_star.y, s.d_star.z]),
        }),
    }
}

fn gains_sufficient(view: &AuditView, adm: &Admissibility) -> MainResult {
    let ids = ["(7.6)", "Sec 7.2 gains-sufficient"];
    let thesis = view.ctx.thesis_platform;
    let established = thesis && adm.satisfiable == Some(true);
    let status = if !thesis {
        "not_applicable"
    } else if established {
        "established"
    } else {
        "not_established"
    };
    let because = if thesis {
        format!(
            "(7.6) ∈ 𝒢 needs (6.8)–(6.11) for some c1, c2: {} — {}",
            adm.answer.answer, adm.answer.because
        )
    } else {
        "a claim about the thesis's gains (7.6); this audit runs on another platform or gains"
            .into()
    };
    MainResult {
        id: ids.join(", "),
        statement: "the gains (7.6) are admissible and 'sufficient to guarantee closed-loop stability in accordance with Proposition 6.1'".into(),
        status,
        because,
        deciding_findings: if thesis { view.deciders(&ids) } else { vec![] },
        holds_instead: None,
        evidence: json!({ "verdicts": ids.iter().map(|i| (i.to_string(), view.verdict(i).map(Verdict::as_str))).collect::<Vec<_>>() }),
    }
}

fn simulations(view: &AuditView) -> MainResult {
    let ids: Vec<&str> = view
        .verdicts
        .iter()
        .map(|(i, _)| i.as_str())
        .filter(|i| i.starts_with("Sec 7.3") || *i == "(7.7)" || *i == "(7.8)")
        .collect();
    let count = |p: fn(Verdict) -> bool| {
        ids.iter()
            .filter(|i| view.verdict(i).is_some_and(p))
            .count()
    };
    let holding = count(|v| matches!(v, Verdict::Verified | Verdict::HoldsOnSamples));
    let flagged = count(is_finding);
    let unchecked = count(|v| v == Verdict::NotChecked);
    let status = if unchecked == ids.len() {
        "not_applicable"
    } else if flagged == 0 {
        "established"
    } else {
        "not_established"
    };
    MainResult {
        id: "Sec 7.3".into(),
        statement: "the Ch. 7 manoeuvres: Ψ stays below 1 (so (6.7) holds), inputs and projections as reported, and they are covered by Prop 6.1".into(),
        status,
        because: format!(
            "{holding} of {} manoeuvre claims hold, {flagged} are findings, {unchecked} not checked",
            ids.len()
        ),
        deciding_findings: view.deciders(&ids),
        holds_instead: None,
        evidence: json!({ "claims": ids }),
    }
}

/// Three significant digits in scientific notation.
fn sci(x: f64) -> String {
    format!("{x:.2e}")
}

/// Four decimals.
fn fixed(x: f64) -> String {
    format!("{x:.4}")
}

impl Summary {
    /// The bottom line as text lines (terminal and Markdown share them): Prop 6.1 with why, the
    /// deciding root findings, what holds instead and the explicit questions; then the other main
    /// results; then the finding counts. Indented lines belong to the result above them.
    pub fn lines(&self) -> Vec<String> {
        let mut out = Vec::new();
        for r in &self.main_results {
            let status = r.status.to_uppercase().replace('_', " ");
            out.push(format!("{} — {}: {status}", r.id, r.statement));
            out.push(format!("  why: {}", r.because));
            if !r.deciding_findings.is_empty() {
                let shown: Vec<&str> = r
                    .deciding_findings
                    .iter()
                    .take(8)
                    .map(String::as_str)
                    .collect();
                let more = r.deciding_findings.len() - shown.len();
                let what = if r.status == "established" {
                    "findings in its support (not deciding: the result is computed for this platform)"
                } else {
                    "deciding root findings, nearest first"
                };
                let tail = if more > 0 {
                    format!(" (+{more} more)")
                } else {
                    String::new()
                };
                out.push(format!("  {what}: {}{tail}", shown.join(", ")));
            }
            if let Some(h) = &r.holds_instead {
                out.push(format!("  what holds instead: {h}"));
            }
            if r.id == MAIN_RESULT {
                for c in &self.certified {
                    out.push(format!("  certified: {}", c.statement));
                }
                for q in &self.questions {
                    let a = q.answer.replace('_', " ").to_uppercase();
                    out.push(format!("  Q: {} {a} — {}", q.question, q.because));
                }
            }
        }
        out.push(format!(
            "{} root findings ({} claims with a finding; duplicates counted once), ranked in the JSON's root_findings",
            self.root_findings, self.findings
        ));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registry::parse_table;

    fn view_with<'a>(
        ctx: &'a AuditContext,
        verdicts: &'a [(String, Verdict)],
        graph: &'a ProofGraph,
        analysis: &'a GraphAnalysis,
    ) -> AuditView<'a> {
        AuditView {
            ctx,
            verdicts,
            graph,
            analysis,
        }
    }

    /// A deciding verdict moves the Prop 6.1 line: with the main result's own step violated, it
    /// is listed as deciding and the derivation is reported broken.
    #[test]
    fn the_bottom_line_changes_when_a_deciding_verdict_changes() {
        let ctx = AuditContext::thesis_default();
        let table = parse_table("[\"Prop 6.1\"]\nuses = [\"(6.1)\"]\n[\"(6.1)\"]\n").unwrap();
        let graph = ProofGraph::build(&["(6.1)", "Prop 6.1"], &table);
        let ok = vec![
            ("(6.1)".to_string(), Verdict::Verified),
            ("Prop 6.1".to_string(), Verdict::Verified),
        ];
        let a = graph.analyse(&[Verdict::Verified, Verdict::Verified]);
        let adm = Admissibility {
            satisfiable: Some(true),
            answer: Answer {
                question: "q".into(),
                answer: "yes",
                because: "b".into(),
                evidence: json!({}),
            },
        };
        let line = prop_6_1(&view_with(&ctx, &ok, &graph, &a), None, &adm);
        assert_eq!(line.status, "established");
        assert!(line.deciding_findings.is_empty());
        let bad = vec![
            ("(6.1)".to_string(), Verdict::Violated),
            ("Prop 6.1".to_string(), Verdict::Verified),
        ];
        let a = graph.analyse(&[Verdict::Violated, Verdict::Verified]);
        let line = prop_6_1(&view_with(&ctx, &bad, &graph, &a), None, &adm);
        assert_eq!(line.status, "not_established");
        assert_eq!(line.deciding_findings, vec!["(6.1)".to_string()]);
        assert!(line.because.contains("root finding"), "{}", line.because);
    }

    /// The thesis gains: Hurwitz, and (6.11) impossible by the certificate. Negative control: a
    /// negative k_v makes the Jacobian not Hurwitz and the "holds instead" line says so.
    #[test]
    fn what_holds_instead_follows_the_jacobian() {
        let ctx = AuditContext::thesis_default();
        let l = LocalFacts::of(&ctx).unwrap();
        assert!(l.hurwitz());
        let adm = admissibility(&ctx);
        assert_eq!(adm.satisfiable, Some(false), "{}", adm.answer.because);
        let graph = ProofGraph::build(&["Prop 6.1"], &Default::default());
        let a = graph.analyse(&[Verdict::Verified]);
        let v = vec![("Prop 6.1".to_string(), Verdict::Verified)];
        let line = prop_6_1(&view_with(&ctx, &v, &graph, &a), Some(&l), &adm);
        assert_eq!(line.status, "not_established");
        assert!(line.holds_instead.as_ref().unwrap().contains("Hurwitz"));
        let mut bad = ctx.clone();
        bad.gains.kv = -1.0;
        let l = LocalFacts::of(&bad).unwrap();
        assert!(!l.hurwitz());
        let line = prop_6_1(&view_with(&bad, &v, &graph, &a), Some(&l), &adm);
        assert!(line.holds_instead.unwrap().contains("not Hurwitz"));
    }

    /// The local quadratic test agrees with the exact V̇ along the flow (fuzz::flow, dual numbers):
    /// at x = ε u, u the top eigenvector of sym(PA), V̇(x) ≈ ε² λ_max; and at the bottom
    /// eigenvector V̇ ≈ ε² λ_min (negative control: the other sign).
    #[test]
    fn the_local_quadratic_matches_the_exact_rate_of_v() {
        let ctx = AuditContext::thesis_default();
        let l = LocalFacts::of(&ctx).unwrap();
        let mut setup = fuzz::Setup::thesis().unwrap();
        let (c1, c2) = (
            0.5 * setup.c1_upper,
            0.5 * (setup.c2_interval.0 + setup.c2_interval.1),
        );
        setup.c1 = c1;
        setup.c2 = c2;
        let p0 = hessian(&l, 0.0, 0.0);
        let p = p0 + (hessian(&l, 1.0, 0.0) - p0) * c1 + (hessian(&l, 0.0, 1.0) - p0) * c2;
        let a = l.lin.jacobian;
        let sym = (p * a + a.transpose() * p) * 0.5;
        let eig = SymmetricEigen::new(sym);
        for pick in [eig.eigenvalues.imax(), eig.eigenvalues.imin()] {
            let (lambda, u) = (
                eig.eigenvalues[pick],
                eig.eigenvectors.column(pick).into_owned(),
            );
            let eps = 1e-4;
            let x = u * eps;
            let state = State {
                p: Vector3::new(x[0], x[1], x[2]),
                v: Vector3::new(x[3], x[4], x[5]),
                r: l.lin.equilibrium_attitude * exp_so3(&Vector3::new(x[6], x[7], x[8])),
                omega: Vector3::new(x[9], x[10], x[11]),
            };
            let f = fuzz::flow::flow(&setup, &state);
            let exact = f.v1_dot + f.v2_dot;
            let quad = lambda * eps * eps;
            assert!(
                (exact - quad).abs() <= 1e-3 * quad.abs() + 1e-12,
                "λ = {lambda}: exact V̇ = {exact}, quadratic {quad}"
            );
        }
    }

    /// The static-hover line names the failing claims with their verdicts: with Prop 4.3 violated it
    /// is not established and says "Prop 4.3 [violated]"; with all four verified it is established.
    #[test]
    fn the_static_hover_line_names_its_failing_claims() {
        let ctx = AuditContext::thesis_default();
        let graph = ProofGraph::build(&STATIC_HOVER, &Default::default());
        let with = |bad: Verdict| -> MainResult {
            let v: Vec<(String, Verdict)> = STATIC_HOVER
                .iter()
                .map(|id| {
                    (
                        id.to_string(),
                        if *id == "Prop 4.3" {
                            bad
                        } else {
                            Verdict::Verified
                        },
                    )
                })
                .collect();
            let verdicts: Vec<Verdict> = v.iter().map(|(_, x)| *x).collect();
            let a = graph.analyse(&verdicts);
            static_hover(&view_with(&ctx, &v, &graph, &a))
        };
        let ok = with(Verdict::Verified);
        assert_eq!(ok.status, "established", "{}", ok.because);
        assert!(!ok.because.contains("findings"), "{}", ok.because);
        let bad = with(Verdict::Violated);
        assert_eq!(bad.status, "not_established");
        assert!(
            bad.because
                .ends_with("; but Prop 4.3 [violated] are findings"),
            "{}",
            bad.because
        );
    }

    /// The floating-point grid of (c1, c2) is interior to the region it names: its best point lies
    /// strictly inside both ranges, and the count of decreasing points is at most the n² scanned.
    #[test]
    fn the_near_hover_grid_stays_inside_its_region() {
        let ctx = AuditContext::thesis_default();
        let l = LocalFacts::of(&ctx).unwrap();
        let e = v_decrease_near_hover(&ctx, &l).evidence;
        for (c, range) in [("c1", "c1_range"), ("c2", "c2_range")] {
            let x = e["best"][c].as_f64().unwrap();
            let (lo, hi) = (e[range][0].as_f64().unwrap(), e[range][1].as_f64().unwrap());
            assert!(lo < x && x < hi, "{c} = {x} outside ({lo}, {hi})");
        }
        assert!(e["points_where_v_decreases"].as_u64().unwrap() <= 24 * 24);
    }

    /// The Hessian of V at hover is P ≻ 0 for small positive c1, c2, and its (e_p, v) block is the
    /// one of (6.16) exactly: [[k_p I, c1 I], [c1 I, m I]].
    #[test]
    fn the_hessian_of_v_has_the_translational_block_of_6_16() {
        let ctx = AuditContext::thesis_default();
        let l = LocalFacts::of(&ctx).unwrap();
        let c1 = 0.1;
        let p = hessian(&l, c1, 0.05);
        let (m, kp) = (ctx.platform.mass, ctx.gains.kp);
        for i in 0..3 {
            assert!((p[(i, i)] - kp).abs() < 1e-5 + 0.05 * kp, "{}", p[(i, i)]);
            assert!(
                (p[(3 + i, 3 + i)] - m).abs() < 1e-5 + 0.05 * m,
                "{}",
                p[(3 + i, 3 + i)]
            );
        }
        assert!(SymmetricEigen::new(p).eigenvalues.min() > 0.0);
    }
}
