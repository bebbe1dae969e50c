//! A coarse grid of boxes known to lie inside a convex hull: most points of
//! a cloud are deep inside its hull, and finding a point's box and reading
//! one flag costs less than any plane test.
//!
//! A box is inside when its eight corners are strictly inside (the hull is
//! convex, so the whole box is). The corners are f64 values stored per axis,
//! and a point counts as in a box only after comparing it with those very
//! values, so the rounding of the box lookup can only send a point to the
//! slower test, never misplace it.

use nalgebra::Point3;

use crate::kernel::parallel;

/// Boxes in the grid: enough that most boxes of a scan's hull are wholly
/// inside, few enough that deciding their corners stays a small part of
/// the pass.
const BOXES: usize = 1 << 15;

/// The boxes over the bounding box of a point set, with which of them are
/// strictly inside its hull.
pub(super) struct InnerVoxels {
    low: [f64; 3],
    inverse_size: [f64; 3],
    /// The box boundaries along each axis: `counts[axis] + 1` values.
    planes: [Vec<f64>; 3],
    counts: [usize; 3],
    inside: Vec<bool>,
}

impl InnerVoxels {
    /// The grid over the bounding box of `points` (finite, not empty), its
    /// boxes as near cubes, `strictly_inside` deciding each corner.
    pub(super) fn new(
        points: &[Point3<f64>],
        strictly_inside: impl Fn(Point3<f64>) -> bool + Sync + Send,
    ) -> Self {
        let boxes = BOXES;
        let mut low = [f64::INFINITY; 3];
        let mut high = [f64::NEG_INFINITY; 3];
        for point in points {
            for axis in 0..3 {
                low[axis] = low[axis].min(point[axis]);
                high[axis] = high[axis].max(point[axis]);
            }
        }
        let extent = [0, 1, 2].map(|axis| (high[axis] - low[axis]).max(f64::MIN_POSITIVE));
        let volume: f64 = extent.iter().product();
        // Near cubes of the volume's share per box; a flat set rounds its
        // thin axis up to one box, so the side grows until the grid fits.
        let mut side = (volume / boxes as f64).cbrt();
        let mut counts;
        loop {
            counts = extent.map(|length| ((length / side).floor() as usize).clamp(1, boxes));
            if counts.iter().product::<usize>() <= boxes {
                break;
            }
            side *= 1.05;
        }
        let planes = [0, 1, 2].map(|axis| {
            (0..=counts[axis])
                .map(|i| low[axis] + extent[axis] * i as f64 / counts[axis] as f64)
                .collect::<Vec<f64>>()
        });
        let corners: Vec<[usize; 3]> = (0..=counts[0])
            .flat_map(|x| (0..=counts[1]).flat_map(move |y| (0..=counts[2]).map(move |z| [x, y, z])))
            .collect();
        let corner_inside = parallel::map_collect(&corners, |&[x, y, z]| {
            strictly_inside(Point3::new(planes[0][x], planes[1][y], planes[2][z]))
        });
        let corner =
            |x: usize, y: usize, z: usize| corner_inside[(x * (counts[1] + 1) + y) * (counts[2] + 1) + z];
        let inside = (0..counts[0])
            .flat_map(|x| (0..counts[1]).flat_map(move |y| (0..counts[2]).map(move |z| [x, y, z])))
            .map(|[x, y, z]| (0..8).all(|c| corner(x + (c & 1), y + (c >> 1 & 1), z + (c >> 2 & 1))))
            .collect();
        InnerVoxels {
            low,
            inverse_size: [0, 1, 2].map(|axis| counts[axis] as f64 / extent[axis]),
            planes,
            counts,
            inside,
        }
    }

    /// Whether `point` lies in a box strictly inside the hull (`false`
    /// when it is not, or when rounding left its box in doubt).
    #[inline]
    pub(super) fn certainly_inside(&self, point: Point3<f64>) -> bool {
        let mut at = [0usize; 3];
        for axis in 0..3 {
            let position = (point[axis] - self.low[axis]) * self.inverse_size[axis];
            if position.is_nan() || position < 0.0 {
                return false;
            }
            let box_index = (position as usize).min(self.counts[axis] - 1);
            let planes = &self.planes[axis];
            if !(planes[box_index] <= point[axis] && point[axis] <= planes[box_index + 1]) {
                return false;
            }
            at[axis] = box_index;
        }
        self.inside[(at[0] * self.counts[1] + at[1]) * self.counts[2] + at[2]]
    }
}
