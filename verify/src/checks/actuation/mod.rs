//! Ch. 3–4 actuation analysis and hoverability, Sec. 5.1's class, the feasibility remark of
//! Sec. 5.3.3, and the rotor-failure claim of Sec. 1.2 (citing [27]).
//!
//! The model decides each property once (`model::analysis`). These checks decide it again, from the
//! text's definitions, with independent code: ranks from nalgebra's SVD, kernels from the
//! pseudo-inverse projector, and our own linear programs (clarabel through `model::analysis::lp`,
//! formulated differently from the model's) whose solutions are re-verified as certificates.

use model::allocation::Allocation;
use model::analysis::lp::{LinearProgram, LpOutcome};
use model::analysis::{
    ActuationStructure, Analysis, Coupling, Decoupling, HoverOptions, failure_table,
};
use model::{HoverController, HoverDirection, Layout, Platform, Reference, Rotor, State};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use crate::checks::geometry::{Orientation, random_platform, random_platform_with};
use crate::checks::identity_on_samples;
use crate::checks::rank::{rank, rank_relative_to};
use crate::checks::sample::{dmat_json, rotation_by, unit_vector, vec_json};
use crate::judge::{AuditContext, Outcome};

// ---------------------------------------------------------------------------------------------
// Independent linear algebra
// ---------------------------------------------------------------------------------------------

fn pinv(m: &DMatrix<f64>) -> DMatrix<f64> {
    let s = m.singular_values().max();
    m.clone()
        .pseudo_inverse(1e-9 * s.max(f64::MIN_POSITIVE))
        .unwrap_or_else(|_| DMatrix::zeros(m.ncols(), m.nrows()))
}

/// The orthogonal projector onto ker F2: I − F2†F2.
fn kernel_projector(f2: &DMatrix<f64>) -> DMatrix<f64> {
    let n = f2.ncols();
    DMatrix::identity(n, n) - pinv(f2) * f2
}

/// The dimensions the definitions of Ch. 3 need, computed without the model's analysis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Dims {
    rank_f2: usize,
    rank_f: usize,
    dim_f: usize,
    dim_b: usize,
    /// 𝔉_A ⊆ 𝔉_B (Def 3.1.3's second form).
    fa_in_fb: bool,
}

fn stack(f1: &DMatrix<f64>, f2: &DMatrix<f64>) -> DMatrix<f64> {
    let n = f1.ncols();
    DMatrix::from_fn(6, n, |i, j| if i < 3 { f1[(i, j)] } else { f2[(i - 3, j)] })
}

fn dims(a: &Allocation) -> Dims {
    let s1 = a.f1.singular_values().max();
    let projector = kernel_projector(&a.f2);
    let f1b = &a.f1 * &projector;
    let f1a = &a.f1 - &f1b; // F1 (F2†F2): the image is 𝔉_A = Im(F1 A2).
    let dim_b = rank_relative_to(&f1b, s1, 1e-9);
    // 𝔉_A ⊆ 𝔉_B: the part of F1 A2 outside 𝔉_B vanishes.
    let qb = f1b.clone().svd(true, false);
    let u = qb.u.expect("U");
    let cols: Vec<usize> = (0..qb.singular_values.len())
        .filter(|&i| qb.singular_values[i] > 1e-9 * s1)
        .collect();
    let basis = DMatrix::from_fn(3, cols.len(), |i, j| u[(i, cols[j])]);
    let outside = &f1a - &basis * (basis.transpose() * &f1a);
    Dims {
        rank_f2: rank(&a.f2, 1e-9),
        rank_f: rank(&stack(&a.f1, &a.f2), 1e-9),
        dim_f: rank(&a.f1, 1e-9),
        dim_b,
        fa_in_fb: outside.norm() <= 1e-9 * s1,
    }
}

fn platform_json(p: &Platform) -> Value {
    json!(p.rotors.iter().map(|r| json!({ "position": r.position, "axis": r.axis, "c_f": r.thrust_coefficient, "c_tau": r.drag_coefficient, "k": r.direction, "thrust_max": if r.thrust_max.is_finite() { json!(r.thrust_max) } else { json!("inf") } })).collect::<Vec<_>>())
}

/// Random platforms with rank F2 = 3 and clean rank decisions (near-degenerate ones are skipped: a
/// rank decided by a singular value at 1e-9 says nothing about the definitions).
fn clean_platform(
    rng: &mut ChaCha8Rng,
    lo: usize,
    hi: usize,
) -> (Platform, Allocation, ActuationStructure) {
    loop {
        let p = random_platform(rng, lo, hi);
        let a = Allocation::new(&p);
        let s = ActuationStructure::of(&a);
        if s.f2.rank == 3 && !s.near_degenerate() {
            return (p, a, s);
        }
    }
}

fn v3(d: &DVector<f64>) -> Vector3<f64> {
    Vector3::new(d[0], d[1], d[2])
}

mod class;
mod hover;
mod lp;
mod platforms;
mod structure;

pub use class::*;
pub use hover::*;
use lp::*;
pub use platforms::*;
pub use structure::*;
