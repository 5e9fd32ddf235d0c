//! The choice of P (issue 14): Q = diag(q_p I₃, q_v I₃, q_η I₃, q_ω I₃) of the shifted Lyapunov equation
//! searched by block weights, to make the certified region large.
//!
//! The objective is a cheap, computed proxy of what the branch-and-bound will certify: for the whitened
//! loop h of P, the margin μ₀ − λ of N + Nᵀ + λI at hover (N = Dh(0)) against the growth rate k of the
//! interval enclosure of Dh over the cube [−r₀, r₀]¹² (the quantity that decides whether a box closes),
//! so √c ≈ (μ₀ − λ)/k; the score is the log volume of {V ≤ c}, 6 log c − ½ log det P. Grid over
//! log₁₀(q_v, q_η, q_ω) ∈ {−2, …, 2}³ with q_p = 1 (the region does not depend on the scale of Q), then a
//! pattern search with halving steps. Only the choice of P depends on this proxy; what is certified is
//! decided by the branch-and-bound and re-checked by the checker.

use model::chart::ChartLoop;
use model::interval::interval;
use nalgebra::SymmetricEigen;

use super::imat::{Mat, midpoint_and_radius, perron_vector, radius_diagonal};
use super::lyapunov::{slowest_rate, solve_lyapunov};
use super::whitened::Whitened;

/// The cube half-width (whitened) at which the enclosure growth is measured.
const R0: f64 = 1e-4;

/// Q's diagonal for block weights (q_p, q_v, q_η, q_ω).
pub fn q_of_blocks(q: [f64; 4]) -> [f64; 12] {
    std::array::from_fn(|i| q[i / 3])
}

/// The proxy score (log volume of the predicted certified set) of Q = diag(q), or `None` if P fails.
pub fn score(
    chart: &ChartLoop,
    a: &Mat,
    q: &[f64; 12],
    shift_fraction: f64,
    lambda_fraction: f64,
) -> Option<f64> {
    let alpha = shift_fraction * slowest_rate(a).max(0.0);
    let qm = Mat::from_diagonal(&nalgebra::SVector::from(*q));
    let p = solve_lyapunov(&(a + Mat::identity() * alpha), &qm)?;
    let l = nalgebra::Cholesky::new(p)?.l();
    let eig = SymmetricEigen::new(p).eigenvalues;
    let lambda = lambda_fraction * (2.0 * alpha + qm.diagonal().min() / eig.max());
    let w = Whitened {
        chart,
        lt: l.transpose(),
    };
    let zero = [model::interval::point(0.0); 12];
    let n = w.dh_enclosure(&zero).ok()?;
    let nm = Mat::from_fn(|i, j| n[i][j].mid());
    let mu0 = -SymmetricEigen::new(nm + nm.transpose()).eigenvalues.max();
    let cube = [interval(-R0, R0)?; 12];
    let d = w.dh_enclosure(&cube).ok()?;
    let s: model::chart::IntervalMatrix =
        std::array::from_fn(|i| std::array::from_fn(|j| d[i][j] + d[j][i]));
    let (_, r) = midpoint_and_radius(&s);
    let k = radius_diagonal(&r, &perron_vector(&r))
        .iter()
        .fold(0.0f64, |m, x| m.max(*x))
        / R0;
    let margin = mu0 - lambda;
    if !(margin > 0.0 && k > 0.0 && k.is_finite()) {
        return None;
    }
    let c = (margin / k).powi(2);
    Some(6.0 * c.ln() - 0.5 * eig.iter().map(|x| x.ln()).sum::<f64>())
}

/// The block weights with the best proxy score (grid, then pattern search), and the score.
pub fn search_q(
    chart: &ChartLoop,
    a: &Mat,
    shift_fraction: f64,
    lambda_fraction: f64,
) -> Option<([f64; 4], f64)> {
    let eval = |lg: [f64; 3]| {
        let q = [1.0, 10f64.powf(lg[0]), 10f64.powf(lg[1]), 10f64.powf(lg[2])];
        score(chart, a, &q_of_blocks(q), shift_fraction, lambda_fraction)
    };
    let mut best: Option<([f64; 3], f64)> = None;
    for i in -2..=2 {
        for j in -2..=2 {
            for k in -2..=2 {
                let lg = [i as f64, j as f64, k as f64];
                if let Some(s) = eval(lg)
                    && best.is_none_or(|(_, b)| s > b)
                {
                    best = Some((lg, s));
                }
            }
        }
    }
    let (mut lg, mut s) = best?;
    let mut step = 0.5;
    while step >= 0.125 {
        let mut improved = false;
        for dim in 0..3 {
            for sign in [-1.0, 1.0] {
                let mut t = lg;
                t[dim] += sign * step;
                if let Some(v) = eval(t)
                    && v > s
                {
                    (lg, s, improved) = (t, v, true);
                }
            }
        }
        if !improved {
            step /= 2.0;
        }
    }
    Some((
        [1.0, 10f64.powf(lg[0]), 10f64.powf(lg[1]), 10f64.powf(lg[2])],
        s,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certify::CertifyOptions;
    use model::{HoverController, Reference};

    fn thesis_loop() -> (ChartLoop, Mat) {
        let c = HoverController::thesis();
        let chart = ChartLoop::new(&c, &Reference::hover_at(nalgebra::Vector3::zeros()));
        let a = ChartLoop::midpoint(&chart.jacobian_at_hover().unwrap());
        (chart, a)
    }

    #[test]
    fn the_score_does_not_depend_on_the_scale_of_q() {
        // Q → tQ scales P by t: c by t and det P by t¹², so 6 log c − ½ log det P is unchanged
        // (up to the growth rate measured at a fixed whitened radius: linear at R0 = 1e-4).
        let (chart, a) = thesis_loop();
        let o = CertifyOptions::default();
        let q = q_of_blocks([1.0, 7.499, 1000.0, 133.35]);
        let s1 = score(&chart, &a, &q, o.shift_fraction, o.lambda_fraction).expect("a score");
        let q100 = q.map(|x| 100.0 * x);
        let s100 = score(&chart, &a, &q100, o.shift_fraction, o.lambda_fraction).expect("a score");
        assert!(s1.is_finite() && (s1 - s100).abs() < 1e-3, "{s1} vs {s100}");
        // Negative control: the score does tell two shapes of Q apart.
        let flat = score(&chart, &a, &[1.0; 12], o.shift_fraction, o.lambda_fraction).unwrap();
        assert!((flat - s1).abs() > 0.1, "{flat} vs {s1}");
    }

    /// The proxy's λ is the decay V must show: demanding a faster one (a larger λ fraction) shrinks
    /// the predicted region, never enlarges it — with and without the shift α.
    #[test]
    fn a_faster_demanded_decay_lowers_the_score() {
        let (chart, a) = thesis_loop();
        let q = q_of_blocks([1.0, 7.499, 1000.0, 133.35]);
        for shift in [0.0, 0.5] {
            let at = |lf: f64| score(&chart, &a, &q, shift, lf).expect("a score");
            let (none, half) = (at(0.0), at(0.5));
            assert!(half < none, "shift {shift}: {half} ≥ {none}");
            // A decay faster than the loop's own margin μ₀ at hover predicts no region at all.
            assert_eq!(score(&chart, &a, &q, shift, 1e3), None, "shift {shift}");
        }
    }

    #[test]
    fn search_q_is_at_least_as_good_as_every_grid_point() {
        let (chart, a) = thesis_loop();
        let o = CertifyOptions::default();
        let (q, best) = search_q(&chart, &a, o.shift_fraction, o.lambda_fraction).expect("a Q");
        let again = score(
            &chart,
            &a,
            &q_of_blocks(q),
            o.shift_fraction,
            o.lambda_fraction,
        );
        assert!(again.is_some_and(|s| (s - best).abs() <= 1e-9 * best.abs().max(1.0)));
        // The pattern search ends where no step of its finest size (⅛ in log₁₀ of q_v, q_η, q_ω)
        // improves the score: a local maximum on its lattice, not wherever its steps ran out.
        let lg = [q[1].log10(), q[2].log10(), q[3].log10()];
        for dim in 0..3 {
            for sign in [-1.0, 1.0] {
                let mut t = lg;
                t[dim] += sign * 0.125;
                let g = [1.0, 10f64.powf(t[0]), 10f64.powf(t[1]), 10f64.powf(t[2])];
                let s = score(
                    &chart,
                    &a,
                    &q_of_blocks(g),
                    o.shift_fraction,
                    o.lambda_fraction,
                );
                assert!(s.is_none_or(|s| s <= best), "{g:?}: {s:?} > {best}");
            }
        }
        for i in -2..=2 {
            for j in -2..=2 {
                for k in -2..=2 {
                    let g = [
                        1.0,
                        10f64.powf(i as f64),
                        10f64.powf(j as f64),
                        10f64.powf(k as f64),
                    ];
                    if let Some(s) = score(
                        &chart,
                        &a,
                        &q_of_blocks(g),
                        o.shift_fraction,
                        o.lambda_fraction,
                    ) {
                        assert!(s <= best, "grid point {g:?}: {s} > {best}");
                    }
                }
            }
        }
    }
}
