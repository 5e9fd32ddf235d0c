//! One full bound evaluation of the fuzzer: sample a state of 𝒟 → R_d → exact V̇1, V̇2 by dual
//! numbers → every claim of the proof chain, each with all its intermediate steps (the chain
//! computed once per point and shared); the same with headlines only (what the engine's random phase
//! and searches evaluate); and both at full throughput on all cores.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use fuzz::claims::{Chain, Constants, Headline, Value};
use fuzz::point::Point;
use fuzz::sampler::{Domain, Mode, sample};
use fuzz::{CLAIMS, Setup};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// sample → Point (flow, norms) → the shared chain → every claim with its steps; returns a
/// checksum so nothing is optimised away.
fn full_evaluation(k: &Constants, rng: &mut ChaCha8Rng) -> f64 {
    let setup = k.setup();
    let x = sample(setup, Domain::Region, Mode::Uniform, rng);
    let p = Point::new(setup, &x);
    let chain = Chain::new(k, &p);
    // One buffer for the 32 values (the headline placeholder is overwritten by each claim).
    let mut v = Value::from_headline(Headline {
        lhs: 0.0,
        rhs: 0.0,
        relation: fuzz::Relation::Le,
    });
    CLAIMS
        .iter()
        .filter(|c| c.domain == Domain::Region)
        .map(|c| {
            c.evaluate_into(k, &p, &chain, false, &mut v);
            black_box(&v).ratio()
        })
        .sum()
}

/// sample → Point → every claim's headline (lhs, rhs; no steps).
fn headline_evaluation(k: &Constants, rng: &mut ChaCha8Rng) -> f64 {
    let setup = k.setup();
    let x = sample(setup, Domain::Region, Mode::Uniform, rng);
    let p = Point::new(setup, &x);
    CLAIMS
        .iter()
        .filter(|c| c.domain == Domain::Region)
        .map(|c| c.headline(k, &p, false).ratio())
        .sum()
}

fn throughput(k: &Constants, batch: usize, eval: fn(&Constants, &mut ChaCha8Rng) -> f64) -> f64 {
    (0..batch / 1000)
        .into_par_iter()
        .map(|chunk| {
            let mut rng = ChaCha8Rng::seed_from_u64(chunk as u64);
            (0..1000).map(|_| eval(k, &mut rng)).sum::<f64>()
        })
        .sum::<f64>()
}

fn bound_evaluation(c: &mut Criterion) {
    let setup = Setup::thesis().expect("thesis setup");
    let k = Constants::new(&setup);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    c.bench_function("fuzz_full_bound_evaluation", |b| {
        b.iter(|| full_evaluation(black_box(&k), &mut rng))
    });
    c.bench_function("fuzz_headline_evaluation", |b| {
        b.iter(|| headline_evaluation(black_box(&k), &mut rng))
    });

    let batch = 20_000usize;
    let mut group = c.benchmark_group("fuzz_throughput");
    group.throughput(Throughput::Elements(batch as u64));
    group.sample_size(10);
    group.bench_function("all_cores", |b| {
        b.iter(|| throughput(&k, batch, full_evaluation))
    });
    group.bench_function("all_cores_headline", |b| {
        b.iter(|| throughput(&k, batch, headline_evaluation))
    });
    group.finish();
}

criterion_group!(benches, bound_evaluation);
criterion_main!(benches);
