//! The closed loop in whitened coordinates y = Lᵀ x, where V(x) = xᵀ L Lᵀ x = ‖y‖²: the sublevel sets of
//! V are balls, so boxes cover them without the waste of a skewed ellipsoid.
//!
//! h(y) = Lᵀ f(L⁻ᵀ y), with x = L⁻ᵀ y computed by back substitution in the scalar itself (so the interval
//! dual numbers carry ∂x/∂y = L⁻ᵀ exactly as far as rounding allows).

use inari::Interval;
use model::Real;
use model::chart::{ChartLoop, IntervalMatrix, chart_field};
use model::interval::{Events, Iv, IvDual, certified};
use model::{HoverController, Reference};
use nalgebra::{Matrix3, SVector};

use super::imat::Mat;

/// x = L⁻ᵀ y for the upper-triangular Lᵀ (`lt`), by back substitution.
pub fn x_of_y<T: Real>(lt: &Mat, y: &SVector<T, 12>) -> SVector<T, 12> {
    let mut x = SVector::<T, 12>::zeros();
    for i in (0..12).rev() {
        let mut acc = y[i];
        for j in i + 1..12 {
            acc -= model::lift::<T>(lt[(i, j)]) * x[j];
        }
        x[i] = acc / model::lift::<T>(lt[(i, i)]);
    }
    x
}

/// Lᵀ v.
fn lt_times<T: Real>(lt: &Mat, v: &SVector<T, 12>) -> SVector<T, 12> {
    SVector::from_fn(|i, _| {
        (i..12).fold(T::zero(), |acc, j| {
            acc + model::lift::<T>(lt[(i, j)]) * v[j]
        })
    })
}

/// The chart closed loop seen in whitened coordinates.
#[derive(Clone, Debug)]
pub struct Whitened<'a> {
    /// The chart closed loop.
    pub chart: &'a ChartLoop,
    /// Lᵀ (upper triangular, positive diagonal).
    pub lt: Mat,
}

impl Whitened<'_> {
    /// An enclosure of {h(y) : y ∈ Y}.
    pub fn h_enclosure(&self, y: &[Interval; 12]) -> Result<[Interval; 12], Events> {
        let yv = SVector::<Iv, 12>::from_fn(|i, _| Iv::constant(y[i]));
        let h = certified(|| {
            let x = x_of_y(&self.lt, &yv);
            lt_times(&self.lt, &self.chart.interval_field(&x))
        })?;
        Ok(std::array::from_fn(|i| h[i].re))
    }

    /// An enclosure of {Lᵀx : x ∈ X}: the whitened box of a chart box.
    pub fn y_enclosure(&self, x: &[Interval; 12]) -> [Interval; 12] {
        let xv = SVector::<Iv, 12>::from_fn(|i, _| Iv::constant(x[i]));
        let y = lt_times(&self.lt, &xv);
        std::array::from_fn(|i| y[i].re)
    }

    /// An enclosure of {Dh(y) : y ∈ Y}.
    pub fn dh_enclosure(&self, y: &[Interval; 12]) -> Result<IntervalMatrix, Events> {
        let yv = SVector::<IvDual<12>, 12>::from_fn(|i, _| IvDual::variable(y[i], i));
        let h = certified(|| {
            let x = x_of_y(&self.lt, &yv);
            lt_times(&self.lt, &self.chart.dual_field(&x))
        })?;
        Ok(std::array::from_fn(|i| h[i].d))
    }

    /// h in f64.
    pub fn h(&self, y: &SVector<f64, 12>) -> SVector<f64, 12> {
        let x = x_of_y(&self.lt, y);
        lt_times(&self.lt, &self.chart.field(&x))
    }
}

/// The whitened closed loop cast once to a scalar T (the second-order scalars `Jet2`, `IvHess`, whose
/// constants are worth casting once rather than per evaluation).
pub struct CastLoop<T: Real> {
    controller: HoverController<T>,
    reference: Reference<T>,
    r_eq: Matrix3<T>,
    lt: Mat,
}

impl<T: Real> CastLoop<T> {
    /// The whitened loop `w` in T.
    pub fn new(w: &Whitened<'_>) -> Self {
        CastLoop {
            controller: w.chart.controller.cast(),
            reference: w.chart.reference.cast(),
            r_eq: w.chart.r_eq.map(model::lift),
            lt: w.lt,
        }
    }

    /// h(y) = Lᵀ f(L⁻ᵀ y) in T, as a certified evaluation (the events that void it, if any).
    pub fn h(&self, y: &SVector<T, 12>) -> Result<[T; 12], Events> {
        let h = certified(|| {
            let x = x_of_y(&self.lt, y);
            let f = chart_field(&self.controller, &self.reference, &self.r_eq, &x);
            lt_times(&self.lt, &f)
        })?;
        Ok(std::array::from_fn(|i| h[i]))
    }
}
