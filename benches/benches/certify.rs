//! Issue 14: one interval closed-loop evaluation (and one interval-dual Jacobian enclosure) against the
//! f64 evaluation, in the Cayley chart, and one interval hyper-dual Hessian enclosure (the
//! second-order boxes of the region).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use model::chart::ChartLoop;
use model::interval::{IvHess, interval};
use model::{HoverController, Reference};
use nalgebra::{SVector, Vector3};

fn bench(c: &mut Criterion) {
    let l = ChartLoop::new(
        &HoverController::thesis(),
        &Reference::hover_at(Vector3::zeros()),
    );
    let x = SVector::<f64, 12>::from_fn(|i, _| 0.01 * (i as f64 + 1.0));
    let b: [inari::Interval; 12] =
        std::array::from_fn(|i| interval(x[i] - 1e-3, x[i] + 1e-3).unwrap());
    let mut g = c.benchmark_group("chart_closed_loop");
    g.bench_function("f64", |bn| bn.iter(|| l.field(black_box(&x))));
    g.bench_function("interval", |bn| {
        bn.iter(|| l.field_enclosure(black_box(&b)))
    });
    g.bench_function("interval_dual12_jacobian", |bn| {
        bn.iter(|| l.jacobian_enclosure(black_box(&b)))
    });
    let (hc, hr, hq): (HoverController<IvHess>, Reference<IvHess>, _) = (
        l.controller.cast(),
        l.reference.cast(),
        l.r_eq.map(model::lift::<IvHess>),
    );
    let xh = SVector::<IvHess, 12>::from_fn(|i, _| IvHess::variable(b[i], i));
    g.bench_function("interval_hess12_hessian", |bn| {
        bn.iter(|| model::chart::chart_field(&hc, &hr, &hq, black_box(&xh)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
