//! The Ornstein–Uhlenbeck input noise of Sec. 7.2, one process per rotor.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::NoiseSpec;
use crate::platform::MAX_ROTORS;
use crate::state::RotorVector;

/// Independent Ornstein–Uhlenbeck processes, one per rotor, sampled exactly (see [`NoiseSpec`]).
#[derive(Clone, Debug)]
pub struct OrnsteinUhlenbeck {
    rng: ChaCha8Rng,
    /// e^{−θΔt}.
    decay_factor: f64,
    /// σ √((1 − e^{−2θΔt})/(2θ)).
    step_std: f64,
    /// The current values x_k.
    pub state: RotorVector<f64>,
    n: usize,
}

impl OrnsteinUhlenbeck {
    /// n processes started at 0, advanced every `dt`.
    pub fn new(spec: &NoiseSpec, dt: f64, n: usize) -> Self {
        let theta = spec.decay;
        let decay_factor = (-theta * dt).exp();
        // 1 − e^{−2θΔt} via exp_m1 keeps precision when θΔt is tiny (2·10⁻⁴ here).
        let variance = -(-2.0 * theta * dt).exp_m1() / (2.0 * theta);
        OrnsteinUhlenbeck {
            rng: ChaCha8Rng::seed_from_u64(spec.seed),
            decay_factor,
            step_std: spec.diffusion * variance.sqrt(),
            state: RotorVector::zeros(),
            n: n.min(MAX_ROTORS),
        }
    }

    /// The current sample, then one step ahead (rotor order, one normal draw per rotor).
    #[inline]
    pub fn sample(&mut self) -> RotorVector<f64> {
        let out = self.state;
        for i in 0..self.n {
            let z: f64 = self.rng.sample(StandardNormal);
            self.state[i] = self.state[i] * self.decay_factor + self.step_std * z;
        }
        out
    }
}
