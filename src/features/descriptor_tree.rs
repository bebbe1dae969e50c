//! An exact nearest-descriptor search in any dimension: a k-d tree over
//! the rows of [`Descriptors`], split at the median of the widest
//! dimension. Descriptors such as FPFH have 33 dimensions but lie near a
//! far smaller set, where a k-d tree still prunes most of the rows.

use crate::features::descriptors::Descriptors;

/// Rows in a leaf at most.
const LEAF_ROWS: usize = 16;

/// A nearest row and its squared distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Nearest {
    pub(crate) row: usize,
    pub(crate) squared_distance: f64,
}

/// One node: a leaf's rows, or a split on one dimension.
enum Node {
    Leaf(std::ops::Range<usize>),
    Split {
        dimension: usize,
        value: f32,
        below: Box<Node>,
        above: Box<Node>,
    },
}

/// The k-d tree over the rows of some [`Descriptors`].
pub(crate) struct DescriptorTree<'a> {
    descriptors: &'a Descriptors,
    /// Row numbers, grouped by leaf.
    order: Vec<u32>,
    root: Node,
}

/// The squared distance between two descriptors, summed in f64 in column
/// order (the same value from every path), when it is at most `limit`,
/// else `None`: the sum stops once a partial sum exceeds the limit, since
/// the terms are non-negative and rounding keeps their running sum
/// monotone, so a partial sum above the limit stays above it.
pub(crate) fn squared_distance_within(a: &[f32], b: &[f32], limit: f64) -> Option<f64> {
    let mut sum = 0.0;
    for (a, b) in a.chunks(8).zip(b.chunks(8)) {
        for (&x, &y) in a.iter().zip(b) {
            let d = f64::from(x) - f64::from(y);
            sum += d * d;
        }
        if sum > limit {
            return None;
        }
    }
    Some(sum)
}

impl<'a> DescriptorTree<'a> {
    /// The tree over every row of `descriptors` (at most `u32::MAX` rows).
    ///
    /// Of identical rows only the lowest is kept, the one a query would
    /// find among them: FPFH gives thousands of identical descriptors on a
    /// flat patch, which would otherwise sit in one leaf that every query
    /// near them scans in full, to break the ties.
    pub(crate) fn new(descriptors: &'a Descriptors) -> Self {
        let mut order: Vec<u32> = (0..descriptors.len() as u32).collect();
        let compare = |a: &u32, b: &u32| {
            let (a, b) = (descriptors.row(*a as usize), descriptors.row(*b as usize));
            a.iter()
                .zip(b)
                .map(|(x, y)| x.total_cmp(y))
                .find(|order| order.is_ne())
                .unwrap_or(std::cmp::Ordering::Equal)
        };
        order.sort_unstable_by(|a, b| compare(a, b).then(a.cmp(b)));
        order.dedup_by(|later, kept| compare(later, kept).is_eq());
        let len = order.len();
        let root = build(descriptors, &mut order, 0..len);
        DescriptorTree {
            descriptors,
            order,
            root,
        }
    }

    /// The row nearest to `query` (the lowest row among equals).
    pub(crate) fn nearest(&self, query: &[f32]) -> Nearest {
        let mut best = Nearest {
            row: usize::MAX,
            squared_distance: f64::INFINITY,
        };
        let mut offsets = vec![0.0; self.descriptors.dimension()];
        self.search(&self.root, query, &mut best, 0.0, &mut offsets);
        best
    }

    /// Searches `node`, whose cell lies at least `reach` (squared) from the
    /// query: the sum over dimensions of the squared `offsets` from the
    /// query to the cell's faces (Arya and Mount's incremental distance, as
    /// FLANN's exact search uses). Bounding a far cell by every split on
    /// the way down, not only the last, is what lets a 33-dimensional tree
    /// prune.
    fn search(&self, node: &Node, query: &[f32], best: &mut Nearest, reach: f64, offsets: &mut [f64]) {
        match node {
            Node::Leaf(range) => {
                for &row in &self.order[range.clone()] {
                    let row = row as usize;
                    let Some(distance) =
                        squared_distance_within(query, self.descriptors.row(row), best.squared_distance)
                    else {
                        continue;
                    };
                    if distance < best.squared_distance
                        || (distance == best.squared_distance && row < best.row)
                    {
                        *best = Nearest {
                            row,
                            squared_distance: distance,
                        };
                    }
                }
            }
            Node::Split {
                dimension,
                value,
                below,
                above,
            } => {
                let offset = f64::from(query[*dimension]) - f64::from(*value);
                let (near, far) = if offset <= 0.0 {
                    (below, above)
                } else {
                    (above, below)
                };
                self.search(near, query, best, reach, offsets);
                let previous = offsets[*dimension];
                let far_reach = reach - previous * previous + offset * offset;
                // Equal distances stay in play (a lower row may tie), and
                // the bound, summed in another order than the distances,
                // is allowed a rounding's slack.
                if far_reach <= best.squared_distance * (1.0 + BOUND_SLACK) {
                    offsets[*dimension] = offset;
                    self.search(far, query, best, far_reach, offsets);
                    offsets[*dimension] = previous;
                }
            }
        }
    }
}

/// The relative slack of the cell bound against the best distance: far
/// above the rounding of a 33-term sum, far below any real gap.
const BOUND_SLACK: f64 = 1e-9;

/// The subtree over the rows `order[range]`: rows with the split
/// dimension's value `<= value` below, the rest above.
fn build(descriptors: &Descriptors, order: &mut [u32], range: std::ops::Range<usize>) -> Node {
    if range.len() <= LEAF_ROWS {
        return Node::Leaf(range);
    }
    let rows = &mut order[range.clone()];
    let dimension = widest_dimension(descriptors, rows);
    let value_of = |row: &u32| descriptors.row(*row as usize)[dimension];
    let middle = rows.len() / 2;
    rows.select_nth_unstable_by(middle, |a, b| value_of(a).total_cmp(&value_of(b)).then(a.cmp(b)));
    let value = value_of(&rows[middle]);
    // Everything equal to the median goes below, so the split is exact.
    let split = rows.iter().filter(|row| value_of(row) <= value).count();
    rows.sort_unstable_by(|a, b| (value_of(a) > value).cmp(&(value_of(b) > value)).then(a.cmp(b)));
    if split == rows.len() {
        return Node::Leaf(range);
    }
    let cut = range.start + split;
    Node::Split {
        dimension,
        value,
        below: Box::new(build(descriptors, order, range.start..cut)),
        above: Box::new(build(descriptors, order, cut..range.end)),
    }
}

/// The dimension along which `rows` vary the most (greatest variance,
/// the lowest dimension among equals). Variance rather than range, as
/// FLANN splits: a few outlying descriptors widen a range without making
/// the dimension a useful split for the rest.
fn widest_dimension(descriptors: &Descriptors, rows: &[u32]) -> usize {
    let count = rows.len() as f64;
    (0..descriptors.dimension())
        .map(|dimension| {
            let (sum, squares) = rows.iter().fold((0.0, 0.0), |(sum, squares), &row| {
                let value = f64::from(descriptors.row(row as usize)[dimension]);
                (sum + value, squares + value * value)
            });
            (squares / count - (sum / count).powi(2), dimension)
        })
        .fold((f64::NEG_INFINITY, 0), |best, candidate| {
            if candidate.0 > best.0 { candidate } else { best }
        })
        .1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tree_finds_what_a_scan_finds() {
        let mut state = 7u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        // Coarse values make ties common.
        let values: Vec<f32> = (0..2000 * 5).map(|_| (next() * 4.0).round()).collect();
        let descriptors = Descriptors::new(5, values).unwrap();
        let tree = DescriptorTree::new(&descriptors);
        for _ in 0..300 {
            let query: Vec<f32> = (0..5).map(|_| next() * 4.0).collect();
            let expected = (0..descriptors.len())
                .map(|row| {
                    (
                        squared_distance_within(&query, descriptors.row(row), f64::INFINITY).unwrap(),
                        row,
                    )
                })
                .fold((f64::INFINITY, usize::MAX), |best, candidate| {
                    if candidate.0 < best.0 { candidate } else { best }
                });
            let found = tree.nearest(&query);
            assert_eq!((found.squared_distance, found.row), expected);
        }
    }

    #[test]
    fn identical_rows_make_a_leaf() {
        let descriptors = Descriptors::new(2, vec![1.0; 200]).unwrap();
        let tree = DescriptorTree::new(&descriptors);
        assert_eq!(tree.nearest(&[0.0, 0.0]).row, 0);
    }
}
