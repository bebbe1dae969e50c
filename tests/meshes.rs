//! The mesh type and the SDK's primitives: closed where the solid is
//! closed, oriented outward, areas and volumes within 1% of the analytic
//! values, bad parameters refused with their names, vertex merging against
//! a brute force.

use std::f64::consts::PI;

use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use vitreous::{
    AffineTransform, Error, IDENTITY, TriangleMesh, create_cylinder_mesh, create_plane_mesh,
    create_sphere_mesh, create_torus_mesh,
};

/// `value` within `relative` of `expected`.
fn near(value: f64, expected: f64, relative: f64) -> bool {
    (value / expected - 1.0).abs() <= relative
}

/// The name of the parameter an error names.
fn named(result: vitreous::Result<TriangleMesh>) -> &'static str {
    match result {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    }
}

#[test]
fn closed_primitives_are_watertight_orientable_and_outward() {
    let meshes = [
        create_cylinder_mesh(0.01, 0.02, 20, 4, true, 1e-6, IDENTITY, true).unwrap(),
        create_plane_mesh(IDENTITY, 1.0, 1.0, 0.01, true).unwrap(),
        create_sphere_mesh(IDENTITY, 0.01, 20, true).unwrap(),
        create_torus_mesh(IDENTITY, 0.01, 0.005, 20, 10, true).unwrap(),
    ];
    for mesh in &meshes {
        assert!(mesh.is_watertight() && mesh.is_orientable());
        assert!(mesh.volume().unwrap() > 0.0, "oriented outward");
        let normals = mesh.vertex_normals().unwrap();
        assert_eq!(normals.len(), mesh.len());
        assert!(normals.iter().all(|n| (n.norm() - 1.0).abs() < 1e-5));
    }
    let tube = create_cylinder_mesh(0.01, 0.02, 20, 4, false, 1e-6, IDENTITY, false).unwrap();
    assert!(!tube.is_watertight() && tube.is_orientable());
    assert!(tube.vertex_normals().is_none());
}

#[test]
fn areas_and_volumes_are_within_one_percent_of_the_solids() {
    let (r, h) = (0.01, 0.02);
    let can = create_cylinder_mesh(r, h, 200, 4, true, 1e-9, IDENTITY, false).unwrap();
    assert!(near(
        can.surface_area(),
        2.0 * PI * r * h + 2.0 * PI * r * r,
        0.01
    ));
    assert!(near(can.volume().unwrap(), PI * r * r * h, 0.01));
    let ball = create_sphere_mesh(IDENTITY, r, 100, false).unwrap();
    assert!(near(ball.surface_area(), 4.0 * PI * r * r, 0.01));
    assert!(near(ball.volume().unwrap(), 4.0 / 3.0 * PI * r * r * r, 0.01));
    let (big, small) = (0.01, 0.005);
    let ring = create_torus_mesh(IDENTITY, big, small, 200, 100, false).unwrap();
    assert!(near(ring.surface_area(), 4.0 * PI * PI * big * small, 0.01));
    assert!(near(
        ring.volume().unwrap(),
        2.0 * PI * PI * big * small * small,
        0.01
    ));
    let slab = create_plane_mesh(IDENTITY, 1.0, 2.0, 0.01, false).unwrap();
    assert!(near(slab.surface_area(), 2.0 * (2.0 + 0.01 + 0.02), 1e-6));
    assert!(near(slab.volume().unwrap(), 0.02, 1e-5));
}

#[test]
fn the_cylinder_spans_half_its_height_each_way_along_z() {
    let can = create_cylinder_mesh(1.0, 4.0, 12, 3, true, 1e-6, IDENTITY, false).unwrap();
    let zs: Vec<f32> = can.vertices().iter().map(|v| v.z).collect();
    assert_eq!(zs.iter().copied().fold(f32::INFINITY, f32::min), -2.0);
    assert_eq!(zs.iter().copied().fold(f32::NEG_INFINITY, f32::max), 2.0);
    assert!(
        can.vertices()
            .iter()
            .all(|v| (v.x.hypot(v.y) - 1.0).abs() < 1e-6 || v.x.hypot(v.y) == 0.0)
    );
}

#[test]
fn bad_parameters_are_refused_by_name() {
    assert_eq!(
        named(create_cylinder_mesh(0.0, 0.02, 20, 4, true, 1e-6, IDENTITY, true)),
        "radius"
    );
    assert_eq!(
        named(create_cylinder_mesh(
            0.01, -1.0, 20, 4, true, 1e-6, IDENTITY, true
        )),
        "height"
    );
    assert_eq!(
        named(create_cylinder_mesh(0.01, 0.02, 2, 4, true, 1e-6, IDENTITY, true)),
        "radial_resolution"
    );
    assert_eq!(
        named(create_cylinder_mesh(
            0.01, 0.02, 20, 0, true, 1e-6, IDENTITY, true
        )),
        "height_resolution"
    );
    assert_eq!(
        named(create_cylinder_mesh(
            0.01, 0.02, 20, 4, true, -1e-6, IDENTITY, true
        )),
        "vertex_tolerance"
    );
    assert_eq!(
        named(create_plane_mesh(IDENTITY, 1.0, f64::NAN, 0.01, true)),
        "y_dimension"
    );
    assert_eq!(named(create_sphere_mesh(IDENTITY, 0.01, 2, true)), "resolution");
    assert_eq!(
        named(create_torus_mesh(IDENTITY, 0.01, 0.02, 20, 10, true)),
        "tube_radius"
    );
    assert_eq!(
        named(create_torus_mesh(IDENTITY, 0.01, 0.005, 20, 2, true)),
        "tubular_resolution"
    );
    let mut flat = IDENTITY;
    flat[2][2] = 0.0;
    assert!(create_sphere_mesh(flat, 0.01, 20, true).is_err());
}

#[test]
fn invalid_meshes_name_the_vertex_or_triangle() {
    let vertices = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
    ];
    match TriangleMesh::new(vertices.clone(), vec![[0, 1, 2], [0, 1, 3]]) {
        Err(Error::InvalidMesh {
            element: "triangle",
            index: 1,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    let mut bad = vertices.clone();
    bad[2].y = f32::NAN;
    match TriangleMesh::new(bad, vec![[0, 1, 2]]) {
        Err(Error::InvalidMesh {
            element: "vertex",
            index: 2,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    let short = TriangleMesh::from_parts(vertices.clone(), vec![], Some(vec![Vector3::z(); 2]), None);
    assert!(matches!(
        short,
        Err(Error::InvalidParameter {
            name: "vertex_normals",
            ..
        })
    ));
    let nan = TriangleMesh::from_parts(
        vertices,
        vec![],
        Some(vec![Vector3::new(f32::NAN, 0.0, 0.0); 3]),
        None,
    );
    assert!(matches!(
        nan,
        Err(Error::InvalidParameter {
            name: "vertex_normals",
            ..
        })
    ));
}

#[test]
fn transforms_move_vertices_and_normals_and_mirrors_stay_outward() {
    let mut rows = IDENTITY;
    rows[0][3] = 10.0;
    rows[1][1] = -2.0;
    let moved = create_sphere_mesh(rows, 1.0, 30, true).unwrap();
    assert!(moved.volume().unwrap() > 0.0);
    let centre: Vector3<f64> = moved
        .vertices()
        .iter()
        .map(|v| v.coords.cast::<f64>())
        .sum::<Vector3<f64>>()
        / moved.len() as f64;
    assert!((centre - Vector3::new(10.0, 0.0, 0.0)).norm() < 1e-6);
    for (normal, vertex) in moved.vertex_normals().unwrap().iter().zip(moved.vertices()) {
        let outward = vertex.coords.cast::<f64>() - centre;
        assert!(normal.cast::<f64>().dot(&outward) > 0.0);
    }
    let unit = TriangleMesh::sphere(1.0, 30).unwrap();
    let stretched = unit.transformed(&AffineTransform::from_rows(rows).unwrap());
    assert!(near(
        stretched.volume().unwrap(),
        2.0 * unit.volume().unwrap(),
        1e-5
    ));
}

/// The representatives of the merge, the slow way: each vertex merges into
/// the earliest kept vertex within the tolerance.
fn brute_force_kept(vertices: &[Point3<f32>], tolerance: f64) -> Vec<usize> {
    let mut kept: Vec<usize> = Vec::new();
    for (index, vertex) in vertices.iter().enumerate() {
        let close = kept.iter().any(|&other| {
            (vertices[other].coords.cast::<f64>() - vertex.coords.cast::<f64>()).norm() <= tolerance
        });
        if !close {
            kept.push(index);
        }
    }
    kept
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn merging_keeps_the_vertices_a_brute_force_keeps(
        base in prop::collection::vec(prop::array::uniform3(-3i32..3), 3..60),
        jitter in prop::collection::vec(prop::array::uniform3(-1.0f32..1.0), 60),
        tolerance in 0.0f64..0.6,
    ) {
        let vertices: Vec<Point3<f32>> = base
            .iter()
            .zip(&jitter)
            .map(|(cell, shake)| Point3::new(
                cell[0] as f32 + 0.2 * shake[0],
                cell[1] as f32 + 0.2 * shake[1],
                cell[2] as f32 + 0.2 * shake[2],
            ))
            .collect();
        let triangles: Vec<[u32; 3]> = (0..vertices.len() as u32 - 2).map(|i| [i, i + 1, i + 2]).collect();
        let mesh = TriangleMesh::new(vertices.clone(), triangles).unwrap();
        let merged = mesh.merge_close_vertices(tolerance).unwrap();
        let kept: Vec<Point3<f32>> = brute_force_kept(&vertices, tolerance).iter().map(|&i| vertices[i]).collect();
        prop_assert_eq!(merged.vertices(), &kept[..]);
        prop_assert!(merged.triangles().iter().all(|&[a, b, c]| a != b && b != c && c != a));
        prop_assert!(merged.triangles().iter().flatten().all(|&corner| (corner as usize) < merged.len()));
    }

    #[test]
    fn volume_scales_by_the_determinant(
        scale in prop::array::uniform3(0.2f64..5.0),
        flips in prop::array::uniform3(any::<bool>()),
        shift in prop::array::uniform3(-100.0f64..100.0),
    ) {
        let mut rows = IDENTITY;
        for axis in 0..3 {
            rows[axis][axis] = if flips[axis] { -scale[axis] } else { scale[axis] };
            rows[axis][3] = shift[axis];
        }
        let unit = TriangleMesh::torus(2.0, 0.5, 24, 12).unwrap();
        let moved = unit.transformed(&AffineTransform::from_rows(rows).unwrap());
        let expected = unit.volume().unwrap() * scale.iter().product::<f64>();
        prop_assert!(near(moved.volume().unwrap(), expected, 1e-4));
    }
}

#[test]
fn the_hull_mesh_is_closed_and_holds_every_point() {
    let scene = vitreous::synthetic::tabletop_cans(20_000, 4);
    let mesh = vitreous::reconstruct_mesh_using_convex_hull(&scene, false).unwrap();
    let hull = scene.convex_hull().unwrap();
    assert!(mesh.is_watertight() && mesh.is_orientable());
    assert!(near(mesh.volume().unwrap(), hull.volume(), 1e-9));
    // The hull's own vertices and the points on its faces are inside
    // within the SDK's default tolerance (the plane test rounds; with a
    // tolerance of 0 some of them fall a rounding error outside).
    let inside = scene.hull_indices(&[hull], true, 0.0, 1e-9).unwrap();
    assert_eq!(inside.len(), scene.len());
    let flat = vitreous::PointCloud::new(
        (0..10)
            .map(|i| Point3::new(i as f32, (i * i) as f32, 0.0))
            .collect(),
    );
    assert!(matches!(
        vitreous::reconstruct_mesh_using_convex_hull(&flat, true),
        Err(Error::Degenerate { .. })
    ));
}

#[test]
fn the_hull_crop_checks_its_parameters() {
    let scene = vitreous::synthetic::tabletop_cans(2_000, 4);
    let can = TriangleMesh::cylinder(10.0, 10.0, 12, 1, true).unwrap();
    let crop = |meshes: &[TriangleMesh],
                poses: Option<&[[[f64; 4]; 4]]>,
                mode: &str,
                padding: f64,
                tolerance: f64| {
        match vitreous::filter_point_cloud_using_mesh_convex_hull(
            &scene, meshes, poses, mode, padding, tolerance,
        ) {
            Err(Error::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        }
    };
    let one = std::slice::from_ref(&can);
    assert_eq!(crop(one, None, "inside", 0.0, 1e-9), "mode");
    assert_eq!(
        crop(one, Some(&[IDENTITY, IDENTITY]), "include", 0.0, 1e-9),
        "transformations"
    );
    assert_eq!(crop(one, None, "include", f64::NAN, 1e-9), "padding");
    assert_eq!(crop(one, None, "include", 0.0, -1.0), "tolerance");
    let square = TriangleMesh::cuboid(1.0, 1.0, 1.0).unwrap();
    let flat = TriangleMesh::new(square.vertices()[..4].to_vec(), vec![[0, 1, 2], [1, 3, 2]]).unwrap();
    assert_eq!(crop(&[can.clone(), flat], None, "include", 0.0, 1e-9), "meshes");
    let everything =
        vitreous::filter_point_cloud_using_mesh_convex_hull(&scene, &[], None, "exclude", 0.0, 1e-9).unwrap();
    assert_eq!(everything, scene);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// A posed box's padded hull against the slow test in the box's own
    /// frame: inside when every local coordinate is within half the
    /// dimension plus the padding (which is what moving each face plane
    /// outward does to a box).
    #[test]
    fn the_hull_crop_matches_a_posed_box(
        points in prop::collection::vec(prop::array::uniform3(-6.0f32..6.0), 1..300),
        dimensions in prop::array::uniform3(0.5f64..6.0),
        angles in prop::array::uniform3(-3.0f64..3.0),
        shift in prop::array::uniform3(-2.0f64..2.0),
        padding in -0.2f64..1.0,
        include in any::<bool>(),
    ) {
        let rotation = nalgebra::Rotation3::from_euler_angles(angles[0], angles[1], angles[2]);
        let mut rows = IDENTITY;
        for row in 0..3 {
            for column in 0..3 {
                rows[row][column] = rotation[(row, column)];
            }
            rows[row][3] = shift[row];
        }
        let cloud = vitreous::PointCloud::new(points.iter().map(|&p| Point3::from(p)).collect());
        let boxed = TriangleMesh::cuboid(dimensions[0], dimensions[1], dimensions[2]).unwrap();
        let mode = if include { "include" } else { "exclude" };
        let kept = vitreous::filter_point_cloud_using_mesh_convex_hull(&cloud, &[boxed], Some(&[rows]), mode, padding, 0.0).unwrap();
        let mut expected = Vec::new();
        let mut margins = Vec::new();
        for point in cloud.positions() {
            let local = rotation.inverse() * (point.coords.cast::<f64>() - Vector3::from(shift));
            let margin = (0..3).map(|axis| local[axis].abs() - (dimensions[axis] / 2.0 + padding)).fold(f64::NEG_INFINITY, f64::max);
            margins.push(margin);
            if (margin <= 0.0) == include {
                expected.push(*point);
            }
        }
        // Points within rounding of a face may go either way.
        if margins.iter().all(|margin| margin.abs() > 1e-9) {
            prop_assert_eq!(kept.positions(), &expected[..]);
        }
    }
}
