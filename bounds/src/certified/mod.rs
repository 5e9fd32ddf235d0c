//! Certificates (issue 14, parts 5–6): sound arithmetic on the scalar claims of Ch. 6 / App. E
//! and on the thesis's own Lyapunov function near hover.
//!
//! * [`scalar`]: the one scalar trait (f64 and inari intervals) the claims are written against.
//! * [`ilinalg`]: interval matrices and the interval-Cholesky proof of positive definiteness.
//! * [`admissible`]: the (c1, c2) intervals (6.8)–(6.10) enclosed in interval arithmetic.
//! * [`equilibrium`]: the Krawczyk box around the exact equilibrium of the chart closed loop.
//! * [`hover_quadratic`]: the Hessian of V (6.15)–(6.17) at hover and V̇'s quadratic form.
//! * [`prover`], [`claims`]: interval branch-and-bound and the scalar forms of the claims;
//!   [`sandwich`] ((6.44), (6.48), (6.54), (6.57)) and [`psi_bounds`] ((6.49), (6.51)–(6.53)) hold
//!   the tight ones, proved in factored form.
//! * [`thesis_v`]: Sec. 8.2 / Prop 6.1 — does any admissible (c1, c2, κ) make V decrease near
//!   hover? A certified answer either way.

pub mod admissible;
pub mod claims;
pub mod equilibrium;
pub mod hover_quadratic;
#[cfg(test)]
mod identities;
pub mod ilinalg;
pub mod prover;
pub mod psi_bounds;
pub mod sandwich;
pub mod scalar;
pub mod thesis_v;

pub use thesis_v::{LmiVerdict, ThesisVVerdict, thesis_v_near_hover};
