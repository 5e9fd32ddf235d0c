//! `quickcheck::Arbitrary` for the model's public types (feature `quickcheck`), so that users can
//! property-test their own code against ours.
//!
//! Every generated value is valid by construction: a [`Platform`] passes [`Platform::new`] (n ≥ 4 rotors,
//! positive mass and gravity, symmetric positive-definite J, positive coefficients, k_i = ±1), a
//! [`Rotation`] is in SO(3) (Haar-uniform), [`Gains`] are all > 0. A platform is *not* forced into the
//! thesis's class (rank F2 = 3, hoverable): random geometry lands there almost surely, and a property
//! that needs the class should check it and `TestResult::discard()` otherwise — being outside the class
//! is a result, not an error.
//!
//! quickcheck's own `f64` generator yields NaN, ±∞ and magnitudes up to 2¹⁰²³, which no platform
//! survives; so each value takes one `u64` seed from the [`Gen`] (deterministic under
//! `Gen::from_size_and_seed`) and draws its numbers from a `ChaCha8Rng` in physically sensible ranges.
//! nalgebra's `arbitrary` feature is not used for the same reason: its `Rotation3` is
//! `Rotation3::new(arbitrary vector)`, neither uniform nor finite.

use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector4};
use quickcheck::{Arbitrary, Gen};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::controller::Reference;
use crate::gains::Gains;
use crate::platform::{MAX_ROTORS, Platform, Rotor};
use crate::so3::{exp_so3, log_so3};
use crate::state::State;

/// The fewest rotors a generated platform has (the thesis's class needs n ≥ 4, Sec. 5.1).
pub const MIN_ARBITRARY_ROTORS: usize = 4;

/// A private random stream seeded from the quickcheck generator.
fn stream(g: &mut Gen) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(u64::arbitrary(g))
}

/// Log-uniform in [lo, hi] (lo > 0): every order of magnitude equally likely.
fn log_uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    (rng.random_range(lo.ln()..=hi.ln())).exp()
}

/// A vector with components uniform in [−half_width, half_width].
fn vector_in(rng: &mut ChaCha8Rng, half_width: f64) -> Vector3<f64> {
    Vector3::from_fn(|_, _| rng.random_range(-half_width..=half_width))
}

/// A Haar-uniform rotation: the unit quaternion of a standard normal 4-vector.
fn haar_rotation(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    loop {
        let q = Vector4::from_fn(|_, _| rng.sample::<f64, _>(StandardNormal));
        if q.norm() > 1e-6 {
            let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::from_vector(q));
            return *q.to_rotation_matrix().matrix();
        }
    }
}

/// Shrinks a rotation towards the identity by halving its angle (exp(½ log R)), a few times.
fn shrink_rotation(r: &Matrix3<f64>) -> Vec<Matrix3<f64>> {
    let xi = log_so3(r);
    if xi.norm() < 1e-3 {
        return vec![];
    }
    vec![Matrix3::identity(), exp_so3(&(xi * 0.5))]
}

/// A rotation matrix in SO(3), Haar-uniform; shrinks towards the identity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation(pub Matrix3<f64>);

impl Arbitrary for Rotation {
    fn arbitrary(g: &mut Gen) -> Self {
        Rotation(haar_rotation(&mut stream(g)))
    }

    fn shrink(&self) -> Box<dyn Iterator<Item = Self>> {
        Box::new(shrink_rotation(&self.0).into_iter().map(Rotation))
    }
}

/// A vector with components uniform in [−5, 5] (positions in m, velocities in m/s or rad/s);
/// shrinks towards zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vector(pub Vector3<f64>);

/// Half-width of the box [`Vector`] and the [`State`] components are drawn from.
pub const VECTOR_HALF_WIDTH: f64 = 5.0;

impl Arbitrary for Vector {
    fn arbitrary(g: &mut Gen) -> Self {
        Vector(vector_in(&mut stream(g), VECTOR_HALF_WIDTH))
    }

    fn shrink(&self) -> Box<dyn Iterator<Item = Self>> {
        let v = self.0;
        if v.norm() < 1e-6 {
            return Box::new(std::iter::empty());
        }
        Box::new([Vector(Vector3::zeros()), Vector(v * 0.5)].into_iter())
    }
}

impl Arbitrary for State<f64> {
    /// p, v, ω uniform in the box of [`VECTOR_HALF_WIDTH`], R Haar-uniform.
    fn arbitrary(g: &mut Gen) -> Self {
        let mut rng = stream(g);
        State {
            p: vector_in(&mut rng, VECTOR_HALF_WIDTH),
            v: vector_in(&mut rng, VECTOR_HALF_WIDTH),
            r: haar_rotation(&mut rng),
            omega: vector_in(&mut rng, VECTOR_HALF_WIDTH),
        }
    }

    /// Towards rest at the origin with R = I, one component at a time.
    fn shrink(&self) -> Box<dyn Iterator<Item = Self>> {
        let s = *self;
        let mut out = Vec::new();
        if s.p != Vector3::zeros() {
            out.push(State {
                p: Vector3::zeros(),
                ..s
            });
        }
        if s.v != Vector3::zeros() {
            out.push(State {
                v: Vector3::zeros(),
                ..s
            });
        }
        if s.omega != Vector3::zeros() {
            out.push(State {
                omega: Vector3::zeros(),
                ..s
            });
        }
        out.extend(shrink_rotation(&s.r).into_iter().map(|r| State { r, ..s }));
        Box::new(out.into_iter())
    }
}

impl Arbitrary for Gains {
    /// Each gain log-uniform in [0.05, 20] (all > 0, so [`Gains::validate`] accepts them).
    fn arbitrary(g: &mut Gen) -> Self {
        let mut rng = stream(g);
        let mut k = || log_uniform(&mut rng, 0.05, 20.0);
        Gains {
            kp: k(),
            kv: k(),
            kr: k(),
            kw: k(),
        }
    }

    /// Towards the thesis gains (7.6).
    fn shrink(&self) -> Box<dyn Iterator<Item = Self>> {
        if *self == Gains::THESIS {
            Box::new(std::iter::empty())
        } else {
            Box::new(std::iter::once(Gains::THESIS))
        }
    }
}

impl Arbitrary for Reference<f64> {
    /// p_r in the box of [`VECTOR_HALF_WIDTH`], r̂1 a uniform unit vector.
    fn arbitrary(g: &mut Gen) -> Self {
        let mut rng = stream(g);
        let position = vector_in(&mut rng, VECTOR_HALF_WIDTH);
        let heading = haar_rotation(&mut rng) * Vector3::x();
        Reference { position, heading }
    }
}

/// One rotor at a random place with a random spin axis within 60° of the body z axis.
fn arbitrary_rotor(rng: &mut ChaCha8Rng, azimuth: f64) -> Rotor {
    let arm = rng.random_range(0.1..=1.0);
    let height = rng.random_range(-0.1..=0.1);
    let position = Vector3::new(arm * azimuth.cos(), arm * azimuth.sin(), height);
    let tilt = rng.random_range(0.0..=60f64.to_radians());
    let tilt_azimuth = rng.random_range(0.0..=std::f64::consts::TAU);
    let axis = Vector3::new(
        tilt.sin() * tilt_azimuth.cos(),
        tilt.sin() * tilt_azimuth.sin(),
        tilt.cos(),
    );
    Rotor {
        position: position.into(),
        axis: axis.into(),
        thrust_coefficient: log_uniform(rng, 1e-3, 0.1),
        drag_coefficient: log_uniform(rng, 1e-4, 0.02),
        direction: if rng.random_bool(0.5) { 1 } else { -1 },
        thrust_min: 0.0,
        thrust_max: if rng.random_bool(0.5) {
            f64::INFINITY
        } else {
            rng.random_range(5.0..=40.0)
        },
    }
}

/// J = Q diag(λ) Qᵀ with λ ∈ [0.01, 1] kg m² and Q Haar-uniform, symmetrised exactly.
fn arbitrary_inertia(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    let q = haar_rotation(rng);
    let lambda = Vector3::from_fn(|_, _| log_uniform(rng, 0.01, 1.0));
    let j = q * Matrix3::from_diagonal(&lambda) * q.transpose();
    (j + j.transpose()) * 0.5
}

impl Arbitrary for Platform {
    /// n ∈ [4, `MAX_ROTORS`] rotors spread in azimuth (each jittered within its sector, so no two
    /// coincide), arm 0.1–1 m, height ±0.1 m off the body plane, spin axes within 60° of body z, c_f ∈ [1e-3, 0.1], c⁺_τ ∈ [1e-4, 0.02],
    /// random k_i; m ∈ [0.2, 10] kg, g ∈ [5, 15] m/s², J SPD with eigenvalues in [0.01, 1] kg m².
    fn arbitrary(g: &mut Gen) -> Self {
        let mut rng = stream(g);
        let n = rng.random_range(MIN_ARBITRARY_ROTORS..=MAX_ROTORS);
        let sector = std::f64::consts::TAU / n as f64;
        let rotors = (0..n)
            .map(|i| {
                let azimuth = sector * (i as f64 + rng.random_range(0.1..=0.9));
                arbitrary_rotor(&mut rng, azimuth)
            })
            .collect();
        let mass = rng.random_range(0.2..=10.0);
        let gravity = rng.random_range(5.0..=15.0);
        let inertia = arbitrary_inertia(&mut rng);
        Platform::new("arbitrary", mass, inertia, gravity, rotors)
            .expect("an arbitrary platform is valid by construction")
    }

    /// Drops one rotor at a time while n > 4.
    fn shrink(&self) -> Box<dyn Iterator<Item = Self>> {
        let p = self.clone();
        if p.n() <= MIN_ARBITRARY_ROTORS {
            return Box::new(std::iter::empty());
        }
        Box::new((0..p.n()).map(move |i| {
            let mut q = p.clone();
            q.rotors.remove(i);
            q
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quickcheck::QuickCheck;

    fn seeded(tests: u64) -> QuickCheck {
        QuickCheck::new()
            .rng(Gen::from_size_and_seed(100, 16))
            .tests(tests)
    }

    #[test]
    fn generated_values_are_valid() {
        fn prop(p: Platform, s: State<f64>, k: Gains, r: Rotation) -> bool {
            let j_eig = p.inertia_eigenvalues();
            p.n() >= MIN_ARBITRARY_ROTORS
                && p.mass > 0.0
                && j_eig[0] > 0.0
                && k.validate().is_ok()
                && s.is_finite()
                && crate::so3::orthonormality_defect(&r.0) < 1e-12
                && r.0.determinant() > 0.0
        }
        seeded(200).quickcheck(prop as fn(Platform, State<f64>, Gains, Rotation) -> bool);
    }

    /// Log-uniform: inside [lo, hi], and each of the four decades of [10⁻³, 10] gets about a quarter.
    #[test]
    fn log_uniform_gives_every_decade_its_share() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut decades = [0usize; 4];
        for _ in 0..4000 {
            let x = log_uniform(&mut rng, 1e-3, 10.0);
            assert!((1e-3..=10.0).contains(&x), "{x}");
            decades[((x.log10() + 3.0).floor() as usize).min(3)] += 1;
        }
        assert!(
            decades.iter().all(|&d| (800..1200).contains(&d)),
            "{decades:?}"
        );
    }

    /// As documented: J's eigenvalues lie in [0.01, 1] kg m², and the rotors spin both ways (each
    /// direction about half the time).
    #[test]
    fn generated_inertias_and_spin_directions_are_as_documented() {
        let mut g = Gen::from_size_and_seed(100, 21);
        let (mut ccw, mut cw) = (0usize, 0usize);
        for _ in 0..100 {
            let p = Platform::arbitrary(&mut g);
            let e = p.inertia_eigenvalues();
            assert!(
                e.iter()
                    .all(|&l| (0.01 * (1.0 - 1e-12)..=1.0 + 1e-12).contains(&l)),
                "{e:?}"
            );
            for r in &p.rotors {
                if r.direction == 1 { ccw += 1 } else { cw += 1 }
            }
        }
        let share = ccw as f64 / (ccw + cw) as f64;
        assert!((0.4..0.6).contains(&share), "{ccw} CCW, {cw} CW");
    }

    #[test]
    fn shrunk_platforms_stay_valid() {
        let p = Platform::arbitrary(&mut Gen::from_size_and_seed(100, 3));
        for q in p.shrink() {
            assert!(q.n() >= MIN_ARBITRARY_ROTORS && q.n() == p.n() - 1);
        }
    }

    /// A platform with n > 4 shrinks to its n platforms with one rotor fewer; at n = 4 it does not
    /// shrink (a 3-rotor platform is outside the class the generator promises).
    #[test]
    fn platforms_shrink_by_one_rotor_down_to_four() {
        let mut g = Gen::from_size_and_seed(100, 3);
        let big = (0..50)
            .map(|_| Platform::arbitrary(&mut g))
            .find(|p| p.n() > MIN_ARBITRARY_ROTORS)
            .unwrap();
        assert_eq!(big.shrink().count(), big.n());
        let mut four = big.clone();
        four.rotors.truncate(MIN_ARBITRARY_ROTORS);
        assert_eq!(four.shrink().count(), 0);
    }

    /// A vector shrinks to 0 and to half itself, both shorter; one already below 1e-6 does not shrink.
    #[test]
    fn vectors_shrink_towards_zero_and_stop_there() {
        let v = Vector(Vector3::new(3.0, -4.0, 0.0));
        let shrunk: Vec<Vector> = v.shrink().collect();
        assert_eq!(shrunk.len(), 2);
        assert!(shrunk.iter().all(|s| s.0.norm() < 5.0));
        assert_eq!(Vector(Vector3::new(1e-7, 0.0, 0.0)).shrink().count(), 0);
    }

    /// A size for shrinking: ‖p‖ + ‖v‖ + ‖ω‖ + the rotation angle.
    fn size(s: &State<f64>) -> f64 {
        s.p.norm() + s.v.norm() + s.omega.norm() + log_so3(&s.r).norm()
    }

    /// Every shrink of a State is strictly smaller and moves one component towards rest at the
    /// origin with R = I; a component already at rest gives no candidate.
    #[test]
    fn state_shrinks_are_strictly_smaller_one_component_at_a_time() {
        let mut g = Gen::from_size_and_seed(100, 7);
        for k in 0..20 {
            let mut s = State::<f64>::arbitrary(&mut g);
            if k % 2 == 1 {
                s.omega = Vector3::zeros();
            }
            let shrunk: Vec<State<f64>> = s.shrink().collect();
            // p, v, (ω if nonzero), and the two rotation candidates.
            assert_eq!(shrunk.len(), if k % 2 == 1 { 4 } else { 5 }, "{s:?}");
            for t in &shrunk {
                assert!(size(t) < size(&s), "{t:?} is not smaller than {s:?}");
                let changed = [t.p != s.p, t.v != s.v, t.omega != s.omega, t.r != s.r];
                assert_eq!(changed.iter().filter(|&&c| c).count(), 1);
            }
        }
    }

    /// As documented: rotor heights within ±0.1 m of the body plane, on both sides of it (a
    /// one-sided range would make every arbitrary platform's F2 lean one way).
    #[test]
    fn arbitrary_rotor_heights_lie_on_both_sides_of_the_body_plane() {
        let mut g = Gen::from_size_and_seed(100, 6);
        let heights: Vec<f64> = (0..20)
            .flat_map(|_| Platform::arbitrary(&mut g).rotors)
            .map(|r| r.position[2])
            .collect();
        assert!(heights.iter().all(|z| z.abs() <= 0.1), "{heights:?}");
        assert!(heights.iter().any(|&z| z < -0.01) && heights.iter().any(|&z| z > 0.01));
    }

    /// As documented: spin axes within 60° of body z, and rotor i at an azimuth inside its sector
    /// [2π i/n, 2π (i + 1)/n).
    #[test]
    fn arbitrary_rotors_are_tilted_at_most_60_degrees_and_spread_in_azimuth() {
        let mut g = Gen::from_size_and_seed(100, 5);
        for _ in 0..50 {
            let p = Platform::arbitrary(&mut g);
            let sector = std::f64::consts::TAU / p.n() as f64;
            for (i, r) in p.rotors.iter().enumerate() {
                let tilt = r.axis().normalize().z.acos();
                assert!(
                    tilt <= 60f64.to_radians() + 1e-12,
                    "tilt {}°",
                    tilt.to_degrees()
                );
                let q = r.position();
                let azimuth = q.y.atan2(q.x).rem_euclid(std::f64::consts::TAU);
                assert!(
                    azimuth >= sector * i as f64 && azimuth < sector * (i + 1) as f64,
                    "rotor {i} of {}: azimuth {azimuth}",
                    p.n()
                );
            }
        }
    }
}
