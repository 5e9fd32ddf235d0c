//! Static hoverability, thesis Ch. 4: Def. 4.2–4.4, Prop 4.1–4.4, (4.2)–(4.9), (5.2).
//!
//! Every existence question is a linear program decided by `clarabel` (see [`super::lp`]), never by
//! sampling inputs. Two notions of admissible input appear and are kept apart:
//! - 𝒰 in (4.2)–(4.5) is the sign constraint u ≥ 0 (𝒰₊: u > 0). Upper limits play no role there:
//!   the conditions are homogeneous in u.
//! - ℋ ⊂ 𝒰 in (4.8) is the margin set built from the actuator limits u_min,i = thrust_min/c_f and
//!   u_max,i = thrust_max/c_f: ℋ_i = [u_min,i + m·s_i, u_max,i − m·s_i] with the margin fraction m
//!   ([`DEFAULT_MARGIN_FRACTION`] = 10 %; the thesis gives no value) and s_i the range u_max,i − u_min,i.
//!   For a rotor without an upper limit s_i is the nominal input ū = mg/Σc_f (what each rotor would give
//!   on an ideal collinear platform) and only the lower limit counts.
//!
//! The margin of an input is min_i (distance of u_i to the nearer limit)/s_i: u ∈ ℋ ⇔ margin ≥ m, and
//! a negative margin means u is outside the limits.
//!
//! **Choice of b̂ (4.7) when dim ker F2 > 1.** The hover input u = δ b̂ must satisfy F2 u = 0 and
//! F1 u = mg d* for a unit d* ∈ 𝔉_B (then ‖F1 u‖ = mg, δ = ‖u‖ = mg/‖F1 b̂‖ and d* is (4.9)/(5.2)).
//! For a *fixed* d* this is the linear program
//!   maximise t  s.t.  F2 u = 0,  F1 u = mg d*,  u_i ≥ u_min,i + t s_i,  u_i ≤ u_max,i − t s_i,  t ≤ 1,
//! whose optimum is the best margin with thrust along d*, solved exactly. Over d* (a sphere in 𝔉_B, of
//! dimension dim 𝔉_B − 1) the problem is not convex; it is searched: dim 𝔉_B = 1 tries both signs of the
//! one direction, dim 2 a 24-point circle, dim 3 a 48-point Fibonacci sphere, each followed by a local
//! pattern search (step halved down to 1e-4 rad). The returned input is exactly feasible (it is
//! projected back onto F2 u = 0, F1 u = mg d* after the solve and its margin recomputed), but the
//! margin is the best found, not a certified global optimum over d*. With dim ker F2 = 1 the hover input
//! is unique up to the sign of b̂, and the search is exhaustive.

use nalgebra::{DMatrix, DVector, Vector3};

use super::lp::{LinearProgram, LpOutcome};
use super::rank::column_space_basis;
use crate::allocation::{Allocation, kernel_basis, pseudo_inverse, row_space_basis};
use crate::platform::Platform;

/// The margin fraction m of ℋ when none is given: 10 % of each rotor's input range (thesis: unstated).
pub const DEFAULT_MARGIN_FRACTION: f64 = 0.10;

/// An LP optimum below this (in the LP's normalised units, where inputs sum to 1 or are measured in
/// the nominal input) counts as zero: interior-point solutions are accurate to about 1e-8.
pub const LP_DECISION_TOL: f64 = 1e-7;

/// The actuator limits on u = w² of each rotor, and the scale s_i margins are measured in.
#[derive(Clone, Debug, PartialEq)]
pub struct InputLimits {
    /// u_min,i.
    pub lower: Vec<f64>,
    /// u_max,i (∞ for an unlimited rotor).
    pub upper: Vec<f64>,
    /// s_i: the range, or the nominal input ū for an unlimited rotor (see the module docs).
    pub scale: Vec<f64>,
    /// ū = mg/Σc_f.
    pub nominal: f64,
}

impl InputLimits {
    /// The limits of every rotor of `platform`.
    pub fn of(platform: &Platform) -> Self {
        let total_cf: f64 = platform.rotors.iter().map(|r| r.thrust_coefficient).sum();
        let nominal = platform.mass * platform.gravity / total_cf;
        let (mut lower, mut upper, mut scale) = (Vec::new(), Vec::new(), Vec::new());
        for r in &platform.rotors {
            let (lo, hi) = r.input_limits();
            lower.push(lo);
            upper.push(hi);
            let range = hi - lo;
            scale.push(if range.is_finite() && range > 0.0 {
                range
            } else {
                nominal
            });
        }
        InputLimits {
            lower,
            upper,
            scale,
            nominal,
        }
    }

    /// The margin of `u` and the (0-based) rotor that attains it.
    pub fn margin(&self, u: &DVector<f64>) -> (f64, usize) {
        let distance = |i: usize| (u[i] - self.lower[i]).min(self.upper[i] - u[i]) / self.scale[i];
        let smallest = (0..u.len()).map(distance).fold(f64::INFINITY, f64::min);
        // Symmetric platforms tie: report the lowest-numbered rotor within round-off of the minimum, so
        // the answer does not depend on the last bit of the kernel basis.
        let tie = 1e-9 * smallest.abs().max(1.0);
        let limiting = (0..u.len())
            .find(|&i| distance(i) <= smallest + tie)
            .unwrap_or(0);
        (smallest, limiting)
    }

    fn select(&self, keep: &[usize]) -> Self {
        InputLimits {
            lower: keep.iter().map(|&i| self.lower[i]).collect(),
            upper: keep.iter().map(|&i| self.upper[i]).collect(),
            scale: keep.iter().map(|&i| self.scale[i]).collect(),
            nominal: self.nominal,
        }
    }
}

/// Prop 4.2, (4.7), (4.9), (5.2): a static-hover operating point, b̂, d* and u = δ b̂.
#[derive(Clone, Debug, PartialEq)]
pub struct HoverSolution {
    /// b̂ ∈ ker F2, unit (4.6); sign chosen so that the hover input is as far inside the limits as possible.
    pub b_hat: DVector<f64>,
    /// (4.9), (5.2): d* = F1 b̂/‖F1 b̂‖, body frame.
    pub d_star: Vector3<f64>,
    /// (4.7): δ = mg/‖F1 b̂‖.
    pub delta: f64,
    /// (4.7): u = δ b̂, one entry per (controllable) rotor.
    pub hover_input: DVector<f64>,
    /// min over rotors of the distance to the nearer limit as a fraction of s_i (negative: outside).
    pub margin: f64,
    /// The rotor (1-based, in the analysed platform) attaining the margin.
    pub limiting_rotor: usize,
    /// u within [u_min, u_max] (margin ≥ 0).
    pub within_limits: bool,
    /// u ∈ ℋ (4.8): margin ≥ the margin fraction.
    pub in_margin_set: bool,
    /// The margin fraction m that defines ℋ.
    pub margin_fraction: f64,
    /// dim ker F2.
    pub kernel_dim: usize,
    /// dim 𝔉_B = dim F1(ker F2): the dimension of the set of admissible d*.
    pub free_dim: usize,
    /// How many thrust directions d* were tried (one LP each).
    pub directions_tried: usize,
    /// max(‖F2 u‖/(σ_max(F2)‖u‖), |‖F1 u‖ − mg|/mg) after projection: how exactly u hovers.
    pub residual: f64,
}

/// Options of the hover analysis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HoverOptions {
    /// The margin fraction m of ℋ (4.8), 0 ≤ m < 0.5.
    pub margin_fraction: f64,
}

impl HoverOptions {
    /// Options with margin fraction `m`; 0 ≤ m < 0.5 (at 0.5 every ℋ_i is a single point).
    pub fn new(margin_fraction: f64) -> Result<Self, crate::error::ModelError> {
        if !(margin_fraction.is_finite() && (0.0..0.5).contains(&margin_fraction)) {
            return Err(crate::error::ModelError::invalid(
                "margin",
                "must be a fraction in [0, 0.5)",
                margin_fraction,
            ));
        }
        Ok(HoverOptions { margin_fraction })
    }
}

impl Default for HoverOptions {
    fn default() -> Self {
        HoverOptions {
            margin_fraction: DEFAULT_MARGIN_FRACTION,
        }
    }
}

/// The outcome of an LP existence test, with the value that decided it.
#[derive(Clone, Debug, PartialEq)]
pub struct LpVerdict {
    /// The condition holds.
    pub holds: bool,
    /// The optimal value (None if the LP was infeasible or the solver failed).
    pub value: Option<f64>,
    /// A solver failure, if any (then `holds` is false and the verdict is unknown, not negative).
    pub solver_failure: Option<String>,
}

/// Each condition of Def. 4.2–4.4 and Prop 4.2/4.4, decided separately.
#[derive(Clone, Debug, PartialEq)]
pub struct Hoverability {
    /// |𝒞|, the number of controllable (not failed) rotors.
    pub controllable_rotors: usize,
    /// Prop 4.4's necessary condition |𝒞| ≥ 4.
    pub enough_rotors: bool,
    /// (3.1) rank F2 = 3 — Prop 4.2.1.
    pub rank_f2_full: bool,
    /// (4.3) ∃u ∈ 𝒰₊: F2 u = 0, by the LP max t s.t. F2 u = 0, Σu = 1, u_i ≥ t (holds iff t* > 0);
    /// the value is t*.
    pub positive_kernel: LpVerdict,
    /// (4.2) every moment is realisable with u ≥ 0, decided directly: the six moments ±e_j are LP-feasible
    /// (their conic hull is ℝ³). By [11] this equals (3.1) ∧ (4.3) (tested).
    pub any_moment: LpVerdict,
    /// (4.6) ∃b̂ ∈ ker F2 with F1 b̂ ≠ 0, i.e. dim 𝔉_B ≥ 1 — Prop 4.2.2.1 (linear algebra, no sign).
    pub kernel_thrust: bool,
    /// (4.5) ∃u ∈ 𝒰 (u ≥ 0): F2 u = 0, F1 u ≠ 0 — by Prop 4.1 equivalent to (4.4). LP: max ±e_jᵀF1u over
    /// u ≥ 0, F2 u = 0, Σu = 1; the value is the largest of the six optima over σ_max(F1).
    pub nonnegative_kernel_thrust: LpVerdict,
    /// The margin-maximising hover point (None when (4.6) fails).
    pub solution: Option<HoverSolution>,
    /// Prop 4.2.2.2: δ b̂ ∈ ℋ.
    pub in_margin_set: bool,
    /// Prop 4.2: 4.2.1 ∧ 4.2.2.1 ∧ 4.2.2.2 — "statically hoverable" as the tool reports it.
    pub statically_hoverable: bool,
    /// Def. 4.4: (3.1) ∧ (4.2) ∧ (4.4) (no actuator limits involved).
    pub definition_4_4: bool,
    /// Sec. 4.1, third prerequisite: the hover input δ b̂ (4.7) lies in 𝒰 = 𝒰_1 × … × 𝒰_n, the
    /// actuator limits [u_min,i, u_max,i] (None when there is no hover point, (4.6) failing).
    pub thrust_limits: Option<ThrustLimitsVerdict>,
}

/// Sec. 4.1 / (4.7)–(4.8): whether the hover input fits the thrust limits, and the rotor that decides.
///
/// The thesis uses 𝒰 twice: in (4.2)–(4.5) it is the sign constraint u ≥ 0 (Def. 4.4 is homogeneous
/// in u and cannot see an upper limit), and in Sec. 4.1's third prerequisite it is the admissible set
/// 𝒰_1 × … × 𝒰_n of the actuators, which (4.8) ℋ ⊂ 𝒰 refines. An equilibrium whose input leaves
/// these limits is not an equilibrium of the saturated plant, so no stability claim about it applies.
#[derive(Clone, Debug, PartialEq)]
pub struct ThrustLimitsVerdict {
    /// The best hover input found lies within the limits (margin ≥ 0).
    pub within: bool,
    /// The answer is exhaustive (dim 𝔉_B ≤ 1: the hover input is unique up to the sign of b̂, both
    /// tried). Otherwise `within = false` means none was found by the direction search, not that
    /// none exists.
    pub decided: bool,
    /// The rotor (1-based, analysed platform) nearest to or furthest beyond its limits.
    pub rotor: usize,
    /// Its hover thrust c_f,i u_i \[N\].
    pub thrust: f64,
    /// Its thrust limits \[N\] (thrust_min, thrust_max; ∞ for unlimited).
    pub limits: (f64, f64),
    /// The margin of the hover input (fraction of the range; negative: outside).
    pub margin: f64,
}

impl ThrustLimitsVerdict {
    /// The verdict for a hover solution of `platform`.
    pub fn of(platform: &Platform, s: &HoverSolution) -> Self {
        let i = s.limiting_rotor - 1;
        let r = &platform.rotors[i];
        ThrustLimitsVerdict {
            within: s.within_limits,
            decided: s.free_dim <= 1,
            rotor: s.limiting_rotor,
            thrust: r.thrust_coefficient * s.hover_input[i],
            limits: (r.thrust_min, r.thrust_max),
            margin: s.margin,
        }
    }

    /// One line in the field's words, e.g. "rotor 3 needs 7.36 N, outside its limits [0, 0.05] N".
    pub fn describe(&self) -> String {
        let inside = if self.within { "within" } else { "outside" };
        format!(
            "the hover input δ b̂ (4.7) needs rotor {} at {:.4} N, {inside} its limits [{}, {}] N{}",
            self.rotor,
            self.thrust,
            self.limits.0,
            self.limits.1,
            if self.decided || self.within {
                ""
            } else {
                " (best of a direction search over 𝔉_B; not exhaustive)"
            }
        )
    }
}

/// For Prop 6.1 and every claim about the hover equilibrium: Sec. 4.1's saturation prerequisite on
/// `platform` (None when it has no hover point at all). The audit must not call an equilibrium
/// stable when this says `within = false`: the saturated plant cannot hold it.
pub fn hover_input_within_thrust_limits(platform: &Platform) -> Option<ThrustLimitsVerdict> {
    let alloc = Allocation::new(platform);
    hover_direction(platform, &alloc).map(|s| ThrustLimitsVerdict::of(platform, &s))
}

/// The hover point of `platform` with the default margin fraction (see the module docs for how b̂ is
/// chosen). None when no kernel direction produces thrust ((4.6) fails) or rank F2 < 3.
pub fn hover_direction(platform: &Platform, alloc: &Allocation) -> Option<HoverSolution> {
    hover_direction_with(platform, alloc, &HoverOptions::default())
}

/// [`hover_direction`] with explicit options.
pub fn hover_direction_with(
    platform: &Platform,
    alloc: &Allocation,
    options: &HoverOptions,
) -> Option<HoverSolution> {
    let problem = HoverProblem {
        f1: alloc.f1.clone(),
        f2: alloc.f2.clone(),
        fixed_force: Vector3::zeros(),
        fixed_moment: Vector3::zeros(),
        limits: InputLimits::of(platform),
        weight: platform.mass * platform.gravity,
        margin_fraction: options.margin_fraction,
    };
    problem.search()
}

/// The hover point when the rotors in `stuck` (1-based index, input u_i*) are stuck at a fixed input:
/// the remaining rotors must satisfy F2,𝒞 u_𝒞 = −F2,stuck u* and F1,𝒞 u_𝒞 + F1,stuck u* = mg d*.
/// Here u_𝒞 is not in ker F2,𝒞 (unless u* = 0), so `b_hat` is u_𝒞/‖u_𝒞‖ and `delta` is ‖u_𝒞‖; `d_star`
/// is the direction of the total force. Rotor indices of the result refer to the controllable rotors.
pub fn hover_with_stuck_rotors(
    platform: &Platform,
    alloc: &Allocation,
    stuck: &[(usize, f64)],
    options: &HoverOptions,
) -> Option<HoverSolution> {
    let n = alloc.n();
    let is_stuck = |i: usize| stuck.iter().any(|&(j, _)| j == i + 1);
    let keep: Vec<usize> = (0..n).filter(|&i| !is_stuck(i)).collect();
    let (mut fixed_force, mut fixed_moment) = (Vector3::zeros(), Vector3::zeros());
    for &(j, u) in stuck {
        if j >= 1 && j <= n {
            fixed_force += alloc.f1.column(j - 1) * u;
            fixed_moment += alloc.f2.column(j - 1) * u;
        }
    }
    let problem = HoverProblem {
        f1: alloc.f1.select_columns(&keep),
        f2: alloc.f2.select_columns(&keep),
        fixed_force,
        fixed_moment,
        limits: InputLimits::of(platform).select(&keep),
        weight: platform.mass * platform.gravity,
        margin_fraction: options.margin_fraction,
    };
    problem.search()
}

/// Decides every hover condition of Ch. 4 for `platform`.
pub fn hoverability(
    platform: &Platform,
    alloc: &Allocation,
    options: &HoverOptions,
) -> Hoverability {
    let n = alloc.n();
    let a2 = row_space_basis(&alloc.f2);
    let rank_f2_full = a2.ncols() == 3;
    let positive_kernel = positive_kernel(&a2, n);
    let any_moment = any_moment(&alloc.f2, rank_f2_full);
    let b2 = kernel_basis(&alloc.f2);
    let s1 = crate::allocation::singular_values(&alloc.f1)[0];
    let kernel_thrust = column_space_basis(&(&alloc.f1 * &b2), s1).ncols() >= 1;
    let nonnegative_kernel_thrust = nonnegative_kernel_thrust(&alloc.f1, &a2, s1);
    let solution = if rank_f2_full && kernel_thrust {
        hover_direction_with(platform, alloc, options)
    } else {
        None
    };
    let in_margin_set = solution.as_ref().is_some_and(|s| s.in_margin_set);
    Hoverability {
        controllable_rotors: n,
        enough_rotors: n >= 4,
        rank_f2_full,
        positive_kernel,
        any_moment: any_moment.clone(),
        kernel_thrust,
        nonnegative_kernel_thrust: nonnegative_kernel_thrust.clone(),
        statically_hoverable: rank_f2_full && kernel_thrust && in_margin_set,
        definition_4_4: rank_f2_full && any_moment.holds && nonnegative_kernel_thrust.holds,
        thrust_limits: solution
            .as_ref()
            .map(|s| ThrustLimitsVerdict::of(platform, s)),
        solution,
        in_margin_set,
    }
}

/// (4.3): max t s.t. A2ᵀu = 0 (⇔ F2 u = 0, with independent rows), Σu = 1, u_i ≥ t.
fn positive_kernel(a2: &DMatrix<f64>, n: usize) -> LpVerdict {
    let lp = LinearProgram::largest_smallest_entry(
        n,
        a2.column_iter().map(|c| c.iter().copied().collect()),
    );
    match lp.maximise() {
        LpOutcome::Optimal { x, value } => {
            // Certificate: the LP point projected exactly onto ker F2 must be strictly positive.
            let u = DVector::from_column_slice(&x[..n]);
            let u = &u - a2 * (a2.transpose() * &u);
            let holds = value > LP_DECISION_TOL && u.min() > 0.0;
            LpVerdict {
                holds,
                value: Some(value),
                solver_failure: None,
            }
        }
        LpOutcome::Infeasible => LpVerdict {
            holds: false,
            value: None,
            solver_failure: None,
        },
        other => failed(other),
    }
}

/// (4.2): each of ±e_j must be F2 u for some u ≥ 0 (rank F2 < 3 fails by linear algebra).
fn any_moment(f2: &DMatrix<f64>, rank_full: bool) -> LpVerdict {
    if !rank_full {
        return LpVerdict {
            holds: false,
            value: None,
            solver_failure: None,
        };
    }
    let n = f2.ncols();
    let scaled = f2 / crate::allocation::singular_values(f2)[0];
    let mut worst = f64::INFINITY;
    for j in 0..3 {
        for sign in [1.0, -1.0] {
            let mut lp = LinearProgram::new(n);
            for r in 0..3 {
                let rhs = if r == j { sign } else { 0.0 };
                lp.equal(scaled.row(r).iter().copied().collect(), rhs);
            }
            for i in 0..n {
                let mut row = vec![0.0; n];
                row[i] = 1.0;
                lp.at_least(row, 0.0);
            }
            match lp.maximise() {
                LpOutcome::Optimal { .. } => worst = worst.min(1.0),
                LpOutcome::Infeasible => {
                    return LpVerdict {
                        holds: false,
                        value: Some(0.0),
                        solver_failure: None,
                    };
                }
                other => return failed(other),
            }
        }
    }
    LpVerdict {
        holds: true,
        value: Some(worst),
        solver_failure: None,
    }
}

/// (4.5): max ±e_jᵀF1u/σ_max(F1) over u ≥ 0, A2ᵀu = 0, Σu = 1.
fn nonnegative_kernel_thrust(f1: &DMatrix<f64>, a2: &DMatrix<f64>, s1: f64) -> LpVerdict {
    let n = f1.ncols();
    let mut best: Option<f64> = None;
    for j in 0..3 {
        for sign in [1.0, -1.0] {
            let mut lp = LinearProgram::new(n);
            lp.objective = f1.row(j).iter().map(|v| sign * v / s1).collect();
            for c in a2.column_iter() {
                lp.equal(c.iter().copied().collect(), 0.0);
            }
            lp.equal(vec![1.0; n], 1.0);
            for i in 0..n {
                let mut row = vec![0.0; n];
                row[i] = 1.0;
                lp.at_least(row, 0.0);
            }
            match lp.maximise() {
                LpOutcome::Optimal { value, .. } => {
                    best = Some(best.map_or(value, |b: f64| b.max(value)));
                }
                LpOutcome::Infeasible => {
                    // No u ≥ 0 in ker F2 with Σu = 1 at all: the same for every objective.
                    return LpVerdict {
                        holds: false,
                        value: None,
                        solver_failure: None,
                    };
                }
                other => return failed(other),
            }
        }
    }
    LpVerdict {
        holds: best.is_some_and(|b| b > LP_DECISION_TOL),
        value: best,
        solver_failure: None,
    }
}

fn failed(outcome: LpOutcome) -> LpVerdict {
    LpVerdict {
        holds: false,
        value: None,
        solver_failure: Some(format!("{outcome:?}")),
    }
}

/// The hover LP family over thrust directions, for the controllable rotors (columns of f1, f2).
struct HoverProblem {
    f1: DMatrix<f64>,
    f2: DMatrix<f64>,
    fixed_force: Vector3<f64>,
    fixed_moment: Vector3<f64>,
    limits: InputLimits,
    weight: f64,
    margin_fraction: f64,
}

/// One evaluated thrust direction.
struct Candidate {
    u: DVector<f64>,
    margin: f64,
    limiting: usize,
    residual: f64,
}

impl HoverProblem {
    /// The affine set of zero-moment forces is f0 + 𝔉_B (f0 ⊥ 𝔉_B); its points of norm mg are
    /// f0 + ρ Q s with ρ² = (mg)² − ‖f0‖², Q a basis of 𝔉_B and s on the unit sphere of ℝ^{dim 𝔉_B}.
    fn search(&self) -> Option<HoverSolution> {
        let k = self.f1.ncols();
        if k == 0 || crate::allocation::rank(&self.f2) < 3 {
            return None;
        }
        let b2 = kernel_basis(&self.f2);
        let s1 = crate::allocation::singular_values(&self.f1)[0];
        let q = column_space_basis(&(&self.f1 * &b2), s1);
        let dim = q.ncols();
        let particular = pseudo_inverse(&self.f2) * (-self.fixed_moment);
        let affine = self.fixed_force + &self.f1 * particular;
        let affine = Vector3::from_iterator(affine.iter().copied());
        let qm = nalgebra::Matrix3xX::from_iterator(dim, q.iter().copied());
        let f0 = affine - &qm * (qm.transpose() * affine);
        let rho2 = self.weight * self.weight - f0.norm_squared();
        // dim 𝔉_B = 0: the zero-moment force is the single point f0 (only with stuck rotors can it be
        // nonzero); it hovers only if ‖f0‖ = mg.
        if dim == 0 && (f0.norm() - self.weight).abs() > 1e-9 * self.weight {
            return None;
        }
        if dim > 0 && rho2 <= 0.0 {
            return None;
        }
        let rho = rho2.max(0.0).sqrt();
        let force = |s: &DVector<f64>| f0 + &qm * s * rho;
        let mut tried = 0usize;
        let mut eval = |s: &DVector<f64>| -> Option<Candidate> {
            tried += 1;
            self.solve_for_force(&force(s))
        };
        let starts: Vec<DVector<f64>> = match dim {
            0 => vec![DVector::zeros(0)],
            1 => vec![
                DVector::from_element(1, 1.0),
                DVector::from_element(1, -1.0),
            ],
            2 => (0..24)
                .map(|i| {
                    let a = f64::from(i) * std::f64::consts::TAU / 24.0;
                    DVector::from_vec(vec![a.cos(), a.sin()])
                })
                .collect(),
            _ => fibonacci_sphere(48),
        };
        let mut best: Option<(DVector<f64>, Candidate)> = None;
        for s in starts {
            if let Some(c) = eval(&s)
                && best.as_ref().is_none_or(|(_, b)| c.margin > b.margin)
            {
                best = Some((s, c));
            }
        }
        let (mut s_best, mut c_best) = best?;
        if dim >= 2 {
            // Local pattern search on the sphere: perturb along tangent directions, halve on failure.
            let mut h = if dim == 2 { 0.13 } else { 0.3 };
            while h > 1e-4 {
                let mut improved = false;
                for t in tangent_basis(&s_best) {
                    for sign in [1.0, -1.0] {
                        let s = (&s_best + &t * (sign * h)).normalize();
                        if let Some(c) = eval(&s)
                            && c.margin > c_best.margin + 1e-12
                        {
                            s_best = s;
                            c_best = c;
                            improved = true;
                        }
                    }
                }
                if !improved {
                    h *= 0.5;
                }
            }
        }
        let u = c_best.u;
        let f = &self.f1 * &u;
        let f_total = Vector3::new(f[0], f[1], f[2]) + self.fixed_force;
        let delta = u.norm();
        Some(HoverSolution {
            b_hat: &u / delta,
            d_star: f_total.normalize(),
            delta,
            hover_input: u,
            margin: c_best.margin,
            limiting_rotor: c_best.limiting + 1,
            within_limits: c_best.margin >= 0.0,
            in_margin_set: c_best.margin >= self.margin_fraction,
            margin_fraction: self.margin_fraction,
            kernel_dim: b2.ncols(),
            free_dim: dim,
            directions_tried: tried,
            residual: c_best.residual,
        })
    }

    /// The margin LP for a fixed total force: F1 u = force − fixed_force, F2 u = −fixed_moment.
    fn solve_for_force(&self, force: &Vector3<f64>) -> Option<Candidate> {
        let k = self.f1.ncols();
        let lim = &self.limits;
        let ubar = lim.nominal;
        let s2 = crate::allocation::singular_values(&self.f2)[0];
        // Equalities in the scaled variable x = u/ū, rows normalised to O(1): E x = r.
        let mut e = DMatrix::zeros(6, k);
        e.view_mut((0, 0), (3, k))
            .copy_from(&(&self.f1 * (ubar / self.weight)));
        e.view_mut((3, 0), (3, k)).copy_from(&(&self.f2 / s2));
        let target = (force - self.fixed_force) / self.weight;
        let moment = -self.fixed_moment / (s2 * ubar);
        let r = DVector::from_vec(vec![
            target.x, target.y, target.z, moment.x, moment.y, moment.z,
        ]);
        // Keep independent rows only (E may have rank < 6): U_rᵀ E x = U_rᵀ r, after a consistency check.
        let rank_e = crate::allocation::rank(&e);
        // Range of E from the symmetric eigensolver, not the SVD's U (see `allocation::range_basis`).
        let u_e = crate::allocation::range_basis(&e, rank_e);
        let keep: Vec<usize> = (0..rank_e).collect();
        let mut projected = DVector::zeros(6);
        for &i in &keep {
            projected += u_e.column(i) * u_e.column(i).dot(&r);
        }
        if (&r - &projected).norm() > 1e-9 * r.norm().max(1.0) {
            return None;
        }
        let mut lp = LinearProgram::new(k + 1);
        lp.objective[k] = 1.0;
        for &i in &keep {
            // σ_i v_iᵀ = u_iᵀ E: the equality row along one range direction.
            let mut row: Vec<f64> = (u_e.column(i).transpose() * &e).iter().copied().collect();
            row.push(0.0);
            lp.equal(row, u_e.column(i).dot(&r));
        }
        for i in 0..k {
            let si = lim.scale[i] / ubar;
            let mut row = vec![0.0; k + 1];
            row[i] = 1.0;
            row[k] = -si;
            lp.at_least(row, lim.lower[i] / ubar);
            if lim.upper[i].is_finite() {
                let mut row = vec![0.0; k + 1];
                row[i] = -1.0;
                row[k] = -si;
                lp.at_least(row, -lim.upper[i] / ubar);
            }
        }
        let mut cap = vec![0.0; k + 1];
        cap[k] = -1.0;
        lp.at_least(cap, -1.0);
        let LpOutcome::Optimal { x, .. } = lp.maximise() else {
            return None;
        };
        // Project back exactly onto E x = r so the hover input hovers to rounding, then re-measure.
        let x = DVector::from_column_slice(&x[..k]);
        let e_pinv = pseudo_inverse(&e);
        let x = &x - e_pinv * (&e * &x - &r);
        let u = x * ubar;
        let (margin, limiting) = lim.margin(&u);
        let f = &self.f1 * &u;
        let f = Vector3::new(f[0], f[1], f[2]) + self.fixed_force;
        let m = &self.f2 * &u;
        let m = Vector3::new(m[0], m[1], m[2]) + self.fixed_moment;
        let residual = (m.norm() / (s2 * u.norm().max(f64::MIN_POSITIVE)))
            .max((f - force).norm() / self.weight);
        Some(Candidate {
            u,
            margin,
            limiting,
            residual,
        })
    }
}

/// `count` points spread evenly on the unit sphere (Fibonacci lattice), deterministic.
fn fibonacci_sphere(count: usize) -> Vec<DVector<f64>> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..count)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / count as f64;
            let r = (1.0 - z * z).sqrt();
            let a = golden * i as f64;
            DVector::from_vec(vec![r * a.cos(), r * a.sin(), z])
        })
        .collect()
}

/// An orthonormal basis of the tangent space at the unit vector s.
fn tangent_basis(s: &DVector<f64>) -> Vec<DVector<f64>> {
    let m = DMatrix::from_column_slice(s.len(), 1, s.as_slice());
    crate::allocation::orthonormal_complement(&m)
        .column_iter()
        .map(|c| c.into_owned())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Fibonacci lattice: unit vectors whose heights z_i = 1 − (2i + 1)/N are evenly spaced in
    /// (−1, 1), centred (the mean point is near the origin).
    #[test]
    fn fibonacci_points_are_unit_vectors_at_evenly_spaced_heights() {
        let count = 48;
        let points = fibonacci_sphere(count);
        assert_eq!(points.len(), count);
        for (i, s) in points.iter().enumerate() {
            assert!((s.norm() - 1.0).abs() < 1e-12, "{i}: ‖s‖ = {}", s.norm());
            let z = 1.0 - (2 * i + 1) as f64 / count as f64;
            assert!((s[2] - z).abs() < 1e-12, "{i}");
        }
        let mean = points.iter().fold(DVector::zeros(3), |a, s| a + s) / count as f64;
        assert!(mean.norm() < 0.05, "{mean}");
        // Consecutive points turn by the golden angle π(3 − √5) in azimuth.
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        for i in 1..count {
            let turn = points[i][1].atan2(points[i][0]) - points[i - 1][1].atan2(points[i - 1][0]);
            let off = (turn - golden).rem_euclid(std::f64::consts::TAU);
            assert!(
                off.min(std::f64::consts::TAU - off) < 1e-9,
                "{i}: turn {turn}"
            );
        }
    }

    /// (4.2) needs both signs of every e_j: F2 = [e1 e2 e3 𝟙] has rank 3 and reaches e1, e2, e3 with
    /// u ≥ 0, but its cone is the positive orthant, so no −e_j is F2 u with u ≥ 0. With [e1 e2 e3 −𝟙]
    /// the cone is ℝ³ (−e1 = F2 (e2 + e3 + 𝟙-column)).
    #[test]
    fn any_moment_needs_both_signs_of_every_axis() {
        let orthant = DMatrix::from_row_slice(
            3,
            4,
            &[1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0],
        );
        let v = any_moment(&orthant, true);
        assert!(!v.holds && v.solver_failure.is_none(), "{v:?}");
        let mut all = orthant.clone();
        all.column_mut(3).neg_mut();
        assert!(any_moment(&all, true).holds);
    }

    /// (4.2) is a cone condition, unchanged when F2 is scaled: the LPs run on F2/σ_max(F2), so the
    /// verdict is the same for F2 at 10⁻⁹ and at 10⁹ (a tiny vehicle, moments in other units).
    #[test]
    fn any_moment_does_not_depend_on_the_scale_of_f2() {
        let f2 = crate::allocation::Allocation::new(&crate::Platform::thesis_quadrotor()).f2;
        assert!(any_moment(&f2, true).holds);
        for scale in [1e-9, 1e9] {
            let v = any_moment(&(&f2 * scale), true);
            assert!(
                v.holds && v.solver_failure.is_none(),
                "scale {scale}: {v:?}"
            );
        }
    }
}
