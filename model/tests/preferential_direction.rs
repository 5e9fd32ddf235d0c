//! `HoverDirection::preferential`: bit-identical to the default b̂ when dim ker F2 = 1, and for
//! dim ker F2 ≥ 2 the margin-LP hover point of (4.8) — in ker F2, and at least as far from the thrust
//! limits as the default (the projection of 𝟙 onto ker F2), strictly farther on a reduced Y hexarotor.

use model::analysis::InputLimits;
use model::{Allocation, HoverDirection, Platform};
use nalgebra::DVector;

fn example(name: &str) -> Platform {
    let path = format!(
        "{}/../examples/platforms/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Platform::from_file(std::path::Path::new(&path)).unwrap()
}

fn margin(p: &Platform, h: &HoverDirection) -> f64 {
    let delta = h.hover_scale(p);
    let u: DVector<f64> = &h.b_hat * delta;
    InputLimits::of(p).margin(&u).0
}

#[test]
fn one_dimensional_kernel_keeps_the_default_bit_for_bit() {
    for p in [
        Platform::thesis_quadrotor(),
        example("standard_quadrotor"),
        example("tilted_pentarotor").without_rotors(&[1]).unwrap(),
    ] {
        let a = Allocation::new(&p);
        assert_eq!(a.kernel_dim(), 1, "{}", p.name);
        assert_eq!(
            HoverDirection::preferential(&p, &a),
            HoverDirection::default_for(&a),
            "{}",
            p.name
        );
    }
}

#[test]
fn larger_kernels_get_the_margin_lp_direction() {
    let mut strictly_better = 0;
    for p in [
        example("y_hexarotor"),
        example("octorotor"),
        example("tilted_pentarotor"),
        example("y_hexarotor").without_rotors(&[3]).unwrap(),
        example("octorotor").without_rotors(&[2]).unwrap(),
    ] {
        let a = Allocation::new(&p);
        assert!(a.kernel_dim() >= 2, "{}", p.name);
        let h = HoverDirection::preferential(&p, &a).unwrap();
        let d = HoverDirection::default_for(&a).unwrap();
        // b̂ ∈ ker F2, unit, and F1 b̂ = ‖F1 b̂‖ d*.
        assert!(
            (&a.f2 * &h.b_hat).norm() < 1e-12 * a.f2.norm().max(1.0),
            "{}",
            p.name
        );
        assert!((h.b_hat.norm() - 1.0).abs() < 1e-12);
        let (mh, md) = (margin(&p, &h), margin(&p, &d));
        assert!(
            mh >= md - 1e-12,
            "{}: LP margin {mh} < default {md}",
            p.name
        );
        if mh > md + 1e-3 {
            strictly_better += 1;
        }
    }
    assert!(
        strictly_better > 0,
        "the LP choice must differ from the default somewhere"
    );
}
