//! Samplers of the region 𝒟 (6.12) under (6.50): ‖e_p‖ < e_p^max, Ψ(R, R_d) ≤ ψ, ‖ω‖ < ω^max,
//! with ‖v‖ < v_max (𝒟 leaves v free; v_max is a stated sampler parameter).
//!
//! R_d depends on (e_p, v) through f_r (5.4)–(5.6), so (e_p, v) is drawn first, R_d built, and then
//! R = R_d exp(S(θ â)): â uniform on S² and θ with the Haar density ∝ 1 − cos θ restricted to
//! [0, θ_max], θ_max = arccos(1 − ψ) (C.5), i.e. R is Haar-uniform on the ball Ψ ≤ ψ around R_d.
//! The CDF of θ is (θ − sin θ)/(θ_max − sin θ_max), inverted by safeguarded Newton.

use model::State;
use model::controller::ControlFlags;
use model::so3::exp_so3;
use nalgebra::{Matrix3, Vector3};
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::setup::Setup;

/// A state in error coordinates: e_p, v, the rotation vector ξ of R_dᵀR, and ω.
/// This is the printed form of a counterexample: [`ErrorState::to_state`] rebuilds (p, v, R, ω).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ErrorState {
    /// e_p = p − p_r [m] (p_r = 0).
    pub e_p: [f64; 3],
    /// v [m/s].
    pub v: [f64; 3],
    /// ξ with R = R_d exp(S(ξ)): ‖ξ‖ is the attitude error angle, Ψ = 1 − cos ‖ξ‖ (C.5).
    pub attitude: [f64; 3],
    /// ω [rad/s].
    pub omega: [f64; 3],
}

impl ErrorState {
    /// The origin of the error coordinates (the hover equilibrium).
    pub const ORIGIN: ErrorState = ErrorState {
        e_p: [0.0; 3],
        v: [0.0; 3],
        attitude: [0.0; 3],
        omega: [0.0; 3],
    };

    /// The twelve coordinates in order e_p, v, ξ, ω.
    pub fn to_array(&self) -> [f64; 12] {
        let mut a = [0.0; 12];
        a[0..3].copy_from_slice(&self.e_p);
        a[3..6].copy_from_slice(&self.v);
        a[6..9].copy_from_slice(&self.attitude);
        a[9..12].copy_from_slice(&self.omega);
        a
    }

    /// Inverse of [`ErrorState::to_array`].
    pub fn from_array(a: &[f64; 12]) -> Self {
        let b = |i: usize| [a[i], a[i + 1], a[i + 2]];
        ErrorState {
            e_p: b(0),
            v: b(3),
            attitude: b(6),
            omega: b(9),
        }
    }

    /// The attitude error angle ‖ξ‖.
    pub fn angle(&self) -> f64 {
        Vector3::from(self.attitude).norm()
    }

    /// (p, v, R, ω) with R = R_d(e_p, v) exp(S(ξ)).
    pub fn to_state(&self, setup: &Setup) -> State<f64> {
        let e_p = Vector3::from(self.e_p);
        let v = Vector3::from(self.v);
        let r_d = desired_attitude_at(setup, &e_p, &v);
        State {
            p: setup.reference.position + e_p,
            v,
            r: r_d * exp_so3(&Vector3::from(self.attitude)),
            omega: Vector3::from(self.omega),
        }
    }
}

/// R_d for (e_p, v). R enters R_d only as the fallback when f_r = 0; the probe uses R = I.
pub fn desired_attitude_at(setup: &Setup, e_p: &Vector3<f64>, v: &Vector3<f64>) -> Matrix3<f64> {
    let mut probe = State::at_rest(setup.reference.position + e_p, Matrix3::identity());
    probe.v = *v;
    let mut flags = ControlFlags::default();
    setup
        .controller
        .desired_attitude(&probe, &setup.reference, &mut flags)
        .1
}

/// Which set is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Domain {
    /// 𝒟 of (6.12) under (6.50), with ‖v‖ < v_max.
    Region,
    /// The conditions of (6.14) only (‖e_p‖ < e_p^max, ‖e_R‖ < e_R^max, ‖ω‖ < ω^max, ‖v‖ < v_max)
    /// with R anywhere on SO(3): is that set inside 𝒟?
    RegionAConditions,
    /// ‖e_p‖ < e_p^max, ‖v‖ < v_max, ‖ω‖ < ω^max and R anywhere on SO(3) (Haar).
    WholeAttitude,
}

impl Domain {
    /// A one-line name of the sampler, for verdicts ("holds on N samples of …").
    pub fn describe(&self) -> &'static str {
        match self {
            Domain::Region => {
                "D (6.12) under (6.50): |e_p|<ep_max, |v|<v_max, Haar-uniform R in Psi(R,R_d)<=psi, |w|<w_max"
            }
            Domain::RegionAConditions => {
                "conditions of (6.14): |e_p|<ep_max, |v|<v_max, Haar R on SO(3) with |e_R|<e_R^max, |w|<w_max"
            }
            Domain::WholeAttitude => {
                "|e_p|<ep_max, |v|<v_max, Haar-uniform R on all of SO(3), |w|<w_max"
            }
        }
    }

    /// Upper bound of the attitude angle ‖ξ‖ in this domain.
    pub fn angle_max(&self, setup: &Setup) -> f64 {
        match self {
            Domain::Region => setup.angle_max(),
            Domain::RegionAConditions | Domain::WholeAttitude => std::f64::consts::PI,
        }
    }

    /// Whether `x` lies in the domain (Ψ computed from the angle, so rounding cannot move it out).
    pub fn contains(&self, setup: &Setup, x: &ErrorState) -> bool {
        let p = setup.analysis.params;
        let n = |a: &[f64; 3]| Vector3::from(*a).norm();
        let common = n(&x.e_p) < p.ep_max && n(&x.v) < setup.v_max && n(&x.omega) < p.omega_max;
        let angle = x.angle();
        common
            && match self {
                Domain::Region => angle <= setup.angle_max(),
                Domain::RegionAConditions => {
                    angle <= std::f64::consts::PI && angle.sin() < setup.attitude_error_max()
                }
                Domain::WholeAttitude => angle <= std::f64::consts::PI,
            }
    }
}

/// How a sample is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Mode {
    /// Uniform in each ball (Haar for R).
    Uniform,
    /// Each block independently near its outer boundary, near the origin, or uniform.
    Boundary,
    /// Uniform, with (e_p, v) conditioned on the App. D premises: |r̂1ᵀ f̂_r| ≤ δ (D.8), by solving
    /// for v_x, and ‖f_r‖ ≥ mg, by rejection.
    Premises,
}

/// Uniform on S²: a point uniform in the unit ball (by rejection from the cube), normalised.
pub fn direction<R: Rng>(rng: &mut R) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 1e-3 && n <= 1.0 {
            return v / n;
        }
    }
}

/// A radius in [0, r): near r, near 0, or uniform in volume, with equal probability.
fn boundary_radius<R: Rng>(rng: &mut R, r: f64) -> f64 {
    let u: f64 = rng.random();
    match rng.random_range(0..3) {
        0 => r * (1.0 - 1e-3 * u).min(1.0 - 1e-12),
        1 => r * 1e-3 * u,
        _ => r * u.cbrt(),
    }
}

/// θ ∈ [lo, hi] with density ∝ 1 − cos θ (the Haar measure of SO(3) in the angle), by inverting
/// F(θ) = θ − sin θ.
pub fn haar_angle(lo: f64, hi: f64, u: f64) -> f64 {
    let f = |t: f64| t - t.sin();
    let target = f(lo) + u * (f(hi) - f(lo));
    // Safeguarded Newton on a monotone function: bisection whenever the step leaves [a, b].
    let (mut a, mut b) = (lo, hi);
    // Start from the small-angle inverse t − sin t ≈ t³/6 (within 4 % of the root for θ ≤ 1 rad, 15 %
    // at π): Newton then needs three or four steps instead of a dozen from a linear guess.
    let mut t = (6.0 * target).cbrt().clamp(lo, hi);
    for _ in 0..100 {
        let g = f(t) - target;
        if g == 0.0 {
            break;
        }
        if g > 0.0 {
            b = t;
        } else {
            a = t;
        }
        let d = 1.0 - t.cos();
        let next = if d > 1e-300 { t - g / d } else { f64::NAN };
        let next = if next.is_finite() && next > a && next < b {
            next
        } else {
            0.5 * (a + b)
        };
        let step = (next - t).abs();
        t = next;
        if step <= 2.0 * f64::EPSILON * hi.max(1e-300) || (b - a) <= 2.0 * f64::EPSILON * hi {
            break;
        }
    }
    t.clamp(lo, hi)
}

/// Draws one state of `domain` in `mode`. `Premises` mode may fail the ‖f_r‖ ≥ mg premise after
/// its rejection budget; the assumptions are always recomputed, never trusted from the mode.
pub fn sample<R: Rng>(setup: &Setup, domain: Domain, mode: Mode, rng: &mut R) -> ErrorState {
    let p = setup.analysis.params;
    let radius = |rng: &mut R, r: f64| match mode {
        Mode::Boundary => boundary_radius(rng, r),
        _ => r * rng.random::<f64>().cbrt(),
    };
    let (mut e_p, mut v) = (Vector3::zeros(), Vector3::zeros());
    for _attempt in 0..64 {
        e_p = direction(rng) * radius(rng, p.ep_max);
        v = direction(rng) * radius(rng, setup.v_max);
        if mode != Mode::Premises {
            break;
        }
        // Solve for v_x so that f_r,x / ‖f_r‖ = t with t uniform in [−δ, δ] (heading r̂1 = e1).
        let g = setup.controller.gains;
        let f_yz = Vector3::new(
            0.0,
            -g.kp * e_p.y - g.kv * v.y,
            setup.weight() - g.kp * e_p.z - g.kv * v.z,
        );
        let t = rng.random_range(-1.0..=1.0) * p.delta;
        let f_x = t / (1.0 - t * t).sqrt() * f_yz.norm();
        v.x = (-g.kp * e_p.x - f_x) / g.kv;
        let f_r = f_yz + Vector3::x() * f_x;
        if v.norm() < setup.v_max && f_r.norm() >= setup.weight() {
            break;
        }
    }
    let angle_max = domain.angle_max(setup);
    let attitude = loop {
        let theta = match (mode, domain) {
            (Mode::Boundary, Domain::Region) => match rng.random_range(0..3) {
                0 => angle_max * (1.0 - 1e-3 * rng.random::<f64>()),
                1 => angle_max * 1e-3 * rng.random::<f64>(),
                _ => haar_angle(0.0, angle_max, rng.random()),
            },
            _ => haar_angle(0.0, angle_max, rng.random()),
        };
        let xi = direction(rng) * theta;
        let x = ErrorState {
            e_p: e_p.into(),
            v: v.into(),
            attitude: xi.into(),
            omega: [0.0; 3],
        };
        // (6.14)'s set is the Haar measure conditioned on ‖e_R‖ < e_R^max: rejection (≈29 % accepted).
        if domain != Domain::RegionAConditions || x.angle().sin() < setup.attitude_error_max() {
            break xi;
        }
    };
    let omega = direction(rng) * radius(rng, p.omega_max);
    ErrorState {
        e_p: e_p.into(),
        v: v.into(),
        attitude: attitude.into(),
        omega: omega.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn haar_angle_inverts_the_cdf() {
        let hi = 0.9;
        for u in [0.0, 0.1, 0.5, 0.77, 1.0] {
            let t = haar_angle(0.0, hi, u);
            let cdf = (t - t.sin()) / (hi - hi.sin());
            assert!((cdf - u).abs() < 1e-9, "u={u}: θ={t}, F={cdf}");
        }
    }

    /// The inverse CDF maps u = 0 to the lower end of the angle range exactly (θ = 0, the identity
    /// rotation, when lo = 0: F has a triple root there, which Newton alone approaches only
    /// linearly) and u = 1 to the upper end up to rounding.
    #[test]
    fn haar_angle_maps_the_ends_of_the_unit_interval_to_the_ends_of_the_range() {
        for (lo, hi) in [(0.0, 0.9), (0.0, std::f64::consts::PI), (0.2, 1.3)] {
            assert_eq!(haar_angle(lo, hi, 0.0), lo, "[{lo}, {hi}]");
            assert!((haar_angle(lo, hi, 1.0) - hi).abs() < 1e-12, "[{lo}, {hi}]");
        }
    }

    /// Haar on all of SO(3): the angle has density (1 − cos θ)/π on [0, π], so
    /// E[cos θ] = (1/π)∫₀^π (cos θ − cos²θ) dθ = −½ (equivalently E[tr R] = 1 + 2E[cos θ] = 0, the
    /// trace of a Haar rotation has mean 0). E[cos²θ] = ½, so sd(cos θ) = ½ and over 4,000 seeded
    /// draws the standard error is 0.008: a tolerance of 0.05 is > 6 of them. A uniform angle (the
    /// negative control) has E[cos θ] = 0 (standard error 0.011).
    #[test]
    fn haar_angles_on_so3_have_mean_cosine_minus_one_half() {
        let mut rng = ChaCha8Rng::seed_from_u64(33);
        let n = 4000;
        let pi = std::f64::consts::PI;
        let mean = |f: &mut dyn FnMut() -> f64| (0..n).map(|_| f().cos()).sum::<f64>() / n as f64;
        let haar = mean(&mut || haar_angle(0.0, pi, rng.random()));
        assert!((haar + 0.5).abs() < 0.05, "{haar}");
        let uniform = mean(&mut || pi * rng.random::<f64>());
        assert!(
            uniform.abs() < 0.05 && (uniform + 0.5).abs() > 0.3,
            "{uniform}"
        );
    }

    /// Haar on the ball: P(θ ≤ θ_max/2) = F(θ_max/2)/F(θ_max) ≈ 1/8 for small θ_max, not ½ as a
    /// uniform-angle sampler would give (the negative control).
    #[test]
    fn attitude_angles_follow_haar_not_uniform() {
        let setup = Setup::thesis().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let hi = setup.angle_max();
        let n = 4000;
        let below = (0..n)
            .filter(|_| sample(&setup, Domain::Region, Mode::Uniform, &mut rng).angle() <= hi / 2.0)
            .count() as f64
            / n as f64;
        let f = |t: f64| t - t.sin();
        let want = f(hi / 2.0) / f(hi);
        assert!((below - want).abs() < 0.02, "{below} vs {want}");
        assert!((below - 0.5).abs() > 0.2);
    }

    /// (6.12), (6.14): the balls of 𝒟 in e_p, v (the sampler's bound) and ω are open — a state on
    /// the sphere ‖e_p‖ = e_p^max, ‖v‖ = v_max or ‖ω‖ = ω^max is outside, every domain — and the
    /// attitude bound of `Region` is closed (θ ≤ θ_max, Ψ ≤ ψ of (6.50)).
    #[test]
    fn the_balls_of_d_are_open_and_the_attitude_bound_closed() {
        let setup = Setup::thesis().unwrap();
        let p = setup.analysis.params;
        let zero = ErrorState::from_array(&[0.0; 12]);
        for domain in [
            Domain::Region,
            Domain::RegionAConditions,
            Domain::WholeAttitude,
        ] {
            assert!(domain.contains(&setup, &zero));
            for (block, r) in [(0, p.ep_max), (3, setup.v_max), (9, p.omega_max)] {
                let mut a = [0.0; 12];
                a[block + 1] = r;
                assert!(
                    !domain.contains(&setup, &ErrorState::from_array(&a)),
                    "{domain:?} {block}"
                );
                a[block + 1] = r * (1.0 - 1e-12);
                assert!(
                    domain.contains(&setup, &ErrorState::from_array(&a)),
                    "{domain:?} {block}"
                );
            }
        }
        let mut a = [0.0; 12];
        a[6] = setup.angle_max();
        assert!(Domain::Region.contains(&setup, &ErrorState::from_array(&a)));
        a[6] = setup.angle_max() * (1.0 + 1e-12);
        assert!(!Domain::Region.contains(&setup, &ErrorState::from_array(&a)));
    }

    #[test]
    fn samples_are_in_their_domain_and_premise_mode_meets_the_heading_condition() {
        let setup = Setup::thesis().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for domain in [
            Domain::Region,
            Domain::RegionAConditions,
            Domain::WholeAttitude,
        ] {
            for mode in [Mode::Uniform, Mode::Boundary, Mode::Premises] {
                for _ in 0..200 {
                    let x = sample(&setup, domain, mode, &mut rng);
                    assert!(domain.contains(&setup, &x), "{domain:?} {mode:?} {x:?}");
                    let s = x.to_state(&setup);
                    let psi = setup.controller.evaluate(&s, &setup.reference, None).psi;
                    assert!((psi - (1.0 - x.angle().cos())).abs() < 1e-12);
                    if mode == Mode::Premises {
                        let f = setup.controller.evaluate(&s, &setup.reference, None).f_r;
                        assert!(f.x.abs() / f.norm() <= setup.analysis.params.delta + 1e-12);
                    }
                }
            }
        }
    }

    #[test]
    fn error_state_round_trips_through_json() {
        let setup = Setup::thesis().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let x = sample(&setup, Domain::Region, Mode::Uniform, &mut rng);
        let back: ErrorState = serde_json::from_str(&serde_json::to_string(&x).unwrap()).unwrap();
        assert_eq!(back, x);
        assert_eq!(ErrorState::from_array(&x.to_array()), x);
    }
}
