//! The level set of a grid function by marching tetrahedra: each cell cut
//! into six tetrahedra around its main diagonal (Kuhn's triangulation,
//! which neighbouring cells share on their common faces), the surface in
//! each tetrahedron one triangle or two where the linear interpolation of
//! the corner values crosses the level. Vertices are shared through the
//! grid edge they lie on, so the surface is closed wherever it stays
//! inside the grid, and every triangle faces from the high side (inside)
//! to the low.

use nalgebra::Vector3;

use super::domain::{Domain, Grid};
use crate::kernel::parallel;
use crate::mesh::TriangleMesh;

/// The six tetrahedra of a cell, as corners (bits x, y, z): each a path
/// from corner 0 to corner 7 adding one axis at a time.
const TETRAHEDRA: [[usize; 4]; 6] = [
    [0, 1, 3, 7],
    [0, 1, 5, 7],
    [0, 2, 3, 7],
    [0, 2, 6, 7],
    [0, 4, 5, 7],
    [0, 4, 6, 7],
];

/// A point on a grid edge: the edge's lower node, times 8, plus the bits
/// of the step to its upper node.
type EdgeKey = u64;

/// A level set in grid units, its vertices where the linear interpolation
/// along their tetrahedron edges crosses the level.
pub(super) struct Surface {
    pub(super) points: Vec<[f64; 3]>,
    pub(super) triangles: Vec<[u32; 3]>,
}

/// The surface of `grid - level` at zero, in the cells for which `wanted`
/// of their lowest node holds.
pub(super) fn extract(grid: &Grid, level: f64, wanted: impl Fn([usize; 3]) -> bool + Sync) -> Surface {
    let [nx, ny, nz] = grid.lattice.nodes;
    let plane = grid.lattice.plane();
    let offsets: [usize; 8] =
        std::array::from_fn(|corner| (corner & 1) + (corner >> 1 & 1) * nx + (corner >> 2) * plane);
    let inside: Vec<bool> = parallel::map_collect(&grid.values, |value| f64::from(*value) > level);
    let slabs: Vec<usize> = (0..nz - 1).collect();
    let pieces = parallel::map_each(&slabs, |&k| {
        let mut triangles: Vec<[EdgeKey; 3]> = Vec::new();
        for j in 0..ny - 1 {
            // Most rows of cells lie wholly inside or outside: their four
            // rows of nodes agree.
            let row = k * plane + j * nx;
            let rows = [row, row + nx, row + plane, row + plane + nx].map(|start| &inside[start..start + nx]);
            let first = rows[0][0];
            if rows.iter().all(|nodes| nodes.iter().all(|&b| b == first)) {
                continue;
            }
            for i in 0..nx - 1 {
                let base = row + i;
                let corners = offsets.map(|offset| inside[base + offset]);
                if corners.iter().all(|&b| b == corners[0]) || !wanted([i, j, k]) {
                    continue;
                }
                let values = offsets.map(|offset| f64::from(grid.values[base + offset]) - level);
                for tetrahedron in TETRAHEDRA {
                    cut(tetrahedron, &values, &corners, base, &offsets, &mut triangles);
                }
            }
        }
        triangles
    });
    // The vertices in key order (so in node order, whatever the thread
    // count: equal keys are equal items, so the sorted order is unique),
    // each triangle's keys found among them by bisection.
    let keyed: Vec<[EdgeKey; 3]> = pieces.concat();
    let mut keys: Vec<EdgeKey> = keyed.iter().flatten().copied().collect();
    parallel::sort_unstable_by_key(&mut keys, |&key| key);
    keys.dedup();
    let triangles = parallel::map_collect(&keyed, |corners| {
        corners.map(|key| keys.partition_point(|&k| k < key) as u32)
    });
    let points = parallel::map_collect(&keys, |&key| edge_point(grid, key, level));
    Surface { points, triangles }
}

/// The surface as a mesh in the cloud's units, each vertex first moved
/// onto the trilinear level set ([`onto_level`]).
pub(super) fn settled(surface: Surface, domain: &Domain, grid: &Grid, level: f64) -> TriangleMesh {
    let vertices = parallel::map_collect(&surface.points, |point| {
        domain.position(onto_level(grid, *point, level))
    });
    TriangleMesh {
        vertices,
        triangles: surface.triangles,
        vertex_normals: None,
        vertex_colors: None,
    }
}

/// The triangles of one tetrahedron, appended as edge keys.
fn cut(
    tetrahedron: [usize; 4],
    values: &[f64; 8],
    inside: &[bool; 8],
    base: usize,
    offsets: &[usize; 8],
    triangles: &mut Vec<[EdgeKey; 3]>,
) {
    let (high, low): (Vec<usize>, Vec<usize>) = tetrahedron.into_iter().partition(|&corner| inside[corner]);
    let corner_position = |corner: usize| {
        Vector3::new(
            (corner & 1) as f64,
            (corner >> 1 & 1) as f64,
            (corner >> 2) as f64,
        )
    };
    let crossing = |a: usize, b: usize| -> (EdgeKey, Vector3<f64>) {
        let (lower, upper) = if a < b { (a, b) } else { (b, a) };
        let t = values[lower] / (values[lower] - values[upper]);
        let point = corner_position(lower) + (corner_position(upper) - corner_position(lower)) * t;
        (
            ((base + offsets[lower]) as u64) << 3 | (lower ^ upper) as u64,
            point,
        )
    };
    let outward: Vector3<f64> = low.iter().map(|&c| corner_position(c)).sum::<Vector3<f64>>()
        / low.len() as f64
        - high.iter().map(|&c| corner_position(c)).sum::<Vector3<f64>>() / high.len() as f64;
    let mut emit = |points: [(EdgeKey, Vector3<f64>); 3]| {
        let normal = (points[1].1 - points[0].1).cross(&(points[2].1 - points[0].1));
        let keys = points.map(|(key, _)| key);
        triangles.push(if normal.dot(&outward) < 0.0 {
            [keys[0], keys[2], keys[1]]
        } else {
            keys
        });
    };
    match (high.as_slice(), low.as_slice()) {
        ([lone], rest) | (rest, [lone]) if rest.len() == 3 => {
            emit([
                crossing(*lone, rest[0]),
                crossing(*lone, rest[1]),
                crossing(*lone, rest[2]),
            ]);
        }
        ([h0, h1], [l0, l1]) => {
            let quad = [
                crossing(*h0, *l0),
                crossing(*h0, *l1),
                crossing(*h1, *l1),
                crossing(*h1, *l0),
            ];
            emit([quad[0], quad[1], quad[2]]);
            emit([quad[0], quad[2], quad[3]]);
        }
        _ => {}
    }
}

/// Newton steps that move a point from where the linear interpolation
/// along its tetrahedron edge crosses the level to where the trilinear
/// interpolation of the cell does: on the cells' long diagonals the linear
/// one misplaces the surface by up to half a cell.
const NEWTON_STEPS: usize = 3;

/// `point` (grid units) moved along the trilinear gradient onto the level,
/// each step at most half a cell.
fn onto_level(grid: &Grid, mut point: [f64; 3], level: f64) -> [f64; 3] {
    for _ in 0..NEWTON_STEPS {
        let (value, gradient) = grid.trilinear_with_gradient(&point);
        let squared: f64 = gradient.iter().map(|g| g * g).sum();
        if squared == 0.0 {
            break;
        }
        let scale = (value - level) / squared;
        let step = gradient.map(|g| -scale * g);
        let length = step.iter().map(|s| s * s).sum::<f64>().sqrt();
        let shrink = if length > 0.5 { 0.5 / length } else { 1.0 };
        point = [0, 1, 2].map(|axis| point[axis] + shrink * step[axis]);
    }
    point
}

/// The point of an edge key in grid units, where the values cross the level.
fn edge_point(grid: &Grid, key: EdgeKey, level: f64) -> [f64; 3] {
    let lower = (key >> 3) as usize;
    let step = (key & 7) as usize;
    let lattice = grid.lattice;
    let upper = lower + (step & 1) + (step >> 1 & 1) * lattice.row() + (step >> 2) * lattice.plane();
    let (a, b) = (
        f64::from(grid.values[lower]) - level,
        f64::from(grid.values[upper]) - level,
    );
    let t = a / (a - b);
    let node = lattice.node(lower);
    [0, 1, 2].map(|axis| node[axis] as f64 + t * (step >> axis & 1) as f64)
}
