//! Sec. 7.2 prints c1^max = 0.346885 and [c2^min, c2^max] = [0.181705, 0.219184] for the gains
//! (7.6) but not ψ, δ or ω^max. These solvers find the parameters that reproduce the printed
//! numbers (and whether they are unique), so the audit computes them instead of assuming them.

use model::Gains;
use nalgebra::{Matrix2, Vector2};
use serde::Serialize;

use crate::conditions::C2Bound;
use crate::params::AnalysisParams;
use crate::plant::PlantConstants;
use crate::quantities::{Analysis, W2Variant};

/// c1^max printed in Sec. 7.2.
pub const PRINTED_C1_MAX: f64 = 0.346885;
/// [c2^min, c2^max] printed in Sec. 7.2.
pub const PRINTED_C2_INTERVAL: (f64, f64) = (0.181705, 0.219184);

/// Rounds to the 6 decimals the thesis prints.
pub fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// Both ends of [lower, upper] print as the target's ends at six decimals (Sec. 7.2's precision).
fn rounds_to(lower: f64, upper: f64, target: (f64, f64)) -> bool {
    round6(lower) == round6(target.0) && round6(upper) == round6(target.1)
}

/// The ψ values with c1^max(ψ) = target.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PsiSolution {
    /// Every root in (0, 1), ascending (each bracketed on a 4000-point grid and bisected).
    pub roots: Vec<f64>,
    /// The interval of ψ whose c1^max rounds to the target at 6 decimals (around the first root).
    pub rounding_interval: Option<(f64, f64)>,
}

impl PsiSolution {
    /// Exactly one root.
    pub fn unique(&self) -> bool {
        self.roots.len() == 1
    }
}

fn c1_max_at(plant: PlantConstants, gains: Gains, psi: f64) -> f64 {
    let params = AnalysisParams {
        psi,
        delta: 0.0,
        omega_max: 1.0,
        ep_max: 1.0,
    };
    // c1^max does not depend on δ, ω^max or e_p^max: (6.8) involves m, k_p, k_v, e_R^max only.
    Analysis::new(plant, gains, params)
        .c1_interval()
        .map_or(0.0, |iv| iv.upper)
}

fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if (f(mid) > 0.0) == (flo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Solves c1^max(ψ) = target over ψ ∈ (0, 1) (a 1-D root find).
pub fn solve_psi(plant: PlantConstants, gains: Gains, target: f64) -> PsiSolution {
    let n = 4000;
    let f = |psi: f64| c1_max_at(plant, gains, psi) - target;
    let grid: Vec<f64> = (1..n).map(|i| i as f64 / n as f64).collect();
    let mut roots = Vec::new();
    for w in grid.windows(2) {
        let (a, b) = (f(w[0]), f(w[1]));
        if a == 0.0 {
            roots.push(w[0]);
        } else if (a > 0.0) != (b > 0.0) && b != 0.0 {
            roots.push(bisect(w[0], w[1], f));
        }
    }
    let rounding_interval = roots.first().map(|&r| {
        let g = |psi: f64| {
            if round6(c1_max_at(plant, gains, psi)) == round6(target) {
                -1.0
            } else {
                1.0
            }
        };
        let step = 1e-4;
        (
            bisect((r - step).max(1e-12), r, g),
            bisect(r, (r + step).min(1.0 - 1e-12), |x| -g(x)),
        )
    });
    PsiSolution {
        roots,
        rounding_interval,
    }
}

/// One (δ, ω^max) that reproduces a c2 interval.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct C2Solution {
    pub delta: f64,
    pub omega_max: f64,
    pub lower: f64,
    pub upper: f64,
    pub lower_active: C2Bound,
    pub upper_active: C2Bound,
    /// max |endpoint − target|.
    pub residual: f64,
    /// Whether the endpoints round to the targets at 6 decimals.
    pub rounds_to_target: bool,
    /// Whether δ ∈ [0, 1) (a root with δ < 0 solves the algebra but is not an admissible δ).
    pub admissible: bool,
    /// Half-widths (in δ and ω^max) of the set whose endpoints stay within ±5e-7 of the targets,
    /// from the inverse Jacobian: the printed 6 decimals determine the pair only to this accuracy.
    pub rounding_half_width: (f64, f64),
}

/// All (δ, ω^max) found for one W2 variant; `nearest` is the best point when none is exact.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct C2Reproduction {
    pub variant: W2Variant,
    pub solutions: Vec<C2Solution>,
    /// The grid point closest to the target (always present when some interval exists).
    pub nearest: Option<C2Solution>,
}

impl C2Reproduction {
    /// Admissible solutions that round to the printed numbers.
    pub fn reproducing(&self) -> impl Iterator<Item = &C2Solution> {
        self.solutions
            .iter()
            .filter(|s| s.rounds_to_target && s.admissible)
    }
}

/// Internal coordinates: δ ∈ (−1, 1) (monotone in α of (6.38), so α < 1/(m²g) is reachable and
/// flagged), u = ln ω^max.
fn c2_endpoints(
    base: &Analysis,
    variant: W2Variant,
    delta: f64,
    u: f64,
) -> Option<(f64, f64, C2Bound, C2Bound)> {
    if !(delta > -1.0 && delta < 1.0 && u.is_finite()) {
        return None;
    }
    let mut an = *base;
    an.params.delta = delta;
    an.params.omega_max = u.exp();
    an.c2_interval(variant)
        .ok()
        .map(|iv| (iv.lower, iv.upper, iv.lower_active, iv.upper_active))
}

fn residual(base: &Analysis, v: W2Variant, x: Vector2<f64>, t: (f64, f64)) -> Option<Vector2<f64>> {
    c2_endpoints(base, v, x[0], x[1]).map(|(lo, hi, ..)| Vector2::new(lo - t.0, hi - t.1))
}

fn jacobian(base: &Analysis, v: W2Variant, x: Vector2<f64>, t: (f64, f64)) -> Option<Matrix2<f64>> {
    let h = 1e-7;
    let mut j = Matrix2::zeros();
    for k in 0..2 {
        let mut xp = x;
        let mut xm = x;
        xp[k] += h;
        xm[k] -= h;
        let d = (residual(base, v, xp, t)? - residual(base, v, xm, t)?) / (2.0 * h);
        j.set_column(k, &d);
    }
    Some(j)
}

fn newton(
    base: &Analysis,
    v: W2Variant,
    mut x: Vector2<f64>,
    t: (f64, f64),
) -> Option<Vector2<f64>> {
    for _ in 0..60 {
        let r = residual(base, v, x, t)?;
        if r.amax() < 1e-14 {
            return Some(x);
        }
        let step = jacobian(base, v, x, t)?.lu().solve(&r)?;
        // Damped: halve until the residual decreases and the point stays valid.
        let mut lam = 1.0;
        loop {
            let xn = x - step * lam;
            if let Some(rn) = residual(base, v, xn, t)
                && rn.amax() < r.amax()
            {
                x = xn;
                break;
            }
            lam *= 0.5;
            if lam < 1e-6 {
                return (r.amax() < 1e-10).then_some(x);
            }
        }
    }
    residual(base, v, x, t)
        .filter(|r| r.amax() < 1e-10)
        .map(|_| x)
}

fn describe(base: &Analysis, v: W2Variant, x: Vector2<f64>, t: (f64, f64)) -> Option<C2Solution> {
    let (lower, upper, lower_active, upper_active) = c2_endpoints(base, v, x[0], x[1])?;
    let half = jacobian(base, v, x, t)
        .and_then(|j| j.try_inverse())
        .map(|ji| {
            let a = ji.abs() * Vector2::new(5e-7, 5e-7);
            // du → dω = ω du.
            (a[0], a[1] * x[1].exp())
        })
        .unwrap_or((f64::NAN, f64::NAN));
    Some(C2Solution {
        delta: x[0],
        omega_max: x[1].exp(),
        lower,
        upper,
        lower_active,
        upper_active,
        residual: (lower - t.0).abs().max((upper - t.1).abs()),
        rounds_to_target: rounds_to(lower, upper, t),
        admissible: x[0] >= 0.0,
        rounding_half_width: half,
    })
}

/// Finds the (δ, ω^max) with [c2^min, c2^max] = target for one W2 variant: a grid over
/// δ ∈ (−1, 1) × ω^max ∈ [1e-4, 1e3] (log), Newton from every grid local minimum, deduplicated.
pub fn solve_c2(
    plant: PlantConstants,
    gains: Gains,
    variant: W2Variant,
    target: (f64, f64),
) -> C2Reproduction {
    let base = Analysis::new(
        plant,
        gains,
        AnalysisParams {
            psi: 0.5,
            delta: 0.0,
            omega_max: 1.0,
            ep_max: 1.0,
        },
    );
    let (nd, nu) = (120usize, 120usize);
    let (u0, u1) = ((1e-4f64).ln(), (1e3f64).ln());
    let at = |i: usize, j: usize| {
        Vector2::new(
            -0.99 + 1.98 * i as f64 / (nd - 1) as f64,
            u0 + (u1 - u0) * j as f64 / (nu - 1) as f64,
        )
    };
    let cost: Vec<Option<f64>> = (0..nd * nu)
        .map(|k| residual(&base, variant, at(k / nu, k % nu), target).map(|r| r.norm()))
        .collect();
    let mut starts = Vec::new();
    let mut best: Option<(f64, Vector2<f64>)> = None;
    for i in 0..nd {
        for j in 0..nu {
            let Some(c) = cost[i * nu + j] else { continue };
            if best.is_none_or(|(b, _)| c < b) {
                best = Some((c, at(i, j)));
            }
            let is_min = (-1i64..=1).all(|di| {
                (-1i64..=1).all(|dj| {
                    let (ii, jj) = (i as i64 + di, j as i64 + dj);
                    if ii < 0 || jj < 0 || ii >= nd as i64 || jj >= nu as i64 || (di, dj) == (0, 0)
                    {
                        return true;
                    }
                    cost[ii as usize * nu + jj as usize].is_none_or(|o| c <= o)
                })
            });
            if is_min {
                starts.push(at(i, j));
            }
        }
    }
    let mut solutions: Vec<C2Solution> = Vec::new();
    for s in starts {
        let Some(x) = newton(&base, variant, s, target) else {
            continue;
        };
        let Some(sol) = describe(&base, variant, x, target) else {
            continue;
        };
        let dup = solutions.iter().any(|o| {
            (o.delta - sol.delta).abs() < 1e-7 && (o.omega_max / sol.omega_max - 1.0).abs() < 1e-7
        });
        if !dup {
            solutions.push(sol);
        }
    }
    solutions.sort_by(|a, b| a.delta.total_cmp(&b.delta));
    let nearest = best.and_then(|(_, x)| describe(&base, variant, x, target));
    C2Reproduction {
        variant,
        solutions,
        nearest,
    }
}

/// Everything Sec. 7.2 needs: ψ and, per variant, (δ, ω^max).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThesisReproduction {
    pub psi: PsiSolution,
    pub c2: Vec<C2Reproduction>,
}

/// Solves for ψ and for (δ, ω^max) under each W2 variant, for the printed targets.
pub fn reproduce_sec72(plant: PlantConstants, gains: Gains) -> ThesisReproduction {
    ThesisReproduction {
        psi: solve_psi(plant, gains, PRINTED_C1_MAX),
        c2: W2Variant::ALL
            .iter()
            .map(|&v| solve_c2(plant, gains, v, PRINTED_C2_INTERVAL))
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{THESIS_DELTA, THESIS_OMEGA_MAX, THESIS_PSI};
    use crate::test_support::thesis_plant;

    #[test]
    fn cached_thesis_parameters_are_rederived() {
        let r = reproduce_sec72(thesis_plant(), Gains::THESIS);
        assert!(r.psi.unique());
        assert!((r.psi.roots[0] - THESIS_PSI).abs() < 1e-9);
        let printed = &r.c2[0];
        assert_eq!(printed.variant, W2Variant::Printed);
        let s: Vec<_> = printed.reproducing().collect();
        assert_eq!(s.len(), 1, "unique admissible solution for the printed W2");
        assert!(
            (s[0].delta - THESIS_DELTA).abs() < 1e-9
                && (s[0].omega_max - THESIS_OMEGA_MAX).abs() < 1e-9
        );
        // The Prop 6.1 statement also reproduces the numbers, with other parameters; the
        // re-derived W2 needs δ < 0 (α below 1/(m²g)), which is not an admissible δ.
        assert_eq!(r.c2[1].reproducing().count(), 1);
        assert_eq!(r.c2[2].reproducing().count(), 0);
        assert!(r.c2[2].solutions.iter().all(|s| s.delta < 0.0));
    }

    #[test]
    fn reproduced_parameters_give_the_printed_numbers_to_six_decimals() {
        let an = Analysis::new(
            thesis_plant(),
            Gains::THESIS,
            AnalysisParams::thesis_reproduction(),
        );
        assert_eq!(round6(an.c1_interval().unwrap().upper), PRINTED_C1_MAX);
        let iv = an.c2_interval(W2Variant::Printed).unwrap();
        assert_eq!((round6(iv.lower), round6(iv.upper)), PRINTED_C2_INTERVAL);
        // ψ = 0.1 lies in the rounding interval: the thesis very likely used ψ = 0.1.
        let r = solve_psi(thesis_plant(), Gains::THESIS, PRINTED_C1_MAX);
        let (a, b) = r.rounding_interval.unwrap();
        assert!(a < 0.1 && 0.1 < b);
    }

    /// A solution reproduces Sec. 7.2's printed interval only if both ends round to it (one end
    /// matching is not enough).
    #[test]
    fn an_interval_reproduces_its_target_only_at_both_ends() {
        let t = (0.181705, 0.219184);
        assert!(rounds_to(0.1817051, 0.2191839, t));
        assert!(!rounds_to(0.1817051, 0.2192, t) && !rounds_to(0.1818, 0.2191839, t));
    }

    #[test]
    fn solver_flags_unreachable_target() {
        // Negative control: a c1^max above √(m k_p) cannot be reached by any ψ.
        let r = solve_psi(thesis_plant(), Gains::THESIS, 2.0);
        assert!(r.roots.is_empty() && !r.unique());
        // An interval wider than any (δ, ω^max) gives has no solution.
        let r = solve_c2(
            thesis_plant(),
            Gains::THESIS,
            W2Variant::Printed,
            (0.01, 0.6),
        );
        assert_eq!(r.reproducing().count(), 0);
        assert!(r.nearest.is_some());
    }

    /// Round trip: the (δ, ω^max) that give an interval are among the solutions `solve_c2` finds
    /// for it — δ of either sign (the grid spans δ ∈ (−1, 1)), the printed and the re-derived W2,
    /// and, on gains where the interval exists there (k_v = 10⁻⁴), the grid's last corner
    /// (δ, ω^max) = (0.99, 10³), where the local-minimum test meets the grid's edges; and the
    /// nearest grid point lies next to the solution in δ.
    #[test]
    fn solve_c2_recovers_the_parameters_that_give_a_target() {
        let slow_kv = Gains {
            kv: 1e-4,
            kw: 1.0,
            ..Gains::THESIS
        };
        let cases = [
            (Gains::THESIS, 0.01, 0.1),
            (Gains::THESIS, 0.05, 0.5),
            (Gains::THESIS, 0.2, 0.2),
            (Gains::THESIS, 0.1, 1.0),
            (Gains::THESIS, -0.5, 0.3),
            (slow_kv, 0.99, 1e3),
            (slow_kv, 0.5, 10.0),
        ];
        let mut recovered = 0;
        for variant in [W2Variant::Printed, W2Variant::Rederived] {
            for (gains, delta, omega_max) in cases {
                let params = AnalysisParams {
                    psi: 0.5,
                    delta,
                    omega_max,
                    ep_max: 1.0,
                };
                let an = Analysis::new(thesis_plant(), gains, params);
                let Ok(iv) = an.c2_interval(variant) else {
                    continue;
                };
                let r = solve_c2(thesis_plant(), gains, variant, (iv.lower, iv.upper));
                assert!(
                    r.solutions.iter().any(|s| (s.delta - delta).abs() < 1e-6
                        && (s.omega_max / omega_max - 1.0).abs() < 1e-6),
                    "{variant:?} ({delta}, {omega_max}): {:?}",
                    r.solutions
                );
                recovered += 1;
                // The grid's best point is within two δ-steps (2 · 1.98/119) of the solution (its
                // ω^max is not: the interval is nearly flat along ω^max there).
                let n = r.nearest.as_ref().expect("a nearest grid point");
                assert!(
                    (n.delta - delta).abs() <= 2.0 * 1.98 / 119.0,
                    "{variant:?} ({delta}, {omega_max}): nearest δ {}",
                    n.delta
                );
                // The grid reaches δ = 0.99 (its last row): there the solution is a grid point.
                if delta == 0.99 {
                    assert!(
                        (n.delta - 0.99).abs() < 1e-12,
                        "{variant:?}: nearest δ {}",
                        n.delta
                    );
                }
            }
        }
        assert!(recovered >= 8, "{recovered}");
    }

    /// The rounding half-widths of a solution are how far (δ, ω^max) move when the target moves
    /// within its 6-decimal rounding (±5e-7 per end): checked against re-solving at the four
    /// corner targets (first order, so to within a factor 2), δ and ω^max.
    #[test]
    fn rounding_half_widths_are_the_moves_of_the_solution_under_the_targets_rounding() {
        let t = PRINTED_C2_INTERVAL;
        let r = solve_c2(thesis_plant(), Gains::THESIS, W2Variant::Printed, t);
        let s = r.reproducing().next().expect("the printed solution");
        let (hd, hw) = s.rounding_half_width;
        let (mut md, mut mw) = (0.0f64, 0.0f64);
        for (a, b) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
            let moved = (t.0 + a * 5e-7, t.1 + b * 5e-7);
            let rm = solve_c2(thesis_plant(), Gains::THESIS, W2Variant::Printed, moved);
            let near = rm
                .solutions
                .iter()
                .min_by(|x, y| {
                    (x.delta - s.delta)
                        .abs()
                        .total_cmp(&(y.delta - s.delta).abs())
                })
                .expect("a solution at the moved target");
            md = md.max((near.delta - s.delta).abs());
            mw = mw.max((near.omega_max - s.omega_max).abs());
        }
        assert!(hd > 0.5 * md && hd < 2.0 * md, "δ: half {hd} vs moves {md}");
        assert!(
            hw > 0.5 * mw && hw < 2.0 * mw,
            "ω^max: half {hw} vs moves {mw}"
        );
    }
}
