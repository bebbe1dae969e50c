//! The scenes' random numbers.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The scenes' random numbers, from IEEE-exact operations only.
pub(crate) struct SceneRng(ChaCha8Rng);

impl SceneRng {
    pub(crate) fn new(seed: u64) -> Self {
        SceneRng(ChaCha8Rng::seed_from_u64(seed))
    }

    pub(crate) fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.0.random::<f64>()
    }

    /// Approximately standard normal: the Irwin–Hall sum of twelve uniforms, less six.
    pub(crate) fn gauss(&mut self) -> f64 {
        (0..12).map(|_| self.0.random::<f64>()).sum::<f64>() - 6.0
    }

    /// A uniformly distributed unit vector in the plane, by rejection.
    pub(crate) fn unit_circle(&mut self) -> (f64, f64) {
        loop {
            let (x, y) = (self.uniform(-1.0, 1.0), self.uniform(-1.0, 1.0));
            let r2 = x * x + y * y;
            if r2 > 1e-6 && r2 <= 1.0 {
                let r = r2.sqrt();
                return (x / r, y / r);
            }
        }
    }

    /// A uniformly distributed unit vector in space, by rejection.
    pub(crate) fn unit_sphere(&mut self) -> [f64; 3] {
        loop {
            let v = [0; 3].map(|_| self.uniform(-1.0, 1.0));
            let r2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            if r2 > 1e-6 && r2 <= 1.0 {
                let r = r2.sqrt();
                return v.map(|c| c / r);
            }
        }
    }
}
