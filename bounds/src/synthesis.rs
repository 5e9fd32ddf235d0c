//! Search of the admissible gain set 𝒢 (Sec. 7.2) — and of the larger set the block criterion
//! admits (Sec. 8.2 (i)) — over a log-scale box of (k_p, k_v, k_R, k_ω): seeded random restarts,
//! each polished by Nelder–Mead, in parallel. The objective is the best admissibility score
//! over the multipliers, so infeasible gains are graded and "none found" comes with the margin.

use model::Gains;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use crate::quantities::{Analysis, W2Variant};
use crate::region::Criterion;
use crate::tuning::{admissibility_score, nelder_mead};

/// Minimal relative score (λ_min/‖·‖_F) for a point to count as admissible: three orders above
/// the ~1e-15 relative rounding of the matrix entries, so a confirmed point is not an artefact.
pub const FOUND_MARGIN: f64 = 1e-12;

/// Search settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SynthesisConfig {
    /// Lower corner of the gain box (k_p, k_v, k_R, k_ω).
    pub lower: [f64; 4],
    /// Upper corner.
    pub upper: [f64; 4],
    pub restarts: usize,
    pub seed: u64,
    pub variant: W2Variant,
    pub criterion: Criterion,
    /// Search κ of V = V1 + κV2 too.
    pub free_kappa: bool,
    /// Nelder–Mead iterations per restart.
    pub outer_iters: u64,
}

impl Default for SynthesisConfig {
    fn default() -> Self {
        SynthesisConfig {
            lower: [1e-2; 4],
            upper: [1e2; 4],
            restarts: 48,
            seed: 0,
            variant: W2Variant::WORKING,
            criterion: Criterion::Final,
            free_kappa: false,
            outer_iters: 250,
        }
    }
}

/// Best multipliers for fixed gains.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Multipliers {
    pub c1: f64,
    pub c2: f64,
    pub kappa: f64,
    /// The admissibility score (> 0 iff admissible).
    pub score: f64,
}

fn logistic(u: f64) -> f64 {
    1.0 / (1.0 + (-u).exp())
}

/// Maximises [`admissibility_score`] over c1 ∈ (0, √(m k_p)), c2 ∈ (0, √(λ_min(J) k_R)) (and
/// κ ∈ [1e-4, 1e4]): a 7×7(×5) grid, then Nelder–Mead.
pub fn best_multipliers(
    an: &Analysis,
    variant: W2Variant,
    criterion: Criterion,
    free_kappa: bool,
) -> Multipliers {
    let c1cap = (an.plant.mass * an.gains.kp).sqrt();
    let c2cap = (an.plant.j_min * an.gains.kr).sqrt();
    let map = |u: &[f64]| {
        let kappa = if free_kappa {
            (u[2].clamp(-1.0, 1.0) * 4.0 * std::f64::consts::LN_10).exp()
        } else {
            1.0
        };
        (c1cap * logistic(u[0]), c2cap * logistic(u[1]), kappa)
    };
    let cost = |u: &[f64]| {
        let (c1, c2, k) = map(u);
        -admissibility_score(an, c1, c2, k, variant, criterion)
    };
    let ks: &[f64] = if free_kappa {
        &[-0.75, -0.375, 0.0, 0.375, 0.75]
    } else {
        &[0.0]
    };
    let mut best = (vec![0.0; 2 + free_kappa as usize], f64::INFINITY);
    for i in 0..7 {
        for j in 0..7 {
            for &k in ks {
                let mut u = vec![-6.0 + 2.0 * i as f64, -6.0 + 2.0 * j as f64];
                if free_kappa {
                    u.push(k);
                }
                let c = cost(&u);
                if c < best.1 {
                    best = (u, c);
                }
            }
        }
    }
    let (u, c) = nelder_mead(cost, &best.0, 1.0, 150);
    let (u, c) = if c <= best.1 { (u, c) } else { best };
    let (c1, c2, kappa) = map(&u);
    Multipliers {
        c1,
        c2,
        kappa,
        score: -c,
    }
}

/// The search's answer.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SynthesisResult {
    pub config: SynthesisConfig,
    /// Admissible gains were found (score > 0).
    pub found: bool,
    pub best_gains: Gains,
    pub best: Multipliers,
}

/// Runs the search for the plant and parameters of `an` (its gains are ignored).
pub fn synthesize(an: &Analysis, cfg: &SynthesisConfig) -> SynthesisResult {
    let (lo, hi) = (cfg.lower.map(f64::ln), cfg.upper.map(f64::ln));
    let to_gains = |u: &[f64]| {
        let g: Vec<f64> = (0..4).map(|i| u[i].clamp(lo[i], hi[i]).exp()).collect();
        Gains {
            kp: g[0],
            kv: g[1],
            kr: g[2],
            kw: g[3],
        }
    };
    let eval = |u: &[f64]| {
        let mut a = *an;
        a.gains = to_gains(u);
        // Leaving the box is penalised by the distance, so the optimiser comes back.
        let out: f64 = (0..4)
            .map(|i| (lo[i] - u[i]).max(0.0) + (u[i] - hi[i]).max(0.0))
            .sum();
        (
            best_multipliers(&a, cfg.variant, cfg.criterion, cfg.free_kappa),
            out,
        )
    };
    let runs: Vec<(Vec<f64>, f64)> = (0..cfg.restarts)
        .into_par_iter()
        .map(|r| {
            let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed.wrapping_add(r as u64));
            let x0: Vec<f64> = (0..4).map(|i| rng.random_range(lo[i]..=hi[i])).collect();
            let cost = |u: &[f64]| {
                let (m, out) = eval(u);
                -m.score + out
            };
            let step = 0.15 * (hi[0] - lo[0]);
            nelder_mead(cost, &x0, step, cfg.outer_iters)
        })
        .collect();
    let (u, _) = runs
        .into_iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("at least one restart");
    let best_gains = to_gains(&u);
    let mut a = *an;
    a.gains = best_gains;
    let best = best_multipliers(&a, cfg.variant, cfg.criterion, cfg.free_kappa);
    // A positive score is confirmed in exact arithmetic on the matrices' f64 entries, and must
    // clear a relative margin well above rounding, or it is not reported as found.
    let confirmed = best.score > FOUND_MARGIN
        && crate::exact::certificate_is_pd(&a, &best, cfg.variant, cfg.criterion);
    SynthesisResult {
        config: *cfg,
        found: confirmed,
        best_gains,
        best,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::thesis_analysis;

    /// Nelder–Mead never returns a point worse than its start, and a start inside the gain box
    /// costs no penalty: the answer is at least as good as the first restart's random start.
    #[test]
    fn synthesis_is_at_least_as_good_as_its_start() {
        let an = thesis_analysis();
        // And the search moves: the score is what it climbs (a constant cost would leave every
        // start where it is).
        let mut improved = 0;
        for seed in 0..4 {
            let cfg = SynthesisConfig {
                restarts: 1,
                outer_iters: 30,
                seed,
                lower: [0.5, 0.5, 0.5, 0.05],
                upper: [20.0, 20.0, 20.0, 5.0],
                ..Default::default()
            };
            let r = synthesize(&an, &cfg);
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let x0: Vec<f64> = (0..4)
                .map(|i| {
                    rng.random_range(cfg.lower[i].ln()..=cfg.upper[i].ln())
                        .exp()
                })
                .collect();
            let mut a = an;
            a.gains = Gains {
                kp: x0[0],
                kv: x0[1],
                kr: x0[2],
                kw: x0[3],
            };
            let start = best_multipliers(&a, cfg.variant, cfg.criterion, cfg.free_kappa).score;
            assert!(
                r.best.score >= start - 1e-12,
                "seed {seed}: {} < start {start}",
                r.best.score
            );
            improved += usize::from(r.best.score > start + 1e-6 * start.abs().max(1.0));
            for (g, (lo, hi)) in [
                r.best_gains.kp,
                r.best_gains.kv,
                r.best_gains.kr,
                r.best_gains.kw,
            ]
            .into_iter()
            .zip(cfg.lower.into_iter().zip(cfg.upper))
            {
                assert!(lo * (1.0 - 1e-12) <= g && g <= hi * (1.0 + 1e-12));
            }
        }
        assert!(improved >= 3, "{improved} of 4 starts improved");
    }

    /// With κ free the seed grid spans κ ∈ 10^[−3, 3], and the answer is at least as good.
    #[test]
    fn best_multipliers_with_free_kappa_reach_the_ends_of_the_kappa_range() {
        let an = thesis_analysis();
        let v = W2Variant::Printed;
        for crit in [Criterion::Final, Criterion::Block] {
            let m = best_multipliers(&an, v, crit, true);
            for (c1, c2) in seed_grid(&an) {
                for kappa in [1e-3, 1e3] {
                    let s = admissibility_score(&an, c1, c2, kappa, v, crit);
                    assert!(
                        s <= m.score + 1e-12,
                        "{crit:?} κ {kappa}: {s} > {}",
                        m.score
                    );
                }
            }
        }
    }

    /// The best multipliers are at least as good as every point of the seed grid.
    #[test]
    fn best_multipliers_beat_their_seed_grid() {
        let an = thesis_analysis();
        let v = W2Variant::Printed;
        for crit in [Criterion::Final, Criterion::Block] {
            let m = best_multipliers(&an, v, crit, false);
            for (c1, c2) in seed_grid(&an) {
                let s = admissibility_score(&an, c1, c2, 1.0, v, crit);
                assert!(
                    s <= m.score + 1e-12,
                    "{crit:?} ({c1}, {c2}): {s} > {}",
                    m.score
                );
            }
        }
    }

    /// The 7 × 7 seed grid of `best_multipliers`: c_i = cap_i · logistic(−6 + 2k), k = 0, …, 6.
    fn seed_grid(an: &Analysis) -> Vec<(f64, f64)> {
        let c1cap = (an.plant.mass * an.gains.kp).sqrt();
        let c2cap = (an.plant.j_min * an.gains.kr).sqrt();
        (0..7)
            .flat_map(|i| (0..7).map(move |j| (i, j)))
            .map(|(i, j)| {
                (
                    c1cap * logistic(-6.0 + 2.0 * i as f64),
                    c2cap * logistic(-6.0 + 2.0 * j as f64),
                )
            })
            .collect()
    }

    #[test]
    fn synthesis_is_deterministic_and_scores_its_answer() {
        let an = thesis_analysis();
        let cfg = SynthesisConfig {
            restarts: 2,
            outer_iters: 15,
            ..Default::default()
        };
        let a = synthesize(&an, &cfg);
        let b = synthesize(&an, &cfg);
        assert_eq!(a, b);
        let mut check = an;
        check.gains = a.best_gains;
        let s = admissibility_score(
            &check,
            a.best.c1,
            a.best.c2,
            a.best.kappa,
            cfg.variant,
            cfg.criterion,
        );
        assert!((s - a.best.score).abs() < 1e-12);
        assert!(!a.found || s > FOUND_MARGIN);
    }

    #[test]
    fn best_multipliers_are_no_worse_than_a_grid() {
        // The inner search against an independent 30×30(×3) grid over the same box, on the thesis
        // gains and on gains where the block criterion with free κ is nearly met.
        let an = thesis_analysis();
        let near = Gains {
            kp: 0.0119,
            kv: 0.1229,
            kr: 2.626,
            kw: 0.2911,
        };
        for gains in [Gains::THESIS, near] {
            let mut a = an;
            a.gains = gains;
            for (c, kf) in [
                (Criterion::Final, false),
                (Criterion::Block, false),
                (Criterion::Block, true),
            ] {
                let m = best_multipliers(&a, W2Variant::Rederived, c, kf);
                let (c1cap, c2cap) = (
                    (a.plant.mass * a.gains.kp).sqrt(),
                    (a.plant.j_min * a.gains.kr).sqrt(),
                );
                let kappas: &[f64] = if kf { &[0.01, 1.0, 100.0] } else { &[1.0] };
                for i in 1..30 {
                    for j in 1..30 {
                        for &k in kappas {
                            let s = admissibility_score(
                                &a,
                                c1cap * i as f64 / 30.0,
                                c2cap * j as f64 / 30.0,
                                k,
                                W2Variant::Rederived,
                                c,
                            );
                            assert!(
                                s <= m.score + 1e-9,
                                "{c:?} κ {kf}: grid {s} > search {}",
                                m.score
                            );
                        }
                    }
                }
            }
        }
    }

    /// The search starts from the best seed-grid point, so it ends no worse than any of them —
    /// also on gains where a Nelder–Mead run from the centre of the box (u = 0) ends lower than
    /// the grid's best (two found by a seeded sweep over random gains; the re-derived W2, block
    /// criterion, κ fixed and free).
    #[test]
    fn best_multipliers_beat_the_seed_grid_where_the_centre_start_does_not() {
        let an = thesis_analysis();
        let cases = [
            (
                Gains {
                    kp: 0.0339,
                    kv: 0.818,
                    kr: 12.52,
                    kw: 72.45,
                },
                false,
            ),
            (
                Gains {
                    kp: 0.3565,
                    kv: 25.08,
                    kr: 12.66,
                    kw: 37.85,
                },
                true,
            ),
        ];
        let v = W2Variant::Rederived;
        for (gains, free_kappa) in cases {
            let mut a = an;
            a.gains = gains;
            let m = best_multipliers(&a, v, Criterion::Block, free_kappa);
            let kappas: &[f64] = if free_kappa {
                &[-0.75, -0.375, 0.0, 0.375, 0.75]
            } else {
                &[0.0]
            };
            for (c1, c2) in seed_grid(&a) {
                for &k in kappas {
                    let kappa = (k * 4.0 * std::f64::consts::LN_10).exp();
                    let s = admissibility_score(&a, c1, c2, kappa, v, Criterion::Block);
                    assert!(
                        s <= m.score + 1e-12,
                        "{gains:?} ({c1}, {c2}, {kappa}): {s} > {}",
                        m.score
                    );
                }
            }
        }
    }
}
