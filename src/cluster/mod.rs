//! Clustering: [`dbscan::Dbscan`] (density-based clusters on the neighbour
//! index).

pub(crate) mod dbscan;
