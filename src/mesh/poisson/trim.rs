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

/// Which points in grid units lie where the samples are dense enough to
/// keep the surface there.
pub(super) struct Density {
    counts: CubeCounts,
    /// The least count kept: `ratio` times the median sample's.
    threshold: f64,
}

impl Density {
    /// The density of `samples` on a grid of `cells` cells a side, keeping
    /// counts of at least `ratio` times the median sample's; `None` when
    /// `ratio` is 0 (nothing is trimmed) or there are no samples. The
    /// samples set the scale, not the vertices: where the solve invents
    /// more surface than the scan holds, most vertices are far from
    /// samples.
    pub(super) fn of(samples: &Samples, cells: usize, ratio: f64) -> Option<Density> {
        if ratio == 0.0 || samples.points.is_empty() {
            return None;
        }
        let mut counts = CubeCounts::of(&samples.points, cells, TRIM_CELLS);
        counts.counts = box_sums(std::mem::take(&mut counts.counts), counts.cubes);
        let mut sample_counts =
            parallel::map_collect(&samples.points, |point| counts.counts[counts.index(point)]);
        let middle = sample_counts.len() / 2;
        let median = f64::from(*sample_counts.select_nth_unstable(middle).1);
        Some(Density {
            counts,
            threshold: ratio * median,
        })
    }

    /// Whether the surface is kept at `point`.
    pub(super) fn is_dense(&self, point: &[f64; 3]) -> bool {
        f64::from(self.counts.counts[self.counts.index(point)]) >= self.threshold
    }

    /// Whether any point of the cell whose lowest node is `node` may be
    /// kept: a point of the closed cell lies in the cube of one of its
    /// corners, so if none of those is dense, every vertex the cell makes
    /// is trimmed and it need not be cut at all.
    pub(super) fn may_be_dense(&self, node: [usize; 3]) -> bool {
        let cubes = self.counts.cubes;
        let span = node.map(|c| {
            [
                (c / TRIM_CELLS).min(cubes - 1),
                ((c + 1) / TRIM_CELLS).min(cubes - 1),
            ]
        });
        span[2].iter().any(|&z| {
            span[1].iter().any(|&y| {
                span[0]
                    .iter()
                    .any(|&x| f64::from(self.counts.counts[(z * cubes + y) * cubes + x]) >= self.threshold)
            })
        })
    }
}

/// `surface` without the vertices that are not [`Density::is_dense`], nor
/// the triangles using them; unchanged without a density.
pub(super) fn trimmed(surface: Surface, density: Option<&Density>) -> Surface {
    let Some(density) = density else {
        return surface;
    };
    let dense: Vec<bool> = parallel::map_collect(&surface.points, |point| density.is_dense(point));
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

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #[test]
        fn a_cell_skipped_before_cutting_has_no_dense_point(
            points in prop::collection::vec(prop::array::uniform3(0.0..16.0f64), 1..200),
            probes in prop::collection::vec(prop::array::uniform3(0.0..15.0f64), 1..200),
            ratio in 0.01..3.0f64,
        ) {
            let samples = Samples {
                normals: vec![[0.0; 3]; points.len()],
                weights: vec![1.0; points.len()],
                points,
            };
            let density = Density::of(&samples, 16, ratio).unwrap();
            for probe in probes {
                // The probe and the corners of its cell, where vertices on
                // the cell's edges may lie.
                let node = probe.map(|c| c as usize);
                for corner in 0..8 {
                    let at: [f64; 3] = std::array::from_fn(|axis| (node[axis] + (corner >> axis & 1)) as f64);
                    for point in [probe, at] {
                        prop_assert!(!density.is_dense(&point) || density.may_be_dense(node));
                    }
                }
            }
        }
    }
}
