//! Interval branch-and-bound for a scalar claim lhs ≤ rhs (or lhs < rhs) on a union of boxes.
//!
//! A box is proved when the interval enclosure of rhs − lhs is ≥ 0 (> 0 for a strict claim).
//! Otherwise its midpoint is evaluated in f64; if that violates the claim, the violation is
//! confirmed by an interval evaluation at the point (rhs − lhs certainly < 0) and the point is a
//! certified counterexample. Otherwise the box is split along its widest variable (relative to the
//! region). A box still undecided at the depth cap, or past the box budget, makes the result
//! inconclusive — never verified.

use inari::Interval;
use serde::Serialize;

use super::scalar::{point, span};

/// The constants a scalar form reads (plant, gains, parameters), in the thesis's symbols.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Consts {
    pub m: f64,
    pub g: f64,
    pub kp: f64,
    pub kv: f64,
    pub kr: f64,
    pub kw: f64,
    pub j_min: f64,
    pub j_max: f64,
    pub gamma: f64,
    pub psi: f64,
    pub delta: f64,
    pub omega_max: f64,
    pub ep_max: f64,
    /// The analysis these were read from (for regions defined by its intervals).
    #[serde(skip)]
    pub analysis: crate::Analysis,
}

impl Consts {
    pub fn from_analysis(an: &crate::Analysis) -> Self {
        let (p, k, a) = (an.plant, an.gains, an.params);
        Consts {
            m: p.mass,
            g: p.gravity,
            kp: k.kp,
            kv: k.kv,
            kr: k.kr,
            kw: k.kw,
            j_min: p.j_min,
            j_max: p.j_max,
            gamma: p.gamma,
            psi: a.psi,
            delta: a.delta,
            omega_max: a.omega_max,
            ep_max: a.ep_max,
            analysis: *an,
        }
    }
}

/// One box: (lo, hi) per variable.
pub type Boxes = Vec<Vec<(f64, f64)>>;
/// Maps a relaxed counterexample to a realisable point (enclosure).
pub type Realize = fn(&Consts, &[f64]) -> Vec<Interval>;

/// The const-generic selector of a form function `f::<T, WEAK>`: the thesis's statement…
pub const PRINTED: bool = false;
/// …or its deliberately wrong copy, the negative control the same prover must refute.
pub const WEAKENED: bool = true;

/// Which inequality a form states between its two sides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relation {
    /// lhs ≤ rhs: proved where the slack rhs − lhs is certainly ≥ 0.
    AtMost,
    /// lhs < rhs: proved where the slack is certainly > 0.
    Below,
}

impl Relation {
    /// Whether the slack enclosure `s` proves the relation on its whole box.
    fn proved_by(self, s: Interval) -> bool {
        !s.is_empty()
            && match self {
                Relation::AtMost => s.inf() >= 0.0,
                Relation::Below => s.inf() > 0.0,
            }
    }

    /// Whether the f64 sides at one point break the relation (a candidate counterexample).
    fn broken_at(self, lhs: f64, rhs: f64) -> bool {
        match self {
            Relation::AtMost => rhs < lhs,
            Relation::Below => rhs <= lhs,
        }
    }
}

/// A claim's scalar form, written once (generic) and instantiated for f64 and intervals.
#[derive(Clone, Copy)]
pub struct ScalarForm {
    /// The registry label.
    pub label: &'static str,
    /// What is proved, in words (including the reduction from the thesis's statement).
    pub statement: &'static str,
    pub names: &'static [&'static str],
    /// lhs ≤ rhs or lhs < rhs.
    pub relation: Relation,
    /// Variables in which rhs − lhs is concave, separately in each (for every value of the others)
    /// — multi-affine forms, and the minimum of the two multi-affine margins of a two-sided claim:
    /// its least value over a box is then attained with those variables at their endpoints, so
    /// they are evaluated at the 2^k vertices instead of as intervals (no dependency blow-up, no
    /// split). Only the lower end of the resulting hull is sound (it is the only end that decides).
    pub affine: &'static [usize],
    /// For a relaxed form: maps a counterexample of the relaxation to an enclosure of a point the
    /// thesis's own variables can take (a refutation must be realisable; a proof need not be).
    pub realize: Option<Realize>,
    /// The region: a union of boxes, one (lo, hi) per variable.
    pub region: fn(&Consts) -> Boxes,
    pub sides_f64: fn(&Consts, &[f64]) -> (f64, f64),
    pub sides_iv: fn(&Consts, &[Interval]) -> (Interval, Interval),
}

/// Box budget and depth cap.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Budget {
    pub max_boxes: usize,
    pub max_depth: u32,
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            max_boxes: 200_000,
            max_depth: 60,
        }
    }
}

/// The prover's verdict.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "result", rename_all = "snake_case")]
pub enum ProofOutcome {
    /// Every box proved.
    Proved {
        boxes: usize,
        max_depth: u32,
        /// The smallest certified lower bound of rhs − lhs over the proved boxes.
        min_slack: f64,
    },
    /// A point where rhs − lhs is certainly negative.
    Refuted {
        point: Vec<f64>,
        /// Certified upper bound of rhs − lhs at the point (< 0).
        slack_upper: f64,
        lhs: f64,
        rhs: f64,
        boxes: usize,
    },
    /// Budget or depth cap reached with boxes undecided.
    Inconclusive {
        boxes: usize,
        max_depth: u32,
        undecided: usize,
        /// One undecided box.
        example_box: Vec<(f64, f64)>,
        /// Its slack enclosure.
        example_slack: (f64, f64),
    },
}

/// A proof report: the form, the region, the outcome.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Proof {
    pub label: &'static str,
    pub statement: &'static str,
    pub variables: Vec<&'static str>,
    pub region: Vec<Vec<(f64, f64)>>,
    pub budget: Budget,
    pub outcome: ProofOutcome,
}

impl Proof {
    pub fn proved(&self) -> bool {
        matches!(self.outcome, ProofOutcome::Proved { .. })
    }
    pub fn refuted(&self) -> bool {
        matches!(self.outcome, ProofOutcome::Refuted { .. })
    }
}

fn slack_iv(form: &ScalarForm, c: &Consts, b: &[(f64, f64)]) -> Interval {
    let mut x: Vec<Interval> = b.iter().map(|&(lo, hi)| span(lo, hi)).collect();
    let k = form.affine.len();
    let mut hull = Interval::EMPTY;
    for corner in 0..(1usize << k) {
        for (bit, &i) in form.affine.iter().enumerate() {
            x[i] = point(if corner >> bit & 1 == 0 {
                b[i].0
            } else {
                b[i].1
            });
        }
        let (l, r) = (form.sides_iv)(c, &x);
        let s = r - l;
        if s.is_empty() {
            return Interval::EMPTY;
        }
        hull = hull.convex_hull(s);
    }
    hull
}

fn decided(form: &ScalarForm, s: Interval) -> bool {
    form.relation.proved_by(s)
}

/// Runs the branch-and-bound.
pub fn prove(form: &ScalarForm, c: &Consts, budget: Budget) -> Proof {
    let region = (form.region)(c);
    // An empty region proves nothing (it would otherwise be "proved" with 0 boxes).
    let outcome = if region.is_empty() {
        ProofOutcome::Inconclusive {
            boxes: 0,
            max_depth: 0,
            undecided: 0,
            example_box: Vec::new(),
            example_slack: (f64::NAN, f64::NAN),
        }
    } else {
        run(form, c, &region, budget)
    };
    Proof {
        label: form.label,
        statement: form.statement,
        variables: form.names.to_vec(),
        region,
        budget,
        outcome,
    }
}

fn run(form: &ScalarForm, c: &Consts, region: &[Vec<(f64, f64)>], budget: Budget) -> ProofOutcome {
    #[allow(clippy::type_complexity)]
    let mut stack: Vec<(Vec<(f64, f64)>, u32, usize)> = region
        .iter()
        .enumerate()
        .map(|(k, b)| (b.clone(), 0, k))
        .collect();
    stack.reverse();
    let (mut boxes, mut depth_seen, mut min_slack) = (0usize, 0u32, f64::INFINITY);
    let mut undecided: Vec<(Vec<(f64, f64)>, Interval)> = Vec::new();
    while let Some((b, depth, root)) = stack.pop() {
        boxes += 1;
        depth_seen = depth_seen.max(depth);
        let s = slack_iv(form, c, &b);
        if decided(form, s) {
            min_slack = min_slack.min(s.inf());
            continue;
        }
        let mid: Vec<f64> = b.iter().map(|&(lo, hi)| 0.5 * (lo + hi)).collect();
        let (lf, rf) = (form.sides_f64)(c, &mid);
        let violated_f64 = form.relation.broken_at(lf, rf);
        if violated_f64 || !(lf.is_finite() && rf.is_finite()) {
            let xp: Vec<Interval> = match form.realize {
                Some(f) => f(c, &mid),
                None => mid.iter().map(|&x| point(x)).collect(),
            };
            let (li, ri) = (form.sides_iv)(c, &xp);
            let sp = ri - li;
            if !sp.is_empty() && sp.sup() < 0.0 {
                return ProofOutcome::Refuted {
                    point: xp.iter().map(|x| x.mid()).collect(),
                    slack_upper: sp.sup(),
                    lhs: li.mid(),
                    rhs: ri.mid(),
                    boxes,
                };
            }
        }
        if depth >= budget.max_depth || boxes + stack.len() >= budget.max_boxes {
            undecided.push((b, s));
            continue;
        }
        let full = &region[root];
        let Some(k) = (0..b.len())
            .filter(|i| !form.affine.contains(i))
            .max_by(|&i, &j| {
                let wi = (b[i].1 - b[i].0) / (full[i].1 - full[i].0).max(f64::MIN_POSITIVE);
                let wj = (b[j].1 - b[j].0) / (full[j].1 - full[j].0).max(f64::MIN_POSITIVE);
                wi.total_cmp(&wj)
            })
        else {
            // Every variable is affine (evaluated at the box's vertices): no split can sharpen
            // the hull, so the box stays undecided (this was a panic, found 2026-12-17).
            undecided.push((b, s));
            continue;
        };
        let m = 0.5 * (b[k].0 + b[k].1);
        let (mut lo, mut hi) = (b.clone(), b);
        lo[k].1 = m;
        hi[k].0 = m;
        stack.push((hi, depth + 1, root));
        stack.push((lo, depth + 1, root));
    }
    if undecided.is_empty() {
        ProofOutcome::Proved {
            boxes,
            max_depth: depth_seen,
            // + 0.0 turns a −0 lower end (a product with a zero factor) into 0.
            min_slack: min_slack + 0.0,
        }
    } else {
        let (b, s) = undecided[0].clone();
        ProofOutcome::Inconclusive {
            boxes,
            max_depth: depth_seen,
            undecided: undecided.len(),
            example_box: b,
            example_slack: (s.inf(), s.sup()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn consts() -> Consts {
        Consts::from_analysis(&crate::test_support::thesis_analysis())
    }

    fn form(
        relation: Relation,
        region: fn(&Consts) -> Boxes,
        sides_f64: fn(&Consts, &[f64]) -> (f64, f64),
        sides_iv: fn(&Consts, &[Interval]) -> (Interval, Interval),
    ) -> ScalarForm {
        ScalarForm {
            label: "test",
            statement: "test",
            names: &["x", "y"],
            relation,
            affine: &[],
            realize: None,
            region,
            sides_f64,
            sides_iv,
        }
    }

    const SMALL: Budget = Budget {
        max_boxes: 2_000,
        max_depth: 12,
    };

    #[test]
    fn a_refutation_is_a_point_where_the_slack_is_certainly_negative() {
        // 0 < x − x is false everywhere, but at every point the slack is exactly 0: no point has
        // slack certainly < 0, so the claim is not refuted (and, being false, not proved).
        let eq = form(
            Relation::Below,
            |_| vec![vec![(0.0, 1.0)]],
            |_, x| (0.0, x[0] - x[0]),
            |_, x| (point(0.0), x[0] - x[0]),
        );
        let out = prove(&eq, &consts(), SMALL).outcome;
        assert!(matches!(out, ProofOutcome::Inconclusive { .. }), "{out:?}");
        // Negative control: 0 < x − x − 1 is refuted, with a certified negative slack.
        let neg = form(
            Relation::Below,
            |_| vec![vec![(0.0, 1.0)]],
            |_, x| (0.0, x[0] - x[0] - 1.0),
            |_, x| (point(0.0), x[0] - x[0] - point(1.0)),
        );
        match prove(&neg, &consts(), SMALL).outcome {
            ProofOutcome::Refuted { slack_upper, .. } => assert!(slack_upper < 0.0),
            other => panic!("{other:?}"),
        }
    }

    /// An affine variable is evaluated at every vertex of the box: 0 < x·y + ½ on [−1, 1]² is false
    /// at (1, −1) and (−1, 1) only, two of the four vertices, so it must not be proved (nor refuted
    /// as a box: a refutation is a point); its positive control 0 < x·y + 2 is proved.
    #[test]
    fn affine_variables_are_evaluated_at_every_vertex() {
        let mut claim = form(
            Relation::Below,
            |_| vec![vec![(-1.0, 1.0), (-1.0, 1.0)]],
            |_, x| (0.0, x[0] * x[1] + 0.5),
            |_, x| (point(0.0), x[0] * x[1] + point(0.5)),
        );
        claim.affine = &[0, 1];
        let out = prove(&claim, &consts(), SMALL).outcome;
        assert!(!matches!(out, ProofOutcome::Proved { .. }), "{out:?}");
        let mut control = claim;
        control.sides_f64 = |_, x| (0.0, x[0] * x[1] + 2.0);
        control.sides_iv = |_, x| (point(0.0), x[0] * x[1] + point(2.0));
        let out = prove(&control, &consts(), SMALL).outcome;
        assert!(matches!(out, ProofOutcome::Proved { .. }), "{out:?}");
    }

    /// The depth cap bounds every branch: an undecidable claim (slack x − x, exactly 0 at every
    /// point) with depth cap 4 stops after the full binary tree of depth 4, 31 boxes, 16 undecided.
    #[test]
    fn the_depth_cap_bounds_both_halves_of_every_split() {
        let flat = form(
            Relation::Below,
            |_| vec![vec![(0.0, 1.0)]],
            |_, x| (0.0, x[0] - x[0]),
            |_, x| (point(0.0), x[0] - x[0]),
        );
        let cap = Budget {
            max_boxes: 10_000,
            max_depth: 4,
        };
        match prove(&flat, &consts(), cap).outcome {
            ProofOutcome::Inconclusive {
                boxes,
                max_depth,
                undecided,
                ..
            } => assert_eq!((boxes, max_depth, undecided), (31, 4, 16)),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn boxes_are_split_along_the_variable_widest_relative_to_the_region() {
        // x − x ≤ 2.5e-4 on x ∈ [0, 1e-3], y ∈ [0, 1]: the enclosure [−w_x, w_x] decides once
        // w_x ≤ 2.5e-4, two splits of x. Splitting by relative width alternates x and y and
        // proves it in a few dozen boxes; splitting by absolute width would split only y.
        let thin = form(
            Relation::AtMost,
            |_| vec![vec![(0.0, 1e-3), (0.0, 1.0)]],
            |_, x| (x[0] - x[0], 2.5e-4),
            |_, x| (x[0] - x[0], point(2.5e-4)),
        );
        match prove(&thin, &consts(), SMALL).outcome {
            ProofOutcome::Proved { boxes, .. } => assert!(boxes <= 64, "{boxes} boxes"),
            other => panic!("{other:?}"),
        }
    }
}
