//! What the benches share: the clouds they run on and the plain
//! implementations measured beside vitreous.

#[allow(dead_code, reason = "each bench is its own crate and not all of them use it")]
pub mod references;

use vitreous::synthetic::Scene;
use vitreous::{NeighborIndex, PointCloud, synthetic};

/// Tabletop scenes of each size from `seed` (positions only when `positions_only`), then
/// the file named by `VITREOUS_BENCH_PLY`, if any, each with its label.
#[allow(dead_code, reason = "each bench is its own crate and not all of them use it")]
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

/// One cloud of the scene zoo, with the spacing its parameters scale with.
#[allow(dead_code, reason = "each bench is its own crate and not all of them use it")]
pub struct ZooCloud {
    /// Scene, size and whether it has normals and colours, for the report.
    pub label: String,
    pub cloud: PointCloud,
    /// The median distance from a point to its nearest neighbour.
    pub spacing: f64,
}

/// Every scene of [`Scene::ALL`] at each size (`VITREOUS_ZOO_SIZES`, a
/// comma-separated list, replaces `sizes`: `100000,1000000,10000000` for
/// the full zoo), with normals and colours and then positions only,
/// generated one at a time as the bench asks for them.
#[allow(dead_code, reason = "each bench is its own crate and not all of them use it")]
pub fn zoo(sizes: &[usize]) -> impl Iterator<Item = ZooCloud> {
    let sizes: Vec<usize> = match std::env::var("VITREOUS_ZOO_SIZES") {
        Ok(list) => list
            .split(',')
            .map(|size| {
                size.trim()
                    .parse()
                    .expect("VITREOUS_ZOO_SIZES lists point counts")
            })
            .collect(),
        Err(_) => sizes.to_vec(),
    };
    sizes.into_iter().flat_map(|size| {
        Scene::ALL.into_iter().flat_map(move |scene| {
            [true, false].into_iter().map(move |attributes| {
                let full = scene.generate(size, 1);
                let cloud = if attributes {
                    full
                } else {
                    PointCloud::new(full.into_parts().0)
                };
                let spacing = radius_for(&cloud, 1);
                let kind = if attributes { "attributes" } else { "xyz" };
                ZooCloud {
                    label: format!("{}/{size}/{kind}", scene.name()),
                    cloud,
                    spacing,
                }
            })
        })
    })
}
