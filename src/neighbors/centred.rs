//! Coordinates centred on the cloud's centroid: the grids and the tree
//! measure f32 distances between centred points, so a cloud far from the
//! origin (coordinates around 1e5) loses no precision to its offset.

use nalgebra::{Point3, Vector3};

use crate::cloud::mean_of;
use crate::error::Result;
use crate::kernel::bounds::bounding_box;
use crate::kernel::parallel;

/// A cloud's positions less their f64 centroid, rounded once to f32.
pub(crate) struct Centred {
    /// The centred points, in input order.
    pub(crate) points: Vec<[f32; 3]>,
    /// The centred bounding box's low corner.
    pub(crate) low: [f64; 3],
    /// The centred bounding box's high corner.
    pub(crate) high: [f64; 3],
    /// The centroid subtracted.
    pub(crate) centroid: Vector3<f64>,
}

impl Centred {
    /// The centred copy of `positions` (not empty).
    ///
    /// # Errors
    /// [`Error::NonFinitePoint`](crate::Error::NonFinitePoint) for the first
    /// non-finite position.
    pub(crate) fn of(positions: &[Point3<f32>]) -> Result<Self> {
        let (low, high) = bounding_box(positions)?;
        let centroid = mean_of(positions, |p| p.coords.cast::<f64>());
        let points = parallel::map_collect(positions, |p| {
            (p.coords.cast::<f64>() - centroid).cast::<f32>().into()
        });
        Ok(Centred {
            points,
            low: [0, 1, 2].map(|axis| low[axis] - centroid[axis]),
            high: [0, 1, 2].map(|axis| high[axis] - centroid[axis]),
            centroid,
        })
    }
}

/// `point` in the frame centred on `centroid`, rounded once to f32: how a
/// query meets the points [`Centred::of`] centred.
pub(crate) fn centre(centroid: &Vector3<f64>, point: Point3<f64>) -> [f32; 3] {
    (point.coords - centroid).cast::<f32>().into()
}
