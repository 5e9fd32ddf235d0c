//! (6.23), (6.24), (6.44), (6.48), (6.54), (6.57): the Cauchy–Schwarz and triangle steps and the
//! quadratic sandwiches of V1, V2, V that rest on them, in scalar form, each proved in a
//! *factored* form.
//!
//! Every one of these bounds is tight: the margin rhs − lhs is exactly 0 on a whole face of the
//! region (e_p ∥ −v, e_R ∥ ω, j = λ_min(J), Ψ = ½‖e_R‖² …). An interval enclosure of the margin
//! written as a difference carries the same rounding and dependency width on both sides and never
//! reaches 0 there, so such a claim is proved as 0 ≤ m(x) with m written as a sum of products of
//! factors that are non-negative on the region — inari's product of non-negative intervals has a
//! lower end ≥ 0, its square of any interval too. Each factored m is the printed rhs − lhs by an
//! algebraic identity, derived in the doc comment, checked exactly in rational arithmetic on a
//! tensor grid of degree + 1 nodes per variable (`identities`, a polynomial identity argument), and
//! tested at random points (f64) and by the printed form's interval evaluation at point boxes
//! (`tests`). The weakened copies (negative
//! controls) stay in the printed difference form and must be refuted.
//!
//! Reductions (sound for proofs): j = ωᵀJω/‖ω‖² ∈ [λ_min(J), λ_max(J)] (Rayleigh, (6.47)) is
//! written j = λ_min + u(λ_max − λ_min), u ∈ [0, 1], so j − λ_min = uΔ and λ_max − j = (1 − u)Δ with
//! Δ = λ_max − λ_min ≥ 0 — the factored margins use only Δ ≥ 0, never the values of λ_min, λ_max;
//! Ψ = φ‖e_R‖² with φ = 1/(1 + √(1 − ‖e_R‖²)) ∈ [½, 1/(2 − ψ)] ((C.6) ‖e_R‖² = Ψ(2 − Ψ), Ψ ≤ ψ
//! (6.50)) is written φ = ½ + t q, q = 1/(2 − ψ) − ½ = ψ/(2(2 − ψ)), t ∈ [0, 1];
//! e_pᵀv = s1‖e_p‖‖v‖, e_Rᵀω = s2‖e_R‖‖ω‖ with s1, s2 ∈ [−1, 1] (Cauchy–Schwarz, proved here in
//! vector form as (6.48)).

use inari::Interval;

use super::claims::{CertifiedClaim, faces, multiplier_ranges};
use super::prover::{Consts, PRINTED, Relation, ScalarForm, WEAKENED};
use super::scalar::{Sc, point};

/// q = 1/(2 − ψ) − ½ = ψ/(2(2 − ψ)) ≥ 0, written so that its enclosure has a non-negative lower end.
pub(super) fn q_phi<T: Sc>(c: &Consts) -> T {
    let p = T::cst(c.psi);
    p / (T::cst(2.0) * (T::cst(2.0) - p))
}

/// Δ = λ_max(J) − λ_min(J) ≥ 0.
pub(super) fn delta_j<T: Sc>(c: &Consts) -> T {
    T::cst(c.j_max) - T::cst(c.j_min)
}

/// The true t of a point with ‖e_R‖ = er: φ = 1/(1 + √(1 − er²)), t = (φ − ½)/q.
fn t_of(c: &Consts, er: Interval) -> Interval {
    let one = point(1.0);
    let phi = one / (one + (one - er.sqr()).sqrt());
    (phi - point(0.5)) / q_phi::<Interval>(c)
}

/// Scale factor ≤ 1 taking the listed (index, limit) coordinates to at most 0.99 of their limits.
fn scale_into(x: &[f64], lim: &[(usize, f64)]) -> f64 {
    lim.iter()
        .map(|&(i, m)| if x[i] > 0.0 { 0.99 * m / x[i] } else { 1.0 })
        .fold(1.0f64, f64::min)
}

fn er_max_f64(c: &Consts) -> f64 {
    (c.psi * (2.0 - c.psi)).sqrt()
}

// ---------------------------------------------------------------------------------------------
// (6.57) and its halves (6.44), (6.54) in the reduced variables.

const V_NAMES: &[&str] = &[
    "|e_p|", "|v|", "|e_R|", "|omega|", "c1", "c2", "s1", "s2", "u", "t",
];
const V_AFFINE: &[usize] = &[6, 7, 8, 9];

fn v_region(c: &Consts) -> Vec<Vec<(f64, f64)>> {
    let [c1, c2] = multiplier_ranges(c);
    faces(&[c1, c2, (-1.0, 1.0), (-1.0, 1.0), (0.0, 1.0), (0.0, 1.0)])
}

/// (6.15)–(6.17) in the reduced variables (j = λ_min + uΔ, Ψ = (½ + tq)‖e_R‖²).
fn v_reduced<T: Sc>(c: &Consts, x: &[T]) -> T {
    let (ep, v, er, w) = (x[0], x[1], x[2], x[3]);
    let (c1, c2, s1, s2, u, t) = (x[4], x[5], x[6], x[7], x[8], x[9]);
    let h = T::cst(0.5);
    let j = T::cst(c.j_min) + u * delta_j::<T>(c);
    let phi = h + t * q_phi::<T>(c);
    h * T::cst(c.kp) * ep.sqr()
        + h * T::cst(c.m) * v.sqr()
        + c1 * s1 * ep * v
        + h * j * w.sqr()
        + T::cst(c.kr) * phi * er.sqr()
        + c2 * s2 * er * w
}

/// The printed sides of (6.57): (½z1ᵀM11z1 + ½z2ᵀM21z2, V, ½z1ᵀM12z1 + ½z2ᵀM22z2); `half1`
/// is the factor on z1ᵀM11z1 (½ as printed, 1 in the weakened control).
pub(super) fn v657_printed<T: Sc>(c: &Consts, x: &[T], half1: f64) -> (T, T, T) {
    let (ep, v, er, w, c1, c2) = (x[0], x[1], x[2], x[3], x[4], x[5]);
    let (h, two) = (T::cst(0.5), T::cst(2.0));
    let (kp, m, kr) = (T::cst(c.kp), T::cst(c.m), T::cst(c.kr));
    let m11 = kp * ep.sqr() - two * c1 * ep * v + m * v.sqr();
    let m21 = kr * er.sqr() - two * c2 * er * w + T::cst(c.j_min) * w.sqr();
    let m12 = kp * ep.sqr() + two * c1 * ep * v + m * v.sqr();
    let m22 =
        two * kr / (two - T::cst(c.psi)) * er.sqr() + two * c2 * er * w + T::cst(c.j_max) * w.sqr();
    (
        T::cst(half1) * m11 + h * m21,
        v_reduced(c, x),
        h * m12 + h * m22,
    )
}

/// (6.57), both sides, factored. Expanding (6.15)–(6.17) in the reduced variables (the ½k_p‖e_p‖²,
/// ½m‖v‖² terms cancel on both sides, and so do λ_min‖ω‖², λ_max‖ω‖² against j‖ω‖²):
/// V − lhs = c1(1 + s1)‖e_p‖‖v‖ + ½uΔ‖ω‖² + k_R t q‖e_R‖² + c2(1 + s2)‖e_R‖‖ω‖,
/// rhs − V = c1(1 − s1)‖e_p‖‖v‖ + ½(1 − u)Δ‖ω‖² + k_R(1 − t)q‖e_R‖² + c2(1 − s2)‖e_R‖‖ω‖
/// (k_R/(2 − ψ) − k_Rφ = k_R(1 − t)q). Returns the two margins.
pub(super) fn v657_margins<T: Sc>(c: &Consts, x: &[T]) -> (T, T) {
    let (ep, v, er, w, c1, c2) = (x[0], x[1], x[2], x[3], x[4], x[5]);
    let (s1, s2, u, t) = (x[6], x[7], x[8], x[9]);
    let (one, h) = (T::cst(1.0), T::cst(0.5));
    let (d, q, kr) = (delta_j::<T>(c), q_phi::<T>(c), T::cst(c.kr));
    let lower = c1 * (one + s1) * ep * v
        + h * u * d * w.sqr()
        + kr * t * q * er.sqr()
        + c2 * (one + s2) * er * w;
    let upper = c1 * (one - s1) * ep * v
        + h * (one - u) * d * w.sqr()
        + kr * (one - t) * q * er.sqr()
        + c2 * (one - s2) * er * w;
    (lower, upper)
}

/// (6.57) as one claim: 0 ≤ min(V − lhs, rhs − V), factored (weakened: the printed form with the ½
/// dropped on z1ᵀM11z1).
fn v657<T: Sc, const WEAK: bool>(c: &Consts, x: &[T]) -> (T, T) {
    if WEAK {
        let (lo, v, hi) = v657_printed(c, x, 1.0);
        return (T::cst(0.0), (v - lo).min(hi - v));
    }
    let (l, u) = v657_margins(c, x);
    (T::cst(0.0), l.min(u))
}

/// A counterexample of a relaxed V form made realisable: z scaled into 𝒟 (‖e_p‖ ≤ e_p^max,
/// ‖e_R‖ ≤ e_R^max, ‖ω‖ ≤ ω^max; V and the bounds are homogeneous of degree 2 in z at fixed φ), then
/// t set to the enclosure of its true value at the scaled ‖e_R‖.
fn realize_v(c: &Consts, x: &[f64]) -> Vec<Interval> {
    let s = scale_into(x, &[(0, c.ep_max), (2, er_max_f64(c)), (3, c.omega_max)]);
    let mut y: Vec<Interval> = x.iter().map(|&v| point(v)).collect();
    for (i, yi) in y.iter_mut().enumerate().take(4) {
        *yi = point(x[i] * s);
    }
    y[9] = t_of(c, y[2]);
    y
}

/// (6.44): V1 in vector form, e_p = a, v = b ∈ ℝ³, c1: the margins V1 − ½z1ᵀM11z1 =
/// c1(‖a‖‖b‖ + aᵀb) and ½z1ᵀM12z1 − V1 = c1(‖a‖‖b‖ − aᵀb) (the k_p, m terms cancel), factored
/// by ‖a‖‖b‖ ∓ aᵀb = ½‖a‖‖b‖‖a/‖a‖ ∓ b/‖b‖‖² (expand the square: ‖â‖ = ‖b̂‖ = 1). Both margins are
/// of degree 1 in a and in b separately, so the claim holds on ℝ³ × ℝ³ iff it holds with a and b on
/// the surface of the cube [−1, 1]³ (a = 0 or b = 0: 0 ≤ 0), where ‖a‖, ‖b‖ ≥ 1 and the divisions
/// are safe; and of degree 1 in c1, so c1 ∈ [0, 1] covers every c1 ≥ 0 ((6.8) has c1 > 0).
pub(super) fn cs_margins<T: Sc>(x: &[T]) -> (T, T) {
    let (a, b) = ([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
    let na = (a[0].sqr() + a[1].sqr() + a[2].sqr()).sqrt();
    let nb = (b[0].sqr() + b[1].sqr() + b[2].sqr()).sqrt();
    let (mut plus, mut minus) = (T::cst(0.0), T::cst(0.0));
    for i in 0..3 {
        plus = plus + (a[i] / na + b[i] / nb).sqr();
        minus = minus + (a[i] / na - b[i] / nb).sqr();
    }
    let h = T::cst(0.5) * na * nb;
    // (‖a‖‖b‖ + aᵀb, ‖a‖‖b‖ − aᵀb)
    (h * plus, h * minus)
}

/// The printed (6.44): (½z1ᵀM11z1, V1, ½z1ᵀM12z1), `half1` on the lower side.
pub(super) fn v1_printed<T: Sc>(c: &Consts, x: &[T], half1: f64) -> (T, T, T) {
    let (a, b, c1) = ([x[0], x[1], x[2]], [x[3], x[4], x[5]], x[6]);
    let na = (a[0].sqr() + a[1].sqr() + a[2].sqr()).sqrt();
    let nb = (b[0].sqr() + b[1].sqr() + b[2].sqr()).sqrt();
    let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (h, two) = (T::cst(0.5), T::cst(2.0));
    let (kp, m) = (T::cst(c.kp), T::cst(c.m));
    let sq = kp * na.sqr() + m * nb.sqr();
    let v1 = h * sq + c1 * dot;
    (
        T::cst(half1) * (sq - two * c1 * na * nb),
        v1,
        h * (sq + two * c1 * na * nb),
    )
}

fn v1<T: Sc, const WEAK: bool>(c: &Consts, x: &[T]) -> (T, T) {
    if WEAK {
        let (lo, v, hi) = v1_printed(c, x, 1.0);
        return (T::cst(0.0), (v - lo).min(hi - v));
    }
    let (p, m) = cs_margins(x);
    (T::cst(0.0), (x[6] * p).min(x[6] * m))
}

/// The 36 boxes {a on a face of [−1, 1]³} × {b on a face of [−1, 1]³}, then `extra`.
fn cube_faces_squared(extra: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let face = |k: usize| -> Vec<(f64, f64)> {
        let (axis, side) = (k / 2, if k.is_multiple_of(2) { -1.0 } else { 1.0 });
        (0..3)
            .map(|i| if i == axis { (side, side) } else { (-1.0, 1.0) })
            .collect()
    };
    let mut out = Vec::new();
    for ka in 0..6 {
        for kb in 0..6 {
            let mut b = face(ka);
            b.extend(face(kb));
            b.extend_from_slice(extra);
            out.push(b);
        }
    }
    out
}

fn cs_region(_c: &Consts) -> Vec<Vec<(f64, f64)>> {
    cube_faces_squared(&[(0.0, 1.0)])
}

fn realize_v1(c: &Consts, x: &[f64]) -> Vec<Interval> {
    // e_p within e_p^max; v is free in 𝒟 (6.12), scaled jointly with e_p (degree 2).
    let na = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
    let s = (0.99 * c.ep_max / na).min(1.0);
    x.iter()
        .enumerate()
        .map(|(i, &v)| point(if i < 6 { v * s } else { v }))
        .collect()
}

/// A counterexample of the (6.48) control made realisable: e_R scaled into ‖e_R‖ ≤ 0.99 e_R^max, ω
/// into ‖ω‖ ≤ 0.99 ω^max (the form is of degree 1 in each separately, so the sign is kept).
fn realize_648(c: &Consts, x: &[f64]) -> Vec<Interval> {
    let na = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
    let nb = (x[3] * x[3] + x[4] * x[4] + x[5] * x[5]).sqrt();
    let sa = (0.99 * er_max_f64(c) / na).min(1.0);
    let sb = (0.99 * c.omega_max / nb).min(1.0);
    x.iter()
        .enumerate()
        .map(|(i, &v)| {
            point(if i < 3 {
                v * sa
            } else if i < 6 {
                v * sb
            } else {
                v
            })
        })
        .collect()
}

/// (6.48): −c2‖e_R‖‖ω‖ ≤ c2 e_Rᵀω ≤ c2‖e_R‖‖ω‖, e_R = a, ω = b ∈ ℝ³: the margins c2(‖a‖‖b‖ ± aᵀb),
/// factored as in (6.44) (weakened: the bounds halved, printed form).
fn cs648<T: Sc, const WEAK: bool>(_c: &Consts, x: &[T]) -> (T, T) {
    let c2 = x[6];
    if WEAK {
        let (a, b) = ([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
        let na = (a[0].sqr() + a[1].sqr() + a[2].sqr()).sqrt();
        let nb = (b[0].sqr() + b[1].sqr() + b[2].sqr()).sqrt();
        let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let bound = T::cst(0.5) * c2 * na * nb;
        return (T::cst(0.0), (c2 * dot + bound).min(bound - c2 * dot));
    }
    let (p, m) = cs_margins(x);
    (T::cst(0.0), (c2 * p).min(c2 * m))
}

/// (6.23): −c1(k_v/m)e_pᵀv ≤ c1(k_v/m)‖e_p‖‖v‖, e_p = a, v = b: margin c1(k_v/m)(‖a‖‖b‖ + aᵀb),
/// factored as in (6.44) (weakened: the rhs halved, printed form).
fn cs623<T: Sc, const WEAK: bool>(c: &Consts, x: &[T]) -> (T, T) {
    let k = x[6] * T::cst(c.kv) / T::cst(c.m);
    if WEAK {
        let (a, b) = ([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
        let na = (a[0].sqr() + a[1].sqr() + a[2].sqr()).sqrt();
        let nb = (b[0].sqr() + b[1].sqr() + b[2].sqr()).sqrt();
        let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        return (-(k * dot), T::cst(0.5) * k * na * nb);
    }
    let (p, _) = cs_margins(x);
    (T::cst(0.0), k * p)
}

/// (6.24): ‖αe_p + v‖ ≤ α‖e_p‖ + ‖v‖, α = c1/m ≥ 0. Both sides are ≥ 0, so it is equivalent to
/// rhs² − lhs² ≥ 0, and rhs² − lhs² = 2α(‖a‖‖b‖ − aᵀb) = α‖a‖‖b‖‖a/‖a‖ − b/‖b‖‖² (expand both
/// squares; the α²‖a‖² and ‖b‖² terms cancel): of degree 1 in a, in b and in α, so a, b on the
/// cube's surface and α ∈ [0, 1] cover every e_p, v and c1 ≥ 0 (weakened: the ‖v‖ term dropped,
/// printed form).
fn cs624<T: Sc, const WEAK: bool>(_c: &Consts, x: &[T]) -> (T, T) {
    let al = x[6];
    if WEAK {
        let (a, b) = ([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
        let na = (a[0].sqr() + a[1].sqr() + a[2].sqr()).sqrt();
        let sum = [al * a[0] + b[0], al * a[1] + b[1], al * a[2] + b[2]];
        let ns = (sum[0].sqr() + sum[1].sqr() + sum[2].sqr()).sqrt();
        return (ns, al * na);
    }
    let (_, m) = cs_margins(x);
    (T::cst(0.0), T::cst(2.0) * al * m)
}

const V2_NAMES: &[&str] = &["|e_R|", "|omega|", "c2", "s2", "u", "t"];
const V2_AFFINE: &[usize] = &[3, 4, 5];

/// The two faces {max(‖e_R‖, ‖ω‖) = 1} (both sides homogeneous of degree 2 in z2 at fixed φ).
fn v2_region(c: &Consts) -> Vec<Vec<(f64, f64)>> {
    let [_, c2] = multiplier_ranges(c);
    let rest = [c2, (-1.0, 1.0), (0.0, 1.0), (0.0, 1.0)];
    [[(1.0, 1.0), (0.0, 1.0)], [(0.0, 1.0), (1.0, 1.0)]]
        .iter()
        .map(|z| z.iter().chain(rest.iter()).copied().collect())
        .collect()
}

/// (6.54) through (6.57) with z1 = 0 (V1 = 0): the variables of V2 placed into V's.
pub(super) fn v2_as_v<T: Sc>(x: &[T]) -> [T; 10] {
    let z = T::cst(0.0);
    [z, z, x[0], x[1], z, x[2], z, x[3], x[4], x[5]]
}

/// (6.54): ½z2ᵀM21z2 ≤ V2 ≤ ½z2ᵀM22z2, factored (the z2 half of (6.57)'s margins); weakened:
/// M22[0,0] = 2k_R/(2 − ψ) replaced by k_R (Ψ ≤ ½‖e_R‖², the wrong direction of (6.49)), printed.
fn v2<T: Sc, const WEAK: bool>(c: &Consts, x: &[T]) -> (T, T) {
    let y = v2_as_v(x);
    if WEAK {
        let (lo, v, _) = v657_printed(c, &y, 0.5);
        let (er, w, c2) = (x[0], x[1], x[2]);
        let h = T::cst(0.5);
        let hi = h * T::cst(c.kr) * er.sqr() + c2 * er * w + h * T::cst(c.j_max) * w.sqr();
        return (T::cst(0.0), (v - lo).min(hi - v));
    }
    let (l, u) = v657_margins(c, &y);
    (T::cst(0.0), l.min(u))
}

fn realize_v2(c: &Consts, x: &[f64]) -> Vec<Interval> {
    let s = scale_into(x, &[(0, er_max_f64(c)), (1, c.omega_max)]);
    let mut y: Vec<Interval> = x.iter().map(|&v| point(v)).collect();
    y[0] = point(x[0] * s);
    y[1] = point(x[1] * s);
    y[5] = t_of(c, y[0]);
    y
}

const CS_NAMES_EP: &[&str] = &["e_p1", "e_p2", "e_p3", "v1", "v2", "v3", "c1"];
const CS_NAMES_ALPHA: &[&str] = &["e_p1", "e_p2", "e_p3", "v1", "v2", "v3", "c1/m"];
const CS_NAMES_ER: &[&str] = &["e_R1", "e_R2", "e_R3", "w1", "w2", "w3", "c2"];

macro_rules! pair {
    ($label:expr, $statement:expr, $weak_statement:expr, $weakening:expr, $names:expr,
     $affine:expr, $region:expr, $f:ident, $realize:expr) => {
        CertifiedClaim {
            form: ScalarForm {
                label: $label,
                statement: $statement,
                names: $names,
                relation: Relation::AtMost,
                affine: $affine,
                realize: Some($realize),
                region: $region,
                sides_f64: $f::<f64, PRINTED>,
                sides_iv: $f::<Interval, PRINTED>,
            },
            weakened: ScalarForm {
                label: $label,
                statement: $weak_statement,
                names: $names,
                relation: Relation::AtMost,
                affine: $affine,
                realize: Some($realize),
                region: $region,
                sides_f64: $f::<f64, WEAKENED>,
                sides_iv: $f::<Interval, WEAKENED>,
            },
            weakening: $weakening,
        }
    };
}

/// The sandwich claims, in thesis order.
pub fn sandwich_claims() -> Vec<CertifiedClaim> {
    vec![
        pair!(
            "(6.23)",
            "-c1 (kv/m) e_p'v <= c1 (kv/m)|e_p||v| for all e_p, v in R^3 and c1 >= 0, proved as 0 <= c1 (kv/m)(|a||b| + a'b), |a||b| + a'b = 1/2 |a||b| |a/|a| + b/|b||^2 (a = e_p, b = v); degree 1 in a, in b and in c1: a, b on the surface of the cube [-1, 1]^3, c1 in [0, 1].",
            "weakened: -c1 (kv/m) e_p'v <= c1 (kv/m)|e_p||v|/2 (printed form)",
            "rhs halved",
            CS_NAMES_EP,
            &[6],
            cs_region,
            cs623,
            realize_v1
        ),
        pair!(
            "(6.24)",
            "|(c1/m) e_p + v| <= (c1/m)|e_p| + |v| for all e_p, v in R^3 and c1 >= 0: both sides >= 0, proved as 0 <= rhs^2 - lhs^2 = 2 (c1/m)(|a||b| - a'b) = (c1/m)|a||b| |a/|a| - b/|b||^2 (a = e_p, b = v); degree 1 in a, in b and in c1/m: a, b on the surface of the cube [-1, 1]^3, c1/m in [0, 1].",
            "weakened: |(c1/m) e_p + v| <= (c1/m)|e_p| (printed form)",
            "|v| term dropped",
            CS_NAMES_ALPHA,
            &[6],
            cs_region,
            cs624,
            realize_v1
        ),
        pair!(
            "(6.44)",
            "1/2 z1'M11 z1 <= V1 <= 1/2 z1'M12 z1 for all e_p, v in R^3 and c1 >= 0, proved as 0 <= min(V1 - lhs, rhs - V1) with V1 - lhs = c1 (|a||b| + a'b), rhs - V1 = c1 (|a||b| - a'b), |a||b| -+ a'b = 1/2 |a||b| |a/|a| -+ b/|b||^2 (a = e_p, b = v); degree 1 in a, in b and in c1: a, b on the surface of the cube [-1, 1]^3, c1 in [0, 1].",
            "weakened: z1'M11 z1 <= V1 <= 1/2 z1'M12 z1 (printed form)",
            "1/2 dropped on the lower side",
            CS_NAMES_EP,
            &[6],
            cs_region,
            v1,
            realize_v1
        ),
        pair!(
            "(6.48)",
            "-c2 |e_R||omega| <= c2 e_R'omega <= c2 |e_R||omega| for all e_R, omega in R^3 and c2 >= 0, proved as 0 <= c2 min(|a||b| + a'b, |a||b| - a'b) with |a||b| -+ a'b = 1/2 |a||b| |a/|a| -+ b/|b||^2; degree 1 in a, in b and in c2: a, b on the surface of the cube [-1, 1]^3, c2 in [0, 1].",
            "weakened: -c2|e_R||omega|/2 <= c2 e_R'omega <= c2|e_R||omega|/2 (printed form)",
            "bounds halved",
            CS_NAMES_ER,
            &[6],
            cs_region,
            cs648,
            realize_648
        ),
        pair!(
            "(6.54)",
            "1/2 z2'M21 z2 <= V2 <= 1/2 z2'M22 z2 under (6.50), proved as 0 <= min(V2 - lhs, rhs - V2) with V2 - lhs = c2 (1 + s2)|e_R||omega| + 1/2 u D |omega|^2 + kR t q |e_R|^2 and rhs - V2 = c2 (1 - s2)|e_R||omega| + 1/2 (1 - u) D |omega|^2 + kR (1 - t) q |e_R|^2 (j = lmin(J) + u D, D = lmax(J) - lmin(J), Psi = (1/2 + t q)|e_R|^2, q = psi/(2(2 - psi)), s2 = cos(e_R, omega)); homogeneous of degree 2 in z2: the faces max(|e_R|, |omega|) = 1; c2 in [0, sqrt(lmin(J) kR)].",
            "weakened: V2 <= 1/2 z2'M22 z2 with M22[0,0] = kR (printed form)",
            "M22[0,0] = 2kR/(2 - psi) replaced by kR",
            V2_NAMES,
            V2_AFFINE,
            v2_region,
            v2,
            realize_v2
        ),
        pair!(
            "(6.57)",
            "1/2 z1'M11 z1 + 1/2 z2'M21 z2 <= V <= 1/2 z1'M12 z1 + 1/2 z2'M22 z2 under (6.50), proved as 0 <= min(V - lhs, rhs - V) with V - lhs = c1 (1 + s1)|e_p||v| + 1/2 u D |omega|^2 + kR t q |e_R|^2 + c2 (1 + s2)|e_R||omega| and rhs - V = c1 (1 - s1)|e_p||v| + 1/2 (1 - u) D |omega|^2 + kR (1 - t) q |e_R|^2 + c2 (1 - s2)|e_R||omega| (j = lmin(J) + u D, D = lmax(J) - lmin(J), Psi = (1/2 + t q)|e_R|^2, q = psi/(2(2 - psi))); tight on both sides.",
            "weakened: z1'M11 z1 + 1/2 z2'M21 z2 <= V <= rhs (printed form)",
            "1/2 dropped on the z1 lower term",
            V_NAMES,
            V_AFFINE,
            v_region,
            v657,
            realize_v
        ),
    ]
}

/// The reduction behind the reduced-variable forms (6.54), (6.57).
pub const REDUCED_UT: &str = " Reduced: s1 = cos(e_p, v), s2 = cos(e_R, omega) in [-1, 1] (Cauchy-Schwarz, (6.48) proved in vector form); j = omega'J omega/|omega|^2 = lmin(J) + u (lmax(J) - lmin(J)), u in [0, 1] (Rayleigh, (6.47)); Psi = phi |e_R|^2, phi = 1/(1 + sqrt(1 - |e_R|^2)) = 1/2 + t q, t in [0, 1] ((C.6) |e_R|^2 = Psi(2 - Psi) and (6.50) Psi <= psi); homogeneous of degree 2 in (z1, z2), proved on the faces max z_i = 1; c1 in [0, sqrt(m kp)] (E.1), c2 in [0, sqrt(lmin(J) kR)] (E.3), which contain (6.8)-(6.10). The factored margins use only lmax(J) - lmin(J) >= 0, not the eigenvalues' values.";

#[cfg(test)]
mod tests {
    use super::super::prover::{Budget, prove};
    use super::super::scalar::span;
    use super::*;
    use crate::test_support::{full_state_v, thesis_analysis};
    use nalgebra::Vector3;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn budget() -> Budget {
        Budget {
            max_boxes: 60_000,
            max_depth: 40,
        }
    }

    /// The printed (6.44)'s middle term is V1 (6.16) itself: ½(k_p‖e_p‖² + m‖v‖²) + c1 e_pᵀv, and
    /// its outer terms are `half1`·z1ᵀM11z1 (½z1ᵀM11z1 as printed) and ½z1ᵀM12z1 at z1 = (‖e_p‖, ‖v‖).
    #[test]
    fn v1_printed_is_v1_between_its_quadratic_forms() {
        let c = Consts::from_analysis(&thesis_analysis());
        let x = [0.3, -0.2, 0.5, 0.1, 0.4, -0.6, 0.2];
        let (ep, v, c1) = (
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
            x[6],
        );
        let (lo, mid, hi) = v1_printed::<f64>(&c, &x, 0.5);
        let want = 0.5 * (c.kp * ep.norm_squared() + c.m * v.norm_squared()) + c1 * ep.dot(&v);
        assert!((mid - want).abs() < 1e-14, "{mid} vs {want}");
        let (a, b) = (ep.norm(), v.norm());
        let q = |s: f64| 0.5 * (c.kp * a * a + s * 2.0 * c1 * a * b + c.m * b * b);
        assert!((lo - q(-1.0)).abs() < 1e-14 && (hi - q(1.0)).abs() < 1e-14);
        // The form the prover proves for (6.44) is that sandwich's slack, min(V1 − lower, upper − V1),
        // in its Cauchy–Schwarz form c1 (‖e_p‖‖v‖ ± e_pᵀv).
        let (_, slack) = v1::<f64, false>(&c, &x);
        assert!((slack - (mid - lo).min(hi - mid)).abs() < 1e-14, "{slack}");
    }

    fn random_point(rng: &mut ChaCha8Rng, b: &[(f64, f64)]) -> Vec<f64> {
        b.iter()
            .map(|&(lo, hi)| rng.random_range(lo..=hi))
            .collect()
    }

    fn norm3(v: &[f64]) -> f64 {
        (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
    }

    fn mids(y: &[Interval]) -> Vec<f64> {
        y.iter().map(|v| v.mid()).collect()
    }

    /// A refutation must be realisable: each realize map takes points far outside 𝒟 to points of 𝒟,
    /// scaled to 0.99 of the limit that binds (and leaves a point inside 𝒟 unchanged).
    #[test]
    fn counterexamples_are_scaled_into_the_domain_to_0_99_of_the_binding_limit() {
        let c = Consts::from_analysis(&thesis_analysis());
        let er_max = er_max_f64(&c);
        let mut rng = ChaCha8Rng::seed_from_u64(648);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        // Every coordinate beyond 10× the largest limit: each limit binds.
        let far = 10.0 * c.ep_max.max(er_max).max(c.omega_max);
        for _ in 0..50 {
            let x: Vec<f64> = (0..7)
                .map(|i| {
                    let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                    if i < 6 {
                        sign * far * rng.random_range(1.0..3.0)
                    } else {
                        0.5
                    }
                })
                .collect();
            // (6.23), (6.24): e_p within e_p^max, v scaled with it.
            let y = mids(&realize_v1(&c, &x));
            let s = norm3(&y[0..3]) / norm3(&x[0..3]);
            assert!(close(norm3(&y[0..3]), 0.99 * c.ep_max), "{y:?}");
            assert!(close(norm3(&y[3..6]), s * norm3(&x[3..6])), "{y:?}");
            // (6.48): e_R and ω each into their own limit.
            let y = mids(&realize_648(&c, &x));
            assert!(close(norm3(&y[0..3]), 0.99 * er_max), "{y:?}");
            assert!(close(norm3(&y[3..6]), 0.99 * c.omega_max), "{y:?}");
            // (6.54): (‖e_R‖, ‖ω‖) jointly, the binding one at 0.99 of its limit.
            let z = [x[0].abs(), x[3].abs(), 0.5, 0.0, 0.5, 0.5];
            let y = mids(&realize_v2(&c, &z));
            let r = (y[0] / er_max).max(y[1] / c.omega_max);
            assert!(close(r, 0.99) && close(y[0] / y[1], z[0] / z[1]), "{y:?}");
        }
        // Inside 𝒟 already: unchanged.
        let x = [0.1 * c.ep_max, 0.0, 0.0, 0.3, 0.2, 0.1, 0.5];
        assert_eq!(mids(&realize_v1(&c, &x)), x.to_vec());
    }

    /// (6.57)'s realize map: the four norms (‖e_p‖, ‖v‖, ‖e_R‖, ‖ω‖) scaled by one factor until the
    /// binding limit of 𝒟 is at 0.99, the other coordinates kept, and t set to its true value
    /// (φ − ½)/q at the scaled ‖e_R‖ (φ = 1/(1 + √(1 − ‖e_R‖²)), q = ψ/(2(2 − ψ))).
    #[test]
    fn the_657_counterexample_is_scaled_into_the_domain() {
        let c = Consts::from_analysis(&thesis_analysis());
        let lims = [c.ep_max, f64::INFINITY, er_max_f64(&c), c.omega_max];
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        let q = c.psi / (2.0 * (2.0 - c.psi));
        for (k, big) in [(0usize, 7.0), (2, 3.0), (3, 50.0)] {
            let mut x = vec![0.0, 0.5, 0.0, 0.0, 0.3, 0.2, 0.1, -0.4, 0.6, 0.9];
            for i in [0, 2, 3] {
                x[i] = if i == k { big } else { 0.01 } * lims[i];
            }
            let y = mids(&realize_v(&c, &x));
            let s = y[0] / x[0];
            assert!(s < 1.0 && close(y[k], 0.99 * lims[k]), "{k}: {y:?}");
            assert!((0..4).all(|i| close(y[i], s * x[i])), "{k}: {y:?}");
            assert_eq!(y[4..9], x[4..9]);
            let phi = 1.0 / (1.0 + (1.0 - y[2] * y[2]).sqrt());
            assert!((y[9] - (phi - 0.5) / q).abs() < 1e-12, "{k}: {y:?}");
        }
    }

    /// The scale factor is ≤ 1 and set by the positive coordinates only: a zero norm (+0 or −0)
    /// never binds, and one limit exceeded puts that coordinate at 0.99 of its limit.
    #[test]
    fn scale_into_is_set_by_the_positive_coordinates_only() {
        let lim = [(0, 2.0), (1, 3.0), (2, 5.0)];
        assert_eq!(scale_into(&[0.0, -0.0, 1.0], &lim), 1.0);
        assert_eq!(scale_into(&[-0.0, 0.0, 0.0], &lim), 1.0);
        let s = scale_into(&[0.0, -0.0, 10.0], &lim);
        assert!((s * 10.0 - 0.99 * 5.0).abs() < 1e-15, "{s}");
    }

    /// (6.57)'s V region: at any state the reduced variables lie in it — s1 = cos∠(e_p, v) and
    /// s2 = cos∠(e_R, ω) anywhere in [−1, 1] (antiparallel pairs included), u = (j − λ_min(J))/Δ
    /// and t = (φ − ½)/q in [0, 1] — and `v_reduced` there is V1 + V2 of the full state.
    #[test]
    fn the_657_region_holds_every_state_and_v_reduced_is_its_v() {
        let c = Consts::from_analysis(&thesis_analysis());
        let mut rng = ChaCha8Rng::seed_from_u64(70);
        let mut vec3 = || nalgebra::Vector3::<f64>::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let jd = nalgebra::Vector3::new(c.j_min, 0.5 * (c.j_min + c.j_max), c.j_max);
        let q = q_phi::<f64>(&c);
        let region = v_region(&c);
        for k in 0..50 {
            let (ep, v, er, w) = (vec3(), vec3(), 0.3 * vec3(), vec3());
            let (v, w) = match k {
                0 => (-ep, -er),
                1 => (2.0 * ep, 3.0 * er),
                _ => (v, w),
            };
            let (c1, c2) = (0.2, 0.15);
            let phi = 1.0 / (1.0 + (1.0 - er.norm_squared()).sqrt());
            let full = full_state_v(&c, [ep, v, er, w], jd, (c1, c2, phi));
            let (s1, s2) = (full.s1, full.s2);
            let u = (full.j - c.j_min) / (c.j_max - c.j_min);
            let t = (phi - 0.5) / q;
            let x = [
                ep.norm(),
                v.norm(),
                er.norm(),
                w.norm(),
                c1,
                c2,
                s1,
                s2,
                u,
                t,
            ];
            let reduced = v_reduced::<f64>(&c, &x);
            assert!(
                (reduced - full.v).abs() <= 1e-12 * full.v.abs().max(1.0),
                "{k}"
            );
            let tol = 1e-12;
            for b in &region {
                for (i, y) in [(6, s1), (7, s2), (8, u)] {
                    assert!(
                        b[i].0 - tol <= y && y <= b[i].1 + tol,
                        "{k}: {i} {y} ∉ {:?}",
                        b[i]
                    );
                }
                // t ≤ 1 needs Ψ ≤ ψ (6.50); these states have ‖e_R‖ ≤ 0.3·√3.
                assert!(b[9].0 - tol <= t, "{k}: t {t} ∉ {:?}", b[9]);
            }
        }
    }

    /// The 36 (6.44) boxes cover {a on the surface of [−1, 1]³} × {b on it}: each random such pair
    /// lies in one of them, with one coordinate of a and one of b fixed at ±1 per box.
    #[test]
    fn the_cube_face_boxes_cover_both_surfaces() {
        let boxes = cube_faces_squared(&[(0.0, 1.0)]);
        assert_eq!(boxes.len(), 36);
        let mut rng = ChaCha8Rng::seed_from_u64(202);
        let surface = |rng: &mut ChaCha8Rng| {
            let mut p: Vec<f64> = (0..3).map(|_| rng.random_range(-1.0..1.0)).collect();
            p[rng.random_range(0..3)] = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            p
        };
        for _ in 0..200 {
            let mut x = surface(&mut rng);
            x.extend(surface(&mut rng));
            x.push(0.5);
            let inside =
                |b: &Vec<(f64, f64)>| x.iter().zip(b).all(|(v, (lo, hi))| lo <= v && v <= hi);
            assert!(boxes.iter().any(inside), "{x:?}");
        }
        for b in &boxes {
            let fixed = |r: std::ops::Range<usize>| r.filter(|&i| b[i].0 == b[i].1).count();
            assert_eq!((fixed(0..3), fixed(3..6)), (1, 1), "{b:?}");
        }
    }

    /// The Cauchy–Schwarz forms state the printed inequalities: their margins (proved forms) and
    /// their sides (weakened controls) against an independent f64 transcription, at random points.
    #[test]
    fn the_cauchy_schwarz_forms_are_the_printed_inequalities() {
        let c = Consts::from_analysis(&thesis_analysis());
        let mut rng = ChaCha8Rng::seed_from_u64(623);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
        for _ in 0..200 {
            let x: Vec<f64> = (0..7)
                .map(|i| {
                    if i < 6 {
                        rng.random_range(-1.0..1.0)
                    } else {
                        rng.random_range(0.0..1.0)
                    }
                })
                .collect();
            let (a, b, k) = (&x[0..3], &x[3..6], x[6]);
            let (na, nb) = (norm3(a), norm3(b));
            let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            let slack = |(l, r): (f64, f64)| r - l;
            // (6.48): c2(‖a‖‖b‖ − |aᵀb|); control: the bound halved.
            assert!(close(
                slack(cs648::<f64, PRINTED>(&c, &x)),
                k * (na * nb - dot.abs())
            ));
            let half = 0.5 * k * na * nb;
            assert!(close(
                slack(cs648::<f64, WEAKENED>(&c, &x)),
                (half + k * dot).min(half - k * dot)
            ));
            // (6.23): −κ aᵀb ≤ κ‖a‖‖b‖ with κ = c1 k_v/m; control: the rhs halved.
            let kap = k * c.kv / c.m;
            assert!(close(
                slack(cs623::<f64, PRINTED>(&c, &x)),
                kap * (na * nb + dot)
            ));
            let (l, r) = cs623::<f64, WEAKENED>(&c, &x);
            assert!(close(l, -kap * dot) && close(r, 0.5 * kap * na * nb));
            // (6.24): (α‖a‖ + ‖b‖)² − ‖αa + b‖²; control: ‖αa + b‖ ≤ α‖a‖.
            let sum = [k * a[0] + b[0], k * a[1] + b[1], k * a[2] + b[2]];
            let printed = (k * na + nb).powi(2) - norm3(&sum).powi(2);
            assert!(close(slack(cs624::<f64, PRINTED>(&c, &x)), printed));
            let (l, r) = cs624::<f64, WEAKENED>(&c, &x);
            assert!(close(l, norm3(&sum)) && close(r, k * na));
        }
    }

    /// The (6.54) control: V2 ≤ ½k_R‖e_R‖² + c2‖e_R‖‖ω‖ + ½λ_max(J)‖ω‖² (M22[0,0] replaced by k_R),
    /// its upper margin against an independent transcription where it is the smaller one.
    #[test]
    fn the_654_control_is_the_printed_weakening() {
        let c = Consts::from_analysis(&thesis_analysis());
        let mut rng = ChaCha8Rng::seed_from_u64(654);
        let mut seen = 0;
        for b in v2_region(&c) {
            for _ in 0..100 {
                let x = random_point(&mut rng, &b);
                let (lo, v, _) = v657_printed(&c, &v2_as_v(&x), 0.5);
                let (er, w, c2) = (x[0], x[1], x[2]);
                let hi = 0.5 * c.kr * er * er + c2 * er * w + 0.5 * c.j_max * w * w;
                let (_, slack) = v2::<f64, WEAKENED>(&c, &x);
                let want = (v - lo).min(hi - v);
                assert!((slack - want).abs() <= 1e-9 * (1.0 + want.abs()), "{x:?}");
                seen += usize::from(hi - v < v - lo);
            }
        }
        assert!(
            seen > 20,
            "the upper margin was the smaller one at {seen} points only"
        );
    }

    #[test]
    fn every_sandwich_claim_is_proved_and_its_control_refuted() {
        let c = Consts::from_analysis(&thesis_analysis());
        for cl in sandwich_claims() {
            let p = prove(&cl.form, &c, budget());
            assert!(p.proved(), "{}: {:?}", cl.form.label, p.outcome);
            let w = prove(&cl.weakened, &c, budget());
            assert!(w.refuted(), "{}: {:?}", cl.form.label, w.outcome);
        }
    }

    /// The factored margins are the printed rhs − lhs (f64 at random points of the region, and the
    /// printed form's interval evaluation at point boxes meets the factored one).
    #[test]
    fn factored_margins_are_the_printed_ones() {
        let c = Consts::from_analysis(&thesis_analysis());
        let mut rng = ChaCha8Rng::seed_from_u64(657);
        let close = |a: f64, b: f64, s: f64| (a - b).abs() <= 1e-12 * (1.0 + s.abs());
        for b in v_region(&c) {
            for _ in 0..200 {
                let x = random_point(&mut rng, &b);
                let (lo, v, hi) = v657_printed::<f64>(&c, &x, 0.5);
                let (ml, mu) = v657_margins::<f64>(&c, &x);
                assert!(close(v - lo, ml, v) && close(hi - v, mu, v), "{x:?}");
                let xi: Vec<Interval> = x.iter().map(|&t| span(t, t)).collect();
                let (li, vi, hi_i) = v657_printed::<Interval>(&c, &xi, 0.5);
                let (mli, mui) = v657_margins::<Interval>(&c, &xi);
                assert!(!(vi - li).intersection(mli).is_empty());
                assert!(!(hi_i - vi).intersection(mui).is_empty());
            }
        }
        for b in cs_region(&c) {
            for _ in 0..20 {
                let x = random_point(&mut rng, &b);
                let (lo, v, hi) = v1_printed::<f64>(&c, &x, 0.5);
                let (p, m) = cs_margins::<f64>(&x);
                assert!(
                    close(v - lo, x[6] * p, v) && close(hi - v, x[6] * m, v),
                    "{x:?}"
                );
            }
        }
    }

    /// The reduction's parametrisation: φ = ½ + tq covers [½, 1/(2 − ψ)] exactly at t = 0, 1, and
    /// the true t of a realisable ‖e_R‖ ≤ e_R^max lies in [0, 1].
    #[test]
    fn the_phi_parametrisation_spans_its_range() {
        let c = Consts::from_analysis(&thesis_analysis());
        let top = 0.5 + q_phi::<f64>(&c);
        assert!((top - 1.0 / (2.0 - c.psi)).abs() < 1e-15);
        for k in 0..=10 {
            let er = point(er_max_f64(&c) * k as f64 / 10.0);
            let t = t_of(&c, er);
            assert!(t.inf() >= -1e-9 && t.sup() <= 1.0 + 1e-9, "{t:?}");
        }
    }
}
