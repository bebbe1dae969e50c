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
    /// The density of `samples` on a grid of `cells` cells along each axis, keeping
    /// counts of at least `ratio` times the median sample's; `None` when
    /// `ratio` is 0 (nothing is trimmed) or there are no samples. The
    /// samples set the scale, not the vertices: where the solve invents
    /// more surface than the scan holds, most vertices are far from
    /// samples.
    pub(super) fn of(samples: &Samples, cells: [usize; 3], ratio: f64) -> Option<Density> {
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
        let span: [[usize; 2]; 3] = std::array::from_fn(|axis| {
            let last = cubes[axis] - 1;
            [
                (node[axis] / TRIM_CELLS).min(last),
                ((node[axis] + 1) / TRIM_CELLS).min(last),
            ]
        });
        span[2].iter().any(|&z| {
            span[1].iter().any(|&y| {
                span[0].iter().any(|&x| {
                    f64::from(self.counts.counts[self.counts.cube_index([x, y, z])]) >= self.threshold
                })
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
/// (those inside the grid), one axis at a time, a slab of cubes per task.
fn box_sums(mut counts: Vec<u32>, cubes: [usize; 3]) -> Vec<u32> {
    let [cx, cy, cz] = cubes;
    let plane = cx * cy;
    for axis in 0..3 {
        let before = parallel::map_collect(&counts, |&count| count);
        parallel::map_units_mut(&mut counts, plane, |z, slab| {
            for (y, row) in slab.chunks_exact_mut(cx).enumerate() {
                let start = z * plane + y * cx;
                if axis == 0 {
                    for (x, count) in row.iter_mut().enumerate() {
                        if x > 0 {
                            *count += before[start + x - 1];
                        }
                        if x + 1 < cx {
                            *count += before[start + x + 1];
                        }
                    }
                    continue;
                }
                let (position, stride, along) = if axis == 1 { (y, cx, cy) } else { (z, plane, cz) };
                if position > 0 {
                    let below = &before[start - stride..start - stride + cx];
                    row.iter_mut()
                        .zip(below)
                        .for_each(|(count, other)| *count += other);
                }
                if position + 1 < along {
                    let above = &before[start + stride..start + stride + cx];
                    row.iter_mut()
                        .zip(above)
                        .for_each(|(count, other)| *count += other);
                }
            }
        });
    }
    counts
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    proptest! {
        #[test]
        fn box_sums_add_the_cubes_around_each_within_the_grid(
            cubes in prop::array::uniform3(1..7usize),
            seed in prop::collection::vec(0..1000u32, 343),
        ) {
            let [cx, cy, cz] = cubes;
            let counts: Vec<u32> = seed[..cx * cy * cz].to_vec();
            let sums = box_sums(counts.clone(), cubes);
            let at = |x: usize, y: usize, z: usize| counts[(z * cy + y) * cx + x];
            for z in 0..cz {
                for y in 0..cy {
                    for x in 0..cx {
                        let near = |c: usize, n: usize| c.saturating_sub(1)..(c + 2).min(n);
                        let expected: u32 = near(z, cz)
                            .flat_map(|k| near(y, cy).flat_map(move |j| near(x, cx).map(move |i| (i, j, k))))
                            .map(|(i, j, k)| at(i, j, k))
                            .sum();
                        prop_assert_eq!(sums[(z * cy + y) * cx + x], expected);
                    }
                }
            }
        }

        #[test]
        fn a_cell_skipped_before_cutting_has_no_dense_point(
            points in prop::collection::vec(prop::array::uniform3(0.0..10.0f64), 1..200),
            probes in prop::collection::vec(prop::array::uniform3(0.0..9.0f64), 1..200),
            ratio in 0.01..3.0f64,
        ) {
            let samples = Samples {
                normals: vec![[0.0; 3]; points.len()],
                weights: vec![1.0; points.len()],
                points,
            };
            let density = Density::of(&samples, [16, 12, 10], ratio).unwrap();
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
