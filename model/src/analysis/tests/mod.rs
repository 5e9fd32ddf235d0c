//! Tests of the Ch. 3 analysis (structure, classification, rank) and the fixtures they share with
//! the Ch. 4 tests in `hover`.

use super::*;
use crate::allocation::{Allocation, rank};
use crate::platform::{Layout, Rotor};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

mod hover;

/// A deterministic generator for the random-platform tests (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// A random platform: n rotors in the plane (Sec. 2.3 footnote) or in space, random axes (mostly
/// upward), coefficients and directions; one in four has all axes parallel (a collinear multirotor).
fn random_platform(rng: &mut Rng, n: usize) -> Platform {
    let collinear = rng.next() < 0.25;
    let planar = rng.next() < 0.5;
    let rotors = (0..n)
        .map(|_| {
            let th = rng.range(0.0, std::f64::consts::TAU);
            let l = rng.range(0.1, 0.6);
            let z = if planar { 0.0 } else { rng.range(-0.1, 0.1) };
            let axis = if collinear {
                [0.0, 0.0, 1.0]
            } else {
                [
                    rng.range(-0.7, 0.7),
                    rng.range(-0.7, 0.7),
                    rng.range(0.2, 1.0),
                ]
            };
            Rotor {
                position: [l * th.cos(), l * th.sin(), z],
                axis,
                thrust_coefficient: rng.range(0.005, 0.02),
                drag_coefficient: rng.range(0.0005, 0.004),
                direction: if rng.next() < 0.5 { 1 } else { -1 },
                thrust_min: 0.0,
                thrust_max: rng.range(5.0, 20.0),
            }
        })
        .collect();
    Platform::new(
        "random",
        rng.range(0.5, 3.0),
        Matrix3::identity() * 0.05,
        9.81,
        rotors,
    )
    .unwrap()
}

/// A rotor at `position` spinning about `axis` (c_f 0.01, c⁺_τ 0.002, thrust 0–15 N), CCW for even
/// `i`, CW for odd.
fn rotor(position: [f64; 3], axis: [f64; 3], i: usize) -> Rotor {
    Rotor {
        position,
        axis,
        thrust_coefficient: 0.01,
        drag_coefficient: 0.002,
        direction: if i.is_multiple_of(2) { 1 } else { -1 },
        thrust_min: 0.0,
        thrust_max: 15.0,
    }
}

fn layout(n: usize, alpha: f64, beta: f64, phi: f64) -> Layout {
    Layout {
        n,
        arm_length: 0.5,
        phi_deg: phi,
        alpha_deg: alpha,
        beta_deg: beta,
        thrust_coefficient: 0.01,
        drag_coefficient: 0.002,
        directions: None,
        thrust_min: 0.0,
        thrust_max: 15.0,
    }
}

fn from_layout(l: &Layout) -> Platform {
    Platform::from_layout("p", 1.0, Matrix3::identity() * 0.05, 9.81, l).unwrap()
}

fn example(name: &str) -> Platform {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/platforms")
        .join(format!("{name}.toml"));
    Platform::from_file(&path).unwrap()
}

#[test]
fn thesis_quadrotor_sec_7_2() {
    let p = Platform::thesis_quadrotor();
    let a = Analysis::of(&p);
    let s = &a.structure;
    // Sec. 7.2: rank F1 = 3 ("≥ 2"), rank F2 = 3, rank F = 4.
    assert_eq!((s.f1.rank, s.f2.rank, s.f.rank), (3, 3, 4));
    assert!(!a.near_degenerate());
    let c = s.classification.as_ref().unwrap();
    assert_eq!(
        (c.coupling, c.decoupling, c.cell),
        (
            Coupling::PartiallyCoupled,
            Decoupling::SingleDirection,
            TableCell::PcSd1
        )
    );
    assert!(a.hover.statically_hoverable && a.hover.definition_4_4);
    let h = a.hover.solution.as_ref().unwrap();
    // (7.4) b̂ = ½[1 1 1 1] and (7.5) d* = e3.
    for i in 0..4 {
        assert!((h.b_hat[i] - 0.5).abs() < 1e-12, "{}", h.b_hat);
    }
    assert!((h.d_star - Vector3::z()).norm() < 1e-12);
    // (4.7): δ = mg/‖F1 b̂‖.
    let f1b = (&a.allocation.f1 * &h.b_hat).norm();
    assert!((h.delta - p.mass * p.gravity / f1b).abs() < 1e-9 * h.delta);
    let gamma = s.gamma.unwrap();
    println!(
        "thesis quadrotor: γ = {gamma}, δ = {}, hover input {}, margin {}",
        h.delta, h.hover_input, h.margin
    );
    assert!((gamma - s.f1.singular_values[0] / s.f2.singular_values[2]).abs() < 1e-15);
}

#[test]
fn t_is_orthogonal_and_splits_f2_as_3_4_to_3_6() {
    let a = Analysis::of(&Platform::thesis_quadrotor());
    let t = a.structure.t();
    assert!((t.transpose() * &t - DMatrix::identity(4, 4)).norm() < 1e-13);
    let f2 = &a.allocation.f2;
    assert!((f2 * &a.structure.b2).norm() < 1e-15, "τ_c^B = 0 (3.6)");
    let f2a2 = f2 * &a.structure.a2;
    assert_eq!(rank(&f2a2), 3, "F2 A2 invertible (footnote of Sec. 3)");
}

#[test]
fn d3_iff_rank_f_is_6_on_standard_and_random_platforms() {
    // (3.7)–(3.8): under (3.1), rank F = 3 + dim 𝔉_B, hence D3 ⇔ rank F = 6.
    let mut platforms: Vec<Platform> = [
        "thesis_quadrotor",
        "standard_quadrotor",
        "standard_hexarotor",
        "star_hexarotor_tilted",
        "y_hexarotor",
        "tilted_pentarotor",
    ]
    .iter()
    .map(|n| example(n))
    .collect();
    let mut rng = Rng(7);
    for _ in 0..300 {
        let n = 4 + (rng.next() * 7.0) as usize;
        platforms.push(random_platform(&mut rng, n));
    }
    let (mut d3, mut not_d3) = (0, 0);
    for p in &platforms {
        let s = ActuationStructure::of(&Allocation::new(p));
        let Some(c) = &s.classification else { continue };
        assert_eq!(s.f.rank, 3 + s.free_force_space.dim(), "{p:?}");
        assert_eq!(c.decoupling.d3(), s.f.rank == 6);
        if c.decoupling.d3() {
            d3 += 1
        } else {
            not_d3 += 1
        }
    }
    assert!(
        d3 > 10 && not_d3 > 10,
        "both sides exercised: {d3} D3, {not_d3} not"
    );
}

#[test]
fn table_3_1_na_cells_are_never_produced() {
    assert_eq!(table_3_1(0, true), TableCell::NotApplicable);
    assert_eq!(table_3_1(3, false), TableCell::NotApplicable);
    let mut rng = Rng(11);
    let mut seen = std::collections::HashSet::new();
    for _ in 0..600 {
        let n = 1 + (rng.next() * 10.0) as usize;
        let s = ActuationStructure::of(&Allocation::new(&random_platform(&mut rng, n)));
        let (dim_f, dim_a, dim_b) = (
            s.force_space.dim(),
            s.spurious_force_space.dim(),
            s.free_force_space.dim(),
        );
        // Sec. 3: 1 ≤ dim 𝔉 ≤ 3, 𝔉_B ⊆ 𝔉, 𝔉 = 𝔉_A + 𝔉_B.
        assert!(
            (1..=3).contains(&dim_f) && dim_b <= dim_f && dim_a <= dim_f && dim_f <= dim_a + dim_b
        );
        assert_eq!(dim_f, s.f1.rank);
        let Some(c) = s.classification else {
            assert!(s.f2.rank < 3 && !s.caveats.is_empty());
            continue;
        };
        assert_ne!(c.cell, TableCell::NotApplicable);
        // Def. 3.1.3's two forms agree: 𝔉_B = 𝔉 ⇔ 𝔉_A ⊆ 𝔉_B.
        let fd = c.coupling == Coupling::FullyDecoupled;
        assert_eq!(
            fd,
            s.spurious_outside_free < 1e-9,
            "{}",
            s.spurious_outside_free
        );
        // The cell agrees with the two definitions.
        let expected = match (c.coupling, c.decoupling) {
            (Coupling::FullyCoupled, Decoupling::NoDecoupledDirection) => TableCell::Fc,
            (Coupling::PartiallyCoupled, Decoupling::SingleDirection) => TableCell::PcSd1,
            (Coupling::PartiallyCoupled, Decoupling::SinglePlane) => TableCell::PcSd2,
            (Coupling::FullyDecoupled, Decoupling::SingleDirection) => TableCell::FdSd1,
            (Coupling::FullyDecoupled, Decoupling::SinglePlane) => TableCell::FdSd2,
            (Coupling::FullyDecoupled, Decoupling::FullyActuated) => TableCell::D3Fd,
            other => panic!("Def. 3.1/3.2 combination outside Table 3.1: {other:?}"),
        };
        assert_eq!(c.cell, expected);
        seen.insert(c.cell);
    }
    assert!(seen.len() >= 5, "most cells exercised: {seen:?}");
}

/// Table 3.1's FD & SD2 cell: six rotors whose axes all lie in the x–z plane (tilted about y by
/// ±20°, ±35°, ±50°) span 𝔉 = that plane, and ker F2 (dimension 3) reaches all of it: 𝔉_B = 𝔉 with
/// dim 𝔉_B = 2. (The random platforms of the cell test never land in this cell.)
#[test]
fn coplanar_rotor_axes_give_table_3_1_fd_sd2() {
    let tilts = [20.0f64, -35.0, 50.0, -20.0, 35.0, -50.0];
    let rotors = (0..6)
        .map(|i| {
            let (th, a) = (
                i as f64 * std::f64::consts::TAU / 6.0,
                tilts[i].to_radians(),
            );
            rotor(
                [0.5 * th.cos(), 0.5 * th.sin(), 0.0],
                [a.sin(), 0.0, a.cos()],
                i,
            )
        })
        .collect();
    let p = Platform::new("coplanar", 1.0, Matrix3::identity() * 0.05, 9.81, rotors).unwrap();
    let s = ActuationStructure::of(&Allocation::new(&p));
    assert_eq!((s.force_space.dim(), s.free_force_space.dim()), (2, 2));
    let c = s.classification.expect("rank F2 = 3");
    assert_eq!(c.cell, TableCell::FdSd2);
}

#[test]
fn collinear_multirotors_3_9_to_3_11() {
    for name in ["standard_quadrotor", "standard_hexarotor"] {
        let a = Analysis::of(&example(name));
        let s = &a.structure;
        assert_eq!(s.f1.rank, 1, "(3.9)");
        assert_eq!(s.f2.rank, 3);
        assert!(
            (&a.allocation.f1 * &s.a2).norm() < 1e-15,
            "(3.11) F1 A2 = 0"
        );
        assert!(
            (&a.allocation.f2 * a.allocation.f1.transpose()).norm() < 1e-15,
            "F2 F1ᵀ = 0"
        );
        let c = s.classification.as_ref().unwrap();
        assert_eq!(c.cell, TableCell::FdSd1, "{name}: FD & SD1");
        assert!((s.free_force_space.basis.column(0).abs() - Vector3::z()).norm() < 1e-12);
    }
    // Negative control: unbalanced thrust coefficients break (3.11) (F1 A2 ≠ 0) — yet the platform stays
    // FD because 𝔉_A ⊆ 𝔉 = span{e3} = 𝔉_B. (Also a counterexample to "no spurious force iff F1 F2† = 0".)
    let mut p = example("standard_quadrotor");
    p.rotors[0].thrust_coefficient = 0.02;
    let a = Analysis::of(&p);
    assert!((&a.allocation.f1 * &a.structure.a2).norm() > 1e-4);
    assert_eq!(
        a.structure.classification.unwrap().coupling,
        Coupling::FullyDecoupled
    );
}

#[test]
fn tilted_quadrotor_statements_after_3_13() {
    // The model's (2.4) matches (3.12)–(3.13) with α → −α (see allocation.rs), so the thesis angle α
    // is built as alpha_deg = −α.
    let r: f64 = 0.5 * 0.01 / 0.002;
    let structure = |alpha_thesis: f64| {
        ActuationStructure::of(&Allocation::new(&from_layout(&layout(
            4,
            -alpha_thesis.to_degrees(),
            0.0,
            0.0,
        ))))
    };
    let special = [(1.0 / r).atan(), -r.atan()];
    for k in -18..=18 {
        let alpha = f64::from(k) * 5f64.to_radians();
        let s = structure(alpha);
        let (sa, ca) = alpha.sin_cos();
        if sa.abs() < 1e-12 {
            assert_eq!(s.force_space.dim(), 1);
            assert!(
                (s.force_space.basis.column(0).abs() - Vector3::z()).norm() < 1e-12,
                "𝔉 = span{{e3}}"
            );
        } else if ca.abs() < 1e-12 {
            assert_eq!(s.force_space.dim(), 2);
            assert!(
                s.force_space.basis.row(2).norm() < 1e-12,
                "𝔉 = span{{e1, e2}}"
            );
        } else {
            assert_eq!(s.force_space.dim(), 3, "𝔉 = ℝ³");
        }
        if special.iter().any(|a| (a - alpha).abs() < 1e-9) {
            continue;
        }
        assert_eq!(s.f2.rank, 3, "α = {alpha}");
        let c = s.classification.unwrap();
        let expected = if ca.abs() < 1e-12 {
            Coupling::FullyCoupled
        } else if sa.abs() < 1e-12 {
            Coupling::FullyDecoupled
        } else {
            Coupling::PartiallyCoupled
        };
        assert_eq!(c.coupling, expected, "α = {}°", alpha.to_degrees());
        if ca.abs() > 1e-12 {
            assert_eq!(c.decoupling, Decoupling::SingleDirection, "SD1 along e3");
            assert!((s.free_force_space.basis.column(0).abs() - Vector3::z()).norm() < 1e-9);
        }
    }
    // tan α = 1/r ⇒ rank F2 = 2; tan α = −r ⇒ rank F2 = 1; both clean (not near-degenerate) decisions.
    let s = structure((1.0 / r).atan());
    assert_eq!(s.f2.rank, 2);
    assert!(s.classification.is_none() && s.gamma.is_none());
    let s = structure(-r.atan());
    assert_eq!(s.f2.rank, 1);
    // A hair away from tan α = 1/r the rank is 3, but the decision is flagged near-degenerate.
    let s = structure((1.0 / r).atan() + 1e-9);
    assert_eq!(s.f2.rank, 3);
    assert!(s.f2.near_degenerate && s.near_degenerate());
    let hair = from_layout(&layout(
        4,
        -((1.0 / r).atan() + 1e-9).to_degrees(),
        0.0,
        0.0,
    ));
    assert!(Analysis::of(&hair).near_degenerate());
}

/// Def. 3.1.3's measure ‖(I − Q_B Q_Bᵀ) F1 A2‖/σ_max(F1) is a ratio of forces: scaling every thrust
/// and drag coefficient by 10 (F1, F2 ×10, the same kernels) leaves it unchanged, and it is of order
/// one on the partially coupled thesis quadrotor.
#[test]
fn spurious_outside_free_is_scale_free() {
    let p = Platform::thesis_quadrotor();
    let mut q = p.clone();
    for r in &mut q.rotors {
        r.thrust_coefficient *= 10.0;
        r.drag_coefficient *= 10.0;
    }
    let (a, b) = (Analysis::of(&p).structure, Analysis::of(&q).structure);
    assert!(
        a.spurious_outside_free > 0.05,
        "{}",
        a.spurious_outside_free
    );
    assert!(
        (a.spurious_outside_free - b.spurious_outside_free).abs() < 1e-9 * a.spurious_outside_free
    );
}

/// D1–D3 (Sec. 3.2): dim 𝔉_B ≥ 1, ≥ 2 and = 3.
#[test]
fn decoupling_levels_are_the_dimension_thresholds() {
    use Decoupling::*;
    for (d, dim) in [
        (NoDecoupledDirection, 0),
        (SingleDirection, 1),
        (SinglePlane, 2),
        (FullyActuated, 3),
    ] {
        assert_eq!(
            (d.d1(), d.d2(), d.d3()),
            (dim >= 1, dim >= 2, dim == 3),
            "{d:?}"
        );
    }
}

/// Def. 3.2 (thesis l. 446–456): the abbreviations of the decoupling levels.
#[test]
fn decoupling_abbreviations_are_the_thesis_s() {
    use Decoupling::*;
    let names = [
        NoDecoupledDirection,
        SingleDirection,
        SinglePlane,
        FullyActuated,
    ]
    .map(Decoupling::abbreviation);
    assert_eq!(names, ["none", "SD1", "SD2", "D3"]);
}

/// Def. 3.1: the thesis's abbreviations of the three coupling classes.
#[test]
fn coupling_abbreviations_are_the_thesis_s() {
    let names = [
        Coupling::FullyCoupled,
        Coupling::PartiallyCoupled,
        Coupling::FullyDecoupled,
    ]
    .map(Coupling::abbreviation);
    assert_eq!(names, ["FC", "PC", "FD"]);
}

/// Sec. 5.1: a platform with n < 4 rotors is outside the thesis class, and the structure says so; one
/// with n ≥ 4 gets no such caveat.
#[test]
fn fewer_than_four_rotors_is_a_caveat_and_more_is_not() {
    let tri = Layout {
        n: 3,
        arm_length: 0.3,
        phi_deg: 0.0,
        alpha_deg: 20.0,
        beta_deg: 10.0,
        thrust_coefficient: 1.0,
        drag_coefficient: 0.1,
        directions: None,
        thrust_min: 0.0,
        thrust_max: f64::INFINITY,
    };
    let n_caveat = |p: &Platform| {
        ActuationStructure::of(&Allocation::new(p))
            .caveats
            .iter()
            .any(|c| c.contains("< 4 rotors"))
    };
    assert!(n_caveat(&from_layout(&tri)));
    assert!(!n_caveat(&example("y_hexarotor")));
    assert!(!n_caveat(&Platform::thesis_quadrotor()));
}

/// The rank gap σ_r / σ_{r+1}: finite when the dropped singular value is a nonzero "dirty zero",
/// ∞ only when nothing was dropped or it is exactly zero.
#[test]
fn the_rank_gap_is_the_ratio_across_the_cut() {
    let m = DMatrix::from_diagonal(&DVector::from_vec(vec![2.0, 1.0, 1e-13]));
    let d = RankDecision::of(&m);
    assert_eq!(d.rank, 2);
    let gap = d.gap().unwrap();
    assert!((gap - 1e13).abs() <= 1e-3 * 1e13, "{gap}");
    let exact = DMatrix::from_diagonal(&DVector::from_vec(vec![2.0, 1.0, 0.0]));
    assert_eq!(RankDecision::of(&exact).gap(), Some(f64::INFINITY));
}

/// Im(M) with no positive reference scale (a zero F1): no direction counts, the basis is empty.
#[test]
fn a_column_space_without_a_positive_reference_is_empty() {
    let m = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    assert_eq!(rank::column_space_basis(&m, 1.0).ncols(), 2);
    assert_eq!(rank::column_space_basis(&m, 0.0).ncols(), 0);
    assert_eq!(
        rank::column_space_basis(&DMatrix::zeros(3, 0), 1.0).shape(),
        (3, 0)
    );
}
