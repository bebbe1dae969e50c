//! Every point's mean distance to its k nearest other points.
//!
//! A grid with cells of about twice the typical k-th neighbour distance
//! (1.25 times in a cloud filling a volume) answers nearly every point from
//! the 3 x 3 x 3 cells around it, then from 5 x 5 x 5 those whose 3 x 3 x 3
//! cells held more than k points. Before that, the points of blocks many
//! times denser than typical go to a finer grid of their own region
//! ([`crate::neighbors::dense`]). The points still pending (isolated ones)
//! are searched among themselves, which settles those that no other point
//! can be nearer and those beside a surface within a few cells
//! ([`crate::neighbors::sparse`]). A coarser grid of whole cells sized for
//! the points pending before that answers the rest, widening its
//! search while few remain, and when many remain a grid coarser still,
//! sized for them (a lidar's far returns are far sparser than its
//! mid-range, which sized the first). The points whose coarse block held
//! too many points to measure (an outlier beside a dense object, whose
//! coarse cell holds the object) climb grids of doubling cells
//! ([`crate::neighbors::ladder`]). A `kiddo` k-d tree answers whatever is
//! left (clouds of very uneven density). Every path measures the same f32
//! distances and sums them the same way ([`nearest::mean_root`]), so a
//! point's mean does not depend on which path found it, and none depends on
//! the thread count.

use crate::error::Result;
use crate::kernel::bounds::bounding_box;
use crate::neighbors::dense::{CROWDED_BLOCK, search_crowded_blocks};
use crate::neighbors::grid::NeighborGrid;
use crate::neighbors::ladder::climb;
use crate::neighbors::scale::{typical_kth_distance, typical_kth_scale};
use crate::neighbors::search::{MAX_CANDIDATES, Pending, Slot, search};
use crate::neighbors::slots::MeanSlots;
use crate::neighbors::sparse::{FEWEST, answer_among_themselves};
use crate::neighbors::tree::answer_with_tree;

/// Cell size of the first grid, in typical k-th neighbour distances.
const FINE_CELLS: f64 = 2.0;

/// Cell size of the first grid for a cloud filling a volume (its dimension
/// read above [`VOLUME_DIMENSION`]): a 3 x 3 x 3 block of cells of twice the
/// k-th distance holds about fifty times the points of the k-th neighbour's
/// ball there, against about ten on a surface, and a volume's k-th distances
/// vary less from point to point, so smaller cells still settle nearly
/// every point in the first block.
const VOLUME_CELLS: f64 = 1.25;

/// The dimension above which a cloud counts as filling a volume.
const VOLUME_DIMENSION: f64 = 2.5;

/// Cell size of the second grid, in the pending points' typical k-th
/// neighbour distance among themselves (an overestimate), rounded to a
/// whole number of first-grid cells.
const COARSE_CELLS: f64 = 1.5;

/// At most this many pending points are searched ever wider on a coarse
/// grid; more go to a grid coarser still, sized for them.
const WIDENING_LIMIT: usize = 1024;

/// The grids coarser than the first measure blocks of up to this many
/// times the first grid's cap on a block's points: their queries are
/// isolated points, mostly one to a block, and what such a query does not
/// settle goes on to a coarser grid or to the k-d tree over the whole
/// cloud. A flying pixel above a table settles on the coarse grid with a
/// block of tens of thousands of the table's points.
const COARSE_CAP: usize = 8;

/// At most this many grids of whole cells are sized for the pending
/// points, each coarser than the last.
const COARSE_LEVELS: usize = 4;

/// At most this many points left for the k-d tree are searched instead on
/// the coarse grid with no cap on a block's points: building the tree over
/// a million points costs more than measuring a few queries against all of
/// them.
const TOO_FEW_FOR_TREE: usize = 64;

/// Every point's mean distance to its k nearest other points, in the order
/// the neighbour grid sorted the points into, with each one's input index:
/// the searches record their answers in that order, where neighbouring
/// answers share a cache line, rather than scattered over the input order.
pub(crate) struct NeighborMeans {
    /// The means, in grid order.
    pub(crate) means: Vec<f64>,
    /// The input index of each.
    pub(crate) indices: Vec<u32>,
}

/// The mean distance of each of `points` (finite, more than `k`, inside
/// `low`..`high`) to its `k` nearest other points.
pub(crate) fn mean_neighbor_distances(
    points: &[[f32; 3]],
    low: [f64; 3],
    high: [f64; 3],
    k: usize,
) -> Result<NeighborMeans> {
    means_with_cap(
        points,
        (low, high),
        (k, FEWEST),
        (MAX_CANDIDATES, CROWDED_BLOCK * (k + 1)),
    )
}

/// [`mean_neighbor_distances`] measuring blocks of at most `max_candidates`
/// points, taking blocks of more than `crowded` points to a finer grid and
/// searching the unsettled points among themselves when at least `fewest`
/// are left (the tests lower all three to reach every path on small
/// clouds).
fn means_with_cap(
    points: &[[f32; 3]],
    (low, high): ([f64; 3], [f64; 3]),
    (k, fewest): (usize, usize),
    caps: (usize, usize),
) -> Result<NeighborMeans> {
    let means = MeanSlots::new(points.len());
    let indices = fill_means(points, (low, high), (k, fewest), caps, &means)?;
    Ok(NeighborMeans {
        means: means.into_means(),
        indices,
    })
}

/// The mean distance of each of `points` (finite, more than `k`) to its
/// `k` nearest other points, and the f32 squared distance of the farthest
/// of its k + 1 nearest (its reach), both in the order of `points`; blocks
/// capped as `caps` (see [`means_with_cap`]). The points these leave
/// unsettled are not searched among themselves again: a cloud's isolated
/// points are few, and a second round over theirs cost more than it saved.
pub(crate) fn means_and_reaches(
    points: &[[f32; 3]],
    k: usize,
    caps: (usize, usize),
) -> Result<(Vec<f64>, Vec<f32>)> {
    let (low, high) = bounding_box(bytemuck::cast_slice(points))?;
    let slots = MeanSlots::with_reaches(points.len());
    let indices = fill_means(points, (low, high), (k, usize::MAX), caps, &slots)?;
    let (found_means, found_reaches) = slots.into_means_and_reaches();
    let found_reaches = found_reaches.expect("slots made with reaches");
    let mut means = vec![f64::NAN; points.len()];
    let mut reaches = vec![f32::NAN; points.len()];
    for ((&index, mean), reach) in indices.iter().zip(found_means).zip(found_reaches) {
        means[index as usize] = mean;
        reaches[index as usize] = reach;
    }
    Ok((means, reaches))
}

/// Finds every point's mean (see [`mean_neighbor_distances`]) and records
/// it in `means` at its position in the fine grid; returns each position's
/// input index.
fn fill_means(
    points: &[[f32; 3]],
    (low, high): ([f64; 3], [f64; 3]),
    (k, fewest): (usize, usize),
    (max_candidates, crowded): (usize, usize),
    means: &MeanSlots,
) -> Result<Vec<u32>> {
    let scale = typical_kth_scale(points, k);
    let cells = if scale.dimension > VOLUME_DIMENSION {
        VOLUME_CELLS
    } else {
        FINE_CELLS
    };
    let fine_size = scale.distance * cells;
    let fine = NeighborGrid::new(points, low, high, fine_size);
    let everything = search_crowded_blocks(&fine, k, (max_candidates, crowded), means);
    let first = search(
        &fine,
        &everything,
        (k, 1, max_candidates),
        f64::INFINITY,
        means,
        Slot::Position,
    );
    let second = search(
        &fine,
        &first.crowded,
        (k, 2, max_candidates),
        f64::INFINITY,
        means,
        Slot::Position,
    );
    let unsettled = Pending {
        crowded: second.crowded,
        isolated: [first.isolated, second.isolated].concat(),
        overfull: [first.overfull, second.overfull].concat(),
    }
    .into_retry_and_overfull();
    let sizing = unsettled.0.clone();
    let (pending, overfull) =
        answer_among_themselves(&fine, unsettled, (k, fewest), (max_candidates, crowded), means)?;
    let left = if pending.is_empty() && overfull.is_empty() {
        Vec::new()
    } else {
        let coarse_cap = max_candidates.saturating_mul(COARSE_CAP);
        let coarser = search_coarser(
            points,
            &fine,
            (&pending, &overfull, &sizing),
            (k, coarse_cap),
            means,
        );
        let mut left = climb(
            &fine,
            coarser.overfull,
            coarser.first_factor,
            (k, coarse_cap),
            means,
        );
        left.extend(coarser.left);
        left
    };
    let indices = fine.into_ids();
    if !left.is_empty() {
        answer_with_tree(points, &indices, &left, k, means)?;
    }
    Ok(indices)
}

/// What [`search_coarser`] leaves, as positions in the fine grid.
struct Coarser {
    /// The points it could not settle.
    left: Vec<u32>,
    /// Those whose blocks held too many points to measure.
    overfull: Vec<u32>,
    /// How many fine cells along each axis the first coarse grid's cells
    /// span.
    first_factor: u64,
}

/// Searches grids of whole cells of `fine` sized for the `pending` points
/// (positions in `fine`, ascending), the first for the `sizing` points (the
/// pending points before those answered among themselves: the few left are
/// the ones beside denser parts, and a grid sized for their sparseness
/// alone would put much of those parts in their blocks), widening while few
/// remain and sizing a coarser grid for those left when many are; records
/// the means it finds and returns the positions in `fine` it leaves. The
/// `overfull` points (positions in `fine`, ascending) are searched too
/// when they and the points left are few enough.
fn search_coarser(
    points: &[[f32; 3]],
    fine: &NeighborGrid,
    (pending, overfull, sizing): (&[u32], &[u32], &[u32]),
    (k, max_candidates): (usize, usize),
    means: &MeanSlots,
) -> Coarser {
    let mut sizing = Some(sizing);
    let mut pending = pending.to_vec();
    let mut overfull = overfull.to_vec();
    let mut factor = 1;
    let mut first_factor = None;
    for _ in 0..COARSE_LEVELS {
        let sizers = sizing.take().unwrap_or(&pending);
        let size = if sizers.len() > k {
            let sparse: Vec<[f32; 3]> = sizers
                .iter()
                .map(|&position| points[fine.ids()[position as usize] as usize])
                .collect();
            typical_kth_distance(&sparse, k) * COARSE_CELLS
        } else {
            fine.cell_size * 4.0
        };
        factor = ((size / fine.cell_size).round() as u64).max(2 * factor);
        first_factor.get_or_insert(factor);
        let coarse = fine.coarsened(factor);
        let widened = widen(&coarse, (&pending, &overfull), (k, max_candidates), means);
        (pending, overfull) = (widened.left, widened.overfull);
        if !widened.stalled {
            break;
        }
    }
    Coarser {
        left: pending,
        overfull,
        first_factor: first_factor.unwrap_or(factor),
    }
}

/// What [`widen`] leaves, as positions in the grid coarsened from.
struct Widened {
    /// The queries not answered.
    left: Vec<u32>,
    /// Those whose blocks held too many points.
    overfull: Vec<u32>,
    /// Whether it stopped with too many queries left to widen further
    /// (rather than with none left or the whole grid searched).
    stalled: bool,
}

/// Searches `coarse` around the `queries` (positions in the grid it was
/// coarsened from) ever wider while few remain; the `overfull` ones
/// (positions likewise) only once they and the others are few enough to
/// measure without a cap on a block's points.
fn widen(
    coarse: &NeighborGrid,
    (queries, overfull): (&[u32], &[u32]),
    (k, max_candidates): (usize, usize),
    means: &MeanSlots,
) -> Widened {
    let mut queries = grid_positions(coarse, queries);
    let mut overfull = grid_positions(coarse, overfull);
    let widest = coarse.dims.into_iter().max().unwrap_or(1);
    let mut radius = 1;
    let stalled = loop {
        let cap = if queries.len() + overfull.len() <= TOO_FEW_FOR_TREE {
            queries.append(&mut overfull);
            queries.sort_unstable();
            usize::MAX
        } else {
            max_candidates
        };
        if queries.is_empty() {
            break false;
        }
        if radius > 2 && queries.len() > WIDENING_LIMIT {
            break true;
        }
        let (retry, too_many) = search(coarse, &queries, (k, radius, cap), f64::INFINITY, means, Slot::Id)
            .into_retry_and_overfull();
        queries = retry;
        overfull.extend(too_many);
        if radius >= widest {
            break false;
        }
        radius = if radius < 2 {
            radius + 1
        } else {
            (radius * 2).min(widest)
        };
    };
    let in_fine = |positions: Vec<u32>| {
        let mut fine: Vec<u32> = positions
            .into_iter()
            .map(|position| coarse.ids()[position as usize])
            .collect();
        fine.sort_unstable();
        fine
    };
    Widened {
        left: in_fine(queries),
        overfull: in_fine(overfull),
        stalled,
    }
}

/// The positions in `grid`'s order of the points whose ids are `ids`,
/// ascending.
pub(crate) fn grid_positions(grid: &NeighborGrid, ids: &[u32]) -> Vec<u32> {
    if ids.is_empty() {
        return Vec::new();
    }
    let mut is_wanted = vec![false; grid.ids().len()];
    for &id in ids {
        is_wanted[id as usize] = true;
    }
    (0..grid.ids().len() as u32)
        .filter(|&position| is_wanted[grid.ids()[position as usize] as usize])
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::neighbors::nearest;
    use crate::neighbors::wide::Wide;

    /// Every point's mean by sorting its f32 squared distances to all points.
    pub(crate) fn brute_force(points: &[[f32; 3]], k: usize) -> Vec<f64> {
        points
            .iter()
            .map(|query| {
                let mut squared: Vec<f32> = points
                    .iter()
                    .map(|point| {
                        let [dx, dy, dz] = [0, 1, 2].map(|axis| point[axis] - query[axis]);
                        dx * dx + dy * dy + dz * dz
                    })
                    .collect();
                squared.sort_by(f32::total_cmp);
                nearest::mean_root(Wide::new(false), &squared[..=k], k)
            })
            .collect()
    }

    fn bounds(points: &[[f32; 3]]) -> ([f64; 3], [f64; 3]) {
        bounding_box(bytemuck::cast_slice(points)).unwrap()
    }

    /// A dense patch, a sparse halo a hundred times wider, and exact
    /// duplicates: the fine grid, its wider blocks, the coarse grid and its
    /// widening all get work.
    fn uneven_cloud() -> impl Strategy<Value = Vec<[f32; 3]>> {
        (
            prop::collection::vec(prop::array::uniform3(-1.0f32..1.0), 200..700),
            prop::collection::vec(prop::array::uniform3(-100.0f32..100.0), 0..60),
            0usize..30,
        )
            .prop_map(|(mut dense, sparse, duplicates)| {
                for index in 0..duplicates.min(dense.len()) {
                    let copy = dense[index * 7 % dense.len()];
                    dense.push(copy);
                }
                dense.extend(sparse);
                dense
            })
    }

    /// The uneven cloud with a knot a hundredth of its patch's width holding
    /// as many points again: its blocks are crowded on the patch's grid.
    fn knotted_cloud() -> impl Strategy<Value = Vec<[f32; 3]>> {
        (
            uneven_cloud(),
            prop::collection::vec(prop::array::uniform3(0.2f32..0.22), 0..500),
        )
            .prop_map(|(mut points, knot)| {
                points.extend(knot);
                points
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn grid_means_are_the_brute_force_means_bit_for_bit(
            points in knotted_cloud(),
            k in 1usize..24,
            max_candidates in prop_oneof![Just(MAX_CANDIDATES), 30usize..400],
            crowded in prop_oneof![Just(usize::MAX), 30usize..300],
            fewest in prop_oneof![Just(FEWEST), 1usize..40],
        ) {
            prop_assume!(points.len() > k);
            let bounds = bounds(&points);
            let found = means_with_cap(&points, bounds, (k, fewest), (max_candidates, crowded)).unwrap();
            let mut means = vec![f64::NAN; points.len()];
            for (&mean, &index) in found.means.iter().zip(&found.indices) {
                means[index as usize] = mean;
            }
            let expected = brute_force(&points, k);
            for (index, (mean, expected)) in means.iter().zip(&expected).enumerate() {
                prop_assert_eq!(mean.to_bits(), expected.to_bits(), "point {}: {} against {}", index, mean, expected);
            }
        }

        #[test]
        fn tree_means_are_the_brute_force_means_bit_for_bit(points in uneven_cloud(), k in 1usize..24) {
            prop_assume!(points.len() > k);
            let slots = MeanSlots::new(points.len());
            let every: Vec<u32> = (0..points.len() as u32).collect();
            answer_with_tree(&points, &every, &every, k, &slots).unwrap();
            let means = slots.into_means();
            let expected = brute_force(&points, k);
            for (mean, expected) in means.iter().zip(&expected) {
                prop_assert_eq!(mean.to_bits(), expected.to_bits());
            }
        }
    }

    /// A plate, and points above it from just over it to far above: those
    /// the plate's grid leaves are answered among themselves, beside the
    /// plate from the rows of a ball, and the rest on the coarse grids.
    #[test]
    fn points_above_a_plate_get_the_brute_force_means() {
        let mut points: Vec<[f32; 3]> = (0..3600)
            .map(|index| [(index % 60) as f32, (index / 60) as f32, 0.0])
            .collect();
        // A fixed scatter: heights from 1.5 to 60, over the whole plate.
        points.extend((0..700u32).map(|step| {
            let turn = step as f32 * 2.399_963;
            let spread = (step as f32 / 700.0).sqrt() * 30.0;
            [
                30.0 + spread * turn.cos(),
                30.0 + spread * turn.sin(),
                1.5 + (step * 37 % 700) as f32 * 0.084,
            ]
        }));
        let k = 12;
        let found = means_with_cap(&points, bounds(&points), (k, 1), (MAX_CANDIDATES, usize::MAX)).unwrap();
        let expected = brute_force(&points, k);
        for (&mean, &index) in found.means.iter().zip(&found.indices) {
            assert_eq!(
                mean.to_bits(),
                expected[index as usize].to_bits(),
                "point {index}"
            );
        }
    }

    #[test]
    fn a_cloud_of_one_repeated_point_has_zero_means() {
        let points = vec![[3.5f32, -2.0, 7.25]; 40];
        let (low, high) = bounds(&points);
        assert!(
            mean_neighbor_distances(&points, low, high, 5)
                .unwrap()
                .means
                .iter()
                .all(|&mean| mean == 0.0)
        );
    }
}
