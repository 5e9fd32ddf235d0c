//! (6.23), (6.24), (6.44), (6.48), (6.49), (6.51)–(6.54), (6.57), Sec 6.5 vdot-bound: the
//! algebraic identities m = rhs − lhs behind the factored margins, checked **exactly**.
//!
//! The prover proves 0 ≤ m(x) for a factored m; the claim is rhs − lhs ≥ 0, so the verdict rests
//! on m ≡ rhs − lhs. Here both are evaluated, through the very generic code the prover runs, in
//! exact rational arithmetic ([`Exact`]: the platform's f64 constants are dyadic rationals, taken
//! exactly), and the identity is decided by a deterministic argument: a polynomial of degree ≤ d_i
//! in x_i that vanishes on a tensor grid S_1 × … × S_n with |S_i| = d_i + 1 distinct rationals is
//! identically zero (induction on n: one variable at a time, a non-zero polynomial of degree ≤ d
//! has at most d roots). The degree bounds d_i are read from the formulas and checked mechanically:
//! the (d_i + 1)-th finite difference along x_i of each side vanishes exactly at random rational
//! points (a side of higher degree fails this unless the random points hit a root of a non-zero
//! polynomial — so a wrong degree claim fails the test, see the negative controls).
//!
//! Forms with square roots: the Cauchy–Schwarz forms ((6.23), (6.24), (6.44), (6.48)) compute
//! ‖a‖, ‖b‖ by √. They are evaluated on the rational parametrisation a = ‖a‖·σ(u, v) (σ the
//! inverse stereographic map onto the unit sphere, σ = (2u, 2v, u² + v² − 1)/(u² + v² + 1)), where
//! √ is exact; the check is on the sides times D_a²D_b² (D = u² + v² + 1 > 0), a polynomial in
//! (‖a‖, u, v, ‖b‖, u', v', c). Every a ≠ 0 but the one ray through the pole is ‖a‖σ(u, v) with
//! ‖a‖ > 0, and both sides are continuous on a ≠ 0, so the identity holds on the whole region.
//! The vdot-bound's Rayleigh gaps are checked for every real symmetric W = [[a, b], [b, c]],
//! parametrised as a = c + α² − β², b = ±αβ (α = √(d + r), β = √(r − d) ≥ 0, which covers every
//! such W), where every √ of the code is exact. `Exact`'s |x|, min, max and √ of a non-square
//! panic: a form that needs them cannot pass silently.
//!
//! Not polynomial, left: (6.53)'s division by e_R^max + √(Ψ(2 − Ψ)) (√ of ψ(2 − ψ) is irrational in
//! general; its numerator identity (ψ − Ψ)(2 − ψ − Ψ) = ψ(2 − ψ) − Ψ(2 − Ψ) is checked), and the
//! vdot-bound's cross gap (a chain of √ through ‖W̃‖, ‖W̃ᵀz1‖, ‖z1‖, ‖z2‖; still tested in f64).

use std::cell::RefCell;
use std::ops::{Add, Div, Mul, Neg, Sub};

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, Zero};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::claims::rayleigh_gap;
use super::prover::{Consts, PRINTED};
use super::psi_bounds::{eq_649, er2, margin_651, numerator_653};
use super::sandwich::{cs_margins, v1_printed, v2_as_v, v657_margins, v657_printed};
use super::scalar::{Sc, lambda_min2};
use crate::test_support::thesis_analysis;

type Q = BigRational;

/// The sides of an identity at a point: (factored margin, printed difference) pairs.
type Sides<'a> = Box<dyn Fn(&[Exact]) -> Vec<(Exact, Exact)> + 'a>;

thread_local! {
    /// The values of the live [`Exact`]s (a handle type, so that it can be `Copy` as `Sc` needs),
    /// with a generation number so that a handle from an earlier evaluation is caught.
    static ARENA: RefCell<(u32, Vec<Q>)> = const { RefCell::new((0, Vec::new())) };
}

/// An exact rational scalar: a handle into the thread's arena (see [`fresh`]).
#[derive(Clone, Copy, Debug)]
struct Exact {
    idx: u32,
    generation: u32,
}

/// Starts a new evaluation: every earlier handle becomes stale (using one panics).
fn fresh() {
    ARENA.with(|a| {
        let mut a = a.borrow_mut();
        a.0 += 1;
        a.1.clear();
    });
}

impl Exact {
    fn new(v: Q) -> Self {
        ARENA.with(|a| {
            let mut a = a.borrow_mut();
            a.1.push(v);
            Exact {
                idx: (a.1.len() - 1) as u32,
                generation: a.0,
            }
        })
    }
    fn with<R>(self, f: impl FnOnce(&Q) -> R) -> R {
        ARENA.with(|a| {
            let a = a.borrow();
            assert_eq!(a.0, self.generation, "stale exact scalar");
            f(&a.1[self.idx as usize])
        })
    }
    fn value(self) -> Q {
        self.with(Q::clone)
    }
    fn bin(self, o: Self, f: impl FnOnce(&Q, &Q) -> Q) -> Self {
        let r = self.with(|x| o.with(|y| f(x, y)));
        Exact::new(r)
    }
}

impl Add for Exact {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        self.bin(o, |x, y| x + y)
    }
}
impl Sub for Exact {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self.bin(o, |x, y| x - y)
    }
}
impl Mul for Exact {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        self.bin(o, |x, y| x * y)
    }
}
impl Div for Exact {
    type Output = Self;
    /// Division by an exact 0 panics (BigRational), as it must.
    fn div(self, o: Self) -> Self {
        self.bin(o, |x, y| x / y)
    }
}
impl Neg for Exact {
    type Output = Self;
    fn neg(self) -> Self {
        Exact::new(-self.value())
    }
}

/// √ of a rational square, else `None`.
fn exact_sqrt(x: &Q) -> Option<Q> {
    if x.is_negative() {
        return None;
    }
    let (n, d) = (x.numer(), x.denom());
    let (rn, rd) = (n.sqrt(), d.sqrt());
    (&rn * &rn == *n && &rd * &rd == *d).then(|| Q::new(rn, rd))
}

impl Sc for Exact {
    fn cst(x: f64) -> Self {
        Exact::new(Q::from_float(x).expect("a finite f64 constant"))
    }
    fn sqrt(self) -> Self {
        let r = self.with(|x| exact_sqrt(x).unwrap_or_else(|| panic!("sqrt of a non-square {x}")));
        Exact::new(r)
    }
    fn sqr(self) -> Self {
        self * self
    }
    fn abs(self) -> Self {
        panic!("abs is not part of a polynomial identity")
    }
    fn min(self, _: Self) -> Self {
        panic!("min is not part of a polynomial identity")
    }
    fn max(self, _: Self) -> Self {
        panic!("max is not part of a polynomial identity")
    }
}

fn q(n: i64, d: i64) -> Q {
    Q::new(BigInt::from(n), BigInt::from(d))
}

/// An identity to check: `sides` maps the variables to pairs (factored margin, printed
/// difference), each a polynomial of degree ≤ `degrees[i]` in variable i.
struct Identity<'a> {
    label: &'static str,
    degrees: Vec<usize>,
    /// Variables that must stay positive (they enter a √ of a square).
    positive: Vec<usize>,
    sides: Sides<'a>,
}

impl Identity<'_> {
    fn eval(&self, x: &[Q]) -> Vec<(Q, Q)> {
        fresh();
        let xs: Vec<Exact> = x.iter().cloned().map(Exact::new).collect();
        (self.sides)(&xs)
            .into_iter()
            .map(|(m, d)| (m.value(), d.value()))
            .collect()
    }

    /// The degree claims: the (d_i + 1)-th finite difference along x_i of every side is exactly 0
    /// at `trials` random rational points (step h random too).
    fn check_degrees(&self, rng: &mut ChaCha8Rng, trials: usize) -> Result<(), String> {
        let n = self.degrees.len();
        for _ in 0..trials {
            let base: Vec<Q> = (0..n).map(|i| self.random(rng, i)).collect();
            for (i, &d) in self.degrees.iter().enumerate() {
                let h = q(rng.random_range(1..=7), rng.random_range(1..=5));
                let mut acc: Option<Vec<(Q, Q)>> = None;
                let mut binom = BigInt::from(1);
                for k in 0..=d + 1 {
                    let mut x = base.clone();
                    x[i] = &x[i] + &h * BigInt::from(k);
                    let sign = if k % 2 == 0 { 1 } else { -1 };
                    let w = Q::from(&binom * BigInt::from(sign));
                    let v = self.eval(&x);
                    acc = Some(match acc {
                        None => v.iter().map(|(m, p)| (m * &w, p * &w)).collect(),
                        Some(a) => a
                            .iter()
                            .zip(&v)
                            .map(|((am, ap), (m, p))| (am + m * &w, ap + p * &w))
                            .collect(),
                    });
                    binom = binom * BigInt::from(d + 1 - k) / BigInt::from(k + 1);
                }
                for (j, (m, p)) in acc.unwrap().iter().enumerate() {
                    if !m.is_zero() || !p.is_zero() {
                        return Err(format!(
                            "{}: side {j} has degree > {d} in variable {i}",
                            self.label
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    fn random(&self, rng: &mut ChaCha8Rng, i: usize) -> Q {
        let n = rng.random_range(1..=40);
        let n = if self.positive.contains(&i) || rng.random_bool(0.5) {
            n
        } else {
            -n
        };
        q(n, rng.random_range(1..=9))
    }

    /// m − (rhs − lhs) = 0 at every point of the grid ∏ {1/3, 1, 5/3, …} (d_i + 1 nodes); the
    /// number of grid points.
    fn check_grid(&self) -> Result<usize, String> {
        let n = self.degrees.len();
        let mut idx = vec![0usize; n];
        let mut points = 0;
        loop {
            let x: Vec<Q> = idx.iter().map(|&k| q(2 * k as i64 + 1, 3)).collect();
            for (j, (m, p)) in self.eval(&x).iter().enumerate() {
                if m != p {
                    return Err(format!(
                        "{}: side {j}: factored {m} != printed {p} at {x:?}",
                        self.label
                    ));
                }
            }
            points += 1;
            let mut i = 0;
            while i < n {
                idx[i] += 1;
                if idx[i] <= self.degrees[i] {
                    break;
                }
                idx[i] = 0;
                i += 1;
            }
            if i == n {
                return Ok(points);
            }
        }
    }

    fn check(&self) -> Result<usize, String> {
        let mut rng = ChaCha8Rng::seed_from_u64(6057);
        self.check_degrees(&mut rng, 2)?;
        self.check_grid()
    }
}

fn consts() -> Consts {
    Consts::from_analysis(&thesis_analysis())
}

/// (6.57) both sides in the reduced variables (‖e_p‖, ‖v‖, ‖e_R‖, ‖ω‖, c1, c2, s1, s2, u, t):
/// V − lhs and rhs − V are of degree 1 in ‖e_p‖, ‖v‖ (the ½k_p‖e_p‖², ½m‖v‖² cancel), 2 in ‖e_R‖,
/// ‖ω‖, 1 in the rest. `wrong` swaps (1 + s1) for (1 − s1) in the lower margin (negative control).
fn identity_657(c: &Consts, wrong: bool) -> Identity<'_> {
    Identity {
        label: "(6.57)",
        degrees: vec![1, 1, 2, 2, 1, 1, 1, 1, 1, 1],
        positive: vec![],
        sides: Box::new(move |x| {
            let (lo, v, hi) = v657_printed(c, x, 0.5);
            let (mut ml, mu) = v657_margins(c, x);
            if wrong {
                let two = Exact::cst(2.0);
                ml = ml - two * x[4] * x[6] * x[0] * x[1];
            }
            vec![(ml, v - lo), (mu, hi - v)]
        }),
    }
}

/// (6.54): the same margins at z1 = 0, through [`v2_as_v`] as the prover runs them.
fn identity_654(c: &Consts) -> Identity<'_> {
    Identity {
        label: "(6.54)",
        degrees: vec![2, 2, 1, 1, 1, 1],
        positive: vec![],
        sides: Box::new(move |x| {
            let y = v2_as_v(x);
            let (lo, v, hi) = v657_printed(c, &y, 0.5);
            let (ml, mu) = v657_margins(c, &y);
            vec![(ml, v - lo), (mu, hi - v)]
        }),
    }
}

/// The Ψ identities: (6.49) Ψ − ½Ψ(2 − Ψ) = ½Ψ², (6.51)/(6.52) Ψ(2 − Ψ)/(2 − ψ) − Ψ =
/// Ψ(ψ − Ψ)/(2 − ψ), (6.53)'s numerator ψ(2 − ψ) − Ψ(2 − Ψ) = (ψ − Ψ)(2 − ψ − Ψ); degree 2 in Ψ.
fn identity_psi(c: &Consts) -> Identity<'_> {
    Identity {
        label: "(6.49), (6.51), (6.52), (6.53) numerator",
        degrees: vec![2],
        positive: vec![],
        sides: Box::new(move |x| {
            let p = x[0];
            let psi = Exact::cst(c.psi);
            vec![
                (
                    eq_649::<Exact, PRINTED>(c, x).1,
                    p - Exact::cst(0.5) * er2(p),
                ),
                (margin_651(c, p), er2(p) / (Exact::cst(2.0) - psi) - p),
                (numerator_653(c, p), er2(psi) - er2(p)),
            ]
        }),
    }
}

/// a = ‖a‖σ(u, v), b = ‖b‖σ(u', v') from x = (‖a‖, u, v, ‖b‖, u', v', c), and D_a²D_b².
fn on_spheres(x: &[Exact]) -> ([Exact; 7], Exact) {
    let (one, two) = (Exact::cst(1.0), Exact::cst(2.0));
    let sphere = |r: Exact, u: Exact, v: Exact| {
        let d = u.sqr() + v.sqr() + one;
        (
            [
                r * two * u / d,
                r * two * v / d,
                r * (u.sqr() + v.sqr() - one) / d,
            ],
            d,
        )
    };
    let (a, da) = sphere(x[0], x[1], x[2]);
    let (b, db) = sphere(x[3], x[4], x[5]);
    ([a[0], a[1], a[2], b[0], b[1], b[2], x[6]], (da * db).sqr())
}

fn norm3(a: &[Exact]) -> Exact {
    (a[0].sqr() + a[1].sqr() + a[2].sqr()).sqrt()
}

fn dot3(a: &[Exact], b: &[Exact]) -> Exact {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The Cauchy–Schwarz claims on the spheres' parametrisation: degree 1 in ‖a‖, ‖b‖, c (the
/// printed differences after their k_p, m, α², ‖b‖² terms cancel), 4 in u, v, u', v' (after
/// the factor D_a²D_b²). The printed differences of (6.23), (6.24), (6.48) are the statements'
/// (their printed sides are not a separate generic function).
fn identity_cs<'a>(c: &'a Consts, label: &'static str) -> Identity<'a> {
    Identity {
        label,
        degrees: vec![1, 4, 4, 1, 4, 4, 1],
        positive: vec![0, 3],
        sides: Box::new(move |p| {
            let (x, den) = on_spheres(p);
            let (a, b, k) = (&x[0..3], &x[3..6], x[6]);
            let (plus, minus) = cs_margins(&x);
            let (na, nb, dot) = (norm3(a), norm3(b), dot3(a, b));
            let pairs = match label {
                "(6.44)" => {
                    let (lo, v, hi) = v1_printed(c, &x, 0.5);
                    vec![(k * plus, v - lo), (k * minus, hi - v)]
                }
                // negative control: the two Cauchy–Schwarz factors swapped
                "(6.44) swapped" => {
                    let (lo, v, _) = v1_printed(c, &x, 0.5);
                    vec![(k * minus, v - lo)]
                }
                "(6.48)" => vec![
                    (k * plus, k * dot + k * na * nb),
                    (k * minus, k * na * nb - k * dot),
                ],
                "(6.23)" => {
                    let kk = k * Exact::cst(c.kv) / Exact::cst(c.m);
                    vec![(kk * plus, kk * na * nb - -(kk * dot))]
                }
                "(6.24)" => {
                    let s = [k * a[0] + b[0], k * a[1] + b[1], k * a[2] + b[2]];
                    let rhs2 = (k * na + nb).sqr();
                    let lhs2 = s[0].sqr() + s[1].sqr() + s[2].sqr();
                    vec![(Exact::cst(2.0) * k * minus, rhs2 - lhs2)]
                }
                _ => unreachable!(),
            };
            pairs.into_iter().map(|(m, d)| (m * den, d * den)).collect()
        }),
    }
}

/// Sec 6.5 vdot-bound, the Rayleigh gaps g1, g2: zᵀ(W − λ_min(W)I)z = [`rayleigh_gap`] for every
/// symmetric W = [[c + α² − β², sαβ], [sαβ, c]], α, β > 0, s = ±1, z = (x, y): degree 2 in α, β,
/// x, y, 1 in c.
fn identity_rayleigh(s: f64) -> Identity<'static> {
    Identity {
        label: "Sec 6.5 vdot-bound (Rayleigh gaps)",
        degrees: vec![2, 2, 1, 2, 2],
        positive: vec![0, 1],
        sides: Box::new(move |p| {
            let (al, be, cc, x, y) = (p[0], p[1], p[2], p[3], p[4]);
            let w = [cc + al.sqr() - be.sqr(), Exact::cst(s) * al * be, cc];
            let two = Exact::cst(2.0);
            let quad = w[0] * x.sqr() + two * w[1] * x * y + w[2] * y.sqr();
            let diff = quad - lambda_min2(w[0], w[1], w[2]) * (x.sqr() + y.sqr());
            let gap = rayleigh_gap(w, x, y, Some(s)).expect("sign given");
            vec![(gap, diff)]
        }),
    }
}

#[test]
fn the_657_and_654_margins_are_the_printed_differences_exactly() {
    let c = consts();
    assert_eq!(identity_657(&c, false).check(), Ok(2 * 2 * 3 * 3 * 64));
    assert_eq!(identity_654(&c).check(), Ok(3 * 3 * 16));
}

#[test]
fn the_psi_margins_are_the_printed_differences_exactly() {
    let c = consts();
    assert_eq!(identity_psi(&c).check(), Ok(3));
}

/// 2 · 5 · 5 · 2 · 5 · 5 · 2 = 5000 grid points each.
fn check_cs(labels: [&'static str; 2]) {
    let c = consts();
    for label in labels {
        assert_eq!(identity_cs(&c, label).check(), Ok(5000), "{label}");
    }
}

#[test]
fn the_623_624_margins_are_the_printed_differences_exactly() {
    check_cs(["(6.23)", "(6.24)"]);
}

#[test]
fn the_644_648_margins_are_the_printed_differences_exactly() {
    check_cs(["(6.44)", "(6.48)"]);
}

#[test]
fn the_rayleigh_gaps_are_the_printed_differences_exactly() {
    for s in [1.0, -1.0] {
        assert_eq!(identity_rayleigh(s).check(), Ok(3 * 3 * 2 * 3 * 3));
    }
}

/// Negative controls: a wrong margin fails the grid; a wrong degree claim fails the finite
/// differences; a non-polynomial operation panics instead of passing.
#[test]
fn a_wrong_margin_or_a_wrong_degree_fails_the_exact_check() {
    let c = consts();
    let wrong = identity_657(&c, true).check();
    assert!(
        wrong.as_ref().is_err_and(|e| e.contains("factored")),
        "{wrong:?}"
    );
    let mut low = identity_657(&c, false);
    low.degrees[2] = 1; // ‖e_R‖ enters squared
    let e = low.check();
    assert!(e.as_ref().is_err_and(|e| e.contains("degree")), "{e:?}");
    let mut low = identity_cs(&c, "(6.44)");
    low.degrees[1] = 3; // u enters with degree 4 after the factor D_a²D_b²
    let e = low.check();
    assert!(e.as_ref().is_err_and(|e| e.contains("degree")), "{e:?}");
    let e = identity_cs(&c, "(6.44) swapped").check();
    assert!(e.as_ref().is_err_and(|e| e.contains("factored")), "{e:?}");
    let abs = std::panic::catch_unwind(|| {
        fresh();
        Exact::cst(2.0).abs()
    });
    assert!(abs.is_err());
    let root = std::panic::catch_unwind(|| {
        fresh();
        Exact::cst(2.0).sqrt()
    });
    assert!(root.is_err());
    fresh();
    assert_eq!(Exact::cst(2.25).sqrt().value(), q(3, 2));
}
