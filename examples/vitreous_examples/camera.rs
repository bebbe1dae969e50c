//! Cameras' entries: a depth image back-projected, a mask over the
//! organised cloud, and the points the sensor sees.

use vitreous::{DepthImage, ImageMask, PointCloud, Result};

use crate::{CANS, Entry, cloud_with_message};

/// A 640 x 480 pinhole camera at the origin looking along +z, as the cans
/// scene's sensor.
const INTRINSICS: [[f64; 3]; 3] = [[600.0, 0.0, 320.0], [0.0, 600.0, 240.0], [0.0, 0.0, 1.0]];
const WIDTH: usize = 640;
const HEIGHT: usize = 480;

/// The depth image the camera would take of `cloud`: each pixel the
/// nearest point that projects into it, 0 where none does.
fn depth_image_of(cloud: &PointCloud) -> Result<DepthImage> {
    let mut depth = vec![0.0f32; WIDTH * HEIGHT];
    for point in cloud.positions() {
        if point.z <= 0.0 {
            continue;
        }
        let [[fx, _, cx], [_, fy, cy], _] = INTRINSICS;
        let u = (fx * f64::from(point.x) / f64::from(point.z) + cx).round();
        let v = (fy * f64::from(point.y) / f64::from(point.z) + cy).round();
        if (0.0..WIDTH as f64).contains(&u) && (0.0..HEIGHT as f64).contains(&v) {
            let pixel = v as usize * WIDTH + u as usize;
            if depth[pixel] == 0.0 || point.z < depth[pixel] {
                depth[pixel] = point.z;
            }
        }
    }
    DepthImage::new(WIDTH, HEIGHT, depth)
}

pub const ENTRIES: &[Entry] = &[
    Entry {
        name: "convert_depth_image_to_point_cloud",
        sample: CANS,
        run: |cloud| {
            let depth_image = depth_image_of(cloud)?;
            let back = vitreous::convert_depth_image_to_point_cloud(&depth_image, INTRINSICS)?;
            Ok(cloud_with_message(
                format!(
                    "Back-projected a {WIDTH} x {HEIGHT} depth image to {} points",
                    back.len()
                ),
                back,
            ))
        },
    },
    Entry {
        name: "filter_point_cloud_using_mask",
        sample: CANS,
        run: |cloud| {
            // The organised cloud of the depth image (origin where no
            // measurement), and a mask of the image's centre.
            let depth_image = depth_image_of(cloud)?;
            let intrinsics = vitreous::PinholeIntrinsics::from_matrix(INTRINSICS)?;
            let (points, pixels) = depth_image.to_point_cloud_with_pixels(&intrinsics);
            let mut organised = vec![nalgebra::Point3::origin(); WIDTH * HEIGHT];
            for (point, &pixel) in points.positions().iter().zip(&pixels) {
                organised[pixel] = *point;
            }
            let keep: Vec<bool> = (0..WIDTH * HEIGHT)
                .map(|pixel| (160..480).contains(&(pixel % WIDTH)) && (120..360).contains(&(pixel / WIDTH)))
                .collect();
            let mask = ImageMask::new(WIDTH, HEIGHT, keep)?;
            let kept = vitreous::filter_point_cloud_using_mask(&PointCloud::new(organised), &mask)?;
            Ok(cloud_with_message(
                format!("Kept {} points behind the mask's centre", kept.len()),
                kept,
            ))
        },
    },
    Entry {
        name: "filter_point_cloud_using_viewpoint_visibility",
        sample: CANS,
        run: |cloud| {
            let seen =
                vitreous::filter_point_cloud_using_viewpoint_visibility(cloud, [0.0, 0.0, 0.0], 100000.0)?;
            Ok(cloud_with_message(
                format!("Kept {} points visible from the sensor", seen.len()),
                seen,
            ))
        },
    },
];
