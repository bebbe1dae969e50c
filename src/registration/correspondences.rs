//! One pass of correspondences: every source point moved by the current
//! motion, paired with its nearest target point within the correspondence
//! distance, and the sums a registration step needs gathered on the way,
//! keeping no more than one work unit's pairs at a time.
//!
//! The sums are taken in a frame centred on the target's centroid, so a
//! scene far from the origin loses nothing to cancellation, per work unit
//! of source points and then across units in order: the same bytes for any
//! thread count.

use nalgebra::{Point3, Similarity3, Vector3};

use crate::cloud::PointCloud;
use crate::error::Result;
use crate::kernel::parallel;
use crate::neighbors::closest::ClosestScratch;
use crate::neighbors::index::NeighborIndex;
use crate::registration::Registration;
use crate::registration::motion::Motion;

/// Source points per parallel task of a pass: small enough to keep both
/// threads busy on a cloud of tens of thousands of points.
const QUERIES_PER_TASK: usize = 4096;

/// The target of a registration: its search index and its positions. The
/// index's centroid (the target's f64 mean) is the working frame's origin.
pub(crate) struct Target<'a> {
    pub(crate) index: NeighborIndex<'a>,
    pub(crate) positions: &'a [Point3<f32>],
}

impl<'a> Target<'a> {
    /// The target `cloud` indexed.
    ///
    /// # Errors
    /// As [`NeighborIndex::new`].
    pub(crate) fn new(cloud: &'a PointCloud) -> Result<Self> {
        Ok(Target {
            index: NeighborIndex::new(cloud)?,
            positions: cloud.positions(),
        })
    }

    /// The working frame's origin: the target's f64 centroid.
    pub(crate) fn origin(&self) -> Vector3<f64> {
        self.index.centroid()
    }
}

/// What a registration step sums over the correspondences of a pass.
pub(crate) trait Sums: Send + Sized {
    /// Adds the pair of the moved source point `moved` and the target point
    /// `target` (both in the working frame), the target's index `at`.
    fn add(&mut self, moved: Vector3<f64>, target: Vector3<f64>, at: usize);

    /// Adds the sums of a later work unit.
    fn merge(&mut self, later: Self);
}

/// Nothing summed: a pass that only measures the fit.
impl Sums for () {
    fn add(&mut self, _moved: Vector3<f64>, _target: Vector3<f64>, _at: usize) {}

    fn merge(&mut self, _later: Self) {}
}

/// The result of a pass: how many source points found a target point, the
/// sum of their squared distances (f64, from the f32 positions), and the
/// step's sums.
pub(crate) struct Pass<S> {
    pub(crate) count: usize,
    pub(crate) squared_sum: f64,
    pub(crate) sums: S,
    /// The order the source points were visited in.
    pub(crate) order: Vec<u32>,
}

impl<S> Pass<S> {
    /// No correspondences yet, summing into `sums`.
    fn empty(sums: S) -> Self {
        Pass {
            count: 0,
            squared_sum: 0.0,
            sums,
            order: Vec::new(),
        }
    }

    /// Open3D's fitness: the fraction of the `source_len` source points
    /// with a correspondence.
    pub(crate) fn fitness(&self, source_len: usize) -> f64 {
        self.count as f64 / source_len as f64
    }

    /// Open3D's inlier RMSE: the root mean squared distance of the
    /// correspondences, 0 without any.
    pub(crate) fn inlier_rmse(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            (self.squared_sum / self.count as f64).sqrt()
        }
    }
}

/// The correspondences of `source` moved by `motion` within `distance` of
/// `target`, summed by `empty()`'s [`Sums`].
///
/// A source point's correspondence is the target point nearest to it (as
/// the neighbour search measures, ties by index) among those within
/// `distance` (inclusive). The moved points are visited in the order of the
/// target's grid cells they fall in, so that consecutive queries share
/// their cells' blocks; the sums follow that order, which depends only on
/// the inputs. `previous` is the order of the pass before (see
/// [`NeighborIndex::query_order`]).
///
/// # Errors
/// [`crate::Error::InvalidParameter`] naming `point` when a moved point is
/// not finite (a motion that overflows f32).
pub(crate) fn pass<S: Sums>(
    target: &Target<'_>,
    source: &[Point3<f32>],
    motion: &Similarity3<f64>,
    distance: f64,
    empty: impl Fn() -> S + Sync,
    previous: Option<&[u32]>,
) -> Result<Pass<S>> {
    let moved = parallel::map_collect(source, |point| motion.transform_point(&point.cast::<f64>()));
    let queries = target.index.centred_queries(&moved)?;
    let order = target.index.query_order(&queries, previous);
    let origin = target.origin();
    let tasks = parallel::ranges(order.len(), QUERIES_PER_TASK);
    let units = parallel::map_parts(tasks, |_, task| {
        let mut buffers = ClosestScratch::default();
        // The pairs are found first and summed after: the target positions
        // they load are scattered, and a loop of loads alone keeps many of
        // those misses in flight where one after each search would wait.
        let pairs: Vec<(u32, u32)> = order[task]
            .iter()
            .filter_map(|&index| {
                let neighbor =
                    target
                        .index
                        .nearest_within(queries[index as usize], distance, &mut buffers)?;
                Some((index, neighbor.index))
            })
            .collect();
        let mut found = Pass::empty(empty());
        for (index, at) in pairs {
            let moved = moved[index as usize];
            let paired = target.positions[at as usize].coords.cast::<f64>();
            found.count += 1;
            found.squared_sum += (moved.coords - paired).norm_squared();
            found
                .sums
                .add(moved.coords - origin, paired - origin, at as usize);
        }
        found
    });
    let mut total = Pass::empty(empty());
    for unit in units {
        total.count += unit.count;
        total.squared_sum += unit.squared_sum;
        total.sums.merge(unit.sums);
    }
    total.order = order;
    Ok(total)
}

/// The fit of `source` moved by `motion` on `target` as Open3D measures
/// it (pairs within `distance`), with the steps taken to find the motion:
/// what the global registrations return.
///
/// # Errors
/// As [`Target::new`] and [`pass`].
pub(crate) fn measured_fit(
    source: &PointCloud,
    target: &PointCloud,
    motion: Motion,
    distance: f64,
    (iterations, converged): (usize, bool),
) -> Result<Registration> {
    let measured = pass(
        &Target::new(target)?,
        source.positions(),
        &motion.similarity(),
        distance,
        || (),
        None,
    )?;
    Ok(Registration {
        transformation: motion,
        fitness: measured.fitness(source.len()),
        inlier_rmse: measured.inlier_rmse(),
        correspondences: measured.count,
        iterations,
        converged,
    })
}
