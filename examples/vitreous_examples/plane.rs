//! The plane family's entries and the docs' two pipelines.

use std::time::Instant;

use vitreous::{PointCloud, Result, synthetic::TABLE_PLANE};

use crate::{CANS, ENGINE, Entry, Outcome, cloud_outcome, log, message_only};

/// A point on the docs' table plane: its foot from the sensor at the origin.
fn table_point() -> [f64; 3] {
    let [a, b, c, d] = TABLE_PLANE;
    [-d * a, -d * b, -d * c]
}

pub const ENTRIES: &[Entry] = &[
    Entry {
        name: "project_point_cloud_to_plane_defined_by_point_normal",
        sample: ENGINE,
        run: |cloud| {
            let projected = vitreous::project_point_cloud_to_plane_defined_by_point_normal(
                cloud,
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 1.0],
                false,
                0.0,
            )?;
            Ok(cloud_outcome(projected, [0.0, 0.0, 1.0, 0.0], "Projected"))
        },
    },
    Entry {
        name: "project_point_cloud_to_plane",
        sample: ENGINE,
        run: |cloud| {
            let projected = vitreous::project_point_cloud_to_plane(cloud, [0.0, 0.0, 1.0, 0.0], false, 0.0)?;
            Ok(cloud_outcome(projected, [0.0, 0.0, 1.0, 0.0], "Projected"))
        },
    },
    Entry {
        name: "filter_point_cloud_using_plane_proximity",
        sample: CANS,
        run: |cloud| {
            let filtered = vitreous::filter_point_cloud_using_plane_proximity(cloud, TABLE_PLANE, 50.0)?;
            Ok(cloud_outcome(filtered, TABLE_PLANE, "Kept"))
        },
    },
    Entry {
        name: "filter_point_cloud_using_plane_defined_by_point_normal_proximity",
        sample: CANS,
        run: |cloud| {
            let [a, b, c, _] = TABLE_PLANE;
            let filtered = vitreous::filter_point_cloud_using_plane_defined_by_point_normal_proximity(
                cloud,
                table_point(),
                [a, b, c],
                4.0,
            )?;
            Ok(cloud_outcome(filtered, TABLE_PLANE, "Kept"))
        },
    },
    Entry {
        name: "filter_point_cloud_using_plane_splitting",
        sample: CANS,
        run: |cloud| {
            let above = vitreous::filter_point_cloud_using_plane_splitting(cloud, TABLE_PLANE, true)?;
            Ok(cloud_outcome(above, TABLE_PLANE, "Kept (positive side)"))
        },
    },
    Entry {
        name: "calculate_plane_normal",
        sample: CANS,
        run: |_| {
            let normal = vitreous::calculate_plane_normal(TABLE_PLANE)?;
            Ok(Outcome {
                cloud: None,
                plane: Some(TABLE_PLANE),
                message: format!("Plane normal [{:.6}, {:.6}, {:.6}]", normal.x, normal.y, normal.z),
                normal_lines: false,
                mesh: None,
                from_input: true,
            })
        },
    },
    Entry {
        name: "calculate_point_cloud_centroid",
        sample: ENGINE,
        run: |cloud| {
            let centroid = vitreous::calculate_point_cloud_centroid(cloud)?;
            Ok(message_only(format!(
                "Centroid [{:.3}, {:.3}, {:.3}]",
                centroid.x, centroid.y, centroid.z
            )))
        },
    },
    Entry {
        name: "segment_point_cloud_using_plane",
        sample: CANS,
        run: |cloud| {
            let (plane_points, [a, b, c, d]) =
                vitreous::segment_point_cloud_using_plane(cloud, 4.0, 3, 1000, false)?;
            let mut outcome = cloud_outcome(plane_points, [a, b, c, d], "Plane inliers:");
            outcome.message += &format!(", plane [{a:.6}, {b:.6}, {c:.6}, {d:.3}]");
            Ok(outcome)
        },
    },
    Entry {
        name: "filter_point_cloud_using_voxel_downsampling",
        sample: CANS,
        run: |cloud| {
            let down = vitreous::filter_point_cloud_using_voxel_downsampling(cloud, 5.0)?;
            Ok(Outcome {
                plane: None,
                ..cloud_outcome(down, TABLE_PLANE, "Downsampled to")
            })
        },
    },
    Entry {
        name: "filter_point_cloud_using_statistical_outlier_removal",
        sample: CANS,
        run: |cloud| {
            let clean = vitreous::filter_point_cloud_using_statistical_outlier_removal(cloud, 20, 2.0)?;
            Ok(Outcome {
                plane: None,
                ..cloud_outcome(clean, TABLE_PLANE, "Kept")
            })
        },
    },
    Entry {
        name: "pipeline_planar_surface_alignment",
        sample: CANS,
        run: |cloud| {
            let (down, (plane_points, coefficients)) = clean_and_segment(cloud)?;
            let centroid = vitreous::calculate_point_cloud_centroid(&plane_points)?;
            let normal = vitreous::calculate_plane_normal(coefficients)?;
            log(
                "INFO",
                &format!(
                    "  plane centroid [{:.3}, {:.3}, {:.3}], normal [{:.6}, {:.6}, {:.6}]",
                    centroid.x, centroid.y, centroid.z, normal.x, normal.y, normal.z
                ),
            );
            let projected = step("projection onto the plane", || {
                vitreous::project_point_cloud_to_plane_defined_by_point_normal(
                    &down, centroid, normal, false, 0.0,
                )
            })?;
            Ok(cloud_outcome(projected, coefficients, "Aligned"))
        },
    },
    Entry {
        name: "pipeline_planar_surface_extraction",
        sample: CANS,
        run: |cloud| {
            let (down, (_, coefficients)) = clean_and_segment(cloud)?;
            let surface = step("plane proximity filter", || {
                vitreous::filter_point_cloud_using_plane_proximity(&down, coefficients, 4.0)
            })?;
            Ok(cloud_outcome(surface, coefficients, "Extracted"))
        },
    },
];

/// The pipelines' shared start: outlier removal, voxel downsampling and plane
/// segmentation, each logged; returns the downsampled cloud and the segmentation.
fn clean_and_segment(cloud: &PointCloud) -> Result<(PointCloud, (PointCloud, [f64; 4]))> {
    let filtered = step("statistical outlier removal", || {
        vitreous::filter_point_cloud_using_statistical_outlier_removal(cloud, 20, 2.0)
    })?;
    let down = step("voxel downsampling", || {
        vitreous::filter_point_cloud_using_voxel_downsampling(&filtered, 2.0)
    })?;
    let segmented = step("plane segmentation", || {
        vitreous::segment_point_cloud_using_plane(&down, 4.0, 3, 1000, false)
    })?;
    Ok((down, segmented))
}

/// Something a pipeline step returns, with a point count to log.
trait StepOutput {
    fn points(&self) -> usize;
}

impl StepOutput for PointCloud {
    fn points(&self) -> usize {
        self.len()
    }
}

impl StepOutput for (PointCloud, [f64; 4]) {
    fn points(&self) -> usize {
        self.0.len()
    }
}

/// Runs one pipeline step, logging its point count and time.
fn step<T: StepOutput>(name: &str, run: impl FnOnce() -> Result<T>) -> Result<T> {
    let start = Instant::now();
    let output = run()?;
    log(
        "INFO",
        &format!("  {name}: {} points in {:.2?}", output.points(), start.elapsed()),
    );
    Ok(output)
}
