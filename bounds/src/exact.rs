//! App. E in exact rational arithmetic: the determinant expansions behind (E.2) and (E.6)–(E.9)
//! and the Sylvester steps (E.1)–(E.5), at many random rational points. e_R^max, α, β, γ, λ(J)
//! are free rationals (every identity is polynomial in them), so nothing is rounded.
//! The formulas are transcribed here a second time, from the thesis, on purpose: an independent
//! transcription is what makes the comparison with the f64 code meaningful.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::quantities::{Analysis, W2Variant};
use crate::region::Criterion;
use crate::synthesis::Multipliers;

type Q = BigRational;

fn q(n: i64, d: i64) -> Q {
    Q::new(BigInt::from(n), BigInt::from(d))
}

fn qf(x: f64) -> Q {
    Q::from_float(x).unwrap_or_else(Q::zero)
}

/// Positive definiteness of a symmetric matrix by exact Gaussian elimination (all pivots > 0,
/// which is Sylvester's criterion on the leading minors).
pub fn is_pd_exact(mut m: Vec<Vec<Q>>) -> bool {
    let n = m.len();
    for k in 0..n {
        if !m[k][k].is_positive() {
            return false;
        }
        let (top, bottom) = m.split_at_mut(k + 1);
        let pivot = &top[k];
        for row in bottom.iter_mut() {
            let f = &row[k] / &pivot[k];
            for (x, p) in row.iter_mut().zip(pivot.iter()).skip(k) {
                *x -= &f * p;
            }
        }
    }
    true
}

fn pd2_trace_det(m: &[[Q; 2]; 2]) -> bool {
    let tr = &m[0][0] + &m[1][1];
    let det = &m[0][0] * &m[1][1] - &m[0][1] * &m[1][0];
    tr.is_positive() && det.is_positive()
}

fn to_q<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> Vec<Vec<Q>> {
    (0..R)
        .map(|i| (0..C).map(|j| qf(m[(i, j)])).collect())
        .collect()
}

/// Exact confirmation that the matrices a positive admissibility score relies on are PD on their
/// f64 entries: M11, M21 and M (block), or M11, M21, W1, W2 (final, whose margin involves
/// irrational eigenvalues and is taken from f64).
pub fn certificate_is_pd(
    an: &Analysis,
    m: &Multipliers,
    variant: W2Variant,
    criterion: Criterion,
) -> bool {
    let base = is_pd_exact(to_q(&an.m11(m.c1))) && is_pd_exact(to_q(&an.m21(m.c2)));
    base && match criterion {
        Criterion::Block => is_pd_exact(to_q(
            &an.block_matrix_weighted(m.c1, m.c2, variant, m.kappa),
        )),
        Criterion::Final => {
            is_pd_exact(to_q(&an.w1(m.c1)))
                && is_pd_exact(to_q(&an.w2(m.c2, variant)))
                && an
                    .final_condition_weighted(m.c1, m.c2, variant, m.kappa)
                    .margin
                    > 0.0
        }
    }
}

/// A random rational point: every symbol of App. E.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RationalPoint {
    /// (symbol, value as "p/q").
    pub values: Vec<(&'static str, String)>,
}

struct Point {
    m: Q,
    g: Q,
    kp: Q,
    kv: Q,
    kr: Q,
    kw: Q,
    jmin: Q,
    jmax: Q,
    gamma: Q,
    alpha: Q,
    beta: Q,
    e: Q,
    psi: Q,
    c1: Q,
    c2: Q,
}

impl Point {
    fn random(rng: &mut ChaCha8Rng) -> Self {
        let mut pos = |hi: i64| q(rng.random_range(1..=hi * 97), 97 * rng.random_range(1..=4));
        let (m, g, kp, kv, kr, kw) = (pos(5), pos(10), pos(10), pos(10), pos(10), pos(3));
        let jmin = pos(1);
        let jmax = &jmin + pos(1);
        let (gamma, alpha, beta) = (pos(4), pos(1) / q(10, 1), pos(2));
        let (c1, c2) = (pos(2), pos(1));
        let e = q(rng.random_range(0..97), 97);
        let psi = q(rng.random_range(1..97), 97);
        Point {
            m,
            g,
            kp,
            kv,
            kr,
            kw,
            jmin,
            jmax,
            gamma,
            alpha,
            beta,
            e,
            psi,
            c1,
            c2,
        }
    }

    fn describe(&self) -> RationalPoint {
        let f = |s: &'static str, v: &Q| (s, v.to_string());
        RationalPoint {
            values: vec![
                f("m", &self.m),
                f("g", &self.g),
                f("kp", &self.kp),
                f("kv", &self.kv),
                f("kR", &self.kr),
                f("kw", &self.kw),
                f("lambda_min(J)", &self.jmin),
                f("lambda_max(J)", &self.jmax),
                f("gamma", &self.gamma),
                f("alpha", &self.alpha),
                f("beta", &self.beta),
                f("e_R^max", &self.e),
                f("psi", &self.psi),
                f("c1", &self.c1),
                f("c2", &self.c2),
            ],
        }
    }

    fn one_minus_e(&self) -> Q {
        Q::one() - &self.e
    }

    /// (6.29): W1.
    fn w1(&self) -> [[Q; 2]; 2] {
        let two = q(2, 1);
        let off = -(&self.c1 * &self.kv / (&two * &self.m)) * (Q::one() + &self.e);
        [
            [
                &self.c1 * &self.kp / &self.m * self.one_minus_e(),
                off.clone(),
            ],
            [off, &self.kv * self.one_minus_e() - &self.c1],
        ]
    }

    /// (6.8), (E.2): the third term.
    fn t3(&self) -> Q {
        let four = q(4, 1);
        &four * &self.kp * &self.kv * &self.m * self.one_minus_e() * self.one_minus_e()
            / (&self.kv * &self.kv * (Q::one() + &self.e) * (Q::one() + &self.e)
                + &four * &self.kp * &self.m * self.one_minus_e())
    }

    fn mg_krg(&self) -> Q {
        &self.m * &self.g + &self.kr * &self.gamma
    }

    /// (6.41), Prop 6.1, (6.37): W2 per variant, as printed in either or re-derived.
    fn w2(&self, v: W2Variant) -> [[Q; 2]; 2] {
        let j00 = if v == W2Variant::Proposition {
            &self.jmin
        } else {
            &self.jmax
        };
        let middle = match v {
            W2Variant::Rederived => &self.kv * &self.alpha * self.mg_krg(),
            _ => &self.kv * &self.gamma * &self.alpha * self.mg_krg(),
        };
        let spin = &self.beta + &self.kw;
        let sigma = &self.c2 * (&self.kw / &self.jmin + middle)
            + &self.kr * &self.kv * &self.gamma * &self.alpha * &spin;
        let off = -sigma / q(2, 1);
        [
            [
                &self.c2 * &self.kr / j00 - &self.kr * &self.kv * &self.alpha * self.mg_krg(),
                off.clone(),
            ],
            [
                off,
                &self.kw - &self.c2 * (Q::one() + &self.kv * &self.gamma * &self.alpha * spin),
            ],
        ]
    }

    /// (E.7)–(E.9) as printed.
    fn abc_printed(&self) -> (Q, Q, Q) {
        let quarter = q(1, 4);
        let half = q(1, 2);
        let spin = &self.beta + &self.kw;
        let s = &self.kw / &self.jmin + &self.kv * &self.gamma * &self.alpha * self.mg_krg();
        let d = Q::one() + &self.kv * &self.gamma * &self.alpha * &spin;
        let a = &quarter * &s * &s + &self.kr / &self.jmax * &d;
        let b = &self.kr * &self.kv * &self.alpha * self.mg_krg() * &d
            + &self.kr * &self.kw / &self.jmax
            - &half * &s * (&self.kr * &self.kv * &self.gamma * &self.alpha * &spin);
        let c = &self.kr
            * &self.kv
            * &self.alpha
            * (&quarter
                * &self.kr
                * &self.kv
                * &self.gamma
                * &self.gamma
                * &self.alpha
                * &spin
                * &spin
                + &self.kw * self.mg_krg());
        (a, b, c)
    }
}

fn det(m: &[[Q; 2]; 2]) -> Q {
    &m[0][0] * &m[1][1] - &m[0][1] * &m[1][0]
}

/// One algebraic claim of App. E checked at `points` random rational points.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlgebraCheck {
    pub claim: &'static str,
    pub points: usize,
    /// How many points fell on the "true" side of an equivalence (to show both sides were hit).
    pub true_side: usize,
    /// The first point where the two sides differ, if any.
    pub mismatch: Option<RationalPoint>,
}

impl AlgebraCheck {
    pub fn holds(&self) -> bool {
        self.mismatch.is_none()
    }
}

fn run(
    claim: &'static str,
    points: usize,
    seed: u64,
    f: impl Fn(&Point) -> (bool, bool),
) -> AlgebraCheck {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut true_side = 0;
    for _ in 0..points {
        let p = Point::random(&mut rng);
        let (ok, side) = f(&p);
        true_side += side as usize;
        if !ok {
            return AlgebraCheck {
                claim,
                points,
                true_side,
                mismatch: Some(p.describe()),
            };
        }
    }
    AlgebraCheck {
        claim,
        points,
        true_side,
        mismatch: None,
    }
}

/// (E.6), (E.7)–(E.9): det W2 = −A c2² + B c2 − C with the printed A, B, C, for W2 of `variant`.
pub fn check_det_w2(variant: W2Variant, points: usize, seed: u64) -> AlgebraCheck {
    run(
        "(E.6)-(E.9): det W2 = -A c2^2 + B c2 - C",
        points,
        seed,
        |p| {
            let (a, b, c) = p.abc_printed();
            let rhs = -(&a * &p.c2 * &p.c2) + &b * &p.c2 - c;
            (det(&p.w2(variant)) == rhs, true)
        },
    )
}

/// All App. E checks for the printed statements.
pub fn check_appendix_e(points: usize, seed: u64) -> Vec<AlgebraCheck> {
    vec![
        run(
            "(E.2): det W1 = c1 (k_v^2(1+e)^2 + 4 k_p m (1-e)) (T3 - c1) / (4 m^2)",
            points,
            seed,
            |p| {
                let four = q(4, 1);
                let dd = &p.kv * &p.kv * (Q::one() + &p.e) * (Q::one() + &p.e)
                    + &four * &p.kp * &p.m * p.one_minus_e();
                let rhs = &p.c1 * dd * (p.t3() - &p.c1) / (&four * &p.m * &p.m);
                (det(&p.w1()) == rhs, p.c1 < p.t3())
            },
        ),
        run(
            "(E.1): M11, M12 PD <=> c1 < sqrt(m k_p)",
            points,
            seed + 1,
            |p| {
                let m11 = [[p.kp.clone(), -p.c1.clone()], [-p.c1.clone(), p.m.clone()]];
                let m12 = [[p.kp.clone(), p.c1.clone()], [p.c1.clone(), p.m.clone()]];
                let sylv = &p.c1 * &p.c1 < &p.m * &p.kp;
                (
                    pd2_trace_det(&m11) == sylv && pd2_trace_det(&m12) == sylv,
                    sylv,
                )
            },
        ),
        run(
            "(E.2): W1 PD <=> c1 < k_v(1-e) and c1 < T3",
            points,
            seed + 2,
            |p| {
                let sylv = p.c1 < &p.kv * p.one_minus_e() && p.c1 < p.t3();
                (pd2_trace_det(&p.w1()) == sylv, sylv)
            },
        ),
        run(
            "(E.3): M21 PD <=> c2 < sqrt(lambda_min(J) k_R)",
            points,
            seed + 3,
            |p| {
                let m21 = [
                    [p.kr.clone(), -p.c2.clone()],
                    [-p.c2.clone(), p.jmin.clone()],
                ];
                let sylv = &p.c2 * &p.c2 < &p.jmin * &p.kr;
                (pd2_trace_det(&m21) == sylv, sylv)
            },
        ),
        run(
            "(E.4): M22 PD <=> c2 < sqrt(lambda_max(J) k_R 2/(2-psi)), never active after (E.3)",
            points,
            seed + 4,
            |p| {
                let two = q(2, 1);
                let m22 = [
                    [&two * &p.kr / (&two - &p.psi), p.c2.clone()],
                    [p.c2.clone(), p.jmax.clone()],
                ];
                let bound = &p.jmax * &p.kr * &two / (&two - &p.psi);
                let sylv = &p.c2 * &p.c2 < bound;
                (pd2_trace_det(&m22) == sylv && &p.jmin * &p.kr < bound, sylv)
            },
        ),
        run(
            "(E.5): W2 (6.41) PD <=> c2 > k_v lambda_max alpha (mg + k_R gamma), c2 < k_w/(1+...), det W2 > 0",
            points,
            seed + 5,
            |p| {
                let w2 = p.w2(W2Variant::Printed);
                let lower = &p.kv * &p.jmax * &p.alpha * p.mg_krg();
                let upper = &p.kw / (Q::one() + &p.kv * &p.gamma * &p.alpha * (&p.beta + &p.kw));
                let sylv = p.c2 > lower && p.c2 < upper && det(&w2).is_positive();
                (pd2_trace_det(&w2) == sylv, sylv)
            },
        ),
        check_det_w2(W2Variant::Printed, points, seed + 6),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn appendix_e_holds_for_printed_statements() {
        for c in check_appendix_e(150, 11) {
            assert!(c.holds(), "{}: {:?}", c.claim, c.mismatch);
        }
    }

    #[test]
    fn det_w2_expansion_flags_the_other_statements() {
        // Negative controls: (E.7)–(E.9) are the expansion of the printed W2 only.
        for v in [W2Variant::Proposition, W2Variant::Rederived] {
            assert!(check_det_w2(v, 20, 3).mismatch.is_some(), "{v:?}");
        }
    }

    #[test]
    fn exact_pd_agrees_with_trace_det_and_rejects_indefinite() {
        let pd = vec![vec![q(2, 1), q(-1, 1)], vec![q(-1, 1), q(2, 1)]];
        let indef = vec![vec![q(1, 1), q(2, 1)], vec![q(2, 1), q(1, 1)]];
        assert!(is_pd_exact(pd));
        assert!(!is_pd_exact(indef));
        let m = nalgebra::Matrix4::<f64>::identity() * 2.0 - nalgebra::Matrix4::from_element(0.4);
        assert!(is_pd_exact(to_q(&m)));
        assert!(!is_pd_exact(to_q(
            &(m - nalgebra::Matrix4::identity() * 1.0)
        )));
    }

    /// The rational point of an f64 analysis at (c1, c2) (every f64 is a rational, exactly).
    fn point_of(an: &Analysis, c1: f64, c2: f64) -> Point {
        let (p, k) = (an.plant, an.gains);
        Point {
            m: qf(p.mass),
            g: qf(p.gravity),
            kp: qf(k.kp),
            kv: qf(k.kv),
            kr: qf(k.kr),
            kw: qf(k.kw),
            jmin: qf(p.j_min),
            jmax: qf(p.j_max),
            gamma: qf(p.gamma),
            alpha: qf(an.alpha()),
            beta: qf(an.beta()),
            e: qf(an.attitude_error_max()),
            psi: qf(an.params.psi),
            c1: qf(c1),
            c2: qf(c2),
        }
    }

    /// The two transcriptions of W1 and W2 — the exact one here and the f64 one of `quantities` —
    /// agree at the same point, for every statement of W2 (an identity checked in only one of them
    /// would otherwise say nothing about the other).
    #[test]
    fn the_exact_w1_and_w2_are_the_f64_ones() {
        use num_traits::ToPrimitive;
        let an = crate::test_support::thesis_analysis();
        for (c1, c2) in [(0.3, 0.05), (1.1, 0.2), (2.5, 0.01)] {
            let p = point_of(&an, c1, c2);
            let cmp = |exact: [[Q; 2]; 2], f: nalgebra::Matrix2<f64>, what: &str| {
                for i in 0..2 {
                    for j in 0..2 {
                        let e = exact[i][j].to_f64().unwrap();
                        assert!(
                            (e - f[(i, j)]).abs() <= 1e-12 * (1.0 + e.abs()),
                            "{what}[{i}][{j}] at ({c1}, {c2}): exact {e}, f64 {}",
                            f[(i, j)]
                        );
                    }
                }
            };
            cmp(p.w1(), an.w1(c1), "W1");
            for v in [
                W2Variant::Printed,
                W2Variant::Proposition,
                W2Variant::Rederived,
            ] {
                cmp(p.w2(v), an.w2(c2, v), &format!("W2 {v:?}"));
            }
        }
    }

    #[test]
    fn certificate_is_pd_requires_every_matrix_and_the_final_margin() {
        // At the middle of the (6.8) and (6.9)–(6.10) intervals of the thesis analysis, M11, M21,
        // W1 and W2 are PD (checked exactly here), and (6.11) fails there (margin ≤ 0, as
        // everywhere known): the Final certificate must be rejected on the margin alone.
        let an = crate::test_support::thesis_analysis();
        let v = W2Variant::Printed;
        let c1 = 0.5 * an.c1_interval().expect("c1 interval").upper;
        let i2 = an.c2_interval(v).expect("c2 interval");
        let c2 = 0.5 * (i2.lower + i2.upper);
        let m = Multipliers {
            c1,
            c2,
            kappa: 1.0,
            score: 0.0,
        };
        for mat in [an.m11(c1), an.m21(c2), an.w1(c1), an.w2(c2, v)] {
            assert!(is_pd_exact(to_q(&mat)), "{mat}");
        }
        let fc = an.final_condition_weighted(c1, c2, v, 1.0);
        assert!(fc.margin <= 0.0, "{fc:?}");
        assert!(!certificate_is_pd(&an, &m, v, Criterion::Final));
    }

    #[test]
    fn equivalences_were_exercised_on_both_sides() {
        for c in check_appendix_e(150, 11) {
            assert!(
                c.true_side > 0 && c.true_side < c.points || c.claim.starts_with("(E.6)"),
                "{}: {}",
                c.claim,
                c.true_side
            );
        }
    }
}
