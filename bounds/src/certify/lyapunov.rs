//! Certified local exponential stability at hover.
//!
//! The Jacobian at hover is enclosed by interval dual numbers; P solves AᵀP + PA = −Q (f64, for the
//! midpoint A) and is factored P ≈ L Lᵀ (Cholesky, f64). The certified Lyapunov matrix is
//! P_V = L Lᵀ *exactly* (a lower-triangular L with positive diagonal: P_V ≻ 0 by construction, checked
//! exactly). AᵀP_V + P_V A ≺ 0 for every A in the enclosure is, by the congruence with L⁻¹, the same as
//! N + Nᵀ ≺ 0 for the whitened Jacobian N = Lᵀ A L⁻ᵀ = Dh(0), which is proved with a margin by
//! [`negative_definite_margin`].
//!
//! *At which point.* On the f64 data x = 0 is an equilibrium only up to rounding; the exact zero x* of
//! the chart field is enclosed first (Krawczyk, [`crate::certified::equilibrium`]: it exists and is
//! unique in a box X* of half-width ≈ 1e-13), and the Jacobian is enclosed over all of X*, so the proof
//! holds at x* itself: "LES at hover" is a statement about the exact equilibrium.

use model::chart::{ChartLoop, IntervalMatrix};
use nalgebra::{DMatrix, DVector};

use super::imat::{Mat, negative_definite_margin};
use super::whitened::Whitened;
use crate::certified::equilibrium::{EquilibriumBox, enclose_equilibrium};

/// The outcome of the LES step.
#[derive(Clone, Debug)]
pub struct LocalStability {
    /// The proved enclosure X* of the exact equilibrium x* (Krawczyk).
    pub equilibrium: EquilibriumBox,
    /// The enclosure of the Jacobian over X* (chart coordinates): it holds the Jacobian at x*.
    pub jacobian: IntervalMatrix,
    /// Q of the Lyapunov equation.
    pub q: Mat,
    /// α of the shifted Lyapunov equation.
    pub alpha: f64,
    /// The Cholesky factor L (lower triangular) of the Lyapunov solution; P_V = L Lᵀ.
    pub l: Mat,
    /// A proven μ > 0 with N + Nᵀ ≼ −μ I on the enclosure of the whitened Jacobian N over X*.
    pub margin: f64,
}

impl LocalStability {
    /// P_V = L Lᵀ in f64 (for reports; the exact matrix is L Lᵀ of the stored L).
    pub fn p(&self) -> Mat {
        self.l * self.l.transpose()
    }
}

/// Why no LES certificate exists.
#[derive(Clone, Debug, PartialEq)]
pub enum LesFailure {
    /// The interval evaluation at hover recorded an event.
    Evaluation(String),
    /// No Krawczyk box proves an exact equilibrium near x = 0.
    NoEquilibrium,
    /// The Lyapunov equation has no finite solution for the midpoint Jacobian.
    NoSolution,
    /// The Lyapunov solution is not positive definite (the Jacobian is not Hurwitz).
    NotPositive,
    /// AᵀP + PA ≺ 0 could not be proved for the whole enclosure.
    NotDecreasing,
}

impl std::fmt::Display for LesFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LesFailure::Evaluation(e) => write!(f, "the interval evaluation at hover failed: {e}"),
            LesFailure::NoEquilibrium => write!(
                f,
                "no Krawczyk box proves an exact equilibrium of the closed loop near hover"
            ),
            LesFailure::NoSolution => write!(f, "AᵀP + PA = −Q has no finite solution"),
            LesFailure::NotPositive => {
                write!(
                    f,
                    "the solution P of AᵀP + PA = −Q is not positive definite (A is not Hurwitz)"
                )
            }
            LesFailure::NotDecreasing => {
                write!(f, "AᵀP + PA ≺ 0 is not proved on the Jacobian's enclosure")
            }
        }
    }
}

/// Solves AᵀP + PA = −Q by the Kronecker form (I ⊗ Aᵀ + Aᵀ ⊗ I) vec P = −vec Q; symmetrised.
pub fn solve_lyapunov(a: &Mat, q: &Mat) -> Option<Mat> {
    let n = 12;
    let mut k = DMatrix::<f64>::zeros(n * n, n * n);
    // vec is column-major: index(i, j) = i + n j.
    for i in 0..n {
        for j in 0..n {
            let row = i + n * j;
            for l in 0..n {
                // (AᵀP)_ij = Σ_l A_li P_lj ; (PA)_ij = Σ_l P_il A_lj.
                k[(row, l + n * j)] += a[(l, i)];
                k[(row, i + n * l)] += a[(l, j)];
            }
        }
    }
    let rhs = DVector::from_fn(n * n, |r, _| -q[(r % n, r / n)]);
    let sol = k.lu().solve(&rhs)?;
    let p = Mat::from_fn(|i, j| sol[i + n * j]);
    let p = (p + p.transpose()) * 0.5;
    p.iter().all(|x| x.is_finite()).then_some(p)
}

/// −max Re λ(A): the slowest linear rate (negative when A is not Hurwitz).
pub fn slowest_rate(a: &Mat) -> f64 {
    -nalgebra::Schur::new(*a)
        .complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The LES certificate of the chart closed loop with weight Q and shift α ≥ 0: P solves
/// (A + αI)ᵀP + P(A + αI) = −Q for the midpoint A, so that the whitened Jacobian's symmetric part is
/// ≼ −2α I − L⁻¹QL⁻ᵀ in every direction (a uniform decay margin, which is what the region step
/// spends on the nonlinearity). α = 0 is the plain Lyapunov equation.
pub fn certify_les(chart: &ChartLoop, q: &Mat, alpha: f64) -> Result<LocalStability, LesFailure> {
    let equilibrium = enclose_equilibrium(chart).ok_or(LesFailure::NoEquilibrium)?;
    let x_star = equilibrium.intervals();
    let (_, jacobian) = chart
        .jacobian_enclosure(&x_star)
        .map_err(|e| LesFailure::Evaluation(e.to_string()))?;
    let a = ChartLoop::midpoint(&jacobian);
    let p = solve_lyapunov(&(a + Mat::identity() * alpha), q).ok_or(LesFailure::NoSolution)?;
    let l = nalgebra::Cholesky::new(p)
        .ok_or(LesFailure::NotPositive)?
        .l();
    let w = Whitened {
        chart,
        lt: l.transpose(),
    };
    // Y* ⊇ Lᵀ X*: x_of_y maps it onto a box that contains X*.
    let n = w
        .dh_enclosure(&w.y_enclosure(&x_star))
        .map_err(|e| LesFailure::Evaluation(e.to_string()))?;
    let s: IntervalMatrix = std::array::from_fn(|i| std::array::from_fn(|j| n[i][j] + n[j][i]));
    let margin = negative_definite_margin(&s).ok_or(LesFailure::NotDecreasing)?;
    Ok(LocalStability {
        equilibrium,
        jacobian,
        q: *q,
        alpha,
        l,
        margin,
    })
}
