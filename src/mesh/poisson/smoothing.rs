//! The damped inverse diagonal of one level's l1 Jacobi smoother, kept
//! sparse: away from the samples it is the Laplacian's alone, one value
//! for most of the grid, so only the nodes the screening reaches hold
//! their own. A full grid of it would be one more array of every node to
//! allocate and to read in every sweep.

use super::MAX_POISSON_DEPTH;
use super::lattice::Lattice;
use super::screening::Screening;
use crate::kernel::parallel;

/// The most nodes a row of any level has.
const MAX_SIDE: usize = (1 << MAX_POISSON_DEPTH) + 1;

/// `damping / (Laplacian diagonal + screening row sum)` at every node.
pub(super) struct SmoothingDiagonal {
    /// The value where the screening does not reach.
    constant: f32,
    /// The nodes the screening reaches, ascending, and their values.
    nodes: Vec<usize>,
    values: Vec<f32>,
    /// Where each row of nodes (constant y and z) starts in `nodes`, and
    /// the end.
    row_starts: Vec<usize>,
    /// The value at each corner of each screening block, in block order.
    block_values: Vec<[f32; 8]>,
    /// The nodes of a row.
    row_len: usize,
}

impl SmoothingDiagonal {
    /// The diagonal of a level of `lattice`'s nodes: `damping` over
    /// `laplacian_entry` plus each node's screening row sums, added in
    /// block order (as a dense grid of the sums would add them).
    pub(super) fn new(screening: &Screening, laplacian_entry: f32, damping: f32, lattice: Lattice) -> Self {
        // Each node's sums keep block order through the sort: the key
        // carries each sum's place in it.
        let mut sums: Vec<(usize, usize, f32)> = screening
            .row_sums()
            .enumerate()
            .map(|(order, (node, sum))| (node, order, sum))
            .collect();
        parallel::sort_unstable_by_key(&mut sums, |&(node, order, _)| (node, order));
        let (mut nodes, mut values) = (Vec::new(), Vec::new());
        let mut block_values = vec![[0.0f32; 8]; sums.len() / 8];
        for run in sums.chunk_by(|a, b| a.0 == b.0) {
            let value = damping
                / run
                    .iter()
                    .fold(laplacian_entry, |total, &(_, _, sum)| total + sum);
            for &(_, order, _) in run {
                block_values[order / 8][order % 8] = value;
            }
            nodes.push(run[0].0);
            values.push(value);
        }
        let row_len = lattice.row();
        let row_starts = (0..=lattice.len() / row_len)
            .map(|row| nodes.partition_point(|&node| node < row * row_len))
            .collect();
        SmoothingDiagonal {
            constant: damping / laplacian_entry,
            nodes,
            values,
            row_starts,
            block_values,
            row_len,
        }
    }

    /// The value at each corner of each screening block, in block order.
    pub(super) fn block_values(&self) -> &[[f32; 8]] {
        &self.block_values
    }

    /// `x = d b` at every node.
    pub(super) fn scale_into(&self, b: &[f32], x: &mut [f32]) {
        let constant = self.constant;
        parallel::map_chunks_mut(x, |chunk, values| {
            let start = chunk * parallel::CHUNK_LEN;
            for (value, b) in values.iter_mut().zip(&b[start..]) {
                *value = b * constant;
            }
        });
        for (&node, &d) in self.nodes.iter().zip(&self.values) {
            x[node] = b[node] * d;
        }
    }

    /// `values = x + d (values + b)` over the nodes `first..` of one row,
    /// `values` shorter than the row.
    pub(super) fn update_row(&self, first: usize, values: &mut [f32], x: &[f32], b: &[f32]) {
        let end = first + values.len();
        let (x, b) = (&x[first..end], &b[first..end]);
        let row = first / self.row_len;
        let range = self.row_starts[row]..self.row_starts[row + 1];
        if range.is_empty() {
            let d = self.constant;
            for ((value, x), b) in values.iter_mut().zip(x).zip(b) {
                *value = x + d * (*value + b);
            }
            return;
        }
        let mut row_values = [self.constant; MAX_SIDE];
        for (&node, &d) in self.nodes[range.clone()].iter().zip(&self.values[range]) {
            if (first..end).contains(&node) {
                row_values[node - first] = d;
            }
        }
        for (((value, x), b), d) in values.iter_mut().zip(x).zip(b).zip(&row_values) {
            *value = x + d * (*value + b);
        }
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::mesh::poisson::domain::Samples;

    proptest! {
        #[test]
        fn the_sparse_diagonal_is_the_dense_one(
            points in prop::collection::vec(prop::array::uniform3(0.0..6.0f64), 1..60),
            values in prop::collection::vec(-1.0..1.0f32, 2 * 9 * 7 * 8),
        ) {
            let lattice = Lattice { nodes: [9, 7, 8] };
            let (len, row) = (lattice.len(), lattice.row());
            let samples = Samples {
                normals: vec![[0.0; 3]; points.len()],
                weights: vec![0.7; points.len()],
                points,
            };
            let screening = Screening::assemble(&samples, 0, lattice, 4.0);
            let diagonal = SmoothingDiagonal::new(&screening, 6.0, 0.8, lattice);
            let mut dense = vec![6.0f32; len];
            for (node, sum) in screening.row_sums() {
                dense[node] += sum;
            }
            dense.iter_mut().for_each(|d| *d = 0.8 / *d);
            let (x, b) = values.split_at(len);
            let mut scaled = vec![0.0; x.len()];
            diagonal.scale_into(b, &mut scaled);
            for node in 0..x.len() {
                prop_assert_eq!(scaled[node], b[node] * dense[node]);
            }
            for row_index in 0..len / row {
                let first = row_index * row + 1;
                let mut updated = x[first..first + row - 2].to_vec();
                diagonal.update_row(first, &mut updated, x, b);
                for (offset, value) in updated.iter().enumerate() {
                    let node = first + offset;
                    prop_assert_eq!(*value, x[node] + dense[node] * (x[node] + b[node]));
                }
            }
            for (block, corners) in diagonal.block_values().iter().enumerate() {
                for (corner, value) in corners.iter().enumerate() {
                    let node = screening.row_sums().nth(block * 8 + corner).unwrap().0;
                    prop_assert_eq!(*value, dense[node]);
                }
            }
        }
    }
}
