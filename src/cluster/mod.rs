//! Clustering: [`dbscan::Dbscan`] (density-based clusters on the neighbour
//! index) and [`density_jump::DensityJump`] (a cloud split in two where its
//! density along an axis jumps).

pub(crate) mod dbscan;
pub(crate) mod density_jump;
