//! The base of a cylindrical mesh: found along the principal axis that
//! stands apart, at the end with the flatter and larger cap, whatever way
//! the object lies and however far from the origin; the vertices near that
//! end and the triangles on them removed, checked against the analytic
//! base of a posed frustum and of a can with a coned lid.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use vitreous::{Error, IDENTITY, TriangleMesh, create_cylinder_mesh};

#[test]
fn a_closed_cylinder_loses_its_lower_end_with_its_triangles() {
    let can = create_cylinder_mesh(1.0, 2.0, 16, 4, true, 1e-6, IDENTITY, true).unwrap();
    // Both caps are equal discs, so the lower end is the base: the bottom
    // ring (16) and the bottom centre go; so do the side quads of the first
    // ring and the bottom fan.
    let open = vitreous::filter_mesh_using_cylinder_base_removal(&can, 1e-6, true).unwrap();
    assert_eq!(open.len(), can.len() - 17);
    assert_eq!(open.triangle_count(), can.triangle_count() - 2 * 16 - 16);
    assert!(open.is_orientable() && !open.is_watertight());
    assert!(open.vertices().iter().all(|v| v.z > -1.0 + 1e-3));
    let base = can.cylinder_base(1e-6).unwrap();
    assert!((base.normal() - Vector3::z()).norm() < 1e-9);
    assert!((base.offset() - 1.0).abs() < 1e-6);
    // A threshold past half the height takes the rings up to the middle.
    let upper = can.remove_base(1.1).unwrap();
    assert!(upper.vertices().iter().all(|v| v.z > 0.0));
    assert!(
        upper
            .triangles()
            .iter()
            .flatten()
            .all(|&corner| (corner as usize) < upper.len())
    );
}

#[test]
fn bad_thresholds_and_empty_or_flat_meshes_are_refused() {
    let can = create_cylinder_mesh(1.0, 2.0, 16, 4, true, 1e-6, IDENTITY, true).unwrap();
    for threshold in [-0.1, f64::NAN, f64::INFINITY] {
        match vitreous::filter_mesh_using_cylinder_base_removal(&can, threshold, true) {
            Err(Error::InvalidParameter {
                name: "distance_threshold",
                ..
            }) => {}
            other => panic!("{other:?}"),
        }
    }
    match TriangleMesh::default().remove_base(0.01) {
        Err(Error::InvalidParameter { name: "mesh", .. }) => {}
        other => panic!("{other:?}"),
    }
    let points = TriangleMesh::new(vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0)], vec![]).unwrap();
    assert!(matches!(points.remove_base(0.01), Err(Error::Degenerate { .. })));
}

/// The two shapes whose base is known: a frustum (a bottle's taper, the
/// wide end the base) and a can whose lid is a cone (the flat end the
/// base). Both along +z, base at `z = -height / 2`, closed.
fn shape(coned_lid: bool, height: f64) -> TriangleMesh {
    let can = TriangleMesh::cylinder(1.0, height, 24, 4, true).unwrap();
    let top = can.len() - 1;
    let vertices = can
        .vertices()
        .iter()
        .enumerate()
        .map(|(vertex, v)| {
            if coned_lid {
                let lift = if vertex == top { 0.5 } else { 0.0 };
                Point3::new(v.x, v.y, v.z + lift)
            } else {
                let taper = (1.0 - 0.6 * (f64::from(v.z) / height + 0.5)) as f32;
                Point3::new(v.x * taper, v.y * taper, v.z)
            }
        })
        .collect();
    TriangleMesh::new(vertices, can.triangles().to_vec()).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn the_flatter_wider_end_is_removed_however_the_mesh_lies(
        coned_lid in any::<bool>(),
        // Tall (the axis the largest variance) or squat (the smallest).
        height in prop_oneof![2.5..6.0f64, 0.2..0.8f64],
        upside_down in any::<bool>(),
        scale in 0.01..10.0f64,
        angles in (-3.2..3.2f64, -1.6..1.6f64, -3.2..3.2f64),
        offset in prop::array::uniform3(-100.0..100.0f64),
        threshold_fraction in 0.0..0.6f64,
    ) {
        let local = shape(coned_lid, height);
        let flip = if upside_down {
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
        } else {
            UnitQuaternion::identity()
        };
        let rotation = UnitQuaternion::from_euler_angles(angles.0, angles.1, angles.2) * flip;
        let pose = Isometry3::from_parts(Translation3::from(Vector3::from(offset)), rotation);
        let vertices = local
            .vertices()
            .iter()
            .map(|v| (pose * v.cast::<f64>() * 1.0).coords * scale)
            .map(|p| Point3::from(p.cast::<f32>()))
            .collect();
        let posed = TriangleMesh::new(vertices, local.triangles().to_vec()).unwrap();
        let threshold = threshold_fraction * height * scale;

        let base = posed.cylinder_base(threshold).unwrap();
        let inward = rotation * Vector3::z();
        prop_assert!((base.normal() - inward).norm() < 1e-3, "{:?} vs {inward:?}", base.normal());

        // Every vertex whose height above the base in the mesh's own frame
        // is clearly past the threshold stays, in order; the others go.
        let heights: Vec<f64> = local.vertices().iter().map(|v| (f64::from(v.z) + height / 2.0) * scale).collect();
        prop_assume!(heights.iter().all(|h| (h - threshold).abs() > 1e-4 * scale));
        let open = posed.remove_base(threshold).unwrap();
        let expected: Vec<Point3<f32>> = heights
            .iter()
            .zip(posed.vertices())
            .filter(|(h, _)| **h > threshold)
            .map(|(_, v)| *v)
            .collect();
        prop_assert_eq!(open.vertices(), &expected[..]);
        let removed = posed.len() - open.len();
        let kept_triangles = posed
            .triangles()
            .iter()
            .filter(|t| t.iter().all(|&corner| heights[corner as usize] > threshold))
            .count();
        prop_assert_eq!(open.triangle_count(), kept_triangles);
        prop_assert!(removed > 0);
    }
}
