//! Sec. 8.2 (ii): choosing (c1, c2) — and, for the generalisation V = V1 + κV2, κ — for given
//! gains. A coarse grid locates the basin, Nelder–Mead (argmin) polishes it. The box is mapped
//! through a logistic transform, so every point the optimiser visits is strictly inside it.

use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;
use nalgebra::Matrix2;
use serde::Serialize;

use crate::linalg::{lambda_min2, lambda_min4};
use crate::quantities::{Analysis, W2Variant};
use crate::region::Criterion;

struct Objective<F: Fn(&[f64]) -> f64>(F);

impl<F: Fn(&[f64]) -> f64> CostFunction for Objective<F> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Self::Param) -> Result<f64, Error> {
        let v = (self.0)(p);
        Ok(if v.is_finite() { v } else { f64::MAX })
    }
}

/// Minimises `f` by Nelder–Mead from `x0` with an axis simplex of size `step`.
pub fn nelder_mead(
    f: impl Fn(&[f64]) -> f64,
    x0: &[f64],
    step: f64,
    max_iters: u64,
) -> (Vec<f64>, f64) {
    let mut simplex = vec![x0.to_vec()];
    for i in 0..x0.len() {
        let mut p = x0.to_vec();
        p[i] += step;
        simplex.push(p);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-12)
        .expect("valid tolerance");
    let fallback = (x0.to_vec(), f(x0));
    match Executor::new(Objective(&f), solver)
        .configure(|s| s.max_iters(max_iters))
        .run()
    {
        Ok(res) => {
            let st = res.state();
            match st.get_best_param() {
                Some(p) => (p.clone(), st.get_best_cost()),
                None => fallback,
            }
        }
        Err(_) => fallback,
    }
}

fn logistic(u: f64) -> f64 {
    1.0 / (1.0 + (-u).exp())
}

fn logit(t: f64) -> f64 {
    (t / (1.0 - t)).ln()
}

/// The k-th of `grid` seeds along one axis of the search box: the logit of the centre (k + ½)/grid
/// of the k-th of `grid` equal cells, so the seeds map (by [`logistic`]) onto the cell centres.
fn grid_seed(k: usize, grid: usize) -> f64 {
    logit((k as f64 + 0.5) / grid as f64)
}

/// A tuned choice of multipliers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Tuning {
    pub criterion: Criterion,
    pub c1: f64,
    pub c2: f64,
    /// κ of V = V1 + κV2 (1 unless κ was free).
    pub kappa: f64,
    /// The maximised objective: the (6.11) margin 4λ_min(W1)λ_min(W2) − ‖W̃‖² for
    /// [`Criterion::Final`], λ_min(M) for [`Criterion::Block`].
    pub objective: f64,
    /// Whether the criterion holds at the optimum.
    pub holds: bool,
}

/// Scale-free admissibility score at (c1, c2, κ): the minimum over the matrices the criterion needs
/// of λ_min(X)/‖X‖_F ∈ [−1, 1]. Positive iff V is positive definite ((6.57): M11, M21 ≻ 0) and
/// the criterion certifies V̇ < 0. Continuous, so it grades infeasible gains too.
pub fn admissibility_score(
    an: &Analysis,
    c1: f64,
    c2: f64,
    kappa: f64,
    variant: W2Variant,
    criterion: Criterion,
) -> f64 {
    let rel = |m: Matrix2<f64>| lambda_min2(&m) / m.norm();
    let v_pd = rel(an.m11(c1)).min(rel(an.m21(c2)));
    let cert = match criterion {
        Criterion::Final => {
            let f = an.final_condition_weighted(c1, c2, variant, kappa);
            let q = crate::region::sec65_matrix(f.lambda_min_w1, f.w_tilde_norm, f.lambda_min_w2);
            rel(q)
        }
        Criterion::Block => {
            let m = an.block_matrix_weighted(c1, c2, variant, kappa);
            lambda_min4(&m) / m.norm()
        }
    };
    v_pd.min(cert)
}

/// The raw objective of [`Tuning::objective`].
fn raw_objective(
    an: &Analysis,
    c1: f64,
    c2: f64,
    kappa: f64,
    variant: W2Variant,
    criterion: Criterion,
) -> f64 {
    match criterion {
        Criterion::Final => an.final_condition_weighted(c1, c2, variant, kappa).margin,
        Criterion::Block => lambda_min4(&an.block_matrix_weighted(c1, c2, variant, kappa)),
    }
}

/// The (c1, c2) box searched: for [`Criterion::Final`] the admissible intervals (6.8)–(6.10)
/// (None when one is empty); for [`Criterion::Block`] only V ≻ 0, i.e. c1 < √(m k_p),
/// c2 < √(λ_min(J) k_R) (M ≻ 0 already forces W1, W2 ≻ 0).
pub fn search_box(
    an: &Analysis,
    variant: W2Variant,
    criterion: Criterion,
) -> Option<[(f64, f64); 2]> {
    match criterion {
        Criterion::Final => {
            let c1 = an.c1_interval().ok()?;
            let c2 = an.c2_interval(variant).ok()?;
            Some([(0.0, c1.upper), (c2.lower, c2.upper)])
        }
        Criterion::Block => Some([
            (0.0, (an.plant.mass * an.gains.kp).sqrt()),
            (0.0, (an.plant.j_min * an.gains.kr).sqrt()),
        ]),
    }
}

/// Maximises the criterion's objective over (c1, c2) in [`search_box`], with κ = 1 or free
/// (κ ∈ [1e-4, 1e4], log scale). `grid` points per axis seed the local search.
pub fn tune(
    an: &Analysis,
    variant: W2Variant,
    criterion: Criterion,
    free_kappa: bool,
    grid: usize,
) -> Option<Tuning> {
    let bx = search_box(an, variant, criterion)?;
    let map = |u: &[f64]| {
        let c1 = bx[0].0 + (bx[0].1 - bx[0].0) * logistic(u[0]);
        let c2 = bx[1].0 + (bx[1].1 - bx[1].0) * logistic(u[1]);
        let kappa = if free_kappa {
            (u[2].clamp(-1.0, 1.0) * 4.0 * std::f64::consts::LN_10).exp()
        } else {
            1.0
        };
        (c1, c2, kappa)
    };
    let cost = |u: &[f64]| {
        let (c1, c2, k) = map(u);
        -raw_objective(an, c1, c2, k, variant, criterion)
    };
    let kappas: Vec<f64> = if free_kappa {
        (-4..=4).map(|i| i as f64 / 4.0).collect()
    } else {
        vec![0.0]
    };
    let mut best = (vec![0.0; if free_kappa { 3 } else { 2 }], f64::INFINITY);
    for i in 0..grid {
        for j in 0..grid {
            for &uk in &kappas {
                let mut u = vec![grid_seed(i, grid), grid_seed(j, grid)];
                if free_kappa {
                    u.push(uk);
                }
                let c = cost(&u);
                if c < best.1 {
                    best = (u, c);
                }
            }
        }
    }
    let (u, c) = nelder_mead(cost, &best.0, 0.5, 400);
    let (u, c) = if c <= best.1 { (u, c) } else { best };
    let (c1, c2, kappa) = map(&u);
    let objective = -c;
    let holds = match criterion {
        Criterion::Final => an.final_condition_weighted(c1, c2, variant, kappa).holds,
        Criterion::Block => objective > 0.0,
    };
    Some(Tuning {
        criterion,
        c1,
        c2,
        kappa,
        objective,
        holds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::thesis_analysis;

    #[test]
    fn logit_inverts_logistic() {
        for u in [-6.0, -1.5, 0.0, 0.3, 4.0] {
            assert!((logit(logistic(u)) - u).abs() < 1e-9, "{u}");
        }
    }

    /// The score is scale-free: each matrix enters as λ_min(X)/‖X‖_F (here the block matrix M of
    /// the Block criterion, which binds where M is indefinite).
    #[test]
    fn the_block_score_is_lambda_min_over_the_frobenius_norm() {
        let an = thesis_analysis();
        let v = W2Variant::Printed;
        let (c1, c2) = (0.7, 0.05);
        let rel2 = |m: Matrix2<f64>| m.symmetric_eigenvalues().min() / m.norm();
        let m = an.block_matrix_weighted(c1, c2, v, 1.0);
        let rel4 = m.symmetric_eigen().eigenvalues.min() / m.norm();
        let want = rel2(an.m11(c1)).min(rel2(an.m21(c2))).min(rel4);
        let got = admissibility_score(&an, c1, c2, 1.0, v, Criterion::Block);
        assert!(rel4 < 0.0 && (got - want).abs() < 1e-12, "{got} vs {want}");
        assert!((-1.0..=1.0).contains(&got));
    }

    /// With κ free, the tuner's answer is at least its own seed grid, which spans κ ∈ [1e-4, 1e4].
    #[test]
    fn tune_with_free_kappa_reaches_the_ends_of_the_kappa_range() {
        let an = thesis_analysis();
        let v = W2Variant::Printed;
        let grid = 7;
        for crit in [Criterion::Final, Criterion::Block] {
            let t = tune(&an, v, crit, true, grid).unwrap();
            let bx = search_box(&an, v, crit).unwrap();
            for i in 0..grid {
                for j in 0..grid {
                    let s = |k: usize| (k as f64 + 0.5) / grid as f64;
                    let c1 = bx[0].0 + (bx[0].1 - bx[0].0) * s(i);
                    let c2 = bx[1].0 + (bx[1].1 - bx[1].0) * s(j);
                    for kappa in [1e-4, 1e4] {
                        let o = raw_objective(&an, c1, c2, kappa, v, crit);
                        assert!(
                            o <= t.objective + 1e-9 * o.abs().max(1.0),
                            "{crit:?} κ {kappa}: {o} > {}",
                            t.objective
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn nelder_mead_finds_quadratic_minimum() {
        let (x, f) = nelder_mead(
            |p| (p[0] - 1.0).powi(2) + 3.0 * (p[1] + 2.0).powi(2),
            &[0.0, 0.0],
            0.5,
            500,
        );
        assert!((x[0] - 1.0).abs() < 1e-5 && (x[1] + 2.0).abs() < 1e-5 && f < 1e-9);
    }

    /// The seeds map onto the centres of `grid` equal cells: finite, increasing, symmetric about 0.
    #[test]
    fn grid_seeds_are_the_cell_centres() {
        for grid in [1, 4, 9] {
            let seeds: Vec<f64> = (0..grid).map(|k| grid_seed(k, grid)).collect();
            for (k, s) in seeds.iter().enumerate() {
                let centre = (k as f64 + 0.5) / grid as f64;
                assert!((logistic(*s) - centre).abs() < 1e-12, "{grid}: {k} → {s}");
                assert!((s + seeds[grid - 1 - k]).abs() < 1e-12);
            }
            assert!(seeds.windows(2).all(|w| w[0] < w[1]));
        }
    }

    /// The box is (6.8)–(6.10)'s intervals for the final condition and V ≻ 0's for the block one,
    /// and the tuned (c1, c2) lies inside it.
    #[test]
    fn the_search_box_is_the_admissible_set_and_the_tuned_point_is_in_it() {
        let an = thesis_analysis();
        let v = W2Variant::Printed;
        let (c1, c2) = (an.c1_interval().unwrap(), an.c2_interval(v).unwrap());
        let want_final = [(0.0, c1.upper), (c2.lower, c2.upper)];
        assert_eq!(search_box(&an, v, Criterion::Final), Some(want_final));
        let (m, kp, jmin, kr) = (an.plant.mass, an.gains.kp, an.plant.j_min, an.gains.kr);
        let want_block = [(0.0, (m * kp).sqrt()), (0.0, (jmin * kr).sqrt())];
        assert_eq!(search_box(&an, v, Criterion::Block), Some(want_block));
        for (criterion, bx) in [
            (Criterion::Final, want_final),
            (Criterion::Block, want_block),
        ] {
            let t = tune(&an, v, criterion, false, 5).unwrap();
            assert!(
                bx[0].0 <= t.c1 && t.c1 <= bx[0].1,
                "{criterion:?}: c1 = {}",
                t.c1
            );
            assert!(
                bx[1].0 <= t.c2 && t.c2 <= bx[1].1,
                "{criterion:?}: c2 = {}",
                t.c2
            );
        }
    }

    #[test]
    fn tuned_optimum_is_no_worse_than_a_fine_grid() {
        // Independent check of the optimiser: a 60×60 grid over the same box never beats it.
        let an = thesis_analysis();
        for criterion in [Criterion::Final, Criterion::Block] {
            let t = tune(&an, W2Variant::Printed, criterion, false, 9).unwrap();
            let bx = search_box(&an, W2Variant::Printed, criterion).unwrap();
            let n = 60;
            for i in 1..n {
                for j in 1..n {
                    let c1 = bx[0].0 + (bx[0].1 - bx[0].0) * i as f64 / n as f64;
                    let c2 = bx[1].0 + (bx[1].1 - bx[1].0) * j as f64 / n as f64;
                    let v = raw_objective(&an, c1, c2, 1.0, W2Variant::Printed, criterion);
                    assert!(
                        v <= t.objective + 1e-9 * t.objective.abs().max(1.0),
                        "{criterion:?}: grid {v} > tuned {}",
                        t.objective
                    );
                }
            }
        }
    }

    #[test]
    fn score_is_positive_exactly_when_criterion_holds() {
        let an = thesis_analysis();
        for &(c1, c2) in &[(0.1, 0.2), (0.3, 0.19), (0.01, 0.001), (1.0, 0.5)] {
            let s = admissibility_score(&an, c1, c2, 1.0, W2Variant::Printed, Criterion::Block);
            let holds = an.block_criterion(c1, c2, W2Variant::Printed).holds
                && lambda_min2(&an.m11(c1)) > 0.0
                && lambda_min2(&an.m21(c2)) > 0.0;
            assert_eq!(s > 0.0, holds);
            let s = admissibility_score(&an, c1, c2, 1.0, W2Variant::Printed, Criterion::Final);
            let holds = an.final_condition(c1, c2, W2Variant::Printed).holds
                && lambda_min2(&an.m11(c1)) > 0.0
                && lambda_min2(&an.m21(c2)) > 0.0;
            assert_eq!(s > 0.0, holds);
        }
    }
}
