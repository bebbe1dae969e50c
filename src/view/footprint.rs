//! The rectangle a cloud covers on a plane: how the pictures and the Rerun
//! logging draw a plane "sized to the cloud".

use nalgebra::Vector3;

use crate::cloud::PointCloud;
use crate::plane::{Plane, in_plane_axes};

/// Points sampled (at most) to find a footprint.
const SAMPLES: usize = 50_000;

/// The cloud's extent along two orthonormal in-plane axes.
pub(crate) struct Footprint {
    origin: Vector3<f64>,
    axes: [Vector3<f64>; 2],
    low: [f64; 2],
    high: [f64; 2],
}

impl Footprint {
    /// The footprint of `cloud` on `plane`, or `None` for an empty cloud.
    pub(crate) fn of(plane: &Plane, cloud: &PointCloud) -> Option<Footprint> {
        let normal = plane.normal();
        let axes = in_plane_axes(&normal);
        let origin = -plane.offset() * normal;
        let (mut low, mut high) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for point in cloud
            .positions()
            .iter()
            .step_by(cloud.len().div_ceil(SAMPLES).max(1))
        {
            let d = point.coords.cast::<f64>() - origin;
            for k in 0..2 {
                low[k] = low[k].min(d.dot(&axes[k]));
                high[k] = high[k].max(d.dot(&axes[k]));
            }
        }
        low[0].is_finite().then_some(Footprint {
            origin,
            axes,
            low,
            high,
        })
    }

    /// The point at fractions `(s, t)` in [0, 1] of the rectangle's two sides.
    pub(crate) fn at(&self, s: f64, t: f64) -> Vector3<f64> {
        let a = self.low[0] + s * (self.high[0] - self.low[0]);
        let b = self.low[1] + t * (self.high[1] - self.low[1]);
        self.origin + self.axes[0] * a + self.axes[1] * b
    }

    /// The longer side's length.
    pub(crate) fn size(&self) -> f64 {
        (self.high[0] - self.low[0]).max(self.high[1] - self.low[1])
    }
}
