//! Sec. 6.4 and Sec. 6.5: the bounds on V1, V2, V (6.44)–(6.57) and their eigenvalue forms.

use super::{Chain, Constants, Headline, Step, Value, form, half_if};
use crate::point::Point;

/// (6.44): ½ z1ᵀM11 z1 ≤ V1 ≤ ½ z1ᵀM12 z1 (weakened: the ½ dropped on the lower side).
pub(crate) fn v1_sides(k: &Constants, p: &Point, w: bool) -> (Step, Step) {
    let h = if w { 1.0 } else { 0.5 };
    (
        Step::le("(6.44) lower", h * form(&p.z1, &k.m11, &p.z1), p.flow.v1),
        Step::le("(6.44) upper", p.flow.v1, 0.5 * form(&p.z1, &k.m12, &p.z1)),
    )
}

/// (6.54): ½ z2ᵀM21 z2 ≤ V2 ≤ ½ z2ᵀM22 z2.
pub(crate) fn v2_sides(k: &Constants, p: &Point, w: bool) -> (Step, Step) {
    let mut m22 = k.m22;
    if w {
        // Weakened: 2k_R/(2 − ψ) → k_R, i.e. Ψ ≤ ½‖e_R‖² (the wrong direction of (6.49)).
        m22[(0, 0)] = k.kr;
    }
    (
        Step::le("(6.54) lower", 0.5 * form(&p.z2, &k.m21, &p.z2), p.flow.v2),
        Step::le("(6.54) upper", p.flow.v2, 0.5 * form(&p.z2, &m22, &p.z2)),
    )
}

/// (6.44) as a claim.
pub(crate) fn h644(k: &Constants, p: &Point, w: bool) -> Headline {
    let (lo, hi) = v1_sides(k, p, w);
    Headline::two_sided(&lo, &hi)
}

/// (6.44): both sides and V1.
pub(crate) fn d644(k: &Constants, p: &Point, _c: &Chain, w: bool, v: &mut Value) {
    let (lo, hi) = v1_sides(k, p, w);
    v.step(lo).step(hi).term("V1", p.flow.v1);
}

/// (6.47): ½ λ_min(J)‖ω‖² ≤ ½ ωᵀJω ≤ ½ λ_max(J)‖ω‖².
fn sides_647(k: &Constants, p: &Point, w: bool) -> (Step, Step) {
    let om = p.flow.state.omega;
    let q = 0.5 * om.dot(&(k.inertia * om));
    let n2 = p.z2[1] * p.z2[1];
    let lo = if w { k.jmax } else { k.jmin };
    (
        Step::le("(6.47) lower", 0.5 * lo * n2, q),
        Step::le("(6.47) upper", q, 0.5 * k.jmax * n2),
    )
}

/// (6.47) as a claim.
pub(crate) fn h647(k: &Constants, p: &Point, w: bool) -> Headline {
    let (lo, hi) = sides_647(k, p, w);
    Headline::two_sided(&lo, &hi)
}

/// (6.47): both sides.
pub(crate) fn d647(k: &Constants, p: &Point, _c: &Chain, w: bool, v: &mut Value) {
    let (lo, hi) = sides_647(k, p, w);
    v.step(lo).step(hi);
}

/// (6.48): −c2‖e_R‖‖ω‖ ≤ c2 e_Rᵀω ≤ c2‖e_R‖‖ω‖.
fn sides_648(k: &Constants, p: &Point, w: bool) -> (Step, Step) {
    let (_, _, e_r, om) = p.vectors();
    let b = k.c2 * p.z2[0] * p.z2[1] * half_if(w);
    let mid = k.c2 * e_r.dot(&om);
    (
        Step::le("(6.48) lower", -b, mid),
        Step::le("(6.48) upper", mid, b),
    )
}

/// (6.48) as a claim.
pub(crate) fn h648(k: &Constants, p: &Point, w: bool) -> Headline {
    let (lo, hi) = sides_648(k, p, w);
    Headline::two_sided(&lo, &hi)
}

/// (6.48): both sides.
pub(crate) fn d648(k: &Constants, p: &Point, _c: &Chain, w: bool, v: &mut Value) {
    let (lo, hi) = sides_648(k, p, w);
    v.step(lo).step(hi);
}

/// (6.49): ½‖e_R‖² ≤ Ψ.
pub(crate) fn h649(_k: &Constants, p: &Point, w: bool) -> Headline {
    let h = if w { 1.0 } else { 0.5 };
    Headline::le(h * p.z2[0].powi(2), p.flow.terms.psi)
}

/// (6.49): Ψ.
pub(crate) fn d649(_k: &Constants, p: &Point, _c: &Chain, _w: bool, v: &mut Value) {
    v.term("Psi", p.flow.terms.psi);
}

/// (6.51): Ψ ≤ ‖e_R‖²/(2 − ψ).
pub(crate) fn h651(k: &Constants, p: &Point, w: bool) -> Headline {
    let d = if w { 2.0 } else { 2.0 - k.psi };
    Headline::le(p.flow.terms.psi, p.z2[0].powi(2) / d)
}

/// (6.51): the premise (6.50) and Ψ.
pub(crate) fn d651(k: &Constants, p: &Point, _c: &Chain, _w: bool, v: &mut Value) {
    v.step(Step::le("(6.50)", p.flow.terms.psi, k.psi))
        .term("Psi", p.flow.terms.psi);
}

/// (6.52): ½‖e_R‖² ≤ Ψ ≤ ‖e_R‖²/(2 − ψ), i.e. (6.49) and (6.51).
fn sides_652(k: &Constants, p: &Point, w: bool) -> (Step, Step) {
    let d = if w { 2.0 } else { 2.0 - k.psi };
    let psi = p.flow.terms.psi;
    (
        Step::le("(6.49)", 0.5 * p.z2[0].powi(2), psi),
        Step::le("(6.51)", psi, p.z2[0].powi(2) / d),
    )
}

/// (6.52) as a claim.
pub(crate) fn h652(k: &Constants, p: &Point, w: bool) -> Headline {
    let (lo, hi) = sides_652(k, p, w);
    Headline::two_sided(&lo, &hi)
}

/// (6.52): both sides.
pub(crate) fn d652(k: &Constants, p: &Point, _c: &Chain, w: bool, v: &mut Value) {
    let (lo, hi) = sides_652(k, p, w);
    v.step(lo).step(hi);
}

/// (6.53): ‖e_R‖ ≤ e_R^max.
pub(crate) fn h653(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::le(p.z2[0], k.e * half_if(w))
}

/// (6.53): ‖e_R‖ = √(Ψ(2 − Ψ)) (C.6), checked squared, and the premise (6.50).
///
/// Squared because both sides are ≥ 0 and the squared form is the well-conditioned one: Ψ =
/// (3 − tr R_dᵀR)/2 carries an absolute rounding floor of ≈ 1e-16, which √ turns into ≈ 1e-16/√Ψ —
/// past the step tolerance 1e-10 at Ψ ≈ 1e-12, so the printed unsquared form would report a
/// rounding artefact near hover as the chain's first failing step.
pub(crate) fn d653(k: &Constants, p: &Point, _c: &Chain, _w: bool, v: &mut Value) {
    let psi = p.flow.terms.psi;
    v.step(Step::eq(
        "(6.53) |e_R|^2 = Psi(2 - Psi)",
        p.z2[0].powi(2),
        psi * (2.0 - psi),
    ))
    .step(Step::le("(6.50)", psi, k.psi));
}

/// (6.54) as a claim.
pub(crate) fn h654(k: &Constants, p: &Point, w: bool) -> Headline {
    let (lo, hi) = v2_sides(k, p, w);
    Headline::two_sided(&lo, &hi)
}

/// (6.54): both sides and V2.
pub(crate) fn d654(k: &Constants, p: &Point, _c: &Chain, w: bool, v: &mut Value) {
    let (lo, hi) = v2_sides(k, p, w);
    v.step(lo).step(hi).term("V2", p.flow.v2);
}

/// (6.57): the sums of the sides of (6.44) (weakened as there) and (6.54).
fn sides_657(k: &Constants, p: &Point, w: bool) -> (Step, Step) {
    let (l1, u1) = v1_sides(k, p, w);
    let (l2, u2) = v2_sides(k, p, false);
    (
        Step::le("(6.57) lower", l1.lhs + l2.lhs, p.v),
        Step::le("(6.57) upper", p.v, u1.rhs + u2.rhs),
    )
}

/// (6.57) as a claim.
pub(crate) fn h657(k: &Constants, p: &Point, w: bool) -> Headline {
    let (lo, hi) = sides_657(k, p, w);
    Headline::two_sided(&lo, &hi)
}

/// (6.57): both sides, then the four sides of (6.44) and (6.54), and V.
pub(crate) fn d657(k: &Constants, p: &Point, c: &Chain, w: bool, v: &mut Value) {
    let (lo, hi) = sides_657(k, p, w);
    let (l1, u1) = if w { v1_sides(k, p, w) } else { c.v1_sides };
    let (l2, u2) = c.v2_sides;
    v.step(lo)
        .step(hi)
        .step(l1)
        .step(u1)
        .step(l2)
        .step(u2)
        .term("V", p.v);
}

/// Sec. 6.5 v-lower-bound, as printed: λ_min(M11)‖z1‖² + λ_min(M21)‖z2‖² ≤ V.
pub(crate) fn h_sec65_lower(k: &Constants, p: &Point, w: bool) -> Headline {
    let lhs = (k.lmin_m11 * p.z1.norm_squared() + k.lmin_m21 * p.z2.norm_squared())
        * if w { 2.0 } else { 1.0 };
    Headline::le(lhs, p.v)
}

/// Sec. 6.5 v-lower-bound: against (6.57)'s lower side, with and without its ½, and terms.
pub(crate) fn d_sec65_lower(k: &Constants, p: &Point, c: &Chain, w: bool, v: &mut Value) {
    let lhs = h_sec65_lower(k, p, w).lhs;
    let lo = c.lyapunov.0;
    v.step(Step::le("(6.57) lower", lo, p.v))
        .step(Step::le(
            "Sec 6.5 lmin form <= (6.57) lower (needs the 1/2 of (6.57))",
            lhs,
            lo,
        ))
        .step(Step::le(
            "Sec 6.5 lmin form <= 2 x (6.57) lower",
            lhs,
            2.0 * lo,
        ))
        .term("V", p.v)
        .term("lmin(M11)", k.lmin_m11)
        .term("lmin(M21)", k.lmin_m21);
}

/// Sec. 6.5 v-upper-bound: V ≤ λ_max(M12)‖z1‖² + λ_max(M22)‖z2‖².
pub(crate) fn h_sec65_upper(k: &Constants, p: &Point, w: bool) -> Headline {
    let rhs = k.lmax_m12 * p.z1.norm_squared()
        + if w {
            0.0
        } else {
            k.lmax_m22 * p.z2.norm_squared()
        };
    Headline::le(p.v, rhs)
}

/// Sec. 6.5 v-upper-bound: against (6.57)'s upper side, and terms.
pub(crate) fn d_sec65_upper(k: &Constants, p: &Point, c: &Chain, _w: bool, v: &mut Value) {
    v.step(Step::le("(6.57) upper", p.v, c.lyapunov.1))
        .term("V", p.v)
        .term("lmax(M12)", k.lmax_m12)
        .term("lmax(M22)", k.lmax_m22);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::claim;
    use crate::sampler::{Domain, ErrorState, Mode, sample};
    use crate::setup::Setup;
    use rand::SeedableRng;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + a.abs() + b.abs())
    }

    /// The full values of Sec. 6.4 at seeded states of 𝒟: (6.47), (6.48) and (6.57) report both of
    /// their sides as steps, the headline being the worse one; (6.48)'s sides are ∓c2‖e_R‖‖ω‖ around
    /// c2 e_Rᵀω and hold (Cauchy–Schwarz); (6.49) reports Ψ = 1 − cos θ (C.5, θ the rotation angle
    /// of R_dᵀR); (6.53)'s identity step ‖e_R‖ = √(Ψ(2 − Ψ)) holds and its right side squared is sin²θ;
    /// Sec. 6.5 v-upper-bound reports (6.57)'s upper side ½z1ᵀM12z1 + ½z2ᵀM22z2.
    #[test]
    fn sec64_values_report_their_sides_and_identities() {
        let setup = Setup::thesis().unwrap();
        let k = Constants::new(&setup);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(64);
        let value = |id: &str, p: &Point| {
            let c = claim(id).unwrap();
            c.evaluate_with(&k, p, &Chain::new(&k, p), false)
        };
        for i in 0..200 {
            let mode = [Mode::Uniform, Mode::Boundary, Mode::Premises][i % 3];
            let x = sample(&setup, Domain::Region, mode, &mut rng);
            let p = Point::new(&setup, &x);
            for id in ["(6.47)", "(6.48)", "(6.57)"] {
                let v = value(id, &p);
                let s: Vec<_> = v.steps.iter().copied().collect();
                assert!(s.len() >= 2, "{id}: {s:?}");
                assert_eq!(v.headline(), Headline::two_sided(&s[0], &s[1]), "{id}");
            }
            let v = value("(6.48)", &p);
            let s: Vec<_> = v.steps.iter().copied().collect();
            let (_, _, e_r, om) = p.vectors();
            let b = k.c2 * e_r.norm() * om.norm();
            assert!(close(s[0].lhs, -b) && close(s[1].rhs, b), "{s:?}");
            assert!(close(s[0].rhs, k.c2 * e_r.dot(&om)) && s[0].rhs == s[1].lhs);
            assert!(!s[0].violated() && !s[1].violated(), "{s:?}");

            let theta = x.angle();
            let v = value("(6.49)", &p);
            let psi: Vec<_> = v.terms.iter().filter(|t| t.0 == "Psi").collect();
            assert_eq!(psi.len(), 1);
            assert!((psi[0].1 - (1.0 - theta.cos())).abs() < 1e-12, "{psi:?}");

            let v = value("(6.53)", &p);
            let s: Vec<_> = v.steps.iter().copied().collect();
            assert_eq!(s.len(), 2);
            // The step is ‖e_R‖² = Ψ(2 − Ψ), and Ψ(2 − Ψ) = sin²θ.
            let sin2 = theta.sin().powi(2);
            assert!((s[0].rhs - sin2).abs() < 1e-14, "{s:?}");
            assert!(!s[0].violated(), "{s:?}");

            let v = value("Sec 6.5 v-upper-bound", &p);
            let s: Vec<_> = v.steps.iter().copied().collect();
            let upper = 0.5 * (p.z1.dot(&(k.m12 * p.z1)) + p.z2.dot(&(k.m22 * p.z2)));
            assert_eq!(s.len(), 1);
            assert!(
                s[0].lhs == p.v && close(s[0].rhs, upper),
                "{s:?} vs {upper}"
            );
            assert_eq!(v.terms.len(), 3);
        }
    }

    /// (6.53)'s identity step near hover: at rotation angles 1e-7 … 0.3 rad (Ψ from ≈ 5e-15; the
    /// unsquared √ form fails at 1e-7 rad: ‖e_R‖ = 1e-7 against √(Ψ(2 − Ψ)) = 9.88e-8) the step holds; from 1e-3 rad on, where the squares
    /// are above the absolute tolerance 1e-10, the same point with ‖e_R‖ off by one part in 10³
    /// makes it fail (negative control).
    #[test]
    fn eq_6_53_identity_step_holds_near_hover_and_flags_a_wrong_norm() {
        let setup = Setup::thesis().unwrap();
        let k = Constants::new(&setup);
        let c = claim("(6.53)").unwrap();
        for angle in [1e-7, 1.03e-7, 1e-6, 1e-5, 1e-4, 1e-3, 0.3] {
            let x = ErrorState {
                attitude: [angle * 0.6, -angle * 0.8, 0.0],
                ..ErrorState::ORIGIN
            };
            let mut p = Point::new(&setup, &x);
            let v = c.evaluate_with(&k, &p, &Chain::new(&k, &p), false);
            let step = v.steps.iter().next().copied().unwrap();
            assert!(!step.violated(), "angle {angle}: {step:?}");
            if angle < 1e-3 {
                continue;
            }
            p.z2[0] *= 1.0 + 1e-3;
            let v = c.evaluate_with(&k, &p, &Chain::new(&k, &p), false);
            let step = v.steps.iter().next().copied().unwrap();
            assert!(
                step.violated(),
                "angle {angle}: the control passed: {step:?}"
            );
        }
    }
}
