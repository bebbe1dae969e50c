//! The connected parts of DBSCAN's core points: a lock-free union-find
//! whose links always hang the larger root under the smaller, so that each
//! part's root ends as its lowest index whatever order parallel passes link
//! in, and the parts numbered by those roots.

use std::sync::atomic::{AtomicU32, Ordering};

/// No cluster: noise, or a point that is not core.
pub(super) const NOISE: u32 = u32::MAX;

/// Every point of a cloud of `len` points in a part of its own.
pub(super) fn singletons(len: usize) -> Vec<AtomicU32> {
    (0..len as u32).map(AtomicU32::new).collect()
}

/// The root of `point`'s part, halving the path on the way.
pub(super) fn root(parent: &[AtomicU32], mut point: u32) -> u32 {
    loop {
        let up = parent[point as usize].load(Ordering::Acquire);
        if up == point {
            return point;
        }
        let above = parent[up as usize].load(Ordering::Acquire);
        if above != up {
            // Either value is an ancestor at or below the root: a lost race
            // only leaves a longer path.
            let _ = parent[point as usize].compare_exchange(up, above, Ordering::AcqRel, Ordering::Acquire);
        }
        point = up;
    }
}

/// Joins the parts of `a` and `b`, the larger root under the smaller.
pub(super) fn link(parent: &[AtomicU32], a: u32, b: u32) {
    loop {
        let (root_a, root_b) = (root(parent, a), root(parent, b));
        if root_a == root_b {
            return;
        }
        let (low, high) = (root_a.min(root_b), root_a.max(root_b));
        if parent[high as usize]
            .compare_exchange(high, low, Ordering::AcqRel, Ordering::Acquire)
            .is_ok()
        {
            return;
        }
    }
}

/// Each core point's cluster number ([`NOISE`] for the others): parts
/// numbered `0, 1, ...` in the order of their lowest point, which is their
/// root.
pub(super) fn numbered(core: &[bool], parent: &[AtomicU32]) -> Vec<u32> {
    let roots: Vec<u32> = (0..core.len() as u32)
        .map(|point| {
            if core[point as usize] {
                root(parent, point)
            } else {
                NOISE
            }
        })
        .collect();
    let mut number = vec![NOISE; core.len()];
    let mut clusters = 0;
    for point in 0..core.len() {
        if core[point] && roots[point] as usize == point {
            number[point] = clusters;
            clusters += 1;
        }
    }
    numbers_of_roots(&roots, &number)
}

/// Each of `roots` ([`NOISE`] for a point that is not core) replaced by its
/// part's number, `number_of_root` at the root.
pub(super) fn numbers_of_roots(roots: &[u32], number_of_root: &[u32]) -> Vec<u32> {
    roots
        .iter()
        .map(|&root| {
            if root == NOISE {
                NOISE
            } else {
                number_of_root[root as usize]
            }
        })
        .collect()
}
