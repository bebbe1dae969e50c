//! Descriptor skills' entries: FPFH features and their matching.

use crate::{CANS, Entry, cloud_with_message, message_only};

pub const ENTRIES: &[Entry] = &[
    Entry {
        name: "extract_point_cloud_features_using_fpfh",
        sample: CANS,
        run: |cloud| {
            // Millimetres: normals from 20 points within 15 mm, features from
            // 30 within 30 mm.
            let features = vitreous::extract_point_cloud_features_using_fpfh(cloud, 15.0, 20, 30.0, 30)?;
            // A picture of the descriptors: each colour channel is the mean
            // bin of one of the three angle features, stretched about the
            // middle bin (where a flat patch puts all of them).
            let colors = features
                .rows()
                .map(|row| {
                    [0, 1, 2].map(|feature| {
                        let part = &row[11 * feature..11 * (feature + 1)];
                        let total: f32 = part.iter().sum();
                        let mean_bin: f32 = part
                            .iter()
                            .enumerate()
                            .map(|(bin, v)| bin as f32 * v)
                            .sum::<f32>()
                            / total.max(1e-6);
                        (128.0 + (mean_bin - 5.0) * 64.0).clamp(0.0, 255.0) as u8
                    })
                })
                .collect();
            Ok(cloud_with_message(
                format!(
                    "{} descriptors of {} bins, coloured by each angle feature's mean bin",
                    features.len(),
                    features.dimension()
                ),
                cloud.clone().with_colors(colors)?,
            ))
        },
    },
    Entry {
        name: "match_features_using_kdtree",
        sample: CANS,
        run: |cloud| {
            // The scene against a copy turned 30 degrees about the vertical
            // and moved: FPFH does not see the motion, so mutual matches
            // pair most points with their own copy, and the tuple test
            // keeps those a rigid motion explains.
            let motion = nalgebra::Isometry3::new(
                nalgebra::Vector3::new(100.0, -50.0, 20.0),
                nalgebra::Vector3::z() * 30f32.to_radians(),
            );
            let moved = vitreous::PointCloud::new(cloud.positions().iter().map(|p| motion * p).collect());
            let sensor = |at: nalgebra::Point3<f32>| {
                vitreous::NormalEstimation::new()
                    .max_neighbors(20)
                    .search_radius(Some(15.0))
                    .orientation(vitreous::NormalOrientation::TowardsViewpoint(at.cast()))
            };
            let viewpoint = nalgebra::Point3::new(0.0, 0.0, 1000.0);
            let source = cloud.estimate_normals(&sensor(viewpoint))?;
            let target = moved.estimate_normals(&sensor(motion * viewpoint))?;
            let source_features =
                vitreous::extract_point_cloud_features_using_fpfh(&source, 15.0, 20, 30.0, 30)?;
            let target_features =
                vitreous::extract_point_cloud_features_using_fpfh(&target, 15.0, 20, 30.0, 30)?;
            let pairs = vitreous::match_features_using_kdtree(
                &source_features,
                &target_features,
                Some(source.positions()),
                Some(target.positions()),
                true,
                true,
                0.95,
                1000,
            )?;
            let own = pairs.iter().filter(|(i, j)| i == j).count();
            Ok(message_only(format!(
                "{} correspondences after the mutual check and the tuple test, {own} of them a point and its own moved copy",
                pairs.len()
            )))
        },
    },
];
