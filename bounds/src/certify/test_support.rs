//! Fixtures shared by the certifier's unit tests and its diagnostics (`bounds/examples/certify_diagnostics.rs`).

use super::imat::Mat;
use super::lyapunov::{certify_les, slowest_rate};
use super::{CertifyOptions, weights};
use model::chart::ChartLoop;
use model::{HoverController, Reference};
use nalgebra::{SVector, SymmetricEigen, Vector3};

/// The thesis closed loop's chart, Lᵀ of the certified P for Q = diag of the four block weights, and
/// the default λ for that P (as [`super::certify`] chooses it).
pub fn thesis_setup(q_blocks: [f64; 4]) -> (ChartLoop, Mat, f64) {
    let c = HoverController::thesis();
    let chart = ChartLoop::new(&c, &Reference::hover_at(Vector3::zeros()));
    let a = ChartLoop::midpoint(&chart.jacobian_at_hover().unwrap());
    let o = CertifyOptions::default();
    let q = Mat::from_diagonal(&SVector::from(weights::q_of_blocks(q_blocks)));
    let alpha = o.shift_fraction * slowest_rate(&a).max(0.0);
    let les = certify_les(&chart, &q, alpha).unwrap();
    let p = les.p();
    let lam_max = SymmetricEigen::new(p).eigenvalues.max();
    let lambda = o.lambda_fraction * (2.0 * alpha + q.diagonal().min() / lam_max);
    (chart, les.l.transpose(), lambda)
}
