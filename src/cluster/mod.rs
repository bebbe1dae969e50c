//! Clustering: [`dbscan::Dbscan`] (density-based clusters on a grid of
//! cells whose diagonal is the radius, [`cells`]) and
//! [`density_jump::DensityJump`] (a cloud split in two where its density
//! along an axis jumps).

mod cells;
pub(crate) mod dbscan;
pub(crate) mod density_jump;
mod parts;
