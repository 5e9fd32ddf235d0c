//! Exploration of the gain synthesis (Sec. 8.2) on the thesis platform with the parameters that
//! reproduce Sec. 7.2: the four searches ((6.11) and the block criterion, κ = 1 and κ free) with their
//! wall time, and the exact positive-definiteness certificate of one marginal block-criterion candidate.
//! `cargo run --release -p bounds --example explore_synthesis`.

use bounds::exact::certificate_is_pd;
use bounds::linalg::lambda_min4;
use bounds::region::Criterion;
use bounds::synthesis::{Multipliers, SynthesisConfig, synthesize};
use bounds::{Analysis, AnalysisParams, PlantConstants, W2Variant};
use model::{Gains, Platform};

fn thesis_analysis() -> Analysis {
    Analysis::new(
        PlantConstants::from_platform(&Platform::thesis_quadrotor()).expect("rank F2 = 3"),
        Gains::THESIS,
        AnalysisParams::thesis_reproduction(),
    )
}

/// A block-criterion candidate found by the κ-free synthesis, close to the boundary: λ_min of the
/// block matrix is tiny, so the floating-point and the exact rational verdicts are worth comparing.
fn marginal_block_candidate() {
    let mut an = thesis_analysis();
    an.gains = Gains {
        kp: 0.011931844795178715,
        kv: 0.12291484950375613,
        kr: 2.6259253584593156,
        kw: 0.29112784179669743,
    };
    let m = Multipliers {
        c1: 0.011853337560818404,
        c2: 0.12573389930379175,
        kappa: 7560.352035962854,
        score: 0.0,
    };
    let lm = lambda_min4(&an.block_matrix_weighted(m.c1, m.c2, W2Variant::WORKING, m.kappa));
    println!(
        "marginal block candidate: exact PD {} , lambda_min {lm:e}",
        certificate_is_pd(&an, &m, W2Variant::WORKING, Criterion::Block)
    );
}

fn explore_synthesis() {
    let an = thesis_analysis();
    for (c, k) in [
        (Criterion::Final, false),
        (Criterion::Block, false),
        (Criterion::Block, true),
        (Criterion::Final, true),
    ] {
        let t = std::time::Instant::now();
        let cfg = SynthesisConfig {
            criterion: c,
            free_kappa: k,
            ..Default::default()
        };
        let r = synthesize(&an, &cfg);
        println!(
            "{c:?} κ free = {k}: gains {:?} multipliers {:?} found = {} in {:?}",
            r.best_gains,
            r.best,
            r.found,
            t.elapsed()
        );
    }
}

fn main() {
    marginal_block_candidate();
    explore_synthesis();
}
