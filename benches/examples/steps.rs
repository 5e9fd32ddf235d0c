//! N controller steps or N closed-loop steps, for instruction counts per step:
//! `valgrind --tool=callgrind target/release/examples/steps 100000 ctrl` (or `loop`, or `manoeuvre`),
//! and the same with 200000: the difference of the two totals over 100000 is the count per step,
//! free of start-up. Built with the bench profile: `cargo build --profile bench -p benches --example steps`.
use std::hint::black_box;

use benches::{closed_loop_step, generic_state, thesis_setup};
use model::State;
use nalgebra::{Matrix3, Vector3};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000);
    let mode = std::env::args().nth(2).unwrap_or_else(|| "loop".into());
    let (ctrl, reference) = thesis_setup();
    let s = generic_state();
    let mut acc = 0.0;
    match mode.as_str() {
        // As `controller_step_f64`: independent calls on one state.
        "ctrl" => {
            for _ in 0..n {
                acc += ctrl.control(black_box(&s), &reference)[0];
            }
        }
        // As `closed_loop_step_f64`: one period from the generic state.
        "loop" => {
            for _ in 0..n {
                acc += closed_loop_step(&ctrl, &reference, black_box(&s), 0.002).p[0];
            }
        }
        // As the manoeuvre: a chain of periods from rest.
        _ => {
            let mut x = State::at_rest(Vector3::zeros(), Matrix3::identity());
            for _ in 0..n {
                x = closed_loop_step(&ctrl, &reference, &x, 0.002);
            }
            acc = x.p[0];
        }
    }
    println!("{acc}");
}
