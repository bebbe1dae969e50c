//! The voxel grid, and how its voxels are spread over the shards: by whole
//! runs of cells when the grid is dense enough to number them, by a hash of
//! each voxel otherwise.

use nalgebra::Point3;

use crate::kernel::shards::{Place, SHARD_BITS, SHARDS, ShardOf, shard_of_words};
use crate::kernel::simd;

/// Bits of a voxel index per axis: a voxel is three `u32` indices, so a grid
/// may span 2^32 (about 4.3e9) voxels along each axis, 2^96 in all (PCL's
/// 32-bit grid holds 2^31 in all).
pub(super) const INDEX_BITS: u32 = 32;

/// The most cells a dense core may have for each point inside it: its
/// shards' tables, two bytes a cell, then cost at most 32 bytes a point to
/// clear, less than hashing those points' voxels would.
const DENSE_CELLS_PER_POINT: u64 = 16;

/// The most cells a dense shard may hold: a member carries its cell's
/// number within the shard's run in a `u16`.
const DENSE_SHARD_BITS: u32 = 16;

/// A dense core takes 2^6 = 64 of the shards when its shards' tables allow
/// (2^22 cells or fewer), more otherwise: each work unit then holds fewer,
/// longer runs of each shard, to scatter and to sum, which beats spreading
/// every grid over all 256 shards (re-tune with the `voxel_downsample`
/// bench).
const DENSE_TARGET_SHARD_BITS: u32 = 6;

/// A core box that leaves points outside takes at most half of the shards,
/// so that the voxels outside it spread over at least as many.
const SPLIT_CORE_SHARD_BITS: u32 = SHARD_BITS - 1;

/// Points whose voxels are sampled to find a core box (every
/// `len / CORE_SAMPLES`-th point, so the same for any thread count).
const CORE_SAMPLES: usize = 1 << 12;

/// The share of the sampled points left out of a core box at each end of
/// each axis, tried in turn (1 / 200, 1 / 100, 1 / 40, 1 / 20): the far
/// outliers and far returns that stretch a cloud's bounding box a
/// thousandfold are a few percent of its points.
const CORE_TAILS: [usize; 4] = [200, 100, 40, 20];

/// The voxel grid: cubes of edge `voxel_size` from the `origin` corner.
#[derive(Clone, Copy)]
pub(super) struct Grid {
    origin: [f64; 3],
    voxel_size: f64,
}

impl Grid {
    /// The grid of `voxel_size` (finite, `> 0`) from `origin`.
    pub(super) fn new(origin: [f64; 3], voxel_size: f64) -> Self {
        Grid { origin, voxel_size }
    }

    /// The voxel index along `axis` of `coordinate`: the floor of its
    /// distance from the origin in voxels, which may not fit a `u32`.
    pub(super) fn index(&self, axis: usize, coordinate: f64) -> f64 {
        ((coordinate - self.origin[axis]) / self.voxel_size).floor()
    }

    /// The voxel of a point at or beyond `origin` whose voxel index fits a
    /// `u32` (both checked by the caller).
    #[inline(always)]
    pub(super) fn cell(&self, point: &Point3<f32>) -> [u32; 3] {
        [0, 1, 2]
            .map(|axis| simd::floor_to_u32((f64::from(point[axis]) - self.origin[axis]) / self.voxel_size))
    }
}

impl ShardOf for Grid {
    type Item = Point3<f32>;

    /// A hash of the voxel: a sparse grid's voxels spread evenly.
    #[inline(always)]
    fn place(&self, point: &Point3<f32>) -> Place {
        Place::shard(shard_of_words(self.cell(point)))
    }
}

/// A grid whose core, a box of cells holding most of the points, has few
/// enough cells to number them (x-major): each shard of the core takes a
/// run of `2^shift` consecutive cells and finds a cell's voxel by its number
/// within the run, the [`Place`]'s key, in a table: no hashing, and no voxel
/// index worked out twice. The voxels outside the box (far outliers, far
/// returns) are hashed over the shards from `hashed_from` on. A box is a
/// range of the grid's cells, so each voxel is wholly inside or outside it.
#[derive(Clone, Copy)]
pub(super) struct DenseCore {
    grid: Grid,
    /// The box's lowest cell along each axis.
    low: [u32; 3],
    /// The box's highest cell less its lowest, along each axis.
    span: [u32; 3],
    /// The step in cell number of one voxel along x and along y.
    strides: [u32; 2],
    shift: u32,
    /// The first shard of the voxels outside the box: [`SHARDS`] when the
    /// box holds the whole cloud.
    hashed_from: u16,
    /// The number of shards from `hashed_from` on.
    hashed_shards: u32,
}

impl DenseCore {
    /// The core of `grid` for `positions` (not empty), whose highest voxel
    /// along each axis is `last` (each checked to fit a `u32`): the whole
    /// bounding box if it has at most [`DENSE_CELLS_PER_POINT`] cells a
    /// point, otherwise the first box trimmed of [`CORE_TAILS`] of the
    /// sampled points along each axis that has; `None` if no box has.
    pub(super) fn of_cloud(grid: Grid, last: [u32; 3], positions: &[Point3<f32>]) -> Option<Self> {
        let len = positions.len() as u64;
        if let Some(core) = Self::whole(grid, last, len) {
            return Some(core);
        }
        let samples: Vec<[u32; 3]> = positions
            .iter()
            .step_by((positions.len() / CORE_SAMPLES).max(1))
            .map(|point| grid.cell(point))
            .collect();
        let sorted = [0, 1, 2].map(|axis| {
            let mut indices: Vec<u32> = samples.iter().map(|cell| cell[axis]).collect();
            indices.sort_unstable();
            indices
        });
        CORE_TAILS.iter().find_map(|&tail| {
            let cut = samples.len() / tail;
            let low = sorted.each_ref().map(|indices| indices[cut]);
            let high = sorted.each_ref().map(|indices| indices[indices.len() - 1 - cut]);
            let inside = samples
                .iter()
                .filter(|cell| (0..3).all(|axis| (low[axis]..=high[axis]).contains(&cell[axis])))
                .count() as u64;
            Self::split(grid, low, high, inside * len / samples.len() as u64)
        })
    }

    /// The whole grid, whose highest cell is `last`, numbered for a cloud of
    /// `len` points, if it has at most [`DENSE_CELLS_PER_POINT`] cells a
    /// point and its shards' tables fit all the shards.
    pub(super) fn whole(grid: Grid, last: [u32; 3], len: u64) -> Option<Self> {
        Self::numbered(grid, [0; 3], last, len, true)
    }

    /// The box `low..=high` of `grid` numbered, the rest hashed, if it has
    /// at most [`DENSE_CELLS_PER_POINT`] cells for each of the `inside`
    /// points thought to lie in it and its shards' tables fit half the
    /// shards.
    pub(super) fn split(grid: Grid, low: [u32; 3], high: [u32; 3], inside: u64) -> Option<Self> {
        Self::numbered(grid, low, high, inside, false)
    }

    /// The box `low..=high` numbered, holding the `whole` cloud or not.
    fn numbered(grid: Grid, low: [u32; 3], high: [u32; 3], inside: u64, whole: bool) -> Option<Self> {
        let span = [0, 1, 2].map(|axis| high[axis] - low[axis]);
        let [x, y, z] = span.map(|span| u64::from(span) + 1);
        let cells = x.checked_mul(y)?.checked_mul(z)?;
        let bits = cells.next_power_of_two().trailing_zeros();
        let shift = bits.saturating_sub(DENSE_TARGET_SHARD_BITS).min(DENSE_SHARD_BITS);
        let shard_bits = if whole { SHARD_BITS } else { SPLIT_CORE_SHARD_BITS };
        let fits = cells <= DENSE_CELLS_PER_POINT.saturating_mul(inside) && bits <= shift + shard_bits;
        let hashed_from = if whole {
            SHARDS
        } else {
            cells.div_ceil(1 << shift) as usize
        };
        fits.then(|| DenseCore {
            grid,
            low,
            span,
            strides: [(y * z) as u32, z as u32],
            shift,
            hashed_from: hashed_from as u16,
            hashed_shards: (SHARDS - hashed_from) as u32,
        })
    }

    /// The place of the cell `offsets` from the box's lowest one (wrapping
    /// for a cell outside the box): its run of cells and its number within
    /// it, fewer than 2^(8 + 16) cells in all, so the numbers fit a `u32`.
    #[inline(always)]
    fn place_inside(&self, [x, y, z]: [u32; 3]) -> Place {
        let number = x
            .wrapping_mul(self.strides[0])
            .wrapping_add(y.wrapping_mul(self.strides[1]))
            .wrapping_add(z);
        Place {
            shard: (number >> self.shift) as u16,
            key: (number & ((1 << self.shift) - 1)) as u16,
        }
    }

    /// Whether the box holds the whole cloud.
    pub(super) fn is_whole(&self) -> bool {
        usize::from(self.hashed_from) == SHARDS
    }

    /// Number of cells in a dense shard's run.
    pub(super) fn cells_per_shard(&self) -> usize {
        1 << self.shift
    }

    /// Whether `shard` holds a run of the box's cells rather than hashed
    /// voxels.
    pub(super) fn is_dense(&self, shard: usize) -> bool {
        shard < usize::from(self.hashed_from)
    }

    /// The grid, by which the voxels outside the box are found.
    pub(super) fn grid(&self) -> &Grid {
        &self.grid
    }
}

/// A multiplicative hash of a voxel outside a core box, whose top 16 bits
/// spread the voxels over the shards left.
#[inline(always)]
fn outside_hash([x, y, z]: [u32; 3]) -> u32 {
    x.wrapping_mul(0x9e37_79b1) ^ y.wrapping_mul(0x85eb_ca77) ^ z.wrapping_mul(0xc2b2_ae3d)
}

impl ShardOf for DenseCore {
    type Item = Point3<f32>;

    /// The run of cells and the cell's number within it, for a core that
    /// holds the whole cloud (its box starts at the grid's first cell):
    /// no test of the box, no hash.
    #[inline(always)]
    fn place(&self, point: &Point3<f32>) -> Place {
        self.place_inside(self.grid.cell(point))
    }
}

/// A core whose box leaves points outside it, as the scatter sees it.
pub(super) struct SplitCore(pub(super) DenseCore);

impl ShardOf for SplitCore {
    type Item = Point3<f32>;

    /// Inside the box, the run of cells and the cell's number within it;
    /// outside, a hash of the voxel over the shards left. Branch-free (a
    /// cell below the box wraps to a number past its span), so the hash is
    /// worked out for every point: 32-bit multiplies, which vectorise.
    #[inline(always)]
    fn place(&self, point: &Point3<f32>) -> Place {
        let core = &self.0;
        let cell = core.grid.cell(point);
        let offsets = [0, 1, 2].map(|axis| cell[axis].wrapping_sub(core.low[axis]));
        let inside = (0..3).fold(true, |inside, axis| inside & (offsets[axis] <= core.span[axis]));
        let hashed = u32::from(core.hashed_from) + (((outside_hash(cell) >> 16) * core.hashed_shards) >> 16);
        let place = core.place_inside(offsets);
        if inside {
            place
        } else {
            Place::shard(hashed as u16)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The whole box of a grid of unit cells from the origin whose highest
    /// cell is `last`, for as many points as it allows.
    fn whole(last: [u32; 3]) -> Option<DenseCore> {
        DenseCore::whole(Grid::new([0.0; 3], 1.0), last, u64::MAX)
    }

    #[test]
    fn a_core_numbers_every_cell_of_its_box_once_and_hashes_the_rest() {
        let grid = Grid::new([0.0; 3], 1.0);
        let core = DenseCore::split(grid, [2, 1, 3], [6, 3, 9], 1000).unwrap();
        assert_eq!(core.hashed_from, 53, "105 cells, two a shard");
        let mut seen = std::collections::HashSet::new();
        for x in 0..9 {
            for y in 0..5 {
                for z in 0..12 {
                    let place =
                        SplitCore(core).place(&Point3::new(x as f32 + 0.5, y as f32 + 0.5, z as f32 + 0.5));
                    let inside = (2..=6).contains(&x) && (1..=3).contains(&y) && (3..=9).contains(&z);
                    assert_eq!(core.is_dense(usize::from(place.shard)), inside, "{x} {y} {z}");
                    assert!(usize::from(place.shard) < SHARDS);
                    if inside {
                        assert!(usize::from(place.key) < core.cells_per_shard());
                        assert!(seen.insert((place.shard, place.key)));
                    }
                }
            }
        }
        assert_eq!(seen.len(), 5 * 3 * 7);
    }

    #[test]
    fn a_core_takes_64_shards_unless_its_tables_need_more() {
        assert!(whole([9, 9, 9]).unwrap().is_whole());
        let used = |last: [u32; 3]| {
            let core = whole(last).unwrap();
            let cells: u64 = last.iter().map(|&index| u64::from(index) + 1).product();
            (
                cells.div_ceil(core.cells_per_shard() as u64),
                core.cells_per_shard(),
            )
        };
        assert_eq!(used([9, 9, 9]), (63, 16));
        assert_eq!(used([2047, 1023, 0]), (64, 1 << 15));
        assert_eq!(used([2047, 2047, 0]), (64, 1 << 16));
        assert_eq!(used([4095, 4095, 0]), (256, 1 << 16));
    }

    #[test]
    fn sparse_or_huge_boxes_are_not_numbered() {
        let grid = Grid::new([0.0; 3], 1.0);
        assert!(DenseCore::whole(grid, [99, 99, 99], 1_000_000 / 16).is_some());
        assert!(DenseCore::whole(grid, [99, 99, 99], 1_000_000 / 16 - 1).is_none());
        assert!(DenseCore::split(grid, [0; 3], [99, 99, 99], 1_000_000 / 16 - 1).is_none());
        assert!(whole([u32::MAX; 3]).is_none());
        assert!(whole([8191, 4095, 0]).is_none(), "2^25 cells");
        assert!(whole([4095, 4095, 0]).is_some(), "2^24 cells");
        assert!(
            DenseCore::split(grid, [0; 3], [4095, 4095, 0], u64::MAX).is_none(),
            "half the shards"
        );
        assert!(DenseCore::split(grid, [0; 3], [4095, 2047, 0], u64::MAX).is_some());
    }

    #[test]
    fn a_cloud_stretched_by_far_outliers_gets_a_core_box() {
        let grid = Grid::new([0.0; 3], 1.0);
        let mut positions: Vec<Point3<f32>> = (0..100_000)
            .map(|i| {
                Point3::new(
                    (i % 100) as f32 * 0.3,
                    (i / 100 % 100) as f32 * 0.3,
                    (i / 10_000) as f32 * 0.3,
                )
            })
            .collect();
        let core = DenseCore::of_cloud(grid, [29, 29, 2], &positions).unwrap();
        assert!(core.is_whole());
        for i in 0..1000 {
            positions[i * 97] = Point3::new(1e4 + i as f32 * 37.0, (i * i % 5000) as f32, 3e3);
        }
        let last = [10_000 + 999 * 37, 4999, 3000];
        let core = DenseCore::of_cloud(grid, last, &positions).unwrap();
        assert!(!core.is_whole() && core.is_dense(0) && !core.is_dense(SHARDS - 1));
        let dense = |point: &Point3<f32>| core.is_dense(usize::from(SplitCore(core).place(point).shard));
        let (outliers, plate): (Vec<_>, Vec<_>) = positions.iter().partition(|point| point.x >= 1e4);
        assert!(outliers.iter().all(|point| !dense(point)));
        let inside = plate.iter().filter(|point| dense(point)).count();
        assert!(inside * 100 >= plate.len() * 95, "{inside} of {}", plate.len());
    }
}
