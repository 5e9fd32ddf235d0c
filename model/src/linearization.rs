//! Lyapunov's indirect method for the closed loop, independent of the thesis's proof.
//!
//! Local coordinates x = (e_p, v, ξ, ω) ∈ ℝ¹² around the hover equilibrium, with R = R_eq exp(S(ξ)) and
//! R_eq = R_d at (e_p, v) = 0. The closed-loop field (thesis law (5.10), no saturation) is
//! ẋ = (v, v̇, dexp⁻¹_ξ(ω), ω̇); its Jacobian at x = 0 is taken exactly by forward-mode dual numbers
//! (`DualSVec64<12>`) through the very controller and plant code the simulator runs. If every eigenvalue
//! has a negative real part the equilibrium is locally exponentially stable, whatever the Lyapunov
//! argument of Ch. 6 manages to certify; the slowest rate is −max Re λ.

use nalgebra::{Complex, Matrix3, SMatrix, SVector, Vector3};
use num_dual::{DualSVec64, jacobian};

use crate::controller::{ControlFlags, HoverController, Reference};
use crate::scalar::{Real, lift};
use crate::so3::exp_so3;
use crate::state::State;

/// The result of linearising the closed loop at the hover equilibrium.
#[derive(Clone, Debug)]
pub struct Linearization {
    /// ∂ẋ/∂x at x = 0, rows/columns ordered (e_p, v, ξ, ω).
    pub jacobian: SMatrix<f64, 12, 12>,
    /// Its eigenvalues, sorted by decreasing real part.
    pub eigenvalues: Vec<Complex<f64>>,
    /// The attitude at the equilibrium, R_eq = R_d(0, 0).
    pub equilibrium_attitude: Matrix3<f64>,
    /// ‖ẋ(0)‖: zero when the origin is an equilibrium (footnote 1 of Ch. 6).
    pub residual_at_origin: f64,
}

impl Linearization {
    /// max Re λ.
    pub fn spectral_abscissa(&self) -> f64 {
        self.eigenvalues
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max)
    }
    /// Hurwitz: every eigenvalue strictly in the open left half-plane.
    pub fn is_hurwitz(&self) -> bool {
        self.spectral_abscissa() < 0.0
    }
    /// The slowest exponential rate −max Re λ (positive when Hurwitz).
    pub fn slowest_rate(&self) -> f64 {
        -self.spectral_abscissa()
    }
}

/// The closed-loop error field in the local coordinates, generic so it runs on dual numbers.
pub fn error_field<T: Real>(
    c: &HoverController<T>,
    reference: &Reference<T>,
    r_eq: &Matrix3<T>,
    x: &SVector<T, 12>,
) -> SVector<T, 12> {
    let e_p = Vector3::new(x[0], x[1], x[2]);
    let v = Vector3::new(x[3], x[4], x[5]);
    let xi = Vector3::new(x[6], x[7], x[8]);
    let omega = Vector3::new(x[9], x[10], x[11]);
    let s = State {
        p: reference.position + e_p,
        v,
        r: r_eq * exp_so3(&xi),
        omega,
    };
    let u = c.control(&s, reference);
    let d = c.plant.derivative(&s, &u);
    // ξ̇ = dexp⁻¹_ξ(ω) = ω + ½ ξ × ω + O(‖ξ‖²‖ω‖): exact to first order, which is all the Jacobian sees.
    let xi_dot = omega + xi.cross(&omega) * lift::<T>(0.5);
    let mut out = SVector::<T, 12>::zeros();
    out.fixed_rows_mut::<3>(0).copy_from(&d.p_dot);
    out.fixed_rows_mut::<3>(3).copy_from(&d.v_dot);
    out.fixed_rows_mut::<3>(6).copy_from(&xi_dot);
    out.fixed_rows_mut::<3>(9).copy_from(&d.omega_dot);
    out
}

/// Linearises the closed loop of `controller` around hovering at `reference`.
pub fn linearize(controller: &HoverController<f64>, reference: &Reference<f64>) -> Linearization {
    let mut flags = ControlFlags::default();
    let at_rest = State::at_rest(reference.position, Matrix3::identity());
    let (_, r_eq) = controller.desired_attitude(&at_rest, reference, &mut flags);
    let cd: HoverController<DualSVec64<12>> = controller.cast();
    let rd: Reference<DualSVec64<12>> = reference.cast();
    let r_eq_d = r_eq.map(lift::<DualSVec64<12>>);
    let (f0, j) = jacobian(
        |x| error_field(&cd, &rd, &r_eq_d, &x),
        &SVector::<f64, 12>::zeros(),
    );
    let mut eigenvalues: Vec<Complex<f64>> = nalgebra::Schur::new(j)
        .complex_eigenvalues()
        .iter()
        .copied()
        .collect();
    eigenvalues.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    Linearization {
        jacobian: j,
        eigenvalues,
        equilibrium_attitude: r_eq,
        residual_at_origin: f0.norm(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Gains;

    #[test]
    fn thesis_gains_linearise_to_a_hurwitz_matrix_and_the_origin_is_an_equilibrium() {
        let c = HoverController::thesis();
        let l = linearize(&c, &Reference::hover_at(Vector3::new(1.0, 2.0, 3.0)));
        assert!(l.slowest_rate() > 0.0 && l.slowest_rate() == -l.spectral_abscissa());
        assert!(l.residual_at_origin < 1e-12, "{}", l.residual_at_origin);
        assert!(l.is_hurwitz(), "{:?}", l.eigenvalues);
    }

    #[test]
    fn dual_jacobian_matches_central_differences() {
        let c = HoverController::thesis();
        let r = Reference::hover_at(Vector3::zeros());
        let l = linearize(&c, &r);
        let h = 1e-6;
        for k in 0..12 {
            let mut xp = SVector::<f64, 12>::zeros();
            xp[k] = h;
            let fp = error_field(&c, &r, &l.equilibrium_attitude, &xp);
            let fm = error_field(&c, &r, &l.equilibrium_attitude, &(-xp));
            let col = (fp - fm) / (2.0 * h);
            assert!(
                (col - l.jacobian.column(k)).norm() < 1e-5 * (1.0 + col.norm()),
                "column {k}"
            );
        }
    }

    #[test]
    fn negative_gain_is_flagged_unstable() {
        // Negative control: a destabilising attitude gain must not be called Hurwitz.
        let mut c = HoverController::thesis();
        c = c.with_gains(&Gains {
            kr: 8.16,
            ..Gains::THESIS
        });
        c.gains.kw = -0.7;
        assert!(!linearize(&c, &Reference::hover_at(Vector3::zeros())).is_hurwitz());
    }

    /// The attitude rows of the error field are ξ̇ = dexp⁻¹_ξ(ω) to first order in ξ: they agree with
    /// the central difference of ξ(t) = log(exp(ξ) exp(tω)) up to the O(‖ξ‖²‖ω‖) term the field drops.
    #[test]
    fn attitude_rows_are_the_inverse_exponential_differential() {
        use crate::so3::{exp_so3, log_so3};
        let c = HoverController::thesis();
        let r = Reference::hover_at(Vector3::zeros());
        let l = linearize(&c, &r);
        let xi = Vector3::new(0.02, -0.04, 0.01);
        let omega = Vector3::new(0.5, 0.3, -0.8);
        let mut x = SVector::<f64, 12>::zeros();
        x.fixed_rows_mut::<3>(6).copy_from(&xi);
        x.fixed_rows_mut::<3>(9).copy_from(&omega);
        let field = error_field(&c, &r, &l.equilibrium_attitude, &x);
        let xi_dot = Vector3::new(field[6], field[7], field[8]);
        let h = 1e-6;
        let at = |t: f64| log_so3(&(exp_so3(&xi) * exp_so3(&(omega * t))));
        let exact = (at(h) - at(-h)) / (2.0 * h);
        // ‖ξ‖² ‖ω‖ / 12 ≈ 2e-4 here; the first-order term ½ ξ × ω is ≈ 2e-2.
        assert!((xi_dot - exact).norm() < 1e-3, "{xi_dot} vs {exact}");
        assert!(
            (omega - exact).norm() > 1e-2,
            "the first-order term is visible"
        );
    }
}
