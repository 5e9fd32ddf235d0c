//! Sec. 8.2, (6.15)–(6.17), Prop 6.1: does the thesis's own V decrease near hover for some
//! admissible (c1, c2) and weight κ (V = V1 + κV2)?
//!
//! To second order V = ½xᵀP_V x and V̇ = ½xᵀ(AᵀP_V + P_V A)x ([`super::hover_quadratic`]), with
//! P_V affine in y = (c1, κ, κc2). "V decreases near hover" holds if P_V ≻ 0 and
//! AᵀP_V + P_V A ≺ 0 (an LMI in y); it fails for a given y as soon as AᵀP_V + P_V A has a positive
//! direction u (then V̇(εu) > 0 for small ε). The LMI is solved by maximising the concave
//! t(y) = min(λ_min(P_V), λ_min(−(AᵀP_V + P_V A))) over the admissible polytope
//! (c1 ∈ [0, c1^max] of (6.8), c2 ∈ [c2^min, c2^max] of (6.9)–(6.10), κ ∈ [κ_lo, κ_hi]).
//! clarabel's PSD cone needs its `sdp` feature (BLAS/LAPACK), which the workspace does not
//! build, so the 3-variable concave maximisation is done by a zooming grid — any local maximum
//! of a concave function is global — and either verdict is then certified independently:
//! * feasible: interval Cholesky of P_V and of −(AᵀP_V + P_V A) for every A in the enclosure;
//! * infeasible: a Farkas certificate — unit directions u_i and weights w_i ≥ 0 with
//!   Σ w_i u_iᵀ M_i(y) u_i < 0 at every vertex of the admissible polytope (M_i = P_V or
//!   −(AᵀP_V + P_V A), affine in y, so the vertex bound covers the whole polytope), evaluated in
//!   interval arithmetic. Z = Σ w_i u_i u_iᵀ ⪰ 0 by construction, so no y makes both matrices
//!   PSD; with only V̇-directions, every admissible y has some listed u_i with V̇(εu_i) > 0.

use inari::Interval;
use model::linearization::linearize;
use model::{Allocation, Gains, HoverController, HoverDirection, Platform, Reference};
use nalgebra::{SVector, Vector3};
use serde::Serialize;

use super::admissible::AdmissibleEnclosure;
use super::equilibrium::{EquilibriumBox, enclose_equilibrium, krawczyk};
use super::hover_quadratic::{
    M12, lyapunov_form, p_of, piece_hessians, piece_hessians_over_box, rigorous_piece_hessians,
};
use super::ilinalg::{IMat, prove_pd};
use super::scalar::{ball, point};
use crate::params::AnalysisParams;
use crate::plant::PlantConstants;
use crate::quantities::{Analysis, W2Variant};

/// Relative radius put around each f64 entry of A and of the Hessians when a rigorous enclosure is
/// unavailable (the fallback: the verdict's `enclosure` then says PENDING).
pub const PENDING_RELATIVE_RADIUS: f64 = 1e-9;

/// The κ range searched (the Sec. 8.2 tuning range of `crate::tuning`).
pub const KAPPA_RANGE: (f64, f64) = (1e-4, 1e4);

/// The admissible set of y searched.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AdmissibleBox {
    pub c1: (f64, f64),
    pub c2: (f64, f64),
    pub kappa: (f64, f64),
    /// Where the c2 range comes from ("(6.9)-(6.10) printed W2", or the M21 bound when empty).
    pub c2_source: &'static str,
}

/// A certified feasible point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FeasiblePoint {
    pub c1: f64,
    pub c2: f64,
    pub kappa: f64,
    /// f64 λ_min(P_V) and λ_max(AᵀP_V + P_V A) at the point (information).
    pub lambda_min_p: f64,
    pub lambda_max_vdot_form: f64,
    /// Smallest certified Cholesky pivot lower bounds (both > 0).
    pub p_pivot: f64,
    pub vdot_pivot: f64,
}

/// One term of the Farkas certificate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Direction {
    pub weight: f64,
    /// "P_V" or "-(A'P+PA)".
    pub matrix: &'static str,
    pub u: Vec<f64>,
}

/// The certificate that no admissible y works.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Infeasibility {
    pub directions: Vec<Direction>,
    /// Certified upper bound of Σ w_i u_iᵀM_i(y)u_i over the admissible polytope (< 0).
    pub certified_sup: f64,
    /// The best t(y) the search found (≤ 0) and where.
    pub best_margin: f64,
    pub best: (f64, f64, f64),
}

/// The answer for one admissible set.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum LmiVerdict {
    Feasible(FeasiblePoint),
    Infeasible(Infeasibility),
    /// Neither certified (e.g. the margin is within rounding of 0).
    Inconclusive {
        best: (f64, f64, f64),
        best_margin: f64,
        why: String,
    },
}

impl LmiVerdict {
    pub fn is_feasible(&self) -> bool {
        matches!(self, LmiVerdict::Feasible(_))
    }
    pub fn is_infeasible(&self) -> bool {
        matches!(self, LmiVerdict::Infeasible(_))
    }
}

/// Part 5 of issue 14.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThesisVVerdict {
    /// κ free in [`KAPPA_RANGE`] (Sec. 8.2 weight).
    pub free_kappa: LmiVerdict,
    /// κ = 1 (the thesis's V).
    pub kappa_one: LmiVerdict,
    pub admissible: AdmissibleBox,
    /// max Re λ(A) (A Hurwitz means the equilibrium is LES whatever V does).
    pub spectral_abscissa: f64,
    /// How A and the Hessians were enclosed.
    pub enclosure: String,
    /// The proved box around the exact equilibrium that A and the Hessians are enclosed over
    /// (`None`: the Krawczyk test or an evaluation over the box failed, and the enclosures are
    /// those at the chart point x = 0, which is not the exact equilibrium).
    pub equilibrium: Option<EquilibriumEvidence>,
    /// The negative controls, run on the same enclosures (`None` without an equilibrium box).
    pub controls: Option<NegativeControls>,
    /// (6.8)–(6.10) enclosed in interval arithmetic (`None`: not decided, e.g. the printed c2
    /// interval is empty). With an equilibrium box, the κ = 1 Farkas certificate is computed on
    /// its outer box ([`AdmissibleEnclosure::outer`], which contains the exact admissible set).
    pub admissible_enclosure: Option<AdmissibleEnclosure>,
    /// The κ-free witness lies in the open admissible set for every value the enclosures allow
    /// (`None`: no witness or no enclosure).
    pub witness_admissible: Option<bool>,
    /// The box the κ = 1 verdict was decided on.
    pub kappa_one_box: AdmissibleBox,
}

/// What the enclosures at the exact equilibrium rest on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EquilibriumEvidence {
    /// The Krawczyk box X ∋ x* (unique zero of the chart field in X).
    pub krawczyk: EquilibriumBox,
    /// The coordinates of A, the Hessians and the LMI.
    pub chart: &'static str,
    /// Largest width of an entry of the enclosure of A = Df over X.
    pub a_width: f64,
    /// Largest width of an entry of the four Hessian enclosures over X.
    pub h_width: f64,
    /// sup over X of |∂q_k/∂x_i| over the four pieces q_k of V: the size of V's linear part at
    /// x* (V's minimiser and x* differ by rounding; see [`thesis_v_near_hover`]).
    pub piece_gradient_bound: f64,
}

/// Deliberately wrong variants the same tests must reject (computed at run time).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct NegativeControls {
    /// The Krawczyk test on the same centre with δ/1000 fails.
    pub small_box_rejected: bool,
    /// The Krawczyk test on the box of radius δ moved by 3δ (which cannot hold x*) fails.
    pub moved_box_rejected: bool,
    /// The κ-free witness (c1, c2) with κ = 1 (outside the feasible set: the κ = 1 slice is
    /// refuted) fails the interval Cholesky (`None`: no κ-free witness to perturb).
    pub witness_at_kappa_one_rejected: Option<bool>,
    /// The κ = 1 Farkas certificate on the box widened to κ ∈ [1, κ_witness] (which holds a
    /// feasible point) has sup ≥ 0 (`None`: no κ = 1 certificate or no witness).
    pub farkas_widened_rejected: Option<bool>,
}

impl NegativeControls {
    /// Every control that applies was rejected.
    pub fn all_rejected(&self) -> bool {
        self.small_box_rejected
            && self.moved_box_rejected
            && self.witness_at_kappa_one_rejected != Some(false)
            && self.farkas_widened_rejected != Some(false)
    }
}

/// What the LMI needs: the Hessians of the four pieces of V and A, as f64 and as enclosures.
pub struct HoverLmi {
    pub h: [M12; 4],
    pub a: M12,
    pub h_enc: [IMat; 4],
    pub a_enc: IMat,
}

/// The fallback enclosure: an f64 matrix entrywise with relative radius
/// [`PENDING_RELATIVE_RADIUS`] of its largest entry (not rigorous; used only when the interval
/// evaluations are voided, and then said so).
pub fn enclose_pending(m: &M12) -> IMat {
    let r = PENDING_RELATIVE_RADIUS * (m.amax() + f64::MIN_POSITIVE);
    IMat::from_fn(12, |i, j| ball(m[(i, j)], r))
}

impl HoverLmi {
    /// From the closed loop at hover of `controller`, with the pending enclosure.
    pub fn new(controller: &HoverController<f64>) -> (Self, f64) {
        let reference = Reference::hover_at(Vector3::zeros());
        let l = linearize(controller, &reference);
        let h = piece_hessians(controller, &reference, &l.equilibrium_attitude);
        let h_enc = [0, 1, 2, 3].map(|k| enclose_pending(&h[k]));
        let lmi = HoverLmi {
            h,
            a: l.jacobian,
            h_enc,
            a_enc: enclose_pending(&l.jacobian),
        };
        (lmi, l.spectral_abscissa())
    }

    /// Swaps in a rigorous enclosure of A (same state order (e_p, v, ξ, ω), exponential chart).
    /// For i14a's `model::chart::ChartLoop::jacobian_at_hover()` (Cayley chart η): convert by the
    /// similarity A_ξ = T A_η T⁻¹, T = diag(I, I, (dξ/dη)(0) I, I), in interval arithmetic, before
    /// passing it here. Returns `None` if the enclosure does not contain the f64 Jacobian (a
    /// mismatch of charts or orders, which must not certify anything).
    pub fn with_jacobian_enclosure(mut self, a_enc: IMat) -> Option<Self> {
        let contains = (0..12).all(|i| (0..12).all(|j| a_enc.at(i, j).contains(self.a[(i, j)])));
        (a_enc.n == 12 && contains).then(|| {
            self.a_enc = a_enc;
            self
        })
    }

    /// The same f64 matrices in the Cayley chart of `model::chart` (x_η = S x_ξ to first order,
    /// S = diag(I, I, ½I, I)): A_η = S A_ξ S⁻¹, H_η = S⁻¹ H_ξ S⁻¹ (congruence; exact at a critical
    /// point, and these f64 matrices only steer the search: the verdicts rest on the enclosures).
    /// The pending enclosures are rebuilt around the mapped matrices.
    pub fn in_cayley_chart(self) -> Self {
        let s = |i: usize| if (6..9).contains(&i) { 0.5 } else { 1.0 };
        let a = M12::from_fn(|i, j| self.a[(i, j)] * s(i) / s(j));
        let h = self
            .h
            .map(|m| M12::from_fn(|i, j| m[(i, j)] / (s(i) * s(j))));
        HoverLmi {
            h_enc: [0, 1, 2, 3].map(|k| enclose_pending(&h[k])),
            a_enc: enclose_pending(&a),
            h,
            a,
        }
    }

    /// Swaps in enclosures of A and of the four Hessians over a box (the Krawczyk box of the exact
    /// equilibrium). Returns `None` unless each agrees with its f64 counterpart at x = 0 (same chart)
    /// to 1e-9 relative: the box is ≲ 1e-12 wide, so a larger gap is a wrong chart, order or
    /// derivation, which must not certify.
    pub fn with_box_enclosures(mut self, a_enc: IMat, h_enc: [IMat; 4]) -> Option<Self> {
        let near = |e: &IMat, m: &M12| {
            e.n == 12
                && (0..12).all(|i| {
                    (0..12).all(|j| {
                        let (e, h) = (e.at(i, j), m[(i, j)]);
                        let tol = 1e-9 * (1.0 + h.abs());
                        !e.is_empty() && e.inf() - tol <= h && h <= e.sup() + tol
                    })
                })
        };
        let ok = near(&a_enc, &self.a) && (0..4).all(|k| near(&h_enc[k], &self.h[k]));
        ok.then(|| {
            self.a_enc = a_enc;
            self.h_enc = h_enc;
            self
        })
    }

    /// Swaps in rigorous enclosures of the four Hessians ([`rigorous_piece_hessians`]). Returns
    /// `None` unless each agrees with the f64 hyper-dual Hessian (an independent computation through
    /// exp_so3, Ψ and e_R) to 1e-9 relative — a wrong derivation, order or chart must not certify.
    pub fn with_hessian_enclosures(mut self, h_enc: [IMat; 4]) -> Option<Self> {
        let agrees = (0..4).all(|k| {
            h_enc[k].n == 12
                && (0..12).all(|i| {
                    (0..12).all(|j| {
                        let (e, h) = (h_enc[k].at(i, j), self.h[k][(i, j)]);
                        let tol = 1e-9 * (1.0 + h.abs());
                        e.inf() - tol <= h && h <= e.sup() + tol
                    })
                })
        });
        agrees.then(|| {
            self.h_enc = h_enc;
            self
        })
    }

    /// t(y) = min(λ_min(P_V), λ_min(−(AᵀP_V + P_V A))) in f64, and the two matrices.
    fn margin(&self, y: [f64; 3]) -> (f64, M12, M12) {
        let p = p_of(&self.h, y);
        let n = -lyapunov_form(&self.a, &p);
        let lp = p.symmetric_eigen().eigenvalues.min();
        let ln = n.symmetric_eigen().eigenvalues.min();
        (lp.min(ln), p, n)
    }

    fn p_enc(&self, y: [Interval; 3]) -> IMat {
        let [h0, h1, h2, h3] = &self.h_enc;
        h0.add(&h1.scale(y[0]))
            .add(&h2.scale(y[1]))
            .add(&h3.scale(y[2]))
    }

    fn vdot_enc(&self, p: &IMat) -> IMat {
        let l = self.a_enc.transpose().mul(p).add(&p.mul(&self.a_enc));
        l.scale(point(-1.0))
    }
}

fn y_of(c1: f64, c2: f64, kappa: f64) -> [f64; 3] {
    [c1, kappa, kappa * c2]
}

/// Zooming grid maximisation of t over (c1, c2, log κ) in the box.
fn search(lmi: &HoverLmi, b: &AdmissibleBox) -> ((f64, f64, f64), f64) {
    let (lk0, lk1) = (b.kappa.0.ln(), b.kappa.1.ln());
    let mut lo = [b.c1.0, b.c2.0, lk0];
    let mut hi = [b.c1.1, b.c2.1, lk1];
    let n = 9usize;
    let mut best = ((lo[0], lo[1], lo[2]), f64::NEG_INFINITY);
    for _round in 0..8 {
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let f = |d: usize, t: usize| {
                        if n == 1 || hi[d] == lo[d] {
                            lo[d]
                        } else {
                            lo[d] + (hi[d] - lo[d]) * t as f64 / (n - 1) as f64
                        }
                    };
                    let (c1, c2, lk) = (f(0, i), f(1, j), f(2, k));
                    let t = lmi.margin(y_of(c1, c2, lk.exp())).0;
                    if t > best.1 {
                        best = ((c1, c2, lk), t);
                    }
                }
            }
        }
        let full = [(b.c1.0, b.c1.1), (b.c2.0, b.c2.1), (lk0, lk1)];
        let centre = [best.0.0, best.0.1, best.0.2];
        for d in 0..3 {
            let w = (hi[d] - lo[d]) / (n - 1) as f64 * 2.0;
            lo[d] = (centre[d] - w).max(full[d].0);
            hi[d] = (centre[d] + w).min(full[d].1);
        }
    }
    let ((c1, c2, lk), t) = best;
    ((c1, c2, lk.exp()), t)
}

/// Certifies P_V ≻ 0 and AᵀP_V + P_V A ≺ 0 at (c1, c2, κ) for every matrix in the enclosures.
pub fn certify_point(lmi: &HoverLmi, c1: f64, c2: f64, kappa: f64) -> Option<FeasiblePoint> {
    let y = [point(c1), point(kappa), point(kappa) * point(c2)];
    let p = lmi.p_enc(y);
    let n = lmi.vdot_enc(&p);
    let (pp, pn) = (prove_pd(&p), prove_pd(&n));
    let (_, pf, nf) = lmi.margin(y_of(c1, c2, kappa));
    (pp.proved && pn.proved).then(|| FeasiblePoint {
        c1,
        c2,
        kappa,
        lambda_min_p: pf.symmetric_eigen().eigenvalues.min(),
        lambda_max_vdot_form: -nf.symmetric_eigen().eigenvalues.min(),
        p_pivot: pp.min_pivot_lower,
        vdot_pivot: pn.min_pivot_lower,
    })
}

fn vertices(b: &AdmissibleBox) -> Vec<[Interval; 3]> {
    let mut out = Vec::new();
    for &c1 in &[b.c1.0, b.c1.1] {
        for &c2 in &[b.c2.0, b.c2.1] {
            for &k in &[b.kappa.0, b.kappa.1] {
                out.push([point(c1), point(k), point(k) * point(c2)]);
            }
        }
    }
    out
}

/// The certified sup over the polytope of Σ w_i u_iᵀ M_i(y) u_i (max over its vertices: the
/// sum is affine in y and the polytope {c1 ∈ I1, κ ∈ Iκ, κc2 ∈ κ I2} is the hull of the 8).
pub fn farkas_sup(lmi: &HoverLmi, b: &AdmissibleBox, dirs: &[Direction]) -> f64 {
    let mut sup = f64::NEG_INFINITY;
    for y in vertices(b) {
        let p = lmi.p_enc(y);
        let n = lmi.vdot_enc(&p);
        let mut s = point(0.0);
        for d in dirs {
            if d.weight.is_nan() || d.weight < 0.0 || d.u.len() != 12 {
                return f64::INFINITY;
            }
            let m = if d.matrix == "P_V" { &p } else { &n };
            let mut q = point(0.0);
            for i in 0..12 {
                for j in 0..12 {
                    q += point(d.u[i]) * m.at(i, j) * point(d.u[j]);
                }
            }
            s += point(d.weight) * q;
        }
        if s.is_empty() {
            return f64::INFINITY;
        }
        sup = sup.max(s.sup());
    }
    sup
}

/// Candidate directions: the two lowest eigenvectors of −(AᵀP + PA) and the lowest of P at the
/// best point and on a grid of the box.
fn candidates(lmi: &HoverLmi, b: &AdmissibleBox, best: (f64, f64, f64)) -> Vec<Direction> {
    let mut ys = vec![best];
    let ks = 7;
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..ks {
                let t = |lo: f64, hi: f64, s: usize, n: usize| {
                    lo + (hi - lo) * s as f64 / (n - 1) as f64
                };
                let lk = t(b.kappa.0.ln(), b.kappa.1.ln(), k, ks);
                ys.push((t(b.c1.0, b.c1.1, i, 3), t(b.c2.0, b.c2.1, j, 3), lk.exp()));
            }
        }
    }
    let mut out = Vec::new();
    for (c1, c2, k) in ys {
        let (_, p, n) = lmi.margin(y_of(c1, c2, k));
        for (m, name, count) in [(&n, "-(A'P+PA)", 2usize), (&p, "P_V", 1)] {
            let e = m.symmetric_eigen();
            let mut idx: Vec<usize> = (0..12).collect();
            idx.sort_by(|&a, &b| e.eigenvalues[a].total_cmp(&e.eigenvalues[b]));
            for &i in idx.iter().take(count) {
                out.push(Direction {
                    weight: 0.0,
                    matrix: name,
                    u: e.eigenvectors.column(i).iter().copied().collect(),
                });
            }
        }
    }
    out
}

/// Weights on the simplex minimising max over vertices (exponentiated subgradient, averaged).
fn farkas_weights(lmi: &HoverLmi, b: &AdmissibleBox, dirs: &mut [Direction]) {
    let verts = vertices(b);
    // g[i][v] = u_iᵀ M_i(y_v) u_i in f64 (midpoints; the certificate is re-checked in intervals).
    let g: Vec<Vec<f64>> = dirs
        .iter()
        .map(|d| {
            verts
                .iter()
                .map(|y| {
                    let (_, p, n) = lmi.margin([y[0].mid(), y[1].mid(), y[2].mid()]);
                    let m = if d.matrix == "P_V" { p } else { n };
                    let u = SVector::<f64, 12>::from_column_slice(&d.u);
                    (u.transpose() * m * u)[0]
                })
                .collect()
        })
        .collect();
    let scale = g
        .iter()
        .flatten()
        .fold(0.0f64, |a, x| a.max(x.abs()))
        .max(1e-300);
    let k = dirs.len();
    let mut w = vec![1.0 / k as f64; k];
    let mut avg = vec![0.0; k];
    let iters = 4000;
    for it in 0..iters {
        let (vstar, _) = (0..verts.len())
            .map(|v| (v, (0..k).map(|i| w[i] * g[i][v]).sum::<f64>()))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        let eta = 2.0 / ((it + 1) as f64).sqrt();
        for i in 0..k {
            w[i] *= (-eta * g[i][vstar] / scale).exp();
        }
        let s: f64 = w.iter().sum();
        w.iter_mut().for_each(|x| *x /= s);
        if it >= iters / 2 {
            avg.iter_mut().zip(&w).for_each(|(a, x)| *a += x);
        }
    }
    let s: f64 = avg.iter().sum();
    for (d, a) in dirs.iter_mut().zip(avg) {
        d.weight = a / s;
    }
}

/// Relative inset of the open intervals for the feasibility search.
pub const INTERIOR_INSET: f64 = 1e-3;

fn interior(b: &AdmissibleBox) -> AdmissibleBox {
    let inset = |(lo, hi): (f64, f64)| {
        let w = (hi - lo) * INTERIOR_INSET;
        (lo + w, hi - w)
    };
    AdmissibleBox {
        c1: inset(b.c1),
        c2: inset(b.c2),
        ..*b
    }
}

/// Decides the LMI on one admissible box and certifies the answer.
pub fn decide(lmi: &HoverLmi, b: &AdmissibleBox) -> LmiVerdict {
    // The intervals (6.8)–(6.10) are open: a feasible point is sought strictly inside them;
    // infeasibility is certified on the closed box (a stronger statement).
    let (best, t) = search(lmi, &interior(b));
    if t > 0.0
        && let Some(f) = certify_point(lmi, best.0, best.1, best.2)
    {
        return LmiVerdict::Feasible(f);
    }
    let mut dirs = candidates(lmi, b, best);
    farkas_weights(lmi, b, &mut dirs);
    dirs.retain(|d| d.weight > 1e-12);
    let sup = farkas_sup(lmi, b, &dirs);
    if sup < 0.0 {
        return LmiVerdict::Infeasible(Infeasibility {
            directions: dirs,
            certified_sup: sup,
            best_margin: t,
            best,
        });
    }
    LmiVerdict::Inconclusive {
        best,
        best_margin: t,
        why: format!(
            "search margin {t:.3e}: the feasible point did not certify, and the Farkas certificate's sup is {sup:.3e} (not < 0)"
        ),
    }
}

/// The admissible box of (6.8)–(6.10) for the analysis (printed W2, the thesis's intervals).
pub fn admissible_box(an: &Analysis, kappa: (f64, f64)) -> AdmissibleBox {
    let c1 = an.c1_interval().map(|i| i.upper).unwrap_or(0.0).max(0.0);
    let (c2, c2_source) = match an.c2_interval(W2Variant::Printed) {
        Ok(i) => ((i.lower, i.upper), "(6.9)-(6.10), printed W2"),
        Err(_) => (
            (0.0, (an.plant.j_min * an.gains.kr).sqrt()),
            "(6.9)-(6.10) empty: c2 in [0, sqrt(lmin(J) kR)] (E.3) instead",
        ),
    };
    AdmissibleBox {
        c1: (0.0, c1),
        c2,
        kappa,
        c2_source,
    }
}

/// Part 5: the verdict for `platform` under `gains`, with the c1/c2 intervals of (6.8)–(6.10)
/// for `params`. `None` when the platform is outside the thesis's class (not hoverable) or the
/// plant constants are undefined.
pub fn thesis_v_near_hover(
    platform: &Platform,
    gains: &Gains,
    params: &AnalysisParams,
) -> Option<ThesisVVerdict> {
    let alloc = Allocation::new(platform);
    let hover = HoverDirection::default_for(&alloc)?;
    let controller = HoverController::new(platform, &alloc, &hover, gains);
    let plant = PlantConstants::from_platform(platform).ok()?;
    let an = Analysis::new(plant, *gains, *params);
    let (lmi, abscissa) = HoverLmi::new(&controller);
    let free = admissible_box(&an, KAPPA_RANGE);
    let one = AdmissibleBox {
        kappa: (1.0, 1.0),
        ..free
    };
    // (6.15)–(6.17) at the exact equilibrium: A and the Hessians enclosed over the Krawczyk box of
    // the zero of the chart field (Cayley chart). Fallback, when that fails: at the chart point
    // x = 0 — A from the interval-dual closed loop of `model::chart` when it encloses the f64
    // Jacobian, the Hessians from `rigorous_piece_hessians` when they agree with the hyper-dual
    // ones, else the pending radius — which is not the exact equilibrium (the verdict says so).
    let admissible_enclosure = AdmissibleEnclosure::of(&an);
    if let Some((lmi, eq, chart)) = equilibrium_lmi(&controller) {
        // Both κ-verdicts on the outer box of the enclosed (6.8)–(6.10): a Farkas certificate then
        // covers the exact admissible set; a witness is then checked to be certainly inside it.
        let (free, one) = match &admissible_enclosure {
            Some(e) => {
                let (c1, c2) = e.outer();
                (
                    AdmissibleBox { c1, c2, ..free },
                    AdmissibleBox { c1, c2, ..one },
                )
            }
            None => (free, one),
        };
        let (free_kappa, kappa_one) = (decide(&lmi, &free), decide(&lmi, &one));
        let witness_admissible = match (&free_kappa, &admissible_enclosure) {
            (LmiVerdict::Feasible(f), Some(e)) => Some(e.certainly_contains(f.c1, f.c2)),
            _ => None,
        };
        let controls = negative_controls(&lmi, &chart, &eq, &one, &free_kappa, &kappa_one);
        let enclosure = format!(
            "{AT_EQUILIBRIUM} (δ = {:.1e}, ‖x̃‖∞ = {:.1e}; widths: A ≤ {:.1e}, Hessians ≤ {:.1e})",
            eq.krawczyk.test.radius, eq.krawczyk.centre_offset, eq.a_width, eq.h_width
        );
        return Some(ThesisVVerdict {
            free_kappa,
            kappa_one,
            admissible: free,
            spectral_abscissa: abscissa,
            enclosure,
            equilibrium: Some(eq),
            controls: Some(controls),
            admissible_enclosure,
            witness_admissible,
            kappa_one_box: one,
        });
    }
    let (lmi, enclosure) = match rigorous_jacobian(&controller) {
        Some(a_enc) => match lmi.with_jacobian_enclosure(a_enc) {
            Some(l) => with_rigorous_hessians(l, &controller),
            None => (HoverLmi::new(&controller).0, PENDING_ALL.into()),
        },
        None => (lmi, PENDING_ALL.into()),
    };
    Some(ThesisVVerdict {
        free_kappa: decide(&lmi, &free),
        kappa_one: decide(&lmi, &one),
        admissible: free,
        spectral_abscissa: abscissa,
        enclosure,
        equilibrium: None,
        controls: None,
        admissible_enclosure,
        witness_admissible: None,
        kappa_one_box: one,
    })
}

const AT_EQUILIBRIUM: &str = "at the exact equilibrium x* (the zero of the chart closed loop on the f64 platform data, proved to exist and be unique in the Krawczyk box X = x̃ + [−δ, δ]¹²): A = Df enclosed over X by interval dual numbers over the model's own closed loop (model::chart, Cayley chart η), the Hessians of V's pieces over X by interval Taylor jets (model::interval::Jet2) over the model's own R_d, Ψ, e_R in the same chart — so they contain Df(x*) and Hess V(x*) with no premise R_d(0) = R_eq";

/// The LMI data enclosed over the Krawczyk box of the exact equilibrium, in the Cayley chart.
fn equilibrium_lmi(
    controller: &HoverController<f64>,
) -> Option<(HoverLmi, EquilibriumEvidence, model::chart::ChartLoop)> {
    let reference = Reference::hover_at(Vector3::zeros());
    let chart = model::chart::ChartLoop::new(controller, &reference);
    let eq = enclose_equilibrium(&chart)?;
    if !eq.smooth {
        return None;
    }
    let x = eq.intervals();
    let (_, a) = chart.jacobian_enclosure(&x).ok()?;
    let a_enc = IMat::from_fn(12, |i, j| a[i][j]);
    let hb = piece_hessians_over_box(controller, &reference, &chart.r_eq, &x)?;
    let width = |m: &IMat| m.a.iter().fold(0.0f64, |w, e| w.max(e.wid()));
    let evidence = EquilibriumEvidence {
        chart: "Cayley chart of model::chart: x = (e_p, v, η, ω), R = R_eq cay(η)",
        a_width: width(&a_enc),
        h_width: hb.h.iter().map(width).fold(0.0, f64::max),
        piece_gradient_bound: hb.grad.iter().flatten().fold(0.0f64, |g, e| g.max(e.mag())),
        krawczyk: eq,
    };
    let lmi = HoverLmi::new(controller)
        .0
        .in_cayley_chart()
        .with_box_enclosures(a_enc, hb.h)?;
    Some((lmi, evidence, chart))
}

/// [`NegativeControls`] on the enclosures and the Krawczyk box the verdicts use.
fn negative_controls(
    lmi: &HoverLmi,
    chart: &model::chart::ChartLoop,
    eq: &EquilibriumEvidence,
    one: &AdmissibleBox,
    free_kappa: &LmiVerdict,
    kappa_one: &LmiVerdict,
) -> NegativeControls {
    let k = &eq.krawczyk;
    let centre: [f64; 12] = std::array::from_fn(|i| k.test.centre[i]);
    let r = k.test.radius;
    let mut moved = centre;
    moved[0] += 3.0 * r;
    let witness = match free_kappa {
        LmiVerdict::Feasible(f) => Some(*f),
        _ => None,
    };
    NegativeControls {
        small_box_rejected: !krawczyk(chart, &centre, r * 1e-3, &k.preconditioner).contained,
        moved_box_rejected: !krawczyk(chart, &moved, r, &k.preconditioner).contained,
        witness_at_kappa_one_rejected: witness
            .map(|f| certify_point(lmi, f.c1, f.c2, 1.0).is_none()),
        farkas_widened_rejected: match (kappa_one, witness) {
            (LmiVerdict::Infeasible(c), Some(f)) => {
                let wide = AdmissibleBox {
                    kappa: (1.0, f.kappa),
                    ..*one
                };
                Some(farkas_sup(lmi, &wide, &c.directions) >= 0.0)
            }
            _ => None,
        },
    }
}

const RIGOROUS_A: &str = "A: rigorous (interval dual numbers over the model's own closed loop, model::chart, Cayley chart η mapped to ξ = 2η by the exact similarity diag(I, I, 2I, I)); the Hessians of V's pieces: f64 (hyper-dual) with relative radius 1e-9 (PENDING: their interval evaluation was voided or disagreed with the hyper-dual one)";
const RIGOROUS_ALL: &str = "A: rigorous (interval dual numbers over the model's own closed loop, model::chart, Cayley chart η mapped to ξ = 2η by the exact similarity diag(I, I, 2I, I)); the Hessians of V's pieces: rigorous (second-order expansion Ψ = ½‖z‖² + O(‖z‖⁴), e_R = z + O(‖z‖³), z = Dx + O(‖x‖²), with D from interval dual numbers over the model's own R_d; premises R_d ∈ SO(3), R_d(0) = R_eq";

/// Swaps the rigorous Hessians into `lmi` when they are available and agree with the hyper-dual
/// ones; the enclosure's description names the premises' measured defects.
fn with_rigorous_hessians(lmi: HoverLmi, controller: &HoverController<f64>) -> (HoverLmi, String) {
    let reference = Reference::hover_at(Vector3::zeros());
    let r_eq = linearize(controller, &reference).equilibrium_attitude;
    let Some(enc) = rigorous_piece_hessians(controller, &reference, &r_eq) else {
        return (lmi, RIGOROUS_A.into());
    };
    let text = format!(
        "{RIGOROUS_ALL}, measured defects on the f64 data ≤ {:.1e}, {:.1e})",
        enc.orthogonality_defect, enc.base_point_defect
    );
    let a_enc = lmi.a_enc.clone();
    match lmi.with_hessian_enclosures(enc.h) {
        Some(l) => (l, text),
        None => {
            let (fallback, _) = HoverLmi::new(controller);
            let l = fallback
                .with_jacobian_enclosure(a_enc)
                .expect("the same enclosure was accepted above");
            (l, RIGOROUS_A.into())
        }
    }
}
const PENDING_ALL: &str = "PENDING: f64 Jacobian (dual numbers) and Hessians (hyper-dual) with relative radius 1e-9 (the interval enclosure of model::chart was unavailable or did not contain the f64 Jacobian)";

/// The closed-loop Jacobian at hover enclosed by `model::chart::ChartLoop` (Cayley chart
/// R = R_eq·cay(η), η ≈ ξ/2 to first order) and mapped to the exponential chart ξ of
/// `model::linearization` by A_ξ = T A_η T⁻¹, T = diag(I, I, 2I, I); scaling by 2 is exact in
/// binary, so the enclosure stays rigorous.
fn rigorous_jacobian(controller: &HoverController<f64>) -> Option<IMat> {
    let reference = Reference::hover_at(Vector3::zeros());
    let a_eta = model::chart::ChartLoop::new(controller, &reference)
        .jacobian_at_hover()
        .ok()?;
    let t = |i: usize| if (6..9).contains(&i) { 2.0 } else { 1.0 };
    Some(IMat::from_fn(12, |i, j| a_eta[i][j] * point(t(i) / t(j))))
}

#[cfg(test)]
mod tests;
