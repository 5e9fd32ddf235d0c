//! Sec. 6.3.1: the sub-bounds of V̇1 (6.23)–(6.27) and the bound (6.28).

use super::{Chain, Constants, Headline, Step, Value, form, half_if};
use crate::point::Point;

/// (6.23): −c1 (k_v/m) e_pᵀv ≤ c1 (k_v/m) ‖e_p‖‖v‖.
pub(crate) fn s623(k: &Constants, p: &Point, w: bool) -> Step {
    let (e_p, v, _, _) = p.vectors();
    let c = k.c1 * k.kv / k.m;
    Step::le(
        "(6.23)",
        -c * e_p.dot(&v),
        c * p.z1[0] * p.z1[1] * half_if(w),
    )
}

/// (6.24): ‖(c1/m) e_p + v‖ ≤ (c1/m)‖e_p‖ + ‖v‖.
pub(crate) fn s624(k: &Constants, p: &Point, w: bool) -> Step {
    let (e_p, v, _, _) = p.vectors();
    let c = k.c1 / k.m;
    let drop_v = if w { 0.0 } else { 1.0 };
    Step::le(
        "(6.24)",
        (e_p * c + v).norm(),
        c * p.z1[0] + drop_v * p.z1[1],
    )
}

/// (6.25): ‖S(ω)J − k_ω I‖ ≤ λ_max(J) ω^max + k_ω.
pub(crate) fn s625(k: &Constants, p: &Point, w: bool) -> Step {
    let drop_kw = if w { 0.0 } else { 1.0 };
    Step::le("(6.25)", p.spin_gain, k.jmax * k.wmax + drop_kw * k.kw)
}

/// (6.26): ‖P*⊥ R F1 F2†‖ ≤ γ.
pub(crate) fn s626(k: &Constants, p: &Point, w: bool) -> Step {
    Step::le("(6.26)", p.spurious_gain, k.gamma * half_if(w))
}

/// (6.23)–(6.26) as claims: the step is the headline.
pub(crate) fn h623(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::of(s623(k, p, w))
}
/// (6.24) as a claim.
pub(crate) fn h624(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::of(s624(k, p, w))
}
/// (6.25) as a claim.
pub(crate) fn h625(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::of(s625(k, p, w))
}
/// (6.26) as a claim.
pub(crate) fn h626(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::of(s626(k, p, w))
}

/// Sec. 6.3.1, first bullet: ‖f_r‖ ≤ k_p‖e_p‖ + k_v‖v‖ + mg.
pub(crate) fn force_triangle(k: &Constants, p: &Point) -> f64 {
    k.kp * p.z1[0] + k.kv * p.z1[1] + k.mg
}

/// (6.27): the steps, ‖X‖ = ‖f_r‖ sin β (equality, since f_r = ‖f_r‖ R_d d*), sin β ≤ ‖e_R‖,
/// the force triangle inequality, the first inequality of (6.27), and (6.53).
pub(crate) fn steps_627(k: &Constants, p: &Point) -> [Step; 5] {
    let tri = force_triangle(k, p);
    [
        Step::eq(
            "Sec 6.3.1 |X| = |f_r| sin(beta)",
            p.x_norm,
            p.f_norm * p.sin_beta,
        ),
        Step::le("Sec 6.3.1 sin(beta) <= |e_R| (C.6)", p.sin_beta, p.z2[0]),
        Step::le("Sec 6.3.1 |f_r| <= kp|e_p| + kv|v| + mg", p.f_norm, tri),
        Step::le("(6.27) first inequality", p.x_norm, tri * p.z2[0]),
        Step::le("(6.53)", p.z2[0], k.e),
    ]
}

/// (6.27): ‖X‖ ≤ (k_p‖e_p‖ + k_v‖v‖ + mg) e_R^max.
pub(crate) fn h627(k: &Constants, p: &Point, w: bool) -> Headline {
    let tri = force_triangle(k, p);
    let e = k.e * half_if(w);
    Headline::le(p.x_norm, tri * e)
}

/// (6.27): its steps and terms.
pub(crate) fn d627(k: &Constants, p: &Point, c: &Chain, _w: bool, v: &mut Value) {
    v.steps_from(&c.x627)
        .term("|X|", p.x_norm)
        .term("|f_r|", p.f_norm)
        .term("sin(beta)", p.sin_beta)
        .term("|e_R|", p.z2[0])
        .term("e_R^max", k.e);
}

/// Sec. 6.3.1 misalignment-norm-equals-eR: sin β = ‖e_R‖ (equality).
pub(crate) fn h_misalignment(_k: &Constants, p: &Point, w: bool) -> Headline {
    let rhs = if w { 2.0 * p.z2[0] } else { p.z2[0] };
    Headline::eq(p.sin_beta, rhs)
}

/// Sec. 6.3.1 misalignment-norm-equals-eR: its terms.
pub(crate) fn d_misalignment(_k: &Constants, p: &Point, _c: &Chain, _w: bool, v: &mut Value) {
    v.term("sin(beta)", p.sin_beta)
        .term("|e_R|", p.z2[0])
        .term("Psi", p.flow.terms.psi);
}

/// (6.21) expanded from the vectors: −(k_v − c1)‖v‖² − c1 k_p/m ‖e_p‖² − c1 k_v/m e_pᵀv
/// + (c1/m e_p + v)ᵀ(P*⊥ R F1 F2† τ_r + X).
fn expansion_621(k: &Constants, p: &Point) -> f64 {
    let (e_p, v, _, _) = p.vectors();
    let t = &p.flow.terms;
    let a = e_p * (k.c1 / k.m) + v;
    -(k.kv - k.c1) * v.norm_squared()
        - k.c1 * k.kp / k.m * e_p.norm_squared()
        - k.c1 * k.kv / k.m * e_p.dot(&v)
        + a.dot(&(t.spurious_force + t.misalignment))
}

/// Sec 6.3.1 v1-bound-before-emax, the display before (6.28): V̇1 bounded with ‖e_R‖, ‖e_p‖ still
/// free (B1). The one implementation: the fuzz chain below and the audit's printed-𝒟 check use it.
pub fn bound_before_628(k: &Constants, p: &Point) -> f64 {
    let (ep, v) = (p.z1[0], p.z1[1]);
    -(k.kv - k.c1) * v * v - k.c1 * k.kp / k.m * ep * ep
        + k.c1 * k.kv / k.m * ep * v
        + spurious_term_bound(k, p)
        + x_term_bound(k, p)
}

/// (6.24)–(6.26): the spurious term's bound in the display before (6.28),
/// (c1/m ‖e_p‖ + ‖v‖) γ ((J_max ω^max + k_ω)‖ω‖ + k_R‖e_R‖).
fn spurious_term_bound(k: &Constants, p: &Point) -> f64 {
    (k.c1 / k.m * p.z1[0] + p.z1[1])
        * k.gamma
        * ((k.jmax * k.wmax + k.kw) * p.z2[1] + k.kr * p.z2[0])
}

/// (6.24), (6.27): the misalignment (X) term of the display before (6.28),
/// (c1/m ‖e_p‖ + ‖v‖)(k_p‖e_p‖ + k_v‖v‖ + mg)‖e_R‖ — the term the audit's negative control drops.
pub fn x_term_bound(k: &Constants, p: &Point) -> f64 {
    (k.c1 / k.m * p.z1[0] + p.z1[1]) * force_triangle(k, p) * p.z2[0]
}

/// (6.28): the chain from the exact V̇1 through (6.21), (6.23)–(6.26) to the bound
/// (`rhs_628` is bounds' [`bounds::Analysis::v1_dot_bound`] at the point).
pub(crate) fn steps_628(k: &Constants, p: &Point, rhs_628: f64) -> [Step; 9] {
    let (e_p, vv, _, _) = p.vectors();
    let t = &p.flow.terms;
    let a = e_p * (k.c1 / k.m) + vv;
    let before = bound_before_628(k, p);
    [
        Step::eq("(6.21) = exact V1dot", expansion_621(k, p), p.flow.v1_dot),
        s623(k, p, false),
        s624(k, p, false),
        s625(k, p, false),
        s626(k, p, false),
        Step::le(
            "Sec 6.3.1 spurious term <= (6.24)(6.26)(6.25)",
            a.dot(&t.spurious_force),
            spurious_term_bound(k, p),
        ),
        Step::le(
            "Sec 6.3.1 X term <= (6.24)(6.27)",
            a.dot(&t.misalignment),
            x_term_bound(k, p),
        ),
        Step::le(
            "Sec 6.3.1 V1dot <= bound before (6.28)",
            p.flow.v1_dot,
            before,
        ),
        Step::le(
            "Sec 6.3.1 bound before (6.28) <= (6.28) (e_R^max, e_p^max)",
            before,
            rhs_628,
        ),
    ]
}

/// (6.28): V̇1 ≤ −z1ᵀW1 z1 + z1ᵀW12 z2.
pub(crate) fn h628(k: &Constants, p: &Point, w: bool) -> Headline {
    let cross = form(&p.z1, &k.w12, &p.z2);
    let rhs = -form(&p.z1, &k.w1, &p.z1) + if w { 0.0 } else { cross };
    Headline::le(p.flow.v1_dot, rhs)
}

/// (6.28): its chain and terms.
pub(crate) fn d628(k: &Constants, p: &Point, c: &Chain, _w: bool, v: &mut Value) {
    v.steps_from(&c.v1)
        .term("V1dot (exact)", p.flow.v1_dot)
        .term("z1'W12 z2", form(&p.z1, &k.w12, &p.z2));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::{Domain, Mode, sample};
    use crate::setup::Setup;
    use rand::SeedableRng;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + a.abs() + b.abs())
    }

    /// (6.28), Sec. 6.3.1: the pieces of the chain add up. The bound of the spurious term is the
    /// product of the (6.24), (6.26) and (6.25) bounds, that of the X term the (6.24) bound times the
    /// force triangle times ‖e_R‖; the display before (6.28) is the two exact quadratic terms plus the
    /// bounds of (6.23), the spurious and the X term; and the left sides of those three steps plus the
    /// same quadratic terms are the exact V̇1 ((6.21) split into the parts the steps bound). On 300
    /// seeded states of 𝒟 in every sample mode, and at the origin of z1 (only the attitude blocks).
    #[test]
    fn the_628_chain_adds_up_to_its_display_and_to_the_exact_v1_dot() {
        let setup = Setup::thesis().unwrap();
        let k = Constants::new(&setup);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(628);
        let mut states: Vec<_> = (0..300)
            .map(|i| {
                let mode = [Mode::Uniform, Mode::Boundary, Mode::Premises][i % 3];
                sample(&setup, Domain::Region, mode, &mut rng)
            })
            .collect();
        let mut x = states[0];
        x.e_p = [0.0; 3];
        x.v = [0.0; 3];
        states.push(x);
        for x in &states {
            let p = Point::new(&setup, x);
            let s = steps_628(&k, &p, f64::NAN);
            let (s623, s624, s625, s626) = (s[1], s[2], s[3], s[4]);
            let (spurious, x_term, before) = (s[5], s[6], s[7].rhs);
            let (ep, v, er, w) = (p.z1[0], p.z1[1], p.z2[0], p.z2[1]);
            let triangle = steps_627(&k, &p)[2].rhs;
            let spurious_bound = s624.rhs * s626.rhs * (s625.rhs * w + k.kr * er);
            assert!(close(spurious.rhs, spurious_bound), "{x:?}");
            assert!(close(x_term.rhs, s624.rhs * triangle * er), "{x:?}");
            let quadratic = -(k.kv - k.c1) * v.powi(2) - k.c1 * k.kp / k.m * ep.powi(2);
            let display = quadratic + s623.rhs + spurious.rhs + x_term.rhs;
            assert!(close(before, display), "{x:?}: {before} vs {display}");
            let exact = quadratic + s623.lhs + spurious.lhs + x_term.lhs;
            assert!(
                (exact - p.flow.v1_dot).abs() <= 1e-9 * (1.0 + p.flow.v1_dot.abs()),
                "{x:?}: {exact} vs {}",
                p.flow.v1_dot
            );
        }
    }
}
