//! RANSAC plane segmentation: seeded hypotheses scored preemptively on a
//! random subset, the best few counted on every point, the winner refit by
//! least squares in f64.

use nalgebra::Point3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::check;
use crate::cloud::PointCloud;
use crate::cloud::compaction;
use crate::error::{Error, Result};
use crate::kernel::parallel;
use crate::plane::Plane;
use crate::plane::filter::NearPlane;
use crate::plane::fit::{fit_plane, plane_through};

/// Points of the random subset every hypothesis is scored on first.
const SUBSET_LEN: usize = 4096;

/// Hypotheses drawn and scored together; the early-stop test runs between batches.
const BATCH_LEN: usize = 64;

/// Hypotheses counted on every point after the subset round.
const FINALISTS: usize = 4;

/// Parameters of [`PointCloud::segment_plane`]: the required threshold in
/// [`PlaneSegmentation::new`], the rest by setters of the same names as the
/// fields, checked when the segmentation runs.
///
/// ```
/// use vitreous::PlaneSegmentation;
///
/// let params = PlaneSegmentation::new(0.01).sample_size(5).max_iterations(500).seed(7).confidence(0.99);
/// assert_eq!(params.distance_threshold, 0.01);
/// assert_eq!(params.sample_size, 5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PlaneSegmentation {
    /// Inliers lie within this distance of the plane, inclusive (the SDK's
    /// `distance_threshold`; finite and `> 0`).
    pub distance_threshold: f64,
    /// Points per hypothesis (the SDK's `num_initial_points`, at least 3);
    /// more than 3 are fitted by least squares.
    pub sample_size: usize,
    /// The most hypotheses to draw (the SDK's `max_iterations`, `> 0`).
    pub max_iterations: usize,
    /// The seed of every random choice.
    pub seed: u64,
    /// Stop early once a plane with the best inlier ratio `w` seen so far
    /// would have been drawn with probability `confidence`: after
    /// `log(1 - confidence) / log(1 - w^sample_size)` hypotheses (checked
    /// every 64). `None`: draw all `max_iterations`.
    pub confidence: Option<f64>,
}

impl PlaneSegmentation {
    /// The seed the SDK-named
    /// [`segment_point_cloud_using_plane`](crate::segment_point_cloud_using_plane) uses.
    ///
    /// ```
    /// assert_eq!(vitreous::PlaneSegmentation::new(1.0).seed, vitreous::PlaneSegmentation::SDK_SEED);
    /// ```
    pub const SDK_SEED: u64 = 0x5EED_0F7E_1E00;

    /// The early-stop confidence the SDK-named function uses.
    ///
    /// ```
    /// let sdk = vitreous::PlaneSegmentation::new(1.0).confidence(vitreous::PlaneSegmentation::SDK_CONFIDENCE);
    /// assert_eq!(sdk.confidence, Some(0.999));
    /// ```
    pub const SDK_CONFIDENCE: f64 = 0.999;

    /// Inliers lie within `distance_threshold` of the plane (inclusive).
    /// Defaults: samples of 3 points, 1000 iterations, seed
    /// [`PlaneSegmentation::SDK_SEED`], no early stop.
    ///
    /// ```
    /// let params = vitreous::PlaneSegmentation::new(2.0);
    /// assert_eq!(params.max_iterations, 1000);
    /// ```
    #[must_use]
    pub fn new(distance_threshold: f64) -> Self {
        PlaneSegmentation {
            distance_threshold,
            sample_size: 3,
            max_iterations: 1000,
            seed: Self::SDK_SEED,
            confidence: None,
        }
    }

    /// Sets [`PlaneSegmentation::sample_size`].
    ///
    /// ```
    /// assert_eq!(vitreous::PlaneSegmentation::new(1.0).sample_size(6).sample_size, 6);
    /// ```
    #[must_use]
    pub fn sample_size(mut self, sample_size: usize) -> Self {
        self.sample_size = sample_size;
        self
    }

    /// Sets [`PlaneSegmentation::max_iterations`].
    ///
    /// ```
    /// assert_eq!(vitreous::PlaneSegmentation::new(1.0).max_iterations(50).max_iterations, 50);
    /// ```
    #[must_use]
    pub fn max_iterations(mut self, max_iterations: usize) -> Self {
        self.max_iterations = max_iterations;
        self
    }

    /// Sets [`PlaneSegmentation::seed`].
    ///
    /// ```
    /// let params = vitreous::PlaneSegmentation::new(1.0).seed(3);
    /// assert_ne!(params, vitreous::PlaneSegmentation::new(1.0));
    /// ```
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets [`PlaneSegmentation::confidence`] (early stop on).
    ///
    /// ```
    /// let params = vitreous::PlaneSegmentation::new(1.0).confidence(0.99);
    /// assert_eq!(params.confidence, Some(0.99));
    /// ```
    #[must_use]
    pub fn confidence(mut self, confidence: f64) -> Self {
        self.confidence = Some(confidence);
        self
    }

    fn check(&self, len: usize) -> Result<()> {
        check::positive("distance_threshold", self.distance_threshold)?;
        if self.sample_size < 3 {
            return Err(Error::parameter(
                "num_initial_points",
                format!("must be >= 3, got {}", self.sample_size),
            ));
        }
        if self.max_iterations == 0 {
            return Err(Error::parameter("max_iterations", "must be > 0, got 0"));
        }
        if let Some(confidence) = self.confidence
            && !(confidence > 0.0 && confidence < 1.0)
        {
            return Err(Error::parameter(
                "confidence",
                format!("must be in (0, 1), got {confidence}"),
            ));
        }
        if len < self.sample_size {
            return Err(Error::parameter(
                "num_initial_points",
                format!(
                    "must be <= the number of points ({len}), got {}",
                    self.sample_size
                ),
            ));
        }
        Ok(())
    }
}

/// The result of [`PointCloud::segment_plane`].
///
/// ```
/// let scene = vitreous::synthetic::tabletop_cans(10_000, 1);
/// let fit = scene.segment_plane(&vitreous::PlaneSegmentation::new(4.0))?;
/// assert!(fit.inliers.windows(2).all(|w| w[0] < w[1]) && fit.iterations <= 1000);
/// assert!(fit.plane.offset() >= 0.0);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneFit {
    /// The plane, refit by least squares on its inliers, facing the origin
    /// (offset `d >= 0`).
    pub plane: Plane,
    /// Sorted indices of the points within the threshold of `plane`.
    pub inliers: Vec<usize>,
    /// Hypotheses drawn (fewer than the limit when the early stop fired).
    pub iterations: usize,
}

impl PointCloud {
    /// The plane with the most points within `params.distance_threshold()`,
    /// by RANSAC.
    ///
    /// Hypotheses are drawn in batches; hypothesis *h* samples its points
    /// from ChaCha8 stream *h* of the seed, so the result is the same for any
    /// thread count. Each is scored on a fixed random subset of 4096 points;
    /// the four best are counted on every point (ties go to the lower
    /// hypothesis), and the winner is refit by least squares on its inliers
    /// (in f64, about their centroid); the inliers returned are those of the
    /// refit plane.
    /// Degenerate samples (repeated or collinear points) are skipped; the
    /// returned normal is never zero or NaN. The returned plane faces the
    /// origin (the sensor): `d >= 0`.
    ///
    /// # Errors
    /// `distance_threshold` not finite or `<= 0`; `num_initial_points` below
    /// 3 or above the point count; `max_iterations` 0; `confidence` outside
    /// (0, 1); a non-finite position; [`Error::NoPlaneFound`] when every
    /// sample was degenerate.
    ///
    /// ```
    /// use vitreous::{PlaneSegmentation, synthetic};
    ///
    /// let scene = synthetic::engine_parts(20_000, 1);
    /// let fit = scene.segment_plane(&PlaneSegmentation::new(2.0).confidence(0.99))?;
    /// assert!(fit.plane.normal().z.abs() > 0.999);
    /// assert!(fit.inliers.len() > 9_000);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn segment_plane(&self, params: &PlaneSegmentation) -> Result<PlaneFit> {
        params.check(self.len())?;
        let positions = self.positions();
        let threshold = params.distance_threshold;
        let subset = random_subset(positions, params.seed);
        let mut ranked: Vec<(usize, usize, Plane)> = Vec::new();
        let mut drawn = 0;
        while drawn < params.max_iterations {
            let batch: Vec<usize> = (drawn..(drawn + BATCH_LEN).min(params.max_iterations)).collect();
            drawn += batch.len();
            let scored = parallel::map_parts(batch, |_, hypothesis| {
                let plane = draw_hypothesis(positions, params, hypothesis)?;
                let score = subset
                    .iter()
                    .filter(|p| plane.signed_distance_f32(p).abs() <= threshold)
                    .count();
                Some((score, hypothesis, plane))
            });
            ranked.extend(scored.into_iter().flatten());
            ranked.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
            ranked.truncate(FINALISTS);
            if let (Some(confidence), Some(best)) = (params.confidence, ranked.first()) {
                let ratio = best.0 as f64 / subset.len() as f64;
                if drawn as f64 >= iterations_needed(confidence, ratio, params.sample_size) {
                    break;
                }
            }
        }
        if ranked.is_empty() {
            // Samples with a non-finite point are skipped like degenerate
            // ones; tell the caller which it was.
            compaction::check_finite(positions)?;
            return Err(Error::NoPlaneFound { iterations: drawn });
        }
        let mut best: Option<(usize, Plane)> = None;
        for (_, _, plane) in &ranked {
            let count = compaction::kept_count(positions, &NearPlane::new(plane, threshold))?;
            if best.is_none_or(|(most, _)| count > most) {
                best = Some((count, *plane));
            }
        }
        let (_, hypothesis) = best.expect("ranked is not empty");
        let near = |plane: Plane| compaction::kept_indices(positions, &NearPlane::new(&plane, threshold));
        let hypothesis_inliers = near(hypothesis)?;
        let (plane, inliers) = match fit_plane(positions, &hypothesis_inliers) {
            Some(refit) => (refit, near(refit)?),
            None => (hypothesis, hypothesis_inliers),
        };
        let plane = if plane.offset() < 0.0 {
            plane.flipped()
        } else {
            plane
        };
        Ok(PlaneFit {
            plane,
            inliers,
            iterations: drawn,
        })
    }
}

/// Hypotheses needed to have drawn an all-inlier sample with probability
/// `confidence` when a fraction `ratio` of the points are inliers.
fn iterations_needed(confidence: f64, ratio: f64, sample_size: usize) -> f64 {
    let all_inliers = ratio.powi(sample_size as i32);
    if all_inliers >= 1.0 {
        return 1.0;
    }
    if all_inliers <= 0.0 {
        return f64::INFINITY;
    }
    (1.0 - confidence).ln() / (1.0 - all_inliers).ln()
}

/// The points every hypothesis is scored on first: all of them for a small
/// cloud, else a seeded random draw of [`SUBSET_LEN`] (non-finite ones are
/// left to the full counts, which report them).
fn random_subset(positions: &[Point3<f32>], seed: u64) -> Vec<Point3<f32>> {
    if positions.len() <= SUBSET_LEN {
        return positions.to_vec();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(u64::MAX);
    (0..SUBSET_LEN)
        .map(|_| positions[rng.random_range(0..positions.len())])
        .collect()
}

/// Hypothesis `hypothesis`: a plane through distinct points drawn from its own
/// stream, or `None` when the sample is degenerate.
fn draw_hypothesis(
    positions: &[Point3<f32>],
    params: &PlaneSegmentation,
    hypothesis: usize,
) -> Option<Plane> {
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    rng.set_stream(hypothesis as u64);
    let mut sample: Vec<usize> = Vec::with_capacity(params.sample_size);
    while sample.len() < params.sample_size {
        let index = rng.random_range(0..positions.len());
        if !sample.contains(&index) {
            sample.push(index);
        }
    }
    if sample
        .iter()
        .any(|&i| !crate::kernel::finite::is_finite(&positions[i]))
    {
        return None;
    }
    if params.sample_size == 3 {
        plane_through(
            &positions[sample[0]],
            &positions[sample[1]],
            &positions[sample[2]],
        )
    } else {
        fit_plane(positions, &sample)
    }
}
