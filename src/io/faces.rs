//! The `face` element of a PLY mesh: each row's `vertex_indices` (or
//! `vertex_index`) list, of any integer type, fan-triangulated. Read after
//! the payload reader has checked the shape of every row, so a walk here
//! meets only rows that are complete.

use super::ascii::{Lines, Tokens};
use super::binary::skip_element;
use super::error::{PlyError, PlyErrorKind, PlyResult};
use super::header::{Element, Format, Header, PropertyKind};

/// Where a file's face lists are: the element, and its list property.
pub(crate) struct FaceLayout {
    element: usize,
    property: usize,
}

impl FaceLayout {
    /// The face element of `header` and its index list, or `None` for a
    /// file without a `face` element (a point cloud: a mesh of no
    /// triangles).
    ///
    /// # Errors
    /// A face element without `vertex_indices`/`vertex_index`, or with one
    /// that is not a list of integers.
    pub(crate) fn find(header: &Header) -> PlyResult<Option<Self>> {
        let Some(element) = header.elements.iter().position(|e| e.name == "face") else {
            return Ok(None);
        };
        let face = &header.elements[element];
        let property = face
            .properties
            .iter()
            .position(|p| p.name == "vertex_indices" || p.name == "vertex_index")
            .ok_or_else(|| {
                PlyError::new(
                    PlyErrorKind::MissingProperty,
                    "element 'face' has no 'vertex_indices' (or 'vertex_index') list",
                )
                .in_element("face")
            })?;
        match face.properties[property].kind {
            PropertyKind::List { item, .. } if item.is_integer() => {
                Ok(Some(FaceLayout { element, property }))
            }
            _ => Err(PlyError::new(
                PlyErrorKind::BadValue,
                format!(
                    "element 'face': property '{}' must be a list of integers",
                    face.properties[property].name
                ),
            )
            .in_element("face")
            .at_property(&face.properties[property].name)),
        }
    }

    /// The triangles of every face of the file `bytes` (whose header is
    /// `header`) over `vertex_count` vertices: a face of `n` corners gives
    /// the fan `(0, i, i + 1)` of `n - 2` triangles.
    ///
    /// # Errors
    /// A face of fewer than 3 corners, or a corner that is negative, not
    /// whole, or not below `vertex_count`, named by its face row.
    pub(crate) fn triangles(
        &self,
        bytes: &[u8],
        header: &Header,
        vertex_count: usize,
    ) -> PlyResult<Vec<[u32; 3]>> {
        let element = &header.elements[self.element];
        let mut fan = Fan {
            element,
            property: self.property,
            vertex_count,
            triangles: Vec::new(),
            corners: Vec::new(),
        };
        if header.format == Format::Ascii {
            let mut lines = Lines::new(bytes, header.payload_start);
            for before in header.elements[..self.element]
                .iter()
                .filter(|e| !e.properties.is_empty())
            {
                for _ in 0..before.count {
                    lines.next_row();
                }
            }
            for row in 0..element.count as usize {
                let line = lines.next_row().unwrap_or_default();
                fan.ascii_row(line, row)?;
            }
        } else {
            let big_endian = header.format == Format::BinaryBigEndian;
            let mut offset = header.payload_start;
            for before in &header.elements[..self.element] {
                offset = skip_element(bytes, offset, before, big_endian)?;
            }
            for row in 0..element.count as usize {
                offset = fan.binary_row(bytes, offset, row, big_endian)?;
            }
        }
        Ok(fan.triangles)
    }
}

/// The triangles read so far, and one face's corners.
struct Fan<'a> {
    element: &'a Element,
    property: usize,
    vertex_count: usize,
    triangles: Vec<[u32; 3]>,
    corners: Vec<u32>,
}

impl Fan<'_> {
    /// Reads face `row` of an ascii file from its line (whose token count
    /// the payload reader has checked, but not the list items' values).
    fn ascii_row(&mut self, line: &[u8], row: usize) -> PlyResult<()> {
        let mut tokens = Tokens::new(line);
        self.corners.clear();
        for (index, property) in self.element.properties.iter().enumerate() {
            match property.kind {
                PropertyKind::Scalar(_) => {
                    tokens.next();
                }
                PropertyKind::List { count, item } => {
                    let length = tokens.next().and_then(|token| count.parse(token)).unwrap_or(0.0);
                    for _ in 0..length as u64 {
                        let token = tokens.next().unwrap_or_default();
                        if index == self.property {
                            let value = item.parse(token).ok_or_else(|| {
                                self.fault(
                                    row,
                                    format!(
                                        "'{}' is not a valid {}",
                                        String::from_utf8_lossy(&token[..token.len().min(40)]),
                                        item.name()
                                    ),
                                )
                            })?;
                            let corner = self.corner(value, row)?;
                            self.corners.push(corner);
                        }
                    }
                }
            }
        }
        self.close(row)
    }

    /// Reads face `row` of a binary file from `offset`; the offset past it.
    fn binary_row(
        &mut self,
        bytes: &[u8],
        mut offset: usize,
        row: usize,
        big_endian: bool,
    ) -> PlyResult<usize> {
        self.corners.clear();
        for (index, property) in self.element.properties.iter().enumerate() {
            match property.kind {
                PropertyKind::Scalar(scalar) => offset += scalar.size(),
                PropertyKind::List { count, item } => {
                    let length = count.decode(&bytes[offset..offset + count.size()], big_endian) as usize;
                    offset += count.size();
                    for _ in 0..length {
                        if index == self.property {
                            let value = item.decode(&bytes[offset..offset + item.size()], big_endian);
                            let corner = self.corner(value, row)?;
                            self.corners.push(corner);
                        }
                        offset += item.size();
                    }
                }
            }
        }
        self.close(row)?;
        Ok(offset)
    }

    /// The vertex index `value` of face `row`, checked.
    fn corner(&self, value: f64, row: usize) -> PlyResult<u32> {
        if value >= 0.0 && value.fract() == 0.0 && value < self.vertex_count as f64 {
            Ok(value as u32)
        } else {
            Err(self.fault(
                row,
                format!(
                    "vertex index {value} is not one of the {} vertices",
                    self.vertex_count
                ),
            ))
        }
    }

    /// Fans the corners of face `row` into triangles.
    fn close(&mut self, row: usize) -> PlyResult<()> {
        if self.corners.len() < 3 {
            return Err(self.fault(
                row,
                format!("has {} corners; a face needs at least 3", self.corners.len()),
            ));
        }
        let first = self.corners[0];
        for pair in self.corners[1..].windows(2) {
            self.triangles.push([first, pair[0], pair[1]]);
        }
        Ok(())
    }

    /// The fault of face `row`.
    fn fault(&self, row: usize, what: String) -> Box<PlyError> {
        let property = &self.element.properties[self.property].name;
        PlyError::new(
            PlyErrorKind::BadValue,
            format!("element 'face' row {row}: property '{property}': {what}"),
        )
        .in_element("face")
        .at_row(row)
        .at_property(property)
    }
}

/// The header lines of a face element of `count` triangles (`uchar`
/// counts, `uint` indices).
pub(crate) fn face_header(count: usize) -> String {
    format!("element face {count}\nproperty list uchar uint vertex_indices\n")
}

/// The payload of `triangles` in the format `ascii` or binary with
/// `big_endian` order.
pub(crate) fn encode_faces(triangles: &[[u32; 3]], ascii: bool, big_endian: bool) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(triangles.len() * 13);
    for triangle in triangles {
        if ascii {
            bytes
                .extend_from_slice(format!("3 {} {} {}\n", triangle[0], triangle[1], triangle[2]).as_bytes());
        } else {
            bytes.push(3);
            for corner in triangle {
                bytes.extend_from_slice(&if big_endian {
                    corner.to_be_bytes()
                } else {
                    corner.to_le_bytes()
                });
            }
        }
    }
    bytes
}
