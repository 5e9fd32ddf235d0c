//! Certified region by rays: a direction-aware, second-order decrease test on a partition of the
//! directions (issue 14, part 3).
//!
//! Every y ≠ 0 is y = s z with s = ‖y‖_∞ and z = y/s on a face of the cube [−1, 1]¹² (|z_d| = 1 for
//! the face's dimension d). On {‖y‖² ≤ c}, s ≤ √c ≤ R. A *ray box* is a face f = 2d + (z_d > 0), a
//! box Z of the face (z_d fixed, the 11 other coordinates in dyadic sub-intervals of [−1, 1]) and a
//! dyadic sub-interval [s_a, s_b] of [0, R]; the 24 face roots Z × [0, R] are split by paths of
//! halvings (step 2k + upper, k < 12 a z-coordinate ≠ d, k = 12 the radius s).
//!
//! With h(y) = Lᵀ f(L⁻ᵀ y), A = Dh(0) and S = A + Aᵀ + λI, along the ray y = s z:
//!   V̇ + λV = 2 s zᵀh(0) + s² G(s, z), G = zᵀ S z + 2 s zᵀ ∫₀¹ (1 − t) D²h(t s z)[z, z] dt (Taylor, 2nd order)
//!                                    = 2 zᵀ ∫₀¹ Dh(t s z) z dt + λ‖z‖² (mean value, 1st order),
//! and G is bounded above on the ray box by both forms, the integrals split at 0 = t_0 < … < t_K = 1
//! and each piece enclosed by one evaluation of the model's closed loop in [`Jet2`] (base points
//! [t_k, t_{k+1}] [s_a, s_b] Z, directions Z). A leaf is *decreasing* when min of the two bounds is
//! ≤ −μ < 0: then V̇ + λV ≤ s (2‖z‖‖h(0)‖ − μ s) ≤ 0 once ‖y‖ ≥ 2 ‖z‖² ‖h(0)‖ / μ. It is *outside*
//! when s_a² min ‖z‖² > c.
//!
//! What it is meant to fix in [`super::region`]: A is enclosed at a point (rounding only), so the
//! interval dependency problem of the controller's formulas only inflates the second-order remainder;
//! and the test is a scalar inequality along the directions Z of the box, not a negative definiteness
//! of a matrix enclosure for every direction. The cube method's boxes all touch 0 in 12 dimensions;
//! ray boxes are away from 0 in z by construction (|z_d| = 1), so their directions are narrow.
//!
//! Measured (docs/certificates.md, "the ray test"): along one thin direction the test closes up to
//! V ≈ 40–116 (the sampled level is 158), but on face boxes with all 11 free sides wide the remainder's
//! enclosure loses the cancellations of zᵀD²h[z, z] and beats the slow mode's margin, so the search
//! does not close in 12 dimensions within any budget tried. Experimental: not used by `certify`.
//!
//! The Taylor form needs h ∈ C² along each segment [0, y]: [`Jet2`] voids an evaluation at any
//! undecided kink (saturation, abs, min/max) or sqrt reaching 0, and the pieces of one segment
//! overlap, so one branch of the code runs along it (see [`model::interval::Jet2`]).

use inari::Interval;
use model::chart::IntervalMatrix;
use model::interval::{Events, Jet2, interval, point};
use nalgebra::SVector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::whitened::{CastLoop, Whitened};

/// The index of the radius s among the split dimensions.
pub const S_DIM: usize = 12;

/// What a ray leaf satisfies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RayVerdict {
    /// s_a² min ‖z‖² > c.
    Outside,
    /// min(first-order, second-order bound of G) ≤ −μ < 0 on the ray box.
    Decreasing,
}

/// One leaf of the ray partition.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RayLeaf {
    /// The face: 2 d + 1 for z_d = +1, 2 d for z_d = −1.
    pub face: u8,
    /// The halvings from the face root, root first (2 k + upper half; k = 12 is s).
    pub path: Vec<u8>,
    /// What was proved on it.
    pub verdict: RayVerdict,
}

/// The ray box (Z, [s_a, s_b]) of a face and a path in the root Z_f × [0, R].
pub fn ray_box(root_s: f64, face: u8, path: &[u8]) -> ([Interval; 12], Interval) {
    let d = (face / 2) as usize;
    let sign = if face % 2 == 1 { 1.0 } else { -1.0 };
    let mut lo = [-1.0; 13];
    let mut hi = [1.0; 13];
    lo[d] = sign;
    hi[d] = sign;
    lo[S_DIM] = 0.0;
    hi[S_DIM] = root_s;
    for &step in path {
        let (k, upper) = ((step / 2) as usize, step % 2 == 1);
        let m = 0.5 * (lo[k] + hi[k]);
        if upper { lo[k] = m } else { hi[k] = m }
    }
    let z = std::array::from_fn(|i| interval(lo[i], hi[i]).expect("lo ≤ hi by construction"));
    let s = interval(lo[S_DIM], hi[S_DIM]).expect("lo ≤ hi by construction");
    (z, s)
}

/// The closed loop in the second-order jet scalar, whitened.
pub struct JetLoop(CastLoop<Jet2>);

impl JetLoop {
    /// The whitened loop `w` in [`Jet2`].
    pub fn new(w: &Whitened<'_>) -> Self {
        JetLoop(CastLoop::new(w))
    }

    /// Enclosures of h(ξ), Dh(ξ)u and ½D²h(ξ)[u, u] for every ξ ∈ `base`, u ∈ `dir`.
    pub fn jet(&self, base: &[Interval; 12], dir: &[Interval; 12]) -> Result<[Jet2; 12], Events> {
        self.0
            .h(&SVector::from_fn(|i, _| Jet2::seed(base[i], dir[i])))
    }
}

/// An upper bound of zᵀ S z over the box Z: the minimum of the centred form
/// mᵀSm + 2 (Sm)ᵀ(z − m) + (z − m)ᵀS(z − m), the natural interval evaluation and −μ₀ min ‖z‖²
/// (S ≼ −μ₀ I proved once, [`HoverForm::mu0`]).
pub fn quadratic_upper(hf: &HoverForm, z: &[Interval; 12]) -> f64 {
    let s = &hf.s;
    let m: [Interval; 12] = std::array::from_fn(|i| point(z[i].mid()));
    let e: [Interval; 12] = std::array::from_fn(|i| z[i] - m[i]);
    let form = |a: &[Interval; 12], b: &[Interval; 12], same: bool| {
        let mut acc = point(0.0);
        for i in 0..12 {
            for j in 0..12 {
                acc += if same && i == j {
                    s[i][i] * a[i].sqr()
                } else {
                    s[i][j] * a[i] * b[j]
                };
            }
        }
        acc
    };
    let centred = form(&m, &m, true) + point(2.0) * form(&m, &e, false) + form(&e, &e, true);
    let norm_sq = z.iter().fold(point(0.0), |acc, v| acc + v.sqr());
    // −μ₀ min‖z‖² bounds zᵀSz only where S ≼ −μ₀ I was proved: μ₀ > 0 (0 means "not proved", and
    // would otherwise claim zᵀSz ≤ 0 for an S that is not negative semidefinite).
    let blind = if hf.mu0 > 0.0 {
        (-point(hf.mu0) * point(norm_sq.inf())).sup()
    } else {
        f64::INFINITY
    };
    centred.sup().min(form(z, z, true).sup()).min(blind)
}

/// The weights w_k = ∫_{t_k}^{t_{k+1}} (1 − t) dt, enclosed.
fn taylor_weight(t0: f64, t1: f64) -> Interval {
    let (a, b) = (point(t0), point(t1));
    (b - a) - (b.sqr() - a.sqr()) / point(2.0)
}

/// μ > 0 with G ≤ −μ on the ray box (Z, s), if the two bounds prove it.
pub fn ray_margin(
    jl: &JetLoop,
    hf: &HoverForm,
    lambda: f64,
    z: &[Interval; 12],
    s: Interval,
    t_splits: &[f64],
) -> Option<f64> {
    let mut first = [point(0.0); 12];
    let mut second = [point(0.0); 12];
    for k in 0..t_splits.len().saturating_sub(1) {
        let tau = interval(t_splits[k], t_splits[k + 1])? * s;
        let base: [Interval; 12] = std::array::from_fn(|i| tau * z[i]);
        let j = jl.jet(&base, z).ok()?;
        let dt = point(t_splits[k + 1]) - point(t_splits[k]);
        let w = point(2.0) * taylor_weight(t_splits[k], t_splits[k + 1]);
        for i in 0..12 {
            first[i] += dt * j[i].d1;
            second[i] += w * j[i].d2;
        }
    }
    let dot = |v: &[Interval; 12]| (0..12).fold(point(0.0), |acc, i| acc + z[i] * v[i]);
    let norm_sq = z.iter().fold(point(0.0), |acc, v| acc + v.sqr());
    let bound1 = (point(2.0) * dot(&first) + point(lambda) * norm_sq).sup();
    let bound2 = quadratic_upper(hf, z) + (point(2.0) * s * dot(&second)).sup();
    let g = bound1.min(bound2);
    (g < 0.0).then_some(-g)
}

/// S = A + Aᵀ + λI for the enclosure A of Dh(0), and μ₀ > 0 with S ≼ −μ₀ I (0 if not proved).
#[derive(Clone, Debug)]
pub struct HoverForm {
    /// S.
    pub s: IntervalMatrix,
    /// μ₀ (> 0 when proved; 0 when not, and then [`quadratic_upper`] does not use it).
    pub mu0: f64,
}

impl HoverForm {
    /// S with μ₀ proved by [`super::imat::negative_definite_margin`] (0 if it proves none).
    pub fn new(s: IntervalMatrix) -> Self {
        let mu0 = super::imat::negative_definite_margin(&s).unwrap_or(0.0);
        HoverForm { s, mu0 }
    }
}

/// [`HoverForm`] of the whitened loop.
pub fn hover_form(w: &Whitened<'_>, lambda: f64) -> Option<HoverForm> {
    let a = w.dh_enclosure(&[point(0.0); 12]).ok()?;
    let s: IntervalMatrix = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let v = a[i][j] + a[j][i];
            if i == j { v + point(lambda) } else { v }
        })
    });
    Some(HoverForm::new(s))
}

/// Options of the ray search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RayOptions {
    /// Weight of the radius s against the z-coordinates in the split rule.
    pub s_weight: f64,
}

impl Default for RayOptions {
    fn default() -> Self {
        RayOptions { s_weight: 1.0 }
    }
}

enum Examined {
    Outside,
    Decreasing(f64),
    Split(usize),
}

fn split_side(face: u8, z: &[Interval; 12], s: Interval, root_s: f64, s_weight: f64) -> usize {
    let d = (face / 2) as usize;
    let mut best = S_DIM;
    let mut best_w = s.wid() / root_s * s_weight;
    for (k, zk) in z.iter().enumerate() {
        if k != d && zk.wid() / 2.0 > best_w {
            best = k;
            best_w = zk.wid() / 2.0;
        }
    }
    best
}

/// A ray partition of {‖y‖² ≤ c} proving V̇ ≤ −λV on {ρ² ≤ V ≤ c}.
#[derive(Clone, Debug)]
pub struct RayRegion {
    /// c.
    pub c: f64,
    /// R ≥ √c.
    pub root_s: f64,
    /// The leaves, sorted by (face, path).
    pub leaves: Vec<RayLeaf>,
    /// ρ.
    pub inner_radius: f64,
    /// Boxes examined.
    pub boxes_examined: usize,
}

/// Everything the ray search needs.
pub struct RaySetup<'a> {
    /// The whitened loop.
    pub w: &'a Whitened<'a>,
    /// It in jets.
    pub jl: JetLoop,
    /// S = A + Aᵀ + λI.
    pub hf: HoverForm,
    /// ‖h(0)‖ bounded above.
    pub h0: f64,
}

impl<'a> RaySetup<'a> {
    /// The setup of the whitened loop `w` with decay rate `lambda` (`None` if S or ‖h(0)‖ cannot be
    /// enclosed).
    pub fn new(w: &'a Whitened<'a>, lambda: f64) -> Option<Self> {
        Some(RaySetup {
            w,
            jl: JetLoop::new(w),
            hf: hover_form(w, lambda)?,
            h0: super::region::residual_norm(w)?,
        })
    }
}

/// The ray partition at level c, or `None` if the capped search does not close (breadth first,
/// each generation in parallel, deterministic).
pub fn certify_rays(
    rs: &RaySetup<'_>,
    c: f64,
    opts: &super::region::RegionOptions,
    ray: &RayOptions,
    progress: &dyn Fn(usize),
) -> Option<RayRegion> {
    let root_s = point(c).sqrt().sup();
    let mut generation: Vec<(u8, Vec<u8>)> = (0..24u8).map(|f| (f, Vec::new())).collect();
    let mut leaves = Vec::new();
    let mut examined = 0usize;
    let mut inner = 0.0f64;
    while !generation.is_empty() {
        if examined + generation.len() > opts.max_boxes {
            return None;
        }
        let outcomes: Vec<Examined> = generation
            .par_iter()
            .map(|(f, path)| {
                let (z, s) = ray_box(root_s, *f, path);
                let min_sq = z.iter().fold(point(0.0), |a, v| a + v.sqr()).inf();
                if (s.sqr() * point(min_sq)).inf() > c {
                    return Examined::Outside;
                }
                match ray_margin(&rs.jl, &rs.hf, opts.lambda, &z, s, &opts.t_splits) {
                    Some(mu) => Examined::Decreasing(mu),
                    None => Examined::Split(split_side(*f, &z, s, root_s, ray.s_weight)),
                }
            })
            .collect();
        examined += generation.len();
        progress(examined);
        let mut next = Vec::new();
        for ((face, path), outcome) in generation.into_iter().zip(outcomes) {
            match outcome {
                Examined::Outside => leaves.push(RayLeaf {
                    face,
                    path,
                    verdict: RayVerdict::Outside,
                }),
                Examined::Decreasing(mu) => {
                    let (z, _) = ray_box(root_s, face, &path);
                    let zsq = z.iter().fold(point(0.0), |a, v| a + v.sqr());
                    // Twice the radius the margin gives: slack for the checker's own ‖h(0)‖.
                    inner = inner.max((point(4.0) * zsq * point(rs.h0) / point(mu)).sup());
                    leaves.push(RayLeaf {
                        face,
                        path,
                        verdict: RayVerdict::Decreasing,
                    });
                }
                Examined::Split(k) => {
                    if path.len() >= opts.max_depth {
                        return None;
                    }
                    for side in [0u8, 1] {
                        let mut child = path.clone();
                        child.push(k as u8 * 2 + side);
                        next.push((face, child));
                    }
                }
            }
        }
        generation = next;
    }
    leaves.sort_by(|a, b| (a.face, &a.path).cmp(&(b.face, &b.path)));
    Some(RayRegion {
        c,
        root_s,
        leaves,
        inner_radius: inner,
        boxes_examined: examined,
    })
}

/// The largest level (bracketing ×4 from `c0`, then bisection on log c) whose ray search closes.
pub fn largest_ray_level(
    rs: &RaySetup<'_>,
    c0: f64,
    opts: &super::region::RegionOptions,
    ray: &RayOptions,
    progress: &dyn Fn(usize),
) -> Option<RayRegion> {
    super::region::largest_closing_level(c0, opts.bisection_steps, |c| {
        certify_rays(rs, c, opts, ray, progress)
    })
}

#[cfg(test)]
mod tests;
