//! The split of a cloud in two where its density along an axis jumps:
//! [`PointCloud::density_jump_split`] and [`PointCloud::split_at_density_jump`],
//! the SDK's `cluster_point_cloud_based_on_density_jump`, whose method the
//! SDK does not give; the one here is stated on [`DensityJump`].

use nalgebra::Vector3;

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::kernel::{finite, parallel};
use crate::neighbors::batch::Neighborhood;
use crate::neighbors::index::NeighborIndex;
use crate::neighbors::lists::QuerySelf;

/// Distances below this fraction of the radius count as this fraction, so
/// that duplicated points give a large density, not an infinite one.
const LEAST_DISTANCE: f64 = 1e-6;

/// How [`PointCloud::density_jump_split`] finds the jump, with the SDK's
/// names and defaults.
///
/// 1. Each point's position along the axis is `t = p . a`, `a` the unit
///    `projection_axis`.
/// 2. Each point's local density is `m / d^D`: `m` of its nearest other
///    points, at most `num_nearest_neighbors`, within
///    `neighborhood_radius` (inclusive), and `d` the distance to the
///    farthest of them when all `num_nearest_neighbors` were found, else
///    the radius. `D = 3` (a density in space), or with
///    `is_point_cloud_linear` `D = 1` with neighbours and distances taken
///    along the axis alone (a density along a line: a cable, a rail, a
///    stack seen as a profile). A point with no neighbour counts half a
///    neighbour in the whole radius; a distance below a millionth of the
///    radius counts as that.
/// 3. Points are ordered by `t` (ties by index) and the profile is the
///    logarithm of the density (so a jump is a ratio, whatever the
///    scene's units). The score of a split before position `s` is the
///    difference between the mean of the profile over the `w` points after
///    it and over the `w` points before it, `w = max(num_nearest_neighbors,
///    ceil(sqrt(n)))` (at most `n / 2`): a step detector smoothing the
///    noise of each point's estimate, with windows that grow with the
///    cloud so that its largest chance fluctuation stays below a real
///    jump. Only splits between different `t` count.
/// 4. The split of largest absolute score (the lowest `t` among equals)
///    finds the jump, but only to within a neighbourhood: a point of the
///    sparse side near the dense one has dense neighbours, so the profile
///    rises a little before the interface. The split is therefore moved,
///    among the splits within `w` points of it, to where the spacing along
///    the axis changes most in the same direction: the largest Welch
///    statistic between the logarithms of the `w - 1` gaps between
///    consecutive `t` before the split and the `w - 1` after it (the gap
///    across the split counted on neither side, so that a physical gap
///    between two objects stays between them). That is exact at a plane
///    interface, where the kNN profile is not. (With `w < 3` the first
///    split stands.)
///    [`DensityJumpSplit::lower`] is the side of smaller `t`. A cloud whose
///    points all share one `t` has no split; all of it is the lower side.
///
/// The SDK fails with `is_point_cloud_linear = true`; here it is supported
/// as above.
///
/// ```
/// let jump = vitreous::DensityJump::new([0.0, 0.0, 1.0].into()).neighborhood_radius(0.05);
/// assert_eq!((jump.num_nearest_neighbors, jump.is_point_cloud_linear), (12, false));
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct DensityJump {
    /// The axis to split along (finite, not zero; its length is ignored).
    pub projection_axis: Vector3<f64>,
    /// Neighbours in a density estimate at most (at least 1). Default 12.
    pub num_nearest_neighbors: usize,
    /// The density estimate's radius (finite, `> 0`). Default 0.001.
    pub neighborhood_radius: f64,
    /// A density along the axis instead of in space. Default `false`.
    pub is_point_cloud_linear: bool,
}

impl DensityJump {
    /// The SDK's defaults along `projection_axis`: 12 neighbours within
    /// 0.001, a density in space.
    ///
    /// ```
    /// let jump = vitreous::DensityJump::new([1.0, 0.0, 0.0].into());
    /// assert_eq!(jump.neighborhood_radius, 0.001);
    /// ```
    pub fn new(projection_axis: Vector3<f64>) -> Self {
        DensityJump {
            projection_axis,
            num_nearest_neighbors: 12,
            neighborhood_radius: 0.001,
            is_point_cloud_linear: false,
        }
    }

    /// Sets [`DensityJump::num_nearest_neighbors`].
    ///
    /// ```
    /// let jump = vitreous::DensityJump::new([1.0, 0.0, 0.0].into()).num_nearest_neighbors(20);
    /// assert_eq!(jump.num_nearest_neighbors, 20);
    /// ```
    #[must_use]
    pub fn num_nearest_neighbors(mut self, num_nearest_neighbors: usize) -> Self {
        self.num_nearest_neighbors = num_nearest_neighbors;
        self
    }

    /// Sets [`DensityJump::neighborhood_radius`].
    ///
    /// ```
    /// let jump = vitreous::DensityJump::new([1.0, 0.0, 0.0].into()).neighborhood_radius(0.5);
    /// assert_eq!(jump.neighborhood_radius, 0.5);
    /// ```
    #[must_use]
    pub fn neighborhood_radius(mut self, neighborhood_radius: f64) -> Self {
        self.neighborhood_radius = neighborhood_radius;
        self
    }

    /// Sets [`DensityJump::is_point_cloud_linear`].
    ///
    /// ```
    /// let jump = vitreous::DensityJump::new([1.0, 0.0, 0.0].into()).is_point_cloud_linear(true);
    /// assert!(jump.is_point_cloud_linear);
    /// ```
    #[must_use]
    pub fn is_point_cloud_linear(mut self, is_point_cloud_linear: bool) -> Self {
        self.is_point_cloud_linear = is_point_cloud_linear;
        self
    }

    /// The unit axis, once the parameters are checked.
    fn checked_axis(&self) -> Result<Vector3<f64>> {
        let axis = self.projection_axis;
        if !axis.iter().all(|c| c.is_finite()) || axis.norm() == 0.0 {
            return Err(Error::parameter(
                "projection_axis",
                format!("must be finite and not zero, got {:?}", axis.as_slice()),
            ));
        }
        if self.num_nearest_neighbors == 0 {
            return Err(Error::parameter("num_nearest_neighbors", "must be > 0, got 0"));
        }
        crate::check::positive("neighborhood_radius", self.neighborhood_radius)?;
        Ok(axis.normalize())
    }
}

/// Where [`PointCloud::density_jump_split`] split the cloud.
///
/// ```
/// let split = vitreous::DensityJumpSplit { lower: vec![0, 2], upper: vec![1], boundary: 0.5, jump: 1.2 };
/// assert_eq!(split.lower.len() + split.upper.len(), 3);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DensityJumpSplit {
    /// The points of smaller `t`, ascending.
    pub lower: Vec<usize>,
    /// The other points, ascending.
    pub upper: Vec<usize>,
    /// The `t` midway between the two sides (the lower side's largest `t`
    /// when there is no split).
    pub boundary: f64,
    /// The split's score: the upper side's mean log density minus the
    /// lower side's, near the boundary (positive when the upper side is
    /// denser; 0 without a split).
    pub jump: f64,
}

impl PointCloud {
    /// The two sides of the largest density jump along an axis, as
    /// [`DensityJump`] defines it, as clouds: the side of smaller `t`
    /// first, each in cloud order with every attribute (either may be
    /// empty).
    ///
    /// # Errors
    /// As [`PointCloud::density_jump_split`].
    ///
    /// ```
    /// // A sparse line of points below a dense one.
    /// let line: Vec<[f32; 3]> = (0..100).map(|i| [0.0, 0.0, i as f32 * 0.1])
    ///     .chain((0..400).map(|i| [0.0, 0.0, 10.0 + i as f32 * 0.01])).collect();
    /// let cloud = vitreous::PointCloud::from(line);
    /// let jump = vitreous::DensityJump::new([0.0, 0.0, 1.0].into()).neighborhood_radius(1.0).is_point_cloud_linear(true);
    /// let [sparse, dense] = cloud.split_at_density_jump(&jump)?;
    /// assert_eq!((sparse.len(), dense.len()), (100, 400));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn split_at_density_jump(&self, jump: &DensityJump) -> Result<[PointCloud; 2]> {
        let split = self.density_jump_split(jump)?;
        Ok([self.select(&split.lower)?, self.select(&split.upper)?])
    }

    /// Where the density along an axis jumps most, as [`DensityJump`]
    /// defines it: the two sides as indices, the boundary and the score.
    /// The same answer for any thread count.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `projection_axis` (zero or not
    /// finite), `num_nearest_neighbors` (0), `neighborhood_radius` (not
    /// finite and `> 0`), or `point_cloud` with fewer than 2 points;
    /// [`Error::NonFinitePoint`] for a NaN or infinite position.
    ///
    /// ```
    /// let line: Vec<[f32; 3]> = (0..50).map(|i| [i as f32, 0.0, 0.0])
    ///     .chain((0..200).map(|i| [50.0 + i as f32 * 0.1, 0.0, 0.0])).collect();
    /// let jump = vitreous::DensityJump::new([1.0, 0.0, 0.0].into()).neighborhood_radius(5.0);
    /// let split = vitreous::PointCloud::from(line).density_jump_split(&jump)?;
    /// assert!(split.jump > 0.0 && (split.boundary - 49.5).abs() < 1.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn density_jump_split(&self, jump: &DensityJump) -> Result<DensityJumpSplit> {
        let axis = jump.checked_axis()?;
        if self.len() < 2 {
            return Err(Error::parameter(
                "point_cloud",
                format!("needs at least 2 points to split, got {}", self.len()),
            ));
        }
        let positions = self.positions();
        if let Some(index) = positions.iter().position(|p| !finite::is_finite(p)) {
            return Err(finite::non_finite_error(positions, index));
        }
        let along: Vec<f64> = positions
            .iter()
            .map(|p| p.coords.cast::<f64>().dot(&axis))
            .collect();
        let mut order: Vec<u32> = (0..self.len() as u32).collect();
        parallel::sort_unstable_by_key(&mut order, |&i| (total_order(along[i as usize]), i));
        let log_density = if jump.is_point_cloud_linear {
            linear_log_density(&along, &order, jump)
        } else {
            spatial_log_density(self, jump)?
        };
        Ok(largest_jump(
            &along,
            &order,
            &log_density,
            jump.num_nearest_neighbors,
            jump.neighborhood_radius,
        ))
    }
}

/// A key whose integer order is `f64::total_cmp`'s.
fn total_order(value: f64) -> u64 {
    let bits = value.to_bits();
    if bits >> 63 == 1 { !bits } else { bits | 1 << 63 }
}

/// `ln(m / d^dimensions)` with the floors [`DensityJump`] states.
fn log_density(found: usize, distance: f64, radius: f64, dimensions: f64) -> f64 {
    let count = if found == 0 { 0.5 } else { found as f64 };
    count.ln() - dimensions * distance.max(radius * LEAST_DISTANCE).ln()
}

/// Each point's log density in space, in cloud order.
fn spatial_log_density(cloud: &PointCloud, jump: &DensityJump) -> Result<Vec<f64>> {
    let (k, radius) = (jump.num_nearest_neighbors, jump.neighborhood_radius);
    let neighborhood = Neighborhood::Within {
        radius,
        max_neighbors: Some(k),
    };
    NeighborIndex::new(cloud)?.map_each(neighborhood, QuerySelf::Excluded, |_, neighbors| {
        let distance = match neighbors.last() {
            Some(farthest) if neighbors.len() == k => f64::from(farthest.squared_distance).sqrt(),
            _ => radius,
        };
        log_density(neighbors.len(), distance, radius, 3.0)
    })
}

/// Each point's log density along the axis, in cloud order: its nearest
/// other `t` values, from its place in `order` outwards.
fn linear_log_density(along: &[f64], order: &[u32], jump: &DensityJump) -> Vec<f64> {
    let (k, radius) = (jump.num_nearest_neighbors, jump.neighborhood_radius);
    let sorted: Vec<f64> = order.iter().map(|&i| along[i as usize]).collect();
    let mut density = vec![0.0; along.len()];
    for (place, &point) in order.iter().enumerate() {
        let t = sorted[place];
        let (mut below, mut above) = (place, place + 1);
        let mut found = 0;
        let mut farthest = 0.0f64;
        while found < k {
            let down = (below > 0).then(|| t - sorted[below - 1]);
            let up = sorted.get(above).map(|&next| next - t);
            let (gap, from_below) = match (down, up) {
                (Some(d), Some(u)) if d <= u => (d, true),
                (_, Some(u)) => (u, false),
                (Some(d), None) => (d, true),
                (None, None) => break,
            };
            if gap > radius {
                break;
            }
            if from_below {
                below -= 1;
            } else {
                above += 1;
            }
            found += 1;
            farthest = gap;
        }
        let distance = if found == k { farthest } else { radius };
        density[point as usize] = log_density(found, distance, radius, 1.0);
    }
    density
}

/// The split of largest absolute score, refined (see [`DensityJump`]).
fn largest_jump(
    along: &[f64],
    order: &[u32],
    log_density: &[f64],
    k: usize,
    radius: f64,
) -> DensityJumpSplit {
    let n = order.len();
    let root = n.isqrt();
    let window = k
        .max(if root * root < n { root + 1 } else { root })
        .min(n / 2)
        .max(1);
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0f64);
    for &point in order {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + log_density[point as usize]);
    }
    let t = |place: usize| along[order[place] as usize];
    let mean = |range: std::ops::Range<usize>| (prefix[range.end] - prefix[range.start]) / range.len() as f64;
    let profile_score = |split: usize| mean(split..split + window) - mean(split - window..split);
    let splits = |range: std::ops::RangeInclusive<usize>| range.filter(move |&split| t(split) > t(split - 1));
    let Some((coarse, coarse_score)) =
        best_of(splits(window..=n - window).map(|split| (split, profile_score(split))))
    else {
        return DensityJumpSplit {
            lower: (0..n).collect(),
            upper: Vec::new(),
            boundary: t(n - 1),
            jump: 0.0,
        };
    };
    let gaps = GapSums::new(along, order, radius * LEAST_DISTANCE);
    let near = coarse.saturating_sub(window).max(window)..=(coarse + window).min(n - window);
    // Fewer than 3 points a side leave too few gaps to compare.
    let refined = splits(near)
        .filter(|_| window >= 3)
        .map(|split| (split, gaps.contrast(split, window) * coarse_score.signum()));
    let (split, _) = best_of(refined.filter(|&(_, score)| score > 0.0)).unwrap_or((coarse, 0.0));
    let ascending = |places: &[u32]| {
        let mut indices: Vec<usize> = places.iter().map(|&i| i as usize).collect();
        indices.sort_unstable();
        indices
    };
    DensityJumpSplit {
        lower: ascending(&order[..split]),
        upper: ascending(&order[split..]),
        boundary: 0.5 * (t(split - 1) + t(split)),
        jump: profile_score(split),
    }
}

/// Prefix sums of the logarithms of the gaps between consecutive `t` (and
/// of their squares), gap `g` between places `g` and `g + 1`.
struct GapSums {
    sums: Vec<f64>,
    squares: Vec<f64>,
}

impl GapSums {
    fn new(along: &[f64], order: &[u32], least: f64) -> Self {
        let mut sums = vec![0.0];
        let mut squares = vec![0.0];
        for pair in order.windows(2) {
            let gap = (along[pair[1] as usize] - along[pair[0] as usize])
                .max(least)
                .ln();
            sums.push(sums[sums.len() - 1] + gap);
            squares.push(squares[squares.len() - 1] + gap * gap);
        }
        GapSums { sums, squares }
    }

    /// The mean and variance of the log gaps `range`.
    fn moments(&self, range: std::ops::Range<usize>) -> (f64, f64) {
        let count = range.len() as f64;
        let mean = (self.sums[range.end] - self.sums[range.start]) / count;
        let square = (self.squares[range.end] - self.squares[range.start]) / count;
        (mean, (square - mean * mean).max(0.0))
    }

    /// How much wider the gaps among the `window` points before `split`
    /// are than those among the `window` points after it, in standard
    /// errors of the log gaps (Welch's statistic; the gap across the split
    /// belongs to neither side).
    fn contrast(&self, split: usize, window: usize) -> f64 {
        let (before, before_variance) = self.moments(split - window..split - 1);
        let (after, after_variance) = self.moments(split..split + window - 1);
        let difference = before - after;
        let spread = ((before_variance + after_variance) / (window - 1) as f64).sqrt();
        if spread > 0.0 {
            difference / spread
        } else if difference > 0.0 {
            f64::INFINITY
        } else {
            0.0
        }
    }
}

/// The candidate of largest absolute score, the first among equals.
fn best_of(candidates: impl Iterator<Item = (usize, f64)>) -> Option<(usize, f64)> {
    candidates.fold(None, |best, candidate| match best {
        Some((_, score)) if candidate.1.abs() <= f64::abs(score) => best,
        _ => Some(candidate),
    })
}
