//! The SDK's antipodal grasp sampler.

use nalgebra::Vector3;

use crate::error::Result;
use crate::mesh::TriangleMesh;
use crate::mesh::grasp::AntipodalSampling;
use crate::transform::AffineTransform;

/// What [`generate_grasps_using_antipodal_sampler`] returns, as the SDK:
/// the TCP poses in the world (row-major 4x4), their costs (`scores`, in
/// `[0, 1]`, lower better) and, per grasp, its two contacts then their two
/// normals, in the world (`antipodal_candidates`).
pub type AntipodalGrasps = (Vec<[[f64; 4]; 4]>, Vec<f64>, Vec<[[f64; 3]; 4]>);

/// The SDK's `generate_grasps_using_antipodal_sampler`:
/// [`TriangleMesh::antipodal_grasps`] (see it for the draw, the tests and
/// the cost, which the SDK leaves undefined) with the SDK's parameters and
/// defaults (`antipodal_thresh` -0.95, `max_pt_dist` 0.04, `min_pt_dist`
/// 0.005, `max_sample_retries` 100, `seed` 42 when `None`, the approach
/// from above, weights 20 and 1, no patch, no cost limit, quality 0, 180
/// degrees). Grasps come back cheapest first.
///
/// # Errors
/// As [`TriangleMesh::antipodal_grasps`]; `w_T_object` not an invertible
/// affine matrix.
///
/// ```
/// let can = vitreous::create_cylinder_mesh(0.015, 0.1, 40, 4, true, 1e-6, vitreous::IDENTITY, true)?;
/// let (poses, scores, candidates) = vitreous::generate_grasps_using_antipodal_sampler(
///     &can, 5, vitreous::IDENTITY, -0.95, 0.04, 0.005, 1_000, None, None, 20.0, 1.0, 0.0, None, 0.0, 180.0,
/// )?;
/// assert_eq!((poses.len(), scores.len(), candidates.len()), (5, 5, 5));
/// assert!(scores.windows(2).all(|pair| pair[0] <= pair[1]));
/// # Ok::<(), vitreous::Error>(())
/// ```
#[allow(clippy::too_many_arguments, non_snake_case)]
pub fn generate_grasps_using_antipodal_sampler(
    mesh: &TriangleMesh,
    num_grasps: usize,
    w_T_object: [[f64; 4]; 4],
    antipodal_thresh: f64,
    max_pt_dist: f64,
    min_pt_dist: f64,
    max_sample_retries: usize,
    seed: Option<u64>,
    alignment_axis_W: Option<[f64; 3]>,
    alignment_cost_weight: f64,
    contact_cost_weight: f64,
    normal_patch_size: f64,
    max_total_cost: Option<f64>,
    min_contact_quality: f64,
    max_alignment_angle_deg: f64,
) -> Result<AntipodalGrasps> {
    let pose = AffineTransform::from_rows(w_T_object)?;
    let sampling = AntipodalSampling::new(num_grasps)
        .antipodal_thresh(antipodal_thresh)
        .max_pt_dist(max_pt_dist)
        .min_pt_dist(min_pt_dist)
        .max_sample_retries(max_sample_retries)
        .seed(seed.unwrap_or(42))
        .alignment_axis_w(alignment_axis_W.map(Vector3::from))
        .alignment_cost_weight(alignment_cost_weight)
        .contact_cost_weight(contact_cost_weight)
        .normal_patch_size(normal_patch_size)
        .max_total_cost(max_total_cost)
        .min_contact_quality(min_contact_quality)
        .max_alignment_angle_deg(max_alignment_angle_deg);
    let grasps = mesh.antipodal_grasps(&pose, &sampling)?;
    let poses = grasps.iter().map(|grasp| grasp.pose_rows()).collect();
    let scores = grasps.iter().map(|grasp| grasp.cost).collect();
    let candidates = grasps
        .iter()
        .map(|grasp| {
            let [p1, p2] = grasp.contacts.map(|p| [p.x, p.y, p.z]);
            let [n1, n2] = grasp.normals.map(|n| [n.x, n.y, n.z]);
            [p1, p2, n1, n2]
        })
        .collect();
    Ok((poses, scores, candidates))
}
