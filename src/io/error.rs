//! [`PlyError`]: what is wrong with a PLY file and where, as fields a caller
//! can act on, with the message a person reads.

use std::fmt;

/// The kind of fault a PLY file has.
///
/// ```
/// use vitreous::{Error, io::PlyErrorKind};
///
/// let truncated = b"ply\nformat binary_little_endian 1.0\nelement vertex 2\n\
///     property float x\nproperty float y\nproperty float z\nend_header\n";
/// match vitreous::io::parse_point_cloud(truncated, &Default::default()) {
///     Err(Error::Ply(error)) => assert_eq!(error.kind, PlyErrorKind::CountExceedsBytes),
///     other => panic!("{other:?}"),
/// }
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum PlyErrorKind {
    /// Not a PLY file, or a header line that cannot be parsed: no `ply`
    /// magic, no `end_header`, a malformed or repeated declaration, a list
    /// whose length type is not an integer, text that is not ASCII.
    HeaderSyntax,
    /// A format or version the reader does not know (PLY 1.x only).
    UnsupportedFormat,
    /// A property or element the cloud needs is missing or of the wrong
    /// shape: no `vertex` element, no `x`/`y`/`z`, a coordinate declared as
    /// a list.
    MissingProperty,
    /// The payload ends before the rows it declares do.
    Truncated,
    /// A value that is not valid for its type, a negative list length, or
    /// more values on an ascii row than the properties declared.
    BadValue,
    /// An element declares more rows than the bytes left could hold, caught
    /// before anything is allocated for them.
    CountExceedsBytes,
    /// A header longer than the reader accepts.
    TooLarge,
    /// Reading the file failed part-way through the payload.
    Read,
}

/// A PLY file (or byte stream) that cannot be read as a point cloud: the
/// kind of fault, where it is, and a message naming it.
///
/// Every position field is set where it applies: the header `line` for
/// header faults; the `element`, `row`, `property` and byte `offset` for
/// payload faults (ascii payloads have no byte offset).
///
/// ```
/// use vitreous::{Error, io::PlyErrorKind};
///
/// let bad = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
///     property float y\nproperty float z\nend_header\n1 2 oops\n";
/// let Err(Error::Ply(error)) = vitreous::io::parse_point_cloud(bad, &Default::default()) else {
///     panic!("a bad value must be an error");
/// };
/// assert_eq!(error.kind, PlyErrorKind::BadValue);
/// assert_eq!((error.element.as_deref(), error.row, error.property.as_deref()), (Some("vertex"), Some(0), Some("z")));
/// assert_eq!(error.to_string(), "<bytes>: element 'vertex' row 0: property 'z': 'oops' is not a valid float");
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct PlyError {
    /// The path, or `<bytes>` / `<reader>` for in-memory input.
    pub source_name: String,
    /// What kind of fault it is.
    pub kind: PlyErrorKind,
    /// The header line (1-based), for header faults.
    pub line: Option<usize>,
    /// The element concerned.
    pub element: Option<String>,
    /// The row of that element (0-based).
    pub row: Option<u64>,
    /// The property concerned.
    pub property: Option<String>,
    /// The byte offset in the file (binary payloads).
    pub offset: Option<u64>,
    /// Where in the file and what went wrong, in words.
    pub message: String,
}

impl fmt::Display for PlyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.source_name, self.message)
    }
}

impl std::error::Error for PlyError {}

impl PlyError {
    /// A fault of `kind` described by `message`, at no position yet (boxed,
    /// as the reader's results carry it, so that they stay small).
    pub(crate) fn new(kind: PlyErrorKind, message: impl Into<String>) -> Box<Self> {
        Box::new(PlyError {
            source_name: String::new(),
            kind,
            line: None,
            element: None,
            row: None,
            property: None,
            offset: None,
            message: message.into(),
        })
    }

    /// At header line `line`.
    pub(crate) fn at_line(mut self: Box<Self>, line: usize) -> Box<Self> {
        self.line = Some(line);
        self
    }

    /// In the element named `element`.
    pub(crate) fn in_element(mut self: Box<Self>, element: &str) -> Box<Self> {
        self.element = Some(element.to_string());
        self
    }

    /// At row `row` of its element.
    pub(crate) fn at_row(mut self: Box<Self>, row: usize) -> Box<Self> {
        self.row = Some(row as u64);
        self
    }

    /// At the property named `property`.
    pub(crate) fn at_property(mut self: Box<Self>, property: &str) -> Box<Self> {
        self.property = Some(property.to_string());
        self
    }

    /// At byte `offset` of the file.
    pub(crate) fn at_offset(mut self: Box<Self>, offset: usize) -> Box<Self> {
        self.offset = Some(offset as u64);
        self
    }

    /// The message with `prefix` before it (`header ` for header faults).
    pub(crate) fn prefixed(mut self: Box<Self>, prefix: &str) -> Box<Self> {
        self.message.insert_str(0, prefix);
        self
    }

    /// Named after the input it came from.
    pub(crate) fn from_source(mut self: Box<Self>, source_name: impl Into<String>) -> Box<Self> {
        self.source_name = source_name.into();
        self
    }
}

/// Results of the PLY reader's internals.
pub(crate) type PlyResult<T> = std::result::Result<T, Box<PlyError>>;
