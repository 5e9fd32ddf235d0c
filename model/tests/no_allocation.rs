//! The hot paths never touch the heap: a counting global allocator proves it.

use model::integrator::rkmk4_step;
use model::so3::exp_so3;
use model::{HoverController, Reference, State};
use nalgebra::Vector3;

#[path = "common/counting.rs"]
mod counting;
use counting::{Counting, count};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn controller_step_and_rk4_step_do_not_allocate() {
    let ctrl = HoverController::thesis();
    let reference = Reference::hover_at(Vector3::new(15.0, 10.0, 20.0));
    let mut s = State {
        p: Vector3::new(1.0, -0.5, 2.0),
        v: Vector3::new(0.3, 0.1, 0.0),
        r: exp_so3(&Vector3::new(0.2, 0.1, -0.3)),
        omega: Vector3::new(0.1, 0.2, 0.0),
    };
    let before = count();
    for _ in 0..1000 {
        let u = ctrl.control(&s, &reference);
        s = rkmk4_step(&s, 0.002, |x| ctrl.plant.derivative(x, &u));
    }
    let after = count();
    assert_eq!(after - before, 0, "the closed-loop step allocated");
    // Negative control: the counter does see a heap allocation.
    let v: Vec<u8> = Vec::with_capacity(16);
    assert!(count() > after);
    drop(v);
}
