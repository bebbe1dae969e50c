//! FPFH by its definition (Open3D's `ComputePairFeatures`,
//! `ComputeSPFHFeature` and `ComputeFPFHFeature`, written out plainly in
//! f64), from given neighbour lists: the reference of `tests/fpfh.rs` and
//! of `benches/features.rs`.

use std::f64::consts::PI;

use nalgebra::Vector3;
use rayon::prelude::*;

/// Open3D's pair features `[theta, alpha, phi]`, literally (the acos
/// comparison included).
pub fn pair_features(p1: Vector3<f64>, n1: Vector3<f64>, p2: Vector3<f64>, n2: Vector3<f64>) -> [f64; 3] {
    let d = p2 - p1;
    let norm = d.norm();
    if norm == 0.0 {
        return [0.0; 3];
    }
    let (c1, c2) = (n1.dot(&d) / norm, n2.dot(&d) / norm);
    let (u, t, d, phi) = if c1.abs().acos() > c2.abs().acos() {
        (n2, n1, -d, -c2)
    } else {
        (n1, n2, d, c1)
    };
    let v = d.cross(&u);
    if v.norm() == 0.0 {
        return [0.0; 3];
    }
    let v = v.normalize();
    [u.cross(&v).dot(&t).atan2(u.dot(&t)), v.dot(&t), phi]
}

fn bin(value: f64, low: f64, width: f64) -> usize {
    ((11.0 * (value - low) / width).floor()).clamp(0.0, 10.0) as usize
}

/// Every point's FPFH from its other neighbours `lists[i]`.
pub fn fpfh_of_lists(
    positions: &[Vector3<f64>],
    normals: &[Vector3<f64>],
    lists: &[Vec<usize>],
) -> Vec<[f64; 33]> {
    let spfh: Vec<[f64; 33]> = lists
        .par_iter()
        .enumerate()
        .map(|(i, near)| {
            let mut h = [0.0; 33];
            for &j in near {
                let [theta, alpha, phi] = pair_features(positions[i], normals[i], positions[j], normals[j]);
                let increment = 100.0 / near.len() as f64;
                h[bin(theta, -PI, 2.0 * PI)] += increment;
                h[11 + bin(alpha, -1.0, 2.0)] += increment;
                h[22 + bin(phi, -1.0, 2.0)] += increment;
            }
            h
        })
        .collect();
    lists
        .par_iter()
        .enumerate()
        .map(|(i, near)| {
            let mut h = [0.0; 33];
            if near.is_empty() {
                return h;
            }
            let mut sums = [0.0; 3];
            for &j in near {
                let d2 = (positions[j] - positions[i]).norm_squared();
                if d2 == 0.0 {
                    continue;
                }
                for bin in 0..33 {
                    h[bin] += spfh[j][bin] / d2;
                    sums[bin / 11] += spfh[j][bin] / d2;
                }
            }
            for bin in 0..33 {
                let scale = if sums[bin / 11] == 0.0 {
                    0.0
                } else {
                    100.0 / sums[bin / 11]
                };
                h[bin] = h[bin] * scale + spfh[i][bin];
            }
            h
        })
        .collect()
}
