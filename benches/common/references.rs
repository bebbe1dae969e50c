//! The plain implementations that benches measure beside vitreous in the
//! same run.

/// A voxel's first point, point count, position sums and colour sums.
type VoxelSums = (usize, u32, [f64; 3], [u32; 3]);

/// Voxel centroids and mean colours the way a hand-written loop gets them:
/// one serial pass summing into a `std` `HashMap` keyed by the voxel's
/// indices, then the voxels in first-point order (colours all zero when the
/// cloud has none): the reference for the sharded grouping.
pub fn hash_map_voxel_centroids(cloud: &vitreous::PointCloud, size: f64) -> Vec<([f32; 3], [u8; 3])> {
    use std::collections::HashMap;
    let low = cloud.positions().iter().fold([f64::INFINITY; 3], |low, p| {
        [0, 1, 2].map(|axis| low[axis].min(f64::from(p[axis])))
    });
    let colors = cloud.colors();
    let mut voxels: HashMap<[u64; 3], VoxelSums> = HashMap::new();
    for (index, p) in cloud.positions().iter().enumerate() {
        let color = colors.map_or([0; 3], |colors| colors[index]);
        let cell = [0, 1, 2].map(|axis| ((f64::from(p[axis]) - low[axis]) / size) as u64);
        let voxel = voxels.entry(cell).or_insert((index, 0, [0.0; 3], [0; 3]));
        voxel.1 += 1;
        for axis in 0..3 {
            voxel.2[axis] += f64::from(p[axis]);
            voxel.3[axis] += u32::from(color[axis]);
        }
    }
    let mut voxels: Vec<_> = voxels.into_values().collect();
    voxels.sort_unstable_by_key(|voxel| voxel.0);
    voxels
        .iter()
        .map(|(_, count, sum, color)| {
            let n = f64::from(*count);
            (
                sum.map(|s| (s / n) as f32),
                color.map(|c| ((c + count / 2) / count) as u8),
            )
        })
        .collect()
}

/// The mean distance of every point to its `k` nearest others with a plain
/// use of the kiddo k-d tree (default leaves, queries in input order, both
/// cores): the reference for the grid search.
pub fn kd_tree_mean_distances(cloud: &vitreous::PointCloud, k: usize) -> Vec<f64> {
    use kiddo::{ImmutableKdTree, SquaredEuclidean};
    use rayon::prelude::*;
    let points: Vec<[f32; 3]> = cloud.positions().iter().map(|p| [p.x, p.y, p.z]).collect();
    let tree: ImmutableKdTree<f32, 3> = ImmutableKdTree::new_from_slice(&points).unwrap();
    let wanted = std::num::NonZeroUsize::new(k + 1).unwrap();
    points
        .par_iter()
        .map(|point| {
            let neighbours = tree
                .query(point)
                .nearest_n::<SquaredEuclidean<f32>>(wanted)
                .execute();
            neighbours
                .iter()
                .skip(1)
                .map(|n| f64::from(n.distance).sqrt())
                .sum::<f64>()
                / k as f64
        })
        .collect()
}

/// Projection onto the plane `coefficients` (unit normal) in a plain serial
/// loop into a fresh buffer, as a C kernel would.
pub fn project_serially(
    positions: &[nalgebra::Point3<f32>],
    coefficients: [f64; 4],
) -> Vec<nalgebra::Point3<f32>> {
    let [a, b, c, d] = coefficients;
    positions
        .iter()
        .map(|p| {
            let (x, y, z) = (f64::from(p.x), f64::from(p.y), f64::from(p.z));
            let t = a * x + b * y + c * z + d;
            nalgebra::Point3::new((x - a * t) as f32, (y - b * t) as f32, (z - c * t) as f32)
        })
        .collect()
}
