//! Choosing each normal's sign: towards a viewpoint, or consistently along
//! the surface by a minimum spanning tree (Hoppe et al. 1992).

use nalgebra::{Point3, Vector3};

use super::Estimate;
use crate::error::Result;
use crate::kernel::parallel;
use crate::neighbors::index::NeighborIndex;
use crate::neighbors::lists::QuerySelf;

/// Turns every determined normal to face `viewpoint`.
pub(super) fn towards(positions: &[Point3<f32>], estimates: &mut [Estimate], viewpoint: Point3<f64>) {
    for (estimate, position) in estimates.iter_mut().zip(positions) {
        if estimate.normal.dot(&(viewpoint - position.cast::<f64>())) < 0.0 {
            estimate.normal = -estimate.normal;
        }
    }
}

/// Makes the determined normals agree along a minimum spanning tree of the
/// `neighbors`-nearest graph weighted by `1 - |n_i . n_j|` (see
/// [`super::NormalOrientation::ConsistentTangentPlane`]): the tree follows
/// the flattest paths, where a sign carries over with least doubt. Points
/// without a normal take no part.
pub(super) fn consistently(
    index: &NeighborIndex<'_>,
    positions: &[Point3<f32>],
    estimates: &mut [Estimate],
    neighbors: usize,
) -> Result<()> {
    if positions.len() < 2 {
        return Ok(());
    }
    let k = neighbors.min(positions.len() - 1);
    let lists = index.k_nearest_of_each(k, QuerySelf::Excluded)?;
    let normal = |i: u32| estimates[i as usize].normal;
    // Each edge once, as (weight bits, lower index, higher index): sorting
    // the triples orders by weight with ties by index, so the tree is the
    // same on every run. Weights are >= 0, so their f32 bits sort as they do.
    let mut edges: Vec<[u32; 3]> = (0..positions.len() as u32)
        .filter(|&i| estimates[i as usize].determined)
        .flat_map(|i| {
            lists
                .of(i as usize)
                .iter()
                .filter(|neighbor| estimates[neighbor.index as usize].determined)
                .map(move |neighbor| (i.min(neighbor.index), i.max(neighbor.index)))
        })
        .map(|(a, b)| {
            let weight = (1.0 - normal(a).dot(&normal(b)).abs()).max(0.0) as f32;
            [weight.to_bits(), a, b]
        })
        .collect();
    parallel::sort_unstable_by_key(&mut edges, |&edge| edge);
    edges.dedup();
    let tree = spanning_tree(positions.len(), &edges);
    propagate(positions, estimates, &tree);
    Ok(())
}

/// The minimum spanning forest of `edges` (sorted by weight) over `count`
/// nodes, by Kruskal's algorithm, as adjacency lists.
fn spanning_tree(count: usize, edges: &[[u32; 3]]) -> Vec<Vec<u32>> {
    let mut parent: Vec<u32> = (0..count as u32).collect();
    fn root(parent: &mut [u32], mut node: u32) -> u32 {
        while parent[node as usize] != node {
            let grand = parent[parent[node as usize] as usize];
            parent[node as usize] = grand;
            node = grand;
        }
        node
    }
    let mut adjacency = vec![Vec::new(); count];
    for &[_, a, b] in edges {
        let (root_a, root_b) = (root(&mut parent, a), root(&mut parent, b));
        if root_a != root_b {
            parent[root_a.max(root_b) as usize] = root_a.min(root_b);
            adjacency[a as usize].push(b);
            adjacency[b as usize].push(a);
        }
    }
    adjacency
}

/// Walks each tree of `tree` from its highest point (turned to `+z`),
/// flipping every normal that disagrees with its parent's.
fn propagate(positions: &[Point3<f32>], estimates: &mut [Estimate], tree: &[Vec<u32>]) {
    let mut roots: Vec<u32> = (0..positions.len() as u32)
        .filter(|&i| estimates[i as usize].determined)
        .collect();
    roots.sort_by(|&a, &b| {
        positions[b as usize]
            .z
            .total_cmp(&positions[a as usize].z)
            .then(a.cmp(&b))
    });
    let mut visited = vec![false; positions.len()];
    let mut stack = Vec::new();
    for root in roots {
        if visited[root as usize] {
            continue;
        }
        visited[root as usize] = true;
        if estimates[root as usize].normal.dot(&Vector3::z()) < 0.0 {
            estimates[root as usize].normal = -estimates[root as usize].normal;
        }
        stack.push(root);
        while let Some(node) = stack.pop() {
            let reference = estimates[node as usize].normal;
            for &next in &tree[node as usize] {
                if !visited[next as usize] {
                    visited[next as usize] = true;
                    if estimates[next as usize].normal.dot(&reference) < 0.0 {
                        estimates[next as usize].normal = -estimates[next as usize].normal;
                    }
                    stack.push(next);
                }
            }
        }
    }
}
