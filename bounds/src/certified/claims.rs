//! The scalar forms of the Ch. 6 / App. E claims that are statements about a few scalars, each
//! written once, generic over [`Sc`], with its region and a deliberately weakened copy.
//!
//! Reductions from the full state (stated in each form's `statement`): with z1 = (‖e_p‖, ‖v‖),
//! z2 = (‖e_R‖, ‖ω‖), V1 = ½k_p‖e_p‖² + ½m‖v‖² + c1 s1‖e_p‖‖v‖ with s1 = cos∠(e_p, v) ∈ [−1, 1];
//! ½ωᵀJω = ½ j‖ω‖² with j ∈ [λ_min(J), λ_max(J)]; c2 e_Rᵀω = c2 s2‖e_R‖‖ω‖, s2 ∈ [−1, 1];
//! Ψ = φ‖e_R‖² with φ = 1/(1 + √(1 − ‖e_R‖²)) ∈ [½, 1/(2 − ψ)] under Ψ ≤ ψ (6.50), from the
//! identity ‖e_R‖² = Ψ(2 − Ψ) of (6.53). The relaxed claim (s1, s2, j, φ free in their ranges) implies
//! the original. Both sides are then homogeneous of degree 2 in (z1, z2), so the claim holds
//! on ℝ⁴₊ iff it holds on the faces {max zᵢ = 1} — the region the prover covers.

use super::prover::{Consts, PRINTED, Relation, ScalarForm, WEAKENED};
use super::scalar::{Sc, lambda_max2, lambda_min2, operator_norm2};

/// Rounds an upper end outward by a relative 1e-15 (the region must cover the open interval whose
/// end was computed with one rounding).
pub(super) fn up(x: f64) -> f64 {
    x * (1.0 + 1e-15) + f64::MIN_POSITIVE
}

/// The four faces {zᵢ = 1, z_j ∈ [0, 1]} of the unit cube of ℝ⁴₊, each followed by `extra`.
pub(super) fn faces(extra: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    (0..4)
        .map(|i| {
            let mut b: Vec<(f64, f64)> = (0..4)
                .map(|j| if i == j { (1.0, 1.0) } else { (0.0, 1.0) })
                .collect();
            b.extend_from_slice(extra);
            b
        })
        .collect()
}

/// c1 ∈ [0, √(m k_p)] (E.1), c2 ∈ [0, √(λ_min(J) k_R)] (E.3): where M11, M21 ≻ 0.
pub(super) fn multiplier_ranges(c: &Consts) -> [(f64, f64); 2] {
    [
        (0.0, up((c.m * c.kp).sqrt())),
        (0.0, up((c.j_min * c.kr).sqrt())),
    ]
}

const V_NAMES: &[&str] = &[
    "|e_p|", "|v|", "|e_R|", "|omega|", "c1", "c2", "s1", "s2", "j", "phi",
];

/// V is affine in s1, s2, j, φ separately (no products among them) and the bounds do not
/// depend on them: rhs − lhs is multi-affine in these four.
const V_AFFINE: &[usize] = &[6, 7, 8, 9];

fn v_region(c: &Consts) -> Vec<Vec<(f64, f64)>> {
    let [c1, c2] = multiplier_ranges(c);
    faces(&[
        c1,
        c2,
        (-1.0, 1.0),
        (-1.0, 1.0),
        (c.j_min, c.j_max),
        (0.5, up(1.0 / (2.0 - c.psi))),
    ])
}

/// A counterexample of the relaxed V claims made realisable: z scaled by t ≤ 1 into 𝒟 and its
/// Ψ ≤ ψ (‖e_p‖ ≤ e_p^max, ‖e_R‖ ≤ e_R^max, ‖ω‖ ≤ ω^max; both sides are homogeneous in z at fixed
/// φ), then φ replaced by the enclosure of its true value 1/(1 + √(1 − ‖e_R‖²)) — so the point is
/// one the state can take (s1, s2 any cosines, j any Rayleigh quotient of J).
fn realize_v(c: &Consts, x: &[f64]) -> Vec<inari::Interval> {
    use super::scalar::point;
    let e = (c.psi * (2.0 - c.psi)).sqrt();
    let lim = [(0, c.ep_max), (2, e), (3, c.omega_max)];
    let t = lim
        .iter()
        .map(|&(i, m)| if x[i] > 0.0 { 0.99 * m / x[i] } else { 1.0 })
        .fold(1.0f64, f64::min);
    let mut y: Vec<inari::Interval> = x.iter().map(|&v| point(v)).collect();
    for i in 0..4 {
        y[i] = point(x[i] * t);
    }
    let er = y[2];
    y[9] = point(1.0) / (point(1.0) + (point(1.0) - er.sqr()).sqrt());
    y
}

/// The V region with c1, c2 at most half of their (E.1), (E.3) ends (where M11, M21 are
/// uniformly PD), for the lower-bound control: the true bound there has a margin.
fn v_region_inner(c: &Consts) -> Vec<Vec<(f64, f64)>> {
    let mut r = v_region(c);
    for b in &mut r {
        b[4].1 *= 0.5;
        b[5].1 *= 0.5;
    }
    r
}

/// (6.15)–(6.17) in the reduced variables.
fn v_reduced<T: Sc>(c: &Consts, x: &[T]) -> T {
    let (ep, v, er, w) = (x[0], x[1], x[2], x[3]);
    let (c1, c2, s1, s2, j, phi) = (x[4], x[5], x[6], x[7], x[8], x[9]);
    let h = T::cst(0.5);
    h * T::cst(c.kp) * ep.sqr()
        + h * T::cst(c.m) * v.sqr()
        + c1 * s1 * ep * v
        + h * j * w.sqr()
        + T::cst(c.kr) * phi * er.sqr()
        + c2 * s2 * er * w
}

/// Sec 6.5 v-upper-bound: V ≤ λ_max(M12)‖z1‖² + λ_max(M22)‖z2‖² (weakened: the z2 term dropped).
fn v_upper<T: Sc, const WEAK: bool>(c: &Consts, x: &[T]) -> (T, T) {
    let (c1, c2) = (x[4], x[5]);
    let m12 = lambda_max2(T::cst(c.kp), c1, T::cst(c.m));
    let two = T::cst(2.0);
    let m22 = lambda_max2(
        two * T::cst(c.kr) / (two - T::cst(c.psi)),
        c2,
        T::cst(c.j_max),
    );
    let z1 = x[0].sqr() + x[1].sqr();
    let z2 = x[2].sqr() + x[3].sqr();
    let rhs = if WEAK { m12 * z1 } else { m12 * z1 + m22 * z2 };
    (v_reduced(c, x), rhs)
}

/// Sec 6.5 v-lower-bound as printed: λ_min(M11)‖z1‖² + λ_min(M21)‖z2‖² ≤ V. `HALF` scales the
/// left side by 0.1 — strictly inside the ½ that (6.57) supports — as the control that must prove.
fn v_lower<T: Sc, const HALF: bool>(c: &Consts, x: &[T]) -> (T, T) {
    let (c1, c2) = (x[4], x[5]);
    let m11 = lambda_min2(T::cst(c.kp), -c1, T::cst(c.m));
    let m21 = lambda_min2(T::cst(c.kr), -c2, T::cst(c.j_min));
    let z1 = x[0].sqr() + x[1].sqr();
    let z2 = x[2].sqr() + x[3].sqr();
    let f = T::cst(if HALF { 0.1 } else { 1.0 });
    (f * (m11 * z1 + m21 * z2), v_reduced(c, x))
}

/// App E sqrt-comparison: √(λ_min(J)k_R) < √(λ_max(J)k_R·2/(2 − ψ)), strict (weakened: the right
/// side's λ_max(J)·2/(2 − ψ) replaced by λ_min(J)(2 − ψ)/2).
fn sqrt_comparison<T: Sc, const WEAK: bool>(c: &Consts, x: &[T]) -> (T, T) {
    let kr = x[0];
    let two = T::cst(2.0);
    let f = two / (two - T::cst(c.psi));
    let rhs = if WEAK {
        (T::cst(c.j_min) * kr / f).sqrt()
    } else {
        (T::cst(c.j_max) * kr * f).sqrt()
    };
    ((T::cst(c.j_min) * kr).sqrt(), rhs)
}

fn kr_region(_c: &Consts) -> Vec<Vec<(f64, f64)>> {
    // Both sides scale as √k_R: [1, 4] (one factor 2 of the square roots) covers every k_R > 0.
    vec![vec![(1.0, 4.0)]]
}

/// e_R^max = √(ψ(2 − ψ)) (6.53) and α (6.38), as enclosures.
fn er_max<T: Sc>(c: &Consts) -> T {
    let p = T::cst(c.psi);
    (p * (T::cst(2.0) - p)).sqrt()
}

fn alpha<T: Sc>(c: &Consts) -> T {
    let d = T::cst(c.delta);
    (T::cst(1.0) + d / (T::cst(1.0) - d * d)) / (T::cst(c.m) * T::cst(c.m) * T::cst(c.g))
}

/// W1 (6.29), W̃ = W12 (6.30) + W21 (6.42), W2 as printed (6.41), at (c1, c2) — generic.
#[allow(clippy::type_complexity)]
fn w_matrices<T: Sc>(c: &Consts, c1: T, c2: T) -> ([T; 3], [T; 4], [T; 3]) {
    let (m, g, kp, kv, kr, kw) = (
        T::cst(c.m),
        T::cst(c.g),
        T::cst(c.kp),
        T::cst(c.kv),
        T::cst(c.kr),
        T::cst(c.kw),
    );
    let (one, half, gam) = (T::cst(1.0), T::cst(0.5), T::cst(c.gamma));
    let (e, al) = (er_max::<T>(c), alpha::<T>(c));
    let beta = T::cst(c.j_max) * T::cst(c.omega_max);
    let spin = beta + kw;
    let mg = m * g;
    let w1 = [
        c1 * kp / m * (one - e),
        -(c1 * kv / (T::cst(2.0) * m) * (one + e)),
        kv * (one - e) - c1,
    ];
    let w12 = [
        c1 * (g + kr * gam / m),
        c1 * gam / m * spin,
        kp * T::cst(c.ep_max) + mg + gam * kr,
        gam * spin,
    ];
    let pos = kp * kv * al * (one + e);
    let vel = al * m * ((kv * kv / m - kp).abs() + kv * kv / m * e);
    let w21 = [kr * pos, c2 * pos, kr * vel, c2 * vel];
    let wt = [
        w12[0] + w21[0],
        w12[1] + w21[1],
        w12[2] + w21[2],
        w12[3] + w21[3],
    ];
    let sigma =
        c2 * (kw / T::cst(c.j_min) + kv * gam * al * (mg + kr * gam)) + kr * kv * gam * al * spin;
    let w2 = [
        c2 * kr / T::cst(c.j_max) - kr * kv * al * (mg + kr * gam),
        -(sigma * half),
        kw - c2 * (one + kv * gam * al * spin),
    ];
    (w1, wt, w2)
}

/// Sec 6.5 vdot-bound at the thesis's matrices: −z1ᵀW1z1 + z1ᵀW̃z2 − z2ᵀW2z2 ≤
/// −λ_min(W1)‖z1‖² + ‖W̃‖‖z1‖‖z2‖ − λ_min(W2)‖z2‖² (weakened: the ‖W̃‖ term dropped).
fn vdot_bound<T: Sc, const WEAK: bool>(c: &Consts, x: &[T]) -> (T, T) {
    let (a, b, r, w) = (x[0], x[1], x[2], x[3]);
    let (w1, wt, w2) = w_matrices(c, x[4], x[5]);
    let two = T::cst(2.0);
    let lhs = -(w1[0] * a * a + two * w1[1] * a * b + w1[2] * b * b)
        + (a * (wt[0] * r + wt[1] * w) + b * (wt[2] * r + wt[3] * w))
        - (w2[0] * r * r + two * w2[1] * r * w + w2[2] * w * w);
    let n1 = (a.sqr() + b.sqr()).sqrt();
    let n2 = (r.sqr() + w.sqr()).sqrt();
    let cross = if WEAK {
        T::cst(0.0)
    } else {
        operator_norm2(wt[0], wt[1], wt[2], wt[3]) * n1 * n2
    };
    let rhs = -(lambda_min2(w1[0], w1[1], w1[2]) * n1.sqr()) + cross
        - lambda_min2(w2[0], w2[1], w2[2]) * n2.sqr();
    (lhs, rhs)
}

/// zᵀ(W − λ_min(W)I)z for W = [[a, b], [b, c]], factored: with d = (a − c)/2, r = √(d² + b²),
/// W − λ_min I = [[d + r, b], [b, r − d]] and (d + r)(r − d) = b², so the form is
/// (√(d + r)x + sgn(b)√(r − d)y)² — a square. `None` when sgn(b) is undecided on the box (the
/// caller then keeps the difference form, which is sound and only wider).
pub(super) fn rayleigh_gap<T: Sc>(w: [T; 3], x: T, y: T, sign_b: Option<f64>) -> Option<T> {
    let s = sign_b?;
    let h = T::cst(0.5);
    let d = (w[0] - w[2]) * h;
    let r = (d.sqr() + w[1].sqr()).sqrt();
    Some(((d + r).sqrt() * x + T::cst(s) * (r - d).sqrt() * y).sqr())
}

/// ‖W̃‖‖z1‖‖z2‖ − z1ᵀW̃z2 for z1, z2 with ‖z1‖, ‖z2‖ bounded away from 0, factored with
/// u = W̃ᵀz1: = (‖W̃‖‖z1‖ − ‖u‖)‖z2‖ + (‖u‖‖z2‖ − uᵀz2), where ‖W̃‖²‖z1‖² − ‖u‖² =
/// z1ᵀ(λ_max(G)I − G)z1 with G = W̃W̃ᵀ = [[p, q], [q, s]] is the square
/// (√(r − e)x − sgn(q)√(r + e)y)² (e = (p − s)/2, r = √(e² + q²)), divided by ‖W̃‖‖z1‖ + ‖u‖ > 0,
/// and ‖u‖‖z2‖ − uᵀz2 = ½‖u‖‖z2‖‖u/‖u‖ − z2/‖z2‖‖². `None` when sgn(q) is undecided.
fn cross_gap<T: Sc>(wt: [T; 4], z1: [T; 2], z2: [T; 2], sign_q: Option<f64>) -> Option<T> {
    let s = sign_q?;
    let h = T::cst(0.5);
    let (p, q, g) = (
        wt[0].sqr() + wt[1].sqr(),
        wt[0] * wt[2] + wt[1] * wt[3],
        wt[2].sqr() + wt[3].sqr(),
    );
    let e = (p - g) * h;
    let r = (e.sqr() + q.sqr()).sqrt();
    let num = ((r - e).sqrt() * z1[0] - T::cst(s) * (r + e).sqrt() * z1[1]).sqr();
    let u = [wt[0] * z1[0] + wt[2] * z1[1], wt[1] * z1[0] + wt[3] * z1[1]];
    let nu = (u[0].sqr() + u[1].sqr()).sqrt();
    let n1 = (z1[0].sqr() + z1[1].sqr()).sqrt();
    let n2 = (z2[0].sqr() + z2[1].sqr()).sqrt();
    let norm = operator_norm2(wt[0], wt[1], wt[2], wt[3]);
    let first = num / (norm * n1 + nu) * n2;
    let unit = (u[0] / nu - z2[0] / n2).sqr() + (u[1] / nu - z2[1] / n2).sqr();
    Some(first + h * nu * n2 * unit)
}

/// The sign of an interval-valued entry when decided (0 counts as either), for the factorings.
trait SignOf {
    fn sign_of(self) -> Option<f64>;
}
impl SignOf for f64 {
    fn sign_of(self) -> Option<f64> {
        Some(if self < 0.0 { -1.0 } else { 1.0 })
    }
}
impl SignOf for inari::Interval {
    fn sign_of(self) -> Option<f64> {
        if self.is_empty() {
            None
        } else if self.sup() <= 0.0 {
            Some(-1.0)
        } else if self.inf() >= 0.0 {
            Some(1.0)
        } else {
            None
        }
    }
}

/// Sec 6.5 vdot-bound, factored: the margin is the sum of three gaps, each homogeneous — the
/// Rayleigh gap of W1 in z1 (degree 2), the cross gap (degree 1 in z1 and in z2), the Rayleigh gap
/// of W2 in z2 (degree 2) — so the claim holds for all z1, z2 ∈ ℝ²₊ iff each gap is ≥ 0 with z1
/// and z2 on the faces {max = 1} of the unit square (a zero z1 or z2 makes its gaps 0). Returned
/// as (0, min of the three gaps); a gap whose sign choice is undecided on the box falls back to
/// its difference form.
fn vdot_factored<T: Sc + SignOf>(c: &Consts, x: &[T]) -> (T, T) {
    let [g1, gx, g2] = vdot_gaps(c, x);
    (T::cst(0.0), g1.min(gx).min(g2))
}

/// The three gaps of [`vdot_factored`] (their sum is the printed rhs − lhs).
fn vdot_gaps<T: Sc + SignOf>(c: &Consts, x: &[T]) -> [T; 3] {
    let (z1, z2) = ([x[0], x[1]], [x[2], x[3]]);
    let (w1, wt, w2) = w_matrices(c, x[4], x[5]);
    let two = T::cst(2.0);
    let quad =
        |w: [T; 3], z: [T; 2]| w[0] * z[0].sqr() + two * w[1] * z[0] * z[1] + w[2] * z[1].sqr();
    let n2 = |z: [T; 2]| z[0].sqr() + z[1].sqr();
    let g1 = rayleigh_gap(w1, z1[0], z1[1], w1[1].sign_of())
        .unwrap_or_else(|| quad(w1, z1) - lambda_min2(w1[0], w1[1], w1[2]) * n2(z1));
    let g2 = rayleigh_gap(w2, z2[0], z2[1], w2[1].sign_of())
        .unwrap_or_else(|| quad(w2, z2) - lambda_min2(w2[0], w2[1], w2[2]) * n2(z2));
    let q = wt[0] * wt[2] + wt[1] * wt[3];
    let gx = cross_gap(wt, z1, z2, q.sign_of()).unwrap_or_else(|| {
        operator_norm2(wt[0], wt[1], wt[2], wt[3]) * n2(z1).sqrt() * n2(z2).sqrt()
            - (z1[0] * (wt[0] * z2[0] + wt[1] * z2[1]) + z1[1] * (wt[2] * z2[0] + wt[3] * z2[1]))
    });
    [g1, gx, g2]
}

/// Sec 6.5 vdot-bound: the factored form; weakened: the printed form with the ‖W̃‖ term dropped.
fn vdot_bound_form<T: Sc + SignOf, const WEAK: bool>(c: &Consts, x: &[T]) -> (T, T) {
    if WEAK {
        return vdot_bound::<T, WEAKENED>(c, x);
    }
    vdot_factored(c, x)
}

/// The (c1, c2) intervals (6.8)–(6.10) with the printed W2 (empty c2 interval: no boxes, which
/// the prover reports as inconclusive), with z1 and z2 each on the two faces {max = 1} of the unit
/// square of ℝ²₊.
fn vdot_region(c: &Consts) -> Vec<Vec<(f64, f64)>> {
    let an = &c.analysis;
    let (Ok(i1), Ok(i2)) = (an.c1_interval(), an.c2_interval(crate::W2Variant::Printed)) else {
        return Vec::new();
    };
    let sq = [[(1.0, 1.0), (0.0, 1.0)], [(0.0, 1.0), (1.0, 1.0)]];
    let mut out = Vec::new();
    for a in &sq {
        for b in &sq {
            let mut bx: Vec<(f64, f64)> = a.iter().chain(b.iter()).copied().collect();
            bx.extend([(0.0, i1.upper), (i2.lower, i2.upper)]);
            out.push(bx);
        }
    }
    out
}

macro_rules! form {
    ($label:expr, $statement:expr, $names:expr, $relation:expr, $region:expr, $f:ident, $w:expr) => {
        ScalarForm {
            label: $label,
            statement: $statement,
            names: $names,
            relation: $relation,
            affine: if $names.len() == 10 { V_AFFINE } else { &[] },
            realize: if $names.len() == 10 {
                Some(realize_v)
            } else {
                None
            },
            region: $region,
            sides_f64: $f::<f64, $w>,
            sides_iv: $f::<inari::Interval, $w>,
        }
    };
}

const REDUCED: &str = " Reduced: s1 = cos(e_p, v), s2 = cos(e_R, omega) in [-1, 1], j in [lmin(J), lmax(J)], Psi = phi |e_R|^2 with phi in [1/2, 1/(2 - psi)] (|e_R|^2 = Psi(2 - Psi), Psi <= psi); homogeneous of degree 2 in (z1, z2), proved on the faces max z_i = 1 of the unit cube; c1 in [0, sqrt(m kp)], c2 in [0, sqrt(lmin(J) kR)].";

/// A certified claim: the thesis's form, its weakened copy, and what the weakened copy changes.
#[derive(Clone, Copy)]
pub struct CertifiedClaim {
    pub form: ScalarForm,
    pub weakened: ScalarForm,
    pub weakening: &'static str,
}

/// Every scalar claim with a certified form: the sandwiches (6.44), (6.48), (6.54), (6.57)
/// ([`super::sandwich`]), the Ψ–‖e_R‖ bounds (6.49), (6.51)–(6.53) ([`super::psi_bounds`]), then
/// the Sec. 6.5 bounds and App. E.
pub fn certified_claims() -> Vec<CertifiedClaim> {
    let mut all = super::sandwich::sandwich_claims();
    all.extend(super::psi_bounds::psi_claims());
    all.extend(sec_6_5_and_app_e());
    all
}

fn sec_6_5_and_app_e() -> Vec<CertifiedClaim> {
    vec![
        CertifiedClaim {
            form: form!(
                "Sec 6.5 v-upper-bound",
                "V <= lmax(M12)|z1|^2 + lmax(M22)|z2|^2.",
                V_NAMES,
                Relation::AtMost,
                v_region,
                v_upper,
                PRINTED
            ),
            weakened: form!(
                "Sec 6.5 v-upper-bound",
                "weakened: V <= lmax(M12)|z1|^2",
                V_NAMES,
                Relation::AtMost,
                v_region,
                v_upper,
                WEAKENED
            ),
            weakening: "lmax(M22)|z2|^2 dropped",
        },
        CertifiedClaim {
            form: form!(
                "Sec 6.5 v-lower-bound",
                "lmin(M11)|z1|^2 + lmin(M21)|z2|^2 <= V (as printed).",
                V_NAMES,
                Relation::AtMost,
                v_region,
                v_lower,
                PRINTED
            ),
            weakened: form!(
                "Sec 6.5 v-lower-bound",
                "control: 0.1 (lmin(M11)|z1|^2 + lmin(M21)|z2|^2) <= V (inside the 1/2 of (6.57)), c1, c2 <= 1/2 of their (E.1), (E.3) ends",
                V_NAMES,
                Relation::AtMost,
                v_region_inner,
                v_lower,
                WEAKENED
            ),
            weakening: "lhs scaled by 0.1 (the control must be proved, the printed form refuted)",
        },
        CertifiedClaim {
            form: form!(
                "Sec 6.5 vdot-bound",
                "-z1'W1z1 + z1'W~z2 - z2'W2z2 <= -lmin(W1)|z1|^2 + |W~||z1||z2| - lmin(W2)|z2|^2 at the thesis's W1, W~, W2 (printed), (c1, c2) over (6.8)-(6.10), proved as 0 <= min of three gaps whose sum is the margin: z1'(W1 - lmin I)z1 = (sqrt(d + r) x + sgn(b) sqrt(r - d) y)^2, the same for W2, and |W~||z1||z2| - z1'W~z2 = (z1'(lmax(G) I - G)z1/(|W~||z1| + |u|))|z2| + 1/2 |u||z2| |u/|u| - z2/|z2||^2 (u = W~'z1, G = W~W~', the numerator a square); each gap homogeneous (degree 2 in z1, (1, 1), degree 2 in z2): z1 and z2 each on the faces max = 1 of the unit square.",
                &["|e_p|", "|v|", "|e_R|", "|omega|", "c1", "c2"],
                Relation::AtMost,
                vdot_region,
                vdot_bound_form,
                PRINTED
            ),
            weakened: form!(
                "Sec 6.5 vdot-bound",
                "weakened: |W~||z1||z2| dropped",
                &["|e_p|", "|v|", "|e_R|", "|omega|", "c1", "c2"],
                Relation::AtMost,
                vdot_region,
                vdot_bound_form,
                WEAKENED
            ),
            weakening: "|W~||z1||z2| dropped",
        },
        CertifiedClaim {
            form: form!(
                "App E sqrt-comparison",
                "sqrt(lmin(J) kR) < sqrt(lmax(J) kR 2/(2 - psi)) for every kR > 0 (both sides scale as sqrt(kR): kR in [1, 4] covers all).",
                &["kR"],
                Relation::Below,
                kr_region,
                sqrt_comparison,
                PRINTED
            ),
            weakened: form!(
                "App E sqrt-comparison",
                "weakened: sqrt(lmin(J) kR) < sqrt(lmin(J) kR (2 - psi)/2)",
                &["kR"],
                Relation::Below,
                kr_region,
                sqrt_comparison,
                WEAKENED
            ),
            weakening: "rhs replaced by sqrt(lmin(J) kR (2 - psi)/2)",
        },
    ]
}

/// The reduction note appended to the evidence of the V-bound claims.
pub fn reduction_note(label: &str) -> Option<&'static str> {
    match label {
        "Sec 6.5 v-upper-bound" | "Sec 6.5 v-lower-bound" => Some(REDUCED),
        "(6.54)" | "(6.57)" => Some(super::sandwich::REDUCED_UT),
        _ => None,
    }
}

/// The claim with this label.
pub fn certified_claim(label: &str) -> Option<CertifiedClaim> {
    certified_claims()
        .into_iter()
        .find(|c| c.form.label == label)
}

/// One claim's certificate and its negative control.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ClaimCertificate {
    pub proof: super::prover::Proof,
    pub control: super::prover::Proof,
    pub weakening: &'static str,
    pub reduction: Option<&'static str>,
}

/// Runs the prover on a claim and on its weakened copy.
pub fn certify(
    claim: &CertifiedClaim,
    an: &crate::Analysis,
    budget: super::prover::Budget,
) -> ClaimCertificate {
    let c = Consts::from_analysis(an);
    ClaimCertificate {
        proof: super::prover::prove(&claim.form, &c, budget),
        control: super::prover::prove(&claim.weakened, &c, budget),
        weakening: claim.weakening,
        reduction: reduction_note(claim.form.label),
    }
}

#[cfg(test)]
mod tests {
    use super::super::prover::{Budget, ProofOutcome, prove};
    use super::super::scalar::span;
    use super::*;
    use crate::test_support::{full_state_v, thesis_analysis};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn budget() -> Budget {
        Budget {
            max_boxes: 60_000,
            max_depth: 40,
        }
    }

    #[test]
    fn up_rounds_every_end_outward() {
        for x in [0.0, 1e-300, 0.3, 1.0, 7.5, 1e300] {
            let u = up(x);
            assert!(
                u > x && u <= x * (1.0 + 3e-15) + 2.0 * f64::MIN_POSITIVE,
                "{x}: {u}"
            );
        }
    }

    /// The V-bound and App. E forms state the printed bounds: their sides against an independent
    /// transcription (the Analysis matrices M11, M12, M21, M22 and nalgebra's eigenvalues).
    #[test]
    fn the_v_bound_and_sqrt_forms_are_the_printed_statements() {
        let an = thesis_analysis();
        let c = Consts::from_analysis(&an);
        let eig = |m: nalgebra::Matrix2<f64>| m.symmetric_eigenvalues();
        let (lmin, lmax) = (
            |e: nalgebra::Vector2<f64>| e.min(),
            |e: nalgebra::Vector2<f64>| e.max(),
        );
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
        let mut rng = ChaCha8Rng::seed_from_u64(65);
        for b in v_region(&c) {
            for _ in 0..50 {
                let x: Vec<f64> = b
                    .iter()
                    .map(|&(lo, hi)| rng.random_range(lo..=hi))
                    .collect();
                let (z1, z2) = (x[0] * x[0] + x[1] * x[1], x[2] * x[2] + x[3] * x[3]);
                let up1 = lmax(eig(an.m12(x[4]))) * z1;
                let up2 = lmax(eig(an.m22(x[5]))) * z2;
                assert!(close(v_upper::<f64, PRINTED>(&c, &x).1, up1 + up2));
                assert!(close(v_upper::<f64, WEAKENED>(&c, &x).1, up1));
                let lo = lmin(eig(an.m11(x[4]))) * z1 + lmin(eig(an.m21(x[5]))) * z2;
                assert!(close(v_lower::<f64, PRINTED>(&c, &x).0, lo));
                assert!(close(v_lower::<f64, WEAKENED>(&c, &x).0, 0.1 * lo));
            }
        }
        for kr in [1.0, 2.5, 4.0] {
            let (l, r) = sqrt_comparison::<f64, PRINTED>(&c, &[kr]);
            assert!(close(l, (c.j_min * kr).sqrt()));
            assert!(close(r, (c.j_max * kr * 2.0 / (2.0 - c.psi)).sqrt()));
            let (_, w) = sqrt_comparison::<f64, WEAKENED>(&c, &[kr]);
            assert!(close(w, (c.j_min * kr * (2.0 - c.psi) / 2.0).sqrt()));
        }
    }

    /// (6.15)–(6.17) reduced: V = V1 + V2 at a full state (vectors e_p, v, e_R, ω ∈ ℝ³, J diagonal,
    /// Ψ = φ‖e_R‖²) equals `v_reduced` at its norms, the cosines s1 = cos∠(e_p, v), s2 = cos∠(e_R, ω),
    /// the Rayleigh quotient j of J at ω and φ; and the V region spans every such cosine and
    /// quotient (s1, s2 ∈ [−1, 1], j ∈ [λ_min(J), λ_max(J)]), so the relaxed claims cover the state.
    #[test]
    fn the_reduced_v_is_v_at_a_full_state_and_its_region_spans_the_cosines() {
        let c = Consts::from_analysis(&thesis_analysis());
        let mut rng = ChaCha8Rng::seed_from_u64(101);
        let mut vec3 = || nalgebra::Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let jd = nalgebra::Vector3::new(c.j_min, 0.5 * (c.j_min + c.j_max), c.j_max);
        let region = v_region(&c);
        for k in 0..50 {
            let (ep, v, er, w) = (vec3(), vec3(), 0.3 * vec3(), vec3());
            // Parallel and antiparallel pairs too: the cosines ±1.
            let v = match k {
                0 => ep * 2.0,
                1 => -ep,
                _ => v,
            };
            let (c1, c2, phi) = (0.2, 0.15, 0.6);
            let full = full_state_v(&c, [ep, v, er, w], jd, (c1, c2, phi));
            let (s1, s2, j) = (full.s1, full.s2, full.j);
            let x = [
                ep.norm(),
                v.norm(),
                er.norm(),
                w.norm(),
                c1,
                c2,
                s1,
                s2,
                j,
                phi,
            ];
            let reduced = v_reduced::<f64>(&c, &x);
            assert!(
                (reduced - full.v).abs() <= 1e-12 * full.v.abs().max(1.0),
                "{k}"
            );
            for b in &region {
                let within = |i: usize, t: f64| b[i].0 - 1e-12 <= t && t <= b[i].1 + 1e-12;
                assert!(within(6, s1) && within(7, s2) && within(8, j), "{k}: {b:?}");
            }
        }
    }

    /// A counterexample of a relaxed V form is scaled into 𝒟 (‖e_p‖ ≤ e_p^max, ‖e_R‖ ≤ e_R^max,
    /// ‖ω‖ ≤ ω^max) with the binding limit at 0.99, and φ is its true value at the scaled ‖e_R‖.
    #[test]
    fn realize_v_scales_into_the_domain_to_0_99_of_the_binding_limit() {
        let c = Consts::from_analysis(&thesis_analysis());
        let er_max = (c.psi * (2.0 - c.psi)).sqrt();
        let lims = [c.ep_max, f64::INFINITY, er_max, c.omega_max];
        for x in [
            [1.0, 1.0, 1.0, 1.0, 0.1, 0.1, 0.0, 0.0, 0.06, 0.6],
            [0.01, 1.0, 1.0, 0.01, 0.1, 0.1, 0.0, 0.0, 0.06, 0.6],
            [1.0, 0.0, 0.001, 1e-4, 0.1, 0.1, 0.0, 0.0, 0.06, 0.6],
        ] {
            let y: Vec<f64> = realize_v(&c, &x).iter().map(|v| v.mid()).collect();
            let ratio = (0..4).map(|i| y[i] / lims[i]).fold(0.0f64, f64::max);
            assert!((ratio - 0.99).abs() < 1e-12, "{x:?} → {y:?}");
            let t = y[0] / x[0];
            assert!((0..4).all(|i| (y[i] - t * x[i]).abs() <= 1e-15 * x[i].max(1.0)));
            let phi = 1.0 / (1.0 + (1.0 - y[2] * y[2]).sqrt());
            assert!((y[9] - phi).abs() < 1e-12);
        }
    }

    #[test]
    fn upper_bound_is_proved_and_its_weakening_refuted() {
        let an = thesis_analysis();
        let cert = certify(
            &certified_claim("Sec 6.5 v-upper-bound").unwrap(),
            &an,
            budget(),
        );
        assert!(cert.proof.proved(), "{:?}", cert.proof.outcome);
        assert!(cert.control.refuted(), "{:?}", cert.control.outcome);
    }

    #[test]
    fn printed_lower_bound_is_refuted_and_the_half_form_proved() {
        let an = thesis_analysis();
        let cert = certify(
            &certified_claim("Sec 6.5 v-lower-bound").unwrap(),
            &an,
            budget(),
        );
        let ProofOutcome::Refuted { slack_upper, .. } = cert.proof.outcome else {
            panic!("{:?}", cert.proof.outcome)
        };
        assert!(slack_upper < 0.0);
        assert!(cert.control.proved(), "{:?}", cert.control.outcome);
    }

    #[test]
    fn sqrt_comparison_is_proved_and_its_weakening_refuted() {
        let an = thesis_analysis();
        let cert = certify(
            &certified_claim("App E sqrt-comparison").unwrap(),
            &an,
            budget(),
        );
        assert!(cert.proof.proved(), "{:?}", cert.proof.outcome);
        assert!(cert.control.refuted(), "{:?}", cert.control.outcome);
    }

    /// Sec 6.5 vdot-bound: proved in the factored form, its control refuted, and the three gaps
    /// sum to the printed rhs − lhs (f64 at random points of the region).
    #[test]
    fn vdot_bound_is_proved_in_the_factored_form() {
        let an = thesis_analysis();
        let cert = certify(
            &certified_claim("Sec 6.5 vdot-bound").unwrap(),
            &an,
            budget(),
        );
        assert!(cert.proof.proved(), "{:?}", cert.proof.outcome);
        assert!(cert.control.refuted(), "{:?}", cert.control.outcome);
        let c = Consts::from_analysis(&an);
        let mut rng = ChaCha8Rng::seed_from_u64(65);
        for b in vdot_region(&c) {
            for _ in 0..200 {
                let x: Vec<f64> = b
                    .iter()
                    .map(|&(lo, hi)| rng.random_range(lo..=hi))
                    .collect();
                let (lhs, rhs) = vdot_bound::<f64, PRINTED>(&c, &x);
                let g: f64 = vdot_gaps::<f64>(&c, &x).iter().sum();
                assert!((rhs - lhs - g).abs() <= 1e-9 * (1.0 + lhs.abs()), "{x:?}");
            }
        }
    }

    /// Sec 6.5 vdot-bound, the difference forms: on a box where a sign choice of the factoring is
    /// undecided (c1 across 0 for W1's off-diagonal, c2 across the zero of W2's, (c1, c2) across a
    /// zero of q = (W̃W̃ᵀ)₁₂ — outside the admissible region, inside the function's domain),
    /// `vdot_gaps` falls back to that gap's difference form, which must still enclose the f64 gap
    /// at points of the box (f64 takes the factored form: a sign is decided at a point). z is also
    /// taken off the unit square, where a wrong power of ‖z‖ cannot hide behind ‖z‖ = 1.
    #[test]
    fn the_difference_form_fallbacks_enclose_the_gaps() {
        let thesis = Consts::from_analysis(&thesis_analysis());
        // And a light vehicle (m = 0.5 kg), where W1's off-diagonal is large against its diagonal:
        // with the thesis's m = 3 kg no interval of the W1 gap can tell a misplaced ‖z‖ factor.
        let light = Consts { m: 0.5, ..thesis };
        let mut exercised = [false; 3];
        for c in [thesis, light] {
            // A zero of f in [lo, hi] by bisection, if f changes sign on a grid of 2000 steps.
            let zero = |f: &dyn Fn(f64) -> f64, lo: f64, hi: f64| -> Option<f64> {
                let n = 2000;
                let at = |k: usize| lo + (hi - lo) * k as f64 / n as f64;
                let k = (0..n).find(|&k| f(at(k)).signum() != f(at(k + 1)).signum())?;
                let (mut a, mut b) = (at(k), at(k + 1));
                for _ in 0..80 {
                    let m = 0.5 * (a + b);
                    if f(m).signum() == f(a).signum() {
                        a = m
                    } else {
                        b = m
                    }
                }
                Some(0.5 * (a + b))
            };
            let w2_12 = |c2: f64| w_matrices::<f64>(&c, 0.1, c2).2[1];
            let q_of = |c1: f64, c2: f64| {
                let wt = w_matrices::<f64>(&c, c1, c2).1;
                wt[0] * wt[2] + wt[1] * wt[3]
            };
            // (c1, c2, the one widened into a box across the zero: 4 = c1, 5 = c2).
            let mut centres = vec![(0.0, 0.2, 4usize)];
            centres.extend(zero(&w2_12, -100.0, 100.0).map(|c2| (0.1, c2, 5)));
            for c2 in [0.0, 0.2, -1.0] {
                centres.extend(zero(&|c1| q_of(c1, c2), -100.0, 100.0).map(|c1| (c1, c2, 4)));
            }
            let zs = [
                [2.0, 3.0, 0.5, 4.0],
                [0.3, 0.2, 3.0, 0.1],
                [5.0, 0.5, 0.2, 6.0],
                [1.0, 0.5, 0.5, 1.0],
            ];
            let mut rng = ChaCha8Rng::seed_from_u64(310);
            for &(c1, c2, widen) in &centres {
                for (eps, below) in [
                    (1.0, 1.0),
                    (1e-2, 1e-2),
                    (1e-2, 1.0),
                    (1e-4, 1e-2),
                    (1e-4, 100.0),
                ] {
                    let mut ends = [(c1, c1), (c2, c2)];
                    let m = ends[widen - 4].0;
                    let r = eps * m.abs().max(1.0);
                    ends[widen - 4] = (m - below * r, m + r);
                    let [r1, r2] = ends;
                    let (w1, wt, w2) = w_matrices(&c, span(r1.0, r1.1), span(r2.0, r2.1));
                    let q = wt[0] * wt[2] + wt[1] * wt[3];
                    let undecided = [w1[1], q, w2[1]].map(|v| v.sign_of().is_none());
                    for (e, u) in exercised.iter_mut().zip(undecided) {
                        *e |= u;
                    }
                    for z in zs {
                        let iv: Vec<inari::Interval> = z
                            .iter()
                            .map(|&v| span(v, v))
                            .chain([span(r1.0, r1.1), span(r2.0, r2.1)])
                            .collect();
                        let gi = vdot_gaps(&c, &iv);
                        for k in 0..12 {
                            let t = if k < 2 { k as f64 } else { rng.random::<f64>() };
                            let (p1, p2) = (r1.0 + (r1.1 - r1.0) * t, r2.0 + (r2.1 - r2.0) * t);
                            let gf = vdot_gaps::<f64>(&c, &[z[0], z[1], z[2], z[3], p1, p2]);
                            for g in 0..3 {
                                assert!(
                                    gi[g].contains(gf[g]),
                                    "gap {g} at c1 {p1}, c2 {p2}, z {z:?}: {} ∉ {:?} (undecided {undecided:?})",
                                    gf[g],
                                    gi[g]
                                );
                            }
                        }
                    }
                }
            }
        }
        assert_eq!(exercised, [true; 3], "every fallback exercised");
    }

    /// Every weakened form is refuted (a prover that always says "proved" fails here).
    #[test]
    fn every_weakened_form_that_must_fail_is_refuted() {
        let an = thesis_analysis();
        let c = Consts::from_analysis(&an);
        for cl in certified_claims() {
            if cl.form.label == "Sec 6.5 v-lower-bound" {
                continue; // its control is a corrected form that must prove
            }
            let p = prove(&cl.weakened, &c, budget());
            assert!(p.refuted(), "{}: {:?}", cl.form.label, p.outcome);
        }
    }

    /// Soundness of the interval scalar: at random points of random sub-boxes of each region,
    /// the f64 evaluation of both sides lies in the interval evaluation over the box.
    #[test]
    fn interval_evaluation_encloses_f64_evaluations() {
        let an = thesis_analysis();
        let c = Consts::from_analysis(&an);
        let mut rng = ChaCha8Rng::seed_from_u64(14);
        for cl in certified_claims() {
            for form in [cl.form, cl.weakened] {
                for b in (form.region)(&c) {
                    for _ in 0..20 {
                        let sub: Vec<(f64, f64)> = b
                            .iter()
                            .map(|&(lo, hi)| {
                                let (u, v) = (rng.random::<f64>(), rng.random::<f64>());
                                let (a, z) = (lo + (hi - lo) * u.min(v), lo + (hi - lo) * u.max(v));
                                (a, z)
                            })
                            .collect();
                        let iv: Vec<_> = sub.iter().map(|&(lo, hi)| span(lo, hi)).collect();
                        let (li, ri) = (form.sides_iv)(&c, &iv);
                        for _ in 0..10 {
                            let x: Vec<f64> = sub
                                .iter()
                                .map(|&(lo, hi)| lo + (hi - lo) * rng.random::<f64>())
                                .collect();
                            let (lf, rf) = (form.sides_f64)(&c, &x);
                            assert!(
                                li.contains(lf) && ri.contains(rf),
                                "{} at {x:?}",
                                form.label
                            );
                        }
                    }
                }
            }
        }
    }

    /// The declared vertex variables are what the prover needs: rhs − lhs concave in each of them
    /// separately (multi-affine forms, and minima of multi-affine margins for two-sided claims),
    /// so its least value over a box is at a vertex. Along each, at random points, the value at
    /// ¼, ½, ¾ of the way is ≥ the chord (f64); for the one-sided forms it equals it (affine).
    #[test]
    fn declared_vertex_variables_are_concave() {
        let an = thesis_analysis();
        let c = Consts::from_analysis(&an);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for cl in certified_claims() {
            for form in [cl.form, cl.weakened] {
                for b in (form.region)(&c) {
                    for _ in 0..20 {
                        let x: Vec<f64> = b
                            .iter()
                            .map(|&(lo, hi)| lo + (hi - lo) * rng.random::<f64>())
                            .collect();
                        for &i in form.affine {
                            let at = |t: f64| {
                                let mut y = x.clone();
                                y[i] = t;
                                let (l, r) = (form.sides_f64)(&c, &y);
                                r - l
                            };
                            let (lo, hi) = b[i];
                            for f in [0.25, 0.5, 0.75] {
                                let v = at(lo + f * (hi - lo));
                                let chord = (1.0 - f) * at(lo) + f * at(hi);
                                assert!(
                                    v >= chord - 1e-12 * (1.0 + v.abs()),
                                    "{} variable {i}",
                                    form.label
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    /// The generic W matrices agree with `quantities` (conformance of the second transcription).
    #[test]
    fn generic_w_matrices_match_quantities() {
        let an = thesis_analysis();
        let c = Consts::from_analysis(&an);
        let (c1, c2) = (0.2, 0.2);
        let (w1, wt, w2) = w_matrices::<f64>(&c, c1, c2);
        let (a1, at, a2) = (
            an.w1(c1),
            an.w_tilde(c1, c2),
            an.w2(c2, crate::W2Variant::Printed),
        );
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * (1.0 + y.abs());
        assert!(close(w1[0], a1[(0, 0)]) && close(w1[1], a1[(0, 1)]) && close(w1[2], a1[(1, 1)]));
        assert!(
            close(wt[0], at[(0, 0)])
                && close(wt[1], at[(0, 1)])
                && close(wt[2], at[(1, 0)])
                && close(wt[3], at[(1, 1)])
        );
        assert!(close(w2[0], a2[(0, 0)]) && close(w2[1], a2[(0, 1)]) && close(w2[2], a2[(1, 1)]));
    }
}
