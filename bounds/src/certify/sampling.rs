//! The sampled level the certified one is compared with: the largest c at which N uniform samples of
//! {V ≤ c} show no V̇ ≥ 0 (same V), found as the smallest V among samples of a larger ball with V̇ ≥ 0.

use nalgebra::SVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal, Uniform};

use super::whitened::Whitened;

/// The smallest ‖y‖² with V̇(y) = 2yᵀh(y) ≥ 0 among `samples` uniform points of the ball ‖y‖² ≤ c_max
/// (c_max if none); seeded.
pub fn sampled_level(w: &Whitened<'_>, c_max: f64, samples: usize, seed: u64) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let u = Uniform::new(0.0f64, 1.0).expect("valid range");
    let mut best = c_max;
    for _ in 0..samples {
        let g = SVector::<f64, 12>::from_fn(|_, _| StandardNormal.sample(&mut rng));
        let r = c_max.sqrt() * u.sample(&mut rng).powf(1.0 / 12.0);
        let y = g.normalize() * r;
        let v = y.norm_squared();
        if v >= best {
            continue;
        }
        if 2.0 * y.dot(&w.h(&y)) >= 0.0 {
            best = v;
        }
    }
    best
}
