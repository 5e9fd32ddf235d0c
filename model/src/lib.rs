//! The generically tilted multirotor (GTM) of the thesis, Ch. 2–5.
//!
//! One implementation of each formula, generic over the scalar where the controller and the
//! dynamics need it, so that `f64` and `num-dual` numbers run the same code.

pub mod allocation;
pub mod analysis;
#[cfg(feature = "quickcheck")]
pub mod arbitrary;
pub mod chart;
pub mod controller;
pub mod dynamics;
pub mod error;
pub mod gains;
pub mod integrator;
pub mod interval;
pub mod linearization;
pub mod platform;
pub mod scalar;
pub mod simulation;
pub mod so3;
pub mod state;

pub use allocation::Allocation;
pub use controller::{AttitudeLaw, ControlTerms, HoverController, HoverDirection, Reference};
pub use dynamics::Plant;
pub use error::ModelError;
pub use gains::Gains;
pub use platform::{Layout, MAX_ROTORS, Platform, Rotor};
pub use scalar::{Real, lift};
pub use state::{RotorVector, State, Tangent};
