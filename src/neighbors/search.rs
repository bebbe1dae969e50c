//! The k-nearest search on a [`NeighborGrid`]: each query point is measured
//! against every point of the block of cells within a radius of its own
//! cell, in one vectorised pass. Its k + 1 smallest squared distances are
//! exact when the largest of them is shorter than the distance from the
//! point to the block's faces: nothing outside can then be nearer. Points
//! for which that cannot be shown stay pending for a larger radius or
//! another grid.
//!
//! Distances are the f32 `(dx² + dy²) + dz²` of kiddo's squared Euclidean
//! metric, so a point's answer is the same whichever search finds it.

use crate::kernel::parallel;
use crate::kernel::simd::{Kernel, dispatch};
use crate::neighbors::candidates::Candidates;
use crate::neighbors::grid::NeighborGrid;
use crate::neighbors::nearest::{Selection, nearest_mean};
use crate::neighbors::slots::MeanSlots;

/// Query points per work unit.
const QUERIES_PER_TASK: usize = 4096;

/// Relative margin by which a candidate's squared distance must stay inside
/// the block's faces: far above the rounding of the cell assignment (f64)
/// and of the f32 distances.
pub(crate) const FACE_MARGIN: f64 = 1e-5;

/// The most points a block may hold for its queries to be measured, unless
/// the caller lifts the cap: a query against more (a sparse point beside a
/// dense region, on a grid sized for sparse points) costs more than the k-d
/// tree's answer, when there are enough such queries to pay for the tree.
pub(crate) const MAX_CANDIDATES: usize = 8192;

/// The queries a search leaves pending, each list in order.
pub(crate) struct Pending {
    /// Those whose block held more than `k` points: a wider block usually
    /// answers them.
    pub(crate) crowded: Vec<u32>,
    /// Those whose block held `k` points or fewer (isolated points), not
    /// measured at all.
    pub(crate) isolated: Vec<u32>,
    /// Those whose block held more than the cap on candidates, not
    /// measured either: for the k-d tree.
    pub(crate) overfull: Vec<u32>,
}

impl Pending {
    /// The crowded and isolated queries in one list, in order (those that
    /// a wider block or a coarser grid may answer), and the overfull ones.
    pub(crate) fn into_retry_and_overfull(self) -> (Vec<u32>, Vec<u32>) {
        let mut retry = self.crowded;
        retry.extend(self.isolated);
        retry.sort_unstable();
        (retry, self.overfull)
    }
}

/// Which slot of [`MeanSlots`] a point's mean goes to.
#[derive(Clone, Copy)]
pub(crate) enum Slot<'a> {
    /// The point's position in the grid searched.
    Position,
    /// The point's id in the grid searched (see [`NeighborGrid::ids`]).
    Id,
    /// The entry of this list at the point's id in the grid searched (a
    /// grid over part of a cloud, whose ids are indices into the part).
    Through(&'a [u32]),
}

impl Slot<'_> {
    /// The slot of the point at `position` in `grid`.
    #[inline(always)]
    pub(crate) fn of(self, grid: &NeighborGrid, position: u32) -> u32 {
        match self {
            Slot::Position => position,
            Slot::Id => grid.ids()[position as usize],
            Slot::Through(slots) => slots[grid.ids()[position as usize] as usize],
        }
    }
}

/// Searches `radius` cells around the cells of `queries` (positions in cell
/// order, ascending) for each one's `k` nearest other points, measuring
/// blocks of at most `max_candidates` points and settling only answers
/// whose k-th distance is below `bound` as well as inside the block (a grid
/// over part of a cloud holds every point only that near its queries),
/// records the means it finds in `means` at their `slot` and returns the
/// positions still pending.
pub(crate) fn search(
    grid: &NeighborGrid,
    queries: &[u32],
    (k, radius, max_candidates): (usize, u64, usize),
    bound: f64,
    means: &MeanSlots,
    slot: Slot,
) -> Pending {
    let tasks: Vec<&[u32]> = queries.chunks(QUERIES_PER_TASK).collect();
    let pending = parallel::map_parts(tasks, |_, queries| {
        let (found, pending) = dispatch(SearchTask {
            grid,
            queries,
            k,
            radius,
            max_candidates,
            bound,
        });
        // Recorded after the search, in a loop of nothing else: a store
        // that misses the cache (a slot far from the last) held up the
        // search's own stores behind it.
        for (&position, &(mean, reach)) in queries.iter().zip(&found) {
            if !mean.is_nan() {
                means.set(slot.of(grid, position), mean, reach);
            }
        }
        pending
    });
    let mut all = Pending {
        crowded: Vec::new(),
        isolated: Vec::new(),
        overfull: Vec::new(),
    };
    for part in pending {
        all.crowded.extend(part.crowded);
        all.isolated.extend(part.isolated);
        all.overfull.extend(part.overfull);
    }
    all
}

/// The search for a run of queries.
struct SearchTask<'a> {
    grid: &'a NeighborGrid,
    queries: &'a [u32],
    k: usize,
    radius: u64,
    max_candidates: usize,
    bound: f64,
}

/// Reusable buffers of one task.
struct Scratch<'a> {
    candidates: Candidates<'a>,
    selection: Selection,
}

impl Kernel for SearchTask<'_> {
    /// Each query's mean (NaN while pending) and reach, and the pending
    /// queries.
    type Output = (Vec<(f64, f32)>, Pending);

    #[inline(always)]
    fn run(self) -> (Vec<(f64, f32)>, Pending) {
        let grid = self.grid;
        let side = 2 * self.radius as usize + 1;
        let mut cursors = vec![None::<usize>; side * side];
        let mut scratch = Scratch {
            candidates: Candidates::new(grid.columns()),
            selection: Selection::default(),
        };
        let mut pending = Pending {
            crowded: Vec::new(),
            isolated: Vec::new(),
            overfull: Vec::new(),
        };
        let mut found = vec![(f64::NAN, f32::NAN); self.queries.len()];
        let mut reach = None;
        let mut cell = None::<usize>;
        let mut faces = [(0.0, 0.0); 3];
        for (&position, slot) in self.queries.iter().zip(&mut found) {
            let own = position_cell(grid, cell, position);
            if cell != Some(own) {
                cell = Some(own);
                let coordinates = grid.cell_coordinates(grid.cell_keys[own]);
                gather_block(grid, coordinates, self.radius, &mut cursors, &mut scratch);
                faces = grid.block_faces(coordinates, self.radius);
            }
            if scratch.candidates.len() <= self.k {
                pending.isolated.push(position);
                continue;
            }
            if scratch.candidates.len() > self.max_candidates {
                pending.overfull.push(position);
                continue;
            }
            let query = grid.coordinates.each_ref().map(|axis| axis[position as usize]);
            match mean_distance(query, (&faces, self.bound), reach, self.k, &mut scratch) {
                Some((mean, farthest)) => {
                    *slot = (mean, farthest);
                    reach = Some(farthest);
                }
                None => pending.crowded.push(position),
            }
        }
        (found, pending)
    }
}

/// The cell holding the point at `position`, at or after the cell `from`.
#[inline(always)]
fn position_cell(grid: &NeighborGrid, from: Option<usize>, position: u32) -> usize {
    let starts = &grid.cell_starts;
    let mut cell = from.unwrap_or(0);
    if starts[cell + 1] <= position {
        cell += 1;
        if starts[cell + 1] <= position {
            cell += starts[cell..].partition_point(|&start| start <= position) - 1;
        }
    }
    cell
}

/// Copies the points of the block of cells within `radius` cells of the
/// cell at `coordinates` into `scratch`, advancing one cursor per row.
///
/// The rows are walked here rather than through
/// [`NeighborGrid::for_each_block_run`], whose closure made the whole search
/// slower (the `statistical_outliers` bench shows it); both take each row's
/// run from [`NeighborGrid::row_run`].
#[inline(always)]
fn gather_block(
    grid: &NeighborGrid,
    coordinates: [u64; 3],
    radius: u64,
    cursors: &mut [Option<usize>],
    scratch: &mut Scratch,
) {
    let [nx, ny, nz] = grid.dims;
    scratch.candidates.clear();
    let low_x = coordinates[0].saturating_sub(radius);
    let high_x = (coordinates[0] + radius).min(nx - 1);
    let side = 2 * radius + 1;
    for z in coordinates[2].saturating_sub(radius)..=(coordinates[2] + radius).min(nz - 1) {
        for y in coordinates[1].saturating_sub(radius)..=(coordinates[1] + radius).min(ny - 1) {
            let row = ((z + radius - coordinates[2]) * side + (y + radius - coordinates[1])) as usize;
            let row_start = (z * ny + y) * nx;
            let run = grid.row_run(&mut cursors[row], row_start + low_x, row_start + high_x + 1);
            scratch.candidates.add(run);
        }
    }
    scratch.candidates.seal();
}

/// The distance from `query` to the nearest of the block's `faces`.
#[inline(always)]
pub(crate) fn inside_distance(query: [f32; 3], faces: &[(f64, f64); 3]) -> f64 {
    (0..3)
        .map(|axis| {
            let at = f64::from(query[axis]);
            (at - faces[axis].0).min(faces[axis].1 - at)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Whether the block within `radius` cells of `cell` of `grid` holds the
/// whole grid, and the f32 squared distances from `query` surely shorter
/// than the way out of it (all of them when it holds the whole grid): k
/// points within that settle a k-nearest query, as no point outside can be
/// nearer.
#[inline(always)]
pub(crate) fn block_limit(grid: &NeighborGrid, cell: [u64; 3], radius: u64, query: [f32; 3]) -> (bool, f32) {
    if grid.block_covers_grid(cell, radius) {
        (true, f32::INFINITY)
    } else {
        let inside = inside_distance(query, &grid.block_faces(cell, radius));
        (false, squared_limit(inside.max(0.0)))
    }
}

/// The f32 squared distances that are surely shorter than `distance`.
#[inline(always)]
pub(crate) fn squared_limit(distance: f64) -> f32 {
    below_f32(distance * distance * (1.0 - FACE_MARGIN))
}

/// The mean distance of `query` to its `k` nearest other points among the
/// gathered block, with the squared distance of the farthest of the k + 1
/// nearest (itself included), or `None` when points outside the block, or
/// beyond `bound`, might be nearer. `reach` is that squared distance for
/// the previous query.
#[inline(always)]
fn mean_distance(
    query: [f32; 3],
    (faces, bound): (&[(f64, f64); 3], f64),
    reach: Option<f32>,
    k: usize,
    scratch: &mut Scratch,
) -> Option<(f64, f32)> {
    let limit = squared_limit(inside_distance(query, faces).min(bound));
    nearest_mean(
        &scratch.candidates,
        query,
        limit,
        reach,
        k,
        &mut scratch.selection,
    )
}

/// The largest f32 not above `value` (non-negative).
fn below_f32(value: f64) -> f32 {
    if value >= f64::from(f32::MAX) {
        return f32::MAX;
    }
    let rounded = value as f32;
    if f64::from(rounded) > value {
        rounded.next_down()
    } else {
        rounded
    }
}
