//! Certificates, independent of any optimiser, that no multipliers can satisfy a criterion.
//! They use only λ_min(X) ≤ X_ii, ‖X‖ ≥ |X_ij|, and that a PD matrix has PD principal minors.
//! The entry W̃[1,0] = k_p e_p^max + mg + γk_R + κ W21[1,0] does not depend on c1 or c2: it is
//! the ‖v‖‖e_R‖ coupling, and it alone can make (6.11) impossible.

use serde::Serialize;

use crate::quantities::{Analysis, W2Variant};
use crate::region::Criterion;

/// "lhs ≤ rhs ⇒ impossible": an upper bound on the good side vs a lower bound on the bad side.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Obstruction {
    pub criterion: Criterion,
    pub kappa_free: bool,
    /// Upper bound, over the whole search box, of the quantity that must be large.
    pub good_upper: f64,
    /// Lower bound, over the whole box, of the quantity that must be small.
    pub bad_lower: f64,
    /// good_upper ≤ bad_lower: the criterion fails for every admissible (c1, c2) (and κ).
    pub impossible: bool,
}

impl Analysis {
    /// Tries to certify that `criterion` fails for every (c1, c2) of its search box (and every
    /// κ > 0 when `kappa_free`). `None` when the (6.8)–(6.10) intervals are already empty.
    pub fn obstruction(
        &self,
        variant: W2Variant,
        criterion: Criterion,
        kappa_free: bool,
    ) -> Option<Obstruction> {
        let e = self.attitude_error_max();
        let k = self.w2_coefficients(variant);
        let a = self.w12(0.0)[(1, 0)]; // independent of c1
        let b = self.w21(0.0)[(1, 0)]; // independent of c2
        let (good_upper, bad_lower) = match criterion {
            Criterion::Final => {
                // λ_min(W1) ≤ W1[0,0] = c1 k_p(1 − e)/m; λ_min(W2) ≤ W2[1,1] = k_ω − d c2.
                let c1 = self.c1_interval().ok()?.upper;
                let c2 = self.c2_interval(variant).ok()?;
                let l1 = c1 * self.gains.kp / self.plant.mass * (1.0 - e);
                let l2 = k.kw - k.d * c2.lower;
                // Need 4κ λ1 λ2 > (a + κb)²; min over κ of (a + κb)²/(4κ) is ab.
                if kappa_free {
                    (l1 * l2, a * b)
                } else {
                    (4.0 * l1 * l2, (a + b).powi(2))
                }
            }
            Criterion::Block => {
                // Principal minor on (‖v‖, ‖e_R‖): W1[1,1]·κW2[0,0] > (a + κb)²/4.
                let w11 = self.gains.kv * (1.0 - e);
                let c2cap = (self.plant.j_min * self.gains.kr).sqrt();
                let w00 = k.a * c2cap - k.b;
                if kappa_free {
                    (w11 * w00, a * b)
                } else {
                    (w11 * w00, (a + b).powi(2) / 4.0)
                }
            }
        };
        Some(Obstruction {
            criterion,
            kappa_free,
            good_upper,
            bad_lower,
            impossible: good_upper <= bad_lower,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::thesis_analysis;
    use crate::tuning::tune;

    /// The obstruction's two numbers are the bounds its comment derives, from the Analysis
    /// matrices: λ_min(W1) ≤ W1[0,0] at c1^max, λ_min(W2) ≤ W2[1,1] at c2^min (Final); the principal
    /// minor W1[1,1](c1 = 0)·W2[0,0](√(λ_min(J) k_R)) (Block); against (a + b)², (a + b)²/4 or ab with
    /// a = W12[1,0], b = W21[1,0]. And the Final upper bound is one: ≥ 4λ_min(W1)λ_min(W2) on the box.
    #[test]
    fn the_obstruction_bounds_are_the_derived_ones() {
        let an = thesis_analysis();
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * (1.0 + y.abs());
        let (a, b) = (an.w12(0.0)[(1, 0)], an.w21(0.0)[(1, 0)]);
        for v in W2Variant::ALL {
            let c1 = an.c1_interval().unwrap().upper;
            let c2 = an.c2_interval(v).unwrap();
            let (w1, w2) = (an.w1(c1)[(0, 0)], an.w2(c2.lower, v)[(1, 1)]);
            let f = an.obstruction(v, Criterion::Final, false).unwrap();
            assert!(close(f.good_upper, 4.0 * w1 * w2) && close(f.bad_lower, (a + b).powi(2)));
            let ff = an.obstruction(v, Criterion::Final, true).unwrap();
            assert!(close(ff.good_upper, w1 * w2) && close(ff.bad_lower, a * b));
            let c2cap = (an.plant.j_min * an.gains.kr).sqrt();
            let minor = an.w1(0.0)[(1, 1)] * an.w2(c2cap, v)[(0, 0)];
            let bl = an.obstruction(v, Criterion::Block, false).unwrap();
            assert!(close(bl.good_upper, minor) && close(bl.bad_lower, (a + b).powi(2) / 4.0));
            let bf = an.obstruction(v, Criterion::Block, true).unwrap();
            assert!(close(bf.good_upper, minor) && close(bf.bad_lower, a * b));
            for i in 1..10 {
                for j in 1..10 {
                    let x1 = c1 * i as f64 / 10.0;
                    let x2 = c2.lower + (c2.upper - c2.lower) * j as f64 / 10.0;
                    let l1 = crate::linalg::lambda_min2(&an.w1(x1));
                    let l2 = crate::linalg::lambda_min2(&an.w2(x2, v));
                    assert!(4.0 * l1 * l2 <= f.good_upper, "{v:?} at ({x1}, {x2})");
                }
            }
        }
    }

    #[test]
    fn certificate_agrees_with_optimiser_on_thesis_gains() {
        let an = thesis_analysis();
        for v in W2Variant::ALL {
            for (c, kf) in [
                (Criterion::Final, false),
                (Criterion::Final, true),
                (Criterion::Block, false),
            ] {
                let o = an.obstruction(v, c, kf).unwrap();
                assert!(o.impossible, "{v:?} {c:?} κ free {kf}: {o:?}");
                // Soundness: the optimiser cannot find a point the certificate rules out.
                let t = tune(&an, v, c, kf, 7).unwrap();
                assert!(!t.holds && t.objective < 0.0);
            }
        }
    }

    #[test]
    fn certificate_is_not_vacuous() {
        // Negative control: weak coupling (small g, γ, e_p^max, ψ, and k_v²/m = k_p so W21[1,0]
        // nearly vanishes) is not obstructed.
        let mut an = thesis_analysis();
        an.plant.gravity = 0.01;
        an.params.psi = 1e-4;
        an.gains.kv = (an.plant.mass * an.gains.kp).sqrt();
        an.plant.gamma = 1e-3;
        an.params.ep_max = 1e-3;
        let o = an
            .obstruction(W2Variant::Rederived, Criterion::Block, false)
            .unwrap();
        assert!(!o.impossible, "{o:?}");
    }
}
