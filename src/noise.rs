//! Seeded Gaussian white noise, reproducible whatever the thread count.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::error::{Error, Result};

/// Independent Gaussian noise N(0, σ²) on every coordinate, from a seed.
///
/// The stream is ChaCha8 (fixed by `rand_chacha`, unlike `StdRng`): the
/// points of work unit *k* (a fixed-size chunk of the cloud) draw from stream
/// *k* of the seed, so the result depends on the seed alone, never on how many
/// threads ran.
///
/// ```
/// use vitreous::WhiteNoise;
///
/// let noise = WhiteNoise::new(0.5, 42)?;
/// assert_eq!(noise.standard_deviation(), 0.5);
/// assert!(WhiteNoise::new(-1.0, 42).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhiteNoise {
    standard_deviation: f64,
    seed: u64,
}

impl WhiteNoise {
    /// Noise of standard deviation `standard_deviation` (scene units) drawn from `seed`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `white_noise_standard_deviation`
    /// unless it is finite and `>= 0`.
    ///
    /// ```
    /// assert!(vitreous::WhiteNoise::new(f64::NAN, 1).is_err());
    /// assert!(vitreous::WhiteNoise::new(0.0, 1).is_ok());
    /// ```
    pub fn new(standard_deviation: f64, seed: u64) -> Result<Self> {
        check_standard_deviation(standard_deviation)?;
        Ok(WhiteNoise {
            standard_deviation,
            seed,
        })
    }

    /// The standard deviation σ.
    ///
    /// ```
    /// assert_eq!(vitreous::WhiteNoise::new(2.0, 0)?.standard_deviation(), 2.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn standard_deviation(&self) -> f64 {
        self.standard_deviation
    }

    /// The seed.
    ///
    /// ```
    /// assert_eq!(vitreous::WhiteNoise::new(2.0, 7)?.seed(), 7);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The sampler for work unit `chunk_index`.
    pub(crate) fn chunk_sampler(&self, chunk_index: usize) -> NoiseSampler {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(chunk_index as u64);
        NoiseSampler {
            rng,
            standard_deviation: self.standard_deviation,
        }
    }
}

/// Checks the SDK's `white_noise_standard_deviation` parameter.
pub(crate) fn check_standard_deviation(standard_deviation: f64) -> Result<()> {
    if standard_deviation.is_finite() && standard_deviation >= 0.0 {
        Ok(())
    } else {
        Err(Error::parameter(
            "white_noise_standard_deviation",
            format!("must be finite and >= 0, got {standard_deviation}"),
        ))
    }
}

/// Draws the noise of one work unit.
pub(crate) struct NoiseSampler {
    rng: ChaCha8Rng,
    standard_deviation: f64,
}

impl NoiseSampler {
    /// One N(0, σ²) sample.
    #[inline]
    pub(crate) fn sample(&mut self) -> f64 {
        let z: f64 = StandardNormal.sample(&mut self.rng);
        z * self.standard_deviation
    }
}
