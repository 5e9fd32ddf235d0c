//! The Lyapunov analysis of thesis Ch. 6 and App. E as code: every quantity, every condition on
//! the multipliers c1, c2 and on the gains, and the improvements proposed in Sec. 8.2 (i)–(ii).
//!
//! Modules follow the thesis: [`quantities`] (Sec. 6.3–6.4), [`derivative`] (the right-hand
//! sides of (6.28), (6.40), (6.43), (6.57) and Sec. 6.5), [`conditions`] ((6.8)–(6.11), App. E,
//! Sec. 8.2 (i)), [`region`] (rate, (6.13), (6.14)), [`reproduction`] (the unstated parameters
//! of Sec. 7.2), [`tuning`] (Sec. 8.2 (ii)), [`synthesis`] (search of 𝒢), [`maps`] (Figs. 7.3–7.4),
//! [`exact`] (App. E in rational arithmetic) and [`report`] (what `hoverproof gains` prints).

// `!(x > 0.0)` is deliberate throughout: it is true for NaN, so a NaN fails the test it guards
// (`x <= 0.0` would let it through). Index loops over small fixed matrices read like the formulas.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod certified;
pub mod certify;
pub mod conditions;
pub mod derivative;
pub mod error;
pub mod exact;
pub mod linalg;
pub mod maps;
pub mod obstruction;
pub mod params;
pub mod plant;
pub mod quantities;
pub mod region;
pub mod report;
pub mod reproduction;
pub mod synthesis;
pub mod tuning;

#[cfg(test)]
pub(crate) mod test_support;

pub use error::BoundsError;
pub use params::AnalysisParams;
pub use plant::{PlantConstants, gamma};
pub use quantities::{Analysis, W2Variant};
