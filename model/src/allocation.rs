//! Control allocation (2.9)–(2.18): the force and moment input matrices F1, F2 and F = [F1; F2].
//!
//! ᴮf_c = F1 u and ᴮτ_c = F2 u (2.13) with u = [w_1² … w_n²]ᵀ. Computed once per platform; the
//! analysis (Ch. 3–4) works on the dynamic matrices, the hot path on padded static copies.

use nalgebra::{DMatrix, DVector, Vector3};

use crate::platform::Platform;
use crate::so3::skew;

/// Singular values below `RANK_RTOL × σ_max` count as zero in rank decisions and pseudo-inverses.
pub const RANK_RTOL: f64 = 1e-9;

/// F1, F2, F and F2† of one platform.
#[derive(Clone, Debug, PartialEq)]
pub struct Allocation {
    /// (2.14), (2.15): F1 = [μ_{1,1} … μ_{1,n}], μ_{1,i} = c_{f_i} ᴮR_{P_i} e3.
    pub f1: DMatrix<f64>,
    /// (2.16), (2.17): F2 = [ν_{2,1} … ν_{2,n}], ν_{2,i} = (c_{f_i} S(ᴮp_i) − k_i c⁺_{τ_i} I₃) ᴮR_{P_i} e3.
    pub f2: DMatrix<f64>,
    /// (5.14): F2†, the Moore–Penrose pseudo-inverse of F2, by SVD with tolerance [`RANK_RTOL`].
    pub f2_pinv: DMatrix<f64>,
}

/// (2.15): μ_{1,i} = c_{f_i} ᴮz_{P_i}, the force column of rotor i.
pub fn force_column(cf: f64, axis: &Vector3<f64>) -> Vector3<f64> {
    axis * cf
}

/// (2.17): ν_{2,i}, thrust moment p_i × f_i (2.8) plus drag moment −k_i c⁺_τ z_{P_i} (2.7).
pub fn moment_column(
    cf: f64,
    ctau: f64,
    k: f64,
    position: &Vector3<f64>,
    axis: &Vector3<f64>,
) -> Vector3<f64> {
    (skew(position) * cf - nalgebra::Matrix3::identity() * (k * ctau)) * axis
}

impl Allocation {
    /// (2.14)–(2.17), (5.14): F1, F2 and F2† of `platform`.
    pub fn new(platform: &Platform) -> Self {
        let n = platform.n();
        let mut f1 = DMatrix::zeros(3, n);
        let mut f2 = DMatrix::zeros(3, n);
        for (i, r) in platform.rotors.iter().enumerate() {
            let axis = r.axis();
            f1.set_column(i, &force_column(r.thrust_coefficient, &axis));
            f2.set_column(
                i,
                &moment_column(
                    r.thrust_coefficient,
                    r.drag_coefficient,
                    f64::from(r.direction),
                    &r.position(),
                    &axis,
                ),
            );
        }
        let f2_pinv = pseudo_inverse(&f2);
        Allocation { f1, f2, f2_pinv }
    }

    /// (2.18): F = [F1; F2], 6 × n.
    pub fn f(&self) -> DMatrix<f64> {
        let n = self.f1.ncols();
        let mut f = DMatrix::zeros(6, n);
        f.view_mut((0, 0), (3, n)).copy_from(&self.f1);
        f.view_mut((3, 0), (3, n)).copy_from(&self.f2);
        f
    }

    /// Number of rotors n.
    pub fn n(&self) -> usize {
        self.f1.ncols()
    }

    /// dim ker F2 = n − rank F2 (4.6): 1 on the thesis quadrotor, ≥ 2 on a hexa- or octorotor, where b̂
    /// and d* are no longer unique up to sign (see `HoverDirection::preferential`).
    pub fn kernel_dim(&self) -> usize {
        self.n() - rank(&self.f2)
    }

    /// (2.13): the control force ᴮf_c = F1 u and moment ᴮτ_c = F2 u for input `u`.
    pub fn wrench(&self, u: &DVector<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let f = &self.f1 * u;
        let t = &self.f2 * u;
        (
            Vector3::new(f[0], f[1], f[2]),
            Vector3::new(t[0], t[1], t[2]),
        )
    }
}

/// The most QR sweeps the SVD may take. nalgebra's `svd` iterates until convergence with no bound;
/// on entries near 1e160 its squares overflow and it never converges (issue 18: `classify` hung).
/// Every matrix here is at most 6 × 12: a few dozen sweeps suffice when the iteration converges at all.
pub const SVD_MAX_ITERATIONS: usize = 10_000;

/// The convergence tolerance of nalgebra's own `svd` (5 ε), kept so results are those of `svd`.
const SVD_EPS: f64 = 5.0 * f64::EPSILON;

/// The power of two nearest the largest absolute entry when it is outside [1e-100, 1e100], the scale
/// the SVD works at (1 otherwise, and for a zero or non-finite matrix). A power of two, so that dividing by it is exact: on ordinary matrices the
/// scaled SVD gives bit for bit the unscaled one.
fn entry_scale(m: &DMatrix<f64>) -> f64 {
    let s = m.amax();
    // Ordinary matrices are left as they are (the audit's residuals stay those of the unscaled SVD).
    if s.is_finite() && s > 0.0 && !(1e-100..=1e100).contains(&s) {
        2f64.powi((s.log2().round() as i32).clamp(-1000, 1000))
    } else {
        1.0
    }
}

/// The singular values of M, computed on M / max|m_ij| (rounded to a power of two; singular values are
/// homogeneous, and the scaled matrix has entries of order 1, where the SVD neither overflows nor underflows) with at most
/// [`SVD_MAX_ITERATIONS`] sweeps; None if it does not converge (or M is not finite).
pub fn try_singular_values(m: &DMatrix<f64>) -> Option<Vec<f64>> {
    if m.is_empty() {
        return Some(Vec::new());
    }
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    let scale = entry_scale(m);
    let svd = (m / scale).try_svd(false, false, SVD_EPS, SVD_MAX_ITERATIONS)?;
    let mut s: Vec<f64> = svd.singular_values.iter().map(|x| x * scale).collect();
    s.sort_by(|a, b| b.total_cmp(a));
    Some(s)
}

/// Singular values in decreasing order. Always finishes: if the bounded SVD does not converge, the
/// square roots of the eigenvalues of the (scaled) Gram matrix M Mᵀ are used instead — the symmetric
/// eigensolver of nalgebra is also bounded here.
pub fn singular_values(m: &DMatrix<f64>) -> Vec<f64> {
    if let Some(s) = try_singular_values(m) {
        return s;
    }
    let scale = entry_scale(m);
    let a = m.map(|x| if x.is_finite() { x / scale } else { 0.0 });
    let (small, gram) = if a.nrows() <= a.ncols() {
        (a.nrows(), &a * a.transpose())
    } else {
        (a.ncols(), a.transpose() * &a)
    };
    let eig = nalgebra::SymmetricEigen::try_new(gram, f64::EPSILON, SVD_MAX_ITERATIONS);
    let mut s: Vec<f64> = match eig {
        Some(e) => e
            .eigenvalues
            .iter()
            .map(|l| l.max(0.0).sqrt() * scale)
            .collect(),
        None => vec![0.0; small],
    };
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

/// Numerical rank with the scale-aware tolerance [`RANK_RTOL`] × σ_max.
pub fn rank(m: &DMatrix<f64>) -> usize {
    let s = singular_values(m);
    let tol = s.first().copied().unwrap_or(0.0) * RANK_RTOL;
    s.iter().filter(|&&x| x > tol).count()
}

/// Moore–Penrose pseudo-inverse with the scale-aware tolerance, computed on M / max|m_ij| with a
/// bounded SVD ((cM)† = M†/c); the zero matrix (the pseudo-inverse of nothing) if it does not converge.
pub fn pseudo_inverse(m: &DMatrix<f64>) -> DMatrix<f64> {
    let zero = DMatrix::zeros(m.ncols(), m.nrows());
    if m.is_empty() || !m.iter().all(|x| x.is_finite()) {
        return zero;
    }
    let scale = entry_scale(m);
    let a = m / scale;
    // Unordered, as nalgebra's own `pseudo_inverse` (the same sums in the same order).
    let Some(svd) = nalgebra::SVD::try_new_unordered(a, true, true, SVD_EPS, SVD_MAX_ITERATIONS)
    else {
        return zero;
    };
    let smax = svd.singular_values.max();
    let tol = (smax * RANK_RTOL).max(f64::MIN_POSITIVE);
    svd.pseudo_inverse(tol).map_or(zero, |p| p / scale)
}

/// An orthonormal basis (as columns) of the row space Im(Mᵀ) ⊂ ℝⁿ.
pub fn row_space_basis(m: &DMatrix<f64>) -> DMatrix<f64> {
    range_basis(&m.transpose(), rank(m))
}

/// An orthonormal basis of Im(M) of dimension `r` (the numerical rank, decided from the singular values):
/// the eigenvectors of the r largest eigenvalues of M Mᵀ. Why not the SVD's U or V: nalgebra's SVD can
/// return wrong singular vectors for rank-deficient matrices (dimforge/nalgebra#1172; seen here with a
/// recomposition error of 1e-3 on a 3 × 3 F1 B2), while its symmetric eigensolver is reliable.
pub fn range_basis(m: &DMatrix<f64>, r: usize) -> DMatrix<f64> {
    let rows = m.nrows();
    if r == 0 || rows == 0 {
        return DMatrix::zeros(rows, 0);
    }
    // Scaled (the basis does not depend on the scale) and bounded, like the SVD above.
    let a = m / entry_scale(m);
    let Some(eig) =
        nalgebra::SymmetricEigen::try_new(&a * a.transpose(), f64::EPSILON, SVD_MAX_ITERATIONS)
    else {
        return DMatrix::zeros(rows, 0);
    };
    let mut idx: Vec<usize> = (0..rows).collect();
    idx.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let mut basis = DMatrix::zeros(rows, r.min(rows));
    for (k, &i) in idx.iter().take(r.min(rows)).enumerate() {
        let mut v = eig.eigenvectors.column(i).into_owned();
        // A deterministic sign: the largest-magnitude entry positive.
        let imax = v.iamax();
        if v[imax] < 0.0 {
            v = -v;
        }
        basis.set_column(k, &v);
    }
    basis
}

/// An orthonormal basis of ker M = Im(Mᵀ)^⊥, completing [`row_space_basis`] by Gram–Schmidt against
/// the canonical basis (the thin SVD of a wide matrix does not return the kernel directly).
pub fn kernel_basis(m: &DMatrix<f64>) -> DMatrix<f64> {
    orthonormal_complement(&row_space_basis(m))
}

/// An orthonormal basis of the orthogonal complement of the span of the orthonormal columns `q`.
pub fn orthonormal_complement(q: &DMatrix<f64>) -> DMatrix<f64> {
    let n = q.nrows();
    let mut cols: Vec<DVector<f64>> = q.column_iter().map(|c| c.into_owned()).collect();
    let start = cols.len();
    for i in 0..n {
        let mut v = DVector::zeros(n);
        v[i] = 1.0;
        for _ in 0..2 {
            // Two passes of classical Gram–Schmidt are as accurate as modified Gram–Schmidt here.
            for c in &cols {
                let d = c.dot(&v);
                v -= c * d;
            }
        }
        let norm = v.norm();
        if norm > 1e-8 {
            cols.push(v / norm);
        }
        if cols.len() == n {
            break;
        }
    }
    let k = cols.len() - start;
    DMatrix::from_fn(n, k, |r, c| cols[start + c][r])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::platform::{Layout, Platform};
    use approx::assert_relative_eq;
    use nalgebra::Matrix3;

    /// (2.13): the wrench of u is Σ u_i (ν_{1,i}, ν_{2,i}), column by column.
    #[test]
    fn wrench_is_the_input_weighted_sum_of_columns() {
        let a = Allocation::new(&Platform::thesis_quadrotor());
        let u = DVector::from_vec(vec![1.0, 2.0, 3.0, 4.0]);
        let (f, t) = a.wrench(&u);
        let (mut f_sum, mut t_sum) = (Vector3::zeros(), Vector3::zeros());
        for i in 0..4 {
            f_sum += a.f1.column(i) * u[i];
            t_sum += a.f2.column(i) * u[i];
        }
        assert_relative_eq!(f, f_sum, epsilon = 1e-15);
        assert_relative_eq!(t, t_sum, epsilon = 1e-15);
        assert!((f - t).norm() > 1e-3, "force and moment are different rows");
    }

    /// (7.3) as printed, rows F1 then F2.
    const PRINTED_7_3: [[f64; 4]; 6] = [
        [0.0042, -0.0052, -0.0042, 0.0052],
        [-0.0052, -0.0042, 0.0052, 0.0042],
        [0.0074, 0.0074, 0.0074, 0.0074],
        [-0.0008, 0.0029, 0.0008, -0.0029],
        [-0.0029, -0.0008, 0.0029, 0.0008],
        [-0.0042, 0.0042, -0.0042, 0.0042],
    ];

    #[test]
    fn thesis_platform_reproduces_7_3_to_four_decimals() {
        let f = Allocation::new(&Platform::thesis_quadrotor()).f();
        for r in 0..6 {
            for c in 0..4 {
                let rounded = (f[(r, c)] * 1e4).round() / 1e4;
                assert_eq!(
                    rounded,
                    PRINTED_7_3[r][c],
                    "entry ({r},{c}) = {}",
                    f[(r, c)]
                );
            }
        }
    }

    #[test]
    fn wrong_direction_does_not_reproduce_7_3() {
        // Negative control: k_1 = −1 must break the match, so the test above has teeth.
        let mut p = Platform::thesis_quadrotor();
        p.rotors[0].direction = -1;
        let f = Allocation::new(&p).f();
        let rounded = (f[(3, 0)] * 1e4).round() / 1e4;
        assert_ne!(rounded, PRINTED_7_3[3][0]);
    }

    fn tilted_quadrotor(alpha_deg: f64) -> Platform {
        let layout = Layout {
            n: 4,
            arm_length: 0.5,
            phi_deg: 0.0,
            alpha_deg,
            beta_deg: 0.0,
            thrust_coefficient: 0.01,
            drag_coefficient: 0.002,
            directions: None,
            thrust_min: 0.0,
            thrust_max: f64::INFINITY,
        };
        Platform::from_layout("tq", 1.0, Matrix3::identity(), 9.81, &layout).unwrap()
    }

    /// (3.12) as printed, for a given α.
    fn printed_3_12(cf: f64, a: f64) -> DMatrix<f64> {
        let (s, c) = a.sin_cos();
        DMatrix::from_row_slice(3, 4, &[0.0, s, 0.0, -s, s, 0.0, -s, 0.0, c, c, c, c]) * cf
    }

    /// (3.13) as printed, r = l c_f / c_τ.
    fn printed_3_13(ct: f64, r: f64, a: f64) -> DMatrix<f64> {
        let (s, c) = a.sin_cos();
        let (p, q) = (s + r * c, -c + r * s);
        DMatrix::from_row_slice(3, 4, &[0.0, p, 0.0, -p, -p, 0.0, p, 0.0, q, -q, q, -q]) * ct
    }

    #[test]
    fn closed_forms_3_12_3_13_hold_with_the_tilt_sign_flipped() {
        // The general construction (2.4) with α_i = (−1)^(i−1) α reproduces (3.12)–(3.13) printed for −α:
        // the thesis's Sec. 3.2 uses the opposite sign convention for the tilt (reported by the audit).
        for k in -8..=8 {
            let a = f64::from(k) * 10.0;
            let al = Allocation::new(&tilted_quadrotor(a));
            let r = 0.5 * 0.01 / 0.002;
            assert_relative_eq!(al.f1, printed_3_12(0.01, -a.to_radians()), epsilon = 1e-15);
            assert_relative_eq!(
                al.f2,
                printed_3_13(0.002, r, -a.to_radians()),
                epsilon = 1e-15
            );
            if k != 0 {
                assert!(
                    (&al.f1 - printed_3_12(0.01, a.to_radians())).norm() > 1e-6,
                    "same sign must not match"
                );
            }
        }
    }

    #[test]
    fn collinear_multirotor_gives_3_9_3_10() {
        let layout = Layout {
            alpha_deg: 0.0,
            ..Layout {
                n: 6,
                arm_length: 0.4,
                phi_deg: 0.0,
                alpha_deg: 0.0,
                beta_deg: 0.0,
                thrust_coefficient: 0.02,
                drag_coefficient: 0.003,
                directions: None,
                thrust_min: 0.0,
                thrust_max: f64::INFINITY,
            }
        };
        let p = Platform::from_layout("hex", 2.0, Matrix3::identity(), 9.81, &layout).unwrap();
        let al = Allocation::new(&p);
        for (i, r) in p.rotors.iter().enumerate() {
            let z = Vector3::z();
            assert_relative_eq!(
                al.f1.column(i).into_owned(),
                DVector::from_column_slice((z * 0.02).as_slice()),
                epsilon = 1e-15
            );
            // (3.10): c_f r_i × z_P plus a drag column along z_P (sign −k_i; (3.10) folds k_i into c_τ_i).
            let expected = r.position().cross(&z) * 0.02 - z * (f64::from(r.direction) * 0.003);
            assert_relative_eq!(
                al.f2.column(i).into_owned(),
                DVector::from_column_slice(expected.as_slice()),
                epsilon = 1e-15
            );
        }
        assert_eq!(rank(&al.f1), 1);
        assert_eq!(rank(&al.f2), 3);
    }

    #[test]
    fn range_basis_is_right_on_rank_deficient_matrices() {
        // Rank-1 and rank-2 3 × 3 matrices (the kind on which SVD singular vectors can go wrong).
        let a = DVector::from_vec(vec![0.3, -0.2, 0.9]);
        let b = DVector::from_vec(vec![0.1, 0.7, 0.2]);
        for m in [
            &a * a.transpose(),
            &a * a.transpose() * 2.0 + &b * b.transpose(),
        ] {
            let r = rank(&m);
            let q = range_basis(&m, r);
            assert_relative_eq!(q.transpose() * &q, DMatrix::identity(r, r), epsilon = 1e-12);
            // Every column of m lies in span(q).
            let residual = &m - &q * (q.transpose() * &m);
            assert!(residual.norm() < 1e-12 * m.norm(), "{residual}");
        }
    }

    #[test]
    fn kernel_and_row_space_are_orthonormal_complements() {
        let al = Allocation::new(&Platform::thesis_quadrotor());
        let a2 = row_space_basis(&al.f2);
        let b2 = kernel_basis(&al.f2);
        assert_eq!((a2.ncols(), b2.ncols()), (3, 1));
        assert_relative_eq!(&al.f2 * &b2, DMatrix::zeros(3, 1), epsilon = 1e-15);
        assert_relative_eq!(a2.transpose() * &b2, DMatrix::zeros(3, 1), epsilon = 1e-14);
        assert_relative_eq!(
            b2.transpose() * &b2,
            DMatrix::identity(1, 1),
            epsilon = 1e-14
        );
        // (7.4): ker F2 is spanned by ½[1 1 1 1].
        assert_relative_eq!(b2[0].abs(), 0.5, epsilon = 1e-12);
        assert_relative_eq!(
            &al.f2 * &al.f2_pinv,
            DMatrix::identity(3, 3),
            epsilon = 1e-12
        );
    }

    /// Every m × n matrix has min(m, n) singular values, also where the SVD is refused (a non-finite
    /// entry: the fallback reads it as 0 and takes the eigenvalues of the smaller Gram matrix).
    #[test]
    fn singular_values_are_min_m_n_even_on_the_fallback_path() {
        let m = DMatrix::from_row_slice(2, 3, &[3.0, 0.0, f64::NAN, 0.0, 2.0, 0.0]);
        assert!(try_singular_values(&m).is_none());
        for a in [m.clone(), m.transpose()] {
            let s = singular_values(&a);
            assert_eq!(s.len(), 2, "{s:?}");
            assert_relative_eq!(s[0], 3.0, epsilon = 1e-12);
            assert_relative_eq!(s[1], 2.0, epsilon = 1e-12);
        }
    }

    /// The fallback path at a tiny scale: a 1e-120 matrix with a non-finite entry (the SVD refused;
    /// the Gram matrix's 1e-240 entries are still normal numbers) has singular values 3e-120 and
    /// 2e-120. (Its entry scale is 1: the largest |entry| of a matrix with a NaN is not finite.)
    #[test]
    fn fallback_singular_values_are_at_the_matrix_scale() {
        let m = DMatrix::from_row_slice(2, 3, &[3e-120, 0.0, f64::NAN, 0.0, 2e-120, 0.0]);
        let s = singular_values(&m);
        assert!(
            (s[0] / 3e-120 - 1.0).abs() < 1e-12 && (s[1] / 2e-120 - 1.0).abs() < 1e-12,
            "{s:?}"
        );
    }

    /// The pseudo-inverse of nothing (an empty or non-finite matrix) is the zero matrix of the
    /// transposed shape, as documented.
    #[test]
    fn pseudo_inverse_of_an_empty_or_non_finite_matrix_is_zero() {
        let empty = DMatrix::<f64>::zeros(0, 3);
        assert_eq!(pseudo_inverse(&empty).shape(), (3, 0));
        let nan = DMatrix::from_row_slice(2, 2, &[1.0, f64::NAN, 0.0, 1.0]);
        assert_eq!(pseudo_inverse(&nan), DMatrix::zeros(2, 2));
    }

    /// Im(cM) = Im(M) for c ≠ 0: the basis is the same at c = 10^±200, where M Mᵀ itself would
    /// overflow or underflow without the entry scaling.
    #[test]
    fn range_basis_does_not_depend_on_the_scale() {
        let a = DVector::from_vec(vec![0.3, -0.2, 0.9]);
        let m = &a * a.transpose();
        let unit = a.normalize();
        for c in [1e-200, 1.0, 1e200] {
            let q = range_basis(&(&m * c), 1);
            assert_eq!(q.shape(), (3, 1), "c = {c:e}");
            let v = q.column(0).into_owned();
            assert!(v.dot(&unit).abs() > 1.0 - 1e-12, "c = {c:e}: {v}");
        }
    }

    /// The basis's sign is deterministic: in every column the entry of largest magnitude is positive
    /// (so reports and snapshots do not flip with the eigensolver's choice of ±v).
    #[test]
    fn range_basis_columns_have_a_positive_largest_entry() {
        let m = DMatrix::from_row_slice(
            3,
            4,
            &[
                -1.0, 0.2, 0.0, 0.3, 0.1, -2.0, 0.4, 0.0, 0.0, 0.3, -0.5, 1.5,
            ],
        );
        for sign in [1.0, -1.0] {
            let q = range_basis(&(&m * sign), 3);
            for k in 0..3 {
                let v = q.column(k);
                assert!(v[v.iamax()] > 0.0, "sign {sign}, column {k}: {v}");
            }
        }
    }
}
