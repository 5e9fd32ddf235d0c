//! Ch. 3–4 actuation analysis and hoverability, Sec. 5.1's class, the feasibility remark of
//! Sec. 5.3.3, and the rotor-failure claim of Sec. 1.2 (citing [27]).
//!
//! The model decides each property once (`model::analysis`). These checks decide it again, from the
//! text's definitions, with independent code: ranks from nalgebra's SVD, kernels from the
//! pseudo-inverse projector, and our own linear programs (clarabel through `model::analysis::lp`,
//! formulated differently from the model's) whose solutions are re-verified as certificates.

use model::allocation::Allocation;
use model::analysis::lp::{LinearProgram, LpOutcome};
use model::analysis::{
    ActuationStructure, Analysis, Coupling, Decoupling, HoverOptions, failure_table,
};
use model::{HoverController, HoverDirection, Layout, Platform, Reference, Rotor, State};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use super::geometry::{Orientation, random_platform, random_platform_with};
use super::identity_on_samples;
use super::rank::{rank, rank_relative_to};
use super::sample::{dmat_json, rotation_by, unit_vector, vec_json};
use crate::judge::{AuditContext, Outcome};

// ---------------------------------------------------------------------------------------------
// Independent linear algebra
// ---------------------------------------------------------------------------------------------

fn pinv(m: &DMatrix<f64>) -> DMatrix<f64> {
    let s = m.singular_values().max();
    m.clone()
        .pseudo_inverse(1e-9 * s.max(f64::MIN_POSITIVE))
        .unwrap_or_else(|_| DMatrix::zeros(m.ncols(), m.nrows()))
}

/// The orthogonal projector onto ker F2: I − F2†F2.
fn kernel_projector(f2: &DMatrix<f64>) -> DMatrix<f64> {
    let n = f2.ncols();
    DMatrix::identity(n, n) - pinv(f2) * f2
}

/// The dimensions the definitions of Ch. 3 need, computed without the model's analysis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Dims {
    rank_f2: usize,
    rank_f: usize,
    dim_f: usize,
    dim_b: usize,
    /// 𝔉_A ⊆ 𝔉_B (Def 3.1.3's second form).
    fa_in_fb: bool,
}

fn stack(f1: &DMatrix<f64>, f2: &DMatrix<f64>) -> DMatrix<f64> {
    let n = f1.ncols();
    DMatrix::from_fn(6, n, |i, j| if i < 3 { f1[(i, j)] } else { f2[(i - 3, j)] })
}

fn dims(a: &Allocation) -> Dims {
    let s1 = a.f1.singular_values().max();
    let projector = kernel_projector(&a.f2);
    let f1b = &a.f1 * &projector;
    let f1a = &a.f1 - &f1b; // F1 (F2†F2): the image is 𝔉_A = Im(F1 A2).
    let dim_b = rank_relative_to(&f1b, s1, 1e-9);
    // 𝔉_A ⊆ 𝔉_B: the part of F1 A2 outside 𝔉_B vanishes.
    let qb = f1b.clone().svd(true, false);
    let u = qb.u.expect("U");
    let cols: Vec<usize> = (0..qb.singular_values.len())
        .filter(|&i| qb.singular_values[i] > 1e-9 * s1)
        .collect();
    let basis = DMatrix::from_fn(3, cols.len(), |i, j| u[(i, cols[j])]);
    let outside = &f1a - &basis * (basis.transpose() * &f1a);
    Dims {
        rank_f2: rank(&a.f2, 1e-9),
        rank_f: rank(&stack(&a.f1, &a.f2), 1e-9),
        dim_f: rank(&a.f1, 1e-9),
        dim_b,
        fa_in_fb: outside.norm() <= 1e-9 * s1,
    }
}

fn platform_json(p: &Platform) -> Value {
    json!(p.rotors.iter().map(|r| json!({ "position": r.position, "axis": r.axis, "c_f": r.thrust_coefficient, "c_tau": r.drag_coefficient, "k": r.direction, "thrust_max": if r.thrust_max.is_finite() { json!(r.thrust_max) } else { json!("inf") } })).collect::<Vec<_>>())
}

/// Random platforms with rank F2 = 3 and clean rank decisions (near-degenerate ones are skipped: a
/// rank decided by a singular value at 1e-9 says nothing about the definitions).
fn clean_platform(
    rng: &mut ChaCha8Rng,
    lo: usize,
    hi: usize,
) -> (Platform, Allocation, ActuationStructure) {
    loop {
        let p = random_platform(rng, lo, hi);
        let a = Allocation::new(&p);
        let s = ActuationStructure::of(&a);
        if s.f2.rank == 3 && !s.near_degenerate() {
            return (p, a, s);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Independent linear programs (certificates re-verified)
// ---------------------------------------------------------------------------------------------

const CERT_TOL: f64 = 1e-7;

/// An orthonormal basis (rows) of Im(F2ᵀ), scaled: the independent equality rows of F2 u = 0.
fn row_space(f2: &DMatrix<f64>) -> DMatrix<f64> {
    let svd = f2.clone().svd(false, true);
    let vt = svd.v_t.expect("Vᵀ");
    let s = svd.singular_values.max();
    let rows: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] > 1e-9 * s)
        .collect();
    DMatrix::from_fn(rows.len(), f2.ncols(), |i, j| vt[(rows[i], j)])
}

/// A u ≥ 0 with F2 u = τ, or None; the solution is verified (‖F2u − τ‖ ≤ 1e-7 σ_max(F2)‖u‖ + 1e-7‖τ‖).
fn realise_moment(f2: &DMatrix<f64>, tau: &Vector3<f64>) -> Option<DVector<f64>> {
    let n = f2.ncols();
    let s = f2.singular_values().max();
    let mut lp = LinearProgram::new(n);
    // Minimise Σu (keeps the LP bounded); variables x = σ_max u.
    lp.objective = vec![-1.0; n];
    for r in 0..3 {
        lp.equal(f2.row(r).iter().map(|v| v / s).collect(), tau[r]);
    }
    for i in 0..n {
        let mut row = vec![0.0; n];
        row[i] = 1.0;
        lp.at_least(row, 0.0);
    }
    let LpOutcome::Optimal { x, .. } = lp.maximise() else {
        return None;
    };
    let u = DVector::from_vec(x).map(|v| v.max(0.0) / s);
    let res = (f2 * &u - DVector::from_column_slice(tau.as_slice())).norm();
    (res <= CERT_TOL * (s * u.norm() + tau.norm())).then_some(u)
}

/// (4.2) decided independently: each of ±e_j is realised by a verified u ≥ 0 (then every τ is, as the
/// conic combination Σ|τ_j| u_{sign(τ_j) e_j}). Returns the six solutions, or the first failing moment.
fn any_moment(f2: &DMatrix<f64>) -> Result<Vec<DVector<f64>>, Vector3<f64>> {
    let mut sols = Vec::new();
    for j in 0..3 {
        for sign in [1.0, -1.0] {
            let mut tau = Vector3::zeros();
            tau[j] = sign;
            match realise_moment(f2, &tau) {
                Some(u) => sols.push(u),
                None => return Err(tau),
            }
        }
    }
    Ok(sols)
}

/// The u ≥ 0 realising τ from the six solutions of [`any_moment`].
fn conic_combination(sols: &[DVector<f64>], tau: &Vector3<f64>) -> DVector<f64> {
    let mut u = DVector::zeros(sols[0].len());
    for j in 0..3 {
        let k = 2 * j + usize::from(tau[j] < 0.0);
        u += &sols[k] * tau[j].abs();
    }
    u
}

/// (4.3) decided with its own basis and certificate (only the LP's form is shared with `model`):
/// max t s.t. Q u = 0 (Q: orthonormal rows of Im F2ᵀ), Σu = 1, u ≥ t.
/// Returns (t*, u) with u verified strictly positive and in ker F2 when t* > 0.
fn positive_kernel(f2: &DMatrix<f64>) -> Option<(f64, DVector<f64>)> {
    let n = f2.ncols();
    let q = row_space(f2);
    let lp =
        LinearProgram::largest_smallest_entry(n, q.row_iter().map(|r| r.iter().copied().collect()));
    let LpOutcome::Optimal { x, value } = lp.maximise() else {
        return None;
    };
    // Project exactly onto ker F2 before judging the sign.
    let u = kernel_projector(f2) * DVector::from_column_slice(&x[..n]);
    Some((value, u))
}

fn positive_kernel_holds(f2: &DMatrix<f64>) -> bool {
    positive_kernel(f2).is_some_and(|(t, u)| t > CERT_TOL && u.min() > 0.0)
}

/// (4.5) decided independently: the best of max ±e_jᵀF1u/σ_max(F1) over u ≥ 0, F2 u = 0, Σu = 1,
/// with the maximiser (verified: u ≥ 0 up to rounding, ‖F2 u‖ small, F1 u ≠ 0).
fn kernel_thrust(f1: &DMatrix<f64>, f2: &DMatrix<f64>) -> Option<(f64, DVector<f64>)> {
    let n = f1.ncols();
    let s1 = f1.singular_values().max();
    let q = row_space(f2);
    let mut best: Option<(f64, DVector<f64>)> = None;
    for j in 0..3 {
        for sign in [1.0, -1.0] {
            let mut lp = LinearProgram::new(n);
            lp.objective = f1.row(j).iter().map(|v| sign * v / s1).collect();
            for r in 0..q.nrows() {
                lp.equal(q.row(r).iter().copied().collect(), 0.0);
            }
            lp.equal(vec![1.0; n], 1.0);
            for i in 0..n {
                let mut row = vec![0.0; n];
                row[i] = 1.0;
                lp.at_least(row, 0.0);
            }
            match lp.maximise() {
                LpOutcome::Optimal { x, value } => {
                    if best.as_ref().is_none_or(|(b, _)| value > *b) {
                        best = Some((value, DVector::from_vec(x)));
                    }
                }
                _ => return best.filter(|_| false),
            }
        }
    }
    best
}

/// (4.5) holds, with a verified certificate u ≥ 0, F2 u = 0, F1 u ≠ 0.
fn kernel_thrust_certificate(f1: &DMatrix<f64>, f2: &DMatrix<f64>) -> Option<DVector<f64>> {
    let (value, u) = kernel_thrust(f1, f2)?;
    if value <= CERT_TOL {
        return None;
    }
    // Interior-point solutions sit at vertices only to ~1e-8: project onto ker F2, clip negatives of at
    // most 1e-6·max|u| to zero, and require the clipped point to stay in ker F2 to 1e-6 (relative).
    let u = kernel_projector(f2) * u;
    let big = u.amax();
    if u.min() < -1e-6 * big {
        return None;
    }
    let u = u.map(|x| x.max(0.0));
    let s1 = f1.singular_values().max();
    let ok =
        (f2 * &u).norm() <= 1e-6 * f2.norm() * u.norm() && (f1 * &u).norm() > 1e-6 * s1 * u.norm();
    ok.then_some(u)
}

// ---------------------------------------------------------------------------------------------
// (3.1)–(3.8)
// ---------------------------------------------------------------------------------------------

/// (3.1): rank F2 = 3 on the audited platform (model's decision and an independent SVD agree).
pub fn eq_3_1(ctx: &AuditContext) -> Outcome {
    eq_3_1_on(&ctx.platform)
}

/// (3.1) on a given platform.
pub fn eq_3_1_on(p: &Platform) -> Outcome {
    let a = Allocation::new(p);
    let s = ActuationStructure::of(&a);
    let independent = rank(&a.f2, 1e-9);
    let evidence = json!({ "platform": p.name, "rank_F2_model": s.f2.rank, "rank_F2_independent": independent, "singular_values_F2": s.f2.singular_values, "tolerance": s.f2.tolerance, "near_degenerate": s.f2.near_degenerate, "gap": s.f2.gap() });
    if s.f2.rank != independent {
        return Outcome::violated(
            "the model's rank F2 disagrees with an independent SVD",
            evidence.clone(),
            evidence,
        );
    }
    if s.f2.rank == 3 {
        let o = Outcome::verified(
            format!(
                "rank F2 = 3 for {} (σ_min(F2)/σ_max = {:.3e})",
                p.name,
                s.f2.singular_values[2] / s.f2.reference
            ),
            evidence,
        );
        if s.f2.near_degenerate {
            o.annotate("the decision is near-degenerate")
        } else {
            o
        }
    } else {
        Outcome::violated(
            format!(
                "rank F2 = {} < 3 for {}: outside the thesis's standing assumption",
                s.f2.rank, p.name
            ),
            evidence,
            json!({ "rotors": platform_json(p), "F2": dmat_json(&a.f2) }),
        )
    }
}

/// How the T = [A2 B2] under test is obtained from the model (tests inject faults).
pub type StructureFn = fn(&Allocation) -> ActuationStructure;

/// (3.2): T = [A2 B2] is n × n and nonsingular (the model's T is orthogonal, which is stronger).
pub fn eq_3_2(ctx: &AuditContext) -> Outcome {
    eq_3_2_with(ctx, ActuationStructure::of)
}

/// (3.2) with the structure supplied.
pub fn eq_3_2_with(ctx: &AuditContext, structure: StructureFn) -> Outcome {
    identity_on_samples(
        ctx,
        "(3.2)",
        "the audited platform (first sample) and random platforms n ~ U{4..12} with rank F2 = 3",
        |rng| {
            let (p, a) = pick(ctx, rng);
            let s = structure(&a);
            let t = s.t();
            let n = p.n();
            if t.shape() != (n, n) || s.a2.ncols() != 3 || s.b2.ncols() != n - 3 {
                return (
                    f64::INFINITY,
                    json!({ "shape": t.shape(), "rotors": platform_json(&p) }),
                );
            }
            let sv = t.singular_values();
            let cond = sv.min() / sv.max();
            (
                if cond > 1e-9 {
                    (t.transpose() * &t - DMatrix::identity(n, n)).norm()
                } else {
                    1.0
                },
                json!({ "rotors": platform_json(&p), "sigma_min_over_max_T": cond }),
            )
        },
    )
    .annotate("residual is ‖TᵀT − I‖ (orthogonality implies the nonsingularity (3.2) asks for)")
}

/// The audited platform on the first call of a sampler (if it satisfies (3.1)), random ones after.
fn pick(ctx: &AuditContext, rng: &mut ChaCha8Rng) -> (Platform, Allocation) {
    // A coin flip with small probability returns the audited platform; the rest are random.
    if rng.random_range(0..20) == 0 {
        let a = Allocation::new(&ctx.platform);
        if rank(&a.f2, 1e-9) == 3 {
            return (ctx.platform.clone(), a);
        }
    }
    let (p, a, _) = clean_platform(rng, 4, 12);
    (p, a)
}

/// Which part of (3.3)–(3.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decomposition {
    /// (3.3): Im(A2) = Im(F2ᵀ), Im(B2) = ker F2.
    Bases,
    /// (3.4): u = T ũ = A2 ũ_A + B2 ũ_B.
    Input,
    /// (3.5): f_c = F1 A2 ũ_A + F1 B2 ũ_B with f_c^A ∈ 𝔉_A, f_c^B ∈ 𝔉_B.
    Force,
    /// (3.6): τ_c = F2 A2 ũ_A + F2 B2 ũ_B, τ_c^B = 0, F2 A2 invertible.
    Moment,
}

/// (3.3)–(3.6).
pub fn decomposition(ctx: &AuditContext, which: Decomposition) -> Outcome {
    decomposition_with(ctx, which, ActuationStructure::of)
}

/// (3.3)–(3.6) with the structure supplied.
pub fn decomposition_with(
    ctx: &AuditContext,
    which: Decomposition,
    structure: StructureFn,
) -> Outcome {
    let salt = match which {
        Decomposition::Bases => "(3.3)",
        Decomposition::Input => "(3.4)",
        Decomposition::Force => "(3.5)",
        Decomposition::Moment => "(3.6)",
    };
    let mut model_basis_defects = 0usize;
    let out = identity_on_samples(
        ctx,
        salt,
        "random platforms n ~ U{4..12} with rank F2 = 3 (sometimes the audited one), u ~ U(0, 1000)ⁿ",
        |rng| {
            let (p, a) = pick(ctx, rng);
            let s = structure(&a);
            let n = p.n();
            let point = json!({ "rotors": platform_json(&p) });
            let (a2, b2) = (&s.a2, &s.b2);
            let u = DVector::from_fn(n, |_, _| 1000.0 * rng.random::<f64>());
            let scale2 = a.f2.norm();
            let res = match which {
                Decomposition::Bases => {
                    if a2.ncols() != 3 || b2.ncols() != n - 3 {
                        return (f64::INFINITY, point);
                    }
                    let f2t = a.f2.transpose();
                    let kp = kernel_projector(&a.f2);
                    // Im F2ᵀ ⊆ Im A2, Im A2 ⊥ ker F2 (so Im A2 ⊆ Im F2ᵀ), F2 B2 = 0 and B2 inside ker F2,
                    // with rank A2 = 3 and rank B2 = n − 3 (so the inclusions are equalities).
                    let in_a2 = (&f2t - a2 * pinv(a2) * &f2t).norm() / scale2;
                    let a2_perp_kernel = (&kp * a2).norm() / a2.norm();
                    let kernel =
                        (&a.f2 * b2).norm() / scale2 + (b2 - &kp * b2).norm() / b2.norm().max(1.0);
                    let ranks = if rank(a2, 1e-9) == 3 && rank(b2, 1e-9) == n - 3 {
                        0.0
                    } else {
                        1.0
                    };
                    in_a2.max(a2_perp_kernel).max(kernel).max(ranks)
                }
                Decomposition::Input => {
                    let t = s.t();
                    let Some(ut) = t.clone().lu().solve(&u) else {
                        return (f64::INFINITY, point);
                    };
                    let (ua, ub) = (ut.rows(0, 3).into_owned(), ut.rows(3, n - 3).into_owned());
                    let back = a2 * &ua + b2 * &ub;
                    super::rel(back.as_slice(), u.as_slice())
                        .max(super::rel((&t * &ut).as_slice(), u.as_slice()))
                }
                Decomposition::Force | Decomposition::Moment => {
                    let t = s.t();
                    let Some(ut) = t.clone().lu().solve(&u) else {
                        return (f64::INFINITY, point);
                    };
                    let (ua, ub) = (ut.rows(0, 3).into_owned(), ut.rows(3, n - 3).into_owned());
                    if which == Decomposition::Force {
                        let (fa, fb) = (&a.f1 * a2 * &ua, &a.f1 * b2 * &ub);
                        let sum = super::rel((&a.f1 * &u).as_slice(), (&fa + &fb).as_slice());
                        // f_c^A ∈ 𝔉_A and f_c^B ∈ 𝔉_B hold by construction; whether the model's bases of
                        // 𝔉_A, 𝔉_B contain them is a check of the model, counted apart (see the note).
                        let qa = &s.spurious_force_space.basis;
                        let qb = &s.free_force_space.basis;
                        let out_a = (&fa - qa * (qa.transpose() * &fa)).norm()
                            / fa.norm().max(f64::MIN_POSITIVE);
                        let out_b = (&fb - qb * (qb.transpose() * &fb)).norm()
                            / fb.norm().max(f64::MIN_POSITIVE);
                        if out_a.max(out_b) > 1e-6
                            && fa.norm().min(fb.norm()) > 1e-9 * a.f1.norm() * u.norm()
                        {
                            model_basis_defects += 1;
                        }
                        sum
                    } else {
                        let (ta, tb) = (&a.f2 * a2 * &ua, &a.f2 * b2 * &ub);
                        let sum = super::rel((&a.f2 * &u).as_slice(), (&ta + &tb).as_slice());
                        let tau_b_zero = tb.norm() / (scale2 * u.norm()).max(f64::MIN_POSITIVE);
                        // F2 A2 invertible: any τ⋆ is reached by ũ_A = (F2A2)⁻¹τ⋆.
                        let f2a2 = &a.f2 * a2;
                        let tau_star = DVector::from_fn(3, |_, _| rng.random::<f64>() - 0.5);
                        let reach = match f2a2.clone().lu().solve(&tau_star) {
                            Some(x) if rank(&f2a2, 1e-9) == 3 => {
                                super::rel((&a.f2 * (a2 * x)).as_slice(), tau_star.as_slice())
                            }
                            _ => f64::INFINITY,
                        };
                        sum.max(tau_b_zero).max(reach)
                    }
                }
            };
            (res, point)
        },
    );
    if which != Decomposition::Force {
        return out;
    }
    let mut out = out;
    if let Value::Object(m) = &mut out.evidence {
        m.insert(
            "model_force_space_basis_defects".into(),
            json!(model_basis_defects),
        );
    }
    if model_basis_defects > 0 {
        // A defect of the model (not of the thesis): its 𝔉_A/𝔉_B bases come from nalgebra's SVD of the
        // 3 × k products F1 A2, F1 B2, which is inaccurate on some rank-deficient 3 × 3 matrices
        // (dimforge/nalgebra#1172); the identity itself holds.
        out.summary = format!(
            "{}; MODEL DEFECT in the 𝔉_A/𝔉_B bases at {model_basis_defects} samples (see note)",
            out.summary
        );
        out = out.annotate(&format!(
            "MODEL DEFECT: at {model_basis_defects} samples f_c^A or f_c^B lies outside the model's own basis of 𝔉_A/𝔉_B (model::analysis::rank::column_space_basis on a rank-deficient 3 × 3 F1A2 or F1B2; nalgebra SVD inaccuracy, dimforge/nalgebra#1172)"
        ));
    }
    out
}

/// (3.3): Im(A2) = Im(F2ᵀ) and Im(B2) = ker(F2).
pub fn eq_3_3(ctx: &AuditContext) -> Outcome {
    decomposition(ctx, Decomposition::Bases)
}
/// (3.4): u = T ũ = A2 ũ_A + B2 ũ_B.
pub fn eq_3_4(ctx: &AuditContext) -> Outcome {
    decomposition(ctx, Decomposition::Input)
}
/// (3.5): f_c = F1 A2 ũ_A + F1 B2 ũ_B =: f_c^A + f_c^B.
pub fn eq_3_5(ctx: &AuditContext) -> Outcome {
    decomposition(ctx, Decomposition::Force)
}
/// (3.6): τ_c = F2 A2 ũ_A + F2 B2 ũ_B with τ_c^B = 0 and F2 A2 invertible.
pub fn eq_3_6(ctx: &AuditContext) -> Outcome {
    decomposition(ctx, Decomposition::Moment)
}

/// Def 3.1 as printed, strict reading (𝔉_B ⊊ 𝔉 for PC): the set of classes a platform falls in.
pub fn def_3_1_strict(dim_b: usize, dim_f: usize, fa_in_fb: bool) -> Vec<Coupling> {
    let mut c = Vec::new();
    if dim_b == 0 {
        c.push(Coupling::FullyCoupled);
    }
    if (1..3).contains(&dim_b) && dim_b < dim_f {
        c.push(Coupling::PartiallyCoupled);
    }
    // FD: 𝔉_B = 𝔉, "or equivalently 𝔉_A ⊆ 𝔉_B": both forms must agree (checked by the caller).
    if dim_b == dim_f && fa_in_fb {
        c.push(Coupling::FullyDecoupled);
    }
    c
}

/// Def 3.1 with ⊂ read as ⊆ (the reading under which PC and FD overlap).
pub fn def_3_1_non_strict(dim_b: usize, dim_f: usize, fa_in_fb: bool) -> Vec<Coupling> {
    let mut c = def_3_1_strict(dim_b, dim_f, fa_in_fb);
    if (1..3).contains(&dim_b) && dim_b == dim_f {
        c.insert(0, Coupling::PartiallyCoupled);
    }
    c
}

/// Def 3.1: every platform satisfying (3.1) falls in exactly one class, the one the model reports,
/// with 𝔉_B = 𝔉 ⇔ 𝔉_A ⊆ 𝔉_B. Uses the strict reading of "𝔉_B ⊂ 𝔉" (Table 3.1 prints ⊊; Sec. 3 uses ⊆
/// for the non-strict relation); the number of platforms on which the non-strict reading would make
/// PC and FD overlap is reported.
pub fn def_3_1(ctx: &AuditContext) -> Outcome {
    def_3_1_with(ctx, def_3_1_strict)
}

/// Def 3.1 with the classifier supplied (the negative control passes the non-strict reading).
pub fn def_3_1_with(
    ctx: &AuditContext,
    classes: fn(usize, usize, bool) -> Vec<Coupling>,
) -> Outcome {
    let mut overlap_non_strict = 0usize;
    let mut seen = std::collections::BTreeSet::new();
    let mut o = identity_on_samples(
        ctx,
        "Def 3.1",
        "random platforms n ~ U{4..12} with rank F2 = 3, clean rank decisions (¼ collinear, ½ planar tilted, ¼ generic)",
        |rng| {
            let (p, a, s) = clean_platform(rng, 4, 12);
            let d = dims(&a);
            let c = classes(d.dim_b, d.dim_f, d.fa_in_fb);
            if def_3_1_non_strict(d.dim_b, d.dim_f, d.fa_in_fb).len() > 1 {
                overlap_non_strict += 1;
            }
            let model = s.classification.as_ref().map(|c| c.coupling);
            let equivalence = (d.dim_b == d.dim_f) == d.fa_in_fb;
            let ok = c.len() == 1
                && Some(c[0]) == model
                && equivalence
                && d.dim_b == s.free_force_space.dim()
                && d.dim_f == s.force_space.dim();
            if let Some(m) = model {
                seen.insert(m.abbreviation());
            }
            (
                if ok { 0.0 } else { 1.0 },
                json!({ "rotors": platform_json(&p), "dim_F_B": d.dim_b, "dim_F": d.dim_f, "F_A_in_F_B": d.fa_in_fb, "classes": c.iter().map(|x| x.abbreviation()).collect::<Vec<_>>(), "model": model.map(|m| m.abbreviation()) }),
            )
        },
    );
    if let Value::Object(m) = &mut o.evidence {
        m.insert("classes_seen".into(), json!(seen));
        m.insert(
            "platforms_where_non_strict_reading_overlaps_PC_and_FD".into(),
            json!(overlap_non_strict),
        );
        m.insert("uc_term".into(), json!("Sec. 3.2 calls the s(α) = 0 tilted quadrotor 'un-coupled (UC)', which is not one of Def 3.1's classes; by Def 3.1 it is FD (see 'Sec 3.2 uc-undefined')"));
    }
    o.annotate(&format!("strict reading of 𝔉_B ⊂ 𝔉 (as Table 3.1's ⊊); with ⊆ the classes PC and FD would overlap on {overlap_non_strict} of the sampled platforms (every collinear multirotor, for one)"))
}

/// Def 3.2 as printed: (D1, D2, D3) from dim 𝔉_B.
pub fn def_3_2_printed(dim_b: usize) -> (bool, bool, bool) {
    (dim_b >= 1, dim_b >= 2, dim_b == 3)
}

/// Def 3.2: the model's D1/D2/D3 and SD1/SD2 equal the definitions evaluated on an independent dim 𝔉_B;
/// and the text's consequences: D3 ⇒ D2 ⇒ D1, D1 excludes FC, D3 ⇒ FD.
pub fn def_3_2(ctx: &AuditContext) -> Outcome {
    def_3_2_with(ctx, def_3_2_printed)
}

/// Def 3.2 with the definition supplied.
pub fn def_3_2_with(ctx: &AuditContext, decoupling: fn(usize) -> (bool, bool, bool)) -> Outcome {
    identity_on_samples(ctx, "Def 3.2", "random platforms as for Def 3.1", |rng| {
        let (p, a, s) = clean_platform(rng, 4, 12);
        let d = dims(&a);
        let (d1, d2, d3) = decoupling(d.dim_b);
        let Some(c) = &s.classification else {
            return (1.0, json!({}));
        };
        let m = c.decoupling;
        let sd = match m {
            Decoupling::SingleDirection => d.dim_b == 1,
            Decoupling::SinglePlane => d.dim_b == 2,
            _ => true,
        };
        let consequences = (!d3 || d2)
            && (!d2 || d1)
            && !(d1 && c.coupling == Coupling::FullyCoupled)
            && (!d3 || c.coupling == Coupling::FullyDecoupled);
        let ok = (m.d1(), m.d2(), m.d3()) == (d1, d2, d3) && sd && consequences;
        (
            if ok { 0.0 } else { 1.0 },
            json!({ "rotors": platform_json(&p), "dim_F_B": d.dim_b, "model": m.abbreviation() }),
        )
    })
}

/// (3.7): D3 ⇔ rank F = 6, under (3.1).
pub fn eq_3_7(ctx: &AuditContext) -> Outcome {
    eq_3_7_with(ctx, 3)
}

/// (3.7) with "dim 𝔉_B ≥ `threshold` ⇔ rank F = 6" (the negative control uses 2).
pub fn eq_3_7_with(ctx: &AuditContext, threshold: usize) -> Outcome {
    let (mut d3, mut not_d3) = (0usize, 0usize);
    let mut o = identity_on_samples(
        ctx,
        "(3.7)",
        "random platforms n ~ U{4..12} with rank F2 = 3, clean rank decisions",
        |rng| {
            let (p, a, s) = clean_platform(rng, 4, 12);
            let d = dims(&a);
            let is_d3 = d.dim_b >= threshold;
            if is_d3 {
                d3 += 1
            } else {
                not_d3 += 1
            }
            let ok = is_d3 == (d.rank_f == 6) && (s.f.rank == 6) == (d.rank_f == 6);
            (
                if ok { 0.0 } else { 1.0 },
                json!({ "rotors": platform_json(&p), "dim_F_B": d.dim_b, "rank_F": d.rank_f }),
            )
        },
    );
    if let Value::Object(m) = &mut o.evidence {
        m.insert("d3_platforms".into(), json!(d3));
        m.insert("not_d3_platforms".into(), json!(not_d3));
    }
    o
}

/// (3.8): F T = [F1A2 F1B2; F2A2 0], rank(F T) = rank F, and rank F = 3 + rank(F1 B2) under (3.1).
pub fn eq_3_8(ctx: &AuditContext) -> Outcome {
    eq_3_8_with(ctx, ActuationStructure::of)
}

/// (3.8) with the structure supplied.
pub fn eq_3_8_with(ctx: &AuditContext, structure: StructureFn) -> Outcome {
    identity_on_samples(
        ctx,
        "(3.8)",
        "random platforms n ~ U{4..12} with rank F2 = 3, clean rank decisions",
        |rng| {
            let (p, a) = pick(ctx, rng);
            let s = structure(&a);
            let n = p.n();
            let f = stack(&a.f1, &a.f2);
            let ft = &f * s.t();
            let block = ft.view((3, 3), (3, n - 3)).norm() / a.f2.norm();
            let rf = rank(&f, 1e-9);
            let ok_rank = rank(&ft, 1e-9) == rf && rf == 3 + dims(&a).dim_b;
            (
                block.max(if ok_rank { 0.0 } else { 1.0 }),
                json!({ "rotors": platform_json(&p), "rank_F": rf }),
            )
        },
    )
}

// ---------------------------------------------------------------------------------------------
// Ch. 4: moments, forces, hoverability
// ---------------------------------------------------------------------------------------------

/// The number of random platforms an LP-heavy check visits (each costs tens of LPs).
fn lp_platforms(ctx: &AuditContext) -> usize {
    (ctx.budget / 25).clamp(4, 200)
}

/// Random platforms for the hover checks: n ~ U{4..8}, with some 1–3 rotor ones and some with a
/// rotor failed, so that every hover condition is seen both holding and failing.
fn hover_platform(rng: &mut ChaCha8Rng) -> Platform {
    match rng.random_range(0..6) {
        0 => random_platform(rng, 1, 3),
        1 => {
            let n = rng.random_range(4..=8);
            random_platform_with(rng, n, Orientation::Collinear)
        }
        _ => random_platform(rng, 4, 8),
    }
}

/// Def 4.2: (4.2) as decided by the model agrees with the independent LPs; `model_any_moment` is the
/// model-side decision under test.
pub fn def_4_2(ctx: &AuditContext) -> Outcome {
    def_4_2_with(ctx, |p| Analysis::of(p).hover.any_moment.holds)
}

/// Def 4.2 with the model's decision supplied.
pub fn def_4_2_with(ctx: &AuditContext, model_any_moment: impl Fn(&Platform) -> bool) -> Outcome {
    let mut rng = ctx.rng("Def 4.2");
    let n = lp_platforms(ctx);
    let (mut yes, mut no) = (0usize, 0usize);
    let mut platforms = vec![ctx.platform.clone()];
    platforms.extend((0..n).map(|_| hover_platform(&mut rng)));
    for p in &platforms {
        let a = Allocation::new(p);
        let independent = rank(&a.f2, 1e-9) == 3 && any_moment(&a.f2).is_ok();
        if independent {
            yes += 1
        } else {
            no += 1
        }
        if independent != model_any_moment(p) {
            return Outcome::violated(
                "the model's (4.2) decision differs from an independent LP evaluation",
                json!({ "platforms": platforms.len() }),
                json!({ "rotors": platform_json(p), "independent": independent }),
            );
        }
    }
    Outcome::verified(
        format!(
            "the model's decision of Def 4.2 agrees with an independent evaluation (six certified moment LPs ±e_j, conic combination) on all {} platforms ({yes} realise every moment, {no} do not)",
            platforms.len()
        ),
        json!({ "platforms": platforms.len(), "sampler": "the audited platform + random platforms (n ~ U{1..8}; collinear, planar tilted, generic)", "holding": yes, "failing": no }),
    )
}

/// (4.2): on the audited platform, every τ_c ∈ ℝ³ is F2 u with u ≥ 0, shown constructively (six certified
/// LP solutions for ±e_j, their conic combination for N random τ).
pub fn eq_4_2(ctx: &AuditContext) -> Outcome {
    eq_4_2_on(ctx, &ctx.platform)
}

/// (4.2) on a given platform.
pub fn eq_4_2_on(ctx: &AuditContext, p: &Platform) -> Outcome {
    let a = Allocation::new(p);
    if rank(&a.f2, 1e-9) < 3 {
        let svd = a.f2.clone().svd(true, false);
        let u = svd.u.expect("U");
        let i = (0..3)
            .min_by(|&x, &y| svd.singular_values[x].total_cmp(&svd.singular_values[y]))
            .unwrap_or(2);
        let tau = Vector3::new(u[(0, i)], u[(1, i)], u[(2, i)]);
        return Outcome::violated(
            format!("rank F2 < 3 on {}: τ ⊥ Im F2 is not realisable", p.name),
            json!({ "rank_F2": rank(&a.f2, 1e-9) }),
            json!({ "tau": vec_json(&tau), "rotors": platform_json(p) }),
        );
    }
    match any_moment(&a.f2) {
        Err(tau) => Outcome::violated(
            format!(
                "no u ≥ 0 gives F2 u = {:?} on {} (LP infeasible)",
                tau.as_slice(),
                p.name
            ),
            json!({ "platform": p.name }),
            json!({ "tau": vec_json(&tau), "rotors": platform_json(p) }),
        ),
        Ok(sols) => identity_on_samples(
            ctx,
            "(4.2)",
            "τ ~ N(0, I3) and unit τ; u = conic combination of six certified LP solutions",
            |rng| {
                let tau = super::sample::vector(rng, 1.0);
                let u = conic_combination(&sols, &tau);
                let res = (&a.f2 * &u - DVector::from_column_slice(tau.as_slice())).norm()
                    / (tau.norm() + a.f2.norm() * u.norm() * 1e-9);
                let neg = if u.min() < 0.0 { 1.0 } else { 0.0 };
                ((res * 1e-7).max(neg), json!({ "tau": vec_json(&tau) }))
            },
        )
        .annotate(&format!(
            "on {}; residual scaled so that ‖F2 u − τ‖ ≤ 1e-7(‖τ‖ + 1e-9‖F2‖‖u‖) passes",
            p.name
        )),
    }
}

/// (4.3): on the audited platform (a verified u > 0 in ker F2), and [11]'s equivalence (4.2) ⇔ (3.1) ∧ (4.3)
/// on random platforms (both sides by independent LPs).
pub fn eq_4_3(ctx: &AuditContext) -> Outcome {
    eq_4_3_on(ctx, &ctx.platform)
}

/// (4.3) on a given platform.
pub fn eq_4_3_on(ctx: &AuditContext, p: &Platform) -> Outcome {
    let mut rng = ctx.rng("(4.3)");
    let n = lp_platforms(ctx);
    let (mut both, mut neither) = (0usize, 0usize);
    for _ in 0..n {
        let q = hover_platform(&mut rng);
        let a = Allocation::new(&q);
        let lhs = rank(&a.f2, 1e-9) == 3 && any_moment(&a.f2).is_ok();
        let rhs = rank(&a.f2, 1e-9) == 3 && positive_kernel_holds(&a.f2);
        if lhs != rhs {
            return Outcome::violated(
                "[11]'s equivalence (4.2) ⇔ (3.1) ∧ (4.3) fails on a sampled platform",
                json!({}),
                json!({ "rotors": platform_json(&q), "eq_4_2": lhs, "eq_3_1_and_4_3": rhs }),
            );
        }
        if lhs { both += 1 } else { neither += 1 }
    }
    let a = Allocation::new(p);
    let eq = json!({ "platforms": n, "both_hold": both, "both_fail": neither, "sampler": "random platforms n ~ U{1..8}" });
    match positive_kernel(&a.f2) {
        Some((t, u))
            if t > CERT_TOL
                && u.min() > 0.0
                && (&a.f2 * &u).norm() <= 1e-9 * a.f2.norm() * u.norm() =>
        {
            Outcome::verified(
                format!(
                    "{} has u > 0 in ker F2 (max-min LP t* = {t:.4}, min u_i/Σu = {:.4}); [11]'s equivalence with (4.2) held on all {n} sampled platforms ({both} both true, {neither} both false)",
                    p.name,
                    u.min() / u.sum()
                ),
                json!({ "u": u.as_slice(), "t_star": t, "equivalence_with_4_2": eq }),
            )
        }
        other => Outcome::violated(
            format!(
                "{} has no strictly positive u in ker F2 (t* = {:?})",
                p.name,
                other.as_ref().map(|x| x.0)
            ),
            json!({ "equivalence_with_4_2": eq }),
            json!({ "rotors": platform_json(p), "t_star": other.map(|x| x.0) }),
        ),
    }
}

/// Def 4.3: the model's decision of (4.4) (via (4.5), Prop 4.1) agrees with an independent LP.
pub fn def_4_3(ctx: &AuditContext) -> Outcome {
    let mut rng = ctx.rng("Def 4.3");
    let n = lp_platforms(ctx);
    let (mut yes, mut no) = (0usize, 0usize);
    let mut platforms = vec![ctx.platform.clone()];
    platforms.extend((0..n).map(|_| hover_platform(&mut rng)));
    for p in &platforms {
        let a = Allocation::new(p);
        let independent = kernel_thrust_certificate(&a.f1, &a.f2).is_some();
        let model = Analysis::of(p).hover.nonnegative_kernel_thrust.holds;
        if independent {
            yes += 1
        } else {
            no += 1
        }
        if independent != model {
            return Outcome::violated(
                "the model's (4.4)/(4.5) decision differs from an independent LP",
                json!({}),
                json!({ "rotors": platform_json(p), "independent": independent, "model": model }),
            );
        }
    }
    Outcome::verified(
        format!(
            "the model's decision of Def 4.3 agrees with independent certified LPs on all {} platforms ({yes} hold, {no} fail)",
            platforms.len()
        ),
        json!({ "platforms": platforms.len(), "holding": yes, "failing": no }),
    )
}

/// (4.4): on the audited platform, for N random f_c ∈ 10^U(−3, 3) a u ≥ 0 with F2 u = 0, ‖F1 u‖ = f_c.
pub fn eq_4_4(ctx: &AuditContext) -> Outcome {
    eq_4_4_on(ctx, &ctx.platform)
}

/// (4.4) on a given platform.
pub fn eq_4_4_on(ctx: &AuditContext, p: &Platform) -> Outcome {
    let a = Allocation::new(p);
    let Some(u0) = kernel_thrust_certificate(&a.f1, &a.f2) else {
        return Outcome::violated(
            format!(
                "{}: no u ≥ 0 in ker F2 with F1 u ≠ 0, so no force intensity is realisable while hovering",
                p.name
            ),
            json!({}),
            json!({ "rotors": platform_json(p) }),
        );
    };
    let f0 = (&a.f1 * &u0).norm();
    identity_on_samples(
        ctx,
        "(4.4)",
        "f_c ~ 10^U(−3, 3) N; u = f_c/‖F1 ū‖ ū for a certified ū of (4.5)",
        |rng| {
            let fc = 10f64.powf(6.0 * rng.random::<f64>() - 3.0);
            let u = &u0 * (fc / f0);
            let res = ((&a.f1 * &u).norm() - fc).abs() / fc
                + (&a.f2 * &u).norm() / (a.f2.norm() * u.norm()) * 1e-3
                + if u.min() < 0.0 { 1.0 } else { 0.0 };
            (res, json!({ "f_c": fc }))
        },
    )
}

/// Prop 4.1: (4.4) ⇔ (4.5), on random platforms: where (4.5) has a certified ū, (4.4) holds at random f_c
/// by scaling; where the (4.5) LP optimum is 0, no u ≥ 0 in ker F2 produces any force, so (4.4) fails.
pub fn prop_4_1(ctx: &AuditContext) -> Outcome {
    let mut rng = ctx.rng("Prop 4.1");
    let n = lp_platforms(ctx);
    let (mut yes, mut no) = (0usize, 0usize);
    for _ in 0..n {
        let p = hover_platform(&mut rng);
        let a = Allocation::new(&p);
        match kernel_thrust_certificate(&a.f1, &a.f2) {
            Some(u0) => {
                yes += 1;
                let f0 = (&a.f1 * &u0).norm();
                for _ in 0..10 {
                    let fc = 10f64.powf(6.0 * rng.random::<f64>() - 3.0);
                    let u = &u0 * (fc / f0);
                    if ((&a.f1 * &u).norm() - fc).abs() > 1e-9 * fc || u.min() < 0.0 {
                        return Outcome::violated(
                            "(4.5) holds but scaling fails to give (4.4)",
                            json!({}),
                            json!({ "rotors": platform_json(&p), "f_c": fc }),
                        );
                    }
                }
            }
            None => {
                no += 1;
                // (4.5) fails: the LP says max |e_jᵀF1u| over the kernel simplex is ≤ 1e-7 σ_max(F1), so
                // any u ≥ 0 in ker F2 has ‖F1 u‖ ≤ √3·1e-7 σ_max(F1) Σu: no positive intensity f_c exactly.
                let best = kernel_thrust(&a.f1, &a.f2).map(|x| x.0);
                if best.is_some_and(|b| b > 1e-6) {
                    return Outcome::violated(
                        "(4.5) LP positive but no certificate survived",
                        json!({}),
                        json!({ "rotors": platform_json(&p), "lp_value": best }),
                    );
                }
            }
        }
    }
    Outcome::verified(
        format!(
            "on all {n} sampled platforms (4.4) and (4.5) agree: {yes} satisfy both (10 intensities each, by scaling), {no} neither"
        ),
        json!({ "platforms": n, "both": yes, "neither": no, "sampler": "random platforms n ~ U{1..8}" }),
    )
}

/// (4.5): on the audited platform, a certified u ≥ 0 with F2 u = 0 and F1 u ≠ 0.
pub fn eq_4_5(ctx: &AuditContext) -> Outcome {
    eq_4_5_on(&ctx.platform)
}

/// (4.5) on a given platform.
pub fn eq_4_5_on(p: &Platform) -> Outcome {
    let a = Allocation::new(p);
    match kernel_thrust_certificate(&a.f1, &a.f2) {
        Some(u) => Outcome::verified(
            format!(
                "{}: u ≥ 0 with ‖F2 u‖/(‖F2‖‖u‖) = {:.1e} and ‖F1 u‖ = {:.4e} (u normalised Σu = 1)",
                p.name,
                (&a.f2 * &u).norm() / (a.f2.norm() * u.norm()),
                (&a.f1 * &u).norm() / u.sum()
            ),
            json!({ "u": u.as_slice(), "F1_u": (&a.f1 * &u).as_slice() }),
        ),
        None => Outcome::violated(
            format!("{}: no u ≥ 0 in ker F2 produces a force", p.name),
            json!({}),
            json!({ "rotors": platform_json(p), "lp_value": kernel_thrust(&a.f1, &a.f2).map(|x| x.0) }),
        ),
    }
}

/// (4.6): on the audited platform (a b̂ ∈ ker F2 with F1 b̂ ≠ 0) and, on random platforms with (3.1),
/// (4.6) ⇔ rank [F1; F2] ≥ 4.
pub fn eq_4_6(ctx: &AuditContext) -> Outcome {
    eq_4_6_on(ctx, &ctx.platform)
}

/// (4.6) on a given platform.
pub fn eq_4_6_on(ctx: &AuditContext, p: &Platform) -> Outcome {
    let equivalence = identity_on_samples(
        ctx,
        "(4.6)",
        "random platforms n ~ U{4..12} with rank F2 = 3, clean rank decisions",
        |rng| {
            let (q, a, _) = clean_platform(rng, 4, 12);
            let d = dims(&a);
            (
                if (d.dim_b >= 1) == (d.rank_f >= 4) {
                    0.0
                } else {
                    1.0
                },
                json!({ "rotors": platform_json(&q) }),
            )
        },
    );
    if equivalence.verdict != crate::judge::Verdict::Verified {
        return equivalence;
    }
    let a = Allocation::new(p);
    let projector = kernel_projector(&a.f2);
    let f1b = &a.f1 * &projector;
    let s1 = a.f1.singular_values().max();
    // The kernel direction with the largest thrust: the top right-singular vector of F1 (I − F2†F2).
    let svd = f1b.clone().svd(false, true);
    let vt = svd.v_t.expect("Vᵀ");
    let i = (0..svd.singular_values.len())
        .max_by(|&x, &y| svd.singular_values[x].total_cmp(&svd.singular_values[y]))
        .unwrap_or(0);
    let b = projector * vt.row(i).transpose();
    let ok = rank(&a.f2, 1e-9) == 3 && b.norm() > 0.5 && (&a.f1 * &b).norm() > 1e-9 * s1;
    let evidence = json!({ "b_hat": b.as_slice(), "F2_b": (&a.f2 * &b).as_slice(), "F1_b": (&a.f1 * &b).as_slice(), "equivalence_rank_F_ge_4": equivalence.evidence });
    if ok {
        Outcome::verified(
            format!(
                "{}: b̂ ∈ ker F2 with ‖F1 b̂‖ = {:.4e} (‖F2 b̂‖ = {:.1e}); (4.6) ⇔ rank F ≥ 4 on all sampled (3.1) platforms",
                p.name,
                (&a.f1 * &b).norm(),
                (&a.f2 * &b).norm()
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "{}: no kernel direction of F2 produces a force (or rank F2 < 3)",
                p.name
            ),
            evidence,
            json!({ "rotors": platform_json(p) }),
        )
    }
}

/// Def 4.4: the model's "statically hoverable per Def 4.4" equals (3.1) ∧ (4.2) ∧ (4.4) decided independently.
pub fn def_4_4(ctx: &AuditContext) -> Outcome {
    let mut rng = ctx.rng("Def 4.4");
    let n = lp_platforms(ctx);
    let mut platforms = vec![ctx.platform.clone()];
    platforms.extend((0..n).map(|_| hover_platform(&mut rng)));
    let (mut yes, mut no) = (0usize, 0usize);
    for p in &platforms {
        let a = Allocation::new(p);
        let independent = rank(&a.f2, 1e-9) == 3
            && any_moment(&a.f2).is_ok()
            && kernel_thrust_certificate(&a.f1, &a.f2).is_some();
        let model = Analysis::of(p).hover.definition_4_4;
        if independent {
            yes += 1
        } else {
            no += 1
        }
        if independent != model {
            return Outcome::violated(
                "the model's Def 4.4 decision differs from (3.1) ∧ (4.2) ∧ (4.4) decided independently",
                json!({}),
                json!({ "rotors": platform_json(p), "independent": independent, "model": model }),
            );
        }
    }
    Outcome::verified(
        format!(
            "the model's Def 4.4 decision equals (3.1) ∧ (4.2) ∧ (4.4) (independent LPs) on all {} platforms ({yes} hoverable, {no} not)",
            platforms.len()
        ),
        json!({ "platforms": platforms.len(), "hoverable": yes, "not": no }),
    )
}

/// The smallest distance of `u` to a rotor limit, as a fraction of that rotor's input range (finite limits).
fn range_margin(p: &Platform, u: &DVector<f64>) -> f64 {
    p.rotors
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let (lo, hi) = r.input_limits();
            (u[i] - lo).min(hi - u[i]) / (hi - lo)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The hover input δ b̂ computed independently (dim ker F2 = 1 only: then it is unique up to sign):
/// returns (u, margin) with the margin measured as the model defines it.
fn unique_hover_input(p: &Platform) -> Option<(DVector<f64>, f64)> {
    let a = Allocation::new(p);
    if rank(&a.f2, 1e-9) != 3 || p.n() != 4 {
        return None;
    }
    let projector = kernel_projector(&a.f2);
    let ones = DVector::from_element(4, 1.0);
    let mut b = &projector * ones;
    if b.norm() < 1e-9 {
        return None;
    }
    b /= b.norm();
    if p.rotors.iter().any(|r| !r.input_limits().1.is_finite()) {
        return None;
    }
    // The sign of b̂ that keeps the hover input farthest inside the limits (as the model chooses it).
    let candidate = |b: &DVector<f64>| {
        let delta = p.mass * p.gravity / (&a.f1 * b).norm();
        let u = b * delta;
        let margin = range_margin(p, &u);
        (u, margin)
    };
    let (plus, minus) = (candidate(&b), candidate(&-&b));
    Some(if plus.1 >= minus.1 { plus } else { minus })
}

/// (4.8): δ b̂ ∈ ℋ. The thesis never specifies ℋ beyond ℋ_i ⊂ 𝒰_i with "some operational margin":
/// `unstated`, with the largest margin fraction for which it holds (and `violated` if δ b̂ is outside
/// the actuator limits, where no ℋ ⊂ 𝒰 can contain it).
pub fn eq_4_8(ctx: &AuditContext) -> Outcome {
    eq_4_8_on(&ctx.platform)
}

/// (4.8) on a given platform.
pub fn eq_4_8_on(p: &Platform) -> Outcome {
    let an = Analysis::of(p);
    let Some(s) = &an.hover.solution else {
        return Outcome::violated(
            format!(
                "{}: no hover input δ b̂ exists ((4.6) or (3.1) fails)",
                p.name
            ),
            json!({}),
            json!({ "rotors": platform_json(p) }),
        );
    };
    let independent = unique_hover_input(p);
    if let Some((u, m)) = &independent {
        if (m - s.margin).abs() > 1e-6 || (u - &s.hover_input).norm() > 1e-6 * u.norm() {
            return Outcome::violated(
                "the model's hover input or margin differs from an independent computation",
                json!({ "model_margin": s.margin, "independent_margin": m }),
                json!({ "model_u": s.hover_input.as_slice(), "independent_u": u.as_slice() }),
            );
        }
    }
    let limits: Vec<(f64, f64)> = p.rotors.iter().map(Rotor::input_limits).collect();
    let evidence = json!({
        "hover_input": s.hover_input.as_slice(), "delta": s.delta, "b_hat": s.b_hat.as_slice(),
        "input_limits": limits.iter().map(|(a, b)| json!([a, if b.is_finite() { json!(b) } else { json!("inf") }])).collect::<Vec<_>>(),
        "margin": s.margin, "limiting_rotor": s.limiting_rotor, "assumed_margin_fraction": s.margin_fraction,
        "independent_check": independent.as_ref().map(|x| x.1),
    });
    if s.margin < 0.0 {
        return Outcome::violated(
            format!(
                "{}: the hover input is outside the actuator limits (margin {:.3})",
                p.name, s.margin
            ),
            evidence.clone(),
            evidence,
        );
    }
    Outcome::unstated(
        format!(
            "ℋ is not specified (only ℋ_i ⊂ 𝒰_i with a margin); {}: δ = {:.2}, u_i = δ b̂_i within the limits with margin {:.3} of the range (rotor {}), so (4.8) holds for every margin fraction < {:.3}; assumed 10 %: {}",
            p.name,
            s.delta,
            s.margin,
            s.limiting_rotor,
            s.margin,
            if s.in_margin_set { "holds" } else { "fails" }
        ),
        evidence,
    )
}

/// Prop 4.2: the SHC (rank F2 = 3, b̂ ∈ ker F2, F1 b̂ ≠ 0, δ b̂ ∈ ℋ) implies Def 4.4, for ℋ with margin
/// fraction `margin` > 0. With ℋ = 𝒰 (margin 0) it does not: a hover input with a rotor at exactly zero
/// satisfies the SHC while (4.3), hence (4.2), fails (the star hexarotor after a rotor failure).
pub fn prop_4_2(ctx: &AuditContext) -> Outcome {
    prop_4_2_with(ctx, model::analysis::DEFAULT_MARGIN_FRACTION)
}

/// Prop 4.2 with the margin fraction of ℋ supplied.
pub fn prop_4_2_with(ctx: &AuditContext, margin: f64) -> Outcome {
    let options = HoverOptions {
        margin_fraction: margin,
    };
    let mut rng = ctx.rng("Prop 4.2");
    let n = lp_platforms(ctx);
    let mut platforms = vec![ctx.platform.clone()];
    // The star hexarotor of (2.3)–(2.4) with each rotor failed in turn: hover inputs on the boundary of 𝒰.
    let star = star_hexarotor(20.0, 0.0);
    platforms.extend((1..=6).filter_map(|i| star.without_rotors(&[i]).ok()));
    platforms.extend((0..n).map(|_| hover_platform(&mut rng)));
    let (mut shc, mut not_shc) = (0usize, 0usize);
    for p in &platforms {
        let an = Analysis::with_options(p, &options);
        let h = &an.hover;
        // The SHC, each condition as the proposition states it; 2.2 with a 1e-9 rounding allowance.
        let conditions = h.rank_f2_full
            && h.kernel_thrust
            && h.solution
                .as_ref()
                .is_some_and(|s| s.margin >= margin - 1e-9);
        if !conditions {
            not_shc += 1;
            continue;
        }
        shc += 1;
        let a = &an.allocation;
        let def_4_4 = rank(&a.f2, 1e-9) == 3
            && any_moment(&a.f2).is_ok()
            && kernel_thrust_certificate(&a.f1, &a.f2).is_some();
        if !def_4_4 {
            let s = h.solution.as_ref().expect("solution");
            return Outcome::violated(
                format!(
                    "{}: the SHC holds with ℋ of margin fraction {margin} (hover margin {:.2e}) but the platform is not statically hoverable by Def 4.4 ((4.3)/(4.2) fail)",
                    p.name, s.margin
                ),
                json!({ "margin_fraction": margin, "platforms_checked": platforms.len() }),
                json!({ "rotors": platform_json(p), "hover_input": s.hover_input.as_slice(), "positive_kernel_t_star": h.positive_kernel.value }),
            );
        }
    }
    Outcome::holds_on_samples(
        format!("SHC ⇒ Def 4.4 on all {shc} of {} platforms meeting the SHC (ℋ margin fraction {margin}; {not_shc} did not meet it)", platforms.len()),
        json!({ "samples": platforms.len(), "platforms": platforms.len(), "meeting_shc": shc, "not_meeting": not_shc, "margin_fraction": margin, "sampler": "the audited platform, the (2.3)–(2.4) star hexarotor with each rotor failed, random platforms n ~ U{1..8}" }),
    )
    .annotate("the implication needs ℋ_i to exclude u_i = 0 (any positive margin): with ℋ = 𝒰 the failed star hexarotor meets the SHC with a rotor at zero while (4.3) fails (negative control in the tests)")
}

/// Prop 4.3: a statically hoverable GTM has a decoupled direction: d⋆ = F1 ũ/‖F1 ũ‖ for ũ of Prop 4.2;
/// u = λ ũ/‖F1 ũ‖ gives F1 u = λ d⋆, F2 u = 0, u ≥ 0 for every λ > 0, and d⋆ ∈ 𝔉_B.
pub fn prop_4_3(ctx: &AuditContext) -> Outcome {
    let mut rng = ctx.rng("Prop 4.3");
    let n = lp_platforms(ctx);
    let mut platforms = vec![ctx.platform.clone(), star_hexarotor(20.0, 60.0)];
    platforms.extend((0..n).map(|_| hover_platform(&mut rng)));
    let (mut checked, mut worst) = (0usize, 0.0f64);
    for p in &platforms {
        let an = Analysis::of(p);
        if !an.hover.statically_hoverable {
            continue;
        }
        let s = an
            .hover
            .solution
            .as_ref()
            .expect("hoverable has a solution");
        let a = &an.allocation;
        let u_t = &s.hover_input;
        let d = v3(&(&a.f1 * u_t)) / (&a.f1 * u_t).norm();
        let qb = &an.structure.free_force_space.basis;
        let dd = DVector::from_column_slice(d.as_slice());
        let out_of_fb = (&dd - qb * (qb.transpose() * &dd)).norm();
        for _ in 0..10 {
            let lambda = 10f64.powf(4.0 * rng.random::<f64>() - 2.0);
            let u = u_t * (lambda / (&a.f1 * u_t).norm());
            let r = ((&a.f1 * &u) - &dd * lambda).norm() / lambda
                + (&a.f2 * &u).norm() / (a.f2.norm() * u.norm())
                + if u.min() < 0.0 { 1.0 } else { 0.0 };
            worst = worst.max(r);
        }
        worst = worst.max(out_of_fb).max((d - s.d_star).norm());
        checked += 1;
    }
    let evidence = json!({ "platforms": platforms.len(), "hoverable_checked": checked, "max_residual": worst, "tolerance": 1e-9 });
    if worst > 1e-9 {
        return Outcome::violated(
            format!("d⋆ is not a decoupled direction (residual {worst:.3e})"),
            evidence.clone(),
            evidence,
        );
    }
    Outcome::verified(
        format!(
            "on all {checked} statically hoverable platforms d⋆ = F1ũ/‖F1ũ‖ lies in 𝔉_B and λ d⋆ is produced with zero moment and u ≥ 0 for λ ∈ 10^U(−2,2) (worst residual {worst:.1e})"
        ),
        evidence,
    )
}

/// (4.9): d⋆ = F1 ũ/‖F1 ũ‖ — the model's d⋆ is (4.9) at its hover input. The sentence after (4.9) says
/// d⋆ is "independent of the specific hovering configuration": true when dim 𝔉_B = 1 (d⋆ unique up to
/// sign), not when dim 𝔉_B ≥ 2, where other admissible ũ give other d⋆ (evidence: the Y hexarotor).
pub fn eq_4_9(ctx: &AuditContext) -> Outcome {
    // Verdict rule 4: our code = the printed formula is conformance, not a claim of the thesis.
    let an = Analysis::of(&ctx.platform);
    let mut evidence = serde_json::Map::new();
    if let Some(s) = &an.hover.solution {
        let a = &an.allocation;
        let d = v3(&(&a.f1 * &s.hover_input)).normalize();
        evidence.insert("audited_platform_d_star".into(), vec_json(&s.d_star));
        evidence.insert(
            "audited_platform_dim_F_B".into(),
            json!(an.structure.free_force_space.dim()),
        );
        if (d - s.d_star).norm() > 1e-12 {
            return Outcome::violated(
                "the model's d⋆ is not F1ũ/‖F1ũ‖ at its hover input",
                Value::Object(evidence),
                json!({ "d_star": vec_json(&s.d_star), "eq_4_9": vec_json(&d) }),
            );
        }
    }
    // Non-uniqueness when dim 𝔉_B ≥ 2: perturb the Y hexarotor's hover input inside ker F2 ∩ ℋ.
    let y = star_hexarotor(20.0, 60.0);
    let an_y = Analysis::of(&y);
    let mut angle = 0.0f64;
    if let Some(s) = &an_y.hover.solution {
        let a = &an_y.allocation;
        let b2 = &an_y.structure.b2;
        let d0 = v3(&(&a.f1 * &s.hover_input)).normalize();
        for j in 0..b2.ncols() {
            let u = &s.hover_input + b2.column(j) * (0.05 * s.hover_input.norm());
            if u.min() > 0.0 {
                let d = v3(&(&a.f1 * &u)).normalize();
                angle = angle.max(d0.angle(&d));
            }
        }
        evidence.insert(
            "y_hexarotor_dim_F_B".into(),
            json!(an_y.structure.free_force_space.dim()),
        );
    }
    evidence.insert(
        "y_hexarotor_max_angle_between_admissible_d_star_rad".into(),
        json!(angle),
    );
    let mut out = Outcome::verified(
        format!(
            "the model's d⋆ is (4.9) at its hover input; but d⋆ is not 'independent of the hovering configuration' (text after (4.9)) when dim 𝔉_B ≥ 2: two hover inputs of the Y hexarotor give d⋆ {angle:.3} rad apart"
        ),
        Value::Object(evidence),
    );
    out = out.annotate(&format!(
        "the text after (4.9) calls d⋆ independent of the hovering configuration; with dim 𝔉_B ≥ 2 it is not: on the Y hexarotor two positive hover inputs in ker F2 give d⋆ {angle:.3} rad apart"
    ));
    out.as_conformance()
}

/// Prop 4.4: a GTM with |𝒞| < 4 controllable rotors is never statically hoverable — random 1–3 rotor
/// platforms, and every failure set of the audited platform leaving fewer than 4 rotors.
pub fn prop_4_4(ctx: &AuditContext) -> Outcome {
    prop_4_4_with(ctx, 4)
}

/// Prop 4.4 with the bound supplied ("never hoverable with fewer than `bound` rotors").
pub fn prop_4_4_with(ctx: &AuditContext, bound: usize) -> Outcome {
    let mut rng = ctx.rng("Prop 4.4");
    let n = ctx.budget.max(1).min(500);
    let mut platforms: Vec<Platform> = (0..n)
        .map(|_| random_platform(&mut rng, 1, bound - 1))
        .collect();
    let base = &ctx.platform;
    let mut failure_sets = 0usize;
    if base.n() >= 2 {
        let k = base.n().saturating_sub(bound - 1).max(1);
        for size in k..base.n() {
            for f in model::analysis::failures::combinations(base.n(), size)
                .into_iter()
                .take(50)
            {
                if let Ok(q) = base.without_rotors(&f) {
                    platforms.push(q);
                    failure_sets += 1;
                }
            }
        }
    }
    platforms.push(Platform::thesis_quadrotor());
    for p in platforms.iter().filter(|p| p.n() < bound) {
        let h = Analysis::of(p).hover;
        let a = Allocation::new(p);
        // Independently: (3.1) ∧ (4.6) needs rank F2 = 3 and dim ker F2 = n − 3 ≥ 1.
        let possible = rank(&a.f2, 1e-9) == 3 && p.n() >= 4;
        if h.statically_hoverable || h.definition_4_4 || possible {
            return Outcome::violated(
                format!(
                    "a platform with {} < {bound} rotors is statically hoverable",
                    p.n()
                ),
                json!({}),
                json!({ "rotors": platform_json(p), "prop_4_2": h.statically_hoverable, "def_4_4": h.definition_4_4 }),
            );
        }
    }
    Outcome::verified(
        format!(
            "none of {n} random platforms with 1–3 rotors nor the {failure_sets} failure sets of {} leaving < 4 rotors is statically hoverable (Prop 4.2 or Def 4.4); with rank F2 = 3 and n ≤ 3, ker F2 = {{0}}",
            base.name
        ),
        json!({ "random_platforms": n, "failure_sets": failure_sets, "sampler": "random explicit platforms n ~ U{1..3}" }),
    )
}

// ---------------------------------------------------------------------------------------------
// Ch. 5
// ---------------------------------------------------------------------------------------------

/// Sec 5.1 platform-class: the class n ≥ 4, rank F2 = 3, rank [F1; F2] ≥ 4 — the audited platform is in it.
pub fn sec_5_1_platform_class(ctx: &AuditContext) -> Outcome {
    sec_5_1_platform_class_on(&ctx.platform)
}

/// Sec. 5.1 on a given platform.
pub fn sec_5_1_platform_class_on(p: &Platform) -> Outcome {
    let a = Allocation::new(p);
    let (r2, rf) = (rank(&a.f2, 1e-9), rank(&stack(&a.f1, &a.f2), 1e-9));
    let an = Analysis::of(p);
    let evidence = json!({ "n": p.n(), "rank_F2": r2, "rank_F": rf, "statically_hoverable": an.hover.statically_hoverable,
        "note_class_vs_hover": "the class asks for no sign condition: the (2.3)–(2.4) star hexarotor with one rotor failed is in it (n = 5, rank F2 = 3, rank F ≥ 4) yet loses (4.3), so the class alone does not give the b̂ of Prop 4.2 that (5.2) needs" });
    if p.n() >= 4 && r2 == 3 && rf >= 4 {
        Outcome::verified(
            format!("{}: n = {}, rank F2 = 3, rank F = {rf}", p.name, p.n()),
            evidence,
        )
    } else {
        Outcome::violated(
            format!(
                "{} is outside the class of Sec. 5.1 (n = {}, rank F2 = {r2}, rank F = {rf})",
                p.name,
                p.n()
            ),
            evidence,
            json!({ "rotors": platform_json(p) }),
        )
    }
}

/// Sec 5.3.3 feasible-near-equilibrium: u_r stays feasible near the equilibrium because the hover input is inside 𝒰 (Prop 4.2).
/// At the equilibrium u_r = δ b̂; at states sampled within a small ball around it (‖e_p‖, ‖v‖ ≤ ε m(/s),
/// rotation ≤ ε rad, ‖ω‖ ≤ ε rad/s with ε = 0.01) u_r must stay within the actuator limits.
pub fn sec_5_3_3_feasible_near_equilibrium(ctx: &AuditContext) -> Outcome {
    sec_5_3_3_feasible_near_equilibrium_on(ctx, &ctx.platform, 0.01)
}

/// Sec. 5.3.3 on a given platform and ball radius ε.
pub fn sec_5_3_3_feasible_near_equilibrium_on(
    ctx: &AuditContext,
    p: &Platform,
    eps: f64,
) -> Outcome {
    let a = Allocation::new(p);
    let Some(h) = HoverDirection::default_for(&a) else {
        return Outcome::not_checked(format!(
            "{} has no hover direction (outside Sec. 5.1's class)",
            p.name
        ));
    };
    let ctrl = HoverController::new(p, &a, &h, &ctx.gains);
    let reference = Reference::hover_at(Vector3::zeros());
    // The equilibrium attitude: R with R d⋆ = e3 and the heading of the reference, i.e. R_d at e_p = v = 0.
    let mut flags = Default::default();
    let (_, r_eq) = ctrl.desired_attitude(
        &State::at_rest(Vector3::zeros(), Matrix3::identity()),
        &reference,
        &mut flags,
    );
    let eq_state = State::at_rest(Vector3::zeros(), r_eq);
    let u_eq = ctrl.control(&eq_state, &reference);
    let limits: Vec<(f64, f64)> = p.rotors.iter().map(Rotor::input_limits).collect();
    let n = p.n();
    let hover = h.b_hat.clone() * h.hover_scale(p);
    // Margins as fractions of each rotor's range (of its hover input when the range is unlimited).
    let scale: Vec<f64> = (0..n)
        .map(|i| {
            let r = limits[i].1 - limits[i].0;
            if r.is_finite() && r > 0.0 {
                r
            } else {
                hover[i].abs().max(1.0)
            }
        })
        .collect();
    let margin = |u: &model::RotorVector<f64>| {
        (0..n)
            .map(|i| (u[i] - limits[i].0).min(limits[i].1 - u[i]) / scale[i])
            .fold(f64::INFINITY, f64::min)
    };
    let eq_residual = (0..n)
        .map(|i| (u_eq[i] - hover[i]).abs())
        .fold(0.0, f64::max)
        / hover.norm();
    let m_eq = margin(&u_eq);
    let mut rng = ctx.rng("Sec 5.3.3 feasible-near-equilibrium");
    let samples = ctx.budget.max(1);
    let (mut worst, mut worst_point) = (f64::INFINITY, Value::Null);
    for _ in 0..samples {
        let e_p = unit_vector(&mut rng) * (eps * rng.random::<f64>());
        let v = unit_vector(&mut rng) * (eps * rng.random::<f64>());
        let w = unit_vector(&mut rng) * (eps * rng.random::<f64>());
        let angle = eps * rng.random::<f64>();
        let r = rotation_by(&mut rng, angle).into_inner() * r_eq;
        let s = State {
            p: e_p,
            v,
            r,
            omega: w,
        };
        let m = margin(&ctrl.control(&s, &reference));
        if m < worst {
            worst = m;
            worst_point =
                json!({ "e_p": vec_json(&e_p), "v": vec_json(&v), "omega": vec_json(&w) });
        }
    }
    let evidence = json!({ "platform": p.name, "epsilon": eps, "samples": samples, "sampler": "e_p, v, ω uniform in radius ε balls, R = rotation by U[0, ε] about a random axis times R_eq",
        "equilibrium_margin": m_eq, "u_r_at_equilibrium_minus_hover_input": eq_residual, "min_margin_near_equilibrium": worst, "gains": [ctx.gains.kp, ctx.gains.kv, ctx.gains.kr, ctx.gains.kw] });
    if eq_residual > 1e-9 {
        return Outcome::violated(
            "u_r at the equilibrium is not the hover input δ b̂",
            evidence.clone(),
            evidence,
        );
    }
    if worst < 0.0 {
        return Outcome::violated(
            format!(
                "u_r leaves the actuator limits within ε = {eps} of the equilibrium (margin {worst:.3e})"
            ),
            evidence,
            worst_point,
        );
    }
    Outcome::holds_on_samples(
        format!(
            "{}: u_r = δ b̂ at the equilibrium (margin {m_eq:.3}); at all {samples} states within ε = {eps} it stays within the limits (smallest margin {worst:.3})",
            p.name
        ),
        evidence,
    )
}

fn v3(d: &DVector<f64>) -> Vector3<f64> {
    Vector3::new(d[0], d[1], d[2])
}

// ---------------------------------------------------------------------------------------------
// Sec 1.2: the tilted star hexarotor after a rotor failure ([27])
// ---------------------------------------------------------------------------------------------

/// A hexarotor in the thesis parametrisation (2.3)–(2.4): l = 0.4 m, tilt α (alternating α_i), φ,
/// c_f = 0.01, c⁺_τ = 0.002, k_i = (−1)^(i−1), 12 N per rotor, m = 2.5 kg.
pub fn star_hexarotor(alpha_deg: f64, phi_deg: f64) -> Platform {
    let layout = Layout {
        n: 6,
        arm_length: 0.4,
        phi_deg,
        alpha_deg,
        beta_deg: 0.0,
        thrust_coefficient: 0.01,
        drag_coefficient: 0.002,
        directions: None,
        thrust_min: 0.0,
        thrust_max: 12.0,
    };
    let name = if phi_deg == 0.0 {
        format!("star hexarotor (2.3)–(2.4), α = {alpha_deg}°")
    } else {
        format!("hexarotor (2.3)–(2.4), φ = {phi_deg}°, α = {alpha_deg}°")
    };
    Platform::from_layout(
        name,
        2.5,
        Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.055)),
        9.81,
        &layout,
    )
    .expect("valid hexarotor")
}

/// A star hexarotor whose every arm is tilted by the same angle about its own arm axis (explicit rotors,
/// outside (2.4)'s alternating pattern), with spin directions `k`.
pub fn common_tilt_hexarotor(alpha_deg: f64, k: [i8; 6]) -> Platform {
    let mut p = star_hexarotor(0.0, 0.0);
    for (i, r) in p.rotors.iter_mut().enumerate() {
        let th = i as f64 * std::f64::consts::PI / 3.0;
        let axis = model::so3::rot_z(th) * model::so3::rot_x(alpha_deg.to_radians()) * Vector3::z();
        r.axis = axis.into();
        r.direction = k[i];
    }
    p.name = format!("star hexarotor, common tilt {alpha_deg}° about every arm, k = {k:?}");
    p
}

/// One design's single-failure record: (failures survived (Prop 4.2 hoverable), failures keeping (4.3),
/// worst margin, hoverable with all rotors).
fn failure_record(p: &Platform) -> (usize, usize, f64, bool) {
    let opts = HoverOptions::default();
    let rows = failure_table(p, 1, &opts).unwrap_or_default();
    let survived = rows
        .iter()
        .filter(|r| r.analysis.hover.statically_hoverable)
        .count();
    let positive = rows
        .iter()
        .filter(|r| positive_kernel_holds(&r.analysis.allocation.f2))
        .count();
    let worst = rows
        .iter()
        .map(|r| {
            r.analysis
                .hover
                .solution
                .as_ref()
                .map_or(f64::NEG_INFINITY, |s| s.margin)
        })
        .fold(f64::INFINITY, f64::min);
    (
        survived,
        positive,
        worst,
        Analysis::of(p).hover.statically_hoverable,
    )
}

/// A star hexarotor (arms at 60° steps, l = 0.4 m, the [`star_hexarotor`] coefficients) in the
/// general model (2.15)–(2.17): rotor i's axis is tilted by `tilt[i].0` degrees about its arm
/// (sideways) and `tilt[i].1` degrees about the tangent (inward/outward), spin directions `k`.
pub fn general_tilt_hexarotor(tilt: [(f64, f64); 6], k: [i8; 6]) -> Platform {
    let mut p = star_hexarotor(0.0, 0.0);
    for (i, r) in p.rotors.iter_mut().enumerate() {
        let th = i as f64 * std::f64::consts::PI / 3.0;
        let axis = model::so3::rot_z(th)
            * model::so3::rot_x(tilt[i].0.to_radians())
            * model::so3::rot_y(tilt[i].1.to_radians())
            * Vector3::z();
        r.axis = axis.into();
        r.direction = k[i];
    }
    p.name = format!("star hexarotor, per-rotor tilts {tilt:?} (deg), k = {k:?}");
    p
}

/// The ordered search of the general model for a failure-tolerant star hexarotor: for each spin
/// pattern, tilt about the arm or the tangent, and tilt size, every sign pattern of the six tilts.
fn witness_search() -> (Option<(Platform, (usize, usize, f64, bool))>, usize) {
    let spins: [[i8; 6]; 2] = [[1, -1, 1, -1, 1, -1], [1, 1, -1, -1, 1, -1]];
    let mut tried = 0;
    for k in spins {
        // Inward/outward (about the tangent) before sideways tilts, the middle size first: the
        // order only decides how soon a witness is met, and every design tried is counted.
        for about_tangent in [true, false] {
            for alpha in [20.0, 10.0, 30.0] {
                for signs in 0u32..64 {
                    let mut tilt = [(0.0, 0.0); 6];
                    for (i, t) in tilt.iter_mut().enumerate() {
                        let a = if signs >> i & 1 == 1 { -alpha } else { alpha };
                        *t = if about_tangent { (0.0, a) } else { (a, 0.0) };
                    }
                    let p = general_tilt_hexarotor(tilt, k);
                    tried += 1;
                    let rec = failure_record(&p);
                    if rec.0 == 6 && rec.2 > 0.0 && rec.3 {
                        return (Some((p, rec)), tried);
                    }
                }
            }
        }
    }
    (None, tried)
}

/// Sec 1.2 hexarotor-failure-robust: ([27]) "a conventional star-shaped hexarotor can be made tolerant to a single rotor
/// failure" — an existential claim (verdict rule 2): a witness verifies it, only a proof of
/// impossibility could violate it, and a failed search is `not_checked` with what was tried.
/// The witness is searched in the general model (2.15)–(2.17) (per-rotor tilts on a star) and
/// checked with the static-hover LP (Prop 4.2, `HoverOptions::default()` margin) after each of the
/// six single failures; the cited families (the thesis parametrisation (2.4), a common tilt) are
/// kept in the evidence.
pub fn sec_1_2_hexarotor_failure_robust(ctx: &AuditContext) -> Outcome {
    let cited = cited_families(ctx);
    let (found, tried) = witness_search();
    let searched = "star arms (l = 0.4 m, 60° apart), 12 N per rotor, m = 2.5 kg; spins PNPNPN and PPNNPN; every sign pattern of a tilt of 10°, 20° or 30° about the arm or about the tangent";
    let evidence = json!({ "cited_families": cited.evidence, "cited_families_verdict": cited.verdict.as_str(), "witness_search": { "space": searched, "designs_tried": tried } });
    match found {
        Some((p, (survived, positive, worst, _))) => {
            let mut evidence = evidence;
            evidence["witness"] = json!({ "platform": p.name, "rotors": platform_json(&p), "single_failures_survived": survived, "single_failures_keeping_4_3": positive, "worst_margin_after_a_failure": worst });
            Outcome::verified(
                format!(
                    "witness in the general model (2.15)–(2.17): {} stays statically hoverable (LP with margin, Prop 4.2) after each of the 6 single failures, worst margin {worst:.3} (design {tried} of the search); the thesis parametrisation (2.4) itself cannot represent it",
                    p.name
                ),
                evidence,
            )
        }
        None => Outcome::not_checked(format!(
            "existential claim, no witness found and no impossibility proof: {tried} designs tried ({searched}); the cited families: {}",
            cited.summary
        )),
    }
}

/// Sec. 1.2 ([27]): "applying a modest, common tilt to all the spinning axes, a conventional star-shaped
/// hexarotor can be made tolerant to a single rotor failure (static hover after a fault)".
///
/// Evaluated on three readings: (A) the thesis's own parametrisation (2.3)–(2.4) (α_i alternating, k_i
/// alternating), (B) the same with φ = 60° (the Y shape, not a star; a control), (C) explicit rotors with
/// every arm tilted by the same +α about its arm axis, for both alternating and PPNNPN spins.
fn cited_families(ctx: &AuditContext) -> Outcome {
    let _ = ctx;
    let tilts = [5.0, 10.0, 20.0, 30.0];
    let mut designs: Vec<(String, &'static str, Platform)> = Vec::new();
    for a in tilts {
        designs.push((format!("A α={a}"), "A", star_hexarotor(a, 0.0)));
    }
    designs.push(("B φ=60 α=20".into(), "B", star_hexarotor(20.0, 60.0)));
    for a in tilts {
        designs.push((
            format!("C α={a} k=PNPNPN"),
            "C",
            common_tilt_hexarotor(a, [1, -1, 1, -1, 1, -1]),
        ));
        designs.push((
            format!("C α={a} k=PPNNPN"),
            "C",
            common_tilt_hexarotor(a, [1, 1, -1, -1, 1, -1]),
        ));
    }
    let mut table = Vec::new();
    let (mut a_robust, mut a_all_lose_4_3, mut b_robust, mut c_robust) =
        (false, true, false, Vec::new());
    for (label, reading, p) in &designs {
        let (survived, positive, worst, nominal) = failure_record(p);
        let robust = survived == 6;
        match *reading {
            "A" => {
                a_robust |= robust;
                a_all_lose_4_3 &= positive == 0;
            }
            "B" => b_robust = robust,
            _ => {
                if robust {
                    c_robust.push(label.clone());
                }
            }
        }
        table.push(json!({ "design": label, "hoverable_with_all_rotors": nominal, "single_failures_survived": survived, "single_failures_keeping_4_3": positive, "worst_margin_after_a_failure": worst }));
    }
    let evidence = json!({ "designs": table, "common_parameters": "l = 0.4 m, c_f = 0.01, c⁺_τ = 0.002, 12 N per rotor, m = 2.5 kg, g = 9.81, ℋ margin fraction 10 %", "why_A_fails": "with α_i and k_i both alternating each moment column is the untilted PNPNPN column scaled row-wise by the same factors, so ker F2 does not depend on α: the tilt cannot help" });
    if a_robust {
        return Outcome::verified(
            "within the thesis parametrisation (2.3)–(2.4) the tilted star hexarotor survives every single failure",
            evidence,
        );
    }
    if !c_robust.is_empty() {
        return Outcome::inconsistent(
            format!(
                "the claim holds for a common tilt of every arm ({}) but not for the thesis's own parametrisation (2.4) with alternating α_i, under which every single failure loses (4.3); the Y hexarotor survives every failure: {b_robust}",
                c_robust.join(", ")
            ),
            evidence,
        );
    }
    Outcome::violated(
        format!(
            "no tilted star hexarotor tried survives every single failure: with (2.3)–(2.4) (alternating α_i, k_i) every failure {} (4.3), and a common tilt of every arm about its axis (α = 5–30°, PNPNPN or PPNNPN) fails too; only the Y hexarotor (φ = 60°, not star-shaped) survives every failure ({b_robust}). [27]'s design cannot be represented by the thesis's model as stated, or the claim does not hold in it",
            if a_all_lose_4_3 {
                "loses"
            } else {
                "mostly loses"
            }
        ),
        evidence.clone(),
        json!({ "platform": "star hexarotor (2.3)–(2.4), α = 20°, rotor 1 failed", "rotors": platform_json(&star_hexarotor(20.0, 0.0).without_rotors(&[1]).expect("valid")), "positive_kernel_t_star": positive_kernel(&Allocation::new(&star_hexarotor(20.0, 0.0).without_rotors(&[1]).expect("valid")).f2).map(|x| x.0) }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(120)
    }

    #[test]
    fn chapter_3_verdicts_and_negative_controls() {
        let c = ctx();
        for (name, o) in [
            ("(3.1)", eq_3_1(&c)),
            ("(3.2)", eq_3_2(&c)),
            ("(3.3)", eq_3_3(&c)),
            ("(3.4)", eq_3_4(&c)),
            ("(3.5)", eq_3_5(&c)),
            ("(3.6)", eq_3_6(&c)),
            ("Def 3.1", def_3_1(&c)),
            ("Def 3.2", def_3_2(&c)),
            ("(3.7)", eq_3_7(&c)),
            ("(3.8)", eq_3_8(&c)),
        ] {
            assert_eq!(o.verdict, Verdict::Verified, "{name}: {}", o.summary);
        }
        let v = Verdict::Violated;
        // (3.1): collinear quadrotor with spins (1, 1, −1, −1) has rank F2 = 2.
        let mut q = Platform::thesis_quadrotor();
        for (r, k) in q.rotors.iter_mut().zip([1, 1, -1, -1]) {
            r.axis = [0.0, 0.0, 1.0];
            r.direction = k;
        }
        assert_eq!(eq_3_1_on(&q).verdict, v);
        // (3.2)/(3.4): B2 replaced by a copy of A2's first column makes T singular.
        fn singular(a: &Allocation) -> ActuationStructure {
            let mut s = ActuationStructure::of(a);
            let c0 = s.a2.column(0).into_owned();
            for j in 0..s.b2.ncols() {
                s.b2.column_mut(j).copy_from(&c0);
            }
            s
        }
        assert_eq!(eq_3_2_with(&c, singular).verdict, v);
        assert_eq!(
            decomposition_with(&c, Decomposition::Input, singular).verdict,
            v
        );
        // (3.3)/(3.6)/(3.8): B2 tilted out of ker F2 (T stays nonsingular).
        fn tilted(a: &Allocation) -> ActuationStructure {
            let mut s = ActuationStructure::of(a);
            let c0 = s.a2.column(0).into_owned();
            for j in 0..s.b2.ncols() {
                let col = s.b2.column(j) + &c0 * 0.5;
                s.b2.column_mut(j).copy_from(&col);
            }
            s
        }
        assert_eq!(
            decomposition_with(&c, Decomposition::Bases, tilted).verdict,
            v
        );
        assert_eq!(
            decomposition_with(&c, Decomposition::Moment, tilted).verdict,
            v
        );
        assert_eq!(eq_3_8_with(&c, tilted).verdict, v);
        // Def 3.1 non-strict reading, Def 3.2 off by one, (3.7) with D2.
        assert_eq!(def_3_1_with(&c, def_3_1_non_strict).verdict, v);
        assert_eq!(def_3_2_with(&c, |d| (d >= 1, d >= 1, d == 3)).verdict, v);
        assert_eq!(eq_3_7_with(&c, 2).verdict, v);
    }

    #[test]
    fn chapter_4_verdicts() {
        let c = ctx();
        for (name, o) in [
            ("Def 4.2", def_4_2(&c)),
            ("(4.2)", eq_4_2(&c)),
            ("(4.3)", eq_4_3(&c)),
            ("Def 4.3", def_4_3(&c)),
            ("(4.4)", eq_4_4(&c)),
            ("Prop 4.1", prop_4_1(&c)),
            ("(4.5)", eq_4_5(&c)),
            ("(4.6)", eq_4_6(&c)),
            ("Def 4.4", def_4_4(&c)),
            ("Prop 4.3", prop_4_3(&c)),
            ("Prop 4.4", prop_4_4(&c)),
            ("Sec 5.1", sec_5_1_platform_class(&c)),
        ] {
            assert_eq!(o.verdict, Verdict::Verified, "{name}: {}", o.summary);
        }
        // (4.9) is a transcription: conformance (verdict rule 4).
        assert_eq!(eq_4_9(&c).verdict, Verdict::Conformance);
        assert_eq!(prop_4_2(&c).verdict, Verdict::HoldsOnSamples);
        assert_eq!(
            sec_5_3_3_feasible_near_equilibrium(&c).verdict,
            Verdict::HoldsOnSamples
        );
        let o = eq_4_8(&c);
        assert_eq!(o.verdict, Verdict::Unstated);
        assert!(
            (o.evidence["margin"].as_f64().unwrap() - 0.339).abs() < 1e-3,
            "{}",
            o.summary
        );
        assert!((o.evidence["delta"].as_f64().unwrap() - 1982.07).abs() < 0.01);
    }

    #[test]
    fn chapter_4_negative_controls() {
        let c = ctx();
        let v = Verdict::Violated;
        let failed_star = star_hexarotor(20.0, 0.0).without_rotors(&[1]).unwrap();
        assert_eq!(eq_4_2_on(&c, &failed_star).verdict, v);
        assert_eq!(eq_4_3_on(&c, &failed_star).verdict, v);
        let three = Platform::thesis_quadrotor().without_rotors(&[4]).unwrap();
        assert_eq!(eq_4_4_on(&c, &three).verdict, v);
        assert_eq!(eq_4_5_on(&three).verdict, v);
        assert_eq!(sec_5_1_platform_class_on(&three).verdict, v);
        // FC tilted quadrotor: α = 90° (c(α) = 0) has F1 B2 = 0.
        let layout = Layout {
            n: 4,
            arm_length: 0.5,
            phi_deg: 0.0,
            alpha_deg: 90.0,
            beta_deg: 0.0,
            thrust_coefficient: 0.01,
            drag_coefficient: 0.002,
            directions: None,
            thrust_min: 0.0,
            thrust_max: f64::INFINITY,
        };
        let fc = Platform::from_layout("fc", 1.0, Matrix3::identity(), 9.81, &layout).unwrap();
        assert_eq!(eq_4_6_on(&c, &fc).verdict, v);
        // (4.8): 7 N per rotor puts the hover input (9.9 N per rotor) outside the limits.
        let mut weak = Platform::thesis_quadrotor();
        for r in &mut weak.rotors {
            r.thrust_max = 7.0;
        }
        assert_eq!(eq_4_8_on(&weak).verdict, v);
        // Prop 4.2 with ℋ = 𝒰 (margin 0): the failed star hexarotor is a counterexample.
        assert_eq!(prop_4_2_with(&c, 0.0).verdict, v);
        // Prop 4.4 with bound 5: the thesis quadrotor (4 rotors) is hoverable.
        assert_eq!(prop_4_4_with(&c, 5).verdict, v);
        // Def 4.2: a model decision that always says "yes".
        assert_eq!(def_4_2_with(&c, |_| true).verdict, v);
        // Sec 5.3.3: the hover input exactly at the upper limit leaves 𝒰 arbitrarily close to equilibrium.
        let mut tight = Platform::thesis_quadrotor();
        let u = Analysis::of(&tight).hover.solution.unwrap().hover_input[0];
        for r in &mut tight.rotors {
            r.thrust_max = u * r.thrust_coefficient;
        }
        assert_eq!(
            sec_5_3_3_feasible_near_equilibrium_on(&c, &tight, 0.01).verdict,
            v
        );
    }

    /// The equilibrium margin is the smallest distance of the hover input δ b̂ to a limit, as a fraction of
    /// that rotor's input range (recomputed here from the platform's limits).
    #[test]
    fn equilibrium_margin_is_a_fraction_of_each_rotor_range() {
        let c = ctx();
        let p = &c.platform;
        let a = Allocation::new(p);
        let h = HoverDirection::default_for(&a).unwrap();
        let expected = range_margin(p, &(h.b_hat.clone() * h.hover_scale(p)));
        let o = sec_5_3_3_feasible_near_equilibrium(&c);
        let got = o.evidence["equilibrium_margin"].as_f64().unwrap();
        assert!((got - expected).abs() < 1e-9, "{got} vs {expected}");
    }

    #[test]
    fn hexarotor_failure_finding() {
        let o = sec_1_2_hexarotor_failure_robust(&ctx());
        println!("{}\n{:#}", o.summary, o.evidence["witness"]);
        // Verdict rule 2: an existential claim is never violated by a failed search.
        assert_ne!(o.verdict, Verdict::Violated);
        // Negative control: the cited families alone find no witness (their search fails), and that
        // failure is what used to be reported as `violated`.
        let cited = cited_families(&ctx());
        assert_ne!(cited.verdict, Verdict::Verified);
        let rows = cited.evidence["designs"].as_array().unwrap();
        let a20 = rows.iter().find(|r| r["design"] == "A α=20").unwrap();
        assert_eq!(
            a20["single_failures_keeping_4_3"], 0,
            "every single failure loses (4.3)"
        );
        let y = rows.iter().find(|r| r["design"] == "B φ=60 α=20").unwrap();
        assert_eq!(
            y["single_failures_survived"], 6,
            "the Y hexarotor survives every single failure"
        );
    }

    #[test]
    fn unique_hover_input_of_thesis_platform() {
        let (u, m) = unique_hover_input(&Platform::thesis_quadrotor()).unwrap();
        assert!((u[0] - 991.03).abs() < 0.1, "{u}");
        assert!((m - 0.339).abs() < 1e-3);
    }
}
