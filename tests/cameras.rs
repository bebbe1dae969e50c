//! Depth images against the f64 pinhole formula, the 16-bit PNG round trip,
//! masks over organised clouds against a brute force, and hidden-point
//! removal against the analytic visible cap of a sphere.

mod common;

use common::with_threads;
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use vitreous::{
    DepthImage, Error, ImageMask, PinholeIntrinsics, PointCloud, convert_depth_image_to_point_cloud,
    filter_point_cloud_using_mask, filter_point_cloud_using_viewpoint_visibility,
};

fn depth_value() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => 0.01f32..20.0,
        1 => Just(0.0f32),
        1 => Just(f32::NAN),
        1 => Just(-1.0f32),
        1 => Just(f32::INFINITY),
    ]
}

fn image() -> impl Strategy<Value = DepthImage> {
    (1usize..12, 1usize..9).prop_flat_map(|(width, height)| {
        (
            prop::collection::vec(depth_value(), width * height),
            prop::collection::vec(any::<[u8; 3]>(), width * height),
        )
            .prop_map(move |(depth, colors)| {
                DepthImage::new(width, height, depth)
                    .unwrap()
                    .with_colors(colors)
                    .unwrap()
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn back_projection_is_the_f64_pinhole_formula(
        image in image(),
        focal in (1.0f64..2000.0, 1.0f64..2000.0),
        centre in (-50.0f64..50.0, -50.0f64..50.0),
        skew in prop_oneof![3 => Just(0.0f64), 1 => -5.0f64..5.0],
    ) {
        let (fx, fy) = focal;
        let (cx, cy) = centre;
        let matrix = [[fx, skew, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]];
        let (cloud, pixels) = image.to_point_cloud_with_pixels(&PinholeIntrinsics::from_matrix(matrix).unwrap());
        let mut expected_pixels = Vec::new();
        let mut expected = Vec::new();
        for (pixel, &z) in image.depth().iter().enumerate() {
            if !(z > 0.0 && z.is_finite()) {
                continue;
            }
            let (u, v, z) = ((pixel % image.width()) as f64, (pixel / image.width()) as f64, f64::from(z));
            let y = (v - cy) / fy;
            let x = (u - cx) / fx - skew * y / fx;
            expected.push(Point3::new((x * z) as f32, (y * z) as f32, z as f32));
            expected_pixels.push(pixel);
        }
        prop_assert_eq!(cloud.positions(), expected.as_slice());
        let colors: Vec<[u8; 3]> = expected_pixels.iter().map(|&p| image.colors().unwrap()[p]).collect();
        prop_assert_eq!(cloud.colors().unwrap(), colors.as_slice());
        prop_assert_eq!(pixels, expected_pixels);
        if skew == 0.0 {
            prop_assert_eq!(convert_depth_image_to_point_cloud(&image, matrix).unwrap(), cloud);
        }
    }

    #[test]
    fn the_mask_filter_is_the_brute_force(
        points in prop::collection::vec(prop_oneof![
            6 => prop::array::uniform3(-5.0f32..5.0),
            1 => Just([0.0f32; 3]),
            1 => Just([f32::NAN, 1.0, 1.0]),
        ], 12),
        keep in prop::collection::vec(any::<bool>(), 12),
    ) {
        let cloud = PointCloud::new(points.iter().map(|&p| Point3::from(p)).collect());
        let mask = ImageMask::new(4, 3, keep.clone()).unwrap();
        let expected: Vec<usize> = (0..12)
            .filter(|&i| keep[i] && points[i].iter().all(|v| v.is_finite()) && points[i] != [0.0; 3])
            .collect();
        prop_assert_eq!(cloud.mask_indices(&mask).unwrap(), expected.clone());
        let kept = filter_point_cloud_using_mask(&cloud, &mask).unwrap();
        prop_assert_eq!(kept.len(), expected.len());
    }
}

#[test]
fn a_sixteen_bit_png_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("depth.png");
    let (width, height) = (64, 48);
    let raw: Vec<u16> = (0..width * height).map(|i| ((i * 7919) % 65536) as u16).collect();
    let image = DepthImage::from_raw(width, height, &raw, 0.001).unwrap();
    image.write_png(&path, 0.001).unwrap();
    let back = DepthImage::read_png(&path, 0.001).unwrap();
    assert_eq!(back, image);
    let steps = DepthImage::read_png(&path, 1.0).unwrap();
    let read_raw: Vec<u16> = steps.depth().iter().map(|&z| z as u16).collect();
    assert_eq!(read_raw, raw);
    let bytes = std::fs::read(&path).unwrap();
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    assert_eq!(decoder.info().bit_depth, png::BitDepth::Sixteen);
    let mut frame = vec![0u8; width * height * 2];
    decoder.next_frame(&mut frame).unwrap();
    assert_eq!(u16::from_be_bytes([frame[2], frame[3]]), raw[1]);
}

#[test]
fn depth_images_reject_what_they_cannot_hold() {
    let mut eight_bit = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut eight_bit, 2, 1);
        encoder.set_color(png::ColorType::Grayscale);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.write_header().unwrap().write_image_data(&[1, 2]).unwrap();
    }
    let err = DepthImage::read_png_from(std::io::Cursor::new(eight_bit), 0.001, "eight.png").unwrap_err();
    assert!(
        matches!(err, Error::DepthImage { .. }) && err.to_string().starts_with("eight.png"),
        "{err}"
    );
    let err =
        DepthImage::read_png_from(std::io::Cursor::new(b"not a png".to_vec()), 0.001, "junk").unwrap_err();
    assert!(matches!(err, Error::DepthImage { .. }), "{err}");
    let far = DepthImage::new(1, 1, vec![70.0]).unwrap();
    assert!(matches!(
        far.write_png_to(Vec::new(), 0.001),
        Err(Error::DepthImage { .. })
    ));
    assert!(matches!(
        DepthImage::from_raw(1, 1, &[1], 0.0),
        Err(Error::InvalidParameter {
            name: "depth_scale",
            ..
        })
    ));
    assert!(matches!(
        DepthImage::new(2, 2, vec![1.0; 3]),
        Err(Error::InvalidParameter {
            name: "depth_image",
            ..
        })
    ));
    for matrix in [
        [[0.0, 0.0, 1.0], [0.0, 1.0, 1.0], [0.0, 0.0, 1.0]],
        [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [0.0, 0.0, 2.0]],
        [[1.0, 0.0, 1.0], [0.5, 1.0, 1.0], [0.0, 0.0, 1.0]],
        [[f64::NAN, 0.0, 1.0], [0.0, 1.0, 1.0], [0.0, 0.0, 1.0]],
    ] {
        let image = DepthImage::new(1, 1, vec![1.0]).unwrap();
        assert!(matches!(
            convert_depth_image_to_point_cloud(&image, matrix),
            Err(Error::InvalidParameter {
                name: "intrinsic_matrix",
                ..
            })
        ));
    }
    let cloud = PointCloud::new(vec![Point3::origin(); 5]);
    let err = cloud
        .mask_indices(&ImageMask::new(2, 2, vec![true; 4]).unwrap())
        .unwrap_err();
    assert!(
        err.to_string().contains("2 x 2 = 4 pixels") && err.to_string().contains("5 points"),
        "{err}"
    );
}

/// Points spread evenly over the unit sphere about `centre`.
fn sphere(count: usize, centre: Vector3<f64>) -> PointCloud {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    PointCloud::new(
        (0..count)
            .map(|i| {
                let y = 1.0 - 2.0 * (i as f64 + 0.5) / count as f64;
                let r = (1.0 - y * y).sqrt();
                let theta = golden * i as f64;
                (Point3::new(r * theta.cos(), y, r * theta.sin()) + centre).cast::<f32>()
            })
            .collect(),
    )
}

#[test]
fn the_visible_cap_of_a_sphere_is_found() {
    let centre = Vector3::new(3.0, -1.0, 2.0);
    let cloud = sphere(20_000, centre);
    let viewpoint = Point3::from(centre + Vector3::new(0.0, 0.0, -4.0));
    let visible = cloud.visible_indices(viewpoint, 400.0).unwrap();
    // Seen from distance 4, the cap with cos(angle to the viewpoint) > 1/4.
    let cosine = |i: usize| {
        let p = cloud.positions()[i].cast::<f64>().coords - centre;
        p.normalize().dot(&(viewpoint.coords - centre).normalize())
    };
    let wrongly_visible = visible.iter().filter(|&&i| cosine(i) < 0.25 - 0.02).count();
    assert_eq!(wrongly_visible, 0);
    let in_cap: Vec<usize> = (0..cloud.len()).filter(|&i| cosine(i) > 0.25 + 0.02).collect();
    let found = in_cap.iter().filter(|i| visible.binary_search(i).is_ok()).count();
    assert!(
        found as f64 > 0.99 * in_cap.len() as f64,
        "{found} of {}",
        in_cap.len()
    );
    let seen = filter_point_cloud_using_viewpoint_visibility(&cloud, viewpoint.into(), 400.0).unwrap();
    assert_eq!(seen, cloud.select(&visible).unwrap());
    assert_eq!(
        with_threads(1, || cloud.visible_indices(viewpoint, 400.0).unwrap()),
        visible
    );
}

#[test]
fn visibility_drops_points_beyond_the_radius_and_checks_its_parameters() {
    let cloud = sphere(2_000, Vector3::zeros());
    let visible = cloud.visible_indices([0.0, 0.0, -3.0], 3.5).unwrap();
    assert!(visible.iter().all(|&i| {
        cloud.positions()[i]
            .cast::<f64>()
            .coords
            .metric_distance(&Vector3::new(0.0, 0.0, -3.0))
            <= 3.5
    }));
    assert!(matches!(
        cloud.visible_indices([f64::NAN, 0.0, 0.0], 1.0),
        Err(Error::InvalidParameter {
            name: "viewpoint",
            ..
        })
    ));
    assert!(matches!(
        cloud.visible_indices([0.0, 0.0, -3.0], 0.0),
        Err(Error::InvalidParameter {
            name: "visibility_radius",
            ..
        })
    ));
    let flat = PointCloud::new((0..10).map(|i| Point3::new(i as f32, 1.0, 0.0)).collect());
    assert_eq!(flat.visible_indices([0.0, 0.0, 0.0], 100.0).unwrap().len(), 10);
}
