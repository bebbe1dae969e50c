//! What the benches share: the clouds they run on.

use vitreous::{NeighborIndex, PointCloud, synthetic};

/// Tabletop scenes of each size from `seed` (positions only when `positions_only`), then
/// the file named by `VITREOUS_BENCH_PLY`, if any, each with its label.
pub fn clouds(sizes: &[usize], seed: u64, positions_only: bool) -> Vec<(String, PointCloud)> {
    let mut clouds: Vec<(String, PointCloud)> = sizes
        .iter()
        .map(|&n| {
            let scene = synthetic::tabletop_cans(n, seed);
            let scene = if positions_only {
                PointCloud::new(scene.into_parts().0)
            } else {
                scene
            };
            (format!("{n}"), scene)
        })
        .collect();
    if let Ok(path) = std::env::var("VITREOUS_BENCH_PLY") {
        let cloud =
            vitreous::io::load_point_cloud(&path).expect("VITREOUS_BENCH_PLY must name a readable PLY");
        clouds.push((format!("file-{}", cloud.len()), cloud));
    }
    clouds
}

/// The radius that holds about `wanted` neighbours of a typical point: the
/// median distance to the `wanted`-th neighbour over a strided sample.
#[allow(dead_code, reason = "each bench is its own crate and not all of them use it")]
pub fn radius_for(cloud: &PointCloud, wanted: usize) -> f64 {
    let index = NeighborIndex::new(cloud).unwrap();
    let mut reach: Vec<f32> = cloud
        .positions()
        .iter()
        .step_by((cloud.len() / 1000).max(1))
        .map(|p| index.k_nearest(p.cast::<f64>(), wanted + 1).unwrap()[wanted].squared_distance)
        .collect();
    let middle = reach.len() / 2;
    f64::from(*reach.select_nth_unstable_by(middle, f32::total_cmp).1).sqrt()
}
