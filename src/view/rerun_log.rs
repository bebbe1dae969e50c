//! Logging a skill's input and output to the Rerun viewer (feature `rerun`),
//! as the SDK's examples do: the input cloud with the plane as a green
//! rectangle and its normal as a red arrow under `input/`, the output cloud
//! under `output/`, and a blueprint showing the two side by side.
//!
//! The Rerun SDK needs Rust 1.95, newer than the rest of the crate (1.93).

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::plane::Plane;
use crate::view::colors::{NORMAL_RED, PLANE_GREEN};
use crate::view::footprint::Footprint;

/// Logs `input` (with `plane`, if any) and `output` to `recording`, and sends
/// a blueprint of two 3D views, "input" and "output", side by side.
///
/// # Errors
/// [`Error::Rerun`] with whatever the recording stream reports.
///
/// ```
/// use vitreous::{Plane, synthetic};
///
/// let (recording, storage) = rerun::RecordingStreamBuilder::new("vitreous_doc").memory()?;
/// let scene = synthetic::engine_parts(1_000, 1);
/// let floor = Plane::from_coefficients([0.0, 0.0, 1.0, 0.0]).unwrap();
/// let flat = scene.project_onto_plane(&floor, None).unwrap();
/// vitreous::rerun_log::log_before_after(&recording, &scene, Some(&floor), &flat, "projection")?;
/// recording.flush_blocking()?;
/// assert!(!storage.take().is_empty());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn log_before_after(
    recording: &rerun::RecordingStream,
    input: &PointCloud,
    plane: Option<&Plane>,
    output: &PointCloud,
    output_name: &str,
) -> Result<()> {
    use rerun::blueprint::{Blueprint, BlueprintActivation, Horizontal, Spatial3DView};
    let layout = Horizontal::new([
        Spatial3DView::new("input").with_origin("input").into(),
        Spatial3DView::new(output_name).with_origin("output").into(),
    ]);
    Blueprint::new(layout)
        .send(recording, BlueprintActivation::default())
        .map_err(Error::rerun)?;
    recording
        .log("input/points", &points(input))
        .map_err(Error::rerun)?;
    recording
        .log("output/points", &points(output))
        .map_err(Error::rerun)?;
    if let Some((plane, footprint)) = plane.and_then(|plane| Some((plane, Footprint::of(plane, input)?))) {
        let corner = |s: f64, t: f64| {
            let p = footprint.at(s, t).cast::<f32>();
            [p.x, p.y, p.z]
        };
        let outline = [
            corner(0.0, 0.0),
            corner(1.0, 0.0),
            corner(1.0, 1.0),
            corner(0.0, 1.0),
            corner(0.0, 0.0),
        ];
        recording
            .log(
                "input/plane",
                &rerun::LineStrips3D::new([outline]).with_colors([color(PLANE_GREEN)]),
            )
            .map_err(Error::rerun)?;
        let normal = plane.normal().cast::<f32>() * (0.3 * footprint.size() as f32);
        recording
            .log(
                "input/plane_normal",
                &rerun::Arrows3D::from_vectors([[normal.x, normal.y, normal.z]])
                    .with_origins([corner(0.5, 0.5)])
                    .with_colors([color(NORMAL_RED)]),
            )
            .map_err(Error::rerun)?;
    }
    Ok(())
}

fn color([r, g, b]: [u8; 3]) -> rerun::Color {
    rerun::Color::from_rgb(r, g, b)
}

/// A cloud as Rerun points, with its colours when it has them.
fn points(cloud: &PointCloud) -> rerun::Points3D {
    let points = rerun::Points3D::new(cloud.positions().iter().map(|p| [p.x, p.y, p.z]));
    match cloud.colors() {
        Some(colors) => points.with_colors(colors.iter().map(|&c| color(c))),
        None => points,
    }
}
