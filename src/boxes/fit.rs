//! Fitting an oriented box to a cloud: the PCA box of the convex hull's
//! vertices (the default), the smallest box over the hull's face
//! directions (`minimize_bbox_volume`), and flat boxes for flat clouds
//! (`use_robust_fitting`).

use nalgebra::{Matrix3, Point3, Rotation3, Unit, Vector2, Vector3};

use super::axes::{conventional, covariance, descending_axes};
use super::calipers::min_area_direction;
use super::oriented::{InOrientedBox, Obb};
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::hull::ConvexHull;
use crate::kernel::parallel;

/// How [`PointCloud::oriented_bounding_box`] fits its box, with the SDK's
/// parameter names and defaults (both off).
///
/// ```
/// let fit = vitreous::OrientedBoxFit::new().minimize_bbox_volume(true);
/// assert!(fit.minimize_bbox_volume && !fit.use_robust_fitting);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct OrientedBoxFit {
    /// Search the hull's face directions for the smallest box (slower,
    /// never larger than the default box).
    pub minimize_bbox_volume: bool,
    /// Give flat (planar, collinear or repeated) clouds a box of zero
    /// thickness instead of an error.
    pub use_robust_fitting: bool,
}

impl OrientedBoxFit {
    /// The SDK's defaults: the PCA box, flat clouds an error.
    ///
    /// ```
    /// assert_eq!(vitreous::OrientedBoxFit::new(), vitreous::OrientedBoxFit::default());
    /// ```
    #[must_use]
    pub const fn new() -> Self {
        OrientedBoxFit {
            minimize_bbox_volume: false,
            use_robust_fitting: false,
        }
    }

    /// Sets [`OrientedBoxFit::minimize_bbox_volume`].
    ///
    /// ```
    /// assert!(vitreous::OrientedBoxFit::new().minimize_bbox_volume(true).minimize_bbox_volume);
    /// ```
    #[must_use]
    pub const fn minimize_bbox_volume(mut self, minimize_bbox_volume: bool) -> Self {
        self.minimize_bbox_volume = minimize_bbox_volume;
        self
    }

    /// Sets [`OrientedBoxFit::use_robust_fitting`].
    ///
    /// ```
    /// assert!(vitreous::OrientedBoxFit::new().use_robust_fitting(true).use_robust_fitting);
    /// ```
    #[must_use]
    pub const fn use_robust_fitting(mut self, use_robust_fitting: bool) -> Self {
        self.use_robust_fitting = use_robust_fitting;
        self
    }
}

impl PointCloud {
    /// An oriented box holding every point (faces included: each point
    /// passes [`Obb::contains`], its extents measured with that test's own
    /// arithmetic).
    ///
    /// - Default: the axes of the PCA of the convex hull's vertices (as
    ///   Open3D's `get_oriented_bounding_box`, so a dense patch inside does
    ///   not tilt the box), in descending variance, signed as
    ///   [`PointCloud::principal_axes`].
    /// - `minimize_bbox_volume`: for each distinct direction of a hull face,
    ///   the smallest rectangle of the hull's vertices projected across it
    ///   (rotating calipers) times the extent along it; the smallest such
    ///   box, or the default box when that is smaller. Axes in descending
    ///   extent. It costs one 2D hull per face direction.
    /// - `use_robust_fitting`: a cloud with no volume (coplanar, collinear,
    ///   one repeated point) gets the box of the PCA of all its points,
    ///   zero thick across the flat directions (and with
    ///   `minimize_bbox_volume`, the smallest rectangle in its plane).
    ///
    /// # Errors
    /// [`Error::EmptyCloud`]; [`Error::NonFinitePoint`]; without
    /// `use_robust_fitting`, [`Error::Degenerate`] for a cloud with no
    /// volume; with `minimize_bbox_volume`, [`Error::InvalidParameter`]
    /// naming `point_cloud` for fewer than 4 distinct points (as the SDK).
    ///
    /// ```
    /// use nalgebra::{Point3, Rotation3, Vector3};
    /// use vitreous::OrientedBoxFit;
    ///
    /// let tilt = Rotation3::from_euler_angles(0.3, -0.2, 0.9);
    /// let corners: Vec<Point3<f32>> = (0..8)
    ///     .map(|i| tilt * Point3::new((i & 1) as f64 * 4.0, ((i >> 1) & 1) as f64 * 2.0, ((i >> 2) & 1) as f64))
    ///     .map(|p| p.cast::<f32>())
    ///     .collect();
    /// let cloud = vitreous::PointCloud::new(corners);
    /// let obb = cloud.oriented_bounding_box(&OrientedBoxFit::new().minimize_bbox_volume(true))?;
    /// assert!((obb.volume() - 8.0).abs() < 1e-5);
    /// assert!(cloud.positions().iter().all(|p| obb.contains(p.cast::<f64>())));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn oriented_bounding_box(&self, fit: &OrientedBoxFit) -> Result<Obb> {
        if fit.minimize_bbox_volume {
            self.check_four_distinct()?;
        }
        match self.convex_hull() {
            Ok(hull) => {
                let default = self.measured_box(pca_of(hull.vertices()), hull.vertices());
                if !fit.minimize_bbox_volume {
                    return Ok(default);
                }
                let minimal = minimal_over_faces(&hull)
                    .map(|rotation| self.measured_box(rotation, hull.vertices()))
                    .filter(|minimal| minimal.volume() < default.volume());
                Ok(minimal.unwrap_or(default))
            }
            Err(Error::Degenerate { reason, .. }) if !fit.use_robust_fitting => Err(Error::Degenerate {
                operation: "oriented bounding box",
                reason: format!("{reason} (use_robust_fitting gives a flat box)"),
            }),
            Err(Error::Degenerate { .. }) => Ok(self.flat_box(fit.minimize_bbox_volume)),
            Err(other) => Err(other),
        }
    }

    /// `Err` naming `point_cloud` unless it has four distinct positions.
    fn check_four_distinct(&self) -> Result<()> {
        let mut distinct: Vec<Point3<f32>> = Vec::with_capacity(4);
        for point in self.positions() {
            if !distinct.contains(point) {
                distinct.push(*point);
                if distinct.len() == 4 {
                    return Ok(());
                }
            }
        }
        Err(Error::parameter(
            "point_cloud",
            format!(
                "must have at least 4 distinct points with minimize_bbox_volume, got {}",
                distinct.len()
            ),
        ))
    }

    /// The box of a cloud with no volume: PCA axes of all its points, and
    /// with `minimize` the smallest rectangle in the plane of the first two.
    fn flat_box(&self, minimize: bool) -> Obb {
        let positions: Vec<Point3<f64>> = self.positions().iter().map(|p| p.cast::<f64>()).collect();
        let (_, covariance) = covariance(self.positions());
        let axes = descending_axes(&covariance);
        if minimize {
            let (u, v) = (axes.column(0).into_owned(), axes.column(1).into_owned());
            let flat: Vec<Vector2<f64>> = positions
                .iter()
                .map(|p| Vector2::new(p.coords.dot(&u), p.coords.dot(&v)))
                .collect();
            if let Some((side, _)) = min_area_direction(&flat) {
                let along = u * side.x + v * side.y;
                let across = axes.column(2).cross(&along);
                let rotation = by_descending_extent(&[along, across, axes.column(2).into()], &positions);
                return self.measured_box(rotation, &positions);
            }
        }
        self.measured_box(axes, &positions)
    }

    /// The box of `rotation` centred on the middle of `extremes` (points
    /// that include the cloud's extreme ones), its half extents the largest
    /// box coordinate of any point of the cloud, measured as
    /// [`Obb::contains`] measures.
    fn measured_box(&self, rotation: Matrix3<f64>, extremes: &[Point3<f64>]) -> Obb {
        let local: Vec<Vector3<f64>> = extremes.iter().map(|p| rotation.transpose() * p.coords).collect();
        let low = local
            .iter()
            .fold(Vector3::repeat(f64::INFINITY), |low, l| low.inf(l));
        let high = local
            .iter()
            .fold(Vector3::repeat(f64::NEG_INFINITY), |high, l| high.sup(l));
        let center = Point3::from(rotation * ((low + high) / 2.0));
        let test = InOrientedBox::new(&Obb::trusted(center, rotation, Vector3::zeros()));
        let reaches = parallel::map_chunks(self.positions(), |_, chunk| {
            chunk.iter().fold([0.0f64; 3], |reach, point| {
                let local = test.local([point.x, point.y, point.z].map(f64::from));
                std::array::from_fn(|axis| reach[axis].max(local[axis].abs()))
            })
        });
        let half = reaches.iter().fold([0.0f64; 3], |half, reach| {
            std::array::from_fn(|axis| half[axis].max(reach[axis]))
        });
        Obb::trusted(center, rotation, Vector3::from(half))
    }
}

/// The PCA axes of `points` (the hull's vertices), in f64.
fn pca_of(points: &[Point3<f64>]) -> Matrix3<f64> {
    let n = points.len() as f64;
    let mean = points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n;
    let covariance = points
        .iter()
        .map(|p| {
            let d = p.coords - mean;
            d * d.transpose()
        })
        .sum::<Matrix3<f64>>()
        / n;
    descending_axes(&covariance)
}

/// The rotation of the smallest box with a face on the plane of one of the
/// hull's faces, over each distinct face direction, polished by
/// [`polished`]; `None` for a hull whose projections span no area (cannot
/// happen for a hull with volume).
///
/// Per direction only the silhouette matters: the outline of the hull seen
/// along the direction is made of the edges between a face turned towards
/// it and one turned away, so only their vertices are projected, and the
/// far side is found by climbing the hull's vertex graph.
fn minimal_over_faces(hull: &ConvexHull) -> Option<Matrix3<f64>> {
    let normals = hull.face_normals();
    let mut directions: Vec<usize> = (0..normals.len()).collect();
    directions.sort_by(|&a, &b| {
        let (a, b) = (normals[a], normals[b]);
        a.x.total_cmp(&b.x)
            .then(a.y.total_cmp(&b.y))
            .then(a.z.total_cmp(&b.z))
    });
    directions.dedup_by(|a, b| (normals[*a] - normals[*b]).norm() < 1e-12);
    let vertices = hull.vertices();
    let edges = edges_with_faces(hull.triangles());
    let neighbours = vertex_neighbours(vertices.len(), &edges);
    let candidates = parallel::map_each(&directions, |&face| {
        let normal = normals[face];
        let top = normal.dot(&vertices[hull.triangles()[face][0] as usize].coords);
        let start = hull.triangles()[face][0] as usize;
        let bottom = climb(vertices, &neighbours, start, &-normal);
        let depth = top - normal.dot(&vertices[bottom].coords);
        let facing: Vec<bool> = normals.iter().map(|other| other.dot(&normal) > 0.0).collect();
        let u = normal.cross(&least_aligned_axis(&normal)).normalize();
        let v = normal.cross(&u);
        let outline: Vec<Vector2<f64>> = edges
            .iter()
            .filter(|edge| facing[edge.faces[0] as usize] != facing[edge.faces[1] as usize])
            .flat_map(|edge| edge.vertices)
            .map(|vertex| {
                let p = vertices[vertex as usize].coords;
                Vector2::new(p.dot(&u), p.dot(&v))
            })
            .collect();
        min_area_direction(&outline).map(|(side, area)| {
            let along = u * side.x + v * side.y;
            (area * depth, [along, normal.cross(&along), normal])
        })
    });
    let best = candidates.into_iter().flatten().fold(
        None,
        |best: Option<(f64, [Vector3<f64>; 3])>, candidate| match best {
            Some((volume, _)) if volume <= candidate.0 => best,
            _ => Some(candidate),
        },
    )?;
    Some(by_descending_extent(&polished(best.1, vertices), vertices))
}

/// The box's axes turned by ever smaller rotations about each of them while
/// that shrinks the box of `vertices`: the best face direction is not
/// always the optimum (two edges flush with its faces can do better), and
/// the descent finds the nearby minimum.
fn polished(axes: [Vector3<f64>; 3], vertices: &[Point3<f64>]) -> [Vector3<f64>; 3] {
    let volume = |rotation: &Matrix3<f64>| {
        (0..3)
            .map(|axis| {
                let column = rotation.column(axis);
                let (low, high) =
                    vertices
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), p| {
                            let along = p.coords.dot(&column);
                            (low.min(along), high.max(along))
                        });
                high - low
            })
            .product::<f64>()
    };
    let mut rotation = Matrix3::from_columns(&axes);
    let mut smallest = volume(&rotation);
    let mut step = 1e-2;
    while step > 1e-9 {
        let mut improved = false;
        for axis in 0..3 {
            for signed in [step, -step] {
                let turn = Rotation3::from_axis_angle(
                    &Unit::new_normalize(rotation.column(axis).into_owned()),
                    signed,
                );
                let turned = turn.matrix() * rotation;
                let turned_volume = volume(&turned);
                if turned_volume < smallest {
                    (rotation, smallest, improved) = (turned, turned_volume, true);
                }
            }
        }
        if !improved {
            step /= 2.0;
        }
    }
    [0, 1, 2].map(|axis| rotation.column(axis).into_owned())
}

/// An edge of the hull with its two end vertices and the faces on its sides.
struct HullEdge {
    vertices: [u32; 2],
    faces: [u32; 2],
}

/// Each undirected edge of the closed surface `triangles` once, with its
/// two faces.
fn edges_with_faces(triangles: &[[u32; 3]]) -> Vec<HullEdge> {
    let mut directed: Vec<(u32, u32, u32)> = Vec::with_capacity(3 * triangles.len());
    for (face, triangle) in triangles.iter().enumerate() {
        for corner in 0..3 {
            let (from, to) = (triangle[corner], triangle[(corner + 1) % 3]);
            directed.push((from.min(to), from.max(to), face as u32));
        }
    }
    directed.sort_unstable();
    directed
        .chunks_exact(2)
        .map(|pair| HullEdge {
            vertices: [pair[0].0, pair[0].1],
            faces: [pair[0].2, pair[1].2],
        })
        .collect()
}

/// Each vertex's neighbours along `edges`.
fn vertex_neighbours(vertex_count: usize, edges: &[HullEdge]) -> Vec<Vec<u32>> {
    let mut neighbours = vec![Vec::new(); vertex_count];
    for edge in edges {
        let [a, b] = edge.vertices;
        neighbours[a as usize].push(b);
        neighbours[b as usize].push(a);
    }
    neighbours
}

/// The vertex farthest along `direction`, walking from `start` to a better
/// neighbour while there is one: on a convex polytope the walk cannot stop
/// short of the top.
fn climb(vertices: &[Point3<f64>], neighbours: &[Vec<u32>], start: usize, direction: &Vector3<f64>) -> usize {
    let height = |vertex: usize| vertices[vertex].coords.dot(direction);
    let mut current = start;
    loop {
        let best = neighbours[current]
            .iter()
            .map(|&next| next as usize)
            .fold(
                current,
                |best, next| if height(next) > height(best) { next } else { best },
            );
        if best == current {
            return current;
        }
        current = best;
    }
}

/// The coordinate axis least aligned with `direction`, to start a basis.
fn least_aligned_axis(direction: &Vector3<f64>) -> Vector3<f64> {
    let magnitudes = direction.abs();
    if magnitudes.x <= magnitudes.y && magnitudes.x <= magnitudes.z {
        Vector3::x()
    } else if magnitudes.y <= magnitudes.z {
        Vector3::y()
    } else {
        Vector3::z()
    }
}

/// The rotation of the three orthogonal `axes` reordered by descending
/// extent of `points` along them, signed by [`conventional`].
fn by_descending_extent(axes: &[Vector3<f64>; 3], points: &[Point3<f64>]) -> Matrix3<f64> {
    let extent = |axis: &Vector3<f64>| {
        let (low, high) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), p| {
                let along = p.coords.dot(axis);
                (low.min(along), high.max(along))
            });
        high - low
    };
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| extent(&axes[b]).total_cmp(&extent(&axes[a])));
    conventional(axes[order[0]], axes[order[1]])
}
