//! Prints a digest of every skill's output on the benches' scenes, one line a
//! skill and scene, so that a change meant to keep behaviour can be checked
//! byte for byte: run it before and after and `diff` the two listings.
//!
//! `cargo run --release --example output_digest > digests.txt`

use nalgebra::Point3;
use vitreous::io::{self, LoadOptions, PlyFormat};
use vitreous::{OutlierRemoval, Partition, Plane, PlaneSegmentation, PointCloud, WhiteNoise, synthetic};

/// FNV-1a over bytes: tiny, stable across Rust versions and platforms.
struct Digest(u64);

impl Digest {
    fn new() -> Self {
        Digest(0xcbf2_9ce4_8422_2325)
    }

    fn bytes(&mut self, bytes: &[u8]) -> &mut Self {
        for &byte in bytes {
            self.0 = (self.0 ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
        self
    }

    fn cloud(&mut self, cloud: &PointCloud) -> &mut Self {
        self.bytes(&(cloud.len() as u64).to_le_bytes());
        self.bytes(bytemuck::cast_slice(cloud.positions_flat()));
        if let Some(normals) = cloud.normals_flat() {
            self.bytes(b"normals").bytes(bytemuck::cast_slice(normals));
        }
        if let Some(colors) = cloud.colors_flat() {
            self.bytes(b"colors").bytes(colors);
        }
        self
    }

    fn indices(&mut self, indices: &[usize]) -> &mut Self {
        for &index in indices {
            self.bytes(&(index as u64).to_le_bytes());
        }
        self
    }

    fn partition(&mut self, split: &Partition) -> &mut Self {
        self.indices(&split.kept).bytes(b"|").indices(&split.removed)
    }

    fn floats(&mut self, values: &[f64]) -> &mut Self {
        for value in values {
            self.bytes(&value.to_le_bytes());
        }
        self
    }
}

fn report(skill: &str, scene: &str, digest: &Digest) {
    println!("{skill:<32} {scene:<24} {:016x}", digest.0);
}

fn main() -> vitreous::Result<()> {
    let plane = Plane::from_coefficients([0.02, -0.57, -0.82, 555.0])?;
    let table = Plane::from_point_normal([0.0, 0.0, 0.0], [0.0, 0.0, 1.0])?;
    for &points in &[100_000usize, 1_000_000] {
        for seed in [1u64, 2] {
            for positions_only in [false, true] {
                let full = synthetic::tabletop_cans(points, seed);
                let cloud = if positions_only {
                    PointCloud::new(full.into_parts().0)
                } else {
                    full
                };
                let scene = format!(
                    "tabletop {points} s{seed}{}",
                    if positions_only { " xyz" } else { "" }
                );
                let far = PointCloud::new(
                    cloud
                        .positions()
                        .iter()
                        .map(|p| Point3::new(p.x + 1e5, p.y - 1e5, p.z + 5e4))
                        .collect(),
                );
                for plane_used in [&plane, &table] {
                    report(
                        "project",
                        &scene,
                        Digest::new().cloud(&cloud.project_onto_plane(plane_used, None)?),
                    );
                    report(
                        "project noise",
                        &scene,
                        Digest::new()
                            .cloud(&cloud.project_onto_plane(plane_used, Some(WhiteNoise::new(0.5, 7)))?),
                    );
                    report(
                        "filter distance",
                        &scene,
                        Digest::new().cloud(&cloud.filter_by_plane_distance(plane_used, 4.0)?),
                    );
                    report(
                        "distance indices",
                        &scene,
                        Digest::new().indices(&cloud.plane_distance_indices(plane_used, 50.0)?),
                    );
                    report(
                        "filter side",
                        &scene,
                        Digest::new().cloud(&cloud.filter_by_plane_side(plane_used, true)?),
                    );
                    report(
                        "side indices",
                        &scene,
                        Digest::new().indices(&cloud.plane_side_indices(plane_used, false)?),
                    );
                }
                let centroid = cloud.centroid()?;
                report(
                    "centroid",
                    &scene,
                    Digest::new().floats(&[centroid.x, centroid.y, centroid.z]),
                );
                for params in [
                    PlaneSegmentation::new(4.0).max_iterations(1000),
                    PlaneSegmentation::new(4.0).max_iterations(1000).confidence(0.999),
                    PlaneSegmentation::new(2.0)
                        .sample_size(10)
                        .max_iterations(200)
                        .seed(9),
                ] {
                    let fit = cloud.segment_plane(&params)?;
                    report(
                        "segment",
                        &scene,
                        Digest::new()
                            .floats(&fit.plane.coefficients())
                            .indices(&fit.inliers)
                            .indices(&[fit.iterations]),
                    );
                }
                for size in [0.3, 1.0, 5.0, 40.0] {
                    report(
                        "voxel",
                        &scene,
                        Digest::new().cloud(&cloud.voxel_downsample(size)?),
                    );
                    report(
                        "voxel far",
                        &scene,
                        Digest::new().cloud(&far.voxel_downsample(size)?),
                    );
                }
                for (k, ratio) in [(20, 2.0), (8, 1.0)] {
                    let split = Partition::from_kept(
                        cloud.statistical_inlier_indices(&OutlierRemoval::new(k, ratio))?,
                        cloud.len(),
                    );
                    report("outliers", &scene, Digest::new().partition(&split));
                }
                let split = Partition::from_kept(
                    far.statistical_inlier_indices(&OutlierRemoval::new(20, 2.0))?,
                    far.len(),
                );
                report("outliers far", &scene, Digest::new().partition(&split));
                if points == 100_000 {
                    for format in [
                        PlyFormat::BinaryLittleEndian,
                        PlyFormat::BinaryBigEndian,
                        PlyFormat::Ascii,
                    ] {
                        let mut bytes = Vec::new();
                        io::write_point_cloud(&cloud, &mut bytes, format)?;
                        report("save", &scene, Digest::new().bytes(&bytes));
                        let loaded = io::parse_point_cloud(&bytes, &LoadOptions::default())?;
                        report("load", &scene, Digest::new().cloud(&loaded));
                    }
                }
            }
        }
    }
    for path in REAL_SCANS {
        let path = std::path::Path::new("../shared/data/real").join(path);
        let Ok(cloud) = io::load_point_cloud(&path) else {
            continue;
        };
        let scene = path
            .file_name()
            .map_or_else(String::new, |name| name.to_string_lossy().into_owned());
        report("load", &scene, Digest::new().cloud(&cloud));
        let scale = 0.002 * extent(&cloud)?;
        for size in [scale, 4.0 * scale] {
            report(
                "voxel",
                &scene,
                Digest::new().cloud(&cloud.voxel_downsample(size)?),
            );
        }
        let split = Partition::from_kept(
            cloud.statistical_inlier_indices(&OutlierRemoval::new(20, 2.0))?,
            cloud.len(),
        );
        report("outliers", &scene, Digest::new().partition(&split));
        let fit = cloud.segment_plane(&PlaneSegmentation::new(scale).max_iterations(500))?;
        report(
            "segment",
            &scene,
            Digest::new()
                .floats(&fit.plane.coefficients())
                .indices(&fit.inliers),
        );
    }
    Ok(())
}

/// Real scans beside the repository, when they are there.
const REAL_SCANS: [&str; 4] = [
    "lidar/small_gicp_source.ply",
    "stanford_bunny/bun_zipper.ply",
    "open3d/frag_115.ply",
    "pcl_table/table_voxel_down.ply",
];

/// The largest side of the cloud's bounding box.
fn extent(cloud: &PointCloud) -> vitreous::Result<f64> {
    Ok(cloud.axis_aligned_bounding_box()?.extent().max())
}
