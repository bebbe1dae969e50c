//! Screened Poisson surface reconstruction (Kazhdan and Hoppe 2013) on a
//! regular grid: the box of the cube that holds the samples and their
//! areas (`domain.rs`, `lattice.rs`), their normals splatted into a vector
//! field (`field.rs`), the indicator function whose gradient best fits it
//! while vanishing at the samples solved by multigrid (`multigrid.rs`,
//! `screening.rs`, `smoothing.rs`, `coarsest.rs`), its level set at the
//! samples' mean value extracted by marching tetrahedra (`tetrahedra.rs`),
//! and vertices far from every sample trimmed when asked (`trim.rs`).

mod coarsest;
mod domain;
mod field;
mod lattice;
mod multigrid;
mod screening;
mod smoothing;
mod tetrahedra;
mod trim;

use super::TriangleMesh;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};

/// The deepest grid [`PointCloud::poisson_surface`] builds: 2^8 cells a
/// side, up to 17 million nodes (fewer when the points are flatter than
/// a cube), each holding about eight f32 values while the solve runs.
/// Each level deeper multiplies the nodes by eight.
pub const MAX_POISSON_DEPTH: u32 = 8;

/// The coarsest depth: the grid keeps three empty cells around the points,
/// which needs eight cells a side.
const MIN_DEPTH: u32 = 3;

/// The parameters of [`PointCloud::poisson_surface`], named as the SDK's
/// `reconstruct_mesh_using_poisson` names them, plus the two it hides: the
/// screening weight and the density trimming.
///
/// ```
/// use vitreous::PoissonSurface;
///
/// let params = PoissonSurface::new().octree_depth(6).density_trim(0.1);
/// assert_eq!((params.octree_depth, params.scale_factor, params.point_weight), (6, 1.05, 4.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PoissonSurface {
    /// The grid has 2^`octree_depth` cells a side over the reconstruction
    /// cube: the resolution an adaptive octree of that depth has at its
    /// finest. Along each axis the grid keeps only the eighths of the cube
    /// that hold the points with three cells to spare, so a flat scene
    /// solves on a slab of the cube with the cube's cells. 3 to
    /// [`MAX_POISSON_DEPTH`]; default 8.
    pub octree_depth: u32,
    /// The side of the reconstruction cube in the cloud's units, centred on
    /// the points' bounding box (the SDK's "spatial width of the octree");
    /// 0 (the default) takes the box's longest side times `scale_factor`.
    pub octree_width: f64,
    /// The cube's side over the bounding box's longest side when
    /// `octree_width` is 0; default 1.05. The cube grows further when needed
    /// to keep three empty cells around the points.
    pub scale_factor: f64,
    /// How strongly the indicator is pulled to its level at the samples
    /// (the screening weight α); 0 is the unscreened reconstruction of
    /// 2006. Default 4, Kazhdan and Hoppe's.
    pub point_weight: f64,
    /// Removes the vertices whose sample density is below this fraction of
    /// the median sample's, with their triangles (and the vertices left
    /// without one): the surface the solve invents across holes and open
    /// borders, far from any sample. Density is the number of samples
    /// within three to six cells. 0 (the default) keeps every vertex, and
    /// so a closed surface.
    pub density_trim: f64,
}

impl Default for PoissonSurface {
    fn default() -> Self {
        Self::new()
    }
}

impl PoissonSurface {
    /// The defaults: depth 8, automatic width, scale 1.05, point weight 4,
    /// no trimming.
    ///
    /// ```
    /// assert_eq!(vitreous::PoissonSurface::new().density_trim, 0.0);
    /// ```
    #[must_use]
    pub fn new() -> Self {
        Self {
            octree_depth: MAX_POISSON_DEPTH,
            octree_width: 0.0,
            scale_factor: 1.05,
            point_weight: 4.0,
            density_trim: 0.0,
        }
    }

    /// Sets [`PoissonSurface::octree_depth`].
    ///
    /// ```
    /// assert_eq!(vitreous::PoissonSurface::new().octree_depth(5).octree_depth, 5);
    /// ```
    #[must_use]
    pub fn octree_depth(mut self, octree_depth: u32) -> Self {
        self.octree_depth = octree_depth;
        self
    }

    /// Sets [`PoissonSurface::octree_width`].
    ///
    /// ```
    /// assert_eq!(vitreous::PoissonSurface::new().octree_width(2.5).octree_width, 2.5);
    /// ```
    #[must_use]
    pub fn octree_width(mut self, octree_width: f64) -> Self {
        self.octree_width = octree_width;
        self
    }

    /// Sets [`PoissonSurface::scale_factor`].
    ///
    /// ```
    /// assert_eq!(vitreous::PoissonSurface::new().scale_factor(1.2).scale_factor, 1.2);
    /// ```
    #[must_use]
    pub fn scale_factor(mut self, scale_factor: f64) -> Self {
        self.scale_factor = scale_factor;
        self
    }

    /// Sets [`PoissonSurface::point_weight`].
    ///
    /// ```
    /// assert_eq!(vitreous::PoissonSurface::new().point_weight(0.0).point_weight, 0.0);
    /// ```
    #[must_use]
    pub fn point_weight(mut self, point_weight: f64) -> Self {
        self.point_weight = point_weight;
        self
    }

    /// Sets [`PoissonSurface::density_trim`].
    ///
    /// ```
    /// assert_eq!(vitreous::PoissonSurface::new().density_trim(0.2).density_trim, 0.2);
    /// ```
    #[must_use]
    pub fn density_trim(mut self, density_trim: f64) -> Self {
        self.density_trim = density_trim;
        self
    }

    fn check(&self) -> Result<()> {
        if !(MIN_DEPTH..=MAX_POISSON_DEPTH).contains(&self.octree_depth) {
            return Err(Error::parameter(
                "octree_depth",
                format!(
                    "must be in {MIN_DEPTH}..={MAX_POISSON_DEPTH}, got {}",
                    self.octree_depth
                ),
            ));
        }
        let checks = [
            ("octree_width", self.octree_width, self.octree_width >= 0.0),
            ("scale_factor", self.scale_factor, self.scale_factor > 0.0),
            ("point_weight", self.point_weight, self.point_weight >= 0.0),
            (
                "density_trim",
                self.density_trim,
                (0.0..=1.0).contains(&self.density_trim),
            ),
        ];
        for (name, value, holds) in checks {
            if !(value.is_finite() && holds) {
                let range = match name {
                    "scale_factor" => "finite and > 0",
                    "density_trim" => "in [0, 1]",
                    _ => "finite and >= 0",
                };
                return Err(Error::parameter(name, format!("must be {range}, got {value}")));
            }
        }
        Ok(())
    }
}

impl PointCloud {
    /// The closed surface whose inside the oriented points bound, by
    /// screened Poisson reconstruction: the indicator function χ on a
    /// regular grid of the cube's 2^`octree_depth` cells a side (cut to the
    /// eighths along each axis that hold the points) whose gradient best
    /// fits the normals (splatted with the quadratic B-spline, each sample
    /// weighted by the area it stands for) while the trilinear χ at the
    /// samples is pulled to its level with weight `point_weight`, solved in
    /// f32 by conjugate gradients preconditioned with a multigrid cycle,
    /// to a relative residual of 1e-3; then the level set of χ at the
    /// samples' weighted mean, by marching tetrahedra (six per cell, so the
    /// surface is watertight and has no ambiguous cases), trimmed as
    /// [`PoissonSurface::density_trim`] says, each vertex moved by Newton
    /// steps onto the level set of the trilinear χ of its cell, oriented
    /// outward, with area-weighted vertex normals. The same input gives the
    /// same bytes on any number of threads.
    ///
    /// The normals must point out of the solid; their length is ignored.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `point_cloud` when it has no
    /// normals, `octree_depth`, `octree_width` (also when the cube it sets
    /// does not hold the points with three cells to spare), `scale_factor`,
    /// `point_weight` or `density_trim` out of range;
    /// [`Error::EmptyCloud`]; [`Error::NonFinitePoint`]; [`Error::Degenerate`]
    /// when the points all coincide (or should rounding ever leave the
    /// coarsest grid's operator without a Cholesky factor).
    ///
    /// ```
    /// use vitreous::{MeshSampling, PoissonSurface, TriangleMesh};
    ///
    /// let samples = TriangleMesh::sphere(1.0, 60)?.sample_points(&MeshSampling::new(20_000))?;
    /// let surface = samples.poisson_surface(&PoissonSurface::new().octree_depth(6))?;
    /// assert!(surface.is_watertight());
    /// assert!(surface.vertices().iter().all(|v| (v.coords.norm() - 1.0).abs() < 0.02));
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn poisson_surface(&self, params: &PoissonSurface) -> Result<TriangleMesh> {
        params.check()?;
        let normals = self.normals().ok_or_else(|| {
            Error::parameter(
                "point_cloud",
                "has no normals: Poisson reconstruction needs oriented points".to_string(),
            )
        })?;
        let domain = domain::Domain::around(self.positions(), params)?;
        let samples = domain.samples(self.positions(), normals);
        let indicator = multigrid::solve(&domain, &samples, params.point_weight)?;
        let level = samples.mean_value(&indicator);
        let density = trim::Density::of(&samples, domain.cells, params.density_trim);
        let surface = tetrahedra::extract(&indicator, level, |node| {
            density.as_ref().is_none_or(|density| density.may_be_dense(node))
        });
        let surface = trim::trimmed(surface, density.as_ref());
        let mut mesh = tetrahedra::settled(surface, &domain, &indicator, level);
        mesh.compute_vertex_normals();
        Ok(mesh)
    }
}
