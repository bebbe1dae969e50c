//! Setting aside the points that cannot be hull vertices before quickhull
//! sees them.
//!
//! Quickhull hands a point to a new face each time the face holding it is
//! replaced, so on a million scanned points most of its work goes to points
//! deep inside. The hull of a strided sample lies inside the true hull: a
//! point strictly inside the sample's hull is strictly inside the true one
//! and never a vertex, and leaving it out changes nothing.
//!
//! To decide that in a test or two a point, the sample hull is cut into
//! cones (tetrahedra) joining an interior point `c` to each of its
//! triangles, and the cones are indexed by the cells of a cube map centred
//! on `c`: each triangle is clipped to each cube face's pyramid of
//! directions and listed in every cell that the bounding box of its
//! projection touches (central projection keeps lines straight, so the
//! clipped polygon projects onto the polygon of its projected corners).
//! The lists are complete: whatever cone a direction is in, the cell it
//! falls in lists that cone. A point strictly below the triangles of every
//! cone its cell lists is therefore strictly below its own cone's triangle,
//! so inside that tetrahedron and inside the hull. The cells, clips and
//! boxes are widened by [`WIDENING`], far more than the rounding of a
//! point's direction once it is [`NEAR`] from the centre; nearer points,
//! whose direction cannot be trusted, are tested exactly against every cone
//! of their cell instead. A cell that lies wholly inside one cone lists
//! only that cone. Before any of that, a coarse grid of boxes wholly inside
//! the sample hull (`inner_voxels.rs`) settles most points with one lookup.

use nalgebra::{Point3, Vector3};

use super::inner_voxels::InnerVoxels;
use super::predicate::FacePlane;
use super::quickhull;
use crate::kernel::parallel;

/// Clouds smaller than this go to quickhull whole: the sample hull, its
/// index and the boxes cost a few milliseconds, which quickhull alone
/// spends on a cloud of about a hundred thousand points.
const MIN_POINTS: usize = 1 << 18;

/// One point in this many forms the sample.
const SAMPLE_STRIDE: usize = 32;

/// Cells along each side of a cube-map face.
const CELLS: usize = 64;

/// How far cells, clips and boxes are widened, in cube-face units: far
/// above the error of a point's direction once it is [`NEAR`] away from
/// the centre.
const WIDENING: f64 = 1e-7;

/// How far outside a side of a projected triangle, in twice-area units of
/// the cube face, a cell's corners must be for the cell to be left out:
/// far above the rounding of those areas, whose terms are at most a few
/// units.
const SEPARATION: f64 = 1e-12;

/// The distance from the centre, relative to the size of the coordinates,
/// below which a point's computed direction is not trusted to place it.
const NEAR: f64 = 1e-6;

/// The indices of the points that may be vertices of the hull of `points`
/// (ascending), or `None` when every point should go to quickhull: too few
/// points, or a sample that spans no volume.
pub(crate) fn candidates<P, W>(points: &[P], wide: W) -> Option<Vec<u32>>
where
    P: Sync,
    W: Fn(&P) -> Point3<f64> + Sync + Send,
{
    if points.len() < MIN_POINTS {
        return None;
    }
    candidates_sampled(points, wide, SAMPLE_STRIDE)
}

/// [`candidates`] with a sample of one point in `stride`, whatever the
/// number of points.
fn candidates_sampled<P, W>(points: &[P], wide: W, stride: usize) -> Option<Vec<u32>>
where
    P: Sync,
    W: Fn(&P) -> Point3<f64> + Sync + Send,
{
    let sample: Vec<Point3<f64>> = points.iter().step_by(stride).map(&wide).collect();
    let hull = SampleHull::new(&sample)?;
    let voxels = InnerVoxels::new(&sample, |corner| hull.strictly_contains(corner));
    let kept = parallel::map_chunks(points, |chunk_index, chunk| {
        let first = chunk_index * parallel::CHUNK_LEN;
        chunk
            .iter()
            .enumerate()
            .filter(|(_, point)| {
                let point = wide(point);
                !voxels.certainly_inside(point) && !hull.strictly_contains(point)
            })
            .map(|(offset, _)| (first + offset) as u32)
            .collect::<Vec<u32>>()
    });
    Some(kept.concat())
}

/// The hull of the sample, cut into cones from its centre and indexed by
/// the cube map, ready to say which points are strictly inside it.
struct SampleHull {
    centre: Point3<f64>,
    cones: Vec<Cone>,
    /// The triangles' planes on their own, packed: the one test most
    /// points need reads them and nothing else.
    triangle_planes: Vec<FacePlane>,
    index: CubeMap,
    /// Points nearer the centre than this take the exact cone tests.
    near: f64,
}

impl SampleHull {
    /// `None` when the sample spans no volume or its centre is not strictly
    /// inside every cone.
    fn new(sample: &[Point3<f64>]) -> Option<Self> {
        let triangles = quickhull::triangles(sample).ok()?;
        let centre = centre_of(sample, &triangles);
        let cones = triangles
            .iter()
            .map(|&triangle| Cone::new(centre, triangle.map(|vertex| sample[vertex as usize])))
            .collect::<Option<Vec<Cone>>>()?;
        let index = CubeMap::new(centre, sample, &triangles, &cones);
        let scale = sample
            .iter()
            .chain([&centre])
            .map(|point| point.coords.amax())
            .fold(0.0, f64::max);
        let triangle_planes = cones.iter().map(|cone| cone.planes[3]).collect();
        Some(SampleHull {
            centre,
            cones,
            triangle_planes,
            index,
            near: NEAR * scale,
        })
    }

    /// Whether `point` is strictly inside the sample hull, decided exactly;
    /// `false` also for the few points the index cannot place.
    fn strictly_contains(&self, point: Point3<f64>) -> bool {
        let direction = point - self.centre;
        let listed = self.index.cones_of(cell_of(direction));
        if direction.amax() > self.near {
            listed
                .iter()
                .all(|&cone| self.triangle_planes[cone as usize].height(point) < 0.0)
        } else {
            listed
                .iter()
                .any(|&cone| self.cones[cone as usize].strictly_contains(point))
        }
    }
}

/// The mean of the hull's vertices: strictly inside a hull with volume.
fn centre_of(points: &[Point3<f64>], triangles: &[[u32; 3]]) -> Point3<f64> {
    let mut vertices: Vec<u32> = triangles.iter().flatten().copied().collect();
    vertices.sort_unstable();
    vertices.dedup();
    let sum: Vector3<f64> = vertices
        .iter()
        .map(|&vertex| points[vertex as usize].coords)
        .sum();
    Point3::from(sum / vertices.len() as f64)
}

/// The tetrahedron joining the centre to one hull triangle, as four planes
/// with the tetrahedron below each: its three sides through the centre,
/// then the triangle's.
struct Cone {
    planes: [FacePlane; 4],
}

impl Cone {
    /// The cone of the outward triangle `[a, b, d]` from `centre`, or
    /// `None` when the centre is not strictly below the triangle (rounding
    /// put it outside the sample hull, which then goes unused).
    fn new(centre: Point3<f64>, [a, b, d]: [Point3<f64>; 3]) -> Option<Cone> {
        let face = FacePlane::new(a, b, d);
        if face.height(centre) >= 0.0 {
            return None;
        }
        let side = |from: Point3<f64>, to: Point3<f64>, opposite: Point3<f64>| {
            let plane = FacePlane::new(centre, from, to);
            let height = plane.height(opposite);
            if height < 0.0 {
                Some(plane)
            } else if height > 0.0 {
                Some(FacePlane::new(centre, to, from))
            } else {
                None
            }
        };
        Some(Cone {
            planes: [side(a, b, d)?, side(b, d, a)?, side(d, a, b)?, face],
        })
    }

    /// Whether `point` is strictly inside the tetrahedron, decided exactly.
    fn strictly_contains(&self, point: Point3<f64>) -> bool {
        self.planes.iter().all(|plane| plane.height(point) < 0.0)
    }

    /// Whether every direction in the convex cone spanned by `directions`
    /// (from the centre) is strictly inside this cone's three sides, with
    /// room to spare for rounding.
    fn holds_directions(&self, directions: &[Vector3<f64>]) -> bool {
        self.planes[..3].iter().all(|side| {
            directions
                .iter()
                .all(|&direction| side.clearly_below_apex(direction))
        })
    }
}

/// For each cell of a cube map around the centre, the cones whose
/// directions may cross it: every such cone, or the one that holds the
/// whole (widened) cell.
struct CubeMap {
    starts: Vec<u32>,
    cones: Vec<u32>,
}

impl CubeMap {
    fn new(centre: Point3<f64>, points: &[Point3<f64>], triangles: &[[u32; 3]], shapes: &[Cone]) -> Self {
        let mut cells: Vec<Vec<u32>> = vec![Vec::new(); 6 * CELLS * CELLS];
        for (cone, triangle) in triangles.iter().enumerate() {
            let corners = triangle.map(|vertex| points[vertex as usize] - centre);
            for face in 0..6 {
                mark(&mut cells, cone as u32, &clip_to_face(&corners, face), face);
            }
        }
        let mut starts = Vec::with_capacity(cells.len() + 1);
        let mut cones = Vec::new();
        starts.push(0);
        for (cell, mut listed) in cells.into_iter().enumerate() {
            listed.sort_unstable();
            listed.dedup();
            let corners = widened_corners(cell);
            match listed
                .iter()
                .find(|&&cone| shapes[cone as usize].holds_directions(&corners))
            {
                Some(&holding) => cones.push(holding),
                None => cones.extend(listed),
            }
            starts.push(cones.len() as u32);
        }
        CubeMap { starts, cones }
    }

    /// The cones listed for cell `cell`.
    fn cones_of(&self, cell: usize) -> &[u32] {
        &self.cones[self.starts[cell] as usize..self.starts[cell + 1] as usize]
    }
}

/// The directions through the corners of cell `cell`, pushed out by
/// [`WIDENING`] on its face.
fn widened_corners(cell: usize) -> [Vector3<f64>; 4] {
    let (face, rest) = (cell / (CELLS * CELLS), cell % (CELLS * CELLS));
    let edge = |i: usize| -1.0 + 2.0 * i as f64 / CELLS as f64;
    let (u, v) = (rest / CELLS, rest % CELLS);
    let (u0, u1) = (edge(u) - WIDENING, edge(u + 1) + WIDENING);
    let (v0, v1) = (edge(v) - WIDENING, edge(v + 1) + WIDENING);
    [(u0, v0), (u0, v1), (u1, v0), (u1, v1)].map(|(u, v)| off_face(face, u, v))
}

/// The direction through point `(u, v)` of cube face `face`.
fn off_face(face: usize, u: f64, v: f64) -> Vector3<f64> {
    let axis = face / 2;
    let mut direction = Vector3::zeros();
    direction[axis] = if face.is_multiple_of(2) { 1.0 } else { -1.0 };
    direction[(axis + 1) % 3] = u;
    direction[(axis + 2) % 3] = v;
    direction
}

/// The position of `direction` on cube face `face`, each coordinate in
/// `[-1, 1]` when the direction goes through that face.
fn on_face(direction: Vector3<f64>, face: usize) -> (f64, f64) {
    let axis = face / 2;
    let depth = direction[axis].abs();
    (
        direction[(axis + 1) % 3] / depth,
        direction[(axis + 2) % 3] / depth,
    )
}

/// The cell of `t` in `[-1, 1]` along one side of a face.
fn bin(t: f64) -> usize {
    (((t + 1.0) * 0.5 * CELLS as f64).max(0.0) as usize).min(CELLS - 1)
}

/// The cell of the cube map that `direction` falls in: the face its
/// largest component points through (the first axis on ties), and its
/// position there as [`on_face`] and [`bin`] give it, written out without
/// indexing by axis and with one division, since every point of the cloud
/// goes through it.
fn cell_of(direction: Vector3<f64>) -> usize {
    let size = direction.abs();
    let (axis, depth, u, v) = if size.x >= size.y && size.x >= size.z {
        (0, direction.x, direction.y, direction.z)
    } else if size.y >= size.z {
        (1, direction.y, direction.z, direction.x)
    } else {
        (2, direction.z, direction.x, direction.y)
    };
    if depth == 0.0 {
        return 0;
    }
    let scale = 0.5 * CELLS as f64 / depth.abs();
    let half = 0.5 * CELLS as f64;
    let face = 2 * axis + usize::from(depth < 0.0);
    let bin = |t: f64| ((t * scale + half).clamp(0.0, (CELLS - 1) as f64)) as usize;
    (face * CELLS + bin(u)) * CELLS + bin(v)
}

/// The part of the triangle `corners` (offsets from the centre) whose
/// directions go through cube face `face` widened by [`WIDENING`]: the
/// triangle clipped by the four planes through the centre that bound the
/// face's pyramid (Sutherland and Hodgman), as a convex polygon.
fn clip_to_face(corners: &[Vector3<f64>; 3], face: usize) -> Vec<Vector3<f64>> {
    let axis = face / 2;
    let sign = if face.is_multiple_of(2) { 1.0 } else { -1.0 };
    let mut polygon = corners.to_vec();
    for other in [(axis + 1) % 3, (axis + 2) % 3] {
        for side in [1.0, -1.0] {
            let keep = |d: &Vector3<f64>| sign * d[axis] * (1.0 + 2.0 * WIDENING) - side * d[other];
            polygon = clip(&polygon, keep);
            if polygon.is_empty() {
                return polygon;
            }
        }
    }
    polygon
}

/// The part of the convex `polygon` where `keep` is not negative.
fn clip(polygon: &[Vector3<f64>], keep: impl Fn(&Vector3<f64>) -> f64) -> Vec<Vector3<f64>> {
    let mut kept = Vec::with_capacity(polygon.len() + 1);
    for (index, &from) in polygon.iter().enumerate() {
        let to = polygon[(index + 1) % polygon.len()];
        let (at_from, at_to) = (keep(&from), keep(&to));
        if at_from >= 0.0 {
            kept.push(from);
        }
        if (at_from >= 0.0) != (at_to >= 0.0) {
            kept.push(from + (to - from) * (at_from / (at_from - at_to)));
        }
    }
    kept
}

/// Lists `cone` in every cell of face `face` that the projected `polygon`
/// (inside the face's widened pyramid) may touch: the cells of its bounding
/// box, less those a side of the polygon separates from it (with room for
/// rounding), all widened by [`WIDENING`].
fn mark(cells: &mut [Vec<u32>], cone: u32, polygon: &[Vector3<f64>], face: usize) {
    if polygon.is_empty() {
        return;
    }
    let mut projected: Vec<(f64, f64)> = polygon.iter().map(|&corner| on_face(corner, face)).collect();
    if projected.iter().any(|&(u, v)| !u.is_finite() || !v.is_finite()) {
        for cell in &mut cells[face * CELLS * CELLS..(face + 1) * CELLS * CELLS] {
            cell.push(cone);
        }
        return;
    }
    let twice_area: f64 = (0..projected.len())
        .map(|i| {
            let ((u0, v0), (u1, v1)) = (projected[i], projected[(i + 1) % projected.len()]);
            u0 * v1 - u1 * v0
        })
        .sum();
    if twice_area < 0.0 {
        projected.reverse();
    }
    let range = |pick: fn(&(f64, f64)) -> f64| {
        let values = projected.iter().map(pick);
        let low = values.clone().fold(f64::INFINITY, f64::min);
        let high = values.fold(f64::NEG_INFINITY, f64::max);
        bin(low - 2.0 * WIDENING)..=bin(high + 2.0 * WIDENING)
    };
    let separated = |corners: &[(f64, f64); 4]| {
        twice_area.abs() > SEPARATION
            && (0..projected.len()).any(|i| {
                let ((u0, v0), (u1, v1)) = (projected[i], projected[(i + 1) % projected.len()]);
                corners
                    .iter()
                    .all(|&(u, v)| (u1 - u0) * (v - v0) - (v1 - v0) * (u - u0) < -SEPARATION)
            })
    };
    let edge = |i: usize| -1.0 + 2.0 * i as f64 / CELLS as f64;
    for u in range(|p| p.0) {
        for v in range(|p| p.1) {
            let (u0, u1) = (edge(u) - 2.0 * WIDENING, edge(u + 1) + 2.0 * WIDENING);
            let (v0, v1) = (edge(v) - 2.0 * WIDENING, edge(v + 1) + 2.0 * WIDENING);
            if !separated(&[(u0, v0), (u0, v1), (u1, v0), (u1, v1)]) {
                cells[(face * CELLS + u) * CELLS + v].push(cone);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Checks that every point set aside is strictly inside the hull of
    /// all of `points` (exactly), and that what is kept holds the hull's
    /// vertices.
    fn assert_sets_aside_only_inner_points(points: &[Point3<f64>], stride: usize) {
        let Some(kept) = candidates_sampled(points, |&point| point, stride) else {
            return;
        };
        let full = quickhull::triangles(points).expect("the sample spans a volume, so do the points");
        let planes: Vec<FacePlane> = full
            .iter()
            .map(|triangle| {
                let [a, b, c] = triangle.map(|vertex| points[vertex as usize]);
                FacePlane::new(a, b, c)
            })
            .collect();
        for (index, &point) in points.iter().enumerate() {
            if kept.binary_search(&(index as u32)).is_err() {
                assert!(
                    planes.iter().all(|plane| plane.height(point) < 0.0),
                    "point {index} {point:?} was set aside but is not strictly inside"
                );
            }
        }
        let vertices: Vec<u32> = full.iter().flatten().copied().collect();
        assert!(vertices.iter().all(|vertex| kept.binary_search(vertex).is_ok()));
    }

    fn cloud(max_len: usize, scale: f64) -> impl Strategy<Value = Vec<Point3<f64>>> {
        prop::collection::vec(prop::array::uniform3(-1.0f64..1.0), 8..max_len).prop_map(move |points| {
            points
                .into_iter()
                .map(|[x, y, z]| Point3::new(x, y, z).map(|c| f64::from((c * scale) as f32)))
                .collect()
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn random_clouds_lose_only_inner_points(points in cloud(400, 10.0), stride in 2usize..6) {
            assert_sets_aside_only_inner_points(&points, stride);
        }

        #[test]
        fn gridded_clouds_lose_only_inner_points(
            cells in prop::collection::vec(prop::array::uniform3(0u8..4), 8..300),
            stride in 2usize..6,
        ) {
            let points: Vec<Point3<f64>> =
                cells.iter().map(|&[x, y, z]| Point3::new(f64::from(x), f64::from(y), f64::from(z))).collect();
            assert_sets_aside_only_inner_points(&points, stride);
        }

        #[test]
        fn far_from_origin_clouds_lose_only_inner_points(
            points in cloud(300, 1.0),
            offset in prop::array::uniform3(-1e5f64..1e5),
        ) {
            let moved: Vec<Point3<f64>> = points
                .iter()
                .map(|p| Point3::new(p.x + offset[0], p.y + offset[1], p.z + offset[2]).map(|c| f64::from(c as f32)))
                .collect();
            assert_sets_aside_only_inner_points(&moved, 3);
        }
    }

    #[test]
    fn points_next_to_the_centre_are_tested_exactly() {
        // The sample is the cube's corners (every fourth point), so the
        // centre is exactly the origin and the points around it are too
        // near for their direction to be trusted.
        let mut points = Vec::new();
        for corner in 0..8 {
            let sign = |bit: usize| if corner >> bit & 1 == 1 { 1.0 } else { -1.0 };
            points.push(Point3::new(sign(0), sign(1), sign(2)));
            for step in 1..4 {
                let tiny = 1e-9 * f64::from(step * corner - 7);
                points.push(Point3::new(tiny, -tiny / 3.0, tiny / 7.0));
            }
        }
        points.push(Point3::origin());
        let kept = candidates_sampled(&points, |&point| point, 4).expect("the cube spans a volume");
        assert_sets_aside_only_inner_points(&points, 4);
        assert!(kept.len() < points.len(), "the near points are inside a cone");
        assert!(
            kept.binary_search(&(points.len() as u32 - 1)).is_ok(),
            "the centre itself is kept"
        );
    }

    #[test]
    fn points_on_a_sphere_are_all_kept() {
        let points: Vec<Point3<f64>> = (0..2_000)
            .map(|i| {
                let z = 1.0 - 2.0 * (f64::from(i) + 0.5) / 2_000.0;
                let angle = f64::from(i) * 2.399_963_229_728_653;
                let ring = (1.0 - z * z).sqrt();
                Point3::new(ring * angle.cos(), ring * angle.sin(), z).map(|c| f64::from(c as f32))
            })
            .collect();
        let kept = candidates_sampled(&points, |&point| point, 8).expect("a sphere spans a volume");
        assert_sets_aside_only_inner_points(&points, 8);
        assert!(kept.len() > 1_900, "kept {}", kept.len());
    }
}
