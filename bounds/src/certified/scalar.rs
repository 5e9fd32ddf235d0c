//! The small scalar trait the certified claims are written once against: `f64` (sampling, the
//! midpoint test) and [`inari::Interval`] (the sound enclosure). Only +, −, ×, ÷, √, x², |x|,
//! min, max — what inari provides without GMP — so no transcendental function enters.

use inari::Interval;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A real scalar of the certified claims.
pub trait Sc:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// An `f64` constant, taken exactly (every f64 is a dyadic rational).
    fn cst(x: f64) -> Self;
    fn sqrt(self) -> Self;
    fn sqr(self) -> Self;
    fn abs(self) -> Self;
    fn min(self, o: Self) -> Self;
    fn max(self, o: Self) -> Self;
}

impl Sc for f64 {
    fn cst(x: f64) -> Self {
        x
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn sqr(self) -> Self {
        self * self
    }
    fn abs(self) -> Self {
        f64::abs(self)
    }
    fn min(self, o: Self) -> Self {
        f64::min(self, o)
    }
    fn max(self, o: Self) -> Self {
        f64::max(self, o)
    }
}

impl Sc for Interval {
    fn cst(x: f64) -> Self {
        point(x)
    }
    fn sqrt(self) -> Self {
        Interval::sqrt(self)
    }
    fn sqr(self) -> Self {
        Interval::sqr(self)
    }
    fn abs(self) -> Self {
        Interval::abs(self)
    }
    fn min(self, o: Self) -> Self {
        Interval::min(self, o)
    }
    fn max(self, o: Self) -> Self {
        Interval::max(self, o)
    }
}

/// The degenerate interval [x, x]; NaN gives the empty interval (which decides nothing).
pub fn point(x: f64) -> Interval {
    Interval::try_from((x, x)).unwrap_or(Interval::EMPTY)
}

/// [lo, hi]; an inverted or NaN pair gives the empty interval.
pub fn span(lo: f64, hi: f64) -> Interval {
    Interval::try_from((lo, hi)).unwrap_or(Interval::EMPTY)
}

/// x ± r (r ≥ 0), rounded outward: the enclosure of an f64 value known to within r.
pub fn ball(x: f64, r: f64) -> Interval {
    point(x) + span(-r, r)
}

/// λ_min of the symmetric 2×2 [[a, b], [b, d]]: (a + d)/2 − √(((a − d)/2)² + b²).
pub fn lambda_min2<T: Sc>(a: T, b: T, d: T) -> T {
    let h = T::cst(0.5);
    (a + d) * h - ((a - d) * h).sqr().add(b.sqr()).sqrt()
}

/// λ_max of the symmetric 2×2 [[a, b], [b, d]].
pub fn lambda_max2<T: Sc>(a: T, b: T, d: T) -> T {
    let h = T::cst(0.5);
    (a + d) * h + ((a - d) * h).sqr().add(b.sqr()).sqrt()
}

/// ‖M‖₂ of a 2×2 [[a, b], [c, d]]: √λ_max(MᵀM).
pub fn operator_norm2<T: Sc>(a: T, b: T, c: T, d: T) -> T {
    let (p, q, r) = (a * a + c * c, a * b + c * d, b * b + d * d);
    lambda_max2(p, q, r).max(T::cst(0.0)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interval_eigenvalues_enclose_f64_ones() {
        let (a, b, d) = (2.0, -0.7, 0.3);
        let lo = lambda_min2(point(a), point(b), point(d));
        let hi = lambda_max2(point(a), point(b), point(d));
        assert!(lo.contains(lambda_min2(a, b, d)) && hi.contains(lambda_max2(a, b, d)));
        let m = nalgebra::Matrix2::new(a, b, d, 1.5);
        let n = operator_norm2(point(a), point(b), point(d), point(1.5));
        assert!(n.contains(m.svd(false, false).singular_values.max()));
    }

    #[test]
    fn ball_is_outward() {
        let b = ball(0.1, 1e-17);
        assert!(b.inf() < 0.1 && b.sup() > 0.1);
        assert!(point(f64::NAN).is_empty());
    }
}
