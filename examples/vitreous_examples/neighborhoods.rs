//! Neighbourhood skills' entries: radius outliers, subtraction and the
//! principal axis around a point.

use crate::{CANS, ENGINE, Entry, cloud_with_message, message_only};

pub const ENTRIES: &[Entry] = &[
    Entry {
        name: "filter_point_cloud_using_radius_outlier_removal",
        sample: CANS,
        run: |cloud| {
            // At least 5 other points within 10 mm: the outliers below the table are sparser.
            let kept = vitreous::filter_point_cloud_using_radius_outlier_removal(cloud, 5, 10.0)?;
            Ok(cloud_with_message(
                format!("Kept {} points with 5 neighbours within 10 mm", kept.len()),
                kept,
            ))
        },
    },
    Entry {
        name: "subtract_point_clouds",
        sample: ENGINE,
        run: |cloud| {
            // The floor patch as the known background, removed from the scene.
            let floor = vitreous::filter_point_cloud_using_pass_through_filter(
                cloud, -1000.0, 1000.0, -1000.0, 1000.0, -5.0, 2.0,
            )?;
            let parts = vitreous::subtract_point_clouds(cloud, &floor, 0.5)?;
            Ok(cloud_with_message(
                format!("Subtracted {} floor points, {} left", floor.len(), parts.len()),
                parts,
            ))
        },
    },
    Entry {
        name: "estimate_principal_axis_within_radius",
        sample: ENGINE,
        run: |cloud| {
            let centroid = vitreous::calculate_point_cloud_centroid(cloud)?;
            let axis = vitreous::estimate_principal_axis_within_radius(cloud, 100.0, centroid.into())?;
            Ok(message_only(format!(
                "Principal axis within 100 mm of the centroid: [{:.4}, {:.4}, {:.4}]",
                axis.x, axis.y, axis.z
            )))
        },
    },
];
