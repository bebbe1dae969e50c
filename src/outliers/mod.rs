//! Outlier removal: statistical (the mean distance to the k nearest
//! against the cloud's spread) and by radius (too few neighbours within a
//! distance).

mod radius;
mod statistical;

pub use radius::RadiusOutlierRemoval;
pub use statistical::OutlierRemoval;
