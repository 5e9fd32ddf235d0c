//! Interval matrices and the rigorous definiteness tests the certifier uses.

use model::chart::IntervalMatrix;
use model::interval::point;
use nalgebra::{SMatrix, SymmetricEigen};

/// 12 × 12 f64 matrix.
pub type Mat = SMatrix<f64, 12, 12>;

/// The point matrix `m` as (thin) intervals.
pub fn thin(m: &Mat) -> IntervalMatrix {
    std::array::from_fn(|i| std::array::from_fn(|j| point(m[(i, j)])))
}

/// A rigorous upper bound of ‖E‖_F, E = S − mid(S) (symmetrised midpoint).
fn midpoint_radius(s: &IntervalMatrix) -> (Mat, f64) {
    let mid = Mat::from_fn(|i, j| s[i][j].convex_hull(s[j][i]).mid());
    let mut sum = point(0.0);
    for i in 0..12 {
        for j in 0..12 {
            let e = (s[i][j] - point(mid[(i, j)])).mag();
            sum = sum + point(e).sqr();
        }
    }
    (mid, sum.sqrt().sup())
}

/// Rigorous positive definiteness of every symmetric matrix in the interval matrix `a`, by a Cholesky
/// factorisation in interval arithmetic (every pivot's enclosure must be positive).
pub fn interval_cholesky_pd(a: &IntervalMatrix) -> bool {
    let mut l = [[point(0.0); 12]; 12];
    for k in 0..12 {
        let mut d = a[k][k];
        for j in 0..k {
            d = d - l[k][j].sqr();
        }
        if d.is_empty() || d.inf() <= 0.0 {
            return false;
        }
        l[k][k] = d.sqrt();
        for i in k + 1..12 {
            let mut v = a[i][k].convex_hull(a[k][i]);
            for j in 0..k {
                v = v - l[i][j] * l[k][j];
            }
            l[i][k] = v / l[k][k];
        }
    }
    true
}

/// A proven μ > 0 with S ≼ −μ I for every symmetric S in the interval matrix `s`, or `None`: the
/// midpoint S_c and a rigorous radius r ≥ ‖S − S_c‖_F; then −S_c − (r + μ) I ≻ 0 proved by interval
/// Cholesky on the thin matrix (Weyl: λ_max(S) ≤ λ_max(S_c) + r).
pub fn negative_definite_margin(s: &IntervalMatrix) -> Option<f64> {
    let (mid, r) = midpoint_radius(s);
    if !r.is_finite() || mid.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let lam_max = SymmetricEigen::new(mid).eigenvalues.max();
    let est = -lam_max - r;
    if est <= 0.0 {
        return None;
    }
    for frac in [0.9, 0.5, 0.1] {
        let mu = est * frac;
        let shift = point(r) + point(mu);
        let a: IntervalMatrix = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let v = -point(mid[(i, j)]);
                if i == j { v - shift } else { v }
            })
        });
        if interval_cholesky_pd(&a) {
            return Some(mu);
        }
    }
    None
}
