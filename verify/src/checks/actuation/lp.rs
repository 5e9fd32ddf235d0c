//! Independent linear programs for (4.2)–(4.5): formulated apart from the model's (only the
//! LP form is shared), each solution re-verified as a certificate before it is believed.

use super::*;

// ---------------------------------------------------------------------------------------------
// Independent linear programs (certificates re-verified)
// ---------------------------------------------------------------------------------------------

pub(super) const CERT_TOL: f64 = 1e-7;

/// An orthonormal basis (rows) of Im(F2ᵀ), scaled: the independent equality rows of F2 u = 0.
pub(super) fn row_space(f2: &DMatrix<f64>) -> DMatrix<f64> {
    let svd = f2.clone().svd(false, true);
    let vt = svd.v_t.expect("Vᵀ");
    let s = svd.singular_values.max();
    let rows: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] > 1e-9 * s)
        .collect();
    DMatrix::from_fn(rows.len(), f2.ncols(), |i, j| vt[(rows[i], j)])
}

/// A u ≥ 0 with F2 u = τ, or None; the solution is verified (‖F2u − τ‖ ≤ 1e-7 σ_max(F2)‖u‖ + 1e-7‖τ‖).
pub(super) fn realise_moment(f2: &DMatrix<f64>, tau: &Vector3<f64>) -> Option<DVector<f64>> {
    let n = f2.ncols();
    let s = f2.singular_values().max();
    let mut lp = LinearProgram::new(n);
    // Minimise Σu (keeps the LP bounded); variables x = σ_max u.
    lp.objective = vec![-1.0; n];
    for r in 0..3 {
        lp.equal(f2.row(r).iter().map(|v| v / s).collect(), tau[r]);
    }
    for i in 0..n {
        let mut row = vec![0.0; n];
        row[i] = 1.0;
        lp.at_least(row, 0.0);
    }
    let LpOutcome::Optimal { x, .. } = lp.maximise() else {
        return None;
    };
    let u = DVector::from_vec(x).map(|v| v.max(0.0) / s);
    let res = (f2 * &u - DVector::from_column_slice(tau.as_slice())).norm();
    (res <= CERT_TOL * (s * u.norm() + tau.norm())).then_some(u)
}

/// (4.2) decided independently: each of ±e_j is realised by a verified u ≥ 0 (then every τ is, as the
/// conic combination Σ|τ_j| u_{sign(τ_j) e_j}). Returns the six solutions, or the first failing moment.
pub(super) fn any_moment(f2: &DMatrix<f64>) -> Result<Vec<DVector<f64>>, Vector3<f64>> {
    let mut sols = Vec::new();
    for j in 0..3 {
        for sign in [1.0, -1.0] {
            let mut tau = Vector3::zeros();
            tau[j] = sign;
            match realise_moment(f2, &tau) {
                Some(u) => sols.push(u),
                None => return Err(tau),
            }
        }
    }
    Ok(sols)
}

/// The u ≥ 0 realising τ from the six solutions of [`any_moment`].
pub(super) fn conic_combination(sols: &[DVector<f64>], tau: &Vector3<f64>) -> DVector<f64> {
    let mut u = DVector::zeros(sols[0].len());
    for j in 0..3 {
        let k = 2 * j + usize::from(tau[j] < 0.0);
        u += &sols[k] * tau[j].abs();
    }
    u
}

/// (4.3) decided with its own basis and certificate (only the LP's form is shared with `model`):
/// max t s.t. Q u = 0 (Q: orthonormal rows of Im F2ᵀ), Σu = 1, u ≥ t.
/// Returns (t*, u) with u verified strictly positive and in ker F2 when t* > 0.
pub(super) fn positive_kernel(f2: &DMatrix<f64>) -> Option<(f64, DVector<f64>)> {
    let n = f2.ncols();
    let q = row_space(f2);
    let lp =
        LinearProgram::largest_smallest_entry(n, q.row_iter().map(|r| r.iter().copied().collect()));
    let LpOutcome::Optimal { x, value } = lp.maximise() else {
        return None;
    };
    // Project exactly onto ker F2 before judging the sign.
    let u = kernel_projector(f2) * DVector::from_column_slice(&x[..n]);
    Some((value, u))
}

pub(super) fn positive_kernel_holds(f2: &DMatrix<f64>) -> bool {
    positive_kernel(f2).is_some_and(|(t, u)| t > CERT_TOL && u.min() > 0.0)
}

/// (4.5) decided independently: the best of max ±e_jᵀF1u/σ_max(F1) over u ≥ 0, F2 u = 0, Σu = 1,
/// with the maximiser (verified: u ≥ 0 up to rounding, ‖F2 u‖ small, F1 u ≠ 0).
pub(super) fn kernel_thrust(f1: &DMatrix<f64>, f2: &DMatrix<f64>) -> Option<(f64, DVector<f64>)> {
    let n = f1.ncols();
    let s1 = f1.singular_values().max();
    let q = row_space(f2);
    let mut best: Option<(f64, DVector<f64>)> = None;
    for j in 0..3 {
        for sign in [1.0, -1.0] {
            let mut lp = LinearProgram::new(n);
            lp.objective = f1.row(j).iter().map(|v| sign * v / s1).collect();
            for r in 0..q.nrows() {
                lp.equal(q.row(r).iter().copied().collect(), 0.0);
            }
            lp.equal(vec![1.0; n], 1.0);
            for i in 0..n {
                let mut row = vec![0.0; n];
                row[i] = 1.0;
                lp.at_least(row, 0.0);
            }
            match lp.maximise() {
                LpOutcome::Optimal { x, value } => {
                    if best.as_ref().is_none_or(|(b, _)| value > *b) {
                        best = Some((value, DVector::from_vec(x)));
                    }
                }
                _ => return best.filter(|_| false),
            }
        }
    }
    best
}

/// (4.5) holds, with a verified certificate u ≥ 0, F2 u = 0, F1 u ≠ 0.
pub(super) fn kernel_thrust_certificate(
    f1: &DMatrix<f64>,
    f2: &DMatrix<f64>,
) -> Option<DVector<f64>> {
    let (value, u) = kernel_thrust(f1, f2)?;
    if value <= CERT_TOL {
        return None;
    }
    // Interior-point solutions sit at vertices only to ~1e-8: project onto ker F2, clip negatives of at
    // most 1e-6·max|u| to zero, and require the clipped point to stay in ker F2 to 1e-6 (relative).
    let u = kernel_projector(f2) * u;
    let big = u.amax();
    if u.min() < -1e-6 * big {
        return None;
    }
    let u = u.map(|x| x.max(0.0));
    let s1 = f1.singular_values().max();
    let ok =
        (f2 * &u).norm() <= 1e-6 * f2.norm() * u.norm() && (f1 * &u).norm() > 1e-6 * s1 * u.norm();
    ok.then_some(u)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (4.5)'s kernel: the equality rows of F2 u = 0 are Im(F2ᵀ) whatever the units of F2 — a
    /// rank-2 F2 gives 2 rows at every scale, spanning the same space (the rank threshold is
    /// relative to σ_max, so rounding at 1e8 is not a third row and 1e-8 is not rank 0).
    #[test]
    fn row_space_does_not_depend_on_the_scale() {
        // Row 3 = row 1 + row 2: rank 2.
        let f2 = DMatrix::from_row_slice(
            3,
            4,
            &[
                1.0, -1.0, 0.5, 0.0, 0.0, 1.0, -1.0, 2.0, 1.0, 0.0, -0.5, 2.0,
            ],
        );
        let q1 = row_space(&f2);
        assert_eq!(q1.nrows(), 2);
        let proj = |q: &DMatrix<f64>| q.transpose() * q;
        for c in [1e-8, 1e8] {
            let q = row_space(&(&f2 * c));
            assert_eq!(q.nrows(), 2, "scale {c:e}");
            assert!((proj(&q) - proj(&q1)).norm() < 1e-9, "scale {c:e}");
        }
    }
}
