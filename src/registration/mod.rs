//! Registration: the motion that carries a source cloud onto a target
//! cloud, and how well it fits.
//!
//! - [`centroid`]: the translation between the centroids.
//! - [`icp`]: point-to-point ICP ([`PointToPointIcp`]) and the loop every
//!   ICP shares; [`plane_icp`]: point-to-plane ICP ([`PointToPlaneIcp`])
//!   with its robust kernels.
//! - [`sampling`]: ICP from a grid of start rotations or translations.
//! - [`fgr`]: Fast Global Registration; [`teaser`]: TEASER++, with its
//!   steps in [`truncated`] (truncated least squares by voting),
//!   [`max_clique`] (the exact maximum clique) and [`robust_rotation`]
//!   (GNC-TLS); [`feature_pairs`]: the FPFH correspondences both start from.
//! - [`correspondences`]: one pass of nearest-target pairs and their sums;
//!   [`closed_form`]: the steps solved from those sums; [`motion`]: the
//!   [`Motion`] found.
//!
//! Every skill starts from an initial motion and returns the whole motion,
//! the initial one included, as the SDK's callers compose it.

/// Same-named setters for the options types, each with its doc example
/// (every options type has a `new` of one `f64`).
macro_rules! setters {
    ($type:ident: $($field:ident: $kind:ty),*) => {
        impl $type {
            $(
                #[doc = concat!("Sets [`", stringify!($type), "::", stringify!($field), "`].")]
                ///
                /// ```
                #[doc = concat!("let options = vitreous::", stringify!($type), "::new(0.02);")]
                #[doc = concat!("let value = options.", stringify!($field), ".clone();")]
                #[doc = concat!("assert_eq!(options.", stringify!($field), "(value.clone()).", stringify!($field), ", value);")]
                /// ```
                #[must_use]
                pub fn $field(mut self, $field: $kind) -> Self {
                    self.$field = $field;
                    self
                }
            )*
        }
    };
}

pub(crate) mod centroid;
pub(crate) mod closed_form;
pub(crate) mod correspondences;
pub(crate) mod feature_pairs;
pub(crate) mod fgr;
pub(crate) mod icp;
pub(crate) mod max_clique;
pub(crate) mod motion;
pub(crate) mod plane_icp;
pub(crate) mod robust_rotation;
pub(crate) mod sampling;
pub(crate) mod teaser;
pub(crate) mod truncated;

use crate::registration::motion::Motion;

/// What a registration found: the motion and how well it fits, where the
/// SDK returns a bare matrix that falls back to the identity.
///
/// `fitness` and `inlier_rmse` are Open3D's, measured at the final motion:
/// the fraction of source points with a target point within the
/// correspondence distance, and the root mean squared distance of those
/// pairs (0 without any). A caller judges the fit from them.
///
/// ```
/// use vitreous::{PointToPointIcp, synthetic};
///
/// let scene = synthetic::tabletop_cans(5_000, 1);
/// let fit = scene.register_point_to_point(&scene, &PointToPointIcp::new(5.0))?;
/// assert!(fit.fitness == 1.0 && fit.inlier_rmse < 1e-9);
/// assert!(fit.converged && fit.correspondences == scene.len());
/// # Ok::<(), vitreous::Error>(())
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Registration {
    /// The motion from source coordinates into the target's, the initial
    /// motion included.
    pub transformation: Motion,
    /// The fraction of source points with a correspondence, in `[0, 1]`.
    pub fitness: f64,
    /// The root mean squared distance of the correspondences.
    pub inlier_rmse: f64,
    /// How many source points have a correspondence.
    pub correspondences: usize,
    /// Steps taken.
    pub iterations: usize,
    /// Whether the stopping criteria were met within the iterations
    /// allowed.
    pub converged: bool,
}

impl Registration {
    /// The motion's 4x4 matrix row by row, as the SDK returns it.
    ///
    /// ```
    /// use vitreous::{PointToPointIcp, synthetic};
    ///
    /// let scene = synthetic::tabletop_cans(2_000, 1);
    /// let rows = scene.register_point_to_point(&scene, &PointToPointIcp::new(5.0))?.rows();
    /// assert_eq!(rows[3], [0.0, 0.0, 0.0, 1.0]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn rows(&self) -> [[f64; 4]; 4] {
        self.transformation.rows()
    }
}
