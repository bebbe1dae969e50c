//! Neighbourhood skills' entries: radius outliers, subtraction, the
//! principal axis around a point, normal estimation, DBSCAN and the
//! density-jump split.

use crate::{CANS, ENGINE, Entry, cloud_with_message, cloud_with_normal_lines, message_only};

/// Distinct colours for clusters.
const PALETTE: [[u8; 3]; 8] = [
    [230, 25, 75],
    [60, 180, 75],
    [0, 130, 200],
    [245, 130, 48],
    [145, 30, 180],
    [70, 240, 240],
    [240, 50, 230],
    [128, 128, 0],
];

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
            Ok(cloud_with_normal_lines(
                message,
                cloud.clone().with_normals(normals)?,
            ))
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
            let message = format!(
                "{} clusters among {} points above the floor, sizes {}",
                clusters.len(),
                parts.len(),
                sizes.join(", ")
            );
            // Each cluster in its own colour, for `--render`.
            let mut painted: Option<vitreous::PointCloud> = None;
            for (number, cluster) in clusters.into_iter().enumerate() {
                let colors = vec![PALETTE[number % PALETTE.len()]; cluster.len()];
                let cluster = cluster.with_colors(colors)?;
                painted = Some(match painted {
                    Some(so_far) => vitreous::add_point_clouds(&so_far, &cluster)?,
                    None => cluster,
                });
            }
            Ok(cloud_with_message(message, painted.unwrap_or_default()))
        },
    },
    Entry {
        name: "cluster_point_cloud_based_on_density_jump",
        sample: CANS,
        run: |cloud| {
            // Along z: the dense table and cans against the sparse clutter
            // above them; 12 neighbours within 10 mm.
            let [below, above] = vitreous::cluster_point_cloud_based_on_density_jump(
                cloud,
                [0.0, 0.0, 1.0].into(),
                12,
                10.0,
                false,
            )?;
            let message = format!(
                "{} points below the density jump, {} above",
                below.len(),
                above.len()
            );
            let paint = |part: vitreous::PointCloud, color: [u8; 3]| {
                let colors = vec![color; part.len()];
                part.with_colors(colors)
            };
            let sides =
                vitreous::add_point_clouds(&paint(below, [40, 90, 220])?, &paint(above, [240, 140, 20])?)?;
            Ok(cloud_with_message(message, sides))
        },
    },
];
