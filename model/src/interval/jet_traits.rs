//! The trait glue that makes [`Jet2`] a `nalgebra::RealField` (hence a [`crate::Real`]): the one
//! glue of `traits` ([`super::traits::enclosure_real_field`]), and the three operations in which a
//! second-order jet differs from an interval dual number.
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
use super::ops::zero_interval;
use super::traits::{enclosure_real_field, from_integer, interval_or_entire, unsupported};
use super::{point, record_undecided};

enclosure_real_field!([] Jet2);

impl Jet2 {
    /// Value and both derivatives are the singleton {0}.
    fn is_exact_zero(&self) -> bool {
        [self.v, self.d1, self.d2]
            .iter()
            .all(|i| i.is_singleton() && i.inf() == 0.0)
    }

    /// √ only where the value enclosure is > 0: the second-order form needs √ differentiable on the
    /// whole box, so an enclosure reaching 0 gives `None` (and an undecided event when it straddles).
    fn try_isqrt(self) -> Option<Self> {
        if self.v.inf() > 0.0 {
            Some(self.isqrt())
        } else {
            if self.v.sup() >= 0.0 {
                record_undecided();
            }
            None
        }
    }

    /// copysign with an undecided sign: the hull of ±|x|, derivatives unknown.
    fn sign_undecided(a: Self) -> Self {
        Jet2 {
            v: a.v.convex_hull(-a.v),
            d1: Interval::ENTIRE,
            d2: Interval::ENTIRE,
        }
    }
}
