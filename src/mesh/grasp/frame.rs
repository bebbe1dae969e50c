//! The tool-centre-point frame of a grasp and its costs.

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// The TCP frame of the contacts `first` and `second` (UR style): origin at
/// their midpoint, +Y from `first` to `second` (the fingers close along
/// it), +Z the approach, `desired` (unit) made square to +Y, and +X = Y x Z;
/// with the angle in radians between +Z and `desired`. When `desired` is
/// along +Y, +Z is the world axis least along +Y made square to it.
pub(super) fn tcp_frame(
    first: &Point3<f64>,
    second: &Point3<f64>,
    desired: &Vector3<f64>,
) -> (Isometry3<f64>, f64) {
    let closing = (second - first).normalize();
    let approach = (desired - closing * closing.dot(desired))
        .try_normalize(1e-9)
        .unwrap_or_else(|| {
            let helper = [Vector3::x(), Vector3::y(), Vector3::z()]
                .into_iter()
                .min_by(|a, b| a.dot(&closing).abs().total_cmp(&b.dot(&closing).abs()))
                .expect("three axes");
            (helper - closing * closing.dot(&helper)).normalize()
        });
    let x = closing.cross(&approach);
    let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, closing, approach]));
    let origin = Point3::from((first.coords + second.coords) * 0.5);
    let pose = Isometry3::from_parts(
        Translation3::from(origin.coords),
        UnitQuaternion::from_rotation_matrix(&rotation),
    );
    let angle = approach.dot(desired).clamp(-1.0, 1.0).acos();
    (pose, angle)
}

/// A grasp's cost in `[0, 1]`, lower better: the weighted mean of its
/// alignment cost (the approach's angle from the desired axis over 180
/// degrees) and its contact cost (how far the normals are from opposing:
/// `(1 + n1·n2) / 2`, 0 when exactly opposed, and one minus the product of
/// the contacts' qualities, halved each).
pub(super) fn cost(alignment_angle: f64, normals_dot: f64, qualities: [f64; 2], weights: [f64; 2]) -> f64 {
    let alignment = alignment_angle / std::f64::consts::PI;
    let contact = 0.5 * (0.5 * (1.0 + normals_dot)) + 0.5 * (1.0 - qualities[0] * qualities[1]);
    ((weights[0] * alignment + weights[1] * contact) / (weights[0] + weights[1])).clamp(0.0, 1.0)
}
