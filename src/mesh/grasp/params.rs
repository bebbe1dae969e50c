//! The parameters of the antipodal grasp sampler, named and defaulted as
//! the SDK's `generate_grasps_using_antipodal_sampler`.

use nalgebra::Vector3;

use crate::error::{Error, Result};

/// The parameters of [`TriangleMesh::antipodal_grasps`](crate::TriangleMesh::antipodal_grasps).
/// Distances are in the mesh's units (metres in the SDK).
///
/// ```
/// use vitreous::AntipodalSampling;
///
/// let sampling = AntipodalSampling::new(50).max_pt_dist(0.08).seed(7);
/// assert_eq!((sampling.num_grasps, sampling.antipodal_thresh, sampling.max_sample_retries), (50, -0.95, 100));
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct AntipodalSampling {
    /// Grasps wanted; fewer come back when the retries run out.
    pub num_grasps: usize,
    /// The largest accepted dot product of the two contact normals, in
    /// `[-1, 1]` (more negative: more opposed). Default -0.95.
    pub antipodal_thresh: f64,
    /// The widest contact separation, `> 0`. Default 0.04.
    pub max_pt_dist: f64,
    /// The narrowest contact separation, `>= 0` and below `max_pt_dist`.
    /// Default 0.005.
    pub min_pt_dist: f64,
    /// Rejected draws allowed in all before the sampler gives up. Default 100.
    pub max_sample_retries: usize,
    /// The seed of the draws (ChaCha8). Default 42, the SDK's.
    pub seed: u64,
    /// The desired world direction of the TCP's +Z, any length but zero;
    /// `None` (the default) is the object frame's -Z (approach from above).
    /// The SDK's `alignment_axis_W`.
    pub alignment_axis_w: Option<Vector3<f64>>,
    /// Weight of the alignment cost, finite and `>= 0`. Default 20.
    pub alignment_cost_weight: f64,
    /// Weight of the contact cost, finite and `>= 0`; not both weights 0.
    /// Default 1.
    pub contact_cost_weight: f64,
    /// Side of the square contact patch whose mean normal is the contact's
    /// normal, finite and `>= 0`; 0 (the default) uses the triangle's.
    pub normal_patch_size: f64,
    /// Only grasps costing strictly less are kept, in `[0, 1]`; `None` (the
    /// default) keeps every cost.
    pub max_total_cost: Option<f64>,
    /// The least contact quality kept (1 on a flat patch), in `[0, 1]`.
    /// Default 0.
    pub min_contact_quality: f64,
    /// The largest angle between the TCP's +Z and the desired axis, in
    /// degrees, in `[0, 180]`. Default 180.
    pub max_alignment_angle_deg: f64,
}

impl AntipodalSampling {
    /// `num_grasps` grasps with the SDK's defaults for the rest.
    ///
    /// ```
    /// assert_eq!(vitreous::AntipodalSampling::new(10).seed, 42);
    /// ```
    #[must_use]
    pub fn new(num_grasps: usize) -> Self {
        Self {
            num_grasps,
            antipodal_thresh: -0.95,
            max_pt_dist: 0.04,
            min_pt_dist: 0.005,
            max_sample_retries: 100,
            seed: 42,
            alignment_axis_w: None,
            alignment_cost_weight: 20.0,
            contact_cost_weight: 1.0,
            normal_patch_size: 0.0,
            max_total_cost: None,
            min_contact_quality: 0.0,
            max_alignment_angle_deg: 180.0,
        }
    }

    pub(super) fn check(&self) -> Result<()> {
        let range = |name: &'static str, value: f64, low: f64, high: f64| {
            if value.is_finite() && (low..=high).contains(&value) {
                Ok(())
            } else {
                Err(Error::parameter(
                    name,
                    format!("must be in [{low}, {high}], got {value}"),
                ))
            }
        };
        range("antipodal_thresh", self.antipodal_thresh, -1.0, 1.0)?;
        range("max_pt_dist", self.max_pt_dist, f64::MIN_POSITIVE, f64::MAX)?;
        range("min_pt_dist", self.min_pt_dist, 0.0, f64::MAX)?;
        if self.min_pt_dist >= self.max_pt_dist {
            return Err(Error::parameter(
                "min_pt_dist",
                format!(
                    "must be below max_pt_dist {}, got {}",
                    self.max_pt_dist, self.min_pt_dist
                ),
            ));
        }
        range("alignment_cost_weight", self.alignment_cost_weight, 0.0, f64::MAX)?;
        range("contact_cost_weight", self.contact_cost_weight, 0.0, f64::MAX)?;
        if self.alignment_cost_weight == 0.0 && self.contact_cost_weight == 0.0 {
            return Err(Error::parameter(
                "contact_cost_weight",
                "and alignment_cost_weight are both 0: at least one cost weight must be positive",
            ));
        }
        range("normal_patch_size", self.normal_patch_size, 0.0, f64::MAX)?;
        if let Some(cost) = self.max_total_cost {
            range("max_total_cost", cost, 0.0, 1.0)?;
        }
        range("min_contact_quality", self.min_contact_quality, 0.0, 1.0)?;
        range(
            "max_alignment_angle_deg",
            self.max_alignment_angle_deg,
            0.0,
            180.0,
        )?;
        if let Some(axis) = self.alignment_axis_w
            && !(axis.iter().all(|c| c.is_finite()) && axis.norm() > 0.0)
        {
            return Err(Error::parameter(
                "alignment_axis_W",
                format!("must be finite and not zero, got {:?}", axis.as_slice()),
            ));
        }
        Ok(())
    }
}

macro_rules! setters {
    ($($(#[$doc:meta])* $name:ident: $type:ty),* $(,)?) => {
        impl AntipodalSampling {
            $(
                $(#[$doc])*
                #[must_use]
                pub fn $name(mut self, $name: $type) -> Self {
                    self.$name = $name;
                    self
                }
            )*
        }
    };
}

setters! {
    /// Sets [`AntipodalSampling::antipodal_thresh`].
    ///
    /// ```
    /// assert_eq!(vitreous::AntipodalSampling::new(1).antipodal_thresh(-0.9).antipodal_thresh, -0.9);
    /// ```
    antipodal_thresh: f64,
    /// Sets [`AntipodalSampling::max_pt_dist`].
    ///
    /// ```
    /// assert_eq!(vitreous::AntipodalSampling::new(1).max_pt_dist(0.1).max_pt_dist, 0.1);
    /// ```
    max_pt_dist: f64,
    /// Sets [`AntipodalSampling::min_pt_dist`].
    ///
    /// ```
    /// assert_eq!(vitreous::AntipodalSampling::new(1).min_pt_dist(0.0).min_pt_dist, 0.0);
    /// ```
    min_pt_dist: f64,
    /// Sets [`AntipodalSampling::max_sample_retries`].
    ///
    /// ```
    /// assert_eq!(vitreous::AntipodalSampling::new(1).max_sample_retries(5).max_sample_retries, 5);
    /// ```
    max_sample_retries: usize,
    /// Sets [`AntipodalSampling::seed`].
    ///
    /// ```
    /// assert_eq!(vitreous::AntipodalSampling::new(1).seed(3).seed, 3);
    /// ```
    seed: u64,
    /// Sets [`AntipodalSampling::alignment_axis_w`].
    ///
    /// ```
    /// let sideways = vitreous::AntipodalSampling::new(1).alignment_axis_w(Some(nalgebra::Vector3::x()));
    /// assert_eq!(sideways.alignment_axis_w, Some(nalgebra::Vector3::x()));
    /// ```
    alignment_axis_w: Option<Vector3<f64>>,
    /// Sets [`AntipodalSampling::alignment_cost_weight`].
    ///
    /// ```
    /// assert_eq!(vitreous::AntipodalSampling::new(1).alignment_cost_weight(0.0).alignment_cost_weight, 0.0);
    /// ```
    alignment_cost_weight: f64,
    /// Sets [`AntipodalSampling::contact_cost_weight`].
    ///
    /// ```
    /// assert_eq!(vitreous::AntipodalSampling::new(1).contact_cost_weight(2.0).contact_cost_weight, 2.0);
    /// ```
    contact_cost_weight: f64,
    /// Sets [`AntipodalSampling::normal_patch_size`].
    ///
    /// ```
    /// assert_eq!(vitreous::AntipodalSampling::new(1).normal_patch_size(0.01).normal_patch_size, 0.01);
    /// ```
    normal_patch_size: f64,
    /// Sets [`AntipodalSampling::max_total_cost`].
    ///
    /// ```
    /// assert_eq!(vitreous::AntipodalSampling::new(1).max_total_cost(Some(0.5)).max_total_cost, Some(0.5));
    /// ```
    max_total_cost: Option<f64>,
    /// Sets [`AntipodalSampling::min_contact_quality`].
    ///
    /// ```
    /// assert_eq!(vitreous::AntipodalSampling::new(1).min_contact_quality(0.9).min_contact_quality, 0.9);
    /// ```
    min_contact_quality: f64,
    /// Sets [`AntipodalSampling::max_alignment_angle_deg`].
    ///
    /// ```
    /// assert_eq!(vitreous::AntipodalSampling::new(1).max_alignment_angle_deg(30.0).max_alignment_angle_deg, 30.0);
    /// ```
    max_alignment_angle_deg: f64,
}
