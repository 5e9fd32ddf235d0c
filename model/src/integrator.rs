//! A fixed-step fourth-order Runge–Kutta–Munthe-Kaas (RKMK4) integrator on ℝ⁹ × SO(3).
//!
//! Why RKMK: the attitude is advanced as R₀ exp(S(ξ)) with ξ integrated in the Lie algebra, so every
//! stage and every step stays on SO(3) by construction (no projection of an off-manifold RK4 result).
//! The local coordinates obey ξ̇ = dexp⁻¹_ξ(ω) = ω + ½ ξ × ω + (1/12) ξ × (ξ × ω) + O(‖ξ‖⁴), and the
//! truncation after the second bracket keeps order four (Munthe-Kaas 1999). No re-orthonormalisation
//! per step: R₀ exp(S(ξ)) is a product of two rotations, so only rounding (≈ 1e-16 per step, a random
//! walk) leaves SO(3) — a million steps stay within 1e-12 (`attitude_stays_on_so3_for_a_million_steps`);
//! [`crate::so3::reorthonormalize`] is there for callers who integrate far longer.
//! Allocation-free and generic over the scalar.

use nalgebra::{Matrix3, Vector3};

use crate::scalar::{Real, lift};
use crate::so3::exp_so3;
use crate::state::{State, Tangent};

/// x + y·k, each component one fused multiply–add (one rounding instead of two; a single
/// instruction on the FMA targets the workspace builds for). Dual numbers and intervals implement
/// `mul_add` as y·k + x, so for them this is the unfused expression.
#[inline(always)]
fn add_scaled<T: Real>(x: &Vector3<T>, y: &Vector3<T>, k: T) -> Vector3<T> {
    Vector3::new(
        y.x.mul_add(k, x.x),
        y.y.mul_add(k, x.y),
        y.z.mul_add(k, x.z),
    )
}

/// a × b with each component a·b − c·d formed as fma(a, b, −c·d).
#[inline(always)]
fn cross<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        a.y.mul_add(b.z, -(a.z * b.y)),
        a.z.mul_add(b.x, -(a.x * b.z)),
        a.x.mul_add(b.y, -(a.y * b.x)),
    )
}

/// R E for the stage and step attitudes, each entry r_i0 e_0j + r_i1 e_1j + r_i2 e_2j as two fused
/// multiply–adds.
#[inline(always)]
fn rotate<T: Real>(r: &Matrix3<T>, e: &Matrix3<T>) -> Matrix3<T> {
    Matrix3::from_fn(|i, j| {
        r[(i, 2)].mul_add(
            e[(2, j)],
            r[(i, 1)].mul_add(e[(1, j)], r[(i, 0)] * e[(0, j)]),
        )
    })
}

/// dexp⁻¹_ξ(ω) truncated after the second bracket (sufficient for order four):
/// ω + ½ ξ × ω + (1/12) ξ × (ξ × ω).
#[inline(always)]
fn dexp_inv<T: Real>(xi: &Vector3<T>, omega: &Vector3<T>) -> Vector3<T> {
    let c = cross(xi, omega);
    add_scaled(
        &add_scaled(omega, &c, lift::<T>(0.5)),
        &cross(xi, &c),
        lift::<T>(1.0 / 12.0),
    )
}

/// The stage state s₀ ⊕ (h k, ξ): Euclidean parts advanced by h·k, attitude by R₀ exp(S(ξ)).
#[inline(always)]
fn advance<T: Real>(s0: &State<T>, h: T, k: &Tangent<T>, xi: &Vector3<T>) -> State<T> {
    State {
        p: add_scaled(&s0.p, &k.p_dot, h),
        v: add_scaled(&s0.v, &k.v_dot, h),
        r: rotate(&s0.r, &exp_so3(xi)),
        omega: add_scaled(&s0.omega, &k.omega_dot, h),
    }
}

/// One RKMK4 step of size `h` for the vector field `f`.
#[inline]
pub fn rkmk4_step<T: Real, F: FnMut(&State<T>) -> Tangent<T>>(
    s0: &State<T>,
    h: T,
    mut f: F,
) -> State<T> {
    let half_h = h * lift::<T>(0.5);
    let k1 = f(s0);
    let xi1 = k1.omega; // dexp⁻¹ at ξ = 0 is the identity
    let k2 = f(&advance(s0, half_h, &k1, &(xi1 * half_h)));
    let xi2 = dexp_inv(&(xi1 * half_h), &k2.omega);
    let k3 = f(&advance(s0, half_h, &k2, &(xi2 * half_h)));
    let xi3 = dexp_inv(&(xi2 * half_h), &k3.omega);
    let k4 = f(&advance(s0, h, &k3, &(xi3 * h)));
    let xi4 = dexp_inv(&(xi3 * h), &k4.omega);

    let two: T = lift(2.0);
    let sixth = h / lift::<T>(6.0);
    // (h/6)(a + 2(b + c) + d), as a + d + 2(b + c) with the doubling fused.
    let comb = |a: Vector3<T>, b: Vector3<T>, c: Vector3<T>, d: Vector3<T>| {
        add_scaled(&(a + d), &(b + c), two)
    };
    let xi = comb(xi1, xi2, xi3, xi4) * sixth;
    State {
        p: add_scaled(&s0.p, &comb(k1.p_dot, k2.p_dot, k3.p_dot, k4.p_dot), sixth),
        v: add_scaled(&s0.v, &comb(k1.v_dot, k2.v_dot, k3.v_dot, k4.v_dot), sixth),
        r: rotate(&s0.r, &exp_so3(&xi)),
        omega: add_scaled(
            &s0.omega,
            &comb(k1.omega_dot, k2.omega_dot, k3.omega_dot, k4.omega_dot),
            sixth,
        ),
    }
}

/// `steps` RKMK4 steps of size `h`.
pub fn integrate<T: Real, F: FnMut(&State<T>) -> Tangent<T>>(
    s0: &State<T>,
    h: T,
    steps: usize,
    mut f: F,
) -> State<T> {
    let mut s = *s0;
    for _ in 0..steps {
        s = rkmk4_step(&s, h, &mut f);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::so3::{exp_so3, orthonormality_defect};
    use nalgebra::{Matrix3, Vector3};

    /// A torque-free asymmetric rigid body with a little translation: J ω̇ = −ω × J ω.
    fn free_body(j: Matrix3<f64>) -> impl Fn(&State<f64>) -> Tangent<f64> {
        let j_inv = j.try_inverse().unwrap();
        move |s: &State<f64>| Tangent {
            p_dot: s.v,
            v_dot: Vector3::zeros(),
            omega: s.omega,
            omega_dot: j_inv * (-s.omega.cross(&(j * s.omega))),
        }
    }

    fn spinning() -> State<f64> {
        State {
            p: Vector3::zeros(),
            v: Vector3::new(0.1, 0.0, 0.0),
            r: exp_so3(&Vector3::new(0.3, -0.2, 0.5)),
            omega: Vector3::new(1.0, 2.0, -0.5),
        }
    }

    const J: [f64; 3] = [0.05, 0.052, 0.08];

    #[test]
    fn torque_free_body_conserves_energy_and_spatial_angular_momentum() {
        let j = Matrix3::from_diagonal(&Vector3::from(J));
        let s0 = spinning();
        let s1 = integrate(&s0, 1e-3, 20_000, free_body(j));
        let energy = |s: &State<f64>| 0.5 * s.omega.dot(&(j * s.omega));
        let momentum = |s: &State<f64>| s.r * (j * s.omega);
        assert!(
            (energy(&s1) - energy(&s0)).abs() < 1e-10 * energy(&s0),
            "energy drift"
        );
        assert!(
            (momentum(&s1) - momentum(&s0)).norm() < 1e-10 * momentum(&s0).norm(),
            "momentum drift"
        );
        // Negative control: a first-order (Lie–Euler) update drifts visibly, so the tolerances have teeth.
        let f = free_body(j);
        let mut e = s0;
        for _ in 0..20_000 {
            let k = f(&e);
            e = State {
                r: e.r * exp_so3(&(k.omega * 1e-3)),
                omega: e.omega + k.omega_dot * 1e-3,
                ..e
            };
        }
        assert!((momentum(&e) - momentum(&s0)).norm() > 1e-6 * momentum(&s0).norm());
    }

    #[test]
    fn global_error_is_fourth_order() {
        let j = Matrix3::from_diagonal(&Vector3::from(J));
        let s0 = spinning();
        let t = 2.0;
        let reference = integrate(&s0, t / 4096.0, 4096, free_body(j));
        let error = |steps: usize| {
            let s = integrate(&s0, t / steps as f64, steps, free_body(j));
            (s.r - reference.r).norm() + (s.omega - reference.omega).norm()
        };
        let (e1, e2) = (error(32), error(64));
        let ratio = e1 / e2;
        assert!(
            (13.0..19.0).contains(&ratio),
            "halving h shrank the error {ratio}× (expect ~16×)"
        );
    }

    #[test]
    fn attitude_stays_on_so3_for_a_million_steps() {
        let j = Matrix3::from_diagonal(&Vector3::from(J));
        let s = integrate(&spinning(), 1e-3, 1_000_000, free_body(j));
        assert!(
            orthonormality_defect(&s.r) < 1e-12,
            "defect {:e}",
            orthonormality_defect(&s.r)
        );
        assert!(s.r.determinant() > 0.0);
    }
}
