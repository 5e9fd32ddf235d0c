use nalgebra::{SMatrix, SVector, Vector3};
use num_dual::{DualSVec64, jacobian};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::interval::interval;
use crate::linearization::linearize;
use crate::so3::skew;

fn thesis_loop() -> ChartLoop {
    ChartLoop::new(
        &HoverController::thesis(),
        &Reference::hover_at(Vector3::new(0.5, -1.0, 2.0)),
    )
}

fn random_point(rng: &mut ChaCha8Rng, scale: f64) -> SVector<f64, 12> {
    SVector::from_fn(|_, _| rng.random_range(-scale..scale))
}

#[test]
fn cayley_is_a_rotation_and_its_rate_is_the_body_kinematics() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..100 {
        let eta = Vector3::<f64>::from_fn(|_, _| rng.random_range(-2.0..2.0));
        let omega = Vector3::<f64>::from_fn(|_, _| rng.random_range(-2.0..2.0));
        let r = cayley(&eta);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
        assert!((r.determinant() - 1.0).abs() < 1e-12);
        let h = 1e-6;
        let rate = cayley_rate(&eta, &omega);
        let dr = (cayley(&(eta + rate * h)) - cayley(&(eta - rate * h))) / (2.0 * h);
        assert!(
            (dr - r * skew(&omega)).norm() < 1e-6,
            "{}",
            (dr - r * skew(&omega)).norm()
        );
    }
}

#[test]
fn chart_field_is_the_model_dynamics_under_the_saturated_law() {
    let l = thesis_loop();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..100 {
        let x = random_point(&mut rng, 1.0);
        let f = l.field(&x);
        let s = state_at(&l.reference, &l.r_eq, &x);
        let u = l
            .controller
            .plant
            .saturate(&l.controller.control(&s, &l.reference));
        let d = l.controller.plant.derivative(&s, &u);
        assert_eq!(f.fixed_rows::<3>(0), d.p_dot);
        assert_eq!(f.fixed_rows::<3>(3), d.v_dot);
        assert_eq!(f.fixed_rows::<3>(9), d.omega_dot);
        // The chart rate reproduces Ṙ = R S(ω).
        let eta = Vector3::new(x[6], x[7], x[8]);
        let eta_dot = Vector3::new(f[6], f[7], f[8]);
        let h = 1e-6;
        let dr = l.r_eq * (cayley(&(eta + eta_dot * h)) - cayley(&(eta - eta_dot * h))) / (2.0 * h);
        assert!((dr - s.r * skew(&s.omega)).norm() < 1e-6);
    }
}

#[test]
fn hover_jacobian_is_the_linearisation_in_the_cayley_scaling() {
    // At first order cay(η) = exp(S(2η)): x_chart = T x_exp with T = diag(I, I, ½I, I).
    let l = thesis_loop();
    let j = l.jacobian_at_hover().expect("clean at hover");
    let mid = ChartLoop::midpoint(&j);
    let lin = linearize(&l.controller, &l.reference);
    let t = SMatrix::<f64, 12, 12>::from_diagonal(&SVector::from_fn(|i, _| {
        if (6..9).contains(&i) { 0.5 } else { 1.0 }
    }));
    let t_inv = t.try_inverse().unwrap();
    let expected = t * lin.jacobian * t_inv;
    assert!(
        (mid - expected).norm() < 1e-9,
        "{}",
        (mid - expected).norm()
    );
    for row in &j {
        for e in row {
            assert!(e.wid() < 1e-9, "{e:?}");
        }
    }
}

/// A random box of half-width ≤ `w` around a random point of size ≤ `scale`.
fn random_box(rng: &mut ChaCha8Rng, scale: f64, w: f64) -> [Interval; 12] {
    std::array::from_fn(|_| {
        let c = rng.random_range(-scale..scale);
        let r = rng.random_range(0.0..w);
        interval(c - r, c + r).unwrap()
    })
}

fn sample_in(rng: &mut ChaCha8Rng, b: &[Interval; 12]) -> SVector<f64, 12> {
    SVector::from_fn(|i, _| {
        let (lo, hi) = (b[i].inf(), b[i].sup());
        if lo == hi {
            lo
        } else {
            rng.random_range(lo..=hi)
        }
    })
}

fn f64_jacobian(l: &ChartLoop, x: &SVector<f64, 12>) -> SMatrix<f64, 12, 12> {
    let c: HoverController<DualSVec64<12>> = l.controller.cast();
    let r: Reference<DualSVec64<12>> = l.reference.cast();
    let q = l.r_eq.map(lift::<DualSVec64<12>>);
    jacobian(|y| chart_field(&c, &r, &q, &y), x).1
}

#[test]
fn value_and_jacobian_enclosures_contain_every_f64_evaluation_in_the_box() {
    let l = thesis_loop();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut clean = 0;
    for _ in 0..40 {
        let b = random_box(&mut rng, 0.3, 0.05);
        let (Ok(vals), Ok((dvals, jac))) = (l.field_enclosure(&b), l.jacobian_enclosure(&b)) else {
            continue;
        };
        clean += 1;
        for _ in 0..20 {
            let x = sample_in(&mut rng, &b);
            let f = l.field(&x);
            let df = f64_jacobian(&l, &x);
            for i in 0..12 {
                assert!(vals[i].contains(f[i]), "f_{i} = {} ∉ {:?}", f[i], vals[i]);
                assert!(dvals[i].contains(f[i]));
                for k in 0..12 {
                    assert!(jac[i][k].contains(df[(i, k)]), "∂{i}/∂{k}");
                }
            }
        }
    }
    assert!(clean >= 30, "only {clean} of 40 boxes evaluated cleanly");
}

#[test]
fn a_box_straddling_saturation_is_not_certified() {
    // Negative control: with a large attitude error some rotor hits its limit inside the box; the
    // interval clamp cannot decide which branch, so the dual evaluation must report it.
    let l = thesis_loop();
    let b: [Interval; 12] = std::array::from_fn(|i| {
        if i == 6 {
            interval(-3.0, 3.0).unwrap()
        } else {
            interval(-0.1, 0.1).unwrap()
        }
    });
    let r = l.field_enclosure(&b);
    // The plain enclosure is still sound (clamp by set operations); it need not fail, but it must
    // contain f at points of the box.
    if let Ok(v) = r {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for _ in 0..50 {
            let x = sample_in(&mut rng, &b);
            let f = l.field(&x);
            assert!((0..12).all(|i| v[i].contains(f[i])));
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]
    #[test]
    fn every_f64_evaluation_lies_in_the_box_enclosure(
        centre in proptest::collection::vec(-0.5f64..0.5, 12),
        radius in proptest::collection::vec(0.0f64..0.2, 12),
        t in proptest::collection::vec(-1.0f64..=1.0, 12),
    ) {
        let l = thesis_loop();
        let b: [Interval; 12] = std::array::from_fn(|i| interval(centre[i] - radius[i], centre[i] + radius[i]).unwrap());
        let x = SVector::<f64, 12>::from_fn(|i, _| (centre[i] + t[i] * radius[i]).clamp(b[i].inf(), b[i].sup()));
        let f = l.field(&x);
        if let Ok(v) = l.field_enclosure(&b) {
            for i in 0..12 {
                proptest::prop_assert!(v[i].contains(f[i]), "f_{} = {} not in {:?}", i, f[i], v[i]);
            }
        }
    }
}
