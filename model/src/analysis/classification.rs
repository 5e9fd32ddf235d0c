//! Actuation structure and classification, thesis Ch. 3: (3.1)–(3.8), Def. 3.1–3.2, Table 3.1, (6.26).
//!
//! Under (3.1) rank F2 = 3 the input space splits as Im(F2ᵀ) ⊕ ker F2; T = [A2 B2] (3.2)–(3.3) is built
//! from orthonormal bases of the two, so T is orthogonal. The force space 𝔉 = Im F1 splits into the
//! spurious part 𝔉_A = Im(F1 A2) and the free part 𝔉_B = Im(F1 B2) (3.5); their dimensions decide
//! Def. 3.1 (FC/PC/FD) and Def. 3.2 (D1/D2/D3, SD1/SD2). When (3.1) fails the decomposition is still
//! computed (A2 then has rank F2 < 3 columns) but no class is assigned.

use nalgebra::DMatrix;

use super::rank::{RankDecision, column_space_basis};
use crate::allocation::{Allocation, kernel_basis, row_space_basis};

/// A subspace of ℝ³ in the force space: its dimension (with the evidence) and an orthonormal basis.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceSubspace {
    /// dim and the singular values that decided it (relative to σ_max(F1)).
    pub decision: RankDecision,
    /// Orthonormal basis as columns (3 × dim).
    pub basis: DMatrix<f64>,
}

impl ForceSubspace {
    fn image(m: &DMatrix<f64>, reference: f64) -> Self {
        ForceSubspace {
            decision: RankDecision::relative_to(m, reference),
            basis: column_space_basis(m, reference),
        }
    }
    /// The dimension.
    pub fn dim(&self) -> usize {
        self.decision.rank
    }
}

/// Def. 3.1, the first classification.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Coupling {
    /// FC: dim 𝔉_B = 0, F1 B2 = 0.
    FullyCoupled,
    /// PC: 1 ≤ dim 𝔉_B < 3 and 𝔉_B ⊊ 𝔉.
    PartiallyCoupled,
    /// FD: 𝔉_B = 𝔉 (equivalently 𝔉_A ⊆ 𝔉_B).
    FullyDecoupled,
}

impl Coupling {
    /// The thesis's abbreviation.
    pub fn abbreviation(self) -> &'static str {
        match self {
            Coupling::FullyCoupled => "FC",
            Coupling::PartiallyCoupled => "PC",
            Coupling::FullyDecoupled => "FD",
        }
    }
}

/// Def. 3.2, the second classification, by dim 𝔉_B.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Decoupling {
    /// dim 𝔉_B = 0: no decoupled direction (not D1).
    NoDecoupledDirection,
    /// SD1: dim 𝔉_B = 1 (D1, not D2).
    SingleDirection,
    /// SD2: dim 𝔉_B = 2 (D1 and D2, not D3).
    SinglePlane,
    /// D3: dim 𝔉_B = 3, fully actuated.
    FullyActuated,
}

impl Decoupling {
    fn from_dim(dim_b: usize) -> Self {
        match dim_b {
            0 => Decoupling::NoDecoupledDirection,
            1 => Decoupling::SingleDirection,
            2 => Decoupling::SinglePlane,
            _ => Decoupling::FullyActuated,
        }
    }
    /// The thesis's abbreviation ("none" when dim 𝔉_B = 0).
    pub fn abbreviation(self) -> &'static str {
        match self {
            Decoupling::NoDecoupledDirection => "none",
            Decoupling::SingleDirection => "SD1",
            Decoupling::SinglePlane => "SD2",
            Decoupling::FullyActuated => "D3",
        }
    }
    /// D1: dim 𝔉_B ≥ 1.
    pub fn d1(self) -> bool {
        self != Decoupling::NoDecoupledDirection
    }
    /// D2: dim 𝔉_B ≥ 2.
    pub fn d2(self) -> bool {
        matches!(self, Decoupling::SinglePlane | Decoupling::FullyActuated)
    }
    /// D3: dim 𝔉_B = 3.
    pub fn d3(self) -> bool {
        self == Decoupling::FullyActuated
    }
}

/// The cells of Table 3.1, indexed by dim 𝔉_B and whether 𝔉_B = 𝔉.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TableCell {
    /// dim 𝔉_B = 0, 𝔉_B ⊊ 𝔉.
    Fc,
    /// dim 𝔉_B = 1, 𝔉_B ⊊ 𝔉.
    PcSd1,
    /// dim 𝔉_B = 2, 𝔉_B ⊊ 𝔉.
    PcSd2,
    /// dim 𝔉_B = 1, 𝔉_B = 𝔉.
    FdSd1,
    /// dim 𝔉_B = 2, 𝔉_B = 𝔉.
    FdSd2,
    /// dim 𝔉_B = 3 (then 𝔉_B = 𝔉 = ℝ³).
    D3Fd,
    /// The grey cells: (dim 𝔉_B = 0, 𝔉_B = 𝔉) and (dim 𝔉_B = 3, 𝔉_B ⊊ 𝔉).
    NotApplicable,
}

/// Table 3.1 as printed: the cell for a given dim 𝔉_B and relation 𝔉_B = 𝔉.
pub fn table_3_1(dim_b: usize, free_equals_force_space: bool) -> TableCell {
    match (dim_b, free_equals_force_space) {
        (0, false) => TableCell::Fc,
        (1, false) => TableCell::PcSd1,
        (2, false) => TableCell::PcSd2,
        (1, true) => TableCell::FdSd1,
        (2, true) => TableCell::FdSd2,
        (3, true) => TableCell::D3Fd,
        _ => TableCell::NotApplicable,
    }
}

/// The classification of a GTM satisfying (3.1).
#[derive(Clone, Debug, PartialEq)]
pub struct Classification {
    /// Def. 3.1.
    pub coupling: Coupling,
    /// Def. 3.2.
    pub decoupling: Decoupling,
    /// The Table 3.1 cell the dimensions fall in (never N/A for a computed platform; tested).
    pub cell: TableCell,
    /// Which dimensions decided it, in words.
    pub reason: String,
}

/// Everything Ch. 3 computes about one platform.
#[derive(Clone, Debug, PartialEq)]
pub struct ActuationStructure {
    /// rank F1 (relative to σ_max(F1)).
    pub f1: RankDecision,
    /// rank F2 (relative to σ_max(F2)).
    pub f2: RankDecision,
    /// rank F, F = [F1; F2] (relative to σ_max(F); F mixes N and N m, so this is unit-dependent).
    pub f: RankDecision,
    /// A2: orthonormal basis of Im(F2ᵀ), n × rank F2 (3.3).
    pub a2: DMatrix<f64>,
    /// B2: orthonormal basis of ker F2, n × (n − rank F2) (3.3).
    pub b2: DMatrix<f64>,
    /// 𝔉 = Im F1 (3.5).
    pub force_space: ForceSubspace,
    /// 𝔉_A = Im(F1 A2), the spurious-force space (3.5).
    pub spurious_force_space: ForceSubspace,
    /// 𝔉_B = Im(F1 B2), the free-force space (3.5).
    pub free_force_space: ForceSubspace,
    /// ‖(I − Q_B Q_Bᵀ) F1 A2‖ / σ_max(F1): how far 𝔉_A sticks out of 𝔉_B (0 ⇔ 𝔉_A ⊆ 𝔉_B, Def. 3.1.3).
    pub spurious_outside_free: f64,
    /// (6.26): γ = σ_max(F1)/σ_min(F2); None when rank F2 < 3 (σ_min(F2) = 0).
    pub gamma: Option<f64>,
    /// Def. 3.1/3.2; None when (3.1) fails.
    pub classification: Option<Classification>,
    /// What the analysis could not say, in words (empty when (3.1) holds).
    pub caveats: Vec<String>,
}

impl ActuationStructure {
    /// Computes the Ch. 3 structure of an allocation.
    pub fn of(alloc: &Allocation) -> Self {
        let n = alloc.n();
        let f1 = RankDecision::of(&alloc.f1);
        let f2 = RankDecision::of(&alloc.f2);
        let f = RankDecision::of(&alloc.f());
        let a2 = row_space_basis(&alloc.f2);
        let b2 = kernel_basis(&alloc.f2);
        let scale = f1.reference;
        let f1a2 = &alloc.f1 * &a2;
        let f1b2 = &alloc.f1 * &b2;
        let force_space = ForceSubspace::image(&alloc.f1, scale);
        let spurious_force_space = ForceSubspace::image(&f1a2, scale);
        let free_force_space = ForceSubspace::image(&f1b2, scale);
        let qb = &free_force_space.basis;
        let outside = &f1a2 - qb * (qb.transpose() * &f1a2);
        let spurious_outside_free = if scale > 0.0 && outside.ncols() > 0 {
            outside.norm() / scale
        } else {
            0.0
        };
        let gamma = (f2.rank == 3).then(|| f1.reference / f2.singular_values[2]);
        let mut caveats = Vec::new();
        let classification = if f2.rank == 3 {
            Some(classify(&force_space, &free_force_space))
        } else {
            caveats.push(format!(
                "rank F2 = {} < 3: (3.1) fails, so Def. 3.1/3.2 do not apply and no class is assigned; \
                 moments outside the {}-dimensional Im F2 cannot be produced. 𝔉, 𝔉_A and 𝔉_B are still \
                 computed with A2 spanning Im(F2ᵀ) and B2 spanning the {}-dimensional ker F2.",
                f2.rank,
                f2.rank,
                n - f2.rank
            ));
            None
        };
        if n < 4 {
            caveats.push(format!(
                "n = {n} < 4 rotors: outside the thesis class (Sec. 5.1); Prop 4.4 rules out static hover"
            ));
        }
        ActuationStructure {
            f1,
            f2,
            f,
            a2,
            b2,
            force_space,
            spurious_force_space,
            free_force_space,
            spurious_outside_free,
            gamma,
            classification,
            caveats,
        }
    }

    /// (3.2): T = [A2 B2], n × n and orthogonal by construction.
    pub fn t(&self) -> DMatrix<f64> {
        let n = self.a2.nrows();
        let mut t = DMatrix::zeros(n, self.a2.ncols() + self.b2.ncols());
        t.view_mut((0, 0), (n, self.a2.ncols())).copy_from(&self.a2);
        t.view_mut((0, self.a2.ncols()), (n, self.b2.ncols()))
            .copy_from(&self.b2);
        t
    }

    /// True if any rank decision of this analysis is near-degenerate (see [`RankDecision`]).
    pub fn near_degenerate(&self) -> bool {
        [
            &self.f1,
            &self.f2,
            &self.f,
            &self.force_space.decision,
            &self.spurious_force_space.decision,
            &self.free_force_space.decision,
        ]
        .iter()
        .any(|d| d.near_degenerate)
    }
}

/// Def. 3.1 and 3.2 from the dimensions. 𝔉_B ⊆ 𝔉 always (Im F1 B2 ⊆ Im F1), so 𝔉_B = 𝔉 ⇔ equal dims.
fn classify(force: &ForceSubspace, free: &ForceSubspace) -> Classification {
    let (dim_f, dim_b) = (force.dim(), free.dim());
    let equal = dim_b == dim_f;
    let decoupling = Decoupling::from_dim(dim_b);
    let (coupling, why) = if dim_b == 0 {
        (
            Coupling::FullyCoupled,
            "dim 𝔉_B = 0, i.e. F1 B2 = 0 (Def. 3.1.1)".to_string(),
        )
    } else if equal {
        (
            Coupling::FullyDecoupled,
            format!("dim 𝔉_B = dim 𝔉 = {dim_f}, so 𝔉_B = 𝔉 (Def. 3.1.3)"),
        )
    } else {
        (
            Coupling::PartiallyCoupled,
            format!("1 ≤ dim 𝔉_B = {dim_b} < dim 𝔉 = {dim_f}, so 𝔉_B ⊊ 𝔉 (Def. 3.1.2)"),
        )
    };
    let reason = format!(
        "{why}; dim 𝔉_B = {dim_b} gives {} (Def. 3.2)",
        decoupling.abbreviation()
    );
    Classification {
        coupling,
        decoupling,
        cell: table_3_1(dim_b, equal),
        reason,
    }
}
