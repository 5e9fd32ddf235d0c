//! The sampled level the certified one is compared with (issue 14): the largest c at which N uniform
//! samples of {V ≤ c} (the same V = ‖y‖², the same closed loop with saturation) show no V̇ ≥ 0, found
//! by bracketing and bisection on log c.
//!
//! The samples of level c are √c · u_i for one seeded set of N uniform points u_i of the unit ball of
//! y (a Gaussian direction times U^{1/12}): uniform in {V ≤ c} for every c, and the same points at every
//! step of the bisection. They are drawn in chunks of [`CHUNK`] with one ChaCha stream per chunk, so the
//! answer does not depend on the number of threads. This is evidence from samples (not a proof); it is
//! what the certified level is measured against.

use nalgebra::SVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal, Uniform};
use rayon::prelude::*;
use serde::Serialize;

use super::whitened::Whitened;

/// Samples per RNG stream.
pub const CHUNK: usize = 4096;

/// How to sample.
#[derive(Clone, Debug, PartialEq)]
pub struct SamplingOptions {
    /// N, the samples of {V ≤ c} at each tested level.
    pub samples: usize,
    /// The seed of the sample set.
    pub seed: u64,
    /// Bisection steps on log c after bracketing (×4 steps).
    pub bisection_steps: usize,
}

impl Default for SamplingOptions {
    fn default() -> Self {
        SamplingOptions {
            samples: 1_000_000,
            seed: 1,
            bisection_steps: 10,
        }
    }
}

/// The sampled level.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SampledLevel {
    /// The largest tested c at which no sample showed V̇ ≥ 0.
    pub c: f64,
    /// The smallest tested c at which a sample showed V̇ ≥ 0 (the bracket's other end).
    pub c_violated: f64,
    /// N.
    pub samples: usize,
    /// The seed.
    pub seed: u64,
}

/// The unit-ball sample set's chunk `k`.
fn chunk_points(seed: u64, k: usize, n: usize) -> impl Iterator<Item = SVector<f64, 12>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(k as u64);
    let u = Uniform::new(0.0f64, 1.0).expect("valid range");
    let len = CHUNK.min(n - k * CHUNK);
    (0..len).map(move |_| {
        let g = SVector::<f64, 12>::from_fn(|_, _| StandardNormal.sample(&mut rng));
        g.normalize() * u.sample(&mut rng).powf(1.0 / 12.0)
    })
}

/// Whether some sample of {V ≤ c} has V̇ = 2yᵀh(y) ≥ 0 (or a non-finite V̇).
pub fn violated(w: &Whitened<'_>, c: f64, opts: &SamplingOptions) -> bool {
    let s = c.sqrt();
    let chunks = opts.samples.div_ceil(CHUNK);
    (0..chunks).into_par_iter().any(|k| {
        chunk_points(opts.seed, k, opts.samples).any(|u| {
            let y = u * s;
            let vdot = 2.0 * y.dot(&w.h(&y));
            !(vdot < 0.0)
        })
    })
}

/// The sampled level, bracketing from `c0` (the certified level) by factors of 4, then bisecting.
pub fn sampled_level(w: &Whitened<'_>, c0: f64, opts: &SamplingOptions) -> SampledLevel {
    let (mut lo, mut hi) = (c0, c0);
    if violated(w, c0, opts) {
        // Only possible below the certified level through the inner ball ρ or a defect: shrink.
        for _ in 0..40 {
            lo /= 4.0;
            if !violated(w, lo, opts) {
                break;
            }
            hi = lo;
        }
    } else {
        for _ in 0..60 {
            hi *= 4.0;
            if violated(w, hi, opts) {
                break;
            }
            lo = hi;
        }
    }
    for _ in 0..opts.bisection_steps {
        let mid = (lo * hi).sqrt();
        if violated(w, mid, opts) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    SampledLevel {
        c: lo,
        c_violated: hi,
        samples: opts.samples,
        seed: opts.seed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chunks_hold_exactly_the_requested_samples_in_the_unit_ball() {
        for n in [1, CHUNK, 2 * CHUNK + 17] {
            let total: usize = (0..n.div_ceil(CHUNK))
                .map(|k| {
                    chunk_points(5, k, n)
                        .inspect(|u| assert!(u.norm() <= 1.0 + 1e-12))
                        .count()
                })
                .sum();
            assert_eq!(total, n);
        }
    }
}
