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

use inari::Interval;
use model::chart::cayley;
use model::controller::{ControlFlags, Reference, attitude_error, attitude_error_function};
use model::interval::{IvDual, Jet2, certified};
use model::so3::exp_so3;
use model::{HoverController, Real, State, lift};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use num_dual::HyperDual64;

use super::ilinalg::IMat;
use super::scalar::point;

/// 12 × 12 real matrix in the linearisation's state order.
pub type M12 = SMatrix<f64, 12, 12>;

/// The four pieces of V whose Hessians P_V is affine in:
/// [½m‖v‖² + ½k_p‖e_p‖², e_pᵀv, ½ωᵀJω + k_RΨ, e_Rᵀω], in the exponential chart R = R_eq exp(S(ξ)).
pub fn v_pieces<T: Real>(
    c: &HoverController<T>,
    reference: &Reference<T>,
    r_eq: &Matrix3<T>,
    x: &SVector<T, 12>,
) -> [T; 4] {
    let xi = Vector3::new(x[6], x[7], x[8]);
    pieces_at(c, reference, x, *r_eq * exp_so3(&xi))
}

/// (6.16)–(6.17): the same four pieces in the Cayley chart of `model::chart`
/// (R = R_eq cay(η), x = (e_p, v, η, ω)) — algebraic, so it runs on the interval jets.
pub fn v_pieces_cayley<T: Real>(
    c: &HoverController<T>,
    reference: &Reference<T>,
    r_eq: &Matrix3<T>,
    x: &SVector<T, 12>,
) -> [T; 4] {
    let eta = Vector3::new(x[6], x[7], x[8]);
    pieces_at(c, reference, x, *r_eq * cayley(&eta))
}

/// The pieces at e_p = x[0..3], v = x[3..6], attitude `r`, ω = x[9..12].
fn pieces_at<T: Real>(
    c: &HoverController<T>,
    reference: &Reference<T>,
    x: &SVector<T, 12>,
    r: Matrix3<T>,
) -> [T; 4] {
    let e_p = Vector3::new(x[0], x[1], x[2]);
    let v = Vector3::new(x[3], x[4], x[5]);
    let omega = Vector3::new(x[9], x[10], x[11]);
    let s = State {
        p: reference.position + e_p,
        v,
        r,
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

/// (6.15)–(6.17) at hover, rigorously: enclosures of the four Hessians of [`v_pieces`] at x = 0 and
/// the measured size of the derivation's premises.
#[derive(Clone, Debug)]
pub struct HessianEnclosure {
    /// Enclosures of H0, H1, H2, H3.
    pub h: [IMat; 4],
    /// sup |R_d(0)ᵀR_d(0) − I| over the entries (premise R_d ∈ SO(3); 0 in exact arithmetic).
    pub orthogonality_defect: f64,
    /// sup |R_d(0) − R_eq| over the entries (premise: the chart's base point is R_d at rest).
    pub base_point_defect: f64,
}

/// (6.16)–(6.17), rigorous Hessians at hover by the second-order derivation of the module doc,
/// evaluated in interval arithmetic. With z = log(R_dᵀR), R = R_eq exp(S(ξ)) and R_d(x) =
/// R_d(0) exp(S(Gx) + O(‖x‖²)): z = Dx + O(‖x‖²), D = [0, 0, I, 0] − G (BCH); Ψ = 1 − cos‖z‖ =
/// ½‖z‖² + O(‖z‖⁴) and e_R = sin‖z‖ ẑ = z + O(‖z‖³), so — the O(‖x‖²) part of z entering only at
/// third order — Hess(½ωᵀJω + k_RΨ) = k_R DᵀD + diag(0, 0, 0, ½(J + Jᵀ)) and Hess(e_Rᵀω) =
/// DᵀE_ω + E_ωᵀD (E_ω = [0, 0, 0, I]); H0 = diag(k_p I, m I, 0, 0), H1 = [[0, I], [I, 0]] are exact.
/// G (column k: vee of the skew part of R_d(0)ᵀ ∂R_d/∂x_k) comes from one evaluation of the model's
/// own `desired_attitude` in the interval dual numbers at the point x = 0 (R = R_eq cay(ξ/2), equal
/// to R_eq exp(S(ξ)) to second order). Premises: R_d(x) ∈ SO(3) and R_d(0) = R_eq — true of
/// (5.5)–(5.6) in exact arithmetic; their defects on the f64 data are measured and returned.
/// `None` when the interval evaluation is voided (an undecided branch or a domain event).
pub fn rigorous_piece_hessians(
    c: &HoverController<f64>,
    reference: &Reference<f64>,
    r_eq: &Matrix3<f64>,
) -> Option<HessianEnclosure> {
    type D = IvDual<12>;
    let cd: HoverController<D> = c.cast();
    let rd: Reference<D> = reference.cast();
    let req = r_eq.map(lift::<D>);
    let x = SVector::<D, 12>::from_fn(|i, _| D::variable(point(0.0), i));
    let r_d = certified(|| {
        let s = State {
            p: rd.position + Vector3::new(x[0], x[1], x[2]),
            v: Vector3::new(x[3], x[4], x[5]),
            r: req * cayley(&(Vector3::new(x[6], x[7], x[8]) * lift::<D>(0.5))),
            omega: Vector3::new(x[9], x[10], x[11]),
        };
        let mut flags = ControlFlags::default();
        cd.desired_attitude(&s, &rd, &mut flags).1
    })
    .ok()?;
    let zero = point(0.0);
    let r0 = |i: usize, j: usize| r_d[(i, j)].re;
    // m(k, i, j) = (R_d(0)ᵀ ∂_k R_d)_ij.
    let m = |k: usize, i: usize, j: usize| {
        (0..3).fold(zero, |acc, l| acc + r0(l, i) * r_d[(l, j)].d[k])
    };
    let half = point(0.5);
    let g = |a: usize, k: usize| match a {
        0 => (m(k, 2, 1) - m(k, 1, 2)) * half,
        1 => (m(k, 0, 2) - m(k, 2, 0)) * half,
        _ => (m(k, 1, 0) - m(k, 0, 1)) * half,
    };
    let dm: Vec<Interval> = (0..3)
        .flat_map(|a| (0..12).map(move |k| (a, k)))
        .map(|(a, k)| point(if k == 6 + a { 1.0 } else { 0.0 }) - g(a, k))
        .collect();
    let d = |a: usize, k: usize| dm[a * 12 + k];
    let (kp, mass, kr) = (c.gains.kp, c.plant.mass, c.gains.kr);
    let j = c.plant.inertia;
    let h0 = IMat::from_fn(12, |i, l| match (i == l, i) {
        (true, 0..=2) => point(kp),
        (true, 3..=5) => point(mass),
        _ => zero,
    });
    let h1 = IMat::from_fn(12, |i, l| {
        point(if i < 6 && l < 6 && i.abs_diff(l) == 3 {
            1.0
        } else {
            0.0
        })
    });
    let h2 = IMat::from_fn(12, |i, l| {
        let dtd = (0..3).fold(zero, |acc, a| acc + d(a, i) * d(a, l));
        let inertia = if i >= 9 && l >= 9 {
            (point(j[(i - 9, l - 9)]) + point(j[(l - 9, i - 9)])) * half
        } else {
            zero
        };
        point(kr) * dtd + inertia
    });
    let h3 = IMat::from_fn(12, |i, l| {
        (0..3).fold(zero, |acc, a| {
            let mut t = acc;
            if l == 9 + a {
                t += d(a, i);
            }
            if i == 9 + a {
                t += d(a, l);
            }
            t
        })
    });
    let mut orthogonality_defect = 0.0f64;
    let mut base_point_defect = 0.0f64;
    for i in 0..3 {
        for l in 0..3 {
            let rtr = (0..3).fold(zero, |acc, q| acc + r0(q, i) * r0(q, l));
            let e = rtr - point(if i == l { 1.0 } else { 0.0 });
            orthogonality_defect = orthogonality_defect.max(e.mag());
            base_point_defect = base_point_defect.max((r0(i, l) - point(r_eq[(i, l)])).mag());
        }
    }
    Some(HessianEnclosure {
        h: [h0, h1, h2, h3],
        orthogonality_defect,
        base_point_defect,
    })
}

/// (6.16)–(6.17) over a box, in the Cayley chart: enclosures of the Hessians and gradients of the
/// four pieces at *every* point of the box X (so at the exact equilibrium when X is its Krawczyk
/// box; no premise R_d(0) = R_eq is needed). Each entry comes from the model's own
/// `desired_attitude`, Ψ (5.8) and e_R (5.9) — algebraic in the Cayley chart — run on
/// [`Jet2`] with base points X and a point direction u: d1 ∋ ∇q(ξ)·u and d2 ∋ ½uᵀHess q(ξ)u for
/// every ξ ∈ X. Polarisation gives H_ii = 2 d2(e_i) and H_ij = d2(e_i + e_j) − d2(e_i) − d2(e_j),
/// each term enclosing its value at the same ξ, hence the difference encloses H_ij(ξ).
/// `None` when an evaluation is voided (an undecided branch or a domain event).
#[derive(Clone, Debug)]
pub struct BoxHessians {
    /// Enclosures of H0, H1, H2, H3 over X.
    pub h: [IMat; 4],
    /// Enclosures of the gradients ∇q_k over X (k = piece, then coordinate).
    pub grad: [[Interval; 12]; 4],
}

/// See [`BoxHessians`].
pub fn piece_hessians_over_box(
    c: &HoverController<f64>,
    reference: &Reference<f64>,
    r_eq: &Matrix3<f64>,
    b: &[Interval; 12],
) -> Option<BoxHessians> {
    let cj: HoverController<Jet2> = c.cast();
    let rj: Reference<Jet2> = reference.cast();
    let req = r_eq.map(lift::<Jet2>);
    let d = |u: &dyn Fn(usize) -> f64| -> Option<[Jet2; 4]> {
        let x = SVector::<Jet2, 12>::from_fn(|k, _| Jet2::seed(b[k], point(u(k))));
        let q = certified(|| v_pieces_cayley(&cj, &rj, &req, &x)).ok()?;
        q.iter().all(Jet2::is_bounded).then_some(q)
    };
    let diag: Vec<[Jet2; 4]> = (0..12)
        .map(|i| d(&|k| if k == i { 1.0 } else { 0.0 }))
        .collect::<Option<_>>()?;
    let two = point(2.0);
    let mut h = [0, 1, 2, 3].map(|_| IMat::zeros(12));
    for i in 0..12 {
        for p in 0..4 {
            h[p].set(i, i, two * diag[i][p].d2);
        }
        for j in i + 1..12 {
            let m = d(&|k| if k == i || k == j { 1.0 } else { 0.0 })?;
            for p in 0..4 {
                let hij = m[p].d2 - diag[i][p].d2 - diag[j][p].d2;
                h[p].set(i, j, hij);
                h[p].set(j, i, hij);
            }
        }
    }
    let grad = [0, 1, 2, 3].map(|p| std::array::from_fn(|i| diag[i][p].d1));
    Some(BoxHessians { h, grad })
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

    /// The rigorous enclosures agree with the hyper-dual Hessians (an independent computation
    /// through exp_so3, Ψ and e_R themselves) to rounding; the premises' defects are at rounding.
    #[test]
    fn rigorous_hessians_agree_with_the_hyper_dual_ones() {
        let (c, r, req) = setup();
        let h = piece_hessians(&c, &r, &req);
        let enc = rigorous_piece_hessians(&c, &r, &req).expect("interval evaluation");
        for k in 0..4 {
            for i in 0..12 {
                for j in 0..12 {
                    let e = enc.h[k].at(i, j);
                    let tol = 1e-9 * (1.0 + h[k][(i, j)].abs());
                    assert!(
                        e.inf() - tol <= h[k][(i, j)] && h[k][(i, j)] <= e.sup() + tol,
                        "H{k}({i},{j}): {e:?} vs {}",
                        h[k][(i, j)]
                    );
                    assert!(e.wid() < 1e-9, "H{k}({i},{j}) too wide: {e:?}");
                }
            }
        }
        assert!(enc.orthogonality_defect < 1e-12 && enc.base_point_defect < 1e-12);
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
