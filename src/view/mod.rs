//! Showing a skill's input and output: before/after pictures (feature
//! `render`) and logging to the Rerun viewer (feature `rerun`), which share
//! how a plane is sized to a cloud and the colours it is drawn in.

pub(crate) mod colors;
pub(crate) mod footprint;
#[cfg(feature = "render")]
pub mod render;
#[cfg(feature = "rerun")]
pub mod rerun_log;
