//! The coarsest level solved exactly: its operator over the interior
//! nodes as a dense matrix (the 7-point Laplacian plus the screening's
//! blocks), factored once by Cholesky. A few hundred unknowns at most, so
//! the factor costs less than one sweep of the finest level, and every
//! visit of the cycle is two triangular solves where Jacobi sweeps would
//! need hundreds of passes to reach the slowest modes of eight cells.

use nalgebra::{DMatrix, DVector, Dyn, linalg::Cholesky};

use super::lattice::Lattice;
use super::screening::Screening;

/// The factored operator of the coarsest level.
pub(super) struct CoarsestSolve {
    /// The interior nodes, in node order: the matrix's rows.
    interior: Vec<usize>,
    factor: Cholesky<f64, Dyn>,
}

impl CoarsestSolve {
    /// The factor of `laplacian (6 x - Σ neighbours) + S x` over the
    /// interior of `lattice`; `None` when it is not positive definite,
    /// which the Laplacian with the faces held at zero always is and the
    /// screening (positive semidefinite) cannot change but by rounding.
    pub(super) fn new(lattice: Lattice, laplacian: f32, screening: &Screening) -> Option<CoarsestSolve> {
        let interior: Vec<usize> = (0..lattice.len())
            .filter(|&index| lattice.is_interior(index))
            .collect();
        let mut row_of = vec![usize::MAX; lattice.len()];
        for (row, &index) in interior.iter().enumerate() {
            row_of[index] = row;
        }
        let mut matrix = DMatrix::<f64>::zeros(interior.len(), interior.len());
        let laplacian = f64::from(laplacian);
        let strides = [1, lattice.row(), lattice.plane()];
        for (row, &index) in interior.iter().enumerate() {
            matrix[(row, row)] += 6.0 * laplacian;
            for stride in strides {
                for neighbour in [index - stride, index + stride] {
                    if row_of[neighbour] != usize::MAX {
                        matrix[(row, row_of[neighbour])] -= laplacian;
                    }
                }
            }
        }
        for (a, b, value) in screening.entries() {
            if row_of[a] != usize::MAX && row_of[b] != usize::MAX {
                matrix[(row_of[a], row_of[b])] += f64::from(value);
            }
        }
        let factor = matrix.cholesky()?;
        Some(CoarsestSolve { interior, factor })
    }

    /// `x = A⁻¹ b` at the interior nodes, 0 on the faces.
    pub(super) fn solve(&self, b: &[f32], x: &mut [f32]) {
        let rhs = DVector::from_iterator(
            self.interior.len(),
            self.interior.iter().map(|&i| f64::from(b[i])),
        );
        let solution = self.factor.solve(&rhs);
        x.fill(0.0);
        for (&index, value) in self.interior.iter().zip(solution.iter()) {
            x[index] = *value as f32;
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
        fn the_dense_solve_inverts_the_operator_the_sweeps_apply(
            nodes in prop::array::uniform3(3..9usize),
            unit_points in prop::collection::vec(prop::array::uniform3(0.0..1.0f64), 0..40),
            values in prop::collection::vec(-1.0..1.0f32, 512),
        ) {
            let lattice = Lattice { nodes };
            let points: Vec<[f64; 3]> = unit_points
                .iter()
                .map(|p| std::array::from_fn(|axis| p[axis] * (nodes[axis] - 1) as f64))
                .collect();
            let samples = Samples {
                normals: vec![[0.0; 3]; points.len()],
                weights: vec![0.7; points.len()],
                points,
            };
            let screening = Screening::assemble(&samples, 0, lattice, 4.0);
            let laplacian = 0.25f32;
            let x: Vec<f32> = (0..lattice.len())
                .map(|index| if lattice.is_interior(index) { values[index] } else { 0.0 })
                .collect();
            // b = L x + S x, the Laplacian by its stencil and the screening
            // by the product the smoother subtracts.
            let mut screened = vec![0.0f32; x.len()];
            screening.subtract_product(&x, &mut screened, None);
            let strides = [1, lattice.row(), lattice.plane()];
            let b: Vec<f32> = (0..x.len())
                .map(|index| {
                    if !lattice.is_interior(index) {
                        return 0.0;
                    }
                    let neighbours: f32 = strides.iter().map(|&s| x[index - s] + x[index + s]).sum();
                    laplacian * (6.0 * x[index] - neighbours) - screened[index]
                })
                .collect();
            let solve = CoarsestSolve::new(lattice, laplacian, &screening).unwrap();
            let mut solved = vec![1.0f32; x.len()];
            solve.solve(&b, &mut solved);
            for index in 0..x.len() {
                prop_assert!((solved[index] - x[index]).abs() < 1e-3, "node {index}: {} vs {}", solved[index], x[index]);
            }
        }
    }
}
