//! The state (p, v, R, ω) of (2.22) and the stack-allocated rotor-space types of the hot path.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::platform::MAX_ROTORS;
use crate::scalar::Real;

/// A vector in input space ℝⁿ, zero-padded to [`MAX_ROTORS`] so that it lives on the stack.
pub type RotorVector<T> = SVector<T, MAX_ROTORS>;
/// A 3 × n input matrix (F1 or F2), zero-padded to 3 × [`MAX_ROTORS`].
pub type InputMatrix<T> = SMatrix<T, 3, MAX_ROTORS>;
/// An n × 3 matrix (F2†), zero-padded to [`MAX_ROTORS`] × 3.
pub type PinvMatrix<T> = SMatrix<T, MAX_ROTORS, 3>;

/// (p, v, R, ω): position and velocity in the world frame, attitude ᵂR_B, body angular velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State<T: Real> {
    /// ᵂp \[m\].
    pub p: Vector3<T>,
    /// ᵂv = ṗ \[m/s\] (2.1).
    pub v: Vector3<T>,
    /// ᵂR_B ∈ SO(3).
    pub r: Matrix3<T>,
    /// ᴮω \[rad/s\] (2.2).
    pub omega: Vector3<T>,
}

impl<T: Real> State<T> {
    /// At rest at `p` with attitude `r`.
    pub fn at_rest(p: Vector3<T>, r: Matrix3<T>) -> Self {
        State {
            p,
            v: Vector3::zeros(),
            r,
            omega: Vector3::zeros(),
        }
    }
}

impl State<f64> {
    /// The state with every component cast to another scalar (constant: zero derivative parts).
    pub fn cast<U: Real>(&self) -> State<U> {
        State {
            p: self.p.map(crate::lift),
            v: self.v.map(crate::lift),
            r: self.r.map(crate::lift),
            omega: self.omega.map(crate::lift),
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.p
            .iter()
            .chain(self.v.iter())
            .chain(self.r.iter())
            .chain(self.omega.iter())
            .all(|x| x.is_finite())
    }
}

/// The time derivative of a [`State`] in the form the Lie-group integrator uses:
/// ṗ, v̇, the body angular velocity ω = (RᵀṘ)^∨, and ω̇.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangent<T: Real> {
    pub p_dot: Vector3<T>,
    pub v_dot: Vector3<T>,
    pub omega: Vector3<T>,
    pub omega_dot: Vector3<T>,
}

/// Runs `$body` with `$n` bound to the rotor count, as a literal for the common counts (4, 6, 8) and
/// as the runtime value otherwise. The body is the one implementation; the literal arms only let the
/// compiler unroll and vectorise its loops over the rotors (the padded types are 12 long), with the
/// same operations in the same order, hence the same bits.
macro_rules! by_rotor_count {
    ($count:expr, $n:ident => $body:expr) => {
        match $count {
            4 => {
                let $n: usize = 4;
                $body
            }
            6 => {
                let $n: usize = 6;
                $body
            }
            8 => {
                let $n: usize = 8;
                $body
            }
            other => {
                let $n: usize = other;
                $body
            }
        }
    };
}
pub(crate) use by_rotor_count;

#[cfg(test)]
mod tests {
    use super::*;

    /// Finite means every component: one NaN or ∞ anywhere makes the state non-finite.
    #[test]
    fn one_non_finite_component_makes_the_state_non_finite() {
        let rest = State::at_rest(Vector3::zeros(), Matrix3::identity());
        assert!(rest.is_finite());
        for k in 0..4 {
            let mut s = rest;
            match k {
                0 => s.p.x = f64::NAN,
                1 => s.v.y = f64::INFINITY,
                2 => s.r[(2, 1)] = f64::NAN,
                _ => s.omega.z = f64::NEG_INFINITY,
            }
            assert!(!s.is_finite(), "{k}");
        }
    }
}
