//! Points drawn uniformly by area: a triangle by its share of the area
//! (a binary search of the running sums), then a point uniform on it
//! (Osada et al. 2002's square-root warp of two uniforms).

use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::MeshSampling;
use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::kernel::parallel;
use crate::mesh::TriangleMesh;

/// One work unit's points, normals and colours.
type Drawn = (Vec<Point3<f32>>, Vec<Vector3<f32>>, Vec<[u8; 3]>);

impl TriangleMesh {
    /// `count` points uniform on the surface, each work unit of
    /// [`parallel::CHUNK_LEN`] points drawn from its own ChaCha8 stream of
    /// the seed, so the bytes do not depend on the thread count.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `mesh` when no triangle has any
    /// area.
    pub(super) fn sample_uniformly(&self, count: usize, sampling: &MeshSampling) -> Result<PointCloud> {
        // The running sums of the areas and the unit face normals, in one
        // pass over the triangles.
        let mut total = 0.0;
        let (running, face_normals): (Vec<f64>, Vec<Vector3<f32>>) = self
            .doubled_normals()
            .map(|doubled| {
                total += doubled.norm();
                (
                    total,
                    doubled.try_normalize(0.0).unwrap_or_default().cast::<f32>(),
                )
            })
            .unzip();
        if !(total > 0.0 && total.is_finite()) {
            return Err(Error::parameter(
                "mesh",
                format!("has no area to sample ({} triangles)", self.triangles.len()),
            ));
        }
        let draw = |unit: usize, range: std::ops::Range<usize>| -> Drawn {
            let mut rng = ChaCha8Rng::seed_from_u64(sampling.seed);
            rng.set_stream(unit as u64);
            let mut drawn: Drawn = (
                Vec::with_capacity(range.len()),
                Vec::with_capacity(range.len()),
                Vec::new(),
            );
            for _ in range {
                let target = rng.random::<f64>() * total;
                let triangle = running
                    .partition_point(|&sum| sum <= target)
                    .min(running.len() - 1);
                let (r1, r2) = (rng.random::<f64>().sqrt(), rng.random::<f64>());
                let weights = [1.0 - r1, r1 * (1.0 - r2), r1 * r2];
                self.push_sample(
                    triangle,
                    weights,
                    face_normals[triangle],
                    sampling.use_triangle_normal,
                    &mut drawn,
                );
            }
            drawn
        };
        let parts = parallel::map_parts(parallel::ranges(count, parallel::CHUNK_LEN), draw);
        let mut positions = Vec::with_capacity(count);
        let mut normals = Vec::with_capacity(count);
        let mut colors = Vec::new();
        for (part_positions, part_normals, part_colors) in parts {
            positions.extend(part_positions);
            normals.extend(part_normals);
            colors.extend(part_colors);
        }
        let colors = self.vertex_colors.is_some().then_some(colors);
        PointCloud::from_parts(positions, Some(normals), colors)
    }

    /// Pushes the point of `triangle` at barycentric `weights` (in f64),
    /// its normal (the triangle's `face_normal`, or the vertex normals
    /// interpolated unless `use_triangle_normal`) and its colour.
    fn push_sample(
        &self,
        triangle: usize,
        weights: [f64; 3],
        face_normal: Vector3<f32>,
        use_triangle_normal: bool,
        (positions, normals, colors): &mut Drawn,
    ) {
        let corners = self.triangles[triangle].map(|corner| corner as usize);
        let blend = |values: [Vector3<f64>; 3]| -> Vector3<f64> {
            values[0] * weights[0] + values[1] * weights[1] + values[2] * weights[2]
        };
        let position = blend(corners.map(|corner| self.vertices[corner].coords.cast::<f64>()));
        positions.push(Point3::from(position.cast::<f32>()));
        let interpolated = match &self.vertex_normals {
            Some(vertex_normals) if !use_triangle_normal => {
                blend(corners.map(|corner| vertex_normals[corner].cast::<f64>())).try_normalize(0.0)
            }
            _ => None,
        };
        normals.push(interpolated.map_or(face_normal, |normal| normal.cast::<f32>()));
        if let Some(vertex_colors) = &self.vertex_colors {
            let colour = blend(corners.map(|corner| Vector3::from(vertex_colors[corner].map(f64::from))));
            colors.push([0, 1, 2].map(|channel| colour[channel].round().clamp(0.0, 255.0) as u8));
        }
    }
}
