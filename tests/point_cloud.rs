//! The `PointCloud` type's invariant and its selection, plus the centroid.

use nalgebra::{Point3, Vector3};
use vitreous::{Error, PointCloud, calculate_plane_normal, calculate_point_cloud_centroid};

#[test]
fn attribute_lengths_must_match_positions() {
    let positions = vec![Point3::origin(); 3];
    let error = PointCloud::new(positions.clone())
        .with_normals(vec![Vector3::z(); 2])
        .unwrap_err();
    assert_eq!(
        error.to_string(),
        "normals has 2 entries but the cloud has 3 positions"
    );
    let error = PointCloud::from_parts(positions, None, Some(vec![[0; 3]; 4])).unwrap_err();
    assert!(matches!(
        error,
        Error::AttributeLength {
            attribute: "colors",
            expected: 3,
            got: 4
        }
    ));
}

#[test]
fn select_carries_every_attribute_in_the_given_order() {
    let cloud = vitreous::synthetic::engine_parts(100, 9);
    let picked = cloud.select(&[5, 2, 5, 99]).unwrap();
    assert_eq!(
        picked.positions(),
        &[
            cloud.positions()[5],
            cloud.positions()[2],
            cloud.positions()[5],
            cloud.positions()[99]
        ]
    );
    assert_eq!(picked.normals().unwrap()[1], cloud.normals().unwrap()[2]);
    assert_eq!(picked.colors().unwrap()[3], cloud.colors().unwrap()[99]);
    let error = cloud.select(&[1, 100]).unwrap_err();
    assert_eq!(
        error.to_string(),
        "indices[1] = 100 is out of range for a cloud of 100 points"
    );
    assert!(cloud.select(&[]).unwrap().is_empty());
}

#[test]
fn centroid_matches_an_f64_sum_far_from_the_origin() {
    let positions: Vec<Point3<f32>> = (0..300_000)
        .map(|i| Point3::new(1.0e5 + (i % 1000) as f32 * 0.01, -7.0e4, 3.0 + (i % 7) as f32))
        .collect();
    let cloud = PointCloud::new(positions.clone());
    let centroid = calculate_point_cloud_centroid(&cloud).unwrap();
    let n = positions.len() as f64;
    let expected: [f64; 3] =
        [0, 1, 2].map(|axis| positions.iter().map(|p| f64::from(p[axis])).sum::<f64>() / n);
    for axis in 0..3 {
        assert!((centroid[axis] - expected[axis]).abs() <= 1e-9 * expected[axis].abs().max(1.0));
    }
}

#[test]
fn centroid_of_an_empty_cloud_is_an_error() {
    let error = calculate_point_cloud_centroid(&PointCloud::default()).unwrap_err();
    assert_eq!(
        error.to_string(),
        "point_cloud is empty: centroid needs at least one point"
    );
}

#[test]
fn plane_normal_is_unit_and_checked() {
    let normal = calculate_plane_normal(vitreous::synthetic::TABLE_PLANE.map(|v| v * -3.0)).unwrap();
    assert!((normal.norm() - 1.0).abs() < 1e-15);
    assert!(normal.y > 0.0);
    for bad in [
        [0.0, 0.0, 0.0, 1.0],
        [f64::NAN, 0.0, 1.0, 0.0],
        [1e-13, 0.0, 0.0, 0.0],
    ] {
        let error = calculate_plane_normal(bad).unwrap_err();
        assert!(
            error.to_string().starts_with("plane_coefficients must be"),
            "{error}"
        );
    }
}

#[test]
fn flat_views_share_the_buffers_and_conversions_reuse_them() {
    let cloud = vitreous::synthetic::engine_parts(10, 3);
    let flat = cloud.positions_flat();
    assert_eq!(flat.len(), 3 * cloud.len());
    assert_eq!(flat.as_ptr(), cloud.positions().as_ptr().cast::<f32>());
    assert_eq!(
        flat[3..6],
        [
            cloud.positions()[1].x,
            cloud.positions()[1].y,
            cloud.positions()[1].z
        ]
    );
    assert_eq!(cloud.normals_flat().unwrap()[5], cloud.normals().unwrap()[1].z);
    assert_eq!(cloud.colors_flat().unwrap().len(), 30);
    let plain: Vec<[f32; 3]> = cloud.clone().into();
    assert_eq!(
        plain[9],
        [
            cloud.positions()[9].x,
            cloud.positions()[9].y,
            cloud.positions()[9].z
        ]
    );
    let back = PointCloud::from(plain);
    assert_eq!(back.positions(), cloud.positions());
    assert!(back.normals().is_none() && back.colors().is_none());
}
