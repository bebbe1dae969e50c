//! Segmenting a cloud by a simple criterion: distance to a line
//! ([`Line`]), distance to a colour, distance to another cloud
//! (subtraction). All keep input order and every attribute, compare in
//! f64, and include points exactly at the threshold.

mod color;
mod line;
mod subtract;

pub use line::Line;
