//! Controller, integrator and closed-loop benchmarks (issue 8, items 1–5 and 7).

use std::hint::black_box;

use benches::{closed_loop_step, generic_state, thesis_setup};
use criterion::{Criterion, criterion_group, criterion_main};
use model::controller::ControlFlags;
use model::linearization::linearize;
use model::so3::{skew, vee};
use model::{HoverController, Reference, State};
use nalgebra::{Matrix3, Vector3};
use num_dual::Dual64;

fn controller_step(c: &mut Criterion) {
    let (ctrl, reference) = thesis_setup();
    let s = generic_state();
    c.bench_function("controller_step_f64", |b| {
        b.iter(|| ctrl.control(black_box(&s), black_box(&reference)))
    });
    // Latency: each call's state depends on the previous call's output (a dependent chain, as the
    // C++ reference's ctrl_latency); the 1e-300 scale leaves the state numerically unchanged.
    c.bench_function("controller_latency_f64", |b| {
        let mut x = s;
        b.iter(|| {
            let u = ctrl.control(black_box(&x), black_box(&reference));
            x.omega[0] = s.omega[0] + u[0] * 1e-300;
            u
        })
    });
    let mut flags = ControlFlags::default();
    c.bench_function("desired_attitude_f64", |b| {
        b.iter(|| ctrl.desired_attitude(black_box(&s), black_box(&reference), &mut flags))
    });
    let terms = ctrl.evaluate(&s, &reference, None);
    c.bench_function("wrench_mapper_f64", |b| {
        b.iter(|| {
            ctrl.wrench_mapper(
                black_box(&s.r),
                black_box(&terms.f_r),
                black_box(&terms.tau_r),
            )
        })
    });
}

fn closed_loop(c: &mut Criterion) {
    let (ctrl, reference) = thesis_setup();
    let s = generic_state();
    c.bench_function("closed_loop_step_f64", |b| {
        b.iter(|| closed_loop_step(&ctrl, &reference, black_box(&s), 0.002))
    });
    let mut group = c.benchmark_group("manoeuvre");
    group.sample_size(20);
    group.bench_function("7.3.1_25s_500Hz_f64", |b| {
        b.iter(|| {
            let mut s = State::at_rest(Vector3::zeros(), Matrix3::identity());
            for _ in 0..12_500 {
                s = closed_loop_step(&ctrl, &reference, &s, 0.002);
            }
            black_box(s)
        })
    });
    group.finish();
}

fn dual_numbers(c: &mut Criterion) {
    let (ctrl, reference) = thesis_setup();
    let s = generic_state();
    let cd: HoverController<Dual64> = ctrl.cast();
    let rd: Reference<Dual64> = reference.cast();
    // ω_d = S⁻¹(R_dᵀ Ṙ_d) with Ṙ_d from one forward-mode pass of R_d(e_p + εv, v + εv̇).
    let u = ctrl.control(&s, &reference);
    let v_dot = ctrl.plant.derivative(&s, &u).v_dot;
    c.bench_function("omega_d_dual64", |b| {
        b.iter(|| {
            let mut sd: State<Dual64> = black_box(&s).cast();
            for k in 0..3 {
                sd.p[k].eps = s.v[k];
                sd.v[k].eps = v_dot[k];
            }
            let mut flags = ControlFlags::default();
            let (_, r_d) = cd.desired_attitude(&sd, &rd, &mut flags);
            let re = r_d.map(|x| x.re);
            let dot = r_d.map(|x| x.eps);
            vee(&(re.transpose() * dot))
        })
    });
    let sd: State<Dual64> = s.cast();
    c.bench_function("controller_step_dual64", |b| {
        b.iter(|| cd.control(black_box(&sd), black_box(&rd)))
    });
    let _ = skew(&Vector3::<f64>::zeros());
    c.bench_function("jacobian_12x12_dualsvec64", |b| {
        b.iter(|| linearize(black_box(&ctrl), black_box(&reference)))
    });
}

criterion_group!(benches, controller_step, closed_loop, dual_numbers);
criterion_main!(benches);
