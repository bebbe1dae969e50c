//! The minimum-area rectangle of points in a plane: their 2D convex hull
//! (Andrew's monotone chain) and rotating calipers over its edges (the
//! smallest rectangle has a side on a hull edge: Freeman and Shapira 1975).
//!
//! Only the rectangle's direction is used: the box's extents are measured
//! afterwards on every point, so the approximate f64 orientation tests here
//! can make a box slightly less tight, never one that misses a point.

use nalgebra::Vector2;

/// The unit direction of the side of the smallest-area rectangle holding
/// `points`, and that area; `None` when they span no area.
pub(crate) fn min_area_direction(points: &[Vector2<f64>]) -> Option<(Vector2<f64>, f64)> {
    let hull = convex_polygon(points);
    if hull.len() < 3 {
        return None;
    }
    let n = hull.len();
    let along = |i: usize, edge: &Vector2<f64>| hull[i % n].dot(edge);
    let mut best: Option<(Vector2<f64>, f64)> = None;
    let (mut far, mut high, mut low) = (1, 1, 1);
    for i in 0..n {
        let edge = (hull[(i + 1) % n] - hull[i]).normalize();
        let inward = Vector2::new(-edge.y, edge.x);
        let height = |j: usize| (hull[j % n] - hull[i]).dot(&inward);
        if i == 0 {
            low = (0..n)
                .min_by(|&a, &b| along(a, &edge).total_cmp(&along(b, &edge)))
                .unwrap_or(0);
        }
        for _ in 0..n {
            if along(far + 1, &edge) >= along(far, &edge) {
                far += 1;
            } else {
                break;
            }
        }
        for _ in 0..n {
            if height(high + 1) >= height(high) {
                high += 1;
            } else {
                break;
            }
        }
        for _ in 0..n {
            if along(low + 1, &edge) <= along(low, &edge) {
                low += 1;
            } else {
                break;
            }
        }
        let area = (along(far, &edge) - along(low, &edge)) * height(high);
        if best.is_none_or(|(_, smallest)| area < smallest) {
            best = Some((edge, area));
        }
    }
    best.filter(|&(_, area)| area > 0.0)
}

/// The convex polygon of `points`, counter-clockwise, collinear points
/// dropped.
fn convex_polygon(points: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let turn = |o: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>| (a - o).perp(&(b - o));
    let mut hull: Vec<Vector2<f64>> = Vec::with_capacity(2 * sorted.len());
    for pass in [&sorted[..], &sorted.iter().rev().copied().collect::<Vec<_>>()[..]] {
        let start = hull.len();
        for point in pass {
            while hull.len() >= start + 2 && turn(&hull[hull.len() - 2], &hull[hull.len() - 1], point) <= 0.0
            {
                hull.pop();
            }
            hull.push(*point);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rotated_rectangle_is_found_with_its_area() {
        let (cos, sin) = (0.3f64.cos(), 0.3f64.sin());
        let mut points = Vec::new();
        for i in 0..=20 {
            for j in 0..=10 {
                let (x, y) = (i as f64 * 0.2, j as f64 * 0.1);
                points.push(Vector2::new(cos * x - sin * y, sin * x + cos * y));
            }
        }
        let (direction, area) = min_area_direction(&points).unwrap();
        assert!((area - 4.0).abs() < 1e-9, "{area}");
        let cross = direction.perp(&Vector2::new(cos, sin)).abs();
        let dot = direction.dot(&Vector2::new(cos, sin)).abs();
        assert!(cross < 1e-9 || dot < 1e-9, "{direction:?}");
    }

    #[test]
    fn collinear_points_span_no_area() {
        let points: Vec<Vector2<f64>> = (0..10).map(|i| Vector2::new(i as f64, 2.0 * i as f64)).collect();
        assert!(min_area_direction(&points).is_none());
    }
}
