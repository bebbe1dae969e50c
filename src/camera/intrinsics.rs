//! Pinhole camera intrinsics, from the 3x3 matrix the SDK takes.

use crate::error::{Error, Result};

/// A pinhole camera's intrinsics in pixels: focal lengths `fx`, `fy`, the
/// principal point `cx`, `cy`, and the skew `s` (zero for nearly every
/// camera), as the matrix `[[fx, s, cx], [0, fy, cy], [0, 0, 1]]`.
///
/// A pixel `(u, v)` (column, row, from 0 at the top-left pixel's centre) at
/// depth `Z` is the point `Y = y Z`, `X = ((u - cx) / fx - s y / fx) Z`
/// with `y = (v - cy) / fy`, in f64 and rounded once: with `s = 0` the
/// SDK's `X = (u - cx) Z / fx`.
///
/// ```
/// let k = vitreous::PinholeIntrinsics::from_matrix([[600.0, 0.0, 320.0], [0.0, 600.0, 240.0], [0.0, 0.0, 1.0]])?;
/// assert_eq!((k.fx(), k.cy()), (600.0, 240.0));
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinholeIntrinsics {
    fx: f64,
    fy: f64,
    cx: f64,
    cy: f64,
    skew: f64,
}

impl PinholeIntrinsics {
    /// The intrinsics of the matrix `[[fx, s, cx], [0, fy, cy], [0, 0, 1]]`
    /// (row-major, as numpy and OpenCV write it).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `intrinsic_matrix` for a value that
    /// is not finite, a focal length that is not positive, or a matrix not
    /// of that shape (non-zero below the diagonal, a last row other than
    /// `[0, 0, 1]`).
    ///
    /// ```
    /// use vitreous::PinholeIntrinsics;
    /// assert!(PinholeIntrinsics::from_matrix([[600.0, 0.0, 320.0], [0.0, -600.0, 240.0], [0.0, 0.0, 1.0]]).is_err());
    /// assert!(PinholeIntrinsics::from_matrix([[600.0, 0.0, 320.0], [0.0, 600.0, 240.0], [0.0, 0.1, 1.0]]).is_err());
    /// ```
    pub fn from_matrix(matrix: [[f64; 3]; 3]) -> Result<Self> {
        let bad = |message: String| Err(Error::parameter("intrinsic_matrix", message));
        if !matrix.iter().flatten().all(|value| value.is_finite()) {
            return bad(format!("must be finite, got {matrix:?}"));
        }
        let [[fx, skew, cx], [below, fy, cy], last] = matrix;
        if below != 0.0 || last != [0.0, 0.0, 1.0] {
            return bad(format!(
                "must be [[fx, s, cx], [0, fy, cy], [0, 0, 1]], got {matrix:?}"
            ));
        }
        if fx <= 0.0 || fy <= 0.0 {
            return bad(format!(
                "must have positive focal lengths, got fx = {fx}, fy = {fy}"
            ));
        }
        Ok(PinholeIntrinsics { fx, fy, cx, cy, skew })
    }

    /// The horizontal focal length, in pixels.
    ///
    /// ```
    /// # let k = vitreous::PinholeIntrinsics::from_matrix([[600.0, 0.0, 320.0], [0.0, 610.0, 240.0], [0.0, 0.0, 1.0]])?;
    /// assert_eq!(k.fx(), 600.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn fx(&self) -> f64 {
        self.fx
    }

    /// The vertical focal length, in pixels.
    ///
    /// ```
    /// # let k = vitreous::PinholeIntrinsics::from_matrix([[600.0, 0.0, 320.0], [0.0, 610.0, 240.0], [0.0, 0.0, 1.0]])?;
    /// assert_eq!(k.fy(), 610.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn fy(&self) -> f64 {
        self.fy
    }

    /// The principal point's column, in pixels.
    ///
    /// ```
    /// # let k = vitreous::PinholeIntrinsics::from_matrix([[600.0, 0.0, 320.0], [0.0, 610.0, 240.0], [0.0, 0.0, 1.0]])?;
    /// assert_eq!(k.cx(), 320.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn cx(&self) -> f64 {
        self.cx
    }

    /// The principal point's row, in pixels.
    ///
    /// ```
    /// # let k = vitreous::PinholeIntrinsics::from_matrix([[600.0, 0.0, 320.0], [0.0, 610.0, 240.0], [0.0, 0.0, 1.0]])?;
    /// assert_eq!(k.cy(), 240.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn cy(&self) -> f64 {
        self.cy
    }

    /// The skew `s`, zero unless the matrix gave one.
    ///
    /// ```
    /// # let k = vitreous::PinholeIntrinsics::from_matrix([[600.0, 0.0, 320.0], [0.0, 610.0, 240.0], [0.0, 0.0, 1.0]])?;
    /// assert_eq!(k.skew(), 0.0);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn skew(&self) -> f64 {
        self.skew
    }
}
