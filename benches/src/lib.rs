//! Shared fixtures for the criterion benchmarks in `benches/`.

use model::integrator::rkmk4_step;
use model::so3::exp_so3;
use model::{HoverController, Reference, State};
use nalgebra::Vector3;

/// A generic non-hover state of the thesis platform: off the reference, moving, tilted and rotating.
pub fn generic_state() -> State<f64> {
    State {
        p: Vector3::new(1.3, -0.7, 2.1),
        v: Vector3::new(0.4, 0.3, -0.2),
        r: exp_so3(&Vector3::new(0.3, -0.2, 0.4)),
        omega: Vector3::new(0.2, -0.1, 0.3),
    }
}

/// The thesis controller (Table 7.1, gains (7.6)) and the reference of manoeuvre 7.3.1.
pub fn thesis_setup() -> (HoverController<f64>, Reference<f64>) {
    (
        HoverController::thesis(),
        Reference::hover_at(Vector3::new(15.0, 10.0, 20.0)),
    )
}

/// One control period of the closed loop: the controller, then one RKMK4 step of the plant under the
/// held input (F1 u, F2 u computed once: zero-order hold). The unit of `closed_loop_step_f64` and of
/// the 25 s manoeuvre, and what `examples/steps.rs` runs under callgrind.
#[inline]
pub fn closed_loop_step(
    ctrl: &HoverController<f64>,
    reference: &Reference<f64>,
    s: &State<f64>,
    h: f64,
) -> State<f64> {
    let u = ctrl.control(s, reference);
    let (force, moment) = ctrl.plant.body_wrench(&u);
    rkmk4_step(
        s,
        h,
        #[inline(always)]
        |x| ctrl.plant.derivative_from_wrench(x, &force, &moment),
    )
}
