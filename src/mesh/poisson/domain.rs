//! The reconstruction cube and the box of its grid that holds the points,
//! and the samples in grid units with the surface area each stands for.

use nalgebra::{Point3, Vector3};

use super::PoissonSurface;
use super::lattice::Lattice;
use crate::error::{Error, Result};
use crate::kernel::bounds::bounding_box;

/// Empty cells kept between the points and each face of the grid: the
/// quadratic splat reaches a cell and a half from a sample, and the
/// indicator is held at zero on the faces.
const MARGIN_CELLS: f64 = 3.0;

/// The density that sets each sample's area is counted in cubes of this
/// many cells a side: a cell is smaller than the spacing of most clouds at
/// depth 8, so counting in single cells would see one sample or none.
const DENSITY_CELLS: usize = 4;

/// Along each axis the grid keeps a whole number of this fraction of the
/// cube's cells, so the multigrid can halve each axis at least
/// `log2(2^depth / BOX_STEPS)` times: a flat scene's grid is a slab of the
/// cube, and its solve visits only the slab's nodes.
const BOX_STEPS: usize = 8;

/// The grid of the reconstruction: `cells` cells along each axis of `cell`
/// units from `origin`, nodes at the cell corners.
pub(super) struct Domain {
    pub(super) origin: [f64; 3],
    pub(super) cell: f64,
    pub(super) cells: [usize; 3],
}

impl Domain {
    /// The cube centred on the points' bounding box, of side
    /// `octree_width` or the box's longest side times `scale_factor`, grown
    /// to keep [`MARGIN_CELLS`] around the points, cut into 2^depth cells
    /// a side; then, along each axis, only the fewest
    /// [`BOX_STEPS`]-ths of it, centred likewise, that keep the margin.
    /// The cells are the cube's: the cut drops only empty cells beyond
    /// the margin.
    pub(super) fn around(positions: &[Point3<f32>], params: &PoissonSurface) -> Result<Domain> {
        if positions.is_empty() {
            return Err(Error::EmptyCloud {
                operation: "Poisson reconstruction",
            });
        }
        let (low, high) = bounding_box(positions)?;
        let extent = (0..3).map(|axis| high[axis] - low[axis]).fold(0.0, f64::max);
        if extent == 0.0 {
            return Err(Error::Degenerate {
                operation: "Poisson reconstruction",
                reason: format!("all {} points coincide", positions.len()),
            });
        }
        let cells = 1usize << params.octree_depth;
        let least = extent * cells as f64 / (cells as f64 - 2.0 * MARGIN_CELLS);
        let side = if params.octree_width > 0.0 {
            if params.octree_width < least {
                return Err(Error::parameter(
                    "octree_width",
                    format!(
                        "{} does not hold the points' extent {extent} with {MARGIN_CELLS} cells to spare: it must be at least {least}",
                        params.octree_width
                    ),
                ));
            }
            params.octree_width
        } else {
            (extent * params.scale_factor).max(least)
        };
        let cell = side / cells as f64;
        let step = (cells / BOX_STEPS).max(1);
        let box_cells = [0, 1, 2].map(|axis| {
            let needed = ((high[axis] - low[axis]) / cell + 2.0 * MARGIN_CELLS).ceil() as usize;
            (needed.div_ceil(step) * step).min(cells)
        });
        let origin =
            [0, 1, 2].map(|axis| 0.5 * (low[axis] + high[axis]) - 0.5 * box_cells[axis] as f64 * cell);
        Ok(Domain {
            origin,
            cell,
            cells: box_cells,
        })
    }

    /// The grid's nodes.
    pub(super) fn lattice(&self) -> Lattice {
        Lattice::of_cells(self.cells)
    }

    /// A point in grid units (node `(i, j, k)` at `[i, j, k]`) in the
    /// cloud's units.
    pub(super) fn position(&self, grid: [f64; 3]) -> Point3<f32> {
        Point3::from([0, 1, 2].map(|axis| (self.origin[axis] + grid[axis] * self.cell) as f32))
    }

    /// The samples in grid units, their normals made unit and each weighted
    /// by the area it stands for.
    pub(super) fn samples(&self, positions: &[Point3<f32>], normals: &[Vector3<f32>]) -> Samples {
        let points: Vec<[f64; 3]> = positions
            .iter()
            .map(|p| [0, 1, 2].map(|axis| (f64::from(p[axis]) - self.origin[axis]) / self.cell))
            .collect();
        let density = CubeCounts::of(&points, self.cells, DENSITY_CELLS);
        let weights: Vec<f64> = points
            .iter()
            .map(|point| {
                (DENSITY_CELLS * DENSITY_CELLS) as f64 / f64::from(density.counts[density.index(point)])
            })
            .collect();
        let normals = normals
            .iter()
            .zip(&weights)
            .map(|(normal, weight)| {
                let unit = normal.cast::<f64>().try_normalize(0.0).unwrap_or_default();
                [0, 1, 2].map(|axis| unit[axis] * weight)
            })
            .collect();
        Samples {
            points,
            normals,
            weights,
        }
    }
}

/// The number of samples in each cube of `cells` cells a side tiling the
/// grid, x fastest.
pub(super) struct CubeCounts {
    /// Cubes along each axis.
    pub(super) cubes: [usize; 3],
    cells: usize,
    pub(super) counts: Vec<u32>,
}

impl CubeCounts {
    /// The counts of `points` (grid units) over a grid of `grid_cells`
    /// cells along each axis.
    pub(super) fn of(points: &[[f64; 3]], grid_cells: [usize; 3], cells: usize) -> CubeCounts {
        let cubes = grid_cells.map(|c| c.div_ceil(cells));
        let mut density = CubeCounts {
            cubes,
            cells,
            counts: vec![0; cubes.iter().product()],
        };
        for point in points {
            let index = density.index(point);
            density.counts[index] += 1;
        }
        density
    }

    /// The index of the cube holding a point in grid units (clamped to the
    /// grid).
    pub(super) fn index(&self, point: &[f64; 3]) -> usize {
        let [x, y, z] =
            [0, 1, 2].map(|axis| (point[axis].max(0.0) as usize / self.cells).min(self.cubes[axis] - 1));
        self.cube_index([x, y, z])
    }

    /// The index of cube `[x, y, z]`.
    pub(super) fn cube_index(&self, [x, y, z]: [usize; 3]) -> usize {
        (z * self.cubes[1] + y) * self.cubes[0] + x
    }
}

/// The oriented samples in grid units.
pub(super) struct Samples {
    pub(super) points: Vec<[f64; 3]>,
    /// Unit outward normals times the sample's weight.
    pub(super) normals: Vec<[f64; 3]>,
    /// The surface area each sample stands for, in cell faces.
    pub(super) weights: Vec<f64>,
}

impl Samples {
    /// The weighted mean of the trilinear `values` at the samples: the
    /// level of the surface.
    pub(super) fn mean_value(&self, values: &Grid) -> f64 {
        let total: f64 = self.weights.iter().sum();
        let sum: f64 = self
            .points
            .iter()
            .zip(&self.weights)
            .map(|(point, weight)| weight * values.trilinear(point))
            .sum();
        sum / total
    }
}

/// Values at the nodes of a lattice.
pub(super) struct Grid {
    pub(super) lattice: Lattice,
    pub(super) values: Vec<f32>,
}

impl Grid {
    /// The trilinear interpolation of the values at a point in grid units
    /// inside the grid.
    pub(super) fn trilinear(&self, point: &[f64; 3]) -> f64 {
        self.trilinear_with_gradient(point).0
    }

    /// The trilinear interpolation and its gradient (within the cell
    /// holding the point; the gradient jumps across cell faces).
    pub(super) fn trilinear_with_gradient(&self, point: &[f64; 3]) -> (f64, [f64; 3]) {
        let base =
            [0, 1, 2].map(|axis| (point[axis].max(0.0).floor() as usize).min(self.lattice.nodes[axis] - 2));
        let fraction = [0, 1, 2].map(|axis| point[axis] - base[axis] as f64);
        let (mut value, mut gradient) = (0.0, [0.0; 3]);
        for corner in 0..8 {
            let bits = [0, 1, 2].map(|axis| corner >> axis & 1 == 1);
            let factors = [0, 1, 2].map(|axis| {
                if bits[axis] {
                    fraction[axis]
                } else {
                    1.0 - fraction[axis]
                }
            });
            let node = [0, 1, 2].map(|axis| base[axis] + usize::from(bits[axis]));
            let corner_value = f64::from(self.values[self.lattice.index(node)]);
            value += factors[0] * factors[1] * factors[2] * corner_value;
            for axis in 0..3 {
                let slope = if bits[axis] { 1.0 } else { -1.0 };
                let others: f64 = (0..3).filter(|&a| a != axis).map(|a| factors[a]).product();
                gradient[axis] += slope * others * corner_value;
            }
        }
        (value, gradient)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #[test]
        fn the_box_keeps_the_margin_in_whole_eighths_of_the_cube(
            extent in prop::array::uniform3(0.0..10.0f64),
            centre in prop::array::uniform3(-1e4..1e4f64),
            depth in 3..=8u32,
            scale_factor in 1.0..1.5f64,
        ) {
            prop_assume!(extent.iter().any(|&e| e > 0.01));
            let corners: Vec<Point3<f32>> = (0..8)
                .map(|corner| {
                    Point3::from(std::array::from_fn(|axis| {
                        let sign = if corner >> axis & 1 == 1 { 0.5 } else { -0.5 };
                        (centre[axis] + sign * extent[axis]) as f32
                    }))
                })
                .collect();
            let params = PoissonSurface::new().octree_depth(depth).scale_factor(scale_factor);
            let domain = Domain::around(&corners, &params).unwrap();
            let (low, high) = bounding_box(&corners).unwrap();
            let cube = 1usize << depth;
            for axis in 0..3 {
                let cells = domain.cells[axis];
                prop_assert!(cells <= cube && cells.is_multiple_of((cube / BOX_STEPS).max(1)));
                let end = domain.origin[axis] + cells as f64 * domain.cell;
                let margin = MARGIN_CELLS * domain.cell * (1.0 - 1e-9);
                prop_assert!(low[axis] - domain.origin[axis] >= margin);
                prop_assert!(end - high[axis] >= margin);
            }
        }
    }
}
