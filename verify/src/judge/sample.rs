//! Seeded samplers of the objects the identities quantify over: vectors, matrices, rotations.
//!
//! Rotations are drawn uniformly (Haar) or with a prescribed angle, so that the samples reach the
//! regions where claims break (angles near π for App. C, Ψ near 1 for Sec. 6.4).

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

/// A standard normal sample (Box–Muller).
pub fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// A vector with i.i.d. N(0, scale²) entries.
pub fn vector(rng: &mut ChaCha8Rng, scale: f64) -> Vector3<f64> {
    Vector3::new(normal(rng), normal(rng), normal(rng)) * scale
}

/// A uniformly distributed unit vector.
pub fn unit_vector(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = vector(rng, 1.0);
        let n = v.norm();
        if n > 1e-6 {
            return v / n;
        }
    }
}

/// A vector uniform in the ball of this radius.
pub fn in_ball(rng: &mut ChaCha8Rng, radius: f64) -> Vector3<f64> {
    unit_vector(rng) * radius * rng.random::<f64>().cbrt()
}

/// A general 3×3 matrix with i.i.d. N(0, 1) entries.
pub fn matrix(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    Matrix3::from_fn(|_, _| normal(rng))
}

/// A symmetric positive definite matrix: Q diag(λ) Qᵀ with λ log-uniform in [0.01, 1].
pub fn spd(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    let q = rotation(rng).into_inner();
    let l = Vector3::from_fn(|_, _| 10f64.powf(-2.0 * rng.random::<f64>()));
    q * Matrix3::from_diagonal(&l) * q.transpose()
}

/// A Haar-uniform rotation (normalised Gaussian quaternion).
pub fn rotation(rng: &mut ChaCha8Rng) -> Rotation3<f64> {
    let q = nalgebra::Quaternion::new(normal(rng), normal(rng), normal(rng), normal(rng));
    Rotation3::from(nalgebra::UnitQuaternion::from_quaternion(q))
}

/// A rotation by `angle` about a uniformly random axis.
pub fn rotation_by(rng: &mut ChaCha8Rng, angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(unit_vector(rng)), angle)
}

/// A rotation whose angle is uniform in [0, max_angle] about a random axis (mixing in the end
/// points, where bounds are tight).
pub fn rotation_up_to(rng: &mut ChaCha8Rng, max_angle: f64) -> Rotation3<f64> {
    let u: f64 = rng.random();
    let angle = match rng.random_range(0..10) {
        0 => max_angle,
        1 => 0.0,
        _ => u * max_angle,
    };
    rotation_by(rng, angle)
}

/// The rotation angle at which Ψ = 1 − cos θ equals ψ (C.5).
pub fn angle_for_psi(psi: f64) -> f64 {
    (1.0 - psi).clamp(-1.0, 1.0).acos()
}

/// A matrix as JSON rows.
pub fn mat_json(m: &Matrix3<f64>) -> Value {
    json!([
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
        [m[(2, 0)], m[(2, 1)], m[(2, 2)]]
    ])
}

/// A vector as JSON.
pub fn vec_json(v: &Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

/// A dynamic matrix as JSON rows.
pub fn dmat_json(m: &nalgebra::DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| json!((0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<_>>()))
            .collect(),
    )
}
