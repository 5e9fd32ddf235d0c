//! (6.15)–(6.17) near hover: the Hessian of the thesis's V at the hover equilibrium, in the
//! coordinates of `model::linearization` (x = (e_p, v, ξ, ω), R = R_eq exp(S(ξ))), and the
//! quadratic form of V̇ to second order.
//!
//! V = V1 + κV2 with V1 = ½m‖v‖² + ½k_p‖e_p‖² + c1 e_pᵀv (6.16) and
//! V2 = ½ωᵀJω + k_R Ψ(R, R_d) + c2 e_Rᵀω (6.17). R_d depends on (e_p, v) through f_r (5.4), so
//! Ψ and e_R are functions of the whole state: to second order Ψ ≈ ½‖ξ − ξ_d(e_p, v)‖² and
//! e_R ≈ ξ − ξ_d, with ξ_d the first-order chart of R_d. Hence the Hessian is
//!   P_V = H0 + c1 H1 + κ H2 + (κ c2) H3,
//! H0 = diag(k_p I, m I, 0, 0), H1 = [[0, I], [I, 0]] on (e_p, v), H2 = k_R DᵀD + diag(0, 0, 0, J),
//! H3 = the symmetric coupling of D x with ω, D = [−∂ξ_d/∂e_p, −∂ξ_d/∂v, I, 0] — affine in
//! y = (c1, κ, κc2). The four Hessians are taken exactly by hyper-dual numbers through the
//! model's own R_d, Ψ and e_R (no re-coding of the controller), and checked against the
//! structure above and against finite differences of V in the tests.
//! Near hover V̇ = ∇V·f = xᵀ P_V A x + O(‖x‖³) = ½ xᵀ(AᵀP_V + P_V A)x + O(‖x‖³).

use model::controller::{ControlFlags, Reference, attitude_error, attitude_error_function};
use model::so3::exp_so3;
use model::{HoverController, Real, State, lift};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use num_dual::HyperDual64;

/// 12 × 12 real matrix in the linearisation's state order.
pub type M12 = SMatrix<f64, 12, 12>;

/// The four pieces of V whose Hessians P_V is affine in:
/// [½m‖v‖² + ½k_p‖e_p‖², e_pᵀv, ½ωᵀJω + k_RΨ, e_Rᵀω].
pub fn v_pieces<T: Real>(
    c: &HoverController<T>,
    reference: &Reference<T>,
    r_eq: &Matrix3<T>,
    x: &SVector<T, 12>,
) -> [T; 4] {
    let e_p = Vector3::new(x[0], x[1], x[2]);
    let v = Vector3::new(x[3], x[4], x[5]);
    let xi = Vector3::new(x[6], x[7], x[8]);
    let omega = Vector3::new(x[9], x[10], x[11]);
    let s = State {
        p: reference.position + e_p,
        v,
        r: *r_eq * exp_so3(&xi),
        omega,
    };
    let mut flags = ControlFlags::default();
    let (_, r_d) = c.desired_attitude(&s, reference, &mut flags);
    let psi = attitude_error_function(&s.r, &r_d);
    let e_r = attitude_error(&s.r, &r_d);
    let half: T = lift(0.5);
    let (m, kp, kr) = (c.plant.mass, c.gains.kp, c.gains.kr);
    [
        half * m * v.norm_squared() + half * kp * e_p.norm_squared(),
        e_p.dot(&v),
        half * omega.dot(&(c.plant.inertia * omega)) + kr * psi,
        e_r.dot(&omega),
    ]
}

/// V itself at a state (for the finite-difference check): V1 + κV2.
pub fn v_value(
    c: &HoverController<f64>,
    reference: &Reference<f64>,
    r_eq: &Matrix3<f64>,
    x: &SVector<f64, 12>,
    (c1, c2, kappa): (f64, f64, f64),
) -> f64 {
    let q = v_pieces(c, reference, r_eq, x);
    q[0] + c1 * q[1] + kappa * (q[2] + c2 * q[3])
}

/// The exact Hessians at x = 0 of the four pieces, by hyper-dual numbers (one evaluation per
/// entry of the upper triangle).
pub fn piece_hessians(
    c: &HoverController<f64>,
    reference: &Reference<f64>,
    r_eq: &Matrix3<f64>,
) -> [M12; 4] {
    let ch: HoverController<HyperDual64> = c.cast();
    let rh: Reference<HyperDual64> = reference.cast();
    let req = r_eq.map(lift::<HyperDual64>);
    let mut h = [M12::zeros(); 4];
    for i in 0..12 {
        for j in i..12 {
            let mut x = SVector::<HyperDual64, 12>::from_element(HyperDual64::from_re(0.0));
            if i == j {
                x[i] = HyperDual64::new(0.0, 1.0, 1.0, 0.0);
            } else {
                x[i] = HyperDual64::new(0.0, 1.0, 0.0, 0.0);
                x[j] = HyperDual64::new(0.0, 0.0, 1.0, 0.0);
            }
            let q = v_pieces(&ch, &rh, &req, &x);
            for k in 0..4 {
                h[k][(i, j)] = q[k].eps1eps2;
                h[k][(j, i)] = q[k].eps1eps2;
            }
        }
    }
    h
}

/// P_V(y) = H0 + c1 H1 + κ H2 + (κc2) H3 for y = (c1, κ, κc2).
pub fn p_of(h: &[M12; 4], y: [f64; 3]) -> M12 {
    h[0] + h[1] * y[0] + h[2] * y[1] + h[3] * y[2]
}

/// AᵀP + PA: V̇ = ½ xᵀ(AᵀP + PA)x to second order.
pub fn lyapunov_form(a: &M12, p: &M12) -> M12 {
    a.transpose() * p + p * a
}

#[cfg(test)]
mod tests {
    use super::*;
    use model::linearization::linearize;

    fn setup() -> (HoverController<f64>, Reference<f64>, Matrix3<f64>) {
        let c = HoverController::thesis();
        let r = Reference::hover_at(Vector3::new(0.5, -1.0, 2.0));
        let l = linearize(&c, &r);
        (c, r, l.equilibrium_attitude)
    }

    /// The hyper-dual Hessian of V agrees with central second differences of V itself.
    #[test]
    fn hessian_matches_second_differences_of_v() {
        let (c, r, req) = setup();
        let h = piece_hessians(&c, &r, &req);
        let (c1, c2, kappa) = (0.3, 0.02, 2.0);
        let p = p_of(&h, [c1, kappa, kappa * c2]);
        let hstep = 1e-4;
        let v = |x: &SVector<f64, 12>| v_value(&c, &r, &req, x, (c1, c2, kappa));
        for i in 0..12 {
            for j in 0..12 {
                let mut pp = SVector::<f64, 12>::zeros();
                pp[i] += hstep;
                pp[j] += hstep;
                let mut pm = SVector::<f64, 12>::zeros();
                pm[i] += hstep;
                pm[j] -= hstep;
                let mut mp = SVector::<f64, 12>::zeros();
                mp[i] -= hstep;
                mp[j] += hstep;
                let mut mm = SVector::<f64, 12>::zeros();
                mm[i] -= hstep;
                mm[j] -= hstep;
                let fd = (v(&pp) - v(&pm) - v(&mp) + v(&mm)) / (4.0 * hstep * hstep);
                assert!(
                    (fd - p[(i, j)]).abs() < 1e-4 * (1.0 + p[(i, j)].abs()),
                    "({i},{j}) fd {fd} hyperdual {}",
                    p[(i, j)]
                );
            }
        }
    }

    /// The structure derived in the module doc: H0, H1 exact, H2 ⪰ 0 with J on the ω block,
    /// H3 only couples ω with (e_p, v, ξ), and the ξ block of H2 is k_R I (Ψ ≈ ½‖ξ − ξ_d‖²).
    #[test]
    fn hessians_have_the_derived_structure() {
        let (c, r, req) = setup();
        let h = piece_hessians(&c, &r, &req);
        let g = model::Gains::THESIS;
        for i in 0..3 {
            assert!((h[0][(i, i)] - g.kp).abs() < 1e-12);
            assert!((h[0][(3 + i, 3 + i)] - c.plant.mass).abs() < 1e-12);
            assert!((h[1][(i, 3 + i)] - 1.0).abs() < 1e-12);
            assert!((h[2][(6 + i, 6 + i)] - g.kr).abs() < 1e-9);
            assert!((h[3][(6 + i, 9 + i)] - 1.0).abs() < 1e-9);
            for j in 0..3 {
                assert!((h[2][(9 + i, 9 + j)] - c.plant.inertia[(i, j)]).abs() < 1e-12);
                assert!(h[3][(9 + i, 9 + j)].abs() < 1e-12);
            }
        }
        // The position error tilts R_d: a non-zero (e_p, ξ) block of H2 is what couples V2 to V1.
        let coupling: f64 = (0..3)
            .flat_map(|i| (6..9).map(move |j| (i, j)))
            .map(|(i, j)| h[2][(i, j)].abs())
            .sum();
        assert!(coupling > 1e-6, "{coupling}");
        let eig = h[2].symmetric_eigen().eigenvalues;
        assert!(eig.min() > -1e-9, "{eig}");
    }
}
