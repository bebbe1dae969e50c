//! Everyday geometry's entries: transforms, scaling, joining, boxes, crops
//! and uniform downsampling.

use vitreous::PointCloud;

use crate::{CANS, ENGINE, Entry, Outcome};

/// An entry's outcome of a cloud, without a plane.
fn cloud_only(cloud: PointCloud, what: &str) -> Outcome {
    Outcome {
        message: format!("{what} {} points", cloud.len()),
        cloud: Some(cloud),
        plane: None,
    }
}

pub const ENTRIES: &[Entry] = &[
    Entry {
        name: "apply_transform_to_point_cloud",
        sample: ENGINE,
        run: |cloud| {
            // A quarter turn about z and a lift of 50 mm, as the docs' example moves a part.
            let moved = vitreous::apply_transform_to_point_cloud(
                cloud,
                [
                    [0.0, -1.0, 0.0, 0.0],
                    [1.0, 0.0, 0.0, 0.0],
                    [0.0, 0.0, 1.0, 50.0],
                    [0.0, 0.0, 0.0, 1.0],
                ],
            )?;
            Ok(cloud_only(moved, "Transformed"))
        },
    },
    Entry {
        name: "scale_point_cloud",
        sample: ENGINE,
        run: |cloud| {
            let centroid = vitreous::calculate_point_cloud_centroid(cloud)?;
            let scaled = vitreous::scale_point_cloud(cloud, 1.5, centroid)?;
            Ok(cloud_only(scaled, "Scaled by 1.5 about the centroid:"))
        },
    },
    Entry {
        name: "add_point_clouds",
        sample: ENGINE,
        run: |cloud| {
            let copy = vitreous::apply_transform_to_point_cloud(
                cloud,
                [
                    [1.0, 0.0, 0.0, 200.0],
                    [0.0, 1.0, 0.0, 0.0],
                    [0.0, 0.0, 1.0, 0.0],
                    [0.0, 0.0, 0.0, 1.0],
                ],
            )?;
            let both = vitreous::add_point_clouds(cloud, &copy)?;
            Ok(cloud_only(both, "Joined"))
        },
    },
    Entry {
        name: "calculate_axis_aligned_bounding_box",
        sample: CANS,
        run: |cloud| {
            let [x, y, z, width, height, depth] =
                vitreous::calculate_axis_aligned_bounding_box(cloud)?.to_sdk_box();
            Ok(Outcome {
                cloud: None,
                plane: None,
                message: format!(
                    "Box from [{x:.3}, {y:.3}, {z:.3}], size [{width:.3}, {height:.3}, {depth:.3}]"
                ),
            })
        },
    },
    Entry {
        name: "filter_point_cloud_using_bounding_box",
        sample: CANS,
        run: |cloud| {
            let bbox = vitreous::Aabb::from_xyzxyz([-150.0, 150.0, 350.0, 150.0, 550.0, 750.0])?;
            let inside = vitreous::filter_point_cloud_using_bounding_box(cloud, &bbox)?;
            Ok(cloud_only(inside, "Kept"))
        },
    },
    Entry {
        name: "filter_point_cloud_using_pass_through_filter",
        sample: ENGINE,
        run: |cloud| {
            let kept = vitreous::filter_point_cloud_using_pass_through_filter(
                cloud, -100.0, 100.0, -100.0, 100.0, -100.0, 100.0,
            )?;
            Ok(cloud_only(kept, "Kept"))
        },
    },
    Entry {
        name: "filter_point_cloud_using_uniform_downsampling",
        sample: CANS,
        run: |cloud| {
            let thinned = vitreous::filter_point_cloud_using_uniform_downsampling(cloud, 5)?;
            Ok(cloud_only(thinned, "Kept every 5th point:"))
        },
    },
    Entry {
        name: "segment_point_cloud_using_color",
        sample: CANS,
        run: |cloud| {
            // The cans' red, as the sample scene paints them.
            let red = vitreous::segment_point_cloud_using_color(cloud, &[200.0, 40.0, 40.0], 60.0)?;
            Ok(cloud_only(red, "Kept"))
        },
    },
    Entry {
        name: "segment_point_cloud_using_vector_proximity",
        sample: ENGINE,
        run: |cloud| {
            // A vertical line through the cloud's centroid, as an axis to cut along.
            let centroid = vitreous::calculate_point_cloud_centroid(cloud)?;
            let near = vitreous::segment_point_cloud_using_vector_proximity(
                cloud,
                centroid,
                [0.0, 0.0, 1.0],
                40.0,
                false,
            )?;
            Ok(cloud_only(near, "Kept"))
        },
    },
];
