//! Antipodal grasps on a mesh: contact pairs whose normals oppose, within
//! the gripper's opening, as tool-centre-point poses in the world
//! (`params.rs` the parameters, `surface.rs` the posed triangles, draws and
//! rays, `frame.rs` the TCP frame and the cost).

mod frame;
mod params;
mod surface;

pub use params::AntipodalSampling;

use nalgebra::{Isometry3, Point3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::TriangleMesh;
use crate::error::{Error, Result};
use crate::transform::AffineTransform;
use surface::WorldSurface;

/// One grasp: the TCP pose in the world and what it stands on.
///
/// ```
/// use vitreous::{AffineTransform, AntipodalSampling, TriangleMesh};
///
/// let block = TriangleMesh::cuboid(0.03, 0.06, 0.06)?;
/// let grasps = block.antipodal_grasps(&AffineTransform::identity(), &AntipodalSampling::new(5).max_sample_retries(500))?;
/// let first = &grasps[0];
/// assert!((first.width() - 0.03).abs() < 1e-9, "only the 3 cm side fits the 4 cm opening");
/// assert_eq!(first.pose_rows()[3], [0.0, 0.0, 0.0, 1.0]);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    /// The TCP in the world: origin at the contacts' midpoint, +Y from the
    /// first contact to the second, +Z the approach, +X = Y x Z.
    pub pose: Isometry3<f64>,
    /// In `[0, 1]`, lower better (see [`AntipodalSampling`]'s weights).
    pub cost: f64,
    /// The two contacts, in the world.
    pub contacts: [Point3<f64>; 2],
    /// Their outward normals (the patch normals when
    /// `normal_patch_size > 0`), in the world.
    pub normals: [Vector3<f64>; 2],
    /// The lower of the two contacts' qualities.
    pub contact_quality: f64,
    /// The angle between the approach and the desired axis, in degrees.
    pub alignment_angle_deg: f64,
}

impl Grasp {
    /// The distance between the contacts: the opening the grasp needs.
    ///
    /// ```
    /// use vitreous::{AffineTransform, AntipodalSampling, TriangleMesh};
    /// let can = TriangleMesh::cylinder(0.01, 0.1, 40, 4, true)?;
    /// let grasps = can.antipodal_grasps(&AffineTransform::identity(), &AntipodalSampling::new(3).max_sample_retries(1_000))?;
    /// assert!(grasps.iter().all(|g| (0.019..=0.0201).contains(&g.width())));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn width(&self) -> f64 {
        (self.contacts[1] - self.contacts[0]).norm()
    }

    /// The pose as a row-major 4x4 matrix.
    ///
    /// ```
    /// use vitreous::{AffineTransform, AntipodalSampling, TriangleMesh};
    /// let block = TriangleMesh::cuboid(0.02, 0.1, 0.1)?;
    /// let grasp = &block.antipodal_grasps(&AffineTransform::identity(), &AntipodalSampling::new(1).max_sample_retries(100))?[0];
    /// assert!(grasp.pose_rows()[0][3].abs() < 0.05);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn pose_rows(&self) -> [[f64; 4]; 4] {
        let matrix = self.pose.to_homogeneous();
        std::array::from_fn(|row| std::array::from_fn(|column| matrix[(row, column)]))
    }
}

impl TriangleMesh {
    /// Antipodal grasps on the mesh posed by `w_t_object` (the SDK's
    /// `w_T_object`), drawn from one ChaCha8 stream of `sampling.seed`, so
    /// the same mesh, pose and parameters give the same grasps. Each draw
    /// takes a point uniform by area on the posed surface and casts a ray
    /// from it along its triangle's inward normal; the nearest other
    /// triangle it crosses is the second contact, so the closing line
    /// runs through the solid only. A pair is kept when its separation is
    /// within `[min_pt_dist, max_pt_dist]`, the dot product of its normals
    /// at most `antipodal_thresh`, both contact qualities at least
    /// `min_contact_quality`, the approach within `max_alignment_angle_deg`
    /// of the desired axis, its cost below `max_total_cost` and its
    /// contacts not those of a grasp already kept. The draws stop at
    /// `num_grasps` grasps or at rejection number `max_sample_retries + 1`;
    /// the grasps come back cheapest first (ties in draw order).
    ///
    /// The mesh must be closed and oriented outward for the rays to find
    /// the far side; rays that escape are rejections. Each ray is tested
    /// against every triangle.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the parameter out of range (see
    /// [`AntipodalSampling`]), or `mesh` when no triangle has area.
    ///
    /// ```
    /// use vitreous::{AffineTransform, AntipodalSampling, TriangleMesh};
    ///
    /// let can = TriangleMesh::cylinder(0.015, 0.12, 40, 4, true)?;
    /// let grasps = can.antipodal_grasps(&AffineTransform::identity(), &AntipodalSampling::new(10).max_sample_retries(2_000))?;
    /// assert_eq!(grasps.len(), 10);
    /// assert!(grasps.iter().all(|g| g.normals[0].dot(&g.normals[1]) <= -0.95));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn antipodal_grasps(
        &self,
        w_t_object: &AffineTransform,
        sampling: &AntipodalSampling,
    ) -> Result<Vec<Grasp>> {
        sampling.check()?;
        let surface = WorldSurface::new(self, w_t_object)
            .ok_or_else(|| Error::parameter("mesh", "has no triangle of any area to grasp"))?;
        let desired = match sampling.alignment_axis_w {
            Some(axis) => axis.normalize(),
            None => (w_t_object.apply(Point3::new(0.0, 0.0, -1.0)) - w_t_object.apply(Point3::origin()))
                .normalize(),
        };
        let weights = [sampling.alignment_cost_weight, sampling.contact_cost_weight];
        let mut rng = ChaCha8Rng::seed_from_u64(sampling.seed);
        let (mut grasps, mut rejections): (Vec<Grasp>, usize) = (Vec::new(), 0);
        while grasps.len() < sampling.num_grasps {
            match draw(&surface, &mut rng, &desired, weights, sampling) {
                Some(grasp)
                    if !grasps
                        .iter()
                        .any(|kept| same_contacts(kept, &grasp, surface.epsilon)) =>
                {
                    grasps.push(grasp);
                }
                _ => {
                    rejections += 1;
                    if rejections > sampling.max_sample_retries {
                        break;
                    }
                }
            }
        }
        grasps.sort_by(|a, b| a.cost.total_cmp(&b.cost));
        Ok(grasps)
    }
}

/// One draw: a grasp, or `None` when a test rejects it.
fn draw(
    surface: &WorldSurface,
    rng: &mut ChaCha8Rng,
    desired: &Vector3<f64>,
    weights: [f64; 2],
    sampling: &AntipodalSampling,
) -> Option<Grasp> {
    let first = surface.sample(rng);
    let (width, second) = surface.cast(&first.point, &-first.normal, first.triangle)?;
    if !(sampling.min_pt_dist..=sampling.max_pt_dist).contains(&width) {
        return None;
    }
    let (first_normal, first_quality) = surface.patch_normal(&first, sampling.normal_patch_size);
    let (second_normal, second_quality) = surface.patch_normal(&second, sampling.normal_patch_size);
    let normals_dot = first_normal.dot(&second_normal);
    let contact_quality = first_quality.min(second_quality);
    if normals_dot > sampling.antipodal_thresh || contact_quality < sampling.min_contact_quality {
        return None;
    }
    let (pose, angle) = frame::tcp_frame(&first.point, &second.point, desired);
    let alignment_angle_deg = angle.to_degrees();
    if alignment_angle_deg > sampling.max_alignment_angle_deg {
        return None;
    }
    let cost = frame::cost(angle, normals_dot, [first_quality, second_quality], weights);
    if sampling.max_total_cost.is_some_and(|most| cost >= most) {
        return None;
    }
    Some(Grasp {
        pose,
        cost,
        contacts: [first.point, second.point],
        normals: [first_normal, second_normal],
        contact_quality,
        alignment_angle_deg,
    })
}

/// Whether two grasps stand on the same two contacts (in either order).
fn same_contacts(a: &Grasp, b: &Grasp, epsilon: f64) -> bool {
    let near = |p: &Point3<f64>, q: &Point3<f64>| (p - q).norm() <= epsilon;
    (near(&a.contacts[0], &b.contacts[0]) && near(&a.contacts[1], &b.contacts[1]))
        || (near(&a.contacts[0], &b.contacts[1]) && near(&a.contacts[1], &b.contacts[0]))
}
