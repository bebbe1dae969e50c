//! Everyday geometry's entries: transforms, scaling, joining, boxes, crops
//! and uniform downsampling.

use crate::{CANS, ENGINE, Entry, cloud_only, message_only};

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
            Ok(message_only(format!(
                "Box from [{x:.3}, {y:.3}, {z:.3}], size [{width:.3}, {height:.3}, {depth:.3}]"
            )))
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
        name: "calculate_oriented_bounding_box",
        sample: ENGINE,
        run: |cloud| {
            let default = vitreous::calculate_oriented_bounding_box(cloud, false, false)?;
            let minimal = vitreous::calculate_oriented_bounding_box(cloud, true, false)?;
            let [cx, cy, cz, width, height, depth, roll, pitch, yaw] = minimal.to_sdk_box();
            Ok(message_only(format!(
                "Default box {:.0} mm3, minimal {:.0} mm3: centre [{cx:.1}, {cy:.1}, {cz:.1}], size [{width:.1}, {height:.1}, {depth:.1}], roll-pitch-yaw [{roll:.2}, {pitch:.2}, {yaw:.2}] degrees",
                default.volume(),
                minimal.volume()
            )))
        },
    },
    Entry {
        name: "estimate_principal_axes",
        sample: CANS,
        run: |cloud| {
            let axes = vitreous::estimate_principal_axes(cloud, "obb")?;
            let column =
                |k: usize| format!("[{:.3}, {:.3}, {:.3}]", axes[(0, k)], axes[(1, k)], axes[(2, k)]);
            Ok(message_only(format!(
                "Principal axes {}, {}, {}",
                column(0),
                column(1),
                column(2)
            )))
        },
    },
    Entry {
        name: "filter_point_cloud_using_oriented_bounding_box",
        sample: ENGINE,
        run: |cloud| {
            // A 200 x 120 x 80 mm box turned 30 degrees about z, around the parts' centre.
            let centroid = vitreous::calculate_point_cloud_centroid(cloud)?;
            let oriented_bbox = vitreous::Obb::from_sdk_box([
                centroid.x, centroid.y, centroid.z, 200.0, 120.0, 80.0, 0.0, 0.0, 30.0,
            ])?;
            let inside = vitreous::filter_point_cloud_using_oriented_bounding_box(cloud, &oriented_bbox)?;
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
