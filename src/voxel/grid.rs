//! The voxel grid, and how its voxels are spread over the shards: by whole
//! runs of cells when the grid is dense enough to number them, by a hash of
//! each voxel otherwise.

use nalgebra::Point3;

use crate::kernel::shards::{Place, SHARD_BITS, ShardOf, shard_of_words};
use crate::kernel::simd;

/// Bits of a voxel index per axis: a voxel is three `u32` indices, so a grid
/// may span 2^32 (about 4.3e9) voxels along each axis, 2^96 in all (PCL's
/// 32-bit grid holds 2^31 in all).
pub(super) const INDEX_BITS: u32 = 32;

/// The most cells a dense grid may have for each point of the cloud: its
/// shards' tables, two bytes a cell, then cost at most 16 bytes a point to
/// clear.
const DENSE_CELLS_PER_POINT: u64 = 8;

/// The most cells a dense grid's shard may hold: its table numbers its
/// voxels in a `u16`, with `u16::MAX` for a cell without one.
const DENSE_SHARD_BITS: u32 = 15;

/// A dense grid takes 2^6 = 64 of the shards when its shards' tables allow
/// (2^21 cells or fewer), up to all of them otherwise: each work unit then
/// holds fewer, longer runs of each shard, to scatter and to sum, which
/// beats spreading every grid over all 256 shards (re-tune with the
/// `voxel_downsample` bench).
const DENSE_TARGET_SHARD_BITS: u32 = 6;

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

/// A grid with few enough cells to number them (x-major): each shard takes
/// a run of `2^shift` consecutive cells and finds a cell's voxel by its
/// number within the run, the [`Place`]'s key, in a table: no hashing, and
/// no voxel index worked out twice.
#[derive(Clone, Copy)]
pub(super) struct DenseGrid {
    grid: Grid,
    /// The step in cell number of one voxel along x and along y.
    strides: [u32; 2],
    shift: u32,
}

impl DenseGrid {
    /// The numbered layout of `grid` over a cloud of `len` points whose
    /// highest voxel along each axis is `last` (each checked to fit a `u32`),
    /// when it has at most [`DENSE_CELLS_PER_POINT`] cells a point and at
    /// most 2^[`DENSE_SHARD_BITS`] a shard; spread over
    /// 2^[`DENSE_TARGET_SHARD_BITS`] shards where that allows.
    pub(super) fn new(grid: Grid, last: [u32; 3], len: usize) -> Option<Self> {
        let [x, y, z] = last.map(|index| u64::from(index) + 1);
        let cells = x.checked_mul(y)?.checked_mul(z)?;
        let bits = cells.next_power_of_two().trailing_zeros();
        let shift = bits.saturating_sub(DENSE_TARGET_SHARD_BITS).min(DENSE_SHARD_BITS);
        (cells <= DENSE_CELLS_PER_POINT.saturating_mul(len as u64) && bits <= shift + SHARD_BITS).then(|| {
            DenseGrid {
                grid,
                strides: [(y * z) as u32, z as u32],
                shift,
            }
        })
    }

    /// Number of cells in a shard's run.
    pub(super) fn cells_per_shard(&self) -> usize {
        1 << self.shift
    }
}

impl ShardOf for DenseGrid {
    type Item = Point3<f32>;

    /// The run of cells and the cell's number within it. Fewer than
    /// 2^(8 + 15) cells in all, so the numbers fit a `u32`.
    #[inline(always)]
    fn place(&self, point: &Point3<f32>) -> Place {
        let [x, y, z] = self.grid.cell(point);
        let number = x * self.strides[0] + y * self.strides[1] + z;
        Place {
            shard: (number >> self.shift) as u16,
            key: (number & ((1 << self.shift) - 1)) as u16,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dense_grid_numbers_every_cell_once() {
        let grid = Grid::new([0.0; 3], 1.0);
        let dense = DenseGrid::new(grid, [4, 2, 6], 1000).unwrap();
        let mut seen = std::collections::HashSet::new();
        for x in 0..5 {
            for y in 0..3 {
                for z in 0..7 {
                    let place = dense.place(&Point3::new(x as f32 + 0.5, y as f32 + 0.5, z as f32 + 0.5));
                    assert!(usize::from(place.key) < dense.cells_per_shard());
                    assert!(seen.insert((place.shard, place.key)));
                }
            }
        }
    }

    #[test]
    fn a_dense_grid_takes_64_shards_unless_its_tables_need_more() {
        let grid = Grid::new([0.0; 3], 1.0);
        let shards = |last: [u32; 3]| {
            let dense = DenseGrid::new(grid, last, usize::MAX).unwrap();
            let cells: u64 = last.iter().map(|&index| u64::from(index) + 1).product();
            (
                cells.div_ceil(dense.cells_per_shard() as u64),
                dense.cells_per_shard(),
            )
        };
        assert_eq!(shards([9, 9, 9]), (63, 16));
        assert_eq!(shards([2047, 1023, 0]), (64, 1 << 15));
        assert_eq!(shards([2047, 2047, 0]), (128, 1 << 15));
        assert_eq!(shards([2047, 4095, 0]), (256, 1 << 15));
    }

    #[test]
    fn sparse_or_huge_grids_are_not_numbered() {
        let grid = Grid::new([0.0; 3], 1.0);
        assert!(DenseGrid::new(grid, [99, 99, 99], 1_000_000 / 8).is_some());
        assert!(DenseGrid::new(grid, [99, 99, 99], 1_000_000 / 8 - 1).is_none());
        assert!(DenseGrid::new(grid, [u32::MAX; 3], usize::MAX).is_none());
        assert!(
            DenseGrid::new(grid, [4095, 4095, 0], usize::MAX).is_none(),
            "2^24 cells"
        );
        assert!(
            DenseGrid::new(grid, [2047, 4095, 0], usize::MAX).is_some(),
            "2^23 cells"
        );
    }
}
