//! App. C and Sec. 6.1: the attitude-error matrix bound (C.4), 𝒟_a ⊂ 𝒟 (6.14), and the equilibrium
//! of footnote 1.

use super::{Chain, Constants, Headline, Value, half_if};
use crate::point::Point;

/// (C.4): ‖C(R_dᵀR)‖₂ ≤ 1.
pub(crate) fn h_c4(_k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::le(p.c_norm, half_if(w))
}

/// (C.4): Ψ.
pub(crate) fn d_c4(_k: &Constants, p: &Point, _c: &Chain, _w: bool, v: &mut Value) {
    v.term("Psi", p.flow.terms.psi);
}

/// Sec. 6.1: 𝒟_a ⊂ 𝒟. (6.14) defines 𝒟_a = {x ∈ 𝒟 : ‖e_p(0)‖ < e_p^max, ‖e_R(0)‖ < e_R^max, …},
/// so a state with Ψ ≥ 1 (outside L1, hence outside 𝒟) is not in 𝒟_a and the claim is vacuous
/// there; inside L1 the e_R condition gives (6.50) Ψ < ψ (‖e_R‖² = Ψ(2 − Ψ) is increasing on
/// [0, 1]). The weakened copy drops "x ∈ 𝒟" (R anywhere on SO(3)), the reading that fails.
pub(crate) fn h_da_subset_d(k: &Constants, p: &Point, w: bool) -> Headline {
    let psi = p.flow.terms.psi;
    let in_d = psi < 1.0;
    let lhs = if in_d || w { psi } else { 0.0 };
    Headline::le(lhs, k.psi)
}

/// Sec. 6.1 D-a-subset-D: Ψ, ‖e_R‖, e_R^max.
pub(crate) fn d_da_subset_d(k: &Constants, p: &Point, _c: &Chain, _w: bool, v: &mut Value) {
    v.term("Psi", p.flow.terms.psi)
        .term("|e_R|", p.z2[0])
        .term("e_R^max", k.e);
}

/// Sec. 6.1 footnote 1: X vanishes when e_R = 0, ‖X‖ ≤ ‖f_r‖‖e_R‖ on all of SO(3).
pub(crate) fn h_footnote1(_k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::le(p.x_norm, p.f_norm * p.z2[0] * half_if(w))
}

/// Sec. 6.1 footnote-equilibrium: ‖X‖, ‖e_R‖, Ψ.
pub(crate) fn d_footnote1(_k: &Constants, p: &Point, _c: &Chain, _w: bool, v: &mut Value) {
    v.term("|X|", p.x_norm)
        .term("|e_R|", p.z2[0])
        .term("Psi", p.flow.terms.psi);
}

#[cfg(test)]
mod tests {
    use crate::claims::claim;
    use crate::point::Point;
    use crate::sampler::{Domain, Mode, sample};
    use crate::setup::Setup;
    use rand::SeedableRng;

    /// Sec. 6.1 D-a-subset-D: the value names Ψ = 1 − cos θ (C.5), ‖e_R‖ = sin θ and e_R^max =
    /// √(ψ(2 − ψ)) (6.53), on seeded states of the claim's domain (6.14): R anywhere on SO(3) with
    /// ‖e_R‖ < e_R^max.
    #[test]
    fn da_subset_d_reports_psi_the_attitude_error_and_its_maximum() {
        let setup = Setup::thesis().unwrap();
        let c = claim("Sec 6.1 D-a-subset-D").unwrap();
        let psi_max = setup.analysis.params.psi;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(61);
        for _ in 0..100 {
            let x = sample(&setup, c.domain, Mode::Uniform, &mut rng);
            let p = Point::new(&setup, &x);
            let v = c.evaluate(&setup, &p, false);
            let t: Vec<_> = v.terms.iter().copied().collect();
            let names: Vec<_> = t.iter().map(|t| t.0).collect();
            assert_eq!(names, ["Psi", "|e_R|", "e_R^max"]);
            let th = x.angle();
            assert!((t[0].1 - (1.0 - th.cos())).abs() < 1e-12, "{t:?} at {th}");
            assert!((t[1].1 - th.sin()).abs() < 1e-12, "{t:?} at {th}");
            assert!((t[2].1 - (psi_max * (2.0 - psi_max)).sqrt()).abs() < 1e-15);
        }
        assert_eq!(c.domain, Domain::RegionAConditions);
    }
}
