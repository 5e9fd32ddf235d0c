//! The GTM model (2.22):
//! ṗ = v,  m v̇ = −m g e3 + R F1 u,  Ṙ = R S(ω),  J ω̇ = −ω × J ω + F2 u.

use nalgebra::{Matrix3, Vector3};

use crate::allocation::Allocation;
use crate::platform::{MAX_ROTORS, Platform};
use crate::scalar::{Real, lift};
use crate::state::{InputMatrix, RotorVector, State, Tangent, by_rotor_count};

/// The rigid body and its actuators, in the scalar `T`, precomputed once per platform.
#[derive(Clone, Copy, Debug)]
pub struct Plant<T: Real> {
    /// m.
    pub mass: T,
    /// g.
    pub gravity: T,
    /// J.
    pub inertia: Matrix3<T>,
    /// J⁻¹.
    pub inertia_inv: Matrix3<T>,
    /// F1, zero-padded.
    pub f1: InputMatrix<T>,
    /// F2, zero-padded.
    pub f2: InputMatrix<T>,
    /// Lower input limit per rotor (u = w², from the thrust limits); padding is 0.
    pub u_min: RotorVector<T>,
    /// Upper input limit per rotor; padding is 0.
    pub u_max: RotorVector<T>,
    /// Number of rotors n.
    pub n: usize,
    /// J (hence J⁻¹) is diagonal: its off-diagonal entries are exact zeros (set by [`Plant::new`] from
    /// the f64 values, so no comparison is ever made on an interval or a dual number).
    pub inertia_is_diagonal: bool,
}

impl Plant<f64> {
    /// The plant of `platform`.
    pub fn new(platform: &Platform, alloc: &Allocation) -> Self {
        let n = platform.n();
        let mut f1 = InputMatrix::zeros();
        let mut f2 = InputMatrix::zeros();
        let mut u_min = RotorVector::zeros();
        let mut u_max = RotorVector::zeros();
        for i in 0..n {
            for r in 0..3 {
                f1[(r, i)] = alloc.f1[(r, i)];
                f2[(r, i)] = alloc.f2[(r, i)];
            }
            let (lo, hi) = platform.rotors[i].input_limits();
            u_min[i] = lo;
            u_max[i] = hi;
        }
        Plant {
            mass: platform.mass,
            gravity: platform.gravity,
            inertia: platform.inertia,
            inertia_inv: platform
                .inertia
                .try_inverse()
                .expect("validated: J is positive definite"),
            f1,
            f2,
            u_min,
            u_max,
            n,
            inertia_is_diagonal: (0..3)
                .all(|r| (0..3).all(|c| r == c || platform.inertia[(r, c)] == 0.0)),
        }
    }

    /// The same plant in another scalar.
    pub fn cast<U: Real>(&self) -> Plant<U> {
        Plant {
            mass: lift(self.mass),
            gravity: lift(self.gravity),
            inertia: self.inertia.map(lift),
            inertia_inv: self.inertia_inv.map(lift),
            f1: self.f1.map(lift),
            f2: self.f2.map(lift),
            // Infinite limits stay infinite; dual parts are zero.
            u_min: self.u_min.map(lift),
            u_max: self.u_max.map(lift),
            n: self.n,
            inertia_is_diagonal: self.inertia_is_diagonal,
        }
    }
}

impl<T: Real> Plant<T> {
    /// J ω. For a diagonal J only the three diagonal products are formed: the product's other six
    /// terms are exact zeros (0·ω_j), so the sum is the same bits up to the sign of a zero, and the
    /// diagonal platforms (the thesis's, every built-in one) skip 12 of 15 flops per use.
    #[inline(always)]
    pub fn inertia_times(&self, omega: &Vector3<T>) -> Vector3<T> {
        diagonal_or_full(&self.inertia, self.inertia_is_diagonal, omega)
    }

    /// J⁻¹ x, as [`Plant::inertia_times`] (J⁻¹ of a diagonal J is diagonal).
    #[inline(always)]
    pub fn inertia_inv_times(&self, x: &Vector3<T>) -> Vector3<T> {
        diagonal_or_full(&self.inertia_inv, self.inertia_is_diagonal, x)
    }

    /// (2.22): the state derivative under input `u` (held constant).
    #[inline]
    pub fn derivative(&self, s: &State<T>, u: &RotorVector<T>) -> Tangent<T> {
        let (force_body, moment) = self.body_wrench(u);
        self.derivative_from_wrench(s, &force_body, &moment)
    }

    /// (F1 u, F2 u): the body force and moment (2.13). Under a zero-order hold this is constant over
    /// the control period, so integrators compute it once per step, not once per stage. Summed over
    /// the n rotors only, in column order (the zero padding would add exact zeros: same result, 3 ×
    /// the work on a quadrotor).
    #[inline(always)]
    pub fn body_wrench(&self, u: &RotorVector<T>) -> (Vector3<T>, Vector3<T>) {
        by_rotor_count!(self.n.min(MAX_ROTORS), n => {
            let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
            for i in 0..n {
                force += self.f1.column(i) * u[i];
                moment += self.f2.column(i) * u[i];
            }
            (force, moment)
        })
    }

    /// (2.22): the state derivative given the body force F1 u and moment F2 u directly. Always inlined:
    /// an RK step calls it once per stage, and a call boundary would pass the state through memory and
    /// keep the stages from sharing F1 u / m.
    #[inline(always)]
    pub fn derivative_from_wrench(
        &self,
        s: &State<T>,
        force_body: &Vector3<T>,
        moment: &Vector3<T>,
    ) -> Tangent<T> {
        // F1 u / m does not depend on the state: written first, the four stages of an RK step share it
        // (one division per component per step instead of per stage, once inlined). −g e3 is added to
        // the z component only (adding its two zeros would change nothing but the sign of a zero).
        let mut v_dot = s.r * (force_body / self.mass);
        v_dot.z -= self.gravity;
        let jw = self.inertia_times(&s.omega);
        let omega_dot = self.inertia_inv_times(&(moment - s.omega.cross(&jw)));
        Tangent {
            p_dot: s.v,
            v_dot,
            omega: s.omega,
            omega_dot,
        }
    }

    /// Per-rotor saturation u_i ∈ [u_min,i, u_max,i] (Sec. 7.2's 0 ≤ thrust ≤ 15 N).
    #[inline]
    pub fn saturate(&self, u: &RotorVector<T>) -> RotorVector<T> {
        let mut out = *u;
        for i in 0..self.n.min(MAX_ROTORS) {
            out[i] = out[i].clamp(self.u_min[i], self.u_max[i]);
        }
        out
    }

    /// The total energy ½ m ‖v‖² + ½ ωᵀ J ω + m g p_z (for conservation tests).
    pub fn energy(&self, s: &State<T>) -> T {
        let half: T = lift(0.5);
        half * self.mass * s.v.norm_squared()
            + half * s.omega.dot(&(self.inertia * s.omega))
            + self.mass * self.gravity * s.p.z
    }
}

/// M x, reading only the diagonal of M when `diagonal` says the rest is zero.
#[inline(always)]
fn diagonal_or_full<T: Real>(m: &Matrix3<T>, diagonal: bool, x: &Vector3<T>) -> Vector3<T> {
    if diagonal {
        Vector3::new(m[(0, 0)] * x.x, m[(1, 1)] * x.y, m[(2, 2)] * x.z)
    } else {
        m * x
    }
}
