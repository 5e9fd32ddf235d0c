//! The claims of Ch. 6 and App. C–D as falsifiable properties of one state.
//!
//! Each claim is a registry entry named by its exact thesis label. Evaluated at a [`Point`] it
//! returns both sides (with V̇1, V̇2, ω_d exact from dual numbers), the intermediate bounds it is
//! built from (so that a violation of (6.40) is traced to the first sub-bound that fails), and the
//! terms that enter. Every claim has a deliberately weakened copy (`weakened = true`: a dropped term
//! or a halved coefficient, named in [`Claim::weakening`]) that the engine must falsify.

use bounds::W2Variant;
use bounds::linalg::{lambda_max2, lambda_min2, operator_norm2};
use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::point::{Assumption, Point};
use crate::sampler::Domain;
use crate::setup::Setup;

/// Relative tolerance of an inequality or equality check (rounding of f64 at these magnitudes).
pub const TOL_REL: f64 = 1e-9;
/// Absolute tolerance (the rounding floor of Ψ = (3 − tr R_dᵀR)/2 near Ψ = 0).
pub const TOL_ABS: f64 = 1e-12;
/// Looser tolerance for identity steps (sums of many terms that cancel).
const STEP_EQ_REL: f64 = 1e-7;
const STEP_EQ_ABS: f64 = 1e-10;

/// lhs ≤ rhs, or lhs = rhs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Relation {
    #[serde(rename = "<=")]
    Le,
    #[serde(rename = "==")]
    Eq,
}

/// Floor of the ratio's denominator: two quantities that both vanish up to rounding (Ψ and ½‖e_R‖²
/// at the origin) must not score a ratio of ±1.
pub const RATIO_FLOOR: f64 = 1e-9;

/// (lhs − rhs)/(|lhs| + |rhs|) for ≤, |lhs − rhs|/(|lhs| + |rhs|) for =, with the denominator
/// floored at [`RATIO_FLOOR`].
pub fn violation_ratio(lhs: f64, rhs: f64, relation: Relation) -> f64 {
    let den = lhs.abs() + rhs.abs() + RATIO_FLOOR;
    let num = match relation {
        Relation::Le => lhs - rhs,
        Relation::Eq => (lhs - rhs).abs(),
    };
    if !(lhs.is_finite() && rhs.is_finite()) {
        return 1.0;
    }
    num / den
}

fn violated_with(lhs: f64, rhs: f64, relation: Relation, rel: f64, abs: f64) -> bool {
    let gap = match relation {
        Relation::Le => lhs - rhs,
        Relation::Eq => (lhs - rhs).abs(),
    };
    !(lhs.is_finite() && rhs.is_finite())
        || (gap > abs && violation_ratio(lhs, rhs, relation) > rel)
}

/// One intermediate bound of a composite claim.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub name: &'static str,
    pub lhs: f64,
    pub rhs: f64,
    pub relation: Relation,
}

impl Step {
    fn le(name: &'static str, lhs: f64, rhs: f64) -> Self {
        Step {
            name,
            lhs,
            rhs,
            relation: Relation::Le,
        }
    }
    fn eq(name: &'static str, lhs: f64, rhs: f64) -> Self {
        Step {
            name,
            lhs,
            rhs,
            relation: Relation::Eq,
        }
    }
    /// Whether this step fails.
    pub fn violated(&self) -> bool {
        match self.relation {
            Relation::Le => violated_with(self.lhs, self.rhs, self.relation, TOL_REL, TOL_ABS),
            Relation::Eq => {
                violated_with(self.lhs, self.rhs, self.relation, STEP_EQ_REL, STEP_EQ_ABS)
            }
        }
    }
}

/// A fixed-capacity list on the stack (claims are evaluated millions of times).
#[derive(Clone, Copy, Debug)]
pub struct Small<T: Copy, const N: usize> {
    items: [Option<T>; N],
    len: usize,
}

impl<T: Copy, const N: usize> Default for Small<T, N> {
    fn default() -> Self {
        Small {
            items: [None; N],
            len: 0,
        }
    }
}

impl<T: Copy, const N: usize> Small<T, N> {
    /// Appends; panics past capacity (a programming error in a claim definition).
    pub fn push(&mut self, t: T) {
        self.items[self.len] = Some(t);
        self.len += 1;
    }
    pub fn iter(&self) -> impl Iterator<Item = &T> {
        self.items[..self.len].iter().flatten()
    }
}

/// A claim evaluated at one point.
#[derive(Clone, Copy, Debug)]
pub struct Value {
    pub lhs: f64,
    pub rhs: f64,
    pub relation: Relation,
    /// The intermediate bounds, in the order the proof chains them.
    pub steps: Small<Step, 16>,
    /// Named terms that enter lhs and rhs.
    pub terms: Small<(&'static str, f64), 8>,
}

impl Value {
    fn new(lhs: f64, rhs: f64, relation: Relation) -> Self {
        Value {
            lhs,
            rhs,
            relation,
            steps: Small::default(),
            terms: Small::default(),
        }
    }
    fn le(lhs: f64, rhs: f64) -> Self {
        Self::new(lhs, rhs, Relation::Le)
    }
    fn step(mut self, s: Step) -> Self {
        self.steps.push(s);
        self
    }
    fn term(mut self, name: &'static str, v: f64) -> Self {
        self.terms.push((name, v));
        self
    }
    /// A two-sided claim a ≤ b ≤ c: the worse side is the headline, both are steps.
    fn two_sided(lower: Step, upper: Step) -> Self {
        let worse = if violation_ratio(lower.lhs, lower.rhs, Relation::Le)
            >= violation_ratio(upper.lhs, upper.rhs, Relation::Le)
        {
            lower
        } else {
            upper
        };
        Value::le(worse.lhs, worse.rhs).step(lower).step(upper)
    }
    /// The violation ratio of the headline.
    pub fn ratio(&self) -> f64 {
        violation_ratio(self.lhs, self.rhs, self.relation)
    }
    /// Whether the headline is violated beyond rounding.
    pub fn violated(&self) -> bool {
        violated_with(self.lhs, self.rhs, self.relation, TOL_REL, TOL_ABS)
    }
    /// The first intermediate bound that fails, in proof order.
    pub fn first_failing_step(&self) -> Option<&Step> {
        self.steps.iter().find(|s| s.violated())
    }
}

/// One registry claim.
#[derive(Clone, Copy)]
pub struct Claim {
    /// The exact thesis label, e.g. "(6.40)".
    pub id: &'static str,
    /// What is claimed, in words.
    pub statement: &'static str,
    /// Where the thesis claims it (the sampled set).
    pub domain: Domain,
    /// Extra assumptions the proof step makes that 𝒟 does not imply.
    pub premises: &'static [Assumption],
    /// What the negative control changes.
    pub weakening: &'static str,
    eval: fn(&K, &Point, bool) -> Value,
}

impl std::fmt::Debug for Claim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Claim").field("id", &self.id).finish()
    }
}

impl Claim {
    /// The claim at `p` (the thesis statement, or its weakened copy).
    pub fn evaluate(&self, setup: &Setup, p: &Point, weakened: bool) -> Value {
        (self.eval)(&K::new(setup), p, weakened)
    }
}

/// The constants of Ch. 6 in the thesis's symbols.
#[derive(Clone, Copy, Debug)]
struct K<'a> {
    s: &'a Setup,
    m: f64,
    mg: f64,
    kp: f64,
    kv: f64,
    kr: f64,
    kw: f64,
    jmin: f64,
    jmax: f64,
    gamma: f64,
    psi: f64,
    wmax: f64,
    e: f64,
    hf: f64,
    c1: f64,
    c2: f64,
    /// (6.36), computed once per setup.
    omega_d_636: bounds::quantities::OmegaDBound,
}

impl<'a> K<'a> {
    fn new(s: &'a Setup) -> Self {
        let a = &s.analysis;
        K {
            s,
            m: a.plant.mass,
            mg: a.plant.weight(),
            kp: a.gains.kp,
            kv: a.gains.kv,
            kr: a.gains.kr,
            kw: a.gains.kw,
            jmin: a.plant.j_min,
            jmax: a.plant.j_max,
            gamma: a.plant.gamma,
            psi: a.params.psi,
            wmax: a.params.omega_max,
            e: a.attitude_error_max(),
            hf: s.heading_factor(),
            c1: s.c1,
            c2: s.c2,
            omega_d_636: a.omega_d_bound(),
        }
    }
}

fn half_if(w: bool) -> f64 {
    if w { 0.5 } else { 1.0 }
}

fn form(a: &Vector2<f64>, m: &Matrix2<f64>, b: &Vector2<f64>) -> f64 {
    (a.transpose() * m * b)[0]
}

// ---- Sec. 6.3.1: the sub-bounds of V̇1 -----------------------------------------------------

/// (6.23): −c1 (k_v/m) e_pᵀv ≤ c1 (k_v/m) ‖e_p‖‖v‖.
fn s623(k: &K, p: &Point, w: bool) -> Step {
    let (e_p, v, _, _) = p.vectors();
    let c = k.c1 * k.kv / k.m;
    Step::le(
        "(6.23)",
        -c * e_p.dot(&v),
        c * p.z1[0] * p.z1[1] * half_if(w),
    )
}

/// (6.24): ‖(c1/m) e_p + v‖ ≤ (c1/m)‖e_p‖ + ‖v‖.
fn s624(k: &K, p: &Point, w: bool) -> Step {
    let (e_p, v, _, _) = p.vectors();
    let c = k.c1 / k.m;
    let drop_v = if w { 0.0 } else { 1.0 };
    Step::le(
        "(6.24)",
        (e_p * c + v).norm(),
        c * p.z1[0] + drop_v * p.z1[1],
    )
}

/// (6.25): ‖S(ω)J − k_ω I‖ ≤ λ_max(J) ω^max + k_ω.
fn s625(k: &K, p: &Point, w: bool) -> Step {
    let drop_kw = if w { 0.0 } else { 1.0 };
    Step::le("(6.25)", p.spin_gain, k.jmax * k.wmax + drop_kw * k.kw)
}

/// (6.26): ‖P*⊥ R F1 F2†‖ ≤ γ.
fn s626(k: &K, p: &Point, w: bool) -> Step {
    Step::le("(6.26)", p.spurious_gain, k.gamma * half_if(w))
}

/// ‖f_r‖ ≤ k_p‖e_p‖ + k_v‖v‖ + mg (Sec. 6.3.1, first bullet).
fn force_triangle(k: &K, p: &Point) -> f64 {
    k.kp * p.z1[0] + k.kv * p.z1[1] + k.mg
}

/// (6.27): the steps, ‖X‖ = ‖f_r‖ sin β (equality, since f_r = ‖f_r‖ R_d d*), sin β ≤ ‖e_R‖,
/// the force triangle inequality, the first inequality of (6.27), and (6.53).
fn steps_627(k: &K, p: &Point, v: Value) -> Value {
    let tri = force_triangle(k, p);
    v.step(Step::eq(
        "Sec 6.3.1 |X| = |f_r| sin(beta)",
        p.x_norm,
        p.f_norm * p.sin_beta,
    ))
    .step(Step::le(
        "Sec 6.3.1 sin(beta) <= |e_R| (C.6)",
        p.sin_beta,
        p.z2[0],
    ))
    .step(Step::le(
        "Sec 6.3.1 |f_r| <= kp|e_p| + kv|v| + mg",
        p.f_norm,
        tri,
    ))
    .step(Step::le("(6.27) first inequality", p.x_norm, tri * p.z2[0]))
    .step(Step::le("(6.53)", p.z2[0], k.e))
}

fn c627(k: &K, p: &Point, w: bool) -> Value {
    let tri = force_triangle(k, p);
    let e = k.e * half_if(w);
    steps_627(k, p, Value::le(p.x_norm, tri * e))
        .term("|X|", p.x_norm)
        .term("|f_r|", p.f_norm)
        .term("sin(beta)", p.sin_beta)
        .term("|e_R|", p.z2[0])
        .term("e_R^max", k.e)
}

fn c_misalignment_equals_er(_k: &K, p: &Point, w: bool) -> Value {
    let rhs = if w { 2.0 * p.z2[0] } else { p.z2[0] };
    Value::new(p.sin_beta, rhs, Relation::Eq)
        .term("sin(beta)", p.sin_beta)
        .term("|e_R|", p.z2[0])
        .term("Psi", p.flow.terms.psi)
}

/// (6.21) expanded from the vectors: −(k_v − c1)‖v‖² − c1 k_p/m ‖e_p‖² − c1 k_v/m e_pᵀv
/// + (c1/m e_p + v)ᵀ(P*⊥ R F1 F2† τ_r + X).
fn expansion_621(k: &K, p: &Point) -> f64 {
    let (e_p, v, _, _) = p.vectors();
    let t = &p.flow.terms;
    let a = e_p * (k.c1 / k.m) + v;
    -(k.kv - k.c1) * v.norm_squared()
        - k.c1 * k.kp / k.m * e_p.norm_squared()
        - k.c1 * k.kv / k.m * e_p.dot(&v)
        + a.dot(&(t.spurious_force + t.misalignment))
}

/// The display before (6.28): V̇1 bounded with ‖e_R‖, ‖e_p‖ still free (B1).
fn bound_before_628(k: &K, p: &Point) -> f64 {
    let (ep, v) = (p.z1[0], p.z1[1]);
    let (er, w) = (p.z2[0], p.z2[1]);
    let a = k.c1 / k.m * ep + v;
    -(k.kv - k.c1) * v * v - k.c1 * k.kp / k.m * ep * ep
        + k.c1 * k.kv / k.m * ep * v
        + a * k.gamma * ((k.jmax * k.wmax + k.kw) * w + k.kr * er)
        + a * force_triangle(k, p) * er
}

fn steps_628(k: &K, p: &Point, v: Value) -> Value {
    let (e_p, vv, _, _) = p.vectors();
    let t = &p.flow.terms;
    let a = e_p * (k.c1 / k.m) + vv;
    let a_norm = k.c1 / k.m * p.z1[0] + p.z1[1];
    let rhs_628 = k.s.analysis.v1_dot_bound(p.z1, p.z2, k.c1);
    v.step(Step::eq(
        "(6.21) = exact V1dot",
        expansion_621(k, p),
        p.flow.v1_dot,
    ))
    .step(s623(k, p, false))
    .step(s624(k, p, false))
    .step(s625(k, p, false))
    .step(s626(k, p, false))
    .step(Step::le(
        "Sec 6.3.1 spurious term <= (6.24)(6.26)(6.25)",
        a.dot(&t.spurious_force),
        a_norm * k.gamma * ((k.jmax * k.wmax + k.kw) * p.z2[1] + k.kr * p.z2[0]),
    ))
    .step(Step::le(
        "Sec 6.3.1 X term <= (6.24)(6.27)",
        a.dot(&t.misalignment),
        a_norm * force_triangle(k, p) * p.z2[0],
    ))
    .step(Step::le(
        "Sec 6.3.1 V1dot <= bound before (6.28)",
        p.flow.v1_dot,
        bound_before_628(k, p),
    ))
    .step(Step::le(
        "Sec 6.3.1 bound before (6.28) <= (6.28) (e_R^max, e_p^max)",
        bound_before_628(k, p),
        rhs_628,
    ))
}

fn c628(k: &K, p: &Point, w: bool) -> Value {
    let a = &k.s.analysis;
    let cross = form(&p.z1, &a.w12(k.c1), &p.z2);
    let rhs = -form(&p.z1, &a.w1(k.c1), &p.z1) + if w { 0.0 } else { cross };
    steps_628(k, p, Value::le(p.flow.v1_dot, rhs))
        .term("V1dot (exact)", p.flow.v1_dot)
        .term("z1'W12 z2", cross)
}

// ---- Sec. 6.3.2: the sub-bounds of V̇2 -----------------------------------------------------

/// (6.31): c2 ωᵀ Cᵀ ω ≤ c2‖ω‖².
fn s631(k: &K, p: &Point, w: bool) -> Step {
    let om = p.flow.state.omega;
    let c = p.flow.c_matrix;
    Step::le(
        "(6.31)",
        k.c2 * om.dot(&(c.transpose() * om)),
        k.c2 * p.z2[1].powi(2) * half_if(w),
    )
}

/// (6.32): −c2 k_R e_Rᵀ J⁻¹ e_R ≤ −c2 k_R/λ_max(J) ‖e_R‖² (weakened: λ_min(J), Prop 6.1's entry).
fn s632(k: &K, p: &Point, w: bool) -> Step {
    let e_r = p.flow.terms.e_r;
    let jinv = p
        .flow
        .terms
        .e_r
        .dot(&(k.s.controller.plant.inertia_inv * e_r));
    let j = if w { k.jmin } else { k.jmax };
    Step::le(
        "(6.32)",
        -k.c2 * k.kr * jinv,
        -k.c2 * k.kr / j * p.z2[0].powi(2),
    )
}

/// (6.33): −c2 k_ω e_Rᵀ J⁻¹ ω ≤ c2 k_ω/λ_min(J) ‖e_R‖‖ω‖ (weakened: λ_max(J)).
fn s633(k: &K, p: &Point, w: bool) -> Step {
    let (_, _, e_r, om) = p.vectors();
    let j = if w { k.jmax } else { k.jmin };
    Step::le(
        "(6.33)",
        -k.c2 * k.kw * e_r.dot(&(k.s.controller.plant.inertia_inv * om)),
        k.c2 * k.kw / j * p.z2[0] * p.z2[1],
    )
}

/// (6.34): −c2 ωᵀ C Rᵀ R_d ω_d ≤ c2 ‖ω‖‖ω_d‖.
fn s634(k: &K, p: &Point, w: bool) -> Step {
    let f = &p.flow;
    let om = f.state.omega;
    let lhs = -k.c2 * om.dot(&(f.c_matrix * f.state.r.transpose() * f.terms.r_d * f.omega_d));
    Step::le("(6.34)", lhs, k.c2 * p.z2[1] * p.omega_d_norm * half_if(w))
}

/// (6.35): −k_R e_Rᵀ Rᵀ R_d ω_d ≤ k_R ‖e_R‖‖ω_d‖.
fn s635(k: &K, p: &Point, w: bool) -> Step {
    let f = &p.flow;
    let lhs = -k.kr
        * f.terms
            .e_r
            .dot(&(f.state.r.transpose() * f.terms.r_d * f.omega_d));
    Step::le("(6.35)", lhs, k.kr * p.z2[0] * p.omega_d_norm * half_if(w))
}

/// (6.22) expanded from the vectors.
fn expansion_622(k: &K, p: &Point) -> f64 {
    let f = &p.flow;
    let (_, _, e_r, om) = p.vectors();
    let jinv = k.s.controller.plant.inertia_inv;
    let rt_rd_wd = f.state.r.transpose() * f.terms.r_d * f.omega_d;
    -k.kw * om.norm_squared() + k.c2 * om.dot(&(f.c_matrix * om))
        - k.c2 * k.kr * e_r.dot(&(jinv * e_r))
        - k.c2 * k.kw * e_r.dot(&(jinv * om))
        - k.c2 * om.dot(&(f.c_matrix * rt_rd_wd))
        - k.kr * e_r.dot(&rt_rd_wd)
}

/// The display after (6.35), with ‖ω_d‖ still exact.
fn bound_after_635(k: &K, p: &Point, omega_d_norm: f64) -> f64 {
    let (er, w) = (p.z2[0], p.z2[1]);
    -(k.kw - k.c2) * w * w - k.c2 * k.kr / k.jmax * er * er
        + k.c2 * k.kw / k.jmin * er * w
        + k.c2 * w * omega_d_norm
        + k.kr * er * omega_d_norm
}

// ---- App. D and (6.36): the bound on ω_d ---------------------------------------------------

/// (D.8): ‖I + (r̂1ᵀw3)/‖w3 × r̂1‖² w3 r̂1ᵀ‖ ≤ 1 + δ/(1 − δ²).
fn s_d8(k: &K, p: &Point, w: bool) -> Step {
    Step::le("(D.8)", p.heading_gain, if w { 1.0 } else { k.hf })
}

/// (D.9): ‖ω_d‖ ≤ (1 + δ/(1 − δ²)) ‖d/dt f̂_r‖. The OCR'd (D.9) shows ḟ_r; the text above it
/// ("‖w3 × ẇ3‖ ≤ ‖ẇ3‖ = ‖ḟ̂_r‖") and (D.10) show the unit vector's rate is meant.
fn s_d9(k: &K, p: &Point, w: bool) -> Step {
    Step::le(
        "(D.9)",
        p.omega_d_norm,
        k.hf * p.f_hat_dot_norm * half_if(w),
    )
}

/// (D.11): the bracket, k_v k_p/m ‖e_p‖ + |k_v²/m − k_p| ‖v‖ + k_v/m ‖X‖ + k_v γ/m ‖τ_r‖.
fn bracket_d11(k: &K, p: &Point, drop_v: bool) -> f64 {
    let vel = if drop_v {
        0.0
    } else {
        (k.kv * k.kv / k.m - k.kp).abs() * p.z1[1]
    };
    k.kv * k.kp / k.m * p.z1[0] + vel + k.kv / k.m * p.x_norm + k.kv / k.m * k.gamma * p.tau_norm
}

fn steps_d11(k: &K, p: &Point, v: Value) -> Value {
    v.step(s_d8(k, p, false))
        .step(Step::le(
            "App D |w3 x w3dot| <= |w3dot|",
            p.w3_cross_norm,
            p.f_hat_dot_norm,
        ))
        .step(s_d9(k, p, false))
        .step(Step::le(
            "(D.10) |d/dt f_r_hat| <= |f_r dot|/|f_r|",
            p.f_hat_dot_norm,
            p.f_dot_norm / p.f_norm,
        ))
        .step(Step::le("App D premise mg <= |f_r|", k.mg, p.f_norm))
        .step(Step::le(
            "App D |f_r dot| <= (D.11) bracket",
            p.f_dot_norm,
            bracket_d11(k, p, false),
        ))
}

fn c_d11(k: &K, p: &Point, w: bool) -> Value {
    let rhs = k.hf / k.mg * bracket_d11(k, p, w);
    steps_d11(k, p, Value::le(p.omega_d_norm, rhs))
        .term("|omega_d| (exact)", p.omega_d_norm)
        .term("|f_r|", p.f_norm)
        .term("|d/dt f_r_hat|", p.f_hat_dot_norm)
        .term("|f_r dot|", p.f_dot_norm)
        .term("|r1' f_r_hat|", p.heading_cos.abs())
}

/// (6.36): the RHS from `bounds` ([`bounds::Analysis::omega_d_bound`]); `drop_v` zeroes ‖v‖, which
/// removes exactly the velocity term (the negative control).
fn rhs_636(k: &K, p: &Point, drop_v: bool) -> f64 {
    let z1 = if drop_v {
        nalgebra::Vector2::new(p.z1[0], 0.0)
    } else {
        p.z1
    };
    k.omega_d_636.at(&z1, &p.z2)
}

fn steps_636(k: &K, p: &Point, v: Value) -> Value {
    let v = steps_d11(k, p, v).step(Step::le(
        "(D.11)",
        p.omega_d_norm,
        k.hf / k.mg * bracket_d11(k, p, false),
    ));
    let v = steps_627(k, p, v);
    v.step(Step::le(
        "Sec 6.3.2 |tau_r| <= kR|e_R| + (lmax(J) w_max + kw)|w| (6.25)",
        p.tau_norm,
        k.kr * p.z2[0] + (k.jmax * k.wmax + k.kw) * p.z2[1],
    ))
}

fn c636(k: &K, p: &Point, w: bool) -> Value {
    steps_636(k, p, Value::le(p.omega_d_norm, rhs_636(k, p, w)))
        .term("|omega_d| (exact)", p.omega_d_norm)
        .term("|f_r|", p.f_norm)
        .term("|r1' f_r_hat|", p.heading_cos.abs())
}

// ---- (6.37), (6.40), (6.43), Sec. 6.5 -----------------------------------------------------

fn steps_v2(k: &K, p: &Point, v: Value) -> Value {
    let v = v
        .step(Step::eq(
            "(6.22) = exact V2dot",
            expansion_622(k, p),
            p.flow.v2_dot,
        ))
        .step(s631(k, p, false))
        .step(s632(k, p, false))
        .step(s633(k, p, false))
        .step(s634(k, p, false))
        .step(s635(k, p, false))
        .step(Step::le(
            "Sec 6.3.2 V2dot <= bound after (6.35)",
            p.flow.v2_dot,
            bound_after_635(k, p, p.omega_d_norm),
        ));
    let v = v.step(Step::le("(6.36)", p.omega_d_norm, rhs_636(k, p, false)));
    // Substituting (6.36) into the display after (6.35) gives (6.37) (an identity).
    v.step(Step::eq(
        "Sec 6.3.2 bound after (6.35) with (6.36) = (6.37)",
        bound_after_635(k, p, rhs_636(k, p, false)),
        k.s.analysis
            .v2_dot_bound(p.z1, p.z2, k.c2, W2Variant::Rederived),
    ))
}

fn v2_rhs(k: &K, p: &Point, variant: W2Variant, w: bool) -> f64 {
    let a = &k.s.analysis;
    let cross = if w {
        0.0
    } else {
        form(&p.z1, &a.w21(k.c2), &p.z2)
    };
    -form(&p.z2, &a.w2(k.c2, variant), &p.z2) + cross
}

fn c637(k: &K, p: &Point, w: bool) -> Value {
    steps_v2(
        k,
        p,
        Value::le(p.flow.v2_dot, v2_rhs(k, p, W2Variant::Rederived, w)),
    )
    .term("V2dot (exact)", p.flow.v2_dot)
    .term("|omega_d| (exact)", p.omega_d_norm)
    .term("|f_r|", p.f_norm)
}

fn c640(k: &K, p: &Point, w: bool) -> Value {
    let rhs = v2_rhs(k, p, W2Variant::Printed, w);
    steps_v2(k, p, Value::le(p.flow.v2_dot, rhs))
        .step(Step::le(
            "(6.37) <= (6.40) with printed (6.41)",
            v2_rhs(k, p, W2Variant::Rederived, false),
            v2_rhs(k, p, W2Variant::Printed, false),
        ))
        .term("V2dot (exact)", p.flow.v2_dot)
        .term("|omega_d| (exact)", p.omega_d_norm)
        .term("|f_r|", p.f_norm)
}

fn v_dot_rhs(k: &K, p: &Point, w: bool) -> f64 {
    let a = &k.s.analysis;
    let cross = if w {
        0.0
    } else {
        form(&p.z1, &a.w_tilde(k.c1, k.c2), &p.z2)
    };
    -form(&p.z1, &a.w1(k.c1), &p.z1) + cross - form(&p.z2, &a.w2(k.c2, W2Variant::Printed), &p.z2)
}

fn c643(k: &K, p: &Point, w: bool) -> Value {
    let a = &k.s.analysis;
    Value::le(p.v_dot, v_dot_rhs(k, p, w))
        .step(Step::le(
            "(6.28)",
            p.flow.v1_dot,
            a.v1_dot_bound(p.z1, p.z2, k.c1),
        ))
        .step(Step::le(
            "(6.40)",
            p.flow.v2_dot,
            v2_rhs(k, p, W2Variant::Printed, false),
        ))
        .term("Vdot (exact)", p.v_dot)
        .term("V1dot", p.flow.v1_dot)
        .term("V2dot", p.flow.v2_dot)
}

fn c_sec65_vdot(k: &K, p: &Point, w: bool) -> Value {
    let a = &k.s.analysis;
    let (n1, n2) = (p.z1.norm(), p.z2.norm());
    let l1 = lambda_min2(&a.w1(k.c1));
    let l2 = lambda_min2(&a.w2(k.c2, W2Variant::Printed));
    let wt = a.w_tilde(k.c1, k.c2);
    let wn = operator_norm2(&wt);
    let rhs = -l1 * n1 * n1 + if w { 0.0 } else { wn * n1 * n2 } - l2 * n2 * n2;
    Value::le(p.v_dot, rhs)
        .step(Step::le("(6.43)", p.v_dot, v_dot_rhs(k, p, false)))
        .step(Step::le(
            "Sec 6.5 -z1'W1z1 <= -lmin(W1)|z1|^2",
            -form(&p.z1, &a.w1(k.c1), &p.z1),
            -l1 * n1 * n1,
        ))
        .step(Step::le(
            "Sec 6.5 z1'W~z2 <= |W~||z1||z2|",
            form(&p.z1, &wt, &p.z2),
            wn * n1 * n2,
        ))
        .step(Step::le(
            "Sec 6.5 -z2'W2z2 <= -lmin(W2)|z2|^2",
            -form(&p.z2, &a.w2(k.c2, W2Variant::Printed), &p.z2),
            -l2 * n2 * n2,
        ))
        .term("Vdot (exact)", p.v_dot)
        .term("lmin(W1)", l1)
        .term("lmin(W2)", l2)
        .term("|W~|", wn)
}

// ---- Sec. 6.4: bounds on V ------------------------------------------------------------------

fn v1_sides(k: &K, p: &Point, w: bool) -> (Step, Step) {
    let a = &k.s.analysis;
    let h = if w { 1.0 } else { 0.5 };
    (
        Step::le(
            "(6.44) lower",
            h * form(&p.z1, &a.m11(k.c1), &p.z1),
            p.flow.v1,
        ),
        Step::le(
            "(6.44) upper",
            p.flow.v1,
            0.5 * form(&p.z1, &a.m12(k.c1), &p.z1),
        ),
    )
}

fn c644(k: &K, p: &Point, w: bool) -> Value {
    let (lo, hi) = v1_sides(k, p, w);
    Value::two_sided(lo, hi).term("V1", p.flow.v1)
}

fn c647(k: &K, p: &Point, w: bool) -> Value {
    let om = p.flow.state.omega;
    let q = 0.5 * om.dot(&(k.s.controller.plant.inertia * om));
    let n2 = p.z2[1] * p.z2[1];
    let lo = if w { k.jmax } else { k.jmin };
    Value::two_sided(
        Step::le("(6.47) lower", 0.5 * lo * n2, q),
        Step::le("(6.47) upper", q, 0.5 * k.jmax * n2),
    )
}

fn c648(k: &K, p: &Point, w: bool) -> Value {
    let (_, _, e_r, om) = p.vectors();
    let b = k.c2 * p.z2[0] * p.z2[1] * half_if(w);
    let mid = k.c2 * e_r.dot(&om);
    Value::two_sided(
        Step::le("(6.48) lower", -b, mid),
        Step::le("(6.48) upper", mid, b),
    )
}

fn c649(_k: &K, p: &Point, w: bool) -> Value {
    let h = if w { 1.0 } else { 0.5 };
    Value::le(h * p.z2[0].powi(2), p.flow.terms.psi).term("Psi", p.flow.terms.psi)
}

fn c651(k: &K, p: &Point, w: bool) -> Value {
    let d = if w { 2.0 } else { 2.0 - k.psi };
    Value::le(p.flow.terms.psi, p.z2[0].powi(2) / d)
        .step(Step::le("(6.50)", p.flow.terms.psi, k.psi))
        .term("Psi", p.flow.terms.psi)
}

fn c652(k: &K, p: &Point, w: bool) -> Value {
    let d = if w { 2.0 } else { 2.0 - k.psi };
    let psi = p.flow.terms.psi;
    Value::two_sided(
        Step::le("(6.49)", 0.5 * p.z2[0].powi(2), psi),
        Step::le("(6.51)", psi, p.z2[0].powi(2) / d),
    )
}

fn c653(k: &K, p: &Point, w: bool) -> Value {
    let psi = p.flow.terms.psi;
    Value::le(p.z2[0], k.e * half_if(w))
        .step(Step::eq(
            "(6.53) |e_R| = sqrt(Psi(2 - Psi))",
            p.z2[0],
            (psi * (2.0 - psi)).sqrt(),
        ))
        .step(Step::le("(6.50)", psi, k.psi))
}

fn v2_sides(k: &K, p: &Point, w: bool) -> (Step, Step) {
    let a = &k.s.analysis;
    let mut m22 = a.m22(k.c2);
    if w {
        // Weakened: 2k_R/(2 − ψ) → k_R, i.e. Ψ ≤ ½‖e_R‖² (the wrong direction of (6.49)).
        m22[(0, 0)] = k.kr;
    }
    (
        Step::le(
            "(6.54) lower",
            0.5 * form(&p.z2, &a.m21(k.c2), &p.z2),
            p.flow.v2,
        ),
        Step::le("(6.54) upper", p.flow.v2, 0.5 * form(&p.z2, &m22, &p.z2)),
    )
}

fn c654(k: &K, p: &Point, w: bool) -> Value {
    let (lo, hi) = v2_sides(k, p, w);
    Value::two_sided(lo, hi).term("V2", p.flow.v2)
}

fn c657(k: &K, p: &Point, w: bool) -> Value {
    let (l1, u1) = v1_sides(k, p, w);
    let (l2, u2) = v2_sides(k, p, false);
    let mut v = Value::two_sided(
        Step::le("(6.57) lower", l1.lhs + l2.lhs, p.v),
        Step::le("(6.57) upper", p.v, u1.rhs + u2.rhs),
    );
    v = v.step(l1).step(u1).step(l2).step(u2);
    v.term("V", p.v)
}

fn c_sec65_lower(k: &K, p: &Point, w: bool) -> Value {
    let a = &k.s.analysis;
    let l11 = lambda_min2(&a.m11(k.c1));
    let l21 = lambda_min2(&a.m21(k.c2));
    let lhs = (l11 * p.z1.norm_squared() + l21 * p.z2.norm_squared()) * if w { 2.0 } else { 1.0 };
    let (lo, _) = a.lyapunov_bounds(p.z1, p.z2, k.c1, k.c2);
    Value::le(lhs, p.v)
        .step(Step::le("(6.57) lower", lo, p.v))
        .step(Step::le(
            "Sec 6.5 lmin form <= (6.57) lower (needs the 1/2 of (6.57))",
            lhs,
            lo,
        ))
        .step(Step::le(
            "Sec 6.5 lmin form <= 2 x (6.57) lower",
            lhs,
            2.0 * lo,
        ))
        .term("V", p.v)
        .term("lmin(M11)", l11)
        .term("lmin(M21)", l21)
}

fn c_sec65_upper(k: &K, p: &Point, w: bool) -> Value {
    let a = &k.s.analysis;
    let l12 = lambda_max2(&a.m12(k.c1));
    let l22 = lambda_max2(&a.m22(k.c2));
    let rhs = l12 * p.z1.norm_squared() + if w { 0.0 } else { l22 * p.z2.norm_squared() };
    let (_, hi) = a.lyapunov_bounds(p.z1, p.z2, k.c1, k.c2);
    Value::le(p.v, rhs)
        .step(Step::le("(6.57) upper", p.v, hi))
        .term("V", p.v)
        .term("lmax(M12)", l12)
        .term("lmax(M22)", l22)
}

// ---- App. C and the regions -----------------------------------------------------------------

fn c_c4(_k: &K, p: &Point, w: bool) -> Value {
    Value::le(p.c_norm, half_if(w)).term("Psi", p.flow.terms.psi)
}

/// Sec. 6.1: 𝒟_a ⊂ 𝒟. (6.14) defines 𝒟_a = {x ∈ 𝒟 : ‖e_p(0)‖ < e_p^max, ‖e_R(0)‖ < e_R^max, …},
/// so a state with Ψ ≥ 1 (outside L1, hence outside 𝒟) is not in 𝒟_a and the claim is vacuous
/// there; inside L1 the e_R condition gives (6.50) Ψ < ψ (‖e_R‖² = Ψ(2 − Ψ) is increasing on
/// [0, 1]). The weakened copy drops "x ∈ 𝒟" (R anywhere on SO(3)), the reading that fails.
fn c_da_subset_d(k: &K, p: &Point, w: bool) -> Value {
    let psi = p.flow.terms.psi;
    let in_d = psi < 1.0;
    let lhs = if in_d || w { psi } else { 0.0 };
    Value::le(lhs, k.psi)
        .term("Psi", psi)
        .term("|e_R|", p.z2[0])
        .term("e_R^max", k.e)
}

fn c_footnote1(k: &K, p: &Point, w: bool) -> Value {
    let _ = k;
    Value::le(p.x_norm, p.f_norm * p.z2[0] * half_if(w))
        .term("|X|", p.x_norm)
        .term("|e_R|", p.z2[0])
        .term("Psi", p.flow.terms.psi)
}

macro_rules! single {
    ($f:ident) => {
        |k: &K, p: &Point, w: bool| {
            let s = $f(k, p, w);
            Value::new(s.lhs, s.rhs, s.relation)
        }
    };
}

const NONE: &[Assumption] = &[];
const HEADING: &[Assumption] = &[Assumption::Heading];
const APP_D: &[Assumption] = &[Assumption::Heading, Assumption::ForceMin];

/// Every claim, in thesis order.
pub static CLAIMS: &[Claim] = &[
    Claim {
        id: "(6.23)",
        statement: "-c1 kv/m e_p'v <= c1 kv/m |e_p||v|",
        domain: Domain::Region,
        premises: NONE,
        weakening: "rhs halved",
        eval: single!(s623),
    },
    Claim {
        id: "(6.24)",
        statement: "|c1/m e_p + v| <= c1/m |e_p| + |v|",
        domain: Domain::Region,
        premises: NONE,
        weakening: "|v| term dropped",
        eval: single!(s624),
    },
    Claim {
        id: "(6.25)",
        statement: "|S(w)J - kw I| <= lmax(J) w_max + kw",
        domain: Domain::Region,
        premises: NONE,
        weakening: "kw term dropped",
        eval: single!(s625),
    },
    Claim {
        id: "(6.26)",
        statement: "|P_perp R F1 F2^+| <= gamma = smax(F1)/smin(F2)",
        domain: Domain::Region,
        premises: NONE,
        weakening: "gamma halved",
        eval: single!(s626),
    },
    Claim {
        id: "(6.27)",
        statement: "|X| <= (kp|e_p| + kv|v| + mg)|e_R| <= (kp|e_p| + kv|v| + mg) e_R^max",
        domain: Domain::Region,
        premises: NONE,
        weakening: "e_R^max halved",
        eval: c627,
    },
    Claim {
        id: "Sec 6.3.1 misalignment-norm-equals-eR",
        statement: "|(d*'Rd'R d*) R d* - Rd d*| = sin(beta) = |e_R| (equality)",
        domain: Domain::Region,
        premises: NONE,
        weakening: "|e_R| doubled",
        eval: c_misalignment_equals_er,
    },
    Claim {
        id: "(6.28)",
        statement: "V1dot <= -z1'W1 z1 + z1'W12 z2",
        domain: Domain::Region,
        premises: NONE,
        weakening: "z1'W12 z2 dropped",
        eval: c628,
    },
    Claim {
        id: "(6.31)",
        statement: "c2 w'C'w <= c2 |w|^2",
        domain: Domain::Region,
        premises: NONE,
        weakening: "rhs halved",
        eval: single!(s631),
    },
    Claim {
        id: "(6.32)",
        statement: "-c2 kR e_R'J^-1 e_R <= -c2 kR/lmax(J) |e_R|^2",
        domain: Domain::Region,
        premises: NONE,
        weakening: "lmax(J) replaced by lmin(J) (Prop 6.1's W2 entry)",
        eval: single!(s632),
    },
    Claim {
        id: "(6.33)",
        statement: "-c2 kw e_R'J^-1 w <= c2 kw/lmin(J) |e_R||w|",
        domain: Domain::Region,
        premises: NONE,
        weakening: "lmin(J) replaced by lmax(J)",
        eval: single!(s633),
    },
    Claim {
        id: "(6.34)",
        statement: "-c2 w'C R'Rd w_d <= c2 |w||w_d|",
        domain: Domain::Region,
        premises: NONE,
        weakening: "rhs halved",
        eval: single!(s634),
    },
    Claim {
        id: "(6.35)",
        statement: "-kR e_R'R'Rd w_d <= kR |e_R||w_d|",
        domain: Domain::Region,
        premises: NONE,
        weakening: "rhs halved",
        eval: single!(s635),
    },
    Claim {
        id: "(6.36)",
        statement: "|w_d| <= (1 + delta/(1-delta^2))[kp kv/(m^2 g)(1+e_R^max)|e_p| + ... ]",
        domain: Domain::Region,
        premises: APP_D,
        weakening: "|v| term dropped",
        eval: c636,
    },
    Claim {
        id: "(6.37)",
        statement: "V2dot <= (6.37) = -z2'W2 z2 + z1'W21 z2 with W2 re-derived from (6.36)",
        domain: Domain::Region,
        premises: APP_D,
        weakening: "z1'W21 z2 dropped",
        eval: c637,
    },
    Claim {
        id: "(6.40)",
        statement: "V2dot <= -z2'W2 z2 + z1'W21 z2 with W2 as printed in (6.41)",
        domain: Domain::Region,
        premises: APP_D,
        weakening: "z1'W21 z2 dropped",
        eval: c640,
    },
    Claim {
        id: "(6.43)",
        statement: "Vdot <= -z1'W1 z1 + z1'W~ z2 - z2'W2 z2",
        domain: Domain::Region,
        premises: APP_D,
        weakening: "z1'W~ z2 dropped",
        eval: c643,
    },
    Claim {
        id: "(6.44)",
        statement: "1/2 z1'M11 z1 <= V1 <= 1/2 z1'M12 z1",
        domain: Domain::Region,
        premises: NONE,
        weakening: "1/2 dropped on the lower side",
        eval: c644,
    },
    Claim {
        id: "(6.47)",
        statement: "1/2 lmin(J)|w|^2 <= 1/2 w'Jw <= 1/2 lmax(J)|w|^2",
        domain: Domain::Region,
        premises: NONE,
        weakening: "lmin(J) replaced by lmax(J) on the lower side",
        eval: c647,
    },
    Claim {
        id: "(6.48)",
        statement: "-c2|e_R||w| <= c2 e_R'w <= c2|e_R||w|",
        domain: Domain::Region,
        premises: NONE,
        weakening: "bounds halved",
        eval: c648,
    },
    Claim {
        id: "(6.49)",
        statement: "1/2 |e_R|^2 <= Psi",
        domain: Domain::Region,
        premises: NONE,
        weakening: "1/2 dropped",
        eval: c649,
    },
    Claim {
        id: "(6.51)",
        statement: "Psi <= |e_R|^2/(2 - psi)",
        domain: Domain::Region,
        premises: NONE,
        weakening: "2 - psi replaced by 2",
        eval: c651,
    },
    Claim {
        id: "(6.52)",
        statement: "1/2 |e_R|^2 <= Psi <= |e_R|^2/(2 - psi)",
        domain: Domain::Region,
        premises: NONE,
        weakening: "2 - psi replaced by 2",
        eval: c652,
    },
    Claim {
        id: "(6.53)",
        statement: "|e_R| = sqrt(Psi(2 - Psi)) <= sqrt(psi(2 - psi)) = e_R^max",
        domain: Domain::Region,
        premises: NONE,
        weakening: "e_R^max halved",
        eval: c653,
    },
    Claim {
        id: "(6.54)",
        statement: "1/2 z2'M21 z2 <= V2 <= 1/2 z2'M22 z2",
        domain: Domain::Region,
        premises: NONE,
        weakening: "M22[0,0] = 2kR/(2-psi) replaced by kR",
        eval: c654,
    },
    Claim {
        id: "(6.57)",
        statement: "1/2 z1'M11 z1 + 1/2 z2'M21 z2 <= V <= 1/2 z1'M12 z1 + 1/2 z2'M22 z2",
        domain: Domain::Region,
        premises: NONE,
        weakening: "1/2 dropped on the z1 lower term",
        eval: c657,
    },
    Claim {
        id: "Sec 6.5 v-lower-bound",
        statement: "lmin(M11)|z1|^2 + lmin(M21)|z2|^2 <= V (as printed, without the 1/2 of (6.57))",
        domain: Domain::Region,
        premises: NONE,
        weakening: "lhs doubled",
        eval: c_sec65_lower,
    },
    Claim {
        id: "Sec 6.5 v-upper-bound",
        statement: "V <= lmax(M12)|z1|^2 + lmax(M22)|z2|^2",
        domain: Domain::Region,
        premises: NONE,
        weakening: "lmax(M22)|z2|^2 dropped",
        eval: c_sec65_upper,
    },
    Claim {
        id: "Sec 6.5 vdot-bound",
        statement: "Vdot <= -lmin(W1)|z1|^2 + |W~||z1||z2| - lmin(W2)|z2|^2 = -[|z1| |z2|] Q [|z1| |z2|]'",
        domain: Domain::Region,
        premises: APP_D,
        weakening: "|W~||z1||z2| dropped",
        eval: c_sec65_vdot,
    },
    Claim {
        id: "(C.4)",
        statement: "|C(Rd'R)|_2 <= 1",
        domain: Domain::Region,
        premises: NONE,
        weakening: "bound halved",
        eval: c_c4,
    },
    Claim {
        id: "(D.8)",
        statement: "|I + (r1'w3)/|w3 x r1|^2 w3 r1'| <= 1 + delta/(1 - delta^2)",
        domain: Domain::Region,
        premises: HEADING,
        weakening: "delta term dropped (bound 1)",
        eval: single!(s_d8),
    },
    Claim {
        id: "(D.9)",
        statement: "|w_d| <= (1 + delta/(1 - delta^2)) |d/dt f_r_hat|",
        domain: Domain::Region,
        premises: HEADING,
        weakening: "rhs halved",
        eval: single!(s_d9),
    },
    Claim {
        id: "(D.11)",
        statement: "|w_d| <= (1 + delta/(1-delta^2))/(mg) (kv kp/m|e_p| + |kv^2/m - kp||v| + kv/m|X| + kv gamma/m |tau_r|)",
        domain: Domain::Region,
        premises: APP_D,
        weakening: "|v| term dropped",
        eval: c_d11,
    },
    Claim {
        id: "Sec 6.1 D-a-subset-D",
        statement: "D_a = {x in D : |e_p| < ep_max, |e_R| < e_R^max, |w| < w_max} (6.14) lies in D under (6.50): inside L1 the e_R condition gives Psi <= psi",
        domain: Domain::RegionAConditions,
        premises: NONE,
        weakening: "drops 'x in D' (R anywhere on SO(3) with |e_R| < e_R^max)",
        eval: c_da_subset_d,
    },
    Claim {
        id: "Sec 6.1 footnote-equilibrium",
        statement: "X vanishes when e_R = 0: |X| <= |f_r||e_R| on all of SO(3)",
        domain: Domain::WholeAttitude,
        premises: NONE,
        weakening: "rhs halved",
        eval: c_footnote1,
    },
];

/// The claim with label `id`.
pub fn claim(id: &str) -> Option<&'static Claim> {
    CLAIMS.iter().find(|c| c.id == id)
}

/// All labels, comma separated (for error messages).
pub fn known_ids() -> String {
    CLAIMS.iter().map(|c| c.id).collect::<Vec<_>>().join(", ")
}
