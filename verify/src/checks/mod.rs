//! The checks, one module per group of claims, one function per claim.
//!
//! A check is named after the label of its (first) claim — `(6.28)` → `eq_6_28`, `(D.6)` →
//! `eq_d_6`, `Prop 6.1` → `prop_6_1`, `Sec 5.3.1 Rb-maps-dstar-to-e3` →
//! `sec_5_3_1_rb_maps_dstar_to_e3` — and its `///` line starts with the label(s) it checks, so one
//! grep of a label finds it (`tests/check_names.rs` holds every registry entry to this). Helpers and
//! the `_with`/`_on` variants the negative controls call keep descriptive names. The larger groups
//! are directories split along the thesis's sections (`actuation/`, `admissibility/`, `flow/`,
//! `geometry/`, `lyapunov_matrices/`); a directory's `mod.rs` holds what its files share.
//!
//! A check is a [`crate::judge::CheckFn`]: `fn(&AuditContext) -> Outcome`. The sampling harnesses
//! (`identity_on_samples`, `inequality_on_samples`, the samplers of `sample`) live in the bottom
//! layer [`crate::judge`]; they are re-exported here so each check only says what to sample and
//! what to compare. Checks depend on `judge` only, never on the registry above them.

pub mod actuation;
pub mod admissibility;
pub mod attitude;
pub mod background;
pub mod certified;
pub mod controller;
pub mod coverage;
pub mod dynamics;
pub mod flow;
pub mod geometry;
pub mod lyapunov_algebra;
pub mod lyapunov_matrices;
pub mod manoeuvres;
pub mod misalignment;
pub mod numbers;
pub mod printed_controller;
pub mod proof_chain;
pub mod rank;
pub mod region;
pub mod skew;
pub mod text;
pub mod tilted_quadrotor;

pub use crate::judge::harness::{identity_on_samples, inequality_on_samples, rel};
pub use crate::judge::sample;
