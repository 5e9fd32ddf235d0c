use nalgebra::{ComplexField, RealField};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;

fn random_interval(rng: &mut ChaCha8Rng) -> (Interval, f64) {
    let c: f64 = rng.random_range(-3.0..3.0);
    let r: f64 = rng.random_range(0.0..1.0);
    let i = interval(c - r, c + r).unwrap();
    let x = rng.random_range(i.inf()..=i.sup());
    (i, x)
}

#[test]
fn every_operation_encloses_its_f64_value_at_points_of_the_operands() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..10_000 {
        let (a, x) = random_interval(&mut rng);
        let (b, y) = random_interval(&mut rng);
        let (ia, ib) = (Iv::constant(a), Iv::constant(b));
        let checks = [
            ((ia + ib).re, x + y),
            ((ia - ib).re, x - y),
            ((ia * ib).re, x * y),
            (ia.iabs().re, x.abs()),
            (ia.imax(ib).re, x.max(y)),
            (ia.imin(ib).re, x.min(y)),
            (
                RealField::clamp(ia, ib, ib + Iv::from_f64(1.0)).re,
                x.clamp(y, y + 1.0),
            ),
            (ia.ipowi(3).re, x.powi(3)),
            (ia.isqr().re, x * x),
        ];
        for (k, (enc, v)) in checks.iter().enumerate() {
            assert!(enc.contains(*v), "op {k}: {v} ∉ {enc:?}");
        }
        if !b.contains(0.0) {
            assert!((ia / ib).re.contains(x / y));
        }
        if a.inf() >= 0.0 {
            assert!(ia.isqrt().re.contains(x.sqrt()));
        }
    }
}

#[test]
fn dual_parts_enclose_the_derivative() {
    // d/dx (x² √x / (1 + x)) over [0.5, 2] at sample points.
    let b = interval(0.5, 2.0).unwrap();
    let x = IvDual::<1>::variable(b, 0);
    let one = IvDual::<1>::from_f64(1.0);
    let f = certified(|| x * x * x.isqrt() / (one + x)).unwrap();
    for k in 0..=100 {
        let t = 0.5 + 1.5 * k as f64 / 100.0;
        let v = t * t * t.sqrt() / (1.0 + t);
        let dv = (2.5 * t.powf(1.5) * (1.0 + t) - t.powf(2.5)) / (1.0 + t).powi(2);
        assert!(f.re.contains(v));
        assert!(f.d[0].contains(dv), "{dv} ∉ {:?}", f.d[0]);
    }
}

#[test]
fn an_undecidable_comparison_is_recorded_and_voids_the_evaluation() {
    let a = Iv::constant(interval(0.0, 2.0).unwrap());
    let b = Iv::constant(interval(1.0, 3.0).unwrap());
    let c = Iv::constant(interval(5.0, 6.0).unwrap());
    assert!(certified(|| a < c).unwrap());
    assert!(!certified(|| c < a).unwrap());
    assert!(certified(|| a < b).is_err());
    assert!(certified(|| a.partial_cmp(&b)).is_err());
    assert!(certified(|| a == b).is_err());
    // Touching endpoints: a ≤ [2, 3] is decided, a < [2, 3] is not.
    let d = Iv::constant(interval(2.0, 3.0).unwrap());
    assert!(certified(|| a <= d).unwrap());
    assert!(certified(|| a < d).is_err());
}

#[test]
fn transcendental_functions_are_unsupported_not_guessed() {
    let a = Iv::from_f64(0.3);
    let e = certified(|| a.sin()).unwrap_err();
    assert_eq!(e.unsupported, 1);
    assert!(certified(|| a.exp()).is_err());
    assert!(certified(|| a.acos()).is_err());
    assert!(certified(|| Iv::from_f64(1.0) / Iv::constant(interval(-1.0, 1.0).unwrap())).is_err());
    assert!(certified(|| Iv::constant(interval(-1.0, 1.0).unwrap()).isqrt()).is_err());
}

#[test]
fn nested_certified_evaluations_keep_the_outer_count() {
    reset_events();
    let a = Iv::constant(interval(0.0, 2.0).unwrap());
    let outer = certified(|| {
        let _ = certified(|| a < Iv::from_f64(1.0));
        a + a
    });
    assert!(outer.is_err());
}

#[test]
fn the_thesis_controller_runs_on_intervals_and_contains_the_f64_input() {
    use crate::{HoverController, Reference, State};
    use nalgebra::{Matrix3, Vector3};
    let c = HoverController::thesis();
    let r = Reference::hover_at(Vector3::zeros());
    let s = State {
        p: Vector3::new(0.1, -0.2, 0.05),
        v: Vector3::new(0.2, 0.0, -0.1),
        r: Matrix3::identity(),
        omega: Vector3::new(0.1, 0.2, -0.3),
    };
    let u = c.control(&s, &r);
    let ci: HoverController<Iv> = c.cast();
    let ui = certified(|| ci.control(&s.cast(), &r.cast())).unwrap();
    for i in 0..crate::MAX_ROTORS {
        assert!(ui[i].re.contains(u[i]), "{i}");
    }
}

/// Touching endpoints the other way: [2, 3] ≤ [0, 2] holds only at 2 = 2, so it is undecided (a
/// decision either way would be unsound).
#[test]
fn le_with_touching_endpoints_is_undecided_both_ways() {
    let a = Iv::constant(interval(0.0, 2.0).unwrap());
    let d = Iv::constant(interval(2.0, 3.0).unwrap());
    assert!(certified(|| d <= a).is_err());
    assert!(!certified(|| Iv::from_f64(3.5) <= d).unwrap());
}

/// 1/x and x⁻² enclose their f64 values and derivatives (−1/x², −2/x³) on [2, 4].
/// (x²)' = 2x x': at thin boxes the derivative enclosure of `isqr` is 2t, to rounding.
#[test]
fn the_square_has_derivative_twice_the_value() {
    for t in [-1.5f64, 0.5, 3.0] {
        let sq = IvDual::<1>::variable(point(t), 0).isqr();
        assert!(
            sq.re.contains(t * t) && sq.d[0].contains(2.0 * t),
            "{t}: {:?}",
            sq.d[0]
        );
        assert!(sq.d[0].wid() <= 1e-12, "{t}");
    }
}

#[test]
fn reciprocal_and_negative_powers_enclose_value_and_derivative() {
    let b = interval(2.0, 4.0).unwrap();
    let x = IvDual::<1>::variable(b, 0);
    let (r, p) = certified(|| (x.irecip(), x.ipowi(-2))).unwrap();
    for k in 0..=20 {
        let t = 2.0 + 2.0 * k as f64 / 20.0;
        assert!(
            r.re.contains(1.0 / t) && r.d[0].contains(-1.0 / (t * t)),
            "{t}"
        );
        assert!(
            p.re.contains(1.0 / (t * t)) && p.d[0].contains(-2.0 / (t * t * t)),
            "{t}"
        );
    }
}

/// x ≥ 0 is decided true on [1, 2], false on [−2, −1], and undecided on [−1, 1].
#[test]
fn decided_nonnegative_decides_only_what_the_enclosure_decides() {
    let iv = |a: f64, b: f64| Iv::constant(interval(a, b).unwrap());
    assert!(certified(|| iv(1.0, 2.0).decided_nonnegative()).unwrap());
    assert!(!certified(|| iv(-2.0, -1.0).decided_nonnegative()).unwrap());
    assert!(certified(|| iv(-1.0, 1.0).decided_nonnegative()).is_err());
}

/// Bounded means a non-empty, finite value enclosure and finite derivative enclosures.
#[test]
fn is_bounded_needs_every_enclosure_finite() {
    let b = interval(1.0, 2.0).unwrap();
    assert!(IvDual::<1>::variable(b, 0).is_bounded());
    for (re, d) in [
        (interval(f64::NEG_INFINITY, 1.0).unwrap(), b),
        (interval(1.0, f64::INFINITY).unwrap(), b),
        (Interval::EMPTY, b),
        (b, Interval::ENTIRE),
    ] {
        assert!(!IvDual::<1> { re, d: [d] }.is_bounded(), "{re:?}, {d:?}");
    }
}

/// The num-traits and nalgebra glue decides signs only where the enclosure does, and its
/// arithmetic (scale, mul_add, copysign) encloses the f64 result.
#[test]
fn sign_and_glue_methods_follow_the_enclosure() {
    use num_traits::Signed;
    let iv = |a: f64, b: f64| Iv::constant(interval(a, b).unwrap());
    let (pos, neg, mixed) = (iv(1.0, 2.0), iv(-2.0, -1.0), iv(-1.0, 1.0));
    let (s_pos, s_neg) = certified(|| (Signed::signum(&pos), Signed::signum(&neg))).unwrap();
    assert!(s_pos.re.contains(1.0) && !s_pos.re.contains(0.0));
    assert!(s_neg.re.contains(-1.0) && !s_neg.re.contains(0.0));
    assert!(certified(|| Signed::signum(&mixed)).is_err());
    assert_eq!(
        certified(|| (
            pos.is_positive(),
            neg.is_positive(),
            neg.is_negative(),
            pos.is_negative()
        ))
        .unwrap(),
        (true, false, true, false)
    );
    assert_eq!(
        certified(|| (neg.is_sign_negative(), pos.is_sign_negative())).unwrap(),
        (true, false)
    );
    assert!(certified(|| mixed.is_sign_negative()).is_err());
    let (x, y, z) = (1.5, -0.75, 0.3);
    let (a, b, c) = (Iv::from_f64(x), Iv::from_f64(y), Iv::from_f64(z));
    let (sc, ma, cs) = certified(|| {
        (
            ComplexField::scale(a, b),
            ComplexField::mul_add(a, b, c),
            RealField::copysign(a, neg),
        )
    })
    .unwrap();
    assert!(sc.re.contains(x * y) && ma.re.contains(x * y + z) && cs.re.contains(-x));
    let min = <Iv as RealField>::min_value().expect("bounded below");
    assert!(min.re.contains(f64::MIN));
    // f32 ⊂ Ival: a singleton with an f32-representable value only.
    use simba::scalar::SubsetOf;
    assert!(<f32 as SubsetOf<Iv>>::is_in_subset(&Iv::from_f64(0.5)));
    assert!(!<f32 as SubsetOf<Iv>>::is_in_subset(&Iv::from_f64(0.1)));
    assert!(!<f32 as SubsetOf<Iv>>::is_in_subset(&pos));
}

/// |a − b| ≤ ε and the relative test decide closeness both ways.
#[test]
fn abs_diff_and_relative_eq_decide_closeness_both_ways() {
    use approx::{AbsDiffEq, RelativeEq};
    let (a, b, far) = (
        Iv::from_f64(1.0),
        Iv::from_f64(1.0 + 1e-12),
        Iv::from_f64(2.0),
    );
    let eps = Iv::from_f64(1e-9);
    assert!(certified(|| a.abs_diff_eq(&b, eps)).unwrap());
    assert!(!certified(|| a.abs_diff_eq(&far, eps)).unwrap());
    assert!(certified(|| a.relative_eq(&b, eps, eps)).unwrap());
    assert!(!certified(|| a.relative_eq(&far, eps, eps)).unwrap());
}

/// `try_sqrt` (nalgebra's guarded √, `ComplexField::try_sqrt`, used by the closed loop's normalisations): a value
/// enclosure ≥ 0 gives its √ with no event; one that straddles 0 gives `None` and one undecided event;
/// one entirely below 0 gives `None` and no undecided event (the comparison is decided: no √).
#[test]
fn try_sqrt_decides_on_the_sign_of_the_enclosure() {
    let pos = Iv::constant(interval(4.0, 9.0).unwrap());
    let r = certified(|| ComplexField::try_sqrt(pos)).unwrap().unwrap();
    assert!(r.re.contains(2.0) && r.re.contains(3.0) && r.re.inf() > 1.99 && r.re.sup() < 3.01);
    let zero_end = Iv::constant(interval(0.0, 1.0).unwrap());
    assert!(
        certified(|| ComplexField::try_sqrt(zero_end))
            .unwrap()
            .is_some()
    );
    let straddle = Iv::constant(interval(-1.0, 1.0).unwrap());
    let e = certified(|| ComplexField::try_sqrt(straddle)).unwrap_err();
    assert_eq!(e.undecided, 1);
    let neg = Iv::constant(interval(-2.0, -1.0).unwrap());
    assert_eq!(certified(|| ComplexField::try_sqrt(neg)).unwrap(), None);
}

/// An input variable k < N carries the derivative e_k; k ≥ N (no such direction) is a constant —
/// the interval scalar without derivatives (N = 0) takes any k.
#[test]
fn a_variable_beyond_the_derivative_count_is_a_constant() {
    let x = interval(1.0, 2.0).unwrap();
    let v = IvDual::<2>::variable(x, 1);
    assert!(v.d[0].is_singleton() && v.d[0].inf() == 0.0 && v.d[1].inf() == 1.0);
    let c = IvDual::<2>::variable(x, 2);
    assert!(c.d.iter().all(|d| d.is_singleton() && d.inf() == 0.0));
    assert_eq!(Iv::variable(x, 0).re, x);
}
