//! Ch. 2 geometry and the input matrices (2.3)–(2.19), the collinear and tilted-quadrotor closed forms
//! (3.9)–(3.13), the printed (7.3), and the Sec. 7.1 spurious-force claim for tilted quadrotors.
//!
//! Each definition is checked by evaluating it a second, independent way: rotations from nalgebra's
//! axis–angle constructor instead of the model's `rot_x/y/z`, cross products instead of the model's
//! skew matrix, per-rotor sums of (2.6)–(2.8) instead of the matrices F1, F2. Every check takes the
//! model-side computation (or the formula under test) as an argument, so a test can inject a fault.

use std::f64::consts::{FRAC_PI_2, PI};

use model::allocation::{Allocation, force_column, moment_column};
use model::analysis::Analysis;
use model::{Layout, MAX_ROTORS, Platform, Rotor};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Unit, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use crate::checks::sample::{dmat_json, unit_vector, vec_json, vector};
use crate::checks::{identity_on_samples, rel};
use crate::judge::{AuditContext, Outcome};

// ---------------------------------------------------------------------------------------------
// Samplers
// ---------------------------------------------------------------------------------------------

/// A log-uniform sample in [10^lo, 10^hi].
fn log_uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    10f64.powf(lo + (hi - lo) * rng.random::<f64>())
}

fn random_direction(rng: &mut ChaCha8Rng) -> i8 {
    if rng.random::<bool>() { 1 } else { -1 }
}

/// A random thesis parametrisation (2.3)–(2.4): n ~ U{1..12}, l ~ U(0.1, 1), φ ~ U[0, 60°],
/// α, β ~ U[−90°, 90°], c_f ~ 10^U(−3,−1), c⁺_τ ~ 10^U(−4,−2), k alternating or random.
pub(crate) fn random_layout(rng: &mut ChaCha8Rng) -> Layout {
    let n = rng.random_range(1..=MAX_ROTORS);
    let directions = if rng.random::<bool>() {
        None
    } else {
        Some((0..n).map(|_| random_direction(rng)).collect())
    };
    Layout {
        n,
        arm_length: 0.1 + 0.9 * rng.random::<f64>(),
        phi_deg: 60.0 * rng.random::<f64>(),
        alpha_deg: 180.0 * rng.random::<f64>() - 90.0,
        beta_deg: 180.0 * rng.random::<f64>() - 90.0,
        thrust_coefficient: log_uniform(rng, -3.0, -1.0),
        drag_coefficient: log_uniform(rng, -4.0, -2.0),
        directions,
        thrust_min: 0.0,
        thrust_max: f64::INFINITY,
    }
}

/// A platform from [`random_layout`] (redrawn in the rare case the layout duplicates a rotor).
pub(crate) fn random_layout_platform(rng: &mut ChaCha8Rng) -> (Layout, Platform) {
    loop {
        let l = random_layout(rng);
        if let Ok(p) =
            Platform::from_layout("random layout", 1.0, Matrix3::identity() * 0.05, 9.81, &l)
        {
            return (l, p);
        }
    }
}

/// How the rotors of a random explicit platform are oriented.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Orientation {
    /// Every axis the same z_P (a collinear multirotor, (3.9)).
    Collinear,
    /// Axes tilted at most ~55° from e3, positions in the plane z = 0 (Sec. 2.3 footnote).
    PlanarTilted,
    /// Axes anywhere on S², positions in space.
    Generic,
}

/// One random explicit rotor.
fn random_rotor(
    rng: &mut ChaCha8Rng,
    orientation: Orientation,
    common_axis: &Vector3<f64>,
) -> Rotor {
    let th = rng.random::<f64>() * 2.0 * PI;
    let l = 0.1 + 0.6 * rng.random::<f64>();
    let (position, axis) = match orientation {
        Orientation::Collinear => ([l * th.cos(), l * th.sin(), 0.0], *common_axis),
        Orientation::PlanarTilted => (
            [l * th.cos(), l * th.sin(), 0.0],
            Vector3::new(
                1.4 * rng.random::<f64>() - 0.7,
                1.4 * rng.random::<f64>() - 0.7,
                0.2 + 0.8 * rng.random::<f64>(),
            ),
        ),
        Orientation::Generic => (vector(rng, 0.4).into(), unit_vector(rng)),
    };
    Rotor {
        position,
        axis: axis.into(),
        thrust_coefficient: log_uniform(rng, -2.5, -1.5),
        drag_coefficient: log_uniform(rng, -3.5, -2.5),
        direction: random_direction(rng),
        thrust_min: 0.0,
        thrust_max: 5.0 + 15.0 * rng.random::<f64>(),
    }
}

/// A random explicit platform with `n` rotors; mass U(0.5, 3) kg, g = 9.81.
pub(crate) fn random_platform_with(
    rng: &mut ChaCha8Rng,
    n: usize,
    orientation: Orientation,
) -> Platform {
    loop {
        let common = if orientation == Orientation::Collinear && rng.random::<bool>() {
            unit_vector(rng)
        } else {
            Vector3::z()
        };
        let rotors = (0..n)
            .map(|_| random_rotor(rng, orientation, &common))
            .collect();
        if let Ok(p) = Platform::new(
            "random",
            0.5 + 2.5 * rng.random::<f64>(),
            Matrix3::identity() * 0.05,
            9.81,
            rotors,
        ) {
            return p;
        }
    }
}

/// A random explicit platform: n ~ U{lo..=hi}, orientation collinear / planar tilted / generic (1:2:1).
pub(crate) fn random_platform(rng: &mut ChaCha8Rng, lo: usize, hi: usize) -> Platform {
    let n = rng.random_range(lo..=hi);
    let orientation = match rng.random_range(0..4) {
        0 => Orientation::Collinear,
        3 => Orientation::Generic,
        _ => Orientation::PlanarTilted,
    };
    random_platform_with(rng, n, orientation)
}

/// A random input u ≥ 0 with entries U(0, 1000) (a tenth of them exactly zero).
fn random_input(rng: &mut ChaCha8Rng, n: usize) -> DVector<f64> {
    DVector::from_fn(n, |_, _| {
        if rng.random_range(0..10) == 0 {
            0.0
        } else {
            1000.0 * rng.random::<f64>()
        }
    })
}

fn platform_json(p: &Platform) -> Value {
    json!(p.rotors.iter().map(|r| json!({ "position": r.position, "axis": r.axis, "c_f": r.thrust_coefficient, "c_tau": r.drag_coefficient, "k": r.direction })).collect::<Vec<_>>())
}

// ---------------------------------------------------------------------------------------------
// Independent evaluations of the text's formulas
// ---------------------------------------------------------------------------------------------

/// The canonical rotation about a body axis, from nalgebra's axis–angle constructor (independent of
/// the model's `so3::rot_*`).
fn rot(axis: Vector3<f64>, angle: f64) -> Matrix3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle).into_inner()
}

/// θ_i := (i − 1) 2π/n − ½(1 + (−1)^i) φ of (2.3), as printed (i is 1-based).
pub fn theta_printed(i: usize, n: usize, phi: f64) -> f64 {
    let minus_one_pow_i = if i.is_multiple_of(2) { 1.0 } else { -1.0 };
    (i as f64 - 1.0) * 2.0 * PI / n as f64 - 0.5 * (1.0 + minus_one_pow_i) * phi
}

/// (−1)^(i−1).
fn alternate(i: usize) -> f64 {
    if i % 2 == 1 { 1.0 } else { -1.0 }
}

/// ᴮR_Pi = R_Z(θ_i) R_X(α_i) R_Y(β_i) of (2.4), as printed.
pub fn r_p_printed(theta: f64, alpha: f64, beta: f64) -> Matrix3<f64> {
    rot(Vector3::z(), theta) * rot(Vector3::x(), alpha) * rot(Vector3::y(), beta)
}

/// The text's verbal description after (2.4): rotate by θ about z_B, then by α about the new x axis,
/// then by β about the intermediate y′ axis, each rotation applied about the current (moved) axis.
fn r_p_described(theta: f64, alpha: f64, beta: f64) -> Matrix3<f64> {
    let r1 = rot(Vector3::z(), theta);
    let r2 = rot(r1 * Vector3::x(), alpha) * r1;
    rot(r2 * Vector3::y(), beta) * r2
}

/// The per-rotor thrust of (2.6) for u_i = w_i²: k_i c_f ‖w_i‖² ŵ_i with w_i = k_i w_i z_Pi (2.5).
fn thrust_2_6(r: &Rotor, u: f64) -> Vector3<f64> {
    let k = f64::from(r.direction);
    let w = u.sqrt();
    let w_vec = r.axis() * (k * w); // (2.5)
    let w_hat = if w > 0.0 {
        w_vec / w_vec.norm()
    } else {
        r.axis() * k
    };
    w_hat * (k * r.thrust_coefficient * w_vec.norm_squared())
}

/// The per-rotor drag moment of (2.7): −c⁺_τ ‖w_i‖² ŵ_i.
fn drag_2_7(r: &Rotor, u: f64) -> Vector3<f64> {
    let k = f64::from(r.direction);
    let w_vec = r.axis() * (k * u.sqrt());
    let w_hat = r.axis() * k;
    -w_hat * (r.drag_coefficient * w_vec.norm_squared())
}

/// The per-rotor thrust moment of (2.8): p_i × f_i (cross product, not the model's skew matrix).
fn thrust_moment_2_8(r: &Rotor, u: f64) -> Vector3<f64> {
    r.position().cross(&thrust_2_6(r, u))
}

fn v3(d: &DVector<f64>) -> Vector3<f64> {
    Vector3::new(d[0], d[1], d[2])
}

mod allocation;
mod examples;
mod rotors;

pub use allocation::*;
pub use examples::*;
pub use rotors::*;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::sample::normal;

    #[test]
    fn verbal_description_matches_product() {
        let mut rng = AuditContext::thesis_default().rng("t");
        for _ in 0..50 {
            let (t, a, b) = (normal(&mut rng), normal(&mut rng), normal(&mut rng));
            assert!((r_p_printed(t, a, b) - r_p_described(t, a, b)).norm() < 1e-12);
        }
    }
}
