//! Certified region of attraction: the largest level c (bisection) such that V̇ ≤ −λV on
//! {ρ² ≤ V ≤ c}, V = ‖y‖², y = Lᵀx, by branch-and-bound over boxes of y.
//!
//! Every box Y of a dyadic partition of the root cube [−R, R]¹² (R ≥ √c) is either
//! - *outside*: a rigorous lower bound of ‖y‖² over Y exceeds c, or
//! - *decreasing*: with h(y) = Lᵀ f(L⁻ᵀ y), h(y) = h(0) + M(y) y with M(y) = ∫₀¹ Dh(ty) dt, and M(y) lies
//!   in M_Y = Σ_k (t_{k+1} − t_k) [Dh([t_k, t_{k+1}] Y)] (the segment [0, y] swept in pieces, each piece
//!   enclosed by interval dual numbers). Then V̇ + λV = 2yᵀh(0) + yᵀ(M + Mᵀ + λI)y, and a proof that
//!   M + Mᵀ + λI ≼ −μ_Y I for all M in M_Y gives V̇ + λV ≤ 2‖y‖‖h(0)‖ − μ_Y‖y‖² ≤ 0 once
//!   ‖y‖ ≥ ρ_Y = 2‖h(0)‖/μ_Y. (h(0) is the rounding-level residual of the f64 platform constants:
//!   ≈ 1e-15, so ρ is far below anything physical.)
//!
//! A box that is neither is split in half along the side that contributes most to the width of the
//! enclosure: width_k × G_k, where G_k is the radius of the enclosure of the root cube flattened to
//! its k-th side, per unit width (computed once per level; [`SplitRule::Sensitivity`]), or along the
//! widest side ([`SplitRule::Widest`]); lowest index on ties. The search is capped; the bisection on c
//! keeps the largest level whose partition closed. The split rule only decides which partition is
//! tried: the checker re-verifies the leaves whatever rule produced them.

use inari::Interval;
use model::chart::IntervalMatrix;
use model::interval::{interval, point};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::imat::{midpoint_and_radius, negative_definite_margin, perron_vector, radius_diagonal};
use super::second_order::{HessLoop, ball_radius, centred_decrease_margin};
use super::whitened::Whitened;

/// Options of the branch-and-bound.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegionOptions {
    /// λ in V̇ ≤ −λV.
    pub lambda: f64,
    /// 0 = t_0 < t_1 < … < t_K = 1: the pieces of the segment [0, y].
    pub t_splits: Vec<f64>,
    /// At most this many boxes are examined per level.
    pub max_boxes: usize,
    /// At most this many halvings from the root.
    pub max_depth: usize,
    /// Bisection steps on log c after bracketing.
    pub bisection_steps: usize,
    /// Which side of a box is halved.
    #[serde(default)]
    pub split: SplitRule,
    /// Where the first-order test fails, try the second-order centred form
    /// ([`super::second_order`]) before splitting.
    #[serde(default)]
    pub second_order: bool,
}

/// Which side of a box that neither closes nor lies outside is halved.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SplitRule {
    /// The widest side.
    Widest,
    /// The side with the largest width × sensitivity of the enclosure's radius.
    #[default]
    Sensitivity,
}

/// One leaf of the partition: the path of halvings from the root (dimension·2 + upper-half bit).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Leaf {
    /// The halvings, root first.
    pub path: Vec<u8>,
    /// What was proved on it.
    pub verdict: LeafVerdict,
}

/// What a leaf's box satisfies.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LeafVerdict {
    /// min ‖y‖² over the box > c.
    Outside,
    /// M + Mᵀ + λI ≼ −μ I on the box's mean-value enclosure.
    Decreasing,
    /// The same, on the box's second-order centred enclosure ([`super::second_order`]).
    DecreasingSecondOrder,
}

/// A certified level and its partition.
#[derive(Clone, Debug)]
pub struct Region {
    /// The level c.
    pub c: f64,
    /// R ≥ √c, the root cube's half-width.
    pub root_half_width: f64,
    /// The leaves.
    pub leaves: Vec<Leaf>,
    /// ρ: V̇ ≤ −λV is proved on ρ² ≤ V ≤ c.
    pub inner_radius: f64,
    /// Boxes examined (leaves and split boxes) for this level.
    pub boxes_examined: usize,
}

/// The box of a path.
pub fn box_of(root_half_width: f64, path: &[u8]) -> [Interval; 12] {
    let mut lo = [-root_half_width; 12];
    let mut hi = [root_half_width; 12];
    for &step in path {
        let (d, upper) = ((step / 2) as usize, step % 2 == 1);
        let m = 0.5 * (lo[d] + hi[d]);
        if upper { lo[d] = m } else { hi[d] = m }
    }
    std::array::from_fn(|i| interval(lo[i], hi[i]).expect("lo ≤ hi by construction"))
}

/// A rigorous lower bound of ‖y‖² over the box.
pub fn min_norm_sq(y: &[Interval; 12]) -> f64 {
    y.iter().fold(point(0.0), |acc, v| acc + v.sqr()).inf()
}

/// M_Y = Σ_k (t_{k+1} − t_k) [Dh([t_k, t_{k+1}] Y)]: encloses ∫₀¹ Dh(ty) dt for every y ∈ Y.
pub fn mean_value_jacobian(
    w: &Whitened<'_>,
    y: &[Interval; 12],
    t_splits: &[f64],
) -> Option<IntervalMatrix> {
    let mut m = [[point(0.0); 12]; 12];
    for k in 0..t_splits.len().saturating_sub(1) {
        let t = interval(t_splits[k], t_splits[k + 1])?;
        let piece: [Interval; 12] = std::array::from_fn(|i| t * y[i]);
        let dh = w.dh_enclosure(&piece).ok()?;
        let dt = point(t_splits[k + 1]) - point(t_splits[k]);
        for i in 0..12 {
            for j in 0..12 {
                m[i][j] += dt * dh[i][j];
            }
        }
    }
    Some(m)
}

/// μ_Y > 0 with M + Mᵀ + λI ≼ −μ_Y I on M_Y, if provable.
pub fn decrease_margin(w: &Whitened<'_>, y: &[Interval; 12], opts: &RegionOptions) -> Option<f64> {
    let m = mean_value_jacobian(w, y, &opts.t_splits)?;
    let lam = point(opts.lambda);
    let s: IntervalMatrix = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let v = m[i][j] + m[j][i];
            if i == j { v + lam } else { v }
        })
    });
    negative_definite_margin(&s)
}

/// A rigorous upper bound of ‖h(0)‖.
pub fn residual_norm(w: &Whitened<'_>) -> Option<f64> {
    let h0 = w.h_enclosure(&[point(0.0); 12]).ok()?;
    Some(
        h0.iter()
            .fold(point(0.0), |acc, v| acc + point(v.mag()).sqr())
            .sqrt()
            .sup(),
    )
}

/// What examining one box found.
enum Examined {
    Outside,
    Decreasing(f64, LeafVerdict),
    Split(usize),
}

/// G_k: the radius (largest Collatz–Wielandt bound) of the symmetric mean-value enclosure of the root
/// cube flattened to its k-th side, per unit width; 1 for every side under [`SplitRule::Widest`] or
/// when an evaluation fails (then the rule is the widest side).
pub fn split_weights(w: &Whitened<'_>, root: f64, opts: &RegionOptions) -> [f64; 12] {
    if opts.split == SplitRule::Widest {
        return [1.0; 12];
    }
    let g: Option<Vec<f64>> = (0..12)
        .into_par_iter()
        .map(|k| {
            let mut y = [point(0.0); 12];
            y[k] = interval(-root, root)?;
            let m = mean_value_jacobian(w, &y, &opts.t_splits)?;
            let s: IntervalMatrix =
                std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] + m[j][i]));
            let (_, r) = midpoint_and_radius(&s);
            let d = radius_diagonal(&r, &perron_vector(&r));
            let g = d.iter().fold(0.0f64, |a, x| a.max(*x)) / (2.0 * root);
            g.is_finite().then_some(g.max(f64::MIN_POSITIVE))
        })
        .collect();
    g.map_or([1.0; 12], |g| std::array::from_fn(|k| g[k]))
}

fn examine(
    w: &Whitened<'_>,
    hl: Option<&HessLoop>,
    c: f64,
    root: f64,
    path: &[u8],
    opts: &RegionOptions,
    weights: &[f64; 12],
) -> Examined {
    let y = box_of(root, path);
    if min_norm_sq(&y) > c {
        return Examined::Outside;
    }
    if let Some(mu) = decrease_margin(w, &y, opts) {
        return Examined::Decreasing(mu, LeafVerdict::Decreasing);
    }
    let second = hl.and_then(|hl| {
        centred_decrease_margin(hl, &y, &opts.t_splits, opts.lambda, ball_radius(&y, c))
    });
    match second {
        Some(mu) => Examined::Decreasing(mu, LeafVerdict::DecreasingSecondOrder),
        None => Examined::Split(split_side(&y, weights)),
    }
}

/// The partition proving V̇ ≤ −λV on {ρ² ≤ V ≤ c}, or `None` if the capped search does not close.
///
/// Breadth first: each generation of boxes is examined in parallel (rayon), the outcomes are consumed
/// in the generation's order, and the leaves are sorted by path at the end (the depth-first pre-order
/// of the tree), so the partition, ρ and the count are the same whatever the number of threads. The
/// search fails as soon as the boxes examined would exceed `max_boxes` or a box needs a split beyond
/// `max_depth` (the same condition as a depth-first search that completes).
pub fn certify_level(
    w: &Whitened<'_>,
    c: f64,
    opts: &RegionOptions,
    progress: &dyn Fn(usize),
) -> Option<Region> {
    let h0 = residual_norm(w)?;
    let root = point(c).sqrt().sup();
    let weights = split_weights(w, root, opts);
    let hess = if opts.second_order {
        Some(HessLoop::new(w)?)
    } else {
        None
    };
    let mut generation: Vec<Vec<u8>> = vec![Vec::new()];
    let mut leaves = Vec::new();
    let mut examined = 0usize;
    let mut inner = 0.0f64;
    while !generation.is_empty() {
        if examined + generation.len() > opts.max_boxes {
            return None;
        }
        let outcomes: Vec<Examined> = generation
            .par_iter()
            .map(|path| examine(w, hess.as_ref(), c, root, path, opts, &weights))
            .collect();
        examined += generation.len();
        progress(examined);
        let mut next = Vec::new();
        for (path, outcome) in generation.into_iter().zip(outcomes) {
            match outcome {
                Examined::Outside => leaves.push(Leaf {
                    path,
                    verdict: LeafVerdict::Outside,
                }),
                Examined::Decreasing(mu, verdict) => {
                    // Twice the bound the margin gives: slack for a checker that bounds h(0) its own way.
                    inner = inner.max((point(4.0) * point(h0) / point(mu)).sup());
                    leaves.push(Leaf { path, verdict });
                }
                Examined::Split(d) => {
                    if path.len() >= opts.max_depth {
                        return None;
                    }
                    for side in [0u8, 1] {
                        let mut child = path.clone();
                        child.push(d as u8 * 2 + side);
                        next.push(child);
                    }
                }
            }
        }
        generation = next;
    }
    leaves.sort_by(|a, b| a.path.cmp(&b.path));
    Some(Region {
        c,
        root_half_width: root,
        leaves,
        inner_radius: inner,
        boxes_examined: examined,
    })
}

fn split_side(y: &[Interval; 12], weights: &[f64; 12]) -> usize {
    let mut best = 0;
    for i in 1..12 {
        if y[i].wid() * weights[i] > y[best].wid() * weights[best] {
            best = i;
        }
    }
    best
}

/// The largest level (bisection on log c from `c0`) whose capped search closes, with its partition.
pub fn largest_level(
    w: &Whitened<'_>,
    c0: f64,
    opts: &RegionOptions,
    progress: &dyn Fn(usize),
) -> Option<Region> {
    largest_closing_level(c0, opts.bisection_steps, |c| {
        certify_level(w, c, opts, progress)
    })
}

/// The largest level at which `run` closes: bracketing ×4 from `c0` (up while it closes, down while it
/// does not), then `bisection_steps` bisections on log c; the result of the largest level that closed.
/// Shared by the box search and the experimental ray search ([`super::rays`]).
pub fn largest_closing_level<R>(
    c0: f64,
    bisection_steps: usize,
    mut run: impl FnMut(f64) -> Option<R>,
) -> Option<R> {
    let mut best: Option<(f64, R)> = None;
    let mut c = c0;
    let mut fail: Option<f64> = None;
    for _ in 0..60 {
        match run(c) {
            Some(r) => {
                best = Some((c, r));
                c *= 4.0;
            }
            None => {
                fail = Some(c);
                if best.is_some() {
                    break;
                }
                c /= 4.0;
            }
        }
        if best.is_some() && fail.is_some() {
            break;
        }
    }
    let (mut lo, mut hi) = (best.as_ref()?.0, fail?);
    for _ in 0..bisection_steps {
        let mid = (lo * hi).sqrt();
        match run(mid) {
            Some(r) => {
                lo = mid;
                best = Some((mid, r));
            }
            None => hi = mid,
        }
    }
    best.map(|(_, r)| r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_norm_sq_is_the_exact_minimum_of_the_norm_over_a_box_and_a_lower_bound() {
        // Coordinates that straddle 0 contribute 0; one that does not contributes the square of
        // its end nearest 0. So the minimum of ‖y‖² over the box is Σ dist(0, Y_i)², attained.
        let ends: [(f64, f64); 12] = [
            (1.0, 2.0),
            (-3.0, -2.0),
            (-1.0, 1.0),
            (0.0, 0.5),
            (-0.25, 0.0),
            (0.5, 0.5),
            (-4.0, 3.0),
            (1e-3, 1.0),
            (-2.0, -1e-3),
            (0.1, 0.2),
            (-0.7, 0.2),
            (3.0, 3.5),
        ];
        let y: [Interval; 12] = std::array::from_fn(|i| interval(ends[i].0, ends[i].1).unwrap());
        let nearest = |(lo, hi): (f64, f64)| {
            if lo > 0.0 {
                lo
            } else if hi < 0.0 {
                hi
            } else {
                0.0
            }
        };
        let exact: f64 = ends.iter().map(|&e| nearest(e).powi(2)).sum();
        let bound = min_norm_sq(&y);
        assert!(bound <= exact, "not a lower bound: {bound} > {exact}");
        assert!(bound >= exact * (1.0 - 1e-14), "loose: {bound} < {exact}");
        // It bounds ‖y‖² at points of the box (corners and the nearest point).
        for corner in 0u32..64 {
            let p: f64 = (0..12)
                .map(|i| {
                    if corner >> (i % 6) & 1 == 0 {
                        ends[i].0
                    } else {
                        ends[i].1
                    }
                })
                .map(|x| x * x)
                .sum();
            assert!(bound <= p, "corner {corner}: {bound} > {p}");
        }
        // Negative control: a box around 0 has minimum 0; a box shifted off 0 does not.
        let around: [Interval; 12] = std::array::from_fn(|_| interval(-1.0, 1.0).unwrap());
        assert_eq!(min_norm_sq(&around), 0.0);
        let off: [Interval; 12] = std::array::from_fn(|_| interval(2.0, 3.0).unwrap());
        assert!((min_norm_sq(&off) - 48.0).abs() <= 1e-12);
    }

    /// ‖h(0)‖ bounded above: at least the f64 residual, and at rounding level (the chart is centred
    /// at the f64 equilibrium, so h(0) is 0 up to rounding — the ρ of the certificate rests on it).
    #[test]
    fn the_residual_bound_is_above_the_f64_residual_and_at_rounding_level() {
        let (chart, lt, _) = crate::certify::test_support::thesis_setup([1.0; 4]);
        let w = Whitened { chart: &chart, lt };
        let bound = residual_norm(&w).expect("h(0) enclosed");
        let f64_norm = w.h(&nalgebra::SVector::zeros()).norm();
        assert!(bound >= f64_norm && bound < 1e-9, "{bound} vs {f64_norm}");
    }

    /// One mean-value piece, first order only, widest-side splits, at most 200 boxes.
    fn first_order_widest(lambda: f64) -> RegionOptions {
        RegionOptions {
            lambda,
            t_splits: vec![0.0, 1.0],
            max_boxes: 200,
            max_depth: 40,
            bisection_steps: 0,
            split: SplitRule::Widest,
            second_order: false,
        }
    }

    /// `max_boxes` is "at most this many boxes are examined": a level closes with exactly the
    /// budget its partition examined, and not with one box less.
    #[test]
    fn a_level_closes_with_exactly_the_boxes_it_examines() {
        let (chart, lt, lambda) = crate::certify::test_support::thesis_setup([1.0; 4]);
        let w = Whitened { chart: &chart, lt };
        let mut opts = first_order_widest(lambda);
        // Near hover the root cube closes on its own (one box): the budget boundary is 1.
        let c = 1e-8;
        let r = certify_level(&w, c, &opts, &|_| {}).expect("closes near hover");
        opts.max_boxes = r.boxes_examined;
        let again = certify_level(&w, c, &opts, &|_| {}).expect("closes within its own count");
        assert_eq!(again.leaves, r.leaves);
        opts.max_boxes -= 1;
        assert!(certify_level(&w, c, &opts, &|_| {}).is_none());
    }

    /// ρ is twice the radius below which the residual h(0) could undo the proved margin: the
    /// largest 4‖h(0)‖/μ over the decreasing leaves (V̇ + λV ≤ −μ‖y‖² + 2‖y‖‖h(0)‖ < 0 for ‖y‖ > 2‖h(0)‖/μ).
    #[test]
    fn the_inner_radius_is_four_residuals_over_the_margin() {
        let (chart, lt, lambda) = crate::certify::test_support::thesis_setup([1.0; 4]);
        let w = Whitened { chart: &chart, lt };
        let opts = first_order_widest(lambda);
        let c = 1e-8;
        let r = certify_level(&w, c, &opts, &|_| {}).expect("closes near hover");
        let h0 = residual_norm(&w).unwrap();
        let rho = r
            .leaves
            .iter()
            .filter(|l| l.verdict == LeafVerdict::Decreasing)
            .map(|l| decrease_margin(&w, &box_of(r.root_half_width, &l.path), &opts).unwrap())
            .map(|mu| 4.0 * h0 / mu)
            .fold(0.0f64, f64::max);
        assert!(
            rho > 0.0 && (r.inner_radius - rho).abs() <= 1e-12 * rho,
            "{} vs {rho}",
            r.inner_radius
        );
    }

    /// The level search brackets by factors of 4 in whichever direction the first run says, then
    /// bisects: from above (c0 = 100) and from below (c0 = 10⁻³) it ends at the largest closing level
    /// it tried, within the bisection's resolution of the true threshold 1.
    #[test]
    fn the_level_search_brackets_down_and_up_then_bisects() {
        let closes = |c: f64| (c <= 1.0).then_some(c);
        for c0 in [100.0, 1e-3] {
            let coarse = largest_closing_level(c0, 0, closes).expect("a level closes");
            assert!(coarse <= 1.0 && coarse > 0.25, "c0 {c0}: {coarse}");
            let fine = largest_closing_level(c0, 20, closes).expect("a level closes");
            assert!(fine <= 1.0 && fine > 1.0 - 1e-5, "c0 {c0}: {fine}");
        }
        // Nothing closes: no level.
        assert_eq!(largest_closing_level(1.0, 4, |_: f64| None::<f64>), None);
    }

    #[test]
    fn split_side_maximises_width_times_weight() {
        // Side 0 is twice as wide as side 5, but side 5's weight is four times larger.
        let mut y = [interval(0.0, 0.25).unwrap(); 12];
        y[0] = interval(0.0, 1.0).unwrap();
        y[5] = interval(0.0, 0.5).unwrap();
        let mut weights = [1.0; 12];
        assert_eq!(
            split_side(&y, &weights),
            0,
            "equal weights: the widest side"
        );
        weights[5] = 4.0;
        assert_eq!(split_side(&y, &weights), 5, "0.5 × 4 > 1 × 1");
        weights[0] = 0.5;
        weights[5] = 0.9;
        assert_eq!(split_side(&y, &weights), 0, "1 × 0.5 > 0.5 × 0.9");
    }
}
