//! (6.8)–(6.10), (E.1)–(E.10): the admissible (c1, c2) intervals of the near-hover LMI
//! ([`super::thesis_v`]) evaluated in interval arithmetic, so that "the witness lies inside (6.8)–(6.10)"
//! and "the Farkas box covers (6.8)–(6.10)" are decided soundly rather than on the f64 values of
//! `Analysis::{c1_interval, c2_interval}`.
//!
//! The same formulas as `bounds::conditions` with the printed W2 (`W2Variant::Printed`), on the
//! same f64 inputs: the plant constants (m, g, λ_min(J), λ_max(J), γ), the gains and (ψ, δ, ω^max)
//! are data, as in the scalar certificates of [`super::claims`]; everything computed from them is
//! enclosed (outward rounding). A bound whose enclosure is empty or unbounded, or a discriminant not
//! certainly > 0, gives `None`.

use inari::Interval;
use serde::Serialize;

use super::scalar::point;
use crate::quantities::Analysis;

/// Enclosures of the ends of the admissible intervals: the true c1^max lies in `c1_max`, the true
/// c2^min in `c2_min`, the true c2^max in `c2_max`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AdmissibleEnclosure {
    /// (inf, sup) of the enclosure of c1^max (6.8), (E.1), (E.2).
    pub c1_max: (f64, f64),
    /// (inf, sup) of the enclosure of c2^min (E.4), (E.10).
    pub c2_min: (f64, f64),
    /// (inf, sup) of the enclosure of c2^max (E.3), (E.5), (E.10).
    pub c2_max: (f64, f64),
}

fn pair(i: Interval) -> Option<(f64, f64)> {
    (!i.is_empty() && i.inf().is_finite() && i.sup().is_finite()).then(|| (i.inf(), i.sup()))
}

impl AdmissibleEnclosure {
    /// The enclosures for `an` (printed W2), or `None` when one is not decided.
    pub fn of(an: &Analysis) -> Option<Self> {
        let p = |x: f64| point(x);
        let (m, g) = (p(an.plant.mass), p(an.plant.gravity));
        let (jmin, jmax, gam) = (p(an.plant.j_min), p(an.plant.j_max), p(an.plant.gamma));
        let (kp, kv, kr, kw) = (
            p(an.gains.kp),
            p(an.gains.kv),
            p(an.gains.kr),
            p(an.gains.kw),
        );
        let (psi, delta, omega_max) =
            (p(an.params.psi), p(an.params.delta), p(an.params.omega_max));
        let (one, two, four) = (p(1.0), p(2.0), p(4.0));
        // (6.36): e_R^max = √(ψ(2 − ψ)).
        let e = (psi * (two - psi)).sqrt();
        // (6.8), (E.1), (E.2).
        let c1_max = (m * kp).sqrt().min(kv * (one - e)).min(
            four * kp * kv * m * (e - one).sqr()
                / (kv.sqr() * (e + one).sqr() + four * kp * m * (one - e)),
        );
        // (6.38), (6.39): α, β.
        let al = (one + delta / (one - delta.sqr())) / (m.sqr() * g);
        let be = jmax * omega_max;
        let weight = m * g;
        // (6.41) printed: the W2 coefficients of `Analysis::w2_coefficients(Printed)`.
        let a = kr / jmax;
        let b = kr * kv * al * (weight + kr * gam);
        let s1 = kw / jmin + kv * gam * al * (weight + kr * gam);
        let s0 = kr * kv * gam * al * (be + kw);
        let d = one + kv * gam * al * (be + kw);
        // (E.6): det W2 = −A c2² + B c2 − C.
        let qa = s1.sqr() / four + a * d;
        let qb = a * kw + b * d - s1 * s0 / two;
        let qc = b * kw + s0.sqr() / four;
        let disc = qb.sqr() - four * qa * qc;
        if disc.is_empty() || disc.inf() <= 0.0 || qb.is_empty() || qb.inf() <= 0.0 {
            return None;
        }
        let s = disc.sqrt();
        let (minus, plus) = ((qb - s) / (two * qa), (qb + s) / (two * qa));
        let c2_max = (jmin * kr)
            .sqrt()
            .min((jmax * kr * two / (two - psi)).sqrt())
            .min(kw / d)
            .min(plus);
        let c2_min = (b / a).max(minus);
        Some(AdmissibleEnclosure {
            c1_max: pair(c1_max)?,
            c2_min: pair(c2_min)?,
            c2_max: pair(c2_max)?,
        })
    }

    /// (c1, c2) lies in the open admissible set for every value the enclosures allow:
    /// 0 < c1 < inf c1^max and sup c2^min < c2 < inf c2^max.
    pub fn certainly_contains(&self, c1: f64, c2: f64) -> bool {
        0.0 < c1 && c1 < self.c1_max.0 && self.c2_min.1 < c2 && c2 < self.c2_max.0
    }

    /// The closed box [0, sup c1^max] × [inf c2^min, sup c2^max] ⊇ the closure of the admissible
    /// set: a Farkas certificate on it covers every admissible (c1, c2).
    pub fn outer(&self) -> ((f64, f64), (f64, f64)) {
        ((0.0, self.c1_max.1), (self.c2_min.0, self.c2_max.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::AnalysisParams;
    use crate::plant::PlantConstants;
    use crate::quantities::W2Variant;
    use model::{Gains, Platform};

    fn thesis() -> Analysis {
        Analysis::new(
            PlantConstants::from_platform(&Platform::thesis_quadrotor()).unwrap(),
            Gains::THESIS,
            AnalysisParams::thesis_reproduction(),
        )
    }

    /// The enclosures contain the f64 ends of `Analysis::{c1_interval, c2_interval}` and are thin.
    #[test]
    fn the_enclosures_contain_the_f64_intervals() {
        let an = thesis();
        let e = AdmissibleEnclosure::of(&an).expect("decided");
        let c1 = an.c1_interval().unwrap().upper;
        let c2 = an.c2_interval(W2Variant::Printed).unwrap();
        for ((lo, hi), x) in [(e.c1_max, c1), (e.c2_min, c2.lower), (e.c2_max, c2.upper)] {
            assert!(lo <= x && x <= hi, "{x} ∉ [{lo}, {hi}]");
            assert!(hi - lo < 1e-12 * (1.0 + x.abs()), "[{lo}, {hi}]");
        }
        let ((a, b), (c, d)) = e.outer();
        assert!(a == 0.0 && b >= c1 && c <= c2.lower && d >= c2.upper);
    }

    /// Over random plants, gains and parameters (seeded), wherever both are decided the enclosures
    /// contain the f64 ends of `Analysis::{c1_interval, c2_interval}` and are thin: every term of
    /// the min in (6.8), (6.9)–(6.10) is transcribed right, not only the ones active at the thesis
    /// numbers (there the det W1 bound of c1 and c_{2,+} decide).
    #[test]
    fn the_enclosures_contain_the_f64_intervals_over_random_analyses() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(52);
        let mut decided = 0;
        for _ in 0..400 {
            let mut an = thesis();
            let mut log_uniform = |lo: f64, hi: f64| 10f64.powf(rng.random_range(lo..hi));
            an.plant.mass = log_uniform(-1.0, 2.0);
            an.plant.j_min = log_uniform(-3.0, -1.0);
            an.plant.j_max = an.plant.j_min * log_uniform(0.0, 1.0);
            an.plant.gamma = log_uniform(-2.0, 1.0);
            an.gains.kp = log_uniform(-2.0, 2.5);
            an.gains.kv = log_uniform(-2.0, 2.5);
            an.gains.kr = log_uniform(-2.0, 2.0);
            an.gains.kw = log_uniform(-2.0, 2.0);
            an.params.psi = log_uniform(-3.0, -0.05);
            an.params.omega_max = log_uniform(-3.0, 0.0);
            an.params.delta = 0.5 * log_uniform(-3.0, 0.0);
            let (Some(e), Ok(c1), Ok(c2)) = (
                AdmissibleEnclosure::of(&an),
                an.c1_interval(),
                an.c2_interval(W2Variant::Printed),
            ) else {
                continue;
            };
            decided += 1;
            let ends = [
                (e.c1_max, c1.upper),
                (e.c2_min, c2.lower),
                (e.c2_max, c2.upper),
            ];
            for ((lo, hi), x) in ends {
                let tol = 1e-12 * (1.0 + x.abs());
                assert!(
                    lo <= x && x <= hi && hi - lo < tol,
                    "{x} vs [{lo}, {hi}]: {an:?}"
                );
            }
        }
        assert!(
            decided > 40,
            "the sweep must reach decided enclosures ({decided})"
        );
    }

    /// Negative controls: points on or past the ends are not certainly inside.
    #[test]
    fn points_at_or_past_the_ends_are_refused() {
        let an = thesis();
        let e = AdmissibleEnclosure::of(&an).unwrap();
        let mid2 = 0.5 * (e.c2_min.1 + e.c2_max.0);
        assert!(e.certainly_contains(0.5 * e.c1_max.0, mid2));
        assert!(!e.certainly_contains(e.c1_max.1, mid2));
        assert!(!e.certainly_contains(0.0, mid2));
        assert!(!e.certainly_contains(0.1, e.c2_max.0));
        assert!(!e.certainly_contains(0.1, e.c2_min.1));
        assert!(!e.certainly_contains(0.1, 1.1 * e.c2_max.1));
    }
}
