//! Before/after pictures of a skill (feature `render`): the input on the
//! left, the output on the right, from one camera; points in their own colours
//! (or coloured by height), the plane as a green rectangle sized to the cloud
//! and its normal as a red arrow, optionally the points' normals as short
//! lines, or a mesh as shaded triangles, a title and point (or triangle)
//! count on each half.
//!
//! Points are splatted into a depth buffer, so a million points render in a
//! few tens of milliseconds.
//!
//! ```
//! use vitreous::render::{View, render_before_after};
//! use vitreous::{Plane, synthetic};
//!
//! let scene = synthetic::engine_parts(5_000, 1);
//! let floor = Plane::from_coefficients([0.0, 0.0, 1.0, 0.0])?;
//! let flat = scene.project_onto_plane(&floor, None)?;
//! let picture = render_before_after(
//!     &View::new("Input", &scene).with_plane(floor),
//!     &View::new("Projected", &flat),
//!     800,
//!     400,
//! );
//! assert_eq!(picture.width(), 800);
//! # Ok::<(), vitreous::Error>(())
//! ```

mod canvas;

use nalgebra::{Point3, Vector3};

pub use canvas::Picture;

use crate::cloud::PointCloud;
use crate::mesh::TriangleMesh;
use crate::plane::{Plane, in_plane_axes};
use crate::view::colors::{NORMAL_RED, PLANE_GREEN};
use crate::view::footprint::Footprint;

/// Height of the title band at the top of each half, in pixels.
const TITLE_BAND: usize = 56;

/// Normals drawn at most: more would hide the points.
const NORMAL_LINES: usize = 1500;

/// A drawn normal's length, as a fraction of the cloud's diagonal.
const NORMAL_LENGTH: f64 = 0.03;

/// One half of a picture: a titled cloud, optionally with a plane.
///
/// ```
/// use vitreous::{Plane, render::View, synthetic};
///
/// let cloud = synthetic::engine_parts(500, 1);
/// let view = View::new("parts", &cloud).with_plane(Plane::from_coefficients([0.0, 0.0, 1.0, 0.0])?);
/// let picture = vitreous::render::render_before_after(&view, &view, 320, 160);
/// assert_eq!(picture.width(), 320);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct View<'a> {
    title: &'a str,
    cloud: &'a PointCloud,
    plane: Option<Plane>,
    normal_lines: bool,
    mesh: Option<&'a TriangleMesh>,
}

impl<'a> View<'a> {
    /// `cloud` under the title `title`.
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::default();
    /// let view = vitreous::render::View::new("empty", &cloud);
    /// # let _ = view;
    /// ```
    #[must_use]
    pub fn new(title: &'a str, cloud: &'a PointCloud) -> Self {
        View {
            title,
            cloud,
            plane: None,
            normal_lines: false,
            mesh: None,
        }
    }

    /// The same view drawing `mesh` as triangles shaded by how squarely
    /// they face the camera (in the vertices' colours where the mesh has
    /// them), instead of the cloud's points; the cloud still frames the
    /// camera, so pass the mesh's vertices or the cloud it was made from.
    ///
    /// ```
    /// use vitreous::{PointCloud, TriangleMesh, render::View};
    ///
    /// let ring = TriangleMesh::torus(1.0, 0.3, 40, 20)?;
    /// let vertices = PointCloud::new(ring.vertices().to_vec());
    /// let view = View::new("torus", &vertices).with_mesh(&ring);
    /// let picture = vitreous::render::render_before_after(&view, &view, 320, 160);
    /// let drawn = (0..160).flat_map(|x| (60..160).map(move |y| (x, y)));
    /// assert!(drawn.filter(|&(x, y)| picture.pixel(x, y) != [250, 250, 250]).count() > 1_000);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn with_mesh(mut self, mesh: &'a TriangleMesh) -> Self {
        self.mesh = Some(mesh);
        self
    }

    /// The same view with the cloud's normals drawn as short lines from
    /// their points (on an even sample of the points; nothing without
    /// normals).
    ///
    /// ```
    /// let scene = vitreous::synthetic::tabletop_cans(2_000, 1);
    /// let view = vitreous::render::View::new("normals", &scene).with_normal_lines();
    /// let picture = vitreous::render::render_before_after(&view, &view, 320, 160);
    /// assert_eq!(picture.width(), 320);
    /// ```
    #[must_use]
    pub fn with_normal_lines(mut self) -> Self {
        self.normal_lines = true;
        self
    }

    /// The same view with `plane` drawn in it (and used as the camera's up).
    ///
    /// ```
    /// let cloud = vitreous::PointCloud::default();
    /// let plane = vitreous::Plane::from_coefficients([0.0, 0.0, 1.0, 0.0])?;
    /// let view = vitreous::render::View::new("floor", &cloud).with_plane(plane);
    /// # let _ = view;
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn with_plane(mut self, plane: Plane) -> Self {
        self.plane = Some(plane);
        self
    }
}

/// `before` on the left and `after` on the right, `width` x `height` pixels
/// in all, seen by one camera framing both clouds.
///
/// ```
/// let cloud = vitreous::synthetic::tabletop_cans(2_000, 1);
/// let view = vitreous::render::View::new("cans", &cloud);
/// let picture = vitreous::render::render_before_after(&view, &view, 640, 320);
/// assert_eq!(picture.height(), 320);
/// ```
#[must_use]
pub fn render_before_after(before: &View<'_>, after: &View<'_>, width: usize, height: usize) -> Picture {
    let mut picture = Picture::new(width.max(2), height.max(TITLE_BAND + 2));
    let camera = Camera::framing(&[before, after], width / 2, height.saturating_sub(TITLE_BAND));
    for (half, view) in [before, after].into_iter().enumerate() {
        let left = half * (width / 2);
        match view.mesh {
            Some(mesh) => draw_mesh(&mut picture, &camera, mesh, left),
            None => draw_points(&mut picture, &camera, view.cloud, left),
        }
        if let Some(plane) = view.plane {
            draw_plane(&mut picture, &camera, &plane, view.cloud, left);
        }
        if view.normal_lines {
            draw_normals(&mut picture, &camera, view.cloud, left);
        }
        picture.text(left + 12, 6, view.title, true);
        let count = match view.mesh {
            Some(mesh) => format!("{} triangles", thousands(mesh.triangle_count())),
            None => format!("{} points", thousands(view.cloud.len())),
        };
        picture.text(left + 12, 30, &count, false);
    }
    for y in 0..picture.height() {
        picture.splat(
            (width / 2) as f32,
            y as f32 + 0.5,
            f32::NEG_INFINITY,
            1,
            [200, 200, 200],
        );
    }
    picture
}

/// A perspective camera looking at the clouds' centre from above and aside.
struct Camera {
    eye: Vector3<f64>,
    right: Vector3<f64>,
    up: Vector3<f64>,
    forward: Vector3<f64>,
    focal: f64,
    centre_x: f64,
    centre_y: f64,
    up_axis: Vector3<f64>,
    height_range: (f64, f64),
}

impl Camera {
    fn framing(views: &[&View<'_>], width: usize, height: usize) -> Camera {
        let up_axis = views
            .iter()
            .find_map(|v| v.plane)
            .map_or(Vector3::z(), |plane| plane.normal());
        let (low, high) = bounds(views.iter().map(|v| v.cloud));
        let centre = (low + high) / 2.0;
        let radius = ((high - low).norm() / 2.0).max(1e-9);
        let [side, depth] = in_plane_axes(&up_axis);
        let eye = centre + (up_axis * 0.75 + side * 0.45 - depth * 0.85).normalize() * radius * 2.6;
        let forward = (centre - eye).normalize();
        let right = forward.cross(&up_axis).normalize();
        let up = right.cross(&forward);
        let heights = views
            .iter()
            .flat_map(|v| {
                v.cloud
                    .positions()
                    .iter()
                    .step_by(v.cloud.len().div_ceil(20_000).max(1))
            })
            .map(|p| p.coords.cast::<f64>().dot(&up_axis));
        let height_range = heights.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), h| {
            (a.min(h), b.max(h))
        });
        Camera {
            eye,
            right,
            up,
            forward,
            // The frame's half-size at the eye's distance of 2.6 radii holds 0.9 radii.
            focal: (width.min(height) as f64 / 2.0) * 2.6 / 1.1,
            centre_x: width as f64 / 2.0,
            centre_y: TITLE_BAND as f64 + height as f64 / 2.0,
            up_axis,
            height_range,
        }
    }

    /// `(x, y, depth)` of `point` on a half whose left edge is at x = 0.
    fn project(&self, point: &Vector3<f64>) -> Option<[f32; 3]> {
        let v = point - self.eye;
        let depth = v.dot(&self.forward);
        if depth <= 1e-9 {
            return None;
        }
        let x = self.centre_x + self.focal * v.dot(&self.right) / depth;
        let y = self.centre_y - self.focal * v.dot(&self.up) / depth;
        Some([x as f32, y as f32, depth as f32])
    }

    /// A colour for a point without one: blue (low) to red (high) along the up axis.
    fn height_color(&self, point: &Vector3<f64>) -> [u8; 3] {
        let (low, high) = self.height_range;
        let t = ((point.dot(&self.up_axis) - low) / (high - low).max(1e-12)).clamp(0.0, 1.0);
        let ramp = |a: f64, b: f64, s: f64| (a + (b - a) * s).round() as u8;
        if t < 0.5 {
            let s = t * 2.0;
            [ramp(40.0, 60.0, s), ramp(80.0, 190.0, s), ramp(200.0, 90.0, s)]
        } else {
            let s = (t - 0.5) * 2.0;
            [ramp(60.0, 230.0, s), ramp(190.0, 80.0, s), ramp(90.0, 40.0, s)]
        }
    }
}

fn draw_points(picture: &mut Picture, camera: &Camera, cloud: &PointCloud, left: usize) {
    let size = if cloud.len() > 300_000 { 1 } else { 2 };
    for (index, point) in cloud.positions().iter().enumerate() {
        let p = point.coords.cast::<f64>();
        if let Some([x, y, depth]) = camera.project(&p) {
            if x < 0.0 || x >= camera.centre_x as f32 * 2.0 {
                continue;
            }
            let color = cloud
                .colors()
                .map_or_else(|| camera.height_color(&p), |colors| colors[index]);
            picture.splat(x + left as f32, y, depth, size, color);
        }
    }
}

/// Light falls from over the camera's shoulder: this much of the shade
/// is ambient, the rest by how squarely a triangle faces the light.
const AMBIENT: f64 = 0.3;

/// The mesh's triangles, nearest over farthest, each shaded by the cosine
/// between its normal and the light (both sides lit, so open meshes read).
fn draw_mesh(picture: &mut Picture, camera: &Camera, mesh: &TriangleMesh, left: usize) {
    let light = (camera.up * 0.5 - camera.forward + camera.right * 0.3).normalize();
    let columns = (left, left + camera.centre_x as usize * 2);
    let colors = mesh.vertex_colors();
    for triangle in mesh.triangles() {
        let world = mesh.corners(*triangle);
        let Some(normal) = mesh.doubled_normal(*triangle).try_normalize(0.0) else {
            continue;
        };
        let projected = world.map(|p| camera.project(&p));
        let [Some(a), Some(b), Some(c)] = projected else {
            continue;
        };
        let base = colors.map_or([150.0, 170.0, 200.0], |colors| {
            let sum = triangle.iter().fold([0.0; 3], |sum, &v| {
                let rgb = colors[v as usize];
                [0, 1, 2].map(|k| sum[k] + f64::from(rgb[k]))
            });
            sum.map(|s| s / 3.0)
        });
        let shade = AMBIENT + (1.0 - AMBIENT) * normal.dot(&light).abs();
        let color = base.map(|channel| (channel * shade).round().clamp(0.0, 255.0) as u8);
        let shift = |p: [f32; 3]| [p[0] + left as f32, p[1], p[2]];
        picture.fill_triangle([shift(a), shift(b), shift(c)], columns, color);
    }
}

/// The plane as a green rectangle covering the cloud's footprint on it, with
/// grid lines, and its normal as a red arrow from the centre.
fn draw_plane(picture: &mut Picture, camera: &Camera, plane: &Plane, cloud: &PointCloud, left: usize) {
    let Some(footprint) = Footprint::of(plane, cloud) else {
        return;
    };
    let offset = |p: [f32; 3]| [p[0] + left as f32, p[1], p[2]];
    let mut segment = |p: Vector3<f64>, q: Vector3<f64>, width: usize, color: [u8; 3]| {
        if let (Some(p), Some(q)) = (camera.project(&p), camera.project(&q)) {
            picture.line(offset(p), offset(q), width, color);
        }
    };
    for k in 0..=4 {
        let t = f64::from(k) / 4.0;
        let (width, color) = if k == 0 || k == 4 {
            (3, PLANE_GREEN)
        } else {
            (1, [120, 200, 140])
        };
        segment(footprint.at(t, 0.0), footprint.at(t, 1.0), width, color);
        segment(footprint.at(0.0, t), footprint.at(1.0, t), width, color);
    }
    let normal = plane.normal();
    let side = footprint.at(1.0, 0.5) - footprint.at(0.0, 0.5);
    let side = side.try_normalize(0.0).unwrap_or(Vector3::x());
    let centre = footprint.at(0.5, 0.5);
    let length = 0.3 * footprint.size();
    let tip = centre + normal * length;
    segment(centre, tip, 3, NORMAL_RED);
    for across in [side, -side] {
        segment(
            tip,
            tip - normal * length * 0.2 + across * length * 0.1,
            3,
            NORMAL_RED,
        );
    }
}

/// An even sample of the cloud's normals as short lines from their points.
fn draw_normals(picture: &mut Picture, camera: &Camera, cloud: &PointCloud, left: usize) {
    let Some(normals) = cloud.normals() else {
        return;
    };
    let (low, high) = bounds(std::iter::once(cloud));
    let length = (high - low).norm() * NORMAL_LENGTH;
    let stride = cloud.len().div_ceil(NORMAL_LINES).max(1);
    for (point, normal) in cloud.positions().iter().zip(normals).step_by(stride) {
        let from = point.coords.cast::<f64>();
        let to = from + normal.cast::<f64>() * length;
        if let (Some(p), Some(q)) = (camera.project(&from), camera.project(&to)) {
            // Over the points: a normal is a mark on the surface, not part of it.
            let shift = |p: [f32; 3]| [p[0] + left as f32, p[1], 0.0];
            picture.line(shift(p), shift(q), 1, NORMAL_RED);
        }
    }
}

/// The component-wise bounds of every finite position of `clouds`.
fn bounds<'a>(clouds: impl Iterator<Item = &'a PointCloud>) -> (Vector3<f64>, Vector3<f64>) {
    let mut low = Vector3::repeat(f64::INFINITY);
    let mut high = Vector3::repeat(f64::NEG_INFINITY);
    for cloud in clouds {
        for point in cloud
            .positions()
            .iter()
            .filter(|p| crate::kernel::finite::is_finite(p))
        {
            let p: Point3<f64> = point.cast();
            low = low.inf(&p.coords);
            high = high.sup(&p.coords);
        }
    }
    if low.x.is_finite() {
        (low, high)
    } else {
        (Vector3::zeros(), Vector3::repeat(1.0))
    }
}

/// `n` with thousands separators.
fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}
