//! Ch. 2 geometry and the input matrices (2.3)–(2.19), the collinear and tilted-quadrotor closed forms
//! (3.9)–(3.13), the printed (7.3), and the Sec. 7.1 spurious-force claim for tilted quadrotors.
//!
//! Each definition is checked by evaluating it a second, independent way: rotations from nalgebra's
//! axis–angle constructor instead of the model's `rot_x/y/z`, cross products instead of the model's
//! skew matrix, per-rotor sums of (2.6)–(2.8) instead of the matrices F1, F2. Every check takes the
//! model-side computation (or the formula under test) as an argument, so a test can inject a fault.

use std::f64::consts::{FRAC_PI_2, PI};

use model::allocation::{Allocation, force_column, moment_column};
use model::analysis::Analysis;
use model::{Layout, MAX_ROTORS, Platform, Rotor};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Unit, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use super::sample::{dmat_json, unit_vector, vec_json, vector};
use super::{identity_on_samples, rel};
use crate::judge::{AuditContext, Outcome};

// ---------------------------------------------------------------------------------------------
// Samplers
// ---------------------------------------------------------------------------------------------

/// A log-uniform sample in [10^lo, 10^hi].
fn log_uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    10f64.powf(lo + (hi - lo) * rng.random::<f64>())
}

fn random_direction(rng: &mut ChaCha8Rng) -> i8 {
    if rng.random::<bool>() { 1 } else { -1 }
}

/// A random thesis parametrisation (2.3)–(2.4): n ~ U{1..12}, l ~ U(0.1, 1), φ ~ U[0, 60°],
/// α, β ~ U[−90°, 90°], c_f ~ 10^U(−3,−1), c⁺_τ ~ 10^U(−4,−2), k alternating or random.
pub(crate) fn random_layout(rng: &mut ChaCha8Rng) -> Layout {
    let n = rng.random_range(1..=MAX_ROTORS);
    let directions = if rng.random::<bool>() {
        None
    } else {
        Some((0..n).map(|_| random_direction(rng)).collect())
    };
    Layout {
        n,
        arm_length: 0.1 + 0.9 * rng.random::<f64>(),
        phi_deg: 60.0 * rng.random::<f64>(),
        alpha_deg: 180.0 * rng.random::<f64>() - 90.0,
        beta_deg: 180.0 * rng.random::<f64>() - 90.0,
        thrust_coefficient: log_uniform(rng, -3.0, -1.0),
        drag_coefficient: log_uniform(rng, -4.0, -2.0),
        directions,
        thrust_min: 0.0,
        thrust_max: f64::INFINITY,
    }
}

/// A platform from [`random_layout`] (redrawn in the rare case the layout duplicates a rotor).
pub(crate) fn random_layout_platform(rng: &mut ChaCha8Rng) -> (Layout, Platform) {
    loop {
        let l = random_layout(rng);
        if let Ok(p) =
            Platform::from_layout("random layout", 1.0, Matrix3::identity() * 0.05, 9.81, &l)
        {
            return (l, p);
        }
    }
}

/// How the rotors of a random explicit platform are oriented.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Orientation {
    /// Every axis the same z_P (a collinear multirotor, (3.9)).
    Collinear,
    /// Axes tilted at most ~55° from e3, positions in the plane z = 0 (Sec. 2.3 footnote).
    PlanarTilted,
    /// Axes anywhere on S², positions in space.
    Generic,
}

/// One random explicit rotor.
fn random_rotor(
    rng: &mut ChaCha8Rng,
    orientation: Orientation,
    common_axis: &Vector3<f64>,
) -> Rotor {
    let th = rng.random::<f64>() * 2.0 * PI;
    let l = 0.1 + 0.6 * rng.random::<f64>();
    let (position, axis) = match orientation {
        Orientation::Collinear => ([l * th.cos(), l * th.sin(), 0.0], *common_axis),
        Orientation::PlanarTilted => (
            [l * th.cos(), l * th.sin(), 0.0],
            Vector3::new(
                1.4 * rng.random::<f64>() - 0.7,
                1.4 * rng.random::<f64>() - 0.7,
                0.2 + 0.8 * rng.random::<f64>(),
            ),
        ),
        Orientation::Generic => (vector(rng, 0.4).into(), unit_vector(rng)),
    };
    Rotor {
        position,
        axis: axis.into(),
        thrust_coefficient: log_uniform(rng, -2.5, -1.5),
        drag_coefficient: log_uniform(rng, -3.5, -2.5),
        direction: random_direction(rng),
        thrust_min: 0.0,
        thrust_max: 5.0 + 15.0 * rng.random::<f64>(),
    }
}

/// A random explicit platform with `n` rotors; mass U(0.5, 3) kg, g = 9.81.
pub(crate) fn random_platform_with(
    rng: &mut ChaCha8Rng,
    n: usize,
    orientation: Orientation,
) -> Platform {
    loop {
        let common = if orientation == Orientation::Collinear && rng.random::<bool>() {
            unit_vector(rng)
        } else {
            Vector3::z()
        };
        let rotors = (0..n)
            .map(|_| random_rotor(rng, orientation, &common))
            .collect();
        if let Ok(p) = Platform::new(
            "random",
            0.5 + 2.5 * rng.random::<f64>(),
            Matrix3::identity() * 0.05,
            9.81,
            rotors,
        ) {
            return p;
        }
    }
}

/// A random explicit platform: n ~ U{lo..=hi}, orientation collinear / planar tilted / generic (1:2:1).
pub(crate) fn random_platform(rng: &mut ChaCha8Rng, lo: usize, hi: usize) -> Platform {
    let n = rng.random_range(lo..=hi);
    let orientation = match rng.random_range(0..4) {
        0 => Orientation::Collinear,
        3 => Orientation::Generic,
        _ => Orientation::PlanarTilted,
    };
    random_platform_with(rng, n, orientation)
}

/// A random input u ≥ 0 with entries U(0, 1000) (a tenth of them exactly zero).
fn random_input(rng: &mut ChaCha8Rng, n: usize) -> DVector<f64> {
    DVector::from_fn(n, |_, _| {
        if rng.random_range(0..10) == 0 {
            0.0
        } else {
            1000.0 * rng.random::<f64>()
        }
    })
}

fn platform_json(p: &Platform) -> Value {
    json!(p.rotors.iter().map(|r| json!({ "position": r.position, "axis": r.axis, "c_f": r.thrust_coefficient, "c_tau": r.drag_coefficient, "k": r.direction })).collect::<Vec<_>>())
}

// ---------------------------------------------------------------------------------------------
// Independent evaluations of the text's formulas
// ---------------------------------------------------------------------------------------------

/// The canonical rotation about a body axis, from nalgebra's axis–angle constructor (independent of
/// the model's `so3::rot_*`).
fn rot(axis: Vector3<f64>, angle: f64) -> Matrix3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle).into_inner()
}

/// θ_i := (i − 1) 2π/n − ½(1 + (−1)^i) φ of (2.3), as printed (i is 1-based).
pub fn theta_printed(i: usize, n: usize, phi: f64) -> f64 {
    let minus_one_pow_i = if i % 2 == 0 { 1.0 } else { -1.0 };
    (i as f64 - 1.0) * 2.0 * PI / n as f64 - 0.5 * (1.0 + minus_one_pow_i) * phi
}

/// (−1)^(i−1).
fn alternate(i: usize) -> f64 {
    if i % 2 == 1 { 1.0 } else { -1.0 }
}

/// ᴮR_Pi = R_Z(θ_i) R_X(α_i) R_Y(β_i) of (2.4), as printed.
pub fn r_p_printed(theta: f64, alpha: f64, beta: f64) -> Matrix3<f64> {
    rot(Vector3::z(), theta) * rot(Vector3::x(), alpha) * rot(Vector3::y(), beta)
}

/// The text's verbal description after (2.4): rotate by θ about z_B, then by α about the new x axis,
/// then by β about the intermediate y′ axis, each rotation applied about the current (moved) axis.
fn r_p_described(theta: f64, alpha: f64, beta: f64) -> Matrix3<f64> {
    let r1 = rot(Vector3::z(), theta);
    let r2 = rot(r1 * Vector3::x(), alpha) * r1;
    rot(r2 * Vector3::y(), beta) * r2
}

/// The per-rotor thrust of (2.6) for u_i = w_i²: k_i c_f ‖w_i‖² ŵ_i with w_i = k_i w_i z_Pi (2.5).
fn thrust_2_6(r: &Rotor, u: f64) -> Vector3<f64> {
    let k = f64::from(r.direction);
    let w = u.sqrt();
    let w_vec = r.axis() * (k * w); // (2.5)
    let w_hat = if w > 0.0 {
        w_vec / w_vec.norm()
    } else {
        r.axis() * k
    };
    w_hat * (k * r.thrust_coefficient * w_vec.norm_squared())
}

/// The per-rotor drag moment of (2.7): −c⁺_τ ‖w_i‖² ŵ_i.
fn drag_2_7(r: &Rotor, u: f64) -> Vector3<f64> {
    let k = f64::from(r.direction);
    let w_vec = r.axis() * (k * u.sqrt());
    let w_hat = r.axis() * k;
    -w_hat * (r.drag_coefficient * w_vec.norm_squared())
}

/// The per-rotor thrust moment of (2.8): p_i × f_i (cross product, not the model's skew matrix).
fn thrust_moment_2_8(r: &Rotor, u: f64) -> Vector3<f64> {
    r.position().cross(&thrust_2_6(r, u))
}

fn v3(d: &DVector<f64>) -> Vector3<f64> {
    Vector3::new(d[0], d[1], d[2])
}

// ---------------------------------------------------------------------------------------------
// Def 2.1 and Sec 2.3
// ---------------------------------------------------------------------------------------------

/// Def 2.1: a GTM is fully described by its n propellers and their arrangement. The model's input
/// matrices must therefore be a per-rotor function of the rotor data only: permuting the rotors
/// permutes the columns of F (and nothing else changes).
pub fn def_2_1(ctx: &AuditContext) -> Outcome {
    def_2_1_with(ctx, |p| Allocation::new(p).f()).promised(
        "F is a per-rotor function of the rotor data (permuting rotors permutes its columns)",
    )
}

/// Def 2.1 with the model's F supplied.
pub fn def_2_1_with(ctx: &AuditContext, f_of: impl Fn(&Platform) -> DMatrix<f64>) -> Outcome {
    identity_on_samples(
        ctx,
        "Def 2.1",
        "random explicit platforms n ~ U{1..12} (collinear/planar/generic) and a random permutation of the rotors",
        |rng| {
            let p = random_platform(rng, 1, MAX_ROTORS);
            let n = p.n();
            let mut perm: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                perm.swap(i, rng.random_range(0..=i));
            }
            let mut q = p.clone();
            q.rotors = perm.iter().map(|&j| p.rotors[j].clone()).collect();
            let (fp, fq) = (f_of(&p), f_of(&q));
            let permuted = DMatrix::from_fn(6, n, |r, c| fp[(r, perm[c])]);
            (
                rel(permuted.as_slice(), fq.as_slice()),
                json!({ "rotors": platform_json(&p), "permutation": perm }),
            )
        },
    )
}

/// (2.3): ᴮp_i = l R_Z(θ_i) e1 with the printed θ_i.
pub fn eq_2_3(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_3_with(ctx, theta_printed).as_conformance()
}

/// (2.3) with θ_i supplied (the negative control passes a wrong θ).
pub fn eq_2_3_with(ctx: &AuditContext, theta: impl Fn(usize, usize, f64) -> f64) -> Outcome {
    identity_on_samples(ctx, "(2.3)", "random layouts (2.3)–(2.4): n ~ U{1..12}, l ~ U(0.1,1), φ ~ U[0,60°], α, β ~ U[−90°,90°]", |rng| {
        let (l, p) = random_layout_platform(rng);
        let mut worst = 0.0f64;
        for (i, r) in p.rotors.iter().enumerate() {
            let th = theta(i + 1, l.n, l.phi_deg.to_radians());
            let expected = rot(Vector3::z(), th) * Vector3::x() * l.arm_length;
            worst = worst.max(rel(r.position().as_slice(), expected.as_slice()));
        }
        (worst, json!({ "layout": layout_json(&l) }))
    })
    .annotate("the model's Layout positions equal l R_Z(θ_i) e1 with θ_i as printed; φ = 0 is the regular star, φ = 60° pairs rotors 1–2, 3–4, 5–6 on one arm (the Y shape)")
}

fn layout_json(l: &Layout) -> Value {
    json!({ "n": l.n, "l": l.arm_length, "phi_deg": l.phi_deg, "alpha_deg": l.alpha_deg, "beta_deg": l.beta_deg, "c_f": l.thrust_coefficient, "c_tau": l.drag_coefficient, "directions": l.directions })
}

/// Sec 2.3 coplanar-premise: the propeller centres and the CoM lie in one plane. Checked two ways: every
/// (2.3) layout satisfies it (positions in z_B = 0), and the audited platform does (rank of its
/// position matrix ≤ 2, i.e. a plane through the CoM).
pub fn sec_2_3_coplanar_premise(ctx: &AuditContext) -> Outcome {
    sec_2_3_coplanar_premise_on(ctx, &ctx.platform)
}

/// The coplanarity premise on a given platform (the negative control lifts one rotor).
pub fn sec_2_3_coplanar_premise_on(ctx: &AuditContext, platform: &Platform) -> Outcome {
    let mut rng = ctx.rng("Sec 2.3 coplanar-premise");
    let n = ctx.budget.max(1);
    let mut worst_layout = 0.0f64;
    for _ in 0..n {
        let (l, p) = random_layout_platform(&mut rng);
        for r in &p.rotors {
            worst_layout = worst_layout.max(r.position[2].abs() / l.arm_length);
        }
    }
    let positions = DMatrix::from_fn(3, platform.n(), |i, j| platform.rotors[j].position[i]);
    let sv = positions.clone().svd(false, false).singular_values;
    let mut s: Vec<f64> = sv.iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    let scale = s.first().copied().unwrap_or(0.0).max(f64::MIN_POSITIVE);
    let out_of_plane = s.get(2).copied().unwrap_or(0.0) / scale;
    let evidence = json!({
        "layouts_sampled": n, "max_relative_height_in_layouts": worst_layout,
        "platform": platform.name, "position_singular_values": s, "relative_out_of_plane": out_of_plane,
        "tolerance": ctx.tolerance,
    });
    if worst_layout > ctx.tolerance {
        return Outcome::violated(
            "a (2.3) layout put a propeller centre off the plane z_B = 0",
            evidence.clone(),
            evidence,
        );
    }
    if out_of_plane > 1e-9 {
        return Outcome::violated(
            format!(
                "the audited platform's propeller centres and CoM are not coplanar (σ₃/σ₁ of the positions = {out_of_plane:.3e}); it is outside the premise of Sec. 2.3"
            ),
            evidence,
            json!({ "positions": dmat_json(&positions) }),
        );
    }
    Outcome::verified(
        format!(
            "every one of {n} sampled (2.3) layouts is planar (max |z|/l = {worst_layout:.1e}) and the audited platform's centres and CoM span a plane (σ₃/σ₁ = {out_of_plane:.1e})"
        ),
        evidence,
    )
}

// ---------------------------------------------------------------------------------------------
// (2.4)–(2.8): one rotor
// ---------------------------------------------------------------------------------------------

/// (2.4): ᴮz_Pi = R_Z(θ_i) R_X(α_i) R_Y(β_i) e3 with α_i = (−1)^(i−1) α, β_i = (−1)^(i−1) β, and the
/// text's verbal description (rotations about the moved axes) equals the printed product.
pub fn eq_2_4(ctx: &AuditContext) -> Outcome {
    eq_2_4_with(ctx, r_p_printed)
    .promised("R_Pi is a rotation (RᵀR = I, det 1) and equals the verbal description (rotations about the moved axes)")
}

/// (2.4) with the composition supplied (the negative control passes another order).
pub fn eq_2_4_with(ctx: &AuditContext, compose: impl Fn(f64, f64, f64) -> Matrix3<f64>) -> Outcome {
    identity_on_samples(
        ctx,
        "(2.4)",
        "random layouts (2.3)–(2.4) as for (2.3); also random (θ, α, β) for the verbal description",
        |rng| {
            let (l, p) = random_layout_platform(rng);
            let mut worst = 0.0f64;
            for (k, r) in p.rotors.iter().enumerate() {
                let i = k + 1;
                let th = theta_printed(i, l.n, l.phi_deg.to_radians());
                let (a, b) = (
                    alternate(i) * l.alpha_deg.to_radians(),
                    alternate(i) * l.beta_deg.to_radians(),
                );
                let m = compose(th, a, b);
                worst = worst.max(rel(r.axis.as_slice(), (m * Vector3::z()).as_slice()));
                // The verbal description of the three rotations (about z_B, then x_Pi, then y′_Pi).
                worst = worst.max(rel(m.as_slice(), r_p_described(th, a, b).as_slice()));
                worst = worst.max(
                    (m.transpose() * m - Matrix3::identity()).norm()
                        + (m.determinant() - 1.0).abs(),
                );
            }
            (worst, json!({ "layout": layout_json(&l) }))
        },
    )
}

/// (2.5): w_i = ‖w_i‖ ŵ_i = k_i w_i z_Pi with k_i ∈ {−1, 1}: needs a unit z_Pi (the model normalises
/// the axis on validation) and rejects any other k_i.
pub fn eq_2_5(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_5_with(ctx, |validated, _raw| validated.axis()).as_conformance()
}

/// (2.5) with the axis used for z_Pi supplied (validated rotor, raw rotor) → axis.
pub fn eq_2_5_with(ctx: &AuditContext, axis: impl Fn(&Rotor, &Rotor) -> Vector3<f64>) -> Outcome {
    let bad_direction = {
        let mut r = random_rotor(&mut ctx.rng("(2.5) k"), Orientation::Generic, &Vector3::z());
        r.direction = 0;
        Platform::new("bad k", 1.0, Matrix3::identity(), 9.81, vec![r])
            .err()
            .map(|e| e.field().to_string())
    };
    if bad_direction.as_deref() != Some("rotor[1].direction") {
        return Outcome::violated(
            "a rotor with k_i = 0 was not rejected by the name of its field",
            json!({ "error_field": bad_direction }),
            json!({ "direction": 0 }),
        );
    }
    identity_on_samples(
        ctx,
        "(2.5)",
        "random rotors with non-unit axes (norm U(0.1, 10)), w_i ~ U(0, 1000], k_i = ±1",
        |rng| {
            let mut raw = random_rotor(rng, Orientation::Generic, &Vector3::z());
            let scale = 0.1 + 9.9 * rng.random::<f64>();
            raw.axis = (raw.axis() * scale).into();
            let p = Platform::new("r", 1.0, Matrix3::identity(), 9.81, vec![raw.clone()])
                .expect("valid rotor");
            let z = axis(&p.rotors[0], &raw);
            let k = f64::from(raw.direction);
            let w = 1000.0 * (1.0 - rng.random::<f64>());
            let w_vec = z * (k * w);
            let r1 = (w_vec.norm() - w).abs() / w;
            let r2 = rel((w_vec / w_vec.norm()).as_slice(), (z * k).as_slice());
            (
                r1.max(r2),
                json!({ "raw_axis": raw.axis, "k": raw.direction, "w": w }),
            )
        },
    )
}

/// (2.6): f_i = k_i c_f ‖w_i‖² ŵ_i = c_f w_i² z_Pi, against the model's force column μ_1i u_i.
pub fn eq_2_6(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_6_with(ctx, |cf, z, _k| force_column(cf, z)).as_conformance()
}

/// (2.6) with the model's thrust per unit input supplied (c_f, z, k) → f_i / u_i.
pub fn eq_2_6_with(
    ctx: &AuditContext,
    thrust: impl Fn(f64, &Vector3<f64>, f64) -> Vector3<f64>,
) -> Outcome {
    identity_on_samples(
        ctx,
        "(2.6)",
        "random rotors (axis on S², c_f ~ 10^U(−2.5,−1.5), k = ±1), u_i ~ U(0, 1000)",
        |rng| {
            let r = random_rotor(rng, Orientation::Generic, &Vector3::z());
            let u = 1000.0 * rng.random::<f64>();
            let both_forms = thrust_2_6(&r, u);
            let second_form = r.axis() * (r.thrust_coefficient * u);
            let model = thrust(r.thrust_coefficient, &r.axis(), f64::from(r.direction)) * u;
            let res = rel(both_forms.as_slice(), second_form.as_slice())
                .max(rel(model.as_slice(), both_forms.as_slice()));
            (
                res,
                json!({ "axis": r.axis, "c_f": r.thrust_coefficient, "k": r.direction, "u": u }),
            )
        },
    )
}

/// (2.7): τ_i^d = −c⁺_τ ‖w_i‖² ŵ_i = −k_i c⁺_τ w_i² z_Pi, against the model's moment column with c_f = 0.
pub fn eq_2_7(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_7_with(ctx, |ct, k, p, z| moment_column(0.0, ct, k, p, z)).as_conformance()
}

/// (2.7) with the model's drag per unit input supplied (c⁺_τ, k, p, z) → τ_i^d / u_i.
pub fn eq_2_7_with(
    ctx: &AuditContext,
    drag: impl Fn(f64, f64, &Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
) -> Outcome {
    identity_on_samples(ctx, "(2.7)", "random rotors, u_i ~ U(0, 1000)", |rng| {
        let r = random_rotor(rng, Orientation::Generic, &Vector3::z());
        let u = 1000.0 * rng.random::<f64>();
        let k = f64::from(r.direction);
        let first = drag_2_7(&r, u);
        let second = -r.axis() * (k * r.drag_coefficient * u);
        let model = drag(r.drag_coefficient, k, &r.position(), &r.axis()) * u;
        (
            rel(first.as_slice(), second.as_slice()).max(rel(model.as_slice(), first.as_slice())),
            json!({ "axis": r.axis, "c_tau": r.drag_coefficient, "k": r.direction, "u": u }),
        )
    })
}

/// (2.8): τ_i^t = r_Pi × f_i, against the model's moment column with c⁺_τ = 0.
pub fn eq_2_8(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_8_with(ctx, |cf, k, p, z| moment_column(cf, 0.0, k, p, z)).as_conformance()
}

/// (2.8) with the model's thrust moment per unit input supplied (c_f, k, p, z) → τ_i^t / u_i.
pub fn eq_2_8_with(
    ctx: &AuditContext,
    moment: impl Fn(f64, f64, &Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
) -> Outcome {
    identity_on_samples(
        ctx,
        "(2.8)",
        "random rotors (positions N(0, 0.4² I)), u_i ~ U(0, 1000)",
        |rng| {
            let r = random_rotor(rng, Orientation::Generic, &Vector3::z());
            let u = 1000.0 * rng.random::<f64>();
            let expected = thrust_moment_2_8(&r, u);
            let model = moment(
                r.thrust_coefficient,
                f64::from(r.direction),
                &r.position(),
                &r.axis(),
            ) * u;
            (
                rel(model.as_slice(), expected.as_slice()),
                json!({ "position": r.position, "axis": r.axis, "c_f": r.thrust_coefficient, "u": u }),
            )
        },
    )
}

// ---------------------------------------------------------------------------------------------
// (2.9)–(2.13): sums over the rotors of the audited platform
// ---------------------------------------------------------------------------------------------

/// Which sum of (2.9)–(2.12) to compare.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sum {
    /// (2.9): F1 u = Σ f_i.
    Force,
    /// (2.10): the drag part of F2 u = Σ τ_i^d.
    Drag,
    /// (2.11): Σ p_i × f_i = Σ c_f S(p_i) z_Pi u_i (the model's skew matrix).
    ThrustMoment,
    /// (2.12): F2 u = Σ (τ_i^d + τ_i^t).
    Moment,
}

fn sum_salt(which: Sum) -> &'static str {
    match which {
        Sum::Force => "(2.9)",
        Sum::Drag => "(2.10)",
        Sum::ThrustMoment => "(2.11)",
        Sum::Moment => "(2.12)",
    }
}

/// (2.9)–(2.12) on the audited platform.
pub fn sum_check(ctx: &AuditContext, which: Sum) -> Outcome {
    sum_check_with(ctx, which, Allocation::new)
}

/// (2.9)–(2.12) with the model's allocation supplied.
pub fn sum_check_with(
    ctx: &AuditContext,
    which: Sum,
    alloc_of: impl Fn(&Platform) -> Allocation,
) -> Outcome {
    let p = &ctx.platform;
    let a = alloc_of(p);
    let sampler = format!(
        "the audited platform ({}), u ~ U(0, 1000)ⁿ with 10 % zeros",
        p.name
    );
    identity_on_samples(ctx, sum_salt(which), &sampler, |rng| {
        let u = random_input(rng, p.n());
        let (lhs, rhs) = match which {
            Sum::Force => (
                v3(&(&a.f1 * &u)),
                p.rotors
                    .iter()
                    .zip(u.iter())
                    .map(|(r, &ui)| thrust_2_6(r, ui))
                    .sum::<Vector3<f64>>(),
            ),
            Sum::Drag => {
                // The drag part of the model's F2 u: F2 u minus the thrust moments of (2.8).
                let thrust: Vector3<f64> = p
                    .rotors
                    .iter()
                    .zip(u.iter())
                    .map(|(r, &ui)| thrust_moment_2_8(r, ui))
                    .sum();
                (
                    v3(&(&a.f2 * &u)) - thrust,
                    p.rotors
                        .iter()
                        .zip(u.iter())
                        .map(|(r, &ui)| drag_2_7(r, ui))
                        .sum::<Vector3<f64>>(),
                )
            }
            Sum::ThrustMoment => (
                p.rotors
                    .iter()
                    .zip(u.iter())
                    .map(|(r, &ui)| {
                        model::so3::skew(&r.position()) * r.axis() * (r.thrust_coefficient * ui)
                    })
                    .sum::<Vector3<f64>>(),
                p.rotors
                    .iter()
                    .zip(u.iter())
                    .map(|(r, &ui)| thrust_moment_2_8(r, ui))
                    .sum(),
            ),
            Sum::Moment => (
                v3(&(&a.f2 * &u)),
                p.rotors
                    .iter()
                    .zip(u.iter())
                    .map(|(r, &ui)| drag_2_7(r, ui) + thrust_moment_2_8(r, ui))
                    .sum::<Vector3<f64>>(),
            ),
        };
        (
            rel(lhs.as_slice(), rhs.as_slice()),
            json!({ "u": u.as_slice() }),
        )
    })
}

/// (2.9): Total force f_c = Σ c_fi R_Pi e3 w_i² (from (2.6)).
pub fn eq_2_9(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    sum_check(ctx, Sum::Force).as_conformance()
}
/// (2.10): Total drag moment τ^d = −Σ k_i c_τi R_Pi e3 w_i² (from (2.7)).
pub fn eq_2_10(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    sum_check(ctx, Sum::Drag).as_conformance()
}
/// (2.11): Total thrust moment τ^t = Σ c_fi S(p_i) R_Pi e3 w_i² (from (2.8)).
pub fn eq_2_11(ctx: &AuditContext) -> Outcome {
    sum_check(ctx, Sum::ThrustMoment).promised("S(p_i) z_Pi = p_i × z_Pi summed over the rotors")
}
/// (2.12): the total moment two ways (the model's F2 u, and Σ of (2.7) + (2.8) per rotor).
pub fn eq_2_12(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    sum_check(ctx, Sum::Moment).as_conformance()
}

/// (2.13): f_c = F1 u, τ_c = F2 u (the model's wrench) equal the per-rotor sums of (2.6)–(2.8), on
/// random platforms and inputs.
pub fn eq_2_13(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_13_with(ctx, Allocation::new).as_conformance()
}

/// (2.13) with the model's allocation supplied.
pub fn eq_2_13_with(ctx: &AuditContext, alloc_of: impl Fn(&Platform) -> Allocation) -> Outcome {
    identity_on_samples(
        ctx,
        "(2.13)",
        "random explicit platforms n ~ U{1..12} (collinear/planar/generic), u ~ U(0, 1000)ⁿ with 10 % zeros",
        |rng| {
            let p = random_platform(rng, 1, MAX_ROTORS);
            let a = alloc_of(&p);
            let u = random_input(rng, p.n());
            let (f, t) = a.wrench(&u);
            let f_sum: Vector3<f64> = p
                .rotors
                .iter()
                .zip(u.iter())
                .map(|(r, &ui)| thrust_2_6(r, ui))
                .sum();
            let t_sum: Vector3<f64> = p
                .rotors
                .iter()
                .zip(u.iter())
                .map(|(r, &ui)| drag_2_7(r, ui) + thrust_moment_2_8(r, ui))
                .sum();
            (
                rel(f.as_slice(), f_sum.as_slice()).max(rel(t.as_slice(), t_sum.as_slice())),
                json!({ "rotors": platform_json(&p), "u": u.as_slice() }),
            )
        },
    )
}

// ---------------------------------------------------------------------------------------------
// (2.14)–(2.18): the matrices
// ---------------------------------------------------------------------------------------------

/// Which matrix definition to compare.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Matrices {
    /// (2.14): F1 is 3 × n with column i = c_fi z_Pi.
    F1Columns,
    /// (2.15): μ_1i = c_fi ᴮR_Pi e3 with R_Pi of (2.4) (layouts).
    Mu,
    /// (2.16): F2 is 3 × n with column i = c_fi p_i × z_Pi − k_i c⁺_τi z_Pi.
    F2Columns,
    /// (2.17): ν_2i = (c_fi S(p_i) − k_i c⁺_τi I) ᴮR_Pi e3 with R_Pi of (2.4) (layouts).
    Nu,
    /// (2.18): F = [F1; F2] is 6 × n.
    Stacked,
}

/// (2.14)–(2.18).
pub fn matrices(ctx: &AuditContext, which: Matrices) -> Outcome {
    matrices_with(ctx, which, Allocation::new)
}

/// (2.14)–(2.18) with the model's allocation supplied.
pub fn matrices_with(
    ctx: &AuditContext,
    which: Matrices,
    alloc_of: impl Fn(&Platform) -> Allocation,
) -> Outcome {
    let (salt, sampler) = match which {
        Matrices::F1Columns => ("(2.14)", "random explicit platforms n ~ U{1..12}"),
        Matrices::Mu => (
            "(2.15)",
            "random layouts (2.3)–(2.4), R_Pi from nalgebra axis–angle rotations",
        ),
        Matrices::F2Columns => ("(2.16)", "random explicit platforms n ~ U{1..12}"),
        Matrices::Nu => (
            "(2.17)",
            "random layouts (2.3)–(2.4), R_Pi from nalgebra axis–angle rotations, S(p) written out",
        ),
        Matrices::Stacked => (
            "(2.18)",
            "random explicit platforms n ~ U{1..12}, u ~ U(0, 1000)ⁿ",
        ),
    };
    identity_on_samples(ctx, salt, sampler, |rng| {
        let (p, layout) = match which {
            Matrices::Mu | Matrices::Nu => {
                let (l, p) = random_layout_platform(rng);
                (p, Some(l))
            }
            _ => (random_platform(rng, 1, MAX_ROTORS), None),
        };
        let a = alloc_of(&p);
        let n = p.n();
        let point = json!({ "rotors": platform_json(&p) });
        let shape_ok = match which {
            Matrices::Stacked => a.f().shape() == (6, n),
            _ => a.f1.shape() == (3, n) && a.f2.shape() == (3, n),
        };
        if !shape_ok {
            return (f64::INFINITY, point);
        }
        let mut worst = 0.0f64;
        for (j, r) in p.rotors.iter().enumerate() {
            let i = j + 1;
            let z = match &layout {
                Some(l) => {
                    let th = theta_printed(i, l.n, l.phi_deg.to_radians());
                    r_p_printed(
                        th,
                        alternate(i) * l.alpha_deg.to_radians(),
                        alternate(i) * l.beta_deg.to_radians(),
                    ) * Vector3::z()
                }
                None => r.axis(),
            };
            let (cf, ct, k, pos) = (
                r.thrust_coefficient,
                r.drag_coefficient,
                f64::from(r.direction),
                r.position(),
            );
            let expected = match which {
                Matrices::F1Columns | Matrices::Mu => z * cf,
                Matrices::F2Columns => pos.cross(&z) * cf - z * (k * ct),
                Matrices::Nu => {
                    let s =
                        Matrix3::new(0.0, -pos.z, pos.y, pos.z, 0.0, -pos.x, -pos.y, pos.x, 0.0);
                    (s * cf - Matrix3::identity() * (k * ct)) * z
                }
                Matrices::Stacked => Vector3::zeros(),
            };
            let got = match which {
                Matrices::F1Columns | Matrices::Mu => a.f1.column(j).into_owned(),
                Matrices::F2Columns | Matrices::Nu => a.f2.column(j).into_owned(),
                Matrices::Stacked => DVector::zeros(3),
            };
            if which != Matrices::Stacked {
                worst = worst.max(rel(got.as_slice(), expected.as_slice()));
            }
        }
        if which == Matrices::Stacked {
            let u = random_input(rng, n);
            let fu = a.f() * &u;
            let stacked: Vec<f64> = (&a.f1 * &u)
                .iter()
                .chain((&a.f2 * &u).iter())
                .copied()
                .collect();
            let f_sum: Vector3<f64> = p
                .rotors
                .iter()
                .zip(u.iter())
                .map(|(r, &ui)| thrust_2_6(r, ui))
                .sum();
            let t_sum: Vector3<f64> = p
                .rotors
                .iter()
                .zip(u.iter())
                .map(|(r, &ui)| drag_2_7(r, ui) + thrust_moment_2_8(r, ui))
                .sum();
            let wrench: Vec<f64> = f_sum.iter().chain(t_sum.iter()).copied().collect();
            worst = rel(fu.as_slice(), &stacked).max(rel(fu.as_slice(), &wrench));
        }
        (worst, point)
    })
}

/// (2.14): F1 = [μ_11 … μ_1n] ∈ R^(3×n).
pub fn eq_2_14(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    matrices(ctx, Matrices::F1Columns).as_conformance()
}
/// (2.15): μ_1i = c_fi R_Pi e3.
pub fn eq_2_15(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    matrices(ctx, Matrices::Mu).as_conformance()
}
/// (2.16): F2 = [ν_21 … ν_2n] ∈ R^(3×n).
pub fn eq_2_16(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    matrices(ctx, Matrices::F2Columns).as_conformance()
}
/// (2.17): ν_2i = (c_fi S(p_i) − k_i c_τi I) R_Pi e3.
pub fn eq_2_17(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    matrices(ctx, Matrices::Nu).as_conformance()
}
/// (2.18): F = [F1; F2] ∈ R^(6×n).
pub fn eq_2_18(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    matrices(ctx, Matrices::Stacked).as_conformance()
}

// ---------------------------------------------------------------------------------------------
// Remark 1 and (2.19): the thrust direction
// ---------------------------------------------------------------------------------------------

/// Remark 1: the thrust direction f̂_c = f_c/‖f_c‖ of a feasible ū is (2.19) F1 ū/‖F1 ū‖: the unit vector
/// of the per-rotor sum of (2.6) forces, on the audited platform at random feasible inputs.
pub fn remark_1(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    let p = &ctx.platform;
    let a = Allocation::new(p);
    let sampler = format!(
        "the audited platform ({}), ū ~ U(0, 1000)ⁿ with 10 % zeros (skipping F1 ū = 0)",
        p.name
    );
    identity_on_samples(ctx, "Remark 1", &sampler, |rng| {
        let u = random_input(rng, p.n());
        let f: Vector3<f64> = p
            .rotors
            .iter()
            .zip(u.iter())
            .map(|(r, &ui)| thrust_2_6(r, ui))
            .sum();
        if f.norm() == 0.0 {
            return (0.0, json!({ "skipped": "ū = 0" }));
        }
        let f_hat = f / f.norm();
        let f1u = v3(&(&a.f1 * &u));
        let eq_2_19 = f1u / f1u.norm();
        (
            rel(f_hat.as_slice(), eq_2_19.as_slice()).max((eq_2_19.norm() - 1.0).abs()),
            json!({ "u": u.as_slice() }),
        )
    })
    .as_conformance()
}

/// (2.19): f̂_c = F1 ū/‖F1 ū‖ — the model's hover direction d* (analysis and controller) is (2.19)
/// evaluated at its own hover input; at random feasible inputs the model's wrench gives (2.19).
pub fn eq_2_19(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_2_19_with(ctx, |f1, u| {
        let f = f1 * u;
        v3(&(&f / f.norm()))
    })
    .as_conformance()
}

/// (2.19) with the formula under test supplied (F1, ū) → f̂_c.
pub fn eq_2_19_with(
    ctx: &AuditContext,
    f_hat: impl Fn(&DMatrix<f64>, &DVector<f64>) -> Vector3<f64>,
) -> Outcome {
    let p = &ctx.platform;
    let analysis = Analysis::of(p);
    let a = &analysis.allocation;
    let mut hover = Vec::new();
    if let Some(s) = &analysis.hover.solution {
        hover.push(("analysis hover input δ b̂", s.hover_input.clone(), s.d_star));
    }
    if let Some(h) = model::HoverDirection::default_for(a) {
        hover.push((
            "controller b̂ (HoverDirection::default_for)",
            h.b_hat.clone(),
            h.d_star,
        ));
    }
    let mut worst_hover = 0.0f64;
    for (_, u, d) in &hover {
        worst_hover = worst_hover.max(rel(f_hat(&a.f1, u).as_slice(), d.as_slice()));
    }
    let sampled = identity_on_samples(
        ctx,
        "(2.19)",
        "the audited platform, ū ~ U(0, 1000)ⁿ with 10 % zeros, against the normalised wrench of the model",
        |rng| {
            let u = random_input(rng, p.n());
            let (f, _) = a.wrench(&u);
            if f.norm() == 0.0 {
                return (0.0, json!({ "skipped": "F1 ū = 0" }));
            }
            (
                rel(f_hat(&a.f1, &u).as_slice(), (f / f.norm()).as_slice()),
                json!({ "u": u.as_slice() }),
            )
        },
    );
    if worst_hover > ctx.tolerance {
        return Outcome::violated(
            format!("the model's d* differs from (2.19) at its hover input by {worst_hover:.3e}"),
            json!({ "hover_points": hover.len(), "max_relative_residual": worst_hover }),
            json!({ "points": hover.iter().map(|(w, u, d)| json!({ "which": w, "u": u.as_slice(), "d_star": vec_json(d) })).collect::<Vec<_>>() }),
        );
    }
    let mut out = sampled;
    if let Value::Object(m) = &mut out.evidence {
        m.insert(
            "hover_points_checked".into(),
            json!(
                hover
                    .iter()
                    .map(|(w, _, d)| json!({ "which": w, "d_star": vec_json(d) }))
                    .collect::<Vec<_>>()
            ),
        );
        m.insert(
            "max_relative_residual_at_hover_points".into(),
            json!(worst_hover),
        );
    }
    out
}

// ---------------------------------------------------------------------------------------------
// (3.9)–(3.10): collinear multirotors
// ---------------------------------------------------------------------------------------------

/// (3.9): a collinear multirotor (all z_Pi = z_P; α_i = β_i = 0 in (2.4) gives z_P = e3) has
/// F1 = [c_f1 z_P … c_fn z_P], rank 1.
pub fn eq_3_9(ctx: &AuditContext) -> Outcome {
    identity_on_samples(
        ctx,
        "(3.9)",
        "collinear platforms: half explicit with a random common z_P and per-rotor c_fi, half (2.3)–(2.4) layouts with α = β = 0",
        |rng| {
            let p = collinear_sample(rng);
            let a = Allocation::new(&p);
            let z = p.rotors[0].axis();
            let expected = DMatrix::from_fn(3, p.n(), |i, j| p.rotors[j].thrust_coefficient * z[i]);
            let rank_one = model::allocation::rank(&a.f1) == 1;
            (
                if rank_one {
                    rel(a.f1.as_slice(), expected.as_slice())
                } else {
                    1.0
                },
                json!({ "rotors": platform_json(&p) }),
            )
        },
    )
}

fn collinear_sample(rng: &mut ChaCha8Rng) -> Platform {
    if rng.random::<bool>() {
        let n = rng.random_range(1..=MAX_ROTORS);
        random_platform_with(rng, n, Orientation::Collinear)
    } else {
        loop {
            let mut l = random_layout(rng);
            l.alpha_deg = 0.0;
            l.beta_deg = 0.0;
            if let Ok(p) = Platform::from_layout(
                "collinear layout",
                1.0,
                Matrix3::identity() * 0.05,
                9.81,
                &l,
            ) {
                return p;
            }
        }
    }
}

/// (3.10): F2 = [c_fi r_i × z_P] + [c_τi z_P] — the general (2.17) with a common z_P, provided the
/// printed c_τi is the signed coefficient −k_i c⁺_τi (the reading Sec. 3.1's balance condition
/// c_τi = −c_τj requires). With the unsigned c⁺_τi of (2.7) the printed drag column has the wrong
/// sign for every CCW (k_i = +1) rotor; both readings are evaluated.
pub fn eq_3_10(ctx: &AuditContext) -> Outcome {
    let mut rng = ctx.rng("(3.10)");
    let n = ctx.budget.max(1);
    let (mut worst_signed, mut unsigned_mismatch, mut ccw_rotors) = (0.0f64, 0usize, 0usize);
    let mut worst_point = Value::Null;
    for _ in 0..n {
        let p = collinear_sample(&mut rng);
        let a = Allocation::new(&p);
        let z = p.rotors[0].axis();
        let printed = |signed: bool| {
            DMatrix::from_fn(3, p.n(), |i, j| {
                let r = &p.rotors[j];
                let c_tau = if signed {
                    -f64::from(r.direction) * r.drag_coefficient
                } else {
                    r.drag_coefficient
                };
                (r.position().cross(&z) * r.thrust_coefficient + z * c_tau)[i]
            })
        };
        let res = rel(a.f2.as_slice(), printed(true).as_slice());
        if res > worst_signed {
            worst_signed = res;
            worst_point = json!({ "rotors": platform_json(&p) });
        }
        let ccw = p.rotors.iter().filter(|r| r.direction == 1).count();
        ccw_rotors += ccw;
        if ccw > 0 && rel(a.f2.as_slice(), printed(false).as_slice()) > 1e-6 {
            unsigned_mismatch += 1;
        }
    }
    let evidence = json!({
        "samples": n, "sampler": "collinear platforms as for (3.9)", "tolerance": ctx.tolerance,
        "max_relative_residual_signed_reading": worst_signed,
        "unsigned_reading_mismatches": unsigned_mismatch, "ccw_rotors_seen": ccw_rotors,
    });
    if worst_signed > ctx.tolerance {
        return Outcome::violated(
            format!("(3.10) with c_τi = −k_i c⁺_τi differs from (2.17) by {worst_signed:.3e}"),
            evidence,
            worst_point,
        );
    }
    Outcome::verified(
        format!("(3.10) equals the general (2.16)–(2.17) at all {n} collinear platforms (worst {worst_signed:.1e}) with c_τi read as the signed −k_i c⁺_τi; read as the unsigned c⁺_τi of (2.7) it fails on {unsigned_mismatch} of them (every platform with a CCW rotor)"),
        evidence,
    )
    .annotate("(3.10) writes c_τi without the + of (2.7); Sec. 3.1's balance condition c_τi = −c_τj only makes sense for the signed coefficient c_τi = −k_i c⁺_τi, under which (3.10) agrees with (2.17)")
}

// ---------------------------------------------------------------------------------------------
// (3.12)–(3.13): the tilted quadrotor against (2.4)
// ---------------------------------------------------------------------------------------------

/// The tilted quadrotor of Sec. 3.2 built with the general construction (2.3)–(2.4) (φ = 0, β = 0,
/// α_i = (−1)^(i−1) α, alternating k_i) by the model.
fn tilted_quadrotor(alpha: f64, l: f64, cf: f64, ct: f64) -> Allocation {
    let layout = Layout {
        n: 4,
        arm_length: l,
        phi_deg: 0.0,
        alpha_deg: alpha.to_degrees(),
        beta_deg: 0.0,
        thrust_coefficient: cf,
        drag_coefficient: ct,
        directions: None,
        thrust_min: 0.0,
        thrust_max: f64::INFINITY,
    };
    Allocation::new(
        &Platform::from_layout(
            "tilted quadrotor",
            1.0,
            Matrix3::identity() * 0.05,
            9.81,
            &layout,
        )
        .expect("valid layout"),
    )
}

/// Which printed closed form.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClosedForm {
    /// (3.12), F1.
    F1,
    /// (3.13), F2.
    F2,
}

/// (3.12) or (3.13) against (2.4).
pub fn tilted_closed_form(ctx: &AuditContext, which: ClosedForm) -> Outcome {
    tilted_closed_form_with(ctx, which, |alpha, l, cf, ct| {
        let a = tilted_quadrotor(alpha, l, cf, ct);
        (a.f1, a.f2)
    })
}

/// (3.12)/(3.13) with the general construction supplied (α, l, c_f, c_τ) → (F1, F2).
///
/// Two readings: (A) α_1 = α_3 = α as the text says, i.e. the construction at +α equals the printed
/// matrix at +α; (B) the construction at +α equals the printed matrix at −α. The verdict is
/// `inconsistent` when only (B) holds (the closed form uses the opposite tilt sign to (2.4)).
pub fn tilted_closed_form_with(
    ctx: &AuditContext,
    which: ClosedForm,
    construct: impl Fn(f64, f64, f64, f64) -> (DMatrix<f64>, DMatrix<f64>),
) -> Outcome {
    let salt = match which {
        ClosedForm::F1 => "(3.12)",
        ClosedForm::F2 => "(3.13)",
    };
    let mut rng = ctx.rng(salt);
    let n = ctx.budget.max(1);
    let (mut worst_a, mut worst_b, mut min_a) = (0.0f64, 0.0f64, f64::INFINITY);
    let mut point_a = Value::Null;
    for _ in 0..n {
        // α ∈ (0, π/2) away from 0 (where both readings coincide), l, c_f, c_τ log-uniform.
        let alpha = (0.02 + 0.96 * rng.random::<f64>()) * FRAC_PI_2;
        let l = 0.1 + 0.9 * rng.random::<f64>();
        let cf = log_uniform(&mut rng, -3.0, -1.0);
        let ct = log_uniform(&mut rng, -4.0, -2.0);
        let (f1, f2) = construct(alpha, l, cf, ct);
        let (got, printed_plus, printed_minus) = match which {
            ClosedForm::F1 => (
                f1,
                super::tilted_quadrotor::f1_printed(cf, alpha),
                super::tilted_quadrotor::f1_printed(cf, -alpha),
            ),
            ClosedForm::F2 => {
                let r = l * cf / ct;
                (
                    f2,
                    super::tilted_quadrotor::f2_printed(ct, alpha, r),
                    super::tilted_quadrotor::f2_printed(ct, -alpha, r),
                )
            }
        };
        let scale = got.norm().max(f64::MIN_POSITIVE);
        let ra = (&got - &printed_plus).norm() / scale;
        let rb = (&got - &printed_minus).norm() / scale;
        if ra > worst_a {
            worst_a = ra;
            point_a = json!({ "alpha": alpha, "l": l, "c_f": cf, "c_tau": ct, "construction_2_4": dmat_json(&got), "printed_at_alpha": dmat_json(&printed_plus), "printed_at_minus_alpha": dmat_json(&printed_minus) });
        }
        min_a = min_a.min(ra);
        worst_b = worst_b.max(rb);
    }
    let tol = ctx.tolerance;
    let evidence = json!({
        "samples": n, "sampler": "α ~ U(0.02, 0.98)·π/2, l ~ U(0.1, 1), c_f ~ 10^U(−3,−1), c_τ ~ 10^U(−4,−2); (2.3)–(2.4) with α_i = (−1)^(i−1) α, β = 0, k_i = (−1)^(i−1)",
        "tolerance": tol,
        "reading_A_printed_at_plus_alpha": { "max_relative_residual": worst_a, "min_relative_residual": min_a },
        "reading_B_printed_at_minus_alpha": { "max_relative_residual": worst_b },
        "worst_point_reading_A": point_a,
    });
    match (worst_a <= tol, worst_b <= tol) {
        (true, _) => Outcome::verified(
            format!("{salt} equals the general construction (2.4) with α_1 = α at all {n} samples"),
            evidence,
        ),
        (false, true) => Outcome::inconsistent(
            format!(
                "{salt} as printed is the construction (2.4) at −α: with α_1 = α_3 = α as the text states the residual is ≥ {min_a:.2e} at every sample, at −α it is ≤ {worst_b:.1e}; Sec. 3.2 uses the opposite tilt sign to (2.4) (the model follows (2.4), which reproduces (7.3))"
            ),
            evidence,
        ),
        (false, false) => Outcome::violated(
            format!(
                "{salt} matches (2.4) at neither +α nor −α (worst {worst_a:.3e} / {worst_b:.3e})"
            ),
            evidence,
            point_a,
        ),
    }
}

/// (3.12): Tilted quadrotor: F1 = c_f [[0, s, 0, −s], [s, 0, −s, 0], [c, c, c, c]] with s = sin α, c = cos α (to agree with the general construction (2.4) for α_1 = α_3 = α, α_2 = α_4 = −α).
pub fn eq_3_12(ctx: &AuditContext) -> Outcome {
    tilted_closed_form(ctx, ClosedForm::F1)
}
/// (3.13): Tilted quadrotor: F2 = c_τ [[0, s + rc, 0, −s − rc], [−s − rc, 0, s + rc, 0], [−c + rs, c − rs, −c + rs, c − rs]] with r = l c_f/c_τ (against (2.17)).
pub fn eq_3_13(ctx: &AuditContext) -> Outcome {
    tilted_closed_form(ctx, ClosedForm::F2)
}

// ---------------------------------------------------------------------------------------------
// Sec 7.1: tilted quadrotors carry a spurious force; (7.3)
// ---------------------------------------------------------------------------------------------

/// Sec 7.1 quadrotor-spurious: a tilted quadrotor (n = 4, rank F = 4, rank F2 = 3) with rank F1 ≥ 2 is certainly
/// subject to the spurious force. Checked in the strong sense: F1 F2† ≠ 0 (what (7.2) gives) and the
/// spurious force map P⋆⊥ F1 F2† = (I − d⋆d⋆ᵀ) F1 F2† itself is nonzero (so some τ_r produces it).
pub fn sec_7_1_quadrotor_spurious(ctx: &AuditContext) -> Outcome {
    sec_7_1_quadrotor_spurious_with(ctx, 2)
}

/// The claim with the premise "rank F1 ≥ `min_rank_f1`" (the negative control drops it to 1).
pub fn sec_7_1_quadrotor_spurious_with(ctx: &AuditContext, min_rank_f1: usize) -> Outcome {
    let mut rng = ctx.rng("Sec 7.1 quadrotor-spurious");
    let n = ctx.budget.max(1);
    let mut platforms: Vec<Platform> = vec![Platform::thesis_quadrotor()];
    for k in 0..n {
        // A quarter collinear (rank F1 = 1, outside the premise), the rest planar-tilted or generic.
        let orientation = match k % 4 {
            0 => Orientation::Collinear,
            3 => Orientation::Generic,
            _ => Orientation::PlanarTilted,
        };
        platforms.push(random_platform_with(&mut rng, 4, orientation));
    }
    let (mut premise, mut skipped_degenerate, mut min_ratio, mut min_f1f2) =
        (0usize, 0usize, f64::INFINITY, f64::INFINITY);
    for p in &platforms {
        let an = Analysis::of(p);
        let s = &an.structure;
        if s.near_degenerate() {
            skipped_degenerate += 1;
            continue;
        }
        if !(s.f2.rank == 3 && s.f.rank == 4 && s.f1.rank >= min_rank_f1) {
            continue;
        }
        premise += 1;
        let a = &an.allocation;
        let f1f2 = &a.f1 * &a.f2_pinv;
        // rank F = 4, rank F2 = 3 ⇒ ker F2 = span{b}, 𝔉_B = span{F1 b}: d⋆ = F1 b/‖F1 b‖.
        let b = s.b2.column(0).into_owned();
        let d = v3(&(&a.f1 * &b)).normalize();
        let p_perp = DMatrix::from_fn(3, 3, |i, j| (if i == j { 1.0 } else { 0.0 }) - d[i] * d[j]);
        let spurious = &p_perp * &f1f2;
        let scale = s.f1.reference / s.f2.singular_values[2];
        let ratio = spurious.norm() / scale;
        min_f1f2 = min_f1f2.min(f1f2.norm() / scale);
        if ratio < 1e-9 {
            return Outcome::violated(
                format!(
                    "a quadrotor with rank F1 = {}, rank F2 = 3, rank F = 4 has no spurious force: ‖(I − d⋆d⋆ᵀ)F1F2†‖/γ = {ratio:.2e}",
                    s.f1.rank
                ),
                json!({ "premise_min_rank_F1": min_rank_f1, "platforms": platforms.len() }),
                json!({ "rotors": platform_json(p), "rank_F1": s.f1.rank, "F1": dmat_json(&a.f1), "F2": dmat_json(&a.f2), "d_star": vec_json(&d), "norm_F1_F2pinv": f1f2.norm() }),
            );
        }
        min_ratio = min_ratio.min(ratio);
    }
    let evidence = json!({
        "platforms": platforms.len(), "sampler": "the thesis quadrotor + random 4-rotor platforms (¼ collinear, ½ planar tilted, ¼ generic axes)",
        "meeting_premise": premise, "skipped_near_degenerate": skipped_degenerate,
        "min_relative_spurious_map_norm": min_ratio, "min_relative_norm_F1_F2pinv": min_f1f2,
        "argument": "ker F2 = span{b} and dim 𝔉_B = rank F − 3 = 1; 𝔉 = 𝔉_A + 𝔉_B has dim ≥ 2, so 𝔉_A = Im(F1 F2†) ⊄ span{d⋆}: PC, and (I − d⋆d⋆ᵀ)F1F2† ≠ 0",
    });
    if premise == 0 {
        return Outcome::not_checked("no sampled quadrotor met the premise");
    }
    Outcome::verified(
        format!(
            "at all {premise} sampled quadrotors with rank F1 ≥ 2, rank F2 = 3, rank F = 4 the spurious force map (I − d⋆d⋆ᵀ)F1F2† is nonzero (smallest ‖·‖/γ = {min_ratio:.3e}), as is F1F2† (the weaker (7.2) form)"
        ),
        evidence,
    )
}

/// (7.3): the model's F for the thesis platform (2.3)–(2.4), Table 7.1, k_i = (−1)^(i−1), rounded to
/// 4 decimals, equals the printed matrix entry by entry.
pub fn eq_7_3(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    eq_7_3_on(&Platform::thesis_quadrotor())
}

/// (7.3) against a given platform's F (the negative control flips k_1).
pub fn eq_7_3_on(platform: &Platform) -> Outcome {
    let printed = super::rank::printed_f_7_3();
    let f = Allocation::new(platform).f();
    if f.shape() != printed.shape() {
        return Outcome::violated(
            "F has the wrong shape",
            json!({ "shape": f.shape() }),
            json!({ "F": dmat_json(&f) }),
        );
    }
    let mut mismatches = Vec::new();
    let mut max_diff = 0.0f64;
    for r in 0..6 {
        for c in 0..4 {
            let rounded = (f[(r, c)] * 1e4).round() / 1e4;
            max_diff = max_diff.max((f[(r, c)] - printed[(r, c)]).abs());
            if (rounded - printed[(r, c)]).abs() > 1e-12 {
                mismatches.push(json!({ "row": r + 1, "column": c + 1, "model": f[(r, c)], "printed": printed[(r, c)] }));
            }
        }
    }
    let evidence = json!({ "model_F": dmat_json(&f), "printed_F": dmat_json(&printed), "max_abs_difference": max_diff, "entries": 24, "directions_k": platform.rotors.iter().map(|r| r.direction).collect::<Vec<_>>() });
    if mismatches.is_empty() {
        Outcome::verified(
            format!(
                "all 24 entries of the model's F (2.3)–(2.18), Table 7.1, k = (1, −1, 1, −1), round to the printed (7.3) (max |difference| {max_diff:.2e} ≤ half a unit in the 4th decimal)"
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "{} of 24 entries differ from the printed (7.3) after rounding to 4 decimals",
                mismatches.len()
            ),
            evidence,
            json!({ "mismatches": mismatches }),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;
    use crate::judge::sample::normal;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(150)
    }

    #[test]
    fn definitions_hold() {
        let c = ctx();
        for (name, o) in [
            ("Def 2.1", def_2_1(&c)),
            ("(2.3)", eq_2_3(&c)),
            ("(2.4)", eq_2_4(&c)),
            ("(2.5)", eq_2_5(&c)),
            ("(2.6)", eq_2_6(&c)),
            ("(2.7)", eq_2_7(&c)),
            ("(2.8)", eq_2_8(&c)),
            ("(2.9)", eq_2_9(&c)),
            ("(2.10)", eq_2_10(&c)),
            ("(2.11)", eq_2_11(&c)),
            ("(2.12)", eq_2_12(&c)),
            ("(2.13)", eq_2_13(&c)),
            ("(2.14)", matrices(&c, Matrices::F1Columns)),
            ("(2.15)", matrices(&c, Matrices::Mu)),
            ("(2.16)", matrices(&c, Matrices::F2Columns)),
            ("(2.17)", matrices(&c, Matrices::Nu)),
            ("(2.18)", matrices(&c, Matrices::Stacked)),
            ("Remark 1", remark_1(&c)),
            ("(2.19)", eq_2_19(&c)),
            ("(3.9)", eq_3_9(&c)),
            ("(3.10)", eq_3_10(&c)),
            ("coplanar", sec_2_3_coplanar_premise(&c)),
            ("Sec 7.1", sec_7_1_quadrotor_spurious(&c)),
            ("(7.3)", eq_7_3(&c)),
        ] {
            // Pure transcriptions are conformance (verdict rule 4); `matrices` itself is not wrapped.
            let conformance = [
                "(2.3)", "(2.5)", "(2.6)", "(2.7)", "(2.8)", "(2.9)", "(2.10)", "(2.12)", "(2.13)",
                "Remark 1", "(2.19)",
            ];
            let want = if conformance.contains(&name) {
                Verdict::Conformance
            } else {
                Verdict::Verified
            };
            assert_eq!(o.verdict, want, "{name}: {}", o.summary);
        }
    }

    #[test]
    fn closed_forms_are_inconsistent_with_2_4() {
        let c = ctx();
        assert_eq!(eq_3_12(&c).verdict, Verdict::Inconsistent);
        assert_eq!(eq_3_13(&c).verdict, Verdict::Inconsistent);
        // Feeding the printed closed form as the "construction" must verify; a garbage one must fail.
        let printed = |a: f64, l: f64, cf: f64, ct: f64| {
            (
                super::super::tilted_quadrotor::f1_printed(cf, a),
                super::super::tilted_quadrotor::f2_printed(ct, a, l * cf / ct),
            )
        };
        assert_eq!(
            tilted_closed_form_with(&c, ClosedForm::F1, printed).verdict,
            Verdict::Verified
        );
        assert_eq!(
            tilted_closed_form_with(&c, ClosedForm::F2, printed).verdict,
            Verdict::Verified
        );
        let garbage = |a: f64, l: f64, cf: f64, ct: f64| {
            let t = tilted_quadrotor(a, l, cf, ct);
            (t.f1.map(|x| x * 1.1), t.f2.map(|x| x * 1.1))
        };
        assert_eq!(
            tilted_closed_form_with(&c, ClosedForm::F1, garbage).verdict,
            Verdict::Violated
        );
    }

    #[test]
    fn negative_controls() {
        let c = ctx();
        let v = Verdict::Violated;
        // Def 2.1: a column that depends on another rotor.
        assert_eq!(
            def_2_1_with(&c, |p| {
                let mut f = Allocation::new(p).f();
                let first = f.column(0).into_owned();
                for j in 0..f.ncols() {
                    f.column_mut(j).copy_from(&first);
                    f[(0, j)] += j as f64;
                }
                f
            })
            .verdict,
            v
        );
        // (2.3): the φ shift on the wrong rotors.
        assert_eq!(
            eq_2_3_with(&c, |i, n, phi| theta_printed(i + 1, n, phi)
                - 2.0 * PI / n as f64)
            .verdict,
            v
        );
        // (2.4): the wrong order R_Z R_Y R_X.
        assert_eq!(
            eq_2_4_with(&c, |t, a, b| rot(Vector3::z(), t)
                * rot(Vector3::y(), b)
                * rot(Vector3::x(), a))
            .verdict,
            v
        );
        // (2.5): the unnormalised axis.
        assert_eq!(eq_2_5_with(&c, |_, raw| raw.axis()).verdict, v);
        // (2.6): thrust along k z.
        assert_eq!(eq_2_6_with(&c, |cf, z, k| z * (cf * k)).verdict, v);
        // (2.7): drag with the wrong sign.
        assert_eq!(eq_2_7_with(&c, |ct, k, _, z| z * (k * ct)).verdict, v);
        // (2.8): f × r.
        assert_eq!(eq_2_8_with(&c, |cf, _, p, z| (z * cf).cross(p)).verdict, v);
        // (2.9)–(2.18): an allocation with the drag sign flipped / F1 scaled.
        let flipped = |p: &Platform| {
            let mut q = p.clone();
            for r in &mut q.rotors {
                r.direction = -r.direction;
            }
            let mut a = Allocation::new(&q);
            a.f1 = Allocation::new(p).f1 * 1.01;
            a
        };
        for which in [Sum::Force, Sum::Drag, Sum::Moment] {
            assert_eq!(sum_check_with(&c, which, flipped).verdict, v, "{which:?}");
        }
        assert_eq!(eq_2_13_with(&c, flipped).verdict, v);
        for which in [
            Matrices::F1Columns,
            Matrices::Mu,
            Matrices::F2Columns,
            Matrices::Nu,
        ] {
            assert_eq!(matrices_with(&c, which, flipped).verdict, v, "{which:?}");
        }
        // (2.19): normalising with the wrong norm.
        assert_eq!(eq_2_19_with(&c, |f1, u| v3(&(f1 * u)) / 2.0).verdict, v);
        // Coplanarity: lift one rotor.
        let mut lifted = Platform::thesis_quadrotor();
        lifted.rotors[0].position[2] = 0.1;
        assert_eq!(sec_2_3_coplanar_premise_on(&c, &lifted).verdict, v);
        // Sec 7.1: with collinear quadrotors admitted, a counterexample appears.
        assert_eq!(sec_7_1_quadrotor_spurious_with(&c, 1).verdict, v);
        // (7.3): k_1 = −1 must not reproduce the printed matrix.
        let mut wrong = Platform::thesis_quadrotor();
        wrong.rotors[0].direction = -1;
        assert_eq!(eq_7_3_on(&wrong).verdict, v);
    }

    #[test]
    fn off_thesis_platform_skips_7_3() {
        let mut c = ctx();
        c.thesis_platform = false;
        assert_eq!(eq_7_3(&c).verdict, Verdict::NotChecked);
    }

    #[test]
    fn verbal_description_matches_product() {
        let mut rng = ctx().rng("t");
        for _ in 0..50 {
            let (t, a, b) = (normal(&mut rng), normal(&mut rng), normal(&mut rng));
            assert!((r_p_printed(t, a, b) - r_p_described(t, a, b)).norm() < 1e-12);
        }
    }
}
