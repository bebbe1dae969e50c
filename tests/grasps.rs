//! The antipodal grasp sampler on a box and a cylinder, whose valid grasps
//! are known: every grasp antipodal within the threshold, inside the width
//! range, on the surface, with a right-handed TCP frame at the contacts'
//! midpoint; poses follow `w_T_object`; seeded; every limit honoured;
//! bad parameters refused by name.

use nalgebra::{Matrix3, Point3, Rotation3, Vector3};
use proptest::prelude::*;
use vitreous::{AffineTransform, AntipodalSampling, Error, Grasp, IDENTITY, TriangleMesh};

/// The TCP frame's axes are orthonormal and right-handed, its origin the
/// contacts' midpoint, +Y from the first contact to the second.
fn frame_holds(grasp: &Grasp) -> bool {
    let rotation: Matrix3<f64> = grasp.pose.rotation.to_rotation_matrix().into_inner();
    let closing = (grasp.contacts[1] - grasp.contacts[0]).normalize();
    let midpoint = Point3::from((grasp.contacts[0].coords + grasp.contacts[1].coords) / 2.0);
    (rotation.transpose() * rotation - Matrix3::identity()).norm() < 1e-9
        && (rotation.determinant() - 1.0).abs() < 1e-9
        && (rotation.column(1) - closing).norm() < 1e-9
        && (grasp.pose.translation.vector - midpoint.coords).norm() < 1e-12
}

fn sample(mesh: &TriangleMesh, pose: &AffineTransform, sampling: &AntipodalSampling) -> Vec<Grasp> {
    mesh.antipodal_grasps(pose, sampling).unwrap()
}

#[test]
fn a_box_is_grasped_across_its_only_side_that_fits() {
    let block = TriangleMesh::cuboid(0.03, 0.06, 0.08).unwrap();
    let grasps = sample(
        &block,
        &AffineTransform::identity(),
        &AntipodalSampling::new(40).max_sample_retries(5_000),
    );
    assert_eq!(grasps.len(), 40);
    for grasp in &grasps {
        assert!((grasp.width() - 0.03).abs() < 1e-9);
        assert!(grasp.contacts.iter().all(|c| (c.x.abs() - 0.015).abs() < 1e-9));
        assert!(grasp.normals[0].dot(&grasp.normals[1]) <= -0.95);
        assert!(frame_holds(grasp));
        // The default approach is the object's -Z, square to the x closing.
        let approach = grasp.pose.rotation * Vector3::z();
        assert!((approach - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-9);
        assert!(grasp.alignment_angle_deg < 1e-6);
    }
    assert!(grasps.windows(2).all(|pair| pair[0].cost <= pair[1].cost));
}

#[test]
fn a_cylinder_is_grasped_across_its_axis() {
    let (radius, height) = (0.01, 0.1);
    let can = TriangleMesh::cylinder(radius, height, 60, 4, true).unwrap();
    let grasps = sample(
        &can,
        &AffineTransform::identity(),
        &AntipodalSampling::new(30).max_sample_retries(5_000),
    );
    assert_eq!(grasps.len(), 30);
    let apothem = radius * (std::f64::consts::PI / 60.0).cos();
    for grasp in &grasps {
        assert!((grasp.width() - 2.0 * apothem).abs() < 1e-6, "{}", grasp.width());
        assert!(grasp.contacts.iter().all(|c| c.z.abs() < height / 2.0 + 1e-9));
        // Along a facet's normal the closing line passes the axis within
        // half a facet.
        let half_facet = radius * (std::f64::consts::PI / 60.0).sin();
        assert!(grasp.pose.translation.vector.xy().norm() <= half_facet + 1e-9);
        assert!(frame_holds(grasp));
    }
}

#[test]
fn poses_follow_the_object_into_the_world() {
    let block = TriangleMesh::cuboid(0.03, 0.05, 0.07).unwrap();
    let rotation = Rotation3::from_euler_angles(0.3, -0.7, 1.1);
    let mut rows = IDENTITY;
    for r in 0..3 {
        for c in 0..3 {
            rows[r][c] = rotation[(r, c)];
        }
        rows[r][3] = [0.4, -0.2, 0.9][r];
    }
    let pose = AffineTransform::from_rows(rows).unwrap();
    let sampling = AntipodalSampling::new(10).max_sample_retries(2_000);
    let local = sample(&block, &AffineTransform::identity(), &sampling);
    let world = sample(&block, &pose, &sampling);
    assert_eq!(local.len(), world.len());
    // The same draws, though costs equal in the object's frame may order
    // differently after rounding in the world's.
    for l in &local {
        let w = world
            .iter()
            .find(|w| (pose.apply(l.contacts[0]) - w.contacts[0]).norm() < 1e-9)
            .expect("the same grasp in the world");
        assert!((pose.apply(l.contacts[1]) - w.contacts[1]).norm() < 1e-9);
        let moved = rotation * (l.pose.rotation * Vector3::z());
        assert!(
            (moved - w.pose.rotation * Vector3::z()).norm() < 1e-9,
            "the default approach is the object's -Z"
        );
    }
}

#[test]
fn draws_are_seeded() {
    let can = TriangleMesh::cylinder(0.012, 0.08, 40, 2, true).unwrap();
    let run = |seed| {
        sample(
            &can,
            &AffineTransform::identity(),
            &AntipodalSampling::new(8).seed(seed).max_sample_retries(1_000),
        )
    };
    assert_eq!(run(42), run(42));
    assert_ne!(run(42), run(43));
}

#[test]
fn every_limit_is_honoured() {
    let ball = TriangleMesh::sphere(0.015, 40).unwrap();
    let base = AntipodalSampling::new(30).max_sample_retries(3_000);
    let identity = AffineTransform::identity();
    let cheap = sample(&ball, &identity, &base.clone().max_total_cost(Some(0.3)));
    assert!(!cheap.is_empty() && cheap.iter().all(|g| g.cost < 0.3));
    let upright = sample(&ball, &identity, &base.clone().max_alignment_angle_deg(20.0));
    assert!(!upright.is_empty() && upright.iter().all(|g| g.alignment_angle_deg <= 20.0));
    let sideways = base.clone().alignment_axis_w(Some(Vector3::new(3.0, 0.0, 0.0)));
    let along_x = sample(&ball, &identity, &sideways.max_alignment_angle_deg(10.0));
    assert!(along_x.iter().all(|g| (g.pose.rotation * Vector3::z()).x > 0.98));
    let patched = sample(&ball, &identity, &base.clone().normal_patch_size(0.01));
    assert!(
        patched
            .iter()
            .all(|g| g.contact_quality < 1.0 && g.contact_quality > 0.9)
    );
    let strict = sample(
        &ball,
        &identity,
        &base
            .clone()
            .normal_patch_size(0.01)
            .min_contact_quality(0.999_999),
    );
    assert!(strict.is_empty(), "a curved patch is never flat");
    let tight = sample(&ball, &identity, &base.clone().antipodal_thresh(-0.999_999));
    assert!(
        tight
            .iter()
            .all(|g| g.normals[0].dot(&g.normals[1]) <= -0.999_999)
    );
    let narrow = sample(&ball, &identity, &base.clone().max_pt_dist(0.02));
    assert!(narrow.is_empty(), "a 3 cm ball does not fit a 2 cm opening");
    let none = sample(
        &ball,
        &identity,
        &base.clone().max_pt_dist(0.02).max_sample_retries(0),
    );
    assert!(none.is_empty());
}

#[test]
fn bad_parameters_are_refused_by_name() {
    let block = TriangleMesh::cuboid(0.03, 0.03, 0.03).unwrap();
    let named =
        |sampling: AntipodalSampling| match block.antipodal_grasps(&AffineTransform::identity(), &sampling) {
            Err(Error::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
    let base = AntipodalSampling::new(1);
    assert_eq!(named(base.clone().antipodal_thresh(-1.5)), "antipodal_thresh");
    assert_eq!(named(base.clone().max_pt_dist(0.0)), "max_pt_dist");
    assert_eq!(named(base.clone().min_pt_dist(-0.1)), "min_pt_dist");
    assert_eq!(named(base.clone().min_pt_dist(0.04)), "min_pt_dist");
    assert_eq!(
        named(base.clone().alignment_cost_weight(f64::NAN)),
        "alignment_cost_weight"
    );
    assert_eq!(
        named(base.clone().alignment_cost_weight(0.0).contact_cost_weight(0.0)),
        "contact_cost_weight"
    );
    assert_eq!(named(base.clone().normal_patch_size(-1.0)), "normal_patch_size");
    assert_eq!(named(base.clone().max_total_cost(Some(1.5))), "max_total_cost");
    assert_eq!(
        named(base.clone().min_contact_quality(2.0)),
        "min_contact_quality"
    );
    assert_eq!(
        named(base.clone().max_alignment_angle_deg(181.0)),
        "max_alignment_angle_deg"
    );
    assert_eq!(
        named(base.clone().alignment_axis_w(Some(Vector3::zeros()))),
        "alignment_axis_W"
    );
    let flat = TriangleMesh::new(vec![Point3::origin(); 3], vec![[0, 1, 2]]).unwrap();
    assert!(matches!(
        flat.antipodal_grasps(&AffineTransform::identity(), &base),
        Err(Error::InvalidParameter { name: "mesh", .. })
    ));
    let mut singular = IDENTITY;
    singular[2][2] = 0.0;
    let sdk = vitreous::generate_grasps_using_antipodal_sampler(
        &block, 1, singular, -0.95, 0.04, 0.005, 100, None, None, 20.0, 1.0, 0.0, None, 0.0, 180.0,
    );
    assert!(sdk.is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// On any box in any pose, every grasp is antipodal within the
    /// threshold, inside the width range, with both contacts on the box's
    /// surface and a proper TCP frame.
    #[test]
    fn grasps_on_posed_boxes_are_valid(
        sides in prop::array::uniform3(0.01..0.06f64),
        angles in prop::array::uniform3(-3.0..3.0f64),
        shift in prop::array::uniform3(-1.0..1.0f64),
        seed in 0u64..1_000,
    ) {
        let block = TriangleMesh::cuboid(sides[0], sides[1], sides[2]).unwrap();
        let rotation = Rotation3::from_euler_angles(angles[0], angles[1], angles[2]);
        let mut rows = IDENTITY;
        for r in 0..3 {
            for c in 0..3 {
                rows[r][c] = rotation[(r, c)];
            }
            rows[r][3] = shift[r];
        }
        let pose = AffineTransform::from_rows(rows).unwrap();
        let sampling = AntipodalSampling::new(10).seed(seed).max_sample_retries(300);
        let grasps = block.antipodal_grasps(&pose, &sampling).unwrap();
        let fits = sides.iter().any(|&s| (0.005..=0.04).contains(&s));
        prop_assert!(!fits || !grasps.is_empty());
        let inverse = pose.inverse();
        for grasp in &grasps {
            prop_assert!(grasp.normals[0].dot(&grasp.normals[1]) <= -0.95);
            prop_assert!((0.005 - 1e-9..=0.04 + 1e-9).contains(&grasp.width()));
            prop_assert!(frame_holds(grasp));
            for contact in &grasp.contacts {
                let local = inverse.apply(*contact);
                let gap = (0..3).map(|a| (local[a].abs() - sides[a] / 2.0).abs()).fold(f64::INFINITY, f64::min);
                prop_assert!(gap < 1e-9, "a contact {gap} off the surface");
                prop_assert!((0..3).all(|a| local[a].abs() <= sides[a] / 2.0 + 1e-9));
            }
        }
    }
}
