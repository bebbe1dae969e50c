//! The binary payload (either byte order): fixed-stride rows decoded in
//! parallel work units, list-bearing rows walked one by one, every length
//! checked against the bytes that remain before anything is reserved.

use super::error::{PlyError, PlyErrorKind, PlyResult};
use super::header::{Element, Format, Header, PropertyKind};
use super::scalar::Scalar;
use super::vertex::{ColumnSource, VertexLayout};
use crate::cloud::PointCloud;
use crate::cloud::buffers::{CloudBuffers, CloudSlots};
use crate::kernel::parallel::{self, CHUNK_LEN};

/// Reads the vertex element `vertex` of a binary file and checks that every
/// other element is complete.
///
/// # Errors
/// A message naming the element, row and property where the payload ends
/// early or holds a negative list length.
pub(crate) fn read_binary(bytes: &[u8], header: &Header, vertex: usize) -> PlyResult<PointCloud> {
    let big_endian = header.format == Format::BinaryBigEndian;
    let layout = VertexLayout::new(&header.elements[vertex])?;
    let mut offset = header.payload_start;
    let mut cloud = None;
    for (index, element) in header.elements.iter().enumerate() {
        if index == vertex {
            let (points, end) = read_vertices(bytes, offset, element, &layout, big_endian)?;
            cloud = Some(points);
            offset = end;
        } else {
            offset = skip_element(bytes, offset, element, big_endian)?;
        }
    }
    Ok(cloud.expect("the vertex element is one of the elements"))
}

/// Checks that `elements`, starting at `offset`, are complete.
pub(crate) fn skip_elements(
    bytes: &[u8],
    offset: usize,
    elements: &[Element],
    big_endian: bool,
) -> PlyResult<()> {
    elements
        .iter()
        .try_fold(offset, |offset, element| {
            skip_element(bytes, offset, element, big_endian)
        })
        .map(|_| ())
}

/// The offset just past `element`'s rows starting at `offset`.
pub(crate) fn skip_element(
    bytes: &[u8],
    offset: usize,
    element: &Element,
    big_endian: bool,
) -> PlyResult<usize> {
    check_room(bytes, offset, element)?;
    if let Some(size) = element.fixed_row_size() {
        return Ok(offset + size * element.count as usize);
    }
    let mut offset = offset;
    let mut scalars = Vec::new();
    for row in 0..element.count as usize {
        offset = walk_row(bytes, offset, element, row, big_endian, &mut scalars)?;
    }
    Ok(offset)
}

/// Checks that `element.count` rows of at least the element's minimum row
/// size fit in what remains, so no count can make the reader reserve or
/// loop for more than the file holds.
fn check_room(bytes: &[u8], offset: usize, element: &Element) -> PlyResult<()> {
    check_room_for(element, bytes.len().saturating_sub(offset) as u64, offset)
}

/// [`check_room`] with `remaining` bytes left at `offset`.
pub(crate) fn check_room_for(element: &Element, remaining: u64, offset: usize) -> PlyResult<()> {
    let needed = (element.min_row_size() as u64).checked_mul(element.count);
    match needed {
        Some(needed) if needed <= remaining => Ok(()),
        _ => Err(PlyError::new(
            PlyErrorKind::CountExceedsBytes,
            format!(
                "element '{}' declares {} rows of at least {} bytes but only {remaining} bytes remain at offset {offset}",
                element.name,
                element.count,
                element.min_row_size()
            ),
        )
        .in_element(&element.name)
        .at_offset(offset)),
    }
}

/// Walks one row from `offset`, recording in `scalars` the (offset, type) of
/// each scalar property, in declaration order with lists as `None`; returns
/// the offset past the row.
fn walk_row(
    bytes: &[u8],
    mut offset: usize,
    element: &Element,
    row: usize,
    big_endian: bool,
    scalars: &mut Vec<Option<(usize, Scalar)>>,
) -> PlyResult<usize> {
    scalars.clear();
    for property in &element.properties {
        let early_end = || {
            PlyError::new(
                PlyErrorKind::Truncated,
                format!(
                    "element '{}' row {row}: property '{}': payload ends early at offset {offset}",
                    element.name, property.name
                ),
            )
            .in_element(&element.name)
            .at_row(row)
            .at_property(&property.name)
            .at_offset(offset)
        };
        match property.kind {
            PropertyKind::Scalar(scalar) => {
                scalars.push(Some((offset, scalar)));
                offset = offset
                    .checked_add(scalar.size())
                    .filter(|end| *end <= bytes.len())
                    .ok_or_else(early_end)?;
            }
            PropertyKind::List { count, item } => {
                scalars.push(None);
                let count_end = offset + count.size();
                let raw = bytes.get(offset..count_end).ok_or_else(early_end)?;
                let length = count.decode(raw, big_endian);
                if length < 0.0 {
                    return Err(PlyError::new(
                        PlyErrorKind::BadValue,
                        format!(
                            "element '{}' row {row}: property '{}': negative list length {length}",
                            element.name, property.name
                        ),
                    )
                    .in_element(&element.name)
                    .at_row(row)
                    .at_property(&property.name)
                    .at_offset(offset));
                }
                offset = (length as usize)
                    .checked_mul(item.size())
                    .and_then(|size| count_end.checked_add(size))
                    .filter(|end| *end <= bytes.len())
                    .ok_or_else(early_end)?;
            }
        }
    }
    Ok(offset)
}

/// Decodes the vertex rows starting at `offset`; returns the cloud and the
/// offset past the rows.
fn read_vertices(
    bytes: &[u8],
    offset: usize,
    element: &Element,
    layout: &VertexLayout,
    big_endian: bool,
) -> PlyResult<(PointCloud, usize)> {
    check_room(bytes, offset, element)?;
    let count = element.count as usize;
    let mut buffers = layout.buffers(count);
    let end = match element.fixed_row_size() {
        Some(stride) => {
            let payload = &bytes[offset..offset + stride * count];
            decode_fixed_rows(payload, element, layout, big_endian, buffers.chunks());
            offset + stride * count
        }
        None => decode_walked_rows(bytes, offset, element, layout, big_endian, &mut buffers)?,
    };
    Ok((buffers.into_cloud(), end))
}

/// Fixed-stride rows (no lists), decoded into consecutive work units of
/// `CHUNK_LEN` rows (`units`, which `payload` fills exactly) in parallel, one
/// attribute column at a time with the type dispatch outside the loop.
pub(crate) fn decode_fixed_rows(
    payload: &[u8],
    element: &Element,
    layout: &VertexLayout,
    big_endian: bool,
    units: Vec<CloudSlots<'_>>,
) {
    let stride = element.fixed_row_size().expect("fixed rows hold no lists");
    let mut offsets = Vec::with_capacity(element.properties.len());
    let mut offset = 0;
    for property in &element.properties {
        offsets.push(offset);
        if let PropertyKind::Scalar(scalar) = property.kind {
            offset += scalar.size();
        }
    }
    let parts: Vec<_> = units
        .into_iter()
        .zip(payload.chunks(CHUNK_LEN * stride))
        .collect();
    parallel::map_parts(parts, |_, (mut slots, rows)| {
        let source = FixedRows {
            rows,
            stride,
            offsets: &offsets,
            big_endian,
        };
        layout.store_columns(&mut slots, &source);
    });
}

/// Rows of `stride` bytes whose properties start at `offsets`.
struct FixedRows<'a> {
    rows: &'a [u8],
    stride: usize,
    offsets: &'a [usize],
    big_endian: bool,
}

impl ColumnSource for FixedRows<'_> {
    fn for_each_value(&self, index: usize, scalar: Scalar, mut put: impl FnMut(usize, f64)) {
        let offset = self.offsets[index];
        macro_rules! column {
            ($t:ty) => {{
                const SIZE: usize = std::mem::size_of::<$t>();
                for (row, bytes) in self.rows.chunks_exact(self.stride).enumerate() {
                    let raw: [u8; SIZE] = bytes[offset..offset + SIZE].try_into().expect("SIZE bytes");
                    let value = if self.big_endian {
                        <$t>::from_be_bytes(raw)
                    } else {
                        <$t>::from_le_bytes(raw)
                    };
                    put(row, f64::from(value));
                }
            }};
        }
        match scalar {
            Scalar::I8 => column!(i8),
            Scalar::U8 => column!(u8),
            Scalar::I16 => column!(i16),
            Scalar::U16 => column!(u16),
            Scalar::I32 => column!(i32),
            Scalar::U32 => column!(u32),
            Scalar::F32 => column!(f32),
            Scalar::F64 => column!(f64),
        }
    }
}

/// Rows with lists, walked one by one; returns the offset past the rows.
fn decode_walked_rows(
    bytes: &[u8],
    mut offset: usize,
    element: &Element,
    layout: &VertexLayout,
    big_endian: bool,
    buffers: &mut CloudBuffers,
) -> PlyResult<usize> {
    let mut slots = buffers.all();
    let mut scalars = Vec::with_capacity(element.properties.len());
    for row in 0..element.count as usize {
        offset = walk_row(bytes, offset, element, row, big_endian, &mut scalars)?;
        layout.store(&mut slots, row, |index| {
            let (start, scalar) = scalars[index].expect("layout roles are scalars");
            scalar.decode(&bytes[start..start + scalar.size()], big_endian)
        });
    }
    Ok(offset)
}
