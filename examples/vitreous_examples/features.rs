//! Descriptor skills' entries: FPFH features.

use crate::{CANS, Entry, cloud_with_message};

pub const ENTRIES: &[Entry] = &[Entry {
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
}];
