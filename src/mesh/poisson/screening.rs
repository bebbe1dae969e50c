//! The screening term of one grid level: `Σ w b bᵀ` over the samples, with
//! `b` a sample's eight trilinear weights at the corners of its cell, kept
//! as one symmetric 8x8 block per occupied cell.

use super::domain::Samples;
use super::lattice::Lattice;
use crate::kernel::parallel;

/// The upper triangle of a symmetric 8x8 block, row by row.
const BLOCK_LEN: usize = 36;

/// The position of entry `(row, column)` in a block, in either order: the
/// block is symmetric, so both name the one stored entry.
fn packed(row: usize, column: usize) -> usize {
    let (row, column) = (row.min(column), row.max(column));
    row * 8 - row * (row + 1) / 2 + column
}

/// One occupied cell: the node index of its lowest corner and its block.
struct Block {
    base: usize,
    matrix: [f32; BLOCK_LEN],
}

/// The screening blocks of one level, in cell order.
pub(super) struct Screening {
    blocks: Vec<Block>,
    /// Where each slab of cells (constant z) starts in `blocks`, and the end.
    slab_starts: Vec<usize>,
    corners: [usize; 8],
    plane: usize,
}

impl Screening {
    /// The blocks of the level `shift` levels coarser than the samples'
    /// grid, whose `lattice` spans the same box: each sample
    /// weighs `point_weight` times its area, over `8^shift`, which makes the
    /// block the Galerkin restriction of the finest one (trilinear
    /// interpolation from the coarser grid is exact on the finer).
    /// Accumulated in f64 per cell in sample order.
    pub(super) fn assemble(samples: &Samples, shift: u32, lattice: Lattice, point_weight: f64) -> Screening {
        let (row, plane) = (lattice.row(), lattice.plane());
        let corners = [0, 1, row, row + 1, plane, plane + 1, plane + row, plane + row + 1];
        let mut blocks = Vec::new();
        if point_weight > 0.0 {
            let scale = f64::from(1u32 << shift);
            let located: Vec<([usize; 3], [f64; 3])> = samples
                .points
                .iter()
                .map(|point| {
                    let scaled = point.map(|c| c / scale);
                    let cell =
                        [0, 1, 2].map(|axis| (scaled[axis].floor() as usize).min(lattice.nodes[axis] - 2));
                    (cell, [0, 1, 2].map(|axis| scaled[axis] - cell[axis] as f64))
                })
                .collect();
            let mut order: Vec<(usize, u32)> = located
                .iter()
                .enumerate()
                .map(|(index, (cell, _))| (lattice.index(*cell), index as u32))
                .collect();
            parallel::sort_unstable_by_key(&mut order, |&entry| entry);
            let weight_scale = point_weight / scale.powi(3);
            for run in order.chunk_by(|a, b| a.0 == b.0) {
                let mut sums = [0.0f64; BLOCK_LEN];
                for &(_, index) in run {
                    let index = index as usize;
                    let weights = trilinear_weights(&located[index].1);
                    let weight = weight_scale * samples.weights[index];
                    for row in 0..8 {
                        for column in row..8 {
                            sums[packed(row, column)] += weight * weights[row] * weights[column];
                        }
                    }
                }
                blocks.push(Block {
                    base: run[0].0,
                    matrix: sums.map(|s| s as f32),
                });
            }
        }
        let slab_starts = (0..lattice.nodes[2])
            .map(|k| blocks.partition_point(|b| b.base < k * plane))
            .collect();
        Screening {
            blocks,
            slab_starts,
            corners,
            plane,
        }
    }

    /// Each block's row sums (its entries are all `>= 0`) with their
    /// nodes, in block order then corner order: the l1 smoother's share
    /// of the diagonal. With the diagonal entry alone Jacobi diverges
    /// where the samples are dense, since a sample's block has rank one
    /// and an eigenvalue up to eight times its diagonal.
    pub(super) fn row_sums(&self) -> impl Iterator<Item = (usize, f32)> + '_ {
        self.blocks.iter().flat_map(move |block| {
            self.corners.iter().enumerate().map(move |(row, offset)| {
                let sum: f32 = (0..8).map(|column| block.matrix[packed(row, column)]).sum();
                (block.base + offset, sum)
            })
        })
    }

    /// Every entry of every block as `(row node, column node, value)`,
    /// both triangles: the nodes repeat where blocks share them, and their
    /// values add.
    pub(super) fn entries(&self) -> impl Iterator<Item = (usize, usize, f32)> + '_ {
        self.blocks.iter().flat_map(move |block| {
            (0..64).map(move |entry| {
                let (row, column) = (entry / 8, entry % 8);
                let value = block.matrix[packed(row, column)];
                (
                    block.base + self.corners[row],
                    block.base + self.corners[column],
                    value,
                )
            })
        })
    }

    /// `out -= S x`, each block's term at each of its corners times its
    /// `scale` when given (one per corner of each block, in block order).
    /// The blocks of a slab of cells write two slabs of nodes, so the even
    /// slabs run in parallel, then the odd ones: every node adds its
    /// blocks' terms in the same order on any thread count.
    pub(super) fn subtract_product(&self, x: &[f32], out: &mut [f32], scale: Option<&[[f32; 8]]>) {
        let pair = 2 * self.plane;
        for parity in 0..2 {
            let offset = parity * self.plane;
            parallel::map_units_mut(&mut out[offset..], pair, |unit, part| {
                let k = 2 * unit + parity;
                if k + 1 >= self.slab_starts.len() {
                    return;
                }
                let origin = k * self.plane;
                let first = self.slab_starts[k];
                for (index, block) in self.blocks[first..self.slab_starts[k + 1]].iter().enumerate() {
                    let values = self.corners.map(|corner| x[block.base + corner]);
                    for row in 0..8 {
                        let mut sum = 0.0;
                        for (column, value) in values.iter().enumerate() {
                            sum += block.matrix[packed(row, column)] * value;
                        }
                        let node = block.base + self.corners[row];
                        part[node - origin] -= scale.map_or(sum, |scale| scale[first + index][row] * sum);
                    }
                }
            });
        }
    }
}

/// The trilinear weights of the eight corners of a cell (corner bits x, y,
/// z) at `fraction` inside it.
pub(super) fn trilinear_weights(fraction: &[f64; 3]) -> [f64; 8] {
    std::array::from_fn(|corner| {
        (0..3)
            .map(|axis| {
                if corner >> axis & 1 == 1 {
                    fraction[axis]
                } else {
                    1.0 - fraction[axis]
                }
            })
            .product()
    })
}
