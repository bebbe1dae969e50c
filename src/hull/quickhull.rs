//! Quickhull (Barber, Dobkin and Huhdanpaa 1996) on exact orientation
//! predicates.
//!
//! Every decision the algorithm takes (is this point above that face?) is
//! Shewchuk's adaptive `orient3d` on the f32 positions widened to f64, so it
//! is exact: the hull is a true convex polytope of the input, never the
//! tangle of flipped faces that rounding gives on coplanar or duplicated
//! points. A point exactly on a face's plane counts as not above it, so
//! duplicates and points inside a flat face never become vertices, and the
//! faces a point sees always form a disc (their boundary, the horizon, is
//! one loop). Faces that end up coplanar stay separate triangles.
//!
//! Only the choice of the next point (the farthest above its face) uses
//! the approximate value of the determinant; that choice affects speed,
//! never correctness.

use nalgebra::Point3;
use robust::Coord3D;

use super::predicate::FacePlane;
use crate::kernel::parallel;

/// No face: the marker of an unset neighbour or a point that is above no face.
const NONE: u32 = u32::MAX;

/// Outside points at or above which the reassignment runs in parallel chunks.
const PARALLEL_REASSIGNMENT: usize = 1 << 15;

/// A triangle of the hull under construction, counter-clockwise seen from
/// outside. Edge `i` runs from `vertices[i]` to `vertices[(i + 1) % 3]`
/// and `neighbors[i]` is the face across it.
struct Face {
    vertices: [u32; 3],
    plane: FacePlane,
    neighbors: [u32; 3],
    /// The points above this face that no earlier face claimed.
    outside: Vec<u32>,
    /// The outside point farthest above the face (valid when `outside` is not empty).
    apex: u32,
    /// How far above the face `apex` is, in the determinant's units.
    apex_height: f64,
    alive: bool,
}

/// An edge of the region a new point sees: `from -> to` on a visible face,
/// whose neighbour `outer` (not visible) has the same edge as its edge
/// number `outer_edge`.
struct HorizonEdge {
    from: u32,
    to: u32,
    outer: u32,
    outer_edge: usize,
}

/// How a face relates to the point being added, stamped per addition.
#[derive(Clone, Copy)]
struct Visit {
    stamp: u32,
    visible: bool,
}

/// The hull's triangles (outward, counter-clockwise), as indices into
/// `positions` (at most `u32::MAX` of them, which the caller checks);
/// `Err` with the reason when the points span no volume.
pub(crate) fn triangles(positions: &[Point3<f64>]) -> Result<Vec<[u32; 3]>, String> {
    let simplex = initial_simplex(positions)?;
    let mut hull = Hull::new(positions, simplex);
    hull.grow();
    Ok(hull.into_triangles())
}

/// The exact position of point `index` for the predicates.
fn coord(positions: &[Point3<f64>], index: u32) -> Coord3D<f64> {
    let point = positions[index as usize];
    Coord3D {
        x: point.x,
        y: point.y,
        z: point.z,
    }
}

/// The plane of the triangle `(a, b, c)` of `positions`.
fn plane_of(positions: &[Point3<f64>], vertices: [u32; 3]) -> FacePlane {
    let [a, b, c] = vertices.map(|vertex| positions[vertex as usize]);
    FacePlane::new(a, b, c)
}

/// Four points spanning a volume: the lowest-x point (lowest index on
/// ties), the point farthest from it, the point farthest from their line,
/// and the point farthest from their plane.
fn initial_simplex(positions: &[Point3<f64>]) -> Result<[u32; 4], String> {
    let count = positions.len();
    if count < 4 {
        return Err(format!("a convex hull needs 4 points, got {count}"));
    }
    let first = (0..count as u32)
        .min_by(|&i, &j| positions[i as usize].x.total_cmp(&positions[j as usize].x))
        .unwrap_or(0);
    let origin = positions[first as usize];
    let second = farthest(count, |i| (positions[i as usize] - origin).norm_squared());
    if positions[second as usize] == positions[first as usize] {
        return Err(format!("all {count} points are the same point"));
    }
    // The farthest from the line by the f64 cross product, checked exactly:
    // should rounding have picked a point exactly on the line, the exact
    // (slower) areas decide.
    let along = positions[second as usize] - origin;
    let mut third = farthest(count, |i| {
        (positions[i as usize] - origin).cross(&along).norm_squared()
    });
    if collinear(positions, first, second, third) {
        let (a, b) = (coord(positions, first), coord(positions, second));
        third = farthest(count, |i| {
            let c = coord(positions, i);
            let projected = |pick: fn(Coord3D<f64>) -> robust::Coord<f64>| {
                robust::orient2d(pick(a), pick(b), pick(c)).abs()
            };
            projected(|p| robust::Coord { x: p.x, y: p.y })
                + projected(|p| robust::Coord { x: p.y, y: p.z })
                + projected(|p| robust::Coord { x: p.z, y: p.x })
        });
    }
    let base = plane_of(positions, [first, second, third]);
    let fourth = farthest(count, |i| base.height(positions[i as usize]).abs());
    if base.height(positions[fourth as usize]) == 0.0 {
        let shape = if collinear(positions, first, second, third) {
            "collinear"
        } else {
            "coplanar"
        };
        return Err(format!("all {count} points are {shape}"));
    }
    Ok([first, second, third, fourth])
}

/// Whether `c` lies exactly on the line through `a` and `b`.
fn collinear(positions: &[Point3<f64>], a: u32, b: u32, c: u32) -> bool {
    let [a, b, c] = [a, b, c].map(|i| coord(positions, i));
    let pairs: [fn(Coord3D<f64>) -> robust::Coord<f64>; 3] = [
        |p| robust::Coord { x: p.x, y: p.y },
        |p| robust::Coord { x: p.y, y: p.z },
        |p| robust::Coord { x: p.z, y: p.x },
    ];
    pairs
        .iter()
        .all(|pick| robust::orient2d(pick(a), pick(b), pick(c)) == 0.0)
}

/// The index in `0..count` with the largest `score`, the lowest on ties:
/// each chunk's best in parallel, then the chunks' in order, so the same
/// whatever the thread count.
fn farthest(count: usize, score: impl Fn(u32) -> f64 + Sync + Send) -> u32 {
    let best_of = |range: std::ops::Range<usize>| {
        let mut best = (range.start as u32, f64::NEG_INFINITY);
        for index in range.start as u32..range.end as u32 {
            let value = score(index);
            if value > best.1 {
                best = (index, value);
            }
        }
        best
    };
    let bests = parallel::map_parts(parallel::ranges(count, parallel::CHUNK_LEN), |_, range| {
        best_of(range)
    });
    bests
        .into_iter()
        .fold((0, f64::NEG_INFINITY), |best, chunk| {
            if chunk.1 > best.1 { chunk } else { best }
        })
        .0
}

/// The hull being grown: its faces (dead ones kept, so indices stay put)
/// and the scratch the additions reuse.
struct Hull<'a> {
    positions: &'a [Point3<f64>],
    faces: Vec<Face>,
    visits: Vec<Visit>,
    stamp: u32,
    /// For each vertex, the new face whose horizon edge starts there (valid
    /// only during the addition that set it).
    cone_at: Vec<u32>,
}

impl<'a> Hull<'a> {
    /// The tetrahedron of `simplex` with every other point given to the
    /// first of its faces it is above.
    fn new(positions: &'a [Point3<f64>], simplex: [u32; 4]) -> Self {
        let [a, b, c, d] = simplex;
        let mut triangles = [[a, b, c], [a, d, b], [b, d, c], [c, d, a]];
        if plane_of(positions, [a, b, c]).height(positions[d as usize]) > 0.0 {
            for triangle in &mut triangles {
                triangle.swap(1, 2);
            }
        }
        let mut faces: Vec<Face> = triangles
            .iter()
            .map(|&vertices| Face {
                vertices,
                plane: plane_of(positions, vertices),
                neighbors: [NONE; 3],
                outside: Vec::new(),
                apex: NONE,
                apex_height: 0.0,
                alive: true,
            })
            .collect();
        for face in 0..4 {
            for edge in 0..3 {
                let (from, to) = edge_of(&faces[face], edge);
                faces[face].neighbors[edge] = (0..4)
                    .find(|&other| other != face && (0..3).any(|e| edge_of(&faces[other], e) == (to, from)))
                    .map_or(NONE, |other| other as u32);
            }
        }
        let mut hull = Hull {
            positions,
            faces,
            visits: Vec::new(),
            stamp: 0,
            cone_at: vec![NONE; positions.len()],
        };
        let candidates: Vec<u32> = (0..positions.len() as u32)
            .filter(|index| !simplex.contains(index))
            .collect();
        hull.assign(&candidates, &[0, 1, 2, 3]);
        hull
    }

    /// Adds the farthest outside point of some face until no face has one.
    fn grow(&mut self) {
        let mut pending: Vec<u32> = (0..self.faces.len() as u32).collect();
        while let Some(face) = pending.pop() {
            let face = face as usize;
            if !self.faces[face].alive || self.faces[face].outside.is_empty() {
                continue;
            }
            let apex = self.faces[face].apex;
            let cone = self.add(face, apex);
            pending.extend(
                cone.iter()
                    .filter(|&&f| !self.faces[f as usize].outside.is_empty()),
            );
        }
    }

    /// Adds `point`, above `start`: removes the faces it sees, joins it to
    /// their horizon, and hands their outside points to the new faces.
    /// Returns the new faces.
    fn add(&mut self, start: usize, point: u32) -> Vec<u32> {
        let (visible, horizon) = self.horizon(start, point);
        let first_new = self.faces.len() as u32;
        for &HorizonEdge {
            from,
            to,
            outer,
            outer_edge,
        } in &horizon
        {
            let new = self.faces.len() as u32;
            self.faces.push(Face {
                vertices: [from, to, point],
                plane: plane_of(self.positions, [from, to, point]),
                neighbors: [outer, NONE, NONE],
                outside: Vec::new(),
                apex: NONE,
                apex_height: 0.0,
                alive: true,
            });
            self.faces[outer as usize].neighbors[outer_edge] = new;
            self.cone_at[from as usize] = new;
        }
        let cone: Vec<u32> = (first_new..self.faces.len() as u32).collect();
        for &new in &cone {
            let to = self.faces[new as usize].vertices[1];
            let next = self.cone_at[to as usize];
            self.faces[new as usize].neighbors[1] = next;
            self.faces[next as usize].neighbors[2] = new;
        }
        let mut orphans = Vec::new();
        for face in visible {
            self.faces[face].alive = false;
            orphans.append(&mut self.faces[face].outside);
        }
        orphans.retain(|&orphan| orphan != point);
        self.assign(&orphans, &cone);
        cone
    }

    /// The faces `point` sees, found from the visible face `start`, and
    /// the edges between them and the faces it does not see.
    fn horizon(&mut self, start: usize, point: u32) -> (Vec<usize>, Vec<HorizonEdge>) {
        self.stamp += 1;
        self.visits.resize(
            self.faces.len(),
            Visit {
                stamp: 0,
                visible: false,
            },
        );
        let stamp = self.stamp;
        self.visits[start] = Visit { stamp, visible: true };
        let mut stack = vec![start];
        let mut visible_faces = Vec::new();
        let mut horizon = Vec::new();
        while let Some(face) = stack.pop() {
            visible_faces.push(face);
            for edge in 0..3 {
                let neighbor = self.faces[face].neighbors[edge] as usize;
                let visit = self.visits[neighbor];
                let visible = if visit.stamp == stamp {
                    visit.visible
                } else {
                    let visible = self.faces[neighbor].plane.height(self.positions[point as usize]) > 0.0;
                    self.visits[neighbor] = Visit { stamp, visible };
                    if visible {
                        stack.push(neighbor);
                    }
                    visible
                };
                if !visible {
                    let (from, to) = edge_of(&self.faces[face], edge);
                    let outer_edge = (0..3)
                        .find(|&e| edge_of(&self.faces[neighbor], e) == (to, from))
                        .expect("neighbouring faces share their edge");
                    horizon.push(HorizonEdge {
                        from,
                        to,
                        outer: neighbor as u32,
                        outer_edge,
                    });
                }
            }
        }
        (visible_faces, horizon)
    }

    /// Gives each of `points` to the first face of `faces` it is above,
    /// dropping those above none; in parallel chunks for many points, with
    /// the same outcome.
    fn assign(&mut self, points: &[u32], faces: &[u32]) {
        let positions = self.positions;
        let planes: Vec<FacePlane> = faces.iter().map(|&f| self.faces[f as usize].plane).collect();
        let place = |&point: &u32| -> (u32, u32, f64) {
            for (slot, plane) in planes.iter().enumerate() {
                let height = plane.height(positions[point as usize]);
                if height > 0.0 {
                    return (point, slot as u32, height);
                }
            }
            (point, NONE, 0.0)
        };
        let placed: Vec<(u32, u32, f64)> = if points.len() >= PARALLEL_REASSIGNMENT {
            parallel::map_chunks(points, |_, chunk| chunk.iter().map(place).collect::<Vec<_>>())
                .into_iter()
                .flatten()
                .collect()
        } else {
            points.iter().map(place).collect()
        };
        for (point, slot, height) in placed {
            if slot == NONE {
                continue;
            }
            let face = &mut self.faces[faces[slot as usize] as usize];
            if face.outside.is_empty() || height > face.apex_height {
                face.apex = point;
                face.apex_height = height;
            }
            face.outside.push(point);
        }
    }

    /// The live faces' triangles, in the order they were made.
    fn into_triangles(self) -> Vec<[u32; 3]> {
        self.faces
            .into_iter()
            .filter(|face| face.alive)
            .map(|face| face.vertices)
            .collect()
    }
}

/// Edge `edge` of `face` as `(from, to)`.
fn edge_of(face: &Face, edge: usize) -> (u32, u32) {
    (face.vertices[edge], face.vertices[(edge + 1) % 3])
}
