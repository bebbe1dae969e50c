//! Seeded Gaussian white noise, reproducible whatever the thread count.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::check;
use crate::error::Result;

/// Independent Gaussian noise N(0, σ²) on every coordinate, from a seed.
///
/// The stream is ChaCha8 (fixed by `rand_chacha`, unlike `StdRng`): the
/// points of work unit *k* (a fixed-size chunk of the cloud) draw from stream
/// *k* of the seed, so the result depends on the seed alone, never on how many
/// threads ran. Both values are required, so [`WhiteNoise::new`] takes them;
/// the standard deviation is checked (finite and `>= 0`) when the projection
/// runs, with an error naming `white_noise_standard_deviation`.
///
/// ```
/// use vitreous::{Plane, PointCloud, WhiteNoise};
///
/// let noise = WhiteNoise::new(0.5, 42);
/// assert_eq!(noise.standard_deviation, 0.5);
/// let floor = Plane::from_coefficients([0.0, 0.0, 1.0, 0.0])?;
/// let cloud = PointCloud::new(vec![nalgebra::Point3::new(1.0, 2.0, 3.0)]);
/// assert!(cloud.project_onto_plane(&floor, Some(WhiteNoise::new(-1.0, 42))).is_err());
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct WhiteNoise {
    /// The standard deviation σ, in scene units (the SDK's
    /// `white_noise_standard_deviation`).
    pub standard_deviation: f64,
    /// The seed of the streams.
    pub seed: u64,
}

impl WhiteNoise {
    /// Noise of standard deviation `standard_deviation` (scene units) drawn from `seed`.
    ///
    /// ```
    /// let noise = vitreous::WhiteNoise::new(2.0, 7);
    /// assert_eq!((noise.standard_deviation, noise.seed), (2.0, 7));
    /// ```
    #[must_use]
    pub fn new(standard_deviation: f64, seed: u64) -> Self {
        WhiteNoise {
            standard_deviation,
            seed,
        }
    }

    /// Checks the parameters, as the projection does before it runs.
    pub(crate) fn check(&self) -> Result<()> {
        check_standard_deviation(self.standard_deviation)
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
    check::non_negative("white_noise_standard_deviation", standard_deviation)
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
