//! Arithmetic of [`Ival`]: the value by inari (outward rounding), the derivatives by the chain rule.

use std::cmp::Ordering;
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

use inari::Interval;

use super::{Ival, point, record_domain, record_undecided, record_unsupported};

fn zero() -> Interval {
    point(0.0)
}

/// The singleton {0}.
const ZERO: Interval = inari::const_interval!(0.0, 0.0);
/// The singleton {1}.
const ONE: Interval = inari::const_interval!(1.0, 1.0);

/// True when every partial derivative is exactly {0} (a constant: a lifted f64 or a product of them).
///
/// Speed only: the arithmetic below skips the chain-rule terms that are products with {0}. Each skip
/// gives the same enclosure as the full formula, because for a nonempty X, {0}·X = {0} and Y + {0} = Y
/// exactly in inari (the operands' emptiness is checked where it would matter), so the certificates
/// are bit for bit those of the full formulas.
#[inline]
fn zero_grad<const N: usize>(d: &[Interval; N]) -> bool {
    d.iter().all(|x| *x == ZERO)
}

/// Records a domain event when an enclosure came out empty.
fn check(i: Interval) -> Interval {
    if i.is_empty() {
        record_domain();
    }
    i
}

impl<const N: usize> Add for Ival<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        let mut d = self.d;
        // Adding a constant: each derivative plus {0} is itself (speed only, see `zero_grad`).
        if !zero_grad(&o.d) {
            for (a, b) in d.iter_mut().zip(o.d) {
                *a += b;
            }
        }
        Ival {
            re: self.re + o.re,
            d,
        }
    }
}

impl<const N: usize> Sub for Ival<N> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        let mut d = self.d;
        if !zero_grad(&o.d) {
            for (a, b) in d.iter_mut().zip(o.d) {
                *a -= b;
            }
        }
        Ival {
            re: self.re - o.re,
            d,
        }
    }
}

impl<const N: usize> Neg for Ival<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        let mut d = self.d;
        for a in d.iter_mut() {
            *a = -*a;
        }
        Ival { re: -self.re, d }
    }
}

impl<const N: usize> Mul for Ival<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        // A constant factor (speed only, see `zero_grad`): {1}·v = v exactly, and (c v)' = c v'
        // because the other term {0}·v is {0} for a nonempty v. nalgebra's matrix products multiply
        // by the constants 1 (α, β of gemv) at every entry, and the model by its f64 parameters.
        if !o.re.is_empty() && zero_grad(&self.d) {
            if self.re == ONE {
                return o;
            }
            return self.scaled_by(o);
        }
        if !self.re.is_empty() && zero_grad(&o.d) {
            if o.re == ONE {
                return self;
            }
            return o.scaled_by(self);
        }
        let mut d = self.d;
        for (a, b) in d.iter_mut().zip(o.d) {
            // (uv)' = u' v + u v'.
            *a = *a * o.re + self.re * b;
        }
        Ival {
            re: self.re * o.re,
            d,
        }
    }
}

impl<const N: usize> Div for Ival<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        if o.re.contains(0.0) {
            record_domain();
        }
        let re = check(self.re / o.re);
        let mut d = self.d;
        if !re.is_empty() && zero_grad(&o.d) {
            // Dividing by a constant: (u/v)' = u'/v, the term (u/v)·{0} being {0} (speed only).
            for a in d.iter_mut() {
                *a /= o.re;
            }
            return Ival { re, d };
        }
        for (a, b) in d.iter_mut().zip(o.d) {
            // (u/v)' = (u' − (u/v) v') / v: the enclosure of u/v stands for the quotient itself.
            *a = (*a - re * b) / o.re;
        }
        Ival { re, d }
    }
}

impl<const N: usize> Rem for Ival<N> {
    type Output = Self;
    fn rem(self, _o: Self) -> Self {
        record_unsupported();
        Ival::entire()
    }
}

/// The compound assignments and the decided comparisons of an interval enclosure type `$t` with
/// generics `[$g]` (its `value()` is compared), written once for [`Ival`] and [`super::Jet2`]. The
/// invoking module imports the assignment traits, `Ordering`, `point`, `decided_cmp` and `decide`.
/// Also the two inherent operations that only need those: `ipowi` and `decided_nonnegative`.
macro_rules! enclosure_order {
    ([$($g:tt)*] $t:ty) => {
        enclosure_order!(@assign [$($g)*] $t, AddAssign, add_assign, +);
        enclosure_order!(@assign [$($g)*] $t, SubAssign, sub_assign, -);
        enclosure_order!(@assign [$($g)*] $t, MulAssign, mul_assign, *);
        enclosure_order!(@assign [$($g)*] $t, DivAssign, div_assign, /);
        enclosure_order!(@assign [$($g)*] $t, RemAssign, rem_assign, %);

        /// Compares value parts only (like `num-dual`), and only when the intervals decide it.
        impl<$($g)*> PartialEq for $t {
            fn eq(&self, o: &Self) -> bool {
                decided_cmp(self.value(), o.value()) == Some(Ordering::Equal)
            }
        }

        impl<$($g)*> PartialOrd for $t {
            fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
                decided_cmp(self.value(), o.value())
            }
            fn lt(&self, o: &Self) -> bool {
                let (x, y) = (self.value(), o.value());
                decide(x.sup() < y.inf(), x.inf() >= y.sup(), x, y)
            }
            fn le(&self, o: &Self) -> bool {
                let (x, y) = (self.value(), o.value());
                decide(x.sup() <= y.inf(), x.inf() > y.sup(), x, y)
            }
            fn gt(&self, o: &Self) -> bool {
                o.lt(self)
            }
            fn ge(&self, o: &Self) -> bool {
                o.le(self)
            }
        }

        impl<$($g)*> $t {
            /// x^n by repeated squaring (n < 0 through 1/x).
            pub fn ipowi(self, n: i32) -> Self {
                let mut acc = <$t>::from_f64(1.0);
                let mut base = self;
                let mut k = n.unsigned_abs();
                while k > 0 {
                    if k & 1 == 1 {
                        acc *= base;
                    }
                    base = base.isqr();
                    k >>= 1;
                }
                if n < 0 { acc.irecip() } else { acc }
            }

            /// The sign test x ≥ 0 decided by the value enclosure (undecided event otherwise).
            pub fn decided_nonnegative(self) -> bool {
                let x = self.value();
                decide(x.inf() >= 0.0, x.sup() < 0.0, x, point(0.0))
            }
        }
    };
    (@assign [$($g:tt)*] $t:ty, $tr:ident, $f:ident, $op:tt) => {
        impl<$($g)*> $tr for $t {
            #[inline]
            fn $f(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
    };
}
pub(super) use enclosure_order;

enclosure_order!([const N: usize] Ival<N>);

/// The decided order of two value enclosures, or `None` (and an undecided event) when they overlap
/// and are not the same singleton.
pub(super) fn decided_cmp(a: Interval, b: Interval) -> Option<Ordering> {
    if a.is_empty() || b.is_empty() {
        record_domain();
        return None;
    }
    if a.sup() < b.inf() {
        Some(Ordering::Less)
    } else if a.inf() > b.sup() {
        Some(Ordering::Greater)
    } else if a.is_singleton() && b.is_singleton() && a.inf() == b.inf() {
        Some(Ordering::Equal)
    } else {
        record_undecided();
        None
    }
}

/// `true` if `yes` holds for every pair of points of the value enclosures a, b, `false` if `no`
/// holds for every pair; otherwise an undecided event and `false`.
pub(super) fn decide(yes: bool, no: bool, a: Interval, b: Interval) -> bool {
    if a.is_empty() || b.is_empty() {
        record_domain();
        return false;
    }
    if yes {
        true
    } else {
        if !no {
            record_undecided();
        }
        false
    }
}

impl<const N: usize> Ival<N> {
    /// `self` a constant (zero derivatives), times `o`: value self·o, derivatives self·o'.
    #[inline]
    fn scaled_by(self, o: Self) -> Self {
        let mut d = o.d;
        for b in d.iter_mut() {
            *b = self.re * *b;
        }
        Ival {
            re: self.re * o.re,
            d,
        }
    }

    /// Scales every part by the interval `k` (used by the chain rule of unary functions).
    #[inline]
    fn chain(self, re: Interval, slope: Interval) -> Self {
        let mut d = self.d;
        for a in d.iter_mut() {
            *a *= slope;
        }
        Ival { re: check(re), d }
    }

    /// √x; a domain event if the box reaches below 0.
    pub fn isqrt(self) -> Self {
        if self.re.inf() < 0.0 {
            record_domain();
        }
        let re = check(self.re.sqrt());
        // (√x)' = x' / (2√x); at √x ∋ 0 this is unbounded, which the caller sees as a wide enclosure.
        let slope = point(1.0) / (point(2.0) * re);
        self.chain(re, slope)
    }

    /// x².
    pub fn isqr(self) -> Self {
        let re = self.re.sqr();
        self.chain(re, point(2.0) * self.re)
    }

    /// 1/x.
    pub fn irecip(self) -> Self {
        Ival::<N>::constant(point(1.0)) / self
    }

    /// |x|: exact sign when decided; otherwise |x| and the hull of ±x' (no branch taken).
    pub fn iabs(self) -> Self {
        if self.re.inf() >= 0.0 {
            self
        } else if self.re.sup() <= 0.0 {
            -self
        } else {
            let mut d = self.d;
            for a in d.iter_mut() {
                *a = a.convex_hull(-*a);
            }
            Ival {
                re: self.re.abs(),
                d,
            }
        }
    }

    /// max(a, b): the operand that is decided larger, else inari's max and the hull of both gradients.
    pub fn imax(self, o: Self) -> Self {
        if self.re.inf() >= o.re.sup() {
            self
        } else if o.re.inf() >= self.re.sup() {
            o
        } else {
            let mut d = self.d;
            for (a, b) in d.iter_mut().zip(o.d) {
                *a = a.convex_hull(b);
            }
            Ival {
                re: self.re.max(o.re),
                d,
            }
        }
    }

    /// min(a, b), as [`Ival::imax`].
    pub fn imin(self, o: Self) -> Self {
        -((-self).imax(-o))
    }

    /// A function with no sound enclosure here: an unsupported event and the entire line.
    pub fn unsupported(self) -> Self {
        record_unsupported();
        Ival::entire()
    }
}

pub(super) fn zero_interval() -> Interval {
    zero()
}

#[cfg(test)]
mod constant_operand_tests {
    use super::*;
    use crate::interval::interval;
    use rand::{Rng, SeedableRng};

    fn same(a: Interval, b: Interval) -> bool {
        (a.is_empty() && b.is_empty()) || (a.inf() == b.inf() && a.sup() == b.sup())
    }

    fn random_dual(rng: &mut rand_chacha::ChaCha8Rng) -> Ival<3> {
        let mut iv = || {
            let c: f64 = rng.random_range(-3.0..3.0);
            let r: f64 = rng.random_range(0.0..1.0);
            interval(c - r, c + r).unwrap()
        };
        Ival {
            re: iv(),
            d: [iv(), iv(), iv()],
        }
    }

    /// The shortcuts for a constant operand give exactly the enclosures of the full chain-rule
    /// formulas (so they change speed only), for constants {0}, {1}, thin and wide intervals, and
    /// derivatives that are unbounded.
    #[test]
    fn the_constant_shortcuts_give_the_full_formulas_enclosures() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for k in 0..2000 {
            let mut u = random_dual(&mut rng);
            if k % 7 == 0 {
                u.d[1] = Interval::ENTIRE;
            }
            let c = match k % 4 {
                0 => ZERO,
                1 => ONE,
                2 => point(rng.random_range(-2.0..2.0)),
                _ => random_dual(&mut rng).re,
            };
            let cc = Ival::<3>::constant(c);
            let full_mul = |a: Ival<3>, b: Ival<3>| {
                let d: [Interval; 3] = std::array::from_fn(|i| a.d[i] * b.re + a.re * b.d[i]);
                (a.re * b.re, d)
            };
            for (got, (re, d)) in [(u * cc, full_mul(u, cc)), (cc * u, full_mul(cc, u))] {
                assert!(same(got.re, re), "{k}: value");
                assert!(
                    (0..3).all(|i| same(got.d[i], d[i])),
                    "{k}: {got:?} vs {d:?}"
                );
            }
            for (got, want) in [
                (u + cc, std::array::from_fn::<_, 3, _>(|i| u.d[i] + ZERO)),
                (u - cc, std::array::from_fn(|i| u.d[i] - ZERO)),
            ] {
                assert!((0..3).all(|i| same(got.d[i], want[i])), "{k}: ±");
            }
            if !c.contains(0.0) {
                let q = u / cc;
                let re = u.re / c;
                assert!(same(q.re, re));
                assert!(
                    (0..3).all(|i| same(q.d[i], (u.d[i] - re * ZERO) / c)),
                    "{k}: ÷"
                );
            }
        }
    }
}

#[cfg(test)]
mod order_and_abs_tests {
    use super::*;
    use crate::interval::{certified, interval};

    /// An empty operand on either side is a domain event and no order, even when the other operand
    /// is a normal interval (an empty enclosure's inf = +∞, sup = −∞ would otherwise read as "less").
    #[test]
    fn decided_cmp_refuses_an_empty_operand_on_either_side() {
        let b = interval(1.0, 2.0).unwrap();
        for (x, y) in [(Interval::EMPTY, b), (b, Interval::EMPTY)] {
            let e = certified(|| decided_cmp(x, y)).unwrap_err();
            assert!(e.domain >= 1, "{e:?}");
            assert_eq!(decided_cmp(x, y), None);
        }
    }

    /// `decide` with one empty enclosure is a domain event (and false), not an undecided comparison.
    #[test]
    fn decide_with_one_empty_enclosure_is_a_domain_event() {
        let b = interval(1.0, 2.0).unwrap();
        for (x, y) in [(Interval::EMPTY, b), (b, Interval::EMPTY)] {
            let e = certified(|| decide(false, false, x, y)).unwrap_err();
            assert!(e.domain >= 1 && e.undecided == 0, "{e:?}");
            assert!(!decide(true, false, x, y));
        }
    }

    /// Equal needs both operands to be the same singleton: a singleton inside a wide interval is
    /// undecided, not equal.
    #[test]
    fn decided_cmp_calls_equal_only_the_same_singleton() {
        let wide = interval(0.0, 2.0).unwrap();
        for (x, y) in [(point(1.0), wide), (wide, point(1.0))] {
            let e = certified(|| decided_cmp(x, y)).unwrap_err();
            assert!(
                e.undecided >= 1 && decided_cmp(x, y).is_none(),
                "{x:?} vs {y:?}"
            );
        }
        assert_eq!(decided_cmp(point(1.0), point(1.0)), Some(Ordering::Equal));
        // Equal lower ends of two wide intervals decide nothing either.
        let (a, b) = (interval(1.0, 2.0).unwrap(), interval(1.0, 3.0).unwrap());
        assert_eq!(decided_cmp(a, b), None);
    }

    /// |x| on a box straddling 0: the derivative enclosure is the hull of ±x' (the kink's two
    /// one-sided slopes), so x' = 1 gives [−1, 1].
    #[test]
    fn iabs_across_zero_hulls_both_slopes() {
        let x = Ival::<1>::variable(interval(-1.0, 2.0).unwrap(), 0);
        let a = x.iabs();
        assert_eq!((a.d[0].inf(), a.d[0].sup()), (-1.0, 1.0));
        assert_eq!((a.re.inf(), a.re.sup()), (0.0, 2.0));
    }
}
