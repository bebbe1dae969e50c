//! DBSCAN on a grid of cells whose diagonal is just under the radius, after
//! Gunawan (2013) and de Berg, Gunawan and Roeloffzen (2017): any two points
//! of a cell are within the radius of each other, so a cell of at least
//! `min_points` points is all core without a search, the core points of a
//! cell are one part without a link for each pair, and the parts of two
//! neighbouring cells join when any one pair of their core points is within
//! the radius, which need not be looked for once the two are joined. What is
//! left to measure: the points of sparse cells, counting their neighbours
//! only up to `min_points`; the pairs of cells not yet joined, up to their
//! first pair within the radius; and the border points.
//!
//! "Within" is the neighbour index's (see [`crate::Neighbor`]): the f32
//! squared distance between the same centred coordinates, at most the
//! squared radius; so the core points, the parts and the border points are
//! the ones the index's searches find.

use std::ops::Range;
use std::sync::atomic::AtomicU32;

use super::parts::{self, NOISE};
use crate::kernel::parallel;
use crate::kernel::simd::{Kernel, dispatch};
use crate::neighbors::centred::Centred;
use crate::neighbors::grid::NeighborGrid;

/// The cell's edge in radii: its diagonal, √3 edges, stays a relative 1e-5
/// inside the radius, far above the rounding of the cell assignment (f64)
/// and of the f32 distances.
const EDGE_IN_RADII: f64 = (1.0 - 1e-5) / 1.732_050_807_568_877_2;

/// How many cells a block reaches either way along each axis: a point
/// within the radius of another is less than two edges away along each.
const REACH: u64 = 2;

/// Rows of a block: (2 [`REACH`] + 1)^2.
const ROWS: usize = 25;

/// Occupied cells per parallel task.
const CELLS_PER_TASK: usize = 2048;

/// No core point in a cell.
const NO_CORE: u32 = u32::MAX;

/// Each point's cluster number (or [`NOISE`]), in input order, by the
/// definitions of [`crate::Dbscan`]; `None` when the cloud's extent is so
/// large against `radius` that the grid cannot have cells that small.
pub(super) fn labels_on_cells(centred: &Centred, radius: f64, min_points: usize) -> Option<Vec<u32>> {
    let edge = radius * EDGE_IN_RADII;
    let grid = NeighborGrid::new(&centred.points, centred.low, centred.high, edge);
    if grid.cell_size > edge {
        return None;
    }
    let [xs, ys, zs] = grid.columns();
    let points = parallel::map_collect_enumerated(&xs[..grid.ids().len()], |position, &x| {
        [x, ys[position], zs[position]]
    });
    let cells = Cells {
        grid: &grid,
        points,
        limit: squared_limit(radius),
        min_points,
    };
    let tasks = parallel::ranges(grid.cell_keys.len(), CELLS_PER_TASK);
    let core: Vec<bool> = parallel::map_parts(tasks.clone(), |_, task| {
        dispatch(CountTask { cells: &cells, task })
    })
    .concat();
    let firsts: Vec<u32> = parallel::map_collect_enumerated(&grid.cell_keys, |cell, _| {
        cells
            .positions(cell)
            .find(|&position| core[position])
            .map_or(NO_CORE, |position| position as u32)
    });
    // The parts are over grid positions, not input indices: the links of
    // neighbouring cells then touch neighbouring entries.
    let parent = parts::singletons(core.len());
    let [near, all] = later_rows();
    let link = |rows: &[Row], known: Option<&[u32]>| {
        parallel::map_parts(tasks.clone(), |_, task| {
            dispatch(LinkTask {
                cells: &cells,
                task,
                rows,
                core: &core,
                firsts: &firsts,
                known,
                parent: &parent,
            })
        })
    };
    link(&near, None);
    // Most cells are joined to the farther cells of their blocks through
    // the nearer ones: a root of each cell's part read once, where it stays
    // an ancestor, settles those pairs (and the nearer ones already joined)
    // without walking to their roots.
    let known = parallel::map_collect(&firsts, |&first| {
        if first == NO_CORE {
            NO_CORE
        } else {
            parts::root(&parent, first)
        }
    });
    link(&all, Some(&known));
    let by_position = numbered_by_lowest_index(&core, &parent, grid.ids());
    let border: Vec<u32> = parallel::map_parts(tasks, |_, task| {
        dispatch(BorderTask {
            cells: &cells,
            task,
            core: &core,
            numbers: &by_position,
        })
    })
    .concat();
    let mut numbers = vec![NOISE; core.len()];
    for (position, &id) in grid.ids().iter().enumerate() {
        numbers[id as usize] = if core[position] {
            by_position[position]
        } else {
            border[position]
        };
    }
    Some(numbers)
}

/// Each core point's cluster number by grid position ([`NOISE`] for the
/// others), the parts of `parent` (over grid positions) numbered in the
/// order of their lowest input index (`ids` by position).
fn numbered_by_lowest_index(core: &[bool], parent: &[AtomicU32], ids: &[u32]) -> Vec<u32> {
    let roots: Vec<u32> = parallel::map_collect_enumerated(core, |position, &is_core| {
        if is_core {
            parts::root(parent, position as u32)
        } else {
            NOISE
        }
    });
    let mut lowest = vec![u32::MAX; core.len()];
    for (&root, &id) in roots.iter().zip(ids) {
        if root != NOISE {
            lowest[root as usize] = lowest[root as usize].min(id);
        }
    }
    let mut order: Vec<(u32, u32)> = (0..core.len() as u32)
        .filter(|&position| roots[position as usize] == position)
        .map(|root| (lowest[root as usize], root))
        .collect();
    order.sort_unstable();
    let mut number_of_root = vec![NOISE; core.len()];
    for (number, &(_, root)) in order.iter().enumerate() {
        number_of_root[root as usize] = number as u32;
    }
    parts::numbers_of_roots(&roots, &number_of_root)
}

/// The largest f32 squared distance within `radius`: an f32 is at most
/// `radius²` in f64 exactly when it is at most this.
fn squared_limit(radius: f64) -> f32 {
    let squared = radius * radius;
    let rounded = squared as f32;
    if f64::from(rounded) > squared {
        rounded.next_down()
    } else {
        rounded
    }
}

/// The grid and what the passes over it share.
struct Cells<'a> {
    grid: &'a NeighborGrid,
    /// The grid's points, in its order, each point's coordinates together:
    /// a block's rows are a few points each, and one cache line a row
    /// costs less than one per coordinate.
    points: Vec<[f32; 3]>,
    /// See [`squared_limit`].
    limit: f32,
    min_points: usize,
}

impl Cells<'_> {
    /// The positions of the points of occupied cell `cell`.
    #[inline(always)]
    fn positions(&self, cell: usize) -> Range<usize> {
        self.positions_of(cell..cell + 1)
    }

    /// The point at `position`.
    #[inline(always)]
    fn point(&self, position: usize) -> [f32; 3] {
        self.points[position]
    }

    /// Whether the points at `a` and `b` are within the radius.
    #[inline(always)]
    fn within(&self, a: [f32; 3], b: [f32; 3]) -> bool {
        let [dx, dy, dz] = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        (dx * dx + dy * dy) + dz * dz <= self.limit
    }

    /// How many of the points at `run` are within the radius of `query`.
    #[inline(always)]
    fn count_within(&self, run: Range<usize>, query: [f32; 3]) -> usize {
        self.points[run]
            .iter()
            .map(|&point| usize::from(self.within(query, point)))
            .sum()
    }

    /// The coordinates of occupied cell `cell`.
    #[inline(always)]
    fn coordinates(&self, cell: usize) -> [i64; 3] {
        let grid = self.grid;
        grid.cell_coordinates(grid.cell_keys[cell])
            .map(|coordinate| coordinate as i64)
    }

    /// The occupied cells, as indices into the grid's cells, of the row
    /// `(dy, dz, [low, high])` of the block around the cell at `at`: offsets
    /// in y and z, and the span of x offsets; found from the row's cursor.
    #[inline(always)]
    fn row(&self, at: [i64; 3], (dy, dz, [low, high]): Row, cursor: &mut Option<usize>) -> Range<usize> {
        let grid = self.grid;
        let [nx, ny, nz] = grid.dims.map(|cells| cells as i64);
        let (y, z) = (at[1] + dy, at[2] + dz);
        let (low_x, high_x) = ((at[0] + low).max(0), (at[0] + high).min(nx - 1));
        if !(0..ny).contains(&y) || !(0..nz).contains(&z) || low_x > high_x {
            return 0..0;
        }
        let start = ((z * ny + y) * nx) as u64;
        grid.row_cells(cursor, start + low_x as u64, start + high_x as u64 + 1)
    }

    /// The positions of the points of the occupied cells `cells`.
    #[inline(always)]
    fn positions_of(&self, cells: Range<usize>) -> Range<usize> {
        self.grid.cell_starts[cells.start] as usize..self.grid.cell_starts[cells.end] as usize
    }
}

/// A row of a block around a cell: its offsets in y and z from the cell,
/// and the span of its x offsets.
type Row = (i64, i64, [i64; 2]);

/// Every row of a block, nearest rows first (a count stops early).
fn all_rows() -> Vec<Row> {
    let reach = REACH as i64;
    let mut rows: Vec<Row> = (-reach..=reach)
        .flat_map(|dz| (-reach..=reach).map(move |dy| (dy, dz, [-reach, reach])))
        .collect();
    rows.sort_by_key(|&(dy, dz, _)| (dy * dy + dz * dz, dz, dy));
    rows
}

/// The cells of a block after its own in key order, those one cell away
/// along every axis and all of them: each pair of cells is then looked at
/// once in each list.
fn later_rows() -> [Vec<Row>; 2] {
    let rows_within = |reach: i64| {
        let mut rows = vec![(0, 0, [1, reach])];
        rows.extend((1..=reach).map(|dy| (dy, 0, [-reach, reach])));
        rows.extend((1..=reach).flat_map(|dz| (-reach..=reach).map(move |dy| (dy, dz, [-reach, reach]))));
        rows
    };
    [rows_within(1), rows_within(REACH as i64)]
}

/// Which points of a run of cells are core.
struct CountTask<'a> {
    cells: &'a Cells<'a>,
    task: Range<usize>,
}

impl Kernel for CountTask<'_> {
    /// One flag per point of the task's cells, in grid order.
    type Output = Vec<bool>;

    #[inline(always)]
    fn run(self) -> Vec<bool> {
        let cells = self.cells;
        let rows = all_rows();
        let mut cursors = [None; ROWS];
        let mut runs = Vec::with_capacity(ROWS);
        let mut core = Vec::new();
        for cell in self.task {
            let points = cells.positions(cell);
            if points.len() >= cells.min_points {
                core.resize(core.len() + points.len(), true);
                continue;
            }
            // Rows are looked up as a count first needs them: most points
            // reach `min_points` in the nearest few.
            let at = cells.coordinates(cell);
            runs.clear();
            for position in points {
                let query = cells.point(position);
                let mut count = 0;
                for (index, row) in rows.iter().enumerate() {
                    if count >= cells.min_points {
                        break;
                    }
                    if index == runs.len() {
                        runs.push(cells.positions_of(cells.row(at, *row, &mut cursors[index])));
                    }
                    count += cells.count_within(runs[index].clone(), query);
                }
                core.push(count >= cells.min_points);
            }
        }
        core
    }
}

/// The links of a run of cells: their own core points, and the first pair
/// within the radius with each later cell of their blocks not yet joined.
struct LinkTask<'a> {
    cells: &'a Cells<'a>,
    task: Range<usize>,
    /// Each point's flag, in grid order.
    core: &'a [bool],
    /// Which cells of the blocks to look at.
    rows: &'a [Row],
    /// Each cell's first core point, or [`NO_CORE`].
    firsts: &'a [u32],
    /// An ancestor of each cell's part, or [`NO_CORE`], if known.
    known: Option<&'a [u32]>,
    /// The parts, by grid position.
    parent: &'a [AtomicU32],
}

impl Kernel for LinkTask<'_> {
    type Output = ();

    #[inline(always)]
    fn run(self) {
        let cells = self.cells;
        let rows = self.rows;
        let mut cursors = [None; ROWS];
        let mut runs = Vec::with_capacity(ROWS);
        let mut own = Vec::new();
        for cell in self.task {
            let first = self.firsts[cell];
            if first == NO_CORE {
                continue;
            }
            own.clear();
            own.extend(
                cells
                    .positions(cell)
                    .filter(|&position| self.core[position])
                    .map(|position| cells.point(position)),
            );
            if self.known.is_none() {
                for position in cells.positions(cell).skip(1) {
                    if self.core[position] {
                        parts::link(self.parent, first, position as u32);
                    }
                }
            }
            let at = cells.coordinates(cell);
            runs.clear();
            runs.extend(
                rows.iter()
                    .zip(&mut cursors)
                    .map(|(&row, cursor)| cells.row(at, row, cursor)),
            );
            // A root once found stays an ancestor of the cell's part: when
            // the other cell's root is that, the two are already joined.
            let mut own_root = parts::root(self.parent, first);
            for other in runs.iter().flat_map(Range::clone) {
                let other_first = self.firsts[other];
                if other_first == NO_CORE
                    || self.known.is_some_and(|known| known[other] == known[cell])
                    || parts::root(self.parent, other_first) == own_root
                {
                    continue;
                }
                let joined = cells
                    .positions(other)
                    .filter(|&position| self.core[position])
                    .any(|position| {
                        let point = cells.point(position);
                        own.iter().any(|&mine| cells.within(mine, point))
                    });
                if joined {
                    parts::link(self.parent, first, other_first);
                    own_root = parts::root(self.parent, first);
                }
            }
        }
    }
}

/// The cluster each point of a run of cells that is not core joins: the
/// lowest-numbered of the core points within the radius.
struct BorderTask<'a> {
    cells: &'a Cells<'a>,
    task: Range<usize>,
    core: &'a [bool],
    /// Each core point's cluster number, by grid position.
    numbers: &'a [u32],
}

impl Kernel for BorderTask<'_> {
    /// One number per point of the task's cells ([`NOISE`] for core points
    /// and noise), in grid order.
    type Output = Vec<u32>;

    #[inline(always)]
    fn run(self) -> Vec<u32> {
        let cells = self.cells;
        let rows = all_rows();
        let mut cursors = [None; ROWS];
        let mut runs = Vec::with_capacity(ROWS);
        let mut border = Vec::new();
        for cell in self.task {
            let points = cells.positions(cell);
            if points.clone().all(|position| self.core[position]) {
                border.resize(border.len() + points.len(), NOISE);
                continue;
            }
            let at = cells.coordinates(cell);
            runs.clear();
            runs.extend(
                rows.iter()
                    .zip(&mut cursors)
                    .map(|(&row, cursor)| cells.positions_of(cells.row(at, row, cursor))),
            );
            for position in points {
                if self.core[position] {
                    border.push(NOISE);
                    continue;
                }
                let query = cells.point(position);
                let nearest_cluster = runs
                    .iter()
                    .flat_map(Range::clone)
                    .filter(|&other| self.core[other] && cells.within(query, cells.point(other)))
                    .map(|other| self.numbers[other])
                    .min()
                    .unwrap_or(NOISE);
                border.push(nearest_cluster);
            }
        }
        border
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;
    use proptest::prelude::*;

    use super::*;
    use crate::cloud::PointCloud;
    use crate::cluster::dbscan::Dbscan;

    /// The labels of the cells and of the neighbour index's searches.
    fn both(points: &[[f32; 3]], radius: f64, min_points: usize) -> (Vec<u32>, Vec<u32>) {
        let cloud = PointCloud::new(points.iter().map(|&p| Point3::from(p)).collect());
        let centred = Centred::of(cloud.positions()).unwrap();
        let on_cells = labels_on_cells(&centred, radius, min_points).expect("a grid of small cells");
        let by_index = cloud.labels_by_index(&Dbscan::new(radius, min_points)).unwrap();
        (on_cells, by_index)
    }

    /// Clusters, lines, repeated points and scattered noise, near the origin
    /// or around 1e5.
    fn scenes() -> impl Strategy<Value = Vec<[f32; 3]>> {
        let blob = (prop::array::uniform3(-10.0f32..10.0), 1usize..60, 0.1f32..2.0);
        (
            prop::collection::vec(blob, 1..5),
            prop::collection::vec(prop::array::uniform3(-12.0f32..12.0), 0..40),
            prop::collection::vec((0usize..200, 1usize..4), 0..10),
            prop::bool::ANY,
            any::<u64>(),
        )
            .prop_map(|(blobs, noise, repeats, far, seed)| {
                let mut state = seed | 1;
                let mut next = move || {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    (state >> 40) as f32 / (1u64 << 24) as f32 - 0.5
                };
                let mut points: Vec<[f32; 3]> = Vec::new();
                for (which, (centre, count, spread)) in blobs.into_iter().enumerate() {
                    for _ in 0..count {
                        let along = next() * spread * 4.0;
                        points.push(if which % 3 == 2 {
                            [centre[0] + along, centre[1] + along * 0.5, centre[2]]
                        } else {
                            [0, 1, 2].map(|axis| centre[axis] + next() * spread)
                        });
                    }
                }
                points.extend(noise);
                for (at, times) in repeats {
                    if let Some(&point) = points.get(at % points.len().max(1)) {
                        points.extend(std::iter::repeat_n(point, times));
                    }
                }
                if far {
                    for point in &mut points {
                        *point = point.map(|value| value + 1e5);
                    }
                }
                points
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]

        #[test]
        fn the_cells_find_the_index_searches_labels(
            points in scenes(),
            radius in 0.05f64..3.0,
            min_points in 1usize..12,
        ) {
            prop_assume!(!points.is_empty());
            let (on_cells, by_index) = both(&points, radius, min_points);
            prop_assert_eq!(on_cells, by_index);
        }
    }

    #[test]
    fn pairs_at_the_radius_are_within_as_the_index_measures_them() {
        // A lattice of spacing 1 with radius 1: each point's axis
        // neighbours lie exactly at the radius, its diagonal ones beyond.
        let points: Vec<[f32; 3]> = (0..64)
            .map(|i| [(i % 4) as f32, (i / 4 % 4) as f32, (i / 16) as f32])
            .collect();
        for min_points in [2, 4, 5, 7, 8] {
            let (on_cells, by_index) = both(&points, 1.0, min_points);
            assert_eq!(on_cells, by_index, "min_points {min_points}");
        }
    }

    #[test]
    fn a_radius_too_small_for_the_extent_gets_no_grid() {
        let cloud = PointCloud::new(vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(0.001, 0.0, 0.0),
            Point3::new(0.002, 0.0, 0.0),
            Point3::new(1e4, 0.0, 0.0),
        ]);
        let centred = Centred::of(cloud.positions()).unwrap();
        assert!(labels_on_cells(&centred, 0.0015, 2).is_none());
        let labels = cloud.dbscan_labels(&Dbscan::new(0.0015, 2)).unwrap();
        assert_eq!(labels, vec![Some(0), Some(0), Some(0), None]);
    }
}
