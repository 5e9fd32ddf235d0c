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

/// The symmetrised midpoint S_c of `s` and R ≥ |S − S_c| entrywise (rigorous, symmetric).
pub fn midpoint_and_radius(s: &IntervalMatrix) -> (Mat, Mat) {
    let mid = Mat::from_fn(|i, j| s[i][j].convex_hull(s[j][i]).mid());
    let r = Mat::from_fn(|i, j| {
        let a = (s[i][j] - point(mid[(i, j)])).mag();
        let b = (s[j][i] - point(mid[(i, j)])).mag();
        a.max(b)
    });
    (mid, r)
}

/// A positive vector close to the Perron vector of the nonnegative symmetric R (any positive vector
/// gives a valid bound in [`radius_diagonal`]; the Perron vector gives the tightest uniform one).
pub fn perron_vector(r: &Mat) -> [f64; 12] {
    let e = SymmetricEigen::new(*r);
    let k = e.eigenvalues.imax();
    let v = e.eigenvectors.column(k).map(f64::abs);
    let top = v.max();
    if !(top > 0.0) || !top.is_finite() {
        return [1.0; 12];
    }
    std::array::from_fn(|i| v[i].max(1e-6 * top) / top)
}

/// (Collatz–Wielandt, diagonal form) For every symmetric E with |E| ≤ R entrywise and any v > 0,
/// xᵀEx ≤ Σ_ij R_ij |x_i||x_j| ≤ Σ_i d_i x_i² with d_i = (Rv)_i / v_i (from
/// |x_i||x_j| ≤ ½(v_j/v_i x_i² + v_i/v_j x_j²)). Returns rigorous upper bounds of the d_i. With v the
/// Perron vector every d_i ≈ ρ(R) ≤ ‖R‖_F: a tighter radius than the Frobenius norm.
pub fn radius_diagonal(r: &Mat, v: &[f64; 12]) -> [f64; 12] {
    std::array::from_fn(|i| {
        let rv = (0..12).fold(point(0.0), |acc, j| acc + point(r[(i, j)]) * point(v[j]));
        (rv / point(v[i])).sup()
    })
}

/// Rigorous positive definiteness of every symmetric matrix in the interval matrix `a`, by a Cholesky
/// factorisation in interval arithmetic (every pivot's enclosure must be positive).
pub fn interval_cholesky_pd(a: &IntervalMatrix) -> bool {
    let mut l = [[point(0.0); 12]; 12];
    for k in 0..12 {
        let mut d = a[k][k];
        for j in 0..k {
            d -= l[k][j].sqr();
        }
        if d.is_empty() || d.inf() <= 0.0 {
            return false;
        }
        l[k][k] = d.sqrt();
        for i in k + 1..12 {
            let mut v = a[i][k].convex_hull(a[k][i]);
            for j in 0..k {
                v -= l[i][j] * l[k][j];
            }
            l[i][k] = v / l[k][k];
        }
    }
    true
}

/// A proven μ > 0 with S ≼ −μ I for every symmetric S in the interval matrix `s`, or `None`: the
/// midpoint S_c, a rigorous entrywise radius R and its diagonal Collatz–Wielandt bound
/// S ≼ S_c + diag(d) ([`radius_diagonal`]); then −S_c − diag(d) − μ I ≻ 0 proved by interval Cholesky
/// on the thin matrix.
pub fn negative_definite_margin(s: &IntervalMatrix) -> Option<f64> {
    let (mid, r) = midpoint_and_radius(s);
    if r.iter().chain(mid.iter()).any(|x| !x.is_finite()) {
        return None;
    }
    let d = radius_diagonal(&r, &perron_vector(&r));
    if d.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let upper = mid + Mat::from_diagonal(&nalgebra::SVector::from(d));
    let est = -SymmetricEigen::new(upper).eigenvalues.max();
    if !(est > 0.0) {
        return None;
    }
    for frac in [0.9, 0.5, 0.1] {
        let mu = est * frac;
        let a: IntervalMatrix = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let v = -point(mid[(i, j)]);
                if i == j {
                    v - point(d[i]) - point(mu)
                } else {
                    v
                }
            })
        });
        if interval_cholesky_pd(&a) {
            return Some(mu);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use model::interval::interval;
    use rand::{Rng, SeedableRng};

    #[test]
    fn the_diagonal_radius_bounds_every_quadratic_form_of_the_radius_class() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for _ in 0..50 {
            let r = Mat::from_fn(|_, _| rng.random_range(0.0..1.0));
            let r = (r + r.transpose()) * 0.5;
            let d = radius_diagonal(&r, &perron_vector(&r));
            let rho = SymmetricEigen::new(r).eigenvalues.max();
            assert!(
                d.iter().all(|x| *x >= rho * (1.0 - 1e-9)),
                "{d:?} vs ρ {rho}"
            );
            assert!(
                d.iter().all(|x| *x <= r.norm() * (1.0 + 1e-9)),
                "{d:?} vs ‖R‖_F"
            );
            for _ in 0..20 {
                let e = Mat::from_fn(|i, j| r[(i, j)] * rng.random_range(-1.0..1.0));
                let e = Mat::from_fn(|i, j| if i <= j { e[(i, j)] } else { e[(j, i)] });
                let x = nalgebra::SVector::<f64, 12>::from_fn(|_, _| rng.random_range(-1.0..1.0));
                let bound: f64 = (0..12).map(|i| d[i] * x[i] * x[i]).sum();
                assert!(x.dot(&(e * x)) <= bound + 1e-12);
            }
        }
    }

    #[test]
    fn negative_definiteness_is_proved_only_when_true() {
        let mut s: IntervalMatrix = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let c = if i == j { -1.0 } else { 0.0 };
                interval(c - 0.01, c + 0.01).unwrap()
            })
        });
        let mu = negative_definite_margin(&s).expect("−I ± 0.01 is negative definite");
        assert!(mu > 0.5 && mu < 1.0);
        // Negative control: one diagonal entry reaching above 0.
        s[4][4] = interval(-0.5, 0.2).unwrap();
        assert!(negative_definite_margin(&s).is_none());
        // And a positive eigenvalue hidden off the diagonal: [[−1, 2], [2, −1]] has eigenvalue 1.
        let mut s2 = s;
        s2[4][4] = interval(-1.0, -1.0).unwrap();
        s2[0][1] = interval(2.0, 2.0).unwrap();
        s2[1][0] = interval(2.0, 2.0).unwrap();
        assert!(negative_definite_margin(&s2).is_none());
    }

    /// Margins at rounding level: the margin returned is one the interval Cholesky of
    /// −S_c − diag(d) − μI proves (the proof the doc states), not the f64 eigenvalue estimate's
    /// fraction alone. The 2 × 2 block [[−1, 1 − δ ± ρ], [·, −1]] (the rest −I) has the true margin
    /// δ − ρ = gap; at gap ≲ 10⁻¹⁵ the first fraction (0.9) of the estimate does not prove and a
    /// smaller one is returned.
    #[test]
    fn a_margin_at_rounding_level_is_one_the_interval_cholesky_proves() {
        for (rho, gap) in [
            (0.1, 1e-13),
            (0.1, 1e-15),
            (0.1, 3e-16),
            (0.4, 1e-15),
            (0.4, 3e-16),
        ] {
            let delta: f64 = rho + gap;
            let s: IntervalMatrix = std::array::from_fn(|i| {
                std::array::from_fn(|j| match (i, j) {
                    (0, 1) | (1, 0) => interval(1.0 - delta - rho, 1.0 - delta + rho).unwrap(),
                    _ if i == j => point(-1.0),
                    _ => point(0.0),
                })
            });
            let mu = negative_definite_margin(&s).expect("a margin");
            assert!(mu > 0.0 && mu <= 1.01 * gap, "ρ {rho}, gap {gap}: μ {mu}");
            let (mid, r) = midpoint_and_radius(&s);
            let d = radius_diagonal(&r, &perron_vector(&r));
            let proof: IntervalMatrix = std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    let v = -point(mid[(i, j)]);
                    if i == j {
                        v - point(d[i]) - point(mu)
                    } else {
                        v
                    }
                })
            });
            assert!(
                interval_cholesky_pd(&proof),
                "ρ {rho}, gap {gap}: μ {mu} not proved"
            );
        }
    }
}
