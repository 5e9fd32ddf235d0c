use nalgebra::{RealField, SVector, Vector3};
use num_dual::HyperDual64;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::chart::{ChartLoop, chart_field};
use crate::interval::{certified, interval};
use crate::{HoverController, Reference};

#[test]
fn the_three_coefficients_enclose_value_slope_and_half_curvature() {
    // g(x) = x² √x / (1 + x) over [0.5, 2], direction u ∈ [0.5, 1.5]: g, g' u and ½ g'' u².
    let b = interval(0.5, 2.0).unwrap();
    let ub = interval(0.5, 1.5).unwrap();
    let x = Jet2::seed(b, ub);
    let one = Jet2::from_f64(1.0);
    let f = certified(|| x * x * x.isqrt() / (one + x)).unwrap();
    for k in 0..=50 {
        for l in 0..=4 {
            let t = 0.5 + 1.5 * k as f64 / 50.0;
            let u = 0.5 + 0.25 * l as f64;
            let h = HyperDual64::new(t, u, u, 0.0);
            let g = h * h * nalgebra::ComplexField::sqrt(h) / (HyperDual64::from(1.0) + h);
            assert!(f.v.contains(g.re));
            assert!(f.d1.contains(g.eps1), "{} ∉ {:?}", g.eps1, f.d1);
            assert!(
                f.d2.contains(0.5 * g.eps1eps2),
                "{} ∉ {:?}",
                0.5 * g.eps1eps2,
                f.d2
            );
        }
    }
}

#[test]
fn kinks_and_the_edge_of_sqrt_void_the_evaluation() {
    // Negative controls: a second-order form is wrong across a kink, so each must void the jet.
    let x = Jet2::seed(interval(-1.0, 1.0).unwrap(), point(1.0));
    assert!(certified(|| x.iabs()).is_err());
    assert!(certified(|| x.imax(Jet2::from_f64(0.5))).is_err());
    assert!(certified(|| RealField::clamp(x, Jet2::from_f64(-0.5), Jet2::from_f64(2.0))).is_err());
    let y = Jet2::seed(interval(0.0, 1.0).unwrap(), point(1.0));
    assert!(certified(|| y.isqrt()).is_err());
    assert!(certified(|| Jet2::from_f64(1.0) / x).is_err());
    // The same operations decided away from the kink are clean (the controls are not vacuous).
    let z = Jet2::seed(interval(0.5, 1.0).unwrap(), point(1.0));
    assert!(
        certified(|| (
            z.iabs(),
            z.imax(Jet2::from_f64(0.1)),
            z.isqrt(),
            Jet2::from_f64(1.0) / z
        ))
        .is_ok()
    );
}

#[test]
fn the_chart_loop_in_jets_encloses_hyper_dual_directional_derivatives() {
    let c = HoverController::thesis();
    let reference = Reference::hover_at(Vector3::zeros());
    let chart = ChartLoop::new(&c, &reference);
    let cj: HoverController<Jet2> = c.cast();
    let rj: Reference<Jet2> = reference.cast();
    let qj = chart.r_eq.map(crate::lift::<Jet2>);
    let ch: HoverController<HyperDual64> = c.cast();
    let rh: Reference<HyperDual64> = reference.cast();
    let qh = chart.r_eq.map(crate::lift::<HyperDual64>);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut checked = 0;
    for _ in 0..20 {
        let r = rng.random_range(0.001..0.2);
        let lo: [f64; 12] = std::array::from_fn(|_| rng.random_range(-r..r));
        let ulo: [f64; 12] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
        let w = 0.1 * r;
        let xb = SVector::<Jet2, 12>::from_fn(|i, _| {
            Jet2::seed(
                interval(lo[i], lo[i] + w).unwrap(),
                interval(ulo[i], ulo[i] + 0.1).unwrap(),
            )
        });
        let Ok(f) = certified(|| chart_field(&cj, &rj, &qj, &xb)) else {
            continue;
        };
        for _ in 0..20 {
            let x: [f64; 12] = std::array::from_fn(|i| lo[i] + w * rng.random_range(0.0..1.0));
            let u: [f64; 12] = std::array::from_fn(|i| ulo[i] + 0.1 * rng.random_range(0.0..1.0));
            let xh =
                SVector::<HyperDual64, 12>::from_fn(|i, _| HyperDual64::new(x[i], u[i], u[i], 0.0));
            let g = chart_field(&ch, &rh, &qh, &xh);
            for i in 0..12 {
                let tol = |v: f64| 1e-9 * (1.0 + v.abs());
                let inside =
                    |enc: Interval, v: f64| enc.inf() - tol(v) <= v && v <= enc.sup() + tol(v);
                assert!(inside(f[i].v, g[i].re), "value {i}");
                assert!(
                    inside(f[i].d1, g[i].eps1),
                    "slope {i}: {} ∉ {:?}",
                    g[i].eps1,
                    f[i].d1
                );
                assert!(
                    inside(f[i].d2, 0.5 * g[i].eps1eps2),
                    "curvature {i}: {} ∉ {:?}",
                    0.5 * g[i].eps1eps2,
                    f[i].d2
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 200, "only {checked} points checked");
}
