//! The algebraic laws of Ch. 2 and App. C as quickcheck properties over the model's `Arbitrary`
//! values (feature `quickcheck`, enabled for the tests by the crate's self dev-dependency).
//!
//! Every law has a negative control: a deliberately wrong variant that quickcheck, with the same seed
//! and budget, must refute — so a law that cannot fail (a generator that only produces trivial cases,
//! a tolerance that swallows everything) is caught here. Seeds are fixed: the same run every time.

use model::allocation::{Allocation, rank};
use model::arbitrary::{Rotation, Vector};
use model::controller::{
    HoverDirection, angular_velocity_error, attitude_error, attitude_error_function,
    attitude_error_rate_matrix,
};
use model::so3::{exp_so3, log_so3, orthonormality_defect, skew, vee};
use model::{Platform, lift};
use nalgebra::{DVector, Matrix3, Vector3};
use num_dual::Dual64;
use quickcheck::{Gen, QuickCheck, TestResult, Testable};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Cases per property (platform properties build an SVD per case; this keeps the file at a few seconds).
const TESTS: u64 = 200;

fn checker(seed: u64) -> QuickCheck {
    QuickCheck::new()
        .rng(Gen::from_size_and_seed(100, seed))
        .tests(TESTS)
        .max_tests(20 * TESTS)
}

/// The law holds on every generated case, and on all `TESTS` of them (a law whose premise discards
/// almost every case would otherwise pass on a handful); a failure names the shrunk counterexample.
fn holds<A: Testable>(seed: u64, law: A) {
    match checker(seed).quicktest(law) {
        Ok(passed) => assert!(
            passed >= TESTS,
            "only {passed} of {TESTS} cases met the premise"
        ),
        Err(counterexample) => panic!("law refuted: {counterexample:?}"),
    }
}

/// The negative control: quickcheck, with the same budget, finds a counterexample.
fn refuted<A: Testable>(seed: u64, wrong: A) -> bool {
    checker(seed).quicktest(wrong).is_err()
}

/// ‖a − b‖ ≤ tol · (1 + scale).
fn close3(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64, scale: f64) -> bool {
    (a - b).norm() <= tol * (1.0 + scale)
}

// ---------------------------------------------------------------- (A.1): hat and vee

/// (A.1): S⁻¹(S(a)) = a, exactly.
fn vee_inverts_hat(a: Vector) -> bool {
    vee(&skew(&a.0)) == a.0
}

/// Wrong: S(a)ᵀ = S(−a) in place of S(a).
fn wrong_vee_inverts_transposed_hat(a: Vector) -> bool {
    vee(&skew(&a.0).transpose()) == a.0
}

/// (A.1): S(a) b = a × b.
fn hat_is_cross_product(a: Vector, b: Vector) -> bool {
    close3(
        &(skew(&a.0) * b.0),
        &a.0.cross(&b.0),
        1e-14,
        a.0.norm() * b.0.norm(),
    )
}

/// Wrong: S(a) b = b × a.
fn wrong_hat_is_reversed_cross(a: Vector, b: Vector) -> bool {
    close3(
        &(skew(&a.0) * b.0),
        &b.0.cross(&a.0),
        1e-14,
        a.0.norm() * b.0.norm(),
    )
}

#[test]
fn hat_and_vee() {
    holds(1, vee_inverts_hat as fn(Vector) -> bool);
    holds(2, hat_is_cross_product as fn(Vector, Vector) -> bool);
    assert!(refuted(
        1,
        wrong_vee_inverts_transposed_hat as fn(Vector) -> bool
    ));
    assert!(refuted(
        2,
        wrong_hat_is_reversed_cross as fn(Vector, Vector) -> bool
    ));
}

// ---------------------------------------------------------------- SO(3): exp, log, RᵀR = I, det R = 1

fn in_so3(r: &Matrix3<f64>) -> bool {
    orthonormality_defect(r) <= 1e-12 && (r.determinant() - 1.0).abs() <= 1e-12
}

/// Rodrigues with its two coefficients swapped: (1 − cos θ)/θ² on S(ξ), sin θ/θ on S(ξ)².
fn wrong_exp(xi: &Vector3<f64>) -> Matrix3<f64> {
    let theta = xi.norm();
    if theta < 1e-12 {
        return Matrix3::identity();
    }
    let s = skew(xi);
    Matrix3::identity()
        + s * ((1.0 - theta.cos()) / (theta * theta))
        + s * s * (theta.sin() / theta)
}

/// exp(S(ξ)) ∈ SO(3): RᵀR = I and det R = 1, for every ξ (angles up to 5√3 rad).
fn exp_lands_in_so3(xi: Vector) -> bool {
    in_so3(&exp_so3(&xi.0))
}

/// Wrong: the swapped Rodrigues coefficients leave SO(3).
fn wrong_exp_lands_in_so3(xi: Vector) -> bool {
    in_so3(&wrong_exp(&xi.0))
}

/// The generator's rotations are in SO(3).
fn rotation_is_in_so3(r: Rotation) -> bool {
    in_so3(&r.0)
}

/// Wrong: −R is orthogonal (RᵀR = I) but det(−R) = −1.
fn wrong_reflection_is_in_so3(r: Rotation) -> bool {
    in_so3(&-r.0)
}

/// exp(log R) = R on all of SO(3) (Haar-uniform R, so angles near π are met too).
fn exp_inverts_log(r: Rotation) -> bool {
    (exp_so3(&log_so3(&r.0)) - r.0).norm() <= 1e-9
}

/// Wrong: exp(−log R) = Rᵀ in place of R.
fn wrong_exp_of_negated_log(r: Rotation) -> bool {
    (exp_so3(&-log_so3(&r.0)) - r.0).norm() <= 1e-9
}

/// The rotation vector ξ scaled into [−3, 3]³; log exp is the identity only for ‖ξ‖ < π.
fn scaled(xi: Vector) -> Vector3<f64> {
    xi.0 * 0.6
}

/// log(exp(S(ξ))) = ξ for ‖ξ‖ < π (the principal branch).
fn log_inverts_exp(xi: Vector) -> TestResult {
    let xi = scaled(xi);
    if xi.norm() >= std::f64::consts::PI - 1e-3 {
        return TestResult::discard();
    }
    TestResult::from_bool(close3(&log_so3(&exp_so3(&xi)), &xi, 1e-9, 0.0))
}

/// Wrong: the same law without its premise ‖ξ‖ < π.
fn wrong_log_inverts_exp_everywhere(xi: Vector) -> bool {
    let xi = scaled(xi);
    close3(&log_so3(&exp_so3(&xi)), &xi, 1e-9, 0.0)
}

#[test]
fn so3_maps() {
    holds(3, exp_lands_in_so3 as fn(Vector) -> bool);
    holds(4, rotation_is_in_so3 as fn(Rotation) -> bool);
    holds(5, exp_inverts_log as fn(Rotation) -> bool);
    holds(6, log_inverts_exp as fn(Vector) -> TestResult);
    assert!(refuted(3, wrong_exp_lands_in_so3 as fn(Vector) -> bool));
    assert!(refuted(
        4,
        wrong_reflection_is_in_so3 as fn(Rotation) -> bool
    ));
    assert!(refuted(5, wrong_exp_of_negated_log as fn(Rotation) -> bool));
    assert!(refuted(
        6,
        wrong_log_inverts_exp_everywhere as fn(Vector) -> bool
    ));
}

// ---------------------------------------------------------------- (2.13)–(2.18): allocation

/// A nonnegative input u ∈ [0, 10]ⁿ from a seed.
fn input(n: usize, seed: u64) -> DVector<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    DVector::from_fn(n, |_, _| rng.random_range(0.0..=10.0))
}

/// The wrench of u summed rotor by rotor from the physics of (2.6)–(2.8), independently of
/// `Allocation`: thrust c_f u_i along ẑ_{P_i} at ᴮp_i, drag moment −k_i c⁺_τ u_i ẑ_{P_i}.
/// `drag_sign` = −1 is the thesis; +1 is the negative control.
fn wrench_by_rotor(p: &Platform, u: &DVector<f64>, drag_sign: f64) -> [f64; 6] {
    let (mut f, mut tau) = (Vector3::zeros(), Vector3::zeros());
    for (r, &ui) in p.rotors.iter().zip(u.iter()) {
        let thrust = r.axis() * (r.thrust_coefficient * ui);
        f += thrust;
        tau += r.position().cross(&thrust)
            + r.axis() * (drag_sign * f64::from(r.direction) * r.drag_coefficient * ui);
    }
    [f.x, f.y, f.z, tau.x, tau.y, tau.z]
}

/// (2.13), (2.18): F u = [F1 u; F2 u] is the body wrench [ᴮf_c; ᴮτ_c] of the input u.
fn wrench_law(p: &Platform, seed: u64, drag_sign: f64) -> bool {
    let a = Allocation::new(p);
    let u = input(p.n(), seed);
    let fu = a.f() * &u;
    let (f, tau) = a.wrench(&u);
    let expected = wrench_by_rotor(p, &u, drag_sign);
    let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    (0..6).all(|k| (fu[k] - expected[k]).abs() <= 1e-12 * (1.0 + scale))
        && close3(&f, &Vector3::new(fu[0], fu[1], fu[2]), 1e-14, scale)
        && close3(&tau, &Vector3::new(fu[3], fu[4], fu[5]), 1e-14, scale)
}

fn f_is_the_wrench_of_u(p: Platform, seed: u64) -> bool {
    wrench_law(&p, seed, -1.0)
}

/// Wrong: the drag moment with the opposite sign, +k_i c⁺_τ ẑ_{P_i}.
fn wrong_f_with_drag_sign_flipped(p: Platform, seed: u64) -> bool {
    wrench_law(&p, seed, 1.0)
}

/// (5.14): F2 F2† = I₃ when rank F2 = 3 (a platform outside the class is discarded, not failed).
fn f2_pinv_is_a_right_inverse(p: Platform) -> TestResult {
    let a = Allocation::new(&p);
    if rank(&a.f2) < 3 {
        return TestResult::discard();
    }
    TestResult::from_bool((&a.f2 * &a.f2_pinv - Matrix3::identity()).norm() <= 1e-9)
}

/// Wrong: F2 F2ᵀ = I₃ (the transpose is not the pseudo-inverse of a non-orthonormal F2).
fn wrong_f2_transpose_is_a_right_inverse(p: Platform) -> TestResult {
    let a = Allocation::new(&p);
    if rank(&a.f2) < 3 {
        return TestResult::discard();
    }
    TestResult::from_bool((&a.f2 * a.f2.transpose() - Matrix3::identity()).norm() <= 1e-9)
}

/// (4.7), (4.9)/(5.2): b̂ ∈ ker F2, unit, and F1 b̂ = ‖F1 b̂‖ d* with d* unit (F1 b̂ ∥ d*).
fn hover_law(a: &Allocation, b_hat: &DVector<f64>, d_star: &Vector3<f64>, f1_b_norm: f64) -> bool {
    let f1b = &a.f1 * b_hat;
    let f2b = &a.f2 * b_hat;
    let f1b = Vector3::new(f1b[0], f1b[1], f1b[2]);
    f2b.norm() <= 1e-9 * a.f2.norm()
        && (b_hat.norm() - 1.0).abs() <= 1e-12
        && (d_star.norm() - 1.0).abs() <= 1e-12
        && close3(&f1b, &(d_star * f1_b_norm), 1e-12, f1_b_norm)
}

fn f1_b_hat_is_parallel_to_d_star(p: Platform) -> TestResult {
    let a = Allocation::new(&p);
    match HoverDirection::default_for(&a) {
        None => TestResult::discard(),
        Some(h) => TestResult::from_bool(hover_law(&a, &h.b_hat, &h.d_star, h.f1_b_norm)),
    }
}

/// Wrong: the balanced input 𝟙/√n taken as b̂ without projecting it onto ker F2.
fn wrong_balanced_input_as_b_hat(p: Platform) -> TestResult {
    let a = Allocation::new(&p);
    let b = DVector::from_element(p.n(), 1.0).normalize();
    match HoverDirection::from_b_hat(&a, b.clone()) {
        None => TestResult::discard(),
        Some(h) => TestResult::from_bool(hover_law(&a, &b, &h.d_star, h.f1_b_norm)),
    }
}

#[test]
fn allocation_identities() {
    holds(7, f_is_the_wrench_of_u as fn(Platform, u64) -> bool);
    holds(8, f2_pinv_is_a_right_inverse as fn(Platform) -> TestResult);
    holds(
        9,
        f1_b_hat_is_parallel_to_d_star as fn(Platform) -> TestResult,
    );
    assert!(refuted(
        7,
        wrong_f_with_drag_sign_flipped as fn(Platform, u64) -> bool
    ));
    assert!(refuted(
        8,
        wrong_f2_transpose_is_a_right_inverse as fn(Platform) -> TestResult
    ));
    assert!(refuted(
        9,
        wrong_balanced_input_as_b_hat as fn(Platform) -> TestResult
    ));
}

// ---------------------------------------------------------------- App. C: (C.1)–(C.4)

/// R(t) = R exp(t S(ω)) in dual numbers at t = 0 + ε: Ṙ = R S(ω) (2.2).
fn moving(r: &Matrix3<f64>, omega: &Vector3<f64>) -> Matrix3<Dual64> {
    let t = Dual64::new(0.0, 1.0);
    r.map(lift::<Dual64>) * exp_so3(&(omega.map(lift::<Dual64>) * t))
}

/// (C.1): Ψ̇(R, R_d) = ⟨e_ω, e_R⟩ along Ṙ = R S(ω), Ṙ_d = R_d S(ω_d), with the exact derivative
/// from dual numbers. `feed_forward = false` drops R ᵀR_d ω_d from e_ω (the negative control).
fn psi_rate_law(r: Rotation, rd: Rotation, w: Vector, wd: Vector, feed_forward: bool) -> bool {
    let psi = attitude_error_function(&moving(&r.0, &w.0), &moving(&rd.0, &wd.0));
    let e_r = attitude_error(&r.0, &rd.0);
    let e_w = if feed_forward {
        angular_velocity_error(&r.0, &rd.0, &w.0, &wd.0)
    } else {
        w.0
    };
    (psi.eps - e_w.dot(&e_r)).abs() <= 1e-12 * (1.0 + w.0.norm() + wd.0.norm())
}

fn c1_psi_rate(r: Rotation, rd: Rotation, w: Vector, wd: Vector) -> bool {
    psi_rate_law(r, rd, w, wd, true)
}

/// Wrong: Ψ̇ = ⟨ω, e_R⟩ (as if R_d were constant).
fn wrong_c1_without_feed_forward(r: Rotation, rd: Rotation, w: Vector, wd: Vector) -> bool {
    psi_rate_law(r, rd, w, wd, false)
}

/// (C.2) via (A.6): ½ S⁻¹(R_dᵀR S(x) + S(x) RᵀR_d) = C(R_dᵀR) x with C = ½(Tr[RᵀR_d] I − RᵀR_d).
/// `c` is the candidate C(R, R_d).
fn c_matrix_law(
    r: Rotation,
    rd: Rotation,
    x: Vector,
    c: fn(&Matrix3<f64>, &Matrix3<f64>) -> Matrix3<f64>,
) -> bool {
    let q = rd.0.transpose() * r.0;
    let s = skew(&x.0);
    let lhs = vee(&(q * s + s * q.transpose())) * 0.5;
    close3(&lhs, &(c(&r.0, &rd.0) * x.0), 1e-14, x.0.norm())
}

fn c2_from_a6(r: Rotation, rd: Rotation, x: Vector) -> bool {
    c_matrix_law(r, rd, x, attitude_error_rate_matrix::<f64>)
}

/// C with R_dᵀR in place of RᵀR_d (the transposed argument).
fn c_transposed(r: &Matrix3<f64>, rd: &Matrix3<f64>) -> Matrix3<f64> {
    attitude_error_rate_matrix(rd, r)
}

/// Wrong: the transposed argument, ½(Tr I − R_dᵀR).
fn wrong_c2_transposed(r: Rotation, rd: Rotation, x: Vector) -> bool {
    c_matrix_law(r, rd, x, c_transposed)
}

/// (C.3): ė_R = C(R_dᵀR) e_ω along Ṙ = R S(ω), Ṙ_d = R_d S(ω_d), by dual numbers.
fn e_r_rate_law(
    r: Rotation,
    rd: Rotation,
    w: Vector,
    wd: Vector,
    c: fn(&Matrix3<f64>, &Matrix3<f64>) -> Matrix3<f64>,
) -> bool {
    let e_r = attitude_error(&moving(&r.0, &w.0), &moving(&rd.0, &wd.0));
    let rate = e_r.map(|x| x.eps);
    let e_w = angular_velocity_error(&r.0, &rd.0, &w.0, &wd.0);
    close3(
        &rate,
        &(c(&r.0, &rd.0) * e_w),
        1e-12,
        w.0.norm() + wd.0.norm(),
    )
}

fn c3_e_r_rate(r: Rotation, rd: Rotation, w: Vector, wd: Vector) -> bool {
    e_r_rate_law(r, rd, w, wd, attitude_error_rate_matrix::<f64>)
}

/// Wrong: ė_R = C e_ω with C's argument transposed, ½(Tr I − R_dᵀR).
fn wrong_c3_transposed(r: Rotation, rd: Rotation, w: Vector, wd: Vector) -> bool {
    e_r_rate_law(r, rd, w, wd, c_transposed)
}

/// (C.4): ‖C(R_dᵀR)‖₂ ≤ bound for every R_dᵀR ∈ SO(3) (the thesis: bound = 1).
fn c_norm_law(r: Rotation, rd: Rotation, bound: f64) -> bool {
    let c = attitude_error_rate_matrix(&r.0, &rd.0);
    let sigma_max = c.singular_values().max();
    sigma_max <= bound + 1e-12
}

fn c4_c_norm_at_most_one(r: Rotation, rd: Rotation) -> bool {
    c_norm_law(r, rd, 1.0)
}

/// Wrong: ‖C‖₂ ≤ ½ (C = I at R = R_d already breaks it; Haar samples break it almost surely).
fn wrong_c4_half(r: Rotation, rd: Rotation) -> bool {
    c_norm_law(r, rd, 0.5)
}

#[test]
fn attitude_error_laws_of_appendix_c() {
    type Four = fn(Rotation, Rotation, Vector, Vector) -> bool;
    type Three = fn(Rotation, Rotation, Vector) -> bool;
    type Two = fn(Rotation, Rotation) -> bool;
    holds(10, c1_psi_rate as Four);
    holds(11, c2_from_a6 as Three);
    holds(12, c3_e_r_rate as Four);
    holds(13, c4_c_norm_at_most_one as Two);
    assert!(refuted(10, wrong_c1_without_feed_forward as Four));
    assert!(refuted(11, wrong_c2_transposed as Three));
    assert!(refuted(12, wrong_c3_transposed as Four));
    assert!(refuted(13, wrong_c4_half as Two));
}
