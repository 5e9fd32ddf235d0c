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

/// At a thin point (ξ, u) the three coefficients are enclosed *tightly* — a wide box would hide a wrong
/// recurrence behind overestimation: x², √x, x/y, 1/x (seeds) and a², √b, a/b, 1/b (a = xy + x, b = y² + 1:
/// nonzero second coefficients) at points against hyper-dual numbers (f64),
/// each coefficient within 1e-12 (relative) of an enclosure no wider than that.
#[test]
fn thin_jets_enclose_the_hyper_dual_coefficients_tightly() {
    // The hyper-dual value is itself rounded: it must lie within 1e-12 (relative) of the enclosure.
    let tight = |i: Interval, v: f64, what: &str| {
        let tol = 1e-12 * v.abs().max(1.0);
        assert!(
            i.inf() - tol <= v && v <= i.sup() + tol,
            "{what}: {v} ∉ {i:?}"
        );
        assert!(i.wid() <= tol, "{what}: {i:?}");
    };
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..200 {
        let (t, u, s, w) = (
            rng.random_range(0.2..3.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(0.5..2.0),
            rng.random_range(-1.0..1.0),
        );
        let x = Jet2::seed(point(t), point(u));
        let y = Jet2::seed(point(s), point(w));
        let (hx, hy) = (
            HyperDual64::new(t, u, u, 0.0),
            HyperDual64::new(s, w, w, 0.0),
        );
        // a, b have a nonzero second coefficient (a seed's is 0, which would hide the d2 terms).
        let one = Jet2::from_f64(1.0);
        let (a, b) = (x * y + x, y * y + one);
        let (ha, hb) = (hx * hy + hx, hy * hy + HyperDual64::from(1.0));
        let cases = [
            (x.isqr(), hx * hx, "x²"),
            (x.isqrt(), nalgebra::ComplexField::sqrt(hx), "√x"),
            (x / y, hx / hy, "x/y"),
            (x.irecip(), HyperDual64::from(1.0) / hx, "1/x"),
            (a.isqr(), ha * ha, "a²"),
            (b.isqrt(), nalgebra::ComplexField::sqrt(hb), "√b"),
            (a / b, ha / hb, "a/b"),
            (b.irecip(), HyperDual64::from(1.0) / hb, "1/b"),
        ];
        for (j, h, what) in cases {
            tight(j.v, h.re, what);
            tight(j.d1, h.eps1, what);
            tight(j.d2, 0.5 * h.eps1eps2, what);
        }
    }
}

/// `is_bounded` holds only when all three coefficients are bounded: a jet whose derivatives are
/// unknown (a kink voided them) is not.
#[test]
fn a_jet_with_an_unknown_part_is_not_bounded() {
    let x = Jet2::seed(point(1.0), point(1.0));
    assert!(x.is_bounded());
    let kinked = certified(|| Jet2::seed(interval(-1.0, 1.0).unwrap(), point(1.0)).iabs());
    assert!(kinked.is_err());
    let v = Jet2::seed(interval(-1.0, 1.0).unwrap(), point(1.0)).iabs();
    assert!(v.v.is_common_interval() && !v.is_bounded());
    for part in 0..3 {
        let mut j = x;
        match part {
            0 => j.v = Interval::ENTIRE,
            1 => j.d1 = Interval::ENTIRE,
            _ => j.d2 = Interval::ENTIRE,
        }
        assert!(!j.is_bounded(), "part {part}");
    }
}

/// A jet is bounded only if its value and both Taylor coefficients are nonempty and finite.
#[test]
fn is_bounded_needs_all_three_parts_finite() {
    let b = interval(1.0, 2.0).unwrap();
    let wide = interval(1.0, f64::INFINITY).unwrap();
    assert!(Jet2 { v: b, d1: b, d2: b }.is_bounded());
    for (v, d1, d2) in [
        (wide, b, b),
        (b, wide, b),
        (b, b, wide),
        (b, Interval::EMPTY, b),
    ] {
        assert!(!Jet2 { v, d1, d2 }.is_bounded(), "{v:?} {d1:?} {d2:?}");
    }
}

/// −g negates the value and both Taylor coefficients.
#[test]
fn negation_negates_every_part() {
    let j = Jet2 {
        v: interval(0.5, 1.0).unwrap(),
        d1: interval(1.0, 2.0).unwrap(),
        d2: interval(3.0, 4.0).unwrap(),
    };
    let n = -j;
    let ends = |i: Interval| (i.inf(), i.sup());
    assert_eq!(
        (ends(n.v), ends(n.d1), ends(n.d2)),
        ((-1.0, -0.5), (-2.0, -1.0), (-4.0, -3.0))
    );
}
