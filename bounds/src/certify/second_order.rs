//! The second-order (centred) mean-value enclosure of the region's decrease test.
//!
//! For y in a box Y, M(y) = ∫₀¹ Dh(ty) dt, and entry by entry (the mean value theorem for ∂_j h_i
//! along [0, ty], h C² there)
//!
//!   M_ij(y) = A_ij + ∫₀¹ Σ_k ∂_k∂_j h_i(ξ_t) t y_k dt ∈ A_ij + Σ_pieces ((t_b² − t_a²)/2) Σ_k [H_ijk]_b Y_k,
//!
//! with A = Dh(0) (a thin enclosure) and [H]_b the Hessian enclosure over hull(0, t_b Y) ([`IvHess`]).
//! The interval-ness of y is outside the derivative, so the width is Σ_k |H_ijk| |Y_k| + O(|Y|²):
//! where the first-order enclosure [Dh(hull)] carries the dependency of the whole closed loop (≈ 18×
//! the sampled range of Dh, `bounds/examples/region_probe.rs`), this one is asymptotically exact.
//! A kink of the saturation or an undecided comparison on the hull voids it (then the box is split).

use inari::Interval;
use model::chart::IntervalMatrix;
use model::interval::{Events, IvHess, interval, point};
use nalgebra::SVector;

use super::imat::negative_definite_margin;
use super::whitened::{CastLoop, Whitened};

/// The whitened closed loop in the interval hyper-dual scalar, with its Jacobian at 0.
pub struct HessLoop {
    cast: CastLoop<IvHess>,
    /// A = Dh(0), enclosed (thin: rounding only).
    pub a: IntervalMatrix,
}

impl HessLoop {
    /// The whitened loop `w` in [`IvHess`], with its Jacobian at 0; `None` if that evaluation fails.
    pub fn new(w: &Whitened<'_>) -> Option<Self> {
        Some(HessLoop {
            cast: CastLoop::new(w),
            a: w.dh_enclosure(&[point(0.0); 12]).ok()?,
        })
    }

    /// Enclosures of h, Dh and D²h over the box `y` (whitened coordinates).
    pub fn hessians(&self, y: &[Interval; 12]) -> Result<[IvHess; 12], Events> {
        self.cast
            .h(&SVector::from_fn(|i, _| IvHess::variable(y[i], i)))
    }
}

/// hull(0, tY) coordinate by coordinate.
pub fn hull_with_origin(y: &[Interval; 12], t: f64) -> [Interval; 12] {
    std::array::from_fn(|i| {
        let s = point(t) * y[i];
        s.convex_hull(point(0.0))
    })
}

/// A rigorous upper bound of ‖y‖ over Y ∩ {‖y‖² ≤ c}: the decrease is only claimed on the ball.
pub fn ball_radius(y: &[Interval; 12], c: f64) -> f64 {
    let box_sq = y.iter().fold(point(0.0), |acc, v| acc + v.sqr());
    box_sq.sqrt().sup().min(point(c).sqrt().sup())
}

/// M_Y ⊇ {∫₀¹ Dh(ty) dt : y ∈ Y, ‖y‖ ≤ `radius`} by the centred form above, over the pieces
/// `t_splits`. Each Σ_k [H_ijk] y_k is also bounded by Cauchy–Schwarz, ‖|H_ij·|‖₂ ‖y‖ ≤ ‖|H_ij·|‖₂
/// `radius`, and the two enclosures are intersected (both contain the value): on a box that reaches
/// outside the ball (the root cube's corners are √12 times as far as its faces) that is up to √12
/// times narrower.
pub fn centred_mean_value_jacobian(
    hl: &HessLoop,
    y: &[Interval; 12],
    t_splits: &[f64],
    radius: f64,
) -> Option<IntervalMatrix> {
    let mut m = hl.a;
    for k in 0..t_splits.len().saturating_sub(1) {
        let (ta, tb) = (point(t_splits[k]), point(t_splits[k + 1]));
        let weight = (tb.sqr() - ta.sqr()) / point(2.0);
        let hs = hl.hessians(&hull_with_origin(y, t_splits[k + 1])).ok()?;
        for (i, row) in m.iter_mut().enumerate() {
            for (j, mij) in row.iter_mut().enumerate() {
                let mut acc = point(0.0);
                let mut norm_sq = point(0.0);
                for (l, yl) in y.iter().enumerate() {
                    let h = hs[i].second(j, l);
                    acc += h * *yl;
                    norm_sq += point(h.mag()).sqr();
                }
                let cs = (norm_sq.sqrt() * point(radius)).sup();
                let clipped = acc.intersection(interval(-cs, cs)?);
                if clipped.is_empty() {
                    return None;
                }
                *mij += weight * clipped;
            }
        }
    }
    Some(m)
}

/// μ_Y > 0 with M + Mᵀ + λI ≼ −μ_Y I on the centred enclosure M_Y (y ∈ Y, ‖y‖ ≤ `radius`), if provable.
pub fn centred_decrease_margin(
    hl: &HessLoop,
    y: &[Interval; 12],
    t_splits: &[f64],
    lambda: f64,
    radius: f64,
) -> Option<f64> {
    let m = centred_mean_value_jacobian(hl, y, t_splits, radius)?;
    let lam = point(lambda);
    let s: IntervalMatrix = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let v = m[i][j] + m[j][i];
            if i == j { v + lam } else { v }
        })
    });
    negative_definite_margin(&s)
}

/// The symmetric cube [−a, a]¹².
pub fn cube(a: f64) -> [Interval; 12] {
    std::array::from_fn(|_| interval(-a, a).expect("a ≥ 0"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certify::imat::Mat;
    use crate::certify::test_support::thesis_setup;
    use rand::{Rng, SeedableRng};

    /// Property: at random points y of a box, the f64 mean-value matrix (by a fine midpoint rule over
    /// t of the thin Jacobian enclosures) lies in the centred enclosure, up to the quadrature error —
    /// on the cube around 0 and on a box off 0 (every side in [0.01, 0.05]: there Σ_k H_ijk y_k is
    /// not symmetric about 0, so its sign matters).
    #[test]
    fn the_centred_enclosure_contains_the_mean_value_matrix_at_random_points() {
        let (chart, lt, _) = thesis_setup([1.0; 4]);
        let w = Whitened { chart: &chart, lt };
        let hl = HessLoop::new(&w).unwrap();
        let off: [Interval; 12] = [interval(0.01, 0.05).unwrap(); 12];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for y in [cube(0.05), off] {
            let m = centred_mean_value_jacobian(&hl, &y, &[0.0, 0.5, 1.0], ball_radius(&y, 1.0))
                .unwrap();
            for _ in 0..5 {
                let p =
                    SVector::<f64, 12>::from_fn(|i, _| rng.random_range(y[i].inf()..y[i].sup()));
                let mut mean = Mat::zeros();
                let n = 16;
                for q in 0..n {
                    let t = (q as f64 + 0.5) / n as f64;
                    let b: [Interval; 12] = std::array::from_fn(|i| point(t * p[i]));
                    let d = w.dh_enclosure(&b).unwrap();
                    mean += Mat::from_fn(|i, j| d[i][j].mid()) / n as f64;
                }
                for i in 0..12 {
                    for j in 0..12 {
                        let e = m[i][j];
                        let slack = 1e-6 * (1.0 + mean[(i, j)].abs());
                        assert!(
                            e.inf() - slack <= mean[(i, j)] && mean[(i, j)] <= e.sup() + slack,
                            "M[{i}][{j}] = {} ∉ {e:?}",
                            mean[(i, j)]
                        );
                    }
                }
            }
        }
    }

    /// The centred enclosure is much narrower than the first-order one on the same box (the reason it
    /// exists), and both contain A at y = 0.
    #[test]
    fn the_centred_enclosure_is_narrower_than_the_first_order_one() {
        let (chart, lt, _) = thesis_setup([1.0; 4]);
        let w = Whitened { chart: &chart, lt };
        let hl = HessLoop::new(&w).unwrap();
        let y = cube(0.02);
        let t = [0.0, 0.5, 1.0];
        let second = centred_mean_value_jacobian(&hl, &y, &t, ball_radius(&y, 1.0)).unwrap();
        let first = crate::certify::region::mean_value_jacobian(&w, &y, &t).unwrap();
        let width = |m: &IntervalMatrix| m.iter().flatten().map(|v| v.wid()).sum::<f64>();
        assert!(
            width(&second) * 3.0 < width(&first),
            "{} vs {}",
            width(&second),
            width(&first)
        );
    }

    /// On Y ∩ {‖y‖ ≤ r} the mean-value matrix is within O(r) of A (Taylor: |M_ij − A_ij| ≤
    /// ½ r max‖D²h_i‖), so the Cauchy–Schwarz clip must shrink the enclosure to A as r → 0 even on a
    /// box that reaches far beyond the ball.
    #[test]
    fn the_centred_enclosure_shrinks_to_a_with_the_ball_radius() {
        let (chart, lt, _) = thesis_setup([1.0; 4]);
        let w = Whitened { chart: &chart, lt };
        let hl = HessLoop::new(&w).unwrap();
        let y = cube(0.02);
        let t = [0.0, 0.5, 1.0];
        let spread = |m: &IntervalMatrix| {
            let mut s = 0.0f64;
            for i in 0..12 {
                for j in 0..12 {
                    let (e, a) = (m[i][j], hl.a[i][j]);
                    s = s.max((e.sup() - a.inf()).max(a.sup() - e.inf()));
                }
            }
            s
        };
        let full = centred_mean_value_jacobian(&hl, &y, &t, ball_radius(&y, 1.0)).unwrap();
        let tiny = centred_mean_value_jacobian(&hl, &y, &t, 1e-9).unwrap();
        assert!(
            spread(&tiny) <= 1e-6 * spread(&full),
            "{} vs {}",
            spread(&tiny),
            spread(&full)
        );
        for i in 0..12 {
            for j in 0..12 {
                assert!(hl.a[i][j].subset(tiny[i][j]), "({i}, {j})");
            }
        }
    }

    /// Negative control: λ far beyond the decay the loop has gives no margin on any box.
    #[test]
    fn no_margin_is_proved_for_an_excessive_decay_rate() {
        let (chart, lt, _) = thesis_setup([1.0; 4]);
        let w = Whitened { chart: &chart, lt };
        let hl = HessLoop::new(&w).unwrap();
        let y = cube(1e-3);
        let r = ball_radius(&y, 1.0);
        assert!(centred_decrease_margin(&hl, &y, &[0.0, 1.0], 0.05, r).is_some());
        assert!(centred_decrease_margin(&hl, &y, &[0.0, 1.0], 1e3, r).is_none());
    }
}
