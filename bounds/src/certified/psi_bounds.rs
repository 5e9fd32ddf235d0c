//! (6.49), (6.51), (6.52), (6.53): the bounds between Ψ and ‖e_R‖, in the one scalar Ψ.
//!
//! Reduction (exact): for R, R_d ∈ SO(3) with R_dᵀR = exp(S(x)), Ψ = 1 − cos‖x‖ ∈ [0, 2] (C.5)
//! and ‖e_R‖² = sin²‖x‖ = Ψ(2 − Ψ) (C.6) — both `verified` identities of the audit, and every
//! Ψ ∈ [0, 2] is taken by some (R, R_d). So each claim is a statement about Ψ alone, on [0, 2]
//! where the thesis states no premise ((6.49)) and on [0, ψ] under (6.50) Ψ ≤ ψ ((6.51)–(6.53)).
//!
//! Each margin is exactly 0 at an end of its interval (Ψ = 0, and Ψ = ψ for (6.51), (6.53)), so it
//! is proved in a factored form (products of factors non-negative on the region), equal to the
//! printed rhs − lhs by the algebra in each doc comment (checked exactly in rational arithmetic,
//! `identities`, for (6.49), (6.51), (6.52) and (6.53)'s numerator; tested at random points); the weakened
//! controls stay printed and must be refuted.

use inari::Interval;

use super::claims::CertifiedClaim;
use super::prover::{Consts, PRINTED, Relation, ScalarForm, WEAKENED};
use super::scalar::Sc;

const NAMES: &[&str] = &["Psi"];

/// ‖e_R‖² = Ψ(2 − Ψ) (C.6).
pub(super) fn er2<T: Sc>(p: T) -> T {
    p * (T::cst(2.0) - p)
}

fn full_range(_c: &Consts) -> Vec<Vec<(f64, f64)>> {
    vec![vec![(0.0, 2.0)]]
}

/// Ψ ∈ [0, ψ]: (6.50).
fn under_650(c: &Consts) -> Vec<Vec<(f64, f64)>> {
    vec![vec![(0.0, c.psi)]]
}

/// (6.49): ½‖e_R‖² ≤ Ψ, margin Ψ − ½Ψ(2 − Ψ) = ½Ψ² (weakened: the ½ dropped).
pub(super) fn eq_649<T: Sc, const WEAK: bool>(_c: &Consts, x: &[T]) -> (T, T) {
    let p = x[0];
    if WEAK {
        return (er2(p), p);
    }
    (T::cst(0.0), T::cst(0.5) * p.sqr())
}

/// Margin of (6.51): ‖e_R‖²/(2 − ψ) − Ψ = Ψ(2 − Ψ − (2 − ψ))/(2 − ψ) = Ψ(ψ − Ψ)/(2 − ψ).
pub(super) fn margin_651<T: Sc>(c: &Consts, p: T) -> T {
    let psi = T::cst(c.psi);
    p * (psi - p) / (T::cst(2.0) - psi)
}

/// (6.51): Ψ ≤ ‖e_R‖²/(2 − ψ) under (6.50) (weakened: 2 − ψ replaced by 2).
fn eq_651<T: Sc, const WEAK: bool>(c: &Consts, x: &[T]) -> (T, T) {
    let p = x[0];
    if WEAK {
        return (p, er2(p) / T::cst(2.0));
    }
    (T::cst(0.0), margin_651(c, p))
}

/// (6.52): both, 0 ≤ min(½Ψ², Ψ(ψ − Ψ)/(2 − ψ)) (weakened: 2 − ψ replaced by 2 on the upper side).
fn eq_652<T: Sc, const WEAK: bool>(c: &Consts, x: &[T]) -> (T, T) {
    let p = x[0];
    if WEAK {
        let lower = p - T::cst(0.5) * er2(p);
        return (T::cst(0.0), lower.min(er2(p) / T::cst(2.0) - p));
    }
    (T::cst(0.0), (T::cst(0.5) * p.sqr()).min(margin_651(c, p)))
}

/// (6.53): √(Ψ(2 − Ψ)) ≤ √(ψ(2 − ψ)) = e_R^max under (6.50) (the equality ‖e_R‖ = √(Ψ(2 − Ψ)) is
/// (C.6)). Margin: (ψ(2 − ψ) − Ψ(2 − Ψ))/(√(ψ(2 − ψ)) + √(Ψ(2 − Ψ))) = (ψ − Ψ)(2 − ψ − Ψ)/(…), the
/// denominator ≥ e_R^max > 0 (weakened: e_R^max halved).
fn eq_653<T: Sc, const WEAK: bool>(c: &Consts, x: &[T]) -> (T, T) {
    let p = x[0];
    let psi = T::cst(c.psi);
    let (lhs, emax) = (er2(p).sqrt(), er2(psi).sqrt());
    if WEAK {
        return (lhs, T::cst(0.5) * emax);
    }
    (T::cst(0.0), numerator_653(c, p) / (emax + lhs))
}

/// (6.53): the numerator of the factored margin, (ψ − Ψ)(2 − ψ − Ψ) = ψ(2 − ψ) − Ψ(2 − Ψ).
pub(super) fn numerator_653<T: Sc>(c: &Consts, p: T) -> T {
    let psi = T::cst(c.psi);
    (psi - p) * (T::cst(2.0) - psi - p)
}

macro_rules! pair {
    ($label:expr, $statement:expr, $weak:expr, $weakening:expr, $region:expr, $f:ident) => {
        CertifiedClaim {
            form: ScalarForm {
                label: $label,
                statement: $statement,
                names: NAMES,
                relation: Relation::AtMost,
                affine: &[],
                realize: None,
                region: $region,
                sides_f64: $f::<f64, PRINTED>,
                sides_iv: $f::<Interval, PRINTED>,
            },
            weakened: ScalarForm {
                label: $label,
                statement: $weak,
                names: NAMES,
                relation: Relation::AtMost,
                affine: &[],
                realize: None,
                region: $region,
                sides_f64: $f::<f64, WEAKENED>,
                sides_iv: $f::<Interval, WEAKENED>,
            },
            weakening: $weakening,
        }
    };
}

/// The Ψ–‖e_R‖ claims, in thesis order.
pub fn psi_claims() -> Vec<CertifiedClaim> {
    vec![
        pair!(
            "(6.49)",
            "1/2 |e_R|^2 <= Psi for every (R, R_d): with |e_R|^2 = Psi(2 - Psi) (C.6), Psi in [0, 2] (C.5), proved as 0 <= Psi - 1/2 Psi(2 - Psi) = 1/2 Psi^2.",
            "weakened: |e_R|^2 <= Psi",
            "1/2 dropped",
            full_range,
            eq_649
        ),
        pair!(
            "(6.51)",
            "Psi <= |e_R|^2/(2 - psi) under (6.50): with |e_R|^2 = Psi(2 - Psi) (C.6), Psi in [0, psi], proved as 0 <= Psi(2 - Psi)/(2 - psi) - Psi = Psi (psi - Psi)/(2 - psi).",
            "weakened: Psi <= |e_R|^2/2",
            "2 - psi replaced by 2",
            under_650,
            eq_651
        ),
        pair!(
            "(6.52)",
            "1/2 |e_R|^2 <= Psi <= |e_R|^2/(2 - psi) under (6.50): with |e_R|^2 = Psi(2 - Psi) (C.6), Psi in [0, psi], proved as 0 <= min(1/2 Psi^2, Psi (psi - Psi)/(2 - psi)).",
            "weakened: 1/2 |e_R|^2 <= Psi <= |e_R|^2/2",
            "2 - psi replaced by 2",
            under_650,
            eq_652
        ),
        pair!(
            "(6.53)",
            "|e_R| = sqrt(Psi(2 - Psi)) <= sqrt(psi(2 - psi)) = e_R^max under (6.50): the equality is (C.6); Psi in [0, psi], proved as 0 <= (psi - Psi)(2 - psi - Psi)/(e_R^max + sqrt(Psi(2 - Psi))).",
            "weakened: sqrt(Psi(2 - Psi)) <= e_R^max/2",
            "e_R^max halved",
            under_650,
            eq_653
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::super::prover::{Budget, prove};
    use super::*;
    use crate::test_support::thesis_analysis;

    /// Each claim proved, each control refuted, and each factored margin equal to the printed
    /// rhs − lhs on a grid of its interval.
    #[test]
    fn psi_claims_are_proved_their_controls_refuted_and_the_margins_are_the_printed_ones() {
        let c = Consts::from_analysis(&thesis_analysis());
        let budget = Budget {
            max_boxes: 10_000,
            max_depth: 40,
        };
        for cl in psi_claims() {
            assert!(prove(&cl.form, &c, budget).proved(), "{}", cl.form.label);
            assert!(
                prove(&cl.weakened, &c, budget).refuted(),
                "{}",
                cl.form.label
            );
        }
        let psi = c.psi;
        for k in 0..=100 {
            let p = 2.0 * k as f64 / 100.0;
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12;
            assert!(close(eq_649::<f64, PRINTED>(&c, &[p]).1, p - 0.5 * er2(p)));
            let p = psi * k as f64 / 100.0;
            assert!(close(margin_651(&c, p), er2(p) / (2.0 - psi) - p));
            // (6.52): both sides at once, ½‖e_R‖² ≤ Ψ ≤ ‖e_R‖²/(2 − ψ): the smaller margin.
            let both = (p - 0.5 * er2(p)).min(er2(p) / (2.0 - psi) - p);
            assert!(close(eq_652::<f64, PRINTED>(&c, &[p]).1, both));
            assert!(close(
                eq_653::<f64, PRINTED>(&c, &[p]).1,
                er2(psi).sqrt() - er2(p).sqrt()
            ));
        }
    }
}
