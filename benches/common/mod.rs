//! What the benches share: the clouds they run on.

use vitreous::{PointCloud, synthetic};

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
