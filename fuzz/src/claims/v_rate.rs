//! (6.43) and Sec. 6.5: the bound on V̇ = V̇1 + V̇2 and its eigenvalue form.

use super::{Chain, Constants, Headline, Step, Value, form};
use crate::point::Point;

/// (6.43): −z1ᵀW1 z1 + z1ᵀW̃ z2 − z2ᵀW2 z2 with the printed W2 (weakened: the cross term dropped).
pub(crate) fn v_dot_rhs(k: &Constants, p: &Point, w: bool) -> f64 {
    let cross = if w {
        0.0
    } else {
        form(&p.z1, &k.w_tilde, &p.z2)
    };
    -form(&p.z1, &k.w1, &p.z1) + cross - form(&p.z2, &k.w2_printed, &p.z2)
}

/// (6.43): V̇ ≤ −z1ᵀW1 z1 + z1ᵀW̃ z2 − z2ᵀW2 z2.
pub(crate) fn h643(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::le(p.v_dot, v_dot_rhs(k, p, w))
}

/// (6.43): its two halves (6.28), (6.40), and its terms.
pub(crate) fn d643(_k: &Constants, p: &Point, c: &Chain, _w: bool, v: &mut Value) {
    v.step(Step::le("(6.28)", p.flow.v1_dot, c.v1_dot_bound))
        .step(Step::le("(6.40)", p.flow.v2_dot, c.v2_rhs_printed))
        .term("Vdot (exact)", p.v_dot)
        .term("V1dot", p.flow.v1_dot)
        .term("V2dot", p.flow.v2_dot);
}

/// Sec. 6.5 vdot-bound: V̇ ≤ −λ_min(W1)‖z1‖² + ‖W̃‖‖z1‖‖z2‖ − λ_min(W2)‖z2‖².
pub(crate) fn h_sec65_vdot(k: &Constants, p: &Point, w: bool) -> Headline {
    let (n1, n2) = (p.z1.norm(), p.z2.norm());
    let (l1, l2, wn) = (k.lmin_w1, k.lmin_w2, k.norm_w_tilde);
    let rhs = -l1 * n1 * n1 + if w { 0.0 } else { wn * n1 * n2 } - l2 * n2 * n2;
    Headline::le(p.v_dot, rhs)
}

/// Sec. 6.5 vdot-bound: (6.43) and the three eigenvalue steps, and its terms.
pub(crate) fn d_sec65_vdot(k: &Constants, p: &Point, c: &Chain, _w: bool, v: &mut Value) {
    let (n1, n2) = (p.z1.norm(), p.z2.norm());
    let (l1, l2, wn) = (k.lmin_w1, k.lmin_w2, k.norm_w_tilde);
    v.step(Step::le("(6.43)", p.v_dot, c.v_dot_rhs))
        .step(Step::le(
            "Sec 6.5 -z1'W1z1 <= -lmin(W1)|z1|^2",
            -form(&p.z1, &k.w1, &p.z1),
            -l1 * n1 * n1,
        ))
        .step(Step::le(
            "Sec 6.5 z1'W~z2 <= |W~||z1||z2|",
            form(&p.z1, &k.w_tilde, &p.z2),
            wn * n1 * n2,
        ))
        .step(Step::le(
            "Sec 6.5 -z2'W2z2 <= -lmin(W2)|z2|^2",
            -form(&p.z2, &k.w2_printed, &p.z2),
            -l2 * n2 * n2,
        ))
        .term("Vdot (exact)", p.v_dot)
        .term("lmin(W1)", l1)
        .term("lmin(W2)", l2)
        .term("|W~|", wn);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::claim;
    use crate::sampler::{Domain, Mode, sample};
    use crate::setup::Setup;
    use rand::SeedableRng;

    /// Sec. 6.5 vdot-bound: the three eigenvalue steps are −z1ᵀW1z1 ≤ −λ_min(W1)‖z1‖²,
    /// z1ᵀW̃z2 ≤ ‖W̃‖‖z1‖‖z2‖ and −z2ᵀW2z2 ≤ −λ_min(W2)‖z2‖² (Rayleigh and Cauchy–Schwarz: they hold
    /// at every z, in 𝒟 or not). Both sides of each against the printed forms, written out from the
    /// matrices' entries, on 200 seeded states and at scaled copies (z ↦ 10⁻³ z, 10³ z: the sides
    /// are quadratic in z).
    #[test]
    fn sec65_vdot_eigenvalue_steps_are_the_printed_rayleigh_bounds_and_hold() {
        let setup = Setup::thesis().unwrap();
        let k = Constants::new(&setup);
        let c = claim("Sec 6.5 vdot-bound").unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(65);
        let quad =
            |m: &nalgebra::Matrix2<f64>, a: &nalgebra::Vector2<f64>, b: &nalgebra::Vector2<f64>| {
                m[(0, 0)] * a[0] * b[0]
                    + m[(0, 1)] * a[0] * b[1]
                    + m[(1, 0)] * a[1] * b[0]
                    + m[(1, 1)] * a[1] * b[1]
            };
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + a.abs() + b.abs());
        for i in 0..200 {
            let mode = [Mode::Uniform, Mode::Boundary][i % 2];
            let x = sample(&setup, Domain::Region, mode, &mut rng);
            let base = Point::new(&setup, &x);
            for scale in [1.0, 1e-3, 1e3] {
                let mut p = base;
                p.z1 = base.z1 * scale;
                p.z2 = base.z2 * scale;
                let chain = Chain::new(&k, &p);
                let v = c.evaluate_with(&k, &p, &chain, false);
                let s: Vec<_> = v.steps.iter().copied().collect();
                assert_eq!(s.len(), 4);
                let (z1, z2) = (p.z1, p.z2);
                let (n1, n2) = (z1.norm_squared().sqrt(), z2.norm_squared().sqrt());
                assert!(close(s[1].lhs, -quad(&k.w1, &z1, &z1)));
                assert!(
                    close(s[1].rhs, -k.lmin_w1 * z1.norm_squared()),
                    "{:?}",
                    s[1]
                );
                assert!(close(s[2].lhs, quad(&k.w_tilde, &z1, &z2)));
                assert!(close(s[2].rhs, k.norm_w_tilde * n1 * n2), "{:?}", s[2]);
                assert!(
                    close(s[3].lhs, -quad(&k.w2_printed, &z2, &z2)),
                    "{:?}",
                    s[3]
                );
                assert!(close(s[3].rhs, -k.lmin_w2 * z2.norm_squared()));
                for step in &s[1..] {
                    assert!(!step.violated(), "{step:?} at {x:?} scaled {scale}");
                }
            }
        }
    }
}
