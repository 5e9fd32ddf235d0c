//! What `hoverproof gains --json` prints (docs/gains-json.md): plain objects with named fields,
//! snake_case words, an explicit `status` where the computation can come out empty, `null` for
//! "not computed" — no `{"Ok": …}` wrappers, no Rust enum names, no unnamed pairs (issue 18).

use serde::Serialize;

use super::{Admissibility, CriterionVerdict, GainsReport, VariantReport, text};
use crate::conditions::{C1Bound, C1Empty, C2Bound, C2Empty};
use crate::quantities::W2Variant;
use crate::region::Criterion;

/// The whole report.
#[derive(Clone, Debug, Serialize)]
pub struct GainsJson {
    /// The overall verdict (the first line of the text).
    pub verdict: VerdictJson,
    /// Plant constants: mass [kg], gravity [m/s²], j_min, j_max [kg·m²], gamma (6.26) [1/m].
    pub plant: crate::PlantConstants,
    /// kp [N/m], kv [N·s/m], kr [N·m/rad], kw [N·m·s/rad].
    pub gains: model::Gains,
    /// psi (6.50), delta (D.8), omega_max (6.25) [rad/s], ep_max (Sec. 6.3.1) [m].
    pub params: crate::AnalysisParams,
    /// e_R^max (6.53), α (6.38), β (6.39).
    pub derived: DerivedJson,
    /// (6.8).
    pub c1_interval: C1Json,
    /// One entry per statement of W2, the working one first.
    pub statements: Vec<StatementJson>,
    /// With --tune: the Sec. 7.2 reproduction; otherwise null.
    pub reproduction: Option<ReproductionJson>,
    /// With --synthesize: four searches; otherwise empty.
    pub synthesis: Vec<SynthesisJson>,
    /// With --tune: the App. E identities in exact rational arithmetic; otherwise empty.
    pub appendix_e: Vec<AlgebraJson>,
}

/// The overall verdict.
#[derive(Clone, Debug, Serialize)]
pub struct VerdictJson {
    /// admissible | no_c1 | no_c2 | certified_not | not_found.
    pub admissibility: Admissibility,
    /// True only for `admissible`.
    pub admissible: bool,
    /// The statement of W2 the verdict is judged under.
    pub w2_statement: Statement,
    /// The verdict line as the text prints it.
    pub text: String,
}

/// Derived quantities.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DerivedJson {
    /// e_R^max (6.53).
    pub attitude_error_max: f64,
    /// α (6.38).
    pub alpha: f64,
    /// β (6.39).
    pub beta: f64,
}

/// The statement of W2.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Statement {
    /// (6.41) as printed.
    Printed,
    /// Prop 6.1's statement.
    Proposition,
    /// Re-derived from (6.36)/(6.37) (the working statement).
    Rederived,
}

impl From<W2Variant> for Statement {
    fn from(v: W2Variant) -> Self {
        match v {
            W2Variant::Printed => Statement::Printed,
            W2Variant::Proposition => Statement::Proposition,
            W2Variant::Rederived => Statement::Rederived,
        }
    }
}

/// A bound of (6.8)–(6.10), by the App. E label that derives it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundJson {
    /// (E.1) √(m k_p).
    SqrtMassKp,
    /// (E.2) k_v(1 − e_R^max).
    VelocityDiagonal,
    /// (E.2) the det W1 > 0 bound.
    DetW1,
    /// (E.3) √(λ_min(J) k_R).
    SqrtJminKr,
    /// (E.4) √(λ_max(J) k_R 2/(2 − ψ)).
    SqrtM22,
    /// (E.5) k_ω/(1 + k_v γ α (β + k_ω)).
    AngularDiagonal,
    /// (E.10) c_{2,+}.
    RootPlus,
    /// (E.5) k_v λ(J) α (m g + k_R γ).
    AttitudeDiagonal,
    /// (E.10) c_{2,−}.
    RootMinus,
}

impl From<C1Bound> for BoundJson {
    fn from(b: C1Bound) -> Self {
        match b {
            C1Bound::SqrtMassKp => BoundJson::SqrtMassKp,
            C1Bound::VelocityDiagonal => BoundJson::VelocityDiagonal,
            C1Bound::DetW1 => BoundJson::DetW1,
        }
    }
}

impl From<C2Bound> for BoundJson {
    fn from(b: C2Bound) -> Self {
        match b {
            C2Bound::SqrtJminKr => BoundJson::SqrtJminKr,
            C2Bound::SqrtM22 => BoundJson::SqrtM22,
            C2Bound::AngularDiagonal => BoundJson::AngularDiagonal,
            C2Bound::RootPlus => BoundJson::RootPlus,
            C2Bound::AttitudeDiagonal => BoundJson::AttitudeDiagonal,
            C2Bound::RootMinus => BoundJson::RootMinus,
        }
    }
}

/// One bound with its value and its formula in words.
#[derive(Clone, Debug, Serialize)]
pub struct BoundValue {
    pub bound: BoundJson,
    pub formula: &'static str,
    pub value: f64,
}

/// (6.8): the c1 interval (0, upper) [kg/s], or why it is empty.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum C1Json {
    /// 0 < c1 < upper.
    Nonempty {
        upper: f64,
        active_bound: BoundJson,
        bounds: Vec<BoundValue>,
    },
    /// No c1.
    Empty {
        reason: &'static str,
        bound: BoundJson,
        value: f64,
        text: String,
    },
}

/// (6.9)–(6.10): the c2 interval (lower, upper) [kg·m²/s], or why it is empty.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum C2Json {
    /// lower < c2 < upper.
    Nonempty {
        lower: f64,
        lower_active_bound: BoundJson,
        upper: f64,
        upper_active_bound: BoundJson,
        det_w2: DetW2Json,
    },
    /// Δ ≤ 0 (Remark 6).
    DiscriminantNonPositive { discriminant: f64, text: String },
    /// B ≤ 0 (Remark 6).
    RootsNotPositive { b: f64, text: String },
    /// (6.10)'s lower bound is not below (6.9)'s upper bound.
    BoundsCross {
        lower: f64,
        lower_active_bound: BoundJson,
        upper: f64,
        upper_active_bound: BoundJson,
        text: String,
    },
}

/// (E.6): det W2 = −A c2² + B c2 − C.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DetW2Json {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub discriminant: f64,
    /// c_{2,−} and c_{2,+}; null when Δ ≤ 0.
    pub roots: Option<RootsJson>,
}

/// The two roots of det W2 = 0.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct RootsJson {
    pub minus: f64,
    pub plus: f64,
}

/// One statement of W2.
#[derive(Clone, Debug, Serialize)]
pub struct StatementJson {
    pub w2_statement: Statement,
    /// True for the statement the derivation supports (the verdict's).
    pub working: bool,
    pub c2_interval: C2Json,
    /// (6.11), the block criterion, and both with κ free.
    pub criteria: Vec<CriterionJson>,
}

/// Which criterion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CriterionName {
    /// (6.11).
    #[serde(rename = "eq_6_11")]
    Eq6_11,
    /// Sec. 8.2 (i): the block matrix M ≻ 0.
    BlockMatrix,
}

/// pass / fail / not applicable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Holds,
    Fails,
    NotApplicable,
}

/// One criterion under one statement.
#[derive(Clone, Debug, Serialize)]
pub struct CriterionJson {
    pub criterion: CriterionName,
    /// "(6.11)", "Sec. 8.2 (i) block criterion", … (with κ free: Sec. 8.2 (ii)).
    pub label: &'static str,
    /// True when V = V1 + κ V2 with κ free (Sec. 8.2 (ii)); false for the thesis's κ = 1.
    pub kappa_free: bool,
    pub status: Status,
    /// The best multipliers found; null when not applicable.
    pub best: Option<BestJson>,
    /// An optimiser-free certificate that the criterion fails for every admissible (c1, c2) (and κ);
    /// null when none was found or the criterion is not applicable.
    pub certificate: Option<CertificateJson>,
    /// The exponential rate (Sec. 6.5) when the criterion holds with κ = 1; otherwise null.
    pub rate: Option<RateJson>,
}

/// Best multipliers.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct BestJson {
    /// [kg/s].
    pub c1: f64,
    /// [kg·m²/s].
    pub c2: f64,
    pub kappa: f64,
    /// The (6.11) margin 4λ_min(W1)λ_min(W2) − ‖W̃‖², or λ_min(M) for the block criterion.
    pub objective: f64,
}

/// "good_upper ≤ bad_lower ⇒ impossible".
#[derive(Clone, Copy, Debug, Serialize)]
pub struct CertificateJson {
    /// Upper bound of the quantity that must be large (4λ_min(W1)λ_min(W2) for (6.11)).
    pub good_upper: f64,
    /// Lower bound of the quantity that must be small (‖W̃‖² for (6.11)).
    pub bad_lower: f64,
}

/// Sec. 6.5 rates [1/s].
#[derive(Clone, Copy, Debug, Serialize)]
pub struct RateJson {
    pub v_rate: f64,
    pub state_rate: f64,
    pub lambda_q: f64,
    pub lambda_lo: f64,
    pub lambda_hi: f64,
}

/// The Sec. 7.2 reproduction.
#[derive(Clone, Debug, Serialize)]
pub struct ReproductionJson {
    /// Every ψ in (0, 1) with c1^max(ψ) = 0.346885.
    pub psi_roots: Vec<f64>,
    /// The ψ interval whose c1^max rounds to 0.346885; null when none.
    pub psi_rounding_interval: Option<IntervalJson>,
    /// Per statement of W2, the (δ, ω^max) that give the printed c2 interval.
    pub c2: Vec<C2ReproductionJson>,
}

/// A closed interval.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct IntervalJson {
    pub lo: f64,
    pub hi: f64,
}

/// (δ, ω^max) solutions under one statement.
#[derive(Clone, Debug, Serialize)]
pub struct C2ReproductionJson {
    pub w2_statement: Statement,
    pub solutions: Vec<C2SolutionJson>,
}

/// One (δ, ω^max).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct C2SolutionJson {
    pub delta: f64,
    /// [rad/s].
    pub omega_max: f64,
    pub lower: f64,
    pub upper: f64,
    pub residual: f64,
    pub rounds_to_target: bool,
    /// δ ≥ 0.
    pub admissible: bool,
}

/// One gain synthesis.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct SynthesisJson {
    pub criterion: CriterionName,
    pub kappa_free: bool,
    pub w2_statement: Statement,
    /// Lower corner of the gain box (kp, kv, kr, kw).
    pub lower: [f64; 4],
    pub upper: [f64; 4],
    pub restarts: usize,
    pub seed: u64,
    pub outer_iterations: u64,
    pub found: bool,
    pub best_gains: model::Gains,
    pub best: BestJson,
}

/// One App. E identity checked in exact arithmetic.
#[derive(Clone, Debug, Serialize)]
pub struct AlgebraJson {
    pub claim: &'static str,
    pub points: usize,
    pub true_side: usize,
    pub holds: bool,
    /// The first point where the two sides differ (symbol → "p/q"); null when none.
    pub mismatch: Option<std::collections::BTreeMap<&'static str, String>>,
}

fn criterion_name(c: Criterion) -> CriterionName {
    match c {
        Criterion::Final => CriterionName::Eq6_11,
        Criterion::Block => CriterionName::BlockMatrix,
    }
}

fn c1_json(iv: &Result<crate::conditions::C1Interval, C1Empty>) -> C1Json {
    match iv {
        Ok(iv) => C1Json::Nonempty {
            upper: iv.upper,
            active_bound: iv.active.into(),
            bounds: iv
                .bounds
                .iter()
                .map(|&(b, value)| BoundValue {
                    bound: b.into(),
                    formula: text::c1_bound_words(b),
                    value,
                })
                .collect(),
        },
        Err(e @ C1Empty::NonPositiveUpperBound { bound, value }) => C1Json::Empty {
            reason: "non_positive_upper_bound",
            bound: (*bound).into(),
            value: *value,
            text: text::c1_empty_words(e),
        },
    }
}

fn c2_json(iv: &Result<crate::conditions::C2Interval, C2Empty>) -> C2Json {
    match iv {
        Ok(iv) => C2Json::Nonempty {
            lower: iv.lower,
            lower_active_bound: iv.lower_active.into(),
            upper: iv.upper,
            upper_active_bound: iv.upper_active.into(),
            det_w2: DetW2Json {
                a: iv.quadratic.a,
                b: iv.quadratic.b,
                c: iv.quadratic.c,
                discriminant: iv.quadratic.discriminant,
                roots: iv
                    .quadratic
                    .roots
                    .map(|(minus, plus)| RootsJson { minus, plus }),
            },
        },
        Err(e) => {
            let text = text::c2_empty_words(e);
            match *e {
                C2Empty::DiscriminantNonPositive { discriminant } => {
                    C2Json::DiscriminantNonPositive { discriminant, text }
                }
                C2Empty::RootsNotPositive { b } => C2Json::RootsNotPositive { b, text },
                C2Empty::BoundsCross {
                    lower,
                    lower_active,
                    upper,
                    upper_active,
                } => C2Json::BoundsCross {
                    lower,
                    lower_active_bound: lower_active.into(),
                    upper,
                    upper_active_bound: upper_active.into(),
                    text,
                },
            }
        }
    }
}

fn criterion_json(c: &CriterionVerdict) -> CriterionJson {
    CriterionJson {
        criterion: criterion_name(c.criterion),
        label: text::criterion_label(c.criterion, c.kappa_free),
        kappa_free: c.kappa_free,
        status: match c.tuned {
            None => Status::NotApplicable,
            Some(t) if t.holds => Status::Holds,
            Some(_) => Status::Fails,
        },
        best: c.tuned.map(|t| BestJson {
            c1: t.c1,
            c2: t.c2,
            kappa: t.kappa,
            objective: t.objective,
        }),
        certificate: c
            .obstruction
            .filter(|o| o.impossible)
            .map(|o| CertificateJson {
                good_upper: o.good_upper,
                bad_lower: o.bad_lower,
            }),
        rate: c.rate.filter(|r| r.certified).map(|r| RateJson {
            v_rate: r.v_rate,
            state_rate: r.state_rate,
            lambda_q: r.lambda_q,
            lambda_lo: r.lambda_lo,
            lambda_hi: r.lambda_hi,
        }),
    }
}

fn statement_json(v: &VariantReport) -> StatementJson {
    StatementJson {
        w2_statement: v.variant.into(),
        working: v.variant == W2Variant::WORKING,
        c2_interval: c2_json(&v.c2_interval),
        criteria: v.verdicts.iter().map(criterion_json).collect(),
    }
}

impl GainsJson {
    /// The view of `r`.
    pub fn new(r: &GainsReport) -> Self {
        let mut statements: Vec<StatementJson> = r.variants.iter().map(statement_json).collect();
        // The working statement first: it is the verdict's.
        statements.sort_by_key(|s| !s.working);
        GainsJson {
            verdict: VerdictJson {
                admissibility: r.admissibility(),
                admissible: r.admissibility().is_admissible(),
                w2_statement: W2Variant::WORKING.into(),
                text: text::verdict_line(r, "this platform"),
            },
            plant: r.analysis.plant,
            gains: r.analysis.gains,
            params: r.analysis.params,
            derived: DerivedJson {
                attitude_error_max: r.attitude_error_max,
                alpha: r.alpha,
                beta: r.beta,
            },
            c1_interval: c1_json(&r.c1_interval),
            statements,
            reproduction: r.reproduction.as_ref().map(|rep| ReproductionJson {
                psi_roots: rep.psi.roots.clone(),
                psi_rounding_interval: rep
                    .psi
                    .rounding_interval
                    .map(|(lo, hi)| IntervalJson { lo, hi }),
                c2: rep
                    .c2
                    .iter()
                    .map(|c| C2ReproductionJson {
                        w2_statement: c.variant.into(),
                        solutions: c
                            .solutions
                            .iter()
                            .map(|x| C2SolutionJson {
                                delta: x.delta,
                                omega_max: x.omega_max,
                                lower: x.lower,
                                upper: x.upper,
                                residual: x.residual,
                                rounds_to_target: x.rounds_to_target,
                                admissible: x.admissible,
                            })
                            .collect(),
                    })
                    .collect(),
            }),
            synthesis: r
                .synthesis
                .iter()
                .map(|x| SynthesisJson {
                    criterion: criterion_name(x.config.criterion),
                    kappa_free: x.config.free_kappa,
                    w2_statement: x.config.variant.into(),
                    lower: x.config.lower,
                    upper: x.config.upper,
                    restarts: x.config.restarts,
                    seed: x.config.seed,
                    outer_iterations: x.config.outer_iters,
                    found: x.found,
                    best_gains: x.best_gains,
                    best: BestJson {
                        c1: x.best.c1,
                        c2: x.best.c2,
                        kappa: x.best.kappa,
                        objective: x.best.score,
                    },
                })
                .collect(),
            appendix_e: r
                .appendix_e
                .iter()
                .map(|c| AlgebraJson {
                    claim: c.claim,
                    points: c.points,
                    true_side: c.true_side,
                    holds: c.holds(),
                    mismatch: c
                        .mismatch
                        .as_ref()
                        .map(|m| m.values.iter().cloned().collect()),
                })
                .collect(),
        }
    }
}
