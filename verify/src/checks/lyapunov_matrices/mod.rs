//! The matrices and scalars of the Lyapunov analysis, Sec. 6.2–6.4: V (6.15)–(6.17), W1, W12
//! (6.29)–(6.30), α, β (6.38)–(6.39), W2, W21 (6.41)–(6.42), M11–M22 (6.45)–(6.56), the two
//! statements of W2 (Prop 6.1 vs (6.41)), σ_{R,ω} re-derived from (6.36), and the regrouping
//! steps (6.28), (6.37), (6.40).
//!
//! Every matrix is typed in here a second time, term by term from the printed formula, and
//! compared with the `bounds` crate (the code the rest of the audit uses) at random points: half
//! drawn from a broad box of plants, gains and parameters, half at the audited plant, gains and
//! parameters with random multipliers c1, c2.

use bounds::{Analysis, AnalysisParams, PlantConstants, W2Variant};
use model::Gains;
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use crate::checks::attitude::{attitude_error, psi};
use crate::checks::sample::{angle_for_psi, rotation, rotation_up_to, vector};
use crate::checks::{identity_on_samples, rel};
use crate::judge::{AuditContext, Outcome};

/// Every symbol of Sec. 6.3–6.4 at one point, with the multipliers c1, c2.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sym {
    pub m: f64,
    pub g: f64,
    pub jmin: f64,
    pub jmax: f64,
    pub gamma: f64,
    pub kp: f64,
    pub kv: f64,
    pub kr: f64,
    pub kw: f64,
    pub psi: f64,
    pub delta: f64,
    pub wmax: f64,
    pub epmax: f64,
    pub c1: f64,
    pub c2: f64,
}

fn log_uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    (lo.ln() + (hi.ln() - lo.ln()) * rng.random::<f64>()).exp()
}

impl Sym {
    /// A point of the broad box: m ∈ [0.2, 20], g ∈ [1, 20], λ(J) ∈ [0.005, 0.5], γ ∈ [0.1, 20],
    /// gains ∈ [0.01, 50] (log-uniform), ψ ∈ (0, 1), δ ∈ [0, 0.95), ω^max, e_p^max ∈ [0.01, 20],
    /// c1 ∈ [0, 2√(m k_p)), c2 ∈ [0, 2√(λ_min(J) k_R)) (both sides of the (E.1), (E.3) bounds).
    pub fn random(rng: &mut ChaCha8Rng) -> Sym {
        let jmin = log_uniform(rng, 0.005, 0.5);
        let mut s = Sym {
            m: log_uniform(rng, 0.2, 20.0),
            g: rng.random_range(1.0..20.0),
            jmin,
            jmax: jmin * (1.0 + 3.0 * rng.random::<f64>()),
            gamma: log_uniform(rng, 0.1, 20.0),
            kp: log_uniform(rng, 0.01, 50.0),
            kv: log_uniform(rng, 0.01, 50.0),
            kr: log_uniform(rng, 0.01, 50.0),
            kw: log_uniform(rng, 0.01, 50.0),
            psi: rng.random_range(1e-3..0.999),
            delta: rng.random_range(0.0..0.95),
            wmax: log_uniform(rng, 0.01, 20.0),
            epmax: log_uniform(rng, 0.01, 20.0),
            c1: 0.0,
            c2: 0.0,
        };
        s.c1 = 2.0 * (s.m * s.kp).sqrt() * rng.random::<f64>();
        s.c2 = 2.0 * (s.jmin * s.kr).sqrt() * rng.random::<f64>();
        s
    }

    /// The audited plant, gains and parameters, with c1, c2 drawn as in [`Sym::random`].
    pub fn at(an: &Analysis, rng: &mut ChaCha8Rng) -> Sym {
        let (p, k, q) = (an.plant, an.gains, an.params);
        let mut s = Sym {
            m: p.mass,
            g: p.gravity,
            jmin: p.j_min,
            jmax: p.j_max,
            gamma: p.gamma,
            kp: k.kp,
            kv: k.kv,
            kr: k.kr,
            kw: k.kw,
            psi: q.psi,
            delta: q.delta,
            wmax: q.omega_max,
            epmax: q.ep_max,
            c1: 0.0,
            c2: 0.0,
        };
        s.c1 = 2.0 * (s.m * s.kp).sqrt() * rng.random::<f64>();
        s.c2 = 2.0 * (s.jmin * s.kr).sqrt() * rng.random::<f64>();
        s
    }

    /// Alternately a broad point and a point at the audited analysis (when there is one).
    pub fn draw(base: Option<&Analysis>, rng: &mut ChaCha8Rng) -> Sym {
        match base {
            Some(an) if rng.random::<bool>() => Sym::at(an, rng),
            _ => Sym::random(rng),
        }
    }

    /// The same point as the `bounds` crate sees it.
    pub fn analysis(&self) -> Analysis {
        Analysis::new(
            PlantConstants {
                mass: self.m,
                gravity: self.g,
                j_min: self.jmin,
                j_max: self.jmax,
                gamma: self.gamma,
            },
            Gains {
                kp: self.kp,
                kv: self.kv,
                kr: self.kr,
                kw: self.kw,
            },
            AnalysisParams {
                psi: self.psi,
                delta: self.delta,
                omega_max: self.wmax,
                ep_max: self.epmax,
            },
        )
    }

    /// e_R^max = √(ψ(2 − ψ)) (6.53).
    pub fn e(&self) -> f64 {
        (self.psi * (2.0 - self.psi)).sqrt()
    }

    /// 1 + δ/(1 − δ²), the heading factor of (D.8) that (6.36), (6.37) carry.
    pub fn heading(&self) -> f64 {
        1.0 + self.delta / (1.0 - self.delta * self.delta)
    }

    /// α (6.38), typed from the text.
    pub fn alpha(&self) -> f64 {
        self.heading() / (self.m * self.m * self.g)
    }

    /// β (6.39).
    pub fn beta(&self) -> f64 {
        self.jmax * self.wmax
    }

    pub fn json(&self) -> Value {
        json!({
            "m": self.m, "g": self.g, "lambda_min_J": self.jmin, "lambda_max_J": self.jmax,
            "gamma": self.gamma, "kp": self.kp, "kv": self.kv, "kR": self.kr, "kw": self.kw,
            "psi": self.psi, "delta": self.delta, "omega_max": self.wmax, "ep_max": self.epmax,
            "c1": self.c1, "c2": self.c2,
        })
    }
}

/// The audited analysis (plant constants of the platform, gains, parameters), if γ exists.
pub(crate) fn audited_analysis(ctx: &AuditContext) -> Result<Analysis, Outcome> {
    let plant = PlantConstants::from_platform(&ctx.platform).map_err(|e| {
        Outcome::not_checked(format!(
            "the Ch. 6 analysis needs γ of (6.26), which this platform lacks: {e}"
        ))
    })?;
    Ok(Analysis::new(plant, ctx.gains, ctx.params))
}

const BROAD: &str = "half broad random (plant, gains, params; Sym::random), half the audited ones; c1 ~ U[0, 2√(m k_p)), c2 ~ U[0, 2√(λ_min(J) k_R))";

// ---- The printed matrices, typed from the text -------------------------------------------------

/// (6.29) as printed.
pub(crate) fn w1_printed(s: &Sym) -> Matrix2<f64> {
    let e = s.e();
    Matrix2::new(
        s.c1 * (s.kp / s.m) * (1.0 - e),
        -s.c1 * (s.kv / (2.0 * s.m)) * (1.0 + e),
        -s.c1 * (s.kv / (2.0 * s.m)) * (1.0 + e),
        s.kv * (1.0 - e) - s.c1,
    )
}

/// (6.30) as printed.
pub(crate) fn w12_printed(s: &Sym) -> Matrix2<f64> {
    Matrix2::new(
        s.c1 * (s.g + s.kr * s.gamma / s.m),
        s.c1 * (s.gamma / s.m) * (s.jmax * s.wmax + s.kw),
        s.kp * s.epmax + s.m * s.g + s.gamma * s.kr,
        s.gamma * (s.jmax * s.wmax + s.kw),
    )
}

/// σ_{R,ω} as printed after (6.42) (and in Prop 6.1).
pub(crate) fn sigma_printed(s: &Sym) -> f64 {
    let a = s.alpha();
    s.c2 * (s.kw / s.jmin + s.kv * s.gamma * a * (s.m * s.g + s.kr * s.gamma))
        + s.kr * s.kv * s.gamma * a * (s.beta() + s.kw)
}

/// W2 with λ(J) in entry (0,0) and σ given: (6.41) with λ_max, Prop 6.1 with λ_min.
fn w2_with(s: &Sym, j00: f64, sigma: f64) -> Matrix2<f64> {
    let a = s.alpha();
    Matrix2::new(
        s.c2 * s.kr / j00 - s.kr * s.kv * a * (s.m * s.g + s.kr * s.gamma),
        -sigma / 2.0,
        -sigma / 2.0,
        s.kw - s.c2 * (1.0 + s.kv * s.gamma * a * (s.beta() + s.kw)),
    )
}

/// (6.41) as printed.
pub(crate) fn w2_printed(s: &Sym) -> Matrix2<f64> {
    w2_with(s, s.jmax, sigma_printed(s))
}

/// W2 as printed in the statement of Prop 6.1 (λ_min(J) in entry (0,0)).
pub(crate) fn w2_proposition(s: &Sym) -> Matrix2<f64> {
    w2_with(s, s.jmin, sigma_printed(s))
}

/// (6.42) as printed.
pub(crate) fn w21_printed(s: &Sym) -> Matrix2<f64> {
    let a = s.alpha();
    let e = s.e();
    let vel = (s.kv * s.kv / s.m - s.kp).abs() + s.kv * s.kv / s.m * e;
    Matrix2::new(
        s.kr * s.kp * s.kv * a * (1.0 + e),
        s.c2 * s.kp * s.kv * a * (1.0 + e),
        s.kr * a * s.m * vel,
        s.c2 * a * s.m * vel,
    )
}

pub(crate) fn m11_printed(s: &Sym) -> Matrix2<f64> {
    Matrix2::new(s.kp, -s.c1, -s.c1, s.m)
}
pub(crate) fn m12_printed(s: &Sym) -> Matrix2<f64> {
    Matrix2::new(s.kp, s.c1, s.c1, s.m)
}
pub(crate) fn m21_printed(s: &Sym) -> Matrix2<f64> {
    Matrix2::new(s.kr, -s.c2, -s.c2, s.jmin)
}
pub(crate) fn m22_printed(s: &Sym) -> Matrix2<f64> {
    Matrix2::new(2.0 * s.kr / (2.0 - s.psi), s.c2, s.c2, s.jmax)
}

mod definitions;
mod lyapunov_function;
mod regrouping;
mod statements;

pub use definitions::*;
pub use lyapunov_function::*;
pub use regrouping::*;
pub use statements::*;

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// The broad box of [`Sym::random`] is the premise set its checks sample: every draw must lie
    /// in it as documented — in particular λ_min(J) ≤ λ_max(J) ≤ 4 λ_min(J), so no check ever
    /// judges a claim at an inertia that is not one.
    #[test]
    fn sym_random_draws_points_of_the_broad_box() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for _ in 0..2000 {
            let s = Sym::random(&mut rng);
            assert!(
                (0.2..=20.0).contains(&s.m) && (1.0..20.0).contains(&s.g),
                "{s:?}"
            );
            assert!((0.005..=0.5).contains(&s.jmin), "{s:?}");
            assert!(s.jmin <= s.jmax && s.jmax <= 4.0 * s.jmin, "{s:?}");
            assert!((0.1..=20.0).contains(&s.gamma), "{s:?}");
            for k in [s.kp, s.kv, s.kr, s.kw] {
                assert!((0.01..=50.0).contains(&k), "{s:?}");
            }
            assert!(
                s.psi > 0.0 && s.psi < 1.0 && (0.0..0.95).contains(&s.delta),
                "{s:?}"
            );
            assert!((0.01..=20.0).contains(&s.wmax) && (0.01..=20.0).contains(&s.epmax));
            assert!(s.c1 >= 0.0 && s.c1 < 2.0 * (s.m * s.kp).sqrt(), "{s:?}");
            assert!(s.c2 >= 0.0 && s.c2 < 2.0 * (s.jmin * s.kr).sqrt(), "{s:?}");
        }
    }
}
