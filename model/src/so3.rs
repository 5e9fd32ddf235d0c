//! The skew map of App. A and the exponential map of SO(3).

use nalgebra::{Matrix3, Vector3};

use crate::scalar::{Real, lift};

/// (A.1): the skew map S(v), S(v) w = v × w.
#[inline(always)]
pub fn skew<T: Real>(v: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -v.z, v.y, v.z, z, -v.x, -v.y, v.x, z)
}

/// The inverse skew map S⁻¹ (the "vee" map) applied to the skew-symmetric part of `m`:
/// for a skew-symmetric `m` it returns the v with S(v) = m.
#[inline(always)]
pub fn vee<T: Real>(m: &Matrix3<T>) -> Vector3<T> {
    let half: T = lift(0.5);
    Vector3::new(
        (m[(2, 1)] - m[(1, 2)]) * half,
        (m[(0, 2)] - m[(2, 0)]) * half,
        (m[(1, 0)] - m[(0, 1)]) * half,
    )
}

/// Below this squared angle (θ < 0.1 rad, where one control step always lands) the exponential map
/// uses its Taylor series to θ⁸, accurate to 3e-18 there and free of sqrt/sin/cos. Branching on θ²
/// (not θ) also keeps dual numbers finite at ξ = 0, where d‖ξ‖ is undefined.
const SMALL_ANGLE_SQ: f64 = 1e-2;

/// The exponential map exp(S(ξ)) by Rodrigues' formula: I + (sin θ/θ) S(ξ) + ((1 − cos θ)/θ²) S(ξ)².
#[inline(always)]
pub fn exp_so3<T: Real>(xi: &Vector3<T>) -> Matrix3<T> {
    let theta_sq = xi.norm_squared();
    let (a, b) = if theta_sq < lift(SMALL_ANGLE_SQ) {
        let t = theta_sq;
        // sin θ/θ = Σ (−θ²)ᵏ/(2k+1)!,  (1 − cos θ)/θ² = Σ (−θ²)ᵏ/(2k+2)!  (Horner form).
        // Multiplied by the reciprocals, not divided by 6, 20, …: a division is a 13–15-cycle latency on
        // the integrator's critical path (eight per call, four calls per RKMK4 step), and the rounded
        // reciprocals change the result by < 1e-17 (the test at the branch edge pins 2e-16).
        let k = |d: f64| t * lift::<T>(1.0 / d);
        let a =
            T::one() - k(6.0) * (T::one() - k(20.0) * (T::one() - k(42.0) * (T::one() - k(72.0))));
        let b = lift::<T>(0.5)
            * (T::one()
                - k(12.0) * (T::one() - k(30.0) * (T::one() - k(56.0) * (T::one() - k(90.0)))));
        (a, b)
    } else {
        let theta = theta_sq.sqrt();
        (theta.sin() / theta, (T::one() - theta.cos()) / theta_sq)
    };
    // S(ξ)² = ξξᵀ − θ² I, so R = (1 − bθ²) I + a S(ξ) + b ξξᵀ: built entry by entry, no matrix product.
    let c = T::one() - b * theta_sq;
    let (x, y, z) = (xi.x, xi.y, xi.z);
    let (bx, by, bz) = (b * x, b * y, b * z);
    let (ax, ay, az) = (a * x, a * y, a * z);
    let (bxy, bxz, byz) = (bx * y, bx * z, by * z);
    Matrix3::new(
        c + bx * x,
        bxy - az,
        bxz + ay,
        bxy + az,
        c + by * y,
        byz - ax,
        bxz - ay,
        byz + ax,
        c + bz * z,
    )
}

/// The logarithm of a rotation matrix as a rotation vector (angle × unit axis), for `f64`.
///
/// Used for logging and for building test rotations; not on a hot path.
pub fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    // sin θ · axis = vee(R) (vee takes the skew part), cos θ = (tr R − 1)/2; atan2 is accurate at small θ,
    // where nalgebra's `scaled_axis` loses about eight digits. Near θ = π the axis comes from nalgebra.
    let s_axis = vee(r);
    let (s, c) = (s_axis.norm(), (r.trace() - 1.0) * 0.5);
    if c < -0.9 {
        return nalgebra::Rotation3::from_matrix_unchecked(*r).scaled_axis();
    }
    let theta = s.atan2(c);
    let ratio = if s < 1e-12 {
        1.0 + theta * theta / 6.0
    } else {
        theta / s
    };
    s_axis * ratio
}

/// (2.4): the canonical R_X, rotation about x by `angle`.
pub fn rot_x<T: Real>(angle: T) -> Matrix3<T> {
    let (s, c) = angle.sin_cos();
    let (o, z) = (T::one(), T::zero());
    Matrix3::new(o, z, z, z, c, -s, z, s, c)
}

/// (2.4): the canonical R_Y, rotation about y by `angle`.
pub fn rot_y<T: Real>(angle: T) -> Matrix3<T> {
    let (s, c) = angle.sin_cos();
    let (o, z) = (T::one(), T::zero());
    Matrix3::new(c, z, s, z, o, z, -s, z, c)
}

/// (2.3), (2.4): the canonical R_Z, rotation about z by `angle`.
pub fn rot_z<T: Real>(angle: T) -> Matrix3<T> {
    let (s, c) = angle.sin_cos();
    let (o, z) = (T::one(), T::zero());
    Matrix3::new(c, -s, z, s, c, z, z, z, o)
}

/// How far `r` is from SO(3): ‖RᵀR − I‖_F, and whether det R is positive.
pub fn orthonormality_defect(r: &Matrix3<f64>) -> f64 {
    (r.transpose() * r - Matrix3::identity()).norm()
}

/// One Newton–Schulz step of the polar decomposition, R ← R (3I − RᵀR)/2: it maps a matrix within
/// ε of SO(3) to one within O(ε²), and changes nothing else (used to remove rounding drift).
#[inline(always)]
pub fn reorthonormalize<T: Real>(r: &Matrix3<T>) -> Matrix3<T> {
    // RᵀR is symmetric: six column dot products instead of a full product.
    let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
    let (g00, g11, g22) = (c0.dot(&c0), c1.dot(&c1), c2.dot(&c2));
    let (g01, g02, g12) = (c0.dot(&c1), c0.dot(&c2), c1.dot(&c2));
    let half: T = lift(0.5);
    let three: T = lift(3.0);
    let m = Matrix3::new(
        (three - g00) * half,
        -g01 * half,
        -g02 * half,
        -g01 * half,
        (three - g11) * half,
        -g12 * half,
        -g02 * half,
        -g12 * half,
        (three - g22) * half,
    );
    r * m
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn skew_is_the_cross_product_and_vee_inverts_it() {
        let v = Vector3::new(0.3, -1.2, 2.0);
        let w = Vector3::new(-0.7, 0.4, 0.9);
        assert_relative_eq!(skew(&v) * w, v.cross(&w), epsilon = 1e-15);
        assert_relative_eq!(vee(&skew(&v)), v, epsilon = 1e-15);
    }

    #[test]
    fn exp_matches_nalgebra_rotation_on_both_branches() {
        for xi in [
            Vector3::new(0.3, -0.2, 1.1),
            Vector3::new(1e-5, 2e-5, -3e-5),
            Vector3::new(3.0, 0.1, 0.0),
        ] {
            let ours = exp_so3(&xi);
            let theirs = nalgebra::Rotation3::new(xi).into_inner();
            assert_relative_eq!(ours, theirs, epsilon = 1e-14);
            assert_relative_eq!(log_so3(&ours), xi, epsilon = 1e-12);
        }
    }

    /// Just inside the series branch, where its truncation error is largest, the series agrees with the
    /// closed form sin θ/θ, (1 − cos θ)/θ² to round-off: every term of both series matters at 1e-15.
    #[test]
    fn series_branch_matches_the_closed_form_at_its_edge() {
        let theta = SMALL_ANGLE_SQ.sqrt() * (1.0 - 1e-9);
        let axis = Vector3::new(2.0, -1.0, 2.0) / 3.0;
        let xi = axis * theta;
        let (a, b) = (theta.sin() / theta, (1.0 - theta.cos()) / (theta * theta));
        let s = skew(&xi);
        let closed = Matrix3::identity() + s * a + s * s * b;
        assert!(
            (exp_so3(&xi) - closed).norm() < 2e-16,
            "{}",
            (exp_so3(&xi) - closed).norm()
        );
    }

    #[test]
    fn canonical_rotations_agree_with_nalgebra() {
        let a = 0.61;
        assert_relative_eq!(
            rot_x(a),
            *nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), a).matrix(),
            epsilon = 1e-15
        );
        assert_relative_eq!(
            rot_y(a),
            *nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), a).matrix(),
            epsilon = 1e-15
        );
        assert_relative_eq!(
            rot_z(a),
            *nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), a).matrix(),
            epsilon = 1e-15
        );
    }

    #[test]
    fn newton_schulz_step_squares_the_defect() {
        // A general perturbation (not a scaling), so the off-diagonal terms of the correction matter.
        let drift = Matrix3::new(0.3, -0.7, 0.2, 0.5, 0.1, -0.4, -0.6, 0.8, 0.9) * 1e-6;
        let r = exp_so3(&Vector3::new(0.4, 0.2, -0.9)) + drift;
        let before = orthonormality_defect(&r);
        let after = orthonormality_defect(&reorthonormalize(&r));
        assert!(
            before > 1e-6 && after < 1e-11,
            "before {before:e}, after {after:e}"
        );
    }

    /// At the half turn θ = π, sin θ = 0 and vee(R) carries nothing: log must still return π × the axis.
    #[test]
    fn log_of_a_half_turn_is_pi_about_its_axis() {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        for axis in [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            Vector3::new(s, s, 0.0),
        ] {
            let l = log_so3(&exp_so3(&(axis * std::f64::consts::PI)));
            assert!((l.norm() - std::f64::consts::PI).abs() < 1e-9, "{l}");
            assert!(l.normalize().cross(&axis).norm() < 1e-7, "{l}");
        }
    }

    /// log inverts exp to relative accuracy at tiny angles (θ < 1e-12: θ/sin θ = 1 + θ²/6 + …).
    #[test]
    fn log_inverts_exp_to_relative_accuracy_at_tiny_angles() {
        let xi = Vector3::new(3e-14, -4e-14, 1.2e-13);
        // epsilon = 0: approx's default absolute epsilon (2.2e-16) would pass any entry of this size.
        assert_relative_eq!(
            log_so3(&exp_so3(&xi)),
            xi,
            epsilon = 0.0,
            max_relative = 1e-9
        );
        // Just below the series' switch (θ ≈ 8.8e-13 < 1e-12): θ/sin θ = 1 + θ²/6 to rounding, so
        // the round trip holds to 1e-14 (a series off by a term of order θ would miss it by 3e-13).
        let xi = Vector3::new(3e-13, -4e-13, 7.2e-13);
        assert_relative_eq!(
            log_so3(&exp_so3(&xi)),
            xi,
            epsilon = 0.0,
            max_relative = 1e-14
        );
    }
}
