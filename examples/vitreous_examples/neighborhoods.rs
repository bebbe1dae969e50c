//! Neighbourhood skills' entries: radius outliers, subtraction, the
//! principal axis around a point, normal estimation and DBSCAN.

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
    Entry {
        name: "estimate_normals",
        sample: CANS,
        run: |cloud| {
            // No SDK name: the SDK estimates normals inside its FPFH and
            // registration skills. 30 nearest within 15 mm, facing the
            // sensor at the origin, as a depth camera's frame has it.
            let estimation = vitreous::NormalEstimation::new().search_radius(Some(15.0));
            let estimates = cloud.normal_estimates(&estimation)?;
            let flat = estimates.curvatures().iter().filter(|&&c| c < 0.01).count();
            let message = format!(
                "Estimated {} normals ({} without a plane), {flat} on flat patches (curvature < 0.01)",
                estimates.normals().len(),
                estimates.undetermined()
            );
            let normals = estimates.into_normals();
            Ok(cloud_with_message(message, cloud.clone().with_normals(normals)?))
        },
    },
    Entry {
        name: "cluster_point_cloud_using_dbscan",
        sample: ENGINE,
        run: |cloud| {
            // The floor first (a plane would join every part), then DBSCAN
            // on what stands on it: 5 mm reach, 10 points for a core.
            let parts = vitreous::filter_point_cloud_using_pass_through_filter(
                cloud, -1000.0, 1000.0, -1000.0, 1000.0, 2.0, 1000.0,
            )?;
            let clusters = vitreous::cluster_point_cloud_using_dbscan(&parts, 5.0, 10)?;
            let sizes: Vec<String> = clusters.iter().map(|c| c.len().to_string()).collect();
            Ok(message_only(format!(
                "{} clusters among {} points above the floor, sizes {}",
                clusters.len(),
                parts.len(),
                sizes.join(", ")
            )))
        },
    },
];
