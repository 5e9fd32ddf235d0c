//! The hover controller of Ch. 5 and the hover input (4.7): every definition evaluated by the model's
//! controller (`model::controller`) and again by an independent formula written here from the text.
//!
//! Position controller (5.4)–(5.6), attitude controller (5.10), Lee's moment (5.24), the wrench mapper
//! (5.11)–(5.16), the spurious force (5.21) and Remark 2's claim about the subspace it lies in.
//! The wrench-mapper claims are sampled on the audited platform and on random platforms of the class
//! of Sec. 5.1 (n ≥ 4, rank F2 = 3, dim ker F2 ≥ 1 with F1 b̂ ≠ 0).

use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use model::allocation::{kernel_basis, row_space_basis, singular_values};
use model::controller::{ControlTerms, Reference};
use model::{Allocation, Gains, HoverController, HoverDirection, Platform, Rotor, State};

use super::sample::{mat_json, rotation, spd, unit_vector, vec_json, vector};
use super::{identity_on_samples, rel};
use crate::judge::{AuditContext, Outcome};

// ---------------------------------------------------------------------------------------------
// Shared rigs and samplers (also used by the dynamics and manoeuvre checks)
// ---------------------------------------------------------------------------------------------

/// A platform with its allocation, hover direction and controller.
#[derive(Clone, Debug)]
pub struct Rig {
    pub platform: Platform,
    pub alloc: Allocation,
    pub hover: HoverDirection,
    pub ctrl: HoverController<f64>,
}

impl Rig {
    /// The rig of `platform` with `gains`; `None` outside the class of Sec. 5.1 (no hover direction).
    pub fn new(platform: &Platform, gains: &Gains) -> Option<Self> {
        let alloc = Allocation::new(platform);
        let hover = HoverDirection::default_for(&alloc)?;
        let ctrl = HoverController::new(platform, &alloc, &hover, gains);
        Some(Rig {
            platform: platform.clone(),
            alloc,
            hover,
            ctrl,
        })
    }

    /// The rig of the audited platform and gains.
    pub fn of(ctx: &AuditContext) -> Option<Self> {
        Rig::new(&ctx.platform, &ctx.gains)
    }

    /// n.
    pub fn n(&self) -> usize {
        self.platform.n()
    }

    /// F2 u for the first n entries of a padded rotor vector.
    pub fn f2_times(&self, u: &[f64]) -> Vector3<f64> {
        let v = &self.alloc.f2 * DVector::from_column_slice(&u[..self.n()]);
        Vector3::new(v[0], v[1], v[2])
    }

    /// F1 u for the first n entries of a padded rotor vector.
    pub fn f1_times(&self, u: &[f64]) -> Vector3<f64> {
        let v = &self.alloc.f1 * DVector::from_column_slice(&u[..self.n()]);
        Vector3::new(v[0], v[1], v[2])
    }
}

/// The outcome when the audited platform has no hover direction.
pub fn outside_class() -> Outcome {
    Outcome::not_checked(
        "the audited platform has no hover direction b̂ ∈ ker F2 with F1 b̂ ≠ 0 (outside the class of Sec. 5.1): the controller is undefined",
    )
}

/// A random platform of the class of Sec. 5.1: n uniform in 4..=8, rotors at random positions
/// (‖p_i‖ ≤ 0.6 m) with random unit axes, c_f ∈ [0.005, 0.02], c_τ ∈ [0.001, 0.004], k_i = ±1,
/// m ∈ [0.5, 5] kg, J SPD; resampled until F2 is well conditioned (σ_min/σ_max ≥ 1e-2) and F1 b̂ ≠ 0.
pub fn random_platform(rng: &mut ChaCha8Rng, gains: &Gains) -> Rig {
    loop {
        let n = rng.random_range(4..=8);
        let rotors = (0..n)
            .map(|_| Rotor {
                position: (vector(rng, 0.3)).into(),
                axis: unit_vector(rng).into(),
                thrust_coefficient: rng.random_range(0.005..0.02),
                drag_coefficient: rng.random_range(0.001..0.004),
                direction: if rng.random::<bool>() { 1 } else { -1 },
                thrust_min: 0.0,
                thrust_max: f64::INFINITY,
            })
            .collect();
        let mass = rng.random_range(0.5..5.0);
        let inertia = spd(rng) * 0.1;
        let Ok(p) = Platform::new("random", mass, inertia, 9.81, rotors) else {
            continue;
        };
        let s = singular_values(&Allocation::new(&p).f2);
        if s.len() < 3 || s[2] < 1e-2 * s[0] {
            continue;
        }
        if let Some(rig) = Rig::new(&p, gains)
            && rig.hover.f1_b_norm > 1e-3 * rig.alloc.f1.norm()
        {
            return rig;
        }
    }
}

/// The audited platform's rig on even draws, a random platform on odd ones.
pub fn audited_or_random(ctx: &AuditContext, audited: &Rig, rng: &mut ChaCha8Rng) -> Rig {
    if rng.random::<bool>() {
        audited.clone()
    } else {
        random_platform(rng, &ctx.gains)
    }
}

/// A random state: p ~ N(0, 5²), v ~ N(0, 2²), R Haar, ω ~ N(0, 1).
pub fn random_state(rng: &mut ChaCha8Rng) -> State<f64> {
    State {
        p: vector(rng, 5.0),
        v: vector(rng, 2.0),
        r: rotation(rng).into_inner(),
        omega: vector(rng, 1.0),
    }
}

/// A random constant reference: p_r ~ N(0, 5²), heading uniform on S².
pub fn random_reference(rng: &mut ChaCha8Rng) -> Reference<f64> {
    Reference {
        position: vector(rng, 5.0),
        heading: unit_vector(rng),
    }
}

/// A state as JSON.
pub fn state_json(s: &State<f64>) -> Value {
    json!({ "p": vec_json(&s.p), "v": vec_json(&s.v), "R": mat_json(&s.r), "omega": vec_json(&s.omega) })
}

/// A reference as JSON.
pub fn reference_json(r: &Reference<f64>) -> Value {
    json!({ "p_r": vec_json(&r.position), "heading": vec_json(&r.heading) })
}

/// A rig's platform as JSON (enough to rebuild it with `Platform::new`).
pub fn platform_json(rig: &Rig) -> Value {
    serde_json::to_value(&rig.platform).unwrap_or(Value::Null)
}

/// A sample point: platform, state, reference.
fn point(rig: &Rig, s: &State<f64>, r: &Reference<f64>) -> Value {
    json!({ "platform": platform_json(rig), "state": state_json(s), "reference": reference_json(r) })
}

/// The first n entries of a padded rotor vector.
pub fn head(u: &model::RotorVector<f64>, n: usize) -> &[f64] {
    &u.as_slice()[..n]
}

// ---------------------------------------------------------------------------------------------
// Independent forms, written from the text
// ---------------------------------------------------------------------------------------------

/// f_r = −k_p e_p − k_v v + m g e3 (5.4).
pub fn reference_force_from_text(
    g: &Gains,
    m: f64,
    grav: f64,
    e_p: &Vector3<f64>,
    v: &Vector3<f64>,
) -> Vector3<f64> {
    -g.kp * e_p - g.kv * v + m * grav * Vector3::z()
}

/// R_d = R_w R_b (5.5)–(5.6) built independently: R_w = [w2 × w3, w2, w3] with w3 = f̂_r,
/// w2 = (w3 × r̂1)/‖w3 × r̂1‖ (App. D), and R_b the minimal rotation taking d⋆ to e3 (nalgebra).
pub fn desired_attitude_from_text(
    f_r: &Vector3<f64>,
    heading: &Vector3<f64>,
    d: &Vector3<f64>,
) -> Option<Matrix3<f64>> {
    let w3 = f_r.try_normalize(1e-12)?;
    let w2 = w3.cross(heading).try_normalize(1e-9)?;
    let r_w = Matrix3::from_columns(&[w2.cross(&w3), w2, w3]);
    let r_b = Rotation3::rotation_between(d, &Vector3::z())?.into_inner();
    Some(r_w * r_b)
}

/// e_R = ½ S⁻¹(R_dᵀR − RᵀR_d) (5.9), with S⁻¹ read off the entries.
pub fn attitude_error_from_text(r: &Matrix3<f64>, r_d: &Matrix3<f64>) -> Vector3<f64> {
    let m = (r_d.transpose() * r - r.transpose() * r_d) * 0.5;
    Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)])
}

/// τ_r = ω × Jω − k_R e_R − k_ω ω (5.10).
pub fn reference_moment_from_text(
    g: &Gains,
    j: &Matrix3<f64>,
    omega: &Vector3<f64>,
    e_r: &Vector3<f64>,
) -> Vector3<f64> {
    omega.cross(&(j * omega)) - g.kr * e_r - g.kw * omega
}

/// The spurious force P⋆⊥ R F1 F2† τ_r (5.21), with F2† = F2ᵀ(F2F2ᵀ)⁻¹ (rank F2 = 3).
pub fn spurious_force_from_text(rig: &Rig, r: &Matrix3<f64>, tau: &Vector3<f64>) -> Vector3<f64> {
    let fc = r * rig.hover.d_star;
    let m = r * force_of_moment(rig, tau);
    m - fc * fc.dot(&m)
}

/// F1 F2† τ with F2† = F2ᵀ(F2F2ᵀ)⁻¹ (body frame).
fn force_of_moment(rig: &Rig, tau: &Vector3<f64>) -> Vector3<f64> {
    let u = moment_input_from_text(rig, tau);
    let f = &rig.alloc.f1 * u;
    Vector3::new(f[0], f[1], f[2])
}

/// u_τ = F2† τ with F2† = F2ᵀ(F2F2ᵀ)⁻¹, the right inverse of a full-row-rank F2 (5.14).
pub fn moment_input_from_text(rig: &Rig, tau: &Vector3<f64>) -> DVector<f64> {
    let f2 = &rig.alloc.f2;
    let gram = f2 * f2.transpose();
    let t = DVector::from_column_slice(tau.as_slice());
    let y = gram.lu().solve(&t).unwrap_or_else(|| DVector::zeros(3));
    f2.transpose() * y
}

fn terms(rig: &Rig, s: &State<f64>, r: &Reference<f64>) -> ControlTerms<f64> {
    rig.ctrl.evaluate(s, r, None)
}

// ---------------------------------------------------------------------------------------------
// (4.7), (5.2): the hover input and the preferential direction
// ---------------------------------------------------------------------------------------------

/// (4.7): u = δ b̂ with δ = mg/‖F1 b̂‖ gives F2 u = 0 and R F1 u = mg e3 for any R with R d⋆ = e3.
pub fn eq_4_7(ctx: &AuditContext) -> Outcome {
    eq_4_7_scaled(ctx, 1.0).promised("the hover input gives zero moment and R F1 u = mg e3")
}

/// (4.7) with δ multiplied by `scale` (the negative control uses 1.01).
pub fn eq_4_7_scaled(ctx: &AuditContext, scale: f64) -> Outcome {
    let Some(rig) = Rig::of(ctx) else {
        return outside_class();
    };
    let weight = ctx.platform.mass * ctx.platform.gravity;
    identity_on_samples(
        ctx,
        "(4.7)",
        "audited platform; R = R_Z(ψ) R_b with ψ uniform in [0, 2π) (all attitudes with R d⋆ = e3)",
        |rng| {
            let delta = scale * rig.hover.hover_scale(&rig.platform);
            let u: Vec<f64> = rig.hover.b_hat.iter().map(|b| delta * b).collect();
            let yaw = Rotation3::from_axis_angle(
                &Vector3::z_axis(),
                rng.random_range(0.0..std::f64::consts::TAU),
            );
            let r = yaw.into_inner() * model::controller::rb_rotation(&rig.hover.d_star);
            let f = r * rig.f1_times(&u);
            let t = rig.f2_times(&u);
            let res = rel(f.as_slice(), (weight * Vector3::z()).as_slice())
                .max(t.norm() / weight.max(1.0));
            (
                res,
                json!({ "delta": delta, "u": u, "R": mat_json(&r), "R_F1_u": vec_json(&f), "mg": weight, "F2_u": vec_json(&t) }),
            )
        },
    )
}

/// (5.2): d⋆ = F1 b̂/‖F1 b̂‖ with b̂ a unit vector of ker F2, and f̂_c = F1 u/‖F1 u‖ = d⋆ for every u = s b̂, s > 0.
pub fn eq_5_2(ctx: &AuditContext) -> Outcome {
    let Some(audited) = Rig::of(ctx) else {
        return outside_class();
    };
    identity_on_samples(
        ctx,
        "(5.2)",
        "audited platform or a random class-5.1 platform (1:1), s log-uniform in [1, 1e4]",
        |rng| {
            let rig = audited_or_random(ctx, &audited, rng);
            let b = &rig.hover.b_hat;
            let f1b = &rig.alloc.f1 * b;
            let d = Vector3::new(f1b[0], f1b[1], f1b[2]) / f1b.norm();
            let s = 10f64.powf(4.0 * rng.random::<f64>());
            let fc = &rig.alloc.f1 * (b * s);
            let fc_hat = Vector3::new(fc[0], fc[1], fc[2]) / fc.norm();
            let kernel = (&rig.alloc.f2 * b).norm() / rig.alloc.f2.norm();
            let res = rel(d.as_slice(), rig.hover.d_star.as_slice())
                .max(rel(fc_hat.as_slice(), rig.hover.d_star.as_slice()))
                .max((b.norm() - 1.0).abs())
                .max(kernel);
            (
                res,
                json!({ "platform": platform_json(&rig), "b_hat": b.as_slice(), "d_star": vec_json(&rig.hover.d_star), "s": s }),
            )
        },
    )
    .promised("F1 b̂/‖F1 b̂‖ is the thrust direction of every u = s b̂, s > 0")
}

// ---------------------------------------------------------------------------------------------
// (5.4), (5.6), (5.10), (5.24): the reference force, attitude and moments
// ---------------------------------------------------------------------------------------------

/// (5.4): the controller's f_r against −K_p e_p − K_v v + mg e3.
pub fn eq_5_4(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_5_4_with(ctx, reference_force_from_text).as_conformance()
}

/// (5.4) against a supplied formula (the negative control flips a sign).
pub fn eq_5_4_with(
    ctx: &AuditContext,
    formula: impl Fn(&Gains, f64, f64, &Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
) -> Outcome {
    let Some(rig) = Rig::of(ctx) else {
        return outside_class();
    };
    identity_on_samples(
        ctx,
        "(5.4)",
        "audited platform and gains; random states and references",
        |rng| {
            let (s, r) = (random_state(rng), random_reference(rng));
            let t = terms(&rig, &s, &r);
            let want = formula(
                &ctx.gains,
                ctx.platform.mass,
                ctx.platform.gravity,
                &(s.p - r.position),
                &s.v,
            );
            (rel(t.f_r.as_slice(), want.as_slice()), point(&rig, &s, &r))
        },
    )
}

/// (5.6): R_d = R_w R_b is a rotation with R_d d⋆ = f̂_r, and equals the independent construction.
pub fn eq_5_6(ctx: &AuditContext) -> Outcome {
    let Some(rig) = Rig::of(ctx) else {
        return outside_class();
    };
    identity_on_samples(
        ctx,
        "(5.6)",
        "audited platform and gains; random states and references (R_w in the normalised form of App. D, R_b with unit axis)",
        |rng| {
            let (s, r) = (random_state(rng), random_reference(rng));
            let t = terms(&rig, &s, &r);
            let rd = t.r_d;
            let ortho = (rd.transpose() * rd - Matrix3::identity()).norm();
            let det = (rd.determinant() - 1.0).abs();
            let maps = rel(
                (rd * rig.hover.d_star).as_slice(),
                t.f_r.normalize().as_slice(),
            );
            let indep = desired_attitude_from_text(&t.f_r, &r.heading, &rig.hover.d_star)
                .map_or(f64::INFINITY, |m| rel(m.as_slice(), rd.as_slice()));
            let mut p = point(&rig, &s, &r);
            p["R_d"] = mat_json(&rd);
            (ortho.max(det).max(maps).max(indep), p)
        },
    )
    .promised("R_d is a rotation with R_d d⋆ = f̂_r")
}

/// (5.10): τ_r = ω × Jω − K_R e_R − K_ω ω, with R_d and e_R rebuilt independently.
pub fn eq_5_10(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    eq_5_10_with(ctx, reference_moment_from_text).as_conformance()
}

/// (5.10) against a supplied formula.
pub fn eq_5_10_with(
    ctx: &AuditContext,
    formula: impl Fn(&Gains, &Matrix3<f64>, &Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
) -> Outcome {
    let Some(rig) = Rig::of(ctx) else {
        return outside_class();
    };
    identity_on_samples(
        ctx,
        "(5.10)",
        "audited platform and gains; random states and references",
        |rng| {
            let (s, r) = (random_state(rng), random_reference(rng));
            let t = terms(&rig, &s, &r);
            let res = match desired_attitude_from_text(&t.f_r, &r.heading, &rig.hover.d_star) {
                Some(rd) => {
                    let e_r = attitude_error_from_text(&s.r, &rd);
                    let want = formula(&ctx.gains, &ctx.platform.inertia, &s.omega, &e_r);
                    rel(t.tau_r.as_slice(), want.as_slice())
                }
                None => f64::INFINITY,
            };
            (res, point(&rig, &s, &r))
        },
    )
}

/// (5.24): Lee's τ̃_r = ω × Jω − K_R e_R − K_ω e_ω − J(ω × RᵀR_d ω_d − RᵀR_d ω̇_d), e_ω = ω − RᵀR_d ω_d.
pub fn eq_5_24(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    let Some(rig) = Rig::of(ctx) else {
        return outside_class();
    };
    let (g, j) = (ctx.gains, ctx.platform.inertia);
    identity_on_samples(
        ctx,
        "(5.24)",
        "audited platform and gains; random states, references, ω_d ~ N(0, 1), ω̇_d ~ N(0, 1)",
        |rng| {
            let (s, r) = (random_state(rng), random_reference(rng));
            let (w_d, w_d_dot) = (vector(rng, 1.0), vector(rng, 1.0));
            let t = rig.ctrl.evaluate(&s, &r, Some((w_d, w_d_dot)));
            let res = match desired_attitude_from_text(&t.f_r, &r.heading, &rig.hover.d_star) {
                Some(rd) => {
                    let e_r = attitude_error_from_text(&s.r, &rd);
                    let q = s.r.transpose() * rd;
                    let e_w = s.omega - q * w_d;
                    let want = s.omega.cross(&(j * s.omega))
                        - g.kr * e_r
                        - g.kw * e_w
                        - j * (s.omega.cross(&(q * w_d)) - q * w_d_dot);
                    rel(t.tau_r.as_slice(), want.as_slice())
                }
                None => f64::INFINITY,
            };
            let mut p = point(&rig, &s, &r);
            p["omega_d"] = vec_json(&w_d);
            p["omega_d_dot"] = vec_json(&w_d_dot);
            (res, p)
        },
    )
    .as_conformance()
}

// ---------------------------------------------------------------------------------------------
// The wrench mapper (5.11)–(5.16)
// ---------------------------------------------------------------------------------------------

/// One wrench-mapper sample: a platform (audited or random), a state, a reference and the terms.
struct MapperSample {
    rig: Rig,
    s: State<f64>,
    r: Reference<f64>,
    t: ControlTerms<f64>,
}

fn mapper_sample(ctx: &AuditContext, audited: &Rig, rng: &mut ChaCha8Rng) -> MapperSample {
    let rig = audited_or_random(ctx, audited, rng);
    let (s, r) = (random_state(rng), random_reference(rng));
    let t = terms(&rig, &s, &r);
    MapperSample { rig, s, r, t }
}

const MAPPER_SAMPLER: &str = "audited platform or a random class-5.1 platform (1:1: n ∈ 4..=8, random positions/axes/coefficients, cond F2 ≤ 100), random states and references";

/// (5.11): the mapper realises w_r = [Rᵀf_r; τ_r]: its moment F2 u_r = τ_r exactly, and its force
/// F1 u_r matches Rᵀ f_r along d⋆, the only force direction free of the moment.
pub fn eq_5_11(ctx: &AuditContext) -> Outcome {
    let Some(audited) = Rig::of(ctx) else {
        return outside_class();
    };
    identity_on_samples(ctx, "(5.11)", MAPPER_SAMPLER, |rng| {
        let MapperSample { rig, s, r, t } = mapper_sample(ctx, &audited, rng);
        let n = rig.n();
        let w_force = s.r.transpose() * t.f_r;
        let moment = rig.f2_times(head(&t.u_r, n));
        let force = rig.f1_times(head(&t.u_r, n));
        let along = (force - w_force).dot(&rig.hover.d_star) / w_force.norm().max(1.0);
        (
            rel(moment.as_slice(), t.tau_r.as_slice()).max(along.abs()),
            point(&rig, &s, &r),
        )
    })
    .promised("the mapper realises τ_r exactly and Rᵀf_r along d⋆")
}

/// (5.12): u_r = u_τ + u_f with u_τ ∈ Im A2 = Im F2ᵀ and u_f ∈ Im B2 = ker F2.
pub fn eq_5_12(ctx: &AuditContext) -> Outcome {
    let Some(audited) = Rig::of(ctx) else {
        return outside_class();
    };
    identity_on_samples(ctx, "(5.12)", MAPPER_SAMPLER, |rng| {
        let MapperSample { rig, s, r, t } = mapper_sample(ctx, &audited, rng);
        let n = rig.n();
        let (a2, b2) = (row_space_basis(&rig.alloc.f2), kernel_basis(&rig.alloc.f2));
        let u_tau = DVector::from_column_slice(head(&t.u_tau, n));
        let u_f = DVector::from_column_slice(head(&t.u_r, n)) - &u_tau;
        let scale = DVector::from_column_slice(head(&t.u_r, n)).norm().max(1.0);
        let off_a = (&u_tau - &a2 * (a2.transpose() * &u_tau)).norm() / scale;
        let off_b = (&u_f - &b2 * (b2.transpose() * &u_f)).norm() / scale;
        (off_a.max(off_b), point(&rig, &s, &r))
    })
    .promised("u_τ ∈ Im F2ᵀ and u_f ∈ ker F2")
}

/// (5.13): under u_r = u_τ + u_f, [m p̈; J ω̇] = −[mg e3; ω × Jω] + [R F1 (u_τ + u_f); F2 u_τ]
/// (the plant's response, compared with the right-hand side evaluated from the split).
pub fn eq_5_13(ctx: &AuditContext) -> Outcome {
    let Some(audited) = Rig::of(ctx) else {
        return outside_class();
    };
    identity_on_samples(ctx, "(5.13)", MAPPER_SAMPLER, |rng| {
        let MapperSample { rig, s, r, t } = mapper_sample(ctx, &audited, rng);
        let n = rig.n();
        let (m, g, j) = (
            rig.platform.mass,
            rig.platform.gravity,
            rig.platform.inertia,
        );
        let d = rig.ctrl.plant.derivative(&s, &t.u_r);
        let u_tau = head(&t.u_tau, n);
        let u_f: Vec<f64> = head(&t.u_r, n)
            .iter()
            .zip(u_tau)
            .map(|(a, b)| a - b)
            .collect();
        let force = s.r * (rig.f1_times(u_tau) + rig.f1_times(&u_f)) - m * g * Vector3::z();
        let moment = rig.f2_times(u_tau) - s.omega.cross(&(j * s.omega));
        let res = rel((d.v_dot * m).as_slice(), force.as_slice())
            .max(rel((j * d.omega_dot).as_slice(), moment.as_slice()));
        (res, point(&rig, &s, &r))
    })
}

/// (5.14): u_τ = F2† τ_r, against F2ᵀ(F2F2ᵀ)⁻¹ τ_r (independent of the SVD pseudo-inverse).
pub fn eq_5_14(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    let Some(audited) = Rig::of(ctx) else {
        return outside_class();
    };
    identity_on_samples(ctx, "(5.14)", MAPPER_SAMPLER, |rng| {
        let MapperSample { rig, s, r, t } = mapper_sample(ctx, &audited, rng);
        let want = moment_input_from_text(&rig, &t.tau_r);
        (
            rel(head(&t.u_tau, rig.n()), want.as_slice()),
            point(&rig, &s, &r),
        )
    })
    .as_conformance()
}

/// (5.15): u_f = u_r − u_τ = b̂ c.
pub fn eq_5_15(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    let Some(audited) = Rig::of(ctx) else {
        return outside_class();
    };
    identity_on_samples(ctx, "(5.15)", MAPPER_SAMPLER, |rng| {
        let MapperSample { rig, s, r, t } = mapper_sample(ctx, &audited, rng);
        let n = rig.n();
        let u_f: Vec<f64> = head(&t.u_r, n)
            .iter()
            .zip(head(&t.u_tau, n))
            .map(|(a, b)| a - b)
            .collect();
        let want: Vec<f64> = rig.hover.b_hat.iter().map(|b| b * t.c).collect();
        (rel(&u_f, &want), point(&rig, &s, &r))
    })
    .as_conformance()
}

/// (5.16): c = argmin_c ‖R F1 b̂ c − (f_r − R F1 F2† τ_r)‖², checked against the normal equation
/// c = aᵀρ/aᵀa (a = R F1 b̂, ρ the residual force) to the audit tolerance, and against a brute
/// golden-section minimisation over [−C, C] (C = 2‖ρ‖/‖a‖ + 1) to 1e-6 of (|c| + ‖ρ‖/‖a‖ + 1).
pub fn eq_5_16(ctx: &AuditContext) -> Outcome {
    eq_5_16_with(ctx, |t| t.c)
        .promised("c is the least-squares minimiser (normal equation and a direct minimisation)")
}

/// (5.16) for a supplied c (the negative control perturbs the mapper's c).
pub fn eq_5_16_with(ctx: &AuditContext, c_of: impl Fn(&ControlTerms<f64>) -> f64) -> Outcome {
    let Some(audited) = Rig::of(ctx) else {
        return outside_class();
    };
    let tol = ctx.tolerance;
    identity_on_samples(ctx, "(5.16)", MAPPER_SAMPLER, |rng| {
        let MapperSample { rig, s, r, t } = mapper_sample(ctx, &audited, rng);
        let a = s.r * rig.f1_times(rig.hover.b_hat.as_slice());
        let rho = t.f_r - s.r * force_of_moment(&rig, &t.tau_r);
        let c = c_of(&t);
        let normal = a.dot(&rho) / a.norm_squared();
        let objective = |x: f64| (a * x - rho).norm_squared();
        let bound = 2.0 * rho.norm() / a.norm() + 1.0;
        let brute = golden_section(objective, -bound, bound, 300);
        let res_normal = (c - normal).abs() / normal.abs().max(1.0);
        // Golden section resolves the minimiser only to ~1e-8 (‖ρ‖/‖a‖): the objective is flat at its
        // minimum and dominated by the unreachable part of ρ. Its residual is taken relative to that
        // scale and 1e-6 of it is mapped onto the audit tolerance.
        let res_brute = (c - brute).abs() / (c.abs() + rho.norm() / a.norm() + 1.0);
        let res = res_normal.max(res_brute * tol / 1e-6);
        let mut p = point(&rig, &s, &r);
        p["c"] = json!(c);
        p["c_normal_equation"] = json!(normal);
        p["c_golden_section"] = json!(brute);
        (res, p)
    })
}

/// Golden-section minimisation of a unimodal function on [lo, hi].
fn golden_section(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, iters: usize) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..iters {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    0.5 * (lo + hi)
}

// ---------------------------------------------------------------------------------------------
// The spurious force (5.21) and Remark 2
// ---------------------------------------------------------------------------------------------

/// (5.21): the controller's spurious force equals P⋆⊥ R F1 F2† τ_r (independent pseudo-inverse), and
/// the applied force R F1 u_r decomposes as f_r + X + spurious force ((5.19) with X of (5.20)).
pub fn eq_5_21(ctx: &AuditContext) -> Outcome {
    let Some(audited) = Rig::of(ctx) else {
        return outside_class();
    };
    identity_on_samples(ctx, "(5.21)", MAPPER_SAMPLER, |rng| {
        let MapperSample { rig, s, r, t } = mapper_sample(ctx, &audited, rng);
        let spurious = spurious_force_from_text(&rig, &s.r, &t.tau_r);
        let applied = s.r * rig.f1_times(head(&t.u_r, rig.n()));
        let fc = s.r * rig.hover.d_star;
        let x = fc * fc.dot(&t.f_r) - t.f_r;
        let res = rel(t.spurious_force.as_slice(), spurious.as_slice())
            .max(rel(applied.as_slice(), (t.f_r + x + spurious).as_slice()));
        (res, point(&rig, &s, &r))
    })
}

/// An orthonormal basis of the column space of a 3 × k matrix (σ > 1e-9 σ_max).
fn column_space(m: &DMatrix<f64>) -> DMatrix<f64> {
    if m.ncols() == 0 {
        return DMatrix::zeros(3, 0);
    }
    let svd = m.clone().svd(true, false);
    let u = svd.u.expect("requested U");
    let smax = svd.singular_values.max();
    let cols: Vec<_> = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] > 1e-9 * smax && smax > 0.0)
        .map(|i| u.column(i).into_owned())
        .collect();
    if cols.is_empty() {
        DMatrix::zeros(3, 0)
    } else {
        DMatrix::from_columns(&cols)
    }
}

/// How far the body-frame spurious force s_B = Rᵀ(spurious) is from 𝔉_A ∩ 𝔉_B⊥: its relative
/// component outside 𝔉_A = Im F1A2 and its relative component inside 𝔉_B = Im F1B2.
fn remark_2_defect(rig: &Rig, s_body: &Vector3<f64>) -> (f64, f64) {
    let f2 = &rig.alloc.f2;
    let fa = column_space(&(&rig.alloc.f1 * row_space_basis(f2)));
    let fb = column_space(&(&rig.alloc.f1 * kernel_basis(f2)));
    let sv = DVector::from_column_slice(s_body.as_slice());
    let norm = sv.norm().max(f64::MIN_POSITIVE);
    let outside_a = (&sv - &fa * (fa.transpose() * &sv)).norm() / norm;
    let inside_b = (&fb * (fb.transpose() * &sv)).norm() / norm;
    (outside_a, inside_b)
}

/// Remark 2: the spurious force P⋆⊥ R F1 F2† τ_r lies in 𝔉_A ∩ 𝔉_B⊥ (read in the body frame:
/// Rᵀ × spurious force ∈ Im F1A2 ∩ (Im F1B2)⊥).
///
/// P⋆⊥ removes only the component along R d⋆: when dim 𝔉_B ≥ 2 (a D2 platform, e.g. a tilted
/// pentarotor: dim ker F2 = 2) the rest of 𝔉_B survives, and when 𝔉_A is a proper subspace not
/// containing d⋆, (I − d⋆d⋆ᵀ) moves the force out of 𝔉_A.
pub fn remark_2(ctx: &AuditContext) -> Outcome {
    remark_2_with(ctx, |rig, s, t| {
        spurious_force_from_text(rig, &s.r, &t.tau_r)
    })
}

/// Remark 2 for a supplied world-frame spurious force (a test injects one that obeys the remark).
pub fn remark_2_with(
    ctx: &AuditContext,
    spurious: impl Fn(&Rig, &State<f64>, &ControlTerms<f64>) -> Vector3<f64>,
) -> Outcome {
    let Some(audited) = Rig::of(ctx) else {
        return outside_class();
    };
    let mut rng = ctx.rng("Remark 2");
    let n = ctx.budget.max(1);
    let tol = 1e-8;
    let (mut worst_audited, mut worst_random) = (0.0f64, 0.0f64);
    let mut violations = 0usize;
    let mut cex: Option<(f64, Value)> = None;
    for k in 0..n {
        let rig = if k % 2 == 0 {
            audited.clone()
        } else {
            random_platform(&mut rng, &ctx.gains)
        };
        let (s, r) = (random_state(&mut rng), random_reference(&mut rng));
        let t = terms(&rig, &s, &r);
        let sp = spurious(&rig, &s, &t);
        if sp.norm() < 1e-9 * t.f_r.norm().max(1.0) {
            continue;
        }
        let (out_a, in_b) = remark_2_defect(&rig, &(s.r.transpose() * sp));
        let defect = out_a.max(in_b);
        if k % 2 == 0 {
            worst_audited = worst_audited.max(defect);
        } else {
            worst_random = worst_random.max(defect);
        }
        if defect > tol {
            violations += 1;
            if cex.as_ref().is_none_or(|(d, _)| defect > *d) {
                let mut p = point(&rig, &s, &r);
                p["spurious_force_world"] = vec_json(&sp);
                p["spurious_force_body"] = vec_json(&(s.r.transpose() * sp));
                p["relative_component_outside_F_A"] = json!(out_a);
                p["relative_component_inside_F_B"] = json!(in_b);
                p["dim_ker_F2"] = json!(kernel_basis(&rig.alloc.f2).ncols());
                cex = Some((defect, p));
            }
        }
    }
    let evidence = json!({
        "samples": n, "sampler": "even draws: audited platform; odd draws: random class-5.1 platforms (n ∈ 4..=8); random states and references",
        "tolerance": tol, "violations": violations,
        "worst_relative_defect_audited_platform": worst_audited,
        "worst_relative_defect_random_platforms": worst_random,
        "reading": "body frame: Rᵀ·(spurious force) ∈ 𝔉_A ∩ 𝔉_B⊥ with 𝔉_A = Im F1A2, 𝔉_B = Im F1B2",
        "what_holds": "the spurious force is ⊥ R d⋆ and, in the body frame, in (I − d⋆d⋆ᵀ)𝔉_A",
    });
    match cex {
        None => Outcome::holds_on_samples(
            format!(
                "the spurious force lay in R(𝔉_A ∩ 𝔉_B⊥) at all {n} samples (relative defect ≤ {tol:e})"
            ),
            evidence,
        ),
        Some((d, p)) => Outcome::violated(
            format!(
                "P⋆⊥ removes only the R d⋆ component: the spurious force leaves 𝔉_A ∩ 𝔉_B⊥ at {violations} of {n} samples (worst relative defect {d:.3}); it holds on the audited platform (worst defect {worst_audited:.1e}), fails on platforms with dim 𝔉_B ≥ 2 or 𝔉_A ≠ ℝ³"
            ),
            evidence,
            p,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(200)
    }

    /// Remark 2 is violated on other platforms (its counterexample), but holds on the audited one
    /// (the verdicts of this file's checks are pinned once, by tests/reviewed_verdicts.tsv and the
    /// audit snapshots).
    #[test]
    fn remark_2_holds_on_the_audited_platform() {
        let r2 = remark_2(&ctx());
        assert!(
            r2.evidence["worst_relative_defect_audited_platform"]
                .as_f64()
                .unwrap()
                < 1e-8
        );
    }

    #[test]
    fn remark_2_counterexample_reproduces() {
        let o = remark_2(&ctx());
        let p = o.counterexample.unwrap();
        let platform: Platform = {
            let v = &p["platform"];
            let rotors: Vec<Rotor> = serde_json::from_value(
                v["rotors"]
                    .clone()
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|r| {
                        let mut r = r.clone();
                        r["thrust_max"] = json!(f64::MAX);
                        r
                    })
                    .collect::<Vec<_>>()
                    .into(),
            )
            .unwrap();
            let j: Vec<f64> = serde_json::from_value(v["inertia"].clone()).unwrap();
            Platform::new(
                "cex",
                v["mass"].as_f64().unwrap(),
                Matrix3::from_column_slice(&j),
                v["gravity"].as_f64().unwrap(),
                rotors,
            )
            .unwrap()
        };
        let rig = Rig::new(&platform, &Gains::THESIS).unwrap();
        let s_body: Vec<f64> = serde_json::from_value(p["spurious_force_body"].clone()).unwrap();
        let (out_a, in_b) = remark_2_defect(&rig, &Vector3::from_column_slice(&s_body));
        assert!(out_a.max(in_b) > 1e-6);
    }

    #[test]
    fn negative_controls_are_flagged() {
        let c = ctx();
        assert_eq!(
            eq_4_7_scaled(&c, 1.01).verdict,
            Verdict::Violated,
            "1 % thrust excess"
        );
        assert_eq!(
            eq_5_4_with(&c, |g, m, grav, e_p, v| g.kp * e_p - g.kv * v
                + m * grav * Vector3::z())
            .verdict,
            Verdict::Violated
        );
        assert_eq!(
            eq_5_10_with(&c, |g, j, w, e| w.cross(&(j * w)) + g.kr * e - g.kw * w).verdict,
            Verdict::Violated
        );
        assert_eq!(
            eq_5_16_with(&c, |t| t.c * 1.001).verdict,
            Verdict::Violated,
            "a non-minimising c"
        );
        // A force that does lie in 𝔉_A ∩ 𝔉_B⊥ (the zero force is excluded; use the audited-platform
        // projection onto d⋆⊥ of a vector of 𝔉_A = ℝ³ only on the audited platform) passes on it.
        let mut thesis_only = c.clone();
        thesis_only.budget = 1;
        let o = remark_2_with(&thesis_only, |rig, s, t| {
            spurious_force_from_text(rig, &s.r, &t.tau_r)
        });
        assert_eq!(o.verdict, Verdict::HoldsOnSamples, "{}", o.summary);
    }
}
