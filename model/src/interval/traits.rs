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

pub(super) fn interval_or_entire(lo: f64, hi: f64) -> Interval {
    super::interval(lo, hi).unwrap_or(Interval::ENTIRE)
}

/// An integer as an interval: exact when the conversion to f64 is exact, else widened by one ulp.
pub(super) fn from_integer(x: f64, exact: bool) -> Interval {
    if exact {
        point(x)
    } else {
        interval_or_entire(x.next_down(), x.next_up())
    }
}

macro_rules! unsupported {
    ($($f:ident),*) => {$(
        fn $f(self) -> Self {
            self.unsupported()
        }
    )*};
}
pub(super) use unsupported;

/// The `nalgebra::RealField` glue of an interval enclosure type `$t` with generics `[$g]`, written
/// once for [`Ival`] and [`super::Jet2`]: every trait of nalgebra's scalar hierarchy in terms of the
/// type's own sound operations (`iabs`, `isqr`, `isqrt`, `irecip`, `ipowi`, `imax`, `imin`,
/// `unsupported`, `value`, `constant`, `from_f64`, `is_bounded`, `decided_nonnegative`) and three
/// that differ between the types (`is_exact_zero`, `try_isqrt`, `sign_undecided`). The invoking
/// module imports the traits, `Interval`, `point`, `record_undecided`, `zero_interval`,
/// `interval_or_entire`, `from_integer` and `unsupported!`.
macro_rules! enclosure_real_field {
    ([$($g:tt)*] $t:ty) => {
        impl<$($g)*> fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "[{:e}, {:e}]", self.value().inf(), self.value().sup())
            }
        }

        impl<$($g)*> Zero for $t {
            fn zero() -> Self {
                <$t>::constant(zero_interval())
            }
            fn is_zero(&self) -> bool {
                self.is_exact_zero()
            }
        }

        impl<$($g)*> One for $t {
            fn one() -> Self {
                <$t>::constant(point(1.0))
            }
        }

        impl<$($g)*> Num for $t {
            type FromStrRadixErr = &'static str;
            /// Parsing a decimal would round: refused rather than enclosed.
            fn from_str_radix(_s: &str, _radix: u32) -> Result<Self, Self::FromStrRadixErr> {
                Err("interval scalars are not parsed from strings")
            }
        }

        impl<$($g)*> Signed for $t {
            fn abs(&self) -> Self {
                self.iabs()
            }
            fn abs_sub(&self, o: &Self) -> Self {
                (*self - *o).imax(Self::zero())
            }
            fn signum(&self) -> Self {
                if self.value().inf() > 0.0 {
                    Self::one()
                } else if self.value().sup() < 0.0 {
                    -Self::one()
                } else if self.is_zero() {
                    Self::zero()
                } else {
                    record_undecided();
                    <$t>::constant(interval_or_entire(-1.0, 1.0))
                }
            }
            fn is_positive(&self) -> bool {
                *self > Self::zero()
            }
            fn is_negative(&self) -> bool {
                *self < Self::zero()
            }
        }



        impl<$($g)*> FromPrimitive for $t {
            fn from_i64(n: i64) -> Option<Self> {
                let x = n as f64;
                Some(<$t>::constant(from_integer(x, x as i64 == n)))
            }
            fn from_u64(n: u64) -> Option<Self> {
                let x = n as f64;
                Some(<$t>::constant(from_integer(x, x as u64 == n)))
            }
            fn from_f64(x: f64) -> Option<Self> {
                (!x.is_nan()).then(|| <$t>::from_f64(x))
            }
            fn from_f32(x: f32) -> Option<Self> {
                (!x.is_nan()).then(|| <$t>::from_f64(x as f64))
            }
        }

        impl<$($g)*> SubsetOf<$t> for $t {
            fn to_superset(&self) -> $t {
                *self
            }
            fn from_superset_unchecked(e: &$t) -> Self {
                *e
            }
            fn is_in_subset(_e: &$t) -> bool {
                true
            }
        }

        /// An f64 is the singleton interval (exact); back, only a singleton is an f64.
        impl<$($g)*> SubsetOf<$t> for f64 {
            fn to_superset(&self) -> $t {
                <$t>::from_f64(*self)
            }
            fn from_superset_unchecked(e: &$t) -> f64 {
                e.value().mid()
            }
            fn is_in_subset(e: &$t) -> bool {
                e.value().is_singleton()
            }
        }

        impl<$($g)*> SubsetOf<$t> for f32 {
            fn to_superset(&self) -> $t {
                <$t>::from_f64(*self as f64)
            }
            fn from_superset_unchecked(e: &$t) -> f32 {
                e.value().mid() as f32
            }
            fn is_in_subset(e: &$t) -> bool {
                e.value().is_singleton() && (e.value().inf() as f32) as f64 == e.value().inf()
            }
        }

        impl<$($g)*> PrimitiveSimdValue for $t {}

        impl<$($g)*> SimdValue for $t {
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

        impl<$($g)*> Field for $t {}


        impl<$($g)*> AbsDiffEq for $t {
            type Epsilon = Self;
            fn default_epsilon() -> Self {
                <$t>::from_f64(f64::EPSILON)
            }
            fn abs_diff_eq(&self, o: &Self, eps: Self) -> bool {
                (*self - *o).iabs() <= eps
            }
        }

        impl<$($g)*> RelativeEq for $t {
            fn default_max_relative() -> Self {
                <$t>::from_f64(f64::EPSILON)
            }
            fn relative_eq(&self, o: &Self, eps: Self, max_rel: Self) -> bool {
                let scale = self.iabs().imax(o.iabs());
                (*self - *o).iabs() <= eps.imax(scale * max_rel)
            }
        }

        impl<$($g)*> UlpsEq for $t {
            fn default_max_ulps() -> u32 {
                4
            }
            fn ulps_eq(&self, o: &Self, eps: Self, _max_ulps: u32) -> bool {
                (*self - *o).iabs() <= eps
            }
        }


        impl<$($g)*> ComplexField for $t {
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
                self.try_isqrt()
            }
        }

        impl<$($g)*> RealField for $t {
            fn is_sign_positive(&self) -> bool {
                self.decided_nonnegative()
            }
            fn is_sign_negative(&self) -> bool {
                if self.value().sup() < 0.0 {
                    true
                } else {
                    if self.value().inf() < 0.0 {
                        record_undecided();
                    }
                    false
                }
            }
            fn copysign(self, sign: Self) -> Self {
                if sign.value().inf() >= 0.0 {
                    self.iabs()
                } else if sign.value().sup() < 0.0 {
                    -self.iabs()
                } else {
                    record_undecided();
                    <$t>::sign_undecided(self.iabs())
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
                Some(<$t>::from_f64(f64::MIN))
            }
            fn max_value() -> Option<Self> {
                Some(<$t>::from_f64(f64::MAX))
            }
            fn pi() -> Self {
                <$t>::constant(Interval::PI)
            }
            fn two_pi() -> Self {
                <$t>::constant(Interval::TAU)
            }
            fn frac_pi_2() -> Self {
                <$t>::constant(Interval::FRAC_PI_2)
            }
            fn frac_pi_3() -> Self {
                <$t>::constant(Interval::FRAC_PI_3)
            }
            fn frac_pi_4() -> Self {
                <$t>::constant(Interval::FRAC_PI_4)
            }
            fn frac_pi_6() -> Self {
                <$t>::constant(Interval::FRAC_PI_6)
            }
            fn frac_pi_8() -> Self {
                <$t>::constant(Interval::FRAC_PI_8)
            }
            fn frac_1_pi() -> Self {
                <$t>::constant(Interval::FRAC_1_PI)
            }
            fn frac_2_pi() -> Self {
                <$t>::constant(Interval::FRAC_2_PI)
            }
            fn frac_2_sqrt_pi() -> Self {
                <$t>::constant(Interval::FRAC_2_SQRT_PI)
            }
            fn e() -> Self {
                <$t>::constant(Interval::E)
            }
            fn log2_e() -> Self {
                <$t>::constant(Interval::LOG2_E)
            }
            fn log10_e() -> Self {
                <$t>::constant(Interval::LOG10_E)
            }
            fn ln_2() -> Self {
                <$t>::constant(Interval::LN_2)
            }
            fn ln_10() -> Self {
                <$t>::constant(Interval::LN_10)
            }
        }
    };
}
pub(super) use enclosure_real_field;

enclosure_real_field!([const N: usize] Ival<N>);

impl<const N: usize> Ival<N> {
    /// The value is the singleton {0} (derivatives are not compared, like `num-dual`).
    fn is_exact_zero(&self) -> bool {
        self.re.is_singleton() && self.re.inf() == 0.0
    }

    /// √ where the value enclosure is ≥ 0, else `None` (and an undecided event when it straddles 0).
    fn try_isqrt(self) -> Option<Self> {
        if self.re.inf() >= 0.0 {
            Some(self.isqrt())
        } else {
            if self.re.sup() >= 0.0 {
                record_undecided();
            }
            None
        }
    }

    /// copysign with an undecided sign: the hull of ±|x|, derivatives unknown.
    fn sign_undecided(a: Self) -> Self {
        Ival {
            re: a.re.convex_hull(-a.re),
            d: [Interval::ENTIRE; N],
        }
    }
}
