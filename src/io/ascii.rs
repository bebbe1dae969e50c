//! The ascii payload: one row a line (LF, CRLF or CR; blank lines skipped),
//! values separated by spaces or tabs. Vertex rows are split into work units
//! by a fast line scan and parsed in parallel. Every loop over a declared
//! count consumes a line per row, so it ends with the file.

use super::header::{Element, Header, PropertyKind};
use super::vertex::{VertexLayout, VertexSlots};
use crate::cloud::PointCloud;
use crate::parallel::{self, CHUNK_LEN};

/// Reads the vertex element `vertex` of an ascii file and checks the shape of
/// every row of the other elements.
///
/// # Errors
/// A message naming the element, row and property of a short row, a bad
/// token, a value out of its type's range, or a file that ends early.
pub(crate) fn read_ascii(bytes: &[u8], header: &Header, vertex: usize) -> Result<PointCloud, String> {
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

fn early_end(element: &Element, row: usize) -> String {
    format!(
        "element '{}' row {row}: file ends early ({} rows declared)",
        element.name, element.count
    )
}

/// Finds the work units of the vertex rows, then parses them in parallel.
/// The scan meets the end of the file before any buffer is reserved, so a
/// count the file cannot hold costs nothing.
fn read_vertices(
    lines: &mut Lines<'_>,
    element: &Element,
    layout: &VertexLayout,
) -> Result<PointCloud, String> {
    let count = element.count as usize;
    let mut unit_starts = Vec::new();
    for row in 0..count {
        if row % CHUNK_LEN == 0 {
            unit_starts.push(lines.offset);
        }
        lines.next_row().ok_or_else(|| early_end(element, row))?;
    }
    unit_starts.push(lines.offset);
    let bytes = lines.bytes;
    let mut buffers = layout.buffers(count);
    let parts: Vec<_> = buffers.chunks().into_iter().zip(unit_starts.windows(2)).collect();
    let results = parallel::map_parts(parts, |unit, (mut slots, range)| {
        let mut unit_lines = Lines::new(&bytes[..range[1]], range[0]);
        parse_unit(&mut unit_lines, element, layout, unit * CHUNK_LEN, &mut slots)
    });
    results.into_iter().collect::<Result<Vec<()>, String>>()?;
    Ok(buffers.into_cloud())
}

/// Parses the rows of one work unit into `slots`.
fn parse_unit(
    lines: &mut Lines<'_>,
    element: &Element,
    layout: &VertexLayout,
    first_row: usize,
    slots: &mut VertexSlots<'_>,
) -> Result<(), String> {
    let mut values = vec![0.0; element.properties.len()];
    for row in 0..slots.len() {
        let line = lines.next_row().expect("the unit was measured by the same scan");
        parse_row(line, element, first_row + row, Some(&mut values))?;
        layout.store(slots, row, |index| values[index]);
    }
    Ok(())
}

/// Checks one row's shape; with `values`, also parses every scalar into
/// `values[property index]`.
fn parse_row(
    line: &[u8],
    element: &Element,
    row: usize,
    mut values: Option<&mut Vec<f64>>,
) -> Result<(), String> {
    let mut tokens = line
        .split(|b| matches!(b, b' ' | b'\t' | b'\x0c' | b'\x0b'))
        .filter(|token| !token.is_empty());
    for (index, property) in element.properties.iter().enumerate() {
        let mut next = |what: &str| {
            tokens.next().ok_or_else(|| {
                format!(
                    "element '{}' row {row}: property '{}': early end of line (no {what})",
                    element.name, property.name
                )
            })
        };
        let bad = |token: &[u8], scalar: super::scalar::Scalar| {
            format!(
                "element '{}' row {row}: property '{}': '{}' is not a valid {}",
                element.name,
                property.name,
                String::from_utf8_lossy(&token[..token.len().min(40)]),
                scalar.name()
            )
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
        Some(extra) => Err(format!(
            "element '{}' row {row}: more values than the {} properties declared (next: '{}')",
            element.name,
            element.properties.len(),
            String::from_utf8_lossy(&extra[..extra.len().min(40)])
        )),
    }
}

/// Non-blank lines of the payload, split on LF, CR or CRLF.
struct Lines<'a> {
    bytes: &'a [u8],
    offset: usize,
}

impl<'a> Lines<'a> {
    fn new(bytes: &'a [u8], offset: usize) -> Self {
        Lines { bytes, offset }
    }

    /// The next line holding anything but white space.
    fn next_row(&mut self) -> Option<&'a [u8]> {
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
