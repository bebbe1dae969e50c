//! Segmenting a cloud by a simple criterion: distance to a line
//! ([`Line`]) and distance to a colour. Both keep input order and every
//! attribute, compare in f64, and include points exactly at the threshold.

mod color;
mod line;

pub use line::Line;
