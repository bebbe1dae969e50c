//! Ranking a query's candidates: each one's squared distance and index
//! packed into a `u64` key, so that one integer selection orders them
//! nearest first with ties broken by index, whatever path found them.

use crate::neighbors::grid::NeighborGrid;
use crate::neighbors::lists::Neighbor;

/// A grid to search and how its points' ids lead to cloud indices: the
/// index's own grid (ids are indices), or a coarsening of it (ids are
/// positions in the index's grid, `through` its ids).
#[derive(Clone, Copy)]
pub(crate) struct Layer<'g> {
    pub(crate) grid: &'g NeighborGrid,
    pub(crate) through: Option<&'g [u32]>,
}

impl<'g> Layer<'g> {
    /// The index's own grid.
    pub(crate) fn fine(grid: &'g NeighborGrid) -> Self {
        Layer { grid, through: None }
    }
}

/// The sort keys (squared distance above index) of the points at positions
/// `run` of `layer` whose squared distance from `query` is `<= threshold`,
/// skipping the point `skip`.
#[inline(always)]
pub(crate) fn push_keys(
    layer: Layer<'_>,
    query: [f32; 3],
    run: std::ops::Range<usize>,
    skip: Option<u32>,
    threshold: f32,
    keys: &mut Vec<u64>,
) {
    let [xs, ys, zs] = layer.grid.columns();
    let ids = &layer.grid.ids()[run.clone()];
    for (offset, &id) in ids.iter().enumerate() {
        let at = run.start + offset;
        let [dx, dy, dz] = [xs[at] - query[0], ys[at] - query[1], zs[at] - query[2]];
        let squared = (dx * dx + dy * dy) + dz * dz;
        let index = layer.through.map_or(id, |through| through[id as usize]);
        if squared <= threshold && Some(index) != skip {
            keys.push(key_of(squared, index));
        }
    }
}

/// The `keys` within `radius`, at most `max` of them, nearest first, into
/// `found`.
pub(crate) fn finish_radius(keys: &mut Vec<u64>, radius: f64, max: Option<usize>, found: &mut Vec<Neighbor>) {
    let limit = radius * radius;
    keys.retain(|&key| f64::from(f32::from_bits((key >> 32) as u32)) <= limit);
    let kept = max.map_or(keys.len(), |max| max.min(keys.len()));
    select_nearest(keys, kept);
    found.extend(keys[..kept].iter().map(|&key| neighbor_of(key)));
}

/// The first `count` of `keys` made the smallest, in ascending order.
pub(crate) fn select_nearest(keys: &mut [u64], count: usize) {
    if count == 0 {
        return;
    }
    if count < keys.len() {
        keys.select_nth_unstable(count - 1);
    }
    keys[..count].sort_unstable();
}

/// The sort key of a point at squared distance `squared` with index
/// `index`: the distance's bits above the index, so integer order is
/// nearest first and then lowest index.
#[inline(always)]
pub(crate) fn key_of(squared: f32, index: u32) -> u64 {
    u64::from(squared.to_bits()) << 32 | u64::from(index)
}

/// The neighbour a sort key stands for.
pub(crate) fn neighbor_of(key: u64) -> Neighbor {
    Neighbor {
        index: key as u32,
        squared_distance: f32::from_bits((key >> 32) as u32),
    }
}

/// Reusable buffers of one task, and the runs of the last block gathered
/// (known by its grid's address, cell and radius): queries in grid order
/// come cell by cell, so most reuse their cell's.
#[derive(Default)]
pub(crate) struct Scratch {
    pub(crate) keys: Vec<u64>,
    cursors: Vec<Option<usize>>,
    pub(crate) runs: Vec<std::ops::Range<usize>>,
    runs_of: Option<(usize, [u64; 3], u64)>,
}

impl Scratch {
    /// The sort keys of every point of `layer` within the squared distance
    /// `threshold` of `query` (skipping `skip`) in the block within
    /// `block` cells of `cell`, into `self.keys`.
    #[inline(always)]
    pub(crate) fn block_keys(
        &mut self,
        layer: Layer<'_>,
        cell: [u64; 3],
        block: u64,
        query: [f32; 3],
        skip: Option<u32>,
        threshold: f32,
    ) {
        self.gather_runs(layer.grid, cell, block);
        self.keys.clear();
        for run in &self.runs {
            push_keys(layer, query, run.clone(), skip, threshold, &mut self.keys);
        }
    }

    /// The runs of grid positions of the block within `radius` cells of
    /// `cell`, into `self.runs` (kept when they are that block's already).
    pub(crate) fn gather_runs(&mut self, grid: &NeighborGrid, cell: [u64; 3], radius: u64) {
        let block = (std::ptr::from_ref(grid) as usize, cell, radius);
        if self.runs_of == Some(block) {
            return;
        }
        // Each row's cursor may stay where the last block left it when this
        // block is of the same grid and width and its cell comes later in
        // key order: every row then starts at a key no lower than before
        // (a later cell is later in z, or in y at the same z, or in x at
        // the same row), and the cursors only move forward. Queries in
        // cell order so find their rows in a step or two.
        let forward = self.runs_of.is_some_and(|(last_grid, last_cell, last_radius)| {
            last_grid == block.0 && last_radius == radius && row_major(last_cell) <= row_major(cell)
        });
        self.runs_of = Some(block);
        // A block wider than the grid holds all of it: no wider one is needed
        // (a cloud of one repeated point has cells far smaller than any radius).
        let radius = radius.min(grid.dims.into_iter().max().unwrap_or(1));
        let side = (2 * radius + 1) as usize;
        if !forward {
            self.cursors.clear();
            self.cursors.resize(side * side, None);
        }
        self.runs.clear();
        let runs = &mut self.runs;
        grid.for_each_block_run(cell, radius, &mut self.cursors, |run| {
            if !run.is_empty() {
                runs.push(run);
            }
        });
    }
}

/// The order of cells by key, row-major with x fastest: z, then y, then x.
fn row_major([x, y, z]: [u64; 3]) -> [u64; 3] {
    [z, y, x]
}
