//! The PLY header: split into lines here (LF, CRLF or CR, bounded in size),
//! each line parsed by the `ply-rs-bw` grammar, and assembled into an ordered
//! layout here.
//!
//! Why not `ply-rs-bw`'s own `read_header`: it reads lines with
//! `BufRead::read_line`, so it knows no CR-only files, allocates whatever a
//! line holds, and rejects non-UTF-8 comments; it keys elements and properties
//! by name in a map, so a repeated property silently merges and shifts every
//! later byte of a binary row. This module keeps every declaration in file
//! order and rejects repeats.

use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{DefaultElement, Encoding, PropertyType};

use super::error::{PlyError, PlyErrorKind, PlyResult};
use super::scalar::Scalar;

/// The largest header read, in bytes; a longer one is an error, not a hang.
pub(crate) const MAX_HEADER_BYTES: usize = 16 << 20;

/// How the payload is encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Format {
    Ascii,
    BinaryLittleEndian,
    BinaryBigEndian,
}

/// The type of one property.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PropertyKind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

/// One declared property.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Property {
    pub(crate) name: String,
    pub(crate) kind: PropertyKind,
}

/// One declared element with its properties, in file order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Element {
    pub(crate) name: String,
    pub(crate) count: u64,
    pub(crate) properties: Vec<Property>,
}

impl Element {
    /// Bytes of one binary row when no property is a list.
    pub(crate) fn fixed_row_size(&self) -> Option<usize> {
        self.properties
            .iter()
            .map(|property| match property.kind {
                PropertyKind::Scalar(scalar) => Some(scalar.size()),
                PropertyKind::List { .. } => None,
            })
            .sum()
    }

    /// The fewest bytes a binary row can take (a list at least its count).
    pub(crate) fn min_row_size(&self) -> usize {
        self.properties
            .iter()
            .map(|property| match property.kind {
                PropertyKind::Scalar(scalar) => scalar.size(),
                PropertyKind::List { count, .. } => count.size(),
            })
            .sum()
    }
}

/// A parsed header and where its payload starts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Header {
    pub(crate) format: Format,
    pub(crate) elements: Vec<Element>,
    pub(crate) payload_start: usize,
}

/// Parses the header at the start of `bytes`.
///
/// # Errors
/// A message naming the header line (1-based) and what is wrong with it.
pub(crate) fn parse_header(bytes: &[u8]) -> PlyResult<Header> {
    let mut lines = HeaderLines::new(bytes);
    let magic = lines.next_line().ok_or_else(|| {
        PlyError::new(
            PlyErrorKind::HeaderSyntax,
            "empty input: not a PLY file (no 'ply' magic line)",
        )
    })?;
    if trim(magic.text) != b"ply" {
        return Err(PlyError::new(
            PlyErrorKind::HeaderSyntax,
            "line 1: not a PLY file (the first line must be 'ply')",
        )
        .at_line(1));
    }
    let cr_only = magic.terminator == b"\r";
    let mut declarations = Declarations::default();
    loop {
        let Some(line) = lines.next_line() else {
            return Err(PlyError::new(
                PlyErrorKind::HeaderSyntax,
                format!("line {}: header ends without 'end_header'", lines.number + 1),
            )
            .at_line(lines.number + 1));
        };
        let number = lines.number;
        if lines.offset > MAX_HEADER_BYTES {
            return Err(PlyError::new(
                PlyErrorKind::TooLarge,
                format!("line {number}: header longer than {MAX_HEADER_BYTES} bytes without 'end_header'"),
            )
            .at_line(number));
        }
        let text = trim(line.text);
        if text.starts_with(b"comment") || text.starts_with(b"obj_info") || text.is_empty() {
            continue;
        }
        if text == b"end_header" {
            let payload_start = if cr_only && line.terminator == b"\r\n" {
                lines.offset - 1
            } else {
                lines.offset
            };
            return declarations.into_header(payload_start, number);
        }
        let text = std::str::from_utf8(text).map_err(|_| {
            PlyError::new(
                PlyErrorKind::HeaderSyntax,
                format!("line {number}: not ASCII text"),
            )
            .at_line(number)
        })?;
        declarations.push(text, number)?;
    }
}

/// The header's declaration lines, checked for repeated names and kept with
/// their line numbers until `ply-rs-bw` parses them.
#[derive(Default)]
struct Declarations {
    text: String,
    line_numbers: Vec<usize>,
    element_names: Vec<String>,
    property_names: Vec<String>,
}

impl Declarations {
    /// Adds the declaration `text` found on header line `number`.
    fn push(&mut self, text: &str, number: usize) -> PlyResult<()> {
        let words: Vec<&str> = text.split_ascii_whitespace().collect();
        match words.as_slice() {
            ["element", name, ..] => {
                if self.element_names.iter().any(|e| e == name) {
                    return Err(PlyError::new(
                        PlyErrorKind::HeaderSyntax,
                        format!("line {number}: element '{name}' declared twice"),
                    )
                    .at_line(number)
                    .in_element(name));
                }
                self.element_names.push((*name).to_string());
                self.property_names.clear();
            }
            ["property", .., name] => {
                if self.property_names.iter().any(|p| p == name) {
                    let element = self.element_names.last().map_or("", String::as_str);
                    return Err(PlyError::new(
                        PlyErrorKind::HeaderSyntax,
                        format!("line {number}: property '{name}' declared twice in element '{element}'"),
                    )
                    .at_line(number)
                    .in_element(element)
                    .at_property(name));
                }
                self.property_names.push((*name).to_string());
            }
            _ => {}
        }
        self.text.push_str(text);
        self.text.push('\n');
        self.line_numbers.push(number);
        Ok(())
    }

    /// Parses the declarations with `ply-rs-bw` and lays them out in order.
    fn into_header(self, payload_start: usize, end_line: usize) -> PlyResult<Header> {
        let normalised = format!("ply\n{}end_header\n", self.text);
        let parsed = Parser::<DefaultElement>::new()
            .read_ply_header(&mut normalised.as_bytes())
            .map_err(|error| match error.line() {
                Some(line) if line >= 2 && line - 2 < self.line_numbers.len() => {
                    let text = self.text.lines().nth(line - 2).unwrap_or_default();
                    let number = self.line_numbers[line - 2];
                    // A format line that does not parse names a format this
                    // reader does not know (or no format at all).
                    let kind = if text.starts_with("format") {
                        PlyErrorKind::UnsupportedFormat
                    } else {
                        PlyErrorKind::HeaderSyntax
                    };
                    PlyError::new(kind, format!("line {number}: cannot parse '{}'", shorten(text)))
                        .at_line(number)
                }
                _ => PlyError::new(
                    PlyErrorKind::HeaderSyntax,
                    format!("line {end_line}: {}", first_line(&error.to_string())),
                )
                .at_line(end_line),
            })?;
        if parsed.version.major != 1 {
            return Err(PlyError::new(
                PlyErrorKind::UnsupportedFormat,
                format!(
                    "unsupported PLY version {}.{}",
                    parsed.version.major, parsed.version.minor
                ),
            ));
        }
        let format = match parsed.encoding {
            Encoding::Ascii => Format::Ascii,
            Encoding::BinaryLittleEndian => Format::BinaryLittleEndian,
            Encoding::BinaryBigEndian => Format::BinaryBigEndian,
        };
        let mut elements = Vec::with_capacity(parsed.elements.len());
        for (name, definition) in parsed.elements {
            let mut properties = Vec::with_capacity(definition.properties.len());
            for (property_name, property) in definition.properties {
                let kind = match property.data_type {
                    PropertyType::Scalar(scalar) => PropertyKind::Scalar(scalar.into()),
                    PropertyType::List(count, item) => {
                        let count = Scalar::from(count);
                        if !count.is_integer() {
                            return Err(PlyError::new(
                                PlyErrorKind::HeaderSyntax,
                                format!(
                                    "element '{name}': list '{property_name}' has a non-integer length type"
                                ),
                            )
                            .in_element(&name)
                            .at_property(&property_name));
                        }
                        PropertyKind::List {
                            count,
                            item: item.into(),
                        }
                    }
                };
                properties.push(Property {
                    name: property_name,
                    kind,
                });
            }
            elements.push(Element {
                name,
                count: definition.count as u64,
                properties,
            });
        }
        Ok(Header {
            format,
            elements,
            payload_start,
        })
    }
}

/// The first line of a possibly multi-line message, lowercased at the start.
fn first_line(message: &str) -> String {
    let line = message.lines().next().unwrap_or_default();
    let mut chars = line.chars();
    chars
        .next()
        .map(|c| c.to_lowercase().chain(chars).collect())
        .unwrap_or_default()
}

/// One header line: its text and the bytes that ended it.
struct HeaderLine<'a> {
    text: &'a [u8],
    terminator: &'a [u8],
}

/// Splits header lines on LF, CRLF or CR without copying.
struct HeaderLines<'a> {
    bytes: &'a [u8],
    offset: usize,
    number: usize,
}

impl<'a> HeaderLines<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        HeaderLines {
            bytes,
            offset: 0,
            number: 0,
        }
    }

    fn next_line(&mut self) -> Option<HeaderLine<'a>> {
        let rest = &self.bytes[self.offset..];
        if rest.is_empty() {
            return None;
        }
        let window = &rest[..rest.len().min(MAX_HEADER_BYTES + 1)];
        let (text_len, terminator_len) = match memchr::memchr2(b'\n', b'\r', window) {
            Some(end) if rest[end] == b'\r' && rest.get(end + 1) == Some(&b'\n') => (end, 2),
            Some(end) => (end, 1),
            None => (window.len(), 0),
        };
        self.offset += text_len + terminator_len;
        self.number += 1;
        Some(HeaderLine {
            text: &rest[..text_len],
            terminator: &rest[text_len..text_len + terminator_len],
        })
    }
}

/// `text` without leading and trailing spaces and tabs.
fn trim(text: &[u8]) -> &[u8] {
    let start = text
        .iter()
        .position(|b| !matches!(b, b' ' | b'\t'))
        .unwrap_or(text.len());
    let end = text
        .iter()
        .rposition(|b| !matches!(b, b' ' | b'\t'))
        .map_or(start, |e| e + 1);
    &text[start..end]
}

/// At most 80 characters of `text`, for error messages.
fn shorten(text: &str) -> String {
    match text.char_indices().nth(80) {
        Some((end, _)) => format!("{}...", &text[..end]),
        None => text.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cr_only_header_keeps_a_payload_that_starts_with_lf() {
        let bytes = b"ply\rformat binary_little_endian 1.0\relement v 1\rproperty uchar a\rend_header\r\n";
        let header = parse_header(bytes).unwrap();
        assert_eq!(header.payload_start, bytes.len() - 1);
    }

    #[test]
    fn crlf_header_consumes_both_bytes() {
        let bytes = b"ply\r\nformat ascii 1.0\r\nelement vertex 0\r\nend_header\r\n";
        assert_eq!(parse_header(bytes).unwrap().payload_start, bytes.len());
    }

    #[test]
    fn repeated_property_is_rejected() {
        let bytes =
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n";
        let message = parse_header(bytes).unwrap_err().message;
        assert_eq!(message, "line 5: property 'x' declared twice in element 'vertex'");
    }

    #[test]
    fn counts_beyond_u64_and_negative_counts_are_rejected() {
        let huge = b"ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\nend_header\n";
        assert!(
            parse_header(huge)
                .unwrap_err()
                .message
                .starts_with("line 3: cannot parse")
        );
        let negative = b"ply\nformat ascii 1.0\nelement vertex -1\nend_header\n";
        assert!(
            parse_header(negative)
                .unwrap_err()
                .message
                .starts_with("line 3: cannot parse")
        );
    }

    #[test]
    fn non_utf8_comment_is_accepted() {
        let bytes = b"ply\nformat ascii 1.0\ncomment caf\xe9\nelement vertex 0\nend_header\n";
        assert_eq!(parse_header(bytes).unwrap().elements.len(), 1);
    }
}
