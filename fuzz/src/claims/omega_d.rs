//! App. D and (6.36): the bound on ω_d, (D.8)–(D.11).

use super::{Chain, Constants, Headline, Step, Value, half_if};
use crate::point::Point;

/// (D.8): ‖I + (r̂1ᵀw3)/‖w3 × r̂1‖² w3 r̂1ᵀ‖ ≤ 1 + δ/(1 − δ²).
pub(crate) fn s_d8(k: &Constants, p: &Point, w: bool) -> Step {
    Step::le("(D.8)", p.heading_gain, if w { 1.0 } else { k.hf })
}

/// (D.9): ‖ω_d‖ ≤ (1 + δ/(1 − δ²)) ‖d/dt f̂_r‖. The OCR'd (D.9) shows ḟ_r; the text above it
/// ("‖w3 × ẇ3‖ ≤ ‖ẇ3‖ = ‖ḟ̂_r‖") and (D.10) show the unit vector's rate is meant.
pub(crate) fn s_d9(k: &Constants, p: &Point, w: bool) -> Step {
    Step::le(
        "(D.9)",
        p.omega_d_norm,
        k.hf * p.f_hat_dot_norm * half_if(w),
    )
}

/// (D.8) as a claim: the step is the headline.
pub(crate) fn h_d8(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::of(s_d8(k, p, w))
}

/// (D.9) as a claim.
pub(crate) fn h_d9(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::of(s_d9(k, p, w))
}

/// (D.11): the bracket, k_v k_p/m ‖e_p‖ + |k_v²/m − k_p| ‖v‖ + k_v/m ‖X‖ + k_v γ/m ‖τ_r‖.
fn bracket_d11(k: &Constants, p: &Point, drop_v: bool) -> f64 {
    let vel = if drop_v {
        0.0
    } else {
        (k.kv * k.kv / k.m - k.kp).abs() * p.z1[1]
    };
    k.kv * k.kp / k.m * p.z1[0] + vel + k.kv / k.m * p.x_norm + k.kv / k.m * k.gamma * p.tau_norm
}

/// (D.11): the chain (D.8), ‖w3 × ẇ3‖ ≤ ‖ẇ3‖, (D.9), (D.10), the premise ‖f_r‖ ≥ mg, the bracket.
pub(crate) fn steps_d11(k: &Constants, p: &Point) -> [Step; 6] {
    [
        s_d8(k, p, false),
        Step::le(
            "App D |w3 x w3dot| <= |w3dot|",
            p.w3_cross_norm,
            p.f_hat_dot_norm,
        ),
        s_d9(k, p, false),
        Step::le(
            "(D.10) |d/dt f_r_hat| <= |f_r dot|/|f_r|",
            p.f_hat_dot_norm,
            p.f_dot_norm / p.f_norm,
        ),
        Step::le("App D premise mg <= |f_r|", k.mg, p.f_norm),
        Step::le(
            "App D |f_r dot| <= (D.11) bracket",
            p.f_dot_norm,
            bracket_d11(k, p, false),
        ),
    ]
}

/// (D.11) itself, as a step of (6.36).
pub(crate) fn step_d11(k: &Constants, p: &Point) -> Step {
    Step::le(
        "(D.11)",
        p.omega_d_norm,
        k.hf / k.mg * bracket_d11(k, p, false),
    )
}

/// (D.11): ‖ω_d‖ ≤ (1 + δ/(1 − δ²))/(mg) · bracket.
pub(crate) fn h_d11(k: &Constants, p: &Point, w: bool) -> Headline {
    let rhs = k.hf / k.mg * bracket_d11(k, p, w);
    Headline::le(p.omega_d_norm, rhs)
}

/// (D.11): its chain and terms.
pub(crate) fn d_d11(_k: &Constants, p: &Point, c: &Chain, _w: bool, v: &mut Value) {
    v.steps_from(&c.d11)
        .term("|omega_d| (exact)", p.omega_d_norm)
        .term("|f_r|", p.f_norm)
        .term("|d/dt f_r_hat|", p.f_hat_dot_norm)
        .term("|f_r dot|", p.f_dot_norm)
        .term("|r1' f_r_hat|", p.heading_cos.abs());
}

/// (6.36): the RHS from `bounds` ([`bounds::Analysis::omega_d_bound`]); `drop_v` zeroes ‖v‖, which
/// removes exactly the velocity term (the negative control).
pub(crate) fn rhs_636(k: &Constants, p: &Point, drop_v: bool) -> f64 {
    let z1 = if drop_v {
        nalgebra::Vector2::new(p.z1[0], 0.0)
    } else {
        p.z1
    };
    k.omega_d_636.at(&z1, &p.z2)
}

/// Sec. 6.3.2: ‖τ_r‖ ≤ k_R‖e_R‖ + (λ_max(J) ω^max + k_ω)‖ω‖ by (6.25), the last step of (6.36).
pub(crate) fn step_tau(k: &Constants, p: &Point) -> Step {
    Step::le(
        "Sec 6.3.2 |tau_r| <= kR|e_R| + (lmax(J) w_max + kw)|w| (6.25)",
        p.tau_norm,
        k.kr * p.z2[0] + (k.jmax * k.wmax + k.kw) * p.z2[1],
    )
}

/// (6.36): ‖ω_d‖ ≤ (1 + δ/(1 − δ²))[…].
pub(crate) fn h636(k: &Constants, p: &Point, w: bool) -> Headline {
    Headline::le(p.omega_d_norm, rhs_636(k, p, w))
}

/// (6.36): the (D.11) chain, (D.11), the (6.27) chain, the τ_r bound, and its terms.
pub(crate) fn d636(_k: &Constants, p: &Point, c: &Chain, _w: bool, v: &mut Value) {
    v.steps_from(&c.d11)
        .step(c.d11_bound)
        .steps_from(&c.x627)
        .step(c.tau)
        .term("|omega_d| (exact)", p.omega_d_norm)
        .term("|f_r|", p.f_norm)
        .term("|r1' f_r_hat|", p.heading_cos.abs());
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::v1_rate::s625;
    use crate::sampler::{Domain, Mode, sample};
    use crate::setup::Setup;
    use rand::SeedableRng;

    /// Sec. 6.3.2, the last step of (6.36): the τ_r bound is k_R‖e_R‖ plus the (6.25) bound of
    /// ‖S(ω)J − k_ω I‖ times ‖ω‖, and it holds, on seeded states of 𝒟.
    #[test]
    fn sec632_tau_bound_is_kr_er_plus_the_625_bound_times_omega() {
        let setup = Setup::thesis().unwrap();
        let k = Constants::new(&setup);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(632);
        for i in 0..200 {
            let mode = [Mode::Uniform, Mode::Boundary, Mode::Premises][i % 3];
            let p = Point::new(&setup, &sample(&setup, Domain::Region, mode, &mut rng));
            let s = step_tau(&k, &p);
            let want = k.kr * p.z2[0] + s625(&k, &p, false).rhs * p.z2[1];
            assert!(
                (s.rhs - want).abs() <= 1e-12 * (1.0 + want),
                "{s:?} vs {want}"
            );
            assert!(!s.violated(), "{s:?}");
        }
    }
}
