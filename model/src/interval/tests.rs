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
