//! Weighted sample elimination (Yuksel 2015, "Sample Elimination for
//! Generating Poisson Disk Sample Sets"): every point is weighed by how
//! close its neighbours are, and the heaviest is removed, its neighbours
//! lightened, until as many points are left as wanted.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::cloud::PointCloud;
use crate::error::{Error, Result};
use crate::neighbors::index::NeighborIndex;
use crate::neighbors::lists::QuerySelf;

/// The paper's exponent of the weight function.
const ALPHA: f64 = 8.0;
/// The paper's share of the largest radius below which neighbours weigh
/// the same, and how it falls as fewer points are eliminated.
const BETA: f64 = 0.65;
/// See [`BETA`].
const GAMMA: f64 = 1.5;

/// A point in the heap: heaviest first, the lowest index first among
/// equal weights, so the elimination order is fixed.
#[derive(PartialEq)]
struct Candidate {
    weight: f64,
    index: usize,
}

impl Eq for Candidate {}

impl Ord for Candidate {
    fn cmp(&self, other: &Self) -> Ordering {
        self.weight
            .total_cmp(&other.weight)
            .then(other.index.cmp(&self.index))
    }
}

impl PartialOrd for Candidate {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// `wanted` of `cloud`'s points (fewer than all), spread over a surface of
/// `area`, with their attributes, in input order. The largest Poisson-disk
/// radius is the paper's for `wanted` points on a 2D domain of `area`:
/// `sqrt(area / (2 sqrt(3) wanted))`.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `mesh` when `area` is not positive;
/// as [`NeighborIndex::new`]: a non-finite position.
pub(super) fn eliminate(cloud: &PointCloud, wanted: usize, area: f64) -> Result<PointCloud> {
    if !(area > 0.0 && area.is_finite()) {
        return Err(Error::parameter(
            "mesh",
            format!("has no area to sample ({area})"),
        ));
    }
    let len = cloud.len();
    if len <= wanted {
        return Ok(cloud.clone());
    }
    let r_max = (area / (2.0 * 3f64.sqrt() * wanted as f64)).sqrt();
    let r_min = r_max * BETA * (1.0 - (wanted as f64 / len as f64).powf(GAMMA));
    let reach = 2.0 * r_max;
    let weight = |squared: f32| {
        let distance = f64::from(squared).sqrt().max(2.0 * r_min);
        (1.0 - distance / reach).max(0.0).powf(ALPHA)
    };
    let index = NeighborIndex::new(cloud)?;
    let neighbours = index.within_radius_of_each(reach, None, QuerySelf::Excluded)?;
    let mut weights: Vec<f64> = (0..len)
        .map(|point| {
            neighbours
                .of(point)
                .iter()
                .map(|n| weight(n.squared_distance))
                .sum()
        })
        .collect();
    let mut heap: BinaryHeap<Candidate> = weights
        .iter()
        .enumerate()
        .map(|(index, &weight)| Candidate { weight, index })
        .collect();
    let mut removed = vec![false; len];
    let mut left = len;
    while left > wanted {
        let Some(Candidate {
            weight: heaviest,
            index: point,
        }) = heap.pop()
        else {
            break;
        };
        // Entries left behind when a weight fell are skipped.
        if removed[point] || heaviest.to_bits() != weights[point].to_bits() {
            continue;
        }
        removed[point] = true;
        left -= 1;
        for neighbour in neighbours.of(point) {
            let other = neighbour.index as usize;
            if !removed[other] {
                weights[other] -= weight(neighbour.squared_distance);
                heap.push(Candidate {
                    weight: weights[other],
                    index: other,
                });
            }
        }
    }
    let kept: Vec<usize> = (0..len).filter(|&point| !removed[point]).collect();
    Ok(cloud.gather(&kept))
}
