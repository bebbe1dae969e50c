//! The nodes of one box-shaped grid level and their order in its arrays:
//! x fastest, then y, then z.

/// Coarsening stops once no axis has more cells than this: the coarsest
/// level is solved exactly, at most 7³ interior nodes.
const COARSEST_CELLS: usize = 8;

/// A level's nodes along each axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Lattice {
    pub(super) nodes: [usize; 3],
}

impl Lattice {
    /// The lattice of the corners of `cells` cells along each axis.
    pub(super) fn of_cells(cells: [usize; 3]) -> Lattice {
        Lattice {
            nodes: cells.map(|c| c + 1),
        }
    }

    /// All the nodes.
    pub(super) fn len(self) -> usize {
        self.nodes.iter().product()
    }

    /// The nodes of a row (constant y and z).
    pub(super) fn row(self) -> usize {
        self.nodes[0]
    }

    /// The nodes of a slab (constant z).
    pub(super) fn plane(self) -> usize {
        self.nodes[0] * self.nodes[1]
    }

    /// The array index of node `[i, j, k]`.
    pub(super) fn index(self, [i, j, k]: [usize; 3]) -> usize {
        (k * self.nodes[1] + j) * self.nodes[0] + i
    }

    /// The node at an array index.
    pub(super) fn node(self, index: usize) -> [usize; 3] {
        let [nx, ny, _] = self.nodes;
        [index % nx, index / nx % ny, index / (nx * ny)]
    }

    /// Whether the node at an array index lies inside the grid, on no face.
    pub(super) fn is_interior(self, index: usize) -> bool {
        let node = self.node(index);
        (0..3).all(|axis| node[axis] > 0 && node[axis] + 1 < self.nodes[axis])
    }

    /// The next coarser level, half the cells along each axis, while every
    /// axis has an even number of cells and would keep at least two (the
    /// coarser nodes are then every other node of this level), and some
    /// axis has more than [`COARSEST_CELLS`].
    pub(super) fn coarser(self) -> Option<Lattice> {
        let cells = self.nodes.map(|n| n - 1);
        let halves = cells.iter().all(|&c| c.is_multiple_of(2) && c >= 4);
        let large = cells.iter().any(|&c| c > COARSEST_CELLS);
        (halves && large).then(|| Lattice::of_cells(cells.map(|c| c / 2)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_and_node_are_inverse() {
        let lattice = Lattice { nodes: [5, 3, 4] };
        for index in 0..lattice.len() {
            assert_eq!(lattice.index(lattice.node(index)), index);
        }
        assert_eq!(lattice.index([1, 2, 3]), (3 * 3 + 2) * 5 + 1);
    }

    #[test]
    fn coarsening_halves_even_cells_down_to_eight() {
        let chain = |cells: [usize; 3]| -> Vec<[usize; 3]> {
            std::iter::successors(Some(Lattice::of_cells(cells)), |l| l.coarser())
                .map(|l| l.nodes.map(|n| n - 1))
                .collect()
        };
        assert_eq!(chain([256; 3]).len(), 6);
        assert_eq!(chain([256; 3]).last(), Some(&[8; 3]));
        assert_eq!(chain([256, 192, 224]).last(), Some(&[8, 6, 7]));
        assert_eq!(chain([256, 32, 256]).last(), Some(&[16, 2, 16]));
        assert_eq!(chain([8, 7, 8]), vec![[8, 7, 8]]);
    }
}
