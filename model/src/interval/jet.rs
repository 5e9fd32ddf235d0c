//! A second-order interval Taylor jet in one direction, for the second-order (centred) forms of the
//! certified region (issue 14, `bounds::certify::rays`).
//!
//! [`Jet2`] holds enclosures of the Taylor coefficients of s ↦ g(ξ + s u) at s = 0 —
//! `v` ∋ g(ξ), `d1` ∋ Dg(ξ)u, `d2` ∋ ½ D²g(ξ)[u, u] — for every base point ξ and direction u of a
//! box: seed coordinate i as `Jet2::seed(ξ_i, u_i)`. Each operation applies the exact Taylor
//! recurrence of its operation to the enclosures of its operands (outward-rounded by inari), so one
//! evaluation encloses the three coefficients at every (ξ, u) of the box.
//!
//! Soundness rules beyond those of [`super::Ival`]: a second-order Taylor form needs the function to
//! be C² along the segments it is used on, so every non-smooth operation must be decided away from
//! its kink on the whole box: `abs`, `min`, `max`, `clamp` whose operands' enclosures overlap record
//! an *undecided* event (Ival takes a hull of one-sided derivatives there instead), and `sqrt` of an
//! enclosure reaching 0 records a *domain* event. A comparison is decided as for Ival (strictly
//! separated enclosures, else an undecided event); two closed boxes that share a point cannot decide
//! a comparison both ways, so a chain of overlapping boxes covering a segment runs one branch of the
//! code along the whole segment.

use std::cmp::Ordering;
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

use inari::Interval;

use super::ops::{decide, decided_cmp, enclosure_order};
use super::{point, record_domain, record_undecided, record_unsupported};

/// The operations whose second-order form exists only away from a kink, written once for the
/// second-order scalars `$t` ([`Jet2`], [`super::IvHess`]): abs, max, min decided on the whole box (an
/// *undecided* event and unknown derivatives otherwise), √ only of an enclosure > 0, copysign with an
/// undecided sign. `$t` has a value field `v` and the methods `value_only`, `is_exact_zero`, `isqrt`.
macro_rules! second_order_kinks {
    ($t:ty) => {
        impl $t {
            /// |x| where the sign is decided on the box; an undecided event otherwise (a kink).
            pub fn iabs(self) -> Self {
                if self.v.inf() > 0.0 || (self.v.inf() >= 0.0 && self.is_exact_zero()) {
                    self
                } else if self.v.sup() < 0.0 {
                    -self
                } else {
                    record_undecided();
                    <$t>::value_only(self.v.abs())
                }
            }

            /// max(a, b) where one operand is decided strictly larger on the box; an undecided event otherwise.
            pub fn imax(self, o: Self) -> Self {
                if self.v.inf() > o.v.sup() {
                    self
                } else if o.v.inf() > self.v.sup() {
                    o
                } else {
                    record_undecided();
                    <$t>::value_only(self.v.max(o.v))
                }
            }

            /// min(a, b), as `imax`.
            pub fn imin(self, o: Self) -> Self {
                -((-self).imax(-o))
            }

            /// √ only where the value enclosure is > 0 (an undecided event when it straddles 0).
            pub(super) fn try_isqrt(self) -> Option<Self> {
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
            pub(super) fn sign_undecided(a: Self) -> Self {
                <$t>::value_only(a.v.convex_hull(-a.v))
            }
        }
    };
}
pub(super) use second_order_kinks;

/// Enclosures of g, Dg·u and ½D²g[u, u] over a box of base points and directions.
#[derive(Clone, Copy, Debug)]
pub struct Jet2 {
    /// The value g(ξ).
    pub v: Interval,
    /// The first Taylor coefficient Dg(ξ) u.
    pub d1: Interval,
    /// The second Taylor coefficient ½ D²g(ξ)[u, u].
    pub d2: Interval,
}

fn zero() -> Interval {
    point(0.0)
}

/// Records a domain event when an enclosure came out empty.
fn check(i: Interval) -> Interval {
    if i.is_empty() {
        record_domain();
    }
    i
}

impl Jet2 {
    /// A constant.
    pub fn constant(x: Interval) -> Self {
        Jet2 {
            v: x,
            d1: zero(),
            d2: zero(),
        }
    }

    /// The singleton constant {x}.
    pub fn from_f64(x: f64) -> Self {
        Self::constant(point(x))
    }

    /// An input coordinate: base point ranging over `x`, direction component over `u`.
    pub fn seed(x: Interval, u: Interval) -> Self {
        Jet2 {
            v: x,
            d1: u,
            d2: zero(),
        }
    }

    /// The value enclosure.
    pub fn value(&self) -> Interval {
        self.v
    }

    /// True if every part is non-empty and bounded.
    pub fn is_bounded(&self) -> bool {
        let ok = |i: &Interval| !i.is_empty() && i.inf().is_finite() && i.sup().is_finite();
        ok(&self.v) && ok(&self.d1) && ok(&self.d2)
    }

    /// The entire line everywhere.
    pub(crate) fn entire() -> Self {
        Jet2 {
            v: Interval::ENTIRE,
            d1: Interval::ENTIRE,
            d2: Interval::ENTIRE,
        }
    }

    /// A function with no sound enclosure here.
    pub fn unsupported(self) -> Self {
        record_unsupported();
        Jet2::entire()
    }

    /// x²: (v², 2 v d1, 2 v d2 + d1²).
    pub fn isqr(self) -> Self {
        let two = point(2.0);
        Jet2 {
            v: self.v.sqr(),
            d1: two * self.v * self.d1,
            d2: two * self.v * self.d2 + self.d1.sqr(),
        }
    }

    /// √x: r0 = √v, r1 = d1/(2 r0), r2 = (d2 − r1²)/(2 r0); a domain event unless v > 0 on the box.
    pub fn isqrt(self) -> Self {
        if self.v.is_empty() || self.v.inf() <= 0.0 {
            record_domain();
        }
        let r0 = check(self.v.sqrt());
        let two_r0 = point(2.0) * r0;
        let r1 = self.d1 / two_r0;
        let r2 = (self.d2 - r1.sqr()) / two_r0;
        Jet2 {
            v: r0,
            d1: r1,
            d2: r2,
        }
    }

    /// 1/x.
    pub fn irecip(self) -> Self {
        Jet2::from_f64(1.0) / self
    }

    /// The value kept, both derivatives unknown (a kink inside the box).
    fn value_only(v: Interval) -> Self {
        Jet2 {
            v,
            d1: Interval::ENTIRE,
            d2: Interval::ENTIRE,
        }
    }
}

second_order_kinks!(Jet2);

impl Add for Jet2 {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Jet2 {
            v: self.v + o.v,
            d1: self.d1 + o.d1,
            d2: self.d2 + o.d2,
        }
    }
}

impl Sub for Jet2 {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Jet2 {
            v: self.v - o.v,
            d1: self.d1 - o.d1,
            d2: self.d2 - o.d2,
        }
    }
}

impl Neg for Jet2 {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Jet2 {
            v: -self.v,
            d1: -self.d1,
            d2: -self.d2,
        }
    }
}

impl Mul for Jet2 {
    type Output = Self;
    /// (a b)_0 = a0 b0, (a b)_1 = a0 b1 + a1 b0, (a b)_2 = a0 b2 + a1 b1 + a2 b0.
    #[inline]
    fn mul(self, o: Self) -> Self {
        Jet2 {
            v: self.v * o.v,
            d1: self.v * o.d1 + self.d1 * o.v,
            d2: self.v * o.d2 + self.d1 * o.d1 + self.d2 * o.v,
        }
    }
}

impl Div for Jet2 {
    type Output = Self;
    /// q0 = a0/b0, q1 = (a1 − q0 b1)/b0, q2 = (a2 − q0 b2 − q1 b1)/b0 (the enclosure of each
    /// coefficient stands for the coefficient itself at every point); a domain event if b0 ∋ 0.
    #[inline]
    fn div(self, o: Self) -> Self {
        if o.v.contains(0.0) {
            record_domain();
        }
        let q0 = check(self.v / o.v);
        let q1 = (self.d1 - q0 * o.d1) / o.v;
        let q2 = (self.d2 - q0 * o.d2 - q1 * o.d1) / o.v;
        Jet2 {
            v: q0,
            d1: q1,
            d2: q2,
        }
    }
}

impl Rem for Jet2 {
    type Output = Self;
    fn rem(self, _o: Self) -> Self {
        record_unsupported();
        Jet2::entire()
    }
}

enclosure_order!([] Jet2);

#[cfg(test)]
mod tests;
