//! The claims of Ch. 6 and App. C–D as falsifiable properties of one state.
//!
//! Each claim is a registry entry named by its exact thesis label. Evaluated at a [`Point`] it
//! returns both sides (with V̇1, V̇2, ω_d exact from dual numbers), the intermediate bounds it is
//! built from (so that a violation of (6.40) is traced to the first sub-bound that fails), and the
//! terms that enter. Every claim has a deliberately weakened copy (`weakened = true`: a dropped term
//! or a halved coefficient, named in [`Claim::weakening`]) that the engine must falsify.
//!
//! Two levels of detail, one formula each: a claim's [`Headline`] (lhs, relation, rhs — all a
//! verdict, a ratio or a search needs) and its full [`Value`], which is the same headline plus the
//! proof chain's steps and terms. The steps are computed once per point in a [`Chain`] and shared
//! by the claims that cite them (the V̇2 chain by (6.37) and (6.40), the V̇1 chain by (6.28), App. D
//! by (6.36) and (D.11)); the per-campaign matrices W1, W12, W2, W21, W̃, M11–M22 and their
//! eigenvalues are computed once in [`Constants`]. The engine evaluates headlines on every sample
//! and the full value only at the points it reports, so a report is the same whichever is used.
//!
//! One module per section of the thesis: [`v1_rate`] (Sec. 6.3.1), [`v2_rate`] (Sec. 6.3.2),
//! [`omega_d`] (App. D and (6.36)), [`v_rate`] ((6.43), Sec. 6.5), [`v_bounds`] (Sec. 6.4, Sec. 6.5),
//! [`regions`] (App. C, Sec. 6.1); the registry in thesis order is [`table`].

mod chain;
mod constants;
pub mod omega_d;
pub mod regions;
mod table;
pub mod v1_rate;
pub mod v2_rate;
pub mod v_bounds;
pub mod v_rate;

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::point::{Assumption, Point};
use crate::sampler::Domain;
use crate::setup::Setup;

pub use constants::Constants;
pub use table::CLAIMS;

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
    pub(crate) fn le(name: &'static str, lhs: f64, rhs: f64) -> Self {
        Step {
            name,
            lhs,
            rhs,
            relation: Relation::Le,
        }
    }
    pub(crate) fn eq(name: &'static str, lhs: f64, rhs: f64) -> Self {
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
    /// Empties the list (the storage stays: nothing is cleared or copied).
    pub fn clear(&mut self) {
        self.len = 0;
    }
    /// How many items.
    pub fn len(&self) -> usize {
        self.len
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// A claim's headline at one point: both sides and the relation, nothing else (what a verdict, a
/// violation ratio and the searches read).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Headline {
    pub lhs: f64,
    pub rhs: f64,
    pub relation: Relation,
}

impl Headline {
    pub(crate) fn le(lhs: f64, rhs: f64) -> Self {
        Headline {
            lhs,
            rhs,
            relation: Relation::Le,
        }
    }
    pub(crate) fn eq(lhs: f64, rhs: f64) -> Self {
        Headline {
            lhs,
            rhs,
            relation: Relation::Eq,
        }
    }
    /// A single step as the whole claim.
    pub(crate) fn of(s: Step) -> Self {
        Headline {
            lhs: s.lhs,
            rhs: s.rhs,
            relation: s.relation,
        }
    }
    /// A two-sided claim a ≤ b ≤ c: the worse side is the headline.
    pub(crate) fn two_sided(lower: &Step, upper: &Step) -> Self {
        let worse = if violation_ratio(lower.lhs, lower.rhs, Relation::Le)
            >= violation_ratio(upper.lhs, upper.rhs, Relation::Le)
        {
            lower
        } else {
            upper
        };
        Headline::le(worse.lhs, worse.rhs)
    }
    /// The violation ratio.
    pub fn ratio(&self) -> f64 {
        violation_ratio(self.lhs, self.rhs, self.relation)
    }
    /// Whether it is violated beyond rounding.
    pub fn violated(&self) -> bool {
        violated_with(self.lhs, self.rhs, self.relation, TOL_REL, TOL_ABS)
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
    /// The headline with no steps or terms yet.
    pub fn from_headline(h: Headline) -> Self {
        Value {
            lhs: h.lhs,
            rhs: h.rhs,
            relation: h.relation,
            steps: Small::default(),
            terms: Small::default(),
        }
    }
    /// The headline `h` with no steps or terms, in place: a buffer reused from claim to claim is
    /// not copied or cleared (a value is ≈ 1 kB on the stack).
    pub fn reset(&mut self, h: Headline) {
        self.lhs = h.lhs;
        self.rhs = h.rhs;
        self.relation = h.relation;
        self.steps.clear();
        self.terms.clear();
    }
    pub(crate) fn step(&mut self, s: Step) -> &mut Self {
        self.steps.push(s);
        self
    }
    pub(crate) fn steps_from(&mut self, s: &[Step]) -> &mut Self {
        s.iter().for_each(|s| self.steps.push(*s));
        self
    }
    pub(crate) fn term(&mut self, name: &'static str, v: f64) -> &mut Self {
        self.terms.push((name, v));
        self
    }
    /// The headline alone.
    pub fn headline(&self) -> Headline {
        Headline {
            lhs: self.lhs,
            rhs: self.rhs,
            relation: self.relation,
        }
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

/// Every shared step and bound of the proof chain at one point.
#[derive(Clone, Copy, Debug)]
pub struct Chain {
    /// (6.27): ‖X‖ = ‖f_r‖ sin β, sin β ≤ ‖e_R‖, the force triangle, (6.27), (6.53).
    pub x627: [Step; 5],
    /// (6.28): (6.21) = V̇1, (6.23)–(6.26), the two cross terms, the display before (6.28), (6.28).
    pub v1: [Step; 9],
    /// (6.37): (6.22) = V̇2, (6.31)–(6.35), the display after (6.35), (6.36), (6.37).
    pub v2: [Step; 9],
    /// (D.11): (D.8), ‖w3 × ẇ3‖ ≤ ‖ẇ3‖, (D.9), (D.10), ‖f_r‖ ≥ mg, the bracket.
    pub d11: [Step; 6],
    /// (D.11) itself, a step of (6.36).
    pub d11_bound: Step,
    /// Sec. 6.3.2: the τ_r bound by (6.25), the last step of (6.36).
    pub tau: Step,
    /// (6.44): its two sides.
    pub v1_sides: (Step, Step),
    /// (6.54): its two sides.
    pub v2_sides: (Step, Step),
    /// (6.57): both sides, from bounds' [`bounds::Analysis::lyapunov_bounds`].
    pub lyapunov: (f64, f64),
    /// (6.28) from bounds' [`bounds::Analysis::v1_dot_bound`].
    pub v1_dot_bound: f64,
    /// (6.40): the right-hand side with the printed W2 (6.41).
    pub v2_rhs_printed: f64,
    /// (6.37): the right-hand side with the re-derived W2.
    pub v2_rhs_rederived: f64,
    /// (6.43): the right-hand side.
    pub v_dot_rhs: f64,
}

/// A claim's headline at a point (thesis statement, or the weakened copy when the flag is set).
pub(crate) type HeadFn = fn(&Constants, &Point, bool) -> Headline;
/// Appends a claim's steps (read from the point's shared [`Chain`]) and terms to its headline.
pub(crate) type DetailFn = fn(&Constants, &Point, &Chain, bool, &mut Value);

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
    pub(crate) head: HeadFn,
    pub(crate) detail: DetailFn,
}

impl std::fmt::Debug for Claim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Claim").field("id", &self.id).finish()
    }
}

impl Claim {
    /// The claim at `p` (the thesis statement, or its weakened copy), with every step and term.
    /// Builds the campaign constants and the point's chain; callers that evaluate many claims or
    /// points use [`Claim::evaluate_with`] and [`Claim::headline`] with those built once.
    pub fn evaluate(&self, setup: &Setup, p: &Point, weakened: bool) -> Value {
        let k = Constants::new(setup);
        let chain = Chain::new(&k, p);
        self.evaluate_with(&k, p, &chain, weakened)
    }

    /// The full value from constants and a chain built once (shared between claims at `p`).
    pub fn evaluate_with(&self, k: &Constants, p: &Point, chain: &Chain, weakened: bool) -> Value {
        let mut v = Value::from_headline((self.head)(k, p, weakened));
        (self.detail)(k, p, chain, weakened, &mut v);
        v
    }

    /// [`Claim::evaluate_with`] into a caller's buffer (what a loop over claims and points uses:
    /// no value is built or copied per claim).
    pub fn evaluate_into(
        &self,
        k: &Constants,
        p: &Point,
        chain: &Chain,
        weakened: bool,
        out: &mut Value,
    ) {
        out.reset((self.head)(k, p, weakened));
        (self.detail)(k, p, chain, weakened, out);
    }

    /// Only the headline (the same lhs, rhs and relation as [`Claim::evaluate`], bit for bit).
    pub fn headline(&self, k: &Constants, p: &Point, weakened: bool) -> Headline {
        (self.head)(k, p, weakened)
    }
}

/// For claims that are a single step: no steps, no terms beyond the headline.
pub(crate) fn no_detail(_: &Constants, _: &Point, _: &Chain, _: bool, _: &mut Value) {}

pub(crate) fn half_if(w: bool) -> f64 {
    if w { 0.5 } else { 1.0 }
}

pub(crate) fn form(a: &Vector2<f64>, m: &Matrix2<f64>, b: &Vector2<f64>) -> f64 {
    (a.transpose() * m * b)[0]
}

/// The claim with label `id`.
pub fn claim(id: &str) -> Option<&'static Claim> {
    CLAIMS.iter().find(|c| c.id == id)
}

/// All labels, comma separated (for error messages).
pub fn known_ids() -> String {
    CLAIMS.iter().map(|c| c.id).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::{Mode, sample};
    use rand::SeedableRng;

    /// What (C.4), (6.28) and (6.54) report beside their headline — Ψ; the nine steps of the (6.28)
    /// chain with the exact V̇1 and z1ᵀW12 z2; the two sides of (6.54) with V2 — at the point's values.
    #[test]
    fn claims_report_their_terms_and_steps() {
        let setup = Setup::thesis().unwrap();
        let k = Constants::new(&setup);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(28);
        for _ in 0..20 {
            let x = sample(&setup, Domain::Region, Mode::Uniform, &mut rng);
            let p = Point::new(&setup, &x);
            let chain = Chain::new(&k, &p);
            let value = |id: &str| claim(id).unwrap().evaluate_with(&k, &p, &chain, false);
            let term = |v: &Value, name: &str| v.terms.iter().find(|t| t.0 == name).map(|t| t.1);
            assert_eq!(term(&value("(C.4)"), "Psi"), Some(p.flow.terms.psi));
            let v628 = value("(6.28)");
            assert_eq!(v628.steps.len(), 9);
            assert_eq!(term(&v628, "V1dot (exact)"), Some(p.flow.v1_dot));
            assert!(term(&v628, "z1'W12 z2").is_some());
            let v654 = value("(6.54)");
            assert_eq!(v654.steps.len(), 2);
            assert_eq!(term(&v654, "V2"), Some(p.flow.v2));
        }
    }

    /// A fixed-capacity list is empty until something is pushed.
    #[test]
    fn a_small_list_is_empty_until_pushed() {
        let mut s: Small<u8, 3> = Small::default();
        assert!(s.is_empty());
        assert_eq!(s.len(), 0);
        s.push(7);
        assert!(!s.is_empty() && s.len() == 1);
    }

    /// A side that is not finite scores the largest ratio, 1, whichever side it is and whatever the
    /// other (a NaN ratio would drop out of the search's ranking); finite sides give (lhs − rhs)/(|lhs|
    /// + |rhs| + floor).
    #[test]
    fn a_non_finite_side_scores_the_ratio_one() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for rel in [Relation::Le, Relation::Eq] {
                assert_eq!(violation_ratio(bad, 1.0, rel), 1.0, "{bad} {rel:?}");
                assert_eq!(violation_ratio(-2.0, bad, rel), 1.0, "{bad} {rel:?}");
                assert_eq!(violation_ratio(bad, bad, rel), 1.0, "{bad} {rel:?}");
            }
        }
        assert_eq!(
            violation_ratio(3.0, 1.0, Relation::Le),
            2.0 / (4.0 + RATIO_FLOOR)
        );
        assert_eq!(
            violation_ratio(1.0, 3.0, Relation::Eq),
            2.0 / (4.0 + RATIO_FLOOR)
        );
    }

    /// The negative controls that rescale one side are the named change: "rhs halved" halves the
    /// right side, "|e_R| doubled" doubles it (an equality in ‖e_R‖), "lhs doubled" doubles the left
    /// side; the other side is the thesis statement's, on seeded states of each claim's domain.
    #[test]
    fn rescaling_negative_controls_are_the_named_weakenings() {
        let setup = Setup::thesis().unwrap();
        let k = Constants::new(&setup);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut checked = 0;
        for c in CLAIMS {
            let (lhs_factor, rhs_factor) = match c.weakening {
                "rhs halved" => (1.0, 0.5),
                "|e_R| doubled" => (1.0, 2.0),
                "lhs doubled" => (2.0, 1.0),
                _ => continue,
            };
            checked += 1;
            for _ in 0..20 {
                let x = sample(&setup, c.domain, Mode::Uniform, &mut rng);
                let p = Point::new(&setup, &x);
                let (h, w) = (c.headline(&k, &p, false), c.headline(&k, &p, true));
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * (a.abs() + b.abs());
                assert!(close(w.lhs, lhs_factor * h.lhs), "{}: {w:?} vs {h:?}", c.id);
                assert!(close(w.rhs, rhs_factor * h.rhs), "{}: {w:?} vs {h:?}", c.id);
                assert_eq!(w.relation, h.relation);
            }
        }
        assert!(checked >= 8, "{checked} claims");
    }

    /// A value buffer reused from claim to claim ([`Claim::evaluate_into`]) holds the last claim's
    /// steps and terms only: the same as a fresh evaluation, however many claims it held before.
    #[test]
    fn a_reused_value_buffer_holds_only_the_last_claims_steps_and_terms() {
        let setup = Setup::thesis().unwrap();
        let k = Constants::new(&setup);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let x = sample(&setup, Domain::Region, Mode::Uniform, &mut rng);
        let p = Point::new(&setup, &x);
        let chain = Chain::new(&k, &p);
        let mut buf = Value::from_headline(Headline::le(0.0, 0.0));
        for _round in 0..3 {
            for c in CLAIMS {
                c.evaluate_into(&k, &p, &chain, false, &mut buf);
                let fresh = c.evaluate(&setup, &p, false);
                assert_eq!(buf.steps.len(), fresh.steps.len(), "{}", c.id);
                assert_eq!(buf.terms.len(), fresh.terms.len(), "{}", c.id);
                let names = |v: &Value| v.terms.iter().map(|t| t.0).collect::<Vec<_>>();
                assert_eq!(names(&buf), names(&fresh), "{}", c.id);
            }
        }
    }

    /// The headline is the full value's lhs, rhs and relation bit for bit (thesis and weakened,
    /// every claim, every sample mode), and the shared chain gives the same steps as a fresh one.
    /// Negative control: a headline read from another claim differs somewhere.
    #[test]
    fn headlines_are_the_full_values_headlines_bit_for_bit() {
        let setup = Setup::thesis().unwrap();
        let k = Constants::new(&setup);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut other_differs = false;
        for i in 0..600 {
            let mode = [Mode::Uniform, Mode::Boundary, Mode::Premises][i % 3];
            for (ci, c) in CLAIMS.iter().enumerate() {
                let x = sample(&setup, c.domain, mode, &mut rng);
                let p = Point::new(&setup, &x);
                let chain = Chain::new(&k, &p);
                for w in [false, true] {
                    let full = c.evaluate(&setup, &p, w);
                    let h = c.headline(&k, &p, w);
                    assert_eq!(full.lhs.to_bits(), h.lhs.to_bits(), "{} lhs", c.id);
                    assert_eq!(full.rhs.to_bits(), h.rhs.to_bits(), "{} rhs", c.id);
                    assert_eq!(full.relation, h.relation);
                    let mut shared = Value::from_headline(Headline::le(f64::NAN, 0.0));
                    c.evaluate_into(&k, &p, &chain, w, &mut shared);
                    assert_eq!(shared.terms.len(), full.terms.len());
                    assert_eq!(shared.steps.len(), full.steps.len());
                    for (a, b) in shared.steps.iter().zip(full.steps.iter()) {
                        assert_eq!(
                            (a.lhs.to_bits(), a.rhs.to_bits()),
                            (b.lhs.to_bits(), b.rhs.to_bits())
                        );
                    }
                }
                let next = &CLAIMS[(ci + 1) % CLAIMS.len()];
                other_differs |= next.headline(&k, &p, false) != c.headline(&k, &p, false);
            }
        }
        assert!(other_differs);
    }
}
