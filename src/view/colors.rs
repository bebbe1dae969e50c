//! The colours both views draw a plane in, so a picture and the Rerun viewer
//! show a skill alike.

/// The plane rectangle.
pub(crate) const PLANE_GREEN: [u8; 3] = [30, 170, 60];

/// The plane's normal arrow.
pub(crate) const NORMAL_RED: [u8; 3] = [220, 30, 30];
