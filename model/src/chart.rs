//! (2.22) under (5.4)–(5.17) with rotor saturation, in chart coordinates around hover: the closed loop
//! the certificates of `bounds::certify` are about.
//!
//! Coordinates x = (e_p, v, η, ω) ∈ ℝ¹² around the hover equilibrium of a constant reference
//! (p_r, r̂1): e_p = p − p_r, v, ω as in (2.22), and η the Cayley (Gibbs / Rodrigues-parameter) chart of
//! the attitude, R = R_eq · cay(η), cay(η) = I + 2/(1 + ‖η‖²) (S(η) + S(η)²), where R_eq = R_d(0, 0) is
//! the desired attitude at rest at p_r. η = tan(θ/2) n̂ for a rotation by θ about n̂ relative to
//! R_eq, valid for every θ < π. With Ṙ = R S(ω) and R_eq constant, η̇ = ½ (I + S(η) + η ηᵀ) ω.
//!
//! The field is algebraic (+ − × ÷ and the sqrt inside the norms of (5.5)), so it runs soundly on the
//! interval scalar [`crate::interval::Iv`] and the interval dual numbers [`crate::interval::IvDual`]:
//! no transcendental function is called. The law is the thesis's (5.10): τ_r needs no ω_d (the
//! desired angular velocity (D.6) enters only Lee's (5.24) and the simulator's logs), so the
//! continuous-time field has no backward difference in it. The input is saturated per rotor as in
//! the simulator ([`crate::Plant::saturate`]).

use inari::Interval;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::controller::{ControlFlags, HoverController, Reference};
use crate::interval::{Events, Iv, IvDual, certified};
use crate::scalar::{Real, lift};
use crate::so3::skew;
use crate::state::State;

/// The dimension of the chart.
pub const DIM: usize = 12;

/// cay(η) = I + 2/(1 + ‖η‖²) (S(η) + S(η)²).
#[inline]
pub fn cayley<T: Real>(eta: &Vector3<T>) -> Matrix3<T> {
    let s = skew(eta);
    let k = lift::<T>(2.0) / (T::one() + eta.norm_squared());
    Matrix3::identity() + (s + s * s) * k
}

/// η̇ = ½ (I + S(η) + η ηᵀ) ω: the Cayley-chart kinematics of Ṙ = R S(ω).
#[inline]
pub fn cayley_rate<T: Real>(eta: &Vector3<T>, omega: &Vector3<T>) -> Vector3<T> {
    (omega + eta.cross(omega) + eta * eta.dot(omega)) * lift::<T>(0.5)
}

/// The state (p, v, R, ω) at chart point x.
pub fn state_at<T: Real>(
    reference: &Reference<T>,
    r_eq: &Matrix3<T>,
    x: &SVector<T, 12>,
) -> State<T> {
    State {
        p: reference.position + Vector3::new(x[0], x[1], x[2]),
        v: Vector3::new(x[3], x[4], x[5]),
        r: r_eq * cayley(&Vector3::new(x[6], x[7], x[8])),
        omega: Vector3::new(x[9], x[10], x[11]),
    }
}

/// (2.22) under (5.4)–(5.17), saturated, in the chart: ẋ = (v, v̇, η̇, ω̇).
pub fn chart_field<T: Real>(
    c: &HoverController<T>,
    reference: &Reference<T>,
    r_eq: &Matrix3<T>,
    x: &SVector<T, 12>,
) -> SVector<T, 12> {
    let s = state_at(reference, r_eq, x);
    let u = c.plant.saturate(&c.control(&s, reference));
    let d = c.plant.derivative(&s, &u);
    let eta = Vector3::new(x[6], x[7], x[8]);
    let eta_dot = cayley_rate(&eta, &s.omega);
    let mut out = SVector::<T, 12>::zeros();
    out.fixed_rows_mut::<3>(0).copy_from(&d.p_dot);
    out.fixed_rows_mut::<3>(3).copy_from(&d.v_dot);
    out.fixed_rows_mut::<3>(6).copy_from(&eta_dot);
    out.fixed_rows_mut::<3>(9).copy_from(&d.omega_dot);
    out
}

/// A 12 × 12 matrix of intervals, row-major: `m[i][j]` encloses ∂f_i/∂x_j.
pub type IntervalMatrix = [[Interval; DIM]; DIM];

/// The closed loop in chart coordinates, with the controller precomputed in f64, in the interval
/// scalar and in the interval dual numbers.
#[derive(Clone, Debug)]
pub struct ChartLoop {
    /// The f64 controller.
    pub controller: HoverController<f64>,
    /// The constant reference.
    pub reference: Reference<f64>,
    /// R_eq = R_d at rest at p_r (f64; the chart is defined with this matrix as given).
    pub r_eq: Matrix3<f64>,
    iv: Box<(HoverController<Iv>, Reference<Iv>, Matrix3<Iv>)>,
    dual: Box<(
        HoverController<IvDual<12>>,
        Reference<IvDual<12>>,
        Matrix3<IvDual<12>>,
    )>,
}

impl ChartLoop {
    /// The chart closed loop of `controller` around hovering at `reference`.
    pub fn new(controller: &HoverController<f64>, reference: &Reference<f64>) -> Self {
        let mut flags = ControlFlags::default();
        let at_rest = State::at_rest(reference.position, Matrix3::identity());
        let (_, r_eq) = controller.desired_attitude(&at_rest, reference, &mut flags);
        ChartLoop {
            controller: *controller,
            reference: *reference,
            r_eq,
            iv: Box::new((controller.cast(), reference.cast(), r_eq.map(lift))),
            dual: Box::new((controller.cast(), reference.cast(), r_eq.map(lift))),
        }
    }

    /// f(x) in f64.
    pub fn field(&self, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        chart_field(&self.controller, &self.reference, &self.r_eq, x)
    }

    /// An enclosure of {f(x) : x ∈ B}, or the events that void it.
    pub fn field_enclosure(&self, b: &[Interval; DIM]) -> Result<[Interval; DIM], Events> {
        let (c, r, q) = &*self.iv;
        let x = SVector::<Iv, 12>::from_fn(|i, _| Iv::constant(b[i]));
        let fx = certified(|| chart_field(c, r, q, &x))?;
        Ok(std::array::from_fn(|i| fx[i].re))
    }

    /// An enclosure of the values {f(x)} and of the Jacobians {Df(x)} over the box B, by one evaluation
    /// in the interval dual numbers, or the events that void it.
    pub fn jacobian_enclosure(
        &self,
        b: &[Interval; DIM],
    ) -> Result<([Interval; DIM], IntervalMatrix), Events> {
        let (c, r, q) = &*self.dual;
        let x = SVector::<IvDual<12>, 12>::from_fn(|i, _| IvDual::variable(b[i], i));
        let fx = certified(|| chart_field(c, r, q, &x))?;
        let values = std::array::from_fn(|i| fx[i].re);
        let jac = std::array::from_fn(|i| fx[i].d);
        Ok((values, jac))
    }

    /// f in the interval scalar at `x` (unchecked: wrap the call in [`certified`]).
    pub fn interval_field(&self, x: &SVector<Iv, 12>) -> SVector<Iv, 12> {
        let (c, r, q) = &*self.iv;
        chart_field(c, r, q, x)
    }

    /// f in the interval dual numbers at `x` (unchecked: wrap the call in [`certified`]); compose
    /// with a change of coordinates to get enclosures of derivatives in other coordinates.
    pub fn dual_field(&self, x: &SVector<IvDual<12>, 12>) -> SVector<IvDual<12>, 12> {
        let (c, r, q) = &*self.dual;
        chart_field(c, r, q, x)
    }

    /// The rigorous enclosure of the Jacobian at hover x = 0 (a box of width zero: only rounding
    /// widens it).
    pub fn jacobian_at_hover(&self) -> Result<IntervalMatrix, Events> {
        let zero = crate::interval::point(0.0);
        self.jacobian_enclosure(&[zero; DIM]).map(|(_, j)| j)
    }

    /// The midpoint f64 matrix of an interval matrix.
    pub fn midpoint(m: &IntervalMatrix) -> SMatrix<f64, 12, 12> {
        SMatrix::from_fn(|i, j| m[i][j].mid())
    }
}

#[cfg(test)]
mod tests;
