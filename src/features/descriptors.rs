//! [`Descriptors`]: one fixed-length feature vector per point, as FPFH
//! produces them and feature matching consumes them.

use crate::error::{Error, Result};

/// One descriptor of `dimension` values per point, rows in point order,
/// every value finite.
///
/// ```
/// let descriptors = vitreous::Descriptors::new(2, vec![1.0, 0.0, 0.5, 0.5])?;
/// assert_eq!((descriptors.len(), descriptors.dimension()), (2, 2));
/// assert_eq!(descriptors.row(1), &[0.5, 0.5]);
/// # Ok::<(), vitreous::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Descriptors {
    dimension: usize,
    values: Vec<f32>,
}

impl Descriptors {
    /// The descriptors whose rows are the consecutive `dimension` values of
    /// `values`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `features` when `dimension` is 0,
    /// `values` is not a whole number of rows, or a value is not finite
    /// (its row and column named).
    ///
    /// ```
    /// assert!(vitreous::Descriptors::new(3, vec![1.0; 4]).is_err());
    /// assert!(vitreous::Descriptors::new(2, vec![1.0, f32::NAN]).is_err());
    /// ```
    pub fn new(dimension: usize, values: Vec<f32>) -> Result<Self> {
        if dimension == 0 {
            return Err(Error::parameter(
                "features",
                "must have at least one column, got 0",
            ));
        }
        if !values.len().is_multiple_of(dimension) {
            return Err(Error::parameter(
                "features",
                format!("{} values are not rows of {dimension}", values.len()),
            ));
        }
        if let Some(at) = values.iter().position(|value| !value.is_finite()) {
            return Err(Error::parameter(
                "features",
                format!(
                    "row {} column {} is {}: every value must be finite",
                    at / dimension,
                    at % dimension,
                    values[at]
                ),
            ));
        }
        Ok(Descriptors { dimension, values })
    }

    /// The descriptors of `rows`, one row per point.
    ///
    /// # Errors
    /// As [`Descriptors::new`].
    ///
    /// ```
    /// let descriptors = vitreous::Descriptors::from_rows(&[[1.0f32, 2.0, 3.0], [4.0, 5.0, 6.0]])?;
    /// assert_eq!(descriptors.row(0), &[1.0, 2.0, 3.0]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn from_rows<const D: usize>(rows: &[[f32; D]]) -> Result<Self> {
        Self::new(D, rows.iter().flatten().copied().collect())
    }

    /// Values per descriptor.
    ///
    /// ```
    /// assert_eq!(vitreous::Descriptors::new(4, vec![0.0; 8])?.dimension(), 4);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// How many descriptors (points).
    ///
    /// ```
    /// assert_eq!(vitreous::Descriptors::new(4, vec![0.0; 8])?.len(), 2);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn len(&self) -> usize {
        self.values.len() / self.dimension
    }

    /// Whether there are no descriptors.
    ///
    /// ```
    /// assert!(vitreous::Descriptors::new(4, Vec::new())?.is_empty());
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// The descriptor of point `index`.
    ///
    /// # Panics
    /// When `index >= self.len()`, as slice indexing does.
    ///
    /// ```
    /// let descriptors = vitreous::Descriptors::new(2, vec![1.0, 2.0, 3.0, 4.0])?;
    /// assert_eq!(descriptors.row(1), &[3.0, 4.0]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn row(&self, index: usize) -> &[f32] {
        &self.values[index * self.dimension..(index + 1) * self.dimension]
    }

    /// Every descriptor, in point order.
    ///
    /// ```
    /// let descriptors = vitreous::Descriptors::new(2, vec![1.0, 2.0, 3.0, 4.0])?;
    /// assert_eq!(descriptors.rows().map(|row| row[0]).collect::<Vec<_>>(), [1.0, 3.0]);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn rows(&self) -> std::slice::ChunksExact<'_, f32> {
        self.values.chunks_exact(self.dimension)
    }

    /// All values, row after row.
    ///
    /// ```
    /// let descriptors = vitreous::Descriptors::new(2, vec![1.0, 2.0, 3.0, 4.0])?;
    /// assert_eq!(descriptors.as_slice().len(), 4);
    /// # Ok::<(), vitreous::Error>(())
    /// ```
    pub fn as_slice(&self) -> &[f32] {
        &self.values
    }
}
