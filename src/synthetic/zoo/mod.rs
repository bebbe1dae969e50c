//! Six kinds of scene that stress a point-cloud kernel in different ways,
//! for benches that must hold beyond one friendly scene: uneven density,
//! isolated points, empty space between dense parts, coordinates far from
//! the origin.

mod bin_picking;
mod depth_camera;
mod far_floor;
mod lidar;
mod object_scan;
mod uniform_cube;

use nalgebra::{Point3, Vector3};

use crate::cloud::PointCloud;

/// A kind of scene, generated at any size from a seed with positions,
/// normals (those of the surface each point samples, random for outliers)
/// and colours, in millimetres.
///
/// ```
/// use vitreous::synthetic::Scene;
///
/// for scene in Scene::ALL {
///     let cloud = scene.generate(2_000, 1);
///     assert_eq!(cloud.len(), 2_000, "{}", scene.name());
///     assert!(cloud.normals().is_some() && cloud.colors().is_some());
/// }
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scene {
    /// A depth camera's view of cans on a table, in scan order (row by row),
    /// noise along the viewing rays growing with the square of the depth,
    /// and 3% flying pixels: points anywhere along their ray from well in
    /// front of the surface to behind it, above and below the table.
    DepthCamera,
    /// One or more sweeps of a 64-ring spinning lidar 1.8 m above a street:
    /// ground, buildings, cars and a pole out to 120 m, so that the density
    /// falls by orders of magnitude with range, plus sparse far returns up
    /// to 250 m; in firing order.
    Lidar,
    /// An object scan (the engine parts of [`super::engine_parts`], about
    /// 500 mm across) with 5% outliers up to 25 m away, mixed into the
    /// scan order.
    ObjectScan,
    /// 400 small parts (spheres 12 to 30 mm across) scattered through a
    /// 600 x 400 x 300 mm bin, mostly empty space; part by part.
    BinPicking,
    /// Uniform in a cube of 1 m, in random order.
    UniformCube,
    /// A floor 20 m square, slightly tilted, with 1 mm noise, about
    /// 100 m from the origin on every axis, in random order: f32 keeps
    /// about 8 micrometres there.
    FarFloor,
}

impl Scene {
    /// Every scene, in the order benches report them.
    pub const ALL: [Scene; 6] = [
        Scene::DepthCamera,
        Scene::Lidar,
        Scene::ObjectScan,
        Scene::BinPicking,
        Scene::UniformCube,
        Scene::FarFloor,
    ];

    /// A short name for reports.
    ///
    /// ```
    /// assert_eq!(vitreous::synthetic::Scene::FarFloor.name(), "far-floor");
    /// ```
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Scene::DepthCamera => "depth-camera",
            Scene::Lidar => "lidar",
            Scene::ObjectScan => "object-scan",
            Scene::BinPicking => "bin-picking",
            Scene::UniformCube => "uniform-cube",
            Scene::FarFloor => "far-floor",
        }
    }

    /// The scene with `points` points from `seed`: the same bytes for the
    /// same arguments on every platform (see the [module](super)).
    ///
    /// ```
    /// use vitreous::synthetic::Scene;
    ///
    /// let once = Scene::Lidar.generate(5_000, 3);
    /// let again = Scene::Lidar.generate(5_000, 3);
    /// assert_eq!(once.positions(), again.positions());
    /// ```
    #[must_use]
    pub fn generate(self, points: usize, seed: u64) -> PointCloud {
        match self {
            Scene::DepthCamera => depth_camera::generate(points, seed),
            Scene::Lidar => lidar::generate(points, seed),
            Scene::ObjectScan => object_scan::generate(points, seed),
            Scene::BinPicking => bin_picking::generate(points, seed),
            Scene::UniformCube => uniform_cube::generate(points, seed),
            Scene::FarFloor => far_floor::generate(points, seed),
        }
    }
}

/// Points with their normals and colours, as a scene generates them.
struct ScenePoints {
    positions: Vec<Point3<f32>>,
    normals: Vec<Vector3<f32>>,
    colors: Vec<[u8; 3]>,
}

impl ScenePoints {
    fn with_capacity(points: usize) -> Self {
        ScenePoints {
            positions: Vec::with_capacity(points),
            normals: Vec::with_capacity(points),
            colors: Vec::with_capacity(points),
        }
    }

    fn len(&self) -> usize {
        self.positions.len()
    }

    fn push(&mut self, position: [f64; 3], normal: [f64; 3], color: [f64; 3]) {
        self.positions.push(Point3::from(position.map(|v| v as f32)));
        self.normals.push(Vector3::from(normal.map(|v| v as f32)));
        self.colors
            .push(color.map(|channel| channel.round().clamp(0.0, 255.0) as u8));
    }

    fn into_cloud(self) -> PointCloud {
        PointCloud::from_parts(self.positions, Some(self.normals), Some(self.colors))
            .expect("one attribute per position")
    }
}
