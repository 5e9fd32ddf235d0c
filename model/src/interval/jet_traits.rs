//! The trait glue that makes [`Jet2`] a `nalgebra::RealField` (hence a [`crate::Real`]).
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

use super::jet::Jet2;
use super::{point, record_undecided};

impl fmt::Display for Jet2 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{:e}, {:e}]", self.v.inf(), self.v.sup())
    }
}

impl Zero for Jet2 {
    fn zero() -> Self {
        Jet2::constant(point(0.0))
    }
    fn is_zero(&self) -> bool {
        [self.v, self.d1, self.d2]
            .iter()
            .all(|i| i.is_singleton() && i.inf() == 0.0)
    }
}

impl One for Jet2 {
    fn one() -> Self {
        Jet2::constant(point(1.0))
    }
}

impl Num for Jet2 {
    type FromStrRadixErr = &'static str;
    /// Parsing a decimal would round: refused rather than enclosed.
    fn from_str_radix(_s: &str, _radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        Err("interval scalars are not parsed from strings")
    }
}

impl Signed for Jet2 {
    fn abs(&self) -> Self {
        self.jabs()
    }
    fn abs_sub(&self, o: &Self) -> Self {
        (*self - *o).jmax(Self::zero())
    }
    fn signum(&self) -> Self {
        if self.v.inf() > 0.0 {
            Self::one()
        } else if self.v.sup() < 0.0 {
            -Self::one()
        } else if self.is_zero() {
            Self::zero()
        } else {
            record_undecided();
            Jet2::constant(interval_or_entire(-1.0, 1.0))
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

impl FromPrimitive for Jet2 {
    fn from_i64(n: i64) -> Option<Self> {
        let x = n as f64;
        Some(Jet2::constant(from_integer(x, x as i64 == n)))
    }
    fn from_u64(n: u64) -> Option<Self> {
        let x = n as f64;
        Some(Jet2::constant(from_integer(x, x as u64 == n)))
    }
    fn from_f64(x: f64) -> Option<Self> {
        (!x.is_nan()).then(|| Jet2::from_f64(x))
    }
    fn from_f32(x: f32) -> Option<Self> {
        (!x.is_nan()).then(|| Jet2::from_f64(x as f64))
    }
}

impl SubsetOf<Jet2> for Jet2 {
    fn to_superset(&self) -> Jet2 {
        *self
    }
    fn from_superset_unchecked(e: &Jet2) -> Self {
        *e
    }
    fn is_in_subset(_e: &Jet2) -> bool {
        true
    }
}

/// An f64 is the singleton interval (exact); back, only a singleton is an f64.
impl SubsetOf<Jet2> for f64 {
    fn to_superset(&self) -> Jet2 {
        Jet2::from_f64(*self)
    }
    fn from_superset_unchecked(e: &Jet2) -> f64 {
        e.v.mid()
    }
    fn is_in_subset(e: &Jet2) -> bool {
        e.v.is_singleton()
    }
}

impl SubsetOf<Jet2> for f32 {
    fn to_superset(&self) -> Jet2 {
        Jet2::from_f64(*self as f64)
    }
    fn from_superset_unchecked(e: &Jet2) -> f32 {
        e.v.mid() as f32
    }
    fn is_in_subset(e: &Jet2) -> bool {
        e.v.is_singleton() && (e.v.inf() as f32) as f64 == e.v.inf()
    }
}

impl PrimitiveSimdValue for Jet2 {}

impl SimdValue for Jet2 {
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

impl Field for Jet2 {}

/// |a − b| ≤ ε decided by the enclosures (undecided event otherwise).
fn decided_close(a: &Jet2, b: &Jet2, eps: &Jet2) -> bool {
    (*a - *b).jabs() <= *eps
}

impl AbsDiffEq for Jet2 {
    type Epsilon = Self;
    fn default_epsilon() -> Self {
        Jet2::from_f64(f64::EPSILON)
    }
    fn abs_diff_eq(&self, o: &Self, eps: Self) -> bool {
        decided_close(self, o, &eps)
    }
}

impl RelativeEq for Jet2 {
    fn default_max_relative() -> Self {
        Jet2::from_f64(f64::EPSILON)
    }
    fn relative_eq(&self, o: &Self, eps: Self, max_rel: Self) -> bool {
        let scale = self.jabs().jmax(o.jabs());
        decided_close(self, o, &eps.jmax(scale * max_rel))
    }
}

impl UlpsEq for Jet2 {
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

impl ComplexField for Jet2 {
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
        self.jabs()
    }
    fn modulus_squared(self) -> Self {
        self.jsqr()
    }
    fn argument(self) -> Self {
        self.unsupported()
    }
    fn norm1(self) -> Self {
        self.jabs()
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
        self.jabs()
    }
    fn hypot(self, other: Self) -> Self {
        (self.jsqr() + other.jsqr()).jsqrt()
    }
    fn recip(self) -> Self {
        self.jrecip()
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
        self.jsqrt()
    }
    fn powi(self, n: i32) -> Self {
        self.jpowi(n)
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
        if self.v.inf() > 0.0 {
            Some(self.jsqrt())
        } else {
            if self.v.sup() >= 0.0 {
                record_undecided();
            }
            None
        }
    }
}

impl RealField for Jet2 {
    fn is_sign_positive(&self) -> bool {
        self.decided_nonnegative()
    }
    fn is_sign_negative(&self) -> bool {
        if self.v.sup() < 0.0 {
            true
        } else {
            if self.v.inf() < 0.0 {
                record_undecided();
            }
            false
        }
    }
    fn copysign(self, sign: Self) -> Self {
        if sign.v.inf() >= 0.0 {
            self.jabs()
        } else if sign.v.sup() < 0.0 {
            -self.jabs()
        } else {
            record_undecided();
            let a = self.jabs();
            Jet2 {
                v: a.v.convex_hull(-a.v),
                d1: Interval::ENTIRE,
                d2: Interval::ENTIRE,
            }
        }
    }
    fn max(self, o: Self) -> Self {
        self.jmax(o)
    }
    fn min(self, o: Self) -> Self {
        self.jmin(o)
    }
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.jmin(hi).jmax(lo)
    }
    fn atan2(self, _o: Self) -> Self {
        self.unsupported()
    }
    fn min_value() -> Option<Self> {
        Some(Jet2::from_f64(f64::MIN))
    }
    fn max_value() -> Option<Self> {
        Some(Jet2::from_f64(f64::MAX))
    }
    fn pi() -> Self {
        Jet2::constant(Interval::PI)
    }
    fn two_pi() -> Self {
        Jet2::constant(Interval::TAU)
    }
    fn frac_pi_2() -> Self {
        Jet2::constant(Interval::FRAC_PI_2)
    }
    fn frac_pi_3() -> Self {
        Jet2::constant(Interval::FRAC_PI_3)
    }
    fn frac_pi_4() -> Self {
        Jet2::constant(Interval::FRAC_PI_4)
    }
    fn frac_pi_6() -> Self {
        Jet2::constant(Interval::FRAC_PI_6)
    }
    fn frac_pi_8() -> Self {
        Jet2::constant(Interval::FRAC_PI_8)
    }
    fn frac_1_pi() -> Self {
        Jet2::constant(Interval::FRAC_1_PI)
    }
    fn frac_2_pi() -> Self {
        Jet2::constant(Interval::FRAC_2_PI)
    }
    fn frac_2_sqrt_pi() -> Self {
        Jet2::constant(Interval::FRAC_2_SQRT_PI)
    }
    fn e() -> Self {
        Jet2::constant(Interval::E)
    }
    fn log2_e() -> Self {
        Jet2::constant(Interval::LOG2_E)
    }
    fn log10_e() -> Self {
        Jet2::constant(Interval::LOG10_E)
    }
    fn ln_2() -> Self {
        Jet2::constant(Interval::LN_2)
    }
    fn ln_10() -> Self {
        Jet2::constant(Interval::LN_10)
    }
}
