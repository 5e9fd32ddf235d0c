//! The trait glue that makes [`Jet2`] a `nalgebra::RealField` (hence a [`crate::Real`]): the one
//! glue of `traits` ([`super::traits::enclosure_real_field`]) and `is_exact_zero`; the operations in which a
//! second-order jet differs from an interval dual number are `super::jet::second_order_kinks`.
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
    pub(super) fn is_exact_zero(&self) -> bool {
        [self.v, self.d1, self.d2]
            .iter()
            .all(|i| i.is_singleton() && i.inf() == 0.0)
    }
}
