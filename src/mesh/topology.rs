//! Whether a mesh is closed and orientable, read off its edges.

use std::collections::HashMap;

use super::TriangleMesh;

/// Each undirected edge (lower vertex first) with the triangles on it, and
/// whether each runs the edge from its lower vertex to its higher one.
type EdgeUses = HashMap<(u32, u32), Vec<(usize, bool)>>;

impl TriangleMesh {
    /// The triangles on each edge, in triangle order. A triangle that
    /// repeats a vertex contributes its one or two real edges.
    fn edge_uses(&self) -> EdgeUses {
        let mut uses: EdgeUses = HashMap::with_capacity(self.triangles.len() * 3 / 2);
        for (index, &[a, b, c]) in self.triangles.iter().enumerate() {
            for (from, to) in [(a, b), (b, c), (c, a)] {
                if from != to {
                    uses.entry((from.min(to), from.max(to)))
                        .or_default()
                        .push((index, from < to));
                }
            }
        }
        uses
    }

    /// Whether the mesh is a closed surface: it has triangles, none repeats
    /// a vertex, and every edge is on exactly two of them.
    ///
    /// ```
    /// let closed = vitreous::create_cylinder_mesh(1.0, 2.0, 20, 4, true, 1e-6, vitreous::IDENTITY, false)?;
    /// let tube = vitreous::create_cylinder_mesh(1.0, 2.0, 20, 4, false, 1e-6, vitreous::IDENTITY, false)?;
    /// assert!(closed.is_watertight() && !tube.is_watertight());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn is_watertight(&self) -> bool {
        !self.triangles.is_empty()
            && self.triangles.iter().all(|&[a, b, c]| a != b && b != c && c != a)
            && self.edge_uses().values().all(|uses| uses.len() == 2)
    }

    /// Whether the triangles can be given corners in an order that runs
    /// every edge shared by two triangles once each way (which the order as
    /// stored may or may not already do): false when an edge is on more than
    /// two triangles, or for a Möbius strip.
    ///
    /// ```
    /// let torus = vitreous::create_torus_mesh(vitreous::IDENTITY, 2.0, 0.5, 20, 10, false)?;
    /// assert!(torus.is_orientable());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn is_orientable(&self) -> bool {
        let uses = self.edge_uses();
        if uses.values().any(|uses| uses.len() > 2) {
            return false;
        }
        // Each triangle's neighbours across its edges, and whether the two
        // run the edge the same way (then one of them must be flipped).
        let mut neighbours = vec![Vec::new(); self.triangles.len()];
        for uses in uses.values() {
            if let [(first, first_up), (second, second_up)] = uses[..] {
                neighbours[first].push((second, first_up == second_up));
                neighbours[second].push((first, first_up == second_up));
            }
        }
        let mut flipped: Vec<Option<bool>> = vec![None; self.triangles.len()];
        let mut stack = Vec::new();
        for start in 0..self.triangles.len() {
            if flipped[start].is_some() {
                continue;
            }
            flipped[start] = Some(false);
            stack.push(start);
            while let Some(triangle) = stack.pop() {
                let own = flipped[triangle].expect("set when pushed");
                for &(neighbour, same_way) in &neighbours[triangle] {
                    let wanted = own ^ same_way;
                    match flipped[neighbour] {
                        None => {
                            flipped[neighbour] = Some(wanted);
                            stack.push(neighbour);
                        }
                        Some(known) if known != wanted => return false,
                        Some(_) => {}
                    }
                }
            }
        }
        true
    }

    /// Why the mesh encloses no volume as stored, or `None` when it is
    /// watertight with every edge run once each way.
    pub(super) fn why_not_closed(&self) -> Option<String> {
        if self.triangles.is_empty() {
            return Some("the mesh has no triangles".into());
        }
        if let Some(index) = self
            .triangles
            .iter()
            .position(|&[a, b, c]| a == b || b == c || c == a)
        {
            return Some(format!(
                "triangle {index} repeats a vertex: {:?}",
                self.triangles[index]
            ));
        }
        let uses = self.edge_uses();
        let mut edges: Vec<_> = uses.iter().collect();
        edges.sort_unstable_by_key(|(edge, _)| **edge);
        for (edge, uses) in edges {
            if uses.len() != 2 {
                return Some(format!("edge {edge:?} is on {} triangles, not 2", uses.len()));
            }
            if uses[0].1 == uses[1].1 {
                return Some(format!(
                    "triangles {} and {} run edge {edge:?} the same way",
                    uses[0].0, uses[1].0
                ));
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use super::*;

    /// A strip of `squares` unit squares along x, its ends joined straight
    /// (a band) or with a half twist (a Möbius strip).
    fn band(squares: u32, twisted: bool) -> TriangleMesh {
        let vertices = (0..squares)
            .flat_map(|i| [Point3::new(i as f32, 0.0, 0.0), Point3::new(i as f32, 1.0, 0.0)])
            .collect();
        let triangles = (0..squares)
            .flat_map(|i| {
                let (a, b) = (2 * i, 2 * i + 1);
                let (c, d) = if i + 1 < squares {
                    (2 * i + 2, 2 * i + 3)
                } else if twisted {
                    (1, 0)
                } else {
                    (0, 1)
                };
                [[a, c, d], [a, d, b]]
            })
            .collect();
        TriangleMesh::new(vertices, triangles).unwrap()
    }

    #[test]
    fn a_band_is_orientable_and_a_mobius_strip_is_not() {
        assert!(band(6, false).is_orientable());
        assert!(!band(6, true).is_orientable());
        assert!(!band(6, false).is_watertight());
    }

    #[test]
    fn an_edge_on_three_triangles_is_neither_watertight_nor_orientable() {
        let vertices = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(0.0, -1.0, 0.0),
            Point3::new(0.0, 0.0, 1.0),
        ];
        let fan = TriangleMesh::new(vertices, vec![[0, 1, 2], [0, 1, 3], [0, 1, 4]]).unwrap();
        assert!(!fan.is_orientable() && !fan.is_watertight());
        assert!(fan.why_not_closed().unwrap().contains("3 triangles"));
    }
}
