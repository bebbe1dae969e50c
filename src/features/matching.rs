//! Correspondences between two sets of descriptors:
//! [`FeatureMatching::matches`], the nearest descriptor in the other set,
//! with the mutual check and the tuple test of Fast Global Registration
//! (Zhou, Park and Koltun 2016).

use nalgebra::Point3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{Error, Result};
use crate::features::descriptor_tree::{DescriptorTree, Nearest};
use crate::features::descriptors::Descriptors;
use crate::kernel::{finite, parallel};

/// Tuple-test draws per candidate correspondence, as FGR draws.
const TRIALS_PER_CANDIDATE: usize = 100;

/// The source and the target points of a matching, one per descriptor, in
/// descriptor order: what the tuple test measures.
///
/// ```
/// use nalgebra::Point3;
/// let source = [Point3::new(0.0f32, 0.0, 0.0)];
/// let target = [Point3::new(1.0f32, 0.0, 0.0)];
/// let points: vitreous::DescribedPoints<'_> = (&source, &target);
/// assert_eq!(points.1[0].x, 1.0);
/// ```
pub type DescribedPoints<'a> = (&'a [Point3<f32>], &'a [Point3<f32>]);

/// How [`FeatureMatching::matches`] pairs source descriptors with target
/// descriptors, with the SDK's names and defaults.
///
/// Each source point's candidate is the target point with the nearest
/// descriptor (exact, Euclidean, the lowest target index among equals).
/// With `cross_check`, a candidate stays only when the source point is in
/// turn the nearest to its target (a mutual match). With `tuple_test`,
/// FGR's test: triples of candidates drawn at random (ChaCha8 from
/// `seed`, so the same inputs give the same answer), a triple accepted
/// when each of its three point distances in the target lies strictly
/// between `tuple_scale` and `1 / tuple_scale` times the same distance in
/// the source; what is kept is every candidate of an accepted triple. The
/// draws stop after 100 per candidate, or once `max_correspondences`
/// triples are accepted (FGR's maximum tuple count, 1000 in FGR as in the
/// SDK): stopping early is what keeps the test selective, since a wrong
/// candidate drawn often enough will at last meet two whose distances
/// happen to agree. Fewer than 3 candidates pass no tuple test.
///
/// When more than `max_correspondences` remain, those with the nearest
/// descriptors are kept (ties by source index). The SDK does not say which
/// it keeps, nor what its matching does without the mutual check: here,
/// one candidate per source point.
///
/// ```
/// let matching = vitreous::FeatureMatching::new().tuple_test(true).max_correspondences(500);
/// assert!(matching.cross_check);
/// assert_eq!((matching.tuple_scale, matching.max_correspondences), (0.95, 500));
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureMatching {
    /// Keep only mutual nearest descriptors. Default `true`.
    pub cross_check: bool,
    /// Keep only candidates of geometrically consistent triples (needs the
    /// points). Default `false`.
    pub tuple_test: bool,
    /// The tuple test's least ratio of distances, in `(0, 1]`. Default
    /// 0.95.
    pub tuple_scale: f64,
    /// Correspondences returned at most (at least 1). Default 1000.
    pub max_correspondences: usize,
    /// The seed of the tuple test's draws. Default 42.
    pub seed: u64,
}

impl Default for FeatureMatching {
    fn default() -> Self {
        FeatureMatching {
            cross_check: true,
            tuple_test: false,
            tuple_scale: 0.95,
            max_correspondences: 1000,
            seed: 42,
        }
    }
}

impl FeatureMatching {
    /// The SDK's defaults: mutual matches, no tuple test, at most 1000.
    ///
    /// ```
    /// assert!(!vitreous::FeatureMatching::new().tuple_test);
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets [`FeatureMatching::cross_check`].
    ///
    /// ```
    /// assert!(!vitreous::FeatureMatching::new().cross_check(false).cross_check);
    /// ```
    #[must_use]
    pub fn cross_check(mut self, cross_check: bool) -> Self {
        self.cross_check = cross_check;
        self
    }

    /// Sets [`FeatureMatching::tuple_test`].
    ///
    /// ```
    /// assert!(vitreous::FeatureMatching::new().tuple_test(true).tuple_test);
    /// ```
    #[must_use]
    pub fn tuple_test(mut self, tuple_test: bool) -> Self {
        self.tuple_test = tuple_test;
        self
    }

    /// Sets [`FeatureMatching::tuple_scale`].
    ///
    /// ```
    /// assert_eq!(vitreous::FeatureMatching::new().tuple_scale(0.9).tuple_scale, 0.9);
    /// ```
    #[must_use]
    pub fn tuple_scale(mut self, tuple_scale: f64) -> Self {
        self.tuple_scale = tuple_scale;
        self
    }

    /// Sets [`FeatureMatching::max_correspondences`].
    ///
    /// ```
    /// assert_eq!(vitreous::FeatureMatching::new().max_correspondences(50).max_correspondences, 50);
    /// ```
    #[must_use]
    pub fn max_correspondences(mut self, max_correspondences: usize) -> Self {
        self.max_correspondences = max_correspondences;
        self
    }

    /// Sets [`FeatureMatching::seed`].
    ///
    /// ```
    /// assert_eq!(vitreous::FeatureMatching::new().seed(7).seed, 7);
    /// ```
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The `(source_index, target_index)` correspondences between
    /// `source_features` and `target_features` (see [`FeatureMatching`]),
    /// in ascending source index; `points` are the source and target
    /// points, one per descriptor, which the tuple test needs. The same
    /// answer for any thread count.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `source_features` or
    /// `target_features` when empty or of different dimensions,
    /// `tuple_scale` outside `(0, 1]`, `max_correspondences` 0,
    /// `source_points` when the tuple test has no points, or the points
    /// whose count differs from their descriptors' or which are not finite.
    ///
    /// ```
    /// use vitreous::{Descriptors, FeatureMatching};
    ///
    /// let source = Descriptors::from_rows(&[[0.0f32, 0.0], [5.0, 5.0], [9.0, 0.0]])?;
    /// let target = Descriptors::from_rows(&[[5.1f32, 4.9], [0.2, 0.1]])?;
    /// let pairs = FeatureMatching::new().matches(&source, &target, None)?;
    /// assert_eq!(pairs, [(0, 1), (1, 0)]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn matches(
        &self,
        source_features: &Descriptors,
        target_features: &Descriptors,
        points: Option<DescribedPoints<'_>>,
    ) -> Result<Vec<(usize, usize)>> {
        self.check(source_features, target_features, points)?;
        let forward = nearest_of_each(source_features, target_features);
        let backward = self
            .cross_check
            .then(|| nearest_of_each(target_features, source_features));
        let mut candidates: Vec<(usize, Nearest)> = forward
            .into_iter()
            .enumerate()
            .filter(|(source, nearest)| {
                backward
                    .as_ref()
                    .is_none_or(|back| back[nearest.row].row == *source)
            })
            .collect();
        if self.tuple_test {
            let (source_points, target_points) = points.expect("checked: the tuple test has points");
            candidates = self.consistent_tuples(&candidates, source_points, target_points);
        }
        if candidates.len() > self.max_correspondences {
            candidates.sort_unstable_by(|a, b| {
                a.1.squared_distance
                    .total_cmp(&b.1.squared_distance)
                    .then(a.0.cmp(&b.0))
            });
            candidates.truncate(self.max_correspondences);
            candidates.sort_unstable_by_key(|candidate| candidate.0);
        }
        Ok(candidates
            .into_iter()
            .map(|(source, nearest)| (source, nearest.row))
            .collect())
    }

    /// The candidates of the accepted triples, in their order.
    fn consistent_tuples(
        &self,
        candidates: &[(usize, Nearest)],
        source_points: &[Point3<f32>],
        target_points: &[Point3<f32>],
    ) -> Vec<(usize, Nearest)> {
        let count = candidates.len();
        if count < 3 {
            return Vec::new();
        }
        let distance = |points: &[Point3<f32>], a: usize, b: usize| {
            (points[a].cast::<f64>() - points[b].cast::<f64>()).norm()
        };
        let consistent = |a: usize, b: usize| {
            let (first, second) = (&candidates[a], &candidates[b]);
            let in_source = distance(source_points, first.0, second.0);
            let in_target = distance(target_points, first.1.row, second.1.row);
            in_source * self.tuple_scale < in_target && in_target < in_source / self.tuple_scale
        };
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut accepted = vec![false; count];
        let mut triples = 0;
        for _ in 0..count.saturating_mul(TRIALS_PER_CANDIDATE) {
            let [a, b, c] = [0; 3].map(|_| rng.random_range(0..count));
            if consistent(a, b) && consistent(b, c) && consistent(c, a) {
                for drawn in [a, b, c] {
                    accepted[drawn] = true;
                }
                triples += 1;
                if triples >= self.max_correspondences {
                    break;
                }
            }
        }
        candidates
            .iter()
            .zip(accepted)
            .filter_map(|(candidate, accepted)| accepted.then_some(*candidate))
            .collect()
    }

    fn check(
        &self,
        source_features: &Descriptors,
        target_features: &Descriptors,
        points: Option<DescribedPoints<'_>>,
    ) -> Result<()> {
        for (name, features) in [
            ("source_features", source_features),
            ("target_features", target_features),
        ] {
            if features.is_empty() {
                return Err(Error::parameter(
                    name,
                    "must hold at least one descriptor, got none",
                ));
            }
        }
        if source_features.dimension() != target_features.dimension() {
            return Err(Error::parameter(
                "target_features",
                format!(
                    "has descriptors of {} values, source_features of {}: they must agree",
                    target_features.dimension(),
                    source_features.dimension()
                ),
            ));
        }
        if !(self.tuple_scale.is_finite() && self.tuple_scale > 0.0 && self.tuple_scale <= 1.0) {
            return Err(Error::parameter(
                "tuple_scale",
                format!(
                    "must be in (0, 1] (above 1 no distance ratio could pass), got {}",
                    self.tuple_scale
                ),
            ));
        }
        if self.max_correspondences == 0 {
            return Err(Error::parameter("max_correspondences", "must be > 0, got 0"));
        }
        match points {
            None if self.tuple_test => Err(Error::parameter(
                "source_points",
                "source_points and target_points are required when tuple_test is true",
            )),
            None => Ok(()),
            Some((source_points, target_points)) => {
                check_points("source_points", source_points, source_features.len())?;
                check_points("target_points", target_points, target_features.len())
            }
        }
    }
}

/// The nearest row of `to` for every row of `from`, in parallel.
fn nearest_of_each(from: &Descriptors, to: &Descriptors) -> Vec<Nearest> {
    let tree = DescriptorTree::new(to);
    let rows: Vec<&[f32]> = from.rows().collect();
    parallel::map_collect(&rows, |row| tree.nearest(row))
}

/// `points` must hold one finite point per descriptor.
pub(crate) fn check_points(name: &'static str, points: &[Point3<f32>], descriptors: usize) -> Result<()> {
    if points.len() != descriptors {
        return Err(Error::parameter(
            name,
            format!("has {} points for {descriptors} descriptors", points.len()),
        ));
    }
    match points.iter().position(|p| !finite::is_finite(p)) {
        Some(index) => Err(Error::parameter(
            name,
            format!(
                "point {index} is not finite: {:?}",
                points[index].coords.as_slice()
            ),
        )),
        None => Ok(()),
    }
}
