//! Cameras: depth images ([`DepthImage`], read and written as 16-bit PNG)
//! back-projected through pinhole intrinsics ([`PinholeIntrinsics`]), and
//! masks over organised clouds ([`ImageMask`]).

mod depth;
mod intrinsics;
mod mask;
mod png16;

pub use depth::DepthImage;
pub use intrinsics::PinholeIntrinsics;
pub use mask::ImageMask;
