//! Loading a binary PLY file from disk without holding the file in memory:
//! the header is read first, then the vertex rows are read block by block
//! into one reusable buffer and decoded in place, so a load needs little more
//! memory than the cloud it returns. Files this path does not cover (ascii,
//! or list properties before or inside the vertex element) are read whole.

use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

use super::binary::{check_room_for, decode_fixed_rows, skip_elements};
use super::error::{PlyError, PlyErrorKind, PlyResult};
use super::header::{self, Format, Header, MAX_HEADER_BYTES};
use super::no_vertex_element;
use super::vertex::VertexLayout;
use crate::cloud::PointCloud;
use crate::kernel::parallel::CHUNK_LEN;

/// Bytes of vertex rows read per block (rounded to whole work units).
const BLOCK_BYTES: usize = 32 << 20;

/// The cloud in the file at `path`, or a message naming where it went wrong
/// (`Ok(Err(..))`), or an I/O error.
pub(crate) fn read_file(path: &Path) -> std::io::Result<PlyResult<PointCloud>> {
    let mut file = File::open(path)?;
    let file_len = file.metadata()?.len();
    let mut head = Vec::new();
    while !has_end_header(&head) && head.len() <= MAX_HEADER_BYTES {
        let before = head.len();
        (&mut file).take(1 << 16).read_to_end(&mut head)?;
        if head.len() == before {
            break;
        }
    }
    let header = match header::parse_header(&head) {
        Ok(header) => header,
        Err(error) => return Ok(Err(error.prefixed("header "))),
    };
    let Some(vertex) = header
        .elements
        .iter()
        .position(|element| element.name == "vertex")
    else {
        return Ok(Err(no_vertex_element()));
    };
    let streamable = header.format != Format::Ascii
        && header.elements[..=vertex]
            .iter()
            .all(|element| element.fixed_row_size().is_some());
    if !streamable {
        file.read_to_end(&mut head)?;
        return Ok(super::read_payload(&head, &header, vertex));
    }
    file.seek(SeekFrom::Start(header.payload_start as u64))?;
    Ok(stream_vertices(file, file_len, &header, vertex))
}

/// Whether `head` holds a line that starts with `end_header` and the two
/// bytes after it (so its line ending, one byte or two, has been read).
fn has_end_header(head: &[u8]) -> bool {
    memchr::memmem::find_iter(head, b"end_header")
        .any(|at| at > 0 && matches!(head[at - 1], b'\n' | b'\r') && at + 12 <= head.len())
}

/// Skips the fixed-size elements before the vertices, decodes the vertex
/// rows block by block, then reads and checks what follows.
fn stream_vertices(mut file: File, file_len: u64, header: &Header, vertex: usize) -> PlyResult<PointCloud> {
    let big_endian = header.format == Format::BinaryBigEndian;
    let io_error = |error: std::io::Error| PlyError::new(PlyErrorKind::Read, format!("read failed: {error}"));
    let mut position = header.payload_start as u64;
    for element in &header.elements[..vertex] {
        check_room_for(element, file_len.saturating_sub(position), position as usize)?;
        position += element.fixed_row_size().expect("checked fixed") as u64 * element.count;
    }
    file.seek(SeekFrom::Start(position)).map_err(io_error)?;
    let element = &header.elements[vertex];
    check_room_for(element, file_len.saturating_sub(position), position as usize)?;
    let layout = VertexLayout::new(element)?;
    let stride = element.fixed_row_size().expect("checked fixed");
    let count = element.count as usize;
    let mut buffers = layout.buffers(count);
    let units_per_block = (BLOCK_BYTES / (CHUNK_LEN * stride)).max(1);
    let mut block = Vec::new();
    let mut units = buffers.chunks().into_iter().peekable();
    while units.peek().is_some() {
        let block_units: Vec<_> = units.by_ref().take(units_per_block).collect();
        let rows: usize = block_units.iter().map(|unit| unit.len()).sum();
        block.resize(rows * stride, 0);
        file.read_exact(&mut block).map_err(io_error)?;
        decode_fixed_rows(&block, element, &layout, big_endian, block_units);
    }
    drop(block);
    let mut rest = Vec::new();
    file.read_to_end(&mut rest).map_err(io_error)?;
    skip_elements(&rest, 0, &header.elements[vertex + 1..], big_endian)?;
    Ok(buffers.into_cloud())
}
