//! Test-only: the Sec. 7.2 platform built from Table 7.1 geometry, so that γ (6.26) is computed,
//! not typed in. The model crate owns the real construction; this one exists so that bounds'
//! tests do not depend on it.

use model::Gains;
use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::params::AnalysisParams;
use crate::plant::{PlantConstants, gamma};
use crate::quantities::Analysis;

fn rz(t: f64) -> Matrix3<f64> {
    let (s, c) = t.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}
fn rx(t: f64) -> Matrix3<f64> {
    let (s, c) = t.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}
fn ry(t: f64) -> Matrix3<f64> {
    let (s, c) = t.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// F1, F2 of (2.15), (2.17) for Table 7.1: l = 0.525, c_f = 0.01, c_τ = 0.002, k = (1,−1,1,−1).
pub fn thesis_force_matrices() -> (DMatrix<f64>, DMatrix<f64>) {
    let (l, cf, ct) = (0.525, 0.01, 0.002);
    let mut f1 = DMatrix::zeros(3, 4);
    let mut f2 = DMatrix::zeros(3, 4);
    for i in 0..4 {
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        let theta = i as f64 * std::f64::consts::FRAC_PI_2;
        let (a, b) = (sign * 35f64.to_radians(), sign * 25f64.to_radians());
        let p = rz(theta) * Vector3::x() * l;
        let z = rz(theta) * rx(a) * ry(b) * Vector3::z();
        f1.set_column(i, &(z * cf));
        f2.set_column(i, &(p.cross(&z) * cf - z * (sign * ct)));
    }
    (f1, f2)
}

/// Plant constants of Sec. 7.2 (g = 9.81 assumed).
pub fn thesis_plant() -> PlantConstants {
    let (f1, f2) = thesis_force_matrices();
    PlantConstants::new(3.0, 9.81, 0.050, 0.080, gamma(&f1, &f2).unwrap()).unwrap()
}

/// Plant, gains (7.6) and the reproduction parameters.
pub fn thesis_analysis() -> Analysis {
    Analysis::new(
        thesis_plant(),
        Gains::THESIS,
        AnalysisParams::thesis_reproduction(),
    )
}

#[test]
fn force_matrix_matches_printed_7_3_to_four_decimals() {
    let (f1, f2) = thesis_force_matrices();
    let printed = [
        [0.0042, -0.0052, -0.0042, 0.0052],
        [-0.0052, -0.0042, 0.0052, 0.0042],
        [0.0074, 0.0074, 0.0074, 0.0074],
        [-0.0008, 0.0029, 0.0008, -0.0029],
        [-0.0029, -0.0008, 0.0029, 0.0008],
        [-0.0042, 0.0042, -0.0042, 0.0042],
    ];
    for (r, row) in printed.iter().enumerate() {
        for (c, &want) in row.iter().enumerate() {
            let got = if r < 3 { f1[(r, c)] } else { f2[(r - 3, c)] };
            assert!(
                (got - want).abs() <= 0.00005 + 1e-12,
                "F[{r},{c}] = {got}, printed {want}"
            );
        }
    }
}

/// (6.16)–(6.17) at a full state, for the reduced-V tests: V1 + V2 with J = diag(`jd`) and
/// Ψ = φ‖e_R‖², and the reduced variables s1 = cos∠(e_p, v), s2 = cos∠(e_R, ω) and the Rayleigh
/// quotient j = ωᵀJω/‖ω‖².
pub struct FullStateV {
    pub v: f64,
    pub s1: f64,
    pub s2: f64,
    pub j: f64,
}

/// [`FullStateV`] at e_p, v, e_R, ω with multipliers c1, c2 and Ψ/‖e_R‖² = φ.
pub fn full_state_v(
    c: &crate::certified::prover::Consts,
    [ep, v, er, w]: [Vector3<f64>; 4],
    jd: Vector3<f64>,
    (c1, c2, phi): (f64, f64, f64),
) -> FullStateV {
    let jw = Vector3::from_fn(|i, _| jd[i] * w[i]);
    let v1 = 0.5 * c.kp * ep.norm_squared() + 0.5 * c.m * v.norm_squared() + c1 * ep.dot(&v);
    let v2 = 0.5 * w.dot(&jw) + c.kr * phi * er.norm_squared() + c2 * er.dot(&w);
    FullStateV {
        v: v1 + v2,
        s1: ep.dot(&v) / (ep.norm() * v.norm()),
        s2: er.dot(&w) / (er.norm() * w.norm()),
        j: w.dot(&jw) / w.norm_squared(),
    }
}
