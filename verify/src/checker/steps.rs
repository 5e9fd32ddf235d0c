//! The steps of the check, each a function returning the step's name on failure.

use std::collections::BTreeMap;

use bounds::certify::certificate::Certificate;
use bounds::certify::controller_for;
use bounds::certify::region::LeafVerdict;
use inari::Interval;
use model::chart::{ChartLoop, IntervalMatrix};
use model::interval::{IvDual, IvHess, certified, interval, point};
use model::{Gains, HoverController, Platform, Real, Reference};
use nalgebra::{SMatrix, SVector, Vector3};
use num_rational::BigRational;
use rayon::prelude::*;

use super::{CheckError, fail};

type Mat = SMatrix<f64, 12, 12>;

/// What the check established (for the report line).
#[derive(Clone, Debug)]
pub struct CheckedValues {
    /// c.
    pub c: f64,
    /// λ.
    pub lambda: f64,
    /// Boxes checked.
    pub boxes: usize,
    /// Boxes proved decreasing.
    pub decreasing: usize,
}

fn num(step: &'static str, field: &str, s: &str) -> Result<f64, CheckError> {
    s.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| fail(step, format!("{field}: '{s}' is not a finite number")))
}

/// −S ≻ μ I for every symmetric S in the interval matrix, exactly (Sylvester's criterion in integers)
/// on −mid(S) − diag(d), where d_i ≥ (Rv)_i / v_i + μ (rounded upward) for this module's own entrywise
/// radius R ≥ |S − mid S| and a positive vector v (Collatz–Wielandt: xᵀEx ≤ Σ (Rv)_i/v_i x_i² for
/// every symmetric |E| ≤ R; any v > 0 is valid, the Perron vector of R is the tight one).
fn exact_negative_definite(s: &IntervalMatrix, mu: f64) -> bool {
    let mid = Mat::from_fn(|i, j| s[i][j].convex_hull(s[j][i]).mid());
    let r = Mat::from_fn(|i, j| {
        (s[i][j] - point(mid[(i, j)]))
            .mag()
            .max((s[j][i] - point(mid[(i, j)])).mag())
    });
    if !mu.is_finite() || mid.iter().chain(r.iter()).any(|x| !x.is_finite()) {
        return false;
    }
    let e = nalgebra::SymmetricEigen::new(r);
    let top = e.eigenvectors.column(e.eigenvalues.imax()).map(f64::abs);
    let vmax = top.max();
    let v: Vec<f64> = (0..12)
        .map(|i| {
            if vmax > 0.0 && vmax.is_finite() {
                top[i].max(1e-6 * vmax)
            } else {
                1.0
            }
        })
        .collect();
    // d_i ≥ (Rv)_i / v_i rounded upward (inari); a larger d only makes the tested matrix smaller, so
    // its positive definiteness still implies the claim. Every entry is then an f64: a dyadic rational.
    let d: Vec<f64> = (0..12)
        .map(|i| {
            let rv = (0..12).fold(point(0.0), |acc, j| acc + point(r[(i, j)]) * point(v[j]));
            (rv / point(v[i]) + point(mu)).sup()
        })
        .collect();
    if d.iter().any(|x| !x.is_finite()) {
        return false;
    }
    if pd_by_residual(&mid, &d) {
        return true;
    }
    let m: Vec<Vec<BigRational>> = (0..12)
        .map(|i| {
            (0..12)
                .map(|j| {
                    let x = -BigRational::from_float(mid[(i, j)]).unwrap();
                    if i == j {
                        x - BigRational::from_float(d[i]).unwrap()
                    } else {
                        x
                    }
                })
                .collect()
        })
        .collect();
    is_pd_sylvester(m)
}

/// The fast path of [`exact_negative_definite`]: A = −mid − diag(d) ≻ 0 by an a-posteriori residual
/// bound, in three lines of linear algebra. L is *any* real matrix (here a plain f64 Cholesky factor of
/// A − sI, computed without any rounding control), so L Lᵀ ⪰ 0 exactly; E = A − sI − L Lᵀ is
/// enclosed entrywise in interval arithmetic (outward rounding, from A's exact f64 data), and since E
/// is symmetric, ‖E‖₂ ≤ ‖E‖_∞ ≤ max_i Σ_j |E_ij| (rounded upward). Then
/// xᵀAx = ‖Lᵀx‖² + s‖x‖² + xᵀEx ≥ (s − ‖E‖₂)‖x‖² > 0 for x ≠ 0 once that bound is < s.
/// Sufficient only: `false` (Cholesky breaks down, or λ_min(A) is below the shift s = 2⁻³⁶ max A_ii)
/// sends the caller to the exact test. Unlike the certifier's interval Cholesky, nothing here is
/// propagated through the factorisation: one floating-point factorisation, one rigorous residual.
fn pd_by_residual(mid: &Mat, d: &[f64]) -> bool {
    let a = |i: usize, j: usize| {
        let v = -point(mid[(i, j)]);
        if i == j { v - point(d[i]) } else { v }
    };
    let approx = Mat::from_fn(|i, j| a(i, j).mid());
    let top = (0..12).fold(0.0f64, |m, i| m.max(approx[(i, i)]));
    if !(top > 0.0) || !top.is_finite() {
        return false;
    }
    // A power of two: exact in f64 and in the interval arithmetic below.
    let s = 2f64.powi(top.log2().floor() as i32 - 36);
    let Some(ch) = nalgebra::Cholesky::new(approx - Mat::identity() * s) else {
        return false;
    };
    let l = ch.l();
    if l.iter().any(|x| !x.is_finite()) {
        return false;
    }
    let mut worst = 0.0f64;
    for i in 0..12 {
        let mut row = point(0.0);
        for j in 0..12 {
            let llt = (0..=i.min(j)).fold(point(0.0), |acc, k| {
                acc + point(l[(i, k)]) * point(l[(j, k)])
            });
            let shift = if i == j { point(s) } else { point(0.0) };
            row += point((a(i, j) - shift - llt).mag());
        }
        worst = worst.max(row.sup());
    }
    worst < s
}

/// Positive definiteness of a symmetric matrix of dyadic rationals, exactly: scaled to integers by a
/// common power of two, its leading principal minors by fraction-free (Bareiss) elimination must all
/// be > 0 (Sylvester's criterion). Integer arithmetic with exact divisions: much cheaper than rational
/// Gaussian elimination, whose numerators and denominators grow with gcd work at every step.
fn is_pd_sylvester(m: Vec<Vec<BigRational>>) -> bool {
    let n = m.len();
    let two = BigRational::from_integer(2.into());
    let mut scale = BigRational::from_integer(1.into());
    let max_denom = m
        .iter()
        .flatten()
        .map(|x| x.denom().bits())
        .max()
        .unwrap_or(0);
    for _ in 0..max_denom {
        scale = &scale * &two;
    }
    let mut a: Vec<Vec<BigRational>> = m
        .into_iter()
        .map(|row| row.into_iter().map(|x| x * &scale).collect())
        .collect();
    if a.iter().flatten().any(|x| !x.is_integer()) {
        return false;
    }
    let zero = BigRational::from_integer(0.into());
    let mut prev = BigRational::from_integer(1.into());
    for k in 0..n {
        if a[k][k] <= zero {
            return false;
        }
        for i in k + 1..n {
            for j in k + 1..n {
                let v = (&a[i][j] * &a[k][k] - &a[i][k] * &a[k][j]) / &prev;
                a[i][j] = v;
            }
        }
        prev = a[k][k].clone();
    }
    true
}

/// This module's own whitening: x = L⁻ᵀ y by back substitution on Lᵀ, in any scalar.
fn unwhiten<T: Real>(l: &Mat, y: &SVector<T, 12>) -> SVector<T, 12> {
    let mut x = SVector::<T, 12>::from_element(T::zero());
    for i in (0..12).rev() {
        let mut acc = y[i];
        for j in i + 1..12 {
            // (Lᵀ)_ij = L_ji.
            acc -= model::lift::<T>(l[(j, i)]) * x[j];
        }
        x[i] = acc / model::lift::<T>(l[(i, i)]);
    }
    x
}

/// h(y) = Lᵀ f(L⁻ᵀ y) in any scalar, with the closed loop cast to it.
fn whitened_field<T: Real>(
    ctx: &Ctx,
    loop_t: &ClosedLoopIn<T>,
    y: &SVector<T, 12>,
) -> SVector<T, 12> {
    let x = unwhiten(&ctx.l, y);
    let f = model::chart::chart_field(&loop_t.0, &loop_t.1, &loop_t.2, &x);
    SVector::<T, 12>::from_fn(|i, _| {
        (i..12).fold(T::zero(), |acc, j| {
            acc + model::lift::<T>(ctx.l[(j, i)]) * f[j]
        })
    })
}

/// The chart closed loop's controller, reference and R_eq in the scalar T.
type ClosedLoopIn<T> = (HoverController<T>, Reference<T>, nalgebra::Matrix3<T>);

fn cast_loop<T: Real>(chart: &ChartLoop) -> ClosedLoopIn<T> {
    (
        chart.controller.cast(),
        chart.reference.cast(),
        chart.r_eq.map(model::lift),
    )
}

struct Ctx {
    chart: ChartLoop,
    /// X*: the file's box of the exact equilibrium.
    x_star: [Interval; 12],
    l: Mat,
    c: f64,
    lambda: f64,
    rho: f64,
    root: f64,
    t: Vec<f64>,
}

fn setup(cert: &Certificate) -> Result<Ctx, CheckError> {
    let platform =
        Platform::from_toml(&cert.platform_toml).map_err(|e| fail("platform", e.to_string()))?;
    let g: Vec<f64> = cert
        .gains
        .iter()
        .map(|s| num("gains", "gains", s))
        .collect::<Result<_, _>>()?;
    let gains = Gains::new(g[0], g[1], g[2], g[3]).map_err(|e| fail("gains", e.to_string()))?;
    let controller =
        controller_for(&platform, &gains).ok_or_else(|| fail("platform", "no hover direction"))?;
    let pos = Vector3::from_fn(|i, _| {
        num(
            "reference",
            "reference_position",
            &cert.reference_position[i],
        )
    });
    let head =
        Vector3::from_fn(|i, _| num("reference", "reference_heading", &cert.reference_heading[i]));
    if let Some(e) = pos.iter().chain(head.iter()).find_map(|r| r.as_ref().err()) {
        return Err(e.clone());
    }
    let reference = Reference {
        position: pos.map(|r| r.unwrap()),
        heading: head.map(|r| r.unwrap()),
    };
    let chart = ChartLoop::new(&controller, &reference);
    for i in 0..3 {
        for j in 0..3 {
            let v = num(
                "equilibrium",
                "equilibrium_attitude",
                &cert.equilibrium_attitude[i][j],
            )?;
            if v != chart.r_eq[(i, j)] {
                return Err(fail(
                    "equilibrium",
                    format!(
                        "R_eq[{i}][{j}] = {v} is not R_d at rest ({})",
                        chart.r_eq[(i, j)]
                    ),
                ));
            }
        }
    }
    if cert.lyapunov_factor.len() != 12 || cert.lyapunov_factor.iter().any(|r| r.len() != 12) {
        return Err(fail("lyapunov factor", "L must be 12 × 12"));
    }
    let mut l = Mat::zeros();
    for i in 0..12 {
        for j in 0..12 {
            l[(i, j)] = num(
                "lyapunov factor",
                "lyapunov_factor",
                &cert.lyapunov_factor[i][j],
            )?;
        }
    }
    let x_star = equilibrium_box(cert)?;
    let t: Vec<f64> = cert
        .t_splits
        .iter()
        .map(|s| num("mean-value pieces", "t_splits", s))
        .collect::<Result<_, _>>()?;
    Ok(Ctx {
        chart,
        x_star,
        l,
        c: num("level", "c", &cert.c)?,
        lambda: num("decay rate", "lambda", &cert.lambda)?,
        rho: num("inner radius", "inner_radius", &cert.inner_radius)?,
        root: num("coverage", "root_half_width", &cert.root_half_width)?,
        t,
    })
}

/// P = L Lᵀ ≻ 0: L lower triangular with a positive diagonal (exactly).
fn step_positive(ctx: &Ctx) -> Result<(), CheckError> {
    for i in 0..12 {
        if ctx.l[(i, i)] <= 0.0 {
            return Err(fail(
                "P positive definite",
                format!("L[{i}][{i}] = {} is not > 0", ctx.l[(i, i)]),
            ));
        }
        for j in i + 1..12 {
            if ctx.l[(i, j)] != 0.0 {
                return Err(fail(
                    "P positive definite",
                    format!("L[{i}][{j}] ≠ 0: L is not lower triangular"),
                ));
            }
        }
    }
    Ok(())
}

/// X* as intervals: 12 finite [inf, sup] pairs with inf ≤ sup.
fn equilibrium_box(cert: &Certificate) -> Result<[Interval; 12], CheckError> {
    let b = &cert.equilibrium_box;
    if b.lower.len() != 12 || b.upper.len() != 12 {
        return Err(fail("equilibrium box", "need 12 lower and 12 upper ends"));
    }
    let mut x = [point(0.0); 12];
    for i in 0..12 {
        let lo = num("equilibrium box", "equilibrium_box.lower", &b.lower[i])?;
        let hi = num("equilibrium box", "equilibrium_box.upper", &b.upper[i])?;
        x[i] = interval(lo, hi).ok_or_else(|| {
            fail(
                "equilibrium box",
                format!("coordinate {i}: lower {lo} > upper {hi}"),
            )
        })?;
    }
    Ok(x)
}

/// The exact equilibrium exists (and is unique) in X*: the Krawczyk operator
/// K(X) = x̃ − Y f(x̃) + (I − Y [Df(X)])(X − x̃) lies in the interior of X (x̃ the midpoint of X, Y the f64
/// inverse of the midpoint of [Df(X)] — any Y is valid, this one is the checker's own choice; f and Df
/// enclosed by the model's closed loop in intervals and interval duals). Returns [Df(X)].
fn step_equilibrium(ctx: &Ctx) -> Result<IntervalMatrix, CheckError> {
    let x = &ctx.x_star;
    let at: [Interval; 12] = std::array::from_fn(|i| point(x[i].mid()));
    let fx = ctx
        .chart
        .field_enclosure(&at)
        .map_err(|e| fail("equilibrium box", format!("{e:?}")))?;
    let (_, j) = ctx
        .chart
        .jacobian_enclosure(x)
        .map_err(|e| fail("equilibrium box", format!("{e:?}")))?;
    let y = ChartLoop::midpoint(&j).try_inverse().ok_or_else(|| {
        fail(
            "equilibrium box",
            "the Jacobian over X* is singular at its midpoint",
        )
    })?;
    for i in 0..12 {
        let mut k = at[i];
        for m in 0..12 {
            k -= point(y[(i, m)]) * fx[m];
        }
        for l in 0..12 {
            let ydf = (0..12).fold(point(0.0), |acc, m| acc + point(y[(i, m)]) * j[m][l]);
            let c = point(if i == l { 1.0 } else { 0.0 }) - ydf;
            k += c * (x[l] - at[l]);
        }
        if !(k.inf() > x[i].inf() && k.sup() < x[i].sup()) {
            return Err(fail(
                "equilibrium box",
                format!(
                    "coordinate {i}: K(X) = [{:e}, {:e}] is not inside X = [{:e}, {:e}] (no proved equilibrium)",
                    k.inf(),
                    k.sup(),
                    x[i].inf(),
                    x[i].sup()
                ),
            ));
        }
    }
    Ok(j)
}

/// AᵀP + PA ≺ 0 for every A in the enclosure `a` of the Jacobian over X* (so at the exact
/// equilibrium), P = L Lᵀ enclosed entrywise.
fn step_les(ctx: &Ctx, a: &IntervalMatrix) -> Result<(), CheckError> {
    let p: IntervalMatrix = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            (0..12).fold(point(0.0), |acc, k| {
                acc + point(ctx.l[(i, k)]) * point(ctx.l[(j, k)])
            })
        })
    });
    let pa = |i: usize, j: usize| (0..12).fold(point(0.0), |acc, k| acc + p[i][k] * a[k][j]);
    let s: IntervalMatrix = std::array::from_fn(|i| std::array::from_fn(|j| pa(i, j) + pa(j, i)));
    if exact_negative_definite(&s, 0.0) {
        Ok(())
    } else {
        Err(fail(
            "LES",
            "AᵀP + PA ≺ 0 does not hold on the enclosure of the Jacobian over the equilibrium box",
        ))
    }
}

/// The listed boxes are the leaves of a dyadic partition of the root cube, and the cube contains the ball.
fn step_coverage(ctx: &Ctx, cert: &Certificate) -> Result<(), CheckError> {
    if point(ctx.root).sqr().inf() < ctx.c || ctx.c <= 0.0 {
        return Err(fail(
            "coverage",
            format!(
                "the root cube of half-width {} does not contain {{V ≤ {}}}",
                ctx.root, ctx.c
            ),
        ));
    }
    // Every internal node must split one dimension into exactly both halves, and no leaf may be an
    // ancestor of another: walk the paths as a trie.
    let mut split_dim: BTreeMap<Vec<u8>, u8> = BTreeMap::new();
    let mut leaves: BTreeMap<Vec<u8>, ()> = BTreeMap::new();
    for b in &cert.boxes {
        if b.path.iter().any(|s| *s >= 24) {
            return Err(fail("coverage", "a path step names a dimension ≥ 12"));
        }
        if leaves.insert(b.path.clone(), ()).is_some() {
            return Err(fail("coverage", "a box is listed twice"));
        }
        for k in 0..b.path.len() {
            let prefix = b.path[..k].to_vec();
            let d = b.path[k] / 2;
            if *split_dim.entry(prefix).or_insert(d) != d {
                return Err(fail(
                    "coverage",
                    "two boxes disagree on how their common ancestor is split",
                ));
            }
        }
    }
    for p in leaves.keys() {
        if split_dim.contains_key(p) {
            return Err(fail("coverage", "a listed box contains another listed box"));
        }
    }
    for (prefix, d) in &split_dim {
        for side in 0..2u8 {
            let mut child = prefix.clone();
            child.push(d * 2 + side);
            if !leaves.contains_key(&child) && !split_dim.contains_key(&child) {
                return Err(fail(
                    "coverage",
                    format!("a box is missing: the partition has a hole at path {child:?}"),
                ));
            }
        }
    }
    if cert.boxes.is_empty() {
        return Err(fail("coverage", "no boxes"));
    }
    Ok(())
}

fn box_of(root: f64, path: &[u8]) -> [Interval; 12] {
    let (mut lo, mut hi) = ([-root; 12], [root; 12]);
    for &s in path {
        let d = (s / 2) as usize;
        let m = 0.5 * (lo[d] + hi[d]);
        if s % 2 == 1 { lo[d] = m } else { hi[d] = m }
    }
    std::array::from_fn(|i| interval(lo[i], hi[i]).unwrap())
}

/// ‖Lᵀ f(0)‖ bounded above.
fn residual(ctx: &Ctx) -> Result<f64, CheckError> {
    let f0 = ctx
        .chart
        .field_enclosure(&[point(0.0); 12])
        .map_err(|e| fail("inner radius", e.to_string()))?;
    let mut sum = point(0.0);
    for i in 0..12 {
        let hi = (0..12).fold(point(0.0), |acc, j| acc + point(ctx.l[(j, i)]) * f0[j]);
        sum += point(hi.mag()).sqr();
    }
    Ok(sum.sqrt().sup())
}

/// What the second-order boxes need, computed once: A = Dh(0) by this module's own thin evaluation,
/// and the closed loop in the interval hyper-dual scalar.
struct SecondOrder {
    a: IntervalMatrix,
    hess: ClosedLoopIn<IvHess>,
}

fn second_order_ctx(ctx: &Ctx) -> Result<SecondOrder, CheckError> {
    let dual: ClosedLoopIn<IvDual<12>> = cast_loop(&ctx.chart);
    let y0 = SVector::<IvDual<12>, 12>::from_fn(|i, _| IvDual::variable(point(0.0), i));
    let h = certified(|| whitened_field(ctx, &dual, &y0))
        .map_err(|e| fail("decreasing boxes", format!("Dh(0): {e}")))?;
    Ok(SecondOrder {
        a: std::array::from_fn(|i| h[i].d),
        hess: cast_loop(&ctx.chart),
    })
}

/// The second-order centred enclosure of M(y) = ∫₀¹ Dh(ty) dt over y ∈ Y, ‖y‖ ≤ √c:
/// M_ij ∈ A_ij + Σ_pieces ((t_b² − t_a²)/2) (Σ_k [∂_k∂_j h_i](hull(0, t_b Y)) Y_k ∩ [−b, b]),
/// b = ‖|∂_·∂_j h_i|‖₂ · sup ‖y‖ (Cauchy–Schwarz), by this module's own evaluation.
fn centred_enclosure(
    ctx: &Ctx,
    so: &SecondOrder,
    path: &[u8],
    y: &[Interval; 12],
) -> Result<IntervalMatrix, CheckError> {
    let box_sq = y.iter().fold(point(0.0), |acc, v| acc + v.sqr());
    let radius = box_sq.sqrt().sup().min(point(ctx.c).sqrt().sup());
    let mut m = so.a;
    for k in 0..ctx.t.len() - 1 {
        let (ta, tb) = (point(ctx.t[k]), point(ctx.t[k + 1]));
        let weight = (tb.sqr() - ta.sqr()) / point(2.0);
        let yv = SVector::<IvHess, 12>::from_fn(|i, _| {
            IvHess::variable((tb * y[i]).convex_hull(point(0.0)), i)
        });
        let hs = certified(|| whitened_field(ctx, &so.hess, &yv))
            .map_err(|e| fail("decreasing boxes", format!("box {path:?}: {e}")))?;
        for i in 0..12 {
            for j in 0..12 {
                let (mut acc, mut norm_sq) = (point(0.0), point(0.0));
                for (l, yl) in y.iter().enumerate() {
                    let h = hs[i].second(j, l);
                    acc += h * *yl;
                    norm_sq += point(h.mag()).sqr();
                }
                let b = (norm_sq.sqrt() * point(radius)).sup();
                let clipped = interval(-b, b).map(|cs| acc.intersection(cs));
                match clipped {
                    Some(v) if !v.is_empty() => m[i][j] += weight * v,
                    _ => {
                        return Err(fail(
                            "decreasing boxes",
                            format!("box {path:?}: an empty enclosure"),
                        ));
                    }
                }
            }
        }
    }
    Ok(m)
}

/// One box: outside the ball, or M + Mᵀ + λI ≼ −μ I with μ = 2‖h(0)‖/ρ on its mean-value enclosure
/// (first order, or second order for [`LeafVerdict::DecreasingSecondOrder`]).
fn step_box(
    ctx: &Ctx,
    second: Option<&SecondOrder>,
    path: &[u8],
    verdict: LeafVerdict,
    mu: f64,
) -> Result<(), CheckError> {
    let outside = verdict == LeafVerdict::Outside;
    let y = box_of(ctx.root, path);
    let min_sq = y.iter().fold(point(0.0), |acc, v| acc + v.sqr()).inf();
    if outside {
        return if min_sq > ctx.c {
            Ok(())
        } else {
            Err(fail(
                "outside boxes",
                format!("box {path:?} listed outside {{V ≤ c}} meets it"),
            ))
        };
    }
    if ctx.t.len() < 2
        || ctx.t[0] != 0.0
        || *ctx.t.last().unwrap() != 1.0
        || ctx.t.windows(2).any(|w| w[0] >= w[1])
    {
        return Err(fail(
            "mean-value pieces",
            "t_splits must increase from 0 to 1",
        ));
    }
    let m = if verdict == LeafVerdict::DecreasingSecondOrder {
        let so = second.ok_or_else(|| fail("decreasing boxes", "no second-order context"))?;
        centred_enclosure(ctx, so, path, &y)?
    } else {
        let mut m = [[point(0.0); 12]; 12];
        for k in 0..ctx.t.len() - 1 {
            let t = interval(ctx.t[k], ctx.t[k + 1]).unwrap();
            let yv = SVector::<IvDual<12>, 12>::from_fn(|i, _| IvDual::variable(t * y[i], i));
            let h = certified(|| {
                let x = unwhiten(&ctx.l, &yv);
                let f = ctx.chart.dual_field(&x);
                SVector::<IvDual<12>, 12>::from_fn(|i, _| {
                    (i..12).fold(IvDual::from_f64(0.0), |acc, j| {
                        acc + IvDual::from_f64(ctx.l[(j, i)]) * f[j]
                    })
                })
            })
            .map_err(|e| fail("decreasing boxes", format!("box {path:?}: {e}")))?;
            let dt = point(ctx.t[k + 1]) - point(ctx.t[k]);
            for i in 0..12 {
                for j in 0..12 {
                    m[i][j] += dt * h[i].d[j];
                }
            }
        }
        m
    };
    let s: IntervalMatrix = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let v = m[i][j] + m[j][i];
            if i == j { v + point(ctx.lambda) } else { v }
        })
    });
    if exact_negative_definite(&s, mu) {
        Ok(())
    } else {
        Err(fail(
            "decreasing boxes",
            format!(
                "V̇ ≤ −λV is not proved on box {path:?} (depth {})",
                path.len()
            ),
        ))
    }
}

/// Runs every step.
pub fn run(cert: &Certificate) -> Result<CheckedValues, CheckError> {
    let ctx = setup(cert)?;
    if ctx.lambda <= 0.0 {
        return Err(fail("decay rate", "λ must be > 0"));
    }
    step_positive(&ctx)?;
    let a = step_equilibrium(&ctx)?;
    step_les(&ctx, &a)?;
    step_coverage(&ctx, cert)?;
    if !(ctx.rho > 0.0) || ctx.rho * ctx.rho >= ctx.c {
        return Err(fail("inner radius", "need 0 < ρ² < c"));
    }
    let mu = (point(2.0) * point(residual(&ctx)?) / point(ctx.rho)).sup();
    // In parallel; the first failing box in the file's order is reported (the same whatever the
    // number of threads: `find_first`), and boxes after a failure found need not be checked.
    let is_outside = |b: &bounds::certify::region::Leaf| b.verdict == LeafVerdict::Outside;
    let second = if cert
        .boxes
        .iter()
        .any(|b| b.verdict == LeafVerdict::DecreasingSecondOrder)
    {
        Some(second_order_ctx(&ctx)?)
    } else {
        None
    };
    let failure = cert
        .boxes
        .par_iter()
        .map(|b| step_box(&ctx, second.as_ref(), &b.path, b.verdict, mu))
        .find_first(|r| r.is_err());
    if let Some(Err(e)) = failure {
        return Err(e);
    }
    // Every box held: each one listed as decreasing was proved so.
    let decreasing = cert.boxes.iter().filter(|b| !is_outside(b)).count();
    Ok(CheckedValues {
        c: ctx.c,
        lambda: ctx.lambda,
        boxes: cert.boxes.len(),
        decreasing,
    })
}

#[cfg(test)]
mod exact_tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn sylvester_in_integers_agrees_with_rational_elimination() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let mut agreed = [0usize; 2];
        for _ in 0..40 {
            let b = Mat::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let shift = rng.random_range(-1.0..3.0);
            let a = b * b.transpose() * 0.2 + Mat::identity() * shift;
            let q: Vec<Vec<BigRational>> = (0..12)
                .map(|i| {
                    (0..12)
                        .map(|j| BigRational::from_float(a[(i, j)]).unwrap())
                        .collect()
                })
                .collect();
            let exact = bounds::exact::is_pd_exact(q.clone());
            assert_eq!(is_pd_sylvester(q), exact);
            agreed[usize::from(exact)] += 1;
        }
        // Both outcomes occurred (the test is not vacuous).
        assert!(agreed[0] > 0 && agreed[1] > 0, "{agreed:?}");
    }

    fn rationals(a: &Mat) -> Vec<Vec<BigRational>> {
        (0..12)
            .map(|i| {
                (0..12)
                    .map(|j| BigRational::from_float(a[(i, j)]).unwrap())
                    .collect()
            })
            .collect()
    }

    #[test]
    fn the_residual_fast_path_claims_only_what_the_exact_test_proves() {
        // A = −mid − diag(d) with d = 0: the fast path on −A must agree with exact Sylvester whenever
        // it says yes, and say yes on the comfortably definite matrices.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (mut yes, mut no) = (0, 0);
        for _ in 0..200 {
            let b = Mat::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let shift = rng.random_range(-1.0..3.0);
            let a = b * b.transpose() * 0.2 + Mat::identity() * shift;
            let fast = pd_by_residual(&(-a), &[0.0; 12]);
            let exact = is_pd_sylvester(rationals(&a));
            assert!(
                !fast || exact,
                "fast path claimed a matrix the exact test refutes"
            );
            let lmin = nalgebra::SymmetricEigen::new(a).eigenvalues.min();
            if lmin > 1e-6 * a.norm() {
                assert!(fast, "fast path missed a definite matrix (λ_min {lmin})");
            }
            if fast { yes += 1 } else { no += 1 }
        }
        assert!(yes > 0 && no > 0, "{yes} {no}");
    }

    #[test]
    fn the_residual_fast_path_refutes_a_matrix_just_below_definite() {
        // Negative controls at the rounding level: λ_min = −1e-14 and exactly 0 (singular) are not
        // positive definite, and must not pass however small the defect is.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let b = Mat::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let a = b * b.transpose();
        let e = nalgebra::SymmetricEigen::new(a);
        for target in [-1e-14, 0.0, 1e-16] {
            let m = a - Mat::identity() * (e.eigenvalues.min() - target);
            let fast = pd_by_residual(&(-m), &[0.0; 12]);
            if target <= 0.0 {
                assert!(!fast, "λ_min ≈ {target} passed");
            }
            assert!(!fast || is_pd_sylvester(rationals(&m)));
        }
        // d is part of the matrix: a positive definite −mid with d pushing it below 0 fails.
        let m = Mat::identity();
        assert!(pd_by_residual(&(-m), &[0.5; 12]));
        let mut d = [0.5; 12];
        d[7] = 1.0 + 1e-12;
        assert!(!pd_by_residual(&(-m), &d));
    }
}
