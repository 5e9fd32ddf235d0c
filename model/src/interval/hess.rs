//! Interval hyper-dual numbers: value, gradient and Hessian in 12 variables, enclosed over a box — the
//! second-order centred form of the certified region (issue 14, `bounds::certify::second_order`).
//!
//! [`IvHess`] holds enclosures of g(x), ∂_j g(x) and ∂_j∂_k g(x) (j ≤ k, the upper triangle) valid at
//! every point x of a box: seed coordinate i as `IvHess::variable(X_i, i)`. Each operation applies
//! the exact second-order chain rule of its operation to the enclosures of its operands
//! (outward-rounded by inari), so one evaluation over a box B encloses every Hessian of g on B.
//!
//! Why: the first-order interval dual numbers enclose Dh over a box with the dependency of the whole
//! computation (≈ 18× the sampled range of Dh for the chart closed loop, measured by
//! `bounds/examples/region_probe.rs`). The centred form Dh(y) ∈ Dh(0) + Σ_k [∂_k Dh](B) y_k puts the
//! interval-ness of y outside, so its width is Σ_k |∂_k Dh| |y_k| + O(|y|²): asymptotically exact.
//!
//! Soundness rules: those of [`super::Jet2`] — a second-order form needs the function C² on the box,
//! so `abs`, `min`, `max`, `clamp` decided only away from their kink (an *undecided* event
//! otherwise), `sqrt` only of an enclosure > 0 (a *domain* event otherwise), comparisons only when the
//! value enclosures are strictly separated.

use std::cmp::Ordering;
use std::fmt;
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

use approx::{AbsDiffEq, RelativeEq, UlpsEq};
use inari::Interval;
use num_traits::{FromPrimitive, Num, One, Signed, Zero};
use simba::scalar::{ComplexField, Field, RealField, SubsetOf};
use simba::simd::{PrimitiveSimdValue, SimdValue};

use super::jet::second_order_kinks;
use super::ops::{decide, decided_cmp, enclosure_order, zero_interval};
use super::traits::{enclosure_real_field, from_integer, interval_or_entire, unsupported};
use super::{point, record_domain, record_undecided, record_unsupported};

/// The number of variables.
pub const HESS_DIM: usize = 12;
/// The number of Hessian entries kept (the upper triangle with the diagonal).
pub const HESS_ENTRIES: usize = HESS_DIM * (HESS_DIM + 1) / 2;

/// The position of ∂_j∂_k (j ≤ k) in [`IvHess::h`].
pub const fn hess_index(j: usize, k: usize) -> usize {
    let (j, k) = if j <= k { (j, k) } else { (k, j) };
    j * HESS_DIM - j * (j + 1) / 2 + k
}

/// (j, k) of every Hessian entry, in storage order.
const PAIRS: [(usize, usize); HESS_ENTRIES] = {
    let mut p = [(0, 0); HESS_ENTRIES];
    let mut n = 0;
    let mut j = 0;
    while j < HESS_DIM {
        let mut k = j;
        while k < HESS_DIM {
            p[n] = (j, k);
            n += 1;
            k += 1;
        }
        j += 1;
    }
    p
};

/// Enclosures of g, ∇g and the upper triangle of ∇²g over a box.
#[derive(Clone, Copy, Debug)]
pub struct IvHess {
    /// g(x).
    pub v: Interval,
    /// ∂_j g(x).
    pub g: [Interval; HESS_DIM],
    /// ∂_j∂_k g(x), j ≤ k, at [`hess_index`].
    pub h: [Interval; HESS_ENTRIES],
    /// Every derivative is the singleton {0} (a constant): the products skip its terms.
    constant: bool,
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

impl IvHess {
    /// A constant.
    pub fn constant(x: Interval) -> Self {
        IvHess {
            v: x,
            g: [zero(); HESS_DIM],
            h: [zero(); HESS_ENTRIES],
            constant: true,
        }
    }

    /// The singleton constant {x}.
    pub fn from_f64(x: f64) -> Self {
        Self::constant(point(x))
    }

    /// The coordinate x_i ranging over `x`.
    pub fn variable(x: Interval, i: usize) -> Self {
        let mut s = Self::constant(x);
        s.g[i] = point(1.0);
        s.constant = false;
        s
    }

    /// The value enclosure.
    pub fn value(&self) -> Interval {
        self.v
    }

    /// The enclosure of ∂_j∂_k g.
    pub fn second(&self, j: usize, k: usize) -> Interval {
        self.h[hess_index(j, k)]
    }

    /// True if every part is non-empty and bounded.
    pub fn is_bounded(&self) -> bool {
        let ok = |i: &Interval| !i.is_empty() && i.inf().is_finite() && i.sup().is_finite();
        ok(&self.v) && self.g.iter().all(ok) && self.h.iter().all(ok)
    }

    /// The entire line everywhere.
    pub(crate) fn entire() -> Self {
        IvHess {
            v: Interval::ENTIRE,
            g: [Interval::ENTIRE; HESS_DIM],
            h: [Interval::ENTIRE; HESS_ENTRIES],
            constant: false,
        }
    }

    /// The value kept, every derivative unknown (a kink inside the box).
    fn value_only(v: Interval) -> Self {
        IvHess {
            v,
            ..Self::entire()
        }
    }

    /// A function with no sound enclosure here.
    pub fn unsupported(self) -> Self {
        record_unsupported();
        IvHess::entire()
    }

    /// Every part scaled by the interval s (s a constant factor).
    fn scaled(self, s: Interval) -> Self {
        IvHess {
            v: self.v * s,
            g: self.g.map(|x| x * s),
            h: self.h.map(|x| x * s),
            constant: self.constant,
        }
    }

    /// The composition φ∘self for a C² scalar φ with φ(v) ∋ `f0`, φ'(v) ∋ `f1`, φ''(v) ∋ `f2` on the
    /// value enclosure: ∂_j = φ' ∂_j, ∂_jk = φ'' ∂_j ∂_k + φ' ∂_jk.
    fn compose(self, f0: Interval, f1: Interval, f2: Interval) -> Self {
        if self.constant {
            return Self::constant(f0);
        }
        let g = self.g.map(|x| f1 * x);
        let h = std::array::from_fn(|n| {
            let (j, k) = PAIRS[n];
            f2 * self.g[j] * self.g[k] + f1 * self.h[n]
        });
        IvHess {
            v: f0,
            g,
            h,
            constant: false,
        }
    }

    /// x².
    pub fn isqr(self) -> Self {
        let two = point(2.0);
        self.compose(self.v.sqr(), two * self.v, two)
    }

    /// √x; a domain event unless the value enclosure is > 0 on the box.
    pub fn isqrt(self) -> Self {
        if self.v.is_empty() || self.v.inf() <= 0.0 {
            record_domain();
        }
        let r0 = check(self.v.sqrt());
        let f1 = point(0.5) / r0;
        // φ'' = −¼ x^{−3/2} = −½ φ'/x … written −f1/(2x) with x = r0².
        let f2 = -(f1 / (point(2.0) * self.v));
        self.compose(r0, f1, f2)
    }

    /// 1/x; a domain event if the value enclosure contains 0.
    pub fn irecip(self) -> Self {
        if self.v.contains(0.0) {
            record_domain();
        }
        let r = check(point(1.0) / self.v);
        let f1 = -r.sqr();
        let f2 = point(2.0) * r * r.sqr();
        self.compose(r, f1, f2)
    }

    /// Value and every derivative are the singleton {0}.
    fn is_exact_zero(&self) -> bool {
        let z = |i: &Interval| i.is_singleton() && i.inf() == 0.0;
        z(&self.v) && self.g.iter().all(z) && self.h.iter().all(z)
    }
}

second_order_kinks!(IvHess);

impl Add for IvHess {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        IvHess {
            v: self.v + o.v,
            g: std::array::from_fn(|j| self.g[j] + o.g[j]),
            h: std::array::from_fn(|n| self.h[n] + o.h[n]),
            constant: self.constant && o.constant,
        }
    }
}

impl Sub for IvHess {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}

impl Neg for IvHess {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        IvHess {
            v: -self.v,
            g: self.g.map(|x| -x),
            h: self.h.map(|x| -x),
            constant: self.constant,
        }
    }
}

impl Mul for IvHess {
    type Output = Self;
    /// ∂_j(ab) = a ∂_j b + ∂_j a b, ∂_jk(ab) = a ∂_jk b + ∂_j a ∂_k b + ∂_k a ∂_j b + ∂_jk a b.
    #[inline]
    #[allow(clippy::suspicious_arithmetic_impl)] // the product rule adds
    fn mul(self, o: Self) -> Self {
        if o.constant {
            return self.scaled(o.v);
        }
        if self.constant {
            return o.scaled(self.v);
        }
        IvHess {
            v: self.v * o.v,
            g: std::array::from_fn(|j| self.v * o.g[j] + self.g[j] * o.v),
            h: std::array::from_fn(|n| {
                let (j, k) = PAIRS[n];
                self.v * o.h[n] + self.g[j] * o.g[k] + self.g[k] * o.g[j] + self.h[n] * o.v
            }),
            constant: false,
        }
    }
}

impl Div for IvHess {
    type Output = Self;
    /// a/b = a × (1/b), the reciprocal by [`IvHess::irecip`]'s chain rule; a domain event if b ∋ 0.
    #[inline]
    fn div(self, o: Self) -> Self {
        if o.constant {
            if o.v.contains(0.0) {
                record_domain();
            }
            let r = check(point(1.0) / o.v);
            return IvHess {
                v: check(self.v / o.v),
                ..self.scaled(r)
            };
        }
        self * o.irecip()
    }
}

impl Rem for IvHess {
    type Output = Self;
    fn rem(self, _o: Self) -> Self {
        record_unsupported();
        IvHess::entire()
    }
}

enclosure_order!([] IvHess);
enclosure_real_field!([] IvHess);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interval::interval;

    /// √ is a domain event wherever the value enclosure reaches 0 or below (the chain rule's
    /// φ' = ½ x^{−½} is unbounded there), not only on an empty enclosure: [−1, 4] and [0, 4] record
    /// one, [1, 4] does not.
    #[test]
    fn isqrt_is_a_domain_event_unless_the_box_is_positive() {
        let sqrt_on = |a, b| {
            crate::interval::certified(|| IvHess::variable(interval(a, b).unwrap(), 0).isqrt())
        };
        for (a, b) in [(-1.0, 4.0), (0.0, 4.0)] {
            let e = sqrt_on(a, b).unwrap_err();
            assert!(e.domain >= 1, "[{a}, {b}]: {e:?}");
        }
        assert!(sqrt_on(1.0, 4.0).is_ok());
    }

    /// A division by a constant encloses the value by the one quotient a/b (one outward rounding),
    /// not by a × (1/b) (two): at a = 7, b = 3 the value is exactly inari's 7/3.
    #[test]
    fn a_division_by_a_constant_keeps_the_tight_quotient() {
        let a = IvHess::variable(point(7.0), 0);
        let q = a / IvHess::from_f64(3.0);
        assert_eq!(q.v, point(7.0) / point(3.0));
        assert!(
            q.v.wid() > 0.0,
            "7/3 is not a double: the enclosure has width"
        );
    }

    /// A constant factor scales the value, the gradient and the Hessian alike, on either side and as
    /// a divisor: with f = x0² at x0 = 2, (3f)' = 12, (3f)'' = 6, (f/4)' = 1, (f/4)'' = ½.
    #[test]
    fn a_constant_factor_scales_every_part() {
        let x = IvHess::variable(point(2.0), 0);
        let f = x * x;
        for g in [f * IvHess::from_f64(3.0), IvHess::from_f64(3.0) * f] {
            assert!(
                g.g[0].contains(12.0) && g.g[0].wid() < 1e-12,
                "{:?}",
                g.g[0]
            );
            assert!(g.second(0, 0).contains(6.0) && g.second(0, 0).wid() < 1e-12);
        }
        let q = f / IvHess::from_f64(4.0);
        assert!(q.g[0].contains(1.0) && q.g[0].wid() < 1e-12, "{:?}", q.g[0]);
        assert!(q.second(0, 0).contains(0.5) && q.second(0, 0).wid() < 1e-12);
    }

    #[test]
    fn the_index_enumerates_the_upper_triangle_in_storage_order() {
        for (n, &(j, k)) in PAIRS.iter().enumerate() {
            assert_eq!(hess_index(j, k), n);
            assert_eq!(hess_index(k, j), n);
        }
    }

    /// g(x, y) = x² y / (1 + y²) + √(x + 3): the exact derivatives at a point lie in the enclosures over
    /// a box around it, and are not all enclosed by a deliberately wrong (sign-flipped) chain rule.
    #[test]
    fn second_derivatives_of_a_rational_function_are_enclosed() {
        let g = |x: IvHess, y: IvHess| {
            x.isqr() * y / (IvHess::from_f64(1.0) + y.isqr()) + (x + IvHess::from_f64(3.0)).isqrt()
        };
        let (x0, y0) = (0.7, -0.4);
        let bx = interval(x0 - 0.01, x0 + 0.01).unwrap();
        let by = interval(y0 - 0.01, y0 + 0.01).unwrap();
        let r = g(IvHess::variable(bx, 0), IvHess::variable(by, 1));
        let d = 1.0 + y0 * y0;
        let s = (x0 + 3.0f64).sqrt();
        let exact = [
            (0, 0, 2.0 * y0 / d - 0.25 / (s * s * s)),
            (0, 1, 2.0 * x0 * (1.0 - y0 * y0) / (d * d)),
            (
                1,
                1,
                x0 * x0 * (2.0 * y0 * y0 * y0 - 6.0 * y0) / (d * d * d),
            ),
        ];
        for (j, k, e) in exact {
            assert!(
                r.second(j, k).contains(e),
                "∂{j}∂{k}: {e} ∉ {:?}",
                r.second(j, k)
            );
        }
        assert!(r.g[0].contains(2.0 * x0 * y0 / d + 0.5 / s));
        // Negative control: ∂1∂1 with the sign of its second term flipped is not enclosed.
        let wrong = x0 * x0 * (2.0 * y0 * y0 * y0 + 6.0 * y0) / (d * d * d);
        assert!(!r.second(1, 1).contains(wrong));
    }

    /// At a thin point the enclosures are tight and hold the hyper-dual partials (f64, so within 1e-12
    /// relative): g(x, y) = (x − y) x / (1 + y²) − √(x + 3) / 2 — a difference, a division by a
    /// non-constant and by a constant, a square root.
    #[test]
    fn thin_hessians_hold_the_hyper_dual_partials_tightly() {
        use num_dual::HyperDual64;
        let g_iv = |x: IvHess, y: IvHess| {
            (x - y) * x / (IvHess::from_f64(1.0) + y.isqr())
                - (x + IvHess::from_f64(3.0)).isqrt() / IvHess::from_f64(2.0)
        };
        let g_hd = |x: HyperDual64, y: HyperDual64| {
            (x - y) * x / (HyperDual64::from(1.0) + y * y)
                - nalgebra::ComplexField::sqrt(x + HyperDual64::from(3.0)) / HyperDual64::from(2.0)
        };
        let near = |i: Interval, v: f64, what: &str| {
            let tol = 1e-12 * v.abs().max(1.0);
            assert!(
                i.inf() - tol <= v && v <= i.sup() + tol && i.wid() <= tol,
                "{what}: {v} vs {i:?}"
            );
        };
        for (x0, y0) in [(0.7, -0.4), (-1.5, 2.0), (3.0, 0.1)] {
            let r = g_iv(
                IvHess::variable(point(x0), 0),
                IvHess::variable(point(y0), 1),
            );
            let hd = |ax: [f64; 2], ay: [f64; 2]| {
                g_hd(
                    HyperDual64::new(x0, ax[0], ax[1], 0.0),
                    HyperDual64::new(y0, ay[0], ay[1], 0.0),
                )
            };
            let (xx, xy, yy) = (
                hd([1.0, 1.0], [0.0, 0.0]),
                hd([1.0, 0.0], [0.0, 1.0]),
                hd([0.0, 0.0], [1.0, 1.0]),
            );
            near(r.v, xx.re, "g");
            near(r.g[0], xx.eps1, "∂x");
            near(r.g[1], yy.eps1, "∂y");
            near(r.second(0, 0), xx.eps1eps2, "∂x∂x");
            near(r.second(0, 1), xy.eps1eps2, "∂x∂y");
            near(r.second(1, 1), yy.eps1eps2, "∂y∂y");
        }
    }

    /// `is_bounded` needs every part bounded; a kink keeps the value enclosure (|x| over the box) and
    /// voids only the derivatives; |0| of the exact constant 0 is no kink (no event).
    #[test]
    fn kinks_keep_the_value_and_exact_zero_is_not_a_kink() {
        let x = IvHess::variable(interval(0.5, 1.0).unwrap(), 0);
        assert!(x.is_bounded());
        for part in 0..3 {
            let mut y = x;
            match part {
                0 => y.v = Interval::ENTIRE,
                1 => y.g[3] = Interval::ENTIRE,
                _ => y.h[5] = Interval::ENTIRE,
            }
            assert!(!y.is_bounded(), "part {part}");
        }
        // Unbounded above only is unbounded too.
        let mut half = x;
        half.v = interval(1.0, f64::INFINITY).unwrap();
        assert!(!half.is_bounded());
        // A box that only touches 0 is a kink (not the exact constant 0).
        let touching = IvHess::variable(interval(0.0, 0.2).unwrap(), 0);
        assert!(crate::interval::certified(|| touching.iabs()).is_err());
        let across = IvHess::variable(interval(-0.1, 0.2).unwrap(), 0).iabs();
        assert!(!across.is_bounded());
        assert_eq!((across.v.inf(), across.v.sup()), (0.0, 0.2));
        let zero = crate::interval::certified(|| IvHess::from_f64(0.0).iabs()).unwrap();
        assert!(zero.v.is_singleton() && zero.v.inf() == 0.0 && zero.is_bounded());
    }

    #[test]
    fn a_kink_inside_the_box_voids_the_evaluation() {
        let x = IvHess::variable(interval(-0.1, 0.2).unwrap(), 0);
        let r = crate::interval::certified(|| x.iabs() * x);
        assert!(r.is_err(), "|x| across 0 has no second derivative");
        let r = crate::interval::certified(|| (x + IvHess::from_f64(1.0)).iabs() * x);
        assert!(r.is_ok());
    }
}
