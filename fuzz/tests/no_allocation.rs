//! The per-point path of the fuzzer never touches the heap: a counting global allocator proves it
//! for sample → Point → shared chain → every claim (headline and full value), and bounds the random
//! phase of a campaign to a few allocations per chunk of samples, none per sample.

use fuzz::claims::{Chain, Constants};
use fuzz::point::Point;
use fuzz::sampler::{Mode, sample};
use fuzz::{Budget, CLAIMS, Setup, Shard, claim, random_phase};
use rand::SeedableRng;

// The model's per-thread counting allocator (one file for every no-allocation test).
#[path = "../../model/tests/common/counting.rs"]
mod counting;
use counting::{Counting, count};

#[global_allocator]
static GLOBAL: Counting = Counting;

/// One test. The counter is per thread, so the random phase runs on a one-thread pool and is
/// counted there (inside `install`).
#[test]
fn the_per_point_path_does_not_allocate_and_the_random_phase_allocates_per_chunk() {
    per_point_path_does_not_allocate();
    random_phase_allocates_per_chunk_not_per_sample();
}

fn per_point_path_does_not_allocate() {
    let setup = Setup::thesis().unwrap();
    let k = Constants::new(&setup);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut acc = 0.0;
    // A warm-up pass first: one-time initialisations (lazily built statics) are not per point.
    let mut before = count();
    for i in 0..600 {
        if i == 300 {
            before = count();
        }
        let mode = [Mode::Uniform, Mode::Boundary, Mode::Premises][i % 3];
        for c in CLAIMS {
            let x = sample(&setup, c.domain, mode, &mut rng);
            let p = Point::new(&setup, &x);
            let chain = Chain::new(&k, &p);
            for w in [false, true] {
                acc += c.headline(&k, &p, w).ratio();
                let v = c.evaluate_with(&k, &p, &chain, w);
                acc += v.first_failing_step().map_or(0.0, |s| s.lhs);
            }
        }
    }
    let after = count();
    assert!(acc.is_finite() || acc.is_nan());
    assert_eq!(after - before, 0, "the per-point path allocated");
    // Negative control: the counter does see a heap allocation.
    let v: Vec<u8> = Vec::with_capacity(16);
    assert!(count() > after);
    drop(v);
}

/// A counter of the allocations of one random phase of claim `id` (seed `seed`) with `samples`
/// samples, run on a one-thread pool so that the per-thread counter sees all of it.
fn random_phase_allocations(id: &str, seed: u64) -> impl Fn(usize) -> usize {
    let setup = Setup::thesis().unwrap();
    let c = claim(id).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    move |samples: usize| {
        let budget = Budget {
            samples,
            ..Budget::default()
        };
        pool.install(|| {
            let before = count();
            let phase = random_phase(c, &setup, &budget, seed, false, Shard::WHOLE).unwrap();
            assert_eq!(phase.tried, samples);
            count() - before
        })
    }
}

fn random_phase_allocates_per_chunk_not_per_sample() {
    let run = random_phase_allocations("(6.40)", 1);
    run(128);
    let (small, large) = (run(128 * 4), run(128 * 40));
    // 36 more chunks of 128 samples (4,608 samples) cost a few allocations each, not one per sample.
    let per_extra_chunk = (large - small) as f64 / 36.0;
    assert!(per_extra_chunk <= 8.0, "{small} vs {large} allocations");
    // Not vacuous: the counter sees the campaign's own allocations on the pool's thread.
    assert!(small > 0, "no allocation counted in the random phase");
}

/// Within one chunk the random phase allocates nothing per sample: its two lists of worst points
/// are allocated once, with room for the trimming threshold (4 × keep + 1 before a trim), so a chunk
/// of 1 sample and a full chunk of 128 cost the same allocations. (6.23) has no premises, so
/// both lists receive every sample (a list with less room, or none, would grow mid-chunk).
#[test]
fn a_chunk_of_the_random_phase_allocates_the_same_for_1_and_128_samples() {
    assert!(claim("(6.23)").unwrap().premises.is_empty());
    let run = random_phase_allocations("(6.23)", 7);
    run(1);
    let (one, full) = (run(1), run(128));
    assert_eq!(
        one, full,
        "1 sample: {one} allocations, 128 samples: {full}"
    );
    // Not vacuous: the counter sees the chunk's own allocations (its lists among them).
    assert!(one > 0, "no allocation counted in the random phase");
}
