//! Sound interval arithmetic on the model's own code: an interval scalar and interval dual numbers.
//!
//! [`Ival<N>`] is an interval value (an `inari::Interval`, outward-rounded) together with N interval
//! partial derivatives (forward mode). [`Iv`] = `Ival<0>` is the plain interval scalar; [`IvDual<N>`]
//! encloses a value and its gradient over a box. Both implement `nalgebra::RealField`, hence
//! [`crate::Real`], so the generic controller, plant and chart closed loop run on them unchanged: one
//! evaluation over a box encloses every value (and every partial derivative) the f64 code takes there.
//!
//! Soundness rules (see `docs/certificates.md`):
//! - A comparison an interval cannot decide (overlapping operands) never picks a branch silently: it
//!   returns `false` / `None` and records an *undecided* event in a thread-local counter; a certified
//!   evaluation ([`certified`]) fails if any event was recorded.
//! - Transcendental functions (sin, cos, exp, acos, atan2, powf …) are *unsupported*: they record an
//!   event and return the entire real line. The certification path (the Cayley chart of
//!   [`crate::chart`]) is algebraic + sqrt and never calls them.
//! - Division by an interval containing 0 and sqrt of an interval reaching below 0 record an event.
//! - abs, min, max, clamp are enclosed without branching: the value by inari's set operations, the
//!   derivative, where the kink is inside the box, by the hull of the one-sided derivatives (an
//!   enclosure of Clarke's generalised gradient, which is what the mean-value form needs for a
//!   Lipschitz function).

mod hess;
mod jet;
mod jet_traits;
mod ops;
mod traits;

pub use hess::{HESS_DIM, HESS_ENTRIES, IvHess, hess_index};
pub use jet::Jet2;

use std::cell::Cell;

use inari::Interval;

/// An interval value and N interval partial derivatives.
#[derive(Clone, Copy, Debug)]
pub struct Ival<const N: usize> {
    /// The enclosure of the value.
    pub re: Interval,
    /// The enclosures of the N partial derivatives.
    pub d: [Interval; N],
}

/// The interval scalar (no derivatives).
pub type Iv = Ival<0>;
/// An interval dual number with N partial derivatives.
pub type IvDual<const N: usize> = Ival<N>;

/// Counts of the events that void a certified evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Events {
    /// Comparisons the operands' intervals could not decide.
    pub undecided: u32,
    /// Calls of functions with no sound enclosure here (transcendentals, rounding functions …).
    pub unsupported: u32,
    /// Operations outside their domain on part of the box (division by an interval containing 0,
    /// sqrt of an interval reaching below 0) or that produced an empty or NaN enclosure.
    pub domain: u32,
}

impl Events {
    /// True when no event was recorded.
    pub fn is_clean(&self) -> bool {
        self.undecided == 0 && self.unsupported == 0 && self.domain == 0
    }
}

impl std::fmt::Display for Events {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} undecided comparison(s), {} unsupported function call(s), {} domain event(s)",
            self.undecided, self.unsupported, self.domain
        )
    }
}

thread_local! {
    static EVENTS: Cell<Events> = const { Cell::new(Events { undecided: 0, unsupported: 0, domain: 0 }) };
}

pub(crate) fn record_undecided() {
    EVENTS.with(|e| {
        let mut v = e.get();
        v.undecided = v.undecided.saturating_add(1);
        e.set(v);
    });
}

pub(crate) fn record_unsupported() {
    EVENTS.with(|e| {
        let mut v = e.get();
        v.unsupported = v.unsupported.saturating_add(1);
        e.set(v);
    });
}

pub(crate) fn record_domain() {
    EVENTS.with(|e| {
        let mut v = e.get();
        v.domain = v.domain.saturating_add(1);
        e.set(v);
    });
}

/// The events recorded on this thread since the last [`reset_events`].
pub fn events() -> Events {
    EVENTS.with(|e| e.get())
}

/// Clears this thread's event counters.
pub fn reset_events() {
    EVENTS.with(|e| e.set(Events::default()));
}

/// Runs `f` with fresh event counters; `Ok` only if no event was recorded during it (the counters
/// of an enclosing evaluation are restored and incremented, so nesting is safe).
pub fn certified<R>(f: impl FnOnce() -> R) -> Result<R, Events> {
    let outer = events();
    reset_events();
    let r = f();
    let inner = events();
    EVENTS.with(|e| {
        e.set(Events {
            undecided: outer.undecided.saturating_add(inner.undecided),
            unsupported: outer.unsupported.saturating_add(inner.unsupported),
            domain: outer.domain.saturating_add(inner.domain),
        })
    });
    if inner.is_clean() { Ok(r) } else { Err(inner) }
}

/// The interval [lo, hi] (`None` unless lo ≤ hi, both not NaN).
pub fn interval(lo: f64, hi: f64) -> Option<Interval> {
    Interval::try_from((lo, hi)).ok()
}

/// The singleton interval {x} (x finite or infinite, not NaN).
pub fn point(x: f64) -> Interval {
    Interval::try_from((x, x)).unwrap_or(Interval::ENTIRE)
}

impl<const N: usize> Ival<N> {
    /// A constant: value `x`, zero derivatives.
    pub fn constant(x: Interval) -> Self {
        Ival {
            re: x,
            d: [Interval::try_from((0.0, 0.0)).unwrap(); N],
        }
    }

    /// The singleton constant {x}.
    pub fn from_f64(x: f64) -> Self {
        Self::constant(point(x))
    }

    /// The k-th input variable ranging over `x`: value `x`, derivative e_k.
    pub fn variable(x: Interval, k: usize) -> Self {
        let mut v = Self::constant(x);
        if k < N {
            v.d[k] = point(1.0);
        }
        v
    }

    /// The value enclosure.
    pub fn value(&self) -> Interval {
        self.re
    }

    /// The derivative enclosures.
    pub fn grad(&self) -> [Interval; N] {
        self.d
    }

    /// True if the value enclosure and every derivative enclosure are non-empty and bounded.
    pub fn is_bounded(&self) -> bool {
        let ok = |i: &Interval| !i.is_empty() && i.inf().is_finite() && i.sup().is_finite();
        ok(&self.re) && self.d.iter().all(ok)
    }

    /// The entire real line everywhere (the result of an unsupported operation).
    pub(crate) fn entire() -> Self {
        Ival {
            re: Interval::ENTIRE,
            d: [Interval::ENTIRE; N],
        }
    }
}

/// A box: one interval per coordinate.
pub type IntervalBox<const D: usize> = [Interval; D];

#[cfg(test)]
mod tests;
