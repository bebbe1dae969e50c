//! The working memory of the outlier removal, voxel downsampling and plane
//! segmentation on every scene of `synthetic::Scene`, with normals and
//! colours and positions only: the peak of bytes allocated during the call
//! above what was live before (its output included), per input point,
//! counted by a global allocator.
//!
//! ```sh
//! cargo run --release --example working_memory -- [--points N]
//! ```
//!
//! Parameters follow each scene's spacing (its median nearest-neighbour
//! distance), as the `scene_zoo` bench: voxels of 5 spacings, RANSAC inliers
//! within 3 with the SDK's early stop.

#[path = "../tests/common/counting_allocator.rs"]
mod counting_allocator;

use vitreous::synthetic::Scene;
use vitreous::{NeighborIndex, OutlierRemoval, PlaneSegmentation, PointCloud};

/// Bytes per point of `points` that `skill` needs at its peak, output
/// included.
fn per_point<T>(points: usize, skill: impl FnOnce() -> T) -> f64 {
    let (_, peak) = counting_allocator::peak_during(skill);
    peak as f64 / points as f64
}

/// The median distance from a point to its nearest neighbour, over a
/// strided sample.
fn spacing(cloud: &PointCloud) -> f64 {
    let index = NeighborIndex::new(cloud).expect("a finite scene");
    let mut nearest: Vec<f32> = cloud
        .positions()
        .iter()
        .step_by((cloud.len() / 1000).max(1))
        .map(|p| index.k_nearest(p.cast::<f64>(), 2).expect("two points")[1].squared_distance)
        .collect();
    let middle = nearest.len() / 2;
    f64::from(*nearest.select_nth_unstable_by(middle, f32::total_cmp).1).sqrt()
}

fn main() {
    let mut arguments = std::env::args().skip(1);
    let mut points = 1_000_000;
    while let Some(argument) = arguments.next() {
        match (argument.as_str(), arguments.next()) {
            ("--points", Some(count)) => points = count.parse().expect("--points takes a count"),
            _ => panic!("usage: working_memory [--points N]"),
        }
    }
    println!("bytes of working memory per point, {points} points");
    println!(
        "{:<13} {:<10} {:>16} {:>8} {:>8}",
        "scene", "kind", "outlier removal", "voxels", "RANSAC"
    );
    for scene in Scene::ALL {
        for attributes in [true, false] {
            let full = scene.generate(points, 1);
            let cloud = if attributes {
                full
            } else {
                PointCloud::new(full.into_parts().0)
            };
            let spacing = spacing(&cloud);
            let outliers = OutlierRemoval::new(20, 2.0);
            let segmentation = PlaneSegmentation::new(3.0 * spacing)
                .max_iterations(1000)
                .confidence(PlaneSegmentation::SDK_CONFIDENCE);
            let removal = per_point(points, || cloud.remove_statistical_outliers(&outliers).unwrap());
            let voxels = per_point(points, || cloud.voxel_downsample(5.0 * spacing).unwrap());
            let ransac = per_point(points, || cloud.segment_plane(&segmentation).unwrap());
            let kind = if attributes { "attributes" } else { "xyz" };
            println!(
                "{:<13} {kind:<10} {removal:>16.1} {voxels:>8.1} {ransac:>8.1}",
                scene.name()
            );
        }
    }
}
