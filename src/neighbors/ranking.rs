//! Ranking a query's candidates: each one's squared distance and index
//! packed into a `u64` key, so that one integer selection orders them
//! nearest first with ties broken by index, whatever path found them.

use crate::neighbors::block_copy::BlockCopy;
use crate::neighbors::grid::NeighborGrid;
use crate::neighbors::isolated::CoarseTally;
use crate::neighbors::lists::Neighbor;
use crate::neighbors::wide::Wide;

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
/// `runs` of `layer` whose squared distance from `query` is `<= threshold`,
/// skipping the point `skip`, measured with `wide`'s loops.
#[inline(always)]
pub(crate) fn push_keys(
    wide: Wide,
    layer: Layer<'_>,
    query: [f32; 3],
    runs: &[std::ops::Range<usize>],
    skip: Option<u32>,
    threshold: f32,
    keys: &mut Vec<u64>,
) {
    let ids = layer.grid.ids();
    wide.for_each_within(layer.grid.columns(), runs, query, threshold, |at, squared| {
        let id = ids[at];
        let index = layer.through.map_or(id, |through| through[id as usize]);
        if Some(index) != skip {
            keys.push(key_of(squared, index));
        }
    });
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

/// The neighbours of the `count` smallest of `keys`, nearest first, onto
/// `found`.
pub(crate) fn take_nearest(keys: &mut [u64], count: usize, found: &mut Vec<Neighbor>) {
    select_nearest(keys, count);
    found.extend(keys[..count].iter().map(|&key| neighbor_of(key)));
}

/// Up to this many keys are sorted whole rather than selected from first:
/// the standard library sorts so few with a branch-free network.
const WHOLE_SORT: usize = 32;

/// The first `count` of `keys` made the smallest, in ascending order.
pub(crate) fn select_nearest(keys: &mut [u64], count: usize) {
    if count == 0 {
        return;
    }
    if keys.len() <= WHOLE_SORT {
        keys.sort_unstable();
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

/// The cuts below a k-nearest query's threshold, as fractions of it, whose
/// lowest holding k points bounds the points ranked: the threshold is the
/// previous query's squared reach widened 1.7 times, so the query's own
/// usually falls between 0.5 and 0.7 of it.
const CUTS: [f32; 8] = [0.3, 0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.8];

/// Widths of block whose runs [`Scratch`] keeps apart (0 to 3 cells around
/// the own; wider blocks share the last).
const KEPT_WIDTHS: usize = 4;

/// Reusable buffers of one task: the runs of the last block gathered of
/// each width (known by its grid's address, cell and radius), since queries
/// in grid order come cell by cell and most reuse their cell's, and
/// consecutive queries that need different widths would otherwise gather
/// each block again; and the last k-nearest query's reach, a guess at the
/// next one's.
pub(crate) struct Scratch {
    pub(crate) keys: Vec<u64>,
    blocks: [BlockRuns; KEPT_WIDTHS],
    /// The same for a coarser layer, so that a query on one does not send
    /// the next query's rows on the other back to searching for their
    /// cells.
    coarse_blocks: [BlockRuns; KEPT_WIDTHS],
    /// The squared distance of the last k-nearest query's k-th neighbour.
    pub(crate) reach: Option<f32>,
    /// The loops the candidates are measured with.
    wide: Wide,
    /// The block of 1 cell of the index's own grid around the last query's
    /// cell, copied whole.
    copy: BlockCopy,
    /// The squared distances of the copied points within a query's
    /// threshold, and their indices.
    near: Vec<f32>,
    near_ids: Vec<u32>,
    /// How often the coarse grid settled this task's isolated queries.
    pub(crate) coarse_tally: CoarseTally,
}

/// The runs of grid positions of one block, and the row cursors that found
/// them.
#[derive(Default)]
struct BlockRuns {
    cursors: Vec<Option<usize>>,
    runs: Vec<std::ops::Range<usize>>,
    of: Option<(usize, [u64; 3], u64)>,
}

impl Default for Scratch {
    fn default() -> Self {
        Scratch {
            keys: Vec::new(),
            blocks: Default::default(),
            coarse_blocks: Default::default(),
            reach: None,
            wide: Wide::new(true),
            copy: BlockCopy::default(),
            near: Vec::new(),
            near_ids: Vec::new(),
            coarse_tally: CoarseTally::default(),
        }
    }
}

impl Scratch {
    /// The sort keys of every point of `layer` within the squared distance
    /// `threshold` of `query` (skipping `skip`) in the block within
    /// `block` cells of `cell`, into `self.keys`. The block of 1 cell of
    /// the index's own grid, which most queries need, is measured on a copy
    /// (see [`Scratch::copied_nearest_keys`]).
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
        if layer.through.is_none() && block == 1 {
            let kept = self.pack_copied(layer.grid, (cell, query), threshold);
            self.keys_up_to(kept, threshold, skip);
            return;
        }
        let wide = self.wide;
        let runs = Self::runs_in(&mut self.blocks, &mut self.coarse_blocks, layer, cell, block);
        self.keys.clear();
        push_keys(wide, layer, query, runs, skip, threshold, &mut self.keys);
    }

    /// The sort keys of the `k` nearest points to `query` (skipping `skip`)
    /// within the squared distance `threshold` in the block of 1 cell
    /// around `cell` of the index's own `grid`, and perhaps a few more,
    /// into `self.keys`; `false` when fewer than `k` are within it.
    ///
    /// The block is measured on a copy that the following queries of the
    /// same cell measure too: in whole vectors, the kept lanes packed
    /// without a branch per lane, rather than row by row with a call per
    /// kept point. Only the distances up to the lowest of a few cuts below
    /// `threshold` that holds `k` of them become keys, so that few more
    /// than `k` are ranked.
    #[inline(always)]
    pub(crate) fn copied_nearest_keys(
        &mut self,
        grid: &NeighborGrid,
        (cell, query): ([u64; 3], [f32; 3]),
        skip: Option<u32>,
        threshold: f32,
        k: usize,
    ) -> bool {
        let kept = self.pack_copied(grid, (cell, query), threshold);
        let cut = if kept > WHOLE_SORT {
            // The skipped point, when it is among them, is one of the
            // `wanted` and not a key.
            let wanted = k + usize::from(skip.is_some());
            let cuts = CUTS.map(|fraction| threshold * fraction);
            let counts = self.wide.count_within_each(&self.near, kept, cuts);
            counts
                .iter()
                .position(|&count| count >= wanted)
                .map_or(threshold, |rung| cuts[rung])
        } else {
            threshold
        };
        self.keys_up_to(kept, cut, skip) >= k
    }

    /// How many points the copied block of 1 cell holds.
    pub(crate) fn copied_len(&self) -> usize {
        self.copy.len()
    }

    /// The squared distances from `query` of the points of the block of 1
    /// cell around `cell` of the index's own `grid` within `threshold`, and
    /// their indices, at the front of `self.near` and `self.near_ids`;
    /// returns how many. The block is copied first unless the copy is this
    /// block's already.
    #[inline(always)]
    fn pack_copied(
        &mut self,
        grid: &NeighborGrid,
        (cell, query): ([u64; 3], [f32; 3]),
        threshold: f32,
    ) -> usize {
        if !self.copy.holds(grid, cell) {
            let runs = self.blocks[width_slot(1)].gather(grid, cell, 1);
            self.copy.fill(grid, cell, runs);
        }
        self.copy
            .pack_within(self.wide, (query, threshold), &mut self.near, &mut self.near_ids)
    }

    /// The sort keys of the first `kept` packed points up to the squared
    /// distance `cut` (skipping `skip`) into `self.keys`; returns how many.
    #[inline(always)]
    fn keys_up_to(&mut self, kept: usize, cut: f32, skip: Option<u32>) -> usize {
        // Every key written, the count advanced only for those kept: which
        // are kept is unpredictable, and a branch on it would miss often.
        self.keys.resize(kept, 0);
        let mut count = 0;
        for (&squared, &id) in self.near[..kept].iter().zip(&self.near_ids[..kept]) {
            self.keys[count] = key_of(squared, id);
            count += usize::from(squared <= cut && Some(id) != skip);
        }
        self.keys.truncate(count);
        count
    }

    /// The runs of grid positions of the block within `radius` cells of
    /// `cell` of the index's own `grid` (kept when they are that block's
    /// already).
    pub(crate) fn gather_runs(
        &mut self,
        grid: &NeighborGrid,
        cell: [u64; 3],
        radius: u64,
    ) -> &[std::ops::Range<usize>] {
        self.layer_runs(Layer::fine(grid), cell, radius)
    }

    /// The runs of grid positions of the block within `radius` cells of
    /// `cell` of `layer` (kept when they are that block's already).
    pub(crate) fn layer_runs(
        &mut self,
        layer: Layer<'_>,
        cell: [u64; 3],
        radius: u64,
    ) -> &[std::ops::Range<usize>] {
        Self::runs_in(&mut self.blocks, &mut self.coarse_blocks, layer, cell, radius)
    }

    /// [`Scratch::layer_runs`] from the kept blocks of the index's own grid
    /// (`fine`) or of a coarser layer (`coarse`).
    fn runs_in<'s>(
        fine: &'s mut [BlockRuns; KEPT_WIDTHS],
        coarse: &'s mut [BlockRuns; KEPT_WIDTHS],
        layer: Layer<'_>,
        cell: [u64; 3],
        radius: u64,
    ) -> &'s [std::ops::Range<usize>] {
        let kept = if layer.through.is_some() { coarse } else { fine };
        kept[width_slot(radius)].gather(layer.grid, cell, radius)
    }
}

/// Which of [`Scratch`]'s kept blocks a block within `radius` cells uses.
fn width_slot(radius: u64) -> usize {
    (radius as usize).min(KEPT_WIDTHS - 1)
}

impl BlockRuns {
    /// The runs of grid positions of the block within `radius` cells of
    /// `cell` (kept when they are this one's already).
    fn gather(&mut self, grid: &NeighborGrid, cell: [u64; 3], radius: u64) -> &[std::ops::Range<usize>] {
        let block = (std::ptr::from_ref(grid) as usize, cell, radius);
        if self.of == Some(block) {
            return &self.runs;
        }
        // Each row's cursor may stay where the last block left it when this
        // block is of the same grid and width and its cell comes later in
        // key order: every row then starts at a key no lower than before (a
        // later cell is later in z, or in y at the same z, or in x at the
        // same row), and the cursors only move forward. Queries in cell
        // order so find their rows in a step or two.
        let forward = self.of.is_some_and(|(last_grid, last_cell, last_radius)| {
            last_grid == block.0 && last_radius == radius && row_major(last_cell) <= row_major(cell)
        });
        self.of = Some(block);
        // A block wider than the grid holds all of it: no wider one is
        // needed (a cloud of one repeated point has cells far smaller than
        // any radius).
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
        &self.runs
    }
}

/// The order of cells by key, row-major with x fastest: z, then y, then x.
fn row_major([x, y, z]: [u64; 3]) -> [u64; 3] {
    [z, y, x]
}
