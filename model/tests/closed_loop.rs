//! The controller and the dynamics together: the hover equilibrium, convergence, dual numbers.

use approx::assert_relative_eq;
use model::controller::{as_printed, attitude_error, attitude_error_function, rb_rotation};
use model::integrator::rkmk4_step;
use model::so3::{exp_so3, orthonormality_defect};
use model::{Allocation, HoverController, HoverDirection, Platform, Reference, RotorVector, State};
use nalgebra::{DVector, Matrix3, Vector3};
use num_dual::Dual64;

fn closed_loop_step(
    c: &HoverController<f64>,
    r: &Reference<f64>,
    s: &State<f64>,
    h: f64,
) -> State<f64> {
    let u = c.control(s, r); // zero-order hold over the step
    rkmk4_step(s, h, |x| c.plant.derivative(x, &u))
}

#[test]
fn thesis_hover_direction_is_7_4_and_7_5() {
    let p = Platform::thesis_quadrotor();
    let a = Allocation::new(&p);
    let h = HoverDirection::default_for(&a).unwrap();
    assert_relative_eq!(h.b_hat, DVector::from_element(4, 0.5), epsilon = 1e-12);
    assert_relative_eq!(h.d_star, Vector3::z(), epsilon = 1e-12);
}

#[test]
fn hover_input_4_7_is_an_equilibrium() {
    let c = HoverController::thesis();
    let p = Platform::thesis_quadrotor();
    let a = Allocation::new(&p);
    let h = HoverDirection::default_for(&a).unwrap();
    let delta = h.hover_scale(&p);
    let mut u = RotorVector::zeros();
    for i in 0..4 {
        u[i] = delta * h.b_hat[i];
    }
    let s = State::at_rest(Vector3::new(1.0, 2.0, 3.0), Matrix3::identity());
    let d = c.plant.derivative(&s, &u);
    assert!(
        d.v_dot.norm() < 1e-12 && d.omega_dot.norm() < 1e-12,
        "{d:?}"
    );
    // The controller at the reference returns exactly that input.
    let ur = c.control(&s, &Reference::hover_at(s.p));
    assert_relative_eq!(ur, u, epsilon = 1e-9);
    // Negative control: 1 % more thrust is not an equilibrium.
    assert!(c.plant.derivative(&s, &(u * 1.01)).v_dot.norm() > 1e-3);
}

#[test]
fn standard_manoeuvre_converges_to_the_reference() {
    let c = HoverController::thesis();
    let r = Reference::hover_at(Vector3::new(15.0, 10.0, 20.0));
    let mut s = State::at_rest(Vector3::zeros(), Matrix3::identity());
    let mut max_psi: f64 = 0.0;
    for _ in 0..(25.0 / 0.002) as usize {
        let t = c.evaluate(&s, &r, None);
        max_psi = max_psi.max(t.psi);
        s = closed_loop_step(&c, &r, &s, 0.002);
    }
    assert!(
        (s.p - r.position).norm() < 0.5,
        "final error {}",
        (s.p - r.position).norm()
    );
    assert!(max_psi < 1.0, "Ψ peaked at {max_psi}");
    assert!(orthonormality_defect(&s.r) < 1e-12);
}

#[test]
fn desired_attitude_maps_d_star_to_f_r_hat() {
    let c = HoverController::thesis();
    let s = State {
        p: Vector3::new(0.3, -1.0, 2.0),
        v: Vector3::new(0.5, 0.2, -0.1),
        r: exp_so3(&Vector3::new(0.2, 0.1, 0.3)),
        omega: Vector3::zeros(),
    };
    let t = c.evaluate(&s, &Reference::hover_at(Vector3::zeros()), None);
    assert_relative_eq!(t.r_d * c.d_star, t.f_r.normalize(), epsilon = 1e-12);
    assert!(orthonormality_defect(&t.r_d) < 1e-12);
    // (5.19): R F1 u_r = f_r + X + spurious.
    assert_relative_eq!(
        t.applied_force,
        t.f_r + t.misalignment + t.spurious_force,
        epsilon = 1e-10
    );
    assert_relative_eq!(
        attitude_error_function(&s.r, &t.r_d),
        t.psi,
        epsilon = 1e-15
    );
}

#[test]
fn rb_maps_d_star_to_e3_but_the_printed_form_does_not_always() {
    for d in [
        Vector3::new(0.3, -0.2, 0.9),
        Vector3::new(0.5, 0.5, -0.7),
        Vector3::new(0.0, 0.0, -1.0),
        Vector3::z(),
    ] {
        let d = d.normalize();
        let rb = rb_rotation(&d);
        assert_relative_eq!(rb * d, Vector3::z(), epsilon = 1e-12);
        // A rotation, not a reflection: orthonormal *and* det = +1 (diag(1, 1, −1) also maps −e3 to e3).
        assert!(orthonormality_defect(&rb) < 1e-12);
        assert!(
            (rb.determinant() - 1.0).abs() < 1e-12,
            "det R_b = {}",
            rb.determinant()
        );
    }
    let d = Vector3::new(0.3, -0.2, 0.9).normalize();
    let printed = as_printed::rb(&d);
    assert!(
        orthonormality_defect(&printed) > 1e-3,
        "printed R_b is not a rotation for a tilted d*"
    );
    assert!(
        (as_printed::rb(&Vector3::z()) - Matrix3::identity()).norm() < 1e-15,
        "but it is for d* = e3"
    );
}

#[test]
fn printed_rw_is_a_rotation_only_when_heading_is_perpendicular() {
    let f = Vector3::new(0.2, 0.1, 1.0).normalize();
    assert!(orthonormality_defect(&as_printed::rw(&f, &Vector3::x())) > 1e-3);
    let perpendicular = Vector3::new(1.0, 0.0, -0.2).normalize();
    assert!(orthonormality_defect(&as_printed::rw(&f, &perpendicular)) < 1e-12);
}

#[test]
fn controller_and_dynamics_run_on_dual_numbers() {
    // d/dt of Ψ along the closed-loop flow by forward mode equals e_ωᵀ e_R (C.1) with ω_d from the
    // dual derivative of R_d; here just check the dual part is finite and the real part matches f64.
    let c64 = HoverController::thesis();
    let c: HoverController<Dual64> = c64.cast();
    let r: Reference<Dual64> = Reference::hover_at(Vector3::zeros()).cast();
    let s64 = State {
        p: Vector3::new(0.3, -1.0, 2.0),
        v: Vector3::new(0.5, 0.2, -0.1),
        r: exp_so3(&Vector3::new(0.2, 0.1, 0.3)),
        omega: Vector3::new(0.1, -0.3, 0.2),
    };
    let mut s: State<Dual64> = s64.cast();
    s.p.x = Dual64::new(s64.p.x, 1.0);
    let u = c.control(&s, &r);
    let u64 = c64.control(&s64, &Reference::hover_at(Vector3::zeros()));
    for i in 0..4 {
        assert!((u[i].re - u64[i]).abs() < 1e-12);
        assert!(u[i].eps.is_finite());
    }
    // Finite difference of the f64 controller agrees with the dual derivative ∂u/∂p_x.
    let mut sp = s64;
    sp.p.x += 1e-6;
    let up = c64.control(&sp, &Reference::hover_at(Vector3::zeros()));
    for i in 0..4 {
        assert!(
            ((up[i] - u64[i]) / 1e-6 - u[i].eps).abs() < 1e-4 * (1.0 + u[i].eps.abs()),
            "rotor {i}"
        );
    }
}

#[test]
fn attitude_error_is_sin_of_the_angle() {
    let rd = exp_so3(&Vector3::new(0.1, 0.2, -0.3));
    let r = rd * exp_so3(&Vector3::new(0.0, 0.7, 0.0));
    assert_relative_eq!(
        attitude_error(&r, &rd).norm(),
        0.7f64.sin(),
        epsilon = 1e-12
    );
    assert_relative_eq!(
        attitude_error_function(&r, &rd),
        1.0 - 0.7f64.cos(),
        epsilon = 1e-12
    );
}
