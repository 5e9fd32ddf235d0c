//! The trait glue that makes [`Ival`] a `nalgebra::RealField` (hence a [`crate::Real`]).
//!
//! Everything algebraic (+ − × ÷, sqrt, abs, min, max, clamp, powi, hypot, mul_add) is enclosed
//! soundly; every transcendental or rounding function is *unsupported* (an event, the entire line).
//! Boolean questions are answered only when the enclosure decides them (an undecided event otherwise).

use std::fmt;

use approx::{AbsDiffEq, RelativeEq, UlpsEq};
use inari::Interval;
use num_traits::{FromPrimitive, Num, One, Signed, Zero};
use simba::scalar::{ComplexField, Field, RealField, SubsetOf};
use simba::simd::{PrimitiveSimdValue, SimdValue};

use super::ops::zero_interval;
use super::{Ival, point, record_undecided};

impl<const N: usize> fmt::Display for Ival<N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{:e}, {:e}]", self.re.inf(), self.re.sup())
    }
}

impl<const N: usize> Zero for Ival<N> {
    fn zero() -> Self {
        Ival::constant(zero_interval())
    }
    fn is_zero(&self) -> bool {
        self.re.is_singleton() && self.re.inf() == 0.0
    }
}

impl<const N: usize> One for Ival<N> {
    fn one() -> Self {
        Ival::constant(point(1.0))
    }
}

impl<const N: usize> Num for Ival<N> {
    type FromStrRadixErr = &'static str;
    /// Parsing a decimal would round: refused rather than enclosed.
    fn from_str_radix(_s: &str, _radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        Err("interval scalars are not parsed from strings")
    }
}

impl<const N: usize> Signed for Ival<N> {
    fn abs(&self) -> Self {
        self.iabs()
    }
    fn abs_sub(&self, o: &Self) -> Self {
        (*self - *o).imax(Self::zero())
    }
    fn signum(&self) -> Self {
        if self.re.inf() > 0.0 {
            Self::one()
        } else if self.re.sup() < 0.0 {
            -Self::one()
        } else if self.is_zero() {
            Self::zero()
        } else {
            record_undecided();
            Ival::constant(interval_or_entire(-1.0, 1.0))
        }
    }
    fn is_positive(&self) -> bool {
        *self > Self::zero()
    }
    fn is_negative(&self) -> bool {
        *self < Self::zero()
    }
}

fn interval_or_entire(lo: f64, hi: f64) -> Interval {
    super::interval(lo, hi).unwrap_or(Interval::ENTIRE)
}

/// An integer as an interval: exact when the conversion to f64 is exact, else widened by one ulp.
fn from_integer(x: f64, exact: bool) -> Interval {
    if exact {
        point(x)
    } else {
        interval_or_entire(x.next_down(), x.next_up())
    }
}

impl<const N: usize> FromPrimitive for Ival<N> {
    fn from_i64(n: i64) -> Option<Self> {
        let x = n as f64;
        Some(Ival::constant(from_integer(x, x as i64 == n)))
    }
    fn from_u64(n: u64) -> Option<Self> {
        let x = n as f64;
        Some(Ival::constant(from_integer(x, x as u64 == n)))
    }
    fn from_f64(x: f64) -> Option<Self> {
        (!x.is_nan()).then(|| Ival::from_f64(x))
    }
    fn from_f32(x: f32) -> Option<Self> {
        (!x.is_nan()).then(|| Ival::from_f64(x as f64))
    }
}

impl<const N: usize> SubsetOf<Ival<N>> for Ival<N> {
    fn to_superset(&self) -> Ival<N> {
        *self
    }
    fn from_superset_unchecked(e: &Ival<N>) -> Self {
        *e
    }
    fn is_in_subset(_e: &Ival<N>) -> bool {
        true
    }
}

/// An f64 is the singleton interval (exact); back, only a singleton is an f64.
impl<const N: usize> SubsetOf<Ival<N>> for f64 {
    fn to_superset(&self) -> Ival<N> {
        Ival::from_f64(*self)
    }
    fn from_superset_unchecked(e: &Ival<N>) -> f64 {
        e.re.mid()
    }
    fn is_in_subset(e: &Ival<N>) -> bool {
        e.re.is_singleton()
    }
}

impl<const N: usize> SubsetOf<Ival<N>> for f32 {
    fn to_superset(&self) -> Ival<N> {
        Ival::from_f64(*self as f64)
    }
    fn from_superset_unchecked(e: &Ival<N>) -> f32 {
        e.re.mid() as f32
    }
    fn is_in_subset(e: &Ival<N>) -> bool {
        e.re.is_singleton() && (e.re.inf() as f32) as f64 == e.re.inf()
    }
}

impl<const N: usize> PrimitiveSimdValue for Ival<N> {}

impl<const N: usize> SimdValue for Ival<N> {
    const LANES: usize = 1;
    type Element = Self;
    type SimdBool = bool;
    fn splat(val: Self) -> Self {
        val
    }
    fn extract(&self, _: usize) -> Self {
        *self
    }
    unsafe fn extract_unchecked(&self, _: usize) -> Self {
        *self
    }
    fn replace(&mut self, _: usize, val: Self) {
        *self = val
    }
    unsafe fn replace_unchecked(&mut self, _: usize, val: Self) {
        *self = val
    }
    fn select(self, cond: bool, other: Self) -> Self {
        if cond { self } else { other }
    }
}

impl<const N: usize> Field for Ival<N> {}

/// |a − b| ≤ ε decided by the enclosures (undecided event otherwise).
fn decided_close<const N: usize>(a: &Ival<N>, b: &Ival<N>, eps: &Ival<N>) -> bool {
    (*a - *b).iabs() <= *eps
}

impl<const N: usize> AbsDiffEq for Ival<N> {
    type Epsilon = Self;
    fn default_epsilon() -> Self {
        Ival::from_f64(f64::EPSILON)
    }
    fn abs_diff_eq(&self, o: &Self, eps: Self) -> bool {
        decided_close(self, o, &eps)
    }
}

impl<const N: usize> RelativeEq for Ival<N> {
    fn default_max_relative() -> Self {
        Ival::from_f64(f64::EPSILON)
    }
    fn relative_eq(&self, o: &Self, eps: Self, max_rel: Self) -> bool {
        let scale = self.iabs().imax(o.iabs());
        decided_close(self, o, &eps.imax(scale * max_rel))
    }
}

impl<const N: usize> UlpsEq for Ival<N> {
    fn default_max_ulps() -> u32 {
        4
    }
    fn ulps_eq(&self, o: &Self, eps: Self, _max_ulps: u32) -> bool {
        decided_close(self, o, &eps)
    }
}

macro_rules! unsupported {
    ($($f:ident),*) => {$(
        fn $f(self) -> Self {
            self.unsupported()
        }
    )*};
}

impl<const N: usize> ComplexField for Ival<N> {
    type RealField = Self;
    fn from_real(re: Self) -> Self {
        re
    }
    fn real(self) -> Self {
        self
    }
    fn imaginary(self) -> Self {
        Self::zero()
    }
    fn modulus(self) -> Self {
        self.iabs()
    }
    fn modulus_squared(self) -> Self {
        self.isqr()
    }
    fn argument(self) -> Self {
        self.unsupported()
    }
    fn norm1(self) -> Self {
        self.iabs()
    }
    fn scale(self, factor: Self) -> Self {
        self * factor
    }
    fn unscale(self, factor: Self) -> Self {
        self / factor
    }
    unsupported!(floor, ceil, round, trunc, fract);
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
    fn abs(self) -> Self {
        self.iabs()
    }
    fn hypot(self, other: Self) -> Self {
        (self.isqr() + other.isqr()).isqrt()
    }
    fn recip(self) -> Self {
        self.irecip()
    }
    fn conjugate(self) -> Self {
        self
    }
    unsupported!(
        sin, cos, tan, asin, acos, atan, sinh, cosh, tanh, asinh, acosh, atanh
    );
    fn sin_cos(self) -> (Self, Self) {
        (self.unsupported(), self.unsupported())
    }
    fn log(self, _base: Self) -> Self {
        self.unsupported()
    }
    unsupported!(log2, log10, ln, ln_1p, exp, exp2, exp_m1, cbrt);
    fn sqrt(self) -> Self {
        self.isqrt()
    }
    fn powi(self, n: i32) -> Self {
        self.ipowi(n)
    }
    fn powf(self, _n: Self) -> Self {
        self.unsupported()
    }
    fn powc(self, _n: Self) -> Self {
        self.unsupported()
    }
    fn is_finite(&self) -> bool {
        self.is_bounded()
    }
    fn try_sqrt(self) -> Option<Self> {
        if self.re.inf() >= 0.0 {
            Some(self.isqrt())
        } else {
            if self.re.sup() >= 0.0 {
                record_undecided();
            }
            None
        }
    }
}

impl<const N: usize> RealField for Ival<N> {
    fn is_sign_positive(&self) -> bool {
        self.decided_nonnegative()
    }
    fn is_sign_negative(&self) -> bool {
        if self.re.sup() < 0.0 {
            true
        } else {
            if self.re.inf() < 0.0 {
                record_undecided();
            }
            false
        }
    }
    fn copysign(self, sign: Self) -> Self {
        if sign.re.inf() >= 0.0 {
            self.iabs()
        } else if sign.re.sup() < 0.0 {
            -self.iabs()
        } else {
            record_undecided();
            let a = self.iabs();
            Ival {
                re: a.re.convex_hull(-a.re),
                d: [Interval::ENTIRE; N],
            }
        }
    }
    fn max(self, o: Self) -> Self {
        self.imax(o)
    }
    fn min(self, o: Self) -> Self {
        self.imin(o)
    }
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.imin(hi).imax(lo)
    }
    fn atan2(self, _o: Self) -> Self {
        self.unsupported()
    }
    fn min_value() -> Option<Self> {
        Some(Ival::from_f64(f64::MIN))
    }
    fn max_value() -> Option<Self> {
        Some(Ival::from_f64(f64::MAX))
    }
    fn pi() -> Self {
        Ival::constant(Interval::PI)
    }
    fn two_pi() -> Self {
        Ival::constant(Interval::TAU)
    }
    fn frac_pi_2() -> Self {
        Ival::constant(Interval::FRAC_PI_2)
    }
    fn frac_pi_3() -> Self {
        Ival::constant(Interval::FRAC_PI_3)
    }
    fn frac_pi_4() -> Self {
        Ival::constant(Interval::FRAC_PI_4)
    }
    fn frac_pi_6() -> Self {
        Ival::constant(Interval::FRAC_PI_6)
    }
    fn frac_pi_8() -> Self {
        Ival::constant(Interval::FRAC_PI_8)
    }
    fn frac_1_pi() -> Self {
        Ival::constant(Interval::FRAC_1_PI)
    }
    fn frac_2_pi() -> Self {
        Ival::constant(Interval::FRAC_2_PI)
    }
    fn frac_2_sqrt_pi() -> Self {
        Ival::constant(Interval::FRAC_2_SQRT_PI)
    }
    fn e() -> Self {
        Ival::constant(Interval::E)
    }
    fn log2_e() -> Self {
        Ival::constant(Interval::LOG2_E)
    }
    fn log10_e() -> Self {
        Ival::constant(Interval::LOG10_E)
    }
    fn ln_2() -> Self {
        Ival::constant(Interval::LN_2)
    }
    fn ln_10() -> Self {
        Ival::constant(Interval::LN_10)
    }
}
