//! Density trimming: the vertices of a reconstruction far from every
//! sample, which the solve invents to close holes and open borders, and
//! the triangles that use them.

use super::domain::{Domain, Samples, density_counts, density_cube};
use crate::kernel::parallel;
use crate::mesh::TriangleMesh;

/// Density is counted in cubes of this many cells a side: a vertex's is the
/// number of samples in the 3x3x3 cubes around its own, all within three
/// to six cells.
const TRIM_CELLS: usize = 2;

/// `surface` without the vertices whose density is below `ratio` times the
/// median sample's, nor the triangles using them; unchanged when `ratio` is
/// 0. The samples set the scale, not the vertices: where the solve invents
/// more surface than the scan holds, most vertices are far from samples.
pub(super) fn trimmed(surface: TriangleMesh, domain: &Domain, samples: &Samples, ratio: f64) -> TriangleMesh {
    if ratio == 0.0 || surface.vertices.is_empty() {
        return surface;
    }
    let counts = density_counts(&samples.points, TRIM_CELLS);
    let cubes = (domain.cells / TRIM_CELLS) as i64;
    let density = |grid: [f64; 3]| -> u32 {
        let cube = grid.map(|c| (c.max(0.0) as usize / TRIM_CELLS) as i64);
        let mut density = 0;
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let near = [cube[0] + dx, cube[1] + dy, cube[2] + dz];
                    if near.iter().all(|c| (0..cubes).contains(c)) {
                        let centre = near.map(|c| (c as usize * TRIM_CELLS) as f64);
                        density += counts
                            .get(&density_cube(&centre, TRIM_CELLS))
                            .copied()
                            .unwrap_or(0);
                    }
                }
            }
        }
        density
    };
    let mut sample_densities = parallel::map_collect(&samples.points, |point| density(*point));
    let middle = sample_densities.len() / 2;
    let median = f64::from(*sample_densities.select_nth_unstable(middle).1);
    let kept: Vec<bool> = parallel::map_collect(&surface.vertices, |vertex| {
        let grid = [0, 1, 2].map(|axis| (f64::from(vertex[axis]) - domain.origin[axis]) / domain.cell);
        f64::from(density(grid)) >= ratio * median
    });
    let mut renumbered = vec![u32::MAX; kept.len()];
    let mut vertices = Vec::new();
    for (index, vertex) in surface.vertices.iter().enumerate() {
        if kept[index] {
            renumbered[index] = vertices.len() as u32;
            vertices.push(*vertex);
        }
    }
    let triangles = surface
        .triangles
        .iter()
        .filter(|triangle| triangle.iter().all(|&v| kept[v as usize]))
        .map(|triangle| triangle.map(|v| renumbered[v as usize]))
        .collect();
    TriangleMesh {
        vertices,
        triangles,
        vertex_normals: None,
        vertex_colors: None,
    }
}
