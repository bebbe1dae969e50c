//! The right-hand side of the fit: the samples' normals splatted into a
//! vector field on the grid's edges, then its (negated) divergence at the
//! nodes.

use super::domain::Samples;
use super::lattice::Lattice;

/// The quadratic B-spline's weights at the lattice points `c - 1`, `c`,
/// `c + 1` around the nearest one `c` to `coordinate`.
fn quadratic_weights(coordinate: f64) -> (isize, [f64; 3]) {
    let nearest = coordinate.round();
    let f = coordinate - nearest;
    let weights = [
        0.5 * (0.5 - f) * (0.5 - f),
        0.75 - f * f,
        0.5 * (0.5 + f) * (0.5 + f),
    ];
    (nearest as isize, weights)
}

/// Adds `Gᵀ V` to `sums`, the nodes of `lattice`, where `V` is the
/// field the indicator's gradient should match: minus each sample's
/// weighted normal (the indicator is 1 inside, 0 outside), splatted with the
/// quadratic B-spline onto the edges of each axis (an x edge joins node
/// `(i, j, k)` to `(i + 1, j, k)` and sits at its middle), and `G` the
/// difference along each edge. Serial in sample order, so the sums are
/// the same bytes on any thread count.
pub(super) fn add_divergence(samples: &Samples, lattice: Lattice, sums: &mut [f32]) {
    let strides = [1, lattice.row(), lattice.plane()];
    for (point, normal) in samples.points.iter().zip(&samples.normals) {
        for axis in 0..3 {
            let mut shifted = *point;
            shifted[axis] -= 0.5;
            let splats = shifted.map(quadratic_weights);
            for (dz, wz) in splats[2].1.iter().enumerate() {
                for (dy, wy) in splats[1].1.iter().enumerate() {
                    for (dx, wx) in splats[0].1.iter().enumerate() {
                        let value = -normal[axis] * wx * wy * wz;
                        let start = [
                            splats[0].0 + dx as isize - 1,
                            splats[1].0 + dy as isize - 1,
                            splats[2].0 + dz as isize - 1,
                        ];
                        let start = (0..3).map(|a| start[a] as usize * strides[a]).sum::<usize>();
                        sums[start + strides[axis]] += value as f32;
                        sums[start] -= value as f32;
                    }
                }
            }
        }
    }
}
