//! The ascii payload: one row a line (LF, CRLF or CR; blank lines skipped),
//! values separated by spaces or tabs. Vertex rows are counted and parsed in
//! parallel pieces of the file. Every loop over a declared
//! count consumes a line per row, so it ends with the file.

use super::error::{PlyError, PlyErrorKind, PlyResult};
use super::header::{Element, Header, PropertyKind};
use super::scalar::Scalar;
use super::vertex::VertexLayout;
use crate::cloud::PointCloud;
use crate::cloud::buffers::CloudSlots;
use crate::kernel::parallel;

/// Reads the vertex element `vertex` of an ascii file and checks the shape of
/// every row of the other elements.
///
/// # Errors
/// A message naming the element, row and property of a short row, a bad
/// token, a value out of its type's range, or a file that ends early.
pub(crate) fn read_ascii(bytes: &[u8], header: &Header, vertex: usize) -> PlyResult<PointCloud> {
    let layout = VertexLayout::new(&header.elements[vertex])?;
    let mut lines = Lines::new(bytes, header.payload_start);
    let mut cloud = None;
    for (index, element) in header.elements.iter().enumerate() {
        if element.properties.is_empty() {
            continue;
        }
        if index == vertex {
            cloud = Some(read_vertices(&mut lines, element, &layout)?);
        } else {
            for row in 0..element.count as usize {
                let line = lines.next_row().ok_or_else(|| early_end(element, row))?;
                parse_row(line, element, row, None)?;
            }
        }
    }
    Ok(cloud.unwrap_or_else(|| PointCloud::new(Vec::new())))
}

fn early_end(element: &Element, row: usize) -> Box<PlyError> {
    PlyError::new(
        PlyErrorKind::Truncated,
        format!(
            "element '{}' row {row}: file ends early ({} rows declared)",
            element.name, element.count
        ),
    )
    .in_element(&element.name)
    .at_row(row)
}

/// Bytes per work unit of the ascii vertex rows (each unit ends at a line end).
const PIECE_BYTES: usize = 1 << 20;

/// Reads the vertex rows in parallel: the rest of the file is cut into
/// pieces at line ends, the rows of each piece are counted in parallel, and
/// each piece then parses its share of the rows straight into place. No
/// buffer is reserved before the rows are known to exist.
fn read_vertices(lines: &mut Lines<'_>, element: &Element, layout: &VertexLayout) -> PlyResult<PointCloud> {
    let count = element.count as usize;
    let bytes = lines.bytes;
    let pieces = piece_bounds(bytes, lines.offset);
    let rows_per_piece = parallel::map_parts(pieces.clone(), |_, (start, end)| {
        let mut piece = Lines::new(&bytes[..end], start);
        std::iter::from_fn(|| piece.next_row()).count()
    });
    let mut shares = Vec::with_capacity(pieces.len());
    let mut first_rows = Vec::with_capacity(pieces.len());
    let mut assigned = 0;
    for rows in rows_per_piece {
        first_rows.push(assigned);
        let share = rows.min(count - assigned);
        shares.push(share);
        assigned += share;
    }
    if assigned < count {
        return Err(early_end(element, assigned));
    }
    let mut buffers = layout.buffers(count);
    let work: Vec<_> = buffers
        .split(&shares)
        .into_iter()
        .zip(pieces)
        .zip(first_rows)
        .collect();
    let ends = parallel::map_parts(work, |_, ((mut slots, (start, end)), first_row)| {
        let mut piece = Lines::new(&bytes[..end], start);
        parse_rows(&mut piece, element, layout, first_row, &mut slots)?;
        Ok(piece.offset)
    });
    let ends = ends.into_iter().collect::<PlyResult<Vec<usize>>>()?;
    if let Some(last) = shares.iter().rposition(|&share| share > 0) {
        lines.offset = ends[last];
    }
    Ok(buffers.into_cloud())
}

/// `[start, end)` pieces of about [`PIECE_BYTES`] from `offset` to the end of
/// `bytes`, each ending just after a line end (or at the end of the file).
fn piece_bounds(bytes: &[u8], offset: usize) -> Vec<(usize, usize)> {
    let mut pieces = Vec::new();
    let mut start = offset.min(bytes.len());
    while start < bytes.len() {
        let target = (start + PIECE_BYTES).min(bytes.len());
        let end = memchr::memchr2(b'\n', b'\r', &bytes[target..]).map_or(bytes.len(), |at| target + at + 1);
        pieces.push((start, end));
        start = end;
    }
    pieces
}

/// Parses `slots.len()` rows from `lines` into `slots`.
fn parse_rows(
    lines: &mut Lines<'_>,
    element: &Element,
    layout: &VertexLayout,
    first_row: usize,
    slots: &mut CloudSlots<'_>,
) -> PlyResult<()> {
    let mut values = vec![0.0; element.properties.len()];
    let scalars: Option<Vec<Scalar>> = element
        .properties
        .iter()
        .map(|property| match property.kind {
            PropertyKind::Scalar(scalar) => Some(scalar),
            PropertyKind::List { .. } => None,
        })
        .collect();
    for row in 0..slots.len() {
        let fast = scalars
            .as_deref()
            .and_then(|scalars| parse_scalar_row(lines.bytes, lines.offset, scalars, &mut values));
        match fast {
            Some(next) => lines.offset = next,
            None => {
                // Lists, blank lines, or a bad row: the general parser reads
                // it or says what is wrong.
                let line = lines.next_row().expect("the rows were counted by the same scan");
                parse_row(line, element, first_row + row, Some(&mut values))?;
            }
        }
        layout.store(slots, row, |index| values[index]);
    }
    Ok(())
}

/// The fast path for rows of scalars only: when the row at `offset` starts
/// right there and holds exactly one valid value of each type in `scalars`,
/// parses them into `values` and gives the offset after its line end. Each
/// value is parsed where it starts and must end at a separator, so the row
/// is read once, neither searched for its end nor split into tokens first.
/// `None` (blank lines, leading blanks, lists, anything odd) sends the row
/// to the general parser, which reads the same rows.
#[inline]
fn parse_scalar_row(bytes: &[u8], offset: usize, scalars: &[Scalar], values: &mut [f64]) -> Option<usize> {
    let rest = &bytes[offset..];
    if rest
        .first()
        .is_none_or(|&b| is_separator(b) || b == b'\n' || b == b'\r')
    {
        return None;
    }
    let mut position = 0;
    for (index, (slot, scalar)) in values.iter_mut().zip(scalars).enumerate() {
        if index > 0 {
            if !rest.get(position).is_some_and(|&b| is_separator(b)) {
                return None;
            }
            position = skip_separators(rest, position);
        }
        let (value, used) = scalar.parse_prefix(&rest[position..])?;
        *slot = value;
        position += used;
    }
    position = skip_separators(rest, position);
    let used = match (rest.get(position), rest.get(position + 1)) {
        (None, _) => position,
        (Some(b'\r'), Some(b'\n')) => position + 2,
        (Some(b'\n' | b'\r'), _) => position + 1,
        _ => return None,
    };
    Some(offset + used)
}

/// Whether `b` separates values on a line.
#[inline]
fn is_separator(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\x0b' | b'\x0c')
}

/// The first position at or after `position` that is not a separator.
#[inline]
fn skip_separators(line: &[u8], mut position: usize) -> usize {
    while line.get(position).is_some_and(|&b| is_separator(b)) {
        position += 1;
    }
    position
}

/// Checks one row's shape; with `values`, also parses every scalar into
/// `values[property index]`.
fn parse_row(line: &[u8], element: &Element, row: usize, mut values: Option<&mut Vec<f64>>) -> PlyResult<()> {
    let mut tokens = Tokens { line, position: 0 };
    for (index, property) in element.properties.iter().enumerate() {
        let mut next = |what: &str| {
            tokens.next().ok_or_else(|| {
                PlyError::new(
                    PlyErrorKind::Truncated,
                    format!(
                        "element '{}' row {row}: property '{}': early end of line (no {what})",
                        element.name, property.name
                    ),
                )
                .in_element(&element.name)
                .at_row(row)
                .at_property(&property.name)
            })
        };
        let bad = |token: &[u8], scalar: Scalar| {
            PlyError::new(
                PlyErrorKind::BadValue,
                format!(
                    "element '{}' row {row}: property '{}': '{}' is not a valid {}",
                    element.name,
                    property.name,
                    String::from_utf8_lossy(&token[..token.len().min(40)]),
                    scalar.name()
                ),
            )
            .in_element(&element.name)
            .at_row(row)
            .at_property(&property.name)
        };
        match property.kind {
            PropertyKind::Scalar(scalar) => {
                let token = next("value")?;
                if let Some(values) = values.as_deref_mut() {
                    values[index] = scalar.parse(token).ok_or_else(|| bad(token, scalar))?;
                }
            }
            PropertyKind::List { count, item } => {
                let token = next("list length")?;
                let length = count
                    .parse(token)
                    .filter(|n| *n >= 0.0)
                    .ok_or_else(|| bad(token, count))?;
                for _ in 0..length as u64 {
                    let token = next("list item")?;
                    if values.is_some() {
                        item.parse(token).ok_or_else(|| bad(token, item))?;
                    }
                }
            }
        }
    }
    match tokens.next() {
        None => Ok(()),
        Some(extra) => Err(PlyError::new(
            PlyErrorKind::BadValue,
            format!(
                "element '{}' row {row}: more values than the {} properties declared (next: '{}')",
                element.name,
                element.properties.len(),
                String::from_utf8_lossy(&extra[..extra.len().min(40)])
            ),
        )
        .in_element(&element.name)
        .at_row(row)),
    }
}

/// The values of one line, separated by spaces, tabs or form feeds.
pub(crate) struct Tokens<'a> {
    line: &'a [u8],
    position: usize,
}

impl<'a> Tokens<'a> {
    /// The values of `line`.
    pub(crate) fn new(line: &'a [u8]) -> Self {
        Tokens { line, position: 0 }
    }
}

impl<'a> Iterator for Tokens<'a> {
    type Item = &'a [u8];

    #[inline]
    fn next(&mut self) -> Option<&'a [u8]> {
        let line = self.line;
        let start = skip_separators(line, self.position);
        if start == line.len() {
            self.position = start;
            return None;
        }
        let mut end = start + 1;
        while end < line.len() && !is_separator(line[end]) {
            end += 1;
        }
        self.position = end;
        Some(&line[start..end])
    }
}

/// Non-blank lines of the payload, split on LF, CR or CRLF.
pub(crate) struct Lines<'a> {
    bytes: &'a [u8],
    offset: usize,
}

impl<'a> Lines<'a> {
    pub(crate) fn new(bytes: &'a [u8], offset: usize) -> Self {
        Lines { bytes, offset }
    }

    /// The next line holding anything but white space.
    pub(crate) fn next_row(&mut self) -> Option<&'a [u8]> {
        loop {
            let rest = self.bytes.get(self.offset..).filter(|rest| !rest.is_empty())?;
            let end = memchr::memchr2(b'\n', b'\r', rest).unwrap_or(rest.len());
            self.offset += (end + 1).min(rest.len());
            let line = &rest[..end];
            if line.iter().any(|b| !b.is_ascii_whitespace()) {
                return Some(line);
            }
        }
    }
}
