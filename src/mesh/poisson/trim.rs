//! Density trimming: the vertices of a reconstruction far from every
//! sample, which the solve invents to close holes and open borders, and
//! the triangles that use them.

use super::domain::{CubeCounts, Samples};
use super::tetrahedra::Surface;
use crate::kernel::parallel;

/// Density is counted in cubes of this many cells a side: a vertex's is the
/// number of samples in the 3x3x3 cubes around its own, all within three
/// to six cells.
const TRIM_CELLS: usize = 2;

/// `surface` without the vertices whose density is below `ratio` times the
/// median sample's, nor the triangles using them; unchanged when `ratio` is
/// 0. The samples set the scale, not the vertices: where the solve invents
/// more surface than the scan holds, most vertices are far from samples.
/// `cells` is the grid's cells a side.
pub(super) fn trimmed(surface: Surface, cells: usize, samples: &Samples, ratio: f64) -> Surface {
    if ratio == 0.0 || surface.points.is_empty() {
        return surface;
    }
    let mut density = CubeCounts::of(&samples.points, cells, TRIM_CELLS);
    density.counts = box_sums(std::mem::take(&mut density.counts), density.cubes);
    let density = |point: [f64; 3]| -> u32 { density.counts[density.index(&point)] };
    let mut sample_densities = parallel::map_collect(&samples.points, |point| density(*point));
    let middle = sample_densities.len() / 2;
    let median = f64::from(*sample_densities.select_nth_unstable(middle).1);
    let dense: Vec<bool> = parallel::map_collect(&surface.points, |point| {
        f64::from(density(*point)) >= ratio * median
    });
    let triangles: Vec<[u32; 3]> = surface
        .triangles
        .into_iter()
        .filter(|triangle| triangle.iter().all(|&v| dense[v as usize]))
        .collect();
    // Only the vertices a kept triangle uses: a dense vertex whose
    // triangles all lost a corner would be left on its own.
    let mut used = vec![false; dense.len()];
    triangles.iter().flatten().for_each(|&v| used[v as usize] = true);
    let mut renumbered = vec![u32::MAX; used.len()];
    let mut points = Vec::new();
    for (index, point) in surface.points.iter().enumerate() {
        if used[index] {
            renumbered[index] = points.len() as u32;
            points.push(*point);
        }
    }
    let triangles = triangles
        .iter()
        .map(|triangle| triangle.map(|v| renumbered[v as usize]))
        .collect();
    Surface { points, triangles }
}

/// Each cube's count replaced by the sum over the 3x3x3 cubes around it
/// (those inside the grid), one axis at a time.
fn box_sums(mut counts: Vec<u32>, cubes: usize) -> Vec<u32> {
    let strides = [1, cubes, cubes * cubes];
    for stride in strides {
        let before = counts.clone();
        for (index, count) in counts.iter_mut().enumerate() {
            let position = index / stride % cubes;
            if position > 0 {
                *count += before[index - stride];
            }
            if position + 1 < cubes {
                *count += before[index + stride];
            }
        }
    }
    counts
}
