//! The exact maximum clique of a graph: TEASER++'s inlier selection, which
//! keeps the largest set of correspondences consistent with each other.
//!
//! The search is branch and bound with a greedy colouring bound (Tomita
//! and Seki's MCQ, on bitsets as San Segundo's BBMC), run once per vertex
//! over that vertex's neighbours later in a degeneracy order, skipping
//! every vertex whose core number cannot beat the best clique so far (the
//! k-core pruning of Rossi's PMC, which TEASER++ calls). With degeneracy
//! `d` each run sees at most `d` candidates, so the worst case is
//! `O(n 2^d)` steps for `n` vertices: exponential, as the problem is
//! NP-hard, but the graphs of correspondences are sparse among outliers
//! and a clique among inliers, which the bound prunes at once.

/// A set of vertices `0..n` as bits.
#[derive(Clone, Debug, PartialEq)]
struct Bits(Vec<u64>);

impl Bits {
    fn empty(n: usize) -> Self {
        Bits(vec![0; n.div_ceil(64)])
    }

    fn insert(&mut self, v: usize) {
        self.0[v / 64] |= 1 << (v % 64);
    }

    fn remove(&mut self, v: usize) {
        self.0[v / 64] &= !(1 << (v % 64));
    }

    fn contains(&self, v: usize) -> bool {
        self.0[v / 64] & (1 << (v % 64)) != 0
    }

    fn is_empty(&self) -> bool {
        self.0.iter().all(|&word| word == 0)
    }

    fn first(&self) -> Option<usize> {
        self.0
            .iter()
            .position(|&word| word != 0)
            .map(|at| at * 64 + self.0[at].trailing_zeros() as usize)
    }

    /// The members, ascending.
    fn members(&self) -> impl Iterator<Item = usize> + '_ {
        self.0.iter().enumerate().flat_map(|(at, &word)| {
            let mut rest = word;
            std::iter::from_fn(move || {
                (rest != 0).then(|| {
                    let bit = rest.trailing_zeros() as usize;
                    rest &= rest - 1;
                    at * 64 + bit
                })
            })
        })
    }

    fn and(&self, other: &Bits) -> Bits {
        Bits(self.0.iter().zip(&other.0).map(|(a, b)| a & b).collect())
    }

    fn remove_all(&mut self, other: &Bits) {
        for (a, b) in self.0.iter_mut().zip(&other.0) {
            *a &= !b;
        }
    }
}

/// An undirected graph on vertices `0..n`, as adjacency bitsets.
#[derive(Clone, Debug)]
pub(crate) struct Graph {
    neighbors: Vec<Bits>,
}

impl Graph {
    /// `n` vertices, no edges.
    pub(crate) fn new(n: usize) -> Self {
        Graph {
            neighbors: vec![Bits::empty(n); n],
        }
    }

    /// Joins `a` and `b` (distinct).
    pub(crate) fn join(&mut self, a: usize, b: usize) {
        self.neighbors[a].insert(b);
        self.neighbors[b].insert(a);
    }

    fn degree(&self, v: usize) -> usize {
        self.neighbors[v].0.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// The vertices in a degeneracy order (each removed with the fewest
    /// remaining neighbours, ties by index) and every vertex's core number.
    fn degeneracy(&self) -> (Vec<usize>, Vec<usize>) {
        let n = self.neighbors.len();
        let mut degree: Vec<usize> = (0..n).map(|v| self.degree(v)).collect();
        let mut removed = vec![false; n];
        let mut order = Vec::with_capacity(n);
        let mut core = vec![0; n];
        let mut level = 0;
        let mut buckets: Vec<std::collections::BTreeSet<usize>> = vec![Default::default(); n.max(1)];
        for v in 0..n {
            buckets[degree[v]].insert(v);
        }
        for _ in 0..n {
            let lowest = buckets
                .iter()
                .position(|b| !b.is_empty())
                .expect("a vertex remains");
            let v = buckets[lowest].pop_first().expect("non-empty");
            level = level.max(lowest);
            core[v] = level;
            removed[v] = true;
            order.push(v);
            for u in self.neighbors[v].members().filter(|&u| !removed[u]) {
                buckets[degree[u]].remove(&u);
                degree[u] -= 1;
                buckets[degree[u]].insert(u);
            }
        }
        (order, core)
    }

    /// A maximum clique, its vertices ascending: the first found in the
    /// search order, which depends only on the graph. Empty for a graph
    /// without vertices.
    pub(crate) fn maximum_clique(&self) -> Vec<usize> {
        let n = self.neighbors.len();
        if n == 0 {
            return Vec::new();
        }
        let (order, core) = self.degeneracy();
        let mut position = vec![0; n];
        for (at, &v) in order.iter().enumerate() {
            position[v] = at;
        }
        let mut best = self.greedy_clique(&core);
        for &v in order.iter().rev() {
            if core[v] < best.len() {
                continue;
            }
            let later: Vec<usize> = self.neighbors[v]
                .members()
                .filter(|&u| position[u] > position[v] && core[u] >= best.len())
                .collect();
            if later.len() < best.len() {
                continue;
            }
            let mut search = Search::local(self, &later, best.len() - 1);
            let mut all = Bits::empty(later.len());
            for local in 0..later.len() {
                all.insert(local);
            }
            search.expand(&mut Vec::new(), all);
            if let Some(found) = search.best {
                best = std::iter::once(v)
                    .chain(found.iter().map(|&local| later[local]))
                    .collect();
            }
        }
        best.sort_unstable();
        best
    }
}

impl Graph {
    /// A large clique found greedily, the bound the exact search starts
    /// from (as PMC's heuristic): from each vertex whose core number could
    /// beat the best so far, its neighbours by descending core number (ties
    /// by index), each added when joined to all added before.
    fn greedy_clique(&self, core: &[usize]) -> Vec<usize> {
        let n = self.neighbors.len();
        let mut by_core: Vec<usize> = (0..n).collect();
        by_core.sort_by_key(|&v| (std::cmp::Reverse(core[v]), v));
        let mut best: Vec<usize> = vec![by_core[0]];
        for &v in &by_core {
            if core[v] < best.len() {
                break;
            }
            let mut clique = vec![v];
            let mut common = self.neighbors[v].clone();
            let mut candidates: Vec<usize> = common.members().collect();
            candidates.sort_by_key(|&u| (std::cmp::Reverse(core[u]), u));
            for u in candidates {
                if common.contains(u) {
                    clique.push(u);
                    common = common.and(&self.neighbors[u]);
                }
            }
            if clique.len() > best.len() {
                best = clique;
            }
        }
        best
    }
}

/// One branch-and-bound search over a candidate set renumbered `0..m`.
struct Search {
    neighbors: Vec<Bits>,
    /// The size a clique must exceed to be kept.
    to_beat: usize,
    best: Option<Vec<usize>>,
}

impl Search {
    /// The subgraph of `graph` on `vertices`, looking for a clique larger
    /// than `to_beat`.
    fn local(graph: &Graph, vertices: &[usize], to_beat: usize) -> Self {
        let m = vertices.len();
        let neighbors = vertices
            .iter()
            .map(|&v| {
                let mut row = Bits::empty(m);
                for (local, &u) in vertices.iter().enumerate() {
                    if graph.neighbors[v].contains(u) {
                        row.insert(local);
                    }
                }
                row
            })
            .collect();
        Search {
            neighbors,
            to_beat,
            best: None,
        }
    }

    /// The candidates in colour classes by greedy sequential colouring,
    /// with each one's colour: no clique in the candidates has more
    /// vertices than colours, the bound of the search.
    fn coloured(&self, candidates: &Bits) -> Vec<(usize, usize)> {
        let mut uncoloured = candidates.clone();
        let mut coloured = Vec::new();
        let mut colour = 0;
        while !uncoloured.is_empty() {
            colour += 1;
            let mut class = uncoloured.clone();
            while let Some(v) = class.first() {
                class.remove(v);
                class.remove_all(&self.neighbors[v]);
                uncoloured.remove(v);
                coloured.push((v, colour));
            }
        }
        coloured
    }

    /// Grows `clique` from `candidates`, keeping every clique larger than
    /// the best so far.
    fn expand(&mut self, clique: &mut Vec<usize>, mut candidates: Bits) {
        for (v, colour) in self.coloured(&candidates).into_iter().rev() {
            if clique.len() + colour <= self.to_beat {
                return;
            }
            clique.push(v);
            let next = candidates.and(&self.neighbors[v]);
            if next.is_empty() {
                if clique.len() > self.to_beat {
                    self.to_beat = clique.len();
                    self.best = Some(clique.clone());
                }
            } else {
                self.expand(clique, next);
            }
            clique.pop();
            candidates.remove(v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Graph;

    /// The largest clique by trying every subset.
    fn brute_force(n: usize, edges: &[(usize, usize)]) -> usize {
        let joined = |a: usize, b: usize| edges.iter().any(|&(x, y)| (x, y) == (a, b) || (y, x) == (a, b));
        (0u32..1 << n)
            .filter(|set| {
                (0..n).all(|a| {
                    (0..n).all(|b| a == b || set & (1 << a) == 0 || set & (1 << b) == 0 || joined(a, b))
                })
            })
            .map(|set| set.count_ones() as usize)
            .max()
            .unwrap_or(0)
    }

    #[test]
    fn the_clique_is_maximum_on_small_random_graphs() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for trial in 0..300 {
            let n = 1 + trial % 12;
            let density = [0.2, 0.5, 0.8][trial % 3];
            let mut graph = Graph::new(n);
            let mut edges = Vec::new();
            for a in 0..n {
                for b in a + 1..n {
                    state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
                    if ((state >> 33) as f64 / (1u64 << 31) as f64) < density {
                        graph.join(a, b);
                        edges.push((a, b));
                    }
                }
            }
            let clique = graph.maximum_clique();
            assert_eq!(clique.len(), brute_force(n, &edges), "trial {trial}");
            for (i, &a) in clique.iter().enumerate() {
                for &b in &clique[i + 1..] {
                    assert!(
                        edges.contains(&(a, b)),
                        "trial {trial}: {a} and {b} are not joined"
                    );
                }
            }
        }
    }

    #[test]
    fn a_planted_clique_is_found_among_sparse_edges() {
        let n = 400;
        let mut graph = Graph::new(n);
        let planted: Vec<usize> = (0..n).filter(|v| v % 13 == 5).collect();
        for (i, &a) in planted.iter().enumerate() {
            for &b in &planted[i + 1..] {
                graph.join(a, b);
            }
        }
        for a in 0..n {
            let b = (a * 7 + 3) % n;
            if a != b {
                graph.join(a, b);
            }
        }
        assert_eq!(graph.maximum_clique(), planted);
    }
}
